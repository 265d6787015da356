"""A line world in which bounded-speed trackers follow the targets of Theorem 1.

Claim demonstrated: on :func:`mgc.theory.theorem1.construct`'s instance, trackers whose robots
move at most ``beta v`` have ``Q(t) / Q*(t) < alpha`` at some time — the greedy re-planners
soon after ``t1, t2`` become the better pair, and even the offline planner that knows all target
motion and picks the best bounded-speed trajectories on a grid.

Model. Robot ``j`` has a horizontal position ``x_j(t)`` with ``|x_j'| <= beta v``; its altitude is
chosen *freely* at every instant (the best altitudes for the current positions, see
:func:`mgc.theory.geometry.tracking_quality`). This relaxes the real constraint (a robot's speed
bounds its vertical motion too), so it only helps the trackers: failing here means failing
there. With free altitude the bottleneck quality is ``Q = f(max_i min_j |p_i - x_j|)``, a 1-D
kinetic ``k``-centre objective, and ``Q*(t) = f(k-centre radius)``.

Trackers (one role each, behind :class:`Tracker`):

:class:`ChaseTracker` (greedy re-planner)
    at every step computes the optimal placement for the targets' next positions and moves each
    robot at full speed toward its matched optimal camera (matching minimising the largest move).
:class:`MyopicTracker` (greedy one-step look-ahead)
    picks, among a discretised set of moves of each robot, the joint move maximising the next
    step's ``Q`` (ties: smallest total move).
:class:`OfflineDPTracker` (offline optimum on a grid)
    knows the whole motion; dynamic programming over robot positions on a grid (robot ``j``'s
    grid passes through its optimal start; one cell ``h = beta v dt`` per time step ``dt``)
    maximises ``min_t Q(t) / Q*(t)`` over the grid times.

All start from the optimal placement at ``t = 0``. :func:`simulate` returns a :class:`Trace`;
:func:`plot_traces` draws ``Q`` and ``Q*`` over time (matplotlib, Agg canvas, no display).
"""

from __future__ import annotations

import itertools
import math
from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from mgc.errors import InvalidArgumentError, ProblemTooLargeError
from mgc.theory.geometry import optimal_placement, q_star, radius_quality, tracking_quality
from mgc.theory.theorem1 import LineInstance

__all__ = [
    "Trace",
    "Tracker",
    "ChaseTracker",
    "MyopicTracker",
    "OfflineDPTracker",
    "default_trackers",
    "simulate",
    "plot_traces",
]


@dataclass(frozen=True)
class Trace:
    """The outcome of one tracker on one instance.

    ``robots[s, j]`` is robot ``j``'s horizontal position at ``times[s]``; ``quality`` is ``Q(t)``
    (best altitudes), ``optimum`` is ``Q*(t)`` computed exactly.
    """

    tracker: str
    alpha: float
    times: NDArray[np.float64]
    targets: NDArray[np.float64]
    robots: NDArray[np.float64]
    quality: NDArray[np.float64]
    optimum: NDArray[np.float64]
    max_speed: float

    @property
    def ratio(self) -> NDArray[np.float64]:
        """``Q(t) / Q*(t)``."""
        return self.quality / self.optimum

    @property
    def min_ratio(self) -> float:
        return float(self.ratio.min())

    @property
    def argmin_time(self) -> float:
        return float(self.times[int(self.ratio.argmin())])

    @property
    def first_below_alpha(self) -> float | None:
        """The first time with ``Q(t) / Q*(t) < alpha``, or ``None``."""
        below = np.flatnonzero(self.ratio < self.alpha)
        return float(self.times[below[0]]) if below.size else None

    @property
    def fails(self) -> bool:
        """Whether ``Q(t) < alpha Q*(t)`` at some simulated time."""
        return self.first_below_alpha is not None

    @property
    def speed_used(self) -> float:
        """The largest robot speed along the trace (``<= max_speed`` up to rounding)."""
        if self.times.size < 2:
            return 0.0
        dx = np.abs(np.diff(self.robots, axis=0)).max(axis=1)
        return float((dx / np.diff(self.times)).max())

    def summary(self) -> dict[str, Any]:
        return {
            "tracker": self.tracker,
            "min_ratio": self.min_ratio,
            "argmin_time": self.argmin_time,
            "first_below_alpha": self.first_below_alpha,
            "fails": self.fails,
            "steps": int(self.times.size - 1),
            "speed_used": self.speed_used,
            "max_speed": self.max_speed,
        }


def _trace(name: str, inst: LineInstance, times: NDArray, robots: NDArray) -> Trace:
    targets = inst.target_positions(times)
    quality = np.asarray(
        tracking_quality(targets, robots, z_min=inst.z_min, phi=inst.phi), dtype=float
    )
    optimum = np.array([q_star(p, inst.k, z_min=inst.z_min, phi=inst.phi) for p in targets])
    return Trace(name, inst.alpha, times, targets, robots, quality, optimum, inst.max_speed)


def _start(inst: LineInstance) -> NDArray[np.float64]:
    pl = optimal_placement(inst.target_positions(0.0), inst.k, z_min=inst.z_min, phi=inst.phi)
    return np.sort(np.array([c for c, _ in pl.cameras], dtype=float))


class Tracker(ABC):
    """A planner of robot trajectories: ``plan`` returns its trace on ``[0, horizon]``."""

    name: str = "tracker"

    @abstractmethod
    def plan(self, instance: LineInstance, horizon: float) -> Trace:
        """Plan and evaluate robot trajectories on ``[0, horizon]``."""


class _Online(Tracker):
    """A tracker that decides step by step from the targets' current and next positions."""

    def __init__(self, steps: int = 400):
        if int(steps) != steps or steps < 1:
            raise InvalidArgumentError("steps", steps, "must be an integer >= 1")
        self.steps = int(steps)

    @abstractmethod
    def step(self, inst: LineInstance, robots: NDArray, nxt: NDArray, reach: float) -> NDArray:
        """New robot positions, each within ``reach`` of the old, for targets at ``nxt``."""

    def plan(self, instance: LineInstance, horizon: float) -> Trace:
        times = np.linspace(0.0, horizon, self.steps + 1)
        robots = np.empty((times.size, instance.k))
        robots[0] = _start(instance)
        for s in range(1, times.size):
            reach = instance.max_speed * (times[s] - times[s - 1])
            nxt = instance.target_positions(times[s])
            new = self.step(instance, robots[s - 1], nxt, reach)
            robots[s] = np.clip(new, robots[s - 1] - reach, robots[s - 1] + reach)
        return _trace(self.name, instance, times, robots)


class ChaseTracker(_Online):
    """Greedy re-planner: move every robot toward the instantaneous optimum, at full speed.

    Robots are matched to the optimal placement's cameras (for the targets' next positions) by
    the permutation minimising the largest distance, then the total distance.
    """

    name = "greedy re-planner (chase Q*)"

    def step(self, inst, robots, nxt, reach):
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
    """Greedy one-step look-ahead: the joint move maximising the next step's ``Q``.

    Each robot may move by ``reach * s`` for ``s`` in ``moves`` (default 9 values in [-1, 1]);
    ties are broken by the smallest total move.
    """

    name = "greedy one-step look-ahead"

    def __init__(self, steps: int = 400, moves: int = 9):
        super().__init__(steps)
        self.fractions = np.linspace(-1.0, 1.0, int(moves))

    def step(self, inst, robots, nxt, reach):
        options = robots[:, None] + reach * self.fractions[None, :]  # (k, M)
        grids = np.meshgrid(*options, indexing="ij")
        cand = np.stack([g.reshape(-1) for g in grids], axis=1)  # (M^k, k)
        q = np.asarray(tracking_quality(nxt[None, :], cand, z_min=inst.z_min, phi=inst.phi))
        move = np.abs(cand - robots).sum(axis=1)
        best = np.lexsort((move, -q))[0]
        return cand[best]


class OfflineDPTracker(Tracker):
    """Offline optimum over grid trajectories: maximise ``min_t Q(t)/Q*(t)`` by dynamic programming.

    Knows all target motion. Time is cut into ``steps`` steps of length ``dt``; robot ``j`` lives
    on the grid ``x_j(0) + h Z`` with ``h = beta v dt`` (through its optimal start), within its
    reachable range ``x_j(0) +- beta v horizon`` and the targets' span plus ``z_min / alpha``, and
    moves at most one cell per step (speed ``<= beta v``). The Bellman recursion
    ``V_s(x) = min(ratio_s(x), max over neighbours y of x of V_{s-1}(y))`` (a separable maximum
    filter) gives the best worst ratio at the grid times; the best final state is traced back.
    Memory is about ``(steps + 1) (2 steps + 1)**3`` float32; beyond ``max_states`` it raises
    :class:`mgc.errors.ProblemTooLargeError`.

    The optimum is over grid trajectories and grid times, so it approximates the continuous
    offline optimum; the continuous statement is Theorem 1 itself.
    """

    name = "offline DP (knows all motion)"

    def __init__(self, steps: int = 30, max_states: int = 60_000_000):
        if int(steps) != steps or steps < 1:
            raise InvalidArgumentError("steps", steps, "must be an integer >= 1")
        self.steps = int(steps)
        self.max_states = int(max_states)

    def plan(self, instance: LineInstance, horizon: float) -> Trace:
        from scipy.ndimage import maximum_filter

        inst = instance
        start = _start(inst)
        steps = self.steps
        dt = horizon / steps
        h = inst.max_speed * dt
        times = dt * np.arange(steps + 1)
        lo = -inst.reach_0
        hi = float(inst.target_positions(horizon).max()) + inst.reach_0
        axes = []
        for x0 in start:
            a = x0 + h * np.arange(-steps, steps + 1)
            axes.append(a[(a >= min(lo, x0)) & (a <= max(hi, x0))])
        shape = tuple(a.size for a in axes)
        states = int(np.prod(shape))
        if states * (steps + 1) > self.max_states:
            raise ProblemTooLargeError(
                f"offline DP needs {states * (steps + 1)} states (steps={steps}), "
                f"more than max_states={self.max_states}"
            )
        origin = tuple(int(np.argmin(np.abs(a - x0))) for a, x0 in zip(axes, start))

        def ratio(s: int) -> NDArray:
            p = inst.target_positions(times[s])
            radius = None
            for pi in p:
                d = None
                for j, a in enumerate(axes):
                    view = [1] * len(axes)
                    view[j] = a.size
                    dj = np.abs(a - pi).reshape(view)
                    d = dj if d is None else np.minimum(d, dj)
                radius = d if radius is None else np.maximum(radius, d)
            qs = q_star(p, inst.k, z_min=inst.z_min, phi=inst.phi)
            quality = np.asarray(radius_quality(radius, z_min=inst.z_min, phi=inst.phi))
            return (quality / qs).astype(np.float32)

        values = np.empty((steps + 1, *shape), dtype=np.float32)
        values[0] = -np.inf  # all trackers start from the optimal placement
        values[0][origin] = ratio(0)[origin]
        for s in range(1, steps + 1):
            reach = maximum_filter(values[s - 1], size=3, mode="constant", cval=-np.inf)
            values[s] = np.minimum(ratio(s), reach)
        path = [np.unravel_index(int(np.argmax(values[steps])), shape)]
        offsets = list(itertools.product((-1, 0, 1), repeat=len(shape)))
        for s in range(steps, 0, -1):
            best, best_v = None, -np.inf
            for off in offsets:
                cand = tuple(int(i + o) for i, o in zip(path[-1], off))
                if all(0 <= c < n for c, n in zip(cand, shape)) and values[s - 1][cand] > best_v:
                    best, best_v = cand, values[s - 1][cand]
            path.append(best)
        path.reverse()
        robots = np.array([[axes[j][i[j]] for j in range(len(shape))] for i in path])
        return _trace(self.name, inst, times, robots)


def default_trackers(*, steps: int = 400, dp_steps: int = 30) -> list[Tracker]:
    """The three trackers: chase, one-step look-ahead, offline DP."""
    return [ChaseTracker(steps), MyopicTracker(steps), OfflineDPTracker(dp_steps)]


def simulate(
    instance: LineInstance, tracker: Tracker, *, horizon: float | None = None
) -> Trace:
    """Run ``tracker`` on ``instance`` over ``[0, horizon]`` (default ``1.25 tau``)."""
    if horizon is None:
        horizon = 1.25 * instance.tau
    if not (math.isfinite(horizon) and horizon > 0):
        raise InvalidArgumentError("horizon", horizon, "must be a finite number > 0")
    return tracker.plan(instance, float(horizon))


def plot_traces(traces: Sequence[Trace], path: str, instance: LineInstance) -> None:
    """Save a PNG: ``Q(t)`` and ``Q*(t)`` (top), ``Q(t)/Q*(t)`` against ``alpha`` (bottom)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=(8.0, 6.5))
    FigureCanvasAgg(fig)
    top, bottom = fig.subplots(2, 1, sharex=True)
    horizon = max(float(t.times[-1]) for t in traces) if traces else 1.25 * instance.tau
    tt = np.linspace(0.0, horizon, 600)
    qs = [q_star(p, instance.k, z_min=instance.z_min, phi=instance.phi)
          for p in instance.target_positions(tt)]
    top.plot(tt, qs, color="black", lw=2.0, label="Q*(t) (instantaneous optimum)")
    for tr in traces:
        top.plot(tr.times, tr.quality, lw=1.3, label=f"Q(t): {tr.tracker}")
        bottom.plot(tr.times, tr.ratio, lw=1.3,
                    label=f"{tr.tracker}: min {tr.min_ratio:.3f}")
    bottom.axhline(instance.alpha, color="red", ls="--", lw=1.0,
                   label=f"alpha = {instance.alpha:g}")
    for ax in (top, bottom):
        ax.axvline(instance.tau, color="grey", ls=":", lw=1.0)
        ax.axvline(instance.t_sep, color="grey", ls="-.", lw=0.8)
    top.set_ylabel("bottleneck quality")
    bottom.set_ylabel("Q(t) / Q*(t)")
    bottom.set_xlabel("time  (dotted: tau, dash-dot: t_sep)")
    top.set_title(f"Theorem 1 instance: alpha={instance.alpha:g}, beta={instance.beta:g}, "
                  f"d12={instance.d12:.3g}, d23={instance.d23:.3g}")
    top.legend(fontsize=7, loc="upper right")
    bottom.legend(fontsize=7, loc="upper right")
    bottom.set_ylim(0.0, 1.05)
    fig.tight_layout()
    fig.savefig(path, format="png", dpi=100)
