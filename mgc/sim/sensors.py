"""Sensors: which targets a robot's downward camera sees, what it measures, and how well.

A robot at ``(x, y, z)`` flies level with its camera looking straight down (yaw 0: a
quadrotor need not turn to change direction). A :class:`Sensor` answers

* :meth:`~Sensor.visible`: whether ground points are in view of poses (the footprint test);
* :meth:`~Sensor.pairs`: every (robot, target) pair in view at one instant, pruned first by
  the footprint's radius (:mod:`mgc.sim._pairs`, a k-d tree when there are many);
* :meth:`~Sensor.qualities`: the ``(c, n)`` qualities of trajectories for a quality *kind* of
  :mod:`mgc.sensing.quality` (``"inverse-min-distance"`` is the paper's Fig. 4 weight), with
  this sensor's footprint deciding what is in view
  (:func:`mgc.sensing.quality.qualities_in_view`);
* :meth:`~Sensor.pair_qualities`: the same for a list of (trajectory, target) pairs, each in
  its own frame -- what the simulator uses at scale, instead of a ``(c, n)`` block per robot
  (see its docstring for when it applies and why it is exact);
* :meth:`~Sensor.measure`: one position measurement per target in view, from the nearest
  robot seeing it, exact or perturbed by a :class:`BackprojectionNoise`;
* :meth:`~Sensor.observe`: what the team senses at one instant, as :class:`Measurements`
  (the pairs in view and the measurements) -- what the simulation loop calls. A sensor with
  another idea of a measurement (one per robot, misses, false alarms) overrides it.

:class:`DiscSensor`
    the footprint is the disc of radius ``z tan(fov / 2)`` under the robot (the paper's
    simulation; ``fov`` 60 degrees gives 2.02 m at 3.5 m, and the paper's experiment found
    sqrt(2) m at 2.5 m, i.e. 59 degrees).
:class:`CameraSensor`
    the exact footprint of :mod:`mgc.sensing`: the image rectangle of a pinhole
    :class:`~mgc.sensing.camera.Camera` projected on the ground
    (:func:`mgc.sensing.footprint.in_view`); its :meth:`~Sensor.radius` is the radius of the
    circle through the footprint's corners, and :meth:`~Sensor.footprint` the corners
    themselves (the trace's ``corner*`` columns).
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from mgc._moved import moved
from mgc.errors import InvalidArgumentError
from mgc.sensing.backprojection import backproject_point
from mgc.sensing.camera import (DEFAULT_CAMERA, SECTION_VII_UNCERTAINTY, Camera, Uncertainty,
                                pixel_rays, project)
from mgc.sensing.footprint import footprint_vertices, image_corners, in_view
from mgc.sensing.quality import qualities_in_view
from mgc.sim._pairs import near_pairs
from mgc.validation import check_float

__all__ = ["Sensor", "DiscSensor", "CameraSensor", "BackprojectionNoise", "Measurements",
           "level_poses", "RELATIVE_KINDS", "PAIR_BLOCK"]

#: The quality kinds that depend on a robot and a target only through what is in view and
#: the camera-target distance: :meth:`Sensor.pair_qualities` evaluates them pair by pair.
#: Each says whether it sums over the instants (so that the order of the sum matters).
RELATIVE_KINDS = {"binary-footprint": False, "inverse-distance": True,
                  "inverse-min-distance": False}

#: Pair-instants evaluated at once by :meth:`Sensor.pair_qualities` (bounds its memory).
PAIR_BLOCK = 1 << 17


def _sensors_by_name() -> dict:
    """the mgc.sim.registry components of role 'sensor' (their names)"""
    return {DiscSensor.name: DiscSensor, CameraSensor.name: CameraSensor}


#: The classes by name, as before the registry (:mod:`mgc.sim.registry`).
__getattr__ = moved(__name__, {"SENSORS": _sensors_by_name})


def level_poses(positions: np.ndarray) -> np.ndarray:
    """Level, yaw-0 poses ``(..., 6)`` for positions ``(..., 3)``."""
    out = np.zeros(positions.shape[:-1] + (6,))
    out[..., :3] = positions
    return out


class BackprojectionNoise:
    """Measurement noise from the backprojection model of Section III.

    The camera's true pose differs from the one the robot believes by an error uniform in the
    box of ``uncertainty`` (position, roll, pitch, yaw), and the target's pixel by a noise
    uniform in ``±uncertainty.pixels``; the measured position is the centre of that (quantised)
    pixel backprojected through the believed pose. The error is therefore bounded by the
    uncertainty region of :func:`mgc.sensing.backprojection.uncertainty_region`. Default: the
    Section VII-A bounds (±5 px, ±5 cm, ±pi/18 yaw, ±pi/48 roll and pitch).
    """

    def __init__(self, uncertainty: Uncertainty = SECTION_VII_UNCERTAINTY) -> None:
        if not isinstance(uncertainty, Uncertainty):
            raise InvalidArgumentError("uncertainty", uncertainty, "must be an mgc.sensing.Uncertainty")
        self.uncertainty = uncertainty

    def measure(self, camera: Camera, poses: np.ndarray, targets: np.ndarray,
                rng: np.random.Generator) -> np.ndarray:
        """Measured ground positions ``(P, 2)`` of ``targets`` ``(P, 2)`` seen from the
        believed ``poses`` ``(P, 6)``."""
        P = targets.shape[0]
        if P == 0:
            return np.zeros((0, 2))
        bounds = self.uncertainty.pose_bounds()
        true = poses + (2.0 * rng.random((P, 6)) - 1.0) * bounds
        uv, _ = project(camera, true, targets)
        uv = uv + (2.0 * rng.random((P, 2)) - 1.0) * self.uncertainty.pixels
        return backproject_point(camera, poses, np.floor(uv) + 0.5)

    def describe(self) -> dict:
        return {"model": "backprojection", **self.uncertainty.to_dict()}


@dataclass(frozen=True, eq=False)
class Measurements:
    """What the team sensed at time ``t`` (s): the robots' ``robots`` ``(k, 3)`` positions,
    the in-view ``pairs`` ``(j, i)`` (robot j sees target i, sorted by robot then target),
    and the measured target ``ids`` ``(p,)`` with their measured ``positions`` ``(p, 2)``."""

    t: float
    robots: np.ndarray
    pairs: tuple[np.ndarray, np.ndarray]
    ids: np.ndarray
    positions: np.ndarray


class Sensor(ABC):
    """A downward camera's footprint model; see the module docstring."""

    name: str = ""

    #: Whether what is in view depends only on the target's position relative to the robot
    #: (a level camera over flat ground): then :meth:`pair_qualities` may work in each
    #: pair's own frame. A sensor with occlusions or a map says False.
    relative: bool = False

    def __init__(self, camera: Camera, noise: BackprojectionNoise | None = None) -> None:
        self.camera = camera
        self.noise = noise

    @abstractmethod
    def radius(self, z: np.ndarray | float) -> np.ndarray:
        """The footprint's radius (m) at altitude ``z``: every point in view is within it."""

    def footprint(self, robots: np.ndarray) -> np.ndarray | None:
        """The footprint's polygon ``(..., V, 2)`` on the ground (counter-clockwise seen from
        above) for robots at ``robots`` ``(..., 3)``, or None when the footprint is the disc
        of :meth:`radius` (the trace and the figures draw what this returns)."""
        return None

    @abstractmethod
    def visible(self, poses: np.ndarray, points: np.ndarray) -> np.ndarray:
        """Whether ground ``points`` ``(..., 2)`` are in view of ``poses`` ``(..., 6)``
        (broadcast)."""

    def pairs(self, robots: np.ndarray, targets: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``(j, i)``: every robot ``j`` (positions ``(k, 3)``) and target ``i`` (``(n, 2)``)
        with the target in view, sorted by robot then target."""
        j, i = near_pairs(robots[:, :2], targets, self.radius(robots[:, 2]))
        if j.size:
            ok = self.visible(level_poses(robots[j]), targets[i])
            j, i = j[ok], i[ok]
        return j, i

    def qualities(self, kind: str, poses: np.ndarray, targets: np.ndarray,
                  visible: np.ndarray | None = None) -> np.ndarray:
        """Qualities ``(c, n)`` of trajectories ``poses`` ``(c, T, 6)`` for targets ``(T, n,
        2)`` under quality ``kind``; ``visible`` ``(c, T, n)`` when already known."""
        if visible is None:
            visible = self.visible(poses[:, :, None, :], targets[None])
        return qualities_in_view(kind, poses, targets, visible, camera=self.camera)

    def pair_qualities(self, kind: str, robots: np.ndarray, targets: np.ndarray, *,
                       alone: np.ndarray | bool = False, visible: np.ndarray | None = None
                       ) -> np.ndarray | None:
        """Qualities ``(P,)`` of ``P`` (trajectory, target) pairs under quality ``kind``: the
        robot's positions ``robots`` ``(P, T, 3)`` and the target's ``targets`` ``(P, T, 2)``
        at the same T instants; or None when this sensor or kind cannot be evaluated so (the
        caller then uses :meth:`qualities` on blocks).

        It applies to a :attr:`relative` sensor and a kind of :data:`RELATIVE_KINDS`: each
        pair is moved to its own frame (the target at the origin at every instant, the robot
        at ``robot - target``), where :meth:`visible` and the kind's function of
        :mod:`mgc.sensing.quality` give the same bits as in the world's frame (every
        computation starts from ``target - robot``, and ``0 - (r - t)`` rounds as ``t - r``;
        the level camera's rotation has entries 0 and +-1). Every number equals the one
        :meth:`qualities` gives for the same trajectory and target: a kind that averages over
        the instants (``"inverse-distance"``) sums them in the order numpy uses for a block
        of two or more targets, or, where ``alone`` (a pair's trajectory had this one target
        in its block), for a block of one; a minimum or an "any" is exact in any order. Pairs never in view get 0 without being
        evaluated. ``visible`` ``(P, T)``: what is in view when the caller knows it already
        (the pairs a sensing step found), else :meth:`visible` decides. Memory:
        :data:`PAIR_BLOCK` pair-instants at a time.
        """
        if not self.relative or kind not in RELATIVE_KINDS:
            return None
        P, T = robots.shape[:2]
        out = np.zeros(P)
        alone = np.broadcast_to(np.asarray(alone, dtype=bool), (P,))
        step = max(1, PAIR_BLOCK // max(T, 1))
        origin = np.zeros(2)
        for lo in range(0, P, step):
            rel = robots[lo:lo + step].copy()
            rel[..., :2] -= targets[lo:lo + step]
            poses = level_poses(rel)
            shown = self.visible(poses, origin) if visible is None else visible[lo:lo + step]
            seen = np.flatnonzero(shown.any(axis=1))
            for single in ((True, False) if RELATIVE_KINDS[kind] else (True,)):
                rows = seen[alone[lo + seen] == single] if RELATIVE_KINDS[kind] else seen
                if rows.size == 0:
                    continue
                width = 1 if single else 2  # a second, never visible, column: numpy's order
                vis = np.zeros((rows.size, T, width), dtype=bool)
                vis[:, :, 0] = shown[rows]
                q = self.qualities(kind, poses[rows], np.zeros((T, width, 2)), vis)
                out[lo + rows] = q[:, 0]
        return out

    def measure(self, robots: np.ndarray, targets: np.ndarray, j: np.ndarray, i: np.ndarray,
                rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
        """One measurement per target in view (pairs ``(j, i)``), from the nearest robot
        seeing it: ``(target ids, measured positions (len, 2))``."""
        if i.size == 0:
            return i, np.zeros((0, 2))
        if self.noise is None:  # exact: who measures does not matter
            ids = np.flatnonzero(np.bincount(i, minlength=targets.shape[0]))
            return ids, targets[ids]
        d2 = ((robots[j] - np.column_stack([targets[i], np.zeros(i.size)])) ** 2).sum(-1)
        order = np.lexsort((d2, i))
        first = np.concatenate([[True], i[order][1:] != i[order][:-1]])
        pick = order[first]
        ids, who = i[pick], j[pick]
        return ids, self.noise.measure(self.camera, level_poses(robots[who]), targets[ids], rng)

    def observe(self, t: float, robots: np.ndarray, targets: np.ndarray,
                rng: np.random.Generator) -> Measurements:
        """What robots at ``robots`` ``(k, 3)`` sense of targets at ``targets`` ``(n, 2)`` at
        time ``t``: the pairs in view and one measurement per target seen
        (:meth:`pairs`, :meth:`measure`; the noise draws from ``rng``)."""
        pairs = self.pairs(robots, targets)
        ids, measured = self.measure(robots, targets, *pairs, rng)
        return Measurements(float(t), robots, pairs, ids, measured)

    def describe(self) -> dict:
        return {"model": self.name, "camera": self.camera.describe(),
                "noise": None if self.noise is None else self.noise.describe()}


class DiscSensor(Sensor):
    """A disc footprint of radius ``z tan(fov / 2)`` (``fov`` the full angle, degrees).

    Its camera (for quality kinds that need pixels, and for the noise model) is a 640 x 480
    pinhole with ``fov`` across the image diagonal, so that the disc fits inside the image's
    circumscribed circle.
    """

    name = "disc"
    relative = True

    def __init__(self, fov: float = 60.0, noise: BackprojectionNoise | None = None) -> None:
        self.fov = check_float("fov", fov, minimum=0.0, maximum=180.0, strict_minimum=True,
                               strict_maximum=True)
        self._tan = math.tan(math.radians(self.fov) / 2.0)
        super().__init__(Camera.from_fov(640, 480, self.fov, axis="diagonal"), noise)

    def radius(self, z):
        return np.asarray(z, dtype=float) * self._tan

    def pairs(self, robots, targets):
        # The disc is exactly the radius test of the pruning step.
        return near_pairs(robots[:, :2], targets, self.radius(robots[:, 2]))

    def visible(self, poses, points):
        d2 = ((points[..., :2] - poses[..., :2]) ** 2).sum(-1)
        r = poses[..., 2] * self._tan
        return d2 <= r * r

    def describe(self) -> dict:
        return {**super().describe(), "fov_deg": self.fov}


class CameraSensor(Sensor):
    """The exact image footprint of ``camera`` (default 640 x 480, 60 degrees horizontal)."""

    name = "camera"
    relative = True

    def __init__(self, camera: Camera = DEFAULT_CAMERA,
                 noise: BackprojectionNoise | None = None) -> None:
        if not isinstance(camera, Camera):
            raise InvalidArgumentError("camera", camera, "must be an mgc.sensing.Camera")
        rays = pixel_rays(camera, image_corners(camera))  # camera frame, z = 1
        self._spread = float(np.hypot(rays[:, 0], rays[:, 1]).max())
        super().__init__(camera, noise)

    def radius(self, z):
        return np.asarray(z, dtype=float) * self._spread

    def visible(self, poses, points):
        return in_view(self.camera, poses, points)

    def footprint(self, robots):
        """The image rectangle's corners on the ground (:func:`mgc.sensing.footprint.
        footprint_vertices` of the level, yaw-0 poses)."""
        return footprint_vertices(self.camera, level_poses(np.asarray(robots, dtype=float)))

