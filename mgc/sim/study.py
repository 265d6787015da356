"""Section VI with the simulator, and what the paper did not ask: the trials and their
statistics behind the report's Simulation section (:mod:`mgc.report.simulation`, which holds the
claims, figures and text).

Every trial runs through the sweep machinery (:mod:`mgc.sim.sweep` on :mod:`mgc.studies`:
local worker processes or a Dask cluster, an SQLite store so a rerun resumes), with trial t
of every grid point on seed t: the same target paths for every team size, speed scale and
planner (common random numbers), so differences between grid points are paired and their
confidence intervals are paired-t intervals over the trials.

Each study is a set of sweeps (``*_sweeps``: ``{name: (base, grid, trials)}``) and a summary
of their rows (``*_from_rows``); the functions named after the studies run their sweeps and
summarise them:

* :func:`fig4` -- Fig. 4(a) targets tracked (of 50) and Fig. 4(b) quality vs 1-8 robots, for
  maximum target speeds 0.25-1.0 m/s;
* :func:`fig5` -- Fig. 5: tracked over time in one trial, the mean over trials, and the
  targets' spread (:func:`fig5_task`: one speed's trial step by step and the spread);
* :func:`planners` -- the exact planner (ilp) in the loop against greedy, local search and the
  random and stay baselines: tracked, quality, planner seconds;
* :func:`altitude` -- the altitude trade-off: fixed altitudes (more targets, each seen worse)
  and a planner free to climb and descend;
* :func:`robustness` -- the qualitative claims under the other target models and the Kalman
  filter;
* :func:`run_study` -- all of it at a preset (:data:`QUICK`, :data:`FULL`).

This module is analysis on top of the simulator: :func:`mgc.sim.sweep.simulator_version`
does not hash it, so editing the study recomputes no trial.
"""

from __future__ import annotations

import importlib
import json
import math
import time
import warnings
from collections.abc import Mapping
from typing import Any, Sequence

import numpy as np

from mgc.sim.config import SimulationConfig
from mgc.sim.simulation import simulate
from mgc.sim.sweep import Sweep, mean_ci, positive_ci, run_sweep

__all__ = ["SPEEDS", "ROBOTS", "SCALARS", "QUICK", "FULL", "run_grid", "grid_sweep",
           "trial_rows", "select", "summary", "positive_summary", "paired", "fig4", "fig4_sweeps", "fig4_from_rows", "fig5",
           "fig5_sweeps", "fig5_task", "fig5_from_rows", "planners", "planners_sweeps",
           "planners_from_rows", "altitude", "altitude_sweeps", "altitude_from_rows",
           "robustness", "robustness_sweeps", "robustness_from_rows", "study_sweeps",
           "study_from_rows", "fig5_params", "fig5_jobs_params", "json_ready", "trial_table", "run_study"]

SPEEDS = (0.25, 0.5, 0.75, 1.0)
ROBOTS = tuple(range(1, 9))

#: Scalar metrics kept per trial in the tidy table.
SCALARS = ("mean_tracked", "mean_held", "mean_quality", "mean_quality_per_tracked",
           "first_round_tracked", "last_round_tracked", "mean_planned_objective",
           "mean_realised_objective", "mean_altitude", "planner_seconds", "wall_seconds",
           "footprint_radius")

#: The series a trial's record holds per round, as lists.
_SERIES = ("tracked_by_round", "quality_by_round")


# ---------------------------------------------------------------------------- running
def grid_sweep(base: Mapping[str, Any], grid: Mapping[str, Any], trials: int) -> Sweep:
    """The sweep of ``base`` x ``grid`` with ``trials`` seeds from 0."""
    return Sweep.from_dict({"trials": trials, "seed": 0, "base": dict(base), "grid": dict(grid)})


def _finish(rows: list[dict[str, Any]], base: Mapping[str, Any]) -> list[dict[str, Any]]:
    bad = [r for r in rows if r["status"] != "ok"]
    if bad:
        raise RuntimeError(f"{len(bad)} trials failed, e.g. {bad[0]['error']}")
    for r in rows:
        for name in _SERIES:
            if isinstance(r[name], str):
                r[name] = json.loads(r[name])
        r.update({k: v for k, v in base.items() if k not in r})
    return rows


def run_grid(base: dict, grid: dict, trials: int, *, store: Any, workers: int | None,
             scheduler: str | None = None, progress: bool = False) -> list[dict[str, Any]]:
    """Tidy rows of every trial of ``base`` x ``grid`` (``trials`` seeds from 0), through
    :func:`mgc.sim.sweep.run_sweep`; errors are raised, never averaged."""
    report = run_sweep(grid_sweep(base, grid, trials), store=store, workers=workers,
                       scheduler=scheduler, progress=progress)
    return _finish(report.rows, base)


def trial_rows(jobs: Sequence[Any], outcomes: Mapping[str, Any], base: Mapping[str, Any]
               ) -> list[dict[str, Any]]:
    """The rows :func:`run_grid` returns, from a sweep's trial ``jobs``
    (:func:`mgc.sim.sweep.trial_jobs`) run elsewhere (``outcomes``: ``{job.key:
    JobOutcome}``): each row is its job's labels (so two sweeps sharing a configuration keep
    their own coordinates), its status and its record."""
    rows = []
    for j in jobs:
        o = outcomes.get(j.key)
        row: dict[str, Any] = dict(j.labels)
        if o is None:
            rows.append({**row, "status": "error", "error": "not run"})
            continue
        row.update({"status": o.row["status"], "error": o.row["error"], "cached": o.cached,
                    "job_seconds": o.row["seconds"]})
        row.update(o.record or {})
        rows.append(row)
    return _finish(rows, base)


def select(rows: Sequence[Mapping[str, Any]], **where: Any) -> list[Mapping[str, Any]]:
    """The rows whose fields equal ``where``."""
    return [r for r in rows if all(r.get(k) == v for k, v in where.items())]


_select = select


def _by_seed(rows, metric):
    return {r["seed"]: float(r[metric]) for r in rows}


def summary(rows, metric: str) -> dict[str, float]:
    """Mean and 95% CI of ``metric`` over ``rows``."""
    m, lo, hi = mean_ci([float(r[metric]) for r in rows])
    return {"mean": m, "low": lo, "high": hi, "n": len(rows)}


def positive_summary(rows, metric: str) -> dict[str, Any]:
    """Mean, geometric mean and 95% CI of a positive ``metric`` (a time) over ``rows``: the
    interval is the t interval of the logs mapped back (:func:`mgc.sim.sweep.positive_ci`), of
    the geometric mean, so it never reaches below 0; ``mean`` is the arithmetic mean."""
    vals = [float(r[metric]) for r in rows]
    g, lo, hi = positive_ci(vals)
    return {"mean": float(np.mean(vals)) if vals else math.nan, "geometric_mean": g,
            "low": lo, "high": hi, "n": len(vals), "interval": "t on log values"}


def paired(a_rows, b_rows, metric: str) -> dict[str, float]:
    """Mean and 95% CI of ``metric(a) - metric(b)`` over the seeds both have (paired)."""
    a, b = _by_seed(a_rows, metric), _by_seed(b_rows, metric)
    seeds = sorted(set(a) & set(b))
    m, lo, hi = mean_ci([a[s] - b[s] for s in seeds])
    return {"mean": m, "low": lo, "high": hi, "n": len(seeds)}


def _first_last(rows) -> dict[str, float]:
    """First minus last round tracked, paired over the trials."""
    return paired([{"seed": r["seed"], "x": r["tracked_by_round"][0]} for r in rows],
                  [{"seed": r["seed"], "x": r["tracked_by_round"][-1]} for r in rows], "x")


def _run(sweeps: Mapping[str, tuple[dict, dict, int]], run: Mapping[str, Any]
         ) -> dict[str, list[dict[str, Any]]]:
    return {name: run_grid(base, grid, trials, **run) for name, (base, grid, trials)
            in sweeps.items()}


# ---------------------------------------------------------------------------- Fig. 4
def fig4_sweeps(*, robots: Sequence[int] = ROBOTS, speeds: Sequence[float] = SPEEDS,
                trials: int = 20, rounds: int = 50, targets: int = 50
                ) -> dict[str, tuple[dict, dict, int]]:
    """Fig. 4's sweep: greedy, every (robots, max speed)."""
    base = {"rounds": rounds, "targets": targets, "planner": "greedy"}
    return {"fig4": (base, {"robots": list(robots), "max_target_speed": list(speeds)}, trials)}


def fig4_from_rows(rows: Mapping[str, list[dict[str, Any]]], *, robots: Sequence[int] = ROBOTS,
                   speeds: Sequence[float] = SPEEDS, trials: int = 20, rounds: int = 50,
                   targets: int = 50) -> dict[str, Any]:
    """Fig. 4(a) and 4(b): mean tracked and quality per (robots, max speed), greedy."""
    base = fig4_sweeps(robots=robots, speeds=speeds, trials=trials, rounds=rounds,
                       targets=targets)["fig4"][0]
    trials_ = rows["fig4"]
    points = []
    for v in speeds:
        for k in robots:
            sel = _select(trials_, robots=k, max_target_speed=v)
            points.append({"robots": k, "max_target_speed": v,
                           "tracked": summary(sel, "mean_tracked"),
                           "quality": summary(sel, "mean_quality"),
                           "quality_per_tracked": summary(sel, "mean_quality_per_tracked")})
    return {"base": base, "robots": list(robots), "speeds": list(speeds), "trials": trials,
            "points": points, "rows": trials_}


def fig4(*, robots: Sequence[int] = ROBOTS, speeds: Sequence[float] = SPEEDS, trials: int = 20,
         rounds: int = 50, targets: int = 50, store: Any, workers: int | None = None,
         scheduler: str | None = None, progress: bool = False) -> dict[str, Any]:
    """Fig. 4(a) and 4(b) (:func:`fig4_from_rows` of :func:`fig4_sweeps`, run)."""
    kw = dict(robots=robots, speeds=speeds, trials=trials, rounds=rounds, targets=targets)
    return fig4_from_rows(_run(fig4_sweeps(**kw), dict(store=store, workers=workers,
                                                         scheduler=scheduler,
                                                         progress=progress)), **kw)


# ---------------------------------------------------------------------------- Fig. 5
def fig5_sweeps(f4: Mapping[str, Any], *, rounds: int | None = None, trials: int | None = None,
                robots: int | None = None) -> dict[str, tuple[dict, dict, int]]:
    """Fig. 5's own trials when ``rounds`` or ``trials`` differ from Fig. 4's (a short Fig. 4
    run with the paper's long trials for Fig. 5); none (Fig. 4's trials serve) otherwise."""
    k = robots or max(f4["robots"])
    if (rounds in (None, f4["base"]["rounds"])) and (trials in (None, f4["trials"])):
        return {}
    base = {**f4["base"], "rounds": rounds or f4["base"]["rounds"]}
    return {"fig5": (base, {"robots": [k], "max_target_speed": list(f4["speeds"])},
                     trials or f4["trials"])}


def fig5_task(params: Mapping[str, Any]) -> dict[str, Any]:
    """The study task of one speed of Fig. 5: ``params`` are a trial's configuration (the
    team's) and ``spread_trials``. Returns the trial of ``seed`` step by step (``t``,
    ``tracked``) and, over seeds 0 .. spread_trials - 1, the targets' RMS distance from the
    world centre (mean over the trials per sensing step, and per trial per round). The
    targets' paths are the same for every team, so they are read from one-robot "stay" runs."""
    params = dict(params)
    spread_trials = int(params.pop("spread_trials"))
    cfg = SimulationConfig.from_dict(params)
    one = simulate(cfg)
    spreads = []
    for s in range(spread_trials):
        probe = simulate(SimulationConfig.from_dict(
            {**params, "robots": 1, "planner": "stay", "seed": s}), record_paths=True)
        centre = np.array([cfg.world / 2, cfg.world / 2])
        spreads.append(np.sqrt(((probe.target_paths - centre) ** 2).sum(-1).mean(1)))
    spread = np.array(spreads)  # (trials, steps)
    S = cfg.steps_per_round
    rnd = np.array([spread[:, r * S + 1:(r + 1) * S + 1].mean(axis=1)
                    for r in range(cfg.rounds)]).T  # (trials, rounds) per-round mean
    return {"t": one.t.tolist(), "tracked": one.tracked.tolist(),
            "spread_mean": spread.mean(axis=0).tolist(), "round_spread": rnd.tolist()}


def fig5_params(base: Mapping[str, Any], robots: int, speed: float, spread_trials: int, *,
                seed: int = 0) -> dict[str, Any]:
    """The parameters of :func:`fig5_task`: the trials' ``base``, the team, the speed."""
    return {**base, "robots": robots, "max_target_speed": speed, "seed": seed,
            "spread_trials": spread_trials}


def fig5_from_rows(f4: Mapping[str, Any], rows: Sequence[Mapping[str, Any]],
                   extras: Mapping[float, Mapping[str, Any]], *, robots: int | None = None,
                   seed: int = 0) -> dict[str, Any]:
    """Fig. 5 at ``robots`` (default the largest team) from its trial ``rows`` (Fig. 4's, or
    :func:`fig5_sweeps`') and each speed's :func:`fig5_task` record (``extras``): one trial
    (``seed``) step by step, the per-round mean over trials with its CI, and the targets'
    spread over time."""
    k = robots or max(f4["robots"])
    out: dict[str, Any] = {"robots": k, "seed": seed, "speeds": {},
                           "rounds": len(rows[0]["tracked_by_round"]) if rows else None,
                           "trials": len(_select(rows, robots=k,
                                                 max_target_speed=f4["speeds"][0]))}
    for v in f4["speeds"]:
        sel = _select(rows, robots=k, max_target_speed=v)
        series = np.array([r["tracked_by_round"] for r in sel])  # (trials, rounds)
        ci = [mean_ci(series[:, r]) for r in range(series.shape[1])]
        ex = extras[v]
        rnd = np.array(ex["round_spread"])
        corr = [float(np.corrcoef(series[i], rnd[i])[0, 1]) for i in range(min(len(series), len(rnd)))
                if np.std(series[i]) > 0 and np.std(rnd[i]) > 0]
        out["speeds"][v] = {
            "one_trial_t": ex["t"], "one_trial_tracked": ex["tracked"],
            "round_mean": [c[0] for c in ci], "round_low": [c[1] for c in ci],
            "round_high": [c[2] for c in ci],
            "spread_t": ex["t"], "spread_mean": ex["spread_mean"],
            "first_vs_last": _first_last(sel),
            "spread_first_last": [float(rnd[:, 0].mean()), float(rnd[:, -1].mean())],
            "corr_tracked_spread": summary([{"c": c} for c in corr], "c") if corr else None,
        }
    return out


def fig5(f4: dict, *, robots: int | None = None, seed: int = 0,
         spread_trials: int | None = None) -> dict[str, Any]:
    """Fig. 5 from the Fig. 4 trials at ``robots`` (default the largest team), computed in
    this process (:func:`fig5_from_rows` with :func:`fig5_task` per speed)."""
    k = robots or max(f4["robots"])
    trials = f4["trials"] if spread_trials is None else spread_trials
    extras = {v: fig5_task(fig5_params(f4["base"], k, v, trials, seed=seed))
              for v in f4["speeds"]}
    return fig5_from_rows(f4, f4["rows"], extras, robots=robots, seed=seed)


# ---------------------------------------------------------------------------- planners
def planners_sweeps(*, methods: Sequence[str] = ("greedy", "ilp", "local-search", "random",
                                                   "stay"),
                    robots: Sequence[int] = (4, 8), speed: float = 0.5, trials: int = 20,
                    rounds: int = 50, targets: int = 50) -> dict[str, tuple[dict, dict, int]]:
    """The planners' sweep: every (robots, planner) at one speed."""
    base = {"rounds": rounds, "targets": targets, "max_target_speed": speed}
    return {"planners": (base, {"robots": list(robots), "planner": list(methods)}, trials)}


def planners_from_rows(rows: Mapping[str, list[dict[str, Any]]], *,
                       methods: Sequence[str] = ("greedy", "ilp", "local-search", "random",
                                                 "stay"),
                       robots: Sequence[int] = (4, 8), speed: float = 0.5, trials: int = 20,
                       rounds: int = 50, targets: int = 50) -> dict[str, Any]:
    """Each planner in the loop at the paper's setting: tracked, quality, planned objective and
    planner milliseconds per round (with the geometric mean and its interval on log time,
    :func:`positive_summary`), and the paired differences to greedy."""
    base = {"rounds": rounds, "targets": targets, "max_target_speed": speed}
    trials_ = rows["planners"]
    out = []
    for k in robots:
        ref = _select(trials_, robots=k, planner="greedy")
        for m in methods:
            sel = _select(trials_, robots=k, planner=m)
            for r in sel:
                r["planner_ms_per_round"] = 1e3 * float(r["planner_seconds"]) / rounds
            out.append({"robots": k, "planner": m,
                        "tracked": summary(sel, "mean_tracked"),
                        "quality": summary(sel, "mean_quality"),
                        "planned_objective": summary(sel, "mean_planned_objective"),
                        "planner_ms_per_round": positive_summary(sel, "planner_ms_per_round"),
                        "tracked_minus_greedy": paired(sel, ref, "mean_tracked") if ref else None,
                        "quality_minus_greedy": paired(sel, ref, "mean_quality") if ref else None})
    return {"base": base, "methods": list(methods), "robots": list(robots), "trials": trials,
            "points": out, "rows": trials_}


def planners(*, methods: Sequence[str] = ("greedy", "ilp", "local-search", "random", "stay"),
             robots: Sequence[int] = (4, 8), speed: float = 0.5, trials: int = 20,
             rounds: int = 50, targets: int = 50, store: Any, workers: int | None = None,
             scheduler: str | None = None, progress: bool = False) -> dict[str, Any]:
    """The planners in the loop (:func:`planners_from_rows` of :func:`planners_sweeps`, run)."""
    kw = dict(methods=methods, robots=robots, speed=speed, trials=trials, rounds=rounds,
              targets=targets)
    return planners_from_rows(_run(planners_sweeps(**kw), dict(
        store=store, workers=workers, scheduler=scheduler, progress=progress)), **kw)


# ---------------------------------------------------------------------------- altitude
#: The quality kinds of the free-altitude runs: the paper's, and the plain target count.
FREE_QUALITIES = ("inverse-min-distance", "binary-footprint")


def altitude_sweeps(*, altitudes: Sequence[float] = (2.0, 3.0, 3.5, 5.0, 7.0, 9.0),
                    robots: int = 8, speed: float = 0.5, trials: int = 20, rounds: int = 50,
                    targets: int = 50, climb: float = 0.5) -> dict[str, tuple[dict, dict, int]]:
    """Fixed altitudes (greedy), and robots starting at 3.5 m free to climb or descend at
    ``climb`` m/s between 1 and 9 m under each of :data:`FREE_QUALITIES`."""
    base = {"rounds": rounds, "targets": targets, "robots": robots, "max_target_speed": speed,
            "z_min": 1.0, "z_max": 9.0}
    free_base = {**base, "altitude": 3.5, "climb_rates": [-climb, 0.0, climb]}
    return {"altitude": (base, {"altitude": list(altitudes)}, trials),
            "altitude free": (free_base, {"quality": list(FREE_QUALITIES)}, trials)}


def altitude_from_rows(rows: Mapping[str, list[dict[str, Any]]], *,
                       altitudes: Sequence[float] = (2.0, 3.0, 3.5, 5.0, 7.0, 9.0),
                       robots: int = 8, speed: float = 0.5, trials: int = 20, rounds: int = 50,
                       targets: int = 50, climb: float = 0.5) -> dict[str, Any]:
    """Fixed altitudes: tracked and quality per tracked target; free altitude: tracked,
    quality per tracked target and the mean altitude flown, per quality kind."""
    sweeps = altitude_sweeps(altitudes=altitudes, robots=robots, speed=speed, trials=trials,
                             rounds=rounds, targets=targets, climb=climb)
    fixed_rows, free_rows = rows["altitude"], rows["altitude free"]
    fixed = []
    for z in altitudes:
        sel = _select(fixed_rows, altitude=z)
        fixed.append({"altitude": z, "footprint_radius": float(sel[0]["footprint_radius"]),
                      "tracked": summary(sel, "mean_tracked"),
                      "quality": summary(sel, "mean_quality"),
                      "quality_per_tracked": summary(sel, "mean_quality_per_tracked")})
    free = []
    for q in FREE_QUALITIES:
        sel = _select(free_rows, quality=q)
        free.append({"quality": q, "tracked": summary(sel, "mean_tracked"),
                     "quality_per_tracked": summary(sel, "mean_quality_per_tracked"),
                     "mean_altitude": summary(sel, "mean_altitude")})
    higher = paired(_select(free_rows, quality=FREE_QUALITIES[1]),
                    _select(free_rows, quality=FREE_QUALITIES[0]), "mean_altitude")
    return {"base": sweeps["altitude"][0], "altitudes": list(altitudes), "trials": trials,
            "fixed": fixed, "free": free, "free_higher": higher, "rows": fixed_rows + free_rows}


def altitude(*, altitudes: Sequence[float] = (2.0, 3.0, 3.5, 5.0, 7.0, 9.0), robots: int = 8,
             speed: float = 0.5, trials: int = 20, rounds: int = 50, targets: int = 50,
             climb: float = 0.5, store: Any, workers: int | None = None,
             scheduler: str | None = None, progress: bool = False) -> dict[str, Any]:
    """The altitude trade-off (:func:`altitude_from_rows` of :func:`altitude_sweeps`, run)."""
    kw = dict(altitudes=altitudes, robots=robots, speed=speed, trials=trials, rounds=rounds,
              targets=targets, climb=climb)
    return altitude_from_rows(_run(altitude_sweeps(**kw), dict(
        store=store, workers=workers, scheduler=scheduler, progress=progress)), **kw)


# ---------------------------------------------------------------------------- robustness
def _variants(motions: Sequence[str], estimators: Sequence[str]) -> list[dict[str, str]]:
    return [{"target_motion": m} for m in motions] + [{"estimator": e} for e in estimators]


def _variant_name(var: Mapping[str, Any]) -> str:
    return "robustness " + ", ".join(f"{k}={v}" for k, v in var.items())


def robustness_sweeps(*, motions: Sequence[str] = ("constant-velocity", "random-walk"),
                      estimators: Sequence[str] = ("kalman",), robots: Sequence[int] = (2, 8),
                      speeds: Sequence[float] = (0.25, 1.0), trials: int = 20, rounds: int = 50,
                      targets: int = 50) -> dict[str, tuple[dict, dict, int]]:
    """One sweep per variant: the other target models (moving-average filter) and the other
    estimators (paper targets), every (robots, max speed)."""
    return {_variant_name(var): ({"rounds": rounds, "targets": targets, **var},
                                 {"robots": list(robots), "max_target_speed": list(speeds)},
                                 trials)
            for var in _variants(motions, estimators)}


def robustness_from_rows(rows: Mapping[str, list[dict[str, Any]]], *,
                         motions: Sequence[str] = ("constant-velocity", "random-walk"),
                         estimators: Sequence[str] = ("kalman",), robots: Sequence[int] = (2, 8),
                         speeds: Sequence[float] = (0.25, 1.0), trials: int = 20,
                         rounds: int = 50, targets: int = 50) -> dict[str, Any]:
    """The claims "more robots, more tracked" and "faster, fewer" on families the simulator's
    defaults were not chosen on, as paired differences per variant."""
    out = []
    all_rows = []
    lo_k, hi_k, lo_v, hi_v = min(robots), max(robots), min(speeds), max(speeds)
    for var in _variants(motions, estimators):
        vr = rows[_variant_name(var)]
        all_rows += vr
        out.append({
            "variant": var,
            "tracked": {f"{k}@{v}": summary(_select(vr, robots=k, max_target_speed=v),
                                            "mean_tracked")
                        for k in robots for v in speeds},
            "more_robots": {v: paired(_select(vr, robots=hi_k, max_target_speed=v),
                                      _select(vr, robots=lo_k, max_target_speed=v),
                                      "mean_tracked") for v in speeds},
            "slower_targets": {k: paired(_select(vr, robots=k, max_target_speed=lo_v),
                                         _select(vr, robots=k, max_target_speed=hi_v),
                                         "mean_tracked") for k in robots},
            "first_minus_last": {v: _first_last(_select(vr, robots=hi_k, max_target_speed=v))
                                 for v in speeds},
        })
    return {"variants": out, "rows": all_rows, "rounds": rounds}


def robustness(*, motions: Sequence[str] = ("constant-velocity", "random-walk"),
               estimators: Sequence[str] = ("kalman",), robots: Sequence[int] = (2, 8),
               speeds: Sequence[float] = (0.25, 1.0), trials: int = 20, rounds: int = 50,
               targets: int = 50, store: Any, workers: int | None = None,
               scheduler: str | None = None, progress: bool = False) -> dict[str, Any]:
    """The claims on other target models and estimators (:func:`robustness_from_rows` of
    :func:`robustness_sweeps`, run)."""
    kw = dict(motions=motions, estimators=estimators, robots=robots, speeds=speeds,
              trials=trials, rounds=rounds, targets=targets)
    return robustness_from_rows(_run(robustness_sweeps(**kw), dict(
        store=store, workers=workers, scheduler=scheduler, progress=progress)), **kw)


def json_ready(x: Any) -> Any:
    """``x`` without its ``rows`` (every trial) and with NaN/inf as None: JSON-ready."""
    if isinstance(x, dict):
        return {str(k): json_ready(v) for k, v in x.items() if k != "rows"}
    if isinstance(x, (list, tuple)):
        return [json_ready(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


# ---------------------------------------------------------------------------- presets
#: Parameters of the full study (20 trials a point, the paper's 50 rounds): 1240 trials.
FULL: dict[str, Any] = {"trials": 20, "rounds": 50, "targets": 50, "robots": ROBOTS,
                        "speeds": SPEEDS,
                        "planners": ("greedy", "ilp", "local-search", "random", "stay"),
                        "planner_robots": (4, 8),
                        "altitudes": (2.0, 3.0, 3.5, 5.0, 7.0, 9.0),
                        "motions": ("constant-velocity", "random-walk"),
                        "estimators": ("kalman",), "robust_robots": (2, 8),
                        "robust_speeds": (0.25, 1.0), "fig5_rounds": None, "fig5_trials": None}
#: A quick run (seconds): 3 trials a point, 10 rounds, fewer grid points -- too few trials
#: for the paired intervals to settle every claim (the report says which are not decided);
#: Fig. 5 (the tracked count over a trial) gets the paper's 50 rounds and 5 trials, because
#: its claim is about how the count changes over those 100 s.
QUICK: dict[str, Any] = {"trials": 3, "rounds": 10, "targets": 50, "robots": (1, 2, 4, 8),
                         "speeds": (0.25, 1.0),
                         "planners": ("greedy", "ilp", "local-search", "random", "stay"),
                         "planner_robots": (8,), "altitudes": (2.0, 3.5, 9.0),
                         "motions": ("random-walk",), "estimators": (),
                         "robust_robots": (2, 8), "robust_speeds": (0.25, 1.0),
                         "fig5_rounds": 50, "fig5_trials": 5}


def _kw(p: Mapping[str, Any]) -> dict[str, Any]:
    return dict(trials=p["trials"], rounds=p["rounds"], targets=p["targets"])


def study_sweeps(params: Mapping[str, Any]) -> dict[str, tuple[dict, dict, int]]:
    """Every sweep of the study at ``params`` (a preset, or a dict with the same keys)."""
    p = dict(params)
    kw = _kw(p)
    f4 = fig4_sweeps(robots=p["robots"], speeds=p["speeds"], **kw)
    f4_base = f4["fig4"][0]
    return {**f4,
            **fig5_sweeps({"robots": list(p["robots"]), "speeds": list(p["speeds"]),
                           "base": f4_base, "trials": p["trials"]},
                          rounds=p.get("fig5_rounds"), trials=p.get("fig5_trials")),
            **planners_sweeps(methods=p["planners"], robots=p["planner_robots"], **kw),
            **altitude_sweeps(altitudes=p["altitudes"], **kw),
            **robustness_sweeps(motions=p["motions"], estimators=p["estimators"],
                                robots=p["robust_robots"], speeds=p["robust_speeds"], **kw)}


def fig5_jobs_params(params: Mapping[str, Any]) -> dict[float, dict[str, Any]]:
    """:func:`fig5_task`'s parameters per speed at ``params``: the largest team, on Fig. 5's
    own trials (:func:`fig5_sweeps`) or Fig. 4's."""
    sweeps = study_sweeps(params)
    base, grid, trials = sweeps.get("fig5", sweeps["fig4"])
    k = max(params["robots"])
    return {v: fig5_params(base, k, v, trials) for v in params["speeds"]}


def study_from_rows(params: Mapping[str, Any], rows: Mapping[str, list[dict[str, Any]]],
                    extras: Mapping[float, Mapping[str, Any]]) -> dict[str, Any]:
    """The study's summaries from every sweep's ``rows`` (:func:`study_sweeps`' names) and
    Fig. 5's :func:`fig5_task` records per speed (``extras``)."""
    p = dict(params)
    kw = _kw(p)
    f4 = fig4_from_rows(rows, robots=p["robots"], speeds=p["speeds"], **kw)
    f5 = fig5_from_rows(f4, rows.get("fig5", f4["rows"]), extras)
    if "fig5" in rows:
        f5["rows"] = rows["fig5"]
    return {"fig4": f4, "fig5": f5,
            "planners": planners_from_rows(rows, methods=p["planners"],
                                           robots=p["planner_robots"], **kw),
            "altitude": altitude_from_rows(rows, altitudes=p["altitudes"], **kw),
            "robustness": robustness_from_rows(rows, motions=p["motions"],
                                               estimators=p["estimators"],
                                               robots=p["robust_robots"],
                                               speeds=p["robust_speeds"], **kw),
            "params": {k: list(v) if isinstance(v, tuple) else v for k, v in p.items()}}


def run_study(params: dict[str, Any], *, store: Any, workers: int | None = None,
              scheduler: str | None = None, progress: bool = False) -> dict[str, Any]:
    """Every study at ``params`` (a preset, or one with the same keys), run here; returns
    ``{"fig4", "fig5", "planners", "altitude", "robustness", "seconds", "params"}``."""
    t0 = time.perf_counter()
    p = {"fig5_rounds": None, "fig5_trials": None, **params}
    rows = _run(study_sweeps(p), dict(store=store, workers=workers, scheduler=scheduler,
                                      progress=progress))
    extras = {v: fig5_task(q) for v, q in fig5_jobs_params(p).items()}
    study = study_from_rows(p, rows, extras)
    study["seconds"] = time.perf_counter() - t0
    return study


def trial_table(study: dict[str, Any]) -> list[dict[str, Any]]:
    """One row per trial of every study: its grid coordinates and :data:`SCALARS`."""
    table = []
    for name in ("fig4", "fig5", "planners", "altitude", "robustness"):
        for r in study[name].get("rows", []) if name == "fig5" else study[name]["rows"]:
            row = {"study": name}
            row.update({k: r.get(k) for k in ("robots", "max_target_speed", "planner",
                                               "altitude", "quality", "target_motion",
                                               "estimator", "climb_rates", "trial", "seed")})
            row.update({k: r.get(k) for k in SCALARS})
            table.append(row)
    return table


# ---------------------------------------------------------------------------- moved names
#: Names that moved to :mod:`mgc.report.simulation` (the report's Simulation section).
_MOVED = {"claims": "claims", "plot_fig4": "plot_fig4", "plot_fig5": "plot_fig5",
          "plot_planners": "plot_planners", "plot_altitude": "plot_altitude",
          "markdown": "markdown", "write_simulation_section": "write_simulation_section",
          "FIGURES": "FIGURES", "_verdict": "verdict", "_significant": "significant",
          "_json_ready": None}


def __getattr__(name: str) -> Any:
    if name in _MOVED:
        if _MOVED[name] is None:
            return json_ready
        warnings.warn(f"mgc.sim.study.{name} moved to mgc.report.simulation.{_MOVED[name]}; "
                      "the old name goes in the next release", DeprecationWarning, stacklevel=2)
        return getattr(importlib.import_module("mgc.report.simulation"), _MOVED[name])
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
