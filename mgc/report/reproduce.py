"""``mgc reproduce``: every study, one report.

:func:`reproduce` runs, at the ``quick`` or ``full`` preset (:data:`PRESETS`):

1. one batch of study jobs on the runner (:func:`mgc.studies.run_jobs`: local processes or a
   Dask cluster, each finished job committed to the SQLite store at once): the solves of
   :mod:`mgc.report.optimum` and :mod:`mgc.report.adversarial`, the Theorem 1 tracker rows
   (:func:`mgc.theory.study.tracker_task`), the Section VII-A study
   (:func:`mgc.sensing.validation.section_vii_a_task`) and, with :mod:`mgc.search`, the worst
   counterexample cells;
2. the Section VI trials (:func:`mgc.sim.study.write_simulation_section`, on the same runner
   and store);
3. the sections: analysis, figures (PNG and SVG through :mod:`mgc.plotting`), CSV tables;
4. ``report.md`` and ``report.html`` (:mod:`mgc.report.document`) and the manifest.

A run that is interrupted (Ctrl-C, SIGTERM, a killed process) keeps every finished job in the
store (``DIR/.mgc/reproduce.sqlite`` unless ``store`` names another); running the same command
again computes only the rest. The output folder is handled by
:class:`mgc.report.document.Output`: a path that is not a directory is refused, nothing is
deleted, and only files the report wrote before (its manifest) are overwritten.
"""

from __future__ import annotations

import os
import platform
import sys
import time
import traceback
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

from mgc.report.document import Claim, Figure, Output, Report, Section, Table, render_html, \
    render_markdown

__all__ = ["PRESETS", "SECTIONS", "reproduce", "section_files", "STORE_NAME"]

#: What each preset runs (the study modules' own presets by name).
PRESETS: dict[str, dict[str, Any]] = {
    "quick": {"optimum": "quick", "adversarial": "quick", "theory": "quick",
              "theory_ks": (3, 4, 5, 6, 8), "sensing_quick": True, "simulation": "quick"},
    "full": {"optimum": "full", "adversarial": "full", "theory": "full",
             "theory_ks": (3, 4, 5, 6, 8), "sensing_quick": False, "simulation": "full"},
}

#: The sections, in the report's order: key -> title.
SECTIONS: dict[str, str] = {
    "optimum": "Greedy against the optimum",
    "adversarial": "Adversarial instances: where the guarantees are tight",
    "theory": "Theorem 1: no tracker keeps alpha",
    "sensing": "Sensing: Fig. 1(c) and Section VII-A",
    "simulation": "Simulation: Section VI",
}

#: The store inside the output folder (unless ``store`` is given).
STORE_NAME = os.path.join(".mgc", "reproduce.sqlite")

_THEORY_FIGURES = ("theory_theorem1", "theory_trackers", "theory_convergence",
                   "theory_construction_k5")
_THEORY_TABLES = ("theory_construction.csv", "theory_trackers.csv")
_SENSING_FIGURES = ("sensing_fig1c", "sensing_validation")
_SENSING_TABLES = ("sensing_footprint_camera.csv", "sensing_fitted_fov.csv",
                   "sensing_centroid.csv")


def section_files(formats: Sequence[str]) -> list[str]:
    """Every file a report may write into its folder (checked before any work)."""
    from mgc.report import adversarial, optimum
    from mgc.sim.study import FIGURES as SIM_FIGURES

    stems = (*optimum.FIGURES, *adversarial.FIGURES, *_THEORY_FIGURES, *_SENSING_FIGURES,
             *SIM_FIGURES)
    files = [f"{s}.{f}" for s in stems for f in formats]
    return files + [*optimum.TABLES, *adversarial.TABLES, *_THEORY_TABLES, *_SENSING_TABLES,
                    "sim_trials.csv", "sim_study.json", "report.md", "report.html"]


def _failed_section(key: str, title: str, exc: BaseException) -> Section:
    line = f"{type(exc).__name__}: {exc}"
    return Section(key, title, [f"This section failed: `{line}`."],
                   [Claim("the section was computed", False, line)])


# ---------------------------------------------------------------------------- sections
def _theory(out: Output, preset: str, rows: list[dict[str, Any]] | None,
            formats: Sequence[str], dpi: float | None, ks: Sequence[int]) -> Section:
    from mgc.theory.study import write_theory_section

    res = write_theory_section(out.path, preset=preset, formats=formats, dpi=dpi, ks=ks,
                               rows=rows)
    for name in res["figures"] + res["tables"]:
        out.claim(name)
    study = res["study"]
    rs = study.rows
    margin = max(r["offline"]["upper"] - r["alpha"] for r in rs)
    ctrl = [r for r in rs if r["alpha"] < 1]
    factors = sorted({r["control_factor"] for r in ctrl if r["control_factor"]})
    cl = [
        Claim("Theorem 1's construction holds for every k >= 3 tried (every step of the proof "
              "checked with numbers, Q* exact)", res["construction_all_verified"],
              f"k in {', '.join(map(str, ks))}, alpha in 0.1, 0.5, 1, beta in 0.1, 1, 10: "
              f"{len(ks) * 9} instances (theory_construction.csv)"),
        Claim("under the construction no tracker keeps alpha: the offline optimum's certified "
              "upper bound is below alpha on every (alpha, beta) row",
              res["claims"]["construction"],
              f"{len(rs)} rows; largest (upper bound - alpha) {margin:+.3f}; the greedy "
              "trackers' worst Q/Q* is below alpha on every row"
              if res["claims"]["construction"] else f"{len(rs)} rows; largest (upper - alpha) "
              f"{margin:+.3f}"),
        Claim("control: the same instance with faster robots lets the offline optimum keep "
              "alpha (alpha < 1), so the failure comes from the construction",
              res["claims"]["control (alpha < 1)"],
              f"{len(ctrl)} rows with alpha < 1; speed factors needed: "
              f"{', '.join(f'{c:g}' for c in factors) or 'none'}; rows without one: "
              f"{sum(1 for r in ctrl if not r['control_factor'])}"),
    ]
    text = [
        "Theorem 1 (Tokekar, Isler and Franchi, Section V): for every alpha and beta there is "
        "an instance on which no tracker with robots at beta times the targets' speed keeps "
        "Q(t) >= alpha Q*(t). The construction is built for k robots, k >= 3 (k - 3 far "
        "targets pin one robot each), and every step of the proof is checked with numbers. "
        "Three trackers run on it (a greedy re-planner chasing Q*, a one-step look-ahead, and "
        "the offline optimum over all robot trajectories with certified bounds), and a "
        "control run gives the robots c times the speed.",
        f"Preset `{preset}`: alpha in {', '.join(f'{a:g}' for a in study.params['alphas'])}, "
        f"beta in {', '.join(f'{b:g}' for b in study.params['betas'])}, offline optimum up to "
        f"{study.params['dp_max_steps']} time steps, control factors "
        f"{', '.join(f'{c:g}' for c in study.params['control_factors'])}.",
    ]
    figs = [Figure("theory_theorem1", r"Q(t) and Q*(t) on the construction (alpha = 0.5, beta = 1) "
                   "and in the control run.", tuple(formats)),
            Figure("theory_trackers", "Worst Q/Q* against alpha, per beta: trackers, the offline "
                   "optimum's certified bracket, the control.", tuple(formats)),
            Figure("theory_convergence", "The offline optimum's certified bounds against the "
                   "time resolution.", tuple(formats)),
            Figure("theory_construction_k5", "The construction for k = 5 robots on its line.",
                   tuple(formats))]
    tables = [Table("theory_construction.csv", "Every constructed instance and whether its proof "
                    "checks:", ()),
              Table("theory_trackers.csv", "The trackers per (alpha, beta):", ())]
    return Section("theory", "Theorem 1: no tracker keeps alpha", text, cl, figs, tables,
                   extra_markdown=res["markdown"])


def _sensing(out: Output, quick: bool, result: dict[str, Any] | None, formats: Sequence[str],
             dpi: float | None) -> Section:
    from mgc.sensing.validation import PAPER, write_sensing_section

    res = write_sensing_section(out.path, quick=quick, formats=formats, dpi=dpi, result=result)
    for name in res["figures"] + res["tables"]:
        out.claim(name)
    r = res["result"]
    fp = r["footprint_camera"]["horizontal"]
    pooled = fp["pooled"]
    fit = next((m for m in r["fitted_fov"] if len(m["heights_m"]) > 1), r["fitted_fov"][0])
    cen = r["centroid"]["footprint camera"]
    area, err = pooled["mean_area_m2"], pooled["mean_centroid_error_m"]
    cl = [
        Claim(f"the mean uncertainty-region area {PAPER['mean_area_m2']} m^2 of Section VII-A "
              "is reproduced by the model at the camera of the paper's footprint (within 10%)",
              abs(area - PAPER["mean_area_m2"]) <= 0.1 * PAPER["mean_area_m2"],
              f"half-angle {r['footprint_half_angle_deg']:.2f} deg (footprint radius sqrt(2) m at "
              f"2.5 m), HFOV {fp['camera']['horizontal_fov_deg']:.1f} deg: predicted "
              f"{area:.3f} m^2 pooled over {', '.join(f'{h:g}' for h in PAPER['heights_m'])} m"),
        Claim("a field of view exists at which the model's mean area is 0.46 m^2 (a fitted "
              "number, not a match)", fit.get("mean_area_m2") is not None and
              abs(fit["mean_area_m2"] - PAPER["mean_area_m2"]) <= 0.01 * PAPER["mean_area_m2"],
              f"fitted HFOV {fit['fov_deg']:.1f} deg (bisection, {fit['samples']} targets a "
              f"step): area {fit.get('mean_area_m2', float('nan')):.3f} m^2, centroid error "
              f"{fit.get('mean_centroid_error_m', float('nan')):.3f} m"),
        Claim(f"the mean centroid error {PAPER['mean_centroid_error_m']} m is reproduced "
              "(within 10%)", abs(err - PAPER["mean_centroid_error_m"])
              <= 0.1 * PAPER["mean_centroid_error_m"],
              f"predicted {err:.3f} m at the footprint camera"),
        Claim("the centroid-error gap cannot close within the stated error bounds (every error "
              "at its bound gives less than 0.28 m)", cen["corners"] < PAPER["mean_centroid_error_m"],
              f"all errors at their bounds: {cen['corners']:.3f} m; factor each source would "
              "need alone: " + ", ".join(f"{k} x{v:.1f}" for k, v in cen["scale_needed"].items()
                                          if isinstance(v, (int, float)))),
    ]
    s = res["fig1c_summary"]
    text = [
        "Section III's camera model: the uncertainty region of a target seen by a camera with "
        "pose and pixel errors (Fig. 1(c)), and the Section VII-A validation stated honestly: "
        "the paper gives no field of view, so the model is run at the camera its footprint "
        "implies and the field of view needed to match 0.46 m^2 is reported as a fit.",
        f"Fig. 1(c) map: the uncertainty-region area ranges from {s['min_area_m2']:.3g} to "
        f"{s['max_area_m2']:.3g} m^2 (mean {s['mean_area_m2']:.3g} m^2) over the "
        f"{s['points_in_view']} grid points in view.",
        f"The centroid-error gap: at the footprint camera the model's mean centroid error is "
        f"{err:.3f} m against the paper's {PAPER['mean_centroid_error_m']} m, and "
        f"{cen['corners']:.3f} m with every error at its stated bound, so the stated bounds "
        "cannot explain it. Likely causes: true errors well beyond the stated bounds (the "
        "factor each source would need alone is in the last claim), or error sources the "
        "model leaves out (the paper does not say how the balls were detected in the image, "
        "nor give its camera).",
        f"{'Quick' if quick else 'Full'} size: {r['samples']} targets a case.",
    ]
    figs = [Figure("sensing_fig1c", "Fig. 1(c): area of the uncertainty region over the image.",
                   tuple(formats)),
            Figure("sensing_validation", "Section VII-A: the model at the footprint camera, the "
                   "fitted field of view and the centroid-error gap.", tuple(formats))]
    tables = [Table(n, n.removesuffix(".csv").replace("_", " ") + ":", ()) for n in res["tables"]]
    return Section("sensing", "Sensing: Fig. 1(c) and Section VII-A", [t for t in text if t],
                   cl, figs, tables)


def _simulation(out: Output, preset: str | dict[str, Any], store: Any, workers: int | None,
                scheduler: str | None, formats: Sequence[str], dpi: float | None,
                progress: bool, command: str) -> Section:
    from mgc.sim.study import write_simulation_section

    params = preset if isinstance(preset, dict) else None
    res = write_simulation_section(out.path, quick=preset == "quick", params=params,
                                   store=store, workers=workers, scheduler=scheduler,
                                   formats=formats, dpi=dpi, progress=progress, command=command)
    for name in res["figures"] + res["tables"]:
        out.claim(name)
    st = res["study"]
    p = st["params"]
    cl = [Claim(c["claim"], c["held"], c["evidence"]) for c in res["claims"]]
    text = [
        "Section VI with the simulator (`mgc.sim`): 8 robots at 3.5 m over 50 targets in a "
        "20 m world by default, rounds of 2 s, greedy in the loop; every trial is a study job "
        "(trial t of every grid point on seed t: the same target paths everywhere, so "
        "differences are paired). A claim holds when its paired 95% confidence interval is on "
        "the claimed side of 0.",
        f"{p['trials']} trials a point, {p['rounds']} rounds a trial"
        + (" -- too few trials for every interval to settle: the claims marked undecided "
           "here are settled by the full run (20 trials a point)." if p["trials"] < 10 else "."),
    ]
    figs = [Figure("sim_fig4", "Fig. 4 reproduced: targets tracked and quality against the "
                   "team size.", tuple(formats)),
            Figure("sim_fig5", "Fig. 5 reproduced: tracked over time as the targets spread.",
                   tuple(formats)),
            Figure("sim_planners", "Planners in the loop: exact (ilp), greedy, local search, "
                   "random, stay.", tuple(formats)),
            Figure("sim_altitude", "Altitude: more targets, each seen worse.", tuple(formats))]
    tables = [Table("sim_trials.csv", "Every trial:", ()),
              Table("sim_study.json", "The study's numbers (JSON):", ())]
    md = res["markdown"]
    md = md.split("\n## Fig. 4(a)", 1)
    extra = ("## Fig. 4(a)" + md[1]) if len(md) == 2 else ""
    return Section("simulation", "Simulation: Section VI", text, cl, figs, tables,
                   extra_markdown=extra.replace("## ", "### "))


# ---------------------------------------------------------------------------- the run
def reproduce(out_dir: str | os.PathLike[str], *, quick: bool = False,
              workers: int | None = None, scheduler: str | None = None,
              dpi: float | None = None, store: str | os.PathLike[str] | None = None,
              formats: Sequence[str] = ("png", "svg"), progress: bool = False,
              log: Callable[[str], None] | None = None, command: str | None = None,
              sections: Sequence[str] | None = None,
              presets: dict[str, Any] | None = None) -> dict[str, Any]:
    """Run every study and write the report into ``out_dir`` (see the module docstring).

    ``sections`` (keys of :data:`SECTIONS`) runs only those; ``presets`` overrides entries of
    the preset (``{"optimum": {...}}``: a study module's preset dict): both are for small
    runs such as the tests' (the command line has ``--sections``, not ``presets``).

    Returns ``{"report": Report, "files": [...], "seconds", "failed_sections",
    "job_errors", "timings", "jobs": {"computed", "from_store", "total"}}``.
    """
    from mgc.errors import InvalidArgumentError
    from mgc.plotting import check_path
    from mgc.report import adversarial, optimum
    from mgc.sensing.validation import section_vii_a_task  # noqa: F401 - importable here
    from mgc.studies.jobs import Job
    from mgc.studies.runner import run_jobs
    from mgc.studies.store import Store
    from mgc.theory.study import tracker_jobs_params
    from mgc.validation import check_int

    t0 = time.perf_counter()
    say = log or (lambda text: None)
    name = "quick" if quick else "full"
    preset = {**PRESETS[name], **(presets or {})}
    chosen = tuple(SECTIONS) if sections is None else tuple(sections)
    for key in chosen:
        if key not in SECTIONS:
            raise InvalidArgumentError("sections", key, f"must be among {', '.join(SECTIONS)}")
    if workers is not None:
        check_int("--workers", workers, minimum=0)
    if workers is not None and scheduler is not None:
        raise InvalidArgumentError("--scheduler", scheduler, "give --workers or --scheduler, not both")
    out = Output(out_dir)
    for fmt in formats:
        check_path(out.path / f"check.{fmt}", dpi=dpi)
    out.check(section_files(formats))
    command = command or f"mgc reproduce{' --quick' if quick else ''} --out {out_dir}"
    store_path = Path(store) if store is not None else out.path / STORE_NAME
    if store is None:
        store_path.parent.mkdir(exist_ok=True)

    opt_plan = optimum.plan(preset["optimum"]) if "optimum" in chosen else None
    adv_plan = adversarial.plan(preset["adversarial"]) if "adversarial" in chosen else None
    theory_jobs = [Job("mgc.theory.study:tracker_task", p,
                       labels={"file": f"theorem1 alpha={p['alpha']:g} beta={p['beta']:g}"})
                   for p in tracker_jobs_params(preset["theory"])] if "theory" in chosen else []
    sensing_jobs = [Job("mgc.sensing.validation:section_vii_a_task",
                        {"quick": preset["sensing_quick"]}, labels={"file": "section VII-A"})
                    ] if "sensing" in chosen else []
    worst = adversarial.worst_jobs(adv_plan.preset) if adv_plan is not None else []
    # The slow jobs first, so that the many small solves fill the workers around them.
    jobs = [*theory_jobs, *sensing_jobs, *worst,
            *(opt_plan.all_jobs if opt_plan else []), *(adv_plan.all_jobs if adv_plan else [])]
    timings: dict[str, float] = {}
    n_jobs = len({j.key for j in jobs})  # the same solve may serve two sections
    with Store(store_path) as st:
        say(f"mgc reproduce: {n_jobs} study jobs (store {store_path})")
        t = time.perf_counter()
        rep = run_jobs(jobs, store=st, workers=workers, scheduler=scheduler, progress=progress)
        timings["jobs"] = time.perf_counter() - t
        say(f"  jobs: {rep.computed} computed, {rep.from_store} from the store, {rep.errors} "
            f"errors ({timings['jobs']:.1f} s)")
        outcomes = {o.job.key: o for o in rep.outcomes}
        sections: list[Section] = []
        failed: list[str] = []

        def build(key: str, title: str, fn: Callable[[], Section]) -> None:
            t = time.perf_counter()
            try:
                sec = fn()
            except KeyboardInterrupt:
                raise
            except Exception as exc:  # noqa: BLE001 - a failed section is reported, the rest go on
                if os.environ.get("MGC_REPORT_DEBUG"):
                    traceback.print_exc()
                sec = _failed_section(key, title, exc)
                failed.append(f"{title}: {type(exc).__name__}: {exc}")
            sec.seconds = time.perf_counter() - t
            timings[key] = sec.seconds
            sections.append(sec)
            say(f"  {title}: {sec.seconds:.1f} s")

        def theory_rows() -> list[dict[str, Any]]:
            bad = [outcomes[j.key].error for j in theory_jobs if not outcomes[j.key].ok]
            if bad:
                raise RuntimeError(f"a Theorem 1 row failed: {bad[0]}")
            return [outcomes[j.key].record for j in theory_jobs]

        def sensing_result() -> dict[str, Any]:
            o = outcomes[sensing_jobs[0].key]
            if not o.ok:
                raise RuntimeError(f"the Section VII-A study failed: {o.error}")
            return o.record

        builders = {
            "optimum": lambda: optimum.write_section(opt_plan, outcomes, out, formats=formats,
                                                     dpi=dpi),
            "adversarial": lambda: adversarial.write_section(adv_plan, outcomes, out,
                                                             formats=formats, dpi=dpi),
            "theory": lambda: _theory(out, preset["theory"], theory_rows(), formats, dpi,
                                      preset["theory_ks"]),
            "sensing": lambda: _sensing(out, preset["sensing_quick"], sensing_result(),
                                        formats, dpi),
            "simulation": lambda: _simulation(out, preset["simulation"], st, workers,
                                              scheduler, formats, dpi, progress, command),
        }
        for key in chosen:
            build(key, SECTIONS[key], builders[key])
    seconds = time.perf_counter() - t0
    try:
        load = os.getloadavg()
    except OSError:
        load = None
    import mgc

    preamble = [
        "Tokekar, Isler and Franchi, *Multi-Target Visual Tracking With Aerial Robots* (IROS "
        "2014), reproduced with mgc, and the study the paper did not do: greedy against the "
        "proven optimum. Every verdict below is computed by this run from its own numbers.",
        f"Generated by `{command}` (preset `{name}`) with mgc {mgc.__version__}, Python "
        f"{platform.python_version()}, in {seconds:.0f} s on {os.cpu_count()} CPUs"
        + (f" (load average {load[0]:.1f} at the end)" if load else "") + f"; {n_jobs} "
        f"study jobs ({rep.computed} computed in this run, {rep.from_store} from the store) "
        "plus the simulation's trials. Figures: PNG (embedded in report.html) and SVG; tables: "
        "CSV, all in this folder.",
    ]
    if failed:
        preamble.append("**Failed sections**: " + "; ".join(failed))
    report = Report("mgc: the paper reproduced, and greedy against the optimum", preamble,
                    sections)
    missing = [f for f in report.files if not (out.path / f).is_file()]
    if missing:
        failed.append(f"files the report links are missing: {', '.join(missing[:5])}")
    out.write_text("report.md", render_markdown(report))
    out.write_text("report.html", render_html(report, out.path))
    out.finish({"command": command, "preset": name, "seconds": seconds,
                "timings": timings, "load_average": list(load) if load else None,
                "python": sys.version.split()[0], "mgc": mgc.__version__})
    return {"report": report, "files": list(out.written), "seconds": seconds,
            "failed_sections": failed, "job_errors": rep.errors, "timings": timings,
            "jobs": {"computed": rep.computed, "from_store": rep.from_store, "total": n_jobs}}
