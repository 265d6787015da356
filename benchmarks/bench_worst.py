"""The worst-case table (``mgc worst``): per size and method, the worst ratio, its proof, the time.

Part 1, any qualities (the default model): for each size of :data:`SIZES` and each method
with an exact adversary, :func:`mgc.search.worst_table` with a budget of :data:`BUDGET` LP
solves per cell, seed 0. Part 2, one quality level per target (weighted set systems), where
exhaustive enumeration reaches further: :data:`SET_SIZES`. Part 3, reliability: the exact
search from seeds 0..4 at the sizes where a tight value is attainable (greedy 1/2; the k = 2
LP gap 3/4), with the same budget: how many seeds reach it and the time each took. Part 4, the
sampling search (annealing, 4000 solver calls) from the same seeds, for comparison.

Usage: ``python benchmarks/bench_worst.py [--quick]`` (writes benchmarks/results/worst.md|json).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import write  # noqa: E402

from mgc.search import search, worst_table  # noqa: E402
from mgc.search.worst import DEFAULT_METHODS, format_rows  # noqa: E402

SIZES = [(2, 2, 2), (2, 2, 3), (2, 2, 4), (2, 3, 3), (3, 2, 3), (3, 2, 4), (3, 3, 4), (3, 3, 6)]
SET_SIZES = [(2, 2, 6), (2, 3, 3), (3, 2, 3), (3, 2, 4), (2, 3, 4)]
SET_METHODS = ("lp-round", "lp")
BUDGET = 20_000
RELIABILITY = [("greedy", [(2, 2, 2), (3, 3, 6), (4, 3, 8), (5, 3, 10)], 0.5),
               ("lp", [(2, 2, 4), (2, 3, 6), (2, 4, 8)], 0.75)]
SEEDS = range(5)
SAMPLING_SOLVES = 4000


def _reliability(quick: bool) -> list[dict]:
    out = []
    for method, sizes, tight in RELIABILITY:
        objective = "opt/lp" if method == "lp" else f"{method}/opt"
        for (k, m, n) in sizes[:2] if quick else sizes:
            for kind in ("exact", "sampling"):
                for seed in SEEDS:
                    t0 = time.perf_counter()
                    if kind == "exact":
                        rep = search(k, m, n, objective=objective, exact=True, solves=BUDGET, rng=seed)
                    else:
                        rep = search(k, m, n, objective=objective, quality="integer" if method != "lp"
                                     else "unweighted", solves=SAMPLING_SOLVES, rng=seed)
                    secs = time.perf_counter() - t0
                    ratio = rep.shrunk_ratio
                    out.append({"method": method, "size": f"{k}x{m}x{n}", "search": kind, "seed": seed,
                                "ratio": ratio, "tight": tight,
                                "reached": ratio is not None and abs(ratio - tight) <= 1e-9,
                                "seconds": secs})
                    print(out[-1], flush=True)
    return out


def main(quick: bool = False) -> None:
    search(2, 2, 2, solves=10)  # warm up (numba compilation of greedy, HiGHS)
    t0 = time.perf_counter()
    sizes = SIZES[:3] if quick else SIZES
    rows = worst_table(sizes, DEFAULT_METHODS, solves=BUDGET, progress=print)
    set_rows = worst_table(SET_SIZES[:1] if quick else SET_SIZES, SET_METHODS, levels=1,
                           solves=BUDGET, progress=print)
    reliability = _reliability(quick)
    total = time.perf_counter() - t0

    lines = ["# Worst ratios per size and method (exact adversary)", "",
             f"`mgc worst`, budget {BUDGET} LP solves per cell, seed 0 (sizes are 'at most': robots x "
             "trajectories x targets). *worst ratio*: verified on the instance (ILP and brute force "
             "agree on OPT; the method re-run); an *approached* value is a supremum the LPs prove "
             "but no instance attains (the instance shown is within 1e-3 of it). *proven "
             "(guarantee)*: it equals the method's proven bound, so it is the worst over all "
             "instances of the size; *proven (exhaustive)*: every structure of the size was solved; "
             "*upper bound*: the worst found (the true worst is at most this). lp-round's exact "
             "model covers generic instances (unique LP optimum, strict rounding picks); "
             "`instance`: the shrunk instance's size.", "",
             "## Any qualities", "", format_rows(rows, markdown=True), "",
             "## One quality level per target (weighted set systems)", "",
             format_rows(set_rows, markdown=True), ""]
    lines += ["## Reliability: the tight value from five seeds", "",
              f"Exact search with the budget above; sampling search = annealing with {SAMPLING_SOLVES} "
              "solver calls (integer qualities 0..4 for greedy, 0/1 for the LP gap).", "",
              "| method | size | tight | search | seeds reaching it | ratios | seconds (max) |",
              "| --- | --- | --- | --- | --- | --- | --- |"]
    groups: dict = {}
    for r in reliability:
        groups.setdefault((r["method"], r["size"], r["search"]), []).append(r)
    for (method, size, kind), rs in groups.items():
        ratios = ", ".join("-" if r["ratio"] is None else f"{r['ratio']:.4f}" for r in rs)
        lines.append(f"| {method} | {size} | {rs[0]['tight']} | {kind} | "
                     f"{sum(r['reached'] for r in rs)}/{len(rs)} | {ratios} | "
                     f"{max(r['seconds'] for r in rs):.1f} |")
    lines += ["", f"Total {total:.0f} s on this machine."]
    violations = [r.violation for r in rows + set_rows if r.violation]
    lines += ["", f"Guarantee violations: {len(violations)}" + (": " + "; ".join(violations) if violations else "")]
    write("worst", {"budget_lp_solves": BUDGET, "rows": [r.to_dict() for r in rows],
                    "set_rows": [r.to_dict() for r in set_rows], "reliability": reliability,
                    "violations": violations, "seconds": total}, "\n".join(lines))


if __name__ == "__main__":
    main(quick="--quick" in sys.argv)
