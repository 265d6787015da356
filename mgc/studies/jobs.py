"""Jobs of a study: (task, input, options) -> a JSON-serialisable record.

A :class:`Job` names a *task* (a registered name such as ``"solve"``, or a
``"package.module:function"`` spec), its *input* (an :class:`mgc.Instance`, or JSON parameters,
e.g. a simulator's sweep point), keyword *options* (JSON) and a *time limit*. Nothing here is
specific to solving MGC: a task is any importable function::

    task(input, **options[, time_limit=...]) -> dict      (JSON-serialisable)

and ``time_limit`` is passed only to tasks that take it. A task reports a failure it caught
itself (a solver backend that failed, say) by returning a record with ``"status": "error"``:
the job is then an error (kept with its record, rerun by ``retry_errors``), like one that
raised.

Every job has a :attr:`Job.key`: the SHA-256 of the task, the input's key (an instance's
:attr:`~mgc.Instance.content_hash`, or the SHA-256 of the canonical JSON of the parameters),
the options, the time limit, the version label and the **code fingerprint**
(:attr:`Job.code`): a hash of the source of the task's module and of every module of its
package it imports (:func:`mgc.studies.fingerprint.code_fingerprint`), plus the modules the
task names for these options (a task function's ``code_modules(options)`` attribute: the solve
task names the method's module, so a changed solver gives a new key). Two jobs with the same
key compute the same thing with the same code, so the result store
(:mod:`mgc.studies.store`) answers a repeated job from disk and never with a stale result.

:func:`execute` runs one job where it is sent (a local worker process, a Dask worker, or
in-process) and never raises for a failing task: an exception becomes an outcome with
``ok=False`` and the message, so a run records it as an error row and goes on.
"""

from __future__ import annotations

import hashlib
import importlib
import inspect
import json
import os
import signal
import socket
import threading
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, Callable

from mgc import __version__
from mgc.errors import InvalidArgumentError
from mgc.instance import Instance
from mgc.studies.checks import environment_error
from mgc.studies.fingerprint import code_fingerprint
from mgc.validation import check_time_limit

__all__ = ["Job", "TASKS", "resolve_task", "execute", "canonical_json", "input_key",
           "code_of", "HARD_LIMIT_FACTOR", "HARD_LIMIT_GRACE", "JobTimeout"]

#: Registered task names and the functions they stand for.
TASKS: dict[str, str] = {
    "solve": "mgc.studies.tasks:solve",
    "search": "mgc.search:search_task",
    "simulate": "mgc.sim.sweep:simulate_task",
}

#: A job with a time limit T is stopped by force (where the worker allows it, see
#: :func:`execute`) after ``HARD_LIMIT_FACTOR * T + HARD_LIMIT_GRACE`` seconds.
HARD_LIMIT_FACTOR = 2.0
HARD_LIMIT_GRACE = 10.0


class JobTimeout(Exception):
    """Raised inside a job that overran its hard time limit."""


def canonical_json(value: Any) -> str:
    """Sorted-key, compact JSON without NaN; raises TypeError/ValueError for non-JSON data."""
    return json.dumps(value, sort_keys=True, separators=(",", ":"), allow_nan=False)


def _sha(text: str) -> str:
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def input_key(value: Any) -> str:
    """``"instance:<content hash>"`` for an Instance, else ``"json:<sha256 of canonical JSON>"``."""

    if isinstance(value, Instance):
        return "instance:" + value.content_hash
    try:
        return "json:" + _sha(canonical_json(value))
    except (TypeError, ValueError) as exc:
        raise InvalidArgumentError("input", type(value).__name__,
                                   f"a job input must be an mgc.Instance or JSON data: {exc}") from None


def _json_mapping(fieldname: str, value: Any) -> dict[str, Any]:
    if value is None:
        return {}
    if not isinstance(value, Mapping):
        raise InvalidArgumentError(fieldname, value, "must be a mapping")
    value = {str(k): v for k, v in value.items()}
    try:
        canonical_json(value)
    except (TypeError, ValueError) as exc:
        raise InvalidArgumentError(fieldname, value, f"must be JSON-serialisable: {exc}") from None
    return value


@dataclass(frozen=True, eq=False)
class Job:
    """One unit of a study. See the module docstring.

    ``labels`` are extra columns for the tidy tables (a file name, a sweep coordinate) and are
    *not* part of the key. ``version`` (a label, e.g. a method's or a simulator's version)
    defaults to ``mgc.__version__``; ``code`` defaults to :func:`code_of` the task and options.
    """

    task: str
    input: Any
    options: Mapping[str, Any] = field(default_factory=dict)
    time_limit: float | None = None
    labels: Mapping[str, Any] = field(default_factory=dict)
    version: str = ""
    code: str = ""

    def __post_init__(self) -> None:
        if not isinstance(self.task, str) or not self.task:
            raise InvalidArgumentError("task", self.task, "must be a task name or 'module:function'")
        if self.task not in TASKS and ":" not in self.task:
            raise InvalidArgumentError(
                "task", self.task, f"unknown task; known: {', '.join(TASKS)} (or 'module:function')")
        object.__setattr__(self, "options", _json_mapping("options", self.options))
        object.__setattr__(self, "labels", _json_mapping("labels", self.labels))
        object.__setattr__(self, "time_limit", check_time_limit(self.time_limit))
        if not self.version:

            object.__setattr__(self, "version", __version__)
        if not self.code:
            object.__setattr__(self, "code", code_of(self.task, self.options))
        object.__setattr__(self, "input_key", input_key(self.input))
        object.__setattr__(self, "options_json", canonical_json(self.options))
        object.__setattr__(self, "key", _sha(canonical_json({
            "task": self.task, "input": self.input_key, "options": self.options,
            "time_limit": self.time_limit, "version": self.version, "code": self.code,
        })))

    #: Set in ``__post_init__`` (declared here for readers and type checkers).
    key: str = field(init=False, default="")
    input_key: str = field(init=False, default="")
    options_json: str = field(init=False, default="")

    @property
    def method(self) -> str | None:
        """``options["method"]`` when the task has one (the store keeps it as a column)."""
        m = self.options.get("method")
        return m if isinstance(m, str) else None

    @property
    def hard_limit(self) -> float | None:
        if self.time_limit is None:
            return None
        return HARD_LIMIT_FACTOR * self.time_limit + HARD_LIMIT_GRACE


def resolve_task(task: str) -> Callable[..., Any]:
    """The function a task name or ``"module:function"`` spec stands for."""
    spec = TASKS.get(task, task)
    module, sep, name = spec.partition(":")
    if not sep or not module or not name:
        raise InvalidArgumentError("task", task, "must be a registered name or 'module:function'")
    try:
        obj: Any = importlib.import_module(module)
        for part in name.split("."):
            obj = getattr(obj, part)
    except (ImportError, AttributeError) as exc:
        raise InvalidArgumentError("task", task, f"cannot be imported: {exc}") from None
    if not callable(obj):
        raise InvalidArgumentError("task", task, "is not callable")
    return obj


def code_of(task: str, options: Mapping[str, Any]) -> str:
    """The code fingerprint of ``task`` run with ``options`` (see the module docstring).

    A task that cannot be imported here (it may exist only on the workers) gets ``"unknown"``:
    its results are still keyed by the version label.
    """

    try:
        fn = resolve_task(task)
    except InvalidArgumentError:
        return "unknown"
    modules = {getattr(fn, "__module__", None) or task.partition(":")[0]}
    extra = getattr(fn, "code_modules", None)
    if callable(extra):
        try:
            modules.update(extra(dict(options)))
        except Exception:  # noqa: BLE001 - bad options fail when the job runs, as an error row
            pass
    return code_fingerprint(m for m in modules if m)


def _takes_time_limit(fn: Callable[..., Any]) -> bool:
    try:
        params = inspect.signature(fn).parameters
    except (TypeError, ValueError):  # a builtin without a signature
        return False
    return "time_limit" in params or any(p.kind is p.VAR_KEYWORD for p in params.values())


def _on_alarm(signum: int, frame: Any) -> None:
    raise JobTimeout("hard time limit exceeded")


def execute(job: Job) -> dict[str, Any]:
    """Run ``job`` here; return its outcome (never raises for a failing task).

    The outcome is ``{"key", "ok", "record", "error", "seconds", "worker"}``: ``record`` is
    the task's JSON dict when ``ok``; otherwise ``error`` is ``"ExceptionType: message"``,
    and ``environment`` is True when the error is the machine's (out of memory, a full disk:
    :func:`mgc.studies.checks.environment_error`), which the runner never stores.

    Time limits: ``job.time_limit`` is passed to the task (cooperative). When this runs on a
    process's main thread (local worker processes, in-process runs) a SIGALRM timer also stops
    the task after :attr:`Job.hard_limit` seconds, as soon as it is back in Python code. Dask
    runs tasks on threads, where only the cooperative limit applies.
    """
    t0 = time.perf_counter()
    worker = f"{socket.gethostname()}:{os.getpid()}"
    out: dict[str, Any] = {"key": job.key, "ok": False, "record": None, "error": None,
                           "seconds": 0.0, "worker": worker}
    use_alarm = (job.hard_limit is not None and hasattr(signal, "setitimer")
                 and threading.current_thread() is threading.main_thread())
    previous = None
    try:
        if use_alarm:
            previous = signal.signal(signal.SIGALRM, _on_alarm)
            signal.setitimer(signal.ITIMER_REAL, job.hard_limit)
        try:
            fn = resolve_task(job.task)
            kwargs = dict(job.options)
            if job.time_limit is not None and _takes_time_limit(fn):
                kwargs["time_limit"] = job.time_limit
            record = fn(job.input, **kwargs)
        finally:
            if use_alarm:
                signal.setitimer(signal.ITIMER_REAL, 0)
                signal.signal(signal.SIGALRM, previous)
        if not isinstance(record, Mapping):
            raise TypeError(f"task {job.task!r} returned {type(record).__name__}, not a dict")
        record = dict(record)
        canonical_json(record)
        out["record"] = record
        if record.get("status") == "error":  # the task caught its own failure
            out["error"] = str(record.get("message") or "the task reported an error")
        else:
            out["ok"] = True
    except Exception as exc:  # a failing job is an error row, never a failed run
        out["error"] = f"{type(exc).__name__}: {exc}"
        if environment_error(exc):  # the machine's failure (memory, disk): not a result
            out["environment"] = True
    out["seconds"] = time.perf_counter() - t0
    return out
