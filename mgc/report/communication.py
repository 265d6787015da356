"""Communication: planning under a radio range -- the report's Communication section (a
:class:`Study`).

The paper assumes that "the robots can communicate amongst each other at all times"
(Tokekar, Isler and Franchi, IROS 2014, Section II) and names communication constraints as
future work. This study flies the paper's setting (8 robots, 50 targets up to 0.5 m/s,
rounds of 2 s; the full preset's trials are 30 rounds, :data:`FULL`) with the simulator's radios (:mod:`mgc.sim.communication`): robots hear each
other within a range of 0, 1, 2 and 5 footprint diameters (the disc footprint at the
start altitude: 2 x 2.02 m at 3.5 m) or always (``complete``: the infinite range). Each
robot keeps its own tracks from its own measurements and those its neighbours share
(:class:`~mgc.sim.estimators.PerRobot`) and plans with one of the decentralised methods of
:mod:`mgc.solvers.decentralised` over the round's network
(:class:`~mgc.sim.planners.DecentralisedPlanner`). The references are the central planners
of the paper's setting -- ``greedy`` (Algorithm 1) and ``ilp`` (the optimum of each round) on
the team's tracks -- which do not depend on the range. Trial t of every point is flown on
seed t (the same target paths everywhere), so differences are paired over the trials, with
95% Student-t intervals (:func:`mgc.sim.study.paired`).

Every trial is a study job (:func:`mgc.report.comm_trials.comm_task`: the trial's summary and, per round, the
planner's messages, communication rounds, the guarantee's graph parameter ``alpha`` and its
ratio ``1 / (1 + alpha)``, and the planning seconds per robot). The verdicts
(:func:`claims`):

* findings: with a range of twice the footprint diameter each decentralised method tracks
  within 5% of central greedy (the paired interval of ``tracked / greedy's - 1`` above
  -5%: held; below: not held); each tracks more when every robot hears every other than with
  no range at all; and the guarantee's graph parameter predicts the loss: over the
  (method, range) points, the mean ``alpha`` and the mean relative loss against central
  greedy are rank-correlated (Spearman's rho, one-sided p < 0.05; the points share seeds, so
  the p-value is a guide, not an exact test), over every point, without ``independent``
  (whose ``alpha`` is the team size at every range), and without range 0 too (where every
  method plans alone and all tie);
* a check: with every robot in range, ``distributed-greedy`` and ``cbba`` fly exactly central
  greedy's trials (their assignment is Algorithm 1's on the complete graph, and the robots'
  own tracks are then the team's).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from scipy.stats import spearmanr

from mgc.files import write_text_atomic
from mgc.plotting import axis_labels, color, figure, legend, marker
from mgc.report.comm_trials import SCALARS, comm_task
from mgc.report.document import CHECK, FINDING, KIND_NAMES, Claim, Figure, Output, Section, Table
from mgc.report.simulation import significant, verdict, write_study_json
from mgc.report.study import Study, StudyPlan, records
from mgc.sim import study as S
from mgc.sim.config import SimulationConfig
from mgc.sim.sweep import mean_ci, simulator_version
from mgc.solvers.decentralised import METHOD_NAMES
from mgc.studies import Store, run_jobs
from mgc.studies.jobs import Job
from mgc.studies.store import write_table

__all__ = ["QUICK", "FULL", "FIGURES", "TABLES", "CENTRAL", "WITHIN", "SCALARS", "comm_task",
           "trial_params", "range_label", "analyse_rows", "claims", "plot_range", "markdown",
           "CommunicationStudy", "STUDY", "study_document"]

#: The central planners (the paper's setting: the team's tracks, every robot heard).
CENTRAL = ("greedy", "ilp")

#: "Within 5% of central greedy": the relative shortfall the first finding allows.
WITHIN = 0.05

#: Parameters of the full study: 20 trials a point, ranges in footprint diameters (inf: every
#: robot hears every other), every decentralised method; trials of 30 rounds (60 s), not the
#: paper's 50: 640 trials of 50 rounds took about 3.5 s each on the shared 2-core machine
#: (load 8), over 20 minutes on 2 workers.
FULL: dict[str, Any] = {"trials": 20, "rounds": 30, "robots": 8, "targets": 50,
                        "max_target_speed": 0.5, "factors": (0.0, 1.0, 2.0, 5.0, math.inf),
                        "methods": METHOD_NAMES, "central": CENTRAL}
#: A quick run (seconds, small enough for the test suite): 2 trials of 3 rounds, 4 robots,
#: 20 targets -- too few for the intervals to settle (the claims say so).
QUICK: dict[str, Any] = {"trials": 2, "rounds": 3, "robots": 4, "targets": 20,
                         "max_target_speed": 0.5, "factors": (0.0, 1.0, 2.0, 5.0, math.inf),
                         "methods": METHOD_NAMES, "central": CENTRAL}

FIGURES = ("comm_range",)
TABLES = ("comm_trials.csv", "comm_study.json")

# ---------------------------------------------------------------------------- trials
def range_label(factor: float) -> str:
    """``"0"``, ``"2 d"`` ..., ``"inf"``: a range in footprint diameters d."""
    return "inf" if math.isinf(factor) else ("0" if factor == 0 else f"{factor:g} d")


def _base(p: Mapping[str, Any]) -> dict[str, Any]:
    return {"robots": p["robots"], "targets": p["targets"], "rounds": p["rounds"],
            "max_target_speed": p["max_target_speed"]}


def diameter(p: Mapping[str, Any]) -> float:
    """The footprint diameter (m) of the preset's robots at their start altitude."""
    return 2.0 * SimulationConfig.from_dict(_base(p)).describe()["footprint_radius"]


def trial_params(p: Mapping[str, Any], planner: str, factor: float | None, seed: int
                 ) -> dict[str, Any]:
    """The configuration of one trial: a central ``planner`` (``factor`` None) on the team's
    tracks, or a decentralised one with per-robot tracks and a range of ``factor`` footprint
    diameters (inf: every robot hears every other, the ``complete`` model)."""
    cfg = {**_base(p), "planner": planner, "seed": seed}
    if factor is not None:
        cfg["estimator"] = "per-robot"
        if math.isinf(factor):
            cfg["communication"] = "complete"
        else:
            cfg.update({"communication": "range", "comm_range": factor * diameter(p)})
    return SimulationConfig.from_dict(cfg).to_dict()


def _jobs(p: Mapping[str, Any]) -> list[Job]:
    version = simulator_version()
    points = [(m, None) for m in p["central"]] + [(m, f) for m in p["methods"]
                                                  for f in p["factors"]]
    return [Job("mgc.report.comm_trials:comm_task", trial_params(p, m, f, t),
                version=version, labels={"planner": m, "range": range_label(f) if f is not None
                                         else "central", "seed": t, "trial": t})
            for m, f in points for t in range(p["trials"])]


# ---------------------------------------------------------------------------- analysis
def _relative(rows: Sequence[Mapping[str, Any]], ref: Sequence[Mapping[str, Any]],
              metric: str = "mean_tracked") -> dict[str, float]:
    """Mean and 95% interval of ``metric / ref's - 1`` over the seeds both have (paired)."""
    r = {x["seed"]: float(x[metric]) for x in ref}
    vals = [float(x[metric]) / r[x["seed"]] - 1 for x in rows if r.get(x["seed"], 0) > 0]
    m, lo, hi = mean_ci(vals)
    return {"mean": m, "low": lo, "high": hi, "n": len(vals)}


def _maybe(rows: Sequence[Mapping[str, Any]], key: str) -> dict[str, float] | None:
    return None if any(r.get(key) is None for r in rows) else S.summary(rows, key)


def analyse_rows(p: Mapping[str, Any], rows: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """The study's data from its trials' ``rows`` (each its job's labels and record): per
    central planner and per (decentralised method, range), tracked, quality, planner time,
    messages and the graph parameter, and the paired differences to central greedy."""
    ref = S.select(rows, planner="greedy", range="central")
    central = []
    for m in p["central"]:
        sel = S.select(rows, planner=m, range="central")
        central.append({"planner": m, "tracked": S.summary(sel, "mean_tracked"),
                        "quality": S.summary(sel, "mean_quality"),
                        "planner_ms_per_round": S.summary(sel, "planner_ms_per_round"),
                        "tracked_minus_greedy": S.paired(sel, ref, "mean_tracked")})
    points = []
    for m in p["methods"]:
        for f in p["factors"]:
            sel = S.select(rows, planner=m, range=range_label(f))
            points.append({
                "planner": m, "factor": f, "range": range_label(f),
                "range_m": None if math.isinf(f) else f * diameter(p),
                "tracked": S.summary(sel, "mean_tracked"),
                "quality": S.summary(sel, "mean_quality"),
                "tracked_minus_greedy": S.paired(sel, ref, "mean_tracked"),
                "quality_minus_greedy": S.paired(sel, ref, "mean_quality"),
                "tracked_relative": _relative(sel, ref),
                **{key: _maybe(sel, key) for key in ("messages_per_robot", "comm_rounds",
                                                      "alpha", "guarantee",
                                                      "realised_guarantee", "robot_ms",
                                                      "edges", "planner_ms_per_round")}})
    return {"params": {k: list(v) if isinstance(v, tuple) else v for k, v in p.items()},
            "diameter": diameter(p), "trials": p["trials"], "central": central,
            "points": points, "rows": list(rows)}


# ---------------------------------------------------------------------------- claims
def _undecided(trials: int) -> str:
    if trials < FULL["trials"]:
        return (f"not decided by the quick preset: {trials} trials a point leave a 95% "
                f"interval containing the threshold (the full preset runs {FULL['trials']})")
    return f"{trials} trials a point leave a 95% interval containing the threshold"


def _claim(text: str, held: bool | None, evidence: str, kind: str, trials: int) -> Claim:
    return Claim(text, held, evidence, kind, why=_undecided(trials) if held is None else "")


def _pct(d: Mapping[str, float]) -> str:
    return f"{100 * d['mean']:+.1f}% [{100 * d['low']:+.1f}, {100 * d['high']:+.1f}]"


def _ci(d: Mapping[str, float] | None, fmt: str = ".2f") -> str:
    if d is None:
        return "-"
    return f"{d['mean']:{fmt}} [{d['low']:{fmt}}, {d['high']:{fmt}}]"


def _rank_test(points: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """Spearman's rho of the points' mean alpha against their mean relative loss, with its
    one-sided p-value (alternative: rho > 0); None when either does not vary."""
    a = np.array([q["alpha"]["mean"] for q in points])
    loss = np.array([-q["tracked_relative"]["mean"] for q in points])
    if len(points) < 3 or np.ptp(a) == 0 or np.ptp(loss) == 0:
        return {"rho": None, "p": None, "n": len(points)}
    res = spearmanr(a, loss, alternative="greater")
    return {"rho": float(res.statistic), "p": float(res.pvalue), "n": len(points)}


def claims(data: Mapping[str, Any]) -> list[Claim]:
    """The verdicts (module docstring), re-derived from ``data``."""
    out = []
    n = data["trials"]
    pts = data["points"]
    twice = [q for q in pts if q["factor"] == 2.0]
    for q in twice:
        r = q["tracked_relative"]
        held = True if r["low"] >= -WITHIN else False if r["high"] < -WITHIN else None
        out.append(_claim(
            f"with a range of twice the footprint diameter ({q['range_m']:.2f} m), "
            f"{q['planner']} tracks within {100 * WITHIN:g}% of central greedy (at most "
            f"{100 * WITHIN:g}% fewer targets)",
            held, f"{q['planner']} / central greedy - 1, tracked: {_pct(r)} (paired over "
                  f"{r['n']} trials); {q['tracked']['mean']:.2f} against "
                  f"{data['central'][0]['tracked']['mean']:.2f} targets", FINDING, n))
    for m in dict.fromkeys(q["planner"] for q in pts):
        mine = {q["factor"]: q for q in pts if q["planner"] == m}
        lo, hi = min(mine), max(mine)
        if lo == hi:
            continue
        rows = data["rows"]
        d = S.paired(S.select(rows, planner=m, range=range_label(hi)),
                     S.select(rows, planner=m, range=range_label(lo)), "mean_tracked")
        out.append(_claim(
            f"{m} tracks more with a range of {range_label(hi)} than of {range_label(lo)}",
            verdict([significant(d)]),
            f"{mine[hi]['tracked']['mean']:.2f} against {mine[lo]['tracked']['mean']:.2f}, "
            f"difference {_ci(d, '+.3g')}", FINDING, n))
    with_alpha = [q for q in pts if q["alpha"] is not None]
    talk = [q for q in with_alpha if q["planner"] != "independent"]
    for label, chosen in (("", with_alpha),
                          (" among the methods that communicate (independent left out)", talk),
                          (" among the methods that communicate, with some range (range 0, "
                           "where every method is alone, left out too)",
                           [q for q in talk if q["factor"] > 0])):
        t = _rank_test(chosen)
        if t["rho"] is None:
            out.append(Claim(f"the guarantee's graph parameter predicts the loss{label}", None,
                             f"{t['n']} points", FINDING,
                             why="alpha or the loss does not vary over the points"))
            continue
        held = True if t["rho"] > 0 and t["p"] < 0.05 else (
            False if t["rho"] <= 0 else None)
        out.append(Claim(
            f"the guarantee's graph parameter predicts the loss{label}", held,
            f"Spearman's rho of the mean alpha (the guarantee 1/(1 + alpha)) against the mean "
            f"relative loss to central greedy over {t['n']} (method, range) points: "
            f"{t['rho']:+.3f}, one-sided p = {t['p']:.2g} (the points share seeds: a guide, "
            "not an exact test)", FINDING,
            why="" if held is not None else "a positive rho with p >= 0.05"))
    rows = data["rows"]
    ref = {r["seed"]: r["mean_tracked"] for r in S.select(rows, planner="greedy",
                                                           range="central")}
    for m in ("distributed-greedy", "cbba"):
        sel = S.select(rows, planner=m, range="inf")
        if not sel or not ref:
            continue
        same = all(r["mean_tracked"] == ref.get(r["seed"]) for r in sel)
        out.append(Claim(
            f"with every robot in range, {m} flies central greedy's trials exactly", same,
            f"tracked equal seed by seed on {sum(r['mean_tracked'] == ref.get(r['seed']) for r in sel)}"
            f" of {len(sel)} trials", CHECK))
    return out


# ---------------------------------------------------------------------------- figure
def plot_range(data: Mapping[str, Any], path: Path, *, dpi: float | None = None) -> Path:
    """Tracked and quality against the range, one line per decentralised method, the central
    planners as bands."""
    p = data["params"]
    labels = [range_label(f) for f in p["factors"]]
    caption = (f"Mean over {data['trials']} trials per point (95% CI bars); {p['robots']} robots, "
               f"{p['targets']} targets up to {p['max_target_speed']:g} m/s, {p['rounds']} rounds; "
               f"d = footprint diameter {data['diameter']:.2f} m; inf: every robot in range. "
               "Bands: the central planners (team tracks, every robot heard).")
    with figure(path, width="page", ncols=2, aspect=0.75, dpi=dpi, caption=caption,
                title="Tracking under a radio range") as (fig, (a, b)):
        x = np.arange(len(labels))
        for ax, key in ((a, "tracked"), (b, "quality")):
            for i, c in enumerate(data["central"]):
                d = c[key]
                ax.axhspan(d["low"], d["high"], color=color(i), alpha=0.15)
                ax.axhline(d["mean"], color=color(i), ls="--", label=f"central {c['planner']}")
            for i, m in enumerate(p["methods"]):
                sel = [q for q in data["points"] if q["planner"] == m]
                y = np.array([q[key]["mean"] for q in sel])
                err = np.array([[q[key]["mean"] - q[key]["low"], q[key]["high"] - q[key]["mean"]]
                                for q in sel]).T
                ax.errorbar(x + 0.07 * (i - (len(p["methods"]) - 1) / 2), y, yerr=err,
                            color=color(i + len(data["central"])), marker=marker(i), label=m)
            ax.set_xticks(x, labels)
        axis_labels(a, "communication range (footprint diameters)", "targets tracked (count)")
        axis_labels(b, "communication range (footprint diameters)", "quality Q (1/m)")
        legend(b, outside=True)
    return path


# ---------------------------------------------------------------------------- tables
def markdown(data: Mapping[str, Any], cl: Sequence[Claim], command: str,
             seconds: float | None = None) -> str:
    """``comm_study.md``: the claims and the table of every point."""
    p = data["params"]
    took = f" in {seconds:.0f} s" if seconds is not None else ""
    if data.get("computed") is not None:
        took += (f" ({data['computed']} trials computed, {data['from_store']} answered from "
                 "the store)")
    if data.get("trial_seconds") is not None:
        took += f"; the {len(data['rows'])} trials took {data['trial_seconds']:.0f} s of worker time"
    lines = ["# Planning under a radio range: central and decentralised planners", "",
             f"Generated by `{command}`{took}. {p['robots']} robots, {p['targets']} targets up "
             f"to {p['max_target_speed']:g} m/s, {p['rounds']} rounds of 2 s, {data['trials']} "
             "trials a point on seeds 0.. (the same target paths everywhere; differences paired "
             "over the seeds, 95% Student-t intervals). Decentralised methods: per-robot tracks "
             "from own and shared measurements, the radio range in footprint diameters d = "
             f"{data['diameter']:.2f} m (inf: every robot hears every other). Central planners: "
             "the team's tracks (the paper's setting), the same at every range.", "",
             "## The claims", "", "| claim | of | held? | evidence |", "|---|---|---|---|"]
    for c in cl:
        v = {True: "**yes**", False: "**no**", None: "undecided"}[c.held]
        if c.kind == CHECK:
            v = {True: "passed", False: "**FAILED**", None: "not run"}[c.held]
        lines.append(f"| {c.text} | {KIND_NAMES[c.kind]} | {v} | {c.evidence_text} |")
    lines += ["", "## Tracked and quality against the range", "",
              "| planner | range | tracked | minus central greedy (paired) | relative | "
              "quality Q | messages per robot per round | comm. rounds | alpha | guarantee "
              "1/(1+alpha) | planning ms per robot per round | planner ms per round |",
              "|---" * 12 + "|"]
    for c in data["central"]:
        lines.append(f"| central {c['planner']} | - | {_ci(c['tracked'])} | "
                     f"{_ci(c['tracked_minus_greedy'], '+.2f')} | - | "
                     f"{_ci(c['quality'], '.3f')} | - | - | - | - | - | "
                     f"{_ci(c['planner_ms_per_round'], '.3g')} |")
    for q in data["points"]:
        lines.append(f"| {q['planner']} | {q['range']} | {_ci(q['tracked'])} | "
                     f"{_ci(q['tracked_minus_greedy'], '+.2f')} | {_pct(q['tracked_relative'])} "
                     f"| {_ci(q['quality'], '.3f')} | {_ci(q['messages_per_robot'], '.3g')} | "
                     f"{_ci(q['comm_rounds'], '.2f')} | {_ci(q['alpha'], '.2f')} | "
                     f"{_ci(q['guarantee'], '.3f')} | {_ci(q['robot_ms'], '.3g')} | "
                     f"{_ci(q['planner_ms_per_round'], '.3g')} |")
    lines += ["", "Guarantee: the mean over the rounds that state one (none is proven when the "
              "robots' own views of the round disagree; '-': in no round). Planning ms per robot: each robot's own planning (its view built and its best "
              "responses) per round; planner ms per round: the whole round's planning clock "
              "(for a decentralised method, every robot's in turn in one process). Figure: "
              "`comm_range.png`; every trial: `comm_trials.csv`."]
    return "\n".join(lines) + "\n"


def _trial_table(data: Mapping[str, Any]) -> list[dict[str, Any]]:
    return [{"planner": r["planner"], "range": r["range"], "seed": r["seed"],
             **{k: r.get(k) for k in SCALARS}} for r in data["rows"]]


def _write(data: Mapping[str, Any], folder: Path, formats: Sequence[str], dpi: float | None,
           command: str, cl: Sequence[Claim]) -> tuple[list[str], str]:
    names = [plot_range(data, folder / f"comm_range.{fmt}", dpi=dpi).name for fmt in formats]
    write_table(_trial_table(data), folder / "comm_trials.csv")
    write_study_json(folder / "comm_study.json", command, data, cl)
    return names + list(TABLES), markdown(data, cl, command, data.get("seconds"))


class CommunicationStudy(Study):
    """Planning under a radio range (the module docstring)."""

    key = "communication"
    title = "Communication: planning under a radio range"
    presets = {"quick": QUICK, "full": FULL}
    figures = FIGURES
    tables = TABLES

    @property
    def documents(self) -> dict[str, Any]:  # type: ignore[override]
        return {"comm_study": study_document}

    def plan(self, preset: Mapping[str, Any]) -> StudyPlan:
        p = dict(preset)
        jobs = _jobs(p)
        return StudyPlan(self.key, p, slow=jobs, context={"jobs": jobs})

    def analyse(self, plan: StudyPlan, outcomes: Mapping[str, Any]) -> dict[str, Any]:
        jobs = plan.context["jobs"]
        recs = records(outcomes, jobs, "a communication trial")
        data = analyse_rows(plan.preset, [{**j.labels, **r} for j, r in zip(jobs, recs)])
        data["trial_seconds"] = float(sum(outcomes[j.key].row["seconds"] for j in jobs))
        return data

    def claims(self, data: Mapping[str, Any]) -> list[Claim]:
        return claims(data)

    def write(self, data: Mapping[str, Any], out: Output, *, formats: Sequence[str] = ("png", "svg"),
              dpi: float | None = None) -> Section:
        cl = self.claims(data)
        for name in self.files(formats):
            out.claim(name)
        _, md = _write(data, out.path, formats, dpi, "mgc reproduce", cl)
        p = data["params"]
        text = [
            "The paper assumes every robot hears every other (Section II). Here each robot "
            "keeps its own tracks from its measurements and those its neighbours share within "
            f"a radio range of {', '.join(range_label(f) for f in p['factors'])} (footprint "
            f"diameters d = {data['diameter']:.2f} m; inf: every robot in range), and plans with a decentralised method of `mgc.solvers.decentralised` "
            "over the round's network; central greedy and ilp (the team's tracks) are the "
            "references. A claim holds when its paired 95% interval is on the claimed side.",
            f"{p['trials']} trials a point, {p['rounds']} rounds a trial"
            + (f" -- too few for every interval to settle (the full preset runs "
               f"{FULL['trials']} trials of {FULL['rounds']} rounds)."
               if p["trials"] < FULL["trials"] else "."),
        ]
        figs = [Figure("comm_range", "Tracked and quality against the communication range.",
                       tuple(formats))]
        tables = [Table("comm_trials.csv", "Every trial:", ()),
                  Table("comm_study.json", "The study's numbers (JSON):", ())]
        extra = md.split("\n## Tracked and quality", 1)
        return Section(self.key, self.title, text, cl, figs, tables,
                       extra_markdown=("## Tracked and quality" + extra[1]).replace("## ", "### ")
                       if len(extra) == 2 else "")


#: The section.
STUDY = CommunicationStudy()


def study_document(out: str | Path, *, quick: bool = False, store: str | Path | None = None,
                   workers: int | None = None, scheduler: str | None = None,
                   command: str = "python analysis/study.py --document comm_study",
                   params: Mapping[str, Any] | None = None, **_: Any) -> list[Path]:
    """``comm_study.md``, ``comm_study.json``, ``comm_trials.csv`` and ``comm_range.png`` in
    ``out``: the study at the full preset (``quick``: the quick one; ``params``: overrides),
    its trials stored in ``store`` (default ``.mgc/simulation_study.sqlite`` beside ``out``'s
    parent) as they finish."""
    out = Path(out)
    store_path = Path(store) if store is not None else out.parent / ".mgc" / "simulation_study.sqlite"
    store_path.parent.mkdir(parents=True, exist_ok=True)
    p = STUDY.preset("quick" if quick else "full", params)
    plan = STUDY.plan(p)
    with Store(store_path) as st:
        rep = run_jobs(plan.all_jobs, store=st, workers=workers, scheduler=scheduler,
                       progress=True)
    data = STUDY.analyse(plan, {o.job.key: o for o in rep.outcomes})
    data.update(seconds=rep.seconds, computed=rep.computed, from_store=rep.from_store)
    cl = STUDY.claims(data)
    names, md = _write(data, out, ("png",), None, command, cl)
    write_text_atomic(out / "comm_study.md", md)
    return [out / n for n in names] + [out / "comm_study.md"]
