"""mgc reproduce: the assembled report (every linked file exists, the page is self-contained,
claims are stated), a rerun answered from the store, a killed run resumed, safe output."""

from __future__ import annotations

import signal
import sqlite3
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from mgc.errors import InvalidArgumentError
from mgc.report.reproduce import STORE_NAME, reproduce

from ._checks import check_report_folder
from .conftest import TINY_ADVERSARIAL, TINY_OPTIMUM

ROOT = Path(__file__).resolve().parents[2]
TINY = {"optimum": TINY_OPTIMUM, "adversarial": TINY_ADVERSARIAL}
SECTIONS = ("optimum", "adversarial")


def test_tiny_report_and_a_rerun_from_the_store(tmp_path):
    out = tmp_path / "rep"
    res = reproduce(out, quick=True, workers=0, sections=SECTIONS, presets=TINY,
                    formats=("png", "svg"), dpi=40)
    assert res["failed_sections"] == [] and res["job_errors"] == 0
    md, page = check_report_folder(out)
    assert "## Greedy against the optimum" in md and "## Adversarial instances" in md
    assert "greedy/OPT >= 1/2 on every instance with a proven optimum" in md
    assert all(c.held is True for _, c in res["report"].claims)
    assert (out / STORE_NAME).is_file()
    again = reproduce(out, quick=True, workers=0, sections=SECTIONS, presets=TINY,
                      formats=("png",), dpi=30)
    assert again["jobs"]["computed"] == 0 and again["jobs"]["from_store"] == res["jobs"]["total"]

    def tables(text):  # the claims and tables: the same numbers from the store
        return [ln for ln in text.splitlines() if ln.startswith("|")]
    assert tables((out / "report.md").read_text()) == tables(md)
    assert (out / "optimum_greedy.svg").is_file()  # the first run's file is kept


def test_output_folder_is_handled_safely(tmp_path):
    f = tmp_path / "file"
    f.write_text("mine")
    with pytest.raises(InvalidArgumentError, match="not a directory"):
        reproduce(f, quick=True, workers=0, sections=SECTIONS, presets=TINY)
    d = tmp_path / "d"
    d.mkdir()
    (d / "report.html").write_text("mine")
    (d / "notes.txt").write_text("mine")
    with pytest.raises(InvalidArgumentError, match="report.html"):
        reproduce(d, quick=True, workers=0, sections=SECTIONS, presets=TINY)
    assert (d / "report.html").read_text() == "mine" and not (d / STORE_NAME).exists()
    with pytest.raises(InvalidArgumentError, match="sections"):
        reproduce(tmp_path / "e", quick=True, sections=("nope",))


def test_cli_refuses_bad_output_in_one_line(tmp_path):
    f = tmp_path / "file"
    f.write_text("x")
    p = subprocess.run([sys.executable, "-m", "mgc", "reproduce", "--quick", "--out", str(f)],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and p.stderr.count("\n") == 1 and "not a directory" in p.stderr
    assert f.read_text() == "x"
    p = subprocess.run([sys.executable, "-m", "mgc", "reproduce", "--out", str(tmp_path / "o"),
                        "--dpi", "0"], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and "dpi" in p.stderr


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
    res = reproduce(out, quick=True, workers=0, sections=SECTIONS, presets=TINY,
                    formats=("png",), dpi=40)
    total = res["jobs"]["total"]
    assert stored < total
    assert res["jobs"]["from_store"] == stored and res["jobs"]["computed"] == total - stored
    check_report_folder(out)
