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
from mgc.solvers._deadline import run_in_child, use_child
from mgc.solvers.formulation import Formulation
from mgc.solvers.highs import DEFAULT_MIP_OPTIONS, BackendAnswer, load_highspy, mip_bound

__all__ = ["solve_cvxpy", "CVXPY_STATUS", "MIP_OPTIONS"]

#: HiGHS options of a MIP through cvxpy: mgc's (:data:`~mgc.solvers.highs.DEFAULT_MIP_OPTIONS`).
#: cvxpy reports HiGHS's objective but not its dual bound, so the bound is the objective
#: plus the gaps HiGHS may stop at (:func:`~mgc.solvers.highs.mip_bound`).
MIP_OPTIONS: dict[str, Any] = dict(DEFAULT_MIP_OPTIONS)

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
    """Solve ``form`` with cvxpy: HiGHS for the MIP, Clarabel for the LP by default.

    With a ``time_limit`` the solve runs in a child process that is killed at the limit
    (plus :data:`mgc.solvers._deadline.GRACE`): cvxpy's compilation and Clarabel's set-up do
    not look at the clock (40 s on the 6-robot ``lp-gap`` LP), so this is the only way to
    keep the limit; the answer is then ``user_limit`` with no values. Without a limit it runs
    in that process too when called from the main thread, so that Ctrl-C stops it (Clarabel
    does not return to Python before it is done), else here
    (:func:`mgc.solvers._deadline.use_child`).
    """

    if not use_child(time_limit):
        return _solve_here(form, integer=integer, solver=solver, options=options)
    t0 = time.perf_counter()
    at = None if time_limit is None else time.monotonic() + float(time_limit)
    answered, answer = run_in_child(
        _solve_here, (form,), {"integer": integer, "solver": solver, "options": options,
                               "deadline": at}, None if time_limit is None else float(time_limit))
    if answered:
        return answer
    assert time_limit is not None  # without a limit the worker answers or raises
    waited = time.perf_counter() - t0
    return BackendAnswer(
        raw_status="user_limit", limit="time", finished=False, values=None, row_duals=None,
        objective=None, dual_bound=None, build_seconds=0.0, solve_seconds=waited,
        stats={"cvxpy_status": f"no answer {waited:.3g} s into a {time_limit:.3g} s limit; "
                               "the backend process was stopped"})


def _solve_here(
    form: Formulation,
    *,
    integer: bool,
    solver: str | None = None,
    options: dict[str, Any] | None = None,
    deadline: float | None = None,
) -> BackendAnswer:
    """The solve itself; ``deadline`` (``time.monotonic()``) gives the backend its limit."""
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
    problem = cp.Problem(cp.Maximize(form.unit_cost @ v), constraints)
    build = time.perf_counter() - t0
    time_limit = None if deadline is None else max(1e-3, deadline - time.monotonic())
    opts: dict[str, Any] = {}
    if solver == "HIGHS":
        if integer:
            opts.update(MIP_OPTIONS)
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
    except Exception as exc:  # noqa: BLE001 - any other failure inside cvxpy is the backend's
        raise SolverError(f"cvxpy/{solver} failed: {type(exc).__name__}: {exc}") from None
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
    dual_bound = None
    if finished and problem.value is not None:
        if integer:
            # cvxpy exposes no MIP dual bound; HiGHS stopped at its relative and absolute
            # gaps, so OPT is at most this much above its objective.
            dual_bound = mip_bound(form, max(float(problem.value), 0.0),
                                   float(opts.get("mip_rel_gap", 1e-4)),
                                   float(opts.get("mip_abs_gap", 1e-6)))
            stats["dual_bound_from"] = ("HiGHS's objective plus its gap tolerances (cvxpy "
                                        "reports no MIP dual bound)")
        else:
            dual_bound = objective
    return BackendAnswer(
        raw_status=status, limit=limit, finished=finished, values=values, row_duals=row_duals,
        objective=objective, dual_bound=dual_bound, build_seconds=build, solve_seconds=solve,
        stats=stats,
    )
