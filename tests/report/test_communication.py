"""The Communication section (mgc.report.communication) on the tiny preset: every trial a job on
common random numbers, the ranges in footprint diameters, the verdicts following their
intervals, the section's files; the trial task (mgc.report.comm_trials)."""

from __future__ import annotations

import copy
import math

import pytest

from mgc.report import communication as C
from mgc.report.comm_trials import comm_task
from mgc.report.document import CHECK, FINDING
from mgc.sim.config import SimulationConfig

from .conftest import TINY_COMMUNICATION, section_of


@pytest.fixture(scope="module")
def data(tiny_data):
    return tiny_data["communication"]


def test_every_trial_is_a_job_on_common_random_numbers(tiny_batch):
    plans, _ = tiny_batch
    pl = plans["communication"]
    p = pl.preset
    n, methods, factors = p["trials"], p["methods"], p["factors"]
    assert len(pl.slow) == n * (len(C.CENTRAL) + len(methods) * len(factors)) and pl.jobs == []
    d = C.diameter(p)
    assert d == pytest.approx(2 * 3.5 * math.tan(math.radians(30)))  # the disc at 3.5 m
    for j in pl.slow:
        cfg = SimulationConfig.from_dict(j.input).values()
        assert cfg["seed"] == j.labels["seed"] and cfg["robots"] == p["robots"]
        if j.labels["range"] == "central":
            assert cfg["estimator"] == "moving-average" and cfg["communication"] == "complete"
        else:
            assert cfg["estimator"] == "per-robot"
            f = next(f for f in factors if C.range_label(f) == j.labels["range"])
            if math.isinf(f):
                assert cfg["communication"] == "complete"
            else:
                assert cfg["communication"] == "range" and cfg["comm_range"] == f * d
    seeds = {}
    for j in pl.slow:
        seeds.setdefault((j.labels["planner"], j.labels["range"]), []).append(j.labels["seed"])
    assert all(s == list(range(n)) for s in seeds.values())


def test_the_points_and_their_paired_differences(data):
    greedy = next(c for c in data["central"] if c["planner"] == "greedy")
    assert greedy["tracked_minus_greedy"]["mean"] == 0
    assert len(data["points"]) == len(TINY_COMMUNICATION["methods"]) * 3
    for q in data["points"]:
        assert q["messages_per_robot"] is not None and q["alpha"] is not None
        if q["factor"] == 0:  # nobody in range: no message, every robot on its own
            assert q["messages_per_robot"]["mean"] == 0
            assert q["alpha"]["mean"] == TINY_COMMUNICATION["robots"]
        if q["planner"] == "independent":
            assert q["messages_per_robot"]["mean"] == 0


def test_the_verdicts(data):
    cl = C.claims(data)
    texts = [c.text for c in cl]
    within = [c for c in cl if "tracks within 5% of central greedy" in c.text]
    assert len(within) == len(TINY_COMMUNICATION["methods"])
    assert all("twice the footprint diameter (8.08 m)" in c.text for c in within)
    assert sum("predicts the loss" in t for t in texts) == 3
    checks = [c for c in cl if c.kind == CHECK]
    assert len(checks) == 2 and all(c.held for c in checks)  # the complete graph: greedy's
    assert {c.kind for c in cl} == {FINDING, CHECK}
    assert all(c.why.startswith("not decided by the quick preset") for c in cl
               if c.held is None and "predicts" not in c.text)


def test_a_verdict_follows_its_interval(data):
    d = copy.deepcopy(data)
    q = next(q for q in d["points"] if q["factor"] == 2.0 and q["planner"] == "cbba")

    def verdict():
        return next(c for c in C.claims(d) if "cbba tracks within 5% of central greedy"
                    in c.text).held

    q["tracked_relative"] = {"mean": -0.01, "low": -0.03, "high": 0.01, "n": 20}
    assert verdict() is True
    q["tracked_relative"] = {"mean": -0.2, "low": -0.3, "high": -0.1, "n": 20}
    assert verdict() is False
    q["tracked_relative"] = {"mean": -0.05, "low": -0.1, "high": 0.0, "n": 20}
    assert verdict() is None


def test_the_graph_parameter_test_can_fail(data):
    d = copy.deepcopy(data)
    for i, q in enumerate(d["points"]):
        q["alpha"] = {"mean": float(i), "low": i, "high": i}
        q["tracked_relative"] = {"mean": -0.01 * i, "low": 0, "high": 0, "n": 20}  # loss grows
    first = next(c for c in C.claims(d) if c.text == "the guarantee's graph parameter predicts "
                 "the loss")
    assert first.held is True and "+1.000" in first.evidence
    for i, q in enumerate(d["points"]):
        q["tracked_relative"]["mean"] = 0.01 * i  # the loss falls as alpha grows
    first = next(c for c in C.claims(d) if c.text == "the guarantee's graph parameter predicts "
                 "the loss")
    assert first.held is False


def test_the_section(tiny_report):
    out, sec = section_of(tiny_report, "communication")
    assert sorted(sec.files) == sorted(C.STUDY.files(("png",)))
    for f in sec.files:
        assert (out / f).stat().st_size > 100, f
    assert "### Tracked and quality against the range" in sec.extra_markdown
    assert "| central greedy | - |" in sec.extra_markdown
    rows = (out / "comm_trials.csv").read_text().splitlines()
    p = TINY_COMMUNICATION
    assert len(rows) == 1 + p["trials"] * (2 + len(p["methods"]) * len(p["factors"]))


def test_comm_task_records_the_planners_messages_and_graph_parameter():
    base = {"robots": 3, "targets": 10, "rounds": 2, "seed": 0}
    central = comm_task(SimulationConfig.from_dict({**base, "planner": "greedy"}).to_dict())
    assert central["messages_per_robot"] is None and central["alpha"] is None
    alone = comm_task(SimulationConfig.from_dict(
        {**base, "planner": "distributed-greedy", "estimator": "per-robot",
         "communication": "range", "comm_range": 0.0}).to_dict())
    assert alone["messages_per_robot"] == 0 and alone["alpha"] == 3
    full = comm_task(SimulationConfig.from_dict(
        {**base, "planner": "distributed-greedy", "estimator": "per-robot"}).to_dict())
    assert full["alpha"] == 1 and full["guarantee"] == 0.5 and full["views_agree"] == 1.0
    assert full["mean_tracked"] == central["mean_tracked"]  # the complete graph: greedy's


def test_the_quick_preset_is_small():
    """The quick preset's work stays a test-suite size: 2 trials of 3 rounds, 4 robots."""
    p = C.STUDY.preset("quick")
    trials = p["trials"] * (len(p["central"]) + len(p["methods"]) * len(p["factors"]))
    assert trials * p["rounds"] * p["robots"] <= 1000
    assert C.STUDY.preset("full")["trials"] == 20
    assert list(C.STUDY.preset("full")["methods"]) == list(C.METHOD_NAMES)
