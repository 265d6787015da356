"""Section VI reproduced with the simulator, and what the paper did not ask: the study
behind the report's Simulation section (``mgc reproduce``) and
``analysis/simulation_study.py``.

Every trial runs through the sweep machinery (:mod:`mgc.sim.sweep` on :mod:`mgc.studies`:
local worker processes or a Dask cluster, an SQLite store so a rerun resumes), with trial t
of every grid point on seed t: the same target paths for every team size, speed scale and
planner (common random numbers), so differences between grid points are paired and their
confidence intervals are paired-t intervals over the trials.

* :func:`fig4` -- Fig. 4(a) targets tracked (of 50) and Fig. 4(b) quality vs 1-8 robots, for
  maximum target speeds 0.25-1.0 m/s;
* :func:`fig5` -- Fig. 5: tracked over time in one trial, the mean over trials, and the
  targets' spread;
* :func:`planners` -- the exact planner (ilp) in the loop against greedy, local search and the
  random and stay baselines: tracked, quality, planner seconds;
* :func:`altitude` -- the altitude trade-off: fixed altitudes (more targets, each seen worse)
  and a planner free to climb and descend;
* :func:`robustness` -- the qualitative claims under the other target models and the Kalman
  filter;
* :func:`claims` -- whether each qualitative claim of the paper held, with the numbers;
* :func:`plot_fig4`, :func:`plot_fig5`, :func:`plot_planners`, :func:`plot_altitude` -- the
  figures, through :mod:`mgc.plotting`; :func:`markdown` -- the tables;
* :func:`run_study` -- all of it at a preset (:data:`QUICK`, :data:`FULL`), and
  :func:`write_simulation_section` -- the figures and tables of the report's section.

This module is analysis on top of the simulator: :func:`mgc.sim.sweep.simulator_version`
does not hash it, so editing the study recomputes no trial.
"""

from __future__ import annotations

import json
import math
import time
from pathlib import Path
from typing import Any, Sequence

import numpy as np

__all__ = ["SPEEDS", "ROBOTS", "SCALARS", "QUICK", "FULL", "run_grid", "summary", "paired",
           "fig4", "fig5", "planners", "altitude", "robustness", "claims", "plot_fig4",
           "plot_fig5", "plot_planners", "plot_altitude", "markdown", "json_ready",
           "trial_table", "run_study", "write_simulation_section", "FIGURES"]

SPEEDS = (0.25, 0.5, 0.75, 1.0)
ROBOTS = tuple(range(1, 9))

#: Scalar metrics kept per trial in the tidy table.
SCALARS = ("mean_tracked", "mean_held", "mean_quality", "mean_quality_per_tracked",
           "first_round_tracked", "last_round_tracked", "mean_planned_objective",
           "mean_realised_objective", "mean_altitude", "planner_seconds", "wall_seconds",
           "footprint_radius")


# ---------------------------------------------------------------------------- running
def run_grid(base: dict, grid: dict, trials: int, *, store: Any, workers: int | None,
             scheduler: str | None = None, progress: bool = False) -> list[dict[str, Any]]:
    """Tidy rows of every trial of ``base`` x ``grid`` (``trials`` seeds from 0), through
    :func:`mgc.sim.sweep.run_sweep`; errors are raised, never averaged."""
    from mgc.sim.sweep import Sweep, run_sweep

    sweep = Sweep.from_dict({"trials": trials, "seed": 0, "base": base, "grid": grid})
    report = run_sweep(sweep, store=store, workers=workers, scheduler=scheduler,
                       progress=progress)
    bad = [r for r in report.rows if r["status"] != "ok"]
    if bad:
        raise RuntimeError(f"{len(bad)} trials failed, e.g. {bad[0]['error']}")
    for r in report.rows:
        r["tracked_by_round"] = json.loads(r["tracked_by_round"])
        r["quality_by_round"] = json.loads(r["quality_by_round"])
        r.update({k: v for k, v in base.items() if k not in r})
    return report.rows


def _select(rows, **where):
    return [r for r in rows if all(r.get(k) == v for k, v in where.items())]


def _by_seed(rows, metric):
    return {r["seed"]: float(r[metric]) for r in rows}


def summary(rows, metric: str) -> dict[str, float]:
    """Mean and 95% CI of ``metric`` over ``rows``."""
    from mgc.sim.sweep import mean_ci

    m, lo, hi = mean_ci([float(r[metric]) for r in rows])
    return {"mean": m, "low": lo, "high": hi, "n": len(rows)}


def paired(a_rows, b_rows, metric: str) -> dict[str, float]:
    """Mean and 95% CI of ``metric(a) - metric(b)`` over the seeds both have (paired)."""
    from mgc.sim.sweep import mean_ci

    a, b = _by_seed(a_rows, metric), _by_seed(b_rows, metric)
    seeds = sorted(set(a) & set(b))
    m, lo, hi = mean_ci([a[s] - b[s] for s in seeds])
    return {"mean": m, "low": lo, "high": hi, "n": len(seeds)}


def _significant(d: dict) -> int:
    """+1 when the CI is above 0, -1 below, 0 when it contains 0."""
    return 1 if d["low"] > 0 else (-1 if d["high"] < 0 else 0)


def _verdict(signs: Sequence[int], *, also: bool = True, against: Sequence[int] = ()) -> bool | None:
    """A claim's verdict from the significance (+1 for the claim, -1 against, 0 open) of
    each comparison it rests on (``signs``) and of comparisons that can only refute it
    (``against``): True when every one of ``signs`` is significant for it (and ``also``),
    False when any comparison is significant against it, None (undecided) otherwise: too
    few trials for the intervals to settle are not evidence against a claim."""
    signs = list(signs)
    if any(x < 0 for x in signs) or any(x < 0 for x in against):
        return False
    return True if also and all(x > 0 for x in signs) else None


# ---------------------------------------------------------------------------- studies
def fig4(*, robots: Sequence[int] = ROBOTS, speeds: Sequence[float] = SPEEDS, trials: int = 20,
         rounds: int = 50, targets: int = 50, store: Any, workers: int | None = None,
         scheduler: str | None = None, progress: bool = False) -> dict[str, Any]:
    """Fig. 4(a) and 4(b): mean tracked and quality per (robots, max speed), greedy."""
    base = {"rounds": rounds, "targets": targets, "planner": "greedy"}
    rows = run_grid(base, {"robots": list(robots), "max_target_speed": list(speeds)}, trials,
                    store=store, workers=workers, scheduler=scheduler, progress=progress)
    points = []
    for v in speeds:
        for k in robots:
            sel = _select(rows, robots=k, max_target_speed=v)
            points.append({"robots": k, "max_target_speed": v,
                           "tracked": summary(sel, "mean_tracked"),
                           "quality": summary(sel, "mean_quality"),
                           "quality_per_tracked": summary(sel, "mean_quality_per_tracked")})
    return {"base": base, "robots": list(robots), "speeds": list(speeds), "trials": trials,
            "points": points, "rows": rows}


def fig5(f4: dict, *, robots: int | None = None, seed: int = 0,
         spread_trials: int | None = None) -> dict[str, Any]:
    """Fig. 5 from the Fig. 4 trials at ``robots`` (default the largest team): one trial
    (``seed``) step by step, the per-round mean over trials with its CI, and the targets'
    RMS distance from the world centre over time (the targets' paths are the same for every
    team, so they are read from a one-robot "stay" run)."""
    from mgc.sim.config import SimulationConfig
    from mgc.sim.simulation import simulate
    from mgc.sim.sweep import mean_ci

    k = robots or max(f4["robots"])
    base = f4["base"]
    out: dict[str, Any] = {"robots": k, "seed": seed, "speeds": {}}
    trials = f4["trials"] if spread_trials is None else spread_trials
    for v in f4["speeds"]:
        cfg = SimulationConfig.from_dict({**base, "robots": k, "max_target_speed": v,
                                          "seed": seed})
        one = simulate(cfg)
        sel = _select(f4["rows"], robots=k, max_target_speed=v)
        series = np.array([r["tracked_by_round"] for r in sel])  # (trials, rounds)
        ci = [mean_ci(series[:, r]) for r in range(series.shape[1])]
        spreads = []
        for s in range(trials):
            probe = simulate(SimulationConfig.from_dict(
                {**base, "robots": 1, "planner": "stay", "max_target_speed": v, "seed": s}),
                record_paths=True)
            centre = np.array([cfg.world / 2, cfg.world / 2])
            spreads.append(np.sqrt(((probe.target_paths - centre) ** 2).sum(-1).mean(1)))
        spread = np.array(spreads)  # (trials, steps)
        S = cfg.steps_per_round
        rnd = np.array([spread[:, r * S + 1:(r + 1) * S + 1].mean(axis=1)
                        for r in range(cfg.rounds)]).T  # (trials, rounds) per-round mean
        corr = [float(np.corrcoef(series[i], rnd[i])[0, 1]) for i in range(min(len(series), len(rnd)))
                if np.std(series[i]) > 0 and np.std(rnd[i]) > 0]
        out["speeds"][v] = {
            "one_trial_t": one.t.tolist(), "one_trial_tracked": one.tracked.tolist(),
            "round_mean": [c[0] for c in ci], "round_low": [c[1] for c in ci],
            "round_high": [c[2] for c in ci],
            "spread_t": one.t.tolist(), "spread_mean": spread.mean(axis=0).tolist(),
            "first_vs_last": paired([{"seed": r["seed"], "x": r["tracked_by_round"][0]} for r in sel],
                                    [{"seed": r["seed"], "x": r["tracked_by_round"][-1]} for r in sel],
                                    "x"),
            "spread_first_last": [float(rnd[:, 0].mean()), float(rnd[:, -1].mean())],
            "corr_tracked_spread": summary([{"c": c} for c in corr], "c") if corr else None,
        }
    return out


def planners(*, methods: Sequence[str] = ("greedy", "ilp", "local-search", "random", "stay"),
             robots: Sequence[int] = (4, 8), speed: float = 0.5, trials: int = 20,
             rounds: int = 50, targets: int = 50, store: Any, workers: int | None = None,
             scheduler: str | None = None, progress: bool = False) -> dict[str, Any]:
    """Each planner in the loop at the paper's setting: tracked, quality, planned objective and
    planner seconds per round, and the paired differences to greedy."""
    base = {"rounds": rounds, "targets": targets, "max_target_speed": speed}
    rows = run_grid(base, {"robots": list(robots), "planner": list(methods)}, trials,
                    store=store, workers=workers, scheduler=scheduler, progress=progress)
    out = []
    for k in robots:
        ref = _select(rows, robots=k, planner="greedy")
        for m in methods:
            sel = _select(rows, robots=k, planner=m)
            for r in sel:
                r["planner_ms_per_round"] = 1e3 * float(r["planner_seconds"]) / rounds
            out.append({"robots": k, "planner": m,
                        "tracked": summary(sel, "mean_tracked"),
                        "quality": summary(sel, "mean_quality"),
                        "planned_objective": summary(sel, "mean_planned_objective"),
                        "planner_ms_per_round": summary(sel, "planner_ms_per_round"),
                        "tracked_minus_greedy": paired(sel, ref, "mean_tracked") if ref else None,
                        "quality_minus_greedy": paired(sel, ref, "mean_quality") if ref else None})
    return {"base": base, "methods": list(methods), "robots": list(robots), "trials": trials,
            "points": out, "rows": rows}


def altitude(*, altitudes: Sequence[float] = (2.0, 3.0, 3.5, 5.0, 7.0, 9.0), robots: int = 8,
             speed: float = 0.5, trials: int = 20, rounds: int = 50, targets: int = 50,
             climb: float = 0.5, store: Any, workers: int | None = None,
             scheduler: str | None = None, progress: bool = False) -> dict[str, Any]:
    """Fixed altitudes (greedy): tracked and quality per tracked target; then robots starting
    at 3.5 m free to climb or descend at ``climb`` m/s between 1 and 9 m, for each quality
    kind (the paper's inverse minimum distance, and the binary count)."""
    base = {"rounds": rounds, "targets": targets, "robots": robots, "max_target_speed": speed,
            "z_min": 1.0, "z_max": 9.0}
    rows = run_grid(base, {"altitude": list(altitudes)}, trials, store=store, workers=workers,
                    scheduler=scheduler, progress=progress)
    fixed = []
    for z in altitudes:
        sel = _select(rows, altitude=z)
        fixed.append({"altitude": z, "footprint_radius": float(sel[0]["footprint_radius"]),
                      "tracked": summary(sel, "mean_tracked"),
                      "quality": summary(sel, "mean_quality"),
                      "quality_per_tracked": summary(sel, "mean_quality_per_tracked")})
    free_base = {**base, "altitude": 3.5, "climb_rates": [-climb, 0.0, climb]}
    free_rows = run_grid(free_base, {"quality": ["inverse-min-distance", "binary-footprint"]},
                         trials, store=store, workers=workers, scheduler=scheduler,
                         progress=progress)
    free = []
    for q in ("inverse-min-distance", "binary-footprint"):
        sel = _select(free_rows, quality=q)
        free.append({"quality": q, "tracked": summary(sel, "mean_tracked"),
                     "quality_per_tracked": summary(sel, "mean_quality_per_tracked"),
                     "mean_altitude": summary(sel, "mean_altitude")})
    return {"base": base, "altitudes": list(altitudes), "trials": trials, "fixed": fixed,
            "free": free, "rows": rows + free_rows}


def robustness(*, motions: Sequence[str] = ("constant-velocity", "random-walk"),
               estimators: Sequence[str] = ("kalman",), robots: Sequence[int] = (2, 8),
               speeds: Sequence[float] = (0.25, 1.0), trials: int = 20, rounds: int = 50,
               targets: int = 50, store: Any, workers: int | None = None,
               scheduler: str | None = None, progress: bool = False) -> dict[str, Any]:
    """The claims "more robots, more tracked" and "faster, fewer" on families the simulator's
    defaults were not chosen on: the other target models (moving-average filter) and the
    Kalman filter (paper targets)."""
    variants = [{"target_motion": m} for m in motions] + [{"estimator": e} for e in estimators]
    out = []
    all_rows = []
    for var in variants:
        base = {"rounds": rounds, "targets": targets, **var}
        rows = run_grid(base, {"robots": list(robots), "max_target_speed": list(speeds)}, trials,
                        store=store, workers=workers, scheduler=scheduler, progress=progress)
        all_rows += rows
        lo_k, hi_k, lo_v, hi_v = min(robots), max(robots), min(speeds), max(speeds)
        out.append({
            "variant": var,
            "tracked": {f"{k}@{v}": summary(_select(rows, robots=k, max_target_speed=v),
                                            "mean_tracked")
                        for k in robots for v in speeds},
            "more_robots": {v: paired(_select(rows, robots=hi_k, max_target_speed=v),
                                      _select(rows, robots=lo_k, max_target_speed=v),
                                      "mean_tracked") for v in speeds},
            "slower_targets": {k: paired(_select(rows, robots=k, max_target_speed=lo_v),
                                         _select(rows, robots=k, max_target_speed=hi_v),
                                         "mean_tracked") for k in robots},
            "first_minus_last": {v: paired(
                [{"seed": r["seed"], "x": r["tracked_by_round"][0]}
                 for r in _select(rows, robots=hi_k, max_target_speed=v)],
                [{"seed": r["seed"], "x": r["tracked_by_round"][-1]}
                 for r in _select(rows, robots=hi_k, max_target_speed=v)], "x")
                for v in speeds},
        })
    return {"variants": out, "rows": all_rows}


# ---------------------------------------------------------------------------- claims
def claims(f4: dict, f5: dict, pl: dict | None = None, alt: dict | None = None,
           rob: dict | None = None) -> list[dict[str, Any]]:
    """Each qualitative claim, whether it held, and the numbers behind the verdict:
    ``held`` is True (every paired 95% interval it rests on is on the claimed side of 0),
    False (one is on the other side, or a mean goes the wrong way where no interval is
    taken) or None (undecided: some interval still contains 0)."""
    rows, ks, vs = f4["rows"], f4["robots"], f4["speeds"]
    out = []

    def trials_at(k, v):
        return _select(rows, robots=k, max_target_speed=v)

    for metric, label in (("mean_tracked", "tracked"), ("mean_quality", "quality")):
        steps = [paired(trials_at(k2, v), trials_at(k1, v), metric)
                 for v in vs for k1, k2 in zip(ks[:-1], ks[1:])]
        ends = {v: paired(trials_at(max(ks), v), trials_at(min(ks), v), metric) for v in vs}
        positive = sum(d["mean"] > 0 for d in steps)
        sig = sum(_significant(d) > 0 for d in steps)
        held = _verdict([_significant(d) for d in ends.values()], also=positive == len(steps),
                        against=[_significant(d) for d in steps])
        out.append({
            "claim": f"more robots track more ({label}, Fig. 4({'a' if label == 'tracked' else 'b'}))",
            "held": held,
            "evidence": (f"{positive}/{len(steps)} added-robot steps raise the mean {label} "
                         f"({sig} significant at 95%); {max(ks)} vs {min(ks)} robots: " + ", ".join(
                             f"v={v:g}: +{d['mean']:.3g} [{d['low']:.3g}, {d['high']:.3g}]"
                             for v, d in ends.items())),
        })
    if len(vs) > 1:
        steps = [paired(trials_at(k, v1), trials_at(k, v2), "mean_tracked")
                 for k in ks for v1, v2 in zip(vs[:-1], vs[1:])]
        ends = {k: paired(trials_at(k, min(vs)), trials_at(k, max(vs)), "mean_tracked") for k in ks}
        positive = sum(d["mean"] > 0 for d in steps)
        sig_ends = sum(_significant(d) > 0 for d in ends.values())
        out.append({
            "claim": "faster targets: fewer tracked (Fig. 4(a))",
            "held": _verdict([_significant(d) for d in ends.values()], also=positive == len(steps),
                             against=[_significant(d) for d in steps]),
            "evidence": (f"{positive}/{len(steps)} speed increases lower the mean tracked; "
                         f"v={min(vs):g} minus v={max(vs):g} m/s significant for "
                         f"{sig_ends}/{len(ends)} team sizes: " + ", ".join(
                             f"k={k}: {d['mean']:+.3g} [{d['low']:.3g}, {d['high']:.3g}]"
                             for k, d in ends.items())),
        })
    drops = {v: s["first_vs_last"] for v, s in f5["speeds"].items()}
    spread_up = all(s["spread_first_last"][1] > s["spread_first_last"][0]
                    for s in f5["speeds"].values())
    out.append({
        "claim": f"the tracked count falls as the targets spread (Fig. 5, {f5['robots']} robots)",
        "held": _verdict([_significant(d) for d in drops.values()], also=spread_up),
        "evidence": "first minus last round tracked: " + ", ".join(
            f"v={v:g}: {d['mean']:+.3g} [{d['low']:.3g}, {d['high']:.3g}] (spread "
            f"{f5['speeds'][v]['spread_first_last'][0]:.2f} -> "
            f"{f5['speeds'][v]['spread_first_last'][1]:.2f} m)" for v, d in drops.items()),
    })
    if pl is not None:
        for p in pl["points"]:
            if p["planner"] == "ilp" and p["tracked_minus_greedy"] is not None:
                d, g = p["tracked_minus_greedy"], next(
                    q for q in pl["points"] if q["robots"] == p["robots"] and q["planner"] == "greedy")
                out.append({
                    "claim": f"(new) the exact planner tracks more than greedy ({p['robots']} robots)",
                    "held": _verdict([_significant(d)]),
                    "evidence": (f"ilp minus greedy tracked {d['mean']:+.3g} "
                                 f"[{d['low']:.3g}, {d['high']:.3g}]; planner "
                                 f"{p['planner_ms_per_round']['mean']:.3g} vs "
                                 f"{g['planner_ms_per_round']['mean']:.3g} ms per round"),
                })
        for base_name in ("random", "stay"):
            for p in pl["points"]:
                if p["planner"] == base_name:
                    d = p["tracked_minus_greedy"]
                    out.append({
                        "claim": f"(new) greedy tracks more than {base_name} ({p['robots']} robots)",
                        "held": _verdict([-_significant(d)]),
                        "evidence": f"greedy minus {base_name}: {-d['mean']:+.3g} "
                                    f"[{-d['high']:.3g}, {-d['low']:.3g}]",
                    })
    if alt is not None:
        fx = alt["fixed"]
        tr = [f["tracked"]["mean"] for f in fx]
        qp = [f["quality_per_tracked"]["mean"] for f in fx]
        out.append({
            "claim": "(Sec. III/VII) higher: more targets in view",
            "held": all(b > a for a, b in zip(tr[:-1], tr[1:])),
            "evidence": ", ".join(f"{f['altitude']:g} m: {f['tracked']['mean']:.2f}" for f in fx),
        })
        out.append({
            "claim": "(Sec. III/VII) higher: each target seen worse",
            "held": all(b < a for a, b in zip(qp[:-1], qp[1:])),
            "evidence": ", ".join(f"{f['altitude']:g} m: {f['quality_per_tracked']['mean']:.3f} 1/m"
                                  for f in fx),
        })
    if rob is not None:
        for var in rob["variants"]:
            name = ", ".join(f"{k}={v}" for k, v in var["variant"].items())
            for what, key, fmt in (("more robots track more", "more_robots", "v={:g}"),
                                   ("faster targets, fewer tracked", "slower_targets", "k={}"),
                                   ("the tracked count falls over the trial", "first_minus_last",
                                    "v={:g}")):
                ds = var[key]
                out.append({
                    "claim": f"(robustness, {name}) {what}",
                    "held": _verdict([_significant(d) for d in ds.values()]),
                    "evidence": ", ".join(f"{fmt.format(x)}: {d['mean']:+.3g} [{d['low']:.3g}, "
                                          f"{d['high']:.3g}]" for x, d in ds.items()),
                })
    return out


# ---------------------------------------------------------------------------- figures
def plot_fig4(f4: dict, path: Path, *, dpi: float | None = None) -> Path:
    from mgc.plotting import axis_labels, color, figure, legend, marker

    pts = f4["points"]
    caption = (f"Mean over {f4['trials']} trials per point (95% CI bars) of {f4['base']['rounds']}"
               f" rounds of 2 s, greedy, {f4['base']['targets']} targets, 20 m world, 3.5 m "
               "altitude. (b) is Q(t) = sum_i max_j 1/d_ij, averaged over the sensing steps.")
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
        axis_labels(b, "robots (count)", "quality Q (1/m)")
        a.set_title("(a) targets in view")
        b.set_title("(b) total quality")
        legend(a, loc="upper left")
    return path


def plot_fig5(f5: dict, path: Path, *, dpi: float | None = None) -> Path:
    from mgc.plotting import axis_labels, color, figure, legend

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
    from mgc.plotting import axis_labels, color, figure, legend

    caption = (f"{pl['trials']} trials per bar (95% CI), max target speed "
               f"{pl['base']['max_target_speed']:g} m/s; planner time is per round, after warm-up.")
    methods = pl["methods"]
    with figure(path, width="page", ncols=2, aspect=0.7, dpi=dpi, caption=caption,
                title="Planners in the loop") as (fig, (a, b)):
        width = 0.8 / len(methods)
        for i, m in enumerate(methods):
            for ax, key in ((a, "tracked"), (b, "planner_ms_per_round")):
                sel = [p for p in pl["points"] if p["planner"] == m]
                x = np.arange(len(sel)) + (i - (len(methods) - 1) / 2) * width
                y = np.array([p[key]["mean"] for p in sel])
                err = np.array([[p[key]["mean"] - p[key]["low"], p[key]["high"] - p[key]["mean"]]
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
    from mgc.plotting import axis_labels, color, figure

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


# ---------------------------------------------------------------------------- report
def _ci(d: dict, fmt: str = ".2f") -> str:
    return f"{d['mean']:{fmt}} [{d['low']:{fmt}}, {d['high']:{fmt}}]"


def markdown(f4, f5, pl, alt, rob, cl, seconds: float, command: str) -> str:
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
             "## The paper's claims", "", "| claim | held? | evidence |", "|---|---|---|"]
    for c in cl:
        verdict = {True: "**yes**", False: "**no**", None: "undecided"}[c["held"]]
        lines.append(f"| {c['claim']} | {verdict} | {c['evidence']} |")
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
    lines += ["", f"## Fig. 5: {f5['robots']} robots over time", "",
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
        lines += ["", f"## Planners in the loop (max speed {pl['base']['max_target_speed']:g} m/s)", "",
                  "| robots | planner | tracked | minus greedy (paired) | quality Q | "
                  "planned objective | planner ms / round |", "|---|---|---|---|---|---|---|"]
        for p in pl["points"]:
            d = p["tracked_minus_greedy"]
            lines.append(f"| {p['robots']} | {p['planner']} | {_ci(p['tracked'])} | "
                         f"{_ci(d, '+.2f') if d else '-'} | {_ci(p['quality'], '.3f')} | "
                         f"{p['planned_objective']['mean']:.3f} | "
                         f"{_ci(p['planner_ms_per_round'], '.3g')} |")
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


def json_ready(x: Any) -> Any:
    """``x`` without its ``rows`` (every trial) and with NaN/inf as None: JSON-ready."""
    if isinstance(x, dict):
        return {str(k): json_ready(v) for k, v in x.items() if k != "rows"}
    if isinstance(x, (list, tuple)):
        return [json_ready(v) for v in x]
    if isinstance(x, float) and not math.isfinite(x):
        return None
    return x


_json_ready = json_ready  # the name the analysis script and its tests used


# ---------------------------------------------------------------------------- presets
#: Parameters of the full study (20 trials a point, the paper's 50 rounds): 1240 trials.
FULL: dict[str, Any] = {"trials": 20, "rounds": 50, "targets": 50, "robots": ROBOTS,
                        "speeds": SPEEDS,
                        "planners": ("greedy", "ilp", "local-search", "random", "stay"),
                        "planner_robots": (4, 8),
                        "altitudes": (2.0, 3.0, 3.5, 5.0, 7.0, 9.0),
                        "motions": ("constant-velocity", "random-walk"),
                        "estimators": ("kalman",), "robust_robots": (2, 8),
                        "robust_speeds": (0.25, 1.0)}
#: A quick run (seconds): 3 trials a point, 10 rounds, fewer grid points. Too few trials for
#: the paired intervals to settle every claim: the section says so.
QUICK: dict[str, Any] = {"trials": 3, "rounds": 10, "targets": 50, "robots": (1, 2, 4, 8),
                         "speeds": (0.25, 1.0),
                         "planners": ("greedy", "ilp", "local-search", "random", "stay"),
                         "planner_robots": (8,), "altitudes": (2.0, 3.5, 9.0),
                         "motions": ("random-walk",), "estimators": (),
                         "robust_robots": (2, 8), "robust_speeds": (0.25, 1.0)}

#: Figure stems :func:`write_simulation_section` writes.
FIGURES = ("sim_fig4", "sim_fig5", "sim_planners", "sim_altitude")


def run_study(params: dict[str, Any], *, store: Any, workers: int | None = None,
              scheduler: str | None = None, progress: bool = False) -> dict[str, Any]:
    """Every study at ``params`` (a preset, or one with the same keys); returns
    ``{"fig4", "fig5", "planners", "altitude", "robustness", "claims", "seconds",
    "params"}``."""
    t0 = time.perf_counter()
    p = dict(params)
    kw = dict(trials=p["trials"], rounds=p["rounds"], targets=p["targets"], store=store,
              workers=workers, scheduler=scheduler, progress=progress)
    f4 = fig4(robots=p["robots"], speeds=p["speeds"], **kw)
    f5 = fig5(f4)
    pl = planners(methods=p["planners"], robots=p["planner_robots"], **kw)
    alt = altitude(altitudes=p["altitudes"], **kw)
    rob = robustness(motions=p["motions"], estimators=p["estimators"],
                     robots=p["robust_robots"], speeds=p["robust_speeds"], **kw)
    cl = claims(f4, f5, pl, alt, rob)
    return {"fig4": f4, "fig5": f5, "planners": pl, "altitude": alt, "robustness": rob,
            "claims": cl, "seconds": time.perf_counter() - t0,
            "params": {k: list(v) if isinstance(v, tuple) else v for k, v in p.items()}}


def trial_table(study: dict[str, Any]) -> list[dict[str, Any]]:
    """One row per trial of every study: its grid coordinates and :data:`SCALARS`."""
    table = []
    for name in ("fig4", "planners", "altitude", "robustness"):
        for r in study[name]["rows"]:
            row = {"study": name}
            row.update({k: r.get(k) for k in ("robots", "max_target_speed", "planner",
                                               "altitude", "quality", "target_motion",
                                               "estimator", "climb_rates", "trial", "seed")})
            row.update({k: r.get(k) for k in SCALARS})
            table.append(row)
    return table


def write_simulation_section(out_dir: str | Path, *, quick: bool = True,
                             params: dict[str, Any] | None = None, store: Any,
                             workers: int | None = None, scheduler: str | None = None,
                             formats: Sequence[str] = ("png", "svg"), dpi: float | None = None,
                             progress: bool = False, command: str = "mgc reproduce"
                             ) -> dict[str, Any]:
    """Run the study (``params``, default :data:`QUICK` or :data:`FULL`) and write into
    ``out_dir`` (which must exist) the figures of :data:`FIGURES` in each of ``formats``, the
    table ``sim_trials.csv`` (every trial) and ``sim_study.json``. Returns the file names,
    the claims, the markdown of the tables and the study."""
    from mgc.errors import InvalidArgumentError
    from mgc.files import write_text_atomic
    from mgc.plotting import check_path
    from mgc.studies.store import write_table

    out = Path(out_dir)
    if not out.is_dir():
        raise InvalidArgumentError("out_dir", str(out), "must be an existing folder")
    for fmt in formats:  # refuse a bad format before the work
        check_path(out / f"check.{fmt}", dpi=dpi)
    p = dict(params if params is not None else (QUICK if quick else FULL))
    study = run_study(p, store=store, workers=workers, scheduler=scheduler, progress=progress)
    figures = []
    for fmt in formats:
        for stem, plot, key in (("sim_fig4", plot_fig4, "fig4"), ("sim_fig5", plot_fig5, "fig5"),
                                ("sim_planners", plot_planners, "planners"),
                                ("sim_altitude", plot_altitude, "altitude")):
            figures.append(plot(study[key], out / f"{stem}.{fmt}", dpi=dpi).name)
    write_table(trial_table(study), out / "sim_trials.csv")
    md = markdown(study["fig4"], study["fig5"], study["planners"], study["altitude"],
                  study["robustness"], study["claims"], study["seconds"], command)
    write_text_atomic(out / "sim_study.json",
                      json.dumps(json_ready({"command": command, **study}), indent=1) + "\n")
    return {"figures": figures, "tables": ["sim_trials.csv", "sim_study.json"],
            "claims": study["claims"], "markdown": md, "study": study}
