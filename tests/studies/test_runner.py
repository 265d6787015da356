"""The study runner: local processes, in-process, a real Dask cluster, errors, resumption."""

from __future__ import annotations

import json
import os
import signal
import sqlite3
import subprocess
import sys

import numpy as np
import pytest

import mgc
from mgc.studies import Job, Store, run_jobs
from mgc.testing.processes import kill_when

KEYS = ("status", "objective", "upper_bound", "assignment", "method")


def _solve_jobs(instances, methods=("greedy", "lazy-greedy", "brute-force", "ilp", "lp")):
    return [Job("solve", inst, {"method": m}, labels={"name": inst.name})
            for inst in instances for m in methods]


def _essence(report):
    return [(o.job.key, o.row["status"], o.record and {k: o.record[k] for k in KEYS})
            for o in report.outcomes]


def test_local_processes_match_in_process_and_repeat_is_answered_from_store(tmp_path, small_instances):
    jobs = _solve_jobs(small_instances)
    with Store(":memory:") as mem:
        inline = run_jobs(jobs, store=mem, workers=0)
    # Two jobs that can only finish when two different processes run them at once: under
    # load one worker may take every solve job, but not both of these.
    meet = [Job("mgc.testing.tasks:rendezvous", {"folder": str(tmp_path / "meet"), "count": 2, "i": i})
            for i in range(2)]
    seen = []
    with Store(tmp_path / "s.sqlite") as store:
        local = run_jobs(meet + jobs, store=store, workers=2, progress=seen.append)
        assert local.computed == len(jobs) + 2 and local.from_store == 0 and local.errors == 0
        met, local.outcomes = local.outcomes[:2], local.outcomes[2:]
        assert _essence(local) == _essence(inline)
        assert len(seen) == len(jobs) + 3 and seen[-1] is None
        assert len({o.row["worker"] for o in met}) == 2
        pids = {o.row["worker"] for o in local.outcomes + met}
        assert len(pids) == 2 and os.getpid() not in {int(p.rsplit(":", 1)[1]) for p in pids}
        again = run_jobs(jobs, store=store, workers=2)
        assert again.computed == 0 and again.from_store == len(jobs)
        assert all(o.cached for o in again.outcomes)
        assert _essence(again) == _essence(local)
        assert {o.row["run_id"] for o in again.outcomes} == {local.run_id}
    for o in inline.outcomes:  # sanity of the records themselves
        if o.job.method == "greedy":
            opt = next(p for p in inline.outcomes if p.job.input is o.job.input and p.job.method == "ilp")
            assert opt.record["objective"] >= o.record["objective"] >= opt.record["objective"] / 2


def test_duplicates_run_once_and_labels_come_from_the_job(small_instances):
    inst = small_instances[0]
    jobs = [Job("solve", inst, {"method": "greedy"}, labels={"file": f"{i}.json"}) for i in range(3)]
    with Store(":memory:") as store:
        report = run_jobs(jobs, store=store, workers=0)
    assert report.computed == 1 and len(report.outcomes) == 3
    assert [o.job.labels["file"] for o in report.outcomes] == ["0.json", "1.json", "2.json"]


def test_failing_jobs_are_error_rows_and_the_run_goes_on(tmp_path, small_instances):
    jobs = [Job("solve", small_instances[0], {"method": "greedy"}),
            Job("math:sqrt", -1.0),
            Job("solve", small_instances[0], {"method": "brute-force", "max_assignments": 2}),
            Job("solve", small_instances[1], {"method": "greedy"})]
    with Store(tmp_path / "s.sqlite") as store:
        report = run_jobs(jobs, store=store, workers=2)
        assert report.errors == 2 and [o.ok for o in report.outcomes] == [True, False, False, True]
        assert report.outcomes[1].error == "ValueError: math domain error"
        assert report.outcomes[2].error.startswith("ProblemTooLargeError: brute force would enumerate")
        assert len(store) == 4
        again = run_jobs(jobs, store=store, workers=0)  # errors are answered from the store too
        assert again.computed == 0
        retried = run_jobs(jobs, store=store, workers=0, retry_errors=True)
        assert retried.computed == 2 and retried.errors == 2 and len(store) == 4


def test_a_job_that_kills_its_worker_is_the_only_error(tmp_path, small_instances):
    good = _solve_jobs(small_instances[:2], methods=("greedy", "brute-force"))
    jobs = good[:2] + [Job("os:_exit", 3)] + good[2:]
    with Store(tmp_path / "s.sqlite") as store:
        report = run_jobs(jobs, store=store, workers=2)
        assert [o.ok for o in report.outcomes] == [True, True, False, True, True]
        assert report.outcomes[2].error.startswith("the worker process died while running this job")
        # A dead worker is not a result (a signal, the OOM killer): not stored, tried again.
        assert report.failed == 1 and report.exit_status == 1 and jobs[2].key not in store
        assert len(store) == 4


def test_a_pool_that_breaks_between_submits_loses_no_job(tmp_path, small_instances, monkeypatch):
    """A worker that dies while jobs are being submitted makes the *next* submit raise
    BrokenProcessPool; that job never ran, so it is queued again, not failed (this race
    made the test above fail about one run in ten)."""
    from concurrent.futures import Future
    from concurrent.futures.process import BrokenProcessPool
    from contextlib import contextmanager

    import mgc.studies.runner as runner
    from mgc.studies.jobs import execute

    submits = []

    class BreaksOnce:
        def submit(self, fn, job):
            submits.append(job.key)
            if len(submits) == 2:
                raise BrokenProcessPool("a child process terminated abruptly")
            future = Future()
            future.set_result(execute(job))
            return future

    @contextmanager
    def fake_executor(**kwargs):
        yield BreaksOnce(), 2

    monkeypatch.setattr(runner, "open_executor", fake_executor)
    jobs = _solve_jobs(small_instances[:2], methods=("greedy", "brute-force"))
    with Store(tmp_path / "s.sqlite") as store:
        report = run_jobs(jobs, store=store, workers=2)
    assert [o.ok for o in report.outcomes] == [True] * len(jobs)
    assert submits.count(submits[1]) == 2  # the refused submit was made again


def test_bad_runner_arguments(small_instances):
    jobs = _solve_jobs(small_instances[:1], methods=("greedy",))
    with Store(":memory:") as store:
        with pytest.raises(mgc.InvalidArgumentError, match="workers"):
            run_jobs(jobs, store=store, workers=-1)
        with pytest.raises(mgc.InvalidArgumentError, match="tcp://HOST:PORT"):
            run_jobs(jobs, store=store, scheduler="127.0.0.1:1")


# ---------------------------------------------------------------------- Dask
@pytest.mark.slow
def test_dask_cluster_gives_the_same_results_as_local(dask_cluster, small_instances, tmp_path, capsys):
    jobs = _solve_jobs(small_instances) + [Job("math:sqrt", -1.0)]
    with Store(":memory:") as mem:
        local = run_jobs(jobs, store=mem, workers=0)
    with Store(tmp_path / "dask.sqlite") as store:
        remote = run_jobs(jobs, store=store, scheduler=dask_cluster["address"])
        assert remote.computed == len(jobs)
        assert _essence(remote) == _essence(local)
        assert remote.outcomes[-1].error == "ValueError: math domain error"
        workers = {o.row["worker"] for o in remote.outcomes if o.ok}
        assert len(workers) == 2  # both dask workers took jobs
        assert run_jobs(jobs, store=store, scheduler_file=dask_cluster["scheduler_file"]).from_store == len(jobs)
    # The CLI on the cluster.
    files = []
    for inst in small_instances[:2]:
        files.append(str(tmp_path / f"{inst.name}.json"))
        mgc.save(inst, files[-1])
    from mgc.cli import main

    capsys.readouterr()
    assert main(["compare", *files, "--methods", "greedy,ilp", "--store", "none", "--json",
                 "--scheduler", dask_cluster["address"]]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["computed"] == 4 and [r["ratio"] for r in doc["rows"] if r["method"] == "ilp"] == [1.0, 1.0]


def test_unreachable_scheduler_is_a_clear_error(small_instances):
    jobs = _solve_jobs(small_instances[:1], methods=("greedy",))
    with Store(":memory:") as store:
        with pytest.raises(mgc.InvalidArgumentError, match="cannot connect"):
            from mgc.studies import executors

            with executors.open_executor(scheduler="tcp://127.0.0.1:9", connect_timeout=2):
                pass  # pragma: no cover
        assert len(store) == 0 and jobs


# ---------------------------------------------------------------------- kill and resume
def _slow_files(folder, count: int):
    """Instances on which brute force takes a noticeable fraction of a second."""
    rng = np.random.default_rng(11)
    paths = []
    for i in range(count):
        q = (rng.random((6, 8, 20)) < 0.3) * rng.integers(1, 10, (6, 8, 20))
        path = folder / f"slow{i}.json"
        mgc.save(mgc.Instance.from_dense(q.astype(float), name=f"slow{i}"), path)
        paths.append(str(path))
    return paths


def _store_rows(path):
    db = sqlite3.connect(f"file:{path}?mode=ro", uri=True)
    try:
        return {r[0]: r[1:] for r in db.execute(
            "SELECT key, run_id, finished_at, record, status FROM jobs")}
    finally:
        db.close()


@pytest.mark.slow
def test_sigkill_midway_then_resume_loses_and_recomputes_nothing(tmp_path):
    files = _slow_files(tmp_path, 8)
    store_path = tmp_path / "s.sqlite"
    cmd = [sys.executable, "-m", "mgc", "compare", *files, "--methods", "greedy,brute-force",
           "--workers", "1", "--store", str(store_path), "--json", "--no-progress"]
    total = 2 * len(files)
    code = kill_when(cmd, lambda: store_path.exists() and len(_store_rows(store_path)) >= 5,
                     timeout=60)
    assert code == -signal.SIGKILL
    with Store(store_path, readonly=True) as store:
        assert store.integrity_check() == "ok"
    before = _store_rows(store_path)
    assert 5 <= len(before) < total
    assert all(status == "ok" for (_, _, _, status) in before.values())

    done = subprocess.run(cmd, capture_output=True, text=True, timeout=120, stdin=subprocess.DEVNULL)
    assert done.returncode == 0, done.stderr
    doc = json.loads(done.stdout)
    assert doc["from_store"] == len(before) and doc["computed"] == total - len(before)
    after = _store_rows(store_path)
    assert len(after) == total
    for key, values in before.items():
        assert after[key] == values  # same run, same time, same record: not recomputed
    cached = {(r["content_hash"], r["method"]) for r in doc["rows"] if r["cached"]}
    assert len(cached) == len(before)
    # The resumed results are the uninterrupted ones.
    reference = {}
    for f in files:
        inst = mgc.load(f)
        for m in ("greedy", "brute-force"):
            reference[(inst.content_hash, m)] = mgc.solve(inst, method=m).objective
    assert {(r["content_hash"], r["method"]): r["objective"] for r in doc["rows"]} == reference
