"""Shrinking: the smallest instance with the same ratio or worse.

"Smaller" is :func:`mgc.search.levels.size_key`: fewer robots, trajectories, targets, then
fewer non-zeros, a smaller sum and a smaller maximum of the levels.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from mgc.search.levels import Levels, size_key
from mgc.search.verification import RATIO_TOL

__all__ = ["shrink"]


def shrink(levels: Levels, ratio_of: Callable[[Levels], float | None], ratio: float, *,
           max_evaluations: int = 20_000) -> tuple[Levels, float]:
    """Shrink ``levels`` while ``ratio_of`` stays <= ``ratio`` (+ :data:`RATIO_TOL`).

    Passes, repeated until none applies: delete a robot, a trajectory, a target; then make
    the weights simpler: all non-zeros 1 (unweighted), divide by the gcd, replace levels by
    their ranks, zero one entry, lower one entry (to 1, to half, by one). Deterministic.
    Returns the shrunk levels and their ratio.
    """
    current = [lv.copy() for lv in levels]
    evaluations = 0

    def attempt(cand: Levels) -> bool:
        nonlocal current, ratio, evaluations
        if evaluations >= max_evaluations or size_key(cand) >= size_key(current):
            return False
        evaluations += 1
        r = ratio_of(cand)
        if r is not None and r <= ratio + RATIO_TOL:
            current, ratio = cand, min(ratio, r)
            return True
        return False

    def delete_robots() -> bool:
        changed, j = False, 0
        while j < len(current) and len(current) > 1:
            if not attempt(current[:j] + current[j + 1:]):
                j += 1
            else:
                changed = True
        return changed

    def delete_trajectories() -> bool:
        changed = False
        for j in range(len(current)):
            x = 0
            while x < current[j].shape[0] and current[j].shape[0] > 1:
                cand = [lv.copy() for lv in current]
                cand[j] = np.delete(cand[j], x, axis=0)
                if not attempt(cand):
                    x += 1
                else:
                    changed = True
        return changed

    def delete_targets() -> bool:
        changed, i = False, 0
        while i < current[0].shape[1] and current[0].shape[1] > 1:
            if not attempt([np.delete(lv, i, axis=1) for lv in current]):
                i += 1
            else:
                changed = True
        return changed

    def simplify_all() -> bool:
        nz = np.concatenate(current, axis=0)
        nz = nz[nz > 0]
        if not nz.size:
            return False
        changed = attempt([(lv > 0).astype(np.int64) for lv in current])
        g = int(np.gcd.reduce(nz))
        if g > 1:
            changed |= attempt([lv // g for lv in current])
        ranks = {int(v): r + 1 for r, v in enumerate(np.unique(nz))}
        changed |= attempt([np.vectorize(lambda v: ranks.get(int(v), 0), otypes=[np.int64])(lv)
                            for lv in current])
        return changed

    def lower_entries() -> bool:
        changed = False
        for j in range(len(current)):
            for x in range(current[j].shape[0]):
                for i in range(current[j].shape[1]):
                    v = int(current[j][x, i])
                    for new in dict.fromkeys((0, 1, v // 2, v - 1)):
                        if 0 <= new < v:
                            cand = [lv.copy() for lv in current]
                            cand[j][x, i] = new
                            if attempt(cand):
                                changed = True
                                break
        return changed

    changed = True
    while changed and evaluations < max_evaluations:
        changed = False
        for step in (delete_robots, delete_trajectories, delete_targets, simplify_all, lower_entries):
            changed |= step()
    return current, ratio
