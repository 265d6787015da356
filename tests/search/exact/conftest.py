"""Random structures with random integer weights (exact arithmetic) for the exact-model tests."""

from __future__ import annotations

import numpy as np

from mgc.search.exact.spaces import Space

#: (k, m, n, levels) of the random cases: one-level and any-level targets, uneven shapes.
SHAPES = [(2, 2, 3, 1), (2, 2, 2, None), (3, 2, 3, 1), (2, 3, 2, 2), (3, 2, 2, None)]


def random_cases(count: int, seed: int = 0, top: int = 3):
    """``count`` (structure, integer weights) pairs, deterministic."""
    rng = np.random.default_rng(seed)
    out = []
    for i in range(count):
        k, m, n, levels = SHAPES[i % len(SHAPES)]
        space = Space(k, m, n, levels=levels)
        S = space.of_chains(space.random(rng))
        d = rng.integers(0, top + 1, S.n_elements).astype(float)
        d[rng.random(S.n_elements) < 0.4] = 0.0
        out.append((S, d))
    return out
