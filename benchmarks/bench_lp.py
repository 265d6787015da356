"""The LP relaxation: HiGHS dual simplex vs interior point, and what ``options="auto"`` picks.

Neither algorithm wins everywhere on MGC LPs, so ``mgc.solve(method="lp")`` chooses by a
structure statistic (:func:`mgc.solvers.lp.choose_lp_options`). This measures both on
library instances of each kind (each solve capped at ``LIMIT`` seconds) and reports whether
``auto`` picked the faster one. Usage: ``python benchmarks/bench_lp.py``.
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import write  # noqa: E402

import mgc  # noqa: E402
from mgc.solvers.lp import choose_lp_options  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
LIMIT = 60.0
FILES = ["geometric/dense-k50-m9-n500.json.gz", "geometric/paper100x-k800-m9-n5000.json.gz",
         "geometric/bench-k200-m25-n5000.json.gz", "random/k100-m10-n1000.json.gz",
         "random/k200-m10-n2000.json.gz", "adversarial/lp-gap-k5.json.gz"]


def main() -> int:
    rows = []
    for name in FILES:
        inst = mgc.load(ROOT / "instances" / name)
        times = {}
        for label, options in (("simplex", {}), ("ipm", {"solver": "ipm"})):
            r = mgc.solve(inst, method="lp", time_limit=LIMIT, options=options)
            times[label] = r.seconds if r.bound is not None else None
        auto = "ipm" if choose_lp_options(inst) else "simplex"
        finished = {k: v for k, v in times.items() if v is not None}
        faster = min(finished, key=finished.get) if finished else None
        rows.append({"file": name, **{f"{k}_s": v for k, v in times.items()}, "auto": auto,
                     "auto_is_faster": auto == faster})
        print(rows[-1], flush=True)

    def cell(v):
        return f"> {LIMIT:g} s" if v is None else f"{v:.2f} s"

    lines = ["| instance | dual simplex | interior point | auto picks | auto faster |",
             "|---|---|---|---|---|"]
    lines += [f"| {r['file']} | {cell(r['simplex_s'])} | {cell(r['ipm_s'])} | {r['auto']} | "
              f"{'yes' if r['auto_is_faster'] else 'no'} |" for r in rows]
    write("lp", {"rows": rows, "time_limit": LIMIT}, "\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
