"""The weighted MGC objective, its marginal gains, and the dual upper bound.

For an assignment sigma (one trajectory per robot) the value is

    f(sigma) = sum_i max_j q_i(R_j(sigma(j)))

(Section V-B of Tokekar, Isler and Franchi, IROS 2014). As a function of the chosen set of
candidates, f is a sum over targets of weighted "max" functions: monotone and submodular.
Every solver and test computes values through this module.

Dual bound
----------
For any vector w >= 0 (one number per target),

    OPT <= LP <= B(w) = sum_i w_i + sum_j max_x sum_i (q_i(R_j(x)) - w_i)^+        (*)

where LP is the optimum of the LP relaxation of the assignment formulation (s_c >= 0 with
sum_{c of robot j} s_c = 1, y_ci <= s_c, sum_c y_ci <= 1): for any feasible (s, y),
sum q y = sum_ci (q_ci - w_i) y_ci + sum_i w_i sum_c y_ci <= sum_c s_c sum_i (q_ci - w_i)^+ +
sum_i w_i <= B(w). LP duality makes min_w B(w) = LP. Two choices of w matter:

* w = the coverage of a partial assignment S gives B(w) = f(S) + sum_j max_x gain(R_j(x) | S),
  the submodular bound of Nemhauser, Wolsey and Fisher (1978) that certifies greedy;
* w = the optimal duals of the coverage rows of the LP gives B(w) = LP.

Because B is cheap to evaluate exactly from w, any bound mgc reports with a ``w`` can be
re-checked independently (:func:`dual_bound`).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from mgc._csr import row_positions
from mgc.errors import InvalidArgumentError
from mgc.instance import Instance

__all__ = [
    "evaluate",
    "value_upper",
    "coverage",
    "coverage_of_candidates",
    "row_entries",
    "value_of_coverage",
    "marginal_gains",
    "robot_best_gains",
    "dual_bound",
    "two_diff",
    "gain_terms",
    "compare_gains",
    "sum_up",
    "best_candidates",
    "gain_errors",
    "UNIT_ROUNDOFF",
]


#: The unit roundoff of float64 (half the distance from 1 to the next float).
UNIT_ROUNDOFF = 2.0 ** -53


def row_entries(instance: Instance, candidates: Any) -> np.ndarray:
    """Positions in ``instance.data`` / ``instance.indices`` of the rows ``candidates``."""
    return row_positions(instance.indptr, candidates)


def coverage_of_candidates(instance: Instance, candidates: Any) -> np.ndarray:
    """``(n_targets,)`` best quality each target gets from the candidate rows ``candidates``."""
    cov = np.zeros(instance.n_targets)
    pos = row_entries(instance, candidates)
    np.maximum.at(cov, instance.indices[pos], instance.data[pos])
    return cov


def coverage(instance: Instance, assignment: Any) -> np.ndarray:
    """``(n_targets,)`` quality each target gets under ``assignment``: max_j q_i(R_j(sigma(j)))."""
    return coverage_of_candidates(instance, instance.candidates_of(assignment))


def value_of_coverage(cov: np.ndarray) -> float:
    """f for a coverage vector: the sum of the targets' qualities."""
    return float(np.sum(cov))


def evaluate(instance: Instance, assignment: Any) -> float:
    """The objective f(sigma) = sum_i max_j q_i(R_j(sigma(j))) of a full assignment.

    ``assignment[j]`` is the trajectory index (from 0) chosen for robot j. An invalid
    assignment raises :class:`mgc.errors.InvalidArgumentError` naming the robot.

    >>> import mgc
    >>> inst = mgc.Instance.from_covers([[{0: 1.5}, {1: 1.0}], [{0: 1.0}]], n_targets=2)
    >>> mgc.evaluate(inst, [1, 0])
    2.0
    """
    return value_of_coverage(coverage(instance, assignment))


def value_upper(instance: Instance, value: float) -> float:
    """An upper bound on the exact value of an assignment whose float64 value is ``value``.

    :func:`evaluate` sums n nonnegative floats, which errs by at most (n - 1) u of the sum
    (u = 2^-53): the exact value is at most ``value (1 + 2.02 n u)``, rounded up -- and is
    ``value`` itself when the data's sums are exact (:attr:`mgc.Instance.exact_grid`). A
    bound that only a solver's tolerance puts at the incumbent is raised to this, never to
    the rounded ``value``, which may sit below the exact one.
    """
    if instance.exact_grid > 0 or value <= 0:
        return value
    return math.nextafter(value * (1.0 + 2.02 * UNIT_ROUNDOFF * (instance.n_targets + 1)),
                          math.inf)


def marginal_gains(instance: Instance, cov: np.ndarray, candidates: Any = None) -> np.ndarray:
    """gain(c | S) = sum_i (q_ci - cov_i)^+ for every candidate (or the listed ``candidates``).

    ``cov`` is the coverage vector of S (see :func:`coverage`). One vectorised pass over the
    stored qualities: O(nnz) time.
    """
    cov = np.asarray(cov, dtype=np.float64)
    if cov.shape != (instance.n_targets,):
        raise InvalidArgumentError("cov", cov.shape, f"must have shape ({instance.n_targets},)")
    indptr, indices, data = instance.indptr, instance.indices, instance.data
    if candidates is None:
        excess = np.maximum(data - cov[indices], 0.0)
        sums = np.zeros(instance.n_candidates)
        nonempty = indptr[1:] > indptr[:-1]
        if excess.size:
            sums[nonempty] = np.add.reduceat(excess, indptr[:-1][nonempty])
        return sums
    cands = np.asarray(candidates, dtype=np.int64).ravel()
    out = np.empty(cands.size)
    for k, c in enumerate(cands):
        lo, hi = indptr[c], indptr[c + 1]
        out[k] = np.maximum(data[lo:hi] - cov[indices[lo:hi]], 0.0).sum()
    return out


def robot_best_gains(instance: Instance, gains: np.ndarray) -> np.ndarray:
    """``(n_robots,)`` max over each robot's candidates of ``gains`` (one value per candidate)."""
    return np.maximum.reduceat(np.asarray(gains, dtype=np.float64), instance.offsets[:-1])


# ---------------------------------------------------------------------------- exact sums
def two_diff(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(s, e)`` with ``s = fl(a - b)`` and ``s + e == a - b`` exactly (Knuth's TwoSum).

    Exact for all finite float64 inputs whose difference does not overflow (Knuth, TAOCP
    vol. 2, 4.2.2; Ogita, Rump and Oishi, SIAM J. Sci. Comput. 26 (2005),
    doi:10.1137/030601818), subnormals included.
    """
    a = np.asarray(a, dtype=np.float64)
    nb = -np.asarray(b, dtype=np.float64)
    s = a + nb
    bb = s - a
    e = (a - (s - bb)) + (nb - bb)
    return s, e


def gain_terms(instance: Instance, cov: np.ndarray, candidate: int) -> np.ndarray:
    """Floats whose *exact* sum is ``gain(candidate | cov) = sum_i (q_ci - cov_i)^+``.

    Each positive difference is split into its rounded value and its rounding error
    (:func:`two_diff`), so ``math.fsum`` of the terms is the correctly rounded gain and
    ``math.fsum`` of the terms of a minus those of b has the exact sign of
    ``gain(a) - gain(b)`` (:func:`compare_gains`).
    """
    lo, hi = instance.indptr[candidate], instance.indptr[candidate + 1]
    q = instance.data[lo:hi]
    c = np.asarray(cov, dtype=np.float64)[instance.indices[lo:hi]]
    above = q > c
    s, e = two_diff(q[above], c[above])
    return np.concatenate([s, e])


def compare_gains(instance: Instance, cov: np.ndarray, a: int, b: int) -> int:
    """The exact sign (-1, 0 or 1) of ``gain(a | cov) - gain(b | cov)`` on the float64 data.

    >>> import mgc
    >>> inst = mgc.Instance.from_covers([[{0: 0.1, 1: 0.2}, {2: 0.3}]], n_targets=3)
    >>> 0.1 + 0.2 > 0.3, compare_gains(inst, np.zeros(3), 0, 1)  # the float data: 0.1+0.2 > 0.3
    (True, 1)
    """
    terms = np.concatenate([gain_terms(instance, cov, a), -gain_terms(instance, cov, b)])
    d = math.fsum(terms.tolist())
    return (d > 0) - (d < 0)


def sum_up(terms: Any) -> float:
    """The smallest float64 >= the exact sum of ``terms`` (finite floats): ``math.fsum``
    (correctly rounded, Shewchuk's algorithm) moved up one float when it rounded down."""
    values = list(terms)
    r = math.fsum(values)
    values.append(-r)
    return math.nextafter(r, math.inf) if math.fsum(values) > 0 else r


def gain_errors(instance: Instance, gains: Any, candidates: Any = None, *,
                exact: bool = False) -> np.ndarray:
    """A rigorous bound on ``|g - gain(c)|`` for float gains g from :func:`marginal_gains`
    (of every candidate, or of the listed ``candidates``).

    Each of a row's ``len`` terms ``(q - cov)^+`` is rounded once and their sum ``len - 1``
    times, all nonnegative: the error is at most ``(2 len - 1) u`` times the exact gain, so
    ``2.02 len u g`` bounds it (u = 2^-53). ``exact``: the data and ``cov`` lie on
    :attr:`mgc.Instance.exact_grid`, so the float gains are exact (zeros are returned).
    """
    g = np.asarray(gains, dtype=np.float64)
    if exact:
        return np.zeros_like(g)
    indptr = instance.indptr
    if candidates is None:
        lengths = np.diff(indptr)
    else:
        c = np.asarray(candidates, dtype=np.int64)
        lengths = indptr[c + 1] - indptr[c]
    return 2.02 * UNIT_ROUNDOFF * lengths * g


def best_candidates(instance: Instance, cov: np.ndarray,
                    gains: np.ndarray | None = None) -> np.ndarray:
    """``(n_robots,)`` for each robot its candidate of largest *exact* gain given ``cov``
    (the lowest index among exact ties).

    Float gains (:func:`marginal_gains`, within :func:`gain_errors` of the exact ones)
    select the contenders; the exact comparison
    (:func:`compare_gains`) decides among them, so the choice never depends on rounding.
    Two gains that are both exactly 0.0 tie without a comparison: a float sum of terms
    fl(q - cov)^+ >= 0 is 0 iff every term is, and fl(q - cov) is 0 iff q == cov (gradual
    underflow). ``gains`` may pass the float gains :func:`marginal_gains` already computed
    (no others: the shortcut needs that form).
    """
    cov = np.asarray(cov, dtype=np.float64)
    g = marginal_gains(instance, cov) if gains is None else np.asarray(gains, dtype=np.float64)
    offsets = instance.offsets
    err = gain_errors(instance, g)
    floor = np.maximum.reduceat(g - err, offsets[:-1])
    contender = g + err >= floor[instance.robot_of]
    first = np.maximum.reduceat(np.where(contender, -np.arange(g.size), -g.size),
                                offsets[:-1])
    best = -first
    several = np.add.reduceat(contender.astype(np.int64), offsets[:-1]) > 1
    for j in np.flatnonzero(several):
        lo, hi = int(offsets[j]), int(offsets[j + 1])
        champion = int(best[j])
        for c in np.flatnonzero(contender[lo:hi]) + lo:
            if c <= champion or (g[c] == 0.0 and g[champion] == 0.0):
                continue  # both gains exactly 0 (every term (q - cov)^+ is): a tie
            if compare_gains(instance, cov, int(c), champion) > 0:
                champion = int(c)
        best[j] = champion
    return best.astype(np.int64)


def dual_bound(instance: Instance, w: Any) -> float:
    """B(w) = sum_i w_i + sum_j max_x sum_i (q_i(R_j(x)) - w_i)^+, an upper bound on OPT.

    Valid for every ``w >= 0`` (see the module docstring for the proof); negative entries are
    rejected. With ``w`` the coverage of a partial assignment this is the greedy
    certificate; with the LP's optimal duals it equals the LP bound.

    Rounded up, never down: the value returned is the smallest float64 at or above the
    exact B(w) of the float64 data and w, so it is a *proven* bound (not one "up to
    rounding"), and exact whenever the exact value is a float. Each robot's best gain is
    found exactly (float gains first, then an exact comparison of those within their
    rounding error of the best, :func:`compare_gains`) and its terms summed exactly with the
    w's (:func:`sum_up`). Time O(nnz) plus O(n) for the exact sum. When the data and w lie
    on the grid of :attr:`mgc.Instance.exact_grid` (integers, dyadic fractions) the float
    sums are exact already and are used as they are.

    Entries of w above the target's largest quality are lowered to it first, which never
    raises B (every ``(q - w_i)^+`` of that target is 0 either way), so B(w) is at most
    ``W + sum_j max_x sum_i q_i(R_j(x))`` and finite for every instance mgc accepts.

    >>> import mgc
    >>> inst = mgc.Instance.from_covers([[{0: 1.5}, {1: 1.0}], [{0: 1.0}]], n_targets=2)
    >>> mgc.dual_bound(inst, [0.0, 0.0])   # sum over robots of their heaviest trajectory
    2.5
    """
    w = np.asarray(w, dtype=np.float64)
    if w.shape != (instance.n_targets,):
        raise InvalidArgumentError("w", w.shape, f"must have shape ({instance.n_targets},)")
    bad = ~(w >= 0) | ~np.isfinite(w)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise InvalidArgumentError(f"w[{i}]", float(w[i]), "dual values must be finite and >= 0")
    w = np.minimum(w, instance.best_quality)
    p = instance.exact_grid_exponent
    if p is not None:
        ws = np.ldexp(w, p)  # exact: w is at most the qualities, on the grid's scale
        if np.all(ws == np.floor(ws)):
            # Data and w on the grid of mgc.Instance.exact_grid: every float sum is exact.
            best = robot_best_gains(instance, marginal_gains(instance, w))
            return float(np.sum(w) + np.sum(best))
    best = best_candidates(instance, w)
    pos = row_positions(instance.indptr, best)
    q, c = instance.data[pos], w[instance.indices[pos]]
    above = q > c
    terms, errors = two_diff(q[above], c[above])
    return sum_up(np.concatenate([w[w > 0], terms, errors]).tolist())
