"""Keeping a time limit when a backend cannot: run it aside and stop waiting at the limit.

HiGHS checks its ``time_limit`` between iterations, and one iteration can outlast a short
limit: on the 6-robot ``lp-gap`` instance (280,000 columns) interior point spends about 1 s
before its first iteration and the dual simplex about as long in its set-up, so a 0.1 s limit
used to end 1-2 s late; Clarabel (through cvxpy) checks its limit only once its set-up is
done, 40 s on the same LP. So mgc

* runs HiGHS in a thread (its ``run`` releases the GIL) and waits for it until the limit plus
  :data:`GRACE`, then tells it to stop (interrupt callbacks); if it has not stopped
  :data:`GRACE` later it returns without the backend's answer (the caller reports the time
  limit) and lets the thread end at HiGHS's next check
  (:func:`mgc.solvers.highs.run_interruptible`; the process waits for such a thread when it
  exits, :func:`abandon` records it);
* runs cvxpy in a worker process (``python -m mgc.solvers._worker``, started once, with
  cvxpy imported) and kills it at the limit plus :data:`GRACE` (:func:`run_in_child`); the
  next call starts a new one. A process is used, not a thread, because cvxpy's compilation
  holds the GIL and Clarabel's set-up cannot be interrupted.

Without a time limit HiGHS runs in the calling thread (its interrupt callbacks answer Ctrl-C),
and cvxpy runs in the worker process too when called from the main thread (the one Ctrl-C and
SIGTERM reach): Clarabel does not return to Python until it is done (255 s on a 100-robot,
3,000-target LP), so only a process that can be killed stops within the 2 s that an interrupt
must take; the worker is killed when the interruption arrives. Other threads run cvxpy in place
(:func:`use_child`).
"""

from __future__ import annotations

import os
import threading
import time
from collections.abc import Callable
from typing import Any

from mgc.errors import SolverError
from mgc.solvers._messages import read_message, write_message

__all__ = ["GRACE", "abandon", "abandoned_threads", "run_in_child", "prepare_child", "use_child",
           "Deadline"]

#: Seconds past a backend's time limit that mgc waits for its answer before giving up on it.
GRACE = 0.05

_ABANDONED: list[threading.Thread] = []


class Deadline:
    """A point in time (``time.monotonic``) a computation must end by; None: no limit."""

    __slots__ = ("at",)

    def __init__(self, seconds: float | None, *, start: float | None = None) -> None:
        now = time.monotonic() if start is None else start
        self.at = None if seconds is None else now + float(seconds)

    def left(self) -> float | None:
        """Seconds left (may be <= 0), or None without a limit."""
        return None if self.at is None else self.at - time.monotonic()

    def expired(self, margin: float = 0.0) -> bool:
        left = self.left()
        return left is not None and left <= margin


def abandoned_threads() -> int:
    """How many backend threads mgc stopped waiting for are still running."""
    _ABANDONED[:] = [t for t in _ABANDONED if t.is_alive()]
    return len(_ABANDONED)


def abandon(thread: threading.Thread) -> None:
    """Record a backend thread the caller stopped waiting for (see :func:`abandoned_threads`)."""
    _ABANDONED.append(thread)


# ---------------------------------------------------------------------------- processes
class _Worker:
    """One ``python -m mgc.solvers._worker`` process (or another such ``module``: the
    racer's server of :mod:`mgc.solvers.portfolio`), started once and reused. ``quiet``:
    its standard error goes to /dev/null, not to ours (so that ours closes when this
    process ends, whatever the worker is doing then)."""

    def __init__(self, module: str = "mgc.solvers._worker", *, new_session: bool = False,
                 quiet: bool = False) -> None:
        import subprocess
        import sys
        from pathlib import Path

        root = str(Path(__file__).resolve().parents[2])  # the folder holding the mgc package
        env = dict(os.environ)
        env["PYTHONPATH"] = os.pathsep.join(p for p in (root, env.get("PYTHONPATH")) if p)
        self.process = subprocess.Popen(
            [sys.executable, "-m", module], stdin=subprocess.PIPE,
            stdout=subprocess.PIPE, stderr=subprocess.DEVNULL if quiet else None, env=env,
            close_fds=True, start_new_session=new_session)

        self.ready = False

    def wait_ready(self, seconds: float | None) -> bool:
        """Wait up to ``seconds`` (None: until it comes or the worker ends) for the worker's
        ready message (True when it came)."""
        import select

        if not self.ready:
            stdout = self.process.stdout
            assert stdout is not None
            ready, _, _ = select.select([stdout], [], [], None if seconds is None else max(0.0, seconds))
            if ready and read_message(stdout) is not None:
                self.ready = True
        return self.ready

    def alive(self) -> bool:
        return self.process.poll() is None

    def kill(self) -> None:
        if self.alive():
            self.process.kill()
        self.process.wait()
        for stream in (self.process.stdin, self.process.stdout):
            if stream is not None:
                stream.close()


_WORKER: _Worker | None = None
_WORKER_LOCK = threading.Lock()


def _worker() -> _Worker:
    global _WORKER
    if _WORKER is None or not _WORKER.alive():
        import atexit

        if _WORKER is None:
            atexit.register(_stop_worker)
        else:
            _WORKER.kill()  # it ended by itself: reap it and close its pipes
        _WORKER = _Worker()
    return _WORKER


def _stop_worker() -> None:
    global _WORKER
    if _WORKER is not None:
        _WORKER.kill()
        _WORKER = None


def _restart_worker() -> None:
    global _WORKER
    _stop_worker()
    _WORKER = _Worker()


def use_child(time_limit: float | None) -> bool:
    """Whether a cvxpy solve runs in the worker process: with a time limit, or when called
    from the main thread (so that Ctrl-C and SIGTERM can stop it); see the module docstring."""
    return time_limit is not None or threading.current_thread() is threading.main_thread()


def prepare_child() -> None:
    """Start the worker process (which imports cvxpy) now, so that a time-limited solve does
    not spend its limit on that (called before the clock of a solve starts)."""
    with _WORKER_LOCK:
        _worker().wait_ready(120.0)


def run_in_child(function: Callable[..., Any], args: tuple, kwargs: dict[str, Any],
                 seconds: float | None) -> tuple[bool, Any]:
    """``(True, function(*args, **kwargs))`` computed in the worker process, or ``(False,
    None)`` when it has not answered ``seconds + GRACE`` seconds from now (the worker is then
    killed; the next call starts a new one); ``seconds=None`` waits for the answer. An
    exception raised there is raised here; an interruption here (Ctrl-C, SIGTERM) kills the
    worker and goes on.

    ``function`` must be a module-level function (it is named, not pickled, in the request).
    """
    import select

    end = None if seconds is None else time.monotonic() + max(0.0, seconds) + GRACE

    def left() -> float | None:
        return None if end is None else max(0.0, end - time.monotonic())

    with _WORKER_LOCK:
        try:
            worker = _worker()
            if not worker.wait_ready(left()):
                if not worker.alive():
                    code = worker.process.poll()
                    _stop_worker()
                    raise SolverError(f"the backend worker process did not start (exit code {code})")
                return False, None  # still importing: the next call finds it ready
            stdin, stdout = worker.process.stdin, worker.process.stdout
            assert stdin is not None and stdout is not None
            failed: list[BaseException] = []

            def send() -> None:  # a large request blocks until the worker reads it
                try:
                    write_message(stdin, (function.__module__, function.__name__, args, kwargs))
                except (BrokenPipeError, OSError, ValueError) as exc:
                    failed.append(exc)

            writer = threading.Thread(target=send, name="mgc-worker-request", daemon=True)
            writer.start()
            ready, _, _ = select.select([stdout], [], [], left())
            if not ready:
                _restart_worker()  # the next call finds a fresh worker (already importing)
                writer.join()
                return False, None
            answer = read_message(stdout)
            writer.join()
        except KeyboardInterrupt:
            _stop_worker()  # the solve is abandoned with its process
            raise
        if answer is None:
            code = worker.process.poll()
            _stop_worker()
            raise SolverError(f"the backend worker process ended without an answer "
                              f"(exit code {code}{'; ' + str(failed[0]) if failed else ''})")
    kind, value = answer  # type: ignore[misc]
    if kind == "error":
        raise value
    return True, value
