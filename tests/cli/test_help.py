"""``--help`` of every command: accepted values listed, each default shown once and true.

Walks every sub-command's parser (``mgc COMMAND``, ``mgc generate KIND``, ``mgc import
KIND``) and checks each option:

* an option with argparse ``choices`` lists them (``{a,b,c}`` or in its help text);
* an option whose accepted values are a closed set checked by the library lists exactly
  that set (``_LISTED`` below names the library's description);
* no help text shows two defaults;
* a default that is shown equals the parser's real default or, when the parser's is None
  (the command resolves it), the library's (``_LIBRARY_DEFAULTS``);
* an option with a real default (not None, False or empty) shows it.
"""

from __future__ import annotations

import argparse
import math
import re
import subprocess
import sys

import pytest

from mgc.cli import build_parser
from mgc.cli.vocabulary import walk


PARSERS = dict(walk(build_parser(), ("mgc",)))
_SKIP = (argparse._SubParsersAction, argparse._HelpAction, argparse._VersionAction)


def _options(path):
    for action in PARSERS[path]._actions:
        if not isinstance(action, _SKIP) and action.option_strings:
            yield action


def _sim_default(dest):
    from mgc.sim.registry import parameter

    return parameter(dest).default


def _library(name):
    module, _, attr = name.partition(":")
    return getattr(__import__(module, fromlist=[attr]), attr)


#: Options whose parser default is None because the command resolves it: where the library
#: keeps the real one.
_LIBRARY_DEFAULTS = {
    ("compare", "store"): "mgc.studies.comparison:DEFAULT_STORE",
    ("compare", "max_files"): "mgc.studies.comparison:MAX_FILES",
    ("sweep", "store"): "mgc.studies.comparison:DEFAULT_STORE",
    ("verify", "enumerate"): "mgc.verify:DEFAULT_ENUMERATE_LIMIT",
    ("verify", "tolerance"): "mgc.verify:DEFAULT_TOLERANCE",
    ("verify", "resolve_time_limit"): "mgc.verify:DEFAULT_RESOLVE_TIME_LIMIT",
    ("worst", "methods"): "mgc.search.worst:DEFAULT_METHODS",
    ("worst", "solves"): "mgc.search.driver:DEFAULT_EXACT_SOLVES",
    ("worst", "max_structures"): "mgc.search.exact.run:DEFAULT_MAX_STRUCTURES",
    ("search", "max_structures"): "mgc.search.exact.run:DEFAULT_MAX_STRUCTURES",
    ("search", "solves"): "mgc.search.driver:DEFAULT_SOLVES",
    ("search", "objective"): None,  # "greedy/opt", checked below
    ("sensing-map", "dpi"): "mgc.plotting:DEFAULT_DPI",
    ("theorem1", "dpi"): "mgc.plotting:DEFAULT_DPI",
    ("simulate", "dpi"): "mgc.plotting:DEFAULT_DPI",
    ("compare", "dpi"): "mgc.plotting:DEFAULT_DPI",
}


def _sensing_kinds():
    from mgc.sensing.quality import quality_kinds

    return quality_kinds()


def _geometric_qualities():
    from mgc.scenes.options import QUALITIES

    return [q for q in QUALITIES if not q.startswith("sensing:")] + \
        [f"sensing:{k}" for k in _sensing_kinds()]


#: Options whose accepted values the library checks (no argparse choices, so that ``mgc
#: --help`` imports no numpy): the help must list every one of them.
_LISTED = {
    ("mgc", "generate", "geometric", "--quality"): _geometric_qualities,
    ("mgc", "import", "positions", "--quality"): _geometric_qualities,
    ("mgc", "simulate", "--quality"): _sensing_kinds,
    ("mgc", "simulate", "--target-motion"): lambda: _library("mgc.sim.config:_TARGET_MOTIONS"),
    ("mgc", "simulate", "--candidates"): lambda: _library("mgc.sim.config:_CANDIDATES"),
    ("mgc", "simulate", "--sensor"): lambda: _library("mgc.sim.config:_SENSORS"),
    ("mgc", "simulate", "--estimator"): lambda: _library("mgc.sim.config:_ESTIMATORS"),
    ("mgc", "search", "--quality"): lambda: list(_library("mgc.search.levels:QUALITY_MODELS")),
    ("mgc", "search", "--strategy"): lambda: _library("mgc.search.driver:STRATEGIES"),
}

_DEFAULT = re.compile(r"\bdefaults?\b", re.IGNORECASE)


def _shown_default(text: str) -> str | None:
    """The default a help text shows: ``(default: X)``, ``default X`` or ``X (default)``."""
    m = re.search(r"\bdefault:?\s+([^;)]+)", text)
    if m:
        return m.group(1).split(" = ")[0].strip()
    m = re.search(r"(\S+)\s+\(default\)", text)
    return m.group(1) if m else None


def _number(text: str) -> float | None:
    try:
        return float(text)
    except ValueError:
        return None


def _equal(shown: str, value) -> bool:
    if isinstance(value, (list, tuple)):
        parts = [p.strip() for p in re.split(r"[,x]\s*", shown)]
        return len(parts) == len(value) and all(_equal(p, v) for p, v in zip(parts, value))
    if value is None:
        return shown.lower() in ("none", "no limit")
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        # the value shown, or the first number in words ("the house style's 200")
        first = re.search(r"[-+]?\d[\d.]*(?:e[-+]?\d+)?", shown)
        num = _number(shown) if _number(shown) is not None else \
            (_number(first.group(0)) if first else None)
        return num is not None and math.isclose(num, float(value), rel_tol=1e-3)
    return shown == str(value)


def _command(path):
    return path[1] if len(path) > 1 else ""


def _real_default(path, action):
    """The default the command really uses for ``action`` (``NotImplemented``: unknown)."""
    if action.default is not None:
        return action.default
    key = (_command(path), action.dest)
    if _command(path) == "simulate" and action.dest in _library(
            "mgc.sim.config:SimulationConfig").names():
        return _sim_default(action.dest)
    if key in _LIBRARY_DEFAULTS:
        where = _LIBRARY_DEFAULTS[key]
        return "greedy/opt" if where is None else _library(where)
    return NotImplemented


CASES = [(path, action) for path in PARSERS for action in _options(path)]
IDS = [" ".join(path[1:]) + " " + action.option_strings[-1] for path, action in CASES]


def test_every_command_is_walked():
    commands = {p[1] for p in PARSERS if len(p) > 1}
    assert {"compare", "generate", "import", "simulate", "solve", "verify"} <= commands
    from mgc.generators import kinds

    assert {p[2] for p in PARSERS if len(p) > 2 and p[1] == "generate"} == set(kinds())


@pytest.mark.parametrize("path, action", CASES, ids=IDS)
def test_option_help(path, action):
    text = " ".join((action.help or "").split())
    where = f"{' '.join(path)} {action.option_strings[-1]}: {text!r}"
    assert text, f"{where}: no help"
    # Accepted values: argparse choices shown ({a,b}) or listed; library-checked sets listed.
    if action.choices is not None:
        assert action.metavar is None or all(str(c) in text for c in action.choices), where
    listed = _LISTED.get(path + (action.option_strings[-1],))
    if listed is not None:
        missing = [v for v in listed() if v not in text]
        assert not missing, f"{where}: does not list {missing}"
    # One default, and the true one.
    assert len(_DEFAULT.findall(text)) <= 1, f"{where}: shows more than one default"
    shown = _shown_default(text)
    if isinstance(action, (argparse._StoreTrueAction, argparse._StoreFalseAction,
                           argparse._StoreConstAction, argparse._CountAction)):
        return  # a flag: off unless given (its help may say what happens by default)
    real = _real_default(path, action)
    if isinstance(action, argparse.BooleanOptionalAction):
        flag = [s for s in action.option_strings if s.startswith("--no-") == (not real)][0]
        assert shown == flag, f"{where}: should show (default: {flag})"
        return
    if real is argparse.SUPPRESS or (action.required and real in (None, NotImplemented)):
        return
    if shown is None:
        assert real in (None, NotImplemented, False, [], ()), \
            f"{where}: the default {real!r} is not shown"
        return
    assert "None" not in shown, f"{where}: shows Python's None"
    if real is NotImplemented or real is None:
        # A default the command works out (the CPUs, half the world): words, not a value.
        assert _number(shown) is None, f"{where}: shows {shown!r} but the parser's default is None"
        return
    assert _equal(shown, real), f"{where}: shows {shown!r}, the real default is {real!r}"


def test_the_registry_lists_the_sensing_qualities():
    from mgc.generators.registry import SENSING_QUALITIES

    assert list(SENSING_QUALITIES) == _sensing_kinds()


def test_generate_geometric_help_lists_values_and_no_double_default(capsys):
    with pytest.raises(SystemExit):
        build_parser().parse_args(["generate", "geometric", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    for values in ("{radial,grid4,offsets,graph}", "{uniform,clustered,near-robots}",
                   "{uniform,grid}", "inverse-min-distance, binary, linear"):
        assert values in text
    assert "(default: None)" not in text and "(default 2) (default" not in text


def test_help_imports_only_the_standard_library():
    code = ("import sys; from mgc.cli import build_parser; build_parser(); "
            "print(sorted({m.split('.')[0] for m in sys.modules} & "
            "{'numpy', 'scipy', 'matplotlib', 'highspy', 'cvxpy', 'dask'}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


# -- One vocabulary (mgc/cli/vocabulary.py; STYLE.md, convention 21) ------------------------

from mgc.cli import vocabulary  # noqa: E402


def _is_count(action) -> bool:
    return action.type is int or isinstance(action, vocabulary.CountOrPlacement)


_CHECK_VALUE = {
    "count": _is_count,
    "method": lambda a: a.type in (None, str) and a.nargs is None and "," not in (a.metavar or ""),
    "methods": lambda a: a.type is None and a.nargs is None,
    "file": lambda a: a.type is None and a.nargs is None and "DIR" not in (a.metavar or ""),
    "folder": lambda a: a.type is None and a.metavar == "DIR",
    "ratio": lambda a: a.type is None,
}

#: Where a word's flag takes another form of its value on purpose (and why).
_VALUE_EXCEPTIONS = {
    # import matrix: rows per robot of a 2-D matrix, one count or one per robot ("9,9,12")
    (("mgc", "import", "matrix"), "--trajectories"),
}


def test_the_vocabulary_table_is_well_formed():
    flags = [w.flag for w in vocabulary.WORDS]
    assert len(flags) == len(set(flags))
    assert set(_CHECK_VALUE) >= {w.value for w in vocabulary.WORDS}
    for (path, old), new in vocabulary.ALIASES.items():
        assert ("mgc", *path) in PARSERS, path
        assert old != new


@pytest.mark.parametrize("path", list(PARSERS), ids=[" ".join(p) for p in PARSERS])
def test_every_flag_of_the_vocabulary_means_the_same_everywhere(path):
    for action in _options(path):
        old = getattr(action, "_old", {})
        for flag in action.option_strings:
            where = f"{' '.join(path)} {flag}"
            if flag in old:  # an old spelling: an alias of the flag the table names
                assert old[flag] in action.option_strings, where
                continue
            assert flag not in vocabulary.RETIRED, f"{where}: a retired spelling, not an alias"
            try:
                w = vocabulary.word(flag)
            except KeyError:
                continue
            if (path, flag) in _VALUE_EXCEPTIONS:
                continue
            assert _CHECK_VALUE[w.value](action), f"{where}: must be {w.concept} ({w.meaning})"
            if w.short and w.short in action.option_strings:
                continue
            if flag == "--output":
                assert "-o" in action.option_strings, f"{where}: -o is --output's short form"
        if "-o" in action.option_strings:
            assert "--output" in action.option_strings, f"{' '.join(path)}: -o must be --output"


@pytest.mark.parametrize("path, old", list(vocabulary.ALIASES),
                         ids=[" ".join(p) + " " + o for p, o in vocabulary.ALIASES])
def test_an_old_spelling_is_an_alias_with_one_deprecation_line(path, old, capsys):
    new = vocabulary.ALIASES[(path, old)]
    parser = build_parser()
    action = dict(walk(parser, ("mgc",)))[("mgc", *path)]._option_string_actions[old]
    assert new in action.option_strings and action.dest == \
        dict(walk(parser, ("mgc",)))[("mgc", *path)]._option_string_actions[new].dest
    # Call it as argparse would: one line on stderr, naming both spellings, and the value set.
    import argparse as _argparse

    ns = _argparse.Namespace()
    value = None if action.nargs == 0 else ("3" if _is_count(action) else "x.csv")
    action(parser, ns, value, old)
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and old in err[0] and new in err[0] and "deprecated" in err[0]
    action(parser, ns, value, new)
    assert capsys.readouterr().err == ""


def test_old_and_new_spellings_write_the_same_instance(tmp_path, capsys):
    from mgc.cli import main

    a, b = tmp_path / "a.json", tmp_path / "b.json"
    assert main(["generate", "geometric", "--k", "3", "--m", "4", "--n", "5", "--robots", "grid",
                 "--targets", "clustered", "--seed", "1", "-o", str(a)]) == 0
    err = capsys.readouterr().err
    assert err.count("deprecated") == 5 and "--robot-placement grid" in err
    assert main(["generate", "geometric", "--robots", "3", "--trajectories", "4", "--targets",
                 "5", "--robot-placement", "grid", "--target-placement", "clustered",
                 "--seed", "1", "-o", str(b)]) == 0
    assert "deprecated" not in capsys.readouterr().err
    assert a.read_bytes() == b.read_bytes()


def test_a_count_that_is_neither_a_count_nor_a_layout_is_refused(capsys):
    from mgc.cli import main

    with pytest.raises(SystemExit) as exit_:
        main(["generate", "geometric", "--robots", "many", "--trajectories", "2",
              "--targets", "2", "-o", "x.json"])
    assert exit_.value.code == 2
    assert "expected a count" in capsys.readouterr().err


def test_the_guide_prints_the_vocabulary_table():
    from pathlib import Path

    guide = (Path(__file__).resolve().parents[2] / "docs" / "guide.md").read_text()
    assert vocabulary.markdown_table() in guide
