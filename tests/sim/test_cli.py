"""``mgc simulate``: the fixed contract, the trace and plot files, errors before any work."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from mgc.cli import main

SMALL = ["--robots", "2", "--targets", "6", "--rounds", "3"]


def test_json_contract(capsys):
    assert main(["simulate", *SMALL, "--seed", "5", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["format"] == "mgc-simulation" and doc["version"] == 1
    assert doc["config"]["robots"] == 2 and doc["config"]["seed"] == 5
    assert doc["config"]["footprint_radius"] == pytest.approx(2.0207, abs=1e-4)
    assert len(doc["rounds"]) == 3 and doc["rounds"][2]["start"] == 4.0
    assert doc["summary"]["simulated_seconds"] == 6.0


def test_every_contract_flag_reaches_the_config(capsys):
    args = ["--robots", "3", "--targets", "7", "--rounds", "2", "--round-seconds", "1.5",
            "--max-target-speed", "0.25", "--robot-speed", "0.4", "--altitude", "4",
            "--world", "25", "--planner", "stay", "--seed", "9", "--json"]
    assert main(["simulate", *args]) == 0
    c = json.loads(capsys.readouterr().out)["config"]
    assert (c["robots"], c["targets"], c["rounds"], c["round_seconds"], c["max_target_speed"],
            c["robot_speed"], c["altitude"], c["world"], c["planner"], c["seed"]) == \
        (3, 7, 2, 1.5, 0.25, 0.4, 4.0, 25.0, "stay", 9)


def test_text_output_trace_plot_and_config_file(tmp_path, capsys):
    cfg = tmp_path / "p.toml"
    cfg.write_text('robots = 2\ntargets = 6\nrounds = 2\nestimator = "kalman"\n')
    trace, plot = tmp_path / "t.csv", tmp_path / "trial.svg"
    assert main(["simulate", "--config", str(cfg), "--rounds", "3", "--trace", str(trace),
                 "--plot", str(plot), "--climb-rates=-0.5,0,0.5"]) == 0
    out = capsys.readouterr().out
    assert "2 robots (greedy) tracking 6 targets" in out and "mean tracked" in out
    assert "27 candidates per robot" in out
    lines = trace.read_text().splitlines()
    assert lines[0].startswith("t,kind,id,x,y,z,footprint_radius,in_view,corner0_x,")
    assert len(lines) == 1 + (3 * 20 + 1) * (2 + 6)
    assert plot.read_text().startswith("<?xml") and "<svg" in plot.read_text()[:500]


@pytest.mark.parametrize("args,words", [
    (["--robots", "0"], "robots = 0"),
    (["--max-target-speed", "-1"], "max_target_speed = -1.0"),
    (["--robot-speed", "-0.5"], "robot_speed = -0.5"),
    (["--world", "-5"], "world = -5.0"),
    (["--round-seconds", "0.05"], "at least one sensing step"),
    (["--planner", "magic"], "unknown planner"),
    (["--world", "3"], "smaller than a footprint"),
    (["--plot", "out.txt"], "extension must be one of"),
    (["--plot", "nofolder/out.png"], "does not exist"),
    (["--trace", "t.json"], "must end in .csv"),
    (["--dpi", "0", "--plot", "x.png"], "dpi"),
    (["--climb-rates", "a,b"], "--climb-rates"),
    (["--robots", "two"], "invalid int value"),
    (["--round", "1"], "with --plot"),
    (["--round", "50", "--plot", "x.png"], "must be a round 0 .. 49"),
    (["--footprints", "a,b", "--plot", "x.png"], "times in seconds"),
    (["--footprints", "500", "--plot", "x.png"], "within [0, 100] s"),
    (["--footprints", "5"], "--plot FILE"),
    (["--animate", "x.avi"], "must end in .gif, .mp4, .html"),
    (["--animate", "nofolder/x.gif"], "does not exist"),
    (["--speed", "0", "--animate", "x.gif"], "--speed"),
    (["--speed", "nan", "--animate", "x.html"], "--speed"),
])
def test_nonsense_is_one_line_and_exit_2_before_any_work(tmp_path, monkeypatch, capsys, args, words):
    monkeypatch.chdir(tmp_path)
    argv = ["simulate", *args] + ([] if "--trace" in args else ["--trace", "t.csv"])
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own type errors
        code = exc.code
    assert code == 2
    err = capsys.readouterr().err
    assert words in err and err.count("\n") == 1
    assert list(tmp_path.iterdir()) == []  # nothing written


def test_plot_round_and_animation_from_the_command_line(tmp_path, capsys):
    args = ["simulate", "--robots", "3", "--targets", "10", "--rounds", "3", "--seed", "2"]
    plot, rnd, page = tmp_path / "trial.svg", tmp_path / "round.png", tmp_path / "trial.html"
    assert main([*args, "--plot", str(plot), "--footprints", "0,3", "--animate",
                 str(page), "--speed", "2"]) == 0
    out = capsys.readouterr().out
    assert f"plot written to {plot}" in out and f"animation written to {page}" in out
    assert "<svg" in plot.read_text()[:500] and "window.mgcPlayer" in page.read_text()
    assert main([*args, "--plot", str(rnd), "--round", "1"]) == 0
    assert rnd.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_missing_config_file(capsys):
    assert main(["simulate", "--config", "nope.toml"]) == 2
    assert "nope.toml" in capsys.readouterr().err



def test_the_readme_trial(capsys):
    """The guide (docs/guide.md, Simulation) quotes this trial's mean (8 robots, greedy,
    0.5 m/s, seed 0)."""
    assert main(["simulate", "--robots", "8", "--targets", "50", "--max-target-speed", "0.5",
                 "--planner", "greedy", "--seed", "0", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert round(doc["summary"]["mean_tracked"], 3) == 23.175
    assert "mean tracked 23.175 of 50" in (Path(__file__).resolve().parents[2] / "docs" / "guide.md").read_text()


@pytest.mark.parametrize("command", ["simulate", "sweep"])
def test_issue_20_config_files_are_read_safely(tmp_path, capsys, command):
    """A FIFO hung, /dev/zero exhausted memory, 100,000-deep nesting raised RecursionError."""
    import os

    fifo = tmp_path / "fifo.toml"
    os.mkfifo(fifo)
    zero = tmp_path / "zero.toml"
    zero.symlink_to("/dev/zero")
    deep = tmp_path / "deep.json"
    deep.write_text('{"a":' * 100_000 + "1" + "}" * 100_000)
    for path, words in ((fifo, "FIFO"), (zero, "character device"), (deep, "nested too deeply")):
        argv = ["simulate", "--config", str(path)] if command == "simulate" else ["sweep", str(path)]
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert words in err and err.count("\n") == 1 and str(path) in err


def _temporaries(folder):
    return sorted(p.name for p in folder.iterdir() if p.name.endswith(".tmp"))


@pytest.mark.slow
def test_issue_20_an_interrupted_trace_leaves_the_old_file_and_no_temporary(tmp_path):
    """A killed --trace left its 20 MB temporary behind."""
    import signal
    import subprocess
    import sys
    import time

    trace = tmp_path / "t.csv"
    trace.write_text("the old trace\n")
    cmd = [sys.executable, "-m", "mgc", "simulate", "--rounds", "400", "--targets", "400",
           "--trace", str(trace)]
    for sig in (signal.SIGTERM, signal.SIGINT):
        proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                                stdin=subprocess.DEVNULL)
        deadline = time.monotonic() + 120
        while not _temporaries(tmp_path) and time.monotonic() < deadline:
            time.sleep(0.05)
        assert _temporaries(tmp_path), "the trace never started"
        proc.send_signal(sig)
        proc.wait(timeout=60)
        assert proc.returncode != 0
        assert _temporaries(tmp_path) == [] and trace.read_text() == "the old trace\n"
    from mgc.testing.processes import kill_when

    assert kill_when(cmd, lambda: bool(_temporaries(tmp_path))) == -signal.SIGKILL
    assert _temporaries(tmp_path) and trace.read_text() == "the old trace\n"
    small = ["simulate", "--rounds", "1", "--robots", "2", "--targets", "3", "--trace", str(trace)]
    assert main(small) == 0  # the next write of the trace sweeps the dead run's temporary
    assert _temporaries(tmp_path) == [] and trace.read_text().startswith("t,kind,id")


def test_issue_20_a_trace_onto_a_symlink_writes_through_it(tmp_path, capsys):
    real = tmp_path / "real.csv"
    real.write_text("old\n")
    link = tmp_path / "link.csv"
    link.symlink_to(real)
    assert main(["simulate", "--rounds", "1", "--robots", "2", "--targets", "3", "--trace",
                 str(link)]) == 0
    assert link.is_symlink() and real.read_text().startswith("t,kind,id,x,y,z")
