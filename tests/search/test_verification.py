"""mgc.search.verification: OPT by two oracles that must agree, ratios verified from scratch."""

from __future__ import annotations

import numpy as np
import pytest

import mgc
from mgc.search import levels_to_instance, verify_ratio

#: The weighted trap with a tie (Theorem 2 is tight): greedy 1, OPT 2.
TRAP = [np.array([[1, 0], [0, 1]]), np.array([[1, 0]])]


def test_verify_ratio_cross_checks_the_oracles():
    inst = levels_to_instance(TRAP, 1.0)
    ver = verify_ratio(inst, "greedy/opt")
    assert ver.ratio == 0.5 and ver.oracles == {"ilp": 2.0, "brute-force": 2.0}
    assert ver.assignment == (0, 0)
    assert verify_ratio(inst, "opt/lp").ratio == pytest.approx(1.0)


def test_verify_ratio_property_greedy_and_lp_guarantees():
    """On hypothesis-drawn instances (mgc.testing, ties included) the verified ratios respect
    both guarantees and the oracles agree."""
    from hypothesis import given

    from mgc.testing import instances

    @given(instances(robots=(1, 3), trajectories=(1, 3), targets=(1, 5)))
    def check(inst):
        if mgc.solve(inst, method="brute-force").objective == 0:
            return
        g = verify_ratio(inst, "greedy/opt")
        assert g.ratio >= 0.5 - 1e-9 and len(set(g.oracles.values())) == 1
        lp = verify_ratio(inst, "opt/lp")
        k = inst.n_robots
        assert lp.ratio >= 1 - (1 - 1 / k) ** k - 1e-7

    check()
