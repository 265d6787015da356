"""Tests of mgc.theory.study: the construction table, the tracker rows and their flags, the
escape bound, the study tasks and the trackers on one instance (tiny parameters). The report's
Theory section (claims, figures) is tested in tests/report/test_theory.py."""

from __future__ import annotations

import json

import pytest

from mgc.errors import InvalidArgumentError
from mgc.theory import study as S
from mgc.theory.theorem1 import construct


@pytest.fixture(scope="module")
def rows():
    return {(a, b): S.tracker_row(a, b, steps=40, dp_start=32, dp_max_steps=128,
                                  control_factors=(4, 16), keep_traces=True)
            for a, b in ((0.5, 1.0), (0.5, 0.5))}


def test_construction_table_holds_for_several_k():
    table = S.construction_table((3, 4, 7), (0.2, 1.0), (0.3, 4.0), samples=10)
    assert len(table) == 12 and all(r["ok"] for r in table)
    assert {r["n"] for r in table} == {4, 5, 8}
    assert all(r["travel_margin"] > 1 for r in table)
    assert all((r["spacing"] is None) == (r["k"] == 3) for r in table)


@pytest.mark.slow  # two rows at 128 time steps; tiny rows: tests/report/test_theory.py
def test_tracker_row_claims(rows):
    r = rows[(0.5, 1.0)]
    assert r["claim_construction"] and r["offline"]["verdict"] == "fails"
    assert r["offline"]["upper"] < 0.5 and r["chase_fails"] and r["look-ahead_fails"]
    assert r["control_factor"] == 4 and r["claim_control"]
    assert r["control_offline"]["lower"] >= 0.5
    assert r["chase_keep_factor"] is None  # chase cannot keep alpha = 1/2 (it leaves t3)
    json.dumps({k: v for k, v in r.items() if not k.startswith("_")}, allow_nan=False)


@pytest.mark.slow  # two rows at 128 time steps; tiny rows: tests/report/test_theory.py
def test_small_beta_rows_repeat_the_beta_one_row_and_explain_the_paper_instance(rows):
    one, half = rows[(0.5, 1.0)], rows[(0.5, 0.5)]
    # the matched instance for beta < 1 is the beta = 1 instance with time stretched
    for key in ("chase_min", "look-ahead_min"):
        assert half[key] == pytest.approx(one[key], rel=1e-9)
    assert half["offline"]["upper"] == pytest.approx(one["offline"]["upper"], abs=2e-4)
    pr = half["paper_instance"]
    assert pr["trivial"]  # on the paper's instance the greedy failure is the escape value
    assert pr["chase_min"] == pytest.approx(pr["escape_from_start"], rel=0.01)
    assert pr["escape_bound"] >= pr["escape_from_start"]
    assert "paper_instance" not in one


def test_escape_bound():
    paper = construct(0.5, 0.5, matched_speed=False)
    assert 0 < S.escape_bound(paper) < 0.5
    assert S.escape_bound(construct(0.5, 0.5)) == 1.0  # matched: nobody is outrun
    assert S.escape_bound(paper, speed=1.0) == 1.0
    with pytest.raises(InvalidArgumentError, match="head_start"):
        S.escape_bound(paper, head_start=-1.0)


@pytest.mark.slow  # two rows at 128 time steps; tiny rows: tests/report/test_theory.py
def test_study_markdown(rows):
    study = S.TrackerStudy(tuple(rows.values()), {"steps": 40, "dp_start": 32,
                                                  "dp_max_steps": 128, "gap": 0.01,
                                                  "control_factors": [4, 16]})
    md = study.markdown()
    assert "| 0.5 | 1 | 1 |" in md and "held" in md and "escape value" in md
    assert study.claims_hold == {"construction": True, "control (alpha < 1)": True}
    json.dumps(study.to_dict(), allow_nan=False)


def test_doctests_of_study_and_theorem1():
    import doctest

    from mgc.theory import offline, theorem1

    for module in (S, theorem1, offline):
        failures, tried = doctest.testmod(module, verbose=False)
        assert failures == 0 and tried > 0


@pytest.mark.slow
def test_the_tasks_are_json_and_carry_the_figures_traces():
    params = S.tracker_jobs_params({"alphas": (0.5,), "betas": (1.0,), "steps": 20,
                                    "dp_max_steps": 32, "control_factors": (4,)})
    assert params == [{"alpha": 0.5, "beta": 1.0, "steps": 20, "dp_max_steps": 32,
                       "control_factors": [4]}]
    rec = S.tracker_task({**params[0], "traces": True})
    json.dumps(rec, allow_nan=False)
    row = S.tracker_row(**params[0], keep_traces=True)
    assert rec["offline"] == S.json_row(row)["offline"]
    construction, control = S.row_traces(rec)  # from the JSON record
    mine, theirs = S.row_traces(row)            # from the objects
    assert [t.min_ratio for t in construction] == [t.min_ratio for t in mine]
    assert [t.certified_min_ratio for t in control] == [t.certified_min_ratio for t in theirs]
    assert set(S.tracker_task(params[0])) == set(rec) - {"traces"}
    table = S.construction_task({"ks": [3], "alphas": [0.5], "betas": [1.0], "samples": 10})
    assert [r["k"] for r in table["rows"]] == [3] and table["rows"][0]["ok"]
    json.dumps(table, allow_nan=False)
    assert S.tracker_jobs_params("quick") == S.tracker_jobs_params(S.QUICK)


@pytest.mark.slow
def test_run_trackers_on_one_instance(monkeypatch):
    """What mgc theorem1 --simulate prints: the trackers, the offline optimum, a control."""
    inst = construct(0.5, 1.0)
    monkeypatch.setattr(S, "AUTO_CONTROL", (8, 16, 32))
    run = S.run_trackers(inst, control="auto", steps=20, dp_steps=32)
    assert [t.tracker for t in run.construction][:2] == [c.name for c in S.GREEDY.values()]
    assert run.offline.verdict == "fails" and run.control_factor == 16  # the first that keeps
    assert run.control_offline.verdict == "keeps" and run.skipped == []
    assert len(run.control) == 3
    none = S.run_trackers(inst, control=None, steps=10, dp_steps=16)
    assert none.control == [] and none.control_factor is None
    big = S.run_trackers(construct(0.5, 1.0, k=6), control=None, steps=3, dp_steps=4)
    assert any("look-ahead" in s for s in big.skipped)  # too many joint moves: skipped, named


def test_the_report_parts_moved():
    """The figures and the section writer are the report's (mgc.report.theory); the old names
    warn for one release."""
    import mgc.report.theory as T

    for name in ("plot_construction", "plot_tracker_study", "plot_convergence",
                 "write_theory_section"):
        with pytest.warns(DeprecationWarning, match=f"study.{name} moved"):
            assert getattr(S, name) is getattr(T, name)
    with pytest.raises(AttributeError):
        S.nope
