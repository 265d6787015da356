"""The ground footprint of the whole image and the in-view test (Section III).

The footprint of a pose is the image rectangle ``[0, W] x [0, H]`` backprojected onto the
ground ``z = 0``. A homography maps the rectangle to a convex quadrilateral as long as every
image corner looks below the horizon; if only some do, the footprint is unbounded, and if none
do the camera sees no ground. Both are errors here (:class:`mgc.errors.InvalidArgumentError`),
never a NaN. The in-view test does not need a bounded footprint: a ground point is in view when
it is in front of the camera and projects inside the image.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mgc.errors import InvalidArgumentError
from mgc.sensing.camera import (_HORIZON_EPS, Camera, camera_rotation, check_points,
                                check_poses, pixel_rays, project)

__all__ = ["image_corners", "footprint_vertices", "footprint", "in_view", "sees_ground",
           "ground_hits"]


def image_corners(camera: Camera) -> np.ndarray:
    """The image corners in the order that maps to a counter-clockwise footprint (seen from
    above): bottom-left, bottom-right, top-right, top-left, i.e. ``(0, H), (W, H), (W, 0),
    (0, 0)``."""
    W, H = float(camera.width_px), float(camera.height_px)
    return np.array([[0.0, H], [W, H], [W, 0.0], [0.0, 0.0]])


def ground_hits(camera: Camera, poses: np.ndarray, uv: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
    """Intersect the rays through image points ``uv`` (..., 2) of ``poses`` (..., 6) with the
    ground (no validation; shapes broadcast). Returns ``(points (..., 2), hits (...))``;
    points are 0 where the ray misses the ground (at or above the horizon)."""
    R = camera_rotation(poses)
    d = np.einsum("...ij,...j->...i", R, pixel_rays(camera, uv))
    dz = d[..., 2]
    hits = dz < -_HORIZON_EPS * np.linalg.norm(d, axis=-1)
    s = np.where(hits, -poses[..., 2] / np.where(hits, dz, -1.0), 0.0)
    pts = poses[..., :2] + s[..., None] * d[..., :2]
    return np.where(hits[..., None], pts, 0.0), hits


def sees_ground(camera: Camera, poses: Any) -> np.ndarray:
    """Whether any part of the image looks below the horizon, for poses ``(..., 6)``."""
    poses = check_poses(poses)
    corners = image_corners(camera)
    _, hits = ground_hits(camera, poses[..., None, :], corners)
    return hits.any(axis=-1)


def footprint_vertices(camera: Camera, poses: Any) -> np.ndarray:
    """Footprint quadrilaterals ``(..., 4, 2)`` (counter-clockwise seen from above) for poses
    ``(..., 6)``.

    Raises :class:`~mgc.errors.InvalidArgumentError` when a pose sees no ground, or when part
    of its image is at or above the horizon (the footprint is then unbounded).

    >>> from mgc.sensing.camera import Camera, Pose
    >>> cam = Camera.from_fov(640, 480, 90)
    >>> footprint_vertices(cam, Pose(0, 0, 1).as_array()).round(9).tolist()
    [[-0.75, 1.0], [-0.75, -1.0], [0.75, -1.0], [0.75, 1.0]]
    """
    poses = check_poses(poses)
    corners = image_corners(camera)
    pts, hits = ground_hits(camera, poses[..., None, :], corners)
    if not hits.all():
        bad = np.argwhere(~hits.all(axis=-1))[0]
        where = f"poses[{', '.join(map(str, bad))}]" if bad.size else "pose"
        value = poses[tuple(bad)].tolist()
        if not hits[tuple(bad)].any():
            raise InvalidArgumentError(where, value,
                                       "the camera sees no ground (it points at or above "
                                       "the horizon)")
        raise InvalidArgumentError(where, value,
                                   "part of the image is at or above the horizon, so the "
                                   "footprint is unbounded")
    return pts


def footprint(camera: Camera, pose: Any):
    """The footprint of one pose as a :class:`shapely.Polygon` on the ground plane."""
    import shapely

    v = footprint_vertices(camera, pose)
    if v.ndim != 2:
        raise InvalidArgumentError("pose", np.shape(pose), "must be a single pose of 6 values")
    return shapely.Polygon(v)


def in_view(camera: Camera, poses: Any, points: Any) -> np.ndarray:
    """Whether ground points (``(..., 2)`` or ``(..., 3)``) are seen by ``poses`` (``(..., 6)``,
    broadcast): in front of the camera and projecting into ``[0, W) x [0, H)``.

    >>> from mgc.sensing.camera import Camera, Pose
    >>> cam, p = Camera.from_fov(640, 480, 90), Pose(0, 0, 1).as_array()
    >>> in_view(cam, p, [[0.7, 0.9], [0.8, 0.0], [0.0, 0.0]]).tolist()
    [True, False, True]
    """
    poses = check_poses(poses)
    pts = check_points(points)
    uv, front = project(camera, poses, pts)
    uv = np.where(front[..., None], uv, -1.0)
    return (front & (uv[..., 0] >= 0) & (uv[..., 0] < camera.width_px)
            & (uv[..., 1] >= 0) & (uv[..., 1] < camera.height_px))
