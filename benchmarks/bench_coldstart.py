"""Cold start: the first solve in a fresh process, against a warm one and against ``mgc methods``.

Issue 12: ``mgc solve instances/examples/example-8x9x50.json --method greedy`` reported
0.7-2.2 s (numba compiled or loaded its cache inside the solve) where the warm solve takes
under a millisecond. Targets: the fresh command reports under 10 ms, and the whole command
takes at most 1.5x the time of ``mgc methods`` (which imports the same modules).

Measured, each ``--repeat`` times in fresh processes (the median is reported):

* ``mgc methods`` and ``mgc solve EXAMPLE --method greedy --json``: wall time, and the
  ``seconds`` the solve reports;
* the same solve on a mid-size instance whose greedy runs the numba kernel
  (``instances/geometric/bench-k100-m9-n1000.json.gz``): its ``seconds`` (compilation or the
  cache load happen in the method's ``prepare``, before the clock) against the warm solve
  in one process;
* the auto engine's crossover: the numpy rounds and the warm numba kernel on instances of
  growing k * nnz, to check :data:`mgc.solvers.greedy.AUTO_NUMPY_SECONDS`.

Usage: ``python benchmarks/bench_coldstart.py [--repeat N] [--baseline SRC]``
(``--baseline``: another mgc source tree, e.g. an export of main, measured in the same run).
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import best_time, core_instance, write  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "instances" / "examples" / "example-8x9x50.json"
MID = ROOT / "instances" / "geometric" / "bench-k100-m9-n1000.json.gz"


def _run(args: list[str], pythonpath: str | None) -> tuple[float, str]:
    env = dict(os.environ)
    if pythonpath:
        env["PYTHONPATH"] = pythonpath
    t = time.perf_counter()
    # cwd = the code's root: "python -m" puts the working directory first on sys.path
    out = subprocess.run([sys.executable, "-m", "mgc", *args], capture_output=True, text=True,
                         env=env, timeout=600, cwd=pythonpath or str(ROOT))
    wall = time.perf_counter() - t
    if out.returncode != 0:
        raise RuntimeError(f"mgc {' '.join(args)} failed: {out.stderr.strip()[-300:]}")
    return wall, out.stdout


def _commands(repeat: int, pythonpath: str | None) -> dict:
    methods_wall, solve_wall, solve_seconds, mid_seconds, mid_wall = [], [], [], [], []
    for _ in range(repeat):
        methods_wall.append(_run(["methods"], pythonpath)[0])
        wall, out = _run(["solve", str(EXAMPLE), "--method", "greedy", "--json"], pythonpath)
        solve_wall.append(wall)
        solve_seconds.append(json.loads(out)["seconds"])
        wall, out = _run(["solve", str(MID), "--method", "greedy", "--json"], pythonpath)
        mid_wall.append(wall)
        mid_seconds.append(json.loads(out)["seconds"])
    med = statistics.median
    return {"methods_wall_s": med(methods_wall), "solve_wall_s": med(solve_wall),
            "solve_reported_s": med(solve_seconds),
            "solve_over_methods": med(solve_wall) / med(methods_wall),
            "mid_wall_s": med(mid_wall), "mid_reported_s": med(mid_seconds),
            "raw": {"methods": methods_wall, "solve": solve_wall, "solve_seconds": solve_seconds,
                    "mid_wall": mid_wall, "mid_seconds": mid_seconds}}


def _warm() -> dict:
    import mgc

    example, mid = mgc.load(EXAMPLE), mgc.load(MID)
    for inst in (example, mid):
        mgc.solve(inst, method="greedy")
    return {"example_warm_s": best_time(lambda: mgc.solve(example, method="greedy"), repeat=20),
            "mid_warm_s": best_time(lambda: mgc.solve(mid, method="greedy"), repeat=20)}


def _crossover() -> list[dict]:
    import mgc
    from mgc.solvers.greedy import AUTO_SECONDS_PER_ENTRY, AUTO_SECONDS_PER_ROUND, resolve_engine

    rows = []
    mgc.solve(core_instance(5, 9, 20, 0), method="greedy", engine="numba")
    for k, m, n in [(5, 9, 50), (8, 9, 50), (10, 9, 100), (20, 9, 200), (50, 9, 500),
                    (100, 9, 1000), (200, 25, 5000)]:
        inst = core_instance(k, m, n, seed=0)
        inst.qualities_csc, inst.total_weight, inst.exact_grid  # built once, as any solver would
        numpy_s = best_time(lambda: mgc.solve(inst, method="greedy", engine="numpy"), repeat=5)
        numba_s = best_time(lambda: mgc.solve(inst, method="greedy", engine="numba"), repeat=5)
        estimate = k * (inst.nnz * AUTO_SECONDS_PER_ENTRY + AUTO_SECONDS_PER_ROUND)
        rows.append({"k": k, "m": m, "n": n, "nnz": inst.nnz, "numpy_s": numpy_s,
                     "numba_warm_s": numba_s, "estimate_numpy_s": estimate,
                     "auto": resolve_engine(inst, "auto")})
        print(rows[-1], flush=True)
    return rows


def main(repeat: int = 7, baseline: str | None = None) -> int:
    codes = {"this": str(ROOT)}
    if baseline:
        codes = {"baseline": str(Path(baseline).resolve()), **codes}
    measured = {label: _commands(repeat, path) for label, path in codes.items()}
    for label, m in measured.items():
        print(label, {k: v for k, v in m.items() if k != "raw"}, flush=True)
    warm = _warm()
    cross = _crossover()
    lines = ["| code | `mgc methods` | `mgc solve` example, greedy (wall) | ratio | reported "
             "seconds | mid-size greedy (wall / reported) |", "|---|---|---|---|---|---|"]
    for label, m in measured.items():
        lines.append(f"| {label} | {m['methods_wall_s']:.3f} s | {m['solve_wall_s']:.3f} s | "
                     f"{m['solve_over_methods']:.2f}x | {1e3 * m['solve_reported_s']:.2f} ms | "
                     f"{m['mid_wall_s']:.2f} s / {1e3 * m['mid_reported_s']:.2f} ms |")
    lines += ["", f"Warm, in one process: example {1e3 * warm['example_warm_s']:.2f} ms, "
                  f"mid-size {1e3 * warm['mid_warm_s']:.2f} ms (medians of {repeat} fresh "
                  "processes above; 2 shared cores).", "",
              "| k, m, n | nnz | numpy rounds | numba (warm) | estimate (numpy) | auto picks |",
              "|---|---|---|---|---|---|"]
    for r in cross:
        lines.append(f"| {r['k']}, {r['m']}, {r['n']} | {r['nnz']} | {1e3 * r['numpy_s']:.2f} ms | "
                     f"{1e3 * r['numba_warm_s']:.2f} ms | {1e3 * r['estimate_numpy_s']:.2f} ms | "
                     f"{r['auto']} |")
    write("coldstart", {"repeat": repeat, "commands": measured, "warm": warm,
                        "crossover": cross}, "\n".join(lines))
    return 0


if __name__ == "__main__":
    args = sys.argv[1:]
    n = int(args[args.index("--repeat") + 1]) if "--repeat" in args else 7
    base = args[args.index("--baseline") + 1] if "--baseline" in args else None
    raise SystemExit(main(repeat=n, baseline=base))
