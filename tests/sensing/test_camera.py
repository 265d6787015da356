"""Camera, Pose, Uncertainty: validation and the documented frame conventions."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from mgc.errors import InvalidArgumentError
from mgc.sensing import (DEFAULT_CAMERA, MOUNT_DOWN, SECTION_VII_UNCERTAINTY, Camera, Pose,
                         Uncertainty, backproject_point, camera_rotation, pixel_rays, project,
                         rotation_matrix)

CAM = Camera.from_fov(640, 480, 90.0)  # f = 320 px


def _Rx(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def _Ry(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


def _Rz(a):
    c, s = math.cos(a), math.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


# ---------------------------------------------------------------- intrinsics


@pytest.mark.parametrize("axis,length", [("horizontal", 640), ("vertical", 480),
                                         ("diagonal", 800)])
def test_focal_length_from_fov(axis, length):
    cam = Camera.from_fov(640, 480, 60.0, axis=axis)
    assert cam.fx == pytest.approx((length / 2) / math.tan(math.radians(30)))
    assert cam.fy == cam.fx and (cam.cx, cam.cy) == (320.0, 240.0)


@given(st.floats(1.0, 179.0), st.sampled_from(["horizontal", "vertical", "diagonal"]))
def test_fov_round_trip(fov, axis):
    cam = Camera.from_fov(640, 480, fov, axis=axis)
    got = {"horizontal": cam.horizontal_fov_deg, "vertical": cam.vertical_fov_deg,
           "diagonal": cam.diagonal_fov_deg}[axis]
    assert got == pytest.approx(fov, rel=1e-9)


def test_default_camera_is_documented():
    assert (DEFAULT_CAMERA.width_px, DEFAULT_CAMERA.height_px) == (640, 480)
    assert DEFAULT_CAMERA.horizontal_fov_deg == pytest.approx(60.0)
    # Half-width of the footprint at 2.5 m is close to the paper's sqrt(2) m (Section VII-B).
    assert 2.5 * math.tan(math.radians(30)) == pytest.approx(math.sqrt(2), abs=0.03)


@pytest.mark.parametrize("fov", [0.0, 180.0, -10.0, 200.0, float("nan"), float("inf"), "x"])
def test_bad_fov_is_a_clear_error(fov):
    with pytest.raises(InvalidArgumentError, match="fov_deg"):
        Camera.from_fov(640, 480, fov)


def test_bad_camera_arguments():
    with pytest.raises(InvalidArgumentError, match="axis"):
        Camera.from_fov(640, 480, 60, axis="sideways")
    for w in (0, -3, 2.5, True, "640"):
        with pytest.raises(InvalidArgumentError, match="width_px"):
            Camera(w, 480, np.eye(3))
    with pytest.raises(InvalidArgumentError, match="K"):
        Camera(640, 480, np.eye(2))
    with pytest.raises(InvalidArgumentError, match="K"):
        Camera(640, 480, [[0, 0, 1], [0, 1, 1], [0, 0, 1]])
    with pytest.raises(InvalidArgumentError, match="K"):
        Camera(640, 480, [[1, 0, 1], [0, 1, 1], [0, 0, 2]])
    with pytest.raises(InvalidArgumentError, match="K"):
        Camera(640, 480, [[np.nan, 0, 1], [0, 1, 1], [0, 0, 1]])


def test_explicit_K_and_read_only():
    K = np.array([[500.0, 0.0, 300.0], [0.0, 400.0, 200.0], [0.0, 0.0, 1.0]])
    cam = Camera(600, 400, K)
    K[0, 0] = 1.0  # the camera keeps its own copy
    assert cam.fx == 500.0 and cam.fy == 400.0
    with pytest.raises(ValueError):
        cam.K[0, 0] = 2.0
    assert cam == Camera(600, 400, cam.K) and hash(cam) == hash(Camera(600, 400, cam.K))
    assert "600x400" in repr(cam)


# ---------------------------------------------------------------- pose and bounds


@pytest.mark.parametrize("z", [0.0, -1.0])
def test_height_must_be_positive(z):
    with pytest.raises(InvalidArgumentError, match="z"):
        Pose(0, 0, z)


def test_pose_rejects_nan_and_round_trips():
    with pytest.raises(InvalidArgumentError, match="yaw"):
        Pose(0, 0, 1, 0, 0, float("nan"))
    p = Pose(1, 2, 3, 0.1, 0.2, 0.3)
    assert Pose.from_array(p.as_array()) == p
    with pytest.raises(InvalidArgumentError):
        Pose.from_array([1, 2, 3])


@pytest.mark.parametrize("field", ["pixels", "x", "y", "z", "roll", "pitch", "yaw"])
def test_negative_bounds_are_errors(field):
    with pytest.raises(InvalidArgumentError, match=field):
        Uncertainty(**{field: -0.01})
    with pytest.raises(InvalidArgumentError, match=field):
        Uncertainty(**{field: float("nan")})


def test_angle_bound_limits_and_section_vii():
    with pytest.raises(InvalidArgumentError, match="roll"):
        Uncertainty(roll=math.pi / 2)
    with pytest.raises(InvalidArgumentError, match="yaw"):
        Uncertainty(yaw=4.0)
    u = SECTION_VII_UNCERTAINTY
    assert (u.pixels, u.x, u.y, u.z) == (5.0, 0.05, 0.05, 0.05)
    assert (u.roll, u.pitch, u.yaw) == (math.pi / 48, math.pi / 48, math.pi / 18)


# ---------------------------------------------------------------- conventions


@given(st.floats(-3.2, 3.2), st.floats(-1.5, 1.5), st.floats(-3.2, 3.2))
def test_rotation_is_yaw_pitch_roll(roll, pitch, yaw):
    R = rotation_matrix(roll, pitch, yaw)
    np.testing.assert_allclose(R, _Rz(yaw) @ _Ry(pitch) @ _Rx(roll), atol=1e-12)
    np.testing.assert_allclose(R @ R.T, np.eye(3), atol=1e-12)
    assert np.linalg.det(R) == pytest.approx(1.0)


def test_mount_looks_down_and_is_a_rotation():
    np.testing.assert_allclose(MOUNT_DOWN @ [0, 0, 1], [0, 0, -1])  # optical axis = -z_body
    np.testing.assert_allclose(MOUNT_DOWN @ [1, 0, 0], [0, -1, 0])  # image right = -y_body
    np.testing.assert_allclose(MOUNT_DOWN @ [0, 1, 0], [-1, 0, 0])  # image down = -x_body
    assert np.linalg.det(MOUNT_DOWN) == pytest.approx(1.0)


def test_level_camera_sees_forward_at_top_and_right_on_the_right():
    p = Pose(0, 0, 2).as_array()
    uv, _ = project(CAM, p, [[0, 0], [1, 0], [0, -1]])
    np.testing.assert_allclose(uv[0], [CAM.cx, CAM.cy])  # nadir at the principal point
    assert uv[1, 1] < CAM.cy and uv[1, 0] == pytest.approx(CAM.cx)  # +x forward: image top
    assert uv[2, 0] > CAM.cx and uv[2, 1] == pytest.approx(CAM.cy)  # -y (right): image right


def test_yaw_turns_the_view_anticlockwise():
    p = Pose(0, 0, 2, yaw=math.pi / 2).as_array()
    uv, _ = project(CAM, p, [0.0, 1.0])  # +y is now forward
    assert uv[1] < CAM.cy and uv[0] == pytest.approx(CAM.cx)


def test_positive_roll_looks_left_and_positive_pitch_looks_back():
    centre = np.array([CAM.cx, CAM.cy])
    g = backproject_point(CAM, Pose(0, 0, 2, roll=0.2).as_array(), centre)
    assert g[1] > 0 and g[0] == pytest.approx(0, abs=1e-12)
    assert g[1] == pytest.approx(2 * math.tan(0.2))
    g = backproject_point(CAM, Pose(0, 0, 2, pitch=0.2).as_array(), centre)
    assert g[0] < 0 and g[1] == pytest.approx(0, abs=1e-12)


def test_points_behind_the_camera_have_no_pixel():
    uv, front = project(CAM, Pose(0, 0, 2).as_array(), [[0, 0, 3.0], [0, 0, 0.0]])
    assert front.tolist() == [False, True]
    assert np.isnan(uv[0]).all() and np.isfinite(uv[1]).all()


@given(st.floats(0.2, 30), st.floats(-0.5, 0.5), st.floats(-0.5, 0.5), st.floats(-3.1, 3.1),
       st.floats(0, 639.99), st.floats(0, 479.99))
def test_backproject_then_project_is_identity(z, roll, pitch, yaw, u, v):
    p = np.array([1.0, -2.0, z, roll, pitch, yaw])
    g = backproject_point(CAM, p, [u, v])
    uv, front = project(CAM, p, g)
    assert front
    np.testing.assert_allclose(uv, [u, v], atol=1e-6)


def test_pixel_rays_and_camera_rotation_shapes():
    rays = pixel_rays(CAM, np.zeros((5, 4, 2)))
    assert rays.shape == (5, 4, 3) and np.all(rays[..., 2] == 1)
    assert camera_rotation(np.zeros((7, 6)) + [0, 0, 1, 0, 0, 0]).shape == (7, 3, 3)


def test_project_validates_input():
    with pytest.raises(InvalidArgumentError, match="poses"):
        project(CAM, [0, 0, 1, 0, 0], [0, 0])
    with pytest.raises(InvalidArgumentError, match="poses"):
        project(CAM, [0, 0, np.nan, 0, 0, 0], [0, 0])
    with pytest.raises(InvalidArgumentError, match="z must be > 0"):
        project(CAM, [0, 0, 0, 0, 0, 0], [0, 0])
    with pytest.raises(InvalidArgumentError, match="points"):
        project(CAM, [0, 0, 1, 0, 0, 0], [0, 0, 0, 0])
