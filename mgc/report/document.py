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
import fcntl
import html
import json
import os
import re
import struct
from collections.abc import Iterable, Iterator, Mapping, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mgc.errors import InvalidArgumentError
from mgc.files import pid_alive, write_text_atomic
from mgc.plotting import WIDTHS

__all__ = ["Claim", "Figure", "Table", "Section", "Report", "Output", "render_markdown",
           "render_html", "markdown_table", "fmt", "MANIFEST", "PAPER", "FINDING", "CHECK",
           "KINDS", "tally", "verdict_line"]

#: The manifest of the files a report wrote into its folder.
MANIFEST = ".mgc-report.json"

#: The lock file beside it, held while a report reads and updates the manifest.
LOCK = ".mgc-report.lock"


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


#: The kinds of verdict (STYLE 19): a claim of the paper; a finding beyond the paper (a
#: statement about the world that could come out false); a check of the toolkit itself.
PAPER, FINDING, CHECK = "paper", "finding", "check"
KINDS = (PAPER, FINDING, CHECK)

#: How each kind is named in the report.
KIND_NAMES = {PAPER: "the paper", FINDING: "beyond the paper", CHECK: "check"}


@dataclass(frozen=True)
class Claim:
    """A statement a study checked: ``held`` is True, False, or None (not decided; ``why``
    says why, e.g. "not decided by the quick preset: ..."); ``evidence`` gives the numbers
    behind the verdict; ``kind`` is :data:`PAPER`, :data:`FINDING` or :data:`CHECK`."""

    text: str
    held: bool | None
    evidence: str = ""
    kind: str = PAPER
    why: str = ""

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise InvalidArgumentError("kind", self.kind, f"must be one of {', '.join(KINDS)}")
        if self.held not in (True, False, None):
            raise InvalidArgumentError("held", self.held, "must be True, False or None")

    @property
    def verdict(self) -> str:
        if self.kind == CHECK:
            return {True: "passed", False: "FAILED", None: "not run"}[self.held]
        return {True: "held", False: "NOT held", None: "undecided"}[self.held]

    @property
    def evidence_text(self) -> str:
        """The evidence, after the reason a claim was not decided."""
        return "; ".join(t for t in (self.why, self.evidence) if t)


def tally(claims: Iterable[Claim]) -> dict[str, dict[str, int]]:
    """Per kind: how many claims, and how many held (True), not held (False), undecided."""
    out = {k: {"total": 0, "held": 0, "not held": 0, "undecided": 0} for k in KINDS}
    for c in claims:
        t = out[c.kind]
        t["total"] += 1
        t[{True: "held", False: "not held", None: "undecided"}[c.held]] += 1
    return out


def verdict_line(claims: Iterable[Claim], *, bold: bool = False) -> str:
    """The verdicts in their kinds, counted apart: "the paper: N of M claims held, ...;
    beyond the paper: K of L findings held, ...; the toolkit: C of D checks passed, ..."."""
    t = tally(claims)

    def rest(d: dict[str, int], no: str) -> str:
        return "".join([f", {d['not held']} {no}"] * bool(d["not held"])
                       + [f", {d['undecided']} undecided"] * bool(d["undecided"]))

    p, f, c = t[PAPER], t[FINDING], t[CHECK]
    head = f"{p['held']} of {p['total']} claims held"
    return (f"the paper: {f'**{head}**' if bold else head}{rest(p, 'not held')}; beyond the "
            f"paper: {f['held']} of {f['total']} findings held{rest(f, 'not held')}; the "
            f"toolkit: {c['held']} of {c['total']} checks passed{rest(c, 'failed')}")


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


def _claim_rows(claims: Sequence[Claim]) -> list[tuple[list[str], list[tuple[Claim, tuple[str, ...]]]]]:
    """The claims tables of a section: the claims (of the paper and beyond it) and the
    checks, each as (header, [(claim, cells)])."""
    tables = []
    stated = [c for c in claims if c.kind != CHECK]
    if stated:
        tables.append((["claim", "of", "verdict", "evidence"],
                       [(c, (c.text, KIND_NAMES[c.kind], c.verdict, c.evidence_text))
                        for c in stated]))
    checks = [c for c in claims if c.kind == CHECK]
    if checks:
        tables.append((["check of the toolkit", "verdict", "evidence"],
                       [(c, (c.text, c.verdict, c.evidence_text)) for c in checks]))
    return tables


def _claims_md(claims: Sequence[Claim]) -> list[str]:
    out: list[str] = []
    for header, rows in _claim_rows(claims):
        out += ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
        for c, cells in rows:
            shown = [f"**{x}**" if x == c.verdict else _cell(x) for x in cells]
            out.append("| " + " | ".join(shown) + " |")
        out.append("")
    return out


def render_markdown(report: Report) -> str:
    """``report.md``: the sections with relative links to every figure and table file."""
    lines = [f"# {report.title}", ""]
    for p in report.preamble:
        lines += [p, ""]
    lines += ["## Contents", ""]
    for s in report.sections:
        lines.append(f"- [{s.title}](#{_anchor(s.title)})")
    lines.append("")
    lines += [_capital(verdict_line((c for _, c in report.claims), bold=True)) + ".", ""]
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


def _capital(text: str) -> str:
    return text[:1].upper() + text[1:]


def _width_style(png: Path) -> str:
    """The ``style`` of a figure's ``<img>``: its width in inches (PNG pixels over the dpi
    recorded in its pHYs chunk) as a share of a page-wide figure, so that every figure of the
    page is shown at one scale -- the same font size in a one-panel figure and a two-panel
    one -- at most the page's width. Empty when the PNG records no dpi."""
    head = png.read_bytes()[:4096]
    at = head.find(b"pHYs")
    if head[12:16] != b"IHDR" or at < 0:
        return ""
    width_px = struct.unpack(">I", head[16:20])[0]
    per_metre, _, unit = struct.unpack(">IIB", head[at + 4:at + 13])
    if unit != 1 or per_metre <= 0:
        return ""
    inches = width_px / (per_metre * 0.0254)
    return f' style="width:{min(100.0, 100.0 * inches / WIDTHS["page"]):.1f}%"'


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


def _table_html(rows: Sequence[Sequence[str]], header: Sequence[str], *,
                escaped: bool = False) -> str:
    """A table of text cells (``escaped``: cells that are HTML already)."""
    cell = (lambda x: x) if escaped else _inline
    head = "".join(f"<th>{_inline(h)}</th>" for h in header)
    body = "".join("<tr>" + "".join(f"<td>{cell(c)}</td>" for c in r) + "</tr>" for r in rows)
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
    parts.append(f"<p>{_inline(_capital(verdict_line((c for _, c in report.claims), bold=True)))}.</p>")
    parts.append("<nav><ul>" + "".join(
        f'<li><a href="#{html.escape(s.key)}">{html.escape(s.title)}</a></li>'
        for s in report.sections) + "</ul></nav>")
    for s in report.sections:
        parts.append(f'<section id="{html.escape(s.key)}">')
        parts.append(f"<h2>{html.escape(s.title)}</h2>")
        parts += [f"<p>{_inline(p)}</p>" for p in s.text]
        for header, rows in _claim_rows(s.claims):  # the verdicts coloured
            parts.append(_table_html([[_verdict_html(c) if x == c.verdict else _inline(x)
                                       for x in cells] for c, cells in rows], header,
                                     escaped=True))
        for f in s.figures:
            png = next((x for x in f.files if x.endswith(".png")), None)
            links = ", ".join(f'<a href="{html.escape(x)}">{html.escape(x.rsplit(".", 1)[1].upper())}</a>'
                              for x in f.files)
            img = ""
            if png is not None:
                data = base64.b64encode((folder / png).read_bytes()).decode("ascii")
                img = (f'<img src="data:image/png;base64,{data}"{_width_style(folder / png)} '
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
@contextmanager
def _locked(folder: Path) -> Iterator[None]:
    """An exclusive lock on the folder's manifest (``LOCK`` in the folder, ``flock``), so that
    two reports writing into one folder at once read and update the manifest in turn."""
    fd = os.open(folder / LOCK, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)  # releases the lock


class Output:
    """The report's output folder (see the module docstring).

    ``Output(path)`` creates the folder (and its parents) when it does not exist, refuses a
    path that exists and is not a directory, and reads the manifest of an earlier report.
    :meth:`check` refuses, before any work, to overwrite a file the report did not write
    (and clears the files it checked); :meth:`claim` checks a file not cleared yet and
    records it as written; :meth:`finish` writes the manifest.

    Two runs into one folder at once (``mgc reproduce --sections A`` and ``--sections B``)
    both land in the manifest: :meth:`check` and :meth:`finish` read and update it under a
    lock, the files a running report has cleared count as the report's (``pending``, until
    it finishes or its process is gone), and :meth:`finish` merges rather than replaces.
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
        self.cleared: set[str] = set()
        self.written: list[str] = []
        self._run = f"{os.getpid()}-{id(self):x}"

    @property
    def previous(self) -> set[str]:
        """The files the manifest lists (written by earlier reports, or cleared by a running
        one)."""
        doc = self._manifest()
        return set(doc["files"]) | {f for names in doc["pending"].values() for f in names}

    def _manifest(self) -> dict[str, Any]:
        """The manifest now: ``files`` and the live runs' ``pending`` files (unreadable: none)."""
        try:
            doc = json.loads((self.path / MANIFEST).read_text(encoding="utf-8"))
            files = [str(f) for f in doc.get("files", []) if isinstance(f, str)]
            pending = {str(run): [str(f) for f in names if isinstance(f, str)]
                       for run, names in dict(doc.get("pending") or {}).items()
                       if isinstance(names, list)}
        except (OSError, ValueError, AttributeError, TypeError):
            return {"files": [], "pending": {}, "doc": {}}
        alive = {run: names for run, names in pending.items()
                 if run.split("-")[0].isdigit() and pid_alive(int(run.split("-")[0]))}
        # a report killed while writing: the files it cleared and wrote are the report's
        left = [f for run, names in pending.items() if run not in alive for f in names
                if (self.path / f).exists()]
        return {"files": sorted({*files, *left}), "pending": alive, "doc": doc}

    def _save(self, doc: Mapping[str, Any]) -> None:
        write_text_atomic(self.path / MANIFEST, json.dumps(doc, indent=1, sort_keys=True) + "\n")

    def _safe_name(self, name: str) -> str:
        if not name or "/" in name or "\\" in name or name in (".", "..") or name.startswith("."):
            raise InvalidArgumentError("file name", name, "must be a plain file name")
        return name

    def check(self, names: Iterable[str]) -> None:
        """Refuse (one error naming the files) to overwrite files the report did not write;
        the files checked are recorded in the manifest as this run's (pending)."""
        names = [self._safe_name(n) for n in names]
        with _locked(self.path):
            doc = self._manifest()
            ours = set(doc["files"]) | {f for fs in doc["pending"].values() for f in fs}
            foreign = [n for n in names
                       if ((self.path / n).exists() or (self.path / n).is_symlink())
                       and n not in ours]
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
            pending = dict(doc["pending"], **{self._run: sorted(self.cleared)})
            self._save({**doc["doc"], "files": doc["files"], "pending": pending})

    def claim(self, name: str) -> Path:
        """The path of ``name`` in the folder, after :meth:`check`; recorded as written."""
        if name not in self.written:
            if name not in self.cleared:
                self.check([name])
            self.written.append(name)
        return self.path / name

    def write_text(self, name: str, text: str) -> Path:
        path = self.claim(name)
        write_text_atomic(path, text)
        return path

    def finish(self, info: Mapping[str, Any]) -> Path:
        """Write the manifest: the files of this report (written, or cleared and there now:
        a section that failed half-way may have written some) merged with those it lists
        already (written by earlier or concurrent reports, kept so that a later run may
        overwrite them too), and ``info`` about this run."""
        with _locked(self.path):
            doc = self._manifest()
            # a file this run cleared and that exists now was written by it (or by a
            # concurrent report): a file that existed before was the report's or refused
            files = sorted(set(self.written) | {f for f in {*doc["files"], *self.cleared}
                                                 if (self.path / f).exists()})
            pending = {run: names for run, names in doc["pending"].items() if run != self._run}
            self._save({"format": "mgc-report-manifest", "version": 1, **dict(info),
                        "files": files, "this_run": list(self.written), "pending": pending})
        return self.path / MANIFEST
