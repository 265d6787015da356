"""Instances as integer quality levels: what the sampling searches and the shrinker move over.

A *levels* object is a list of ``(m_j, n)`` int64 arrays, one per robot; the instance has
quality ``unit * level``. Quality models: ``"unweighted"`` (levels 0 or 1), ``"integer"``
(0..L, default L = 4), ``"uniform"`` (levels/L on a grid of L = 64 in [0, 1]: dyadic, so sums
are exact).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from mgc.errors import InvalidArgumentError
from mgc.instance import Instance

__all__ = ["Levels", "QUALITY_MODELS", "levels_to_instance", "instance_to_levels", "size_key",
           "level_sizes", "instance_sizes", "levels_key"]

Levels = list  # list of (m_j, n) int arrays, one per robot

#: Quality models and their default number of levels.
QUALITY_MODELS = {"unweighted": 1, "integer": 4, "uniform": 64}


def levels_to_instance(levels: Levels, unit: float, *, name: str = "",
                       meta: Mapping[str, Any] | None = None) -> Instance:
    """The instance with quality ``unit * level`` (levels: one (m_j, n) int array per robot)."""
    n = int(levels[0].shape[1])
    stacked = np.concatenate(levels, axis=0)
    rows, cols = np.nonzero(stacked)
    counts = np.bincount(rows, minlength=stacked.shape[0])
    indptr = np.zeros(stacked.shape[0] + 1, dtype=np.int64)
    np.cumsum(counts, out=indptr[1:])
    offsets = np.zeros(len(levels) + 1, dtype=np.int64)
    np.cumsum([lv.shape[0] for lv in levels], out=offsets[1:])
    data = stacked[rows, cols].astype(np.float64) * unit
    return Instance.from_csr(indptr, cols.astype(np.int64), data, offsets, n, name=name, meta=meta)


def instance_to_levels(instance: Instance, unit: float) -> Levels:
    """Inverse of :func:`levels_to_instance` (qualities must be multiples of ``unit``)."""
    dense = instance.qualities.toarray() / unit
    levels = np.rint(dense).astype(np.int64)
    if not np.allclose(levels, dense, atol=1e-9):
        raise InvalidArgumentError("instance", instance.name, f"qualities are not multiples of {unit}")
    off = instance.offsets
    return [levels[off[j]:off[j + 1]].copy() for j in range(instance.n_robots)]


def size_key(levels: Levels) -> tuple:
    """Order of 'smaller': robots, trajectories, targets, non-zeros, sum of levels, max level."""
    stacked = np.concatenate(levels, axis=0)
    return (len(levels), stacked.shape[0], stacked.shape[1], int(np.count_nonzero(stacked)),
            int(stacked.sum()), int(stacked.max(initial=0)))


def levels_key(levels: Levels) -> bytes:
    """A hashable key of ``levels`` (shapes and values)."""
    return b"|".join([np.int64(lv.shape[0]).tobytes() for lv in levels]
                     + [np.ascontiguousarray(lv, dtype=np.int64).tobytes() for lv in levels])


def level_sizes(levels: Levels) -> list[int]:
    """[robots, most trajectories of a robot, targets]."""
    return [len(levels), max(lv.shape[0] for lv in levels), int(levels[0].shape[1])]


def instance_sizes(inst: Instance | None) -> list[int] | None:
    """[robots, most trajectories of a robot, targets] of ``inst`` (None for None)."""
    if inst is None:
        return None
    return [inst.n_robots, int(inst.trajectory_counts.max()), inst.n_targets]
