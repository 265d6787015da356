"""The objective, marginal gains and the dual bound B(w)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

import mgc
from mgc.objective import coverage, marginal_gains, robot_best_gains
from mgc.testing import assignments, instances


def test_evaluate_by_hand():
    inst = mgc.Instance.from_covers([[{0: 1.5, 1: 0.5}, {1: 1.0}], [{0: 1.0, 2: 2.0}]], n_targets=3)
    assert mgc.evaluate(inst, [0, 0]) == 1.5 + 0.5 + 2.0
    assert mgc.evaluate(inst, [1, 0]) == 1.0 + 1.0 + 2.0
    assert coverage(inst, [1, 0]).tolist() == [1.0, 1.0, 2.0]


def test_evaluate_rejects_bad_assignment():
    inst = mgc.Instance.from_covers([[{0: 1.0}]], n_targets=1)
    with pytest.raises(mgc.InvalidArgumentError):
        mgc.evaluate(inst, [1])


@given(st.data())
def test_gains_are_value_differences(data):
    inst = data.draw(instances())
    sigma = data.draw(assignments(inst))
    cov = coverage(inst, sigma)
    gains = marginal_gains(inst, cov)
    base = float(cov.sum())
    for c in range(inst.n_candidates):
        t, q = inst.indices[inst.indptr[c]:inst.indptr[c + 1]], inst.data[inst.indptr[c]:inst.indptr[c + 1]]
        after = cov.copy()
        after[t] = np.maximum(after[t], q)
        assert gains[c] == pytest.approx(after.sum() - base, abs=1e-12)
    assert marginal_gains(inst, cov, [0]).tolist() == pytest.approx([gains[0]])


@given(st.data())
def test_dual_bound_is_an_upper_bound_for_every_w(data):
    inst = data.draw(instances(robots=(1, 3), trajectories=(1, 3), targets=(0, 4)))
    w = np.asarray(data.draw(st.lists(st.floats(0, 3), min_size=inst.n_targets,
                                      max_size=inst.n_targets)), dtype=float)
    opt = max(mgc.evaluate(inst, a) for a in itertools.product(
        *[range(inst.n_trajectories(j)) for j in range(inst.n_robots)]))
    assert mgc.dual_bound(inst, w) >= opt - 1e-9
    # at w = coverage of any assignment, B(w) = f(S) + sum_j best gain >= f(S)
    sigma = data.draw(assignments(inst))
    cov = coverage(inst, sigma)
    expected = cov.sum() + robot_best_gains(inst, marginal_gains(inst, cov)).sum()
    assert mgc.dual_bound(inst, cov) == pytest.approx(expected)


def test_dual_bound_rejects_negative_w():
    inst = mgc.Instance.from_covers([[{0: 1.0}]], n_targets=1)
    with pytest.raises(mgc.InvalidArgumentError, match=r"w\[0\]"):
        mgc.dual_bound(inst, [-1.0])
    with pytest.raises(mgc.InvalidArgumentError):
        mgc.dual_bound(inst, [0.0, 1.0])
