"""Symbolic runs of the methods: every way a method can run on a structure, as linear conditions.

For a fixed :class:`~mgc.search.exact.structure.Structure`, each comparison a method makes
(greedy: gain of one candidate vs another; local search: the change of f of a swap vs 0 and
vs the other swaps; the rounding: one conditional expectation vs another) is the sign of a
linear form in the element weights d. A *path* is one outcome of every comparison; its
conditions form a :class:`~mgc.search.exact.system.System`, and the generators below walk
every path whose system is feasible (depth first, one LP per branch), yielding the final
assignment at each leaf. The tie rules are mgc's, made exact (the tolerance tau -> 0):

greedy (``mode="index"``)
    round by round, candidate c* is picked iff gain(c*) >= gain(c) for every open c, strictly
    for every open c of lower index (lowest robot, then lowest trajectory, wins a tie).
greedy (``mode="adversary"``)
    every comparison weak: ties go whichever way the adversary wants. This is no larger a
    class of instances: relabelling robots in pick order and each picked trajectory first
    makes mgc's rule pick exactly that sequence (:func:`canonical_labels`), so the supremum
    over greedy's instances is the weak LP and it is attained.
local search (``first`` strategy from greedy's assignment; Filmus-Ward's potential for the non-oblivious search)
    passes over robots 0..k-1; robot j moves to x* iff delta(x*) > 0, delta(x*) >= delta(x)
    for all x and > for x < x* (mgc moves only on an improvement above tau, to the lowest
    index within tau of the best); it stays iff every delta <= 0. The search ends after a
    pass without a move (f, or the potential, rises strictly, so no path repeats).
information-graph greedy (:func:`info_greedy_paths`)
    robots in a topological order of a DAG; robot j takes x* iff its gain given its
    in-neighbours' picks is >= that of its other trajectories (weak: the adversary breaks the
    ties, realised by relabelling each robot's trajectories, picked one first, which leaves
    the graph's robot labels alone).
lp-round (:func:`lp_round_paths`)
    for a fixed LP solution s* the conditional expectations are linear in d; robot j takes
    x* iff its score is strictly the largest (ties are decided by p and the LP's last digits,
    so they are excluded: the class is instances whose rounding picks are strict).
"""

from __future__ import annotations

from collections.abc import Iterator

import numpy as np

from mgc.search.exact.structure import Structure
from mgc.search.exact.system import System
from mgc.solvers.local_search import fw_weights

__all__ = ["greedy_paths", "info_greedy_paths", "local_search_paths", "lp_round_paths",
           "canonical_labels", "trajectory_labels", "fw_alpha"]


def greedy_paths(S: Structure, system: System, mode: str = "index") -> Iterator[tuple[tuple[int, ...], tuple[int, ...]]]:
    """Every feasible greedy run: yields ``(assignment, order of robots picked)``.

    The system holds the run's conditions while the caller handles a leaf; they are
    removed again before the next leaf.
    """
    k = S.k
    assignment: list[int | None] = [None] * k
    order: list[int] = []

    def rec(selection: int, open_robots: tuple[int, ...]):
        if not open_robots:
            yield tuple(int(a) for a in assignment), tuple(order)
            return
        cands = [S.candidate(j, x) for j in open_robots for x in range(S.counts[j])]
        gains = {c: S.gain(c, selection) for c in cands}
        seen: dict[int, list[np.ndarray]] = {}
        for cstar in cands:
            j = int(S.robot_of[cstar])
            g = gains[cstar]
            if mode == "adversary":  # a same-robot twin covers the same new elements: same future
                if any(np.array_equal(g, h) for h in seen.get(j, [])):
                    continue
                seen.setdefault(j, []).append(g)
            weak, strict = [], []
            for c in cands:
                if c == cstar:
                    continue
                row = system.row(g - gains[c])
                (strict if mode == "index" and c < cstar else weak).append(row)
            mark = system.push(weak, strict)
            if mark is None:
                continue
            assignment[j] = cstar - int(S.offsets[j])
            order.append(j)
            yield from rec(selection | (1 << cstar), tuple(r for r in open_robots if r != j))
            order.pop()
            assignment[j] = None
            system.pop(mark)

    yield from rec(0, tuple(range(k)))


def canonical_labels(S: Structure, assignment: tuple[int, ...],
                     order: tuple[int, ...]) -> tuple[Structure, np.ndarray, tuple[int, ...]]:
    """Relabel so that greedy's p-th pick is robot p's trajectory 0.

    Returns the relabelled structure, ``new_of`` (old candidate -> new) and the assignment in
    the new labels (all zeros). Under mgc's tie rule (lowest robot, then lowest trajectory)
    greedy then picks exactly ``order``: at round p robot p is the lowest open robot and its
    trajectory 0 has the largest gain.
    """
    traj_orders = [[assignment[j]] + [x for x in range(S.counts[j]) if x != assignment[j]]
                   for j in order]
    relabelled, new_of = S.relabelled(order, traj_orders)
    return relabelled, new_of, tuple(0 for _ in order)


def info_greedy_paths(S: Structure, system: System, preds: list[list[int]],
                      order: list[int]) -> Iterator[tuple[int, ...]]:
    """Every feasible run of information-graph greedy (robots in ``order``, a topological
    order; robot j best-responds to the picks of ``preds[j]``): yields the assignment. Ties
    weak (module docstring); trajectories of a robot that cover the same elements are one."""
    k = S.k
    assignment: list[int | None] = [None] * k
    membership = S.membership

    def rec(p: int):
        if p == len(order):
            yield tuple(int(a) for a in assignment)
            return
        j = order[p]
        sel = S.selection([assignment[i] if i in preds[j] else None for i in range(k)])
        cands = [S.candidate(j, x) for x in range(S.counts[j])]
        gains = {c: S.gain(c, sel) for c in cands}
        seen: list[np.ndarray] = []
        for cstar in cands:
            column = membership[:, cstar]
            if any(np.array_equal(column, h) for h in seen):
                continue  # the same elements as a trajectory already tried: the same future
            seen.append(column)
            rows = [system.row(gains[cstar] - gains[c]) for c in cands if c != cstar]
            mark = system.push(rows)
            if mark is None:
                continue
            assignment[j] = cstar - int(S.offsets[j])
            yield from rec(p + 1)
            assignment[j] = None
            system.pop(mark)

    yield from rec(0)


def trajectory_labels(S: Structure, assignment: tuple[int, ...]) -> tuple[Structure, np.ndarray, tuple[int, ...]]:
    """Relabel each robot's trajectories so that its pick is trajectory 0 (robots keep their
    labels); returns the structure, ``new_of`` and the assignment in the new labels (zeros)."""
    traj_orders = [[assignment[j]] + [x for x in range(S.counts[j]) if x != assignment[j]]
                   for j in range(S.k)]
    relabelled, new_of = S.relabelled(list(range(S.k)), traj_orders)
    return relabelled, new_of, tuple(0 for _ in range(S.k))


def fw_alpha(k: int) -> np.ndarray:
    """alpha_h = beta_1 + ... + beta_h (h = 0..k) of mgc's non-oblivious local search."""

    return np.concatenate([[0.0], np.cumsum(fw_weights(k + 1))])[: k + 1]


def local_search_paths(S: Structure, system: System, start: tuple[int, ...], *,
                       alpha: np.ndarray | None = None) -> Iterator[tuple[int, ...]]:
    """Every feasible run of mgc's ``first``-strategy swap search from ``start``; yields
    the final assignment. ``alpha`` set: the non-oblivious search on the potential
    ``sum_e d_e alpha[|T_e cap sigma|]``; None: the search on f."""
    k = S.k

    def worth(a: list[int]) -> np.ndarray:
        return S.value(a) if alpha is None else S.potential(a, alpha)

    def rec(a: list[int], j: int, moved: bool):
        if j == k:
            if moved:
                yield from rec(a, 0, False)
            else:
                yield tuple(a)
            return
        m_j = S.counts[j]
        if m_j < 2:
            yield from rec(a, j + 1, moved)
            return
        base = worth(a)
        cur = a[j]
        deltas = []
        for x in range(m_j):
            b = list(a)
            b[j] = x
            deltas.append(worth(b) - base)
        mark = system.push([system.row(-deltas[x]) for x in range(m_j) if x != cur])
        if mark is not None:  # robot j stays: no swap improves
            yield from rec(a, j + 1, moved)
            system.pop(mark)
        for xs in range(m_j):
            if xs == cur:
                continue
            strict = [system.row(deltas[xs])]
            strict += [system.row(deltas[xs] - deltas[x]) for x in range(xs) if x != cur]
            weak = [system.row(deltas[xs] - deltas[x]) for x in range(xs + 1, m_j) if x != cur]
            mark = system.push(weak, strict)
            if mark is None:
                continue
            b = list(a)
            b[j] = xs
            yield from rec(b, j + 1, True)
            system.pop(mark)

    yield from rec(list(start), 0, False)


def lp_round_paths(S: Structure, system: System, s: np.ndarray) -> Iterator[tuple[int, ...]]:
    """Every feasible run of the rounding by conditional expectations from the LP point
    ``s``, robots in order 0..k-1, each pick strict (see the module docstring); yields the
    assignment."""
    k = S.k
    covers_something = [bool(np.any(S.membership[:, S.offsets[j]:S.offsets[j + 1]]))
                        for j in range(k)]

    def rec(j: int, p: np.ndarray, a: list[int]):
        if j == k:
            yield tuple(a)
            return
        m_j = S.counts[j]
        lo = int(S.offsets[j])
        pj = p[lo:lo + m_j]
        if m_j == 1 or not covers_something[j]:
            choices = [(int(np.argmax(pj)), [])]  # mgc: no targets -> the largest p_x
        else:
            mass = S.robot_mass(p)
            scores = [S.score(j, x, p, mass) for x in range(m_j)]
            choices = []
            for xs in range(m_j):
                strict, ok = [], True
                for x in range(m_j):
                    if x == xs:
                        continue
                    diff = scores[xs] - scores[x]
                    if np.any(diff != 0):
                        strict.append(system.row(diff))
                    elif not pj[xs] > pj[x] + 1e-9:  # an exact tie decided by p: only if robust
                        ok = False
                        break
                if ok:
                    choices.append((xs, strict))
        for xs, strict in choices:
            mark = system.push((), strict)
            if mark is None:
                continue
            q = p.copy()
            q[lo:lo + m_j] = 0.0
            q[lo + xs] = 1.0
            yield from rec(j + 1, q, a + [xs])
            system.pop(mark)

    yield from rec(0, np.asarray(s, dtype=np.float64), [])
