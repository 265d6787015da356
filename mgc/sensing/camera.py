"""Camera, pose and pose/pixel uncertainty: the sensing model of Section III.

Conventions (all tested in ``tests/sensing/test_camera.py``)
-------------------------------------------------------------
World frame
    Right-handed, metres, ``z`` up; the ground is the plane ``z = 0``. A :class:`Pose` is the
    position of the camera centre (taken to be the robot's centre) and its attitude.
Body frame
    ``x`` forward, ``y`` left, ``z`` up (FLU). The attitude is
    ``R_world_body = Rz(yaw) @ Ry(pitch) @ Rx(roll)`` (intrinsic yaw-pitch-roll, i.e. roll is
    applied first in the body frame). Every angle is a right-hand rotation, in radians, so
    *positive roll lowers the right side* (the belly, and the camera, turn to the left, +y_body)
    and *positive pitch lowers the nose* (the camera turns backwards, -x_body); positive yaw turns
    the nose anticlockwise seen from above.
Camera frame and mount
    OpenCV style: ``x`` to the image right, ``y`` to the image bottom, ``z`` along the optical
    axis. The camera is mounted looking straight down: optical axis ``= -z_body``, image right
    ``= -y_body`` (the robot's right), image top ``= +x_body`` (forward). A level camera at yaw 0
    therefore sees world ``+x`` at the top of the image and world ``-y`` on the right; the image
    is the ground as seen from above, not mirrored.
Pixels
    Continuous image coordinates ``(u, v)``, ``u`` to the right, ``v`` down. Pixel ``(i, j)``
    (integers) is the unit square ``[i, i+1) x [j, j+1)``; the image is
    ``[0, width_px) x [0, height_px)``. Quantisation is ``floor``. The principal point of a
    camera built from a field of view is the image centre ``(width_px/2, height_px/2)``.

References: P. Tokekar, V. Isler, A. Franchi, "Multi-Target Visual Tracking With Aerial
Robots", IROS 2014, doi:10.1109/IROS.2014.6942986, Section III and Fig. 1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mgc.errors import InvalidArgumentError

__all__ = [
    "Camera",
    "Pose",
    "Uncertainty",
    "MOUNT_DOWN",
    "FOV_AXES",
    "rotation_matrix",
    "camera_rotation",
    "project",
    "pixel_rays",
    "DEFAULT_CAMERA",
    "SECTION_VII_UNCERTAINTY",
]

#: Rotation from the camera frame to the body frame for the downward mount (columns are the
#: camera axes written in the body frame): image right = -y_body, image down = -x_body,
#: optical axis = -z_body.
MOUNT_DOWN = np.array([[0.0, -1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
MOUNT_DOWN.setflags(write=False)

#: The image dimension a field of view is measured across.
FOV_AXES = ("horizontal", "vertical", "diagonal")

#: A ray whose downward component (relative to its length) is above ``-_HORIZON_EPS`` is taken
#: to miss the ground (it points at or above the horizon).
_HORIZON_EPS = 1e-9


def _readonly(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float, copy=True)
    a.setflags(write=False)
    return a


def _finite_float(field_name: str, value: Any) -> float:
    try:
        out = float(value)
    except (TypeError, ValueError):
        raise InvalidArgumentError(field_name, value, "must be a real number") from None
    if not math.isfinite(out):
        raise InvalidArgumentError(field_name, value, "must be finite")
    return out


@dataclass(frozen=True, eq=False)
class Camera:
    """A pinhole camera with a downward mount.

    Parameters
    ----------
    width_px, height_px
        Image size in pixels (positive integers).
    K
        3x3 intrinsic matrix ``[[fx, s, cx], [0, fy, cy], [0, 0, 1]]`` with ``fx, fy > 0``;
        stored read-only. Build one from a field of view with :meth:`from_fov`.

    >>> cam = Camera.from_fov(640, 480, 60)
    >>> round(cam.fx, 3), cam.cx, cam.cy
    (554.256, 320.0, 240.0)
    >>> round(cam.horizontal_fov_deg, 6), round(cam.vertical_fov_deg, 2)
    (60.0, 46.83)
    """

    width_px: int
    height_px: int
    K: np.ndarray = field(repr=False)

    def __post_init__(self) -> None:
        for name in ("width_px", "height_px"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
                raise InvalidArgumentError(name, value, "must be a positive integer")
            object.__setattr__(self, name, int(value))
        try:
            K = np.array(self.K, dtype=float)
        except (TypeError, ValueError):
            raise InvalidArgumentError("K", self.K, "must be a 3x3 array of numbers") from None
        if K.shape != (3, 3):
            raise InvalidArgumentError("K", self.K, f"must have shape (3, 3), not {K.shape}")
        if not np.all(np.isfinite(K)):
            raise InvalidArgumentError("K", K.tolist(), "must be finite")
        if K[1, 0] != 0 or K[2, 0] != 0 or K[2, 1] != 0 or K[2, 2] != 1:
            raise InvalidArgumentError(
                "K", K.tolist(), "must be upper triangular with K[2, 2] = 1")
        if K[0, 0] <= 0 or K[1, 1] <= 0:
            raise InvalidArgumentError("K", K.tolist(), "focal lengths K[0,0], K[1,1] must be > 0")
        object.__setattr__(self, "K", _readonly(K))

    @classmethod
    def from_fov(cls, width_px: int, height_px: int, fov_deg: float, *,
                 axis: str = "horizontal") -> "Camera":
        """Square pixels, principal point at the image centre, and the given field of view.

        ``fov_deg`` (degrees, in the open interval (0, 180)) is the full angle across the
        ``axis`` of the image: ``"horizontal"`` (width), ``"vertical"`` (height) or
        ``"diagonal"``. The focal length in pixels is ``f = (L / 2) / tan(fov / 2)`` with ``L``
        the width, height or diagonal in pixels.
        """
        fov = _finite_float("fov_deg", fov_deg)
        if not 0.0 < fov < 180.0:
            raise InvalidArgumentError("fov_deg", fov_deg, "must be in the open interval (0, 180)")
        if axis not in FOV_AXES:
            raise InvalidArgumentError("axis", axis, f"must be one of {', '.join(FOV_AXES)}")
        # Validate the size before using it.
        probe = cls(width_px, height_px, np.eye(3))
        w, h = probe.width_px, probe.height_px
        length = {"horizontal": w, "vertical": h, "diagonal": math.hypot(w, h)}[axis]
        f = (length / 2.0) / math.tan(math.radians(fov) / 2.0)
        K = np.array([[f, 0.0, w / 2.0], [0.0, f, h / 2.0], [0.0, 0.0, 1.0]])
        return cls(w, h, K)

    @property
    def fx(self) -> float:
        return float(self.K[0, 0])

    @property
    def fy(self) -> float:
        return float(self.K[1, 1])

    @property
    def cx(self) -> float:
        return float(self.K[0, 2])

    @property
    def cy(self) -> float:
        return float(self.K[1, 2])

    @property
    def horizontal_fov_deg(self) -> float:
        """Full angle between the left and right image edges through the principal point."""
        return math.degrees(math.atan(self.cx / self.fx)
                            + math.atan((self.width_px - self.cx) / self.fx))

    @property
    def vertical_fov_deg(self) -> float:
        """Full angle between the top and bottom image edges through the principal point."""
        return math.degrees(math.atan(self.cy / self.fy)
                            + math.atan((self.height_px - self.cy) / self.fy))

    @property
    def diagonal_fov_deg(self) -> float:
        """Angle between the rays through opposite image corners (0, 0) and (W, H)."""
        a = pixel_rays(self, np.array([0.0, 0.0]))
        b = pixel_rays(self, np.array([float(self.width_px), float(self.height_px)]))
        cos = float(a @ b / (np.linalg.norm(a) * np.linalg.norm(b)))
        return math.degrees(math.acos(max(-1.0, min(1.0, cos))))

    def describe(self) -> str:
        """One line: resolution, focal lengths and fields of view."""
        return (f"{self.width_px}x{self.height_px} px, fx={self.fx:.1f} fy={self.fy:.1f} px, "
                f"FOV {self.horizontal_fov_deg:.1f} x {self.vertical_fov_deg:.1f} deg "
                f"(diagonal {self.diagonal_fov_deg:.1f}), looking down")

    def to_dict(self) -> dict:
        return {"width_px": self.width_px, "height_px": self.height_px, "K": self.K.tolist(),
                "horizontal_fov_deg": self.horizontal_fov_deg,
                "vertical_fov_deg": self.vertical_fov_deg,
                "diagonal_fov_deg": self.diagonal_fov_deg}

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Camera):
            return NotImplemented
        return (self.width_px, self.height_px) == (other.width_px, other.height_px) and bool(
            np.array_equal(self.K, other.K))

    def __hash__(self) -> int:
        return hash((self.width_px, self.height_px, self.K.tobytes()))

    def __repr__(self) -> str:
        return f"Camera({self.describe()})"


@dataclass(frozen=True)
class Pose:
    """Camera pose: position ``(x, y, z)`` in metres (``z`` = height above the ground, > 0)
    and attitude ``(roll, pitch, yaw)`` in radians, with the conventions of this module.

    >>> Pose(0, 0, 5).as_array().tolist()
    [0.0, 0.0, 5.0, 0.0, 0.0, 0.0]
    """

    x: float
    y: float
    z: float
    roll: float = 0.0
    pitch: float = 0.0
    yaw: float = 0.0

    def __post_init__(self) -> None:
        for name in ("x", "y", "z", "roll", "pitch", "yaw"):
            object.__setattr__(self, name, _finite_float(name, getattr(self, name)))
        if self.z <= 0:
            raise InvalidArgumentError("z", self.z, "the camera height must be > 0")

    def as_array(self) -> np.ndarray:
        """``[x, y, z, roll, pitch, yaw]`` as a float array."""
        return np.array([self.x, self.y, self.z, self.roll, self.pitch, self.yaw])

    @classmethod
    def from_array(cls, values: Any) -> "Pose":
        a = np.asarray(values, dtype=float).reshape(-1)
        if a.shape != (6,):
            raise InvalidArgumentError("pose", values,
                                       "must have 6 entries x, y, z, roll, pitch, yaw")
        return cls(*a.tolist())


@dataclass(frozen=True)
class Uncertainty:
    """Bounds of the errors of Section III: every value is a half-width (``±``), all ``>= 0``.

    ``pixels``
        maximum pixel noise ``Δp`` (per image axis; the noise lies in a square).
    ``x, y, z``
        maximum error of the camera position, metres, per world axis.
    ``roll, pitch, yaw``
        maximum error of each attitude angle, radians (roll, pitch < pi/2; yaw <= pi).

    The true pose lies in the box ``estimate ± bounds`` (angles added to the estimated angles).

    >>> u = Uncertainty.section_vii()
    >>> u.pixels, u.x, round(u.yaw, 6), round(u.roll, 6)
    (5.0, 0.05, 0.174533, 0.06545)
    """

    pixels: float = 0.0
    x: float = 0.0
    y: float = 0.0
    z: float = 0.0
    roll: float = 0.0
    pitch: float = 0.0
    yaw: float = 0.0

    def __post_init__(self) -> None:
        for name in ("pixels", "x", "y", "z", "roll", "pitch", "yaw"):
            value = _finite_float(name, getattr(self, name))
            if value < 0:
                raise InvalidArgumentError(name, value, "an uncertainty bound must be >= 0")
            object.__setattr__(self, name, value)
        for name in ("roll", "pitch"):
            if getattr(self, name) >= math.pi / 2:
                raise InvalidArgumentError(name, getattr(self, name), "must be < pi/2")
        if self.yaw > math.pi:
            raise InvalidArgumentError("yaw", self.yaw, "must be <= pi")

    @classmethod
    def section_vii(cls) -> "Uncertainty":
        """The bounds of the paper's Section VII-A: ±5 px, ±5 cm per axis, ±pi/18 yaw,
        ±pi/48 roll and pitch."""
        return cls(pixels=5.0, x=0.05, y=0.05, z=0.05, roll=math.pi / 48, pitch=math.pi / 48,
                   yaw=math.pi / 18)

    def pose_bounds(self) -> np.ndarray:
        """``[x, y, z, roll, pitch, yaw]`` half-widths as an array."""
        return np.array([self.x, self.y, self.z, self.roll, self.pitch, self.yaw])

    def to_dict(self) -> dict:
        return {"pixels": self.pixels, "x": self.x, "y": self.y, "z": self.z,
                "roll": self.roll, "pitch": self.pitch, "yaw": self.yaw}


#: The default camera of the quality functions: 640x480 px with a 60 degree horizontal field
#: of view (46.8 degrees vertical). Its footprint at 2.5 m is 2.89 m x 2.17 m: a half-width of
#: 1.44 m, close to the sqrt(2) m footprint radius the paper's Section VII-B found at 2.5 m.
DEFAULT_CAMERA = Camera.from_fov(640, 480, 60.0, axis="horizontal")

#: The uncertainty of Section VII-A (see :meth:`Uncertainty.section_vii`).
SECTION_VII_UNCERTAINTY = Uncertainty.section_vii()


# --------------------------------------------------------------------------------------------
# Vectorised geometry
# --------------------------------------------------------------------------------------------

def rotation_matrix(roll: Any, pitch: Any, yaw: Any) -> np.ndarray:
    """``R_world_body = Rz(yaw) @ Ry(pitch) @ Rx(roll)``, broadcast over the inputs.

    Returns an array of shape ``broadcast(roll, pitch, yaw).shape + (3, 3)``.

    >>> np.round(rotation_matrix(0, 0, np.pi / 2) @ [1, 0, 0], 12).tolist()
    [0.0, 1.0, 0.0]
    """
    r, p, y = np.broadcast_arrays(np.asarray(roll, float), np.asarray(pitch, float),
                                  np.asarray(yaw, float))
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    R = np.empty(r.shape + (3, 3))
    R[..., 0, 0] = cy * cp
    R[..., 0, 1] = cy * sp * sr - sy * cr
    R[..., 0, 2] = cy * sp * cr + sy * sr
    R[..., 1, 0] = sy * cp
    R[..., 1, 1] = sy * sp * sr + cy * cr
    R[..., 1, 2] = sy * sp * cr - cy * sr
    R[..., 2, 0] = -sp
    R[..., 2, 1] = cp * sr
    R[..., 2, 2] = cp * cr
    return R


def camera_rotation(poses: Any) -> np.ndarray:
    """``R_world_camera`` (shape ``(..., 3, 3)``) for poses of shape ``(..., 6)``: the columns
    are the camera axes (image right, image down, optical axis) in the world frame."""
    poses = np.asarray(poses, dtype=float)
    return rotation_matrix(poses[..., 3], poses[..., 4], poses[..., 5]) @ MOUNT_DOWN


def check_poses(poses: Any, field_name: str = "poses", *, ndim: int | None = None) -> np.ndarray:
    """Validate an array of poses ``(..., 6)``: finite, with height ``z > 0``."""
    if isinstance(poses, Pose):
        poses = poses.as_array()
    try:
        a = np.asarray(poses, dtype=float)
    except (TypeError, ValueError):
        raise InvalidArgumentError(field_name, poses, "must be an array of numbers") from None
    if a.ndim == 0 or a.shape[-1] != 6:
        raise InvalidArgumentError(field_name, getattr(poses, "shape", poses),
                                   "must have a last axis of 6 (x, y, z, roll, pitch, yaw)")
    if ndim is not None and a.ndim != ndim:
        raise InvalidArgumentError(field_name, a.shape, f"must have {ndim} dimensions")
    if not np.all(np.isfinite(a)):
        bad = np.argwhere(~np.isfinite(a))[0]
        raise InvalidArgumentError(f"{field_name}[{', '.join(map(str, bad))}]",
                                   float(a[tuple(bad)]), "must be finite")
    if np.any(a[..., 2] <= 0):
        bad = np.argwhere(a[..., 2] <= 0)[0]
        idx = ", ".join(map(str, bad))
        raise InvalidArgumentError(f"{field_name}[{idx}{', ' if idx else ''}2]",
                                   float(a[tuple(bad)][2]), "the camera height z must be > 0")
    return a


def check_points(points: Any, field_name: str = "points") -> np.ndarray:
    """Validate points ``(..., 2)`` (on the ground) or ``(..., 3)``; returns ``(..., 3)``."""
    try:
        a = np.asarray(points, dtype=float)
    except (TypeError, ValueError):
        raise InvalidArgumentError(field_name, points, "must be an array of numbers") from None
    if a.ndim == 0 or a.shape[-1] not in (2, 3):
        raise InvalidArgumentError(field_name, getattr(points, "shape", points),
                                   "must have a last axis of 2 (x, y on the ground) or 3")
    if not np.all(np.isfinite(a)):
        raise InvalidArgumentError(field_name, "non-finite entry", "must be finite")
    if a.shape[-1] == 2:
        a = np.concatenate([a, np.zeros(a.shape[:-1] + (1,))], axis=-1)
    return a


def pixel_rays(camera: Camera, uv: Any) -> np.ndarray:
    """Camera-frame ray directions ``K^-1 [u, v, 1]`` (shape ``(..., 3)``, third entry 1)."""
    uv = np.asarray(uv, dtype=float)
    fx, s, cx = camera.K[0]
    fy, cy = camera.K[1, 1], camera.K[1, 2]
    y = (uv[..., 1] - cy) / fy
    x = (uv[..., 0] - cx - s * y) / fx
    return np.stack([x, y, np.ones_like(x)], axis=-1)


def project(camera: Camera, poses: Any, points: Any) -> tuple[np.ndarray, np.ndarray]:
    """Project world points into the image.

    ``poses`` ``(..., 6)`` and ``points`` ``(..., 3)`` or ``(..., 2)`` (ground points) broadcast
    against each other. Returns ``(uv, in_front)``: continuous pixel coordinates ``(..., 2)``
    and whether the point is strictly in front of the camera. Where ``in_front`` is false
    ``uv`` is ``nan`` (such a point has no image); use
    :func:`mgc.sensing.footprint.in_view` for a plain visibility test.

    >>> uv, ok = project(Camera.from_fov(640, 480, 90), Pose(0, 0, 2).as_array(), [1.0, 0.0])
    >>> uv.round(9).tolist(), bool(ok)
    ([320.0, 80.0], True)
    """
    poses = check_poses(poses)
    pts = check_points(points)
    R = camera_rotation(poses)
    d = pts - poses[..., :3]
    pc = np.einsum("...ji,...j->...i", R, d)  # R^T d, broadcast
    Z = pc[..., 2]
    in_front = Z > 1e-12
    safe = np.where(in_front, Z, 1.0)
    xn, yn = pc[..., 0] / safe, pc[..., 1] / safe
    K = camera.K
    u = K[0, 0] * xn + K[0, 1] * yn + K[0, 2]
    v = K[1, 1] * yn + K[1, 2]
    uv = np.stack([u, v], axis=-1)
    uv[~in_front] = np.nan
    return uv, in_front
