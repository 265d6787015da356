"""Beliefs: the paper's (none), and that a belief is a class whose points join the round."""

from __future__ import annotations

import numpy as np
import pytest

from mgc.sim import SimulationConfig, Simulation
from mgc.sim.beliefs import Belief, GridBelief, NoBelief
from mgc.sim.estimators import Tracks
from mgc.sim.world import World


def test_no_belief_offers_no_points():
    tracks = Tracks(0.0, np.arange(3), np.zeros((3, 2)), np.zeros((3, 2)))
    points, weights = NoBelief().points(tracks, np.arange(5) * 0.1)
    assert points.shape == (5, 0, 2) and weights.shape == (0,)
    b = NoBelief()
    b.reset(10, World())  # nothing to keep
    assert b.describe() == {"model": "none"}


class LastSeen(Belief):
    """Lost targets are where they were last measured, worth half a tracked one."""

    name = "last-seen"

    def reset(self, n_targets, world):
        self.last = np.full((n_targets, 2), np.nan)
        self.calls = 0

    def observe(self, seen, network):
        self.calls += 1
        self.last[seen.ids] = seen.positions

    def points(self, tracks, times):
        lost = np.setdiff1d(np.flatnonzero(~np.isnan(self.last[:, 0])), tracks.ids)
        return np.broadcast_to(self.last[lost], (len(times), lost.size, 2)).copy(), \
            np.full(lost.size, 0.5)


def test_a_belief_is_fed_every_step_and_its_points_are_planned_for():
    cfg = SimulationConfig(robots=3, targets=30, rounds=6, seed=2, max_target_speed=1.0)
    belief = LastSeen()
    res = Simulation(cfg, belief=belief).run()
    assert belief.calls == cfg.rounds * cfg.steps_per_round + 1
    plain = Simulation(cfg).run()
    assert res.description["components"]["belief"] == {"model": "last-seen"}
    # the target paths are the same (common random numbers); the plans may differ
    assert res.rounds[0]["planned_targets"] == plain.rounds[0]["planned_targets"]
    assert [r["planned_objective"] for r in res.rounds] != \
        [r["planned_objective"] for r in plain.rounds]


# ---------------------------------------------------------------------------- the grid belief
def _grid(speed=0.5, **kw):
    from mgc.sim.sensors import DiscSensor

    return GridBelief(speed, DiscSensor(60.0), **kw)


def _seen(t, robots, ids=(), positions=None):
    from mgc.sim.sensors import Measurements

    ids = np.asarray(ids, dtype=np.int64)
    pos = np.zeros((0, 2)) if positions is None else np.asarray(positions, dtype=float)
    robots = np.asarray(robots, dtype=float)
    return Measurements(float(t), robots, (np.zeros(0, np.int64), np.zeros(0, np.int64)), ids,
                        pos)


def _no_tracks():
    return Tracks(0.0, np.zeros(0, np.int64), np.zeros((0, 2)), np.zeros((0, 2)))


def test_grid_belief_starts_where_measured_and_spreads_at_the_maximum_speed():
    b = _grid(0.5, unseen=False)
    b.reset(2, World(20.0, 20.0))
    far = [[100.0, 100.0, 3.5]]  # a robot that sees nothing of the world
    b.observe(_seen(0.0, far, [0], [[10.2, 10.7]]), None)
    assert b.active.tolist() == [True, False]
    assert np.flatnonzero(b.mass[0]).tolist() == [b.cell_of(np.array([[10.2, 10.7]]))[0]]
    for step in range(1, 41):  # 4 s at 0.5 m/s: 2 m, two cells of 1 m
        b.observe(_seen(step * 0.1, far), None)
        assert b.mass[0].sum() == pytest.approx(1.0, abs=1e-12)
    support = b.centres[b.mass[0] > 0]
    start = b.centres[b.cell_of(np.array([[10.2, 10.7]]))[0]]
    cheb = np.abs(support - start).max(axis=1)
    assert cheb.max() == pytest.approx(2.0) and support.shape[0] == 25
    # the reachable disc (2 m from the measurement) is inside the support, up to its cell
    ring = np.array([10.2, 10.7]) + 1.99 * np.column_stack(
        [np.cos(np.linspace(0, 6.28, 50)), np.sin(np.linspace(0, 6.28, 50))])
    assert (b.mass[0][b.cell_of(ring)] > 0).all()
    assert b.mass[1].sum() == 0.0  # never seen, no prior: no belief


def test_grid_belief_mass_stays_inside_the_walls_and_conserved():
    b = _grid(2.0, unseen=False, cell=1.0)
    b.reset(1, World(5.0, 3.0))
    far = [[100.0, 100.0, 3.5]]
    b.observe(_seen(0.0, far, [0], [[0.0, 0.0]]), None)  # a corner
    for step in range(1, 101):
        b.observe(_seen(step * 0.1, far), None)
    assert b.mass.shape == (1, 15)
    assert b.mass[0].sum() == pytest.approx(1.0, abs=1e-12)
    assert (b.mass[0] > 0).all()  # 10 s at 2 m/s reach the whole 5 x 3 world
    assert World(5.0, 3.0).contains(b.centres).all()


def test_grid_belief_removes_what_is_seen_and_renormalises():
    b = _grid(0.5, unseen=False)
    b.reset(1, World(20.0, 20.0))
    far = [[100.0, 100.0, 3.5]]
    b.observe(_seen(0.0, far, [0], [[10.5, 10.5]]), None)
    for step in range(1, 19):
        b.observe(_seen(step * 0.1, far), None)
    before = b.mass[0].copy()
    over = [[11.5, 10.5, 1.0]]  # footprint radius 0.58 m: the cell centred (11.5, 10.5) only
    b.observe(_seen(1.9, over), None)  # reach 0.95 m: no new spread
    gone = b.cell_of(np.array([[11.5, 10.5]]))[0]
    assert b.mass[0, gone] == 0.0 and before[gone] > 0
    assert b.mass[0].sum() == pytest.approx(1.0, abs=1e-12)
    rest = np.arange(400) != gone
    np.testing.assert_allclose(b.mass[0, rest], before[rest] / before[rest].sum())
    # everything seen: the target is anywhere out of view
    b2 = _grid(0.0, unseen=False)
    b2.reset(1, World(20.0, 20.0))
    b2.observe(_seen(0.0, far, [0], [[10.5, 10.5]]), None)
    b2.observe(_seen(0.1, [[10.5, 10.5, 1.0]]), None)
    assert b2.mass[0, b2.cell_of(np.array([[10.5, 10.5]]))[0]] == 0.0
    assert b2.mass[0].sum() == pytest.approx(1.0) and (b2.mass[0] > 0).sum() == 399


def test_grid_belief_points_are_lost_targets_only_weighted_by_value():
    b = _grid(0.5, unseen=True, value=2.0)
    b.reset(3, World(20.0, 20.0))
    assert b.mass.sum(axis=1) == pytest.approx([1.0, 1.0, 1.0])  # the start square prior
    lo, hi = World(20.0, 20.0).start_square
    inside = b.centres[b.mass[0] > 0]
    assert ((inside >= lo) & (inside <= hi)).all()
    tracks = Tracks(0.0, np.array([1]), np.zeros((1, 2)), np.zeros((1, 2)))
    times = np.arange(1, 21) * 0.1
    pts, w = b.points(tracks, times)
    assert pts.shape == (20, w.size, 2) and (pts == pts[:1]).all()
    assert w.sum() == pytest.approx(2.0 * 2)  # targets 0 and 2, worth 2 each
    assert World(20.0, 20.0).contains(pts).all()
    untracked = Tracks(0.0, np.arange(3), np.zeros((3, 2)), np.zeros((3, 2)))
    assert b.points(untracked, times)[1].size == 0
    assert b.describe()["model"] == "grid"


def test_grid_belief_in_the_loop_is_deterministic_and_registered():
    cfg = SimulationConfig.from_dict(dict(robots=3, targets=20, rounds=4, seed=3, belief="grid"))
    a, b = Simulation(cfg).run(), Simulation(cfg).run()
    strip = lambda rs: [{k: v for k, v in r.items() if "seconds" not in k} for r in rs]  # noqa: E731
    assert strip(a.rounds) == strip(b.rounds)
    assert cfg.replace(belief_cell=2.0).belief_cell == 2.0
    plain = Simulation(SimulationConfig(robots=3, targets=20, rounds=4, seed=3)).run()
    # the target paths are the same (common random numbers), the instances are not
    assert a.rounds[0]["planned_targets"] == plain.rounds[0]["planned_targets"]
    assert [r["planned_objective"] for r in a.rounds] != \
        [r["planned_objective"] for r in plain.rounds]


def test_grid_belief_refuses_bad_parameters():
    from mgc.errors import InvalidArgumentError

    with pytest.raises(InvalidArgumentError, match="belief_cell"):
        SimulationConfig.from_dict({"belief": "grid", "belief_cell": 0.0})
    with pytest.raises(InvalidArgumentError, match="sensor"):
        GridBelief(0.5, "disc")
