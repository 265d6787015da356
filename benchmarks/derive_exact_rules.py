"""Is there a measured rule for small instances? ``ilp`` against "greedy, then plain HiGHS" on
*training* draws.

Issue 21's no-regression line (ilp at most 1.1 x plain HiGHS + 50 ms) was crossed in the
sample benchmark mostly by instances plain HiGHS solves in milliseconds, where ``ilp``'s
pipeline (an LP, a support MIP, the race) has fixed costs. The candidate rule: an instance
with at most T stored qualities (and no interchangeable robots, which the aggregated MCLP
model solves) is solved *directly* -- greedy (whose bound may close the gap), then plain
HiGHS on the plain assignment model -- instead of by the pipeline. This script measures
whether such a T exists, on training draws of the sampler (``sampler.training``: entries
``TRAIN_OFFSET + i``, the sample's distribution and none of its instances), never on the
sample, which stays the test set of ``bench_exact_sample.py``.

Per training instance with at most ``--cap`` stored qualities, in one process, ``--rounds``
rounds in rotating order: ``plain`` (``bench_exact_families.plain``, the sample benchmark's
baseline), ``direct`` (``mgc.solve(method="greedy")``, then ``plain`` unless greedy's bound
proves it) and ``pipeline`` (``mgc.solve(method="ilp")``), each with ``--limit`` seconds;
the median time of each. For every candidate T (0 and each instance's nnz) the policy
"direct when nnz <= T" is scored: first the number of instances over the line (slower than
1.1 x plain + 50 ms, or not proven where plain proved), then the geometric mean of its time
over plain's. The smallest T of the best score is reported; T = 0 means no rule. Written to
``benchmarks/results/exact_rules.md/.json``.

Usage: ``python benchmarks/derive_exact_rules.py [--draws N] [--cap NNZ] [--rounds R]
[--limit S]``.
"""

from __future__ import annotations

import argparse
import math
import os
import statistics
import sys
import time
from pathlib import Path
from typing import Any

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import write  # noqa: E402
from bench_exact_families import fresh, plain  # noqa: E402
from sampler import training  # noqa: E402

import mgc  # noqa: E402
from mgc.result import OPTIMALITY_TOLERANCE, relative_gap  # noqa: E402
from mgc.solvers.reductions import Aggregation  # noqa: E402

FACTOR, SLACK = 1.1, 0.05


def _pipeline(inst: mgc.Instance, limit: float) -> dict[str, Any]:
    inst = fresh(inst)
    t0 = time.perf_counter()
    r = mgc.solve(inst, method="ilp", time_limit=limit)
    return {"seconds": time.perf_counter() - t0, "optimal": r.status is mgc.Status.OPTIMAL}


def _direct(inst: mgc.Instance, limit: float) -> dict[str, Any]:
    inst = fresh(inst)
    t0 = time.perf_counter()
    g = mgc.solve(inst, method="greedy")
    if relative_gap(g.objective, g.bound) <= OPTIMALITY_TOLERANCE:
        return {"seconds": time.perf_counter() - t0, "optimal": True}
    p = plain(inst, max(1e-3, limit - (time.perf_counter() - t0)))
    return {"seconds": time.perf_counter() - t0, "optimal": p["optimal"]}


def _loses(t: dict[str, Any], p: dict[str, Any]) -> bool:
    if p["optimal"] and not t["optimal"]:
        return True
    return t["seconds"] > FACTOR * p["seconds"] + SLACK


def score(rows: list[dict[str, Any]], threshold: float) -> tuple[int, float]:
    """(instances over the line, geometric mean of time / plain) of "direct when nnz <= T"."""
    losses, logs = 0, []
    for r in rows:
        t = r["direct"] if r["nnz"] <= threshold else r["pipeline"]
        losses += _loses(t, r["plain"])
        logs.append(math.log(t["seconds"] / r["plain"]["seconds"]))
    return losses, math.exp(sum(logs) / len(logs))


def _median(runs: list[dict[str, Any]]) -> dict[str, Any]:
    return {"seconds": statistics.median(x["seconds"] for x in runs),
            "optimal": all(x["optimal"] for x in runs)}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--draws", type=int, default=120)
    ap.add_argument("--cap", type=int, default=6000)
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--limit", type=float, default=5.0)
    args = ap.parse_args()
    load_before = " ".join(f"{x:.2f}" for x in os.getloadavg())
    t_start = time.perf_counter()
    rows = []
    warm = mgc.Instance.from_covers([[{0: 1.0}, {1: 2.0}], [{1: 1.0}]], n_targets=2)
    mgc.solve(warm, method="ilp")  # compile and load once, outside every timing
    plain(warm, args.limit)
    for entry, inst in training(args.draws):
        if inst.nnz > args.cap or Aggregation.apply(inst).useful:
            continue
        runs: dict[str, list] = {"plain": [], "direct": [], "pipeline": []}
        solve = {"plain": plain, "direct": _direct, "pipeline": _pipeline}
        order = list(runs)
        for k in range(args.rounds):
            for name in order[k % 3:] + order[:k % 3]:
                runs[name].append(solve[name](inst, args.limit))
        row = {"name": entry["name"], "nnz": inst.nnz, "k": inst.n_robots,
               "candidates": inst.n_candidates, "n": inst.n_targets,
               "overlap": entry["overlap"], **{name: _median(v) for name, v in runs.items()},
               "runs": {name: [x["seconds"] for x in v] for name, v in runs.items()}}
        rows.append(row)
        print(f"{row['name']} nnz={row['nnz']} plain={row['plain']['seconds']:.4f} "
              f"direct={row['direct']['seconds']:.4f} "
              f"pipeline={row['pipeline']['seconds']:.4f}", flush=True)
    thresholds = sorted({0, *(r["nnz"] for r in rows)})
    curve = [(t, *score(rows, t)) for t in thresholds]
    best = min(curve, key=lambda c: (c[1], c[2], c[0]))
    load_after = " ".join(f"{x:.2f}" for x in os.getloadavg())
    minutes = (time.perf_counter() - t_start) / 60
    lines = [f"Training draws {args.draws} (entries sampler.TRAIN_OFFSET + i), {len(rows)} "
             f"with nnz <= {args.cap} and no interchangeable robots; {args.rounds} rounds, "
             f"median times, limit {args.limit:g} s; load {load_before} before, {load_after} "
             f"after; {minutes:.1f} minutes.", "",
             f"**Best threshold T = {best[0]}** ({best[1]} of {len(rows)} over the line "
             f"1.1 x plain + 50 ms, geometric mean {best[2]:.3f} x plain; all through the "
             f"pipeline: {curve[0][1]} over, {curve[0][2]:.3f} x; all direct: "
             f"{curve[-1][1]} over, {curve[-1][2]:.3f} x).", "",
             "| threshold T | over the line | geomean / plain |", "|---|---|---|"]
    lines += [f"| {t} | {n} | {g:.3f} |" for t, n, g in curve]
    lines += ["", "| instance | nnz | overlap | plain | direct | pipeline |", "|---|---|---|---|---|---|"]

    def cell(x: dict[str, Any]) -> str:
        return f"{x['seconds']:.4f}" + ("" if x["optimal"] else "*")

    lines += [f"| {r['name']} | {r['nnz']} | {r['overlap']:.2f} | {cell(r['plain'])} | "
              f"{cell(r['direct'])} | {cell(r['pipeline'])} |" for r in rows]
    write("exact_rules", {"best_threshold": best[0], "curve": curve, "rows": rows,
                          "args": vars(args), "load_before": load_before,
                          "load_after": load_after}, "\n".join(lines))


if __name__ == "__main__":
    main()
