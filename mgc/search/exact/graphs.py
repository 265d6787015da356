"""The worst case of information-graph greedy on every small information graph, exactly.

For a DAG G over k robots, ``info-greedy`` (:mod:`mgc.solvers.decentralised`) guarantees
``f >= OPT / (1 + alpha(G))`` on weighted MGC (proof in that module). :func:`graph_table`
asks the exact adversary (:mod:`mgc.search.exact`, with the information-graph model of
:func:`mgc.search.exact.adversary.worst_weights`) for the worst ratio on each graph and puts
it beside the bound:

* the graphs: every DAG on k robots up to isomorphism (:func:`all_dags`: 1, 2, 6, 31 and 302
  of them for k = 1..5), or named ones (:func:`named_graph`);
* per graph, the adversary starts from a simple bad family (:func:`family_structure`: robots
  of an independent set, blind to each other, all take one shared target; ratio 1/t, and
  t = alpha + 1 -- the bound attained, :func:`tight_structure` -- when a maximum
  independent set I has a robot outside it that hears a robot of I or sends to none of I),
  enumerates what is
  small enough and anneals over the rest, each structure solved by LP; it stops when it
  meets the bound (then the bound is attained and *proven* the worst: ``proven
  (guarantee)``);
* every reported ratio is of a real instance, verified by running ``info-greedy`` on it with
  the graph and by both oracles (brute force and the ILP must agree on OPT;
  :func:`mgc.search.verification.verify_ratio`). A ratio below the bound would contradict
  the proof: it is reported as a ``violation`` (never seen).

Where the tight family does not apply the table gives the worst found, an upper bound on the
true worst ratio (``upper bound``), or, when every structure of the size was solved, the
exact worst over instances of that size (``proven (exhaustive)``).
"""

from __future__ import annotations

import dataclasses
import itertools
import math
import os
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import networkx as nx

from mgc import tolerances
from mgc.errors import InvalidArgumentError
from mgc.instance import Instance
from mgc.io import to_document
from mgc.network import Network, independence_number, load_network
from mgc.search.exact.adversary import VALUE_TOL, Worst
from mgc.search.exact.realise import realise
from mgc.search.exact.run import exact_search
from mgc.search.exact.structure import Structure
from mgc.search.objective import Objective
from mgc.search.worst import render_table
from mgc.solvers import solve
from mgc.solvers.decentralised import information_dag

__all__ = ["all_dags", "named_graph", "graphs_of", "family_structure", "tight_structure", "GraphRow",
           "graph_worst", "graph_table", "format_graph_rows", "summary", "GRAPH_NAMES",
           "DEFAULT_SOLVES"]

#: Graph names ``--graphs`` takes (or a file, or ``all``).
GRAPH_NAMES = ("all", "complete", "empty", "path", "star-in", "star-out")

#: LP solves per graph by default.
DEFAULT_SOLVES = 3000

_METHOD = "info-greedy"


def all_dags(k: int) -> list[Network]:
    """One DAG per isomorphism class on ``k`` robots (edges i -> j with i < j: every DAG has
    such a labelling), in a fixed order: by number of edges, then by edge bitmask.

    >>> [len(all_dags(k)) for k in range(1, 5)]
    [1, 2, 6, 31]
    """
    if not 1 <= k <= 6:
        raise InvalidArgumentError("robots", k, "all DAGs are enumerated for 1 to 6 robots")
    pairs = [(i, j) for i in range(k) for j in range(i + 1, k)]
    reps: dict[tuple, list[nx.DiGraph]] = {}
    out: list[Network] = []
    for mask in sorted(range(1 << len(pairs)), key=lambda b: (bin(b).count("1"), b)):
        g = nx.DiGraph()
        g.add_nodes_from(range(k))
        g.add_edges_from(p for t, p in enumerate(pairs) if mask >> t & 1)
        key = tuple(sorted((g.in_degree(v), g.out_degree(v)) for v in g.nodes))
        bucket = reps.setdefault(key, [])
        if any(nx.is_isomorphic(g, h) for h in bucket):
            continue
        bucket.append(g)
        out.append(Network(g, name=f"dag-{k}-{mask}"))
    return out


def named_graph(name: str, k: int) -> Network:
    """``complete`` (the DAG i -> j, i < j), ``empty``, ``path`` (0 -> 1 -> ... -> k-1),
    ``star-in`` (every robot -> robot k-1) or ``star-out`` (robot 0 -> every robot)."""
    if name == "complete":
        return Network.complete(k, directed=True)
    edges = {"empty": [], "path": [(i, i + 1) for i in range(k - 1)],
             "star-in": [(i, k - 1) for i in range(k - 1)],
             "star-out": [(0, i) for i in range(1, k)]}.get(name)
    if edges is None:
        raise InvalidArgumentError("graphs", name, f"one of {', '.join(GRAPH_NAMES)} or a file")
    return Network.from_edges(k, edges, directed=True, name=name)


def graphs_of(spec: str, k: int) -> list[Network]:
    """The graphs ``--graphs`` names for k robots: comma-separated names of
    :data:`GRAPH_NAMES` or ``mgc-network`` files (``all``: :func:`all_dags`)."""
    out: list[Network] = []
    for part in (p.strip() for p in spec.split(",")):
        if not part:
            continue
        if part == "all":
            out += all_dags(k)
        elif part in GRAPH_NAMES:
            out.append(named_graph(part, k))
        elif not os.path.exists(part):
            raise InvalidArgumentError("graphs", part, f"one of {', '.join(GRAPH_NAMES)} or an "
                                       "mgc-network file")
        else:
            net = load_network(part)
            if net.n_robots != k:
                raise InvalidArgumentError("graphs", part, f"has {net.n_robots} robots; the size "
                                           f"has {k}")
            out.append(net)
    if not out:
        raise InvalidArgumentError("graphs", spec, "name at least one graph")
    return out


def family_structure(network: Network, m: int = 2,
                     n: int | None = None) -> tuple[Structure, int] | None:
    """The simple bad family of info-greedy on ``network``: ``(structure, t)`` with ratio
    exactly ``1 / t``, the largest t over the constructions below, or None (m < 2, or more
    than 12 robots).

    An independent set I of the information graph, and optionally a robot j outside I that
    hears a robot of I or sends to none of I: one shared target of value 1 and one private
    target of value 1 per robot of I; the robots of I reach the shared target with trajectory
    0 and their private one with trajectory 1; j reaches nothing with trajectory 0 and the
    shared target with trajectory 1; every other robot reaches nothing. The robots of I see no
    robot that took the shared target (their in-neighbours are outside I: j took it only if it
    sends to none of I), tie and take it (lowest trajectory first); j takes nothing when it
    sees the shared target taken (a tie), or the shared target; so f = 1 while OPT = ``|I| + 1``
    with j, ``|I|`` without: t = ``|I| + [j]``. One quality level; ``m`` trajectories per robot (the
    others reach nothing); at most ``n`` targets (``|I| + 1``) when given. t = alpha + 1 exactly
    when this family attains the bound 1/(1 + alpha) (:func:`tight_structure`).
    """
    dag, _ = information_dag(network)
    k = network.n_robots
    if k > 12 or m < 2 or (n is not None and n < 2):
        return None
    und = dag.to_undirected()
    best: tuple[int, tuple[int, ...], int | None] | None = None
    for size in range(k if n is None else min(k, n - 1), 0, -1):
        if best is not None and size + 1 <= best[0]:
            break
        for group in itertools.combinations(range(k), size):
            if any(und.has_edge(a, b) for a, b in itertools.combinations(group, 2)):
                continue
            j = next((r for r in range(k) if r not in group
                      and (any(dag.has_edge(i, r) for i in group)
                           or not any(dag.has_edge(r, i) for i in group))), None)
            t = size + (j is not None)
            if best is None or t > best[0]:
                best = (t, group, j)
    t, group, j = best
    shared = 0
    for i in group:
        shared |= 1 << (m * i)
    if j is not None:
        shared |= 1 << (m * j + 1)
    targets = [(shared,)] + [(1 << (m * i + 1),) for i in group]
    return Structure((m,) * k, tuple(targets)), t


def tight_structure(network: Network, m: int = 2) -> Structure | None:
    """The structure on which info-greedy attains ``1 / (1 + alpha(G))`` on ``network``
    (:func:`family_structure` with t = alpha + 1), or None when that family does not reach
    the bound (no maximum independent set I with a robot outside it that hears a robot of I
    or sends to none of I; always None when alpha = k, where ``independent``'s 1/k shows the
    bound is not attained)."""
    found = family_structure(network, m)
    if found is None:
        return None
    alpha = independence_number(information_dag(network)[0])
    return found[0] if alpha.exact and found[1] == alpha.value + 1 else None


@dataclass
class GraphRow:
    """One graph's worst case (module docstring)."""

    sizes: tuple[int, int, int]
    network: Network
    alpha: int
    bound: float
    tight: bool
    family: float | None
    ratio: float
    infimum: float
    attained: bool
    status: str
    instance: Instance | None
    oracles: dict[str, float] | None
    structures: int
    lp_solves: int
    seconds: float
    violation: str | None

    def to_dict(self) -> dict[str, Any]:

        return {"sizes": list(self.sizes), "graph": self.network.to_dict(), "alpha": self.alpha,
                "bound": self.bound, "tight_family": self.tight, "family_ratio": self.family,
                "ratio": self.ratio,
                "infimum": self.infimum, "attained": self.attained, "status": self.status,
                "oracles": self.oracles, "structures": self.structures,
                "lp_solves": self.lp_solves, "seconds": self.seconds, "violation": self.violation,
                "instance": None if self.instance is None else to_document(self.instance)}


def _solver(network: Network) -> Callable[[Instance], Any]:
    """info-greedy with ``network``, as :func:`mgc.search.verification.verify_ratio` runs it."""
    def run(instance: Instance):
        return solve(instance, method=_METHOD, graph=network)

    return run


def _with_idle_robots(worst: Worst, k: int) -> Worst:
    """``worst`` of a structure with fewer robots than the graph (an exhaustive phase of a
    sub-size: robots 0..k'-1 of the graph) with robots k'..k-1 added, one trajectory each
    covering nothing, so the instance has the graph's robots (candidate numbers, weights and
    the ratio are unchanged)."""
    S = worst.structure
    if S.k >= k:
        return worst
    extra = (0,) * (k - S.k)
    return dataclasses.replace(
        worst, structure=Structure(S.counts + (1,) * (k - S.k), S.targets),
        assignment=None if worst.assignment is None else tuple(worst.assignment) + extra,
        competitor=None if worst.competitor is None else tuple(worst.competitor) + extra)


def graph_worst(network: Network, m: int, n: int, *, levels: int | None = 1,
                solves: int | None = None, seconds: float | None = None, rng: int = 0,
                max_structures: int | None = None) -> GraphRow:
    """The exact adversary's worst ratio of info-greedy on ``network`` at (k, m, n), verified
    (module docstring)."""
    k = network.n_robots
    if k * m > 16:
        raise InvalidArgumentError("sizes", f"{k}x{m}x{n}", "the exact search takes k * m <= 16")
    alpha = independence_number(information_dag(network)[0])
    bound = 1.0 / (1.0 + alpha.value)
    family = family_structure(network, m, n)
    seed = None if family is None else family[0]
    kwargs = {} if max_structures is None else {"max_structures": max_structures}
    outcome = exact_search(_METHOD, k, m, n, levels=levels, solves=solves or (
        None if seconds else DEFAULT_SOLVES), seconds=seconds, rng=rng, stop_at=bound,
        options={"graph": network}, seeds=() if seed is None else (seed,), **kwargs)
    objective = Objective(_METHOD, "opt")
    inst, oracles, ratio = None, None, 1.0
    violation = None
    if outcome.worst is not None:
        inst, ver, _ = realise(_with_idle_robots(outcome.worst, k), objective, "info-greedy",
                               name=f"info-greedy-{network.name or 'graph'}-k{k}m{m}n{n}",
                               solvers={_METHOD: _solver(network)})
        ratio, oracles = ver.ratio, dict(ver.oracles)
        if ratio < bound * (1 - VALUE_TOL) - 1e-12:
            violation = (f"info-greedy/opt = {ratio:.12g} < 1/(1 + alpha) = {bound:.12g} on "
                         f"{network.edges}: contradicts the proof in mgc.solvers.decentralised")
    status = f"proven ({outcome.proof})" if outcome.proof else "upper bound"
    return GraphRow(sizes=(k, m, n), network=network, alpha=int(alpha.value), bound=bound,
                    tight=family is not None and family[1] == alpha.value + 1 and alpha.exact,
                    family=None if seed is None else 1.0 / family[1], ratio=ratio, infimum=outcome.infimum,
                    attained=outcome.attained, status=status, instance=inst, oracles=oracles,
                    structures=outcome.structures, lp_solves=outcome.lp_solves,
                    seconds=outcome.seconds, violation=violation)


def graph_table(sizes: Sequence[tuple[int, int, int]], graphs: str | Iterable[Network] = "all", *,
                levels: int | None = 1, solves: int | None = None, seconds: float | None = None,
                rng: int = 0, max_structures: int | None = None,
                progress: Callable[[str], None] | None = None) -> list[GraphRow]:
    """:func:`graph_worst` for every size (k, m, n) and every graph on k robots (``graphs``: a
    ``--graphs`` string, :func:`graphs_of`, or networks)."""
    rows = []
    for (k, m, n) in sizes:
        nets = graphs_of(graphs, k) if isinstance(graphs, str) else \
            [g for g in graphs if g.n_robots == k]
        for net in nets:
            row = graph_worst(net, m, n, levels=levels, solves=solves, seconds=seconds, rng=rng,
                              max_structures=max_structures)
            rows.append(row)
            if progress is not None:
                progress(f"{k}x{m}x{n} {_edges(net)}: {row.ratio:.6f} (bound {row.bound:.6f}) "
                         f"{row.status}")
    return rows


def _edges(net: Network) -> str:
    return " ".join(f"{u}>{v}" for u, v in net.edges) or "(none)"


def format_graph_rows(rows: Sequence[GraphRow], *, markdown: bool = False) -> str:
    """The table as aligned text or Markdown."""
    head = ("size", "graph (edges i>j: j sees i)", "alpha", "bound 1/(1+alpha)", "family 1/t",
            "worst ratio", "attained", "status", "structures", "LPs", "seconds")
    body = []
    for r in rows:
        worst = f"{r.ratio:.6f}" if math.isclose(r.ratio, r.infimum, rel_tol=0,
                                                     abs_tol=tolerances.VALUE_EQUAL) \
            else f"{r.infimum:.6f} (approached; instance {r.ratio:.6f})"
        body.append(("x".join(map(str, r.sizes)), _edges(r.network), str(r.alpha),
                     f"{r.bound:.6f}", "-" if r.family is None else f"{r.family:.6f}", worst,
                     "yes" if r.attained else "no (supremum)", r.status, str(r.structures),
                     str(r.lp_solves), f"{r.seconds:.1f}"))
    return render_table(head, body, markdown=markdown)


def summary(rows: Sequence[GraphRow]) -> dict[str, Any]:
    """Counts: graphs, tight family applies, bound met, ratio above the bound, violations."""
    met = [r for r in rows if r.ratio <= r.bound * (1 + tolerances.VALUE_EQUAL)]
    return {"graphs": len(rows), "tight_family": sum(r.tight for r in rows),
            "bound_met": len(met), "above_bound": len(rows) - len(met),
            "violations": sum(r.violation is not None for r in rows),
            "seconds": sum(r.seconds for r in rows)}
