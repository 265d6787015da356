"""CSV tables: the rows of a (possibly gzip-compressed) text file, read once and checked.

:func:`read_table` reads a file through :mod:`mgc.files` (regular files only, capped reads),
drops comment (``#``) and blank lines, guesses the separator (``,``, ``;`` or tab) from the
first row, takes a first row that is not all numbers as the header, and refuses rows of
different lengths; :func:`numbers` turns a column into finite floats. Every problem is one
:class:`~mgc.errors.FormatError` naming the file, the line, the column and the value.
"""

from __future__ import annotations

import csv
import hashlib
import io
import math
import os
from dataclasses import dataclass

import numpy as np

from mgc.errors import FormatError
from mgc.files import read_text

__all__ = ["Table", "read_table", "number", "numbers", "column_label"]


@dataclass(frozen=True)
class Table:
    """The rows of a CSV file: ``header`` (or None), ``rows`` of stripped fields, the file
    ``lines`` they came from, and the ``sha256`` of the (decompressed) text."""

    source: str
    header: tuple[str, ...] | None
    rows: list[list[str]]
    lines: list[int]  # the file line of each row
    sha256: str  # of the (decompressed) text


def read_table(path: str | os.PathLike[str]) -> Table:
    """Rows of a CSV file (comments and blank lines dropped), with a header when its first
    row is not all numbers."""
    source = os.fsdecode(os.fspath(path))
    text = read_text(path)
    digest = hashlib.sha256(text.encode("utf-8")).hexdigest()
    if text.startswith("\ufeff"):
        text = text[1:]
    first = next((ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")), "")
    delimiter = ","
    if "," not in first:
        delimiter = "\t" if "\t" in first else (";" if ";" in first else ",")
    reader = csv.reader(io.StringIO(text), delimiter=delimiter, skipinitialspace=True,
                        strict=True)
    rows: list[list[str]] = []
    lines: list[int] = []
    try:
        for row in reader:
            if not row or all(not f.strip() for f in row) or row[0].lstrip().startswith("#"):
                continue
            rows.append([f.strip() for f in row])
            lines.append(reader.line_num)
    except csv.Error as exc:
        raise FormatError(f"line {reader.line_num}", "", f"not CSV: {exc}", source=source) from None
    if not rows:
        raise FormatError("", source, "no rows (an empty CSV file)", source=source)
    header = None
    if any(number(f) is None for f in rows[0] if f):
        header = tuple(rows[0])
        rows, lines = rows[1:], lines[1:]
        if len(set(h.lower() for h in header)) != len(header):
            dup = next(h for h in header if [x.lower() for x in header].count(h.lower()) > 1)
            raise FormatError(f"line {lines[0] - 1 if lines else 1}, header", dup,
                              "the same column is named twice", source=source)
    width = len(header) if header is not None else len(rows[0]) if rows else 0
    for row, line in zip(rows, lines):
        if len(row) != width:
            what = "the header's" if header is not None else "the first row's"
            raise FormatError(f"line {line}", len(row), f"fields, {what} {width}: every row needs "
                              "the same number of fields", source=source)
    return Table(source, header, rows, lines, digest)


def number(text: str) -> float | None:
    try:
        return float(text)
    except ValueError:
        return None


def column_label(table: Table, col: int) -> str:
    return repr(table.header[col]) if table.header is not None else str(col + 1)


def numbers(table: Table, col: int, *, empty: float | None = None,
            limit: float | None = None) -> np.ndarray:
    """Column ``col`` as finite floats (at most ``limit`` in magnitude); the first bad cell is
    an error naming line and column."""
    out = np.empty(len(table.rows))
    for r, row in enumerate(table.rows):
        text = row[col]
        if not text and empty is not None:
            out[r] = empty
            continue
        value = number(text)
        if value is None or not math.isfinite(value) or (limit is not None and abs(value) > limit):
            if value is None:
                why = "not a number"
            elif not math.isfinite(value):
                why = "not a finite number"
            else:
                why = f"a coordinate beyond {limit:g} (distances between such positions overflow)"
            raise FormatError(f"line {table.lines[r]}, column {column_label(table, col)}", text,
                              why, source=table.source)
        out[r] = value
    return out
