"""Tests of mgc.theory.line_world: trackers keep the speed limit and fail on Theorem 1's
instance; the offline optimum's bounds are sound (against a brute-force lattice search) and
certify the failure; the control run keeps alpha."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from mgc.errors import InvalidArgumentError, ProblemTooLargeError
from mgc.theory import line_world as LW
from mgc.theory.geometry import group_quality, optimal_widths, q_star, radius_quality
from mgc.theory.theorem1 import LineInstance, construct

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


# --- the offline optimum: soundness against a lattice search ---------------------------

def _lattice_value(inst: LineInstance, steps: int, speed: float, h: float) -> float:
    """Best min over grid times of Q/Q* over robots on the lattice h Z (any start), by DP."""
    from scipy.ndimage import maximum_filter

    times = np.linspace(0.0, 1.25 * inst.tau, steps + 1)
    p = inst.target_positions(times)
    lo, hi = p.min() - inst.reach_0, p.max() + inst.reach_0
    xs = np.arange(math.floor(lo / h), math.ceil(hi / h) + 1) * h
    grids = np.meshgrid(*([xs] * inst.k), indexing="ij")
    conf = np.stack([g.reshape(-1) for g in grids], axis=1)
    width = optimal_widths(p, inst.k)
    reach = int(math.floor(speed * (times[1] - times[0]) / h + 1e-12))
    value = None
    for s in range(times.size):
        radius = np.abs(p[s][None, :, None] - conf[:, None, :]).min(axis=2).max(axis=1)
        ratio = (np.asarray(radius_quality(radius)) / group_quality(width[s])).reshape(
            grids[0].shape)
        if value is None:
            value = ratio
        else:
            value = np.minimum(ratio, maximum_filter(value, size=2 * reach + 1,
                                                     mode="constant", cval=-np.inf))
    return float(value.max())


@pytest.mark.parametrize("alpha,beta,speed", [(0.5, 1.0, 1.0), (0.5, 1.0, 4.0),
                                              (0.8, 2.0, 2.0)])
def test_offline_upper_bound_is_never_beaten_by_lattice_trajectories(alpha, beta, speed):
    inst = construct(alpha, beta)
    steps = 10
    opt = LW.offline_optimum(inst, steps=steps, speed=speed)
    h = speed * 1.25 * inst.tau / steps / 2
    lattice = _lattice_value(inst, steps, speed, h)
    assert lattice <= opt.upper + 1e-9
    assert opt.lower <= opt.upper


def test_offline_witness_is_feasible_and_sound():
    inst = construct(0.5, 1.0)
    opt = LW.offline_optimum(inst, steps=64, speed=4.0)
    tr = opt.trace
    assert tr.speed_used <= 4.0 * (1 + 1e-9)
    assert opt.lower == tr.certified_min_ratio
    assert opt.lower >= opt.inner - 1e-9  # the inner witness is certified by construction
    dense = LW.evaluate_trajectory(inst, "w", tr.decision_times, tr.robots[::LW.DEFAULT_REFINE],
                                   speed=4.0, refine=64)
    assert dense.min_ratio >= opt.lower - 1e-12


@pytest.mark.parametrize("alpha,beta", CASES)
def test_offline_optimum_certifies_the_failure(alpha, beta):
    inst = construct(alpha, beta)
    opt = LW.offline_optimum(inst, steps=32)
    assert opt.certified_failure and opt.upper < alpha
    assert 0 < opt.fails_by <= 1.25 * inst.tau


def test_offline_upper_never_grows_on_nested_grids_and_brackets_narrow():
    conv = LW.offline_convergence(construct(0.5, 1.0), start=16, max_steps=128, gap=1e-9)
    ups = [r.upper for r in conv.runs]
    assert [r.steps for r in conv.runs] == [16, 32, 64, 128]
    assert all(b <= a + 1e-4 for a, b in zip(ups, ups[1:]))  # up to the bisection tolerance
    gaps = [r.upper - r.lower for r in conv.runs]
    assert gaps[-1] < gaps[0] and conv.verdict == "fails" and not conv.converged
    summary = conv.summary()
    assert summary["resolution_steps"] == 128 and len(summary["runs"]) == 4


def test_control_with_faster_robots_keeps_alpha():
    inst = construct(0.5, 1.0)
    conv = LW.offline_convergence(inst, speed=4 * inst.max_speed, max_steps=256,
                                  until="decided")
    assert conv.verdict == "keeps" and conv.final.certified_keep
    assert conv.final.trace.keeps
    # chase keeps alpha = 0.25 with fast robots, not at the construction's speed
    slow = construct(0.25, 1.0)
    assert LW.simulate(slow, LW.ChaseTracker(150), speed=16.0).keeps
    assert LW.simulate(slow, LW.ChaseTracker(150)).fails


def test_convergence_resume_keeps_earlier_runs():
    inst = construct(0.5, 1.0)
    first = LW.offline_convergence(inst, start=16, max_steps=32, gap=1e-9)
    more = LW.offline_convergence(inst, start=16, max_steps=64, gap=1e-9, resume=first)
    assert [r.steps for r in more.runs] == [16, 32, 64]
    assert more.runs[0] is first.runs[0]


def test_offline_optimum_for_four_robots_certifies_the_failure():
    inst = construct(0.5, 1.0, k=4)
    opt = LW.offline_optimum(inst, steps=24)
    assert opt.certified_failure and opt.upper < 0.5


def test_prune_keeps_exactly_the_maximal_boxes():
    rng = np.random.default_rng(3)
    for _ in range(60):
        n, k = int(rng.integers(1, 120)), int(rng.integers(1, 5))
        lo = rng.integers(0, 4, (n, k)).astype(float)
        hi = lo + rng.integers(0, 4, (n, k))
        lo[rng.random((n, k)) < 0.1] = -np.inf
        hi[rng.random((n, k)) < 0.1] = np.inf
        plo, phi = LW._prune(lo, hi, chunk=int(rng.integers(1, 40)))
        boxes = np.unique(np.concatenate([lo, hi], axis=1), axis=0)
        maximal = [b for b in boxes if not any(
            (o != b).any() and np.all(o[:k] <= b[:k]) and np.all(b[k:] <= o[k:]) for o in boxes)]
        got = np.unique(np.concatenate([plo, phi], axis=1), axis=0)
        assert np.array_equal(got, np.unique(np.array(maximal), axis=0))


@given(st.lists(st.floats(-5, 5), min_size=2, max_size=4), st.floats(0.1, 3.0))
def test_feasible_boxes_are_exactly_the_coverings(points, radius):
    """A configuration of sorted robots covers all targets iff it lies in an ordered-block box."""
    p = np.sort(np.array(points))
    k = 2
    boxes = LW._feasible_boxes(p, radius, LW._blocks(p.size, k))
    for x in itertools.product(np.linspace(-7, 7, 15), repeat=k):
        x = np.sort(np.array(x))
        radius_needed = np.abs(p[:, None] - x[None, :]).min(axis=1).max()
        inside = bool(np.any(np.all((boxes[0] <= x) & (x <= boxes[1]), axis=1)))
        if abs(radius_needed - radius) > 1e-9:  # away from the boundary (rounding)
            assert (radius_needed <= radius) == inside


def test_myopic_refuses_too_many_joint_moves():
    with pytest.raises(ProblemTooLargeError):
        LW.simulate(construct(0.5, 1.0, k=6), LW.MyopicTracker(5))


def test_evaluate_trajectory_rejects_speeding_robots():
    inst = construct(0.5, 1.0)
    with pytest.raises(InvalidArgumentError, match="speed limit"):
        LW.evaluate_trajectory(inst, "x", [0.0, 1.0], [[0, 0, 0], [0, 0, 5.0]])
    with pytest.raises(InvalidArgumentError, match="robots"):
        LW.evaluate_trajectory(inst, "x", [0.0, 1.0], [[0, 0], [0, 0]])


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


def test_argument_validation():
    inst = construct(0.5, 1.0)
    with pytest.raises(InvalidArgumentError, match="horizon"):
        LW.simulate(inst, LW.ChaseTracker(10), horizon=-1.0)
    with pytest.raises(InvalidArgumentError, match="speed"):
        LW.simulate(inst, LW.ChaseTracker(10), speed=0.0)
    with pytest.raises(InvalidArgumentError, match="tracker"):
        LW.simulate(inst, "chase")
    with pytest.raises(InvalidArgumentError, match="until"):
        LW.offline_convergence(inst, until="never")
    tr = LW.simulate(inst, LW.ChaseTracker(10), horizon=2.0)
    assert math.isclose(tr.times[-1], 2.0)
