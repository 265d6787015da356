"""Shared test configuration: hypothesis profiles and small helpers.

Profiles: ``ci`` (the default: bounded and derandomised, so CI is repeatable) and ``dev``
(more examples, random). Choose with ``HYPOTHESIS_PROFILE=dev``.
"""

from __future__ import annotations

import os
import signal

import pytest

from hypothesis import HealthCheck, settings

settings.register_profile(
    "ci",
    max_examples=40,
    derandomize=True,
    deadline=None,
    print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)
settings.register_profile("dev", max_examples=300, deadline=None, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


@pytest.fixture(autouse=True, scope="session")
def _store_key_folder(tmp_path_factory):
    """Study stores sign their rows with a key of this test session, not the user's
    (:func:`mgc.studies.checks.store_key`); commands run in subprocesses inherit it. One key
    for all of the session's workers (pytest-xdist: the folder above each worker's temporary
    root; the key is created atomically), so a store one worker filled is authentic to the
    others (tests/report shares one; with a key per worker its unchecked rows were computed
    again)."""
    root = tmp_path_factory.getbasetemp()
    shared = root.parent if os.environ.get("PYTEST_XDIST_WORKER") else root
    os.environ.setdefault("MGC_STATE_DIR", str(shared / "state"))
    yield


_SIGNALS = [getattr(signal, name) for name in ("SIGINT", "SIGTERM", "SIGHUP") if hasattr(signal, name)]


@pytest.fixture(autouse=True)
def _restore_signal_handlers():
    """A test that runs ``mgc.cli.main`` through an interruption leaves the CLI's handlers
    (after an interruption SIGINT is reset to its default, so that a second Ctrl-C ends the
    process); put back the ones the test started with, so no later test inherits them."""
    before = {sig: signal.getsignal(sig) for sig in _SIGNALS}
    yield
    for sig, handler in before.items():
        if signal.getsignal(sig) is not handler and handler is not None:
            signal.signal(sig, handler)


#: The longest single tests (150 s and 95 s in a clean-clone run at load ~2.5): started
#: first, so that no worker is left running one of them after the other has finished.
LONGEST = ("tests/test_readme.py::test_main_job_runs_from_the_clone",  # its own 2 workers
           "tests/test_docs_site.py::test_sphinx_builds_the_site")


@pytest.hookimpl(trylast=True)
def pytest_collection_modifyitems(config, items):
    """Longest first: the :data:`LONGEST` tests, then every other ``slow`` test, then the rest,
    each group in its collected order (a stable sort). pytest-xdist's ``worksteal`` hands
    each worker a contiguous share and lets an idle worker take half of another's queue; long
    tests first keeps the two minute-long ones off the end of a run. Not measured against the
    collected order; the other slow tests are not sorted by length (a run can still end on
    the notebooks)."""

    def rank(item) -> int:
        if item.nodeid.startswith(LONGEST):
            return 0
        return 1 if item.get_closest_marker("slow") else 2

    items.sort(key=rank)
