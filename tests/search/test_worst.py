"""The worst-case table: values, statuses, instances."""

from __future__ import annotations

import pytest

from mgc.errors import InvalidArgumentError
from mgc.search import verify_ratio, worst_table
from mgc.search.worst import WorstRow, format_rows, objective_of


def test_worst_table_small():
    rows = worst_table([(2, 2, 2), (2, 2, 4)], ["greedy", "lp"], levels=1)
    cells = {(r.sizes, r.method): r for r in rows}
    g = cells[((2, 2, 2), "greedy")]
    assert g.ratio == 0.5 and g.attained and g.status == "proven (guarantee)" and g.guarantee == 0.5
    assert verify_ratio(g.instance, "greedy/opt").ratio == 0.5
    one = cells[((2, 2, 2), "lp")]
    assert one.ratio == 1.0 and one.status == "proven (exhaustive)" and one.instance is None
    gap = cells[((2, 2, 4), "lp")]
    assert gap.ratio == pytest.approx(0.75) and gap.objective == "opt/lp" and gap.instance_sizes == [2, 2, 4]
    text = format_rows(rows)
    assert "proven (guarantee)" in text and text.count("\n") == len(rows)
    md = format_rows(rows, markdown=True)
    assert md.startswith("| size |") and md.count("\n") == len(rows) + 1


def test_approached_values_are_shown_as_such():
    row = WorstRow(sizes=(2, 2, 4), method="lp-round", objective="lp-round/opt", levels=1,
                   ratio=0.750094, infimum=0.75, attained=False, status="proven (guarantee)",
                   guarantee=0.75, instance=None, instance_sizes=[2, 2, 4], structures=1,
                   lp_solves=2, seconds=0.5, violation=None)
    text = format_rows([row])
    assert "0.750000 (approached; instance 0.750094)" in text and "no (supremum)" in text
    assert row.to_dict()["attained"] is False


def test_methods_are_checked():
    assert objective_of("lp-cvxpy") == "opt/lp-cvxpy" and objective_of("greedy") == "greedy/opt"
    with pytest.raises(InvalidArgumentError):
        worst_table([(2, 2, 2)], ["best"])
