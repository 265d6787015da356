"""Study tasks for testing the runner and the executors (``Job("mgc.testing.tasks:NAME", input)``).

Importable by every worker (local processes and Dask workers), unlike a test module.

``rendezvous({"folder", "count"})``
    Waits until ``count`` *different processes* have started this task (each leaves a file
    named by its pid in ``folder``), so ``count`` such jobs can only finish when that many
    workers run them at once; returns ``{"pid", "seen"}``.
``die_once({"marker"})``
    Kills its own process (SIGKILL) the first time (it creates ``marker``), returns
    ``{"ok": True}`` the next time: a worker lost under a job.
``die_always(anything)``
    Kills its own process every time.
``sleep({"seconds"})``
    Sleeps; returns ``{"slept": seconds}``.
"""

from __future__ import annotations

import os
import signal
import time
from pathlib import Path
from typing import Any

__all__ = ["rendezvous", "die_once", "die_always", "sleep"]


def rendezvous(spec: dict[str, Any], timeout: float = 60.0) -> dict[str, Any]:
    folder = Path(spec["folder"])
    folder.mkdir(parents=True, exist_ok=True)
    (folder / str(os.getpid())).touch()
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        seen = sorted(p.name for p in folder.iterdir())
        if len(seen) >= int(spec["count"]):
            return {"pid": os.getpid(), "seen": seen}
        time.sleep(0.05)
    raise TimeoutError(f"only {len(seen)} of {spec['count']} processes arrived")


def die_once(spec: dict[str, Any]) -> dict[str, Any]:
    marker = Path(spec["marker"])
    if not marker.exists():
        marker.touch()
        os.kill(os.getpid(), signal.SIGKILL)
    return {"ok": True}


def die_always(spec: Any) -> dict[str, Any]:
    os.kill(os.getpid(), signal.SIGKILL)
    return {}  # pragma: no cover - not reached


def sleep(spec: dict[str, Any]) -> dict[str, Any]:
    time.sleep(float(spec["seconds"]))
    return {"slept": float(spec["seconds"])}
