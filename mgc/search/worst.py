"""The worst-case table: for each size and method, the worst ratio and what is proven about it.

:func:`worst_table` runs the exact search (:func:`mgc.search.search` with ``exact=True``)
for every (size, method) pair and reports, per cell, the worst verified ratio (of the shrunk
instance), the infimum the LPs give (and whether an instance attains it), the *status*:

``proven (exhaustive)``
    every structure of the size was solved: the infimum is the exact worst ratio over the
    instances of that size with at most ``levels`` quality levels per target (any qualities
    when ``levels`` is None); for lp-round over its generic instances (unique LP optimum,
    strict rounding picks, :mod:`mgc.search.exact`);
``proven (guarantee)``
    the infimum equals the method's proven lower bound (:func:`mgc.search.guarantee`), so it
    is the exact worst over *all* instances of the size;
``upper bound``
    the worst found (the true worst ratio is at most this);

with the instance, the LP solves and the seconds. ``mgc worst`` prints it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from mgc import tolerances
from mgc.errors import InvalidArgumentError
from mgc.instance import Instance
from mgc.io import to_document
from mgc.search.driver import search
from mgc.search.exact import EXACT_METHODS
from mgc.search.objective import is_relaxation, parse_objective

__all__ = ["WorstRow", "worst_table", "DEFAULT_METHODS", "objective_of", "format_rows",
           "render_table"]

#: The methods of the table by default (every method with an exact adversary but the cvxpy twin).
DEFAULT_METHODS = ("greedy", "lazy-greedy", "local-search", "non-oblivious-local-search",
                   "lp-round", "lp")


def objective_of(method: str) -> str:
    """``"opt/lp"`` for the LP relaxations, ``"METHOD/opt"`` otherwise."""

    return f"opt/{method}" if is_relaxation(method) else f"{method}/opt"


@dataclass
class WorstRow:
    """One cell of the table (see the module docstring for ``status``)."""

    sizes: tuple[int, int, int]
    method: str
    objective: str
    levels: int | None
    ratio: float
    infimum: float
    attained: bool
    status: str
    guarantee: float | None
    instance: Instance | None
    instance_sizes: list[int] | None
    structures: int
    lp_solves: int
    seconds: float
    violation: str | None

    def to_dict(self) -> dict[str, Any]:

        return {"sizes": list(self.sizes), "method": self.method, "objective": self.objective,
                "levels": self.levels, "ratio": self.ratio, "infimum": self.infimum,
                "attained": self.attained, "status": self.status, "guarantee": self.guarantee,
                "instance_sizes": self.instance_sizes, "structures": self.structures,
                "lp_solves": self.lp_solves, "seconds": self.seconds, "violation": self.violation,
                "instance": None if self.instance is None else to_document(self.instance)}


def _status(exact: dict[str, Any]) -> str:
    proof = exact.get("proof")
    return f"proven ({proof})" if proof else "upper bound"


def worst_table(sizes: Sequence[tuple[int, int, int]], methods: Sequence[str] = DEFAULT_METHODS, *,
                levels: int | None = None, solves: int | None = None, seconds: float | None = None,
                rng: int = 0, max_structures: int | None = None,
                progress: Callable[[str], None] | None = None,
                failures: list[str] | None = None) -> list[WorstRow]:
    """The exact search for every size x method (in this process), in order.

    ``solves`` / ``seconds`` are the budget per cell (LP solves / wall time; default 20000
    solves); ``progress(text)`` is called after each cell. With a ``failures`` list, a cell
    that fails (a solver error, the machine out of memory; not bad arguments) is added to it
    as one line and the other cells go on; without one the error is raised.
    """

    for method in methods:
        if method not in EXACT_METHODS:
            raise InvalidArgumentError("methods", method,
                                       f"no exact adversary; known: {', '.join(EXACT_METHODS)}")
    rows = []
    for (k, m, n) in sizes:
        for method in methods:
            objective = objective_of(method)
            try:
                rep = search(k, m, n, objective=objective, exact=True, levels=levels,
                             solves=solves, seconds=seconds, rng=rng,
                             max_structures=max_structures)
            except InvalidArgumentError:
                raise
            except Exception as exc:  # noqa: BLE001 - one failed cell, reported by the caller
                if failures is None:
                    raise
                failures.append(f"{k}x{m}x{n} {method}: {type(exc).__name__}: {exc}")
                continue
            ex = rep.exact or {}
            inst = rep.shrunk
            g = parse_objective(objective).guarantee(k)
            row = WorstRow(sizes=(k, m, n), method=method, objective=objective, levels=levels,
                           ratio=1.0 if rep.shrunk_ratio is None else rep.shrunk_ratio,
                           infimum=float(ex.get("infimum", 1.0)), attained=bool(ex.get("attained", True)),
                           status=_status(ex), guarantee=None if g is None else g[0], instance=inst,
                           instance_sizes=None if inst is None else
                           [inst.n_robots, int(inst.trajectory_counts.max()), inst.n_targets],
                           structures=int(ex.get("structures", 0)),
                           lp_solves=int(ex.get("lp_solves", 0)), seconds=rep.seconds,
                           violation=rep.violation)
            rows.append(row)
            if progress is not None:
                progress(f"{k}x{m}x{n} {method}: {row.ratio:.6f} {row.status}")
    return rows


def _fmt_ratio(row: WorstRow) -> str:
    if abs(row.ratio - row.infimum) <= tolerances.VALUE_EQUAL:  # ratios: at most 1
        return f"{row.ratio:.6f}"
    return f"{row.infimum:.6f} (approached; instance {row.ratio:.6f})"


def format_rows(rows: Sequence[WorstRow], *, markdown: bool = False) -> str:
    """The table as aligned text, or as a Markdown table."""
    head = ("size", "method", "worst ratio", "attained", "status", "guarantee", "instance",
            "structures", "LPs", "seconds")
    body = []
    for r in rows:
        body.append(("x".join(map(str, r.sizes)), r.objective, _fmt_ratio(r),
                     "yes" if r.attained else "no (supremum)", r.status,
                     "-" if r.guarantee is None else f"{r.guarantee:.6f}",
                     "-" if r.instance_sizes is None else "x".join(map(str, r.instance_sizes)),
                     str(r.structures), str(r.lp_solves), f"{r.seconds:.1f}"))
    return render_table(head, body, markdown=markdown)


def render_table(head: Sequence[str], body: Sequence[Sequence[str]], *, markdown: bool = False) -> str:
    """Rows of cells as aligned text (two spaces between columns) or a Markdown table."""
    if markdown:
        lines = ["| " + " | ".join(head) + " |", "|" + " --- |" * len(head)]
        lines += ["| " + " | ".join(row) + " |" for row in body]
        return "\n".join(lines)
    table = [tuple(head), *map(tuple, body)]
    widths = [max(len(row[i]) for row in table) for i in range(len(head))]
    return "\n".join("  ".join(c.ljust(w) for c, w in zip(row, widths)).rstrip() for row in table)
