"""A Sphinx extension of mgc's own: pages generated from the code at build time.

* ``cli.rst``: the vocabulary of flags (:mod:`mgc.cli.vocabulary`), then every
  sub-command's ``--help``, from the parser itself (:func:`mgc.cli.build_parser`), so the
  page cannot drift from the command line.
* ``gallery.rst``: the report's figures, the copies ``mgc reproduce``'s studies commit in
  ``benchmarks/results/`` (``python analysis/study.py --document NAME``), one section each.

The pages are written into ``docs/_generated/`` (not committed) when the builder starts.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from mgc.cli import build_parser, vocabulary

GENERATED = Path(__file__).resolve().parent / "_generated"
RESULTS = Path(__file__).resolve().parents[1] / "benchmarks" / "results"


def _subcommands(parser: argparse.ArgumentParser) -> dict[str, argparse.ArgumentParser]:
    for action in parser._actions:  # argparse keeps sub-parsers only here
        if isinstance(action, argparse._SubParsersAction):
            return dict(action.choices)
    return {}


def _literal(text: str) -> list[str]:
    return ["::", ""] + ["    " + line if line else "" for line in text.rstrip().splitlines()] + [""]


def cli_page() -> str:
    """The reStructuredText of the command-line reference."""
    parser = build_parser()
    lines = ["Command line", "============", "",
             "One flag for one thing in every command (:mod:`mgc.cli.vocabulary`); an old "
             "spelling still works and prints one deprecation line.", ""]
    lines += [".. list-table::", "   :header-rows: 1", ""]
    for row in [("concept", "flag", "means", "old spellings")] + [
            (w.concept, " ".join(filter(None, (w.short, w.flag))), w.meaning.replace("`", "``"),
             ", ".join(sorted({f"{o} ({' '.join(p)})" for (p, o), n in vocabulary.ALIASES.items()
                               if n == w.flag})) or "-")
            for w in vocabulary.WORDS]:
        lines += [f"   * - {row[0]}"] + [f"     - {cell}" for cell in row[1:]]
    lines += ["", "Every sub-command of ``mgc``, with the text its ``--help`` prints.", ""]
    lines += _literal(parser.format_help())
    for name, sub in sorted(_subcommands(parser).items()):
        lines += [f"mgc {name}", "-" * (4 + len(name)), ""]
        lines += _literal(sub.format_help())
        for sname, ssub in sorted(_subcommands(sub).items()):
            title = f"mgc {name} {sname}"
            lines += [title, "~" * len(title), ""] + _literal(ssub.format_help())
    return "\n".join(lines) + "\n"


def gallery_page() -> str:
    """The reStructuredText of the figure gallery: every committed figure of the report."""
    lines = ["Gallery", "=======", "",
             "The figures ``mgc reproduce`` draws, as committed in ``benchmarks/results/`` "
             "(full presets; each study's document there gives the numbers).", ""]
    for png in sorted(RESULTS.glob("*.png")):
        title = png.stem.replace("_", " ")
        lines += [title, "-" * len(title), "", f".. image:: /../benchmarks/results/{png.name}",
                  f"   :alt: {title}", "   :width: 100%", ""]
    return "\n".join(lines) + "\n"


def _write(name: str, text: str) -> None:
    GENERATED.mkdir(exist_ok=True)
    path = GENERATED / name
    if not path.exists() or path.read_text() != text:  # unchanged pages keep their mtime
        path.write_text(text)


def generate(app: Any) -> None:
    _write("cli.rst", cli_page())
    _write("gallery.rst", gallery_page())


def setup(app: Any) -> dict[str, Any]:
    app.connect("builder-inited", generate)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
