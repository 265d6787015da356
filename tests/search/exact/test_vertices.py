"""Arrangement vertices: the LP optimum is always at one of them (or integral)."""

from __future__ import annotations

from fractions import Fraction

import numpy as np
import pytest

import mgc
from mgc.search.exact.structure import Structure
from mgc.search.exact.vertices import TooManyVertices, arrangement_vertices

from .conftest import random_cases

#: lp_gap(2): four targets, one per pair (x0, x1) of trajectories of the two robots.
LP_GAP2 = Structure((2, 2), ((0b0101,), (0b1001,), (0b0110,), (0b1010,)))


def test_lp_gap_vertex():
    vertices = arrangement_vertices(LP_GAP2)
    half = Fraction(1, 2)
    assert any(v.s == (half,) * 4 for v in vertices)
    uniform = next(v for v in vertices if v.s == (half,) * 4)
    assert len(uniform.breakpoint) == 4 and uniform.bases


@pytest.mark.parametrize("S, d", random_cases(15, seed=5))
def test_the_lp_optimum_is_at_a_vertex(S, d):
    if not d.any():
        return
    inst = S.instance(d)
    lp = mgc.solve(inst, method="lp").bound
    opt = mgc.solve(inst, method="brute-force").objective
    at_vertices = [S.lp_value(v.floats) @ d for v in arrangement_vertices(S)]
    assert max([opt, *at_vertices]) == pytest.approx(lp, rel=1e-7)


def test_limit():
    with pytest.raises(TooManyVertices):
        arrangement_vertices(LP_GAP2, limit=3)
    assert np.allclose(arrangement_vertices(LP_GAP2)[0].floats.sum(), 2.0)
