"""The LP relaxation: HiGHS's dual simplex, primal simplex and interior point, and what
``options="auto"`` picks.

No algorithm wins everywhere on MGC LPs, so ``mgc.solve(method="lp")`` chooses by the
instance's structure and size (:func:`mgc.solvers.lp.choose_lp_options`). This solves the
LP of every instance of the library (``instances/``) and of the exact-solver benchmark
families (``benchmarks/families.py``, which the rule was *not* written on, except the
sparse family) with each algorithm (best of ``REPEAT`` solves, each capped at ``LIMIT``
seconds; the model is built once, outside the timing) and reports, per group of
instances, how often ``auto`` picked the fastest and the geometric mean of auto's time over
the fastest algorithm's. Usage: ``python benchmarks/bench_lp.py [--quick]`` (``--quick``:
models of at most 20,000 columns).
"""

from __future__ import annotations

import math
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import write  # noqa: E402
from families import load_family  # noqa: E402

import mgc  # noqa: E402
from mgc.solvers.formulation import build  # noqa: E402
from mgc.solvers.highs import solve_highs  # noqa: E402
from mgc.solvers.lp import (DUAL_SIMPLEX, INTERIOR_POINT, PRIMAL_SIMPLEX,  # noqa: E402
                            choose_lp_options, lp_columns)

ROOT = Path(__file__).resolve().parents[1]
LIMIT = 30.0
REPEAT = 3
ALGORITHMS = {"dual simplex": DUAL_SIMPLEX, "primal simplex": PRIMAL_SIMPLEX,
              "interior point": INTERIOR_POINT}


def instances(quick: bool) -> list[tuple[str, str, mgc.Instance]]:
    """(group, name, instance): the library by folder, then the families but ``library``."""
    out = []
    for path in sorted((ROOT / "instances").glob("*/*.json*")):
        if path.parent.name in ("counterexamples",):
            continue  # a handful of 2-robot instances: every algorithm takes < 1 ms
        out.append((path.parent.name, str(path.relative_to(ROOT / "instances")), mgc.load(path)))
    for entry, inst in load_family(None):
        if entry["family"] != "library":
            out.append((f"family {entry['family']}", inst.name, inst))
    if quick:
        out = [row for row in out if lp_columns(row[2]) <= 20000]
    return out


def timed(form, options: dict) -> float | None:
    best = None
    for _ in range(REPEAT):
        ans = solve_highs(form, integer=False, options=dict(options), time_limit=LIMIT)
        if not ans.finished:
            return None
        best = ans.solve_seconds if best is None else min(best, ans.solve_seconds)
        if best > 2.0:
            break
    return best


def label(options: dict) -> str:
    return next(name for name, o in ALGORITHMS.items() if o == options)


def main(argv: list[str]) -> int:
    rows = []
    for group, name, inst in instances("--quick" in argv):
        if inst.n_candidates == 0:
            continue
        form = build(inst, "assignment")
        times = {alg: timed(form, o) for alg, o in ALGORITHMS.items()}
        auto = label(choose_lp_options(inst))
        done = {k: v for k, v in times.items() if v is not None}
        fastest = min(done, key=done.get) if done else None
        rows.append({"group": group, "instance": name, "columns": lp_columns(inst),
                     **{f"{k} s": v for k, v in times.items()}, "auto": auto, "fastest": fastest,
                     "auto / fastest": (times[auto] / done[fastest]
                                        if times[auto] is not None and fastest else None)})
        print(rows[-1], flush=True)

    def cell(v):
        return f"> {LIMIT:g} s" if v is None else (f"{v * 1e3:.1f} ms" if v < 1 else f"{v:.2f} s")

    def ratio(v):
        return "-" if v is None else f"{v:.2f}"

    groups = sorted({r["group"] for r in rows}, key=[r["group"] for r in rows].index)
    lines = ["Per group: instances, how often `auto` picked the fastest of the three "
             "algorithms, and the geometric mean (and worst) of auto's time over the fastest "
             f"one's (best of {REPEAT} solves each, {LIMIT:g} s cap, model built outside the "
             "timing; an auto pick that hit the cap counts as the cap).", "",
             "| group | instances | auto fastest | auto / fastest | worst |", "|---|---|---|---|---|"]
    summary = {}
    for g in groups:
        mine = [r for r in rows if r["group"] == g]
        ratios = [r["auto / fastest"] if r["auto / fastest"] is not None else LIMIT / min(
            v for k, v in r.items() if k.endswith(" s") and v) for r in mine]
        gm = math.exp(sum(math.log(x) for x in ratios) / len(ratios))
        hits = sum(r["auto"] == r["fastest"] for r in mine)
        summary[g] = {"instances": len(mine), "auto_fastest": hits, "geomean": gm, "worst": max(ratios)}
        lines.append(f"| {g} | {len(mine)} | {hits} | {gm:.2f} | {max(ratios):.2f} |")
    lines += ["", "| group | instance | columns | " + " | ".join(ALGORITHMS) + " | auto picks | auto / fastest |",
              "|---|---|---|" + "---|" * len(ALGORITHMS) + "---|---|"]
    lines += [f"| {r['group']} | {r['instance']} | {r['columns']} | "
              + " | ".join(cell(r[f'{a} s']) for a in ALGORITHMS)
              + f" | {r['auto']} | {ratio(r['auto / fastest'])} |" for r in rows]
    write("lp", {"rows": rows, "summary": summary, "time_limit": LIMIT, "repeat": REPEAT},
          "\n".join(lines))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
