"""Structure spaces: chain counts, orbits up to symmetry (checked against brute force), moves."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest

from mgc.errors import InvalidArgumentError
from mgc.search.exact.spaces import Space, _candidate_permutations, chain_options
from mgc.search.exact.structure import permute_mask


@pytest.mark.parametrize("K, r, count", [(4, 1, 15), (4, 2, 50), (4, None, 24), (3, 2, 12)])
def test_chain_options(K, r, count):
    chains = chain_options(K, r)
    assert len(chains) == count == Space(2, K // 2, 1, levels=r).n_chains if K % 2 == 0 else True
    for chain in chains:
        assert all(a & b == a and a != b for a, b in zip(chain, chain[1:]))


def _orbits_by_brute_force(k, m, n, levels):
    chains = chain_options(k * m, levels)
    seen, reps = set(), 0
    for combo in itertools.combinations(chains, n):
        key = tuple(sorted(combo))
        if key in seen:
            continue
        reps += 1
        for new_of in _candidate_permutations(k, m):
            seen.add(tuple(sorted(tuple(permute_mask(mk, new_of) for mk in c) for c in combo)))
    return reps


@pytest.mark.parametrize("k, m, n, levels", [(2, 2, 2, 1), (2, 2, 3, 1), (2, 2, 2, None), (3, 2, 1, 2)])
def test_orbits_match_brute_force(k, m, n, levels):
    full = list(Space(k, m, n, levels=levels, symmetry="full"))
    assert len(full) == _orbits_by_brute_force(k, m, n, levels)
    labelled = list(Space(k, m, n, levels=levels, symmetry="targets"))
    assert len(labelled) == math.comb(len(chain_options(k * m, levels)), n)


def test_random_structures_and_moves_stay_in_the_space():
    rng = np.random.default_rng(0)
    for levels in (1, 2, None):
        space = Space(3, 2, 4, levels=levels)
        cur = space.random(rng)
        for _ in range(200):
            cur = space.neighbour(cur, rng)
            assert len(set(cur)) == 4 and list(cur) == sorted(cur)
            assert all(len(c) == space.chain_length for c in cur)
            space.of_chains(cur)  # a valid structure


def test_enumerable_and_bad_symmetry():
    assert Space(2, 2, 3).enumerable(3000) and not Space(3, 3, 3).enumerable(3000)
    with pytest.raises(InvalidArgumentError):
        Space(2, 2, 2, symmetry="none")
    with pytest.raises(InvalidArgumentError):
        Space(5, 4, 2)
