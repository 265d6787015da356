"""Greedy speed: the literal Algorithm 1, ``greedy`` and ``lazy-greedy`` against the floor.

The floor is one pass computing every candidate's marginal gain over the sparse data
(``mgc.objective.marginal_gains`` at the empty assignment): no greedy can do less than read
its input once. Each method is reported as a multiple of the floor measured in the same run.
``greedy`` runs with its default engine (``auto``: numpy rounds where they take <= 2 ms,
the numba kernel otherwise) and, separately, with the numba kernel; the literal
transcription works in exact rational arithmetic (so it is run on the small sizes only).
Every method must return the literal transcription's assignment.

Times are the minimum wall time over repeated runs; on a machine shared with other work,
where wall times include waits for the processor, the floor and ``greedy``'s default engine
are also timed in processor time of the calling thread (``time.thread_time``, minimum over
20 runs), which such waits do not count. The load is recorded before and after.
Usage: ``python benchmarks/bench_greedy.py [--quick]``.
"""

from __future__ import annotations

import os
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests" / "solvers"))

from _common import best_time, core_instance, write  # noqa: E402

import mgc  # noqa: E402
from mgc.objective import marginal_gains  # noqa: E402

SIZES = [(10, 9, 100), (100, 9, 1000), (200, 25, 5000), (1000, 25, 100000)]
LITERAL_MAX_WORK = 2e8  # target visits of the exact-arithmetic transcription


def _load() -> str:
    return " ".join(f"{x:.2f}" for x in os.getloadavg())


def main(quick: bool = False) -> int:
    from literal_algorithm1 import algorithm1

    sizes = SIZES[:2] if quick else SIZES
    rows = []
    load_before = _load()
    mgc.solve(core_instance(5, 9, 20, 0), method="greedy")  # load the compiled kernel once
    for k, m, n in sizes:
        inst = core_instance(k, m, n, seed=0)
        inst.qualities_csc, inst.total_weight, inst.robot_of  # built once, as any solver would
        getattr(inst, "exact_grid", None)
        zero = np.zeros(inst.n_targets)
        floor = best_time(lambda: marginal_gains(inst, zero), repeat=20)
        mgc.solve(inst, method="greedy", engine="numba")  # the kernel's types for this data
        g = best_time(lambda: mgc.solve(inst, method="greedy"))
        kernel = best_time(lambda: mgc.solve(inst, method="greedy", engine="numba"))
        lazy = best_time(lambda: mgc.solve(inst, method="lazy-greedy"))
        floor_cpu = best_time(lambda: marginal_gains(inst, zero), repeat=20, clock=time.thread_time)
        greedy_cpu = best_time(lambda: mgc.solve(inst, method="greedy"), repeat=20,
                               clock=time.thread_time)
        result = mgc.solve(inst, method="greedy")
        same = result.assignment == mgc.solve(inst, method="lazy-greedy").assignment \
            == mgc.solve(inst, method="greedy", engine="numba").assignment
        # The literal transcription costs about k * (k m) * n / 2 target visits in exact
        # rational arithmetic: run it only where that fits the budget, and say so.
        work = k * k * m * n / 2
        literal = None
        if work < LITERAL_MAX_WORK:
            t = time.perf_counter()
            sigma = algorithm1(inst)
            literal = time.perf_counter() - t
            same = same and tuple(sigma) == result.assignment
        rows.append({"k": k, "m": m, "n": n, "nnz": inst.nnz, "floor_s": floor,
                     "greedy_s": g, "engine": result.stats.get("engine"),
                     "kernel_s": kernel, "lazy_s": lazy, "literal_s": literal,
                     "greedy_x_floor": g / floor, "kernel_x_floor": kernel / floor,
                     "lazy_x_floor": lazy / floor,
                     "literal_x_floor": None if literal is None else literal / floor,
                     "floor_cpu_s": floor_cpu, "greedy_cpu_s": greedy_cpu,
                     "greedy_cpu_x_floor": greedy_cpu / floor_cpu,
                     "exact_comparisons": result.stats.get("exact_comparisons"),
                     "same_assignment": bool(same)})
        print(rows[-1], flush=True)
    lines = [f"Load {load_before} before, {_load()} after (1, 5 and 15 minutes; 2 cores).", "",
             "| k, m, n | nnz | floor (one pass) | greedy (engine) | greedy, numba kernel | "
             "lazy-greedy | literal Algorithm 1 (exact) | processor time: floor, greedy | "
             "same answer |",
             "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lit = "not run (too slow)" if r["literal_s"] is None else \
            f"{r['literal_s']:.3g} s ({r['literal_x_floor']:.0f}x)"
        lines.append(
            f"| {r['k']}, {r['m']}, {r['n']} | {r['nnz']} | {1e3 * r['floor_s']:.3g} ms | "
            f"{1e3 * r['greedy_s']:.3g} ms ({r['greedy_x_floor']:.1f}x, {r['engine']}) | "
            f"{1e3 * r['kernel_s']:.3g} ms ({r['kernel_x_floor']:.1f}x) | "
            f"{1e3 * r['lazy_s']:.3g} ms ({r['lazy_x_floor']:.1f}x) | {lit} | "
            f"{1e3 * r['floor_cpu_s']:.3g} ms, {1e3 * r['greedy_cpu_s']:.3g} ms "
            f"({r['greedy_cpu_x_floor']:.1f}x) | "
            f"{'yes' if r['same_assignment'] else 'NO'} |")
    write("greedy", {"rows": rows, "load_before": load_before, "load_after": _load()},
          "\n".join(lines))
    return 0 if all(r["same_assignment"] for r in rows) else 1


if __name__ == "__main__":
    raise SystemExit(main(quick="--quick" in sys.argv))
