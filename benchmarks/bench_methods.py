"""Issue 6: every practical method against the optimum, on the library and on scaled geometry.

Methods: ``greedy``, ``local-search`` (first- and best-improvement), ``non-oblivious-local-search``
(pure, and polished on f), ``lp-round`` and ``best``. For each instance the ratio
objective / reference and the wall time of one (warm) run are recorded.

Instances
---------
* the benchmark library ``instances/`` (every file listed in ``instances/solutions.json``), with
  the recorded optimum as reference (tag ``opt``: proven; ``best``: best known);
* random geometric instances from the paper's size (8 robots, 9 candidates -- stay + 8
  headings -- 50 targets, 50 m^2 per robot, footprint radius 2 m) to 100x larger (800 robots,
  5000 targets), and the same at a dense setting (6 m^2 per robot, radius 3 m) where
  footprints overlap and the LP is fractional: ``_common.core_instance``. Reference: ``ilp``
  with a time limit; when it does not prove optimality the reference is the best objective
  seen (any method) and the row is marked.

Where a reference is only best known, ratios are to it (so they are <= 1 but not proven).

Usage: ``python benchmarks/bench_methods.py [--quick]``; writes ``results/methods.json`` and
``results/methods.md`` (``--from-json`` rewrites the Markdown from the recorded JSON).
"""

from __future__ import annotations

import json
import math
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import core_instance, write  # noqa: E402

import mgc  # noqa: E402
from mgc.verify import verify  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]
ILP_LIMIT = 120.0
METHOD_LIMIT = 300.0

METHODS = [
    ("greedy", "greedy", {}),
    ("ls-first", "local-search", {"strategy": "first"}),
    ("ls-best", "local-search", {"strategy": "best"}),
    ("nols", "non-oblivious-local-search", {}),
    ("nols+polish", "non-oblivious-local-search", {"polish": True}),
    ("lp-round", "lp-round", {}),
    ("best", "best", {}),
]
LABELS = [m[0] for m in METHODS]


def library_family(file: str) -> str:
    group = file.split("/")[0]
    if group == "adversarial":
        return "lib: lp-gap" if "lp-gap" in file else "lib: greedy traps"
    return f"lib: {group}"


def library(quick: bool):
    doc = json.loads((ROOT / "instances" / "solutions.json").read_text())
    entries = doc["instances"]
    if quick:
        entries = [e for e in entries if e["size"]["qualities"] < 600][:12]
    for e in entries:
        opt = e["optimum"]
        yield (library_family(e["file"]), e["file"], lambda e=e: mgc.load(ROOT / "instances" / e["file"]),
               {"value": opt["value"], "tag": opt["tag"], "bound": opt.get("bound")})


def geometric(quick: bool):
    plan = [(1, 5), (10, 3), (100, 2)] if not quick else [(1, 2), (10, 1)]
    for dense in (False, True):
        for scale, seeds in plan:
            k, n = 8 * scale, 50 * scale
            fam = f"geo {'dense' if dense else 'paper'} {scale}x"
            for seed in range(seeds):
                yield (fam, f"core k{k} m9 n{n} seed{seed}{' dense' if dense else ''}",
                       lambda k=k, n=n, seed=seed, dense=dense: core_instance(k, 9, n, seed, dense=dense),
                       None)


def reference_from_ilp(inst) -> dict:
    r = mgc.solve(inst, method="ilp", time_limit=ILP_LIMIT)
    return {"value": r.objective, "tag": "opt" if r.is_optimal else "best", "bound": r.bound,
            "ilp_seconds": r.seconds}


def run_instance(family, name, make, ref) -> dict:
    inst = make()
    if ref is None:
        ref = reference_from_ilp(inst)
    row = {"family": family, "instance": name, "robots": inst.n_robots, "targets": inst.n_targets,
           "candidates": inst.n_candidates, "nnz": inst.nnz, "reference": ref, "methods": {}}
    best_seen = ref["value"]
    for label, method, options in METHODS:
        r = mgc.solve(inst, method=method, time_limit=METHOD_LIMIT, **options)
        rep = verify(inst, r, lp=False, enumerate_limit=0)
        entry = {"objective": r.objective, "bound": r.bound, "seconds": r.seconds,
                 "status": r.status.value, "verified": rep.ok,
                 "passes": r.stats.get("passes"), "moves": r.stats.get("moves"),
                 "local_optimum": r.stats.get("local_optimum")}
        if method == "lp-round" and r.status is mgc.Status.APPROXIMATE:
            entry["objective_over_lp"] = r.objective / r.stats["lp_bound"] if r.stats["lp_bound"] else 1.0
            entry["lp_bound"] = r.stats["lp_bound"]
            entry["lp_seconds"] = r.stats["lp_seconds"]
            entry["rounding_seconds"] = r.stats["rounding_seconds"]
        if method == "best":
            entry["winner"] = r.stats.get("winner")
            entry["certified_ratio"] = r.stats.get("certified_ratio")
        if method == "non-oblivious-local-search":
            entry["objective_before_polish"] = r.stats.get("objective_before_polish")
        row["methods"][label] = entry
        best_seen = max(best_seen, r.objective)
    if ref["tag"] != "opt" and best_seen > ref["value"]:
        ref["value"] = best_seen  # the best known improves; ratios stay <= 1
    ref_value = ref["value"]
    for entry in row["methods"].values():
        entry["ratio"] = entry["objective"] / ref_value if ref_value > 0 else 1.0
    top = max(e["objective"] for e in row["methods"].values())
    tol = 1e-9 * max(1.0, abs(top))
    heuristics = [lab for lab in LABELS if lab != "best"]
    row["winners"] = [lab for lab in heuristics if row["methods"][lab]["objective"] >= top - tol]
    return row


def summarise(rows: list[dict]) -> dict:
    fams: dict[str, dict] = {}
    for row in rows:
        f = fams.setdefault(row["family"], {"instances": 0, "proven": 0, "methods": {}})
        f["instances"] += 1
        f["proven"] += row["reference"]["tag"] == "opt"
        for lab in LABELS:
            e = row["methods"][lab]
            s = f["methods"].setdefault(lab, {"ratios": [], "seconds": [], "wins": 0})
            s["ratios"].append(e["ratio"])
            s["seconds"].append(e["seconds"])
            s["wins"] += lab in row["winners"]
    out = {}
    for fam, f in fams.items():
        out[fam] = {"instances": f["instances"], "proven": f["proven"], "methods": {
            lab: {"mean_ratio": sum(s["ratios"]) / len(s["ratios"]), "worst_ratio": min(s["ratios"]),
                  "mean_seconds": sum(s["seconds"]) / len(s["seconds"]),
                  "max_seconds": max(s["seconds"]), "wins": s["wins"]}
            for lab, s in f["methods"].items()}}
    return out


def fmt_time(s: float) -> str:
    if s < 1e-3:
        return f"{s * 1e6:.0f} µs"
    if s < 1:
        return f"{s * 1e3:.1f} ms"
    return f"{s:.2f} s"


def table(summary: dict, rows: list[dict]) -> str:
    lines = ["### Methods against the optimum (issue 6)", "",
             "Ratio objective / optimum: mean and worst (worst in brackets) per family, and "
             "mean wall time of one run. `n` instances, `opt` of them with a proven optimum "
             "(the others: ratio to the best known). Produced by `python "
             "benchmarks/bench_methods.py`.", ""]
    head = "| family | n (opt) | " + " | ".join(LABELS) + " |"
    lines += [head, "|" + " --- |" * (len(LABELS) + 2)]
    for fam, s in summary.items():
        cells = [f"{s['methods'][lab]['mean_ratio']:.4f} ({s['methods'][lab]['worst_ratio']:.4f})"
                 for lab in LABELS]
        lines.append(f"| {fam} | {s['instances']} ({s['proven']}) | " + " | ".join(cells) + " |")
    lines += ["", "Mean wall time per run:", "", head, "|" + " --- |" * (len(LABELS) + 2)]
    for fam, s in summary.items():
        cells = [fmt_time(s["methods"][lab]["mean_seconds"]) for lab in LABELS]
        lines.append(f"| {fam} | {s['instances']} ({s['proven']}) | " + " | ".join(cells) + " |")
    heur = [lab for lab in LABELS if lab != "best"]
    lines += ["", "Wins (instances where the method reaches the best objective of all, ties "
              "counted for each):", "", "| family | " + " | ".join(heur) + " |",
              "|" + " --- |" * (len(heur) + 1)]
    for fam, s in summary.items():
        lines.append(f"| {fam} | " + " | ".join(str(s["methods"][lab]["wins"]) for lab in heur) + " |")
    winners: dict[str, int] = {}
    for r in rows:
        w = r["methods"]["best"].get("winner")
        winners[w] = winners.get(w, 0) + 1
    lines += ["", "Inside `best`, the run whose assignment was returned (first on ties): "
              + ", ".join(f"{name} {count}" for name, count in
                          sorted(winners.items(), key=lambda kv: -kv[1]))
              + f". On {sum(not r['winners'] for r in rows)} instances no column above wins: "
              "only local search started from lp-round's assignment (inside `best`) reached "
              "the top objective."]
    lp_ratios = [(r["methods"]["lp-round"]["objective_over_lp"], r["instance"]) for r in rows
                 if "objective_over_lp" in r["methods"]["lp-round"]]
    cert = [(r["methods"]["best"]["certified_ratio"], r["instance"]) for r in rows
            if r["methods"]["best"].get("certified_ratio") is not None]
    lines += [""]
    if lp_ratios:
        w = min(lp_ratios)
        lines.append(f"- lp-round: worst objective / LP = {w[0]:.4f} ({w[1]}); the theorem "
                     f"promises >= 1 - 1/e = {1 - math.exp(-1):.4f}.")
    if cert:
        w = min(cert)
        mean = sum(c for c, _ in cert) / len(cert)
        lines.append(f"- best: certified ratio objective / bound (no ILP) mean {mean:.4f}, worst "
                     f"{w[0]:.4f} ({w[1]}).")
    unverified = [(r["instance"], lab) for r in rows for lab in LABELS
                  if not r["methods"][lab]["verified"]]
    lines.append(f"- `mgc.verify` (without LP or enumeration) passed on "
                 f"{sum(len(LABELS) for _ in rows) - len(unverified)} of "
                 f"{len(rows) * len(LABELS)} results." if not unverified else
                 f"- verification FAILED on {unverified}")
    nols_t = [r["methods"]["nols"]["seconds"] / max(r["methods"]["ls-first"]["seconds"], 1e-9)
              for r in rows]
    nols_better = sum(r["methods"]["nols"]["objective"] > r["methods"]["ls-first"]["objective"] + 1e-9
                      for r in rows)
    nols_worse = sum(r["methods"]["nols"]["objective"] < r["methods"]["ls-first"]["objective"] - 1e-9
                     for r in rows)
    nols_t.sort()
    lines.append(f"- non-oblivious vs oblivious local search (both first-improvement from greedy): "
                 f"better on {nols_better}, worse on {nols_worse}, equal on "
                 f"{len(rows) - nols_better - nols_worse} of {len(rows)} instances; median time "
                 f"ratio nols / ls-first {nols_t[len(nols_t) // 2]:.1f}x.")
    return "\n".join(lines)


def main(quick: bool = False, from_json: bool = False) -> int:
    if from_json:  # rewrite the Markdown table from the recorded rows (no new measurement)
        from mgc.files import write_text_atomic
        from _common import RESULTS

        payload = json.loads((RESULTS / "methods.json").read_text())
        text = table(payload["summary"], payload["rows"])
        write_text_atomic(RESULTS / "methods.md", text.rstrip() + "\n")
        print(text)
        return 0
    warm = core_instance(5, 9, 20, 0)
    for _, method, options in METHODS:
        mgc.solve(warm, method=method, **options)  # load numba, HiGHS
    rows = []
    t0 = time.perf_counter()
    for family, name, make, ref in [*library(quick), *geometric(quick)]:
        t = time.perf_counter()
        row = run_instance(family, name, make, ref)
        rows.append(row)
        print(f"{time.perf_counter() - t0:8.1f}s  {family:22s} {name:45s} "
              + " ".join(f"{lab}={row['methods'][lab]['ratio']:.4f}" for lab in LABELS)
              + f"  ({time.perf_counter() - t:.1f}s)", flush=True)
    summary = summarise(rows)
    write("methods" if not quick else "methods_quick",
          {"quick": quick, "ilp_time_limit": ILP_LIMIT, "method_time_limit": METHOD_LIMIT,
           "methods": {lab: {"method": m, "options": o} for lab, m, o in METHODS},
           "summary": summary, "rows": rows},
          table(summary, rows))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(quick="--quick" in sys.argv[1:], from_json="--from-json" in sys.argv[1:]))
