"""Generator throughput: seconds to generate instances up to the largest benchmark size.

Writes ``benchmarks/results/generators.json`` and ``benchmarks/results/generators.md``.
Run from the repository root: ``python benchmarks/bench_generators.py [--repeat 3] [--quick]``.
Not a test: timings depend on the machine (recorded in the results).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import tempfile
import time
from pathlib import Path

RESULTS = Path(__file__).resolve().parent / "results"

CASES = [
    # (label, kind, parameters)
    ("geometric paper 8x9x50", "geometric", dict(k=8, m=9, n=50)),
    ("geometric 10x9x100 c=1", "geometric", dict(k=10, m=9, n=100, c=1.0)),
    ("geometric 100x9x1000 c=1", "geometric", dict(k=100, m=9, n=1000, c=1.0)),
    ("geometric 200x25x5000 c=1", "geometric", dict(k=200, m=25, n=5000, c=1.0)),
    ("geometric 1000x25x100000 c=1", "geometric", dict(k=1000, m=25, n=100000, c=1.0)),
    ("geometric 1000x25x100000 c=1 samples=1", "geometric",
     dict(k=1000, m=25, n=100000, c=1.0, samples=1)),
    ("geometric 1000x25x100000 moving targets", "geometric",
     dict(k=1000, m=25, n=100000, c=1.0, target_speed=1.0)),
    ("geometric 1000x25x100000 graph paths", "geometric",
     dict(k=1000, m=25, n=100000, c=1.0, motion="graph", horizon=3)),
    ("random 1000x25x100000 density 2e-4", "random", dict(k=1000, m=25, n=100000, density=2e-4)),
    ("lp-gap k=6", "lp-gap", dict(k=6)),
    ("lp-gap k=7", "lp-gap", dict(k=7)),
]


def run(repeat: int, quick: bool) -> dict:
    import mgc
    from mgc.generators import generate

    rows = []
    for label, kind, params in CASES:
        if quick and ("100000" in label or "k=7" in label):
            continue
        times = []
        for r in range(repeat):
            t0 = time.perf_counter()
            inst = generate(kind, seed=r, **params)
            times.append(time.perf_counter() - t0)
        with tempfile.TemporaryDirectory() as tmp:
            path = Path(tmp) / "x.json.gz"
            t0 = time.perf_counter()
            mgc.save(inst, path)
            save_s = time.perf_counter() - t0
            size = path.stat().st_size
        row = {"case": label, "kind": kind, "parameters": params,
               "robots": inst.n_robots, "trajectories": inst.n_candidates,
               "targets": inst.n_targets, "qualities": inst.nnz,
               "seconds_median": statistics.median(times), "seconds_min": min(times),
               "seconds_all": times, "save_gz_seconds": save_s, "gz_bytes": size}
        rows.append(row)
        print(f"{label:45s} {row['seconds_median']:8.3f} s  nnz {inst.nnz:>9d}  "
              f"save {save_s:6.2f} s  {size / 1e6:7.2f} MB", flush=True)
    import numpy, scipy
    return {"format": "mgc-benchmark", "benchmark": "generators", "repeat": repeat,
            "machine": {"python": sys.version.split()[0], "platform": platform.platform(),
                        "processor": platform.processor() or platform.machine(),
                        "cpus": os.cpu_count(),
                        "load_average_1min_at_end": round(os.getloadavg()[0], 2)},
            "versions": {"mgc": mgc.__version__, "numpy": numpy.__version__,
                         "scipy": scipy.__version__},
            "results": rows}


def write(doc: dict) -> None:
    RESULTS.mkdir(parents=True, exist_ok=True)
    (RESULTS / "generators.json").write_text(json.dumps(doc, indent=1, sort_keys=True) + "\n")
    lines = ["# Generator throughput", "",
             f"Machine: {doc['machine']['platform']}, {doc['machine']['cpus']} CPUs, Python "
             f"{doc['machine']['python']}; median of {doc['repeat']} seeds. Generation only "
             "(building the validated Instance); saving as .json.gz (mgc.save) is the separate "
             "column. Load average at the end of the run: "
             f"{doc['machine']['load_average_1min_at_end']} (other work on the machine slows "
             "the numbers down).", "",
             "| case | robots | trajectories | targets | qualities | generate (s) | save .json.gz (s) | .json.gz MB |",
             "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for r in doc["results"]:
        lines.append(f"| {r['case']} | {r['robots']} | {r['trajectories']} | {r['targets']} | "
                     f"{r['qualities']} | {r['seconds_median']:.3f} | {r['save_gz_seconds']:.2f} | "
                     f"{r['gz_bytes'] / 1e6:.2f} |")
    lines += ["", "Regenerate: `python benchmarks/bench_generators.py`.", ""]
    (RESULTS / "generators.md").write_text("\n".join(lines))


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--quick", action="store_true", help="skip the largest cases")
    args = parser.parse_args(argv)
    doc = run(args.repeat, args.quick)
    if not args.quick:
        write(doc)
    return 0


if __name__ == "__main__":
    sys.exit(main())
