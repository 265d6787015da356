"""Robot motion and the round's candidates: straight lines, walls, altitude, acceleration
(the primitives themselves: tests/motion/test_primitives.py)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import mgc.sim.robots as robots
from mgc.errors import InvalidArgumentError
from mgc.motion.primitives import AltitudeSteps, Radial
from mgc.sim.robots import (AccelerationLimited, Kinematic, RobotMotion, RobotState,
                             candidates)
from mgc.sim.world import World

WORLD = World(20.0, 20.0)


def _state(*xyz, v=None):
    p = np.array(xyz, dtype=float).reshape(-1, 3)
    return RobotState(p, np.zeros_like(p) if v is None else np.array(v, float).reshape(-1, 3))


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


def _accelerations(start: RobotState, path: np.ndarray, dt: float) -> np.ndarray:
    """|v_s - v_{s-1}| / dt recomputed from positions, v_0 the state's velocity."""
    p = np.concatenate([start.positions[:1], path])
    v = np.concatenate([start.velocities[:1], np.diff(p, axis=0) / dt])
    return np.linalg.norm(np.diff(v, axis=0), axis=1) / dt


def test_acceleration_limit_bounds_the_velocity_change_and_keeps_stay_inside():
    prims = Radial(0.5)
    a = 0.5
    state = _state([19.7, 10, 3.5], v=[0.5, 0, 0])  # flying at a wall, able to stop
    c = candidates(state, prims, AccelerationLimited(a), WORLD, 0.1, 20, (1.0, 10.0))
    stay = c.paths[c.stay[0]]
    assert WORLD.contains(c.paths[..., :2], tol=1e-9).all()
    assert stay[-1, 0] == pytest.approx(19.7 + 0.225)  # braked: 0.1 (9 * 0.5 - 0.05 * 45) m
    assert "E" not in c.names  # it could not stop before the wall after a round east
    for rows in range(c.paths.shape[0]):
        p = np.concatenate([state.positions, c.paths[rows]])
        v = np.diff(p, axis=0) / 0.1
        assert (np.linalg.norm(v, axis=1) <= 0.5 + 1e-9).all()
        assert _accelerations(state, c.paths[rows], 0.1).max() <= a + 1e-9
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


def test_a_state_that_cannot_stop_inside_is_refused_not_clipped():
    # 0.1 m from the wall at 0.5 m/s needs 0.225 m to stop: no candidate, not even braking.
    state = _state([10, 10, 3.5], [19.9, 10, 3.5], v=[[0, 0, 0], [0.5, 0, 0]])
    with pytest.raises(InvalidArgumentError, match=r"robots\[1\].*cannot come to rest"):
        candidates(state, Radial(0.5), AccelerationLimited(0.5), WORLD, 0.1, 20, (1.0, 10.0))
    down = _state([10, 10, 1.05], v=[0, 0, -0.5])  # the altitude floor too
    with pytest.raises(InvalidArgumentError, match=r"robots\[0\]"):
        candidates(down, AltitudeSteps(Radial(0.5), (-0.5, 0.0, 0.5)), AccelerationLimited(0.5),
                   WORLD, 0.1, 20, (1.0, 10.0))


@pytest.mark.parametrize("a", [0.05, 0.2, 0.5, 3.0])
def test_braking_distance_in_closed_form_is_the_roll_out(a):
    rng = np.random.default_rng(7)
    v = rng.uniform(-1.0, 1.0, (40, 3))
    v[0] = 0.0
    v[1] = [0.5, 0.0, 0.0]  # s / L an integer
    motion = AccelerationLimited(a)
    closed = motion.stopping(v, 0.1)
    rolled = RobotMotion.stopping(motion, v, 0.1)  # the generic roll-out of "stay"
    assert np.allclose(closed, rolled, rtol=1e-12, atol=1e-12)
    assert not closed[0].any() and not Kinematic().stopping(v, 0.1).any()
    # Along the velocity, never against it.
    assert ((closed * v).sum(axis=1) >= 0).all()


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), a=st.sampled_from([0.1, 0.3, 1.0]),
       climb=st.booleans())
def test_any_sequence_of_choices_from_rest_keeps_every_limit(seed, a, climb):
    """From rest, whatever a planner chooses round after round, every step obeys the
    acceleration limit and stays inside the world and the altitudes, and stay is feasible."""
    rng = np.random.default_rng(seed)
    world = World(4.0, 4.0)
    prims = AltitudeSteps(Radial(0.5), (-0.5, 0.0, 0.5)) if climb else Radial(0.5)
    motion = AccelerationLimited(a)
    state = RobotState.at_rest(rng.uniform(0.5, 3.5, (3, 2)), 1.5)
    dt, S, z = 0.1, 20, (1.0, 2.5)
    for _ in range(12):
        c = candidates(state, prims, motion, world, dt, S, z)
        pick = c.offsets[:-1] + np.floor(rng.random(3) * c.counts()).astype(np.int64)
        for j, row in enumerate(pick):
            one = RobotState(state.positions[j:j + 1], state.velocities[j:j + 1])
            assert _accelerations(one, c.paths[row], dt).max() <= a * (1 + 1e-9) + 1e-12
        flown = c.paths[pick]
        assert world.contains(flown[..., :2], tol=1e-9).all()
        assert (flown[..., 2] >= z[0] - 1e-9).all() and (flown[..., 2] <= z[1] + 1e-9).all()
        state = RobotState(flown[:, -1].copy(), c.velocities[pick])


def test_robots_at_rest():
    s = RobotState.at_rest(np.array([[1.0, 2.0], [3.0, 4.0]]), 3.5)
    assert s.k == 2 and s.positions.tolist() == [[1, 2, 3.5], [3, 4, 3.5]]
    assert not s.velocities.any()


@pytest.mark.parametrize("name", ["Primitives", "Radial", "Grid4", "AltitudeSteps"])
def test_the_primitives_moved_to_mgc_motion(name):
    import mgc.motion.primitives as primitives

    with pytest.warns(DeprecationWarning, match=f"moved to mgc.motion.primitives.{name}"):
        assert getattr(robots, name) is getattr(primitives, name)
    with pytest.warns(DeprecationWarning, match="deprecated"):
        assert robots.PRIMITIVES == {"radial": primitives.Radial, "grid4": primitives.Grid4}
