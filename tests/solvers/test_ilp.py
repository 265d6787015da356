"""The ILP: agreement with brute force and with itself across formulations and pipelines;
time limits keep the incumbent and say so; the restriction maps assignments back."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings

import mgc
from mgc.result import OPTIMALITY_TOLERANCE
from mgc.solvers.ilp import ilp
from mgc.testing import instances

TOL = 1e-7


@given(instances())
def test_ilp_agrees_with_brute_force(inst):
    opt = mgc.solve(inst, method="brute-force")
    for method in ("ilp", "ilp-cvxpy"):
        r = mgc.solve(inst, method=method)
        assert r.status is mgc.Status.OPTIMAL, r.message
        assert r.objective == pytest.approx(opt.objective, abs=1e-9)
        assert r.objective == mgc.evaluate(inst, r.assignment)
        assert r.bound >= opt.objective - 1e-9
        assert r.gap <= OPTIMALITY_TOLERANCE


@settings(max_examples=25)
@given(instances(robots=(2, 5), trajectories=(2, 4), targets=(2, 8)))
def test_fixing_pipeline_agrees_with_direct_solve(inst):
    direct = mgc.solve(inst, method="ilp", fixing=False)
    piped = mgc.solve(inst, method="ilp")
    assert direct.status is piped.status is mgc.Status.OPTIMAL
    assert piped.objective == pytest.approx(direct.objective, abs=1e-9)


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_fixing_removes_candidates_and_stays_exact(seed):
    from mgc.generators import geometric

    # dense footprints: the LP is fractional, fixing has work to do
    inst = geometric(8, 9, 60, motion="radial", samples=1, c=1.0, rng=seed, area_per_robot=6.0,
                     radius=3.0)
    # no incumbents beyond greedy's, no support MIP: the gap is open when fixing runs
    piped = mgc.solve(inst, method="ilp", incumbents=False, support=False)
    direct = mgc.solve(inst, method="ilp", fixing=False)
    assert piped.status is mgc.Status.OPTIMAL
    assert piped.objective == pytest.approx(direct.objective, abs=1e-9)
    assert piped.stats["kept_candidates"] <= inst.n_candidates
    assert piped.bound >= direct.objective - 1e-9


@settings(max_examples=25)
@given(instances())
def test_threshold_formulation_agrees(inst):
    a = mgc.solve(inst, method="ilp", formulation="assignment")
    t = mgc.solve(inst, method="ilp", formulation="threshold")
    assert t.status is mgc.Status.OPTIMAL
    assert t.objective == pytest.approx(a.objective, abs=1e-9)


def test_time_limit_keeps_incumbent_and_says_so():
    from mgc.generators import geometric

    inst = geometric(40, 9, 400, rng=3)
    g = mgc.solve(inst, method="greedy")
    r = mgc.solve(inst, method="ilp", time_limit=0.01)
    assert r.objective >= g.objective
    assert r.bound >= r.objective
    if r.status is mgc.Status.FEASIBLE:
        assert r.limit == "time" and "TimeLimit" in r.message
    else:  # solved at once: then it must be proven
        assert r.status is mgc.Status.OPTIMAL and r.gap <= OPTIMALITY_TOLERANCE


def test_ilp_rejects_bad_options():
    inst = mgc.Instance.from_covers([[{0: 1.0}]], n_targets=1)
    with pytest.raises(mgc.InvalidArgumentError, match="formulation = 'nope'"):
        mgc.solve(inst, method="ilp", formulation="nope")
    with pytest.raises(mgc.InvalidArgumentError, match="formulation = 'nope'"):
        ilp(inst, formulation="nope")  # the function checks it too, when called directly
    # HiGHS rejecting the user's option is bad input, not a solver failure
    for method in ("ilp", "lp"):
        with pytest.raises(mgc.InvalidArgumentError, match="no_such_option"):
            mgc.solve(inst, method=method, options={"no_such_option": 1})
    with pytest.raises(mgc.InvalidArgumentError, match="lp_options.*no_such_option"):
        mgc.solve(inst, method="lp-round", lp_options={"no_such_option": 1})
    for method in ("ilp-cvxpy", "lp-cvxpy"):
        with pytest.raises(mgc.InvalidArgumentError, match="options"):
            mgc.solve(inst, method=method, options={"no_such_option": 1})
    with pytest.raises(mgc.InvalidArgumentError, match="takes formulation, warm_start"):
        mgc.solve(inst, method="ilp", bogus=1)
    with pytest.raises(mgc.InvalidArgumentError, match="fixing = 'no'"):
        mgc.solve(inst, method="ilp", fixing="no")


def test_default_gap_is_tightened():
    from mgc.solvers.highs import DEFAULT_MIP_OPTIONS

    assert DEFAULT_MIP_OPTIONS["mip_rel_gap"] <= 1e-9


def test_restriction_maps_both_ways():
    from mgc.solvers.ilp import Restriction

    inst = mgc.Instance.from_covers([[{0: 1.0}, {1: 2.0}, {2: 3.0}], [{0: 1.0}, {2: 0.5}]],
                                    n_targets=3)
    r = Restriction.apply(inst, np.array([False, True, True, True, False]))
    assert r.instance.n_candidates == 3 and r.original is inst
    assert r.invert([1, 0]).tolist() == [2, 0]
    assert r.forward([2, 0]).tolist() == [1, 0]
    assert mgc.evaluate(r.instance, [1, 0]) == mgc.evaluate(inst, r.invert([1, 0]))
    same = Restriction.identity(inst)
    assert same.instance is inst and same.invert([2, 1]).tolist() == [2, 1]


def test_a_finished_solve_that_cannot_close_the_gap_is_approximate_not_a_limit(monkeypatch):
    """A backend that says 'finished' with a dual bound above its incumbent: not proven, and
    no limit was hit, so the answer is approximate (there is no 'gap' limit)."""
    import mgc.solvers.ilp as ilp_module
    from mgc.solvers.highs import BackendAnswer

    inst = mgc.Instance.from_covers([[{0: 1.1}, {1: 1.0}], [{0: 1.0}]], n_targets=2)

    def finished_with_a_gap(form, *, integer, time_limit=None, options=None, start=None):
        values = form.point_from(inst, np.array([0, 0]))
        return BackendAnswer(raw_status="kOptimal", limit=None, finished=True, values=values,
                             row_duals=None, objective=1.1, dual_bound=1.5, build_seconds=0.0,
                             solve_seconds=0.0)

    monkeypatch.setattr(ilp_module, "backend", lambda name: finished_with_a_gap)
    # no local search: it would find the optimum 2.0 and meet the bound
    r = mgc.solve(inst, method="ilp", fixing=False, incumbents=False)
    assert r.status is mgc.Status.APPROXIMATE and r.limit is None
    assert "not proven optimal" in r.message and r.bound == pytest.approx(1.5)
