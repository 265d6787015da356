"""``mgc sensing-map``."""

from __future__ import annotations

import json

import pytest

from mgc.cli import main


@pytest.mark.slow
def test_writes_png_and_summary(tmp_path, capsys):
    out = tmp_path / "fig1c.png"
    assert main(["sensing-map", "-o", str(out), "--grid", "5"]) == 0
    assert out.read_bytes()[:4] == b"\x89PNG"
    text = capsys.readouterr().out
    assert "640x480" in text and "m^2" in text and str(out) in text


def test_json_without_out_writes_no_png(tmp_path, capsys, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert main(["sensing-map", "--json", "--grid", "4", "--altitude", "3",
                 "--statistic", "nominal"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["figure"] is None and doc["pose"][2] == 3 and doc["statistic"] == "nominal"
    assert doc["camera"]["horizontal_fov_deg"] == pytest.approx(60)
    assert list(tmp_path.iterdir()) == []


def test_default_png_name(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["sensing-map", "--grid", "3", "--fov", "90", "--fov-axis", "diagonal"]) == 0
    assert (tmp_path / "sensing-map.png").exists()


@pytest.mark.parametrize("argv,needle", [
    (["--altitude", "0"], "z"), (["--fov", "180"], "fov_deg"), (["--pixels", "-2"], "pixels"),
    (["--tilt", "95"], "roll"), (["--grid", "1"], "grid"),
])
def test_bad_values_are_one_line_and_exit_2(argv, needle, capsys):
    assert main(["sensing-map", "--json", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert needle in err and "\n" not in err and "Traceback" not in err


@pytest.mark.slow
def test_vector_output_and_dpi(tmp_path, capsys):
    pdf, lo, hi = tmp_path / "m.pdf", tmp_path / "lo.png", tmp_path / "hi.png"
    assert main(["sensing-map", "-o", str(pdf), "--grid", "4"]) == 0
    assert pdf.read_bytes()[:5] == b"%PDF-"
    assert main(["sensing-map", "-o", str(lo), "--grid", "4", "--dpi", "40"]) == 0
    assert main(["sensing-map", "-o", str(hi), "--grid", "4", "--dpi", "160"]) == 0
    assert hi.stat().st_size > 2 * lo.stat().st_size
    capsys.readouterr()


@pytest.mark.parametrize("argv,needle", [
    (["-o", "map.jpg"], "extension"), (["-o", "m.png", "--dpi", "-1"], "dpi"),
    (["--json", "--dpi", "100"], "--dpi"), (["-o", "nodir/m.png"], "folder"),
])
def test_bad_figure_arguments_exit_2_before_work(argv, needle, tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["sensing-map", "--grid", "3", *argv]) == 2
    err = capsys.readouterr().err.strip()
    assert needle in err and "\n" not in err
    assert list(tmp_path.iterdir()) == []


def test_bad_option_syntax_exits_2(capsys):
    with pytest.raises(SystemExit) as exc:
        main(["sensing-map", "--resolution", "640"])
    assert exc.value.code == 2
    assert "WIDTHxHEIGHT" in capsys.readouterr().err
