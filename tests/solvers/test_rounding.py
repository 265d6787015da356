"""lp-round (issue 6): the closed-form expectation, derandomisation, and the 1 - 1/e guarantee.

Instances come from :func:`mgc.testing.instances`; the LP-gap family is built here from its
definition with ``Instance.from_covers`` (and compared with ``mgc.generators``' version).

Tolerance: HiGHS returns the LP solution s to its feasibility tolerance (1e-7), so the
guarantee ``objective >= (1 - 1/e) * LP`` is checked with LP = the certified bound B(w) and a
relative slack of 1e-7; against L(s) itself (the LP value at the s that was rounded) the slack
is 1e-9.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import mgc
from mgc.solvers import rounding
from mgc.solvers.rounding import (ONE_MINUS_INV_E, derandomize, expected_value, guarantee_factor,
                                  lp_round, lp_value)
from mgc.testing import instances

LP_RTOL = 1e-7


def lp_gap_instance(k: int) -> mgc.Instance:
    """k robots x k trajectories; targets = all k-tuples; trajectory a of robot j covers the
    tuples whose j-th entry is a. LP = k^k, OPT = k^k - (k-1)^k."""
    tuples = list(itertools.product(range(k), repeat=k))
    robots = [[{i: 1.0 for i, t in enumerate(tuples) if t[j] == a} for a in range(k)]
              for j in range(k)]
    return mgc.Instance.from_covers(robots, n_targets=len(tuples), name=f"lp-gap-{k}")


def probabilities(inst: mgc.Instance, draw) -> np.ndarray:
    raw = np.array([draw(st.floats(0.0, 1.0)) for _ in range(inst.n_candidates)])
    return raw


def exact_expectation(inst: mgc.Instance, p: np.ndarray) -> float:
    """E[f] under independent rounding, by enumerating every assignment."""
    p = rounding._candidate_probabilities(inst, p)
    total = 0.0
    for a in itertools.product(*(range(int(m)) for m in inst.trajectory_counts)):
        prob = math.prod(p[inst.offsets[j] + a[j]] for j in range(inst.n_robots))
        if prob:
            total += prob * mgc.evaluate(inst, a)
    return total


@st.composite
def instance_and_p(draw):
    inst = draw(instances())
    return inst, probabilities(inst, draw)


@given(instance_and_p())
def test_expected_value_matches_enumeration(case):
    inst, p = case
    assert expected_value(inst, p) == pytest.approx(exact_expectation(inst, p), rel=1e-9, abs=1e-9)


@given(instance_and_p())
def test_derandomize_never_loses_expectation(case):
    inst, p = case
    assignment, trace = derandomize(inst, p)
    f = mgc.evaluate(inst, assignment)
    phi = expected_value(inst, p)
    assert trace["expected_value"] == pytest.approx(phi, rel=1e-9, abs=1e-9)
    assert f >= phi - 1e-9 * max(1.0, phi)
    # Phi tracked step by step ends at the value of the assignment.
    assert trace["final_expectation"] == pytest.approx(f, rel=1e-9, abs=1e-9)


@given(instances())
def test_indicator_expectation_is_the_objective(inst):
    a = [0] * inst.n_robots
    p = np.zeros(inst.n_candidates)
    p[inst.candidates_of(a)] = 1.0
    assert expected_value(inst, p) == pytest.approx(mgc.evaluate(inst, a), abs=1e-12)
    assert lp_value(inst, p) == pytest.approx(mgc.evaluate(inst, a), abs=1e-12)


@given(instance_and_p())
def test_rounding_theorem_for_any_fractional_point(case):
    """Phi(p) >= (1 - (1 - 1/r)^r) L(p) for every p, not only LP solutions."""
    inst, p = case
    assert expected_value(inst, p) >= guarantee_factor(inst) * lp_value(inst, p) - 1e-9


def check_guarantee(inst: mgc.Instance, r: mgc.Result) -> None:
    lp_bound = r.stats["lp_bound"]
    assert r.status is (mgc.Status.OPTIMAL if r.gap <= 1e-9 else mgc.Status.APPROXIMATE)
    assert r.objective >= ONE_MINUS_INV_E * lp_bound * (1 - LP_RTOL) - 1e-12
    assert r.objective >= r.stats["guarantee_factor"] * r.stats["lp_value_of_s"] - 1e-9
    assert r.objective >= r.stats["expected_value"] - 1e-9 * max(1.0, r.objective)
    assert r.stats["lp_value_of_s"] == pytest.approx(lp_bound, rel=LP_RTOL, abs=1e-9)
    assert r.bound >= r.objective
    assert r.certificate is not None
    assert mgc.dual_bound(inst, r.certificate) <= r.bound * (1 + 1e-9) + 1e-9
    assert r.stats["certified_ratio"] == pytest.approx(r.objective / r.bound if r.bound else 1.0)


@given(instances())
def test_lp_round_guarantee_and_optimum(inst):
    r = mgc.solve(inst, method="lp-round")
    check_guarantee(inst, r)
    opt = mgc.solve(inst, method="brute-force").objective
    assert r.objective <= opt + 1e-12
    assert r.bound >= opt - 1e-9
    assert r.objective == mgc.evaluate(inst, r.assignment)


@given(instances(robots=(2, 6), trajectories=(2, 4), targets=(3, 12), weighted=None),
       st.sampled_from(["auto", {}, {"solver": "ipm"}]))
def test_lp_round_guarantee_larger(inst, lp_options):
    check_guarantee(inst, mgc.solve(inst, method="lp-round", lp_options=lp_options))


@pytest.mark.parametrize("k", [2, 3, 4])
@pytest.mark.parametrize("lp_options", ["auto", {}, {"solver": "ipm"}],
                         ids=["auto", "simplex", "ipm"])
def test_lp_gap_family(k, lp_options):
    """The LP is off by exactly 1 - (1-1/k)^k; the rounding must still be optimal here."""
    inst = lp_gap_instance(k)
    r = mgc.solve(inst, method="lp-round", lp_options=lp_options)
    check_guarantee(inst, r)
    lp_value_ = float(k ** k)
    opt = float(k ** k - (k - 1) ** k)
    assert r.bound == pytest.approx(lp_value_, rel=LP_RTOL)
    assert r.objective == opt  # every assignment is optimal in this family
    assert r.stats["guarantee_factor"] == pytest.approx(1 - (1 - 1 / k) ** k)
    # The certified ratio is the family's integrality gap, >= 1 - 1/e.
    assert r.stats["certified_ratio"] == pytest.approx(opt / lp_value_, rel=LP_RTOL)
    assert r.stats["certified_ratio"] >= ONE_MINUS_INV_E


@pytest.mark.parametrize("k,shuffle", [(3, True), (4, False), (4, True)])
def test_lp_gap_generator(k, shuffle):
    from mgc.generators import generate

    inst = generate("lp-gap", k=k, shuffle=shuffle, seed=7)
    r = mgc.solve(inst, method="lp-round")
    check_guarantee(inst, r)
    assert r.objective == k ** k - (k - 1) ** k


def test_guarantee_factor():
    alone = mgc.Instance.from_covers([[{0: 1.0}], [{1: 2.0}]], n_targets=2)
    assert guarantee_factor(alone) == 1.0  # no shared target: independent rounding is exact
    shared = mgc.Instance.from_covers([[{0: 1.0}], [{0: 2.0}], [{0: 0.0}]], n_targets=1)
    assert guarantee_factor(shared) == pytest.approx(0.75)  # zero qualities do not count
    assert guarantee_factor(lp_gap_instance(3)) == pytest.approx(1 - (2 / 3) ** 3)


def test_fractional_lp_is_rounded_well():
    """Two robots, a 'split' LP optimum: rounding must take the integral optimum."""
    # Robot 0: a = {0, 1}, b = {2}; robot 1: c = {0, 1}, d = {3}. OPT = 3 (a + d or b + c).
    inst = mgc.Instance.from_covers([[{0: 1.0, 1: 1.0}, {2: 1.0}], [{0: 1.0, 1: 1.0}, {3: 1.0}]],
                                    n_targets=4)
    r = mgc.solve(inst, method="lp-round")
    assert r.objective == 3.0
    check_guarantee(inst, r)


def test_lp_not_finished_falls_back_to_greedy(monkeypatch):
    """Regression guard for issue 6: a limit keeps an assignment (greedy's), never fails."""
    import mgc.solvers.lp as lp_module

    inst = lp_gap_instance(2)

    def no_lp(instance, *, time_limit=None, options=None):
        return mgc.Result(method="lp", status=mgc.Status.NO_SOLUTION, objective=None,
                          assignment=None, bound=None, message="kTimeLimit", limit="time")

    monkeypatch.setattr(lp_module, "lp", no_lp)
    r = lp_round(inst)
    g = mgc.solve(inst, method="greedy")
    # a heuristic's answer stays approximate; the limit that cut the LP is recorded
    assert r.status is mgc.Status.APPROXIMATE and r.limit == "time"
    assert r.assignment == g.assignment and r.bound == g.bound


def test_bad_probability_vector():
    inst = lp_gap_instance(2)
    with pytest.raises(mgc.InvalidArgumentError, match="s"):
        expected_value(inst, [0.5])


def test_auto_lp_choice():
    from mgc.generators import generate
    from mgc.solvers.lp import (INTERIOR_POINT, PRIMAL_SIMPLEX, SMALL_LP_COLUMNS,
                                choose_lp_options, lp_columns)
    from mgc.solvers.formulation import build

    geo = generate("geometric", k=8, m=9, n=50, seed=1)
    assert choose_lp_options(geo) == {}  # dual simplex on geometric structure
    small = lp_gap_instance(3)
    assert lp_columns(small) == build(small, "assignment").n_vars <= SMALL_LP_COLUMNS
    assert choose_lp_options(small) == PRIMAL_SIMPLEX  # small, unstructured
    large = generate("random", k=60, m=10, n=600, density=0.01, seed=1)
    assert lp_columns(large) == build(large, "assignment").n_vars > SMALL_LP_COLUMNS
    assert choose_lp_options(large) == INTERIOR_POINT
    r = mgc.solve(small, method="lp-round")
    assert r.stats["lp_options"] == PRIMAL_SIMPLEX
    with pytest.raises(mgc.InvalidArgumentError, match="lp_options"):
        mgc.solve(geo, method="lp-round", lp_options="fast")
