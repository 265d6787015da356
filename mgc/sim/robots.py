"""Robots: kinematic point robots and the candidate trajectories they choose from each round.

A :class:`Primitives` is a set of constant velocity commands for one round, with names:
:class:`Radial` (stay plus ``headings`` directions at ``speed``, the 9 candidates of the
paper's Section VI at 0.5 m/s), :class:`Grid4` (stay plus the 4 grid neighbours, Section
VII-B) and :class:`AltitudeSteps` (every base command combined with each vertical rate, for the
altitude trade-off). The horizontal displacements come from
:func:`mgc.generators.geometry.motion_primitives`, so the simulator and the geometric
generator agree on what "radial" and "grid4" mean.

A :class:`RobotMotion` turns a command into the positions at the round's sensing instants:
:class:`Kinematic` (the velocity is the command at once, straight lines) or
:class:`AccelerationLimited` (the velocity turns towards the command at most ``max_accel``
m/s^2, a less ideal drone). :func:`candidates` evaluates every command for every robot,
drops the candidates whose path leaves the world or the altitude limits, and always keeps
"stay" (for an accelerating robot that brakes against a wall, clipped to the world).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from mgc.errors import InvalidArgumentError
from mgc.sim.world import World
from mgc.validation import check_float, check_int

__all__ = ["Primitives", "Radial", "Grid4", "AltitudeSteps", "RobotState", "RobotMotion",
           "Kinematic", "AccelerationLimited", "Candidates", "candidates", "PRIMITIVES"]


class Primitives:
    """Constant velocity commands ``(m, 3)`` (m/s, ``z`` up) with ``names``; the zero
    command ("stay") must be among them."""

    def __init__(self, commands: np.ndarray, names: Sequence[str]) -> None:
        commands = np.array(commands, dtype=float).reshape(-1, 3)
        commands[np.abs(commands) < 1e-12] = 0.0
        commands.setflags(write=False)
        if len(names) != len(commands):
            raise InvalidArgumentError("names", names, f"need {len(commands)} names")
        zero = np.flatnonzero(~commands.any(axis=1))
        if zero.size == 0:
            raise InvalidArgumentError("candidates", list(names), "must include stay (a zero command)")
        self.commands = commands
        self.names = tuple(names)
        self.stay = int(zero[0])

    @property
    def m(self) -> int:
        return len(self.names)

    @property
    def horizontal_speed(self) -> float:
        """The largest horizontal speed of a command (m/s)."""
        return float(np.hypot(self.commands[:, 0], self.commands[:, 1]).max())

    @property
    def climb_rate(self) -> float:
        """The largest vertical speed of a command (m/s)."""
        return float(np.abs(self.commands[:, 2]).max())

    def describe(self) -> dict:
        return {"names": list(self.names), "commands": self.commands.tolist()}


def _planar(motion: str, m: int, speed: float) -> tuple[np.ndarray, tuple[str, ...]]:
    from mgc.generators.geometry import motion_primitives

    disp, names = motion_primitives(motion, m, speed)  # displacement in 1 s = velocity
    return np.column_stack([disp, np.zeros(len(disp))]), names


class Radial(Primitives):
    """Stay, or fly at ``speed`` m/s along one of ``headings`` directions evenly spaced from
    east (Section VI: 8 headings at 0.5 m/s, so 9 candidates)."""

    def __init__(self, speed: float = 0.5, headings: int = 8) -> None:
        speed = check_float("robot_speed", speed, minimum=0.0)
        headings = check_int("headings", headings, minimum=0)
        super().__init__(*_planar("radial", 1 + headings, speed))


class Grid4(Primitives):
    """Stay, or fly at ``speed`` m/s to one of the 4 grid neighbours (Section VII-B)."""

    def __init__(self, speed: float = 0.5) -> None:
        speed = check_float("robot_speed", speed, minimum=0.0)
        super().__init__(*_planar("grid4", 5, speed))


class AltitudeSteps(Primitives):
    """Each command of ``base`` combined with each vertical rate of ``climb_rates`` (m/s,
    positive up; include 0 to keep the level moves). The level moves come first, whatever the
    order given, so a planner that breaks ties by the lowest index (greedy) keeps its
    altitude when nothing is to be gained, rather than drifting down or up."""

    def __init__(self, base: Primitives, climb_rates: Sequence[float]) -> None:
        rates = [check_float(f"climb_rates[{i}]", r) for i, r in enumerate(climb_rates)]
        if not rates or len(set(rates)) != len(rates):
            raise InvalidArgumentError("climb_rates", list(climb_rates),
                                       "must list distinct vertical speeds (m/s)")
        commands, names = [], []
        for r in sorted(rates, key=lambda r: r != 0):  # level first, then as given
            c = base.commands.copy()
            c[:, 2] = r
            commands.append(c)
            names.extend(n if r == 0 else f"{n}@{r:+g}m/s" for n in base.names)
        super().__init__(np.concatenate(commands), names)


#: Candidate families by name (the ``candidates`` parameter of a simulation).
PRIMITIVES = {"radial": Radial, "grid4": Grid4}


@dataclass(frozen=True, eq=False)
class RobotState:
    """Robots at one instant: ``positions`` and ``velocities`` ``(k, 3)`` (m, m/s)."""

    positions: np.ndarray
    velocities: np.ndarray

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

    def describe(self) -> dict:
        return {"model": self.name}


class Kinematic(RobotMotion):
    """An ideal point robot: it flies the command from the first instant (straight lines)."""

    name = "kinematic"

    def paths(self, state, commands, dt, steps):
        t = dt * np.arange(1, steps + 1)
        pos = (state.positions[:, None, None, :]
               + t[None, None, :, None] * commands[None, :, None, :])
        vel = np.broadcast_to(commands[None], (state.k,) + commands.shape).copy()
        return pos, vel


class AccelerationLimited(RobotMotion):
    """The velocity moves towards the command by at most ``max_accel * dt`` per step (m/s^2,
    a vector limit); positions integrate the new velocity (semi-implicit Euler)."""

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


def candidates(state: RobotState, primitives: Primitives, motion: RobotMotion, world: World,
               dt: float, steps: int, z_limits: tuple[float, float]) -> Candidates:
    """Every robot's feasible candidates: the paths of ``primitives`` under ``motion`` that
    stay inside ``world`` and ``z_limits`` at every sensing instant, plus "stay" always."""
    pos, vel = motion.paths(state, primitives.commands, dt, steps)  # (k, m, S, 3), (k, m, 3)
    k, m = pos.shape[:2]
    lo, hi = z_limits
    eps = 1e-9
    inside = (world.contains(pos[..., :2], tol=eps).all(axis=2)
              & (pos[..., 2] >= lo - eps).all(axis=2) & (pos[..., 2] <= hi + eps).all(axis=2))
    stay = primitives.stay
    if not inside[:, stay].all():  # braking against a wall: clip "stay" to the world
        bad = np.flatnonzero(~inside[:, stay])
        p = pos[bad, stay]
        p = np.concatenate([world.clip(p[..., :2]), np.clip(p[..., 2:], lo, hi)], axis=-1)
        pos[bad, stay] = p
        prev = np.concatenate([state.positions[bad, None, :], p[:, :-1]], axis=1)
        vel[bad, stay] = (p[:, -1] - prev[:, -1]) / dt
        inside[bad, stay] = True
    keep = inside.reshape(-1)
    counts = inside.sum(axis=1)
    offsets = np.zeros(k + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    names = tuple(np.tile(np.array(primitives.names, dtype=object), k)[keep])
    stay_index = inside[:, :stay].sum(axis=1)
    return Candidates(paths=pos.reshape(k * m, steps, 3)[keep],
                      velocities=vel.reshape(k * m, 3)[keep], offsets=offsets,
                      names=names, stay=stay_index)
