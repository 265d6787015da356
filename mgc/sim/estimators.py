"""Estimators: per-target filters that turn measurements into predictions for planning.

Targets carry identities (Section III: a reference point the robots can identify), so an
estimator keeps one filter per target id. At every sensing step it receives what the team
sensed (:meth:`Estimator.observe`: the :class:`~mgc.sim.sensors.Measurements` and the
:class:`~mgc.sim.communication.Network` of the robots; a central estimator uses the
measurements, :meth:`Estimator.update`, and ignores who heard whom); at a planning instant it
reports the targets it still tracks (:meth:`Estimator.tracks`) as positions and velocities,
from which :meth:`Tracks.predict` extrapolates the target along the round (constant velocity,
reflected at the walls).

A track is *lost* when its target has not been measured for more than ``timeout`` seconds:
it is not reported, so the planner does not predict it, until the target is seen again, when
its filter starts afresh (Section VI: "they cannot predict the future locations for a lost
target, unless it appears again in the field-of-view of some robot").

:class:`MovingAverage`
    the paper's filter: the last ``window`` (5) measurements at 10 Hz; the velocity is their
    mean finite difference ``(p_last - p_first) / (t_last - t_first)`` and the position at
    time ``t`` is ``mean(p) + v (t - mean(t))`` (the window's centroid carried forward), 0
    velocity from a single measurement.
:class:`KalmanCV`
    a constant-velocity Kalman filter per axis (state position and velocity, white-acceleration
    process noise ``q`` m^2/s^3, measurement standard deviation ``r`` m), started at the first
    measurement with velocity 0 and standard deviation ``v0`` m/s.
:class:`PerRobot`
    every robot keeps its own tracks: a filter of the base kind per (robot, target) it has
    heard of, fed with the robot's own measurements and those its neighbours share over the
    :class:`~mgc.sim.communication.Network` of each step (one hop; lost with the network's
    drops, arriving ``latency`` steps late; a measurement older than what the robot already
    has is ignored). The team's view (:meth:`~Estimator.tracks`, :meth:`~Estimator.held`:
    what the metrics and a central planner use) is, per target, the track of the robot that
    heard of it last; :meth:`PerRobot.robot_tracks` is one robot's (the decentralised
    planners').
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from mgc import tolerances
from mgc._moved import moved
from mgc.errors import InvalidArgumentError
from mgc.sim.communication import Network
from mgc.sim.sensors import Measurements
from mgc.sim.world import World
from mgc.validation import check_float, check_int

__all__ = ["Tracks", "Estimator", "MovingAverage", "KalmanCV", "PerRobot"]


def _estimators_by_name() -> dict:
    """the mgc.sim.registry components of role 'estimator' (their names)"""
    return {MovingAverage.name: MovingAverage, KalmanCV.name: KalmanCV}


#: The classes by name, as before the registry (:mod:`mgc.sim.registry`).
__getattr__ = moved(__name__, {"ESTIMATORS": _estimators_by_name})


@dataclass(frozen=True, eq=False)
class Tracks:
    """The tracks held at ``time``: target ``ids`` ``(h,)``, estimated ``positions`` and
    ``velocities`` ``(h, 2)`` at that time."""

    time: float
    ids: np.ndarray
    positions: np.ndarray
    velocities: np.ndarray

    @property
    def n(self) -> int:
        return self.ids.size

    def predict(self, times: np.ndarray, world: World) -> np.ndarray:
        """Predicted positions ``(T, h, 2)`` at ``times`` (constant velocity, reflected at the
        walls of ``world``)."""
        dt = np.asarray(times, dtype=float)[:, None, None] - self.time
        xy, _ = world.reflect(self.positions[None] + dt * self.velocities[None])
        return xy


class Estimator(ABC):
    """Per-target filters with lost-track handling; see the module docstring."""

    name: str = ""

    def __init__(self, timeout: float) -> None:
        self.timeout = check_float("track_timeout", timeout, minimum=0.0)
        self.reset(0)

    def reset(self, n_targets: int) -> None:
        """Forget everything; prepare filters for target ids ``0 .. n_targets - 1``."""
        self.last = np.full(n_targets, -math.inf)  # time of the last measurement
        self._reset(n_targets)

    def held(self, t: float) -> np.ndarray:
        """Whether each target's track is held at time ``t`` (measured within the timeout)."""
        return t - self.last <= self.timeout + tolerances.SECONDS

    def grow(self, n_targets: int) -> None:
        """Make room for target ids up to ``n_targets - 1``, keeping every filter (new ids
        start unseen). :class:`PerRobot` grows a bank of (robot, target) filters this way."""
        extra = int(n_targets) - self.last.size
        if extra > 0:
            self.last = np.concatenate([self.last, np.full(extra, -math.inf)])
            self._grow(extra)

    def _grow(self, extra: int) -> None:
        """Append ``extra`` fresh filters (estimators that support :meth:`grow`)."""
        raise NotImplementedError(f"the {self.name} estimator cannot grow its filter bank")

    def lost(self, ids: np.ndarray, t: float) -> np.ndarray:
        """Which targets of ``ids`` had a track that is lost at time ``t`` (measured before,
        not within the timeout): a measurement at ``t`` re-acquires them."""
        last = self.last[ids]
        return np.isfinite(last) & (t - last > self.timeout + tolerances.SECONDS)

    def observe(self, seen: Measurements, network: Network) -> None:
        """What the team sensed at one sensing step (see the module docstring): the
        measurements go to :meth:`update`."""
        self.update(seen.t, seen.ids, seen.positions)

    def update(self, t: float, ids: np.ndarray, positions: np.ndarray) -> None:
        """Measurements ``positions`` ``(len(ids), 2)`` of targets ``ids`` at time ``t``."""
        if ids.size == 0:
            return
        fresh = ids[~self.held(t)[ids]]  # lost (or never seen): start the filter afresh
        if fresh.size:
            self._restart(fresh)
        self._update(t, ids, positions)
        self.last[ids] = t

    def tracks(self, t: float) -> Tracks:
        """The tracks held at ``t`` with their estimates at ``t``."""
        ids = np.flatnonzero(self.held(t))
        p, v = self._estimate(t, ids)
        return Tracks(float(t), ids, p, v)

    @abstractmethod
    def _reset(self, n: int) -> None: ...

    @abstractmethod
    def _restart(self, ids: np.ndarray) -> None: ...

    @abstractmethod
    def _update(self, t: float, ids: np.ndarray, positions: np.ndarray) -> None: ...

    @abstractmethod
    def _estimate(self, t: float, ids: np.ndarray) -> tuple[np.ndarray, np.ndarray]: ...

    def describe(self) -> dict:
        return {"model": self.name, "track_timeout": self.timeout}


class MovingAverage(Estimator):
    """The moving-average filter of window ``window`` of Section VI."""

    name = "moving-average"

    def __init__(self, window: int = 5, *, timeout: float = 2.0) -> None:
        self.window = check_int("window", window, minimum=1)
        super().__init__(timeout)

    def _reset(self, n):
        self.times = np.zeros((n, self.window))
        self.points = np.zeros((n, self.window, 2))
        self.count = np.zeros(n, dtype=np.int64)

    def _restart(self, ids):
        self.count[ids] = 0

    def _grow(self, extra):
        self.times = np.concatenate([self.times, np.zeros((extra, self.window))])
        self.points = np.concatenate([self.points, np.zeros((extra, self.window, 2))])
        self.count = np.concatenate([self.count, np.zeros(extra, dtype=np.int64)])

    def _update(self, t, ids, positions):
        # Shift the ring left, newest last (windows are short: a copy is cheapest).
        self.times[ids, :-1] = self.times[ids, 1:]
        self.points[ids, :-1] = self.points[ids, 1:]
        self.times[ids, -1] = t
        self.points[ids, -1] = positions
        self.count[ids] = np.minimum(self.count[ids] + 1, self.window)

    def _estimate(self, t, ids):
        W = self.window
        c = self.count[ids]
        cols = np.arange(W)[None, :] >= (W - c)[:, None]  # the valid (newest c) entries
        w = cols / np.maximum(c, 1)[:, None]
        tm = (self.times[ids] * w).sum(axis=1)
        pm = (self.points[ids] * w[..., None]).sum(axis=1)
        first = W - np.maximum(c, 1)
        rows = np.arange(ids.size)
        span = self.times[ids, -1] - self.times[ids][rows, first]
        dp = self.points[ids, -1] - self.points[ids][rows, first]
        v = np.where((span > 0)[:, None], dp / np.where(span > 0, span, 1.0)[:, None], 0.0)
        return pm + v * (t - tm)[:, None], v

    def describe(self) -> dict:
        return {**super().describe(), "window": self.window}


class KalmanCV(Estimator):
    """A constant-velocity Kalman filter per target and axis (see the module docstring)."""

    name = "kalman"

    def __init__(self, *, timeout: float = 2.0, q: float = 0.1, r: float = 0.05,
                 v0: float = 1.0) -> None:
        self.q = check_float("kalman q", q, minimum=0.0)
        self.r = check_float("kalman r", r, minimum=0.0, strict_minimum=True)
        self.v0 = check_float("kalman v0", v0, minimum=0.0)
        super().__init__(timeout)

    def _reset(self, n):
        self.time = np.zeros(n)
        self.x = np.zeros((n, 2, 2))  # [target, axis, (position, velocity)]
        self.P = np.zeros((n, 2, 2))  # shared by both axes (same noise on each)
        self.fresh = np.ones(n, dtype=bool)

    def _restart(self, ids):
        self.fresh[ids] = True

    def _grow(self, extra):
        self.time = np.concatenate([self.time, np.zeros(extra)])
        self.x = np.concatenate([self.x, np.zeros((extra, 2, 2))])
        self.P = np.concatenate([self.P, np.zeros((extra, 2, 2))])
        self.fresh = np.concatenate([self.fresh, np.ones(extra, dtype=bool)])

    def _predicted(self, t: float, ids: np.ndarray):
        dt = t - self.time[ids]
        x = self.x[ids].copy()
        x[..., 0] += dt[:, None] * x[..., 1]
        P = self.P[ids]
        p00, p01, p11 = P[:, 0, 0], P[:, 0, 1], P[:, 1, 1]
        q = self.q
        n00 = p00 + 2 * dt * p01 + dt * dt * p11 + q * dt ** 3 / 3
        n01 = p01 + dt * p11 + q * dt ** 2 / 2
        n11 = p11 + q * dt
        return x, np.stack([np.stack([n00, n01], -1), np.stack([n01, n11], -1)], -2)

    def _update(self, t, ids, positions):
        new = self.fresh[ids]
        start, old = ids[new], ids[~new]
        self.x[start, :, 0] = positions[new]
        self.x[start, :, 1] = 0.0
        self.P[start] = np.diag([self.r ** 2, self.v0 ** 2])
        if old.size:
            x, P = self._predicted(t, old)
            K = P[:, :, 0] / (P[:, 0, 0] + self.r ** 2)[:, None]  # gain (h, 2)
            innov = positions[~new] - x[..., 0]  # (h, axis)
            self.x[old] = x + K[:, None, :] * innov[..., None]
            self.P[old] = P - K[:, :, None] * P[:, None, 0, :]
        self.time[ids] = t
        self.fresh[ids] = False

    def _estimate(self, t, ids):
        x, _ = self._predicted(t, ids)
        return x[..., 0], x[..., 1]

    def describe(self) -> dict:
        return {**super().describe(), "q": self.q, "r": self.r, "v0": self.v0}



class PerRobot(Estimator):
    """Per-robot tracks (module docstring): ``base`` is a fresh estimator (moving average or
    Kalman) used as the bank of (robot, target) filters; its timeout is the tracks'."""

    name = "per-robot"

    def __init__(self, base: Estimator) -> None:
        if not isinstance(base, Estimator) or isinstance(base, PerRobot):
            raise InvalidArgumentError("estimator", base, "per-robot tracks need a base "
                                       "estimator (moving-average or kalman)")
        self.base = base
        super().__init__(base.timeout)

    # ------------------------------------------------------------------ the bank
    def reset(self, n_targets: int) -> None:
        self.n = int(n_targets)
        self.base.reset(0)
        self.keys = np.zeros(0, dtype=np.int64)      # robot * n + target, sorted
        self.slot = np.zeros(0, dtype=np.int64)      # the filter of each key
        self.robot = np.zeros(0, dtype=np.int64)     # per filter: its robot and target
        self.target = np.zeros(0, dtype=np.int64)
        self.queue: list[tuple[int, float, np.ndarray, np.ndarray, np.ndarray]] = []
        self.step = 0
        super().reset(n_targets)

    def _slots(self, robots: np.ndarray, targets: np.ndarray) -> np.ndarray:
        """The filters of (robot, target) pairs, made when new."""
        key = robots.astype(np.int64) * self.n + targets.astype(np.int64)
        pos = np.searchsorted(self.keys, key)
        known = pos < self.keys.size
        known[known] = self.keys[pos[known]] == key[known]
        if not known.all():
            new = np.unique(key[~known])
            first = self.robot.size
            self.base.grow(first + new.size)
            self.robot = np.concatenate([self.robot, new // self.n])
            self.target = np.concatenate([self.target, new % self.n])
            order = np.argsort(np.concatenate([self.keys, new]), kind="stable")
            self.keys = np.concatenate([self.keys, new])[order]
            self.slot = np.concatenate([self.slot, np.arange(first, first + new.size)])[order]
            pos = np.searchsorted(self.keys, key)
        return self.slot[pos]

    # ------------------------------------------------------------------ sensing
    def observe(self, seen, network) -> None:
        """Each robot's own measurements now, and its neighbours' from ``latency`` steps ago
        (sent over that step's delivered messages)."""
        j, i = seen.pairs
        if seen.ids.size:
            where = np.searchsorted(seen.ids, i)
            measured = (where < seen.ids.size)
            measured[measured] = seen.ids[where[measured]] == i[measured]
            j, i, xy = j[measured], i[measured], seen.positions[where[measured]]
        else:
            j, i, xy = j[:0], i[:0], np.zeros((0, 2))
        src, dst = network.messages()
        # shared: every message of robot s carries s's measurements of this step
        order = np.argsort(j, kind="stable")
        js, is_, ps = j[order], i[order], xy[order]
        starts = np.searchsorted(js, src)
        ends = np.searchsorted(js, src, side="right")
        counts = ends - starts
        take = np.concatenate([np.arange(a, b) for a, b in zip(starts, ends)]) if counts.sum() \
            else np.zeros(0, dtype=np.int64)
        shared = (np.repeat(dst, counts), is_[take], ps[take])
        self.queue.append((self.step + network.latency, seen.t, *shared))
        self._deliver(seen.t, j, i, xy)
        due = [q for q in self.queue if q[0] <= self.step]
        self.queue = [q for q in self.queue if q[0] > self.step]
        for _, t, r, tg, p in due:
            self._deliver(t, r, tg, p)
        self.step += 1

    def _deliver(self, t: float, robots: np.ndarray, targets: np.ndarray, xy: np.ndarray) -> None:
        if not robots.size:
            return
        key = robots.astype(np.int64) * self.n + targets
        key, first = np.unique(key, return_index=True)  # one measurement per pair and step
        slots = self._slots(robots[first], targets[first])
        fresh = self.base.last[slots] < t - 1e-12  # older than what the robot has: ignored
        if fresh.any():
            self.base.update(t, slots[fresh], xy[first][fresh])

    def update(self, t: float, ids: np.ndarray, positions: np.ndarray) -> None:
        raise InvalidArgumentError("estimator", self.name, "per-robot tracks are fed by observe "
                                   "(measurements and who heard whom)")

    # ------------------------------------------------------------------ what is known
    def held(self, t: float) -> np.ndarray:
        """Whether some robot holds a track of each target at ``t``."""
        out = np.zeros(self.n, dtype=bool)
        held = self.base.held(t)
        out[self.target[held]] = True
        return out

    def tracks(self, t: float) -> Tracks:
        """The team's tracks: per target, the track of the robot that heard of it last."""
        slots = np.flatnonzero(self.base.held(t))
        if not slots.size:
            return Tracks(float(t), np.zeros(0, dtype=np.int64), np.zeros((0, 2)), np.zeros((0, 2)))
        order = np.lexsort((-self.base.last[slots], self.target[slots]))
        slots = slots[order]
        keep = np.r_[True, np.diff(self.target[slots]) != 0]
        slots = slots[keep]
        p, v = self.base._estimate(t, slots)
        return Tracks(float(t), self.target[slots], p, v)

    def robot_tracks(self, robot: int, t: float) -> Tracks:
        """Robot ``robot``'s own tracks at ``t``."""
        slots = np.flatnonzero((self.robot == robot) & self.base.held(t))
        slots = slots[np.argsort(self.target[slots], kind="stable")]
        p, v = self.base._estimate(t, slots)
        return Tracks(float(t), self.target[slots], p, v)

    def every_robot_tracks(self, k: int, t: float) -> list[Tracks]:
        """:meth:`robot_tracks` of robots ``0 .. k-1`` at once."""
        slots = np.flatnonzero(self.base.held(t))
        slots = slots[np.lexsort((self.target[slots], self.robot[slots]))]
        p, v = self.base._estimate(t, slots)
        cuts = np.searchsorted(self.robot[slots], np.arange(k + 1))
        return [Tracks(float(t), self.target[slots[a:b]], p[a:b], v[a:b])
                for a, b in zip(cuts[:-1], cuts[1:])]

    def _reset(self, n):  # the bank is the base's
        pass

    def _restart(self, ids):  # pragma: no cover - the base restarts its own filters
        pass

    def _update(self, t, ids, positions):  # pragma: no cover - see observe
        pass

    def _estimate(self, t, ids):  # pragma: no cover - see tracks
        raise NotImplementedError

    def describe(self) -> dict:
        return {"model": self.name, "base": self.base.describe()}
