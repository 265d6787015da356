"""Theorem 2 made checkable: greedy and the optimum on every small weighted-MGC instance.

Theorem 2 (Tokekar, Isler and Franchi; proof in ``proofs/theorem2_greedy_half.md``): Algorithm 1
(greedy) returns an assignment ``G`` with ``f(G) >= OPT / 2`` for weighted Maximum Group
Coverage, exactly (no epsilon) when every greedy step is an exact maximum, whatever the tie
rule. This module evaluates that claim on *all* instances of a given size, vectorised:

* a trajectory's qualities over ``n`` targets, each from a finite set ``values``, are one integer
  *code*; :class:`CodeBook` tabulates the code of the element-wise maximum of two codes and each
  code's total, so coverage values are table look-ups on integer arrays (exact arithmetic);
* :func:`optimum` tries every assignment; :func:`greedy` is Algorithm 1 with ties broken by
  lowest robot index, then lowest trajectory index (the rule of ``mgc.solve(method="greedy")``);
  :func:`greedy_range` gives the smallest and largest value over **every** tie-breaking;
* :func:`canonical_chunks` enumerates one representative per class under permuting robots and
  permuting trajectories within a robot, with the number of labelled instances it stands for;
  ``OPT`` and the every-tie-break minimum are invariant under those permutations, so checking
  ``2 min-greedy >= OPT`` on representatives checks it on every labelled instance, for every
  tie rule. :func:`labeled_chunks` enumerates labelled instances one by one instead;
* :func:`tight_qualities` is the family showing 1/2 cannot be improved.

References: M. L. Fisher, G. L. Nemhauser and L. A. Wolsey, "An analysis of approximations for
maximizing submodular set functions—II", Math. Programming Study 8 (1978) 73–87,
doi:10.1007/BFb0121195; C. Chekuri and A. Kumar, "Maximum coverage problem with group budget
constraints and applications", APPROX 2004, LNCS 3122, 72–83, doi:10.1007/978-3-540-27821-4_7.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterator, Sequence
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import numpy as np
from numpy.typing import NDArray

from mgc.errors import InvalidArgumentError

__all__ = [
    "CodeBook",
    "optimum",
    "greedy",
    "greedy_range",
    "lattice",
    "LatticeValues",
    "labeled_chunks",
    "canonical_chunks",
    "SizeReport",
    "check_size",
    "tight_qualities",
]


class CodeBook:
    """Integer codes for quality vectors over ``n`` targets with entries in ``values``.

    ``vectors[c]`` is the vector of code ``c`` (digit ``i`` in base ``len(values)`` is target
    ``i``); ``join[a, b]`` the code of the element-wise maximum; ``weight[c]`` its total quality.
    """

    def __init__(self, n: int, values: Sequence[int] = (0, 1, 2)):
        vals = sorted(int(v) for v in values)
        if n < 1 or not vals or vals[0] < 0 or len(set(vals)) != len(vals):
            raise InvalidArgumentError("values", values, "must be distinct integers >= 0, n >= 1")
        self.n = int(n)
        self.values = tuple(vals)
        base = len(vals)
        self.size = base**n
        digits = np.array(list(itertools.product(range(base), repeat=n)))[:, ::-1]  # (C, n)
        self.digits = digits
        self.vectors = np.asarray(vals)[digits]
        total = self.vectors.sum(axis=1)
        self.weight = total.astype(np.int16 if total.max() * 2 < 2**15 else np.int64)
        joined = np.maximum(digits[:, None, :], digits[None, :, :])
        dtype = np.uint8 if self.size <= 256 else np.int32
        self.join = (joined * base ** np.arange(n)).sum(axis=2).astype(dtype)

    def decode(self, codes: NDArray) -> NDArray[np.float64]:
        """Qualities ``(..., n)`` of an array of codes."""
        return self.vectors[np.asarray(codes)].astype(float)


def optimum(codes: NDArray, book: CodeBook) -> NDArray[np.int64]:
    """``OPT`` of each instance: ``codes`` has shape ``(N, k, m)``; every assignment is tried."""
    N, k, m = codes.shape
    best = np.zeros(N, dtype=np.int64)
    for sigma in itertools.product(range(m), repeat=k):
        cov = codes[:, 0, sigma[0]]
        for r in range(1, k):
            cov = book.join[cov, codes[:, r, sigma[r]]]
        np.maximum(best, book.weight[cov], out=best)
    return best


def greedy(codes: NDArray, book: CodeBook) -> tuple[NDArray[np.int64], NDArray[np.int64]]:
    """Algorithm 1, ties to the lowest robot index then lowest trajectory index.

    Returns ``(values, assignment)`` with ``assignment`` of shape ``(N, k)``.
    """
    N, k, m = codes.shape
    cov = np.zeros(N, dtype=codes.dtype)
    used = np.zeros((N, k), dtype=bool)
    assignment = np.full((N, k), -1, dtype=np.int64)
    rows = np.arange(N)
    for _ in range(k):
        vals = book.weight[book.join[cov[:, None, None], codes]]  # (N, k, m)
        vals = np.where(used[:, :, None], -1, vals)
        flat = vals.reshape(N, k * m).argmax(axis=1)  # first maximum: lowest robot, trajectory
        r, x = np.divmod(flat, m)
        assignment[rows, r] = x
        used[rows, r] = True
        cov = book.join[cov, codes[rows, r, x]]
    return book.weight[cov], assignment


@dataclass(frozen=True)
class LatticeValues:
    """Per-instance values from :func:`lattice` (integer arrays of length ``N``).

    ``opt``: the optimum; ``lo``/``hi``: the worst/best value of Algorithm 1 over every
    tie-breaking; ``fixed``: its value with ties to the lowest robot, then lowest trajectory
    index; ``fixed_assignment``: that run's assignment, shape ``(N, k)``.
    """

    opt: NDArray
    lo: NDArray
    hi: NDArray
    fixed: NDArray
    fixed_assignment: NDArray


def lattice(codes: NDArray, book: CodeBook) -> LatticeValues:
    """The optimum and Algorithm 1's values (every tie rule, and the lowest-index rule).

    Works on the lattice of partial assignments (a trajectory for each robot of a subset):
    each node's coverage is computed once, from one parent. A node is *reachable by greedy* if
    some reachable parent has it among its best children (an exact maximum, in integers); it is
    on the *lowest-index* run if its parent is and it is the parent's first best child in the
    order (robot, trajectory). Complete assignments are the leaves. ``prod_j (m + 1)`` nodes.
    """
    N, k, m = codes.shape
    wdt = book.weight.dtype
    root = (-1,) * k
    cov = {root: np.zeros(N, dtype=codes.dtype)}
    reach = {root: np.ones(N, dtype=bool)}
    first = {root: np.ones(N, dtype=bool)}
    level = [root]
    val: dict[tuple, NDArray] = {}
    for _ in range(k):
        new_cov: dict[tuple, NDArray] = {}
        val = {}
        children: dict[tuple, list[tuple]] = {}
        for node in level:
            kids = children[node] = []
            for r in range(k):
                if node[r] >= 0:
                    continue
                for x in range(m):
                    child = node[:r] + (x,) + node[r + 1:]
                    kids.append(child)
                    if child not in new_cov:
                        c = book.join[cov[node], codes[:, r, x]]
                        new_cov[child] = c
                        val[child] = book.weight[c]
        new_reach: dict[tuple, NDArray] = {}
        new_first: dict[tuple, NDArray] = {}
        for node, kids in children.items():
            best = val[kids[0]]
            for child in kids[1:]:
                best = np.maximum(best, val[child])
            tops = [val[child] == best for child in kids]
            taken = np.zeros(N, dtype=bool)
            for child, top in zip(kids, tops):  # in (robot, trajectory) order
                ok = reach[node] & top
                on = first[node] & top & ~taken
                taken |= top
                new_reach[child] = ok if child not in new_reach else new_reach[child] | ok
                new_first[child] = on if child not in new_first else new_first[child] | on
        cov, reach, first, level = new_cov, new_reach, new_first, list(new_cov)
    opt = np.zeros(N, dtype=wdt)
    big = np.iinfo(wdt).max
    lo = np.full(N, big, dtype=wdt)
    hi = np.zeros(N, dtype=wdt)
    fixed = np.zeros(N, dtype=wdt)
    assignment = np.full((N, k), -1, dtype=np.int64)
    for leaf in level:
        v = val[leaf]
        np.maximum(opt, v, out=opt)
        np.minimum(lo, np.where(reach[leaf], v, big), out=lo)
        np.maximum(hi, np.where(reach[leaf], v, 0), out=hi)
        on = first[leaf]
        fixed[on] = v[on]
        assignment[on] = leaf
    return LatticeValues(opt, lo, hi, fixed, assignment)


def greedy_range(codes: NDArray, book: CodeBook) -> tuple[NDArray, NDArray]:
    """Smallest and largest value of Algorithm 1 over every way of breaking ties."""
    res = lattice(codes, book)
    return res.lo, res.hi


def labeled_chunks(k: int, m: int, book: CodeBook, *, chunk: int = 1 << 20) -> Iterator[NDArray]:
    """Every labelled instance, ``k`` robots of ``m`` trajectories, as code arrays ``(N, k, m)``.

    There are ``book.size ** (k m)`` of them, yielded in chunks of about ``chunk``.
    """
    slots = k * m
    C = book.size
    dtype = book.join.dtype
    tail = 1
    while tail < slots and C ** (tail + 1) <= chunk:
        tail += 1
    tail = min(tail, slots)
    grid_tail = np.array(list(itertools.product(range(C), repeat=tail)), dtype=dtype)
    for head in itertools.product(range(C), repeat=slots - tail):
        block = np.empty((grid_tail.shape[0], slots), dtype=dtype)
        block[:, : slots - tail] = head
        block[:, slots - tail:] = grid_tail
        yield block.reshape(-1, k, m)


def _multisets(T: int, k: int) -> Iterator[NDArray[np.int64]]:
    """All sorted k-tuples ``i1 <= ... <= ik`` from ``range(T)``, in chunks by the first index."""
    if k == 1:
        yield np.arange(T, dtype=np.int64)[:, None]
        return
    if k == 2:
        i, j = np.triu_indices(T)
        yield np.stack([i, j], axis=1).astype(np.int64)
        return
    for first in range(T):
        for rest in _multisets(T - first, k - 1):
            out = np.empty((rest.shape[0], k), dtype=np.int64)
            out[:, 0] = first
            out[:, 1:] = rest + first
            yield out


def _arrangements(sorted_rows: NDArray) -> NDArray[np.int64]:
    """Number of distinct orderings of each row's multiset: ``k! / prod(multiplicity!)``."""
    N, k = sorted_rows.shape
    count = np.full(N, math.factorial(k), dtype=np.int64)
    run = np.ones(N, dtype=np.int64)
    for i in range(1, k):
        same = sorted_rows[:, i] == sorted_rows[:, i - 1]
        run = np.where(same, run + 1, 1)
        count //= np.where(same, run, 1)
    return count


def canonical_chunks(
    k: int, m: int, book: CodeBook, *, chunk: int = 1 << 19
) -> Iterator[tuple[NDArray, NDArray[np.int64]]]:
    """One representative per class under robot and within-robot trajectory permutations.

    Yields ``(codes, weights)``: ``codes`` of shape ``(N, k, m)`` with sorted trajectories within
    each robot and robots sorted, ``weights[i]`` the number of labelled instances in the class.
    The weights sum to ``book.size ** (k m)``.
    """
    robot_types = np.concatenate(list(_multisets(book.size, m)))  # (T, m), sorted codes
    type_weight = _arrangements(robot_types)
    T = robot_types.shape[0]
    dtype = book.join.dtype
    buf: list[NDArray] = []
    size = 0
    for block in _multisets(T, k):
        buf.append(block)
        size += block.shape[0]
        if size >= chunk:
            rows = np.concatenate(buf)
            buf, size = [], 0
            yield _expand(rows, robot_types, type_weight, dtype)
    if buf:
        yield _expand(np.concatenate(buf), robot_types, type_weight, dtype)


def _expand(rows, robot_types, type_weight, dtype):
    codes = robot_types[rows].astype(dtype)  # (N, k, m)
    weights = _arrangements(rows) * np.prod(type_weight[rows], axis=1)
    return codes, weights


@dataclass
class SizeReport:
    """What the exhaustive check found for one size ``(k, m, n)``.

    ``labeled`` counts the labelled instances covered (``len(values) ** (k m n)``);
    ``evaluated`` the instances actually evaluated (representatives when ``symmetric``).
    Ratios are exact fractions ``greedy / OPT`` over instances with ``OPT > 0``:
    ``worst_any_tie`` for the worst tie-breaking, ``worst_fixed_tie`` for the lowest-index rule
    on the evaluated instances; ``worst_tie_free`` over the instances on which every tie rule
    gives the same value. ``half_any_tie`` / ``half_fixed_tie`` count (labelled, resp.
    evaluated) instances where the ratio is exactly 1/2, ``half_tie_free`` (labelled) those
    among them where the tie rule does not matter; ``violations`` those with ``2 greedy < OPT``
    (must be 0).
    """

    k: int
    m: int
    n: int
    symmetric: bool
    labeled: int = 0
    evaluated: int = 0
    zero_opt: int = 0
    violations: int = 0
    worst_any_tie: Fraction | None = None
    worst_fixed_tie: Fraction | None = None
    half_any_tie: int = 0
    half_fixed_tie: int = 0
    worst_example: list | None = field(default=None, repr=False)
    fixed_above_opt: int = 0
    half_tie_free: int = 0
    worst_tie_free: Fraction | None = None

    def to_dict(self) -> dict[str, Any]:
        d = dict(self.__dict__)
        for key in ("worst_any_tie", "worst_fixed_tie", "worst_tie_free"):
            d[key] = None if d[key] is None else str(d[key])
        return d


def _worst(values: NDArray, opt: NDArray) -> tuple[Fraction | None, int]:
    pos = opt > 0
    if not pos.any():
        return None, -1
    ratio = np.where(pos, values / np.where(pos, opt, 1), np.inf)
    i = int(np.argmin(ratio))
    return Fraction(int(values[i]), int(opt[i])), i


def check_size(
    k: int, m: int, n: int, *, values: Sequence[int] = (0, 1, 2), symmetric: bool = True,
    chunk: int = 1 << 19,
) -> SizeReport:
    """Check ``f(G) >= OPT / 2`` on every instance of size ``(k, m, n)``, qualities in ``values``.

    ``symmetric=True`` evaluates class representatives (every tie rule is covered through the
    every-tie-break minimum); ``symmetric=False`` evaluates every labelled instance.
    """
    book = CodeBook(n, values)
    rep = SizeReport(k, m, n, symmetric)
    if symmetric:
        source = canonical_chunks(k, m, book, chunk=chunk)
    else:
        source = ((c, np.ones(c.shape[0], dtype=np.int64))
                  for c in labeled_chunks(k, m, book, chunk=chunk))
    for codes, weights in source:
        res = lattice(codes, book)
        opt, lo, fixed = (a.astype(np.int64) for a in (res.opt, res.lo, res.fixed))
        rep.labeled += int(weights.sum())
        rep.evaluated += int(codes.shape[0])
        rep.zero_opt += int(weights[opt == 0].sum())
        rep.violations += int(weights[2 * lo < opt].sum())
        rep.fixed_above_opt += int(((fixed > opt) | (fixed < lo)).sum())
        rep.half_any_tie += int(weights[(2 * lo == opt) & (opt > 0)].sum())
        rep.half_fixed_tie += int(((2 * fixed == opt) & (opt > 0)).sum())
        same = res.lo == res.hi  # every tie rule gives the same value
        rep.half_tie_free += int(weights[same & (2 * lo == opt) & (opt > 0)].sum())
        if same.any():
            w_same, _ = _worst(lo[same], opt[same])
            if w_same is not None and (rep.worst_tie_free is None or w_same < rep.worst_tie_free):
                rep.worst_tie_free = w_same
        w_any, i = _worst(lo, opt)
        if w_any is not None and (rep.worst_any_tie is None or w_any < rep.worst_any_tie):
            rep.worst_any_tie = w_any
            rep.worst_example = book.vectors[codes[i]].tolist()
        w_fixed, _ = _worst(fixed, opt)
        if w_fixed is not None and (rep.worst_fixed_tie is None or w_fixed < rep.worst_fixed_tie):
            rep.worst_fixed_tie = w_fixed
    return rep


def tight_qualities(eps: float = 0.0, copies: int = 1) -> NDArray[np.float64]:
    """The tight family: ``f(G) / OPT = (1 + eps) / 2`` for greedy, so 1/2 cannot be improved.

    ``copies`` disjoint copies of: robot A has trajectory 0 covering target a with quality
    ``1 + eps`` and trajectory 1 covering target b with quality 1; robot B covers only target a,
    with quality 1 (both its trajectories). Greedy takes A's trajectory 0 first (the largest
    single value; with ``eps = 0`` by the lowest-index tie rule), after which B adds nothing:
    ``f(G) = 1 + eps``, while ``OPT = 2`` (A on b, B on a). Shape ``(2 copies, 2, 2 copies)``.
    """
    if not (0 <= eps < 1):
        raise InvalidArgumentError("eps", eps, "must satisfy 0 <= eps < 1")
    if int(copies) != copies or copies < 1:
        raise InvalidArgumentError("copies", copies, "must be an integer >= 1")
    c = int(copies)
    q = np.zeros((2 * c, 2, 2 * c))
    for i in range(c):
        a, b = 2 * i, 2 * i + 1
        q[2 * i, 0, a] = 1.0 + eps
        q[2 * i, 1, b] = 1.0
        q[2 * i + 1, :, a] = 1.0
    return q
