"""The simulator's speed: simulated seconds per wall second, the planner's share, sweep throughput.

* the paper's trial (8 robots, 50 targets, 50 rounds of 2 s, 10 Hz sensing) with greedy and
  with ilp, in-process; target: under 1 s of wall time with greedy;
* 100 robots and 5,000 targets in a 200 x 200 m world (start square 100 m), greedy; target:
  under 60 s;
* a cold process: ``import`` + building the simulation (which warms the planner: numba
  compilation for greedy) + the first trial, each timed separately;
* sweep throughput: the same trials through :func:`mgc.sim.sweep.run_sweep` with 1 and 2
  local worker processes (wall time includes starting the pool) and, with ``--dask``, on a
  local Dask cluster of 2 one-thread workers (32 trials: 4 and 8 robots, 50 rounds).

What is measured: ``wall`` is :class:`mgc.sim.Simulation.run` (the loop, sensing, estimation,
instance building, planning, metrics), after the planner was warmed by building the
simulation; ``planner`` is the sum of the rounds' ``mgc.solve`` seconds inside it. Best of
``--repeat`` runs for the in-process trials (the machine is shared and noisy).
Usage: ``python benchmarks/bench_sim.py [--quick] [--dask] [--repeat N]``.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import write  # noqa: E402

from mgc.sim.config import SimulationConfig  # noqa: E402
from mgc.sim.simulation import Simulation  # noqa: E402

PAPER = dict(robots=8, targets=50, rounds=50, seed=0)
LARGE = dict(robots=100, targets=5000, world=200.0, rounds=50, seed=0)


def trial(params: dict, repeat: int) -> dict:
    sim = Simulation(SimulationConfig.from_dict(params))  # warms the planner
    walls, planners, cpus, summary = [], [], [], None
    for _ in range(repeat):
        c0 = time.process_time()
        res = sim.run()
        cpus.append(time.process_time() - c0)
        walls.append(res.summary["wall_seconds"])
        planners.append(res.summary["planner_seconds"])
        summary = res.summary
    best = min(range(repeat), key=walls.__getitem__)
    wall, planner = walls[best], planners[best]
    return {"params": params, "runs": repeat, "wall_seconds": wall,
            "wall_seconds_median": statistics.median(walls), "cpu_seconds": cpus[best],
            "planner_seconds": planner,
            "planner_share": planner / wall, "simulated_seconds": summary["simulated_seconds"],
            "simulated_per_wall": summary["simulated_seconds"] / wall,
            "mean_tracked": summary["mean_tracked"]}


COLD = r"""
import json, time
t0 = time.perf_counter()
import mgc.sim
from mgc.sim import Simulation, SimulationConfig
t1 = time.perf_counter()
sim = Simulation(SimulationConfig.from_dict(PARAMS))
t2 = time.perf_counter()
res = sim.run()
t3 = time.perf_counter()
print(json.dumps({"import": t1 - t0, "build_and_warm": t2 - t1, "first_trial": t3 - t2,
                  "planner_seconds": res.summary["planner_seconds"]}))
"""


def cold(params: dict) -> dict:
    code = COLD.replace("PARAMS", repr(params))
    t = time.perf_counter()
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    d = json.loads(out.stdout)
    d["process_total"] = time.perf_counter() - t
    return d


def sweep_throughput(trials: int, rounds: int, dask: bool) -> dict:
    from mgc.sim.sweep import Sweep, run_sweep
    from mgc.studies import Store

    sweep = Sweep.from_dict({"trials": trials // 2, "base": {"rounds": rounds},
                             "grid": {"robots": [4, 8]}})
    out = {"trials": trials, "rounds": rounds, "runs": {}}
    for workers in (1, 2):
        with Store(":memory:") as store:
            t = time.perf_counter()
            rep = run_sweep(sweep, store=store, workers=workers)
            out["runs"][f"local-{workers}"] = time.perf_counter() - t
            assert rep.errors == 0 and rep.computed == trials
            if workers == 1:
                out["trial_seconds_sum"] = sum(r["job_seconds"] for r in rep.rows)
                ref = [r["mean_tracked"] for r in rep.rows]
            else:
                out["same_results"] = ref == [r["mean_tracked"] for r in rep.rows]
    if dask:
        from mgc.studies.cluster import local_dask_cluster

        with tempfile.TemporaryDirectory() as tmp, \
                local_dask_cluster(Path(tmp) / "dask", workers=2) as cluster, \
                Store(":memory:") as store:
            t = time.perf_counter()
            rep = run_sweep(sweep, store=store, scheduler=cluster["address"])
            out["runs"]["dask-2"] = time.perf_counter() - t
            assert rep.errors == 0
    out["speedup_2_workers"] = out["runs"]["local-1"] / out["runs"]["local-2"]
    return out


def main(quick: bool = False, dask: bool = False, repeat: int = 5) -> None:
    t_all = time.perf_counter()
    load_before = os.getloadavg()
    rows = {}
    rows["paper, greedy"] = trial({**PAPER, "planner": "greedy"}, repeat)
    rows["paper, ilp"] = trial({**PAPER, "planner": "ilp"}, max(1, repeat // 2))
    large = dict(LARGE, rounds=10) if quick else LARGE
    rows["100 robots x 5000 targets, greedy"] = trial({**large, "planner": "greedy"}, 1)
    cold_greedy = cold({**PAPER, "planner": "greedy"})
    sw = sweep_throughput(8 if quick else 32, 20 if quick else 50, dask)
    lines = ["# Simulator benchmark", "",
             f"`python benchmarks/bench_sim.py{' --quick' if quick else ''}{' --dask' if dask else ''}`"
             f" on {os.cpu_count()} CPUs shared with other jobs (load average "
             f"{load_before[0]:.1f} before, {os.getloadavg()[0]:.1f} after), "
             f"{time.perf_counter() - t_all:.0f} s in all. "
             "Wall = `Simulation.run` after the planner was warmed (building the simulation runs "
             "the method once on a tiny instance: numba compilation for greedy); planner = the "
             "sum of the rounds' `mgc.solve` seconds inside that wall time. In-process trials: "
             "best of the runs shown.", "",
             "| trial | runs | wall s (best / median) | CPU s | planner s | planner share | "
             "simulated s per wall s | mean tracked | target |", "|---|---|---|---|---|---|---|---|---|"]
    targets = {"paper, greedy": 1.0, "100 robots x 5000 targets, greedy": 60.0}
    for name, r in rows.items():
        goal = targets.get(name)
        verdict = "-" if goal is None or (quick and "100" in name) else (
            f"< {goal:g} s: {'met' if r['wall_seconds'] < goal else 'NOT met'}")
        lines.append(f"| {name}{' (10 rounds)' if quick and '100' in name else ''} | {r['runs']} | "
                     f"{r['wall_seconds']:.3g} / {r['wall_seconds_median']:.3g} | "
                     f"{r['cpu_seconds']:.3g} | "
                     f"{r['planner_seconds']:.3g} | {100 * r['planner_share']:.1f}% | "
                     f"{r['simulated_per_wall']:.0f} | {r['mean_tracked']:.2f} | {verdict} |")
    lines += ["", "A cold process (paper trial, greedy): `import mgc.sim` "
              f"{cold_greedy['import']:.3g} s, building the simulation and warming greedy "
              f"{cold_greedy['build_and_warm']:.3g} s, then the first trial "
              f"{cold_greedy['first_trial']:.3g} s (planner {cold_greedy['planner_seconds']:.3g} s); "
              f"{cold_greedy['process_total']:.3g} s for the whole process.", "",
              f"Sweep throughput: {sw['trials']} trials ({sw['rounds']} rounds, 4 and 8 robots) "
              "through `run_sweep` with an in-memory store; wall time includes starting the "
              f"workers. Sum of the trials' own times: {sw['trial_seconds_sum']:.2f} s.", "",
              "| run | wall s | trials/s |", "|---|---|---|"]
    for name, secs in sw["runs"].items():
        lines.append(f"| {name} | {secs:.2f} | {sw['trials'] / secs:.2f} |")
    lines += ["", f"Speed-up with 2 local workers: **{sw['speedup_2_workers']:.2f}x**; same results "
              f"with 1 and 2 workers: {sw['same_results']}."]
    write("sim", {"load_average": [load_before, os.getloadavg()], "trials": rows, "cold_process": cold_greedy, "sweep": sw, "quick": quick},
          "\n".join(lines))


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--dask", action="store_true")
    ap.add_argument("--repeat", type=int, default=5)
    a = ap.parse_args()
    main(a.quick, a.dask, a.repeat)
