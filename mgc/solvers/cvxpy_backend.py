"""The cvxpy backend: the same :class:`Formulation` through cvxpy, as an independent check.

MIPs go to HiGHS through cvxpy's own interface, LPs to Clarabel (Goulart and Chen, "Clarabel:
An interior-point solver for conic programs with quadratic objectives", 2024,
arXiv:2405.12762). cvxpy is imported only here, and only when such a method runs, so that
``import mgc`` stays fast (Diamond and Boyd, "CVXPY", JMLR 17 (2016)).
"""

from __future__ import annotations

import time
import warnings
from typing import Any

import numpy as np

from mgc.errors import InvalidArgumentError, SolverError
from mgc.solvers.formulation import Formulation
from mgc.solvers.highs import DEFAULT_MIP_OPTIONS, BackendAnswer, load_highspy

__all__ = ["solve_cvxpy", "CVXPY_STATUS"]

#: cvxpy status -> (finished, limit)
CVXPY_STATUS: dict[str, tuple[bool, str | None]] = {
    "optimal": (True, None),
    "optimal_inaccurate": (True, None),
    "user_limit": (False, "time"),
}


def solve_cvxpy(
    form: Formulation,
    *,
    integer: bool,
    time_limit: float | None = None,
    solver: str | None = None,
    options: dict[str, Any] | None = None,
) -> BackendAnswer:
    """Solve ``form`` with cvxpy: HiGHS for the MIP, Clarabel for the LP by default."""
    try:
        import cvxpy as cp
    except ImportError as exc:  # pragma: no cover - it is a dependency
        raise SolverError(f"cvxpy is not installed: {exc}") from None
    t0 = time.perf_counter()
    solver = solver or ("HIGHS" if integer else "CLARABEL")
    if solver == "HIGHS":
        load_highspy()  # silences HiGHS's banner on standard output
    if solver not in cp.installed_solvers():
        raise SolverError(f"cvxpy solver {solver} is not installed (have {cp.installed_solvers()})")
    A = form.A.tocsr()
    n_s = form.n_s
    n_aux = form.n_vars - n_s
    s = cp.Variable(n_s, boolean=True) if integer else cp.Variable(n_s)
    parts = [s]
    if n_aux:
        aux = cp.Variable(n_aux)
        parts.append(aux)
    v = cp.hstack(parts) if len(parts) > 1 else s
    eq = np.isfinite(form.row_lower) & (form.row_lower == form.row_upper)
    ub = ~eq
    constraints = [A[eq] @ v == form.row_upper[eq]]
    if ub.any():
        constraints.append(A[ub] @ v <= form.row_upper[ub])
    constraints += [v >= form.col_lower, v <= form.col_upper] if not integer else (
        [aux >= 0, aux <= 1] if n_aux else [])
    # Solved with cost / scale (see mgc.solvers.formulation); the numbers are mapped back below.
    problem = cp.Problem(cp.Maximize((form.cost / form.scale) @ v), constraints)
    build = time.perf_counter() - t0
    opts: dict[str, Any] = {}
    if solver == "HIGHS":
        if integer:
            opts.update(DEFAULT_MIP_OPTIONS)
        if time_limit is not None:
            opts["time_limit"] = float(time_limit)
    elif solver == "CLARABEL" and time_limit is not None:
        opts["time_limit"] = float(time_limit)
    opts.update(options or {})
    t1 = time.perf_counter()
    try:
        with warnings.catch_warnings():  # the status says "inaccurate"; no warning on top
            warnings.filterwarnings("ignore", "Solution may be inaccurate", UserWarning)
            problem.solve(solver=solver, **opts)
    except cp.error.SolverError as exc:
        raise SolverError(f"cvxpy/{solver} failed: {exc}") from None
    except (TypeError, ValueError) as exc:
        if not options:  # pragma: no cover - mgc's own settings are accepted
            raise SolverError(f"cvxpy/{solver} failed: {exc}") from None
        raise InvalidArgumentError("options", options, f"{solver} rejects them: {exc}") from None
    solve = time.perf_counter() - t1
    status = str(problem.status)
    if status not in CVXPY_STATUS:
        raise SolverError(f"cvxpy/{solver} ended with status {status!r}")
    finished, limit = CVXPY_STATUS[status]
    values = None if v.value is None else np.asarray(v.value, dtype=np.float64).ravel()
    row_duals = None
    if not integer and ub.any() and constraints[1].dual_value is not None:
        row_duals = np.zeros(form.n_rows)
        row_duals[ub] = form.scale * np.asarray(constraints[1].dual_value).ravel()
    objective = None if problem.value is None else form.scale * float(problem.value)
    stats: dict[str, Any] = {"cvxpy_status": status, "cvxpy_solver": solver}
    ss = problem.solver_stats
    if ss is not None:
        stats["backend_solve_seconds"] = ss.solve_time
        stats["iterations"] = ss.num_iters
    compile_time = getattr(problem, "compilation_time", None)
    if compile_time is not None:
        stats["cvxpy_compile_seconds"] = compile_time
    return BackendAnswer(
        raw_status=status, limit=limit, finished=finished, values=values, row_duals=row_duals,
        objective=objective, dual_bound=objective if (finished and not integer) else None,
        build_seconds=build, solve_seconds=solve, stats=stats,
    )
