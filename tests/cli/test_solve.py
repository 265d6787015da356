"""The CLI: `mgc solve`, `mgc methods`, exit codes and one-line errors (run as processes)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

import mgc
from mgc.generators import generate
from mgc.result import load_result

EXAMPLE = Path(__file__).resolve().parents[2] / "instances" / "examples" / "example-8x9x50.json"


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "mgc", *args], capture_output=True, text=True,
                          timeout=120)


def test_solve_json_keys_and_values():
    p = run("solve", str(EXAMPLE), "--method", "ilp", "--json")
    assert p.returncode == 0, p.stderr
    doc = json.loads(p.stdout)  # stdout is exactly one JSON object (no solver banner)
    for key in ("method", "objective", "assignment", "upper_bound", "status", "seconds"):
        assert key in doc
    assert doc["status"] == "optimal"
    inst = mgc.load(EXAMPLE)
    assert doc["objective"] == mgc.evaluate(inst, doc["assignment"])


def test_solve_human_table_and_output_file(tmp_path):
    out = tmp_path / "r.json"
    p = run("solve", str(EXAMPLE), "-m", "greedy", "-o", str(out))
    assert p.returncode == 0, p.stderr
    assert "upper bound" in p.stdout and "approximate" in p.stdout
    result = load_result(out)
    assert result.certificate is not None


def test_solve_text_explains_its_gap_and_labels_the_assignment(capsys):
    """Issue 25: an optimum's gap reads 0 (not 1.758e-14%); a heuristic's gap says it is to
    the method's own bound; the assignment says it is counted from 0."""
    from mgc.cli import main

    assert main(["solve", str(EXAMPLE), "--method", "ilp"]) == 0
    rows = dict(line.split(None, 1) if not line.startswith("upper bound") else
                ("upper bound", line[len("upper bound"):].strip())
                for line in capsys.readouterr().out.splitlines())
    assert rows["status"] == "optimal" and rows["gap"].startswith("0: ")
    assert "counted from 0" in rows["assignment"]
    inst = mgc.load(EXAMPLE)
    shown = [int(v) for v in rows["assignment"].split("(")[0].split()]
    assert shown == list(mgc.solve(inst, method="ilp").assignment)
    assert main(["solve", str(EXAMPLE), "--method", "greedy"]) == 0
    out = capsys.readouterr().out
    gap = next(line for line in out.splitlines() if line.startswith("gap"))
    assert "%" in gap and "upper bound - objective" in gap and "method's own" in gap


def test_methods_lists_core(cli):
    code, out, _ = cli("methods", "--json")
    names = {m["name"] for m in json.loads(out)}
    assert {"greedy", "ilp", "lp", "brute-force"} <= names


@pytest.mark.parametrize("args, needle", [
    (["solve", "missing.json"], "No such file"),
    (["solve", str(EXAMPLE), "-m", "nope"], "unknown method"),
    (["solve", str(EXAMPLE), "--time-limit", "-1"], "time_limit"),
    (["solve", str(EXAMPLE), "--time-limit", "x"], "invalid float"),
    (["solve"], "required"),
    (["solve", str(EXAMPLE), "--option", "bogus"], "KEY=VALUE"),
])
def test_errors_are_one_line_exit_2(args, needle, cli):
    code, _, err = cli(*args)
    assert code == 2
    assert needle in err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_bad_file_is_one_line(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "mgc-instance", "version": 1, "n_targets": 1, "robots": [{"trajectories": [{"covers": [[0, -2]]}]}]}')
    p = run("solve", str(bad))
    assert p.returncode == 2
    assert "robots[0].trajectories[0].covers[0][1] = -2" in p.stderr
    assert len(p.stderr.strip().splitlines()) == 1
    assert p.stdout == ""


def test_help_lists_commands(cli):
    code, out, _ = cli("--help")
    assert code == 0 and "solve" in out


def test_import_is_light():
    code = "import sys, mgc; mgc.Instance; print(any(m.startswith(('cvxpy', 'highspy', 'matplotlib')) for m in sys.modules))"
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert p.stdout.strip() == "False"


# ---------------------------------------------------------------------- communication
def _geometric(tmp_path) -> Path:
    path = tmp_path / "g.json"
    mgc.save(generate("geometric", k=6, m=5, n=30, seed=3), path)
    return path


@pytest.mark.slow
def test_solve_with_a_network(tmp_path):
    from mgc.importing.networks import robot_positions
    from mgc.network import Network, load_network, save_network

    inst_path = _geometric(tmp_path)
    inst = mgc.load(inst_path)
    net = tmp_path / "net.json"
    save_network(Network.from_edges(6, [(0, 1), (1, 2), (2, 3), (3, 4), (4, 5)]), net)
    p = run("solve", str(inst_path), "-m", "distributed-greedy", "--graph", str(net), "--json")
    assert p.returncode == 0, p.stderr
    doc = json.loads(p.stdout)
    want = mgc.solve(inst, method="distributed-greedy", graph=load_network(net))
    assert doc["assignment"] == list(want.assignment) and doc["stats"]["network"]["edges"] == 5
    # --comm-range: positions recomputed from the instance's recorded scene, or given
    p = run("solve", str(inst_path), "-m", "cbba", "--comm-range", "8", "--rounds", "3", "--json")
    assert p.returncode == 0, p.stderr
    doc = json.loads(p.stdout)
    want = mgc.solve(inst, method="cbba",
                     graph=Network.from_positions(robot_positions(inst), 8, rounds=3))
    assert doc["assignment"] == list(want.assignment) and doc["stats"]["rounds"] <= 3
    csv = tmp_path / "robots.csv"
    csv.write_text("x,y\n" + "".join(f"{i},0\n" for i in range(6)))
    p = run("solve", str(inst_path), "-m", "info-greedy", "--comm-range", "1.5", "--positions",
            str(csv), "--json")
    assert p.returncode == 0, p.stderr
    assert json.loads(p.stdout)["stats"]["network"]["edges"] == 5


@pytest.mark.parametrize("extra, needle", [
    (["-m", "greedy", "--comm-range", "3"], "takes no communication graph"),
    (["-m", "cbba", "--positions", "robots.csv"], "positions are for --comm-range"),
    (["-m", "cbba", "--comm-range", "-1"], "comm_range = -1.0"),
    (["-m", "cbba", "--rounds", "-2"], "rounds = -2"),
    (["-m", "cbba", "--graph", "missing.json"], "No such file"),
    (["-m", "cbba", "--graph", "BAD", "--comm-range", "2"], "not both"),
    (["-m", "cbba", "--rounds", "2", "--option", "graph=null"], "not as an option"),
])
def test_network_errors_are_one_line_exit_2(tmp_path, extra, needle, cli, monkeypatch):
    inst_path = _geometric(tmp_path)
    bad = tmp_path / "BAD"
    bad.write_text('{"format": "mgc-network", "version": 1, "robots": 6, "edges": [[0, 0]]}')
    monkeypatch.chdir(tmp_path)
    code, _, err = cli("solve", str(inst_path), *extra)
    assert code == 2, err
    assert needle in err
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_bad_network_file_names_the_file(tmp_path):
    inst_path = _geometric(tmp_path)
    bad = tmp_path / "bad.json"
    bad.write_text('{"format": "mgc-network", "version": 1, "robots": 6, "edges": [[0, 0]]}')
    p = run("solve", str(inst_path), "-m", "cbba", "--graph", str(bad))
    assert p.returncode == 2 and str(bad) in p.stderr and "edges[0]" in p.stderr


def test_verify_one_verdict_per_claim_and_one_final_line(tmp_path, capsys):
    """Issue 25: a tampered bound printed FAIL, then PASS "bound proven", then FAILED; now each
    claim of the result has one verdict, and the last line is the one verdict of the run."""
    from mgc.cli import main

    good = tmp_path / "r.json"
    assert main(["solve", str(EXAMPLE), "--method", "greedy", "-o", str(good)]) == 0
    doc = json.loads(good.read_text())
    doc.update(upper_bound=doc["objective"] * 0.99, gap=0.0, status="optimal")
    bad = tmp_path / "bad.json"
    bad.write_text(json.dumps(doc))
    capsys.readouterr()
    assert main(["verify", str(bad), str(EXAMPLE)]) == 1
    lines = capsys.readouterr().out.rstrip().splitlines()[2:]  # after the two header lines
    verdicts = [line.split()[0] for line in lines[:-1]]
    assert verdicts.count("FAIL") >= 1 and set(verdicts) <= {"PASS", "FAIL", "SKIP"}
    claims = [line.split(":")[0] for line in lines[:-1]]
    assert len(claims) == len(set(claims))  # one line per claim
    bound_line = next(line for line in lines if "upper bound" in line)
    assert bound_line.startswith("FAIL")
    assert lines[-1].startswith("verification FAILED: bound not verified")
