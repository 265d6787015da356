"""Figures and animations of a trial, in the house style of :mod:`mgc.plotting`.

Every view reads a :class:`~mgc.sim.simulation.SimulationResult` run with
``record_paths=True`` and tells the targets apart by what the team knows of them
(:func:`target_states`): **in view** (inside some footprint now), **tracked** (a track is
held, out of view: the estimator predicts it), **lost** (seen before, the track timed out)
and **never seen**.

:func:`plot_trial`
    the whole trial: robot paths coloured by time with start (circle) and end (square)
    markers, target paths styled by how the trial left them (tracked at the end, lost, never
    seen), footprints at chosen times, beside the targets in view and tracks held over time.
:func:`plot_round`
    one round before and after, in the manner of the paper's Fig. 8: the start of the round
    with every robot's candidate trajectories and the one it chose, and the end, each with
    the trails of the preceding 5 s dashed (run with ``record_rounds=[r]``).
:func:`animate`
    every frame of the trial as ``.gif`` (Pillow) or ``.mp4`` (matplotlib's ffmpeg writer,
    when an ``ffmpeg`` program is installed); the self-contained ``.html`` player is
    :mod:`mgc.sim.player`.
"""

from __future__ import annotations

import math
import os
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mgc.errors import InvalidArgumentError
from mgc.files import write_bytes_atomic
from mgc.plotting import PALETTE, axis_labels, color, figure, house_style, legend

__all__ = ["plot_trial", "plot_round", "animate", "target_states", "frame_steps",
           "check_animation_path", "STATES", "STATE_NAMES", "TRAIL_SECONDS", "ANIMATION_FORMATS",
           "MAX_FRAMES"]

#: Target states of :func:`target_states`, by code.
STATES = {"never": 0, "in_view": 1, "tracked": 2, "lost": 3}
STATE_NAMES = {0: "never seen", 1: "in view", 2: "tracked (out of view)", 3: "lost"}

#: How each state is drawn: (face colour, edge colour, marker).
STYLE = {0: ("none", "0.65", "o"), 1: (PALETTE[2], PALETTE[2], "o"),
         2: ("white", PALETTE[2], "o"), 3: ("none", PALETTE[1], "o")}

#: Seconds of trail behind robots and targets in the round view and animations (Fig. 8: 5 s).
TRAIL_SECONDS = 5.0

#: Animation formats by extension.
ANIMATION_FORMATS = (".gif", ".mp4", ".html")

#: Frames an animation may have at most (a 25 fps video of 40 minutes).
MAX_FRAMES = 60_000


def _recorded(result: Any) -> None:
    if result.robot_paths is None or result.in_view is None:
        raise InvalidArgumentError("result", "no paths", "run the simulation with "
                                   "record_paths=True")


def target_states(result: Any) -> np.ndarray:
    """The ``(steps, n)`` state codes of :data:`STATES` of every target at every sensing
    step (module docstring)."""
    _recorded(result)
    seen_before = np.maximum.accumulate(result.in_view, axis=0)
    out = np.where(seen_before, STATES["lost"], STATES["never"]).astype(np.int8)
    out[result.tracks_held & ~result.in_view] = STATES["tracked"]
    out[result.in_view] = STATES["in_view"]
    return out


def _outline(result: Any, step: int, *, disc_vertices: int = 48) -> np.ndarray:
    """Footprint outlines ``(k, V, 2)`` at ``step``: the sensor's polygon, or the disc."""
    if result.footprints is not None:
        return result.footprints[step]
    a = np.linspace(0.0, 2.0 * math.pi, disc_vertices, endpoint=False)
    ring = np.column_stack([np.cos(a), np.sin(a)])
    xy = result.robot_paths[step, :, :2]
    return xy[:, None, :] + result.radii[step][:, None, None] * ring[None]


def _steps_of(result: Any, times: Sequence[float] | None) -> list[int]:
    """The sensing steps nearest to ``times`` (s; default the last step)."""
    t = result.t
    if times is None:
        return [len(t) - 1]
    out = []
    for i, when in enumerate(times):
        if not isinstance(when, (int, float)) or isinstance(when, bool) or not (
                0.0 <= when <= float(t[-1])):
            raise InvalidArgumentError(f"footprint time {i}", when,
                                       f"must be a time in [0, {float(t[-1]):g}] s")
        out.append(int(np.argmin(np.abs(t - when))))
    return out


def _world(ax: Any, cfg: Any) -> None:
    ax.set_xlim(0, cfg.world)
    ax.set_ylim(0, cfg.world)
    ax.set_aspect("equal")
    axis_labels(ax, "x (m)", "y (m)")


def plot_trial(result: Any, path: str | os.PathLike[str], *, dpi: float | None = None,
               footprint_times: Sequence[float] | None = None) -> Path:
    """Save the figure of the whole trial ``result`` to ``path`` (format from the extension):
    paths, markers and footprints at ``footprint_times`` (s; default the end), and the
    targets in view and tracks held over time."""
    _recorded(result)
    from matplotlib.collections import LineCollection, PolyCollection
    from matplotlib.lines import Line2D

    cfg = result.config
    rp, tp, t = result.robot_paths, result.target_paths, result.t
    steps = _steps_of(result, footprint_times)
    states = target_states(result)
    final = states[-1]
    ever = result.in_view.any(axis=0)
    kinds = {"tracked at the end": (result.tracks_held[-1], PALETTE[2], "-", 0.8),
             "lost": (ever & ~result.tracks_held[-1], PALETTE[1], "--", 0.7),
             "never seen": (~ever, "0.7", ":", 0.6)}
    title = (f"{cfg.robots} robots ({cfg.planner}), {cfg.targets} targets up to "
             f"{cfg.max_target_speed:g} m/s, {cfg.rounds} rounds of {cfg.round_seconds:g} s")
    counts = ", ".join(f"{int(mask.sum())} {name}" for name, (mask, *_) in kinds.items())
    caption = (f"Left: robot paths coloured by time (circle = start, square = end), target "
               f"paths by how the trial left them ({counts}), footprints at "
               f"{', '.join(f'{t[s]:g}' for s in steps)} s. Right: targets inside some "
               f"footprint and tracks held at {cfg.sensing_rate:g} Hz; mean tracked "
               f"{result.summary['mean_tracked']:.1f} of {cfg.targets}. Seed {cfg.seed}.")
    with figure(path, width="page", ncols=2, aspect=0.9, title=title, caption=caption,
                dpi=dpi) as (fig, (ax, bx)):
        handles = []
        for name, (mask, col, style, lw) in kinds.items():
            ids = np.flatnonzero(mask)
            if ids.size:
                segs = [tp[:, i] for i in ids]
                ax.add_collection(LineCollection(segs, colors=col, linestyles=style,
                                                 linewidths=lw * 0.7, alpha=0.6, zorder=1))
            handles.append(Line2D([], [], color=col, ls=style, lw=lw, label=f"target: {name}"))
        for code in (STATES["in_view"], STATES["tracked"], STATES["lost"], STATES["never"]):
            ids = np.flatnonzero(final == code)
            if ids.size:
                face, edge, mark = STYLE[code]
                ax.scatter(tp[-1, ids, 0], tp[-1, ids, 1], s=9, marker=mark, facecolors=face,
                           edgecolors=edge, linewidths=0.6, zorder=2)
        norm_t = (t - t[0]) / max(float(t[-1] - t[0]), 1e-12)
        cmap = _cmap()
        for j in range(rp.shape[1]):
            pts = rp[:, j, :2]
            segs = np.stack([pts[:-1], pts[1:]], axis=1)
            lc = LineCollection(segs, colors=cmap(norm_t[1:]), linewidths=1.4, zorder=3)
            ax.add_collection(lc)
        ax.scatter(rp[0, :, 0], rp[0, :, 1], s=22, marker="o", facecolors="white",
                   edgecolors="black", linewidths=0.9, zorder=5)
        ax.scatter(rp[-1, :, 0], rp[-1, :, 1], s=20, marker="s", facecolors="black",
                   edgecolors="black", zorder=5)
        handles += [Line2D([], [], marker="o", ls="", mfc="white", mec="black",
                           label="robot start"),
                    Line2D([], [], marker="s", ls="", color="black", label="robot end")]
        for n_s, s in enumerate(steps):
            shade = cmap(norm_t[s])
            ax.add_collection(PolyCollection(_outline(result, s), facecolors="none",
                                             edgecolors=[shade], linewidths=0.8,
                                             linestyles="-" if n_s == len(steps) - 1 else "--",
                                             zorder=4))
        handles.append(Line2D([], [], color="0.3", lw=0.8, label="footprints"))
        _world(ax, cfg)
        ax.set_title("paths and footprints")
        sm = _scalar_mappable(cmap, float(t[0]), float(t[-1]))
        fig.colorbar(sm, ax=ax, label="time (s)", shrink=0.75, pad=0.02)
        ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.2), ncol=2,
                  fontsize=6.5)
        bx.plot(t, result.tracked, color=color(0), lw=0.9, label="in view")
        bx.plot(t, result.held, color=color(1), lw=0.9, ls="--", label="tracks held")
        for s in steps:
            bx.axvline(float(t[s]), color="0.5", lw=0.6, ls=":")
        bx.set_xlim(0, float(t[-1]) if t.size else 1.0)
        bx.set_ylim(0, max(1, cfg.targets) * 1.05)
        axis_labels(bx, "time (s)", "targets (count)")
        bx.set_title("targets tracked over time")
        legend(bx)
    return Path(path)


def _cmap() -> Any:
    import matplotlib

    return matplotlib.colormaps["viridis"]


def _scalar_mappable(cmap: Any, lo: float, hi: float) -> Any:
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

    return ScalarMappable(norm=Normalize(lo, hi if hi > lo else lo + 1.0), cmap=cmap)


class _Scene:
    """The artists of one moment of a trial on ``ax``: target markers by state, trails of
    :data:`TRAIL_SECONDS`, robots and footprints; :meth:`show` moves them to a step."""

    def __init__(self, ax: Any, result: Any, *, trail: float = TRAIL_SECONDS) -> None:
        from matplotlib.collections import LineCollection, PolyCollection

        self.result = result
        self.states = target_states(result)
        rate = result.config.sensing_rate
        self.trail = max(1, int(round(trail * rate)))
        k = result.robot_paths.shape[1]
        self.robot_colors = [color(j) for j in range(k)]
        self.target_trails = LineCollection([], colors="0.55", linestyles="--",
                                            linewidths=0.5, zorder=1)
        self.robot_trails = LineCollection([], colors=self.robot_colors, linestyles="--",
                                           linewidths=0.9, zorder=2)
        self.footprints = PolyCollection([], facecolors=[c + "22" for c in self.robot_colors],
                                         edgecolors=self.robot_colors, linewidths=0.8,
                                         zorder=3)
        for artist in (self.target_trails, self.robot_trails, self.footprints):
            ax.add_collection(artist)
        self.targets = ax.scatter([], [], s=12, linewidths=0.7, zorder=4)
        self.robots = ax.scatter(result.robot_paths[0, :, 0], result.robot_paths[0, :, 1],
                                 s=30, marker="^", c=self.robot_colors, edgecolors="black",
                                 linewidths=0.5, zorder=6)
        self.clock = ax.text(0.02, 0.98, "", transform=ax.transAxes, ha="left", va="top",
                             fontsize=7.5, zorder=7,
                             bbox={"facecolor": "white", "alpha": 0.8, "lw": 0})

    def show(self, step: int) -> list[Any]:
        r = self.result
        lo = max(0, step - self.trail)
        tp = r.target_paths[lo:step + 1]
        rp = r.robot_paths[lo:step + 1, :, :2]
        self.target_trails.set_segments([tp[:, i] for i in range(tp.shape[1])])
        self.robot_trails.set_segments([rp[:, j] for j in range(rp.shape[1])])
        self.footprints.set_verts(list(_outline(r, step)))
        codes = self.states[step]
        self.targets.set_offsets(r.target_paths[step])
        self.targets.set_facecolors([STYLE[c][0] for c in codes])
        self.targets.set_edgecolors([STYLE[c][1] for c in codes])
        self.robots.set_offsets(r.robot_paths[step, :, :2])
        self.clock.set_text(f"t = {float(r.t[step]):.1f} s   in view {int(r.tracked[step])}, "
                            f"tracks held {int(r.held[step])}")
        return [self.target_trails, self.robot_trails, self.footprints, self.targets,
                self.robots, self.clock]


def _state_legend(ax: Any, **kwargs: Any) -> None:
    from matplotlib.lines import Line2D

    handles = [Line2D([], [], marker="o", ls="", mfc=STYLE[c][0], mec=STYLE[c][1],
                      label=STATE_NAMES[c]) for c in (1, 2, 3, 0)]
    handles.append(Line2D([], [], marker="^", ls="", mfc="0.5", mec="black", label="robot"))
    ax.legend(handles=handles, **kwargs)


def _zoom(ax: Any, result: Any, steps: Sequence[int], margin: float = 2.0) -> None:
    """Frame the robots of ``steps`` (and their trails and footprints) inside the world."""
    cfg = result.config
    lo_s = max(0, min(steps) - int(round(TRAIL_SECONDS * cfg.sensing_rate)))
    xy = result.robot_paths[lo_s:max(steps) + 1, :, :2].reshape(-1, 2)
    reach = float(result.radii[lo_s:max(steps) + 1].max()) + margin
    lo, hi = xy.min(axis=0) - reach, xy.max(axis=0) + reach
    side = max(float((hi - lo).max()), 4.0)
    centre = (lo + hi) / 2.0
    x0 = float(np.clip(centre[0] - side / 2, 0.0, max(0.0, cfg.world - side)))
    y0 = float(np.clip(centre[1] - side / 2, 0.0, max(0.0, cfg.world - side)))
    side = min(side, cfg.world)
    ax.set_xlim(x0, x0 + side)
    ax.set_ylim(y0, y0 + side)
    ax.set_aspect("equal")
    axis_labels(ax, "x (m)", "y (m)")


def plot_round(result: Any, index: int, path: str | os.PathLike[str], *,
               dpi: float | None = None) -> Path:
    """Save the before/after view of round ``index`` (Fig. 8 of the paper; module docstring)
    of ``result`` (run with ``record_paths=True, record_rounds=[index]``) to ``path``."""
    _recorded(result)
    view = result.views.get(index)
    if view is None:
        raise InvalidArgumentError("round", index, "was not recorded: run with "
                                   "record_rounds=[round]")
    cfg = result.config
    S = cfg.steps_per_round
    first, last = index * S, (index + 1) * S
    rec = result.rounds[index]
    title = (f"Round {index} of {cfg.rounds} ({cfg.planner}): t = {first / cfg.sensing_rate:g} "
             f"to {last / cfg.sensing_rate:g} s")
    caption = (f"Left: the start of the round, each robot's feasible candidates (grey; "
               f"{view.candidates.paths.shape[0]} in all) and its choice (colour); right: the "
               f"end. Dashed: "
               f"the preceding {TRAIL_SECONDS:g} s. The round tracked {rec['tracked']:.1f} "
               f"targets on average (planned objective {rec['planned_objective']:.3g}, "
               f"{rec['planner_status']}). Seed {cfg.seed}.")
    with figure(path, width="page", ncols=2, aspect=1.0, title=title, caption=caption,
                dpi=dpi) as (fig, (ax, bx)):
        for axis, step, name in ((ax, first, "start"), (bx, last, "end")):
            _Scene(axis, result).show(step)
            _zoom(axis, result, [first, last])
            axis.set_title(f"{name} of round {index} (t = {float(result.t[step]):g} s)")
        start = result.robot_paths[first, :, :2]
        cands = view.candidates
        for j in range(cands.k):
            rows = range(int(cands.offsets[j]), int(cands.offsets[j + 1]))
            for row in rows:
                chosen = row == int(view.chosen[j])
                xy = np.vstack([start[j], cands.paths[row, :, :2]])
                ax.plot(xy[:, 0], xy[:, 1], color=color(j) if chosen else "0.6",
                        lw=1.6 if chosen else 0.6, zorder=5 if chosen else 2.5)
            end = cands.paths[int(view.chosen[j]), -1, :2]
            ax.annotate("", xy=end, xytext=start[j], zorder=5,
                        arrowprops={"arrowstyle": "->", "color": color(j), "lw": 1.0})
        _state_legend(bx, loc="upper center", bbox_to_anchor=(0.5, -0.16), ncol=3,
                      fontsize=6.5)
    return Path(path)


def frame_steps(result: Any, speed: float) -> tuple[np.ndarray, float]:
    """The sensing steps an animation shows and its frames per second, at ``speed``
    simulated seconds per second of video (at most 25 frames per second)."""
    rate = result.config.sensing_rate
    per_second = rate * speed
    stride = max(1, int(math.ceil(per_second / 25.0)))
    return np.arange(0, len(result.t), stride), per_second / stride


def check_animation_path(path: str | os.PathLike[str]) -> str:
    """The animation format of ``path`` (``.gif``, ``.mp4``, ``.html``), checked before any
    work: a known extension, an existing folder, and for ``.mp4`` an ``ffmpeg`` program."""
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in ANIMATION_FORMATS:
        raise InvalidArgumentError("--animate", str(path), "must end in "
                                   f"{', '.join(ANIMATION_FORMATS)}")
    folder = p.parent if str(p.parent) else Path(".")
    if not folder.is_dir():
        raise InvalidArgumentError("--animate", str(path), f"the folder {str(folder)!r} "
                                   "does not exist")
    if p.exists() and not p.is_file():
        raise InvalidArgumentError("--animate", str(path), "exists and is not a regular file")
    if suffix == ".mp4":
        from matplotlib import animation

        if not animation.writers.is_available("ffmpeg"):
            raise InvalidArgumentError("--animate", str(path), "an .mp4 needs the ffmpeg "
                                       "program (e.g. apt-get install ffmpeg); .gif and "
                                       ".html need nothing")
    return suffix


def animate(result: Any, path: str | os.PathLike[str], *, speed: float = 4.0,
            dpi: float = 100.0) -> Path:
    """Write the trial ``result`` (run with ``record_paths=True``) as an animation: ``.gif``
    (Pillow), ``.mp4`` (ffmpeg) or ``.html`` (:func:`mgc.sim.player.write_player`), at
    ``speed`` simulated seconds per second; frames of the whole world with the targets by
    state, trails of :data:`TRAIL_SECONDS`, robots and footprints. Written atomically."""
    _recorded(result)
    suffix = check_animation_path(path)
    if not (isinstance(speed, (int, float)) and math.isfinite(speed) and speed > 0):
        raise InvalidArgumentError("--speed", speed, "must be a positive number")
    steps, fps = frame_steps(result, speed)
    if steps.size > MAX_FRAMES:
        raise InvalidArgumentError("--speed", speed, f"gives {steps.size} frames, more than "
                                   f"the {MAX_FRAMES} an animation may have (raise --speed)")
    if suffix == ".html":
        from mgc.sim.player import write_player  # deferred: the player imports this module

        return write_player(result, path, speed=speed)
    import tempfile

    from matplotlib import animation

    cfg = result.config
    p = Path(path)
    with house_style():
        from matplotlib.figure import Figure

        fig = Figure(figsize=(5.2, 5.6), layout="constrained")
        ax = fig.subplots()
        _world(ax, cfg)
        ax.set_title(f"{cfg.robots} robots ({cfg.planner}), {cfg.targets} targets, seed "
                     f"{cfg.seed}")
        scene = _Scene(ax, result)
        _state_legend(ax, loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=3,
                      fontsize=6.5)
        anim = animation.FuncAnimation(fig, lambda i: scene.show(int(steps[i])),
                                       frames=steps.size, blit=False)
        writer = (animation.PillowWriter(fps=fps) if suffix == ".gif"
                  else animation.FFMpegWriter(fps=fps, codec="h264",
                                              extra_args=["-pix_fmt", "yuv420p"]))
        with tempfile.TemporaryDirectory(dir=p.parent if str(p.parent) else ".") as tmp:
            scratch = Path(tmp) / f"frames{suffix}"
            anim.save(scratch, writer=writer, dpi=dpi)
            write_bytes_atomic(p, scratch.read_bytes())
    return p
