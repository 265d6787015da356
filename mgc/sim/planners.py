"""Planning one round: what the team knows -> one candidate per robot.

At the start of every round the loop hands the planner a :class:`Round`: the robots' state
and candidate trajectories, the tracks, the belief over lost targets, the communication
network, the world, the sensor, the objective and the planner's random stream. Its
:attr:`Round.instance` is the round's weighted MGC instance (Section V of Tokekar, Isler and
Franchi, IROS 2014; built by the :class:`~mgc.sim.objectives.Objective` from the tracks'
predictions and the belief's points).

A :class:`Planner` returns a :class:`Plan` from :meth:`Planner.plan_round`. A planner of one
round implements :meth:`Planner.plan` (the round's instance in, a choice out); a planner
that looks further ahead, or plans robot by robot over the network, overrides
:meth:`~Planner.plan_round` and reads what it needs from the :class:`Round` (the primitives,
robot motion and world to roll candidates forward, the network to know who hears whom).

:class:`SolverPlanner`
    any method of :func:`mgc.solve` (``"greedy"`` is the paper's Algorithm 1, objective >=
    OPT/2; ``"ilp"`` the proven optimum); the plan keeps the result's objective, bound and
    status.
:class:`DecentralisedPlanner`
    a method of :mod:`mgc.solvers.decentralised` (``info-greedy``, ``parallel-greedy``,
    ``random-partition``, ``distributed-greedy``, ``cbba``, ``independent``) over the round's
    network, ``rounds`` message rounds allowed. With per-robot tracks
    (:class:`~mgc.sim.estimators.PerRobot`) each robot values its own candidates on its own
    tracks' predictions (the round's instance of its rows alone, built by the objective) and
    hears the others' choices as the targets and qualities they claim; otherwise every robot
    plans on the team's instance. The plan's objective is the assignment's value on the
    team's instance (computed after the planning clock stops); ``stats`` has the messages,
    rounds, the guarantee for the network and the planning seconds per robot (views built and
    best responses).
:class:`RandomPlanner`, :class:`StayPlanner`
    baselines: a uniformly random candidate per robot, or every robot stays.

A centralised method with ``horizon`` > 1 (``mgc simulate --horizon 2``) is a
:class:`~mgc.sim.lookahead.LookaheadPlanner`: it plans that many rounds ahead over every
robot's candidate sequences and flies the first round.
"""

from __future__ import annotations

import atexit
import inspect
import time
from abc import ABC, abstractmethod
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from typing import Any

import numpy as np

import mgc.solvers
from mgc._moved import moved
from mgc.errors import InvalidArgumentError
from mgc.instance import Instance
from mgc.motion.primitives import Primitives
from mgc.network import Network as Graph
from mgc.objective import evaluate
from mgc.result import Status
from mgc.sim import registry
from mgc.sim.beliefs import Belief
from mgc.sim.communication import Network
from mgc.sim.estimators import Estimator, Tracks
from mgc.sim.objectives import Objective
from mgc.sim.robots import Candidates, RobotMotion, RobotState
from mgc.sim.sensors import Sensor
from mgc.sim.world import World
from mgc.solvers import decentralised
from mgc.studies.executors import local_executor
from mgc.validation import check_int, check_time_limit

__all__ = ["Plan", "Round", "Planner", "SolverPlanner", "DecentralisedPlanner", "RandomPlanner",
           "StayPlanner", "planner_names", "make_planner", "robot_view_instance",
           "robot_view_instances"]


def _baselines() -> dict:
    """the mgc.sim.registry components of role 'planner' (their names)"""
    return {RandomPlanner.name: RandomPlanner, StayPlanner.name: StayPlanner}


#: Names that moved: the round's instance to :mod:`mgc.sim.objectives`, the baselines by
#: name to the registry.
__getattr__ = moved(__name__, {"round_instance": "mgc.sim.objectives:round_instance",
                               "BASELINES": _baselines})


@dataclass(frozen=True)
class Plan:
    """A planner's choice: ``assignment`` ``(k,)`` (trajectory index within each robot's
    candidates), its planned ``objective`` and the planner's ``bound`` on the optimum (None
    when it has none), ``status`` (a :class:`mgc.Status` value: a baseline's choice is
    ``"approximate"``, an assignment without a claim),
    ``seconds`` spent planning, the planner's ``message``, and ``stats``: what else the
    planner counts (messages sent, rounds of communication, ...), recorded with the round
    when there is any (JSON values)."""

    assignment: np.ndarray
    objective: float
    bound: float | None
    status: str
    seconds: float
    message: str = ""
    stats: Mapping[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.status not in _STATUSES:
            raise InvalidArgumentError("status", self.status,
                                       f"a plan's status is one of {', '.join(_STATUSES)}")


_STATUSES = tuple(s.value for s in Status)


@dataclass(frozen=True, eq=False)
class Round:
    """What the team knows when it plans round ``index``, which starts at ``start`` s.

    ``times`` ``(S,)``: the round's sensing instants (s); ``dt`` the sensing step;
    ``robots`` the robots' state at the start; ``candidates`` their feasible candidate
    trajectories (from ``primitives`` under ``robot_motion`` in ``world`` within
    ``z_limits``); ``tracks`` the estimator's tracks at the start (the ``estimator`` itself
    for a planner that asks it more, e.g. what each robot knows); ``belief`` what is known of
    the other targets; ``network`` who hears whom; ``sensor`` and ``objective`` what makes
    the round's instance; ``rng`` the planner's random stream.
    """

    index: int
    start: float
    times: np.ndarray
    dt: float
    robots: RobotState
    candidates: Candidates
    tracks: Tracks
    estimator: Estimator
    belief: Belief
    network: Network
    world: World
    sensor: Sensor
    objective: Objective
    primitives: Primitives
    robot_motion: RobotMotion
    z_limits: tuple[float, float]
    rng: np.random.Generator

    @cached_property
    def targets(self) -> tuple[np.ndarray, np.ndarray | None]:
        """The positions ``(S, h + b, 2)`` to plan for at :attr:`times` -- the tracks'
        predictions, then the belief's points -- and their weights (None: the tracks alone,
        all 1)."""
        predicted = self.tracks.predict(self.times, self.world)
        points, weights = self.belief.points(self.tracks, self.times)
        if points.shape[1] == 0:
            return predicted, None
        return (np.concatenate([predicted, points], axis=1),
                np.concatenate([np.ones(self.tracks.n), np.asarray(weights, dtype=float)]))

    @cached_property
    def instance(self) -> Instance:
        """The round's MGC instance (the objective's, of :attr:`targets`)."""
        positions, weights = self.targets
        return self.objective.instance(self.robots.positions, self.candidates, positions,
                                       self.sensor, weights)


class Planner(ABC):
    """Chooses one candidate per robot for a round (see the module docstring)."""

    name: str = ""

    @abstractmethod
    def plan(self, instance: Instance, cands: Candidates, rng: np.random.Generator) -> Plan:
        """The plan for the round's ``instance`` (built from ``cands``)."""

    def plan_round(self, now: Round) -> Plan:
        """The plan for the round ``now`` (what the loop calls): :meth:`plan` of its
        instance."""
        return self.plan(now.instance, now.candidates, now.rng)

    def prepare(self) -> None:
        """Load and warm whatever the planner needs (imports, compilation), so a trial's
        timings measure planning only. Called once before a trial's clock starts."""

    def describe(self) -> dict:
        return {"planner": self.name}


#: Robots of the instance :meth:`SolverPlanner.prepare` warms methods on (greedy's size rule
#: picks its compiled kernel from 34 robots on).
WARM_ROBOTS = 64


class SolverPlanner(Planner):
    """``mgc.solve(instance, method=method, time_limit=time_limit, rng=rng, **options)``."""

    def __init__(self, method: str = "greedy", *, time_limit: float | None = None,
                 options: dict[str, Any] | None = None) -> None:
        # The solvers load with their planner: importing mgc.solvers costs 0.3-0.6 s
        # (python -X importtime), which `from mgc.sim import Simulation` need not pay.

        if method not in mgc.solvers.methods():
            raise InvalidArgumentError("planner", method,
                                       f"unknown planner; known: {', '.join(planner_names())}")
        self.name = method
        self.time_limit = check_time_limit(time_limit)
        self.options = dict(options or {})
        self._solve = mgc.solvers.solve
        self._info = mgc.solvers.method_info

    def prepare(self) -> None:
        """Solve a tiny instance (imports, first calls), then run the method's own
        ``prepare`` (:class:`mgc.solvers.registry.Method`) on an instance of
        :data:`WARM_ROBOTS` robots, wide enough that a method choosing its engine by size
        (greedy's compiled kernel, which ilp, best, local search and lp-round run too) loads
        the one it uses on large rounds: compilation is never inside a trial's timings."""
        tiny = Instance.from_covers([[{0: 1.0}, {1: 1.0}], [{0: 1.0}]], n_targets=2)
        self._solve(tiny, method=self.name, rng=0, **self.options)
        record = self._info(self.name)
        if record.prepare is not None:
            wide = Instance.from_covers([[{j: 1.0}, {}] for j in range(WARM_ROBOTS)],
                                        n_targets=WARM_ROBOTS)
            record.prepare(wide, record.check_options(self.options))

    def plan(self, instance, cands, rng):
        res = self._solve(instance, method=self.name, time_limit=self.time_limit, rng=rng,
                          **self.options)
        if res.assignment is None:  # a relaxation or a limit before any assignment
            raise InvalidArgumentError("planner", self.name,
                                       f"gave no assignment (status {res.status}); use a "
                                       "method that returns one")
        return Plan(np.asarray(res.assignment), float(res.objective), res.bound,
                    str(res.status), float(res.seconds), res.message)

    def describe(self) -> dict:
        return {"planner": self.name, "time_limit": self.time_limit, "options": self.options}


class DecentralisedPlanner(Planner):
    """A decentralised method over the round's network (module docstring)."""

    def __init__(self, method: str = "distributed-greedy", *, rounds: int | None = None,
                 workers: int = 0) -> None:
        # The solvers load with their planner (see SolverPlanner).

        if method not in decentralised.METHOD_NAMES:
            raise InvalidArgumentError("planner", method, "not a decentralised method; known: "
                                       + ", ".join(decentralised.METHOD_NAMES))
        self.name = method
        self.rounds = None if rounds is None else check_int("comm_rounds", rounds, minimum=0)
        self.workers = check_int("planner_workers", workers, minimum=0)
        self._d = decentralised

    def prepare(self) -> None:
        tiny = Instance.from_covers([[{0: 1.0}, {1: 1.0}], [{0: 1.0}]], n_targets=2)
        self._d.decide(self.name, [self._d.RobotView(tiny, j) for j in range(2)], None)
        if self.workers:  # start the processes now, not in the first round's clock
            list(_pool(self.workers).map(abs, range(self.workers)))

    def _network(self, network: Network):

        k = network.k
        if network.complete:
            return Graph.complete(k, rounds=self.rounds)
        return Graph.from_edges(k, network.pairs().tolist(), rounds=self.rounds)

    def _decide(self, views, graph, rng) -> tuple[np.ndarray, Any, float]:
        t0 = time.perf_counter()
        d = self._d.decide(self.name, views, graph, **({"rng": rng} if self.name ==
                                                       "random-partition" else {}))
        return np.asarray(d.assignment, dtype=np.int64), d, time.perf_counter() - t0

    def plan(self, instance, cands, rng):
        views = [self._d.RobotView(instance, j) for j in range(instance.n_robots)]
        a, d, seconds = self._decide(views, None, rng)
        return self._plan(instance, a, d, seconds, False)

    def plan_round(self, now: Round) -> Plan:
        per_robot = hasattr(now.estimator, "robot_tracks")
        t0 = time.perf_counter()
        graph = self._network(now.network)
        if per_robot:
            views = []
            for inst, secs in robot_view_instances(now, self.workers):
                view = self._d.RobotView(inst)
                view.seconds = secs
                views.append(view)
        else:
            views = [self._d.RobotView(now.instance, j) for j in range(now.robots.k)]
        a, d, _ = self._decide(views, graph, now.rng)
        seconds = time.perf_counter() - t0
        agree = not per_robot or all(_same_rows(v.inst, now.instance, r, now.tracks.ids)
                                     for r, v in enumerate(views))
        return self._plan(now.instance, a, d, seconds, per_robot, agree)

    def _plan(self, instance, a, d, seconds, per_robot, agree=True) -> Plan:
        s = d.stats
        # The guarantee is for one instance all robots value alike: the team's, when every
        # robot's view is its rows of it (per-robot tracks that agree); else none is proven.
        stats = {"messages": s["messages"], "rounds": s["rounds"], "alpha": s["alpha"],
                 "guarantee": s["guarantee"] if agree else None,
                 "realised_guarantee": s["realised_guarantee"] if agree else None,
                 "views_agree": agree,
                 "robot_seconds_mean": s["robot_seconds_mean"],
                 "robot_seconds_max": s["robot_seconds_max"], "per_robot_tracks": per_robot,
                 "edges": s["network"]["edges"]}
        return Plan(a, float(evaluate(instance, a)), None, "approximate", seconds,
                    f"{self.name}: {s['messages']} messages, {s['rounds']} rounds", stats)

    def describe(self) -> dict:
        return {"planner": self.name, "comm_rounds": self.rounds, "workers": self.workers}


def _same_rows(view: Instance, team: Instance, robot: int, ids: np.ndarray) -> bool:
    """Is ``view`` (one robot, columns by target id) exactly robot ``robot``'s rows of
    ``team`` (column c: target ``ids[c]``; belief points, beyond the tracks, are no target)?"""
    lo, hi = int(team.offsets[robot]), int(team.offsets[robot + 1])
    if view.n_candidates != hi - lo:
        return False
    s, e = int(team.indptr[lo]), int(team.indptr[hi])
    cols = team.indices[s:e]
    if cols.size and cols.max() >= ids.size:
        return False
    return (np.array_equal(view.indptr, team.indptr[lo:hi + 1] - s)
            and np.array_equal(view.indices, ids[cols])
            and np.array_equal(view.data, team.data[s:e]))


def robot_view_instance(now: Round, robot: int) -> Instance:
    """Robot ``robot``'s instance of round ``now``: its candidates, valued by the objective on
    its own tracks' predictions (:meth:`~mgc.sim.estimators.PerRobot.robot_tracks`), one
    column per target of the world (by target id; the columns it does not track are empty)."""
    return _robot_instance(now.objective, now.sensor, now.world, now.times, now.estimator.n,
                           "columns" in inspect.signature(now.objective.instance).parameters,
                           _robot_inputs(now, robot, now.estimator.robot_tracks(robot, now.start)))


def robot_view_instances(now: Round, workers: int = 0) -> list[tuple[Instance, float]]:
    """:func:`robot_view_instance` of every robot, with the seconds each took to build; on
    ``workers`` local processes (the unit of parallel work: one robot; 0: in this process)."""
    k = now.robots.k
    inputs = [_robot_inputs(now, r, t) for r, t in
              enumerate(now.estimator.every_robot_tracks(k, now.start))]
    head = (now.objective, now.sensor, now.world, now.times, now.estimator.n,
            "columns" in inspect.signature(now.objective.instance).parameters)
    if workers <= 0 or k < 2:
        return _build_robot_instances(head, inputs)
    pool = _pool(workers)
    size = -(-k // workers)
    chunks = [inputs[a:a + size] for a in range(0, k, size)]
    out: list[tuple[Instance, float]] = []
    for part in pool.map(_build_robot_instances, [head] * len(chunks), chunks):
        out.extend(part)
    return out


def _robot_inputs(now: Round, robot: int, tracks: Tracks) -> tuple:
    cands = now.candidates
    lo, hi = int(cands.offsets[robot]), int(cands.offsets[robot + 1])
    own = Candidates(cands.paths[lo:hi], cands.velocities[lo:hi], np.array([0, hi - lo]),
                     tuple(cands.names[lo:hi]), cands.stay[robot:robot + 1])
    return now.robots.positions[robot:robot + 1], own, tracks


def _robot_instance(objective: Objective, sensor: Sensor, world: World, times: np.ndarray,
                    n: int, by_id: bool, inputs: tuple) -> Instance:
    start, own, tracks = inputs
    predicted = tracks.predict(times, world)
    if by_id:  # the objective puts the columns by target id itself
        return objective.instance(start, own, predicted, sensor, columns=tracks.ids, n_columns=n)
    inst = objective.instance(start, own, predicted, sensor)  # an objective of its own
    return Instance.from_csr(inst.indptr, tracks.ids[inst.indices], inst.data, inst.offsets, n)


def _build_robot_instances(head: tuple, inputs: list[tuple]) -> list[tuple[Instance, float]]:
    """Robots' instances and their build seconds (the worker's task)."""
    out = []
    for item in inputs:
        t0 = time.perf_counter()
        inst = _robot_instance(*head, item)
        out.append((inst, time.perf_counter() - t0))
    return out


_POOLS: dict[int, Any] = {}


def _pool(workers: int):
    """A local process pool of ``workers`` processes, made once per process and reused."""
    if workers not in _POOLS:
        # Deferred: the study executors (and the pool) are needed only with workers.

        _POOLS[workers] = local_executor(workers)
        atexit.register(_POOLS[workers].shutdown, wait=False, cancel_futures=True)
    return _POOLS[workers]


class _Baseline(Planner):
    def _choose(self, cands: Candidates, rng: np.random.Generator) -> np.ndarray:
        raise NotImplementedError

    def plan(self, instance, cands, rng):
        t0 = time.perf_counter()
        a = self._choose(cands, rng)
        value = evaluate(instance, a)
        return Plan(a, float(value), None, Status.APPROXIMATE.value, time.perf_counter() - t0)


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


def planner_names() -> list[str]:
    """Every planner name: the :func:`mgc.methods` that return an assignment, then the
    planner components (:func:`mgc.sim.registry.names`)."""
    return registry.names("planner")


def make_planner(name: str, *, time_limit: float | None = None,
                 comm_rounds: int | None = None, horizon: int = 1) -> Planner:
    """The planner called ``name`` (see :func:`planner_names`); ``horizon`` > 1 plans that
    many rounds ahead (:mod:`mgc.sim.lookahead`)."""
    return registry.component("planner", name).build({"planner": name, "time_limit": time_limit,
                                                      "comm_rounds": comm_rounds,
                                                      "planner_workers": 0, "horizon": horizon,
                                                      "beam": None, "discount": 1.0})
