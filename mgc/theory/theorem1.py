"""Theorem 1 made executable, for every ``k >= 3``: the line instance that defeats every tracker.

Theorem 1 (Tokekar, Isler and Franchi, Section IV). Let targets move at speed at most ``v``. For
every ``0 < alpha <= 1``, ``beta > 0`` and ``k >= 3`` there are ``n = k + 1`` targets such that no
algorithm, even one knowing all target motion, keeps the bottleneck quality
``Q(t) >= alpha Q*(t)`` for all ``t`` with ``k`` robots of maximum speed ``beta v``.

The paper proves it for ``k = 3`` (Fig. 2) and claims every ``k >= 3``. Conventions are those
of :mod:`mgc.theory.geometry` (``phi`` the half-angle of view, ``s = sin(phi)``, ``g(w)`` the
best quality one camera gives a group of span ``w``, ``Q*`` computed exactly).

The construction
----------------
*The gadget* (the paper's Fig. 2): ``t1 = 0``, ``t2 = d12``, ``t3 = d12 + d23`` (still) and
``t4`` leaving ``t3`` to the right at speed ``u <= v``.
*The far targets* (``k > 3`` only): ``k - 3`` still targets ``t5, ..., t(k+1)`` at
``-D, -2 D, ..., -(k - 3) D`` (left of the gadget, away from ``t4``).

With ``Q_late = g(d12)``, ``t_sep = 2 s / (alpha u Q_late)`` and ``tau = 2 t_sep``
(``= 2 d12 / (alpha u)`` in the paper's regime ``d12 >= 2 z_min tan(phi)``),
:func:`construct` takes

* ``d12 = (1 + m) max(2 z_min s / alpha, 2 z_min tan(phi))``,
* ``d23 = (1 + m) max(beta v tau + z_min / alpha + 1 / (alpha Q_late), d12)``,
* ``D = (1 + m) max(2 z_min / alpha, d12)``,

with margin ``m > 0``. ``u = v`` is the paper's instance. By default (``matched_speed``) the
moving target runs at ``u = min(1, beta) v``: for ``beta < 1`` robots slower than a target lose
it for a reason that has nothing to do with the construction (a single robot cannot follow a
single target), and with ``u = beta v`` no target outruns a robot, so a failure is the
construction's. (For ``beta < 1`` this is the ``beta = 1`` instance in the speed ``u``, with time
stretched by ``1 / beta``; every target still moves at most ``v``.)

Proof for every ``k >= 3`` (each step is a check of :func:`verify_theorem1`)
-------------------------------------------------------------------------------
Let ALG keep ``Q(t) >= alpha Q*(t)``. A camera giving a target quality ``>= q`` is within
3-D, hence horizontal, distance ``1 / q`` of it (quality is the inverse distance).

0. *The optimum.* ``Q*(0) = 1 / z_min``: ``t3 = t4`` at ``t = 0`` so there are only ``k``
   distinct positions. For ``t > 0`` the optimal groups are contiguous (1-D ``k``-centre);
   a group holding a far target and another target spans ``>= D > d12``, while putting every
   far target alone and splitting the gadget into 3 groups gives the width
   ``min(d12, d23, u t) <= d12``. So ``Q*(t) = g(min(d12, d23, u t))``, which is
   ``Q_late = g(d12)`` for ``t >= d12 / u`` (as ``d23 >= d12``).
1. *Step 1.* One camera on ``t1`` and ``t2`` gives at most ``2 s / d12 < alpha / z_min =
   alpha Q*(0)`` (``d12 > 2 z_min s / alpha``): ALG watches ``t1`` and ``t2`` with two
   different robots ``a != b`` at time 0, each within ``z_min / alpha`` of its target.
2. *Step 2.* For ``t > t_sep`` one camera on ``t3`` and ``t4`` (``u t`` apart) gives at most
   ``2 s / (u t) < alpha Q_late = alpha Q*(t)``: at ``tau`` two different robots ``c != d``
   watch ``t3`` and ``t4``, each within ``1 / (alpha Q*(tau))`` of its target.
3. *The far targets pin k - 3 robots.* At time 0 each far target ``t(4+i)`` is watched by a
   robot ``r_i`` within ``z_min / alpha`` of it. Far targets and ``t1, t2`` are ``>= D >
   2 z_min / alpha`` apart, so the ``r_i`` are distinct and none of them is ``a`` or ``b``.
   By ``tau`` a robot moves at most ``beta v tau``; the nearest far target is
   ``D + d12 + d23 > z_min / alpha + beta v tau + 1 / (alpha Q*(tau))`` from ``t3`` (and
   farther from ``t4``), so no ``r_i`` is ``c`` or ``d``.
4. *Pigeonhole.* ``{a, b}`` and ``{c, d}`` are two 2-subsets of the ``k - (k - 3) = 3``
   unpinned robots, so they share a robot ``r``: it is within ``z_min / alpha`` of ``t1`` or
   ``t2`` at 0 and within ``1 / (alpha Q*(tau))`` of ``t3`` or ``t4`` at ``tau``.
5. *Step 3 (travel).* ``r`` travels at least
   ``d23 - z_min / alpha - 1 / (alpha Q*(tau)) > beta v tau`` by ``tau``, more than it can.

For ``k = 3`` there are no far targets and step 3 is void: this is the paper's proof, with
its closed forms made conditional (the paper's ``Q*(tau) = sqrt(2) / d12`` needs
``d12 >= 2 z_min tan(phi)``, and its ``d23`` bound alone can leave ``d23 < d12``, so the
construction takes the maxima above). ``proofs/theorem1_sympy.py`` proves every inequality
symbolically for all parameters and ``proofs/theorem1.md`` writes the proof out;
:func:`verify_theorem1` checks each step with numbers on one instance, computing ``Q*``
exactly.

References: P. Tokekar, V. Isler and A. Franchi, IROS 2014, doi:10.1109/IROS.2014.6942986; the
construction follows S. Durocher's lower bound for kinetic k-centre (PhD thesis, University of
British Columbia, 2006).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from mgc.errors import InvalidArgumentError
from mgc.theory.geometry import check_geometry, group_quality, pair_quality_bound, q_star
from mgc.validation import check_bool, check_float, check_int, check_positive

__all__ = [
    "LineInstance",
    "ProofStep",
    "Theorem1Verification",
    "check_parameters",
    "d12_lower_bound",
    "regime_d12",
    "d23_lower_bound",
    "spacing_lower_bound",
    "paper_d12_bound",
    "paper_d23_bound",
    "construct",
    "verify_theorem1",
    "GADGET_ROBOTS",
]

#: Robots the gadget ``t1..t4`` needs (the paper's ``k = 3``); ``k - 3`` more are pinned.
GADGET_ROBOTS = 3
REL_TOL = 1e-12


def check_parameters(
    alpha: float, beta: float, *, z_min: float = 1.0, phi: float = math.pi / 4, v: float = 1.0
) -> tuple[float, float, float, float, float]:
    """Validate ``0 < alpha <= 1``, ``beta > 0``, ``z_min > 0``, ``0 < phi < pi/2``, ``v > 0``.

    Raises :class:`mgc.errors.InvalidArgumentError` naming the field and value.

    >>> check_parameters(0.5, 2)
    (0.5, 2.0, 1.0, 0.7853981633974483, 1.0)
    """
    a = check_float("alpha", alpha, minimum=0.0, strict_minimum=True, maximum=1.0)
    b = check_positive("beta", beta)
    s = check_positive("v", v)
    z, f = check_geometry(z_min, phi)
    return a, b, z, f, s


def check_robots(k: Any) -> int:
    """``k`` as an int ``>= 3`` (the gadget needs three robots)."""
    return check_int("k", k, minimum=GADGET_ROBOTS)


def d12_lower_bound(alpha: float, *, z_min: float = 1.0, phi: float = math.pi / 4) -> float:
    """``2 z_min sin(phi) / alpha``: any ``d12`` strictly above it makes step 1 hold.

    (``g(d12) <= 2 sin(phi) / d12 < alpha / z_min = alpha Q*(0)``.) The paper's ``sqrt(2) / alpha``.
    """
    a, _, z, f, _ = check_parameters(alpha, 1.0, z_min=z_min, phi=phi)
    return 2.0 * z * math.sin(f) / a


def regime_d12(*, z_min: float = 1.0, phi: float = math.pi / 4) -> float:
    """``2 z_min tan(phi)``: for ``d12`` above it, ``g(d12) = 2 sin(phi) / d12`` (the paper's form)."""
    z, f = check_geometry(z_min, phi)
    return 2.0 * z * math.tan(f)


def _late(alpha: float, d12: float, z: float, f: float, u: float) -> tuple[float, float, float]:
    q_late = float(group_quality(d12, z_min=z, phi=f))
    t_sep = 2.0 * math.sin(f) / (alpha * u * q_late)
    return q_late, t_sep, 2.0 * t_sep


def _target_speed(beta: float, v: float, matched: bool) -> float:
    return v * min(1.0, beta) if matched else v


def d23_lower_bound(
    alpha: float,
    beta: float,
    d12: float,
    *,
    z_min: float = 1.0,
    phi: float = math.pi / 4,
    v: float = 1.0,
    target_speed: float | None = None,
) -> float:
    """``beta v tau + z_min / alpha + 1 / (alpha g(d12))``: any ``d23`` above it makes step 3 hold.

    ``tau = 2 t_sep`` uses the moving target's speed ``target_speed`` (default ``v``, the
    paper's). In the paper's regime (``d12 >= 2 z_min tan(phi)``, ``target_speed = v``) this is
    ``2 beta d12 / alpha + z_min / alpha + d12 / (2 sin(phi) alpha)``.
    """
    a, b, z, f, s = check_parameters(alpha, beta, z_min=z_min, phi=phi, v=v)
    u = s if target_speed is None else check_positive("target_speed", target_speed)
    q_late, _, tau = _late(a, check_positive("d12", d12), z, f, u)
    return b * s * tau + z / a + 1.0 / (a * q_late)


def spacing_lower_bound(alpha: float, d12: float, *, z_min: float = 1.0) -> float:
    """``max(2 z_min / alpha, d12)``: far targets spaced more than this are alone in the optimum
    (``> d12``) and pin one robot each (``> 2 z_min / alpha``); see the module docstring."""
    a = check_float("alpha", alpha, minimum=0.0, strict_minimum=True, maximum=1.0)
    return max(2.0 * check_positive("z_min", z_min) / a, check_positive("d12", d12))


def paper_d12_bound(alpha: float) -> float:
    """The paper's ``d12 > sqrt(2) / alpha`` (``z_min = 1``, ``phi = pi/4``)."""
    a, *_ = check_parameters(alpha, 1.0)
    return math.sqrt(2.0) / a


def paper_d23_bound(alpha: float, beta: float, d12: float) -> float:
    """The paper's ``d23 > 2 beta d12 / alpha + 1 / alpha + d12 / (sqrt(2) alpha)``."""
    a, b, *_ = check_parameters(alpha, beta)
    return 2.0 * b * d12 / a + 1.0 / a + d12 / (math.sqrt(2.0) * a)


@dataclass(frozen=True)
class LineInstance:
    """The Theorem 1 line instance: ``k`` robots of speed ``beta v``, ``k + 1`` targets on a line.

    Targets ``t1..t4`` start at ``(0, d12, d12 + d23, d12 + d23)`` with velocities
    ``(0, 0, 0, u)`` (``u = target_speed``, default ``v``); for ``k > 3`` the far targets
    ``t5..t(k+1)`` stand still at ``-spacing, -2 spacing, ...``. Derived quantities are
    properties; the module docstring gives their meaning.

    >>> inst = LineInstance(0.5, 1.0, d12=3.2, d23=25.0, k=4, spacing=4.4)
    >>> inst.n, inst.initial_positions
    (5, (0.0, 3.2, 28.2, 28.2, -4.4))
    """

    alpha: float
    beta: float
    d12: float
    d23: float
    z_min: float = 1.0
    phi: float = math.pi / 4
    v: float = 1.0
    margin: float | None = None
    k: int = GADGET_ROBOTS
    spacing: float | None = None
    target_speed: float | None = None

    def __post_init__(self) -> None:
        a, b, z, f, s = check_parameters(self.alpha, self.beta, z_min=self.z_min, phi=self.phi,
                                         v=self.v)
        for name, value in (("alpha", a), ("beta", b), ("z_min", z), ("phi", f), ("v", s),
                            ("d12", check_positive("d12", self.d12)),
                            ("d23", check_positive("d23", self.d23)),
                            ("k", check_robots(self.k))):
            object.__setattr__(self, name, value)
        if self.margin is not None:
            object.__setattr__(self, "margin", check_positive("margin", self.margin))
        if self.k > GADGET_ROBOTS:
            if self.spacing is None:
                raise InvalidArgumentError("spacing", None,
                                           f"k = {self.k} > 3 needs the far targets' spacing")
            object.__setattr__(self, "spacing", check_positive("spacing", self.spacing))
        elif self.spacing is not None:
            check_positive("spacing", self.spacing)
        if self.target_speed is not None:
            u = check_float("target_speed", self.target_speed, minimum=0.0, strict_minimum=True,
                            maximum=self.v)
            object.__setattr__(self, "target_speed", u)

    # --- targets --------------------------------------------------------------------------
    @property
    def n(self) -> int:
        """Number of targets, ``k + 1``."""
        return self.k + 1

    @property
    def far_count(self) -> int:
        """Number of far (pinning) targets, ``k - 3``."""
        return self.k - GADGET_ROBOTS

    @property
    def names(self) -> tuple[str, ...]:
        """``t1 .. t(k+1)``."""
        return tuple(f"t{i}" for i in range(1, self.n + 1))

    @property
    def u(self) -> float:
        """The moving target's speed (``target_speed``, default ``v``)."""
        return self.v if self.target_speed is None else self.target_speed

    @property
    def initial_positions(self) -> tuple[float, ...]:
        """Target positions at time 0 (``t1..t4``, then the far targets)."""
        t3 = self.d12 + self.d23
        far = tuple(-(i + 1) * float(self.spacing) for i in range(self.far_count))
        return (0.0, self.d12, t3, t3) + far

    @property
    def velocities(self) -> tuple[float, ...]:
        """Target velocities (only ``t4`` moves)."""
        return (0.0, 0.0, 0.0, self.u) + (0.0,) * self.far_count

    def target_positions(self, t: ArrayLike) -> NDArray[np.float64]:
        """Positions of all targets at time(s) ``t``: shape ``(..., k + 1)``."""
        t = np.asarray(t, dtype=float)
        return np.asarray(self.initial_positions) + t[..., None] * np.asarray(self.velocities)

    # --- the proof's quantities ------------------------------------------------------------
    @property
    def max_speed(self) -> float:
        """The robots' maximum speed ``beta v``."""
        return self.beta * self.v

    @property
    def q_star_0(self) -> float:
        """``Q*(0) = 1 / z_min`` (the paper's 1)."""
        return 1.0 / self.z_min

    @property
    def q_late(self) -> float:
        """``g(d12)``: one camera's best over ``t1, t2``, and ``Q*(t)`` for ``t >= d12/u``."""
        return float(group_quality(self.d12, z_min=self.z_min, phi=self.phi))

    @property
    def in_paper_regime(self) -> bool:
        """Whether ``d12 >= 2 z_min tan(phi)``, so that ``q_late = 2 sin(phi) / d12``."""
        return self.d12 >= regime_d12(z_min=self.z_min, phi=self.phi) * (1 - REL_TOL)

    @property
    def t_switch(self) -> float:
        """``d12 / u``: from then on ``Q*`` pairs ``t1`` with ``t2``."""
        return self.d12 / self.u

    @property
    def t_sep(self) -> float:
        """After ``t_sep = 2 sin(phi) / (alpha u q_late)`` ALG must watch ``t3, t4`` separately."""
        return _late(self.alpha, self.d12, self.z_min, self.phi, self.u)[1]

    @property
    def tau(self) -> float:
        """The critical time ``2 t_sep`` (``= 2 d12 / (alpha u)`` in the paper's regime)."""
        return 2.0 * self.t_sep

    @property
    def q_star_tau(self) -> float:
        """``Q*(tau)``, computed exactly."""
        return self.q_star(self.tau)

    @property
    def reach_0(self) -> float:
        """``1 / (alpha Q*(0))``: a robot watching a target at 0 is this close to it."""
        return 1.0 / (self.alpha * self.q_star_0)

    @property
    def reach_tau(self) -> float:
        """``1 / (alpha Q*(tau))``: a robot watching ``t3`` or ``t4`` at ``tau`` is this close."""
        return 1.0 / (self.alpha * self.q_star_tau)

    @property
    def required_travel(self) -> float:
        """``d23 - reach_0 - reach_tau``: the distance robot ``r`` must cover by ``tau``."""
        return self.d23 - self.reach_0 - self.reach_tau

    @property
    def max_travel(self) -> float:
        """``beta v tau``: the distance a robot can cover by ``tau``."""
        return self.max_speed * self.tau

    @property
    def far_gap(self) -> float:
        """Distance from the nearest far target to ``t3`` (``spacing + d12 + d23``; inf if none)."""
        if self.far_count == 0:
            return math.inf
        return float(self.spacing) + self.d12 + self.d23

    def q_star(self, t: float) -> float:
        """``Q*(t)`` for ``k`` cameras, computed exactly by :func:`mgc.theory.geometry.q_star`."""
        return q_star(self.target_positions(t), self.k, z_min=self.z_min, phi=self.phi)

    def q_star_closed_form(self, t: ArrayLike) -> NDArray[np.float64] | float:
        """``g(min(d12, d23, u t))``: the closed form of ``Q*(t)`` (step 0 of the proof)."""
        t = np.asarray(t, dtype=float)
        w = np.minimum(np.minimum(self.d12, self.d23), self.u * t)
        return group_quality(w, z_min=self.z_min, phi=self.phi)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready description: parameters, derived times and qualities, targets."""
        return {
            "alpha": self.alpha,
            "beta": self.beta,
            "k": self.k,
            "n": self.n,
            "z_min": self.z_min,
            "phi": self.phi,
            "v": self.v,
            "target_speed": self.u,
            "margin": self.margin,
            "robot_max_speed": self.max_speed,
            "d12": self.d12,
            "d23": self.d23,
            "spacing": self.spacing,
            "tau": self.tau,
            "t_switch": self.t_switch,
            "t_sep": self.t_sep,
            "q_star_0": self.q_star_0,
            "q_star_tau": self.q_star_tau,
            "in_paper_regime": self.in_paper_regime,
            "targets": [
                {"name": nm, "position": p, "velocity": w}
                for nm, p, w in zip(self.names, self.initial_positions, self.velocities)
            ],
        }


def construct(
    alpha: float,
    beta: float,
    *,
    k: int = GADGET_ROBOTS,
    z_min: float = 1.0,
    phi: float = math.pi / 4,
    v: float = 1.0,
    margin: float = 0.1,
    matched_speed: bool = True,
) -> LineInstance:
    """The Theorem 1 instance for ``alpha``, ``beta``, ``k >= 3`` robots, ``z_min``, ``phi``.

    ``d12 = (1 + margin) max(2 z_min sin(phi) / alpha, 2 z_min tan(phi))``,
    ``d23 = (1 + margin) max(d23_lower_bound(...), d12)`` and, for ``k > 3``,
    ``spacing = (1 + margin) max(2 z_min / alpha, d12)``. The moving target runs at
    ``min(1, beta) v`` with ``matched_speed`` (default; no target outruns a robot) and at ``v``
    without (the paper's instance). Any ``margin > 0`` makes every inequality of the proof
    strict; :func:`verify_theorem1` checks them.

    >>> inst = construct(0.5, 1.0)
    >>> round(inst.d12, 6), round(inst.tau, 6), verify_theorem1(inst).ok
    (3.11127, 12.445079, True)
    >>> big = construct(0.5, 1.0, k=6)
    >>> big.n, round(big.spacing, 6), verify_theorem1(big, samples=20).ok
    (7, 4.4, True)
    """
    a, b, z, f, s = check_parameters(alpha, beta, z_min=z_min, phi=phi, v=v)
    kk = check_robots(k)
    m = check_positive("margin", margin)
    u = _target_speed(b, s, check_bool("matched_speed", matched_speed))
    d12 = (1.0 + m) * max(d12_lower_bound(a, z_min=z, phi=f), regime_d12(z_min=z, phi=f))
    d23 = (1.0 + m) * max(d23_lower_bound(a, b, d12, z_min=z, phi=f, v=s, target_speed=u), d12)
    spacing = (1.0 + m) * spacing_lower_bound(a, d12, z_min=z) if kk > GADGET_ROBOTS else None
    return LineInstance(a, b, d12, d23, z_min=z, phi=f, v=s, margin=m, k=kk, spacing=spacing,
                        target_speed=u)


_RELATIONS = {
    "<": lambda x, y: x < y,
    "<=": lambda x, y: x <= y * (1 + REL_TOL) + REL_TOL,
    "==": lambda x, y: math.isclose(x, y, rel_tol=1e-9, abs_tol=1e-12),
    ">=": lambda x, y: x >= y * (1 - REL_TOL) - REL_TOL,
    ">": lambda x, y: x > y,
}


@dataclass(frozen=True)
class ProofStep:
    """One verified step of the proof: ``lhs relation rhs``, whether it holds, what it means.

    ``essential`` steps are ones the proof needs; the others (the paper's closed forms) are
    reported but do not decide :attr:`Theorem1Verification.ok`.
    """

    name: str
    claim: str
    lhs: float
    relation: str
    rhs: float
    holds: bool
    essential: bool = True
    note: str = ""

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict of the fields."""
        return asdict(self)

    def __str__(self) -> str:
        mark = "ok  " if self.holds else ("FAIL" if self.essential else "no  ")
        text = (f"[{mark}] {self.name}: {self.claim}\n"
                f"       {self.lhs:.10g} {self.relation} {self.rhs:.10g}")
        return text + (f"\n       ({self.note})" if self.note else "")


def _step(name: str, claim: str, lhs: float, relation: str, rhs: float, *,
          essential: bool = True, note: str = "") -> ProofStep:
    lhs, rhs = float(lhs), float(rhs)
    holds = bool(_RELATIONS[relation](lhs, rhs))
    return ProofStep(name, claim, lhs, relation, rhs, holds, essential, note)


@dataclass(frozen=True)
class Theorem1Verification:
    """All steps of the proof for one instance; ``ok`` when every essential step holds."""

    instance: LineInstance
    steps: tuple[ProofStep, ...]

    @property
    def ok(self) -> bool:
        """Whether every essential step holds."""
        return all(c.holds for c in self.steps if c.essential)

    @property
    def failures(self) -> tuple[ProofStep, ...]:
        """The essential steps that do not hold."""
        return tuple(c for c in self.steps if c.essential and not c.holds)

    def step(self, name: str) -> ProofStep:
        """The step called ``name`` (``KeyError`` if there is none)."""
        for c in self.steps:
            if c.name == name:
                return c
        raise KeyError(name)

    def to_dict(self) -> dict[str, Any]:
        """``{"ok": ..., "steps": [...]}``."""
        return {"ok": self.ok, "steps": [c.to_dict() for c in self.steps]}


def _disjoint_pair_choices(robots: int) -> int:
    """Ordered choices of two distinct robots for (t1, t2) and two for (t3, t4), disjoint."""
    pairs = list(itertools.permutations(range(robots), 2))
    return sum(1 for a in pairs for b in pairs if not set(a) & set(b))


def verify_theorem1(instance: LineInstance, *, samples: int = 200) -> Theorem1Verification:
    """Check, with numbers, every step of the proof of Theorem 1 for ``instance`` (any ``k``).

    ``Q*`` is computed exactly (:func:`mgc.theory.geometry.q_star`, all ``k + 1`` targets and
    ``k`` cameras) at ``t = 0`` and at ``samples`` times in ``(d12 / u, 4 tau]``; the rest are
    the inequalities of the proof in the module docstring, one :class:`ProofStep` each.
    """
    if not isinstance(instance, LineInstance):
        raise InvalidArgumentError("instance", instance, "must be an mgc.theory.LineInstance")
    samples = check_int("samples", samples, minimum=2)
    inst = instance
    s = math.sin(inst.phi)
    steps: list[ProofStep] = []
    alpha = inst.alpha

    q0 = inst.q_star(0.0)
    steps.append(_step(
        "q_star_0", f"Q*(0) = 1/z_min: t3 and t4 coincide, so {inst.n} targets sit at "
        f"{inst.k} points", q0, "==", 1.0 / inst.z_min))

    late = np.unique(np.concatenate([
        inst.t_switch * (1.0 + np.geomspace(1e-9, 1.0, samples // 2)),
        np.linspace(inst.t_switch, 4.0 * inst.tau, samples - samples // 2 + 1)[1:],
        [inst.t_sep, inst.t_sep * (1.0 + 1e-6), inst.tau],
    ]))
    q_late_exact = np.array([inst.q_star(t) for t in late])
    dev = float(np.max(np.abs(q_late_exact - inst.q_late) / inst.q_late))
    steps.append(_step(
        "q_star_late", "Q*(t) = g(d12) for every sampled t > d12/u (needs d23 >= d12 and, "
        "for k > 3, far targets alone)", dev, "<=", 1e-12,
        note=f"g(d12) = {inst.q_late:.10g}; max relative deviation over "
        f"{late.size} times in ({inst.t_switch:.6g}, {4 * inst.tau:.6g}]"))
    steps.append(_step(
        "d23_ge_d12", "d23 >= d12, so the late optimum pairs t1 with t2", inst.d23, ">=",
        inst.d12))
    if inst.far_count:
        steps.append(_step(
            "far_targets_alone", "spacing > d12: a group holding a far target and another "
            "target is wider than the optimum's d12, so each far target has its own camera",
            float(inst.spacing), ">", inst.d12))
    steps.append(_step(
        "paper_closed_form",
        "d12 >= 2 z_min tan(phi), so g(d12) = 2 sin(phi)/d12 (the paper's sqrt(2)/d12)",
        inst.d12, ">=", regime_d12(z_min=inst.z_min, phi=inst.phi), essential=False,
        note=f"g(d12) = {inst.q_late:.10g}, 2 sin(phi)/d12 = {2 * s / inst.d12:.10g}; below the "
        "regime the general form g(d12) is used throughout"))

    bound = float(pair_quality_bound(inst.d12, phi=inst.phi))
    steps.append(_step(
        "step1_separate_t1_t2",
        "one camera on t1 and t2 gives <= g(d12) < alpha Q*(0): ALG watches them separately at 0",
        inst.q_late, "<", alpha * q0,
        note=f"g(d12) <= 2 sin(phi)/d12 = {bound:.10g}; d12 = {inst.d12:.10g} vs "
        f"2 z_min sin(phi)/alpha = {d12_lower_bound(alpha, z_min=inst.z_min, phi=inst.phi):.10g}"))

    steps.append(_step(
        "t_sep_after_switch", "t_sep >= d12/u, so Q*(t) = g(d12) once t > t_sep",
        inst.t_sep, ">=", inst.t_switch))
    after = late[late > inst.t_sep * (1 + 1e-9)]
    q_after = np.array([inst.q_star(t) for t in after])
    single = np.asarray(pair_quality_bound(inst.u * after, phi=inst.phi))
    worst = float(np.max(single / (alpha * q_after)))
    steps.append(_step(
        "step2_separate_t3_t4",
        "for t > t_sep one camera on t3 and t4 gives <= 2 sin(phi)/(u t) < alpha Q*(t): "
        "max over sampled t of the ratio",
        worst, "<", 1.0,
        note=f"t_sep = {inst.t_sep:.10g}; at t_sep the two sides are equal: "
        f"2 sin(phi)/(u t_sep) = {2 * s / (inst.u * inst.t_sep):.10g} = alpha g(d12) = "
        f"{alpha * inst.q_late:.10g}"))
    steps.append(_step("tau_after_t_sep", "tau = 2 t_sep > t_sep", inst.tau, ">", inst.t_sep))
    steps.append(_step(
        "q_star_tau", "Q*(tau) = g(d12), computed exactly", inst.q_star_tau, "==", inst.q_late))

    if inst.far_count:
        steps.append(_step(
            "far_robots_distinct",
            "spacing > 2 z_min/alpha: at 0 the far targets and t1, t2 are watched by distinct "
            f"robots ({inst.far_count} pinned robots, none of them on t1 or t2)",
            float(inst.spacing), ">", 2.0 * inst.reach_0))
        steps.append(_step(
            "far_robots_cannot_reach_t3_t4",
            "the nearest far target is farther from t3 than reach at 0 + beta v tau + reach at "
            "tau: no pinned robot watches t3 or t4 at tau",
            inst.far_gap, ">", inst.reach_0 + inst.max_travel + inst.reach_tau,
            note=f"spacing + d12 + d23 = {inst.far_gap:.10g}; reach at 0 = {inst.reach_0:.10g}, "
            f"beta v tau = {inst.max_travel:.10g}, reach at tau = {inst.reach_tau:.10g}"))
    free = inst.k - inst.far_count
    steps.append(_step(
        "step3_pigeonhole",
        f"2 distinct robots on t1, t2 at 0 and 2 distinct on t3, t4 at tau, all among the "
        f"{free} unpinned robots, share a robot r: number of disjoint choices",
        _disjoint_pair_choices(free), "==", 0))
    steps.append(_step(
        "step3_travel",
        "r must travel >= d23 - 1/(alpha Q*(0)) - 1/(alpha Q*(tau)) > beta v tau, which it cannot",
        inst.required_travel, ">", inst.max_travel,
        note=f"d23 = {inst.d23:.10g}, reach at 0 = {inst.reach_0:.10g}, reach at tau = "
        f"{inst.reach_tau:.10g}, tau = {inst.tau:.10g}, beta v = {inst.max_speed:.10g}"))
    return Theorem1Verification(inst, tuple(steps))
