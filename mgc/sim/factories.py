"""The factories of mgc's own simulator components: parameters in, parts out.

Each function's keyword parameters are configuration parameters
(:func:`mgc.sim.registry.parameter`); :mod:`mgc.sim.registry` names them as the factories of
the paper's components and calls them with the checked values. A new component whose class
takes its parameters by name needs no factory: register the class itself.
"""

from __future__ import annotations

from collections.abc import Sequence

from mgc.errors import InvalidArgumentError
from mgc.motion.primitives import AltitudeSteps, Grid4, Primitives, Radial
from mgc.sensing.camera import Camera
from mgc.sim.communication import Range
from mgc.sim.estimators import KalmanCV, MovingAverage, PerRobot
from mgc.sim.metrics import Metrics
from mgc.sim.objectives import QualityObjective
from mgc.sim.planners import DecentralisedPlanner, SolverPlanner
from mgc.sim.robots import AccelerationLimited
from mgc.sim.sensors import BackprojectionNoise, CameraSensor, DiscSensor
from mgc.sim.targets import ConstantVelocity, CorrelatedRandomWalk, PaperMotion
from mgc.sim.world import World
from mgc.solvers.decentralised import METHOD_NAMES

__all__ = ["square_world", "paper_motion", "constant_velocity", "random_walk", "radial",
           "grid4", "acceleration_limited", "disc_sensor", "camera_sensor", "moving_average",
           "kalman", "quality_objective", "solver_planner", "standard_metrics",
           "range_communication", "per_robot", "per_robot_kalman"]


def square_world(world: float, start_side: float | None) -> World:
    return World(world, world, start_side)


def paper_motion(max_target_speed: float, hold_mean: float, hold_std: float) -> PaperMotion:
    return PaperMotion(max_target_speed, hold_mean=hold_mean, hold_std=hold_std)


def constant_velocity(max_target_speed: float) -> ConstantVelocity:
    return ConstantVelocity(max_target_speed)


def random_walk(max_target_speed: float, turn_std: float) -> CorrelatedRandomWalk:
    return CorrelatedRandomWalk(max_target_speed, turn_std=turn_std)


def _climbing(base: Primitives, climb_rates: Sequence[float]) -> Primitives:
    return base if tuple(climb_rates) == (0.0,) else AltitudeSteps(base, climb_rates)


def radial(robot_speed: float, headings: int, climb_rates: Sequence[float]) -> Primitives:
    return _climbing(Radial(robot_speed, headings), climb_rates)


def grid4(robot_speed: float, climb_rates: Sequence[float]) -> Primitives:
    return _climbing(Grid4(robot_speed), climb_rates)


def acceleration_limited(max_accel: float | None) -> AccelerationLimited:
    return AccelerationLimited(max_accel)  # type: ignore[arg-type]  # None: its check refuses


def _noise(noise: bool) -> BackprojectionNoise | None:
    return BackprojectionNoise() if noise else None


def disc_sensor(fov: float, noise: bool) -> DiscSensor:
    return DiscSensor(fov, _noise(noise))


def camera_sensor(fov: float, noise: bool) -> CameraSensor:
    return CameraSensor(Camera.from_fov(640, 480, fov), _noise(noise))


def _timeout(track_timeout: float | None, round_seconds: float) -> float:
    return round_seconds if track_timeout is None else track_timeout


def moving_average(window: int, track_timeout: float | None, round_seconds: float
                   ) -> MovingAverage:
    return MovingAverage(window, timeout=_timeout(track_timeout, round_seconds))


def kalman(track_timeout: float | None, round_seconds: float, max_target_speed: float
           ) -> KalmanCV:
    return KalmanCV(timeout=_timeout(track_timeout, round_seconds),
                    v0=max(max_target_speed, 1e-3))


def quality_objective(quality: str) -> QualityObjective:
    return QualityObjective(quality)


def solver_planner(planner: str, time_limit: float | None, comm_rounds: int | None = None,
                   planner_workers: int = 0) -> SolverPlanner | DecentralisedPlanner:
    """An mgc.solve method as the planner; a decentralised one plans over the round's network
    (its robots on their own tracks with a per-robot estimator)."""
    # The decentralised method names load with the solvers (0.3-0.6 s, -X importtime),
    # which a trial's planner loads anyway.

    if planner in METHOD_NAMES:
        return DecentralisedPlanner(planner, rounds=comm_rounds, workers=planner_workers)
    return SolverPlanner(planner, time_limit=time_limit)


def range_communication(comm_range: float | None, drop_rate: float, latency: int) -> Range:
    if comm_range is None:
        raise InvalidArgumentError("comm_range", None, "the range model needs a radio range "
                                   "(--comm-range R, metres)")
    return Range(comm_range, drop_rate=drop_rate, latency=latency)


def per_robot(window: int, track_timeout: float | None, round_seconds: float) -> PerRobot:
    return PerRobot(moving_average(window, track_timeout, round_seconds))


def per_robot_kalman(track_timeout: float | None, round_seconds: float, max_target_speed: float
                     ) -> PerRobot:
    return PerRobot(kalman(track_timeout, round_seconds, max_target_speed))


def standard_metrics(quality: str) -> Metrics:
    return Metrics(quality)
