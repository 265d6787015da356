"""The simulator's registry: every part a simulation is built from, by role and name, and every
parameter a configuration takes -- described once.

A simulation is composed of parts, one per **role** (:class:`Role`), each behind an abstract
base (Stone Soup's design): the world, the target motion, the robots' candidate primitives
and motion, the sensor, the estimator, the belief over lost targets, the communication
between robots, the round's objective, the planner and the metrics. A **component**
(:class:`Component`) is a named way to build a part of a role from parameters: a factory
(a class or a function) whose keyword arguments are parameter names. A **parameter** is a
:class:`~mgc.params.Param` record: name, type, default, help and check.

Everything else reads this registry:

* :class:`~mgc.sim.config.SimulationConfig` checks its values with the parameters' checks,
  in the order listed here, and builds its parts through the components;
* ``mgc simulate`` offers one option per parameter, grouped by role, with the help text and
  the accepted names derived from here; :func:`parameters_table` and
  :func:`components_table` are the docs;
* :class:`~mgc.sim.simulation.Simulation` checks that a part given as an object is an
  instance of its role's base.

Adding a component -- a new sensor, estimator, belief, communication model, objective or
(lookahead) planner -- is a class and one :func:`register_component` call, or for an
installed package one entry point in the group ``mgc.sim.components`` named
``<role>.<name>`` and pointing at its :class:`Component` (loaded when first needed). Its new
parameters come with it (``Component.params``): the configuration accepts them, ``mgc
simulate`` takes them (``--param NAME=VALUE``, or an option of their own when registered
before the command line is built) and the docs list them. The paper's parameters are also
fields of :class:`~mgc.sim.config.SimulationConfig`; any other parameter lives in its
``extra`` table.

The planner role is open: besides its components (``random``, ``stay``), every
:func:`mgc.solve` method that returns an assignment is a planner of the same name
(:class:`~mgc.sim.planners.SolverPlanner`).

This module imports only the standard library (``mgc --help`` builds ``mgc simulate``'s
options from it); factories and bases are named ``"module:attribute"`` and imported when
first used.

>>> [r for r in roles()][:3]
['world', 'targets', 'primitives']
>>> names("sensor"), parameter("window").default
(['disc', 'camera'], 5)
"""

from __future__ import annotations

import importlib
import inspect
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

from mgc import tolerances
from mgc.errors import InvalidArgumentError, MGCError
from mgc.params import SENSING_QUALITIES, Param, option_help
from mgc.validation import (check_bool, check_choice, check_float, check_int, check_positive,
                            check_time_limit)

__all__ = ["Role", "Component", "roles", "role", "parameters", "parameter", "components",
           "component", "names", "selected", "build", "register_component",
           "unregister_component", "help_text", "parameters_table", "components_table",
           "ENTRY_POINT_GROUP", "TRIAL"]

#: The entry point group through which installed packages provide components.
ENTRY_POINT_GROUP = "mgc.sim.components"

#: The group of the parameters that belong to the trial itself, not to one part.
TRIAL = "trial"


def _load(target: str | Callable[..., Any]) -> Any:
    if not isinstance(target, str):
        return target
    module, _, attr = target.partition(":")
    return getattr(importlib.import_module(module), attr)


# ---------------------------------------------------------------------------- records
@dataclass(frozen=True)
class Role:
    """A part of a simulation: its ``name`` (the keyword of :class:`~mgc.sim.Simulation`),
    its abstract ``base`` (``"module:Class"``), what it does, the ``selector`` parameter that
    names its component (None: the role has one component, ``default``), and the component
    used when the selector is None (``default``, or ``default_of(values)``)."""

    name: str
    base: str
    summary: str
    selector: str | None
    default: str
    default_of: Callable[[Mapping[str, Any]], str] | None = field(default=None, repr=False,
                                                                 compare=False)

    def load_base(self) -> type:
        """The abstract base class of the role's parts."""
        return _load(self.base)


@dataclass(frozen=True)
class Component:
    """A named way to build a part of ``role``.

    ``factory`` (a callable, or ``"module:attribute"``) returns the part; its keyword
    parameters are parameter names (:func:`parameter`), read from the configuration.
    ``params`` are the parameters the component introduces (described here, checked by the
    configuration, offered by ``mgc simulate``); the others it reads are declared by mgc or
    by other components.
    """

    role: str
    name: str
    factory: str | Callable[..., Any] = field(repr=False)
    summary: str = ""
    params: tuple[Param, ...] = ()

    def __post_init__(self) -> None:
        if not isinstance(self.name, str) or not self.name.strip() or "=" in self.name:
            raise InvalidArgumentError("name", self.name, "a component name is a non-empty "
                                       "string without '='")
        if not isinstance(self.factory, str) and not callable(self.factory):
            raise InvalidArgumentError("factory", self.factory, "must be callable or "
                                       "'module:attribute'")
        for p in self.params:
            if not isinstance(p, Param):
                raise InvalidArgumentError("params", p, "must be mgc.params.Param records")

    def load(self) -> Callable[..., Any]:
        """The factory."""
        return _load(self.factory)

    def reads(self) -> tuple[str, ...]:
        """The parameters the factory takes (its keyword parameters' names)."""
        try:
            sig = inspect.signature(self.load())
        except (TypeError, ValueError):
            return ()
        return tuple(n for n, p in sig.parameters.items()
                     if p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY))

    def build(self, values: Mapping[str, Any]) -> Any:
        """The part, from the checked parameter ``values``."""
        missing = [n for n in self.reads() if n not in values]
        if missing:
            raise InvalidArgumentError(self.role, self.name, f"component reads unknown "
                                       f"parameter(s) {', '.join(missing)}")
        return self.load()(**{n: values[n] for n in self.reads()})


# ---------------------------------------------------------------------------- checks
def _int(name: str, **bounds: Any) -> Callable[[Any, Mapping[str, Any]], Any]:
    return lambda v, _: check_int(name, v, **bounds)


def _float(name: str, **bounds: Any) -> Callable[[Any, Mapping[str, Any]], Any]:
    return lambda v, _: check_float(name, v, **bounds)


def _positive(name: str) -> Callable[[Any, Mapping[str, Any]], Any]:
    return lambda v, _: check_positive(name, v)


def _optional(check: Callable[[Any, Mapping[str, Any]], Any]) -> Callable[..., Any]:
    return lambda v, done: None if v is None else check(v, done)


def _selector(role_name: str) -> Callable[[Any, Mapping[str, Any]], Any]:
    def check(value: Any, _: Mapping[str, Any]) -> Any:
        r = role(role_name)
        if role_name == "planner":  # open: the solve methods too
            known = names("planner")
            if not isinstance(value, str) or value not in known:
                raise InvalidArgumentError(r.selector or role_name, value,
                                           f"unknown planner; known: {', '.join(known)}")
            return value
        if value is None and r.default_of is not None:
            return None
        return check_choice(r.selector or role_name, value, names(role_name))
    return check


def _sensing_rate(value: Any, done: Mapping[str, Any]) -> float:
    rate = check_positive("sensing_rate", value)
    seconds = done["round_seconds"]
    steps = seconds * rate
    if steps < 1 - tolerances.INTEGER_ROUNDING:
        raise InvalidArgumentError(
            "round_seconds", seconds,
            f"a round must last at least one sensing step (1 / {rate:g} Hz = {1 / rate:g} s)")
    if abs(steps - round(steps)) > tolerances.INTEGER_ROUNDING * max(1.0, steps):
        raise InvalidArgumentError("round_seconds", seconds,
                                   f"must be a whole number of sensing steps of {1 / rate:g} s")
    return rate


def _climb_rates(value: Any, _: Mapping[str, Any]) -> tuple[float, ...]:
    rates = value
    if isinstance(rates, (int, float)) and not isinstance(rates, bool):
        rates = (rates,)
    try:
        rates = tuple(check_float(f"climb_rates[{i}]", r) for i, r in enumerate(rates))
    except TypeError:
        raise InvalidArgumentError("climb_rates", value,
                                   "must be a list of vertical speeds (m/s)") from None
    if 0.0 not in rates or len(set(rates)) != len(rates):
        raise InvalidArgumentError("climb_rates", list(rates),
                                   "must list distinct vertical speeds (m/s), including 0")
    return rates


def _quality(value: Any, _: Mapping[str, Any]) -> str:
    # mgc.sensing loads numpy (about 0.1 s): when a config is checked, not for `mgc --help`.
    from mgc.sensing.quality import quality_kinds

    return check_choice("quality", value, quality_kinds())


def _robot_motion_of(values: Mapping[str, Any]) -> str:
    return "kinematic" if values.get("max_accel") is None else "acceleration-limited"


# ---------------------------------------------------------------------------- mgc's own
_ROLES = (
    Role("world", "mgc.sim.world:World", "the ground rectangle with reflecting walls",
         None, "square"),
    Role("targets", "mgc.sim.targets:TargetMotion", "how the targets move", "target_motion",
         "paper"),
    Role("primitives", "mgc.motion.primitives:Primitives",
         "each robot's candidate moves for a round", "candidates", "radial"),
    Role("robot_motion", "mgc.sim.robots:RobotMotion", "how a robot follows a move",
         "robot_motion", "kinematic", _robot_motion_of),
    Role("sensor", "mgc.sim.sensors:Sensor", "what a robot's camera sees and measures",
         "sensor", "disc"),
    Role("estimator", "mgc.sim.estimators:Estimator", "tracks from measurements",
         "estimator", "moving-average"),
    Role("belief", "mgc.sim.beliefs:Belief", "where lost targets may be", "belief", "none"),
    Role("communication", "mgc.sim.communication:Communication",
         "which robots hear each other", "communication", "complete"),
    Role("objective", "mgc.sim.objectives:Objective", "the round's MGC instance",
         "objective", "quality"),
    Role("planner", "mgc.sim.planners:Planner", "one candidate per robot for the round",
         "planner", "greedy"),
    Role("metrics", "mgc.sim.metrics:Metrics", "what a trial records", None, "standard"),
)

_g = {r.name: r.name for r in _ROLES}
_PARAMETERS = (
    Param("robots", "int", 8, "number of robots", check=_int("robots", minimum=1), group=TRIAL),
    Param("targets", "int", 50, "number of targets", check=_int("targets", minimum=0),
          group=TRIAL),
    Param("rounds", "int", 50, "planning rounds", check=_int("rounds", minimum=1), group=TRIAL),
    Param("round_seconds", "float", 2.0, "seconds per round (a whole number of sensing steps)",
          check=_positive("round_seconds"), group=TRIAL),
    Param("sensing_rate", "float", 10.0, "sensing and estimation rate, Hz",
          check=_sensing_rate, group=TRIAL),
    Param("max_target_speed", "float", 0.5, "targets' maximum speed, m/s",
          check=_float("max_target_speed", minimum=0.0), group=_g["targets"]),
    Param("target_motion", "str", "paper", "target motion model",
          check=_selector("targets"), group=_g["targets"]),
    Param("hold_mean", "float", 10.0, "mean seconds a target keeps its velocity (paper)",
          check=_positive("hold_mean"), group=_g["targets"]),
    Param("hold_std", "float", 1.0, "standard deviation of that time, s (paper)",
          check=_float("hold_std", minimum=0.0), group=_g["targets"]),
    Param("turn_std", "float", 0.5, "heading diffusion, rad/sqrt(s) (random-walk)",
          check=_float("turn_std", minimum=0.0), group=_g["targets"]),
    Param("robot_speed", "float", 0.5, "robots' candidate speed, m/s",
          check=_float("robot_speed", minimum=0.0), group=_g["primitives"]),
    Param("candidates", "str", "radial", "candidate moves: stay + headings, or stay + 4 grid "
          "neighbours", check=_selector("primitives"), group=_g["primitives"]),
    Param("headings", "int", 8, "headings of the radial candidates",
          check=_int("headings", minimum=0, maximum=360), group=_g["primitives"]),
    Param("climb_rates", "floats", (0.0,), "vertical rates of the altitude steps, m/s, "
          "including 0 (e.g. --climb-rates=-0.5,0,0.5)", check=_climb_rates,
          group=_g["primitives"], metavar="R,R,..."),
    Param("z_min", "float", 1.0, "lowest altitude, m", check=_positive("z_min"), group=TRIAL),
    Param("z_max", "float", 10.0, "highest altitude, m",
          check=lambda v, done: check_float("z_max", v, minimum=done["z_min"]), group=TRIAL),
    Param("altitude", "float", 3.5, "start altitude, m",
          check=lambda v, done: check_float("altitude", v, minimum=done["z_min"],
                                            maximum=done["z_max"]), group=TRIAL),
    Param("max_accel", "float", None, "acceleration limit, m/s^2", optional=True,
          default_text="none, ideal kinematic robots",
          check=_optional(_positive("max_accel")), group=_g["robot_motion"]),
    Param("world", "float", 20.0, "side of the square world, m", check=_positive("world"),
          group=_g["world"]),
    Param("start_side", "float", None, "side of the central start square of robots and "
          "targets, m", optional=True, default_text="half the world",
          check=_optional(lambda v, done: check_float("start_side", v, minimum=0.0,
                                                      maximum=done["world"])),
          group=_g["world"]),
    Param("sensor", "str", "disc", "footprint model", check=_selector("sensor"),
          group=_g["sensor"]),
    Param("fov", "float", 60.0, "field of view, degrees",
          check=_float("fov", minimum=0.0, maximum=180.0, strict_minimum=True,
                       strict_maximum=True), group=_g["sensor"]),
    Param("noise", "bool", False, "backprojection measurement noise (Section VII-A bounds)",
          check=lambda v, _: check_bool("noise", v), group=_g["sensor"]),
    Param("estimator", "str", "moving-average", "track filter", check=_selector("estimator"),
          group=_g["estimator"]),
    Param("window", "int", 5, "moving-average window", check=_int("window", minimum=1),
          group=_g["estimator"]),
    Param("track_timeout", "float", None, "seconds unseen before a track is lost",
          optional=True, default_text="one round",
          check=_optional(_float("track_timeout", minimum=0.0)), group=_g["estimator"]),
    Param("planner", "str", "greedy", "an mgc method that returns an assignment (greedy, ilp, "
          "...; see `mgc methods`)", check=_selector("planner"), group=_g["planner"]),
    Param("time_limit", "float", None, "planner seconds per round (exact methods)",
          optional=True, default_text="no limit", check=lambda v, _: check_time_limit(v),
          group=_g["planner"]),
    Param("horizon", "int", 1, "rounds a centralised planner plans ahead (receding horizon, "
          "the first flown; 1: the round alone, the paper's)", check=_int("horizon", minimum=1),
          group=_g["planner"]),
    Param("beam", "int", None, "nodes kept per robot and round of the horizon's tree "
          "(lookahead)", optional=True, default_text="all",
          check=_optional(_int("beam", minimum=1)), group=_g["planner"]),
    Param("discount", "float", 1.0, "weight of round r of the horizon: discount^r (lookahead)",
          check=_float("discount", minimum=0.0, maximum=1.0, strict_minimum=True),
          group=_g["planner"]),
    Param("quality", "str", "inverse-min-distance", "mgc.sensing quality kind of the round's "
          "weights and of the quality metric", values=SENSING_QUALITIES, check=_quality,
          group=_g["objective"]),
    Param("seed", "int", 0, "seed of the trial", check=_int("seed", minimum=0), group=TRIAL),
    Param("robot_motion", "str", None, "robot motion model", optional=True,
          default_text="kinematic, or acceleration-limited when --max-accel is given",
          check=_selector("robot_motion"), group=_g["robot_motion"]),
    Param("belief", "str", "none", "belief over lost targets", check=_selector("belief"),
          group=_g["belief"]),
    Param("communication", "str", "complete", "communication between robots",
          check=_selector("communication"), group=_g["communication"]),
    Param("comm_range", "float", None, "radio range, m (communication range)", optional=True,
          default_text="none: required by the range model",
          check=_optional(_float("comm_range", minimum=0.0)), group=_g["communication"]),
    Param("drop_rate", "float", 0.0, "probability that a shared measurement is lost, per "
          "link and step (communication range)",
          check=lambda v, _: check_float("drop_rate", v, minimum=0.0, maximum=1.0),
          group=_g["communication"]),
    Param("latency", "int", 0, "sensing steps a shared measurement takes (communication "
          "range)", check=_int("latency", minimum=0), group=_g["communication"]),
    Param("comm_rounds", "int", None, "message rounds a decentralised planner may use per "
          "planning round", optional=True, default_text="as many as it needs",
          check=_optional(_int("comm_rounds", minimum=0)), group=_g["planner"]),
    Param("planner_workers", "int", 0, "local processes that build the robots' own instances "
          "of a decentralised planner with per-robot tracks (0: in the trial's process)",
          check=_int("planner_workers", minimum=0), group=_g["planner"]),
    Param("objective", "str", "quality", "the round's objective", check=_selector("objective"),
          group=_g["objective"]),
)

_F = "mgc.sim.factories"
_COMPONENTS = (
    Component("world", "square", f"{_F}:square_world", "a world x world square, start square "
              "of side start_side at its centre (Section VI: 20 x 20 m)"),
    Component("targets", "paper", f"{_F}:paper_motion", "speed U[0, max] and heading held "
              "Normal(hold_mean, hold_std) s, then redrawn (Section VI)"),
    Component("targets", "constant-velocity", f"{_F}:constant_velocity",
              "one speed U[0, max] and heading per target"),
    Component("targets", "random-walk", f"{_F}:random_walk",
              "a fixed speed U[0, max]; the heading diffuses with turn_std"),
    Component("primitives", "radial", f"{_F}:radial", "stay + `headings` directions at "
              "robot_speed (Section VI: 9 candidates), at each climb rate"),
    Component("primitives", "grid4", f"{_F}:grid4", "stay + the 4 grid neighbours at "
              "robot_speed (Section VII-B), at each climb rate"),
    Component("robot_motion", "kinematic", "mgc.sim.robots:Kinematic",
              "an ideal point robot: the velocity is the command at once"),
    Component("robot_motion", "acceleration-limited", f"{_F}:acceleration_limited",
              "the velocity turns towards the command at most max_accel m/s^2"),
    Component("sensor", "disc", f"{_F}:disc_sensor", "a disc footprint of radius "
              "z tan(fov / 2) (the paper's simulation)"),
    Component("sensor", "camera", f"{_F}:camera_sensor", "the exact footprint of a 640 x 480 "
              "camera with horizontal field of view fov"),
    Component("estimator", "moving-average", f"{_F}:moving_average", "the last `window` "
              "measurements (Section VI: 5 at 10 Hz)"),
    Component("estimator", "kalman", f"{_F}:kalman", "a constant-velocity Kalman filter per "
              "target"),
    Component("estimator", "per-robot", f"{_F}:per_robot", "each robot's own moving-average "
              "tracks, from its measurements and those its neighbours share"),
    Component("estimator", "per-robot-kalman", f"{_F}:per_robot_kalman", "each robot's own "
              "Kalman tracks, from its measurements and those its neighbours share"),
    Component("belief", "none", "mgc.sim.beliefs:NoBelief", "a lost target is not predicted "
              "until seen again (Section VI)"),
    Component("belief", "grid", "mgc.sim.beliefs:grid_belief", "a grid filter per target: "
              "its mass spreads from where it was last measured at max_target_speed inside "
              "the walls, and leaves the cells seen without it; a lost target's cells are "
              "planned for, weighted by probability x belief_value", params=(
                  Param("belief_cell", "float", 1.0, "side of the grid belief's cells, m",
                        check=_positive("belief_cell"), group="belief"),
                  Param("belief_value", "float", 1.0, "worth of re-acquiring a lost track, "
                        "against 1 for a tracked target (grid belief)",
                        check=_float("belief_value", minimum=0.0), group="belief"),
                  Param("belief_unseen", "bool", True, "targets never seen carry the start "
                        "square's uniform prior (grid belief)",
                        check=lambda v, _: check_bool("belief_unseen", v), group="belief"),
                  Param("belief_min_weight", "float", 1e-3, "cells below this weight x "
                        "belief_value are not planned for (grid belief)",
                        check=_float("belief_min_weight", minimum=0.0), group="belief"))),
    Component("communication", "complete", "mgc.sim.communication:Complete",
              "every robot hears every other (Section II)"),
    Component("communication", "range", f"{_F}:range_communication", "robots within "
              "comm_range m hear each other; shared measurements lost with drop_rate, "
              "latency steps late"),
    Component("objective", "quality", f"{_F}:quality_objective", "predicted targets in view, "
              "weighted by the quality kind (Section V)"),
    Component("objective", "coverage", "mgc.sim.objectives:coverage_objective",
              "the fraction of coverage_instants sampled instants each predicted target is in "
              "some robot's view (overlap at an instant counts once)", params=(
                  Param("coverage_instants", "int", 4, "instants of a round the coverage "
                        "and mix objectives sample", check=_int("coverage_instants", minimum=1),
                        group="objective"),)),
    Component("objective", "mix", "mgc.sim.objectives:mix_objective",
              "the quality objective plus mix_weight x the coverage objective", params=(
                  Param("mix_weight", "float", 0.25, "weight of the coverage term of the mix "
                        "objective", check=_float("mix_weight", minimum=0.0),
                        group="objective"),)),
    Component("planner", "random", "mgc.sim.planners:RandomPlanner",
              "a uniformly random candidate per robot"),
    Component("planner", "stay", "mgc.sim.planners:StayPlanner", "every robot stays"),
    Component("metrics", "standard", f"{_F}:standard_metrics",
              "targets in view, tracks held, quality and altitude per step; per round and "
              "trial means"),
)

#: The factory of the planners named after an mgc.solve method.
_SOLVER_PLANNER = Component("planner", "<mgc.solve method>", "mgc.sim.lookahead:solver_planner",
                            "any mgc.solve method that returns an assignment (a decentralised "
                            "one plans over the round's network); a centralised one with "
                            "horizon > 1 plans that many rounds ahead and flies the first")

_ROLE_BY_NAME = {r.name: r for r in _ROLES}
_BUILTIN: dict[tuple[str, str], Component] = {(c.role, c.name): c for c in _COMPONENTS}
_REGISTERED: dict[tuple[str, str], Component] = {}
_PLUGINS: dict[tuple[str, str], Any] | None = None  # entry point, then Component


# ---------------------------------------------------------------------------- plugins
def _plugins() -> dict[tuple[str, str], Any]:
    global _PLUGINS
    if _PLUGINS is None:
        # importlib.metadata costs 45-70 ms (python -X importtime): only when a plugin may
        # be asked for, never for `mgc --help`.
        from importlib.metadata import entry_points

        found: dict[tuple[str, str], Any] = {}
        for ep in sorted(entry_points(group=ENTRY_POINT_GROUP), key=lambda e: e.name):
            role_name, _, name = ep.name.partition(".")
            if role_name in _ROLE_BY_NAME and name and (role_name, name) not in _BUILTIN:
                found[(role_name, name)] = ep
        _PLUGINS = found
    return _PLUGINS


def _load_plugin(key: tuple[str, str]) -> Component:
    entry = _plugins()[key]
    if isinstance(entry, Component):
        return entry
    try:
        record = entry.load()
    except Exception as exc:  # noqa: BLE001 - a broken plugin is reported, not a traceback
        raise MGCError(f"simulator component {entry.name!r} (entry point {entry.value!r}) "
                       f"cannot be loaded: {type(exc).__name__}: {exc}") from None
    if not isinstance(record, Component) or (record.role, record.name) != key:
        raise MGCError(f"entry point {entry.name!r} = {entry.value!r} must name an mgc "
                       f"Component of role {key[0]!r} called {key[1]!r}, not {record!r}")
    _check_new_params(record)
    _plugins()[key] = record
    return record


# ---------------------------------------------------------------------------- look-ups
def roles() -> list[str]:
    """The roles, in the order of :class:`~mgc.sim.config.Components`."""
    return list(_ROLE_BY_NAME)


def role(name: str) -> Role:
    """The :class:`Role` called ``name``."""
    try:
        return _ROLE_BY_NAME[name]
    except (KeyError, TypeError):
        raise InvalidArgumentError("role", name, f"unknown role; known: {', '.join(roles())}") from None


def _all_components(*, plugins: bool) -> list[Component]:
    out = [*_COMPONENTS, *_REGISTERED.values()]
    if plugins:
        for key in list(_plugins()):
            if key in _REGISTERED:
                continue
            try:
                out.append(_load_plugin(key))
            except MGCError:  # a broken plugin brings no parameters; asking for it says why
                continue
    return out


def parameters(*, plugins: bool = True) -> tuple[Param, ...]:
    """Every parameter, in checking order: mgc's, then those of registered components (and
    of installed plugins, loading them, unless ``plugins=False``)."""
    out = {p.name: p for p in _PARAMETERS}
    for c in _all_components(plugins=plugins):
        for p in c.params:
            out.setdefault(p.name, p)
    return tuple(out.values())


def parameter(name: str) -> Param:
    """The :class:`~mgc.params.Param` called ``name``."""
    for p in _PARAMETERS:
        if p.name == name:
            return p
    for p in parameters():
        if p.name == name:
            return p
    raise InvalidArgumentError(str(name), None, "unknown parameter; known: "
                               + ", ".join(p.name for p in parameters()))


def components(role_name: str) -> dict[str, Component]:
    """The components of a role by name: mgc's, then registered ones, then installed plugins
    (loaded). The planner role's solve methods are not listed (see :func:`names`)."""
    role(role_name)
    out = {c.name: c for c in _COMPONENTS if c.role == role_name}
    out.update({n: c for (r, n), c in _REGISTERED.items() if r == role_name})
    for (r, n), entry in _plugins().items():
        if r == role_name and n not in out:
            out[n] = entry if isinstance(entry, Component) else _load_plugin((r, n))
    return out


def names(role_name: str, *, plugins: bool = True) -> list[str]:
    """The names a configuration accepts for a role: for the planner, the :func:`mgc.methods`
    that return an assignment first, then its components."""
    role(role_name)
    own = [c.name for c in _COMPONENTS if c.role == role_name]
    own += [n for (r, n) in _REGISTERED if r == role_name and n not in own]
    if plugins:
        own += [n for (r, n) in _plugins() if r == role_name and n not in own]
    if role_name != "planner":
        return own
    # The solver registry loads numpy and scipy (0.3-0.6 s): only when the names are asked for.
    from mgc.solvers import method_info, methods

    solvers = [m for m in methods() if method_info(m).kind != "relaxation"]
    return solvers + [n for n in own if n not in solvers]


def component(role_name: str, name: str) -> Component:
    """The :class:`Component` of ``role_name`` called ``name`` (for the planner, an
    :func:`mgc.solve` method's name gives the solver planner)."""
    key = (role_name, name)
    if key in _REGISTERED:
        return _REGISTERED[key]
    if key in _BUILTIN:
        return _BUILTIN[key]
    if isinstance(name, str) and key in _plugins():
        return _load_plugin(key)
    if role_name == "planner" and name in names("planner"):
        return _SOLVER_PLANNER
    r = role(role_name)
    what = "planner" if role_name == "planner" else f"{role_name} component"
    raise InvalidArgumentError(r.selector or role_name, name,
                               f"unknown {what}; known: {', '.join(names(role_name))}")


def selected(role_name: str, values: Mapping[str, Any]) -> str:
    """The name of the component of ``role_name`` that ``values`` select."""
    r = role(role_name)
    name = values.get(r.selector) if r.selector else None
    if name is None:
        return r.default_of(values) if r.default_of is not None else r.default
    return name


def build(role_name: str, values: Mapping[str, Any]) -> Any:
    """The part of ``role_name`` built from checked parameter ``values``."""
    return component(role_name, selected(role_name, values)).build(values)


# ---------------------------------------------------------------------------- registering
def _check_new_params(comp: Component) -> None:
    taken = {p.name: p for p in parameters(plugins=False)}
    for p in comp.params:
        other = taken.get(p.name)
        if other is not None and other != p:
            raise InvalidArgumentError("params", p.name, "is a parameter already (give it "
                                       "another name, or reuse the existing one by reading it)")
        if p.group and p.group not in _ROLE_BY_NAME and p.group != TRIAL:
            raise InvalidArgumentError(f"{p.name}.group", p.group,
                                       f"must be a role: {', '.join(roles())}")


def register_component(comp: Component, *, replace: bool = False) -> Component:
    """Make ``comp`` available by name to configurations, ``mgc simulate`` and the docs.

    A name already taken in its role is an error unless ``replace`` (mgc's own cannot be
    replaced); its new parameters must not clash with existing ones.
    :func:`unregister_component` removes it again.
    """
    if not isinstance(comp, Component):
        raise InvalidArgumentError("component", comp, "must be an mgc.sim.registry.Component")
    check_bool("replace", replace)
    role(comp.role)
    key = (comp.role, comp.name)
    if key in _BUILTIN:
        raise InvalidArgumentError("name", comp.name, f"is one of mgc's own {comp.role} "
                                   "components")
    if not replace and (key in _REGISTERED or key in _plugins()):
        raise InvalidArgumentError("name", comp.name, "is registered already (replace=True "
                                   "replaces it)")
    previous = _REGISTERED.pop(key, None)
    try:
        _check_new_params(comp)
    except InvalidArgumentError:
        if previous is not None:
            _REGISTERED[key] = previous
        raise
    _REGISTERED[key] = comp
    return comp


def unregister_component(role_name: str, name: str) -> None:
    """Remove a component added by :func:`register_component`."""
    if (role_name, name) not in _REGISTERED:
        raise InvalidArgumentError("name", name, "was not added by register_component")
    del _REGISTERED[(role_name, name)]


# ---------------------------------------------------------------------------- documents
def help_text(param: Param, *, plugins: bool = False) -> str:
    """The help of ``param``'s command-line option: for a selector, with the names it
    accepts (see :func:`mgc.params.option_help`)."""
    for r in _ROLES:
        if r.selector == param.name:
            if r.name == "planner":  # open: the solve methods, then the components
                own = [c.name for c in _all_components(plugins=plugins) if c.role == "planner"]
                return option_help(param).replace(
                    f"{param.help} (", f"{param.help}, or one of {', '.join(own)} (", 1)
            return option_help(param, tuple(names(r.name, plugins=plugins)))
    return option_help(param)


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def parameters_table(params: Iterable[Param] | None = None, *, plugins: bool = True,
                     rst: bool = False) -> str:
    """The Markdown table of the parameters (docs; ``mgc simulate --help`` says the same):
    ``params`` (default: every parameter, those of installed plugins unless
    ``plugins=False``); with ``rst``, the same rows as a reStructuredText list table (for
    docstrings, which Sphinx reads)."""
    head = ("parameter", "part", "type", "default", "meaning")
    rows = []
    for p in (parameters(plugins=plugins) if params is None else params):
        default = p.default_text if p.default is None and p.default_text else repr(p.default)
        rows.append((p.name, p.group, p.type, str(default), help_text(p, plugins=plugins)))
    if rst:
        out = [".. list-table::", "   :header-rows: 1", ""]
        for i, row in enumerate([head, *rows]):
            cells = [f"``{c}``" if i and j in (0, 3) else str(c) for j, c in enumerate(row)]
            out += [f"   * - {cells[0]}", *(f"     - {c}" for c in cells[1:])]
        return "\n".join(out)
    lines = ["| " + " | ".join(head) + " |", "|---|---|---|---|---|"]
    lines += [f"| `{n}` | {g} | {t} | {_cell(d)} | {_cell(h)} |" for n, g, t, d, h in rows]
    return "\n".join(lines)


def components_table() -> str:
    """The Markdown table of the roles and their components, with the parameters each reads."""
    rows = ["| role | component | what it does | reads |", "|---|---|---|---|"]
    for r in _ROLES:
        comps = list(components(r.name).values())
        if r.name == "planner":
            comps.insert(0, _SOLVER_PLANNER)
        for c in comps:
            reads = ", ".join(f"`{n}`" for n in c.reads()) or "-"
            rows.append(f"| {r.name} | `{c.name}` | {_cell(c.summary)} | {reads} |")
    return "\n".join(rows)
