"""Fixtures of the simulator tests: tiny configurations, trace reading, a real Dask cluster."""

from __future__ import annotations

import csv

import numpy as np
import pytest

from mgc.sim.config import SimulationConfig


def tiny(**params) -> SimulationConfig:
    """A few robots and targets for a few rounds (fast), overridable."""
    base = dict(robots=3, targets=12, rounds=4, max_target_speed=0.75, seed=3)
    base.update(params)
    return SimulationConfig.from_dict(base)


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
    return out


@pytest.fixture(scope="module")
def dask_cluster(tmp_path_factory):
    """``dask scheduler`` and two ``dask worker`` processes on 127.0.0.1 (stopped at the end)."""
    from mgc.studies.cluster import local_dask_cluster

    with local_dask_cluster(tmp_path_factory.mktemp("dask"), workers=2, timeout=60.0) as cluster:
        yield cluster
