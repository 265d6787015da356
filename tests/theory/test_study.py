"""Tests of mgc.theory.study: the construction table, the tracker rows and their claims, the
escape bound, and the figures (tiny parameters)."""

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


def test_tracker_row_claims(rows):
    r = rows[(0.5, 1.0)]
    assert r["claim_construction"] and r["offline"]["verdict"] == "fails"
    assert r["offline"]["upper"] < 0.5 and r["chase_fails"] and r["look-ahead_fails"]
    assert r["control_factor"] == 4 and r["claim_control"]
    assert r["control_offline"]["lower"] >= 0.5
    assert r["chase_keep_factor"] is None  # chase cannot keep alpha = 1/2 (it leaves t3)
    json.dumps({k: v for k, v in r.items() if not k.startswith("_")}, allow_nan=False)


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


def test_study_markdown_and_plots(rows, tmp_path):
    study = S.TrackerStudy(tuple(rows.values()), {"steps": 40, "dp_start": 32,
                                                  "dp_max_steps": 128, "gap": 0.01,
                                                  "control_factors": [4, 16]})
    md = study.markdown()
    assert "| 0.5 | 1 | 1 |" in md and "held" in md and "escape value" in md
    assert study.claims_hold == {"construction": True, "control (alpha < 1)": True}
    json.dumps(study.to_dict(), allow_nan=False)
    assert S.plot_tracker_study(study, tmp_path / "s.svg").read_bytes()[:5] == b"<?xml"
    tr = rows[(0.5, 1.0)]["_traces"]
    conv = {"construction": tr[("construction", "offline")], "control": tr[("control", "offline")]}
    assert S.plot_convergence(conv, tmp_path / "c.pdf").read_bytes()[:4] == b"%PDF"
    out = S.plot_construction(construct(0.5, 1.0, k=5), tmp_path / "k5.png", dpi=60)
    assert out.read_bytes()[:4] == b"\x89PNG"
    with pytest.raises(InvalidArgumentError):
        S.plot_construction(construct(0.5, 1.0), tmp_path / "k.bmp")


def test_doctests_of_study_and_theorem1():
    import doctest

    from mgc.theory import line_world, theorem1

    for module in (S, theorem1, line_world):
        failures, tried = doctest.testmod(module, verbose=False)
        assert failures == 0 and tried > 0


def test_write_theory_section(tmp_path, monkeypatch):
    monkeypatch.setattr(S, "QUICK", {"alphas": (0.5,), "betas": (1.0,), "steps": 30,
                                     "dp_max_steps": 64, "control_factors": (4, 8)})
    out = S.write_theory_section(tmp_path, formats=("png",), dpi=50, ks=(3, 4))
    assert sorted(out["figures"]) == ["theory_construction_k5.png", "theory_convergence.png",
                                      "theory_theorem1.png", "theory_trackers.png"]
    assert out["tables"] == ["theory_construction.csv", "theory_trackers.csv"]
    assert out["claims"]["construction"] and out["construction_all_verified"]
    lines = (tmp_path / "theory_trackers.csv").read_text().splitlines()
    assert lines[0].startswith("alpha,beta,") and len(lines) == 2
    with pytest.raises(InvalidArgumentError, match="extension"):
        S.write_theory_section(tmp_path, formats=("jpg",))
    with pytest.raises(InvalidArgumentError, match="preset"):
        S.write_theory_section(tmp_path, preset="medium")
