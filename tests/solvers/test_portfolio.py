"""The race behind ``ilp`` (mgc.solvers.portfolio): plain HiGHS against the pipeline."""

from __future__ import annotations

import threading
import time
from pathlib import Path

import numpy as np
import pytest

import mgc
from mgc.result import OPTIMALITY_TOLERANCE
from mgc.solvers import portfolio
from mgc.solvers.formulation import build
from mgc.solvers.highs import cancelled, cancelled_by, solve_highs
from mgc.verify import verify

LIBRARY = "instances/geometric/dense-k20-m9-n200.json.gz"


def _stalled_pipeline(inst: mgc.Instance, seconds: float = 30.0):
    """A pipeline that finds greedy's answer and then waits to be cancelled (or gives up)."""

    def run() -> mgc.Result:
        g = mgc.solve(inst, method="greedy")
        end = time.monotonic() + seconds
        while not cancelled() and time.monotonic() < end:
            time.sleep(0.005)
        return mgc.Result(method="ilp", status=mgc.Status.FEASIBLE, objective=g.objective,
                          assignment=g.assignment, bound=g.bound, limit="interrupt",
                          message="stalled", stats={"bound_from": "greedy"},
                          certificate=g.certificate)

    return run


def test_raced_and_unraced_ilp_agree_on_the_optimum():
    inst = mgc.load(LIBRARY)
    raced = mgc.solve(inst, method="ilp")
    alone = mgc.solve(inst, method="ilp", race=False)
    assert raced.status is alone.status is mgc.Status.OPTIMAL
    assert abs(raced.objective - alone.objective) <= OPTIMALITY_TOLERANCE * alone.objective
    assert raced.stats["winner"] in ("pipeline", "plain")
    assert "winner" not in alone.stats
    assert raced.bound >= raced.objective


def test_plain_highs_wins_when_the_pipeline_stalls():
    """The racer proves the optimum, the stalled pipeline is cancelled, and the result is
    plain HiGHS's: optimal, with its branch-and-bound bound (not certified)."""
    inst = mgc.load(LIBRARY)
    ref = mgc.solve(inst, method="ilp", race=False)
    t0 = time.perf_counter()
    r = portfolio.race(inst, _stalled_pipeline(inst), time_limit=None, options=None)
    assert time.perf_counter() - t0 < 25.0  # not the stalled pipeline's 30 s
    assert r.status is mgc.Status.OPTIMAL
    assert r.stats["winner"] == "plain" and r.stats["plain"]["proved"]
    assert r.stats["bound_from"] == "branch-and-bound" and r.stats["bound_certified"] is False
    assert abs(r.objective - ref.objective) <= OPTIMALITY_TOLERANCE * ref.objective
    assert r.objective == mgc.evaluate(inst, r.assignment)
    assert r.certificate is None
    # mgc verify proves it (by its own exact re-solve: the bound is HiGHS's, not certified)
    report = verify(inst, r.replace(method="ilp"))
    assert report.ok, [c for c in report.checks if c.passed is False]


def test_a_quick_pipeline_never_starts_the_racer(monkeypatch):
    """A pipeline done within RACE_DELAY (here made long, so that a loaded machine cannot
    make the tiny pipeline late) never starts the racer."""
    monkeypatch.setattr(portfolio, "RACE_DELAY", 30.0)
    inst = mgc.Instance.from_covers([[{0: 1.0}, {1: 2.0}], [{1: 1.0}]], n_targets=2)
    r = mgc.solve(inst, method="ilp")
    assert r.status is mgc.Status.OPTIMAL
    assert r.stats["winner"] == "pipeline"
    assert r.stats["plain"]["state"] == "not started"


def _exiting(pid: str) -> bool:
    """Process ``pid`` is gone, a zombie, exiting (PF_EXITING) or has SIGKILL pending."""
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
        status = Path(f"/proc/{pid}/status").read_text()
    except OSError:
        return True
    fields = stat.rsplit(")", 1)[1].split()
    state, flags = fields[0], int(fields[6])
    pending = [int(line.split()[1], 16) for line in status.splitlines()
               if line.startswith(("SigPnd:", "ShdPnd:"))]
    return state in "ZX" or bool(flags & 0x4) or any(m & (1 << (9 - 1)) for m in pending)


def test_the_racer_is_stopped_when_the_pipeline_wins():
    """Its thread has ended and the server's child is killed when ilp returns (exiting or
    gone: the server answers the stop without waiting for it to exit), then reaped."""
    inst = mgc.load(LIBRARY)
    r = mgc.solve(inst, method="ilp")
    assert r.status is mgc.Status.OPTIMAL and r.stats["plain"]["state"] == "ran"
    assert not [t for t in threading.enumerate() if t.name == "mgc-race-plain"]
    server = portfolio._server()
    children = Path(f"/proc/{server.process.pid}/task/{server.process.pid}/children")
    if children.exists():  # Linux
        assert all(_exiting(pid) for pid in children.read_text().split())
        end = time.monotonic() + 10.0
        while children.read_text().split() and time.monotonic() < end:
            time.sleep(0.01)
        assert children.read_text().split() == []


def test_a_time_limited_race_keeps_the_best_incumbent_and_the_smaller_bound():
    """Both sides stop at the limit: the incumbent is the better one, the bound the
    smaller proven one, and the status follows the gap."""
    inst = mgc.load(LIBRARY)
    opt = mgc.solve(inst, method="ilp", race=False).objective
    r = portfolio.race(inst, _stalled_pipeline(inst, seconds=0.6), time_limit=0.6,
                       options={"mip_heuristic_effort": 0.0})
    g = mgc.solve(inst, method="greedy")
    assert r.objective >= g.objective
    assert r.objective <= opt * (1 + OPTIMALITY_TOLERANCE)
    assert r.bound >= opt * (1 - OPTIMALITY_TOLERANCE)
    assert r.bound <= g.bound
    if r.status is not mgc.Status.OPTIMAL:
        assert r.status is mgc.Status.FEASIBLE and r.limit is not None


def test_cancelled_by_interrupts_a_highs_solve_in_another_thread():
    rng = np.random.default_rng(3)
    covers = [[{int(t): float(rng.uniform(0.1, 1)) for t in rng.choice(300, 40, replace=False)}
               for _ in range(9)] for _ in range(40)]
    inst = mgc.Instance.from_covers(covers, n_targets=300)
    form = build(inst, "assignment", reduce=False)
    stop = threading.Event()
    out = {}

    def solve():
        with cancelled_by(stop):
            out["answer"] = solve_highs(form, integer=True)

    thread = threading.Thread(target=solve)
    thread.start()
    time.sleep(0.3)
    t0 = time.perf_counter()
    stop.set()
    thread.join(60.0)  # HiGHS checks its callbacks between steps (its root LP has none)
    assert not thread.is_alive()
    if not out["answer"].finished:  # (a fast machine may have solved it already)
        assert out["answer"].raw_status in ("kInterrupt", "kHighsInterrupt")
    assert time.perf_counter() - t0 < 60.0


@pytest.mark.parametrize("seed", range(3))
def test_raced_ilp_matches_brute_force_on_small_instances(seed):
    from mgc.generators import random_instance

    inst = random_instance(4, 3, 12, rng=seed)
    bf = mgc.solve(inst, method="brute-force")
    r = mgc.solve(inst, method="ilp")
    assert r.status is mgc.Status.OPTIMAL
    assert abs(r.objective - bf.objective) <= 1e-9 * max(1.0, bf.objective)


@pytest.mark.slow
def test_a_racer_server_that_ended_is_replaced_without_leaking_its_pipes(resource_warnings):
    """Issue 21: no unclosed pipe or unreaped process is left when the server dies."""
    old = portfolio._server().process
    old.kill()
    old.wait()
    inst = mgc.load(LIBRARY)

    def again():
        assert portfolio._server().process is not old  # (also what ilp's prepare does)
        r = mgc.solve(inst, method="ilp")
        assert r.status is mgc.Status.OPTIMAL

    assert resource_warnings(again) == []
    assert old.stdin.closed and old.stdout.closed


@pytest.mark.parametrize("load, cores, nice", [(0.3, 2, portfolio.FREE_NICE),
                                               (1.0, 2, portfolio.FREE_NICE),
                                               (1.5, 2, portfolio.BUSY_NICE),
                                               (6.0, 2, portfolio.BUSY_NICE),
                                               (0.0, 1, portfolio.BUSY_NICE)])
def test_the_racer_yields_the_processor_unless_a_core_is_free(monkeypatch, load, cores, nice):
    monkeypatch.setattr(portfolio.os, "getloadavg", lambda: (load, load, load))
    monkeypatch.setattr(portfolio.os, "sched_getaffinity", lambda pid: set(range(cores)))
    assert portfolio.racer_nice() == nice
