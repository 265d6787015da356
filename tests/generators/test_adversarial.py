"""mgc.generators.adversarial: the stated greedy value, optimum and LP value of each family.

The values are checked three ways: by enumeration and a hand-written greedy (independent of
the solvers), by a dual certificate (mgc.dual_bound) for the LP, and against the solvers.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import mgc
from mgc.objective import coverage_of_candidates
from mgc.errors import InvalidArgumentError
from mgc.generators import (disjoint_copies, lp_gap, shuffled, unweighted_trap,
                            weighted_trap)


def enumerate_opt(inst):
    ranges = [range(m) for m in inst.trajectory_counts]
    return max(mgc.evaluate(inst, a) for a in itertools.product(*ranges))


def plain_greedy_values(inst):
    """All values Algorithm 1 can reach, over every tie-breaking (small instances only)."""
    k = inst.n_robots
    results = set()

    def rec(chosen):
        if len(chosen) == k:
            results.add(round(mgc.evaluate(inst, [chosen[j] for j in range(k)]), 9))
            return
        cands = [c for c in range(inst.n_candidates) if int(inst.robot_of[c]) not in chosen]
        base = coverage_of_candidates(
            inst, [inst.candidate(j, x) for j, x in chosen.items()]) if chosen else np.zeros(inst.n_targets)
        gains = mgc.marginal_gains(inst, base, cands)
        best = gains.max()
        for c, g in zip(cands, gains):
            if g >= best - 1e-12:
                j = int(inst.robot_of[c])
                rec({**chosen, j: c - int(inst.offsets[j])})

    rec({})
    return results


FAMILIES = [
    weighted_trap(0.1),
    weighted_trap(0.5, robots=5),
    weighted_trap(0.01, robots=4, shuffle=True, rng=3),
    unweighted_trap(1),
    unweighted_trap(3),
    unweighted_trap(4, robots=3, shuffle=True, rng=1),
    unweighted_trap(2, robots=6),
    lp_gap(1),
    lp_gap(2),
    lp_gap(3),
    lp_gap(3, shuffle=True, rng=2),
]


@pytest.mark.parametrize("inst", FAMILIES, ids=lambda i: i.name + str(i.meta["parameters"].get("shuffle")))
def test_known_values_by_enumeration(inst):
    known = inst.meta["known"]
    assert enumerate_opt(inst) == pytest.approx(known["opt"])
    assert plain_greedy_values(inst) == {round(known["greedy"], 9)}


@pytest.mark.parametrize("inst", FAMILIES, ids=lambda i: i.name + str(i.meta["parameters"].get("shuffle")))
def test_known_values_by_the_solvers(inst):
    known = inst.meta["known"]
    assert mgc.solve(inst, method="greedy").objective == pytest.approx(known["greedy"])
    ilp = mgc.solve(inst, method="ilp")
    assert ilp.is_optimal and ilp.objective == pytest.approx(known["opt"])
    assert mgc.solve(inst, method="lp").bound == pytest.approx(known["lp"], rel=1e-7)


def test_lp_values_by_dual_certificates():
    eps = 0.3
    inst = weighted_trap(eps)
    assert mgc.dual_bound(inst, [1.0, 1.0 - eps]) == pytest.approx(2.0)
    n = 5
    inst = unweighted_trap(n)
    w = np.zeros(inst.n_targets)
    w[:n] = 1.0
    w[n:2 * n] = 1.0 - 1.0 / n
    assert mgc.dual_bound(inst, w) == pytest.approx(2 * n)
    # lp_gap: LP <= total weight k^k, and the uniform fractional solution covers everything.
    for k in range(1, 6):
        inst = lp_gap(k)
        assert inst.total_weight == k ** k == inst.meta["known"]["lp"]
        cov = np.zeros(inst.n_targets)
        np.add.at(cov, inst.indices, inst.data / k)
        assert np.allclose(cov, 1.0)


@pytest.mark.parametrize("k", [4, 5])
def test_lp_gap_every_assignment_is_optimal(k):
    inst = lp_gap(k)
    rng = np.random.default_rng(k)
    want = k ** k - (k - 1) ** k
    for _ in range(20):
        a = rng.integers(0, k, size=k)
        assert mgc.evaluate(inst, a) == want
    assert inst.nnz == k ** (k + 1)


def test_ratios_tend_to_their_limits():
    assert lp_gap(6).meta["known"]["opt"] / 6 ** 6 == pytest.approx(1 - (5 / 6) ** 6)
    for eps in (0.1, 0.001):
        known = weighted_trap(eps, robots=10).meta["known"]
        assert known["greedy"] / known["opt"] == pytest.approx((1 + eps) / 2)
    known = unweighted_trap(100).meta["known"]
    assert known["greedy"] / known["opt"] == pytest.approx(101 / 200)


def test_copies_and_idle_robot():
    inst = weighted_trap(0.2, robots=7)
    assert inst.n_robots == 7 and inst.n_targets == 6
    assert inst.robot_names[-1] == "idle0" and inst.trajectory(6, 0)[0].size == 0
    assert inst.meta["known"] == {"greedy": 3 * 1.2, "opt": 6.0, "lp": 6.0}


def test_disjoint_copies_keeps_target_names_and_values():
    base = unweighted_trap(2)
    tripled = disjoint_copies(base, 3, idle_robots=1)
    assert tripled.n_robots == 7 and tripled.n_targets == 3 * base.n_targets
    assert tripled.target_names[:2] == ("t1.0", "t2.0")
    assert enumerate_opt(tripled) == 3 * enumerate_opt(base)


def test_shuffled_is_a_relabelling():
    base = unweighted_trap(3, robots=4)
    gen = np.random.default_rng(0)
    other = shuffled(base, gen)
    assert other.content_hash != base.content_hash
    assert sorted(other.robot_names) == sorted(base.robot_names)
    assert sorted(other.target_names) == sorted(base.target_names)
    assert sorted(other.data.tolist()) == sorted(base.data.tolist())
    assert enumerate_opt(other) == enumerate_opt(base)


def test_deterministic_bytes_with_shuffle():
    a = mgc.dumps(unweighted_trap(3, robots=5, shuffle=True, rng=9))
    assert a == mgc.dumps(unweighted_trap(3, robots=5, shuffle=True, rng=9))
    assert a != mgc.dumps(unweighted_trap(3, robots=5, shuffle=True, rng=10))


@pytest.mark.parametrize("call, field", [
    (lambda: weighted_trap(0.0), "eps"),
    (lambda: weighted_trap(-0.1), "eps"),
    (lambda: weighted_trap(1.0), "eps"),
    (lambda: weighted_trap(0.1, robots=1), "robots"),
    (lambda: weighted_trap(0.1, shuffle="yes"), "shuffle"),
    (lambda: unweighted_trap(0), "n"),
    (lambda: unweighted_trap(-2), "n"),
    (lambda: unweighted_trap(2, robots=0), "robots"),
    (lambda: lp_gap(0), "k"),
    (lambda: lp_gap(8), "k"),
    (lambda: disjoint_copies(lp_gap(2), 0), "copies"),
])
def test_bad_parameters(call, field):
    with pytest.raises(InvalidArgumentError) as info:
        call()
    assert info.value.field == field
