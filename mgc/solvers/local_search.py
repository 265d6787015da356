"""Single-robot swap local search, oblivious and non-oblivious.

The neighbourhood of an assignment sigma is every assignment that differs from it in one
robot's trajectory ("a swap"): sum_j (m_j - 1) neighbours.

``local-search`` (oblivious: guided by the objective f itself)
    From a start (greedy by default, or ``lp-round``, or any assignment) apply swaps that
    raise f by more than ``tau = IMPROVEMENT_RTOL * W`` (1e-10 W) until none is left or ``max_passes`` is
    reached. A *pass* is one scan of the whole neighbourhood. ``strategy="first"``
    (default): robots are scanned in index order and each, in turn, moves at once to its
    best trajectory given the others if that is an improvement (first improving robot,
    best trajectory of that robot; up to k moves per pass). ``strategy="best"``: every swap
    of every robot is evaluated and the single best one is applied (steepest ascent; one
    move per pass).

    Guarantee: ``objective >= f(start)`` (only improving swaps are applied); at a swap-local
    optimum ``objective >= (OPT - k tau) / 2`` (Fisher, Nemhauser and Wolsey 1978,
    doi:10.1007/BFb0121195, for monotone submodular f over a matroid), and from the greedy
    start ``objective >= f(greedy) >= OPT / 2`` whatever stops it (greedy's guarantee is
    exact).

``non-oblivious-local-search``
    The local search of Filmus and Ward, guided by an auxiliary potential instead of f.
    Weighted MGC is weighted maximum coverage over the elements (i, a) -- "target i is seen
    with quality at least l_a", weight l_a - l_{a+1} -- so their potential for coverage,
    ``g(S) = sum_elements weight * alpha_{h_S(element)}`` with h the number of chosen sets
    covering the element, becomes, per target, a weighted sum of the order statistics of the
    chosen qualities v_(1) >= v_(2) >= ...::

        g(sigma) = sum_i sum_t beta_t * v_(t)(i),
        beta_t = alpha_t - alpha_{t-1} = (1/e) int_0^1 e^p (1 - p)^(t-1) dp,

    so beta_1 = 1 - 1/e, beta_{t+1} = t beta_t - 1/e (the recurrence of the paper), decreasing
    to 0 like 1/t (:func:`fw_weights`). A swap-local optimum of g satisfies
    ``f(sigma) >= (1 - 1/e) OPT`` (their locality ratio; up to O(k tau) for our stopping
    tolerance). Filmus and Ward make the search polynomial with (1 + eps)-approximate
    improvements and partial enumeration; here the search is capped by ``max_passes``
    instead, and it starts from greedy on f (the locality argument holds for any local
    optimum; the start only affects the running time). ``polish=True`` finishes with the
    oblivious search on f, which can only raise f. The guarantee holds only when the search
    ends at a local optimum (``stats["local_optimum"]``).

    References: Y. Filmus and J. Ward, "The power of local search: maximum coverage over a
    matroid", STACS 2012, doi:10.4230/LIPIcs.STACS.2012.601; "Monotone submodular
    maximization over a matroid via non-oblivious local search", SIAM J. Comput. 43 (2014)
    514-542, doi:10.1137/130920277 (FOCS 2012 version: "A tight combinatorial algorithm for
    submodular maximization subject to a matroid constraint").

Bound. Both report ``min(B(cov(result)), greedy's bound when started from greedy)``:
``B(w)`` of :func:`mgc.dual_bound` at w = the final coverage is ``f + sum_j max_x
gain(R_j(x) | result)``, valid for any assignment by submodularity (and at most 2f + k tau at
a swap-local optimum of f); greedy's bound is valid whatever assignment is returned. The
certificate w is carried when the minimum is a B(w).

Swap evaluation. Oblivious: the value of robot j switching to x is ``gain(x | cov_-j) -
gain(sigma(j) | cov_-j)`` where ``cov_-j``, the coverage without robot j, comes from the top two
chosen qualities of each target (O(row) per candidate). Non-oblivious: the change of
g_i when q is inserted into the other robots' sorted qualities u_1 >= ... at rank r is
``beta_r q + sum_{t >= r} (beta_{t+1} - beta_t) u_t``, evaluated for all of robot j's
entries in one sort over the targets robot j sees.
"""

from __future__ import annotations

import math
import time
from typing import Any, Literal, get_args

import numpy as np

from mgc import tolerances
from mgc._csr import concat_ranges, row_positions
from mgc.errors import InvalidArgumentError
from mgc.instance import Instance
from mgc.objective import coverage, dual_bound, evaluate
from mgc.result import Result, Status
from mgc.solvers import _prepare
from mgc.solvers._progress import Progress
from mgc.solvers.greedy import greedy
from mgc.solvers.registry import Guarantee, Method, half, one_minus_inv_e
from mgc.solvers.rounding import lp_round
from mgc.validation import check_bool, check_choice, check_int

__all__ = ["local_search", "non_oblivious_local_search", "fw_weights", "potential",
           "STRATEGIES", "DEFAULT_MAX_PASSES", "IMPROVEMENT_RTOL", "improvement_threshold"]

#: How a pass picks its move: the first improving robot, or the single best swap.
Strategy = Literal["first", "best"]
STRATEGIES: tuple[str, ...] = get_args(Strategy)

#: Default cap on passes (scans of the whole neighbourhood).
DEFAULT_MAX_PASSES = 1000

#: A swap is applied only when it raises its objective by more than this times W (the
#: instance's total weight): the search stops at a tau-local optimum, tau = IMPROVEMENT_RTOL W,
#: instead of chasing improvements at the level of rounding.
IMPROVEMENT_RTOL = tolerances.IMPROVEMENT


def improvement_threshold(instance: Instance) -> float:
    """tau = IMPROVEMENT_RTOL * W: the smallest improvement a swap must bring."""
    return IMPROVEMENT_RTOL * instance.total_weight


def fw_weights(h: int) -> np.ndarray:
    """``(h,)`` Filmus-Ward weights beta_1..beta_h for weighted coverage.

    ``beta_t = (1/e) int_0^1 e^p (1-p)^(t-1) dp = (1/e) sum_{s >= 0} (t-1)! / (t+s)!``
    (computed by the series, which is stable, unlike the recurrence
    ``beta_{t+1} = t beta_t - 1/e``). beta_1 = 1 - 1/e; decreasing, positive.
    """
    out = np.empty(max(0, int(h)))
    for t in range(1, out.size + 1):
        total, term, s = 0.0, 1.0 / t, 0
        while term > 1e-18 * max(total, 1e-300) or s == 0:
            total += term
            s += 1
            term /= t + s
        out[t - 1] = total / math.e
    return out


def potential(instance: Instance, assignment: Any, beta: Any = None) -> float:
    """g(sigma) = sum_i sum_t beta_t v_(t)(i) (chosen qualities of target i, sorted desc).

    ``beta`` defaults to :func:`fw_weights`; ``beta = [1]`` gives f itself.
    """
    rows = instance.candidates_of(assignment)
    beta = fw_weights(instance.n_robots) if beta is None else np.asarray(beta, dtype=np.float64)
    pos = row_positions(instance.indptr, rows)
    t = instance.indices[pos].astype(np.int64)
    q = instance.data[pos]
    order = np.lexsort((-q, t))
    t, q = t[order], q[order]
    if t.size == 0:
        return 0.0
    start = np.ones(t.size, dtype=bool)
    start[1:] = t[1:] != t[:-1]
    first = np.maximum.accumulate(np.where(start, np.arange(t.size), 0))
    rank = np.arange(t.size) - first  # 0-based
    b = np.zeros(t.size)
    ok = rank < beta.size
    b[ok] = beta[rank[ok]]
    return float(np.sum(b * q))


# ---------------------------------------------------------------------------- shared
def _check_strategy(strategy: Any) -> str:
    return check_choice("strategy", strategy, STRATEGIES)


def _check_passes(max_passes: Any) -> int:
    return check_int("max_passes", max_passes, minimum=0)


def _start(instance: Instance, start: Any) -> tuple[np.ndarray, Result | None, str]:
    """The start assignment, the Result that produced it (if a method did), and its label."""
    if isinstance(start, str):
        if start == "greedy":

            r = greedy(instance)
        elif start == "lp-round":

            r = lp_round(instance)
        else:
            raise InvalidArgumentError("start", start,
                                       "must be 'greedy', 'lp-round' or an assignment")
        return np.asarray(r.assignment, dtype=np.int64), r, start
    if isinstance(start, Result):
        if start.assignment is None:
            raise InvalidArgumentError("start", start.method, "the result has no assignment")
        # A Result passed in is used as a start only: its bound is not taken over.
        return (instance.check_assignment(start.assignment, field="start"), None,
                f"a {start.method} result")
    return instance.check_assignment(start, field="start"), None, "assignment"


def _finish(instance: Instance, method: str, assignment: np.ndarray, start_result: Result | None,
            start_label: str, f_start: float, t0: float, message: str,
            stats: dict[str, Any], limit: str | None) -> Result:
    objective = evaluate(instance, assignment)
    cov = coverage(instance, assignment)
    b_cov = dual_bound(instance, cov)
    bound, cert, source = b_cov, cov, "B(w) at the final coverage"
    # The bound of a start this module computed itself (greedy, lp-round) is a bound on OPT
    # whatever assignment is returned (a Result passed in by the caller is not used).
    if start_result is not None and start_result.bound is not None \
            and start_result.bound < bound:
        bound, cert = start_result.bound, start_result.certificate
        source = f"{start_label}'s bound"
        if start_label == "greedy":
            source += f" ({start_result.stats.get('bound_from', '')})"
    bound = max(bound, objective)
    stats = {"start": start_label, "start_objective": f_start, "bound_from": source,
             "coverage_bound": b_cov, **stats}
    if start_result is not None and start_label == "greedy":
        stats["greedy_objective"] = start_result.objective
        stats["greedy_bound"] = start_result.bound
    return Result(method=method, status=Status.APPROXIMATE, objective=objective,
                  assignment=tuple(int(a) for a in assignment), bound=bound,
                  seconds=time.perf_counter() - t0, message=message, limit=limit, stats=stats,
                  certificate=cert)


class _Top2:
    """Per target: the best chosen quality, the robot giving it, and the second best."""

    def __init__(self, instance: Instance, chosen: np.ndarray) -> None:
        self.instance = instance
        n = instance.n_targets
        self.chosen_mask = np.zeros(instance.n_candidates, dtype=bool)
        self.chosen_mask[chosen] = True
        self.top1 = np.zeros(n)
        self.top2 = np.zeros(n)
        self.robot1 = np.full(n, -1, dtype=np.int64)
        self.refresh(np.arange(n))

    def refresh(self, targets: np.ndarray) -> None:
        inst = self.instance
        csc = inst.qualities_csc
        targets = np.asarray(targets, dtype=np.int64)
        if targets.size == 0:
            return
        lengths = csc.indptr[targets + 1] - csc.indptr[targets]
        pos = concat_ranges(csc.indptr[targets], lengths)
        rows = csc.indices[pos]
        keep = self.chosen_mask[rows]
        t = np.repeat(targets, lengths)[keep]
        q = csc.data[pos][keep]
        r = inst.robot_of[rows[keep]]
        self.top1[targets] = 0.0
        self.top2[targets] = 0.0
        self.robot1[targets] = -1
        if t.size == 0:
            return
        order = np.lexsort((-q, t))
        t, q, r = t[order], q[order], r[order]
        first = np.ones(t.size, dtype=bool)
        first[1:] = t[1:] != t[:-1]
        self.top1[t[first]] = q[first]
        self.robot1[t[first]] = r[first]
        second = np.zeros(t.size, dtype=bool)
        second[1:] = first[:-1] & ~first[1:]
        self.top2[t[second]] = q[second]

    def without(self, targets: np.ndarray, robot: np.ndarray | int) -> np.ndarray:
        """Coverage of ``targets`` by the chosen candidates of every robot but ``robot``."""
        return np.where(self.robot1[targets] == robot, self.top2[targets], self.top1[targets])


def _pick(delta: np.ndarray, tau: float) -> int:
    """Index of the largest delta; among those within tau of it, the lowest index."""
    top = delta.max()
    return int(np.argmax(delta >= top - tau))


# ---------------------------------------------------------------------------- oblivious
def _run_passes(one_pass, max_passes: int, deadline: float | None) -> tuple[int, str | None, bool]:
    """Call ``one_pass()`` (returns ``(improved, out_of_time)``) until no pass improves, the
    pass cap or the deadline; return ``(passes, limit, local_optimum)``."""
    passes = 0
    with Progress(None, "local search", unit="pass") as progress:  # on a terminal only
        while True:
            if passes >= max_passes:
                return passes, "passes", False
            if deadline is not None and time.perf_counter() > deadline:
                return passes, "time", False
            passes += 1
            improved, out_of_time = one_pass()
            progress.step()
            if out_of_time:
                return passes, "time", False
            if not improved:
                return passes, None, True


def _out_of_time(deadline: float | None) -> bool:
    return deadline is not None and time.perf_counter() > deadline


def _oblivious(instance: Instance, assignment: np.ndarray, *, strategy: str, max_passes: int,
               deadline: float | None) -> tuple[np.ndarray, dict[str, Any], str | None]:
    k = instance.n_robots
    offsets = instance.offsets
    indptr, indices, data = instance.indptr, instance.indices, instance.data
    counts = instance.trajectory_counts
    tau = improvement_threshold(instance)
    entry_row = instance.entry_candidate
    entry_robot = instance.entry_robot
    assignment = assignment.copy()
    chosen = offsets[:-1] + assignment
    top = _Top2(instance, chosen)
    moves = 0
    gain_total = 0.0

    def apply(j: int, x: int) -> None:
        nonlocal moves
        old, new = int(chosen[j]), int(offsets[j]) + x
        top.chosen_mask[old] = False
        top.chosen_mask[new] = True
        chosen[j] = new
        assignment[j] = x
        affected = np.union1d(indices[indptr[old]:indptr[old + 1]],
                              indices[indptr[new]:indptr[new + 1]])
        top.refresh(affected)
        moves += 1

    def one_pass() -> tuple[bool, bool]:
        nonlocal gain_total
        improved = False
        if strategy == "best":
            cm = top.without(indices, entry_robot)
            gains = np.bincount(entry_row, weights=np.maximum(data - cm, 0.0),
                                minlength=instance.n_candidates)
            delta = gains - np.repeat(gains[chosen], counts)
            c = _pick(delta, tau)
            if delta[c] > tau:
                j = int(instance.robot_of[c])
                gain_total += float(delta[c])
                apply(j, c - int(offsets[j]))
                improved = True
            return improved, False
        for j in range(k):
            lo, hi = int(offsets[j]), int(offsets[j + 1])
            if hi - lo < 2:
                continue
            a, b = int(indptr[lo]), int(indptr[hi])
            t = indices[a:b]
            cm = top.without(t, j)
            gains = np.bincount(entry_row[a:b] - lo, weights=np.maximum(data[a:b] - cm, 0.0),
                                minlength=hi - lo)
            delta = gains - gains[assignment[j]]
            x = _pick(delta, tau)
            if delta[x] > tau:
                gain_total += float(delta[x])
                apply(j, x)
                improved = True
            if _out_of_time(deadline):
                return improved, True
        return improved, False

    passes, limit, local_optimum = _run_passes(one_pass, max_passes, deadline)
    return assignment, {"passes": passes, "moves": moves, "local_optimum": local_optimum,
                        "tracked_gain": gain_total}, limit


def local_search(instance: Instance, *, time_limit: float | None = None, start: Any = "greedy",
                 strategy: Strategy = "first", max_passes: int = DEFAULT_MAX_PASSES) -> Result:
    """Swap local search on f from ``start``: ``objective >= f(start)``.

    Parameters
    ----------
    start : "greedy" (default), "lp-round", a list of trajectory indices, or a Result
        Where the search begins. From greedy, ``objective >= OPT / 2`` and the bound is the
        smaller of greedy's and B(final coverage).
    strategy : "first" (default) or "best"
        First improving robot (moved to its best trajectory) or steepest ascent; see the
        module docstring.
    max_passes : int
        Cap on scans of the neighbourhood (default 1000); hitting it sets ``limit="passes"``.

    Guarantee: ``f(start) <= objective <= OPT <= bound``; at a local optimum
    (``stats["local_optimum"]``) also ``objective >= (OPT - k tau) / 2``. Time per pass:
    O(nnz) plus, per move, O(sum of deg(i) over the targets of the two rows involved).
    """
    t0 = time.perf_counter()
    strategy = _check_strategy(strategy)
    max_passes = _check_passes(max_passes)
    assignment, start_result, label = _start(instance, start)
    f_start = evaluate(instance, assignment)
    deadline = None if time_limit is None else t0 + time_limit
    t1 = time.perf_counter()
    final, stats, limit = _oblivious(instance, assignment, strategy=strategy,
                                     max_passes=max_passes, deadline=deadline)
    stats.update(strategy=strategy, max_passes=max_passes, search_seconds=time.perf_counter() - t1)
    where = "a swap-local optimum" if stats["local_optimum"] else f"stopped by the {limit} limit"
    message = (f"local search ({strategy}-improvement) from {label}: {stats['moves']} moves in "
               f"{stats['passes']} passes, {where}; objective >= f(start)")
    return _finish(instance, "local-search", final, start_result, label, f_start, t0, message,
                   stats, limit)


# ---------------------------------------------------------------------------- non-oblivious
def _insertion_gains(instance: Instance, chosen_mask: np.ndarray, j: int, beta: np.ndarray,
                     dbeta: np.ndarray) -> np.ndarray:
    """Per candidate x of robot j: g(others + x) - g(others), others = chosen of robots != j."""
    offsets, indptr, indices, data = instance.offsets, instance.indptr, instance.indices, instance.data
    lo, hi = int(offsets[j]), int(offsets[j + 1])
    a, b = int(indptr[lo]), int(indptr[hi])
    qt = indices[a:b].astype(np.int64)
    qv = data[a:b]
    qrow = instance.entry_candidate[a:b] - lo
    targets = np.unique(qt)
    csc = instance.qualities_csc
    lengths = csc.indptr[targets + 1] - csc.indptr[targets]
    pos = concat_ranges(csc.indptr[targets], lengths)
    rows = csc.indices[pos]
    keep = chosen_mask[rows] & (instance.robot_of[rows] != j)
    ot = np.repeat(targets, lengths)[keep]
    ov = csc.data[pos][keep]
    # Others first at equal values (the inserted value's rank among equals does not matter).
    t = np.concatenate([ot, qt])
    v = np.concatenate([ov, qv])
    is_q = np.concatenate([np.zeros(ot.size, dtype=bool), np.ones(qt.size, dtype=bool)])
    qidx = np.concatenate([np.full(ot.size, -1), np.arange(qt.size)])
    order = np.lexsort((is_q, -v, t))
    t, v, is_q, qidx = t[order], v[order], is_q[order], qidx[order]
    start = np.ones(t.size, dtype=bool)
    start[1:] = t[1:] != t[:-1]
    seg = np.cumsum(start) - 1
    other = (~is_q).astype(np.int64)
    cum_other = np.cumsum(other)
    seg_first = np.flatnonzero(start)
    before_seg = np.where(seg_first > 0, cum_other[seg_first - 1], 0)
    rank_other = cum_other - before_seg[seg]  # others at or before this position, in target
    # Contribution of each other entry at its rank t (1-based): (beta_{t+1} - beta_t) u_t.
    r0 = np.clip(rank_other - 1, 0, dbeta.size - 1)
    contrib = np.where(is_q, 0.0, dbeta[r0] * v)
    cum_c = np.cumsum(contrib)
    seg_total = np.add.reduceat(contrib, seg_first)
    before_c = np.where(seg_first > 0, cum_c[seg_first - 1], 0.0)
    prefix = cum_c - before_c[seg]  # sum of contributions of others ranked above a query
    suffix = seg_total[seg] - prefix
    r_q = rank_other + 1  # the query's rank after insertion (1-based)
    b_q = np.where(r_q - 1 < beta.size, beta[np.minimum(r_q - 1, beta.size - 1)], 0.0)
    gain = b_q * v + suffix
    out = np.zeros(qt.size)
    out[qidx[is_q]] = gain[is_q]
    return np.bincount(qrow, weights=out, minlength=hi - lo)


def _non_oblivious(instance: Instance, assignment: np.ndarray, *, strategy: str, max_passes: int,
                   deadline: float | None) -> tuple[np.ndarray, dict[str, Any], str | None]:
    k = instance.n_robots
    offsets = instance.offsets
    beta = fw_weights(k + 1)
    dbeta = np.append(beta[1:] - beta[:-1], -beta[-1])  # beta_{t+1} - beta_t, beta_{k+2} = 0
    tau = improvement_threshold(instance)
    assignment = assignment.copy()
    mask = np.zeros(instance.n_candidates, dtype=bool)
    mask[offsets[:-1] + assignment] = True
    moves = 0
    potential_gain = 0.0

    def apply(j: int, x: int) -> None:
        nonlocal moves
        mask[int(offsets[j]) + int(assignment[j])] = False
        mask[int(offsets[j]) + x] = True
        assignment[j] = x
        moves += 1

    def one_pass() -> tuple[bool, bool]:
        nonlocal potential_gain
        improved = out_of_time = False
        best: tuple[float, int, int] | None = None
        for j in range(k):
            if int(offsets[j + 1] - offsets[j]) < 2:
                continue
            gains = _insertion_gains(instance, mask, j, beta, dbeta)
            delta = gains - gains[assignment[j]]
            x = _pick(delta, tau)
            if delta[x] > tau:
                if strategy == "first":
                    potential_gain += float(delta[x])
                    apply(j, x)
                    improved = True
                elif best is None or delta[x] > best[0] + tau:
                    best = (float(delta[x]), j, x)
            if _out_of_time(deadline):
                out_of_time = True
                break
        if best is not None:
            potential_gain += best[0]
            apply(best[1], best[2])
            improved = True
        return improved, out_of_time

    passes, limit, local_optimum = _run_passes(one_pass, max_passes, deadline)
    return assignment, {"passes": passes, "moves": moves, "local_optimum": local_optimum,
                        "potential_gain": potential_gain}, limit


def non_oblivious_local_search(instance: Instance, *, time_limit: float | None = None,
                               start: Any = "greedy", strategy: Strategy = "first",
                               max_passes: int = DEFAULT_MAX_PASSES,
                               polish: bool = False) -> Result:
    """Filmus-Ward non-oblivious swap local search (potential g of the module docstring).

    Parameters as :func:`local_search`; ``polish=True`` then runs the oblivious search on
    f from the result (which keeps the guarantee and can only raise f).

    Guarantee: at a swap-local optimum of g (``stats["local_optimum"]``),
    ``objective >= (1 - 1/e) OPT`` up to O(k tau) (Filmus and Ward 2012); from the greedy
    start the bound is at most greedy's. f may *decrease* along the search (g, not f, is
    what improves), so unlike :func:`local_search` this does not promise
    ``objective >= f(start)``. Time per pass: O(sum_j sum_{i seen by j} deg(i) log).
    """
    t0 = time.perf_counter()
    strategy = _check_strategy(strategy)
    max_passes = _check_passes(max_passes)
    check_bool("polish", polish)
    assignment, start_result, label = _start(instance, start)
    f_start = evaluate(instance, assignment)
    deadline = None if time_limit is None else t0 + time_limit
    t1 = time.perf_counter()
    final, stats, limit = _non_oblivious(instance, assignment, strategy=strategy,
                                         max_passes=max_passes, deadline=deadline)
    stats.update(strategy=strategy, max_passes=max_passes,
                 search_seconds=time.perf_counter() - t1,
                 potential_start=potential(instance, assignment),
                 potential_final=potential(instance, final),
                 objective_before_polish=evaluate(instance, final))
    if polish:
        t2 = time.perf_counter()
        final, pstats, plimit = _oblivious(instance, final, strategy="first",
                                           max_passes=max_passes, deadline=deadline)
        stats["polish"] = {"passes": pstats["passes"], "moves": pstats["moves"],
                           "seconds": time.perf_counter() - t2}
        limit = limit or plimit
    where = "a local optimum of g" if stats["local_optimum"] else f"stopped by the {limit} limit"
    message = (f"non-oblivious local search (Filmus-Ward potential, {strategy}-improvement) "
               f"from {label}: {stats['moves']} moves in {stats['passes']} passes, {where}"
               + ("; polished on f" if polish else ""))
    return _finish(instance, "non-oblivious-local-search", final, start_result, label, f_start,
                   t0, message, stats, limit)


_OPTIONS = {
    "start": "'greedy', 'lp-round', an assignment (one trajectory index per robot) or a Result",
    "strategy": "first: each robot in turn moves to its best trajectory; best: the single "
                "best swap per pass",
    "max_passes": "cap on scans of the neighbourhood (hitting it sets limit 'passes')",
}
_CHECKS = {"max_passes": _check_passes}


def _prepare_start(instance: Instance, options: dict[str, Any]) -> None:
    """Load what the start method needs (greedy's kernel, or HiGHS for lp-round)."""

    start = options.get("start", "greedy")
    if isinstance(start, str) and start == "greedy":
        _prepare.greedy_kernel(instance, {})
    elif isinstance(start, str) and start == "lp-round":
        _prepare.highs(instance, {})

METHODS = (
    Method("local-search", local_search, "heuristic", Guarantee(
        "objective >= f(start) (greedy's by default, so >= OPT / 2); at a swap-local "
        "optimum objective >= (OPT - k tau) / 2 from any start, tau = 1e-10 W the smallest "
        "improvement a swap must bring",
        "Fisher, Nemhauser and Wolsey 1978, doi:10.1007/BFb0121195", "1/2", half),
        "improving single-robot swaps on f from greedy (or any start) until none is left",
        option_help=_OPTIONS, option_checks=_CHECKS, version="2", prepare=_prepare_start),
    Method("non-oblivious-local-search", non_oblivious_local_search, "heuristic", Guarantee(
        "objective >= (1 - 1/e) OPT - k tau when the search ends at a swap-local optimum of "
        "the potential (limit None; the pass cap or a time limit voids it), tau = 1e-10 W "
        "the smallest improvement a swap must bring",
        "Filmus and Ward, STACS 2012, doi:10.4230/LIPIcs.STACS.2012.601", "1 - 1/e",
        one_minus_inv_e),
        "Filmus and Ward's swap search on an auxiliary potential, from greedy (or any start)",
        option_help={**_OPTIONS, "polish": "finish with the oblivious search on f (which "
                                           "can only raise f)"},
        option_checks=_CHECKS, version="2", prepare=_prepare_start),
)
