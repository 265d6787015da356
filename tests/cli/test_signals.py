"""Ctrl-C and SIGTERM stop every command promptly with one line; nothing is left running,
also when the parent is killed with SIGKILL (issue 11). The timing bounds here are generous
hang detectors; the measured latencies are in benchmarks/results/reliability.md."""

from __future__ import annotations

import os
import signal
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
    time.sleep(6.0)
    rc, err, latency, alive = _stop(proc, signal.SIGINT, 0)
    assert rc == 130 and latency < 10 and not alive, (rc, latency, err)
    assert len(err.strip().splitlines()) == 1 and "in the store" in err
    assert os.path.exists(store)
