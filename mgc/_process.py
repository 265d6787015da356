"""Process lifetime: a helper process (a study's pool worker, a solver's worker) that ends
when the process that started it does, so that nothing outlives a killed ``mgc`` command.

Used by :mod:`mgc.studies.executors` (pool workers and forkservers) and
:mod:`mgc.solvers._worker` (the time-limited solver's process); it sits below both.
"""

from __future__ import annotations

import os
import signal
import sys
import threading
import time

from mgc.files import pid_alive

__all__ = ["die_with_parent"]


def die_with_parent(parent: int | None = None, *, watchdog: bool = True) -> None:
    """Make this process end when its parent does (Linux: ``PR_SET_PDEATHSIG`` SIGKILL; with
    ``watchdog``, also a thread polling the parent once a second). ``parent`` is also watched
    when given (the study's process, for workers forked by a forkserver)."""
    ppid = os.getppid()
    if sys.platform.startswith("linux"):
        try:
            import ctypes

            libc = ctypes.CDLL(None, use_errno=True)
            libc.prctl(1, int(signal.SIGKILL), 0, 0, 0)  # PR_SET_PDEATHSIG
        except (OSError, AttributeError):  # pragma: no cover - no libc prctl
            pass
    if os.getppid() != ppid or ppid == 1:  # the parent died before we could ask
        os._exit(1)

    def watch() -> None:
        while True:
            time.sleep(1.0)
            if os.getppid() != ppid or (parent is not None and not pid_alive(parent)):
                os._exit(1)

    if watchdog:
        threading.Thread(target=watch, name="mgc-watchdog", daemon=True).start()
