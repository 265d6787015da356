"""The communication network of an instance from a file, a range or its recorded scene."""

import numpy as np
import pytest

import mgc
from mgc.generators import generate
from mgc.errors import InvalidArgumentError
from mgc.generators.geometry import scene
from mgc.importing.networks import comm_network, robot_positions
from mgc.network import Network, save_network


def test_robot_positions_of_a_geometric_instance():
    inst = generate("geometric", k=5, m=3, n=12, seed=4)
    sc, _, _ = scene(5, 3, 12, rng=4)
    assert np.array_equal(robot_positions(inst), sc.robots[:, :2])
    net = comm_network(inst, comm_range=5.0, rounds=2)
    assert net == Network.from_positions(sc.robots, 5.0, rounds=2)


def test_robot_positions_refuses_what_it_cannot_rebuild():
    with pytest.raises(InvalidArgumentError, match="records no robot positions"):
        robot_positions(generate("random", k=3, m=2, n=4, seed=0))
    inst = generate("geometric", k=3, m=2, n=6, seed=1)
    edited = mgc.Instance.from_csr(inst.indptr, inst.indices, inst.data * 2, inst.offsets,
                                   inst.n_targets, meta=inst.meta)
    with pytest.raises(InvalidArgumentError, match="differs from the scene"):
        robot_positions(edited)


def test_comm_network(tmp_path):
    inst = generate("random", k=3, m=2, n=4, seed=0)
    assert comm_network(inst) == Network.complete(3)
    assert comm_network(inst, rounds=1).rounds == 1
    csv = tmp_path / "robots.csv"
    csv.write_text("x,y\n0,0\n1,0\n5,0\n")
    assert comm_network(inst, comm_range=2, positions=csv).edges == ((0, 1),)
    assert comm_network(inst, comm_range=2, positions=[[0, 0], [9, 9], [9, 10]]).edges == ((1, 2),)
    file = tmp_path / "net.json"
    save_network(Network.from_edges(3, [(0, 2)], rounds=4), file)
    assert comm_network(inst, graph=file) == Network.from_edges(3, [(0, 2)], rounds=4)
    assert comm_network(inst, graph=file, rounds=1).rounds == 1
    with pytest.raises(InvalidArgumentError, match="not both"):
        comm_network(inst, graph=file, comm_range=1.0)
    with pytest.raises(InvalidArgumentError, match="positions are for --comm-range"):
        comm_network(inst, positions=csv)
    with pytest.raises(InvalidArgumentError, match="the instance has 3 robots"):
        comm_network(inst, comm_range=1.0, positions=[[0, 0]])
    save_network(Network.complete(4), file)
    with pytest.raises(InvalidArgumentError, match="has 4 robots"):
        comm_network(inst, graph=file)
