"""The Simulation section (mgc.report.simulation) on the tiny preset: the trials are jobs of the
report's batch, the verdicts come in their kinds with the reason a claim is not decided, the
figures and tables, the deprecated writer."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from mgc.report import simulation as R
from mgc.report.document import CHECK, FINDING, PAPER
from mgc.sim import study as S
from mgc.studies import Store

from . import _figures
from .conftest import TINY_SIMULATION, section_of


@pytest.fixture(scope="module")
def data(tiny_data):
    return tiny_data["simulation"]


def test_every_trial_and_fig5s_steps_are_jobs_of_the_batch(tiny_batch):
    plans, _ = tiny_batch
    pl = plans["simulation"]
    sweeps = S.study_sweeps(pl.preset)
    assert set(pl.context["jobs"]) == set(sweeps) and "fig5" in sweeps  # its own 3 rounds
    trials = sum(len(S.grid_sweep(*sw).points()) for sw in sweeps.values())
    shares = pl.context["shares"]  # every greedy and ilp trial of the planners' sweep again
    assert len(shares) == 2 * 2 * len(TINY_SIMULATION["planner_robots"])
    assert len(pl.slow) == 2 + len(shares) + trials and pl.jobs == []
    assert [j.task for j in pl.slow[:2]] == ["mgc.sim.study:fig5_task"] * 2  # the longest first
    assert all(j.task == "mgc.report.simulation:share_task" for j in pl.slow[2:2 + len(shares)])
    assert all(j.task == "simulate" for j in pl.slow[2 + len(shares):])
    flown = {(j.labels["planner"], j.labels["seed"]): j.input for j in pl.context["jobs"]["planners"]}
    assert all(j.input == flown[j.labels["planner"], j.labels["seed"]] for j in shares)


def test_the_rows_are_run_grids(data):
    """The batch's rows are what running each sweep alone gives (same numbers)."""
    with Store(":memory:") as store:
        f4 = S.fig4(robots=TINY_SIMULATION["robots"], speeds=TINY_SIMULATION["speeds"],
                    trials=2, rounds=2, targets=10, store=store, workers=0)
    assert [p["tracked"] for p in f4["points"]] == [p["tracked"] for p in data["fig4"]["points"]]
    assert data["fig5"]["rounds"] == 3 and data["fig5"]["trials"] == 2


def test_verdicts_in_their_kinds_and_why_they_are_not_decided(data):
    cl = R.STUDY.claims(data)
    kinds = [c.kind for c in cl]
    checks = 2 + len(TINY_SIMULATION["planner_robots"])  # altitude's, and the shares' trials
    assert kinds[:4] == [PAPER] * 4 and kinds.count(CHECK) == checks
    assert kinds.count(FINDING) == len(cl) - 4 - checks
    fig5 = cl[3]
    assert "Fig. 5" in fig5.text and fig5.held is None and "3 rounds (6 s)" in fig5.why
    assert all(c.why.startswith("not decided by the quick preset") for c in cl if c.held is None)
    texts = [c.text for c in cl]
    assert any("exact planner (ilp)" in t for t in texts)  # ilp's registry kind is exact
    assert any("the stay baseline" in t for t in texts)   # stay is no solve method
    assert not any("greedy tracks more than the ilp" in t for t in texts)
    higher = next(c for c in cl if "when the weight counts targets" in c.text)
    assert higher.kind == FINDING


def test_a_verdict_follows_the_intervals(data):
    f5 = copy.deepcopy(data["fig5"])
    f5["rounds"] = 50
    for s in f5["speeds"].values():
        s["first_vs_last"] = {"mean": 3.0, "low": 1.0, "high": 5.0, "n": 20}
        s["spread_first_last"] = [1.0, 2.0]
    d = {**data, "fig5": f5}
    assert R.STUDY.claims(d)[3].held is True
    next(iter(f5["speeds"].values()))["first_vs_last"] = {"mean": -3.0, "low": -5.0,
                                                           "high": -1.0, "n": 20}
    assert R.STUDY.claims(d)[3].held is False


def test_a_claim_is_undecided_until_its_intervals_settle():
    """Too few trials (intervals containing 0) are not evidence against a claim: undecided,
    not 'no'; an interval on the wrong side is."""
    assert R.verdict([1, 1]) is True
    assert R.verdict([1, 0]) is None
    assert R.verdict([1, -1]) is False
    assert R.verdict([1, 1], also=False) is None  # a mean the wrong way, not significant
    assert R.verdict([0, -1], also=False) is False
    assert R.verdict([1, 1], against=[0, 1, 0]) is True  # steps need not all be significant
    assert R.verdict([1, 1], against=[0, -1]) is False   # but none may go significantly wrong
    ci = {"mean": 0.5, "low": -0.1, "high": 1.1}
    assert R.significant(ci) == 0 and R.verdict([R.significant(ci)]) is None


def test_the_section_and_the_document_tables(data, tiny_report, tmp_path):
    out, sec = section_of(tiny_report, "simulation")
    assert sorted(sec.files) == sorted(R.STUDY.files(("png",)))
    for f in sec.files:
        assert (out / f).stat().st_size > 100, f
    assert "### Fig. 4(a)" in sec.extra_markdown and "## The claims" not in sec.extra_markdown
    lines = (out / "sim_trials.csv").read_text().splitlines()
    assert sum(1 for ln in lines if ln.startswith("fig5,")) == 4  # 2 speeds x 2 trials
    md = R.markdown(data["fig4"], data["fig5"], data["planners"], data["altitude"],
                    data["robustness"], R.STUDY.claims(data), 1.0, "tiny")
    assert "| claim | of | held? | evidence |" in md and "(2 trials of 3 rounds)" in md
    assert R.plot_fig4(data["fig4"], tmp_path / "f4.pdf").read_bytes()[:4] == b"%PDF"


def test_the_deprecated_names():
    with pytest.warns(DeprecationWarning, match="moved to mgc.report.simulation"):
        assert S.plot_fig4 is R.plot_fig4
    with pytest.warns(DeprecationWarning, match="verdict"):
        assert S._verdict is R.verdict


@pytest.mark.slow
def test_the_deprecated_writer(tmp_path):
    tiny = dict(TINY_SIMULATION, planners=("greedy", "stay"), motions=(), fig5_rounds=None,
                fig5_trials=None)
    with Store(":memory:") as store, pytest.warns(DeprecationWarning, match="write_simulation"):
        res = R.write_simulation_section(tmp_path, params=tiny, store=store, workers=0,
                                         formats=("png",))
    assert sorted(res["figures"]) == sorted(f"{s}.png" for s in R.FIGURES)
    assert all(c.held in (True, False, None) for c in res["claims"])
    assert "| claim | of | held? | evidence |" in res["markdown"]


def test_fig4_titles_say_what_the_axes_show(tmp_path, monkeypatch):
    """Issue 25: (a)'s title said "in view" and its axis "tracked"; (b) is the total quality
    (the sum over the targets), and says so in its title, axis and caption."""
    figs = _figures.capture(monkeypatch)
    ci = {"mean": 3.0, "low": 2.0, "high": 4.0}
    f4 = {"trials": 3, "speeds": [0.5, 1.0], "base": {"rounds": 10, "targets": 50},
          "points": [{"max_target_speed": v, "robots": k, "tracked": ci, "quality": ci}
                     for v in (0.5, 1.0) for k in (1, 2, 4)]}
    R.plot_fig4(f4, tmp_path / "f4.png")
    (fig,) = figs
    a, b = fig.axes[:2]
    assert "tracked" in a.get_title() and "tracked" in a.get_ylabel()
    assert "in view" not in a.get_title()
    assert "total" in b.get_title() and "total" in b.get_ylabel()
    assert "the sum" in _figures.figure_text(fig)


def test_the_planner_time_bars_stay_above_zero(tmp_path, monkeypatch):
    """Issue 25: random's planner-time bar reached below 0 on the log axis; the bars are the
    geometric mean and the t interval of log time, and the caption says so."""
    figs = _figures.capture(monkeypatch)
    rows = [{"robots": k, "planner": m, "seed": t, "mean_tracked": 5.0 + t, "mean_quality": 1.0,
             "mean_planned_objective": 1.0, "planner_seconds": sec}
            for k in (4, 8) for m, secs in (("greedy", (0.02, 0.03, 0.02)),
                                           ("random", (0.001, 0.002, 0.5)))
            for t, sec in enumerate(secs)]
    pl = S.planners_from_rows({"planners": rows}, methods=("greedy", "random"), robots=(4, 8),
                              trials=3, rounds=10)
    R.plot_planners(pl, tmp_path / "planners.png")
    (fig,) = figs
    b = fig.axes[1]
    ends = np.concatenate([seg[:, 1] for coll in b.collections for seg in coll.get_segments()])
    assert len(ends) and ends.min() > 0
    assert "t interval of log time" in _figures.figure_text(fig)
    table = "\n".join(R._planner_tables(pl, None))
    assert "planner ms / round (geometric mean)" in table and "[-" not in table


def test_the_metrics_that_explain_tracking_sit_beside_the_tracked_count(data):
    ex = data["explain"]
    rows = data["planners"]["rows"]
    for p in ex["points"]:
        sel = S.select(rows, robots=p["robots"], planner=p["planner"])
        assert p["mean_views_per_target"] == S.summary(sel, "mean_views_per_target")
        assert p["reacquired"]["n"] == len(sel)
    md = R.markdown(data["fig4"], data["fig5"], data["planners"], data["altitude"],
                    data["robustness"], R.STUDY.claims(data), 1.0, "tiny", ex)
    head = next(ln for ln in md.splitlines() if ln.startswith("| robots | planner | tracked"))
    assert "| views per in-view target | nearest-teammate distance (m) | targets re-acquired" \
        in head
    assert "| robots | trials flown by | rounds | proven optimal | greedy / OPT per round |" in md


def test_greedys_share_of_the_optimum_on_the_same_round_instances(data):
    ex = data["explain"]
    assert {r["flown"] for r in ex["shares"]} == {"greedy", "ilp"}
    for r in ex["shares"]:
        assert r["trials"] == TINY_SIMULATION["trials"]
        assert r["rounds"] == TINY_SIMULATION["trials"] * TINY_SIMULATION["rounds"]
        assert r["proven"] == r["rounds"]  # ilp proves these tiny rounds optimal
        assert 0 < r["lowest"] <= r["share"]["mean"] <= 1 + 1e-12
        assert r["same_trials"]
    cl = R.explain_claims(ex)
    assert [c.kind for c in cl].count(CHECK) == len(ex["robots"])
    assert all(c.held for c in cl if c.kind == CHECK)


def test_share_task_flies_the_trial_and_solves_each_round_both_ways():
    """The trial is the plain trial of its planner (same tracked count, same planned
    objectives), and on each round ilp's proven optimum is at least greedy's objective."""
    from mgc.sim.config import SimulationConfig
    from mgc.sim.simulation import simulate

    params = {"robots": 3, "targets": 15, "rounds": 3, "seed": 1, "planner": "greedy"}
    rec = R.share_task(params)
    plain = simulate(SimulationConfig.from_dict(params))
    assert rec["mean_tracked"] == plain.summary["mean_tracked"]
    assert rec["greedy"] == [r["planned_objective"] for r in plain.rounds]
    assert rec["optimum_status"] == ["optimal"] * 3
    assert all(g <= o * (1 + 1e-9) + 1e-12 for g, o in zip(rec["greedy"], rec["optimum"]))
    ilp = R.share_task({**params, "planner": "ilp"})
    assert ilp["optimum"] == [r["planned_objective"] for r in
                              simulate(SimulationConfig.from_dict({**params, "planner": "ilp"})).rounds]
    with pytest.raises(Exception, match="greedy or ilp"):
        R.OptimumShadow("stay")


def test_the_explanation_follows_its_intervals_and_never_credits_solving(data):
    ex = copy.deepcopy(data["explain"])
    k = max(ex["robots"])
    gain = next(g for g in ex["gains"] if g["robots"] == k)
    ilp = next(p for p in ex["points"] if p["robots"] == k and p["planner"] == "ilp")

    def solving():
        return next(c for c in R.explain_claims(ex) if c.text.startswith("ilp's extra"))

    gain["tracked_relative"] = {"mean": 0.2, "low": 0.15, "high": 0.25, "n": 20}
    gain["shortfall"] = {"mean": 0.012, "low": 0.009, "high": 0.015, "n": 20}
    assert solving().held is True
    gain["shortfall"] = {"mean": 0.4, "low": 0.3, "high": 0.5, "n": 20}
    assert solving().held is False  # solving could explain the whole gain
    gain["shortfall"] = {"mean": 0.2, "low": 0.1, "high": 0.3, "n": 20}
    assert solving().held is None
    ilp["mean_views_per_target_minus_greedy"] = {"mean": -0.3, "low": -0.35, "high": -0.25}
    ilp["mean_nearest_robot_distance_minus_greedy"] = {"mean": 1.0, "low": 0.8, "high": 1.2}
    spread = next(c for c in R.explain_claims(ex) if c.text.startswith("ilp spreads"))
    assert spread.held is True
    text = R.explain_text(ex, R.explain_claims(ex))
    assert "not credited to better per-round solving" in text  # undecided: no credit
    gain["shortfall"] = {"mean": 0.012, "low": 0.009, "high": 0.015, "n": 20}
    text = R.explain_text(ex, R.explain_claims(ex))
    assert text.endswith("So the gain comes from spreading the robots, not from better "
                         "per-round solving.")
