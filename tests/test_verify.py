"""mgc.verify and `mgc verify` (issue 6): honest results pass, tampered ones fail."""

from __future__ import annotations

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import mgc
from mgc.cli import main
from mgc.result import save_result
from mgc.solvers import methods
from mgc.verify import verify
from mgc.testing import instances


@settings(max_examples=30)
@given(instances(), st.sampled_from(methods()))
def test_every_method_verifies(inst, method):
    r = mgc.solve(inst, method=method)
    report = verify(inst, r)
    assert report.ok, report.summary()
    # Tiny instances are enumerable, so every bound (even the ILP's) is proven.
    assert not report.skipped, report.summary()
    # A round trip through the file format changes nothing.
    assert verify(inst, mgc.Result.from_dict(r.to_dict())).ok


def names(report, passed):
    return {c.name for c in report.checks if c.passed is passed}


@pytest.fixture(scope="module")
def inst():
    from mgc.generators import generate

    return generate("random", k=6, m=4, n=20, density=0.3, seed=5)


@pytest.fixture(scope="module")
def honest(inst):
    return mgc.solve(inst, method="best")


def test_honest_result_passes(inst, honest):
    report = verify(inst, honest)
    assert report.ok and not report.failed
    assert {"status", "feasible", "objective", "bound >= objective", "certificate",
            "bound proven"} <= names(report, True)
    assert report.certified_ratio == pytest.approx(honest.objective / honest.bound)


def test_wrong_objective_fails(inst, honest):
    report = verify(inst, honest.replace(objective=honest.objective + 1e-6))
    assert not report.ok and "objective" in names(report, False)


def test_infeasible_assignment_fails(inst, honest):
    bad = list(honest.assignment)
    bad[2] = 99
    report = verify(inst, honest.replace(assignment=tuple(bad)))
    assert not report.ok and "feasible" in names(report, False)
    short = verify(inst, honest.replace(assignment=honest.assignment[:-1]))
    assert not short.ok and "feasible" in names(short, False)


def test_bound_below_objective_fails(inst, honest):
    report = verify(inst, honest.replace(bound=honest.objective * 0.99))
    assert not report.ok
    assert {"bound >= objective", "certificate", "bound proven"} <= names(report, False)


def test_certificate_that_does_not_prove_the_bound_fails(inst, honest):
    # B(w) grows with w far above the coverage: doubling w gives a weaker bound.
    w = np.asarray(honest.certificate) * 2 + 1.0
    report = verify(inst, honest.replace(certificate=w))
    assert not report.ok and "certificate" in names(report, False)
    # ... but the bound itself is still proven by the LP verify re-solves.
    assert "bound proven" in names(report, True)


def test_invalid_certificate_fails(inst, honest):
    w = np.asarray(honest.certificate).copy()
    w[0] = -1.0
    report = verify(inst, honest.replace(certificate=w))
    assert not report.ok and "certificate" in names(report, False)
    short = verify(inst, honest.replace(certificate=w[:-1]))
    assert "certificate" in names(short, False)


def test_false_optimal_claim_fails(inst):
    g = mgc.solve(inst, method="greedy")
    opt = mgc.solve(inst, method="ilp").objective
    assert g.objective < opt  # this instance has a greedy gap
    claim = g.replace(status=mgc.Status.OPTIMAL, bound=g.objective, certificate=None)
    report = verify(inst, claim)
    assert not report.ok
    assert {"bound proven", "optimal (enumeration)"} <= names(report, False)
    # Without enumeration the false bound cannot be refuted, only left unproven.
    report2 = verify(inst, claim, enumerate_limit=0)
    assert report2.ok and "bound proven" in names(report2, None)
    assert not verify(inst, claim, enumerate_limit=0, strict=True).ok


def test_optimal_with_a_gap_fails(inst):
    r = mgc.solve(inst, method="ilp")
    report = verify(inst, r.replace(bound=r.objective * 1.01 + 1))
    assert "optimal" in names(report, False)


def test_ilp_bound_without_certificate(inst):
    """The ILP's bound has no B(w) certificate (it is below the LP); enumeration proves it."""
    r = mgc.solve(inst, method="ilp", fixing=False)
    assert r.certificate is None and r.stats["bound_from"] == "branch-and-bound"
    assert verify(inst, r).ok
    unproven = verify(inst, r, lp=False, enumerate_limit=0)
    assert unproven.ok and "bound proven" in names(unproven, None)
    assert not verify(inst, r, lp=False, enumerate_limit=0, strict=True).ok


def test_greedy_two_f_bound_is_checked_by_recomputing_greedy(inst):
    g = mgc.solve(inst, method="greedy")
    k = inst.n_robots
    from mgc.solvers.greedy import tie_tolerance

    two_f = g.replace(bound=2 * g.objective + k * tie_tolerance(inst), certificate=None,
                      stats={**g.stats, "bound_from": "2 f(G)"})
    report = verify(inst, two_f, lp=False, enumerate_limit=0)
    assert report.ok and "greedy recomputed" in report.proven_by


def test_relaxation(inst):
    r = mgc.solve(inst, method="lp")
    assert verify(inst, r).ok
    report = verify(inst, r.replace(assignment=(0,) * inst.n_robots))
    assert "status" in names(report, False)


def test_bad_arguments(inst, honest):
    with pytest.raises(mgc.InvalidArgumentError, match="instance"):
        verify("not an instance", honest)
    with pytest.raises(mgc.InvalidArgumentError, match="result"):
        verify(inst, {"objective": 1})
    with pytest.raises(mgc.InvalidArgumentError, match="tol"):
        verify(inst, honest, tol=-1)


# ------------------------------------------------------------------ the command line
def test_cli(tmp_path, inst, honest, capsys):
    inst_path = tmp_path / "inst.json"
    mgc.save(inst, inst_path)
    good = tmp_path / "r.json"
    save_result(honest, good)
    assert main(["verify", str(good), str(inst_path)]) == 0
    out = capsys.readouterr().out
    assert "PASS" in out and "verified" in out
    assert main(["verify", str(good), str(inst_path), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["ok"] is True and doc["method"] == "best"

    doc = json.loads(good.read_text())
    doc["objective"] += 1.0
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(doc))
    assert main(["verify", str(bad), str(inst_path)]) == 1
    assert "FAIL" in capsys.readouterr().out

    ilp = tmp_path / "ilp.json"
    save_result(mgc.solve(inst, method="ilp", fixing=False), ilp)
    assert main(["verify", str(ilp), str(inst_path), "--no-lp", "--enumerate", "0"]) == 0
    assert main(["verify", str(ilp), str(inst_path), "--no-lp", "--enumerate", "0",
                 "--strict"]) == 1
    capsys.readouterr()


def test_cli_bad_input(tmp_path, inst, capsys):
    inst_path = tmp_path / "inst.json"
    mgc.save(inst, inst_path)
    assert main(["verify", str(tmp_path / "missing.json"), str(inst_path)]) == 2
    notresult = tmp_path / "x.json"
    notresult.write_text(json.dumps({"format": "something-else", "version": 1}))
    assert main(["verify", str(notresult), str(inst_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 2  # one line per error


@pytest.mark.parametrize("scale", [1e-12, 1.0, 1e12])
def test_checks_are_relative_to_the_data(scale):
    """A false optimality claim or a bound below the objective fails in any units."""
    inst = mgc.Instance.from_covers([[{0: 1.1 * scale}, {1: 1.0 * scale}], [{0: 1.0 * scale}]],
                                    n_targets=2)
    honest = mgc.solve(inst, method="ilp")
    assert verify(inst, honest).ok
    false_claim = mgc.Result("greedy", "optimal", objective=1.1 * scale, assignment=(0, 0),
                             bound=1.1 * scale)
    report = verify(inst, false_claim)
    assert not report.ok and {"bound proven", "optimal (enumeration)"} <= names(report, False)
