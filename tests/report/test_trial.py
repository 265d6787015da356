"""The trial study (mgc.report.trial, issue 24): its points, paired differences against the
references on common seeds, the verdicts from the intervals, and the quick preset end to end."""

from __future__ import annotations

import json

import numpy as np
import pytest

from mgc.report import trial as T
from mgc.errors import InvalidArgumentError
from mgc.report.document import CHECK, FINDING, Output
from mgc.sim.config import SimulationConfig
from mgc.studies import Store, run_jobs


def test_the_points_and_their_configurations():
    quick = T.points(T.QUICK)
    assert len(quick) == 2 * 2 * 2  # planners x beliefs x horizons, the paper's objective
    assert [T.label(p) for p in quick[:2]] == ["greedy quality none h1", "ilp quality none h1"]
    full = T.points(T.FULL)
    assert len(full) == 4 + 2 + 2 * 4  # greedy alone over 2 rounds; the others at horizon 1
    assert {p["planner"] for p in full if p["horizon"] == 2} == {"greedy"}
    assert {p["horizon"] for p in full if p["objective"] != "quality"} == {1}
    # a reference is the plain configuration (nothing set that is a default)
    ref = T._params(T.FULL, quick[1], 3)
    assert ref == {"robots": 8, "targets": 50, "rounds": 50, "max_target_speed": 0.5,
                   "planner": "ilp", "seed": 3}
    ahead = T._params(T.FULL, {"planner": "ilp", "objective": "mix", "belief": "grid",
                               "horizon": 2}, 0)
    assert ahead["time_limit"] == T.FULL["lookahead_time_limit"] and ahead["horizon"] == 2
    cfg = SimulationConfig.from_dict(ahead)
    assert (cfg.objective, cfg.belief, cfg.horizon) == ("mix", "grid", 2)


def _rows(name, tracked, seconds=0.01):
    planner, objective, belief, h = name.split()
    return [{"point": name, "planner": planner, "objective": objective, "belief": belief,
             "horizon": int(h[1:]), "seed": s, "mean_tracked": float(t),
             "mean_quality": 1.0, "reacquired": 3.0, "mean_views_per_target": 1.2,
             "mean_nearest_robot_distance": 3.0, "planner_seconds_by_round": [seconds] * 4}
            for s, t in enumerate(tracked)]


def _data(better, worse, slow_seconds=0.01):
    rng = np.random.default_rng(0)
    base = 20 + rng.normal(0, 2, 10)  # seed effects, shared by every point
    rows = {"greedy quality none h1": _rows("greedy quality none h1", base),
            "ilp quality none h1": _rows("ilp quality none h1", base + 1),
            "ilp quality grid h1": _rows("ilp quality grid h1",
                                         base + 1 + better + rng.normal(0, 0.1, 10),
                                         slow_seconds),
            "greedy mix none h1": _rows("greedy mix none h1",
                                        base + 1 - worse + rng.normal(0, 0.1, 10))}
    return T.analyse_rows(T.QUICK, rows)


def test_paired_differences_and_verdicts():
    data = _data(better=4.0, worse=1.0)
    pts = {p["point"]: p for p in data["points"]}
    d = pts["ilp quality grid h1"]["minus_ilp"]
    assert d["mean"] == pytest.approx(4.0, abs=0.1) and d["high"] - d["low"] < 0.5  # paired
    assert pts["greedy quality none h1"]["minus_ilp"]["mean"] == pytest.approx(-1.0)
    cl = {c.text.split(" tracks")[0]: c for c in T.claims(data)}
    assert cl["ilp quality grid h1"].held is True and cl["ilp quality grid h1"].kind == FINDING
    assert cl["greedy mix none h1"].held is False
    goal = next(c for c in T.claims(data) if "at least 10%" in c.text)
    assert goal.held is True and "ilp quality grid h1" in goal.text  # +4 on ~21 is > 10%
    assert "clears the goal: ilp quality grid h1" in goal.evidence
    small = next(c for c in T.claims(_data(better=0.5, worse=1.0)) if "at least 10%" in c.text)
    assert small.held is False  # +0.5 on ~21: significantly below +10%


def test_one_trial_decides_nothing():
    rng = np.random.default_rng(0)
    base = 20 + rng.normal(0, 2, 1)
    one = {"greedy quality none h1": _rows("greedy quality none h1", base),
           "ilp quality none h1": _rows("ilp quality none h1", base + 1),
           "ilp quality grid h1": _rows("ilp quality grid h1", base + 9)}
    assert [c.held for c in T.claims(T.analyse_rows(T.QUICK, one))] == [None, None]


def test_the_goal_fails_when_planning_overruns_the_round():
    data = _data(better=4.0, worse=1.0, slow_seconds=2.5)
    goal = next(c for c in T.claims(data) if "at least 10%" in c.text)
    assert goal.held is False and "2500 ms" in goal.evidence


def test_the_lookahead_check_reads_the_planner_times():
    rng = np.random.default_rng(1)
    base = 20 + rng.normal(0, 2, 5)
    rows = {"greedy quality none h1": _rows("greedy quality none h1", base),
            "ilp quality none h1": _rows("ilp quality none h1", base + 1),
            "greedy quality none h2": _rows("greedy quality none h2", base + 2, 3.0)}
    check = [c for c in T.claims(T.analyse_rows(T.QUICK, rows)) if c.kind == CHECK]
    assert len(check) == 1 and check[0].held is False and "3000 ms" in check[0].evidence


@pytest.mark.slow
def test_the_quick_preset_end_to_end(tmp_path):
    study = T.STUDY
    plan = study.plan(study.preset("quick", {"trials": 2, "rounds": 2}))
    assert len(plan.all_jobs) == 8 * 2 + 1
    with Store(":memory:") as store:
        rep = run_jobs(plan.all_jobs, store=store, workers=0)
    assert rep.errors == 0
    data = study.analyse(plan, {o.job.key: o for o in rep.outcomes})
    assert data["trials"] == 2 and len(data["points"]) == 8
    out = Output(tmp_path / "report")
    sec = study.write(data, out, formats=("png",), dpi=30)
    for name in ("trial_points.png", "trial_search.png", "trial_trials.csv",
                 "trial_study.json"):
        assert (tmp_path / "report" / name).is_file()
    doc = json.loads((tmp_path / "report" / "trial_study.json").read_text())
    assert len(doc["claims"]) == len(sec.claims) and "| point |" in sec.extra_markdown
    search = data["search"]
    w, h = search["world"]
    assert len(search["weights"]) == search["cells"][0] * search["cells"][1]
    assert sum(search["weights"]) >= 0 and np.asarray(search["robots"]).shape[1] == 2


def test_first_seed_shifts_every_point_to_the_same_fresh_seeds():
    base = T.STUDY.plan(T.STUDY.preset("quick"))
    moved = T.STUDY.plan(T.STUDY.preset("quick", {"first_seed": 1000}))
    for name, jobs in moved.context["jobs"].items():
        assert [j.labels["seed"] for j in jobs] == [1000, 1001]  # common random numbers
        assert [j.input["seed"] for j in jobs] == [1000, 1001]
        old = base.context["jobs"][name]
        # the same configurations but for the seed: no stored trial is shared
        assert [{**j.input, "seed": 0} for j in jobs] == [{**j.input, "seed": 0} for j in old]
        assert not {j.key for j in jobs} & {j.key for j in old}
    again = T.STUDY.plan(T.STUDY.preset("quick", {"first_seed": 1000}))
    assert [j.key for j in again.all_jobs] == [j.key for j in moved.all_jobs]  # deterministic
    assert T.first_seed(T.QUICK) == 0 and T.first_seed(T.HELDOUT) == 1000


def test_every_preset_is_selectable_by_name():
    for name, preset in (("quick", T.QUICK), ("full", T.FULL), ("scale", T.SCALE),
                         ("heldout", T.HELDOUT)):
        assert T.STUDY.preset(name) == preset
    assert T.STUDY.preset("heldout", {"trials": 2})["first_seed"] == 1000
    with pytest.raises(InvalidArgumentError, match="heldout"):  # the error lists them
        T.STUDY.preset("held-out")


@pytest.mark.parametrize("bad", [-1, 1.5, "3", True, None])
def test_a_bad_first_seed_is_a_clear_error(bad):
    with pytest.raises(InvalidArgumentError, match="first_seed"):
        T.STUDY.plan(T.STUDY.preset("quick", {"first_seed": bad}))


def test_keep_runs_the_named_points_and_the_references():
    pts = T.points({**T.FULL, "keep": ["ilp coverage grid h1"]})
    assert [T.label(p) for p in pts] == ["greedy quality none h1", "ilp quality none h1",
                                         "ilp coverage grid h1"]
    held = T.points(T.HELDOUT)
    assert [T.label(p) for p in held] == T.HELDOUT["keep"]
    plan = T.STUDY.plan(T.HELDOUT)
    seeds = {j.input["seed"] for js in plan.context["jobs"].values() for j in js}
    assert seeds == set(range(1000, 1020))  # disjoint from the full preset's seeds 0-19
    assert not seeds & set(range(T.FULL["trials"]))


@pytest.mark.parametrize("over, field", [
    ({"keep": ["ilp coverage grid h3"]}, "keep"),
    ({"keep": "ilp coverage grid h1"}, "keep"),
    ({"goal_point": "ilp mix grid h1"}, "goal_point"),  # not kept
    ({"goal_point": "ilp quality none h1"}, "goal_point"),  # a reference
])
def test_bad_points_are_a_clear_error(over, field):
    with pytest.raises(InvalidArgumentError, match=field):
        T.points({**T.HELDOUT, **over})


def test_a_goal_point_fixed_beforehand_is_judged_whatever_tracks_most():
    data = _data(better=4.0, worse=1.0)
    data["params"] = {**data["params"], "goal_point": "greedy mix none h1",
                      "first_seed": 1000}
    goal = next(c for c in T.claims(data) if "at least 10%" in c.text)
    # the fixed point tracks 1 less than ilp: the goal fails, though another point clears it
    assert goal.held is False and "fixed before these seeds: greedy mix none h1" in goal.text
    assert "seeds 1000-1009" in goal.text and "clears the goal: ilp quality grid h1" in (
        goal.evidence)
    best = next(c for c in T.claims(_data(better=4.0, worse=1.0)) if "at least 10%" in c.text)
    assert "chosen on these same seeds, which favours it" in best.text
    assert "seeds 0-9" in best.text
    assert "seed 1000 + t (seeds 1000-1009" in T.markdown(data, T.claims(data))


def test_a_time_limit_reaches_every_one_round_planner_but_greedy():
    pre = {**T.SCALE, "time_limit": 1.5}
    p = {"planner": "ilp", "objective": "coverage", "belief": "grid", "horizon": 1}
    assert T._params(pre, p, 4)["time_limit"] == 1.5
    assert "time_limit" not in T._params(pre, {**p, "planner": "greedy"}, 4)
    assert "time_limit" not in T._params(T.SCALE, p, 4)  # none unless set
    ahead = T._params({**T.QUICK, "time_limit": 1.5}, {**p, "objective": "quality",
                                                         "horizon": 2}, 0)
    assert ahead["time_limit"] == T.QUICK["lookahead_time_limit"]  # the lookahead's own
    assert SimulationConfig.from_dict(T._params(pre, p, 4)).time_limit == 1.5
    with_limit = T.STUDY.plan(T.STUDY.preset("quick", {"time_limit": 1.5}))
    without = T.STUDY.plan(T.STUDY.preset("quick"))
    key = {n: [j.key for j in js] for n, js in without.context["jobs"].items()}
    for n, js in with_limit.context["jobs"].items():
        same = [j.key for j in js] == key[n]
        assert same == (n.startswith("greedy") or n.endswith("h2")), n


@pytest.mark.parametrize("bad", [0, -1.0, float("inf"), float("nan"), "1", True])
def test_a_bad_time_limit_is_a_clear_error(bad):
    with pytest.raises(InvalidArgumentError, match="time_limit"):
        T._params({**T.QUICK, "time_limit": bad}, T.points(T.QUICK)[1], 0)


def test_round_statuses_and_rounds_over_the_round_are_counted():
    data = _data(better=4.0, worse=1.0, slow_seconds=2.5)
    rows = {}
    for r in data["rows"]:
        rows.setdefault(r["point"], []).append(
            {**r, "planner_statuses": {"optimal": 3, "time_limit": 1}})
    again = T.analyse_rows({**T.QUICK, "time_limit": 1.5}, rows)
    pt = {p["point"]: p for p in again["points"]}
    slow = pt["ilp quality grid h1"]
    assert slow["planner_statuses"] == {"optimal": 30, "time_limit": 10}
    assert (slow["rounds_over"], slow["rounds"]) == (40, 40)
    assert pt["greedy quality none h1"]["rounds_over"] == 0
    md = T.markdown(again, T.claims(again))
    assert "40 of 40 | optimal 30, time_limit 10 |" in md
    assert "time limit of 1.5 s a round" in md
