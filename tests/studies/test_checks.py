"""Stored rows are proven or recomputed (issue 20): row digests under this user's key, the
tasks' checks, the policy that joins them (:mod:`mgc.studies.checks`), environment errors
never stored."""

from __future__ import annotations

import errno
import json
import os
import sqlite3
import stat
from pathlib import Path

import pytest

import mgc
from mgc.studies import Job, Store, run_jobs
from mgc.studies import checks
from mgc.studies.checks import check_row, environment_error, row_digest, store_key

ROOT = Path(__file__).resolve().parents[2]
#: Greedy is not optimal on it and the LP does not close it: ilp proves OPT by branch and bound.
HARD = ROOT / "instances" / "random" / "k10-m5-n50.json"


def _edit(path: Path, key: str, *, certificate: bool = True, **changes) -> None:
    db = sqlite3.connect(path)
    record = json.loads(db.execute("SELECT record FROM jobs WHERE key = ?", (key,)).fetchone()[0])
    record.update(changes)
    if certificate:
        db.execute("UPDATE jobs SET record = ? WHERE key = ?", (json.dumps(record), key))
    else:
        db.execute("UPDATE jobs SET record = ?, certificate = NULL WHERE key = ?",
                   (json.dumps(record), key))
    db.commit()
    db.close()


def test_the_issues_edited_ilp_row_is_recomputed_not_shown(tmp_path):
    """An ilp row edited to greedy's answer, status optimal, bound lowered to match and the
    certificate removed was shown as "optimal (stored)" with greedy's ratio 1.0."""
    inst = mgc.load(HARD)
    jobs = [Job("solve", inst, {"method": m}) for m in ("greedy", "ilp")]
    path = tmp_path / "s.sqlite"
    with Store(path) as store:
        first = run_jobs(jobs, store=store, workers=0)
    greedy, ilp = (o.record for o in first.outcomes)
    assert greedy["objective"] < ilp["objective"] and ilp["status"] == "optimal"
    assert ilp.get("stats", {}).get("bound_from") == "branch-and-bound"
    _edit(path, jobs[1].key, certificate=False, objective=greedy["objective"],
          assignment=greedy["assignment"], upper_bound=greedy["objective"], gap=0.0)
    with Store(path) as store:
        again = run_jobs(jobs, store=store, workers=0)
    assert again.recomputed == 1 and again.from_store == 1 and again.computed == 1
    assert "ilp" in again.problems[0] and "not authenticated" in again.problems[0]
    assert again.outcomes[1].record["objective"] == ilp["objective"]


def test_an_unedited_branch_and_bound_row_is_answered_from_its_own_store_only(tmp_path):
    """Its optimality rests on HiGHS's word (no certificate proves it): taken from a row this
    user's mgc wrote, computed again from a store written under another key."""
    inst = mgc.load(HARD)
    job = Job("solve", inst, {"method": "ilp"})
    path = tmp_path / "s.sqlite"
    with Store(path) as store:
        run_jobs([job], store=store, workers=0)
        again = run_jobs([job], store=store, workers=0)
        assert again.from_store == 1 and again.recomputed == 0
    with Store(path, key=b"k" * 32) as foreign:
        other = run_jobs([job], store=foreign, workers=0)
    assert other.recomputed == 1 and "bound proven" in other.problems[0]


def test_a_proven_row_is_used_from_any_store(tmp_path):
    """Greedy and the LP carry certificates: their claims are proven, whoever wrote the row."""
    inst = mgc.load(HARD)
    jobs = [Job("solve", inst, {"method": m}) for m in ("greedy", "lp", "brute-force")]
    small = mgc.Instance.from_covers([[{0: 1.5}, {1: 1.0}], [{0: 1.0}]], n_targets=2)
    jobs[2] = Job("solve", small, {"method": "brute-force"})  # proven by enumeration
    path = tmp_path / "s.sqlite"
    with Store(path, key=b"a" * 32) as store:
        run_jobs(jobs, store=store, workers=0)
    with Store(path, key=b"b" * 32) as store:
        again = run_jobs(jobs, store=store, workers=0)
    assert again.from_store == 3 and again.problems == []


def test_rows_without_a_key_are_not_authentic(tmp_path):
    path = tmp_path / "s.sqlite"
    job = Job("mgc.testing.tasks:sleep", {"seconds": 0})
    with Store(path, key=None) as store:
        run_jobs([job], store=store, workers=0)
        assert store.rows()[0]["digest"] is None and not store.rows()[0]["authentic"]
        assert run_jobs([job], store=store, workers=0).recomputed == 1


def test_a_task_without_a_check_is_used_only_when_authentic(tmp_path, monkeypatch):
    path = tmp_path / "s.sqlite"
    job = Job("mgc.testing.tasks:sleep", {"seconds": 0})
    with Store(path) as store:
        run_jobs([job], store=store, workers=0)
        assert store.rows()[0]["authentic"]
        assert run_jobs([job], store=store, workers=0).from_store == 1
    _edit(path, job.key, slept=1000000.0)  # a sweep row claiming 1,000,000 tracked, say
    with Store(path) as store:
        again = run_jobs([job], store=store, workers=0)
        assert again.recomputed == 1 and "no check" in again.problems[0]
        assert again.outcomes[0].record == {"slept": 0.0}
        monkeypatch.setattr(checks, "UNCHECKED", "recompute")
        strict = run_jobs([job], store=store, workers=0)
        assert strict.recomputed == 1 and "has no check" in strict.problems[0]


def test_a_check_without_authentic_needs_an_authentic_row_too(tmp_path, monkeypatch):
    """An invariant cannot tell a row edited from 2 tracked to 1 of 2."""
    import mgc.testing.tasks as tasks

    def invariant(spec, record, certificate=None):
        return None if 0 <= record["slept"] <= 10 else "slept out of range"

    monkeypatch.setattr(tasks.sleep, "check", invariant, raising=False)
    path = tmp_path / "s.sqlite"
    job = Job("mgc.testing.tasks:sleep", {"seconds": 0})
    with Store(path) as store:
        run_jobs([job], store=store, workers=0)
        assert run_jobs([job], store=store, workers=0).from_store == 1
    _edit(path, job.key, slept=99.0)
    with Store(path) as store:
        assert "out of range" in run_jobs([job], store=store, workers=0).problems[0]
    _edit(path, job.key, slept=5.0)
    with Store(path) as store:
        assert "invariants but is not authenticated" in run_jobs([job], store=store,
                                                                 workers=0).problems[0]


def test_an_environment_error_is_not_stored_and_is_tried_again(tmp_path):
    """A MemoryError was stored as the trial's result and answered from the store."""
    job = Job("builtins:bytearray", 10**18)  # MemoryError at once
    with Store(tmp_path / "s.sqlite") as store:
        report = run_jobs([job], store=store, workers=0)
        assert report.failed == 1 and report.errors == 1 and report.exit_status == 1
        assert len(store) == 0 and "MemoryError" in report.outcomes[0].error
        assert run_jobs([job], store=store, workers=0).computed == 1


def test_a_full_disk_inside_a_job_is_not_a_result(tmp_path, monkeypatch):
    import mgc.testing.tasks as tasks

    def full(spec):
        raise OSError(errno.ENOSPC, "No space left on device", "trace.npz")

    monkeypatch.setattr(tasks, "sleep", full)
    job = Job("mgc.testing.tasks:sleep", {"seconds": 0})
    with Store(tmp_path / "s.sqlite") as store:
        report = run_jobs([job], store=store, workers=0)
        assert report.failed == 1 and len(store) == 0


def test_a_stored_environment_error_from_an_older_store_is_recomputed(tmp_path):
    job = Job("mgc.testing.tasks:sleep", {"seconds": 0})
    path = tmp_path / "s.sqlite"
    with Store(path) as store:
        store.put(job, {"ok": False, "record": None, "error": "MemoryError: Unable to allocate"},
                  run_id="old")
        again = run_jobs([job], store=store, workers=0)
    assert again.recomputed == 1 and "environment" in again.problems[0]
    assert again.outcomes[0].ok


def test_a_damaged_row_is_recomputed_not_a_crash(tmp_path):
    job = Job("mgc.testing.tasks:sleep", {"seconds": 0})
    path = tmp_path / "s.sqlite"
    with Store(path) as store:
        run_jobs([job], store=store, workers=0)
    for text in ("{not json", "[1, 2]", '"a string"'):
        db = sqlite3.connect(path)
        db.execute("UPDATE jobs SET record = ?", (text,))
        db.commit()
        db.close()
        with Store(path) as store:
            again = run_jobs([job], store=store, workers=0)
        assert again.recomputed == 1 and "damaged" in again.problems[0]


def test_a_version_2_store_is_upgraded_and_its_rows_proven_again(tmp_path):
    inst = mgc.Instance.from_covers([[{0: 1.5}, {1: 1.0}], [{0: 1.0}]], n_targets=2)
    jobs = [Job("solve", inst, {"method": "greedy"}), Job("mgc.testing.tasks:sleep", {"seconds": 0})]
    path = tmp_path / "s.sqlite"
    with Store(path) as store:
        run_jobs(jobs, store=store, workers=0)
    db = sqlite3.connect(path)  # back to what a version-2 store held: no digests
    db.execute("UPDATE jobs SET digest = NULL")
    db.execute("UPDATE meta SET value = '2' WHERE key = 'schema_version'")
    db.commit()
    db.close()
    with Store(path) as store:
        again = run_jobs(jobs, store=store, workers=0)
    assert again.from_store == 1 and again.recomputed == 1  # the proven solve row is kept


def test_the_digest_covers_every_column():
    values = ["k", "solve", "instance:x", "greedy", "{}", None, "1", "c", "ok", "{}", b"\x00",
              None, "{}", 0.5, "h:1", "r", "t"]
    base = row_digest(b"x" * 32, values)
    assert row_digest(None, values) is None
    for i in range(len(values)):
        changed = list(values)
        changed[i] = "other" if values[i] != "other" else "x"
        assert row_digest(b"x" * 32, changed) != base, i
    assert row_digest(b"y" * 32, values) != base
    assert row_digest(b"x" * 32, ["ab", "c"]) != row_digest(b"x" * 32, ["a", "bc"])


def test_the_key_is_private_created_once_and_shared(tmp_path, monkeypatch):
    monkeypatch.setenv(checks.KEY_ENV, str(tmp_path / "state"))
    monkeypatch.setattr(checks, "_KEY_CACHE", {})
    key = store_key()
    path = tmp_path / "state" / "store.key"
    assert key is not None and len(key) == checks.KEY_BYTES and path.read_bytes() == key
    assert stat.S_IMODE(os.stat(path).st_mode) == 0o600
    assert checks._create_key(path.parent, path) == key  # a second creator reads the first's
    assert [p.name for p in path.parent.iterdir()] == ["store.key"]
    monkeypatch.setattr(checks, "_KEY_CACHE", {})
    path.write_bytes(b"short")  # damaged: no key rather than a wrong one
    assert store_key() is None


def test_no_key_where_none_can_be_created(tmp_path, monkeypatch):
    (tmp_path / "file").write_text("")
    monkeypatch.setenv(checks.KEY_ENV, str(tmp_path / "file" / "sub"))
    monkeypatch.setattr(checks, "_KEY_CACHE", {})
    assert store_key() is None


@pytest.mark.parametrize("error, expected", [
    (MemoryError(), True), (OSError(errno.ENOSPC, "full"), True), (OSError(errno.EFBIG, "big"), True),
    (OSError(errno.ENOENT, "missing"), False), (ValueError("x"), False),
    ("MemoryError: Unable to allocate 931. GiB", True),
    ("OSError: [Errno 28] No space left on device", True),
    ("ValueError: [Errno 28] in a message", False), ("SolverError: HiGHS failed", False), (None, False),
])
def test_environment_errors(error, expected):
    assert environment_error(error) is expected


def test_check_row_policy():
    row = {"status": "ok", "record": {"x": 1}, "certificate": None, "authentic": True}

    def task(x):
        return {}

    assert check_row(task, 1, row) is None
    assert "no check" in check_row(task, 1, {**row, "authentic": False})
    assert "no check" in check_row(None, 1, {**row, "authentic": False})
    task.check = lambda inp, rec, cert=None, *, authentic: None if authentic else "says no"
    assert check_row(task, 1, row) is None and check_row(task, 1, {**row, "authentic": False}) == "says no"
    task.check = lambda inp, rec, cert=None: 1 / 0
    assert "cannot be checked: ZeroDivisionError" in check_row(task, 1, row)
    error_row = {"status": "error", "record": None, "error": "SolverError: x", "authentic": True}
    assert check_row(task, 1, error_row) is None
    assert "not authenticated" in check_row(task, 1, {**error_row, "authentic": False})


def test_compare_says_how_many_stored_rows_were_recomputed(tmp_path, capsys):
    from mgc.cli import main

    store = tmp_path / "s.sqlite"
    argv = ["compare", str(HARD), "-m", "greedy,ilp", "-j", "0", "--store", str(store),
            "--no-progress"]
    assert main(argv) == 0
    capsys.readouterr()
    db = sqlite3.connect(store)
    key, record = db.execute("SELECT key, record FROM jobs WHERE method = 'ilp'").fetchone()
    db.close()
    record = json.loads(record)
    _edit(store, key, certificate=False, status="optimal", upper_bound=record["objective"] * 0.9,
          objective=record["objective"] * 0.9)
    assert main(argv + ["--json"]) == 0
    captured = capsys.readouterr()
    doc = json.loads(captured.out)
    assert doc["recomputed"] == 1 and doc["from_store"] == 1 and doc["computed"] == 1
    assert captured.err.count("stored result rejected") == 1
    assert main(argv) == 0
    assert "0 computed, 2 from the store" in capsys.readouterr().out  # the new row holds
