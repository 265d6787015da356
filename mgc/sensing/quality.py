"""Named quality functions: how well a candidate trajectory tracks each target.

This is the plug-in point between sensing and planning (the generators and the simulator call
it): :func:`trajectory_qualities` scores ``c`` candidate trajectories, each sampled at ``T``
instants, against ``n`` targets and returns the ``(c, n)`` matrix ``q_i(R_j(x))`` of the
weighted MGC problem (Section V-B of the paper).

At each instant a target is *in view* when it projects into the image of the pose at that
instant (:func:`mgc.sensing.footprint.in_view`). The registered kinds, and how each aggregates
over the ``T`` instants (0 when the target is never in view):

``"binary-footprint"``
    1 if the target is in view at some instant, else 0 (unweighted MGC, Section V-A).
``"inverse-distance"``
    the time average ``(1/T) sum_t [in view at t] / d_t`` of the instantaneous quality
    ``1/d`` of Section IV, with ``d_t`` the 3-D camera-target distance (1/m).
``"inverse-min-distance"``
    ``1 / min_{t in view} d_t`` -- the weight of the paper's simulations (Fig. 4) (1/m).
``"inverse-area"``
    ``max_{t in view} 1 / area(U_t)``, with ``U_t`` the uncertainty region (Section III) of the
    target's *nominal* pixel (the one it falls in seen from the pose at ``t`` without error),
    under the pose/pixel ``uncertainty``: the best view along the trajectory (1/m^2). A region
    that is unbounded (part of it at or above the horizon) counts as quality 0.

With ``T = 1`` the two distance kinds agree. Every value is finite and ``>= 0``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Callable

import numpy as np

from mgc.errors import InvalidArgumentError
from mgc.sensing.backprojection import (DEFAULT_YAW_SAMPLES, nominal_pixels,
                                        uncertainty_regions)
from mgc.sensing.camera import (DEFAULT_CAMERA, SECTION_VII_UNCERTAINTY, Camera, Uncertainty,
                                check_poses)
from mgc.sensing.footprint import in_view, sees_ground

__all__ = ["QualityFunction", "QUALITY_FUNCTIONS", "trajectory_qualities", "instant_qualities",
           "qualities_in_view", "quality_kinds"]


@dataclass(frozen=True)
class _Context:
    poses: np.ndarray  # (c, T, 6)
    targets: np.ndarray  # (T, n, 3)
    visible: np.ndarray  # (c, T, n) bool
    distance: np.ndarray  # (c, T, n) metres, > 0
    camera: Camera
    uncertainty: Uncertainty
    yaw_samples: int


@dataclass(frozen=True)
class QualityFunction:
    """A registered quality: ``name``, ``units``, how it ``aggregates`` over the instants, and
    the function mapping the per-instant context to the ``(c, n)`` qualities."""

    name: str
    units: str
    aggregation: str
    compute: Callable[[_Context], np.ndarray]


def _binary(ctx: _Context) -> np.ndarray:
    return ctx.visible.any(axis=1).astype(float)


def _inverse_distance(ctx: _Context) -> np.ndarray:
    inst = np.where(ctx.visible, 1.0 / ctx.distance, 0.0)
    return inst.mean(axis=1)


def _inverse_min_distance(ctx: _Context) -> np.ndarray:
    d = np.where(ctx.visible, ctx.distance, np.inf).min(axis=1)
    return np.where(np.isfinite(d), 1.0 / np.where(np.isfinite(d), d, 1.0), 0.0)


def _inverse_area(ctx: _Context) -> np.ndarray:
    c, T, n = ctx.visible.shape
    q = np.zeros((c, T, n))
    idx = np.nonzero(ctx.visible)
    if idx[0].size:
        poses = ctx.poses[idx[0], idx[1]]
        targets = ctx.targets[idx[1], idx[2]]
        pixels, ok = nominal_pixels(ctx.camera, poses, targets)
        regions = uncertainty_regions(ctx.camera, poses, pixels, ctx.uncertainty,
                                      yaw_samples=ctx.yaw_samples, on_unbounded="inf")
        areas = regions.areas
        q[idx] = np.where(regions.bounded & ok, 1.0 / np.where(regions.bounded, areas, 1.0), 0.0)
    return q.max(axis=1) if T else np.zeros((c, n))


#: The registry of quality kinds (see the module docstring for their definitions).
QUALITY_FUNCTIONS: dict[str, QualityFunction] = {
    "binary-footprint": QualityFunction(
        "binary-footprint", "1", "1 if in view at any instant", _binary),
    "inverse-distance": QualityFunction(
        "inverse-distance", "1/m", "mean over the T instants of [in view] / distance",
        _inverse_distance),
    "inverse-min-distance": QualityFunction(
        "inverse-min-distance", "1/m", "1 / min over instants in view of the distance",
        _inverse_min_distance),
    "inverse-area": QualityFunction(
        "inverse-area", "1/m^2", "max over instants in view of 1 / uncertainty-region area",
        _inverse_area),
}


def quality_kinds() -> list[str]:
    """The registered quality kinds, sorted."""
    return sorted(QUALITY_FUNCTIONS)


def _check_targets(targets: Any, T: int) -> np.ndarray:
    try:
        a = np.asarray(targets, dtype=float)
    except (TypeError, ValueError):
        raise InvalidArgumentError("targets", targets, "must be an array of numbers") from None
    if a.ndim == 2 and a.shape[1] == 2:
        a = np.broadcast_to(a, (T,) + a.shape)
    elif a.ndim == 3 and a.shape[2] == 2:
        if a.shape[0] != T:
            raise InvalidArgumentError("targets", a.shape,
                                       f"predicted positions must have T = {T} instants "
                                       "(the second axis of poses)")
    else:
        raise InvalidArgumentError("targets", a.shape,
                                   "must have shape (n, 2) (static) or (T, n, 2) (predicted)")
    if not np.all(np.isfinite(a)):
        raise InvalidArgumentError("targets", "non-finite entry", "must be finite")
    return np.concatenate([a, np.zeros(a.shape[:-1] + (1,))], axis=-1)


def trajectory_qualities(kind: str, poses: np.ndarray, targets: np.ndarray, *,
                         camera: Camera | None = None, uncertainty: Uncertainty | None = None,
                         yaw_samples: int = DEFAULT_YAW_SAMPLES) -> np.ndarray:
    """Qualities ``(c, n)`` of ``c`` candidate trajectories for ``n`` targets.

    Parameters
    ----------
    kind
        one of :data:`QUALITY_FUNCTIONS` (``"inverse-area"``, ``"inverse-distance"``,
        ``"inverse-min-distance"``, ``"binary-footprint"``); see the module docstring for how
        each aggregates over the instants. An unknown kind is a ``ValueError``
        (:class:`~mgc.errors.InvalidArgumentError`) naming the known ones.
    poses
        ``(c, T, 6)``: trajectory ``x`` at instant ``t`` is ``(x, y, z, roll, pitch, yaw)``
        (conventions in :mod:`mgc.sensing.camera`); heights must be ``> 0`` and every pose
        must see some ground (a camera at or above the horizon is an error, not quality 0).
    targets
        ``(n, 2)`` static ground positions, or ``(T, n, 2)`` predicted positions per instant.
    camera
        default :data:`~mgc.sensing.camera.DEFAULT_CAMERA` (640x480 px, 60 degree horizontal
        field of view, looking down).
    uncertainty
        used by ``"inverse-area"``; default the Section VII-A bounds
        (:data:`~mgc.sensing.camera.SECTION_VII_UNCERTAINTY`).

    Returns a float array ``(c, n)``, finite and ``>= 0`` (0 = never in view). Cost is
    ``O(c T n)`` numpy work, plus one uncertainty region per (trajectory, instant, target) in
    view for ``"inverse-area"`` (about 50-100 us each, ``benchmarks/results/sensing.md``).

    >>> import numpy as np
    >>> poses = np.array([[[0, 0, 2, 0, 0, 0]], [[5, 0, 2, 0, 0, 0]]], float)  # c=2, T=1
    >>> trajectory_qualities("inverse-min-distance", poses, [[0.0, 0.0], [5.0, 1.0]]).round(3)
    array([[0.5  , 0.   ],
           [0.   , 0.447]])
    """
    camera, uncertainty = _resolve(kind, camera, uncertainty)
    poses = check_poses(poses, "poses", ndim=3)
    c, T, _ = poses.shape
    if T < 1:
        raise InvalidArgumentError("poses", poses.shape, "need at least one instant (T >= 1)")
    tg = _check_targets(targets, T)  # (T, n, 3)
    n = tg.shape[1]
    if c == 0 or n == 0:
        return np.zeros((c, n))
    ground = sees_ground(camera, poses)
    if not ground.all():
        bad = np.argwhere(~ground)[0]
        raise InvalidArgumentError(f"poses[{bad[0]}, {bad[1]}]", poses[bad[0], bad[1]].tolist(),
                                   "the camera sees no ground (it points at or above the "
                                   "horizon; angles are in radians)")
    visible = in_view(camera, poses[:, :, None, :], tg[None])  # (c, T, n)
    return _evaluate(kind, poses, tg, visible, camera, uncertainty, yaw_samples)


def _resolve(kind: str, camera: Camera | None, uncertainty: Uncertainty | None
             ) -> tuple[Camera, Uncertainty]:
    if not isinstance(kind, str) or kind not in QUALITY_FUNCTIONS:
        raise InvalidArgumentError("kind", kind,
                                   f"unknown quality kind; known: {', '.join(quality_kinds())}")
    camera = DEFAULT_CAMERA if camera is None else camera
    if not isinstance(camera, Camera):
        raise InvalidArgumentError("camera", camera, "must be an mgc.sensing.Camera")
    uncertainty = SECTION_VII_UNCERTAINTY if uncertainty is None else uncertainty
    if not isinstance(uncertainty, Uncertainty):
        raise InvalidArgumentError("uncertainty", uncertainty, "must be an mgc.sensing.Uncertainty")
    return camera, uncertainty


def _evaluate(kind: str, poses: np.ndarray, tg: np.ndarray, visible: np.ndarray,
              camera: Camera, uncertainty: Uncertainty, yaw_samples: int) -> np.ndarray:
    distance = np.linalg.norm(tg[None] - poses[:, :, None, :3], axis=-1)
    ctx = _Context(poses, tg, visible, distance, camera, uncertainty, yaw_samples)
    out = np.asarray(QUALITY_FUNCTIONS[kind].compute(ctx), dtype=float)
    return np.ascontiguousarray(out)


def qualities_in_view(kind: str, poses: np.ndarray, targets: np.ndarray, visible: np.ndarray,
                      *, camera: Camera | None = None, uncertainty: Uncertainty | None = None,
                      yaw_samples: int = DEFAULT_YAW_SAMPLES) -> np.ndarray:
    """:func:`trajectory_qualities` for a footprint model other than the image rectangle.

    ``visible`` ``(c, T, n)`` (bool) says which target is in view at which instant of which
    trajectory -- e.g. a disc of radius ``z tan(fov / 2)`` under the robot, as in the
    simulator (:mod:`mgc.sim.sensors`) -- and the registered ``kind`` aggregates over those
    instants exactly as :func:`trajectory_qualities` does. ``poses`` ``(c, T, 6)`` with heights
    ``> 0`` and ``targets`` ``(n, 2)`` or ``(T, n, 2)`` as there. Targets that ``visible``
    marks out of view get nothing from that instant; ``"inverse-area"`` still needs the
    target's nominal pixel inside the image (else quality 0).

    >>> import numpy as np
    >>> poses = np.array([[[0, 0, 2, 0, 0, 0], [3, 0, 2, 0, 0, 0]]], float)  # c=1, T=2
    >>> seen = np.array([[[True], [True]]])
    >>> qualities_in_view("inverse-min-distance", poses, [[3.0, 0.0]], seen).round(3)
    array([[0.5]])
    """
    camera, uncertainty = _resolve(kind, camera, uncertainty)
    poses = check_poses(poses, "poses", ndim=3)
    c, T, _ = poses.shape
    if T < 1:
        raise InvalidArgumentError("poses", poses.shape, "need at least one instant (T >= 1)")
    if np.any(poses[..., 2] <= 0):
        raise InvalidArgumentError("poses", "height <= 0", "heights must be > 0")
    tg = _check_targets(targets, T)
    visible = np.asarray(visible)
    if visible.dtype != bool or visible.shape != (c, T, tg.shape[1]):
        raise InvalidArgumentError("visible", getattr(visible, "shape", visible),
                                   f"must be a boolean array of shape {(c, T, tg.shape[1])}")
    if c == 0 or tg.shape[1] == 0:
        return np.zeros((c, tg.shape[1]))
    return _evaluate(kind, poses, tg, visible, camera, uncertainty, yaw_samples)


def instant_qualities(kind: str, poses: np.ndarray, targets: np.ndarray, **kwargs: Any
                      ) -> np.ndarray:
    """Qualities ``(m, n)`` of ``m`` single poses ``(m, 6)`` for targets ``(n, 2)`` at one
    instant: :func:`trajectory_qualities` with ``T = 1``."""
    poses = np.asarray(poses, dtype=float)
    if poses.ndim != 2:
        raise InvalidArgumentError("poses", poses.shape, "must have shape (m, 6)")
    return trajectory_qualities(kind, poses[:, None, :], targets, **kwargs)
