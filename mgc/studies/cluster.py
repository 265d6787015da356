"""A real local Dask cluster from the ``dask`` command line, for tests, benchmarks and users.

:func:`local_dask_cluster` starts ``dask scheduler`` and N ``dask worker`` processes on
127.0.0.1 (one thread each, no nanny, no dashboard), waits until every worker has joined, and
on exit asks the scheduler to shut down, then terminates and finally kills whatever is left —
whatever happened inside the ``with`` block. Pass the address it yields to
``mgc compare --scheduler`` or :func:`mgc.studies.run_jobs`.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any

__all__ = ["local_dask_cluster"]


def _wait_for(predicate, timeout: float, what: str, procs=()) -> None:
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if predicate():
            return
        for p in procs:
            if p.poll() is not None:
                raise RuntimeError(f"{what}: process {p.args[:2]} exited with {p.returncode}")
        time.sleep(0.1)
    raise TimeoutError(f"{what} did not happen within {timeout} s")


def _stop(procs: list[subprocess.Popen], address: str | None) -> None:
    """Ask the scheduler (``procs[0]``) to shut the cluster down; then terminate, then kill,
    what is left. A dead scheduler is not asked (a client would wait out its timeout: its
    workers are terminated at once), and the waits are shared by all the processes, not
    taken one after another."""
    asked = False
    if address is not None and procs and procs[0].poll() is None \
            and any(p.poll() is None for p in procs):
        from distributed import Client

        try:
            with Client(address, timeout=10, set_as_default=False) as client:
                client.shutdown()
            asked = True
        except (OSError, TimeoutError):
            pass

    def wait_all(seconds: float) -> None:
        end = time.monotonic() + seconds
        for p in procs:
            try:
                p.wait(timeout=max(0.0, end - time.monotonic()))
            except subprocess.TimeoutExpired:
                pass

    if asked:
        wait_all(5.0)
    for p in procs:
        if p.poll() is None:
            p.terminate()
    wait_all(5.0)
    for p in procs:
        if p.poll() is None:
            p.kill()
            p.wait(timeout=10)


@contextmanager
def local_dask_cluster(folder: str | os.PathLike[str], *, workers: int = 2,
                       timeout: float = 60.0, nanny: bool = False,
                       allowed_failures: int | None = None) -> Iterator[dict[str, Any]]:
    """Run ``dask scheduler`` and ``workers`` ``dask worker`` processes on 127.0.0.1.

    ``folder`` receives the scheduler file, the workers' directories and the processes' logs.
    With ``nanny`` each worker runs under a nanny that restarts it when it dies;
    ``allowed_failures`` sets how many worker deaths a task survives before the scheduler
    gives up on it (``KilledWorker``; Dask's default is 3). Yields ``{"address",
    "scheduler_file", "folder", "processes"}`` (the scheduler's process first). Raises
    ``TimeoutError`` (or ``RuntimeError`` if a process dies) when the cluster is not up within
    ``timeout`` s.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    dask = str(Path(sys.executable).parent / "dask")
    sched_file = folder / "scheduler.json"
    env = dict(os.environ, DASK_DISTRIBUTED__WORKER__DAEMON="False")
    if allowed_failures is not None:
        env["DASK_DISTRIBUTED__SCHEDULER__ALLOWED_FAILURES"] = str(int(allowed_failures))
    procs: list[subprocess.Popen] = []
    logs = []
    address = None

    def start(args: list[str], log: str) -> None:
        fh = open(folder / log, "wb")
        logs.append(fh)
        procs.append(subprocess.Popen([dask, *args], stdout=fh, stderr=subprocess.STDOUT,
                                      stdin=subprocess.DEVNULL, cwd=folder, env=env))

    try:
        start(["scheduler", "--host", "127.0.0.1", "--port", "0", "--no-dashboard",
               "--scheduler-file", str(sched_file)], "scheduler.log")
        _wait_for(lambda: sched_file.exists() and sched_file.stat().st_size > 0,
                  timeout, "the scheduler file", procs)
        address = json.loads(sched_file.read_text())["address"]
        for i in range(workers):
            start(["worker", "--scheduler-file", str(sched_file), "--nthreads", "1",
                   "--nanny" if nanny else "--no-nanny", "--no-dashboard", "--host", "127.0.0.1",
                   "--local-directory", str(folder / f"w{i}"), "--name", f"w{i}"],
                  f"worker{i}.log")
        from distributed import Client

        with Client(address, timeout=timeout, set_as_default=False) as client:
            client.wait_for_workers(workers, timeout=timeout)
        yield {"address": address, "scheduler_file": str(sched_file), "folder": folder,
               "processes": procs}
    finally:
        _stop(procs, address)
        for fh in logs:
            fh.close()
