"""The symbolic runs: for any weights, exactly one enumerated path's conditions hold, and its
final assignment is what mgc's method returns (greedy, lazy-greedy, local search, the
non-oblivious search, the rounding at a fixed LP point)."""

from __future__ import annotations

import numpy as np
import pytest

import mgc
from mgc.search.exact import paths as P
from mgc.search.exact.structure import Structure
from mgc.search.exact.system import System
from mgc.solvers.rounding import derandomize

from .conftest import random_cases

CASES = random_cases(25, seed=3)


def _holds(system: System, d: np.ndarray) -> bool:
    weak = all(r[: d.size] @ d >= -1e-9 for r in system.weak)
    strict = all(r[: d.size] @ d > 1e-9 for r in system.strict)
    return weak and strict


def _leaves_holding(gen, system, d):
    return [leaf for leaf in gen if _holds(system, d)]


@pytest.mark.parametrize("S, d", CASES)
def test_greedy_path_is_mgc_greedy(S, d):
    if not d.any():
        return
    inst = S.instance(d)
    system = System(S.n_elements)
    hits = _leaves_holding(P.greedy_paths(S, system, mode="index"), system, d)
    assert len(hits) == 1
    assignment, order = hits[0]
    g = mgc.solve(inst, method="greedy")
    assert g.assignment == assignment and list(order) == g.stats["order"]
    assert mgc.solve(inst, method="lazy-greedy").assignment == assignment


@pytest.mark.parametrize("S, d", CASES[:15])
@pytest.mark.parametrize("method", ["local-search", "non-oblivious-local-search"])
def test_local_search_path_is_mgc_local_search(S, d, method):
    if not d.any():
        return
    inst = S.instance(d)
    alpha = P.fw_alpha(S.k) if method.startswith("non") else None
    system = System(S.n_elements)
    finals = []
    for g_assign, _ in P.greedy_paths(S, system, mode="index"):
        if _holds(system, d):
            finals += _leaves_holding(P.local_search_paths(S, system, g_assign, alpha=alpha), system, d)
    assert len(finals) == 1
    assert mgc.solve(inst, method=method).assignment == finals[0]


def test_adversarial_greedy_is_realised_by_relabelling():
    # robot 0: {b}; robot 1: {a} or {b}. mgc's greedy takes robot 0 first (2 = OPT); the
    # adversary lets robot 1 take {b} first (a tie), and then robot 0 adds nothing: 1.
    S = Structure((1, 2), ((0b010,), (0b101,)))
    d = np.ones(2)
    assert mgc.solve(S.instance(d), method="greedy").objective == 2
    system = System(S.n_elements)
    leaves = list(P.greedy_paths(S, system, mode="adversary"))
    assert ((0, 1), (1, 0)) in leaves
    R, new_of, assignment = P.canonical_labels(S, (0, 1), (1, 0))
    g = mgc.solve(R.instance(d), method="greedy")
    assert g.assignment == assignment and g.stats["order"] == [0, 1] and g.objective == 1


@pytest.mark.parametrize("S, d", CASES[:10])
def test_rounding_path_is_mgc_rounding(S, d):
    """At a fixed point s, the strict path that holds is derandomize's choice."""
    if not d.any():
        return
    inst = S.instance(d)
    rng = np.random.default_rng(0)
    s = rng.random(S.n_candidates) + 0.1
    s /= np.repeat(np.add.reduceat(s, S.offsets[:-1]), S.counts)
    system = System(S.n_elements)
    hits = _leaves_holding(P.lp_round_paths(S, system, s), system, d)
    assignment, _ = derandomize(inst, s)
    assert len(hits) <= 1  # ties (no strict path) are outside the modelled class
    if hits:
        assert hits[0] == tuple(int(a) for a in assignment)
