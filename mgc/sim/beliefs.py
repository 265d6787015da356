"""Beliefs: where the targets the team does not track may be, as weighted points to plan for.

The estimator (:mod:`mgc.sim.estimators`) predicts only the targets it tracks; in the paper
a lost target is not predicted "unless it appears again in the field-of-view of some robot"
(Section VI). A :class:`Belief` keeps what is known of the others -- fed at every sensing
step with what was sensed and who heard whom -- and at a planning instant offers weighted
points along the round (:meth:`Belief.points`). They join the tracks' predictions as extra
columns of the round's MGC instance, their qualities scaled by the weights
(:class:`~mgc.sim.objectives.Objective`), so every planner plans with them unchanged.

:class:`NoBelief` (``"none"``)
    nothing is known of a lost target: no points (the paper's simulation).
:class:`GridBelief` (``"grid"``)
    a grid filter per target over square-ish cells of the world: a target's mass sits in the
    cell where it was last measured, spreads to the neighbouring cells at the targets'
    maximum speed (walls keep it inside) and is removed from every cell some robot sees
    without measuring it (negative information). Optionally targets never seen carry the
    prior the world draws them from (uniform over the start square). A lost target's cells
    are the round's extra points, weighted by its probability of being there times the
    value of a re-acquired track (see the class docstring for what is guaranteed).
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import math

import numpy as np

from mgc import tolerances
from mgc.errors import InvalidArgumentError
from mgc.sim import registry
from mgc.sim.communication import Network
from mgc.sim.estimators import Tracks
from mgc.sim.sensors import Measurements, Sensor
from mgc.sim.world import World
from mgc.validation import check_bool, check_float, check_positive

__all__ = ["Belief", "NoBelief", "GridBelief", "grid_belief"]


class Belief(ABC):
    """What is known of the targets without a track; see the module docstring."""

    name: str = ""

    def reset(self, n_targets: int, world: World) -> None:
        """Forget everything; ``n_targets`` targets in ``world``."""

    def observe(self, seen: Measurements, network: Network) -> None:
        """What the team sensed at one sensing step (also where it looked and saw nothing)."""

    @abstractmethod
    def points(self, tracks: Tracks, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Weighted points to plan for besides ``tracks``: positions ``(T, b, 2)`` at
        ``times`` ``(T,)`` and weights ``(b,)`` >= 0 (the value of covering each point,
        against 1 for a tracked target)."""

    def describe(self) -> dict:
        return {"model": self.name}


class NoBelief(Belief):
    """No points: the round plans for the tracked targets only (Section VI)."""

    name = "none"

    def points(self, tracks, times):
        return np.zeros((len(times), 0, 2)), np.zeros(0)


class GridBelief(Belief):
    """Where each target may be, as a probability over a grid of the world's cells.

    ``max_speed`` (m/s): the targets' maximum speed; ``sensor``: what the robots see (cells
    whose centre is in some robot's footprint, :meth:`~mgc.sim.sensors.Sensor.pairs`, are
    seen); ``cell`` (m): the cells' largest side (the world is cut into ``ceil(width / cell)
    x ceil(height / cell)`` equal cells); ``value``: the worth of re-acquiring a lost track,
    against 1 for covering a tracked target; ``unseen``: targets never measured carry the
    start square's uniform prior from time 0 (the world draws them there); ``min_weight``:
    cells whose weight is below ``min_weight * value`` are not offered as points.

    The filter, per target, at every sensing step (:meth:`observe`):

    * measured: its mass is 1 in the cell of the measurement (the belief restarts there);
    * else, *spread*: from its last measurement at ``t0``, when ``ceil(max_speed (t - t0) /
      side)`` (``side`` the shorter cell side) exceeds the spreads done, each cell's mass is
      shared equally among itself and its neighbours (3 x 3) inside the world -- mass
      conserving, so the walls keep it in; after ``n`` spreads the support holds every cell
      within ``n`` cells (Chebyshev) of the start cell, hence every cell within
      ``max_speed (t - t0)`` of it: a target moving at most ``max_speed`` stays in the
      support (up to the cell the measurement falls in);
    * *seen empty*: the mass of the cells in view is removed and the rest renormalised
      (Bayes' rule for a sensor that sees what is in its footprint); if nothing is left (the
      whole support seen), the mass becomes uniform over the cells out of view.

    Guarantees (tests: tests/sim/test_beliefs.py): every target's mass sums to 1 (to
    rounding) while it has a belief; every point is a cell centre, inside the world; the
    belief uses no randomness (the same trial gives the same points); a target tracked has
    no points. Costs: ``O(n cells)`` per sensing step for ``n`` targets.

    :meth:`points`: each cell with mass of a target that has no track (lost, or never seen
    with ``unseen``) is one point at the cell's centre for the whole round, weighted by
    ``value`` times the expected number of such targets in it.
    """

    name = "grid"

    def __init__(self, max_speed: float, sensor: Sensor, *, cell: float = 1.0,
                 value: float = 1.0, unseen: bool = True, min_weight: float = 1e-3) -> None:
        self.max_speed = check_float("max_target_speed", max_speed, minimum=0.0)
        if not isinstance(sensor, Sensor):
            raise InvalidArgumentError("sensor", sensor, "must be an mgc.sim.sensors.Sensor")
        self.sensor = sensor
        self.cell = check_positive("belief_cell", cell)
        self.value = check_float("belief_value", value, minimum=0.0)
        self.unseen = check_bool("belief_unseen", unseen)
        self.min_weight = check_float("belief_min_weight", min_weight, minimum=0.0)
        self.reset(0, World())

    def reset(self, n_targets: int, world: World) -> None:
        self.world = world
        self.nx = max(1, math.ceil(world.width / self.cell - tolerances.INTEGER_ROUNDING))
        self.ny = max(1, math.ceil(world.height / self.cell - tolerances.INTEGER_ROUNDING))
        wx, wy = world.width / self.nx, world.height / self.ny
        self.side = min(wx, wy)
        gx, gy = np.meshgrid((np.arange(self.nx) + 0.5) * wx, (np.arange(self.ny) + 0.5) * wy)
        #: Cell centres ``(cells, 2)``, row-major over (y, x).
        self.centres = np.column_stack([gx.ravel(), gy.ravel()])
        ones = np.ones((self.ny, self.nx))
        self._share = 1.0 / _box(ones)  # 1 / the in-world neighbours (self included)
        n = int(n_targets)
        self.mass = np.zeros((n, self.centres.shape[0]))
        self.active = np.zeros(n, dtype=bool)  # has a belief (seen once, or the prior)
        self.origin = np.zeros(n)  # time its belief started spreading
        self.spreads = np.zeros(n, dtype=np.int64)
        if self.unseen and n:
            lo, hi = world.start_square
            inside = np.all((self.centres >= lo - 1e-9) & (self.centres <= hi + 1e-9), axis=1)
            if not inside.any():  # a start square smaller than a cell: its nearest cell
                inside[np.argmin(np.linalg.norm(self.centres - world.centre, axis=1))] = True
            self.mass[:] = inside / inside.sum()
            self.active[:] = True

    def cell_of(self, xy: np.ndarray) -> np.ndarray:
        """The cell index of each point ``(p, 2)`` (points on a wall belong to its cell)."""
        ix = np.clip((xy[:, 0] / self.world.width * self.nx).astype(np.int64), 0, self.nx - 1)
        iy = np.clip((xy[:, 1] / self.world.height * self.ny).astype(np.int64), 0, self.ny - 1)
        return iy * self.nx + ix

    def observe(self, seen: Measurements, network: Network) -> None:
        t = seen.t
        ids = np.asarray(seen.ids, dtype=np.int64)
        if ids.size:
            self.mass[ids] = 0.0
            self.mass[ids, self.cell_of(np.asarray(seen.positions, dtype=float))] = 1.0
            self.active[ids] = True
            self.origin[ids] = t
            self.spreads[ids] = 0
        rest = self.active.copy()
        rest[ids] = False
        if not rest.any():
            return
        # Spread: as many 3 x 3 shares as the reach needs (ceil of the reach in cells).
        due = np.ceil(self.max_speed * (t - self.origin) / self.side
                      - tolerances.INTEGER_ROUNDING).astype(np.int64)
        while True:
            grow = np.flatnonzero(rest & (due > self.spreads))
            if grow.size == 0:
                break
            m = self.mass[grow].reshape(grow.size, self.ny, self.nx) * self._share
            self.mass[grow] = _box(m).reshape(grow.size, -1)
            self.spreads[grow] += 1
        # Seen empty: the cells in view hold none of the targets not measured.
        _, cells = self.sensor.pairs(np.asarray(seen.robots, dtype=float), self.centres)
        if cells.size == 0:
            return
        view = np.zeros(self.centres.shape[0], dtype=bool)
        view[cells] = True
        lost = np.flatnonzero(rest)
        m = self.mass[lost]
        m[:, view] = 0.0
        total = m.sum(axis=1)
        empty = total <= 0.0
        if empty.any():  # the whole support seen: anywhere out of view
            out = ~view if (~view).any() else np.ones_like(view)
            m[empty] = out / out.sum()
            total[empty] = 1.0
        self.mass[lost] = m / total[:, None]

    def lost(self, tracks: Tracks) -> np.ndarray:
        """The targets with a belief and no track (ids, increasing)."""
        mask = self.active.copy()
        mask[np.asarray(tracks.ids, dtype=np.int64)] = False
        return np.flatnonzero(mask)

    def weights(self, tracks: Tracks) -> np.ndarray:
        """``value`` times the expected number of targets without a track in each cell."""
        return self.value * self.mass[self.lost(tracks)].sum(axis=0)

    def points(self, tracks, times):
        w = self.weights(tracks)
        keep = np.flatnonzero(w >= max(self.min_weight * self.value, 1e-300))
        xy = self.centres[keep]
        return np.broadcast_to(xy, (len(times), keep.size, 2)).copy(), w[keep]

    def describe(self) -> dict:
        return {**super().describe(), "max_speed": self.max_speed, "cell": self.cell,
                "cells": [self.nx, self.ny], "value": self.value, "unseen": self.unseen,
                "min_weight": self.min_weight, "sensor": self.sensor.name}


def _box(a: np.ndarray) -> np.ndarray:
    """The sum over each cell's 3 x 3 neighbourhood inside the grid (last two axes)."""
    p = np.zeros(a.shape[:-2] + (a.shape[-2] + 2, a.shape[-1] + 2))
    p[..., 1:-1, 1:-1] = a
    rows = p[..., :-2, :] + p[..., 1:-1, :] + p[..., 2:, :]
    return rows[..., :-2] + rows[..., 1:-1] + rows[..., 2:]


def grid_belief(max_target_speed: float, sensor: str, fov: float, belief_cell: float,
                belief_value: float, belief_unseen: bool, belief_min_weight: float
                ) -> GridBelief:
    """The registry's ``"grid"`` belief: the config's sensor (without noise: only what is in
    view matters) and the belief's parameters."""
    seeing = registry.build("sensor", {"sensor": sensor, "fov": fov, "noise": False})
    return GridBelief(max_target_speed, seeing, cell=belief_cell, value=belief_value,
                      unseen=belief_unseen, min_weight=belief_min_weight)
