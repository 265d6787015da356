"""``mgc compare`` and mgc.studies.comparison: ratios, best known values, outputs."""

from __future__ import annotations

import csv
import os
import io
import json

import pytest

import mgc
from mgc.cli import main
from mgc.errors import FormatError
from mgc.studies import Store, compare
from mgc.studies.comparison import load_solutions


def _trap(tmp_path):
    """Greedy 1 (tie broken towards robot A's first trajectory), OPT = LP = 2."""
    inst = mgc.Instance.from_covers([[{0: 1.0}, {1: 1.0}], [{0: 1.0}]], n_targets=2, name="trap")
    path = tmp_path / "trap.json"
    mgc.save(inst, path)
    return inst, path


def test_ratios_to_the_best_found(tmp_path):
    inst, path = _trap(tmp_path)
    with Store(":memory:") as store:
        report = compare([path], "greedy,ilp,lp", store=store, workers=0)
    rows = {r["method"]: r for r in report.rows}
    assert rows["greedy"]["objective"] == 1.0 and rows["greedy"]["ratio"] == 0.5
    # (this trap is in the instance library, matched by content hash: its proven optimum 2)
    assert rows["ilp"]["ratio"] == 1.0 and rows["ilp"]["best_known"] == 2.0
    assert rows["lp"]["objective"] is None and rows["lp"]["ratio"] is None
    assert rows["lp"]["bound_ratio"] == pytest.approx(1.0)
    assert rows["greedy"]["bound_ratio"] >= 1.0
    assert report.inconsistencies == [] and report.computed == 3


@pytest.mark.parametrize("style", ["hash-list", "hash-map", "library"])
def test_a_named_solutions_file_is_read_by_content_hash(tmp_path, style):
    inst, path = _trap(tmp_path)
    if style == "hash-list":
        doc = {"instances": [{"content_hash": inst.content_hash, "value": 2.0, "status": "optimal"}]}
    elif style == "hash-map":
        doc = {"solutions": {"whatever": {"hash": inst.content_hash, "opt": 2.0, "tag": "optimal"}}}
    else:
        doc = {"format": "mgc-solutions", "version": 1, "instances": [
            {"content_hash": inst.content_hash, "file": "elsewhere/renamed.json",
             "optimum": {"value": 2.0, "tag": "opt"}}]}
    sols = tmp_path / "named.json"
    sols.write_text(json.dumps(doc))
    with Store(":memory:") as store:
        report = compare([path], ["greedy"], store=store, workers=0, solutions=sols)
    row = report.rows[0]
    assert row["best_known"] == 2.0 and row["best_source"] == "solutions (optimal)"
    assert row["ratio"] == 0.5


def test_a_planted_solutions_file_or_a_file_name_match_is_never_used(tmp_path):
    """Issue 11: a solutions.json in a parent folder, or an entry naming the file, rated a
    proven optimum 0.0101; only a named file or the library's own, by content hash, count."""
    inst = mgc.Instance.from_covers([[{0: 3.25}, {1: 1.5}], [{0: 3.25}]], n_targets=2)
    path = tmp_path / "trap.json"
    mgc.save(inst, path)
    planted = {"instances": [{"file": "trap.json", "objective": 198.0, "status": "optimal"},
                             {"content_hash": "0" * 64, "file": "trap.json", "value": 99.0}],
               "solutions": {"trap.json": {"opt": 198.0, "tag": "optimal"}}}
    (tmp_path / "solutions.json").write_text(json.dumps(planted))
    with Store(":memory:") as store:
        row = compare([path], ["ilp"], store=store, workers=0).rows[0]
        assert row["best_source"] == "run" and row["ratio"] == 1.0
        named = compare([path], ["ilp"], store=store, workers=0,
                        solutions=tmp_path / "solutions.json").rows[0]
    assert named["best_source"] == "run" and named["ratio"] == 1.0


def test_the_instance_library_is_used_when_present():
    from pathlib import Path

    root = Path(__file__).resolve().parents[2] / "instances"
    trap = root / "adversarial" / "weighted-trap-eps0.1.json"
    assert (root / "solutions.json").exists() and trap.exists(), "the instance library is missing"
    with Store(":memory:") as store:
        row = compare([trap], ["greedy"], store=store, workers=0).rows[0]
    assert row["best_source"] == "solutions (optimal)" and row["best_known"] == pytest.approx(2.0)
    assert row["ratio"] == pytest.approx(0.55)


def test_a_wrong_proven_optimum_is_an_error_naming_the_file_and_the_entry(tmp_path):
    inst, path = _trap(tmp_path)
    sols = tmp_path / "elsewhere.json"
    sols.write_text(json.dumps({"instances": {"trap.json": {"value": 1.5, "status": "optimal",
                                                            "content_hash": inst.content_hash}}}))
    with Store(":memory:") as store:
        with pytest.raises(FormatError, match=r"elsewhere.json: instances\[trap.json\] .*claims "
                           r"the optimum 1.5, but ilp .* found an assignment worth 2"):
            compare([path], ["ilp"], store=store, workers=0, solutions=sols)
    assert load_solutions(sols).lookup(path, inst.content_hash)["value"] == 1.5


@pytest.mark.parametrize("entry, why", [
    ({"value": 100, "status": "optimal"}, r"claims the optimum 100, but (greedy|lp) .* proved OPT <= 2"),
    ({"value": 100, "status": "best_known"}, r"claims the best-known value 100, but (greedy|lp) .* proved"),
    ({"optimum": {"value": 0.25, "tag": "best", "bound": 0.5}}, r"claims OPT <= 0.5, but greedy"),
])
def test_a_claim_above_the_runs_bound_or_below_its_value_is_refused(tmp_path, entry, why):
    """Issue 20: a claimed OPT = 100 where the run just proved OPT <= 2 is not a ratio of 0.02."""
    inst, path = _trap(tmp_path)
    sols = tmp_path / "s.json"
    sols.write_text(json.dumps({"instances": [{"content_hash": "other", "value": 1},
                                              {"content_hash": inst.content_hash, **entry}]}))
    with Store(":memory:") as store:
        with pytest.raises(FormatError, match=r"s.json: instances\[1\] \(content hash"):
            compare([path], ["greedy", "lp"], store=store, workers=0, solutions=sols)
        with pytest.raises(FormatError, match=why):
            compare([path], ["greedy", "lp"], store=store, workers=0, solutions=sols)


def test_a_library_named_by_mgc_instances_is_checked_too(tmp_path, monkeypatch):
    inst, path = _trap(tmp_path)
    lib = tmp_path / "lib"
    lib.mkdir()
    (lib / "solutions.json").write_text(json.dumps({"instances": [
        {"content_hash": inst.content_hash, "optimum": {"value": 100.0, "tag": "opt"}}]}))
    monkeypatch.setenv("MGC_INSTANCES", str(lib))
    with Store(":memory:") as store:
        with pytest.raises(FormatError, match=r"lib/solutions.json: instances\[0\]"):
            compare([path], ["lp"], store=store, workers=0)


def test_cli_compare_outputs(tmp_path, instance_files, capsys):
    store = tmp_path / "s.sqlite"
    base = ["compare", *map(str, instance_files), "--methods", "greedy,brute-force",
            "--store", str(store), "--workers", "0", "--no-progress"]
    assert main(base) == 0
    human = capsys.readouterr().out
    assert "ratio" in human and "8 jobs: 8 computed, 0 from the store, 0 errors" in human
    assert main(base + ["--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["from_store"] == 8 and len(doc["rows"]) == 8
    for r in doc["rows"]:
        assert r["cached"] and 0.5 <= r["ratio"] <= 1.0 and r["seconds"] >= 0
        if r["method"] == "brute-force":
            assert r["ratio"] == 1.0 and r["bound"] == r["objective"]
    assert main(base + ["--csv", "--table", str(tmp_path / "t.csv")]) == 0
    rows = list(csv.DictReader(io.StringIO(capsys.readouterr().out)))
    assert [r["method"] for r in rows] == ["greedy", "brute-force"] * 4
    assert (tmp_path / "t.csv").read_text().splitlines()[0].startswith("instance,file,content_hash")


@pytest.mark.parametrize("args, message", [
    (["--methods", "greedy,nope"], "unknown method"),
    (["--methods", ","], "name at least one method"),
    (["--workers", "-2"], "workers"),
    (["--option", "greedy"], "METHOD:KEY=VALUE"),
    (["--option", "ilp:bogus=1"], "options"),
    (["--scheduler", "nowhere"], "tcp://HOST:PORT"),
    (["--time-limit", "-1"], "time_limit"),
])
def test_cli_bad_arguments_exit_2(instance_files, args, message, capsys):
    assert main(["compare", str(instance_files[0]), "--store", "none", "-j", "0", *args]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_cli_bad_files_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.json"
    bad.write_text("{")
    assert main(["compare", str(bad), "--store", "none"]) == 2
    assert "bad.json" in capsys.readouterr().err
    assert main(["compare", str(tmp_path / "missing.json"), "--store", "none"]) == 2


def test_cli_method_options_reach_the_solver(instance_files, capsys):
    # A job that failed makes the run exit 1 (its row says why).
    assert main(["compare", str(instance_files[0]), "--methods", "brute-force", "--store", "none",
                 "-j", "0", "--json", "--option", "brute-force:max_assignments=2"]) == 1
    row = json.loads(capsys.readouterr().out)["rows"][0]
    assert row["status"] == "error" and "ProblemTooLargeError" in row["error"]


def test_a_methods_version_is_part_of_the_stored_key(tmp_path, monkeypatch):
    from mgc.solvers import registry

    monkeypatch.setattr(registry, "_REGISTERED", {})
    _, path = _trap(tmp_path)

    def second(instance):
        return [1, 0]

    with Store(":memory:") as store:
        mgc.register_method("second", second, version="1")
        assert compare([path], "second", store=store, workers=0).computed == 1
        assert compare([path], "second", store=store, workers=0).from_store == 1
        mgc.register_method("second", second, version="2", replace=True)
        again = compare([path], "second", store=store, workers=0)
        assert again.computed == 1 and again.rows[0]["objective"] == 2.0


# ---------------------------------------------------------------------- issue 10 item 3
def test_a_directory_expands_to_its_instance_files_in_path_order(tmp_path, small_instances):
    """Files of the same instance name stay apart (a file column); other mgc documents in the
    folder are skipped, not fatal; the order is the paths', not the file system's."""
    from mgc.studies.comparison import instance_files

    folder = tmp_path / "lib"
    (folder / "sub").mkdir(parents=True)
    names = ["z.json", "a.json.gz", "sub/m.json"]
    for inst, name in zip(small_instances, names):
        mgc.save(mgc.Instance.from_csr(inst.indptr, inst.indices, inst.data, inst.offsets,
                                       inst.n_targets, name="same-name"), folder / name)
    (folder / "solutions.json").write_text(json.dumps({"format": "mgc-solutions", "version": 1,
                                                       "instances": []}))
    (folder / "notes.txt").write_text("not an instance")
    os.mkfifo(folder / "pipe.json")  # not a regular file: never opened
    listed = [p.relative_to(folder).as_posix() for p, _ in instance_files([folder])]
    assert listed == ["a.json.gz", "solutions.json", "sub/m.json", "z.json"]
    # a file named again, or inside a directory also given, is listed once
    assert len(instance_files([folder / "z.json", folder, folder / "z.json"])) == 4
    with Store(":memory:") as store:
        report = compare([folder], "greedy", store=store, workers=0)
    assert [r["file"] for r in report.rows] == [str(folder / n) for n in
                                                ("a.json.gz", "sub/m.json", "z.json")]
    assert {r["instance"] for r in report.rows} == {"same-name"}
    assert report.skipped == [str(folder / "solutions.json")]


def test_a_directory_without_instances_is_a_clear_error(tmp_path, capsys):
    empty = tmp_path / "empty"
    empty.mkdir()
    (empty / "readme.txt").write_text("x")
    assert main(["compare", str(empty), "--store", "none", "-j", "0"]) == 2
    err = capsys.readouterr().err
    assert "empty" in err and "directory without instance files" in err and err.count("\n") == 1
    only = tmp_path / "only"
    only.mkdir()
    (only / "solutions.json").write_text('{"format": "mgc-solutions", "version": 1}')
    assert main(["compare", str(only), "--store", "none", "-j", "0"]) == 2
    assert "no instance files: every file" in capsys.readouterr().err
    # a non-instance file named explicitly is an error, not skipped
    assert main(["compare", str(only / "solutions.json"), "--store", "none", "-j", "0"]) == 2
    assert "expected 'mgc-instance'" in capsys.readouterr().err


def test_summary_per_method(tmp_path):
    inst, path = _trap(tmp_path)
    other = tmp_path / "other.json"
    mgc.save(mgc.Instance.from_covers([[{0: 1.0}], [{1: 3.0}]], n_targets=2, name="trap"), other)
    with Store(":memory:") as store:
        report = compare([path, other], "greedy,ilp,lp", store=store, workers=0)
    summary = {s["method"]: s for s in report.summary}
    g = summary["greedy"]
    # greedy: 1/2 on the trap, 4/4 on the other
    assert (g["jobs"], g["rated"], g["at_best"], g["errors"]) == (2, 2, 1, 0)
    assert g["mean_ratio"] == 0.75 and g["median_ratio"] == 0.75 and g["worst_ratio"] == 0.5
    assert g["worst_file"] == str(path)
    assert g["mean_seconds"] == pytest.approx(sum(r["seconds"] for r in report.rows
                                                  if r["method"] == "greedy") / 2)
    assert summary["ilp"]["worst_ratio"] == 1.0 and summary["ilp"]["worst_file"] is None
    assert summary["lp"]["rated"] == 0 and summary["lp"]["mean_ratio"] is None
    assert summary["lp"]["mean_seconds"] is not None


@pytest.mark.slow
def test_cli_summary_file_column_json_and_plot(tmp_path, instance_files, capsys):
    pdf = tmp_path / "cmp.pdf"
    argv = ["compare", str(instance_files[0].parent), "--methods", "greedy,ilp", "--store",
            "none", "-j", "0", "--no-progress", "--plot", str(pdf)]
    assert main(argv) == 0
    out = capsys.readouterr().out
    lines = out.splitlines()
    assert lines[0].split()[:3] == ["file", "instance", "method"]
    assert all(str(p) in out for p in instance_files)
    head = next(i for i, ln in enumerate(lines) if ln.startswith("method"))
    assert lines[head].split()[:4] == ["method", "jobs", "errors", "mean"]
    assert lines[head + 1].split()[:3] == ["greedy", "4", "0"]
    assert pdf.read_bytes().startswith(b"%PDF")
    svg = tmp_path / "cmp.svg"
    assert main(argv[:-1] + [str(svg), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert [s["method"] for s in doc["summary"]] == ["greedy", "ilp"]
    assert doc["summary"][1]["mean_ratio"] == 1.0 and doc["plot"] == str(svg)
    assert svg.read_text().lstrip().startswith("<?xml")
    png = tmp_path / "cmp.png"
    assert main(argv[:-1] + [str(png), "--dpi", "50"]) == 0
    capsys.readouterr()
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("args, message", [
    (["--plot", "{d}/cmp.bmp"], "the extension must be one of"),
    (["--plot", "{d}/no/such/cmp.png"], "does not exist"),
    (["--plot", "{d}/cmp.png", "--dpi", "0"], "dpi"),
    (["--dpi", "100"], "applies only with --plot"),
])
def test_cli_bad_plot_arguments_exit_2_before_any_solve(tmp_path, instance_files, args, message,
                                                        capsys, monkeypatch):
    import mgc.studies.comparison as comparison

    monkeypatch.setattr(comparison, "compare", lambda *a, **k: pytest.fail("solved"))
    argv = ["compare", str(instance_files[0]), "--store", "none", "-j", "0",
            *[a.format(d=tmp_path) for a in args]]
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1


def test_plot_draws_methods_without_objectives_and_errors(tmp_path):
    from mgc.studies.comparison import plot

    rows = [{"method": "greedy", "status": "approximate", "ratio": 0.8, "seconds": 0.0,
             "file": "a"},
            {"method": "lp", "status": "relaxation", "ratio": None, "seconds": 0.1, "file": "a"},
            {"method": "ilp", "status": "error", "ratio": None, "seconds": None, "file": "a"}]
    out = plot(rows, tmp_path / "p.svg", title="three methods")
    text = out.read_text()
    assert "three methods" in text and "no objective" in text and "1 errors" in text
