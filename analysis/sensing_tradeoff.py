"""The paper's trade-off: fly higher to see more targets, but see each one worse.

:func:`altitude_tradeoff` hovers one robot (level, default 640x480 / 60 degree camera) at each
altitude over targets uniform on a ``side x side`` square centred under it, and scores it with
:func:`mgc.sensing.trajectory_qualities`: the number of targets in view ("binary-footprint"),
the mean and total quality of the covered targets for the backprojection quality
("inverse-area", Section VII-A bounds) and for 1 / distance. :func:`climb_candidates` scores
candidate trajectories that change altitude (:func:`mgc.sensing.candidate_trajectories` with
vertical rates), which is what lets a planner make the trade.

``python analysis/sensing_tradeoff.py`` writes ``benchmarks/results/sensing_tradeoff.png``,
``.svg``, ``.md`` and ``.json``; the tests call both functions on a reduced size.
"""

from __future__ import annotations

import json
import sys
import time
from pathlib import Path

import numpy as np

from mgc.sensing import (DEFAULT_CAMERA, SECTION_VII_UNCERTAINTY, Camera, Pose, Uncertainty,
                         candidate_labels, candidate_trajectories, trajectory_qualities)

RESULTS = Path(__file__).resolve().parent.parent / "benchmarks" / "results"


def _targets(n_targets: int, side: float, rng: int | np.random.Generator) -> np.ndarray:
    g = np.random.default_rng(rng)
    return g.uniform(-side / 2, side / 2, (n_targets, 2))


def _score(poses: np.ndarray, targets: np.ndarray, camera: Camera, unc: Uncertainty,
           kinds) -> dict:
    covered = trajectory_qualities("binary-footprint", poses, targets, camera=camera,
                                   uncertainty=unc).sum(axis=1)
    out = {"covered": covered.astype(int).tolist()}
    for kind in kinds:
        q = trajectory_qualities(kind, poses, targets, camera=camera, uncertainty=unc)
        total = q.sum(axis=1)
        out[kind] = {"total": total.tolist(),
                     "mean_over_covered": np.where(covered > 0, total / np.maximum(covered, 1),
                                                   0.0).tolist()}
    return out


def altitude_tradeoff(altitudes=tuple(np.arange(1.0, 12.01, 0.5)), *, n_targets: int = 400,
                      side: float = 20.0, camera: Camera | None = None,
                      uncertainty: Uncertainty | None = None, rng: int = 0,
                      kinds=("inverse-area", "inverse-distance")) -> dict:
    """Targets covered and mean / total quality of one hovering robot per altitude (m)."""
    camera = DEFAULT_CAMERA if camera is None else camera
    unc = SECTION_VII_UNCERTAINTY if uncertainty is None else uncertainty
    alts = np.asarray(altitudes, dtype=float)
    poses = np.zeros((alts.size, 1, 6))
    poses[:, 0, 2] = alts
    targets = _targets(n_targets, side, rng)
    score = _score(poses, targets, camera, unc, kinds)
    return {"altitudes_m": alts.tolist(), "n_targets": n_targets, "side_m": side,
            "camera": camera.describe(), "uncertainty": unc.to_dict(), "rng": rng, **score}


def climb_candidates(start_altitude: float = 3.0, *, climb_rates=(-1.0, 0.0, 1.0),
                     duration: float = 2.0, n_targets: int = 400, side: float = 20.0,
                     rng: int = 0, kinds=("inverse-area", "inverse-min-distance")) -> dict:
    """Score the candidates of :func:`mgc.sensing.candidate_trajectories` (9 per climb rate)
    from a hover at ``start_altitude``."""
    poses = candidate_trajectories(Pose(0.0, 0.0, start_altitude), duration=duration,
                                   climb_rates=climb_rates)
    targets = _targets(n_targets, side, rng)
    score = _score(poses, targets, DEFAULT_CAMERA, SECTION_VII_UNCERTAINTY, kinds)
    return {"start_altitude_m": start_altitude, "climb_rates": list(climb_rates),
            "labels": candidate_labels(climb_rates=climb_rates),
            "end_altitude_m": poses[:, -1, 2].tolist(), **score}


def plot(result: dict, path: str | Path, *, dpi: float | None = None) -> Path:
    """The trade-off figure through :mod:`mgc.plotting` (format from the extension): targets
    covered and mean quality of the covered ones against altitude (left), one robot's MGC
    weight for each quality, relative to its maximum (right)."""
    from mgc import plotting

    plotting.check_path(path, dpi=dpi)
    alts = np.array(result["altitudes_m"])
    with plotting.figure(path, width="page", ncols=2, aspect=0.72, dpi=dpi,
                         title="Fly higher: more targets, each seen worse",
                         caption=f"One robot hovering level over {result['n_targets']} targets "
                         f"uniform on a {result['side_m']:g} m square; camera "
                         f"{result['camera'].split(', fx')[0]}, HFOV 60°; Section VII-A "
                         "uncertainty.") as (fig, (a1, a3)):
        a1.plot(alts, result["covered"], marker=plotting.marker(0), color=plotting.color(0),
                label="targets covered")
        plotting.axis_labels(a1, "altitude (m)", f"targets covered (of {result['n_targets']})")
        a2 = a1.twinx()
        a2.grid(False)
        a2.semilogy(alts, result["inverse-area"]["mean_over_covered"], marker=plotting.marker(1),
                    color=plotting.color(1), label="mean 1/area of the covered")
        a2.set_ylabel("mean 1/area of covered targets (1/m$^2$)")
        a2.spines["right"].set_visible(True)
        handles = [*a1.get_legend_handles_labels()[0], *a2.get_legend_handles_labels()[0]]
        labels = [*a1.get_legend_handles_labels()[1], *a2.get_legend_handles_labels()[1]]
        a1.legend(handles, labels, loc="center right")
        for i, kind in enumerate(("inverse-area", "inverse-distance")):
            tot = np.array(result[kind]["total"])
            a3.plot(alts, tot / tot.max(), marker=plotting.marker(i + 1),
                    color=plotting.color(i + 1), label=f"{kind} (max {tot.max():.3g})")
        a3.plot(alts, np.array(result["covered"]) / max(result["covered"]),
                marker=plotting.marker(0), color=plotting.color(0), label="targets covered")
        a3.set_title("one robot's MGC weight against altitude")
        plotting.axis_labels(a3, "altitude (m)", "total (relative to its maximum)")
        plotting.legend(a3)
    return Path(path)


def _markdown(result: dict, climb: dict, seconds: float) -> str:
    lines = ["# Altitude trade-off (targets covered vs quality)", "",
             f"One robot hovering level at [0, 0, h] over {result['n_targets']} targets uniform "
             f"on a {result['side_m']:g} m square centred under it; camera "
             f"{result['camera']}; Section VII-A uncertainty. Generated by "
             f"`analysis/sensing_tradeoff.py` in {seconds:.0f} s "
             "(plot: `sensing_tradeoff.png`).", "",
             "| altitude (m) | covered | mean 1/area (1/m^2) | total 1/area | mean 1/d (1/m) | "
             "total 1/d |", "|---|---|---|---|---|---|"]
    for i, h in enumerate(result["altitudes_m"]):
        ia, idd = result["inverse-area"], result["inverse-distance"]
        lines.append(f"| {h:g} | {result['covered'][i]} | {ia['mean_over_covered'][i]:.3f} | "
                     f"{ia['total'][i]:.2f} | {idd['mean_over_covered'][i]:.3f} | "
                     f"{idd['total'][i]:.2f} |")
    lines += ["", f"Candidates that change altitude (from a hover at "
              f"{climb['start_altitude_m']:g} m, 2 s at 0.5 m/s horizontally, vertical rates "
              f"{climb['climb_rates']} m/s; quality = best instant along the trajectory):", "",
              "| candidate | end altitude (m) | covered | mean 1/area | mean 1/min-distance |",
              "|---|---|---|---|---|"]
    for i, label in enumerate(climb["labels"]):
        lines.append(f"| {label} | {climb['end_altitude_m'][i]:g} | {climb['covered'][i]} | "
                     f"{climb['inverse-area']['mean_over_covered'][i]:.3f} | "
                     f"{climb['inverse-min-distance']['mean_over_covered'][i]:.3f} |")
    lines.append("")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    t0 = time.perf_counter()
    result = altitude_tradeoff(n_targets=4000)
    climb = climb_candidates(n_targets=4000)
    seconds = time.perf_counter() - t0
    RESULTS.mkdir(parents=True, exist_ok=True)
    for ext in (".png", ".svg"):
        plot(result, RESULTS / f"sensing_tradeoff{ext}")
    (RESULTS / "sensing_tradeoff.json").write_text(
        json.dumps({"altitude": result, "climb": climb, "seconds": seconds}, indent=1) + "\n")
    (RESULTS / "sensing_tradeoff.md").write_text(_markdown(result, climb, seconds))
    print(f"wrote {RESULTS / 'sensing_tradeoff.md'} ({seconds:.1f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
