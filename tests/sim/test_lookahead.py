"""Lookahead: the horizon's instance is the sum of its rounds, its plan flies the first round,
h = 1 is the method itself, the bound holds, and sizes are checked before work (issue 24)."""

from __future__ import annotations

import dataclasses
import itertools
import math
import time

import numpy as np
import pytest

import mgc
from mgc.errors import InvalidArgumentError
from mgc.objective import evaluate
from mgc.sim import Simulation, SimulationConfig, simulate
from mgc.sim import lookahead
from mgc.sim.lookahead import (MIN_SOLVE_SECONDS, LookaheadPlanner, check_sequences, grow_tree,
                               horizon_instance, solver_planner)
from mgc.sim.planners import Planner, SolverPlanner


class Capture(Planner):
    """Greedy on the round, keeping every Round it was asked to plan."""

    name = "capture"

    def __init__(self):
        self.inner = SolverPlanner("greedy")
        self.rounds = []

    def plan(self, instance, cands, rng):
        return self.inner.plan(instance, cands, rng)

    def plan_round(self, now):
        self.rounds.append(now)
        return super().plan_round(now)


@pytest.fixture(scope="module")
def a_round():
    cfg = SimulationConfig.from_dict(dict(robots=2, targets=15, rounds=3, seed=5,
                                          max_target_speed=0.75))
    cap = Capture()
    Simulation(cfg, planner=cap).run()
    return cap.rounds[-1]


def _strip(doc):
    doc = {**doc, "summary": {k: v for k, v in doc["summary"].items() if "seconds" not in k}}
    # the method's limit is the budget less the build's seconds: a timing too
    doc["rounds"] = [{k: ({a: b for a, b in v.items()
                           if "seconds" not in a and a != "solver_time_limit"}
                          if k == "planner_stats" else v)
                      for k, v in r.items() if "seconds" not in k} for r in doc["rounds"]]
    return doc


def test_horizon_one_is_the_method_itself():
    base = dict(robots=3, targets=12, rounds=3, seed=2)
    plain = simulate(**base).to_dict()
    assert type(solver_planner("greedy", None)) is SolverPlanner
    same = simulate(**base, horizon=1).to_dict()
    assert _strip(plain) == _strip(same)


def test_the_horizon_instance_is_the_sum_of_its_rounds(a_round):
    now = a_round
    tree = grow_tree(now, 2)
    k, m = now.robots.k, now.primitives.m
    assert tree.sequences.offsets[-1] <= k * m * m
    planner = LookaheadPlanner("greedy", horizon=2, discount=0.5)
    plan = planner.plan_round(now)
    # rebuild the levels the planner used and check F = sum_r discount^r f_r on every plan
    from mgc.sim.lookahead import _level_instance, _targets

    positions, weights = _targets(now, 2)
    base = np.ones(positions.shape[1]) if weights is None else weights
    S = now.times.size
    levels = [_level_instance(now, tree.levels[r], positions[r * S:(r + 1) * S], base, 0.5 ** r)
              for r in range(2)]
    inst = horizon_instance(tree, levels)
    assert inst.n_targets == 2 * levels[0].n_targets
    rng = np.random.default_rng(1)
    seq_off = tree.sequences.offsets
    for _ in range(20):
        a = np.floor(rng.random(k) * np.diff(seq_off)).astype(int)
        leaves = seq_off[:-1] + a
        parts = []
        for r in range(2):
            rows = tree.ancestors[r][leaves]
            own = rows - tree.levels[r].offsets[:-1]
            parts.append(evaluate(levels[r], own))
        assert evaluate(inst, a) == pytest.approx(sum(parts), rel=1e-12, abs=1e-15)
    assert plan.stats["horizon"] == 2 and plan.stats["sequences"] == inst.n_candidates
    assert plan.stats["horizon_bound"] >= plan.stats["horizon_objective"] - 1e-12
    assert 0 <= plan.assignment.min() and (plan.assignment < now.candidates.counts()).all()
    # the plan's numbers are the round's: its value and B(w), a bound on the round's optimum
    opt = mgc.solve(now.instance, method="ilp")
    assert plan.objective == pytest.approx(evaluate(now.instance, plan.assignment))
    assert plan.bound >= opt.objective - 1e-9


def test_exact_lookahead_is_the_best_sequence_plan(a_round):
    now = a_round
    ilp = LookaheadPlanner("ilp", horizon=2).plan_round(now)
    brute = LookaheadPlanner("brute-force", horizon=2).plan_round(now)
    assert ilp.stats["horizon_status"] == "optimal"
    assert ilp.stats["horizon_objective"] == pytest.approx(brute.stats["horizon_objective"],
                                                           rel=1e-9)
    assert ilp.stats["horizon_gap"] == pytest.approx(0.0, abs=1e-9)
    greedy = LookaheadPlanner("greedy", horizon=2).plan_round(now)
    assert greedy.stats["horizon_objective"] >= ilp.stats["horizon_objective"] / 2 - 1e-12
    assert greedy.stats["horizon_bound"] >= ilp.stats["horizon_objective"] - 1e-9


def test_a_beam_keeps_the_best_nodes_and_the_stay(a_round):
    now = a_round
    full = grow_tree(now, 2)
    scores = []

    def score(r, nodes, parents):
        s = np.arange(nodes.paths.shape[0], dtype=float)  # later rows score higher
        scores.append(s)
        return s

    tree = grow_tree(now, 2, beam=2, score=score)
    first = now.candidates
    kept = np.unique(tree.ancestors[0])
    for j in range(now.robots.k):
        lo, hi = first.offsets[j], first.offsets[j + 1]
        mine = kept[(kept >= lo) & (kept < hi)]
        want = sorted({lo + first.stay[j], hi - 1, hi - 2})
        assert mine.tolist() == want
    assert tree.sequences.offsets[-1] < full.sequences.offsets[-1]
    plan = LookaheadPlanner("greedy", horizon=2, beam=2).plan_round(now)
    assert plan.stats["beam"] == 2


def test_sizes_and_bad_combinations_are_refused_before_work():
    assert check_sequences(8, 9, 2, None) == 8 * 81
    assert check_sequences(8, 9, 3, 5) == 8 * 45
    with pytest.raises(InvalidArgumentError, match="horizon"):
        check_sequences(100, 9, 5, None)
    with pytest.raises(InvalidArgumentError, match="horizon"):
        solver_planner("distributed-greedy", None, horizon=2)
    with pytest.raises(InvalidArgumentError, match="horizon"):
        SimulationConfig.from_dict({"horizon": 0})
    with pytest.raises(InvalidArgumentError, match="discount"):
        SimulationConfig.from_dict({"horizon": 2, "discount": 0.0})


def test_lookahead_in_the_loop_is_deterministic_and_records_the_horizon():
    base = dict(robots=2, targets=10, rounds=3, seed=1, horizon=2, belief="grid")
    a, b = simulate(**base).to_dict(), simulate(**base).to_dict()
    assert _strip(a) == _strip(b)
    r0 = a["rounds"][0]
    assert a["config"]["horizon"] == 2
    assert r0["planner_stats"]["horizon"] == 2 and r0["planner_status"] == "approximate"
    assert r0["planner_stats"]["horizon_bound"] >= r0["planner_stats"]["horizon_objective"] - 1e-12


def test_the_same_targets_for_every_horizon():
    """Common random numbers: a lookahead trial sees the targets a plain one does."""
    base = dict(robots=2, targets=10, rounds=2, seed=7)
    plain = Simulation(SimulationConfig.from_dict(base)).run(record_paths=True)
    ahead = Simulation(SimulationConfig.from_dict({**base, "horizon": 2})).run(record_paths=True)
    assert np.array_equal(plain.target_paths, ahead.target_paths)


def test_itertools_brute_force_agrees_on_a_tiny_tree(a_round):
    """The horizon's optimum by enumerating sequence pairs directly."""
    now = a_round
    plan = LookaheadPlanner("ilp", horizon=2).plan_round(now)
    from mgc.sim.lookahead import _level_instance, _targets

    tree = grow_tree(now, 2)
    positions, weights = _targets(now, 2)
    base = np.ones(positions.shape[1]) if weights is None else weights
    S = now.times.size
    levels = [_level_instance(now, tree.levels[r], positions[r * S:(r + 1) * S], base, 1.0)
              for r in range(2)]
    off = tree.sequences.offsets
    best = 0.0
    for a in itertools.product(*[range(int(off[j + 1] - off[j])) for j in range(now.robots.k)]):
        leaves = off[:-1] + np.array(a)
        v = sum(evaluate(levels[r], tree.ancestors[r][leaves] - tree.levels[r].offsets[:-1])
                for r in range(2))
        best = max(best, v)
    assert plan.stats["horizon_objective"] == pytest.approx(best, rel=1e-9)


def _spy(planner, monkeypatch):
    """Record every (method, time_limit) the planner's solver is called with."""
    calls = []
    real = planner.solver._solve

    def solve(inst, *, method, time_limit=None, **kw):
        calls.append((method, time_limit))
        return real(inst, method=method, time_limit=time_limit, **kw)

    monkeypatch.setattr(planner.solver, "_solve", solve)
    return calls


def test_the_method_gets_what_the_build_left_of_the_budget(a_round, monkeypatch):
    planner = LookaheadPlanner("ilp", horizon=2, time_limit=30.0)
    calls = _spy(planner, monkeypatch)
    plan = planner.plan_round(a_round)
    st = plan.stats
    assert calls == [("ilp", st["solver_time_limit"])]
    assert st["solver_time_limit"] == 30.0 - st["build_seconds"]
    assert 0 < st["solver_time_limit"] < 30.0 and st["budget"] == 30.0
    assert st["fallback"] is None and st["horizon_method"] == "ilp"
    assert st["horizon_status"] == "optimal" and st["horizon_gap"] == pytest.approx(0, abs=1e-9)
    # without a budget the method has no limit, and the plan is the same (ilp's optimum)
    free = LookaheadPlanner("ilp", horizon=2)
    free_calls = _spy(free, monkeypatch)
    same = free.plan_round(a_round)
    assert free_calls == [("ilp", None)] and same.stats["solver_time_limit"] is None
    assert same.stats["budget"] is None
    assert np.array_equal(same.assignment, plan.assignment)


def test_a_build_that_spends_the_budget_falls_back_to_greedy(a_round, monkeypatch):
    """The build made slower than the budget (a sleep: at least that long): no limit <= 0
    reaches the method; greedy plans the horizon, its gap known, the round says why."""
    real = lookahead.horizon_instance

    def slow(tree, levels):
        time.sleep(0.05)
        return real(tree, levels)

    monkeypatch.setattr(lookahead, "horizon_instance", slow)
    budget = 0.05 + MIN_SOLVE_SECONDS / 2
    planner = LookaheadPlanner("ilp", horizon=2, time_limit=budget)
    calls = _spy(planner, monkeypatch)
    plan = planner.plan_round(a_round)
    st = plan.stats
    assert st["build_seconds"] >= 0.05 > budget - MIN_SOLVE_SECONDS
    assert calls == [("greedy", None)]  # ilp never asked with what was left
    assert st["fallback"] and "budget" in st["fallback"] and st["horizon_method"] == "greedy"
    assert st["solver_time_limit"] is None and st["budget"] == budget
    assert st["horizon_bound"] >= st["horizon_objective"] - 1e-12
    assert st["horizon_gap"] is not None and 0 <= st["horizon_gap"] <= 0.5 + 1e-12
    assert plan.message.startswith("greedy (")
    # the plan is greedy's over the horizon, bit for bit
    greedy = LookaheadPlanner("greedy", horizon=2).plan_round(a_round)
    assert np.array_equal(plan.assignment, greedy.assignment)
    assert st["horizon_objective"] == greedy.stats["horizon_objective"]
    # a budget below the least solve falls back whatever the build took (no sleep needed)
    monkeypatch.setattr(lookahead, "horizon_instance", real)
    tiny = LookaheadPlanner("ilp", horizon=2, time_limit=MIN_SOLVE_SECONDS / 2)
    assert tiny.plan_round(a_round).stats["horizon_method"] == "greedy"


def test_no_assignment_within_the_limit_falls_back_to_greedy(a_round, monkeypatch):
    planner = LookaheadPlanner("ilp", horizon=2, time_limit=30.0)
    real = planner.solver._solve

    def none_from_ilp(inst, *, method, **kw):
        res = real(inst, method=method, **kw)
        return dataclasses.replace(res, assignment=None) if method == "ilp" else res

    monkeypatch.setattr(planner.solver, "_solve", none_from_ilp)
    st = planner.plan_round(a_round).stats
    assert st["horizon_method"] == "greedy" and "no assignment" in st["fallback"]
    assert 0 < st["solver_time_limit"] < 30.0
    # without a budget no limit can be blamed: the error stands
    free = LookaheadPlanner("ilp", horizon=2)
    monkeypatch.setattr(free.solver, "_solve", none_from_ilp)
    with pytest.raises(InvalidArgumentError, match="no assignment"):
        free.plan_round(a_round)


def test_a_budgeted_lookahead_is_deterministic_with_common_random_numbers():
    base = dict(robots=2, targets=10, rounds=2, seed=3, planner="ilp", horizon=2,
                time_limit=60.0)
    a, b = simulate(**base).to_dict(), simulate(**base).to_dict()
    assert _strip(a) == _strip(b)
    st = [r["planner_stats"] for r in a["rounds"]]
    assert all(s["fallback"] is None and s["budget"] == 60.0 for s in st)
    unlimited = {k: v for k, v in base.items() if k != "time_limit"}
    c = simulate(**unlimited).to_dict()
    assert [r["tracked"] for r in a["rounds"]] == [r["tracked"] for r in c["rounds"]]
    plain = Simulation(SimulationConfig.from_dict({**base, "horizon": 1})).run(record_paths=True)
    ahead = Simulation(SimulationConfig.from_dict(base)).run(record_paths=True)
    assert np.array_equal(plain.target_paths, ahead.target_paths)


@pytest.mark.parametrize("bad", [0, 0.0, -1.0, math.nan, math.inf, True, "1"])
def test_a_bad_budget_is_refused(bad):
    with pytest.raises(InvalidArgumentError, match="time_limit"):
        LookaheadPlanner("ilp", horizon=2, time_limit=bad)
    with pytest.raises(InvalidArgumentError, match="time_limit"):
        SimulationConfig.from_dict({"planner": "ilp", "horizon": 2, "time_limit": bad})
