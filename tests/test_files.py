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
