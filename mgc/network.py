"""The communication model: which robot hears which, and for how many rounds.

The paper assumes "the robots can communicate amongst each other at all times" (Tokekar,
Isler and Franchi 2014, Section III) and leaves communication constraints to future work. A
:class:`Network` is that constraint as data, for the decentralised methods of
:mod:`mgc.solvers.decentralised`:

``graph``
    a :mod:`networkx` graph over the robots ``0 .. k-1`` (the instance's robot indices).
    Undirected: robots i and j exchange messages both ways (radios in range). Directed: an
    edge ``i -> j`` means j hears i; for ``info-greedy`` a directed graph is the
    *information graph* itself (j decides knowing i's choice) and must be acyclic.
``rounds``
    the communication rounds allowed (0: none, every robot plans alone), or None for as
    many as a method needs. In one round every robot may send one message to each
    neighbour; a message sent in round r is read before round r + 1. What a method does when
    the rounds run out is in its docstring; its guarantee is computed for the rounds given.

Make one with :meth:`Network.complete` (the paper's assumption; the default of every
decentralised method), :meth:`Network.from_edges`, :meth:`Network.from_positions` (robots
within ``comm_range`` metres of each other hear each other) or :meth:`Network.of` (a
networkx graph, a document, None). Bad input is an :class:`~mgc.errors.InvalidArgumentError`
naming the field.

Files
-----
``mgc-network`` version 1 is JSON (``mgc solve --graph FILE``)::

    {"format": "mgc-network", "version": 1, "robots": 4, "directed": false,
     "edges": [[0, 1], [1, 2], [2, 3]], "rounds": null, "name": "", "meta": {}}

``robots`` is k; ``edges`` pairs of robot indices (``[i, j]`` is ``i -> j`` when directed);
``rounds`` an integer >= 0 or null; ``name`` and ``meta`` (free-form JSON) are optional.
Unknown keys, self-loops, repeated edges and indices outside ``0 .. k-1`` are errors naming
the field. Files are written atomically, edges sorted, so the same network gives the same
bytes.

Graph parameters
----------------
The guarantees of the decentralised methods are functions of the graph:
:func:`independence_number` (exact by branch and bound on components of at most
:data:`EXACT_COMPONENT_LIMIT` robots within :data:`EXACT_BRANCH_LIMIT` branches -- the
problem is NP-hard -- else an upper bound by a greedy clique cover, flagged ``exact=False``:
a guarantee computed from an upper bound on alpha is still a proven, if weaker, guarantee),
:func:`levels` (longest paths of a DAG: the round in which each robot of ``info-greedy``
decides) and :func:`diameters` (of the connected components).

>>> net = Network.from_edges(4, [(0, 1), (1, 2), (2, 3)])
>>> net.n_robots, net.edges, independence_number(net.graph)
(4, ((0, 1), (1, 2), (2, 3)), Alpha(value=2, exact=True))
>>> Network.from_positions([[0, 0], [3, 0], [10, 0]], 4.0).edges
((0, 1),)
"""

from __future__ import annotations

import json
import math
import numbers
import os
from collections.abc import Iterable, Mapping, Sequence
from typing import Any, NamedTuple

import networkx as nx
import numpy as np

from mgc._moved import moved
from mgc.errors import FormatError, InvalidArgumentError
from mgc.files import check_depth, parse_document, read_text, write_text_atomic

__all__ = ["Network", "FORMAT", "VERSION", "Alpha", "independence_number", "levels",
           "diameters", "load_network", "save_network",
           "EXACT_COMPONENT_LIMIT", "EXACT_BRANCH_LIMIT"]

FORMAT = "mgc-network"
VERSION = 1

#: Components up to this many robots get an exact independence number (branch and bound) ...
EXACT_COMPONENT_LIMIT = 128
#: ... unless the branch and bound takes more than this many branches.
EXACT_BRANCH_LIMIT = 200_000

_KEYS = ("format", "version", "robots", "directed", "edges", "rounds", "name", "meta")


def _robot_count(value: Any, field: str = "robots") -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or int(value) < 1:
        raise InvalidArgumentError(field, value, "must be an integer >= 1 (the number of robots)")
    return int(value)


def _rounds(value: Any, field: str = "rounds") -> int | None:
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or int(value) < 0:
        raise InvalidArgumentError(field, value, "must be an integer >= 0 or None (as many as "
                                   "the method needs)")
    return int(value)


class Network:
    """A communication graph over ``n_robots`` robots and the rounds allowed (module docstring).

    Immutable: the graph is a frozen copy (``networkx.freeze``). Two networks are equal when
    they have the same robots, direction, edges and rounds (the name does not count).
    """

    __slots__ = ("_graph", "_rounds", "_name", "_edges")

    def __init__(self, graph: nx.Graph, *, rounds: int | None = None, name: str = "",
                 field: str = "graph") -> None:
        if not isinstance(graph, nx.Graph):
            raise InvalidArgumentError(field, type(graph).__name__,
                                       "must be a networkx Graph or DiGraph over the robots")
        if graph.is_multigraph():
            raise InvalidArgumentError(field, type(graph).__name__, "must not be a multigraph")
        k = graph.number_of_nodes()
        if k < 1:
            raise InvalidArgumentError(field, [], "needs at least one robot (node)")
        nodes = set(graph.nodes)
        bad = [v for v in graph.nodes if isinstance(v, bool) or not isinstance(v, numbers.Integral)]
        if bad or nodes != set(range(k)):
            wrong = bad[0] if bad else sorted(nodes - set(range(k)), key=repr)[0]
            raise InvalidArgumentError(f"{field}.nodes", wrong,
                                       f"nodes must be the robot indices 0..{k - 1}")
        loops = list(nx.selfloop_edges(graph))
        if loops:
            raise InvalidArgumentError(f"{field}.edges", list(loops[0]), "a robot cannot be its own neighbour")
        if not isinstance(name, str):
            raise InvalidArgumentError("name", name, "must be a string")
        g = (nx.DiGraph() if graph.is_directed() else nx.Graph())
        g.add_nodes_from(range(k))
        g.add_edges_from((int(u), int(v)) for u, v in graph.edges)
        self._graph = nx.freeze(g)
        self._rounds = _rounds(rounds)
        self._name = name
        edges = [(int(u), int(v)) for u, v in g.edges]
        if not g.is_directed():
            edges = [(min(e), max(e)) for e in edges]
        self._edges = tuple(sorted(edges))

    # ------------------------------------------------------------------ constructors
    @classmethod
    def complete(cls, n_robots: int, *, rounds: int | None = None, directed: bool = False) -> "Network":
        """Everyone hears everyone (the paper's assumption). ``directed``: the complete DAG
        ``i -> j`` for i < j (every robot knows the choices of all lower-index robots)."""
        k = _robot_count(n_robots, "n_robots")
        g = nx.complete_graph(k)
        if directed:
            g = nx.DiGraph([(i, j) for i in range(k) for j in range(i + 1, k)])
            g.add_nodes_from(range(k))
        return cls(g, rounds=rounds, name="complete")

    @classmethod
    def from_edges(cls, n_robots: int, edges: Iterable[Sequence[int]], *, directed: bool = False,
                   rounds: int | None = None, name: str = "", field: str = "edges") -> "Network":
        """The graph on robots ``0 .. n_robots-1`` with ``edges`` (pairs of robot indices);
        a repeated edge, a self-loop or an index out of range is an error naming it."""
        k = _robot_count(n_robots, "robots")
        g = nx.DiGraph() if directed else nx.Graph()
        g.add_nodes_from(range(k))
        if isinstance(edges, (str, bytes, Mapping)) or not isinstance(edges, Iterable):
            raise InvalidArgumentError(field, edges, "must be a list of [i, j] pairs")
        for p, e in enumerate(edges):
            where = f"{field}[{p}]"
            if isinstance(e, (str, bytes, Mapping)) or not isinstance(e, Sequence) or len(e) != 2:
                raise InvalidArgumentError(where, e, "an edge is a pair [i, j] of robot indices")
            u, v = e
            for x in (u, v):
                if isinstance(x, bool) or not isinstance(x, numbers.Integral) or not 0 <= int(x) < k:
                    raise InvalidArgumentError(where, list(e), f"robot indices must be in 0..{k - 1}")
            u, v = int(u), int(v)
            if u == v:
                raise InvalidArgumentError(where, [u, v], "a robot cannot be its own neighbour")
            if g.has_edge(u, v):
                raise InvalidArgumentError(where, [u, v], "the edge is listed twice")
            g.add_edge(u, v)
        return cls(g, rounds=rounds, name=name)

    @classmethod
    def from_positions(cls, positions: Any, comm_range: float, *, rounds: int | None = None,
                       name: str = "") -> "Network":
        """Robots within ``comm_range`` (metres, Euclidean, in the plane of the first two
        coordinates) of each other hear each other: an undirected unit-disk graph. A range of
        0 connects nobody (unless two robots share a position), ``inf`` everyone."""
        try:
            xy = np.asarray(positions, dtype=np.float64)
        except (TypeError, ValueError):
            raise InvalidArgumentError("positions", positions, "must be a (k, 2) array of numbers") from None
        if xy.ndim != 2 or xy.shape[0] < 1 or xy.shape[1] < 2:
            raise InvalidArgumentError("positions", xy.shape, "must be a (k, 2) or (k, 3) array")
        xy = xy[:, :2]
        if not np.all(np.isfinite(xy)):
            i = int(np.flatnonzero(~np.isfinite(xy).all(axis=1))[0])
            raise InvalidArgumentError(f"positions[{i}]", xy[i].tolist(), "must be finite")
        if isinstance(comm_range, bool) or not isinstance(comm_range, numbers.Real) \
                or math.isnan(comm_range) or comm_range < 0:
            raise InvalidArgumentError("comm_range", comm_range, "must be a number >= 0 (metres)")
        k = xy.shape[0]
        g = nx.Graph()
        g.add_nodes_from(range(k))
        if math.isinf(comm_range):
            g.add_edges_from((i, j) for i in range(k) for j in range(i + 1, k))
        else:
            # Deferred: scipy.spatial takes ~1 s to import (measured with -X importtime on
            # the loaded 2-core machine); only a range graph needs it.
            from scipy.spatial import cKDTree

            pairs = cKDTree(xy).query_pairs(float(comm_range), output_type="ndarray")
            g.add_edges_from(map(tuple, pairs.tolist()))
        return cls(g, rounds=rounds, name=name or f"range {comm_range:g} m")

    @classmethod
    def of(cls, value: Any, n_robots: int | None = None, *, field: str = "graph") -> "Network":
        """``value`` as a Network: a Network, a networkx graph, an ``mgc-network`` document
        (a dict) or None (the complete graph on ``n_robots``). With ``n_robots``, a network
        over another number of robots is an error."""
        if value is None:
            if n_robots is None:
                raise InvalidArgumentError(field, None, "give a graph or the number of robots")
            return cls.complete(n_robots)
        if isinstance(value, Network):
            net = value
        elif isinstance(value, nx.Graph):
            net = cls(value, field=field)
        elif isinstance(value, Mapping):
            net = cls.from_dict(value)
        else:
            raise InvalidArgumentError(field, type(value).__name__, "must be an mgc Network, a "
                                       "networkx graph over the robots 0..k-1, an mgc-network "
                                       "document or None (the complete graph)")
        if n_robots is not None and net.n_robots != n_robots:
            raise InvalidArgumentError(field, f"{net.n_robots} robots",
                                       f"the instance has {n_robots} robots")
        return net

    # ------------------------------------------------------------------ views
    @property
    def graph(self) -> nx.Graph:
        """The (frozen) networkx graph."""
        return self._graph

    @property
    def n_robots(self) -> int:
        return self._graph.number_of_nodes()

    @property
    def directed(self) -> bool:
        return self._graph.is_directed()

    @property
    def rounds(self) -> int | None:
        return self._rounds

    @property
    def name(self) -> str:
        return self._name

    @property
    def edges(self) -> tuple[tuple[int, int], ...]:
        """Sorted edges (``(i, j)`` with i < j when undirected)."""
        return self._edges

    @property
    def is_complete(self) -> bool:
        k = self.n_robots
        if self.directed:
            return self._graph.number_of_edges() == k * (k - 1) // 2 and \
                all(u < v for u, v in self._edges)
        return len(self._edges) == k * (k - 1) // 2

    def undirected(self) -> nx.Graph:
        """The underlying undirected graph (a directed edge either way becomes one edge)."""
        return self._graph.to_undirected(as_view=False) if self.directed else nx.Graph(self._graph)

    def with_rounds(self, rounds: int | None) -> "Network":
        """The same graph with ``rounds`` allowed."""
        return Network(self._graph, rounds=rounds, name=self._name)

    def neighbours(self, robot: int) -> list[int]:
        """The robots ``robot`` hears (in-neighbours when directed), sorted."""
        g = self._graph
        return sorted(g.predecessors(robot)) if self.directed else sorted(g.neighbors(robot))

    def describe(self) -> dict[str, Any]:
        """Short facts for a result's ``stats``: robots, direction, edges, rounds."""
        return {"robots": self.n_robots, "directed": self.directed, "edges": len(self._edges),
                "rounds": self._rounds, "complete": self.is_complete}

    # ------------------------------------------------------------------ documents
    def to_dict(self) -> dict[str, Any]:
        """The ``mgc-network`` document (module docstring)."""
        return {"format": FORMAT, "version": VERSION, "robots": self.n_robots,
                "directed": self.directed, "edges": [list(e) for e in self._edges],
                "rounds": self._rounds, "name": self._name, "meta": {}}

    @classmethod
    def from_dict(cls, doc: Mapping[str, Any], *, source: str | None = None) -> "Network":
        """Read an ``mgc-network`` document; errors name the field (and ``source``)."""
        try:
            if not isinstance(doc, Mapping):
                raise InvalidArgumentError("graph", type(doc).__name__, "must be a JSON object")
            if doc.get("format") != FORMAT:
                raise InvalidArgumentError("format", doc.get("format"), f"expected {FORMAT!r}")
            if doc.get("version") != VERSION:
                raise InvalidArgumentError("version", doc.get("version"),
                                           f"this mgc reads {FORMAT} version {VERSION}")
            unknown = sorted(set(doc) - set(_KEYS), key=str)
            if unknown:
                raise InvalidArgumentError(str(unknown[0]), doc[unknown[0]],
                                           f"unknown key (keys: {', '.join(_KEYS)})")
            for key in ("robots", "edges"):
                if key not in doc:
                    raise InvalidArgumentError(key, None, "required")
            directed = doc.get("directed", False)
            if not isinstance(directed, bool):
                raise InvalidArgumentError("directed", directed, "must be true or false")
            name = doc.get("name", "")
            if not isinstance(name, str):
                raise InvalidArgumentError("name", name, "must be a string")
            meta = doc.get("meta", {})
            if not isinstance(meta, Mapping):
                raise InvalidArgumentError("meta", meta, "must be a JSON object")
            check_depth(dict(meta), "meta", start=1)
            k = _robot_count(doc["robots"])
            return cls.from_edges(k, doc["edges"], directed=directed,
                                  rounds=_rounds(doc.get("rounds")), name=name)
        except InvalidArgumentError as exc:
            raise (exc.with_source(source) if source else exc) from None

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Network):
            return NotImplemented
        return (self.n_robots, self.directed, self._edges, self._rounds) == \
            (other.n_robots, other.directed, other._edges, other._rounds)

    def __hash__(self) -> int:
        return hash((self.n_robots, self.directed, self._edges, self._rounds))

    def __repr__(self) -> str:
        kind = "directed" if self.directed else "undirected"
        rounds = "unlimited" if self._rounds is None else self._rounds
        name = f" {self._name!r}" if self._name else ""
        return (f"<Network{name}: {self.n_robots} robots, {len(self._edges)} {kind} edges, "
                f"rounds {rounds}>")

    def __reduce__(self):
        return (_rebuild, (self.to_dict(),))


def _rebuild(doc: dict[str, Any]) -> Network:
    return Network.from_dict(doc)


def load_network(path: str | os.PathLike[str]) -> Network:
    """Read an ``mgc-network`` file (errors name the file and the field)."""
    source = os.fspath(path)
    doc, _ = parse_document(read_text(path), FORMAT, source=str(source))
    try:
        return Network.from_dict(doc, source=str(source))
    except InvalidArgumentError as exc:
        raise FormatError(exc.field, exc.value, exc.reason, source=str(source)) from None


def save_network(network: Network, path: str | os.PathLike[str]) -> None:
    """Write ``network`` as an ``mgc-network`` file (atomically; the same network, the same
    bytes)."""
    if not isinstance(network, Network):
        raise InvalidArgumentError("network", type(network).__name__, "must be an mgc Network")
    write_text_atomic(path, json.dumps(network.to_dict(), sort_keys=True, indent=1) + "\n")


# ---------------------------------------------------------------------- graph parameters
class Alpha(NamedTuple):
    """An independence number: ``value`` is alpha when ``exact``, else an upper bound on it."""

    value: int
    exact: bool


class _OutOfBranches(Exception):
    pass


def _component_of(adj: list[int], mask: int) -> int:
    """The connected component (bitmask) of the lowest vertex of ``mask`` within ``mask``."""
    low = mask & -mask
    comp, frontier = low, low
    while frontier:
        v = (frontier & -frontier).bit_length() - 1
        frontier &= frontier - 1
        new = adj[v] & mask & ~comp
        comp |= new
        frontier |= new
    return comp


def _mis_exact(adj: list[int], budget: list[int]) -> int:
    """The size of a maximum independent set of the graph with adjacency bitmasks ``adj``
    (branch and bound: components apart; a vertex of degree <= 1 is in some maximum
    independent set; else branch on a vertex of largest degree)."""
    memo: dict[int, int] = {}

    def rec(mask: int) -> int:
        if mask == 0:
            return 0
        hit = memo.get(mask)
        if hit is not None:
            return hit
        budget[0] -= 1
        if budget[0] < 0:
            raise _OutOfBranches
        comp = _component_of(adj, mask)
        if comp != mask:
            out = rec(comp) + rec(mask & ~comp)
            memo[mask] = out
            return out
        best_v, best_d = -1, -1
        m = mask
        while m:
            low = m & -m
            v = low.bit_length() - 1
            m ^= low
            d = (adj[v] & mask).bit_count()
            if d <= 1:
                out = 1 + rec(mask & ~(adj[v] | low))
                memo[mask] = out
                return out
            if d > best_d:
                best_v, best_d = v, d
        bit = 1 << best_v
        out = max(rec(mask & ~bit), 1 + rec(mask & ~(adj[best_v] | bit)))
        memo[mask] = out
        return out

    return rec((1 << len(adj)) - 1)


def _clique_cover_size(g: nx.Graph) -> int:
    """The number of cliques of a greedy clique cover of ``g``: an upper bound on alpha (an
    independent set has at most one robot in each clique)."""
    left = set(g.nodes)
    count = 0
    for v in sorted(g.nodes, key=lambda u: (-g.degree(u), u)):
        if v not in left:
            continue
        clique = {v}
        for u in sorted(set(g.neighbors(v)) & left, key=lambda w: (-g.degree(w), w)):
            if all(g.has_edge(u, w) for w in clique):
                clique.add(u)
        left -= clique
        count += 1
    return count


def independence_number(graph: nx.Graph, *, component_limit: int = EXACT_COMPONENT_LIMIT,
                        branch_limit: int = EXACT_BRANCH_LIMIT) -> Alpha:
    """alpha(G): the most robots no two of which are adjacent (in the underlying undirected
    graph). Exact per connected component of at most ``component_limit`` robots within
    ``branch_limit`` branches; otherwise that component's greedy clique cover, an upper bound
    (``exact=False``). Time: exponential in the worst case, fast on sparse graphs.

    >>> independence_number(nx.cycle_graph(5)), independence_number(nx.empty_graph(3))
    (Alpha(value=2, exact=True), Alpha(value=3, exact=True))
    """
    g = graph.to_undirected(as_view=True) if graph.is_directed() else graph
    total, exact = 0, True
    for comp in nx.connected_components(g):
        nodes = sorted(comp)
        s = len(nodes)
        if s <= 2:
            total += 1
            continue
        sub = g.subgraph(nodes)
        if sub.number_of_edges() == s * (s - 1) // 2:
            total += 1
            continue
        if s <= component_limit:
            index = {v: i for i, v in enumerate(nodes)}
            adj = [0] * s
            for u, v in sub.edges:
                adj[index[u]] |= 1 << index[v]
                adj[index[v]] |= 1 << index[u]
            try:
                total += _mis_exact(adj, [branch_limit])
                continue
            except _OutOfBranches:
                pass
        total += _clique_cover_size(sub)
        exact = False
    return Alpha(total, exact)


def levels(dag: nx.DiGraph) -> dict[int, int]:
    """Level of each node of a DAG: 1 for a node without in-neighbours, else one more than
    its highest in-neighbour (the number of nodes on a longest path ending there)."""
    out: dict[int, int] = {}
    for v in nx.topological_sort(dag):
        out[v] = 1 + max((out[u] for u in dag.predecessors(v)), default=0)
    return out


def diameters(graph: nx.Graph) -> list[tuple[list[int], int]]:
    """``(robots, diameter)`` of each connected component of an undirected graph, in order of
    their lowest robot (a single robot has diameter 0)."""
    out = []
    for comp in sorted(nx.connected_components(graph), key=min):
        nodes = sorted(comp)
        s = len(nodes)
        sub = graph.subgraph(nodes)
        if s == 1:
            d = 0
        elif sub.number_of_edges() == s * (s - 1) // 2:
            d = 1  # complete: no search needed
        else:
            d = nx.diameter(sub)
        out.append((nodes, int(d)))
    return out


# Moved up a layer (they rebuild a generated scene and read robots CSVs): mgc.importing.networks.
__getattr__ = moved(__name__, {"robot_positions": "mgc.importing.networks:robot_positions",
                               "comm_network": "mgc.importing.networks:comm_network"})
