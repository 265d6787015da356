"""Reading and writing files: versioned JSON documents, atomic writes.

Every file mgc writes (instances, results, tables, figures, reports) goes through
:func:`write_bytes_atomic`: the data is written to a temporary file in the same folder, flushed
to disk, then renamed over the target, so readers see the old file or the new one, never a
part, and an interrupted write leaves no truncated file. Every versioned JSON document
(``mgc-instance``, ``mgc-result``, ...) is read through :func:`read_document`, which gives one
:class:`mgc.errors.FormatError` line naming the file for anything unreadable.

This module knows nothing about instances or results; :mod:`mgc.io` and :mod:`mgc.result`
build their formats on it.
"""

from __future__ import annotations

import gzip
import json
import os
import tempfile
import zlib
from pathlib import Path

from mgc.errors import FormatError

__all__ = ["read_document", "parse_document", "write_text_atomic", "write_bytes_atomic"]


def read_document(path: str | os.PathLike[str], expected_format: str) -> tuple[dict, int]:
    """Read a JSON document of ``expected_format``; return ``(document, version)``.

    Raises :class:`FormatError` (one line, naming the file) for an empty, truncated,
    non-JSON or non-UTF-8 file, gzip damage, or a wrong ``format``. The version is returned
    unchecked; the caller refuses versions it does not know.
    """
    path = Path(path)
    raw = path.read_bytes()  # FileNotFoundError / IsADirectoryError propagate as such
    source = str(path)
    if raw[:2] == b"\x1f\x8b":
        try:
            raw = gzip.decompress(raw)
        except (OSError, EOFError, zlib.error) as exc:
            raise FormatError("", source, f"damaged gzip data: {exc}", source=source) from None
    if not raw.strip():
        raise FormatError("", source, "the file is empty", source=source)
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise FormatError("", source, f"not UTF-8 text: {exc.reason} at byte {exc.start}",
                          source=source) from None
    return parse_document(text, expected_format, source=source)


def parse_document(text: str, expected_format: str, *, source: str | None = None) -> tuple[dict, int]:
    """Parse JSON text of ``expected_format``; return ``(document, version)``."""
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
        raise FormatError("", label, "JSON nested too deeply", source=source) from None
    if not isinstance(doc, dict):
        raise FormatError("", type(doc).__name__, f"must hold a JSON object ({expected_format}), not a JSON {type(doc).__name__}",
                          source=source)
    fmt = doc.get("format")
    if fmt != expected_format:
        raise FormatError("format", fmt, f"expected {expected_format!r}", source=source)
    version = doc.get("version")
    if isinstance(version, bool) or not isinstance(version, int):
        raise FormatError("version", version, "must be an integer", source=source)
    return doc, version


def write_text_atomic(path: str | os.PathLike[str], text: str) -> None:
    """Write ``text`` (UTF-8) to ``path`` atomically, gzip-compressed when the name ends in
    ``.gz`` (deterministically: the gzip header carries no time stamp)."""
    data = text.encode("utf-8")
    if Path(path).name.endswith(".gz"):
        data = gzip.compress(data, compresslevel=6, mtime=0)
    write_bytes_atomic(path, data)


def write_bytes_atomic(path: str | os.PathLike[str], data: bytes) -> None:
    """Write ``data`` to ``path`` atomically.

    The data goes to a temporary file in the same folder, is flushed to disk, then renamed
    over ``path``: readers see the old file or the new one, never a part.
    """
    path = Path(path)
    folder = path.parent if str(path.parent) else Path(".")
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=folder)
    try:
        os.chmod(tmp, 0o666 & ~_umask())  # mkstemp creates 0600; give the usual file mode
        with os.fdopen(fd, "wb") as fh:
            fh.write(data)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        try:
            os.unlink(tmp)
        except FileNotFoundError:
            pass
        raise


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask
