"""The result store of a study: one SQLite file, one row per finished job.

Schema (``schema_version`` 3, kept in table ``meta``; SQLite ``application_id`` 0x4D474353,
"MGCS")::

    CREATE TABLE jobs (
        key         TEXT PRIMARY KEY,   -- Job.key: sha256(task, input key, options, time limit,
                                        --                 version, code fingerprint)
        task        TEXT NOT NULL,      -- "solve", "search" or "module:function"
        input_key   TEXT NOT NULL,      -- "instance:<content hash>" or "json:<sha256>"
        method      TEXT,               -- options["method"] when there is one
        options     TEXT NOT NULL,      -- canonical JSON
        time_limit  REAL,
        version     TEXT NOT NULL,      -- the job's version label (mgc's version by default)
        code        TEXT NOT NULL,      -- fingerprint of the code that computed the row
        status      TEXT NOT NULL,      -- "ok" or "error"
        record      TEXT,               -- the task's JSON record (status ok; an error row
                                        -- keeps the record of a task that reported its failure)
        certificate BLOB,               -- the record's dual certificate w (zlib of float64 LE)
        error       TEXT,               -- "ExceptionType: message" (status error)
        labels      TEXT NOT NULL,      -- JSON labels of the job that computed the row
        seconds     REAL,               -- time inside the worker
        worker      TEXT,               -- "host:pid"
        run_id      TEXT NOT NULL,      -- the run that computed it
        finished_at TEXT NOT NULL,      -- UTC, ISO 8601 (bookkeeping only)
        digest      TEXT                -- HMAC-SHA256 of every column above under this
                                        -- user's key (mgc.studies.checks): authenticity
    )
    CREATE TABLE claims (               -- jobs being computed now, by which run
        key TEXT PRIMARY KEY, run_id TEXT NOT NULL, host TEXT NOT NULL, pid INTEGER NOT NULL,
        heartbeat REAL NOT NULL         -- time.time() of the owner's last sign of life
    )

**Only mgc stores are opened.** An existing file must be an SQLite database whose ``meta``
table says ``schema_version`` 1, 2 or 3 (older versions are upgraded in place: their rows stay;
version-1 rows are keyed by the old rules, so they are never matched, and rows without a
digest are not authentic) or an empty database; anything else (another
application's database, a folder, a FIFO) is refused *before* anything is written to it: no
table is added and the journal mode is not switched.

**Claims.** Several runs may share a store: before computing a job a run claims it
(:meth:`Store.claim`, one transaction); a job claimed by another live run is not computed
twice: the run waits for its row. A claim whose owner stopped beating for
:data:`STALE_CLAIM_SECONDS` (or whose owner process on this host is gone) is taken over.
Claims are released when the row is written or the run ends.

Durability: the file is in WAL mode and only the process running the study writes to it
(workers send outcomes back; the parent inserts them), one transaction per finished job, so
killing the parent at any moment (even SIGKILL) leaves every committed row intact and the file
consistent. ``synchronous=NORMAL`` is safe against a killed process; pass ``durable=True`` for
``FULL`` (also safe against power loss, one fsync per job).

**Rows are checked, not trusted.** :meth:`Store.rows` and :meth:`Store.get_many` say of
each row whether its ``digest`` verifies (``row["authentic"]``); the runner uses a stored row
only when it passes :func:`mgc.studies.checks.check_row` (its task's check, and its
authenticity where no check can prove it).

A full disk (or any failed write) is one :class:`~mgc.errors.InvalidArgumentError` naming the
store; the rows committed before it stay.

Tidy tables: :meth:`Store.tidy_rows` flattens rows (record fields become columns, nested values
JSON text), :func:`write_table` writes them as CSV, or as Parquet when pyarrow is installed.
"""

from __future__ import annotations

import contextlib
import csv
import datetime as _dt
import hmac
import io
import json
import os
import secrets
import socket
import sqlite3
import stat
import time
import zlib
from collections.abc import Iterable, Iterator, Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mgc.errors import InvalidArgumentError
from mgc.files import pid_alive, write_text_atomic
from mgc.studies.checks import row_digest, store_key

__all__ = ["Store", "SCHEMA_VERSION", "APPLICATION_ID", "STALE_CLAIM_SECONDS", "write_table",
           "tidy_row", "table_text", "csv_cell"]

SCHEMA_VERSION = 3

#: The schema versions an existing store may have (older ones are upgraded in place).
READABLE_SCHEMAS = ("1", "2", "3")

#: SQLite ``PRAGMA application_id`` of an mgc store ("MGCS").
APPLICATION_ID = 0x4D474353

#: A claim whose owner has not beaten for this long is taken over by another run.
STALE_CLAIM_SECONDS = 60.0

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
    code TEXT NOT NULL DEFAULT '',
    status TEXT NOT NULL CHECK (status IN ('ok', 'error')),
    record TEXT,
    certificate BLOB,
    error TEXT,
    labels TEXT NOT NULL,
    seconds REAL,
    worker TEXT,
    run_id TEXT NOT NULL,
    finished_at TEXT NOT NULL,
    digest TEXT
);
CREATE INDEX IF NOT EXISTS jobs_input ON jobs (input_key);
CREATE TABLE IF NOT EXISTS claims (
    key TEXT PRIMARY KEY,
    run_id TEXT NOT NULL,
    host TEXT NOT NULL,
    pid INTEGER NOT NULL,
    heartbeat REAL NOT NULL
);
"""

COLUMNS = ("key", "task", "input_key", "method", "options", "time_limit", "version", "code",
           "status", "record", "certificate", "error", "labels", "seconds", "worker", "run_id",
           "finished_at", "digest")

#: The columns the digest covers (all but the digest).
SIGNED = COLUMNS[:-1]

_HOST = socket.gethostname()


def _refuse(path: str, reason: str) -> InvalidArgumentError:
    return InvalidArgumentError("store", path, reason)


def _check_path(path: str, readonly: bool) -> bool:
    """Whether the store file exists; refuse a path that is not (or cannot become) a file."""
    if not path.strip():
        raise InvalidArgumentError("store", path, "must be a file name such as .mgc/studies.sqlite")
    if path.endswith(("/", os.sep)):
        raise _refuse(path, "must name a file (PATH.sqlite), not a folder")
    try:
        st = os.stat(path)
    except FileNotFoundError:
        if readonly:
            raise FileNotFoundError(2, "No such file or directory", path) from None
        return False
    except OSError as exc:
        raise _refuse(path, f"cannot open it: {exc.strerror}") from None
    if not stat.S_ISREG(st.st_mode):
        kind = "a folder" if stat.S_ISDIR(st.st_mode) else "not a regular file"
        raise _refuse(path, f"is {kind}; a store is an SQLite file")
    return True


def _is_foreign(db: sqlite3.Connection) -> str | None:
    """Why an existing database is not an mgc store (None: it is one, or it is empty)."""
    app = db.execute("PRAGMA application_id").fetchone()[0]
    if app not in (0, APPLICATION_ID):
        return f"its SQLite application_id is {app:#x}, not mgc's"
    tables = {r[0] for r in db.execute("SELECT name FROM sqlite_master WHERE type = 'table'")}
    if not tables:
        return None
    if "meta" not in tables or "jobs" not in tables:
        return f"it holds another application's tables ({', '.join(sorted(tables)[:5])})"
    row = db.execute("SELECT value FROM meta WHERE key = 'schema_version'").fetchone()
    if row is None:
        return "its meta table has no mgc schema_version"
    if row[0] not in READABLE_SCHEMAS:
        return f"schema version {row[0]!r}; this mgc reads version {SCHEMA_VERSION}"
    return None


def _encode_certificate(record: dict[str, Any] | None) -> bytes | None:
    cert = record.pop("certificate", None) if isinstance(record, dict) else None
    if not isinstance(cert, Mapping) or cert.get("kind") != "dual":
        return None
    w = np.asarray(cert.get("w"), dtype="<f8")
    return zlib.compress(w.tobytes(), 6)


def _decode_certificate(blob: bytes | None) -> np.ndarray | None:
    if blob is None:
        return None
    try:
        return np.frombuffer(zlib.decompress(blob), dtype="<f8").astype(np.float64)
    except (zlib.error, ValueError):
        return None


class Store:
    """A study's SQLite result store (see the module docstring).

    ``Store(path)`` creates the file (and its folder) if needed; ``Store(":memory:")`` keeps
    rows in memory (nothing is resumable); ``readonly=True`` opens an existing file without
    writing to it. Use as a context manager or call :meth:`close`. A path that is not an mgc
    store is an :class:`~mgc.errors.InvalidArgumentError` naming it.
    """

    def __init__(self, path: str | os.PathLike[str], *, readonly: bool = False,
                 durable: bool = False, timeout: float = 30.0,
                 key: bytes | None | bool = True) -> None:
        self.path = os.fspath(path)
        self.readonly = readonly
        memory = self.path == ":memory:"
        #: The key of the row digests (``key=True``: this user's, :func:`~mgc.studies.checks.store_key`,
        #: or for ``":memory:"``, which nothing else can write, a key of its own; None or
        #: False: no key, so no row is authentic).
        if key is True:
            key = secrets.token_bytes(32) if memory else store_key()
        self.key: bytes | None = key or None
        try:
            if memory:
                self._db = sqlite3.connect(self.path, timeout=timeout, isolation_level=None)
            else:
                _check_path(self.path, readonly)
                if readonly:
                    uri = Path(self.path).resolve().as_uri() + "?mode=ro"
                    self._db = sqlite3.connect(uri, uri=True, timeout=timeout, isolation_level=None)
                else:
                    folder = Path(self.path).parent
                    try:
                        folder.mkdir(parents=True, exist_ok=True)
                    except OSError as exc:
                        raise _refuse(self.path, f"cannot create its folder {str(folder)!r}: "
                                      f"{exc.strerror}") from None
                    self._db = sqlite3.connect(self.path, timeout=timeout, isolation_level=None)
        except sqlite3.Error as exc:
            raise _refuse(self.path, f"cannot open it: {exc}") from None
        try:
            self._open(readonly, durable, timeout)
        except sqlite3.DatabaseError as exc:
            self._db.close()
            raise _refuse(self.path, f"not a usable mgc study store: {exc}") from None
        except BaseException:
            self._db.close()
            raise

    def _open(self, readonly: bool, durable: bool, timeout: float) -> None:
        db = self._db
        db.execute(f"PRAGMA busy_timeout = {int(timeout * 1000)}")
        why = _is_foreign(db)  # read-only look before anything is written
        if why:
            raise _refuse(self.path, f"not an mgc study store: {why}; mgc adds nothing to it")
        if readonly:
            return
        db.execute("PRAGMA journal_mode = WAL")
        db.execute(f"PRAGMA synchronous = {'FULL' if durable else 'NORMAL'}")
        db.execute("BEGIN IMMEDIATE")
        try:
            why = _is_foreign(db)  # again, under the write lock (another process may have won)
            if why:
                raise _refuse(self.path, f"not an mgc study store: {why}; mgc adds nothing to it")
            for statement in _SCHEMA.split(";"):
                if statement.strip():
                    db.execute(statement)
            columns = {r[1] for r in db.execute("PRAGMA table_info(jobs)")}
            for name, decl in (("code", "TEXT NOT NULL DEFAULT ''"), ("certificate", "BLOB"),
                               ("digest", "TEXT")):
                if name not in columns:  # an older store: upgrade in place
                    db.execute(f"ALTER TABLE jobs ADD COLUMN {name} {decl}")
            db.execute("INSERT OR REPLACE INTO meta VALUES ('schema_version', ?)", (str(SCHEMA_VERSION),))
            db.execute(f"PRAGMA application_id = {APPLICATION_ID}")
            db.execute("COMMIT")
        except BaseException:
            if db.in_transaction:
                db.execute("ROLLBACK")
            raise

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
                row = _decode(values, self.key)
                out[row["key"]] = row
        return out

    def get(self, key: str) -> dict[str, Any] | None:
        return self.get_many([key]).get(key)

    def __len__(self) -> int:
        return int(self._db.execute("SELECT COUNT(*) FROM jobs").fetchone()[0])

    def __contains__(self, key: object) -> bool:
        return self._db.execute("SELECT 1 FROM jobs WHERE key = ?", (key,)).fetchone() is not None

    def rows(self, keys: Iterable[str] | None = None) -> list[dict[str, Any]]:
        """Rows as dicts; ``record``, ``options`` and ``labels`` decoded from JSON,
        ``certificate`` as a float array (or None), ``authentic`` whether the row's digest
        verifies under this store's key (``damaged`` says why a column could not be decoded).

        All rows (in insertion order) when ``keys`` is None, else those keys present, in order.
        """
        if keys is None:
            cur = self._db.execute(f"SELECT {', '.join(COLUMNS)} FROM jobs ORDER BY rowid")
            return [_decode(v, self.key) for v in cur]
        keys = list(keys)
        found = self.get_many(keys)
        return [found[k] for k in dict.fromkeys(keys) if k in found]

    def put(self, job: Any, outcome: Mapping[str, Any], *, run_id: str,
            replace: bool = False) -> dict[str, Any]:
        """Insert the outcome of ``job`` (from :func:`mgc.studies.jobs.execute`), release its
        claim, and commit (one transaction).

        An existing row with the same key is kept unless ``replace`` (used to retry errors and
        to replace a row that failed its check). Returns the stored row.
        """
        if self.readonly:
            raise InvalidArgumentError("store", self.path, "opened read-only")
        record = outcome.get("record")
        record = dict(record) if isinstance(record, Mapping) else record
        certificate = _encode_certificate(record)
        values = (
            job.key, job.task, job.input_key, job.method, job.options_json, job.time_limit,
            job.version, getattr(job, "code", ""), "ok" if outcome.get("ok") else "error",
            json.dumps(record, allow_nan=False) if record is not None else None,
            certificate, outcome.get("error"), json.dumps(dict(job.labels), sort_keys=True),
            outcome.get("seconds"), outcome.get("worker"), run_id,
            _dt.datetime.now(_dt.timezone.utc).isoformat(timespec="milliseconds"),
        )
        values += (row_digest(self.key, values),)
        verb = "INSERT OR REPLACE" if replace else "INSERT OR IGNORE"
        with self._writing("write a row"):
            self._db.execute("BEGIN IMMEDIATE")
            try:
                self._db.execute(f"{verb} INTO jobs ({', '.join(COLUMNS)}) VALUES "
                                 f"({','.join('?' * len(COLUMNS))})", values)
                self._db.execute("DELETE FROM claims WHERE key = ?", (job.key,))
                self._db.execute("COMMIT")
            except BaseException:
                if self._db.in_transaction:
                    self._db.execute("ROLLBACK")
                raise
        return self.get(job.key)  # type: ignore[return-value]

    @contextlib.contextmanager
    def _writing(self, what: str) -> Iterator[None]:
        """Turn a failed write (a full disk, a file-size limit, an I/O error) into one
        :class:`InvalidArgumentError` naming the store; committed rows are untouched."""
        try:
            yield
        except sqlite3.OperationalError as exc:
            raise InvalidArgumentError("", self.path, f"cannot {what} in this study store: "
                                       f"{exc} (the rows committed before are kept)",
                                       source=self.path) from None

    # ------------------------------------------------------------------ claims
    def claim(self, key: str, run_id: str, *, replace: bool = False) -> bool:
        """Claim job ``key`` for ``run_id``; False when another live run holds it (or its row
        exists already, unless ``replace``). A stale claim (see the module docstring) is taken
        over."""
        if self.readonly:
            raise InvalidArgumentError("store", self.path, "opened read-only")
        now = time.time()
        with self._writing("claim a job"):
            self._db.execute("BEGIN IMMEDIATE")
            try:
                if not replace and self._db.execute("SELECT 1 FROM jobs WHERE key = ?",
                                                    (key,)).fetchone() is not None:
                    ok = False
                else:
                    row = self._db.execute("SELECT run_id, host, pid, heartbeat FROM claims "
                                           "WHERE key = ?", (key,)).fetchone()
                    ok = row is None or row[0] == run_id or _stale(row[1], row[2], row[3], now)
                    if ok:
                        self._db.execute("INSERT OR REPLACE INTO claims VALUES (?, ?, ?, ?, ?)",
                                         (key, run_id, _HOST, os.getpid(), now))
                self._db.execute("COMMIT")
            except BaseException:
                if self._db.in_transaction:
                    self._db.execute("ROLLBACK")
                raise
        return ok

    def heartbeat(self, run_id: str) -> None:
        """Refresh the claims of ``run_id`` (a sign of life for other runs)."""
        if not self.readonly:
            with self._writing("refresh its claims"):
                self._db.execute("UPDATE claims SET heartbeat = ? WHERE run_id = ?",
                                 (time.time(), run_id))

    def release(self, run_id: str, keys: Iterable[str] | None = None) -> None:
        """Drop the claims of ``run_id`` (those of ``keys``, or all)."""
        if self.readonly:
            return
        if keys is None:
            self._db.execute("DELETE FROM claims WHERE run_id = ?", (run_id,))
        else:
            self._db.executemany("DELETE FROM claims WHERE run_id = ? AND key = ?",
                                 [(run_id, k) for k in keys])

    def claimed_by_others(self, keys: Iterable[str], run_id: str) -> set[str]:
        """Those ``keys`` that another live run holds a claim on."""
        now = time.time()
        keys = list(keys)
        out: set[str] = set()
        for start in range(0, len(keys), 500):
            chunk = keys[start:start + 500]
            marks = ",".join("?" * len(chunk))
            for key, owner, host, pid, beat in self._db.execute(
                    f"SELECT key, run_id, host, pid, heartbeat FROM claims WHERE key IN ({marks})", chunk):
                if owner != run_id and not _stale(host, pid, beat, now):
                    out.add(key)
        return out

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


def _stale(host: str, pid: int, heartbeat: float, now: float) -> bool:
    if now - heartbeat > STALE_CLAIM_SECONDS:
        return True
    if host == _HOST and pid != os.getpid():

        return not pid_alive(pid)
    return False


def _decode(values: Sequence[Any], key: bytes | None) -> dict[str, Any]:
    row = dict(zip(COLUMNS, values))
    expected = row_digest(key, values[:len(SIGNED)])
    row["authentic"] = expected is not None and isinstance(row["digest"], str) \
        and hmac.compare_digest(expected, row["digest"])
    for name in ("record", "options", "labels"):
        if row[name] is not None:
            try:
                row[name] = json.loads(row[name])
            except (TypeError, ValueError, RecursionError):
                row["damaged"] = f"its {name} column is not JSON"
                row[name] = None if name == "record" else {}
                row["authentic"] = False
    if isinstance(row["record"], (list, str, int, float)):  # JSON, but not a record
        row["damaged"] = "its record is not a JSON object"
        row["record"] = None
        row["authentic"] = False
    row["certificate"] = _decode_certificate(row["certificate"])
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
                                                   "time_limit", "version", "code", "status", "error",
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


_FORMULA_START = ("=", "+", "-", "@", "\t", "\r")


def csv_cell(value: Any) -> Any:
    """``value`` safe to put in a CSV cell that a spreadsheet opens: text starting with ``=``,
    ``+``, ``-``, ``@``, a tab or a carriage return (which Excel, LibreOffice and Google Sheets
    run as a formula: "CSV injection", OWASP) gets a leading ``'``, unless it is a plain number
    (``-1.5``) or a lone sign; numbers and other values are unchanged, None is blank.

    >>> [csv_cell(v) for v in ("=HYPERLINK(1)", "@SUM(A1)", "-2+3+cmd|' /C calc'!A0",
    ...                        "-1.5", "-", -2.0, None, "greedy")]
    ["'=HYPERLINK(1)", "'@SUM(A1)", "'-2+3+cmd|' /C calc'!A0", '-1.5', '-', -2.0, '', 'greedy']
    """
    if value is None:
        return ""
    if not isinstance(value, str) or not value.startswith(_FORMULA_START):
        return value
    if value in ("+", "-"):
        return value
    if value[0] in "+-":
        try:
            float(value)
            return value
        except ValueError:
            pass
    return "'" + value


def table_text(rows: Sequence[Mapping[str, Any]]) -> str:
    """CSV text of ``rows`` (the union of their keys as the header, blanks for missing); every
    cell, and every column name, through :func:`csv_cell` (no text a spreadsheet would run as
    a formula)."""
    buf = io.StringIO()
    columns = _columns(rows)
    writer = csv.writer(buf, lineterminator="\n")
    writer.writerow([csv_cell(c) for c in columns])
    for r in rows:
        writer.writerow([csv_cell(r.get(c)) for c in columns])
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

    write_text_atomic(path, table_text(rows))
