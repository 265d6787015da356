"""Tests of mgc.theory.geometry: conventions, closed forms and the exact Q* against brute force."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from mgc.errors import InvalidArgumentError
from mgc.theory import geometry as G

PHI = math.pi / 4


def test_footprint_is_half_angle_from_vertical():
    lo, hi = G.footprint(2.0, 3.0, math.pi / 6)
    assert lo == pytest.approx(2.0 - 3.0 / math.sqrt(3))
    assert hi == pytest.approx(2.0 + 3.0 / math.sqrt(3))


def test_quality_is_inverse_3d_distance_in_view_and_zero_outside():
    q = G.camera_quality([0.0, 1.0, 1.0 + 1e-6, -2.0], 0.0, 1.0, z_min=1.0, phi=PHI)
    assert q[0] == pytest.approx(1.0)
    assert q[1] == pytest.approx(1.0 / math.sqrt(2.0))  # at the edge of view (tan(pi/4) rounding)
    assert q[2] == 0.0 and q[3] == 0.0


def test_altitude_below_z_min_rejected():
    with pytest.raises(InvalidArgumentError, match="z"):
        G.camera_quality(0.0, 0.0, 0.5, z_min=1.0)


@pytest.mark.parametrize("bad", [0.0, math.pi / 2, -0.1, 2.0, float("nan")])
def test_phi_outside_open_interval_rejected(bad):
    with pytest.raises(InvalidArgumentError, match="phi"):
        G.q_star([0.0, 1.0], 1, phi=bad)


@pytest.mark.parametrize("bad", [0.0, -1.0, float("inf")])
def test_z_min_must_be_positive(bad):
    with pytest.raises(InvalidArgumentError, match="z_min"):
        G.q_star([0.0, 1.0], 1, z_min=bad)


def test_paper_numbers_for_a_pair():
    # the lead's note: Q*(0) = 1 for coincident targets, sqrt(2)/d12 for a pair once d12 >= 2
    assert G.group_quality(0.0) == pytest.approx(1.0)
    for d in (2.0, 3.0, 10.0):
        assert G.group_quality(d) == pytest.approx(math.sqrt(2.0) / d)
    # below the regime the camera sits at z_min and the paper's form overstates the quality
    assert G.group_quality(1.5) == pytest.approx(0.8)
    assert G.group_quality(1.5) < math.sqrt(2.0) / 1.5


@given(
    st.floats(0.01, 50.0), st.floats(0.05, 1.5), st.floats(0.1, 5.0),
)
def test_pair_bound_holds_and_is_tight_exactly_in_regime(w, phi, z_min):
    g = G.group_quality(w, z_min=z_min, phi=phi)
    b = G.pair_quality_bound(w, phi=phi)
    assert g <= b * (1 + 1e-12)
    if w >= 2 * z_min * math.tan(phi) * (1 + 1e-9):
        assert g == pytest.approx(b, rel=1e-12)
    elif w <= 2 * z_min * math.tan(phi) * (1 - 1e-6):
        assert g < b


@given(
    st.lists(st.floats(-5, 5), min_size=1, max_size=6),
    st.floats(0.2, 1.3), st.floats(0.3, 2.0),
)
def test_best_pose_attains_group_quality(group, phi, z_min):
    c, z = G.best_pose(group, z_min=z_min, phi=phi)
    w = max(group) - min(group)
    got = G.placement_quality(group, [(c, z)], z_min=z_min, phi=phi)
    assert got == pytest.approx(G.group_quality(w, z_min=z_min, phi=phi), rel=1e-12)


def test_optimal_width_known_answers():
    assert G.optimal_width([0, 1, 5, 6, 20], 3) == 1.0
    assert G.optimal_width([0, 1, 5, 6, 20], 2) == 6.0
    assert G.optimal_width([3, 3, 3, 3], 1) == 0.0
    assert G.optimal_width([0, 10], 5) == 0.0


def _brute_width(p, k):
    """Min over all (not only contiguous) assignments to k groups of the widest group."""
    best = math.inf
    for labels in itertools.product(range(k), repeat=len(p)):
        widest = 0.0
        for j in range(k):
            members = [x for x, lab in zip(p, labels) if lab == j]
            if members:
                widest = max(widest, max(members) - min(members))
        best = min(best, widest)
    return best


@given(st.lists(st.integers(-6, 6), min_size=1, max_size=6), st.integers(1, 4))
def test_contiguous_groups_are_optimal(points, k):
    p = [float(x) for x in points]
    assert G.optimal_width(p, k) == _brute_width(p, k)


@given(
    st.lists(st.floats(-4, 4), min_size=1, max_size=7), st.integers(1, 4),
    st.floats(0.2, 1.3), st.floats(0.3, 2.0),
)
def test_optimal_placement_attains_q_star(points, k, phi, z_min):
    pl = G.optimal_placement(points, k, z_min=z_min, phi=phi)
    assert len(pl.cameras) == k
    assert pl.value == G.q_star(points, k, z_min=z_min, phi=phi)
    assert G.placement_quality(points, pl.cameras, z_min=z_min, phi=phi) == pytest.approx(
        pl.value, rel=1e-12)
    assert sorted(i for g in pl.groups for i in g) == list(range(len(points)))


@given(
    st.lists(st.floats(-4, 4), min_size=1, max_size=6), st.integers(1, 3),
    st.floats(0.2, 1.3), st.floats(0.3, 2.0), st.integers(0, 2**32 - 1),
)
def test_no_random_placement_beats_q_star(points, k, phi, z_min, seed):
    rng = np.random.default_rng(seed)
    qs = G.q_star(points, k, z_min=z_min, phi=phi)
    for _ in range(20):
        cams = [(rng.uniform(-5, 5), z_min + rng.exponential(2.0)) for _ in range(k)]
        assert G.placement_quality(points, cams, z_min=z_min, phi=phi) <= qs * (1 + 1e-12)


@pytest.mark.parametrize(
    "points,k,z_min,phi",
    [
        ([0.0, 3.0], 1, 1.0, PHI),
        ([0.0, 1.0], 1, 1.0, PHI),  # camera stays at z_min
        ([0.0, 1.2, 2.0, 2.0], 3, 1.0, PHI),
        ([0.0, 0.5, 2.5, 3.0], 2, 0.7, 0.5),
        ([0.0, 0.4, 1.0, 2.6, 3.0], 3, 0.5, 1.0),
        ([-1.0, 2.0, 2.0, 0.3], 2, 1.3, 0.3),
    ],
)
def test_q_star_matches_brute_force_over_placements(points, k, z_min, phi):
    """Exact Q* against the best placement on a grid of camera poses (no theory in the oracle).

    The grid oracle is never above Q*, and within the discretisation bound
    ``1/Q_grid - 1/Q* <= dc/2 + dc/(2 tan phi) + dz`` of it.
    """
    dc, dz = 0.05, 0.05
    lo, hi = min(points) - 1.0, max(points) + 1.0
    c_grid = np.arange(lo, hi + dc / 2, dc)
    z_top = z_min + (hi - lo) / math.tan(phi) + 1.0
    z_grid = np.arange(z_min, z_top, dz)
    qs = G.q_star(points, k, z_min=z_min, phi=phi)
    qg = G.brute_force_q_star(points, k, z_min=z_min, phi=phi, c_grid=c_grid, z_grid=z_grid)
    assert qg <= qs * (1 + 1e-12)
    assert 1 / qg - 1 / qs <= dc / 2 + dc / (2 * math.tan(phi)) + dz + 1e-12


def test_brute_force_hits_q_star_exactly_when_optimal_poses_are_on_the_grid():
    points = [0.0, 3.0, 10.0, 10.0]
    pl = G.optimal_placement(points, 3)
    c_grid = sorted({c for c, _ in pl.cameras} | {-1.0, 5.0, 20.0})
    z_grid = sorted({z for _, z in pl.cameras} | {1.0, 4.0})
    qg = G.brute_force_q_star(points, 3, c_grid=c_grid, z_grid=z_grid)
    assert qg == pytest.approx(pl.value, rel=1e-12)


@given(
    st.lists(st.floats(-4, 4), min_size=1, max_size=6),
    st.lists(st.floats(-4, 4), min_size=1, max_size=3),
    st.floats(0.2, 1.3), st.floats(0.3, 2.0),
)
def test_tracking_quality_with_best_altitudes(targets, xs, phi, z_min):
    q = G.tracking_quality(targets, xs, z_min=z_min, phi=phi)
    zs = G.best_altitudes(targets, xs, z_min=z_min, phi=phi)
    got = G.placement_quality(targets, list(zip(xs, zs)), z_min=z_min, phi=phi)
    assert got == pytest.approx(q, rel=1e-12)
    assert q <= G.q_star(targets, len(xs), z_min=z_min, phi=phi) * (1 + 1e-12)
    # no other altitudes do better
    for z_try in itertools.product(*[[z_min, z + 0.5, z * 2] for z in zs]):
        assert G.placement_quality(targets, list(zip(xs, z_try)), z_min=z_min, phi=phi) <= q * (
            1 + 1e-12)


def test_tracking_quality_broadcasts():
    targets = np.array([[0.0, 1.0], [0.0, 4.0]])
    xs = np.array([[0.5], [2.0]])
    q = G.tracking_quality(targets, xs)
    assert q.shape == (2,)
    assert q[0] == pytest.approx(G.radius_quality(0.5))
    assert q[1] == pytest.approx(G.radius_quality(2.0))


def test_k_must_be_positive_integer():
    with pytest.raises(InvalidArgumentError, match="k"):
        G.q_star([0.0], 0)


@given(st.lists(st.floats(-20, 20), min_size=1, max_size=7), st.integers(1, 5))
def test_optimal_widths_vectorised_matches_optimal_width(points, k):
    rows = np.array([points, [p * 0.5 + 1 for p in points], points[::-1]])
    got = G.optimal_widths(rows, k)
    assert got.tolist() == [G.optimal_width(r, k) for r in rows]


def test_optimal_widths_rejects_bad_shapes():
    with pytest.raises(InvalidArgumentError, match="positions"):
        G.optimal_widths([0.0, 1.0], 1)
    with pytest.raises(InvalidArgumentError, match="positions"):
        G.optimal_widths([[0.0, float("nan")]], 1)


@given(st.floats(0.0, 100.0), st.floats(0.05, 1.5), st.floats(0.1, 5.0))
def test_radius_for_quality_inverts_radius_quality(D, phi, z_min):
    q = G.radius_quality(D, z_min=z_min, phi=phi)
    back = G.radius_for_quality(q, z_min=z_min, phi=phi)
    # f is flat at D = 0 (f'(0) = 0), so a tiny D is recovered only to about sqrt(eps) z_min
    assert back == pytest.approx(D, rel=1e-9, abs=1e-7 * z_min)
    # the largest radius: a little more and the quality drops below q
    assert G.radius_quality(back * (1 + 1e-6) + 1e-6, z_min=z_min, phi=phi) < q


def test_radius_for_quality_edges():
    assert G.radius_for_quality(0.0) == math.inf
    assert math.isnan(G.radius_for_quality(1.5))  # above 1/z_min: no camera gives it
    assert G.radius_for_quality(1.0) == 0.0
