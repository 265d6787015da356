"""Structure the exact solver exploits: dominated candidates, independent components,
interchangeable robots.

Each reduction maps an instance to smaller ones and solutions back, and preserves the
optimum (the proofs are in the docstrings). The ILP pipeline (:mod:`mgc.solvers.ilp`) always
evaluates the assignment it returns with :func:`mgc.evaluate` on the *original* instance, so
a reduction can only cost time, never correctness of the reported objective.

:func:`undominated`
    Candidate c of robot j is dominated by candidate c' of the same robot when
    ``q_ci <= q_c'i`` for every target i. Replacing c by c' in any assignment leaves every
    target's coverage at least as large, so some optimal assignment uses no dominated
    candidate; of candidates with equal qualities one (the lowest index) is kept. Hence the
    restricted instance has the same optimum, and every assignment of it is one of the
    original.
:func:`components`
    Robots linked when some candidates of both give one target a positive quality; the
    connected components (scipy.sparse.csgraph) share no target with positive quality, so
    ``f`` is the sum of the components' values and the optimum the sum of their optima
    (and bounds add). :func:`split` builds the component instances (targets relabelled).
:class:`Aggregation`
    Robots whose candidate sets are equal (the same rows of qualities, in any order) are
    interchangeable: the value of an assignment depends only on the *set* of rows chosen.
    A class of p such robots with r distinct rows is modelled by one binary n_c per row with
    ``sum_c n_c = min(p, r)`` (the maximal covering location model): choosing a row twice is
    never better than choosing an unused one (f is monotone), so distinct rows lose nothing,
    and the p! relabellings of every solution collapse into one. :meth:`Aggregation.expand`
    maps the chosen rows back to one trajectory per robot; rows dominated within their class
    can go too (:meth:`Aggregation.without_dominated`).

References: dominance and symmetry in integer programming, e.g. F. Margot, "Symmetry in
integer linear programming", in 50 Years of Integer Programming (2010) 647-686,
doi:10.1007/978-3-540-68279-0_17; the maximal covering location problem, R. Church and
C. ReVelle, Papers Reg. Sci. Assoc. 32 (1974) 101-118, doi:10.1007/BF01942293.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
from scipy.sparse.csgraph import connected_components

from mgc._csr import concat_ranges
from mgc.instance import Instance

__all__ = ["undominated", "dominators", "components", "split", "outline", "Outline", "Part",
           "Aggregation", "interchangeable"]


# ---------------------------------------------------------------------- dominance
def undominated(instance: Instance) -> np.ndarray:
    """Keep mask (see :func:`dominators`)."""
    return dominators(instance)[0]


def dominators(instance: Instance) -> tuple[np.ndarray, np.ndarray]:
    """``(keep, rep)``: the keep mask (one bool per candidate): False for a candidate dominated by another of its
    robot (see the module docstring); of equal candidates the lowest index is kept.

    Every robot keeps at least one candidate (domination is a preorder: some maximal
    candidate survives); ``rep[c]`` is a kept candidate of c's robot that dominates or
    equals c (c itself when kept). Vectorised: the pairs of one robot's candidates whose supports nest
    come from one sparse product (columns keyed by (robot, target)), then their qualities
    are compared entry by entry.
    """
    C, n = instance.n_candidates, instance.n_targets
    keep = np.ones(C, dtype=bool)
    pos = instance.data > 0
    cand = instance.entry_candidate[pos]
    tgt = instance.indices[pos].astype(np.int64)
    q = instance.data[pos]
    rep = np.arange(C)
    if cand.size == 0:  # nothing positive: every candidate of a robot is equal to its first
        keep[:] = False
        keep[instance.offsets[:-1]] = True
        return keep, instance.offsets[:-1][instance.robot_of]
    robot = instance.robot_of
    size = np.bincount(cand, minlength=C)
    S = sp.csr_array((np.ones(cand.size, dtype=np.int64), (cand, robot[cand] * n + tgt)),
                     shape=(C, instance.n_robots * n))
    common = (S @ S.T).tocoo()
    a, b, shared = common.row, common.col, common.data
    # Candidates with no positive quality: their support is inside every other's.
    empty = np.flatnonzero(size == 0)
    if empty.size:
        counts = instance.trajectory_counts[robot[empty]]
        ea = np.repeat(empty, counts)
        eb = concat_ranges(instance.offsets[robot[empty]], counts)
        a, b = np.r_[a, ea], np.r_[b, eb]
        shared = np.r_[shared, np.zeros(ea.size, dtype=shared.dtype)]
    nest = (a != b) & (shared == size[a])
    a, b = a[nest], b[nest]
    if a.size == 0:
        return keep, rep
    # Compare q_a <= q_b on supp(a): look up (b, t) for every entry (a, t).
    start = np.searchsorted(cand, np.arange(C))
    reps = size[a]
    ent = concat_ranges(start[a], reps)
    pair = np.repeat(np.arange(a.size), reps)
    keys = cand * n + tgt                               # sorted: CSR order
    found = np.searchsorted(keys, np.repeat(b, reps) * n + tgt[ent])
    qa, qb = q[ent], q[found]
    worse = np.bincount(pair, weights=(qa > qb), minlength=a.size) == 0   # q_a <= q_b
    differ = np.bincount(pair, weights=(qa != qb), minlength=a.size) == 0
    equal = worse & differ & (size[a] == size[b])
    remove = worse & (~equal | (b < a))
    keep[a[remove]] = False
    first = np.unique(a[remove], return_index=True)[1]
    rep[a[remove][first]] = b[remove][first]
    while True:  # follow the chains (no cycles: each step is strictly better or lower-index)
        nxt = rep[rep]
        if np.array_equal(nxt, rep):
            return keep, rep
        rep = nxt


# ---------------------------------------------------------------------- components
def components(instance: Instance) -> list[np.ndarray]:
    """The robots of each connected component (sorted arrays, components ordered by their
    first robot): two robots are linked when candidates of both give a target a positive
    quality."""
    k, n = instance.n_robots, instance.n_targets
    pos = instance.data > 0
    rows = instance.entry_robot[pos]
    cols = instance.indices[pos].astype(np.int64) + k
    graph = sp.coo_array((np.ones(rows.size, dtype=np.int8), (rows, cols)), shape=(k + n, k + n))
    _, labels = connected_components(graph, directed=False)
    robot_labels = labels[:k]
    _, first, inverse = np.unique(robot_labels, return_index=True, return_inverse=True)
    order = np.argsort(first)
    rank = np.empty_like(order)
    rank[order] = np.arange(order.size)
    group = rank[inverse]
    return [np.flatnonzero(group == g) for g in range(order.size)]


@dataclass(frozen=True)
class Part:
    """One component: its robots (indices in the original) and its instance, whose targets
    are the component's targets relabelled 0..n_part-1 (``targets`` maps them back)."""

    robots: np.ndarray
    targets: np.ndarray
    instance: Instance


@dataclass(frozen=True)
class Outline:
    """What :func:`split` would give for each group, without building its instance: the
    group's targets (sorted, as :attr:`Part.targets`), and the stored qualities and the
    candidates its instance would have (``nnz[g]``, ``candidates[g]``)."""

    targets: list[np.ndarray]
    nnz: np.ndarray
    candidates: np.ndarray


def outline(instance: Instance, groups: list[np.ndarray]) -> Outline:
    """The :class:`Outline` of the groups of robots ``groups`` (disjoint, e.g. the
    :func:`components`: no target gets a positive quality from two groups), in one pass
    over the data: the parts that need their instance are then built one by one
    (:func:`split` of ``[groups[g]]``), the others never."""
    k = instance.n_robots
    label = np.full(k, -1, dtype=np.int64)
    for g, robots in enumerate(groups):
        label[robots] = g
    pos = instance.data > 0
    entry_group = label[instance.entry_robot[pos]]
    mine = entry_group >= 0
    entry_group = entry_group[mine]
    tgt = instance.indices[pos][mine].astype(np.int64)
    n_groups = len(groups)
    nnz = np.bincount(entry_group, minlength=n_groups)
    counts = np.diff(instance.offsets)
    candidates = np.array([int(counts[r].sum()) for r in groups], dtype=np.int64)
    target_group = np.full(instance.n_targets, -1, dtype=np.int64)
    target_group[tgt] = entry_group
    covered = np.flatnonzero(target_group >= 0)          # sorted
    order = np.argsort(target_group[covered], kind="stable")
    per = np.bincount(target_group[covered], minlength=n_groups)
    bounds = np.zeros(n_groups + 1, dtype=np.int64)
    np.cumsum(per, out=bounds[1:])
    ordered = covered[order]
    targets = [ordered[bounds[g]:bounds[g + 1]] for g in range(n_groups)]
    return Outline(targets, nnz, candidates)


def split(instance: Instance, groups: list[np.ndarray]) -> list[Part]:
    """The instance of each group of robots (see :func:`components`), keeping only positive
    qualities. Each part's value at an assignment equals the original's value restricted to
    its robots' targets; for components the parts' values add up to the original's."""
    parts = []
    offsets, indptr = instance.offsets, instance.indptr
    for robots in groups:
        first, last = offsets[robots], offsets[robots + 1]
        rows = concat_ranges(first, last - first)
        lengths = indptr[rows + 1] - indptr[rows]
        pos = concat_ranges(indptr[rows], lengths)
        keep = instance.data[pos] > 0
        row_of = np.repeat(np.arange(rows.size), lengths)[keep]
        pos = pos[keep]
        targets, local = np.unique(instance.indices[pos], return_inverse=True)
        sub_indptr = np.zeros(rows.size + 1, dtype=np.int64)
        np.cumsum(np.bincount(row_of, minlength=rows.size), out=sub_indptr[1:])
        sub_offsets = np.zeros(robots.size + 1, dtype=np.int64)
        np.cumsum(last - first, out=sub_offsets[1:])
        sub = Instance.from_csr(sub_indptr, local, instance.data[pos], sub_offsets,
                                int(targets.size), name=instance.name)
        parts.append(Part(robots, targets, sub))
    return parts


# ---------------------------------------------------------------------- interchangeable robots
def _row_keys(instance: Instance) -> list[int]:
    """An exact key per candidate: the lowest index of the candidates with the same positive
    (target, quality) entries (the same float64 bits). Found by a 64-bit hash of the entries
    per row, then every row compared entry by entry with its hash class's first row; a hash
    collision between different rows (never seen) falls back to the rows' bytes."""
    C = instance.n_candidates
    pos = instance.data > 0
    cand = instance.entry_candidate[pos]                # sorted (CSR order)
    tgt = instance.indices[pos].astype(np.uint64)
    bits = np.ascontiguousarray(instance.data[pos], dtype=np.float64).view(np.uint64)
    size = np.bincount(cand, minlength=C)
    start = np.zeros(C + 1, dtype=np.int64)
    np.cumsum(size, out=start[1:])
    with np.errstate(over="ignore"):
        h = tgt * np.uint64(0x9E3779B97F4A7C15) ^ bits * np.uint64(0xC2B2AE3D27D4EB4F)
        h ^= h >> np.uint64(31)
        h *= np.uint64(0xD6E8FEB86659FD93)
        row_hash = np.zeros(C, dtype=np.uint64)
        full = np.flatnonzero(size > 0)
        if full.size:
            row_hash[full] = np.add.reduceat(h, start[full])
    order = np.lexsort((np.arange(C), size, row_hash))
    first = np.ones(C, dtype=bool)
    first[1:] = (row_hash[order[1:]] != row_hash[order[:-1]]) | (size[order[1:]] != size[order[:-1]])
    rep = np.empty(C, dtype=np.int64)
    rep[order] = order[np.maximum.accumulate(np.where(first, np.arange(C), 0))]
    other = np.flatnonzero(rep != np.arange(C))
    if other.size:
        reps = size[other]
        a = concat_ranges(start[other], reps)
        b = concat_ranges(start[rep[other]], reps)
        if np.any(tgt[a] != tgt[b]) or np.any(bits[a] != bits[b]):
            return _row_bytes_keys(instance)
    return rep.tolist()


def _row_bytes_keys(instance: Instance) -> list[bytes]:
    """The exact key of :func:`_row_keys` as bytes (its fallback on a hash collision)."""
    keys = []
    indptr, ind, data = instance.indptr, instance.indices, instance.data
    for c in range(instance.n_candidates):
        lo, hi = indptr[c], indptr[c + 1]
        q = data[lo:hi]
        pos = q > 0
        keys.append(np.ascontiguousarray(ind[lo:hi][pos], dtype="<i4").tobytes() + b"|"
                    + np.ascontiguousarray(q[pos], dtype="<f8").tobytes())
    return keys


def _may_repeat(instance: Instance) -> bool:
    """Could two robots that see something have equal candidate sets? A cheap necessary
    test: a hash of the set of (row sum, row size) of each robot's non-empty rows, summed in
    sorted order (equal sets give bit-equal sums); a collision only costs the exact test."""
    positive = instance.data > 0
    rows = instance.entry_candidate
    total = np.bincount(rows, weights=np.where(positive, instance.data, 0.0),
                        minlength=instance.n_candidates)
    size = np.bincount(rows, weights=positive, minlength=instance.n_candidates)
    robot = instance.robot_of
    order = np.lexsort((size, total, robot))
    r, t, z = robot[order], total[order], size[order]
    first = np.ones(r.size, dtype=bool)
    first[1:] = (r[1:] != r[:-1]) | (t[1:] != t[:-1]) | (z[1:] != z[:-1])
    sel = first & (t > 0)
    mix = np.sin(t[sel] * 12.9898 + z[sel] * 78.233) * 43758.5453
    k = instance.n_robots
    h = np.bincount(r[sel], weights=mix, minlength=k)
    count = np.bincount(r[sel], minlength=k)
    seen = count > 0
    pairs = np.c_[h[seen], count[seen]]
    return bool(np.unique(pairs, axis=0).shape[0] < pairs.shape[0])


def interchangeable(instance: Instance, keys: list | None = None) -> list[np.ndarray]:
    """Classes of robots with equal candidate sets (as sets of rows), by first robot; a robot
    that sees nothing (every row empty) may be left a class of its own (merging it gains
    nothing)."""
    if keys is None and not _may_repeat(instance):
        return [np.array([j], dtype=np.int64) for j in range(instance.n_robots)]
    keys = _row_keys(instance) if keys is None else keys
    offsets = instance.offsets
    classes: dict[frozenset, list[int]] = {}
    for j in range(instance.n_robots):
        sig = frozenset(keys[offsets[j]:offsets[j + 1]])
        classes.setdefault(sig, []).append(j)
    return [np.asarray(v, dtype=np.int64) for v in classes.values()]


@dataclass(frozen=True)
class Aggregation:
    """Interchangeable robots merged: :attr:`instance` has one robot per class (its distinct
    rows as candidates) and :attr:`multiplicity` how many of them the class takes
    (``min(p, r)``, see the module docstring). :meth:`expand` maps a choice of rows back to
    an assignment of the original, :meth:`rows_of` an original assignment to the 0/1 row
    choice (a MIP start: duplicated rows are replaced by unused ones, which never lowers
    the value)."""

    original: Instance
    instance: Instance
    classes: tuple[np.ndarray, ...]       # original robots of each class
    multiplicity: np.ndarray              # rows each class chooses
    row_trajectory: tuple[np.ndarray, ...]  # class K, robot r of it, row x -> trajectory
    trajectory_row: tuple[np.ndarray, ...]  # original robot j, trajectory x -> row of its class

    @classmethod
    def apply(cls, instance: Instance, classes: list[np.ndarray] | None = None) -> "Aggregation":
        keys = None
        if classes is None:
            if _may_repeat(instance):
                keys = _row_keys(instance)
                classes = interchangeable(instance, keys)
            else:
                classes = [np.array([j], dtype=np.int64) for j in range(instance.n_robots)]
        if all(c.size == 1 for c in classes):  # nothing to merge: every robot its own class
            order = [int(c[0]) for c in classes]
            ident = [np.arange(instance.n_trajectories(j), dtype=np.int64) for j in order]
            if order == list(range(instance.n_robots)):
                return cls(instance, instance, tuple(classes),
                           np.ones(len(classes), dtype=np.int64),
                           tuple(t[None, :] for t in ident), tuple(ident))
        keys = _row_keys(instance) if keys is None else keys
        offsets, indptr = instance.offsets, instance.indptr
        rep_rows, counts, mult, traj = [], [], [], []
        back: list[np.ndarray] = [np.zeros(0, dtype=np.int64)] * instance.n_robots
        for members in classes:
            j0 = int(members[0])
            seen: dict[bytes, int] = {}
            rows = []
            for x in range(int(offsets[j0]), int(offsets[j0 + 1])):
                if keys[x] not in seen:
                    seen[keys[x]] = len(rows)
                    rows.append(x)
            rep_rows += rows
            counts.append(len(rows))
            mult.append(min(len(members), len(rows)))
            table = np.empty((members.size, len(rows)), dtype=np.int64)
            for r, j in enumerate(members):
                lo, hi = int(offsets[j]), int(offsets[j + 1])
                back[j] = np.array([seen[keys[x]] for x in range(lo, hi)], dtype=np.int64)
                table[r, back[j][::-1]] = np.arange(hi - lo)[::-1]  # first trajectory per row
            traj.append(table)
        rows = np.asarray(rep_rows, dtype=np.int64)
        lengths = indptr[rows + 1] - indptr[rows]
        pos = concat_ranges(indptr[rows], lengths)
        sub_indptr = np.zeros(rows.size + 1, dtype=np.int64)
        np.cumsum(lengths, out=sub_indptr[1:])
        sub_offsets = np.zeros(len(classes) + 1, dtype=np.int64)
        np.cumsum(counts, out=sub_offsets[1:])
        sub = Instance.from_csr(sub_indptr, instance.indices[pos], instance.data[pos],
                                sub_offsets, instance.n_targets, name=instance.name)
        return cls(instance, sub, tuple(classes), np.asarray(mult, dtype=np.int64), tuple(traj),
                   tuple(back))

    def without_dominated(self) -> "Aggregation":
        """The same aggregation without the rows dominated within their class
        (:func:`undominated` on :attr:`instance`). A set of rows containing a dominated row
        is worth no more than the set with that row swapped for its dominator (or dropped,
        when the dominator is in the set, and an unused row added), so the best choice of
        ``min(p, r')`` of the r' rows left is still optimal."""
        keep, rep = dominators(self.instance)
        if keep.all():
            return self
        sub, kept = self.instance.restrict(keep)
        mult = np.minimum(self.multiplicity, sub.trajectory_counts)
        new_index = []
        offs = self.instance.offsets
        for K in range(len(self.classes)):
            table = np.full(int(self.instance.n_trajectories(K)), -1, dtype=np.int64)
            table[kept[K]] = np.arange(kept[K].size)
            new_index.append(table[rep[offs[K]:offs[K + 1]] - offs[K]])  # a removed row: its dominator's
        traj = tuple(t[:, kept[K]] for K, t in enumerate(self.row_trajectory))
        back = list(self.trajectory_row)
        for K, members in enumerate(self.classes):
            for j in members:
                back[j] = new_index[K][self.trajectory_row[j]]
        return Aggregation(self.original, sub, self.classes, mult, traj, tuple(back))

    @property
    def useful(self) -> bool:
        """Does some class merge two or more robots that can see something? (Robots whose
        trajectories all see nothing are interchangeable too, but worth nothing.)"""
        offsets, indptr = self.instance.offsets, self.instance.indptr
        return any(c.size > 1 and bool(np.any(self.instance.data[indptr[offsets[K]]:
                                                                 indptr[offsets[K + 1]]] > 0))
                   for K, c in enumerate(self.classes))

    def expand(self, chosen: np.ndarray) -> np.ndarray:
        """An assignment of the original from ``chosen`` (a bool per row of :attr:`instance`,
        ``multiplicity[K]`` rows per class): the class's robots take its chosen rows in
        order, robots beyond the rows available take the first chosen row again."""
        out = np.zeros(self.original.n_robots, dtype=np.int64)
        offsets = self.instance.offsets
        for K, members in enumerate(self.classes):
            rows = np.flatnonzero(chosen[offsets[K]:offsets[K + 1]])
            if rows.size == 0:
                rows = np.array([0])
            for r, j in enumerate(members):
                out[j] = self.row_trajectory[K][r, rows[min(r, rows.size - 1)]]
        return out

    def rows_of(self, assignment: np.ndarray) -> np.ndarray:
        """The 0/1 row choice of an original assignment (a feasible point of the model)."""
        chosen = np.zeros(self.instance.n_candidates, dtype=bool)
        offsets = self.instance.offsets
        for K, members in enumerate(self.classes):
            local = {int(self.trajectory_row[j][assignment[j]]) for j in members}
            need = int(self.multiplicity[K])
            picked = sorted(local)[:need]
            spare = [x for x in range(int(offsets[K + 1] - offsets[K])) if x not in local]
            picked += spare[: need - len(picked)]
            chosen[offsets[K] + np.asarray(picked, dtype=np.int64)] = True
        return chosen
