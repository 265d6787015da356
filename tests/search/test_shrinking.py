"""mgc.search.shrinking: the smallest instance with the same ratio or worse."""

from __future__ import annotations

import numpy as np

from mgc.search import levels_to_instance, shrink, verify_ratio


def test_shrink_reaches_the_minimal_trap():
    # The trap padded with an idle robot, a spare trajectory, unused targets, heavy weights.
    padded = [np.array([[7, 0, 0, 0], [0, 7, 0, 0], [0, 0, 0, 0]]),
              np.array([[7, 0, 0, 0]]),
              np.array([[0, 0, 0, 0], [0, 0, 0, 0]])]
    ratio_of = lambda lv: verify_ratio(levels_to_instance(lv, 1.0), "greedy/opt").ratio  # noqa: E731
    assert ratio_of(padded) == 0.5
    small, r = shrink(padded, ratio_of, 0.5)
    assert r == 0.5
    assert [lv.tolist() for lv in small] == [[[1, 0], [0, 1]], [[1, 0]]]


def test_shrink_keeps_what_cannot_go():
    trap = [np.array([[1, 0], [0, 1]]), np.array([[1, 0]])]
    ratio_of = lambda lv: verify_ratio(levels_to_instance(lv, 1.0), "greedy/opt").ratio  # noqa: E731
    small, r = shrink(trap, ratio_of, 0.5)
    assert r == 0.5 and [lv.tolist() for lv in small] == [lv.tolist() for lv in trap]
