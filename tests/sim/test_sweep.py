"""Sweeps on the study runner: files, keys, local = in-process = Dask, kill and resume."""

from __future__ import annotations

import json
import math
import signal
import sqlite3
import subprocess
import sys

import pytest
from hypothesis import given, strategies as st

from mgc.errors import FormatError, InvalidArgumentError
from mgc.sim import sweep as sw
from mgc.studies import Store
from mgc.testing.processes import kill_when

TIMING = ("wall_seconds", "planner_seconds", "planner_seconds_by_round", "job_seconds")

SMALL = {"trials": 2, "seed": 7, "base": {"rounds": 3, "targets": 10},
         "grid": {"robots": [1, 3], "planner": ["greedy", "stay"]}}


def _essence(rows):
    return [{k: v for k, v in r.items() if k not in TIMING + ("cached",)} for r in rows]


def test_points_cover_the_grid_with_shared_seeds():
    s = sw.Sweep.from_dict(SMALL)
    pts = s.points()
    assert len(pts) == 2 * 2 * 2
    labels = [lab for lab, _ in pts]
    assert labels[0] == {"robots": 1, "planner": "greedy", "trial": 0, "seed": 7}
    assert {lab["seed"] for lab in labels} == {7, 8}
    cfgs = [c for _, c in pts]
    assert all(c.rounds == 3 and c.targets == 10 for c in cfgs)


@pytest.mark.parametrize("data,words", [
    ({"trials": 0}, "trials = 0"),
    ({"grid": {"robots": 3}}, "grid.robots = 3: must be a non-empty list"),
    ({"grid": {"robot": [1]}}, "grid.robot"),
    ({"base": {"planner": "nope"}}, "base.planner = 'nope': unknown planner"),
    ({"grid": {"robots": [2, 0]}}, "grid.robots = 0: must be >= 1 (grid point robots=0)"),
    ({"base": {"seed": 3}}, "seed"),
    ({"extra": 1}, "unknown sweep key"),
])
def test_bad_sweeps_name_the_file_and_field(data, words):
    with pytest.raises(InvalidArgumentError) as info:
        sw.Sweep.from_dict(data, source="s.toml")
    assert str(info.value).startswith("s.toml: ") and words in str(info.value)


def test_toml_and_json_files(tmp_path):
    (tmp_path / "a.toml").write_text('trials = 2\n[base]\nrounds = 2\n[grid]\nrobots = [1, 2]\n')
    (tmp_path / "a.json").write_text(json.dumps({"trials": 2, "base": {"rounds": 2},
                                                 "grid": {"robots": [1, 2]}}))
    a, b = sw.Sweep.from_file(tmp_path / "a.toml"), sw.Sweep.from_file(tmp_path / "a.json")
    assert a.to_dict() == b.to_dict()
    (tmp_path / "bad.toml").write_text("trials = \n")
    with pytest.raises(FormatError, match="bad.toml: not valid TOML"):
        sw.Sweep.from_file(tmp_path / "bad.toml")
    with pytest.raises(InvalidArgumentError, match=".toml or .json"):
        sw.Sweep.from_file(tmp_path / "a.yaml")


def test_job_keys_are_the_configuration_and_the_simulator_version(monkeypatch):
    pts = sw.Sweep.from_dict(SMALL).points()
    jobs = sw.trial_jobs(pts)
    assert len({j.key for j in jobs}) == len(jobs)
    assert jobs[0].task == "simulate" and jobs[0].input == pts[0][1].to_dict()
    version = sw.simulator_version()
    assert jobs[0].version == version and "+sim." in version
    relabelled = sw.trial_jobs([({"other": 1}, pts[0][1])])[0]
    assert relabelled.key == jobs[0].key  # labels are not part of the key
    monkeypatch.setattr(sw, "simulator_version", lambda: "0.1.0+sim.changed")
    assert sw.trial_jobs(pts[:1])[0].key != jobs[0].key


def test_in_process_equals_local_processes_and_the_store_answers_repeats(tmp_path, monkeypatch):
    s = sw.Sweep.from_dict(SMALL)
    with Store(":memory:") as mem:
        inline = sw.run_sweep(s, store=mem, workers=0)
    with Store(tmp_path / "s.sqlite") as store:
        local = sw.run_sweep(s, store=store, workers=2)
        assert local.computed == 8 and local.errors == 0
        assert _essence(local.rows) == _essence(inline.rows)
        again = sw.run_sweep(s, store=store, workers=2)
        assert again.computed == 0 and again.from_store == 8
        assert again.rows == [{**r, "cached": True} for r in local.rows]
        # A changed simulator recomputes.
        monkeypatch.setattr(sw, "simulator_version", lambda: "0.1.0+sim.changed")
        changed = sw.run_sweep(s, store=store, workers=0)
        assert changed.computed == 8
    pts = sw.aggregate(local.rows, ["robots", "planner"])
    assert [p["trials"] for p in pts] == [2, 2, 2, 2]
    for p in pts:
        assert p["mean_tracked_low"] <= p["mean_tracked"] <= p["mean_tracked_high"]


def test_mean_ci():
    m, lo, hi = sw.mean_ci([1.0, 2.0, 3.0])
    assert m == 2.0 and lo == pytest.approx(2 - 4.302653 / 3 ** 0.5, rel=1e-6)
    assert hi == pytest.approx(2 + 4.302653 / 3 ** 0.5, rel=1e-6)
    assert sw.mean_ci([5.0]) == (5.0, 5.0, 5.0)


# Issue 25: the random planner's planner-time interval went below 0 (t interval of 3 times).
@pytest.mark.parametrize("values", [[0.4], [0.4, 9.0], [0.2, 0.3, 40.0], [1e-6, 1e-6, 1e3],
                                    [7.0, 7.0, 7.0], [3.3] * 20])
def test_positive_ci_never_goes_below_zero(values):
    g, lo, hi = sw.positive_ci(values)
    assert 0 < lo <= g <= hi
    assert min(values) <= g <= max(values)  # a geometric mean


def test_positive_ci_is_the_t_interval_of_the_logs_and_exact_on_equal_values():
    g, lo, hi = sw.positive_ci([1.0, 10.0, 100.0])
    assert g == pytest.approx(10.0)
    assert hi == pytest.approx(10 ** (1 + 4.302653 / 3 ** 0.5), rel=1e-6)
    assert lo * hi == pytest.approx(g * g)  # symmetric on a log axis
    assert sw.mean_ci([0.2, 0.3, 40.0])[1] < 0 < sw.positive_ci([0.2, 0.3, 40.0])[1]
    assert sw.positive_ci([0.1] * 3) == (0.1, 0.1, 0.1)  # not exp(log(0.1))
    assert sw.positive_ci([2.5]) == (2.5, 2.5, 2.5)
    assert all(math.isnan(v) for v in sw.positive_ci([]))


def test_positive_ci_with_a_zero_is_the_t_interval_cut_at_zero():
    m, lo, hi = sw.positive_ci([0.0, 0.0, 3.0])
    assert (m, lo) == (1.0, 0.0) and hi == sw.mean_ci([0.0, 0.0, 3.0])[2]


@pytest.mark.parametrize("bad", [[-1.0, 2.0], [float("nan")], [1.0, float("inf")]])
def test_positive_ci_refuses_negative_or_non_finite_values(bad):
    with pytest.raises(InvalidArgumentError, match="values"):
        sw.positive_ci(bad)


@given(st.lists(st.floats(1e-9, 1e9), min_size=1, max_size=8))
def test_positive_ci_of_positive_data_is_positive_and_contains_its_centre(values):
    g, lo, hi = sw.positive_ci(values)
    assert 0 < lo <= g <= hi


def test_sweep_cli_table_and_json(tmp_path, capsys):
    from mgc.cli import main

    cfg = tmp_path / "s.json"
    cfg.write_text(json.dumps(SMALL))
    out, store = tmp_path / "rows.csv", tmp_path / "s.sqlite"
    assert main(["sweep", str(cfg), "--workers", "0", "--store", str(store), "-o", str(out),
                 "--no-progress"]) == 0
    text = capsys.readouterr().out
    assert "mean tracked [95% CI]" in text and "8 trials: 8 computed" in text
    lines = out.read_text().splitlines()
    assert len(lines) == 9 and lines[0].startswith("robots,planner,trial,seed,status")
    assert main(["sweep", str(cfg), "--store", str(store), "--json", "--no-progress"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["from_store"] == 8 and doc["computed"] == 0 and len(doc["points"]) == 4
    assert main(["sweep", str(cfg), "-o", str(tmp_path / "x.txt")]) == 2
    assert main(["sweep", str(cfg), "--workers", "-1"]) == 2
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps({"grid": {"robots": [0]}}))
    assert main(["sweep", str(bad), "--store", str(store)]) == 2
    assert "bad.json: grid.robots = 0" in capsys.readouterr().err


@pytest.mark.slow
def test_dask_cluster_equals_the_local_run(dask_cluster, tmp_path):
    s = sw.Sweep.from_dict(SMALL)
    with Store(":memory:") as mem:
        local = sw.run_sweep(s, store=mem, workers=0)
    with Store(tmp_path / "d.sqlite") as store:
        remote = sw.run_sweep(s, store=store, scheduler=dask_cluster["address"])
        assert remote.computed == 8 and remote.errors == 0
        workers = {r[0] for r in sqlite3.connect(tmp_path / "d.sqlite").execute(
            "SELECT worker FROM jobs")}
    assert _essence(remote.rows) == _essence(local.rows)
    assert len(workers) == 2  # both Dask workers took trials


def _rows(path):
    db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    try:
        return {r[0]: r[1:] for r in db.execute("SELECT key, run_id, finished_at, record FROM jobs")}
    finally:
        db.close()


@pytest.mark.slow
def test_sigkill_midway_then_resume_recomputes_nothing(tmp_path):
    cfg = tmp_path / "s.toml"
    cfg.write_text("trials = 8\n[base]\nrounds = 20\ntargets = 50\n[grid]\nrobots = [2, 4]\n")
    store = tmp_path / "s.sqlite"
    cmd = [sys.executable, "-m", "mgc", "sweep", str(cfg), "--workers", "1", "--store",
           str(store), "--json", "--no-progress"]
    code = kill_when(cmd, lambda: store.exists() and len(_rows(store)) >= 3, timeout=120)
    assert code == -signal.SIGKILL
    before = _rows(store)
    assert 3 <= len(before) < 16
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=300,
                          stdin=subprocess.DEVNULL)
    assert done.returncode == 0, done.stderr
    doc = json.loads(done.stdout)
    assert doc["from_store"] == len(before) and doc["computed"] == 16 - len(before)
    after = _rows(store)
    assert len(after) == 16
    for key, values in before.items():
        assert after[key] == values  # not recomputed: same run, same time, same record
    # What was stored before the kill is what an uninterrupted in-process run computes.
    sweep = sw.Sweep.from_file(cfg)
    jobs = sw.trial_jobs(sweep.points())
    for job in [j for j in jobs if j.key in before][:3]:
        ref = sw.simulate_task(job.input)
        stored = json.loads(after[job.key][2])
        assert stored["tracked_by_round"] == ref["tracked_by_round"]
        assert stored["mean_quality"] == ref["mean_quality"]


def test_a_failed_trial_makes_the_sweep_exit_1_after_writing_what_finished(tmp_path, capsys):
    """Issue 20: a sweep whose trial failed exited 0."""
    from mgc.cli import main
    from mgc.sim.planners import StayPlanner
    from mgc.sim.registry import Component, register_component, unregister_component

    class Failing(StayPlanner):
        name = "fails-on-seed-8"

        def plan(self, instance, cands, rng):
            if self.seed == 8:
                raise RuntimeError("this planner fails on seed 8")
            return super().plan(instance, cands, rng)

    def make(seed):
        planner = Failing()
        planner.seed = seed
        return planner

    register_component(Component("planner", "fails-on-seed-8", make))
    try:
        cfg = tmp_path / "s.json"
        cfg.write_text(json.dumps({"trials": 2, "seed": 7, "base": {"rounds": 2, "targets": 5},
                                   "grid": {"planner": ["stay", "fails-on-seed-8"]}}))
        out = tmp_path / "rows.csv"
        assert main(["sweep", str(cfg), "--workers", "0", "--store", "none", "-o", str(out),
                     "--no-progress"]) == 1
        text = capsys.readouterr().out
        assert "1 errors" in text and "this planner fails on seed 8" in text
        assert len(out.read_text().splitlines()) == 5  # every trial's row, the failed one too
    finally:
        unregister_component("planner", "fails-on-seed-8")


def test_a_stored_trial_is_checked_against_its_invariants():
    params = sw.Sweep.from_dict(SMALL).points()[1][1].to_dict()
    record = sw.simulate_task(params)
    assert sw.check_trial(params, record) is None
    assert sw.simulate_task.check is sw.check_trial
    edits = {"mean_tracked": 1_000_000, "mean_quality": -0.5,
             "tracked_by_round": [1_000_000] * 3, "quality_by_round": [0.1, -1.0, 0.2],
             "views_per_target_by_round": [0.5, 1.0, 1.0], "simulated_seconds": 7.0,
             "mean_altitude": 0.2, "planner_statuses": {"approximate": 2},
             "reacquired_by_round": [0, 0], "first_round_tracked": record["tracked_by_round"][0]
             + 1}
    for key, value in edits.items():
        problem = sw.check_trial(params, {**record, key: value})
        assert problem and key.split("_by_round")[0] in problem, key
    shifted = dict(record, mean_tracked=record["mean_tracked"] + 0.5)
    assert "not the mean" in sw.check_trial(params, shifted)


@pytest.mark.parametrize("data,words", [
    ({"trials": 1, "grid": {"max_target_speed": [0.5, 0.5, 0.5, 0.5, 0.5]}},
     "grid.max_target_speed = [0.5, 0.5, 0.5, 0.5, 0.5]: 0.5 is listed 5 times"),
    ({"trials": 3, "grid": {"robots": [1, 1.0]}}, "grid.robots = [1, 1.0]: 1 is listed 2"),
    ({"grid": {"robot_motion": ["kinematic", None]}}, "are the same trial"),
    ({"trials": 10 ** 9}, "trials = 1000000000: needs about 1e+09 trials of work"),
    ({"trials": 1e9}, "needs about 1e+09 trials of work, more than the 1e+05 allowed"),
    ({"grid": {"robots": list(range(1, 1001)), "targets": list(range(1000))}},
     "grid = '1000 x 1000 points'"),
    ({"grid": {"targets": [10, 10 ** 9]}}, "targets = 1000000000: needs about"),
    ({"base": {"rounds": 10 ** 8}}, "rounds = 100000000: needs about"),
    ({"base": {"rounds": 3 * 10 ** 6}}, "entity-steps of work"),
])
def test_issue_20_sweep_sizes_and_repeats_are_refused_before_any_work(data, words):
    import time

    t = time.perf_counter()
    with pytest.raises(InvalidArgumentError, match=None) as info:
        sw.Sweep.from_dict(data, source="s.toml")
    assert words in str(info.value) and str(info.value).startswith("s.toml: ")
    assert time.perf_counter() - t < 30  # no expansion of the grid


def test_force_lifts_the_work_and_count_limits_not_memory():
    big = {"base": {"rounds": 3 * 10 ** 6}}
    assert sw.Sweep.from_dict(big, force=True).base["rounds"] == 3 * 10 ** 6
    with pytest.raises(InvalidArgumentError, match="memory for the jobs and rows"):
        sw.Sweep.from_dict({"trials": 10 ** 12}, force=True)
    with pytest.raises(InvalidArgumentError, match="memory"):
        sw.Sweep.from_dict({"grid": {"targets": [10 ** 9]}}, force=True)


@pytest.mark.slow
def test_issue_20_an_edited_stored_trial_is_recomputed_and_counted(tmp_path, capsys):
    """An edited sweep row printed 1,000,000 targets tracked (of 2)."""
    from mgc.cli import main

    cfg = tmp_path / "s.json"
    cfg.write_text(json.dumps({"trials": 2, "base": {"rounds": 2, "targets": 2}}))
    store = tmp_path / "s.sqlite"
    args = ["sweep", str(cfg), "--workers", "0", "--store", str(store), "--json",
            "--no-progress"]
    assert main(args) == 0
    first = json.loads(capsys.readouterr().out)
    with sqlite3.connect(store) as db:
        key, record = db.execute("SELECT key, record FROM jobs LIMIT 1").fetchone()
        edited = dict(json.loads(record), mean_tracked=1_000_000.0)
        db.execute("UPDATE jobs SET record = ? WHERE key = ?", (json.dumps(edited), key))
    assert main(args) == 0
    again = json.loads(capsys.readouterr().out)
    assert again["recomputed"] == 1 and again["computed"] == 1 and again["from_store"] == 1
    for a, b in zip(again["points"], first["points"]):  # the edit is not shown
        assert {k: v for k, v in a.items() if "seconds" not in k} == \
            {k: v for k, v in b.items() if "seconds" not in k}
    assert main(args[:-2] + ["--no-progress"]) == 0
    assert "2 trials: 0 computed, 2 from the store" in capsys.readouterr().out
