"""mgc.search.objective: parsing ratios, and the one table of guarantees."""

from __future__ import annotations

import math

import pytest

from mgc.search import Objective, default_objectives, guarantee, parse_objective


def test_objectives():
    assert parse_objective("greedy") == Objective("greedy", "opt")
    assert parse_objective("lp") == Objective("opt", "lp")
    assert parse_objective("opt/lp-cvxpy").guarantee(3)[0] == pytest.approx(1 - (2 / 3) ** 3)
    assert parse_objective("opt/greedy").guarantee(3) is None
    assert parse_objective("lp/opt").guarantee(3) is None
    assert parse_objective("lp-round").method == "lp-round"
    objs = default_objectives()
    assert "greedy/opt" in objs and "opt/lp" in objs and "brute-force/opt" not in objs


def test_guarantees():
    assert guarantee("greedy", 5)[0] == 0.5 and guarantee("lazy-greedy", 1)[0] == 0.5
    assert guarantee("lp-round", 2)[0] == pytest.approx(0.75)
    assert guarantee("lp-round", 1000)[0] == pytest.approx(1 - 1 / math.e, abs=1e-3)
    assert guarantee("lp", 1)[0] == 1.0 and guarantee("ilp", 4)[0] == 1.0
    assert guarantee("nonexistent", 2) is None
    for method in ("greedy", "local-search", "non-oblivious-local-search", "lp-round", "best", "lp"):
        value, text = guarantee(method, 3)
        assert 0 < value <= 1 and text
