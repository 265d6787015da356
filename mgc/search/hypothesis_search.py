"""The ``"hypothesis"`` strategy: hypothesis' generator, then its shrinker on the worst found.

Phase 1 draws instances (at most k robots, m trajectories each, n targets; entries 0..L
mixed by the density) and keeps the worst ratio; optionally hypothesis' targeted phase
hill-climbs on ``target(-ratio)``. Phase 2 replays with the same seed a test that fails at
the worst ratio found, so hypothesis' own shrinker minimises the failing instance. Needs
``hypothesis`` (a test dependency of mgc).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from mgc.errors import InvalidArgumentError
from mgc.search.levels import Levels
from mgc.search.verification import RATIO_TOL, Budget, Evaluator

__all__ = ["hypothesis_search"]


class _Found(Exception):
    def __init__(self, levels: Levels, ratio: float):
        super().__init__(f"ratio {ratio}")
        self.levels = levels
        self.ratio = ratio


class _Stop(Exception):
    pass


def hypothesis_search(k: int, m: int, n: int, L: int, density: float, ev: Evaluator,
                      budget: Budget, seed: int, tick: Callable[[float], None],
                      shrink_evaluations: int, targeted: bool) -> tuple[Levels | None, float, bool]:
    """``(worst levels, ratio, shrunk by hypothesis)``; ``(None, inf, False)`` if none rated."""
    try:
        from hypothesis import HealthCheck, Phase, Verbosity, given, settings, target
        from hypothesis import seed as hseed
        from hypothesis import strategies as st
    except ImportError:  # pragma: no cover - hypothesis is a test dependency
        raise InvalidArgumentError("strategy", "hypothesis",
                                   "needs the hypothesis package (pip install hypothesis)") from None

    nonzero = max(1e-9, density)
    zero_weight = max(0.0, 1.0 - nonzero)

    @st.composite
    def instances(draw):
        kk = draw(st.integers(1, k))
        nn = draw(st.integers(1, n))
        robots = []
        for _ in range(kk):
            mj = draw(st.integers(1, m))
            cells = mj * nn
            # 0 first, so shrinking empties entries; the mix follows the density.
            entry = st.integers(0, L) if zero_weight < 0.5 else st.one_of(st.just(0), st.integers(1, L))
            vals = draw(st.lists(entry, min_size=cells, max_size=cells))
            robots.append(np.asarray(vals, dtype=np.int64).reshape(mj, nn))
        return robots

    best: dict[str, Any] = {"levels": None, "ratio": math.inf}
    state = {"threshold": None, "shrink_left": shrink_evaluations, "calls": 0, "improved_at": 0}
    # Hypothesis' targeted phase replays many examples it has seen (answered from the cache,
    # costing no solve): cap the calls too, so a solves budget bounds the time.
    # Its targeted phase also spends long stretches on duplicates near a plateau: stop after
    # ``stall`` calls without improvement (a count, so the search stays reproducible).
    max_calls = None if budget.solves is None else 4 * budget.solves
    stall = max(200, (budget.solves or 4000) // 4) if targeted else math.inf

    def probe(levels):
        threshold = state["threshold"]
        state["calls"] += 1
        if threshold is None:
            if budget.exhausted(ev) or (max_calls is not None and state["calls"] > max_calls) \
                    or state["calls"] - state["improved_at"] > stall:
                raise _Stop()
            r = ev(levels)
        else:
            key_known = len(ev.cache)
            if state["shrink_left"] <= 0:
                r = ev.cached(levels)
                if r is None:
                    return
            else:
                r = ev(levels)
                state["shrink_left"] -= int(len(ev.cache) > key_known)
        if r is None:
            return
        if targeted:
            target(-r, label="minus ratio")
        if threshold is None:
            if r < best["ratio"]:
                best["levels"], best["ratio"] = [lv.copy() for lv in levels], r
                state["improved_at"] = state["calls"]
            tick(best["ratio"])
        elif r <= threshold + RATIO_TOL:
            raise _Found([lv.copy() for lv in levels], r)

    common = dict(deadline=None, database=None, derandomize=False, print_blob=False,
                  report_multiple_bugs=False, verbosity=Verbosity.quiet,
                  suppress_health_check=list(HealthCheck))
    max_examples = budget.solves if budget.solves is not None else 10**6
    phases = [Phase.generate, Phase.target] if targeted else [Phase.generate]
    explore = hseed(seed)(settings(max_examples=max(1, max_examples), phases=phases, **common)(
        given(instances())(probe)))
    try:
        explore()
    except _Stop:
        pass
    if best["levels"] is None:
        return None, math.inf, False
    state["threshold"] = best["ratio"]
    state["calls"] = 0
    replay = hseed(seed)(settings(max_examples=max(1, max_examples),
                                  phases=[*phases, Phase.shrink], **common)(
        given(instances())(probe)))
    try:
        replay()
    except _Found as found:
        return found.levels, found.ratio, True
    return best["levels"], best["ratio"], False  # the replay did not reach it (should not happen)
