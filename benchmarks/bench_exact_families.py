"""``ilp`` against plain HiGHS (and the textbook MCLP model) on the benchmark families.

The families (``benchmarks/families.py``, instances checked against the hash manifest) are
the ones the pipeline's choices are *checked* on. Per instance, in one run and interleaved
(round robin, ``--repeat`` rounds, default 3):

``plain``
    the plain assignment formulation (every target with a positive quality gets its y's,
    no reductions, no MIP start, unscaled costs) given to HiGHS with only
    ``mip_rel_gap = 1e-9`` set;
``mclp`` (MCLP family only)
    the textbook maximal covering location model (Church and ReVelle 1974): x_s binary per
    site, y_i binary per demand point, ``y_i <= sum of the x_s covering i``,
    ``sum_s x_s = p``, ``max sum w_i y_i``, with only ``mip_rel_gap = 1e-9`` set;
``before``
    the pipeline as it was: ``mgc/solvers/ilp.py`` of the ``--before`` commit (default
    ``main``) loaded from git into its own module, run on the same instance in the same
    process;
``ilp``
    ``ilp`` with its defaults.

Once per instance (not repeated: they only say whether a part pays), ``ilp`` with one part
switched off or changed: ``no-dominance``, ``no-components``, ``no-aggregate``,
``no-incumbents``, ``no-support``, ``heuristics`` (HiGHS's primal heuristics kept in the
seeded MIP), ``assignment`` and ``threshold`` (formulation forced), ``presolve`` (HiGHS's
presolve back on in the final MIP), each with a time limit
of ``min(--limit, max(10 s, 4 x ilp's median time))`` (a variant at its limit is censored:
its ratio is a lower bound).

Every solve has ``--limit`` seconds (default 60). Reported: per family the geometric mean
over instances of the per-instance time ratio (each instance's ratio is the median over the
rounds of the ratio measured within the round) and the spread (min and max of the
per-round ratios). Ratios of censored times (a solve at the limit) are marked. These
machines are shared and noisy (2 cores, other jobs running), which is why only ratios
measured side by side are reported. Usage: ``python benchmarks/bench_exact_families.py
[--repeat R] [--limit S] [--families a,b] [--before COMMIT] [--quick]``.
"""

from __future__ import annotations

import math
import statistics
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import write  # noqa: E402
from families import load_family  # noqa: E402

import mgc  # noqa: E402
from mgc.result import OPTIMALITY_TOLERANCE, relative_gap  # noqa: E402
from mgc.solvers.formulation import build  # noqa: E402
from mgc.solvers.highs import load_highspy  # noqa: E402

VARIANTS = {"no-dominance": {"dominance": False}, "no-components": {"components": False},
            "no-aggregate": {"aggregate": False}, "no-incumbents": {"incumbents": False},
            "no-support": {"support": False}, "heuristics": {"heuristics": True},
            "assignment": {"formulation": "assignment"}, "threshold": {"formulation": "threshold"},
            "presolve": {"options": {"presolve": "on"}}}


def load_before(commit: str):
    """``mgc/solvers/ilp.py`` of ``commit`` as a module of its own (the pipeline as it was)."""
    import subprocess
    import types

    root = Path(__file__).resolve().parents[1]
    source = subprocess.run(["git", "show", f"{commit}:mgc/solvers/ilp.py"], cwd=root,
                            check=True, capture_output=True, text=True).stdout
    sha = subprocess.run(["git", "rev-parse", commit], cwd=root, check=True,
                         capture_output=True, text=True).stdout.strip()
    module = types.ModuleType("ilp_before")
    module.__dict__["__name__"] = "ilp_before"
    sys.modules["ilp_before"] = module  # dataclasses look their module up
    exec(compile(source, f"{commit}:mgc/solvers/ilp.py", "exec"), module.__dict__)
    return module, sha


BEFORE_MODULE = None


def _highs(n_vars: int, cost: np.ndarray, lower: np.ndarray, upper: np.ndarray, A,
           row_lower: np.ndarray, row_upper: np.ndarray, integer: np.ndarray,
           time_limit: float) -> dict[str, Any]:
    """A MIP (maximisation) on HiGHS with only mip_rel_gap = 1e-9 (and the limit) set."""
    highspy = load_highspy()
    t0 = time.perf_counter()
    h = highspy.Highs()
    h.setOptionValue("output_flag", False)
    h.setOptionValue("mip_rel_gap", 1e-9)
    h.setOptionValue("time_limit", float(time_limit))
    inf = highspy.kHighsInf
    A = A.tocsc()
    h.passModel(n_vars, A.shape[0], int(A.nnz), int(highspy.MatrixFormat.kColwise.value),
                int(highspy.ObjSense.kMaximize.value), 0.0, cost, lower, upper,
                np.where(np.isinf(row_lower), -inf, row_lower),
                np.where(np.isinf(row_upper), inf, row_upper),
                A.indptr.astype(np.int32), A.indices.astype(np.int32), A.data.astype(np.float64),
                np.where(integer, int(highspy.HighsVarType.kInteger.value),
                         int(highspy.HighsVarType.kContinuous.value)).astype(np.int32))
    h.run()
    info = h.getInfo()
    status = h.getModelStatus().name
    obj = float(info.objective_function_value)
    bound = float(info.mip_dual_bound)
    return {"seconds": time.perf_counter() - t0, "status": status, "objective": obj,
            "bound": bound, "optimal": status == "kOptimal",
            "gap": relative_gap(obj, bound) if math.isfinite(bound) else None}


def plain(inst: mgc.Instance, limit: float) -> dict[str, Any]:
    inst = fresh(inst)
    t0 = time.perf_counter()
    f = build(inst, "assignment", reduce=False)
    out = _highs(f.n_vars, f.cost, f.col_lower, f.col_upper, f.A, f.row_lower, f.row_upper,
                 f.integer, limit)
    out["seconds"] = time.perf_counter() - t0
    return out


def mclp_model(inst: mgc.Instance, limit: float) -> dict[str, Any]:
    """The textbook MCLP model of an instance whose robots all share robot 0's sites."""
    import scipy.sparse as sp

    inst = fresh(inst)
    t0 = time.perf_counter()
    p = inst.n_robots
    m = inst.n_trajectories(0)
    cover = inst.qualities[:m].tocsc()          # site x point, entry = the point's weight
    weight = np.zeros(inst.n_targets)
    np.maximum.at(weight, inst.indices, inst.data)
    points = np.flatnonzero(np.diff(cover.indptr) > 0)
    n = points.size
    link = sp.hstack([-(cover[:, points] > 0).T.astype(float), sp.eye(n)])  # y_i - sum x_s <= 0
    count = sp.hstack([sp.csr_matrix(np.ones((1, m))), sp.csr_matrix((1, n))])
    A = sp.vstack([count, link]).tocsc()
    out = _highs(m + n, np.r_[np.zeros(m), weight[points]], np.zeros(m + n), np.ones(m + n), A,
                 np.r_[p, np.full(n, -np.inf)], np.r_[p, np.zeros(n)],
                 np.ones(m + n, dtype=bool), limit)
    out["seconds"] = time.perf_counter() - t0
    return out


def fresh(inst: mgc.Instance) -> mgc.Instance:
    """A copy without the cached facts (CSC view, shared targets...) an earlier solve built,
    so that no solver of a round profits from another's work."""
    import pickle

    return pickle.loads(pickle.dumps(inst))


def before(inst: mgc.Instance, limit: float) -> dict[str, Any]:
    inst = fresh(inst)
    r = BEFORE_MODULE.ilp(inst, time_limit=limit)
    assert r.objective == mgc.evaluate(inst, r.assignment)
    return {"seconds": r.seconds, "status": r.status.value, "objective": r.objective,
            "bound": r.bound, "optimal": r.status is mgc.Status.OPTIMAL, "gap": r.gap}


def ilp(inst: mgc.Instance, limit: float, **options) -> dict[str, Any]:
    inst = fresh(inst)
    r = mgc.solve(inst, method="ilp", time_limit=limit, **options)
    assert r.objective == mgc.evaluate(inst, r.assignment)
    st = r.stats
    return {"seconds": r.seconds, "status": r.status.value, "objective": r.objective,
            "bound": r.bound, "optimal": r.status is mgc.Status.OPTIMAL, "gap": r.gap,
            "formulation": st.get("formulation") if "variables" in st else "no MIP",
            "components": (f"{st.get('mip_components')} ({st.get('components_closed_by_bound') or 0}"
                           " closed by B(w))" if st.get("mip_components") else "-"),
            "dominated": st.get("dominated_candidates"), "kept": st.get("kept_candidates"),
            "aggregated_robots": st.get("aggregated_robots"),
            "incumbents": st.get("incumbents"), "phases": {
                k: st.get(k) for k in ("lp_seconds", "local_search_seconds", "lp_round_seconds",
                                       "support_mip_seconds", "mip_seconds", "nodes")}}


def geomean(values: list[float]) -> float:
    return math.exp(sum(math.log(v) for v in values) / len(values))


def run_instance(entry: dict, inst: mgc.Instance, repeat: int, limit: float) -> dict[str, Any]:
    solvers = {"plain": lambda: plain(inst, limit), "before": lambda: before(inst, limit),
               "ilp": lambda: ilp(inst, limit)}
    if entry["family"] == "mclp":
        solvers["mclp"] = lambda: mclp_model(inst, limit)
    rounds: list[dict[str, Any]] = []
    for _ in range(repeat):
        rounds.append({name: solve() for name, solve in solvers.items()})
    cap = min(limit, max(10.0, 4 * statistics.median(r["ilp"]["seconds"] for r in rounds)))
    variants = {name: ilp(inst, cap, **opts) for name, opts in VARIANTS.items()}
    ref = max(r["ilp"]["objective"] for r in rounds)
    for rnd in rounds:  # every proven optimum must agree
        for name, res in rnd.items():
            if res["optimal"] and abs(res["objective"] - ref) > 1e-7 * max(1.0, abs(ref)):
                raise AssertionError(f"{inst.name}: {name} claims {res['objective']} != {ref}")
    return {"family": entry["family"], "name": entry["name"], "k": inst.n_robots,
            "candidates": inst.n_candidates, "n": inst.n_targets, "nnz": inst.nnz,
            "rounds": rounds, "variants": variants}


def ratios(row: dict, num: str, den: str) -> list[float]:
    return [r[num]["seconds"] / r[den]["seconds"] for r in row["rounds"]]


def summarise(rows: list[dict]) -> dict[str, Any]:
    fams: dict[str, Any] = {}
    for fam in dict.fromkeys(r["family"] for r in rows):
        mine = [r for r in rows if r["family"] == fam]
        out: dict[str, Any] = {"instances": len(mine)}
        pairs = [("ilp", "plain"), ("before", "plain"), ("ilp", "before")]
        if fam == "mclp":
            pairs += [("ilp", "mclp"), ("before", "mclp")]
        for num, den in pairs:
            per = [statistics.median(ratios(r, num, den)) for r in mine]
            allr = [x for r in mine for x in ratios(r, num, den)]
            out[f"{num}/{den}"] = {"geomean": geomean(per), "min": min(allr), "max": max(allr)}
        for v in VARIANTS:  # variant time / ilp's median time on the same instance
            per = [r["variants"][v]["seconds"] / statistics.median(x["ilp"]["seconds"] for x in r["rounds"])
                   for r in mine]
            out[f"{v}/ilp"] = geomean(per)
            out[f"{v}_censored"] = sum(not r["variants"][v]["optimal"] for r in mine)
        out["ilp_optimal"] = sum(all(x["ilp"]["optimal"] for x in r["rounds"]) for r in mine)
        out["plain_optimal"] = sum(all(x["plain"]["optimal"] for x in r["rounds"]) for r in mine)
        fams[fam] = out
    return fams


def table(rows: list[dict], fams: dict[str, Any], repeat: int, limit: float) -> str:
    def cell(d: dict) -> str:
        return f"{d['geomean']:.2f} ({d['min']:.2f}-{d['max']:.2f})"

    lines = [f"Geometric mean over each family's instances of the time ratio (median of {repeat} "
             "interleaved rounds per instance; in brackets the smallest and largest single-round "
             f"ratio). Time limit {limit:g} s per solve; gap 1e-9 for every solver.", "",
             "| family | instances | ilp / plain HiGHS | before / plain HiGHS | ilp / before | "
             "ilp / MCLP model | ilp optimal | plain optimal |",
             "|---|---|---|---|---|---|---|---|"]
    for fam, f in fams.items():
        mclp = cell(f["ilp/mclp"]) if "ilp/mclp" in f else "-"
        lines.append(f"| {fam} | {f['instances']} | {cell(f['ilp/plain'])} | "
                     f"{cell(f['before/plain'])} | {cell(f['ilp/before'])} | {mclp} | "
                     f"{f['ilp_optimal']}/{f['instances']} | {f['plain_optimal']}/{f['instances']} |")
    lines += ["", "Each part switched off alone (one run per instance): geometric mean of "
              "its time / ilp's (above 1: the part pays on that family).", "",
              "| family | " + " | ".join(VARIANTS) + " |", "|---|" + "---|" * len(VARIANTS)]
    for fam, f in fams.items():
        lines.append(f"| {fam} | " + " | ".join(
            f"{f[f'{v}/ilp']:.2f}" + (f" ({f[f'{v}_censored']} at limit)" if f[f'{v}_censored'] else "")
            for v in VARIANTS) + " |")
    lines += ["", "| family | instance | k | candidates | n | plain s | before s | ilp s | "
              "MCLP model s | ilp status | formulation | MIP components | dominated | aggregated |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        med = {name: statistics.median(x[name]["seconds"] for x in r["rounds"])
               for name in r["rounds"][0]}
        last = r["rounds"][-1]["ilp"]
        star = {name: "" if all(x[name]["optimal"] for x in r["rounds"]) else "*"
                for name in r["rounds"][0]}
        mc = f"{med['mclp']:.3g}{star['mclp']}" if "mclp" in med else "-"
        lines.append(f"| {r['family']} | {r['name']} | {r['k']} | {r['candidates']} | {r['n']} | "
                     f"{med['plain']:.3g}{star['plain']} | {med['before']:.3g}{star['before']} | "
                     f"{med['ilp']:.3g}{star['ilp']} | {mc} | {last['status']} | "
                     f"{last['formulation']} | {last['components']} | {last['dominated'] or 0} | "
                     f"{last['aggregated_robots'] or 0} |")
    lines += ["", "Times are medians of the rounds; * = not proven optimal within the limit in "
              "some round (its time is the limit: the ratio is censored)."]
    return "\n".join(lines)


def main(argv: list[str]) -> int:
    repeat = int(argv[argv.index("--repeat") + 1]) if "--repeat" in argv else 3
    limit = float(argv[argv.index("--limit") + 1]) if "--limit" in argv else 60.0
    global BEFORE_MODULE
    commit = argv[argv.index("--before") + 1] if "--before" in argv else "main"
    BEFORE_MODULE, before_sha = load_before(commit)
    chosen = argv[argv.index("--families") + 1].split(",") if "--families" in argv else None
    loaded = load_family(chosen)
    if "--quick" in argv:
        loaded = [(e, i) for e, i in loaded if i.n_candidates * max(i.n_targets, 1) <= 200 * 200]
    mgc.solve(loaded[0][1], method="ilp")  # compile and load once, outside every timing
    plain(loaded[0][1], limit)
    before(loaded[0][1], limit)
    rows = []
    for entry, inst in loaded:
        rows.append(run_instance(entry, inst, repeat, limit))
        r = rows[-1]
        print(r["family"], r["name"], {name: round(statistics.median(x[name]["seconds"] for x in r["rounds"]), 3)
                                       for name in r["rounds"][0]}, flush=True)
    fams = summarise(rows)
    goals = {
        "ilp <= 0.5 x plain on every family": {f: v["ilp/plain"]["geomean"] <= 0.5 for f, v in fams.items()},
        "mclp: ilp <= MCLP model": fams["mclp"]["ilp/mclp"]["geomean"] <= 1.0 if "mclp" in fams else None,
        "overlap (100,9,1000) proven optimal within 60 s": [
            all(x["ilp"]["optimal"] and x["ilp"]["seconds"] <= 60 for x in r["rounds"])
            for r in rows if r["family"] == "overlap" and r["k"] == 100],
    }
    write("exact_families", {"repeat": repeat, "limit": limit, "before_commit": before_sha,
                             "optimality_tolerance": OPTIMALITY_TOLERANCE,
                             "families": fams, "goals": goals, "rows": rows},
          table(rows, fams, repeat, limit))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
