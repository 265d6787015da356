"""Theorem 1: no tracker keeps alpha -- the report's Theory section (a :class:`Study`).

The computations are :mod:`mgc.theory.study` (the construction for every ``k``, the trackers
under the construction and in a control run): one study job per tracker row
(:func:`~mgc.theory.study.tracker_task`; the figures' row also returns its traces) and one
for the construction table (:func:`~mgc.theory.study.construction_task`). The verdicts,
from the rows' numbers:

* the paper's: Theorem 1's proof holds with numbers for every ``k`` tried, and under the
  construction no tracker keeps alpha (the greedy trackers' sampled minimum and the offline
  optimum's certified upper bound below alpha) on every row with ``beta >= 1``;
* beyond the paper: the control (faster robots let the offline optimum keep alpha, certified,
  for ``alpha < 1``), and on the paper's instance for ``beta < 1`` (the moving target faster
  than the robots) the greedy trackers' failure is the target outrunning them;
* a check: the rows with ``beta < 1`` repeat the ``beta = 1`` rows, as they must (the matched
  instance is the ``beta = 1`` instance with time stretched by ``1/beta``).
"""

from __future__ import annotations

import csv
import io
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mgc import plotting, tolerances
from mgc.errors import InvalidArgumentError
from mgc.files import write_text_atomic
from mgc.report.document import (CHECK, FINDING, PAPER, Claim, Figure, Output, Section, Table)
from mgc.report.study import Study, StudyPlan, records
from mgc.studies import Store, run_jobs
from mgc.studies.jobs import Job
from mgc.theory import study as S
from mgc.theory.line_world import plot_traces
from mgc.theory.offline import DEFAULT_TOL, OfflineConvergence
from mgc.theory.study import GREEDY, TrackerStudy, row_traces, tracker_jobs_params
from mgc.theory.theorem1 import LineInstance, construct
from mgc.validation import check_choice

__all__ = ["QUICK", "FULL", "FIGURE_ROW", "TheoryStudy", "STUDY", "claims", "plot_construction",
           "plot_tracker_study", "plot_convergence", "write_theory_section"]

#: The row the figures show (both presets have it).
FIGURE_ROW = (0.5, 1.0)

#: Presets: the tracker study's (:data:`mgc.theory.study.QUICK`, ``FULL``), the robot counts
#: ``ks`` of the construction table and its ``samples`` per proof step.
QUICK: dict[str, Any] = {**S.QUICK, "ks": (3, 4, 5, 6, 8), "samples": 40}
FULL: dict[str, Any] = {**S.FULL, "ks": (3, 4, 5, 6, 8), "samples": 40}

#: The construction table's parameters besides ``ks`` (alpha, beta).
TABLE_ALPHAS = (0.1, 0.5, 1.0)
TABLE_BETAS = (0.1, 1.0, 10.0)

#: A greedy tracker's failure on the paper's ``beta < 1`` instance "is the escape" when its
#: worst ratio is within this (relative) of the escape value.
ESCAPE_MATCH = 0.01

FIGURES = ("theory_theorem1", "theory_trackers", "theory_convergence", "theory_construction_k5")
TABLES = ("theory_construction.csv", "theory_trackers.csv")


# ---------------------------------------------------------------------------- claims
def _upper(row: Mapping[str, Any]) -> float:
    """The offline optimum's best certified upper bound over the row's resolutions."""
    return min(r[1] for r in row["offline"]["convergence"])


def _keeps(conv: Mapping[str, Any] | None, alpha: float) -> bool:
    """A convergence certified to keep alpha: some resolution's witness stays >= alpha."""
    return conv is not None and any(r[2] >= alpha for r in conv["convergence"])


def _fmt_list(xs: Sequence[Any]) -> str:
    return ", ".join(f"{x:g}" for x in xs)


def claims(rows: Sequence[Mapping[str, Any]], table: Sequence[Mapping[str, Any]],
           params: Mapping[str, Any]) -> list[Claim]:
    """The section's verdicts from the tracker ``rows``, the construction ``table`` and the
    preset ``params`` (see the module docstring), every one from the rows' numbers."""
    out = []
    ks = sorted({r["k"] for r in table})
    bad = [r for r in table if not r["ok"]]
    out.append(Claim(
        "Theorem 1's construction: every step of its proof holds with numbers, for every k >= 3 "
        "tried (Q* exact)", not bad and bool(table),
        f"k in {', '.join(map(str, ks))}, alpha in {_fmt_list(TABLE_ALPHAS)}, beta in "
        f"{_fmt_list(TABLE_BETAS)}: {len(table)} instances (theory_construction.csv)"
        + (f"; failing: {bad[0]['k']}, {bad[0]['alpha']:g}, {bad[0]['beta']:g}: "
           f"{', '.join(bad[0]['failures'])}" if bad else ""), PAPER))
    main = [r for r in rows if r["beta"] >= 1]
    if main:
        fails = [r for r in main if all(r[f"{n}_min"] < r["alpha"] for n in GREEDY)
                 and _upper(r) < r["alpha"]]
        margin = max(_upper(r) - r["alpha"] for r in main)
        out.append(Claim(
            "under the construction no tracker keeps alpha: on every (alpha, beta >= 1) row the "
            "greedy trackers drop below alpha and the offline optimum's certified upper bound "
            "(any algorithm) is below alpha", len(fails) == len(main),
            f"{len(fails)} of {len(main)} rows; largest (upper bound - alpha) {margin:+.3f}; "
            f"beta < 1: the same instances with time stretched (the check below)", PAPER))
    ctrl = [r for r in main if r["alpha"] < 1]
    if ctrl:
        kept = [r for r in ctrl if _keeps(r.get("control_offline"), r["alpha"])]
        factors = sorted({r["control_factor"] for r in kept})
        undecided = [r for r in ctrl if r not in kept]
        why = ""
        if undecided:
            why = (f"not decided within speed factors up to {max(params['control_factors']):g} "
                   f"at {params['dp_max_steps']} time steps: alpha, beta = "
                   + ", ".join(f"({r['alpha']:g}, {r['beta']:g})" for r in undecided))
        out.append(Claim(
            "control: on the same instances robots faster by a factor c let the offline "
            "optimum keep alpha (certified, alpha < 1): the failure is the construction's, not "
            "the trackers'", True if not undecided else None,
            f"{len(kept)} of {len(ctrl)} rows; factors needed: {_fmt_list(factors) or 'none'}",
            FINDING, why=why))
    slow = [r for r in rows if r["beta"] < 1]
    if slow:
        ones = {r["alpha"]: r for r in rows if r["beta"] == 1}
        pairs = [(r, ones[r["alpha"]]) for r in slow if r["alpha"] in ones]
        same = [all(abs(r[f"{n}_min"] / one[f"{n}_min"] - 1) <= tolerances.VALUE_EQUAL
                    for n in GREEDY) and abs(_upper(r) - _upper(one)) <= 2 * DEFAULT_TOL
                for r, one in pairs]
        if pairs:
            out.append(Claim(
                "the rows with beta < 1 repeat the beta = 1 rows (the matched instance is the "
                "beta = 1 instance with time stretched by 1/beta)", all(same),
                f"{sum(same)} of {len(pairs)} rows: greedy trackers' minima equal to "
                f"{tolerances.VALUE_EQUAL:g} relative, the offline optimum's upper bound to "
                f"twice its bisection tolerance {DEFAULT_TOL:g}", CHECK))
        pr = [(r, r["paper_instance"]) for r in slow if "paper_instance" in r]
        if pr:
            trivial = [r for r, p in pr if all(
                abs(p[f"{n}_min"] / p["escape_from_start"] - 1) < ESCAPE_MATCH for n in GREEDY)]
            out.append(Claim(
                "on the paper's instance for beta < 1 (the moving target at v, faster than every "
                "robot) the greedy trackers fail only because the target outruns them: their "
                "worst Q/Q* is the escape value", len(trivial) == len(pr),
                f"{len(trivial)} of {len(pr)} rows within {ESCAPE_MATCH:.0%} of the escape "
                "value; e.g. " + ", ".join(
                    f"alpha = {r['alpha']:g}, beta = {r['beta']:g}: chase "
                    f"{p['chase_min']:.3f}, escape {p['escape_from_start']:.3f}"
                    for r, p in pr[:2]), FINDING))
    return out


# ---------------------------------------------------------------------------- figures
def plot_construction(instance: LineInstance, path: str | Path, *, dpi: float | None = None
                      ) -> Path:
    """The instance on its line at ``t = 0`` and at ``tau``, with the reach of a robot that
    keeps ``alpha`` (``z_min / alpha`` at 0, ``1 / (alpha Q*(tau))`` at ``tau``), the far
    targets' pinned robots, and the travel the proof shows impossible."""
    inst = instance
    plotting.check_path(path, dpi=dpi)
    title = (rf"Theorem 1 construction, $k = {inst.k}$ robots, $n = {inst.n}$ targets "
             rf"($\alpha = {inst.alpha:g}$, $\beta = {inst.beta:g}$)")
    caption = (rf"Bars: where a robot watching the target with quality $\geq \alpha Q^*$ can be "
               rf"($z_{{min}}/\alpha$ at $t = 0$, $1/(\alpha Q^*(\tau))$ at $\tau = "
               rf"{inst.tau:.3g}$ s). Arrow: the travel $d_{{23}} - z_{{min}}/\alpha - "
               rf"1/(\alpha Q^*(\tau)) = {inst.required_travel:.3g}$ m that one robot must "
               rf"make (the gap between the two reaches), against "
               rf"$\beta v \tau = {inst.max_travel:.3g}$ m it can.")
    with plotting.figure(path, width="page", aspect=0.22, title=title, caption=caption,
                         dpi=dpi) as (fig, ax):
        for level, t, reach in ((1.0, 0.0, inst.reach_0), (0.0, inst.tau, inst.reach_tau)):
            p = inst.target_positions(t)
            for i, x in enumerate(p):
                far = i >= 4
                r = inst.reach_0 if (far or t == 0.0) else reach
                if t > 0 and i < 2:
                    r = 1.0 / (inst.alpha * inst.q_star(t))
                ax.plot([x - r, x + r], [level, level], color=plotting.color(2 if far else 0),
                        lw=5, alpha=0.35, solid_capstyle="butt")
                ax.plot([x], [level], marker=plotting.marker(0), color="black", ms=4)
                ax.annotate(inst.names[i], (x, level), textcoords="offset points",
                            xytext=(0, 7 if i != 3 else -12), ha="center", fontsize=7)
        a = inst.d12 + inst.reach_0
        b = inst.d12 + inst.d23 - inst.reach_tau
        ax.annotate("", xy=(b, 0.5), xytext=(a, 0.5),
                    arrowprops={"arrowstyle": "->", "color": plotting.color(1)})
        ax.set_yticks([0.0, 1.0], [r"$t = \tau$", r"$t = 0$"])
        ax.set_ylim(-0.6, 1.6)
        plotting.axis_labels(ax, "position on the line (m)", None)
    return Path(path)


def plot_tracker_study(study: TrackerStudy | Sequence[Mapping[str, Any]], path: str | Path, *,
                       dpi: float | None = None) -> Path:
    """Worst ``Q/Q*`` against ``alpha``, one panel per ``beta``: greedy trackers (markers), the
    offline optimum's certified bracket (band) under the construction, and the offline optimum
    in the control (dashed), against the line ``Q/Q* = alpha``. ``study`` is a
    :class:`~mgc.theory.study.TrackerStudy` or its rows."""
    plotting.check_path(path, dpi=dpi)
    all_rows = study.rows if isinstance(study, TrackerStudy) else list(study)
    betas = sorted({r["beta"] for r in all_rows})
    ncols = min(3, len(betas))
    nrows = -(-len(betas) // ncols)
    with plotting.figure(path, width="page", nrows=nrows, ncols=ncols, aspect=0.75,
                         sharey=True, squeeze=False, dpi=dpi,
                         title=r"Theorem 1: worst $Q/Q^*$ against $\alpha$",
                         caption=r"Below the line $Q/Q^* = \alpha$ a tracker fails. Band: the "
                         "offline optimum's certified [lower, upper] (any algorithm is below "
                         "upper); dashed: the offline optimum with faster robots (control).") \
            as (fig, axes):
        flat = [ax for row in axes for ax in row]
        for ax in flat[len(betas):]:
            ax.axis("off")
        for ax, b in zip(flat, betas):
            rows = sorted((r for r in all_rows if r["beta"] == b), key=lambda r: r["alpha"])
            al = np.array([r["alpha"] for r in rows])
            ax.plot([0, 1], [0, 1], color="grey", ls=":", lw=1.0, label=r"$\alpha$")
            lo = [r["offline"]["lower"] for r in rows]
            hi = [r["offline"]["upper"] for r in rows]
            ax.fill_between(al, lo, hi, color=plotting.color(2), alpha=0.35,
                            label="offline optimum")
            for i, name in enumerate(GREEDY):
                ax.plot(al, [r[f"{name}_min"] for r in rows], marker=plotting.marker(i),
                        color=plotting.color(i), lw=0.8, label=name)
            ctrl = [(r["alpha"], r["control_offline"]["lower"]) for r in rows
                    if r.get("control_offline")]
            if ctrl:
                ax.plot(*zip(*ctrl), color=plotting.color(2), ls="--", marker="x",
                        label="offline, control")
            ax.set_title(rf"$\beta = {b:g}$")
            ax.set_xlim(0, 1.02)
            ax.set_ylim(0, 1.02)
            ax.set_xticks([0, 0.5, 1])
            first = flat.index(ax) % ncols == 0
            plotting.axis_labels(ax, r"$\alpha$", r"worst $Q/Q^*$" if first else None)
        if len(flat) > len(betas):  # a spare panel holds the legend
            handles, labels = flat[0].get_legend_handles_labels()
            flat[len(betas)].legend(handles, labels, loc="center")
        else:
            plotting.legend(flat[-1], outside=True)
    return Path(path)


def plot_convergence(convergences: Mapping[str, Any], path: str | Path, *,
                     dpi: float | None = None) -> Path:
    """The offline optimum's certified bounds against the time resolution, one line pair per
    labelled run: ``{"construction": conv, ...}`` with ``conv`` an
    :class:`~mgc.theory.offline.OfflineConvergence` or ``(runs, alpha)``, ``runs`` the
    ``(steps, upper, lower)`` of each resolution (a tracker row's ``"convergence"``)."""
    plotting.check_path(path, dpi=dpi)
    with plotting.figure(path, width="column", aspect=0.8, dpi=dpi,
                         title="Offline optimum: certified bounds",
                         caption="Solid: upper bound (no trajectory does better); dashed: "
                         "lower bound (a trajectory certified at every time); dotted: the "
                         r"run's $\alpha$.") as (fig, ax):
        for i, (label, conv) in enumerate(convergences.items()):
            runs, alpha = _convergence(conv)
            steps = [r[0] for r in runs]
            ax.plot(steps, [r[1] for r in runs], color=plotting.color(i),
                    marker=plotting.marker(i), label=f"{label}")
            ax.plot(steps, [r[2] for r in runs], color=plotting.color(i),
                    marker=plotting.marker(i), ls="--", mfc="none")
            ax.axhline(alpha, color=plotting.color(i), ls=":", lw=0.8)
        ax.set_xscale("log", base=2)
        plotting.axis_labels(ax, "time steps on the horizon", r"$\min_t Q/Q^*$")
        plotting.legend(ax, outside=True, fontsize=6)  # beside the axes: never over a line
    return Path(path)


def _convergence(conv: Any) -> tuple[list[tuple[int, float, float]], float]:
    if isinstance(conv, OfflineConvergence):
        return [(r.steps, r.upper, r.lower) for r in conv.runs], conv.final.trace.alpha
    runs, alpha = conv
    return [tuple(r) for r in runs], float(alpha)


# ---------------------------------------------------------------------------- section
def _write_csv(path: Path, rows: Sequence[Mapping[str, Any]], columns: Sequence[str]) -> Path:
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(columns), extrasaction="ignore",
                            lineterminator="\n")
    writer.writeheader()
    for r in rows:
        writer.writerow({c: r.get(c) for c in columns})
    write_text_atomic(path, buf.getvalue())
    return path


_TABLE_COLUMNS = ["k", "n", "alpha", "beta", "target_speed", "d12", "d23", "spacing", "tau",
                  "ok", "essential_steps", "travel_margin"]
_TRACKER_COLUMNS = ["alpha", "beta", "target_speed", "chase_min", "look-ahead_min",
                    "offline_lower", "offline_upper", "offline_steps", "claim_construction",
                    "control_factor", "control_offline_lower", "control_offline_upper",
                    "control_offline_steps", "chase_keep_factor", "look-ahead_keep_factor",
                    "claim_control"]


def _flat(rows: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    flat = []
    for r in rows:
        f = {k: v for k, v in r.items() if not isinstance(v, (dict, list)) and k[0] != "_"}
        f.update({f"offline_{k}": r["offline"][k] for k in ("lower", "upper", "steps")})
        co = r.get("control_offline") or {}
        f.update({f"control_offline_{k}": co.get(k) for k in ("lower", "upper", "steps")})
        flat.append(f)
    return flat


def write_figures(data: Mapping[str, Any], folder: Path, formats: Sequence[str],
                  dpi: float | None) -> list[str]:
    """The section's figures into ``folder``: Q(t) of the figures' row, the trackers against
    alpha, the offline optimum's convergence, the construction for k = 5."""
    row = data["figure_row"]
    construction, control = data["traces"]
    inst = construct(row["alpha"], row["beta"])
    convs: dict[str, Any] = {"construction": (row["offline"]["convergence"], row["alpha"])}
    if row.get("control_offline"):
        convs[f"control, {row['control_factor']:g}x speed"] = (
            row["control_offline"]["convergence"], row["alpha"])
    written = []
    for fmt in formats:
        for path in (plot_traces(construction, folder / f"theory_theorem1.{fmt}", inst,
                                 control=control, dpi=dpi),
                     plot_tracker_study(data["rows"], folder / f"theory_trackers.{fmt}", dpi=dpi),
                     plot_convergence(convs, folder / f"theory_convergence.{fmt}", dpi=dpi),
                     plot_construction(construct(0.5, 1.0, k=5),
                                       folder / f"theory_construction_k5.{fmt}", dpi=dpi)):
            written.append(path.name)
    return written


class TheoryStudy(Study):
    """Theorem 1: no tracker keeps alpha (the module docstring)."""

    key = "theory"
    title = "Theorem 1: no tracker keeps alpha"
    presets = {"quick": QUICK, "full": FULL}
    figures = FIGURES
    tables = TABLES

    def plan(self, preset: Mapping[str, Any]) -> StudyPlan:
        p = dict(preset)
        rows = tracker_jobs_params(p)
        if FIGURE_ROW not in [(q["alpha"], q["beta"]) for q in rows]:
            raise InvalidArgumentError("preset", f"alphas {p['alphas']}, betas {p['betas']}",
                                       f"must include the figures' row alpha, beta = "
                                       f"{FIGURE_ROW}")
        jobs = [Job("mgc.theory.study:tracker_task",
                    {**q, "traces": True} if (q["alpha"], q["beta"]) == FIGURE_ROW else q,
                    labels={"file": f"theorem1 alpha={q['alpha']:g} beta={q['beta']:g}"})
                for q in rows]
        table = Job("mgc.theory.study:construction_task",
                    {"ks": list(p["ks"]), "alphas": list(TABLE_ALPHAS),
                     "betas": list(TABLE_BETAS), "samples": p["samples"]},
                    labels={"file": "theorem1 construction table"})
        return StudyPlan(self.key, p, slow=[*jobs, table], priority=3,
                         context={"rows": jobs, "table": table})

    def analyse(self, plan: StudyPlan, outcomes: Mapping[str, Any]) -> dict[str, Any]:
        rows = records(outcomes, plan.context["rows"], "a Theorem 1 row")
        (table,) = records(outcomes, [plan.context["table"]], "the Theorem 1 construction table")
        figure = next(r for r in rows if (r["alpha"], r["beta"]) == FIGURE_ROW)
        return {"params": plan.preset, "table": table["rows"], "figure_row": figure,
                "traces": row_traces(figure),
                "rows": [{k: v for k, v in r.items() if k != "traces"} for r in rows]}

    def claims(self, data: Mapping[str, Any]) -> list[Claim]:
        return claims(data["rows"], data["table"], data["params"])

    def write(self, data: Mapping[str, Any], out: Output, *, formats: Sequence[str] = ("png", "svg"),
              dpi: float | None = None) -> Section:
        p = data["params"]
        for name in self.files(formats):  # checked (and recorded) before they are written
            out.claim(name)
        write_figures(data, out.path, formats, dpi)
        _write_csv(out.claim("theory_construction.csv"), data["table"], _TABLE_COLUMNS)
        _write_csv(out.claim("theory_trackers.csv"), _flat(data["rows"]), _TRACKER_COLUMNS)
        study = TrackerStudy(tuple(data["rows"]), S.tracker_study_params(p))
        text = [
            "Theorem 1 (Tokekar, Isler and Franchi, Section V): for every alpha and beta there "
            "is an instance on which no tracker with robots at beta times the targets' speed "
            "keeps Q(t) >= alpha Q*(t). The construction is built for k robots, k >= 3 (k - 3 "
            "far targets pin one robot each), and every step of the proof is checked with "
            "numbers. Three trackers run on it (a greedy re-planner chasing Q*, a one-step "
            "look-ahead, and the offline optimum over all robot trajectories with certified "
            "bounds), and a control run gives the robots c times the speed.",
            f"Preset: alpha in {_fmt_list(p['alphas'])}, beta in {_fmt_list(p['betas'])}, "
            f"offline optimum up to {p['dp_max_steps']} time steps, control factors "
            f"{_fmt_list(p['control_factors'])}.",
        ]
        figs = [Figure("theory_theorem1", r"Q(t) and Q*(t) on the construction (alpha = 0.5, "
                       "beta = 1) and in the control run.", tuple(formats)),
                Figure("theory_trackers", "Worst Q/Q* against alpha, per beta: trackers, the "
                       "offline optimum's certified bracket, the control.", tuple(formats)),
                Figure("theory_convergence", "The offline optimum's certified bounds against "
                       "the time resolution.", tuple(formats)),
                Figure("theory_construction_k5", "The construction for k = 5 robots on its "
                       "line.", tuple(formats))]
        tables = [Table("theory_construction.csv", "Every constructed instance and whether its "
                        "proof checks:", ()),
                  Table("theory_trackers.csv", "The trackers per (alpha, beta):", ())]
        return Section(self.key, self.title, text, self.claims(data), figs, tables,
                       extra_markdown=study.markdown())


#: The section.
STUDY = TheoryStudy()


def write_theory_section(out_dir: str | Path, *, preset: str = "quick",
                         formats: Sequence[str] = ("png", "svg"), dpi: float | None = None,
                         ks: Sequence[int] = (3, 4, 5, 6, 8), progress: bool = False,
                         rows: Sequence[dict[str, Any]] | None = None) -> dict[str, Any]:
    """Deprecated: the Theory section through :data:`STUDY` (``mgc reproduce --sections
    theory``). Runs ``preset`` (:data:`mgc.theory.study.QUICK` or ``FULL``) in this process
    and writes its figures and tables into ``out_dir``; ``rows`` are the preset's tracker
    rows when computed already."""
    warnings.warn("write_theory_section is deprecated: use mgc.report.theory.STUDY (mgc "
                  "reproduce --sections theory)", DeprecationWarning, stacklevel=2)
    if not Path(out_dir).is_dir():
        raise InvalidArgumentError("out_dir", str(out_dir), "must be an existing folder")
    for fmt in formats:  # refuse a bad format before the work
        plotting.check_path(Path(out_dir) / f"check.{fmt}", dpi=dpi)
    base = {"quick": S.QUICK, "full": S.FULL}[check_choice("preset", preset, ("quick", "full"))]
    p = STUDY.preset({**base, "ks": tuple(ks), "samples": QUICK["samples"]})
    pl = STUDY.plan(p)
    with Store(":memory:") as store:
        jobs = [pl.context["table"]] if rows is not None else pl.all_jobs
        outcomes = {o.job.key: o for o in run_jobs(jobs, store=store, workers=0).outcomes}
    if rows is not None:
        expected = [(q["alpha"], q["beta"]) for q in tracker_jobs_params(p)]
        if [(r["alpha"], r["beta"]) for r in rows] != expected:
            raise InvalidArgumentError("rows", len(rows),
                                       f"must be the {preset} preset's rows {expected}")
        (table,) = records(outcomes, [pl.context["table"]], "the construction table")
        figure = S.tracker_row(*FIGURE_ROW, keep_traces=True,
                               **{k: v for k, v in base.items() if k not in ("alphas", "betas")})
        data = {"params": p, "table": table["rows"], "figure_row": S.json_row(figure),
                "traces": row_traces(figure), "rows": [dict(r) for r in rows]}
    else:
        data = STUDY.analyse(pl, outcomes)
    out = Path(out_dir)
    figures = write_figures(data, out, formats, dpi)
    _write_csv(out / "theory_construction.csv", data["table"], _TABLE_COLUMNS)
    _write_csv(out / "theory_trackers.csv", _flat(data["rows"]), _TRACKER_COLUMNS)
    study = TrackerStudy(tuple(data["rows"]), S.tracker_study_params(p))
    return {"figures": figures, "tables": list(TABLES), "claims": study.claims_hold,
            "construction_all_verified": all(r["ok"] for r in data["table"]),
            "markdown": study.markdown(), "study": study,
            "verdicts": STUDY.claims(data)}
