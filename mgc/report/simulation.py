"""Simulation: Section VI -- the report's Simulation section (a :class:`Study`).

The trials and their statistics are :mod:`mgc.sim.study`: every trial of every sweep
(:func:`mgc.sim.study.study_sweeps`) is a study job of the report's one batch
(:func:`mgc.sim.sweep.trial_jobs`), and so is each speed of Fig. 5's step-by-step trial and
target spread (:func:`mgc.sim.study.fig5_task`). A claim holds when the paired 95% interval it
rests on is on the claimed side of 0 (:func:`verdict`). The verdicts:

* the paper's (Section VI, Figs. 4 and 5): more robots track more (targets and quality),
  faster targets fewer, and the tracked count falls as the targets spread over a trial;
* beyond the paper: the exact planner in the loop tracks more than greedy; greedy tracks more
  than the baselines (planners that are not solve methods); what drives the exact planner's
  gain (:func:`explain_claims`): not better per-round solving -- each round of the greedy and
  the ilp trials is solved by both (:func:`share_task`, ilp's proven status kept) and greedy's
  per-round share of the optimum is set against ilp's relative gain in tracked targets -- but
  spreading the robots (views per in-view target, nearest-teammate distance and targets
  re-acquired, :mod:`mgc.sim.metrics`, shown beside the tracked count); robots free to change altitude fly
  higher when the weight counts targets than under the paper's inverse distance; the paper's
  claims on other target models and estimators;
* checks of the model: higher robots see more targets and each one worse (a footprint radius
  proportional to the altitude and a quality below ``1/z``: the simulator shows what its model
  implies).

A claim about the count over a trial needs the paper's trial length (:data:`PAPER_ROUNDS`):
with shorter trials it is not decided (the quick preset runs Fig. 5's trials at 50 rounds).
Undecided claims say why, e.g. "not decided by the quick preset: 3 trials a point ...".
"""

from __future__ import annotations

import json
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mgc.errors import InvalidArgumentError
from mgc.files import write_text_atomic
from mgc.plotting import axis_labels, check_path, color, figure, legend, marker
from mgc.report.document import (CHECK, FINDING, KIND_NAMES, PAPER, Claim, Figure, Output,
                                 Section, Table)
from mgc.report.study import Study, StudyPlan, records
from mgc.sim import study as S
from mgc.sim.config import SimulationConfig
from mgc.sim.planners import Plan, SolverPlanner
from mgc.sim.simulation import Simulation
from mgc.sim.sweep import mean_ci, simulator_version, trial_jobs
from mgc.solvers import method_info, methods
from mgc.studies import Store, run_jobs
from mgc.studies.jobs import Job
from mgc.studies.store import write_table

__all__ = ["QUICK", "FULL", "PAPER_ROUNDS", "FIGURES", "TABLES", "EXPLAIN", "SimulationStudy",
           "STUDY", "claims", "verdict", "significant", "plot_fig4", "plot_fig5", "plot_planners",
           "plot_altitude", "markdown", "write_simulation_section", "study_document",
           "OptimumShadow", "share_task", "explain_from_rows", "explain_claims",
           "explain_text", "write_study_json"]

#: Presets: :data:`mgc.sim.study.QUICK` and ``FULL``.
QUICK = S.QUICK
FULL = S.FULL

#: "A trial consisted of 50 rounds" (Section VI).
PAPER_ROUNDS = 50

FIGURES = ("sim_fig4", "sim_fig5", "sim_planners", "sim_altitude")
TABLES = ("sim_trials.csv", "sim_study.json")


# ---------------------------------------------------------------------------- verdicts
def significant(d: Mapping[str, float]) -> int:
    """+1 when the CI is above 0, -1 below, 0 when it contains 0."""
    return 1 if d["low"] > 0 else (-1 if d["high"] < 0 else 0)


def verdict(signs: Sequence[int], *, also: bool = True, against: Sequence[int] = ()
            ) -> bool | None:
    """A claim's verdict from the significance (+1 for the claim, -1 against, 0 open) of
    each comparison it rests on (``signs``) and of comparisons that can only refute it
    (``against``): True when every one of ``signs`` is significant for it (and ``also``),
    False when any comparison is significant against it, None (undecided) otherwise: too
    few trials for the intervals to settle are not evidence against a claim."""
    signs = list(signs)
    if any(x < 0 for x in signs) or any(x < 0 for x in against):
        return False
    return True if also and all(x > 0 for x in signs) else None


def _undecided(trials: int) -> str:
    """Why a claim whose intervals contain 0 is not decided."""
    if trials < FULL["trials"]:
        return (f"not decided by the quick preset: {trials} trials a point leave a 95% "
                f"interval containing 0 (the full preset runs {FULL['trials']})")
    return f"{trials} trials a point leave a 95% interval containing 0"


def _short(rounds: int) -> str:
    return (f"not decided by the quick preset: trials of {rounds} rounds ({2 * rounds} s) are "
            f"too short for the targets to spread (the paper's trials are {PAPER_ROUNDS} "
            "rounds)")


def _claim(text: str, held: bool | None, evidence: str, kind: str, trials: int) -> Claim:
    return Claim(text, held, evidence, kind, why=_undecided(trials) if held is None else "")


def claims(f4: dict, f5: dict, pl: dict | None = None, alt: dict | None = None,
           rob: dict | None = None, explain: dict | None = None) -> list[Claim]:
    """Each claim (module docstring), whether it held, and the numbers behind the verdict:
    ``held`` is True (every paired 95% interval it rests on is on the claimed side of 0),
    False (one is on the other side, or a mean goes the wrong way where no interval is
    taken) or None (not decided, and why)."""
    rows, ks, vs = f4["rows"], f4["robots"], f4["speeds"]
    n = f4["trials"]
    out = []

    def trials_at(k, v):
        return S.select(rows, robots=k, max_target_speed=v)

    for metric, label in (("mean_tracked", "tracked"), ("mean_quality", "quality")):
        steps = [S.paired(trials_at(k2, v), trials_at(k1, v), metric)
                 for v in vs for k1, k2 in zip(ks[:-1], ks[1:])]
        ends = {v: S.paired(trials_at(max(ks), v), trials_at(min(ks), v), metric) for v in vs}
        positive = sum(d["mean"] > 0 for d in steps)
        sig = sum(significant(d) > 0 for d in steps)
        held = verdict([significant(d) for d in ends.values()], also=positive == len(steps),
                       against=[significant(d) for d in steps])
        out.append(_claim(
            f"more robots track more ({label}, Fig. 4({'a' if label == 'tracked' else 'b'}))",
            held, f"{positive}/{len(steps)} added-robot steps raise the mean {label} "
                  f"({sig} significant at 95%); {max(ks)} vs {min(ks)} robots: " + ", ".join(
                      f"v={v:g}: +{d['mean']:.3g} [{d['low']:.3g}, {d['high']:.3g}]"
                      for v, d in ends.items()), PAPER, n))
    if len(vs) > 1:
        steps = [S.paired(trials_at(k, v1), trials_at(k, v2), "mean_tracked")
                 for k in ks for v1, v2 in zip(vs[:-1], vs[1:])]
        ends = {k: S.paired(trials_at(k, min(vs)), trials_at(k, max(vs)), "mean_tracked")
                for k in ks}
        positive = sum(d["mean"] > 0 for d in steps)
        sig_ends = sum(significant(d) > 0 for d in ends.values())
        out.append(_claim(
            "faster targets: fewer tracked (Fig. 4(a))",
            verdict([significant(d) for d in ends.values()], also=positive == len(steps),
                    against=[significant(d) for d in steps]),
            f"{positive}/{len(steps)} speed increases lower the mean tracked; v={min(vs):g} "
            f"minus v={max(vs):g} m/s significant for {sig_ends}/{len(ends)} team sizes: "
            + ", ".join(f"k={k}: {d['mean']:+.3g} [{d['low']:.3g}, {d['high']:.3g}]"
                        for k, d in ends.items()), PAPER, n))
    drops = {v: s["first_vs_last"] for v, s in f5["speeds"].items()}
    spread_up = all(s["spread_first_last"][1] > s["spread_first_last"][0]
                    for s in f5["speeds"].values())
    f5_rounds = f5.get("rounds") or f4["base"]["rounds"]
    text = f"the tracked count falls as the targets spread (Fig. 5, {f5['robots']} robots)"
    evidence = (f"{f5.get('trials') or n} trials of {f5_rounds} rounds; first minus last round "
                "tracked: " + ", ".join(
                    f"v={v:g}: {d['mean']:+.3g} [{d['low']:.3g}, {d['high']:.3g}] (spread "
                    f"{f5['speeds'][v]['spread_first_last'][0]:.2f} -> "
                    f"{f5['speeds'][v]['spread_first_last'][1]:.2f} m)" for v, d in drops.items()))
    if f5_rounds < PAPER_ROUNDS:
        out.append(Claim(text, None, evidence, PAPER, why=_short(f5_rounds)))
    else:
        out.append(_claim(text, verdict([significant(d) for d in drops.values()],
                                        also=spread_up), evidence, PAPER,
                          f5.get("trials") or n))
    if pl is not None:
        own = set(methods())
        for p in pl["points"]:
            if p["planner"] in own and method_info(p["planner"]).kind == "exact" and \
                    p["tracked_minus_greedy"] is not None:
                d, g = p["tracked_minus_greedy"], next(
                    q for q in pl["points"] if q["robots"] == p["robots"] and q["planner"] == "greedy")
                out.append(_claim(
                    f"the exact planner ({p['planner']}) tracks more than greedy "
                    f"({p['robots']} robots)", verdict([significant(d)]),
                    f"{p['planner']} minus greedy tracked {d['mean']:+.3g} "
                    f"[{d['low']:.3g}, {d['high']:.3g}]; planner "
                    f"{p['planner_ms_per_round']['mean']:.3g} vs "
                    f"{g['planner_ms_per_round']['mean']:.3g} ms per round", FINDING,
                    pl["trials"]))
        for p in pl["points"]:
            if p["planner"] not in own:  # a baseline of the simulator, not a solve method
                d = p["tracked_minus_greedy"]
                out.append(_claim(
                    f"greedy tracks more than the {p['planner']} baseline ({p['robots']} "
                    "robots)", verdict([-significant(d)]),
                    f"greedy minus {p['planner']}: {-d['mean']:+.3g} "
                    f"[{-d['high']:.3g}, {-d['low']:.3g}]", FINDING, pl["trials"]))
        out += explain_claims(explain)
    if alt is not None:
        fx = alt["fixed"]
        tr = [f["tracked"]["mean"] for f in fx]
        qp = [f["quality_per_tracked"]["mean"] for f in fx]
        out.append(Claim(
            "higher: more targets in view (the footprint radius grows with the altitude)",
            all(b > a for a, b in zip(tr[:-1], tr[1:])),
            ", ".join(f"{f['altitude']:g} m: {f['tracked']['mean']:.2f}" for f in fx), CHECK))
        out.append(Claim(
            "higher: each target seen worse (the quality is at most 1/z)",
            all(b < a for a, b in zip(qp[:-1], qp[1:])),
            ", ".join(f"{f['altitude']:g} m: {f['quality_per_tracked']['mean']:.3f} 1/m"
                      for f in fx), CHECK))
        if alt.get("free_higher") is not None:
            d = alt["free_higher"]
            free = {f["quality"]: f for f in alt["free"]}
            out.append(_claim(
                "free to change altitude, robots fly higher when the weight counts targets "
                "(binary footprint) than under the paper's inverse distance: the planner makes "
                "the trade-off", verdict([significant(d)]),
                ", ".join(f"{q}: {f['mean_altitude']['mean']:.2f} m, "
                          f"{f['tracked']['mean']:.1f} tracked" for q, f in free.items())
                + f"; difference {d['mean']:+.3g} [{d['low']:.3g}, {d['high']:.3g}] m",
                FINDING, alt["trials"]))
    if rob is not None:
        rounds = rob.get("rounds") or f4["base"]["rounds"]
        for var in rob["variants"]:
            name = ", ".join(f"{k}={v}" for k, v in var["variant"].items())
            for what, key, fmt in (("more robots track more", "more_robots", "v={:g}"),
                                   ("faster targets, fewer tracked", "slower_targets", "k={}"),
                                   ("the tracked count falls over the trial", "first_minus_last",
                                    "v={:g}")):
                ds = var[key]
                evidence = ", ".join(f"{fmt.format(x)}: {d['mean']:+.3g} [{d['low']:.3g}, "
                                     f"{d['high']:.3g}]" for x, d in ds.items())
                text = f"the paper's claim on other models ({name}): {what}"
                if key == "first_minus_last" and rounds < PAPER_ROUNDS:
                    out.append(Claim(text, None, evidence, FINDING, why=_short(rounds)))
                else:
                    out.append(_claim(text, verdict([significant(d) for d in ds.values()]),
                                      evidence, FINDING, n))
    return out


# ---------------------------------------------------------------------------- what drives tracking
#: The trial summary's metrics that explain tracking (:mod:`mgc.sim.metrics`), with labels.
EXPLAIN = (("mean_views_per_target", "views per in-view target"),
           ("mean_nearest_robot_distance", "nearest-teammate distance (m)"),
           ("reacquired", "targets re-acquired per trial"))

#: The two planners whose rounds are solved both ways (:func:`share_task`).
SHARE_PLANNERS = ("greedy", "ilp")


class OptimumShadow(SolverPlanner):
    """Flies ``method`` (``"greedy"`` or ``"ilp"``) and solves every round's instance with the
    other one too, so each round is solved by both on the same instance: the plan is
    ``method``'s, and its ``stats`` hold ``greedy`` (greedy's objective), ``optimum`` (ilp's
    objective), ``optimum_status`` and ``optimum_bound`` (ilp's proven status and bound)."""

    def __init__(self, method: str) -> None:
        if method not in SHARE_PLANNERS:
            raise InvalidArgumentError("planner", method, "must be greedy or ilp")
        super().__init__(method)
        self.other = SolverPlanner(SHARE_PLANNERS[1 - SHARE_PLANNERS.index(method)])

    def prepare(self) -> None:
        super().prepare()
        self.other.prepare()

    def plan(self, instance, cands, rng):
        flown = super().plan(instance, cands, rng)
        other = self.other.plan(instance, cands, rng)
        g, o = (flown, other) if self.name == "greedy" else (other, flown)
        return Plan(flown.assignment, flown.objective, flown.bound, flown.status,
                    flown.seconds, flown.message,
                    {"greedy": g.objective, "optimum": o.objective,
                     "optimum_status": o.status, "optimum_bound": o.bound})


def share_task(params: Mapping[str, Any]) -> dict[str, Any]:
    """The study task of one trial's round instances solved by greedy and ilp: ``params`` is
    the trial's configuration (its planner greedy or ilp, the one flown,
    :class:`OptimumShadow`). Returns the trial's ``mean_tracked`` and, per round, greedy's and
    ilp's objectives and ilp's status."""
    cfg = SimulationConfig.from_dict(params)
    res = Simulation(cfg, planner=OptimumShadow(cfg.planner)).run()
    stats = [r["planner_stats"] for r in res.rounds]
    return {"mean_tracked": float(res.summary["mean_tracked"]),
            "greedy": [float(s["greedy"]) for s in stats],
            "optimum": [float(s["optimum"]) for s in stats],
            "optimum_status": [str(s["optimum_status"]) for s in stats]}


def _share_jobs(planner_jobs: Sequence[Job]) -> list[Job]:
    """One :func:`share_task` job per greedy and ilp trial of the planners' sweep (the same
    configuration, so the same trial)."""
    return [Job("mgc.report.simulation:share_task", j.input, version=simulator_version(),
                labels={**j.labels, "file": "round instances solved by greedy and ilp"})
            for j in planner_jobs if j.labels.get("planner") in SHARE_PLANNERS]


def _round_shares(rec: Mapping[str, Any]) -> list[float]:
    """Greedy's share of the optimum on each round ilp proved optimal (1 when both are 0)."""
    return [g / o if o > 0 else 1.0 for g, o, st in
            zip(rec["greedy"], rec["optimum"], rec["optimum_status"]) if st == "optimal"]


def explain_from_rows(pl: Mapping[str, Any], shares: Sequence[Mapping[str, Any]]
                      ) -> dict[str, Any] | None:
    """What drives tracking in the planners' sweep ``pl`` (:func:`mgc.sim.study.planners_from_rows`):
    per team size and planner, the metrics of :data:`EXPLAIN` with their paired differences to
    greedy; and from the :func:`share_task` records ``shares`` (each with its job's labels:
    ``robots``, ``planner``, ``seed``), greedy's per-round share of the optimum on the round
    instances of the greedy and of the ilp trials, and ilp's relative gain over greedy (tracked,
    and the planned objective of its own rounds), per seed. None without both greedy and
    ilp."""
    if not set(SHARE_PLANNERS) <= set(pl["methods"]):
        return None
    rows = pl["rows"]
    points, share_rows, gains = [], [], []
    for k in pl["robots"]:
        ref = S.select(rows, robots=k, planner="greedy")
        for m in pl["methods"]:
            sel = S.select(rows, robots=k, planner=m)
            point: dict[str, Any] = {"robots": k, "planner": m}
            for key, _ in EXPLAIN:
                if any(r.get(key) is None for r in sel):  # one robot: no teammate
                    point[key] = point[f"{key}_minus_greedy"] = None
                    continue
                point[key] = S.summary(sel, key)
                point[f"{key}_minus_greedy"] = S.paired(sel, ref, key)
            points.append(point)
        for m in SHARE_PLANNERS:
            recs = sorted((r for r in shares if r["robots"] == k and r["planner"] == m),
                          key=lambda r: r["seed"])
            flown = {r["seed"]: float(r["mean_tracked"]) for r in S.select(rows, robots=k,
                                                                            planner=m)}
            per_round = [_round_shares(r) for r in recs]
            every = np.array([x for xs in per_round for x in xs])
            share_rows.append({
                "robots": k, "flown": m, "trials": len(recs),
                "rounds": sum(len(r["greedy"]) for r in recs), "proven": int(every.size),
                "share": S.summary([{"x": float(np.mean(xs))} for xs in per_round if xs], "x"),
                "lowest": float(every.min()) if every.size else None,
                "within_1pct": float((every >= 0.99).mean()) if every.size else None,
                "per_seed": {r["seed"]: float(np.mean(xs)) for r, xs in zip(recs, per_round)
                             if xs},
                "same_trials": all(flown.get(r["seed"]) == float(r["mean_tracked"])
                                   for r in recs) and len(recs) == len(flown)})
        g = {r["seed"]: r for r in S.select(rows, robots=k, planner="greedy")}
        o = {r["seed"]: r for r in S.select(rows, robots=k, planner="ilp")}
        seeds = sorted(set(g) & set(o))
        rel = {}
        for key in ("mean_tracked", "mean_planned_objective"):
            vals = [float(o[s][key]) / float(g[s][key]) - 1 for s in seeds if float(g[s][key]) > 0]
            m_, lo, hi = mean_ci(vals)
            rel[key] = {"mean": m_, "low": lo, "high": hi, "n": len(vals)}
        greedy_share = next(r for r in share_rows if r["robots"] == k and r["flown"] == "greedy")
        short = [1 - x for x in greedy_share["per_seed"].values()]
        m_, lo, hi = mean_ci(short)
        gains.append({"robots": k, "tracked_relative": rel["mean_tracked"],
                      "planned_relative": rel["mean_planned_objective"],
                      "shortfall": {"mean": m_, "low": lo, "high": hi, "n": len(short)}})
    return {"robots": list(pl["robots"]), "methods": list(pl["methods"]), "trials": pl["trials"],
            "points": points, "shares": share_rows, "gains": gains}


def _pct(d: Mapping[str, float], digits: int = 1) -> str:
    return (f"{100 * d['mean']:.{digits}f}% [{100 * d['low']:.{digits}f}, "
            f"{100 * d['high']:.{digits}f}]")


def explain_claims(ex: Mapping[str, Any] | None) -> list[Claim]:
    """The verdicts on what drives ilp's gain over greedy, per team size: that it is not better
    per-round solving (ilp's relative tracked gain against greedy's per-round shortfall from the
    optimum on the same instances), that ilp spreads the robots, that it re-acquires more lost
    targets, and the check that the share's trials are the planners' trials."""
    if ex is None:
        return []
    out = []
    n = ex["trials"]
    for gain in ex["gains"]:
        k = gain["robots"]
        sh = {r["flown"]: r for r in ex["shares"] if r["robots"] == k}
        tr, short = gain["tracked_relative"], gain["shortfall"]
        held = (True if tr["low"] > short["high"] else False if tr["high"] < short["low"]
                else None)
        proven = ", ".join(f"on the {m} trials' {r['rounds']} rounds (ilp proved "
                           f"{r['proven']} optimal): {_pct(r['share'])}, lowest "
                           + (f"{100 * r['lowest']:.1f}%" if r["lowest"] is not None else "-")
                           for m, r in sh.items())
        out.append(_claim(
            f"ilp's extra tracked targets are not better per-round solving ({k} robots): ilp "
            "tracks more than greedy by a larger share than greedy falls short of the optimum "
            "on the same round instances",
            held, f"ilp / greedy - 1, tracked: {_pct(tr)}; planned objective of their own "
                  f"rounds: {_pct(gain['planned_relative'])}; greedy's share of the optimum per "
                  f"round, {proven}; greedy's shortfall on its own rounds: {_pct(short, 2)}",
            FINDING, n))
        pts = {p["planner"]: p for p in ex["points"] if p["robots"] == k}
        ilp = pts["ilp"]
        views = ilp["mean_views_per_target_minus_greedy"]
        near = ilp["mean_nearest_robot_distance_minus_greedy"]
        if views is not None and near is not None:
            out.append(_claim(
                f"ilp spreads the robots ({k} robots): fewer views per in-view target (less "
                "footprint overlap) and a larger nearest-teammate distance than greedy",
                verdict([-significant(views), significant(near)]),
                f"views per in-view target {pts['greedy']['mean_views_per_target']['mean']:.3g}"
                f" (greedy) vs {ilp['mean_views_per_target']['mean']:.3g} (ilp), difference "
                f"{_ci(views, '+.3g')}; nearest teammate "
                f"{pts['greedy']['mean_nearest_robot_distance']['mean']:.3g} vs "
                f"{ilp['mean_nearest_robot_distance']['mean']:.3g} m, difference "
                f"{_ci(near, '+.3g')}", FINDING, n))
        reacq = ilp["reacquired_minus_greedy"]
        out.append(_claim(
            f"ilp re-acquires more lost targets than greedy ({k} robots)",
            verdict([significant(reacq)]),
            f"{pts['greedy']['reacquired']['mean']:.3g} (greedy) vs "
            f"{ilp['reacquired']['mean']:.3g} (ilp) a trial, difference {_ci(reacq, '+.3g')}",
            FINDING, n))
        same = all(r["same_trials"] for r in sh.values())
        out.append(Claim(
            f"the round instances solved both ways are the planners' own trials ({k} robots)",
            same, "the share's trials track exactly what the planners' table's greedy and ilp "
                  "trials track, seed by seed" if same else "a share trial differs from the "
                  "planners' trial of its seed", CHECK))
    return out


def explain_text(ex: Mapping[str, Any], cl: Sequence[Claim]) -> str:
    """The section's sentence on what drives the exact planner's gain, from this run's numbers
    (the largest team) and the verdicts ``cl``: it credits the gain to spreading only when
    this run's claims say so, and never to better per-round solving."""
    k = max(ex["robots"])
    gain = next(g for g in ex["gains"] if g["robots"] == k)
    sh = next(r for r in ex["shares"] if r["robots"] == k and r["flown"] == "greedy")
    pts = {p["planner"]: p for p in ex["points"] if p["robots"] == k}
    solving = next((c.held for c in cl if c.text.startswith("ilp's extra tracked targets")
                    and f"({k} robots)" in c.text), None)
    spread = next((c.held for c in cl if c.text.startswith("ilp spreads the robots")
                   and f"({k} robots)" in c.text), None)
    parts = [f"What drives the exact planner's gain ({k} robots, the planners' table): ilp "
             f"tracks {_pct(gain['tracked_relative'])} more targets than greedy; on the "
             f"same round instances (every round of the greedy trials solved by ilp too, "
             f"{sh['proven']} of {sh['rounds']} proven optimal) greedy reaches "
             + (_pct(sh["share"], 2) if sh["share"]["n"] else "-") + " of the optimum."]
    g, o = pts["greedy"], pts["ilp"]
    if g.get("mean_views_per_target") and g.get("mean_nearest_robot_distance"):
        parts.append(f"Views per in-view target (footprint overlap): ilp "
                     f"{o['mean_views_per_target']['mean']:.2f}, greedy "
                     f"{g['mean_views_per_target']['mean']:.2f}; nearest teammate: ilp "
                     f"{o['mean_nearest_robot_distance']['mean']:.2f} m, greedy "
                     f"{g['mean_nearest_robot_distance']['mean']:.2f} m.")
    if solving and spread:
        parts.append("So the gain comes from spreading the robots, not from better per-round "
                     "solving.")
    else:
        parts.append("This run does not decide where the gain comes from (the claims say "
                     "why); it is not credited to better per-round solving.")
    return " ".join(parts)


# ---------------------------------------------------------------------------- figures
def plot_fig4(f4: dict, path: Path, *, dpi: float | None = None) -> Path:
    pts = f4["points"]
    caption = (f"Mean over {f4['trials']} trials per point (95% CI bars) of {f4['base']['rounds']}"
               f" rounds of 2 s, greedy, {f4['base']['targets']} targets, 20 m world, 3.5 m "
               "altitude. (b) is the total quality Q(t) = sum_i max_j 1/d_ij over the targets, "
               "averaged over the sensing steps (the paper plots an average quality; this is "
               "the sum).")
    with figure(path, width="page", ncols=2, aspect=0.75, dpi=dpi, caption=caption,
                title="Fig. 4 reproduced: targets tracked and quality vs team size") as (fig, (a, b)):
        for i, v in enumerate(f4["speeds"]):
            sel = [p for p in pts if p["max_target_speed"] == v]
            ks = [p["robots"] for p in sel]
            for ax, key in ((a, "tracked"), (b, "quality")):
                m = np.array([p[key]["mean"] for p in sel])
                err = np.array([[p[key]["mean"] - p[key]["low"], p[key]["high"] - p[key]["mean"]]
                                for p in sel]).T
                ax.errorbar(np.array(ks) + (i - 1.5) * 0.06, m, yerr=err, color=color(i),
                            marker=marker(i), label=f"max speed {v:g} m/s")
        axis_labels(a, "robots (count)", f"targets tracked (of {f4['base']['targets']})")
        axis_labels(b, "robots (count)", "total quality Q, time-averaged (1/m)")
        a.set_title("(a) targets tracked")
        b.set_title("(b) total quality Q(t)")
        legend(a, loc="upper left")
    return path


def plot_fig5(f5: dict, path: Path, *, dpi: float | None = None) -> Path:
    caption = (f"{f5['robots']} robots, greedy. (a) one trial (seed {f5['seed']}), every sensing "
               "step; (b) per-round mean over the trials with 95% CI; (c) RMS distance of the "
               "targets from the world's centre (mean over the trials).")
    with figure(path, width="page", ncols=3, aspect=0.9, dpi=dpi, caption=caption,
                title="Fig. 5 reproduced: tracked over time as the targets spread") as (fig, (a, b, c)):
        for i, (v, s) in enumerate(f5["speeds"].items()):
            a.plot(s["one_trial_t"], s["one_trial_tracked"], color=color(i), lw=0.7,
                   label=f"{v:g} m/s")
            t = 2.0 * np.arange(len(s["round_mean"])) + 1.0
            b.plot(t, s["round_mean"], color=color(i), label=f"{v:g} m/s")
            b.fill_between(t, s["round_low"], s["round_high"], color=color(i), alpha=0.2, lw=0)
            c.plot(s["spread_t"], s["spread_mean"], color=color(i), label=f"{v:g} m/s")
        axis_labels(a, "time (s)", "targets tracked (count)")
        axis_labels(b, "time (s)", "targets tracked (count)")
        axis_labels(c, "time (s)", "target spread (m)")
        a.set_title("(a) one trial")
        b.set_title("(b) mean of trials")
        c.set_title("(c) targets' spread")
        legend(c, loc="lower right", title="max speed")
    return path


def plot_planners(pl: dict, path: Path, *, dpi: float | None = None) -> Path:
    caption = (f"{pl['trials']} trials per bar (95% CI), max target speed "
               f"{pl['base']['max_target_speed']:g} m/s; planner time is per round, after "
               "warm-up: the geometric mean over the trials and the t interval of log time "
               "(positive by construction).")
    methods = pl["methods"]
    with figure(path, width="page", ncols=2, aspect=0.7, dpi=dpi, caption=caption,
                title="Planners in the loop") as (fig, (a, b)):
        width = 0.8 / len(methods)
        for i, m in enumerate(methods):
            for ax, key in ((a, "tracked"), (b, "planner_ms_per_round")):
                sel = [p for p in pl["points"] if p["planner"] == m]
                x = np.arange(len(sel)) + (i - (len(methods) - 1) / 2) * width
                centre = "geometric_mean" if key == "planner_ms_per_round" else "mean"
                y = np.array([p[key][centre] for p in sel])
                err = np.array([[p[key][centre] - p[key]["low"], p[key]["high"] - p[key][centre]]
                                for p in sel]).T
                ax.bar(x, y, width, yerr=err, color=color(i), label=m)
        for ax in (a, b):
            ax.set_xticks(range(len(pl["robots"])), [f"{k} robots" for k in pl["robots"]])
        axis_labels(a, None, "targets tracked (count)")
        axis_labels(b, None, "planner time per round (ms)")
        b.set_yscale("log")
        a.set_title("targets tracked")
        b.set_title("planner cost")
        legend(a, outside=True)
    return path


def plot_altitude(alt: dict, path: Path, *, dpi: float | None = None) -> Path:
    fx = alt["fixed"]
    z = [f["altitude"] for f in fx]
    caption = (f"{alt['base']['robots']} robots, greedy, {alt['trials']} trials per altitude "
               "(95% CI bars), fixed altitude; quality per tracked target is the mean of "
               "1/distance over the target-steps in view.")
    with figure(path, width="column", aspect=0.8, dpi=dpi, caption=caption,
                title="Altitude: more targets, each seen worse") as (fig, ax):
        for key, axis, i in (("tracked", ax, 0),):
            m = [f[key]["mean"] for f in fx]
            e = [[f[key]["mean"] - f[key]["low"] for f in fx], [f[key]["high"] - f[key]["mean"] for f in fx]]
            axis.errorbar(z, m, yerr=e, color=color(i), marker="o")
        axis_labels(ax, "altitude (m)", "targets tracked (count)")
        ax.yaxis.label.set_color(color(0))
        bx = ax.twinx()
        m = [f["quality_per_tracked"]["mean"] for f in fx]
        e = [[f["quality_per_tracked"]["mean"] - f["quality_per_tracked"]["low"] for f in fx],
             [f["quality_per_tracked"]["high"] - f["quality_per_tracked"]["mean"] for f in fx]]
        bx.errorbar(z, m, yerr=e, color=color(1), marker="s", ls="--")
        bx.set_ylabel("quality per tracked target (1/m)", color=color(1))
        bx.grid(False)
    return path


# ---------------------------------------------------------------------------- tables
def _ci(d: dict, fmt: str = ".2f") -> str:
    """``centre [low, high]``: the geometric mean for a summary of a positive quantity
    (:func:`mgc.sim.study.positive_summary`), else the mean."""
    centre = d.get("geometric_mean", d["mean"])
    return f"{centre:{fmt}} [{d['low']:{fmt}}, {d['high']:{fmt}}]"


def _planner_tables(pl: Mapping[str, Any], explain: Mapping[str, Any] | None) -> list[str]:
    """The planners' table, with the metrics that explain tracking beside the tracked count,
    and greedy's per-round share of the optimum on the same round instances."""
    ex = {(p["robots"], p["planner"]): p for p in (explain or {}).get("points", [])}
    lines = ["", f"## Planners in the loop (max speed {pl['base']['max_target_speed']:g} m/s)", "",
             "| robots | planner | tracked | minus greedy (paired) | "
             + " | ".join(label for _, label in EXPLAIN) + " | quality Q | planned objective | "
             "planner ms / round (geometric mean) |", "|---" * (7 + len(EXPLAIN)) + "|"]
    for p in pl["points"]:
        d = p["tracked_minus_greedy"]
        e = ex.get((p["robots"], p["planner"]), {})
        cells = [_ci(e[key], ".3g") if e.get(key) else "-" for key, _ in EXPLAIN]
        lines.append(f"| {p['robots']} | {p['planner']} | {_ci(p['tracked'])} | "
                     f"{_ci(d, '+.2f') if d else '-'} | " + " | ".join(cells) + " | "
                     f"{_ci(p['quality'], '.3f')} | {p['planned_objective']['mean']:.3f} | "
                     f"{_ci(p['planner_ms_per_round'], '.3g')} |")
    if explain is None:
        return lines
    lines += ["", "Greedy's share of the optimum on the same round instances (each round of "
              "the greedy and of the ilp trials solved by both; ilp's proven status): the mean "
              "over the trials of each trial's mean share, with its 95% interval.", "",
              "| robots | trials flown by | rounds | proven optimal | greedy / OPT per round | "
              "lowest | rounds within 1% |", "|---|---|---|---|---|---|---|"]
    for r in explain["shares"]:
        low = f"{100 * r['lowest']:.1f}%" if r["lowest"] is not None else "-"
        within = f"{100 * r['within_1pct']:.0f}%" if r["within_1pct"] is not None else "-"
        share = _pct(r["share"], 2) if r["share"]["n"] else "-"
        lines.append(f"| {r['robots']} | {r['flown']} | {r['rounds']} | {r['proven']} | "
                     f"{share} | {low} | {within} |")
    return lines


def markdown(f4, f5, pl, alt, rob, cl, seconds: float, command: str,
             explain: dict | None = None) -> str:
    """``sim_study.md``: the claims (:class:`~mgc.report.document.Claim` s) and the tables
    of every study (``explain``: :func:`explain_from_rows`, the planners' metrics that explain
    tracking and greedy's per-round share of the optimum)."""
    lines = ["# Section VI reproduced: the simulator with a planner in the loop", "",
             f"Generated by `{command}` in {seconds:.0f} s. Every point is the mean over "
             f"{f4['trials']} trials with a 95% Student-t confidence interval; trial t of "
             "every point uses seed t (the same target paths everywhere), and differences are "
             "paired over the seeds. Defaults: 20 x 20 m world, 50 targets starting in the "
             "central 10 x 10 m square with the paper's motion model (speed U[0, v], heading "
             "U[0, 2pi), held Normal(10 s, 1 s)), robots at 3.5 m with a 60 degree disc "
             "footprint (radius 2.02 m), stay + 8 headings at 0.5 m/s, rounds of 2 s, sensing "
             "at 10 Hz, moving average of window 5, tracks lost after 2 s unseen, quality the "
             "inverse of the minimum distance along the trajectory.", "",
             "## The claims", "", "| claim | of | held? | evidence |", "|---|---|---|---|"]
    for c in cl:
        verdict = {True: "**yes**", False: "**no**", None: "undecided"}[c.held]
        if c.kind == CHECK:
            verdict = {True: "passed", False: "**FAILED**", None: "not run"}[c.held]
        lines.append(f"| {c.text} | {KIND_NAMES[c.kind]} | {verdict} | {c.evidence_text} |")
    lines += ["", "## Fig. 4(a): targets tracked (of 50), greedy", "",
              "| robots | " + " | ".join(f"v = {v:g} m/s" for v in f4["speeds"]) + " |",
              "|---" * (1 + len(f4["speeds"])) + "|"]
    for k in f4["robots"]:
        cells = [_ci(p["tracked"]) for v in f4["speeds"] for p in f4["points"]
                 if p["robots"] == k and p["max_target_speed"] == v]
        lines.append(f"| {k} | " + " | ".join(cells) + " |")
    lines += ["", "## Fig. 4(b): quality Q (1/m; per tracked target in parentheses)", "",
              "| robots | " + " | ".join(f"v = {v:g} m/s" for v in f4["speeds"]) + " |",
              "|---" * (1 + len(f4["speeds"])) + "|"]
    for k in f4["robots"]:
        cells = [f"{_ci(p['quality'])} ({p['quality_per_tracked']['mean']:.3f})"
                 for v in f4["speeds"] for p in f4["points"]
                 if p["robots"] == k and p["max_target_speed"] == v]
        lines.append(f"| {k} | " + " | ".join(cells) + " |")
    own = f" ({f5['trials']} trials of {f5['rounds']} rounds)" if f5.get("rows") else ""
    lines += ["", f"## Fig. 5: {f5['robots']} robots over time{own}", "",
              "| max speed | first round tracked | last round tracked | first - last | "
              "target spread first -> last round (m) | corr(tracked, spread) per trial |",
              "|---|---|---|---|---|---|"]
    for v, s in f5["speeds"].items():
        corr = s["corr_tracked_spread"]
        lines.append(f"| {v:g} | {s['round_mean'][0]:.2f} | {s['round_mean'][-1]:.2f} | "
                     f"{_ci(s['first_vs_last'])} | {s['spread_first_last'][0]:.2f} -> "
                     f"{s['spread_first_last'][1]:.2f} | "
                     + (f"{_ci(corr)} |" if corr else "- |"))
    if pl is not None:
        lines += _planner_tables(pl, explain)
    if alt is not None:
        lines += ["", f"## Altitude ({alt['base']['robots']} robots, greedy)", "",
                  "| altitude (m) | footprint radius (m) | tracked | quality Q (1/m) | "
                  "quality per tracked target (1/m) |", "|---|---|---|---|---|"]
        for f in alt["fixed"]:
            lines.append(f"| {f['altitude']:g} | {f['footprint_radius']:.2f} | {_ci(f['tracked'])} "
                         f"| {_ci(f['quality'], '.3f')} | {_ci(f['quality_per_tracked'], '.4f')} |")
        lines += ["", "Free to climb or descend (0.5 m/s, 1-9 m, start 3.5 m; 27 candidates):", "",
                  "| quality kind | tracked | quality per tracked (1/m) | mean altitude (m) |",
                  "|---|---|---|---|"]
        for f in alt["free"]:
            lines.append(f"| {f['quality']} | {_ci(f['tracked'])} | "
                         f"{_ci(f['quality_per_tracked'], '.4f')} | {_ci(f['mean_altitude'])} |")
    if rob is not None and rob["variants"]:
        lines += ["", "## Robustness: other target models and the Kalman filter (mean tracked)", "",
                  "| variant | " + " | ".join(rob["variants"][0]["tracked"]) + " |",
                  "|---" * (1 + len(rob["variants"][0]["tracked"])) + "|"]
        for var in rob["variants"]:
            name = ", ".join(f"{k}={v}" for k, v in var["variant"].items())
            lines.append(f"| {name} | " + " | ".join(_ci(d) for d in var["tracked"].values()) + " |")
        lines.append("")
        lines.append("Columns are `robots@max speed`.")
    lines += ["", "Figures: `sim_fig4.png`, `sim_fig5.png`, `sim_planners.png`, "
              "`sim_altitude.png`; every trial: `sim_trials.csv`."]
    return "\n".join(lines) + "\n"


# ---------------------------------------------------------------------------- section
def _paths(study: Mapping[str, Any], folder: Path, formats: Sequence[str], dpi: float | None,
           command: str, cl: Sequence[Claim]) -> tuple[list[str], str]:
    """The figures, ``sim_trials.csv`` and ``sim_study.json`` into ``folder``; the names and
    the tables' Markdown."""
    names = []
    for fmt in formats:
        for stem, plot, key in (("sim_fig4", plot_fig4, "fig4"), ("sim_fig5", plot_fig5, "fig5"),
                                ("sim_planners", plot_planners, "planners"),
                                ("sim_altitude", plot_altitude, "altitude")):
            names.append(plot(study[key], folder / f"{stem}.{fmt}", dpi=dpi).name)
    write_table(S.trial_table(study), folder / "sim_trials.csv")
    md = markdown(study["fig4"], study["fig5"], study["planners"], study["altitude"],
                  study["robustness"], cl, study.get("seconds", 0.0), command,
                  study.get("explain"))
    write_study_json(folder / "sim_study.json", command, study, cl)
    return names + list(TABLES), md


def write_study_json(path: Path, command: str, data: Mapping[str, Any], cl: Sequence[Claim]
                     ) -> Path:
    """A study's numbers (without its trials' rows, :func:`mgc.sim.study.json_ready`), the
    command that made them and its claims, as JSON at ``path``."""
    doc = {"command": command, **data,
           "claims": [{"claim": c.text, "kind": c.kind, "held": c.held, "evidence": c.evidence,
                       "why": c.why} for c in cl]}
    write_text_atomic(path, json.dumps(S.json_ready(doc), indent=1) + "\n")
    return path


class SimulationStudy(Study):
    """Section VI with the simulator (the module docstring)."""

    key = "simulation"
    title = "Simulation: Section VI"
    presets = {"quick": QUICK, "full": FULL}
    figures = FIGURES
    tables = TABLES

    @property
    def documents(self) -> dict[str, Any]:  # type: ignore[override]
        return {"sim_study": study_document}

    def plan(self, preset: Mapping[str, Any]) -> StudyPlan:
        p = {"fig5_rounds": None, "fig5_trials": None, **preset}
        sweeps = {name: (base, S.grid_sweep(base, grid, trials)) for name, (base, grid, trials)
                  in S.study_sweeps(p).items()}
        jobs = {name: trial_jobs(sw.points()) for name, (_, sw) in sweeps.items()}
        extras = {v: Job("mgc.sim.study:fig5_task", q, version=simulator_version(),
                         labels={"file": f"Fig. 5 at {v:g} m/s"})
                  for v, q in S.fig5_jobs_params(p).items()}
        shares = _share_jobs(jobs.get("planners", []))
        context = {"bases": {name: base for name, (base, _) in sweeps.items()}, "jobs": jobs,
                   "extras": extras, "shares": shares}
        return StudyPlan(self.key, p, slow=[*extras.values(), *shares,
                                            *(j for js in jobs.values() for j in js)],
                         context=context)

    def analyse(self, plan: StudyPlan, outcomes: Mapping[str, Any]) -> dict[str, Any]:
        ctx = plan.context
        rows = {name: S.trial_rows(js, outcomes, ctx["bases"][name])
                for name, js in ctx["jobs"].items()}
        extras = dict(zip(ctx["extras"], records(outcomes, list(ctx["extras"].values()),
                                                 "Fig. 5's step-by-step trial")))
        study = S.study_from_rows(plan.preset, rows, extras)
        shares = ctx.get("shares", [])
        study["explain"] = explain_from_rows(study["planners"], [
            {**j.labels, **r} for j, r in zip(shares, records(
                outcomes, shares, "the round instances solved by greedy and ilp"))])
        return study

    def claims(self, data: Mapping[str, Any]) -> list[Claim]:
        return claims(data["fig4"], data["fig5"], data["planners"], data["altitude"],
                      data["robustness"], data.get("explain"))

    def write(self, data: Mapping[str, Any], out: Output, *, formats: Sequence[str] = ("png", "svg"),
              dpi: float | None = None) -> Section:
        cl = self.claims(data)
        for name in self.files(formats):  # checked (and recorded) before they are written
            out.claim(name)
        _, md = _paths(data, out.path, formats, dpi, "mgc reproduce", cl)
        p = data["params"]
        f5 = data["fig5"]
        text = [
            "Section VI with the simulator (`mgc.sim`): 8 robots at 3.5 m over 50 targets in a "
            "20 m world by default, rounds of 2 s, greedy in the loop; every trial is a study "
            "job (trial t of every grid point on seed t: the same target paths everywhere, so "
            "differences are paired). A claim holds when its paired 95% confidence interval is "
            "on the claimed side of 0.",
            f"{p['trials']} trials a point, {p['rounds']} rounds a trial"
            + (f"; Fig. 5: {f5['trials']} trials of {f5['rounds']} rounds" if f5.get("rows")
               else "")
            + (f" -- too few trials for every interval to settle: the claims not decided here "
               f"are decided by the full run ({FULL['trials']} trials a point)."
               if p["trials"] < FULL["trials"] else "."),
        ]
        if data.get("explain"):
            text.append(explain_text(data["explain"], cl))
        figs = [Figure("sim_fig4", "Fig. 4 reproduced: targets tracked and quality against "
                       "the team size.", tuple(formats)),
                Figure("sim_fig5", "Fig. 5 reproduced: tracked over time as the targets "
                       "spread.", tuple(formats)),
                Figure("sim_planners", "Planners in the loop: exact (ilp), greedy, local "
                       "search, random, stay.", tuple(formats)),
                Figure("sim_altitude", "Altitude: more targets, each seen worse.",
                       tuple(formats))]
        tables = [Table("sim_trials.csv", "Every trial:", ()),
                  Table("sim_study.json", "The study's numbers (JSON):", ())]
        parts = md.split("\n## Fig. 4(a)", 1)
        extra = ("## Fig. 4(a)" + parts[1]) if len(parts) == 2 else ""
        return Section(self.key, self.title, text, cl, figs, tables,
                       extra_markdown=extra.replace("## ", "### "))


#: The section.
STUDY = SimulationStudy()


def _run_here(params: Mapping[str, Any], store: Any, workers: int | None,
              scheduler: str | None, progress: bool) -> dict[str, Any]:
    pl = STUDY.plan(params)
    rep = run_jobs(pl.all_jobs, store=store, workers=workers, scheduler=scheduler,
                   progress=progress)
    data = STUDY.analyse(pl, {o.job.key: o for o in rep.outcomes})
    data["seconds"] = rep.seconds
    return data


def write_simulation_section(out_dir: str | Path, *, quick: bool = True,
                             params: dict[str, Any] | None = None, store: Any,
                             workers: int | None = None, scheduler: str | None = None,
                             formats: Sequence[str] = ("png", "svg"), dpi: float | None = None,
                             progress: bool = False, command: str = "mgc reproduce"
                             ) -> dict[str, Any]:
    """Deprecated: the Simulation section through :data:`STUDY` (``mgc reproduce --sections
    simulation``). Runs the study (``params``, default :data:`QUICK` or :data:`FULL`) on
    ``store`` and writes into ``out_dir`` (which must exist) its figures, ``sim_trials.csv``
    and ``sim_study.json``."""
    warnings.warn("write_simulation_section is deprecated: use mgc.report.simulation.STUDY "
                  "(mgc reproduce --sections simulation)", DeprecationWarning, stacklevel=2)
    out = Path(out_dir)
    if not out.is_dir():
        raise InvalidArgumentError("out_dir", str(out), "must be an existing folder")
    for fmt in formats:  # refuse a bad format before the work
        check_path(out / f"check.{fmt}", dpi=dpi)
    p = STUDY.preset(dict(params) if params is not None else ("quick" if quick else "full"))
    study = _run_here(p, store, workers, scheduler, progress)
    cl = STUDY.claims(study)
    names, md = _paths(study, out, formats, dpi, command, cl)
    return {"figures": [n for n in names if n not in TABLES], "tables": list(TABLES),
            "claims": cl, "markdown": md, "study": study}


def study_document(out: str | Path, *, quick: bool = False, store: str | Path | None = None,
                   workers: int | None = None, scheduler: str | None = None,
                   command: str = "python analysis/study.py --document sim_study",
                   **_: Any) -> list[Path]:
    """``sim_study.md``, ``sim_study.json``, ``sim_trials.csv`` and the figures (PNG) in
    ``out``: the study at the full preset (``quick``: the quick one), its trials stored in
    ``store`` (default ``.mgc/simulation_study.sqlite`` beside ``out``'s parent) as they
    finish."""
    out = Path(out)
    store_path = Path(store) if store is not None else out.parent / ".mgc" / "simulation_study.sqlite"
    store_path.parent.mkdir(parents=True, exist_ok=True)
    with Store(store_path) as st:
        study = _run_here(STUDY.preset("quick" if quick else "full"), st, workers, scheduler,
                          True)
    cl = STUDY.claims(study)
    names, md = _paths(study, out, ("png",), None, command, cl)
    write_text_atomic(out / "sim_study.md", md)
    return [out / n for n in names] + [out / "sim_study.md"]
