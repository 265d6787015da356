"""Figures of a trial, in the house style of :mod:`mgc.plotting`.

:func:`plot_trial` draws the paths of robots and targets in the world with the robots' last
footprints, beside the number of targets in view and of tracks held at every sensing step
(the paper's Fig. 5 for one trial).
"""

from __future__ import annotations

import os
from pathlib import Path

from mgc.errors import InvalidArgumentError
from mgc.plotting import axis_labels, color, figure, legend

__all__ = ["plot_trial"]


def plot_trial(result, path: str | os.PathLike[str], *, dpi: float | None = None) -> Path:
    """Save the figure of ``result`` (a :class:`~mgc.sim.simulation.SimulationResult` run
    with ``record_paths=True``) to ``path`` (format from the extension)."""
    if result.robot_paths is None:
        raise InvalidArgumentError("result", "no paths", "run the simulation with record_paths=True")
    from matplotlib.patches import Circle

    cfg = result.config
    rp, tp = result.robot_paths, result.target_paths
    title = (f"{cfg.robots} robots ({cfg.planner}), {cfg.targets} targets up to "
             f"{cfg.max_target_speed:g} m/s, {cfg.rounds} rounds of {cfg.round_seconds:g} s")
    caption = (f"Left: target paths (grey, dot = end), robot paths (colour) and last footprints "
               f"in the {cfg.world:g} m world. Right: targets inside some footprint and tracks "
               f"held at {cfg.sensing_rate:g} Hz; mean tracked "
               f"{result.summary['mean_tracked']:.1f} of {cfg.targets}. Seed {cfg.seed}.")
    with figure(path, width="page", ncols=2, aspect=0.8, title=title, caption=caption,
                dpi=dpi) as (fig, (ax, bx)):
        for i in range(tp.shape[1]):
            ax.plot(tp[:, i, 0], tp[:, i, 1], color="0.75", lw=0.5, zorder=1)
        if tp.shape[1]:
            ax.plot(tp[-1, :, 0], tp[-1, :, 1], ".", color="0.45", ms=2.5, zorder=2,
                    label="target (end)")
        for j in range(rp.shape[1]):
            c = color(j)
            ax.plot(rp[:, j, 0], rp[:, j, 1], color=c, lw=1.0, zorder=3,
                    label="robot path" if j == 0 else None)
            ax.add_patch(Circle((rp[-1, j, 0], rp[-1, j, 1]), float(result.radii[-1, j]),
                                fill=False, ec=c, lw=0.8, zorder=4))
        ax.set_xlim(0, cfg.world)
        ax.set_ylim(0, cfg.world)
        ax.set_aspect("equal")
        axis_labels(ax, "x (m)", "y (m)")
        ax.set_title("paths and last footprints")
        legend(ax, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2, fontsize=6.5)
        bx.plot(result.t, result.tracked, color=color(0), lw=0.9, label="in view")
        bx.plot(result.t, result.held, color=color(1), lw=0.9, ls="--", label="tracks held")
        bx.set_xlim(0, float(result.t[-1]) if result.t.size else 1.0)
        bx.set_ylim(0, max(1, cfg.targets) * 1.05)
        axis_labels(bx, "time (s)", "targets (count)")
        bx.set_title("targets tracked over time")
        legend(bx)
    return Path(path)
