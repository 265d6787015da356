"""ILP and LP: agreement with brute force, with each other, and the bound chain
LP >= ILP >= greedy >= ILP/2; time limits keep the incumbent and say so."""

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
    piped = mgc.solve(inst, method="ilp")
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


@given(instances())
def test_bound_chain(inst):
    opt = mgc.solve(inst, method="ilp").objective
    g = mgc.solve(inst, method="greedy").objective
    lp = mgc.solve(inst, method="lp")
    lpc = mgc.solve(inst, method="lp-cvxpy")
    assert lp.status is mgc.Status.RELAXATION and lp.objective is None and lp.assignment is None
    assert lp.bound >= opt - 1e-9
    assert opt >= g - 1e-12
    assert g >= opt / 2 - 1e-12
    assert lpc.bound == pytest.approx(lp.bound, rel=TOL, abs=TOL)
    # the LP is never weaker than OPT / (1 - 1/e) ... and never above the trivial B(0)
    assert lp.bound <= mgc.dual_bound(inst, np.zeros(inst.n_targets)) + 1e-9
    assert lp.bound <= opt / (1 - 1 / np.e) + 1e-7
    # the certificate reproduces the bound
    for r in (lp, lpc):
        assert r.certificate is not None
        assert mgc.dual_bound(inst, r.certificate) == pytest.approx(r.bound, rel=1e-12, abs=1e-12)
        assert r.stats["certificate_excess"] <= 1e-6 * max(1.0, r.bound)
        s = np.asarray(r.stats["s"])
        assert s.shape == (inst.n_candidates,)
        sums = np.add.reduceat(s, inst.offsets[:-1])
        assert np.allclose(sums, 1.0, atol=1e-6)


def test_lp_gap_family_value():
    k = 3
    tuples = list(np.ndindex(*(k,) * k))
    robots = [[{t: 1.0 for t, tup in enumerate(tuples) if tup[j] == a} for a in range(k)]
              for j in range(k)]
    inst = mgc.Instance.from_covers(robots, n_targets=len(tuples))
    assert mgc.solve(inst, method="lp").bound == pytest.approx(k**k, rel=1e-9)
    assert mgc.solve(inst, method="ilp").objective == pytest.approx(k**k - (k - 1) ** k)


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
