"""``mgc search``: sampling and exact searches, files, errors, exit status on a violation."""

from __future__ import annotations

import json

import pytest

import mgc
from mgc.cli import main
from mgc.search import Objective


@pytest.mark.slow
def test_cli_search(tmp_path, capsys):
    out = tmp_path / "cx"
    assert main(["search", "--sizes", "2x2x2", "--ratio", "greedy/opt,opt/lp", "--solves", "300",
                 "--output-dir", str(out), "--json", "--no-progress"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert [s["objective"] for s in doc["searches"]] == ["greedy/opt", "opt/lp"]
    assert doc["violations"] == []
    saved = sorted(p.name for p in out.iterdir())
    assert saved == ["greedy-opt-integer-k2m2n2.json", "opt-lp-integer-k2m2n2.json"]
    inst = mgc.load(out / saved[0])
    ratio = mgc.solve(inst, method="greedy").objective / mgc.solve(inst, method="ilp").objective
    assert ratio == doc["searches"][0]["shrunk_ratio"] == inst.meta["ratio"] >= 0.5
    one = tmp_path / "one.json"
    assert main(["search", "--sizes", "2x2x2", "--solves", "300", "-o", str(one), "--no-progress"]) == 0
    assert mgc.load(one) == inst  # reproducible: the same bytes' instance for the same seed
    assert main(["search", "--sizes", "2x2x2,2x2x3", "-o", str(one), "--no-progress"]) == 2
    assert main(["search", "--sizes", "2x2x2", "--solves", "100", "--no-progress"]) == 0
    assert "verified" in capsys.readouterr().out


@pytest.mark.slow
def test_cli_search_exact(tmp_path, capsys):
    out = tmp_path / "lp.json"
    assert main(["search", "--exact", "--sizes", "2x2x4", "--ratio", "opt/lp", "--levels", "1",
                 "--no-progress", "-o", str(out)]) == 0
    text = capsys.readouterr().out
    assert "infimum" in text and "exhaustive" in text and "0.750000" in text
    inst = mgc.load(out)
    assert inst.meta["exact"]["proof"] == "guarantee" and inst.meta["ratio"] == 0.75
    assert main(["search", "--exact", "--sizes", "2x2x2", "--ratio", "local-search/opt",
                 "--json", "--no-progress"]) == 0
    rec = json.loads(capsys.readouterr().out)["searches"][0]
    assert rec["exact"]["proof"] == "guarantee" and rec["shrunk_ratio"] == 0.5


@pytest.mark.parametrize("args, message", [
    (["--sizes", "2x2"], "KxMxN"), (["--sizes", "0x2x2"], "k"),
    (["--ratio", "bogus"], "unknown method"), (["--density", "2"], "density"),
    (["--quality", "bad"], "quality"), (["--max-structures", "5"], "needs --exact"),
    (["--exact", "--ratio", "best/opt"], "no exact adversary"),
])
def test_cli_search_bad_arguments(args, message, capsys):
    assert main(["search", "--solves", "10", "--no-progress", *args]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


@pytest.mark.slow
def test_cli_search_exits_1_on_a_guarantee_violation(monkeypatch, capsys):
    # Pretend the guarantee were 0.9: the trap (0.5) then violates it, as a greedy bug would.
    monkeypatch.setattr(Objective, "guarantee", lambda self, k: (0.9, "a stricter claim"))
    assert main(["search", "--sizes", "2x2x2", "--solves", "2000", "--no-progress", "--json"]) == 1
    captured = capsys.readouterr()
    assert "SOLVER BUG" in captured.err and json.loads(captured.out)["violations"]


def _failing_second(module, name, exc):
    real = getattr(module, name)
    calls = []

    def fails(*args, **kwargs):
        calls.append(args)
        if len(calls) == 2:
            raise exc
        return real(*args, **kwargs)

    return fails


def test_cli_search_interrupted_keeps_the_finished_searches(tmp_path, monkeypatch, capsys):
    """Issue 11 item 3: Ctrl-C during the second search saves and prints the first."""
    import mgc.search as search_module

    monkeypatch.setattr(search_module, "search",
                        _failing_second(search_module, "search", KeyboardInterrupt()))
    out = tmp_path / "cx"
    code = main(["search", "--sizes", "2x2x2,2x2x3", "--solves", "200", "--output-dir", str(out),
                 "--no-progress"])
    captured = capsys.readouterr()
    assert code == 130
    assert "2x2x2" in captured.out and "2x2x3" not in captured.out
    assert "1 of 2 searches finished" in captured.err and str(out) in captured.err
    assert [p.name for p in out.iterdir()] == ["greedy-opt-integer-k2m2n2.json"]


def test_cli_search_jobs_interrupted_keeps_the_finished_searches(tmp_path, monkeypatch, capsys):
    """The same through the study runner (``--store``): finished jobs come back as they end."""
    import mgc.studies.runner as runner

    real = runner.run_jobs

    def run_then_interrupt(jobs, **kwargs):
        jobs = list(jobs)
        real(jobs[:1], **kwargs)  # the first job finishes and is reported ...
        raise KeyboardInterrupt   # ... then the run is interrupted

    monkeypatch.setattr(runner, "run_jobs", run_then_interrupt)
    code = main(["search", "--sizes", "2x2x2,2x2x3", "--solves", "200", "--workers", "0",
                 "--store", str(tmp_path / "s.sqlite"), "--no-progress"])
    captured = capsys.readouterr()
    assert code == 130
    assert "2x2x2" in captured.out and "2x2x3" not in captured.out
    assert "1 of 2 searches finished, printed above" in captured.err


@pytest.mark.parametrize("exc", [mgc.SolverError("HiGHS gave up"), MemoryError()])
def test_cli_search_a_failed_search_exits_1_after_the_others(tmp_path, monkeypatch, capsys, exc):
    """Issue 20: any failed job makes search exit 1, after writing what finished."""
    import mgc.search as search_module

    monkeypatch.setattr(search_module, "search", _failing_second(search_module, "search", exc))
    out = tmp_path / "cx"
    code = main(["search", "--sizes", "2x2x2,2x2x3,2x2x4", "--solves", "200", "--output-dir", str(out),
                 "--no-progress"])
    captured = capsys.readouterr()
    assert code == 1
    assert "2x2x2" in captured.out and "2x2x4" in captured.out and "2x2x3 " not in captured.out
    assert captured.err.count("\n") == 1 and "2x2x3 greedy/opt" in captured.err
    assert len(list(out.iterdir())) == 2


def test_cli_search_jobs_a_failed_job_exits_1_after_the_others(tmp_path, monkeypatch, capsys):
    import mgc.search.driver as driver

    monkeypatch.setattr(driver, "search", _failing_second(driver, "search",
                                                          mgc.SolverError("broken")))
    code = main(["search", "--sizes", "2x2x2,2x2x3,2x2x4", "--solves", "200", "--workers", "0",
                 "--store", str(tmp_path / "s.sqlite"), "--no-progress", "--json"])
    captured = capsys.readouterr()
    assert code == 1 and len(json.loads(captured.out)["searches"]) == 2
    assert "2x2x3 greedy/opt: SolverError: broken" in captured.err


def test_cli_search_stored_searches_are_checked(tmp_path, capsys):
    import sqlite3

    store = tmp_path / "s.sqlite"
    argv = ["search", "--sizes", "2x2x2", "--solves", "200", "--workers", "0", "--store",
            str(store), "--no-progress", "--json"]
    assert main(argv) == 0
    first = json.loads(capsys.readouterr().out)["searches"][0]
    db = sqlite3.connect(store)
    record = json.loads(db.execute("SELECT record FROM jobs").fetchone()[0])
    record["shrunk_ratio"] = record["ratio"] = 0.25  # a worse ratio than the instance has
    db.execute("UPDATE jobs SET record = ?", (json.dumps(record),))
    db.commit()
    db.close()
    assert main(argv) == 0
    captured = capsys.readouterr()
    assert json.loads(captured.out)["searches"][0]["ratio"] == first["ratio"]
    assert "stored result rejected" in captured.err
