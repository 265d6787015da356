"""Candidate primitives and robot motion: the paper's 9 candidates, walls, altitude, accel."""

from __future__ import annotations

import numpy as np
import pytest

from mgc.errors import InvalidArgumentError
from mgc.sim.robots import (AccelerationLimited, AltitudeSteps, Grid4, Kinematic, Primitives,
                            Radial, RobotState, candidates)
from mgc.sim.world import World

WORLD = World(20.0, 20.0)


def _state(*xyz, v=None):
    p = np.array(xyz, dtype=float).reshape(-1, 3)
    return RobotState(p, np.zeros_like(p) if v is None else np.array(v, float).reshape(-1, 3))


def test_radial_is_stay_plus_eight_headings_at_the_speed():
    prims = Radial(0.5)
    assert prims.names == ("stay", "E", "NE", "N", "NW", "W", "SW", "S", "SE")
    speeds = np.linalg.norm(prims.commands, axis=1)
    assert speeds[0] == 0 and np.allclose(speeds[1:], 0.5)
    assert prims.stay == 0 and prims.horizontal_speed == pytest.approx(0.5)
    angles = np.degrees(np.arctan2(prims.commands[1:, 1], prims.commands[1:, 0])) % 360
    assert np.allclose(angles, np.arange(0, 360, 45))
    assert Radial(0.5, headings=4).m == 5 and Radial(0.5, headings=0).names == ("stay",)


def test_grid4_and_altitude_steps():
    g = Grid4(1.0)
    assert g.names == ("stay", "E", "N", "W", "S") and np.abs(g.commands).sum() == 4
    a = AltitudeSteps(Radial(0.5), (-0.5, 0.0, 0.5))
    assert a.m == 27 and a.climb_rate == 0.5 and a.names[a.stay] == "stay" and a.stay == 0
    assert a.names[:2] == ("stay", "E") and a.names[9] == "stay@-0.5m/s"  # level first
    assert "E@+0.5m/s" in a.names and "stay@-0.5m/s" in a.names
    with pytest.raises(InvalidArgumentError, match="stay"):
        AltitudeSteps(Radial(0.5), (0.5,))
    with pytest.raises(InvalidArgumentError, match="distinct"):
        AltitudeSteps(Radial(0.5), (0.0, 0.0))
    with pytest.raises(InvalidArgumentError, match="stay"):
        Primitives(np.ones((2, 3)), ["a", "b"])


def test_kinematic_paths_are_straight_at_the_commanded_speed():
    prims = Radial(0.5)
    c = candidates(_state(10, 10, 3.5), prims, Kinematic(), WORLD, 0.1, 20, (1.0, 10.0))
    assert c.paths.shape == (9, 20, 3) and c.offsets.tolist() == [0, 9]
    end = c.paths[:, -1, :2] - [10, 10]
    assert np.allclose(np.linalg.norm(end, axis=1)[1:], 1.0)  # 0.5 m/s for 2 s
    assert np.allclose(c.paths[0, :, :2], [10, 10]) and np.allclose(c.paths[..., 2], 3.5)
    assert np.allclose(c.paths[1, :, 0] - 10, 0.05 * np.arange(1, 21))


def test_candidates_leaving_the_world_or_altitude_limits_are_dropped():
    prims = AltitudeSteps(Radial(0.5), (-0.5, 0.0, 0.5))
    state = _state([0.5, 10, 1.2], [10, 10, 3.5], [19.8, 19.8, 9.9])
    c = candidates(state, prims, Kinematic(), WORLD, 0.1, 20, (1.0, 10.0))
    counts = c.counts().tolist()
    # Robot 0: west-bound moves leave the world, descending leaves z_min; robot 2: corner and z_max.
    assert counts[1] == 27 and counts[0] < 27 and counts[2] < counts[0]
    for j in range(3):
        rows = slice(c.offsets[j], c.offsets[j + 1])
        assert c.names[rows][c.stay[j]] == "stay"
        assert WORLD.contains(c.paths[rows, :, :2], tol=1e-9).all()
        assert ((c.paths[rows, :, 2] >= 1.0 - 1e-9) & (c.paths[rows, :, 2] <= 10 + 1e-9)).all()
    names0 = set(c.names[: c.offsets[1]])
    assert "W" not in names0 and "E" in names0 and "stay@-0.5m/s" not in names0


def test_acceleration_limit_bounds_the_velocity_change_and_keeps_stay_inside():
    prims = Radial(0.5)
    a = 0.5
    state = _state([19.9, 10, 3.5], v=[0.5, 0, 0])  # flying at a wall
    c = candidates(state, prims, AccelerationLimited(a), WORLD, 0.1, 20, (1.0, 10.0))
    stay = c.paths[c.stay[0]]
    assert WORLD.contains(c.paths[..., :2], tol=1e-9).all()
    assert stay[-1, 0] == pytest.approx(20.0)  # braked against the wall
    for rows in range(c.paths.shape[0]):
        p = np.concatenate([state.positions, c.paths[rows]])
        v = np.diff(p, axis=0) / 0.1
        assert (np.linalg.norm(v, axis=1) <= 0.5 + 1e-9).all()
    free = candidates(_state([10, 10, 3.5], v=[0.5, 0, 0]), prims, AccelerationLimited(a),
                      WORLD, 0.1, 20, (1.0, 10.0))
    for rows in range(9):
        p = np.concatenate([[[10, 10, 3.5]], free.paths[rows]])
        v = np.concatenate([[[0.5, 0, 0]], np.diff(p, axis=0) / 0.1])
        assert (np.linalg.norm(np.diff(v, axis=0), axis=1) <= a * 0.1 + 1e-9).all()
    west = free.paths[free.names.index("W")]
    assert west[-1, 0] > 10 - 1.0 + 0.2  # it must first stop: well short of the ideal 1 m
    with pytest.raises(InvalidArgumentError, match="max_accel"):
        AccelerationLimited(0.0)
