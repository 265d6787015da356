"""``mgc worst``: the table, JSON, saved instances, errors."""

from __future__ import annotations

import json

import mgc
from mgc.cli import main


def test_cli_worst(tmp_path, capsys):
    assert main(["worst", "--sizes", "2x2x2", "--methods", "greedy,local-search", "--levels", "1",
                 "--output-dir", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "greedy/opt" in out and "local-search/opt" in out and "proven (guarantee)" in out
    saved = sorted(p.name for p in tmp_path.iterdir())
    assert saved == ["greedy-opt-exact-l1-k2m2n2.json", "local-search-opt-exact-l1-k2m2n2.json"]
    assert mgc.load(tmp_path / saved[0]).meta["exact"]["proof"] == "guarantee"
    assert main(["worst", "--sizes", "2x2x2", "--methods", "lp", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["rows"][0]["ratio"] == 1.0 and doc["rows"][0]["status"] == "proven (exhaustive)"


def test_cli_worst_bad_arguments(capsys):
    assert main(["worst", "--methods", "best"]) == 2
    assert "no exact adversary" in capsys.readouterr().err
    assert main(["worst", "--sizes", "2x2"]) == 2


def test_cli_worst_a_failed_cell_exits_1_after_the_others(tmp_path, monkeypatch, capsys):
    """Issue 20: any failed job makes worst exit 1, after printing what finished."""
    import mgc.search.worst as worst

    real = worst.search

    def fails_for_local_search(k, m, n, **kwargs):
        if kwargs.get("objective") == "local-search/opt":
            raise mgc.SolverError("the adversary's LP failed")
        return real(k, m, n, **kwargs)

    monkeypatch.setattr(worst, "search", fails_for_local_search)
    code = main(["worst", "--sizes", "2x2x2", "--methods", "greedy,local-search", "--levels", "1",
                 "--json"])
    captured = capsys.readouterr()
    assert code == 1 and [r["method"] for r in json.loads(captured.out)["rows"]] == ["greedy"]
    assert captured.err.strip() == ("mgc worst: error: 2x2x2 local-search: SolverError: the "
                                    "adversary's LP failed")


def test_cli_worst_graphs(tmp_path, capsys):
    assert main(["worst", "--methods", "info-greedy", "--graphs", "star-in,empty", "--sizes", "3x2x3",
                 "--levels", "1", "--solves", "300", "--output-dir", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "0>2 1>2" in out and "(none)" in out and "proven (guarantee)" in out
    assert len(list(tmp_path.iterdir())) == 2
    assert main(["worst", "--graphs", "complete", "--sizes", "2x2x2", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    row = doc["rows"][0]
    assert row["ratio"] == 0.5 == row["bound"] and row["status"] == "proven (guarantee)"
    assert row["graph"]["format"] == "mgc-network" and doc["violations"] == []
    assert main(["worst", "--graphs", "all", "--methods", "greedy"]) == 2
    assert "info-greedy only" in capsys.readouterr().err
    assert main(["worst", "--graphs", "ring", "--sizes", "2x2x2"]) == 2
