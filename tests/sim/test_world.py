"""The world: reflection folds points back inside and flips the right velocity components."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from mgc.errors import InvalidArgumentError
from mgc.sim.world import World

coords = st.floats(-500, 500, allow_nan=False)


@given(st.lists(st.tuples(coords, coords), min_size=1, max_size=20),
       st.floats(0.5, 50), st.floats(0.5, 50))
def test_reflect_lands_inside_and_is_the_identity_inside(points, w, h):
    world = World(w, h)
    xy = np.array(points)
    out, _ = world.reflect(xy)
    assert world.contains(out, tol=1e-9).all()
    inside = world.contains(xy)
    assert np.allclose(out[inside], xy[inside])


def test_reflect_matches_a_bouncing_point():
    world = World(10.0, 4.0)
    p, v = np.array([[9.0, 1.0]]), np.array([[3.0, 1.0]])
    # Step in small increments with explicit bounces; compare with one folded big step.
    q, u = p.copy(), v.copy()
    for _ in range(1000):
        q = q + u * 0.01
        for axis, side in ((0, 10.0), (1, 4.0)):
            if q[0, axis] > side:
                q[0, axis], u[0, axis] = 2 * side - q[0, axis], -u[0, axis]
            if q[0, axis] < 0:
                q[0, axis], u[0, axis] = -q[0, axis], -u[0, axis]
    folded, fv = world.reflect(p + v * 10.0, v)
    assert np.allclose(folded, q) and np.allclose(fv, u)


def test_start_square_and_positions():
    world = World(20.0, 20.0)
    lo, hi = world.start_square
    assert lo.tolist() == [5.0, 5.0] and hi.tolist() == [15.0, 15.0]
    pts = world.start_positions(500, np.random.default_rng(0))
    assert ((pts >= lo) & (pts <= hi)).all()
    assert World(20.0, 20.0, start_side=20.0).start_square[0].tolist() == [0.0, 0.0]
    assert np.allclose(World(8, 8).clip([[-1, 9], [3, 4]]), [[0, 8], [3, 4]])


@pytest.mark.parametrize("kwargs", [dict(width=0), dict(width=-3), dict(height=float("nan")),
                                    dict(start_side=30.0), dict(start_side=-1.0)])
def test_bad_worlds(kwargs):
    with pytest.raises(InvalidArgumentError):
        World(**{"width": 20.0, "height": 20.0, **kwargs})


@given(st.lists(st.tuples(coords, coords), min_size=1, max_size=30),
       st.floats(0.5, 50), st.floats(0.5, 50), st.integers(0, 2))
def test_folding_only_the_points_outside_is_folding_them_all(points, w, h, inside_first):
    world = World(w, h)
    xy = np.array(points)
    if inside_first:  # mostly inside, as targets are: the partial fold
        xy = np.vstack([np.mod(np.abs(xy), [w, h]) * 0.999 + 1e-6, xy[:1]])
    v = np.ones_like(xy) * [0.3, -0.7]
    got, gv = world.reflect(xy, v)
    want, wv = world._fold(xy, v)
    assert np.array_equal(got, want) and np.array_equal(gv, wv)
    assert np.array_equal(world.reflect(xy)[0], want)
