"""The README's quick start and Python example stay true (docs that nothing runs rot)."""

from __future__ import annotations

import importlib.util
import re
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
README = (ROOT / "README.md").read_text()


def _block_after(marker: str) -> str:
    match = re.search(re.escape(marker) + r"\s*```[\w-]*\n(.*?)\n```", README, re.S)
    assert match, f"no code block after {marker}"
    return match.group(1).strip()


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
    assert args[:2] == ["reproduce", "--quick"] and args[args.index("--out") + 1] == "report"
    out = tmp_path / "report"
    args[args.index("--out") + 1] = str(out)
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
    import importlib.util

    from mgc.solvers.registry import methods_table

    block = re.search(r"<!-- methods:table -->\n(.*?)\n<!-- /methods:table -->", README, re.S)
    assert block, "the README has no methods table block"
    assert block.group(1) == methods_table(), (
        "README's Methods table differs from the registry: run python benchmarks/update_readme.py")
    spec = importlib.util.spec_from_file_location("update_readme", ROOT / "benchmarks" / "update_readme.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.update_methods(README) == README


def test_own_data_examples_run(tmp_path):
    """The "Your own data" section: its shell commands, then its Python (in the same folder,
    reading the files the commands wrote), and the objective its comment states."""
    import os

    shell = _block_after("<!-- readme:own-data-shell -->")
    env = {**os.environ, "PATH": os.path.dirname(sys.executable) + os.pathsep + os.environ["PATH"]}
    p = subprocess.run(["bash", "-euo", "pipefail", "-c", shell], cwd=tmp_path, env=env,
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert "wrote mine.json: robots-targets, 2 robots, 18 trajectories, 3 targets" in p.stdout
    assert "wrote q.json: q, 3 robots, 12 trajectories, 20 targets" in p.stdout
    python = _block_after("<!-- readme:own-data-python -->")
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
    """The README's tour names each sub-command of ``mgc`` once, and no other."""
    import argparse

    from mgc.cli import build_parser

    table = README.split("<!-- readme:commands -->")[1].split("<!-- /readme:commands -->")[0]
    listed = re.findall(r"^\| `mgc ([\w-]+)` \|", table, re.M)
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    assert sorted(listed) == sorted(sub.choices) and len(listed) == len(set(listed))
