"""Scale invariance (issue 15): multiplying every quality by c in [1e-12, 1e12] changes no
method's assignment or status, and scales its objective and bound by c -- for every
registered method, on weighted, integer-tied and adversarial instances.

Three kinds of factor, because a float instance times c is only the same problem when the
products are exact:

* powers of two (exact for every float): the whole computation scales exactly, so the
  results must be *identical* up to the factor, bit for bit;
* short-mantissa factors (3, 5, 1023 times a power of two) on data whose sums are exact
  (integers; :attr:`mgc.Instance.exact_grid`): the same assignment and status, the objective
  scaled exactly, the bound to 1e-12;
* arbitrary factors on generic continuous data (no ties): the products are rounded, so the
  instance changes by half an ulp per quality; with no near-ties that cannot change any
  decision -- the same assignment and status, objective and bound scaled to 1e-9.

Exact ties under an inexact factor are *not* expected to survive: c * 1 + c * 2 and c * 3
may differ by an ulp, and Algorithm 1 exactly (:mod:`mgc.solvers.greedy`) then takes the
larger.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import mgc
from mgc.generators import generate, random_instance
from mgc.solvers import method_info, methods
from mgc.testing import instances

POWERS_OF_TWO = [2.0 ** e for e in (-40, -27, -9, 11, 25, 40)]        # 9e-13 .. 1.1e12
SHORT_MANTISSA = [3 * 2.0 ** -38, 5 * 2.0 ** -17, 1023 * 2.0 ** 20, 7 * 2.0 ** 37]
ARBITRARY = [1e-12, 3.7e-7, 0.1, 7.1e5, 1e12]


def scaled(inst: mgc.Instance, c: float) -> mgc.Instance:
    return mgc.Instance.from_csr(inst.indptr, inst.indices, inst.data * c, inst.offsets,
                                 inst.n_targets, name=f"{inst.name} x {c:g}")


def exact_rescaling(inst: mgc.Instance, c: float) -> bool:
    """Is ``inst`` times c the same problem in other units (every product exact, and the
    sums exact whenever c is not a power of two)?"""
    if math.frexp(c)[0] == 0.5:
        return True
    data = inst.data
    return bool(np.all((data * c) / c == data)) and inst.exact_grid > 0 \
        and scaled(inst, c).exact_grid > 0


def _trap(dummies: int) -> mgc.Instance:
    d = 0.99e-10 * (dummies + 1)
    robot0 = [{0: 1 - d}, {1: 1.0}] + [{2 + i: 1.0} for i in range(dummies)]
    return mgc.Instance.from_covers([robot0, [{0: 1 - d}]], n_targets=dummies + 2,
                                    name=f"near-tie-trap-{dummies}")


def _integer(k, m, n, seed):
    return random_instance(k, m, n, density=0.5, quality="integer", scale=3, rng=seed)


FAMILIES: dict[str, list[mgc.Instance]] = {
    "weighted": [random_instance(4, 3, 10, density=0.5, rng=s) for s in (1, 2, 3)],
    "integer-tied": [_integer(4, 3, 8, s) for s in (1, 2, 3)]
                    + [mgc.Instance.from_covers(
                        [[{0: 1.0, 1: 1.0}, {1: 1.0, 2: 1.0}, {2: 1.0, 0: 1.0}]] * 3,
                        n_targets=3, name="tied")],
    "adversarial": [generate("weighted-trap", eps=0.1, robots=4, seed=0),
                    generate("unweighted-trap", n=3, seed=0),
                    generate("lp-gap", k=3, seed=0),
                    generate("lp-gap", k=2, shuffle=True, seed=1),
                    _trap(40)],
}
CASES = [(family, inst) for family, group in FAMILIES.items() for inst in group]


def _solve(inst: mgc.Instance, method: str) -> mgc.Result:
    # ilp's race with plain HiGHS returns whichever side proves first: the same optimum to
    # 1e-9 but not always the same bits (a run at load 10-15 saw a bound 2e-10 apart), so
    # the bit-for-bit checks here run the pipeline alone; tests/solvers/test_portfolio.py
    # covers the race.
    return mgc.solve(inst, method=method, **({"race": False} if method == "ilp" else {}))


def _same_up_to(r1: mgc.Result, rc: mgc.Result, c: float, *, obj_rel: float, bound_rel: float,
                what: str) -> None:
    assert rc.status is r1.status, what
    assert rc.limit == r1.limit, what
    assert rc.assignment == r1.assignment, what
    for name, rel in (("objective", obj_rel), ("bound", bound_rel)):
        v1, vc = getattr(r1, name), getattr(rc, name)
        assert (v1 is None) == (vc is None), what
        if v1 is None:
            continue
        if rel == 0.0:
            assert vc == v1 * c, f"{what}: {name} {vc!r} != {v1!r} * {c!r}"
        else:
            assert vc == pytest.approx(v1 * c, rel=rel, abs=1e-300), f"{what}: {name}"


@pytest.mark.slow
@pytest.mark.parametrize("method", methods())
def test_scale_invariance(method):
    """Every method x every fixed instance x every factor of its kind (module docstring)."""
    checked = 0
    for family, inst in CASES:
        ref = _solve(inst, method)
        for c in POWERS_OF_TWO + SHORT_MANTISSA + ARBITRARY:
            what = f"{method} on {family} {inst.name} x {c!r}"
            if c in POWERS_OF_TWO:
                _same_up_to(ref, _solve(scaled(inst, c), method), c, obj_rel=0.0,
                            bound_rel=0.0, what=what)
            elif c in SHORT_MANTISSA:
                if not exact_rescaling(inst, c):
                    continue
                _same_up_to(ref, _solve(scaled(inst, c), method), c, obj_rel=0.0,
                            bound_rel=1e-12, what=what)
            else:
                if family != "weighted":
                    continue  # exact ties: an inexact factor may legitimately break them
                _same_up_to(ref, _solve(scaled(inst, c), method), c, obj_rel=1e-12,
                            bound_rel=1e-9, what=what)
            checked += 1
    assert checked >= len(CASES) * len(POWERS_OF_TWO)


@settings(max_examples=30)
@given(instances(robots=(1, 4), trajectories=(1, 3), targets=(0, 6),
                 quality=st.one_of(st.sampled_from([0.0, 0.5, 1.0, 2.0]),
                                   st.floats(1e-3, 4.0, allow_subnormal=False))),
       st.sampled_from(POWERS_OF_TWO), st.sampled_from(methods()))
def test_scale_invariance_property(inst, c, method):
    """Drawn instances (exact ties frequent) times a power of two: identical results."""
    _same_up_to(_solve(inst, method), _solve(scaled(inst, c), method), c, obj_rel=0.0,
                bound_rel=0.0, what=f"{method} x {c!r}")


@pytest.mark.parametrize("c", [1e-12, 1e-10, 1e-7, 1e10, 1e12])
def test_the_issues_examples_keep_their_answers(c):
    """Issue 15's scaled cases: the README example at 1e-10 (greedy and ilp said optimal at
    55% of OPT), the random instance at 1e-7 (ilp optimal below its own scale-1 value)."""
    tiny = mgc.Instance.from_covers([[{0: 1.1 * c}, {1: 1.0 * c}], [{0: 1.0 * c}]], n_targets=2)
    g, opt = mgc.solve(tiny, method="greedy"), mgc.solve(tiny, method="ilp")
    assert g.status is mgc.Status.APPROXIMATE and g.assignment == (0, 0)
    assert opt.status is mgc.Status.OPTIMAL and opt.assignment == (1, 0)
    assert opt.objective == pytest.approx(2.0 * c, rel=1e-15)


def test_every_method_is_covered():
    assert {m for m in methods() if method_info(m).kind} == set(methods())


def _mixed(seed: int, lo: float, hi: float) -> mgc.Instance:
    """Qualities log-uniform in [lo, hi] (30 orders of magnitude for 1e-15..1e15)."""
    rng = np.random.default_rng(seed)
    covered = rng.random((4, 3, 12)) < 0.35
    q = np.where(covered, 10.0 ** rng.uniform(np.log10(lo), np.log10(hi), (4, 3, 12)), 0.0)
    return mgc.Instance.from_dense(q, name=f"mixed-{seed}")


@pytest.mark.parametrize("seed", range(4))
@pytest.mark.parametrize("method", methods())
def test_qualities_1e_minus_15_to_1e15_of_each_other(method, seed):
    """Issue 15, ranges: one instance whose qualities span 1e-15 to 1e15. Every method's
    bound is at least OPT, its objective at most OPT, its status follows the rules, and
    verify accepts it."""
    from mgc.result import status_problems
    from mgc.verify import verify

    from fractions import Fraction

    from literal_algorithm1 import exact_optimum, exact_value

    inst = _mixed(seed, 1e-15, 1e15)
    opt = exact_optimum(inst)  # exact arithmetic: bounds are rounded up, objectives to nearest
    r = mgc.solve(inst, method=method)
    assert status_problems(r, method_info(method).kind) == []
    if r.bound is not None:
        assert Fraction(r.bound) >= opt
    if r.objective is not None:
        assert r.objective == mgc.evaluate(inst, r.assignment)
    if r.status is mgc.Status.OPTIMAL:
        assert exact_value(inst, r.assignment) >= opt * (1 - Fraction(1e-9))
    assert verify(inst, r).ok
