"""The HiGHS backend (through ``highspy``): solve a :class:`Formulation` as a MIP or an LP.

The model is passed in one ``passModel`` call from the sparse CSC matrix. HiGHS's model
statuses are translated once, in :data:`LIMITS`; its own words are kept in ``raw_status``.

HiGHS reference: Huangfu and Hall, "Parallelizing the dual revised simplex method", Math.
Prog. Comp. 10 (2018), doi:10.1007/s12532-017-0130-5; https://highs.dev.
"""

from __future__ import annotations

import math
import threading
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mgc.errors import InvalidArgumentError, SolverError
from mgc.files import silenced
from mgc.objective import UNIT_ROUNDOFF
from mgc.solvers._deadline import GRACE, Deadline, abandon
from mgc.solvers.formulation import Formulation

__all__ = ["load_highspy", "check_options", "run_interruptible", "BackendAnswer", "solve_highs",
           "LIMITS", "DEFAULT_MIP_OPTIONS", "unscale_bound", "mip_bound", "cancelled_by"]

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

#: Options mgc sets on every MIP solve (HiGHS's defaults, 1e-4 relative and 1e-6 absolute,
#: can stop short of the optimum and still report kOptimal). HiGHS prunes a node whose bound
#: is within these gaps of the incumbent, so its final dual bound can fall short of OPT by
#: up to the gap: the bound mgc reports adds the gaps back (:func:`mip_bound`). A relative
#: gap 10x below mgc's 1e-9 keeps that bound within mgc's optimality tolerance.
DEFAULT_MIP_OPTIONS: dict[str, Any] = {
    "mip_rel_gap": 1e-10,
    "mip_abs_gap": 1e-12,
}


def mip_bound(form: Formulation, normalised: float, rel_gap: float, abs_gap: float) -> float:
    """The bound on OPT from a MIP's dual bound ``normalised`` (in the backend's units), given
    the gaps it ran with: ``normalised + max(2 rel_gap |normalised|, abs_gap)``, mapped back
    by :func:`unscale_bound`. (HiGHS measures the relative gap against the incumbent; the
    factor 2 covers the difference.)"""
    widened = normalised + max(2.0 * rel_gap * abs(normalised), abs_gap)
    return unscale_bound(form, widened)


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

        with silenced(1):
            highspy.Highs()
        _BANNER_SILENCED = True
    return highspy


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
        if name == "time_limit":
            raise _time_limit_option(field, value)
        if h.setOptionValue(name, value) != highspy.HighsStatus.kOk:
            raise _rejected(field, name, value)


def _time_limit_option(field: str, value: Any) -> InvalidArgumentError:
    return InvalidArgumentError(f"{field}['time_limit']", value,
                                "give the limit as the method's time_limit, which mgc keeps")


def _rejected(field: str, name: str, value: Any) -> InvalidArgumentError:
    return InvalidArgumentError(f"{field}[{name!r}]", value,
                                "HiGHS rejects this option or value (see the HiGHS options list)")


def unscale_bound(form: Formulation, value: float) -> float:
    """A bound on the backend's (normalised) model mapped back to a bound on the original.

    The backend maximised ``u^T v`` with ``u = fl(cost / scale)`` (and, in the threshold
    formulation, ``cost`` itself the rounded level widths): each ``u_j`` is within relative
    2^-53 of ``cost_j / scale`` (twice), or below 2^-1074 when it underflowed, and
    ``0 <= v <= 1``. So ``max cost^T v <= scale * (1 + 4u) * max u^T v + n * 2^-1074 *
    scale``; the product is rounded up. This accounts for mgc's own rounding only: the
    backend's number is taken as a bound on *its* model (see :mod:`mgc.solvers.ilp`; a MIP's
    gap tolerances are added by :func:`mip_bound`).
    """
    if not math.isfinite(value):
        return value
    scale = form.scale
    b = max(value, 0.0) * scale * (1.0 + 8 * UNIT_ROUNDOFF)
    b += form.n_vars * 2.0 ** -1074 * max(scale, 1.0)
    return math.nextafter(b, math.inf)


_CANCEL = threading.local()


@contextmanager
def cancelled_by(event: threading.Event):
    """Within the block, every HiGHS solve this thread starts stops (as interrupted) once
    ``event`` is set: how one side of :mod:`mgc.solvers.portfolio`'s race stops the other."""
    previous = getattr(_CANCEL, "event", None)
    _CANCEL.event = event
    try:
        yield event
    finally:
        _CANCEL.event = previous


def cancelled() -> bool:
    """Has the event of the enclosing :func:`cancelled_by` block (this thread's) been set?"""
    event = getattr(_CANCEL, "event", None)
    return event is not None and event.is_set()


def run_interruptible(h: Any, seconds: float | None = None) -> tuple[bool, Any]:
    """``(True, h.run())``, stoppable and, with ``seconds``, bounded in time.

    The solve runs on a helper thread while the calling thread waits (HiGHS releases the
    GIL), so

    * Ctrl-C, SIGTERM or a job's hard time limit (SIGALRM) raise in the waiting thread at
      once: HiGHS is then told to stop through its interrupt callbacks (it stops within
      milliseconds), waited for up to 10 s, and the exception propagates;
    * with ``seconds`` (HiGHS's own ``time_limit``, set by the caller), HiGHS is told to stop
      at ``seconds + GRACE`` too; one HiGHS step can outlast a short limit (interior point
      spends about 1 s before its first iteration on the 6-robot lp-gap LP), so when it has
      not stopped ``GRACE`` later the answer is ``(False, None)`` and the thread ends at
      HiGHS's next check (:mod:`mgc.solvers._deadline`; the process waits for it at exit).

    Inside a :func:`cancelled_by` block HiGHS also stops once that block's event is set.
    Without ``seconds`` and outside such a block, off the main thread (Dask worker threads)
    it is plain ``h.run()``.
    """

    main = threading.current_thread() is threading.main_thread()
    cancel = getattr(_CANCEL, "event", None)
    if seconds is None and not main and cancel is None:
        return True, h.run()
    stop = threading.Event()

    def check(event: Any) -> None:
        if stop.is_set() or (cancel is not None and cancel.is_set()):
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

    # a time-limited solve ends by itself: the process may wait for it at exit
    thread = threading.Thread(target=solve, name="mgc-highs", daemon=seconds is None)
    thread.start()
    end = None if seconds is None else time.monotonic() + max(0.0, seconds) + GRACE
    try:
        while not finished.wait(0.1 if end is None else max(0.0, min(0.1, end - time.monotonic()))):
            if end is not None and time.monotonic() >= end:
                stop.set()
                if not finished.wait(GRACE):
                    abandon(thread)
                    return False, None
                break
    except BaseException:
        stop.set()
        finished.wait(10.0)  # HiGHS stops within milliseconds once told
        raise
    if "error" in out:
        raise out["error"]
    return True, out["status"]


def solve_highs(
    form: Formulation,
    *,
    integer: bool,
    time_limit: float | None = None,
    start: np.ndarray | None = None,
    options: dict[str, Any] | None = None,
    own_limit_only: bool = False,
) -> BackendAnswer:
    """Solve ``form`` with HiGHS; ``integer=False`` solves the LP relaxation.

    ``start`` is a full feasible point (``form.point_from``) given to HiGHS as a MIP start.
    ``options`` are passed to ``Highs.setOptionValue`` after mgc's defaults, so they override
    them; an option HiGHS rejects is the caller's error (:class:`InvalidArgumentError` naming
    it), one of mgc's own a :class:`SolverError`.

    ``time_limit`` counts from the call (the model's hand-over included). HiGHS gets what
    is left and is told to stop at the limit plus :data:`mgc.solvers._deadline.GRACE`; when
    it has not stopped by then (one HiGHS step can take longer than a short limit), the
    answer is ``kTimeLimit`` with no values (:func:`run_interruptible`). With
    ``own_limit_only`` HiGHS's own ``time_limit`` is the only one: it is waited for however
    late it stops, so its incumbent and bound are kept (for a caller that can kill the
    whole solve itself: the racer's process of :mod:`mgc.solvers.portfolio`).
    """

    highspy = load_highspy()
    deadline = Deadline(time_limit)
    t0 = time.perf_counter()
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    own: dict[str, Any] = dict(DEFAULT_MIP_OPTIONS) if integer else {}
    for name, value in own.items():
        if h.setOptionValue(name, value) != highspy.HighsStatus.kOk:
            raise SolverError(f"HiGHS rejected mgc's option {name} = {value!r}")
    for name, value in (options or {}).items():
        if name == "time_limit":
            raise _time_limit_option("options", value)
        if h.setOptionValue(name, value) != highspy.HighsStatus.kOk:
            raise _rejected("options", name, value)
    A = form.A
    kind = int(highspy.HighsVarType.kInteger.value) if integer else int(highspy.HighsVarType.kContinuous.value)
    integrality = np.where(form.integer, kind, int(highspy.HighsVarType.kContinuous.value)).astype(np.int32)
    status = h.passModel(
        form.n_vars, form.n_rows, int(A.nnz), int(highspy.MatrixFormat.kColwise.value),
        int(highspy.ObjSense.kMaximize.value), 0.0,
        form.unit_cost, form.col_lower, form.col_upper,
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
    left = deadline.left()
    if left is not None and left <= 0:
        return _out_of_time(build, "no time left after the model was built")
    if left is not None:
        h.setOptionValue("time_limit", float(left))
    t1 = time.perf_counter()
    answered, run = run_interruptible(h, None if own_limit_only else left)
    solve = time.perf_counter() - t1
    if not answered:
        return _out_of_time(build, f"HiGHS had not answered {solve:.3g} s into a "
                                   f"{left:.3g} s limit; stopped waiting", solve)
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
    stats: dict[str, Any] = {}
    if integer:
        raw_bound = float(info.mip_dual_bound)
        dual_bound = None
        if math.isfinite(raw_bound):
            gaps = [h.getOptionValue(name)[1] for name in ("mip_rel_gap", "mip_abs_gap")]
            dual_bound = mip_bound(form, raw_bound, float(gaps[0]), float(gaps[1]))
        stats = {"nodes": int(info.mip_node_count), "mip_gap_highs": float(info.mip_gap)
                 if math.isfinite(info.mip_gap) else None,
                 "highs_dual_bound_normalised": raw_bound if math.isfinite(raw_bound) else None}
    else:
        dual_bound = objective if raw == "kOptimal" else None
    stats["simplex_iterations"] = int(info.simplex_iteration_count)
    stats["highs_message"] = h.modelStatusToString(model_status)
    if raw not in LIMITS:
        raise SolverError(f"HiGHS ended with model status {raw} ({stats['highs_message']})")
    limit = LIMITS[raw]
    if limit == "interrupt" and left is not None and solve >= left:
        limit = "time"  # run_interruptible stopped it at the limit
    return BackendAnswer(
        raw_status=raw, limit=limit, finished=raw == "kOptimal", values=values,
        row_duals=row_duals, objective=objective, dual_bound=dual_bound,
        build_seconds=build, solve_seconds=solve, stats=stats,
    )


def _out_of_time(build: float, message: str, solve: float = 0.0) -> BackendAnswer:
    """The answer of a solve the time limit ended before HiGHS answered."""
    return BackendAnswer(raw_status="kTimeLimit", limit="time", finished=False, values=None,
                         row_duals=None, objective=None, dual_bound=None, build_seconds=build,
                         solve_seconds=solve, stats={"highs_message": message})
