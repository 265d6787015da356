"""mgc reproduce: the assembled report (every linked file exists, the page is self-contained,
the verdicts are stated in their kinds), a rerun answered from the store, a killed run resumed,
safe output, two runs into one folder at once, and the command line's bad input."""

from __future__ import annotations

import json
import shutil
import signal
import sqlite3
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from mgc.errors import InvalidArgumentError
from mgc.report import BUILTIN
from mgc.report.document import CHECK, FINDING, MANIFEST, PAPER
from mgc.report.reproduce import STORE_NAME, reproduce
from mgc.report.study import study_info

from ._checks import check_report_folder
from .conftest import TINY, TINY_ADVERSARIAL, TINY_OPTIMUM

ROOT = Path(__file__).resolve().parents[2]
SECTIONS = ("optimum", "adversarial")
SOLVES = {"optimum": TINY_OPTIMUM, "adversarial": TINY_ADVERSARIAL}


def test_tiny_report_of_every_section(tiny_report):
    out, res = tiny_report
    assert res["failed_sections"] == [] and res["job_errors"] == 0
    assert res["jobs"]["computed"] == 0  # the session's batch stored every job
    md, page = check_report_folder(out)
    for key in BUILTIN:
        assert f"\n## {study_info(key).title}\n" in md
    assert "greedy/OPT >= 1/2 on every instance with a proven optimum" in md
    kinds = {c.kind for _, c in res["report"].claims}
    assert kinds == {PAPER, FINDING, CHECK}
    assert "| check of the toolkit | verdict | evidence |" in md
    assert "not decided by the quick preset" in md  # the tiny simulation's 2 trials a point
    manifest = json.loads((out / MANIFEST).read_text())
    assert manifest["sections"] == list(BUILTIN) and manifest["pending"] == {}
    assert set(manifest["files"]) >= set(res["report"].files)


def test_a_rerun_is_answered_from_the_store_with_the_same_numbers(tiny_report, tiny_store,
                                                                  tmp_path):
    shared, res = tiny_report
    out = tmp_path / "rep"
    shutil.copytree(shared, out)  # the shared report stays as it is for the other tests
    first_md = (out / "report.md").read_text()
    again = reproduce(out, quick=True, workers=0, sections=("adversarial",), presets=TINY,
                      store=tiny_store, formats=("png",), dpi=30)
    assert again["jobs"]["computed"] == 0

    def tables(text, title):  # the claims and tables of a section: the same numbers
        part = text.split(f"\n## {title}\n", 1)[1].split("\n## ", 1)[0]
        return [ln for ln in part.splitlines() if ln.startswith("|")]
    title = study_info("adversarial").title
    assert tables((out / "report.md").read_text(), title) == tables(first_md, title)
    assert (out / "theory_trackers.png").is_file()  # the first run's files are kept


def test_the_batch_starts_the_longest_jobs_first(tiny_batch):
    from mgc.report.reproduce import _batch

    plans, _ = tiny_batch
    batch = _batch(list(plans.values()))
    ranked = sorted(plans.values(), key=lambda p: -p.priority)
    assert ranked[0].study == "theory"
    n = sum(len(p.slow) for p in plans.values())
    assert batch[:n] == [j for p in ranked for j in p.slow]
    assert batch[n:] == [j for p in plans.values() for j in p.jobs]


def test_output_folder_is_handled_safely(tmp_path):
    f = tmp_path / "file"
    f.write_text("mine")
    with pytest.raises(InvalidArgumentError, match="not a directory"):
        reproduce(f, quick=True, workers=0, sections=SECTIONS, presets=SOLVES)
    d = tmp_path / "d"
    d.mkdir()
    (d / "report.html").write_text("mine")
    (d / "notes.txt").write_text("mine")
    with pytest.raises(InvalidArgumentError, match="report.html"):
        reproduce(d, quick=True, workers=0, sections=SECTIONS, presets=SOLVES)
    assert (d / "report.html").read_text() == "mine" and not (d / STORE_NAME).exists()
    with pytest.raises(InvalidArgumentError, match="sections"):
        reproduce(tmp_path / "e", quick=True, sections=("nope",))
    with pytest.raises(InvalidArgumentError, match="names no section"):
        reproduce(tmp_path / "e", quick=True, sections=())
    with pytest.raises(InvalidArgumentError, match="presets"):
        reproduce(tmp_path / "e", quick=True, sections=SECTIONS, presets={"nope": {}})


def test_a_section_that_fails_is_reported_and_its_files_stay_the_reports(tmp_path, monkeypatch,
                                                                        tiny_store):
    from mgc.report import sensing

    def broken(result, path, *, dpi=None):
        path.write_text("half")  # a file written before the failure
        raise RuntimeError("boom")
    monkeypatch.setattr(sensing, "plot_section_vii_a", broken)
    out = tmp_path / "rep"
    res = reproduce(out, quick=True, workers=0, sections=("sensing",), presets=TINY,
                    store=tiny_store, formats=("png",), dpi=30)
    assert res["failed_sections"] and "boom" in res["failed_sections"][0]
    (claim,) = [c for _, c in res["report"].claims]
    assert claim.kind == CHECK and claim.held is False
    manifest = json.loads((out / MANIFEST).read_text())
    assert "sensing_validation.png" in manifest["files"]  # so the next run may overwrite it
    monkeypatch.undo()
    again = reproduce(out, quick=True, workers=0, sections=("sensing",), presets=TINY,
                      store=tiny_store, formats=("png",), dpi=30)
    assert again["failed_sections"] == []


@pytest.mark.slow
def test_two_runs_into_one_folder_at_once_both_land_in_the_manifest(tmp_path, tiny_store,
                                                                     tiny_batch):
    """Issue 20: two runs with different --sections into one folder lost one manifest update,
    and every later run into the folder was refused."""
    out = tmp_path / "rep"
    script = textwrap.dedent(f"""
        import sys
        sys.path.insert(0, {str(Path(__file__).parent)!r})
        from conftest import TINY
        from mgc.report.reproduce import reproduce
        res = reproduce({str(out)!r}, quick=True, workers=0, sections=(sys.argv[1],),
                        presets=TINY, store={str(tiny_store)!r}, formats=("png",), dpi=30)
        assert not res["failed_sections"], res["failed_sections"]
    """)
    procs = [subprocess.Popen([sys.executable, "-c", script, key], stderr=subprocess.PIPE,
                              text=True) for key in ("adversarial", "sensing")]
    for p in procs:
        _, err = p.communicate(timeout=240)
        assert p.returncode == 0, err[-2000:]
    manifest = json.loads((out / MANIFEST).read_text())
    for key in ("adversarial", "sensing"):
        assert set(study_info(key).files(("png",))) <= set(manifest["files"]), key
    assert manifest["pending"] == {}
    again = reproduce(out, quick=True, workers=0, sections=("adversarial", "sensing"),
                      presets=TINY, store=tiny_store, formats=("png",), dpi=30)
    assert again["failed_sections"] == [] and again["jobs"]["computed"] == 0


def test_cli_refuses_bad_output_in_one_line(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    p = subprocess.run([sys.executable, "-m", "mgc", "reproduce", "--quick", "--output-dir", str(f)],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and "not a directory" in p.stderr
    assert f.read_text() == "x"
    p = subprocess.run([sys.executable, "-m", "mgc", "reproduce", "--output-dir", str(tmp_path / "o"),
                        "--dpi", "0"], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and "dpi" in p.stderr
    assert not (tmp_path / "o" / "report.md").exists()


def test_empty_sections_are_bad_input_in_one_line(tmp_path, capsys):
    """Issue 20: `--sections ,` ran nothing and exited 0."""
    from mgc.cli import main

    for empty in (",", " , ", ""):
        assert main(["reproduce", "--quick", "--output-dir", str(tmp_path / "o"), "--sections",
                     empty]) == 2
        err = capsys.readouterr().err
        assert err.count("\n") == 1 and "--sections" in err and "names no section" in err
    assert not (tmp_path / "o").exists()


def _rows(store: Path) -> int:
    if not store.exists():
        return 0
    try:
        db = sqlite3.connect(f"file:{store}?mode=ro", uri=True, timeout=0.2)
        try:
            return db.execute("SELECT count(*) FROM jobs").fetchone()[0]
        finally:
            db.close()
    except sqlite3.Error:
        return 0


@pytest.mark.slow
def test_a_killed_run_resumes_without_recomputing_stored_jobs(tmp_path):
    out = tmp_path / "rep"
    script = textwrap.dedent(f"""
        import sys
        sys.path.insert(0, {str(Path(__file__).parent)!r})
        from conftest import TINY_ADVERSARIAL, TINY_OPTIMUM
        from mgc.report.reproduce import reproduce
        reproduce({str(out)!r}, quick=True, workers=1, sections=("optimum", "adversarial"),
                  presets={{"optimum": TINY_OPTIMUM, "adversarial": TINY_ADVERSARIAL}})
    """)
    log = tmp_path / "stderr.txt"
    store = out / STORE_NAME
    deadline = time.monotonic() + 240
    with open(log, "w") as err, subprocess.Popen([sys.executable, "-c", script],
                                                 stdout=subprocess.DEVNULL, stderr=err) as proc:
        try:
            while _rows(store) < 20 and time.monotonic() < deadline and proc.poll() is None:
                time.sleep(0.05)
            assert proc.poll() is None, f"the run ended before it was killed: {log.read_text()}"
            proc.send_signal(signal.SIGKILL)
        finally:
            proc.wait(timeout=60)
    stored = _rows(store)
    assert stored >= 20 and not (out / "report.md").exists()
    res = reproduce(out, quick=True, workers=0, sections=SECTIONS, presets=SOLVES,
                    formats=("png",), dpi=40)
    total = res["jobs"]["total"]
    assert stored < total
    assert res["jobs"]["from_store"] == stored and res["jobs"]["computed"] == total - stored
    check_report_folder(out)


@pytest.mark.slow
def test_sections_written_by_a_pool_match_those_written_here(tiny_report, tiny_store, tmp_path):
    """With local workers the sections are drawn by a pool of processes: the same report."""
    out, res = tiny_report
    pooled = reproduce(tmp_path / "pool", quick=True, workers=2, presets=TINY, store=tiny_store,
                       formats=("png",), dpi=30)
    assert pooled["failed_sections"] == [] and pooled["jobs"]["computed"] == 0
    assert sorted(pooled["files"]) == sorted(res["files"])
    assert [(c.text, c.verdict, c.evidence) for _, c in pooled["report"].claims] == \
        [(c.text, c.verdict, c.evidence) for _, c in res["report"].claims]
    check_report_folder(tmp_path / "pool")
