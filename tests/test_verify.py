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
    # Every claim is proven (the hash is recorded, so nothing is skipped).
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
    assert not report.ok and {"bound proven", "optimal"} <= names(report, False)
    assert "enumeration" in report.summary()
    # Without enumeration, verify's own exact re-solve refutes it (issue 15: this passed
    # with "1 check could not be carried out").
    report2 = verify(inst, claim, enumerate_limit=0)
    assert not report2.ok and {"bound proven", "optimal"} <= names(report2, False)
    assert "re-solve" in report2.summary()
    # Forbidden to prove it any way that could, verify fails the claim: it cannot prove it.
    report3 = verify(inst, claim, enumerate_limit=0, resolve=False)
    assert not report3.ok and "not proven" in report3.summary()


def test_optimal_with_a_gap_fails(inst):
    r = mgc.solve(inst, method="ilp")
    report = verify(inst, r.replace(bound=r.objective * 1.01 + 1))
    assert "optimal" in names(report, False)


def test_ilp_bound_without_certificate(inst):
    """A branch-and-bound bound has no B(w) certificate (it is below the LP): enumeration or
    verify's own re-solve proves it; with neither allowed, the claim fails."""
    r = mgc.solve(inst, method="ilp", fixing=False)
    assert r.certificate is None and r.stats["bound_from"] == "branch-and-bound"
    assert verify(inst, r).ok
    resolved = verify(inst, r, lp=False, enumerate_limit=0)
    assert resolved.ok and "re-solve" in resolved.proven_by
    assert "threshold formulation" in resolved.proven_by  # the other formulation
    unproven = verify(inst, r, lp=False, enumerate_limit=0, resolve=False)
    assert not unproven.ok and {"bound proven", "optimal"} <= names(unproven, False)


def test_an_lp_proven_ilp_optimum_carries_its_certificate(inst):
    from mgc.generators import generate

    easy = generate("random", k=4, m=3, n=10, density=0.3, seed=1)
    r = mgc.solve(easy, method="ilp")
    if r.stats["bound_from"] == "lp":
        assert r.certificate is not None
        report = verify(easy, r, enumerate_limit=0, resolve=False, lp=False)
        assert report.ok and "certificate" in report.proven_by


def test_instance_hash_is_compared_first(inst):
    from mgc.generators import generate

    r = mgc.solve(inst, method="greedy")
    assert r.instance_hash == inst.content_hash
    other = generate("random", k=6, m=4, n=20, density=0.3, seed=6)
    report = verify(other, r)
    assert not report.ok and [c.name for c in report.checks] == ["instance"]
    assert "content hash mismatch" in report.summary()
    # A result without a hash (a version-1 file): not compared, said, and --strict fails it
    old = r.replace(instance_hash=None)
    assert verify(inst, old).ok and "instance" in names(verify(inst, old), None)
    assert not verify(inst, old, strict=True).ok


def test_no_solution_with_an_invented_objective_fails(inst):
    bad = mgc.Result("ilp", "no_solution", objective=5.0, assignment=None, bound=None,
                     limit="time", instance_hash=inst.content_hash)
    report = verify(inst, bad)
    assert not report.ok and "status" in names(report, False)
    honest = bad.replace(objective=None)
    assert verify(inst, honest).ok
    # a relaxation with an objective, a feasible result without a limit
    lp = mgc.solve(inst, method="lp")
    assert "status" in names(verify(inst, lp.replace(objective=1.0)), False)
    ilp = mgc.solve(inst, method="ilp")
    assert "status" in names(verify(inst, ilp.replace(status="feasible")), False)


def test_greedy_two_f_bound_is_checked_by_recomputing_greedy(inst):
    g = mgc.solve(inst, method="greedy")
    two_f = g.replace(bound=2 * g.objective * (1 + 1e-15), certificate=None,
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
    assert out.rstrip().splitlines()[-1].startswith("verified: ")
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
                 "--no-resolve"]) == 1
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


@pytest.mark.parametrize("scale", [1e-12, 1e-10, 1.0, 1e12])
def test_checks_are_relative_to_the_data(scale):
    """A false optimality claim, an edited objective or a bound below the objective fails in
    any units (issue 15: at 1e-10 a 55%-of-optimal greedy passed as optimal, and an objective
    edited from 1.1e-10 to 5e-10 passed)."""
    inst = mgc.Instance.from_covers([[{0: 1.1 * scale}, {1: 1.0 * scale}], [{0: 1.0 * scale}]],
                                    n_targets=2)
    honest = mgc.solve(inst, method="ilp")
    assert verify(inst, honest).ok
    false_claim = mgc.Result("greedy", "optimal", objective=1.1 * scale, assignment=(0, 0),
                             bound=1.1 * scale)
    report = verify(inst, false_claim)
    assert not report.ok and {"bound proven", "optimal"} <= names(report, False)
    g = mgc.solve(inst, method="greedy")
    assert g.status is mgc.Status.APPROXIMATE
    edited = verify(inst, g.replace(objective=5 * scale))
    assert not edited.ok and "objective" in names(edited, False)


def test_cli_reports_a_hash_mismatch_and_a_false_claim(tmp_path, inst, capsys):
    from mgc.generators import generate

    inst_path, other_path = tmp_path / "inst.json", tmp_path / "other.json"
    mgc.save(inst, inst_path)
    mgc.save(generate("random", k=6, m=4, n=20, density=0.3, seed=6), other_path)
    g = mgc.solve(inst, method="greedy")
    good = tmp_path / "g.json"
    save_result(g, good)
    assert main(["verify", str(good), str(other_path)]) == 1
    assert "content hash mismatch" in capsys.readouterr().out
    doc = json.loads(good.read_text())
    doc.update(status="optimal", upper_bound=doc["objective"])
    doc.pop("certificate")
    edited = tmp_path / "edited.json"
    edited.write_text(json.dumps(doc))
    assert main(["verify", str(edited), str(inst_path), "--enumerate", "0"]) == 1
    out = capsys.readouterr().out
    status_line = next(line for line in out.splitlines() if "its status optimal holds" in line)
    assert status_line.startswith("FAIL") and "optimal: " in status_line
    last = out.rstrip().splitlines()[-1]
    assert last.startswith("verification FAILED: ") and "status" in last.split(";")[0]
    # an old (version-1) file still loads and verifies, saying the hash was not compared
    doc = json.loads(good.read_text())
    doc["version"] = 1
    doc.pop("instance_hash")
    old = tmp_path / "old.json"
    old.write_text(json.dumps(doc))
    assert main(["verify", str(old), str(inst_path)]) == 0
    assert "SKIP  it solves this instance: instance: " in capsys.readouterr().out
    assert main(["verify", str(old), str(inst_path), "--strict"]) == 1
    capsys.readouterr()


# ------------------------------------------------------------------ issue 20
def test_a_result_whose_gap_was_edited_fails_verification():
    from mgc.verify import MAX_ENUMERATE_LIMIT

    inst = mgc.Instance.from_covers([[{0: 1.0}, {1: 0.5}], [{0: 1.0}]], n_targets=2)
    result = mgc.solve(inst, method="greedy")
    doc = result.to_dict()
    assert verify(inst, result, document=doc).ok
    doc["gap"] = 0.0
    report = verify(inst, mgc.Result.from_dict(doc), document=doc)
    assert not report.ok and [c.name for c in report.failed] == ["status"]
    assert "the reported gap 0.0 is not that of objective" in report.failed[0].detail
    with pytest.raises(mgc.InvalidArgumentError, match="enumerate_limit"):
        verify(inst, result, enumerate_limit=MAX_ENUMERATE_LIMIT + 1)


def test_verify_of_an_assignment_index_of_10_to_the_30_fails_cleanly():
    inst = mgc.Instance.from_covers([[{0: 1.0}, {1: 0.5}], [{0: 1.0}]], n_targets=2)
    forged = mgc.solve(inst, method="greedy").replace(assignment=(10**30, 0))
    report = verify(inst, forged)
    assert not report.ok and report.failed[0].name == "feasible"
