"""The spatial index of the simulator: the grid kernel against the dense distance matrix."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from mgc.sim import _pairs
from mgc.sim._pairs import near_pairs, uses_index


def _dense(a, b, r):
    r = np.broadcast_to(np.asarray(r, dtype=float), (a.shape[0],))
    d2 = ((a[:, None, :] - b[None, :, :]) ** 2).sum(-1)
    return np.nonzero(d2 <= (r * r)[:, None])


def _same(a, b, r):
    assert uses_index(a.shape[0], b.shape[0])
    ia, ib = near_pairs(a, b, r)
    want = _dense(a, b, r)
    assert np.array_equal(ia, want[0]) and np.array_equal(ib, want[1])
    assert ia.dtype == np.int64 and ib.dtype == np.int64
    return ia.size


@pytest.mark.parametrize("k,n,side,radius", [(200, 3000, 200.0, 2.0), (300, 2000, 50.0, 3.0),
                                             (50, 800, 1e-3, 1e-4), (40, 1000, 1e6, 1e-3)])
def test_the_grid_gives_the_dense_pairs_in_the_dense_order(k, n, side, radius):
    rng = np.random.default_rng(k)
    a, b = rng.random((k, 2)) * side, rng.random((n, 2)) * side
    r = radius * (0.5 + rng.random(k))
    b[:10] = a[:10] + np.column_stack([r[:10], np.zeros(10)])  # on the rim
    assert _same(a, b, r) > 0 or side > 1e5


def test_degenerate_layouts():
    line_a = np.column_stack([np.arange(300.0), np.zeros(300)])
    line_b = np.column_stack([np.arange(400) * 0.75, np.zeros(400)])
    assert _same(line_a, line_b, 1.0) > 300
    one = np.ones((300, 2))
    assert _same(one, np.ones((400, 2)), 0.0) == 120000  # every pair, at distance 0
    far = np.vstack([np.zeros((200, 2)), [[1e140, -1e140]]])
    assert _same(far, np.vstack([np.zeros((200, 2)), [[1e140, -1e140]]]), 1.0) == 200 * 200 + 1


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), k=st.integers(20, 120), n=st.integers(300, 1500),
       radius=st.floats(0.01, 30.0), side=st.sampled_from([1.0, 20.0, 500.0]))
def test_grid_pairs_property(seed, k, n, radius, side):
    rng = np.random.default_rng(seed)
    a, b = rng.random((k, 2)) * side, rng.random((n, 2)) * side
    b[: min(k, n) // 2] = a[: min(k, n) // 2]  # some at distance 0
    if uses_index(k, n):
        _same(a, b, radius * rng.random(k))


def test_small_problems_stay_dense_and_prepare_compiles(monkeypatch):
    assert not uses_index(100, 300) and uses_index(100, 400) and not uses_index(0, 10 ** 6)
    e = near_pairs(np.zeros((0, 2)), np.zeros((5, 2)), 1.0)
    assert e[0].size == 0 and e[1].size == 0
    monkeypatch.setattr(_pairs, "_COMPILED", None)
    _pairs.prepare()
    assert _pairs._COMPILED is not None
