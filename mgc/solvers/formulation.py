"""Integer-programming formulations of weighted MGC, independent of any backend.

Both formulations have one binary s_c per candidate c with sum_{c of robot j} s_c = 1, and
the same LP relaxation value (they describe the same concave envelope target by target).

Assignment formulation (``kind="assignment"``)::

    max  sum_c a_c s_c + sum_(c,i) q_ci y_ci
    s.t. sum_{c in robot j} s_c = 1          for every robot j
         y_ci - s_c <= 0                    for every stored (c, i) of a shared target i
         sum_c y_ci <= 1                    for every shared target i
         s binary, 0 <= y <= 1

Threshold formulation (``kind="threshold"``): for a shared target i with distinct positive
qualities l_1 > l_2 > ... > l_r (l_{r+1} = 0), z_ia in [0, 1] means "i is seen with quality
at least l_a"::

    max  sum_c a_c s_c + sum_(i,a) (l_a - l_{a+1}) z_ia
    s.t. z_ia - sum_{c : q_ci >= l_a} s_c <= 0

Reduction used by both: a target seen by the candidates of one robot only is worth exactly
sum_c q_ci s_c (the robot takes one trajectory), so it needs no variable or row; its
qualities are folded into a_c. Targets seen by two or more robots are "shared". Candidates
are not removed, so solutions map back one to one.

The model is ``max cost^T v  s.t.  row_lower <= A v <= row_upper,  col_lower <= v <=
col_upper``, v = (s, aux), with ``A`` sparse (CSC), built in one pass from the CSR data, and
handed to a backend in one call.

Units. Backends solve with the costs divided by :attr:`Formulation.scale`, the largest
quality M (:func:`cost_scale`), and multiply the objective, the dual bound and the row duals
back: the solver sees costs in [0, 1] (and sums of them), its absolute tolerances act
relative to the data, and a result does not depend on the units of the qualities. Dividing
by M itself (not by a power of two near it) makes the normalised costs *the same numbers*
for every exact rescaling of the data -- ``c * q`` for a power of two c, or integer
qualities times a short-mantissa c -- so a backend then follows the same path and returns
the same assignment. Each normalised cost carries one rounding (relative 2^-53), which the
backends account for when they map a bound back (:func:`mgc.solvers.highs.unscale_bound`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
import scipy.sparse as sp

from mgc._csr import concat_ranges
from mgc.errors import InvalidArgumentError
from mgc.instance import Instance
from mgc.objective import coverage_of_candidates

__all__ = ["Formulation", "build", "cost_scale", "model_nonzeros", "KINDS"]

KINDS = ("assignment", "threshold")


@dataclass(frozen=True)
class Formulation:
    """A mixed-integer linear model of an instance (maximisation).

    ``v[:n_s]`` are the s_c (integer), ``v[n_s:]`` the auxiliary y or z variables.
    ``target_rows[r]`` is the target of coverage row ``cover_row_start + r`` (assignment
    formulation), used to read the dual vector w of :func:`mgc.dual_bound` off an LP solve.
    """

    kind: str
    n_s: int
    cost: np.ndarray
    A: sp.csc_matrix
    row_lower: np.ndarray
    row_upper: np.ndarray
    col_lower: np.ndarray
    col_upper: np.ndarray
    integer: np.ndarray
    n_shared: int
    cover_row_start: int
    cover_targets: np.ndarray
    aux_entry: np.ndarray  # assignment: the data position of each y; threshold: target of each z
    aux_level: np.ndarray  # threshold: the level l_a of each z (assignment: its quality)
    scale: float = 1.0     # backends solve with cost / scale, the largest quality (see the module)

    @property
    def unit_cost(self) -> np.ndarray:
        """``cost / scale``: the costs a backend is given (in [0, 1] for the qualities)."""
        return self.cost / self.scale

    @property
    def n_vars(self) -> int:
        return int(self.cost.size)

    @property
    def n_rows(self) -> int:
        return int(self.row_lower.size)

    def assignment_from(self, instance: Instance, values: np.ndarray) -> np.ndarray:
        """Round a solution to an assignment: each robot takes its largest s_c (lowest index)."""
        s = np.asarray(values, dtype=np.float64)[: self.n_s]
        offsets = instance.offsets
        return np.array([int(np.argmax(s[offsets[j]:offsets[j + 1]])) for j in range(instance.n_robots)],
                        dtype=np.int64)

    def point_from(self, instance: Instance, assignment: np.ndarray) -> np.ndarray:
        """The feasible model point (s, aux) of a full assignment, for a MIP start."""
        return self.point_of_candidates(instance, instance.candidates_of(assignment))

    def point_of_candidates(self, instance: Instance, chosen: np.ndarray) -> np.ndarray:
        """The model point with s = 1 on the candidate rows ``chosen`` and every auxiliary
        variable at its best value (feasible when ``chosen`` meets the robot rows)."""
        v = np.zeros(self.n_vars)
        chosen = np.asarray(chosen, dtype=np.int64)
        v[chosen] = 1.0
        cov = coverage_of_candidates(instance, chosen)
        if self.kind == "assignment":
            # y = 1 on the best chosen candidate of each shared target (first one on ties).
            entries = self.aux_entry
            if entries.size:
                row = instance.entry_candidate[entries]
                is_chosen = np.zeros(instance.n_candidates, dtype=bool)
                is_chosen[chosen] = True
                t = instance.indices[entries]
                ok = is_chosen[row] & (instance.data[entries] >= cov[t])
                first = np.zeros(instance.n_targets, dtype=bool)
                for k in np.flatnonzero(ok):
                    if not first[t[k]]:
                        first[t[k]] = True
                        v[self.n_s + k] = 1.0
        else:
            v[self.n_s:] = (cov[self.aux_entry] >= self.aux_level).astype(np.float64)
        return v


def _shared_mask(instance: Instance) -> np.ndarray:
    """Per stored entry: is its quality positive and its target seen (with a positive quality)
    by candidates of two or more robots? Also returns the per-target flag."""
    shared_target = instance.shared_targets
    return shared_target[instance.indices] & (instance.data > 0), shared_target


def _shared(instance: Instance, multiplicity: np.ndarray | None):
    """``(shared entry mask, shared target mask, robot row right-hand sides)``; with a
    ``multiplicity``, a target seen by one robot of multiplicity >= 2 is shared too."""
    shared_entry, shared_target = _shared_mask(instance)
    k = instance.n_robots
    if multiplicity is None:
        return shared_entry, shared_target, np.ones(k)
    rhs = np.asarray(multiplicity, dtype=np.float64)
    if rhs.shape != (k,) or np.any(rhs < 1) or np.any(rhs != np.round(rhs)):
        raise InvalidArgumentError("multiplicity", multiplicity,
                                   f"must be {k} integers >= 1 (one per robot)")
    targets, robots, _ = instance.target_robot_pairs
    multi = np.zeros(instance.n_targets, dtype=bool)
    multi[targets[rhs[robots] >= 2]] = True
    shared_target = shared_target | multi
    return shared_target[instance.indices] & (instance.data > 0), shared_target, rhs


def model_nonzeros(instance: Instance, kind: str, *, multiplicity: np.ndarray | None = None) -> int:
    """The number of nonzeros of ``build(instance, kind, multiplicity=...).A``, without
    building it: ``m + 3 e`` for the assignment formulation (e shared entries), ``m + L +
    sum_e (levels of e's target at or below q_e)`` for the threshold one (L levels)."""
    entry, _, _ = _shared(instance, multiplicity)
    n_s = instance.n_candidates
    e = np.flatnonzero(entry)
    if kind == "assignment":
        return int(n_s + 3 * e.size)
    t, q = instance.indices[e], instance.data[e]
    order = np.lexsort((-q, t))
    t, q = t[order], q[order]
    new = np.ones(t.size, dtype=bool)
    new[1:] = (t[1:] != t[:-1]) | (q[1:] != q[:-1])
    start = np.ones(t.size, dtype=bool)
    start[1:] = t[1:] != t[:-1]
    level = np.cumsum(new)                      # global level number of each entry
    first_level = np.maximum.accumulate(np.where(start, level, 0))
    rank = level - first_level                  # 0 = the target's highest level
    per_target = np.bincount(t, weights=new, minlength=instance.n_targets)
    below = per_target[t] - rank                # levels at or below q_e
    return int(n_s + new.sum() + below.sum())


def build(instance: Instance, kind: Literal["assignment", "threshold"] = "assignment", *,
          reduce: bool = True, multiplicity: np.ndarray | None = None) -> Formulation:
    """Build the formulation ``kind`` of ``instance`` (see the module docstring).

    ``reduce=False`` skips the single-robot-target reduction (every target with a positive
    quality gets its variables and rows): the plain textbook model, kept as a baseline.

    ``multiplicity`` (one integer >= 1 per robot) makes robot j choose that many distinct
    candidates (``sum_{c of j} s_c = multiplicity[j]``, s binary): the aggregated model of
    interchangeable robots (:class:`mgc.solvers.reductions.Aggregation`; with one robot of
    multiplicity p it is the maximal covering location model). A target seen by one robot of
    multiplicity >= 2 then needs its variables too (its value is a max, not a sum).
    """
    if kind not in KINDS:
        raise InvalidArgumentError("formulation", kind, f"must be one of {', '.join(KINDS)}")
    k, n_s = instance.n_robots, instance.n_candidates
    t_of, q = instance.indices, instance.data
    row_of = instance.entry_candidate
    shared_entry, shared_target, rhs = _shared(instance, multiplicity)
    if not reduce:
        shared_entry = instance.data > 0
        shared_target = np.zeros(instance.n_targets, dtype=bool)
        shared_target[t_of[shared_entry]] = True
    a = np.bincount(row_of[~shared_entry], weights=q[~shared_entry], minlength=n_s)
    shared_targets = np.flatnonzero(shared_target)
    target_row = np.full(instance.n_targets, -1, dtype=np.int64)
    target_row[shared_targets] = np.arange(shared_targets.size)
    # Robot rows: s entries.
    r_rows = [instance.robot_of]
    r_cols = [np.arange(n_s)]
    r_vals = [np.ones(n_s)]
    if kind == "assignment":
        entries = np.flatnonzero(shared_entry)
        n_aux = entries.size
        aux_cost = q[entries]
        y = n_s + np.arange(n_aux)
        link = k + np.arange(n_aux)
        cover = k + n_aux + target_row[t_of[entries]]
        r_rows += [link, link, cover]
        r_cols += [y, row_of[entries], y]
        r_vals += [np.ones(n_aux), -np.ones(n_aux), np.ones(n_aux)]
        n_rows = k + n_aux + shared_targets.size
        row_lower = np.concatenate([rhs, np.full(n_aux + shared_targets.size, -np.inf)])
        row_upper = np.concatenate([rhs, np.zeros(n_aux), np.ones(shared_targets.size)])
        cover_row_start = k + n_aux
        aux_entry, aux_level = entries, q[entries]
    else:
        entries = np.flatnonzero(shared_entry)
        et, eq, er = t_of[entries], q[entries], row_of[entries]
        # Distinct levels per shared target, descending.
        order = np.lexsort((-eq, et))
        et, eq, er = et[order], eq[order], er[order]
        new_level = np.ones(et.size, dtype=bool)
        new_level[1:] = (et[1:] != et[:-1]) | (eq[1:] != eq[:-1])
        lvl_t, lvl_q = et[new_level], eq[new_level]
        n_aux = lvl_t.size
        nxt = np.zeros(n_aux)
        same_next = np.zeros(n_aux, dtype=bool)
        same_next[:-1] = lvl_t[1:] == lvl_t[:-1]
        nxt[:-1][same_next[:-1]] = lvl_q[1:][same_next[:-1]]
        aux_cost = lvl_q - nxt
        level_id = np.cumsum(new_level) - 1  # level of each sorted entry
        # Entry e (quality q_e) appears in every row of its target with level <= q_e, i.e.
        # rows from level_id[e] down to the last level of its target.
        last = np.zeros(n_aux, dtype=np.int64)
        tgt_end = np.flatnonzero(np.r_[lvl_t[1:] != lvl_t[:-1], True])
        last_of_level = np.repeat(tgt_end, np.diff(np.r_[-1, tgt_end]))
        last[:] = last_of_level
        span = last[level_id] - level_id + 1
        rows_z = concat_ranges(level_id, span)
        cols_z = np.repeat(er, span)
        z = n_s + np.arange(n_aux)
        r_rows += [k + np.arange(n_aux), k + rows_z]
        r_cols += [z, cols_z]
        r_vals += [np.ones(n_aux), -np.ones(rows_z.size)]
        n_rows = k + n_aux
        row_lower = np.concatenate([rhs, np.full(n_aux, -np.inf)])
        row_upper = np.concatenate([rhs, np.zeros(n_aux)])
        cover_row_start = -1
        aux_entry, aux_level = lvl_t.astype(np.int64), lvl_q
    n_vars = n_s + n_aux
    A = sp.csc_matrix(
        (np.concatenate(r_vals), (np.concatenate(r_rows), np.concatenate(r_cols))),
        shape=(n_rows, n_vars),
    )
    A.sum_duplicates()
    A.sort_indices()
    return Formulation(
        kind=kind, n_s=n_s, cost=np.concatenate([a, aux_cost]), A=A, row_lower=row_lower,
        row_upper=row_upper, col_lower=np.zeros(n_vars), col_upper=np.ones(n_vars),
        integer=np.r_[np.ones(n_s, dtype=bool), np.zeros(n_aux, dtype=bool)],
        n_shared=int(shared_targets.size), cover_row_start=cover_row_start,
        cover_targets=shared_targets, aux_entry=aux_entry, aux_level=aux_level,
        scale=cost_scale(instance),
    )


def cost_scale(instance: Instance) -> float:
    """The largest quality M (1 without a positive one): the unit the backends solve in."""
    top = float(instance.data.max()) if instance.nnz else 0.0
    return top if top > 0 else 1.0
