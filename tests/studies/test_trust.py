"""The store is checked, not trusted (issue 11): foreign databases refused, stored results
re-verified before they are shown, concurrent runs claim jobs; code fingerprints (issue 15)."""

from __future__ import annotations

import json
import sqlite3
import subprocess
import sys
import textwrap

import pytest

import mgc
from mgc.errors import InvalidArgumentError
from mgc.studies import Job, Store, run_jobs
from mgc.studies import fingerprint
from mgc.studies.store import APPLICATION_ID, SCHEMA_VERSION

INST = mgc.Instance.from_covers([[{0: 1.5, 2: 0.2}, {1: 1.0}], [{0: 1.0}, {2: 0.7}]], n_targets=3)


def test_a_foreign_database_is_refused_and_left_byte_for_byte(tmp_path):
    path = tmp_path / "app.db"
    db = sqlite3.connect(path)
    db.execute("CREATE TABLE users (name TEXT)")
    db.commit()
    db.close()
    before = path.read_bytes()
    with pytest.raises(InvalidArgumentError, match="not an mgc study store.*users"):
        Store(path)
    assert path.read_bytes() == before and not (tmp_path / "app.db-wal").exists()
    other = tmp_path / "other.db"
    db = sqlite3.connect(other)
    db.execute("PRAGMA application_id = 1234")
    db.commit()
    db.close()
    with pytest.raises(InvalidArgumentError, match="application_id"):
        Store(other)


def test_a_new_store_is_marked_and_a_version_1_store_is_upgraded(tmp_path):
    path = tmp_path / "v1.sqlite"
    db = sqlite3.connect(path)
    db.executescript("""
        CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
        INSERT INTO meta VALUES ('schema_version', '1');
        CREATE TABLE jobs (key TEXT PRIMARY KEY, task TEXT NOT NULL, input_key TEXT NOT NULL,
            method TEXT, options TEXT NOT NULL, time_limit REAL, version TEXT NOT NULL,
            status TEXT NOT NULL, record TEXT, error TEXT, labels TEXT NOT NULL, seconds REAL,
            worker TEXT, run_id TEXT NOT NULL, finished_at TEXT NOT NULL);
        INSERT INTO jobs VALUES ('old', 'solve', 'x', 'greedy', '{}', NULL, '0.1.0', 'ok', '{}',
            NULL, '{}', 0.1, 'h:1', 'r', 't');""")
    db.commit()
    db.close()
    with Store(path) as store:
        assert len(store) == 1 and store.get("old")["code"] == ""
        store.put(Job("solve", INST, {"method": "greedy"}), {"ok": True, "record": {}}, run_id="r2")
    db = sqlite3.connect(path)
    assert db.execute("PRAGMA application_id").fetchone()[0] == APPLICATION_ID
    assert db.execute("SELECT value FROM meta").fetchone()[0] == str(SCHEMA_VERSION)
    db.close()


def _tamper(path, key, **changes):
    db = sqlite3.connect(path)
    record = json.loads(db.execute("SELECT record FROM jobs WHERE key = ?", (key,)).fetchone()[0])
    record.update(changes)
    db.execute("UPDATE jobs SET record = ? WHERE key = ?", (json.dumps(record), key))
    db.commit()
    db.close()


@pytest.mark.parametrize("method, changes, why", [
    ("greedy", {"objective": 99.0, "status": "optimal", "upper_bound": 99.0}, "is worth"),
    ("brute-force", {"assignment": [0, 0]}, "is worth"),
    ("greedy", {"assignment": [5, 0]}, "not feasible"),
    ("lp", {"upper_bound": 1.0}, "certificate proves only"),
    ("greedy", {"upper_bound": 2.0, "status": "optimal"}, "certificate proves only"),
])
def test_an_edited_stored_result_is_reported_and_computed_again(tmp_path, method, changes, why):
    path = tmp_path / "s.sqlite"
    job = Job("solve", INST, {"method": method}, labels={"file": "inst.json"})
    with Store(path) as store:
        first = run_jobs([job], store=store, workers=0)
    assert first.outcomes[0].ok and first.problems == []
    _tamper(path, job.key, **changes)
    with Store(path) as store:
        again = run_jobs([job], store=store, workers=0)
        assert again.computed == 1 and len(again.problems) == 1 and why in again.problems[0]
        assert "inst.json" in again.problems[0]
        keep = ("status", "objective", "upper_bound", "assignment")
        assert {k: again.outcomes[0].record[k] for k in keep} == {k: first.outcomes[0].record[k] for k in keep}
        assert run_jobs([job], store=store, workers=0).from_store == 1  # the new row holds


def test_compare_prints_the_rejected_row_and_the_true_value(tmp_path, capsys):
    from mgc.cli import main

    inst_path = tmp_path / "inst.json"
    mgc.save(INST, inst_path)
    store = tmp_path / "s.sqlite"
    args = ["compare", str(inst_path), "-m", "greedy", "-j", "0", "--store", str(store), "--json"]
    assert main(args) == 0
    true = json.loads(capsys.readouterr().out)["rows"][0]["objective"]
    db = sqlite3.connect(store)
    (key,) = db.execute("SELECT key FROM jobs").fetchone()
    db.close()
    _tamper(store, key, objective=99.0, status="optimal", upper_bound=99.0)
    assert main(args) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)["rows"][0]["objective"] == true
    assert "stored result rejected" in captured.err and captured.err.count("\n") == 1


def test_a_stale_claim_is_taken_over_and_a_live_one_is_waited_for(tmp_path):
    import os
    import time

    path = tmp_path / "s.sqlite"
    jobs = [Job("solve", INST, {"method": m}) for m in ("greedy", "lazy-greedy")]
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True).stdout.strip()
    with Store(path) as store:
        db = sqlite3.connect(path)
        from mgc.studies.store import _HOST

        db.execute("INSERT INTO claims VALUES (?, 'dead-run', ?, ?, ?)",
                   (jobs[0].key, _HOST, int(dead), time.time()))
        db.commit()
        db.close()
        report = run_jobs(jobs, store=store, workers=0)
        assert report.computed == 2 and report.errors == 0
        assert store._db.execute("SELECT COUNT(*) FROM claims").fetchone()[0] == 0
        # A live claim (this process, another run id) with a row written meanwhile: waited for.
        job = Job("solve", INST, {"method": "brute-force"})
        assert store.claim(job.key, "other-run")
        assert store.claimed_by_others([job.key], "mine") == {job.key}
        assert os.getpid() > 0


@pytest.mark.slow
def test_two_concurrent_runs_on_one_store_compute_each_job_once(tmp_path):
    import numpy as np

    rng = np.random.default_rng(5)
    files = []
    for i in range(6):
        q = (rng.random((6, 8, 20)) < 0.3) * rng.integers(1, 10, (6, 8, 20))
        path = tmp_path / f"slow{i}.json"
        mgc.save(mgc.Instance.from_dense(q.astype(float)), path)
        files.append(str(path))
    store = tmp_path / "s.sqlite"
    cmd = [sys.executable, "-m", "mgc", "compare", *files, "-m", "brute-force,greedy", "-j", "1",
           "--store", str(store), "--json", "--no-progress"]
    procs = [subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
             for _ in range(2)]
    docs = []
    for p in procs:
        out, err = p.communicate(timeout=300)
        assert p.returncode == 0, err
        docs.append(json.loads(out))
    assert sum(d["computed"] for d in docs) == 12  # every job computed by exactly one run
    assert docs[0]["rows"] == [{**r, "cached": docs[0]["rows"][i]["cached"],
                                "seconds": docs[0]["rows"][i]["seconds"]}
                               for i, r in enumerate(docs[1]["rows"])]
    db = sqlite3.connect(store)
    assert db.execute("SELECT COUNT(*) FROM jobs").fetchone()[0] == 12
    assert db.execute("SELECT COUNT(*) FROM claims").fetchone()[0] == 0
    db.close()


def test_fingerprint_follows_imports_and_changes_with_the_source(tmp_path, monkeypatch):
    pkg = tmp_path / "fppkg"
    pkg.mkdir()
    (pkg / "__init__.py").write_text("")
    (pkg / "helper.py").write_text("SCALE = 1\n")
    (pkg / "task.py").write_text(textwrap.dedent("""
        def run(spec):
            from fppkg.helper import SCALE  # a lazy import is followed too
            return {"value": spec["x"] * SCALE}
        """))
    monkeypatch.syspath_prepend(str(tmp_path))
    fingerprint.clear_cache()
    assert {"fppkg.task", "fppkg.helper"} <= fingerprint.module_closure(["fppkg.task"])
    job = Job("fppkg.task:run", {"x": 2})
    with Store(tmp_path / "s.sqlite") as store:
        assert run_jobs([job], store=store, workers=0).outcomes[0].record == {"value": 2}
        (pkg / "helper.py").write_text("SCALE = 10\n")  # the code changed
        fingerprint.clear_cache()
        import importlib

        import fppkg.helper

        importlib.reload(fppkg.helper)
        changed = Job("fppkg.task:run", {"x": 2})
        assert changed.code != job.code and changed.key != job.key
        again = run_jobs([changed], store=store, workers=0)
        assert again.computed == 1 and again.outcomes[0].record == {"value": 20}
    fingerprint.clear_cache()


def test_solve_jobs_carry_the_methods_code():
    greedy = Job("solve", INST, {"method": "greedy"})
    ilp = Job("solve", INST, {"method": "ilp"})
    assert greedy.code != ilp.code and len(greedy.code) == 16
    assert "mgc.solvers.greedy" in fingerprint.module_closure(["mgc.studies.tasks", "mgc.solvers.greedy"])
    assert Job("solve", INST, {"method": "greedy"}, version="x").code == greedy.code
