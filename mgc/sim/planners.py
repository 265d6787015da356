"""Planning one round: predicted targets along each candidate -> an mgc Instance -> a choice.

:func:`round_instance` builds the weighted MGC instance of Section V for a round: robot j's
candidate x covers the tracked targets predicted to be in view at some sensing instant of
the round, with the quality ``q_i(R_j(x))`` of a :mod:`mgc.sensing.quality` kind (default
``"inverse-min-distance"``, the inverse of the minimum robot-target distance along the
trajectory: the weight of the paper's Fig. 4). Only the robot-target pairs that can meet
are evaluated: a target further from the robot than the candidate's reach plus the
footprint's radius plus its own predicted displacement is skipped (k-d tree pruning).

A :class:`Planner` chooses one candidate per robot from that instance:

:class:`SolverPlanner`
    any method of :func:`mgc.solve` (``"greedy"`` is the paper's Algorithm 1, objective >=
    OPT/2; ``"ilp"`` the proven optimum); the plan keeps the result's objective, bound and
    status.
:class:`RandomPlanner`, :class:`StayPlanner`
    baselines: a uniformly random candidate per robot, or every robot stays.
"""

from __future__ import annotations

import time
from abc import ABC, abstractmethod
from dataclasses import dataclass
from typing import Any

import numpy as np

from mgc.errors import InvalidArgumentError
from mgc.instance import Instance
from mgc.sim._pairs import near_pairs
from mgc.sim.robots import Candidates
from mgc.sim.sensors import Sensor, level_poses
from mgc.validation import check_time_limit

__all__ = ["Plan", "Planner", "SolverPlanner", "RandomPlanner", "StayPlanner", "BASELINES",
           "planner_names", "make_planner", "round_instance"]


def round_instance(start: np.ndarray, cands: Candidates, targets: np.ndarray, sensor: Sensor,
                   quality: str) -> Instance:
    """The MGC instance of one round (see the module docstring).

    ``start`` ``(k, 3)``: the robots' positions at the start of the round; ``cands`` their
    candidates; ``targets`` ``(S, h, 2)``: the target positions at the round's S sensing
    instants (predicted from the tracks when planning, :meth:`Tracks.predict`; the true ones
    to score what was flown). Target ``i`` of the instance is column ``i`` of ``targets``.
    """
    h = targets.shape[1]
    k = cands.k
    off = cands.offsets
    rows_i: list[np.ndarray] = []
    cols_i: list[np.ndarray] = []
    vals_i: list[np.ndarray] = []
    if h:
        start = start[:, :2]
        xy = cands.paths[..., :2]
        reach = np.linalg.norm(xy - np.repeat(start, cands.counts(), axis=0)[:, None], axis=-1)
        robot_reach = np.maximum.reduceat(reach.max(axis=1), off[:-1])
        zmax = np.maximum.reduceat(cands.paths[..., 2].max(axis=1), off[:-1])
        drift = float(np.linalg.norm(targets - targets[:1], axis=-1).max())
        js, ts = near_pairs(start, targets[0], robot_reach + sensor.radius(zmax) + drift)
        bounds = np.searchsorted(js, np.arange(k + 1))
        for j in range(k):
            near = ts[bounds[j]:bounds[j + 1]]
            if near.size == 0:
                continue
            poses = level_poses(cands.paths[off[j]:off[j + 1]])
            q = sensor.qualities(quality, poses, targets[:, near])
            r, c = np.nonzero(q > 0)
            rows_i.append(r + off[j])
            cols_i.append(near[c])
            vals_i.append(q[r, c])
    c_total = int(off[-1])
    rows = np.concatenate(rows_i) if rows_i else np.zeros(0, dtype=np.int64)
    indptr = np.zeros(c_total + 1, dtype=np.int64)
    np.cumsum(np.bincount(rows, minlength=c_total), out=indptr[1:])
    return Instance.from_csr(
        indptr, np.concatenate(cols_i) if cols_i else np.zeros(0, dtype=np.int64),
        np.concatenate(vals_i) if vals_i else np.zeros(0), off, h,
        trajectory_names=cands.names)


@dataclass(frozen=True)
class Plan:
    """A planner's choice: ``assignment`` ``(k,)`` (trajectory index within each robot's
    candidates), its planned ``objective`` and the planner's ``bound`` on the optimum (None
    when it has none), ``status`` (a :class:`mgc.Status` value, or ``"baseline"``),
    ``seconds`` spent planning and the planner's ``message``."""

    assignment: np.ndarray
    objective: float
    bound: float | None
    status: str
    seconds: float
    message: str = ""


class Planner(ABC):
    """Chooses one candidate per robot for a round."""

    name: str = ""

    @abstractmethod
    def plan(self, instance: Instance, cands: Candidates, rng: np.random.Generator) -> Plan:
        """The plan for the round's ``instance`` (built from ``cands``)."""

    def prepare(self) -> None:
        """Load and warm whatever the planner needs (imports, compilation), so a trial's
        timings measure planning only. Called once before a trial's clock starts."""

    def describe(self) -> dict:
        return {"planner": self.name}


class SolverPlanner(Planner):
    """``mgc.solve(instance, method=method, time_limit=time_limit, rng=rng, **options)``."""

    def __init__(self, method: str = "greedy", *, time_limit: float | None = None,
                 options: dict[str, Any] | None = None) -> None:
        from mgc.solvers import methods

        if method not in methods():
            raise InvalidArgumentError("planner", method,
                                       f"unknown planner; known: {', '.join(planner_names())}")
        self.name = method
        self.time_limit = check_time_limit(time_limit)
        self.options = dict(options or {})

    def prepare(self) -> None:
        import mgc

        tiny = Instance.from_covers([[{0: 1.0}, {1: 1.0}], [{0: 1.0}]], n_targets=2)
        mgc.solve(tiny, method=self.name, rng=0, **self.options)

    def plan(self, instance, cands, rng):
        import mgc

        res = mgc.solve(instance, method=self.name, time_limit=self.time_limit, rng=rng,
                        **self.options)
        if res.assignment is None:  # a relaxation or a limit before any assignment
            raise InvalidArgumentError("planner", self.name,
                                       f"gave no assignment (status {res.status}); use a "
                                       "method that returns one")
        return Plan(np.asarray(res.assignment), float(res.objective), res.bound,
                    str(res.status), float(res.seconds), res.message)

    def describe(self) -> dict:
        return {"planner": self.name, "time_limit": self.time_limit, "options": self.options}


class _Baseline(Planner):
    def _choose(self, cands: Candidates, rng: np.random.Generator) -> np.ndarray:
        raise NotImplementedError

    def plan(self, instance, cands, rng):
        from mgc.objective import evaluate

        t0 = time.perf_counter()
        a = self._choose(cands, rng)
        value = evaluate(instance, a)
        return Plan(a, float(value), None, "baseline", time.perf_counter() - t0)


class RandomPlanner(_Baseline):
    """Each robot picks one of its candidates uniformly at random (the planner stream)."""

    name = "random"

    def _choose(self, cands, rng):
        return np.floor(rng.random(cands.k) * cands.counts()).astype(np.int64)


class StayPlanner(_Baseline):
    """Every robot stays where it is."""

    name = "stay"

    def _choose(self, cands, rng):
        return cands.stay.copy()


#: Baseline planners by name (alongside every :func:`mgc.solve` method).
BASELINES = {RandomPlanner.name: RandomPlanner, StayPlanner.name: StayPlanner}


def planner_names() -> list[str]:
    """Every planner name: the :func:`mgc.methods` that return an assignment, then the
    baselines."""
    from mgc.solvers import method_info, methods

    return [m for m in methods() if method_info(m).kind != "relaxation"] + list(BASELINES)


def make_planner(name: str, *, time_limit: float | None = None) -> Planner:
    """The planner called ``name`` (see :func:`planner_names`)."""
    if name in BASELINES:
        return BASELINES[name]()
    if not isinstance(name, str) or name not in planner_names():
        raise InvalidArgumentError("planner", name,
                                   f"unknown planner; known: {', '.join(planner_names())}")
    return SolverPlanner(name, time_limit=time_limit)
