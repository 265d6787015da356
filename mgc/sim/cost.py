"""What a trial costs, estimated before any work: memory, work, trace size.

A trial's size is set by a handful of numbers -- robots ``k``, targets ``n``, rounds ``R``,
sensing steps per round ``S = round_seconds x sensing_rate``, candidates per robot ``m`` --
and :func:`estimate` turns them into what the loop of :mod:`mgc.sim.simulation` will hold
and do, term by term (bytes of float64 arrays; ``N = R S + 1`` sensing steps):

* per step of the trial: the metrics' series, ``64 N``;
* per target: its state and its filter, ``8 (3 window + 22) n``; per round the true and
  predicted positions at the S instants and their temporaries, ``64 S n``;
* per robot: its candidates' paths over the round, ``72 k m S``;
* the round's (candidate, target) pairs, ``P = k m L`` with ``L`` the targets a robot can
  meet in a round at the start square's density, ``80 P`` (the instance and its
  bookkeeping), plus the fixed blocks of :meth:`~mgc.sim.sensors.Sensor.pair_qualities`;
* recorded paths (figures, animations): ``N (96 k + 18 n)`` (the camera's corners included);
* the interpreter and its libraries, :data:`BASE_BYTES`.

**Work** is counted in entity-steps: every sensing step moves, senses and estimates each
robot and target, ``N (k + n)``, and every round scores its pairs at the S instants,
``R P S``; the loop does 4 to 9 million a second on one core (10,000 and 1000 robots,
``benchmarks/results/sim_scale.md``). **The trace** holds about 170 bytes per robot (with
the camera's corners) and 55 per target at each step.

:func:`check` refuses, with one :class:`~mgc.errors.InvalidArgumentError` naming the
parameter that makes the trial too large (the one whose default would shrink the estimate
most), the estimate and the limit: memory above :func:`mgc.instance.memory_budget_bytes`
(``MGC_MAX_BYTES`` changes it), work above :data:`WORK_LIMIT` unless forced, a trace larger
than the free space of its folder.
"""

from __future__ import annotations

import math
import os
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mgc.instance import memory_budget_bytes
from mgc.sim import registry
from mgc.validation import check_budget

__all__ = ["Cost", "estimate", "check", "WORK_LIMIT", "SIZE_PARAMETERS", "BASE_BYTES"]

#: Entity-steps a trial may take unless forced (about 40 minutes at 4 million a second).
WORK_LIMIT = 1e10

#: The parameters that set a trial's size, in the order :func:`check` blames them.
SIZE_PARAMETERS = ("targets", "robots", "rounds", "sensing_rate", "round_seconds")

#: Bytes of the pair blocks :meth:`mgc.sim.sensors.Sensor.pair_qualities` holds at once.
_PAIR_BLOCK_BYTES = 2**17 * 120

#: Bytes of the interpreter, numpy, scipy and numba a trial's process holds anyway.
BASE_BYTES = 200 * 2**20


@dataclass(frozen=True)
class Cost:
    """An estimate of a trial (module docstring): ``memory`` bytes at the peak, ``work`` in
    entity-steps, ``trace`` bytes (0 without a trace), ``steps`` of sensing."""

    memory: float
    work: float
    trace: float
    steps: float


def _size(values: dict[str, Any], m: int, reach_area: float, start_area: float,
          window: int, record: bool, trace: bool) -> Cost:
    k, n, R = float(values["robots"]), float(values["targets"]), float(values["rounds"])
    S = max(1.0, float(values["round_seconds"]) * float(values["sensing_rate"]))
    N = R * S + 1.0
    local = min(n, n * reach_area / max(start_area, reach_area, 1e-300))
    pairs = k * m * local
    memory = (BASE_BYTES + 64 * N + 8 * (3 * window + 22) * n + 64 * S * n + 72 * k * m * S
              + 80 * pairs + _PAIR_BLOCK_BYTES)
    if record:
        memory += N * (96 * k + 18 * n)
    work = N * (k + n) + R * pairs * S
    return Cost(memory, work, N * (170 * k + 55 * n) if trace else 0.0, N)


def estimate(config: Any, parts: Any, *, record_paths: bool = False,
             trace: bool = False) -> Cost:
    """The :class:`Cost` of the trial of ``config`` (a checked
    :class:`~mgc.sim.config.SimulationConfig`) with its ``parts``
    (:class:`~mgc.sim.config.Components`), recording its paths and writing a trace or not.
    Pure arithmetic on the sizes: nothing is built."""
    values = {name: getattr(config, name) for name in SIZE_PARAMETERS}
    return _estimate(values, config, parts, record_paths, trace)


def _estimate(values: dict[str, Any], config: Any, parts: Any, record: bool,
              trace: bool) -> Cost:
    prims = parts.primitives
    seconds = float(values["round_seconds"])
    radius = float(parts.sensor.radius(config.highest))
    reach = seconds * (prims.horizontal_speed + config.max_target_speed) + radius
    lo, hi = parts.world.start_square
    side = float(max(hi - lo))
    window = int(getattr(parts.estimator, "window", 5))
    return _size(values, prims.m, math.pi * reach * reach, side * side, window, record, trace)


def _culprit(config: Any, parts: Any, record: bool, trace: bool, what: str) -> str:
    """The size parameter whose default shrinks ``what`` of the estimate most."""

    values = {name: getattr(config, name) for name in SIZE_PARAMETERS}
    best, name = math.inf, SIZE_PARAMETERS[0]
    for p in SIZE_PARAMETERS:
        trial = dict(values, **{p: registry.parameter(p).default})
        got = getattr(_estimate(trial, config, parts, record, trace), what)
        if got < best:
            best, name = got, p
    return name


def check(config: Any, parts: Any, *, record_paths: bool = False,
          trace: str | os.PathLike[str] | None = None, force: bool = False) -> Cost:
    """The trial's :class:`Cost`, or an :class:`~mgc.errors.InvalidArgumentError`
    (:func:`mgc.validation.check_budget`'s, module docstring) before any work: memory beyond the budget, work beyond :data:`WORK_LIMIT`
    (unless ``force``), a ``trace`` larger than its folder's free space."""
    cost = estimate(config, parts, record_paths=record_paths, trace=trace is not None)
    budget = memory_budget_bytes()
    if cost.memory > budget:
        name = _culprit(config, parts, record_paths, trace is not None, "memory")
        check_budget(name, getattr(config, name), need=cost.memory, limit=budget,
                     what="memory" + (" with the recorded paths of a figure or animation"
                                      if record_paths else ""),
                     override="set MGC_MAX_BYTES to change the limit")
    if cost.work > WORK_LIMIT and not force:
        name = _culprit(config, parts, record_paths, trace is not None, "work")
        check_budget(name, getattr(config, name), need=cost.work, limit=WORK_LIMIT,
                     what="work", unit="entity-steps", override="give --force to run it anyway")
    if trace is not None:
        folder = Path(trace).parent if str(Path(trace).parent) else Path(".")
        try:
            free = shutil.disk_usage(folder).free
        except OSError:
            free = math.inf
        check_budget("--trace", os.fspath(trace), need=cost.trace, limit=free,
                     what="disk space in its folder")
    return cost
