"""The report as data: Markdown and HTML say the same, the page is self-contained, the output
folder is handled safely."""

from __future__ import annotations

import json

import pytest

from mgc.errors import InvalidArgumentError
from mgc.report.document import (CHECK, FINDING, MANIFEST, PAPER, Claim, Figure, Output,
                                 Report, Section, Table, markdown_table, markdown_to_html,
                                 render_html, render_markdown, tally, verdict_line)

from .._browser import CHROMIUM, chromium_page
from ._checks import check_page


def _report(tmp_path):
    from mgc import plotting

    with plotting.figure(tmp_path / "demo.png", title="demo") as (fig, ax):
        ax.plot([0, 1], [0, 1])
    with plotting.figure(tmp_path / "demo.svg", title="demo") as (fig, ax):
        ax.plot([0, 1], [0, 1])
    (tmp_path / "t.csv").write_text("a,b\n1,2\n")
    sec = Section("s1", "First & second", ["Text with `code`, **bold** and a [file](t.csv)."],
                  [Claim("x >= 1/2", True, "worst 0.5"), Claim("y < 0", False, "y = 3 | z"),
                   Claim("z?", None, "too few", FINDING, why="not decided by the quick preset"),
                   Claim("the code works", True, "42 cases", CHECK)],
                  [Figure("demo", "A $\\alpha$ figure <b>")],
                  [Table("t.csv", "The table:", [{"a": 1, "b": 2.123456789}])],
                  extra_markdown="### More\n\n| p | q |\n|---|---|\n| 1 | 2 |\n\n- one\n- two")
    return Report("Title <x>", ["Pre [link](https://example.org) amble"], [sec])


def test_markdown_links_every_file_and_states_each_claim(tmp_path):
    rep = _report(tmp_path)
    md = render_markdown(rep)
    for f in rep.files:
        assert f"]({f})" in md
    assert ("The paper: **1 of 2 claims held**, 1 not held; beyond the paper: 0 of 1 findings "
            "held, 1 undecided; the toolkit: 1 of 1 checks passed.") in md
    assert "| x >= 1/2 | the paper | **held** | worst 0.5 |" in md
    assert "y = 3 \\| z" in md and "**NOT held**" in md and "**undecided**" in md
    assert "| z? | beyond the paper | **undecided** | not decided by the quick preset; too few |" in md
    assert "| check of the toolkit | verdict | evidence |\n|---|---|---|\n| the code works | **passed** |" in md
    assert rep.files == ["demo.png", "demo.svg", "t.csv"]


def test_html_is_self_contained_and_well_formed(tmp_path):
    rep = _report(tmp_path)
    page = render_html(rep, tmp_path)
    c = check_page(page)
    assert c.problems == []
    assert len(c.images) == 1 and set(c.links) == {"demo.png", "demo.svg", "t.csv"}
    assert "&lt;b&gt;" in page and "Title &lt;x&gt;" in page  # text is escaped
    assert "https://example.org" in page and 'href="https' not in page  # no external link
    assert '<span class="not">NOT held</span>' in page and '<span class="held">passed</span>' in page
    assert "<table><thead><tr><th>p</th>" in page and "<li>two</li>" in page


def test_markdown_helpers():
    assert markdown_table([{"a": 1.0, "b": None}]) == "| a | b |\n|---|---|\n| 1 | - |"
    assert "3 more rows" in markdown_table([{"a": i} for i in range(5)], max_rows=2)
    assert markdown_to_html("# T\n\nplain *it*") == "<h2>T</h2>\n<p>plain <i>it</i></p>"


def test_output_refuses_a_file_and_foreign_files(tmp_path):
    f = tmp_path / "plain"
    f.write_text("x")
    with pytest.raises(InvalidArgumentError, match="not a directory"):
        Output(f)
    with pytest.raises(InvalidArgumentError, match="name a folder"):
        Output("")
    d = tmp_path / "new" / "deep"
    out = Output(d)  # created with its parents
    assert d.is_dir()
    (d / "report.md").write_text("mine")
    with pytest.raises(InvalidArgumentError, match="did not write .*report.md"):
        out.check(["report.md", "report.html"])
    assert (d / "report.md").read_text() == "mine"  # never touched
    with pytest.raises(InvalidArgumentError, match="plain file name"):
        out.claim("../escape.md")


def test_output_overwrites_only_its_own_files_and_deletes_nothing(tmp_path):
    out = Output(tmp_path)
    out.check(["a.md"])
    out.write_text("a.md", "one")
    (tmp_path / "keep.txt").write_text("user's")
    out.finish({"command": "test"})
    doc = json.loads((tmp_path / MANIFEST).read_text())
    assert doc["files"] == ["a.md"] and doc["command"] == "test"
    again = Output(tmp_path)
    again.check(["a.md"])  # written by the report before: may be overwritten
    again.write_text("a.md", "two")
    again.finish({})
    assert (tmp_path / "a.md").read_text() == "two"
    assert (tmp_path / "keep.txt").read_text() == "user's"
    with pytest.raises(InvalidArgumentError, match="keep.txt"):
        again.check(["keep.txt"])


def test_claims_are_of_one_kind_and_tallied_apart():
    claims = [Claim("a", True), Claim("b", None, kind=FINDING), Claim("c", False, kind=CHECK),
              Claim("d", True, kind=CHECK)]
    t = tally(claims)
    assert t[PAPER] == {"total": 1, "held": 1, "not held": 0, "undecided": 0}
    assert t[CHECK]["not held"] == 1 and t[FINDING]["undecided"] == 1
    assert verdict_line(claims) == ("the paper: 1 of 1 claims held; beyond the paper: 0 of 1 "
                                    "findings held, 1 undecided; the toolkit: 1 of 2 checks "
                                    "passed, 1 failed")
    assert [c.verdict for c in claims] == ["held", "undecided", "FAILED", "passed"]
    with pytest.raises(InvalidArgumentError, match="kind"):
        Claim("e", True, kind="opinion")
    with pytest.raises(InvalidArgumentError, match="held"):
        Claim("e", "yes")


def test_a_running_report_holds_its_files_and_finish_merges(tmp_path):
    """Two reports into one folder at once: the files one has cleared are not foreign to the
    other, and each finish keeps the other's files in the manifest (issue 20)."""
    a, b = Output(tmp_path), Output(tmp_path)
    a.check(["a.png", "report.md"])
    (tmp_path / "a.png").write_text("a")  # a is writing its files
    b.check(["b.png", "report.md"])        # not refused: a.png is a running report's
    (tmp_path / "b.png").write_text("b")
    doc = json.loads((tmp_path / MANIFEST).read_text())
    assert len(doc["pending"]) == 2
    b.write_text("report.md", "b")
    b.finish({"sections": ["b"]})
    a.claim("a.png")
    a.write_text("report.md", "a")
    a.finish({"sections": ["a"]})
    doc = json.loads((tmp_path / MANIFEST).read_text())
    assert doc["files"] == ["a.png", "b.png", "report.md"] and doc["pending"] == {}
    assert doc["sections"] == ["a"] and doc["this_run"] == ["a.png", "report.md"]
    Output(tmp_path).check(["a.png", "b.png", "report.md"])  # a later run is not refused


def test_a_killed_report_leaves_its_files_to_the_next(tmp_path):
    """A report killed while writing its figures: the files it wrote stay the report's (the
    next run may overwrite them), the names it had only cleared are free again."""
    (tmp_path / MANIFEST).write_text(json.dumps(
        {"files": [], "pending": {"999999999-1": ["x.png", "y.png"]}}))
    (tmp_path / "x.png").write_text("half-written by the killed run")
    out = Output(tmp_path)
    assert out.previous == {"x.png"}
    out.check(["x.png", "y.png"])
    out.finish({})
    assert json.loads((tmp_path / MANIFEST).read_text())["files"] == ["x.png"]


@pytest.mark.slow
@pytest.mark.skipif(CHROMIUM is None, reason="no chromium on PATH (Debian: apt-get install "
                    "chromium chromium-driver; .ci/run installs it)")
def test_report_html_renders_every_figure_at_one_scale_in_chromium(tiny_report):
    """Issue 25: the tiny report's page in a real headless Chromium: no console error or
    uncaught exception, nothing fetched but the page and its embedded images, every figure
    decoded (naturalWidth > 0), and every figure narrower than the page shown at one scale
    (CSS pixels per figure inch the same for one- and two-panel figures)."""
    pytest.importorskip("websocket", reason="websocket-client drives Chromium's DevTools")
    out, res = tiny_report
    figures = [f for s in res["report"].sections for f in s.figures
               if any(x.endswith(".png") for x in f.files)]
    page_path = (out / "report.html").resolve()
    with chromium_page() as page:
        page.navigate(page_path.as_uri())
        images = page.evaluate(
            "Array.from(document.querySelectorAll('figure img')).map(i => ({complete: "
            "i.complete, natural: i.naturalWidth, shown: i.getBoundingClientRect().width, "
            "room: i.parentElement.clientWidth, style: i.getAttribute('style') || ''}))")
        assert page.errors == []
        assert all(r.startswith(("file:", "data:")) for r in page.requests), page.requests
    assert len(images) == len(figures) > 3
    assert all(i["complete"] and i["natural"] > 0 for i in images), images
    dpi = 30  # the tiny report's PNGs (tests/report/conftest.py)
    # Each figure takes its width in inches as a share of a page-wide figure (7.16 in) of the
    # room the page gives it, whatever its pixels: so every one is at the same scale.
    for i in images:
        share = min(1.0, i["natural"] / dpi / 7.16)
        assert abs(i["shown"] / i["room"] - share) < 0.01, i
    scales = [i["shown"] / (i["natural"] / dpi) for i in images if "width:100.0%" not in i["style"]]
    assert len(scales) >= 2 and max(scales) / min(scales) < 1.02, scales
