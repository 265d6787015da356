"""``mgc verify``: check a result file against its instance and prove its bound and status.

``mgc verify RESULT.json INSTANCE.json [--json] [--strict] [--no-lp] [--enumerate N]
[--no-resolve] [--resolve-time-limit S]``

Checks a result file (``mgc solve ... -o RESULT.json``) against its instance with
:func:`mgc.verify.verify`: the instance's content hash matches the result's, the fields fit
the status, the assignment is feasible, its objective recomputes, and every claim -- the
bound, an ``optimal`` status -- is proven by verify itself (a certificate, greedy, the LP,
enumeration, or an exact re-solve); a claim it cannot prove fails. Exit status: 0 when every
check passes (an unrecorded instance hash is allowed unless ``--strict``), 1 when
verification fails, 2 for bad input (unreadable files, options), 4 when a backend fails.
"""

from __future__ import annotations

import argparse

NAME = "verify"
HELP = ("check a result file against its instance: hash, fields, objective, and a proof of "
        "its bound and optimality")

#: Exit status when verification fails (0: verified; 2: bad input, as every command).
EXIT_FAILED = 1


def configure(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("result", help="an mgc-result file (from `mgc solve -o`)")
    parser.add_argument("instance", help="the mgc-instance file it claims to solve")
    parser.add_argument("--json", action="store_true", help="print the report as one JSON object")
    parser.add_argument("--strict", action="store_true",
                        help="fail when a check cannot be carried out (a result without an "
                        "instance hash)")
    parser.add_argument("--no-lp", dest="lp", action="store_false",
                        help="do not re-solve the LP relaxation to prove the bound")
    parser.add_argument("--enumerate", type=int, default=None, metavar="N",
                        help="enumerate the assignments when there are at most N "
                        "(default 100000; 0 disables)")
    parser.add_argument("--no-resolve", dest="resolve", action="store_false",
                        help="do not re-solve exactly (ilp, the other formulation) to prove a "
                        "claim nothing cheaper proves; such a claim then fails")
    parser.add_argument("--resolve-time-limit", type=float, default=None, metavar="S",
                        help="seconds for that re-solve (default 600)")
    parser.add_argument("--tolerance", type=float, default=None, metavar="TOL",
                        help="relative and absolute slack of every comparison (default 1e-9)")


def run(args: argparse.Namespace) -> int:
    import json

    import mgc
    from mgc.errors import InvalidArgumentError
    from mgc.files import read_document
    from mgc.result import RESULT_FORMAT, Result
    from mgc.verify import (DEFAULT_ENUMERATE_LIMIT, DEFAULT_RESOLVE_TIME_LIMIT,
                            DEFAULT_TOLERANCE, MAX_ENUMERATE_LIMIT, verify)

    if args.enumerate is not None and not 0 <= args.enumerate <= MAX_ENUMERATE_LIMIT:
        raise InvalidArgumentError("--enumerate", args.enumerate,
                                   f"must be from 0 to {MAX_ENUMERATE_LIMIT} (more assignments "
                                   "would take hours to enumerate)")
    document, _ = read_document(args.result, RESULT_FORMAT)
    result = Result.from_dict(document, source=args.result)
    instance = mgc.load(args.instance)
    report = verify(instance, result,
                    tol=DEFAULT_TOLERANCE if args.tolerance is None else args.tolerance,
                    lp=args.lp,
                    enumerate_limit=DEFAULT_ENUMERATE_LIMIT if args.enumerate is None
                    else args.enumerate,
                    resolve=args.resolve,
                    resolve_time_limit=DEFAULT_RESOLVE_TIME_LIMIT
                    if args.resolve_time_limit is None else args.resolve_time_limit,
                    strict=args.strict, document=document)
    if args.json:
        doc = report.to_dict()
        doc.update(result=args.result, instance=args.instance, method=result.method,
                   status=result.status.value)
        print(json.dumps(doc, allow_nan=False))
    else:
        print(f"result    {args.result}: {result.method}, {result.status.value}")
        print(f"instance  {args.instance}: {instance.n_robots} robots, {instance.n_candidates} "
              f"trajectories, {instance.n_targets} targets")
        print(text(report, result))
    return 0 if report.ok else EXIT_FAILED


#: The claims a result makes, and the checks of :func:`mgc.verify.verify` that decide each.
CLAIMS = (
    ("instance", "it solves this instance", ("instance",)),
    ("assignment", "its assignment is feasible and worth its objective", ("feasible", "objective")),
    ("bound", "its upper bound is >= the optimum", ("bound >= objective", "certificate",
                                                     "bound proven")),
    ("status", "its status holds", ("status", "optimal")),
)


def text(report, result) -> str:
    """``mgc verify``'s answer: one verdict per claim of the result (PASS when every check of
    it passed, FAIL when one failed, with that check's words; SKIP when none could be carried
    out), then one final line."""
    by_name = {c.name: c for c in report.checks}
    claims = [(key, words, [by_name[n] for n in names if n in by_name])
              for key, words, names in CLAIMS]
    known = {n for _, _, names in CLAIMS for n in names}
    claims += [(c.name, c.name, [c]) for c in report.checks if c.name not in known]
    status = result.status.value
    lines, failed = [], []
    for key, words, checks in claims:
        if not checks:
            continue
        if key == "status":
            words = f"its status {status} holds"
        bad = [c for c in checks if c.passed is False]
        done = [c for c in checks if c.passed is True]
        verdict = "FAIL" if bad else ("PASS" if done else "SKIP")
        evidence = "; ".join(f"{c.name}: {c.detail}" for c in (bad or done or checks))
        if bad:
            failed.append(key)
        lines.append(f"{verdict}  {words}: {evidence}")
    ratio = report.certified_ratio
    tail = "" if ratio is None else (f"; certified ratio objective / proven bound = {ratio:.9g} "
                                     f"(proven bound {report.proven_bound:.10g} from "
                                     f"{report.proven_by})")
    skipped = f", {len(report.skipped)} check(s) not carried out" if report.skipped else ""
    if report.ok:
        final = f"verified: every claim of the result holds{skipped}{tail}"
    else:
        final = (f"verification FAILED: {', '.join(failed) or 'a check'} not verified"
                 + (f"{skipped} (--strict counts them as failures)" if report.strict and skipped
                    else skipped) + tail)
    return "\n".join(lines + [final])
