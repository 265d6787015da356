"""Sensing: Fig. 1(c) and Section VII-A, stated honestly -- the report's Sensing section.

The model is :mod:`mgc.sensing` (the camera, the uncertainty regions) and the Section VII-A
computation :func:`mgc.sensing.validation.section_vii_a` (one study job,
:func:`~mgc.sensing.validation.section_vii_a_task`); the Fig. 1(c) map is
:func:`mgc.sensing.maps.uncertainty_map`. The verdicts, from the job's numbers: the paper's
mean region area (0.46 m^2) and mean centroid error (0.28 m) are reproduced by the model at
the camera of the paper's footprint (within :data:`MATCH`; both are not), and, beyond the
paper, the centroid-error gap cannot close within the stated error bounds. The field of view
at which the model's area is 0.46 m^2 is a fit: the section reports it as a number.

Documents (committed in ``benchmarks/results/``, written by ``python analysis/study.py
--document NAME``): :func:`validation_document` (the full Section VII-A table with the
sensitivity grid, :func:`sensitivity_grid`) and :func:`fig1c_document`.
"""

from __future__ import annotations

import csv
import io
import json
import time
import warnings
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from mgc import plotting
from mgc.report import sensing_checks
from mgc.errors import InvalidArgumentError
from mgc.files import write_text_atomic
from mgc.report.document import FINDING, PAPER, Claim, Figure, Output, Section, Table
from mgc.report.study import Study, StudyPlan, records
from mgc.sensing import Camera, SensingMap, Uncertainty
from mgc.sensing.maps import plot_uncertainty_map, uncertainty_map
from mgc.sensing.validation import PAPER as PAPER_NUMBERS
from mgc.sensing.validation import evaluate_case, make_draws, pooled, section_vii_a
from mgc.studies import Store, run_jobs
from mgc.studies.jobs import Job

__all__ = ["QUICK", "FULL", "MATCH", "SensingStudy", "STUDY", "claims", "plot_section_vii_a",
           "write_sensing_section", "sensitivity_grid", "validation_markdown",
           "validation_document", "fig1c", "fig1c_document"]

#: Sizes: targets a case (``samples``), for the field-of-view bisections and the centroid
#: analysis, the figure's field-of-view sweep, and the Fig. 1(c) grid (``quick``: seconds;
#: ``full``: minutes).
QUICK: dict[str, Any] = {"samples": 200, "fit_samples": 100, "centroid_samples": 60,
                         "sweep": (50, 59, 80, 100, 120), "map_grid": 15}
FULL: dict[str, Any] = {"samples": 2000, "fit_samples": 2000, "centroid_samples": 1000,
                        "map_grid": 41}

#: A number of the paper is reproduced when the model's is within this of it (relative).
MATCH = 0.10

FIGURES = ("sensing_fig1c", "sensing_validation")
TABLES = ("sensing_footprint_camera.csv", "sensing_fitted_fov.csv", "sensing_centroid.csv")


# ---------------------------------------------------------------------------- claims
def _fitted(r: Mapping[str, Any]) -> Mapping[str, Any]:
    """The field of view fitted to the pooled heights (the first with several heights)."""
    return next((m for m in r["fitted_fov"] if len(m["heights_m"]) > 1), r["fitted_fov"][0])


def claims(result: Mapping[str, Any]) -> list[Claim]:
    """The verdicts from :func:`~mgc.sensing.validation.section_vii_a`'s numbers: the paper's
    area and centroid error at the footprint camera, and the gap within the stated bounds."""
    fp = result["footprint_camera"]["horizontal"]
    area = fp["pooled"]["mean_area_m2"]
    err = fp["pooled"]["mean_centroid_error_m"]
    cen = result["centroid"]["footprint camera"]
    paper_area, paper_err = PAPER_NUMBERS["mean_area_m2"], PAPER_NUMBERS["mean_centroid_error_m"]
    heights = ", ".join(f"{h:g}" for h in PAPER_NUMBERS["heights_m"])
    return [
        Claim(f"the mean uncertainty-region area {paper_area} m^2 of Section VII-A is "
              f"reproduced by the model at the camera of the paper's footprint (within "
              f"{MATCH:.0%})", abs(area - paper_area) <= MATCH * paper_area,
              f"half-angle {result['footprint_half_angle_deg']:.2f} deg (footprint radius "
              f"sqrt(2) m at 2.5 m), HFOV {fp['camera']['horizontal_fov_deg']:.1f} deg: "
              f"predicted {area:.3f} m^2 pooled over {heights} m", PAPER),
        Claim(f"the mean centroid error {paper_err} m of Section VII-A is reproduced by the "
              f"model at that camera (within {MATCH:.0%})",
              abs(err - paper_err) <= MATCH * paper_err,
              f"predicted {err:.3f} m pooled over {heights} m", PAPER),
        Claim(f"the centroid-error gap cannot close within the stated error bounds (every "
              f"error at its bound gives less than {paper_err} m)", cen["corners"] < paper_err,
              f"all errors at their bounds: {cen['corners']:.3f} m; factor each source would "
              "need alone: " + ", ".join(f"{k} x{v:.1f}" for k, v in cen["scale_needed"].items()
                                          if isinstance(v, (int, float))), FINDING),
    ]


# ---------------------------------------------------------------------------- figures
def plot_section_vii_a(result: dict[str, Any], path: str | Path, *,
                       dpi: float | None = None) -> Path:
    """Mean region area (left) and mean centroid error (right) against the horizontal field of
    view, per height and pooled, with the paper's 0.46 m^2 and 0.28 m, the footprint camera
    (predicted, nothing fitted) and the field of view fitted to 0.46 m^2."""
    plotting.check_path(path, dpi=dpi)
    sweep = result["sweep"]
    if not sweep:
        raise InvalidArgumentError("result", "no sweep", "run section_vii_a with a sweep")
    fovs = [s["hfov_deg"] for s in sweep]
    heights = [r["height_m"] for r in sweep[0]["rows"]]
    fp = result["footprint_camera"]["horizontal"]["camera"]["horizontal_fov_deg"]
    fit = result["fitted_fov"][0].get("fov_deg")
    with plotting.figure(path, width="page", ncols=2, aspect=0.75, dpi=dpi,
                         title="Sensing model against Section VII-A (no field of view given)",
                         caption=f"640x480 camera, Section VII-A bounds, {result['samples']} "
                         "targets uniform over the image per height. Dotted: the paper's "
                         "numbers; dash-dot: the camera of the paper's footprint "
                         rf"($\sqrt{{2}}$ m at 2.5 m, HFOV {fp:.1f}$^\circ$, a prediction); "
                         + (f"dashed: the HFOV fitted to 0.46 m$^2$ ({fit:.1f}$^\\circ$)."
                            if fit else "")) as (fig, (left, right)):
        for ax, key, paper, label in (
                (left, "mean_area_m2", PAPER_NUMBERS["mean_area_m2"], r"mean region area (m$^2$)"),
                (right, "mean_centroid_error_m", PAPER_NUMBERS["mean_centroid_error_m"],
                 "mean centroid error (m)")):
            for i, h in enumerate(heights):
                ax.plot(fovs, [s["rows"][i][key] for s in sweep], marker=plotting.marker(i),
                        color=plotting.color(i), label=f"{h:g} m")
            ax.plot(fovs, [s["pooled"][key] for s in sweep], color="black", lw=1.8,
                    label="pooled")
            ax.axhline(paper, color=plotting.color(3), ls=":", lw=1.2, label="paper")
            ax.axvline(fp, color="grey", ls="-.", lw=0.9)
            if fit:
                ax.axvline(fit, color="grey", ls="--", lw=0.9)
            plotting.axis_labels(ax, r"horizontal field of view ($^\circ$)", label)
        plotting.legend(left)
    return Path(path)


# ---------------------------------------------------------------------------- section
def _table(path: Path, rows: Sequence[Mapping[str, Any]]) -> None:
    buf = io.StringIO()
    writer = csv.DictWriter(buf, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    write_text_atomic(path, buf.getvalue())


def _tables(result: Mapping[str, Any]) -> dict[str, list[dict[str, Any]]]:
    fp_rows = [{"reading": axis, "hfov_deg": fp["camera"]["horizontal_fov_deg"],
                "height_m": r["height_m"], "mean_area_m2": r["mean_area_m2"],
                "mean_centroid_error_m": r["mean_centroid_error_m"],
                "std_centroid_error_m": r["std_centroid_error_m"]}
               for axis, fp in result["footprint_camera"].items()
               for r in [*fp["rows"], fp["pooled"]]]
    fit_rows = [{"heights_m": " ".join(map(str, m["heights_m"])), "fitted_hfov_deg": m["fov_deg"],
                 "mean_area_m2": m.get("mean_area_m2"),
                 "mean_centroid_error_m": m.get("mean_centroid_error_m")}
                for m in result["fitted_fov"]]
    cen_rows = [{"camera": name, "hfov_deg": c["camera"]["horizontal_fov_deg"],
                 "none": c["none"], **{f"{k} alone": v for k, v in c["alone"].items()},
                 "all": c["all"], "corners": c["corners"],
                 **{f"scale for 0.28 m: {k}": v for k, v in c["scale_needed"].items()}}
                for name, c in result["centroid"].items()]
    return dict(zip(TABLES, (fp_rows, fit_rows, cen_rows)))


def _write(result: Mapping[str, Any], smap: SensingMap, folder: Path, formats: Sequence[str],
           dpi: float | None) -> list[str]:
    """The figures and tables into ``folder``; their names."""
    names = []
    for fmt in formats:
        names.append(plot_uncertainty_map(smap, folder / f"sensing_fig1c.{fmt}", dpi=dpi).name)
        names.append(plot_section_vii_a(result, folder / f"sensing_validation.{fmt}",
                                        dpi=dpi).name)
    for name, rows in _tables(result).items():
        _table(folder / name, rows)
        names.append(name)
    return names


class SensingStudy(Study):
    """Fig. 1(c) and Section VII-A (the module docstring)."""

    key = "sensing"
    title = "Sensing: Fig. 1(c) and Section VII-A"
    presets = {"quick": QUICK, "full": FULL}
    figures = FIGURES
    tables = TABLES

    @property
    def documents(self) -> dict[str, Any]:  # type: ignore[override]
        return {"sensing_validation": validation_document, "sensing_fig1c": fig1c_document,
                "sensing_tradeoff": sensing_checks.tradeoff_document,
                "sensing_approximation": sensing_checks.approximation_document}

    def plan(self, preset: Mapping[str, Any]) -> StudyPlan:
        p = dict(preset)
        size = {k: list(v) if isinstance(v, tuple) else v for k, v in p.items()
                if k != "map_grid"}
        job = Job("mgc.sensing.validation:section_vii_a_task", size,
                  labels={"file": "section VII-A"})
        return StudyPlan(self.key, p, slow=[job], priority=2)

    def analyse(self, plan: StudyPlan, outcomes: Mapping[str, Any]) -> dict[str, Any]:
        (result,) = records(outcomes, plan.slow, "the Section VII-A study")
        return {"params": plan.preset, "result": result}

    def claims(self, data: Mapping[str, Any]) -> list[Claim]:
        return claims(data["result"])

    def write(self, data: Mapping[str, Any], out: Output, *, formats: Sequence[str] = ("png", "svg"),
              dpi: float | None = None) -> Section:
        r = data["result"]
        smap = uncertainty_map(grid=data["params"]["map_grid"])
        for name in self.files(formats):  # checked (and recorded) before they are written
            out.claim(name)
        _write(r, smap, out.path, formats, dpi)
        fp = r["footprint_camera"]["horizontal"]["pooled"]
        fit = _fitted(r)
        cen = r["centroid"]["footprint camera"]
        s = smap.summary()
        paper_area = PAPER_NUMBERS["mean_area_m2"]
        fitted = (f"The field of view at which the model's pooled mean area is {paper_area} "
                  f"m^2 is a fit, not a match: HFOV {fit['fov_deg']:.1f} deg (bisection, "
                  f"{fit['samples']} targets a step), where the centroid error is "
                  f"{fit['mean_centroid_error_m']:.3f} m." if fit.get("fov_deg") is not None
                  else f"No field of view in {fit['range_deg']} deg gives {paper_area} m^2.")
        text = [
            "Section III's camera model: the uncertainty region of a target seen by a camera "
            "with pose and pixel errors (Fig. 1(c)), and the Section VII-A validation stated "
            "honestly: the paper gives no field of view, so the model is run at the camera its "
            "footprint implies and the field of view needed to match 0.46 m^2 is reported as a "
            "fit.",
            f"Fig. 1(c) map: the uncertainty-region area ranges from {s['min_area_m2']:.3g} to "
            f"{s['max_area_m2']:.3g} m^2 (mean {s['mean_area_m2']:.3g} m^2) over the "
            f"{s['points_in_view']} grid points in view.",
            fitted,
            f"The centroid-error gap: at the footprint camera the model's mean centroid error "
            f"is {fp['mean_centroid_error_m']:.3f} m against the paper's "
            f"{PAPER_NUMBERS['mean_centroid_error_m']} m, and {cen['corners']:.3f} m with every "
            "error at its stated bound, so the stated bounds cannot explain it. Likely causes: "
            "true errors well beyond the stated bounds (the factor each source would need alone "
            "is in the last claim), or error sources the model leaves out (the paper does not "
            "say how the balls were detected in the image, nor give its camera).",
            f"Size: {r['samples']} targets a case.",
        ]
        figs = [Figure("sensing_fig1c", "Fig. 1(c): area of the uncertainty region over the "
                       "image.", tuple(formats)),
                Figure("sensing_validation", "Section VII-A: the model at the footprint "
                       "camera, the fitted field of view and the centroid-error gap.",
                       tuple(formats))]
        tables = [Table(n, n.removesuffix(".csv").replace("_", " ") + ":", ()) for n in TABLES]
        return Section(self.key, self.title, text, self.claims(data), figs, tables)


#: The section.
STUDY = SensingStudy()


def write_sensing_section(out_dir: str | Path, *, quick: bool = True, formats=("png", "svg"),
                          dpi: float | None = None,
                          result: dict[str, Any] | None = None) -> dict[str, Any]:
    """Deprecated: the Sensing section through :data:`STUDY` (``mgc reproduce --sections
    sensing``). Writes its figures and tables into ``out_dir`` (which must exist) at the
    quick or full size; ``result`` is :func:`~mgc.sensing.validation.section_vii_a`'s when
    computed already."""
    warnings.warn("write_sensing_section is deprecated: use mgc.report.sensing.STUDY (mgc "
                  "reproduce --sections sensing)", DeprecationWarning, stacklevel=2)
    out = Path(out_dir)
    if not out.is_dir():
        raise InvalidArgumentError("out_dir", str(out), "must be an existing folder")
    for fmt in formats:
        plotting.check_path(out / f"check.{fmt}", dpi=dpi)
    p = STUDY.preset("quick" if quick else "full")
    if result is None:
        with Store(":memory:") as store:
            pl = STUDY.plan(p)
            outcomes = {o.job.key: o for o in run_jobs(pl.all_jobs, store=store,
                                                       workers=0).outcomes}
        result = STUDY.analyse(pl, outcomes)["result"]
    smap = uncertainty_map(grid=p["map_grid"])
    names = _write(result, smap, out, formats, dpi)
    return {"figures": [n for n in names if n not in TABLES], "tables": list(TABLES),
            "result": result, "fig1c_summary": smap.summary()}


# ---------------------------------------------------------------------------- documents
def sensitivity_grid(*, fovs=(60.0, 70.0, 90.0), axes=("horizontal", "diagonal", "vertical"),
             heights=(1.0, 1.5), resolution=(640, 480), samples: int = 2000,
             max_samples: int = 200, rng: int = 2014, yaw_samples: int = 5) -> dict[str, Any]:
    """The sensitivity table: one row per (FOV axis, FOV, height), plus pooled rows."""
    unc = Uncertainty.section_vii()
    draws = make_draws(samples, rng)
    rows, pools = [], []
    for axis in axes:
        for fov in fovs:
            cam = Camera.from_fov(resolution[0], resolution[1], fov, axis=axis)
            case = []
            for h in heights:
                r = evaluate_case(cam, h, unc, draws, max_samples=max_samples,
                                  yaw_samples=yaw_samples)
                r.update(fov_deg=float(fov), axis=axis, hfov_deg=cam.horizontal_fov_deg)
                case.append(r)
            rows.extend(case)
            p = pooled(case)
            p.update(fov_deg=float(fov), axis=axis, hfov_deg=cam.horizontal_fov_deg)
            pools.append(p)
    return {"resolution": list(resolution), "samples_per_case": samples, "rng": rng,
            "yaw_samples": yaw_samples, "rows": rows, "pooled": pools}


def _f(x: float | None, fmt: str = ".3f") -> str:
    return "-" if x is None else format(x, fmt)


def validation_markdown(result: dict[str, Any], seconds: float, command: str) -> str:
    """The committed table (see the module docstring for its sections)."""
    p = PAPER_NUMBERS
    u = result["uncertainty"]
    lines = [
        "# Sensing model vs Section VII-A (Tokekar, Isler, Franchi, IROS 2014)", "",
        f"Bounds ±{u['pixels']:g} px, ±{100 * u['x']:g} cm per axis, ±pi/18 yaw, ±pi/48 roll and "
        f"pitch; camera {result['resolution'][0]}x{result['resolution'][1]} px; "
        f"{result['samples']} targets uniform over the image per case (common random numbers, "
        f"seed {result['rng']}); true pose level, estimate = truth + uniform error in the "
        f"bounds (`mgc.sensing.validation`). Generated by `{command}` in "
        f"{seconds:.0f} s; figure `sensing_validation.png`.", "",
        f"Paper: mean area **{p['mean_area_m2']} m^2**, mean centroid error "
        f"**{p['mean_centroid_error_m']} m** (std {p['std_centroid_error_m']} m), "
        f"{p['images']} images at 1 m and 1.5 m. **The paper states no field of view.**", "",
        "## 1. The camera of the paper's footprint (a prediction: nothing fitted)", "",
        f"Section VII-B: a footprint of radius sqrt(2) m at 2.5 m, so a half-angle of "
        f"atan(sqrt(2)/2.5) = {result['footprint_half_angle_deg']:.2f} deg. Read as the "
        "footprint's half-width (horizontal) or its half-diagonal (the image inscribed in the "
        "disk):", "",
        "| reading | HFOV x VFOV (deg) | height (m) | mean area (m^2) | Fig. 1(c) max area "
        "(m^2) | centroid error (m) | std (m) | paper area / model | paper error / model |",
        "|---|---|---|---|---|---|---|---|---|"]
    for axis, fp in result["footprint_camera"].items():
        cam = fp["camera"]
        for r in [*fp["rows"], fp["pooled"]]:
            lines.append(
                f"| {axis} | {cam['horizontal_fov_deg']:.1f} x {cam['vertical_fov_deg']:.1f} | "
                f"{r['height_m']} | {r['mean_area_m2']:.3f} | "
                f"{_f(r.get('mean_fig1c_max_area_m2'))} | {r['mean_centroid_error_m']:.3f} | "
                f"{r['std_centroid_error_m']:.3f} | "
                f"{p['mean_area_m2'] / r['mean_area_m2']:.2f} | "
                f"{p['mean_centroid_error_m'] / r['mean_centroid_error_m']:.2f} |")
    lines += ["", "## 2. The field of view fitted to 0.46 m^2 (a fit, not a match)", "",
              "Bisection on the horizontal field of view of the pooled (or single-height) "
              "mean area:", "",
              "| heights (m) | fitted HFOV (deg) | half-angle (deg) | HFOV x VFOV (diag) | "
              "area there (m^2) | centroid error there (m) | std (m) |",
              "|---|---|---|---|---|---|---|"]
    for m in result["fitted_fov"]:
        if m["fov_deg"] is None:
            lines.append(f"| {m['heights_m']} | not reached in {m['range_deg']} | | | | | |")
        else:
            lines.append(f"| {m['heights_m']} | {m['fov_deg']:.1f} ± {m['tolerance_deg']:g} | "
                         f"{m['half_angle_deg']:.1f} | {m['hfov_deg']:.0f} x "
                         f"{m['vfov_deg']:.0f} ({m['dfov_deg']:.0f}) | {m['mean_area_m2']:.3f} | "
                         f"{m['mean_centroid_error_m']:.3f} | {m['std_centroid_error_m']:.3f} |")
    lines += ["", "## 3. The centroid-error gap, by error source", "",
              "Pooled mean centroid error (m). *none*: no true error (quantisation only); "
              "*alone*: only that source's true error (the region always uses every stated "
              "bound); *all*: every source, uniform in its bounds (the model); *corners*: every "
              "error at its bound (the worst the stated bounds allow). *scale for 0.28 m*: the "
              "factor by which that source's true errors must exceed its stated bound (the "
              "others as stated) for the mean error to reach the paper's 0.28 m.", "",
              "| camera | samples | none | pixels alone | position alone | yaw alone | roll and "
              "pitch alone | all | corners | scale for 0.28 m: pixels | position | yaw | roll "
              "and pitch | all together |", "|---|---|---|---|---|---|---|---|---|---|---|---|"
              "---|---|"]
    for name, c in result["centroid"].items():
        a, s = c["alone"], c["scale_needed"]
        lines.append(
            f"| {name} (HFOV {c['camera']['horizontal_fov_deg']:.1f} deg) | {c['samples']} | "
            f"{c['none']:.3f} | {a['pixels']:.3f} | {a['position']:.3f} | {a['yaw']:.3f} | "
            f"{a['roll and pitch']:.3f} | {c['all']:.3f} | {c['corners']:.3f} | "
            + " | ".join(f"x{s[k]:.1f}" if s[k] else "not by the cap"
                         for k in ("pixels", "position", "yaw", "roll and pitch", "all"))
            + " |")
    fp = result["footprint_camera"]["horizontal"]["pooled"]
    fit = result["fitted_fov"][0]
    cfp = result["centroid"]["footprint camera"]
    s = cfp["scale_needed"]
    lines += ["", "Reading. At the camera the paper's footprint implies, the model predicts a "
              f"mean area of {fp['mean_area_m2']:.2f} m^2 and a centroid error of "
              f"{fp['mean_centroid_error_m']:.2f} m, {p['mean_area_m2'] / fp['mean_area_m2']:.1f} "
              f"and {p['mean_centroid_error_m'] / fp['mean_centroid_error_m']:.1f} times below the "
              "paper's numbers."]
    if fit["fov_deg"] is not None:
        lines[-1] += (f" The area reaches 0.46 m^2 only at a fitted HFOV of "
                      f"{fit['fov_deg']:.1f} deg (half-angle {fit['half_angle_deg']:.1f} deg, "
                      f"against {result['footprint_half_angle_deg']:.1f} deg from the "
                      "footprint); even there the centroid error is "
                      f"{fit['mean_centroid_error_m']:.2f} m, about half the paper's 0.28 m.")
    lines[-1] += (
        " With errors inside the stated bounds the gap cannot close: every error at its bound "
        f"gives {cfp['corners']:.2f} m at the footprint camera. Reaching 0.28 m takes true "
        f"errors beyond the stated bounds: roll and pitch x{_f(s['roll and pitch'], '.1f')} "
        f"(±{3.75 * (s['roll and pitch'] or 0):.0f} deg), or position "
        f"x{_f(s['position'], '.1f')} (±{5 * (s['position'] or 0):.0f} cm per axis, e.g. a "
        "latency between the images and the motion capture), or yaw "
        f"x{_f(s['yaw'], '.1f')}, or every source x{_f(s['all'], '.1f')}; pixel noise would need "
        f"x{_f(s['pixels'], '.0f')}. Unmodelled effects that act this way: lens distortion and "
        "calibration error (the model is an ideal pinhole), image/motion-capture "
        "synchronisation while the robot moves, a camera mount not aligned with the body, and "
        "ball detections off the ball's centre. The paper's std (0.3 m) above its mean also "
        "points to a heavy tail (occasional gross errors), which errors uniform in bounded "
        f"boxes cannot produce: the model's std/mean is "
        f"{fp['std_centroid_error_m'] / fp['mean_centroid_error_m']:.2f}.")
    if "grid" in result:
        g = result["grid"]
        lines += ["", "## 4. Sensitivity to the field of view and the image axis it spans", "",
                  "| FOV axis | FOV (deg) | HFOV (deg) | height (m) | mean area (m^2) | std | "
                  "Fig. 1(c) max area (m^2) | centroid error (m) | std | single-pose area "
                  "(m^2) | union / single | contained |",
                  "|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in g["rows"]:
            lines.append(
                f"| {r['axis']} | {r['fov_deg']:g} | {r['hfov_deg']:.1f} | {r['height_m']:g} | "
                f"{r['mean_area_m2']:.3f} | {r['std_area_m2']:.3f} | "
                f"{_f(r.get('mean_fig1c_max_area_m2'))} | {r['mean_centroid_error_m']:.3f} | "
                f"{r['std_centroid_error_m']:.3f} | {r['mean_single_pose_area_m2']:.5f} | "
                f"{r['union_over_single_pose']:.0f} | {100 * r['contained_fraction']:.2f}% |")
        big = [p["mean_area_m2"] / r["max_single_pose_area_m2"] for r in g["rows"]]
        lines += ["", f"The union over the pose box is what reaches areas of this order: the "
                  f"largest single-pose backprojection of the ±5 px square is {min(big):.0f}-"
                  f"{max(big):.0f} times smaller than 0.46 m^2. Every true target lay in its "
                  "region (*contained*)."]
    return "\n".join(lines) + "\n"


def validation_document(out: str | Path, *, samples: int = 2000, centroid_samples: int = 1000,
                        grid: bool = True, quick: bool = False,
                        command: str = "python analysis/study.py --document sensing_validation",
                        **_: Any) -> list[Path]:
    """``sensing_validation.md``, ``.json``, ``.png`` and ``.svg`` in ``out``: the full
    Section VII-A study (:func:`~mgc.sensing.validation.section_vii_a`, the centroid analysis
    on ``centroid_samples`` draws) and, with ``grid``, :func:`sensitivity_grid` (``quick``:
    the quick preset's sizes, no grid: a smoke run)."""
    out = Path(out)
    if quick:
        samples, centroid_samples, grid = QUICK["samples"], QUICK["centroid_samples"], False
    t0 = time.perf_counter()
    result = section_vii_a(samples=samples, centroid_samples=centroid_samples)
    if grid:
        result["grid"] = sensitivity_grid(samples=samples)
    seconds = time.perf_counter() - t0
    result["seconds"] = seconds
    paths = [plot_section_vii_a(result, out / f"sensing_validation{ext}") for ext in (".png", ".svg")]
    for name, text in (("sensing_validation.json", json.dumps(result, indent=1) + "\n"),
                       ("sensing_validation.md", validation_markdown(result, seconds, command))):
        write_text_atomic(out / name, text)
        paths.append(out / name)
    return paths


def fig1c(*, grid: int = 41, out: Path | None = None, formats=(".png", ".svg")
          ) -> tuple[SensingMap, list[Path]]:
    """The Fig. 1(c) map and, with ``out`` (a path without extension), its figures."""
    smap = uncertainty_map(grid=grid)
    written = [plot_uncertainty_map(smap, Path(f"{out}{ext}")) for ext in formats] if out else []
    return smap, written


def fig1c_document(out: str | Path, *, grid: int = 41, **_: Any) -> list[Path]:
    """``sensing_fig1c.png``, ``.svg`` and ``.json`` in ``out`` (the same as ``mgc
    sensing-map --grid N -o FILE``)."""
    out = Path(out)
    t0 = time.perf_counter()
    smap, written = fig1c(grid=grid, out=out / "sensing_fig1c")
    doc = smap.to_dict()
    doc["figures"] = [p.name for p in written]
    doc["seconds"] = time.perf_counter() - t0
    write_text_atomic(out / "sensing_fig1c.json", json.dumps(doc) + "\n")
    return [*written, out / "sensing_fig1c.json"]
