"""The sensing analysis and benchmark scripts run (reduced sizes), so they cannot rot."""

from __future__ import annotations

import importlib.util
import json
import math
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]


def _load(relpath: str):
    path = ROOT / relpath
    spec = importlib.util.spec_from_file_location(path.stem, path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_validation_sensitivity_grid_reduced():
    v = _load("analysis/sensing_validation.py")
    res = v.validate(fovs=(60.0, 90.0), axes=("horizontal",), samples=300, max_samples=20)
    rows = res["rows"]
    assert len(rows) == 4 and len(res["pooled"]) == 2
    by = {(r["fov_deg"], r["height_m"]): r for r in rows}
    # Wider field of view and higher flight: larger regions, larger centroid errors.
    assert by[(90.0, 1.5)]["mean_area_m2"] > by[(60.0, 1.5)]["mean_area_m2"]
    assert by[(60.0, 1.5)]["mean_area_m2"] > by[(60.0, 1.0)]["mean_area_m2"]
    for r in rows:
        assert r["contained_fraction"] == 1.0
        assert 0.05 < r["mean_area_m2"] < 1.0  # the paper's 0.46 m^2 is in range
        assert r["union_over_single_pose"] > 100  # the union, not a single pose
        assert r["mean_fig1c_max_area_m2"] >= r["mean_area_m2"] * 0.9
        assert 0.02 < r["mean_centroid_error_m"] < 0.28


def test_validation_table_reduced(tmp_path):
    v = _load("analysis/sensing_validation.py")
    res = v.run(samples=120, fit_samples=60, centroid_samples=40, grid=False, sweep=(59, 100))
    md = v.markdown(res, 1.0)
    for needle in ("states no field of view", "29.50 deg", "a fit, not a match",
                   "scale for 0.28 m", "| horizontal | 59.0 x 46.0 | pooled |", "Reading."):
        assert needle in md
    assert "## 4." not in md  # no grid asked for
    from mgc.sensing.validation import plot_section_vii_a

    assert plot_section_vii_a(res, tmp_path / "v.pdf").read_bytes()[:4] == b"%PDF"


def test_fig1c_script_reduced(tmp_path):
    f = _load("analysis/sensing_fig1c.py")
    smap, written = f.fig1c(grid=4, out=tmp_path / "fig1c")
    assert [p.suffix for p in written] == [".png", ".svg"]
    assert smap.summary()["points_in_view"] > 0


def test_approximation_reduced():
    a = _load("analysis/sensing_approximation.py")
    res = a.measure(scenarios=("vii-a-1.5m",), yaw_samples=(2, 5), per_axis=2,
                    dense=(3, 3, 41), coarse_dense=(2, 2, 21), mc_samples=300)
    r2, r5 = res["rows"]
    assert r5["missed_max"] < r2["missed_max"]
    assert r5["missed_max"] < 0.005 and r5["excess_max"] < 0.05
    assert r5["mc_outside_fraction"] == 0.0
    assert "| vii-a-1.5m | 5 |" in a._markdown(res, 1.0)


def test_tradeoff_reduced(tmp_path):
    t = _load("analysis/sensing_tradeoff.py")
    res = t.altitude_tradeoff((1.0, 3.0, 6.0), n_targets=300)
    cov = res["covered"]
    mean = res["inverse-area"]["mean_over_covered"]
    assert cov[0] < cov[1] < cov[2] and mean[0] > mean[1] > mean[2]
    climb = t.climb_candidates(n_targets=200)
    assert len(climb["labels"]) == 27 and set(climb["end_altitude_m"]) == {1.0, 3.0, 5.0}
    assert t.plot(res, tmp_path / "t.png").read_bytes()[:4] == b"\x89PNG"
    assert t.plot(res, tmp_path / "t.svg").read_bytes()[:5] == b"<?xml"
    assert "| 3 |" in t._markdown(res, climb, 1.0)


def test_benchmark_reduced():
    b = _load("benchmarks/bench_sensing.py")
    r = b.run(200, repeats=1, max_subsample=5)
    assert r["pairs"] == 200 and set(r["microseconds_per_pair"]) == set(r["seconds"])
    assert all(math.isfinite(v) and v >= 0 for v in r["seconds"].values())
    json.dumps(r)
    assert "per pair" in b._markdown(r)


def test_benchmark_pairs_are_in_view():
    b = _load("benchmarks/bench_sensing.py")
    from mgc.sensing import DEFAULT_CAMERA, in_view
    poses, targets = b.make_pairs(500)
    assert in_view(DEFAULT_CAMERA, poses, targets).all()
    assert np.all((poses[:, 2] >= 1) & (poses[:, 2] <= 10))
