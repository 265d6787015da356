"""The parameters of one simulated trial: :class:`SimulationConfig`, checked in one place.

The defaults are the paper's setting (Section VI): 8 robots and 50 targets in a 20 x 20 m
world, 50 rounds of 2 s, sensing at 10 Hz, robots at 3.5 m choosing among stay and 8 headings
at 0.5 m/s, a moving-average filter of window 5, greedy planning on the inverse of the
minimum distance. ``max_target_speed`` 0.5 m/s is one of the speeds of Fig. 4.

Every parameter is a record of :mod:`mgc.sim.registry` (name, type, default, meaning,
check); the paper's are the fields of :class:`SimulationConfig`, those that registered
components bring are in its ``extra`` table (read them as attributes all the same).
:meth:`SimulationConfig.check` refuses nonsense before any work, with one
:class:`~mgc.errors.InvalidArgumentError` naming the parameter and the value (no robots,
negative speeds or sizes, a round shorter than a sensing step, an unknown planner, a world
smaller than a footprint, ...). :meth:`SimulationConfig.components` builds the simulation's
parts from it, one per role, through the registry's components.

>>> c = SimulationConfig.from_dict({"robots": 4, "estimator": "kalman"})
>>> c.robots, c.estimator, c.objective, type(c.components().estimator).__name__
(4, 'kalman', 'quality', 'KalmanCV')
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from typing import TYPE_CHECKING, Any

from mgc.errors import InvalidArgumentError
from mgc.sim import registry

if TYPE_CHECKING:  # the parts' types; the modules load (with numpy) when parts are built
    from mgc.motion.primitives import Primitives
    from mgc.sim.beliefs import Belief
    from mgc.sim.communication import Communication
    from mgc.sim.estimators import Estimator
    from mgc.sim.metrics import Metrics
    from mgc.sim.objectives import Objective
    from mgc.sim.planners import Planner
    from mgc.sim.robots import RobotMotion
    from mgc.sim.sensors import Sensor
    from mgc.sim.targets import TargetMotion
    from mgc.sim.world import World

__all__ = ["SimulationConfig", "Components"]

#: Names accepted by the paper's selectors (the registry's; kept for the help test).
_TARGET_MOTIONS = tuple(registry.names("targets", plugins=False))
_CANDIDATES = tuple(registry.names("primitives", plugins=False))
_SENSORS = tuple(registry.names("sensor", plugins=False))
_ESTIMATORS = tuple(registry.names("estimator", plugins=False))


@dataclass(frozen=True)
class Components:
    """The parts of a simulation, one per role of :mod:`mgc.sim.registry` (in its order)."""

    world: World
    targets: TargetMotion
    primitives: Primitives
    robot_motion: RobotMotion
    sensor: Sensor
    estimator: Estimator
    belief: Belief
    communication: Communication
    objective: Objective
    planner: Planner
    metrics: Metrics


def _default(name: str) -> Any:
    return registry.parameter(name).default


@dataclass(frozen=True)
class SimulationConfig:
    """Every parameter of a trial (units: metres, seconds, m/s, degrees, Hz).

    The fields are the parameters of the paper's components; ``extra`` holds the values of
    any other registered parameter (:func:`mgc.sim.registry.parameters`), read as attributes
    too (``config.objective``). Meanings, defaults and checks are the registry's records:

    """

    robots: int = _default("robots")
    targets: int = _default("targets")
    rounds: int = _default("rounds")
    round_seconds: float = _default("round_seconds")
    sensing_rate: float = _default("sensing_rate")
    max_target_speed: float = _default("max_target_speed")
    target_motion: str = _default("target_motion")
    hold_mean: float = _default("hold_mean")
    hold_std: float = _default("hold_std")
    turn_std: float = _default("turn_std")
    robot_speed: float = _default("robot_speed")
    candidates: str = _default("candidates")
    headings: int = _default("headings")
    climb_rates: tuple[float, ...] = _default("climb_rates")
    altitude: float = _default("altitude")
    z_min: float = _default("z_min")
    z_max: float = _default("z_max")
    max_accel: float | None = _default("max_accel")
    world: float = _default("world")
    start_side: float | None = _default("start_side")
    sensor: str = _default("sensor")
    fov: float = _default("fov")
    noise: bool = _default("noise")
    estimator: str = _default("estimator")
    window: int = _default("window")
    track_timeout: float | None = _default("track_timeout")
    planner: str = _default("planner")
    time_limit: float | None = _default("time_limit")
    quality: str = _default("quality")
    seed: int = _default("seed")
    extra: Mapping[str, Any] = field(default_factory=dict, hash=False)

    def __getattr__(self, name: str) -> Any:
        # A registered parameter that is not a field: its value in extra, else its default.
        if name.startswith("_") or name == "extra":
            raise AttributeError(name)
        try:
            p = registry.parameter(name)
        except InvalidArgumentError:
            raise AttributeError(f"{type(self).__name__!r} has no parameter {name!r}") from None
        return self.extra.get(name, p.default)

    # ------------------------------------------------------------------ construction
    @classmethod
    def field_names(cls) -> list[str]:
        """The parameters that are fields (the paper's)."""
        return [f.name for f in fields(cls) if f.name != "extra"]

    @classmethod
    def names(cls) -> list[str]:
        """Every parameter name: the fields, then the other registered parameters."""
        own = cls.field_names()
        return own + [p.name for p in registry.parameters() if p.name not in own]

    @classmethod
    def from_dict(cls, params: Mapping[str, Any], *, source: str | None = None
                  ) -> "SimulationConfig":
        """A checked config from a mapping of parameters (unknown keys are errors)."""
        try:
            if not isinstance(params, Mapping):
                raise InvalidArgumentError("config", params, "must be a table of parameters")
            return cls()._with(params).check()
        except InvalidArgumentError as exc:
            raise exc.with_source(source) if source else exc

    def _with(self, params: Mapping[str, Any]) -> "SimulationConfig":
        own = self.field_names()
        known = None
        values: dict[str, Any] = {}
        extra = dict(self.extra)
        for key, value in params.items():
            if key in own:
                values[key] = tuple(value) if key == "climb_rates" and isinstance(value, list) \
                    else value
                continue
            known = known or self.names()
            if key not in known:
                raise InvalidArgumentError(str(key), value,
                                           f"unknown parameter; known: {', '.join(known)}")
            extra[key] = value
        return type(self)(**{**{k: getattr(self, k) for k in own}, **values, "extra": extra})

    def replace(self, **params: Any) -> "SimulationConfig":
        """A checked copy with ``params`` changed (fields or registered parameters)."""
        return self._with(params).check()

    def to_dict(self) -> dict[str, Any]:
        """The parameters as JSON data (``climb_rates`` a list): the fields, then the other
        parameters that were given."""
        d = {name: getattr(self, name) for name in self.field_names()}
        d["climb_rates"] = list(d["climb_rates"])
        d.update(self.extra)
        return d

    def values(self) -> dict[str, Any]:
        """Every registered parameter's value (defaults for those not given)."""
        return {p.name: getattr(self, p.name) for p in registry.parameters()}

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
        """The config with every value in its canonical type, or an InvalidArgumentError
        (the parameters are checked in the registry's order)."""
        params = registry.parameters()
        known = {p.name for p in params}
        for key in self.extra:
            if key not in known or key in self.field_names():
                raise InvalidArgumentError(str(key), self.extra[key], "unknown parameter; "
                                           f"known: {', '.join(self.names())}")
        v: dict[str, Any] = {}
        for p in params:
            v[p.name] = p.validate(getattr(self, p.name), v)
        own = self.field_names()
        extra = {p.name: v[p.name] for p in params
                 if p.name in self.extra and v[p.name] != p.default}
        out = type(self)(**{k: v[k] for k in own}, extra=extra)
        check_footprint(out.world, out.highest, registry.build("sensor", v), out.fov)
        return out

    # ------------------------------------------------------------------ parts
    def components(self, **given: Any) -> Components:
        """The parts of the simulation of this (checked) config, one per role: those
        ``given`` as objects (keyword: the role; each an instance of the role's base),
        the others built by the registry's components."""
        values = self.values()
        parts: dict[str, Any] = {}
        for name in registry.roles():
            part = given.pop(name, None)
            if part is None:
                part = registry.build(name, values)
            else:
                base = registry.role(name).load_base()
                if not isinstance(part, base):
                    raise InvalidArgumentError(name, part, f"must be a {base.__module__}."
                                               f"{base.__qualname__} (the {name} part)")
            parts[name] = part
        if given:
            raise InvalidArgumentError(next(iter(given)), "...", "not a part of a simulation; "
                                       f"the parts: {', '.join(registry.roles())}")
        return Components(**parts)

    def describe(self, parts: Components | None = None, *,
                 given: Mapping[str, Any] | None = None) -> dict[str, Any]:
        """:meth:`to_dict` plus the derived values a reader needs (footprint radius, sensing
        step, candidates per robot, the resolved start square and track timeout) of
        ``parts`` (default: this config's); the parts ``given`` as objects are described
        under ``"components"``."""
        c = self.components() if parts is None else parts
        d = self.to_dict()
        d.update({
            "footprint_radius": float(c.sensor.radius(self.altitude)),
            "sensing_step": self.dt,
            "steps_per_round": self.steps_per_round,
            "candidates_per_robot": c.primitives.m,
            "candidate_names": list(c.primitives.names),
            "start_square": c.world.to_dict()["start_square"],
            "track_timeout_resolved": c.estimator.timeout,
            "simulated_seconds": self.rounds * self.round_seconds,
        })
        if given:
            d["components"] = {name: getattr(c, name).describe() for name in given}
        return d


def check_footprint(world: float, highest: float, sensor: Any, fov: float | None = None) -> None:
    """Refuse a world (the side of its shorter wall, m) smaller than the footprint of
    ``sensor`` at the highest altitude the robots reach."""
    radius = float(sensor.radius(highest))
    if 2.0 * radius > world:
        angle = f" (fov {fov:g} deg)" if fov is not None else ""
        raise InvalidArgumentError(
            "world", world,
            f"smaller than a footprint: at {highest:g} m the footprint's diameter is "
            f"{2 * radius:.3g} m{angle}")


SimulationConfig.__doc__ = (SimulationConfig.__doc__ or "").rstrip() + "\n\n" + "\n".join(
    ("    " + line).rstrip() for line in registry.parameters_table(plugins=False, rst=True)
    .splitlines()) + "\n"
