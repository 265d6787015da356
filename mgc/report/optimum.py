"""Greedy against the optimum: the study the paper did not do.

Every built-in method (:func:`mgc.solvers.methods`) solves three sets of instances as jobs
of the study runner (:mod:`mgc.studies`, task :func:`mgc.report.tasks.solve`: warmed up, so
``seconds`` is the solve and not an import or a compilation):

* **the library** (``instances/``, found by :func:`mgc.library.library_path`), whose proven
  optima are recorded in ``instances/solutions.json`` (matched by content hash);
* **fresh generated sets**: :data:`FAMILIES` (random uniform, unweighted and integer
  qualities, the paper's geometric setting, clustered and dense) on seeds the library does
  not use (from :data:`FRESH_SEED`);
* **a size ladder** of the paper's geometric density (``n = 6.25 k`` targets, 9 candidates a
  robot) for the time against size.

For each instance the optimum ``OPT`` is the value an exact method proved in this run (the
methods of kind ``"exact"`` in :mod:`mgc.solvers.registry`: they must agree), else the
library's proven value;
instances without a proven optimum are kept apart (their rows say so) and no ratio is
computed from a bound. Ratios: ``objective / OPT`` for a method returning an assignment,
``OPT / bound`` for a relaxation; each is checked against the method's proven ratio
``method_info(m).guarantee.ratio(k)`` (only on runs that no limit cut short) within
:data:`RATIO_TOL`.

:func:`plan` builds the instances and jobs of a preset (:data:`QUICK`, :data:`FULL`),
:func:`analyse` turns the runner's outcomes into one row per (instance, method),
:func:`claims` says what held, :func:`write_section` draws the figures and writes the tables;
:data:`STUDY` is the section (:class:`mgc.report.study.Study`). The claims: Theorem 2
(greedy/OPT >= 1/2) is the paper's; the rest (greedy's bound, the LP gap, every method's
proven ratio, the exact methods' agreement, proven optima, jobs without errors) check the
toolkit.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

import mgc
from mgc import plotting, tolerances
from mgc.generators import generate
from mgc.library import library_path
from mgc.report.document import CHECK, PAPER, Claim, Figure, Section, Table, fmt
from mgc.report.study import Study, StudyPlan
from mgc.solvers import method_info, methods
from mgc.solvers.registry import lp_factor
from mgc.studies.comparison import load_solutions
from mgc.studies.jobs import Job
from mgc.studies.store import write_table

__all__ = ["QUICK", "FULL", "FAMILIES", "FRESH_SEED", "RATIO_TOL", "Entry", "Plan", "plan",
           "analyse", "claims", "summary", "time_table", "write_section", "FIGURES", "TABLES",
           "optimum_of", "exact_methods", "methods_for", "solve_jobs", "write_rows", "OptimumStudy",
           "STUDY"]

#: Generated instances use seeds from here on (the library's use 0-9).
FRESH_SEED = 1000

#: The size ladder's seeds (apart from the families', so no instance is in two sets).
LADDER_SEED = 2000

#: The time slopes are fitted from this size on (below it a solve takes about a
#: millisecond, where timer and scheduling noise dominate).
SLOPE_MIN_NNZ = 1000

#: Slack of the guarantee checks, relative (:data:`mgc.tolerances.GUARANTEE_CHECK`).
RATIO_TOL = tolerances.GUARANTEE_CHECK

#: Generated families: (kind, parameters).
FAMILIES: dict[str, tuple[str, dict[str, Any]]] = {
    "random uniform": ("random", {"k": 5, "m": 4, "n": 20, "density": 0.3}),
    "random unweighted": ("random", {"k": 5, "m": 4, "n": 20, "density": 0.3,
                                     "weighted": False}),
    "random integer (ties)": ("random", {"k": 6, "m": 3, "n": 15, "density": 0.3,
                                         "quality": "integer", "scale": 3.0}),
    "geometric paper": ("geometric", {"k": 8, "m": 9, "n": 50}),
    "geometric clustered": ("geometric", {"k": 8, "m": 9, "n": 50, "targets": "clustered"}),
    "geometric dense": ("geometric", {"k": 8, "m": 9, "n": 50, "area_per_robot": 6.0,
                                      "radius": 3.0}),
}

#: Presets. ``library_max_seconds``: library instances whose recorded ILP took at most this
#: (None: all); ``seeds``: instances per family; ``ladder``: robot counts of the size ladder;
#: ``cvxpy_max_nnz``, ``brute_max``: the cvxpy cross-checks and brute force run only up to
#: these sizes (stored qualities; assignments).
QUICK: dict[str, Any] = {"library_max_seconds": 0.06, "library_max_nnz": 2000, "seeds": 5,
                         "ladder": (4, 5, 8, 16, 64, 128, 256), "ladder_seeds": 1, "time_limit": 20.0,
                         "cvxpy_max_nnz": 300, "brute_max": 20_000}
FULL: dict[str, Any] = {"library_max_seconds": None, "library_max_nnz": None, "seeds": 40,
                        "ladder": (4, 5, 6, 8, 16, 32, 64, 128, 256, 512, 1024),
                        "ladder_seeds": 3,
                        "time_limit": 60.0, "cvxpy_max_nnz": 20_000, "brute_max": 600_000}

#: Figure stems and table files of the section.
FIGURES = ("optimum_greedy", "optimum_bound", "optimum_lp_gap", "optimum_methods",
           "optimum_time")
TABLES = ("optimum_rows.csv", "optimum_summary.csv", "optimum_time.csv")


def exact_methods() -> tuple[str, ...]:
    """The methods of kind ``"exact"`` (:func:`mgc.solvers.method_info`): their optimal
    results prove OPT, and must agree."""
    return tuple(m for m in methods() if method_info(m).kind == "exact")


@dataclass(frozen=True)
class Entry:
    """An instance of the study: its set, a label (file or generator call), the instance,
    and the library's recorded optimum (or None)."""

    set: str
    label: str
    instance: Any
    known: Mapping[str, Any] | None = None

    @property
    def assignments(self) -> int:
        """The number of assignments, or the first partial product above 10^9."""
        total = 1
        for c in self.instance.trajectory_counts:
            total *= int(c)
            if total > 10 ** 9:
                break
        return total


@dataclass
class Plan:
    """The entries and jobs of one preset; ``jobs[i]`` are the jobs of ``entries[i]``."""

    preset: dict[str, Any]
    entries: list[Entry]
    jobs: list[list[Any]] = field(default_factory=list)

    @property
    def all_jobs(self) -> list[Any]:
        return [j for js in self.jobs for j in js]


def _library(preset: Mapping[str, Any]) -> list[Entry]:
    lib = library_path()
    sols = load_solutions(lib / "solutions.json")
    doc = json.loads((lib / "solutions.json").read_text())
    out = []
    for e in doc["instances"]:
        rec = e.get("optimum", {})
        cap = preset.get("library_max_seconds")
        if cap is not None and (rec.get("seconds") is None or rec["seconds"] > cap):
            continue
        nnz_cap = preset.get("library_max_nnz")
        if nnz_cap is not None and e["size"]["qualities"] > nnz_cap:
            continue
        inst = mgc.load(lib / e["file"])
        group = e["file"].split("/")[0]
        out.append(Entry(f"library: {group}", f"instances/{e['file']}", inst,
                         sols.by_hash.get(inst.content_hash)))
    return out


def _generated(preset: Mapping[str, Any]) -> list[Entry]:
    out = []
    for name, (kind, params) in FAMILIES.items():
        for s in range(preset["seeds"]):
            seed = FRESH_SEED + s
            inst = generate(kind, seed=seed, **params)
            args = " ".join(f"--{k} {v}" for k, v in params.items())
            out.append(Entry(f"generated: {name}", f"mgc generate {kind} {args} --seed {seed}",
                             inst))
    return out


def _ladder(preset: Mapping[str, Any]) -> list[Entry]:
    out = []
    for k in preset["ladder"]:
        n = max(1, round(6.25 * k))
        for s in range(preset["ladder_seeds"]):
            seed = LADDER_SEED + s
            inst = generate("geometric", seed=seed, k=k, m=9, n=n)
            out.append(Entry("size ladder: geometric paper density",
                             f"mgc generate geometric --k {k} --m 9 --n {n} --seed {seed}", inst))
    return out


def methods_for(entry: Entry, preset: Mapping[str, Any], *,
                kinds: Sequence[str] | None = None, also: Sequence[str] = ()) -> list[str]:
    """mgc's own methods of ``kinds`` (all when None) and ``also``, in the registry's order,
    that fit ``entry`` at ``preset``: brute force up to ``brute_max`` assignments, the cvxpy
    cross-checks up to ``cvxpy_max_nnz`` stored qualities."""
    out = []
    for m in methods(own_only=True):
        if kinds is not None and method_info(m).kind not in kinds and m not in also:
            continue
        if m == "brute-force" and entry.assignments > preset["brute_max"]:
            continue
        if m.endswith("-cvxpy") and entry.instance.nnz > preset["cvxpy_max_nnz"]:
            continue
        out.append(m)
    return out


def solve_jobs(entry: Entry, methods_: Sequence[str], preset: Mapping[str, Any]) -> list[Job]:
    """One :func:`mgc.report.tasks.solve` job per method on ``entry`` (the preset's
    ``time_limit`` for the methods that take one)."""
    jobs = []
    for m in methods_:
        info = method_info(m)
        jobs.append(Job("mgc.report.tasks:solve", entry.instance, {"method": m},
                        time_limit=preset["time_limit"] if info.takes_time_limit else None,
                        version=f"{mgc.__version__}+{m}.{info.version}",
                        labels={"file": entry.label, "set": entry.set}))
    return jobs


def plan(preset: Mapping[str, Any] | str = "quick") -> Plan:
    """The instances and jobs of ``preset`` (``"quick"``, ``"full"`` or a dict like them)."""
    p = dict({"quick": QUICK, "full": FULL}[preset] if isinstance(preset, str) else preset)
    entries = _library(p) + _generated(p) + _ladder(p)
    pl = Plan(p, entries)
    pl.jobs = [solve_jobs(e, methods_for(e, p), p) for e in entries]
    return pl


def optimum_of(entry: Entry, records: Mapping[str, Mapping[str, Any]]) -> tuple[float | None, str,
                                                                             list[str]]:
    """``(OPT, source, disagreements)``: the optimum proven in this run by an exact method
    (or the library's proven value), where it comes from, and any exact results that
    disagree with it (beyond 10 x :data:`mgc.tolerances.OPTIMALITY` relative; the library's
    value, proven to HiGHS's tolerance, beyond :data:`mgc.tolerances.LP_SOLVER`)."""
    exact = exact_methods()
    proven = [(m, r["objective"]) for m, r in records.items()
              if m in exact and r.get("status") == "optimal" and r.get("objective") is not None]
    known = entry.known
    if proven:
        value, source = proven[0][1], f"{proven[0][0]} (this run)"
    elif known is not None and known.get("tag") == "optimal":
        value, source = float(known["value"]), "library (proven)"
    else:
        return None, "none proven", []
    scale = max(abs(value), 1e-300)
    bad = [f"{m} {v:.12g}" for m, v in proven
           if abs(v - value) > 10 * tolerances.OPTIMALITY * scale]
    if known is not None and known.get("tag") == "optimal" and \
            abs(float(known["value"]) - value) > tolerances.LP_SOLVER * scale:
        bad.append(f"library {float(known['value']):.12g}")
    return value, source, bad


def analyse(pl: Plan, outcomes: Mapping[str, Any]) -> list[dict[str, Any]]:
    """One row per (instance, method): sizes, status, objective, bound, OPT and its source,
    the ratio and the method's proven ratio, whether it held, seconds, limit. ``outcomes``
    maps job keys to :class:`~mgc.studies.JobOutcome`."""
    rows = []
    for e, jobs in zip(pl.entries, pl.jobs):
        inst = e.instance
        records: dict[str, dict[str, Any]] = {}
        errors: dict[str, str] = {}
        for j in jobs:
            o = outcomes[j.key]
            if o.ok and o.record is not None:
                records[j.method] = o.record
            else:
                errors[j.method] = o.error or "error"
        opt, source, bad = optimum_of(e, records)
        for j in jobs:
            m = j.method
            info = method_info(m)
            rec = records.get(m, {})
            obj, bound = rec.get("objective"), rec.get("upper_bound")
            relax = info.kind == "relaxation"
            ratio = None
            if opt is not None:
                if relax and bound:
                    ratio = opt / bound
                elif not relax and obj is not None:
                    ratio = obj / opt if opt > 0 else (1.0 if obj == 0 else None)
            g = info.guarantee.ratio(inst.n_robots)
            limited = rec.get("limit") is not None
            held = None
            if ratio is not None and g is not None and not limited:
                held = bool(ratio >= g * (1 - RATIO_TOL))
            rows.append({
                "set": e.set, "instance": e.label, "name": inst.name, "robots": inst.n_robots,
                "candidates": inst.n_candidates, "targets": inst.n_targets, "nnz": inst.nnz,
                "method": m, "kind": info.kind, "status": rec.get("status", "error"),
                "objective": obj, "bound": bound, "opt": opt, "opt_source": source,
                "exact_disagree": "; ".join(bad) or None,
                "ratio": ratio, "guarantee": g, "held": held,
                "bound_over_opt": (bound / opt) if (bound is not None and opt) else None,
                "seconds": rec.get("seconds"), "limit": rec.get("limit"),
                "error": errors.get(m),
            })
    return rows


def _by(rows: Sequence[Mapping[str, Any]], **where: Any) -> list[Mapping[str, Any]]:
    return [r for r in rows if all(r.get(k) == v for k, v in where.items())]


def _worst(rows: Sequence[Mapping[str, Any]], key: str = "ratio") -> Mapping[str, Any] | None:
    vals = [r for r in rows if r.get(key) is not None]
    return min(vals, key=lambda r: r[key]) if vals else None


def claims(rows: Sequence[Mapping[str, Any]]) -> list[Claim]:
    """What held, computed from the rows: Theorem 2 is the paper's claim, the rest are checks
    of the toolkit."""
    out: list[Claim] = []
    g = [r for r in _by(rows, method="greedy") if r["ratio"] is not None]
    w = _worst(g)
    if g:
        ok = all(r["ratio"] >= 0.5 * (1 - RATIO_TOL) for r in g)
        out.append(Claim(
            "greedy/OPT >= 1/2 on every instance with a proven optimum (Theorem 2)", ok,
            f"{len(g)} instances; worst {w['ratio']:.4f} ({w['name']}, {w['set']}); "
            f"mean {np.mean([r['ratio'] for r in g]):.4f}; greedy optimal on "
            f"{sum(1 for r in g if r['ratio'] >= 1 - tolerances.VALUE_EQUAL)}", PAPER))
    gb = [r for r in _by(rows, method="greedy") if r["bound_over_opt"] is not None]
    if gb:
        ok = all(r["bound_over_opt"] >= 1 - RATIO_TOL for r in gb)
        ratios = [r["bound_over_opt"] for r in gb]
        out.append(Claim(
            "greedy's data-dependent bound is an upper bound on OPT (bound >= OPT)", ok,
            f"{len(gb)} instances; bound/OPT from {min(ratios):.4f} to {max(ratios):.4f} "
            f"(median {np.median(ratios):.4f}): greedy certifies greedy/bound >= "
            f"{min(r['objective'] / r['bound'] for r in gb if r['bound']):.4f} without OPT",
            CHECK))
    lp = [r for r in _by(rows, method="lp") if r["ratio"] is not None]
    if lp:
        wl = _worst(lp)
        ok = all(r["held"] is not False for r in lp)
        out.append(Claim(
            "OPT/LP >= 1 - (1 - 1/k)^k >= 1 - 1/e (the LP's integrality gap)", ok,
            f"{len(lp)} instances; worst OPT/LP {wl['ratio']:.4f} ({wl['name']}, k = "
            f"{wl['robots']}, bound {wl['guarantee']:.4f}); OPT = LP on "
            f"{sum(1 for r in lp if r['ratio'] >= 1 - tolerances.LP_SOLVER)}", CHECK))
    bad_methods = []
    parts = []
    for m in dict.fromkeys(r["method"] for r in rows):
        mr = [r for r in _by(rows, method=m) if r["held"] is not None]
        if not mr:
            continue
        fails = [r for r in mr if r["held"] is False]
        if fails:
            bad_methods.append(f"{m} on {len(fails)} ({fails[0]['name']}: {fails[0]['ratio']:.6g} "
                               f"< {fails[0]['guarantee']:.6g})")
        parts.append(f"{m} {len(mr)}")
    out.append(Claim("every method's ratio is at least its proven ratio (runs no limit cut)",
                     not bad_methods,
                     ("failed: " + "; ".join(bad_methods) + ". ") * bool(bad_methods)
                     + "checked: " + ", ".join(parts), CHECK))
    dis = [r for r in rows if r["exact_disagree"] and r["method"] == "greedy"]
    n_opt = len({r["instance"] for r in rows if r["opt"] is not None})
    out.append(Claim(f"the exact methods ({', '.join(exact_methods())}) and the library's "
                     "recorded optima agree", not dis,
                     f"{n_opt} instances with a proven optimum"
                     + (f"; disagreements: {dis[0]['instance']}: {dis[0]['exact_disagree']}"
                        if dis else ""), CHECK))
    none = sorted({r["instance"] for r in rows if r["opt"] is None})
    out.append(Claim("every instance has a proven optimum (a ratio needs one)", not none,
                     f"{len(none)} of {len({r['instance'] for r in rows})} without one (their "
                     "ratios are not computed)" + (": " + ", ".join(none[:4])
                                                   + (" ..." if len(none) > 4 else "")) * bool(none),
                     CHECK))
    errs = [r for r in rows if r["error"]]
    out.append(Claim("every job finished without an error", not errs,
                     f"{len(rows)} jobs" + (f"; {len(errs)} errors, e.g. {errs[0]['method']} on "
                                            f"{errs[0]['instance']}: {errs[0]['error']}"
                                            if errs else ""), CHECK))
    return out


def summary(rows: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Per (set, method): instances, mean, median and worst ratio, mean seconds."""
    out = []
    sets = list(dict.fromkeys(r["set"] for r in rows))
    for s in sets:
        for m in dict.fromkeys(r["method"] for r in rows if r["set"] == s):
            sel = _by(rows, set=s, method=m)
            rs = [r["ratio"] for r in sel if r["ratio"] is not None]
            secs = [r["seconds"] for r in sel if r["seconds"] is not None]
            w = _worst(sel)
            out.append({"set": s, "method": m, "instances": len(sel), "with OPT": len(rs),
                        "mean ratio": float(np.mean(rs)) if rs else None,
                        "median ratio": float(np.median(rs)) if rs else None,
                        "worst ratio": min(rs) if rs else None,
                        "worst on": w["name"] if w else None,
                        "mean seconds": float(np.mean(secs)) if secs else None})
    return out


def time_table(rows: Sequence[Mapping[str, Any]]) -> tuple[list[dict[str, Any]], dict[str, float]]:
    """Median seconds per (method, size) on the size ladder, and each method's log-log slope
    (least squares of log seconds on log stored qualities, over the sizes with at least
    :data:`SLOPE_MIN_NNZ` stored qualities that no limit cut; at least 3 of them)."""
    ladder = [r for r in rows if r["set"].startswith("size ladder") and r["seconds"]]
    out = []
    slopes = {}
    for m in dict.fromkeys(r["method"] for r in ladder):
        sel = _by(ladder, method=m)
        sizes = sorted({r["robots"] for r in sel})
        xs, ys = [], []
        for k in sizes:
            at = _by(sel, robots=k)
            med = float(np.median([r["seconds"] for r in at]))
            nnz = float(np.median([r["nnz"] for r in at]))
            cut = sum(1 for r in at if r["limit"] is not None)
            out.append({"method": m, "robots": k, "targets": at[0]["targets"], "nnz": nnz,
                        "median seconds": med, "runs": len(at), "cut by a limit": cut})
            if not cut and nnz >= SLOPE_MIN_NNZ:
                xs.append(math.log(nnz))
                ys.append(math.log(med))
        if len(xs) >= 3:
            slopes[m] = float(np.polyfit(xs, ys, 1)[0])
    return out, slopes


# ---------------------------------------------------------------------------- figures
_LINES = ("-", "--", "-.", ":")


def style(i: int) -> dict[str, Any]:
    """Colour, marker and line style of series ``i``: a different colour for each of the first
    20 series (:func:`mgc.plotting.distinct_color`), and the line style and marker shift every
    8, so the first 32 differ in one of them at least."""

    return {"color": plotting.distinct_color(i), "marker": plotting.marker(i + i // 8),
            "ls": _LINES[(i + i // 8) % 4]}


def _sets(rows):
    return list(dict.fromkeys(r["set"] for r in rows if not r["set"].startswith("size ladder")))


def _ecdf(ax, values, **kw):
    v = np.sort(np.asarray(values, dtype=float))
    y = np.arange(1, v.size + 1) / v.size
    ax.step(np.concatenate([[v[0]], v]), np.concatenate([[0.0], y]), where="post", **kw)


def plot_greedy(rows, path, *, dpi=None):
    """ECDF of greedy/OPT per instance set, against the guarantee 1/2."""
    sets = _sets(rows)
    with plotting.figure(path, width="page", ncols=2, aspect=0.75, dpi=dpi,
                         title="Greedy against the optimum: distribution of greedy / OPT",
                         caption="Each curve is the fraction of a set's instances with "
                         "greedy / OPT at most x (OPT proven). Dotted: the guarantee 1/2 "
                         "(Theorem 2). Right: only the instances where greedy is not optimal "
                         "(each curve over that subset, its count in the legend; x from the "
                         "worst ratio).") as (fig, (a, b)):
        worst = 1.0
        for i, s in enumerate(sets):
            vals = [r["ratio"] for r in _by(rows, set=s, method="greedy") if r["ratio"] is not None]
            if not vals:
                continue
            worst = min(worst, min(vals))
            st = style(i)
            kw = dict(color=st["color"], ls=st["ls"])
            sub = [v for v in vals if v < 1 - tolerances.VALUE_EQUAL]
            _ecdf(a, vals, label=f"{s} ({len(vals)}; {len(sub)} not optimal)", **kw)
            if sub:
                _ecdf(b, sub, **kw)
        for ax in (a, b):
            ax.axvline(0.5, color="grey", ls=":", lw=1.0)
            plotting.axis_labels(ax, "greedy / OPT", "fraction of instances")
        a.set_xlim(0.45, 1.01)
        b.set_xlim(max(0.45, worst - 0.02), 1.0)
        a.set_title("(a) all instances")
        b.set_title("(b) only where greedy is not optimal")
        # One legend for both panels, right of (b): the series are (a)'s, all of them.
        b.legend(*a.get_legend_handles_labels(), loc="upper left", bbox_to_anchor=(1.02, 1.0),
                 borderaxespad=0.0, fontsize=6)
    return Path(path)


def plot_bound(rows, path, *, dpi=None):
    """Greedy's certified ratio (objective / its own bound) against the true ratio."""
    sets = _sets(rows)
    with plotting.figure(path, width="page", ncols=2, aspect=0.8, dpi=dpi,
                         title="Greedy's data-dependent bound against the true optimum",
                         caption="(a) Each point an instance: greedy / OPT (true) against "
                         "greedy / bound (what greedy certifies alone, without OPT); below the "
                         "diagonal the bound is loose. (b) bound / OPT per set (>= 1 for a "
                         "valid bound).") as (fig, (a, b)):
        for i, s in enumerate(sets):
            sel = [r for r in _by(rows, set=s, method="greedy")
                   if r["ratio"] is not None and r["bound"]]
            if not sel:
                continue
            st = style(i)
            a.scatter([r["ratio"] for r in sel], [r["objective"] / r["bound"] for r in sel],
                      s=9, color=st["color"], marker=st["marker"], alpha=0.7, label=s, lw=0)
            _ecdf(b, [r["bound_over_opt"] for r in sel], color=st["color"], ls=st["ls"],
                  label=s)
        a.plot([0.45, 1], [0.45, 1], color="grey", ls=":", lw=1.0)
        a.axhline(0.5, color="grey", ls="--", lw=0.7)
        a.set_xlim(0.45, 1.01)
        a.set_ylim(0.45, 1.01)
        plotting.axis_labels(a, "greedy / OPT", "greedy / greedy's bound")
        plotting.axis_labels(b, "greedy's bound / OPT", "fraction of instances")
        b.axvline(1.0, color="grey", ls=":", lw=1.0)
        a.set_title("(a) certified against true ratio")
        b.set_title("(b) how far the bound is above OPT")
        plotting.legend(b, outside=True, fontsize=6)
    return Path(path)


def plot_lp_gap(rows, path, *, dpi=None):
    """OPT / LP per instance against k, with 1 - (1 - 1/k)^k and 1 - 1/e."""
    sets = _sets(rows)
    with plotting.figure(path, width="column", aspect=0.8, dpi=dpi,
                         title="The LP gap: OPT / LP",
                         caption="Each point an instance (OPT proven, LP the certified "
                         "relaxation bound). Line: the worst case 1 - (1 - 1/k)^k; dashed: "
                         "1 - 1/e.") as (fig, ax):
        kmax = 2
        for i, s in enumerate(sets):
            sel = [r for r in _by(rows, set=s, method="lp") if r["ratio"] is not None]
            if not sel:
                continue
            kmax = max(kmax, max(r["robots"] for r in sel))
            rng = np.random.default_rng(i)
            k = np.array([r["robots"] for r in sel], dtype=float)
            st = style(i)
            ax.scatter(k * np.exp(rng.uniform(-0.06, 0.06, k.size)), [r["ratio"] for r in sel],
                       s=8, color=st["color"], marker=st["marker"], alpha=0.7, label=s, lw=0)
        ks = np.unique(np.round(np.geomspace(1, kmax * 1.2, 60)).astype(int))
        ax.plot(ks, [lp_factor(int(k)) for k in ks], color="black", lw=1.0,
                label=r"$1 - (1 - 1/k)^k$")
        ax.axhline(1 - math.exp(-1), color="grey", ls="--", lw=0.8, label=r"$1 - 1/e$")
        ax.set_xscale("log")
        ax.set_ylim(0.6, 1.02)
        plotting.axis_labels(ax, "robots k (count)", "OPT / LP")
        plotting.legend(ax, outside=True, fontsize=5.5)  # beside the axes: never over a point
    return Path(path)


def plot_methods(rows, path, *, dpi=None):
    """Each method's ratio over every instance with a proven optimum, and its guarantee."""
    methods = list(dict.fromkeys(r["method"] for r in rows))
    data, guar, names = [], [], []
    for m in methods:
        vals = [r["ratio"] for r in _by(rows, method=m) if r["ratio"] is not None]
        if not vals:
            continue
        gs = [r["guarantee"] for r in _by(rows, method=m) if r["guarantee"] is not None]
        data.append(vals)
        guar.append(min(gs) if gs else None)
        names.append(m)
    with plotting.figure(path, width="page", aspect=0.42, dpi=dpi,
                         title="Every method's ratio to the optimum",
                         caption="objective / OPT for methods returning an assignment, OPT / "
                         "bound for the relaxations (lp, lp-cvxpy); boxes: quartiles, whiskers "
                         "to the extremes, a point per instance. Red bar: the method's smallest "
                         "proven ratio over these instances.") as (fig, ax):
        pos = np.arange(len(data))
        ax.boxplot(data, positions=pos, widths=0.55, whis=(0, 100), showfliers=False,
                   medianprops={"color": plotting.color(1)})
        rng = np.random.default_rng(0)
        for i, vals in enumerate(data):
            ax.scatter(i + rng.uniform(-0.18, 0.18, len(vals)), vals, s=3, alpha=0.35,
                       color=plotting.color(0), lw=0)
            if guar[i] is not None:
                ax.plot([i - 0.35, i + 0.35], [guar[i]] * 2, color=plotting.color(1), lw=2)
        ax.set_xticks(pos, names, rotation=25, ha="right")
        ax.set_ylim(0.45, 1.02)
        plotting.axis_labels(ax, None, "ratio to the optimum")
    return Path(path)


def plot_time(rows, path, *, dpi=None):
    """Median solve seconds against stored qualities per method, log-log: heuristics on the
    left, exact methods and relaxations on the right."""
    table, slopes = time_table(rows)
    methods = list(dict.fromkeys(r["method"] for r in table))
    with plotting.figure(path, width="page", ncols=2, aspect=0.85, dpi=dpi, sharey=True,
                         title="Time against size (size ladder, the paper's density)",
                         caption="Median seconds of the solve (after a warm-up in each worker: "
                         "no import or compilation) against the number of stored qualities "
                         "(n = 6.25 k targets, 9 candidates a robot); circled: runs cut by "
                         f"the time limit. Legend: the log-log slope over the sizes with at "
                         f"least {SLOPE_MIN_NNZ} stored qualities.") as (fig, (a, b)):
        for i, m in enumerate(methods):
            ax = a if method_info(m).kind == "heuristic" else b
            sel = [r for r in table if r["method"] == m]
            x = [r["nnz"] for r in sel]
            y = [r["median seconds"] for r in sel]
            lab = f"{m} ({slopes[m]:.2f})" if m in slopes else m
            ax.plot(x, y, label=lab, **style(i))
            cut = [r for r in sel if r["cut by a limit"]]
            if cut:
                ax.scatter([r["nnz"] for r in cut], [r["median seconds"] for r in cut], s=40,
                           facecolors="none", edgecolors="black", lw=0.8)
        for ax, title in ((a, "(a) heuristics"), (b, "(b) exact methods and relaxations")):
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_title(title)
        lo, hi = a.get_ylim()  # shared: headroom above the data for the legends
        a.set_ylim(lo, lo * (hi / lo) ** 1.5)
        for ax in (a, b):
            plotting.legend(ax, loc="upper left", fontsize=5.5, ncol=2)
        plotting.axis_labels(a, "stored qualities (count)", "solve time (s)")
        plotting.axis_labels(b, "stored qualities (count)", None)
    return Path(path)


# ---------------------------------------------------------------------------- section
def write_section(pl: Plan, outcomes: Mapping[str, Any], out: Any, *,
                  formats: Sequence[str] = ("png", "svg"), dpi: float | None = None) -> Section:
    """Analyse, draw and tabulate into ``out`` (a :class:`mgc.report.document.Output`)."""
    return write_rows(pl, analyse(pl, outcomes), out, formats=formats, dpi=dpi)


def write_rows(pl: Plan, rows: Sequence[Mapping[str, Any]], out: Any, *,
               formats: Sequence[str] = ("png", "svg"), dpi: float | None = None) -> Section:
    """The section of :func:`analyse`'s ``rows``: figures, tables, text and claims."""
    cl = claims(rows)
    summ = summary(rows)
    ttable, slopes = time_table(rows)
    figs = []
    for stem, plot, caption in (
            ("optimum_greedy", plot_greedy, "Distribution of greedy / OPT per instance set."),
            ("optimum_bound", plot_bound, "Greedy's own bound against the true optimum."),
            ("optimum_lp_gap", plot_lp_gap, "OPT / LP against the number of robots."),
            ("optimum_methods", plot_methods, "Every method's ratio to the optimum."),
            ("optimum_time", plot_time, "Solve time against size, log-log.")):
        for f in formats:
            plot(rows, out.claim(f"{stem}.{f}"), dpi=dpi)
        figs.append(Figure(stem, caption, tuple(formats)))
    write_table(rows, out.claim("optimum_rows.csv"))
    write_table(summ, out.claim("optimum_summary.csv"))
    write_table(ttable, out.claim("optimum_time.csv"))
    n_inst = len(pl.entries)
    by_set = {}
    for e in pl.entries:
        by_set[e.set] = by_set.get(e.set, 0) + 1
    greedy_summ = [r for r in summ if r["method"] == "greedy"]
    text = [
        f"Every built-in method solved {n_inst} instances ({', '.join(f'{v} {k}' for k, v in by_set.items())}) "
        f"as {sum(len(j) for j in pl.jobs)} study jobs. OPT is the optimum an exact method "
        "proved in this run (or the library's proven value); ratios are objective / OPT, and "
        "OPT / bound for the relaxations. Time is the solve's wall time after a warm-up in "
        "each worker (build and solve, no import or compilation); ILP-type methods had a "
        f"time limit of {fmt(pl.preset['time_limit'])} s; brute force ran up to "
        f"{pl.preset['brute_max']:,} assignments and the cvxpy cross-checks up to "
        f"{pl.preset['cvxpy_max_nnz']:,} stored qualities.",
        f"Log-log slopes of the median time on the size ladder (sizes with at least "
        f"{SLOPE_MIN_NNZ} stored qualities): "
        + ", ".join(f"{m} {s:.2f}" for m, s in slopes.items()) + "." if slopes else
        "Too few sizes on the ladder for a slope.",
    ]
    return Section(STUDY.key, STUDY.title, text, cl, figs, [
        Table("optimum_summary.csv", "Greedy per instance set (all methods in the file):",
              greedy_summ, ["set", "instances", "with OPT", "mean ratio", "median ratio",
                            "worst ratio", "worst on", "mean seconds"]),
        Table("optimum_time.csv", "Median solve time on the size ladder:",
              [r for r in ttable if r["method"] in ("greedy", "lazy-greedy", "ilp", "lp",
                                                     "brute-force")],
              ["method", "robots", "targets", "nnz", "median seconds", "runs",
               "cut by a limit"]),
        Table("optimum_rows.csv", "Every (instance, method) row.", ()),
    ])


class OptimumStudy(Study):
    """Greedy against the optimum (the module docstring): the report's first section."""

    key = "optimum"
    title = "Greedy against the optimum"
    presets = {"quick": QUICK, "full": FULL}
    figures = FIGURES
    tables = TABLES

    def plan(self, preset: Mapping[str, Any]) -> StudyPlan:
        pl = plan(preset)
        return StudyPlan(self.key, pl.preset, pl.all_jobs, context=pl)

    def analyse(self, plan_: StudyPlan, outcomes: Mapping[str, Any]) -> dict[str, Any]:
        return {"plan": plan_.context, "rows": analyse(plan_.context, outcomes)}

    def claims(self, data: Mapping[str, Any]) -> list[Claim]:
        return claims(data["rows"])

    def write(self, data: Mapping[str, Any], out: Any, *, formats: Sequence[str] = ("png", "svg"),
              dpi: float | None = None) -> Section:
        return write_rows(data["plan"], data["rows"], out, formats=formats, dpi=dpi)


#: The section.
STUDY = OptimumStudy()
