"""Footprint of the whole image and the in-view test."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from mgc.errors import InvalidArgumentError
from mgc.sensing import (Camera, Pose, footprint, footprint_vertices, in_view, project,
                         sees_ground)

CAM = Camera.from_fov(640, 480, 60.0)


def _area(v):
    x, y = v[..., 0], v[..., 1]
    return 0.5 * (x * np.roll(y, -1, -1) - np.roll(x, -1, -1) * y).sum(-1)


@given(st.floats(0.1, 100.0))
def test_level_footprint_is_the_fov_rectangle(z):
    v = footprint_vertices(CAM, Pose(3, 4, z).as_array())
    half_y = z * math.tan(math.radians(CAM.horizontal_fov_deg / 2))  # across the image width
    half_x = z * math.tan(math.radians(CAM.vertical_fov_deg / 2))
    np.testing.assert_allclose(v.min(0), [3 - half_x, 4 - half_y], rtol=1e-9)
    np.testing.assert_allclose(v.max(0), [3 + half_x, 4 + half_y], rtol=1e-9)
    assert _area(v) == pytest.approx(4 * half_x * half_y)  # positive: counter-clockwise


@given(st.floats(0.5, 20), st.floats(-0.5, 0.5), st.floats(-0.5, 0.5), st.floats(-3.1, 3.1))
def test_footprint_is_convex_ccw_and_agrees_with_in_view(z, roll, pitch, yaw):
    p = np.array([0.0, 0.0, z, roll, pitch, yaw])
    poly = footprint(CAM, p)
    assert poly.is_valid and _area(footprint_vertices(CAM, p)) > 0
    assert poly.convex_hull.area == pytest.approx(poly.area)
    rng = np.random.default_rng(0)
    lo, hi = np.array(poly.bounds[:2]), np.array(poly.bounds[2:])
    pts = rng.uniform(lo - 1, hi + 1, (300, 2))
    seen = in_view(CAM, p, pts)
    inside = shapely.contains_xy(poly, pts[:, 0], pts[:, 1])
    # Disagreement only within a hair of the boundary.
    d = shapely.distance(poly.exterior, shapely.points(pts))
    assert np.all((seen == inside) | (d < 1e-9 * (1 + z)))


def test_in_view_edges_follow_the_pixel_convention():
    p = Pose(0, 0, 1).as_array()
    uv, _ = project(CAM, p, np.zeros(2))
    assert in_view(CAM, p, [0.0, 0.0])
    v = footprint_vertices(CAM, p)
    # The corner (0, 0) of the image is in view, the corner (W, H) is not ([0, W) x [0, H)).
    assert in_view(CAM, p, v[3] * (1 - 1e-9))
    assert not in_view(CAM, p, v[1] * (1 + 1e-9))


def test_in_view_broadcasts():
    poses = np.zeros((4, 1, 6))
    poses[..., 2] = 2.0
    poses[:, 0, 0] = [0, 10, 20, 30]
    pts = np.array([[0.0, 0.0], [10.0, 0.0], [100.0, 0.0]])
    seen = in_view(CAM, poses, pts)
    assert seen.shape == (4, 3)
    assert seen.tolist() == [[True, False, False], [False, True, False], [False, False, False],
                             [False, False, False]]


def test_point_behind_or_far_is_not_in_view():
    p = Pose(0, 0, 1, roll=1.2).as_array()  # tilted: part of the image above the horizon
    assert not in_view(CAM, p, [0.0, -100.0])


def test_camera_above_the_horizon_is_an_error():
    up = Pose(0, 0, 2, roll=math.pi).as_array()  # upside down: sees only sky
    assert not sees_ground(CAM, up)
    with pytest.raises(InvalidArgumentError, match="sees no ground"):
        footprint_vertices(CAM, up)
    sideways = Pose(0, 0, 2, roll=math.radians(80)).as_array()  # part of the image is sky
    assert sees_ground(CAM, sideways)
    with pytest.raises(InvalidArgumentError, match="unbounded"):
        footprint(CAM, sideways)
    horizon = Pose(0, 0, 2, pitch=math.pi / 2).as_array()  # optical axis on the horizon
    with pytest.raises(InvalidArgumentError, match="horizon"):
        footprint_vertices(CAM, horizon)


def test_batch_error_names_the_pose():
    poses = np.array([[0, 0, 1, 0, 0, 0], [0, 0, 1, math.pi, 0, 0]], float)
    with pytest.raises(InvalidArgumentError, match=r"poses\[1\]"):
        footprint_vertices(CAM, poses)


@pytest.mark.parametrize("z", [0.0, -2.0, float("nan")])
def test_bad_heights(z):
    with pytest.raises(InvalidArgumentError):
        footprint_vertices(CAM, [0, 0, z, 0, 0, 0])
    with pytest.raises(InvalidArgumentError):
        in_view(CAM, [0, 0, z, 0, 0, 0], [0, 0])


def test_footprint_needs_one_pose():
    with pytest.raises(InvalidArgumentError, match="single pose"):
        footprint(CAM, np.zeros((2, 6)) + [0, 0, 1, 0, 0, 0])
