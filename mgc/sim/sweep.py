"""Sweeps: grids of simulated trials on the study runner (:mod:`mgc.studies`), behind
``mgc sweep CONFIG``.

A sweep file is TOML (``.toml``) or JSON (``.json``)::

    trials = 20          # trials per grid point: seeds seed, seed + 1, ..., seed + trials - 1
    seed = 0             # the first seed (default 0)
    [base]               # parameters shared by every trial (SimulationConfig names)
    rounds = 50
    [grid]               # lists; the sweep is their Cartesian product
    robots = [1, 2, 4, 8]
    max_target_speed = [0.25, 1.0]
    planner = ["greedy", "ilp"]

Every trial is a :class:`~mgc.studies.Job` of the task ``"simulate"``
(:func:`simulate_task`) whose input is the trial's full configuration, so the store key is
the configuration itself plus :func:`simulator_version` -- mgc's version and a fingerprint of
the ``mgc/sim`` sources: a changed simulator recomputes, an unchanged one answers from the
store. Trial ``t`` of every grid point uses the same seed, so the target paths are shared
across planners and team sizes (common random numbers, :mod:`mgc.sim.simulation`) and
differences between grid points are paired.

Every configuration is checked before anything runs; an error names the file, the
parameter and the value (:class:`~mgc.errors.InvalidArgumentError`). So are the sizes: the
number of trials (grid points x ``trials``) is counted before the grid is expanded (at most
:data:`MAX_TRIALS`; never more than the memory budget holds, :data:`TRIAL_BYTES` each),
each point's trial against the memory budget and the work limit of
:mod:`mgc.sim.cost`, and the whole sweep's work against :data:`SWEEP_WORK_LIMIT` (the
counts and the work unless ``force``). Two grid points that are the same trial (a value
listed twice, ``1`` and ``1.0``) are refused: they would count one experiment several times
and fake its statistics (``trials`` gives repeats, each with its own seed).
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from mgc import __version__, tolerances
from mgc.errors import InvalidArgumentError
from mgc.files import read_config
from mgc.instance import memory_budget_bytes
from mgc.sim import cost, registry
from mgc.sim.config import SimulationConfig
from mgc.sim.simulation import simulate
from mgc.studies.jobs import Job
from mgc.studies.runner import run_jobs
from mgc.validation import check_budget, check_distinct, check_int

__all__ = ["Sweep", "read_parameters", "simulator_version", "simulate_task", "check_trial",
           "MAX_TRIALS", "SWEEP_WORK_LIMIT", "TRIAL_BYTES", "trial_jobs",
           "run_sweep", "SweepReport", "tidy_rows", "aggregate", "mean_ci", "positive_ci",
           "ROUND_SERIES"]

#: Per-round series kept in each trial's record (``<name>_by_round``).
ROUND_SERIES = ("tracked", "held", "quality", "planned_objective", "realised_objective",
                "planner_seconds", "views_per_target", "nearest_robot_distance", "reacquired")


#: Trials a sweep may have unless forced.
MAX_TRIALS = 100_000

#: Entity-steps of work a whole sweep may take unless forced (:mod:`mgc.sim.cost`).
SWEEP_WORK_LIMIT = 1e12

#: Bytes a sweep holds per trial (its configuration, job, stored row and tidy row).
TRIAL_BYTES = 16 * 1024

#: Modules of ``mgc/sim`` that :func:`simulator_version` leaves out: they analyse trials and
#: compute none.
_NOT_SIMULATOR = frozenset({"study.py"})


def read_parameters(path: str | os.PathLike[str]) -> dict[str, Any]:
    """A TOML (``.toml``) or JSON (``.json``) file of parameters as a dict, read by
    :func:`mgc.files.read_config` (a regular file of at most 1 MiB, nested at most 100
    levels: a FIFO, ``/dev/zero`` or a 100,000-deep document is one error, never a hang, a
    full memory or a RecursionError); one-line errors naming the file."""
    suffix = Path(path).suffix.lower()
    if suffix not in (".toml", ".json"):
        raise InvalidArgumentError("config", os.fspath(path), "must be a .toml or .json file")
    return read_config(path)  # FileNotFoundError propagates as such


#: Source folders of the simulator besides ``mgc/sim``: the motion primitives it flies.
_ALSO_SIMULATOR = ("motion",)


def simulator_version() -> str:
    """``"<mgc version>+sim.<16 hex digits>"``: the SHA-256 of the ``mgc/sim`` and
    ``mgc/motion`` sources (the simulator's; not :mod:`mgc.sim.study`, the analysis drawn
    from the trials)."""

    h = hashlib.sha256()
    folder = Path(__file__).resolve().parent
    files = [f for f in sorted(folder.glob("*.py")) if f.name not in _NOT_SIMULATOR]
    for extra in _ALSO_SIMULATOR:
        files += sorted((folder.parent / extra).glob("*.py"))
    for f in files:
        name = f.name if f.parent == folder else f"{f.parent.name}/{f.name}"
        h.update(name.encode() + b"\0" + f.read_bytes() + b"\0")
    return f"{__version__}+sim.{h.hexdigest()[:16]}"


def simulate_task(params: Mapping[str, Any]) -> dict[str, Any]:
    """The study task ``"simulate"``: one trial of the configuration ``params``.

    The record is the trial's summary (:meth:`mgc.sim.metrics.Metrics.summary`), the
    ``<series>_by_round`` lists of :data:`ROUND_SERIES`, and ``planner_statuses`` (how many
    rounds ended with each status).
    """

    res = simulate(SimulationConfig.from_dict(params))
    record: dict[str, Any] = dict(res.summary)
    for name in ROUND_SERIES:
        record[f"{name}_by_round"] = [r[name] for r in res.rounds]
    statuses: dict[str, int] = {}
    for r in res.rounds:
        statuses[r["planner_status"]] = statuses.get(r["planner_status"], 0) + 1
    record["planner_statuses"] = statuses
    record["footprint_radius"] = res.description["footprint_radius"]
    return record


#: Relative slack of :func:`check_trial`'s comparisons of means (their float rounding).
CHECK_RTOL = tolerances.STORED_RECORD


def check_trial(params: Mapping[str, Any], record: Mapping[str, Any],
                certificate: Any = None) -> str | None:
    """Why a stored ``"simulate"`` ``record`` cannot be the trial of ``params`` (None: it
    can): the invariants every trial holds, checked before a stored row is shown or used
    (:mod:`mgc.studies.checks`; the row's digest says whether it was edited).

    Counts of targets (tracked, held, per round and on average) within ``[0, targets]``;
    qualities, objectives, seconds, re-acquisitions and distances finite and ``>= 0``;
    ``views_per_target`` 0 or within ``[1, robots]``; one entry per round in every series
    and one planner status per round; ``simulated_seconds`` the rounds' duration; the mean
    altitude within the altitude limits; ``mean_tracked`` the mean of the rounds' means and
    ``first``/``last_round_tracked`` the first and last of them.
    """
    cfg = SimulationConfig.from_dict(params)
    n, k, rounds = cfg.targets, cfg.robots, cfg.rounds

    def number(name: str, value: Any, low: float = 0.0, high: float = math.inf) -> str | None:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            return f"{name} = {value!r} is not a number"
        if not (math.isfinite(value) and low - CHECK_RTOL * max(1.0, abs(low)) <= value
                <= high + CHECK_RTOL * max(1.0, abs(high))):
            return f"{name} = {value!r} is outside [{low:g}, {high:g}]"
        return None

    bounds = {"tracked": (0, n), "held": (0, n), "quality": (0, math.inf),
              "planned_objective": (0, math.inf), "realised_objective": (0, math.inf),
              "planner_seconds": (0, math.inf), "views_per_target": (0, max(k, 1)),
              "nearest_robot_distance": (0, math.inf), "reacquired": (0, math.inf)}
    for name in ROUND_SERIES:
        series = record.get(f"{name}_by_round")
        if not isinstance(series, list) or len(series) != rounds:
            return f"{name}_by_round must list {rounds} rounds"
        for r, value in enumerate(series):
            if value is None and name == "nearest_robot_distance" and k == 1:
                continue
            problem = number(f"{name}_by_round[{r}]", value, *bounds[name])
            if problem:
                return problem
            if name == "views_per_target" and 0 < value < 1 - CHECK_RTOL:
                return f"views_per_target_by_round[{r}] = {value!r}: a target in view is " \
                       "in at least one footprint"
    summary = {"mean_tracked": (0, n), "mean_held": (0, n), "mean_quality": (0, math.inf),
               "mean_quality_per_tracked": (0, math.inf), "first_round_tracked": (0, n),
               "last_round_tracked": (0, n), "planner_seconds": (0, math.inf),
               "mean_altitude": (cfg.z_min, cfg.z_max),
               "simulated_seconds": (rounds * cfg.round_seconds, rounds * cfg.round_seconds)}
    for name, (low, high) in summary.items():
        problem = number(name, record.get(name), low, high)
        if problem:
            return problem
    tracked = record["tracked_by_round"]
    mean = sum(tracked) / rounds
    if abs(record["mean_tracked"] - mean) > CHECK_RTOL * max(1.0, mean) * rounds:
        return f"mean_tracked = {record['mean_tracked']!r} is not the mean of the rounds " \
               f"({mean!r})"
    if record["first_round_tracked"] != tracked[0] or record["last_round_tracked"] != tracked[-1]:
        return "first_round_tracked and last_round_tracked are not the first and last rounds"
    statuses = record.get("planner_statuses")
    if not isinstance(statuses, dict) or sum(statuses.values()) != rounds:
        return f"planner_statuses must count {rounds} rounds"
    return None


simulate_task.check = check_trial  # type: ignore[attr-defined]


@dataclass(frozen=True)
class Sweep:
    """A grid of trials (see the module docstring): ``base`` parameters, ``grid`` lists,
    ``trials`` per point from seed ``seed``."""

    base: Mapping[str, Any] = field(default_factory=dict)
    grid: Mapping[str, Sequence[Any]] = field(default_factory=dict)
    trials: int = 1
    seed: int = 0
    source: str | None = None

    @classmethod
    def from_dict(cls, data: Mapping[str, Any], *, source: str | None = None,
                  force: bool = False) -> "Sweep":
        try:
            known = ("trials", "seed", "base", "grid")
            for key in data:
                if key not in known:
                    raise InvalidArgumentError(str(key), data[key],
                                               f"unknown sweep key; known: {', '.join(known)}")
            base = data.get("base", {})
            grid = data.get("grid", {})
            for name, table in (("base", base), ("grid", grid)):
                if not isinstance(table, Mapping):
                    raise InvalidArgumentError(name, table, "must be a table")
            params = SimulationConfig.names()
            for name, table in (("base", base), ("grid", grid)):
                for key in table:
                    if key not in params:
                        raise InvalidArgumentError(f"{name}.{key}", table[key],
                                                   f"unknown parameter; known: {', '.join(params)}")
            if "seed" in base or "seed" in grid:
                raise InvalidArgumentError("seed", base.get("seed", grid.get("seed")),
                                           "set the first seed at the top level (seed = S); "
                                           "each trial gets its own")
            for key, values in grid.items():
                if not isinstance(values, list) or not values:
                    raise InvalidArgumentError(f"grid.{key}", values, "must be a non-empty list")
            trials = check_int("trials", data.get("trials", 1), minimum=1)
            seed = check_int("seed", data.get("seed", 0), minimum=0)
            for key, values in grid.items():
                check_distinct(f"grid.{key}", values)
            count = math.prod(len(v) for v in grid.values()) * trials
            points = count // trials
            shape = " x ".join(str(len(v)) for v in grid.values()) or "1"
            by_grid = points > MAX_TRIALS or trials == 1
            field_name, value = ("grid", f"{shape} points") if by_grid else ("trials", trials)
            if not force:
                check_budget(field_name, value, need=count, limit=MAX_TRIALS, unit="trials",
                             what="work", override="give --force to run them anyway")
            check_budget(field_name, value, need=count * TRIAL_BYTES,
                         limit=memory_budget_bytes(), what="memory for the jobs and rows of "
                         f"{count:.3g} trials")  # never forced
            sweep = cls(dict(base), {k: list(v) for k, v in grid.items()}, trials, seed, source)
            sweep._check(sweep.points(), force)  # every configuration, before any work
            return sweep
        except InvalidArgumentError as exc:
            raise exc.with_source(source) if source and not exc.source else exc

    @classmethod
    def from_file(cls, path: str | os.PathLike[str], *, force: bool = False) -> "Sweep":
        return cls.from_dict(read_parameters(path), source=str(path), force=force)

    def _check(self, points: Sequence[tuple[dict[str, Any], SimulationConfig]],
               force: bool) -> None:
        """Refuse repeated points and sizes beyond the limits (module docstring)."""

        keys = list(self.grid)
        seen: dict[str, dict[str, Any]] = {}
        work = 0.0
        for labels, cfg in points:
            coords = {k: labels[k] for k in keys}
            where = ", ".join(f"{k}={v!r}" for k, v in coords.items())
            if labels["trial"] == 0:
                canonical = _canonical(cfg)
                if canonical in seen:
                    first = seen[canonical]
                    other = ", ".join(f"{k}={v!r}" for k, v in first.items())
                    differ = [k for k in keys if repr(first[k]) != repr(coords[k])]
                    key = differ[0] if differ else next(
                        k for k in keys if [repr(v) for v in self.grid[k]].count(
                            repr(coords[k])) > 1)
                    raise InvalidArgumentError(
                        f"grid.{key}", list(self.grid[key]), f"the grid points {other} and "
                        f"{where} are the same trial: repeated values would count one "
                        "configuration several times and fake its statistics (list each "
                        "value once; trials gives repeats)")
                seen[canonical] = coords
                try:
                    one = cost.check(cfg, cfg.components(), force=force).work
                except InvalidArgumentError as exc:
                    raise InvalidArgumentError(exc.field, exc.value, exc.reason
                                               + (f" (grid point {where})" if where else "")
                                               ) from None
            work += one
        if not force:
            check_budget("trials", self.trials, need=work, limit=SWEEP_WORK_LIMIT,
                         unit="entity-steps", what="work for the whole sweep",
                         override="give --force to run it anyway")

    def points(self) -> list[tuple[dict[str, Any], SimulationConfig]]:
        """``(labels, config)`` for every trial: labels are the grid values, ``trial`` and
        ``seed``; every config checked."""
        keys = list(self.grid)
        out = []
        for values in itertools.product(*(self.grid[k] for k in keys)):
            coords = dict(zip(keys, values))
            for t in range(self.trials):
                seed = self.seed + t
                params = {**self.base, **coords, "seed": seed}
                where = ", ".join(f"{k}={v}" for k, v in coords.items())
                try:
                    cfg = SimulationConfig.from_dict(params)
                except InvalidArgumentError as exc:
                    field_name = f"grid.{exc.field}" if exc.field in coords else (
                        f"base.{exc.field}" if exc.field in self.base else exc.field)
                    raise InvalidArgumentError(
                        field_name, exc.value,
                        exc.reason + (f" (grid point {where})" if where else ""),
                        source=self.source) from None
                out.append(({**coords, "trial": t, "seed": seed}, cfg))
        return out

    def to_dict(self) -> dict[str, Any]:
        return {"trials": self.trials, "seed": self.seed, "base": dict(self.base),
                "grid": {k: list(v) for k, v in self.grid.items()}}


def _canonical(cfg: SimulationConfig) -> str:
    """The trial ``cfg`` describes, seed aside, as text: its parameters with every role's
    component resolved (``robot_motion = None`` is ``"kinematic"`` without ``max_accel``)."""

    values = cfg.values()
    d = {**cfg.to_dict(), "seed": None}
    for role in registry.roles():
        selector = registry.role(role).selector
        if selector is not None:
            d[selector] = registry.selected(role, values)
    return json.dumps(d, sort_keys=True)


def trial_jobs(points: Sequence[tuple[dict[str, Any], SimulationConfig]]) -> list:
    """One ``"simulate"`` :class:`~mgc.studies.Job` per trial, keyed by its full
    configuration and :func:`simulator_version`."""

    version = simulator_version()
    return [Job("simulate", cfg.to_dict(), labels=labels, version=version)
            for labels, cfg in points]


@dataclass
class SweepReport:
    """What :func:`run_sweep` did: tidy ``rows`` (one per trial, in sweep order), the grid's
    ``keys``, the runner's counts (``errors`` includes the ``failed`` trials: their worker or
    the machine failed under them, nothing stored), and the ``problems`` of stored rows
    computed again."""

    rows: list[dict[str, Any]]
    keys: list[str]
    computed: int
    from_store: int
    errors: int
    seconds: float
    problems: list[str] = field(default_factory=list)
    failed: int = 0

    @property
    def recomputed(self) -> int:
        """Stored trials that failed their check (:func:`check_trial`, the row's digest) and
        were computed again."""
        return len(self.problems)


def tidy_rows(outcomes: Sequence[Any]) -> list[dict[str, Any]]:
    """One flat dict per trial: its labels, ``status``, ``error``, ``cached``, then the
    record's fields (lists and tables as JSON text)."""
    rows = []
    for o in outcomes:
        row: dict[str, Any] = dict(o.job.labels)
        row.update({"status": o.row["status"], "error": o.row["error"], "cached": o.cached,
                    "job_seconds": o.row["seconds"]})
        for k, v in (o.record or {}).items():
            row[k] = json.dumps(v, sort_keys=True) if isinstance(v, (list, dict)) else v
        rows.append(row)
    return rows


def run_sweep(sweep: Sweep, *, store: Any, workers: int | None = None,
              scheduler: str | None = None, scheduler_file: str | None = None,
              retry_errors: bool = False, progress: Any = None) -> SweepReport:
    """Run every trial of ``sweep`` through :func:`mgc.studies.run_jobs` (local processes by
    default, a Dask ``scheduler``, or in-process with ``workers=0``), answering finished
    trials from ``store``."""

    jobs = trial_jobs(sweep.points())
    report = run_jobs(jobs, store=store, workers=workers, scheduler=scheduler,
                      scheduler_file=scheduler_file, retry_errors=retry_errors,
                      progress=progress)
    return SweepReport(tidy_rows(report.outcomes), list(sweep.grid), report.computed,
                       report.from_store, report.errors, report.seconds,
                       list(report.problems), report.failed)


def mean_ci(values: Sequence[float], level: float = 0.95) -> tuple[float, float, float]:
    """``(mean, low, high)``: the mean and its Student-t confidence interval (``level``);
    the interval is the mean itself for fewer than two values."""
    import numpy as np

    a = np.asarray(values, dtype=float)
    if a.size == 0:
        return (math.nan, math.nan, math.nan)
    m = float(a.mean())
    if a.size < 2:
        return (m, m, m)
    from scipy.stats import t

    half = float(t.ppf(0.5 + level / 2, a.size - 1) * a.std(ddof=1) / math.sqrt(a.size))
    return (m, m - half, m + half)


def positive_ci(values: Sequence[float], level: float = 0.95) -> tuple[float, float, float]:
    """``(geometric mean, low, high)`` of positive ``values`` (times, costs): the Student-t
    interval (``level``) of the mean of ``log(values)``, mapped back with ``exp``, so
    ``0 < low <= geometric mean <= high`` for any sample -- the normal or t interval of the
    arithmetic mean of three planner times reaches below 0 when one trial is slow (issue 25).
    It is the interval of the median of a log-normal quantity, and on a log axis its bars are
    symmetric.

    Fewer than two values, or all equal: the interval is the value itself. A sample with a
    zero has no geometric mean: then the arithmetic mean and its t interval cut at 0 (the
    interval intersected with the quantity's range keeps its coverage). Negative or
    non-finite values are an :class:`~mgc.errors.InvalidArgumentError`.

    >>> positive_ci([1.0, 1.0, 100.0])[1] > 0
    True
    >>> positive_ci([2.0, 2.0])
    (2.0, 2.0, 2.0)
    """
    import numpy as np

    a = np.asarray(values, dtype=float)
    if a.size == 0:
        return (math.nan, math.nan, math.nan)
    if not np.isfinite(a).all() or (a < 0).any():
        raise InvalidArgumentError("values", values, "must be finite and >= 0 (a positive "
                                   "quantity such as a time)")
    if (a == 0).any():
        m, lo, hi = mean_ci(a, level)
        return (m, max(0.0, lo), hi)
    if (a == a[0]).all():  # exactly the value (exp(log(x)) may differ from x in the last bit)
        return (float(a[0]),) * 3
    g, lo, hi = mean_ci(np.log(a), level)
    return (float(np.exp(g)), float(np.exp(lo)), float(np.exp(hi)))


def aggregate(rows: Sequence[Mapping[str, Any]], keys: Sequence[str],
              metrics: Sequence[str] = ("mean_tracked", "mean_quality", "planner_seconds"),
              level: float = 0.95) -> list[dict[str, Any]]:
    """Per grid point (the values of ``keys``): ``trials`` and, for each metric, ``<metric>``
    (the mean over the successful trials), ``<metric>_low`` and ``<metric>_high`` (the
    ``level`` confidence interval)."""
    groups: dict[tuple, list[Mapping[str, Any]]] = {}
    for r in rows:
        if r.get("status") == "ok":
            groups.setdefault(tuple(r.get(k) for k in keys), []).append(r)
    out = []
    for point, members in groups.items():
        agg: dict[str, Any] = dict(zip(keys, point))
        agg["trials"] = len(members)
        for name in metrics:
            m, lo, hi = mean_ci([float(r[name]) for r in members], level)
            agg[name], agg[f"{name}_low"], agg[f"{name}_high"] = m, lo, hi
        out.append(agg)
    return out
