"""``mgc import positions|matrix``: files written, options shared with the generator, errors."""

from __future__ import annotations

import json
import os

import numpy as np
import pytest

import mgc
from mgc.cli import main
from mgc.generators import geometric
from mgc.generators.geometry import scene


@pytest.fixture
def positions(tmp_path):
    sc, _, _ = scene(5, 9, 30, rng=2)
    robots = tmp_path / "robots.csv"
    robots.write_text("x,y\n" + "".join(f"{x!r},{y!r}\n" for x, y in sc.robots[:, :2].tolist()))
    targets = tmp_path / "targets.csv"
    targets.write_text("x,y\n" + "".join(f"{x!r},{y!r}\n" for x, y in sc.targets[0].tolist()))
    return robots, targets


def test_positions_with_generator_options(tmp_path, positions, capsys):
    robots, targets = positions
    out = tmp_path / "i.json.gz"
    assert main(["import", "positions", "--robot-positions", str(robots), "--target-positions", str(targets),
                 "--trajectories", "9", "--quality", "linear", "--radius", "2.5", "-o", str(out),
                 "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    inst = mgc.load(out)
    ref = geometric(5, 9, 30, rng=2, quality="linear", radius=2.5)
    assert inst.content_hash == ref.content_hash == summary["content_hash"]
    assert inst.meta["parameters"]["quality"] == "linear"
    # the same files and options write the same bytes
    again = tmp_path / "again.json.gz"
    assert main(["import", "positions", "--robot-positions", str(robots), "--target-positions", str(targets),
                 "--trajectories", "9", "--quality", "linear", "--radius", "2.5", "-o", str(again)]) == 0
    assert again.read_bytes() == out.read_bytes()


def test_matrix(tmp_path, capsys):
    q = np.arange(24, dtype=float).reshape(2, 3, 4) % 5
    np.save(tmp_path / "q.npy", q.reshape(6, 4))
    out = tmp_path / "m.json"
    assert main(["import", "matrix", str(tmp_path / "q.npy"), "--trajectories", "3",
                 "-o", str(out)]) == 0
    assert "2 robots, 6 trajectories, 4 targets" in capsys.readouterr().out
    assert mgc.load(out).content_hash == mgc.Instance.from_dense(q).content_hash


@pytest.mark.parametrize("argv, words", [
    (["matrix", "{d}/q.npy"], "--trajectories M"),
    (["matrix", "{d}/missing.npy", "--trajectories", "1"], "missing.npy"),
    (["matrix", "{d}/q.npy", "--trajectories", "x"], "trajectories = 'x'"),
    (["positions", "--robot-positions", "{d}/bad.csv", "--target-positions", "{d}/bad.csv", "--trajectories", "9"],
     "bad.csv: line 3, column 'y' = 'north': not a number"),
    (["positions", "--robot-positions", "{d}/bad.csv", "--target-positions", "{d}/bad.csv", "--trajectories", "9",
      "--motion", "spiral"], "invalid choice: 'spiral'"),
    (["positions", "--robot-positions", "{d}", "--target-positions", "{d}/bad.csv", "--trajectories", "9"], "directory"),
])
def test_bad_input_is_one_line_exit_2(tmp_path, argv, words, cli):
    np.save(tmp_path / "q.npy", np.ones((4, 2)))
    (tmp_path / "bad.csv").write_text("x,y\n1,2\n3,north\n")
    out = tmp_path / "o.json"
    code, _, err = cli("import", *[a.format(d=tmp_path) for a in argv], "-o", str(out))
    assert code == 2 and words in err and err.count("\n") == 1, err
    assert not out.exists()


def test_output_is_checked_before_reading(tmp_path, capsys):
    fifo = tmp_path / "out.json"
    os.mkfifo(fifo)
    assert main(["import", "matrix", str(tmp_path / "never-read.npy"), "-o", str(fifo)]) == 2
    err = capsys.readouterr().err
    assert "FIFO" in err and "never-read" not in err
    assert main(["import", "matrix", str(tmp_path / "x.npy"), "-o",
                 str(tmp_path / "no" / "such" / "dir.json")]) == 2
    assert "does not exist" in capsys.readouterr().err


def test_help_shows_the_generators_options(capsys):
    with pytest.raises(SystemExit):
        main(["import", "positions", "--help"])
    text = capsys.readouterr().out
    for option in ("--motion {radial,grid4,offsets,graph}", "--quality", "--fov", "--altitudes",
                   "--target-speed"):
        assert option in text
    assert "--side" not in text and "--clusters" not in text
