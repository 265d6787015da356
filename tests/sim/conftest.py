"""Fixtures of the simulator tests: tiny configurations, trace reading, a real Dask cluster."""

from __future__ import annotations

import csv

import numpy as np
import pytest

from mgc.motion.primitives import Radial
from mgc.sim.config import SimulationConfig
from mgc.sim.robots import Kinematic, RobotState, candidates
from mgc.sim.world import World

#: The world of the planning tests.
WORLD = World(30.0, 30.0)


def tiny(**params) -> SimulationConfig:
    """A few robots and targets for a few rounds (fast), overridable."""
    base = dict(robots=3, targets=12, rounds=4, max_target_speed=0.75, seed=3)
    base.update(params)
    return SimulationConfig.from_dict(base)


def planning_round(k, n, seed, prims=None, speed=0.6):
    """A round to plan: ``k`` robots (random positions, 2.5-4.5 m) with their candidates over
    2 s at 10 Hz, and ``n`` targets moving straight at up to ``speed`` m/s, as ``(state,
    candidates, targets (20, n, 2))``."""
    rng = np.random.default_rng(seed)
    state = RobotState(np.column_stack([rng.random((k, 2)) * 30, rng.uniform(2.5, 4.5, k)]),
                       np.zeros((k, 3)))
    cands = candidates(state, prims or Radial(0.5), Kinematic(), WORLD, 0.1, 20, (1.0, 10.0))
    p0 = rng.random((n, 2)) * 30
    v = rng.uniform(-speed, speed, (n, 2))
    targets = WORLD.reflect(p0[None] + v[None] * (0.1 * np.arange(1, 21))[:, None, None])[0]
    return state, cands, targets


def read_trace(path):
    """The trace CSV as arrays: per kind, ``t (steps,)``, ``xyz (steps, count, 3)`` and the
    radius (robots) or in_view (targets) column ``(steps, count)``."""
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    out = {}
    for kind, extra in (("robot", "footprint_radius"), ("target", "in_view")):
        sel = [r for r in rows if r["kind"] == kind]
        ts = sorted({float(r["t"]) for r in sel})
        count = len({int(r["id"]) for r in sel})
        assert len(sel) == len(ts) * count
        sel.sort(key=lambda r: (float(r["t"]), int(r["id"])))
        xyz = np.array([[float(r["x"]), float(r["y"]), float(r["z"])] for r in sel])
        col = np.array([float(r[extra]) for r in sel])
        other = "in_view" if kind == "robot" else "footprint_radius"
        assert all(r[other] == "" for r in sel)
        out[kind] = {"t": np.array(ts), "xyz": xyz.reshape(len(ts), count, 3),
                     extra: col.reshape(len(ts), count)}
        names = [f"corner{c}_{a}" for c in range(4) for a in "xy"]
        given = [all(r[c] != "" for c in names) for r in sel]
        if kind == "robot" and all(given):  # a polygon footprint (the camera's)
            corners = np.array([[float(r[c]) for c in names] for r in sel])
            out[kind]["corners"] = corners.reshape(len(ts), count, 4, 2)
        else:
            assert not any(r[c] for r in sel for c in names)
    return out


@pytest.fixture(scope="module")
def dask_cluster(tmp_path_factory):
    """``dask scheduler`` and two ``dask worker`` processes on 127.0.0.1 (stopped at the end)."""
    from mgc.studies.cluster import local_dask_cluster

    with local_dask_cluster(tmp_path_factory.mktemp("dask"), workers=2, timeout=60.0) as cluster:
        yield cluster
