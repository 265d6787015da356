"""Metrics and the trace file, alone."""

from __future__ import annotations

import numpy as np
import pytest

from mgc.errors import InvalidArgumentError
from mgc.sim.metrics import TRACE_COLUMNS, Metrics, Trace, nearest_teammate
from mgc.sim.planners import Plan
from mgc.sim.sensors import DiscSensor


def test_step_counts_and_quality_are_the_papers_q():
    sensor = DiscSensor(60.0)
    m = Metrics("inverse-min-distance")
    m.start(sensor, rounds=1, steps=2)
    robots = np.array([[0.0, 0.0, 2.0], [5.0, 0.0, 3.0]])
    targets = np.array([[0.0, 0.0], [5.0, 1.0], [0.5, 0.0], [20.0, 20.0]])
    rng = np.random.default_rng(0)
    m.step(1, sensor.observe(0.1, robots, targets, rng), targets, held=3)
    assert m.tracked[1] == 3 and m.held[1] == 3 and m.t[1] == 0.1
    assert m.quality[1] == pytest.approx(1 / 2.0 + 1 / np.hypot(3, 1) + 1 / np.hypot(2, 0.5))
    m.step(2, sensor.observe(0.2, robots, targets[3:], rng), targets[3:], held=0)
    rec = m.round(0, 0.0, Plan(np.zeros(2, int), 1.5, 2.0, "approximate", 0.01), 1.7,
                  candidates=18, planned_targets=3)
    assert rec["tracked"] == 1.5 and rec["held"] == 1.5
    assert rec["quality_per_tracked"] == pytest.approx(m.quality[1] / 3)
    s = m.summary(wall_seconds=0.5)
    assert s["mean_tracked"] == 1.5 and s["planner_seconds"] == 0.01
    assert s["mean_planned_objective"] == 1.5 and s["mean_realised_objective"] == 1.7


def test_trace_is_atomic(tmp_path):
    path = tmp_path / "t.csv"
    with Trace(path) as tr:
        tr.write(0.0, np.array([[1.0, 2.0, 3.5]]), np.array([2.0]), np.array([[1.0, 1.0]]),
                 np.array([True]))
        assert not path.exists()  # written to a temporary file until closed
    assert path.read_text().splitlines() == [",".join(TRACE_COLUMNS),
                                             "0,robot,0,1,2,3.5,2," + "," * 8,
                                             "0,target,0,1,1,0,,1" + "," * 8]
    with pytest.raises(RuntimeError):
        with Trace(tmp_path / "u.csv"):
            raise RuntimeError("interrupted")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["t.csv"]  # no partial file left


def test_start_forgets_and_the_kind_is_checked():
    m = Metrics()
    assert m.quality_kind == "inverse-min-distance" and m.t.shape == (1,)
    m.start(DiscSensor(), rounds=3, steps=4)
    assert m.t.shape == (13,) and m.rounds == [] and m.steps == 4
    assert m.describe() == {"model": "standard", "quality": "inverse-min-distance"}
    with pytest.raises(InvalidArgumentError, match="quality"):
        Metrics("sharpness")


def test_a_planners_stats_are_recorded_with_its_round():
    m = Metrics()
    m.start(DiscSensor(), rounds=2, steps=1)
    plain = m.round(0, 0.0, Plan(np.zeros(1, int), 0.0, None, "approximate", 0.0), 0.0,
                    candidates=9, planned_targets=0)
    talk = m.round(1, 2.0, Plan(np.zeros(1, int), 0.0, None, "approximate", 0.0,
                                stats={"messages": 12}), 0.0, candidates=9, planned_targets=0)
    assert "planner_stats" not in plain and talk["planner_stats"] == {"messages": 12}


def test_what_explains_tracking_views_spacing_and_reacquisitions():
    sensor = DiscSensor(60.0)  # radius 2.89 m at 5 m
    m = Metrics()
    m.start(sensor, rounds=1, steps=2, robots=2)
    robots = np.array([[0.0, 0.0, 5.0], [3.0, 4.0, 5.0]])
    targets = np.array([[1.5, 2.0], [0.5, 0.0], [30.0, 30.0]])  # the first in both footprints
    rng = np.random.default_rng(0)
    m.step(1, sensor.observe(0.1, robots, targets, rng), targets, held=2, reacquired=1)
    m.step(2, sensor.observe(0.2, robots, targets, rng), targets, held=2)
    rec = m.round(0, 0.0, Plan(np.zeros(2, int), 1.0, None, "approximate", 0.0), 1.0,
                  candidates=18, planned_targets=2)
    assert m.views[1] == 3 and m.tracked[1] == 2
    assert rec["views_per_target"] == pytest.approx(1.5)  # 6 views of 4 in-view target-steps
    assert rec["nearest_robot_distance"] == pytest.approx(5.0)
    assert rec["reacquired"] == 1
    s = m.summary(wall_seconds=0.0)
    assert s["mean_views_per_target"] == pytest.approx(1.5) and s["reacquired"] == 1
    assert s["mean_nearest_robot_distance"] == pytest.approx(5.0)
    alone = Metrics()
    alone.start(sensor, rounds=1, steps=1, robots=1)
    alone.step(1, sensor.observe(0.1, robots[:1], targets, rng), targets, held=1)
    one = alone.round(0, 0.0, Plan(np.zeros(1, int), 0.0, None, "approximate", 0.0), 0.0,
                      candidates=9, planned_targets=0)
    assert one["nearest_robot_distance"] is None and one["views_per_target"] == 1.0


def test_nearest_teammate_dense_and_by_tree_agree():
    rng = np.random.default_rng(2)
    xy = rng.random((600, 2)) * 100
    d = np.linalg.norm(xy[:, None] - xy[None], axis=-1)
    np.fill_diagonal(d, np.inf)
    assert np.allclose(nearest_teammate(xy), d.min(axis=1))
    assert np.allclose(nearest_teammate(xy[:50]), nearest_teammate(xy[:50].copy()))


@pytest.mark.parametrize("kind", ["inverse-min-distance", "binary-footprint", "inverse-distance"])
def test_the_quality_metric_from_pairs_is_the_block_one(kind):
    class Blocks(DiscSensor):
        relative = False

    rng = np.random.default_rng(5)
    robots = np.column_stack([rng.random((40, 2)) * 30, rng.uniform(2, 5, 40)])
    targets = rng.random((900, 2)) * 30
    got = []
    for sensor in (DiscSensor(), Blocks()):
        m = Metrics(kind)
        m.start(sensor, rounds=1, steps=1, robots=40)
        m.step(1, sensor.observe(0.1, robots, targets, rng), targets, held=0)
        got.append(m.quality[1])
    assert got[0] == got[1] and got[0] > 0


def test_the_trace_appends_the_footprint_corners_after_the_contract(tmp_path):
    assert TRACE_COLUMNS[:8] == ("t", "kind", "id", "x", "y", "z", "footprint_radius",
                                 "in_view")
    assert TRACE_COLUMNS[8:] == tuple(f"corner{c}_{a}" for c in range(4) for a in "xy")
    corners = np.array([[[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 1.0]]])
    with Trace(tmp_path / "t.csv") as tr:
        tr.write(0.5, np.array([[1.0, 0.5, 2.0]]), np.array([1.2]), np.zeros((0, 2)),
                 np.zeros(0, bool), corners)
    assert (tmp_path / "t.csv").read_text().splitlines()[1] == "0.5,robot,0,1,0.5,2,1.2,,0,0,2,0,2,1,0,1"
    with pytest.raises(InvalidArgumentError, match="at most 4 corners"):
        with Trace(tmp_path / "u.csv") as tr:
            tr.write(0.0, np.zeros((1, 3)), np.ones(1), np.zeros((0, 2)), np.zeros(0, bool),
                     np.zeros((1, 5, 2)))
