"""``mgc reproduce``: run every study and write the report.

    mgc reproduce [--quick] --output-dir DIR [--workers N | --scheduler tcp://HOST:PORT] [--dpi D]
                  [--sections KEY,...] [--store PATH.sqlite] [--no-progress]

Writes ``DIR/report.md`` and ``DIR/report.html`` (one self-contained page, figures embedded),
the figures as PNG and SVG and the tables as CSV (see :mod:`mgc.report.reproduce`). The study
jobs are stored as they finish (``DIR/.mgc/reproduce.sqlite`` by default): an interrupted run
resumes. Exit status 0 when every section was computed and every job finished, 1 otherwise
(the report says which); the claims' verdicts are findings, not failures.
"""

from __future__ import annotations

import argparse

NAME = "reproduce"
HELP = ("run every study (greedy vs the optimum, adversarial, Theorem 1, sensing, simulation) "
        "and write DIR/report.md and report.html with PNG/SVG figures and CSV tables")


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--quick", action="store_true",
                        help="the quick presets (about a minute on 2 cores) instead of the "
                             "full studies (the default; tens of minutes); measured times in "
                             "benchmarks/results/reproduce.md and reproduce_full.md")
    parser.add_argument("--output-dir", dest="out", required=True, metavar="DIR",
                        help="output folder (created if missing; only files an earlier report "
                             "wrote are overwritten)")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--workers", "-j", type=int, default=None, metavar="N",
                       help="local worker processes (default: the usable CPUs; 0 runs in "
                            "this process)")
    where.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                       help="run the jobs on this Dask distributed scheduler instead")
    parser.add_argument("--dpi", type=float, default=None, metavar="D",
                        help="resolution of the PNG figures (default: the house style's 200)")
    from mgc.report import BUILTIN  # a tuple of names: imports nothing

    parser.add_argument("--sections", default=None, metavar="KEY,...",
                        help="only these sections, comma-separated, of: "
                             f"{', '.join(BUILTIN)} and any registered study (default all)")
    parser.add_argument("--store", default=None, metavar="PATH.sqlite",
                        help="result store (default DIR/.mgc/reproduce.sqlite)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")


def run(args: argparse.Namespace) -> int:
    import sys

    from mgc.report.document import CHECK, verdict_line
    from mgc.report.reproduce import reproduce

    sections = None if args.sections is None else \
        [s.strip() for s in args.sections.split(",") if s.strip()]
    res = reproduce(args.out, quick=args.quick, workers=args.workers, scheduler=args.scheduler,
                    dpi=args.dpi, store=args.store, progress=not args.no_progress,
                    sections=sections, log=lambda text: print(text, file=sys.stderr, flush=True))
    report = res["report"]
    claims = report.claims
    print(f"wrote {args.out}/report.md and report.html ({len(res['files'])} files) in "
          f"{res['seconds']:.0f} s; " + verdict_line(c for _, c in claims))
    for title, c in claims:
        if c.held is not True:
            kind = "check" if c.kind == CHECK else ("paper" if c.kind == "paper" else "beyond")
            cause = c.evidence_text if c.held is False else c.why  # why it failed / is open
            print(f"  {c.verdict} ({kind}): {c.text} [{title}]" + (f" -- {cause}" if cause else ""))
    for f in res["failed_sections"]:
        print(f"mgc reproduce: {f}", file=sys.stderr)
    return 1 if (res["failed_sections"] or res["job_errors"]) else 0
