"""Greedy against the optimum on tiny sets: the plan, the rows, the claims (which can fail),
the figures and tables; the method sets come from the registry's kinds."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from mgc.report import optimum
from mgc.report.document import CHECK, PAPER, Output
from mgc.solvers import method_info, methods

from . import _figures
from .conftest import TINY_OPTIMUM, section_of


@pytest.fixture(scope="module")
def tiny(tiny_batch):
    plans, outcomes = tiny_batch
    return plans["optimum"].context, outcomes


def test_the_exact_methods_are_the_registrys(tiny):
    assert set(optimum.exact_methods()) == {m for m in methods() if method_info(m).kind == "exact"}
    assert {"ilp", "brute-force"} <= set(optimum.exact_methods())
    assert tiny[0].preset == {**optimum.QUICK, **TINY_OPTIMUM}  # the tiny preset over quick


def test_plan_covers_the_library_fresh_families_and_the_ladder(tiny):
    pl, _ = tiny
    sets = {e.set for e in pl.entries}
    assert any(s.startswith("library: ") for s in sets)
    assert {f"generated: {f}" for f in optimum.FAMILIES} <= sets
    assert "size ladder: geometric paper density" in sets
    seeds = [int(e.label.rsplit(" ", 1)[1]) for e in pl.entries if e.set.startswith("generated")]
    assert min(seeds) >= optimum.FRESH_SEED  # not the library's seeds
    for e, jobs in zip(pl.entries, pl.jobs):
        methods = {j.method for j in jobs}
        assert {"greedy", "ilp", "lp"} <= methods
        assert ("brute-force" in methods) == (e.assignments <= TINY_OPTIMUM["brute_max"])
        assert all(j.task == "mgc.report.tasks:solve" for j in jobs)
    assert len({j.key for j in pl.all_jobs}) == len(pl.all_jobs)


def test_rows_ratios_and_claims(tiny):
    pl, outcomes = tiny
    rows = optimum.analyse(pl, outcomes)
    assert all(r["opt"] is not None for r in rows)  # tiny instances: all proven
    g = [r for r in rows if r["method"] == "greedy"]
    assert all(0.5 <= r["ratio"] <= 1 + 1e-12 and r["bound_over_opt"] >= 1 - 1e-9 for r in g)
    lp = [r for r in rows if r["method"] == "lp"]
    assert all(r["ratio"] <= 1 + 1e-9 and r["held"] for r in lp)
    ilp = [r for r in rows if r["method"] == "ilp"]
    assert all(abs(r["ratio"] - 1) < 1e-9 for r in ilp)
    cl = optimum.claims(rows)
    assert cl and all(c.held is True for c in cl), [c for c in cl if c.held is not True]
    assert "greedy/OPT >= 1/2" in cl[0].text and f"{len(g)} instances" in cl[0].evidence
    assert [c.kind for c in cl] == [PAPER] + [CHECK] * (len(cl) - 1)  # Theorem 2, then checks


def test_a_broken_method_fails_its_claim(tiny):
    pl, outcomes = tiny
    rows = copy.deepcopy(optimum.analyse(pl, outcomes))
    victim = next(r for r in rows if r["method"] == "greedy" and r["robots"] >= 2)
    victim["ratio"], victim["held"] = 0.4, False
    cl = {c.text: c for c in optimum.claims(rows)}
    assert cl["greedy/OPT >= 1/2 on every instance with a proven optimum (Theorem 2)"].held is False
    every = next(c for t, c in cl.items() if t.startswith("every method's ratio"))
    assert every.held is False and "greedy on 1" in every.evidence
    victim2 = next(r for r in rows if r["method"] == "ilp")
    victim2["exact_disagree"] = "brute-force 1.0"
    other = next(r for r in rows if r["instance"] == victim2["instance"] and r["method"] == "greedy")
    other["exact_disagree"] = "brute-force 1.0"
    assert next(c for c in optimum.claims(rows) if c.text.startswith("the exact")).held is False
    victim3 = next(r for r in rows if r["method"] == "lp")
    victim3["opt"] = None
    assert next(c for c in optimum.claims(rows) if "proven optimum (a ratio" in c.text).held is False


def test_optimum_of_prefers_this_run_and_reports_disagreement():
    e = optimum.Entry("s", "x", None, {"tag": "optimal", "value": 2.0})
    v, src, bad = optimum.optimum_of(e, {"ilp": {"status": "optimal", "objective": 2.0},
                                         "brute-force": {"status": "optimal", "objective": 2.5}})
    assert (v, src) == (2.0, "ilp (this run)") and bad == ["brute-force 2.5"]
    v, src, bad = optimum.optimum_of(e, {"ilp": {"status": "feasible", "objective": 1.0}})
    assert (v, src, bad) == (2.0, "library (proven)", [])
    e2 = optimum.Entry("s", "x", None, {"tag": "best_known", "value": 2.0})
    assert optimum.optimum_of(e2, {})[0] is None


def test_the_section_files_and_time_table(tiny, tiny_report):
    pl, outcomes = tiny
    out, sec = section_of(tiny_report, "optimum")
    for f in sec.files:
        assert (out / f).stat().st_size > 200, f
    assert sorted(sec.files) == sorted([f"{s}.png" for s in optimum.FIGURES]
                                       + list(optimum.TABLES))
    table, slopes = optimum.time_table(optimum.analyse(pl, outcomes))
    assert {r["robots"] for r in table} == set(TINY_OPTIMUM["ladder"])
    assert slopes == {}  # no size of the tiny ladder reaches SLOPE_MIN_NNZ
    assert sec.claims == optimum.claims(optimum.analyse(pl, outcomes))


def test_write_section_draws_each_format(tiny, tmp_path, monkeypatch):
    """write_section draws every figure in every format (the drawing stubbed: the report's
    figures are checked in the tiny report)."""
    pl, outcomes = tiny
    drawn = []
    for name in ("plot_greedy", "plot_bound", "plot_lp_gap", "plot_methods", "plot_time"):
        monkeypatch.setattr(optimum, name, lambda rows, path, dpi=None, n=name:
                            drawn.append((n, path.suffix)) or path.write_text("x"))
    sec = optimum.write_section(pl, outcomes, Output(tmp_path), formats=("png", "svg"))
    assert len(drawn) == 10 and {s for _, s in drawn} == {".png", ".svg"}
    assert all((tmp_path / f).exists() for f in sec.files)


# -- figures without flaws (issue 25 item 4) -------------------------------------------------

def _rows(n_sets: int, method: str):
    rng = np.random.default_rng(0)
    rows = []
    for s in range(n_sets):
        for j in range(12):
            ratio = 1.0 if j % 3 == 0 else float(rng.uniform(0.6, 0.999))
            rows.append({"set": f"set {s}", "method": method, "ratio": ratio,
                         "robots": int(2 + j % 6)})
    return rows


def test_greedy_ecdf_gives_every_set_its_own_colour_and_one_legend(tmp_path, monkeypatch):
    """Issue 25: the greedy ECDF repeated colours past eight sets, and its right panel was
    called zoomed though it plots another subset."""
    figs = _figures.capture(monkeypatch)
    optimum.plot_greedy(_rows(12, "greedy"), tmp_path / "g.png")
    (fig,) = figs
    a = fig.axes[0]
    colours = [line.get_color() for line in a.get_lines() if not line.get_label().startswith("_")]
    assert len(colours) == 12 and len(set(colours)) == 12
    caption = _figures.figure_text(fig)
    assert "zoom" not in caption and "only the instances where greedy is not optimal" in caption
    legends = [ax.get_legend() for ax in fig.axes if ax.get_legend() is not None]
    assert len(legends) == 1 and len(legends[0].get_texts()) == 12


def test_the_lp_gap_legend_covers_no_point(tmp_path, monkeypatch):
    helper = _figures
    figs = helper.capture(monkeypatch)
    optimum.plot_lp_gap(_rows(6, "lp"), tmp_path / "lp.png")
    (fig,) = figs
    assert fig.axes[0].get_legend() is not None
    assert helper.covered_points(fig) == []
