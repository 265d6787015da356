"""Imported once by the local forkserver, so each forked worker process starts warm.

First it makes the forkserver ignore Ctrl-C and die with the study's process
(:func:`mgc._process.die_with_parent`), so no forkserver outlives a killed study.

It loads the solver registry and runs the common methods once on a tiny instance (importing
their backends and compiling anything compiled on first use), so a job's reported time is not
import or compile time. A method that fails here only stays cold.
"""

import os
import signal
import sys

signal.signal(signal.SIGINT, signal.SIG_IGN)  # the study's process decides when we stop

from mgc._process import die_with_parent  # noqa: E402
from mgc.studies.executors import PARENT_ENV  # noqa: E402

# No watchdog thread on Linux (PR_SET_PDEATHSIG suffices): the forkserver forks the workers,
# and a process that forks should have one thread.
die_with_parent(int(os.environ[PARENT_ENV]) if os.environ.get(PARENT_ENV, "").isdigit() else None,
                watchdog=not sys.platform.startswith("linux"))

import highspy  # noqa: E402, F401 - import only: no Highs object, no threads yet

import mgc.studies.jobs  # noqa: E402, F401
import mgc.studies.tasks  # noqa: E402, F401
from mgc import Instance, solve
from mgc.solvers import methods as _methods  # noqa: E402

#: Only methods that start no threads: a process forked after HiGHS has started its thread
#: pool hangs, so the HiGHS methods are imported here but first run in the worker.
WARM = ("greedy", "lazy-greedy", "brute-force")


def _warm() -> None:

    tiny = Instance.from_covers([[{0: 1.5}, {1: 1.0}], [{0: 1.0}]], n_targets=2)
    known = set(_methods())
    for method in WARM:
        if method in known:
            try:
                solve(tiny, method=method)
            except Exception:  # noqa: BLE001 - warming is best effort
                pass


_warm()
