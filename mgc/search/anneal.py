"""Simulated annealing over quality levels and set memberships (the ``"anneal"`` strategy).

The state is a (k, m, n) array of levels 0..L; a step applies one or two random moves
(a new level, raise or lower by one, toggle membership, copy an entry or a whole
trajectory, swap two targets, drop a target, empty a trajectory) and accepts by the
Metropolis rule on the ratio, with geometric cooling from 0.05 to 1e-4 over the budget and
a restart (from the best, or afresh) after 300 steps without improvement. Needs only numpy;
deterministic for a seed and a budget in solves.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from mgc.search.levels import Levels
from mgc.search.verification import Budget, Evaluator

__all__ = ["anneal"]

#: Probabilities of the annealing moves: new level, +-1, toggle, copy entry, copy trajectory,
#: swap targets, drop a target, empty a trajectory (the last two are rare: they are large).
_MOVE_P = np.array([3, 3, 3, 2, 1, 1, 0.5, 0.5]) / 14.0
_T_HOT, _T_COLD = 0.05, 1e-4
_RESTART_AFTER = 300


def _move(cand: np.ndarray, rng: np.random.Generator, L: int) -> None:
    k, m, n = cand.shape
    move = int(rng.choice(8, p=_MOVE_P))
    j, x, i = int(rng.integers(k)), int(rng.integers(m)), int(rng.integers(n))
    if move == 0:  # a new level
        cand[j, x, i] = int(rng.integers(0, L + 1))
    elif move == 1:  # raise or lower by one
        cand[j, x, i] = min(L, max(0, cand[j, x, i] + (1 if rng.random() < 0.5 else -1)))
    elif move == 2:  # membership toggle
        cand[j, x, i] = 0 if cand[j, x, i] else int(rng.integers(1, L + 1))
    elif move == 3:  # copy an entry of another trajectory (creates overlaps and ties)
        cand[j, x, i] = cand[int(rng.integers(k)), int(rng.integers(m)), i]
    elif move == 4:  # copy a whole trajectory
        cand[j, x] = cand[int(rng.integers(k)), int(rng.integers(m))]
    elif move == 5:  # swap two targets within a trajectory
        i2 = int(rng.integers(n))
        cand[j, x, i], cand[j, x, i2] = cand[j, x, i2], cand[j, x, i]
    elif move == 6:  # drop a target everywhere (counterexamples are sparse)
        cand[:, :, i] = 0
    else:  # empty a trajectory
        cand[j, x] = 0


def anneal(k: int, m: int, n: int, L: int, density: float, ev: Evaluator, budget: Budget,
           seed: int, tick: Callable[[float], None]) -> tuple[Levels | None, float]:
    """The worst levels found and their ratio (``(None, inf)`` if no instance was rated)."""
    rng = np.random.default_rng(seed)

    def fresh(d: float = density) -> np.ndarray:
        return ((rng.random((k, m, n)) < d) * rng.integers(1, L + 1, (k, m, n))).astype(np.int64)

    def rate(z: np.ndarray) -> float | None:
        return ev(list(z))

    z = fresh()
    r = rate(z)
    while r is None and not budget.exhausted(ev):
        z = fresh()
        r = rate(z)
    if r is None:
        return None, math.inf
    best_z, best_r = z.copy(), r
    since_best = 0
    while not budget.exhausted(ev):
        temp = _T_HOT * (_T_COLD / _T_HOT) ** budget.fraction(ev)
        cand = z.copy()
        for _ in range(1 + int(rng.integers(0, 2))):
            _move(cand, rng, L)
        rc = rate(cand)
        if rc is None:
            continue
        if rc <= r or rng.random() < math.exp(-(rc - r) / temp):
            z, r = cand, rc
        if r < best_r - 1e-15:
            best_z, best_r = z.copy(), r
            since_best = 0
        else:
            since_best += 1
        if since_best > _RESTART_AFTER:  # restart: from the best, or (sometimes) afresh
            z = best_z.copy() if rng.random() < 0.7 else fresh(float(rng.uniform(0.1, 0.7)))
            r = rate(z) if not np.array_equal(z, best_z) else best_r
            r = best_r if r is None else r
            since_best = 0
        tick(best_r)
    return list(best_z), best_r
