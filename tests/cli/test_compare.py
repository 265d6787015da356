"""``mgc compare``'s command line (mgc/cli/compare.py): the default time limit, where the
store is, and progress lines without a terminal (issue 25)."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

import mgc
from mgc.cli import build_parser
from mgc.cli import compare as cli_compare
from mgc.generators import generate


def _files(tmp_path: Path, n: int = 3) -> list[str]:
    paths = []
    for seed in range(n):
        path = tmp_path / f"r{seed}.json"
        mgc.save(generate("random", k=3, m=2, n=6, density=0.5, seed=seed), path)
        paths.append(str(path))
    return paths


def test_a_job_has_a_time_limit_by_default():
    args = build_parser().parse_args(["compare", "x.json"])
    assert args.time_limit == cli_compare.DEFAULT_TIME_LIMIT > 0
    assert build_parser().parse_args(["compare", "x.json", "--time-limit", "none"]).time_limit is None


@pytest.mark.slow
def test_compare_says_where_its_store_is_and_shows_progress_without_a_terminal(tmp_path, monkeypatch):
    monkeypatch.setattr(cli_compare, "PROGRESS_SECONDS", 0.0)  # a line per job, then the end
    files = _files(tmp_path)
    env = {**os.environ, "MGC_DEBUG": ""}
    p = subprocess.run([sys.executable, "-c", "import sys; from mgc.cli import compare; "
                        "compare.PROGRESS_SECONDS = 0.0; from mgc.cli import main; "
                        "sys.exit(main(sys.argv[1:]))", "compare", *files, "--methods",
                        "greedy", "--workers", "0"],
                       cwd=tmp_path, capture_output=True, text=True, env=env, timeout=300)
    assert p.returncode == 0, p.stderr
    store = str(tmp_path / ".mgc" / "studies.sqlite")
    assert p.stdout.rstrip().splitlines()[-1].endswith(f"store: {store}")
    lines = [line for line in p.stderr.splitlines() if line.startswith("mgc compare: ")]
    assert len(lines) == len(files) + 1 and lines[-1].endswith(", done")
    assert f"{len(files)} jobs finished (0 errors)" in lines[-1]
    j = subprocess.run([sys.executable, "-m", "mgc", "compare", *files, "--methods", "greedy",
                        "--workers", "0", "--json", "--no-progress"],
                       cwd=tmp_path, capture_output=True, text=True, env=env, timeout=300)
    assert j.returncode == 0 and j.stderr == "", j.stderr
    doc = json.loads(j.stdout)
    assert doc["store"] == store and doc["from_store"] == len(files)
