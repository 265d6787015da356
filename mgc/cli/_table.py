"""Plain-text tables for the commands' human-readable output."""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any


def print_table(rows: Sequence[Sequence[object]], *, right: bool = False) -> None:
    """Print ``rows`` (the first is the header) in columns two spaces apart, left-aligned (or
    right-aligned, for numbers), without trailing blanks."""
    cells = [[str(c) for c in row] for row in rows]
    widths = [max(len(row[i]) for row in cells) for i in range(len(cells[0]))]
    for row in cells:
        line = "  ".join(c.rjust(w) if right else c.ljust(w) for c, w in zip(row, widths))
        print(line.rstrip())


def run_counts(report: Any, noun: str) -> str:
    """The one line that ends a study run's text output (``mgc compare``, ``mgc sweep``): how
    many of the run's ``noun`` (jobs, trials) were computed -- and of those, how many because a
    stored row failed its check --, answered from the store, failed, and not stored because the
    cluster or the machine failed under them; ``report`` is a :mod:`mgc.studies.runner` report."""
    again = (f" ({report.recomputed} of them stored rows that failed their check)"
             if report.recomputed else "")
    failed = (f" ({report.failed} not stored: the cluster or the machine failed under them)"
              if report.failed else "")
    return (f"{len(report.rows)} {noun}: {report.computed} computed{again}, "
            f"{report.from_store} from the store, {report.errors} errors{failed}, "
            f"{report.seconds:.2f} s")
