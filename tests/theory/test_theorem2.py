"""Tests of mgc.theory.theorem2: code book, vectorised greedy/optimum, enumeration, tight family."""

from __future__ import annotations

import itertools
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from mgc.errors import InvalidArgumentError
from mgc.theory import theorem2 as T2


def _f(q, sigma):
    """Reference objective: sum over targets of the best chosen quality."""
    return sum(max(q[r][sigma[r]][i] for r in range(len(q))) for i in range(len(q[0][0])))


def _reference(q):
    """Plain-Python OPT, lowest-index greedy, and min/max greedy over every tie rule."""
    k, m = len(q), len(q[0])
    n = len(q[0][0])
    opt = max(_f(q, s) for s in itertools.product(range(m), repeat=k))

    def value(chosen):
        return sum(max([q[r][x][i] for r, x in chosen] + [0]) for i in range(n))

    def runs(chosen):
        used = {r for r, _ in chosen}
        if len(used) == k:
            return [value(chosen)]
        opts = [(r, x) for r in range(k) if r not in used for x in range(m)]
        vals = [value(chosen + [o]) for o in opts]
        best = max(vals)
        out = []
        for o, v in zip(opts, vals):
            if v == best:
                out += runs(chosen + [o])
        return out

    chosen = []
    for _ in range(k):
        used = {r for r, _ in chosen}
        opts = [(r, x) for r in range(k) if r not in used for x in range(m)]
        vals = [value(chosen + [o]) for o in opts]
        chosen.append(opts[vals.index(max(vals))])
    fixed = value(chosen)
    assignment = [x for _, x in sorted(chosen)]
    all_runs = runs([])
    return opt, fixed, assignment, min(all_runs), max(all_runs)


def test_code_book_round_trip_and_join():
    book = T2.CodeBook(3, (0, 1, 2))
    assert book.size == 27
    for a, b in [(0, 26), (5, 11), (13, 13)]:
        joined = np.maximum(book.vectors[a], book.vectors[b])
        assert (book.vectors[book.join[a, b]] == joined).all()
        assert book.weight[a] == book.vectors[a].sum()


def test_code_book_validates():
    with pytest.raises(InvalidArgumentError):
        T2.CodeBook(2, (0, 0, 1))
    with pytest.raises(InvalidArgumentError):
        T2.CodeBook(2, (-1, 1))


@given(st.integers(1, 3), st.integers(1, 3), st.integers(1, 3), st.integers(0, 2**32 - 1))
def test_lattice_matches_plain_python(k, m, n, seed):
    rng = np.random.default_rng(seed)
    book = T2.CodeBook(n, (0, 1, 2))
    codes = rng.integers(0, book.size, (6, k, m)).astype(book.join.dtype)
    res = T2.lattice(codes, book)
    g, a = T2.greedy(codes, book)
    o = T2.optimum(codes, book)
    for i in range(codes.shape[0]):
        q = book.vectors[codes[i]].tolist()
        opt, fixed, assignment, lo, hi = _reference(q)
        assert (res.opt[i], res.fixed[i], res.lo[i], res.hi[i]) == (opt, fixed, lo, hi)
        assert res.fixed_assignment[i].tolist() == assignment
        assert (g[i], o[i]) == (fixed, opt) and a[i].tolist() == assignment
        assert 2 * lo >= opt


@pytest.mark.parametrize("k,m,n", [(2, 2, 2), (3, 2, 1), (2, 1, 3), (3, 1, 2)])
def test_canonical_weights_cover_every_labelled_instance(k, m, n):
    book = T2.CodeBook(n, (0, 1, 2))
    total = sum(int(w.sum()) for _, w in T2.canonical_chunks(k, m, book, chunk=100))
    assert total == 3 ** (k * m * n)


def test_canonical_representatives_are_distinct_classes():
    book = T2.CodeBook(2, (0, 1, 2))
    seen = set()
    for codes, _ in T2.canonical_chunks(2, 2, book):
        for c in codes:
            key = tuple(sorted(tuple(sorted(r)) for r in c.tolist()))
            assert key not in seen
            seen.add(key)
    assert len(seen) == 1035


def test_labeled_enumeration_is_complete_and_distinct():
    book = T2.CodeBook(2, (0, 1))
    chunks = T2.labeled_chunks(2, 2, book, chunk=50)
    rows = np.concatenate([c.reshape(c.shape[0], -1) for c in chunks])
    assert rows.shape[0] == 4**4
    assert len({tuple(r) for r in rows.tolist()}) == 4**4


def test_symmetric_and_labelled_checks_agree_on_a_small_size():
    a = T2.check_size(2, 2, 2, symmetric=True)
    b = T2.check_size(2, 2, 2, symmetric=False)
    assert a.labeled == b.labeled == 3**8
    assert a.violations == b.violations == 0
    assert a.worst_any_tie == b.worst_any_tie == Fraction(1, 2)
    assert b.worst_fixed_tie == Fraction(1, 2)
    assert a.zero_opt == b.zero_opt == 1


@pytest.mark.parametrize("eps,copies", [(0.0, 1), (0.25, 2), (0.5, 3)])
def test_tight_family_shape_and_values(eps, copies):
    q = T2.tight_qualities(eps, copies)
    assert q.shape == (2 * copies, 2, 2 * copies)
    sigma_greedy = [0] * (2 * copies)
    sigma_opt = [1 if r % 2 == 0 else 0 for r in range(2 * copies)]
    assert _f(q.tolist(), sigma_greedy) == pytest.approx(copies * (1 + eps))
    assert _f(q.tolist(), sigma_opt) == pytest.approx(2 * copies)


def test_tight_family_validates():
    with pytest.raises(InvalidArgumentError, match="eps"):
        T2.tight_qualities(1.0)
    with pytest.raises(InvalidArgumentError, match="copies"):
        T2.tight_qualities(0.0, 0)


def test_tight_family_against_mgc_solvers():
    import mgc

    for eps in (0.0, 0.125):
        inst = mgc.Instance.from_dense(T2.tight_qualities(eps, 2))
        assert mgc.solve(inst, method="greedy").objective == 2 * (1 + eps)
        assert mgc.solve(inst, method="brute-force").objective == 4.0
