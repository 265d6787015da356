"""Robots: kinematic point robots and the candidate trajectories they choose from each round.

The candidate moves are the :mod:`mgc.motion` primitives (constant velocity commands with
names): :class:`~mgc.motion.Radial` (stay plus ``headings`` directions at ``speed``, the 9
candidates of the paper's Section VI at 0.5 m/s), :class:`~mgc.motion.Grid4` (stay plus the
4 grid neighbours, Section VII-B) and :class:`~mgc.motion.AltitudeSteps` (every base command
combined with each vertical rate, for the altitude trade-off) -- the same the geometric
generator and the sensing trade-off use.

A :class:`RobotMotion` turns a command into the positions at the round's sensing instants:
:class:`Kinematic` (the velocity is the command at once, straight lines) or
:class:`AccelerationLimited` (the velocity turns towards the command at most ``max_accel``
m/s^2, a less ideal drone), and says how far a robot travels before it is at rest when it
brakes (:meth:`RobotMotion.stopping`, the command "stay").

:func:`candidates` evaluates every command for every robot and keeps a candidate only when
it is *feasible over the whole round and after it*: every position of the round inside the
world and the altitude limits, and the point where the robot would come to rest if it
braked at the end of the round inside them too. So a robot never commits to a move it
cannot stop from before a wall or an altitude bound, "stay" (braking, for a robot that
cannot stop at once) is feasible in every round that starts from a feasible state
(braking runs along a straight line to the same rest point, inside a convex box), and the
motion model's limits -- the acceleration limit included -- hold at every sensing step
from the robots' start at rest. Nothing is clipped.
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from mgc._moved import moved
from mgc.errors import InvalidArgumentError
from mgc.motion import primitives as _primitives  # a module: its names moved here
from mgc.motion.primitives import straight_paths
from mgc.sim.world import World
from mgc.validation import check_float

__all__ = ["RobotState", "RobotMotion", "Kinematic", "AccelerationLimited", "Candidates",
           "candidates", "FEASIBILITY_TOL", "STAY_SLACK", "STOP_BLOCK", "STOP_STEPS"]


def _primitives_by_name() -> dict:
    """the mgc.sim.registry components of role 'primitives' (their names)"""
    return {"radial": _primitives.Radial, "grid4": _primitives.Grid4}


#: Names that moved to :mod:`mgc.motion` (the primitives) and :mod:`mgc.sim.registry`.
__getattr__ = moved(__name__, {
    "Primitives": "mgc.motion.primitives:Primitives",
    "Radial": "mgc.motion.primitives:Radial",
    "Grid4": "mgc.motion.primitives:Grid4",
    "AltitudeSteps": "mgc.motion.primitives:AltitudeSteps",
    "PRIMITIVES": _primitives_by_name,
})


@dataclass(frozen=True, eq=False)
class RobotState:
    """Robots at one instant: ``positions`` and ``velocities`` ``(k, 3)`` (m, m/s)."""

    positions: np.ndarray
    velocities: np.ndarray

    @classmethod
    def at_rest(cls, xy: np.ndarray, altitude: float) -> "RobotState":
        """Robots at ground positions ``xy`` ``(k, 2)`` and ``altitude`` (m), not moving."""
        k = xy.shape[0]
        return cls(np.column_stack([xy, np.full(k, altitude)]), np.zeros((k, 3)))

    @property
    def k(self) -> int:
        return self.positions.shape[0]


class RobotMotion(ABC):
    """How a robot follows a constant velocity command over a round."""

    name: str = ""

    @abstractmethod
    def paths(self, state: RobotState, commands: np.ndarray, dt: float, steps: int
              ) -> tuple[np.ndarray, np.ndarray]:
        """Positions ``(k, m, steps, 3)`` at ``dt, 2 dt, ..., steps dt`` after ``state`` for
        each robot and command ``(m, 3)``, and the velocities ``(k, m, 3)`` at the end."""

    def stopping(self, velocities: np.ndarray, dt: float) -> np.ndarray:
        """The displacement ``(..., 3)`` a robot flying at ``velocities`` ``(..., 3)`` covers
        until it is at rest under the zero command ("stay"), sampled every ``dt`` s: its
        braking distance, as a vector.

        This default rolls the zero command forward with :meth:`paths` (in blocks of
        :data:`STOP_BLOCK` steps, at most :data:`STOP_STEPS`) until every velocity is
        exactly 0; a model that knows its braking distance in closed form overrides it.
        """
        v = np.asarray(velocities, dtype=float)
        flat = v.reshape(-1, 3)
        state = RobotState(np.zeros_like(flat), flat.copy())
        zero = np.zeros((1, 3))
        moved = np.zeros_like(flat)
        for _ in range(0, STOP_STEPS, STOP_BLOCK):
            if not state.velocities.any():
                return moved.reshape(v.shape)
            pos, vel = self.paths(state, zero, dt, STOP_BLOCK)
            moved = moved + pos[:, 0, -1]
            state = RobotState(np.zeros_like(flat), vel[:, 0])
        if state.velocities.any():
            raise InvalidArgumentError("robot_motion", self.name, f"does not come to rest "
                                       f"within {STOP_STEPS} steps of the zero command")
        return moved.reshape(v.shape)

    def describe(self) -> dict:
        return {"model": self.name}


#: Steps per block, and at most, of :meth:`RobotMotion.stopping`'s roll-out.
STOP_BLOCK = 64
STOP_STEPS = 1 << 16


class Kinematic(RobotMotion):
    """An ideal point robot: it flies the command from the first instant (straight lines)."""

    name = "kinematic"

    def paths(self, state, commands, dt, steps):
        pos = straight_paths(state.positions, commands, dt * np.arange(1, steps + 1))
        vel = np.broadcast_to(commands[None], (state.k,) + commands.shape).copy()
        return pos, vel

    def stopping(self, velocities, dt):
        return np.zeros(np.shape(velocities))  # it stops at once


class AccelerationLimited(RobotMotion):
    """The velocity moves towards the command by at most ``max_accel * dt`` per step (m/s^2,
    a vector limit on the 3-D velocity); positions integrate the new velocity (semi-implicit
    Euler: ``v_s = v_{s-1} + clip(c - v_{s-1}, max_accel dt)``, ``p_s = p_{s-1} + v_s dt``,
    so the acceleration recomputed from consecutive positions, ``|v_s - v_{s-1}| / dt`` with
    ``v_s = (p_s - p_{s-1}) / dt``, is at most ``max_accel``).

    Braking (the zero command) keeps the direction and takes ``max_accel dt`` off the speed
    each step, so from speed ``s`` the robot covers ``dt (N s - L N (N + 1) / 2)`` with
    ``L = max_accel dt`` and ``N = ceil(s / L) - 1`` steps still moving
    (:meth:`stopping`).
    """

    name = "acceleration-limited"

    def __init__(self, max_accel: float) -> None:
        self.max_accel = check_float("max_accel", max_accel, minimum=0.0, strict_minimum=True)

    def paths(self, state, commands, dt, steps):
        k, m = state.k, commands.shape[0]
        v = np.broadcast_to(state.velocities[:, None, :], (k, m, 3)).copy()
        p = np.broadcast_to(state.positions[:, None, :], (k, m, 3)).copy()
        out = np.empty((k, m, steps, 3))
        limit = self.max_accel * dt
        for s in range(steps):
            dv = commands[None] - v
            norm = np.linalg.norm(dv, axis=-1, keepdims=True)
            v = v + dv * np.minimum(1.0, limit / np.maximum(norm, 1e-300))
            p = p + v * dt
            out[:, :, s] = p
        return out, v

    def stopping(self, velocities, dt):
        v = np.asarray(velocities, dtype=float)
        s = np.linalg.norm(v, axis=-1, keepdims=True)
        L = self.max_accel * dt
        N = np.maximum(np.ceil(s / L) - 1.0, 0.0)
        distance = dt * (N * s - L * N * (N + 1.0) / 2.0)
        return v * np.where(s > 0, distance / np.where(s > 0, s, 1.0), 0.0)

    def describe(self) -> dict:
        return {**super().describe(), "max_accel": self.max_accel}


@dataclass(frozen=True, eq=False)
class Candidates:
    """Every robot's candidate trajectories for one round.

    ``paths`` ``(c, S, 3)`` positions at the round's S sensing instants, ``velocities``
    ``(c, 3)`` at the end, ``offsets`` ``(k + 1,)`` (robot j owns rows
    ``offsets[j]:offsets[j+1]``), ``names`` one per row, ``stay`` ``(k,)`` the index of
    "stay" within each robot's candidates.
    """

    paths: np.ndarray
    velocities: np.ndarray
    offsets: np.ndarray
    names: tuple[str, ...]
    stay: np.ndarray

    @property
    def k(self) -> int:
        return self.offsets.size - 1

    def counts(self) -> np.ndarray:
        return np.diff(self.offsets)


#: Slack (m) of the feasibility tests: positions are compared with the walls and altitude
#: limits within this, and "stay" within :data:`STAY_SLACK` (the rounding of a braking
#: trajectory replayed over several rounds).
FEASIBILITY_TOL = 1e-9
STAY_SLACK = 1e-6


def candidates(state: RobotState, primitives: _primitives.Primitives, motion: RobotMotion,
               world: World, dt: float, steps: int, z_limits: tuple[float, float]
               ) -> Candidates:
    """Every robot's feasible candidates (see the module docstring): the paths of
    ``primitives`` under ``motion`` whose positions at every sensing instant, and whose rest
    point after braking at the end of the round (:meth:`RobotMotion.stopping`), lie inside
    ``world`` and ``z_limits``. "Stay" is always among them; a state from which not even
    braking stays inside (never reached from rest) is an
    :class:`~mgc.errors.InvalidArgumentError` naming the robot."""
    pos, vel = motion.paths(state, primitives.commands, dt, steps)  # (k, m, S, 3), (k, m, 3)
    k, m = pos.shape[:2]
    rest = pos[:, :, -1] + motion.stopping(vel, dt)  # (k, m, 3)

    def inside(tol: float) -> np.ndarray:
        lo, hi = z_limits
        ok = (world.contains(pos[..., :2], tol=tol).all(axis=2)
              & (pos[..., 2] >= lo - tol).all(axis=2) & (pos[..., 2] <= hi + tol).all(axis=2))
        return ok & world.contains(rest[..., :2], tol=tol) & (rest[..., 2] >= lo - tol) \
            & (rest[..., 2] <= hi + tol)

    feasible = inside(FEASIBILITY_TOL)
    stay = primitives.stay
    if not feasible[:, stay].all():
        slack = inside(STAY_SLACK)[:, stay]
        if not slack.all():
            j = int(np.flatnonzero(~slack)[0])
            raise InvalidArgumentError(
                f"robots[{j}]", [state.positions[j].tolist(), state.velocities[j].tolist()],
                f"cannot come to rest inside the world and altitudes {list(z_limits)} from "
                f"this state under {motion.name} motion (braking ends at "
                f"{rest[j, stay].round(6).tolist()})")
        feasible[:, stay] = True
    keep = feasible.reshape(-1)
    counts = feasible.sum(axis=1)
    offsets = np.zeros(k + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    names = tuple(np.tile(np.array(primitives.names, dtype=object), k)[keep])
    stay_index = feasible[:, :stay].sum(axis=1)
    return Candidates(paths=pos.reshape(k * m, steps, 3)[keep],
                      velocities=vel.reshape(k * m, 3)[keep], offsets=offsets,
                      names=names, stay=stay_index)
