"""The registry of generator KINDs used by ``mgc generate`` and :func:`generate`.

Each kind names a generator function and describes its parameters (type, default, help) so
the command line can offer them as options; this module imports only the standard library
(``mgc --help`` stays fast), and the generator is imported when it is first used. The tests
check that every kind's parameters match its function's signature.

>>> from mgc.generators import generate, kinds
>>> kinds()
('random', 'geometric', 'weighted-trap', 'unweighted-trap', 'lp-gap')
>>> generate("lp-gap", k=2, seed=0).n_targets
4
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Any, Callable

from mgc.errors import InvalidArgumentError
from mgc.params import SENSING_QUALITIES, Param, option_help
from mgc.scenes.options import COVERAGE_PARAMS, MOTION_PARAMS, POSITION_PARAMS, M

__all__ = ["Param", "Kind", "KINDS", "kinds", "get_kind", "generate", "option_help",
           "SENSING_QUALITIES", "POSITION_PARAMS"]


@dataclass(frozen=True)
class Kind:
    """A generator kind: its name, function (``"module:function"``), help and parameters."""

    name: str
    target: str
    help: str
    params: tuple[Param, ...]

    @property
    def function(self) -> Callable[..., Any]:
        module, _, attr = self.target.partition(":")
        return getattr(importlib.import_module(module), attr)

    def param(self, name: str) -> Param:
        for p in self.params:
            if p.name == name:
                return p
        raise KeyError(name)


KINDS: dict[str, Kind] = {
    "random": Kind(
        "random", "mgc.generators.random:random_instance",
        "random instance: each (trajectory, target) covered with probability DENSITY",
        (
            Param("k", "int", help="number of robots (>= 1)", required=True),
            Param("m", "int", help="trajectories per robot (>= 1)", required=True),
            Param("n", "int", help="number of targets (>= 0)", required=True),
            Param("density", "float", 0.3, "probability a trajectory covers a target, in [0, 1]"),
            Param("weighted", "bool", True, "random qualities (--no-weighted: all 1)"),
            Param("quality", "str", "uniform", "quality distribution",
                  ("uniform", "integer", "exponential")),
            Param("scale", "float", 1.0, "quality scale: uniform (0, S], integers 1..S, or mean S"),
            Param("variable_m", "bool", False, "robot j gets 1..m trajectories at random"),
            Param("decimals", "int", None, "round qualities to this many decimals", optional=True,
                  default_text="not rounded"),
        ),
    ),
    "geometric": Kind(
        "geometric", "mgc.generators.geometry:geometric",
        "aerial robots over ground targets: footprint coverage, distance-based quality",
        (
            Param("k", "int", help="number of robots (>= 1)", required=True),
            M,
            Param("n", "int", help="number of targets (>= 0)", required=True),
            Param("side", "float", None, "side of the square in metres", optional=True,
                  default_text="sqrt(k * area_per_robot)"),
            Param("area_per_robot", "float", 50.0, "square metres per robot when --side is "
                  "not given (50: the paper's 8 robots on 20 x 20 m)"),
            Param("targets", "str", "uniform", "target layout",
                  ("uniform", "clustered", "near-robots")),
            Param("clusters", "int", None, "number of clusters (targets=clustered)",
                  optional=True, default_text="k // 2"),
            Param("spread", "float", 2.0, "std dev (m) of targets around cluster centres"),
            Param("robots", "str", "uniform", "robot start layout", ("uniform", "grid")),
            *MOTION_PARAMS,
            *COVERAGE_PARAMS,
        ),
    ),
    "weighted-trap": Kind(
        "weighted-trap", "mgc.generators.adversarial:weighted_trap",
        "weighted greedy trap: greedy (1+eps) per gadget, optimum 2",
        (
            Param("eps", "float", 0.1, "the trap's advantage, 0 < eps < 1"),
            Param("robots", "int", 2, "number of robots (>= 2; robots // 2 gadgets)"),
            Param("shuffle", "bool", False, "permute robots, trajectories and targets"),
        ),
    ),
    "unweighted-trap": Kind(
        "unweighted-trap", "mgc.generators.adversarial:unweighted_trap",
        "unweighted greedy trap: greedy n+1 per gadget, optimum 2n",
        (
            Param("n", "int", 3, "targets per set (>= 1)"),
            Param("robots", "int", 2, "number of robots (>= 2; robots // 2 gadgets)"),
            Param("shuffle", "bool", False, "permute robots, trajectories and targets"),
        ),
    ),
    "lp-gap": Kind(
        "lp-gap", "mgc.generators.adversarial:lp_gap",
        "LP-gap family: LP k^k, optimum k^k - (k-1)^k",
        (
            Param("k", "int", 3, "robots and trajectories per robot (1..7)"),
            Param("shuffle", "bool", False, "permute robots, trajectories and targets"),
        ),
    ),
}


def kinds() -> tuple[str, ...]:
    """The registered generator kinds."""
    return tuple(KINDS)


def get_kind(kind: str) -> Kind:
    """The :class:`Kind` named ``kind``; an unknown name is an error listing the known ones."""
    try:
        return KINDS[kind]
    except (KeyError, TypeError):
        raise InvalidArgumentError(
            "kind", kind, f"unknown generator kind; known: {', '.join(KINDS)}") from None


def generate(kind: str, *, seed: Any = None, **params: Any) -> Any:
    """Run the generator ``kind`` with ``params`` and ``seed`` (an int, Generator or None).

    Unknown parameter names are an error naming the kind and its parameters.
    """
    spec = get_kind(kind)
    known = {p.name for p in spec.params} | {"name"}
    for key in params:
        if key not in known:

            raise InvalidArgumentError(
                key, params[key],
                f"not a parameter of {kind!r} (its parameters: {', '.join(p.name for p in spec.params)})")
    missing = [p.name for p in spec.params if p.required and p.name not in params]
    if missing:

        raise InvalidArgumentError(missing[0], None, f"required by generator {kind!r}")
    return spec.function(**params, rng=seed)
