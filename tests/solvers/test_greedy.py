"""Greedy: Algorithm 1 exactly (the exact tie rule), every engine and lazy greedy agree with
the literal transcription in exact arithmetic, the 1/2 guarantee (exactly) and its bound."""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import mgc
from mgc.testing import instances

from literal_algorithm1 import algorithm1, exact_optimum, exact_value  # on sys.path: conftest

ENGINES = ("numba", "numpy", "python")


def integer_instances():
    """Small integer qualities: exact arithmetic, many ties (the tie rule is exercised)."""
    return st.builds(
        lambda arr: mgc.Instance.from_dense(arr),
        st.integers(1, 4).flatmap(lambda k: st.integers(1, 3).flatmap(lambda m: st.integers(0, 5).flatmap(
            lambda n: st.lists(st.lists(st.lists(st.integers(0, 3), min_size=n, max_size=n),
                                        min_size=m, max_size=m), min_size=k, max_size=k)))),
    )


@st.composite
def near_tie_instances(draw):
    """An instance in which some qualities are nudged by 1 ulp or 1e-12 relative, so that
    marginal gains differ by far less than any fixed tolerance (or tie exactly)."""
    inst = draw(instances(robots=(1, 4), trajectories=(1, 4), targets=(1, 6)))
    data = np.array(inst.data)
    if data.size:
        picks = draw(st.lists(st.integers(0, data.size - 1), max_size=4))
        for e in picks:
            how = draw(st.sampled_from(["ulp+", "ulp-", "1e-12", "-1e-12"]))
            if how == "ulp+":
                data[e] = np.nextafter(data[e], np.inf)
            elif how == "ulp-":
                data[e] = np.nextafter(data[e], 0.0)
            else:
                data[e] = data[e] * (1.0 + float(how))
    return mgc.Instance.from_csr(inst.indptr, inst.indices, data, inst.offsets, inst.n_targets)


#: Scales from 1e-300 up (decimal: the scaled qualities are new floats, not the old ones
#: with another exponent); ``None``: the qualities scaled to sum to 1.5e299 (at most 7.5e299
#: after the copies below), near the 1e300 an instance may hold
#: (:data:`mgc.instance.MAX_TOTAL_QUALITY`).
SCALES = (1e-300, 3.7e-150, 1e-20, 1.0, 7.1e19, 1e150, None)


@st.composite
def scaled_near_tie_instances(draw):
    """Near ties at an extreme scale: qualities times a scale in 1e-300..1e300 (:data:`SCALES`),
    then entries nudged at that scale by 1 ulp down or 1e-12 relative down, or up where the
    total allows, or set equal to another entry (an exact tie of single terms)."""
    inst = draw(instances(robots=(1, 4), trajectories=(1, 4), targets=(1, 6)))
    scale = draw(st.sampled_from(SCALES))
    data = np.array(inst.data)
    if scale is None:
        scale = 1.5e299 / data.sum() if data.sum() > 0 else 1e299
    data = data * scale
    if data.size:
        picks = draw(st.lists(st.integers(0, data.size - 1), max_size=4))
        for e in picks:
            how = draw(st.sampled_from(["ulp+", "ulp-", "1e-12", "-1e-12", "copy"]))
            if how == "ulp+":
                data[e] = np.nextafter(data[e], np.inf)
            elif how == "ulp-":
                data[e] = np.nextafter(data[e], 0.0)
            elif how == "copy":
                data[e] = data[draw(st.integers(0, data.size - 1))]
            else:
                data[e] = data[e] * (1.0 + float(how))
    return mgc.Instance.from_csr(inst.indptr, inst.indices, data, inst.offsets, inst.n_targets)


def _all_agree(inst):
    sigma = algorithm1(inst)
    for engine in ENGINES:
        assert list(mgc.solve(inst, method="greedy", engine=engine).assignment) == sigma, engine
    assert list(mgc.solve(inst, method="lazy-greedy").assignment) == sigma
    return sigma


@given(integer_instances())
def test_matches_literal_transcription_exact_ties(inst):
    _all_agree(inst)


@given(instances())
def test_matches_literal_transcription(inst):
    sigma = _all_agree(inst)
    g = mgc.solve(inst, method="greedy")
    assert g.objective == mgc.solve(inst, method="lazy-greedy").objective == mgc.evaluate(inst, sigma)


@given(near_tie_instances())
def test_matches_literal_transcription_near_ties(inst):
    """Issue 15: with a tolerance of 1e-10 W, greedy and lazy-greedy disagreed on 1,268 of
    20,443 crafted tie cases. With the exact rule they agree with exact arithmetic."""
    _all_agree(inst)


def test_one_ulp_decides():
    """Gains 1 ulp apart: the larger wins although it belongs to a later robot."""
    one_plus = math.nextafter(1.0, 2.0)
    inst = mgc.Instance.from_covers([[{0: 1.0}], [{1: one_plus}]], n_targets=2)
    for engine in ENGINES:
        assert mgc.solve(inst, method="greedy", engine=engine).stats["order"] == [1, 0]
    assert mgc.solve(inst, method="lazy-greedy").stats["order"] == [1, 0]


@pytest.mark.parametrize("W", [2.0, 1e6, 1e12])
def test_relative_1e_12_decides_at_every_weight(W):
    """Robot 2 alone sees a target of weight W (so the old tolerance 1e-10 W was large); in
    round 2, gains 1 and 1 + 1e-12 must not count as a tie."""
    inst = mgc.Instance.from_covers([[{0: 1.0}], [{1: 1.0 + 1e-12}], [{2: W}]], n_targets=3)
    for engine in ENGINES:
        assert mgc.solve(inst, method="greedy", engine=engine).stats["order"][1] == 1
    assert mgc.solve(inst, method="lazy-greedy").stats["order"][1] == 1


def test_equal_sums_in_different_orders_are_a_tie():
    """1 + 2^-53 + 2^-53 summed left to right rounds to 1; the other order gives 1 + 2^-52.
    Exactly they are equal: a tie, so the lower robot wins."""
    tiny = 2.0 ** -53
    assert (1.0 + tiny) + tiny != (tiny + tiny) + 1.0
    inst = mgc.Instance.from_covers([[{0: 1.0, 1: tiny, 2: tiny}], [{3: tiny, 4: tiny, 5: 1.0}]],
                                    n_targets=6)
    for engine in ENGINES:
        assert mgc.solve(inst, method="greedy", engine=engine).stats["order"] == [0, 1]
    assert mgc.solve(inst, method="lazy-greedy").stats["order"] == [0, 1]
    assert algorithm1(inst) == [0, 0]


@given(scaled_near_tie_instances())
def test_matches_literal_transcription_near_ties_at_extreme_scales(inst):
    """Issue 21 (greedy at speed): the float fast path (gains with error bounds, exact
    comparisons only where the intervals overlap) picks what exact arithmetic picks, with
    qualities from 1e-300 to 1e300; the bound stays proven there."""
    _all_agree(inst)
    opt = exact_optimum(inst)
    r = mgc.solve(inst, method="greedy")
    assert 2 * exact_value(inst, r.assignment) >= opt and Fraction(r.bound) >= opt


@pytest.mark.parametrize("scale", [2.0 ** -997, 2.0 ** -500, 1.0, 2.0 ** 500, 2.0 ** 994])
def test_ulp_and_order_ties_at_extreme_scales(scale):
    """At binary scales from ~1e-300 to ~1e300 (the tiny terms then subnormal at the low
    end): gains 1 ulp apart are decided by the ulp, and equal exact sums formed in different
    orders (floats that differ) are a tie, on every engine."""
    one, one_plus, tiny = scale, math.nextafter(scale, math.inf), 2.0 ** -53 * scale
    assert (one + tiny) + tiny != (tiny + tiny) + one
    ulp = mgc.Instance.from_covers([[{0: one}], [{1: one_plus}], [{2: one}]], n_targets=3)
    order = mgc.Instance.from_covers([[{0: one, 1: tiny, 2: tiny}], [{3: tiny, 4: tiny, 5: one}]],
                                     n_targets=6)
    for engine in ENGINES:
        assert mgc.solve(ulp, method="greedy", engine=engine).stats["order"] == [1, 0, 2]
        assert mgc.solve(order, method="greedy", engine=engine).stats["order"] == [0, 1]
    assert algorithm1(ulp) == [0, 0, 0] and algorithm1(order) == [0, 0]
    _all_agree(ulp), _all_agree(order)


def test_zero_gains_tie_without_an_exact_comparison():
    """Once every target is covered to the full, every open candidate's fresh float gain is
    exactly 0 (a float sum of terms (q - cov)^+ >= 0 is 0 iff every term is, and fl(q - cov)
    is 0 iff q == cov), so the numpy rounds and lazy greedy take the lowest index without an
    exact comparison; the positive tie of the first round still takes them. Same assignment
    as the literal transcription."""
    q = 0.1  # off the exact grid: ties are decided by exact comparisons
    inst = mgc.Instance.from_covers([[{0: q}, {0: q}, {0: q}] for _ in range(4)], n_targets=1)
    assert inst.exact_grid == 0
    sigma = _all_agree(inst)
    assert sigma == [0, 0, 0, 0]
    # round 1: 11 candidates tie with gain 0.1 (11 comparisons); rounds 2-4: all gains 0
    assert mgc.solve(inst, method="greedy", engine="numpy").stats["exact_comparisons"] == 11


def _trap(dummies: int, rel: float = 0.99e-10) -> tuple[mgc.Instance, float]:
    """Issue 15's trap: robot 0 has {a: 1 - d}, {b: 1} and `dummies` candidates each covering
    one dummy target of weight 1; robot 1 has {a: 1 - d}. d = rel (M + 1) is below the old
    tolerance 1e-10 W, which took a (ratio 0.4999975 at M = 100,000)."""
    d = rel * (dummies + 1)
    robot0 = [{0: 1 - d}, {1: 1.0}] + [{2 + i: 1.0} for i in range(dummies)]
    return mgc.Instance.from_covers([robot0, [{0: 1 - d}]], n_targets=dummies + 2), d


@pytest.mark.parametrize("dummies", [10, 1000, pytest.param(100_000, marks=pytest.mark.slow)])
def test_large_weight_near_tie_trap(dummies):
    inst, d = _trap(dummies)
    opt = 2 - d  # robot 0 on b (or a dummy), robot 1 on a
    for method, kw in [("greedy", {"engine": e}) for e in ("numba", "numpy")] + [("lazy-greedy", {})]:
        r = mgc.solve(inst, method=method, **kw)
        assert r.assignment == (1, 0), method
        assert r.objective / opt >= 0.5 and r.objective == pytest.approx(opt, rel=1e-15)
        assert r.bound >= opt


@given(instances())
def test_engines_agree(inst):
    fast = mgc.solve(inst, method="greedy", engine="numba")
    slow = mgc.solve(inst, method="greedy", engine="python")
    vec = mgc.solve(inst, method="greedy", engine="numpy")
    assert fast.assignment == slow.assignment == vec.assignment
    # the same kernel compiled and interpreted: the same floats
    assert fast.bound == slow.bound and fast.stats["prefix_bounds"] == slow.stats["prefix_bounds"]
    assert vec.bound == pytest.approx(fast.bound, rel=1e-12, abs=1e-300)


@given(st.one_of(instances(), near_tie_instances(), integer_instances()))
def test_half_guarantee_and_bounds(inst):
    """In exact arithmetic on the float data: 2 f(G) >= OPT with no slack, and the bound
    (rounded up) is at least OPT."""
    opt = exact_optimum(inst)
    for method in ("greedy", "lazy-greedy"):
        r = mgc.solve(inst, method=method)
        value = exact_value(inst, r.assignment)
        assert r.status is (mgc.Status.OPTIMAL if r.gap <= 1e-9 else mgc.Status.APPROXIMATE)
        assert 2 * value >= opt                # exactly, no slack
        assert Fraction(r.bound) >= opt        # proven: no rounding slack needed
        assert r.bound <= 2 * r.objective * (1 + 1e-13) + 1e-300
        if r.certificate is not None:
            assert mgc.dual_bound(inst, r.certificate) <= r.bound * (1 + 1e-13)


def test_all_prefix_bound_at_least_as_tight_as_lazy():
    inst = mgc.load(__import__("pathlib").Path(__file__).parents[2] / "instances/examples/example-8x9x50.json")
    g, lazy = mgc.solve(inst, method="greedy"), mgc.solve(inst, method="lazy-greedy")
    assert g.assignment == lazy.assignment
    assert g.bound <= lazy.bound * (1 + 1e-13)
    assert len(g.stats["prefix_bounds"]) == inst.n_robots + 1


@pytest.mark.parametrize("eps", [1e-6, 0.01, 0.5])
def test_tight_family(eps):
    # robot 0 chooses {a: 1+eps} or {b: 1}; robot 1 has only {a: 1}
    inst = mgc.Instance.from_covers([[{0: 1 + eps}, {1: 1.0}], [{0: 1.0}]], n_targets=2)
    g = mgc.solve(inst, method="greedy")
    assert g.assignment == (0, 0)
    assert g.objective == pytest.approx(1 + eps)
    assert mgc.solve(inst, method="ilp").objective == pytest.approx(2.0)
    assert mgc.solve(inst, method="brute-force").objective == pytest.approx(2.0)


def test_tie_rule_lowest_robot_then_trajectory():
    inst = mgc.Instance.from_covers([[{0: 1.0}, {1: 1.0}], [{2: 1.0}, {3: 1.0}]], n_targets=4)
    g = mgc.solve(inst, method="greedy")
    assert g.stats["order"] == [0, 1] and g.assignment == (0, 0)


def test_no_targets_and_single_robot():
    inst = mgc.Instance.from_dense([np.zeros((3, 0)), np.zeros((1, 0))])
    for engine in ENGINES:
        r = mgc.solve(inst, method="greedy", engine=engine)
        assert r.objective == 0.0 and r.bound == 0.0 and r.assignment == (0, 0)
    one = mgc.Instance.from_covers([[{0: 1.0}, {0: 2.0, 1: 0.5}]], n_targets=2)
    r = mgc.solve(one, method="greedy")
    assert r.assignment == (1,) and r.bound == pytest.approx(2.5, rel=1e-15) and r.objective == 2.5
    assert r.status is mgc.Status.OPTIMAL


def test_auto_engine_choice_depends_on_the_instance_only():
    """The same instance gets the same engine (and so the same bound) in every process."""
    from mgc.generators import random_instance
    from mgc.solvers import greedy as module

    small = mgc.Instance.from_covers([[{0: 1.0}]], n_targets=1)
    large = random_instance(100, 9, 1000, density=0.01, rng=0)
    assert module.resolve_engine(small, "auto") == "numpy"
    assert module.resolve_engine(large, "auto") == "numba"
    assert module.resolve_engine(small, "numba") == "numba"
    with pytest.raises(mgc.InvalidArgumentError, match="engine"):
        module.resolve_engine(small, "fortran")
