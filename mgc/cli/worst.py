"""Each method's worst ratio at each size, and whether it is proven: ``mgc worst``.

``mgc worst --sizes 2x2x2,2x2x4 --methods greedy,local-search,lp [--levels L] [--json]``;
``mgc worst --methods info-greedy --graphs all --sizes 4x2x4`` for every information graph.

Sizes are checked before any work, as ``mgc search`` checks them (``--force`` for sizes above
10000 entries). Exit status: 0 when every cell finished without a solver bug; 1 when a cell
failed or found one, after printing (and saving) the cells that finished; 2 for bad input.
"""

from __future__ import annotations

import argparse

NAME = "worst"
HELP = ("the worst ratio of each method at each size, by the exact adversary, and whether it "
        "is proven")


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--sizes", default="2x2x2,2x2x3,2x2x4", metavar="KxMxN,...",
                        help="most robots x trajectories x targets, comma-separated "
                             "(default 2x2x2,2x2x3,2x2x4)")
    parser.add_argument("--methods", default=None, metavar="M,...",
                        help="methods with an exact adversary (default greedy, lazy-greedy, "
                             "local-search, non-oblivious-local-search, lp-round, lp)")
    parser.add_argument("--levels", type=int, default=None, metavar="L",
                        help="at most L distinct qualities per target (1: weighted set systems; "
                             "default any)")
    budget = parser.add_mutually_exclusive_group()
    budget.add_argument("--solves", type=int, default=None, metavar="N",
                        help="LP solves per cell (default 20000)")
    budget.add_argument("--seconds", type=float, default=None, metavar="S", help="seconds per cell")
    parser.add_argument("--max-structures", type=int, default=None, metavar="N",
                        help="enumerate a size when it has at most N structures (default 3000)")
    parser.add_argument("--seed", type=int, default=0, help="seed of the annealing over structures (default: 0)")
    parser.add_argument("--graphs", metavar="G,...",
                        help="with --methods info-greedy: the information graphs, each size's k "
                             "robots: all (every DAG up to isomorphism), complete, empty, path, "
                             "star-in, star-out or mgc-network files; one row per graph, its worst "
                             "ratio beside the bound 1/(1 + alpha)")
    parser.add_argument("--output-dir", dest="save", metavar="DIR", help="write each cell's worst instance to DIR")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--force", action="store_true",
                        help="take sizes above 10000 quality entries (k x m x n) too")


def run(args: argparse.Namespace) -> int:
    import sys

    from mgc.cli.search import MAX_SEARCH_ENTRIES, parse_sizes
    from mgc.search.worst import DEFAULT_METHODS, format_rows, worst_table

    sizes = parse_sizes(args.sizes, max_entries=None if args.force else MAX_SEARCH_ENTRIES)
    if args.graphs is not None:
        return _graphs(args, sizes)
    methods = DEFAULT_METHODS if args.methods is None else \
        tuple(dict.fromkeys(s.strip() for s in args.methods.split(",") if s.strip()))
    failures: list[str] = []
    rows = worst_table(sizes, methods, levels=args.levels, solves=args.solves,
                       seconds=args.seconds, rng=args.seed, max_structures=args.max_structures,
                       progress=None if args.json else lambda text: print(text, file=sys.stderr),
                       failures=failures)
    return _emit(args, rows, format_rows(rows),
                 "worst ratio: verified on the instance (ILP and brute force agree on OPT); "
                 "proven (exhaustive): every structure of the size; proven (guarantee): equals "
                 "the method's proven bound; upper bound: the worst found", "SOLVER BUG",
                 failures)


def _emit(args: argparse.Namespace, rows, table: str, legend: str, alarm: str,
          failures: list[str] | None = None) -> int:
    """Save the instances, print the table (or JSON), the violations and the failed cells;
    the exit status (1 if any cell found a violation or failed)."""
    import json
    import os
    import sys

    from mgc.io import save

    if args.save:
        os.makedirs(args.save, exist_ok=True)
        for r in rows:
            if r.instance is not None:
                save(r.instance, os.path.join(args.save, f"{r.instance.name}.json"))
    violations = [r.violation for r in rows if r.violation]
    if args.json:
        print(json.dumps({"rows": [r.to_dict() for r in rows], "violations": violations},
                         allow_nan=False))
    else:
        print(table)
        print(legend)
    for v in violations:
        print(f"mgc worst: {alarm}: {v}", file=sys.stderr)
    for f in failures or ():
        print(f"mgc worst: error: {f}", file=sys.stderr)
    return 1 if violations or failures else 0


def _graphs(args: argparse.Namespace, sizes) -> int:
    import sys

    from mgc.errors import InvalidArgumentError
    from mgc.search.exact.graphs import format_graph_rows, graph_table

    if args.methods not in (None, "info-greedy"):
        raise InvalidArgumentError("--methods", args.methods, "--graphs is for info-greedy only")
    rows = graph_table(sizes, args.graphs, levels=args.levels, solves=args.solves,
                       seconds=args.seconds, rng=args.seed, max_structures=args.max_structures,
                       progress=None if args.json else lambda text: print(text, file=sys.stderr))
    return _emit(args, rows, format_graph_rows(rows),
                 "worst ratio: of a verified instance (info-greedy run on it with the graph; ILP "
                 "and brute force agree on OPT); bound: 1/(1 + alpha), proven for every graph; "
                 "family: the simple bad family's 1/t; proven (guarantee): the bound is "
                 "attained, so it is the worst; upper bound: the worst found", "COUNTEREXAMPLE")
