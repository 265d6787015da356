"""Planning for the trial, not the round: beliefs over lost targets, objectives and lookahead
in the loop (issue 24), as one report section.

Every point of the study is a planner (an :func:`mgc.solve` method), an objective
(:mod:`mgc.sim.objectives`: the paper's ``quality``, ``coverage``, ``mix``), a belief
(:mod:`mgc.sim.beliefs`: ``none``, the paper's, or the ``grid`` belief over lost targets)
and a horizon (1: the round alone; 2: :mod:`mgc.sim.lookahead`, the first round flown). The
paper's objective is run at every planner x belief x horizon, the other objectives at every
planner x belief with horizon 1. Trial t of every point runs on seed ``first_seed + t``
(``first_seed`` 0 unless the preset sets it): the same target paths at every point (common
random numbers), so each point's difference from ``greedy`` and from ``ilp`` (the paper's
objective, no belief, horizon 1) is a paired 95% interval over the trials
(:func:`mgc.sim.study.paired`). A preset's ``keep`` (point labels, :func:`label`) runs those
points alone; the references are always among them. A preset's ``time_limit`` (seconds,
default None: none) is the method's limit per round of every planner but greedy over one
round, ``ilp`` included (its time-limited form: the incumbent with its proven bound, the
status in each trial's ``planner_statuses``); ``lookahead_time_limit`` is the round's
whole planning budget of the planners over two rounds, their build included (the method gets
what the build left: :mod:`mgc.sim.lookahead`, "The round's budget").

Claims (all findings beyond the paper, each on its paired interval):

* each point against ``ilp``: more targets tracked (held when the interval is above 0, not
  held when below, undecided when it contains 0);
* the issue's goal: a planner tracks at least 10% more than ``ilp`` with the paper's
  objective (the paired interval of ``tracked - 1.1 ilp`` above 0) while planning every
  round within the round's 2 s (the largest planner time of any round of any trial), for
  the preset's ``goal_point`` when it names one (a point fixed before the run, e.g. chosen
  on other seeds: :data:`HELDOUT`), else for the point tracking most -- chosen on the same
  trials, which favours it, and the claim says so;

and one check: every lookahead round planned within the round's time.

The figure ``trial_search`` shows the mechanism: in one trial with the grid belief, the
round with the most re-acquisitions, the belief's weights at its start, the robots' paths
over it and the paths of the targets they found (:func:`manoeuvre_task`, a study job).
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mgc.errors import InvalidArgumentError
from mgc.files import write_text_atomic
from mgc.plotting import axis_labels, color, figure, legend
from mgc.report.document import CHECK, FINDING, Claim, Figure, Output, Section, Table
from mgc.report.simulation import significant, verdict
from mgc.report.study import Study, StudyPlan, records
from mgc.sim import study as S
from mgc.sim.config import SimulationConfig
from mgc.sim.planners import Planner
from mgc.sim.simulation import Simulation
from mgc.sim.sweep import simulator_version, trial_jobs
from mgc.studies.jobs import Job
from mgc.studies.store import write_table

__all__ = ["QUICK", "FULL", "SCALE", "HELDOUT", "STUDY", "TrialStudy", "points",
           "first_seed", "time_limit", "analyse_rows", "claims",
           "markdown", "manoeuvre_task", "plot_points", "plot_search", "label"]

#: The issue's goal: tracked at least this many times ilp's.
GOAL = 1.10

QUICK: dict[str, Any] = {
    "robots": 2, "targets": 10, "rounds": 3, "max_target_speed": 0.5, "trials": 2,
    "planners": ["greedy", "ilp"], "objectives": ["quality"],
    "beliefs": ["none", "grid"], "horizons": [1, 2], "lookahead_time_limit": 1.0,
    "figure_seed": 0,
}
#: The paper's setting. ilp over two rounds is left out: one trial of it cost 34-86 s of
#: planning (up to 2.5 s in a round, over the round's 2 s, at load 12-18), against 14-25 s
#: for greedy over two rounds (benchmarks/results/trial_paper.md, the costing run). At load
#: 2-3, with the lookahead's 1 s budget covering its build (:mod:`mgc.sim.lookahead`), it
#: planned 104-196 ms a round on average, at most 0.5-1.3 s, no round over 2 s, over 3
#: trials (``bench_trial.py --lookahead ilp --points 'ilp quality none h2'``:
#: benchmarks/results/trial_ilp_h2_before.md, trial_ilp_h2_after.md).
FULL: dict[str, Any] = {
    **QUICK, "robots": 8, "targets": 50, "rounds": 50, "trials": 20,
    "objectives": ["quality", "coverage", "mix"], "lookahead_planners": ["greedy"],
}

#: 100 robots (the issue's second setting): the paper's world scaled to keep the density
#: of robots and targets (50 targets per 8 robots), the references, the grid belief and the
#: coverage objective (the paper setting's best), one round ahead. ``ilp coverage none h1``
#: is left out: one trial of it cost 126 s (against 72 s with the grid belief, 14 s for
#: ilp on the paper's objective, on one worker at load 6-8).
SCALE: dict[str, Any] = {
    **FULL, "robots": 100, "targets": 625, "world": 70.7, "objectives": ["quality", "coverage"],
    "horizons": [1],
    "keep": ["greedy quality grid h1", "ilp quality grid h1", "greedy coverage none h1",
             "greedy coverage grid h1", "ilp coverage grid h1"],
}

#: The goal's check on held-out seeds: the point that cleared the goal best at the full
#: preset (``ilp coverage grid h1``, chosen there among 12 points on seeds 0-19, so its
#: margin is biased upward) and the references, run again on seeds 1000-1019, never used
#: for that choice; the goal is judged for that point alone (``goal_point``).
HELDOUT: dict[str, Any] = {
    **FULL, "first_seed": 1000, "goal_point": "ilp coverage grid h1",
    "keep": ["greedy quality none h1", "ilp quality none h1", "ilp coverage grid h1"],
}

BASE_KEYS = ("robots", "targets", "rounds", "max_target_speed")


def first_seed(preset: Mapping[str, Any]) -> int:
    """The seed of a preset's first trial (``first_seed``, default 0): trial t runs on
    seed ``first_seed + t`` at every point."""
    v = preset.get("first_seed", 0)
    if isinstance(v, bool) or not isinstance(v, (int, np.integer)) or v < 0:
        raise InvalidArgumentError("first_seed", v, "must be an integer >= 0")
    return int(v)


def _base(preset: Mapping[str, Any]) -> dict[str, Any]:
    """The trial parameters every point shares (``world`` when the preset sets it)."""
    return {k: preset[k] for k in (*BASE_KEYS, "world") if k in preset}


def label(p: Mapping[str, Any]) -> str:
    """A point's name: ``planner objective belief hH``."""
    return f"{p['planner']} {p['objective']} {p['belief']} h{p['horizon']}"


def points(preset: Mapping[str, Any]) -> list[dict[str, Any]]:
    """The study's points (module docstring): the paper's objective at every planner x
    belief x horizon, the others at horizon 1; the two references first. With the preset's
    ``keep`` (labels), only the references and those points; a label that is not a point of
    the preset, or a ``goal_point`` that is not kept, raises
    :class:`~mgc.errors.InvalidArgumentError`."""
    out = []
    for obj in preset["objectives"]:
        for h in (preset["horizons"] if obj == "quality" else [1]):
            for b in preset["beliefs"]:
                for pl in (preset["planners"] if h == 1 else
                           preset.get("lookahead_planners", preset["planners"])):
                    out.append({"planner": pl, "objective": obj, "belief": b, "horizon": h})
    names = [label(p) for p in out]
    keep = preset.get("keep")
    if keep is not None:
        if isinstance(keep, str) or not all(isinstance(k, str) for k in keep):
            raise InvalidArgumentError("keep", keep, "must be a list of point labels")
        bad = [k for k in keep if k not in names]
        if bad:
            raise InvalidArgumentError("keep", bad[0], "is not a point of the preset "
                                       f"(its points: {', '.join(names)})")
        refs = {_reference(preset, "greedy"), _reference(preset, "ilp")}
        out = [p for p in out if label(p) in refs or label(p) in keep]
        names = [label(p) for p in out]
    goal = preset.get("goal_point")
    if goal is not None and (goal not in names or goal in (_reference(preset, "greedy"),
                                                           _reference(preset, "ilp"))):
        raise InvalidArgumentError("goal_point", goal, "must be a point of the preset other "
                                   "than the references")
    return out


def time_limit(preset: Mapping[str, Any]) -> float | None:
    """The preset's ``time_limit`` (module docstring): None or a number of seconds > 0."""
    v = preset.get("time_limit")
    if v is None:
        return None
    if isinstance(v, bool) or not isinstance(v, (int, float, np.integer, np.floating)) \
            or not np.isfinite(v) or v <= 0:
        raise InvalidArgumentError("time_limit", v, "must be None or a number of seconds > 0")
    return float(v)


def _params(preset: Mapping[str, Any], p: Mapping[str, Any], seed: int) -> dict[str, Any]:
    q = _base(preset)
    q.update(planner=p["planner"], seed=seed)
    if p["horizon"] == 1 and p["planner"] != "greedy" and time_limit(preset) is not None:
        q["time_limit"] = time_limit(preset)
    if p["objective"] != "quality":
        q["objective"] = p["objective"]
    if p["belief"] != "none":
        q["belief"] = p["belief"]
    if p["horizon"] != 1:
        q["horizon"] = p["horizon"]
        if preset.get("lookahead_time_limit") is not None and p["planner"] != "greedy":
            q["time_limit"] = preset["lookahead_time_limit"]
    return q


def _reference(preset: Mapping[str, Any], planner: str) -> str:
    return label({"planner": planner, "objective": "quality", "belief": "none", "horizon": 1})


def analyse_rows(preset: Mapping[str, Any], rows: Mapping[str, list[dict[str, Any]]],
                 round_seconds: float = 2.0) -> dict[str, Any]:
    """Each point's means and paired differences from the references (module docstring)."""
    greedy, ilp = rows[_reference(preset, "greedy")], rows[_reference(preset, "ilp")]
    out = []
    for name, rs in rows.items():
        per_round = np.array([s for r in rs for s in r["planner_seconds_by_round"]])
        scaled = [{"seed": r["seed"], "x": GOAL * float(r["mean_tracked"])} for r in ilp]
        mine = [{"seed": r["seed"], "x": float(r["mean_tracked"])} for r in rs]
        out.append({
            "point": name, **{k: rs[0][k] for k in ("planner", "objective", "belief",
                                                    "horizon")},
            "tracked": S.summary(rs, "mean_tracked"), "quality": S.summary(rs, "mean_quality"),
            "reacquired": S.summary(rs, "reacquired"),
            "views_per_target": S.summary(rs, "mean_views_per_target"),
            "nearest_robot_distance": S.summary(rs, "mean_nearest_robot_distance"),
            "minus_greedy": S.paired(rs, greedy, "mean_tracked"),
            "minus_ilp": S.paired(rs, ilp, "mean_tracked"),
            "minus_goal": S.paired(mine, scaled, "x"),
            "planner_ms_mean": 1e3 * float(per_round.mean()),
            "planner_ms_max": 1e3 * float(per_round.max()),
            "rounds_over": int((per_round > round_seconds).sum()), "rounds": int(per_round.size),
            "within_round": bool(per_round.max() <= round_seconds),
            "planner_statuses": _statuses(rs),
        })
    return {"params": dict(preset), "round_seconds": round_seconds,
            "trials": len(greedy), "points": out,
            "rows": [r for rs in rows.values() for r in rs]}


def _statuses(rs: Sequence[Mapping[str, Any]]) -> dict[str, int]:
    """The planner statuses of every round of ``rs``, counted (absent: none recorded)."""
    out: dict[str, int] = {}
    for r in rs:
        for k, v in (r.get("planner_statuses") or {}).items():
            out[k] = out.get(k, 0) + int(v)
    return dict(sorted(out.items()))


def _ci(d: Mapping[str, float], fmt: str = ".2f") -> str:
    return f"{d['mean']:{fmt}} [{d['low']:{fmt}}, {d['high']:{fmt}}]"


def claims(data: Mapping[str, Any]) -> list[Claim]:
    """The findings and the check of the module docstring, from ``data``."""
    pts = data["points"]
    n = data["trials"]
    refs = {_reference(data["params"], "greedy"), _reference(data["params"], "ilp")}
    out = []
    why = (f"{n} trials a point leave the paired 95% interval containing 0"
           + (f" (the full preset runs {FULL['trials']})" if n < FULL["trials"] else ""))
    for p in pts:
        if p["point"] in refs:
            continue
        d = p["minus_ilp"]
        held = _decided(d, verdict([significant(d)]))
        out.append(Claim(f"{p['point']} tracks more targets than ilp (the paper's objective, "
                         "no belief, one round)", held,
                         f"tracked {_ci(p['tracked'])} against ilp's; paired difference "
                         f"{_ci(d)} over {d['n']} trials", FINDING,
                         why=why if held is None else ""))
    others = [p for p in pts if p["point"] not in refs]
    goal = data["params"].get("goal_point")
    if others:
        # The goal: the point fixed before the run (goal_point), else the point with the
        # most targets tracked, chosen on these trials (the choice favours it; every
        # point's interval is in the table).
        if goal is not None:
            best = next(p for p in others if p["point"] == goal)
            how = f"the point fixed before these seeds: {goal}"
        else:
            best = max(others, key=lambda p: p["tracked"]["mean"])
            how = (f"the point tracking most: {best['point']}, chosen on these same seeds, "
                   "which favours it")
        d = best["minus_goal"]
        s = significant(d)
        held = _decided(d, False if s < 0 or not best["within_round"]
                        else (True if s > 0 else None))
        met = [p["point"] for p in others if significant(p["minus_goal"]) > 0
               and p["within_round"] and p["minus_goal"]["n"] >= 2]
        ilp_mean = next(p for p in pts if p["point"] == _reference(data["params"], "ilp"))
        out.append(Claim(
            f"a planner tracks at least {100 * (GOAL - 1):.0f}% more targets than ilp with the "
            "paper's objective, planning every round within the round's "
            f"{data['round_seconds']:g} s (issue 24's goal; {how}; seeds "
            f"{_seeds(data)})",
            held, f"{best['point']} tracks {_ci(best['tracked'])} against ilp's "
            f"{_ci(ilp_mean['tracked'])}; tracked - {GOAL:g} x ilp, paired: {_ci(d)}; "
            f"largest planner time of a round {best['planner_ms_max']:.0f} ms; points whose "
            f"interval clears the goal: {', '.join(met) or 'none'}",
            FINDING, why=why if held is None else ""))
    ahead = [p for p in pts if p["horizon"] > 1]
    if ahead:
        worst = max(ahead, key=lambda p: p["planner_ms_max"])
        out.append(Claim(f"every lookahead round is planned within the round's "
                         f"{data['round_seconds']:g} s", all(p["within_round"] for p in ahead),
                         f"largest planner time of a round: {worst['planner_ms_max']:.0f} ms "
                         f"({worst['point']})", CHECK))
    return out


def _seeds(data: Mapping[str, Any]) -> str:
    s0 = first_seed(data["params"])
    return f"{s0}-{s0 + data['trials'] - 1}"


def _decided(d: Mapping[str, float], held: bool | None) -> bool | None:
    """No verdict from fewer than 2 paired trials (their interval is a point)."""
    return held if d["n"] >= 2 else None


def markdown(data: Mapping[str, Any], cl: Sequence[Claim]) -> str:
    """The section's table of points and its claims, as Markdown."""
    p = data["params"]
    s0 = first_seed(p)
    lines = [f"{data['trials']} trials a point: {p['robots']} robots, {p['targets']} targets "
             f"up to {p['max_target_speed']:g} m/s, {p['rounds']} rounds of 2 s; trial t of "
             f"every point on seed {f'{s0} + t' if s0 else 't'} (seeds {_seeds(data)}, "
             "common random numbers), differences paired, 95% intervals."
             + (f" Every planner but greedy over one round has a time limit of "
                f"{time_limit(p):g} s a round (statuses below)." if time_limit(p) else ""),
             "",
             "| point | tracked | minus greedy | minus ilp | re-acquired | views per target | "
             f"planner ms/round (mean, max; rounds over {data['round_seconds']:g} s) | "
             "round statuses |", "|---|---|---|---|---|---|---|---|"]
    for q in data["points"]:
        lines.append(f"| {q['point']} | {_ci(q['tracked'])} | {_ci(q['minus_greedy'])} | "
                     f"{_ci(q['minus_ilp'])} | {_ci(q['reacquired'], '.1f')} | "
                     f"{_ci(q['views_per_target'])} | {q['planner_ms_mean']:.0f}, "
                     f"{q['planner_ms_max']:.0f}; {q['rounds_over']} of "
                     f"{q['rounds']} | "
                     + (", ".join(f"{k} {v}" for k, v in q["planner_statuses"].items())
                        or "-") + " |")
    lines += ["", "| claim | kind | verdict | evidence |", "|---|---|---|---|"]
    for c in cl:
        lines.append(f"| {c.text} | {c.kind} | {c.verdict} | {c.evidence_text} |")
    return "\n".join(lines)


# ---------------------------------------------------------------------------- the figure
class _Watch(Planner):
    """The configured planner, keeping the belief's weights at the start of every round."""

    def __init__(self, inner: Planner) -> None:
        self.inner = inner
        self.name = inner.name
        self.weights: list[list[float]] = []

    def prepare(self) -> None:
        self.inner.prepare()

    def plan(self, instance, cands, rng):
        return self.inner.plan(instance, cands, rng)

    def plan_round(self, now):
        self.weights.append(now.belief.weights(now.tracks).tolist())
        return self.inner.plan_round(now)

    def describe(self) -> dict:
        return self.inner.describe()


def manoeuvre_task(params: Mapping[str, Any]) -> dict[str, Any]:
    """The study job of the figure: one trial of ``params`` (with the grid belief), and of
    its round with the most re-acquisitions the belief's weights at its start, the robots'
    positions over it and the true positions of the targets re-acquired in it."""
    cfg = SimulationConfig.from_dict({**params, "belief": "grid"})
    sim = Simulation(cfg)
    watch = _Watch(sim.parts.planner)
    sim = Simulation(cfg, planner=watch)
    res = sim.run(record_paths=True)
    belief = sim.parts.belief
    S_ = cfg.steps_per_round
    counts = [r["reacquired"] for r in res.rounds]
    first = 1 if len(counts) > 1 else 0  # round 0 finds targets never seen, not lost ones
    r = first + int(np.argmax(counts[first:]))
    window = slice(r * S_, (r + 1) * S_ + 1)
    held = res.tracks_held[window]
    found = np.flatnonzero((~held[0]) & held[1:].any(axis=0))
    return {"round": r, "reacquired": int(counts[r]), "seed": cfg.seed,
            "world": [belief.world.width, belief.world.height], "cells": [belief.nx, belief.ny],
            "weights": watch.weights[r], "robots": res.robot_paths[window, :, :2].tolist(),
            "radius": float(res.description["footprint_radius"]),
            "found": res.target_paths[window][:, found].tolist(),
            "found_ids": found.tolist()}


def plot_search(fig_data: Mapping[str, Any], path: Path, *, dpi: float | None = None) -> Path:
    """The search manoeuvre (module docstring)."""
    w, h = fig_data["world"]
    nx, ny = fig_data["cells"]
    weights = np.asarray(fig_data["weights"]).reshape(ny, nx)
    robots = np.asarray(fig_data["robots"])
    found = np.asarray(fig_data["found"])
    caption = (f"Round {fig_data['round']} of seed {fig_data['seed']} (the round with the most "
               f"re-acquisitions, {fig_data['reacquired']} events): the grid belief's weight per cell "
               "at the round's start (expected lost targets x value), the robots' paths over "
               "the round (dot: start; circle: footprint at the end), and the true paths of "
               "the targets re-acquired in it.")
    with figure(path, width="column", aspect=1.0, dpi=dpi, caption=caption,
                title="A search for lost targets") as (fig, ax):
        im = ax.imshow(weights, origin="lower", extent=(0, w, 0, h), cmap="Greys",
                       vmin=0.0, vmax=max(float(weights.max()), 1e-12))
        fig.colorbar(im, ax=ax, label="belief weight (per cell)")
        for j in range(robots.shape[1]):
            ax.plot(robots[:, j, 0], robots[:, j, 1], color=color(0), lw=1.2,
                    label="robot" if j == 0 else None)
            ax.plot(robots[0, j, 0], robots[0, j, 1], "o", color=color(0), ms=3)
            ax.add_patch(_circle(robots[-1, j], fig_data["radius"]))
        for i in range(found.shape[1] if found.ndim == 3 else 0):
            ax.plot(found[:, i, 0], found[:, i, 1], color=color(1), lw=1.2,
                    label="re-acquired target" if i == 0 else None)
            ax.plot(found[-1, i, 0], found[-1, i, 1], "x", color=color(1), ms=4)
        ax.set_xlim(0, w)
        ax.set_ylim(0, h)
        ax.set_aspect("equal")
        axis_labels(ax, "x (m)", "y (m)")
        legend(ax)
    return path


def _circle(xy, r):
    from matplotlib.patches import Circle

    return Circle((float(xy[0]), float(xy[1])), r, fill=False, color=color(0), lw=0.6)


def plot_points(data: Mapping[str, Any], path: Path, *, dpi: float | None = None) -> Path:
    """Each point's tracked minus ilp's, paired, with its 95% interval."""
    pts = data["points"]
    caption = (f"{data['trials']} trials a point; the difference from ilp (the paper's "
               "objective, no belief, one round) is paired over the seeds; bars: 95% CI.")
    with figure(path, width="page", aspect=0.45, dpi=dpi, caption=caption,
                title="Tracked minus ilp's, per planner, objective, belief and horizon"
                ) as (fig, ax):
        y = np.arange(len(pts))
        m = np.array([p["minus_ilp"]["mean"] for p in pts])
        err = np.array([[p["minus_ilp"]["mean"] - p["minus_ilp"]["low"],
                         p["minus_ilp"]["high"] - p["minus_ilp"]["mean"]] for p in pts]).T
        ax.errorbar(m, y, xerr=err, fmt="o", color=color(0), ms=3, capsize=2)
        ax.axvline(0.0, color="0.5", lw=0.8)
        ax.set_yticks(y, [p["point"] for p in pts])
        ax.invert_yaxis()
        axis_labels(ax, "targets tracked minus ilp's (count)", None)
    return path


# ---------------------------------------------------------------------------- the study
FIGURES = ("trial_points", "trial_search")
TABLES = ("trial_trials.csv", "trial_study.json")


class TrialStudy(Study):
    """Planning for the trial (the module docstring)."""

    key = "trial"
    title = "Planning for the trial (beliefs, objectives, lookahead)"
    presets = {"quick": QUICK, "full": FULL, "scale": SCALE, "heldout": HELDOUT}
    figures = FIGURES
    tables = TABLES

    def plan(self, preset: Mapping[str, Any]) -> StudyPlan:
        p = dict(preset)
        pts = points(p)
        s0 = first_seed(p)
        jobs = {}
        for q in pts:
            jobs[label(q)] = trial_jobs([({**q, "point": label(q), "seed": s},
                                          SimulationConfig.from_dict(_params(p, q, s)))
                                         for s in range(s0, s0 + p["trials"])])
        search = Job("mgc.report.trial:manoeuvre_task",
                     {**_base(p), "planner": "greedy",
                      "seed": p["figure_seed"]}, version=simulator_version(),
                     labels={"file": "trial_search"})
        return StudyPlan(self.key, p, slow=[search, *(j for js in jobs.values() for j in js)],
                         context={"jobs": jobs, "search": search})

    def analyse(self, plan: StudyPlan, outcomes: Mapping[str, Any]) -> dict[str, Any]:
        ctx = plan.context
        base = _base(plan.preset)
        rows = {name: S.trial_rows(js, outcomes, base) for name, js in ctx["jobs"].items()}
        data = analyse_rows(plan.preset, rows)
        data["search"] = records(outcomes, [ctx["search"]], "the search manoeuvre's trial")[0]
        return data

    def claims(self, data: Mapping[str, Any]) -> list[Claim]:
        return claims(data)

    def write(self, data: Mapping[str, Any], out: Output, *,
              formats: Sequence[str] = ("png", "svg"), dpi: float | None = None) -> Section:
        cl = self.claims(data)
        for name in self.files(formats):
            out.claim(name)
        for fmt in formats:
            plot_points(data, out.path / f"trial_points.{fmt}", dpi=dpi)
            plot_search(data["search"], out.path / f"trial_search.{fmt}", dpi=dpi)
        write_table([{k: v for k, v in r.items() if not isinstance(v, (list, dict))}
                     for r in data["rows"]], out.path / "trial_trials.csv")
        doc = {**{k: v for k, v in data.items() if k != "rows"},
               "claims": [{"claim": c.text, "kind": c.kind, "held": c.held,
                           "evidence": c.evidence, "why": c.why} for c in cl]}
        write_text_atomic(out.path / "trial_study.json",
                          json.dumps(S.json_ready(doc), indent=1) + "\n")
        text = ["Issue 24: planners judged by the targets they keep over a whole trial. "
                "Beliefs over lost targets (`--belief grid`), objectives that value tracking "
                "over time (`--objective coverage|mix`) and a receding-horizon planner "
                "(`--horizon 2`) against `greedy` and `ilp` on the paper's objective. A finding "
                "holds when its paired 95% interval is on the claimed side of 0. Unless the "
                "preset fixes the point judged against the +10% goal beforehand "
                "(`goal_point`), it is the point tracking most on the same seeds, which "
                "favours it; the goal's check on seeds never used for that choice is "
                "`python benchmarks/bench_trial.py --heldout` (the preset `HELDOUT`: seeds "
                "1000-1019, `benchmarks/results/trial_heldout.md`)."]
        figs = [Figure("trial_points", "Each point's targets tracked minus ilp's (paired).",
                       tuple(formats)),
                Figure("trial_search", "A search manoeuvre: robots flying to a lost target's "
                       "belief.", tuple(formats))]
        tables = [Table("trial_trials.csv", "Every trial:", ()),
                  Table("trial_study.json", "The study's numbers (JSON):", ())]
        return Section(self.key, self.title, text, cl, figs, tables,
                       extra_markdown=markdown(data, cl))


#: The section.
STUDY = TrialStudy()
