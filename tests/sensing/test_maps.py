"""The Fig. 1(c) map."""

from __future__ import annotations

import json

import numpy as np
import pytest

from mgc.errors import InvalidArgumentError
from mgc.sensing import (Camera, Pose, Uncertainty, plot_uncertainty_map, uncertainty_map)

from ..report import _figures


def test_map_grows_away_from_the_nadir_and_max_bounds_nominal():
    m = uncertainty_map(grid=9)
    n = uncertainty_map(grid=9, statistic="nominal")
    assert m.area.shape == (9, 9) and m.in_view.sum() > 40
    centre = m.area[4, 4]
    assert m.in_view[4, 4] and centre == m.area[m.in_view].min()
    assert np.all(m.area[m.in_view] >= n.area[n.in_view] - 1e-12)
    assert np.all(m.area[~m.in_view] == 0)
    # 5 m, Section VII-A bounds: of the order of a square metre or more.
    assert 0.5 < centre < m.area.max() < 10


@pytest.mark.slow
def test_map_to_dict_is_json_and_plot_writes_a_png(tmp_path):
    # A tilted camera: its footprint is a trapezoid, so some cells of its bounding box are
    # out of view (null in the JSON).
    m = uncertainty_map(Camera.from_fov(320, 240, 70), Pose(0, 0, 3, roll=0.3),
                        Uncertainty(pixels=5, yaw=0.1), grid=6)
    doc = json.loads(json.dumps(m.to_dict()))
    assert doc["pose"] == [0, 0, 3, 0.3, 0, 0] and len(doc["area_m2"]) == 6
    assert doc["summary"]["points_in_view"] == int(m.in_view.sum())
    flat = [v for row in doc["area_m2"] for v in row]
    assert None in flat and all(v is None or v > 0 for v in flat)
    out = plot_uncertainty_map(m, tmp_path / "map.png")
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert plot_uncertainty_map(m, tmp_path / "map.pdf").read_bytes()[:5] == b"%PDF-"
    assert plot_uncertainty_map(m, tmp_path / "map.svg").read_bytes()[:5] == b"<?xml"
    small = plot_uncertainty_map(m, tmp_path / "small.png", dpi=40).stat().st_size
    assert small < out.stat().st_size


def test_plot_refuses_a_bad_extension(tmp_path):
    m = uncertainty_map(grid=3)
    with pytest.raises(InvalidArgumentError, match="extension"):
        plot_uncertainty_map(m, tmp_path / "map.jpg")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("kwargs,field", [({"grid": 1}, "grid"), ({"statistic": "mean"},
                                                                  "statistic"),
                                          ({"pose": (0, 0, 5)}, "pose")])
def test_bad_map_arguments(kwargs, field):
    with pytest.raises(InvalidArgumentError, match=field):
        uncertainty_map(**kwargs)


@pytest.mark.parametrize("grid", [8, 9, 21])
def test_a_symmetric_setup_gives_a_symmetric_map(grid):
    """A level camera over the origin: the in-view mask is symmetric under both mirror images
    (issue 25: the old map was grey on the left column and bottom row only), and so are the
    areas, up to the yaw sampling's rounding."""
    m = uncertainty_map(grid=grid)
    assert np.array_equal(m.in_view, m.in_view[::-1, :])
    assert np.array_equal(m.in_view, m.in_view[:, ::-1])
    assert m.in_view[0].any() and m.in_view[:, 0].any()  # the edge cells are drawn too
    np.testing.assert_allclose(m.area, m.area[::-1, ::-1], rtol=1e-6, atol=0)


def test_the_fig1c_texts_lie_inside_the_figure(tmp_path, monkeypatch):
    """Issue 25: the Fig. 1(c) caption came out cut at the left (matplotlib's wrap=True and
    the saved figure's tight box disagreed); its title ran past both edges."""
    figs = _figures.capture(monkeypatch)
    plot_uncertainty_map(uncertainty_map(grid=5), tmp_path / "map.png")
    (fig,) = figs
    assert _figures.texts_outside(fig) == []
    caption = fig.texts[-1].get_text()
    assert "Fig. 1(c)" in caption.replace("\n", " ") and caption.count("\n") >= 1
