"""``ilp`` against plain HiGHS (and, optionally, SCIP and CP-SAT) on the randomised sample.

The sample is ``benchmarks/sampler.py``'s (drawn instances checked against its hash
manifest, plus the benchmark families). Per instance, one after the other in one process
(the order of the solvers alternates from one instance to the next, so that neither always
runs first after a long solve):

``plain``
    the plain assignment formulation (every target with a positive quality gets its y's,
    no reductions, no MIP start, unscaled costs) on HiGHS with only ``mip_rel_gap = 1e-9``
    and the time limit set (``bench_exact_families.plain``);
``ilp``
    ``mgc.solve(instance, method="ilp", time_limit=limit)`` with its defaults;
``mclp`` (MCLP-like instances only)
    the textbook maximal covering location model on HiGHS (``bench_exact_families.mclp_model``);
``scip``, ``cpsat`` (``--peers``; the optional extra ``pip install -e '.[peers]'``)
    the same plain assignment model on SCIP (``pyscipopt``, ``limits/gap = 1e-9``) and on
    CP-SAT (``ortools``, y binary since CP-SAT has integer variables only,
    ``relative_gap_limit = 1e-9``, its default workers), each with the time limit.

Every time is wall time around the whole call (model building included) in a copy of the
instance without cached facts. Every solve has ``--limit`` seconds (default 60); a solve
that hits it is *censored* (marked ``*``): its ratio is a bound, and what is compared
then is the gap it reached. Every proven optimum must agree with every other within 1e-7
relative (the run stops otherwise).

Reported per region (:func:`sampler.region`: overlap bucket x size bucket, ``mclp``,
``families``) and over the whole sample: the geometric mean of ilp / plain, the share of
instances where ilp took more than 1.1 x plain + 50 ms (the no-regression line of issue
21), and how many each solver proved. Rows are appended to
``benchmarks/results/exact_sample_<label>.jsonl`` as they come (``--resume`` skips the
instances already there), and the summary is written to ``exact_sample_<label>.md/.json``.

``--repeat R``: an instance whose solves all took less than ``--repeat-below`` seconds
(default 1) runs R rounds (alternating order) and each solver counts at its median time:
a solve of a few milliseconds on a loaded machine is mostly scheduling noise, which one
round turns into false losses (and false wins); the first round's count is reported too.

Usage: ``python benchmarks/bench_exact_sample.py [--label L] [--limit S] [--peers]
[--peer-limit S] [--only REGEX] [--every N] [--no-families] [--resume] [--repeat R]
[--repeat-below S]``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import re
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import RESULTS, write  # noqa: E402
from bench_exact_families import fresh, mclp_model, plain  # noqa: E402
from sampler import load_sample, region  # noqa: E402

import mgc  # noqa: E402
from mgc.result import relative_gap  # noqa: E402
from mgc.solvers.formulation import build  # noqa: E402

#: ilp may take at most this multiple of plain HiGHS's time, plus :data:`SLACK` seconds.
FACTOR = 1.1
SLACK = 0.05


def ilp(inst: mgc.Instance, limit: float) -> dict[str, Any]:
    inst = fresh(inst)
    t0 = time.perf_counter()
    r = mgc.solve(inst, method="ilp", time_limit=limit)
    wall = time.perf_counter() - t0
    assert r.objective == mgc.evaluate(inst, r.assignment)
    st = r.stats
    return {"seconds": wall, "status": r.status.value, "objective": r.objective,
            "bound": r.bound, "optimal": r.status is mgc.Status.OPTIMAL, "gap": r.gap,
            "bound_from": st.get("bound_from"), "winner": st.get("winner"),
            "phases": {k: st.get(k) for k in ("lp_seconds", "support_mip_seconds",
                                              "mip_seconds", "nodes", "kept_candidates")}}


def _rows(f) -> Any:
    """Each row of a formulation: (columns, coefficients, is an equality, right-hand side);
    every row is ``== ub`` or ``<= ub`` (no finite lower bound other than an equality's)."""
    A = f.A.tocsr()
    for r in range(f.n_rows):
        lo, hi = A.indptr[r], A.indptr[r + 1]
        yield (A.indices[lo:hi].tolist(), A.data[lo:hi].tolist(),
               bool(f.row_lower[r] == f.row_upper[r]), float(f.row_upper[r]))


def scip(inst: mgc.Instance, limit: float) -> dict[str, Any]:
    from pyscipopt import Model, quicksum

    inst = fresh(inst)
    t0 = time.perf_counter()
    f = build(inst, "assignment", reduce=False)
    m = Model()
    m.hideOutput()
    m.setParam("limits/gap", 1e-9)
    m.setParam("limits/time", float(limit))
    x = [m.addVar(vtype="B" if f.integer[j] else "C", lb=0.0, ub=1.0) for j in range(f.n_vars)]
    for cols, vals, equal, ub in _rows(f):
        expr = quicksum(float(v) * x[j] for j, v in zip(cols, vals))
        m.addCons(expr == ub if equal else expr <= ub)
    m.setObjective(quicksum(float(c) * x[j] for j, c in enumerate(f.cost) if c), "maximize")
    m.optimize()
    status = m.getStatus()
    obj = m.getObjVal() if m.getNSols() else None
    bound = m.getDualbound()
    return {"seconds": time.perf_counter() - t0, "status": status, "objective": obj,
            "bound": bound, "optimal": status == "optimal",
            "gap": relative_gap(obj, bound) if obj is not None and math.isfinite(bound) else None}


def cpsat(inst: mgc.Instance, limit: float) -> dict[str, Any]:
    from ortools.sat.python import cp_model

    inst = fresh(inst)
    t0 = time.perf_counter()
    f = build(inst, "assignment", reduce=False)
    m = cp_model.CpModel()
    x = [m.NewBoolVar("") for _ in range(f.n_vars)]
    for cols, vals, equal, ub in _rows(f):
        expr = sum(int(v) * x[j] for j, v in zip(cols, vals))
        m.Add(expr == int(ub) if equal else expr <= int(ub))
    nz = np.flatnonzero(f.cost)
    m.Maximize(cp_model.LinearExpr.WeightedSum([x[j] for j in nz], [float(f.cost[j]) for j in nz]))
    solver = cp_model.CpSolver()
    solver.parameters.max_time_in_seconds = float(limit)
    solver.parameters.relative_gap_limit = 1e-9
    status = solver.Solve(m)
    name = solver.StatusName(status)
    found = status in (cp_model.OPTIMAL, cp_model.FEASIBLE)
    obj = solver.ObjectiveValue() if found else None
    bound = solver.BestObjectiveBound()
    return {"seconds": time.perf_counter() - t0, "status": name, "objective": obj,
            "bound": bound, "optimal": name == "OPTIMAL",
            "gap": relative_gap(obj, bound) if obj is not None and math.isfinite(bound) else None}


def _first_round(row: dict[str, Any]) -> dict[str, Any]:
    """``row`` with each repeated solve's time its first round's (what one run would give)."""
    out = dict(row)
    for name in ("plain", "ilp"):
        if "first_seconds" in row[name]:
            out[name] = {**row[name], "seconds": row[name]["first_seconds"]}
    return out


def geomean(values: list[float]) -> float | None:
    return math.exp(sum(math.log(v) for v in values) / len(values)) if values else None


def loses(row: dict[str, Any]) -> bool:
    """Did ilp break the no-regression line on this instance (slower than FACTOR x plain +
    SLACK, or not proven where plain proved, or a worse gap where both were cut)?"""
    i, p = row["ilp"], row["plain"]
    if p["optimal"] and not i["optimal"]:
        return True
    if not p["optimal"] and not i["optimal"]:
        return (i["gap"] or 0.0) > 1.1 * (p["gap"] or math.inf) + 1e-9
    return i["seconds"] > FACTOR * p["seconds"] + SLACK


def _median_run(runs: list[dict[str, Any]]) -> dict[str, Any]:
    """The run of median time (the upper median), with every round's seconds kept."""
    out = dict(sorted(runs, key=lambda r: r["seconds"])[len(runs) // 2])
    out["rounds"] = [r["seconds"] for r in runs]
    out["first_seconds"] = runs[0]["seconds"]
    return out


def check_agreement(row: dict[str, Any]) -> None:
    proven = {name: r["objective"] for name, r in row.items()
              if isinstance(r, dict) and r.get("optimal") and r.get("objective") is not None}
    if proven:
        ref = max(proven.values())
        for name, v in proven.items():
            if abs(v - ref) > 1e-7 * max(1.0, abs(ref)):
                raise AssertionError(f"{row['name']}: {name} proves {v} but another proves {ref}")


def summarise(rows: list[dict[str, Any]], solvers: list[str]) -> dict[str, Any]:
    groups: dict[str, list[dict]] = {}
    for r in rows:
        groups.setdefault(r["region"], []).append(r)
    groups = dict(sorted(groups.items()))
    groups["all"] = rows
    groups["all sampled"] = [r for r in rows if r["region"] != "families"]
    out = {}
    for name, mine in groups.items():
        if not mine:
            continue
        s: dict[str, Any] = {"instances": len(mine)}
        for solver in solvers:
            if solver == "plain":
                continue
            have = [r for r in mine if solver in r]
            s[f"{solver}/plain"] = geomean([r[solver]["seconds"] / r["plain"]["seconds"]
                                            for r in have])
            s[f"{solver}_n"] = len(have)
        for solver in solvers:
            s[f"{solver}_optimal"] = sum(1 for r in mine if solver in r and r[solver]["optimal"])
        have = [r for r in mine if "mclp" in r]
        if have:
            s["ilp/mclp"] = geomean([r["ilp"]["seconds"] / r["mclp"]["seconds"] for r in have])
        s["ilp_loses"] = sum(1 for r in mine if loses(r))
        s["ilp_loses_first_round"] = sum(1 for r in mine if loses(_first_round(r)))
        s["max_excess_s"] = max(r["ilp"]["seconds"] - (FACTOR * r["plain"]["seconds"] + SLACK)
                                for r in mine)
        s["plain_seconds"] = sum(r["plain"]["seconds"] for r in mine)
        s["ilp_seconds"] = sum(r["ilp"]["seconds"] for r in mine)
        out[name] = s
    return out


def _fmt(x: float | None, digits: str = ".2f") -> str:
    return "-" if x is None else format(x, digits)


def table(rows: list[dict], summary: dict, solvers: list[str], args, meta: dict) -> str:
    peers = [s for s in solvers if s in ("scip", "cpsat")]
    repeated = getattr(args, "repeat", 1) > 1
    head = ["region", "instances", "ilp / plain", "ilp > 1.1 plain + 50 ms"] \
        + (["(first round only)"] if repeated else []) + ["ilp opt", "plain opt"] \
        + [f"{p} / plain" for p in peers] + [f"{p} opt" for p in peers] + ["ilp / MCLP model"]
    lines = [f"Label `{args.label}`, commit {meta['commit']}, {meta['started']}; load "
             f"{meta['load_before']} before, {meta['load_after']} after; {meta['minutes']:.1f} "
             f"minutes. Time limit {args.limit:g} s per solve"
             + (f" ({args.peer_limit:g} s for the peers)" if peers else "") +
             "; gap 1e-9 for every solver. Geometric mean over each region's instances of the "
             "per-instance wall-time ratio (censored solves count at their time)."
             + (f" An instance whose solves all took < {args.repeat_below:g} s ran "
                f"{args.repeat} rounds (alternating order) and counts at each solver's median; "
                "'first round only' counts the line on the first round's times, as one round "
                "would." if repeated else ""), "",
             "| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    for name, s in summary.items():
        cells = [name, str(s["instances"]), _fmt(s.get("ilp/plain")), str(s["ilp_loses"])] \
            + ([str(s["ilp_loses_first_round"])] if repeated else []) \
            + [f"{s['ilp_optimal']}/{s['instances']}", f"{s['plain_optimal']}/{s['instances']}"]
        cells += [f"{_fmt(s.get(f'{p}/plain'))} (n={s.get(f'{p}_n', 0)})" for p in peers]
        cells += [f"{s.get(f'{p}_optimal', 0)}/{s.get(f'{p}_n', 0)}" for p in peers]
        cells.append(_fmt(s.get("ilp/mclp")))
        lines.append("| " + " | ".join(cells) + " |")
    lines += ["", "Per instance (seconds; * = stopped at the limit, with the gap reached):", "",
              "| instance | region | k | candidates | n | nnz | overlap | plain | ilp | ilp / plain "
              "| winner | bound from |" + "".join(f" {p} |" for p in peers + (["mclp"] if any(
                  "mclp" in r for r in rows) else [])),
              "|" + "---|" * (12 + len(peers) + (1 if any("mclp" in r for r in rows) else 0))]

    def cell(r: dict | None) -> str:
        if r is None:
            return "-"
        return f"{r['seconds']:.3g}" + ("" if r["optimal"] else
                                         f"* ({_fmt(r['gap'], '.2e') if r['gap'] is not None else 'no gap'})")

    for r in rows:
        extra = [cell(r.get(p)) for p in peers]
        if any("mclp" in x for x in rows):
            extra.append(cell(r.get("mclp")))
        lines.append(f"| {r['name']} | {r['region']} | {r['k']} | {r['candidates']} | {r['n']} | "
                     f"{r['nnz']} | {r['overlap']:.2f} | {cell(r['plain'])} | {cell(r['ilp'])} | "
                     f"{r['ilp']['seconds'] / r['plain']['seconds']:.2f}"
                     f"{' LOSS' if loses(r) else ''} | {r['ilp'].get('winner') or '-'} | "
                     f"{r['ilp'].get('bound_from') or '-'} |" + "".join(f" {c} |" for c in extra))
    return "\n".join(lines)


def _load() -> str:
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def main(argv: list[str]) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--label", default="main")
    ap.add_argument("--limit", type=float, default=60.0)
    ap.add_argument("--peers", action="store_true")
    ap.add_argument("--peer-limit", type=float, default=None)
    ap.add_argument("--only", default=None, help="regex on instance name or region")
    ap.add_argument("--every", type=int, default=1, help="every N-th instance only")
    ap.add_argument("--no-families", action="store_true")
    ap.add_argument("--resume", action="store_true")
    ap.add_argument("--repeat", type=int, default=1,
                    help="rounds of an instance whose solves all took < --repeat-below s")
    ap.add_argument("--repeat-below", type=float, default=1.0)
    args = ap.parse_args(argv)
    args.peer_limit = args.peer_limit or args.limit
    root = Path(__file__).resolve().parents[1]
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=root,
                            capture_output=True, text=True).stdout.strip()
    dirty = subprocess.run(["git", "status", "--porcelain", "mgc"], cwd=root,
                           capture_output=True, text=True).stdout.strip()
    meta = {"commit": commit + ("+dirty" if dirty else ""), "started": time.strftime("%Y-%m-%d %H:%M"),
            "load_before": _load()}
    sample = load_sample(families=not args.no_families)[:: args.every]
    if args.only:
        sample = [(e, i) for e, i in sample if re.search(args.only, e["name"] + " " + region(e))]
    solvers = ["plain", "ilp"] + (["scip", "cpsat"] if args.peers else [])
    jsonl = RESULTS / f"exact_sample_{args.label}.jsonl"
    done: dict[str, dict] = {}
    if args.resume and jsonl.exists():
        for line in jsonl.read_text().splitlines():
            row = json.loads(line)
            done[row["content_hash"]] = row
    elif jsonl.exists():
        jsonl.unlink()
    warm = sample[0][1]
    mgc.solve(warm, method="ilp")  # compile and load once, outside every timing
    mgc.solve(warm, method="greedy", engine="numba")  # (a small warm instance runs numpy)
    plain(warm, args.limit)
    t_start = time.perf_counter()
    rows = []
    for n, (entry, inst) in enumerate(sample):
        if entry["content_hash"] in done:
            rows.append(done[entry["content_hash"]])
            continue
        runs = {"plain": lambda: plain(inst, args.limit), "ilp": lambda: ilp(inst, args.limit)}
        if args.peers:
            runs["scip"] = lambda: scip(inst, args.peer_limit)
            runs["cpsat"] = lambda: cpsat(inst, args.peer_limit)
        if entry["params"].get("kind") in ("mclp",):
            runs["mclp"] = lambda: mclp_model(inst, args.limit)
        order = list(runs)
        if n % 2:
            order.reverse()
        row: dict[str, Any] = {key: entry[key] for key in ("name", "k", "candidates", "n", "nnz",
                                                          "overlap", "content_hash")}
        row["region"] = region(entry)
        row["load"] = _load()
        for name in order:
            row[name] = runs[name]()
        if args.repeat > 1 and all(row[s]["seconds"] < args.repeat_below for s in order):
            # a short solve: its time is mostly the machine's noise; median of the rounds
            every = {name: [row[name]] for name in order}
            for k in range(1, args.repeat):
                for name in (order if (n + k) % 2 == 0 else order[::-1]):
                    every[name].append(runs[name]())
            for name in order:
                row[name] = _median_run(every[name])
        check_agreement(row)
        rows.append(row)
        with jsonl.open("a") as fh:
            fh.write(json.dumps(row) + "\n")
        print(f"[{n + 1}/{len(sample)}] {row['name']} {row['region']} "
              + " ".join(f"{s}={row[s]['seconds']:.3g}{'' if row[s]['optimal'] else '*'}"
                         for s in order), flush=True)
    meta["minutes"] = (time.perf_counter() - t_start) / 60
    meta["load_after"] = _load()
    summary = summarise(rows, solvers + (["mclp"] if any("mclp" in r for r in rows) else []))
    write(f"exact_sample_{args.label}", {"args": vars(args), **meta, "summary": summary,
                                         "rows": rows}, table(rows, summary, solvers, args, meta))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
