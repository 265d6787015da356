"""One CLI vocabulary: one flag for one thing in every command (STYLE.md, convention 21).

:data:`WORDS` is the table: each concept the commands share (a robot count, candidates per
robot, a method, a list of methods, an output file, an output folder, a figure file, a ratio),
its flag, and what the flag means wherever it appears. :data:`ALIASES` lists the old
spellings each command still accepts: :func:`apply` adds them to the parser tree as aliases of
the new flag, and using one prints one line on stderr (``mgc reproduce: --out is deprecated,
use --output-dir``) and then works as before. The help test (``tests/cli/test_help.py``)
walks every parser and checks that each flag of the table means the same everywhere and that
no retired spelling is left except as an alias; the README's guide and the docs print the
table from :func:`markdown_table`.

This module imports only the standard library (``mgc --help`` stays fast).
"""

from __future__ import annotations

import argparse
import sys
from dataclasses import dataclass

__all__ = ["Word", "WORDS", "ALIASES", "RETIRED", "GENERATOR_FLAGS", "CountOrPlacement", "apply", "markdown_table", "word",
           "walk"]


@dataclass(frozen=True)
class Word:
    """A concept of the command line and the one flag that names it.

    ``value`` is what the flag takes: ``"count"`` (an integer), ``"method"`` (one name of
    ``mgc methods``), ``"methods"`` (a comma-separated list of them), ``"file"`` or
    ``"folder"`` (a path), ``"ratio"`` (``A/B`` of methods). ``short`` is the one-letter form,
    where there is one.
    """

    concept: str
    flag: str
    value: str
    meaning: str
    short: str = ""


WORDS: tuple[Word, ...] = (
    Word("robot count", "--robots", "count", "the number of robots (an integer)"),
    Word("target count", "--targets", "count", "the number of targets (an integer)"),
    Word("candidates per robot", "--trajectories", "count",
         "candidate trajectories per robot (an integer; `import matrix`: also one per robot)"),
    Word("robot positions", "--robot-positions", "file",
         "a CSV of robot positions (`import positions`)"),
    Word("target positions", "--target-positions", "file",
         "a CSV of target positions (`import positions`)"),
    Word("method", "--method", "method", "one method of `mgc methods`", "-m"),
    Word("methods", "--methods", "methods",
         "a comma-separated list of methods of `mgc methods`", "-m"),
    Word("planner", "--planner", "method",
         "`mgc simulate`'s planner in the loop: a method, or the random or stay baseline"),
    Word("output file", "--output", "file", "the file a command writes (its main result)", "-o"),
    Word("output folder", "--output-dir", "folder", "the folder a command writes its files into"),
    Word("figure file", "--plot", "file",
         "a figure to draw (the format from the extension: .png, .svg, .pdf)"),
    Word("ratio", "--ratio", "ratio", "a ratio to minimise: `METHOD/opt` or `opt/lp`"),
)

#: Old spellings still accepted, per command path: ``{(command..., old flag): new flag}``.
#: Each prints one deprecation line on stderr when used.
ALIASES: dict[tuple[tuple[str, ...], str], str] = {
    (("generate", "random"), "--k"): "--robots",
    (("generate", "random"), "--m"): "--trajectories",
    (("generate", "random"), "--n"): "--targets",
    (("generate", "geometric"), "--k"): "--robots",
    (("generate", "geometric"), "--m"): "--trajectories",
    (("generate", "geometric"), "--n"): "--targets",
    (("generate", "lp-gap"), "--k"): "--robots",
    (("generate", "unweighted-trap"), "--n"): "--targets-per-set",
    (("import", "positions"), "--robots"): "--robot-positions",
    (("import", "positions"), "--targets"): "--target-positions",
    (("import", "positions"), "--m"): "--trajectories",
    (("reproduce",), "--out"): "--output-dir",
    (("search",), "--save"): "--output-dir",
    (("worst",), "--save"): "--output-dir",
    (("search",), "--objective"): "--ratio",
    (("sensing-map",), "--out"): "--output",
    (("sweep",), "--out"): "--output",
}

#: The flags of generator parameters (:mod:`mgc.generators.registry`) that the vocabulary
#: names, per kind: ``{kind: {parameter: flag}}``; every other parameter is
#: ``--name-with-dashes``.
GENERATOR_FLAGS: dict[str, dict[str, str]] = {
    "random": {"k": "--robots", "m": "--trajectories", "n": "--targets"},
    "geometric": {"k": "--robots", "m": "--trajectories", "n": "--targets",
                  "robots": "--robot-placement", "targets": "--target-placement"},
    "lp-gap": {"k": "--robots"},
    "unweighted-trap": {"n": "--targets-per-set"},
}

#: Spellings that no command may use for anything but an alias of :data:`ALIASES` (they
#: meant different things in different commands).
RETIRED: frozenset[str] = frozenset({"--k", "--m", "--n", "--out", "--save"})

#: ``generate geometric``'s old ``--robots LAYOUT`` / ``--targets LAYOUT`` (the layouts, now
#: ``--robot-placement`` / ``--target-placement``): a value that is not a count but one of
#: these is taken as the old spelling.
PLACEMENT_FLAGS = {"robots": "--robot-placement", "targets": "--target-placement"}


def word(flag: str) -> Word:
    """The :class:`Word` of a flag (``KeyError`` if the flag is not in the table)."""
    for w in WORDS:
        if w.flag == flag:
            return w
    raise KeyError(flag)


def _deprecated(prog: str, old: str, new: str) -> None:
    print(f"{prog}: {old} is deprecated, use {new}", file=sys.stderr, flush=True)


class _DeprecatedMixin:
    """An argparse action that prints one deprecation line when called by an old spelling."""

    _old: dict[str, str]
    _prog: str

    def __call__(self, parser, namespace, values, option_string=None):  # type: ignore[no-untyped-def]
        if option_string in self._old:
            _deprecated(self._prog, option_string, self._old[option_string])
        return super().__call__(parser, namespace, values, option_string)  # type: ignore[misc]


def _alias(parser: argparse.ArgumentParser, prog: str, old: str, new: str) -> None:
    action = parser._option_string_actions.get(new)
    if action is None:
        raise LookupError(f"{prog}: no option {new} to alias {old} to")
    if old in parser._option_string_actions:
        raise LookupError(f"{prog}: {old} is already an option")
    if not isinstance(action, _DeprecatedMixin):
        action.__class__ = type(f"Deprecated{type(action).__name__}",
                                (_DeprecatedMixin, type(action)), {})
        action._old = {}  # type: ignore[attr-defined]
        action._prog = prog  # type: ignore[attr-defined]
    action._old[old] = new  # type: ignore[attr-defined]
    action.option_strings.append(old)
    parser._option_string_actions[old] = action
    if action.help and action.help is not argparse.SUPPRESS:
        action.help = f"{action.help} ({old}: deprecated)"


def walk(parser: argparse.ArgumentParser, path: tuple[str, ...] = ()):
    """``(path, parser)`` of ``parser`` and every sub-command's parser below it (``path``: the
    command words that lead there)."""
    yield path, parser
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            for name, sub in action.choices.items():
                yield from walk(sub, path + (name,))


def apply(parser: argparse.ArgumentParser) -> None:
    """Add every old spelling of :data:`ALIASES` to the ``mgc`` parser tree."""
    parsers = dict(walk(parser, ()))
    for (path, old), new in ALIASES.items():
        if path in parsers:
            _alias(parsers[path], "mgc " + " ".join(path), old, new)


class CountOrPlacement(argparse.Action):
    """``generate geometric --robots`` / ``--targets``: a count, or (the old spelling) a
    layout name, which sets the layout and prints one deprecation line."""

    def __init__(self, *args, placement: str, layouts: tuple[str, ...], **kwargs) -> None:
        self.placement = placement
        self.layouts = layouts
        super().__init__(*args, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None):  # type: ignore[no-untyped-def]
        try:
            setattr(namespace, self.dest, int(values))
            return
        except ValueError:
            pass
        if values in self.layouts:
            _deprecated(parser.prog, f"{option_string} {values}",
                        f"{PLACEMENT_FLAGS[self.placement]} {values}")
            setattr(namespace, self.placement, values)
            return
        raise argparse.ArgumentError(self, f"expected a count (an integer), got {values!r}")


def markdown_table() -> str:
    """The vocabulary as a Markdown table (the guide's and the docs')."""
    rows = ["| concept | flag | means, in every command | old spellings (deprecated) |",
            "|---|---|---|---|"]
    for w in WORDS:
        old = sorted({f"`{o}` ({' '.join(p)})" for (p, o), n in ALIASES.items() if n == w.flag})
        flag = f"`{w.short}`, `{w.flag}`" if w.short else f"`{w.flag}`"
        rows.append(f"| {w.concept} | {flag} | {w.meaning} | {', '.join(old) or '-'} |")
    return "\n".join(rows)
