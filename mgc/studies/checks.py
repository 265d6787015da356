"""Stored rows are checked before they are shown or used: authentication, task checks, and
the policy that joins them.

A row answered from a study store (:mod:`mgc.studies.store`) is used only when it passes
:func:`check_row`; a row that does not is reported (:attr:`mgc.studies.RunReport.problems`)
and computed again. Two things are checked:

**Authenticity.** Every row is written with a ``digest``: an HMAC-SHA256 (RFC 2104) of its
content (every column: key, task, input, options, record, certificate, error, ...) under a
secret key of this user (:func:`store_key`: 32 random bytes in
``$MGC_STATE_DIR/store.key``, default ``$XDG_STATE_HOME/mgc/`` or ``~/.local/state/mgc/``,
created on first use with mode 0600). A row edited in the file (an ``ilp`` row set to
greedy's answer, a sweep row claiming 1,000,000 targets tracked, a sensing row turned into a
held claim), a row of a store written by someone else, or a row of a store older than the
digest is *not authentic*. Without a key (an unwritable home) no row is authentic.

**The task's check.** A task function may carry ``check(input, record, certificate=None)``:
it returns None when the stored ``record`` holds for ``input``, else why not. A check
verifies what can be verified from the input: invariants (counts within [0, targets],
qualities >= 0) and proofs (:func:`mgc.studies.tasks.check_solve` recomputes the objective
and proves the bound and an ``optimal`` status as :func:`mgc.verify.verify` does). A check
that also declares a keyword ``authentic`` is told whether the row is authentic and decides
itself: ``check_solve`` accepts a claim it cannot prove cheaply (a branch-and-bound optimum,
a HiGHS bound at a time limit) only from an authentic row -- the claim then rests on the
backend's word, as a fresh solve's does -- and a proven claim from any row.

The policy (:func:`check_row`):

* a task with a check that takes ``authentic``: the check's answer;
* a task with a check that does not: the check must pass *and* the row be authentic (an
  invariant cannot tell a sweep row edited from 2 tracked to 1);
* a task without a check: never trusted blindly. With :data:`UNCHECKED` ``"authentic"``
  (the default while tasks are being given checks) its row is used only when authentic;
  with ``"recompute"`` it is always computed again;
* an error row: used only when authentic, and never when its error is one of the
  environment's (:func:`environment_error`: out of memory, a full disk) -- those are not
  results and are not stored any more, but an older store may hold them.
"""

from __future__ import annotations

import errno
import hashlib
import hmac
import inspect
import os
import re
import secrets
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

from mgc.files import read_bytes

__all__ = ["check_row", "store_key", "row_digest", "environment_error", "UNCHECKED",
           "KEY_ENV", "KEY_BYTES"]

#: What happens to a stored row of a task without a ``check``: ``"authentic"`` (used only
#: when its digest verifies) or ``"recompute"`` (always computed again).
UNCHECKED = "authentic"

#: The environment variable naming the folder of the store key.
KEY_ENV = "MGC_STATE_DIR"

#: Length of the store key.
KEY_BYTES = 32

_KEY_CACHE: dict[str, bytes | None] = {}


def _key_folder() -> Path:
    env = os.environ.get(KEY_ENV)
    if env:
        return Path(env)
    state = os.environ.get("XDG_STATE_HOME")
    base = Path(state) if state else Path.home() / ".local" / "state"
    return base / "mgc"


def store_key() -> bytes | None:
    """This user's secret key for row digests (created on first use, see the module
    docstring), or None when it cannot be read or created (then no row is authentic)."""
    folder = _key_folder()
    cache_key = str(folder)
    if cache_key in _KEY_CACHE:
        return _KEY_CACHE[cache_key]
    path = folder / "store.key"
    key = _read_key(path)
    if key is None and not path.exists():
        key = _create_key(folder, path)
    _KEY_CACHE[cache_key] = key
    return key


def _read_key(path: Path) -> bytes | None:

    try:
        data = read_bytes(path, max_bytes=4 * KEY_BYTES)
    except (OSError, ValueError):  # missing, not a regular file, unreadable, empty
        return None
    return data if len(data) == KEY_BYTES else None


def _create_key(folder: Path, path: Path) -> bytes | None:
    """Create the key atomically (a temporary file linked into place: of two processes
    creating it at once, one wins and both read the winner's key)."""
    try:
        folder.mkdir(parents=True, exist_ok=True, mode=0o700)
        tmp = folder / f".store.key.{os.getpid()}.{secrets.token_hex(4)}.tmp"
        fd = os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o600)
        try:
            with os.fdopen(fd, "wb") as fh:
                fh.write(secrets.token_bytes(KEY_BYTES))
                fh.flush()
                os.fsync(fh.fileno())
            try:
                os.link(tmp, path)
            except FileExistsError:
                pass  # another process was first: use its key
        finally:
            tmp.unlink(missing_ok=True)
    except OSError:
        return None
    return _read_key(path)


def row_digest(key: bytes | None, values: Sequence[Any]) -> str | None:
    """The HMAC-SHA256 (hex) of a row's column ``values`` under ``key`` (None without a
    key). Each value is written with its type and length, so no two rows share an encoding."""
    if key is None:
        return None
    mac = hmac.new(key, b"mgc-row-1", hashlib.sha256)
    for value in values:
        if value is None:
            part = b"n"
        elif isinstance(value, bytes):
            part = b"b" + value
        elif isinstance(value, bool):
            part = b"t" if value else b"f"
        elif isinstance(value, (int, float)):
            part = b"r" + repr(value).encode()
        else:
            part = b"s" + str(value).encode("utf-8", "surrogatepass")
        mac.update(len(part).to_bytes(8, "little") + part)
    return mac.hexdigest()


#: Exception names whose error is the environment's, not the job's.
_ENVIRONMENT_TYPES = ("MemoryError",)
_ENVIRONMENT_ERRNOS = {errno.ENOSPC, errno.EFBIG, errno.EDQUOT, errno.ENOMEM, errno.EMFILE,
                       errno.ENFILE}
_ERRNO_TEXT = re.compile(r"\[Errno (\d+)\]")


def _subclass_names(cls: type) -> set[str]:
    return {cls.__name__}.union(*(_subclass_names(c) for c in cls.__subclasses__()))


_OS_ERROR_NAMES = frozenset(_subclass_names(OSError))


def environment_error(exc_or_text: BaseException | str | None) -> bool:
    """Whether an exception (or a stored ``"Type: message"`` error text) is an error of the
    machine rather than of the job: out of memory, a full disk or quota, a file-size limit,
    no file descriptors left. Such an outcome is not a result: it is never stored, and a
    stored one (from an older mgc) is computed again."""
    if exc_or_text is None:
        return False
    if isinstance(exc_or_text, BaseException):
        if isinstance(exc_or_text, MemoryError):
            return True
        return isinstance(exc_or_text, OSError) and exc_or_text.errno in _ENVIRONMENT_ERRNOS
    text = str(exc_or_text)
    if text.startswith(_ENVIRONMENT_TYPES):
        return True
    match = _ERRNO_TEXT.search(text)
    return bool(match) and int(match.group(1)) in _ENVIRONMENT_ERRNOS \
        and text.split(":", 1)[0] in _OS_ERROR_NAMES


def _takes_authentic(check: Callable[..., Any]) -> bool:
    try:
        params = inspect.signature(check).parameters
    except (TypeError, ValueError):
        return False
    return "authentic" in params


def check_row(task: Callable[..., Any] | None, input: Any, row: Mapping[str, Any]) -> str | None:
    """Why the stored ``row`` of a job of ``task`` (its function, or None when it cannot be
    imported here) on ``input`` must not be used (None: use it); the policy of the module
    docstring."""
    authentic = bool(row.get("authentic"))
    if row.get("damaged"):
        return f"the stored row is damaged: {row['damaged']}"
    if row["status"] != "ok":
        if environment_error(row.get("error")):
            return f"the stored error is the environment's, not a result ({row.get('error')})"
        if not authentic:
            return "the stored error row is not authenticated (edited, or from another store)"
        return None
    check = getattr(task, "check", None) if task is not None else None
    if not callable(check):
        if UNCHECKED == "recompute":
            return "its task has no check, so its stored rows are not used"
        if not authentic:
            return "its task has no check and the row is not authenticated (edited, or from " \
                   "another store)"
        return None
    record = row["record"]
    if record is None:
        return "an ok row without a record"
    certificate = row.get("certificate")
    try:
        if _takes_authentic(check):
            return check(input, record, certificate, authentic=authentic)
        problem = check(input, record, certificate)
    except Exception as exc:  # noqa: BLE001 - a record the check cannot read is not trusted
        return f"the stored record cannot be checked: {type(exc).__name__}: {exc}"
    if problem is None and not authentic:
        return "the row passes its task's invariants but is not authenticated (edited, or " \
               "from another store)"
    return problem
