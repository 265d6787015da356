"""The parameters of one simulated trial: :class:`SimulationConfig`, checked in one place.

The defaults are the paper's setting (Section VI): 8 robots and 50 targets in a 20 x 20 m
world, 50 rounds of 2 s, sensing at 10 Hz, robots at 3.5 m choosing among stay and 8 headings
at 0.5 m/s, a moving-average filter of window 5, greedy planning on the inverse of the
minimum distance. ``max_target_speed`` 0.5 m/s is one of the speeds of Fig. 4.

:meth:`SimulationConfig.check` refuses nonsense before any work, with one
:class:`~mgc.errors.InvalidArgumentError` naming the parameter and the value (no robots,
negative speeds or sizes, a round shorter than a sensing step, an unknown planner, a world
smaller than a footprint, ...). :meth:`SimulationConfig.components` builds the simulation's
parts from it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass, fields, replace
from typing import Any

from mgc.errors import InvalidArgumentError
from mgc.validation import (check_bool, check_choice, check_float, check_int, check_positive,
                            check_time_limit)

__all__ = ["SimulationConfig", "Components"]

_TARGET_MOTIONS = ("paper", "constant-velocity", "random-walk")
_CANDIDATES = ("radial", "grid4")
_SENSORS = ("disc", "camera")
_ESTIMATORS = ("moving-average", "kalman")


@dataclass(frozen=True)
class Components:
    """The parts of a simulation, built from a config (:meth:`SimulationConfig.components`)."""

    world: Any
    targets: Any
    primitives: Any
    robot_motion: Any
    sensor: Any
    estimator: Any
    planner: Any


@dataclass(frozen=True)
class SimulationConfig:
    """Every parameter of a trial (units: metres, seconds, m/s, degrees, Hz).

    robots, targets, rounds : team size, number of targets, planning rounds.
    round_seconds, sensing_rate : round length (s) and sensing/estimation rate (Hz); a round is
        a whole number of sensing steps.
    max_target_speed, target_motion : the targets' speed bound and model (``"paper"``,
        ``"constant-velocity"``, ``"random-walk"``; :mod:`mgc.sim.targets`), with
        ``hold_mean``/``hold_std`` (paper) and ``turn_std`` (random walk, rad/sqrt(s)).
    robot_speed, candidates, headings, climb_rates : candidate motions per round (``"radial"``:
        stay + ``headings`` directions; ``"grid4"``: stay + 4 neighbours; each combined with
        every vertical rate of ``climb_rates``, which must include 0).
    altitude, z_min, z_max : start altitude and altitude limits (m).
    max_accel : None (ideal kinematic robots) or an acceleration limit (m/s^2).
    world, start_side : world side (square, m) and the side of the central start square of
        robots and targets (None: half the world).
    sensor, fov, noise : ``"disc"`` (radius ``z tan(fov/2)``) or ``"camera"`` (the exact
        footprint of a 640 x 480 camera with horizontal field of view ``fov``);
        ``noise`` adds the backprojection measurement noise of Section VII-A.
    estimator, window, track_timeout : ``"moving-average"`` (window ``window``) or
        ``"kalman"``; a track not measured for ``track_timeout`` s (None: one round) is lost.
    planner, time_limit, quality : an :func:`mgc.solve` method or ``"random"``/``"stay"``, a
        per-round time limit for it, and the :mod:`mgc.sensing.quality` kind of the weights.
    seed : the trial's seed (target, robot, planner and sensor streams derive from it).
    """

    robots: int = 8
    targets: int = 50
    rounds: int = 50
    round_seconds: float = 2.0
    sensing_rate: float = 10.0
    max_target_speed: float = 0.5
    target_motion: str = "paper"
    hold_mean: float = 10.0
    hold_std: float = 1.0
    turn_std: float = 0.5
    robot_speed: float = 0.5
    candidates: str = "radial"
    headings: int = 8
    climb_rates: tuple[float, ...] = (0.0,)
    altitude: float = 3.5
    z_min: float = 1.0
    z_max: float = 10.0
    max_accel: float | None = None
    world: float = 20.0
    start_side: float | None = None
    sensor: str = "disc"
    fov: float = 60.0
    noise: bool = False
    estimator: str = "moving-average"
    window: int = 5
    track_timeout: float | None = None
    planner: str = "greedy"
    time_limit: float | None = None
    quality: str = "inverse-min-distance"
    seed: int = 0

    # ------------------------------------------------------------------ construction
    @classmethod
    def names(cls) -> list[str]:
        return [f.name for f in fields(cls)]

    @classmethod
    def from_dict(cls, params: Mapping[str, Any], *, source: str | None = None
                  ) -> "SimulationConfig":
        """A checked config from a mapping of parameters (unknown keys are errors)."""
        try:
            if not isinstance(params, Mapping):
                raise InvalidArgumentError("config", params, "must be a table of parameters")
            known = cls.names()
            for key in params:
                if key not in known:
                    raise InvalidArgumentError(str(key), params[key],
                                               f"unknown parameter; known: {', '.join(known)}")
            values = dict(params)
            if isinstance(values.get("climb_rates"), list):
                values["climb_rates"] = tuple(values["climb_rates"])
            return cls(**values).check()
        except InvalidArgumentError as exc:
            raise exc.with_source(source) if source else exc

    def to_dict(self) -> dict[str, Any]:
        """The parameters as JSON data (``climb_rates`` a list)."""
        d = asdict(self)
        d["climb_rates"] = list(d["climb_rates"])
        return d

    # ------------------------------------------------------------------ derived values
    @property
    def steps_per_round(self) -> int:
        return int(round(self.round_seconds * self.sensing_rate))

    @property
    def dt(self) -> float:
        return 1.0 / self.sensing_rate

    @property
    def timeout(self) -> float:
        return self.round_seconds if self.track_timeout is None else self.track_timeout

    @property
    def z_limits(self) -> tuple[float, float]:
        return (self.z_min, self.z_max)

    @property
    def highest(self) -> float:
        """The highest altitude the robots can reach."""
        return self.z_max if any(r > 0 for r in self.climb_rates) else self.altitude

    # ------------------------------------------------------------------ checking
    def check(self) -> "SimulationConfig":
        """The config with every value in its canonical type, or an InvalidArgumentError."""
        v: dict[str, Any] = {}
        v["robots"] = check_int("robots", self.robots, minimum=1)
        v["targets"] = check_int("targets", self.targets, minimum=0)
        v["rounds"] = check_int("rounds", self.rounds, minimum=1)
        v["round_seconds"] = check_positive("round_seconds", self.round_seconds)
        v["sensing_rate"] = check_positive("sensing_rate", self.sensing_rate)
        steps = v["round_seconds"] * v["sensing_rate"]
        if steps < 1 - 1e-9:
            raise InvalidArgumentError(
                "round_seconds", self.round_seconds,
                f"a round must last at least one sensing step (1 / {v['sensing_rate']:g} Hz = "
                f"{1 / v['sensing_rate']:g} s)")
        if abs(steps - round(steps)) > 1e-9 * max(1.0, steps):
            raise InvalidArgumentError(
                "round_seconds", self.round_seconds,
                f"must be a whole number of sensing steps of {1 / v['sensing_rate']:g} s")
        v["max_target_speed"] = check_float("max_target_speed", self.max_target_speed, minimum=0.0)
        v["target_motion"] = check_choice("target_motion", self.target_motion, _TARGET_MOTIONS)
        v["hold_mean"] = check_positive("hold_mean", self.hold_mean)
        v["hold_std"] = check_float("hold_std", self.hold_std, minimum=0.0)
        v["turn_std"] = check_float("turn_std", self.turn_std, minimum=0.0)
        v["robot_speed"] = check_float("robot_speed", self.robot_speed, minimum=0.0)
        v["candidates"] = check_choice("candidates", self.candidates, _CANDIDATES)
        v["headings"] = check_int("headings", self.headings, minimum=0, maximum=360)
        rates = self.climb_rates
        if isinstance(rates, (int, float)) and not isinstance(rates, bool):
            rates = (rates,)
        try:
            rates = tuple(check_float(f"climb_rates[{i}]", r) for i, r in enumerate(rates))
        except TypeError:
            raise InvalidArgumentError("climb_rates", self.climb_rates,
                                       "must be a list of vertical speeds (m/s)") from None
        if 0.0 not in rates or len(set(rates)) != len(rates):
            raise InvalidArgumentError("climb_rates", list(rates),
                                       "must list distinct vertical speeds (m/s), including 0")
        v["climb_rates"] = rates
        v["z_min"] = check_positive("z_min", self.z_min)
        v["z_max"] = check_float("z_max", self.z_max, minimum=v["z_min"])
        v["altitude"] = check_float("altitude", self.altitude, minimum=v["z_min"],
                                    maximum=v["z_max"])
        v["max_accel"] = None if self.max_accel is None else check_positive("max_accel",
                                                                             self.max_accel)
        v["world"] = check_positive("world", self.world)
        v["start_side"] = None if self.start_side is None else check_float(
            "start_side", self.start_side, minimum=0.0, maximum=v["world"])
        v["sensor"] = check_choice("sensor", self.sensor, _SENSORS)
        v["fov"] = check_float("fov", self.fov, minimum=0.0, maximum=180.0,
                               strict_minimum=True, strict_maximum=True)
        v["noise"] = check_bool("noise", self.noise)
        v["estimator"] = check_choice("estimator", self.estimator, _ESTIMATORS)
        v["window"] = check_int("window", self.window, minimum=1)
        v["track_timeout"] = None if self.track_timeout is None else check_float(
            "track_timeout", self.track_timeout, minimum=0.0)
        from mgc.sensing.quality import quality_kinds
        from mgc.sim.planners import planner_names

        names = planner_names()
        if not isinstance(self.planner, str) or self.planner not in names:
            raise InvalidArgumentError("planner", self.planner,
                                       f"unknown planner; known: {', '.join(names)}")
        v["planner"] = self.planner
        v["time_limit"] = check_time_limit(self.time_limit)
        v["quality"] = check_choice("quality", self.quality, quality_kinds())
        v["seed"] = check_int("seed", self.seed, minimum=0)
        out = replace(self, **v)
        radius = float(out.components(sensor_only=True).radius(out.highest))
        if 2.0 * radius > out.world:
            raise InvalidArgumentError(
                "world", out.world,
                f"smaller than a footprint: at {out.highest:g} m the footprint's diameter is "
                f"{2 * radius:.3g} m (fov {out.fov:g} deg)")
        return out

    # ------------------------------------------------------------------ parts
    def components(self, *, sensor_only: bool = False) -> Any:
        """The parts of the simulation (:class:`Components`); see :mod:`mgc.sim`."""
        from mgc.sim import estimators, planners, robots, sensors, targets, world

        noise = sensors.BackprojectionNoise() if self.noise else None
        if self.sensor == "disc":
            sensor = sensors.DiscSensor(self.fov, noise)
        else:
            from mgc.sensing.camera import Camera

            sensor = sensors.CameraSensor(Camera.from_fov(640, 480, self.fov), noise)
        if sensor_only:
            return sensor
        w = world.World(self.world, self.world, self.start_side)
        motion_cls = targets.TARGET_MOTIONS[self.target_motion]
        extra = {"paper": {"hold_mean": self.hold_mean, "hold_std": self.hold_std},
                 "random-walk": {"turn_std": self.turn_std}}.get(self.target_motion, {})
        motion = motion_cls(self.max_target_speed, **extra)
        if self.candidates == "radial":
            prims = robots.Radial(self.robot_speed, self.headings)
        else:
            prims = robots.Grid4(self.robot_speed)
        if self.climb_rates != (0.0,):
            prims = robots.AltitudeSteps(prims, self.climb_rates)
        rmotion = (robots.Kinematic() if self.max_accel is None
                   else robots.AccelerationLimited(self.max_accel))
        if self.estimator == "moving-average":
            est = estimators.MovingAverage(self.window, timeout=self.timeout)
        else:
            est = estimators.KalmanCV(timeout=self.timeout,
                                      v0=max(self.max_target_speed, 1e-3))
        planner = planners.make_planner(self.planner, time_limit=self.time_limit)
        return Components(w, motion, prims, rmotion, sensor, est, planner)

    def describe(self) -> dict[str, Any]:
        """:meth:`to_dict` plus the derived values a reader needs (footprint radius, sensing
        step, candidates per robot, the resolved start square and track timeout)."""
        c = self.components()
        d = self.to_dict()
        d.update({
            "footprint_radius": float(c.sensor.radius(self.altitude)),
            "sensing_step": self.dt,
            "steps_per_round": self.steps_per_round,
            "candidates_per_robot": c.primitives.m,
            "candidate_names": list(c.primitives.names),
            "start_square": c.world.to_dict()["start_square"],
            "track_timeout_resolved": self.timeout,
            "simulated_seconds": self.rounds * self.round_seconds,
        })
        return d
