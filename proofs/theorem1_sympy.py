"""Theorem 1 for every k >= 3, every inequality of the proof, proved symbolically with sympy.

Run alone: ``python proofs/theorem1_sympy.py`` (exit status 0 only when every claim is proved).

What is proved. With ``d12``, ``d23`` and the far targets' spacing ``D`` the functions of the
parameters chosen by :func:`mgc.theory.theorem1.construct`,

    d12 = (1 + m) max(2 z sin(phi) / alpha, 2 z tan(phi)),
    tau = 2 d12 / (alpha v),
    B   = rho tau + z / alpha + d12 / (2 sin(phi) alpha),
    d23 = (1 + m) max(B, d12),
    D   = (1 + m) max(2 z / alpha, d12)            (k > 3 only),

every inequality the proof uses (``proofs/theorem1.md``) holds for **all** ``0 < alpha <= 1``,
margins ``m > 0``, moving-target speeds ``v > 0``, robot speeds ``rho > 0`` (the robots' ``beta``
times the targets' maximum speed; independent of ``v``, so both the paper's instance, where
``t4`` moves at the maximum speed, and the matched one, where it moves at ``min(1, beta)`` times
it, are covered), minimum altitudes ``z > 0`` and half-angles ``0 < phi < pi/2`` -- and,
separately, in the paper's case ``z = 1``, ``phi = pi/4`` with exact ``sqrt(2)``. The number of
robots ``k`` enters only through the pigeonhole step (``k - 3`` pinned robots leave 3), which
is not an inequality; the inequalities for the far targets do not depend on ``k``.

How. Each region is parametrised by free positive / non-negative variables:

* ``phi``: ``tan(phi / 2) = 1 / (1 + u)`` with ``u > 0``, so ``sin`` and ``cos`` are rational
  in ``u``;
* ``alpha``: the ``max`` in ``d12`` splits ``(0, 1]`` at ``cos(phi)``. Case A,
  ``alpha = cos(phi) / (1 + a)`` with ``a >= 0`` covers ``(0, cos(phi)]``; case B,
  ``alpha = (1 + cos(phi) w) / (1 + w)`` with ``w >= 0`` covers ``(cos(phi), 1]`` (``w = 0`` is
  ``alpha = 1``);
* times after ``t_sep`` are ``t_sep (1 + e)`` with ``e > 0``; ``d23 = (1 + m)(B + f)`` with
  ``f >= 0`` covers both branches of its ``max``; ``D = (1 + m)(2 z / alpha + g_1)`` and
  ``D = (1 + m)(d12 + g_2)`` with ``g_1, g_2 >= 0`` are both true of the construction's ``D``
  (a maximum is at least each of its terms);

and each claim ``E > 0`` becomes a rational function whose numerator and denominator have only
non-negative coefficients (:mod:`mgc.theory.certificates`) -- a proof for the whole region.

The logical steps that are not inequalities (``k + 1`` targets on ``k`` robots means a robot
watches two; two 2-subsets of 3 robots intersect; optimal groups on a line are contiguous) are
argued in :mod:`mgc.theory.theorem1` and ``proofs/theorem1.md`` and checked numerically by
:func:`mgc.theory.theorem1.verify_theorem1`.

Remarks proved here as well: the paper's ``Q*(tau) = sqrt(2) / d12`` needs ``d12 >= 2`` (with
``alpha = 1`` its bound ``d12 > sqrt(2)`` admits ``d12 = 3/2``, where ``Q* = 4/5``, not
``2 sqrt(2) / 3``); and the paper's ``d23`` bound alone can leave ``d23 < d12`` (``alpha = 1``,
``beta = 1/100``, ``d12 = 4``), which is why ``construct`` takes ``max(B, d12)``.
"""

from __future__ import annotations

import sys

import sympy as sp

from mgc.theory.certificates import Certificate, identity, positivity

u, z, beta, v, m, e, a, w, f, d, ez, rho, g1, g2 = sp.symbols(
    "u z beta v m e a w f d e_z rho g_1 g_2", positive=True)


def _trig_of_u(u_: sp.Expr) -> tuple[sp.Expr, sp.Expr]:
    t = 1 / (1 + u_)
    return 2 * t / (1 + t**2), (1 - t**2) / (1 + t**2)


def _claims(
    label: str, s: sp.Expr, c: sp.Expr, zz: sp.Expr, params: list, case: str
) -> list[Certificate]:
    """All claims for one region: ``case`` is ``"A"`` (alpha <= cos phi) or ``"B"``."""
    T = s / c
    if case == "A":
        alpha = c / (1 + a)
        d12 = (1 + m) * 2 * zz * s / alpha
        nonneg = [a]
        branch = 2 * zz * s / alpha - 2 * zz * T
    else:
        alpha = (1 + c * w) / (1 + w)
        d12 = (1 + m) * 2 * zz * T
        nonneg = [w]
        branch = 2 * zz * T - 2 * zz * s / alpha
    pos = [p for p in params if isinstance(p, sp.Symbol)]
    tag = f"{label}/{case}"

    def P(name, claim, expr, *, extra_pos=(), extra_nonneg=(), strict=True):
        return positivity(f"{tag}: {name}", claim, expr, positive=pos + list(extra_pos),
                          nonnegative=nonneg + list(extra_nonneg), strict=strict)

    q_late = 2 * s / d12  # valid by the two regime claims below
    t_switch = d12 / v
    t_sep = 2 * s / (alpha * v * q_late)
    tau = 2 * t_sep
    B = rho * tau + zz / alpha + 1 / (alpha * q_late)
    reach_0, reach_tau = zz / alpha, 1 / (alpha * q_late)
    d23 = (1 + m) * (B + f)
    t = t_sep * (1 + e)
    out = [
        P("alpha > 0", "the parametrised alpha is positive", alpha),
        P("alpha <= 1", "the parametrised alpha is at most 1", 1 - alpha, strict=False),
        P("branch of max in d12", "this case's term is the larger one in max(...)", branch,
          strict=False),
        P("regime d12 >= 2 z tan(phi)", "d12 - 2 z tan(phi) >= 0", d12 - 2 * zz * T, strict=False),
        P("pair camera above z_min", "d12 / (2 tan(phi)) - z >= 0: the pair's camera flies at "
          "d12 / (2 tan(phi)) >= z_min", d12 / (2 * T) - zz, strict=False),
        identity(f"{tag}: closed form g(d12) = 2 sin(phi)/d12",
                 "(d12/2)^2 + (d12/(2 tan(phi)))^2 = (d12/(2 sin(phi)))^2",
                 (d12 / 2) ** 2 + (d12 / (2 * T)) ** 2, (d12 / (2 * s)) ** 2),
        P("step 1", "alpha Q*(0) - g(d12) = alpha/z - 2 sin(phi)/d12 > 0: t1, t2 on separate "
          "robots at time 0", alpha / zz - q_late),
        identity(f"{tag}: t_sep = d12/(alpha v)", "2 sin(phi)/(alpha v g(d12)) = d12/(alpha v)",
                 t_sep, d12 / (alpha * v)),
        P("t_sep >= d12/v", "t_sep - d12/v >= 0, so Q*(t) = g(d12) after t_sep", t_sep - t_switch,
          strict=False),
        P("step 2", "alpha g(d12) - 2 sin(phi)/(v t) > 0 for t = t_sep (1 + e), e > 0: t3, t4 on "
          "separate robots", alpha * q_late - 2 * s / (v * t), extra_pos=[e]),
        P("step 2, late optimum", "v t - d12 > 0 for t > t_sep", v * t - d12, extra_pos=[e]),
        identity(f"{tag}: tau = 2 d12/(alpha v)", "tau = 2 t_sep = 2 d12/(alpha v)", tau,
                 2 * d12 / (alpha * v)),
        P("tau > t_sep", "tau - t_sep > 0", tau - t_sep),
        P("step 3, travel", "d23 - z/alpha - 1/(alpha g(d12)) - rho tau > 0 for "
          "d23 = (1 + m)(B + f), f >= 0", d23 - reach_0 - reach_tau - rho * tau,
          extra_nonneg=[f]),
        P("d23 > d12", "(1 + m) d12 - d12 > 0, and d23 = (1 + m) max(B, d12) >= (1 + m) d12",
          (1 + m) * d12 - d12),
        # k > 3: the far targets (spacing D = (1 + m) max(2 z/alpha, d12)).
        P("far targets alone", "D - d12 > 0 for D = (1 + m)(d12 + g_2), g_2 >= 0: a group "
          "holding a far target is wider than the optimum's d12", (1 + m) * (d12 + g2) - d12,
          extra_nonneg=[g2]),
        P("far robots distinct", "D - 2 z/alpha > 0 for D = (1 + m)(2 z/alpha + g_1), "
          "g_1 >= 0: the far targets and t1, t2 are watched by distinct robots at 0",
          (1 + m) * (2 * zz / alpha + g1) - 2 * reach_0, extra_nonneg=[g1]),
        P("far robots cannot reach t3, t4", "D + d12 + d23 - z/alpha - rho tau - "
          "1/(alpha g(d12)) > 0 for D = (1 + m)(2 z/alpha + g_1), d23 = (1 + m)(B + f): no "
          "pinned robot watches t3 or t4 at tau",
          (1 + m) * (2 * zz / alpha + g1) + d12 + d23 - reach_0 - rho * tau - reach_tau,
          extra_nonneg=[f, g1]),
    ]
    return out


def _general_lemmas() -> list[Certificate]:
    s, c = _trig_of_u(u)
    T = s / c
    zc = d / (2 * T) + ez
    return [
        identity("trig: sin^2 + cos^2 = 1", "the u-parametrisation is a point of the unit circle",
                 s**2 + c**2, sp.Integer(1)),
        positivity("trig: 0 < phi < pi/2", "sin(phi) > 0 and cos(phi) > 0 for every u > 0",
                   s * c, positive=[u]),
        positivity("pair lemma", "a camera at altitude Z >= d/(2 tan(phi)) seeing two targets d "
                   "apart is >= d/(2 sin(phi)) from the farther: "
                   "(d/2)^2 + Z^2 - (d/(2 sin(phi)))^2 >= 0 for Z = d/(2 tan(phi)) + e_z, "
                   "e_z >= 0; so one camera gives a pair at most "
                   "2 sin(phi)/d",
                   (d / 2) ** 2 + zc**2 - (d / (2 * s)) ** 2, positive=[u, d], nonnegative=[ez],
                   strict=False),
        identity("Q*(0) = 1/z_min", "g(0) = 1/sqrt(0 + z^2) = 1/z (t3 and t4 coincide)",
                 1 / sp.sqrt(z**2), 1 / z),
    ]


def _paper_identities() -> list[Certificate]:
    r2 = sp.sqrt(2)
    s = c = r2 / 2
    alpha = sp.symbols("alpha", positive=True)
    d12 = sp.symbols("d12", positive=True)
    tau = 2 * d12 / alpha
    su, cu = _trig_of_u(r2)
    q_paper = 1 / sp.sqrt(sp.Rational(9, 16) + 1)
    B_paper = 2 * sp.Rational(1, 100) * 4 + 1 + 4 / r2
    return [
        identity("paper: phi = pi/4 is u = sqrt(2) (sin)", "sin of the parametrisation at "
                 "u = sqrt(2) is sqrt(2)/2", su, r2 / 2),
        identity("paper: phi = pi/4 is u = sqrt(2) (cos)", "cos of the parametrisation at "
                 "u = sqrt(2) is sqrt(2)/2", cu, r2 / 2),
        identity("paper: d12 bound", "2 z sin(phi)/alpha = sqrt(2)/alpha at z = 1, phi = pi/4",
                 2 * s / alpha, r2 / alpha),
        identity("paper: regime", "2 z tan(phi) = 2 at z = 1, phi = pi/4", 2 * s / c,
                 sp.Integer(2)),
        identity("paper: d23 bound", "beta v tau + z/alpha + d12/(2 sin(phi) alpha) = "
                 "2 beta d12/alpha + 1/alpha + d12/(sqrt(2) alpha)",
                 beta * tau + 1 / alpha + d12 / (2 * s * alpha),
                 2 * beta * d12 / alpha + 1 / alpha + d12 / (r2 * alpha)),
        positivity("remark: d12 > sqrt(2)/alpha is not enough", "alpha = 1, d12 = 3/2: "
                   "sqrt(2)/d12 - Q*(tau) = 2 sqrt(2)/3 - 4/5 > 0, the paper's form overstates Q*",
                   2 * r2 / 3 - q_paper, positive=[]),
        identity("remark: Q* at d12 = 3/2", "g(3/2) = 1/sqrt((3/4)^2 + 1) = 4/5 (camera at z_min)",
                 q_paper, sp.Rational(4, 5)),
        positivity("remark: paper's d23 bound can be < d12", "alpha = 1, beta = 1/100, d12 = 4: "
                   "d12 - (2 beta d12 + 1 + d12/sqrt(2)) > 0", 4 - B_paper, positive=[]),
    ]


def certificates() -> list[Certificate]:
    """Every certificate: general lemmas, both cases in general and in the paper's case."""
    out = _general_lemmas()
    s, c = _trig_of_u(u)
    for case in ("A", "B"):
        out += _claims("general z_min, phi", s, c, z, [u, z, rho, v, m], case)
    r2 = sp.sqrt(2)
    for case in ("A", "B"):
        out += _claims("paper z_min=1, phi=pi/4", r2 / 2, r2 / 2, sp.Integer(1), [rho, v, m],
                       case)
    out += _paper_identities()
    return out


def check() -> list[str]:
    """Names of the claims that could not be proved (empty when all hold)."""
    return [str(c) for c in certificates() if not c.holds]


def main() -> int:
    certs = certificates()
    for cert in certs:
        print(cert)
    failed = [c for c in certs if not c.holds]
    print(f"\n{len(certs) - len(failed)} of {len(certs)} claims proved symbolically "
          f"(sympy {sp.__version__}).")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())
