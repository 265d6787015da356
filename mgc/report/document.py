"""The report as data, written as Markdown and as one self-contained HTML page.

A :class:`Report` is a list of :class:`Section` s; a section has a short text, its
:class:`Claim` s (each computed by a study: what was claimed, whether it held, the numbers),
its :class:`Figure` s (files in the output folder, one per format) and its :class:`Table` s
(a CSV file in the folder, with the rows shown inline). :func:`render_markdown` and
:func:`render_html` turn the same data into ``report.md`` and ``report.html``, so the two can
never disagree.

**The HTML page embeds its figures** (the PNG of each, as a ``data:`` URI) and links every
file (PNG, SVG, CSV) relatively: the page is one file that can be mailed, archived or opened
from anywhere and still shows every figure, and it loads nothing from the network (no
scripts, fonts or style sheets from elsewhere); the links lead to the vector and data files
when the page sits in its folder. ``report.md`` links the same files relatively (Markdown
viewers show the PNGs in place).

:class:`Output` is the output folder: it refuses a path that is not a directory, never deletes
anything, writes atomically (:mod:`mgc.files`) and overwrites only files that the report wrote
before (listed in its manifest ``.mgc-report.json``) or writes now.
"""

from __future__ import annotations

import base64
import html
import json
import os
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mgc.errors import InvalidArgumentError

__all__ = ["Claim", "Figure", "Table", "Section", "Report", "Output", "render_markdown",
           "render_html", "markdown_table", "fmt", "MANIFEST"]

#: The manifest of the files a report wrote into its folder.
MANIFEST = ".mgc-report.json"


def fmt(x: Any, digits: int = 4) -> str:
    """A number for a table cell: ``digits`` significant digits; None as ``-``."""
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, int):
        return str(x)
    if isinstance(x, float):
        if x != x:
            return "-"
        return f"{x:.{digits}g}"
    return str(x)


@dataclass(frozen=True)
class Claim:
    """A statement a study checked: ``held`` is True, False, or None (not decided: the run
    was too small to say); ``evidence`` gives the numbers behind the verdict."""

    text: str
    held: bool | None
    evidence: str = ""

    @property
    def verdict(self) -> str:
        return {True: "held", False: "NOT held", None: "undecided"}[self.held]


@dataclass(frozen=True)
class Figure:
    """A figure written as ``stem.<format>`` for each of ``formats`` in the output folder."""

    stem: str
    caption: str
    formats: tuple[str, ...] = ("png", "svg")

    @property
    def files(self) -> list[str]:
        return [f"{self.stem}.{f}" for f in self.formats]


@dataclass(frozen=True)
class Table:
    """A CSV file of the output folder and the rows shown inline (``columns`` in order; at
    most ``max_rows`` shown, the file has them all)."""

    file: str
    caption: str
    rows: Sequence[Mapping[str, Any]] = ()
    columns: Sequence[str] | None = None
    max_rows: int = 40


@dataclass
class Section:
    """One section: a title, its text (paragraphs; inline ``code`` and **bold**), claims,
    figures, tables and optional Markdown of a study (pipe tables and paragraphs)."""

    key: str
    title: str
    text: list[str] = field(default_factory=list)
    claims: list[Claim] = field(default_factory=list)
    figures: list[Figure] = field(default_factory=list)
    tables: list[Table] = field(default_factory=list)
    extra_markdown: str = ""
    seconds: float | None = None

    @property
    def files(self) -> list[str]:
        out = [f for fig in self.figures for f in fig.files]
        return out + [t.file for t in self.tables]


@dataclass
class Report:
    title: str
    preamble: list[str]
    sections: list[Section]

    @property
    def files(self) -> list[str]:
        return [f for s in self.sections for f in s.files]

    @property
    def claims(self) -> list[tuple[str, Claim]]:
        return [(s.title, c) for s in self.sections for c in s.claims]


# ---------------------------------------------------------------------------- markdown
def _cell(x: Any) -> str:
    return fmt(x).replace("|", "\\|").replace("\n", " ")


def markdown_table(rows: Sequence[Mapping[str, Any]], columns: Sequence[str] | None = None,
                   max_rows: int | None = None) -> str:
    """A pipe table of ``rows`` (numbers through :func:`fmt`)."""
    if not rows:
        return "(no rows)"
    cols = list(columns or rows[0].keys())
    shown = rows if max_rows is None else rows[:max_rows]
    lines = ["| " + " | ".join(cols) + " |", "|" + "---|" * len(cols)]
    lines += ["| " + " | ".join(_cell(r.get(c)) for c in cols) + " |" for r in shown]
    if max_rows is not None and len(rows) > max_rows:
        lines.append(f"\n({len(rows) - max_rows} more rows in the file)")
    return "\n".join(lines)


def _claims_md(claims: Sequence[Claim]) -> list[str]:
    if not claims:
        return []
    out = ["| claim | verdict | evidence |", "|---|---|---|"]
    for c in claims:
        verdict = f"**{c.verdict}**"
        out.append(f"| {_cell(c.text)} | {verdict} | {_cell(c.evidence)} |")
    return out + [""]


def render_markdown(report: Report) -> str:
    """``report.md``: the sections with relative links to every figure and table file."""
    lines = [f"# {report.title}", ""]
    for p in report.preamble:
        lines += [p, ""]
    lines += ["## Contents", ""]
    for s in report.sections:
        lines.append(f"- [{s.title}](#{_anchor(s.title)})")
    lines.append("")
    total = report.claims
    held = sum(1 for _, c in total if c.held is True)
    lines += [f"**{held} of {len(total)} claims held** "
              f"({sum(1 for _, c in total if c.held is False)} not held, "
              f"{sum(1 for _, c in total if c.held is None)} undecided).", ""]
    for s in report.sections:
        lines += [f"## {s.title}", ""]
        for p in s.text:
            lines += [p, ""]
        lines += _claims_md(s.claims)
        for f in s.figures:
            png = next((x for x in f.files if x.endswith(".png")), f.files[0])
            others = ", ".join(f"[{x.rsplit('.', 1)[1].upper()}]({x})" for x in f.files)
            lines += [f"![{_alt(f.caption)}]({png})", "", f"*{f.caption}* ({others})", ""]
        for t in s.tables:
            lines += [f"{t.caption} ([{t.file}]({t.file}))", ""]
            if t.rows:
                lines += [markdown_table(t.rows, t.columns, t.max_rows), ""]
        if s.extra_markdown.strip():
            lines += [s.extra_markdown.strip(), ""]
        if s.seconds is not None:
            lines += [f"<sub>Section computed in {s.seconds:.1f} s.</sub>", ""]
    return "\n".join(lines).rstrip() + "\n"


def _alt(text: str) -> str:
    return re.sub(r"[\[\]$\\]", "", text)[:200]


def _anchor(title: str) -> str:
    """GitHub's heading anchor: lower case, spaces to hyphens, punctuation dropped."""
    a = re.sub(r"[^\w\- ]", "", title.lower())
    return a.replace(" ", "-")


# ---------------------------------------------------------------------------- HTML
_CSS = """
body{font-family:Georgia,'Times New Roman',serif;max-width:60em;margin:2em auto;padding:0 1em;
line-height:1.45;color:#111}
h1,h2,h3{font-family:Helvetica,Arial,sans-serif}
h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:2em}
table{border-collapse:collapse;margin:.6em 0;font-size:.85em;display:block;overflow-x:auto}
th,td{border:1px solid #ccc;padding:.2em .45em;text-align:left;vertical-align:top}
th{background:#f2f2f2}
figure{margin:1.2em 0}
figure img{max-width:100%;height:auto;border:1px solid #eee}
figcaption{font-size:.9em;color:#333}
code{font-size:.9em;background:#f6f6f6;padding:0 .2em}
.held{color:#006d2c;font-weight:bold}.not{color:#b30000;font-weight:bold}
.undecided{color:#8a6d00;font-weight:bold}.small{font-size:.8em;color:#555}
"""


def _inline(text: str) -> str:
    """Escape ``text`` and turn ``code``, **bold**, *italic* and [text](relative link) into
    HTML (links only to relative paths: the page loads nothing from elsewhere)."""
    out = html.escape(text, quote=False)
    out = re.sub(r"`([^`]+)`", r"<code>\1</code>", out)
    out = re.sub(r"\*\*([^*]+)\*\*", r"<b>\1</b>", out)
    out = re.sub(r"(?<![\w*])\*([^*\s][^*]*)\*(?![\w*])", r"<i>\1</i>", out)

    def link(m: re.Match[str]) -> str:
        target = m.group(2)
        if re.match(r"^[a-z][a-z0-9+.-]*:", target, re.I) or target.startswith("//"):
            return f"{m.group(1)} ({target})"
        return f'<a href="{html.escape(target)}">{m.group(1)}</a>'
    return re.sub(r"\[([^\]]+)\]\(([^)\s]+)\)", link, out)


def _table_html(rows: Sequence[Sequence[str]], header: Sequence[str]) -> str:
    head = "".join(f"<th>{_inline(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{_inline(c)}</td>" for c in r) + "</tr>" for r in rows)
    return f"<table><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>"


def _split_row(line: str) -> list[str]:
    cells = re.split(r"(?<!\\)\|", line.strip().strip("|"))
    return [c.strip().replace("\\|", "|") for c in cells]


def markdown_to_html(text: str) -> str:
    """The small Markdown a study writes (``#`` headings, paragraphs, pipe tables, ``-``
    lists) as HTML."""
    out: list[str] = []
    blocks = re.split(r"\n\s*\n", text.strip())
    for block in blocks:
        lines = [ln for ln in block.split("\n") if ln.strip()]
        if not lines:
            continue
        if len(lines) >= 2 and lines[0].lstrip().startswith("|") and re.match(
                r"^\s*\|?\s*:?-{3,}", lines[1]):
            header = _split_row(lines[0])
            rows = [_split_row(ln) for ln in lines[2:] if ln.lstrip().startswith("|")]
            out.append(_table_html(rows, header))
            rest = [ln for ln in lines[2:] if not ln.lstrip().startswith("|")]
            if rest:
                out.append(f"<p>{_inline(' '.join(rest))}</p>")
        elif lines[0].startswith("#"):
            level = min(6, len(lines[0]) - len(lines[0].lstrip("#")) + 1)
            out.append(f"<h{level}>{_inline(lines[0].lstrip('#').strip())}</h{level}>")
            if lines[1:]:
                out.append(f"<p>{_inline(' '.join(lines[1:]))}</p>")
        elif all(ln.lstrip().startswith(("- ", "* ")) for ln in lines):
            items = "".join(f"<li>{_inline(ln.lstrip()[2:])}</li>" for ln in lines)
            out.append(f"<ul>{items}</ul>")
        else:
            out.append(f"<p>{_inline(' '.join(ln.strip() for ln in lines))}</p>")
    return "\n".join(out)


def _verdict_html(c: Claim) -> str:
    cls = {True: "held", False: "not", None: "undecided"}[c.held]
    return f'<span class="{cls}">{html.escape(c.verdict)}</span>'


def render_html(report: Report, folder: str | os.PathLike[str]) -> str:
    """``report.html``: one page, the PNG of every figure embedded (``data:`` URI), every file
    linked relatively, no external resource. ``folder`` holds the figure files."""
    folder = Path(folder)
    parts = ["<!DOCTYPE html>", '<html lang="en">', "<head>", '<meta charset="utf-8">',
             f"<title>{html.escape(report.title)}</title>", f"<style>{_CSS}</style>",
             "</head>", "<body>", f"<h1>{html.escape(report.title)}</h1>"]
    parts += [f"<p>{_inline(p)}</p>" for p in report.preamble]
    total = report.claims
    held = sum(1 for _, c in total if c.held is True)
    parts.append(f"<p><b>{held} of {len(total)} claims held</b> "
                 f"({sum(1 for _, c in total if c.held is False)} not held, "
                 f"{sum(1 for _, c in total if c.held is None)} undecided).</p>")
    parts.append("<nav><ul>" + "".join(
        f'<li><a href="#{html.escape(s.key)}">{html.escape(s.title)}</a></li>'
        for s in report.sections) + "</ul></nav>")
    for s in report.sections:
        parts.append(f'<section id="{html.escape(s.key)}">')
        parts.append(f"<h2>{html.escape(s.title)}</h2>")
        parts += [f"<p>{_inline(p)}</p>" for p in s.text]
        if s.claims:
            rows = [(c.text, c.verdict, c.evidence) for c in s.claims]
            table = _table_html(rows, ("claim", "verdict", "evidence"))
            for c in s.claims:  # colour the verdicts
                table = table.replace(f"<td>{_inline(c.verdict)}</td>",
                                      f"<td>{_verdict_html(c)}</td>", 1)
            parts.append(table)
        for f in s.figures:
            png = next((x for x in f.files if x.endswith(".png")), None)
            links = ", ".join(f'<a href="{html.escape(x)}">{html.escape(x.rsplit(".", 1)[1].upper())}</a>'
                              for x in f.files)
            img = ""
            if png is not None:
                data = base64.b64encode((folder / png).read_bytes()).decode("ascii")
                img = (f'<img src="data:image/png;base64,{data}" '
                       f'alt="{html.escape(_alt(f.caption))}">')
            parts.append(f"<figure>{img}<figcaption>{_inline(f.caption)} ({links})"
                         "</figcaption></figure>")
        for t in s.tables:
            parts.append(f'<p>{_inline(t.caption)} (<a href="{html.escape(t.file)}">'
                         f"{html.escape(t.file)}</a>)</p>")
            if t.rows:
                cols = list(t.columns or t.rows[0].keys())
                shown = t.rows[:t.max_rows]
                parts.append(_table_html([[fmt(r.get(c)) for c in cols] for r in shown], cols))
                if len(t.rows) > t.max_rows:
                    parts.append(f'<p class="small">{len(t.rows) - t.max_rows} more rows in '
                                 f"the file.</p>")
        if s.extra_markdown.strip():
            parts.append(markdown_to_html(s.extra_markdown))
        if s.seconds is not None:
            parts.append(f'<p class="small">Section computed in {s.seconds:.1f} s.</p>')
        parts.append("</section>")
    parts += ["</body>", "</html>"]
    return "\n".join(parts) + "\n"


# ---------------------------------------------------------------------------- output folder
class Output:
    """The report's output folder (see the module docstring).

    ``Output(path)`` creates the folder (and its parents) when it does not exist, refuses a
    path that exists and is not a directory, and reads the manifest of an earlier report.
    :meth:`check` refuses, before any work, to overwrite a file the report did not write
    (and clears the files it checked); :meth:`claim` checks a file not cleared yet and
    records it as written; :meth:`finish` writes the manifest.
    """

    def __init__(self, path: str | os.PathLike[str]) -> None:
        text = os.fspath(path)
        if not isinstance(text, str) or not text.strip():
            raise InvalidArgumentError("--out", text, "must name a folder")
        p = Path(text)
        if p.exists() and not p.is_dir():
            raise InvalidArgumentError("--out", text, "exists and is not a directory")
        try:
            p.mkdir(parents=True, exist_ok=True)
        except OSError as exc:
            raise InvalidArgumentError("--out", text,
                                       f"cannot be created: {exc.strerror or exc}") from None
        if not os.access(p, os.W_OK | os.X_OK):
            raise InvalidArgumentError("--out", text, "is not a writable folder")
        self.path = p
        self.previous: set[str] = set()
        self.cleared: set[str] = set()
        self.written: list[str] = []
        manifest = p / MANIFEST
        if manifest.is_file():
            try:
                doc = json.loads(manifest.read_text(encoding="utf-8"))
                self.previous = {str(f) for f in doc.get("files", []) if isinstance(f, str)}
            except (OSError, ValueError, AttributeError):
                self.previous = set()

    def _safe_name(self, name: str) -> str:
        if not name or "/" in name or "\\" in name or name in (".", "..") or name.startswith("."):
            raise InvalidArgumentError("file name", name, "must be a plain file name")
        return name

    def check(self, names: Iterable[str]) -> None:
        """Refuse (one error naming the files) to overwrite files the report did not write."""
        foreign = []
        for name in names:
            f = self.path / self._safe_name(name)
            if (f.exists() or f.is_symlink()) and name not in self.previous:
                foreign.append(name)
        if foreign:
            shown = ", ".join(sorted(foreign)[:5]) + (" ..." if len(foreign) > 5 else "")
            raise InvalidArgumentError(
                "--out", str(self.path),
                f"holds files that mgc reproduce did not write ({shown}); they would be "
                "overwritten: choose another folder")
        for name in names:
            f = self.path / name
            if f.exists() and not f.is_file():
                raise InvalidArgumentError("--out", str(f), "exists and is not a regular file")
        self.cleared.update(names)

    def claim(self, name: str) -> Path:
        """The path of ``name`` in the folder, after :meth:`check`; recorded as written."""
        if name not in self.written:
            if name not in self.cleared:
                self.check([name])
            self.written.append(name)
        return self.path / name

    def write_text(self, name: str, text: str) -> Path:
        from mgc.files import write_text_atomic

        path = self.claim(name)
        write_text_atomic(path, text)
        return path

    def finish(self, info: Mapping[str, Any]) -> Path:
        """Write the manifest: the files of this report (and of earlier ones, kept so that a
        later run may overwrite them too) and ``info``."""
        from mgc.files import write_text_atomic

        files = sorted(set(self.written) | {f for f in self.previous
                                             if (self.path / f).exists()})
        doc = {"format": "mgc-report-manifest", "version": 1, **dict(info), "files": files,
               "this_run": list(self.written)}
        write_text_atomic(self.path / MANIFEST, json.dumps(doc, indent=1, sort_keys=True) + "\n")
        return self.path / MANIFEST
