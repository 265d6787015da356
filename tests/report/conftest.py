"""Tiny presets of the report's studies, so the tests run them in seconds, and one batch of
their jobs and one tiny report per test session, shared by the tests that read them."""

from __future__ import annotations

import contextlib
import fcntl
import os
import pickle
from pathlib import Path

import pytest

from mgc.report import BUILTIN
from mgc.report.reproduce import reproduce
from mgc.report.study import StudyPlan, study_info
from mgc.studies import Store, run_jobs

TINY_OPTIMUM = {"library_max_seconds": 0.003, "library_max_nnz": 40, "seeds": 1,
                "ladder": (4, 5, 8), "ladder_seeds": 1, "time_limit": 10.0,
                "cvxpy_max_nnz": 60, "brute_max": 2000}
TINY_ADVERSARIAL = {"eps": (0.5, 0.01), "n": (1, 5), "lp_gap_k": (2, 3), "time_limit": 10.0,
                    "brute_max": 2000, "worst_sizes": ((2, 2, 2),),
                    "worst_methods": ("greedy", "lp"), "worst_solves": 200}
TINY_THEORY = {"alphas": (0.5,), "betas": (0.5, 1.0), "steps": 30, "dp_max_steps": 32,
               "control_factors": (4,), "ks": (3, 4), "samples": 10}
TINY_SENSING = {"samples": 40, "fit_samples": 30, "centroid_samples": 20, "sweep": (59, 100),
                "map_grid": 4}
TINY_SIMULATION = {"trials": 2, "rounds": 2, "targets": 10, "robots": (1, 2),
                   "speeds": (0.5, 1.0), "planners": ("greedy", "ilp", "stay"),
                   "planner_robots": (2,), "altitudes": (2.0, 4.0), "motions": ("random-walk",),
                   "estimators": (), "robust_robots": (1, 2), "robust_speeds": (0.5, 1.0),
                   "fig5_rounds": 3, "fig5_trials": 2}
TINY_TRIAL = {"trials": 2, "rounds": 2, "robots": 2, "targets": 10}
TINY_COMMUNICATION = {"trials": 2, "rounds": 2, "robots": 3, "targets": 10,
                      "factors": (0.0, 2.0, float("inf")),
                      "methods": ("info-greedy", "distributed-greedy", "cbba", "independent")}
TINY = {"optimum": TINY_OPTIMUM, "adversarial": TINY_ADVERSARIAL, "theory": TINY_THEORY,
        "sensing": TINY_SENSING, "simulation": TINY_SIMULATION,
        "communication": TINY_COMMUNICATION, "trial": TINY_TRIAL}


@pytest.fixture(scope="session")
def tiny_presets():
    return dict(TINY)


def tiny_plans() -> dict[str, StudyPlan]:
    """Every study's plan at its tiny preset."""
    return {k: study_info(k).plan(study_info(k).preset("quick", TINY[k])) for k in BUILTIN}


def _shared_root(tmp_path_factory):
    """A folder the test session's workers share (pytest-xdist: the one above each worker's
    temporary root)."""
    root = tmp_path_factory.getbasetemp()
    return root.parent if os.environ.get("PYTEST_XDIST_WORKER") else root


@contextlib.contextmanager
def _exclusive(path):
    fd = os.open(path, os.O_RDWR | os.O_CREAT, 0o644)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX)
        yield
    finally:
        os.close(fd)


@pytest.fixture(scope="session")
def tiny_store(tmp_path_factory):
    """A store holding every tiny study's jobs, shared by the session's workers, so the batch
    is computed once a run."""
    folder = _shared_root(tmp_path_factory) / "tiny-report-store"
    folder.mkdir(exist_ok=True)
    return folder / "reproduce.sqlite"


@pytest.fixture(scope="session")
def tiny_batch(tiny_store):
    """``(plans, outcomes)``: every tiny study planned, its jobs run once (in this process,
    under a lock: the first worker computes, the others read the store)."""
    plans = tiny_plans()
    with _exclusive(tiny_store.with_suffix(".lock")):
        with Store(tiny_store) as store:
            rep = run_jobs([j for p in plans.values() for j in p.all_jobs], store=store,
                           workers=0)
    assert rep.errors == 0
    return plans, {o.job.key: o for o in rep.outcomes}


@pytest.fixture(scope="session")
def tiny_data(tiny_batch):
    """Every tiny study's analysed data."""
    plans, outcomes = tiny_batch
    return {k: study_info(k).analyse(p, outcomes) for k, p in plans.items()}


@pytest.fixture(scope="session")
def tiny_report(tiny_batch, tiny_store, tmp_path_factory):
    """``(folder, result)``: the tiny report of every section (PNG figures), its jobs from
    the store; written once a run, the other workers read its result."""
    out = _shared_root(tmp_path_factory) / "tiny-report"
    saved = out.with_suffix(".pickle")
    with _exclusive(out.with_suffix(".lock")):
        if saved.is_file():
            return out, pickle.loads(saved.read_bytes())
        res = reproduce(out, quick=True, workers=0, presets=TINY, store=tiny_store,
                        formats=("png",), dpi=30)
        saved.write_bytes(pickle.dumps(res))
    return out, res


def section_of(tiny_report, key):
    """``(folder, section)``: the tiny report's section ``key``."""
    out, res = tiny_report
    return out, next(s for s in res["report"].sections if s.key == key)


#: The session fixtures that compute the tiny studies (one batch and one report a run, ~25 s
#: of CPU between them): a test that asks for one is a report test, left out of the fast lane.
_REPORT_FIXTURES = frozenset({"tiny_batch", "tiny_data", "tiny_report"})


def pytest_collection_modifyitems(config, items):
    """Mark ``slow`` every test of this folder that needs the tiny report or its batch (the
    fast lane ``pytest -m "not slow"`` is for everyday work; CI runs every test)."""
    here = Path(__file__).parent
    for item in items:
        if here in item.path.parents and _REPORT_FIXTURES & set(getattr(item, "fixturenames", ())):
            item.add_marker(pytest.mark.slow)
