"""Combinatorial structures: which candidates reach which quality level of which target.

A weighted MGC instance is weighted coverage over *elements*: target i with distinct positive
qualities l_1 > ... > l_r among its candidates is the chain of elements (i, a), a = 1..r,
where element (i, a) has weight d_a = l_a - l_{a+1} >= 0 (l_{r+1} = 0) and is covered by the
candidates of quality >= l_a, a set T_a with T_1 subset T_2 subset ... subset T_r. Then

    f(sigma) = sum_elements d_e [T_e meets sigma],

and every quantity the methods compare is a linear function of the element weights d once
the chains are fixed: greedy's marginal gains, a swap's change of f, the Filmus-Ward
potential (``sum_e d_e alpha_{|T_e cap sigma|}``), the LP's value at a fixed fractional point s
(sum_e d_e min(1, sum_{c in T_e} s_c)) and the rounding's conditional expectations at a fixed
p. A :class:`Structure` is the robots' trajectory counts and, per target, its chain (as
candidate bitmasks, best level first); the weights d are what an LP chooses.

Candidates are numbered robot by robot (robot 0's trajectories first), as in
:class:`mgc.Instance`. With one level per target (chains of length 1) a structure is a weighted
set system: target i has quality d_i on the candidates of T_i and 0 elsewhere.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from mgc.errors import InvalidArgumentError
from mgc.instance import Instance

__all__ = ["Structure", "popcount", "permute_mask"]


def popcount(masks: np.ndarray) -> np.ndarray:
    """Number of set bits of each int64 mask."""
    out = np.zeros(masks.shape, dtype=np.int64)
    m = masks.copy()
    while np.any(m):
        out += m & 1
        m >>= 1
    return out


@dataclass(frozen=True)
class Structure:
    """``counts[j]`` trajectories for robot j; ``targets[i]`` the chain of target i.

    A chain is a tuple of candidate bitmasks, strictly increasing by inclusion (the
    candidates of quality >= l_1, >= l_2, ...). Empty chains are allowed (a target nobody
    sees).
    """

    counts: tuple[int, ...]
    targets: tuple[tuple[int, ...], ...]

    def __post_init__(self) -> None:
        if not self.counts or any(int(c) < 1 for c in self.counts):
            raise InvalidArgumentError("counts", self.counts, "every robot needs a trajectory")
        full = (1 << self.n_candidates) - 1
        for i, chain in enumerate(self.targets):
            prev = 0
            for mask in chain:
                if mask <= 0 or mask & ~full or (mask & prev) != prev or mask == prev:
                    raise InvalidArgumentError(f"targets[{i}]", chain,
                                               "must be nested, strictly growing candidate sets")
                prev = mask

    # ------------------------------------------------------------------ shape
    @property
    def k(self) -> int:
        return len(self.counts)

    @property
    def n(self) -> int:
        return len(self.targets)

    @property
    def n_candidates(self) -> int:
        return int(sum(self.counts))

    @cached_property
    def offsets(self) -> np.ndarray:
        return np.concatenate([[0], np.cumsum(self.counts)]).astype(np.int64)

    @cached_property
    def robot_of(self) -> np.ndarray:
        return np.repeat(np.arange(self.k), self.counts)

    @cached_property
    def masks(self) -> np.ndarray:
        """(E,) int64: the candidate set of each element, target by target."""
        return np.array([m for chain in self.targets for m in chain], dtype=np.int64)

    @cached_property
    def target_of(self) -> np.ndarray:
        return np.repeat(np.arange(self.n), [len(c) for c in self.targets]).astype(np.int64)

    @property
    def n_elements(self) -> int:
        return int(self.masks.size)

    @cached_property
    def membership(self) -> np.ndarray:
        """(E, K) float: 1 where the candidate covers the element."""
        K = self.n_candidates
        return ((self.masks[:, None] >> np.arange(K)[None, :]) & 1).astype(np.float64)

    def candidate(self, robot: int, trajectory: int) -> int:
        return int(self.offsets[robot]) + int(trajectory)

    def selection(self, assignment: Sequence[int]) -> int:
        """Bitmask of the candidates an assignment chooses (None entries: robot not placed)."""
        sel = 0
        for j, x in enumerate(assignment):
            if x is not None:
                sel |= 1 << self.candidate(j, x)
        return sel

    # ------------------------------------------------------------------ linear forms in d
    def covered(self, selection: int) -> np.ndarray:
        """(E,) 0/1: elements met by the candidate set ``selection``; f = d . covered."""
        return ((self.masks & selection) != 0).astype(np.float64)

    def value(self, assignment: Sequence[int]) -> np.ndarray:
        """f(assignment) as a vector over the element weights."""
        return self.covered(self.selection(assignment))

    def gain(self, candidate: int, selection: int) -> np.ndarray:
        """gain(candidate | selection) as a vector over the element weights."""
        return (((self.masks >> candidate) & 1) * ((self.masks & selection) == 0)).astype(np.float64)

    def potential(self, assignment: Sequence[int], alpha: np.ndarray) -> np.ndarray:
        """``sum_e d_e alpha[|T_e cap sigma|]`` (the Filmus-Ward potential, alpha[0] = 0)."""
        hits = popcount(self.masks & self.selection(assignment))
        return alpha[np.minimum(hits, alpha.size - 1)]

    def lp_value(self, s: np.ndarray) -> np.ndarray:
        """The LP's value at the fractional point s (one entry per candidate)."""
        return np.minimum(1.0, self.membership @ np.asarray(s, dtype=np.float64))

    def robot_mass(self, p: np.ndarray) -> np.ndarray:
        """(E, k): F_j(e) = sum of p over robot j's candidates covering element e."""
        contrib = self.membership * np.asarray(p, dtype=np.float64)[None, :]
        return np.add.reduceat(contrib, self.offsets[:-1], axis=1)

    def score(self, robot: int, trajectory: int, p: np.ndarray,
              mass: np.ndarray | None = None) -> np.ndarray:
        """The rounding's conditional expected gain of fixing ``robot`` to ``trajectory``:
        sum_e d_e [c in T_e] prod_{j' != robot} (1 - F_j'(e))."""
        F = self.robot_mass(p) if mass is None else mass
        others = np.prod(np.delete(1.0 - F, robot, axis=1), axis=1)
        c = self.candidate(robot, trajectory)
        return ((self.masks >> c) & 1) * others

    # ------------------------------------------------------------------ instances
    def qualities(self, d: Sequence[float]) -> np.ndarray:
        """(K, n) qualities q[c, i] = sum of d over target i's levels that c reaches."""
        d = np.asarray(d, dtype=np.float64)
        q = np.zeros((self.n_candidates, self.n))
        for e in range(self.n_elements):
            if d[e] != 0:
                q[self.membership[e] > 0, self.target_of[e]] += d[e]
        return q

    def instance(self, d: Sequence[float], *, name: str = "",
                 meta: Mapping[str, Any] | None = None) -> Instance:
        """The mgc instance of weights ``d`` (targets in order; a zero quality is not stored)."""
        q = self.qualities(d)
        rows, cols = np.nonzero(q)
        indptr = np.zeros(self.n_candidates + 1, dtype=np.int64)
        np.cumsum(np.bincount(rows, minlength=self.n_candidates), out=indptr[1:])
        return Instance.from_csr(indptr, cols.astype(np.int64), q[rows, cols], self.offsets,
                                 self.n, name=name, meta=meta)

    def relabelled(self, robot_order: Sequence[int],
                   trajectory_orders: Sequence[Sequence[int]]) -> tuple["Structure", np.ndarray]:
        """The structure with robot ``robot_order[p]`` as robot p and its trajectories in
        ``trajectory_orders[p]`` order; also ``new_of[c]``, the new index of candidate c."""
        counts = tuple(self.counts[j] for j in robot_order)
        new_of = np.zeros(self.n_candidates, dtype=np.int64)
        pos = 0
        for j, order in zip(robot_order, trajectory_orders):
            for x in order:
                new_of[self.candidate(j, x)] = pos
                pos += 1
        targets = tuple(tuple(permute_mask(m, new_of) for m in chain) for chain in self.targets)
        return Structure(counts, targets), new_of

    def describe(self) -> list[list[list[str]]]:
        """Per target, per level, the candidates as ``"r<j>x<x>"`` (for reports)."""
        out = []
        for chain in self.targets:
            out.append([[f"r{int(self.robot_of[c])}x{c - int(self.offsets[self.robot_of[c]])}"
                         for c in range(self.n_candidates) if (mask >> c) & 1] for mask in chain])
        return out


def permute_mask(mask: int, new_of: np.ndarray) -> int:
    """The bitmask with bit c moved to bit new_of[c]."""
    out = 0
    c = 0
    while mask:
        if mask & 1:
            out |= 1 << int(new_of[c])
        mask >>= 1
        c += 1
    return out
