"""best (issue 6): the best of greedy, local search and lp-round, with the LP as its bound."""

from __future__ import annotations

import math

import pytest
from hypothesis import given

import mgc
from mgc.testing import instances

ONE_MINUS_INV_E = 1 - math.exp(-1)


@given(instances(weighted=None))
def test_best_contract(inst):
    r = mgc.solve(inst, method="best")
    opt = mgc.solve(inst, method="brute-force").objective
    lp = mgc.solve(inst, method="lp")
    parts = {name: mgc.solve(inst, method=name) for name in ("greedy", "local-search", "lp-round")}
    parts["nols"] = mgc.solve(inst, method="non-oblivious-local-search", polish=True)
    assert r.status is (mgc.Status.OPTIMAL if r.gap <= 1e-9 else mgc.Status.APPROXIMATE)
    assert r.objective == mgc.evaluate(inst, r.assignment)
    assert r.objective >= max(p.objective for p in parts.values())
    assert r.objective <= opt + 1e-12
    assert opt - 1e-9 <= r.bound <= lp.bound * (1 + 1e-7) + 1e-9
    assert r.objective >= ONE_MINUS_INV_E * lp.bound * (1 - 1e-7) - 1e-12
    assert r.stats["certified_ratio"] == pytest.approx(r.objective / r.bound if r.bound else 1.0)
    if r.certificate is not None:
        assert mgc.dual_bound(inst, r.certificate) <= r.bound * (1 + 1e-9) + 1e-9
    winner = next(c for c in r.stats["candidates"] if c["method"] == r.stats["winner"])
    assert winner["objective"] == r.objective


def test_lp_gap_certified_ratio():
    from mgc.generators import generate

    inst = generate("lp-gap", k=3, seed=0)
    r = mgc.solve(inst, method="best")
    assert r.objective == 19.0 and r.bound == pytest.approx(27.0, rel=1e-7)
    assert r.stats["certified_ratio"] == pytest.approx(19 / 27, rel=1e-7)


def test_trap_best_is_optimal_and_certified():
    """Greedy's tight trap: best is optimal and its LP bound proves it (ratio 1)."""
    from mgc.generators import generate

    inst = generate("weighted-trap", eps=0.1, seed=0)
    r = mgc.solve(inst, method="best")
    assert r.objective == pytest.approx(inst.meta["known"]["opt"])
    assert r.stats["certified_ratio"] == pytest.approx(1.0, rel=1e-7)
    assert r.stats["winner"] != "greedy"


def test_best_without_lp(monkeypatch):
    import mgc.solvers.lp as lp_module
    from mgc.generators import generate

    def no_lp(instance, *, time_limit=None, options=None):
        return mgc.Result(method="lp", status=mgc.Status.NO_SOLUTION, objective=None,
                          assignment=None, bound=None, message="kTimeLimit", limit="time")

    monkeypatch.setattr(lp_module, "lp", no_lp)
    inst = generate("weighted-trap", eps=0.1, seed=0)
    r = mgc.solve(inst, method="best")
    assert r.status is mgc.Status.APPROXIMATE and r.limit == "time"
    assert [c["method"] for c in r.stats["candidates"]] == [
        "greedy", "local-search", "non-oblivious-local-search+polish"]
    assert r.objective == pytest.approx(inst.meta["known"]["opt"])
