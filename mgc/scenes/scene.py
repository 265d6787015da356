"""Scenes: robots with candidate trajectories over targets, as pose samples.

A :class:`Scene` holds one planning round of the geometric setting of Sections III, V and VI
of Tokekar, Isler and Franchi (IROS 2014, doi:10.1109/IROS.2014.6942986): robots at their
start positions, each with candidate trajectories sampled as poses ``(x, y, z, roll, pitch,
yaw)``, and the targets' predicted ground positions at the same sample times. The
candidates come from :mod:`mgc.motion` (straight moves, or paths on a grid graph), each at
every altitude level asked for; the samples are at fractions ``1/T, ..., 1`` of the round
(:func:`sample_fractions`).

:func:`scene_from_positions` makes the scene of given positions; the geometric generator
(:func:`mgc.generators.geometric`) draws positions and calls the same assembly
(:func:`assemble`); :func:`mgc.scenes.cover` turns a scene into an instance.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from mgc.errors import InvalidArgumentError
from mgc.instance import check_fits
from mgc.motion.graph import along, grid_paths, heading
from mgc.motion.primitives import planar, straight_paths
from mgc.recipes import resolve_rng
from mgc.scenes.footprints import refuse_too_many_pairs
from mgc.scenes.options import MOTIONS
from mgc.validation import check_choice, check_float, check_int

__all__ = ["Scene", "scene_from_positions", "assemble", "motion_options", "motion_params",
           "sample_fractions", "random_headings"]


@dataclass(frozen=True, eq=False)
class Scene:
    """Positions and candidate trajectories of one planning round.

    Attributes
    ----------
    side : float
        The targets' square is ``[0, side] x [0, side]`` (metres).
    robots : numpy.ndarray
        ``(k, 3)`` start positions ``(x, y, z)``.
    targets : numpy.ndarray
        ``(T, n, 2)`` predicted ground positions at the T sample times.
    poses : numpy.ndarray
        ``(c, T, 6)`` pose samples ``(x, y, z, roll, pitch, yaw)`` of the c candidates (yaw is
        the heading of motion, roll = pitch = 0 for a level flight).
    offsets : numpy.ndarray
        ``(k + 1,)`` robot j owns candidates ``offsets[j]:offsets[j+1]``.
    trajectory_names : tuple of str
        One per candidate.
    """

    side: float
    robots: np.ndarray
    targets: np.ndarray
    poses: np.ndarray
    offsets: np.ndarray
    trajectory_names: tuple[str, ...]

    @property
    def n_robots(self) -> int:
        return self.robots.shape[0]

    @property
    def n_targets(self) -> int:
        return self.targets.shape[1]


def sample_fractions(samples: int) -> np.ndarray:
    """Sample times as fractions of the round: t / T for t = 1..T (the start is excluded: it
    was the end of the previous round, and including it would make "stay" dominated)."""
    return np.arange(1, samples + 1, dtype=np.float64) / samples


def motion_options(m: Any, motion: Any, step: Any, horizon: Any, obstacles: Any, samples: Any,
                   altitude: Any, altitudes: Any, target_speed: Any) -> dict[str, Any]:
    """Check the motion options (shared by the generator's :func:`~mgc.generators.geometry.scene`
    and :func:`scene_from_positions`);
    returns them normalised, with ``levels`` the altitude levels (``(altitude,)`` without
    ``altitudes``)."""
    m = check_int("m", m, minimum=1)
    motion = check_choice("motion", motion, MOTIONS)
    step = check_float("step", step, minimum=0.0, strict_minimum=motion == "graph")
    horizon = check_int("horizon", horizon, minimum=1)
    obstacles = check_float("obstacles", obstacles, minimum=0.0, maximum=1.0, strict_maximum=True)
    if motion != "graph" and obstacles:
        raise InvalidArgumentError("obstacles", obstacles, "applies only to motion='graph'")
    samples = check_int("samples", samples, minimum=1, maximum=1000)
    altitude = check_float("altitude", altitude, minimum=0.0)
    if altitudes is None:
        levels: tuple[float, ...] = (altitude,)
    else:
        if isinstance(altitudes, (int, float)):
            altitudes = (altitudes,)
        try:
            levels = tuple(check_float(f"altitudes[{i}]", a, minimum=0.0) for i, a in enumerate(altitudes))
        except TypeError:
            raise InvalidArgumentError("altitudes", altitudes, "must be a list of numbers") from None
        if not levels:
            raise InvalidArgumentError("altitudes", altitudes, "must list at least one altitude")
        if len(set(levels)) != len(levels):
            raise InvalidArgumentError("altitudes", altitudes, "must not repeat an altitude")
        if m % len(levels):
            raise InvalidArgumentError(
                "m", m, f"must be a multiple of the {len(levels)} altitude levels")
    target_speed = check_float("target_speed", target_speed, minimum=0.0)
    return {"m": m, "motion": motion, "step": step, "horizon": horizon, "obstacles": obstacles,
            "samples": samples, "altitude": altitude, "altitudes": altitudes is not None,
            "levels": levels, "target_speed": target_speed}


def random_headings(gen: np.random.Generator, n: int, speed: float) -> np.ndarray | None:
    """Random constant velocities of length ``speed`` (None when 0)."""
    if speed <= 0:
        return None
    heading = gen.random(n) * 2 * np.pi
    return speed * np.column_stack([np.cos(heading), np.sin(heading)])


def assemble(side: float, rxy: np.ndarray, z0: np.ndarray, txy: np.ndarray,
          vel: np.ndarray | None, opts: dict[str, Any], gen: np.random.Generator,
          origin: tuple[float, float] = (0.0, 0.0)) -> Scene:
    """The :class:`Scene` of robots at ``rxy`` (start altitudes ``z0``) and targets at ``txy``
    moving ``vel`` per round: candidate trajectories and pose samples (``opts`` from
    :func:`motion_options`; the graph of ``motion="graph"`` spans ``origin + [0, side]^2``)."""
    k, n = rxy.shape[0], txy.shape[0]
    motion, step, samples, levels = opts["motion"], opts["step"], opts["samples"], opts["levels"]
    per_level = opts["m"] // len(levels)
    frac = sample_fractions(samples)
    if vel is not None:
        tpos = txy[None, :, :] + frac[:, None, None] * vel[None, :, :]
    else:
        tpos = np.broadcast_to(txy, (samples, n, 2))
    tpos = np.ascontiguousarray(tpos)

    # Candidate trajectories.
    if motion == "graph":
        # networkx loads only for graph paths: importing it costs 0.16-0.5 s (measured with
        # python -X importtime on this machine), more than the rest of a scene.

        polylines, names_per_robot, rxy = grid_paths(side, step, rxy, per_level, opts["horizon"],
                                                     opts["obstacles"], gen, origin)
        counts_h = np.array([len(nm) for nm in names_per_robot])
        xy_h = np.stack([along(p, frac) for p in polylines]) if polylines else np.zeros((0, samples, 2))
        heads = np.array([heading(p) for p in polylines])
    else:
        disp, prim_names = planar(motion, per_level, step)
        counts_h = np.full(k, len(disp))
        names_per_robot = [prim_names] * k
        xy_h = straight_paths(rxy, disp, frac).reshape(-1, samples, 2)
        heads = np.tile(np.arctan2(disp[:, 1], disp[:, 0]), k)
    # Expand by altitude level: candidate (robot, level, primitive).
    L = len(levels)
    h_off = np.zeros(k + 1, dtype=np.int64)
    np.cumsum(counts_h, out=h_off[1:])
    rows_h = np.concatenate([np.tile(np.arange(h_off[j], h_off[j + 1]), L) for j in range(k)]) \
        if L > 1 else np.arange(h_off[-1])
    level_of = np.concatenate([np.repeat(np.arange(L), counts_h[j]) for j in range(k)]) \
        if L > 1 else np.zeros(h_off[-1], dtype=np.int64)
    c = rows_h.size
    start = np.repeat(z0, counts_h * L)[:, None]
    target_z = np.asarray(levels)[level_of][:, None] if opts["altitudes"] else start
    z = start + (target_z - start) * frac[None, :]
    poses = np.zeros((c, samples, 6))
    poses[:, :, :2] = xy_h[rows_h]
    poses[:, :, 2] = z
    poses[:, :, 5] = heads[rows_h][:, None]
    offsets = np.zeros(k + 1, dtype=np.int64)
    np.cumsum(counts_h * L, out=offsets[1:])
    names: list[str] = []
    for j in range(k):
        for lv in levels if L > 1 else (None,):
            names.extend(nm if lv is None else f"{nm}@{lv:g}" for nm in names_per_robot[j])
    robots_xyz = np.column_stack([rxy, z0])
    return Scene(side=side, robots=robots_xyz, targets=tpos, poses=poses, offsets=offsets,
                 trajectory_names=tuple(names))


def motion_params(opts: dict[str, Any]) -> dict[str, Any]:
    out = {key: opts[key] for key in ("motion", "step", "horizon", "obstacles", "samples",
                                      "altitude")}
    out["altitudes"] = list(opts["levels"]) if opts["altitudes"] else None
    out["target_speed"] = opts["target_speed"]
    return out


def scene_from_positions(
    robots: Any,
    targets: Any,
    *,
    m: int,
    motion: str = "radial",
    step: float = 1.0,
    horizon: int = 2,
    obstacles: float = 0.0,
    samples: int = 5,
    altitude: float = 3.5,
    altitudes: Any = None,
    target_speed: float = 0.0,
    velocities: Any = None,
    rng: Any = None,
    footprint: float | None = None,
) -> tuple[Scene, dict[str, Any], int | None]:
    """The :class:`Scene` of given robot and target positions; returns ``(scene,
    normalised_parameters, seed)``.

    ``robots`` is ``(k, 2)`` ground positions ``(x, y)`` (flying at ``altitude``) or ``(k, 3)``
    with each robot's start altitude ``z``; ``targets`` is ``(n, 2)``. ``velocities``
    (``(n, 2)``, metres per round) predicts each target's motion over the round; instead,
    ``target_speed`` draws random headings as :func:`mgc.generators.geometric` does (seeded
    by ``rng``). The motion options are :func:`~mgc.generators.geometric`'s; with ``motion="graph"`` the grid spans the
    bounding box of the robots and targets. Coordinates are metres in any frame (only
    distances matter). ``footprint``, the largest footprint radius the scene will be covered
    with, refuses before any pose is made a scene whose footprint pairs could not fit.
    """
    def _array(field: str, value: Any, widths: tuple[int, ...]) -> np.ndarray:
        try:
            arr = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            raise InvalidArgumentError(field, value, "must be an array of numbers") from None
        if arr.ndim != 2 or arr.shape[1] not in widths:
            raise InvalidArgumentError(field, arr.shape, "must have shape (count, "
                                       f"{' or '.join(map(str, widths))})")
        bad = ~np.isfinite(arr)
        if bad.any():
            i, j = (int(v) for v in np.argwhere(bad)[0])
            raise InvalidArgumentError(f"{field}[{i}][{j}]", float(arr[i, j]), "must be finite")
        return arr

    r = _array("robots", robots, (2, 3))
    t = _array("targets", targets, (2,))
    if r.shape[0] == 0:
        raise InvalidArgumentError("robots", r.shape, "give at least one robot")
    opts = motion_options(m, motion, step, horizon, obstacles, samples, altitude, altitudes,
                          target_speed)
    k, n = r.shape[0], t.shape[0]
    vel = None
    if velocities is not None:
        if opts["target_speed"] > 0:
            raise InvalidArgumentError("target_speed", target_speed,
                                       "give velocities or a target speed, not both")
        vel = _array("velocities", velocities, (2,))
        if vel.shape[0] != n:
            raise InvalidArgumentError("velocities", vel.shape, f"must have one row per target ({n})")
    z0 = np.full(k, opts["altitude"])
    if r.shape[1] == 3:
        neg = np.flatnonzero(r[:, 2] < 0)
        if neg.size:
            raise InvalidArgumentError(f"robots[{int(neg[0])}].z", float(r[neg[0], 2]), "must be >= 0")
        z0 = r[:, 2].copy()
    check_fits(n, k * opts["m"], 0, extra_bytes=48 * k * opts["m"] * opts["samples"]
               + 16 * n * opts["samples"])
    gen, seed = resolve_rng(rng)
    reach = (opts["horizon"] + 1) * opts["step"]  # a path of horizon edges from a snapped start
    if opts["motion"] != "graph":
        disp, _ = planar(opts["motion"], opts["m"] // len(opts["levels"]), opts["step"])
        reach = float(np.hypot(*disp.T).max())
    if footprint is not None:
        drift = opts["target_speed"] if vel is None else float(np.hypot(*vel.T).max(initial=0.0))
        refuse_too_many_pairs(r[:, :2], np.full(k, opts["m"]), opts["samples"], t,
                               np.full(k, footprint + reach + drift))
    if vel is None:
        vel = random_headings(gen, n, opts["target_speed"])
    xy = np.vstack([r[:, :2], t])
    lo = xy.min(axis=0)
    side = float(max(np.ptp(xy, axis=0).max(), opts["step"], 1e-9))
    sc = assemble(side, r[:, :2].copy(), z0, t, vel, opts, gen, origin=(float(lo[0]), float(lo[1])))
    params = {"k": k, "m": opts["m"], "n": n, **motion_params(opts),
              "robot_altitudes": r.shape[1] == 3, "velocities": velocities is not None}
    return sc, params, seed
