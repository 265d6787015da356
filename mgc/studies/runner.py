"""Run a list of jobs through an executor, writing each outcome to the store as it finishes.

>>> import mgc
>>> from mgc.studies import Job, Store, run_jobs
>>> inst = mgc.Instance.from_covers([[{0: 1.5}, {1: 1.0}], [{0: 1.0}]], n_targets=2)
>>> jobs = [Job("solve", inst, {"method": m}) for m in ("greedy", "brute-force")]
>>> with Store(":memory:") as store:
...     first = run_jobs(jobs, store=store, workers=0)
...     again = run_jobs(jobs, store=store, workers=0)
>>> [o.record["objective"] for o in first.outcomes], first.computed, again.from_store
([1.5, 2.0], 2, 2)

The contract:

* every finished job is committed to the store at once, by this (the only writing) process;
* a job already in the store (same :attr:`~mgc.studies.Job.key`) is answered from it and not
  run again, so a run killed at any moment resumes where it stopped (error rows too, unless
  ``retry_errors``) -- but a stored row is **checked first** and never trusted blindly
  (:func:`mgc.studies.checks.check_row`: its task's check, such as the solve task's proof of
  the bound and status, :func:`mgc.studies.tasks.check_solve`, and the row's authenticity):
  a row that fails is listed in :attr:`RunReport.problems` and computed again
  (:attr:`RunReport.recomputed` counts them);
* a job that raises is an error row with the message and the run goes on -- unless the
  error is the *environment's* (out of memory, a full disk: :func:`mgc.studies.checks.environment_error`)
  or its worker process died (killed by a signal, the OOM killer): those are not results and
  are **never stored**; the job is reported in :attr:`RunReport.failed` and a later run tries
  it again. A local worker process that dies is replaced, and the jobs it may have held are
  run again one at a time, so only the job that kills its worker is reported;
* failures of the *cluster*, not of the job (a Dask worker killed under it, ``KilledWorker``,
  a cancelled future, a lost connection) are **never stored**: the job is tried again, up to
  ``max_attempts`` times in all, then reported in :attr:`RunReport.failed` (a later run tries
  it again); a scheduler gone for a few seconds ends the run with
  :class:`~mgc.studies.executors.ClusterLost`;
* concurrent runs on one store share the work: a run claims each job before computing it
  (:meth:`~mgc.studies.Store.claim`) and waits for the rows of jobs another live run holds;
* Ctrl-C or SIGTERM stops the run at once (local workers are killed); the KeyboardInterrupt
  that propagates carries ``saved``, one line saying what the store kept;
* at most about ``2 * slots`` jobs are in flight, so memory stays flat on long runs.
"""

from __future__ import annotations

import sys
import time
import uuid
from collections import deque
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import FIRST_COMPLETED, wait
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass, field
from typing import Any

from mgc.studies.checks import check_row, environment_error
from mgc.studies.executors import ClusterLost, default_workers, open_executor
from mgc.studies.jobs import Job, execute, resolve_task
from mgc.studies.store import Store

__all__ = ["run_jobs", "RunReport", "JobOutcome", "tqdm_progress", "MAX_ATTEMPTS",
           "HEARTBEAT_SECONDS"]

#: Attempts of a job whose cluster failed under it (KilledWorker, cancelled) before giving up.
MAX_ATTEMPTS = 3

#: How often a run refreshes its claims (and looks at jobs other runs hold).
HEARTBEAT_SECONDS = 5.0

#: Exception type names that mean the cluster failed, not the job.
_TRANSIENT = {"KilledWorker", "CancelledError", "FutureCancelledError", "CommClosedError",
              "StreamClosedError", "TimeoutError", "ConnectionError", "ConnectionResetError",
              "ConnectionRefusedError", "BrokenPipeError"}


@dataclass(frozen=True)
class JobOutcome:
    """A job and its row; ``cached`` when the row was already in the store. A job whose
    cluster failed under it has a row that is *not* in the store (``row["stored"]`` False)."""

    job: Job
    row: dict[str, Any]
    cached: bool

    @property
    def ok(self) -> bool:
        return self.row["status"] == "ok"

    @property
    def record(self) -> dict[str, Any] | None:
        return self.row["record"]

    @property
    def error(self) -> str | None:
        return self.row["error"]


@dataclass
class RunReport:
    """What :func:`run_jobs` did: outcomes in job order and counts.

    ``errors`` counts the jobs that did not end ``ok`` (error rows and ``failed`` ones);
    ``failed`` those that failed for a reason outside the job -- the cluster failed under
    it, its worker process died, the machine ran out of memory or disk -- (not stored, tried
    again by the next run); ``problems`` the stored rows that failed their check and were
    computed again (:attr:`recomputed` of them). :attr:`exit_status` is what a command
    running the jobs exits with: 1 when any job did not end ok, else 0.
    """

    run_id: str
    outcomes: list[JobOutcome] = field(default_factory=list)
    computed: int = 0
    from_store: int = 0
    errors: int = 0
    failed: int = 0
    seconds: float = 0.0
    problems: list[str] = field(default_factory=list)

    @property
    def recomputed(self) -> int:
        """How many stored rows failed their check and were computed again."""
        return len(self.problems)

    @property
    def exit_status(self) -> int:
        """1 when a job did not end ok (an error row, or one not stored), else 0."""
        return 1 if self.errors else 0


def tqdm_progress(total: int, desc: str = "jobs") -> Callable[[JobOutcome | None], None]:
    """A progress callback drawing a tqdm bar on stderr (shown only on a terminal).

    Call it with an outcome per finished job and with ``None`` at the end to close the bar.
    """
    from tqdm import tqdm

    bar = tqdm(total=total, desc=desc, unit="job", file=sys.stderr, disable=None,
               dynamic_ncols=True, leave=False)

    def update(outcome: JobOutcome | None) -> None:
        if outcome is None:
            bar.close()
        else:
            bar.update(1)
    return update


def _check_row(job: Job, row: dict[str, Any]) -> str | None:
    """Why a stored row of ``job`` must not be used (None: use it): the policy of
    :func:`mgc.studies.checks.check_row`."""
    try:
        task = resolve_task(job.task)
    except Exception:  # noqa: BLE001 - a task that cannot be imported here has no check here
        task = None
    return check_row(task, job.input, row)


def _label(job: Job) -> str:
    name = job.labels.get("file") or job.labels.get("instance") or job.input_key[:20]
    return f"{name} {job.method or job.task}"


def run_jobs(jobs: Iterable[Job], *, store: Store, workers: int | None = None,
             scheduler: str | None = None, scheduler_file: str | None = None,
             retry_errors: bool = False,
             progress: Callable[[JobOutcome | None], None] | bool | None = None,
             run_id: str | None = None, max_attempts: int = MAX_ATTEMPTS) -> RunReport:
    """Run ``jobs``, answering those already in ``store`` from it; see the module docstring.

    Parameters
    ----------
    jobs : iterable of Job
        Duplicates (same key) are computed once.
    store : Store
    workers : int, optional
        Local worker processes (default: the usable CPUs; 0 runs in this process).
    scheduler, scheduler_file : str, optional
        A Dask scheduler address (``tcp://HOST:PORT``) or scheduler file instead of local
        processes.
    retry_errors : bool
        Run again the jobs whose stored row is an error.
    progress : callable, True or None
        Called with each finished (or stored) job's :class:`JobOutcome`, then with None;
        True draws a tqdm bar on stderr.
    max_attempts : int
        Tries of a job whose cluster fails under it before it is reported as failed.
    """
    t0 = time.perf_counter()
    jobs = list(jobs)
    report = RunReport(run_id=run_id or uuid.uuid4().hex)
    unique: dict[str, Job] = {}
    for job in jobs:
        unique.setdefault(job.key, job)
    rows = store.get_many(unique)
    replace: set[str] = set()
    for key, row in list(rows.items()):
        problem = _check_row(unique[key], row)
        if problem is not None:
            report.problems.append(f"{_label(unique[key])}: stored result rejected ({problem}); "
                                   "computing it again")
            del rows[key]
            replace.add(key)
        elif retry_errors and row["status"] != "ok":
            del rows[key]
            replace.add(key)
    todo = [job for key, job in unique.items() if key not in rows]
    cached_keys = set(rows)
    if progress is True:
        progress = tqdm_progress(len(unique))
    callback = progress if callable(progress) else None
    if callback:
        for key in cached_keys:
            callback(JobOutcome(unique[key], rows[key], True))
    state = _Run(store, report.run_id, replace, callback, max_attempts)
    try:
        if todo:
            state.compute(todo, workers, scheduler, scheduler_file)
    except KeyboardInterrupt as exc:
        exc.saved = _saved(store, len(state.rows), len(cached_keys), len(unique))  # type: ignore[attr-defined]
        raise
    except ClusterLost as exc:
        raise ClusterLost(f"{exc}; {_saved(store, len(state.rows), len(cached_keys), len(unique))}") from None
    finally:
        if todo and not store.readonly:
            try:
                store.release(report.run_id)
            except Exception:  # noqa: BLE001 - the store may be gone (interrupted mid-write)
                pass
        if callback:
            callback(None)
    rows.update(state.rows)
    cached_keys |= state.answered_by_others
    for job in jobs:
        report.outcomes.append(JobOutcome(job, rows[job.key], job.key in cached_keys))
    report.from_store = len(cached_keys)
    report.computed = len(unique) - len(cached_keys)
    report.failed = sum(1 for k in unique if not rows[k].get("stored", True))
    report.errors = sum(1 for k in unique if rows[k]["status"] != "ok")
    report.seconds = time.perf_counter() - t0
    return report


def _saved(store: Store, done: int, before: int, total: int) -> str:
    if store.path == ":memory:":
        return f"{done} of {total} jobs had finished; nothing was kept (the store is in memory)"
    return (f"{done} jobs finished in this run and {before} from before are in the store "
            f"{store.path} ({done + before} of {total}); run the same command again to resume")


def _transient(exc: BaseException) -> bool:
    return any(t.__name__ in _TRANSIENT for t in type(exc).__mro__)


class _Run:
    """The state of one run's computing phase (see :func:`run_jobs`)."""

    def __init__(self, store: Store, run_id: str, replace: set[str],
                 callback: Callable[[JobOutcome | None], None] | None, max_attempts: int) -> None:
        self.store = store
        self.run_id = run_id
        self.replace = replace
        self.callback = callback
        self.max_attempts = max(1, int(max_attempts))
        self.rows: dict[str, dict[str, Any]] = {}
        self.answered_by_others: set[str] = set()
        self.attempts: dict[str, int] = {}
        self.waiting: dict[str, Job] = {}  # claimed by another live run
        self.last_beat = time.monotonic()

    def finish(self, job: Job, outcome: dict[str, Any]) -> None:
        row = self.store.put(job, outcome, run_id=self.run_id, replace=job.key in self.replace)
        self.rows[job.key] = row
        if self.callback:
            self.callback(JobOutcome(job, row, False))

    def give_up(self, job: Job, message: str) -> None:
        """Report ``job`` as failed without storing anything (the cluster failed under it)."""
        row = {"key": job.key, "status": "error", "record": None, "certificate": None,
               "error": message, "stored": False, "worker": None, "seconds": None,
               "run_id": self.run_id, "method": job.method, "labels": dict(job.labels)}
        self.rows[job.key] = row
        if self.callback:
            self.callback(JobOutcome(job, row, False))

    def claim(self, job: Job) -> bool:
        """Whether this run may compute ``job`` now (False: another run has it or did it)."""
        if self.store.claim(job.key, self.run_id, replace=job.key in self.replace):
            return True
        row = None if job.key in self.replace else self.store.get(job.key)
        if row is not None:
            self.rows[job.key] = row
            self.answered_by_others.add(job.key)
            if self.callback:
                self.callback(JobOutcome(job, row, True))
        else:
            self.waiting[job.key] = job
        return False

    def beat(self, queue: deque[Job]) -> None:
        """Refresh our claims; collect the rows other runs finished; take over stale claims."""
        if time.monotonic() - self.last_beat < HEARTBEAT_SECONDS and not (self.waiting and not queue):
            return
        self.last_beat = time.monotonic()
        self.store.heartbeat(self.run_id)
        if not self.waiting:
            return
        found = self.store.get_many(self.waiting)
        for key, row in found.items():
            if key in self.replace and row["run_id"] != self.run_id:
                continue
            job = self.waiting.pop(key)
            self.rows[key] = row
            self.answered_by_others.add(key)
            if self.callback:
                self.callback(JobOutcome(job, row, True))
        held = self.store.claimed_by_others(self.waiting, self.run_id)
        for key in [k for k in self.waiting if k not in held]:
            queue.append(self.waiting.pop(key))  # its owner is gone: ours now

    def compute(self, todo: Sequence[Job], workers: int | None, scheduler: str | None,
                scheduler_file: str | None) -> None:
        if workers is None and scheduler is None and scheduler_file is None:

            workers = min(default_workers(), len(todo))
        queue: deque[Job] = deque(todo)
        suspects: deque[Job] = deque()  # jobs in flight when a worker died: rerun one at a time
        while queue or suspects or self.waiting:
            broken = False
            with open_executor(workers=workers, scheduler=scheduler,
                               scheduler_file=scheduler_file) as (executor, slots):
                check = getattr(executor, "check", None)
                pending: dict[Any, Job] = {}
                while (queue or suspects or pending or self.waiting) and not broken:
                    window = 1 if suspects else 2 * slots
                    while len(pending) < window and (suspects or (queue and not suspects)):
                        from_suspects = bool(suspects)
                        job = suspects.popleft() if from_suspects else queue.popleft()
                        if job.key in self.rows or not self.claim(job):
                            continue
                        try:
                            future = executor.submit(execute, job)
                        except BrokenProcessPool:
                            # A worker died since the last wait (a job in flight killed it):
                            # this job never ran; it goes back, and the pool is renewed.
                            (suspects if from_suspects else queue).appendleft(job)
                            broken = True
                            break
                        self.attempts[job.key] = self.attempts.get(job.key, 0) + 1
                        pending[future] = job
                    if broken:
                        break
                    if not pending:
                        if self.waiting and not queue and not suspects:
                            time.sleep(0.5)  # another run holds the rest: wait for its rows
                        self.beat(queue)
                        continue
                    done, _ = wait(list(pending), timeout=1.0, return_when=FIRST_COMPLETED)
                    for future in done:
                        job = pending.pop(future)
                        broken |= self._collect(job, future, window, queue, suspects)
                    if callable(check):
                        check()
                    self.beat(queue)
                if broken:  # the pool is unusable: everything still in flight is suspect
                    suspects.extend(pending.values())
                    pending.clear()

    def _collect(self, job: Job, future: Any, window: int, queue: deque[Job],
                 suspects: deque[Job]) -> bool:
        """Store (or retry) the outcome of ``future``; True when the local pool broke."""
        try:
            outcome = future.result()
        except BrokenProcessPool:
            if window == 1:  # it ran alone: its worker died under it (a signal, the OOM killer)
                self.give_up(job, "the worker process died while running this job (killed "
                                  "by a signal or out of memory; not stored, a later run "
                                  "tries again)")
            else:
                suspects.append(job)
            return True
        except (KeyboardInterrupt, SystemExit):
            raise
        except BaseException as exc:  # noqa: BLE001 - a cluster failure, or unpicklable input
            message = f"{type(exc).__name__}: {' '.join(str(exc).split()) or 'no message'}"
            if environment_error(exc):
                self.give_up(job, f"{message} (the machine's, not the job's: not stored, a "
                                  "later run tries again)")
            elif not _transient(exc):
                self.finish(job, _failure(job, message))
            elif self.attempts.get(job.key, 0) < self.max_attempts:
                queue.append(job)  # the cluster failed under it: try again
            else:
                self.give_up(job, f"{message} (the cluster failed under it "
                                  f"{self.attempts[job.key]} times; not stored, a later run tries again)")
        else:
            if outcome.get("environment"):
                self.give_up(job, f"{outcome.get('error')} (the machine's, not the job's: not "
                                  "stored, a later run tries again)")
            else:
                self.finish(job, outcome)
        return False


def _failure(job: Job, message: str) -> dict[str, Any]:
    return {"key": job.key, "ok": False, "record": None, "error": message, "seconds": None,
            "worker": None}
