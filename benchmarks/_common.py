"""Shared helpers of the benchmark scripts: timing, result files, and the core benchmark instances.

Every script writes ``benchmarks/results/<name>.json`` (machine-readable, with the machine's
facts) and ``<name>.md`` (the table quoted in the README). Ratios are taken between numbers
measured in the same run, because these machines are noisy.
"""

from __future__ import annotations

import json
import os
import platform
import sys
import time
from pathlib import Path
from typing import Any, Callable

RESULTS = Path(__file__).resolve().parent / "results"


def machine() -> dict[str, Any]:
    import numpy

    import mgc

    return {"python": sys.version.split()[0], "platform": platform.platform(),
            "cpus": os.cpu_count(), "numpy": numpy.__version__, "mgc": mgc.__version__,
            "date": time.strftime("%Y-%m-%d")}


def best_time(fn: Callable[[], Any], *, repeat: int = 5, budget: float = 10.0,
              clock: Callable[[], float] = time.perf_counter) -> float:
    """The minimum time of ``fn`` over ``repeat`` runs (fewer if ``budget`` s of wall time
    runs out), by ``clock`` (wall time; ``time.thread_time``: this thread's processor time)."""
    times = []
    start = time.perf_counter()
    for _ in range(repeat):
        t = clock()
        fn()
        times.append(clock() - t)
        if time.perf_counter() - start > budget:
            break
    return min(times)


def write(name: str, payload: dict[str, Any], table: str) -> None:
    """Write ``<name>.json`` and ``<name>.md`` under benchmarks/results/."""
    from mgc.files import write_text_atomic

    RESULTS.mkdir(parents=True, exist_ok=True)
    payload = {"benchmark": name, "machine": machine(), **payload}
    write_text_atomic(RESULTS / f"{name}.json", json.dumps(payload, indent=1) + "\n")
    write_text_atomic(RESULTS / f"{name}.md", table.rstrip() + "\n")
    print(table)


def core_instance(k: int, m: int, n: int, seed: int, *, dense: bool = False):
    """The core benchmarks' random geometric instance.

    Targets uniform in a square, robots uniform in it, candidate end positions around each
    robot (m = 9: stay + 8 headings of 1 m; m = 25: a 5 x 5 lattice of offsets), a footprint
    radius, quality 1/(distance + 1). ``dense=False``: 50 m^2 per robot and radius 2 m (the
    paper's density); ``dense=True``: 6 m^2 per robot and radius 3 m, where footprints
    overlap heavily and the ILP becomes hard.
    """
    from mgc.generators import geometric

    motion = "radial" if m == 9 else "offsets"
    extra = {"area_per_robot": 6.0, "radius": 3.0} if dense else {}
    return geometric(k, m, n, motion=motion, samples=1, c=1.0, rng=seed, **extra)
