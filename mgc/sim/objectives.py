"""Objectives: the round's MGC instance, from the candidates and the targets to plan for.

An :class:`Objective` turns the round -- each robot's candidate trajectories, and the target
positions predicted at the round's sensing instants (with a weight each: 1 for a tracked
target, the belief's weight for a point where a lost target may be) -- into the weighted MGC
instance of Section V of Tokekar, Isler and Franchi (IROS 2014,
doi:10.1109/IROS.2014.6942986). The loop also scores what was flown with it, on the targets'
true positions (``realised_objective``).

:class:`QualityObjective` (``"quality"``)
    robot j's candidate x covers the targets predicted to be in view at some sensing instant
    of the round, with the quality ``q_i(R_j(x))`` of a :mod:`mgc.sensing.quality` kind
    (default ``"inverse-min-distance"``, the inverse of the minimum robot-target distance
    along the trajectory: the weight of the paper's Fig. 4), times the target's weight
    (:func:`round_instance`). Only the robot-target pairs that can meet are evaluated: a
    target further from the robot than the candidate's reach plus the footprint's radius
    plus its own predicted displacement is skipped (a grid index,
    :mod:`mgc.sim._pairs`), and the pairs left are scored in one vectorised pass.
    What it values: seeing each target once, close (the paper's objective).
:class:`CoverageObjective` (``"coverage"``)
    the round's sensing instants sampled at ``instants`` evenly spaced instants (the last
    one the round's end); target ``i`` at sampled instant ``s`` is its own column, worth
    ``weight_i / instants`` to whichever robots have it in view then (quality kind
    ``"binary-footprint"`` at that instant alone). A target's value is the fraction of the
    sampled instants in which some robot sees it: a second robot over the same target at
    the same instant adds nothing, over it at other instants only the instants the first
    misses (diminishing overlap: the max of MGC per instant). What it values: keeping every
    target in view for the whole round, however far, and handing a target on rather than
    doubling it.
:class:`MixObjective` (``"mix"``)
    the quality objective's columns beside the coverage objective's scaled by
    ``mix_weight``: an instance whose value is ``f_quality + mix_weight f_coverage``
    (both MGC, so the sum is MGC on the union of their columns). With the default
    ``mix_weight`` 0.25 the two terms are of one size for a target seen close (quality at
    most ``1 / altitude``, 0.29 at 3.5 m; coverage at most 1).

Every objective's instance is a weighted MGC instance, so every planner and its guarantee
apply to it unchanged; the guarantee is then on that objective, not the paper's.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np

from mgc import tolerances
from mgc.errors import InvalidInstanceError
from mgc.instance import Instance
from mgc.sensing.quality import quality_kinds
from mgc.sim._pairs import near_pairs
from mgc.sim.robots import Candidates
from mgc.sim.sensors import RELATIVE_KINDS, Sensor, level_poses
from mgc.validation import check_choice, check_float, check_int

__all__ = ["Objective", "QualityObjective", "CoverageObjective", "MixObjective",
           "round_instance", "sampled_instants", "side_by_side", "coverage_objective", "mix_objective"]


class Objective(ABC):
    """The round's MGC instance; see the module docstring."""

    name: str = ""

    @abstractmethod
    def instance(self, start: np.ndarray, cands: Candidates, targets: np.ndarray,
                 sensor: Sensor, weights: np.ndarray | None = None, *,
                 columns: np.ndarray | None = None, n_columns: int | None = None) -> Instance:
        """The instance of robots starting at ``start`` ``(k, 3)`` with candidates ``cands``,
        for targets at ``targets`` ``(S, h, 2)`` at the round's S sensing instants, each
        target's value scaled by ``weights`` ``(h,)`` (None: all 1). Target ``i`` of the
        instance is column ``i`` of ``targets``, or column ``columns[i]`` of ``n_columns``
        when given (a robot's own instance, columns by target id; trajectories unnamed)."""

    def describe(self) -> dict:
        return {"model": self.name}


class QualityObjective(Objective):
    """Targets in view along a candidate, valued by the quality kind ``quality``."""

    name = "quality"

    def __init__(self, quality: str = "inverse-min-distance") -> None:
        self.quality = check_choice("quality", quality, quality_kinds())

    def instance(self, start, cands, targets, sensor, weights=None, *, columns=None,
                 n_columns=None):
        return round_instance(start, cands, targets, sensor, self.quality, weights,
                              columns=columns, n_columns=n_columns, names=columns is None)

    def describe(self) -> dict:
        return {**super().describe(), "quality": self.quality}


def sampled_instants(steps: int, instants: int) -> np.ndarray:
    """``min(instants, steps)`` evenly spaced indices of a round's ``steps`` sensing
    instants, the last one the round's end: ``ceil((l + 1) steps / instants) - 1``."""
    n = min(int(instants), int(steps))
    return np.ceil(np.arange(1, n + 1) * steps / n - tolerances.INTEGER_ROUNDING).astype(np.int64) - 1


class CoverageObjective(Objective):
    """The fraction of the sampled instants each target is in some robot's view (module
    docstring); ``instants`` the instants sampled per round."""

    name = "coverage"

    def __init__(self, instants: int = 4) -> None:
        self.instants = check_int("coverage_instants", instants, minimum=1)

    def parts(self, start, cands, targets, sensor, weights, scale, *, columns, n_columns
              ) -> list[Instance]:
        """One instance per sampled instant (the target's value there ``scale / instants``
        times its weight)."""
        S, h = targets.shape[:2]
        picked = sampled_instants(S, self.instants)
        w = np.ones(h) if weights is None else np.asarray(weights, dtype=float)
        w = w * (scale / picked.size)
        out = []
        for s in picked.tolist():
            at = Candidates(cands.paths[:, s:s + 1], cands.velocities, cands.offsets,
                            cands.names, cands.stay)
            out.append(round_instance(start, at, targets[s:s + 1], sensor, "binary-footprint",
                                      w, columns=columns, n_columns=n_columns, names=False))
        return out

    def instance(self, start, cands, targets, sensor, weights=None, *, columns=None,
                 n_columns=None):
        return side_by_side(self.parts(start, cands, targets, sensor, weights, 1.0,
                                       columns=columns, n_columns=n_columns),
                            cands.names if columns is None else None)

    def describe(self) -> dict:
        return {**super().describe(), "instants": self.instants}


class MixObjective(Objective):
    """``f_quality + mix_weight f_coverage`` on the union of their columns (module
    docstring)."""

    name = "mix"

    def __init__(self, quality: str = "inverse-min-distance", *, instants: int = 4,
                 mix_weight: float = 0.25) -> None:
        self.quality = QualityObjective(quality)
        self.coverage = CoverageObjective(instants)
        self.mix_weight = check_float("mix_weight", mix_weight, minimum=0.0)

    def instance(self, start, cands, targets, sensor, weights=None, *, columns=None,
                 n_columns=None):
        first = round_instance(start, cands, targets, sensor, self.quality.quality, weights,
                               columns=columns, n_columns=n_columns, names=False)
        rest = self.coverage.parts(start, cands, targets, sensor, weights, self.mix_weight,
                                   columns=columns, n_columns=n_columns)
        return side_by_side([first, *rest], cands.names if columns is None else None)

    def describe(self) -> dict:
        return {**super().describe(), "quality": self.quality.quality,
                "instants": self.coverage.instants, "mix_weight": self.mix_weight}


def side_by_side(parts: list[Instance], names: tuple[str, ...] | None) -> Instance:
    """One instance whose columns are those of ``parts`` (same candidates) one after the
    other: its value is the sum of theirs (each part's columns its own targets)."""
    first = parts[0]
    c = first.n_candidates
    rows, cols, vals = [], [], []
    shift = 0
    for p in parts:
        rows.append(np.repeat(np.arange(c), np.diff(p.indptr)))
        cols.append(p.indices + shift)
        vals.append(p.data)
        shift += p.n_targets
    row = np.concatenate(rows)
    order = np.argsort(row, kind="stable")
    indptr = np.zeros(c + 1, dtype=np.int64)
    np.cumsum(np.bincount(row, minlength=c), out=indptr[1:])
    return Instance.from_csr(indptr, np.concatenate(cols)[order], np.concatenate(vals)[order],
                             first.offsets, shift, trajectory_names=names)


def round_instance(start: np.ndarray, cands: Candidates, targets: np.ndarray, sensor: Sensor,
                   quality: str, weights: np.ndarray | None = None, *,
                   columns: np.ndarray | None = None, n_columns: int | None = None,
                   names: bool = True) -> Instance:
    """The MGC instance of one round (see the module docstring).

    ``start`` ``(k, 3)``: the robots' positions at the start of the round; ``cands`` their
    candidates; ``targets`` ``(S, h, 2)``: the target positions at the round's S sensing
    instants (predicted from the tracks when planning,
    :meth:`~mgc.sim.estimators.Tracks.predict`; the true ones to score what was flown).
    Target ``i`` of the instance is column ``i`` of ``targets``; its qualities are scaled by
    ``weights[i]`` when ``weights`` ``(h,)`` is given. ``columns`` (increasing, ``(h,)``) and
    ``n_columns`` put target ``i`` in column ``columns[i]`` of ``n_columns`` instead (a
    robot's own instance, columns by target id); ``names=False`` leaves the trajectories
    unnamed.

    Pruning: robot j meets only the targets within its reach (the farthest its candidates
    get from its start) plus the footprint's radius at its highest plus the largest
    predicted displacement (:func:`~mgc.sim._pairs.near_pairs`), and of those a candidate
    only the targets within its own bounding circle plus the same margins. Every pair left is
    scored by :meth:`~mgc.sim.sensors.Sensor.pair_qualities` in one vectorised pass (or, for a
    sensor or quality kind it does not cover, robot by robot with
    :meth:`~mgc.sim.sensors.Sensor.qualities`); both give the numbers a full ``(c, h)``
    block per robot gives, bit for bit, so the pruning changes the work, never the instance.
    """
    h = targets.shape[1]
    k = cands.k
    off = cands.offsets
    c_total = int(off[-1])
    rows = np.zeros(0, dtype=np.int64)
    cols = np.zeros(0, dtype=np.int64)
    vals = np.zeros(0)
    if h and k:
        start = start[:, :2]
        xy = cands.paths[..., :2]
        counts = cands.counts()
        reach = np.linalg.norm(xy - np.repeat(start, counts, axis=0)[:, None], axis=-1)
        robot_reach = np.maximum.reduceat(reach.max(axis=1), off[:-1])
        ztop = cands.paths[..., 2].max(axis=1)
        zmax = np.maximum.reduceat(ztop, off[:-1])
        drift = float(np.linalg.norm(targets - targets[:1], axis=-1).max())
        js, ts = near_pairs(start, targets[0], robot_reach + sensor.radius(zmax) + drift)
        near = np.bincount(js, minlength=k)  # targets in each robot's block
        if sensor.relative and quality in RELATIVE_KINDS:
            rows, cols = _candidate_pairs(js, ts, near, off)
            # A candidate's own bounding circle: no pair outside it can ever be in view.
            centre = (xy.max(axis=1) + xy.min(axis=1)) / 2.0
            spread = np.linalg.norm(xy - centre[:, None], axis=-1).max(axis=1)
            margin = spread + sensor.radius(ztop) + drift
            gap = np.linalg.norm(targets[0, cols] - centre[rows], axis=-1)
            close = gap <= margin[rows] * (1.0 + 1e-9) + 1e-9
            rows, cols = rows[close], cols[close]
            robot = np.repeat(np.arange(k), counts)[rows]
            q = sensor.pair_qualities(quality, cands.paths[rows],
                                      targets[:, cols].transpose(1, 0, 2),
                                      alone=near[robot] == 1)
            if weights is not None:
                q = q * weights[cols]
            nz = q > 0
            rows, cols, vals = rows[nz], cols[nz], q[nz]
        else:
            rows, cols, vals = _by_robot(start, cands, targets, sensor, quality, weights,
                                         js, ts)
    indptr = np.zeros(c_total + 1, dtype=np.int64)
    np.cumsum(np.bincount(rows, minlength=c_total), out=indptr[1:])
    if columns is None:
        return Instance.from_csr(indptr, cols, vals, off, h,
                                 trajectory_names=cands.names if names else None)
    # A robot's own instance, one of k per round: the CSR arrays are valid by construction
    # (rows in order, columns increasing within a row -- np.nonzero's order mapped through
    # the increasing ``columns`` --, qualities > 0), so only the qualities' finiteness is
    # checked and the validating constructor's per-call cost (about 0.5 ms, most of a view's
    # build on 1000 robots: benchmarks/bench_comm_scale.py) is not paid.
    if vals.size and not np.isfinite(vals).all():
        raise InvalidInstanceError("qualities", float(vals[~np.isfinite(vals)][0]),
                                   "quality must be a finite number >= 0")
    n = int(n_columns if n_columns is not None else h)
    return Instance(indptr=indptr, indices=np.asarray(columns, dtype=np.int64)[cols],
                    data=vals, offsets=np.asarray(off, dtype=np.int64), n_targets=n,
                    robot_names=tuple(f"r{j}" for j in range(k)),
                    trajectory_names=tuple(f"x{x}" for j in range(k)
                                           for x in range(int(off[j + 1] - off[j]))),
                    target_names=None, name="", meta_json="{}")


def _candidate_pairs(js: np.ndarray, ts: np.ndarray, near: np.ndarray, off: np.ndarray
                     ) -> tuple[np.ndarray, np.ndarray]:
    """Every (candidate row, target) of each robot's block -- its candidates times its near
    targets ``ts`` (pairs ``(js, ts)`` sorted by robot then target) -- in row-major order:
    by row, then target."""
    counts = np.diff(off)
    size = counts * near  # pairs per robot
    total = int(size.sum())
    robot = np.repeat(np.arange(counts.size), size)
    local = np.arange(total) - np.repeat(np.cumsum(size) - size, size)
    width = near[robot]
    first = np.cumsum(near) - near  # each robot's first entry in ts
    return off[robot] + local // width, ts[first[robot] + local % width]


def _by_robot(start: np.ndarray, cands: Candidates, targets: np.ndarray, sensor: Sensor,
              quality: str, weights: np.ndarray | None, js: np.ndarray, ts: np.ndarray
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The entries robot by robot: a ``(candidates, near targets)`` block of
    :meth:`~mgc.sim.sensors.Sensor.qualities` each."""
    k, off = cands.k, cands.offsets
    bounds = np.searchsorted(js, np.arange(k + 1))
    rows_i: list[np.ndarray] = [np.zeros(0, dtype=np.int64)]
    cols_i: list[np.ndarray] = [np.zeros(0, dtype=np.int64)]
    vals_i: list[np.ndarray] = [np.zeros(0)]
    for j in range(k):
        near = ts[bounds[j]:bounds[j + 1]]
        if near.size == 0:
            continue
        poses = level_poses(cands.paths[off[j]:off[j + 1]])
        q = sensor.qualities(quality, poses, targets[:, near])
        if weights is not None:
            q = q * weights[near][None, :]
        r, c = np.nonzero(q > 0)
        rows_i.append(r + off[j])
        cols_i.append(near[c])
        vals_i.append(q[r, c])
    return np.concatenate(rows_i), np.concatenate(cols_i), np.concatenate(vals_i)


def mix_objective(quality: str, coverage_instants: int, mix_weight: float) -> MixObjective:
    """The registry's ``"mix"`` objective from the config's parameters."""
    return MixObjective(quality, instants=coverage_instants, mix_weight=mix_weight)


def coverage_objective(coverage_instants: int) -> CoverageObjective:
    """The registry's ``"coverage"`` objective from the config's parameters."""
    return CoverageObjective(coverage_instants)
