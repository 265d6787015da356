"""The race behind ``ilp``: the LP-guided pipeline against plain HiGHS; the loser is stopped.

The pipeline (:mod:`mgc.solvers.ilp`) wins big where its reductions apply and can lose
where they do not (``benchmarks/results/exact_sample_*.md``). So that ``ilp`` is never much
slower than HiGHS on the plain assignment model, :func:`race` runs both at once:

* the pipeline in the calling thread;
* :class:`PlainRacer`: after :data:`RACE_DELAY` seconds (a pipeline that is done by then
  never starts it), a child forked by a server process (``python -m
  mgc.solvers._racer``, started once per process, in ``ilp``'s ``prepare`` for instances
  of at least :data:`PREPARE_FROM_NNZ` stored qualities) solves the plain assignment model
  (every target with a positive quality gets its y's, no reduction, no MIP start:
  ``build(instance, "assignment", reduce=False)``) on HiGHS with mgc's gaps
  (:data:`mgc.solvers.highs.DEFAULT_MIP_OPTIONS`) and the caller's HiGHS options.

Whichever *proves* its answer first wins and the other is stopped: the racer's process is
killed (HiGHS does not check its interrupt callbacks inside every step -- presolve or the
root LP of a large model can run for seconds without one -- so a thread could not be
stopped at once), the pipeline is interrupted through HiGHS's callbacks
(:func:`mgc.solvers.highs.cancelled_by`) and stops at its next step. A racer in a thread
was tried first and rejected for that reason, and because its callbacks compete with the
pipeline's for the GIL. Under a time limit both run to it
(or until one proves), and the result is the best incumbent of either with the smaller of
the two proven bounds. ``stats["winner"]`` names the side whose answer is returned
(``"pipeline"`` or ``"plain"``) and ``stats["plain"]`` what the racer did.

Cost. On two free cores the race costs the pipeline only the instance's copy to the
racer and the fork (milliseconds). When no core is free for it -- one core, or a machine
whose cores are busy with other work -- the racer runs at a lower priority
(:func:`racer_nice`): the pipeline keeps its share of the processor and the racer gets what
is left, so ``ilp`` then takes about the pipeline's time and the race protects little (with
equal priorities the race made the pipeline slower on a loaded machine than the racer
saved: ``benchmarks/results/exact_sample_equal_priority.md``). ``race=False`` in
:func:`mgc.solvers.ilp.ilp` turns the race off. One race runs at a time per process: a
second ``ilp`` started meanwhile in another thread runs its pipeline alone, and
``stats["plain"]["error"]`` says why (so does it when the server cannot start). The server
is started (not waited for) in ``ilp``'s ``prepare``, so it loads while the pipeline runs;
its standard error is /dev/null, so that a command's output closes when the command ends.

Determinism. Without a time limit both sides stop only at a proven optimum (relative gap
<= 1e-9), so status and objective do not depend on which side wins beyond that
tolerance; which of several optimal assignments is returned can (the winner is recorded).
When both have proved, the pipeline's answer is taken. Under a time limit, as for any
time-limited solve, the incumbent and the bound depend on the machine's speed.
"""

from __future__ import annotations

import atexit
import os
import threading
import time
from dataclasses import dataclass, replace
from typing import Any, Callable

import numpy as np

from mgc.instance import Instance
from mgc.objective import evaluate, value_upper
from mgc.result import OPTIMALITY_TOLERANCE, Result, Status, relative_gap
from mgc.solvers._deadline import _Worker
from mgc.solvers._messages import read_message, write_message
from mgc.solvers.highs import BackendAnswer, cancelled_by

__all__ = ["RACE_DELAY", "PlainRacer", "race"]

#: Seconds the pipeline runs alone before the racer starts: most small instances are
#: proven by then (by greedy's or the LP's bound), and the racer then costs nothing; a
#: delay is within the 50 ms the no-regression line of issue 21 allows.
RACE_DELAY = 0.02

#: Seconds past the time limit that a time-limited race waits for the racer's answer (it
#: stops at the limit too; its answer then still holds its incumbent and bound).
RACER_ANSWER_WAIT = 0.5

#: Seconds between checks of a stopped race while the racer waits for its server to load.
READY_POLL = 0.01

#: Seconds :meth:`PlainRacer.finish` waits for the server at each step before killing it.
FINISH_WAIT = 2.0

#: Below this many seconds left, the racer does not start a solve.
MIN_RACE_SECONDS = 0.05

#: How much "nicer" (lower scheduling priority) the racer runs than the pipeline when no
#: core is free for it (:func:`racer_nice`), and when one is.
BUSY_NICE = 10
FREE_NICE = 0


def racer_nice() -> int:
    """The racer's niceness: :data:`FREE_NICE` when a core is free for it -- this process
    may run on two or more cores (``os.sched_getaffinity``) and the one-minute load average
    leaves one of them idle (``load <= cores - 1``: the pipeline itself counts one) --
    else :data:`BUSY_NICE`, so that on one core or a busy machine the pipeline keeps its
    share of the processor (with equal priorities at load 6-8 on two cores the race cost
    the pipeline more than it saved: ``benchmarks/results/exact_sample_equal_priority.md``).
    Only the speed depends on it, never the answer of a solve without a time limit."""
    try:
        cores = len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover - not Linux
        cores = os.cpu_count() or 1
    try:
        load = os.getloadavg()[0]
    except OSError:  # pragma: no cover - no load average on this system
        load = float(cores)
    return FREE_NICE if cores >= 2 and load <= cores - 1 else BUSY_NICE


@dataclass
class PlainAnswer:
    """What the racer got: HiGHS's answer on the plain model and its assignment."""

    answer: BackendAnswer
    assignment: np.ndarray | None
    objective: float | None
    started: float           # seconds after the race began
    seconds: float           # model build + solve


#: Instances with at least this many stored qualities start the racer's server in
#: ``ilp``'s ``prepare`` (before the clock, once per process); smaller ones almost always
#: finish within :data:`RACE_DELAY`, and a racer needed there starts the server itself.
PREPARE_FROM_NNZ = 2000


class _Server(_Worker):
    """One ``python -m mgc.solvers._racer`` process, started once and reused (one race at
    a time: :attr:`busy`)."""

    def __init__(self) -> None:
        # its own session: a Ctrl-C at the terminal reaches the caller alone, which stops
        # the race; the server ends when its standard input closes. Quiet: it reports
        # through its answers, and holds none of the caller's output open.
        super().__init__("mgc.solvers._racer", new_session=True, quiet=True)
        self.busy = threading.Lock()


_SERVER: _Server | None = None
_SERVER_LOCK = threading.Lock()


def _server() -> _Server:
    """The racer's server (started now if it is not running)."""
    global _SERVER
    with _SERVER_LOCK:
        if _SERVER is None or not _SERVER.alive():
            if _SERVER is None:
                atexit.register(_stop_server)
            else:
                _SERVER.kill()  # (reaps it and closes its pipes)
            _SERVER = _Server()
        return _SERVER


def _stop_server() -> None:
    global _SERVER
    with _SERVER_LOCK:
        if _SERVER is not None:
            _SERVER.kill()
            _SERVER = None


def prepare(instance: Instance, options: dict[str, Any]) -> None:
    """Start the racer's server before the clock of a solve that races (``ilp``'s
    ``prepare``); nothing for small instances (:data:`PREPARE_FROM_NNZ`)."""
    if options.get("race", True) and options.get("fixing", True) \
            and instance.nnz >= PREPARE_FROM_NNZ:
        try:
            _server()  # started, not waited for: it loads while the pipeline runs
        except OSError:  # no process can be started here: ilp races without a racer
            pass


class PlainRacer:
    """Plain HiGHS in a child of the racer's server (see the module docstring), asked
    for from a thread after :data:`RACE_DELAY` seconds."""

    def __init__(self, instance: Instance, time_limit: float | None,
                 options: dict[str, Any] | None, delay: float | None = None) -> None:
        self.instance = instance
        self.time_limit = time_limit
        self.options = options
        self.delay = RACE_DELAY if delay is None else delay
        self.stop = threading.Event()     # set when the pipeline is done: the racer stops
        self.proved = threading.Event()   # set when plain HiGHS proved its optimum
        self.answer: PlainAnswer | None = None
        self.error: str | None = None
        self.state = "waiting"
        self.server: _Server | None = None
        self._sent = threading.Event()    # a solve request is with the server
        self._write = threading.Lock()
        self.t0 = time.perf_counter()
        self.thread = threading.Thread(target=self._run, name="mgc-race-plain", daemon=True)

    def start(self) -> "PlainRacer":
        self.t0 = time.perf_counter()
        self.thread.start()
        return self

    def _left(self) -> float | None:
        if self.time_limit is None:
            return None
        return self.time_limit - (time.perf_counter() - self.t0)

    def _run(self) -> None:
        server = None
        try:
            if self.stop.wait(self.delay):
                return
            server = _server()
            if not server.busy.acquire(blocking=False):
                self.error = "the racer's server is busy with another solve"
                server = None
                return
            while not server.wait_ready(READY_POLL):  # (a stopped race stops waiting)
                if self.stop.is_set():
                    return
                if not server.alive():
                    self.error = "the racer's server did not start"
                    return
            left = self._left()
            if self.stop.is_set() or (left is not None and left < MIN_RACE_SECONDS):
                return
            self.state = "solving"
            started = time.perf_counter()
            with self._write:
                if self.stop.is_set():
                    return
                write_message(server.process.stdin,
                              ("solve", self.instance, left, self.options, racer_nice()))
                self.server = server
                self._sent.set()
            message = read_message(server.process.stdout)  # ("answer", out) or ("stopped",)
            if message is None:
                raise RuntimeError("the racer's server ended")
            if message[0] != "answer":
                return
            out = message[1]
            if "error" in out:
                self.error = out["error"]
                return
            ans, s = out["answer"], out["s"]
            assignment = objective = None
            if s is not None:
                offsets = self.instance.offsets
                assignment = np.array([int(np.argmax(s[offsets[j]:offsets[j + 1]]))
                                       for j in range(self.instance.n_robots)], dtype=np.int64)
                objective = evaluate(self.instance, assignment)
            self.answer = PlainAnswer(ans, assignment, objective, started - self.t0,
                                      out["seconds"])
            if ans.finished and objective is not None and ans.dual_bound is not None \
                    and relative_gap(objective, max(ans.dual_bound, objective)) \
                    <= OPTIMALITY_TOLERANCE:
                self.proved.set()
        except BaseException as exc:  # noqa: BLE001 - reported with the result, never lost
            self.error = f"{type(exc).__name__}: {exc}"
            if server is not None:
                server.kill()  # in an unknown state: the next race starts a new one
        finally:
            self.state = "done"
            if server is not None:
                server.busy.release()

    def finish(self) -> None:
        """Stop the racer: its child is killed by the server (HiGHS need not reach an
        interrupt check), and its thread reads the last message and ends. Bounded: a
        server that does not answer within :data:`FINISH_WAIT` seconds is killed (the next
        race starts a new one)."""
        self.stop.set()
        if not self._write.acquire(timeout=FINISH_WAIT):
            # the request is still being written to a server that does not read it
            self._kill_server()
            self._write.acquire()
        try:
            sent = self._sent.is_set()
            if sent and self.state == "solving" and self.server is not None:
                try:
                    write_message(self.server.process.stdin, ("stop",))
                except (OSError, ValueError):
                    pass
        finally:
            self._write.release()
        if not sent:  # it sends nothing now; a thread waiting for the server ends by itself
            return
        self.thread.join(FINISH_WAIT)
        if self.thread.is_alive():
            self._kill_server()
            self.thread.join(FINISH_WAIT)

    def _kill_server(self) -> None:
        with _SERVER_LOCK:
            if _SERVER is not None:
                _SERVER.kill()  # (its pipes close: the racer's thread reads or writes no more)

    def summary(self) -> dict[str, Any]:
        out: dict[str, Any] = {"state": "ran" if self._sent.is_set() else "not started"}
        if self.error is not None:
            out["error"] = self.error
        if self.answer is not None:
            a = self.answer.answer
            out.update({"raw_status": a.raw_status, "objective": self.answer.objective,
                        "bound": a.dual_bound, "started": self.answer.started,
                        "seconds": self.answer.seconds, "nodes": a.stats.get("nodes"),
                        "proved": self.proved.is_set()})
        return out


def race(instance: Instance, pipeline: Callable[[], Result], *, time_limit: float | None,
         options: dict[str, Any] | None, delay: float | None = None) -> Result:
    """``pipeline()`` raced against plain HiGHS (module docstring); the combined Result."""
    t0 = time.perf_counter()
    racer = PlainRacer(instance, time_limit, options, delay).start()
    try:
        with cancelled_by(racer.proved):
            mine = pipeline()
        if mine.status is not Status.OPTIMAL and not racer.proved.is_set() \
                and time_limit is not None and racer.state == "solving":
            # The pipeline stopped short at its limit: the racer, at its own limit by then
            # or soon, still gives its incumbent and bound (or proves the optimum first).
            left = time_limit - (time.perf_counter() - t0)
            racer.thread.join(max(0.0, left) + RACER_ANSWER_WAIT)
    finally:
        racer.finish()
    return _combine(instance, mine, racer, time.perf_counter() - t0)


def _combine(instance: Instance, mine: Result, racer: PlainRacer, seconds: float) -> Result:
    """The pipeline's result, or plain HiGHS's where it proved first or did better."""
    stats = dict(mine.stats)
    stats["plain"] = racer.summary()
    plain = racer.answer
    if mine.status is Status.OPTIMAL or plain is None or plain.assignment is None \
            and plain.answer.dual_bound is None:
        stats["winner"] = "pipeline"
        return replace(mine, seconds=seconds, stats=stats)
    objective, assignment, certificate = mine.objective, mine.assignment, mine.certificate
    winner = "pipeline"
    if plain.objective is not None and plain.objective > objective:
        objective, assignment = plain.objective, tuple(int(a) for a in plain.assignment)
        winner = "plain"
    bound, bound_from = mine.bound, stats.get("bound_from")
    plain_bound = plain.answer.dual_bound
    if plain_bound is not None and (bound is None or plain_bound < bound):
        bound, bound_from, certificate = plain_bound, "branch-and-bound", None
        stats["bound_certified"] = False
        if winner == "pipeline" and racer.proved.is_set():
            winner = "plain"  # the pipeline's incumbent, proven optimal by plain HiGHS
    if bound is not None and bound < objective:
        bound = value_upper(instance, objective)  # within HiGHS's tolerance (as in ilp)
    stats["bound_from"] = bound_from
    stats["winner"] = winner
    gap = relative_gap(objective, bound) if bound is not None else None
    if gap is not None and gap <= OPTIMALITY_TOLERANCE:
        status, limit = Status.OPTIMAL, None
        message = (f"optimal: plain HiGHS proved it first ({plain.answer.raw_status}); "
                   "the pipeline was stopped" if racer.proved.is_set() else
                   f"optimal: proven by the {bound_from} bound")
    else:
        status, limit = mine.status, mine.limit
        message = mine.message + ("; plain HiGHS (raced) " + plain.answer.raw_status)
    return replace(mine, status=status, objective=objective, assignment=assignment,
                   bound=bound, seconds=seconds, message=message, limit=limit, stats=stats,
                   certificate=certificate)
