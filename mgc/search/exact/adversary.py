"""The worst weights of one structure for one method, exactly (one LP per path and competitor).

For a method M and a structure, :func:`worst_weights` returns the supremum of

    OPT(d) / M(d)       (M a heuristic: greedy, local search, lp-round), or
    LP(d) / OPT(d)      (M the LP relaxation),

over the weights d >= 0 of that structure (the reciprocal of the worst ratio), whether it
is attained, and weights that attain it or come within a factor 1 + 1e-3 of it.

Heuristics. For every feasible path of M (:mod:`mgc.search.exact.paths`) with final
assignment sigma_M and every competing assignment sigma* (the maximal ones by coverage),
solve

    max f(sigma*) . d   s.t. the path's conditions (strict ones closed), f(sigma_M) . d = 1, d >= 0.

The best value over paths and competitors is the supremum of OPT/M: OPT(d) = max over
sigma* of f(sigma*) . d, and M's value on the path's instances is f(sigma_M) . d. Because
the closure of a feasible strict system is the weak one, the supremum over the instances
that take the path is this LP's value; it is attained iff some optimal d also satisfies the
strict conditions (:meth:`~mgc.search.exact.system.System.attain`). Otherwise the weights
returned are (1 - lambda) d* + lambda d_int with d_int the most interior point of the path
and lambda = :data:`APPROACH`: a real instance on the path, within O(lambda) of the
supremum.

LP relaxation. For every fractional vertex s of the breakpoint arrangement
(:mod:`mgc.search.exact.vertices`), ``max L_d(s) s.t. f(sigma) . d <= 1 for all sigma``;
the best over vertices is the supremum of LP/OPT (attained).

lp-round. The LP solution depends on d, so the rounding's conditions are linear only once s
is fixed. The structure's instances are split by their LP solution: for each fractional
vertex s* and each basis B of the constraints tight at s*, the weights for which s* is the
*unique* LP optimum, pinned by strict complementarity on B, are a linear system in (d, u, y,
v) with u, y, v the LP duals (dual feasibility, strong duality at s*, strictly positive
reduced costs of the zero s_c in B and strictly positive y_T, v_T of the breakpoint types T
in B); then the rounding's picks (strict, see :func:`~mgc.search.exact.paths.lp_round_paths`)
are linear. This covers every instance whose LP optimum is unique and pinned by a basis and
whose picks are strict; instances with a tied LP optimum (where HiGHS's choice among optima is
not a linear condition) or tied picks are left to the sampling search.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from fractions import Fraction
from typing import Any

import networkx as nx
import numpy as np

from mgc import tolerances
from mgc.errors import InvalidArgumentError
from mgc.network import Network
from mgc.search.exact import paths as P
from mgc.search.exact.structure import Structure
from mgc.search.exact.system import MARGIN_TOL, LPCounter, System, solve_lp
from mgc.search.exact.vertices import TooManyVertices, Vertex, arrangement_vertices
from mgc.solvers.decentralised import information_dag

__all__ = ["KINDS", "kind_of", "Worst", "worst_weights", "competitors", "APPROACH", "VALUE_TOL"]

#: Methods with an exact adversary, and the kind of model each uses.
KINDS = {"greedy": "greedy", "lazy-greedy": "greedy", "local-search": "local-search",
         "non-oblivious-local-search": "nols", "lp-round": "lp-round", "lp": "lp",
         "lp-cvxpy": "lp", "info-greedy": "info-greedy"}

#: Weight of the interior point when the supremum is not attained.
APPROACH = 1e-3

#: Values within this (relative) are equal.
VALUE_TOL = tolerances.VALUE_EQUAL


def kind_of(method: str) -> str | None:
    """The exact model of ``method`` (None: no exact adversary)."""
    return KINDS.get(method)


@dataclass
class Worst:
    """The worst weights of a structure: ``value`` = sup OPT/M (sup LP/OPT for the LP)."""

    value: float
    attained: bool
    structure: Structure
    weights: np.ndarray
    weights_value: float
    assignment: tuple[int, ...] | None = None
    competitor: tuple[int, ...] | None = None
    lp_point: tuple[Fraction, ...] | None = None
    path: dict[str, Any] = field(default_factory=dict)

    @property
    def ratio(self) -> float:
        """The infimum of the ratio (method / OPT, or OPT / LP)."""
        return 1.0 / self.value

    def better_than(self, other: "Worst | None") -> bool:
        if other is None:
            return True
        if self.value > other.value * (1 + VALUE_TOL):
            return True
        return self.value >= other.value * (1 - VALUE_TOL) and self.attained and not other.attained


def competitors(S: Structure) -> list[tuple[tuple[int, ...], np.ndarray]]:
    """The assignments whose coverage no other assignment's contains (the only ones that can
    be OPT for some d >= 0), with their coverage vectors."""
    seen: dict[bytes, tuple[tuple[int, ...], np.ndarray]] = {}
    for a in itertools.product(*(range(m) for m in S.counts)):
        cov = S.value(a)
        seen.setdefault(cov.tobytes(), (a, cov))
    items = list(seen.values())
    out = []
    for a, cov in items:
        dominated = any(np.all(other >= cov) and np.any(other > cov) for _, other in items)
        if not dominated:
            out.append((a, cov))
    return out


# ---------------------------------------------------------------------- heuristics (paths)
class _Best:
    """The best leaf so far: value, point, and a snapshot of the system it came from."""

    def __init__(self, floor: float):
        self.floor = floor
        self.value = -np.inf
        self.found: dict[str, Any] | None = None

    def consider(self, system: System, method_vec: np.ndarray, comps, info: dict[str, Any]) -> None:
        normal = system.row(method_vec)
        threshold = max(self.value * (1 + VALUE_TOL), self.floor * (1 - VALUE_TOL), 1 + VALUE_TOL)
        total = system.maximise(system.row(np.ones(system.n_weights)), normal)
        if total is None or total[0] <= threshold:
            return  # even all of the weight cannot beat the best
        for a, cov in comps:
            if np.all(cov <= method_vec):
                continue  # the method covers everything this competitor does: ratio 1
            res = system.maximise(system.row(cov), normal)
            if res is None or res[0] <= threshold:
                continue
            self.value = res[0]
            threshold = self.value * (1 + VALUE_TOL)
            self.found = {"x": res[1], "normal": normal, "objective": system.row(cov),
                          "competitor": a, "weak": list(system.weak),
                          "strict": list(system.strict), "system": system, **info}


def _finish(best: _Best, S: Structure) -> Worst | None:
    if best.found is None:
        return None
    f = best.found
    snap = System(f["system"].n_weights, f["system"].n_vars, counter=f["system"].counter)
    snap.lower = f["system"].lower.copy()
    snap.weak, snap.strict = f["weak"], f["strict"]
    n_w = snap.n_weights
    attained, x = True, f["x"]
    if snap.strict:
        res = snap.attain(f["objective"], f["normal"], best.value)
        if res is not None and res[0] > MARGIN_TOL:
            x = res[1]
        else:
            attained = False
            inner = snap.interior(f["normal"])
            if inner is None or inner[0] <= MARGIN_TOL:
                return None  # cannot happen: the path was feasible
            x = (1 - APPROACH) * f["x"] + APPROACH * inner[1]
    d = np.maximum(np.asarray(x[:n_w], dtype=np.float64), 0.0)
    d[d < 1e-12 * max(1.0, d.max(initial=0.0))] = 0.0
    objective = f["objective"][:n_w]
    weights_value = float(objective @ d) / float(f["normal"][:n_w] @ d)
    return Worst(value=best.value, attained=attained, structure=S, weights=d,
                 weights_value=weights_value, assignment=f.get("assignment"),
                 competitor=f["competitor"], lp_point=f.get("lp_point"),
                 path={k: v for k, v in f.items() if k in ("order", "greedy", "basis")})


def _greedy(S: Structure, counter: LPCounter, floor: float) -> Worst | None:
    system = System(S.n_elements, counter=counter)
    comps = competitors(S)
    best = _Best(floor)
    for assignment, order in P.greedy_paths(S, system, mode="adversary"):
        best.consider(system, S.value(assignment), comps, {"assignment": assignment, "order": order})
    worst = _finish(best, S)
    if worst is None:
        return None
    # Relabel so that mgc's tie rule makes the adversary's picks (robots in pick order).
    relabelled, new_of, assignment = P.canonical_labels(S, worst.assignment, worst.path["order"])
    competitor = _relabel_assignment(S, relabelled, new_of, worst.competitor)
    worst.structure, worst.assignment, worst.competitor = relabelled, assignment, competitor
    worst.path = {"order": list(range(S.k)), "labels": "robots in greedy's pick order"}
    return worst


def _info_greedy(S: Structure, counter: LPCounter, floor: float, graph: Any) -> Worst | None:
    """Information-graph greedy on the DAG of ``graph`` (an mgc Network or anything
    :meth:`mgc.network.Network.of` takes; None: the complete DAG). A structure with fewer
    robots than the graph is the graph's instances whose other robots cover nothing."""
    net = Network.of(graph, S.k) if graph is None else Network.of(graph)
    if net.n_robots < S.k:
        raise InvalidArgumentError("graph", f"{net.n_robots} robots",
                                   f"the structure has {S.k} robots")
    dag, _ = information_dag(net)
    preds = [sorted(u for u in dag.predecessors(j) if u < S.k) for j in range(S.k)]
    order = [j for j in nx.lexicographical_topological_sort(dag) if j < S.k]
    system = System(S.n_elements, counter=counter)
    comps = competitors(S)
    best = _Best(floor)
    for assignment in P.info_greedy_paths(S, system, preds, order):
        best.consider(system, S.value(assignment), comps, {"assignment": assignment})
    worst = _finish(best, S)
    if worst is None:
        return None
    relabelled, new_of, assignment = P.trajectory_labels(S, worst.assignment)
    worst.competitor = _relabel_assignment(S, relabelled, new_of, worst.competitor)
    worst.structure, worst.assignment = relabelled, assignment
    worst.path = {"labels": "each robot's pick as its trajectory 0", "graph": [list(e) for e in net.edges],
                  "directed": net.directed}
    return worst


def _relabel_assignment(old: Structure, new: Structure, new_of: np.ndarray,
                        a: tuple[int, ...]) -> tuple[int, ...]:
    out = [0] * new.k
    for j, x in enumerate(a):
        c = int(new_of[old.candidate(j, x)])
        r = int(new.robot_of[c])
        out[r] = c - int(new.offsets[r])
    return tuple(out)


def _local_search(S: Structure, counter: LPCounter, floor: float, alpha: np.ndarray | None) -> Worst | None:
    system = System(S.n_elements, counter=counter)
    comps = competitors(S)
    best = _Best(floor)
    for g_assign, order in P.greedy_paths(S, system, mode="index"):
        for final in P.local_search_paths(S, system, g_assign, alpha=alpha):
            best.consider(system, S.value(final), comps,
                          {"assignment": final, "order": order, "greedy": g_assign})
    return _finish(best, S)


def _lp_round(S: Structure, counter: LPCounter, floor: float) -> Worst | None:
    comps = competitors(S)
    best = _Best(floor)
    E, k, K = S.n_elements, S.k, S.n_candidates
    types = list(dict.fromkeys(int(m) for m in S.masks))
    T = len(types)
    u0, y0, v0 = E, E + k, E + k + T
    try:
        vertices = arrangement_vertices(S)
    except TooManyVertices:
        counter.inexact += 1  # not solved: an exhaustive phase is no longer a proof
        return None
    for vertex in vertices:
        s = vertex.floats
        lp_vec = S.lp_value(np.array([float(v) for v in vertex.s]))
        for basis in vertex.bases:
            system = System(E, E + k + 2 * T, free=range(u0, u0 + k), counter=counter)
            weak = []
            for t, mask in enumerate(types):  # y_T + v_T >= sum of d over elements of type T
                r = system.row(-(S.masks == mask).astype(float), {y0 + t: 1.0, v0 + t: 1.0})
                weak.append(r)
            for c in range(K):  # u_j(c) >= sum_{T containing c} y_T
                extra = {u0 + int(S.robot_of[c]): 1.0}
                for t, mask in enumerate(types):
                    if (mask >> c) & 1:
                        extra[y0 + t] = extra.get(y0 + t, 0.0) - 1.0
                weak.append(system.row(None, extra))
            dual = {u0 + j: -1.0 for j in range(k)}
            dual.update({v0 + t: -1.0 for t in range(T)})
            weak.append(system.row(lp_vec, dual))  # strong duality at s: L_d(s) >= dual objective
            strict = []
            for kind, v in basis:
                if kind == "zero":
                    extra = {u0 + int(S.robot_of[v]): 1.0}
                    for t, mask in enumerate(types):
                        if (mask >> v) & 1:
                            extra[y0 + t] = extra.get(y0 + t, 0.0) - 1.0
                    strict.append(system.row(None, extra))
                else:
                    t = types.index(v)
                    strict += [system.row(None, {y0 + t: 1.0}), system.row(None, {v0 + t: 1.0})]
            if system.push(weak, strict) is None:
                continue
            for final in P.lp_round_paths(S, system, s):
                best.consider(system, S.value(final), comps,
                              {"assignment": final, "lp_point": vertex.s, "basis": list(basis)})
    return _finish(best, S)


# ---------------------------------------------------------------------- the LP gap
def _lp_gap(S: Structure, counter: LPCounter, floor: float) -> Worst | None:

    covers = np.array([cov for _, cov in competitors(S)])
    E = S.n_elements

    def best_weights(s: np.ndarray) -> tuple[float, np.ndarray] | None:
        """max L_d(s) s.t. f(sigma) . d <= 1 for every assignment."""
        status, x, value = solve_lp(S.lp_value(s), covers, np.full(covers.shape[0], -np.inf),
                                    np.ones(covers.shape[0]), np.zeros(E), np.full(E, np.inf), counter)
        return (value, np.maximum(x, 0.0)) if status == "kOptimal" else None

    try:
        vertices = arrangement_vertices(S)
    except TooManyVertices:
        counter.inexact += 1
        vertices = [_alternate(S, best_weights, counter)]
    best: Worst | None = None
    for vertex in vertices:
        if vertex is None:
            continue
        res = best_weights(vertex.floats)
        if res is None or res[0] <= max(1.0, floor) * (1 + VALUE_TOL):
            continue
        cand = Worst(value=res[0], attained=True, structure=S, weights=res[1],
                     weights_value=res[0], lp_point=vertex.s)
        if cand.better_than(best):
            best = cand
            floor = max(floor, res[0])
    return best


def _alternate(S: Structure, best_weights, counter: LPCounter, rounds: int = 20) -> Vertex | None:
    """A good LP point when the vertices are too many to list: from the uniform point,
    alternate the best weights for s and the LP's optimum s for those weights (each step
    cannot lower L_d(s) / OPT(d)); the point is rationalised (denominators <= 1000)."""

    K, E, k = S.n_candidates, S.n_elements, S.k
    s = np.repeat(1.0 / np.asarray(S.counts, dtype=float), S.counts)
    value = -np.inf
    for _ in range(rounds):
        res = best_weights(s)
        if res is None or res[0] <= value * (1 + VALUE_TOL):
            break
        value, d = res
        # max sum d_e z_e s.t. z_e <= sum_{c in T_e} s_c, z_e <= 1, s in the simplices
        rows = np.zeros((E + k, K + E))
        rows[:E, :K] = -S.membership
        rows[:E, K:] = np.eye(E)
        for j in range(k):
            rows[E + j, S.offsets[j]:S.offsets[j + 1]] = 1.0
        lo = np.concatenate([np.full(E, -np.inf), np.ones(k)])
        hi = np.concatenate([np.zeros(E), np.ones(k)])
        status, x, _ = solve_lp(np.concatenate([np.zeros(K), d]), rows, lo, hi, np.zeros(K + E),
                                np.concatenate([np.full(K, np.inf), np.ones(E)]), counter)
        if status != "kOptimal":
            break
        s = np.clip(x[:K], 0.0, 1.0)
    frac = [Fraction(float(v)).limit_denominator(1000) for v in s]
    for j in range(k):  # each robot's probabilities sum to exactly 1
        lo, hi = int(S.offsets[j]), int(S.offsets[j + 1])
        total = sum(frac[lo:hi])
        frac[lo:hi] = [v / total for v in frac[lo:hi]] if total > 0 else [Fraction(1, hi - lo)] * (hi - lo)
    return Vertex(s=tuple(frac), zero=(), breakpoint=(), bases=())


def worst_weights(method: str, S: Structure, *, counter: LPCounter | None = None,
                  floor: float = 1.0, options: dict[str, Any] | None = None) -> Worst | None:
    """The supremum for ``method`` over the weights of ``S`` (see the module docstring), or
    None when it does not exceed ``floor`` (a value already known: pruning) or 1.
    ``options``: the method's options (``graph`` for info-greedy; default the complete DAG)."""
    counter = counter or LPCounter()
    kind = kind_of(method)
    if kind == "info-greedy":
        return _info_greedy(S, counter, floor, (options or {}).get("graph"))
    if kind == "greedy":
        return _greedy(S, counter, floor)
    if kind == "local-search":
        return _local_search(S, counter, floor, None)
    if kind == "nols":
        return _local_search(S, counter, floor, P.fw_alpha(S.k))
    if kind == "lp-round":
        return _lp_round(S, counter, floor)
    if kind == "lp":
        return _lp_gap(S, counter, floor)
    raise InvalidArgumentError("method", method,
                               f"no exact adversary; known: {', '.join(KINDS)}")
