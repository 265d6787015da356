"""Metrics of a trial, and its trace file.

At every sensing step (:meth:`Metrics.step`), from the *true* positions:

``tracked``
    the number of targets inside some robot's footprint (Fig. 4(a) and 5 of the paper);
``held``
    the number of tracks the estimator holds (targets measured within its timeout);
``altitude``
    the robots' mean altitude (m);
``quality``
    the total quality ``Q(t) = sum_i max_j q_i(r_j, t)`` of Section III, with ``q`` the
    quality kind of the simulation evaluated at that instant (for
    ``"inverse-min-distance"``: one over the robot-target distance, 0 out of view) (1/m);
``views``
    the number of (robot, target) pairs in view: divided by ``tracked``, how many footprints
    an in-view target is in on average (1 when the footprints do not overlap on targets);
``nearest_robot``
    the robots' mean horizontal distance to their nearest teammate (m): how spread out the
    team flies;
``reacquired``
    the targets measured again after their track was lost (seen before, unseen for longer
    than the estimator's timeout: :meth:`~mgc.sim.estimators.Estimator.lost`).

The last three explain *why* one planner tracks more than another (one that spreads the
robots sees fewer targets twice and finds lost ones again).

Per round (:meth:`Metrics.round`): the means of those over the round's sensing steps (the
initial step at t = 0 belongs to no round), ``quality_per_tracked`` (total quality over total
tracked target-steps), ``views_per_target`` (total views over total tracked target-steps),
``nearest_robot_distance`` (None for one robot) and ``reacquired`` (a count), the planned
objective, the planner's bound, status and seconds, and ``realised_objective``: the MGC
objective of the trajectories flown, scored on the targets' true positions;
``planner_stats`` when the planner counted anything else
(:attr:`~mgc.sim.planners.Plan.stats`).

At scale the quality is evaluated for the in-view pairs only
(:meth:`~mgc.sim.sensors.Sensor.pair_qualities`), the same numbers as a robots x targets
block.

:class:`Trace` writes one CSV row per entity per sensing step, columns
``t,kind,id,x,y,z,footprint_radius,in_view`` (``footprint_radius`` empty for targets,
``in_view`` empty for robots), then ``corner0_x,corner0_y, ..., corner3_x,corner3_y``: the
corners of a robot's footprint polygon on the ground, counter-clockwise seen from above, for
a sensor whose footprint is one (the camera's image rectangle,
:meth:`~mgc.sim.sensors.Sensor.footprint`; empty for the disc, whose radius says it all), so
that ``in_view`` can be recomputed from the trace for every sensor. It is streamed to a
temporary file renamed over the target at the end (:func:`mgc.files.open_atomic`).
:class:`LinkTrace` writes the second CSV of a trial, its communication: one row per edge of
the network per sensing step, columns ``t,i,j,i_to_j,j_to_i`` (robots i < j in range; 1 when
that step's message arrived, 0 when it was dropped), the same way.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import numpy as np
from scipy.spatial import cKDTree

from mgc.errors import InvalidArgumentError
from mgc.files import open_atomic
from mgc.sensing.quality import quality_kinds
from mgc.sim.planners import Plan
from mgc.sim.sensors import Measurements, Sensor, level_poses
from mgc.validation import check_choice

__all__ = ["Metrics", "Trace", "LinkTrace", "TRACE_COLUMNS", "TRACE_CORNERS", "LINK_COLUMNS",
           "nearest_teammate"]

#: The footprint polygon's corners (at most four) of the trace, appended after the contract.
TRACE_CORNERS = 4
TRACE_COLUMNS = ("t", "kind", "id", "x", "y", "z", "footprint_radius", "in_view",
                 *(f"corner{c}_{axis}" for c in range(TRACE_CORNERS) for axis in "xy"))
LINK_COLUMNS = ("t", "i", "j", "i_to_j", "j_to_i")


def _mean(a: np.ndarray) -> float:
    return float(a.mean()) if a.size else 0.0


class Metrics:
    """Records a trial (see the module docstring): the quality metric is the kind
    ``quality`` of :mod:`mgc.sensing.quality`, judged by the trial's sensor.
    :meth:`start` sizes it for ``rounds`` rounds of ``steps`` sensing steps (plus step 0)."""

    name = "standard"

    def __init__(self, quality: str = "inverse-min-distance") -> None:
        self.quality_kind = check_choice("quality", quality, quality_kinds())
        self.start(None, rounds=0, steps=0)

    def start(self, sensor: Sensor | None, *, rounds: int, steps: int, robots: int = 0) -> None:
        """Forget everything; record ``rounds`` rounds of ``steps`` steps of ``robots`` robots
        seen by ``sensor``."""
        self.sensor = sensor
        self.steps = steps
        self._robots = robots
        size = rounds * steps + 1
        self.t = np.zeros(size)
        self.tracked = np.zeros(size, dtype=np.int64)
        self.held = np.zeros(size, dtype=np.int64)
        self.quality = np.zeros(size)
        self.altitude = np.zeros(size)
        self.views = np.zeros(size, dtype=np.int64)
        self.nearest_robot = np.zeros(size)
        self.reacquired = np.zeros(size, dtype=np.int64)
        self.rounds: list[dict[str, Any]] = []

    def in_view(self, n: int, i: np.ndarray) -> np.ndarray:
        """The ``(n,)`` mask of targets in view, from the in-view pairs' targets ``i``."""
        mask = np.zeros(n, dtype=bool)
        mask[i] = True
        return mask

    def step(self, index: int, seen: Measurements, targets: np.ndarray, held: int, *,
             reacquired: int = 0) -> None:
        """Record sensing step ``index``: what was ``seen`` (its time, the robots' positions
        ``(k, 3)`` and the in-view pairs), the targets' true positions ``(n, 2)``, the
        number of tracks ``held`` and of targets ``reacquired``."""
        t, robots = seen.t, seen.robots
        j, i = seen.pairs
        n = targets.shape[0]
        mask = self.in_view(n, i)
        seen = np.flatnonzero(mask)
        self.t[index] = t
        self.tracked[index] = seen.size
        self.held[index] = held
        self.altitude[index] = float(robots[:, 2].mean())
        self.views[index] = j.size
        self.nearest_robot[index] = nearest_teammate(robots[:, :2]).mean() \
            if robots.shape[0] > 1 else 0.0
        self.reacquired[index] = reacquired
        if not seen.size:
            return
        q = self.sensor.pair_qualities(self.quality_kind, robots[j][:, None, :],
                                       targets[i][:, None, :],
                                       visible=np.ones((j.size, 1), dtype=bool))
        if q is not None:
            best = np.zeros(n)
            np.maximum.at(best, i, q)
            self.quality[index] = float(best[seen].sum())
        else:
            k = robots.shape[0]
            local = np.cumsum(mask) - 1  # target -> its column among those seen
            visible = np.zeros((k, 1, seen.size), dtype=bool)
            visible[j, 0, local[i]] = True
            q = self.sensor.qualities(self.quality_kind, level_poses(robots)[:, None, :],
                                      targets[seen][None], visible)
            self.quality[index] = float(q.max(axis=0).sum())

    def round(self, r: int, start: float, plan: Plan, realised: float, *,
              candidates: int, planned_targets: int) -> dict[str, Any]:
        """Close round ``r`` (which started at ``start`` s) and return its record."""
        sl = slice(r * self.steps + 1, (r + 1) * self.steps + 1)
        tracked = self.tracked[sl]
        quality = self.quality[sl]
        rec = {
            "round": r, "start": start,
            "tracked": _mean(tracked), "held": _mean(self.held[sl]), "quality": _mean(quality),
            "quality_per_tracked": float(quality.sum() / tracked.sum()) if tracked.sum() else 0.0,
            "planned_objective": plan.objective, "planned_bound": plan.bound,
            "planner_status": plan.status, "planner_seconds": plan.seconds,
            "realised_objective": realised, "candidates": candidates,
            "planned_targets": planned_targets,
            **self._explain(sl),
        }
        if plan.stats:
            rec["planner_stats"] = dict(plan.stats)
        self.rounds.append(rec)
        return rec

    def _explain(self, sl: slice) -> dict[str, Any]:
        """Views per tracked target, the nearest-teammate distance (None for one robot) and
        the targets re-acquired over the steps ``sl``."""
        tracked = int(self.tracked[sl].sum())
        spread = self.sensor is not None and self._robots > 1
        return {"views_per_target": float(self.views[sl].sum() / tracked) if tracked else 0.0,
                "nearest_robot_distance": _mean(self.nearest_robot[sl]) if spread else None,
                "reacquired": int(self.reacquired[sl].sum())}

    def describe(self) -> dict:
        return {"model": self.name, "quality": self.quality_kind}

    def summary(self, *, wall_seconds: float) -> dict[str, Any]:
        """Means over every sensing step of every round, and the timings."""
        sl = slice(1, None)
        tracked, quality = self.tracked[sl], self.quality[sl]
        return {
            "mean_tracked": _mean(tracked), "mean_held": _mean(self.held[sl]),
            "mean_quality": _mean(quality),
            "mean_quality_per_tracked": float(quality.sum() / tracked.sum()) if tracked.sum() else 0.0,
            "first_round_tracked": self.rounds[0]["tracked"] if self.rounds else 0.0,
            "last_round_tracked": self.rounds[-1]["tracked"] if self.rounds else 0.0,
            "mean_planned_objective": _mean(np.array([r["planned_objective"] for r in self.rounds])),
            "mean_realised_objective": _mean(np.array([r["realised_objective"] for r in self.rounds])),
            "mean_altitude": _mean(self.altitude[sl]),
            **{f"mean_{key}" if key != "reacquired" else key: value
               for key, value in self._explain(sl).items()},
            "simulated_seconds": float(self.t[-1]),
            "wall_seconds": wall_seconds,
            "planner_seconds": float(sum(r["planner_seconds"] for r in self.rounds)),
        }


def nearest_teammate(xy: np.ndarray) -> np.ndarray:
    """Each of ``k >= 2`` points' ``(k, 2)`` distance to the nearest other one (a k-d tree
    beyond 256 points)."""
    if xy.shape[0] <= 256:
        d = np.linalg.norm(xy[:, None] - xy[None], axis=-1)
        np.fill_diagonal(d, np.inf)
        return d.min(axis=1)
    return cKDTree(xy).query(xy, k=2)[0][:, 1]


class Trace:
    """The trace CSV (see the module docstring); use as a context manager. Written through
    :func:`mgc.files.open_atomic`: the old file stays until the trace is complete, a failed
    or interrupted run leaves no partial file (its temporary is removed, or swept by the next
    write after a SIGKILL), and a symlink is written through, not replaced."""

    columns = TRACE_COLUMNS

    def __init__(self, path: str | os.PathLike[str]) -> None:
        self.path = Path(path)
        self._writer: Any = None
        self._fh: Any = None

    def __enter__(self) -> "Trace":
        self._writer = open_atomic(self.path)
        self._fh = self._writer.__enter__()
        self._fh.write((",".join(self.columns) + "\n").encode())
        return self

    def __exit__(self, *exc: Any) -> Any:
        writer, self._writer, self._fh = self._writer, None, None
        return writer.__exit__(*exc)

    def write(self, t: float, robots: np.ndarray, radii: np.ndarray, targets: np.ndarray,
              in_view: np.ndarray, corners: np.ndarray | None = None) -> None:
        """One sensing step: robots ``(k, 3)`` with their footprint ``radii`` ``(k,)`` and
        polygon ``corners`` ``(k, V, 2)`` (None: a disc), targets ``(n, 2)`` and whether each
        is ``in_view`` ``(n,)``."""
        k, n = robots.shape[0], targets.shape[0]
        blank = "," * (2 * TRACE_CORNERS)
        if k:
            cols = [np.full(k, t), np.arange(k), robots, radii]
            fmt = "%.10g,robot,%d,%.10g,%.10g,%.10g,%.10g,"
            if corners is not None:
                v = corners.shape[1]
                if v > TRACE_CORNERS:
                    raise InvalidArgumentError("corners", v, f"the trace holds at most "
                                               f"{TRACE_CORNERS} corners")
                cols.append(corners.reshape(k, 2 * v))
                fmt += ",%.10g" * (2 * v) + "," * (2 * (TRACE_CORNERS - v))
            else:
                fmt += blank
            self._rows(np.column_stack(cols), fmt)
        if n:
            rows = np.column_stack([np.full(n, t), np.arange(n), targets, in_view])
            self._rows(rows, "%.10g,target,%d,%.10g,%.10g,0,,%d" + blank)

    def _rows(self, rows: np.ndarray, fmt: str) -> None:
        # One formatting of the whole block (np.savetxt formats row by row, 10x slower).
        self._fh.write((((fmt + "\n") * rows.shape[0]) % tuple(rows.ravel().tolist())).encode())


class LinkTrace(Trace):
    """The communication CSV (see the module docstring); use as a context manager (written
    the way :class:`Trace` is)."""

    columns = LINK_COLUMNS

    def write_network(self, t: float, network: Any) -> None:
        """One row per edge of ``network`` (a :class:`~mgc.sim.communication.Network`)."""
        e = network.pairs()
        if not e.shape[0]:
            return
        d = np.ones((e.shape[0], 2), dtype=np.int64) if network.delivered is None \
            else network.delivered.astype(np.int64)
        self._rows(np.column_stack([np.full(e.shape[0], t), e, d]), "%.10g,%d,%d,%d,%d")
