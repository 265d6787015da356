"""Reading and writing files: regular files only, capped reads, versioned JSON documents, atomic writes.

Reading (:func:`read_text`, :func:`read_bytes`, :func:`read_document`)
    Only a *regular file* is read: the path is checked with ``os.stat`` and opened with
    ``O_NONBLOCK``, then checked again on the open descriptor, so a FIFO, a socket, a device
    such as ``/dev/urandom`` or a directory is a clear error and never blocks. Reads are capped:
    a plain file larger than the read limit (the memory budget divided by
    :data:`JSON_MEMORY_FACTOR`, the peak-memory-per-byte of parsing JSON in Python) is refused
    before it is read; gzip data (detected by its magic bytes, whatever the name) is
    decompressed as a stream and refused as soon as it grows past
    ``max(GZIP_MIN_ALLOWANCE, GZIP_MAX_RATIO x its compressed size)`` (or the read limit), so a
    decompression bomb costs at most that much memory. The text must be UTF-8.
    :func:`parse_document` refuses JSON nested deeper than :data:`MAX_DEPTH`, integers longer
    than Python's integer-string limit (4300 digits) and strings holding lone surrogates (text
    no file can store, so nothing loads that cannot be saved). Every problem is one
    :class:`~mgc.errors.FormatError` (content) or :class:`~mgc.errors.InvalidArgumentError`
    (the path: not a regular file, a symlink loop, ``file.json/x``, a name too long) naming the
    file; a missing file raises :class:`FileNotFoundError`.

Writing (:func:`write_bytes_atomic`, :func:`write_text_atomic`, :func:`open_atomic` to stream, :func:`check_output_path`)
    Every file mgc writes (instances, results, tables, figures, reports, traces) goes through
    :func:`open_atomic`: the data goes to a temporary file ``.NAME.HOST-PID.XXXXXXXX.tmp``
    in the same folder, is flushed to disk, then renamed over the target, so readers see the
    old file or the new one, never a part. Only regular files are written: an existing FIFO,
    device (``-o /dev/null``, even as root), socket or directory is refused and left alone; a
    symlink is written *through*: its target (a regular file, or a missing one, then created)
    is replaced and the link stays, as a shell's ``>`` does -- a link is how a user points an
    output elsewhere, and replacing it would silently cut that; an existing file keeps its mode
    (and, where permitted, its owner); an empty name is refused. The temporary file is removed
    on any failure -- a full disk (ENOSPC, EFBIG, a quota) included, which is one
    :class:`~mgc.errors.InvalidArgumentError` and keeps the old file -- on Ctrl-C and on
    SIGTERM (:func:`remove_temporary_files`, called by the CLI's signal handling, removes those
    still being written); temporary files left by a killed process (SIGKILL) of this host are
    swept at the next write of the same target (their names carry the host and the pid).
    Errors name the target path, never the temporary file.

Configurations (:func:`read_config`) and ``.npy`` arrays (:func:`load_npy`) are read with the
same checks: a FIFO, ``/dev/zero`` or a 100,000-deep document is one error, never a hang, a
memory blow-up or a RecursionError.

This module knows nothing about instances or results; :mod:`mgc.io` and :mod:`mgc.result`
build their formats on it.
"""

from __future__ import annotations

import errno
import gzip
import io
import json
import math
import os
import re
import socket
import stat
import tempfile
import threading
import zlib
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any, BinaryIO

import numpy as np

from mgc.budget import memory_budget_bytes
from mgc.errors import FormatError, InvalidArgumentError
from mgc.validation import format_bytes

__all__ = [
    "GZIP_MAX_RATIO",
    "GZIP_MIN_ALLOWANCE",
    "JSON_MEMORY_FACTOR",
    "MAX_CONFIG_BYTES",
    "MAX_DEPTH",
    "NPY_BYTES_PER_ITEM",
    "check_depth",
    "check_output_path",
    "check_text",
    "load_npy",
    "max_read_bytes",
    "open_atomic",
    "parse_document",
    "pid_alive",
    "read_bytes",
    "read_config",
    "read_document",
    "read_text",
    "remove_temporary_files",
    "silenced",
    "write_bytes_atomic",
    "write_text_atomic",
]

#: Deepest JSON nesting accepted (mgc's own documents nest at most 6 deep; ``meta`` is free-form).
MAX_DEPTH = 100

#: Peak memory of parsing JSON text with :mod:`json`, per byte of text (measured: 1.53 GB of
#: RSS for a 204 MB instance file, 7.5x; rounded up). A plain file larger than the memory
#: budget divided by this is refused before it is read.
JSON_MEMORY_FACTOR = 10

#: gzip data may expand to at most this many times its compressed size (mgc's own files
#: expand 2-7x; a decompression bomb about 1000x) ...
GZIP_MAX_RATIO = 50
#: ... or to this many bytes, whichever is larger.
GZIP_MIN_ALLOWANCE = 64 * 2**20

_CHUNK = 1 << 20

_KINDS = ((stat.S_ISDIR, "a directory"), (stat.S_ISFIFO, "a FIFO (named pipe)"),
          (stat.S_ISSOCK, "a socket"), (stat.S_ISCHR, "a character device"),
          (stat.S_ISBLK, "a block device"))


def _kind(mode: int) -> str:
    for test, name in _KINDS:
        if test(mode):
            return name
    return "not a regular file"


def _path_error(path: str, exc: OSError, action: str) -> InvalidArgumentError:
    why = exc.strerror or str(exc)
    if exc.errno == errno.ENAMETOOLONG:
        why += f" ({len(os.path.basename(path))} characters in the last name, "
        why += f"{len(path)} in the path)"
    return InvalidArgumentError("", path, f"cannot {action}: {why}", source=path)


def max_read_bytes() -> int:
    """The largest text (decompressed) :func:`read_text` reads by default: the memory budget
    (:func:`mgc.budget.memory_budget_bytes`) over :data:`JSON_MEMORY_FACTOR`."""
    return max(1, memory_budget_bytes() // JSON_MEMORY_FACTOR)


def _open_regular(path: str) -> tuple[int, os.stat_result]:
    """Open ``path`` for reading if it is a regular file, without ever blocking."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise
    except OSError as exc:
        raise _path_error(path, exc, "read it") from None
    except ValueError as exc:  # an embedded NUL byte
        raise InvalidArgumentError("", path, f"cannot read it: {exc}", source=path) from None
    if not stat.S_ISREG(st.st_mode):
        raise InvalidArgumentError("", path, f"is {_kind(st.st_mode)}; mgc reads only regular files",
                                   source=path)
    flags = os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_NOCTTY", 0)
    try:
        fd = os.open(path, flags)
    except FileNotFoundError:
        raise
    except OSError as exc:
        raise _path_error(path, exc, "read it") from None
    st = os.fstat(fd)
    if not stat.S_ISREG(st.st_mode):  # replaced between the two checks
        os.close(fd)
        raise InvalidArgumentError("", path, f"is {_kind(st.st_mode)}; mgc reads only regular files",
                                   source=path)
    return fd, st


def _too_big(source: str, what: str, limit: int) -> FormatError:
    return FormatError("", source, f"{what}, more than the {limit / 2**20:.0f} MiB mgc reads "
                       f"(it would need about {JSON_MEMORY_FACTOR}x that in memory; set "
                       "MGC_MAX_BYTES to change the limit)", source=source)


def _gunzip(fh: Any, compressed: int, source: str, limit: int) -> bytes:
    cap = min(limit, max(GZIP_MIN_ALLOWANCE, GZIP_MAX_RATIO * compressed))
    parts: list[bytes] = []
    total = 0
    try:
        with gzip.GzipFile(fileobj=fh, mode="rb") as gz:
            while True:
                block = gz.read(_CHUNK)
                if not block:
                    break
                total += len(block)
                if total > cap:
                    if cap < limit:
                        raise FormatError(
                            "", source, f"gzip data expands to more than {cap / 2**20:.0f} MiB "
                            f"({GZIP_MAX_RATIO}x its {compressed} compressed bytes): refused as a "
                            "decompression bomb", source=source)
                    raise _too_big(source, "gzip data expands to more than "
                                   f"{cap / 2**20:.0f} MiB", limit)
                parts.append(block)
    except (OSError, EOFError, zlib.error) as exc:
        raise FormatError("", source, f"damaged gzip data: {exc}", source=source) from None
    return b"".join(parts)


def _read_capped(fh: Any, cap: int, expected: int) -> bytes:
    """At most ``cap`` bytes of ``fh``, read in blocks (never a buffer of ``cap`` bytes up
    front: the cap may be far larger than memory, the file's ``expected`` size is not)."""
    parts: list[bytes] = []
    total = 0
    block = max(_CHUNK, min(expected + 1, 64 * _CHUNK))
    while total < cap:
        part = fh.read(min(block, cap - total))
        if not part:
            break
        parts.append(part)
        total += len(part)
    return b"".join(parts)


def read_bytes(path: str | os.PathLike[str], *, max_bytes: int | None = None) -> bytes:
    """The bytes of the regular file ``path`` (gunzipped when it is gzip data), for binary
    formats (``.npy``, ``.npz``); the checks and caps of :func:`read_text`, without decoding.
    """
    source = os.fspath(path)
    if not isinstance(source, str):
        source = os.fsdecode(source)
    if not source:
        raise InvalidArgumentError("file", source, "must be a file name, not empty")
    limit = max_read_bytes() if max_bytes is None else int(max_bytes)
    fd, st = _open_regular(source)
    with os.fdopen(fd, "rb") as fh:
        head = fh.read(2)
        if head == b"\x1f\x8b":
            fh.seek(0)
            raw = _gunzip(fh, st.st_size, source, limit)
        else:
            if st.st_size > limit:
                raise _too_big(source, f"the file has {st.st_size} bytes", limit)
            raw = head + _read_capped(fh, limit + 1 - len(head), st.st_size)
            if len(raw) > limit:  # grew while being read
                raise _too_big(source, "the file has more bytes", limit)
    if not raw.strip():
        raise FormatError("", source, "the file is empty", source=source)
    return raw


def read_text(path: str | os.PathLike[str], *, max_bytes: int | None = None) -> str:
    """The UTF-8 text of the regular file ``path`` (gunzipped when it is gzip data).

    ``max_bytes`` caps the (decompressed) text; default :func:`max_read_bytes`. See the module
    docstring for what is refused and how.
    """
    raw = read_bytes(path, max_bytes=max_bytes)
    source = os.fspath(path)
    try:
        return raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise FormatError("", str(source), f"not UTF-8 text: {exc.reason} at byte {exc.start}",
                          source=str(source)) from None


def read_document(path: str | os.PathLike[str], expected_format: str) -> tuple[dict, int]:
    """Read a JSON document of ``expected_format``; return ``(document, version)``.

    Raises :class:`FormatError` (one line, naming the file) for an empty, truncated,
    non-JSON or non-UTF-8 file, gzip damage, a wrong ``format`` and the limits of the module
    docstring; :class:`InvalidArgumentError` for a path that is not a readable regular file;
    :class:`FileNotFoundError` for a missing one. The version is returned unchecked; the caller
    refuses versions it does not know.
    """
    source = os.fspath(path)
    return parse_document(read_text(path), expected_format, source=str(source))


def parse_document(text: str, expected_format: str, *, source: str | None = None,
                   free_form: tuple[str, ...] | None = None) -> tuple[dict, int]:
    """Parse JSON text of ``expected_format``; return ``(document, version)``.

    The document's nesting and strings are checked (:func:`check_depth`): all of it, or only
    the top-level keys ``free_form`` when the caller checks the structure of the rest itself
    (:mod:`mgc.io` checks everything but ``meta``).
    """
    label = source or "<text>"
    try:
        doc = json.loads(text)
    except json.JSONDecodeError as exc:
        last_line = text.rstrip().count("\n") + 1
        truncated = exc.lineno >= last_line or exc.msg.startswith("Unterminated")
        why = "not valid JSON (truncated?)" if truncated else "not valid JSON"
        raise FormatError("", label, f"{why}: {exc.msg} at line {exc.lineno} column {exc.colno}",
                          source=source) from None
    except RecursionError:
        raise FormatError("", label, f"JSON nested too deeply (mgc reads at most {MAX_DEPTH} levels)",
                          source=source) from None
    except ValueError as exc:  # an integer beyond Python's int-string conversion limit
        raise FormatError("", label, f"a number is too long: {str(exc).split(';')[0]}",
                          source=source) from None
    if not isinstance(doc, dict):
        raise FormatError("", type(doc).__name__, f"must hold a JSON object ({expected_format}), not a JSON {type(doc).__name__}",
                          source=source)
    if free_form is None:
        check_depth(doc, "", source=source)
    else:
        for key in free_form:
            if key in doc:
                check_depth(doc[key], key, source=source, start=1)
    fmt = doc.get("format")
    if fmt != expected_format:
        raise FormatError("format", fmt, f"expected {expected_format!r}", source=source)
    version = doc.get("version")
    if isinstance(version, bool) or not isinstance(version, int):
        raise FormatError("version", version, "must be an integer", source=source)
    return doc, version


def check_text(field: str, value: str, *, source: str | None = None,
               error: type[InvalidArgumentError | FormatError] = FormatError) -> str:
    """Return ``value`` if it is text a UTF-8 file can hold; else an ``error`` (default
    :class:`FormatError`) naming ``field``: a lone surrogate, from ``"\\ud800"`` in JSON or
    from bytes that are not UTF-8 in a command-line argument."""
    if not value.isascii():
        try:
            value.encode("utf-8")
        except UnicodeEncodeError as exc:
            raise error(_label(field), value, f"holds a lone surrogate at position "
                        f"{exc.start}: not valid Unicode text, so no file could store it",
                        source=source) from None
    return value


def _label(text: str) -> str:
    """``text`` with lone surrogates escaped (for a field name built from a JSON key)."""
    return text.encode("utf-8", "backslashreplace").decode("utf-8")


def check_depth(value: Any, field: str = "", *, source: str | None = None, start: int = 0,
                limit: int = MAX_DEPTH) -> None:
    """Refuse JSON data nested deeper than ``limit`` or holding a string (or key) no file can
    store (:func:`check_text`). Iterative: any depth is checked without recursion."""
    stack: list[tuple[Any, int, str]] = [(value, start, field)]
    while stack:
        obj, depth, where = stack.pop()
        if isinstance(obj, str):
            check_text(where or "document", obj, source=source)
            continue
        if not isinstance(obj, (dict, list)):
            continue
        if depth >= limit:
            raise FormatError(where or "document", "...", f"nested more than {limit} levels deep",
                              source=source)
        if isinstance(obj, dict):
            for k, v in obj.items():
                sub = f"{where}.{k}" if where else str(k)
                if isinstance(k, str):
                    check_text(sub, k, source=source)
                if isinstance(v, (dict, list, str)):
                    stack.append((v, depth + 1, sub))
        else:
            for i, v in enumerate(obj):
                if isinstance(v, (dict, list, str)):
                    stack.append((v, depth + 1, f"{where}[{i}]"))


#: A configuration file (TOML or JSON) larger than this is refused before it is read.
MAX_CONFIG_BYTES = 1 << 20

_CONFIG_SUFFIXES = {".toml": "TOML", ".json": "JSON"}


def read_config(path: str | os.PathLike[str], *, max_bytes: int = MAX_CONFIG_BYTES,
                max_depth: int = MAX_DEPTH) -> dict[str, Any]:
    """The table of a TOML (``.toml``) or JSON (``.json``) configuration file, read safely.

    The checks of :func:`read_text` (a regular file only: a FIFO, ``/dev/zero`` or a folder
    is refused at once, never read; gzip data is expanded with the bomb cap), at most
    ``max_bytes`` (default :data:`MAX_CONFIG_BYTES`, 1 MiB) of text, UTF-8, nested at most
    ``max_depth`` levels (a 100,000-deep document is one error, not a RecursionError) and no
    lone surrogates. The top level must be a table (a JSON object). Every problem is one
    :class:`~mgc.errors.FormatError` or :class:`~mgc.errors.InvalidArgumentError` naming the
    file; a missing file raises :class:`FileNotFoundError`. The format comes from the name:
    ``.toml``, else JSON.

    >>> import tempfile, pathlib
    >>> p = pathlib.Path(tempfile.mkdtemp()) / "sweep.toml"
    >>> _ = p.write_text("trials = 3\\n[grid]\\nspeed = [0.5, 1.0]\\n")
    >>> read_config(p)
    {'trials': 3, 'grid': {'speed': [0.5, 1.0]}}
    """
    import tomllib

    source = os.fspath(path)
    if not isinstance(source, str):
        source = os.fsdecode(source)
    text = read_text(source, max_bytes=max_bytes)
    kind = "TOML" if source.lower().endswith(".toml") else "JSON"
    try:
        doc = tomllib.loads(text) if kind == "TOML" else json.loads(text)
    except RecursionError:
        raise FormatError("", source, f"{kind} nested too deeply (mgc reads at most "
                          f"{max_depth} levels)", source=source) from None
    except (tomllib.TOMLDecodeError, json.JSONDecodeError, ValueError) as exc:
        raise FormatError("", source, f"not valid {kind}: {' '.join(str(exc).split())}",
                          source=source) from None
    if not isinstance(doc, dict):
        raise FormatError("", source, f"the {kind} document must be a table (a JSON object), "
                          f"not a {type(doc).__name__}", source=source)
    check_depth(doc, source=source, limit=max_depth)
    return doc


#: Bytes of memory an array entry takes once loaded and converted to float64 (at least 8,
#: the float64 copy; more for wider items).
NPY_BYTES_PER_ITEM = 8


def load_npy(data: bytes, *, source: str, field: str = "") -> np.ndarray:
    """The array of ``.npy`` bytes (a file's, or an ``.npz`` member's), checked before any
    allocation: no Python objects (never unpickled), the header's shape and dtype must not
    declare more data than the bytes hold (a 1,000 x ``S1000000000`` header over a few bytes
    is refused, not allocated), and the array, converted to float64, must fit in the memory
    budget (:func:`mgc.budget.memory_budget_bytes`). Errors are :class:`FormatError`
    naming ``source`` (and ``field``, the member)."""
    fh = io.BytesIO(data)
    try:
        version = np.lib.format.read_magic(fh)
        if version == (1, 0):
            shape, _, dtype = np.lib.format.read_array_header_1_0(fh)
        else:
            shape, _, dtype = np.lib.format.read_array_header_2_0(fh)
    except (ValueError, OSError, EOFError) as exc:
        raise FormatError(field, "", f"not a numpy .npy array: {' '.join(str(exc).split())}",
                          source=source) from None
    if dtype.hasobject:
        raise FormatError(field, str(dtype), "holds Python objects, which mgc does not load "
                          "(save numbers: numpy.save(path, array.astype(float)))", source=source)
    items = math.prod(int(n) for n in shape)
    need = items * max(NPY_BYTES_PER_ITEM, dtype.itemsize)
    budget = memory_budget_bytes()
    if need > budget:
        raise FormatError(field, list(shape), f"a {need / 2**30:.1f} GiB array does not fit in "
                          f"memory ({format_bytes(budget)} allowed; set MGC_MAX_BYTES to change "
                          "the limit)", source=source)
    declared = items * dtype.itemsize
    available = len(data) - fh.tell()
    if declared > available:
        raise FormatError(field, list(shape), f"damaged .npy data: the header declares "
                          f"{format_bytes(declared)} of {dtype.str} data, the file holds "
                          f"{format_bytes(available)}", source=source)
    try:
        return np.load(io.BytesIO(data), allow_pickle=False)
    except (ValueError, OSError, EOFError) as exc:
        raise FormatError(field, list(shape), f"damaged .npy data: {' '.join(str(exc).split())}",
                          source=source) from None


# ---------------------------------------------------------------------- writing
#: Temporary files being written now (removed by :func:`remove_temporary_files`).
_PENDING: set[str] = set()
_PENDING_LOCK = threading.Lock()
_HOST = re.sub(r"[^A-Za-z0-9_-]", "_", socket.gethostname())[:32] or "host"


def remove_temporary_files() -> list[str]:
    """Remove the temporary files of writes still in progress in this process (called from
    the CLI's signal handling before it exits); returns their paths."""
    with _PENDING_LOCK:
        pending = list(_PENDING)
        _PENDING.clear()
    for tmp in pending:
        try:
            os.unlink(tmp)
        except OSError:
            pass
    return pending


def _output_error(path: str, reason: str) -> InvalidArgumentError:
    return InvalidArgumentError("", path, reason, source=path)


def check_output_path(path: str | os.PathLike[str]) -> Path:
    """Check, before any work, that ``path`` can be written as a regular file; return the path
    to write (a symlink to a regular file resolved to its target).

    Refused: an empty name, a name ending in a separator, a missing folder, an existing
    non-regular file (FIFO, device, socket, directory), a symlink loop.
    """
    text = os.fspath(path)
    if not isinstance(text, str):
        text = os.fsdecode(text)
    if not text.strip():
        raise InvalidArgumentError("output", text, "must be a file name, not empty")
    check_text("output", text, error=InvalidArgumentError)
    if text.endswith(("/", os.sep)):
        raise _output_error(text, "must name a file, not a folder")
    target = Path(text)
    try:
        if target.is_symlink():
            target = Path(os.path.realpath(text))
        st = os.stat(target)
    except FileNotFoundError:
        st = None
    except OSError as exc:
        raise _path_error(text, exc, "write it") from None
    if st is not None and not stat.S_ISREG(st.st_mode):
        raise _output_error(text, f"exists and is {_kind(st.st_mode)}; mgc writes only regular "
                            "files and leaves this one alone")
    folder = target.parent if str(target.parent) else Path(".")
    try:
        fst = os.stat(folder)
    except FileNotFoundError:
        raise _output_error(text, f"the folder {str(folder)!r} does not exist") from None
    except OSError as exc:
        raise _path_error(text, exc, "write it") from None
    if not stat.S_ISDIR(fst.st_mode):
        raise _output_error(text, f"{str(folder)!r} is not a folder")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise _output_error(text, f"cannot write into the folder {str(folder)!r}: permission denied")
    return target


def write_text_atomic(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically, gzip-compressed when the name ends in
    ``.gz`` (deterministically: the gzip header carries no time stamp)."""
    try:
        data = text.encode("utf-8")
    except UnicodeEncodeError as exc:
        raise InvalidArgumentError("", os.fspath(path), "the text holds a lone surrogate "
                                   f"at position {exc.start}: not valid Unicode, cannot be written",
                                   source=os.fspath(path)) from None
    if Path(path).name.endswith(".gz"):
        data = gzip.compress(data, compresslevel=6, mtime=0)
    write_bytes_atomic(path, data)


def _temp_prefix(name: str) -> str:
    stem = name if len(name) <= 120 else name[:120]
    return f".{stem}.{_HOST}-{os.getpid()}."


_STALE = re.compile(r"^\.(?P<stem>.*)\.(?P<host>[A-Za-z0-9_-]+)-(?P<pid>\d+)\.[^.]+\.tmp$")


def pid_alive(pid: int) -> bool:
    """Whether process ``pid`` exists on this host (one that is not ours counts as alive)."""
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:
        return True
    return True


def _sweep_stale(folder: Path, name: str) -> None:
    """Remove temporary files of ``name`` left by killed writers on this host (best effort)."""
    stem = name if len(name) <= 120 else name[:120]
    try:
        entries = [e for e in os.scandir(folder) if e.name.startswith(f".{stem}.")]
    except OSError:
        return
    uid = os.getuid() if hasattr(os, "getuid") else None
    for entry in entries:
        match = _STALE.match(entry.name)
        if not match or match["stem"] != stem or match["host"] != _HOST:
            continue
        pid = int(match["pid"])
        if pid == os.getpid() or pid_alive(pid):
            continue
        try:
            st = entry.stat(follow_symlinks=False)
            if stat.S_ISREG(st.st_mode) and (uid is None or st.st_uid == uid):
                os.unlink(entry.path)
        except OSError:
            pass


def write_bytes_atomic(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (see the module docstring for the guarantees).

    Raises :class:`InvalidArgumentError` naming ``path`` when it cannot be written (a special
    file, a missing folder, no permission, a full disk, ...); the old file is then intact.
    """
    with open_atomic(path) as fh:
        fh.write(data)


@contextmanager
def open_atomic(path: str | os.PathLike[str]) -> Iterator[BinaryIO]:
    """``with open_atomic(path) as fh: fh.write(...)``: a binary file to *stream* an output
    into (a long trace, a large table) with the guarantees of :func:`write_bytes_atomic`.

    The data goes to a temporary file ``.NAME.HOST-PID.XXXXXXXX.tmp`` beside the target;
    when the block ends without an error it is flushed to disk and renamed over the target,
    so readers see the old file or the complete new one. On any error (a full disk: ENOSPC,
    EFBIG, a quota), on Ctrl-C and on SIGTERM the temporary file is removed and the old file
    kept; one killed by SIGKILL is swept by the next write of the same target. The target is
    checked first (:func:`check_output_path`): a symlink to a regular file is written
    *through* (its target is replaced, the link stays); a FIFO, device, socket or folder is
    refused and left alone. An :class:`InvalidArgumentError` names ``path``.
    """
    text = os.fspath(path)
    if not isinstance(text, str):
        text = os.fsdecode(text)
    target = check_output_path(text)
    folder = target.parent if str(target.parent) else Path(".")
    _sweep_stale(folder, target.name)
    try:
        old = os.stat(target)
    except OSError:
        old = None
    try:
        fd, tmp = tempfile.mkstemp(prefix=_temp_prefix(target.name), suffix=".tmp", dir=folder)
    except OSError as exc:
        raise _path_error(text, exc, "write it") from None
    with _PENDING_LOCK:
        _PENDING.add(tmp)
    in_body = False
    try:
        fh = os.fdopen(fd, "wb")
        if old is not None:
            os.chmod(tmp, stat.S_IMODE(old.st_mode))
            try:
                os.chown(tmp, old.st_uid, old.st_gid)
            except OSError:
                pass  # not permitted: the file now belongs to whoever wrote it
        else:
            os.chmod(tmp, 0o666 & ~_umask())  # mkstemp creates 0600; give the usual file mode
        with fh:
            in_body = True
            yield _Writes(fh)  # type: ignore[misc]
            in_body = False
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, target)
    except BaseException as exc:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        # The caller's own errors pass through; a failed write (a full disk) names the output.
        if isinstance(exc, OSError) and (not in_body or getattr(exc, "_mgc_write", False)):
            raise _path_error(text, exc, "write it (the old file, if any, is kept)") from None
        raise
    finally:
        with _PENDING_LOCK:
            _PENDING.discard(tmp)


class _Writes:
    """The file object :func:`open_atomic` yields: writes that fail (a full disk) are marked
    as the output's failure, whatever the caller does around them."""

    def __init__(self, fh: BinaryIO) -> None:
        self._fh = fh

    def write(self, data: bytes) -> int:
        try:
            return self._fh.write(data)
        except OSError as exc:
            exc._mgc_write = True  # type: ignore[attr-defined]
            raise

    def flush(self) -> None:
        try:
            self._fh.flush()
        except OSError as exc:
            exc._mgc_write = True  # type: ignore[attr-defined]
            raise

    def __getattr__(self, name: str) -> Any:
        return getattr(self._fh, name)


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


@contextmanager
def silenced(fd: int) -> Iterator[None]:
    """Point file descriptor ``fd`` (1 or 2) at /dev/null inside the block, for output that C
    code or a child process writes straight to it (HiGHS's banner, the resource tracker's
    warnings); Python's buffered stream on it is flushed first, and ``fd`` restored after."""
    import sys

    stream = {1: sys.stdout, 2: sys.stderr}.get(fd)
    if stream is not None:
        stream.flush()
    saved = os.dup(fd)
    devnull = os.open(os.devnull, os.O_WRONLY)
    try:
        os.dup2(devnull, fd)
        yield
    finally:
        os.dup2(saved, fd)
        os.close(saved)
        os.close(devnull)
