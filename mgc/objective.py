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

from typing import Any

import numpy as np

from mgc._csr import row_positions
from mgc.errors import InvalidArgumentError
from mgc.instance import Instance

__all__ = [
    "evaluate",
    "coverage",
    "coverage_of_candidates",
    "row_entries",
    "value_of_coverage",
    "marginal_gains",
    "robot_best_gains",
    "dual_bound",
]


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


def dual_bound(instance: Instance, w: Any) -> float:
    """B(w) = sum_i w_i + sum_j max_x sum_i (q_i(R_j(x)) - w_i)^+, an upper bound on OPT.

    Valid for every ``w >= 0`` (see the module docstring for the proof); negative entries are
    rejected. With ``w`` the coverage of a partial assignment this is the greedy
    certificate; with the LP's optimal duals it equals the LP bound.

    >>> import mgc
    >>> inst = mgc.Instance.from_covers([[{0: 1.5}, {1: 1.0}], [{0: 1.0}]], n_targets=2)
    >>> mgc.dual_bound(inst, [0.0, 0.0])   # sum over robots of their heaviest trajectory
    2.5
    """
    w = np.asarray(w, dtype=np.float64)
    if w.shape != (instance.n_targets,):
        raise InvalidArgumentError("w", w.shape, f"must have shape ({instance.n_targets},)")
    bad = ~np.isfinite(w) | (w < 0)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise InvalidArgumentError(f"w[{i}]", float(w[i]), "dual values must be finite and >= 0")
    gains = marginal_gains(instance, w)
    return float(w.sum() + robot_best_gains(instance, gains).sum())
