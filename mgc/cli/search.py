"""``mgc search --sizes 2x2x2,3x3x6 --ratio greedy/opt [--exact | --strategy both] [--output-dir DIR]``.

Sizes are checked before any work: a size that cannot be held in memory, or one above
:data:`MAX_SEARCH_ENTRIES` quality entries (every candidate is solved exactly, by the ILP and
brute force; ``--force`` searches anyway), is one line and exit 2. Exit status: 0 when every
search finished (and found no solver bug); 1 when one failed or found a solver bug, after
writing and printing the searches that finished; 2 for bad input.
"""

from __future__ import annotations

import argparse

NAME = "search"
HELP = "search for instances with the worst ratio (greedy/opt, opt/lp, ...) and shrink them"

#: The largest k x m x n a search (and ``mgc worst``) takes without ``--force``: its oracle
#: solves every candidate exactly, and the sizes it is made for are 2x2x2 to 5x3x10
#: (benchmarks/results/search.md).
MAX_SEARCH_ENTRIES = 10_000


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--sizes", default="2x2x2,2x2x4,3x3x6", metavar="KxMxN,...",
                        help="most robots x trajectories x targets, comma-separated (default 2x2x2,2x2x4,3x3x6)")
    parser.add_argument("--ratio", dest="objective", action="append", default=None, metavar="RATIO",
                        help="greedy/opt, opt/lp, METHOD/opt, METHOD, or 'all' for every "
                             "registered method (repeatable; default: greedy/opt)")
    parser.add_argument("--exact", action="store_true",
                        help="the exact adversary: the worst weights of every structure by LP, "
                             "structures enumerated (small sizes: a proof) or annealed "
                             "(greedy, lazy-greedy, local-search, non-oblivious-local-search, "
                             "lp-round, opt/lp)")
    parser.add_argument("--quality", default="integer",
                        help="quality model of the sampling search: unweighted, integer or uniform "
                             "(default: integer)")
    parser.add_argument("--levels", type=int, default=None, metavar="L",
                        help="sampling: quality levels 0..L; --exact: at most L distinct "
                             "qualities per target (1: weighted set systems; default any)")
    parser.add_argument("--max-structures", type=int, default=None, metavar="N",
                        help="--exact: enumerate a size when it has at most N structures "
                             "(default 3000)")
    parser.add_argument("--density", type=float, default=0.3, help="share of non-zeros in random starts (default: 0.3)")
    budget = parser.add_mutually_exclusive_group()
    budget.add_argument("--solves", type=int, default=None, metavar="N",
                        help="budget per search: solver calls, or LP solves with --exact "
                             "(default: 2000, 20000 with --exact)")
    budget.add_argument("--seconds", type=float, default=None, metavar="S", help="budget in seconds per search")
    parser.add_argument("--strategy", default="anneal", help="anneal, hypothesis or both (default: anneal)")
    parser.add_argument("--hypothesis-targeted", action="store_true",
                        help="add hypothesis' targeted phase (slower on small sizes)")
    parser.add_argument("--seed", type=int, default=0, help="the seed (default 0)")
    parser.add_argument("--output-dir", dest="save", metavar="DIR", help="write each shrunk worst instance to DIR as an mgc-instance file")
    parser.add_argument("-o", "--output", metavar="FILE.json",
                        help="write the shrunk worst instance to FILE (one size and one objective)")
    parser.add_argument("--workers", "-j", type=int, default=None, metavar="N",
                        help="run the searches as study jobs on N local processes")
    parser.add_argument("--scheduler", metavar="tcp://HOST:PORT", help="run them on a Dask scheduler")
    parser.add_argument("--store", metavar="PATH.sqlite", help="keep the searches in a study store (reruns are answered from it)")
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.add_argument("--force", action="store_true",
                        help="search sizes above 10000 quality entries (k x m x n) too")


def parse_sizes(text: str, *, max_entries: int | None = None) -> list[tuple[int, int, int]]:
    """``"2x2x2,3x3x6"`` -> [(2, 2, 2), (3, 3, 6)] (an InvalidArgumentError otherwise): each
    size must fit in memory and, with ``max_entries``, have at most that many entries."""
    from mgc.errors import InvalidArgumentError
    from mgc.instance import check_fits
    from mgc.validation import check_budget

    out = []
    for part in text.split(","):
        bits = part.strip().lower().split("x")
        try:
            k, m, n = (int(b) for b in bits)
        except ValueError:
            raise InvalidArgumentError("--sizes", part, "must be KxMxN, e.g. 2x2x4") from None
        if min(k, m, n) < 1:
            raise InvalidArgumentError("--sizes", part, "needs k, m and n >= 1")
        check_fits(n, k * m, k * m * n)  # a size that cannot be held is refused before any work
        if max_entries is not None:
            check_budget("--sizes", part, need=k * m * n, limit=max_entries, unit="quality "
                         "entries", what="exact solving per candidate",
                         override="give --force to search it anyway")
        out.append((k, m, n))
    return out


def _objectives(values: list[str] | None) -> list[str]:
    from mgc.search import default_objectives

    out: list[str] = []
    for v in values or ["greedy/opt"]:
        out.extend(default_objectives() if v == "all" else [s.strip() for s in v.split(",") if s.strip()])
    return list(dict.fromkeys(out))


def run(args: argparse.Namespace) -> int:
    import json
    import os
    import sys

    from mgc.errors import InvalidArgumentError, InvalidInstanceError
    from mgc.io import from_document, save
    from mgc.search import BRUTE_FORCE_LIMIT, parse_objective, search

    from mgc.files import check_output_path

    if args.output is not None:
        check_output_path(args.output)
    if args.save is not None and os.path.lexists(args.save) and not os.path.isdir(args.save):
        raise InvalidArgumentError("--output-dir", args.save, "exists and is not a folder")
    sizes = parse_sizes(args.sizes, max_entries=None if args.force else MAX_SEARCH_ENTRIES)
    objectives = _objectives(args.objective)
    if args.output and len(sizes) * len(objectives) != 1:
        raise InvalidArgumentError("--output", args.output, "needs exactly one size and one objective")
    for o in objectives:
        parse_objective(o)
    params = {"objective": None, "quality": args.quality, "levels": args.levels,
              "density": args.density, "solves": args.solves, "seconds": args.seconds,
              "strategy": args.strategy, "rng": args.seed,
              "hypothesis_targeted": args.hypothesis_targeted}
    if args.exact:
        params.update(exact=True, max_structures=args.max_structures)
    elif args.max_structures is not None:
        raise InvalidArgumentError("--max-structures", args.max_structures, "needs --exact")
    records: list[dict] = []
    failures: list[str] = []
    total = len(sizes) * len(objectives)
    try:
        if args.workers or args.scheduler or args.store:
            _run_as_jobs(args, sizes, objectives, params, records, failures)
        else:
            for (k, m, n) in sizes:
                for o in objectives:
                    try:
                        rep = search(k, m, n, **{**params, "objective": o},
                                     progress=not args.no_progress)
                    except (InvalidArgumentError, InvalidInstanceError):
                        raise  # bad input: exit 2 at once
                    except Exception as exc:  # noqa: BLE001 - reported, the others go on
                        failures.append(f"{k}x{m}x{n} {o}: {type(exc).__name__}: {exc}")
                        continue
                    records.append(rep.to_dict())
    except KeyboardInterrupt as exc:
        # Nothing finished is lost: the searches done so far are saved and printed, then the
        # interruption goes on to the CLI's one line (exit 130/143).
        if records and not args.output:
            _save_shrunk(records, args.save)
            print(_table(records))
        note = f"{len(records)} of {total} searches finished"
        if records and args.save:
            note += f", their instances saved in {args.save}"
        elif records and not args.output:
            note += ", printed above"
        stored = getattr(exc, "saved", None)
        exc.saved = note + (f"; {stored}" if stored else "")  # type: ignore[attr-defined]
        raise
    _save_shrunk(records, args.save)
    if args.output and records:
        if records[0]["shrunk"] is None:
            raise InvalidArgumentError("--output", args.output, "the search found no instance to write")
        records[0]["saved"] = args.output
        save(from_document(records[0]["shrunk"]), args.output)
    violations = [r["violation"] for r in records if r["violation"]]
    if args.json:
        print(json.dumps({"searches": records, "violations": violations}, allow_nan=False))
    else:
        print(_table(records))
        print(f"every ratio above was verified by the ILP and, up to {BRUTE_FORCE_LIMIT} "
              "assignments, by brute force")
        if args.exact:
            print("infimum: the LPs' supremum over the size (attained, or approached by the "
                  "instance); proof: exhaustive (every structure) or guarantee (= the proven bound)")
        for r in records:
            if r.get("saved"):
                print(f"saved {r['saved']}")
    for v in violations:
        print(f"mgc search: SOLVER BUG: {v}", file=sys.stderr)
    for f in failures:
        print(f"mgc search: error: {f}", file=sys.stderr)
    return 1 if violations or failures else 0


def _run_as_jobs(args: argparse.Namespace, sizes: list[tuple[int, int, int]], objectives: list[str],
                 params: dict, records: list[dict], failures: list[str]) -> None:
    """The searches as study jobs; finished records are appended to ``records`` as they come
    (in the order of the jobs), so an interruption keeps them; a failed job is added to
    ``failures`` (a job refused as bad input raises)."""
    import sys

    from mgc.errors import InvalidArgumentError
    from mgc.studies.jobs import Job
    from mgc.studies.runner import run_jobs, tqdm_progress
    from mgc.studies.store import Store

    jobs = [Job("search", {"k": k, "m": m, "n": n, **params, "objective": o},
                labels={"size": f"{k}x{m}x{n}", "objective": o})
            for (k, m, n) in sizes for o in objectives]
    order = {job.key: i for i, job in enumerate(jobs)}
    done: dict[int, dict] = {}
    bar = None if args.no_progress else tqdm_progress(len(jobs))

    def collect(outcome) -> None:
        if outcome is not None and outcome.ok:
            done[order[outcome.job.key]] = outcome.record
            records[:] = [done[i] for i in sorted(done)]
        if bar is not None:
            bar(outcome)

    with Store(args.store or ":memory:") as store:
        report = run_jobs(jobs, store=store, workers=args.workers, scheduler=args.scheduler,
                          progress=collect)
    for problem in report.problems:
        print(f"mgc search: warning: {problem}", file=sys.stderr)
    for o in report.outcomes:
        if not o.ok:
            where = f"{o.job.labels['size']} {o.job.labels['objective']}"
            if (o.error or "").startswith(("InvalidArgumentError", "InvalidInstanceError")):
                raise InvalidArgumentError("--sizes", where, o.error or "")
            failures.append(f"{where}: {o.error}")
    records[:] = [o.record for o in report.outcomes if o.ok]


def _save_shrunk(records: list[dict], folder: str | None) -> None:
    """Each record's shrunk instance into ``folder`` (its path in ``record["saved"]``)."""
    import os

    from mgc.io import from_document, save

    if not folder:
        return
    os.makedirs(folder, exist_ok=True)
    for rec in records:
        if rec["shrunk"] is not None and not rec.get("saved"):
            inst = from_document(rec["shrunk"])
            rec["saved"] = os.path.join(folder, f"{inst.name}.json")
            save(inst, rec["saved"])


def _table(records: list[dict]) -> str:
    exact = any(r.get("exact") for r in records)
    head = ["size", "objective", "quality", "strategy", "worst", "guarantee", "shrunk", "shrunk ratio"]
    head += ["infimum", "proof"] if exact else []
    head += ["LPs" if exact else "solves", "seconds"]
    table = [tuple(head)]
    for r in records:
        sh = r["shrunk_sizes"]
        row = ["x".join(map(str, r["sizes"])), r["objective"], r["quality"], r["strategy"],
               "-" if r["ratio"] is None else f"{r['ratio']:.6f}",
               "-" if r["guarantee"] is None else f"{r['guarantee']:.6f}",
               "-" if sh is None else "x".join(map(str, sh)),
               "-" if r["shrunk_ratio"] is None else f"{r['shrunk_ratio']:.6f}"]
        if exact:
            ex = r.get("exact") or {}
            inf = ex.get("infimum")
            row += ["-" if inf is None else f"{inf:.6f}" + ("" if ex.get("attained") else " (approached)"),
                    ex.get("proof") or "-"]
        row += [str(r["solves"] if not r.get("exact") else r["exact"]["lp_solves"]), f"{r['seconds']:.2f}"]
        table.append(tuple(row))
    widths = [max(len(row[i]) for row in table) for i in range(len(head))]
    return "\n".join("  ".join(c.ljust(w) for c, w in zip(row, widths)).rstrip() for row in table)
