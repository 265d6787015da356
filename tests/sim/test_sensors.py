"""Sensors: the disc and camera footprints, pruned pairs against brute force, measurements."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mgc.errors import InvalidArgumentError
from mgc.sensing.camera import DEFAULT_CAMERA, SECTION_VII_UNCERTAINTY
from mgc.sensing.footprint import in_view
from mgc.sensing.quality import trajectory_qualities
from mgc.sim import _pairs
from mgc.sim.sensors import BackprojectionNoise, CameraSensor, DiscSensor, level_poses


def _scene(k, n, side, seed):
    rng = np.random.default_rng(seed)
    robots = np.column_stack([rng.random((k, 2)) * side, rng.uniform(2, 6, k)])
    return robots, rng.random((n, 2)) * side


def test_disc_radius_is_z_tan_half_fov():
    s = DiscSensor(60.0)
    assert float(s.radius(3.5)) == pytest.approx(3.5 * math.tan(math.radians(30)))
    assert float(s.radius(3.5)) == pytest.approx(2.0207, abs=1e-4)
    assert float(DiscSensor(2 * math.degrees(math.atan(math.sqrt(2) / 2.5))).radius(2.5)) \
        == pytest.approx(math.sqrt(2))  # the paper's experiment: sqrt(2) m at 2.5 m
    with pytest.raises(InvalidArgumentError, match="fov"):
        DiscSensor(180.0)


@pytest.mark.parametrize("k,n", [(4, 30), (60, 3000)])  # dense and k-d tree paths
def test_disc_pairs_are_the_brute_force_pairs(k, n):
    robots, targets = _scene(k, n, 40.0, k)
    s = DiscSensor(60.0)
    j, i = s.pairs(robots, targets)
    d = np.linalg.norm(targets[None] - robots[:, None, :2], axis=-1)
    want = np.argwhere(d <= s.radius(robots[:, 2])[:, None])
    assert np.array_equal(np.column_stack([j, i]), want)
    assert (k * n > _pairs.DENSE_PAIRS) == (k == 60)


def test_camera_pairs_are_the_exact_footprint():
    robots, targets = _scene(6, 400, 20.0, 1)
    s = CameraSensor(DEFAULT_CAMERA)
    j, i = s.pairs(robots, targets)
    want = np.argwhere(in_view(DEFAULT_CAMERA, level_poses(robots)[:, None, :], targets[None]))
    assert np.array_equal(np.column_stack([j, i]), want)
    # Every point in view is inside the radius; the footprint's corners are on it.
    d = np.linalg.norm(targets[i] - robots[j, :2], axis=1)
    assert (d <= s.radius(robots[j, 2]) + 1e-9).all()
    half_w, half_h = 3.5 * math.tan(math.radians(30)), 3.5 * 240 / DEFAULT_CAMERA.fy
    assert float(s.radius(3.5)) == pytest.approx(math.hypot(half_w, half_h))


def test_camera_sensor_qualities_equal_trajectory_qualities():
    rng = np.random.default_rng(2)
    poses = level_poses(np.column_stack([rng.random((5, 2)) * 4, np.full(5, 3.0)]))[:, None, :]
    poses = np.repeat(poses, 4, axis=1) + np.array([0.2, 0.1, 0, 0, 0, 0]) * np.arange(4)[:, None]
    targets = rng.random((4, 20, 2)) * 4
    s = CameraSensor()
    for kind in ("inverse-min-distance", "binary-footprint", "inverse-distance"):
        assert np.allclose(s.qualities(kind, poses, targets),
                           trajectory_qualities(kind, poses, targets))


def test_measure_uses_the_nearest_robot_and_is_exact_without_noise():
    robots = np.array([[0.0, 0.0, 3.0], [1.0, 0.0, 3.0]])
    targets = np.array([[0.9, 0.0], [0.2, 0.0], [9.0, 9.0]])
    s = DiscSensor(60.0)
    j, i = s.pairs(robots, targets)
    ids, meas = s.measure(robots, targets, j, i, np.random.default_rng(0))
    assert ids.tolist() == [0, 1] and np.array_equal(meas, targets[:2])


def test_backprojection_noise_stays_inside_the_uncertainty_region():
    import shapely

    from mgc.sensing.backprojection import uncertainty_region
    from mgc.sensing.camera import project

    rng = np.random.default_rng(5)
    noise = BackprojectionNoise(SECTION_VII_UNCERTAINTY)
    s = DiscSensor(60.0, noise)
    robots = np.column_stack([rng.random((40, 2)) * 2, np.full(40, 2.5)])
    targets = robots[:, :2] + rng.uniform(-1, 1, (40, 2))
    j, i = s.pairs(robots, targets)
    ids, meas = s.measure(robots, targets, j, i, rng)
    err = np.linalg.norm(meas - targets[ids], axis=1)
    assert err.mean() > 0.01 and err.max() < 1.0  # noisy, but bounded (Section VII-A scale)
    for t, m in zip(ids[:15], meas[:15]):
        who = j[i == t][np.argmin(np.linalg.norm(robots[j[i == t], :2] - targets[t], axis=1))]
        pose = level_poses(robots[who])
        uv, _ = project(s.camera, pose, m)  # the pixel whose centre was backprojected
        region = uncertainty_region(s.camera, pose, np.floor(uv), SECTION_VII_UNCERTAINTY)
        assert region.buffer(1e-3).contains(shapely.Point(*targets[t]))


def test_observe_is_the_pairs_and_the_measurements():
    from mgc.sim.sensors import Measurements

    robots, targets = _scene(4, 60, 10.0, 3)
    sensor = DiscSensor(60.0, BackprojectionNoise())
    seen = sensor.observe(0.3, robots, targets, np.random.default_rng(1))
    assert isinstance(seen, Measurements) and seen.t == 0.3 and seen.robots is robots
    j, i = sensor.pairs(robots, targets)
    assert np.array_equal(seen.pairs[0], j) and np.array_equal(seen.pairs[1], i)
    ids, measured = sensor.measure(robots, targets, j, i, np.random.default_rng(1))
    assert np.array_equal(seen.ids, ids) and np.array_equal(seen.positions, measured)


def test_the_sensors_by_name_moved_to_the_registry():
    import mgc.sim.sensors as sensors

    with pytest.warns(DeprecationWarning, match="deprecated"):
        assert sensors.SENSORS == {"disc": DiscSensor, "camera": CameraSensor}


@pytest.mark.parametrize("sensor", [DiscSensor(60.0), CameraSensor()], ids=["disc", "camera"])
@pytest.mark.parametrize("kind", ["inverse-min-distance", "binary-footprint", "inverse-distance"])
def test_pair_qualities_are_each_pairs_block_of_qualities(sensor, kind):
    rng = np.random.default_rng(11)
    P, T = 300, 7
    robots = np.concatenate([rng.random((P, T, 2)) * 4, rng.uniform(2, 5, (P, T, 1))], -1)
    targets = rng.random((P, T, 2)) * 4
    for alone in (True, False):
        q = sensor.pair_qualities(kind, robots, targets, alone=alone)
        want = []
        for p in range(P):  # a block of one target, or of two (the second far away)
            tg = targets[p][:, None, :] if alone else np.stack(
                [targets[p], np.full((T, 2), 1e6)], axis=1)
            want.append(sensor.qualities(kind, level_poses(robots[p:p + 1]), tg)[0, 0])
        assert np.array_equal(q, np.array(want)) and (q > 0).sum() > 30


def test_pair_qualities_decline_what_they_cannot_do_exactly():
    robots, targets = np.full((2, 1, 3), 3.0), np.zeros((2, 1, 2))
    assert DiscSensor().pair_qualities("inverse-area", robots, targets) is None

    class Mapped(DiscSensor):  # a footprint that depends on where the robot is
        relative = False

    assert Mapped().pair_qualities("inverse-min-distance", robots, targets) is None
    assert DiscSensor.relative and CameraSensor.relative
