"""Tests of mgc.theory.theorem1: the construction, its derived quantities and the verifier."""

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


def test_alpha_near_one_needs_the_regime_condition():
    # the paper's d12 > sqrt(2)/alpha alone would allow d12 < 2, where Q* != sqrt(2)/d12
    inst = T1.construct(1.0, 1.0, margin=0.01)
    assert inst.d12 == pytest.approx(1.01 * 2.0)
    assert inst.in_paper_regime
    below = T1.LineInstance(1.0, 1.0, d12=1.5, d23=100.0)
    assert not below.in_paper_regime
    assert below.q_late == pytest.approx(0.8)
    v = T1.verify(below)
    assert not v.check("paper_closed_form").holds
    assert v.ok  # with alpha = 1 the general form g(d12) still makes every step work


def test_small_beta_needs_d23_at_least_d12():
    # paper's d23 bound alone: alpha = 1, beta = 0.01, d12 = 4 gives d23 < d12
    assert T1.paper_d23_bound(1.0, 0.01, 4.0) < 4.0
    inst = T1.construct(1.0, 0.01, margin=1.0)
    assert inst.d23 == pytest.approx(2.0 * inst.d12)
    assert T1.verify(inst).ok
    bad = T1.LineInstance(1.0, 0.01, d12=4.0, d23=1.01 * T1.paper_d23_bound(1.0, 0.01, 4.0))
    assert bad.d23 < bad.d12
    v = T1.verify(bad)
    assert not v.ok
    assert {c.name for c in v.failures} >= {"d23_ge_d12", "q_star_late"}


@given(alphas, betas, zmins, phis, st.floats(1e-3, 2.0), st.floats(0.1, 10.0))
def test_construction_verifies_for_all_parameters(alpha, beta, z_min, phi, margin, v):
    inst = T1.construct(alpha, beta, z_min=z_min, phi=phi, margin=margin, v=v)
    ver = T1.verify(inst, samples=40)
    assert ver.ok, [str(c) for c in ver.failures]
    assert inst.in_paper_regime
    assert inst.q_star_0 == pytest.approx(1 / z_min)
    assert inst.q_star_tau == pytest.approx(2 * math.sin(phi) / inst.d12, rel=1e-12)
    assert inst.tau == pytest.approx(2 * inst.d12 / (alpha * v))
    assert inst.required_travel > inst.max_travel


@given(alphas, betas, zmins, phis)
def test_closed_form_of_q_star_over_time(alpha, beta, z_min, phi):
    inst = T1.construct(alpha, beta, z_min=z_min, phi=phi)
    for t in (0.0, 0.3 * inst.t_switch, inst.t_switch, inst.t_sep, inst.tau, 3 * inst.tau):
        assert inst.q_star(t) == pytest.approx(inst.q_star_closed_form(t), rel=1e-12)


def test_verifier_catches_too_small_d12():
    inst = T1.LineInstance(0.5, 1.0, d12=2.5, d23=1000.0)  # 2.5 < sqrt(2)/0.5 = 2.83
    v = T1.verify(inst)
    assert not v.check("step1_separate_t1_t2").holds
    assert not v.ok


def test_verifier_catches_too_small_d23():
    good = T1.construct(0.5, 1.0)
    bad = T1.LineInstance(0.5, 1.0, d12=good.d12, d23=0.99 * T1.d23_lower_bound(0.5, 1.0, good.d12))
    v = T1.verify(bad)
    assert [c.name for c in v.failures] == ["step3_travel"]


def test_margin_zero_rejected_and_strictness():
    with pytest.raises(InvalidArgumentError, match="margin"):
        T1.construct(0.5, 1.0, margin=0.0)
    exact = T1.LineInstance(0.5, 1.0, d12=T1.d12_lower_bound(0.5), d23=1000.0)
    assert not T1.verify(exact).check("step1_separate_t1_t2").holds  # equality is not enough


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
    ],
)
def test_bad_parameters_name_the_field(kwargs, field):
    with pytest.raises(InvalidArgumentError) as info:
        T1.construct(**kwargs)
    assert info.value.field == field
    assert field in str(info.value)


def test_to_dict_has_the_documented_keys():
    d = T1.construct(0.5, 1.0).to_dict()
    for key in ("d12", "d23", "tau", "z_min", "phi", "q_star_0", "q_star_tau", "targets"):
        assert key in d
    assert [t["velocity"] for t in d["targets"]] == [0.0, 0.0, 0.0, 1.0]


def test_target_motion():
    inst = T1.construct(0.5, 1.0)
    p = inst.target_positions([0.0, 2.0])
    assert p.shape == (2, 4)
    assert p[1, 3] - p[1, 2] == pytest.approx(2.0)
    assert (p[1, :3] == p[0, :3]).all()


def test_q_late_is_group_quality_of_d12():
    inst = T1.construct(0.3, 0.7, z_min=2.0, phi=0.4)
    assert inst.q_late == group_quality(inst.d12, z_min=2.0, phi=0.4)


def test_doctests_of_theorem1():
    import doctest

    failures, _ = doctest.testmod(T1, verbose=False)
    assert failures == 0
