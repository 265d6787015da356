"""Greedy for weighted MGC: Algorithm 1 of Tokekar, Isler and Franchi (IROS 2014).

Algorithm 1 keeps a covered set C and the set I of robots already assigned; k times it picks,
over every robot i not in I and every trajectory x of robot i, the R_i(x) for which
Q(R_i(x) ∪ C) is greatest, sets sigma(i) = x, C = C ∪ R_i(x), I = I ∪ {i}. Since Q(C) is
fixed within a round, "Q(R_i(x) ∪ C) greatest" is "marginal gain gain(R_i(x) | C) greatest".

Guarantee (Theorem 2 of the paper; Fisher, Nemhauser and Wolsey 1978, doi:10.1007/BFb0121195,
for monotone submodular maximisation over a matroid; Chekuri and Kumar 2004,
doi:10.1007/978-3-540-27821-4_7, for unweighted MGC): the assignment G it returns satisfies

    f(G) >= OPT / 2,

exactly (no epsilon) when every step takes an exact maximum; it is tight (see
``mgc.generators.adversarial``). The bound reported with the result is

    min( 2 f(G) + k tau,  min over greedy prefixes S of  f(S) + sum_j max_x gain(R_j(x) | S) ),

the second being valid for *any* S by submodularity (OPT <= f(S ∪ O) <= f(S) + sum over
robots of the best single gain; Nemhauser, Wolsey and Fisher 1978, doi:10.1007/BF01588971).
It is the dual bound B(w) of :mod:`mgc.objective` at w = coverage of S, so the certificate
w is carried in the result.

Ties. Values within ``tau = TIE_RTOL * W`` of the round's best (W: the instance's total
weight, an upper bound on every value) count as equal, and among them the lowest robot index,
then the lowest trajectory index, wins. With exact data (integers, dyadic fractions) this is
the plain "first maximum" rule; the tolerance keeps the choice independent of floating-point
summation order, which is what makes the fast implementations below return exactly the
paper's output. The 2 f(G) bound carries the matching k tau slack.

Implementations (all return the same assignment):

``greedy``
    maintains every candidate's marginal gain and updates only the candidates that share a
    target with the one just chosen (a column walk in CSC), plus each robot's best gain. Time
    O(nnz + sum over chosen c of sum over t in R(c) of deg(t) + k^2): near one pass over the
    data on geometric instances. Computes the bound over *all* prefixes.
``lazy-greedy``
    Minoux's lazy evaluation (1978, doi:10.1007/BFb0006528): a max-heap of stale gains, which
    by submodularity are upper bounds. The bound uses the empty and the full prefix only.
"""

from __future__ import annotations

import heapq
import time
from typing import Any, Literal, get_args

import numpy as np

from mgc.instance import Instance
from mgc.objective import coverage_of_candidates, evaluate, marginal_gains, robot_best_gains
from mgc.result import Result, Status
from mgc.solvers.registry import Guarantee, Method, half
from mgc.validation import check_choice

__all__ = ["TIE_RTOL", "ENGINES", "tie_tolerance", "greedy", "lazy_greedy", "greedy_certificate"]

#: Relative tie tolerance of the greedy choice (times the instance's total weight).
TIE_RTOL = 1e-10

#: Implementations of the greedy kernel: compiled by numba, or the same code interpreted.
Engine = Literal["numba", "python"]
ENGINES: tuple[str, ...] = get_args(Engine)


def tie_tolerance(instance: Instance) -> float:
    """tau = TIE_RTOL * W: values closer than this to the round's best are ties."""
    return TIE_RTOL * instance.total_weight


def greedy_certificate(
    instance: Instance, candidates: list[int], f_values: list[float], prefix_bounds: list[float],
) -> tuple[float, np.ndarray | None, int]:
    """Choose the tightest of the greedy bounds; return ``(bound, w, prefix_length)``.

    ``prefix_bounds[p]`` is f(S_p) + sum_j max_x gain(R_j(x) | S_p) for the first p picks
    (p = 0..k, possibly a subset of them as ``nan``); ``f_values[-1]`` is f(G).
    """
    k = instance.n_robots
    tau = tie_tolerance(instance)
    pb = np.asarray(prefix_bounds, dtype=np.float64)
    p_best = int(np.nanargmin(pb))
    w = coverage_of_candidates(instance, candidates[:p_best])
    bound = float(pb[p_best])
    two_f = 2.0 * f_values[-1] + k * tau
    if two_f < bound:
        return two_f, None, -1  # the 2 f(G) bound: no dual certificate of the B(w) form
    return bound, w, p_best


def _result(
    instance: Instance, method: str, assignment: np.ndarray, order: list[int],
    candidates: list[int], gains: list[float], prefix_bounds: list[float], t0: float,
    extra: dict[str, Any],
) -> Result:
    objective = evaluate(instance, assignment)
    f_values = list(np.cumsum([0.0, *gains]))
    f_values[-1] = objective
    bound, w, p_best = greedy_certificate(instance, candidates, f_values, prefix_bounds)
    bound = max(bound, objective)
    kind = "2 f(G)" if p_best < 0 else f"prefix of length {p_best}"
    stats = {"order": order, "gains": gains, "bound_from": kind,
             "prefix_bounds": [None if np.isnan(b) else float(b) for b in prefix_bounds],
             **extra}
    return Result(
        method=method, status=Status.APPROXIMATE, objective=objective,
        assignment=tuple(int(a) for a in assignment), bound=bound,
        seconds=time.perf_counter() - t0,
        message=f"Algorithm 1 (greedy): objective >= OPT/2; bound from {kind}",
        stats=stats, certificate=w,
    )


def _greedy_kernel(indptr, indices, data, c_indptr, c_rows, c_data, offsets, robot_of, tau,
                   n_targets, assignment, order, chosen, step_gains, prefix_bounds):  # pragma: no cover - compiled
    """Algorithm 1 with incremental gains (compiled by numba; plain Python without it).

    Fills ``assignment``, ``order``, ``chosen``, ``step_gains`` (length k) and
    ``prefix_bounds`` (length k + 1); returns the number of gain updates.
    """
    k = offsets.shape[0] - 1
    n_cand = indptr.shape[0] - 1
    gains = np.zeros(n_cand)
    for c in range(n_cand):
        s = 0.0
        for e in range(indptr[c], indptr[c + 1]):
            s += data[e]
        gains[c] = s
    best = np.zeros(k)
    for j in range(k):
        b = -1.0
        for c in range(offsets[j], offsets[j + 1]):
            if gains[c] > b:
                b = gains[c]
        best[j] = b
    cov = np.zeros(n_targets)
    is_open = np.ones(k, dtype=np.bool_)
    dirty = np.zeros(k, dtype=np.bool_)
    dirty_list = np.zeros(k, dtype=np.int64)
    f = 0.0
    updates = 0
    for p in range(k):
        total = 0.0
        top = -np.inf
        for j in range(k):
            total += best[j]
            if is_open[j] and best[j] > top:
                top = best[j]
        prefix_bounds[p] = f + total
        threshold = top - tau
        j_star = -1
        for j in range(k):
            if is_open[j] and best[j] >= threshold:
                j_star = j
                break
        c_star = offsets[j_star]
        for c in range(offsets[j_star], offsets[j_star + 1]):
            if gains[c] >= threshold:
                c_star = c
                break
        g = gains[c_star]
        assignment[j_star] = c_star - offsets[j_star]
        order[p] = j_star
        chosen[p] = c_star
        step_gains[p] = g
        f += g
        is_open[j_star] = False
        n_dirty = 0
        for e in range(indptr[c_star], indptr[c_star + 1]):
            t = indices[e]
            q = data[e]
            old = cov[t]
            if q <= old:
                continue
            for e2 in range(c_indptr[t], c_indptr[t + 1]):
                qv = c_data[e2]
                if qv > old:
                    r = c_rows[e2]
                    delta = (qv - old) - max(qv - q, 0.0)
                    gains[r] = max(gains[r] - delta, 0.0)
                    jr = robot_of[r]
                    if not dirty[jr]:
                        dirty[jr] = True
                        dirty_list[n_dirty] = jr
                        n_dirty += 1
                    updates += 1
            cov[t] = q
        for d in range(n_dirty):
            j = dirty_list[d]
            dirty[j] = False
            b = -1.0
            for c in range(offsets[j], offsets[j + 1]):
                if gains[c] > b:
                    b = gains[c]
            best[j] = b
    total = 0.0
    for j in range(k):
        total += best[j]
    prefix_bounds[k] = f + total
    return updates


_COMPILED = None


def _compiled_kernel():
    """The numba-compiled kernel (compiled once, cached on disk); the Python one without numba."""
    global _COMPILED
    if _COMPILED is None:
        try:
            import numba
        except ImportError:  # pragma: no cover - numba is a dependency
            _COMPILED = _greedy_kernel
        else:
            _COMPILED = numba.njit(cache=True, nogil=True)(_greedy_kernel)
    return _COMPILED


def greedy(instance: Instance, *, engine: Engine = "numba") -> Result:
    """Algorithm 1 exactly, with incremental gains; bound over all greedy prefixes.

    Guarantee: ``objective >= (OPT - k tau) / 2`` (``OPT / 2`` without near-ties) and
    ``objective <= OPT <= bound``. ``engine`` is ``"numba"`` (the compiled kernel, default)
    or ``"python"`` (the same kernel interpreted; slow, for checking). It takes no time
    limit: it always finishes in near-linear time.
    """
    t0 = time.perf_counter()
    check_choice("engine", engine, ENGINES)
    kernel = _compiled_kernel() if engine == "numba" else _greedy_kernel
    k = instance.n_robots
    csc = instance.qualities_csc
    assignment = np.zeros(k, dtype=np.int64)
    order = np.zeros(k, dtype=np.int64)
    chosen = np.zeros(k, dtype=np.int64)
    step_gains = np.zeros(k)
    prefix_bounds = np.zeros(k + 1)
    updates = kernel(
        instance.indptr, instance.indices, instance.data,
        csc.indptr.astype(np.int64), csc.indices.astype(np.int64), csc.data,
        instance.offsets, instance.robot_of.astype(np.int64), tie_tolerance(instance),
        instance.n_targets, assignment, order, chosen, step_gains, prefix_bounds,
    )
    return _result(instance, "greedy", assignment, order.tolist(), chosen.tolist(),
                   step_gains.tolist(), prefix_bounds.tolist(), t0,
                   {"gain_updates": int(updates), "engine": engine})


def lazy_greedy(instance: Instance) -> Result:
    """Algorithm 1 with Minoux's lazy evaluations: the same assignment as :func:`greedy`.

    Stale gains are upper bounds (submodularity), so a candidate whose stale gain is below
    the round's best fresh gain minus tau can be skipped. The reported bound is the tightest
    of 2 f(G) + k tau and the prefix bound at the empty and the full assignment.
    """
    t0 = time.perf_counter()
    k = instance.n_robots
    offsets = instance.offsets
    robot_of = instance.robot_of
    indptr, indices, data = instance.indptr, instance.indices, instance.data
    tau = tie_tolerance(instance)
    cov = np.zeros(instance.n_targets)
    initial = marginal_gains(instance, cov)
    prefix_bounds = [float(robot_best_gains(instance, initial).sum())] + [np.nan] * (k - 1)
    heap = [(-float(g), c) for c, g in enumerate(initial)]
    heapq.heapify(heap)
    open_robot = np.ones(k, dtype=bool)
    assignment = np.zeros(k, dtype=np.int64)
    order: list[int] = []
    chosen: list[int] = []
    step_gains: list[float] = []
    evaluations = 0
    for p in range(k):
        fresh: dict[int, float] = {}
        top = -np.inf
        while heap and -heap[0][0] >= top - tau:
            _, c = heapq.heappop(heap)
            if not open_robot[robot_of[c]]:
                continue
            lo, hi = indptr[c], indptr[c + 1]
            g = float(np.maximum(data[lo:hi] - cov[indices[lo:hi]], 0.0).sum()) if p else float(initial[c])
            evaluations += 1
            fresh[c] = g
            top = max(top, g)
        c_star = min(c for c, g in fresh.items() if g >= top - tau)
        for c, g in fresh.items():
            if c != c_star:
                heapq.heappush(heap, (-g, c))
        j = int(robot_of[c_star])
        assignment[j] = c_star - int(offsets[j])
        open_robot[j] = False
        order.append(j)
        chosen.append(c_star)
        step_gains.append(fresh[c_star])
        lo, hi = indptr[c_star], indptr[c_star + 1]
        idx = indices[lo:hi]
        cov[idx] = np.maximum(cov[idx], data[lo:hi])
    final = marginal_gains(instance, cov)
    prefix_bounds.append(float(cov.sum() + robot_best_gains(instance, final).sum()))
    return _result(instance, "lazy-greedy", assignment, order, chosen, step_gains, prefix_bounds,
                   t0, {"evaluations": evaluations})


#: Algorithm 1's guarantee (Theorem 2 of the paper), shared by both implementations.
GUARANTEE = Guarantee(
    "objective >= (OPT - k tau) / 2, tau = 1e-10 W the tie tolerance (OPT / 2 without "
    "near-ties); bound >= OPT",
    "Tokekar, Isler and Franchi 2014, Theorem 2; Fisher, Nemhauser and Wolsey 1978, "
    "doi:10.1007/BFb0121195", "1/2", half)

METHODS = (
    Method("greedy", greedy, "heuristic", GUARANTEE,
           "Algorithm 1 of the paper (ties: lowest robot, then lowest trajectory) with "
           "incremental gains; bound = min(2 f(G) + k tau, best greedy-prefix bound) with its "
           "dual certificate",
           option_help={"engine": "numba (compiled kernel) or python (the same code, "
                                  "interpreted)"}),
    Method("lazy-greedy", lazy_greedy, "heuristic", GUARANTEE,
           "the same assignment with Minoux's lazy evaluations; bound from the empty and the "
           "full prefix"),
)
