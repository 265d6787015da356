"""Counterexample search: worst verified ratios per size, strategies compared, solves per second.

For each size (most robots x trajectories x targets) and objective (greedy/opt with integer
qualities 0..4, opt/lp unweighted), every strategy gets the same budget in solver calls:
``anneal`` (simulated annealing), ``hypothesis`` (its generator, then its shrinker) and, on the
smaller sizes, ``hypothesis+target`` (with its targeted phase). The table gives the worst
ratio each found (verified by ILP and brute force), the ratio after shrinking and the shrunk
sizes, and solves per second. The other registered methods (``METHOD/opt``) get one size.
Usage: ``python benchmarks/bench_search.py [--quick]``.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import write  # noqa: E402

from mgc.search import default_objectives, search  # noqa: E402

SIZES = [(2, 2, 2), (2, 2, 4), (2, 3, 6), (3, 2, 6), (3, 3, 6), (3, 3, 9), (4, 3, 8), (5, 3, 10)]
OBJECTIVES = [("greedy/opt", "integer"), ("opt/lp", "unweighted")]


def one(k, m, n, objective, quality, strategy, solves, targeted=False) -> dict:
    t0 = time.perf_counter()
    rep = search(k, m, n, objective=objective, quality=quality, solves=solves, strategy=strategy,
                 rng=0, hypothesis_targeted=targeted)
    secs = time.perf_counter() - t0
    info = rep.by_strategy[strategy]
    return {"size": f"{k}x{m}x{n}", "objective": objective, "quality": quality,
            "strategy": strategy + ("+target" if targeted else ""), "found": rep.ratio,
            "shrunk": rep.shrunk_ratio, "shrunk_sizes": rep.to_dict()["shrunk_sizes"],
            "guarantee": rep.guarantee, "violation": rep.violation,
            "search_solves": info["solves"], "search_seconds": info["seconds"],
            "solves_per_second": info["solves"] / info["seconds"] if info["seconds"] else None,
            "total_solves": rep.solves, "total_seconds": secs}


def main(quick: bool = False) -> None:
    solves = 600 if quick else 4000
    sizes = SIZES[:3] if quick else SIZES
    search(2, 2, 2, solves=10)  # warm up (numba compilation of greedy)
    rows = []
    for objective, quality in OBJECTIVES:
        for (k, m, n) in sizes:
            for strategy, targeted in (("anneal", False), ("hypothesis", False), ("hypothesis", True)):
                if targeted and (k * m * n > 24 or quick):
                    continue
                rows.append(one(k, m, n, objective, quality, strategy, solves, targeted))
                print(rows[-1], flush=True)
    others = []
    for objective in default_objectives():
        if objective in ("greedy/opt", "opt/lp"):
            continue
        others.append(one(3, 3, 6, objective, "integer", "anneal", 400 if quick else 1500))
        print(others[-1], flush=True)

    def fmt(v):
        return "-" if v is None else f"{v:.4f}"

    lines = ["# Counterexample search", "",
             f"Budget {solves} solver calls per search (oracle calls included), seed 0. Ratios "
             "are verified (ILP and brute force); 'shrunk' is the ratio after shrinking (<= found) "
             "and the shrunk sizes (robots x most trajectories x targets).", "",
             "| size | objective | strategy | found | shrunk | shrunk sizes | guarantee | solves/s |",
             "| --- | --- | --- | --- | --- | --- | --- | --- |"]
    for r in rows + others:
        sh = "x".join(map(str, r["shrunk_sizes"])) if r["shrunk_sizes"] else "-"
        lines.append(f"| {r['size']} | {r['objective']} ({r['quality']}) | {r['strategy']} | "
                     f"{fmt(r['found'])} | {fmt(r['shrunk'])} | {sh} | {fmt(r['guarantee'])} | "
                     f"{r['solves_per_second']:.0f} |")
    worst: dict = {}
    for r in rows:
        key = (r["objective"], r["size"])
        worst[key] = min(worst.get(key, 2.0), r["shrunk"] if r["shrunk"] is not None else 2.0)
    lines += ["", "Worst verified ratio per size (any strategy):", "",
              "| objective | " + " | ".join(f"{k}x{m}x{n}" for (k, m, n) in sizes) + " |",
              "| --- |" + " --- |" * len(sizes)]
    for objective, quality in OBJECTIVES:
        lines.append(f"| {objective} | " + " | ".join(fmt(worst[(objective, f'{k}x{m}x{n}')])
                                                     for (k, m, n) in sizes) + " |")
    lines += ["", "A size's true worst ratio is at most that of any smaller size (pad with idle robots, "
              "empty trajectories, uncovered targets), so a larger size showing a higher value means "
              "the budget was too small there, not a better method. The k = 3 LP gap "
              "(1 - (2/3)^3 = 0.7037) needs 27 targets, beyond these sizes."]
    violations = [r["violation"] for r in rows + others if r["violation"]]
    lines += ["", f"Guarantee violations: {len(violations)}" + (": " + "; ".join(violations) if violations else "")]
    write("search", {"budget_solves": solves, "rows": rows, "other_methods": others,
                     "violations": violations}, "\n".join(lines))


if __name__ == "__main__":
    main(quick="--quick" in sys.argv)
