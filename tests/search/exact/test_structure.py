"""The linear forms of a structure agree with mgc's own objective, gains, potential, LP value
and rounding expectations (the exact adversary's model is the code's arithmetic)."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import mgc
from mgc.errors import InvalidArgumentError
from mgc.objective import coverage_of_candidates, marginal_gains
from mgc.search.exact.paths import fw_alpha
from mgc.search.exact.structure import Structure
from mgc.solvers.local_search import potential
from mgc.solvers.rounding import expected_value, lp_value

from .conftest import random_cases

CASES = random_cases(20)


@pytest.mark.parametrize("S, d", CASES)
def test_linear_forms_match_the_code(S, d):
    inst = S.instance(d)
    rng = np.random.default_rng(1)
    alpha = fw_alpha(S.k)
    for a in itertools.islice(itertools.product(*(range(m) for m in S.counts)), 12):
        assert S.value(a) @ d == pytest.approx(mgc.evaluate(inst, a))
        assert S.potential(a, alpha) @ d == pytest.approx(potential(inst, list(a)), abs=1e-9)
        chosen = [S.candidate(j, x) for j, x in enumerate(a)][: S.k - 1]
        cov = coverage_of_candidates(inst, chosen)
        sel = sum(1 << c for c in chosen)
        gains = marginal_gains(inst, cov)
        for c in range(S.n_candidates):
            assert S.gain(c, sel) @ d == pytest.approx(gains[c])
    s = rng.random(S.n_candidates)
    s /= np.repeat(np.add.reduceat(s, S.offsets[:-1]), S.counts)
    assert S.lp_value(s) @ d == pytest.approx(lp_value(inst, s))
    for j in range(S.k):  # fixing robot j to x changes the expectation by score(x) - E[score]
        base = []
        for x in range(S.counts[j]):
            p = s.copy()
            p[S.offsets[j]:S.offsets[j + 1]] = 0.0
            p[S.offsets[j] + x] = 1.0
            base.append(expected_value(inst, p))
        scores = [S.score(j, x, s) @ d for x in range(S.counts[j])]
        for x in range(1, S.counts[j]):
            assert scores[x] - scores[0] == pytest.approx(base[x] - base[0], abs=1e-9)


def test_qualities_and_relabelling():
    S = Structure((2, 2), ((0b0101, 0b0111), (0b0010,)))
    q = S.qualities([2.0, 1.0, 5.0])
    assert q.tolist() == [[3.0, 0.0], [1.0, 5.0], [3.0, 0.0], [0.0, 0.0]]
    R, new_of = S.relabelled([1, 0], [[1, 0], [0, 1]])
    assert new_of.tolist() == [2, 3, 1, 0]
    assert sorted(map(tuple, R.qualities([2.0, 1.0, 5.0]).tolist())) == sorted(map(tuple, q.tolist()))
    assert S.describe()[0] == [["r0x0", "r1x0"], ["r0x0", "r0x1", "r1x0"]]
    with pytest.raises(InvalidArgumentError):
        Structure((2, 2), ((0b0111, 0b0101),))  # not growing
    with pytest.raises(InvalidArgumentError):
        Structure((2, 0), ())
