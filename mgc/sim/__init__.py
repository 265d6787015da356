"""A kinematic drone simulator: robots with downward cameras track moving ground targets, and
any mgc planner chooses their trajectories every round (Section VI of Tokekar, Isler and
Franchi, "Multi-Target Visual Tracking With Aerial Robots", IROS 2014,
doi:10.1109/IROS.2014.6942986).

One small component per role, each behind an abstract base so that parts swap freely (the
Stone Soup design); :class:`Simulation` takes them as objects
(``Simulation(config, sensor=CameraSensor(), planner=SolverPlanner("ilp"))``) or builds them
from a :class:`SimulationConfig` through the registry of component names
(:mod:`~mgc.sim.registry`), from which the config's checks, ``mgc simulate``'s options and
the docs derive:

=============================  ==============================================================
:mod:`~mgc.sim.world`          :class:`World` -- the rectangle with reflecting walls
:mod:`~mgc.sim.targets`        :class:`TargetMotion` -- the paper's model, constant velocity,
                               correlated random walk
:mod:`mgc.motion`              :class:`Primitives` (stay + headings, grid neighbours,
                               altitude steps), shared with the generators and sensing
:mod:`~mgc.sim.robots`         :class:`RobotMotion` (kinematic, acceleration-limited) and the
                               round's feasible candidates
:mod:`~mgc.sim.sensors`        :class:`Sensor` -- disc footprint or the camera's exact one,
                               optional backprojection noise
:mod:`~mgc.sim.estimators`     :class:`Estimator` -- moving average (window 5), Kalman,
                               per-robot tracks (own and neighbours' measurements)
:mod:`~mgc.sim.beliefs`        :class:`Belief` -- where lost targets may be (none: the paper)
:mod:`~mgc.sim.communication`  :class:`Communication` -- who hears whom (complete: the paper;
                               a radio range with drops and latency)
:mod:`~mgc.sim.objectives`     :class:`Objective` -- the round's MGC instance
:mod:`~mgc.sim.planners`       :class:`Planner` -- any :func:`mgc.solve` method (the
                               decentralised ones over the round's network), random, stay
:mod:`~mgc.sim.metrics`        :class:`Metrics`, the trace CSV and the communication CSV
:mod:`~mgc.sim.simulation`     the loop: :func:`simulate`, :class:`Simulation`
:mod:`~mgc.sim.cost`           a trial's memory, work and trace size, checked before work
:mod:`~mgc.sim.plots`          figures and animations of a trial (``--plot``, ``--animate``)
:mod:`~mgc.sim.player`         the self-contained HTML player of a trial
:mod:`~mgc.sim.sweep`          grids of trials on :mod:`mgc.studies` (``mgc sweep``)
=============================  ==============================================================

>>> from mgc.sim import simulate
>>> res = simulate(robots=2, targets=10, rounds=3, seed=0)
>>> len(res.rounds), res.summary["mean_tracked"] <= 10
(3, True)
"""

from __future__ import annotations

from mgc._lazy import lazy_exports

_EXPORTS = {
    "SimulationConfig": "mgc.sim.config",
    "simulate": "mgc.sim.simulation",
    "Simulation": "mgc.sim.simulation",
    "SimulationResult": "mgc.sim.simulation",
    "World": "mgc.sim.world",
    "TargetMotion": "mgc.sim.targets",
    "PaperMotion": "mgc.sim.targets",
    "ConstantVelocity": "mgc.sim.targets",
    "CorrelatedRandomWalk": "mgc.sim.targets",
    "Primitives": "mgc.motion.primitives",
    "Radial": "mgc.motion.primitives",
    "Grid4": "mgc.motion.primitives",
    "AltitudeSteps": "mgc.motion.primitives",
    "RobotMotion": "mgc.sim.robots",
    "Kinematic": "mgc.sim.robots",
    "AccelerationLimited": "mgc.sim.robots",
    "Sensor": "mgc.sim.sensors",
    "DiscSensor": "mgc.sim.sensors",
    "CameraSensor": "mgc.sim.sensors",
    "BackprojectionNoise": "mgc.sim.sensors",
    "Estimator": "mgc.sim.estimators",
    "MovingAverage": "mgc.sim.estimators",
    "KalmanCV": "mgc.sim.estimators",
    "Tracks": "mgc.sim.estimators",
    "PerRobot": "mgc.sim.estimators",
    "Measurements": "mgc.sim.sensors",
    "Belief": "mgc.sim.beliefs",
    "NoBelief": "mgc.sim.beliefs",
    "Communication": "mgc.sim.communication",
    "Complete": "mgc.sim.communication",
    "Range": "mgc.sim.communication",
    "Network": "mgc.sim.communication",
    "Objective": "mgc.sim.objectives",
    "QualityObjective": "mgc.sim.objectives",
    "round_instance": "mgc.sim.objectives",
    "Planner": "mgc.sim.planners",
    "Round": "mgc.sim.planners",
    "Plan": "mgc.sim.planners",
    "SolverPlanner": "mgc.sim.planners",
    "DecentralisedPlanner": "mgc.sim.planners",
    "RandomPlanner": "mgc.sim.planners",
    "StayPlanner": "mgc.sim.planners",
    "Metrics": "mgc.sim.metrics",
    "RoundView": "mgc.sim.simulation",
    "plot_trial": "mgc.sim.plots",
    "plot_round": "mgc.sim.plots",
    "animate": "mgc.sim.plots",
    "write_player": "mgc.sim.player",
    "Component": "mgc.sim.registry",
    "register_component": "mgc.sim.registry",
    "unregister_component": "mgc.sim.registry",
    "registry": "mgc.sim.registry",
}

__all__ = list(_EXPORTS)

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals())

