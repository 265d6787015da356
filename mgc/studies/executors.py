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

Processes and signals (local pools). The pool's processes (the forkserver, the workers, the
resource tracker) are started with SIGINT blocked, so a Ctrl-C in the terminal reaches only
the parent: no worker prints a traceback, and the parent decides. When the ``with`` block
ends by an exception (Ctrl-C, SIGTERM, an error) the workers are **killed at once** (their
jobs' results are not needed: finished ones are already stored) and queued jobs dropped.
If the parent itself is killed (even by SIGKILL), nothing is left behind: on Linux the
forkserver and every worker ask the kernel for SIGKILL when their parent dies
(``PR_SET_PDEATHSIG``), elsewhere a watchdog thread in each of them polls the parent and
exits; the resource tracker exits when the last of them is gone.

Dask. Connecting fails after ``connect_timeout`` seconds (default
:data:`CONNECT_TIMEOUT`); while jobs run, :meth:`DaskExecutor.check` raises
:class:`ClusterLost` once the scheduler has been unreachable for :data:`LOST_AFTER` seconds.
"""

from __future__ import annotations

import contextlib
import logging
import multiprocessing
import os
import signal
import sys
import time
from collections.abc import Iterator
from concurrent.futures import Executor, Future, ProcessPoolExecutor
from typing import Any, Callable

from mgc._process import die_with_parent
from mgc.errors import InvalidArgumentError, MGCError
from mgc.files import silenced
from mgc.validation import check_int

__all__ = ["InlineExecutor", "open_executor", "local_executor", "default_workers",
           "DaskExecutor", "ClusterLost", "die_with_parent", "CONNECT_TIMEOUT", "LOST_AFTER"]

#: Modules a forkserver imports once, so each local worker starts warm.
PRELOAD = ["mgc.studies._preload"]

#: Seconds to wait for a Dask scheduler to answer before giving up.
CONNECT_TIMEOUT = 3.0

#: Seconds without a connection to the scheduler after which a run gives up.
LOST_AFTER = 5.0

#: Environment variable through which pool processes learn the pid of the study's process.
PARENT_ENV = "MGC_STUDY_PARENT_PID"


class ClusterLost(MGCError, RuntimeError):
    """The Dask scheduler went away while jobs were running (the CLI exits 1 for it)."""

    exit_status = 1


def _worker_start(parent: int) -> None:
    """Initializer of local pool workers: ignore Ctrl-C (the parent decides), die with it."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    die_with_parent(parent)


@contextlib.contextmanager
def _signals_blocked() -> Iterator[None]:
    """Block SIGINT in this thread while child processes are started (they inherit it)."""
    if not hasattr(signal, "pthread_sigmask"):  # pragma: no cover
        yield
        return
    old = signal.pthread_sigmask(signal.SIG_BLOCK, {signal.SIGINT})
    try:
        yield
    finally:
        signal.pthread_sigmask(signal.SIG_SETMASK, old)


def _quiet_resource_tracker() -> None:
    """Start multiprocessing's resource tracker with its stderr on /dev/null: when a study
    is killed its only output would be "leaked semaphore" warnings about the pool we could not
    close, lines that say nothing to the user."""
    from multiprocessing import resource_tracker

    tracker = resource_tracker._resource_tracker  # noqa: SLF001 - no public way to ask
    if getattr(tracker, "_fd", None) is not None:
        return

    with silenced(2):
        resource_tracker.ensure_running()


class _LocalPool(ProcessPoolExecutor):
    """A ProcessPoolExecutor whose processes start with SIGINT blocked and can be killed."""

    def __init__(self, workers: int, ctx: Any) -> None:
        os.environ[PARENT_ENV] = str(os.getpid())
        with _signals_blocked():
            _quiet_resource_tracker()
            super().__init__(max_workers=workers, mp_context=ctx, initializer=_worker_start,
                             initargs=(os.getpid(),))

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future:
        """Run ``fn(*args, **kwargs)`` on a worker; the future holds its result."""
        with _signals_blocked():  # workers (and the forkserver) are started here, on demand
            return super().submit(fn, *args, **kwargs)

    def kill_workers(self) -> None:
        """SIGKILL every worker process now (their jobs are abandoned)."""
        for proc in list((getattr(self, "_processes", None) or {}).values()):
            try:
                proc.kill()
            except (OSError, ValueError, AttributeError):
                pass


def default_workers() -> int:
    """The number of CPUs this process may use."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # pragma: no cover - not Linux
        return max(1, os.cpu_count() or 1)


class InlineExecutor(Executor):
    """Runs each submitted call at once, in this process; returns a finished Future."""

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future:
        """Run ``fn(*args, **kwargs)`` now, in this process; the future holds its result or
        its exception."""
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
    return _LocalPool(workers, ctx)


class DaskExecutor(Executor):
    """Jobs on a Dask cluster through ``Client.get_executor``, with :meth:`check` for a lost
    scheduler and :meth:`shutdown` that can cancel what is queued."""

    def __init__(self, client: Any, lost_after: float = LOST_AFTER) -> None:
        self.client = client
        self.lost_after = lost_after
        # Kept now: once the client has given up reconnecting, ``client.scheduler`` is None.
        self.address = str(getattr(getattr(client, "scheduler", None), "address", "unknown"))
        self._inner = client.get_executor(pure=False)
        self._futures: list[Future] = []
        self._down_since: float | None = None

    def submit(self, fn: Callable[..., Any], /, *args: Any, **kwargs: Any) -> Future:
        """Run ``fn(*args, **kwargs)`` on the Dask cluster; the future holds its result."""
        future = self._inner.submit(fn, *args, **kwargs)
        self._futures.append(future)
        if len(self._futures) > 1024:
            self._futures = [f for f in self._futures if not f.done()]
        return future

    def check(self) -> None:
        """Raise :class:`ClusterLost` when the scheduler has been gone for ``lost_after`` s."""
        status = str(getattr(self.client, "status", "running"))
        comm = getattr(self.client, "scheduler_comm", None)
        closed = comm is None or getattr(getattr(comm, "comm", None), "closed", lambda: False)()
        if status == "running" and not closed:
            self._down_since = None
            return
        now = time.monotonic()
        if self._down_since is None:
            self._down_since = now
        if status in ("closed", "closing", "failed") or now - self._down_since >= self.lost_after:
            raise ClusterLost(f"lost the Dask scheduler {self.address}: no "
                              f"connection for {now - self._down_since:.0f} s (client {status})")

    def shutdown(self, wait: bool = True, *, cancel_futures: bool = False) -> None:
        if cancel_futures:
            for future in self._futures:
                future.cancel()
        self._inner.shutdown(wait=wait)


@contextlib.contextmanager
def open_executor(*, workers: int | None = None, scheduler: str | None = None,
                  scheduler_file: str | None = None, connect_timeout: float = CONNECT_TIMEOUT,
                  ) -> Iterator[tuple[Executor, int]]:
    """Yield ``(executor, slots)`` and shut everything down on exit (see the module docstring).

    With a Dask ``scheduler`` address or ``scheduler_file`` the client is connected (waiting
    at most ``connect_timeout`` seconds) and closed on exit; the cluster itself is not ours and
    keeps running (jobs of ours still queued there are cancelled when the block fails).
    Otherwise ``workers`` local processes (default: the usable CPUs), or in-process execution
    for ``workers=0``.
    """
    if workers is not None:
        workers = check_int("workers", workers, minimum=0)  # 0: in this process
    if scheduler is not None or scheduler_file is not None:
        with _dask_executor(scheduler, scheduler_file, connect_timeout) as out:
            yield out
        return
    if workers == 0:
        yield InlineExecutor(), 1
        return
    workers = workers or default_workers()
    pool = local_executor(workers)
    try:
        yield pool, workers
    except BaseException:
        # Interrupted (Ctrl-C, SIGTERM) or failing: kill the workers and drop queued jobs; do
        # not wait for running ones. Finished jobs are already stored.
        if isinstance(pool, _LocalPool):
            pool.kill_workers()
        pool.shutdown(wait=False, cancel_futures=True)
        raise
    pool.shutdown(wait=True)


@contextlib.contextmanager
def _dask_executor(scheduler: str | None, scheduler_file: str | None,
                   connect_timeout: float) -> Iterator[tuple[Executor, int]]:
    if scheduler is not None and scheduler_file is not None:
        raise InvalidArgumentError("scheduler", scheduler, "give an address or a scheduler file, not both")
    if scheduler is not None and "://" not in scheduler:
        raise InvalidArgumentError("scheduler", scheduler, "must be an address like tcp://HOST:PORT")
    if scheduler_file is not None and not os.path.exists(scheduler_file):
        raise FileNotFoundError(2, "No such file or directory", scheduler_file)
    target = scheduler or scheduler_file
    # Our client's troubles (a lost scheduler, a worker gone) are reported by the run in one
    # line; distributed's own log lines about them are not shown meanwhile.
    quiet = logging.getLogger("distributed")
    level = quiet.level
    quiet.setLevel(logging.CRITICAL)
    try:
        with _connected(scheduler, scheduler_file, target, connect_timeout) as out:
            yield out
    finally:
        quiet.setLevel(level)


@contextlib.contextmanager
def _connected(scheduler: str | None, scheduler_file: str | None, target: str | None,
               connect_timeout: float) -> Iterator[tuple[Executor, int]]:
    import dask
    from distributed import Client

    try:
        # A short connect timeout for the first contact and for reconnecting: a dead
        # address is reported in seconds, and a lost scheduler noticed in seconds.
        with dask.config.set({"distributed.comm.timeouts.connect": f"{connect_timeout}s"}):
            client = Client(scheduler, scheduler_file=scheduler_file, timeout=connect_timeout,
                            set_as_default=False)
    except (OSError, TimeoutError, ValueError) as exc:
        raise InvalidArgumentError("scheduler", target, "cannot connect to the Dask scheduler "
                                   f"within {connect_timeout:g} s: {' '.join(str(exc).split())}") from None
    executor = None
    try:
        slots = max(1, sum(client.nthreads().values()))
        executor = DaskExecutor(client)
        yield executor, slots
    except BaseException:
        if executor is not None:
            with contextlib.suppress(Exception):
                executor.shutdown(wait=False, cancel_futures=True)
        raise
    else:
        executor.shutdown(wait=False)
    finally:
        with contextlib.suppress(Exception):
            client.close(timeout=connect_timeout)
