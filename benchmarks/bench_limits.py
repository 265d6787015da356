"""Time limits: how long each method that takes ``time_limit`` really runs when cut by it.

Issue 12 measured ``ilp`` and ``lp`` 1.1-1.7 s over a 0.1 s limit on the library's
``lp-gap-k6`` (280,000 qualities; its LP alone takes many seconds), and ``best`` 124 s with no
limit shown. The target: every such method returns within ``1.1 * limit + 0.2`` seconds.

Each measurement runs in a fresh process (``python -c``), so that a backend abandoned at one
limit (see mgc.solvers._deadline) cannot slow the next measurement; the process prepares the
method first (imports, compiled code, the cvxpy worker -- not part of the limit) and times
``mgc.solve`` itself. Also recorded: the process's total wall time, which includes the
preparation and the wait, at exit, for an abandoned HiGHS thread to reach its own limit.

Usage: ``python benchmarks/bench_limits.py [--quick] [--baseline SRC]``; ``--baseline``
runs the same measurements with another mgc source tree (e.g. an export of main) first on
``PYTHONPATH``, in the same run, for a before/after comparison.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import write  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
INSTANCE = ROOT / "instances" / "adversarial" / "lp-gap-k6.json.gz"
METHODS = ["ilp", "ilp-cvxpy", "lp", "lp-cvxpy", "lp-round", "best", "local-search",
           "non-oblivious-local-search", "brute-force"]
LIMITS = [0.1, 0.3, 1.0]

_CHILD = r"""
import json, sys, time
import mgc
sys.stderr.write(mgc.__file__ + "\n")
from mgc.solvers import method_info
inst = mgc.load(sys.argv[1])
method, limit = sys.argv[2], float(sys.argv[3])
record = method_info(method)
kwargs = {"time_limit": limit}
prepare = getattr(record, "prepare", None)
if prepare is not None:
    prepare(inst, dict(kwargs))
else:  # code without Method.prepare: load greedy's compiled kernel the only way it can
    mgc.solve(inst, method="greedy")
t = time.perf_counter()
r = mgc.solve(inst, method=method, **kwargs)
wall = time.perf_counter() - t
print(json.dumps({"wall": wall, "seconds": r.seconds, "status": r.status.value,
                  "limit": r.limit, "objective": r.objective, "bound": r.bound}))
"""


def measure(method: str, limit: float, pythonpath: str | None) -> dict:
    env = dict(os.environ)
    if pythonpath:
        env["PYTHONPATH"] = pythonpath
    t = time.perf_counter()
    # cwd = the code's root: "python -c" puts the working directory first on sys.path
    out = subprocess.run([sys.executable, "-c", _CHILD, str(INSTANCE), method, str(limit)],
                         capture_output=True, text=True, env=env, timeout=900,
                         cwd=pythonpath or str(ROOT))
    process = time.perf_counter() - t
    if out.returncode != 0:
        return {"method": method, "time_limit": limit, "error": out.stderr.strip()[-300:],
                "process_s": process}
    row = json.loads(out.stdout.strip().splitlines()[-1])
    row.update(method=method, time_limit=limit, process_s=process,
               package=out.stderr.strip().splitlines()[0],
               budget_s=1.1 * limit + 0.2, within=row["wall"] <= 1.1 * limit + 0.2)
    return row


def main(quick: bool = False, baseline: str | None = None) -> int:
    limits = LIMITS[:2] if quick else LIMITS
    runs = {"this": str(ROOT)}
    if baseline:
        runs = {"baseline": str(Path(baseline).resolve()), **runs}
    rows = []
    for label, path in runs.items():
        for method in METHODS:
            for limit in limits:
                row = measure(method, limit, path)
                row["code"] = label
                rows.append(row)
                print(row, flush=True)
    lines = ["| code | method | limit (s) | solve call (s) | within 1.1 limit + 0.2 | status | "
             "process (s) |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        if "error" in r:
            lines.append(f"| {r['code']} | `{r['method']}` | {r['time_limit']} | error: "
                         f"{r['error'][:60]} | - | - | {r['process_s']:.2f} |")
            continue
        lines.append(f"| {r['code']} | `{r['method']}` | {r['time_limit']} | {r['wall']:.3f} | "
                     f"{'yes' if r['within'] else 'NO'} | {r['status']}"
                     f"{' (' + r['limit'] + ')' if r['limit'] else ''} | {r['process_s']:.2f} |")
    ours = [r for r in rows if r["code"] == "this" and "error" not in r]
    lines.append("")
    lines.append(f"This code: {sum(r['within'] for r in ours)} of {len(ours)} solves within "
                 "1.1 x limit + 0.2 s on lp-gap-k6 (2 shared cores; each in a fresh process).")
    write("limits", {"instance": str(INSTANCE.relative_to(ROOT)), "rows": rows},
          "\n".join(lines))
    return 0


if __name__ == "__main__":
    args = sys.argv[1:]
    base = args[args.index("--baseline") + 1] if "--baseline" in args else None
    raise SystemExit(main(quick="--quick" in args, baseline=base))
