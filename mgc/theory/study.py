"""The Theorem 1 studies behind the report: the construction for every ``k``, and the trackers.

Three functions return data; three draw it through :mod:`mgc.plotting`:

:func:`construction_table`
    for each ``k``, ``alpha`` and ``beta``: :func:`~mgc.theory.theorem1.construct` and
    :func:`~mgc.theory.theorem1.verify_theorem1` (every step of the proof, ``Q*`` exact).
:func:`tracker_study`
    for each ``(alpha, beta)``: the trackers of :mod:`mgc.theory.line_world` on the
    construction (robots at ``beta v``), the offline optimum's certified bounds at doubling
    time resolutions, and a *control* run on the same instance with faster robots: the
    smallest factor ``c`` (of ``control_factors``) at which the offline optimum keeps
    ``alpha`` (certified), and the same for each greedy tracker. For ``beta < 1`` the instance
    is the matched one (the moving target runs at ``beta v``: no robot is outrun), and the
    paper's instance (target at ``v``) is run as well, with its *escape bound* -- the ratio any
    tracker is held to merely because the target outruns every robot -- to show that the
    paper's ``beta < 1`` rows fail for that trivial reason.
:func:`plot_construction`, :func:`plot_tracker_study`, :func:`plot_convergence`
    the instance drawn on its line, the worst ratios against ``alpha``, and the offline
    optimum's bounds against the time resolution. :func:`mgc.theory.line_world.plot_traces`
    draws ``Q(t)`` and ``Q*(t)`` for one row.

Presets: :data:`QUICK` (well under a minute on 2 cores) and :data:`FULL` (the committed
benchmark, ``benchmarks/bench_theory.py``). :func:`write_theory_section` runs a preset and
writes every figure and table of the report's Theory section into a folder.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from mgc.theory.geometry import group_quality, optimal_widths, radius_quality
from mgc.theory.line_world import (ChaseTracker, MyopicTracker, OfflineConvergence, Trace,
                                   offline_convergence, simulate)
from mgc.theory.theorem1 import LineInstance, construct, verify_theorem1
from mgc.validation import check_float, check_int, check_positive

__all__ = ["QUICK", "FULL", "construction_table", "escape_bound", "tracker_row",
           "tracker_study", "TrackerStudy", "plot_construction", "plot_tracker_study",
           "plot_convergence", "write_theory_section"]

#: Parameters of a quick run (the report's ``--quick``).
QUICK: dict[str, Any] = {"alphas": (0.25, 0.5), "betas": (0.5, 1.0), "steps": 200,
                         "dp_max_steps": 128, "control_factors": (2, 4, 8, 16)}
#: Parameters of the full run (``benchmarks/bench_theory.py``).
FULL: dict[str, Any] = {"alphas": (0.1, 0.25, 0.5, 0.75, 0.9, 1.0),
                        "betas": (0.1, 0.5, 1.0, 2.0, 5.0), "steps": 400,
                        "dp_max_steps": 1024, "control_factors": (2, 4, 8, 16, 32, 64, 128)}

GREEDY = {"chase": ChaseTracker, "look-ahead": MyopicTracker}


def construction_table(ks: Sequence[int] = (3, 4, 5, 6, 8), alphas: Sequence[float] = (0.1, 0.5,
                       1.0), betas: Sequence[float] = (0.1, 1.0, 10.0), *, samples: int = 100,
                       **kwargs: Any) -> list[dict[str, Any]]:
    """One row per ``(k, alpha, beta)``: the construction and whether every proof step holds.

    ``kwargs`` go to :func:`~mgc.theory.theorem1.construct` (``z_min``, ``phi``, ``margin``,
    ``matched_speed``).

    >>> rows = construction_table((3, 5), (0.5,), (1.0,), samples=10)
    >>> [(r["k"], r["n"], r["ok"], r["essential_steps"]) for r in rows]
    [(3, 4, True, 10), (5, 6, True, 13)]
    """
    rows = []
    for k in ks:
        for a in alphas:
            for b in betas:
                inst = construct(a, b, k=k, **kwargs)
                ver = verify_theorem1(inst, samples=samples)
                rows.append({
                    "k": inst.k, "n": inst.n, "alpha": inst.alpha, "beta": inst.beta,
                    "d12": inst.d12, "d23": inst.d23, "spacing": inst.spacing, "tau": inst.tau,
                    "target_speed": inst.u, "ok": ver.ok,
                    "essential_steps": sum(1 for s in ver.steps if s.essential),
                    "failures": [s.name for s in ver.failures],
                    "travel_margin": inst.required_travel / inst.max_travel,
                })
    return rows


def escape_bound(instance: LineInstance, *, speed: float | None = None,
                 horizon: float | None = None, head_start: float | None = None,
                 samples: int = 400) -> float:
    """The best worst ``Q/Q*`` up to ``horizon`` that the moving target alone allows, when it
    is faster than the robots (``speed < u``; ``1.0`` otherwise).

    At time 0 every robot of a tracker that keeps ``alpha`` is within ``z_min / alpha`` of a
    target (all ``k`` are needed), so no robot starts beyond ``t3 + head_start`` with
    ``head_start = z_min / alpha`` (the default; pass 0 for robots that start on the optimal
    placement, like the greedy trackers). At time ``t`` the moving target is then at least
    ``(u - speed) t - head_start`` from every robot, and ``Q/Q*`` is at most
    ``f(that) / Q*(t)``; the minimum over ``samples`` times is returned.
    """
    inst = instance
    w = inst.max_speed if speed is None else check_positive("speed", speed)
    H = 1.25 * inst.tau if horizon is None else check_positive("horizon", horizon)
    lead = inst.reach_0 if head_start is None else check_float("head_start", head_start,
                                                               minimum=0.0)
    if w >= inst.u:
        return 1.0
    t = np.linspace(0.0, H, check_int("samples", samples, minimum=2))
    gap = np.maximum((inst.u - w) * t - lead, 0.0)
    kw = {"z_min": inst.z_min, "phi": inst.phi}
    q = np.asarray(radius_quality(gap, **kw))
    qs = np.asarray(group_quality(optimal_widths(inst.target_positions(t), inst.k), **kw))
    return float(min(1.0, (q / qs).min()))


def _greedy(name: str, inst: LineInstance, steps: int, speed: float | None) -> Trace:
    return simulate(inst, GREEDY[name](steps), speed=speed)


def _conv_summary(conv: OfflineConvergence) -> dict[str, Any]:
    f = conv.final
    return {"verdict": conv.verdict, "upper": f.upper, "lower": f.lower,
            "steps": f.steps, "dt": f.dt, "converged": conv.converged,
            "fails_by": f.fails_by,
            "convergence": [(r.steps, r.upper, r.lower) for r in conv.runs]}


def tracker_row(alpha: float, beta: float, *, k: int = 3, steps: int = 400,
                dp_start: int = 32, dp_max_steps: int = 1024, gap: float = 0.01,
                control_factors: Sequence[float] = FULL["control_factors"],
                keep_traces: bool = False) -> dict[str, Any]:
    """One row of :func:`tracker_study` (see there); with ``keep_traces`` the row also holds
    the traces and convergences under ``"_traces"`` (not JSON)."""
    t0 = time.perf_counter()
    inst = construct(alpha, beta, k=k)
    row: dict[str, Any] = {"alpha": inst.alpha, "beta": inst.beta, "k": inst.k,
                           "target_speed": inst.u, "d12": inst.d12, "d23": inst.d23,
                           "tau": inst.tau, "verified": verify_theorem1(inst, samples=50).ok}
    traces: dict[str, Any] = {}
    # Under the construction.
    for name in GREEDY:
        tr = _greedy(name, inst, steps, None)
        traces[("construction", name)] = tr
        row[f"{name}_min"] = tr.min_ratio
        row[f"{name}_fails"] = tr.fails
    conv = offline_convergence(inst, start=dp_start, max_steps=dp_max_steps, gap=gap)
    traces[("construction", "offline")] = conv
    row["offline"] = _conv_summary(conv)
    row["claim_construction"] = bool(all(row[f"{n}_fails"] for n in GREEDY)
                                     and conv.verdict == "fails")
    # Control: same instance, faster robots.
    row["control_factor"] = None
    for c in control_factors:
        cc = offline_convergence(inst, speed=c * inst.max_speed, start=dp_start,
                                 max_steps=dp_max_steps, gap=gap, until="decided")
        row["control_last"] = {"factor": c, **_conv_summary(cc)}
        if cc.verdict == "keeps":
            row["control_factor"] = c
            cc = offline_convergence(inst, speed=c * inst.max_speed, start=dp_start,
                                     max_steps=dp_max_steps, gap=gap, resume=cc)
            traces[("control", "offline")] = cc
            row["control_offline"] = _conv_summary(cc)
            break
    row["claim_control"] = row["control_factor"] is not None
    for name in GREEDY:
        row[f"{name}_keep_factor"] = None
        for c in control_factors:
            tr = _greedy(name, inst, steps, c * inst.max_speed)
            if row["control_factor"] == c:
                traces[("control", name)] = tr
                row[f"{name}_control_min"] = tr.certified_min_ratio
            if tr.keeps and row[f"{name}_keep_factor"] is None:
                row[f"{name}_keep_factor"] = c
            if row[f"{name}_keep_factor"] is not None and (
                    row["control_factor"] is None or c >= row["control_factor"]):
                break
    # beta < 1: the paper's instance (moving target at v) fails for a trivial reason.
    if inst.beta < 1:
        paper = construct(alpha, beta, k=k, matched_speed=False)
        pr: dict[str, Any] = {"d23": paper.d23, "tau": paper.tau,
                              "escape_bound": escape_bound(paper),
                              "escape_from_start": escape_bound(paper, head_start=0.0)}
        for name in GREEDY:
            pr[f"{name}_min"] = _greedy(name, paper, steps, None).min_ratio
        pc = offline_convergence(paper, start=dp_start, max_steps=dp_max_steps, gap=gap)
        pr["offline_upper"], pr["offline_lower"] = pc.final.upper, pc.final.lower
        # the greedy trackers' worst ratio is the escape value itself: slowness explains it all
        pr["trivial"] = bool(all(abs(pr[f"{n}_min"] / pr["escape_from_start"] - 1) < 0.01
                                 for n in GREEDY))
        row["paper_instance"] = pr
    row["seconds"] = time.perf_counter() - t0
    if keep_traces:
        row["_traces"] = traces
    return row


@dataclass(frozen=True)
class TrackerStudy:
    """The rows of :func:`tracker_study` and the parameters that made them."""

    rows: tuple[dict[str, Any], ...]
    params: dict[str, Any]

    @property
    def claims_hold(self) -> dict[str, bool]:
        """Whether the construction claim and the control claim held on every row (the control
        claim only where ``alpha < 1``: at ``alpha = 1`` no finite speed can keep it, see
        :func:`tracker_study`)."""
        return {"construction": all(r["claim_construction"] for r in self.rows),
                "control (alpha < 1)": all(r["claim_control"] for r in self.rows
                                           if r["alpha"] < 1)}

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready (the traces are dropped)."""
        return {"params": self.params, "claims_hold": self.claims_hold,
                "rows": [{k: v for k, v in r.items() if not k.startswith("_")}
                         for r in self.rows]}

    def markdown(self) -> str:
        """The tables of ``benchmarks/results/theory.md`` (construction, control, beta < 1)."""
        p = self.params
        out = [
            f"Horizon 1.25 tau; greedy trackers decide {p['steps']} times and are evaluated at "
            f"{8} points per step; the offline optimum's resolution is doubled from "
            f"{p['dp_start']} steps until its certified bounds are within {p['gap']} (at most "
            f"{p['dp_max_steps']} steps). *min* is the smallest sampled Q/Q* (a time at which it "
            "is below alpha is a witness of failure); the offline optimum's [lower, upper] "
            "brackets the best any algorithm can do (upper < alpha certifies that no tracker "
            "keeps alpha). Control: the smallest factor c of the robot speed (c beta v) at which "
            "the offline optimum keeps alpha, certified for all t; 'keeps at' is the same for "
            "each greedy tracker (certified), '-' if none up to the largest factor "
            f"{max(p['control_factors'])}. At alpha = 1 no control can exist: the optimal "
            "placement jumps at t = d12/u, where one robot would have to move d12/2 in no "
            "time. For beta < 1 the moving target runs at u = beta v (matched), so that no "
            "robot is outrun; that instance is the beta = 1 instance with time stretched by "
            "1/beta, and its rows repeat the beta = 1 row (a check); the paper's instance for "
            "beta < 1 is the last table.",
            "",
            "| alpha | beta | u/v | chase min | look-ahead min | offline [lower, upper] "
            "(steps) | construction: no tracker keeps alpha | control c | offline at c "
            "[lower, upper] (steps) | chase keeps at | look-ahead keeps at | control keeps "
            "alpha |",
            "|---|---|---|---|---|---|---|---|---|---|---|---|",
        ]
        for r in self.rows:
            o = r["offline"]
            co = r.get("control_offline")
            last = r.get("control_last")
            if co:
                ctrl = f"[{co['lower']:.3f}, {co['upper']:.3f}] ({co['steps']})"
            elif last:
                ctrl = (f"none; at c = {last['factor']:g}: [{last['lower']:.3f}, "
                        f"{last['upper']:.3f}] ({last['steps']}), {last['verdict']}")
            else:
                ctrl = "-"
            out.append(
                f"| {r['alpha']:g} | {r['beta']:g} | {r['target_speed']:g} | "
                f"{r['chase_min']:.3f} | {r['look-ahead_min']:.3f} | "
                f"[{o['lower']:.3f}, {o['upper']:.3f}] ({o['steps']}) | "
                f"{'held' if r['claim_construction'] else 'NOT HELD'} | "
                f"{r['control_factor'] if r['control_factor'] else '-'} | {ctrl} | "
                f"{r['chase_keep_factor'] or '-'} | {r['look-ahead_keep_factor'] or '-'} | "
                f"{'held' if r['claim_control'] else _not_held(r)} |")
        small = [r for r in self.rows if "paper_instance" in r]
        if small:
            out += ["", "beta < 1 on the paper's instance (the moving target at v, faster than "
                    "the robots). Escape value: the worst Q/Q* by the horizon of robots that "
                    "start on the optimal placement (as the greedy trackers do) caused by the "
                    "target outrunning them alone; escape bound: the same for any tracker that "
                    "keeps alpha at t = 0 (robots start up to z_min/alpha ahead). The offline "
                    "optimum may give up alpha at t = 0 and place a robot ahead of the target, "
                    "so neither binds it:", "",
                    "| alpha | beta | chase min | look-ahead min | escape value | escape bound | "
                    "offline [lower, upper] | greedy failure is the escape (trivial) |",
                    "|---|---|---|---|---|---|---|---|"]
            for r in small:
                pr = r["paper_instance"]
                out.append(f"| {r['alpha']:g} | {r['beta']:g} | {pr['chase_min']:.3f} | "
                           f"{pr['look-ahead_min']:.3f} | {pr['escape_from_start']:.3f} | "
                           f"{pr['escape_bound']:.3f} | [{pr['offline_lower']:.3f}, "
                           f"{pr['offline_upper']:.3f}] | {'yes' if pr['trivial'] else 'no'} |")
        return "\n".join(out) + "\n"


def _not_held(row: dict[str, Any]) -> str:
    if row["alpha"] >= 1:
        return "not held (impossible at alpha = 1)"
    return "not held (undecided at this budget)"


def tracker_study(alphas: Sequence[float] = QUICK["alphas"],
                  betas: Sequence[float] = QUICK["betas"], *, k: int = 3,
                  steps: int = QUICK["steps"], dp_start: int = 32,
                  dp_max_steps: int = QUICK["dp_max_steps"], gap: float = 0.01,
                  control_factors: Sequence[float] = QUICK["control_factors"],
                  keep_traces: bool = False, progress: bool = False) -> TrackerStudy:
    """The trackers against ``alpha`` under the construction and in the control, per row.

    Claims per row: *construction* -- every greedy tracker drops below ``alpha`` (sampled
    witness) and the offline optimum's upper bound is below ``alpha`` (certified for every
    tracker); *control* -- at some factor of ``control_factors`` the offline optimum keeps
    ``alpha`` for all ``t`` (certified). At ``alpha = 1`` no control can exist: the optimal
    placement jumps at ``t = d12 / u`` (one robot would have to move ``d12 / 2`` in no time).
    """
    rows = []
    for a in alphas:
        for b in betas:
            row = tracker_row(a, b, k=k, steps=steps, dp_start=dp_start,
                              dp_max_steps=dp_max_steps, gap=gap,
                              control_factors=control_factors, keep_traces=keep_traces)
            rows.append(row)
            if progress:
                print(f"alpha={a:g} beta={b:g}: construction "
                      f"{'held' if row['claim_construction'] else 'NOT HELD'}, control "
                      f"{row['control_factor']} ({row['seconds']:.1f} s)", flush=True)
    params = {"alphas": list(alphas), "betas": list(betas), "k": k, "steps": steps,
              "dp_start": dp_start, "dp_max_steps": dp_max_steps, "gap": gap,
              "control_factors": list(control_factors), "horizon": "1.25 tau"}
    return TrackerStudy(tuple(rows), params)


def plot_construction(instance: LineInstance, path: str | Path, *, dpi: float | None = None
                      ) -> Path:
    """The instance on its line at ``t = 0`` and at ``tau``, with the reach of a robot that
    keeps ``alpha`` (``z_min / alpha`` at 0, ``1 / (alpha Q*(tau))`` at ``tau``), the far
    targets' pinned robots, and the travel the proof shows impossible."""
    from mgc import plotting

    inst = instance
    plotting.check_path(path, dpi=dpi)
    title = (rf"Theorem 1 construction, $k = {inst.k}$ robots, $n = {inst.n}$ targets "
             rf"($\alpha = {inst.alpha:g}$, $\beta = {inst.beta:g}$)")
    caption = (rf"Bars: where a robot watching the target with quality $\geq \alpha Q^*$ can be "
               rf"($z_{{min}}/\alpha$ at $t = 0$, $1/(\alpha Q^*(\tau))$ at $\tau = "
               rf"{inst.tau:.3g}$ s). Arrow: the travel $d_{{23}} - $ reaches $= "
               rf"{inst.required_travel:.3g}$ m that one robot must make, against "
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


def plot_tracker_study(study: TrackerStudy, path: str | Path, *, dpi: float | None = None
                       ) -> Path:
    """Worst ``Q/Q*`` against ``alpha``, one panel per ``beta``: greedy trackers (markers), the
    offline optimum's certified bracket (band) under the construction, and the offline optimum
    in the control (dashed), against the line ``Q/Q* = alpha``."""
    from mgc import plotting

    plotting.check_path(path, dpi=dpi)
    betas = sorted({r["beta"] for r in study.rows})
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
            rows = sorted((r for r in study.rows if r["beta"] == b), key=lambda r: r["alpha"])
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


def plot_convergence(convergences: dict[str, OfflineConvergence], path: str | Path, *,
                     dpi: float | None = None) -> Path:
    """The offline optimum's certified bounds against the time resolution, one line pair per
    labelled run (``{"alpha=0.5, construction": conv, ...}``)."""
    from mgc import plotting

    plotting.check_path(path, dpi=dpi)
    with plotting.figure(path, width="column", aspect=0.8, dpi=dpi,
                         title="Offline optimum: certified bounds",
                         caption="Solid: upper bound (no trajectory does better); dashed: "
                         "lower bound (a trajectory certified at every time); dotted: the "
                         r"run's $\alpha$.") as (fig, ax):
        for i, (label, conv) in enumerate(convergences.items()):
            steps = [r.steps for r in conv.runs]
            ax.plot(steps, [r.upper for r in conv.runs], color=plotting.color(i),
                    marker=plotting.marker(i), label=f"{label}")
            ax.plot(steps, [r.lower for r in conv.runs], color=plotting.color(i),
                    marker=plotting.marker(i), ls="--", mfc="none")
            ax.axhline(conv.final.trace.alpha, color=plotting.color(i), ls=":", lw=0.8)
        ax.set_xscale("log", base=2)
        plotting.axis_labels(ax, "time steps on the horizon", r"$\min_t Q/Q^*$")
        plotting.legend(ax, outside=False, fontsize=6)
    return Path(path)


def _write_csv(path: Path, rows: list[dict[str, Any]], columns: Sequence[str]) -> Path:
    import csv
    import io

    from mgc.files import write_text_atomic

    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(columns), extrasaction="ignore",
                            lineterminator="\n")
    writer.writeheader()
    for r in rows:
        writer.writerow({c: r.get(c) for c in columns})
    write_text_atomic(path, buf.getvalue())
    return path


def write_theory_section(out_dir: str | Path, *, preset: str = "quick",
                         formats: Sequence[str] = ("png", "svg"), dpi: float | None = None,
                         ks: Sequence[int] = (3, 4, 5, 6, 8), progress: bool = False
                         ) -> dict[str, Any]:
    """Run the Theory studies (``preset`` ``"quick"`` or ``"full"``) and write into
    ``out_dir`` (which must exist): the figures ``theory_theorem1``, ``theory_trackers``,
    ``theory_convergence`` and ``theory_construction_k5`` in each of ``formats``, and the
    tables ``theory_construction.csv`` and ``theory_trackers.csv``. Returns the file names,
    the claims (per row and overall), the markdown of the tracker table and the study itself.

    The figures' row is ``alpha = 0.5, beta = 1`` (both presets have it).
    """
    from mgc.errors import InvalidArgumentError
    from mgc.plotting import check_path
    from mgc.theory.line_world import plot_traces
    from mgc.validation import check_choice

    out = Path(out_dir)
    if not out.is_dir():
        raise InvalidArgumentError("out_dir", str(out), "must be an existing folder")
    params = dict({"quick": QUICK, "full": FULL}[check_choice("preset", preset,
                                                              ("quick", "full"))])
    for fmt in formats:  # refuse a bad format before the work
        check_path(out / f"check.{fmt}", dpi=dpi)
    table = construction_table(ks, samples=40)
    study = tracker_study(keep_traces=True, progress=progress, **params)
    row = next(r for r in study.rows if r["alpha"] == 0.5 and r["beta"] == 1.0)
    tr = row["_traces"]
    inst = construct(row["alpha"], row["beta"])
    figures: list[str] = []
    for fmt in formats:
        construction = [tr[("construction", n)] for n in GREEDY]
        construction.append(tr[("construction", "offline")].final.trace)
        control = [tr[("control", n)] for n in GREEDY if ("control", n) in tr]
        if ("control", "offline") in tr:
            control.append(tr[("control", "offline")].final.trace)
        convs = {r"construction": tr[("construction", "offline")]}
        if ("control", "offline") in tr:
            convs[f"control, {row['control_factor']:g}x speed"] = tr[("control", "offline")]
        for path in (plot_traces(construction, out / f"theory_theorem1.{fmt}", inst,
                                 control=control, dpi=dpi),
                     plot_tracker_study(study, out / f"theory_trackers.{fmt}", dpi=dpi),
                     plot_convergence(convs, out / f"theory_convergence.{fmt}", dpi=dpi),
                     plot_construction(construct(0.5, 1.0, k=5),
                                       out / f"theory_construction_k5.{fmt}", dpi=dpi)):
            figures.append(path.name)
    flat = []
    for r in study.rows:
        f = {k: v for k, v in r.items() if not isinstance(v, (dict, list)) and k[0] != "_"}
        f.update({f"offline_{k}": r["offline"][k] for k in ("lower", "upper", "steps")})
        co = r.get("control_offline") or {}
        f.update({f"control_offline_{k}": co.get(k) for k in ("lower", "upper", "steps")})
        flat.append(f)
    tcols = ["k", "n", "alpha", "beta", "target_speed", "d12", "d23", "spacing", "tau", "ok",
             "essential_steps", "travel_margin"]
    scols = ["alpha", "beta", "target_speed", "chase_min", "look-ahead_min", "offline_lower",
             "offline_upper", "offline_steps", "claim_construction", "control_factor",
             "control_offline_lower", "control_offline_upper", "control_offline_steps",
             "chase_keep_factor", "look-ahead_keep_factor", "claim_control"]
    tables = [_write_csv(out / "theory_construction.csv", table, tcols).name,
              _write_csv(out / "theory_trackers.csv", flat, scols).name]
    return {"figures": figures, "tables": tables, "claims": study.claims_hold,
            "construction_all_verified": all(r["ok"] for r in table),
            "markdown": study.markdown(), "study": study}
