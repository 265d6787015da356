"""The report's study task ``mgc.report.tasks:solve``: :func:`mgc.studies.tasks.solve` with
an honest time.

A worker process runs each method once on a tiny instance before it times the method for the
first time (:func:`warm`), so a job's ``seconds`` (the :func:`mgc.solve` call: the model
build and the solve, what a user waits for on every instance) holds no import, no numba
compilation and no first-call set-up of a backend (HiGHS, cvxpy). The stored record is the
solve task's and is checked the same way before it is shown (``solve.check``).
"""

from __future__ import annotations

from typing import Any

import mgc
from mgc.studies import tasks as _base

__all__ = ["solve", "warm", "WARMED"]

#: Methods warmed in this process.
WARMED: set[str] = set()


def warm(method: str, options: dict[str, Any]) -> None:
    """Run ``method`` (with ``options``) once on a tiny instance in this process."""
    if method in WARMED:
        return

    tiny = mgc.Instance.from_covers([[{0: 1.5}, {1: 1.0}], [{0: 1.0}, {2: 0.5}]], n_targets=3)
    try:
        mgc.solve(tiny, method=method, **options)
    except Exception:  # noqa: BLE001 - warming is best effort; the real job reports errors
        pass
    WARMED.add(method)


def solve(instance: Any, *, method: str, time_limit: float | None = None,
          **options: Any) -> dict[str, Any]:
    """:func:`mgc.studies.tasks.solve` after :func:`warm` (see the module docstring)."""
    warm(method, options)
    return _base.solve(instance, method=method, time_limit=time_limit, **options)


solve.check = _base.check_solve  # type: ignore[attr-defined]
solve.code_modules = _base.solve.code_modules  # type: ignore[attr-defined]
