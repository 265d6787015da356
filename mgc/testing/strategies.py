"""The strategies of :mod:`mgc.testing` (see its docstring)."""

from __future__ import annotations

import math
import numbers
from typing import Any

from hypothesis import strategies as st
from hypothesis.errors import InvalidArgument
from hypothesis.strategies import SearchStrategy

from mgc.errors import InvalidArgumentError, InvalidInstanceError
from mgc.generators.registry import generate, get_kind
from mgc.instance import Instance

__all__ = ["instances", "assignments", "instance_and_assignment", "qualities", "generated",
           "InvalidStrategyArgument"]


class InvalidStrategyArgument(InvalidArgumentError, InvalidArgument):
    """A bad argument to an :mod:`mgc.testing` strategy (raised when the strategy is built)."""


def _fail(field: str, value: Any, reason: str) -> InvalidStrategyArgument:
    return InvalidStrategyArgument(field, value, reason)


def _is_int(value: Any) -> bool:
    return isinstance(value, numbers.Integral) and not isinstance(value, bool)


def _range(name: str, value: Any, minimum: int) -> tuple[int, int]:
    """An int or an inclusive ``(lo, hi)`` pair, both >= minimum and lo <= hi."""
    if _is_int(value):
        lo = hi = int(value)
    elif isinstance(value, (tuple, list)) and len(value) == 2 and all(_is_int(v) for v in value):
        lo, hi = int(value[0]), int(value[1])
    else:
        raise _fail(name, value, "must be an integer or an inclusive (min, max) pair of integers")
    if lo < minimum:
        raise _fail(name, value, f"the minimum must be >= {minimum}")
    if lo > hi:
        raise _fail(name, value, "the minimum must not exceed the maximum")
    return lo, hi


def _finite_positive(name: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise _fail(name, value, "must be a number")
    value = float(value)
    if not math.isfinite(value) or value <= 0:
        raise _fail(name, value, "must be finite and > 0")
    return value


def qualities(*, max_quality: float = 4.0, exact_ties: bool = True) -> SearchStrategy[float]:
    """Quality values in ``[0, max_quality]``, finite, no subnormals.

    With ``exact_ties`` (the default) most values come from a small pool -- 1, 0.5, 0, 2 and
    ``max_quality`` (those not above it) -- so equal marginal gains, the ties that decide
    greedy's tie-breaking, are frequent and exact; the rest are arbitrary floats. Shrinks
    towards 1.0 (or ``max_quality`` if it is below 1).
    """
    max_quality = _finite_positive("max_quality", max_quality)
    if not isinstance(exact_ties, bool):
        raise _fail("exact_ties", exact_ties, "must be true or false")
    floats = st.floats(min_value=0.0, max_value=max_quality, allow_nan=False,
                       allow_infinity=False, allow_subnormal=False)
    if not exact_ties:
        return floats
    pool = []
    for v in (1.0, 0.5, 0.0, 2.0, max_quality):
        if v <= max_quality and v not in pool:
            pool.append(v)
    if max_quality < 1.0:
        pool.remove(max_quality)
        pool.insert(0, max_quality)
    return st.one_of(st.sampled_from(pool), floats)


def instances(
    *,
    robots: Any = (1, 4),
    trajectories: Any = (1, 3),
    targets: Any = (0, 6),
    weighted: bool | None = True,
    max_quality: float = 4.0,
    density: float = 1.0,
    quality: SearchStrategy[float] | None = None,
) -> SearchStrategy[Instance]:
    """Strategy for :class:`mgc.Instance` objects.

    Parameters
    ----------
    robots, trajectories, targets : int or (min, max)
        Number of robots (>= 1), of trajectories of each robot (>= 1, drawn per robot) and of
        targets (>= 0); inclusive ranges.
    weighted : bool or None
        True: qualities from ``quality`` (default :func:`qualities`, which includes 0 and
        many exact ties); False: every covered target has quality 1 (unweighted MGC); None:
        either, drawn.
    max_quality : float > 0
        Largest quality of the default ``quality`` strategy.
    density : float in (0, 1]
        A trajectory covers at most ``ceil(density * n)`` targets (which ones, and how many,
        is drawn; empty trajectories are always possible).
    quality : strategy or None
        Values for covered targets when weighted (must be finite and >= 0).

    Every instance has ``meta == {"generator": "mgc.testing.instances"}``.
    """
    k_lo, k_hi = _range("robots", robots, 1)
    m_lo, m_hi = _range("trajectories", trajectories, 1)
    n_lo, n_hi = _range("targets", targets, 0)
    if weighted is not None and not isinstance(weighted, bool):
        raise _fail("weighted", weighted, "must be True, False or None")
    max_quality = _finite_positive("max_quality", max_quality)
    if isinstance(density, bool) or not isinstance(density, numbers.Real) \
            or not 0 < float(density) <= 1:
        raise _fail("density", density, "must be a number in (0, 1]")
    density = float(density)
    if quality is None:
        quality = qualities(max_quality=max_quality)
    elif not isinstance(quality, SearchStrategy):
        raise _fail("quality", quality, "must be a hypothesis strategy of numbers")

    @st.composite
    def build(draw: Any) -> Instance:
        n = draw(st.integers(n_lo, n_hi))
        w = weighted if weighted is not None else draw(st.booleans())
        value = quality if w else st.just(1.0)
        limit = math.ceil(density * n)
        covers = (st.dictionaries(st.integers(0, n - 1), value, max_size=limit)
                  if n else st.just({}))
        # Lists (not a drawn count and a loop) so that shrinking can delete any robot or
        # trajectory, not only the last ones.
        robot = st.lists(covers, min_size=m_lo, max_size=m_hi)
        robots_ = draw(st.lists(robot, min_size=k_lo, max_size=k_hi))
        return Instance.from_covers(robots_, n_targets=n,
                                    meta={"generator": "mgc.testing.instances"})

    return build()


def assignments(instance: Instance) -> SearchStrategy[tuple[int, ...]]:
    """Strategy for valid assignments of ``instance``: one trajectory index per robot.

    Shrinks towards every robot taking trajectory 0.
    """
    if not isinstance(instance, Instance):
        raise _fail("instance", instance, "must be an mgc.Instance")
    return st.tuples(*(st.integers(0, int(m) - 1) for m in instance.trajectory_counts))


def instance_and_assignment(**kwargs: Any) -> SearchStrategy[tuple[Instance, tuple[int, ...]]]:
    """Strategy for ``(instance, assignment)`` pairs; keyword arguments as :func:`instances`."""
    return instances(**kwargs).flatmap(lambda inst: assignments(inst).map(lambda a: (inst, a)))


def generated(kind: str, *, seeds: Any = (0, 2**32 - 1), **params: Any) -> SearchStrategy[Instance]:
    """Strategy for instances of a registered generator ``kind`` with a drawn seed.

    ``params`` are the generator's parameters (see ``mgc generate KIND --help``); they are
    checked now, by generating once with the smallest seed.

    >>> from mgc.testing import generated
    >>> strategy = generated("geometric", k=3, m=5, n=10)
    """

    try:
        get_kind(kind)
        lo, hi = _range("seeds", seeds, 0)
        generate(kind, seed=lo, **params)
    except InvalidStrategyArgument:
        raise
    except (InvalidArgumentError, InvalidInstanceError) as exc:
        raise _fail(exc.field, exc.value, exc.reason) from None
    return st.integers(lo, hi).map(lambda s: generate(kind, seed=s, **params))
