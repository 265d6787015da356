"""mgc.network: the communication model, its file, its graph parameters and robot positions."""

from __future__ import annotations

import itertools
import json
import pickle

import networkx as nx
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from mgc.errors import FormatError, InvalidArgumentError
from mgc.network import (Alpha, Network, diameters, independence_number, levels, load_network,
                         save_network)


def _alpha_brute(g: nx.Graph) -> int:
    nodes = list(g.nodes)
    for size in range(len(nodes), 0, -1):
        for group in itertools.combinations(nodes, size):
            if not any(g.has_edge(a, b) for a, b in itertools.combinations(group, 2)):
                return size
    return 0


@st.composite
def graphs(draw, max_nodes: int = 9):
    k = draw(st.integers(1, max_nodes))
    pairs = [(i, j) for i in range(k) for j in range(i + 1, k)]
    keep = draw(st.lists(st.booleans(), min_size=len(pairs), max_size=len(pairs)))
    g = nx.Graph()
    g.add_nodes_from(range(k))
    g.add_edges_from(p for p, b in zip(pairs, keep) if b)
    return g


# ---------------------------------------------------------------------- the model
def test_complete_and_edges():
    net = Network.complete(4)
    assert net.n_robots == 4 and not net.directed and net.is_complete and len(net.edges) == 6
    dag = Network.complete(3, directed=True)
    assert dag.directed and dag.edges == ((0, 1), (0, 2), (1, 2)) and dag.is_complete
    path = Network.from_edges(4, [(2, 1), (0, 1), [3, 2]], rounds=2)
    assert path.edges == ((0, 1), (1, 2), (2, 3)) and path.rounds == 2 and not path.is_complete
    assert path.neighbours(1) == [0, 2]
    assert Network.from_edges(3, [(0, 2)], directed=True).neighbours(2) == [0]
    assert path.with_rounds(None).rounds is None and path.with_rounds(0).rounds == 0
    assert path == Network.from_edges(4, [(0, 1), (1, 2), (2, 3)], rounds=2, name="other")
    assert path != path.with_rounds(3) and hash(path) == hash(path.with_rounds(2))
    assert pickle.loads(pickle.dumps(path)) == path
    with pytest.raises(nx.NetworkXError):  # frozen: the graph cannot be changed
        path.graph.add_edge(0, 3)


@pytest.mark.parametrize("call, words", [
    (lambda: Network.from_edges(3, [(0, 3)]), "edges[0] = [0, 3]: robot indices must be in 0..2"),
    (lambda: Network.from_edges(3, [(1, 1)]), "own neighbour"),
    (lambda: Network.from_edges(3, [(0, 1), (1, 0)]), "edges[1] = [1, 0]: the edge is listed twice"),
    (lambda: Network.from_edges(3, [(0,)]), "edges[0]"),
    (lambda: Network.from_edges(3, "01"), "list of [i, j] pairs"),
    (lambda: Network.from_edges(0, []), "robots = 0"),
    (lambda: Network.from_edges(2, [], rounds=-1), "rounds = -1"),
    (lambda: Network.from_edges(2, [], rounds=1.5), "rounds = 1.5"),
    (lambda: Network(nx.path_graph([1, 2, 3])), "graph.nodes"),
    (lambda: Network(nx.MultiGraph([(0, 1)])), "multigraph"),
    (lambda: Network([(0, 1)]), "networkx Graph"),
    (lambda: Network.of("edges.json", 2), "mgc Network"),
    (lambda: Network.of(nx.path_graph(3), 4), "the instance has 4 robots"),
    (lambda: Network.from_positions([[0, 0], [1, np.nan]], 1.0), "positions[1]"),
    (lambda: Network.from_positions([[0, 0]], -1.0), "comm_range = -1.0"),
    (lambda: Network.from_positions([0, 1], 1.0), "positions"),
])
def test_bad_input_names_the_field(call, words):
    with pytest.raises(InvalidArgumentError) as info:
        call()
    assert words in str(info.value) and "\n" not in str(info.value)


def test_of():
    assert Network.of(None, 3) == Network.complete(3)
    g = nx.DiGraph([(0, 1)])
    g.add_node(2)
    assert Network.of(g).directed and Network.of(g).edges == ((0, 1),)
    net = Network.from_edges(3, [(0, 1)])
    assert Network.of(net, 3) is net and Network.of(net.to_dict(), 3) == net


def test_from_positions():
    xy = [[0, 0], [3, 0], [10, 0], [10, 4]]
    assert Network.from_positions(xy, 4.0).edges == ((0, 1), (2, 3))
    assert Network.from_positions(xy, 3.0).edges == ((0, 1),)  # at exactly the range: in range
    assert Network.from_positions(xy, 0.0).edges == ()
    assert Network.from_positions(xy, float("inf")).is_complete
    assert Network.from_positions(np.c_[np.array(xy), np.zeros(4)], 4.0).edges == ((0, 1), (2, 3))


# ---------------------------------------------------------------------- files
def test_file_round_trip_and_bytes(tmp_path):
    net = Network.from_edges(5, [(3, 4), (0, 1)], directed=True, rounds=3, name="two")
    a, b = tmp_path / "a.json", tmp_path / "b.json"
    save_network(net, a)
    save_network(Network.from_edges(5, [(0, 1), (3, 4)], directed=True, rounds=3, name="two"), b)
    assert a.read_bytes() == b.read_bytes()
    back = load_network(a)
    assert back == net and back.name == "two" and back.directed
    doc = json.loads(a.read_text())
    assert doc["format"] == "mgc-network" and doc["version"] == 1 and doc["edges"] == [[0, 1], [3, 4]]


@pytest.mark.parametrize("doc, words", [
    ({"format": "mgc-instance", "version": 1, "robots": 2, "edges": []}, "format"),
    ({"format": "mgc-network", "version": 2, "robots": 2, "edges": []}, "version = 2"),
    ({"format": "mgc-network", "version": 1, "robots": 2, "edges": [], "colour": 1}, "colour = 1: unknown key"),
    ({"format": "mgc-network", "version": 1, "edges": []}, "robots = None: required"),
    ({"format": "mgc-network", "version": 1, "robots": 2, "edges": [[0, 2]]}, "edges[0] = [0, 2]"),
    ({"format": "mgc-network", "version": 1, "robots": 2, "edges": [], "directed": "yes"}, "directed"),
    ({"format": "mgc-network", "version": 1, "robots": 2, "edges": [], "rounds": "2"}, "rounds = '2'"),
    ({"format": "mgc-network", "version": 1, "robots": True, "edges": []}, "robots = True"),
])
def test_bad_files_are_one_line_naming_file_and_field(tmp_path, doc, words):
    path = tmp_path / "net.json"
    path.write_text(json.dumps(doc))
    with pytest.raises(FormatError) as info:
        load_network(path)
    text = str(info.value)
    assert text.startswith(str(path)) and words in text and "\n" not in text


def test_not_json(tmp_path):
    path = tmp_path / "net.json"
    path.write_text("{")
    with pytest.raises(FormatError, match="not valid JSON"):
        load_network(path)


# ---------------------------------------------------------------------- graph parameters
@given(graphs())
def test_independence_number_is_exact(g):
    alpha = independence_number(g)
    assert alpha == Alpha(_alpha_brute(g), True)
    # the fallback (a greedy clique cover) is an upper bound
    fallback = independence_number(g, component_limit=1)
    assert fallback.value >= alpha.value
    assert independence_number(g, branch_limit=0).value >= alpha.value


def test_independence_number_of_known_graphs():
    assert independence_number(nx.cycle_graph(5)) == Alpha(2, True)
    assert independence_number(nx.petersen_graph()) == Alpha(4, True)
    assert independence_number(nx.complete_graph(30)) == Alpha(1, True)
    assert independence_number(nx.empty_graph(7)) == Alpha(7, True)
    assert independence_number(nx.DiGraph([(0, 1), (1, 2)])) == Alpha(2, True)
    grid = nx.convert_node_labels_to_integers(nx.grid_2d_graph(10, 10))
    assert independence_number(grid) == Alpha(50, True)  # 100 robots, bipartite: half


def test_levels_and_diameters():
    dag = nx.DiGraph([(0, 1), (1, 2), (0, 2), (3, 2)])
    assert levels(dag) == {0: 1, 3: 1, 1: 2, 2: 3}
    g = nx.Graph([(0, 1), (1, 2), (3, 4)])
    g.add_node(5)
    assert diameters(g) == [([0, 1, 2], 2), ([3, 4], 1), ([5], 0)]


def test_the_positions_functions_moved_with_a_warning():
    import mgc.importing.networks as home
    import mgc.network as old

    for name in ("robot_positions", "comm_network"):
        with pytest.warns(DeprecationWarning, match=f"moved to mgc.importing.networks.{name}"):
            assert getattr(old, name) is getattr(home, name)
