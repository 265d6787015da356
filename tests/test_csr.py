"""mgc._csr: the CSR index helpers, against their loop definitions."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from mgc._csr import concat_ranges, row_of_entries, row_positions


@given(st.lists(st.tuples(st.integers(0, 50), st.integers(0, 5)), max_size=8))
def test_concat_ranges(pairs):
    lo = [p[0] for p in pairs]
    n = [p[1] for p in pairs]
    expected = [x for a, b in pairs for x in range(a, a + b)]
    got = concat_ranges(lo, n)
    assert got.dtype == np.int64 and got.tolist() == expected


@given(st.lists(st.integers(0, 4), min_size=1, max_size=8), st.data())
def test_rows(lengths, data):
    indptr = np.concatenate([[0], np.cumsum(lengths)])
    rows = data.draw(st.lists(st.integers(0, len(lengths) - 1), max_size=6))
    assert row_positions(indptr, rows).tolist() == [
        p for r in rows for p in range(indptr[r], indptr[r + 1])]
    assert row_of_entries(indptr).tolist() == [r for r, n in enumerate(lengths) for _ in range(n)]


def test_imports_nothing_from_mgc():
    tree = ast.parse((Path(__file__).parents[1] / "mgc" / "_csr.py").read_text())
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            assert not (node.module or "").startswith("mgc")
        elif isinstance(node, ast.Import):
            assert not any(a.name.startswith("mgc") for a in node.names)


def test_instance_does_not_import_the_objective():
    # objective.py builds on instance.py; the CSR helpers both need live below them
    text = (Path(__file__).parents[1] / "mgc" / "instance.py").read_text()
    assert "mgc.objective" not in text
