"""How long the main job takes: ``mgc reproduce`` as a user runs it, timed from the shell.

Runs ``mgc reproduce --quick`` (``--full``: the full presets; ``--workers N`` passed on) in a
fresh process into a temporary folder, then once more into the same folder, which answers
every job from the report's store. Records the wall times, the load average, the number of
jobs and the verdict line the command prints, in ``benchmarks/results/reproduce.{json,md}``
(``reproduce_full.*`` with ``--full``). The README's and ``mgc reproduce --help``'s times
come from here.

Usage: ``python benchmarks/bench_reproduce.py [--full] [--workers N]``.
"""

from __future__ import annotations

import argparse
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _common import write  # noqa: E402

ROOT = Path(__file__).resolve().parents[1]


def _run(out: Path, full: bool, workers: str | None) -> dict:
    cmd = [sys.executable, "-m", "mgc", "reproduce", "--output-dir", str(out), "--no-progress"]
    cmd += [] if full else ["--quick"]
    cmd += ["--workers", workers] if workers else []
    load = os.getloadavg()[0]
    t0 = time.perf_counter()
    p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=4 * 3600)
    wall = time.perf_counter() - t0
    if p.returncode != 0:
        raise SystemExit(f"mgc reproduce failed (exit {p.returncode}):\n{p.stderr[-3000:]}")
    text = p.stdout + p.stderr
    jobs = re.search(r"jobs: (\d+) computed, (\d+) from the store", text)
    verdict = re.search(r"(the paper: )?(\d+) of (\d+) claims held.*", text)
    held = re.search(r"(\d+) of (\d+) claims held", text)
    return {"wall_s": round(wall, 1), "load_before": round(load, 2),
            "load_after": round(os.getloadavg()[0], 2),
            "computed": int(jobs.group(1)), "from_store": int(jobs.group(2)),
            "held": int(held.group(1)), "claims": int(held.group(2)),
            "verdict": verdict.group(0) if verdict else None,
            "output": text.splitlines()}


def main(argv: list[str]) -> None:
    # argparse: --help prints the usage (it used to run the whole job), bad input exits 2
    ap = argparse.ArgumentParser(prog="bench_reproduce.py", description=__doc__.split("\n")[0])
    ap.add_argument("--full", action="store_true", help="the full presets instead of --quick")
    ap.add_argument("--workers", metavar="N", help="passed on to mgc reproduce")
    args = ap.parse_args(argv)
    full, workers = args.full, args.workers
    with tempfile.TemporaryDirectory(prefix="mgc-reproduce-") as tmp:
        first = _run(Path(tmp) / "report", full, workers)
        again = _run(Path(tmp) / "report", full, workers)
    name = "reproduce_full" if full else "reproduce"
    preset = "full" if full else "quick"
    table = "\n".join([
        f"# `mgc reproduce{'' if full else ' --quick'}`" + (f" --workers {workers}" if workers else ""),
        "",
        f"`python benchmarks/bench_reproduce.py{' --full' if full else ''}"
        f"{' --workers ' + workers if workers else ''}` on {os.cpu_count()} CPUs: the {preset} "
        "presets in a fresh process, then again into the same folder (answered from its store).",
        "",
        "| run | wall s | load before / after | jobs computed | from the store | verdict |",
        "|---|---|---|---|---|---|",
        *(f"| {label} | {r['wall_s']:.0f} | {r['load_before']:.1f} / {r['load_after']:.1f} | "
          f"{r['computed']} | {r['from_store']} | {r['verdict']} |"
          for label, r in (("first", first), ("again", again))),
    ])
    write(name, {"preset": preset, "workers": workers, "first": first, "again": again}, table)


if __name__ == "__main__":
    main(sys.argv[1:])
