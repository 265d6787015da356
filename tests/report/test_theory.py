"""The Theory section (mgc.report.theory) on the tiny preset: its jobs, the verdicts re-derived
from the rows' numbers (which can fail), the figures and tables, the deprecated writer."""

from __future__ import annotations

import copy
import re

import pytest

from mgc.errors import InvalidArgumentError
from mgc.report import theory as T
from mgc.report.document import CHECK, FINDING, PAPER
from mgc.theory import study as S
from mgc.theory.theorem1 import construct

from . import _figures
from .conftest import TINY_THEORY, section_of


@pytest.fixture(scope="module")
def data(tiny_data):
    return tiny_data["theory"]


def test_one_job_per_row_and_the_figures_row_returns_its_traces(tiny_batch):
    plans, outcomes = tiny_batch
    pl = plans["theory"]
    rows, table = pl.context["rows"], pl.context["table"]
    assert pl.slow == [*rows, table] and pl.jobs == [] and pl.priority > 0
    assert [(j.input["alpha"], j.input["beta"]) for j in rows] == [(0.5, 0.5), (0.5, 1.0)]
    assert [bool(j.input.get("traces")) for j in rows] == [False, True]
    assert outcomes[rows[1].key].record["traces"]["construction"]
    assert table.task == "mgc.theory.study:construction_task" and table.input["ks"] == [3, 4]
    with pytest.raises(InvalidArgumentError, match="figures' row"):
        T.STUDY.plan(T.STUDY.preset("quick", {"alphas": (0.25,)}))


def test_verdicts_in_their_kinds_from_the_rows(data):
    cl = T.STUDY.claims(data)
    assert [c.kind for c in cl] == [PAPER, PAPER, FINDING, CHECK, FINDING]
    construction, trackers, control, repeat, trivial = cl
    assert construction.held and "k in 3, 4" in construction.evidence
    assert trackers.held and "1 of 1 rows" in trackers.evidence  # beta >= 1 only
    assert control.held is None and "not decided within speed factors up to 4" in control.why
    assert repeat.held and trivial.held


def test_a_verdict_is_recomputed_not_read_from_a_row(data):
    """Issue 20: verdicts are re-derived from the rows' numbers, never read from the store."""
    rows = copy.deepcopy(data["rows"])
    one = next(r for r in rows if r["beta"] == 1.0)
    one["claim_construction"] = False  # a stored verdict flag: ignored
    assert T.claims(rows, data["table"], data["params"])[1].held is True
    one["offline"]["convergence"] = [[s, 0.9, lo] for s, _, lo in one["offline"]["convergence"]]
    assert T.claims(rows, data["table"], data["params"])[1].held is False
    half = next(r for r in rows if r["beta"] == 0.5)
    half["chase_min"] *= 1.01
    assert T.claims(rows, data["table"], data["params"])[3].held is False  # no longer repeats
    table = copy.deepcopy(data["table"])
    table[0].update(ok=False, failures=["travel"])
    assert T.claims(data["rows"], table, data["params"])[0].held is False


def test_the_section(tiny_report):
    out, sec = section_of(tiny_report, "theory")
    assert sorted(sec.files) == sorted(T.STUDY.files(("png",)))
    for f in sec.files:
        assert (out / f).stat().st_size > 100, f
    lines = (out / "theory_trackers.csv").read_text().splitlines()
    assert lines[0].startswith("alpha,beta,") and len(lines) == 3
    assert "| 0.5 | 1 | 1 |" in sec.extra_markdown and "escape value" in sec.extra_markdown


def test_the_convergence_plot_takes_a_rows_runs(data, tmp_path):
    """The report draws from the rows (tiny report above); this is the other input form and
    the refusal of a bad extension before any work."""
    row = data["figure_row"]
    convs = {"construction": (row["offline"]["convergence"], row["alpha"])}
    assert T.plot_convergence(convs, tmp_path / "c.pdf").read_bytes()[:4] == b"%PDF"
    with pytest.raises(InvalidArgumentError):
        T.plot_construction(construct(0.5, 1.0), tmp_path / "k.bmp")


@pytest.mark.slow
def test_the_deprecated_writer_and_names(tmp_path, monkeypatch):
    monkeypatch.setattr(S, "QUICK", {k: v for k, v in TINY_THEORY.items()
                                     if k not in ("ks", "samples")})
    with pytest.warns(DeprecationWarning, match="write_theory_section"):
        out = T.write_theory_section(tmp_path, formats=("png",), dpi=40, ks=(3,))
    assert sorted(out["figures"]) == sorted(f"{s}.png" for s in T.FIGURES)
    assert out["claims"] == {"construction": True, "control (alpha < 1)": False}
    assert out["construction_all_verified"]
    with pytest.warns(DeprecationWarning, match="moved to mgc.report.theory"):
        assert S.plot_tracker_study is T.plot_tracker_study
    with pytest.warns(DeprecationWarning), pytest.raises(InvalidArgumentError, match="preset"):
        T.write_theory_section(tmp_path, preset="medium")


def test_the_convergence_legend_covers_no_line(data, tmp_path, monkeypatch):
    """Issue 25: the legend sat over the bounds."""
    figs = _figures.capture(monkeypatch)
    row = data["figure_row"]
    T.plot_convergence({"construction": (row["offline"]["convergence"], row["alpha"]),
                        "control": (row["offline"]["convergence"], row["alpha"])},
                       tmp_path / "c.png")
    (fig,) = figs
    assert fig.axes[0].get_legend() is not None and _figures.covered_points(fig) == []


@pytest.mark.slow
def test_the_construction_caption_is_one_formula_per_quantity(tmp_path, monkeypatch):
    """Issue 25: the k = 5 caption read "d23 - reaches = 14.3 m": a formula split around a
    word. No math segment may end or begin with an operator, and the arrow's travel is
    written out in full and matches the instance."""
    figs = _figures.capture(monkeypatch)
    inst = construct(0.5, 1.0, k=5)
    T.plot_construction(inst, tmp_path / "k.png")
    (fig,) = figs
    caption = " ".join(next(t.get_text() for t in fig.texts if "Arrow" in t.get_text()).split())
    segments = re.findall(r"\$([^$]*)\$", caption)
    assert segments and all(not re.search(r"[-+=]\s*$", m) and not re.match(r"\s*[-+=]", m)
                            for m in segments), segments
    travel = next(m for m in segments if m.startswith("d_{23}"))
    assert travel.endswith(f"= {inst.required_travel:.3g}")
