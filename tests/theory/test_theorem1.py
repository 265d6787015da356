"""Tests of mgc.theory.theorem1: the construction for every k >= 3, its quantities, the verifier."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from mgc.errors import InvalidArgumentError
from mgc.theory import theorem1 as T1
from mgc.theory.geometry import group_quality

alphas = st.floats(1e-3, 1.0)
betas = st.floats(1e-3, 50.0)
phis = st.floats(0.05, 1.5)
zmins = st.floats(0.05, 10.0)
robots = st.integers(3, 7)


def test_paper_case_matches_the_papers_formulas():
    inst = T1.construct(0.5, 2.0, margin=0.25)
    assert inst.d12 == pytest.approx(1.25 * math.sqrt(2) / 0.5)
    assert inst.d12 > T1.paper_d12_bound(0.5)
    assert inst.tau == pytest.approx(2 * inst.d12 / 0.5)
    assert inst.q_star_tau == pytest.approx(math.sqrt(2) / inst.d12)
    assert inst.d23 == pytest.approx(1.25 * T1.paper_d23_bound(0.5, 2.0, inst.d12))
    assert T1.d23_lower_bound(0.5, 2.0, inst.d12) == pytest.approx(
        T1.paper_d23_bound(0.5, 2.0, inst.d12))
    assert inst.initial_positions == (0.0, inst.d12, inst.d12 + inst.d23, inst.d12 + inst.d23)
    assert inst.velocities == (0.0, 0.0, 0.0, 1.0)
    assert inst.k == 3 and inst.n == 4 and inst.spacing is None


def test_alpha_near_one_needs_the_regime_condition():
    # the paper's d12 > sqrt(2)/alpha alone would allow d12 < 2, where Q* != sqrt(2)/d12
    inst = T1.construct(1.0, 1.0, margin=0.01)
    assert inst.d12 == pytest.approx(1.01 * 2.0)
    assert inst.in_paper_regime
    below = T1.LineInstance(1.0, 1.0, d12=1.5, d23=100.0)
    assert not below.in_paper_regime
    assert below.q_late == pytest.approx(0.8)
    v = T1.verify_theorem1(below)
    assert not v.step("paper_closed_form").holds
    assert v.ok  # with alpha = 1 the general form g(d12) still makes every step work


def test_small_beta_needs_d23_at_least_d12():
    # paper's d23 bound alone: alpha = 1, beta = 0.01, d12 = 4 gives d23 < d12
    assert T1.paper_d23_bound(1.0, 0.01, 4.0) < 4.0
    inst = T1.construct(1.0, 0.01, margin=1.0, matched_speed=False)
    assert inst.d23 == pytest.approx(2.0 * inst.d12)
    assert T1.verify_theorem1(inst).ok
    bad = T1.LineInstance(1.0, 0.01, d12=4.0, d23=1.01 * T1.paper_d23_bound(1.0, 0.01, 4.0))
    assert bad.d23 < bad.d12
    v = T1.verify_theorem1(bad)
    assert not v.ok
    assert {c.name for c in v.failures} >= {"d23_ge_d12", "q_star_late"}


def test_matched_speed_is_the_beta_one_instance_with_time_stretched():
    for alpha in (0.2, 0.7):
        one = T1.construct(alpha, 1.0)
        slow = T1.construct(alpha, 0.25)
        assert slow.u == pytest.approx(0.25) and one.u == 1.0
        assert slow.d12 == pytest.approx(one.d12) and slow.d23 == pytest.approx(one.d23)
        assert slow.tau == pytest.approx(4 * one.tau)
        assert slow.max_travel == pytest.approx(one.max_travel)
        paper = T1.construct(alpha, 0.25, matched_speed=False)
        assert paper.u == 1.0 and paper.d23 < slow.d23
        assert T1.verify_theorem1(paper, samples=30).ok and T1.verify_theorem1(slow, samples=30).ok


@given(alphas, betas, zmins, phis, st.floats(1e-3, 2.0), st.floats(0.1, 10.0), robots,
       st.booleans())
def test_construction_verifies_for_all_parameters(alpha, beta, z_min, phi, margin, v, k,
                                                  matched):
    inst = T1.construct(alpha, beta, z_min=z_min, phi=phi, margin=margin, v=v, k=k,
                        matched_speed=matched)
    ver = T1.verify_theorem1(inst, samples=20)
    assert ver.ok, [str(c) for c in ver.failures]
    assert inst.in_paper_regime and inst.n == k + 1
    assert inst.q_star_0 == pytest.approx(1 / z_min)
    assert inst.q_star_tau == pytest.approx(2 * math.sin(phi) / inst.d12, rel=1e-12)
    assert inst.tau == pytest.approx(2 * inst.d12 / (alpha * inst.u))
    assert inst.required_travel > inst.max_travel
    assert inst.u <= inst.v and (inst.u == inst.v or inst.u == pytest.approx(beta * v))
    if k > 3:
        assert inst.far_gap > inst.reach_0 + inst.max_travel + inst.reach_tau
        assert inst.spacing > 2 * inst.reach_0 and inst.spacing > inst.d12


@given(alphas, betas, zmins, phis, robots)
def test_closed_form_of_q_star_over_time(alpha, beta, z_min, phi, k):
    inst = T1.construct(alpha, beta, z_min=z_min, phi=phi, k=k)
    for t in (0.0, 0.3 * inst.t_switch, inst.t_switch, inst.t_sep, inst.tau, 3 * inst.tau):
        assert inst.q_star(t) == pytest.approx(inst.q_star_closed_form(t), rel=1e-12)


def test_far_targets_sit_left_and_add_their_steps():
    inst = T1.construct(0.5, 1.0, k=6)
    p = inst.initial_positions
    assert p[4:] == pytest.approx([-inst.spacing * i for i in (1, 2, 3)])
    assert inst.velocities[4:] == (0.0, 0.0, 0.0) and inst.names[-1] == "t7"
    names = [s.name for s in T1.verify_theorem1(inst, samples=20).steps]
    for step in ("far_targets_alone", "far_robots_distinct", "far_robots_cannot_reach_t3_t4"):
        assert step in names
    three = [s.name for s in T1.verify_theorem1(T1.construct(0.5, 1.0), samples=20).steps]
    assert "far_robots_distinct" not in three
    assert T1.verify_theorem1(inst).step("step3_pigeonhole").lhs == 0


def test_verifier_catches_far_targets_too_close():
    good = T1.construct(0.5, 1.0, k=4)
    # 2 z_min / alpha = 4 > spacing > d12: one robot may watch a far target and t1 at time 0
    near = T1.LineInstance(0.5, 1.0, good.d12, good.d23, k=4, spacing=3.5)
    assert [c.name for c in T1.verify_theorem1(near).failures] == ["far_robots_distinct"]
    # spacing < d12: the optimum groups a far target with t1, so Q* is not g(d12) any more
    merged = T1.LineInstance(0.5, 1.0, good.d12, good.d23, k=4, spacing=1.0)
    failed = {c.name for c in T1.verify_theorem1(merged).failures}
    assert {"far_targets_alone", "q_star_late", "far_robots_distinct"} <= failed


def test_verifier_catches_too_small_d12():
    inst = T1.LineInstance(0.5, 1.0, d12=2.5, d23=1000.0)  # 2.5 < sqrt(2)/0.5 = 2.83
    v = T1.verify_theorem1(inst)
    assert not v.step("step1_separate_t1_t2").holds
    assert not v.ok


def test_verifier_catches_too_small_d23():
    good = T1.construct(0.5, 1.0)
    bad = T1.LineInstance(0.5, 1.0, d12=good.d12,
                          d23=0.99 * T1.d23_lower_bound(0.5, 1.0, good.d12))
    v = T1.verify_theorem1(bad)
    assert [c.name for c in v.failures] == ["step3_travel"]


def test_margin_zero_rejected_and_strictness():
    with pytest.raises(InvalidArgumentError, match="margin"):
        T1.construct(0.5, 1.0, margin=0.0)
    exact = T1.LineInstance(0.5, 1.0, d12=T1.d12_lower_bound(0.5), d23=1000.0)
    assert not T1.verify_theorem1(exact).step("step1_separate_t1_t2").holds


@pytest.mark.parametrize(
    "kwargs,field",
    [
        (dict(alpha=0.0, beta=1.0), "alpha"),
        (dict(alpha=1.5, beta=1.0), "alpha"),
        (dict(alpha=-0.2, beta=1.0), "alpha"),
        (dict(alpha=float("nan"), beta=1.0), "alpha"),
        (dict(alpha=0.5, beta=0.0), "beta"),
        (dict(alpha=0.5, beta=-1.0), "beta"),
        (dict(alpha=0.5, beta=1.0, phi=0.0), "phi"),
        (dict(alpha=0.5, beta=1.0, phi=math.pi / 2), "phi"),
        (dict(alpha=0.5, beta=1.0, z_min=0.0), "z_min"),
        (dict(alpha=0.5, beta=1.0, v=0.0), "v"),
        (dict(alpha="x", beta=1.0), "alpha"),
        (dict(alpha=0.5, beta=1.0, k=2), "k"),
        (dict(alpha=0.5, beta=1.0, k=3.5), "k"),
        (dict(alpha=0.5, beta=1.0, matched_speed="yes"), "matched_speed"),
    ],
)
def test_bad_parameters_name_the_field(kwargs, field):
    with pytest.raises(InvalidArgumentError) as info:
        T1.construct(**kwargs)
    assert info.value.field == field
    assert field in str(info.value)


@pytest.mark.parametrize("kwargs,field", [
    (dict(k=4), "spacing"), (dict(k=4, spacing=-1.0), "spacing"),
    (dict(target_speed=2.0), "target_speed"), (dict(d12=0.0), "d12"),
])
def test_bad_line_instances(kwargs, field):
    base = dict(alpha=0.5, beta=1.0, d12=3.0, d23=30.0)
    base.update(kwargs)
    with pytest.raises(InvalidArgumentError, match=field):
        T1.LineInstance(**base)


def test_verify_theorem1_rejects_non_instances():
    with pytest.raises(InvalidArgumentError, match="instance"):
        T1.verify_theorem1("not an instance")


def test_to_dict_has_the_documented_keys():
    d = T1.construct(0.5, 1.0, k=4).to_dict()
    for key in ("d12", "d23", "tau", "z_min", "phi", "q_star_0", "q_star_tau", "targets", "k",
                "n", "spacing", "target_speed"):
        assert key in d
    assert [t["velocity"] for t in d["targets"]] == [0.0, 0.0, 0.0, 1.0, 0.0]
    assert T1.verify_theorem1(T1.construct(0.5, 1.0)).to_dict()["ok"] is True


def test_target_motion():
    inst = T1.construct(0.5, 1.0)
    p = inst.target_positions([0.0, 2.0])
    assert p.shape == (2, 4)
    assert p[1, 3] - p[1, 2] == pytest.approx(2.0)
    assert (p[1, :3] == p[0, :3]).all()


def test_q_late_is_group_quality_of_d12():
    inst = T1.construct(0.3, 0.7, z_min=2.0, phi=0.4)
    assert inst.q_late == group_quality(inst.d12, z_min=2.0, phi=0.4)


def test_step_lookup_and_str():
    ver = T1.verify_theorem1(T1.construct(0.5, 1.0))
    assert "step3_travel" in str(ver.step("step3_travel"))
    with pytest.raises(KeyError):
        ver.step("nope")
