"""Planning: the planners and baselines, the round a planner sees, and planner names."""

from __future__ import annotations

import numpy as np
import pytest

import mgc
from mgc.errors import InvalidArgumentError
from mgc.motion.primitives import Radial
from mgc.sim.beliefs import Belief, NoBelief
from mgc.sim.communication import Complete
from mgc.sim.estimators import MovingAverage, Tracks
from mgc.sim.objectives import QualityObjective, round_instance
from mgc.sim.planners import (Plan, RandomPlanner, Round, SolverPlanner, StayPlanner,
                              make_planner, planner_names)
from mgc.sim.robots import Kinematic, candidates
from mgc.sim.sensors import DiscSensor

from .conftest import WORLD, planning_round



def test_no_targets_gives_an_empty_instance_that_every_planner_handles():
    state, cands, targets = planning_round(3, 0, 0)
    inst = round_instance(state.positions, cands, targets, DiscSensor(), "inverse-min-distance")
    assert inst.n_targets == 0 and inst.nnz == 0
    for name in ("greedy", "ilp", "random", "stay"):
        plan = make_planner(name).plan(inst, cands, np.random.default_rng(0))
        assert plan.objective == 0.0 and plan.assignment.shape == (3,)


def test_solver_planner_keeps_the_result_and_baselines_are_what_they_say():
    state, cands, targets = planning_round(6, 80, 4)
    inst = round_instance(state.positions, cands, targets, DiscSensor(), "inverse-min-distance")
    rng = np.random.default_rng(0)
    g = SolverPlanner("greedy").plan(inst, cands, rng)
    opt = SolverPlanner("ilp").plan(inst, cands, rng)
    assert opt.status == "optimal" and opt.bound == pytest.approx(opt.objective)
    assert opt.objective >= g.objective - 1e-12 >= opt.objective / 2 - 1e-12
    assert g.objective == pytest.approx(mgc.evaluate(inst, g.assignment))
    stay = StayPlanner().plan(inst, cands, rng)
    assert np.array_equal(stay.assignment, cands.stay) and stay.status == "approximate"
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


def _round_context(belief=None, seed=3):
    state, cands, _ = planning_round(4, 0, seed)
    rng = np.random.default_rng(seed)
    tracks = Tracks(0.0, np.arange(20), rng.random((20, 2)) * 30, rng.normal(0, 0.5, (20, 2)))
    times = 0.1 * np.arange(1, 21)
    return Round(0, 0.0, times, 0.1, state, cands, tracks, MovingAverage(), belief or NoBelief(),
                 Complete().network(state.positions), WORLD, DiscSensor(),
                 QualityObjective("inverse-min-distance"), Radial(0.5), Kinematic(),
                 (1.0, 10.0), np.random.default_rng(0))


class Ring(Belief):
    """Two fixed points, worth 0.25 each."""

    name = "ring"

    def points(self, tracks, times):
        return np.broadcast_to([[5.0, 5.0], [6.0, 5.0]], (len(times), 2, 2)).copy(), \
            np.array([0.25, 0.25])


def test_the_round_instance_is_the_tracks_predicted_then_the_beliefs_points():
    now = _round_context()
    predicted = now.tracks.predict(now.times, WORLD)
    want = round_instance(now.robots.positions, now.candidates, predicted, now.sensor,
                          "inverse-min-distance")
    assert now.targets[1] is None and np.array_equal(now.targets[0], predicted)
    assert np.array_equal(now.instance.qualities.toarray(), want.qualities.toarray())
    ring = _round_context(Ring())
    positions, weights = ring.targets
    assert positions.shape == (20, 22, 2) and weights.tolist() == [1.0] * 20 + [0.25, 0.25]
    assert ring.instance.n_targets == 22
    assert np.array_equal(ring.instance.qualities.toarray()[:, :20], want.qualities.toarray())


def test_plan_round_plans_the_rounds_instance_and_a_lookahead_planner_sees_the_round():
    now = _round_context()
    plan = SolverPlanner("greedy").plan_round(now)
    assert plan.objective == pytest.approx(mgc.evaluate(now.instance, plan.assignment))

    class Ahead(StayPlanner):
        """Rolls each robot's candidates one more round forward (a lookahead's first step)."""

        name = "ahead"
        seen: list = []

        def plan_round(self, now):
            later = candidates(now.robots, now.primitives, now.robot_motion, now.world, now.dt,
                               now.times.size, now.z_limits)
            self.seen.append((now.index, later.k, now.network.complete))
            return super().plan_round(now)

    plan = Ahead().plan_round(now)
    assert Ahead.seen == [(0, 4, True)] and np.array_equal(plan.assignment, now.candidates.stay)


def test_baselines_moved_to_the_registry():
    import mgc.sim.planners as planners

    with pytest.warns(DeprecationWarning, match="deprecated"):
        assert planners.BASELINES == {"random": RandomPlanner, "stay": StayPlanner}


def test_a_decentralised_planner_reads_the_estimator_and_reports_its_counts():
    now = _round_context()

    class Talker(StayPlanner):
        name = "talker"

        def plan_round(self, now):
            plan = super().plan_round(now)
            sent = int(now.network.pairs().shape[0]) * now.tracks.n
            return Plan(plan.assignment, plan.objective, None, plan.status, plan.seconds,
                        stats={"messages": sent, "window": now.estimator.window})

    plan = Talker().plan_round(now)
    assert plan.stats == {"messages": 6 * 20, "window": 5}


@pytest.mark.parametrize("method", ["greedy", "local-search", "ilp"])
def test_prepare_loads_the_compiled_kernel_large_rounds_use(method, monkeypatch):
    """Issue 22: greedy's numba compilation (1.15 s) was inside the first large round's
    wall time because the warm-up instance was small enough for the numpy engine."""
    import mgc.solvers.greedy as greedy

    monkeypatch.setattr(greedy, "_COMPILED", None)
    SolverPlanner(method).prepare()
    assert greedy._kernel_loaded()
    state, cands, targets = planning_round(80, 3000, 9)  # a round that runs the kernel
    inst = round_instance(state.positions, cands, targets, DiscSensor(), "inverse-min-distance")
    assert greedy.resolve_engine(inst, "auto") == "numba"
