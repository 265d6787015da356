"""What drives tracking: greedy against the optimum in the loop, with the metrics that explain it.

The paper's setting (8 robots, 50 targets up to 0.5 m/s, 50 rounds of 2 s), ``--trials``
seeds, each flown once with ``greedy`` and once with ``ilp`` (the proven optimum of every
round's instance), on the same target paths (common random numbers). For each planner: the
mean targets tracked, and the metrics of :mod:`mgc.sim.metrics` that say why -- views per
in-view target (footprint overlap), the nearest-teammate distance (how spread the robots
fly) and the targets re-acquired after their track was lost -- with 95% intervals over the
trials and the paired difference ilp - greedy.

Greedy's **per-round share of the optimum** is measured on greedy's own rounds: a planner
that plans with greedy also solves the same round instance with ``ilp`` and records
``greedy objective / OPT`` (:attr:`mgc.sim.planners.Plan.stats`); the table gives the mean
and the lowest share over every round of every trial.

Usage: ``python benchmarks/bench_sim_explain.py [--trials N]`` (default 20).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import write  # noqa: E402

from mgc.sim.config import SimulationConfig  # noqa: E402
from mgc.sim.planners import Plan, SolverPlanner  # noqa: E402
from mgc.sim.simulation import Simulation  # noqa: E402
from mgc.sim.sweep import mean_ci  # noqa: E402

PAPER = dict(robots=8, targets=50, rounds=50, max_target_speed=0.5)
METRICS = (("mean_tracked", "targets tracked"),
           ("mean_views_per_target", "views per in-view target"),
           ("mean_nearest_robot_distance", "nearest-teammate distance (m)"),
           ("reacquired", "targets re-acquired per trial"))


class GreedyWithOptimum(SolverPlanner):
    """Plans with greedy; also solves the round's instance with ilp and records greedy's
    share of the optimum in the plan's stats (the choice is greedy's)."""

    def __init__(self) -> None:
        super().__init__("greedy")
        self.exact = SolverPlanner("ilp")

    def prepare(self) -> None:
        super().prepare()
        self.exact.prepare()

    def plan(self, instance, cands, rng):
        plan = super().plan(instance, cands, rng)
        best = self.exact.plan(instance, cands, rng)
        share = plan.objective / best.objective if best.objective > 0 else 1.0
        return Plan(plan.assignment, plan.objective, plan.bound, plan.status, plan.seconds,
                    plan.message, {"optimum": best.objective, "share": share,
                                   "optimum_status": best.status})


def main(trials: int = 20) -> None:
    t_all = time.perf_counter()
    load_before = os.getloadavg()
    runs: dict[str, list[dict]] = {"greedy": [], "ilp": []}
    shares: list[float] = []
    for seed in range(trials):
        cfg = SimulationConfig.from_dict({**PAPER, "seed": seed})
        for name in runs:
            planner = GreedyWithOptimum() if name == "greedy" else SolverPlanner("ilp")
            res = Simulation(cfg, planner=planner).run()
            runs[name].append(res.summary)
            if name == "greedy":
                stats = [r["planner_stats"] for r in res.rounds]
                assert all(s["optimum_status"] == "optimal" for s in stats)
                shares += [s["share"] for s in stats]
    load_after = os.getloadavg()
    rows = {}
    for key, label in METRICS:
        g = [float(s[key]) for s in runs["greedy"]]
        o = [float(s[key]) for s in runs["ilp"]]
        rows[key] = {"label": label, "greedy": mean_ci(g), "ilp": mean_ci(o),
                     "difference": mean_ci([b - a for a, b in zip(g, o)])}
    share = np.array(shares)
    lines = ["# What drives tracking: greedy and the optimum in the loop", "",
             f"`python benchmarks/bench_sim_explain.py --trials {trials}`: the paper's "
             f"setting (8 robots, 50 targets up to 0.5 m/s, 50 rounds of 2 s), seeds 0-"
             f"{trials - 1}, each flown with greedy and with ilp on the same target paths; "
             f"{time.perf_counter() - t_all:.0f} s at load average {load_before[0]:.1f} "
             f"before, {load_after[0]:.1f} after. Means over the trials with 95% intervals; "
             "the difference is paired (ilp - greedy, same seed).", "",
             "| metric | greedy | ilp | ilp - greedy |", "|---|---|---|---|"]
    for key, r in rows.items():
        cells = [f"{m:.3g} [{lo:.3g}, {hi:.3g}]" for m, lo, hi in
                 (r["greedy"], r["ilp"], r["difference"])]
        lines.append(f"| {r['label']} | " + " | ".join(cells) + " |")
    lines += ["", f"Greedy's share of the optimum on its own round instances (ilp solved each "
              f"of the {share.size} rounds to proven optimality): mean "
              f"**{100 * share.mean():.2f}%**, lowest {100 * share.min():.2f}%, "
              f"{100 * (share >= 0.99).mean():.1f}% of the rounds within 1%."]
    write("sim_explain", {"trials": trials, "load_average": [load_before, load_after],
                          "rows": rows, "share": {"mean": float(share.mean()),
                                                  "min": float(share.min()),
                                                  "within_1pct": float((share >= 0.99).mean()),
                                                  "rounds": int(share.size)}},
          "\n".join(lines))


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=20)
    main(ap.parse_args().trials)
