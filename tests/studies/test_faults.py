"""Cluster faults on a real Dask cluster on 127.0.0.1 (issue 11): a killed worker or a
cancelled future is never stored as a result, it is retried a bounded number of times and then
reported; a lost scheduler is noticed in seconds; an unreachable one fails fast."""

from __future__ import annotations

import sqlite3
import threading
import time

import pytest

import mgc
from mgc.studies import Job, Store, run_jobs
from mgc.studies.executors import ClusterLost

pytestmark = pytest.mark.slow


@pytest.fixture(scope="module")
def fragile_cluster(tmp_path_factory):
    """Workers under nannies (a dead worker comes back); a task dies with its first worker."""
    from mgc.studies.cluster import local_dask_cluster

    with local_dask_cluster(tmp_path_factory.mktemp("fragile"), workers=2, nanny=True,
                            allowed_failures=0, timeout=90) as cluster:
        yield cluster


@pytest.mark.slow
def test_a_killed_worker_is_retried_and_never_stored(fragile_cluster, tmp_path):
    once = Job("mgc.testing.tasks:die_once", {"marker": str(tmp_path / "m")})
    fine = Job("mgc.testing.tasks:sleep", {"seconds": 0.1})
    with Store(tmp_path / "s.sqlite") as store:
        report = run_jobs([once, fine], store=store, scheduler=fragile_cluster["address"])
        assert [o.ok for o in report.outcomes] == [True, True] and report.failed == 0
        assert {r["status"] for r in store.rows()} == {"ok"} and len(store) == 2


def test_a_job_that_keeps_killing_workers_is_reported_not_stored(fragile_cluster, tmp_path):
    from mgc.cli import main

    bad = Job("mgc.testing.tasks:die_always", {"x": 1})
    with Store(tmp_path / "s.sqlite") as store:
        report = run_jobs([bad], store=store, scheduler=fragile_cluster["address"], max_attempts=2)
        (o,) = report.outcomes
        assert not o.ok and report.failed == 1 and report.errors == 1
        assert o.error.startswith("KilledWorker") and "2 times; not stored" in o.error
        assert len(store) == 0  # a resume tries it again
    # compare exits 1 when jobs failed
    path = tmp_path / "i.json"
    mgc.save(mgc.Instance.from_covers([[{0: 1.0}, {0: 0.5}]], n_targets=1), path)
    assert main(["compare", str(path), "-m", "brute-force", "--store", "none", "--no-progress",
                 "--option", "brute-force:max_assignments=1", "--scheduler",
                 fragile_cluster["address"]]) == 1


@pytest.mark.slow
def test_a_lost_scheduler_is_noticed_within_seconds_and_nothing_transient_is_stored(tmp_path):
    from mgc.studies.cluster import local_dask_cluster

    with local_dask_cluster(tmp_path / "c", workers=2, timeout=90) as cluster:
        quick = [Job("mgc.testing.tasks:sleep", {"seconds": 0.5, "i": i}) for i in range(2)]
        slow = [Job("mgc.testing.tasks:sleep", {"seconds": 60, "i": i}) for i in range(4)]
        killed = {}

        def kill():  # once the two quick jobs are stored (however loaded the machine is)
            deadline = time.monotonic() + 120
            while time.monotonic() < deadline:
                try:
                    # read-only: connecting must not create the store before the run does
                    with sqlite3.connect(f"file:{tmp_path / 's.sqlite'}?mode=ro", uri=True,
                                         timeout=1) as db:
                        if db.execute("SELECT count(*) FROM jobs WHERE status = 'ok'"
                                      ).fetchone()[0] >= 2:
                            break
                except sqlite3.Error:
                    pass
                time.sleep(0.2)
            time.sleep(1.0)  # the slow jobs are running
            killed["at"] = time.monotonic()
            cluster["processes"][0].kill()

        threading.Thread(target=kill, daemon=True).start()
        with Store(tmp_path / "s.sqlite") as store:
            with pytest.raises(ClusterLost, match="lost the Dask scheduler.*2 jobs finished"):
                run_jobs(quick + slow, store=store, scheduler=cluster["address"])
            noticed = time.monotonic() - killed["at"]
            assert noticed < 30, noticed
            assert [r["status"] for r in store.rows()] == ["ok", "ok"]


@pytest.mark.slow
def test_an_unreachable_scheduler_fails_fast(capsys):
    from mgc.cli import main

    t0 = time.monotonic()
    code = main(["compare", "instances/examples/example-8x9x50.json", "--store", "none",
                 "--scheduler", "tcp://127.0.0.1:9"])
    assert code == 2 and time.monotonic() - t0 < 20
    err = capsys.readouterr().err
    assert "cannot connect to the Dask scheduler within 3 s" in err and err.count("\n") == 1


def test_a_client_that_gave_up_still_names_its_scheduler():
    """The lost-scheduler check ran after Dask's client had given up reconnecting and set
    ``client.scheduler`` to None: the message's ``client.scheduler.address`` raised an
    AttributeError instead of ClusterLost (seen once in CI). The address is kept from the
    start."""
    from types import SimpleNamespace

    from mgc.studies.executors import DaskExecutor

    client = SimpleNamespace(status="running", scheduler_comm=SimpleNamespace(comm=None),
                             scheduler=SimpleNamespace(address="tcp://10.0.0.1:8786"),
                             get_executor=lambda pure: None)
    executor = DaskExecutor(client, lost_after=0.0)
    executor.check()  # connected: nothing to say
    client.status, client.scheduler = "closed", None
    with pytest.raises(ClusterLost, match=r"lost the Dask scheduler tcp://10\.0\.0\.1:8786"):
        executor.check()
