"""Hostile input, paths and arguments (issue 11): every case gets exit 0, 1 or 2 and at most one
line on stderr naming what was wrong: never a signal, a traceback, a hang or exit 3.

The cases are enumerated in :data:`CASES` (``pytest tests/cli/test_hostile.py -q`` counts them);
each runs ``mgc.cli.main`` in this process under a 20 s alarm, so a case that blocks fails
instead of hanging the suite.
"""

from __future__ import annotations

import gzip
import json
import os
import signal
import socket
import sqlite3
import stat
from pathlib import Path

import pytest

import mgc
from mgc.cli import main

OK = {"format": "mgc-instance", "version": 1, "n_targets": 2,
      "robots": [{"trajectories": [{"covers": [[0, 1.0]]}, {"covers": [[1, 0.5]]}]},
                 {"trajectories": [{"covers": [[0, 1.0]]}]}]}


def _text(doc: dict) -> str:
    return json.dumps(doc)


def _with(**changes) -> str:
    return _text({**OK, **changes})


def _cover(value: str) -> str:
    return _text(OK).replace("[1, 0.5]", f"[1, {value}]", 1)


def _nested(depth: int) -> str:
    return _text(OK)[:-1] + ', "meta": ' + '{"a": ' * depth + "1" + "}" * depth + "}"


def _bomb(path: Path) -> None:
    with gzip.open(path, "wb", compresslevel=9) as fh:
        fh.write(b'{"format": "mgc-instance", "version": 1, "n_targets": 1, "robots": '
                 b'[{"trajectories": [{"covers": []}]}], "meta": {"x": "')
        block = b" " * (1 << 20)
        for _ in range(72):  # 72 MiB of text in about 70 KiB: more than 64 MiB and 50x
            fh.write(block)
        fh.write(b'"}}')


# Each case: (id, how to make the file in tmp (text, bytes, or a callable(path)), extra args).
FILES = [
    ("empty", "", None),
    ("whitespace", "  \n\t", None),
    ("truncated", _text(OK)[:40], None),
    ("not-json", "robots: 1", None),
    ("json-array", "[1, 2]", None),
    ("wrong-format", _with(format="other"), None),
    ("version-2", _with(version=2), None),
    ("version-400-digits", _text(OK).replace('"version": 1', '"version": ' + "9" * 400), None),
    ("n-targets-400-digits", _text(OK).replace('"n_targets": 2', '"n_targets": ' + "9" * 400), None),
    ("target-400-digits", _text(OK).replace("[1, 0.5]", "[" + "9" * 400 + ", 0.5]", 1), None),
    ("quality-400-digits", _cover("9" * 400), None),
    ("quality-5000-digits", _cover("9" * 5000), None),
    ("quality-1e400", _cover("1e400"), None),
    ("quality-nan", _cover("NaN"), None),
    ("quality-infinity", _cover("-Infinity"), None),
    ("quality-negative", _cover("-1"), None),
    ("quality-true", _cover("true"), None),
    ("quality-string", _cover('"1"'), None),
    ("target-float", _text(OK).replace("[1, 0.5]", "[1.0, 0.5]", 1), None),
    ("target-negative", _text(OK).replace("[1, 0.5]", "[-1, 0.5]", 1), None),
    ("target-duplicate", _text(OK).replace("[1, 0.5]", "[1, 0.5], [1, 0.25]", 1), None),
    ("unknown-key", _with(extra=1), None),
    ("no-robots", _with(robots=[]), None),
    ("robots-not-list", _with(robots={"a": 1}), None),
    ("targets-wrong-length", _with(targets=["a"]), None),
    ("meta-not-object", _with(meta=[1]), None),
    ("meta-990-deep", _nested(990), None),
    ("meta-120-deep", _nested(120), None),
    ("meta-100000-deep", _nested(100000), None),
    ("robots-990-deep", _text(OK).replace('"robots": [', '"robots": ' + "[" * 990, 1)
     .replace("]}]}]}", "]}]}]}" + "]" * 990, 1), None),
    ("name-lone-surrogate", _text(OK)[:-1] + ', "name": "\\ud800"}', None),
    ("meta-key-lone-surrogate", _text(OK)[:-1] + ', "meta": {"\\udc80": 1}}', None),
    ("target-name-lone-surrogate", _with(targets=["a", "b"]).replace('"b"', '"\\udfff"'), None),
    ("trajectory-name-lone-surrogate", _text(OK).replace('{"covers": [[1, 0.5]]}',
                                                         '{"name": "\\ud83d", "covers": [[1, 0.5]]}'), None),
    ("invalid-utf8", b'{"format": "mgc-instance", "name": "\xff\xfe"}', None),
    ("nul-bytes", b"\x00" * 64, None),
    ("n-targets-1e8-in-120-bytes", _text(OK).replace('"n_targets": 2', '"n_targets": 100000000'), None),
    ("n-targets-4e8", _text(OK).replace('"n_targets": 2', '"n_targets": 400000000'), None),
    ("n-targets-2e9", _text(OK).replace('"n_targets": 2', '"n_targets": 2000000000'), None),
    ("n-targets-3e9", _text(OK).replace('"n_targets": 2', '"n_targets": 3000000000'), None),
    ("gzip-valid", gzip.compress(_text(OK).encode()), None),
    ("gzip-damaged", gzip.compress(_text(OK).encode())[:30] + b"garbage", None),
    ("gzip-truncated", gzip.compress(_text(OK).encode())[:-6], None),
    ("gzip-magic-only", b"\x1f\x8b", None),
    ("gzip-of-garbage", gzip.compress(os.urandom(256)), None),
    ("gzip-bomb", _bomb, None),
    ("gzip-nested-in-gzip", gzip.compress(gzip.compress(_text(OK).encode())), None),
]


def _special(kind: str, tmp: Path) -> str:
    """A path of a special kind in ``tmp`` (FIFO, socket, loop, ...)."""
    if kind == "fifo":
        os.mkfifo(tmp / "fifo")
        return str(tmp / "fifo")
    if kind == "socket":
        sock = socket.socket(socket.AF_UNIX)
        sock.bind(str(tmp / "sock"))
        _SOCKETS.append(sock)
        return str(tmp / "sock")
    if kind == "loop":
        os.symlink("loop", tmp / "loop")
        return str(tmp / "loop")
    if kind == "dangling":
        os.symlink("nowhere.json", tmp / "dangling")
        return str(tmp / "dangling")
    if kind == "dir":
        (tmp / "d").mkdir()
        return str(tmp / "d")
    if kind == "file-as-dir":
        (tmp / "f.json").write_text(_text(OK))
        return str(tmp / "f.json" / "x")
    if kind == "long-name":
        return str(tmp / ("y" * 300 + ".json"))
    if kind == "missing":
        return str(tmp / "missing.json")
    return kind  # a device or ''


_SOCKETS: list[socket.socket] = []
PATHS = ["fifo", "socket", "loop", "dangling", "dir", "file-as-dir", "long-name", "missing",
         "/dev/urandom", "/dev/zero", "/dev/null", "/dev/tty", ""]


def _run(argv: list[str], capsys) -> tuple[int, str, str]:
    def alarm(signum, frame):
        raise TimeoutError(f"mgc {' '.join(argv)} did not finish within 20 s")

    old = signal.signal(signal.SIGALRM, alarm)
    signal.alarm(20)
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's usage errors
        code = int(exc.code)
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)
    out, err = capsys.readouterr()
    return code, out, err


def _assert_clean(code: int, err: str, *, expect_error: bool = True) -> None:
    assert code in (0, 1, 2), err
    assert "Traceback" not in err and "internal error" not in err, err
    lines = err.strip().splitlines()
    assert len(lines) <= 1, err
    if expect_error:
        assert code != 0 and len(lines) == 1, err


@pytest.fixture(autouse=True)
def _close_sockets():
    yield
    while _SOCKETS:
        _SOCKETS.pop().close()


@pytest.mark.parametrize("name, content, _", FILES, ids=[c[0] for c in FILES])
def test_hostile_instance_file(tmp_path, capsys, name, content, _):
    path = tmp_path / "case.json"
    if callable(content):
        content(path)
    elif isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content, encoding="utf-8")
    code, out, err = _run(["solve", str(path)], capsys)
    _assert_clean(code, err, expect_error=name != "gzip-valid")
    if code:
        assert str(path) in err


@pytest.mark.parametrize("kind", PATHS)
def test_hostile_input_path(tmp_path, capsys, kind):
    if kind == "/dev/tty" and not os.path.exists("/dev/tty"):
        pytest.skip("no /dev/tty")
    path = _special(kind, tmp_path)
    for argv in (["solve", path], ["verify", path, path], ["compare", path, "--store", "none"]):
        code, out, err = _run(argv, capsys)
        _assert_clean(code, err)


OUTPUT_COMMANDS = {
    "solve -o": lambda inst, out: ["solve", inst, "-o", out],
    "generate -o": lambda inst, out: ["generate", "random", "--k", "2", "--m", "2", "--n", "3",
                                      "--seed", "1", "-o", out],
    "compare --table": lambda inst, out: ["compare", inst, "-m", "greedy", "-j", "0",
                                          "--store", "none", "--table", out],
    "theorem1 --plot": lambda inst, out: ["theorem1", "--alpha", "0.5", "--beta", "1",
                                          "--plot", out],
    "sensing-map --out": lambda inst, out: ["sensing-map", "--grid", "3", "--out", out],
}
OUTPUTS = ["", "fifo", "/dev/null", "dir", "dir/", "loop", "missing-folder/x.json", "long-name",
           "socket"]


@pytest.mark.parametrize("command", list(OUTPUT_COMMANDS))
@pytest.mark.parametrize("kind", OUTPUTS)
def test_hostile_output_path(tmp_path, capsys, command, kind):
    inst = tmp_path / "inst.json"
    inst.write_text(_text(OK))
    if kind == "dir/":
        (tmp_path / "d").mkdir()
        out = str(tmp_path / "d") + "/"
    elif kind == "missing-folder/x.json":
        out = str(tmp_path / kind)
    else:
        out = _special(kind, tmp_path)
    before = os.lstat(out) if out and os.path.lexists(out) else None
    code, _, err = _run(OUTPUT_COMMANDS[command](str(inst), out), capsys)
    _assert_clean(code, err)
    if before is not None:  # the special file is left alone (and /dev/null stays a device)
        after = os.lstat(out)
        assert stat.S_IFMT(after.st_mode) == stat.S_IFMT(before.st_mode)
        assert after.st_ino == before.st_ino
    assert not [p for p in tmp_path.rglob("*.tmp")]


def _foreign(tmp: Path) -> str:
    path = tmp / "app.db"
    db = sqlite3.connect(path)
    db.execute("CREATE TABLE users (name TEXT)")
    db.execute("INSERT INTO users VALUES ('x')")
    db.commit()
    db.close()
    return str(path)


ARGUMENTS = [
    ("compare-store-dir-slash", lambda t: ["compare", "{inst}", "-j", "0", "--store", str(t) + "/"]),
    ("compare-store-dir", lambda t: ["compare", "{inst}", "-j", "0", "--store", str(t)]),
    ("compare-store-fifo", lambda t: ["compare", "{inst}", "-j", "0", "--store", _special("fifo", t)]),
    ("compare-store-foreign", lambda t: ["compare", "{inst}", "-j", "0", "--store", _foreign(t)]),
    ("compare-store-empty-name", lambda t: ["compare", "{inst}", "-j", "0", "--store", ""]),
    ("compare-store-under-file", lambda t: ["compare", "{inst}", "-j", "0", "--store", "{inst}/s.sqlite"]),
    ("compare-solutions-fifo", lambda t: ["compare", "{inst}", "-j", "0", "--store", "none",
                                          "--solutions", _special("fifo", t)]),
    ("compare-solutions-deep", lambda t: ["compare", "{inst}", "-j", "0", "--store", "none",
                                          "--solutions", _write(t, "deep.json", "[" * 5000 + "]" * 5000)]),
    ("compare-solutions-not-json", lambda t: ["compare", "{inst}", "-j", "0", "--store", "none",
                                              "--solutions", _write(t, "s.json", "{")]),
    ("compare-scheduler-file-missing", lambda t: ["compare", "{inst}", "--store", "none",
                                                  "--scheduler-file", str(t / "nope.json")]),
    ("compare-workers-huge", lambda t: ["compare", "{inst}", "--store", "none", "-j", "x"]),
    ("search-sizes-huge", lambda t: ["search", "--sizes", "100000x100000x100000"]),
    ("search-sizes-garbage", lambda t: ["search", "--sizes", "2x2"]),
    ("search-save-existing-file", lambda t: ["search", "--sizes", "2x2x2", "--save", "{inst}"]),
    ("search-output-fifo", lambda t: ["search", "--sizes", "2x2x2", "-o", _special("fifo", t)]),
    ("sensing-map-unknown-format", lambda t: ["sensing-map", "--grid", "3", "--out", str(t / "m.xyz")]),
    ("generate-name-invalid-utf8", lambda t: ["generate", "random", "--k", "2", "--m", "2", "--n", "2",
                                              "-o", str(t / "g.json"), "--name", "a\udcff"]),
    ("solve-option-garbage", lambda t: ["solve", "{inst}", "--option", "=="]),
    ("solve-time-limit-nan", lambda t: ["solve", "{inst}", "-m", "ilp", "--time-limit", "nan"]),
    ("solve-time-limit-inf", lambda t: ["solve", "{inst}", "-m", "ilp", "--time-limit", "inf"]),
    ("verify-result-deep-stats", lambda t: ["verify", _write(t, "r.json", '{"format": "mgc-result", '
                                            '"version": 1, "status": "approximate", "stats": '
                                            + "[" * 500 + "]" * 500 + "}"), "{inst}"]),
    ("verify-result-surrogate", lambda t: ["verify", _write(t, "r.json", '{"format": "mgc-result", '
                                           '"version": 1, "status": "approximate", "method": "\\ud800"}'),
                                           "{inst}"]),
]


def _write(tmp: Path, name: str, text: str) -> str:
    (tmp / name).write_text(text)
    return str(tmp / name)


@pytest.mark.parametrize("name, make", ARGUMENTS, ids=[a[0] for a in ARGUMENTS])
def test_hostile_arguments(tmp_path, capsys, name, make):
    inst = tmp_path / "inst.json"
    inst.write_text(_text(OK))
    sub = tmp_path / "work"
    sub.mkdir()
    argv = [a.replace("{inst}", str(inst)) for a in make(sub)]
    foreign = [a for a in argv if a.endswith("app.db")]
    before = Path(foreign[0]).read_bytes() if foreign else None
    code, _, err = _run(argv, capsys)
    _assert_clean(code, err)
    if before is not None:  # another application's database is not touched (no table, no WAL)
        assert Path(foreign[0]).read_bytes() == before
        assert not Path(foreign[0] + "-wal").exists()


def test_the_counts_of_hostile_cases():
    """The closing note's count: instance files x 1 command, input paths x 3 commands,
    output paths x 5 commands, arguments."""
    total = len(FILES) + 3 * len(PATHS) + len(OUTPUTS) * len(OUTPUT_COMMANDS) + len(ARGUMENTS)
    assert total >= 150, total


def test_a_valid_file_with_lone_surrogates_cannot_be_built_so_every_loaded_file_saves(tmp_path):
    with pytest.raises(mgc.InvalidInstanceError, match="lone surrogate"):
        mgc.Instance.from_covers([[{0: 1.0}]], n_targets=1, robot_names=["\udc80"])
    with pytest.raises(mgc.InvalidInstanceError, match="lone surrogate"):
        mgc.Instance.from_covers([[{0: 1.0}]], n_targets=1, meta={"k": ["\ud800"]})
