"""``mgc compare``: several methods on many instance files or folders; ratios to the best known.

``mgc compare FILES|DIRS... --methods greedy,lazy-greedy,ilp,lp [--json | --csv] [--plot FILE]``

A directory stands for the instance files under it (``mgc compare instances/geometric/``).
The table has one row per file and method, then one line per method: mean, median and worst
ratio to the best known value, and mean time. ``--plot FILE`` draws ratio and time per method
(format from the extension; ``--dpi`` for raster formats).

Stored rows are checked before they are shown (a row that fails is computed again; the last
line says how many were), and a solutions file's claims are checked against the run's own
proofs (a contradiction is one line naming the file and the entry, exit 2).

Exit status: 0 when every job ended ok; 1 when a job failed (an error row, or a job not
stored: the cluster or the machine failed under it; the table lists them, after writing what
finished) or the Dask scheduler was lost (one line says what the store kept); 2 for bad input
(an empty name, more than ``--max-files`` files, a contradicted solutions file); 130/143 when
interrupted (one line says how many jobs are in the store).
"""

from __future__ import annotations

import argparse

NAME = "compare"
HELP = "run several methods on instance files; objective, bound, ratio to the best known, time"


#: ``--time-limit``'s default, seconds per job: one ``ilp`` job on ``instances/geometric/``
#: ran 211 s without it (issue 25); at the limit an exact method keeps its incumbent and bound.
DEFAULT_TIME_LIMIT = 60.0

#: Without a terminal, a progress line on stderr at most this often (and one at the end).
PROGRESS_SECONDS = 10.0


def _time_limit(text: str) -> float | None:
    if text.strip().lower() in ("none", "inf"):
        return None
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected seconds or 'none', got {text!r}") from None
    return value  # the library checks the value (time_limit = -1: must be > 0)


def _where(store_path: str) -> str:
    """Where the store is, said in full (``none``: no store)."""
    import os

    return "none (nothing kept)" if store_path == "none" else os.path.abspath(store_path)


def _progress(off: bool):
    """The runner's progress: False with ``--no-progress`` (and with ``--json`` or ``--csv``:
    machine output, whose reader wants stderr for problems only); a bar on a terminal (True); else a
    callback printing one line on stderr at most every :data:`PROGRESS_SECONDS` s and at the
    end, so a log or CI shows that the run moves."""
    import sys
    import time

    if off:
        return False
    if sys.stderr.isatty():
        return True
    state = {"done": 0, "failed": 0, "start": time.monotonic(), "last": time.monotonic()}

    def line(outcome) -> None:
        now = time.monotonic()
        if outcome is not None:
            state["done"] += 1
            state["failed"] += not outcome.ok
            if now - state["last"] < PROGRESS_SECONDS:
                return
        elif not state["done"]:
            return  # nothing ran (refused before any job): no line
        state["last"] = now
        print(f"mgc compare: {state['done']} jobs finished ({state['failed']} errors) in "
              f"{now - state['start']:.0f} s" + (", done" if outcome is None else ""),
              file=sys.stderr, flush=True)
    return line


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("files", nargs="+", metavar="FILE",
                        help="mgc-instance files, or directories: the *.json and *.json.gz "
                             "instance files under them, in path order")
    parser.add_argument("--methods", "-m", default="greedy,lazy-greedy,ilp,lp",
                        help="comma-separated method names (default greedy,lazy-greedy,ilp,lp)")
    parser.add_argument("--time-limit", type=_time_limit, default=DEFAULT_TIME_LIMIT, metavar="S",
                        help="seconds per solve, 'none' for no limit; exact methods at the limit "
                             f"report their incumbent and bound (default {DEFAULT_TIME_LIMIT:g})")
    parser.add_argument("--option", action="append", default=[], metavar="METHOD:KEY=VALUE",
                        help="an option of one method, VALUE parsed as JSON if it can be (repeatable)")
    parser.add_argument("--workers", "-j", type=int, default=None, metavar="N",
                        help="local worker processes (default: the CPUs; 0 runs in this process)")
    parser.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                        help="run on this Dask distributed scheduler instead of local processes")
    parser.add_argument("--scheduler-file", metavar="FILE", help="a Dask scheduler file instead")
    parser.add_argument("--store", default=None, metavar="PATH.sqlite",
                        help="result store (default .mgc/studies.sqlite; 'none' for no store); "
                             "jobs already in it are not run again")
    parser.add_argument("--retry-errors", action="store_true", help="rerun jobs stored as errors")
    parser.add_argument("--solutions", metavar="solutions.json",
                        help="solutions file with best known values, matched by content hash "
                             "(default: the instance library's instances/solutions.json)")
    out = parser.add_mutually_exclusive_group()
    out.add_argument("--json", action="store_true", help="print one JSON object")
    out.add_argument("--csv", action="store_true", help="print CSV")
    parser.add_argument("--table", metavar="PATH", help="also write the rows to PATH (.csv, or "
                        ".parquet when pyarrow is installed)")
    parser.add_argument("--plot", metavar="FILE", default=None,
                        help="draw ratio and time per method (.png, .pdf, .svg, .eps, .ps)")
    parser.add_argument("--dpi", type=float, default=None,
                        help="resolution of a raster --plot (default: the house style's 200)")
    parser.add_argument("--max-files", type=int, default=None, metavar="N",
                        help="compare at most N instance files (default 1000; the folders "
                             "given are counted before any file is read)")
    parser.add_argument("--no-progress", action="store_true",
                        help="no progress (a bar on a terminal, else a line on stderr every "
                             f"{PROGRESS_SECONDS:g} s and at the end)")


def _method_options(pairs: list[str]) -> dict:
    import json

    from mgc.errors import InvalidArgumentError

    out: dict = {}
    for pair in pairs:
        method, sep, rest = pair.partition(":")
        key, sep2, value = rest.partition("=")
        if not sep or not sep2 or not method or not key:
            raise InvalidArgumentError("--option", pair, "must be METHOD:KEY=VALUE")
        try:
            parsed = json.loads(value)
        except json.JSONDecodeError:
            parsed = value
        out.setdefault(method, {})[key.replace("-", "_")] = parsed
    return out


def _num(v, fmt: str = ".6g") -> str:
    return "-" if v is None else format(v, fmt)


def _print_table(table: list[tuple]) -> None:
    widths = [max(len(str(row[i])) for row in table) for i in range(len(table[0]))]
    for row in table:
        print("  ".join(str(c).ljust(w) for c, w in zip(row, widths)).rstrip())


def run(args: argparse.Namespace) -> int:
    import json
    import sys

    from mgc.files import check_output_path
    from mgc.studies.comparison import DEFAULT_STORE, MAX_FILES, compare
    from mgc.studies.store import Store, table_text, write_table

    from mgc.errors import InvalidArgumentError

    if args.table is not None:
        check_output_path(args.table)
    if args.plot is not None:  # before the work: a bad extension or folder is refused at once
        from mgc.plotting import check_path

        check_output_path(args.plot)
        check_path(args.plot, dpi=args.dpi)
    elif args.dpi is not None:
        raise InvalidArgumentError("--dpi", args.dpi, "applies only with --plot")
    max_files = MAX_FILES if args.max_files is None else args.max_files
    if max_files < 1:
        raise InvalidArgumentError("--max-files", args.max_files, "must be >= 1")
    store_path = DEFAULT_STORE if args.store is None else args.store
    store = Store(":memory:" if store_path == "none" else store_path)
    try:
        report = compare(args.files, args.methods, store=store, time_limit=args.time_limit,
                         options=_method_options(args.option), workers=args.workers,
                         scheduler=args.scheduler, scheduler_file=args.scheduler_file,
                         solutions=args.solutions, retry_errors=args.retry_errors,
                         progress=_progress(args.no_progress or args.json or args.csv),
                         max_files=max_files)
    finally:
        store.close()
    if args.table:
        write_table(report.rows, args.table)
    if args.plot:
        from mgc.studies.comparison import plot

        plot(report.rows, args.plot, dpi=args.dpi)
    for problem in report.rechecked + report.inconsistencies:
        print(f"mgc compare: warning: {problem}", file=sys.stderr)
    for skipped in report.skipped:
        print(f"mgc compare: skipped {skipped}: not an mgc-instance file", file=sys.stderr)
    summary = report.summary
    if args.json:
        print(json.dumps({"rows": report.rows, "summary": summary, "computed": report.computed,
                          "from_store": report.from_store, "errors": report.errors,
                          "failed": report.failed, "recomputed": report.recomputed,
                          "seconds": report.seconds,
                          "inconsistencies": report.inconsistencies,
                          "rechecked": report.rechecked, "skipped": report.skipped,
                          "plot": args.plot, "store": _where(store_path)}, allow_nan=False))
    elif args.csv:
        sys.stdout.write(table_text(report.rows))
    else:
        head = ("file", "instance", "method", "status", "objective", "bound", "ratio",
                "bound/best", "seconds")
        table = [head]
        for r in report.rows:
            table.append((r["file"], r["instance"], r["method"] or "", r["status"],
                          _num(r["objective"], ".10g"), _num(r["bound"], ".10g"),
                          _num(r["ratio"], ".4f"), _num(r["bound_ratio"], ".4f"),
                          _num(r["seconds"], ".3g") + (" (stored)" if r["cached"] else "")))
        _print_table(table)
        print()
        table = [("method", "jobs", "errors", "mean ratio", "median ratio", "worst ratio",
                  "at best", "mean seconds", "worst file")]
        for m in summary:
            table.append((m["method"], m["jobs"], m["errors"], _num(m["mean_ratio"], ".4f"),
                          _num(m["median_ratio"], ".4f"), _num(m["worst_ratio"], ".4f"),
                          f"{m['at_best']}/{m['rated']}", _num(m["mean_seconds"], ".3g"),
                          m["worst_file"] or "-"))
        _print_table(table)
        if args.plot:
            print(f"wrote {args.plot}")
        for r in report.rows:
            if r["error"]:
                print(f"error: {r['instance']} {r['method']}: {r['error']}")
        from mgc.cli._table import run_counts

        print(f"{run_counts(report, 'jobs')}; store: {_where(store_path)}")
    return 1 if report.errors else 0  # a job failed: exit 1 after writing what finished
