"""The simulator at scale: 8, 100, 1000 and 10,000 robots, the planner's share and peak memory.

Every size keeps the density of the paper's largest study case, 100 robots and 5,000 targets
in a 200 x 200 m world (the paper's own 8 robots and 50 targets in 20 x 20 m is the first
row), so the footprints see as many targets each at every size:

* 8 robots, 50 targets, 20 m world (the paper's Section VI), 50 rounds;
* 100 robots, 5,000 targets, 200 m, 50 rounds;
* 1000 robots, 50,000 targets, 632 m, 5 rounds (10 simulated seconds); target (issue 22):
  at least twice real time, 10 simulated seconds in at most 5 s;
* 10,000 robots, 500,000 targets, 2000 m, 2 rounds; target: within 8 GB.

Each size runs in a fresh process, so its peak resident memory (``ru_maxrss``) is its own;
``build`` is :class:`mgc.sim.Simulation` (checks, parts, and the warm-up: greedy's numba
kernel and the spatial index, compiled or loaded from numba's cache), ``wall`` is
:meth:`~mgc.sim.Simulation.run` after it (the trial's ``wall_seconds``), ``planner`` the sum of
the rounds' ``mgc.solve`` seconds inside it. Best of ``--repeat`` runs of ``run`` in that
process (the machine is shared). Usage: ``python benchmarks/bench_sim_scale.py [--quick]
[--repeat N]`` (``--quick``: the two smaller sizes and 1000 robots for 1 round).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import write  # noqa: E402

SIZES = [
    {"robots": 8, "targets": 50, "world": 20.0, "rounds": 50},
    {"robots": 100, "targets": 5000, "world": 200.0, "rounds": 50},
    {"robots": 1000, "targets": 50000, "world": 632.456, "rounds": 5},
    {"robots": 10000, "targets": 500000, "world": 2000.0, "rounds": 2},
]

#: 10 simulated seconds in at most 5 s at 1000 robots; 8 GB at 10,000.
REAL_TIME_FACTOR = 2.0
MEMORY_LIMIT = 8 * 2**30

CHILD = r"""
import json, resource, sys, time
params, repeat = json.loads(sys.argv[1]), int(sys.argv[2])
t0 = time.perf_counter()
from mgc.sim import Simulation, SimulationConfig
t1 = time.perf_counter()
sim = Simulation(SimulationConfig.from_dict(params))
t2 = time.perf_counter()
runs = []
for _ in range(repeat):
    res = sim.run()
    runs.append({"wall": res.summary["wall_seconds"], "planner": res.summary["planner_seconds"]})
best = min(runs, key=lambda r: r["wall"])
s = res.summary
print(json.dumps({"import": t1 - t0, "build": t2 - t1, "runs": runs, "wall": best["wall"],
                  "planner": best["planner"], "simulated": s["simulated_seconds"],
                  "mean_tracked": s["mean_tracked"],
                  "peak_bytes": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024}))
"""


def run_size(params: dict, repeat: int) -> dict:
    out = subprocess.run([sys.executable, "-c", CHILD, json.dumps(params), str(repeat)],
                         capture_output=True, text=True, check=True)
    return {"params": params, **json.loads(out.stdout.strip().splitlines()[-1])}


def main(quick: bool = False, repeat: int = 3) -> None:
    t_all = time.perf_counter()
    load_before = os.getloadavg()
    sizes = [dict(s, seed=0) for s in SIZES]
    if quick:
        sizes = sizes[:2] + [dict(sizes[2], rounds=1)]
    rows = []
    for params in sizes:
        rows.append(run_size(params, 1 if params["robots"] >= 10000 else repeat))
        print(json.dumps(rows[-1]), file=sys.stderr)
    load_after = os.getloadavg()
    lines = ["# Simulator at scale", "",
             f"`python benchmarks/bench_sim_scale.py{' --quick' if quick else ''}` on "
             f"{os.cpu_count()} CPUs shared with other jobs (load average {load_before[0]:.1f} "
             f"before, {load_after[0]:.1f} after), {time.perf_counter() - t_all:.0f} s in all. "
             "One fresh process per size; the density of 100 robots and 5,000 targets in "
             "200 x 200 m at every size but the paper's. Build = `Simulation(...)` including "
             "the warm-up (greedy's kernel, the spatial index); wall = `Simulation.run` after "
             "it, best of the runs; planner = the rounds' `mgc.solve` seconds inside it; peak "
             "= the process's maximum resident memory.", "",
             "| robots | targets | world m | simulated s | build s | wall s | planner s | "
             "planner share | simulated s per wall s | peak memory | mean tracked | target |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        p = r["params"]
        speed = r["simulated"] / r["wall"]
        goal = "-"
        if p["robots"] == 1000 and p["rounds"] == 5:
            goal = (f"10 s in <= 5 s: {'met' if speed >= REAL_TIME_FACTOR else 'NOT met'} "
                    f"({speed:.2f}x real time)")
        elif p["robots"] == 10000:
            goal = f"<= 8 GB: {'met' if r['peak_bytes'] <= MEMORY_LIMIT else 'NOT met'}"
        lines.append(f"| {p['robots']} | {p['targets']} | {p['world']:g} | {r['simulated']:g} | "
                     f"{r['build']:.2f} | {r['wall']:.3g} | {r['planner']:.3g} | "
                     f"{100 * r['planner'] / r['wall']:.1f}% | {speed:.3g} | "
                     f"{r['peak_bytes'] / 2**30:.2f} GiB | {r['mean_tracked']:.1f} | {goal} |")
    write("sim_scale", {"load_average": [load_before, load_after], "quick": quick,
                        "repeat": repeat, "rows": rows}, "\n".join(lines))


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--repeat", type=int, default=3)
    a = ap.parse_args()
    main(a.quick, a.repeat)
