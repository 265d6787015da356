"""Solvers for weighted MGC behind one entry point, :func:`solve`.

Every method is described by one :class:`~mgc.solvers.registry.Method` record (name,
function, kind, guarantee, options, time limit, version); :mod:`mgc.solvers.registry`
explains where records come from (mgc's own modules, the ``mgc.methods`` entry point group,
:func:`register_method`). Backends (HiGHS, cvxpy) are imported only when a method that needs
them runs.

>>> import mgc
>>> inst = mgc.Instance.from_covers([[{0: 1.5}, {1: 1.0}], [{0: 1.0}]], n_targets=2)
>>> mgc.solve(inst, method="greedy").objective
1.5
>>> mgc.solve(inst, method="brute-force").objective
2.0
>>> mgc.solve(inst, method=lambda inst: [1, 0]).objective   # any callable is a method
2.0
"""

from __future__ import annotations

import textwrap
import time
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from mgc import tolerances
from mgc.errors import InvalidArgumentError, SolverError
from mgc.instance import Instance
from mgc.objective import evaluate
from mgc.result import HAS_ASSIGNMENT, Result, Status, settle_status
from mgc.solvers.registry import (Guarantee, Method, is_builtin, method_info, methods,
                                  register_method, resolve_method, unregister_method)
from mgc.validation import check_time_limit

__all__ = ["solve", "methods", "method_info", "register_method", "unregister_method",
           "Method", "Guarantee"]


def _as_result(instance: Instance, record: Method, out: Any) -> Result:
    """A third-party method's answer as a checked :class:`Result` (objective recomputed)."""

    if isinstance(out, Result):
        if out.assignment is None:
            if out.status in HAS_ASSIGNMENT:
                raise SolverError(f"method {record.name!r} reported {out.status.value} "
                                  "without an assignment")
            return out
        try:
            assignment = instance.check_assignment(out.assignment)
        except InvalidArgumentError as exc:
            raise SolverError(f"method {record.name!r} returned an invalid assignment: {exc}") from None
        objective = evaluate(instance, assignment)
        if out.bound is not None and out.bound < objective - tolerances.VERIFY * abs(objective):
            raise SolverError(f"method {record.name!r} reported bound {out.bound!r} below the "
                              f"value {objective!r} of its own assignment")
        return out.replace(objective=objective)
    if isinstance(out, (Sequence, np.ndarray)) and not isinstance(out, (str, bytes)):
        try:
            assignment = instance.check_assignment(out)
        except InvalidArgumentError as exc:
            raise SolverError(f"method {record.name!r} returned an invalid assignment: {exc}") from None
        return Result(method=record.name, status=Status.APPROXIMATE,
                      objective=evaluate(instance, assignment), assignment=tuple(assignment),
                      bound=None, message=f"assignment returned by {record.name}")
    raise SolverError(f"method {record.name!r} returned a {type(out).__name__}, not an "
                      "mgc.Result or an assignment")


def solve(instance: Instance, *, method: str | Method | Callable[..., Any] = "greedy",
          time_limit: float | None = None, rng: Any = None, **options: Any) -> Result:
    """Solve ``instance`` with ``method``.

    Parameters
    ----------
    instance : Instance
    method : str, Method or callable
        A registered name (``mgc methods`` prints them with their guarantees; see below), a
        :class:`~mgc.solvers.registry.Method`, or a callable ``f(instance, **options)``
        returning a :class:`~mgc.Result` or an assignment (its objective is recomputed).
    time_limit : float, optional
        Seconds, for the methods that take one (their record's ``takes_time_limit``; the
        others, near-linear, ignore it). An exact method stopped there reports ``feasible``
        with the incumbent, the best bound and ``limit``; a heuristic cut short stays
        ``approximate`` and names the ``limit``.
    rng : seed or numpy.random.Generator, optional
        For randomised methods (passed only to methods that take it).
    **options
        Method-specific keyword options (e.g. ``formulation="threshold"`` for ``ilp``),
        checked against the method's record before anything runs: an option the method does
        not take, or a bad value, is an :class:`~mgc.errors.InvalidArgumentError` naming it.

    Returns
    -------
    Result
        ``seconds`` is the wall time of the method's own work: the record's ``prepare``
        (imports, compiled code, backend processes) runs before the clock starts. The
        status follows the rules of
        :mod:`mgc.result` (:func:`~mgc.result.settle_status`): a heuristic whose own proven
        bound meets its objective is reported ``optimal``; ``feasible`` only comes from an
        exact method stopped by a limit.

    Notes
    -----
    The registered methods (numpydoc has no section of that name; ``mgc methods`` prints the
    same list):

    {methods}
    """
    if not isinstance(instance, Instance):
        raise InvalidArgumentError("instance", type(instance).__name__, "must be an mgc.Instance")
    record = resolve_method(method)
    time_limit = check_time_limit(time_limit)
    kwargs = record.check_options(options)
    if record.takes_time_limit:
        kwargs["time_limit"] = time_limit
    if record.takes_rng:
        kwargs["rng"] = rng
    if record.prepare is not None:  # imports and compilation: not the solve's time
        record.prepare(instance, kwargs)
    t0 = time.perf_counter()
    out = record.function(instance, **kwargs)
    seconds = time.perf_counter() - t0
    result = out if is_builtin(record) else _as_result(instance, record, out)
    result = settle_status(result, record.kind)
    return result.replace(method=record.name, seconds=seconds,
                          instance_hash=instance.content_hash)


def _method_list() -> str:
    """The "Registered methods" section of :func:`solve`'s docstring, from the records."""
    lines = []
    for name in methods(own_only=True):
        m = method_info(name)
        lines.append(f"``{m.name}`` ({m.kind})")
        lines += textwrap.wrap(f"{m.summary}. Guarantee: {m.guarantee.statement}.", 84,
                               initial_indent="    ", subsequent_indent="    ")
    lines.append("")
    lines += textwrap.wrap("Methods of installed plugins (entry point group ``mgc.methods``) "
                           "and of :func:`register_method` are listed by ``mgc methods``.", 88)
    return "\n    ".join(lines)


solve.__doc__ = (solve.__doc__ or "").replace("{methods}", _method_list())
