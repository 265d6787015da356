"""mgc.files: regular files only, capped reads, and atomic writes that keep modes, refuse special
files and never leave a temporary file behind (failure, SIGTERM, or a killed writer)."""

from __future__ import annotations

import errno
import gzip
import os
import signal
import stat
import subprocess
import sys
import time

import pytest

from mgc import files
from mgc.errors import FormatError, InvalidArgumentError
from mgc.files import MAX_CONFIG_BYTES, load_npy, open_atomic, read_config


def test_reads_only_regular_files_without_blocking(tmp_path):
    os.mkfifo(tmp_path / "fifo")
    for path in (tmp_path / "fifo", "/dev/urandom", tmp_path):
        with pytest.raises(InvalidArgumentError, match="mgc reads only regular files"):
            files.read_text(path)
    with pytest.raises(FileNotFoundError):
        files.read_text(tmp_path / "missing")
    with pytest.raises(InvalidArgumentError, match="not empty"):
        files.read_text("")


def test_read_caps(tmp_path, monkeypatch):
    plain = tmp_path / "big.json"
    plain.write_text("x" * 1000)
    with pytest.raises(FormatError, match="more than"):
        files.read_text(plain, max_bytes=999)
    assert len(files.read_text(plain, max_bytes=1000)) == 1000
    monkeypatch.setattr(files, "GZIP_MIN_ALLOWANCE", 10_000)
    bomb = tmp_path / "bomb.json.gz"
    bomb.write_bytes(gzip.compress(b" " * 2_000_000))
    with pytest.raises(FormatError, match="decompression bomb"):
        files.read_text(bomb)
    fine = tmp_path / "fine.json.gz"
    fine.write_bytes(gzip.compress(b'{"a": 1}' * 100))
    assert files.read_text(fine) == '{"a": 1}' * 100


def test_depth_and_text_checks():
    files.check_depth({"a": [[1], {"b": "c"}]})
    with pytest.raises(FormatError, match="nested more than"):
        files.check_depth(eval("[" * 150 + "]" * 150))  # noqa: S307 - a literal
    with pytest.raises(FormatError, match="lone surrogate"):
        files.check_depth({"a": ["ok", "\ud800"]})
    with pytest.raises(FormatError, match="lone surrogate"):
        files.check_depth({"\udc80": 1})


def test_write_keeps_the_mode_and_the_symlink(tmp_path):
    target = tmp_path / "r.json"
    target.write_text("old")
    os.chmod(target, 0o600)
    files.write_bytes_atomic(target, b"new")
    assert target.read_bytes() == b"new" and stat.S_IMODE(os.stat(target).st_mode) == 0o600
    link = tmp_path / "link.json"
    link.symlink_to(target)
    files.write_bytes_atomic(link, b"via link")
    assert link.is_symlink() and target.read_bytes() == b"via link"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["link.json", "r.json"]


@pytest.mark.parametrize("bad", ["", "  ", "dir/", "fifo", "/dev/null", "missing/x.json"])
def test_write_refuses_special_targets(tmp_path, bad):
    os.mkfifo(tmp_path / "fifo")
    (tmp_path / "dir").mkdir()
    path = bad if bad in ("", "  ", "/dev/null") else str(tmp_path / bad)
    before = os.lstat(path) if path.strip() and os.path.lexists(path) else None
    with pytest.raises(InvalidArgumentError):
        files.write_bytes_atomic(path, b"x")
    if before is not None:
        assert os.lstat(path).st_ino == before.st_ino
        assert stat.S_IFMT(os.lstat(path).st_mode) == stat.S_IFMT(before.st_mode)


def test_a_failed_write_names_the_target_and_leaves_no_temporary(tmp_path, monkeypatch):
    def full(fd):
        raise OSError(errno.ENOSPC, "No space left on device")

    monkeypatch.setattr(files.os, "fsync", full)
    target = tmp_path / "out.json"
    with pytest.raises(InvalidArgumentError) as info:
        files.write_bytes_atomic(target, b"x" * 1000)
    assert str(target) in str(info.value) and ".tmp" not in str(info.value)
    assert "No space left" in str(info.value)
    assert list(tmp_path.iterdir()) == [] and not files._PENDING


def test_sigterm_during_a_write_removes_the_temporary_file(tmp_path):
    """The CLI turns SIGTERM into an exception; the write unwinds and removes its .tmp."""
    code = f"""
import os, sys, time
from mgc import files
from mgc.cli import _install_signal_handlers
_install_signal_handlers()
os.fsync = lambda fd: (print("writing", flush=True), time.sleep(60))
try:
    files.write_bytes_atomic({str(tmp_path / 'big.json')!r}, b"x" * 10_000_000)
except KeyboardInterrupt:
    sys.exit(143)
"""
    proc = subprocess.Popen([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True)
    assert proc.stdout.readline().strip() == "writing"
    assert [p.name for p in tmp_path.iterdir() if p.name.endswith(".tmp")]
    proc.send_signal(signal.SIGTERM)
    assert proc.wait(timeout=30) == 143
    proc.stdout.close()
    assert list(tmp_path.iterdir()) == []


def test_stale_temporary_files_of_dead_writers_are_swept(tmp_path):
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True).stdout.strip()
    host = files._HOST
    stale = tmp_path / f".r.json.{host}-{dead}.abcdefgh.tmp"
    live = tmp_path / f".r.json.{host}-1.abcdefgh.tmp"  # pid 1 is alive
    other_host = tmp_path / f".r.json.elsewhere-{dead}.abcdefgh.tmp"
    unrelated = tmp_path / f".other.json.{host}-{dead}.abcdefgh.tmp"
    for p in (stale, live, other_host, unrelated):
        p.write_bytes(b"partial")
    time.sleep(0.01)
    files.write_bytes_atomic(tmp_path / "r.json", b"done")
    names = {p.name for p in tmp_path.iterdir()}
    assert stale.name not in names
    assert {live.name, other_host.name, unrelated.name, "r.json"} <= names


def test_silenced_sends_a_descriptor_to_devnull_and_restores_it(capfd):
    import os

    from mgc.files import silenced

    with silenced(1):
        os.write(1, b"banner from C code\n")
    os.write(1, b"after\n")
    assert capfd.readouterr().out == "after\n"


# ------------------------------------------------------------------ issue 20


def test_read_config_reads_toml_and_json(tmp_path):
    (tmp_path / "a.toml").write_text("trials = 2\n[grid]\nspeed = [0.5, 1.0]\n")
    (tmp_path / "a.json").write_text('{"trials": 2, "grid": {"speed": [0.5, 1.0]}}')
    assert read_config(tmp_path / "a.toml") == read_config(tmp_path / "a.json") == \
        {"trials": 2, "grid": {"speed": [0.5, 1.0]}}


def _deep_toml(depth: int) -> str:
    return "x = " + "[" * depth + "]" * depth + "\n"


@pytest.mark.parametrize("name, make, match", [
    ("fifo.toml", lambda p: os.mkfifo(p), "FIFO"),
    ("dir.toml", lambda p: p.mkdir(), "directory"),
    ("deep.toml", lambda p: p.write_text(_deep_toml(100_000)), "nested"),
    ("deep.json", lambda p: p.write_text('{"a": ' + "[" * 100_000 + "]" * 100_000 + "}"), "nested"),
    ("deep-but-parsed.toml", lambda p: p.write_text(_deep_toml(150)), "nested more than 100"),
    ("big.toml", lambda p: p.write_text("# " + "x" * MAX_CONFIG_BYTES + "\n"), "MiB"),
    ("list.json", lambda p: p.write_text("[1, 2]"), "must be a table"),
    ("bad.toml", lambda p: p.write_text("trials = = 2"), "not valid TOML"),
    ("bad.json", lambda p: p.write_text("{"), "not valid JSON"),
    ("empty.toml", lambda p: p.write_text(""), "empty"),
    ("latin1.toml", lambda p: p.write_bytes(b"name = '\xe9'\n"), "not UTF-8"),
    ("surrogate.json", lambda p: p.write_text('{"a": "\\ud800"}'), "lone surrogate"),
])
def test_read_config_refuses_hostile_files_in_one_line(tmp_path, name, make, match):
    """Issue 20: --config and sweep configs were read with Path.read_bytes(): a FIFO hung,
    /dev/zero exhausted memory, 100,000-deep nesting raised RecursionError."""
    path = tmp_path / name
    make(path)
    with pytest.raises((FormatError, InvalidArgumentError), match=match) as info:
        read_config(path)
    assert str(path) in str(info.value) and "\n" not in str(info.value)


@pytest.mark.parametrize("device", ["/dev/zero", "/dev/urandom", "/dev/null"])
def test_read_config_refuses_devices(device):
    if not os.path.exists(device):
        pytest.skip(f"no {device}")
    with pytest.raises(InvalidArgumentError, match="character device"):
        read_config(device)


def test_read_config_of_a_missing_file():
    with pytest.raises(FileNotFoundError):
        read_config("/nonexistent/sweep.toml")


def test_load_npy_checks_the_header_before_allocating():
    import io

    import numpy as np

    buf = io.BytesIO()
    np.save(buf, np.arange(6.0).reshape(2, 3))
    assert load_npy(buf.getvalue(), source="q.npy").tolist() == [[0, 1, 2], [3, 4, 5]]
    forged = buf.getvalue().replace(b"(2, 3)", b"(2000, 3)")
    with pytest.raises(FormatError, match=r"q.npy: .*the header declares 46.9 KiB of <f8 data"):
        load_npy(forged, source="q.npy")
    wide = buf.getvalue().replace(b"'<f8'", b"'|S9'").replace(b"(2, 3)", b"(9**9,)")
    with pytest.raises(FormatError, match="not a numpy .npy array"):
        load_npy(wide, source="q.npy")


def test_open_atomic_streams_and_keeps_the_old_file_on_any_failure(tmp_path):
    path = tmp_path / "trace.bin"
    path.write_bytes(b"OLD")
    with open_atomic(path) as fh:
        for i in range(3):
            fh.write(bytes([i]) * 10)
    assert path.read_bytes() == b"\0" * 10 + b"\1" * 10 + b"\2" * 10
    with pytest.raises(RuntimeError):
        with open_atomic(path) as fh:
            fh.write(b"partial")
            raise RuntimeError("the simulation failed")
    assert path.read_bytes()[:1] == b"\0" and [p.name for p in tmp_path.iterdir()] == ["trace.bin"]
    with pytest.raises(FileNotFoundError):  # the caller's own OSError passes through as it is
        with open_atomic(path) as fh:
            open(tmp_path / "missing")
    assert [p.name for p in tmp_path.iterdir()] == ["trace.bin"]


def test_open_atomic_writes_through_a_symlink(tmp_path):
    target = tmp_path / "real.bin"
    target.write_bytes(b"OLD")
    link = tmp_path / "link.bin"
    link.symlink_to(target)
    with open_atomic(link) as fh:
        fh.write(b"NEW")
    assert link.is_symlink() and target.read_bytes() == b"NEW"
    dangling = tmp_path / "dangling.bin"
    dangling.symlink_to(tmp_path / "created.bin")
    with open_atomic(dangling) as fh:
        fh.write(b"X")
    assert dangling.is_symlink() and (tmp_path / "created.bin").read_bytes() == b"X"


def test_a_write_that_fails_names_the_output_and_keeps_the_old_file(tmp_path):
    path = tmp_path / "out.bin"
    path.write_bytes(b"OLD")
    with pytest.raises(InvalidArgumentError, match="out.bin: cannot write it .*kept.*No space"):
        with open_atomic(path) as fh:
            fh._fh.close()  # noqa: SLF001 - make the next write fail as a full disk would
            fh._fh = _Failing()  # noqa: SLF001
            fh.write(b"data")
    assert path.read_bytes() == b"OLD" and [p.name for p in tmp_path.iterdir()] == ["out.bin"]


class _Failing:
    def write(self, data):
        raise OSError(28, "No space left on device")

    def flush(self):
        pass

    def close(self):
        pass

    def fileno(self):
        return -1

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        return False
