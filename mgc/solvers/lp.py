"""The LP relaxation of weighted MGC, on HiGHS and through cvxpy: a certified upper bound.

``lp``
    The LP relaxation of the assignment formulation (:mod:`~mgc.solvers.formulation`) with
    HiGHS (dual simplex, primal simplex or interior point, chosen from the instance's
    structure and size by :func:`choose_lp_options`).
``lp-cvxpy``
    The same LP through cvxpy with Clarabel (interior point): a cross-check.

The result carries no assignment; its ``bound`` is B(w) of :func:`mgc.dual_bound` evaluated
at the LP's duals w (clipped at 0) -- an upper bound valid whatever the solver's tolerances,
equal to the LP optimum up to them -- and ``stats["s"]`` the fractional s_c. The LP optimum
is at least OPT and at most OPT / (1 - (1 - 1/k)^k) <= OPT / (1 - 1/e) (Ageev and Sviridenko
2004, doi:10.1023/B:JOCO.0000038913.96607.c2; see :mod:`mgc.solvers.rounding`).
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from mgc.errors import InvalidArgumentError
from mgc.instance import Instance
from mgc.objective import dual_bound
from mgc.result import Result, Status
from mgc.solvers._prepare import cvxpy, highs
from mgc.solvers.cvxpy_backend import solve_cvxpy
from mgc.solvers.formulation import Formulation, build
from mgc.solvers.highs import BackendAnswer, solve_highs
from mgc.solvers.registry import Guarantee, Method, lp_factor

__all__ = ["lp", "lp_cvxpy", "relaxation", "lp_certificate", "choose_lp_options", "setup_seconds",
           "resolve_lp_options", "backend", "lp_columns", "AUTO_SIMPLEX_FROM", "SMALL_LP_COLUMNS",
           "DUAL_SIMPLEX", "PRIMAL_SIMPLEX", "INTERIOR_POINT", "GUARANTEE"]


def backend(name: str):
    """The solve function of backend ``name`` (``"highs"`` or ``"cvxpy"``)."""
    if name == "highs":
        return solve_highs
    if name == "cvxpy":

        return solve_cvxpy
    raise InvalidArgumentError("backend", name, "must be one of highs, cvxpy")


def lp_certificate(instance: Instance, form: Formulation,
                   row_duals: np.ndarray) -> tuple[float, np.ndarray]:
    """The tighter of B(w) at w = (row duals of the coverage rows)^+ and at w = (-duals)^+.

    Backends differ in their sign convention for duals of a maximisation; both candidates
    are valid bounds (every w >= 0 is), so taking the smaller is safe. Each w_i is capped at
    target i's largest quality (which never raises B; see :func:`mgc.dual_bound`), and B(w)
    is evaluated exactly and rounded up, so the bound holds whatever the LP solver's
    tolerances were.
    """
    n = instance.n_targets
    d = np.asarray(row_duals)[form.cover_row_start: form.cover_row_start + form.n_shared]
    best = None
    for sign in (1.0, -1.0):
        w = np.zeros(n)
        w[form.cover_targets] = np.maximum(sign * d, 0.0)
        w = np.minimum(np.nan_to_num(w, nan=0.0, posinf=np.inf), instance.best_quality)
        b = dual_bound(instance, w)
        if best is None or b < best[0]:
            best = (b, w)
    assert best is not None
    return best


#: Candidates per (shared target, robot) pair at or above which ``"auto"`` picks the simplex.
AUTO_SIMPLEX_FROM = 2.0

#: Columns of the LP (candidates plus shared entries) up to which ``"auto"`` uses the primal
#: simplex without presolve where the structure statistic would pick interior point.
SMALL_LP_COLUMNS = 2500

#: The three LP algorithms ``"auto"`` chooses from.
DUAL_SIMPLEX: dict[str, Any] = {}
PRIMAL_SIMPLEX: dict[str, Any] = {"simplex_strategy": 4, "presolve": "off"}
INTERIOR_POINT: dict[str, Any] = {"solver": "ipm"}


def _shared_pair_counts(instance: Instance) -> np.ndarray:
    """For each (shared target, robot) pair, how many of the robot's candidates see it."""
    targets, _, per_pair = instance.target_robot_pairs
    return per_pair[instance.shared_targets[targets]]


def lp_columns(instance: Instance) -> int:
    """The number of columns of the LP of ``instance`` (an s per candidate and a y per entry
    of a shared target), without building it."""
    return int(instance.n_candidates + _shared_pair_counts(instance).sum())


def choose_lp_options(instance: Instance) -> dict[str, Any]:
    """HiGHS options for the LP of ``instance`` under ``options="auto"`` (the default).

    No LP algorithm wins everywhere (``benchmarks/bench_lp.py``; the times of every library
    and family instance are in ``benchmarks/results/lp.md``): the dual simplex is the
    fastest on the geometric instances, interior point on the large random and adversarial
    ones, and on the small ones of those interior point's fixed cost dominates and the
    primal simplex without presolve is faster.

    The statistic that separates the first kind from the others on every library instance
    is the mean number of a robot's candidates that see the same shared target (a robot's
    nearby trajectories all see a nearby target; ``benchmarks/results/lp.md`` lists it).
    ``auto`` uses the dual simplex when it is at least :data:`AUTO_SIMPLEX_FROM`; otherwise
    the primal simplex without presolve when the LP has at most :data:`SMALL_LP_COLUMNS`
    columns (:func:`lp_columns`), interior point (``{"solver": "ipm"}``, with HiGHS's
    crossover, so the duals are basic and B(w) = LP) above. ``benchmarks/results/lp.md``
    has auto's time over the fastest algorithm's per group of instances.
    """
    counts = _shared_pair_counts(instance)
    if counts.size == 0 or float(counts.mean()) >= AUTO_SIMPLEX_FROM:
        return dict(DUAL_SIMPLEX)
    small = instance.n_candidates + int(counts.sum()) <= SMALL_LP_COLUMNS  # lp_columns
    return dict(PRIMAL_SIMPLEX if small else INTERIOR_POINT)


def resolve_lp_options(instance: Instance, options: Any, *, field: str = "options") -> dict[str, Any]:
    """``"auto"`` -> :func:`choose_lp_options`; a dict -> a copy; None -> HiGHS's defaults."""
    if options is None:
        return {}
    if isinstance(options, str):
        if options == "auto":
            return choose_lp_options(instance)
    elif isinstance(options, dict):
        return dict(options)
    raise InvalidArgumentError(field, options, "must be 'auto' or a dict of HiGHS options")


#: Seconds per stored quality that building a formulation and handing it to HiGHS may take:
#: twice what was measured on lp-gap-k6 (280,000 qualities) on a quiet 2-core machine
#: (``benchmarks/bench_limits.py``). A time-limited step that has less time than this left
#: is not started.
SETUP_SECONDS_PER_ENTRY = 1.2e-6


def setup_seconds(instance: Instance) -> float:
    """The estimated time to build a model of ``instance`` and pass it to a backend."""
    return SETUP_SECONDS_PER_ENTRY * (instance.nnz + instance.n_candidates)


def relaxation(instance: Instance, backend_name: str, *, time_limit: float | None,
               options: dict[str, Any] | None, method: str = "lp") -> Result:
    """Solve the LP relaxation with ``backend_name``: the :class:`Result` of ``lp``.

    Status ``relaxation`` with the certified bound, or ``no_solution`` with the ``limit``
    that stopped the backend first -- at once when ``time_limit`` is shorter than building
    the model is estimated to take (:func:`setup_seconds`), which no backend could overrule.
    """
    t0 = time.perf_counter()
    if time_limit is not None and time_limit < setup_seconds(instance):
        return Result(method=method, status=Status.NO_SOLUTION, objective=None,
                      assignment=None, bound=None, seconds=time.perf_counter() - t0,
                      message=f"time limit: {time_limit:.3g} s is shorter than building the "
                              f"LP takes (about {setup_seconds(instance):.3g} s)",
                      limit="time")
    form = build(instance, "assignment")
    if time_limit is not None:  # the model's build counts
        time_limit = max(1e-3, time_limit - (time.perf_counter() - t0))
    ans: BackendAnswer = backend(backend_name)(form, integer=False, time_limit=time_limit,
                                               options=options)
    stats: dict[str, Any] = {
        "variables": form.n_vars, "rows": form.n_rows, "nonzeros": int(form.A.nnz),
        "build_seconds": ans.build_seconds, "solve_seconds": ans.solve_seconds,
        "lp_objective": ans.objective, **ans.stats,
    }
    message = f"{ans.raw_status}: {ans.stats.get('highs_message', ans.stats.get('cvxpy_status', ''))}"
    if not ans.finished or ans.values is None:
        return Result(method=method, status=Status.NO_SOLUTION, objective=None, assignment=None,
                      bound=None, seconds=time.perf_counter() - t0, message=message,
                      limit=ans.limit, stats=stats)
    stats["s"] = np.clip(ans.values[: form.n_s], 0.0, 1.0)
    if form.n_shared == 0:
        w = np.zeros(instance.n_targets)
        bound = dual_bound(instance, w)
    elif ans.row_duals is not None:
        bound, w = lp_certificate(instance, form, ans.row_duals)
    else:  # pragma: no cover - both backends return duals for an optimal LP
        w, bound = None, float(ans.objective)
    stats["certificate_excess"] = bound - float(ans.objective)
    return Result(method=method, status=Status.RELAXATION, objective=None, assignment=None,
                  bound=bound, seconds=time.perf_counter() - t0, message=message, stats=stats,
                  certificate=w)


def lp(instance: Instance, *, time_limit: float | None = None,
       options: dict[str, Any] | str | None = "auto") -> Result:
    """LP relaxation with HiGHS: ``bound >= LP >= OPT``, certified by the duals (see module).

    ``options``: ``"auto"`` (default) picks the dual simplex, the primal simplex or interior
    point from the instance's structure and size (:func:`choose_lp_options`); a dict is
    passed to HiGHS as is.
    """
    return relaxation(instance, "highs", time_limit=time_limit,
                      options=resolve_lp_options(instance, options))


def lp_cvxpy(instance: Instance, *, time_limit: float | None = None,
             options: dict[str, Any] | None = None) -> Result:
    """LP relaxation through cvxpy with Clarabel: a cross-check of ``lp``."""
    return relaxation(instance, "cvxpy", time_limit=time_limit, options=options,
                      method="lp-cvxpy")


#: The LP's guarantee: a valid bound, and within 1 - (1 - 1/k)^k of the optimum.
GUARANTEE = Guarantee(
    "bound >= LP >= OPT (B(w) at the LP duals, certified); OPT >= (1 - (1 - 1/k)^k) LP "
    ">= (1 - 1/e) LP, up to the LP solver's tolerance",
    "Ageev and Sviridenko 2004, doi:10.1023/B:JOCO.0000038913.96607.c2 (tight: the lp-gap "
    "family)", "1 - (1 - 1/k)^k", lp_factor)

METHODS = (
    Method("lp", lp, "relaxation", GUARANTEE,
           "the LP relaxation on HiGHS (dual simplex, primal simplex or interior point, chosen "
           "by structure and size); "
           "bound certified by the LP duals",
           option_help={"options": "'auto' (choose the algorithm from the instance), a dict "
                                   "of HiGHS options, or None (HiGHS's defaults)"},
           version="3", prepare=highs),
    Method("lp-cvxpy", lp_cvxpy, "relaxation", GUARANTEE,
           "the same LP through cvxpy with Clarabel, a cross-check",
           option_help={"options": "Clarabel settings passed through cvxpy"},
           version="2", prepare=cvxpy),
)
