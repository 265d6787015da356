"""analysis/: the one entry script (a section of the report, or a study's committed document;
its code is the library's) and the library build script's presence; each runs here with tiny
parameters."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

from mgc.report import BUILTIN

from ._checks import check_report_folder
from .conftest import TINY

ROOT = Path(__file__).resolve().parents[2]


def _script():
    spec = importlib.util.spec_from_file_location("analysis_study", ROOT / "analysis" / "study.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_analysis_holds_the_entry_script_the_library_build_and_the_example_sweep():
    assert sorted(p.name for p in (ROOT / "analysis").iterdir() if p.suffix == ".py") == \
        ["build_library.py", "study.py"]


def test_the_script_lists_the_studies_and_their_documents(capsys):
    s = _script()
    assert s.main(["--list"]) == 0
    out = capsys.readouterr().out
    for key in BUILTIN:
        assert out.count(f"{key}: ") == 1
    docs = s.documents()
    assert set(docs) == {"sensing_validation", "sensing_fig1c", "sensing_tradeoff",
                         "sensing_approximation", "sim_study", "comm_study"}
    assert docs["sim_study"][0] == "simulation" and docs["comm_study"][0] == "communication"
    with pytest.raises(SystemExit, match="unknown document"):
        s.write_document("nope")
    with pytest.raises(SystemExit) as exc:
        s.main(["optimum", "--help"])  # mgc reproduce --sections optimum --help
    assert exc.value.code == 0


def test_a_section_through_the_script(tmp_path, tiny_store):
    res = _script().run("adversarial", tmp_path, quick=True, workers=0, formats=("png",),
                        dpi=30, presets=TINY, store=tiny_store)
    assert res["failed_sections"] == [] and [s.key for s in res["report"].sections] == ["adversarial"]
    check_report_folder(tmp_path)


def test_a_document_through_the_script(tmp_path, capsys, monkeypatch):
    s = _script()
    paths = s.write_document("sensing_fig1c", tmp_path, grid=3)
    assert {p.name for p in paths} == {"sensing_fig1c.png", "sensing_fig1c.svg",
                                       "sensing_fig1c.json"}
    calls = []
    monkeypatch.setattr(s, "documents", lambda: {"tiny": ("sensing", lambda out, **kw: calls.append(
        (out, kw)) or [Path(out) / "tiny.md"])})
    assert s.main(["--document", "tiny", "--out", str(tmp_path / "d"), "--quick"]) == 0
    (out, kw), = calls
    assert out == str(tmp_path / "d") and kw["quick"] and kw["command"].endswith("--quick")
    assert "wrote" in capsys.readouterr().out
