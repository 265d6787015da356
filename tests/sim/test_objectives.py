"""Objectives: the round's instance against an unpruned computation, weights, scoring."""

from __future__ import annotations

import numpy as np
import pytest

import mgc.sim.planners as planners
from mgc.errors import InvalidArgumentError
from mgc.motion.primitives import AltitudeSteps, Radial
from mgc.sim.objectives import Objective, QualityObjective, round_instance
from mgc.sim.sensors import CameraSensor, DiscSensor, level_poses

from .conftest import planning_round



@pytest.mark.parametrize("sensor", [DiscSensor(60.0), CameraSensor()], ids=["disc", "camera"])
@pytest.mark.parametrize("kind", ["inverse-min-distance", "binary-footprint"])
def test_pruned_instance_equals_the_unpruned_computation(sensor, kind):
    prims = AltitudeSteps(Radial(0.5), (-0.5, 0.0, 0.5))
    state, cands, targets = planning_round(12, 400, 1, prims)
    inst = round_instance(state.positions, cands, targets, sensor, kind)
    full = sensor.qualities(kind, level_poses(cands.paths), targets)  # every pair
    assert inst.n_candidates == cands.paths.shape[0] and inst.n_targets == 400
    assert np.array_equal(inst.offsets, cands.offsets)
    assert np.allclose(inst.qualities.toarray(), full, rtol=0, atol=0)
    assert inst.nnz > 50  # the scene is not empty
    assert inst.trajectory_names == cands.names


def test_weights_scale_each_target_and_zero_drops_it():
    state, cands, targets = planning_round(6, 80, 4)
    objective = QualityObjective("inverse-min-distance")
    plain = objective.instance(state.positions, cands, targets, DiscSensor())
    weights = np.where(np.arange(80) % 2 == 0, 0.5, 0.0)
    weighted = objective.instance(state.positions, cands, targets, DiscSensor(), weights)
    assert np.allclose(weighted.qualities.toarray(), plain.qualities.toarray() * weights)
    assert weighted.nnz < plain.nnz and set(weighted.indices.tolist()) <= set(range(0, 80, 2))
    assert objective.describe() == {"model": "quality", "quality": "inverse-min-distance"}
    with pytest.raises(InvalidArgumentError, match="quality"):
        QualityObjective("sharpness")


def test_an_objective_is_a_class_with_one_method():
    class Count(Objective):
        name = "count"

        def instance(self, start, cands, targets, sensor, weights=None):
            return round_instance(start, cands, targets, sensor, "binary-footprint", weights)

    state, cands, targets = planning_round(3, 30, 2)
    inst = Count().instance(state.positions, cands, targets, DiscSensor())
    assert set(inst.data.tolist()) <= {1.0} and Count().describe() == {"model": "count"}


def test_round_instance_moved_from_the_planners():
    with pytest.warns(DeprecationWarning, match="moved to mgc.sim.objectives.round_instance"):
        assert planners.round_instance is round_instance


class _BlockDisc(DiscSensor):
    """The disc, scored robot by robot (the general path of round_instance)."""

    relative = False


class _BlockCamera(CameraSensor):
    relative = False


@pytest.mark.parametrize("sensors", [(DiscSensor(60.0), _BlockDisc(60.0)),
                                     (CameraSensor(), _BlockCamera())], ids=["disc", "camera"])
@pytest.mark.parametrize("kind", ["inverse-min-distance", "binary-footprint", "inverse-distance"])
@pytest.mark.parametrize("k,n,seed", [(12, 400, 1), (40, 30, 2)])
def test_the_vectorised_instance_is_the_robot_by_robot_one_bit_for_bit(sensors, kind, k, n,
                                                                       seed, monkeypatch):
    fast, blocks = sensors
    alone = []
    original = type(fast).pair_qualities

    def spy(self, kind, robots, targets, **kw):
        alone.append(bool(np.any(kw.get("alone", False))))
        return original(self, kind, robots, targets, **kw)

    monkeypatch.setattr(type(fast), "pair_qualities", spy)
    state, cands, targets = planning_round(k, n, seed, AltitudeSteps(Radial(0.5), (0.0, 0.5)))
    weights = np.linspace(0.5, 1.5, n)
    for w in (None, weights):
        a = round_instance(state.positions, cands, targets, fast, kind, w)
        b = round_instance(state.positions, cands, targets, blocks, kind, w)
        assert a.nnz > 0
        for x, y in ((a.indptr, b.indptr), (a.indices, b.indices), (a.data, b.data)):
            assert x.dtype == y.dtype and np.array_equal(x, y)
    assert alone and (any(alone) == (n < k))  # the sparse scene has robots with one target


def test_inverse_area_is_scored_robot_by_robot():
    state, cands, targets = planning_round(3, 20, 5)
    assert DiscSensor().pair_qualities("inverse-area", cands.paths[:2, :, :],
                                       targets[:, :2].transpose(1, 0, 2)) is None
    inst = round_instance(state.positions, cands, targets, DiscSensor(), "inverse-area")
    full = DiscSensor().qualities("inverse-area", level_poses(cands.paths), targets)
    assert np.array_equal(inst.qualities.toarray(), full)


# ---------------------------------------------------------------------------- coverage, mix
def test_sampled_instants_end_at_the_round_end():
    from mgc.sim.objectives import sampled_instants

    assert sampled_instants(20, 4).tolist() == [4, 9, 14, 19]
    assert sampled_instants(20, 1).tolist() == [19]
    assert sampled_instants(3, 5).tolist() == [0, 1, 2]


def _coverage_by_hand(sensor, cands, targets, a, picked, weights):
    """Each target's weight times the fraction of the picked instants some chosen robot has
    it in view (the union over robots per instant)."""
    rows = cands.offsets[:-1] + np.asarray(a)
    poses = level_poses(cands.paths[rows])  # (k, S, 6)
    seen = sensor.visible(poses[:, :, None, :], targets[None])  # (k, S, n)
    union = seen.any(axis=0)[picked]  # (instants, n)
    return float((union.mean(axis=0) * weights).sum())


@pytest.mark.parametrize("sensor", [DiscSensor(60.0), CameraSensor()], ids=["disc", "camera"])
def test_coverage_objective_is_the_fraction_of_instants_in_view(sensor):
    from mgc.objective import evaluate
    from mgc.sim.objectives import CoverageObjective, MixObjective, sampled_instants

    state, cands, targets = planning_round(4, 60, 5)
    weights = np.linspace(0.5, 1.5, 60)
    cov = CoverageObjective(instants=5)
    inst = cov.instance(state.positions, cands, targets, sensor, weights)
    assert inst.n_targets == 5 * 60 and inst.trajectory_names == cands.names
    picked = sampled_instants(20, 5)
    mix = MixObjective(instants=5, mix_weight=0.4)
    qual = QualityObjective()
    rng = np.random.default_rng(0)
    values = []
    for _ in range(12):
        a = np.floor(rng.random(4) * cands.counts()).astype(int)
        want = _coverage_by_hand(sensor, cands, targets, a, picked, weights)
        got = float(evaluate(inst, a))
        assert got == pytest.approx(want, rel=1e-12, abs=1e-12)
        values.append(got)
        q = float(evaluate(qual.instance(state.positions, cands, targets, sensor, weights), a))
        m = float(evaluate(mix.instance(state.positions, cands, targets, sensor, weights), a))
        assert m == pytest.approx(q + 0.4 * got, rel=1e-12)
    assert max(values) > 0  # the scene is not empty
    assert mix.describe() == {"model": "mix", "quality": "inverse-min-distance",
                              "instants": 5, "mix_weight": 0.4}


def test_objectives_are_selected_by_name_and_checked():
    from mgc.sim import SimulationConfig

    c = SimulationConfig.from_dict({"objective": "mix", "mix_weight": 0.5,
                                    "coverage_instants": 2})
    part = c.components().objective
    assert (part.name, part.mix_weight, part.coverage.instants) == ("mix", 0.5, 2)
    assert SimulationConfig.from_dict({"objective": "coverage"}).components().objective.name \
        == "coverage"
    with pytest.raises(InvalidArgumentError, match="coverage_instants"):
        SimulationConfig.from_dict({"objective": "coverage", "coverage_instants": 0})
    with pytest.raises(InvalidArgumentError, match="objective"):
        SimulationConfig.from_dict({"objective": "nonsense"})


@pytest.mark.parametrize("objective", ["coverage", "mix"])
def test_objectives_in_the_loop_are_deterministic(objective):
    from mgc.sim import simulate

    a = simulate(robots=2, targets=8, rounds=3, seed=4, objective=objective).to_dict()
    b = simulate(robots=2, targets=8, rounds=3, seed=4, objective=objective).to_dict()
    for d in (a, b):
        d["summary"].pop("wall_seconds"), d["summary"].pop("planner_seconds")
        for r in d["rounds"]:
            r.pop("planner_seconds")
    assert a == b and a["config"]["objective"] == objective
