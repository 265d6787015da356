"""The report's solve task: warmed up before it is timed, stored records checked."""

from __future__ import annotations

import json

import mgc
from mgc.report import tasks
from mgc.studies import Job, Store, run_jobs


def test_warm_runs_each_method_once(monkeypatch):
    calls = []
    real = mgc.solve
    monkeypatch.setattr(mgc, "solve", lambda inst, **kw: calls.append(kw["method"]) or real(inst, **kw))
    monkeypatch.setattr(tasks, "WARMED", set())
    inst = mgc.Instance.from_covers([[{0: 1.0}], [{1: 2.0}]], n_targets=2)
    a = tasks.solve(inst, method="greedy")
    b = tasks.solve(inst, method="greedy")
    assert calls == ["greedy", "greedy", "greedy"]  # one warm-up, two timed solves
    assert a["objective"] == b["objective"] == 3.0 and a["seconds"] >= 0
    assert a["instance"]["content_hash"] == inst.content_hash


def test_a_stored_record_is_checked_and_recomputed_when_wrong(tmp_path):
    inst = mgc.Instance.from_covers([[{0: 1.5}, {1: 1.0}], [{0: 1.0}]], n_targets=2)
    job = Job("mgc.report.tasks:solve", inst, {"method": "ilp"})
    with Store(tmp_path / "s.sqlite") as store:
        first = run_jobs([job], store=store, workers=0)
        assert first.computed == 1 and first.outcomes[0].record["objective"] == 2.0
        record = dict(first.outcomes[0].record, objective=2.5)  # a tampered row
        store._db.execute("UPDATE jobs SET record = ? WHERE key = ?",
                          (json.dumps(record), job.key))
        again = run_jobs([job], store=store, workers=0)
    assert again.computed == 1 and again.problems  # the edited row was rejected
    assert again.outcomes[0].record["objective"] == 2.0
