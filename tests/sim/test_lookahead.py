"""Lookahead: the horizon's instance is the sum of its rounds, its plan flies the first round,
h = 1 is the method itself, the bound holds, and sizes are checked before work (issue 24)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import mgc
from mgc.errors import InvalidArgumentError
from mgc.objective import evaluate
from mgc.sim import Simulation, SimulationConfig, simulate
from mgc.sim.lookahead import (LookaheadPlanner, check_sequences, grow_tree, horizon_instance,
                               solver_planner)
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
    doc["rounds"] = [{k: ({a: b for a, b in v.items() if "seconds" not in a}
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
