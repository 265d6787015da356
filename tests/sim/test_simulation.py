"""The loop: physics checked from the trace CSV, determinism, common random numbers."""

from __future__ import annotations

import json

import numpy as np
import pytest

from mgc.sim.config import SimulationConfig
from mgc.sim.simulation import TIMING_FIELDS, Simulation, simulate, streams

from .conftest import read_trace, tiny


def _check_physics(cfg, res, trace_path, *, disc=True):
    tr = read_trace(trace_path)
    rob, tgt = tr["robot"], tr["target"]
    S, dt = cfg.steps_per_round, cfg.dt
    # One row per entity per sensing step, t = 0, dt, ..., rounds * round_seconds.
    assert np.allclose(rob["t"], np.arange(cfg.rounds * S + 1) * dt)
    assert rob["xyz"].shape[1] == cfg.robots and tgt["xyz"].shape[1] == cfg.targets
    # No robot faster than its limit (horizontal and vertical).
    step = np.diff(rob["xyz"], axis=0)
    horizontal = np.linalg.norm(step[..., :2], axis=-1) / dt
    assert horizontal.max() <= cfg.robot_speed * (1 + 1e-6) + 1e-6
    vertical = np.abs(step[..., 2]) / dt
    assert vertical.max() <= max(abs(r) for r in cfg.climb_rates) * (1 + 1e-6) + 1e-6
    if cfg.max_accel is not None:  # from rest, the velocity changes by at most max_accel dt
        v = np.concatenate([np.zeros((1,) + step.shape[1:]), step / dt])
        accel = np.linalg.norm(np.diff(v, axis=0), axis=-1) / dt
        assert accel.max() <= cfg.max_accel * (1 + 1e-4) + 1e-4  # the CSV's 10 digits
    assert (rob["xyz"][..., 2] >= cfg.z_min - 1e-9).all() and (rob["xyz"][..., 2] <= cfg.z_max + 1e-9).all()
    # Robots and targets stay in the world; targets on the ground; targets obey their speed.
    for xyz in (rob["xyz"], tgt["xyz"]):
        assert (xyz[..., :2] >= -1e-9).all() and (xyz[..., :2] <= cfg.world + 1e-9).all()
    assert (tgt["xyz"][..., 2] == 0).all()
    tstep = np.linalg.norm(np.diff(tgt["xyz"][..., :2], axis=0), axis=-1) / dt
    assert tstep.max() <= cfg.max_target_speed * (1 + 1e-6) + 1e-6
    # in_view agrees with the positions and radii.
    d = np.linalg.norm(tgt["xyz"][:, :, None, :2] - rob["xyz"][:, None, :, :2], axis=-1)
    margin = (d - rob["footprint_radius"][:, None, :]).min(axis=-1)  # (steps, n)
    seen = tgt["in_view"] == 1
    assert set(np.unique(tgt["in_view"])) <= {0.0, 1.0}
    if disc:
        assert "corners" not in rob
        clear = np.abs(margin) > 1e-6  # away from the rim (the CSV has 10 digits)
        assert np.array_equal(seen[clear], (margin <= 0)[clear])
    else:  # the camera's footprint: the polygon of the trace's corners, in its circle
        assert (margin[seen] <= 1e-6).all()
        assert seen.any()
        c = rob["corners"]  # (steps, k, 4, 2), counter-clockwise
        edge = np.roll(c, -1, axis=2) - c
        rel = tgt["xyz"][:, :, None, None, :2] - c[:, None]  # (steps, n, k, 4, 2)
        cross = edge[:, None, ..., 0] * rel[..., 1] - edge[:, None, ..., 1] * rel[..., 0]
        side = cross / np.linalg.norm(edge, axis=-1)[:, None]  # signed distance to each edge
        inside = side.min(axis=-1)  # > 0 inside a robot's footprint, < 0 outside
        best = inside.max(axis=-1)  # (steps, n)
        clear = np.abs(best) > 1e-6
        assert np.array_equal(seen[clear], (best > 0)[clear]) and clear.mean() > 0.99
    # The per-round "tracked" is the mean of the trace's counts over the round's steps.
    counts = seen.sum(axis=1)
    assert np.array_equal(counts, res.tracked)
    for r, rec in enumerate(res.rounds):
        assert rec["tracked"] == pytest.approx(counts[r * S + 1:(r + 1) * S + 1].mean(), abs=1e-12)
    assert res.summary["mean_tracked"] == pytest.approx(counts[1:].mean())
    # Quality is positive exactly when something is in view.
    assert np.array_equal(res.quality > 0, counts > 0)
    return tr


@pytest.mark.parametrize("params", [
    dict(),
    dict(planner="ilp"),
    dict(planner="random", target_motion="random-walk"),
    dict(planner="stay", target_motion="constant-velocity"),
    dict(estimator="kalman", noise=True),
    dict(max_accel=0.4, candidates="grid4", robot_speed=0.8),
    dict(climb_rates=[-0.5, 0.0, 0.5], altitude=3.0, z_min=1.5, z_max=5.0, targets=30),
    dict(world=8.0, start_side=8.0, targets=15, max_target_speed=1.5),  # walls are hit
], ids=["greedy", "ilp", "random-walk", "stay-cv", "kalman-noise", "accel-grid4", "altitude",
        "walls"])
def test_physics_from_the_trace(tmp_path, params):
    cfg = tiny(**params)
    res = Simulation(cfg).run(trace=tmp_path / "t.csv")
    _check_physics(cfg, res, tmp_path / "t.csv")
    if "climb_rates" in params:
        tr = read_trace(tmp_path / "t.csv")
        assert np.ptp(tr["robot"]["xyz"][..., 2]) > 0  # altitude does change
        assert np.ptp(tr["robot"]["footprint_radius"]) > 0


@pytest.mark.slow
@pytest.mark.parametrize("params", [
    dict(seed=3, rounds=20, max_accel=0.5, climb_rates=[-0.5, 0.0, 0.5]),  # 3.27 m/s^2 at z_min
    dict(seed=2, world=6.0, start_side=6.0, max_accel=0.2, rounds=30),  # 2.57 m/s^2 at a wall
], ids=["altitude-floor", "wall"])
def test_issue_22_the_acceleration_limit_holds_at_walls_and_altitude_bounds(tmp_path, params):
    cfg = SimulationConfig.from_dict(params)
    res = Simulation(cfg).run(trace=tmp_path / "t.csv")
    tr = _check_physics(cfg, res, tmp_path / "t.csv")
    xyz = tr["robot"]["xyz"]
    bound = xyz[..., 2].min() if "climb_rates" in params else min(xyz[..., :2].min(),
                                                                   cfg.world - xyz[..., :2].max())
    assert bound < (1.0 + 0.05 if "climb_rates" in params else 0.05)  # the limit was reached


def test_physics_with_the_camera_footprint(tmp_path):
    cfg = tiny(sensor="camera", targets=30)
    res = Simulation(cfg).run(trace=tmp_path / "t.csv")
    _check_physics(cfg, res, tmp_path / "t.csv", disc=False)


def _strip(doc):
    doc = json.loads(json.dumps(doc))
    for key in TIMING_FIELDS:
        doc["summary"].pop(key)
        for r in doc["rounds"]:
            r.pop(key, None)
    return doc


@pytest.mark.parametrize("params", [dict(), dict(planner="ilp", noise=True),
                                    dict(planner="random")])
def test_same_seed_same_document(params):
    a = simulate(tiny(**params)).to_dict()
    b = simulate(tiny(**params)).to_dict()
    assert _strip(a) == _strip(b)
    c = simulate(tiny(**{**params, "seed": 4})).to_dict()
    assert _strip(a) != _strip(c)
    assert a["summary"]["wall_seconds"] > 0 and a["summary"]["planner_seconds"] >= 0


def test_document_contract():
    doc = simulate(tiny()).to_dict()
    assert set(doc) == {"format", "version", "config", "rounds", "summary"}
    assert (doc["format"], doc["version"]) == ("mgc-simulation", 1)
    for key in ("robots", "targets", "rounds", "round_seconds", "max_target_speed",
                "robot_speed", "altitude", "world", "planner", "seed", "footprint_radius",
                "sensing_rate"):
        assert key in doc["config"]
    for r in doc["rounds"]:
        assert {"round", "start", "tracked", "quality", "planned_objective", "planned_bound",
                "planner_status", "planner_seconds"} <= set(r)
    assert [r["start"] for r in doc["rounds"]] == [0.0, 2.0, 4.0, 6.0]
    assert {"mean_tracked", "mean_quality", "wall_seconds", "planner_seconds"} <= set(doc["summary"])
    assert all(r["planner_status"] in ("approximate", "optimal") for r in doc["rounds"])
    json.dumps(doc, allow_nan=False)


def test_common_random_numbers_across_planners_and_team_sizes():
    runs = [simulate(tiny(**p), record_paths=True) for p in
            (dict(), dict(planner="random"), dict(robots=6, planner="ilp"), dict(robots=1))]
    ref = runs[0].target_paths
    for other in runs[1:]:
        assert np.array_equal(other.target_paths, ref)
    # Robot j starts at the same place in every team that has a robot j.
    assert np.array_equal(runs[2].robot_paths[0, :3], runs[0].robot_paths[0])
    assert np.array_equal(runs[3].robot_paths[0, 0], runs[0].robot_paths[0, 0])
    # ... while the robots' choices differ.
    assert not np.array_equal(runs[0].robot_paths, runs[1].robot_paths)
    # The streams are independent of one another.
    s = streams(3)
    assert len({g.random() for g in s.values()}) == len(s)


def test_more_robots_and_better_planners_track_more_on_average():
    """A sanity check on a few seeds (the study with confidence intervals is in analysis/)."""
    def mean(**p):
        return np.mean([simulate(tiny(rounds=6, targets=30, seed=s, **p)).summary["mean_tracked"]
                        for s in range(4)])
    assert mean(robots=6) > mean(robots=1)
    assert mean(planner="greedy") > mean(planner="stay")


def test_realised_objective_scores_what_was_flown():
    res = simulate(tiny(max_target_speed=0.0, noise=False, rounds=3))
    for r in res.rounds[1:]:  # static targets: after round 0 the predictions are exact
        assert r["realised_objective"] >= r["planned_objective"] - 1e-9


def test_parts_given_as_objects_keep_common_random_numbers():
    """A trial with the config's parts given as objects is the config's trial; another
    planner object flies other paths over the same targets."""
    from mgc.sim import PaperMotion, SolverPlanner, StayPlanner

    cfg = tiny()
    ref = simulate(cfg, record_paths=True)
    same = Simulation(cfg, targets=PaperMotion(cfg.max_target_speed),
                      planner=SolverPlanner("greedy")).run(record_paths=True)
    assert _strip(same.to_dict())["rounds"] == _strip(ref.to_dict())["rounds"]
    assert np.array_equal(same.robot_paths, ref.robot_paths)
    stay = Simulation(cfg, planner=StayPlanner()).run(record_paths=True)
    assert np.array_equal(stay.target_paths, ref.target_paths)
    assert np.allclose(stay.robot_paths[-1], stay.robot_paths[0])
    assert stay.description["components"] == {"planner": {"planner": "stay"}}


def test_from_config_and_simulate_with_registered_parameters():
    a = Simulation.from_config({"robots": 2, "targets": 6, "rounds": 2, "seed": 3,
                                "max_target_speed": 0.75, "objective": "quality"})
    b = simulate(tiny(robots=2, targets=6, rounds=2), objective="quality")
    plain = simulate(tiny(robots=2, targets=6, rounds=2))
    assert _strip(a.run().to_dict()) == _strip(b.to_dict()) == _strip(plain.to_dict())
    assert b.config.objective == "quality" and "objective" not in b.description


def test_building_a_large_simulation_compiles_what_its_run_uses(monkeypatch):
    """Warm-up is outside the timings at every size: the planner's kernel and the spatial
    index are loaded when the simulation is built, before ``run`` starts its clock."""
    import mgc.solvers.greedy as greedy
    from mgc.sim import _pairs

    monkeypatch.setattr(_pairs, "_COMPILED", None)
    monkeypatch.setattr(greedy, "_COMPILED", None)
    Simulation(tiny(robots=2, targets=12))
    assert _pairs._COMPILED is None  # small: dense distances, nothing to compile
    sim = Simulation(tiny(robots=200, targets=400, rounds=1, world=60.0))
    assert _pairs._COMPILED is not None and greedy._kernel_loaded()
    calls = []
    monkeypatch.setattr(_pairs, "prepare", lambda: calls.append(1))
    monkeypatch.setattr(greedy, "_warm_up", lambda: calls.append(2))
    assert sim.run().summary["mean_tracked"] > 0 and calls == []
