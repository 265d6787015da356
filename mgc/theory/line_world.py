"""A line world in which bounded-speed trackers follow the targets of Theorem 1.

Claims demonstrated (``benchmarks/results/theory.md`` has the numbers):

* on :func:`mgc.theory.theorem1.construct`'s instance, trackers whose robots move at most
  ``beta v`` have ``Q(t) / Q*(t) < alpha`` at some time; for the offline optimum this is
  *certified* (:func:`offline_optimum`: no robot trajectories at all keep ``alpha``);
* in a *control* run on the same instance with faster robots, the offline optimum keeps
  ``alpha`` (certified by a witness trajectory), so the failure is the construction's.

Model. Robot ``j`` has a horizontal position ``x_j(t)`` with ``|x_j'| <= speed`` (default
``beta v``); its altitude is chosen *freely* at every instant (the best altitudes for the
current positions, see :func:`mgc.theory.geometry.tracking_quality`). This relaxes the real
constraint (a robot's speed bounds its vertical motion too), so it only helps the trackers:
failing here means failing there. With free altitude the bottleneck quality is
``Q = f(max_i min_j |p_i - x_j|)``, a 1-D kinetic ``k``-centre objective, and
``Q*(t) = f(k-centre radius)``.

Trackers (one role each, behind :class:`Tracker`); all but the offline optimum start from the
optimal placement at ``t = 0``, and robots move on straight segments between decision times:

:class:`ChaseTracker` (greedy re-planner)
    at every step computes the optimal placement for the targets' next positions and moves each
    robot at full speed toward its matched optimal camera (matching minimising the largest move).
:class:`MyopicTracker` (greedy one-step look-ahead)
    picks, among a discretised set of moves of each robot (fractions of the reach, and the moves
    toward each camera of the next optimal placement), the joint move maximising the worst
    ``Q / Q*`` at the middle and the end of the step (ties: smallest total move).
:class:`OfflineOptimumTracker` (offline optimum)
    knows the whole motion and returns :func:`offline_optimum`'s witness trajectory.

The offline optimum (:func:`offline_optimum`) is computed *exactly in space* on a grid of
``steps + 1`` times: for a threshold ``theta`` the robot configurations that keep
``Q >= theta Q*`` at a grid time form a union of boxes (one per way of splitting the sorted
targets into ``k`` ordered contiguous blocks, robot ``j`` within the radius of all of block
``j``; robots on a line may be assumed never to cross, so ordered blocks lose nothing), and
the configurations reachable at speed ``<= speed`` are propagated as a union of boxes
(Minkowski sum with a cube, intersection, the box hull of the part with ``x_1 <= ... <= x_k``,
pruning of contained boxes). Bisection on ``theta``
gives ``theta_grid``. Requiring the threshold at grid times only is a relaxation, so

* *upper bound*: no trajectory keeps ``Q / Q*`` above ``theta_grid`` at all times; if the
  reachable set empties at ``theta = alpha`` the failure of **every** tracker (any algorithm,
  any start) is certified; on nested grids (``steps`` doubled) the bound can only decrease;
* *lower bound*: the trajectory traced back through the boxes is evaluated on a fine time grid
  and its continuous-time minimum is bounded from below rigorously (Lipschitz bounds between
  samples, :attr:`Trace.certified_min_ratio`); if that is ``>= alpha`` the control keeps
  ``alpha`` for all ``t``.

:func:`offline_convergence` doubles ``steps`` until the two bounds are within a gap and reports
every resolution. :func:`plot_traces` draws ``Q`` and ``Q*`` against time through
:mod:`mgc.plotting`.
"""

from __future__ import annotations

import itertools
import math
from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from mgc.errors import InvalidArgumentError, ProblemTooLargeError
from mgc.theory.geometry import (group_quality, optimal_placement, optimal_widths,
                                 radius_for_quality, radius_quality)
from mgc.theory.theorem1 import LineInstance
from mgc.validation import check_float, check_int, check_positive

__all__ = [
    "Trace",
    "Tracker",
    "ChaseTracker",
    "MyopicTracker",
    "OfflineOptimumTracker",
    "OfflineOptimum",
    "OfflineConvergence",
    "default_trackers",
    "evaluate_trajectory",
    "offline_optimum",
    "offline_convergence",
    "simulate",
    "plot_traces",
    "DEFAULT_REFINE",
]

#: Evaluation points per decision step (robots move on straight segments between decisions).
DEFAULT_REFINE = 8


def _instance(instance: Any) -> LineInstance:
    if not isinstance(instance, LineInstance):
        raise InvalidArgumentError("instance", instance, "must be an mgc.theory.LineInstance")
    return instance


def _speed(instance: LineInstance, speed: float | None) -> float:
    return instance.max_speed if speed is None else check_positive("speed", speed)


def _horizon(instance: LineInstance, horizon: float | None) -> float:
    return 1.25 * instance.tau if horizon is None else check_positive("horizon", horizon)


@dataclass(frozen=True)
class Trace:
    """The outcome of one tracker on one instance, evaluated on a fine time grid.

    ``robots[s, j]`` is robot ``j``'s horizontal position at ``times[s]`` (robots move on
    straight segments between the tracker's ``decision_times``); ``quality`` is ``Q(t)`` (best
    altitudes), ``optimum`` is ``Q*(t)`` computed exactly. ``certified_min_ratio`` is a rigorous
    lower bound on ``min Q/Q*`` over the whole interval, not only the samples (see
    :func:`evaluate_trajectory`). ``meta`` holds tracker-specific data (the offline optimum's
    bounds).
    """

    tracker: str
    alpha: float
    times: NDArray[np.float64]
    targets: NDArray[np.float64]
    robots: NDArray[np.float64]
    quality: NDArray[np.float64]
    optimum: NDArray[np.float64]
    max_speed: float
    decision_times: NDArray[np.float64]
    certified_min_ratio: float
    meta: dict[str, Any] = field(default_factory=dict)

    @property
    def ratio(self) -> NDArray[np.float64]:
        """``Q(t) / Q*(t)`` at the sampled times."""
        return self.quality / self.optimum

    @property
    def min_ratio(self) -> float:
        """The smallest sampled ``Q / Q*`` (an upper bound on the continuous minimum)."""
        return float(self.ratio.min())

    @property
    def argmin_time(self) -> float:
        """A time at which the sampled ratio is smallest."""
        return float(self.times[int(self.ratio.argmin())])

    @property
    def first_below_alpha(self) -> float | None:
        """The first sampled time with ``Q(t) / Q*(t) < alpha``, or ``None``."""
        below = np.flatnonzero(self.ratio < self.alpha)
        return float(self.times[below[0]]) if below.size else None

    @property
    def fails(self) -> bool:
        """Whether ``Q(t) < alpha Q*(t)`` at some sampled time (a witness of failure)."""
        return self.first_below_alpha is not None

    @property
    def keeps(self) -> bool:
        """Whether ``Q(t) >= alpha Q*(t)`` is certified for every ``t`` in the interval."""
        return self.certified_min_ratio >= self.alpha

    @property
    def speed_used(self) -> float:
        """The largest robot speed along the trace (``<= max_speed`` up to rounding)."""
        if self.times.size < 2:
            return 0.0
        dx = np.abs(np.diff(self.robots, axis=0)).max(axis=1)
        return float((dx / np.diff(self.times)).max())

    def summary(self) -> dict[str, Any]:
        """A JSON-ready summary (no arrays)."""
        out = {
            "tracker": self.tracker,
            "min_ratio": self.min_ratio,
            "certified_min_ratio": self.certified_min_ratio,
            "argmin_time": self.argmin_time,
            "first_below_alpha": self.first_below_alpha,
            "fails": self.fails,
            "keeps": self.keeps,
            "decisions": int(self.decision_times.size - 1),
            "samples": int(self.times.size),
            "speed_used": self.speed_used,
            "max_speed": self.max_speed,
        }
        out.update({k: v for k, v in self.meta.items() if not isinstance(v, np.ndarray)})
        return out


def evaluate_trajectory(instance: LineInstance, name: str, decision_times: Any, robots: Any, *,
                        speed: float | None = None, refine: int = DEFAULT_REFINE,
                        meta: dict[str, Any] | None = None) -> Trace:
    """Evaluate robots moving on straight segments through ``robots[s]`` at ``decision_times[s]``.

    ``Q`` and ``Q*`` are computed at ``refine`` points per segment. Between two samples ``a`` and
    ``b`` (``delta`` apart) the bottleneck radius ``r`` is ``(u + w)``-Lipschitz (``w`` the
    fastest robot on that interval, at most ``speed``) and the
    optimal width ``W*`` is ``2 u``-Lipschitz (``u`` the fastest target), so on the segment
    ``r <= (r_a + r_b + (u + w) delta) / 2`` and ``W* >= (W_a + W_b - 2 u delta) / 2``; as
    the quality is decreasing in both, ``Q / Q* >= f(r_up) / g(W_low)`` there. The minimum of that
    over all segments is :attr:`Trace.certified_min_ratio`.

    Raises :class:`mgc.errors.InvalidArgumentError` if a robot moves faster than ``speed``.
    """
    inst = _instance(instance)
    spd = _speed(inst, speed)
    refine = check_int("refine", refine, minimum=1)
    dec = np.asarray(decision_times, dtype=float)
    rob = np.asarray(robots, dtype=float)
    if dec.ndim != 1 or dec.size < 2 or np.any(np.diff(dec) <= 0):
        raise InvalidArgumentError("decision_times", dec.shape, "must be >= 2 increasing times")
    if rob.shape != (dec.size, inst.k):
        raise InvalidArgumentError("robots", rob.shape, f"must have shape ({dec.size}, {inst.k})")
    moved = np.abs(np.diff(rob, axis=0)).max(axis=1) / np.diff(dec)
    if moved.max() > spd * (1 + 1e-9) + 1e-12:
        raise InvalidArgumentError("robots", float(moved.max()),
                                   f"a robot moves faster than the speed limit {spd:g}")
    frac = np.linspace(0.0, 1.0, refine + 1)[:-1]
    times = np.concatenate([dec[:-1, None] + frac[None, :] * np.diff(dec)[:, None],
                            dec[-1:, None]], axis=None)
    pos = np.stack([np.interp(times, dec, rob[:, j]) for j in range(inst.k)], axis=1)
    targets = inst.target_positions(times)
    radius = np.abs(targets[:, :, None] - pos[:, None, :]).min(axis=2).max(axis=1)
    width = optimal_widths(targets, inst.k)
    kw = {"z_min": inst.z_min, "phi": inst.phi}
    quality = np.asarray(radius_quality(radius, **kw), dtype=float)
    optimum = np.asarray(group_quality(width, **kw), dtype=float)
    u = float(np.max(np.abs(inst.velocities)))
    delta = np.diff(times)
    # robots move on straight segments: on each sample interval their speed is known exactly
    rate = u + np.abs(np.diff(pos, axis=0)).max(axis=1) / delta * (1 + 1e-9)
    r_up = np.maximum((radius[:-1] + radius[1:] + rate * delta) / 2.0,
                      np.maximum(radius[:-1], radius[1:]))
    w_low = np.clip((width[:-1] + width[1:] - 2.0 * u * delta) / 2.0, 0.0,
                    np.minimum(width[:-1], width[1:]))
    bound = np.asarray(radius_quality(r_up, **kw)) / np.asarray(group_quality(w_low, **kw))
    certified = float(min(bound.min(), (quality / optimum).min()))
    return Trace(name, inst.alpha, times, targets, pos, quality, optimum, spd, dec, certified,
                 dict(meta or {}))


def _start(inst: LineInstance) -> NDArray[np.float64]:
    pl = optimal_placement(inst.target_positions(0.0), inst.k, z_min=inst.z_min, phi=inst.phi)
    return np.sort(np.array([c for c, _ in pl.cameras], dtype=float))


class Tracker(ABC):
    """A planner of robot trajectories: ``plan`` returns its trace on ``[0, horizon]``."""

    name: str = "tracker"

    @abstractmethod
    def plan(self, instance: LineInstance, horizon: float, *, speed: float | None = None
             ) -> Trace:
        """Plan and evaluate robot trajectories on ``[0, horizon]`` at robot speed ``speed``
        (default the instance's ``beta v``)."""


class _Online(Tracker):
    """A tracker that decides step by step from the targets' current and next positions."""

    def __init__(self, steps: int = 400, refine: int = DEFAULT_REFINE):
        self.steps = check_int("steps", steps, minimum=1)
        self.refine = check_int("refine", refine, minimum=1)

    @abstractmethod
    def step(self, inst: LineInstance, robots: NDArray, now: float, dt: float,
             reach: float) -> NDArray:
        """New robot positions, each within ``reach`` of the old, for the step ``now -> now+dt``."""

    def plan(self, instance: LineInstance, horizon: float, *, speed: float | None = None
             ) -> Trace:
        inst = _instance(instance)
        spd = _speed(inst, speed)
        times = np.linspace(0.0, check_positive("horizon", horizon), self.steps + 1)
        robots = np.empty((times.size, inst.k))
        robots[0] = _start(inst)
        for s in range(1, times.size):
            dt = times[s] - times[s - 1]
            reach = spd * dt
            new = self.step(inst, robots[s - 1], float(times[s - 1]), float(dt), reach)
            robots[s] = np.clip(new, robots[s - 1] - reach, robots[s - 1] + reach)
        return evaluate_trajectory(inst, self.name, times, robots, speed=spd, refine=self.refine)


class ChaseTracker(_Online):
    """Greedy re-planner: move every robot toward the instantaneous optimum, at full speed.

    Robots are matched to the optimal placement's cameras (for the targets' next positions) by
    the permutation minimising the largest distance, then the total distance.
    """

    name = "greedy re-planner (chase Q*)"

    def step(self, inst, robots, now, dt, reach):
        nxt = inst.target_positions(now + dt)
        pl = optimal_placement(nxt, inst.k, z_min=inst.z_min, phi=inst.phi)
        goal = np.array([c for c, _ in pl.cameras])
        best, best_key = None, None
        for perm in itertools.permutations(range(inst.k)):
            d = np.abs(goal[list(perm)] - robots)
            key = (float(d.max()), float(d.sum()))
            if best_key is None or key < best_key:
                best, best_key = perm, key
        target = goal[list(best)]
        return robots + np.clip(target - robots, -reach, reach)


class MyopicTracker(_Online):
    """Greedy one-step look-ahead: the joint move maximising the step's worst ``Q / Q*``.

    Each robot may move by ``reach * s`` for ``s`` in ``moves`` values spread over [-1, 1], or
    toward any camera of the optimal placement for the targets' next positions (clipped to the
    reach). A joint move is scored by ``min Q / Q*`` at the middle and at the end of the step
    (robots move on straight segments); ties go to the smallest total move. Refuses more than
    ``max_candidates`` joint moves (:class:`mgc.errors.ProblemTooLargeError`).
    """

    name = "greedy one-step look-ahead"

    def __init__(self, steps: int = 400, moves: int = 9, *, refine: int = DEFAULT_REFINE,
                 max_candidates: int = 200_000):
        super().__init__(steps, refine)
        self.fractions = np.linspace(-1.0, 1.0, check_int("moves", moves, minimum=1))
        self.max_candidates = check_int("max_candidates", max_candidates, minimum=1)

    def step(self, inst, robots, now, dt, reach):
        nxt = inst.target_positions(now + dt)
        pl = optimal_placement(nxt, inst.k, z_min=inst.z_min, phi=inst.phi)
        goals = np.array([c for c, _ in pl.cameras])
        options = [np.unique(np.concatenate([
            x + reach * self.fractions, np.clip(goals, x - reach, x + reach)])) for x in robots]
        count = math.prod(o.size for o in options)
        if count > self.max_candidates:
            raise ProblemTooLargeError(
                f"one-step look-ahead needs {count} joint moves for k = {inst.k}, more than "
                f"max_candidates = {self.max_candidates}; pass fewer moves")
        grids = np.meshgrid(*options, indexing="ij")
        cand = np.stack([g.reshape(-1) for g in grids], axis=1)  # (C, k)
        score = np.full(cand.shape[0], np.inf)
        for lam in (0.5, 1.0):
            p = inst.target_positions(now + lam * dt)
            x = robots + lam * (cand - robots)
            radius = np.abs(p[None, :, None] - x[:, None, :]).min(axis=2).max(axis=1)
            q = np.asarray(radius_quality(radius, z_min=inst.z_min, phi=inst.phi))
            qs = float(group_quality(optimal_widths(p[None, :], inst.k)[0], z_min=inst.z_min,
                                     phi=inst.phi))
            score = np.minimum(score, q / qs)
        move = np.abs(cand - robots).sum(axis=1)
        best = np.lexsort((move, -score))[0]
        return cand[best]


# --- the offline optimum -------------------------------------------------------------------

@lru_cache(maxsize=64)
def _blocks(n: int, k: int) -> NDArray[np.int64]:
    """Every split of ``n`` sorted targets into ``k`` ordered contiguous blocks (maybe empty):
    rows of boundaries ``0 = b_0 <= b_1 <= ... <= b_k = n``."""
    rows = [(0, *cuts, n) for cuts in itertools.combinations_with_replacement(range(n + 1), k - 1)]
    return np.array(rows, dtype=np.int64)


def _feasible_boxes(p: NDArray, radius: float, blocks: NDArray) -> tuple[NDArray, NDArray]:
    """Boxes ``[lo, hi]`` of robot positions covering the sorted targets ``p`` within ``radius``."""
    k = blocks.shape[1] - 1
    lo = np.full((blocks.shape[0], k), -np.inf)
    hi = np.full((blocks.shape[0], k), np.inf)
    for j in range(k):
        a, b = blocks[:, j], blocks[:, j + 1]
        full = b > a
        lo[full, j] = p[b[full] - 1] - radius
        hi[full, j] = p[a[full]] + radius
    ok = np.all(lo <= hi, axis=1)
    return lo[ok], hi[ok]


def _sorted_hull(lo: NDArray, hi: NDArray) -> tuple[NDArray, NDArray]:
    """The box hull of each box's part in the sorted cone ``x_1 <= ... <= x_k`` (empty parts
    dropped). It lies between that part and the box, so it keeps every sorted configuration
    (enough: trajectories on a line can be uncrossed) and adds none that is not in the box."""
    lo = np.maximum.accumulate(lo, axis=1)
    hi = np.minimum.accumulate(hi[:, ::-1], axis=1)[:, ::-1]
    ok = np.all(lo <= hi, axis=1)
    return lo[ok], hi[ok]


def _prune(lo: NDArray, hi: NDArray, chunk: int = 256) -> tuple[NDArray, NDArray]:
    """Drop duplicate boxes and boxes contained in another box of the union.

    Box ``i`` lies in box ``j`` iff ``a_j <= a_i`` componentwise for ``a = (lo, -hi)``. Rows are
    taken in increasing order of the sum of their per-column ranks, which a containing (distinct)
    box always has smaller, so each chunk is checked only against itself and the boxes kept so
    far (a skyline computation, ``O(N (S + chunk))`` for ``S`` boxes kept).
    """
    if lo.shape[0] <= 1:
        return lo, hi
    k = lo.shape[1]
    a = np.unique(np.concatenate([lo, -hi], axis=1), axis=0)
    ranks = np.empty(a.shape, dtype=np.int64)
    for c in range(a.shape[1]):
        ranks[:, c] = np.searchsorted(np.unique(a[:, c]), a[:, c])
    a = a[np.argsort(ranks.sum(axis=1), kind="stable")]
    kept = np.empty((0, a.shape[1]))
    for start in range(0, a.shape[0], chunk):
        block = a[start:start + chunk]
        alive = ~np.any(np.all(kept[None, :, :] <= block[:, None, :], axis=2), axis=1)
        inner = np.all(block[None, :, :] <= block[:, None, :], axis=2)  # [i, j]: j contains i
        np.fill_diagonal(inner, False)
        alive &= ~inner.any(axis=1)
        kept = np.concatenate([kept, block[alive]])
    return kept[:, :k], -kept[:, k:]


@dataclass(frozen=True)
class _Grid:
    times: NDArray[np.float64]
    sorted_targets: NDArray[np.float64]
    widths: NDArray[np.float64]
    q_star: NDArray[np.float64]


def _grid(inst: LineInstance, horizon: float, steps: int) -> _Grid:
    times = np.linspace(0.0, horizon, steps + 1)
    p = np.sort(inst.target_positions(times), axis=1)
    w = optimal_widths(p, inst.k)
    qs = np.asarray(group_quality(w, z_min=inst.z_min, phi=inst.phi))
    return _Grid(times, p, w, qs)


def _outer_radii(inst: LineInstance, grid: _Grid, theta: float) -> NDArray:
    """Radii for ``Q >= theta Q*`` at the grid times (rounding goes the relaxation's way)."""
    scale = max(1.0, float(np.abs(grid.sorted_targets).max()))
    r = np.asarray(radius_for_quality(theta * grid.q_star, z_min=inst.z_min, phi=inst.phi))
    return r * (1 + 1e-12) + 1e-12 * scale


def _inner_radii(inst: LineInstance, grid: _Grid, theta: float, speed: float) -> NDArray:
    """Radii at the grid times that guarantee ``Q >= theta Q*`` at *every* time.

    On an interval of length ``dt`` between grid times, the radius exceeds its larger end value
    by at most ``(u + speed) dt / 2`` and ``Q*`` is at most ``g(W_low)`` with
    ``W_low = (W_a + W_b - 2 u dt) / 2`` (see :func:`evaluate_trajectory`); a grid time keeps
    the smaller of its two intervals' allowances.
    """
    u = float(np.max(np.abs(inst.velocities)))
    dt = np.diff(grid.times)
    w = grid.widths
    w_low = np.clip((w[:-1] + w[1:] - 2.0 * u * dt) / 2.0, 0.0, np.minimum(w[:-1], w[1:]))
    q_up = np.asarray(group_quality(w_low, z_min=inst.z_min, phi=inst.phi))
    allow = np.asarray(radius_for_quality(theta * q_up, z_min=inst.z_min, phi=inst.phi))
    allow = allow - (u + speed) * dt / 2.0
    r = np.empty(grid.times.size)
    r[0], r[-1] = allow[0], allow[-1]
    r[1:-1] = np.minimum(allow[:-1], allow[1:])
    scale = max(1.0, float(np.abs(grid.sorted_targets).max()))
    return r * (1 - 1e-12) - 1e-12 * scale


def _reach(inst: LineInstance, grid: _Grid, radii: NDArray, speed: float, *,
           keep: bool, max_boxes: int) -> tuple[int | None, list, int]:
    """Propagate the reachable boxes for the radii at the grid times: returns (first grid index
    where the set is empty or None, the boxes per step if ``keep``, the largest box count)."""
    blocks = _blocks(inst.n, inst.k)
    history, most = [], 0
    lo = hi = None
    for s in range(grid.times.size):
        if not radii[s] >= 0:  # negative (or nan): nothing is within it
            return s, history, most
        flo, fhi = _sorted_hull(*_feasible_boxes(grid.sorted_targets[s], float(radii[s]),
                                                 blocks))
        if s == 0:
            lo, hi = _prune(flo, fhi)
        else:
            step = speed * float(grid.times[s] - grid.times[s - 1])
            glo, ghi = lo - step, hi + step
            # a feasible box inside one grown box is reached whole: its other pieces are inside it
            whole = np.any(np.all(glo[:, None, :] <= flo[None, :, :], axis=2)
                           & np.all(ghi[:, None, :] >= fhi[None, :, :], axis=2), axis=0)
            part = ~whole
            if lo.shape[0] * int(part.sum()) > max_boxes * 16:
                raise ProblemTooLargeError(
                    f"offline optimum: {lo.shape[0] * int(part.sum())} candidate boxes at one step "
                    f"(k = {inst.k}), more than 16 max_boxes = {16 * max_boxes}")
            nlo = np.maximum(glo[:, None, :], flo[None, part, :]).reshape(-1, inst.k)
            nhi = np.minimum(ghi[:, None, :], fhi[None, part, :]).reshape(-1, inst.k)
            nlo, nhi = _sorted_hull(nlo, nhi)
            lo, hi = _prune(np.concatenate([flo[whole], nlo]), np.concatenate([fhi[whole], nhi]))
        most = max(most, lo.shape[0])
        if most > max_boxes:
            raise ProblemTooLargeError(
                f"offline optimum needs more than max_boxes = {max_boxes} boxes (k = {inst.k})")
        if keep:
            history.append((lo, hi))
        if lo.shape[0] == 0:
            return s, history, most
    return None, history, most


def _trace_back(inst: LineInstance, grid: _Grid, history: list, speed: float) -> NDArray:
    """A trajectory through the reachable boxes (speed-feasible by construction)."""
    S = len(history) - 1
    ref = _start(inst) if S == 0 else np.sort(np.array(
        [c for c, _ in optimal_placement(grid.sorted_targets[S], inst.k, z_min=inst.z_min,
                                         phi=inst.phi).cameras]))
    lo, hi = history[S]
    x = np.clip(ref, lo[0], hi[0])
    path = [x]
    for s in range(S - 1, -1, -1):
        lo, hi = history[s]
        y = np.clip(x[None, :], lo, hi)
        d = np.abs(y - x[None, :]).max(axis=1)
        x = y[int(np.argmin(d))]
        path.append(x)
    path.reverse()
    robots = np.array(path)
    # Exact speed feasibility up to rounding: pull any overshoot back onto the limit.
    for s in range(1, robots.shape[0]):
        step = speed * float(grid.times[s] - grid.times[s - 1])
        robots[s] = np.clip(robots[s], robots[s - 1] - step, robots[s - 1] + step)
    return robots


@dataclass(frozen=True)
class OfflineOptimum:
    """The offline optimum of ``min_t Q(t)/Q*(t)`` at one time resolution (``steps``).

    ``upper``: no robot trajectories keep the ratio above it at all times (the grid threshold
    at which the reachable set empties, ``1.0`` if it never does). ``inner``: the best threshold
    of the inner problem (radii shrunk so that grid times speak for the intervals between them).
    ``lower``: the certified continuous-time minimum of the witness trajectory ``trace``, the
    better of the inner problem's witness (``>= inner`` by construction) and the grid problem's.
    So the continuous offline optimum lies in ``[lower, upper]``.
    ``feasible_at_alpha`` is the grid test at ``theta = alpha``; when it is false, ``fails_by`` is
    the grid time by which every algorithm has dropped below ``alpha``.
    """

    steps: int
    horizon: float
    speed: float
    upper: float
    inner: float
    lower: float
    feasible_at_alpha: bool
    fails_by: float | None
    max_boxes: int
    trace: Trace

    @property
    def dt(self) -> float:
        """The time step ``horizon / steps``."""
        return self.horizon / self.steps

    @property
    def certified_failure(self) -> bool:
        """Every tracker (any algorithm, any start) drops below ``alpha`` somewhere."""
        return not self.feasible_at_alpha

    @property
    def certified_keep(self) -> bool:
        """The witness trajectory keeps ``Q >= alpha Q*`` at every time."""
        return self.lower >= self.trace.alpha

    def summary(self) -> dict[str, Any]:
        """A JSON-ready summary."""
        return {"steps": self.steps, "dt": self.dt, "horizon": self.horizon,
                "speed": self.speed, "upper": self.upper, "inner": self.inner,
                "lower": self.lower, "feasible_at_alpha": self.feasible_at_alpha,
                "fails_by": self.fails_by, "max_boxes": self.max_boxes,
                "certified_failure": self.certified_failure,
                "certified_keep": self.certified_keep}


def _bisect(feasible, lo: float, hi: float, tol: float) -> tuple[float, float]:
    """``feasible(lo)`` holds and ``feasible(hi)`` does not: shrink ``[lo, hi]`` to ``tol``."""
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        if feasible(mid):
            lo = mid
        else:
            hi = mid
    return lo, hi


def offline_optimum(instance: LineInstance, *, steps: int = 128, speed: float | None = None,
                    horizon: float | None = None, tol: float = 1e-4,
                    refine: int = DEFAULT_REFINE, max_boxes: int = 5_000,
                    hint: OfflineOptimum | None = None) -> OfflineOptimum:
    """The offline optimum over all robot trajectories, bracketed at ``steps + 1`` grid times.

    See the module docstring: ``upper`` bounds every tracker (requirement at grid times only, a
    relaxation), ``lower`` is certified for a witness trajectory (the inner problem, whose radii
    leave room for the drift between grid times). Both by bisection on the threshold to
    ``tol``. The work is ``O(steps * boxes * blocks)`` per threshold, with
    ``blocks = C(2k, k - 1)`` (15 for k = 3); the boxes stay few for k = 3 (under 100), more
    for k >= 4 at fine resolutions: beyond ``max_boxes`` it raises
    :class:`mgc.errors.ProblemTooLargeError`. ``hint``, the run at a coarser nested grid (half
    the steps, same horizon and speed), narrows the bisection: the upper bound cannot grow.

    >>> from mgc.theory.theorem1 import construct
    >>> opt = offline_optimum(construct(0.5, 1.0), steps=32)
    >>> opt.certified_failure, opt.lower <= opt.upper < 0.5
    (True, True)
    """
    inst = _instance(instance)
    spd = _speed(inst, speed)
    H = _horizon(inst, horizon)
    steps = check_int("steps", steps, minimum=1)
    tol = check_float("tol", tol, minimum=0.0, strict_minimum=True, maximum=0.5)
    max_boxes = check_int("max_boxes", max_boxes, minimum=1)
    grid = _grid(inst, H, steps)
    most = 0

    def run(radii, keep=False):
        nonlocal most
        empty, hist, boxes = _reach(inst, grid, radii, spd, keep=keep, max_boxes=max_boxes)
        most = max(most, boxes)
        return empty, hist

    def outer(theta: float) -> bool:
        return run(_outer_radii(inst, grid, theta))[0] is None

    def inner(theta: float) -> bool:
        return run(_inner_radii(inst, grid, theta, spd))[0] is None

    empty_alpha = run(_outer_radii(inst, grid, inst.alpha))[0]
    fails_by = None if empty_alpha is None else float(grid.times[empty_alpha])
    nested = (hint is not None and hint.horizon == H and hint.speed == spd
              and steps % hint.steps == 0)
    ceiling = min(1.0, hint.upper) if nested else 1.0  # nested grids: upper cannot grow
    if outer(ceiling):
        grid_lower = upper = ceiling
    elif empty_alpha is None:
        grid_lower, upper = _bisect(outer, inst.alpha, ceiling, tol)
    else:
        grid_lower, upper = _bisect(outer, 0.0, min(inst.alpha, ceiling), tol)
    floor = hint.inner if nested and hint.inner <= upper and inner(hint.inner) else 0.0
    inner_t = upper if inner(upper) else _bisect(inner, floor, upper, tol)[0]
    # Two witnesses, each certified by evaluate_trajectory: the inner problem's (certified by
    # construction to stay >= inner_t) and the grid problem's (often better at high speeds).
    best = None
    for label, radii in (("inner", _inner_radii(inst, grid, inner_t, spd)),
                         ("grid", _outer_radii(inst, grid, grid_lower))):
        _, hist = run(radii, keep=True)
        robots = _trace_back(inst, grid, hist, spd)
        tr = evaluate_trajectory(inst, OfflineOptimumTracker.name, grid.times, robots,
                                 speed=spd, refine=refine,
                                 meta={"inner": inner_t, "upper": upper, "steps": steps,
                                       "witness": label})
        if best is None or tr.certified_min_ratio > best.certified_min_ratio:
            best = tr
    return OfflineOptimum(steps, H, spd, upper, inner_t, best.certified_min_ratio,
                          empty_alpha is None, fails_by, most, best)


@dataclass(frozen=True)
class OfflineConvergence:
    """:func:`offline_optimum` at doubling resolutions; ``runs[-1]`` is the finest.

    ``converged`` when the certified bounds ``upper - lower`` of the finest run are within
    ``gap``. ``verdict``: ``"fails"`` (certified: no tracker keeps alpha), ``"keeps"``
    (certified: the witness keeps alpha at all times) or ``"undecided"``.
    """

    runs: tuple[OfflineOptimum, ...]
    gap: float

    @property
    def final(self) -> OfflineOptimum:
        """The finest run."""
        return self.runs[-1]

    @property
    def converged(self) -> bool:
        """Whether the finest run's bounds are within ``gap``."""
        return self.final.upper - self.final.lower <= self.gap

    @property
    def verdict(self) -> str:
        """``"fails"``, ``"keeps"`` or ``"undecided"`` (see the class docstring)."""
        if any(r.certified_failure for r in self.runs):
            return "fails"
        if any(r.certified_keep for r in self.runs):
            return "keeps"
        return "undecided"

    def summary(self) -> dict[str, Any]:
        """A JSON-ready summary: every resolution, the verdict, whether converged."""
        return {"verdict": self.verdict, "converged": self.converged, "gap": self.gap,
                "resolution_steps": self.final.steps, "resolution_dt": self.final.dt,
                "runs": [r.summary() for r in self.runs]}


def offline_convergence(instance: LineInstance, *, speed: float | None = None,
                        horizon: float | None = None, start: int = 32, max_steps: int = 1024,
                        gap: float = 0.01, until: str = "gap", tol: float = 1e-4,
                        refine: int = DEFAULT_REFINE, max_boxes: int = 5_000,
                        resume: OfflineConvergence | None = None) -> OfflineConvergence:
    """Run :func:`offline_optimum` with ``steps = start, 2 start, ...`` (nested time grids, so
    ``upper`` never increases) until ``upper - lower <= gap`` (``until="gap"``) or, with
    ``until="decided"``, as soon as the verdict is certified either way; never beyond
    ``max_steps``. Every resolution is kept, to show the convergence. ``resume`` continues an
    earlier convergence of the same instance, speed and horizon (its runs are kept)."""
    start = check_int("start", start, minimum=1)
    max_steps = check_int("max_steps", max_steps, minimum=start)
    gap = check_float("gap", gap, minimum=0.0, strict_minimum=True)
    if until not in ("gap", "decided"):
        raise InvalidArgumentError("until", until, "must be 'gap' or 'decided'")
    runs: list[OfflineOptimum] = list(resume.runs) if resume is not None else []
    if runs and (runs[-1].upper - runs[-1].lower <= gap or runs[-1].steps * 2 > max_steps):
        return OfflineConvergence(tuple(runs), gap)
    steps = runs[-1].steps * 2 if runs else start
    while steps <= max_steps:
        run = offline_optimum(instance, steps=steps, speed=speed, horizon=horizon, tol=tol,
                              refine=refine, max_boxes=max_boxes,
                              hint=runs[-1] if runs else None)
        runs.append(run)
        if run.upper - run.lower <= gap:
            break
        if until == "decided" and (run.certified_failure or run.certified_keep):
            break
        steps *= 2
    return OfflineConvergence(tuple(runs), gap)


class OfflineOptimumTracker(Tracker):
    """Offline optimum (knows all motion): :func:`offline_optimum`'s witness trajectory."""

    name = "offline optimum (knows all motion)"

    def __init__(self, steps: int = 128, refine: int = DEFAULT_REFINE):
        self.steps = check_int("steps", steps, minimum=1)
        self.refine = check_int("refine", refine, minimum=1)

    def plan(self, instance: LineInstance, horizon: float, *, speed: float | None = None
             ) -> Trace:
        return offline_optimum(instance, steps=self.steps, speed=speed, horizon=horizon,
                               refine=self.refine).trace


def default_trackers(*, steps: int = 400, dp_steps: int = 128) -> list[Tracker]:
    """The three trackers: chase, one-step look-ahead, offline optimum."""
    return [ChaseTracker(steps), MyopicTracker(steps), OfflineOptimumTracker(dp_steps)]


def simulate(instance: LineInstance, tracker: Tracker, *, horizon: float | None = None,
             speed: float | None = None) -> Trace:
    """Run ``tracker`` on ``instance`` over ``[0, horizon]`` (default ``1.25 tau``) with robots
    of speed ``speed`` (default ``beta v``; a larger one is a control run)."""
    inst = _instance(instance)
    if not isinstance(tracker, Tracker):
        raise InvalidArgumentError("tracker", tracker, "must be an mgc.theory.line_world.Tracker")
    return tracker.plan(inst, _horizon(inst, horizon), speed=_speed(inst, speed))


def _short(name: str) -> str:
    """A tracker's name without its parenthesised gloss, for legends."""
    return name.split(" (")[0]


def plot_traces(traces: Sequence[Trace], path: str | Path, instance: LineInstance, *,
                control: Sequence[Trace] = (), dpi: float | None = None,
                time_unit: str = "s") -> Path:
    """The Theorem 1 figure: ``Q(t)`` and ``Q*(t)`` (top), ``Q(t)/Q*(t)`` against ``alpha``
    (bottom), for ``traces`` under the construction and, dashed, ``control`` traces (faster
    robots). The format comes from ``path``'s extension (:mod:`mgc.plotting`)."""
    from mgc import plotting

    inst = _instance(instance)
    plotting.check_path(path, dpi=dpi)
    horizon = max((float(t.times[-1]) for t in [*traces, *control]), default=1.25 * inst.tau)
    tt = np.linspace(0.0, horizon, 800)
    qs = np.asarray(group_quality(optimal_widths(inst.target_positions(tt), inst.k),
                                  z_min=inst.z_min, phi=inst.phi))
    title = (rf"Theorem 1 line instance, $k = {inst.k}$: $\alpha = {inst.alpha:g}$, "
             rf"$\beta = {inst.beta:g}$")
    caption = (rf"$d_{{12}} = {inst.d12:.3g}$, $d_{{23}} = {inst.d23:.3g}$ m; "
               rf"$\tau = {inst.tau:.3g}$ {time_unit} (dotted), $t_{{sep}}$ (dash-dot). "
               "Solid: robots at the construction's speed; dashed: control run.")
    with plotting.figure(path, width="page", nrows=2, aspect=0.32, sharex=True, title=title,
                         caption=caption, dpi=dpi) as (fig, (top, bottom)):
        top.plot(tt, qs, color="black", lw=2.0, label=r"$Q^*(t)$")
        for i, tr in enumerate(traces):
            top.plot(tr.times, tr.quality, color=plotting.color(i), label=_short(tr.tracker))
            bottom.plot(tr.times, tr.ratio, color=plotting.color(i),
                        label=f"{_short(tr.tracker)}: min {tr.min_ratio:.3f}")
        for i, tr in enumerate(control):
            bottom.plot(tr.times, tr.ratio, color=plotting.color(i), ls="--",
                        label=rf"{_short(tr.tracker)}, control ({tr.max_speed / inst.v:g}$v$): "
                              f"min {tr.certified_min_ratio:.3f}")
        bottom.axhline(inst.alpha, color=plotting.color(1), ls=":", lw=1.2,
                       label=rf"$\alpha = {inst.alpha:g}$")
        for ax in (top, bottom):
            ax.axvline(inst.tau, color="grey", ls=":", lw=0.9)
            ax.axvline(inst.t_sep, color="grey", ls="-.", lw=0.8)
        plotting.axis_labels(top, None, "bottleneck quality (1/m)")
        plotting.axis_labels(bottom, f"time ({time_unit})", r"$Q(t)\,/\,Q^*(t)$")
        bottom.set_ylim(0.0, 1.05)
        plotting.legend(top, outside=True)
        plotting.legend(bottom, outside=True)
    return Path(path)
