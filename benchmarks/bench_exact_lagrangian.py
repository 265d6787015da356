"""Would a branch and bound on robot choices with the LP's Lagrangian bound B(w) pay?

With w fixed at the LP duals, fixing robot j to candidate c lowers B(w) by its reduced cost
``rc(c) = max_x gain_j(x | w) - gain(c | w)``, so such a search must visit every assignment
whose reduced costs sum to at most ``B(w) - OPT``. This script counts them (from above: a
dynamic programme over the robots with reduced costs rounded down to 1/2000 of the gap) on
the benchmark families' instances where the LP does not close the gap, next to the number
of candidates Lagrangian fixing keeps (``rc <= gap``). Usage:
``python benchmarks/bench_exact_lagrangian.py [--families a,b]``.
"""

from __future__ import annotations

import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import write  # noqa: E402
from families import load_family  # noqa: E402

import mgc  # noqa: E402
from mgc.objective import marginal_gains, robot_best_gains  # noqa: E402

BUCKETS = 2000


def leaves(inst: mgc.Instance, rc: np.ndarray, gap: float) -> float:
    """An upper bound on the number of assignments with sum of reduced costs <= gap."""
    step = gap / BUCKETS
    dp = np.zeros(BUCKETS + 1)
    dp[0] = 1.0
    for j in range(inst.n_robots):
        new = np.zeros(BUCKETS + 1)
        for v in rc[inst.offsets[j]:inst.offsets[j + 1]]:
            b = int(np.floor(v / step)) if step > 0 else 0
            if b <= BUCKETS:
                new[b:] += dp[:BUCKETS + 1 - b]
        dp = new
    return float(dp.sum())


def main(argv: list[str]) -> int:
    chosen = argv[argv.index("--families") + 1].split(",") if "--families" in argv else \
        ["overlap", "dense-paper", "sparse", "clustered"]
    rows = []
    for entry, inst in load_family(chosen):
        lp = mgc.solve(inst, method="lp")
        opt = mgc.solve(inst, method="ilp", time_limit=120)
        if opt.status is not mgc.Status.OPTIMAL or lp.certificate is None:
            continue
        gap = lp.bound - opt.objective
        if gap <= 1e-9 * lp.bound:
            continue
        g = marginal_gains(inst, lp.certificate)
        rc = robot_best_gains(inst, g)[inst.robot_of] - g
        rows.append({"family": entry["family"], "name": entry["name"], "k": inst.n_robots,
                     "candidates": inst.n_candidates, "lp_gap": gap / lp.bound,
                     "kept": int((rc <= gap).sum()), "leaves": leaves(inst, rc, gap)})
        print(rows[-1], flush=True)
    lines = ["| family | instance | k | candidates | LP gap | kept by fixing | assignments "
             "within the gap (upper estimate) |", "|---|---|---|---|---|---|---|"]
    lines += [f"| {r['family']} | {r['name']} | {r['k']} | {r['candidates']} | "
              f"{100 * r['lp_gap']:.3g}% | {r['kept']} | {r['leaves']:.3g} |" for r in rows]
    write("exact_lagrangian", {"buckets": BUCKETS, "rows": rows}, "\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
