"""Plain-text tables for the commands' human-readable output."""

from __future__ import annotations

from collections.abc import Sequence


def print_table(rows: Sequence[Sequence[object]], *, right: bool = False) -> None:
    """Print ``rows`` (the first is the header) in columns two spaces apart, left-aligned (or
    right-aligned, for numbers), without trailing blanks."""
    cells = [[str(c) for c in row] for row in rows]
    widths = [max(len(row[i]) for row in cells) for i in range(len(cells[0]))]
    for row in cells:
        line = "  ".join(c.rjust(w) if right else c.ljust(w) for c, w in zip(row, widths))
        print(line.rstrip())
