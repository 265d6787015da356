"""The simulation loop of Section VI, wiring the parts of :mod:`mgc.sim` together.

Robots and targets start in the central start square. Time advances in sensing steps of
``1 / sensing_rate`` s (10 Hz); every ``round_seconds`` (2 s) a round is planned:

1. each robot's candidate trajectories for the round (:func:`mgc.sim.robots.candidates`:
   the primitives under the robot motion, inside the world and the altitudes, and able to
   brake to rest inside them after the round);
2. the planner's choice (:meth:`~mgc.sim.planners.Planner.plan_round`) from what the team
   knows (:class:`~mgc.sim.planners.Round`): the estimator's tracks predicted along the
   round and the belief's points, made into the round's MGC instance by the objective;
3. the round's sensing steps: targets move (:class:`~mgc.sim.targets.TargetMotion`), robots
   fly their chosen trajectories, every target inside some footprint is measured
   (:meth:`~mgc.sim.sensors.Sensor.observe`), the estimator and the belief are updated
   with what the team sensed and who heard whom
   (:class:`~mgc.sim.communication.Communication`), and the metrics recorded
   (:class:`~mgc.sim.metrics.Metrics`).

Each part is an object of its role (:mod:`mgc.sim.registry`); :class:`Simulation` takes
them as objects or builds them from a :class:`~mgc.sim.config.SimulationConfig`.

Randomness: five independent streams derive from the seed (:func:`streams`) -- targets,
robots (start positions), planner (the random baseline, randomised methods), sensor
(measurement noise) and communication (dropped messages). The target stream is consumed only by the targets, so a trial's target
paths are the same for every planner and every team size with the same seed and target
parameters (common random numbers); robot j's start position is the j-th draw of the robot
stream, the same for every team size that has a robot j. Nothing reads the clock except the
timing fields (``wall_seconds``, ``planner_seconds``).

>>> res = simulate(SimulationConfig(robots=2, targets=5, rounds=2, seed=1))
>>> doc = res.to_dict()
>>> doc["format"], doc["version"], len(doc["rounds"]), doc["config"]["footprint_radius"] > 2
('mgc-simulation', 1, 2, True)
"""

from __future__ import annotations

import contextlib
import os
import time
from collections.abc import Collection, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mgc.errors import InvalidArgumentError
from mgc.motion.primitives import Primitives
from mgc.objective import evaluate
from mgc.sim import cost
from mgc.sim._pairs import prepare as prepare_index
from mgc.sim._pairs import uses_index
from mgc.sim.beliefs import Belief
from mgc.sim.communication import Communication
from mgc.sim.config import Components, SimulationConfig, check_footprint
from mgc.sim.estimators import Estimator
from mgc.sim.metrics import LinkTrace, Metrics, Trace
from mgc.sim.objectives import Objective
from mgc.sim.planners import Planner, Round
from mgc.sim.robots import Candidates, RobotMotion, RobotState, candidates
from mgc.sim.sensors import Measurements, Sensor
from mgc.sim.targets import TargetMotion
from mgc.sim.world import World
from mgc.validation import check_int

__all__ = ["simulate", "Simulation", "SimulationResult", "RoundView", "streams", "STREAMS",
           "SIMULATION_FORMAT", "SIMULATION_VERSION", "TIMING_FIELDS"]

SIMULATION_FORMAT = "mgc-simulation"
SIMULATION_VERSION = 1

#: The random streams of a trial and their ids (``numpy.random.default_rng([seed, id])``).
STREAMS = {"targets": 1, "robots": 2, "planner": 3, "sensor": 4, "communication": 5}

#: Fields of the document that measure time, not the simulated world.
TIMING_FIELDS = ("wall_seconds", "planner_seconds")


def streams(seed: int) -> dict[str, np.random.Generator]:
    """The trial's independent random streams (see the module docstring)."""
    return {name: np.random.default_rng([seed, sid]) for name, sid in STREAMS.items()}


@dataclass(frozen=True, eq=False)
class RoundView:
    """One recorded round (``Simulation.run(record_rounds=...)``): its ``index`` and
    ``start`` (s), every robot's ``candidates`` and the ``chosen`` rows ``(k,)`` of their
    ``paths`` (what the robots flew)."""

    index: int
    start: float
    candidates: Candidates
    chosen: np.ndarray


@dataclass
class SimulationResult:
    """What a trial produced: the config, per-round records, per-step arrays, the summary and,
    when recorded (``record_paths``), per sensing step: the robots' ``(steps, k, 3)`` and
    targets' ``(steps, n, 2)`` positions, the footprints' ``radii`` ``(steps, k)`` and
    polygons ``footprints`` ``(steps, k, V, 2)`` (None for a disc), which targets were
    ``in_view`` and which had their track ``tracks_held`` ``(steps, n)``; and the ``views``
    of the rounds asked for (``record_rounds``)."""

    config: SimulationConfig
    description: dict[str, Any]
    rounds: list[dict[str, Any]]
    summary: dict[str, Any]
    t: np.ndarray
    tracked: np.ndarray
    held: np.ndarray
    quality: np.ndarray
    robot_paths: np.ndarray | None = None
    target_paths: np.ndarray | None = None
    radii: np.ndarray | None = field(default=None, repr=False)
    footprints: np.ndarray | None = field(default=None, repr=False)
    in_view: np.ndarray | None = field(default=None, repr=False)
    tracks_held: np.ndarray | None = field(default=None, repr=False)
    views: dict[int, RoundView] = field(default_factory=dict, repr=False)

    def to_dict(self) -> dict[str, Any]:
        """The ``mgc-simulation`` version 1 document."""
        return {"format": SIMULATION_FORMAT, "version": SIMULATION_VERSION,
                "config": self.description, "rounds": self.rounds, "summary": self.summary}


class Simulation:
    """One trial, composed of parts (see :mod:`mgc.sim`).

    ``config`` (default :class:`SimulationConfig` ()) gives the trial's numbers -- robots,
    targets, rounds, timing, altitudes, seed -- and every part not given; a part given as an
    object replaces the config's: ``world``, ``targets`` (the
    :class:`~mgc.sim.targets.TargetMotion`; the number of targets is the config's),
    ``primitives``, ``robot_motion``, ``sensor``, ``estimator``, ``belief``,
    ``communication``, ``objective``, ``planner``, ``metrics``, each an instance of its
    role's base (:mod:`mgc.sim.registry`). Everything is checked here, before any work
    (a world smaller than the footprint of the sensor given, a part of the wrong kind); the
    planner is warmed here, so ``wall_seconds`` and ``planner_seconds`` exclude imports and
    compilation. A trial that could not fit in memory is refused here too
    (:func:`mgc.sim.cost.check`; :meth:`run` checks again with the recorded paths), and
    ``mgc simulate`` also refuses one that would run for hours unless forced.

    >>> from mgc.sim import CameraSensor
    >>> sim = Simulation(SimulationConfig(robots=2, targets=5, rounds=2), sensor=CameraSensor())
    >>> sim.parts.sensor.name, sim.run().description["components"]["sensor"]["model"]
    ('camera', 'camera')
    """

    def __init__(self, config: SimulationConfig | None = None, *, world: World | None = None,
                 targets: TargetMotion | None = None, primitives: Primitives | None = None,
                 robot_motion: RobotMotion | None = None, sensor: Sensor | None = None,
                 estimator: Estimator | None = None, belief: Belief | None = None,
                 communication: Communication | None = None,
                 objective: Objective | None = None, planner: Planner | None = None,
                 metrics: Metrics | None = None) -> None:
        if config is not None and not isinstance(config, SimulationConfig):
            raise InvalidArgumentError("config", config, "must be a SimulationConfig "
                                       "(Simulation.from_config takes a table of parameters)")
        given = {name: part for name, part in (
            ("world", world), ("targets", targets), ("primitives", primitives),
            ("robot_motion", robot_motion), ("sensor", sensor), ("estimator", estimator),
            ("belief", belief), ("communication", communication), ("objective", objective),
            ("planner", planner), ("metrics", metrics)) if part is not None}
        self.config = (config or SimulationConfig()).check()
        self.parts = self.config.components(**given)
        cost.check(self.config, self.parts, force=True)  # memory, before any work
        if given.keys() & {"world", "sensor", "primitives"}:
            cfg, p = self.config, self.parts
            highest = cfg.z_max if p.primitives.commands[:, 2].max() > 0 else cfg.altitude
            check_footprint(min(p.world.width, p.world.height), highest, p.sensor)
        self.description = self.config.describe(self.parts, given=given)
        # Imports and first-call compilation (the planner's, the spatial index's): not in
        # the timings, at any size.
        self.parts.planner.prepare()
        if uses_index(self.config.robots, self.config.targets):
            prepare_index()

    @classmethod
    def from_config(cls, config: SimulationConfig | Mapping[str, Any]) -> "Simulation":
        """The trial of ``config`` (a :class:`SimulationConfig` or a table of parameters),
        every part built from it."""
        if not isinstance(config, SimulationConfig):
            config = SimulationConfig.from_dict(config)
        return cls(config)

    def run(self, *, trace: str | os.PathLike[str] | None = None,
            record_paths: bool = False, record_rounds: Collection[int] = (),
            links: str | os.PathLike[str] | None = None) -> SimulationResult:
        """Run the trial; write the trace CSV to ``trace`` and the communication CSV
        (:class:`~mgc.sim.metrics.LinkTrace`) to ``links`` if given; keep every position,
        footprint and target state when ``record_paths`` (for figures and animations), and
        the candidates of the rounds ``record_rounds`` (:class:`RoundView`)."""
        wanted = frozenset(check_int(f"record_rounds[{i}]", r, minimum=0,
                                     maximum=self.config.rounds - 1)
                           for i, r in enumerate(record_rounds))
        if record_paths:
            cost.check(self.config, self.parts, record_paths=True, force=True)
        with contextlib.ExitStack() as files:
            tr = None if trace is None else files.enter_context(Trace(trace))
            lk = None if links is None else files.enter_context(LinkTrace(links))
            return self._run(tr, record_paths, wanted, lk)

    def _run(self, trace: Trace | None, record_paths: bool, wanted: frozenset[int],
             links: LinkTrace | None = None) -> SimulationResult:
        t_wall = time.perf_counter()
        cfg, p = self.config, self.parts
        rng = streams(cfg.seed)
        S, R, rate, dt = cfg.steps_per_round, cfg.rounds, cfg.sensing_rate, cfg.dt
        # Targets and robots start in the start square; the robots at rest.
        tg = p.targets.start(p.world.start_positions(cfg.targets, rng["targets"]), rng["targets"])
        robots = RobotState.at_rest(p.world.start_positions(cfg.robots, rng["robots"]),
                                    cfg.altitude)
        p.communication.start(rng["communication"])
        p.estimator.reset(cfg.targets)
        p.belief.reset(cfg.targets, p.world)
        p.metrics.start(p.sensor, rounds=R, steps=S, robots=cfg.robots)
        log = _Log(trace, record_paths, R * S + 1, cfg.robots, cfg.targets, p)

        def sense(index: int, positions: np.ndarray, targets: np.ndarray) -> None:
            """Every target in some footprint is measured; the estimates and metrics follow."""
            network = p.communication.network(positions)
            seen = p.sensor.observe(index / rate, positions, targets, rng["sensor"])
            if links is not None:
                links.write_network(seen.t, network)
            reacquired = int(p.estimator.lost(seen.ids, seen.t).sum())
            p.estimator.observe(seen, network)
            p.belief.observe(seen, network)
            held = p.estimator.held(seen.t)
            p.metrics.step(index, seen, targets, int(held.sum()), reacquired=reacquired)
            log.write(index, seen, targets, held)

        views: dict[int, RoundView] = {}
        sense(0, robots.positions, tg.positions)
        truth = np.zeros((S, cfg.targets, 2))
        for r in range(R):
            # Plan: each robot's candidates, what the team knows of the targets, a choice.
            start = r * S / rate
            cands = candidates(robots, p.primitives, p.robot_motion, p.world, dt, S,
                               cfg.z_limits)
            now = self._round(r, robots, cands, rng["planner"])
            plan = p.planner.plan_round(now)
            rows = cands.offsets[:-1] + plan.assignment
            flown = cands.paths[rows]  # (k, S, 3)
            if r in wanted:
                views[r] = RoundView(r, start, cands, rows)
            # Fly: the targets move, the robots follow their choice, the team senses.
            for s in range(S):
                tg = p.targets.step(tg, p.world, dt, rng["targets"])
                truth[s] = tg.positions
                sense(r * S + s + 1, flown[:, s], tg.positions)
            realised = _realised(robots, cands, rows, truth, p.sensor, p.objective)
            p.metrics.round(r, start, plan, realised, candidates=int(cands.offsets[-1]),
                            planned_targets=now.tracks.n)
            robots = RobotState(flown[:, -1].copy(), cands.velocities[rows])
        summary = p.metrics.summary(wall_seconds=time.perf_counter() - t_wall)
        m = p.metrics
        return SimulationResult(cfg, self.description, m.rounds, summary, m.t, m.tracked,
                                m.held, m.quality, log.robots, log.targets, log.radii(),
                                log.footprints, log.in_view, log.held, views)

    def _round(self, r: int, robots: RobotState, cands: Candidates,
               rng: np.random.Generator) -> Round:
        """What the team knows at the start of round ``r``."""
        cfg, p = self.config, self.parts
        S = cfg.steps_per_round
        start = r * S / cfg.sensing_rate
        return Round(index=r, start=start, times=(r * S + np.arange(1, S + 1)) / cfg.sensing_rate,
                     dt=cfg.dt, robots=robots, candidates=cands, tracks=p.estimator.tracks(start),
                     estimator=p.estimator, belief=p.belief, network=p.communication.network(robots.positions),
                     world=p.world, sensor=p.sensor, objective=p.objective,
                     primitives=p.primitives, robot_motion=p.robot_motion,
                     z_limits=cfg.z_limits, rng=rng)


class _Log:
    """The trace file and the recorded paths of a trial (either may be off)."""

    def __init__(self, trace: Trace | None, record: bool, steps: int, k: int, n: int,
                 parts: Components) -> None:
        self.trace, self.parts = trace, parts
        self.robots = np.zeros((steps, k, 3)) if record else None
        self.targets = np.zeros((steps, n, 2)) if record else None
        self.in_view = np.zeros((steps, n), dtype=bool) if record else None
        self.held = np.zeros((steps, n), dtype=bool) if record else None
        self.footprints: np.ndarray | None = None
        self.steps = steps

    def write(self, index: int, seen: Measurements, targets: np.ndarray,
              held: np.ndarray) -> None:
        if self.trace is None and self.robots is None:
            return
        sensor = self.parts.sensor
        in_view = self.parts.metrics.in_view(targets.shape[0], seen.pairs[1])
        corners = sensor.footprint(seen.robots)
        if self.trace is not None:
            self.trace.write(seen.t, seen.robots, sensor.radius(seen.robots[:, 2]), targets,
                             in_view, corners)
        if self.robots is not None:
            self.robots[index] = seen.robots
            self.targets[index] = targets
            self.in_view[index] = in_view
            self.held[index] = held
            if corners is not None:
                if self.footprints is None:
                    self.footprints = np.zeros((self.steps,) + corners.shape)
                self.footprints[index] = corners

    def radii(self) -> np.ndarray | None:
        return None if self.robots is None else self.parts.sensor.radius(self.robots[..., 2])


def _realised(robots: RobotState, cands: Candidates, rows: np.ndarray, truth: np.ndarray,
              sensor: Sensor, objective: Objective) -> float:
    """The objective of the flown trajectories on the targets' true positions."""
    k = robots.k
    flown = Candidates(cands.paths[rows], cands.velocities[rows], np.arange(k + 1),
                       tuple(cands.names[r] for r in rows), np.zeros(k, dtype=np.int64))
    inst = objective.instance(robots.positions, flown, truth, sensor)
    return float(evaluate(inst, np.zeros(k, dtype=np.int64)))


def simulate(config: SimulationConfig | None = None, *, trace: str | os.PathLike[str] | None = None,
             record_paths: bool = False, links: str | os.PathLike[str] | None = None,
             **params: Any) -> SimulationResult:
    """Run one trial: ``simulate(SimulationConfig(...))`` or ``simulate(robots=4, seed=2)``.

    See :class:`SimulationConfig` for the parameters and :class:`Simulation` for the loop.
    """
    if config is None:
        config = SimulationConfig.from_dict(params)
    elif params:
        config = config.replace(**params)
    return Simulation(config).run(trace=trace, record_paths=record_paths, links=links)
