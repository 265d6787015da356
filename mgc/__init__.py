"""mgc: multi-robot multi-target tracking as weighted Maximum Group Coverage.

k robots each pick one of their candidate trajectories; trajectory x of robot j gives target
i a quality q_i(R_j(x)) >= 0; an assignment sigma is worth sum_i max_j q_i(R_j(sigma(j))).
This is weighted Maximum Group Coverage (Tokekar, Isler and Franchi, "Multi-Target Visual
Tracking With Aerial Robots", IROS 2014, doi:10.1109/IROS.2014.6942986).

The public names below are imported lazily, so ``import mgc`` stays fast (cvxpy, HiGHS and
matplotlib load only when a solver or plot needs them).
"""

from __future__ import annotations

from mgc._lazy import lazy_exports
from typing import TYPE_CHECKING

__version__ = "0.1.0"

_EXPORTS = {
    "Instance": "mgc.instance",
    "load": "mgc.io",
    "save": "mgc.io",
    "loads": "mgc.io",
    "dumps": "mgc.io",
    "evaluate": "mgc.objective",
    "coverage": "mgc.objective",
    "marginal_gains": "mgc.objective",
    "dual_bound": "mgc.objective",
    "Result": "mgc.result",
    "Status": "mgc.result",
    "solve": "mgc.solvers",
    "methods": "mgc.solvers",
    "method_info": "mgc.solvers",
    "register_method": "mgc.solvers",
    "unregister_method": "mgc.solvers",
    "Method": "mgc.solvers",
    "Guarantee": "mgc.solvers",
    "MGCError": "mgc.errors",
    "InvalidInstanceError": "mgc.errors",
    "InvalidArgumentError": "mgc.errors",
    "FormatError": "mgc.errors",
    "ProblemTooLargeError": "mgc.errors",
    "SolverError": "mgc.errors",
}

__all__ = ["__version__", *_EXPORTS]


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals())


if TYPE_CHECKING:  # pragma: no cover - for type checkers: names re-exported lazily
    from mgc.errors import (FormatError, InvalidArgumentError, InvalidInstanceError, MGCError,  # noqa: F401
                            ProblemTooLargeError, SolverError)  # noqa: F401
    from mgc.instance import Instance  # noqa: F401
    from mgc.io import dumps, load, loads, save  # noqa: F401
    from mgc.objective import coverage, dual_bound, evaluate, marginal_gains  # noqa: F401
    from mgc.result import Result, Status  # noqa: F401
    from mgc.solvers import (Guarantee, Method, method_info, methods, register_method, solve,  # noqa: F401
                             unregister_method)  # noqa: F401
