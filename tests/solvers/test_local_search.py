"""local-search and non-oblivious-local-search (issue 6).

Oracles: brute force (every assignment) on :func:`mgc.testing.instances`; the potential g is
recomputed from its definition (sorted qualities per target) for every swap.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import mgc
from mgc.solvers.local_search import improvement_threshold as tie_tolerance
from mgc.solvers.local_search import (_insertion_gains, fw_weights, local_search,
                                      non_oblivious_local_search, potential)
from mgc.testing import instance_and_assignment, instances

ONE_MINUS_INV_E = 1 - math.exp(-1)


def swaps(inst, a):
    for j in range(inst.n_robots):
        for x in range(inst.n_trajectories(j)):
            if x != a[j]:
                b = list(a)
                b[j] = x
                yield b


def is_local_optimum(inst, a, value) -> bool:
    tau = tie_tolerance(inst)
    here = value(inst, a)
    return all(value(inst, b) <= here + tau + 1e-12 for b in swaps(inst, a))


def g_definition(inst, a) -> float:
    """g(sigma) = sum_i sum_t beta_t v_(t)(i), straight from the definition."""
    beta = fw_weights(inst.n_robots)
    dense = inst.qualities.toarray()
    rows = inst.candidates_of(a)
    total = 0.0
    for i in range(inst.n_targets):
        v = sorted(dense[rows, i], reverse=True)
        total += sum(b * q for b, q in zip(beta, v))
    return total


# ------------------------------------------------------------------ the weights and potential
def test_fw_weights():
    beta = fw_weights(12)
    assert beta[0] == pytest.approx(1 - 1 / math.e, abs=1e-15)
    assert beta[1] == pytest.approx(1 - 2 / math.e, abs=1e-15)
    for t in range(1, 6):  # the paper's recurrence, where it is still numerically sound
        assert beta[t] == pytest.approx(t * beta[t - 1] - 1 / math.e, abs=1e-12)
    assert np.all(beta > 0) and np.all(np.diff(beta) < 0)
    # beta_t = (1/e) int_0^1 e^p (1-p)^(t-1) dp, by the trapezoid rule on a fine grid
    p = np.linspace(0.0, 1.0, 200001)
    for t in (1, 3, 10):
        y = np.exp(p) * (1 - p) ** (t - 1)
        integral = float(np.sum((y[1:] + y[:-1]) / 2) * (p[1] - p[0]))
        assert beta[t - 1] == pytest.approx(integral / math.e, rel=1e-8)


@given(instance_and_assignment())
def test_potential_definition(case):
    inst, a = case
    assert potential(inst, a) == pytest.approx(g_definition(inst, a), abs=1e-12)
    assert potential(inst, a, [1.0]) == pytest.approx(mgc.evaluate(inst, a), abs=1e-12)


@given(instance_and_assignment())
def test_insertion_gains_are_potential_differences(case):
    inst, a = case
    k = inst.n_robots
    beta = fw_weights(k + 1)
    dbeta = np.append(beta[1:] - beta[:-1], -beta[-1])
    mask = np.zeros(inst.n_candidates, dtype=bool)
    mask[inst.candidates_of(a)] = True
    for j in range(k):
        gains = _insertion_gains(inst, mask, j, beta, dbeta)
        for x in range(inst.n_trajectories(j)):
            b = list(a)
            b[j] = x
            assert gains[x] - gains[a[j]] == pytest.approx(
                potential(inst, b) - potential(inst, a), abs=1e-9)


# ------------------------------------------------------------------ oblivious local search
@given(instances(), st.sampled_from(["first", "best"]))
def test_local_search_contract(inst, strategy):
    g = mgc.solve(inst, method="greedy")
    r = mgc.solve(inst, method="local-search", strategy=strategy)
    opt = mgc.solve(inst, method="brute-force").objective
    assert r.objective >= g.objective  # at least its start
    assert r.objective <= opt + 1e-12
    assert opt <= r.bound + 1e-9
    assert r.bound <= g.bound + 1e-12  # never looser than greedy's
    assert r.stats["local_optimum"]
    assert is_local_optimum(inst, r.assignment, mgc.evaluate)
    # At a swap-local optimum, OPT <= B(cov) <= 2 f + k tau (the 1/2 certificate).
    assert r.stats["coverage_bound"] <= 2 * r.objective + inst.n_robots * tie_tolerance(inst) + 1e-9
    assert r.objective >= opt / 2 - 1e-9


@given(instance_and_assignment(), st.sampled_from(["first", "best"]))
def test_local_search_from_any_start(case, strategy):
    inst, a = case
    r = local_search(inst, start=list(a), strategy=strategy)
    assert r.objective >= mgc.evaluate(inst, a)
    assert is_local_optimum(inst, r.assignment, mgc.evaluate)
    assert r.stats["start"] == "assignment"
    cov = mgc.coverage(inst, r.assignment)
    assert r.bound == pytest.approx(max(mgc.dual_bound(inst, cov), r.objective))


def test_weighted_trap_is_escaped():
    """Greedy's tight example (greedy = OPT/2 + eps): one swap reaches the optimum."""
    from mgc.generators import generate

    inst = generate("weighted-trap", eps=0.1, seed=0)
    known = inst.meta["known"]
    g = mgc.solve(inst, method="greedy")
    assert g.objective == pytest.approx(known["greedy"])
    for strategy in ("first", "best"):
        r = mgc.solve(inst, method="local-search", strategy=strategy)
        assert r.objective == pytest.approx(known["opt"])


def test_pass_cap_and_start_result():
    from mgc.generators import generate

    inst = generate("weighted-trap", eps=0.1, robots=6, seed=0)
    g = mgc.solve(inst, method="greedy")
    r0 = local_search(inst, max_passes=0)
    assert r0.assignment == g.assignment and r0.limit == "passes"
    assert not r0.stats["local_optimum"]
    r1 = local_search(inst, strategy="best", max_passes=1)
    assert r1.stats["moves"] <= 1 and r1.objective >= g.objective
    # A Result as start: used as a start only; its bound is not taken over.
    fake = g.replace(bound=0.0, certificate=None)
    r2 = local_search(inst, start=fake)
    assert r2.bound >= r2.objective and r2.stats["start"] == "a greedy result"


def test_lp_round_start():
    from mgc.generators import generate

    inst = generate("random", k=6, m=4, n=20, density=0.3, seed=3)
    lr = mgc.solve(inst, method="lp-round")
    r = mgc.solve(inst, method="local-search", start="lp-round")
    assert r.objective >= lr.objective
    assert r.bound <= lr.bound + 1e-12


@pytest.mark.parametrize("bad", [{"strategy": "steepest"}, {"max_passes": -1},
                                 {"max_passes": 1.5}, {"start": "ilp"}, {"start": [0, 0, 0]},
                                 {"start": [5]}])
def test_bad_options(bad):
    inst = mgc.Instance.from_covers([[{0: 1.0}, {1: 1.0}]], n_targets=2)
    for method in ("local-search", "non-oblivious-local-search"):
        with pytest.raises(mgc.InvalidArgumentError, match=next(iter(bad))):
            mgc.solve(inst, method=method, **bad)


# ------------------------------------------------------------------ non-oblivious
@given(instances(robots=(2, 4), trajectories=(2, 3), targets=(1, 6), weighted=None))
def test_every_g_local_optimum_is_a_1_minus_1_over_e_approximation(inst):
    """The Filmus-Ward locality ratio, checked exhaustively: every assignment that no swap
    improves in g has f >= (1 - 1/e) OPT."""
    space = list(itertools.product(*(range(int(m)) for m in inst.trajectory_counts)))
    f = {a: mgc.evaluate(inst, a) for a in space}
    g = {a: potential(inst, a) for a in space}
    opt = max(f.values())
    for a in space:
        if all(g[tuple(b)] <= g[a] + 1e-12 for b in swaps(inst, a)):
            assert f[a] >= ONE_MINUS_INV_E * opt - 1e-9


@given(instances(), st.sampled_from(["first", "best"]), st.booleans())
def test_non_oblivious_contract(inst, strategy, polish):
    r = mgc.solve(inst, method="non-oblivious-local-search", strategy=strategy, polish=polish)
    opt = mgc.solve(inst, method="brute-force").objective
    assert r.objective <= opt + 1e-12 and opt <= r.bound + 1e-9
    assert r.stats["local_optimum"]
    if polish:
        assert r.objective >= r.stats["objective_before_polish"]
        assert is_local_optimum(inst, r.assignment, mgc.evaluate)
    else:
        assert is_local_optimum(inst, r.assignment, potential)
        assert r.stats["potential_final"] >= r.stats["potential_start"] - 1e-12
    assert r.objective >= ONE_MINUS_INV_E * opt - 1e-9


def test_non_oblivious_escapes_an_oblivious_local_optimum():
    """Robot 0: {t0} or {t1}; robot 1: {} or {t0}. From (0, 0), f = 1 = OPT / 2 and no swap
    raises f (each one keeps f = 1), so oblivious search is stuck. The potential rewards
    covering t0 twice (beta_2 > 0): robot 1 moves to t0, then robot 0 to t1: f = 2 = OPT."""
    inst = mgc.Instance.from_covers([[{0: 1.0}, {1: 1.0}], [{}, {0: 1.0}]], n_targets=2)
    assert is_local_optimum(inst, [0, 0], mgc.evaluate)
    assert local_search(inst, start=[0, 0]).objective == 1.0
    r = non_oblivious_local_search(inst, start=[0, 0])
    assert r.objective == 2.0 and r.assignment == (1, 1) and r.stats["moves"] == 2
