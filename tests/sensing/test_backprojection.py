"""Pixel / pixel-square backprojection and the uncertainty region (Section III, Fig. 1)."""

from __future__ import annotations

import math

import numpy as np
import pytest
import shapely
from hypothesis import given
from hypothesis import strategies as st

from mgc.errors import InvalidArgumentError
from mgc.sensing import (APPROXIMATION_NOTE, DEFAULT_CAMERA, SECTION_VII_UNCERTAINTY, Camera,
                         Pose, Uncertainty, backproject_pixel, backproject_point, dense_region,
                         max_region_areas, nominal_pixels, pixel_square, project, quantise,
                         target_regions, uncertainty_region, uncertainty_regions)

CAM = DEFAULT_CAMERA
U7 = SECTION_VII_UNCERTAINTY


def _area(v):
    x, y = v[..., 0], v[..., 1]
    return 0.5 * (x * np.roll(y, -1, -1) - np.roll(x, -1, -1) * y).sum(-1)


def _random_truth(rng, n, height, unc, camera=CAM):
    """True poses (level, any yaw), estimates inside the bounds, targets, measured pixels."""
    true = np.zeros((n, 6))
    true[:, 2] = height
    true[:, 3:5] = rng.uniform(-0.1, 0.1, (n, 2))
    true[:, 5] = rng.uniform(-np.pi, np.pi, n)
    est = true + rng.uniform(-1, 1, (n, 6)) * unc.pose_bounds()
    uv = rng.uniform([0, 0], [camera.width_px, camera.height_px], (n, 2))
    target = backproject_point(camera, true, uv)
    m = np.floor(uv + rng.uniform(-1, 1, (n, 2)) * unc.pixels)
    return true, est, target, m


# ---------------------------------------------------------------- single pose


def test_quantise_and_pixel_square():
    assert quantise([[3.7, 2.0], [-0.5, 9.99]]).tolist() == [[3, 2], [-1, 9]]
    sq = pixel_square([10, 20], 5)
    np.testing.assert_allclose(sq, [[5, 26], [16, 26], [16, 15], [5, 15]])
    with pytest.raises(InvalidArgumentError, match="integer"):
        pixel_square([10.5, 20], 5)
    with pytest.raises(InvalidArgumentError, match="delta_px"):
        pixel_square([10, 20], -1)
    with pytest.raises(InvalidArgumentError):
        quantise([np.nan, 1.0])


def test_pixel_backprojection_at_nadir_is_the_scaled_square():
    z = 2.0
    q = backproject_pixel(CAM, Pose(0, 0, z).as_array(), [320, 240])
    assert _area(q) == pytest.approx((z / CAM.fx) ** 2)  # Fig. 1(a): a pixel's pyramid
    q5 = backproject_pixel(CAM, Pose(0, 0, z).as_array(), [320, 240], 5)
    assert _area(q5) == pytest.approx((11 * z / CAM.fx) ** 2)


@given(st.floats(0.3, 20), st.floats(-0.4, 0.4), st.floats(-0.4, 0.4), st.floats(-3.1, 3.1),
       st.integers(0, 639), st.integers(0, 479), st.floats(0, 10))
def test_pixel_square_backprojection_contains_its_points(z, roll, pitch, yaw, i, j, d):
    p = np.array([0.5, 0.5, z, roll, pitch, yaw])
    q = backproject_pixel(CAM, p, [i, j], d)
    assert _area(q) > 0  # counter-clockwise, non-degenerate
    poly = shapely.Polygon(q)
    rng = np.random.default_rng(i * 1000 + j)
    uv = rng.uniform([i - d, j - d], [i + 1 + d, j + 1 + d], (50, 2))
    g = backproject_point(CAM, p, uv)
    assert np.all(shapely.distance(poly, shapely.points(g)) < 1e-9 * (1 + z))


def test_ray_above_horizon_is_an_error():
    p = Pose(0, 0, 1, pitch=math.radians(80)).as_array()  # looking far back
    assert np.isfinite(backproject_point(CAM, p, [320, 0])).all()  # image top: below
    with pytest.raises(InvalidArgumentError, match="horizon"):
        backproject_point(CAM, p, [320, 479])  # image bottom: above the horizon
    with pytest.raises(InvalidArgumentError, match="horizon"):
        backproject_pixel(CAM, p, [320, 470], 5)


# ---------------------------------------------------------------- regions


def test_region_without_pose_error_is_the_pixel_square_quad():
    p = Pose(0.3, -0.2, 1.5, 0.05, -0.03, 0.7).as_array()
    u = Uncertainty(pixels=5)
    r = uncertainty_regions(CAM, p, [100, 50], u)
    q = backproject_pixel(CAM, p, [100, 50], 5)
    assert r.areas[0] == pytest.approx(_area(q))
    assert r.counts[0] == 4


def test_union_is_far_larger_than_a_single_pose():
    """The scratch-derivation claim of the issue: one pose's backprojection of the ±5 px square
    is about a thousand times smaller than the paper's 0.46 m^2; the union is 0.1-0.6 m^2."""
    grid = np.array([[u, v] for u in range(0, 640, 40) for v in range(0, 480, 40)])
    for height in (1.0, 1.5):
        p = Pose(0, 0, height).as_array()
        single = _area(backproject_pixel(CAM, p, grid, 5))
        union = uncertainty_regions(CAM, p, grid, U7).areas
        assert 0.46 / single.max() > 300
        assert 0.1 < union.mean() < 0.6
        assert np.all(union > 100 * single)


def test_regions_grow_with_the_bounds():
    p = Pose(0, 0, 3.0).as_array()
    small = uncertainty_region(CAM, p, [200, 100], Uncertainty(pixels=2, x=0.01, yaw=0.05))
    big = uncertainty_region(CAM, p, [200, 100], U7)
    assert big.buffer(1e-9).contains(small)
    assert big.area > small.area


def test_region_contains_every_single_pose_backprojection_of_the_box_corners():
    p = np.array([0.0, 0.0, 2.0, 0.0, 0.0, 0.3])
    region = uncertainty_region(CAM, p, [50, 400], U7).buffer(1e-9)
    for s in np.array(np.meshgrid(*[[-1, 1]] * 6)).reshape(6, -1).T:
        q = backproject_pixel(CAM, p + s * U7.pose_bounds(), [50, 400], U7.pixels)
        assert region.contains(shapely.Polygon(q))


@pytest.mark.parametrize("height", [1.0, 1.5, 5.0])
def test_monte_carlo_containment(height):
    """Thousands of random true poses and noises inside the bounds: the true target lies in
    the region computed around the estimate, within the documented approximation."""
    rng = np.random.default_rng(int(height * 10))
    true, est, target, m = _random_truth(rng, 3000, height, U7)
    regions = uncertainty_regions(CAM, est, m, U7)
    out = regions.distance_outside(target)
    assert out.max() <= 0.005 * height / 5.0 + 1e-9  # documented: <= 5 mm at 5 m
    assert (out == 0).mean() >= 0.999
    err = np.linalg.norm(regions.centroids - target, axis=1)
    assert err.max() < np.sqrt(regions.areas.max()) * 2


def test_containment_fails_without_the_pose_uncertainty():
    """The test above can fail: regions that ignore the pose error miss most targets."""
    rng = np.random.default_rng(1)
    true, est, target, m = _random_truth(rng, 500, 1.5, U7)
    regions = uncertainty_regions(CAM, est, m, Uncertainty(pixels=5))
    assert (regions.distance_outside(target) > 0).mean() > 0.5


@pytest.mark.parametrize("pixel", [(0, 0), (639, 479), (320, 240), (100, 300)])
def test_approximation_error_against_dense_sampling(pixel):
    p = np.array([0.0, 0.0, 1.5, 0.0, 0.0, 0.0])
    ref = dense_region(CAM, p, pixel, U7, n_roll=5, n_pitch=5, n_yaw=61)
    hull = uncertainty_region(CAM, p, pixel, U7)
    assert hull.area / ref.area - 1 < 0.03  # documented: <= 5.5% over (1.6% at 1.5 m)
    assert ref.difference(hull).area / ref.area < 0.003  # documented: <= 0.2% missed
    assert "yaw_samples=5" in APPROXIMATION_NOTE


def test_more_yaw_samples_miss_less():
    p = np.array([0.0, 0.0, 5.0, 0.0, 0.0, 0.0])
    ref = dense_region(CAM, p, (0, 0), U7, n_roll=3, n_pitch=3, n_yaw=61)
    missed = [ref.difference(uncertainty_region(CAM, p, (0, 0), U7, yaw_samples=n)).area
              for n in (2, 5)]
    assert missed[1] < missed[0] / 3


def test_region_area_and_centroid_match_shapely():
    p = np.array([1.0, 2.0, 2.0, 0.02, -0.01, 1.0])
    r = uncertainty_regions(CAM, p, [[10, 20], [300, 300]], U7)
    for i in range(2):
        poly = r.polygon(i)
        assert poly.is_valid and poly.area == pytest.approx(r.areas[i])
        np.testing.assert_allclose(r.centroids[i], [poly.centroid.x, poly.centroid.y])
        assert r.contains(r.centroids[i:i + 1].repeat(2, 0))[i]
    assert len(r) == 2


def test_broadcasting_and_shapes():
    poses = np.zeros((3, 1, 6)) + [0, 0, 2, 0, 0, 0]
    pixels = np.array([[0, 0], [100, 100]])
    r = uncertainty_regions(CAM, poses, pixels, U7)
    assert r.areas.shape == (6,) and r.centroids.shape == (6, 2)
    with pytest.raises(InvalidArgumentError, match="broadcast"):
        uncertainty_regions(CAM, np.zeros((3, 6)) + [0, 0, 2, 0, 0, 0], np.zeros((2, 2)), U7)


def test_unbounded_region():
    p = np.array([0.0, 0.0, 2.0, 0.0, math.radians(65), 0.0])  # tilted towards the horizon
    px = [320, 479]  # the image bottom looks back, 1.6 degrees below the horizon
    assert np.isfinite(backproject_pixel(CAM, p, px, 5)).all()  # the estimate alone is fine
    with pytest.raises(InvalidArgumentError, match="unbounded"):
        uncertainty_regions(CAM, p, px, U7)
    r = uncertainty_regions(CAM, p, px, U7, on_unbounded="inf")
    assert not r.bounded[0] and r.areas[0] == np.inf
    assert np.isfinite(r.centroids).all()
    with pytest.raises(InvalidArgumentError, match="unbounded"):
        r.polygon(0)


def test_region_argument_errors():
    p = np.array([0.0, 0.0, 2.0, 0.0, 0.0, 0.0])
    with pytest.raises(InvalidArgumentError, match="uncertainty.z"):
        uncertainty_regions(CAM, [0, 0, 0.04, 0, 0, 0], [0, 0], U7)
    with pytest.raises(InvalidArgumentError, match="yaw_samples"):
        uncertainty_regions(CAM, p, [0, 0], U7, yaw_samples=1)
    with pytest.raises(InvalidArgumentError, match="uncertainty"):
        uncertainty_regions(CAM, p, [0, 0], 5)
    with pytest.raises(InvalidArgumentError, match="on_unbounded"):
        uncertainty_regions(CAM, p, [0, 0], U7, on_unbounded="nan")
    with pytest.raises(InvalidArgumentError, match="pixels"):
        uncertainty_regions(CAM, p, [np.nan, 0], U7)
    with pytest.raises(InvalidArgumentError, match="z must be > 0"):
        uncertainty_regions(CAM, [0, 0, -1, 0, 0, 0], [0, 0], U7)


# ---------------------------------------------------------------- nominal and maximum


def test_target_regions_use_the_nominal_pixel():
    p = np.array([0.0, 0.0, 2.0, 0.0, 0.0, 0.4])
    t = np.array([[0.3, -0.2], [-0.5, 0.4]])
    px, ok = nominal_pixels(CAM, p, t)
    assert ok.all()
    uv, _ = project(CAM, p, t)
    np.testing.assert_array_equal(px, np.floor(uv))
    r = target_regions(CAM, p, t, U7)
    np.testing.assert_allclose(r.areas, uncertainty_regions(CAM, p, px, U7).areas)
    assert r.contains(t).all()
    with pytest.raises(InvalidArgumentError, match="not in view"):
        target_regions(CAM, p, [[50.0, 0.0]], U7)


def test_max_region_area_bounds_every_possible_measurement():
    """Fig. 1(c)'s statistic: no measurement the bounds allow gives a larger region."""
    rng = np.random.default_rng(3)
    p = np.array([0.0, 0.0, 5.0, 0.0, 0.0, 0.0])
    targets = np.array([[0.0, 0.0], [1.5, 1.0], [-2.0, -2.5], [2.1, 2.8]])
    best, px = max_region_areas(CAM, p, targets, U7)
    nominal = target_regions(CAM, p, targets, U7).areas
    assert np.all(best >= nominal)
    for k, t in enumerate(targets):
        true = p + rng.uniform(-1, 1, (400, 6)) * U7.pose_bounds()
        uv, _ = project(CAM, true, t)
        m = np.floor(uv + rng.uniform(-1, 1, (400, 2)) * U7.pixels)
        ok = (m >= 0).all(1) & (m[:, 0] < 640) & (m[:, 1] < 480)
        areas = uncertainty_regions(CAM, p, m[ok], U7).areas
        assert areas.max() <= best[k] * (1 + 1e-3)
        assert 0 <= px[k, 0] < 640 and 0 <= px[k, 1] < 480


def test_max_region_area_requires_a_visible_target():
    with pytest.raises(InvalidArgumentError, match="not in view"):
        max_region_areas(CAM, [0, 0, 1, 0, 0, 0], [[10.0, 10.0]], U7)


def test_dense_region_argument_errors():
    p = np.array([0.0, 0.0, 2.0, 0.0, 0.0, 0.0])
    with pytest.raises(InvalidArgumentError, match="n_yaw"):
        dense_region(CAM, p, [0, 0], U7, n_yaw=0)
    with pytest.raises(InvalidArgumentError, match="single pose"):
        dense_region(CAM, np.stack([p, p]), [0, 0], U7)


def test_other_cameras():
    cam = Camera(800, 600, [[700.0, 0.0, 410.0], [0.0, 690.0, 290.0], [0.0, 0.0, 1.0]])
    rng = np.random.default_rng(9)
    true, est, target, m = _random_truth(rng, 500, 2.0, U7, camera=cam)
    regions = uncertainty_regions(cam, est, m, U7)
    assert (regions.distance_outside(target) <= 1e-3).all()
