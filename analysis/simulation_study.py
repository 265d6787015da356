"""Section VI reproduced with the simulator: the command-line wrapper of :mod:`mgc.sim.study`.

``python analysis/simulation_study.py [--quick] [--workers N | --scheduler ADDRESS]`` writes
``benchmarks/results/sim_study.{md,json}``, ``sim_trials.csv`` and the figures
``sim_fig4.png``, ``sim_fig5.png``, ``sim_planners.png``, ``sim_altitude.png``. The study
itself (every function the tests call with tiny parameters) lives in the package, so that
``mgc reproduce`` runs the same code; its names are re-exported here.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Sequence

from mgc.sim.study import *  # noqa: F401,F403 - the study's functions, for scripts and tests
from mgc.sim.study import FULL, QUICK, write_simulation_section

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results"
STORE = ROOT / ".mgc" / "simulation_study.sqlite"


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--quick", action="store_true",
                        help="3 trials, 10 rounds, fewer grid points (a smoke run)")
    where = parser.add_mutually_exclusive_group()
    where.add_argument("--workers", type=int, default=None, help="local worker processes")
    where.add_argument("--scheduler", default=None, help="a Dask scheduler, tcp://HOST:PORT")
    parser.add_argument("--store", default=str(STORE))
    parser.add_argument("--out", default=str(RESULTS))
    args = parser.parse_args(argv)
    from mgc.files import write_text_atomic
    from mgc.studies import Store

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    command = "python analysis/simulation_study.py" + (" --quick" if args.quick else "")
    with Store(args.store) as store:
        res = write_simulation_section(out, params=QUICK if args.quick else FULL, store=store,
                                       workers=args.workers, scheduler=args.scheduler,
                                       formats=("png",), progress=True, command=command)
    write_text_atomic(out / "sim_study.md", res["markdown"])
    print(res["markdown"])
    return 0


if __name__ == "__main__":
    sys.exit(main())
