"""Geometric instances: aerial robots with downward cameras over targets on the ground.

This is the setting of Sections III, V and VI of Tokekar, Isler and Franchi (IROS 2014,
doi:10.1109/IROS.2014.6942986): targets on the ground plane in a square, k robots flying at an
altitude, each with m candidate trajectories for the coming round (the paper: stay in place,
or move at 0.5 m/s for 2 s along one of 8 directions, so m = 9 and the step is 1 m). A
trajectory covers a target when the target lies in the camera footprint (a disc of radius
``radius`` under the robot, or ``z tan(fov/2)`` at altitude z) at one of the trajectory's pose
samples; the quality is a named function of the robot-target geometry at the best sample.

The pipeline is split so that simulation and sensing code can reuse the geometry:
:func:`scene` draws positions and candidate trajectories (as pose samples
``(x, y, z, roll, pitch, yaw)``), :func:`cover` turns a :class:`Scene` into an
:class:`~mgc.Instance`, and :func:`geometric` does both.

Quality functions (``quality=``), all evaluated per pose sample and maximised over the
samples at which the target is in the footprint:

``"inverse-min-distance"`` (the default)
    ``1 / (d + c)`` with d the camera-to-target distance (3-D; the ground distance when the
    altitude is 0), maximised over the samples: ``1 / (min distance in the footprint + c)``.
    With ``c = 0`` this is the paper's 1 / (minimum distance along the trajectory) (Fig. 4 of
    the paper), the footprint version of ``mgc.sensing.quality``'s kind of the same name.
    ``"inverse-distance"`` is accepted as its former name (files generated before the
    rename record it); it is *not* the sensing model's ``inverse-distance``, a time average,
    which is ``"sensing:inverse-distance"`` here.
``"binary"``
    1 for every covered target (unweighted MGC: count the tracked targets).
``"linear"``
    ``1 - h / r``: 1 straight below the camera, 0 at the rim of the footprint (h the ground
    distance, r the footprint radius).
``"sensing:<kind>"``
    ``mgc.sensing.quality.trajectory_qualities(kind, poses, targets)`` (the backprojection
    model of Section III), evaluated on the targets inside the footprint; targets it gives
    quality 0 are dropped.

Area scaling: unless ``side`` is given, the square has side ``sqrt(k * area_per_robot)``; the
default 50 m^2 per robot is the paper's 8 robots on 20 x 20 m, so robots overlap about as much
at every k, and the number of targets per footprint grows with n / k.

Running time: O(c T log n + P log P) for c = k m candidates, T samples and P (candidate,
sample, target) pairs in a footprint, vectorised (scipy.spatial.cKDTree); about a second for
k = 1000, m = 25, n = 100000 (see benchmarks/results/generators.md).

>>> from mgc.generators import geometric
>>> inst = geometric(8, 9, 50, rng=1)
>>> inst.n_robots, inst.n_candidates, inst.n_targets
(8, 72, 50)
>>> inst.trajectory_names[:3]
('stay', 'E', 'NE')
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from mgc.errors import InvalidArgumentError
from mgc.generators._common import generator_meta, resolve_rng, round_qualities
from mgc.generators.registry import get_kind
from mgc.instance import Instance, check_fits
from mgc.validation import check_choice, check_float, check_int

__all__ = ["geometric", "scene", "scene_from_positions", "from_positions", "cover", "Scene", "MOTIONS", "TARGET_LAYOUTS",
           "ROBOT_LAYOUTS", "QUALITIES", "QUALITY_ALIASES", "motion_primitives"]

NAME = "geometric"
VERSION = 1

# The accepted values are the registry's (one description of the generator's parameters).
_PARAMS = get_kind(NAME)
MOTIONS: tuple[str, ...] = _PARAMS.param("motion").choices or ()
TARGET_LAYOUTS: tuple[str, ...] = _PARAMS.param("targets").choices or ()
ROBOT_LAYOUTS: tuple[str, ...] = _PARAMS.param("robots").choices or ()
QUALITIES: tuple[str, ...] = tuple(
    v for v in _PARAMS.param("quality").values or () if not v.startswith("sensing:")) + ("sensing:<kind>",)

#: Former names of qualities, still accepted (the instance's meta records the new name).
QUALITY_ALIASES = {"inverse-distance": "inverse-min-distance"}

_COMPASS = ("E", "NE", "N", "NW", "W", "SW", "S", "SE")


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


# ---------------------------------------------------------------------- motion primitives
def _fractions(samples: int) -> np.ndarray:
    """Sample times as fractions of the round: t / T for t = 1..T (the start is excluded: it
    was the end of the previous round, and including it would make "stay" dominated)."""
    return np.arange(1, samples + 1, dtype=np.float64) / samples


def motion_primitives(motion: str, m: int, step: float) -> tuple[np.ndarray, tuple[str, ...]]:
    """End displacements ``(m, 2)`` and names of the straight-line primitives of ``motion``.

    ``"radial"``: stay plus m - 1 headings evenly spaced from east, all of length ``step``
    (the paper's stay + 8 directions at m = 9); ``"grid4"``: stay plus the 4 grid neighbours
    (m = 5); ``"offsets"``: an s x s lattice of end points with spacing ``step`` centred on the
    robot (m = s^2; s odd includes stay).
    """
    if motion == "radial":
        if m == 1:
            return np.zeros((1, 2)), ("stay",)
        angles = 2 * np.pi * np.arange(m - 1) / (m - 1)
        disp = np.vstack([np.zeros((1, 2)), step * np.column_stack([np.cos(angles), np.sin(angles)])])
        disp[np.abs(disp) < 1e-12 * max(step, 1.0)] = 0.0
        if m == 9:
            names = ("stay", *_COMPASS)
        else:
            names = ("stay", *(f"h{360 * i / (m - 1):g}" for i in range(m - 1)))
        return disp, names
    if motion == "grid4":
        if m != 5:
            raise InvalidArgumentError("m", m, "motion 'grid4' has exactly 5 candidates (stay + 4)")
        disp = step * np.array([[0, 0], [1, 0], [0, 1], [-1, 0], [0, -1]], dtype=np.float64)
        return disp, ("stay", "E", "N", "W", "S")
    if motion == "offsets":
        s = math.isqrt(m)
        if s * s != m:
            raise InvalidArgumentError("m", m, "motion 'offsets' needs a perfect square (s x s lattice)")
        axis = (np.arange(s) - (s - 1) / 2) * step
        gx, gy = np.meshgrid(axis, axis, indexing="xy")
        disp = np.column_stack([gx.ravel(), gy.ravel()])
        names = tuple(f"dx{dx / step:+g}dy{dy / step:+g}" if (dx or dy) else "stay" for dx, dy in disp)
        return disp, names
    raise InvalidArgumentError("motion", motion, f"must be one of {', '.join(MOTIONS)}")


def _grid_paths(side: float, step: float, robots_xy: np.ndarray, m: int, horizon: int,
                obstacles: float, gen: np.random.Generator,
                origin: tuple[float, float] = (0.0, 0.0)) -> tuple[list[np.ndarray], list[tuple[str, ...]], np.ndarray]:
    """Polylines on a networkx grid graph: stay plus up to m - 1 simple paths of ``horizon``
    edges from the robot's node (chosen at random when there are more)."""
    import networkx as nx

    cells = max(1, int(math.floor(side / step)) + 1)
    graph = nx.grid_2d_graph(cells, cells)
    nodes = sorted(graph.nodes)
    node_xy = np.array(nodes, dtype=np.float64) * step
    if origin != (0.0, 0.0):
        node_xy = node_xy + np.asarray(origin)
    snapped_idx = np.argmin(((robots_xy[:, None, :] - node_xy[None, :, :]) ** 2).sum(-1), axis=1) \
        if len(nodes) * len(robots_xy) <= 4_000_000 else _snap_tree(node_xy, robots_xy)
    starts = {nodes[i] for i in snapped_idx}
    if obstacles > 0:
        free = [v for v in nodes if v not in starts]
        drop = gen.random(len(free)) < obstacles
        graph.remove_nodes_from([v for v, d in zip(free, drop) if d])
    polylines: list[np.ndarray] = []
    names: list[tuple[str, ...]] = []
    for i in snapped_idx:
        start = nodes[i]
        paths: list[tuple] = []
        stack = [(start,)]
        while stack:
            path = stack.pop()
            if len(path) == horizon + 1:
                paths.append(path)
                continue
            for nb in sorted(graph.adj[path[-1]]):
                if nb not in path:
                    stack.append(path + (nb,))
        paths.sort()
        if len(paths) > m - 1:
            pick = np.sort(gen.choice(len(paths), size=m - 1, replace=False))
            paths = [paths[p] for p in pick]
        chosen = [(start,)] + paths
        polylines.extend(np.array(p, dtype=np.float64) * step + np.asarray(origin) for p in chosen)
        names.append(("stay", *("-".join(_step_name(a, b) for a, b in zip(p[:-1], p[1:])) for p in paths)))
    return polylines, names, node_xy[snapped_idx]


def _snap_tree(node_xy: np.ndarray, points: np.ndarray) -> np.ndarray:
    from scipy.spatial import cKDTree

    return cKDTree(node_xy).query(points)[1]


def _step_name(a: tuple, b: tuple) -> str:
    return {(1, 0): "E", (-1, 0): "W", (0, 1): "N", (0, -1): "S"}[(b[0] - a[0], b[1] - a[1])]


def _along(polyline: np.ndarray, fractions: np.ndarray) -> np.ndarray:
    """Points at the given fractions of a polyline's length (``(P, 2)`` vertices)."""
    if len(polyline) == 1:
        return np.repeat(polyline, len(fractions), axis=0)
    seg = np.linalg.norm(np.diff(polyline, axis=0), axis=1)
    cum = np.concatenate([[0.0], np.cumsum(seg)])
    s = fractions * cum[-1]
    x = np.interp(s, cum, polyline[:, 0])
    y = np.interp(s, cum, polyline[:, 1])
    return np.column_stack([x, y])


# ---------------------------------------------------------------------- the scene
def _motion_options(m: Any, motion: Any, step: Any, horizon: Any, obstacles: Any, samples: Any,
                    altitude: Any, altitudes: Any, target_speed: Any) -> dict[str, Any]:
    """Check the motion options (shared by :func:`scene` and :func:`scene_from_positions`);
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


def _headings(gen: np.random.Generator, n: int, speed: float) -> np.ndarray | None:
    """Random constant velocities of length ``speed`` (None when 0)."""
    if speed <= 0:
        return None
    heading = gen.random(n) * 2 * np.pi
    return speed * np.column_stack([np.cos(heading), np.sin(heading)])


def _assemble(side: float, rxy: np.ndarray, z0: np.ndarray, txy: np.ndarray,
              vel: np.ndarray | None, opts: dict[str, Any], gen: np.random.Generator,
              origin: tuple[float, float] = (0.0, 0.0)) -> Scene:
    """The :class:`Scene` of robots at ``rxy`` (start altitudes ``z0``) and targets at ``txy``
    moving ``vel`` per round: candidate trajectories and pose samples (``opts`` from
    :func:`_motion_options`; the graph of ``motion="graph"`` spans ``origin + [0, side]^2``)."""
    k, n = rxy.shape[0], txy.shape[0]
    motion, step, samples, levels = opts["motion"], opts["step"], opts["samples"], opts["levels"]
    per_level = opts["m"] // len(levels)
    frac = _fractions(samples)
    if vel is not None:
        tpos = txy[None, :, :] + frac[:, None, None] * vel[None, :, :]
    else:
        tpos = np.broadcast_to(txy, (samples, n, 2))
    tpos = np.ascontiguousarray(tpos)

    # Candidate trajectories.
    if motion == "graph":
        polylines, names_per_robot, rxy = _grid_paths(side, step, rxy, per_level, opts["horizon"],
                                                      opts["obstacles"], gen, origin)
        counts_h = np.array([len(nm) for nm in names_per_robot])
        xy_h = np.stack([_along(p, frac) for p in polylines]) if polylines else np.zeros((0, samples, 2))
        heads = np.array([_heading(p) for p in polylines])
    else:
        disp, prim_names = motion_primitives(motion, per_level, step)
        counts_h = np.full(k, len(disp))
        names_per_robot = [prim_names] * k
        xy_h = (rxy[:, None, None, :] + frac[None, None, :, None] * disp[None, :, None, :]).reshape(-1, samples, 2)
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


def _motion_params(opts: dict[str, Any]) -> dict[str, Any]:
    out = {key: opts[key] for key in ("motion", "step", "horizon", "obstacles", "samples",
                                      "altitude")}
    out["altitudes"] = list(opts["levels"]) if opts["altitudes"] else None
    out["target_speed"] = opts["target_speed"]
    return out


def scene(
    k: int,
    m: int,
    n: int,
    *,
    side: float | None = None,
    area_per_robot: float = 50.0,
    targets: str = "uniform",
    clusters: int | None = None,
    spread: float = 2.0,
    robots: str = "uniform",
    motion: str = "radial",
    step: float = 1.0,
    horizon: int = 2,
    obstacles: float = 0.0,
    samples: int = 5,
    altitude: float = 3.5,
    altitudes: Any = None,
    target_speed: float = 0.0,
    rng: Any = None,
) -> tuple[Scene, dict[str, Any], int | None]:
    """Draw a :class:`Scene`; returns ``(scene, normalised_parameters, seed)``.

    See :func:`geometric` for the parameters.
    """
    k = check_int("k", k, minimum=1)
    m = check_int("m", m, minimum=1)
    n = check_int("n", n, minimum=0)
    area_per_robot = check_float("area_per_robot", area_per_robot, minimum=0.0, strict_minimum=True)
    if side is None:
        side = math.sqrt(k * area_per_robot)
    side = check_float("side", side, minimum=0.0, strict_minimum=True)
    targets = check_choice("targets", targets, TARGET_LAYOUTS)
    robots = check_choice("robots", robots, ROBOT_LAYOUTS)
    motion = check_choice("motion", motion, MOTIONS)
    if clusters is None:
        clusters = max(1, k // 2) if targets == "clustered" else None
    elif targets != "clustered":
        raise InvalidArgumentError("clusters", clusters, "applies only to targets='clustered'")
    else:
        clusters = check_int("clusters", clusters, minimum=1)
    spread = check_float("spread", spread, minimum=0.0)
    opts = _motion_options(m, motion, step, horizon, obstacles, samples, altitude, altitudes,
                           target_speed)
    samples, levels = opts["samples"], opts["levels"]
    # Poses (c x T x 6) and target tracks (T x n x 2) come first: refuse what cannot fit.
    check_fits(n, k * m, 0, extra_bytes=48 * k * m * samples + 16 * n * samples)
    gen, seed = resolve_rng(rng)
    if motion != "graph":
        motion_primitives(motion, m // len(levels), opts["step"])  # validates m first

    # Robots.
    if robots == "uniform":
        rxy = gen.random((k, 2)) * side
    else:
        cols = math.ceil(math.sqrt(k))
        rows = math.ceil(k / cols)
        ix = np.arange(k) % cols
        iy = np.arange(k) // cols
        rxy = np.column_stack([(ix + 0.5) * side / cols, (iy + 0.5) * side / rows])
    # Targets at the start of the round.
    if targets == "uniform":
        txy = gen.random((n, 2)) * side
    else:
        if targets == "clustered":
            centres = gen.random((clusters, 2)) * side
        else:
            centres = rxy
        which = gen.integers(0, len(centres), size=n)
        txy = np.clip(centres[which] + gen.normal(0.0, 1.0, (n, 2)) * spread, 0.0, side)
    vel = _headings(gen, n, opts["target_speed"])
    sc = _assemble(side, rxy, np.full(k, opts["altitude"]), txy, vel, opts, gen)
    params = {"k": k, "m": m, "n": n, "side": side, "area_per_robot": area_per_robot,
              "targets": targets, "clusters": clusters, "spread": spread, "robots": robots,
              **_motion_params(opts)}
    return sc, params, seed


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
    ``target_speed`` draws random headings as :func:`geometric` does (seeded by ``rng``).
    The motion options are :func:`geometric`'s; with ``motion="graph"`` the grid spans the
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
    opts = _motion_options(m, motion, step, horizon, obstacles, samples, altitude, altitudes,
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
        disp, _ = motion_primitives(opts["motion"], opts["m"] // len(opts["levels"]), opts["step"])
        reach = float(np.hypot(*disp.T).max())
    if footprint is not None:
        drift = opts["target_speed"] if vel is None else float(np.hypot(*vel.T).max(initial=0.0))
        _refuse_too_many_pairs(r[:, :2], np.full(k, opts["m"]), opts["samples"], t,
                               np.full(k, footprint + reach + drift))
    if vel is None:
        vel = _headings(gen, n, opts["target_speed"])
    xy = np.vstack([r[:, :2], t])
    lo = xy.min(axis=0)
    side = float(max(np.ptp(xy, axis=0).max(), opts["step"], 1e-9))
    sc = _assemble(side, r[:, :2].copy(), z0, t, vel, opts, gen, origin=(float(lo[0]), float(lo[1])))
    params = {"k": k, "m": opts["m"], "n": n, **_motion_params(opts),
              "robot_altitudes": r.shape[1] == 3, "velocities": velocities is not None}
    return sc, params, seed


def _heading(polyline: np.ndarray) -> float:
    if len(polyline) < 2:
        return 0.0
    d = polyline[1] - polyline[0]
    return float(math.atan2(d[1], d[0]))


# ---------------------------------------------------------------------- coverage
def _refuse_too_many_pairs(starts: np.ndarray, candidates: np.ndarray, samples: int,
                           targets: np.ndarray, reach: Any) -> None:
    """Refuse footprint pairs that could not fit in memory, before they are made.

    Robot j (start ``starts[j]``, ``candidates[j]`` candidates of ``samples`` pose samples)
    covers at most the targets within ``reach[j]`` of its start: the footprint radius plus the
    farthest its samples go plus the farthest a target moves. Those are counted with a k-d
    tree (no pairs made), which bounds the pairs from above; it guards given positions
    (:func:`from_positions`), whose density no formula knows.
    """
    from scipy.spatial import cKDTree

    n = targets.shape[0]
    if not n or not starts.shape[0]:
        return
    near = cKDTree(targets).query_ball_point(starts, reach, return_length=True)
    pairs = int(np.sum(np.asarray(near, dtype=np.int64) * candidates)) * samples
    c = int(np.sum(candidates))
    check_fits(n, c, min(pairs // samples, c * n), extra_bytes=24 * pairs)


def _footprint_reach(sc: Scene, radius: float | None, fov: float | None) -> np.ndarray:
    """Per robot: the footprint radius plus its farthest pose sample plus the targets' drift
    (see :func:`_refuse_too_many_pairs`)."""
    c, T = sc.poses.shape[:2]
    counts = np.diff(sc.offsets)
    robot_of = np.repeat(np.arange(counts.size), counts)
    far = np.zeros(c)
    for t in range(T):  # one sample time at a time: no (c, T) temporaries
        np.maximum(far, np.hypot(*(sc.poses[:, t, :2] - sc.robots[robot_of, :2]).T), out=far)
    reach = np.zeros(counts.size)
    np.maximum.at(reach, robot_of, far)
    drift = max((float(np.hypot(*(sc.targets[t] - sc.targets[0]).T).max(initial=0.0))
                 for t in range(1, T)), default=0.0)
    z_max = float(sc.poses[:, :, 2].max()) if c else 0.0
    r_max = z_max * math.tan(math.radians(fov) / 2) if fov is not None else float(radius or 0.0)
    return reach + drift + r_max


def _footprint_pairs(sc: Scene, radius: float | None, fov: float | None):
    """(candidate, target, sample, ground distance, altitude) of every sample-target pair with
    the target inside the footprint."""
    from scipy.spatial import cKDTree

    c, T = sc.poses.shape[:2]
    z = sc.poses[:, :, 2]
    if fov is not None:
        rad = z * math.tan(math.radians(fov) / 2)
    else:
        rad = np.full((c, T), radius)
    r_max = float(rad.max()) if rad.size else 0.0
    static = T == 1 or not np.any(sc.targets[1:] != sc.targets[:1])
    out_c, out_i, out_t, out_h = [], [], [], []
    # One query per sample time (c points each): faster than one query of all c * T points,
    # whose clustered samples make the dual-tree traversal slow.
    tree_t = None
    for t in range(T):
        pts = sc.poses[:, t, :2]
        tgt = sc.targets[t]
        if not len(pts) or not len(tgt):
            continue
        if tree_t is None or not static:
            tree_t = cKDTree(tgt)
        pairs = cKDTree(pts).sparse_distance_matrix(tree_t, r_max, output_type="ndarray")
        cand = pairs["i"].astype(np.int64)
        samp = np.full(cand.size, t, dtype=np.int64)
        h = pairs["v"]
        keep = h <= rad[cand, samp]
        out_c.append(cand[keep]); out_i.append(pairs["j"][keep].astype(np.int64))
        out_t.append(samp[keep]); out_h.append(h[keep])
    if not out_c:
        e = np.zeros(0, dtype=np.int64)
        return e, e, e, np.zeros(0), np.zeros(0)
    cand = np.concatenate(out_c); tgt = np.concatenate(out_i)
    samp = np.concatenate(out_t); h = np.concatenate(out_h)
    return cand, tgt, samp, h, rad[cand, samp]


def _max_per_pair(cand: np.ndarray, tgt: np.ndarray, q: np.ndarray, n: int):
    """Reduce to one entry per (candidate, target): the largest quality."""
    if cand.size == 0:
        return cand, tgt, q
    key = cand * max(n, 1) + tgt
    order = np.argsort(key, kind="stable")
    key = key[order]
    start = np.flatnonzero(np.concatenate([[True], key[1:] != key[:-1]]))
    best = np.maximum.reduceat(q[order], start)
    return cand[order][start], tgt[order][start], best


def cover(
    sc: Scene,
    *,
    radius: float | None = None,
    fov: float | None = None,
    quality: str = "inverse-min-distance",
    c: float = 0.0,
    decimals: int | None = None,
    name: str = "",
    meta: dict[str, Any] | None = None,
    robot_names: Any = None,
    target_names: Any = None,
) -> Instance:
    """The MGC instance of a scene: footprint coverage and the named quality function.

    ``radius`` (metres, default 2 when ``fov`` is not given) or ``fov`` (full field-of-view
    angle in degrees; footprint radius ``z tan(fov/2)``) sets the footprint. See the module
    docstring for ``quality`` and ``c``. ``decimals`` rounds the qualities. ``robot_names``
    and ``target_names`` name the scene's robots and targets (default ``r{j}``, ``t{i}``).
    """
    if radius is not None and fov is not None:
        raise InvalidArgumentError("fov", fov, "give a footprint radius or a field of view, not both")
    if fov is not None:
        fov = check_float("fov", fov, minimum=0.0, maximum=180.0, strict_minimum=True,
                          strict_maximum=True)
    else:
        radius = check_float("radius", 2.0 if radius is None else radius, minimum=0.0)
    c = check_float("c", c, minimum=0.0)
    if decimals is not None:
        decimals = check_int("decimals", decimals, minimum=0, maximum=15)
    sensing_kind = None
    if isinstance(quality, str) and quality.startswith("sensing:"):
        sensing_kind = quality[len("sensing:"):]
        if not sensing_kind:
            raise InvalidArgumentError("quality", quality, "name a sensing quality: 'sensing:<kind>'")
    else:
        quality = check_choice("quality", QUALITY_ALIASES.get(quality, quality),
                               QUALITIES[:-1] + ("sensing:<kind>",))
        if quality == "sensing:<kind>":
            raise InvalidArgumentError("quality", quality, "replace <kind> by a sensing quality kind")
    n = sc.n_targets
    n_cand = sc.poses.shape[0]
    if quality == "inverse-min-distance" and c == 0 and n_cand and float(sc.poses[:, :, 2].min()) == 0:
        raise InvalidArgumentError(
            "c", c, "quality 1/(d + c) is unbounded at d = 0: use c > 0 or an altitude > 0")
    if n and n_cand:
        _refuse_too_many_pairs(sc.robots[:, :2], np.diff(sc.offsets), sc.poses.shape[1],
                               sc.targets[0], _footprint_reach(sc, radius, fov))
    cand, tgt, samp, h, rad = _footprint_pairs(sc, radius, fov)
    if sensing_kind is not None:
        cand, tgt, q = _sensing_qualities(sc, sensing_kind, cand, tgt)
    else:
        if quality == "inverse-min-distance":
            zz = sc.poses[cand, samp, 2]
            q = 1.0 / (np.sqrt(h * h + zz * zz) + c)
        elif quality == "binary":
            q = np.ones(cand.size)
        else:
            with np.errstate(divide="ignore", invalid="ignore"):
                q = np.where(rad > 0, 1.0 - h / np.where(rad > 0, rad, 1.0), 1.0)
            q = np.clip(q, 0.0, 1.0)
        cand, tgt, q = _max_per_pair(cand, tgt, q, n)
    q = round_qualities(q, decimals)
    indptr = np.zeros(n_cand + 1, dtype=np.int64)
    np.cumsum(np.bincount(cand, minlength=n_cand), out=indptr[1:])
    return Instance.from_csr(indptr, tgt, q, sc.offsets, n, trajectory_names=sc.trajectory_names,
                             robot_names=robot_names, target_names=target_names, name=name,
                             meta=meta)


def _sensing_qualities(sc: Scene, kind: str, cand: np.ndarray, tgt: np.ndarray):
    """Qualities from mgc.sensing for the footprint pairs, one robot at a time."""
    from mgc.sensing.quality import trajectory_qualities as func

    cand, tgt = _unique_pairs(cand, tgt, sc.n_targets)
    static = sc.targets.shape[0] == 1 or not np.any(sc.targets[1:] != sc.targets[:1])
    out_c, out_t, out_q = [], [], []
    robot = np.searchsorted(sc.offsets, cand, side="right") - 1
    bounds = np.searchsorted(robot, np.arange(sc.n_robots + 1))
    for j in range(sc.n_robots):
        lo, hi = bounds[j], bounds[j + 1]
        if lo == hi:
            continue
        rows = cand[lo:hi]
        cols = tgt[lo:hi]
        sub, inverse = np.unique(cols, return_inverse=True)
        c0, c1 = int(sc.offsets[j]), int(sc.offsets[j + 1])
        targets = sc.targets[0, sub] if static else sc.targets[:, sub]
        try:
            qual = np.asarray(func(kind, sc.poses[c0:c1], targets), dtype=np.float64)
        except ValueError as exc:
            raise InvalidArgumentError("quality", f"sensing:{kind}", str(exc)) from None
        if qual.shape != (c1 - c0, sub.size):
            raise InvalidArgumentError(
                "quality", f"sensing:{kind}",
                f"trajectory_qualities returned shape {qual.shape}, expected {(c1 - c0, sub.size)}")
        vals = qual[rows - c0, inverse]
        bad = ~np.isfinite(vals) | (vals < 0)
        if bad.any():
            raise InvalidArgumentError("quality", f"sensing:{kind}",
                                       f"trajectory_qualities returned {vals[bad][0]!r}")
        keep = vals > 0
        out_c.append(rows[keep]); out_t.append(cols[keep]); out_q.append(vals[keep])
    if not out_c:
        e = np.zeros(0, dtype=np.int64)
        return e, e, np.zeros(0)
    return np.concatenate(out_c), np.concatenate(out_t), np.concatenate(out_q)


def _unique_pairs(cand: np.ndarray, tgt: np.ndarray, n: int):
    key = np.unique(cand * max(n, 1) + tgt)
    return key // max(n, 1), key % max(n, 1)


# ---------------------------------------------------------------------- the generator
def _refuse_oversized(k: Any, m: Any, n: Any, side: Any, area_per_robot: Any, samples: Any,
                      radius: Any, fov: Any) -> None:
    """Refuse, before anything is allocated, sizes whose footprint pairs cannot fit in memory.

    The estimate is the expected number of (candidate, sample time, target) pairs at uniform
    target density; bad values are left for :func:`scene` and :func:`cover` to report.
    """
    numbers_ = (k, m, n, area_per_robot, samples) + ((side,) if side is not None else ())
    if fov is not None or not all(isinstance(v, (int, float)) and not isinstance(v, bool)
                                  and v > 0 for v in numbers_):
        return
    r = 2.0 if radius is None else radius
    if not isinstance(r, (int, float)) or isinstance(r, bool) or r < 0:
        return
    sq = float(side) ** 2 if side is not None else float(k) * area_per_robot
    per_sample = min(float(n), n * math.pi * r * r / sq + 1.0)
    pairs = int(k * m * samples * per_sample)
    check_fits(int(n), int(k * m), pairs // int(samples),
               extra_bytes=24 * pairs + 48 * int(k * m * samples) + 16 * int(n * samples))


def _coverage_record(radius: Any, fov: Any, quality: Any, c: Any, decimals: Any) -> dict[str, Any]:
    """The coverage parameters as the meta records them (:func:`cover` validates them):
    the default radius filled in, numbers as floats, a former quality name replaced."""
    params = {"radius": radius, "fov": fov,
              "quality": QUALITY_ALIASES.get(quality, quality) if isinstance(quality, str)
              else quality, "c": c, "decimals": decimals}
    if radius is None and fov is None:
        params["radius"] = 2.0
    for key in ("radius", "fov", "c"):
        if isinstance(params[key], (int, float)) and not isinstance(params[key], bool):
            params[key] = float(params[key])
    if decimals is not None:
        params["decimals"] = check_int("decimals", decimals, minimum=0, maximum=15)
    return params


def geometric(
    k: int,
    m: int,
    n: int,
    *,
    side: float | None = None,
    area_per_robot: float = 50.0,
    targets: str = "uniform",
    clusters: int | None = None,
    spread: float = 2.0,
    robots: str = "uniform",
    motion: str = "radial",
    step: float = 1.0,
    horizon: int = 2,
    obstacles: float = 0.0,
    samples: int = 5,
    altitude: float = 3.5,
    altitudes: Any = None,
    target_speed: float = 0.0,
    radius: float | None = None,
    fov: float | None = None,
    quality: str = "inverse-min-distance",
    c: float = 0.0,
    decimals: int | None = None,
    rng: Any = None,
    name: str | None = None,
) -> Instance:
    """A geometric instance: k robots with m candidate trajectories over n ground targets.

    Parameters
    ----------
    k, m, n : int
        Robots (>= 1), candidates per robot (>= 1) and targets (>= 0). Every robot gets
        exactly m candidates, except with ``motion="graph"`` near the border or obstacles,
        where fewer paths may exist.
    side : float or None
        Side of the square (metres); default ``sqrt(k * area_per_robot)``.
    area_per_robot : float
        Square metres per robot when ``side`` is None (50: the paper's 8 robots on 20 x 20 m).
    targets : {"uniform", "clustered", "near-robots"}
        Uniform in the square; around ``clusters`` uniform centres (default k // 2); or around
        the robots (the paper's start, Section VI); Gaussian offsets of std ``spread`` metres,
        clipped to the square.
    robots : {"uniform", "grid"}
        Start positions: uniform in the square, or a near-square lattice.
    motion : {"radial", "grid4", "offsets", "graph"}
        Candidate trajectories (see :func:`motion_primitives`): straight moves of length
        ``step`` (radial: stay + m - 1 headings; grid4: stay + 4 neighbours, m = 5;
        offsets: an s x s lattice of end points, m = s^2), or stay plus m - 1 simple paths of
        ``horizon`` edges on a networkx grid graph of spacing ``step`` with a fraction
        ``obstacles`` of its nodes removed.
    samples : int
        Pose samples per trajectory, at fractions 1/T, ..., 1 of the round (1: the end
        positions only, "candidate positions").
    altitude : float
        Start altitude (metres; the paper flies at 3.5 m).
    altitudes : list of float or None
        Altitude levels to choose from; the candidates are every (level, primitive) pair, the
        altitude changing linearly over the round (m must be a multiple of the number of
        levels). None: keep ``altitude``.
    target_speed : float
        Predicted displacement of each target over the round (metres, random heading,
        constant velocity).
    radius, fov : float or None
        Footprint radius (metres; default 2) or full field-of-view angle (degrees, radius
        ``z tan(fov / 2)``): at most one.
    quality : str
        ``"inverse-min-distance"`` (``1 / (d + c)``, d the nearest distance in the footprint),
        ``"binary"``, ``"linear"`` or
        ``"sensing:<kind>"``; see the module docstring.
    c : float
        The offset in ``1 / (d + c)`` (>= 0; > 0 when the altitude can be 0).
    decimals : int or None
        Round the qualities (smaller files, more ties).
    rng : int, numpy.random.Generator or None
        Seed (recorded in ``meta``) or generator.
    name : str or None
        Instance name (default ``geometric-k{k}-m{m}-n{n}-s{seed}``).
    """
    _refuse_oversized(k, m, n, side, area_per_robot, samples, radius, fov)
    sc, params, seed = scene(
        k, m, n, side=side, area_per_robot=area_per_robot, targets=targets, clusters=clusters,
        spread=spread, robots=robots, motion=motion, step=step, horizon=horizon,
        obstacles=obstacles, samples=samples, altitude=altitude, altitudes=altitudes,
        target_speed=target_speed, rng=rng)
    if name is None:
        name = f"geometric-k{params['k']}-m{params['m']}-n{params['n']}" + (
            f"-s{seed}" if seed is not None else "")
    params = {**params, **_coverage_record(radius, fov, quality, c, decimals)}
    return cover(sc, radius=radius, fov=fov, quality=quality, c=c, decimals=decimals, name=name,
                 meta=generator_meta(NAME, VERSION, params, seed))


def _largest_footprint(robots: Any, cov: dict[str, Any], motion: dict[str, Any]) -> float | None:
    """The largest footprint radius of :func:`from_positions`' coverage options (None when
    they are not plain numbers: :func:`cover` reports them)."""
    radius, fov = cov["radius"], cov["fov"]
    if fov is None:
        return radius if isinstance(radius, float) and math.isfinite(radius) else None
    if not isinstance(fov, float) or not 0 < fov < 180:
        return None
    heights = [motion.get("altitude", 3.5), *(motion.get("altitudes") or ())]
    try:
        arr = np.asarray(robots, dtype=np.float64)
        if arr.ndim == 2 and arr.shape[1] == 3 and arr.size:
            heights.append(float(arr[:, 2].max()))
        z = max(float(h) for h in heights)
    except (TypeError, ValueError):
        return None
    return z * math.tan(math.radians(fov) / 2) if math.isfinite(z) else None


#: The version of the ``positions`` recipe recorded in the meta of :func:`from_positions`.
POSITIONS_VERSION = 1


def from_positions(
    robots: Any,
    targets: Any,
    *,
    velocities: Any = None,
    rng: Any = 0,
    name: str = "positions",
    robot_names: Any = None,
    target_names: Any = None,
    meta: dict[str, Any] | None = None,
    **options: Any,
) -> Instance:
    """The instance of given robot and target positions, with :func:`geometric`'s motion and
    quality options (``m`` is required; the accepted names are
    :data:`mgc.generators.registry.POSITION_PARAMS`, their defaults :func:`geometric`'s).

    ``robots`` is ``(k, 2)`` or ``(k, 3)`` (a start altitude per robot), ``targets`` ``(n, 2)``,
    ``velocities`` ``(n, 2)`` metres per round or None (see :func:`scene_from_positions`).
    ``rng`` seeds what is random (random target headings with ``target_speed``, the paths of
    ``motion="graph"``); the default 0 makes the same positions give the same instance.
    ``meta`` is merged into the recorded meta (``mgc import`` records the source files).

    >>> inst = from_positions([[0, 0], [10, 0]], [[0.5, 0], [9, 1], [30, 30]], m=9)
    >>> inst.n_robots, inst.n_candidates, inst.n_targets
    (2, 18, 3)
    >>> inst.meta["generator"], inst.meta["parameters"]["motion"]
    ('positions', 'radial')
    """
    from mgc.generators.registry import POSITION_PARAMS

    for key in options:
        if key not in POSITION_PARAMS:
            raise InvalidArgumentError(key, options[key], "not an option of positions (its "
                                       f"options: {', '.join(POSITION_PARAMS)})")
    if "m" not in options:
        raise InvalidArgumentError("m", None, "required: candidate trajectories per robot")
    coverage = ("radius", "fov", "quality", "c", "decimals")
    motion = {k: v for k, v in options.items() if k not in coverage}
    cov = {k: v for k, v in options.items() if k in coverage}
    defaults = {p.name: p.default for p in get_kind(NAME).params if p.name in coverage}
    cov_params = _coverage_record(**{**defaults, **cov})
    sc, params, seed = scene_from_positions(robots, targets, velocities=velocities, rng=rng,
                                            footprint=_largest_footprint(robots, cov_params,
                                                                         motion), **motion)
    record = generator_meta("positions", POSITIONS_VERSION, {**params, **cov_params}, seed,
                            **(meta or {}))
    return cover(sc, name=name, meta=record, robot_names=robot_names, target_names=target_names,
                 **cov)
