"""The simulator with radios (issue 23): the range model with drops and latency, per-robot
tracks, decentralised planners over the round's network, the communication CSV -- and the
central answers back when every robot hears every other."""

from __future__ import annotations

import csv

import numpy as np
import pytest

from mgc.errors import InvalidArgumentError
from mgc.sim.communication import Complete, Network, Range
from mgc.sim.estimators import KalmanCV, MovingAverage, PerRobot
from mgc.sim.sensors import Measurements
from mgc.sim.simulation import TIMING_FIELDS, Simulation, simulate

from .conftest import tiny


def _doc(res):
    """The trial's document without its timings and what only the planner says of itself
    (its bound, status and counts): what was flown and tracked."""
    def strip(x):
        if isinstance(x, dict):
            return {k: strip(v) for k, v in x.items() if k not in TIMING_FIELDS
                    and k not in ("planner_stats", "planned_bound", "planner_status")}
        if isinstance(x, list):
            return [strip(v) for v in x]
        return x
    doc = res.to_dict()
    return {"rounds": strip(doc["rounds"]), "summary": strip(doc["summary"])}


# ---------------------------------------------------------------------- the range model
def test_range_network_drops_and_latency():
    xy = np.array([[0.0, 0, 3], [1.5, 0, 3], [9, 9, 3], [3, 0, 3]])
    net = Range(2.0).network(xy)
    assert net.pairs().tolist() == [[0, 1], [1, 3]] and net.delivered is None
    assert [a.tolist() for a in net.messages()] == [[0, 1, 1, 3], [1, 3, 0, 1]]
    assert Range(float("inf")).network(xy).complete
    assert Range(0.0).network(xy).pairs().shape == (0, 2)
    lossy = Range(50.0, drop_rate=0.3, latency=2)
    lossy.start(np.random.default_rng(0))
    nets = [lossy.network(xy) for _ in range(400)]
    share = np.mean([n.delivered.mean() for n in nets])
    assert abs(share - 0.7) < 0.03 and nets[0].latency == 2
    again = Range(50.0, drop_rate=0.3, latency=2)
    again.start(np.random.default_rng(0))
    assert np.array_equal(again.network(xy).delivered, nets[0].delivered)
    assert Range(50.0, drop_rate=1.0).network(xy).messages()[0].size == 0
    assert lossy.describe() == {"model": "range", "comm_range": 50.0, "drop_rate": 0.3,
                                "latency": 2}
    for bad in (dict(comm_range=-1.0), dict(comm_range=1.0, drop_rate=1.5),
                dict(comm_range=1.0, latency=-1)):
        with pytest.raises(InvalidArgumentError):
            Range(**bad)
    with pytest.raises(InvalidArgumentError, match="delivered"):
        Network(3, [[0, 1]], delivered=np.ones((2, 2), dtype=bool))


# ---------------------------------------------------------------------- per-robot tracks
def _seen(t, k, pairs, n):
    j, i = (np.array(a, dtype=np.int64) for a in zip(*pairs)) if pairs else (
        np.zeros(0, dtype=np.int64),) * 2
    ids = np.unique(i)
    return Measurements(t, np.zeros((k, 3)), (j, i), ids, np.column_stack([ids * 1.0 + t, ids * 0.0]))


def test_estimators_grow():
    for est in (MovingAverage(3, timeout=1.0), KalmanCV(timeout=1.0)):
        est.reset(2)
        est.update(0.0, np.array([0, 1]), np.array([[0.0, 0], [1, 1]]))
        est.grow(4)
        assert est.held(0.0).tolist() == [True, True, False, False]
        est.update(0.1, np.array([3]), np.array([[5.0, 5]]))
        assert est.tracks(0.1).ids.tolist() == [0, 1, 3]


def test_per_robot_tracks_share_over_the_network():
    """Robot 0 sees target 2, robot 1 target 0; on a link 0-1 they share, robot 2 (alone)
    knows only its own; a dropped message is not heard; latency delays."""
    est = PerRobot(MovingAverage(5, timeout=2.0))
    est.reset(3)
    link = Network(3, [[0, 1]])
    est.observe(_seen(0.0, 3, [(0, 2), (1, 0), (2, 1)], 3), link)
    assert est.robot_tracks(0, 0.0).ids.tolist() == [0, 2]
    assert est.robot_tracks(1, 0.0).ids.tolist() == [0, 2]
    assert est.robot_tracks(2, 0.0).ids.tolist() == [1]
    assert est.held(0.0).tolist() == [True, True, True]
    assert est.tracks(0.0).ids.tolist() == [0, 1, 2]
    everyone = [est.robot_tracks(r, 0.0).ids.tolist() for r in range(3)]
    assert [t.ids.tolist() for t in est.every_robot_tracks(3, 0.0)] == everyone
    # 0 -> 1 dropped: robot 1 does not learn target 2
    est = PerRobot(MovingAverage(5, timeout=2.0))
    est.reset(3)
    est.observe(_seen(0.0, 2, [(0, 2), (1, 0)], 3), Network(2, [[0, 1]], delivered=[[False, True]]))
    assert est.robot_tracks(1, 0.0).ids.tolist() == [0] and est.robot_tracks(0, 0.0).ids.tolist() == [0, 2]
    # latency 2: robot 1 hears robot 0's measurement two steps later
    est = PerRobot(MovingAverage(5, timeout=2.0))
    est.reset(3)
    lag = Network(2, [[0, 1]], latency=2)
    est.observe(_seen(0.0, 2, [(0, 2)], 3), lag)
    assert est.robot_tracks(1, 0.0).ids.tolist() == []
    est.observe(_seen(0.1, 2, [], 3), lag)
    assert est.robot_tracks(1, 0.1).ids.tolist() == []
    est.observe(_seen(0.2, 2, [], 3), lag)
    assert est.robot_tracks(1, 0.2).ids.tolist() == [2]
    with pytest.raises(InvalidArgumentError, match="base estimator"):
        PerRobot(PerRobot(MovingAverage()))
    with pytest.raises(InvalidArgumentError, match="observe"):
        est.update(0.0, np.array([0]), np.array([[0.0, 0.0]]))


def test_per_robot_tracks_on_a_complete_network_are_the_central_ones():
    """Every robot hears every measurement at once: each robot's tracks are the central
    estimator's, for either filter."""
    for make in (lambda: MovingAverage(5, timeout=2.0), lambda: KalmanCV(timeout=2.0)):
        central, per = make(), PerRobot(make())
        central.reset(6)
        per.reset(6)
        rng = np.random.default_rng(1)
        for step in range(30):
            t = 0.1 * step
            pairs = [(int(rng.integers(3)), int(i)) for i in range(6) if rng.random() < 0.6]
            seen = _seen(t, 3, sorted(set(pairs)), 6)
            central.update(t, seen.ids, seen.positions)
            per.observe(seen, Complete().network(np.zeros((3, 3))))
        want = central.tracks(3.0)
        for r in range(3):
            got = per.robot_tracks(r, 3.0)
            assert got.ids.tolist() == want.ids.tolist()
            assert np.allclose(got.positions, want.positions) and np.allclose(got.velocities, want.velocities)


# ---------------------------------------------------------------------- trials
@pytest.mark.parametrize("method", ["distributed-greedy", "cbba"])
def test_a_complete_network_gives_the_central_trial(method):
    """With every robot hearing every other, distributed-greedy and cbba fly greedy's trial,
    with the team's tracks and with per-robot tracks alike."""
    want = _doc(simulate(tiny(robots=4, targets=20, rounds=4, planner="greedy")))
    assert _doc(simulate(tiny(robots=4, targets=20, rounds=4, planner=method))) == want
    per = simulate(tiny(robots=4, targets=20, rounds=4, planner=method, estimator="per-robot"))
    assert _doc(per) == want
    stats = per.rounds[-1]["planner_stats"]
    assert stats["per_robot_tracks"] and stats["views_agree"] and stats["guarantee"] == 0.5


def test_a_range_trial_with_drops_latency_and_rounds():
    cfg = tiny(robots=6, targets=30, rounds=3, planner="distributed-greedy", communication="range",
               comm_range=5.0, estimator="per-robot", drop_rate=0.2, latency=1, comm_rounds=2)
    a, b = simulate(cfg), simulate(cfg)
    assert _doc(a) == _doc(b)  # the communication stream is seeded
    for r in a.rounds:
        s = r["planner_stats"]
        assert s["rounds"] <= 2 and s["messages"] >= 0 and s["robot_seconds_max"] >= 0
        assert s["guarantee"] is None or 0 < s["guarantee"] <= 0.5
    d = a.description["components"] if "components" in a.description else a.description
    assert d["communication"] == "range" and d["drop_rate"] == 0.2
    # the target paths do not depend on the radios (common random numbers)
    central = Simulation(tiny(robots=6, targets=30, rounds=3)).run(record_paths=True)
    radios = Simulation(cfg).run(record_paths=True)
    assert np.array_equal(central.target_paths, radios.target_paths)


def test_the_communication_csv(tmp_path):
    links, trace = tmp_path / "links.csv", tmp_path / "trace.csv"
    cfg = tiny(robots=4, targets=10, rounds=2, planner="cbba", communication="range",
               comm_range=6.0, drop_rate=0.5)
    res = simulate(cfg, trace=trace, links=links)
    with open(links, newline="") as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == ["t", "i", "j", "i_to_j", "j_to_i"]
    steps = {float(r["t"]) for r in rows}
    assert len(steps) <= cfg.rounds * cfg.steps_per_round + 1
    assert all(int(r["i"]) < int(r["j"]) for r in rows)
    flags = np.array([[int(r["i_to_j"]), int(r["j_to_i"])] for r in rows])
    assert 0 < flags.mean() < 1  # some messages dropped, some delivered
    # the trace keeps its contract
    header = trace.read_text().splitlines()[0].split(",")
    assert header[:8] == ["t", "kind", "id", "x", "y", "z", "footprint_radius", "in_view"]
    assert res.summary["mean_tracked"] >= 0


def test_bad_radio_parameters():
    with pytest.raises(InvalidArgumentError, match="comm_range"):
        Simulation(tiny(communication="range"))
    with pytest.raises(InvalidArgumentError, match="drop_rate"):
        tiny(communication="range", comm_range=3.0, drop_rate=2.0)
    with pytest.raises(InvalidArgumentError, match="comm_rounds"):
        tiny(comm_rounds=-1)


@pytest.mark.slow
def test_planner_workers_give_the_same_trial():
    cfg = tiny(robots=8, targets=40, rounds=3, planner="distributed-greedy",
               communication="range", comm_range=6.0, estimator="per-robot")
    assert _doc(simulate(cfg)) == _doc(simulate(cfg.replace(planner_workers=2)))
