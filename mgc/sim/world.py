"""The world: a rectangle on the ground plane with reflecting walls (Section VI: 20 x 20 m).

Positions are metres in the world frame of :mod:`mgc.sensing.camera` (``z`` up, the ground is
``z = 0``); the world is ``[0, width] x [0, height]``. A target that would cross a wall is
mirrored back into the world and the velocity component normal to that wall changes sign,
the elastic reflection of a point; any number of crossings in one step is handled (the fold is
exact, a period of ``2 * width``).

>>> w = World(20.0, 20.0)
>>> xy, v = w.reflect([[21.0, 5.0], [-0.5, 40.5]], [[1.0, 0.0], [-1.0, 1.0]])
>>> xy.tolist(), v.tolist()
([[19.0, 5.0], [0.5, 0.5]], [[-1.0, 0.0], [1.0, 1.0]])
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from mgc.validation import check_float, check_positive

__all__ = ["World"]


@dataclass(frozen=True)
class World:
    """A ``width x height`` rectangle (metres) with reflecting walls; see the module docstring.

    ``start_side`` is the side of the square, centred in the world, in which robots and
    targets start (the paper: targets "uniformly at random near the robot locations"); None
    means half the world's shorter side.
    """

    width: float = 20.0
    height: float = 20.0
    start_side: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "width", check_positive("world", self.width))
        object.__setattr__(self, "height", check_positive("world height", self.height))
        if self.start_side is not None:
            object.__setattr__(self, "start_side", check_float(
                "start_side", self.start_side, minimum=0.0, maximum=min(self.width, self.height)))

    @property
    def centre(self) -> np.ndarray:
        return np.array([self.width / 2.0, self.height / 2.0])

    @property
    def start_square(self) -> tuple[np.ndarray, np.ndarray]:
        """The corners ``(lo, hi)`` of the start square."""
        side = min(self.width, self.height) / 2.0 if self.start_side is None else self.start_side
        return self.centre - side / 2.0, self.centre + side / 2.0

    def start_positions(self, n: int, rng: np.random.Generator) -> np.ndarray:
        """``n`` positions ``(n, 2)`` uniform in the start square, drawn from ``rng``."""
        lo, hi = self.start_square
        return lo + rng.random((n, 2)) * (hi - lo)

    def contains(self, xy: Any, *, tol: float = 0.0) -> np.ndarray:
        """Whether points ``(..., 2)`` are inside the world (within ``tol`` metres of it)."""
        xy = np.asarray(xy, dtype=float)
        return ((xy[..., 0] >= -tol) & (xy[..., 0] <= self.width + tol)
                & (xy[..., 1] >= -tol) & (xy[..., 1] <= self.height + tol))

    def clip(self, xy: Any) -> np.ndarray:
        """Points ``(..., 2)`` moved to the nearest point of the world."""
        xy = np.asarray(xy, dtype=float)
        return np.stack([np.clip(xy[..., 0], 0.0, self.width),
                         np.clip(xy[..., 1], 0.0, self.height)], axis=-1)

    def reflect(self, xy: Any, velocity: Any | None = None
                ) -> tuple[np.ndarray, np.ndarray | None]:
        """Fold points ``(..., 2)`` back into the world by mirror reflection; flip the
        matching velocity components (``(..., 2)``, optional). Returns ``(xy, velocity)``."""
        xy = np.asarray(xy, dtype=float)
        sides = np.array([self.width, self.height])
        v = None if velocity is None else np.asarray(velocity, dtype=float)
        # Points strictly inside need no fold (it would return them unchanged): fold the rest.
        outside = ~((xy > 0.0) & (xy < sides)).all(axis=-1)
        if xy.ndim >= 1 and not outside.any():
            return xy.copy(), None if v is None else v.copy()
        if xy.ndim >= 2 and outside.mean() < 0.5:
            out = xy.copy()
            vel = None if v is None else np.broadcast_to(v, xy.shape).copy()
            folded, turned = self._fold(xy[outside], None if v is None else vel[outside])
            out[outside] = folded
            if vel is not None:
                vel[outside] = turned
            return out, vel
        return self._fold(xy, v)

    def _fold(self, xy: np.ndarray, v: np.ndarray | None
              ) -> tuple[np.ndarray, np.ndarray | None]:
        sides = np.array([self.width, self.height])
        period = 2.0 * sides
        y = np.mod(xy, period)
        back = y > sides
        out = np.where(back, period - y, y)
        if v is None:
            return out, None
        # An odd number of reflections flips the component: x in [W, 2W) mod 2W, shifted.
        flips = np.mod(np.floor(xy / sides), 2.0) == 1.0
        return out, np.where(flips, -v, v)

    def describe(self) -> dict[str, Any]:
        return self.to_dict()

    def to_dict(self) -> dict[str, Any]:
        lo, hi = self.start_square
        return {"width": self.width, "height": self.height,
                "start_square": [lo.tolist(), hi.tolist()]}
