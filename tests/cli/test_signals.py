"""Ctrl-C and SIGTERM stop every command promptly with one line; nothing is left running,
also when the parent is killed with SIGKILL (issue 11). The timing bounds here are generous
hang detectors; the measured latencies are in benchmarks/results/reliability.md."""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import sys
import time

import pytest

import mgc

psutil = pytest.importorskip("psutil")


@pytest.fixture(scope="module")
def hard(tmp_path_factory):
    """An ILP that HiGHS does not finish within a minute on this machine."""
    from mgc.generators.registry import generate

    path = tmp_path_factory.mktemp("hard") / "hard.json"
    mgc.save(generate("random", seed=3, k=40, m=30, n=300, density=0.2), path)
    return str(path)


def _default_sigint() -> None:
    """Give the child Ctrl-C's default disposition: a suite started as a background job
    (``nohup .ci/run &``) has SIGINT ignored, every child inherits that, and Python then
    installs no KeyboardInterrupt handler -- as it should for a background job."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start(args, **kw):
    return subprocess.Popen([sys.executable, "-m", "mgc", *args], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, stdin=subprocess.DEVNULL, text=True,
                            preexec_fn=_default_sigint, **kw)


def _wait_for_claims(store, seconds=120.0):
    """Until the store records a job being computed (read-only: polling must not create it)."""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        try:
            with sqlite3.connect(f"file:{store}?mode=ro", uri=True, timeout=1) as db:
                if db.execute("SELECT count(*) FROM claims").fetchone()[0]:
                    return
        except sqlite3.Error:
            pass
        time.sleep(0.2)
    raise AssertionError(f"no job started within {seconds} s")


def _stop(proc, sig, after):
    time.sleep(after)
    children = psutil.Process(proc.pid).children(recursive=True)
    t0 = time.monotonic()
    proc.send_signal(sig)
    out, err = proc.communicate(timeout=60)
    latency = time.monotonic() - t0
    deadline = time.monotonic() + 10
    alive = children
    while alive and time.monotonic() < deadline:
        alive = [c for c in alive if c.is_running() and c.status() != psutil.STATUS_ZOMBIE]
        time.sleep(0.1)
    return proc.returncode, err, latency, alive


@pytest.mark.slow
@pytest.mark.parametrize("sig, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_a_running_highs_solve_stops_at_once(hard, sig, code):
    proc = _start(["solve", hard, "-m", "ilp", "--time-limit", "120"])
    rc, err, latency, _ = _stop(proc, sig, 5.0)
    assert rc == code and latency < 10, (rc, latency, err)
    assert err.strip().splitlines() == [f"mgc solve: {'interrupted' if code == 130 else 'stopped by SIGTERM'}"]


def _racers(proc) -> list:
    """The racer's server and its solving child among ``proc``'s descendants."""
    out = []
    for p in psutil.Process(proc.pid).children(recursive=True):
        try:
            if "mgc.solvers._racer" in " ".join(p.cmdline()):
                out.append(p)
        except psutil.NoSuchProcess:
            pass
    return out


@pytest.mark.slow
@pytest.mark.parametrize("when", ["server starting", "server stalled", "racer solving"])
def test_ctrl_c_during_a_race_ends_it_and_leaves_nothing_running(hard, when):
    """``mgc solve -m ilp`` races plain HiGHS in a child of a server process: Ctrl-C ends
    the command at once with its one line and exit status 130, the command's standard error
    closes with it (the server holds none of it open), and the server and its child end
    (issue 21: under load this solve once did not stop within 60 s). "server stalled" is a
    server that gets no processor (SIGSTOP) until the command has ended."""
    proc = _start(["solve", hard, "-m", "ilp", "--time-limit", "120"])
    deadline = time.monotonic() + 60
    want = 2 if when == "racer solving" else 1  # the server and its child; the server
    while time.monotonic() < deadline and len(_racers(proc)) < want:
        time.sleep(0.02)
    racers = _racers(proc)
    assert len(racers) >= want, f"no race seen in 60 s: {racers}"
    if when == "server stalled":
        racers[0].suspend()
    if when == "racer solving":
        time.sleep(1.0)  # HiGHS under way in the child
    t0 = time.monotonic()
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=30)  # both pipes closed: nothing else holds them
    latency = time.monotonic() - t0
    assert proc.returncode == 130 and latency < 10, (proc.returncode, latency, err)
    assert err.strip().splitlines() == ["mgc solve: interrupted"]
    if when == "server stalled":
        racers[0].resume()  # it finds its standard input closed and ends
    end = time.monotonic() + 10
    alive = racers
    while alive and time.monotonic() < end:
        alive = [p for p in alive if p.is_running() and p.status() != psutil.STATUS_ZOMBIE]
        time.sleep(0.05)
    assert not alive, f"left running: {[p.pid for p in alive]}"


@pytest.mark.slow
@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM, signal.SIGKILL])
def test_compare_on_local_workers_stops_and_leaves_nothing_running(hard, tmp_path, sig):
    store = tmp_path / "s.sqlite"
    proc = _start(["compare", hard, hard.replace("hard.json", "hard.json"), "-m", "ilp,greedy",
                   "--workers", "2", "--store", str(store), "--no-progress", "--time-limit", "120"],
                  start_new_session=True)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and len(psutil.Process(proc.pid).children(recursive=True)) < 3:
        time.sleep(0.2)
    time.sleep(2.0)  # HiGHS is now running in the workers
    rc, err, latency, alive = _stop(proc, sig, 0)
    assert not alive, f"left running: {[p.pid for p in alive]}"
    assert latency < 10
    if sig == signal.SIGKILL:
        assert rc == -signal.SIGKILL
        return
    lines = err.strip().splitlines()
    assert rc == 128 + sig and len(lines) == 1, err
    assert "in the store" in lines[0] and "run the same command again to resume" in lines[0]


@pytest.mark.slow
def test_search_on_workers_stops_promptly_and_keeps_its_results(tmp_path):
    store = tmp_path / "s.sqlite"
    proc = _start(["search", "--sizes", "2x2x2,2x2x3,3x3x6,3x3x7", "--solves", "100000", "--workers", "2",
                   "--store", str(store), "--no-progress"], start_new_session=True)
    _wait_for_claims(store)  # searches are running (after 6 s at load 14, none had started)
    rc, err, latency, alive = _stop(proc, signal.SIGINT, 1.0)
    assert rc == 130 and latency < 10 and not alive, (rc, latency, err)
    assert len(err.strip().splitlines()) == 1 and "in the store" in err
    assert os.path.exists(store)
