"""``mgc generate``: files, determinism, per-kind help, errors."""

from __future__ import annotations

import gzip
import json

import pytest

import mgc
from mgc.cli import main
from mgc.generators import geometric


def test_writes_the_same_bytes_as_the_library(tmp_path, capsys):
    out = tmp_path / "g.json"
    assert main(["generate", "geometric", "--robots", "8", "--trajectories", "9", "--targets", "50", "--radius", "2",
                 "--seed", "1", "-o", str(out)]) == 0
    assert "8 robots, 72 trajectories, 50 targets" in capsys.readouterr().out
    ref = tmp_path / "ref.json"
    mgc.save(geometric(8, 9, 50, rng=1), ref)
    assert out.read_bytes() == ref.read_bytes()


def test_same_command_same_bytes_gzip(tmp_path, capsys):
    files = []
    for name in ("a.json.gz", "b.json.gz"):
        path = tmp_path / name
        assert main(["generate", "random", "--robots", "3", "--trajectories", "2", "--targets", "9", "--density",
                     "0.5", "--no-weighted", "--seed", "4", "-o", str(path)]) == 0
        files.append(path.read_bytes())
    assert files[0] == files[1]
    doc = json.loads(gzip.decompress(files[0]))
    assert doc["meta"]["parameters"]["weighted"] is False


def test_list_options_and_json_summary(tmp_path, capsys):
    path = tmp_path / "t.json"
    assert main(["generate", "geometric", "--robots", "2", "--trajectories", "6", "--targets", "5", "--altitudes",
                 "2,4", "--decimals", "none", "--seed", "0", "-o", str(path), "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["trajectories"] == 12 and summary["seed"] == 0
    assert mgc.load(path).meta["parameters"]["altitudes"] == [2.0, 4.0]


def test_drawn_seed_is_printed_and_reproduces(tmp_path, capsys):
    a = tmp_path / "a.json"
    assert main(["generate", "weighted-trap", "--shuffle", "--robots", "6", "-o", str(a)]) == 0
    assert "(drawn)" in capsys.readouterr().out
    seed = mgc.load(a).meta["seed"]
    b = tmp_path / "b.json"
    assert main(["generate", "weighted-trap", "--shuffle", "--robots", "6", "--seed", str(seed),
                 "-o", str(b)]) == 0
    assert a.read_bytes() == b.read_bytes()


@pytest.mark.parametrize("kind, option", [("random", "--density"), ("geometric", "--motion"),
                                          ("weighted-trap", "--eps"),
                                          ("unweighted-trap", "--robots"), ("lp-gap", "--robots")])
def test_help_per_kind_lists_its_options(kind, option, capsys):
    with pytest.raises(SystemExit) as info:
        main(["generate", kind, "--help"])
    assert info.value.code == 0
    text = capsys.readouterr().out
    assert option in text and "--seed" in text


@pytest.mark.parametrize("argv, words", [
    (["generate", "random", "--robots", "2", "--trajectories", "2", "--targets", "3", "--density", "1.5"], "density"),
    (["generate", "weighted-trap", "--eps", "0"], "eps"),
    (["generate", "geometric", "--robots", "2", "--trajectories", "9", "--targets", "3", "--motion", "grid4"], "m = 9"),
    (["generate", "lp-gap", "--robots", "9"], "k = 9"),
])
def test_bad_parameters_exit_2_with_one_line(argv, words, tmp_path, capsys):
    assert main(argv + ["-o", str(tmp_path / "x.json")]) == 2
    err = capsys.readouterr().err
    assert words in err and err.count("\n") == 1
    assert not (tmp_path / "x.json").exists()


@pytest.mark.parametrize("argv", [
    ["generate", "spiral", "-o", "x.json"],
    ["generate", "random", "--robots", "2", "--trajectories", "2", "-o", "x.json"],
    ["generate", "lp-gap", "--robots", "two", "-o", "x.json"],
    ["generate", "lp-gap", "--seed", "-3", "-o", "x.json"],
    ["generate", "geometric", "--robots", "1", "--trajectories", "1", "--targets", "1", "--target-placement", "gauss",
     "-o", "x.json"],
])
def test_usage_errors_exit_2(argv, capsys):
    with pytest.raises(SystemExit) as info:
        main(argv)
    assert info.value.code == 2
    assert capsys.readouterr().err.count("\n") == 1
