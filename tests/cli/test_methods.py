"""``mgc methods``: the listing, --json and --markdown all come from the method records."""

from __future__ import annotations

import json

from mgc.cli import main
from mgc.solvers import method_info, methods
from mgc.solvers.registry import methods_table


def test_listing_names_every_method_with_its_guarantee(capsys):
    assert main(["methods"]) == 0
    out = capsys.readouterr().out
    for name in methods():
        assert f"{name}  ({method_info(name).kind}" in out
    assert "guarantee: objective >= OPT / 2" in out and "--option engine=" in out


def test_json_is_the_records(capsys):
    assert main(["methods", "--json"]) == 0
    docs = json.loads(capsys.readouterr().out)
    assert [d["name"] for d in docs] == methods()
    assert docs == [method_info(m).describe() for m in methods()]
    ilp = next(d for d in docs if d["name"] == "ilp")
    assert ilp["time_limit"] is True and ilp["guarantee"]["ratio"] == "1"
    assert {"name": "formulation", "type": "str", "default": "auto",
            "choices": ["auto", "assignment", "threshold"]}.items() <= ilp["options"][0].items()


def test_markdown_is_the_readme_table(capsys):
    assert main(["methods", "--markdown"]) == 0
    assert capsys.readouterr().out.strip() == methods_table()
