"""Executors a study runs on, all with the :class:`concurrent.futures.Executor` interface.

``inline``      (``workers=0``) runs each job in this process when it is submitted; for
                debugging and for tiny runs.
``local``       (the default) a :class:`~concurrent.futures.ProcessPoolExecutor` with
                ``workers`` processes (``forkserver`` start on Linux, ``spawn`` elsewhere,
                so no process forks a multi-threaded parent).
``dask``        a Dask distributed cluster: ``scheduler="tcp://HOST:PORT"`` or a
                ``scheduler_file``; jobs go through ``Client.get_executor``.

:func:`open_executor` returns a context manager yielding ``(executor, slots)``; ``slots``
is how many jobs can run at once (the runner keeps about twice that many in flight).
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import sys
from collections.abc import Iterator
from concurrent.futures import Executor, Future, ProcessPoolExecutor
from typing import Any, Callable

from mgc.errors import InvalidArgumentError
from mgc.validation import check_int

__all__ = ["InlineExecutor", "open_executor", "local_executor", "default_workers"]

#: Modules a forkserver imports once, so each local worker starts warm.
PRELOAD = ["mgc.studies._preload"]


def default_workers() -> int:
    """The number of CPUs this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


class InlineExecutor(Executor):
    """Runs each submitted call at once, in this process; returns a finished Future."""

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future:
        future: Future = Future()
        try:
            future.set_result(fn(*args, **kwargs))
        except BaseException as exc:  # noqa: BLE001 - handed to the caller through the future
            if isinstance(exc, (KeyboardInterrupt, SystemExit)):
                raise
            future.set_exception(exc)
        return future


def local_executor(workers: int) -> ProcessPoolExecutor:
    """A process pool of ``workers`` processes, started safely (see the module docstring)."""
    if sys.platform.startswith("linux"):
        ctx = multiprocessing.get_context("forkserver")
        ctx.set_forkserver_preload(PRELOAD)
    else:  # pragma: no cover
        ctx = multiprocessing.get_context("spawn")
    return ProcessPoolExecutor(max_workers=workers, mp_context=ctx)


@contextlib.contextmanager
def open_executor(*, workers: int | None = None, scheduler: str | None = None,
                  scheduler_file: str | None = None, connect_timeout: float = 30.0,
                  ) -> Iterator[tuple[Executor, int]]:
    """Yield ``(executor, slots)`` and shut everything down cleanly on exit.

    With a Dask ``scheduler`` address or ``scheduler_file`` the client is connected (waiting
    at most ``connect_timeout`` seconds) and closed on exit; the cluster itself is not ours and
    keeps running. Otherwise ``workers`` local processes (default: the usable CPUs), or
    in-process execution for ``workers=0``.
    """
    if workers is not None:
        workers = check_int("workers", workers, minimum=0)  # 0: in this process
    if scheduler is not None or scheduler_file is not None:
        if scheduler is not None and scheduler_file is not None:
            raise InvalidArgumentError("scheduler", scheduler, "give an address or a scheduler file, not both")
        if scheduler is not None and "://" not in scheduler:
            raise InvalidArgumentError("scheduler", scheduler, "must be an address like tcp://HOST:PORT")
        if scheduler_file is not None and not os.path.exists(scheduler_file):
            raise FileNotFoundError(2, "No such file or directory", scheduler_file)
        from distributed import Client

        try:
            client = Client(scheduler, scheduler_file=scheduler_file, timeout=connect_timeout,
                            set_as_default=False)
        except OSError as exc:
            raise InvalidArgumentError("scheduler", scheduler or scheduler_file,
                                       f"cannot connect to the Dask scheduler: {exc}") from None
        try:
            slots = max(1, sum(client.nthreads().values()))
            executor = client.get_executor(pure=False)
            try:
                yield executor, slots
            finally:
                executor.shutdown(wait=False)
        finally:
            client.close()
        return
    if workers == 0:
        yield InlineExecutor(), 1
        return
    workers = workers or default_workers()
    pool = local_executor(workers)
    try:
        yield pool, workers
    except BaseException:
        # Interrupted (Ctrl-C) or failing: drop queued jobs and do not wait for running ones;
        # the workers exit after their current job. Finished jobs are already stored.
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown(wait=True)
