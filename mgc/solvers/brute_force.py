"""Brute force: evaluate every assignment. The oracle for tests on tiny instances.

Time O(prod_j m_j * k * n) in vectorised chunks; it refuses (``ProblemTooLargeError``) when
``prod_j m_j`` exceeds ``max_assignments`` (default :data:`MAX_ASSIGNMENTS` = 10^6), so it can
never run for hours by accident; at a ``time_limit`` it returns the best assignment seen so far
(status ``feasible``, bound = the trivial B(0)). Among optimal assignments it returns the lexicographically
smallest (robot 0's trajectory index most significant). The bound is the largest value
found, widened by the rounding of the float sums (exact on integer and other exact-grid data),
so it is at least the exact optimum.
"""

from __future__ import annotations

import math
import time

import numpy as np

from mgc.errors import ProblemTooLargeError
from mgc.instance import Instance
from mgc.objective import dual_bound, evaluate, value_upper
from mgc.result import Result, Status
from mgc.solvers._progress import Progress
from mgc.solvers.registry import Guarantee, Method, one
from mgc.validation import check_int

__all__ = ["brute_force", "MAX_ASSIGNMENTS"]

#: Default largest number of assignments brute force will enumerate.
MAX_ASSIGNMENTS = 10**6

_CHUNK_ELEMENTS = 4_000_000


def brute_force(instance: Instance, *, time_limit: float | None = None,
                max_assignments: int = MAX_ASSIGNMENTS) -> Result:
    """The exact optimum by enumeration (``status="optimal"``, ``bound == objective``)."""
    t0 = time.perf_counter()
    max_assignments = _check_max(max_assignments)
    counts = [int(m) for m in instance.trajectory_counts]
    total = math.prod(counts)
    if total > max_assignments:
        raise ProblemTooLargeError(
            f"brute force would enumerate {total} assignments, more than max_assignments="
            f"{max_assignments}; use method='ilp'"
        )
    dense = instance.qualities.toarray()
    k, n = instance.n_robots, instance.n_targets
    offsets = instance.offsets[:-1]
    # Mixed radix with robot 0 most significant: index order is lexicographic order.
    radix = np.ones(k, dtype=np.int64)
    for j in range(k - 2, -1, -1):
        radix[j] = radix[j + 1] * counts[j + 1]
    chunk = max(1, _CHUNK_ELEMENTS // max(1, k * n))
    best_value, best_index = -np.inf, 0
    limit = None
    progress = Progress(total, "brute-force", unit="assignment")  # on a terminal only
    for start in range(0, total, chunk):
        if time_limit is not None and start and time.perf_counter() - t0 > time_limit:
            limit = "time"
            break
        progress.step(n=min(chunk, total - start))
        idx = np.arange(start, min(total, start + chunk), dtype=np.int64)
        digits = (idx[:, None] // radix[None, :]) % np.asarray(counts)[None, :]
        rows = digits + offsets[None, :]
        values = dense[rows].max(axis=1).sum(axis=1) if n else np.zeros(idx.size)
        i = int(np.argmax(values))
        if values[i] > best_value:
            best_value, best_index = float(values[i]), int(idx[i])
    progress.close()
    assignment = tuple(int(best_index // radix[j] % counts[j]) for j in range(k))
    objective = evaluate(instance, assignment)
    if limit is not None:
        bound = max(objective, dual_bound(instance, np.zeros(n)))
        return Result(method="brute-force", status=Status.FEASIBLE, objective=objective,
                      assignment=assignment, bound=bound, seconds=time.perf_counter() - t0,
                      message=f"time limit after {start} of {total} assignments", limit=limit,
                      stats={"assignments": start})
    return Result(method="brute-force", status=Status.OPTIMAL, objective=objective,
                  assignment=assignment, bound=value_upper(instance, max(objective, best_value)),
                  seconds=time.perf_counter() - t0,
                  message=f"enumerated {total} assignments", stats={"assignments": total})


def _check_max(value: object) -> int:
    return check_int("max_assignments", value, minimum=1)


METHODS = (
    Method("brute-force", brute_force, "exact", Guarantee(
        "objective = OPT (the lexicographically smallest optimal assignment); at a time limit "
        "the best assignment enumerated so far", "enumeration", "1", one),
        f"enumeration of every assignment; refuses above {MAX_ASSIGNMENTS:,} of them "
        "(ProblemTooLargeError)",
        option_help={"max_assignments": "refuse instances with more assignments than this"},
        option_checks={"max_assignments": _check_max}),
)
