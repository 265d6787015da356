"""LP rounding with the 1 - 1/e guarantee: ``lp-round``.

Solve the LP relaxation (:func:`mgc.solvers.lp.lp`), read its fractional solution s
(``s_c >= 0``, ``sum_{c of robot j} s_c = 1``), and round it by the method of conditional
expectations applied to *independent rounding* (robot j takes candidate c with probability
s_c, independently of the other robots).

Closed form of the expectation
------------------------------
Fix a target i with distinct positive qualities ``l_1 > l_2 > ... > l_r`` (``l_{r+1} = 0``)
among its candidates, and let ``F_j(l) = sum of p_c over robot j's candidates c with
q_ci >= l`` (the probability that robot j gives i quality at least l). With independent
choices the quality i receives, ``max_j q_i(R_j(sigma(j)))``, has expectation

    E_i(p) = sum_a (l_a - l_{a+1}) * (1 - prod_j (1 - F_j(l_a))),                    (1)

and ``Phi(p) = sum_i E_i(p)`` is the expected objective (:func:`expected_value`). The LP's
value at s is the same sum with ``1 - prod_j (1 - F_j)`` replaced by ``min(1, sum_j F_j)``
(the optimal y of the assignment formulation fills the best qualities first):

    L(s) = sum_i sum_a (l_a - l_{a+1}) * min(1, sum_j F_j(l_a))                      (2)

(:func:`lp_value`). Fixing robot j to candidate x changes (1) only through ``F_j``; what
depends on x is the *expected marginal gain* ``score(x) = sum_{i in R_j(x)} E[(q_xi -
max_{j' != j} q_i(R_j'))^+] = sum_i int_0^{q_xi} prod_{j' != j} (1 - F_j'(l)) dl``, so
``Phi(p with robot j fixed to x) = const_j + score(x)``.

Theorem (Ageev and Sviridenko 2004; Calinescu, Chekuri, Pal and Vondrak 2007/2011)
------------------------------------------------------------------------------------
For every fractional s in the robots' simplices,

    f(sigma) >= Phi(s) >= (1 - (1 - 1/r)^r) * L(s) >= (1 - 1/e) * L(s),

where sigma is the assignment returned by :func:`lp_round` and r is the largest number of
robots that can see one target. Proof. Per threshold, with ``t = sum_j F_j(l_a)`` and
``F_j <= 1``: ``1 - prod_j (1 - F_j) >= 1 - (1 - t/r)^r >= (1 - (1 - 1/r)^r) min(1, t)``
(AM-GM, then concavity of ``1 - (1 - t/r)^r`` on [0, 1] and monotonicity above 1), which
compares (1) with (2) term by term (the Goemans-Williamson / Ageev-Sviridenko argument for
coverage). Derandomisation: ``Phi(p) = sum_x p_jx Phi(p | j -> x)``, so choosing for each robot
in turn the x of largest conditional expectation never lowers Phi; when every robot is fixed
Phi is f of the assignment. With s an optimal LP solution ``L(s) = LP >= OPT``, hence

    objective >= (1 - 1/e) * LP >= (1 - 1/e) * OPT,

and the bound reported is LP's certified ``B(w)`` of :func:`mgc.dual_bound` (w the LP duals,
carried as the certificate), so ``objective / bound`` is a proven ratio. The factor 1 - 1/e
is tight for the LP (the ``lp_gap`` family: OPT / LP = 1 - (1 - 1/k)^k).

Floating point. HiGHS returns s up to its feasibility tolerance (1e-7): s is clipped to
[0, 1] and renormalised per robot, so ``L(s)`` equals the LP optimum to about 1e-7
(relative); the derandomisation steps are exact up to rounding (a probability within 1e-12
of 1 counts as certain). ``stats`` carries L(s), Phi(s), the factor for r and the
achieved ratio, so the inequality can be checked on every result.

References: A. A. Ageev and M. I. Sviridenko, "Pipage rounding: a new method of constructing
algorithms with proven performance guarantee", J. Comb. Optim. 8 (2004) 307-328,
doi:10.1023/B:JOCO.0000038913.96607.c2. G. Calinescu, C. Chekuri, M. Pal and J. Vondrak,
"Maximizing a submodular set function subject to a matroid constraint", IPCO 2007,
doi:10.1007/978-3-540-72792-7_15, and SIAM J. Comput. 40 (2011) 1740-1766,
doi:10.1137/080733991 (pipage rounding over a matroid; for a partition matroid independent
rounding per part suffices, as above).

Running time: one LP solve, then for each robot j one vectorised pass over the entries of
the targets robot j sees: O(sum_i deg(i) * robots(i) * log) in all, where deg(i) is the
number of candidates seeing target i -- at most O(k * nnz log nnz), far less on geometric
instances.
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from mgc._csr import concat_ranges
from mgc.errors import InvalidArgumentError
from mgc.instance import Instance
from mgc.objective import evaluate
from mgc.result import Result, Status
from mgc.solvers import lp as lp_module
from mgc.solvers._prepare import combine, greedy_kernel, highs
from mgc.solvers.greedy import greedy
from mgc.solvers.highs import check_options
from mgc.solvers.registry import Guarantee, Method, lp_factor

__all__ = ["lp_round", "round_relaxation", "expected_value", "lp_value", "derandomize", "guarantee_factor",
           "ONE_MINUS_INV_E"]

#: 1 - 1/e, the guarantee of ``lp-round`` relative to the LP optimum.
ONE_MINUS_INV_E = 1.0 - math.exp(-1.0)

#: A probability within this of 1 counts as certain (its complement is taken as 0).
_ZERO = 1e-12


def guarantee_factor(instance: Instance) -> float:
    """``1 - (1 - 1/r)^r`` with r the most robots that see (positively) any one target.

    The per-instance factor of the rounding theorem: ``Phi(s) >= factor * L(s)``; it is 1
    when no target is shared and at least 1 - 1/e always.
    """
    if not (instance.data > 0).any():
        return 1.0
    r = int(instance.robots_per_target.max())
    return 1.0 - (1.0 - 1.0 / r) ** r


class _ByTarget:
    """The stored qualities sorted by (target, quality descending), with per-entry widths.

    ``width[e]`` is ``q_e - q_{next entry of the same target}`` (``q_e`` for the last one):
    the length of the quality interval on which entry e is the lowest level reached.
    """

    def __init__(self, instance: Instance) -> None:
        n = instance.n_targets
        self.instance = instance
        q_all = instance.data
        t_all = instance.indices.astype(np.int64)
        order = np.lexsort((-q_all, t_all))
        self.order = order
        self.t = t_all[order]
        self.q = q_all[order]
        self.cand = instance.entry_candidate[order]
        self.robot = instance.entry_robot[order]
        counts = np.bincount(self.t, minlength=n)
        self.tptr = np.zeros(n + 1, dtype=np.int64)
        np.cumsum(counts, out=self.tptr[1:])
        nxt = np.zeros(self.q.size)
        if self.q.size > 1:
            same = self.t[1:] == self.t[:-1]
            nxt[:-1] = np.where(same, self.q[1:], 0.0)
        self.width = self.q - nxt
        self.seg_start = self.tptr[self.t] if self.q.size else np.zeros(0, dtype=np.int64)


def _segment_cumsum(values: np.ndarray, group_start: np.ndarray) -> np.ndarray:
    """Inclusive cumulative sums that restart at every index where ``group_start`` is True.

    Each group's running sum starts again near zero (the previous group's total is taken
    off at the group's first element), so rounding errors scale with one group's
    magnitude, not with the whole array's.
    """
    values = np.asarray(values, dtype=np.float64)
    if values.size == 0:
        return values.copy()
    starts = np.flatnonzero(group_start)
    if starts.size == 0 or starts[0] != 0:
        starts = np.r_[0, starts]
    totals = np.add.reduceat(values, starts)
    shifted = values.copy()
    shifted[starts[1:]] -= totals[:-1]
    return np.cumsum(shifted)


def _survival(t: np.ndarray, robot: np.ndarray, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For entries sorted by (target, quality desc): log prod_j (1 - F_j) and the count of
    robots with F_j = 1, each *after* the entry, within its target.

    ``p`` is each entry's probability (of its candidate being chosen).
    """
    m = t.size
    if m == 0:
        return np.zeros(0), np.zeros(0, dtype=np.int64)
    pos = np.arange(m)
    grp = np.lexsort((pos, robot, t))  # group the entries of one (target, robot), keep order
    tg, rg = t[grp], robot[grp]
    start = np.ones(m, dtype=bool)
    start[1:] = (tg[1:] != tg[:-1]) | (rg[1:] != rg[:-1])
    f_after = np.empty(m)
    f_after[grp] = _segment_cumsum(p[grp], start)
    f_before = f_after - p
    f_before[grp[start]] = 0.0  # exact zero at a group's first entry

    def parts(f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        rest = 1.0 - f
        zero = rest <= _ZERO
        return np.where(zero, 0.0, np.log(np.where(zero, 1.0, rest))), zero.astype(np.int64)

    la, za = parts(f_after)
    lb, zb = parts(f_before)
    tstart = np.ones(m, dtype=bool)
    tstart[1:] = t[1:] != t[:-1]
    log_a = _segment_cumsum(la - lb, tstart)
    zeros = np.rint(_segment_cumsum((za - zb).astype(np.float64), tstart)).astype(np.int64)
    return log_a, zeros


def _candidate_probabilities(instance: Instance, s: Any) -> np.ndarray:
    p = np.clip(np.asarray(s, dtype=np.float64).ravel(), 0.0, 1.0)
    if p.shape != (instance.n_candidates,):

        raise InvalidArgumentError("s", p.shape, f"must have {instance.n_candidates} entries")
    sums = np.add.reduceat(p, instance.offsets[:-1])
    counts = instance.trajectory_counts
    bad = sums <= 0
    if bad.any():  # a robot with no mass: uniform (never happens with an LP solution)
        p[np.isin(instance.robot_of, np.flatnonzero(bad))] = 1.0
        sums = np.where(bad, counts, sums)
    return p / np.repeat(sums, counts)


def expected_value(instance: Instance, p: Any) -> float:
    """Phi(p): the expected objective when robot j takes candidate c with probability p_c,
    independently (formula (1) of the module docstring).

    ``p`` has one entry per candidate; it is clipped to [0, 1] and normalised per robot.
    With p the indicator of an assignment this is its objective. O(nnz log nnz).
    """
    p = _candidate_probabilities(instance, p)
    bt = _ByTarget(instance)
    log_a, zeros = _survival(bt.t, bt.robot, p[bt.cand])
    a = np.where(zeros > 0, 0.0, np.exp(log_a))
    return float(np.sum(bt.width * (1.0 - a)))


def lp_value(instance: Instance, s: Any) -> float:
    """L(s): the assignment-formulation LP objective at s with the best y (formula (2)).

    Equal to the LP optimum when s is an optimal LP solution; clipped and normalised like
    :func:`expected_value`.
    """
    p = _candidate_probabilities(instance, s)
    bt = _ByTarget(instance)
    if bt.q.size == 0:
        return 0.0
    tstart = np.ones(bt.q.size, dtype=bool)
    tstart[1:] = bt.t[1:] != bt.t[:-1]
    mass = _segment_cumsum(p[bt.cand], tstart)
    return float(np.sum(bt.width * np.minimum(1.0, mass)))


def derandomize(instance: Instance, p: Any, *, order: Any = None) -> tuple[np.ndarray, dict[str, Any]]:
    """Round p to an assignment by conditional expectations; ``f(result) >= Phi(p)``.

    Robots are fixed one at a time (in ``order``, default 0..k-1), each to the candidate of
    largest conditional expectation ``Phi(p | j -> x)`` (ties, within 1e-12 of the instance
    weight: the larger p_x, then the lower index). Returns the assignment and
    ``{"expected_value": Phi(p), "final_expectation": Phi after the last step,
    "order": [...]}``.
    """
    k = instance.n_robots
    p = _candidate_probabilities(instance, p)
    bt = _ByTarget(instance)
    offsets = instance.offsets
    indptr, indices = instance.indptr, instance.indices
    tol = 1e-12 * instance.total_weight
    if order is None:
        order = range(k)
    log_a, zeros = _survival(bt.t, bt.robot, p[bt.cand])
    phi0 = float(np.sum(bt.width * (1.0 - np.where(zeros > 0, 0.0, np.exp(log_a)))))
    phi = phi0
    assignment = np.zeros(k, dtype=np.int64)
    steps = 0
    for j in order:
        j = int(j)
        lo, hi = int(offsets[j]), int(offsets[j + 1])
        m_j = hi - lo
        pj = p[lo:hi].copy()
        targets = np.unique(indices[indptr[lo]:indptr[hi]])
        if targets.size == 0 or m_j == 1:
            x = int(np.argmax(pj)) if m_j > 1 else 0
        else:
            pos = concat_ranges(bt.tptr[targets], bt.tptr[targets + 1] - bt.tptr[targets])
            t, rob, cand = bt.t[pos], bt.robot[pos], bt.cand[pos]
            mine = rob == j
            pl = np.where(mine, 0.0, p[cand])  # robot j excluded from the product
            log_a, zeros = _survival(t, rob, pl)
            a = np.where(zeros > 0, 0.0, np.exp(log_a))
            contrib = bt.width[pos] * a
            # Inclusive suffix sums within each target: int_0^{q_e} prod_{j' != j}(1 - F) dl.
            tstart = np.ones(t.size, dtype=bool)
            tstart[1:] = t[1:] != t[:-1]
            rev = _segment_cumsum(contrib[::-1], np.r_[True, t[::-1][1:] != t[::-1][:-1]])[::-1]
            score = np.bincount(cand[mine] - lo, weights=rev[mine], minlength=m_j)
            best = score.max()
            near = score >= best - tol
            x = int(np.flatnonzero(near)[np.argmax(pj[near])])
            phi += float(score[x] - np.dot(pj, score))
            steps += 1
        assignment[j] = x
        p[lo:hi] = 0.0
        p[lo + x] = 1.0
    return assignment, {"expected_value": phi0, "final_expectation": phi,
                        "order": [int(j) for j in order], "scored_robots": steps}


def lp_round(instance: Instance, *, time_limit: float | None = None,
             lp_options: dict[str, Any] | str = "auto") -> Result:
    """LP relaxation rounded by conditional expectations: ``objective >= (1 - 1/e) * LP``.

    Guarantee (see the module docstring for the theorem and its references)::

        objective >= Phi(s) >= (1 - (1 - 1/r)^r) * L(s) >= (1 - (1 - 1/k)^k) * OPT
                  >= (1 - 1/e) * OPT

    with L(s) = LP up to HiGHS's tolerance (1e-7 relative) and r <= k the most robots that
    see one target. ``bound`` is the LP's certified B(w) (``certificate`` = w), so
    ``objective / bound`` is a proven ratio, reported as ``stats["certified_ratio"]``.
    Status ``approximate``; if the LP does not finish within ``time_limit`` the greedy
    assignment is returned, still ``approximate`` (a heuristic's answer, ``>= OPT / 2``),
    with ``limit`` naming the LP's limit and greedy's bound.

    ``lp_options`` are HiGHS options for the LP: ``"auto"`` (default) chooses the dual
    simplex, the primal simplex or interior point from the instance's structure and size
    (:func:`mgc.solvers.lp.choose_lp_options`); ``{}`` is HiGHS's own default (dual
    simplex), ``{"solver": "ipm"}`` interior point.

    Running time: the LP, then O(sum_i deg(i) robots(i) log) for the rounding.
    """

    t0 = time.perf_counter()
    options = lp_module.resolve_lp_options(instance, lp_options, field="lp_options")
    check_options(options, field="lp_options")
    relax = lp_module.lp(instance, time_limit=time_limit, options=options)
    lp_seconds = time.perf_counter() - t0
    if relax.status is not Status.RELAXATION or relax.bound is None:

        g = greedy(instance)
        return Result(
            method="lp-round", status=Status.APPROXIMATE, objective=g.objective,
            assignment=g.assignment, bound=g.bound, seconds=time.perf_counter() - t0,
            message=f"the LP did not finish ({relax.message}); greedy's assignment returned",
            limit=relax.limit or "time", stats={"lp_status": relax.status.value,
                                                "lp_seconds": lp_seconds},
            certificate=g.certificate,
        )
    return round_relaxation(instance, relax, t0=t0, lp_seconds=lp_seconds, options=options)


def round_relaxation(instance: Instance, relax: Result, *, t0: float | None = None,
                     lp_seconds: float | None = None,
                     options: dict[str, Any] | None = None) -> Result:
    """lp-round's Result from an LP relaxation already solved (``relax``, an
    :func:`mgc.solvers.lp.lp` result with a bound): its s rounded by conditional
    expectations (what :func:`lp_round` does after its LP; ``best`` and ``ilp`` call it
    with the LP they solved). ``t0``: the clock of ``seconds`` (default: now)."""
    if t0 is None:
        t0 = time.perf_counter()
    if lp_seconds is None:
        lp_seconds = relax.seconds
    s = np.asarray(relax.stats["s"], dtype=np.float64)
    t1 = time.perf_counter()
    assignment, trace = derandomize(instance, s)
    round_seconds = time.perf_counter() - t1
    objective = evaluate(instance, assignment)
    l_s = lp_value(instance, s)
    factor = guarantee_factor(instance)
    bound = max(float(relax.bound), objective)
    p = _candidate_probabilities(instance, s)
    fractional = int(np.sum(np.maximum.reduceat(p, instance.offsets[:-1]) < 1.0 - 1e-9))
    stats = {
        "guarantee": "objective >= (1 - (1 - 1/r)^r) * LP >= (1 - 1/e) * LP >= (1 - 1/e) * OPT",
        "guarantee_factor": factor,
        "lp_bound": float(relax.bound),
        "lp_value_of_s": l_s,
        "expected_value": trace["expected_value"],
        "final_expectation": trace["final_expectation"],
        "certified_ratio": objective / bound if bound > 0 else 1.0,
        "fractional_robots": fractional,
        "lp_seconds": lp_seconds,
        "rounding_seconds": round_seconds,
        "lp_message": relax.message,
        "lp_options": options,
        "s": s,
    }
    return Result(
        method="lp-round", status=Status.APPROXIMATE, objective=objective,
        assignment=tuple(int(a) for a in assignment), bound=bound,
        seconds=time.perf_counter() - t0,
        message=(f"LP rounded by conditional expectations: objective >= (1-1/e) LP; "
                 f"certified ratio {stats['certified_ratio']:.6f}"),
        stats=stats, certificate=relax.certificate,
    )


#: lp-round's guarantee (the theorem of the module docstring).
GUARANTEE = Guarantee(
    "objective >= (1 - (1 - 1/k)^k) LP >= (1 - (1 - 1/k)^k) OPT >= (1 - 1/e) OPT (LP up to "
    "HiGHS's tolerance, 1e-7 relative); bound = the LP's certified B(w). If the LP is cut by "
    "the time limit: greedy's answer, >= OPT / 2",
    "Ageev and Sviridenko 2004, doi:10.1023/B:JOCO.0000038913.96607.c2; Calinescu, Chekuri, "
    "Pal and Vondrak 2011, doi:10.1137/080733991", "1 - (1 - 1/k)^k", lp_factor)

METHODS = (
    Method("lp-round", lp_round, "heuristic", GUARANTEE,
           "the LP rounded by conditional expectations (independent rounding, derandomised); "
           "bound = the LP's certified B(w)",
           option_help={"lp_options": "HiGHS options for the LP: 'auto' (by structure) or a "
                                      "dict"},
           version="3", prepare=combine(highs, greedy_kernel)),
)
