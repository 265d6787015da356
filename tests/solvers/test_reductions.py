"""Structure reductions (dominated candidates, components, interchangeable robots) and the
ILP with each of them: cross-checked against brute force and the un-reduced ILP on
instances built to trigger each reduction (identical robots in shuffled order, disconnected
blocks, dominated and equal candidates, ties)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import mgc
from mgc.objective import coverage
from mgc.result import OPTIMALITY_TOLERANCE, status_problems
from mgc.solvers.formulation import build, model_nonzeros
from mgc.solvers.ilp import choose_formulation
from mgc.solvers.reductions import (Aggregation, components, dominators, interchangeable, outline,
                                    split, undominated)
from mgc.testing import instances

OFF = {"dominance": False, "components": False, "aggregate": False, "incumbents": False,
       "formulation": "assignment"}


def _covers(inst: mgc.Instance) -> list[list[dict[int, float]]]:
    out = []
    for j in range(inst.n_robots):
        rows = []
        for x in range(inst.n_trajectories(j)):
            t, q = inst.trajectory(j, x)
            rows.append({int(a): float(b) for a, b in zip(t, q)})
        out.append(rows)
    return out


@st.composite
def structured(draw, max_robots: int = 4) -> mgc.Instance:
    """An instance with some of: copies of a robot (candidates shuffled), a dominated or an
    equal copy of a candidate, and a second block of robots on disjoint targets."""
    base = draw(instances(robots=(1, 3), trajectories=(1, 3), targets=(1, 5)))
    robots = _covers(base)
    n = base.n_targets
    if draw(st.booleans()):  # interchangeable robots
        j = draw(st.integers(0, len(robots) - 1))
        for _ in range(draw(st.integers(1, 2))):
            robots.append(draw(st.permutations(robots[j])))
    if draw(st.booleans()):  # a dominated (or equal) candidate
        j = draw(st.integers(0, len(robots) - 1))
        x = draw(st.integers(0, len(robots[j]) - 1))
        factor = draw(st.sampled_from([1.0, 0.5, 0.0]))
        robots[j] = robots[j] + [{t: q * factor for t, q in robots[j][x].items()}]
    if draw(st.booleans()):  # a second component on targets n..2n-1
        other = _covers(draw(instances(robots=(1, 2), trajectories=(1, 3), targets=(n, n))))
        robots += [[{t + n: q for t, q in row.items()} for row in rob] for rob in other]
        n *= 2
    robots = robots[: max_robots + 2]
    return mgc.Instance.from_covers(robots, n_targets=n)


def _naive_undominated(inst: mgc.Instance) -> np.ndarray:
    Q = inst.qualities.toarray()
    keep = np.ones(inst.n_candidates, dtype=bool)
    off = inst.offsets
    for j in range(inst.n_robots):
        for a in range(off[j], off[j + 1]):
            for b in range(off[j], off[j + 1]):
                if a != b and np.all(Q[a] <= Q[b]) and (np.any(Q[a] < Q[b]) or b < a):
                    keep[a] = False
    return keep


@given(structured())
def test_undominated_matches_the_definition_and_keeps_the_optimum(inst):
    keep, rep = dominators(inst)
    assert keep.tolist() == undominated(inst).tolist() == _naive_undominated(inst).tolist()
    Q = inst.qualities.toarray()
    assert keep[rep].all() and (inst.robot_of[rep] == inst.robot_of).all()
    assert (Q[rep] >= Q).all()
    sub, kept = inst.restrict(keep)  # every robot keeps one (restrict raises otherwise)
    opt = mgc.solve(inst, method="brute-force").objective
    assert mgc.solve(sub, method="brute-force").objective == pytest.approx(opt, abs=1e-12)


def test_equal_candidates_keep_the_first_and_dominated_ones_go():
    inst = mgc.Instance.from_covers(
        [[{0: 1.0}, {0: 1.0, 1: 0.5}, {0: 1.0, 1: 0.5}, {0: 0.5, 1: 0.5}, {}], [{}, {}]],
        n_targets=2)
    assert undominated(inst).tolist() == [False, True, False, False, False, True, False]


@given(structured())
def test_components_share_no_target_and_values_add_up(inst):
    groups = components(inst)
    assert sorted(np.concatenate(groups).tolist()) == list(range(inst.n_robots))
    seen = {}
    for g, robots in enumerate(groups):
        for j in robots:
            for c in range(inst.offsets[j], inst.offsets[j + 1]):
                lo, hi = inst.indptr[c], inst.indptr[c + 1]
                for t in inst.indices[lo:hi][inst.data[lo:hi] > 0]:
                    assert seen.setdefault(int(t), g) == g
    parts = split(inst, groups)
    rng = np.random.default_rng(0)
    for _ in range(5):
        a = np.array([rng.integers(m) for m in inst.trajectory_counts])
        total = sum(mgc.evaluate(p.instance, a[p.robots]) for p in parts)
        assert total == pytest.approx(mgc.evaluate(inst, a), rel=1e-12, abs=1e-12)


@given(structured())
def test_outline_is_what_split_builds(inst):
    """Each component's targets, stored qualities and candidates without building its
    instance; a component's value is the sum of the whole coverage over its targets, bit
    for bit (what ilp's per-component MIPs use to skip the closed ones)."""
    groups = components(inst)
    shape = outline(inst, groups)
    parts = split(inst, groups)
    a = np.array([int(m) - 1 for m in inst.trajectory_counts])
    cov = coverage(inst, a)
    for g, part in enumerate(parts):
        assert np.array_equal(shape.targets[g], part.targets)
        assert shape.nnz[g] == part.instance.nnz
        assert shape.candidates[g] == part.instance.n_candidates
        assert float(np.sum(cov[shape.targets[g]])) == mgc.evaluate(part.instance, a[part.robots])


@given(structured(), st.booleans())
def test_aggregation_maps_back_and_forth(inst, trim):
    agg = Aggregation.apply(inst)
    if trim:
        agg = agg.without_dominated()
    assert sum(c.size for c in agg.classes) == inst.n_robots
    covers = _covers(inst)

    def rows(j):  # the set of positive rows of robot j
        return {tuple(sorted((t, q) for t, q in r.items() if q > 0)) for r in covers[j]}

    classes = interchangeable(inst)
    for members in classes:
        assert all(rows(j) == rows(members[0]) for j in members)
    firsts = [rows(c[0]) for c in classes if rows(c[0]) != {()}]  # robots that see something
    assert all(a != b for i, a in enumerate(firsts) for b in firsts[i + 1:])
    rng = np.random.default_rng(1)
    for _ in range(5):
        a = np.array([rng.integers(m) for m in inst.trajectory_counts])
        chosen = agg.rows_of(a)
        offs = agg.instance.offsets
        assert [int(chosen[offs[K]:offs[K + 1]].sum()) for K in range(len(agg.classes))] \
            == agg.multiplicity.tolist()
        b = agg.expand(chosen)
        # distinct rows replace duplicates: never worse
        assert mgc.evaluate(inst, b) >= mgc.evaluate(inst, a) - 1e-12


@pytest.mark.slow
@given(structured())
def test_ilp_with_every_reduction_agrees_with_brute_force_and_the_plain_ilp(inst):
    opt = mgc.solve(inst, method="brute-force").objective
    plain = mgc.solve(inst, method="ilp", **OFF)
    assert plain.objective == pytest.approx(opt, abs=1e-9)
    for opts in ({}, {"dominance": False}, {"components": False}, {"aggregate": False},
                 {"incumbents": False}, {"formulation": "threshold"}, {"fixing": False}):
        r = mgc.solve(inst, method="ilp", **opts)
        assert r.status is mgc.Status.OPTIMAL, (opts, r.message)
        assert r.objective == mgc.evaluate(inst, r.assignment)
        assert r.objective == pytest.approx(opt, abs=1e-9), opts
        assert r.bound >= opt - 1e-9 and r.gap <= OPTIMALITY_TOLERANCE
        assert not status_problems(r, "exact")


@settings(max_examples=20)
@given(structured(), st.sampled_from([1e-12, 1.0, 1e12]))
def test_reductions_at_every_scale(inst, scale):
    scaled = mgc.Instance.from_csr(inst.indptr, inst.indices, inst.data * scale, inst.offsets,
                                   inst.n_targets)
    opt = mgc.solve(scaled, method="brute-force").objective
    r = mgc.solve(scaled, method="ilp")
    assert r.status is mgc.Status.OPTIMAL, r.message
    assert r.objective == pytest.approx(opt, rel=1e-9, abs=0)
    assert r.bound >= opt * (1 - 1e-9)


def test_identical_robots_are_aggregated_and_solved_as_mclp():
    rng = np.random.default_rng(3)
    sites = [{int(t): float(rng.integers(1, 5)) for t in rng.choice(12, 4, replace=False)}
             for _ in range(7)]
    inst = mgc.Instance.from_covers([sites, sites[::-1], sites[2:] + sites[:2]], n_targets=12)
    agg = Aggregation.apply(inst)
    assert len(agg.classes) == 1 and agg.multiplicity.tolist() == [3] and agg.useful
    r = mgc.solve(inst, method="ilp")
    assert r.stats["aggregated_robots"] == 2
    assert r.objective == pytest.approx(mgc.solve(inst, method="brute-force").objective)
    assert r.stats["formulation"] == "threshold"  # integer levels: the smaller model
    # a dominated site and an equal copy: the copy merges, the dominated row can go
    trimmed = sites + [{t: q / 2 for t, q in sites[0].items()}, dict(sites[1])]
    dom = mgc.Instance.from_covers([trimmed, trimmed[::-1], trimmed], n_targets=12)
    agg = Aggregation.apply(dom)
    assert agg.instance.n_candidates == 8 and agg.without_dominated().instance.n_candidates == 7
    r = mgc.solve(dom, method="ilp")
    assert r.status is mgc.Status.OPTIMAL and r.stats["aggregated_robots"] == 2
    assert r.objective == pytest.approx(mgc.solve(dom, method="brute-force").objective)
    # more robots than distinct sites: every site taken, the others duplicate one
    few = mgc.Instance.from_covers([sites[:2]] * 4, n_targets=12)
    r = mgc.solve(few, method="ilp")
    assert r.objective == pytest.approx(mgc.evaluate(few, [0, 1, 0, 0]))
    assert r.status is mgc.Status.OPTIMAL


def _blocks() -> mgc.Instance:
    """Two disjoint copies of lp-gap-k3 (the LP is fractional in each) and a lone robot."""
    from mgc.generators import lp_gap

    two = mgc.generators.disjoint_copies(lp_gap(3), 2)
    robots = _covers(two) + [[{two.n_targets: 2.0}, {two.n_targets: 3.0}]]
    return mgc.Instance.from_covers(robots, n_targets=two.n_targets + 1)


def test_disconnected_blocks_get_one_mip_each_and_closed_ones_none():
    inst = _blocks()
    groups = components(inst)
    assert len(groups) == 3 and groups[-1].tolist() == [inst.n_robots - 1]
    opt = mgc.solve(inst, method="brute-force").objective
    # race=False: plain HiGHS, raced, can prove the optimum first on a loaded machine and
    # stop the pipeline between its component MIPs (seen under -n 2 at load 14)
    r = mgc.solve(inst, method="ilp", incumbents=False, race=False)
    assert r.status is mgc.Status.OPTIMAL and r.objective == pytest.approx(opt)
    assert r.stats["mip_components"] == 3
    assert r.stats["component_mips"] + r.stats["components_closed_by_bound"] == 3
    assert r.stats["components_closed_by_bound"] >= 1  # the lone robot: its best trajectory
    whole = mgc.solve(inst, method="ilp", incumbents=False, components=False, race=False)
    assert whole.objective == pytest.approx(opt) and "component_mips" not in whole.stats


def test_a_limited_component_makes_the_whole_feasible_with_its_limit(monkeypatch):
    import mgc.solvers.ilp as ilp_module

    inst = _blocks()
    real = ilp_module._mip

    def stopped(run, restriction, *, time_limit, start, **options):
        found = real(run, restriction, time_limit=time_limit, start=start, **options)
        found.answer.limit, found.answer.finished = "time", False
        found.answer.raw_status = "kTimeLimit"
        found.answer.dual_bound = found.answer.objective + 1.0
        return found

    monkeypatch.setattr(ilp_module, "_mip", stopped)
    r = mgc.solve(inst, method="ilp", incumbents=False, race=False)  # the pipeline alone
    assert r.status is mgc.Status.FEASIBLE and r.limit == "time" and "TimeLimit" in r.message
    assert r.bound >= mgc.solve(inst, method="brute-force").objective
    assert not status_problems(r, "exact")


@given(instances(robots=(1, 4), trajectories=(1, 4), targets=(0, 8)), st.booleans())
def test_model_nonzeros_counts_the_built_model(inst, multi):
    mult = np.arange(1, inst.n_robots + 1) if multi else None
    for kind in ("assignment", "threshold"):
        assert model_nonzeros(inst, kind, multiplicity=mult) == build(inst, kind, multiplicity=mult).A.nnz


def test_formulation_rule_picks_the_smaller_model():
    binary = mgc.Instance.from_covers([[{0: 1.0, 1: 1.0, 2: 1.0}, {1: 1.0, 2: 1.0}]] * 3, n_targets=3)
    agg = Aggregation.apply(binary)
    assert choose_formulation(agg.instance, multiplicity=agg.multiplicity) == "threshold"
    graded = mgc.Instance.from_covers(
        [[{0: 1.0 + 0.1 * j + 0.01 * x} for x in range(4)] for j in range(4)], n_targets=1)
    assert choose_formulation(graded) == "assignment"


def test_multiplicity_is_checked():
    inst = mgc.Instance.from_covers([[{0: 1.0}]], n_targets=1)
    with pytest.raises(mgc.InvalidArgumentError, match="multiplicity"):
        build(inst, "assignment", multiplicity=np.array([0]))
