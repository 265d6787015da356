"""The simulation loop of Section VI, wiring the parts of :mod:`mgc.sim` together.

Robots and targets start in the central start square. Time advances in sensing steps of
``1 / sensing_rate`` s (10 Hz); every ``round_seconds`` (2 s) a round is planned:

1. each robot's candidate trajectories for the round (:func:`mgc.sim.robots.candidates`);
2. the estimator's tracks, predicted along the round (:meth:`Tracks.predict`);
3. the round's MGC instance (:func:`mgc.sim.planners.round_instance`) and the planner's choice;
4. the round's sensing steps: targets move (:class:`~mgc.sim.targets.TargetMotion`), robots
   fly their chosen trajectories, every target inside some footprint is measured
   (:class:`~mgc.sim.sensors.Sensor`), the estimator is updated and the metrics recorded
   (:class:`~mgc.sim.metrics.Metrics`).

Randomness: four independent streams derive from the seed (:func:`streams`) -- targets,
robots (start positions), planner (the random baseline, randomised methods) and sensor
(measurement noise). The target stream is consumed only by the targets, so a trial's target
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

import os
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mgc.sim.config import SimulationConfig
from mgc.sim.metrics import Metrics, Trace
from mgc.sim.planners import round_instance
from mgc.sim.robots import Candidates, RobotState, candidates

__all__ = ["simulate", "Simulation", "SimulationResult", "streams", "STREAMS",
           "SIMULATION_FORMAT", "SIMULATION_VERSION", "TIMING_FIELDS"]

SIMULATION_FORMAT = "mgc-simulation"
SIMULATION_VERSION = 1

#: The random streams of a trial and their ids (``numpy.random.default_rng([seed, id])``).
STREAMS = {"targets": 1, "robots": 2, "planner": 3, "sensor": 4}

#: Fields of the document that measure time, not the simulated world.
TIMING_FIELDS = ("wall_seconds", "planner_seconds")


def streams(seed: int) -> dict[str, np.random.Generator]:
    """The trial's independent random streams (see the module docstring)."""
    return {name: np.random.default_rng([seed, sid]) for name, sid in STREAMS.items()}


@dataclass
class SimulationResult:
    """What a trial produced: the config, per-round records, per-step arrays, the summary and,
    when recorded, the robots' ``(steps, k, 3)`` and targets' ``(steps, n, 2)`` positions."""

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

    def to_dict(self) -> dict[str, Any]:
        """The ``mgc-simulation`` version 1 document."""
        return {"format": SIMULATION_FORMAT, "version": SIMULATION_VERSION,
                "config": self.description, "rounds": self.rounds, "summary": self.summary}


class Simulation:
    """One trial of ``config`` (checked, then built into its parts; the planner is warmed
    here, so ``wall_seconds`` and ``planner_seconds`` exclude imports and compilation)."""

    def __init__(self, config: SimulationConfig | None = None) -> None:
        self.config = (config or SimulationConfig()).check()
        self.parts = self.config.components()
        self.parts.planner.prepare()  # imports and first-call compilation: not in the timings

    def run(self, *, trace: str | os.PathLike[str] | None = None,
            record_paths: bool = False) -> SimulationResult:
        """Run the trial; write the trace CSV to ``trace`` if given; keep every position when
        ``record_paths`` (for plots)."""
        if trace is None:
            return self._run(None, record_paths)
        with Trace(trace) as tr:
            return self._run(tr, record_paths)

    def _run(self, trace: Trace | None, record_paths: bool) -> SimulationResult:
        t_wall = time.perf_counter()
        cfg, p = self.config, self.parts
        rng = streams(cfg.seed)
        S, R, rate = cfg.steps_per_round, cfg.rounds, cfg.sensing_rate
        dt = cfg.dt
        world, sensor, est = p.world, p.sensor, p.estimator
        tg = p.targets.start(world.start_positions(cfg.targets, rng["targets"]), rng["targets"])
        start_xy = world.start_positions(cfg.robots, rng["robots"])
        robots = RobotState(np.column_stack([start_xy, np.full(cfg.robots, cfg.altitude)]),
                            np.zeros((cfg.robots, 3)))
        est.reset(cfg.targets)
        metrics = Metrics(sensor, cfg.quality, rounds=R, steps=S)
        paths_r = np.zeros((R * S + 1, cfg.robots, 3)) if record_paths else None
        paths_t = np.zeros((R * S + 1, cfg.targets, 2)) if record_paths else None

        def sense(index: int, positions: np.ndarray, targets: np.ndarray) -> None:
            t = index / rate
            pairs = sensor.pairs(positions, targets)
            ids, measured = sensor.measure(positions, targets, *pairs, rng["sensor"])
            est.update(t, ids, measured)
            metrics.step(index, t, positions, targets, pairs, int(est.held(t).sum()))
            if trace is not None:
                trace.write(t, positions, sensor.radius(positions[:, 2]), targets,
                            metrics.in_view(targets.shape[0], pairs[1]))
            if record_paths:
                paths_r[index] = positions
                paths_t[index] = targets

        sense(0, robots.positions, tg.positions)
        truth = np.zeros((S, cfg.targets, 2))
        for r in range(R):
            start = r * S / rate
            cands = candidates(robots, p.primitives, p.robot_motion, world, dt, S, cfg.z_limits)
            tracks = est.tracks(start)
            predicted = tracks.predict((r * S + np.arange(1, S + 1)) / rate, world)
            instance = round_instance(robots.positions, cands, predicted, sensor, cfg.quality)
            plan = p.planner.plan(instance, cands, rng["planner"])
            rows = cands.offsets[:-1] + plan.assignment
            flown = cands.paths[rows]  # (k, S, 3)
            for s in range(S):
                tg = p.targets.step(tg, world, dt, rng["targets"])
                truth[s] = tg.positions
                sense(r * S + s + 1, flown[:, s], tg.positions)
            realised = _realised(robots, cands, rows, truth, sensor, cfg.quality)
            metrics.round(r, start, plan, realised, candidates=int(cands.offsets[-1]),
                          planned_targets=tracks.n)
            robots = RobotState(flown[:, -1].copy(), cands.velocities[rows])
        summary = metrics.summary(wall_seconds=time.perf_counter() - t_wall)
        radii = sensor.radius(paths_r[..., 2]) if record_paths else None
        return SimulationResult(cfg, cfg.describe(), metrics.rounds, summary, metrics.t,
                                metrics.tracked, metrics.held, metrics.quality, paths_r,
                                paths_t, radii)


def _realised(robots: RobotState, cands: Candidates, rows: np.ndarray, truth: np.ndarray,
              sensor, quality: str) -> float:
    """The MGC objective of the flown trajectories on the targets' true positions."""
    k = robots.k
    flown = Candidates(cands.paths[rows], cands.velocities[rows], np.arange(k + 1),
                       tuple(cands.names[r] for r in rows), np.zeros(k, dtype=np.int64))
    inst = round_instance(robots.positions, flown, truth, sensor, quality)
    from mgc.objective import evaluate

    return float(evaluate(inst, np.zeros(k, dtype=np.int64)))


def simulate(config: SimulationConfig | None = None, *, trace: str | os.PathLike[str] | None = None,
             record_paths: bool = False, **params: Any) -> SimulationResult:
    """Run one trial: ``simulate(SimulationConfig(...))`` or ``simulate(robots=4, seed=2)``.

    See :class:`SimulationConfig` for the parameters and :class:`Simulation` for the loop.
    """
    if config is None:
        config = SimulationConfig.from_dict(params)
    elif params:
        from dataclasses import replace

        config = replace(config, **params)
    return Simulation(config).run(trace=trace, record_paths=record_paths)
