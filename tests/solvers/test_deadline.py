"""The backend worker process of mgc.solvers._deadline: a cvxpy solve runs there when called
from the main thread, so that an interruption stops it at once (issue 11 item 3: Clarabel
does not return to Python before it is done, so Ctrl-C used to wait 255 s on a 100-robot
LP), and the worker goes with the interruption."""

from __future__ import annotations

import os
import signal
import threading
import time

import pytest

import mgc
from mgc.solvers import _deadline


def test_cvxpy_runs_in_the_worker_from_the_main_thread_only():
    assert _deadline.use_child(None) and _deadline.use_child(1.0)
    seen = []
    worker = threading.Thread(target=lambda: seen.extend([_deadline.use_child(None),
                                                          _deadline.use_child(1.0)]))
    worker.start()
    worker.join()
    assert seen == [False, True]


def test_the_worker_answers_without_a_limit():
    answered, value = _deadline.run_in_child(time.monotonic, (), {}, None)
    assert answered and isinstance(value, float)


@pytest.mark.slow
@pytest.mark.skipif(not hasattr(signal, "pthread_kill"), reason="needs POSIX signals")
def test_an_interruption_kills_the_worker_at_once():
    signal.signal(signal.SIGINT, signal.default_int_handler)  # Ctrl-C raises KeyboardInterrupt
    _deadline.prepare_child()
    pid = _deadline._WORKER.process.pid
    timer = threading.Timer(0.5, lambda: signal.pthread_kill(threading.main_thread().ident,
                                                            signal.SIGINT))
    t0 = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        _deadline.run_in_child(time.sleep, (60.0,), {}, None)  # a solve that would take 60 s
    assert time.monotonic() - t0 < 5.0
    assert _deadline._WORKER is None
    with pytest.raises(ProcessLookupError):
        os.kill(pid, 0)  # gone, not orphaned
    # the next solve starts a fresh worker and gets its answer
    inst = mgc.Instance.from_covers([[{0: 1.0}, {1: 2.0}], [{0: 3.0}]], n_targets=2)
    assert mgc.solve(inst, method="lp-cvxpy").bound == pytest.approx(5.0)


@pytest.mark.slow
def test_a_worker_that_ended_by_itself_is_replaced_without_leaking_its_pipes(resource_warnings):
    """Issue 21: a ResourceWarning about an unclosed pipe surfaced in an unrelated test
    under -n 2; a worker found dead was dropped without being reaped or its pipes closed."""
    _deadline.prepare_child()
    old = _deadline._WORKER.process
    old.kill()
    old.wait()

    def again():
        answered, value = _deadline.run_in_child(time.monotonic, (), {}, None)
        assert answered and isinstance(value, float)

    assert resource_warnings(again) == []
    assert _deadline._WORKER.process is not old
    assert old.stdin.closed and old.stdout.closed
