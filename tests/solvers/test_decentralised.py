"""The decentralised methods: their central counterparts, literal re-implementations in exact
arithmetic, their guarantees on random graphs and instances (brute force and ilp), rounds and
messages, and bad input."""

from __future__ import annotations

import itertools
from fractions import Fraction

import networkx as nx
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import mgc
from mgc.errors import InvalidArgumentError
from mgc.generators import generate, random_instance
from mgc.network import Network
from mgc.solvers import method_info
from mgc.solvers.decentralised import GRAPH_METHODS, information_dag, phases
from mgc.testing import instances

ALL = (*GRAPH_METHODS, "independent")


# ---------------------------------------------------------------------- literal versions
def _rows(inst):
    """Per candidate, {target: Fraction(quality)} (exact values of the float64 data)."""
    out = []
    for c in range(inst.n_candidates):
        lo, hi = inst.indptr[c], inst.indptr[c + 1]
        out.append({int(t): Fraction(float(q)) for t, q in zip(inst.indices[lo:hi], inst.data[lo:hi])})
    return out


def _gain(rows, c, chosen):
    cov = {}
    for d in chosen:
        for t, q in rows[d].items():
            cov[t] = max(cov.get(t, Fraction(0)), q)
    return sum((max(Fraction(0), q - cov.get(t, Fraction(0))) for t, q in rows[c].items()),
               Fraction(0))


def _best(inst, rows, j, chosen):
    lo, hi = int(inst.offsets[j]), int(inst.offsets[j + 1])
    gains = [_gain(rows, c, chosen) for c in range(lo, hi)]
    x = max(range(hi - lo), key=lambda i: (gains[i], -i))
    return lo + x, gains[x]


def literal_scheduled(inst, order, knows):
    """Robots in ``order``, robot j best-responding to the choices of ``knows[j]``."""
    rows, choice = _rows(inst), {}
    for j in order:
        choice[j] = _best(inst, rows, j, [choice[i] for i in knows[j]])[0]
    return tuple(choice[j] - int(inst.offsets[j]) for j in range(inst.n_robots))


def literal_distributed(inst, g: nx.Graph):
    rows, k = _rows(inst), inst.n_robots
    choice, heard = {}, {j: [] for j in range(k)}
    while len(choice) < k:
        left = [j for j in range(k) if j not in choice]
        bids = {j: _best(inst, rows, j, [choice[i] for i in heard[j]]) for j in left}
        win = [j for j in left if all((bids[j][1], -j) > (bids[i][1], -i)
                                      for i in g.neighbors(j) if i in bids)]
        for j in win:
            choice[j] = bids[j][0]
        for j in win:
            heard.update({i: heard[i] + [j] for i in g.neighbors(j) if i not in choice})
    return tuple(choice[j] - int(inst.offsets[j]) for j in range(k))


def literal_cbba(inst, g: nx.Graph):
    rows, choice = _rows(inst), {}
    for comp in nx.connected_components(g):
        awarded = []
        left = sorted(comp)
        while left:
            bids = {j: _best(inst, rows, j, [choice[i] for i in awarded]) for j in left}
            j = max(left, key=lambda r: (bids[r][1], -r))
            choice[j] = bids[j][0]
            awarded.append(j)
            left.remove(j)
    return tuple(choice[j] - int(inst.offsets[j]) for j in range(inst.n_robots))


def _opt(inst):
    return max(mgc.evaluate(inst, a) for a in itertools.product(*(range(int(m)) for m in inst.trajectory_counts)))


# ---------------------------------------------------------------------- strategies
@st.composite
def networks(draw, k: int, directed: bool | None = None, rounds: bool = False):
    d = draw(st.booleans()) if directed is None else directed
    pairs = [(i, j) for i in range(k) for j in range(i + 1, k)]
    keep = draw(st.lists(st.booleans(), min_size=len(pairs), max_size=len(pairs)))
    edges = [p for p, b in zip(pairs, keep) if b]
    if d:  # a DAG in a random topological order
        perm = draw(st.permutations(range(k)))
        edges = [(perm[i], perm[j]) for i, j in edges]
    r = draw(st.one_of(st.none(), st.integers(0, k))) if rounds else None
    return Network.from_edges(k, edges, directed=d, rounds=r)


@st.composite
def cases(draw, directed: bool | None = None, rounds: bool = True, max_robots: int = 5):
    inst = draw(instances(robots=(1, max_robots), trajectories=(1, 3), targets=(0, 6)))
    return inst, draw(networks(inst.n_robots, directed, rounds))


FIXED = {
    "tied": mgc.Instance.from_covers([[{0: 1.0, 1: 1.0}, {1: 1.0, 2: 1.0}, {2: 1.0, 0: 1.0}]] * 3,
                                     n_targets=3),
    "near-tie": mgc.Instance.from_covers([[{0: 1.0}, {1: 1.0 + 1e-11}], [{1: 1.0}, {0: 1.0 - 1e-11}]],
                                         n_targets=2),
    "float-tie": mgc.Instance.from_covers([[{0: 0.1, 1: 0.2}, {2: 0.3}], [{2: 0.3}, {0: 0.3}]],
                                          n_targets=3),
    "weighted-trap": generate("weighted-trap", eps=0.1, robots=4, seed=0),
    "unweighted-trap": generate("unweighted-trap", n=3, seed=0),
    "lp-gap": generate("lp-gap", k=3, seed=0),
    "random": random_instance(6, 3, 12, density=0.5, rng=3),
    "integer": random_instance(5, 3, 8, density=0.6, quality="integer", scale=3, rng=5),
    "geometric": generate("geometric", k=8, m=9, n=50, seed=0),
    "no-targets": mgc.Instance.from_covers([[{}, {}], [{}]], n_targets=0),
}


# ---------------------------------------------------------------------- central counterparts
@pytest.mark.parametrize("name", list(FIXED))
def test_complete_graph_gives_the_central_answers(name):
    """With the complete graph and unlimited rounds: distributed-greedy and cbba return exactly
    greedy's assignment; info-greedy on the complete DAG in greedy's pick order too;
    info-greedy on the complete graph, parallel-greedy and random-partition are sequential
    greedy (in robot order, or the drawn order); with no rounds, everyone is independent."""
    inst = FIXED[name]
    k = inst.n_robots
    g = mgc.solve(inst, method="greedy")
    assert mgc.solve(inst, method="distributed-greedy").assignment == g.assignment
    assert mgc.solve(inst, method="cbba").assignment == g.assignment
    order = g.stats["order"]
    dag = Network.from_edges(k, [(order[a], order[b]) for a in range(k) for b in range(a + 1, k)],
                             directed=True)
    assert mgc.solve(inst, method="info-greedy", graph=dag).assignment == g.assignment
    seq = literal_scheduled(inst, range(k), {j: list(range(j)) for j in range(k)})
    assert mgc.solve(inst, method="info-greedy").assignment == seq
    assert mgc.solve(inst, method="parallel-greedy").assignment == seq
    r = mgc.solve(inst, method="random-partition", rng=7)
    drawn = [p[0] for p in r.stats["phases"]]
    assert r.assignment == literal_scheduled(inst, drawn, {j: drawn[:drawn.index(j)] for j in drawn})
    alone = literal_scheduled(inst, range(k), {j: [] for j in range(k)})
    assert mgc.solve(inst, method="independent").assignment == alone
    for m in GRAPH_METHODS:
        assert mgc.solve(inst, method=m, graph=Network.complete(k, rounds=0)).assignment == alone, m


@settings(max_examples=60)
@given(cases())
def test_every_method_matches_its_literal_version(case):
    """Each method against a literal re-implementation in exact rational arithmetic, on any
    graph (unlimited rounds for the consensus methods)."""
    inst, net = case
    k = inst.n_robots
    dag, level = information_dag(net)
    order = sorted(range(k), key=lambda r: (level[r], r))
    knows = {j: sorted(dag.predecessors(j)) for j in range(k)}
    assert mgc.solve(inst, method="info-greedy", graph=net).assignment == \
        literal_scheduled(inst, order, knows)
    und = net.undirected()
    free = net.with_rounds(None)
    if not net.directed:
        assert mgc.solve(inst, method="distributed-greedy", graph=free).assignment == \
            literal_distributed(inst, und)
        assert mgc.solve(inst, method="cbba", graph=free).assignment == literal_cbba(inst, und)


# ---------------------------------------------------------------------- guarantees
def _check(inst, net, method, opt):
    record = method_info(method)
    options = {} if method == "independent" else {"graph": net}
    r = mgc.solve(inst, method=method, **options)
    ratio = record.guarantee.ratio(inst.n_robots, **options)
    assert r.stats["guarantee"] == pytest.approx(ratio, rel=1e-12)
    assert r.stats["realised_guarantee"] >= ratio - 1e-12
    assert r.objective >= ratio * opt - 1e-9 * max(1.0, opt), (method, net, r.stats)
    assert r.objective >= r.stats["realised_guarantee"] * opt - 1e-9 * max(1.0, opt), (method, net)
    assert r.objective <= opt + 1e-9 * max(1.0, opt) <= r.bound + 2e-9 * max(1.0, opt)
    assert r.limit is None and r.status in (mgc.Status.APPROXIMATE, mgc.Status.OPTIMAL)
    if net is not None and net.rounds is not None:
        assert r.stats["rounds"] <= net.rounds
    return r


@settings(max_examples=80)
@given(cases())
def test_guarantees_hold_on_random_graphs_and_instances(case):
    """objective >= guarantee x OPT (brute force) for every method, the guarantee being the
    record's ratio for the graph and rounds; the run's own guarantee is at least as large."""
    inst, net = case
    opt = _opt(inst)
    for method in ("info-greedy", "parallel-greedy", "random-partition", "independent"):
        _check(inst, net, method, opt)
    if not net.directed:
        for method in ("distributed-greedy", "cbba"):
            _check(inst, net, method, opt)


@pytest.mark.slow
@settings(max_examples=25)
@given(cases(rounds=True, max_robots=7))
def test_guarantees_against_the_ilp(case):
    """The same with OPT from the ILP, checked against brute force (both oracles)."""
    inst, net = case
    opt = mgc.solve(inst, method="ilp").objective
    assert opt == pytest.approx(_opt(inst), rel=1e-9, abs=1e-12)
    for method in ALL:
        if method in ("distributed-greedy", "cbba") and net.directed:
            continue
        _check(inst, net, method, opt)


def test_guarantee_ratios_of_known_graphs():
    g = method_info("info-greedy").guarantee
    assert g.ratio(4) == 0.5 and g.ratio(4, graph=None) == 0.5
    assert g.ratio(4, graph=Network.from_edges(4, [(0, 1), (1, 2), (2, 3)])) == pytest.approx(1 / 3)
    assert g.ratio(4, graph=Network.from_edges(4, [])) == pytest.approx(1 / 5)
    assert g.ratio(5, graph=nx.cycle_graph(5)) == pytest.approx(1 / 3)
    # one round on the path 0 -> 1 -> 2 -> 3: only 0's choice reaches anyone (robot 1);
    # 2 and 3 decide blind, so {0 or 1, 2, 3} is independent
    assert g.ratio(4, graph=Network.from_edges(4, [(0, 1), (1, 2), (2, 3)], rounds=1)) == pytest.approx(1 / 4)
    assert g.ratio(4, graph=Network.from_edges(4, [(0, 1), (1, 2), (2, 3)], rounds=2)) == pytest.approx(1 / 4)
    assert g.ratio(4, graph=Network.from_edges(4, [(0, 1), (1, 2), (2, 3)], rounds=3)) == pytest.approx(1 / 3)
    assert g.ratio(4, graph=Network.complete(4, rounds=1)) == pytest.approx(1 / 4)
    assert g.ratio(4, graph=Network.complete(4, rounds=0)) == pytest.approx(1 / 5)
    for m in ("parallel-greedy", "random-partition"):
        r = method_info(m).guarantee
        assert r.ratio(6) == 0.5
        assert r.ratio(6, graph=Network.complete(6, rounds=1)) == pytest.approx(1 / 4)  # 2 phases of 3
        assert r.ratio(7, graph=Network.complete(7, rounds=2)) == pytest.approx(1 / 4)  # 3, 2, 2
    p = method_info("parallel-greedy").guarantee
    assert p.ratio(4, partition=[[0, 1, 2], [3]]) == pytest.approx(1 / 4)
    d = method_info("distributed-greedy").guarantee
    assert d.ratio(5) == 0.5 and d.ratio(5, graph=nx.path_graph(5)) == pytest.approx(1 / 4)
    c = method_info("cbba").guarantee
    two = Network.from_edges(4, [(0, 1), (2, 3)])
    assert c.ratio(4) == 0.5 and c.ratio(4, graph=two) == pytest.approx(1 / 3)
    assert c.ratio(4, graph=nx.path_graph(4)) == 0.5  # connected: Algorithm 1
    # diameter 3: 3 rounds per award; 6 rounds award 2 robots, the other 2 decide blind
    assert c.ratio(4, graph=Network.of(nx.path_graph(4)).with_rounds(6)) == pytest.approx(1 / 3)
    assert c.ratio(4, graph=Network.of(nx.path_graph(4)).with_rounds(3)) == pytest.approx(1 / 4)
    assert method_info("independent").guarantee.ratio(4) == 0.25
    with pytest.raises(InvalidArgumentError, match="the instance has 4 robots"):
        g.ratio(4, graph=nx.path_graph(3))


@pytest.mark.parametrize("seed", range(3))
def test_neighbours_that_share_targets_give_one_half(seed):
    """Sung et al.'s setting: radial moves of 1 m and a 2 m footprint, so two robots can see a
    common target only within 2 (1 + 2) = 6 m; with a 6 m range they hear each other, and the
    run proves 1/2 although alpha of the range graph is larger."""
    from mgc.importing.networks import robot_positions

    inst = generate("geometric", k=12, m=9, n=60, area_per_robot=30.0, seed=seed)
    net = Network.from_positions(robot_positions(inst), 6.0)
    for method in ("distributed-greedy", "cbba"):
        r = mgc.solve(inst, method=method, graph=net)
        assert r.stats["realised_guarantee"] == 0.5, method
        if method == "distributed-greedy":
            assert r.stats["alpha"] > 1  # the graph alone proves less


def test_the_bound_is_attained_by_its_family():
    """info-greedy reaches exactly 1/(1 + alpha) on the tight family (2 robots sharing what they
    cannot see of each other; a third sees them and has only the shared target)."""
    net = Network.from_edges(3, [(0, 2), (1, 2)], directed=True)
    inst = mgc.Instance.from_covers([[{0: 1.0}, {1: 1.0}], [{0: 1.0}, {2: 1.0}], [{0: 1.0}]],
                                    n_targets=3)
    r = mgc.solve(inst, method="info-greedy", graph=net)
    assert r.objective == 1.0 and _opt(inst) == 3.0
    assert r.stats["guarantee"] == pytest.approx(1 / 3) == r.stats["realised_guarantee"]


# ---------------------------------------------------------------------- rounds and messages
def test_rounds_and_messages_on_the_complete_graph():
    inst = random_instance(6, 3, 15, density=0.4, rng=3)
    k = 6
    info = mgc.solve(inst, method="info-greedy")
    assert info.stats["messages"] == k * (k - 1) // 2 and info.stats["rounds"] == k - 1
    assert info.stats["levels"] == list(range(1, k + 1))
    cb = mgc.solve(inst, method="cbba")
    assert cb.stats["rounds"] == k - 1 and cb.stats["messages"] == (k - 1) * k * (k - 1)
    dg = mgc.solve(inst, method="distributed-greedy")
    assert dg.stats["rounds"] == k - 1  # one robot per round; the last needs no round
    # bids of the u robots still talking, to k - 1 neighbours each, plus each winner's choice
    assert dg.stats["messages"] == sum(u * (k - 1) for u in range(2, k + 1)) + (k - 1) * (k - 1)
    alone = mgc.solve(inst, method="independent")
    assert alone.stats["messages"] == 0 and alone.stats["rounds"] == 0
    par = mgc.solve(inst, method="parallel-greedy", graph=Network.complete(k, rounds=1))
    assert par.stats["phases"] == [[0, 1, 2], [3, 4, 5]] and par.stats["rounds"] == 1
    assert par.stats["messages"] == 9


def test_rounds_cut_the_information():
    inst = random_instance(5, 3, 12, density=0.5, rng=1)
    path = Network.from_edges(5, [(i, i + 1) for i in range(4)], directed=True)
    full = mgc.solve(inst, method="info-greedy", graph=path)
    cut = mgc.solve(inst, method="info-greedy", graph=path.with_rounds(2))
    assert full.stats["levels"] == [1, 2, 3, 4, 5] and full.stats["rounds"] == 4
    assert cut.stats["levels"] == [1, 2, 3, 3, 3] and cut.stats["rounds"] == 2
    assert cut.stats["information_edges"] == 2
    line = nx.path_graph(5)
    dg = mgc.solve(inst, method="distributed-greedy", graph=Network.of(line).with_rounds(1))
    assert dg.stats["rounds"] <= 1
    cb = mgc.solve(inst, method="cbba", graph=Network.of(line).with_rounds(4))
    assert cb.stats["rounds"] == 4 and cb.stats["rounds_exhausted"]  # one award in 4 rounds


def test_random_partition_is_seeded():
    inst = random_instance(8, 3, 12, density=0.4, rng=2)
    net = Network.complete(8, rounds=2)
    a = mgc.solve(inst, method="random-partition", graph=net, rng=3)
    b = mgc.solve(inst, method="random-partition", graph=net, rng=3)
    assert a.stats["phases"] == b.stats["phases"] and a.assignment == b.assignment
    assert sorted(len(p) for p in a.stats["phases"]) == [2, 3, 3]
    assert mgc.solve(inst, method="random-partition", graph=net).stats["seed"] == 0
    seen = {tuple(map(tuple, mgc.solve(inst, method="random-partition", graph=net,
                                       rng=s).stats["phases"])) for s in range(6)}
    assert len(seen) > 1


def test_phases():
    assert phases(7, 3) == [[0, 1, 2], [3, 4], [5, 6]]
    assert phases(2, 5) == [[0], [1]]


# ---------------------------------------------------------------------- bad input
@pytest.mark.parametrize("method, options, words", [
    ("info-greedy", {"graph": nx.DiGraph([(0, 1), (1, 0)])}, "r0 -> r1 -> r0"),
    ("distributed-greedy", {"graph": nx.DiGraph([(0, 1)])}, "needs an undirected"),
    ("cbba", {"graph": nx.DiGraph([(0, 1)])}, "needs an undirected"),
    ("parallel-greedy", {"partition": [[0], [0]]}, "robot 0 is in two phases"),
    ("parallel-greedy", {"partition": [[0]]}, "robot 1 is in no phase"),
    ("parallel-greedy", {"partition": [[0, 5], [1]]}, "robots are 0..1"),
    ("parallel-greedy", {"partition": "01"}, "list of phases"),
    ("info-greedy", {"graph": nx.path_graph(3)}, "the instance has 2 robots"),
    ("info-greedy", {"graph": "net.json"}, "mgc Network"),
    ("independent", {"graph": None}, "takes no options"),
])
def test_bad_options(method, options, words):
    inst = mgc.Instance.from_covers([[{0: 1.0}], [{0: 1.0}]], n_targets=1)
    with pytest.raises(InvalidArgumentError, match=words):
        mgc.solve(inst, method=method, **options)


def test_documents_and_networkx_graphs_are_accepted():
    inst = random_instance(4, 2, 6, density=0.5, rng=0)
    net = Network.from_edges(4, [(0, 1), (2, 3)])
    a = mgc.solve(inst, method="distributed-greedy", graph=net)
    b = mgc.solve(inst, method="distributed-greedy", graph=net.to_dict())
    c = mgc.solve(inst, method="distributed-greedy", graph=nx.Graph(net.graph))
    assert a.assignment == b.assignment == c.assignment
    assert a.stats["network"] == {"robots": 4, "directed": False, "edges": 2, "rounds": None,
                                  "complete": False}
    assert mgc.Result.from_dict(a.to_dict()).to_dict() == a.to_dict()
    assert np.isfinite(a.bound) and mgc.dual_bound(inst, a.certificate) == pytest.approx(a.bound)
