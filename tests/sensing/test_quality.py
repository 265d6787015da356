"""The quality registry and the trajectory_qualities plug-in contract."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from mgc.errors import InvalidArgumentError
from mgc.sensing import (DEFAULT_CAMERA, QUALITY_FUNCTIONS, SECTION_VII_UNCERTAINTY, Camera,
                         Uncertainty, in_view, instant_qualities, quality_kinds,
                         target_regions, trajectory_qualities)

KINDS = ["inverse-area", "inverse-distance", "inverse-min-distance", "binary-footprint"]


def _scene(seed, c=4, T=5, n=12, z=(1.0, 6.0)):
    g = np.random.default_rng(seed)
    poses = np.zeros((c, T, 6))
    poses[..., :2] = g.uniform(-3, 3, (c, 1, 2)) + np.linspace(0, 1, T)[None, :, None]
    poses[..., 2] = g.uniform(*z, (c, 1))
    poses[..., 3:5] = g.uniform(-0.05, 0.05, (c, T, 2))
    poses[..., 5] = g.uniform(-3, 3, (c, 1))
    targets = g.uniform(-5, 5, (n, 2))
    return poses, targets


def test_registry_has_the_contract_kinds():
    assert set(KINDS) <= set(QUALITY_FUNCTIONS)
    assert quality_kinds() == sorted(QUALITY_FUNCTIONS)
    for name, f in QUALITY_FUNCTIONS.items():
        assert f.name == name and f.units and f.aggregation


def test_unknown_kind_names_the_known_ones():
    with pytest.raises(ValueError, match="inverse-area.*inverse-min-distance"):
        trajectory_qualities("sharpness", np.zeros((1, 1, 6)) + [0, 0, 1, 0, 0, 0], [[0, 0]])


@pytest.mark.parametrize("kind", KINDS)
@given(seed=st.integers(0, 10_000))
def test_contract_shape_finite_nonnegative_zero_iff_unseen(kind, seed):
    poses, targets = _scene(seed)
    q = trajectory_qualities(kind, poses, targets)
    assert q.shape == (4, 12) and q.dtype == float
    assert np.all(np.isfinite(q)) and np.all(q >= 0)
    seen = in_view(DEFAULT_CAMERA, poses[:, :, None, :], targets[None, None]).any(axis=1)
    assert np.all(q[~seen] == 0)
    assert np.all(q[seen] > 0)  # no region is unbounded in this scene


def test_aggregations_over_instants():
    # One trajectory descending straight over a target at the origin: 4, 3, 2 m.
    poses = np.zeros((1, 3, 6))
    poses[0, :, 2] = [4.0, 3.0, 2.0]
    t = np.array([[0.0, 0.0]])
    assert trajectory_qualities("inverse-min-distance", poses, t)[0, 0] == pytest.approx(0.5)
    assert trajectory_qualities("inverse-distance", poses, t)[0, 0] == pytest.approx(
        (1 / 4 + 1 / 3 + 1 / 2) / 3)
    assert trajectory_qualities("binary-footprint", poses, t)[0, 0] == 1.0
    best = target_regions(DEFAULT_CAMERA, poses[0, 2], t, SECTION_VII_UNCERTAINTY).areas[0]
    assert trajectory_qualities("inverse-area", poses, t)[0, 0] == pytest.approx(1 / best)


def test_instants_out_of_view_count_as_zero():
    poses = np.zeros((1, 2, 6))
    poses[0, :, 2] = 2.0
    poses[0, 1, 0] = 100.0  # second instant far away
    t = np.array([[0.0, 0.0]])
    assert trajectory_qualities("inverse-distance", poses, t)[0, 0] == pytest.approx(0.25)
    assert trajectory_qualities("inverse-min-distance", poses, t)[0, 0] == pytest.approx(0.5)


@pytest.mark.parametrize("kind", ["inverse-distance", "inverse-min-distance"])
def test_one_instant_distance_kinds_agree(kind):
    poses, targets = _scene(1, T=1)
    np.testing.assert_allclose(trajectory_qualities(kind, poses, targets),
                               trajectory_qualities("inverse-distance", poses, targets))


def test_predicted_targets_equal_static_when_repeated_and_follow_motion():
    poses, targets = _scene(2)
    T = poses.shape[1]
    moving = np.broadcast_to(targets, (T,) + targets.shape)
    for kind in KINDS:
        np.testing.assert_allclose(trajectory_qualities(kind, poses, targets),
                                   trajectory_qualities(kind, poses, moving))
    # A target that moves with the robot stays right below it at every instant.
    follow = poses[0, :, None, :2].copy()
    q = trajectory_qualities("inverse-distance", poses[:1], follow)
    assert q[0, 0] == pytest.approx(1 / poses[0, 0, 2])


def test_columns_follow_the_targets():
    poses, targets = _scene(3)
    perm = np.random.default_rng(0).permutation(len(targets))
    for kind in KINDS:
        np.testing.assert_allclose(trajectory_qualities(kind, poses, targets)[:, perm],
                                   trajectory_qualities(kind, poses, targets[perm]))


def test_altitude_trade_off_in_the_qualities():
    poses = np.zeros((3, 1, 6))
    poses[:, 0, 2] = [2.0, 4.0, 8.0]
    g = np.random.default_rng(0)
    targets = g.uniform(-6, 6, (400, 2))
    covered = trajectory_qualities("binary-footprint", poses, targets).sum(1)
    q = trajectory_qualities("inverse-area", poses, targets)
    mean = q.sum(1) / covered
    assert covered[0] < covered[1] < covered[2]
    assert mean[0] > mean[1] > mean[2]


def test_camera_and_uncertainty_arguments():
    poses = np.zeros((1, 1, 6)) + [0, 0, 2, 0, 0, 0]
    t = [[0.0, 0.0]]
    base = trajectory_qualities("inverse-area", poses, t)[0, 0]
    sharper = trajectory_qualities("inverse-area", poses, t, uncertainty=Uncertainty(pixels=1))
    assert sharper[0, 0] > 10 * base
    wide = Camera.from_fov(640, 480, 120)
    assert trajectory_qualities("binary-footprint", poses, [[0.0, 3.0]], camera=wide)[0, 0] == 1
    assert trajectory_qualities("binary-footprint", poses, [[0.0, 3.0]])[0, 0] == 0
    with pytest.raises(InvalidArgumentError, match="camera"):
        trajectory_qualities("inverse-area", poses, t, camera="gopro")
    with pytest.raises(InvalidArgumentError, match="uncertainty"):
        trajectory_qualities("inverse-area", poses, t, uncertainty=0.1)


def test_unbounded_region_gives_zero_quality():
    poses = np.zeros((1, 1, 6)) + [0, 0, 2.0, 0, np.radians(65), 0]
    # A target seen at the image bottom, 1.6 degrees below the horizon.
    from mgc.sensing import backproject_point
    t = backproject_point(DEFAULT_CAMERA, poses[0, 0], [320.5, 479.5])[None]
    assert trajectory_qualities("binary-footprint", poses, t)[0, 0] == 1
    assert trajectory_qualities("inverse-area", poses, t)[0, 0] == 0


def test_empty_inputs():
    poses = np.zeros((2, 3, 6)) + [0, 0, 2, 0, 0, 0]
    assert trajectory_qualities("inverse-area", poses, np.zeros((0, 2))).shape == (2, 0)
    assert trajectory_qualities("inverse-area", np.zeros((0, 3, 6)), [[0, 0]]).shape == (0, 1)


def test_bad_inputs_are_clear_errors():
    good = np.zeros((2, 3, 6)) + [0, 0, 2, 0, 0, 0]
    with pytest.raises(InvalidArgumentError, match="poses"):
        trajectory_qualities("inverse-area", good[0], [[0, 0]])  # (T, 6): missing the c axis
    bad = good.copy()
    bad[1, 2, 2] = 0.0
    with pytest.raises(InvalidArgumentError, match=r"poses\[1, 2, 2\].*> 0"):
        trajectory_qualities("inverse-distance", bad, [[0, 0]])
    bad[1, 2, 2] = np.nan
    with pytest.raises(InvalidArgumentError, match="finite"):
        trajectory_qualities("inverse-distance", bad, [[0, 0]])
    with pytest.raises(InvalidArgumentError, match="T = 3"):
        trajectory_qualities("inverse-distance", good, np.zeros((4, 5, 2)))
    with pytest.raises(InvalidArgumentError, match="targets"):
        trajectory_qualities("inverse-distance", good, np.zeros((5, 3)))
    with pytest.raises(InvalidArgumentError, match="targets"):
        trajectory_qualities("inverse-distance", good, [[np.inf, 0.0]])


def test_pose_that_sees_no_ground_is_an_error():
    poses = np.zeros((2, 2, 6)) + [0, 0, 2, 0, 0, 0]
    poses[1, 1, 3] = 3.0  # roll in radians: upside down (e.g. degrees passed by mistake)
    with pytest.raises(InvalidArgumentError, match=r"poses\[1, 1\].*sees no ground"):
        trajectory_qualities("binary-footprint", poses, [[0.0, 0.0]])


def test_instant_qualities_is_one_instant():
    poses, targets = _scene(4, T=1)
    np.testing.assert_allclose(instant_qualities("inverse-area", poses[:, 0], targets),
                               trajectory_qualities("inverse-area", poses, targets))
    with pytest.raises(InvalidArgumentError):
        instant_qualities("inverse-area", poses, targets)
