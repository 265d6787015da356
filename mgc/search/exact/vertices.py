"""Candidate LP solutions of a structure: the vertices of its breakpoint arrangement.

For weights d the LP relaxation's value is L_d(s) = sum_e d_e min(1, sum_{c in T_e} s_c)
maximised over s in the product of the robots' simplices. L_d is concave and piecewise
linear; its pieces are cut by the hyperplanes sum_{c in T} s_c = 1 (one per element type T),
and the simplices' facets are s_c = 0. The maximum of a concave piecewise-linear function
over a polytope is attained at a vertex of that arrangement (the set of maximisers is a face
of the subdivision, and faces contain vertices), and the arrangement does not depend on d.
So

    max_d LP(d) / OPT(d) = max over vertices s of  max_d  L_d(s) / OPT(d),

an LP per vertex. :func:`arrangement_vertices` enumerates the vertices (exactly, as
fractions), dropping the integral ones (an integral s is an assignment: L_d(s) <= OPT).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from mgc.search.exact.structure import Structure

__all__ = ["Vertex", "arrangement_vertices", "vertex_count_estimate", "TooManyVertices",
           "DEFAULT_LIMIT"]

#: Most hyperplane choices :func:`arrangement_vertices` solves by default.
DEFAULT_LIMIT = 20_000


class TooManyVertices(ValueError):
    """The arrangement has more hyperplane choices than the limit allows."""


@dataclass(frozen=True)
class Vertex:
    """A fractional vertex s of the arrangement and the constraints tight at it.

    ``zero``: candidates with s_c = 0; ``breakpoint``: the element types (masks) T with
    sum_{c in T} s_c = 1 exactly; ``bases``: subsets of the tight constraints (as
    ``("zero", c)`` / ``("break", e)``) of size dim that determine s on their own.
    """

    s: tuple[Fraction, ...]
    zero: tuple[int, ...]
    breakpoint: tuple[int, ...]
    bases: tuple[tuple[tuple[str, int], ...], ...]

    @property
    def floats(self) -> np.ndarray:
        return np.array([float(v) for v in self.s])


def _distinct_types(S: Structure) -> list[int]:
    """Element masks that can be a breakpoint: not universal (covering all of one robot's
    candidates makes the sum >= 1 everywhere) and meeting two robots (else the sum is <= 1)."""
    out = []
    for mask in dict.fromkeys(int(m) for m in S.masks):
        robots = {int(S.robot_of[c]) for c in range(S.n_candidates) if (mask >> c) & 1}
        universal = any(all((mask >> S.candidate(j, x)) & 1 for x in range(S.counts[j]))
                        for j in range(S.k))
        if len(robots) >= 2 and not universal:
            out.append(mask)
    return out


def vertex_count_estimate(S: Structure) -> int:
    """Number of linear systems :func:`arrangement_vertices` would solve."""
    from math import comb

    dim = S.n_candidates - S.k
    return comb(S.n_candidates + len(_distinct_types(S)), dim)


def _solve_exact(A: list[list[int]], b: list[int]) -> tuple[Fraction, ...] | None:
    """Gaussian elimination over the rationals; None if singular."""
    n = len(A)
    M = [[Fraction(v) for v in row] + [Fraction(bv)] for row, bv in zip(A, b)]
    for col in range(n):
        piv = next((r for r in range(col, n) if M[r][col] != 0), None)
        if piv is None:
            return None
        M[col], M[piv] = M[piv], M[col]
        inv = 1 / M[col][col]
        M[col] = [v * inv for v in M[col]]
        for r in range(n):
            if r != col and M[r][col] != 0:
                f = M[r][col]
                M[r] = [a - f * c for a, c in zip(M[r], M[col])]
    return tuple(M[r][n] for r in range(n))


def arrangement_vertices(S: Structure, *, limit: int = DEFAULT_LIMIT) -> list[Vertex]:
    """Every fractional vertex of the arrangement inside the product of simplices.

    Solves every choice of dim = K - k hyperplanes (with the k simplex equations) with numpy,
    then the vertices inside the simplices again in exact arithmetic; ``limit`` caps the
    number of choices (:class:`TooManyVertices` beyond it). Time O(C(K + types, dim) K^3).
    """
    K, k = S.n_candidates, S.k
    dim = K - k
    types = _distinct_types(S)
    if dim == 0:
        return []
    hyper: list[tuple[str, int, list[int]]] = [("zero", c, [int(i == c) for i in range(K)])
                                               for c in range(K)]
    for mask in types:
        hyper.append(("break", mask, [(mask >> c) & 1 for c in range(K)]))
    from math import comb

    if comb(len(hyper), dim) > limit:
        raise TooManyVertices(f"{comb(len(hyper), dim)} hyperplane choices exceed the limit {limit}")
    simplex = [[int(S.robot_of[c] == j) for c in range(K)] for j in range(k)]
    found: dict[tuple[Fraction, ...], None] = {}
    screened: set[bytes] = set()
    for choice in itertools.combinations(range(len(hyper)), dim):
        A = simplex + [hyper[h][2] for h in choice]
        b = [1] * k + [0 if hyper[h][0] == "zero" else 1 for h in choice]
        Af = np.array(A, dtype=float)
        if abs(np.linalg.det(Af)) < 1e-9:
            continue
        sf = np.linalg.solve(Af, np.array(b, dtype=float))
        key = np.round(sf, 9).tobytes()
        if np.any(sf < -1e-9) or np.all(np.abs(sf - np.round(sf)) < 1e-9) or key in screened:
            continue
        screened.add(key)
        s = _solve_exact(A, b)
        if s is None or any(v < 0 for v in s) or all(v in (0, 1) for v in s):
            continue
        found.setdefault(s, None)
    out = []
    for s in found:
        zero = tuple(c for c in range(K) if s[c] == 0)
        brk_masks = [m for m in types if sum(s[c] for c in range(K) if (m >> c) & 1) == 1]
        tight = [("zero", c) for c in zero] + [("break", m) for m in brk_masks]
        rows = {("zero", c): [int(i == c) for i in range(K)] for c in zero}
        rows.update({("break", m): [(m >> c) & 1 for c in range(K)] for m in brk_masks})
        bases = []
        for basis in itertools.combinations(tight, dim):
            A = np.array(simplex + [rows[t] for t in basis], dtype=float)
            if abs(np.linalg.det(A)) > 1e-9:
                bases.append(basis)
        out.append(Vertex(s=s, zero=zero, breakpoint=tuple(brk_masks),
                          bases=tuple(tuple((kind, int(v)) for kind, v in b) for b in bases)))
    return out
