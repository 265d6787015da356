"""The solve task: records, and status ``error`` where a backend fails inside a study job."""

from __future__ import annotations

import pytest

import mgc
from mgc.solvers import registry
from mgc.studies import Job, Store, run_jobs
from mgc.studies.tasks import MAX_STAT_LIST, solve

INST = mgc.Instance.from_covers([[{0: 1.5}, {1: 1.0}], [{0: 1.0}]], n_targets=2)


@pytest.fixture
def broken_backend(monkeypatch):
    monkeypatch.setattr(registry, "_REGISTERED", {})
    calls = []

    def flaky(instance):
        calls.append(1)
        raise mgc.SolverError("the backend lost its licence")

    mgc.register_method("flaky", flaky)
    return calls


def test_record_is_the_result_document_with_instance_facts():
    rec = solve(INST, method="lp")
    assert rec["format"] == "mgc-result" and rec["status"] == "relaxation"
    assert rec["certificate"]["kind"] == "dual" and len(rec["certificate"]["w"]) == INST.n_targets
    assert all(len(v) <= MAX_STAT_LIST for v in rec["stats"].values() if isinstance(v, list))
    assert rec["instance"]["content_hash"] == INST.content_hash


def test_a_failing_backend_is_an_error_status_and_an_error_row(broken_backend):
    rec = solve(INST, method="flaky")
    assert rec["status"] == mgc.Status.ERROR.value and rec["objective"] is None
    assert "lost its licence" in rec["message"]
    assert mgc.Result.from_dict(rec).status is mgc.Status.ERROR
    broken_backend.clear()
    job = Job("solve", INST, {"method": "flaky"})
    with Store(":memory:") as store:
        first = run_jobs([job], store=store, workers=0)
        o = first.outcomes[0]
        assert not o.ok and first.errors == 1 and "lost its licence" in o.error
        assert o.record["status"] == "error"  # the Result document is kept with the row
        again = run_jobs([job], store=store, workers=0)
        assert again.from_store == 1 and len(broken_backend) == 1
        run_jobs([job], store=store, workers=0, retry_errors=True)
        assert len(broken_backend) == 2


def test_bad_arguments_still_raise():
    with pytest.raises(mgc.InvalidArgumentError):
        solve(INST, method="greedy", bogus=1)
