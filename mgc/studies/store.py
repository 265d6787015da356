"""The result store of a study: one SQLite file, one row per finished job.

Schema (``schema_version`` 1, kept in table ``meta``)::

    CREATE TABLE jobs (
        key         TEXT PRIMARY KEY,   -- Job.key: sha256(task, input key, options, time limit, version)
        task        TEXT NOT NULL,      -- "solve", "search" or "module:function"
        input_key   TEXT NOT NULL,      -- "instance:<content hash>" or "json:<sha256>"
        method      TEXT,               -- options["method"] when there is one
        options     TEXT NOT NULL,      -- canonical JSON
        time_limit  REAL,
        version     TEXT NOT NULL,      -- mgc version that computed the row
        status      TEXT NOT NULL,      -- "ok" or "error"
        record      TEXT,               -- the task's JSON record (status ok; an error row
                                        -- keeps the record of a task that reported its failure)
        error       TEXT,               -- "ExceptionType: message" (status error)
        labels      TEXT NOT NULL,      -- JSON labels of the job that computed the row
        seconds     REAL,               -- time inside the worker
        worker      TEXT,               -- "host:pid"
        run_id      TEXT NOT NULL,      -- the run that computed it
        finished_at TEXT NOT NULL       -- UTC, ISO 8601 (bookkeeping only)
    )

Durability: the file is in WAL mode and only the process running the study writes to it
(workers send outcomes back; the parent inserts them), one transaction per finished job, so
killing the parent at any moment (even SIGKILL) leaves every committed row intact and the file
consistent. ``synchronous=NORMAL`` is safe against a killed process; pass ``durable=True`` for
``FULL`` (also safe against power loss, one fsync per job).

Tidy tables: :meth:`Store.tidy_rows` flattens rows (record fields become columns, nested values
JSON text), :func:`write_table` writes them as CSV, or as Parquet when pyarrow is installed.
"""

from __future__ import annotations

import csv
import datetime as _dt
import io
import json
import os
import sqlite3
from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import Any

from mgc.errors import InvalidArgumentError

__all__ = ["Store", "SCHEMA_VERSION", "write_table", "tidy_row", "table_text"]

SCHEMA_VERSION = 1

_SCHEMA = """
CREATE TABLE IF NOT EXISTS meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE IF NOT EXISTS jobs (
    key TEXT PRIMARY KEY,
    task TEXT NOT NULL,
    input_key TEXT NOT NULL,
    method TEXT,
    options TEXT NOT NULL,
    time_limit REAL,
    version TEXT NOT NULL,
    status TEXT NOT NULL CHECK (status IN ('ok', 'error')),
    record TEXT,
    error TEXT,
    labels TEXT NOT NULL,
    seconds REAL,
    worker TEXT,
    run_id TEXT NOT NULL,
    finished_at TEXT NOT NULL
);
CREATE INDEX IF NOT EXISTS jobs_input ON jobs (input_key);
"""

COLUMNS = ("key", "task", "input_key", "method", "options", "time_limit", "version", "status",
           "record", "error", "labels", "seconds", "worker", "run_id", "finished_at")


class Store:
    """A study's SQLite result store (see the module docstring).

    ``Store(path)`` creates the file (and its folder) if needed; ``Store(":memory:")`` keeps
    rows in memory (nothing is resumable); ``readonly=True`` opens an existing file without
    writing to it. Use as a context manager or call :meth:`close`.
    """

    def __init__(self, path: str | os.PathLike[str], *, readonly: bool = False,
                 durable: bool = False, timeout: float = 30.0) -> None:
        self.path = str(path)
        self.readonly = readonly
        if readonly:
            if not Path(self.path).exists():
                raise FileNotFoundError(2, "No such file or directory", self.path)
            uri = Path(self.path).resolve().as_uri() + "?mode=ro"
            self._db = sqlite3.connect(uri, uri=True, timeout=timeout, isolation_level=None)
        else:
            if self.path != ":memory:":
                Path(self.path).parent.mkdir(parents=True, exist_ok=True)
            self._db = sqlite3.connect(self.path, timeout=timeout, isolation_level=None)
        try:
            self._db.execute(f"PRAGMA busy_timeout = {int(timeout * 1000)}")
            if not readonly:
                self._db.execute("PRAGMA journal_mode = WAL")
                self._db.execute(f"PRAGMA synchronous = {'FULL' if durable else 'NORMAL'}")
                self._db.executescript(_SCHEMA)
                self._db.execute("INSERT OR IGNORE INTO meta VALUES ('schema_version', ?)",
                                 (str(SCHEMA_VERSION),))
            version = self._db.execute(
                "SELECT value FROM meta WHERE key = 'schema_version'").fetchone()
        except sqlite3.DatabaseError as exc:
            self._db.close()
            raise InvalidArgumentError("store", self.path, f"not a usable mgc study store: {exc}") from None
        if version is None or version[0] != str(SCHEMA_VERSION):
            self._db.close()
            raise InvalidArgumentError("store", self.path,
                                       f"schema version {version and version[0]!r}; this mgc "
                                       f"reads version {SCHEMA_VERSION}")

    # ------------------------------------------------------------------ lifecycle
    def close(self) -> None:
        self._db.close()

    def __enter__(self) -> "Store":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()

    # ------------------------------------------------------------------ access
    def get_many(self, keys: Iterable[str]) -> dict[str, dict[str, Any]]:
        """The stored rows (decoded, see :meth:`rows`) of those ``keys`` that are present."""
        keys = list(dict.fromkeys(keys))
        out: dict[str, dict[str, Any]] = {}
        for start in range(0, len(keys), 500):
            chunk = keys[start:start + 500]
            marks = ",".join("?" * len(chunk))
            cur = self._db.execute(f"SELECT {', '.join(COLUMNS)} FROM jobs WHERE key IN ({marks})", chunk)
            for values in cur:
                row = _decode(values)
                out[row["key"]] = row
        return out

    def get(self, key: str) -> dict[str, Any] | None:
        return self.get_many([key]).get(key)

    def __len__(self) -> int:
        return int(self._db.execute("SELECT COUNT(*) FROM jobs").fetchone()[0])

    def __contains__(self, key: object) -> bool:
        return self._db.execute("SELECT 1 FROM jobs WHERE key = ?", (key,)).fetchone() is not None

    def rows(self, keys: Iterable[str] | None = None) -> list[dict[str, Any]]:
        """Rows as dicts; ``record``, ``options`` and ``labels`` decoded from JSON.

        All rows (in insertion order) when ``keys`` is None, else those keys present, in order.
        """
        if keys is None:
            cur = self._db.execute(f"SELECT {', '.join(COLUMNS)} FROM jobs ORDER BY rowid")
            return [_decode(v) for v in cur]
        keys = list(keys)
        found = self.get_many(keys)
        return [found[k] for k in dict.fromkeys(keys) if k in found]

    def put(self, job: Any, outcome: Mapping[str, Any], *, run_id: str,
            replace: bool = False) -> dict[str, Any]:
        """Insert the outcome of ``job`` (from :func:`mgc.studies.jobs.execute`) and commit.

        An existing row with the same key is kept unless ``replace`` (used to retry errors).
        Returns the stored row.
        """
        if self.readonly:
            raise InvalidArgumentError("store", self.path, "opened read-only")
        record = outcome.get("record")
        values = (
            job.key, job.task, job.input_key, job.method, job.options_json, job.time_limit,
            job.version, "ok" if outcome.get("ok") else "error",
            json.dumps(record, allow_nan=False) if record is not None else None,
            outcome.get("error"), json.dumps(dict(job.labels), sort_keys=True),
            outcome.get("seconds"), outcome.get("worker"), run_id,
            _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="milliseconds"),
        )
        verb = "INSERT OR REPLACE" if replace else "INSERT OR IGNORE"
        self._db.execute("BEGIN IMMEDIATE")
        try:
            self._db.execute(f"{verb} INTO jobs ({', '.join(COLUMNS)}) VALUES "
                             f"({','.join('?' * len(COLUMNS))})", values)
            self._db.execute("COMMIT")
        except BaseException:
            self._db.execute("ROLLBACK")
            raise
        return self.get(job.key)  # type: ignore[return-value]

    def integrity_check(self) -> str:
        """SQLite's ``PRAGMA integrity_check`` answer (``"ok"`` for a sound file)."""
        return str(self._db.execute("PRAGMA integrity_check").fetchone()[0])

    # ------------------------------------------------------------------ tables
    def tidy_rows(self, keys: Iterable[str] | None = None) -> list[dict[str, Any]]:
        """Flat rows for notebooks: see :func:`tidy_row`."""
        return [tidy_row(r) for r in self.rows(keys)]

    def write_table(self, path: str | os.PathLike[str], keys: Iterable[str] | None = None) -> None:
        """Write :meth:`tidy_rows` to ``path`` (CSV, or Parquet for ``.parquet``; see
        :func:`write_table`). In a notebook: ``pandas.read_csv(path)``."""
        write_table(self.tidy_rows(keys), path)


def _decode(values: Sequence[Any]) -> dict[str, Any]:
    row = dict(zip(COLUMNS, values))
    for key in ("record", "options", "labels"):
        if row[key] is not None:
            row[key] = json.loads(row[key])
    return row


def _flat(value: Any) -> Any:
    if isinstance(value, (dict, list, tuple)):
        return json.dumps(value, sort_keys=True, allow_nan=False)
    return value


def tidy_row(row: Mapping[str, Any], *, drop: Sequence[str] = ("format", "version")) -> dict[str, Any]:
    """One flat dict per job: the bookkeeping columns, ``label_*`` for labels, ``opt_*`` for
    options, then the record's fields (nested ones as JSON text; ``record.instance`` fields as
    ``instance_*``).
    """
    out: dict[str, Any] = {k: row.get(k) for k in ("key", "task", "input_key", "method",
                                                   "time_limit", "version", "status", "error",
                                                   "seconds", "worker", "run_id", "finished_at")}
    out["job_seconds"] = out.pop("seconds")
    for k, v in (row.get("labels") or {}).items():
        out[f"label_{k}"] = _flat(v)
    for k, v in (row.get("options") or {}).items():
        if k != "method":
            out[f"opt_{k}"] = _flat(v)
    record = row.get("record") or {}
    for k, v in record.items():
        if k in drop:
            continue
        if k == "instance" and isinstance(v, Mapping):
            for ik, iv in v.items():
                out[f"instance_{ik}"] = _flat(iv)
        elif k in out:
            out[f"record_{k}"] = _flat(v)
        else:
            out[k] = _flat(v)
    return out


def _columns(rows: Sequence[Mapping[str, Any]]) -> list[str]:
    return list(dict.fromkeys(k for r in rows for k in r))


def table_text(rows: Sequence[Mapping[str, Any]]) -> str:
    """CSV text of ``rows`` (the union of their keys as the header, blanks for missing)."""
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=_columns(rows), lineterminator="\n")
    writer.writeheader()
    for r in rows:
        writer.writerow({k: ("" if v is None else v) for k, v in r.items()})
    return buf.getvalue()


def write_table(rows: Sequence[Mapping[str, Any]], path: str | os.PathLike[str]) -> None:
    """Write ``rows`` to ``path``: Parquet if it ends in ``.parquet`` (needs pyarrow), else CSV."""
    path = Path(path)
    if path.suffix == ".parquet":
        try:
            import pyarrow as pa
            import pyarrow.parquet as pq
        except ImportError:
            raise InvalidArgumentError("table", str(path),
                                       "Parquet needs pyarrow, which is not installed; write .csv") from None
        cols = _columns(rows)
        table = pa.table({c: [r.get(c) for r in rows] for c in cols})
        pq.write_table(table, str(path))
        return
    from mgc.files import write_text_atomic

    write_text_atomic(path, table_text(rows))
