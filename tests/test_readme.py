"""The README's quick start, tour and Python example stay true, and so do the guide's
(docs/guide.md) examples and generated tables (docs that nothing runs rot)."""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import io
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

from mgc.cli import build_parser

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()
GUIDE = (ROOT / "docs" / "guide.md").read_text()


def _block_after(marker: str, text: str = README) -> str:
    match = re.search(re.escape(marker) + r"\s*```[\w-]*\n(.*?)\n```", text, re.S)
    assert match, f"no code block after {marker}"
    return match.group(1).strip()


def _update_readme():
    spec = importlib.util.spec_from_file_location("update_readme", ROOT / "benchmarks" / "update_readme.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_quick_start_has_exactly_two_commands_and_ci_runs_the_test_one():
    main = _block_after("<!-- ci:main-command -->")
    test = _block_after("<!-- ci:test-command -->")
    assert "pip install ." in main and "mgc " in main
    assert "pip install '.[test]'" in test and "pytest" in test
    assert "ci:test-command" in (ROOT / ".ci" / "run").read_text()


@pytest.mark.slow
def test_main_job_runs_from_the_clone(tmp_path):
    """The README's main job, run from the clone as it says; its ``--out`` folder is
    redirected to a temporary one so that the clone stays clean."""
    main = _block_after("<!-- ci:main-command -->")
    job = main.split("&&")[-1].strip()           # the mgc command itself, installed already
    args = job.split()[1:]
    assert args[:2] == ["reproduce", "--quick"] and args[args.index("--output-dir") + 1] == "report"
    out = tmp_path / "report"
    args[args.index("--output-dir") + 1] = str(out)
    p = subprocess.run([sys.executable, "-m", "mgc", *args, "--no-progress"], cwd=ROOT,
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr[-2000:]
    assert "claims held" in p.stdout
    spec = importlib.util.spec_from_file_location(
        "report_checks", ROOT / "tests" / "report" / "_checks.py")
    checks = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(checks)
    md, _ = checks.check_report_folder(out)
    for title in ("Greedy against the optimum", "Adversarial instances", "Theorem 1",
                  "Sensing", "Simulation"):
        assert f"\n## {title}" in md
    assert "failed" not in p.stderr


def test_python_example_runs(tmp_path, monkeypatch):
    code = re.search(r"```python\n(.*?)\n```", README, re.S).group(1)
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    exec(compile(code, "README.md", "exec"), namespace)
    assert namespace["g"].objective == 1.1 and namespace["opt"].objective == 2.0
    assert abs(namespace["g"].bound - 2.1) < 1e-12


def test_methods_table_is_generated_from_the_registry():
    from mgc.solvers.registry import methods_table

    block = re.search(r"<!-- methods:table -->\n(.*?)\n<!-- /methods:table -->", GUIDE, re.S)
    assert block, "the guide has no methods table block"
    assert block.group(1) == methods_table(), (
        "the guide's Methods table differs from the registry: run python benchmarks/update_readme.py")
    assert _update_readme().update_methods(GUIDE) == GUIDE


@pytest.mark.parametrize("name", ["README.md", "docs/guide.md"])
def test_generated_blocks_are_current(name):
    """Every generated block (benchmark tables, the quick report's verdicts, the methods and
    vocabulary tables) is what ``benchmarks/update_readme.py`` writes from the files now."""
    text = (ROOT / name).read_text()
    assert _update_readme().update(text, ROOT / "benchmarks" / "results") == text, (
        f"{name} is out of date: run python benchmarks/update_readme.py")


def test_the_readme_lists_every_paper_claim_not_held():
    """The verdict block names every claim of the paper the recorded quick report did not find
    held, each with a cause, and the counts agree with the verdict line."""
    import json

    first = json.loads((ROOT / "benchmarks" / "results" / "reproduce.json").read_text())["first"]
    block = README.split("<!-- reproduce:not-held -->")[1].split("<!-- /reproduce:not-held -->")[0]
    verdict = re.search(r"the paper: (\d+) of (\d+) claims held(?:, (\d+) not held)?"
                        r"(?:, (\d+) undecided)?", block)
    assert verdict, block
    held, total, no, open_ = (int(g or 0) for g in verdict.groups())
    items = re.findall(r"^\* \*\*(NOT held|undecided)\*\* \(.*?\): (.*?)\. \*Evidence:\* (.+)\.$",
                       block, re.M)
    assert len(items) == no + open_ == total - held
    assert all(cause.strip() and cause != "not given" for _, _, cause in items)
    printed = [line for line in first["output"] if "(paper):" in line and "held" in line.lower()]
    assert len(printed) == len(items)


def test_the_tour_parses_with_no_deprecated_spelling():
    """Each line of the README's tour is a valid ``mgc`` command line (parsed, not run) and
    uses the current vocabulary: no line prints a deprecation."""
    lines = [line.split("#")[0].strip() for line in _block_after("<!-- readme:tour -->").splitlines()]
    lines = [line for line in lines if line]
    assert 8 <= len(lines) <= 10
    parser = build_parser()
    for line in lines:
        words = shlex.split(line)
        assert words[0] == "mgc", line
        err = io.StringIO()
        with contextlib.redirect_stderr(err):
            parser.parse_args(words[1:])
        assert err.getvalue() == "", (line, err.getvalue())


def test_shell_examples_say_mgc_one_way():
    """After the quick start, the README's shell examples write bare ``mgc`` (the text says
    to activate the environment): no ``.venv/bin/mgc`` outside the two quick-start commands."""
    outside = README.replace(_block_after("<!-- ci:main-command -->"), "")
    blocks = re.findall(r"```sh\n(.*?)\n```", outside, re.S)
    assert blocks and not any(".venv/bin/mgc" in b for b in blocks)


def test_instances_readme_counts_its_groups():
    """instances/README.md says how many groups the library has; its table lists every
    folder of instances/ once, and the count is that of the folders in the library."""
    text = (ROOT / "instances" / "README.md").read_text()
    listed = re.findall(r"^\| `(\w+)/` \|", text, re.M)
    folders = sorted(p.name for p in (ROOT / "instances").iterdir() if p.is_dir())
    assert sorted(listed) == folders
    words = {"two": 2, "three": 3, "four": 4, "five": 5, "six": 6}
    count = re.search(r"in (\w+) groups", text)
    assert count and words[count.group(1)] == len([f for f in folders if f != "examples"])


@pytest.mark.slow
def test_own_data_examples_run(tmp_path):
    """The "Your own data" section: its shell commands, then its Python (in the same folder,
    reading the files the commands wrote), and the objective its comment states."""
    import os

    shell = _block_after("<!-- readme:own-data-shell -->", GUIDE)
    env = {**os.environ, "PATH": os.path.dirname(sys.executable) + os.pathsep + os.environ["PATH"]}
    p = subprocess.run(["bash", "-euo", "pipefail", "-c", shell], cwd=tmp_path, env=env,
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert "wrote mine.json: robots-targets, 2 robots, 18 trajectories, 3 targets" in p.stdout
    assert "wrote q.json: q, 3 robots, 12 trajectories, 20 targets" in p.stdout
    python = _block_after("<!-- readme:own-data-python -->", GUIDE)
    stated = float(re.search(r"objective\)\s+# ([\d.]+)", python).group(1))
    code = python.replace("print(", "printed.append(")
    namespace: dict = {"printed": []}
    cwd = os.getcwd()
    os.chdir(tmp_path)
    try:
        exec(compile(code, "README.md", "exec"), namespace)
    finally:
        os.chdir(cwd)
    assert namespace["printed"] == [stated]


def test_the_command_table_lists_every_command():
    """The guide's command table names each sub-command of ``mgc`` once, and no other."""
    table = GUIDE.split("<!-- readme:commands -->")[1].split("<!-- /readme:commands -->")[0]
    listed = re.findall(r"^\| `mgc ([\w-]+)` \|", table, re.M)
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    assert sorted(listed) == sorted(sub.choices) and len(listed) == len(set(listed))
