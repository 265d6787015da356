"""Decentralised planning: methods in which each robot plans with what its radio tells it.

Every method here takes a communication model, ``graph=`` (a :class:`mgc.network.Network`
with its ``rounds``, a networkx graph, an ``mgc-network`` document, or None: the complete
graph, the paper's "the robots can communicate amongst each other at all times"), and
returns the same :class:`~mgc.Result` as the central methods: the assignment, its value, a
proven upper bound on OPT (B(w) of :mod:`mgc.objective` at the coverage of the assignment,
with its certificate w) and, in ``stats``, the messages sent (``messages``: point-to-point
deliveries, a broadcast to d neighbours counting d), the rounds used (``rounds``: rounds in
which a message was sent), the graph parameter of the guarantee (``alpha``, ``alpha_exact``),
the guarantee itself (``guarantee``, the same number as the record's
``guarantee.ratio(k, graph=...)``) and the guarantee the run itself proves
(``realised_guarantee``, at least as large; see below).

The methods
-----------
``info-greedy`` (sequential greedy on an information graph)
    Gharesifard and Smith (IEEE TCNS 2018, arXiv:1706.04082) and Grimsman, Ali, Hespanha and
    Marden (IEEE TCNS 2019, arXiv:1807.10639): robot j takes its best trajectory given the
    choices of its in-neighbours in a DAG. A directed graph is the DAG; an undirected one is
    oriented from the lower robot index to the higher. Robot j decides after its in-neighbours
    (round = its level, the nodes on a longest path to it); with R rounds, a robot deeper
    than R + 1 decides after round R with the choices that have arrived.
``parallel-greedy`` (Sun, Grimsman and Marden, ACC 2020, arXiv:2003.04364)
    the robots are split into phases that decide one after another; within a phase they
    decide simultaneously, each knowing the choices of the earlier phases that reach it (its
    neighbours in ``graph``). ``partition`` gives the phases; by default R + 1 phases of
    contiguous robot indices, sizes differing by at most one (Sun et al. find equal sizes
    best), or k phases of one robot when the rounds are unlimited (then it is sequential
    greedy in robot order).
``random-partition`` (after Corah and Michael, Autonomous Robots 43 (2019) 485-501,
    doi:10.1007/s10514-018-9778-6, whose DSGA assigns plans to subsets of robots in a fixed
    number of sequential planning rounds)
    ``parallel-greedy`` with the robots dealt to the phases at random (``rng``; the same seed,
    the same phases; None is seed 0).
``distributed-greedy`` (the greedy of Sung, Budhiraja, Williams and Tokekar, Autonomous
    Robots 2020, doi:10.1007/s10514-019-09856-1, arXiv:1812.11172)
    every round, each undecided robot broadcasts its best marginal gain given the choices it
    has heard of; a robot whose gain beats that of every undecided neighbour (ties: the lower
    robot index) takes its trajectory and broadcasts it. On a complete graph exactly one
    robot decides per round -- the one of largest gain -- so the assignment is Algorithm 1's.
    Undirected graphs only. When the rounds run out, the undecided robots decide at once with
    what they know.
``cbba`` (the consensus-based bundle algorithm of Choi, Brunet and How, IEEE T-RO 25 (2009)
    912-926, doi:10.1109/TRO.2009.2022423, with bundles of one trajectory)
    an auction per trajectory awarded: every unassigned robot bids its best marginal gain
    given the awards it knows; the winning bid (largest gain, ties to the lower index) is
    agreed by max-consensus, D rounds in a connected component of diameter D, and the winner
    takes its trajectory, which the consensus carries to everyone in the component. So on a
    connected graph with enough rounds the assignment is Algorithm 1's, in (k - 1) D rounds.
    Undirected graphs only. A faithful simplification: CBBA's asynchronous consensus with
    time stamps and bundles of several tasks is not modelled, because an MGC robot takes one
    trajectory and its "tasks" (targets) are shared, not exclusive.
``independent``
    every robot takes its best trajectory alone: no communication at all.

Guarantees (proven here)
------------------------
Write G for the undirected graph of who knew whose choice when deciding (the *information
graph*: robot j decided knowing the choices x_{N_j} of a set N_j of robots that decided
before it, and i ~ j when i is in N_j or j in N_i). Every method above makes each robot take
its best trajectory given x_{N_j}. Then, for weighted MGC,

    f(x) >= OPT / (1 + alpha(G)),                                                   (*)

alpha the independence number. Proof. f is weighted coverage over elements e (target,
quality level; :mod:`mgc.search.exact.structure`), f(x) = sum_e d_e [e covered]. For an
optimal x*, by monotonicity and submodularity
OPT <= f(x) + sum_j f(x*_j | x) <= f(x) + sum_j f(x*_j | x_{N_j}) <= f(x) + sum_j
f(x_j | x_{N_j}), the last because x_j is j's best given x_{N_j}. An element e covered by the
set A_e of robots counts d_e in f(x_j | x_{N_j}) exactly for the j in A_e with no robot of
N_j in A_e -- the sources of G restricted to A_e, which form an independent set of G. So
sum_j f(x_j | x_{N_j}) = sum_e d_e src(A_e) <= alpha(G) f(x).  QED. With full information
(G complete, alpha = 1) this is Fisher, Nemhauser and Wolsey's 1/2 for any order of the
robots (Tokekar et al.'s Theorem 2 for Algorithm 1's order).

The bound is attained on a graph with a maximum independent set I and a robot j outside I
that hears a robot of I or sends to none of I: the robots of I, blind to each other, choose a
shared target of value 1 over a private one of value 1; j's only target is the shared one,
which it either sees taken (and takes nothing, a tie) or takes unseen by I; so f = 1 and
OPT = alpha + 1 (:func:`mgc.search.exact.graphs.tight_structure` builds it; ``mgc worst
--methods info-greedy --graphs all`` runs the exact adversary on every small graph,
``benchmarks/results/worst_graphs.md``). It is not attained everywhere: with no
communication at all ``independent`` keeps 1/k (f(x) >= max_j f(x_j) >= sum_j f(x*_j) / k),
and the adversary's table has graphs whose worst ratio, found or proven at small sizes, lies
above (*).

``guarantee`` is (*) for the information graph the method's rules give *before* seeing the
data (``ratio(k, graph=...)`` of the record): info-greedy, parallel-greedy and cbba know it
exactly (for cbba: in each component the awarded robots form a chain and the robots left
when the rounds run out, U_c of them, see those but not each other, so alpha = sum over
components of max(1, ``|U_c|``)); random-partition uses alpha <= min(k, s alpha(C)) for phases of
at most s robots on the communication graph C (an independent set of the phases' graph has
no edge of C between phases, so one robot from each phase it meets is independent in C: it
meets at most alpha(C) phases, at most s robots each); distributed-greedy uses alpha(C) with
enough rounds (every edge of C carries a choice one way: neighbours never decide in the same
round) and alpha <= alpha(C) + ``|U|`` - 1 when at most ``|U|`` robots are left undecided, who decide
at once without each other's choices (an independent set keeps its robots outside U and one
of U, which together are independent in C). ``independent`` states 1/k.

Sung et al.'s condition shows in ``realised_guarantee``: when every two robots that can see
a common target hear each other, the robots covering an element form a clique of C, of which
distributed-greedy and cbba let one decide at a time knowing the earlier ones, so the run
proves 1/2 whatever alpha(C) is (tests/solvers/test_decentralised.py, on range graphs of
geometric instances). ``realised_guarantee`` is the proof's own sharper number for the run:
1 / (1 + max_e src(A_e)) (``independent``: 1 / max_e ``|A_e|``).

Ties are exact as in :mod:`mgc.solvers.greedy`: a robot's best trajectory has the largest
exact gain (lowest trajectory index on ties), and bids are compared exactly (as if a message
carried the exact gain), ties to the lower robot index; so on the complete graph
``distributed-greedy`` and ``cbba`` return exactly ``greedy``'s assignment, and
``info-greedy`` on the complete DAG in greedy's pick order does too
(tests/solvers/test_decentralised.py).

What is not here, and why
-------------------------
* Sung et al.'s *local algorithm* (max-min LPs; an O((1 + eps)(1 + 1/h)) approximation in
  O(h log 1/eps) rounds, where an O(x) approximation means at least c/x of OPT for some
  constant c, per their abstract): the paper's text was not available, so neither the
  algorithm's details nor the constant c could be checked; it is left out rather than
  approximated.
* The papers' own theorems: only their abstracts could be read (Gharesifard and Smith: lower
  bounds from a clique number, upper bounds from a chromatic number, of a graph of the
  information structure; Grimsman et al.: tight bounds, performance degrading "roughly" with
  the largest group of agents deciding independently; Sun et al.: bounds for the parallel
  version, equal phases best; Sung et al.: a 2-approximation in up to ``|R|`` rounds; Corah and
  Michael: SGA's bound plus a term for planning several robots at once; Choi et al.: 50%
  optimality in the worst case under conditions on the scores and the network). So every
  guarantee mgc states for these methods is (*), proven above for weighted MGC and checked by
  the tests and the exact adversary, and none of the papers' formulas is printed.

Running time: one best response costs O(nnz of the robot's trajectories); info-greedy,
parallel-greedy, random-partition and independent make k of them, distributed-greedy and cbba
one per undecided robot per award or round (O(k) each on a complete graph).
"""

from __future__ import annotations

import functools
import math
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

import mgc.network as network
from mgc.errors import InvalidArgumentError
from mgc.instance import Instance
from mgc.objective import coverage, dual_bound, evaluate, gain_errors, gain_terms
from mgc.result import Result, Status
from mgc.solvers.registry import Guarantee, Method

__all__ = ["info_greedy", "parallel_greedy", "random_partition", "distributed_greedy", "cbba",
           "independent", "information_dag", "phases", "decide", "Decision", "RobotView",
           "GRAPH_METHODS", "METHOD_NAMES"]


def _network():
    """The module :mod:`mgc.network`. Deferred: it imports networkx (0.35-0.75 s measured
    with ``-X importtime``), which every solve of every method would pay, because the registry
    imports this module to read its records."""

    return network


# ---------------------------------------------------------------------- one robot's view
class RobotView:
    """What one robot knows when it plans: its own trajectories' qualities (the rows of robot
    ``robot`` of ``instance``), the best quality each of its targets gets from the choices it
    has heard of, and its best response to them.

    ``instance`` is the round's shared instance (every robot sees the same targets) or a
    robot's own: one robot, its trajectories, valued on its own predictions of the targets,
    columns by target identity (the same column is the same target for every robot), as the
    simulator builds them from per-robot tracks. Choices are heard as *claims*, the targets
    and qualities of the trajectory chosen, as the chooser values them (:meth:`learn`).
    """

    __slots__ = ("inst", "robot", "lo", "m", "targets", "local", "q", "row", "cov", "heard",
                 "seconds")

    def __init__(self, instance: Instance, robot: int = 0):
        self.inst, self.robot = instance, int(robot)
        self.lo = int(instance.offsets[robot])
        hi = int(instance.offsets[robot + 1])
        self.m = hi - self.lo
        s, e = int(instance.indptr[self.lo]), int(instance.indptr[hi])
        self.targets, self.local = np.unique(instance.indices[s:e], return_inverse=True)
        self.q = instance.data[s:e]
        self.row = instance.entry_candidate[s:e] - self.lo
        self.cov = np.zeros(self.targets.size)
        self.heard: list[int] = []
        self.seconds = 0.0  # time spent on this robot's best responses

    def claims(self, trajectory: int) -> tuple[np.ndarray, np.ndarray]:
        """``(targets, qualities)`` of this robot's ``trajectory`` (what it tells others)."""
        c = self.lo + int(trajectory)
        s, e = int(self.inst.indptr[c]), int(self.inst.indptr[c + 1])
        return self.inst.indices[s:e], self.inst.data[s:e]

    def learn(self, source: int, targets: np.ndarray, qualities: np.ndarray) -> None:
        """Hear that robot ``source`` chose a trajectory reaching ``targets`` with
        ``qualities``."""
        self.heard.append(int(source))
        if not self.targets.size or not len(targets):
            return
        t = np.asarray(targets)
        pos = np.searchsorted(self.targets, t)
        ok = pos < self.targets.size
        ok[ok] = self.targets[pos[ok]] == t[ok]
        np.maximum.at(self.cov, pos[ok], np.asarray(qualities)[ok])

    def full_cov(self) -> np.ndarray:
        cov = np.zeros(self.inst.n_targets)
        cov[self.targets] = self.cov
        return cov

    def best(self) -> "_Bid":
        """The trajectory of largest exact gain given what the robot knows (lowest index on
        ties)."""
        t0 = time.perf_counter()
        inst = self.inst
        excess = np.maximum(self.q - self.cov[self.local], 0.0)
        g = np.bincount(self.row, weights=excess, minlength=self.m)
        cands = np.arange(self.lo, self.lo + self.m)
        err = gain_errors(inst, g, cands, exact=inst.exact_grid > 0)
        contenders = np.flatnonzero(g + err >= np.max(g - err))
        best = int(contenders[0])
        cov = None
        for c in contenders[1:]:
            c = int(c)
            if g[c] - err[c] > g[best] + err[best]:
                best = c
            elif g[c] + err[c] >= g[best] - err[best] and err[c] + err[best] > 0:
                cov = self.full_cov() if cov is None else cov
                if _sign(inst, cov, self.lo + c, inst, cov, self.lo + best) > 0:
                    best = c
        self.seconds += time.perf_counter() - t0
        return _Bid(self, best, float(g[best]), float(err[best]))


def _sign(inst_a: Instance, cov_a: np.ndarray, a: int, inst_b: Instance, cov_b: np.ndarray,
          b: int) -> int:
    """The exact sign of gain(a | cov_a) - gain(b | cov_b) on the float64 data."""
    terms = np.concatenate([gain_terms(inst_a, cov_a, a), -gain_terms(inst_b, cov_b, b)])
    d = math.fsum(terms.tolist())
    return (d > 0) - (d < 0)


class _Bid:
    """A robot's best trajectory and its gain (with the gain's error bound)."""

    __slots__ = ("view", "trajectory", "gain", "err", "robot")

    def __init__(self, view: RobotView, trajectory: int, gain: float, err: float):
        self.view, self.trajectory, self.gain, self.err = view, trajectory, gain, err
        self.robot = -1  # set by the run: the robot's index in the team

    def beats(self, other: "_Bid") -> bool:
        """Larger exact gain, or the same gain and the lower robot index."""
        if self.gain - self.err > other.gain + other.err:
            return True
        if other.gain - other.err > self.gain + self.err:
            return False
        if self.err + other.err > 0:
            a, b = self.view, other.view
            s = _sign(a.inst, a.full_cov(), a.lo + self.trajectory, b.inst, b.full_cov(),
                      b.lo + other.trajectory)
        else:
            s = (self.gain > other.gain) - (self.gain < other.gain)
        return s > 0 or (s == 0 and self.robot < other.robot)


# ---------------------------------------------------------------------- the run's record
class _Run:
    """Choices as they are made, who knew what, messages and rounds, over the robots'
    views (robot j of the team is ``views[j]``)."""

    def __init__(self, views: Sequence[RobotView]):
        self.views = list(views)
        k = len(self.views)
        self.k = k
        self.choice: list[int | None] = [None] * k      # trajectory of each robot
        self.knew: list[list[int]] = [[] for _ in range(k)]   # N_j: whose choice j knew
        self.messages = 0
        self.rounds = 0

    def bid(self, robot: int) -> _Bid:
        b = self.views[robot].best()
        b.robot = robot
        return b

    def decide(self, robot: int) -> int:
        x = self.bid(robot).trajectory
        self.take(robot, x)
        return x

    def take(self, robot: int, trajectory: int) -> None:
        self.choice[robot] = int(trajectory)
        self.knew[robot] = sorted(set(self.views[robot].heard))

    def tell(self, robot: int, listener: int) -> None:
        """``listener`` hears ``robot``'s choice (one delivery)."""
        t, q = self.views[robot].claims(self.choice[robot])
        self.views[listener].learn(robot, t, q)

    def claims(self) -> list[tuple[np.ndarray, np.ndarray]]:
        return [v.claims(x) for v, x in zip(self.views, self.choice)]


@dataclass
class Decision:
    """What a decentralised method decided over the robots' views: one trajectory per robot
    (``assignment``), the information graph's parameter and the guarantee, and the run's
    counts (``stats``: messages, rounds, realised guarantee, per-robot planning seconds)."""

    assignment: tuple[int, ...]
    alpha: Any
    guarantee: float
    stats: dict[str, Any]


def _decision(run: _Run, net, alpha, guarantee: float, extra: dict[str, Any], *,
              blind: bool = False) -> Decision:
    realised = _realised(run, blind)  # >= guarantee: the tests check it
    seconds = [v.seconds for v in run.views]
    stats = {"network": net.describe(), "messages": int(run.messages), "rounds": int(run.rounds),
             "alpha": int(alpha.value), "alpha_exact": bool(alpha.exact),
             "guarantee": float(guarantee), "realised_guarantee": float(realised),
             "information_edges": int(sum(len(n) for n in run.knew)),
             "robot_seconds_mean": float(np.mean(seconds)) if seconds else 0.0,
             "robot_seconds_max": float(np.max(seconds)) if seconds else 0.0, **extra}
    return Decision(tuple(int(x) for x in run.choice), alpha, float(guarantee), stats)


def _result(inst: Instance, name: str, decision: Decision, t0: float) -> Result:
    assignment = list(decision.assignment)
    objective = evaluate(inst, assignment)
    w = coverage(inst, assignment)
    bound = max(dual_bound(inst, w), objective)
    s = decision.stats
    return Result(method=name, status=Status.APPROXIMATE, objective=objective,
                  assignment=tuple(assignment), bound=bound, seconds=time.perf_counter() - t0,
                  message=f"{name}: objective >= OPT x {decision.guarantee:.6g} on this network "
                          f"({s['messages']} messages, {s['rounds']} rounds); bound B(w) at "
                          "the assignment's coverage",
                  stats=s, certificate=w)


def _realised(run: _Run, blind: bool) -> float:
    """The run's own guarantee: 1 / (1 + max_e src(A_e)) (module docstring), or
    1 / max_e ``|A_e|`` when every robot decided alone (``blind``), from the robots' claims."""
    claims = run.claims()
    lengths = np.array([len(t) for t, _ in claims], dtype=np.int64)
    if not lengths.sum():
        return 1.0
    tgt = np.concatenate([t for t, _ in claims])
    q = np.concatenate([c for _, c in claims])
    rob = np.repeat(np.arange(run.k), lengths)
    keep = q > 0
    tgt, q, rob = tgt[keep], q[keep], rob[keep]
    if not tgt.size:
        return 1.0
    knew = [set(n) for n in run.knew]
    order = np.lexsort((-q, tgt))
    tgt, q, rob = tgt[order], q[order], rob[order]
    cuts = np.flatnonzero(np.diff(tgt)) + 1
    worst = 0
    for a, b in zip(np.r_[0, cuts], np.r_[cuts, tgt.size]):
        members: list[int] = []
        for p in range(a, b):
            members.append(int(rob[p]))
            if p + 1 < b and q[p + 1] == q[p]:
                continue  # the same level: one element
            if blind:
                worst = max(worst, len(members))
            else:
                inside = set(members)
                worst = max(worst, sum(1 for r in members if not knew[r] & inside))
    if blind:
        return 1.0 / max(1, worst)
    return 1.0 / (1 + worst)


# ---------------------------------------------------------------------- structures
def information_dag(network):
    """The DAG ``info-greedy`` uses on ``network`` (an undirected graph oriented from the
    lower robot index to the higher) and each robot's level after the rounds (``(dag,
    level)``; a robot of level L decides after round L - 1; edges from a robot that cannot
    send in time are dropped). A directed graph with a cycle is an InvalidArgumentError."""
    nx = _network().nx
    g = network.graph
    if network.directed:
        if not nx.is_directed_acyclic_graph(g):
            cycle = [int(u) for u, _ in nx.find_cycle(g)]
            raise InvalidArgumentError("graph", " -> ".join(f"r{u}" for u in cycle + cycle[:1]),
                                       "an information graph must be acyclic (a DAG)")
        dag = nx.DiGraph(g)
    else:
        dag = nx.DiGraph()
        dag.add_nodes_from(range(network.n_robots))
        dag.add_edges_from((min(u, v), max(u, v)) for u, v in g.edges)
    return _cut(dag, _network().levels(dag), network.rounds)


def _cut(dag, level: dict[int, int], rounds: int | None):
    """Levels capped at rounds + 1 and the edges that still carry a choice in time."""
    nx = _network().nx
    if rounds is not None:
        level = {v: min(lv, rounds + 1) for v, lv in level.items()}
    out = nx.DiGraph()
    out.add_nodes_from(dag.nodes)
    out.add_edges_from((u, v) for u, v in dag.edges if level[u] < level[v])
    return out, level


def phases(n_robots: int, count: int) -> list[list[int]]:
    """``count`` phases of contiguous robot indices, sizes differing by at most one (the
    larger first)."""
    count = max(1, min(int(count), n_robots))
    size, extra = divmod(n_robots, count)
    out, start = [], 0
    for p in range(count):
        stop = start + size + (1 if p < extra else 0)
        out.append(list(range(start, stop)))
        start = stop
    return out


def _phase_count(network) -> int:
    k = network.n_robots
    return k if network.rounds is None else min(k, network.rounds + 1)


def _check_partition(partition: Any, k: int) -> list[list[int]]:
    if isinstance(partition, (str, bytes)) or not isinstance(partition, Sequence):
        raise InvalidArgumentError("partition", partition, "must be a list of phases (lists "
                                   "of robot indices), every robot in exactly one")
    seen: set[int] = set()
    out = []
    for p, part in enumerate(partition):
        if isinstance(part, (str, bytes)) or not isinstance(part, Sequence) or not part:
            raise InvalidArgumentError(f"partition[{p}]", part, "a phase is a non-empty list of robots")
        for r in part:
            if isinstance(r, bool) or not isinstance(r, (int, np.integer)) or not 0 <= r < k:
                raise InvalidArgumentError(f"partition[{p}]", list(part), f"robots are 0..{k - 1}")
            if int(r) in seen:
                raise InvalidArgumentError(f"partition[{p}]", list(part), f"robot {int(r)} is in two phases")
            seen.add(int(r))
        out.append([int(r) for r in part])
    if len(seen) != k:
        missing = sorted(set(range(k)) - seen)
        raise InvalidArgumentError("partition", partition, f"robot {missing[0]} is in no phase")
    return out


def _phase_dag(network, sets: list[list[int]]):
    """The information DAG of phases on ``network``: j hears i when i is in an earlier phase
    and a neighbour (an in-neighbour when directed); levels capped by the rounds."""
    nx = _network().nx
    level = {r: p + 1 for p, part in enumerate(sets) for r in part}
    dag = nx.DiGraph()
    dag.add_nodes_from(range(network.n_robots))
    g = network.graph
    pairs = g.edges if network.directed else [e for u, v in g.edges for e in ((u, v), (v, u))]
    dag.add_edges_from((u, v) for u, v in pairs if level[u] < level[v])
    return _cut(dag, level, network.rounds)


def _alpha_of(dag):
    return _network().independence_number(dag)


def _undirected(network, method: str):
    if network.directed:
        raise InvalidArgumentError("graph", "directed", f"{method} needs an undirected "
                                   "communication graph (radios that hear each other)")
    return network.graph


# ---------------------------------------------------------------------- guarantees
def _bound(alpha) -> float:
    return 1.0 / (1.0 + alpha.value)


def _info_alpha(k: int, graph: Any = None):
    net = _network().Network.of(graph, k)
    return _alpha_of(information_dag(net)[0])


def _parallel_alpha(k: int, graph: Any = None, partition: Any = None):
    net = _network().Network.of(graph, k)
    sets = phases(k, _phase_count(net)) if partition is None else _check_partition(partition, k)
    return _alpha_of(_phase_dag(net, sets)[0])


def _random_alpha(k: int, graph: Any = None):
    network = _network()
    net = network.Network.of(graph, k)
    size = max(len(p) for p in phases(k, _phase_count(net)))
    if net.is_complete:
        return network.Alpha(min(k, size), True)
    a = network.independence_number(net.graph)
    return network.Alpha(min(k, size * a.value), a.exact and size == 1)


def _undecided_bound(net, rounds: int | None) -> int:
    """The most robots distributed-greedy can leave undecided after ``rounds`` (every round
    one robot per component with undecided robots decides, at least)."""
    if rounds is None:
        return 0
    return sum(max(0, len(nodes) - rounds) for nodes, _ in _network().diameters(net.graph))


def _distributed_alpha(k: int, graph: Any = None):
    network = _network()
    net = network.Network.of(graph, k)
    _undirected(net, "distributed-greedy")
    a = network.independence_number(net.graph)
    left = _undecided_bound(net, net.rounds)
    if left <= 1:
        return a
    return network.Alpha(min(k, a.value + left - 1), False)  # an upper bound on alpha


def _cbba_plan(net) -> list[tuple[list[int], int, int]]:
    """Per component: (robots, rounds per award, awards within the rounds)."""
    out = []
    for nodes, d in _network().diameters(net.graph):
        per = max(1, d)
        awards = len(nodes) if net.rounds is None else min(len(nodes), net.rounds // per)
        out.append((nodes, per, awards))
    return out


def _cbba_alpha(k: int, graph: Any = None):
    network = _network()
    net = network.Network.of(graph, k)
    _undirected(net, "cbba")
    total = 0
    for nodes, _, awards in _cbba_plan(net):
        left = len(nodes) - awards
        total += left if left > 1 else 1
    return network.Alpha(total, True)


def _ratio(alpha_of):
    """The ratio function of a guarantee from its alpha function (same signature, so the
    registry passes it the options it takes)."""
    @functools.wraps(alpha_of)
    def ratio_of(k: int, **options: Any) -> float:
        return _bound(alpha_of(k, **options))

    return ratio_of


def _independent_ratio(k: int) -> float:
    return 1.0 / k
# ---------------------------------------------------------------------- the methods
def _leveled(run: _Run, dag, level: dict[int, int]) -> None:
    """Robots by level, each deciding on the choices of its in-neighbours in ``dag``."""
    for j in sorted(range(run.k), key=lambda r: (level[r], r)):
        for u in sorted(dag.predecessors(j)):
            run.tell(u, j)
        run.decide(j)
    run.messages = dag.number_of_edges()
    run.rounds = max({level[u] for u, _ in dag.edges}, default=0)


def _info(run: _Run, net, **_: Any) -> tuple[Any, float, dict[str, Any]]:
    dag, level = information_dag(net)
    alpha = _alpha_of(dag)
    _leveled(run, dag, level)
    return alpha, _bound(alpha), {"levels": [int(level[j]) for j in range(run.k)]}


def _parallel(run: _Run, net, partition: Any = None, **_: Any):
    k = run.k
    sets = phases(k, _phase_count(net)) if partition is None else _check_partition(partition, k)
    dag, level = _phase_dag(net, sets)
    alpha = _alpha_of(dag)
    _leveled(run, dag, level)
    return alpha, _bound(alpha), {"phases": [list(p) for p in sets]}


def _random(run: _Run, net, rng: Any = None, **_: Any):
    k = run.k
    gen = rng if isinstance(rng, np.random.Generator) else np.random.default_rng(0 if rng is None else rng)
    order = gen.permutation(k)
    sets = [sorted(int(order[r]) for r in part) for part in phases(k, _phase_count(net))]
    dag, level = _phase_dag(net, sets)
    alpha = _random_alpha(k, net)
    _leveled(run, dag, level)
    seed = None if isinstance(rng, np.random.Generator) else (0 if rng is None else int(rng))
    return alpha, _bound(alpha), {"phases": sets, "drawn_alpha": int(_alpha_of(dag).value),
                                  "seed": seed}


def _distributed(run: _Run, net, **_: Any):
    k = run.k
    g = _undirected(net, "distributed-greedy")
    nbrs = [sorted(g.neighbors(j)) for j in range(k)]
    undecided = set(range(k))
    exhausted = False
    while undecided:
        talking = [j for j in sorted(undecided) if any(i in undecided for i in nbrs[j])]
        for j in sorted(undecided - set(talking)):  # every neighbour has decided and told it
            run.decide(j)
            undecided.discard(j)
        if not talking:
            break
        if net.rounds is not None and run.rounds >= net.rounds:
            exhausted = True
            for j in talking:
                run.decide(j)
            break
        run.rounds += 1
        bids = {j: run.bid(j) for j in talking}
        run.messages += sum(len(nbrs[j]) for j in talking)
        winners = [j for j in talking
                   if all(bids[j].beats(bids[i]) for i in nbrs[j] if i in bids)]
        for j in winners:
            run.take(j, bids[j].trajectory)
            run.messages += len(nbrs[j])
        chosen = set(winners)
        for j in winners:
            for i in nbrs[j]:
                if i in undecided and i not in chosen:
                    run.tell(j, i)
        undecided -= chosen
    alpha = _distributed_alpha(k, net)
    return alpha, _bound(alpha), {"rounds_exhausted": exhausted}


def _cbba(run: _Run, net, **_: Any):
    k = run.k
    g = _undirected(net, "cbba")
    used = 0
    exhausted = False
    for nodes, per, awards in _cbba_plan(net):
        edges = g.subgraph(nodes).number_of_edges()
        left = list(nodes)
        given = spent = 0
        while len(left) > 1 and given < awards:
            bids = [run.bid(j) for j in left]
            win = bids[0]
            for b in bids[1:]:
                if b.beats(win):
                    win = b
            run.take(win.robot, win.trajectory)
            spent += per
            run.messages += per * 2 * edges
            left.remove(win.robot)
            for j in left:
                run.tell(win.robot, j)
            given += 1
        if len(left) > 1:
            exhausted = True
        for j in left:  # the last robot, or those left when the rounds ran out
            run.decide(j)
        used = max(used, spent)
    run.rounds = used
    alpha = _cbba_alpha(k, net)
    return alpha, _bound(alpha), {"rounds_exhausted": exhausted}


def _alone(run: _Run, net, **_: Any):
    for j in range(run.k):
        run.decide(j)
    return _network().Alpha(run.k, True), _independent_ratio(run.k), {}


_ALGORITHMS = {"info-greedy": _info, "parallel-greedy": _parallel, "random-partition": _random,
               "distributed-greedy": _distributed, "cbba": _cbba, "independent": _alone}


def decide(method: str, views: Sequence[RobotView], graph: Any = None, **options: Any) -> Decision:
    """Run the decentralised ``method`` over the robots' ``views`` (robot j of the team is
    ``views[j]``) on the communication ``graph`` (what :meth:`mgc.network.Network.of` takes;
    None: complete): the entry point for planners whose robots value the targets each their
    own way (the simulator's per-robot tracks). ``options``: ``partition`` for
    parallel-greedy, ``rng`` for random-partition. The guarantee (*) holds for the team's
    instance when every view is a robot of one shared instance (the solve methods below)."""
    if method not in _ALGORITHMS:
        raise InvalidArgumentError("method", method, f"not a decentralised method; known: "
                                   f"{', '.join(_ALGORITHMS)}")
    k = len(views)
    network = _network()
    if method == "independent":
        net = network.Network.from_edges(k, [], name="none", rounds=0)
    else:
        net = network.Network.of(graph, k)
    run = _Run(views)
    alpha, guarantee, extra = _ALGORITHMS[method](run, net, **options)
    return _decision(run, net, alpha, guarantee, extra, blind=method == "independent")


def _solve(instance: Instance, method: str, graph: Any = None, **options: Any) -> Result:
    t0 = time.perf_counter()
    views = [RobotView(instance, j) for j in range(instance.n_robots)]
    if method != "independent":
        graph = _network().Network.of(graph, instance.n_robots)
    return _result(instance, method, decide(method, views, graph, **options), t0)


def info_greedy(instance: Instance, *, graph: Any = None) -> Result:
    """Sequential greedy on an information DAG: each robot takes its best trajectory given its
    in-neighbours' choices (Gharesifard and Smith 2018; Grimsman et al. 2019).

    Guarantee: ``objective >= OPT / (1 + alpha(G))``, G the information graph used (module
    docstring): 1/2 on the complete DAG. ``graph``: a DAG (directed), or an undirected graph
    oriented from lower to higher robot index; default complete.
    """
    return _solve(instance, "info-greedy", graph)


def parallel_greedy(instance: Instance, *, graph: Any = None, partition: Any = None) -> Result:
    """Greedy in phases (Sun, Grimsman and Marden 2020): the robots of a phase decide at once,
    each on the choices of earlier phases that reach it.

    Guarantee: ``objective >= OPT / (1 + alpha(G))`` for the phases' information graph G: on
    the complete graph alpha is the largest phase. ``partition``: the phases, in order
    (default: rounds + 1 equal phases of contiguous indices; k phases with unlimited rounds).
    """
    return _solve(instance, "parallel-greedy", graph, partition=partition)


def random_partition(instance: Instance, *, graph: Any = None, rng: Any = None) -> Result:
    """``parallel-greedy`` with the robots dealt to the phases at random (after Corah and
    Michael 2019): rounds + 1 phases of equal size (k with unlimited rounds).

    Guarantee: ``objective >= OPT / (1 + min(k, s alpha(C)))`` for every draw, s the largest
    phase and C the communication graph (s on the complete graph); ``stats["alpha"]`` is that
    bound, ``realised_guarantee`` the draw's own. ``rng``: a seed or numpy Generator (None:
    seed 0).
    """
    return _solve(instance, "random-partition", graph, rng=rng)


def distributed_greedy(instance: Instance, *, graph: Any = None) -> Result:
    """Sung et al.'s distributed greedy: each round, the robots whose best gain beats every
    undecided neighbour's take their trajectory and tell their neighbours.

    Guarantee: ``objective >= OPT / (1 + alpha(C))`` with enough rounds (at most k), C the
    communication graph: 1/2 on the complete graph, where the assignment is Algorithm 1's.
    Fewer rounds: module docstring.
    """
    return _solve(instance, "distributed-greedy", graph)


def cbba(instance: Instance, *, graph: Any = None) -> Result:
    """CBBA with bundles of one trajectory (Choi, Brunet and How 2009): auctions whose
    winning bid is agreed by max-consensus over each connected component.

    Guarantee: ``objective >= OPT / (1 + alpha)``, alpha the number of components with
    enough rounds ((k - 1) D on a connected graph of diameter D): 1/2 on a connected graph,
    where the assignment is Algorithm 1's. Fewer rounds: module docstring.
    """
    return _solve(instance, "cbba", graph)


def independent(instance: Instance) -> Result:
    """Every robot takes its best trajectory alone (no communication).

    Guarantee: ``objective >= OPT / k`` (f(x) >= max_j f(x_j) >= sum_j f(x*_j) / k).
    """
    return _solve(instance, "independent")


# ---------------------------------------------------------------------- the records
def _statement(what: str) -> str:
    return (f"objective >= OPT / (1 + alpha(G)), {what} (proven in mgc.solvers.decentralised "
            "for weighted MGC; the papers' own bounds were not read); bound = B(w) at the "
            "assignment's coverage")


_SOURCE = "proof in mgc/solvers/decentralised.py (docstring); "
_GRAPH_HELP = ("the communication model: an mgc Network (with its rounds), a networkx graph "
               "over robots 0..k-1, an mgc-network document, or None for the complete graph")

#: The methods that take a communication graph.
GRAPH_METHODS = ("info-greedy", "parallel-greedy", "random-partition", "distributed-greedy", "cbba")
#: Every method of this module (:func:`decide` runs any of them over robots' views).
METHOD_NAMES = (*GRAPH_METHODS, "independent")


def _prepare(instance: Instance, options: dict[str, Any]) -> None:
    """Before :func:`mgc.solve` starts its clock: import networkx (not the solve's time)."""
    _network()


def _record(name: str, function, what: str, source: str, formula: str, alpha_of, summary: str,
            **option_help: str) -> Method:
    """The Method record of a decentralised method: guarantee (*) for ``alpha_of``'s graph."""
    return Method(name, function, "heuristic",
                  Guarantee(_statement(what), _SOURCE + source, formula, _ratio(alpha_of)),
                  summary, option_help={"graph": _GRAPH_HELP, **option_help}, prepare=_prepare)


METHODS = (
    _record("info-greedy", info_greedy,
            "G the information DAG as used (after the rounds); 1/2 on the complete DAG",
            "Gharesifard and Smith 2018, arXiv:1706.04082; Grimsman, Ali, Hespanha and Marden "
            "2019, arXiv:1807.10639", "1/(1 + alpha(G))", _info_alpha,
            "sequential greedy on an information DAG: each robot takes its best trajectory "
            "given its in-neighbours' choices (an undirected graph is oriented by robot index)"),
    _record("parallel-greedy", parallel_greedy,
            "G the phases' information graph on the network; alpha = the largest phase on the "
            "complete graph", "Sun, Grimsman and Marden 2020, arXiv:2003.04364",
            "1/(1 + alpha(G))", _parallel_alpha,
            "greedy in phases: the robots of a phase decide at once on the choices of earlier "
            "phases they hear (rounds + 1 equal phases by default)",
            partition="the phases in order, lists of robot indices (default: rounds + 1 equal "
                      "phases of contiguous robots)"),
    _record("random-partition", random_partition,
            "alpha(G) <= min(k, s alpha(C)) for phases of at most s robots on the "
            "communication graph C, for every draw",
            "Corah and Michael 2019, doi:10.1007/s10514-018-9778-6",
            "1/(1 + min(k, s alpha(C)))", _random_alpha,
            "parallel-greedy with the robots dealt to equal phases at random (rng)"),
    _record("distributed-greedy", distributed_greedy,
            "G the communication graph C with enough rounds (<= k); 1/2 and Algorithm 1's "
            "assignment on the complete graph",
            "Sung, Budhiraja, Williams and Tokekar 2020, doi:10.1007/s10514-019-09856-1",
            "1/(1 + alpha(C))", _distributed_alpha,
            "each round, robots whose best gain beats every undecided neighbour's take their "
            "trajectory and tell their neighbours (Sung et al.'s greedy)"),
    _record("cbba", cbba,
            "alpha(G) = the number of connected components with enough rounds; 1/2 and "
            "Algorithm 1's assignment on a connected graph",
            "Choi, Brunet and How 2009, doi:10.1109/TRO.2009.2022423", "1/(1 + alpha(G))",
            _cbba_alpha,
            "consensus-based auctions (CBBA, bundles of one trajectory): the best bid of each "
            "component is agreed by max-consensus and awarded, one robot per auction"),
    Method("independent", independent, "heuristic",
           Guarantee("objective >= OPT / k (each robot's best trajectory alone; f(x) >= "
                     "max_j f(x_j) >= sum_j f(x*_j) / k); bound = B(w) at the assignment's "
                     "coverage", "proof in mgc/solvers/decentralised.py (docstring)",
                     "1/k", _independent_ratio),
           "every robot takes its best trajectory alone: no communication", prepare=_prepare),
)
