"""The communication network of an instance, from what a user has: an ``mgc-network`` file,
a range over the robots' positions (a robots CSV, an array, or the positions a generated
instance records), or the complete graph -- what ``mgc solve --graph/--comm-range/--positions``
builds (:func:`comm_network`).

A geometric instance's robot positions are not stored in it; :func:`robot_positions` draws
its scene again from the generator's recorded parameters and seed and checks the rebuilt
instance's content hash, so positions are never guessed. The network itself (a graph over
robots and a number of communication rounds) is :class:`mgc.network.Network`.
"""

from __future__ import annotations

import inspect
import os
from typing import Any

import numpy as np

from mgc.errors import InvalidArgumentError
from mgc.generators import geometry
from mgc.importing.positions import read_positions
from mgc.instance import Instance
from mgc.network import Network, load_network
from mgc.scenes import cover

__all__ = ["robot_positions", "comm_network"]


def robot_positions(instance: Instance) -> np.ndarray:
    """``(k, 2)`` start positions of the robots of an instance made by ``mgc generate
    geometric``: its scene is drawn again from the parameters and seed recorded in ``meta``
    and the instance rebuilt from it; a different content hash (an edited or foreign file) is
    an error, so the positions are never guessed. Other instances carry no positions: give
    them in a robots CSV (``mgc solve --positions FILE``, the format of ``mgc import
    positions --robots``).
    """
    meta = instance.meta
    if meta.get("generator") != "geometric" or meta.get("seed") is None:
        raise InvalidArgumentError(
            "positions", meta.get("generator"),
            "this instance records no robot positions (only instances of `mgc generate "
            "geometric` with a seed do): give a robots CSV with --positions")
    params = dict(meta.get("parameters") or {})
    scene_keys = set(inspect.signature(geometry.scene).parameters) - {"rng"}
    cover_keys = {"radius", "fov", "quality", "c", "decimals"}
    try:
        sc, _, _ = geometry.scene(**{k: v for k, v in params.items() if k in scene_keys},
                                  rng=meta["seed"])
        rebuilt = cover(sc, **{k: v for k, v in params.items() if k in cover_keys})
    except (InvalidArgumentError, TypeError) as exc:
        raise InvalidArgumentError("positions", meta.get("parameters"),
                                   f"the recorded parameters do not rebuild the scene: {exc}") from None
    if rebuilt.content_hash != instance.content_hash:
        raise InvalidArgumentError("positions", instance.name or "instance",
                                   "the instance differs from the scene its meta records "
                                   "(edited?): give a robots CSV with --positions")
    return np.array(sc.robots[:, :2])


def comm_network(instance: Instance, *, graph: str | os.PathLike[str] | None = None,
                 comm_range: float | None = None, positions: Any = None,
                 rounds: int | None = None) -> Network:
    """The network ``mgc solve`` builds from its options: an ``mgc-network`` file
    (``graph``), or the range graph of the robots' positions (``comm_range`` metres; the
    positions from ``positions`` -- a robots CSV path or a (k, 2) array -- or, by default,
    :func:`robot_positions` of the instance), or the complete graph; ``rounds`` (if not None)
    replaces the network's. Giving both a file and a range, or positions without a range, is
    an error; so is a network over another number of robots.
    """
    k = instance.n_robots
    if graph is not None and comm_range is not None:
        raise InvalidArgumentError("--comm-range", comm_range, "give a graph file or a range, not both")
    if positions is not None and comm_range is None:
        raise InvalidArgumentError("--positions", os.fspath(positions) if isinstance(positions, (str, os.PathLike))
                                   else "array", "positions are for --comm-range")
    if graph is not None:
        net = load_network(graph)
        if net.n_robots != k:
            raise InvalidArgumentError("--graph", os.fspath(graph),
                                       f"has {net.n_robots} robots; the instance has {k}")
    elif comm_range is not None:
        if positions is None:
            xy = robot_positions(instance)
        elif isinstance(positions, (str, os.PathLike)):
            xy = read_positions(positions, role="robots").xy
        else:
            xy = positions
        if len(xy) != k:
            raise InvalidArgumentError("--positions", f"{len(xy)} robots",
                                       f"the instance has {k} robots")
        net = Network.from_positions(xy, comm_range)
    else:
        net = Network.complete(k)
    return net if rounds is None else net.with_rounds(rounds)
