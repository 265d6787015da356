"""Planning: the round's instance against an unpruned computation, planners and baselines."""

from __future__ import annotations

import numpy as np
import pytest

import mgc
from mgc.errors import InvalidArgumentError
from mgc.sim.planners import (RandomPlanner, SolverPlanner, StayPlanner, make_planner,
                              planner_names, round_instance)
from mgc.sim.robots import AltitudeSteps, Kinematic, Radial, RobotState, candidates
from mgc.sim.sensors import CameraSensor, DiscSensor, level_poses
from mgc.sim.world import World

WORLD = World(30.0, 30.0)


def _round(k, n, seed, prims=None, speed=0.6):
    rng = np.random.default_rng(seed)
    state = RobotState(np.column_stack([rng.random((k, 2)) * 30, rng.uniform(2.5, 4.5, k)]),
                       np.zeros((k, 3)))
    prims = prims or Radial(0.5)
    cands = candidates(state, prims, Kinematic(), WORLD, 0.1, 20, (1.0, 10.0))
    p0 = rng.random((n, 2)) * 30
    v = rng.uniform(-speed, speed, (n, 2))
    targets = WORLD.reflect(p0[None] + v[None] * (0.1 * np.arange(1, 21))[:, None, None])[0]
    return state, cands, targets


@pytest.mark.parametrize("sensor", [DiscSensor(60.0), CameraSensor()], ids=["disc", "camera"])
@pytest.mark.parametrize("kind", ["inverse-min-distance", "binary-footprint"])
def test_pruned_instance_equals_the_unpruned_computation(sensor, kind):
    prims = AltitudeSteps(Radial(0.5), (-0.5, 0.0, 0.5))
    state, cands, targets = _round(12, 400, 1, prims)
    inst = round_instance(state.positions, cands, targets, sensor, kind)
    full = sensor.qualities(kind, level_poses(cands.paths), targets)  # every pair
    assert inst.n_candidates == cands.paths.shape[0] and inst.n_targets == 400
    assert np.array_equal(inst.offsets, cands.offsets)
    assert np.allclose(inst.qualities.toarray(), full, rtol=0, atol=0)
    assert inst.nnz > 50  # the scene is not empty
    assert inst.trajectory_names == cands.names


def test_no_targets_gives_an_empty_instance_that_every_planner_handles():
    state, cands, targets = _round(3, 0, 0)
    inst = round_instance(state.positions, cands, targets, DiscSensor(), "inverse-min-distance")
    assert inst.n_targets == 0 and inst.nnz == 0
    for name in ("greedy", "ilp", "random", "stay"):
        plan = make_planner(name).plan(inst, cands, np.random.default_rng(0))
        assert plan.objective == 0.0 and plan.assignment.shape == (3,)


def test_solver_planner_keeps_the_result_and_baselines_are_what_they_say():
    state, cands, targets = _round(6, 80, 4)
    inst = round_instance(state.positions, cands, targets, DiscSensor(), "inverse-min-distance")
    rng = np.random.default_rng(0)
    g = SolverPlanner("greedy").plan(inst, cands, rng)
    opt = SolverPlanner("ilp").plan(inst, cands, rng)
    assert opt.status == "optimal" and opt.bound == pytest.approx(opt.objective)
    assert opt.objective >= g.objective - 1e-12 >= opt.objective / 2 - 1e-12
    assert g.objective == pytest.approx(mgc.evaluate(inst, g.assignment))
    stay = StayPlanner().plan(inst, cands, rng)
    assert np.array_equal(stay.assignment, cands.stay) and stay.status == "baseline"
    assert stay.bound is None and stay.objective == pytest.approx(mgc.evaluate(inst, stay.assignment))
    picks = np.array([RandomPlanner().plan(inst, cands, rng).assignment for _ in range(200)])
    assert (picks >= 0).all() and (picks < cands.counts()).all()
    assert len({tuple(p) for p in picks}) > 150  # it does vary


def test_planner_names_and_errors():
    names = planner_names()
    assert names[0] == "greedy" and "ilp" in names and names[-2:] == ["random", "stay"]
    assert "lp" not in names  # a relaxation returns no assignment
    with pytest.raises(InvalidArgumentError, match="unknown planner; known: greedy"):
        make_planner("nope")
    with pytest.raises(InvalidArgumentError, match="time_limit"):
        make_planner("ilp", time_limit=-1)
