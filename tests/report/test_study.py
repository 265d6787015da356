"""The Study protocol and its registry: mgc's five sections are studies, a third-party study
registers like a method (register_study or the entry point group mgc.studies) and runs in the
report, and the files and --sections choices derive from the registry."""

from __future__ import annotations

import sys
import warnings
from importlib.metadata import EntryPoint

import pytest

from mgc.errors import InvalidArgumentError
from mgc.report import BUILTIN, study as registry
from mgc.report.document import CHECK, FINDING, Claim, Figure, Section
from mgc.report.reproduce import reproduce
from mgc.report.study import (Study, StudyPlan, check_sections, records, register_study,
                              section_files, studies, study_info, unregister_study)
from mgc.studies.jobs import Job

from ._checks import check_report_folder


class Squares(Study):
    """A third-party study: the squares of a few numbers, with one claim and one figure."""

    key = "squares"
    title = "Squares"
    presets = {"quick": {"n": 3}, "full": {"n": 6}}
    figures = ("squares",)
    tables = ()

    def plan(self, preset):
        jobs = [Job(f"{ALIAS}:square_task", {"x": x}) for x in range(preset["n"])]
        return StudyPlan(self.key, dict(preset), jobs)

    def analyse(self, plan, outcomes):
        return {"squares": [r["y"] for r in records(outcomes, plan.jobs, "a square")]}

    def claims(self, data):
        sq = data["squares"]
        return [Claim("squares grow", all(b > a for a, b in zip(sq, sq[1:])), str(sq), FINDING),
                Claim("the task ran", bool(sq), f"{len(sq)} jobs", CHECK)]

    def write(self, data, out, *, formats=("png", "svg"), dpi=None):
        from mgc import plotting

        for fmt in formats:
            with plotting.figure(out.claim(f"squares.{fmt}"), title="squares", dpi=dpi) as (fig, ax):
                ax.plot(data["squares"])
        return Section(self.key, self.title, ["The squares."], self.claims(data),
                       [Figure("squares", "Squares.", tuple(formats))])


def square_task(params):
    return {"y": params["x"] ** 2}


#: The name this module is importable by, for the study's task and entry point.
ALIAS = "mgc_test_report_squares"


@pytest.fixture(autouse=True)
def importable(monkeypatch):
    monkeypatch.setitem(sys.modules, ALIAS, sys.modules[__name__])


@pytest.fixture
def squares():
    study = register_study(Squares())
    yield study
    unregister_study("squares")


def test_the_builtin_sections_are_studies_in_the_reports_order():
    assert studies()[:len(BUILTIN)] == list(BUILTIN)
    for key in BUILTIN:
        s = study_info(key)
        assert isinstance(s, Study) and s.key == key and s.title
        assert set(s.presets) >= {"quick", "full"}
        assert s.files(("png",)) == [f"{f}.png" for f in s.figures] + list(s.tables)
    files = section_files(("png", "svg"))
    assert len(files) == len(set(files))
    assert files[-2:] == ["report.md", "report.html"]
    assert "optimum_greedy.svg" in files and "sim_trials.csv" in files
    assert section_files(("png",), ["theory"]) == [*study_info("theory").files(("png",)),
                                                   "report.md", "report.html"]


def test_a_registered_study_runs_in_the_report(squares, tmp_path):
    assert "squares" in studies() and study_info("squares") is squares
    assert "squares.svg" in section_files(("svg",))
    res = reproduce(tmp_path, quick=True, workers=0, sections=("squares",), formats=("png",),
                    dpi=30)
    assert res["failed_sections"] == [] and res["jobs"]["total"] == 3
    (sec,) = res["report"].sections
    assert sec.title == "Squares" and [c.held for c in sec.claims] == [True, True]
    md, _ = check_report_folder(tmp_path)
    assert "\n## Squares\n" in md and "The paper: **0 of 0 claims held**; beyond" in md


def test_register_study_refuses_what_is_not_a_study_or_taken(squares):
    with pytest.raises(InvalidArgumentError, match="mgc.report.Study"):
        register_study("squares")
    with pytest.raises(InvalidArgumentError, match="registered already"):
        register_study(Squares())
    register_study(Squares(), replace=True)
    bad = Squares()
    bad.key = "optimum"
    with pytest.raises(InvalidArgumentError, match="mgc's own"):
        register_study(bad)
    bad.key = "a,b"
    with pytest.raises(InvalidArgumentError, match="commas"):
        register_study(bad)
    with pytest.raises(InvalidArgumentError, match="register_study"):
        unregister_study("optimum")


def test_unknown_and_empty_sections_are_refused():
    with pytest.raises(InvalidArgumentError, match="unknown study; known: optimum"):
        study_info("nope")
    with pytest.raises(InvalidArgumentError, match="names no section"):
        check_sections([])
    assert check_sections(["theory", "theory"]) == ["theory"]
    assert check_sections(None) == studies()


def test_a_study_from_an_entry_point(monkeypatch):
    ep = EntryPoint("squares", f"{ALIAS}:SQUARES", registry.ENTRY_POINT_GROUP)
    broken = EntryPoint("broken", f"{ALIAS}:NOPE", registry.ENTRY_POINT_GROUP)
    monkeypatch.setattr(registry, "_PLUGINS", {"squares": ep, "broken": broken})
    assert studies()[-2:] == ["squares", "broken"]
    assert study_info("squares").key == "squares"
    with pytest.raises(InvalidArgumentError, match="cannot be loaded"):
        study_info("broken")


SQUARES = Squares()


def test_a_study_preset_is_laid_over_its_named_one():
    s = study_info("sensing")
    p = s.preset("quick", {"samples": 10})
    assert p["samples"] == 10 and p["map_grid"] == s.presets["quick"]["map_grid"]
    assert s.preset({"samples": 3}) == {"samples": 3}
    with pytest.raises(InvalidArgumentError, match="preset"):
        s.preset("medium")


def test_the_old_names_warn_and_still_work():
    from mgc.report import reproduce as R

    assert R.SECTIONS == {k: study_info(k).title for k in studies()}
    with pytest.warns(DeprecationWarning, match="presets"):
        assert R.PRESETS["quick"]["optimum"] == "quick"
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        from mgc.report.reproduce import section_files as again  # noqa: F401 - not moved
