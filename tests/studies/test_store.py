"""The SQLite result store: schema, durability settings, tidy tables."""

from __future__ import annotations

import csv
import importlib.util
import io
import sqlite3

import pytest

import mgc
from mgc.errors import InvalidArgumentError
from mgc.studies.jobs import Job, execute
from mgc.studies.store import SCHEMA_VERSION, Store, table_text, tidy_row, write_table


def _job(method: str = "greedy") -> Job:
    inst = mgc.Instance.from_covers([[{0: 1.5}, {1: 1.0}], [{0: 1.0}]], n_targets=2, name="tiny")
    return Job("solve", inst, {"method": method}, labels={"file": "tiny.json"})


def test_schema_wal_and_roundtrip(tmp_path):
    path = tmp_path / "sub" / "s.sqlite"
    job = _job()
    with Store(path) as store:
        assert len(store) == 0 and job.key not in store
        row = store.put(job, execute(job), run_id="r1")
        assert job.key in store and len(store) == 1
        assert row["status"] == "ok" and row["record"]["objective"] == 1.5
        assert row["options"] == {"method": "greedy"} and row["labels"] == {"file": "tiny.json"}
        assert row["method"] == "greedy" and row["run_id"] == "r1"
        assert row["input_key"] == job.input_key and row["version"] == mgc.__version__
        assert store.integrity_check() == "ok"
    db = sqlite3.connect(path)
    try:
        assert db.execute("PRAGMA journal_mode").fetchone()[0] == "wal"
        assert db.execute("SELECT value FROM meta WHERE key='schema_version'").fetchone()[0] == str(SCHEMA_VERSION)
    finally:
        db.close()
    with Store(path, readonly=True) as ro:
        assert ro.get(job.key)["record"]["objective"] == 1.5
        with pytest.raises(InvalidArgumentError, match="read-only"):
            ro.put(job, execute(job), run_id="r2")


def test_existing_rows_are_kept_unless_replaced(tmp_path):
    job = _job()
    with Store(tmp_path / "s.sqlite") as store:
        store.put(job, {"ok": False, "error": "boom"}, run_id="r1")
        assert store.put(job, execute(job), run_id="r2")["error"] == "boom"
        row = store.put(job, execute(job), run_id="r3", replace=True)
        assert row["status"] == "ok" and row["run_id"] == "r3" and len(store) == 1


def test_rows_order_and_get_many(tmp_path):
    jobs = [_job(m) for m in ("greedy", "brute-force", "lazy-greedy")]
    with Store(tmp_path / "s.sqlite") as store:
        for j in jobs:
            store.put(j, execute(j), run_id="r")
        assert [r["method"] for r in store.rows()] == ["greedy", "brute-force", "lazy-greedy"]
        keys = [jobs[2].key, "missing", jobs[0].key]
        assert [r["method"] for r in store.rows(keys)] == ["lazy-greedy", "greedy"]
        assert set(store.get_many(keys)) == {jobs[0].key, jobs[2].key}


def test_not_a_store_is_a_clear_error(tmp_path):
    bad = tmp_path / "bad.sqlite"
    bad.write_bytes(b"this is not sqlite at all, not even close" * 100)
    with pytest.raises(InvalidArgumentError, match="not a usable mgc study store"):
        Store(bad)
    with pytest.raises(FileNotFoundError):
        Store(tmp_path / "missing.sqlite", readonly=True)


def test_other_schema_version_is_refused(tmp_path):
    path = tmp_path / "s.sqlite"
    Store(path).close()
    db = sqlite3.connect(path)
    db.execute("UPDATE meta SET value='99' WHERE key='schema_version'")
    db.commit()
    db.close()
    with pytest.raises(InvalidArgumentError, match="schema version '99'"):
        Store(path)


def test_tidy_rows_and_csv(tmp_path):
    job = Job("solve", _job().input, {"method": "ilp", "formulation": "assignment"},
              labels={"file": "tiny.json"})
    with Store(":memory:") as store:
        store.put(job, execute(job), run_id="r")
        store.put(_job(), {"ok": False, "error": "E: x"}, run_id="r")
        rows = store.tidy_rows()
    first = rows[0]
    assert first["method"] == "ilp" and first["opt_formulation"] == "assignment"
    assert first["label_file"] == "tiny.json" and first["objective"] == 2.0
    assert first["instance_content_hash"] == job.input.content_hash
    assert first["assignment"] == "[1, 0]" and "format" not in first
    assert rows[1]["status"] == "error" and rows[1]["error"] == "E: x"
    text = table_text(rows)
    parsed = list(csv.DictReader(io.StringIO(text)))
    assert parsed[0]["objective"] == "2.0" and parsed[1]["objective"] == ""
    write_table(rows, tmp_path / "t.csv")
    assert (tmp_path / "t.csv").read_text() == text
    with Store(tmp_path / "s.sqlite") as disk:
        disk.put(job, execute(job), run_id="r")
        disk.write_table(tmp_path / "all.csv")
    assert list(csv.DictReader(io.StringIO((tmp_path / "all.csv").read_text())))[0]["method"] == "ilp"
    assert tidy_row({"record": {"key": 1}, "labels": {}, "options": {}})["record_key"] == 1


@pytest.mark.skipif(importlib.util.find_spec("pyarrow") is not None, reason="pyarrow is installed")
def test_parquet_without_pyarrow_is_a_clear_error(tmp_path):
    with pytest.raises(InvalidArgumentError, match="pyarrow"):
        write_table([{"a": 1}], tmp_path / "t.parquet")


@pytest.mark.skipif(importlib.util.find_spec("pyarrow") is None, reason="needs pyarrow")
def test_parquet_with_pyarrow(tmp_path):  # pragma: no cover - pyarrow is not a dependency
    import pyarrow.parquet as pq

    write_table([{"a": 1, "b": None}, {"a": 2, "b": "x"}], tmp_path / "t.parquet")
    assert pq.read_table(tmp_path / "t.parquet").to_pydict() == {"a": [1, 2], "b": [None, "x"]}


# ------------------------------------------------------------------ issue 20
def test_table_text_escapes_what_a_spreadsheet_would_run():
    """Issue 20: names starting with = + - @ were written raw into CSV output."""
    from mgc.studies.store import csv_cell

    rows = [{"name": "=1+1", "file": "+x.json", "worker": "@host", "note": "-cmd|' /C calc'!A0",
             "value": -2.5, "text": "-3.25", "dash": "-", "tab": "\tx", "plain": "greedy"},
            {"=header": 1}]
    text = table_text(rows)
    parsed = list(csv.DictReader(io.StringIO(text)))
    assert parsed[0] == {"name": "'=1+1", "file": "'+x.json", "worker": "'@host",
                         "note": "'-cmd|' /C calc'!A0", "value": "-2.5", "text": "-3.25",
                         "dash": "-", "tab": "'\tx", "plain": "greedy", "'=header": ""}
    assert parsed[1]["'=header"] == "1"
    assert csv_cell(None) == "" and csv_cell(3) == 3
