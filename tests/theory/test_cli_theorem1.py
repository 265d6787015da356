"""Tests of ``mgc theorem1`` (mgc/cli/theorem1.py)."""

from __future__ import annotations

import json
import math
import subprocess
import sys

import pytest

from mgc.cli import main
from mgc.cli.theorem1 import parse_angle


def test_human_output_lists_construction_and_steps(capsys):
    assert main(["theorem1", "--alpha", "0.5", "--beta", "1"]) == 0
    out = capsys.readouterr().out
    for text in ("d12 = 3.111269837", "tau = 12.44507935", "step1_separate_t1_t2",
                 "step3_travel", "14.32958728 > 12.44507935", "All 10 essential steps hold",
                 "k = 3 robots"):
        assert text in out


def test_more_robots_add_far_targets_and_their_steps(capsys):
    assert main(["theorem1", "--alpha", "0.5", "--beta", "1", "--robots", "5"]) == 0
    out = capsys.readouterr().out
    for text in ("k = 5 robots", "6 targets", "t6       -8.8", "spacing = 4.4",
                 "far_robots_cannot_reach_t3_t4", "All 13 essential steps hold",
                 "3 unpinned robots"):
        assert text in out


def test_json_has_the_documented_keys(capsys):
    assert main(["theorem1", "--alpha", "0.3", "--beta", "2", "--z-min", "1.5",
                 "--phi", "pi/6", "--robots", "4", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    for key in ("d12", "d23", "tau", "z_min", "phi", "q_star_0", "q_star_tau", "targets", "k",
                "spacing"):
        assert key in out
    assert out["phi"] == pytest.approx(math.pi / 6)
    assert out["z_min"] == 1.5 and out["k"] == 4 and len(out["targets"]) == 5
    assert out["q_star_0"] == pytest.approx(1 / 1.5)
    assert [t["velocity"] for t in out["targets"]] == [0.0, 0.0, 0.0, 1.0, 0.0]
    assert out["targets"][2]["position"] == pytest.approx(out["d12"] + out["d23"])
    assert out["verification"]["ok"] is True


def test_paper_speed_moves_t4_at_v(capsys):
    assert main(["theorem1", "--alpha", "0.5", "--beta", "0.5", "--json"]) == 0
    matched = json.loads(capsys.readouterr().out)
    assert main(["theorem1", "--alpha", "0.5", "--beta", "0.5", "--json", "--paper-speed"]) == 0
    paper = json.loads(capsys.readouterr().out)
    assert matched["target_speed"] == 0.5 and paper["target_speed"] == 1.0


@pytest.mark.slow
def test_plot_pdf_is_a_real_pdf_and_reports_trackers_and_control(tmp_path, capsys):
    path = tmp_path / "th1.pdf"
    assert main(["theorem1", "--alpha", "0.5", "--beta", "1", "--plot", str(path), "--json",
                 "--steps", "20", "--control", "16", "--dp-steps", "32"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert path.read_bytes()[:5] == b"%PDF-"
    assert len(out["trackers"]) == 3
    assert all(t["fails"] and t["min_ratio"] < 0.5 for t in out["trackers"])
    assert out["offline"]["verdict"] == "fails"
    assert out["control_factor"] == 16 and out["control_offline"]["verdict"] == "keeps"
    assert out["control"][-1]["keeps"] is True


@pytest.mark.slow
def test_dpi_sets_the_raster_resolution(tmp_path, capsys):
    small, large = tmp_path / "a.png", tmp_path / "b.png"
    for path, dpi in ((small, "50"), (large, "150")):
        assert main(["theorem1", "--alpha", "0.5", "--beta", "1", "--plot", str(path),
                     "--dpi", dpi, "--steps", "20", "--control", "none", "--dp-steps", "16"]) == 0
    assert "Plot written to" in capsys.readouterr().out
    assert small.read_bytes()[:4] == b"\x89PNG"
    assert large.stat().st_size > 2 * small.stat().st_size


@pytest.mark.slow
def test_simulate_prints_trackers_and_the_control(capsys):
    assert main(["theorem1", "--alpha", "0.5", "--beta", "1", "--simulate", "--steps", "20",
                 "--control", "auto", "--dp-steps", "32"]) == 0
    out = capsys.readouterr().out
    assert "certified failure" in out and "CONTROL, robots at 16 beta v" in out
    assert "keeps alpha (certified)" in out


@pytest.mark.parametrize(
    "argv,field",
    [
        (["--alpha", "0", "--beta", "1"], "alpha"),
        (["--alpha", "1.01", "--beta", "1"], "alpha"),
        (["--alpha", "0.5", "--beta", "0"], "beta"),
        (["--alpha", "0.5", "--beta", "-2"], "beta"),
        (["--alpha", "0.5", "--beta", "1", "--phi", "pi/2"], "phi"),
        (["--alpha", "0.5", "--beta", "1", "--phi", "0"], "phi"),
        (["--alpha", "0.5", "--beta", "1", "--phi", "banana"], "phi"),
        (["--alpha", "0.5", "--beta", "1", "--z-min", "0"], "z_min"),
        (["--alpha", "0.5", "--beta", "1", "--d12", "3"], "d23"),
        (["--alpha", "0.5", "--beta", "1", "--robots", "2"], "--robots"),
        (["--alpha", "0.5", "--beta", "1", "--plot", "t.jpg"], "extension"),
        (["--alpha", "0.5", "--beta", "1", "--plot", "t.png", "--dpi", "0"], "dpi"),
        (["--alpha", "0.5", "--beta", "1", "--dpi", "100"], "--dpi"),
        (["--alpha", "0.5", "--beta", "1", "--simulate", "--control", "fast"], "--control"),
        (["--alpha", "0.5", "--beta", "1", "--spacing", "3"], "--spacing"),
    ],
)
def test_bad_parameters_are_one_line_errors(argv, field, capsys, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["theorem1", *argv]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and field in err and "Traceback" not in err
    assert list(tmp_path.iterdir()) == []  # refused before any work or file


def test_failing_user_supplied_distances_exit_1(capsys):
    assert main(["theorem1", "--alpha", "0.5", "--beta", "1", "--d12", "2.5", "--d23", "100"]) == 1
    assert "FAIL" in capsys.readouterr().out
    assert main(["theorem1", "--alpha", "0.5", "--beta", "1", "--robots", "4", "--d12", "3.2",
                 "--d23", "25", "--spacing", "3.5"]) == 1
    assert "far_robots_distinct" in capsys.readouterr().out


def test_parse_angle():
    assert parse_angle("0.5") == 0.5
    assert parse_angle("pi/4") == pytest.approx(math.pi / 4)
    assert parse_angle("0.25pi") == pytest.approx(math.pi / 4)
    assert parse_angle("0.25*pi") == pytest.approx(math.pi / 4)
    assert parse_angle("pi") == pytest.approx(math.pi)


def test_module_imports_only_the_standard_library():
    code = ("import sys, mgc.cli.theorem1; "
            "bad = [m for m in ('numpy', 'scipy', 'sympy', 'matplotlib', 'mgc.theory') "
            "if m in sys.modules]; print(bad)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"
