"""Theorem 1 made executable: the line instance that defeats every alpha-approximate tracker.

Theorem 1 (Tokekar, Isler and Franchi, Section IV). Let targets move at speed at most ``v``. For
every ``0 < alpha <= 1`` and ``beta > 0`` there are ``k = 3`` robots of maximum speed ``beta v``
and ``n = 4`` targets such that no algorithm, even one knowing all target motion, keeps the
bottleneck quality ``Q(t) >= alpha Q*(t)`` for all ``t``.

The construction (Fig. 2), for general minimum altitude ``z_min`` and half-angle of view ``phi``
(conventions in :mod:`mgc.theory.geometry`; ``s = sin(phi)``, ``g`` the group quality):

* targets on a line at ``t1 = 0``, ``t2 = d12``, ``t3 = d12 + d23`` (all still) and ``t4``
  leaving ``t3`` to the right at speed ``v``;
* ``Q*(0) = 1 / z_min`` (groups ``{t1}, {t2}, {t3, t4}``) and, when ``d23 >= d12``,
  ``Q*(t) = g(min(d12, v t))``; so ``Q*(t) = g(d12)`` for ``t >= d12 / v``. The paper's
  ``Q*(t) = sqrt(2) / d12`` is the closed form ``g(d12) = 2 s / d12``, which **needs**
  ``d12 >= 2 z_min tan(phi)`` (else the pair's camera sits at ``z_min`` and
  ``g(d12) = 1 / sqrt(d12**2 / 4 + z_min**2)``). Below, ``Q_late = g(d12)`` in general;
* step 1: one camera seeing ``t1`` and ``t2`` gives at most ``g(d12) <= 2 s / d12``; so
  ``d12 > 2 z_min s / alpha`` (the paper's ``sqrt(2) / alpha``) forces separate robots at ``t = 0``;
* step 2: one camera seeing ``t3`` and ``t4`` at time ``t`` gives at most ``2 s / (v t)``; so for
  ``t > t_sep = 2 s / (alpha v Q_late)`` (``= d12 / (alpha v)`` in the paper's regime) ALG needs
  separate robots for them;
* step 3: of 3 robots, the two serving ``t1, t2`` at 0 and the two serving ``t3, t4`` at ``tau``
  share one, ``r``. A camera giving quality ``>= q`` is within horizontal distance ``1 / q`` of the
  target, so ``r`` travels at least ``d23 - z_min / alpha - 1 / (alpha Q_late)`` by the critical
  time ``tau = 2 t_sep`` (``= 2 d12 / (alpha v)``, the paper's ``2 d12 / alpha``), but can travel
  at most ``beta v tau``. Choosing
  ``d23 > beta v tau + z_min / alpha + 1 / (alpha Q_late)`` (the paper's
  ``2 beta d12 / alpha + 1 / alpha + d12 / (sqrt(2) alpha)``) is a contradiction.

:func:`construct` picks ``d12 = (1 + margin) max(2 z_min s / alpha, 2 z_min tan(phi))`` (so
step 1 holds strictly *and* the paper's closed forms apply) and
``d23 = (1 + margin) max(beta v tau + z_min / alpha + 1 / (alpha Q_late), d12)`` (the ``d12`` term
keeps ``d23 >= d12``, which the paper's bound alone does not give when ``beta`` is small and
``alpha`` near 1). :func:`verify` checks every step with numbers, computing ``Q*`` exactly.

References: P. Tokekar, V. Isler and A. Franchi, IROS 2014, doi:10.1109/IROS.2014.6942986; the
construction follows S. Durocher's lower bound for kinetic k-centre (PhD thesis, University of
British Columbia, 2006).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from mgc.errors import InvalidArgumentError
from mgc.theory.geometry import check_geometry, group_quality, pair_quality_bound, q_star

__all__ = [
    "LineInstance",
    "Check",
    "Verification",
    "check_parameters",
    "d12_lower_bound",
    "regime_d12",
    "d23_lower_bound",
    "paper_d12_bound",
    "paper_d23_bound",
    "construct",
    "verify",
]

K_ROBOTS = 3
REL_TOL = 1e-12


def _real(name: str, value: Any) -> float:
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise InvalidArgumentError(name, value, "must be a real number") from None
    return x


def check_parameters(
    alpha: float, beta: float, *, z_min: float = 1.0, phi: float = math.pi / 4, v: float = 1.0
) -> tuple[float, float, float, float, float]:
    """Validate ``0 < alpha <= 1``, ``beta > 0``, ``z_min > 0``, ``0 < phi < pi/2``, ``v > 0``.

    Raises :class:`mgc.errors.InvalidArgumentError` naming the field and value.
    """
    a, b, s = _real("alpha", alpha), _real("beta", beta), _real("v", v)
    if not (0 < a <= 1):
        raise InvalidArgumentError("alpha", alpha, "must satisfy 0 < alpha <= 1")
    if not (math.isfinite(b) and b > 0):
        raise InvalidArgumentError("beta", beta, "must be a finite number > 0")
    if not (math.isfinite(s) and s > 0):
        raise InvalidArgumentError("v", v, "must be a finite number > 0")
    z, f = check_geometry(z_min, phi)
    return a, b, z, f, s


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


def _late(alpha: float, d12: float, z: float, f: float, v: float) -> tuple[float, float, float]:
    q_late = float(group_quality(d12, z_min=z, phi=f))
    t_sep = 2.0 * math.sin(f) / (alpha * v * q_late)
    return q_late, t_sep, 2.0 * t_sep


def d23_lower_bound(
    alpha: float,
    beta: float,
    d12: float,
    *,
    z_min: float = 1.0,
    phi: float = math.pi / 4,
    v: float = 1.0,
) -> float:
    """``beta v tau + z_min / alpha + 1 / (alpha g(d12))``: any ``d23`` above it makes step 3 hold.

    In the paper's regime (``d12 >= 2 z_min tan(phi)``) this is
    ``2 beta d12 / alpha + z_min / alpha + d12 / (2 sin(phi) alpha)``.
    """
    a, b, z, f, s = check_parameters(alpha, beta, z_min=z_min, phi=phi, v=v)
    q_late, _, tau = _late(a, float(d12), z, f, s)
    return b * s * tau + z / a + 1.0 / (a * q_late)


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
    """The Theorem 1 line instance: 3 robots of speed ``beta v``, 4 targets on a line.

    Targets start at ``(0, d12, d12 + d23, d12 + d23)`` with velocities ``(0, 0, 0, v)``.
    Derived quantities are properties; see the module docstring for their meaning.
    """

    alpha: float
    beta: float
    d12: float
    d23: float
    z_min: float = 1.0
    phi: float = math.pi / 4
    v: float = 1.0
    margin: float | None = None

    def __post_init__(self) -> None:
        check_parameters(self.alpha, self.beta, z_min=self.z_min, phi=self.phi, v=self.v)
        for name in ("d12", "d23"):
            value = _real(name, getattr(self, name))
            if not (math.isfinite(value) and value > 0):
                raise InvalidArgumentError(name, getattr(self, name), "must be a finite number > 0")

    k: int = field(default=K_ROBOTS, init=False)

    @property
    def initial_positions(self) -> tuple[float, float, float, float]:
        """``t1..t4`` at time 0."""
        t3 = self.d12 + self.d23
        return (0.0, self.d12, t3, t3)

    @property
    def velocities(self) -> tuple[float, float, float, float]:
        """``t1..t4`` velocities (only ``t4`` moves)."""
        return (0.0, 0.0, 0.0, self.v)

    def target_positions(self, t: ArrayLike) -> NDArray[np.float64]:
        """Positions of ``t1..t4`` at time(s) ``t``: shape ``(..., 4)``."""
        t = np.asarray(t, dtype=float)
        return np.asarray(self.initial_positions) + t[..., None] * np.asarray(self.velocities)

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
        """``g(d12)``: one camera's best over ``t1, t2``, and ``Q*(t)`` for ``t >= d12/v``."""
        return float(group_quality(self.d12, z_min=self.z_min, phi=self.phi))

    @property
    def in_paper_regime(self) -> bool:
        """Whether ``d12 >= 2 z_min tan(phi)``, so that ``q_late = 2 sin(phi) / d12``."""
        return self.d12 >= regime_d12(z_min=self.z_min, phi=self.phi) * (1 - REL_TOL)

    @property
    def t_switch(self) -> float:
        """``d12 / v``: from then on ``Q*`` pairs ``t1`` with ``t2``."""
        return self.d12 / self.v

    @property
    def t_sep(self) -> float:
        """After ``t_sep = 2 sin(phi) / (alpha v q_late)`` ALG must watch ``t3, t4`` separately."""
        return _late(self.alpha, self.d12, self.z_min, self.phi, self.v)[1]

    @property
    def tau(self) -> float:
        """The critical time ``2 t_sep`` (``= 2 d12 / (alpha v)`` in the paper's regime)."""
        return 2.0 * self.t_sep

    @property
    def q_star_tau(self) -> float:
        """``Q*(tau)``, computed exactly."""
        return self.q_star(self.tau)

    @property
    def reach_0(self) -> float:
        """``1 / (alpha Q*(0))``: a robot serving ``t1`` or ``t2`` at 0 is this close to it."""
        return 1.0 / (self.alpha * self.q_star_0)

    @property
    def reach_tau(self) -> float:
        """``1 / (alpha Q*(tau))``: a robot serving ``t3`` or ``t4`` at ``tau`` is this close."""
        return 1.0 / (self.alpha * self.q_star_tau)

    @property
    def required_travel(self) -> float:
        """``d23 - reach_0 - reach_tau``: the distance robot ``r`` must cover by ``tau``."""
        return self.d23 - self.reach_0 - self.reach_tau

    @property
    def max_travel(self) -> float:
        """``beta v tau``: the distance a robot can cover by ``tau``."""
        return self.max_speed * self.tau

    def q_star(self, t: float) -> float:
        """``Q*(t)`` computed exactly by :func:`mgc.theory.geometry.q_star`."""
        return q_star(self.target_positions(t), self.k, z_min=self.z_min, phi=self.phi)

    def q_star_closed_form(self, t: ArrayLike) -> NDArray[np.float64] | float:
        """``g(min(d12, d23, v t))``: the closed form of ``Q*(t)`` for this instance."""
        t = np.asarray(t, dtype=float)
        w = np.minimum(np.minimum(self.d12, self.d23), self.v * t)
        return group_quality(w, z_min=self.z_min, phi=self.phi)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready description: parameters, derived times and qualities, targets."""
        names = ("t1", "t2", "t3", "t4")
        return {
            "alpha": self.alpha,
            "beta": self.beta,
            "z_min": self.z_min,
            "phi": self.phi,
            "v": self.v,
            "margin": self.margin,
            "k": self.k,
            "robot_max_speed": self.max_speed,
            "d12": self.d12,
            "d23": self.d23,
            "tau": self.tau,
            "t_switch": self.t_switch,
            "t_sep": self.t_sep,
            "q_star_0": self.q_star_0,
            "q_star_tau": self.q_star_tau,
            "in_paper_regime": self.in_paper_regime,
            "targets": [
                {"name": nm, "position": p, "velocity": u}
                for nm, p, u in zip(names, self.initial_positions, self.velocities)
            ],
        }


def construct(
    alpha: float,
    beta: float,
    *,
    z_min: float = 1.0,
    phi: float = math.pi / 4,
    v: float = 1.0,
    margin: float = 0.1,
) -> LineInstance:
    """The Theorem 1 instance for ``alpha``, ``beta``, ``z_min``, ``phi``.

    ``d12 = (1 + margin) max(2 z_min sin(phi) / alpha, 2 z_min tan(phi))`` and
    ``d23 = (1 + margin) max(d23_lower_bound(alpha, beta, d12), d12)``. Any ``margin > 0`` makes
    every inequality of the proof strict; :func:`verify` checks them.

    >>> inst = construct(0.5, 1.0)
    >>> round(inst.d12, 6), round(inst.tau, 6), verify(inst).ok
    (3.11127, 12.445079, True)
    """
    a, b, z, f, s = check_parameters(alpha, beta, z_min=z_min, phi=phi, v=v)
    m = _real("margin", margin)
    if not (math.isfinite(m) and m > 0):
        raise InvalidArgumentError("margin", margin, "must be a finite number > 0")
    d12 = (1.0 + m) * max(d12_lower_bound(a, z_min=z, phi=f), regime_d12(z_min=z, phi=f))
    d23 = (1.0 + m) * max(d23_lower_bound(a, b, d12, z_min=z, phi=f, v=s), d12)
    return LineInstance(a, b, d12, d23, z_min=z, phi=f, v=s, margin=m)


_RELATIONS = {
    "<": lambda x, y: x < y,
    "<=": lambda x, y: x <= y * (1 + REL_TOL) + REL_TOL,
    "==": lambda x, y: math.isclose(x, y, rel_tol=1e-9, abs_tol=1e-12),
    ">=": lambda x, y: x >= y * (1 - REL_TOL) - REL_TOL,
    ">": lambda x, y: x > y,
}


@dataclass(frozen=True)
class Check:
    """One verified step: ``lhs relation rhs``, whether it holds, and what it means.

    ``essential`` checks are steps the proof needs; the others (the paper's closed forms) are
    reported but do not decide :attr:`Verification.ok`.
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
        return asdict(self)

    def __str__(self) -> str:
        mark = "ok  " if self.holds else ("FAIL" if self.essential else "no  ")
        text = (f"[{mark}] {self.name}: {self.claim}\n"
                f"       {self.lhs:.10g} {self.relation} {self.rhs:.10g}")
        return text + (f"\n       ({self.note})" if self.note else "")


def _check(name, claim, lhs, relation, rhs, *, essential=True, note="") -> Check:
    lhs, rhs = float(lhs), float(rhs)
    holds = bool(_RELATIONS[relation](lhs, rhs))
    return Check(name, claim, lhs, relation, rhs, holds, essential, note)


@dataclass(frozen=True)
class Verification:
    """All checks of the proof for one instance; ``ok`` when every essential check holds."""

    instance: LineInstance
    checks: tuple[Check, ...]

    @property
    def ok(self) -> bool:
        return all(c.holds for c in self.checks if c.essential)

    @property
    def failures(self) -> tuple[Check, ...]:
        return tuple(c for c in self.checks if c.essential and not c.holds)

    def check(self, name: str) -> Check:
        for c in self.checks:
            if c.name == name:
                return c
        raise KeyError(name)

    def to_dict(self) -> dict[str, Any]:
        return {"ok": self.ok, "checks": [c.to_dict() for c in self.checks]}


def verify(instance: LineInstance, *, samples: int = 200) -> Verification:
    """Check, with numbers, every step of the proof of Theorem 1 for ``instance``.

    ``Q*`` is computed exactly (:func:`mgc.theory.geometry.q_star`) at ``t = 0`` and at
    ``samples`` times in ``(d12 / v, 4 tau]``; the rest are the inequalities of the proof.
    """
    inst = instance
    s = math.sin(inst.phi)
    checks: list[Check] = []
    alpha = inst.alpha

    q0 = inst.q_star(0.0)
    checks.append(_check(
        "q_star_0", "Q*(0) = 1/z_min: groups {t1}, {t2}, {t3, t4}, t3 and t4 coincide",
        q0, "==", 1.0 / inst.z_min))

    late = np.unique(np.concatenate([
        inst.t_switch * (1.0 + np.geomspace(1e-9, 1.0, samples // 2)),
        np.linspace(inst.t_switch, 4.0 * inst.tau, samples - samples // 2 + 1)[1:],
        [inst.t_sep, inst.t_sep * (1.0 + 1e-6), inst.tau],
    ]))
    q_late_exact = np.array([inst.q_star(t) for t in late])
    dev = float(np.max(np.abs(q_late_exact - inst.q_late) / inst.q_late))
    checks.append(_check(
        "q_star_late", "Q*(t) = g(d12) for every sampled t > d12/v (needs d23 >= d12)",
        dev, "<=", 1e-12, note=f"g(d12) = {inst.q_late:.10g}; max relative deviation over "
        f"{late.size} times in ({inst.t_switch:.6g}, {4 * inst.tau:.6g}]"))
    checks.append(_check(
        "d23_ge_d12", "d23 >= d12, so the late optimum pairs t1 with t2", inst.d23, ">=", inst.d12))
    checks.append(_check(
        "paper_closed_form",
        "d12 >= 2 z_min tan(phi), so g(d12) = 2 sin(phi)/d12 (the paper's sqrt(2)/d12)",
        inst.d12, ">=", regime_d12(z_min=inst.z_min, phi=inst.phi), essential=False,
        note=f"g(d12) = {inst.q_late:.10g}, 2 sin(phi)/d12 = {2 * s / inst.d12:.10g}; below the "
        "regime the general form g(d12) is used throughout"))

    bound = float(pair_quality_bound(inst.d12, phi=inst.phi))
    checks.append(_check(
        "step1_separate_t1_t2",
        "one camera on t1 and t2 gives <= g(d12) < alpha Q*(0): ALG watches them separately at 0",
        inst.q_late, "<", alpha * q0,
        note=f"g(d12) <= 2 sin(phi)/d12 = {bound:.10g}; d12 = {inst.d12:.10g} vs "
        f"2 z_min sin(phi)/alpha = {d12_lower_bound(alpha, z_min=inst.z_min, phi=inst.phi):.10g}"))

    checks.append(_check(
        "t_sep_after_switch", "t_sep >= d12/v, so Q*(t) = g(d12) once t > t_sep",
        inst.t_sep, ">=", inst.t_switch))
    after = late[late > inst.t_sep * (1 + 1e-9)]
    q_after = np.array([inst.q_star(t) for t in after])
    single = np.asarray(pair_quality_bound(inst.v * after, phi=inst.phi))
    worst = float(np.max(single / (alpha * q_after)))
    checks.append(_check(
        "step2_separate_t3_t4",
        "for t > t_sep one camera on t3 and t4 gives <= 2 sin(phi)/(v t) < alpha Q*(t): "
        "max over sampled t of the ratio",
        worst, "<", 1.0,
        note=f"t_sep = {inst.t_sep:.10g}; at t_sep the two sides are equal: "
        f"2 sin(phi)/(v t_sep) = {2 * s / (inst.v * inst.t_sep):.10g} = alpha g(d12) = "
        f"{alpha * inst.q_late:.10g}"))

    robots = range(inst.k)
    disjoint = sum(
        1
        for a in itertools.permutations(robots, 2)
        for b in itertools.permutations(robots, 2)
        if not set(a) & set(b)
    )
    checks.append(_check(
        "step3_pigeonhole",
        "2 distinct robots on t1, t2 at 0 and 2 distinct on t3, t4 at tau share a robot r: "
        "number of disjoint choices among 3 robots", disjoint, "==", 0))
    checks.append(_check("tau_after_t_sep", "tau = 2 t_sep > t_sep", inst.tau, ">", inst.t_sep))
    checks.append(_check(
        "q_star_tau", "Q*(tau) = g(d12), computed exactly", inst.q_star_tau, "==", inst.q_late))
    checks.append(_check(
        "step3_travel",
        "r must travel >= d23 - 1/(alpha Q*(0)) - 1/(alpha Q*(tau)) > beta v tau, which it cannot",
        inst.required_travel, ">", inst.max_travel,
        note=f"d23 = {inst.d23:.10g}, reach at 0 = {inst.reach_0:.10g}, reach at tau = "
        f"{inst.reach_tau:.10g}, tau = {inst.tau:.10g}, beta v = {inst.max_speed:.10g}"))
    return Verification(inst, tuple(checks))
