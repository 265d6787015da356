"""``mgc sweep CONFIG``: a grid of simulated trials on the study runner.

    mgc sweep sweep.toml [-o TABLE.csv] [--store PATH.sqlite] [--workers N
              | --scheduler tcp://HOST:PORT | --scheduler-file FILE] [--json] [--no-progress]

CONFIG is a TOML or JSON file (see :mod:`mgc.sim.sweep`): ``trials``, ``seed``, a ``[base]``
table of parameters and a ``[grid]`` table of lists. Every trial is checked before any runs;
each finished trial is written to the SQLite store at once, so a killed sweep resumes where it
stopped and a repeated one is answered from the store. Prints the mean of each grid point
with its 95% confidence interval; ``-o`` writes the tidy table (one row per trial).
Exit status 0 when every trial ran, 1 when some failed (after writing and printing what
finished, the failures named), 2 for bad input (before any work).
"""

from __future__ import annotations

import argparse

NAME = "sweep"
HELP = "run a grid of simulated trials (TOML/JSON) on local processes or Dask; tidy CSV out"


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("config", metavar="CONFIG", help="sweep file (.toml or .json)")
    parser.add_argument("-o", "--output", dest="out", metavar="TABLE.csv",
                        help="write one row per trial (.csv, or .parquet with pyarrow)")
    parser.add_argument("--store", default=None, metavar="PATH.sqlite",
                        help="result store (default .mgc/studies.sqlite; 'none' for none)")
    parser.add_argument("--workers", "-j", type=int, default=None, metavar="N",
                        help="local worker processes (default: the CPUs; 0 runs in this process)")
    parser.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                        help="run on this Dask distributed scheduler instead")
    parser.add_argument("--scheduler-file", metavar="FILE", help="a Dask scheduler file instead")
    parser.add_argument("--retry-errors", action="store_true", help="rerun trials stored as errors")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument("--force", action="store_true", help="run a sweep beyond the size "
                        "limits (mgc.sim.sweep.MAX_TRIALS, the work limits of mgc.sim.cost)")


def run(args: argparse.Namespace) -> int:
    import json

    from mgc.cli._table import print_table, run_counts
    from mgc.cli.simulate import check_table_path
    from mgc.sim.sweep import Sweep, aggregate, run_sweep
    from mgc.studies.comparison import DEFAULT_STORE
    from mgc.studies.store import Store, write_table
    from mgc.validation import check_int

    sweep = Sweep.from_file(args.config, force=args.force)  # every trial checked, before any work
    if args.out:
        check_table_path(args.out, (".csv", ".parquet"), "--output")
    if args.workers is not None:
        check_int("--workers", args.workers, minimum=0)
    store_path = args.store or DEFAULT_STORE
    store = Store(":memory:" if store_path == "none" else store_path)
    try:
        report = run_sweep(sweep, store=store, workers=args.workers, scheduler=args.scheduler,
                           scheduler_file=args.scheduler_file, retry_errors=args.retry_errors,
                           progress=not args.no_progress)
    finally:
        store.close()
    if args.out:
        write_table(report.rows, args.out)
    points = aggregate(report.rows, report.keys)
    if args.json:
        print(json.dumps({"points": points, "trials": len(report.rows),
                          "computed": report.computed, "from_store": report.from_store,
                          "errors": report.errors, "failed": report.failed,
                          "recomputed": report.recomputed,
                          "seconds": report.seconds, "table": args.out}, allow_nan=False))
        return 1 if report.errors else 0
    head = (*report.keys, "trials", "mean tracked [95% CI]", "mean quality [95% CI]",
            "planner s")
    table = [head]
    for p in points:
        table.append((*(str(p[k]) for k in report.keys), str(p["trials"]),
                      f"{p['mean_tracked']:.2f} [{p['mean_tracked_low']:.2f}, "
                      f"{p['mean_tracked_high']:.2f}]",
                      f"{p['mean_quality']:.3f} [{p['mean_quality_low']:.3f}, "
                      f"{p['mean_quality_high']:.3f}]", f"{p['planner_seconds']:.3g}"))
    print_table(table)
    for r in report.rows:
        if r["error"]:
            print(f"error: trial {r['trial']} seed {r['seed']}: {r['error']}")
    print(run_counts(report, "trials") + (f"; table written to {args.out}" if args.out else ""))
    return 1 if report.errors else 0
