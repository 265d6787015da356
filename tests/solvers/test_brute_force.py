"""Brute force: the oracle, and its refusal above the documented size."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given

import mgc
from mgc.solvers.brute_force import MAX_ASSIGNMENTS
from mgc.testing import instances


@given(instances())
def test_is_the_lexicographically_first_maximum(inst):
    r = mgc.solve(inst, method="brute-force")
    values = {a: mgc.evaluate(inst, a) for a in itertools.product(
        *[range(inst.n_trajectories(j)) for j in range(inst.n_robots)])}
    best = max(values.values())
    assert r.objective == best
    assert r.assignment == min(a for a, v in values.items() if v == best)
    assert r.status is mgc.Status.OPTIMAL and r.gap <= 4 * (inst.n_targets + 2) * 2.0 ** -53
    # the bound is proven: at least the exact optimum (float sums are rounded to nearest)
    from fractions import Fraction

    from literal_algorithm1 import exact_optimum

    assert Fraction(r.bound) >= exact_optimum(inst)
    if inst.exact_grid > 0:
        assert r.bound == r.objective


def test_refuses_large_instances():
    inst = mgc.Instance.from_dense(np.ones((7, 8, 2)))  # 8^7 > 10^6
    assert 8**7 > MAX_ASSIGNMENTS
    with pytest.raises(mgc.ProblemTooLargeError, match="ilp"):
        mgc.solve(inst, method="brute-force")
    r = mgc.solve(inst, method="brute-force", max_assignments=8**7)
    assert r.objective == 2.0
