"""Adversarial families with known greedy value, optimum and LP value.

Each function states, in its docstring, the value of the greedy algorithm of Section V
(Algorithm 1 of Tokekar, Isler and Franchi, IROS 2014: repeatedly give the robot with the
largest marginal gain its best trajectory), the optimum OPT, and the optimum LP of the LP
relaxation ``max sum q_ci y_ci, y_ci <= s_c, sum_c y_ci <= 1, sum_{c of j} s_c = 1``. The
values are also recorded in ``meta["known"]`` as ``{"greedy", "opt", "lp"}``; the tests
check them against the solvers.

The first two are the classic tight examples of the 1/2 bound for greedy on maximum coverage
under a partition matroid (Chekuri and Kumar, APPROX 2004, doi:10.1007/978-3-540-27821-4_7):
greedy / OPT tends to 1/2. :func:`lp_gap` is the standard integrality-gap family of the
coverage LP under group constraints: OPT / LP = 1 - (1 - 1/k)^k, which tends to 1 - 1/e.

Every function takes ``rng`` like the other generators. With ``shuffle=True`` the robots,
each robot's trajectories and the target labels are permuted at random (the values do not
change; a solver that depends on the order is exposed); otherwise ``rng`` only sets the seed
recorded in ``meta``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mgc.generators._common import generator_meta, resolve_rng
from mgc.instance import Instance
from mgc.validation import check_bool, check_float, check_int

__all__ = ["weighted_trap", "unweighted_trap", "lp_gap", "disjoint_copies", "shuffled"]

VERSION = 1

#: Largest k accepted by :func:`lp_gap` (k^k targets, k^(k+1) stored qualities).
LP_GAP_MAX_K = 7


def _robots_param(robots: Any) -> tuple[int, int]:
    robots = check_int("robots", robots, minimum=2)
    return robots, robots // 2


def disjoint_copies(instance: Instance, copies: int, *, idle_robots: int = 0,
                    name: str | None = None, meta: dict[str, Any] | None = None) -> Instance:
    """``copies`` disjoint copies of ``instance`` (targets relabelled per copy), plus
    ``idle_robots`` robots with one empty trajectory each.

    With more than one copy, robot and target names get the copy number as a suffix
    (``"A.0"``, ``"A.1"``, ...).

    Greedy value, OPT and LP all scale by ``copies`` (the problem separates over the copies,
    and an idle robot adds nothing); the greedy value does so whatever the tie-breaking when
    greedy's choices in one copy are strict (no ties), as in the families of this module.
    """
    copies = check_int("copies", copies, minimum=1)
    idle_robots = check_int("idle_robots", idle_robots, minimum=0)
    n = instance.n_targets
    nnz = instance.nnz
    c = instance.n_candidates
    k = instance.n_robots
    indptr = np.concatenate(
        [np.zeros(1, dtype=np.int64)]
        + [instance.indptr[1:] + r * nnz for r in range(copies)]
        + [np.full(idle_robots, copies * nnz, dtype=np.int64)])
    indices = np.concatenate([instance.indices.astype(np.int64) + r * n for r in range(copies)])
    data = np.tile(instance.data, copies)
    offsets = np.concatenate(
        [np.zeros(1, dtype=np.int64)]
        + [instance.offsets[1:] + r * c for r in range(copies)]
        + [copies * c + np.arange(1, idle_robots + 1, dtype=np.int64)])
    def label(nm: str, r: int) -> str:
        return nm if copies == 1 else f"{nm}.{r}"

    robot_names = [label(nm, r) for r in range(copies) for nm in instance.robot_names]
    robot_names += [f"idle{i}" for i in range(idle_robots)]
    traj_names = list(instance.trajectory_names) * copies + ["idle"] * idle_robots
    target_names = None
    if instance.target_names is not None:
        target_names = [label(nm, r) for r in range(copies) for nm in instance.target_names]
    assert offsets.size == copies * k + idle_robots + 1
    return Instance.from_csr(indptr, indices, data, offsets, n * copies, robot_names=robot_names,
                             trajectory_names=traj_names, target_names=target_names,
                             name=instance.name if name is None else name,
                             meta=instance.meta if meta is None else meta)


def shuffled(instance: Instance, gen: np.random.Generator) -> Instance:
    """``instance`` with robots, trajectories within each robot, and targets permuted."""
    k = instance.n_robots
    robot_perm = gen.permutation(k)
    target_perm = gen.permutation(instance.n_targets)  # new label of old target i
    rows: list[int] = []
    for j in robot_perm:
        lo, hi = int(instance.offsets[j]), int(instance.offsets[j + 1])
        rows.extend(lo + gen.permutation(hi - lo))
    rows_a = np.asarray(rows, dtype=np.int64)
    lengths = np.diff(instance.indptr)[rows_a]
    indptr = np.zeros(rows_a.size + 1, dtype=np.int64)
    np.cumsum(lengths, out=indptr[1:])
    pos = np.concatenate([np.arange(instance.indptr[r], instance.indptr[r + 1]) for r in rows_a]) \
        if rows_a.size else np.zeros(0, dtype=np.int64)
    pos = pos.astype(np.int64)
    indices = target_perm[instance.indices[pos]]
    data = instance.data[pos]
    offsets = np.zeros(k + 1, dtype=np.int64)
    np.cumsum(instance.trajectory_counts[robot_perm], out=offsets[1:])
    target_names = None
    if instance.target_names is not None:
        names = [""] * instance.n_targets
        for old, new in enumerate(target_perm):
            names[int(new)] = instance.target_names[old]
        target_names = names
    return Instance.from_csr(indptr, indices, data, offsets, instance.n_targets,
                             robot_names=[instance.robot_names[j] for j in robot_perm],
                             trajectory_names=[instance.trajectory_names[r] for r in rows_a],
                             target_names=target_names, name=instance.name, meta=instance.meta)


def _finish(base: Instance, copies: int, idle: int, shuffle: bool, gen, seed, gen_name: str,
            params: dict[str, Any], known: dict[str, float], name: str) -> Instance:
    meta = generator_meta(gen_name, VERSION, params, seed, known=known)
    inst = disjoint_copies(base, copies, idle_robots=idle, name=name, meta=meta)
    check_bool("shuffle", shuffle)
    return shuffled(inst, gen) if shuffle else inst


def weighted_trap(eps: float = 0.1, *, robots: int = 2, shuffle: bool = False,
                  rng: Any = None, name: str | None = None) -> Instance:
    """The weighted greedy trap: greedy gets (1 + eps) / 2 of the optimum.

    One gadget has two robots and two targets a, b: robot A chooses ``{a: 1 + eps}`` or
    ``{b: 1}``, robot B has only ``{a: 1}``. Greedy first gives A the heavier ``{a: 1+eps}``,
    after which B adds nothing: **greedy = 1 + eps**; the optimum sends A to b and B to a:
    **OPT = 2**; the LP relaxation has no gap: **LP = 2** (for 0 < eps < 1 its objective is
    at most ``2 - (1 - eps) s`` with s the weight of A's first trajectory).

    ``robots`` >= 2 robots make ``robots // 2`` disjoint gadgets (plus one idle robot with an
    empty trajectory when ``robots`` is odd): greedy = (robots // 2)(1 + eps),
    OPT = LP = 2 (robots // 2). Needs 0 < eps < 1 (at eps >= 1 greedy's choice is optimal).
    """
    eps = check_float("eps", eps, minimum=0.0, maximum=1.0, strict_minimum=True,
                      strict_maximum=True)
    robots, copies = _robots_param(robots)
    gen, seed = resolve_rng(rng)
    base = Instance.from_covers([[{0: 1.0 + eps}, {1: 1.0}], [{0: 1.0}]], n_targets=2,
                                robot_names=["A", "B"], trajectory_names=["a", "b", "a"],
                                target_names=["a", "b"])
    known = {"greedy": copies * (1.0 + eps), "opt": 2.0 * copies, "lp": 2.0 * copies}
    params = {"eps": eps, "robots": robots, "shuffle": shuffle}
    if name is None:
        name = f"weighted-trap-eps{eps:g}-r{robots}"
    return _finish(base, copies, robots % 2, shuffle, gen, seed, "weighted-trap", params, known, name)


def unweighted_trap(n: int = 3, *, robots: int = 2, shuffle: bool = False,
                    rng: Any = None, name: str | None = None) -> Instance:
    """The unweighted greedy trap: greedy covers (n + 1) / (2 n) of the optimum.

    One gadget has two robots and 2n + 1 targets t1..tn, u1..un, e (all qualities 1): robot A
    chooses G = {t1..tn, e} or O = {u1..un}, robot B has only T = {t1..tn}. Greedy takes the
    largest set G first (n + 1 targets), after which T adds nothing: **greedy = n + 1**; the
    optimum is O and T: **OPT = 2n**; **LP = 2n** (the LP objective is at most
    ``2n - (n - 1) s`` with s the weight of G). For n = 1 greedy is optimal (2 = 2).

    ``robots`` >= 2 robots make ``robots // 2`` disjoint gadgets (plus an idle robot when odd):
    greedy = (robots // 2)(n + 1), OPT = LP = 2n (robots // 2).
    """
    n = check_int("n", n, minimum=1)
    robots, copies = _robots_param(robots)
    gen, seed = resolve_rng(rng)
    t = list(range(n))
    u = list(range(n, 2 * n))
    e = 2 * n
    g = {i: 1.0 for i in t + [e]}
    o = {i: 1.0 for i in u}
    tt = {i: 1.0 for i in t}
    names = [f"t{i + 1}" for i in range(n)] + [f"u{i + 1}" for i in range(n)] + ["e"]
    base = Instance.from_covers([[g, o], [tt]], n_targets=2 * n + 1, robot_names=["A", "B"],
                                trajectory_names=["G", "O", "T"], target_names=names)
    known = {"greedy": float(copies * (n + 1)), "opt": float(2 * n * copies),
             "lp": float(2 * n * copies)}
    params = {"n": n, "robots": robots, "shuffle": shuffle}
    if name is None:
        name = f"unweighted-trap-n{n}-r{robots}"
    return _finish(base, copies, robots % 2, shuffle, gen, seed, "unweighted-trap", params, known, name)


def lp_gap(k: int = 3, *, shuffle: bool = False, rng: Any = None,
           name: str | None = None) -> Instance:
    """The LP integrality-gap family: OPT / LP = 1 - (1 - 1/k)^k -> 1 - 1/e.

    k robots with k trajectories each; the targets are all k^k tuples over {0..k-1} (target
    index = the tuple read as a base-k number, entry j the j-th digit from the most
    significant); trajectory a of robot j covers, with quality 1, the k^(k-1) tuples whose
    j-th entry is a. Every assignment sigma misses exactly the (k-1)^k tuples with
    t_j != sigma(j) for all j, so every assignment, greedy's included, is optimal:
    **greedy = OPT = k^k - (k-1)^k**. Giving each trajectory weight 1/k covers every tuple
    fractionally once: **LP = k^k**. Sizes: k^k targets, k^(k+1) stored qualities (k <= 7).
    """
    k = check_int("k", k, minimum=1, maximum=LP_GAP_MAX_K)
    gen, seed = resolve_rng(rng)
    n = k ** k
    targets = np.arange(n, dtype=np.int64)
    digits = np.stack([(targets // k ** (k - 1 - j)) % k for j in range(k)])  # (k, n)
    rows = digits + (np.arange(k) * k)[:, None]  # candidate index of (robot j, trajectory a)
    rows = rows.ravel()
    cols = np.tile(targets, k)
    order = np.lexsort((cols, rows))
    rows, cols = rows[order], cols[order]
    indptr = np.zeros(k * k + 1, dtype=np.int64)
    np.cumsum(np.bincount(rows, minlength=k * k), out=indptr[1:])
    offsets = np.arange(0, k * k + 1, k, dtype=np.int64)
    known = {"greedy": float(n - (k - 1) ** k), "opt": float(n - (k - 1) ** k), "lp": float(n)}
    params = {"k": k, "shuffle": shuffle}
    meta = generator_meta("lp-gap", VERSION, params, seed, known=known)
    inst = Instance.from_csr(indptr, cols, np.ones(cols.size), offsets, n,
                             trajectory_names=[f"a{a}" for _ in range(k) for a in range(k)],
                             name=f"lp-gap-k{k}" if name is None else name, meta=meta)
    check_bool("shuffle", shuffle)
    return shuffled(inst, gen) if shuffle else inst
