"""The HiGHS backend (through ``highspy``): solve a :class:`Formulation` as a MIP or an LP.

The model is passed in one ``passModel`` call from the sparse CSC matrix. HiGHS's model
statuses are translated once, in :data:`LIMITS`; its own words are kept in ``raw_status``.

HiGHS reference: Huangfu and Hall, "Parallelizing the dual revised simplex method", Math.
Prog. Comp. 10 (2018), doi:10.1007/s12532-017-0130-5; https://highs.dev.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mgc.errors import InvalidArgumentError, SolverError
from mgc.solvers.formulation import Formulation

__all__ = ["load_highspy", "check_options", "run_interruptible", "BackendAnswer", "solve_highs", "LIMITS", "DEFAULT_MIP_OPTIONS"]

#: HiGHS model status name -> the limit it means (None: finished).
LIMITS: dict[str, str | None] = {
    "kOptimal": None,
    "kTimeLimit": "time",
    "kIterationLimit": "iterations",
    "kSolutionLimit": "solutions",
    "kObjectiveBound": "objective bound",
    "kObjectiveTarget": "objective target",
    "kInterrupt": "interrupt",
    "kHighsInterrupt": "interrupt",
    "kMemoryLimit": "memory",
}

#: Options mgc sets on every MIP solve. The gaps make "optimal" mean a relative gap of at most
#: 1e-9 (HiGHS's defaults, 1e-4 relative and 1e-6 absolute, can stop short of the optimum and
#: still report kOptimal).
DEFAULT_MIP_OPTIONS: dict[str, Any] = {
    "mip_rel_gap": 1e-9,
    "mip_abs_gap": 1e-12,
}


@dataclass
class BackendAnswer:
    """What a backend returned, before mgc turns it into a :class:`mgc.Result`."""

    raw_status: str
    limit: str | None
    finished: bool
    values: np.ndarray | None
    row_duals: np.ndarray | None
    objective: float | None
    dual_bound: float | None
    build_seconds: float
    solve_seconds: float
    stats: dict[str, Any] = field(default_factory=dict)


_BANNER_SILENCED = False


def load_highspy():
    """Import highspy, swallowing the banner HiGHS prints on standard output once per process.

    The banner is written by C++ straight to file descriptor 1, so it would corrupt the
    output of ``mgc solve --json``; it is sent to /dev/null the first time.
    """
    global _BANNER_SILENCED
    try:
        import highspy
    except ImportError as exc:  # pragma: no cover - it is a dependency
        raise SolverError(f"highspy is not installed: {exc}") from None
    if not _BANNER_SILENCED:
        import os
        import sys

        sys.stdout.flush()
        saved = os.dup(1)
        devnull = os.open(os.devnull, os.O_WRONLY)
        try:
            os.dup2(devnull, 1)
            highspy.Highs()
        finally:
            os.dup2(saved, 1)
            os.close(saved)
            os.close(devnull)
        _BANNER_SILENCED = True
    return highspy


def run_interruptible(h: Any) -> Any:
    """``h.run()``, stoppable: on the main thread the solve runs on a helper thread while the
    main thread waits, so Ctrl-C, SIGTERM or a job's hard time limit (SIGALRM) raise at once;
    HiGHS is then told to stop through its interrupt callbacks (it stops within milliseconds)
    and the exception propagates. Elsewhere (Dask worker threads) it is plain ``h.run()``."""
    import threading

    if threading.current_thread() is not threading.main_thread():
        return h.run()
    stop = threading.Event()

    def check(event: Any) -> None:
        if stop.is_set():
            event.interrupt()

    h.cbSimplexInterrupt += check
    h.cbIpmInterrupt += check
    h.cbMipInterrupt += check
    out: dict[str, Any] = {}
    finished = threading.Event()  # (not Thread.join: an interrupted join can return early)

    def solve() -> None:
        try:
            out["status"] = h.run()
            h.resetThreadScheduler(False)  # this thread's HiGHS scheduler ends with it
        except BaseException as exc:  # noqa: BLE001 - handed to the waiting thread
            out["error"] = exc
        finally:
            finished.set()

    threading.Thread(target=solve, name="mgc-highs", daemon=True).start()
    try:
        while not finished.wait(0.1):
            pass
    except BaseException:
        stop.set()
        finished.wait(10.0)  # HiGHS stops within milliseconds once told
        raise
    if "error" in out:
        raise out["error"]
    return out["status"]


def check_options(options: dict[str, Any] | None, *, field: str = "options") -> None:
    """Raise :class:`~mgc.errors.InvalidArgumentError` naming the first option HiGHS rejects.

    The options are the caller's (bad input, not a solver failure); ``field`` names the
    argument they came in (``"options"``, ``"lp_options"``).
    """
    if not options:
        return
    highspy = load_highspy()
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    for name, value in options.items():
        if h.setOptionValue(name, value) != highspy.HighsStatus.kOk:
            raise _rejected(field, name, value)


def _rejected(field: str, name: str, value: Any) -> InvalidArgumentError:
    return InvalidArgumentError(f"{field}[{name!r}]", value,
                                "HiGHS rejects this option or value (see the HiGHS options list)")


def solve_highs(
    form: Formulation,
    *,
    integer: bool,
    time_limit: float | None = None,
    start: np.ndarray | None = None,
    options: dict[str, Any] | None = None,
) -> BackendAnswer:
    """Solve ``form`` with HiGHS; ``integer=False`` solves the LP relaxation.

    ``start`` is a full feasible point (``form.point_from``) given to HiGHS as a MIP start.
    ``options`` are passed to ``Highs.setOptionValue`` after mgc's defaults, so they override
    them; an option HiGHS rejects is the caller's error (:class:`InvalidArgumentError` naming
    it), one of mgc's own a :class:`SolverError`.
    """
    highspy = load_highspy()
    t0 = time.perf_counter()
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    own: dict[str, Any] = dict(DEFAULT_MIP_OPTIONS) if integer else {}
    if time_limit is not None:
        own["time_limit"] = float(time_limit)
    for name, value in own.items():
        if h.setOptionValue(name, value) != highspy.HighsStatus.kOk:
            raise SolverError(f"HiGHS rejected mgc's option {name} = {value!r}")
    for name, value in (options or {}).items():
        if h.setOptionValue(name, value) != highspy.HighsStatus.kOk:
            raise _rejected("options", name, value)
    A = form.A
    kind = int(highspy.HighsVarType.kInteger.value) if integer else int(highspy.HighsVarType.kContinuous.value)
    integrality = np.where(form.integer, kind, int(highspy.HighsVarType.kContinuous.value)).astype(np.int32)
    status = h.passModel(
        form.n_vars, form.n_rows, int(A.nnz), int(highspy.MatrixFormat.kColwise.value),
        int(highspy.ObjSense.kMaximize.value), 0.0,
        form.cost / form.scale, form.col_lower, form.col_upper,
        np.where(np.isinf(form.row_lower), -highspy.kHighsInf, form.row_lower),
        np.where(np.isinf(form.row_upper), highspy.kHighsInf, form.row_upper),
        A.indptr.astype(np.int32), A.indices.astype(np.int32), A.data.astype(np.float64),
        integrality,
    )
    if status == highspy.HighsStatus.kError:
        raise SolverError("HiGHS refused the model (passModel returned kError)")
    if integer and start is not None:
        sol = highspy.HighsSolution()
        sol.col_value = list(np.asarray(start, dtype=np.float64))
        sol.value_valid = True
        h.setSolution(sol)
    build = time.perf_counter() - t0
    t1 = time.perf_counter()
    run = run_interruptible(h)
    solve = time.perf_counter() - t1
    if run == highspy.HighsStatus.kError and h.getModelStatus() not in (
        highspy.HighsModelStatus.kTimeLimit, highspy.HighsModelStatus.kInterrupt,
    ):
        raise SolverError(f"HiGHS failed: {h.modelStatusToString(h.getModelStatus())}")
    model_status = h.getModelStatus()
    raw = model_status.name
    info = h.getInfo()
    sol = h.getSolution()
    values = np.asarray(sol.col_value, dtype=np.float64) if sol.value_valid else None
    if values is not None and values.size != form.n_vars:
        values = None
    # HiGHS solved with cost / scale (see mgc.solvers.formulation): map its numbers back.
    scale = form.scale
    row_duals = (scale * np.asarray(sol.row_dual, dtype=np.float64)
                 if (not integer and sol.dual_valid) else None)
    objective = scale * float(info.objective_function_value) if values is not None else None
    if integer:
        bound = scale * float(info.mip_dual_bound)
        dual_bound = bound if math.isfinite(bound) else None
        stats = {"nodes": int(info.mip_node_count), "mip_gap_highs": float(info.mip_gap)
                 if math.isfinite(info.mip_gap) else None}
    else:
        dual_bound = objective if raw == "kOptimal" else None
        stats = {}
    stats["simplex_iterations"] = int(info.simplex_iteration_count)
    stats["highs_message"] = h.modelStatusToString(model_status)
    if raw not in LIMITS:
        raise SolverError(f"HiGHS ended with model status {raw} ({stats['highs_message']})")
    return BackendAnswer(
        raw_status=raw, limit=LIMITS[raw], finished=raw == "kOptimal", values=values,
        row_duals=row_duals, objective=objective, dual_bound=dual_bound,
        build_seconds=build, solve_seconds=solve, stats=stats,
    )
