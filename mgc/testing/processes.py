"""Killing a command midway, for tests of what survives a SIGKILL.

:func:`kill_when` starts a command in its own session (so that its workers are in its
process group), waits until ``ready()`` says enough has happened (for instance, that a
store holds some rows), then SIGKILLs the whole group, as a crash or an out-of-memory
killer would. Used by the resume tests of ``mgc compare`` and ``mgc sweep``.
"""

from __future__ import annotations

import os
import signal
import sqlite3
import subprocess
import time
from collections.abc import Callable, Sequence

__all__ = ["kill_when"]


def kill_when(cmd: Sequence[str], ready: Callable[[], bool], *, timeout: float = 120.0) -> int:
    """Run ``cmd``; SIGKILL its process group once ``ready()`` is true; its return code.

    ``ready`` is polled every 20 ms; an ``sqlite3.OperationalError`` from it (a database
    being created) counts as not ready. Raises AssertionError when the command ended
    before it could be killed, or ``ready`` was not true within ``timeout`` seconds.
    """
    proc = subprocess.Popen(list(cmd), stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                            stdin=subprocess.DEVNULL, start_new_session=True)
    try:
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and proc.poll() is None:
            try:
                if ready():
                    break
            except sqlite3.OperationalError:
                pass
            time.sleep(0.02)
        assert proc.poll() is None, "the command finished before it could be killed"
        assert time.monotonic() < deadline, f"not ready within {timeout} s"
        os.killpg(proc.pid, signal.SIGKILL)  # the command and its workers
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=30)
    return proc.returncode
