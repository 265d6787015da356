"""The racer's server process: ``python -m mgc.solvers._racer`` (see :mod:`mgc.solvers.portfolio`).

It imports numpy, scipy and highspy once, says ``("ready", pid)``, then serves requests on
its standard input until it closes, one at a time:

``("solve", instance, time_limit, options, nice)``
    forks a child (this process is single-threaded, so the fork is safe) that lowers its
    priority by ``nice`` (:func:`mgc.solvers.portfolio.racer_nice`), builds the plain
    assignment model of ``instance``,
    solves it with HiGHS and writes its answer to a pipe; the server relays it whole as
    ``("answer", {...})``;
``("stop",)``
    kills the child of the solve under way (SIGKILL: HiGHS need not reach an interrupt
    check) and answers ``("stopped",)`` at once; the killed child is reaped afterwards
    (:data:`REAP_POLL`), so the answer -- which the caller waits for -- does not wait for a
    low-priority process on a busy machine to be scheduled and exit. Ignored when no solve
    is under way (its answer was relayed already), so every solve gets exactly one final
    message.

Messages are length-prefixed pickles (:func:`mgc.solvers._messages.write_message`). The
server ends when its standard input closes (the parent ended), killing its child first;
a child ends with the server (Linux ``PR_SET_PDEATHSIG``); Ctrl-C is left to the parent,
which stops the solve. File descriptor 1 points at /dev/null (HiGHS prints
a banner there); the answers go to a copy of it.
"""

from __future__ import annotations

import os
import pickle
import select
import signal
import time

from mgc._process import die_with_parent
from mgc.solvers._messages import HEADER as _HEADER, write_message

#: Seconds between checks for killed children still to reap.
REAP_POLL = 0.02


def _read_exact(fd: int, size: int) -> bytes | None:
    """``size`` bytes from ``fd`` (None at end of file)."""
    parts = []
    while size:
        chunk = os.read(fd, size)
        if not chunk:
            return None
        parts.append(chunk)
        size -= len(chunk)
    return b"".join(parts)


def _read_message(fd: int) -> object | None:
    head = _read_exact(fd, _HEADER.size)
    if head is None:
        return None
    body = _read_exact(fd, _HEADER.unpack(head)[0])
    return None if body is None else pickle.loads(body)


def _read_all(fd: int) -> bytes:
    parts = []
    while True:
        chunk = os.read(fd, 1 << 16)
        if not chunk:
            return b"".join(parts)
        parts.append(chunk)


def solve_plain(instance, time_limit, options) -> dict:
    """Plain HiGHS on the plain assignment model of ``instance`` (what a child runs)."""
    import numpy as np

    # Deferred: imported by main() after stdout is redirected (a forked child looks them up).
    from mgc.solvers.formulation import build
    from mgc.solvers.highs import solve_highs

    t0 = time.perf_counter()
    form = build(instance, "assignment", reduce=False)
    left = None if time_limit is None else max(1e-3, time_limit - (time.perf_counter() - t0))
    ans = solve_highs(form, integer=True, time_limit=left, options=options, own_limit_only=True)
    s = None if ans.values is None else np.asarray(ans.values[: form.n_s])
    ans.values = None
    return {"answer": ans, "s": s, "seconds": time.perf_counter() - t0}


def main() -> int:  # pragma: no cover - runs in the server process
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C reaches the parent, which stops us
    # (no PR_SET_PDEATHSIG here: it fires when the *thread* that started us ends, and the
    # parent may start us from a short-lived one; its death closes our standard input)
    answers = os.fdopen(os.dup(1), "wb")
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, 1)
    # Deferred: after stdout goes to /dev/null, so nothing an import prints reaches the answers.
    from mgc.solvers.highs import load_highspy

    import mgc.solvers.formulation  # noqa: F401 - imported once, before any fork

    load_highspy()
    write_message(answers, ("ready", os.getpid()))
    child, child_r = None, None
    dying: list[int] = []  # killed children not reaped yet
    while True:
        fds = [0] + ([child_r] if child_r is not None else [])
        ready, _, _ = select.select(fds, [], [], REAP_POLL if dying else None)
        dying = [pid for pid in dying if not _reaped(pid)]
        if child_r is not None and child_r in ready:
            data = _read_all(child_r)
            os.close(child_r)
            os.waitpid(child, 0)
            child, child_r = None, None
            answers.write(data if data else _frame(("answer", {"error": "the racer died"})))
            answers.flush()
        if 0 in ready:
            request = _read_message(0)
            if request is None:
                if child is not None:
                    os.kill(child, signal.SIGKILL)
                return 0
            if request[0] == "solve" and child is None:
                r, w = os.pipe()
                pid = os.fork()
                if pid == 0:
                    # the child holds none of the server's pipes: they close when it ends
                    os.close(r)
                    os.close(0)
                    os.close(answers.fileno())
                    die_with_parent(watchdog=False)  # PR_SET_PDEATHSIG: the child ends with the server
                    try:
                        if request[4]:
                            os.nice(request[4])
                    except OSError:
                        pass
                    try:
                        out = solve_plain(*request[1:4])
                    except BaseException as exc:  # noqa: BLE001 - sent back and reported
                        out = {"error": f"{type(exc).__name__}: {exc}"}
                    with os.fdopen(w, "wb") as stream:
                        stream.write(_frame(("answer", out)))
                    os._exit(0)
                os.close(w)
                child, child_r = pid, r
            elif request[0] == "stop" and child is not None:
                os.kill(child, signal.SIGKILL)
                os.close(child_r)
                dying.append(child)
                child, child_r = None, None
                write_message(answers, ("stopped",))


def _reaped(pid: int) -> bool:  # pragma: no cover - runs in the server process
    """Reap the killed child ``pid`` if it has exited (True when it is gone)."""
    try:
        return os.waitpid(pid, os.WNOHANG)[0] != 0
    except ChildProcessError:
        return True


def _frame(message: object) -> bytes:
    body = pickle.dumps(message, protocol=pickle.HIGHEST_PROTOCOL)
    return _HEADER.pack(len(body)) + body


if __name__ == "__main__":  # pragma: no cover
    try:
        code = main()
    except (BrokenPipeError, EOFError, KeyboardInterrupt):  # the parent went away: quietly
        code = 0
    os._exit(code)
