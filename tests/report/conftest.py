"""Tiny presets of the report's studies, so the tests run them in seconds."""

from __future__ import annotations

import pytest

TINY_OPTIMUM = {"library_max_seconds": 0.003, "library_max_nnz": 40, "seeds": 1,
                "ladder": (4, 5, 8), "ladder_seeds": 1, "time_limit": 10.0,
                "cvxpy_max_nnz": 60, "brute_max": 2000}
TINY_ADVERSARIAL = {"eps": (0.5, 0.01), "n": (1, 5), "lp_gap_k": (2, 3), "time_limit": 10.0,
                    "brute_max": 2000, "worst_sizes": ((2, 2, 2),),
                    "worst_methods": ("greedy",), "worst_solves": 200}


@pytest.fixture(scope="session")
def tiny_presets():
    return {"optimum": TINY_OPTIMUM, "adversarial": TINY_ADVERSARIAL}
