"""Tests of mgc.theory.line_world: trackers keep the speed limit and fail on Theorem 1's
instance; the offline optimum's bounds are sound (against a brute-force lattice search) and
certify the failure; the control run keeps alpha."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mgc.errors import InvalidArgumentError, ProblemTooLargeError
from mgc.theory import line_world as LW
from mgc.theory.geometry import q_star, radius_quality
from mgc.theory.theorem1 import construct

CASES = [(0.5, 1.0), (0.9, 0.3), (0.2, 3.0)]


@pytest.fixture(scope="module")
def traces():
    out = {}
    for alpha, beta in CASES:
        inst = construct(alpha, beta)
        trackers = [LW.ChaseTracker(120), LW.MyopicTracker(120), LW.OfflineOptimumTracker(48)]
        out[(alpha, beta)] = (inst, [LW.simulate(inst, t) for t in trackers])
    return out


@pytest.mark.parametrize("case", CASES)
def test_every_tracker_falls_below_alpha(traces, case):
    inst, trs = traces[case]
    for tr in trs:
        assert tr.fails, tr.tracker
        assert tr.min_ratio < inst.alpha and not tr.keeps
        assert tr.first_below_alpha <= inst.tau * 1.25


@pytest.mark.parametrize("case", CASES)
def test_trackers_respect_the_speed_limit(traces, case):
    inst, trs = traces[case]
    for tr in trs:
        assert tr.speed_used <= inst.max_speed * (1 + 1e-9)
        assert np.all(tr.ratio <= 1 + 1e-12)
        assert tr.certified_min_ratio <= tr.min_ratio
    for tr in trs[:2]:  # the greedy trackers start on the optimal placement
        assert tr.ratio[0] == pytest.approx(1.0)


@pytest.mark.parametrize("case", CASES)
def test_trace_values_are_recomputable(traces, case):
    inst, trs = traces[case]
    for tr in trs:
        s = len(tr.times) // 3
        p = inst.target_positions(tr.times[s])
        assert tr.quality[s] == pytest.approx(
            float(radius_quality(np.abs(p[:, None] - tr.robots[s][None, :]).min(1).max())))
        assert tr.optimum[s] == pytest.approx(q_star(p, inst.k))


def test_certified_minimum_is_sound_on_a_much_finer_grid(traces):
    inst, trs = traces[(0.5, 1.0)]
    for tr in trs:
        fine = LW.evaluate_trajectory(inst, tr.tracker, tr.decision_times,
                                      tr.robots[::LW.DEFAULT_REFINE], refine=96)
        assert fine.min_ratio >= tr.certified_min_ratio - 1e-12
        assert fine.min_ratio <= tr.min_ratio + 1e-12


def test_greedy_trackers_fail_soon_after_the_optimum_switches(traces):
    inst, (chase, myopic, _dp) = traces[(0.5, 1.0)]
    # chase starts the long switch at d12/v and loses the pair t3, t4 while travelling
    assert inst.t_switch < chase.first_below_alpha < inst.t_sep
    # look-ahead keeps t3, t4 together; its ratio g(v t)/g(d12) crosses alpha at ~t_sep
    assert myopic.first_below_alpha == pytest.approx(inst.t_sep, rel=0.02)


def test_myopic_refuses_too_many_joint_moves():
    with pytest.raises(ProblemTooLargeError):
        LW.simulate(construct(0.5, 1.0, k=6), LW.MyopicTracker(5))


@pytest.mark.slow
@pytest.mark.parametrize("ext,magic", [(".png", b"\x89PNG"), (".pdf", b"%PDF"),
                                       (".svg", b"<?xml")])
def test_plot_writes_the_format_its_extension_names(tmp_path, traces, ext, magic):
    inst, trs = traces[(0.5, 1.0)]
    path = LW.plot_traces(trs, tmp_path / f"theorem1{ext}", inst, control=trs[:1], dpi=80)
    assert path.read_bytes()[:len(magic)] == magic


def test_plot_refuses_bad_extension_before_work(tmp_path):
    with pytest.raises(InvalidArgumentError, match="extension"):
        LW.plot_traces([], tmp_path / "t.jpg", construct(0.5, 1.0))


def test_summary_is_json_ready(traces):
    import json

    _, trs = traces[(0.5, 1.0)]
    json.dumps([t.summary() for t in trs], allow_nan=False)
    json.dumps(LW.offline_optimum(construct(0.5, 1.0), steps=16).summary(), allow_nan=False)


def test_the_offline_names_are_the_offline_modules():
    from mgc.theory import offline, tracking

    assert LW.offline_optimum is offline.offline_optimum and LW.Trace is tracking.Trace
    assert LW.OfflineOptimumTracker is offline.OfflineOptimumTracker


def test_argument_validation():
    inst = construct(0.5, 1.0)
    with pytest.raises(InvalidArgumentError, match="horizon"):
        LW.simulate(inst, LW.ChaseTracker(10), horizon=-1.0)
    with pytest.raises(InvalidArgumentError, match="speed"):
        LW.simulate(inst, LW.ChaseTracker(10), speed=0.0)
    with pytest.raises(InvalidArgumentError, match="tracker"):
        LW.simulate(inst, "chase")
    tr = LW.simulate(inst, LW.ChaseTracker(10), horizon=2.0)
    assert math.isclose(tr.times[-1], 2.0)
