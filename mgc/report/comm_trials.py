"""The trial task of the Communication section (:mod:`mgc.report.communication`), in a module of
its own: a study job's key includes the code fingerprint of its task's module and what it
imports (:mod:`mgc.studies.fingerprint`), so the section's text and analysis can change without
recomputing its trials; only the simulator and this record do.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from mgc.sim.config import SimulationConfig
from mgc.sim.simulation import simulate

__all__ = ["comm_task", "SCALARS"]

#: Per-trial scalars of :func:`comm_task` kept in the trial table.
SCALARS = ("mean_tracked", "mean_quality", "planner_ms_per_round", "messages_per_robot",
           "comm_rounds", "alpha", "guarantee", "realised_guarantee", "views_agree",
           "robot_ms", "edges", "wall_seconds")


def comm_task(params: Mapping[str, Any]) -> dict[str, Any]:
    """The study task of one trial of the configuration ``params``: its summary's tracked,
    quality and seconds, the planner's milliseconds per round and, for a decentralised
    planner, the means per round of the messages per robot, the communication rounds used,
    the guarantee's graph parameter ``alpha`` and ratio ``1 / (1 + alpha)`` (over the rounds
    that state one: none is proven when the robots' own views of the round disagree), the
    run's realised guarantee, the share of rounds whose views agree, the planning
    milliseconds per robot and the network's edges (None for a central planner)."""
    cfg = SimulationConfig.from_dict(params)
    res = simulate(cfg)
    s = res.summary
    rec: dict[str, Any] = {"mean_tracked": float(s["mean_tracked"]),
                           "mean_quality": float(s["mean_quality"]),
                           "planner_ms_per_round": 1e3 * float(s["planner_seconds"]) / cfg.rounds,
                           "wall_seconds": float(s["wall_seconds"]),
                           "footprint_radius": float(res.description["footprint_radius"])}
    stats = [r.get("planner_stats") for r in res.rounds]
    central = not all(stats)

    def mean(key: str, scale: float = 1.0) -> float | None:
        if central:
            return None
        vals = [st[key] for st in stats if st.get(key) is not None]  # type: ignore[union-attr]
        return scale * float(np.mean(vals)) if vals else None

    rec.update({"messages_per_robot": mean("messages", 1.0 / cfg.robots),
                "comm_rounds": mean("rounds"), "alpha": mean("alpha"),
                "guarantee": mean("guarantee"), "realised_guarantee": mean("realised_guarantee"),
                "robot_ms": mean("robot_seconds_mean", 1e3), "edges": mean("edges"),
                "views_agree": None if central else float(np.mean([bool(st["views_agree"])
                                                                   for st in stats]))})
    return rec
