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
def test_hostile_instance_file(tmp_path, name, content, _, cli):
    path = tmp_path / "case.json"
    if callable(content):
        content(path)
    elif isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content, encoding="utf-8")
    code, out, err = cli(*["solve", str(path)])
    _assert_clean(code, err, expect_error=name != "gzip-valid")
    if code:
        assert str(path) in err


@pytest.mark.parametrize("kind", PATHS)
def test_hostile_input_path(tmp_path, kind, monkeypatch, cli):
    if kind == "/dev/tty" and not os.path.exists("/dev/tty"):
        pytest.skip("no /dev/tty")
    path = _special(kind, tmp_path)
    # Run from a folder full of instances (a checkout without a .venv): the empty name must be
    # refused as such, not expanded into every file under the current folder (issue 20: it
    # passed in CI only because the walk stopped at a JSON list inside .venv/).
    (tmp_path / "lib").mkdir()
    for i in range(3):
        (tmp_path / "lib" / f"i{i}.json").write_text(_text(OK))
    monkeypatch.chdir(tmp_path)
    for argv in (["solve", path], ["verify", path, path], ["compare", path, "--store", "none"]):
        code, out, err = cli(*argv)
        _assert_clean(code, err)
        if kind == "":
            assert code == 2 and "empty" in err, err


OUTPUT_COMMANDS = {
    "solve -o": lambda inst, out: ["solve", inst, "-o", out],
    "generate -o": lambda inst, out: ["generate", "random", "--robots", "2", "--trajectories", "2", "--targets", "3",
                                      "--seed", "1", "-o", out],
    "compare --table": lambda inst, out: ["compare", inst, "-m", "greedy", "-j", "0",
                                          "--store", "none", "--table", out],
    "theorem1 --plot": lambda inst, out: ["theorem1", "--alpha", "0.5", "--beta", "1",
                                          "--plot", out],
    "sensing-map --out": lambda inst, out: ["sensing-map", "--grid", "3", "-o", out],
}
OUTPUTS = ["", "fifo", "/dev/null", "dir", "dir/", "loop", "missing-folder/x.json", "long-name",
           "socket"]


@pytest.mark.parametrize("command", list(OUTPUT_COMMANDS))
@pytest.mark.parametrize("kind", OUTPUTS)
def test_hostile_output_path(tmp_path, command, kind, cli):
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
    code, _, err = cli(*OUTPUT_COMMANDS[command](str(inst), out))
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
    ("search-save-existing-file", lambda t: ["search", "--sizes", "2x2x2", "--output-dir", "{inst}"]),
    ("search-output-fifo", lambda t: ["search", "--sizes", "2x2x2", "-o", _special("fifo", t)]),
    ("sensing-map-unknown-format", lambda t: ["sensing-map", "--grid", "3", "-o", str(t / "m.xyz")]),
    ("generate-name-invalid-utf8", lambda t: ["generate", "random", "--robots", "2", "--trajectories", "2", "--targets", "2",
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
def test_hostile_arguments(tmp_path, name, make, cli):
    inst = tmp_path / "inst.json"
    inst.write_text(_text(OK))
    sub = tmp_path / "work"
    sub.mkdir()
    argv = [a.replace("{inst}", str(inst)) for a in make(sub)]
    foreign = [a for a in argv if a.endswith("app.db")]
    before = Path(foreign[0]).read_bytes() if foreign else None
    code, _, err = cli(*argv)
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


# ------------------------------------------------------------------ issue 20: trust and limits
def _subprocess(argv: list[str], tmp: Path, env: dict | None = None) -> tuple[int, str, int]:
    """``mgc ARGV`` in a fresh process (in ``tmp``): (exit status, stderr, peak RSS in MiB)."""
    import subprocess
    import sys

    code = ("import resource, sys\n"
            "from mgc.cli import main\n"
            "status = main(sys.argv[1:])\n"
            "peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss // 1024\n"
            "print(f'PEAK {peak}', file=sys.stderr)\n"
            "sys.exit(status)\n")
    proc = subprocess.run([sys.executable, "-c", code, *argv], cwd=tmp, capture_output=True,
                          text=True, timeout=120, env={**os.environ, **(env or {})})
    lines = proc.stderr.strip().splitlines()
    peak = int(lines[-1].split()[1])
    return proc.returncode, "\n".join(lines[:-1]), peak


def _npy_header(shape: tuple, descr: str, body: bytes = b"") -> bytes:
    header = "{'descr': %r, 'fortran_order': False, 'shape': %r, }" % (descr, shape)
    header += " " * ((64 - (10 + len(header) + 1) % 64) % 64) + "\n"
    return b"\x93NUMPY\x01\x00" + len(header).to_bytes(2, "little") + header.encode() + body


def _npz(path: Path, **arrays) -> None:
    import numpy as np

    np.savez(path, **{k: np.asarray(v) for k, v in arrays.items()})


def _matrix_case(kind: str, tmp: Path) -> Path:
    import numpy as np

    if kind.endswith(".npy"):
        descr, shape = {"wide-string.npy": ("|S1000000000", (1000,)),
                        "wide-unicode.npy": ("<U100000000", (4, 4)),
                        "wide-void.npy": ("|V1000000000", (100,)),
                        "huge-float.npy": ("<f8", (100000, 100000, 1000)),
                        "small-header-big-claim.npy": ("<f8", (4000, 4000))}[kind]
        path = tmp / kind
        path.write_bytes(_npy_header(shape, descr, b"\0" * 64))
        return path
    path = tmp / kind
    eye = np.eye(3)
    if kind == "sparse-csr-1e9-rows.npz":
        _npz(path, format=b"csr", shape=[10**9, 3], data=eye[eye > 0], indices=[0, 1, 2],
             indptr=[0, 1, 2, 3])
    elif kind == "sparse-coo-1e9-squared.npz":
        _npz(path, format=b"coo", shape=[10**9, 10**9], data=[1.0, 1.0], row=[0, 1], col=[0, 1])
    elif kind == "sparse-coo-1e9-targets.npz":
        _npz(path, format=b"coo", shape=[3, 10**9], data=[1.0, 1.0], row=[0, 1], col=[0, 1])
    elif kind == "20000-members.npz":
        np.savez(path, **{f"array_number_{i:05d}": np.zeros(1) for i in range(20000)})
    return path


MATRICES = ["wide-string.npy", "wide-unicode.npy", "wide-void.npy", "huge-float.npy",
            "small-header-big-claim.npy", "sparse-csr-1e9-rows.npz", "sparse-coo-1e9-squared.npz",
            "sparse-coo-1e9-targets.npz",
            pytest.param("20000-members.npz", marks=pytest.mark.slow)]  # 12 s to write


@pytest.mark.parametrize("kind", MATRICES)
def test_hostile_matrix_files_are_refused_within_the_memory_limit(tmp_path, kind):
    """Issue 20: wide string/void headers and sparse shapes of 1e9 rows bypassed the memory
    budget (exit 3, or 7.8 GB for 30 s); an .npz with 20,000 members gave a 149 KB line."""
    path = _matrix_case(kind, tmp_path)
    code, err, peak = _subprocess(["import", "matrix", str(path), "-o", str(tmp_path / "o.json")],
                                  tmp_path)
    _assert_clean(code, err)
    assert str(path) in err and len(err) <= 1100, err
    assert peak < 1024, f"{kind}: {peak} MiB before refusing"


@pytest.mark.parametrize("value", ["100000000000000000000000000000", "-5", "0", "lots", "1e400",
                                   "nan", "1e9"])
def test_hostile_memory_budget_setting(tmp_path, monkeypatch, value, cli):
    """Issue 20: MGC_MAX_BYTES=10^29 crashed every command (exit 3)."""
    inst = tmp_path / "i.json"
    inst.write_text(_text(OK))
    monkeypatch.setenv("MGC_MAX_BYTES", value)
    for argv in (["solve", str(inst)], ["compare", str(inst), "-m", "greedy", "-j", "0",
                                        "--store", "none", "--no-progress"]):
        code, _, err = cli(*argv)
        _assert_clean(code, err, expect_error=value != "1e9")
        if value != "1e9":
            assert "MGC_MAX_BYTES" in err


def _result_file(tmp: Path, capsys, method: str = "greedy", **edit) -> tuple[str, str]:
    inst = tmp / "i.json"
    inst.write_text(_text(OK))
    out = tmp / f"{method}.json"
    assert main(["solve", str(inst), "-m", method, "-o", str(out)]) == 0
    capsys.readouterr()
    doc = json.loads(out.read_text())
    doc.update(edit)
    out.write_text(json.dumps(doc))
    return str(out), str(inst)


@pytest.mark.parametrize("edit", [
    {"assignment": [10**30, 0]}, {"assignment": [-(2**70), 0]}, {"assignment": [2**63, 0]},
    {"assignment": [1e300, 0]}, {"assignment": [0.5, 0]}, {"gap": 0.0}, {"gap": "0"},
    {"gap": None}, {"gap": -1.0}, {"upper_bound": 1e308, "gap": 0.0},
])
def test_hostile_result_edits_fail_verification(tmp_path, capsys, edit, cli):
    """Issue 20: an assignment index of 10^30 crashed verify; a greedy result whose gap was
    edited to 0 verified."""
    result, inst = _result_file(tmp_path, capsys, **edit)
    code, out, err = cli(*["verify", result, inst])
    _assert_clean(code, err, expect_error=False)
    assert code in (1, 2) and not out.rstrip().splitlines()[-1:][0:1] == ["verified"] \
        and "\nverified:" not in out, out


def test_an_unedited_result_still_verifies(tmp_path, capsys, cli):
    result, inst = _result_file(tmp_path, capsys)
    code, out, err = cli(*["verify", result, inst])
    assert code == 0 and out.rstrip().splitlines()[-1].startswith("verified: "), out + err


SCALES = [5e-324, 1e-320, 1e-310, 1e-300, 2.5e-293, 1e-200, 1.0, 1e200, 1e290]


@pytest.mark.parametrize("scale", SCALES)
def test_every_method_and_verify_across_the_double_range(tmp_path, scale, cli):
    """Issue 20: an instance whose total weight is below about 1e-293 (one quality 1e-310)
    crashed every solver with OverflowError (exit 3). Every method solves it, with the same
    statuses as at scale 1, and its result verifies."""
    import numpy as np

    from mgc.solvers import methods

    rng = np.random.default_rng(3)
    q = (rng.random((3, 3, 5)) < 0.6) * rng.integers(1, 9, (3, 3, 5)) * scale
    path = tmp_path / "scaled.json"
    mgc.save(mgc.Instance.from_dense(q), path)
    for method in methods():
        out = tmp_path / f"{method}.json"
        code, _, err = cli(*["solve", str(path), "-m", method, "-o", str(out)])
        assert code == 0 and not err, f"{method} at {scale}: {err}"
        code, text, err = cli(*["verify", str(out), str(path), "--no-resolve"])
        assert code == 0, f"{method} at {scale}: {text}{err}"
        status = json.loads(out.read_text())["status"]
        assert status in ("optimal", "approximate", "relaxation"), (method, scale, status)


@pytest.mark.parametrize("rows", ["x,y\n0,0\n1e300,0\n", "x,y,z\n0,0,1e300\n", "x,y\n1e308,-1e308\n",
                                  "x,y\n0,0\n2e150,0\n"])
def test_hostile_positions_are_one_line(tmp_path, rows, cli):
    """Issue 20: positions of 1e300 crashed import's KD-tree (exit 3)."""
    (tmp_path / "r.csv").write_text(rows)
    (tmp_path / "t.csv").write_text("x,y\n1,1\n0,1\n")
    code, _, err = cli(*["import", "positions", "--robot-positions", str(tmp_path / "r.csv"), "--target-positions",
                         str(tmp_path / "t.csv"), "--trajectories", "3", "-o", str(tmp_path / "o.json")])
    _assert_clean(code, err)
    assert "coordinate" in err and "r.csv: line" in err


def test_an_overflow_warning_is_one_line(tmp_path, cli):
    """Issue 20: multi-line RuntimeWarnings (z = 1e300)."""
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("always")
        code, _, err = cli(*["generate", "geometric", "--robots", "2", "--trajectories", "3", "--targets", "4",
                             "--altitude", "1e300", "--seed", "1", "-o", str(tmp_path / "g.json")])
    assert code == 0 and len(err.strip().splitlines()) <= 1, err
    assert all("warning:" in line and "RuntimeWarning" in line for line in err.strip().splitlines())


LIMITS = [
    ("dpi-20000", lambda t: ["compare", "{inst}", "-m", "greedy", "-j", "0", "--store", "none",
                             "--plot", str(t / "p.png"), "--dpi", "20000"], "dpi"),
    ("dpi-5", lambda t: ["compare", "{inst}", "-m", "greedy", "-j", "0", "--store", "none",
                         "--plot", str(t / "p.png"), "--dpi", "5"], "dpi"),
    ("dpi-1e308", lambda t: ["sensing-map", "--grid", "3", "-o", str(t / "m.png"),
                             "--dpi", "1e308"], "dpi"),
    ("theorem1-dpi-20000", lambda t: ["theorem1", "--alpha", "0.5", "--beta", "1", "--plot",
                                      str(t / "t.png"), "--dpi", "20000"], "dpi"),
    ("search-100x100x100", lambda t: ["search", "--sizes", "100x100x100"], "--force"),
    ("search-zero-robots", lambda t: ["search", "--sizes", "0x2x2"], ">= 1"),
    ("worst-50x50x50", lambda t: ["worst", "--sizes", "50x50x50"], "--force"),
    ("generate-1e8-trajectories", lambda t: ["generate", "random", "--robots", "1", "--trajectories", "100000000",
                                             "--targets", "1", "-o", str(t / "g.json")], "--force"),
    ("generate-1e10-trajectories", lambda t: ["generate", "random", "--robots", "100000", "--trajectories",
                                              "100000", "--targets", "1", "-o", str(t / "g.json")],
     "--force"),
    ("verify-enumerate-1e9", lambda t: ["verify", "{result}", "{inst}", "--enumerate",
                                        "1000000000"], "--enumerate"),
    ("compare-max-files", lambda t: ["compare", str(t), "-m", "greedy", "--store", "none",
                                     "--max-files", "2"], "--max-files"),
    ("compare-max-files-zero", lambda t: ["compare", "{inst}", "--store", "none",
                                          "--max-files", "0"], "--max-files"),
]


@pytest.mark.parametrize("name, make, word", LIMITS, ids=[c[0] for c in LIMITS])
def test_hostile_sizes_are_refused_before_work(tmp_path, capsys, name, make, word, cli):
    """Issue 20: sizes and costs checked before any work, one line naming the parameter."""
    inst = tmp_path / "inst.json"
    inst.write_text(_text(OK))
    for i in range(3):
        (tmp_path / f"more{i}.json").write_text(_text(OK))
    result = tmp_path / "r.json"
    assert main(["solve", str(inst), "-o", str(result)]) == 0
    capsys.readouterr()
    argv = [a.replace("{inst}", str(inst)).replace("{result}", str(result)) for a in make(tmp_path)]
    code, _, err = cli(*argv)
    _assert_clean(code, err)
    assert code == 2 and word in err, err
    assert not (tmp_path / "p.png").exists() and not (tmp_path / "g.json").exists()


def test_compare_does_not_walk_into_environments_or_hidden_folders(tmp_path, cli):
    """Issue 20: folders were expanded into everything (.venv/, .git/, site-packages)."""
    (tmp_path / "mine.json").write_text(_text(OK))
    for folder in (".venv/lib/python3.11/site-packages/pkg", ".git/objects", "node_modules/x",
                   "env/lib/site-packages", "other-venv", ".hidden"):
        (tmp_path / folder).mkdir(parents=True, exist_ok=True)
        (tmp_path / folder / "data.json").write_text("[1, 2]")
    (tmp_path / "other-venv" / "pyvenv.cfg").write_text("home = /usr\n")
    code, out, err = cli(*["compare", str(tmp_path), "-m", "greedy", "-j", "0", "--store", "none",
                           "--json", "--no-progress"])
    assert code == 0, err
    assert [r["file"] for r in json.loads(out)["rows"]] == [str(tmp_path / "mine.json")]


def test_a_contradicted_solutions_file_is_one_line_naming_the_entry(tmp_path, cli):
    inst = tmp_path / "i.json"
    inst.write_text(_text(OK))
    h = mgc.load(inst).content_hash
    sols = tmp_path / "solutions.json"
    sols.write_text(json.dumps({"instances": [{"content_hash": h, "optimum": {"value": 100,
                                                                              "tag": "opt"}}]}))
    code, _, err = cli(*["compare", str(inst), "-m", "greedy,ilp", "-j", "0", "--store",
                         str(tmp_path / "s.sqlite"), "--solutions", str(sols), "--no-progress"])
    _assert_clean(code, err)
    assert code == 2 and "solutions.json: instances[0]" in err and "claims the optimum 100" in err


def test_csv_cells_that_a_spreadsheet_would_run_are_escaped(tmp_path, cli):
    """Issue 20: names starting with = + - @ were written raw into CSV output."""
    import csv
    import io

    doc = json.loads(_text(OK))
    doc["name"] = '=HYPERLINK("http://x","y")'
    inst = tmp_path / "@evil.json"
    inst.write_text(json.dumps(doc))
    table = tmp_path / "t.csv"
    code, out, err = cli(*["compare", str(inst), "-m", "greedy", "-j", "0", "--store", "none",
                           "--csv", "--table", str(table), "--no-progress"])
    assert code == 0, err
    for text in (out, table.read_text()):
        rows = list(csv.DictReader(io.StringIO(text)))
        assert rows[0]["instance"] == "'" + doc["name"]
        for row in rows:
            assert not any(v.startswith(("=", "+", "@")) for v in row.values()), row


def test_a_full_disk_keeps_the_old_file_and_is_one_line(tmp_path):
    """Issue 20: a full disk (EFBIG) gave exit 3; the old file and no temporary are left."""
    import subprocess
    import sys

    out = tmp_path / "out.json"
    out.write_text("OLD")
    code = ("import resource, sys\n"
            "resource.setrlimit(resource.RLIMIT_FSIZE, (4096, resource.RLIM_INFINITY))\n"
            "from mgc.cli import main\n"
            "sys.exit(main(['generate', 'random', '--robots', '20', '--trajectories', '20', '--targets', '200',"
            " '--seed', '1', '-o', sys.argv[1]]))\n")
    proc = subprocess.run([sys.executable, "-c", code, str(out)], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert "File too large" in proc.stderr and "kept" in proc.stderr
    assert out.read_text() == "OLD" and sorted(p.name for p in tmp_path.iterdir()) == ["out.json"]


def test_a_full_store_is_one_line_and_keeps_its_rows(tmp_path):
    import subprocess
    import sys

    for i in range(3):
        mgc.save(mgc.Instance.from_dense([[[float(i + 1), 0.0, 1.0] * 40] * 6] * 5), tmp_path / f"i{i}.json")
    store = tmp_path / "s.sqlite"
    assert main(["compare", str(tmp_path / "i0.json"), "-m", "greedy", "-j", "0", "--store",
                 str(store), "--no-progress"]) == 0
    limit = store.stat().st_size + 2000
    code = ("import resource, sys\n"
            f"resource.setrlimit(resource.RLIMIT_FSIZE, ({limit}, resource.RLIM_INFINITY))\n"
            "from mgc.cli import main\n"
            "sys.exit(main(sys.argv[1:]))\n")
    argv = ["compare", *(str(tmp_path / f"i{i}.json") for i in range(3)), "-m",
            "greedy,lazy-greedy,lp", "-j", "0", "--store", str(store), "--no-progress"]
    proc = subprocess.run([sys.executable, "-c", code, *argv], capture_output=True, text=True,
                          timeout=120)
    assert proc.returncode == 2 and len(proc.stderr.strip().splitlines()) == 1, proc.stderr
    assert "s.sqlite" in proc.stderr
    with mgc.studies.Store(store) as st:
        assert len(st) >= 1 and st.integrity_check() == "ok"
