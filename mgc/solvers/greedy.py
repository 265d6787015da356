"""Greedy for weighted MGC: Algorithm 1 of Tokekar, Isler and Franchi (IROS 2014).

Algorithm 1 keeps a covered set C and the set I of robots already assigned; k times it picks,
over every robot i not in I and every trajectory x of robot i, the R_i(x) for which
Q(R_i(x) ∪ C) is greatest, sets sigma(i) = x, C = C ∪ R_i(x), I = I ∪ {i}. Since Q(C) is
fixed within a round, "Q(R_i(x) ∪ C) greatest" is "marginal gain gain(R_i(x) | C) greatest".

Guarantee (Theorem 2 of the paper; Fisher, Nemhauser and Wolsey 1978, doi:10.1007/BFb0121195,
for monotone submodular maximisation over a matroid; Chekuri and Kumar 2004,
doi:10.1007/978-3-540-27821-4_7, for unweighted MGC): the assignment G it returns satisfies

    f(G) >= OPT / 2,

exactly, because every step takes an exact maximum (below); it is tight (see
``mgc.generators.adversarial``). The bound reported with the result is

    min( 2 f(G),  min over greedy prefixes S of  f(S) + sum_j max_x gain(R_j(x) | S) ),

the second being valid for *any* S by submodularity (OPT <= f(S ∪ O) <= f(S) + sum over
robots of the best single gain; Nemhauser, Wolsey and Fisher 1978, doi:10.1007/BF01588971).
It is the dual bound B(w) of :mod:`mgc.objective` at w = coverage of S, so the certificate
w is carried in the result. Both are computed from float gains with their error bounds
added and the sums rounded up, so the bound is proven, not "up to rounding".

The tie rule (exact)
--------------------
Each round takes the candidate of largest *exact* gain on the float64 data,
gain(c) = sum_i (q_ci - cov_i)^+ evaluated in exact arithmetic, and among exact ties the
lowest robot index, then the lowest trajectory index (= the lowest candidate index). No
tolerance: a candidate whose gain is below the best by any amount, however small, is never
taken, and equal sums formed in different orders are equal. This is how it is computed
fast:

1. every candidate's float gain g~_c is maintained incrementally, with a rigorous bound
   e_c on its error: ``|g~_c - gain(c)| <= e_c = 1.01 u (len_c + 4 updates_c) S_c``
   (u = 2^-53, S_c the candidate's row sum; the initial sum of len_c terms errs by at most
   (len_c - 1) u S_c, each update of the incremental kernel by at most 4 u S_c: three
   roundings in the change and one in the subtraction, each at most u S_c);
2. the *contenders* are the candidates of open robots whose upper value g~_c + e_c reaches
   the largest lower value max(g~ - e) -- every candidate of largest exact gain is one;
3. among contenders whose intervals overlap, the exact comparison decides: each difference
   q - cov is split into its rounded value and its error by TwoSum (exact), and the sign of
   the sum of a's terms minus b's terms is found exactly (Shewchuk's expansion sum,
   :func:`mgc.objective.compare_gains` in Python, ``_exact_sign`` in the kernel).

So the choice is a function of the float64 data alone, and ``greedy`` (every engine),
``lazy-greedy`` and the literal transcription of the paper in exact rational arithmetic
(``tests/solvers/literal_algorithm1.py``) return the same assignment on every instance, by
construction. Exact comparisons run only where floats cannot separate the gains (near-ties
within ~1e-14 relative); ``stats["exact_comparisons"]`` counts them. Scaling every quality
by a power of two (or integer data by a factor with a short mantissa) scales every float
computed exactly, so the assignment does not change.

Implementations (all return the same assignment):

``greedy``
    maintains every candidate's marginal gain and updates only the candidates that share a
    target with the one just chosen (a column walk in CSC), plus each robot's best gain. Time
    O(nnz + sum over chosen c of sum over t in R(c) of deg(t) + k^2): near one pass over the
    data on geometric instances. Computes the bound over *all* prefixes. Engines: the kernel
    compiled by numba (``"numba"``), the same kernel interpreted (``"python"``, slow, for
    checking it), or k vectorised rounds of fresh gains (``"numpy"``, O(k nnz), no
    compilation); ``"auto"`` (default) uses numpy where that takes at most ~2 ms
    (:data:`AUTO_NUMPY_SECONDS`; a choice by the instance alone), numba otherwise. The
    numba kernel is compiled once and cached on disk (numba's cache: ``__pycache__`` beside
    this file when it is writable, else numba's user-wide cache directory, else no cache);
    :func:`prepare` loads it before the clock of :func:`mgc.solve` starts, so ``seconds``
    never includes compilation.
``lazy-greedy``
    Minoux's lazy evaluation (1978, doi:10.1007/BFb0006528): a max-heap of stale upper
    bounds on the gains (by submodularity), popped while they can reach the best fresh gain.
    The bound uses the empty and the full prefix only.
"""

from __future__ import annotations

import heapq
import time
from typing import Any, Literal, get_args

import numpy as np

from mgc.instance import Instance
from mgc.objective import (UNIT_ROUNDOFF, compare_gains, coverage, coverage_of_candidates,
                           dual_bound, gain_errors, marginal_gains, value_of_coverage)
from mgc.result import Result, Status
from mgc.solvers.registry import Guarantee, Method, half
from mgc.validation import check_choice

__all__ = ["ENGINES", "AUTO_NUMPY_SECONDS", "greedy", "lazy_greedy", "greedy_certificate",
           "resolve_engine", "prepare"]

#: Implementations of the greedy kernel (see the module docstring).
Engine = Literal["auto", "numba", "numpy", "python"]
ENGINES: tuple[str, ...] = get_args(Engine)

#: ``"auto"`` runs the numpy rounds when their estimated time, ``k * (nnz * AUTO_SECONDS_PER_ENTRY
#: + AUTO_SECONDS_PER_ROUND)``, is at most :data:`AUTO_NUMPY_SECONDS`, and the numba kernel
#: otherwise. The choice depends on the instance only (not on what the process has loaded),
#: so a given instance always gets the same engine and the same bound; below the threshold
#: the compiled kernel could save at most ~2 ms, while loading it costs ~1 s in a fresh
#: process (benchmarks/bench_coldstart.py measures both).
AUTO_NUMPY_SECONDS = 2e-3
AUTO_SECONDS_PER_ENTRY = 1e-8
AUTO_SECONDS_PER_ROUND = 6e-5

#: Error bound factor of the incremental gains, per unit of (operations x row sum).
_ERR = 1.01 * UNIT_ROUNDOFF


def greedy_certificate(
    instance: Instance, candidates: list[int], f_upper: float, prefix_bounds: list[float],
    full_coverage: np.ndarray | None = None,
) -> tuple[float, np.ndarray | None, int]:
    """Choose the tightest of the greedy bounds; return ``(bound, w, prefix_length)``.

    ``prefix_bounds[p]`` is an upper bound (rounded up) on f(S_p) + sum_j max_x
    gain(R_j(x) | S_p) for the first p picks (p = 0..k, some of them ``nan`` when not
    computed); ``f_upper`` an upper bound on f(G). Returns the 2 f(G) bound (with
    ``w = None`` and ``prefix_length = -1``) when it is smaller. ``full_coverage``: the
    coverage of all the picks, when the caller has it (the certificate of the full prefix).
    """
    pb = np.asarray(prefix_bounds, dtype=np.float64)
    p_best = int(np.nanargmin(pb))
    bound = float(pb[p_best])
    two_f = 2.0 * f_upper  # exact (a power of two), f_upper already rounded up
    if two_f < bound:
        return two_f, None, -1  # the 2 f(G) bound: no dual certificate of the B(w) form
    if full_coverage is not None and p_best == len(candidates):
        return bound, full_coverage, p_best
    return bound, coverage_of_candidates(instance, candidates[:p_best]), p_best


def _sum_up(values: Any, n_terms: int, exact: bool = False) -> float:
    """An upper bound on the exact sum of nonnegative floats ``values`` (a float64 sum of
    ``n_terms`` nonnegative numbers errs by at most (n_terms - 1) u of it; ``exact``: the
    sum is exact, :attr:`mgc.Instance.exact_grid`)."""
    total = float(np.sum(values))
    if exact or total <= 0:
        return total
    return float(np.nextafter(total * (1.0 + _ERR * (n_terms + 1)), np.inf))


def _result(
    instance: Instance, method: str, assignment: np.ndarray, order: list[int],
    candidates: list[int], gains: list[float], f_upper: float, prefix_bounds: list[float],
    t0: float, extra: dict[str, Any], cov: np.ndarray | None = None,
) -> Result:
    """The Result of a greedy run; ``cov``: the coverage of ``assignment`` when the caller
    has it (the same floats :func:`mgc.objective.coverage` computes: a maximum is exact)."""
    if cov is None:
        cov = coverage(instance, assignment)
    objective = value_of_coverage(cov)  # = evaluate(instance, assignment), its coverage kept
    bound, w, p_best = greedy_certificate(instance, candidates, f_upper, prefix_bounds, cov)
    if w is not None and bound <= objective * (1.0 + 1e-12):
        # Greedy may be exactly optimal: B(w) evaluated exactly (rounded up only when the
        # exact value is not a float) lets the bound meet the objective.
        bound = min(bound, dual_bound(instance, w))
    # bound >= OPT >= f(G) exactly; only the rounding of the float objective (a sum of n
    # terms) can put it a few ulps above the bound.
    bound = max(bound, objective)
    kind = "2 f(G)" if p_best < 0 else f"prefix of length {p_best}"
    stats = {"order": order, "gains": gains, "bound_from": kind,
             "prefix_bounds": [None if b != b else b for b in np.asarray(prefix_bounds,
                                                                       dtype=np.float64).tolist()],
             **extra}
    return Result(
        method=method, status=Status.APPROXIMATE, objective=objective,
        assignment=tuple(np.asarray(assignment).tolist()), bound=bound,
        seconds=time.perf_counter() - t0,
        message=f"Algorithm 1 (greedy): objective >= OPT/2; bound from {kind}",
        stats=stats, certificate=w,
    )


# ---------------------------------------------------------------------------- the kernel
def _gain_terms_into(indptr, indices, data, cov, c, sign, terms, m):  # pragma: no cover - compiled
    """Append to ``terms`` (from position m) ``sign`` times the exact terms of gain(c | cov):
    each positive q - cov as its rounded value and its error (TwoSum). Returns the new m."""
    for e in range(indptr[c], indptr[c + 1]):
        q = data[e]
        v = -cov[indices[e]]
        if q + v > 0.0:
            s = q + v                           # TwoSum(q, v): s + err == q - cov exactly
            bb = s - q
            err = (q - (s - bb)) + (v - bb)
            terms[m] = sign * s
            terms[m + 1] = sign * err
            m += 2
    return m


def _exact_sign_py(indptr, indices, data, cov, a, b):  # pragma: no cover - compiled
    """The exact sign of gain(a | cov) - gain(b | cov) (Shewchuk's expansion sum)."""
    n = 2 * (indptr[a + 1] - indptr[a] + indptr[b + 1] - indptr[b])
    terms = np.empty(n)
    m = _gain_terms(indptr, indices, data, cov, a, 1.0, terms, 0)
    m = _gain_terms(indptr, indices, data, cov, b, -1.0, terms, m)
    partials = np.empty(max(m, 1))
    n_part = 0
    for i in range(m):
        x = terms[i]
        kept = 0
        for j in range(n_part):
            y = partials[j]
            if abs(x) < abs(y):
                x, y = y, x
            hi = x + y                          # Fast2Sum, |x| >= |y|: exact
            lo = y - (hi - x)
            if lo != 0.0:
                partials[kept] = lo
                kept += 1
            x = hi
        partials[kept] = x
        n_part = kept + 1
    # The partials are non-overlapping and increase in magnitude: the sum has the sign of
    # the last nonzero one.
    for j in range(n_part - 1, -1, -1):
        if partials[j] > 0.0:
            return 1
        if partials[j] < 0.0:
            return -1
    return 0


def _robot_range_py(j, offsets, state, err, hi, lo):  # pragma: no cover - compiled
    """Robot j's largest upper value max(g~ + e) into hi[j], largest lower value into lo[j]
    (``state``: the kernel's candidate rows, :data:`_GAIN`, :data:`_OPS`, :data:`_ROWSUM`)."""
    h, low = -1.0, -1.0
    for c in range(offsets[j], offsets[j + 1]):
        ec = err * state[c, _OPS] * state[c, _ROWSUM]
        g = state[c, _GAIN]
        if g + ec > h:
            h = g + ec
        if g - ec > low:
            low = g - ec
    hi[j] = h
    lo[j] = low


def _block_range_py(b, width, k, is_open, hi, lo, bhi, blo):  # pragma: no cover - compiled
    """Block b of robots ``[b * width, (b + 1) * width)``: the largest hi and lo of its open
    robots into bhi[b], blo[b] (-inf when none is open)."""
    h, low = -np.inf, -np.inf
    for j in range(b * width, min(k, (b + 1) * width)):
        if is_open[j]:
            if hi[j] > h:
                h = hi[j]
            if lo[j] > low:
                low = lo[j]
    bhi[b] = h
    blo[b] = low


# The kernel calls these through module globals: plain Python functions until
# _compiled_kernel() rebinds them to their numba versions (numba resolves globals when it
# compiles, and a function passed as an argument would defeat its on-disk cache).
_gain_terms = _gain_terms_into
_exact_sign = _exact_sign_py
_robot_range = _robot_range_py
_block_range = _block_range_py

#: Robots per block of the kernel's two-level maximum (the round's threshold and its
#: contenders are found from the blocks' maxima, not by a scan of every robot).
_BLOCK = 32

#: Rounds whose prefix bounds the kernel sums in one pass (four independent chains of
#: additions instead of one; the kernel's sum loop names four).
_BATCH = 4

#: Columns of the kernel's per-candidate state, one row of 32 bytes per candidate (the
#: update of a candidate touches one cache line, not one per array): the float gain g~,
#: the operation count of its error bound, its row sum S_c, and its robot (a float, exact
#: below 2^53).
_GAIN, _OPS, _ROWSUM, _ROBOT = 0, 1, 2, 3


def _greedy_kernel(indptr, indices, data, c_indptr, c_rows, c_data, offsets, robot_of,
                   exact_data, assignment, order, chosen, step_gains, prefix_bounds,
                   counters, cov, sink):  # pragma: no cover - compiled
    """Algorithm 1 with incremental gains and the exact tie rule (module docstring).

    Fills ``assignment``, ``order``, ``chosen``, ``step_gains`` (length k; float gains),
    ``prefix_bounds`` (length k + 1; upper bounds, rounded up), ``counters`` (gain
    updates, exact comparisons) and ``cov`` (length n, zeros on entry: the coverage of the
    picks on return); returns an upper bound on f(G). ``exact_data``: every float sum of
    the data is exact (:attr:`mgc.Instance.exact_grid`), so there are no errors to bound
    and equal floats are exact ties.

    The update after a pick is the one place that reads memory at random (the columns of
    the picked row's targets, then the rows of the candidates in them); it runs in phases
    so that the reads of one phase are independent of each other and the processor keeps
    many of them in flight: (1) the picked row's targets whose coverage rises, their
    columns' extents and old coverage; (2) a read of every cache line of those columns and
    of the candidate rows they name, their maximum written to ``sink`` so that the
    compiler keeps the reads; (3) the gain updates, now from cache, in the same order and with the same float
    operations as a single pass (so every gain, bound and choice is bit-for-bit the one a
    single pass computes).
    """
    k = offsets.shape[0] - 1
    n_cand = indptr.shape[0] - 1
    err = 0.0 if exact_data else 1.01 * 2.0 ** -53
    state = np.zeros((n_cand, 4))
    longest = 0
    for c in range(n_cand):
        s = 0.0
        for e in range(indptr[c], indptr[c + 1]):
            s += data[e]
        state[c, _GAIN] = s
        state[c, _ROWSUM] = s
        state[c, _OPS] = indptr[c + 1] - indptr[c]
        state[c, _ROBOT] = robot_of[c]
        longest = max(longest, indptr[c + 1] - indptr[c])
    hi = np.zeros(k)
    lo = np.zeros(k)
    for j in range(k):
        _robot_range(j, offsets, state, err, hi, lo)
    hip = np.maximum(hi, 0.0)
    # phase (1) of an update: the picked row's targets whose coverage rises
    rise_q = np.zeros(longest)
    rise_old = np.zeros(longest)
    col_lo = np.zeros(longest, dtype=np.int64)
    col_hi = np.zeros(longest, dtype=np.int64)
    touched = 0.0
    is_open = np.ones(k, dtype=np.bool_)
    dirty = np.zeros(k, dtype=np.bool_)
    dirty_list = np.zeros(k, dtype=np.int64)
    width = _BLOCK
    n_blocks = (k + width - 1) // width
    bhi = np.zeros(n_blocks)
    blo = np.zeros(n_blocks)
    block_dirty = np.zeros(n_blocks, dtype=np.bool_)
    for b in range(n_blocks):
        _block_range(b, width, k, is_open, hi, lo, bhi, blo)
    # The prefix bound of round p is f_up + hip[0] + ... + hip[k-1], summed left to right:
    # a chain of k dependent additions. Rounds are summed _BATCH at a time, each its own
    # chain in one loop (the same additions in the same order: the same floats), from
    # snapshots of hip kept up to date by the robots whose hip changed (``changed``).
    snap = np.empty((k, _BATCH))
    for j in range(k):
        for i in range(_BATCH):
            snap[j, i] = hip[j]
    snap_f = np.zeros(_BATCH)
    changed = np.zeros((_BATCH, k), dtype=np.int64)
    n_changed = np.zeros(_BATCH, dtype=np.int64)
    f_up = 0.0
    updates = 0
    exact = 0
    for p in range(k + 1):
        slot = p % _BATCH
        for q in range(_BATCH):  # the changes of rounds p - _BATCH .. p - 1
            for d in range(n_changed[q]):
                j = changed[q, d]
                snap[j, slot] = hip[j]
        snap_f[slot] = f_up
        if slot == _BATCH - 1 or p == k:
            t0, t1, t2, t3 = snap_f[0], snap_f[1], snap_f[2], snap_f[3]
            for j in range(k):  # hip[j] = max(hi[j], 0): adding 0.0 leaves a sum unchanged
                t0 += snap[j, 0]
                t1 += snap[j, 1]
                t2 += snap[j, 2]
                t3 += snap[j, 3]
            for i in range(slot + 1):
                total = t0 if i == 0 else t1 if i == 1 else t2 if i == 2 else t3
                if total > 0.0 and not exact_data:
                    total = np.nextafter(total * (1.0 + err * (2 * k + 2)), np.inf)
                prefix_bounds[p - slot + i] = total
        if p == k:
            break
        # the largest lower value over open robots, then the contenders in robot order
        threshold = -np.inf
        for b in range(n_blocks):
            if blo[b] > threshold:
                threshold = blo[b]
        best = -1
        best_e = 0.0
        for b in range(n_blocks):
            if bhi[b] < threshold:
                continue  # no open robot of the block reaches the threshold
            for j in range(b * width, min(k, (b + 1) * width)):
                if not is_open[j] or hi[j] < threshold:
                    continue
                for c in range(offsets[j], offsets[j + 1]):
                    ec = err * state[c, _OPS] * state[c, _ROWSUM]
                    gc = state[c, _GAIN]
                    if gc + ec < threshold:
                        continue
                    if best < 0:
                        best, best_e = c, ec
                    elif gc - ec > state[best, _GAIN] + best_e:
                        best, best_e = c, ec
                    elif gc + ec >= state[best, _GAIN] - best_e and not exact_data:
                        exact += 1
                        if _exact_sign(indptr, indices, data, cov, c, best) > 0:
                            best, best_e = c, ec
        j_star = robot_of[best]
        g = state[best, _GAIN]
        assignment[j_star] = best - offsets[j_star]
        order[p] = j_star
        chosen[p] = best
        step_gains[p] = g
        f_up += g + best_e
        is_open[j_star] = False
        # (1) targets whose coverage rises (no branch on the coverage just read: the
        # entry is written and kept only if it rises)
        n_rise = 0
        for e in range(indptr[best], indptr[best + 1]):
            t = indices[e]
            q = data[e]
            old = cov[t]
            rise_q[n_rise] = q
            rise_old[n_rise] = old
            col_lo[n_rise] = c_indptr[t]
            col_hi[n_rise] = c_indptr[t + 1]
            cov[t] = max(old, q)
            n_rise += q > old
        # (2) bring their columns and the candidate rows they name into cache (every fourth
        # entry: a cache line holds eight; a robot's candidates share lines of ``state``).
        # A maximum, not a sum: it cannot overflow (each term is at most the data's total)
        for i in range(n_rise):
            for e2 in range(col_lo[i], col_hi[i], 4):
                touched = max(touched, c_data[e2] + state[c_rows[e2], _GAIN])
        # (3) the gain updates, target by target in row order
        n_dirty = 0
        for i in range(n_rise):
            q = rise_q[i]
            old = rise_old[i]
            for e2 in range(col_lo[i], col_hi[i]):
                qv = c_data[e2]
                if qv > old:
                    r = c_rows[e2]
                    delta = (qv - old) - max(qv - q, 0.0)
                    state[r, _GAIN] = max(state[r, _GAIN] - delta, 0.0)
                    state[r, _OPS] += 4.0
                    jr = int(state[r, _ROBOT])
                    if not dirty[jr]:
                        dirty[jr] = True
                        dirty_list[n_dirty] = jr
                        n_dirty += 1
                    updates += 1
        block_dirty[j_star // width] = True
        for d in range(n_dirty):
            j = dirty_list[d]
            dirty[j] = False
            _robot_range(j, offsets, state, err, hi, lo)
            hip[j] = max(hi[j], 0.0)
            block_dirty[j // width] = True
            changed[slot, d] = j
        n_changed[slot] = n_dirty
        for d in range(n_dirty + 1):
            b = (j_star if d == n_dirty else dirty_list[d]) // width
            if block_dirty[b]:
                block_dirty[b] = False
                _block_range(b, width, k, is_open, hi, lo, bhi, blo)
    counters[0] = updates
    counters[1] = exact
    sink[0] = touched
    if f_up > 0.0 and not exact_data:
        f_up = np.nextafter(f_up * (1.0 + err * (k + 1)), np.inf)
    return f_up


_COMPILED: Any = None
_COMPILED_NOTE = ""


def _compiled_kernel() -> Any:
    """The numba-compiled kernel, compiled once and cached on disk when a cache directory is
    writable (the Python function without numba)."""
    global _COMPILED, _COMPILED_NOTE, _gain_terms, _exact_sign, _robot_range, _block_range
    if _COMPILED is None:
        try:
            import numba
        except ImportError:  # pragma: no cover - numba is a dependency
            _COMPILED = _greedy_kernel
            _COMPILED_NOTE = "numba is not installed: the kernel runs interpreted"
            return _COMPILED
        helpers = (_gain_terms_into, _exact_sign_py, _robot_range_py, _block_range_py)
        try:
            jit = numba.njit(cache=True, nogil=True)
            parts = tuple(jit(f) for f in helpers)
        except RuntimeError as exc:  # no writable cache directory: compile in memory
            jit = numba.njit(cache=False, nogil=True)
            parts = tuple(jit(f) for f in helpers)
            _COMPILED_NOTE = f"numba cannot cache the kernel ({exc}); compiled in memory"
        _gain_terms, _exact_sign, _robot_range, _block_range = parts
        _COMPILED = jit(_greedy_kernel)
    return _COMPILED


def _kernel_loaded() -> bool:
    return _COMPILED is not None


def resolve_engine(instance: Instance, engine: str) -> str:
    """The engine ``engine`` runs on ``instance`` (``"auto"`` resolved; module docstring)."""
    engine = check_choice("engine", engine, ENGINES)
    if engine != "auto":
        return engine
    estimate = instance.n_robots * (instance.nnz * AUTO_SECONDS_PER_ENTRY
                                    + AUTO_SECONDS_PER_ROUND)
    return "numpy" if estimate <= AUTO_NUMPY_SECONDS else "numba"


def _warm_up() -> None:
    """Compile (or load from the cache) the numba kernel for the argument types it gets."""
    tiny = Instance.from_covers([[{0: 1.0}, {0: 1.0}], [{0: 1.0}]], n_targets=1)
    _run_kernel(tiny, _compiled_kernel())


def prepare(instance: Instance, options: dict[str, Any]) -> None:
    """Work done before :func:`mgc.solve` starts its clock: load the numba kernel when the
    engine that will run is numba (imports and compilation are not the solve's time).
    Methods that run greedy inside (ilp, best, local search) call it too."""
    if resolve_engine(instance, options.get("engine", "auto")) == "numba" \
            and not _kernel_loaded():
        _warm_up()


def _run_kernel(instance: Instance, kernel) -> tuple[Any, ...]:
    k = instance.n_robots
    csc = instance.qualities_csc
    assignment = np.zeros(k, dtype=np.int64)
    order = np.zeros(k, dtype=np.int64)
    chosen = np.zeros(k, dtype=np.int64)
    step_gains = np.zeros(k)
    prefix_bounds = np.zeros(k + 1)
    counters = np.zeros(2, dtype=np.int64)
    cov = np.zeros(instance.n_targets)
    f_upper = kernel(
        instance.indptr, instance.indices, instance.data,
        np.asarray(csc.indptr, dtype=np.int64), np.asarray(csc.indices, dtype=np.int64),
        csc.data, instance.offsets, np.asarray(instance.robot_of, dtype=np.int64),
        instance.exact_grid > 0, assignment, order, chosen, step_gains, prefix_bounds, counters,
        cov, np.zeros(1),
    )
    return assignment, order, chosen, step_gains, prefix_bounds, counters, float(f_upper), cov


# ---------------------------------------------------------------------------- numpy rounds
def _fresh(instance: Instance, cov: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Float gains at ``cov`` (a coverage by the data's own values) and their error bounds
    (:func:`mgc.objective.gain_errors`; 0 on :attr:`mgc.Instance.exact_grid` data)."""
    g = marginal_gains(instance, cov)
    return g, gain_errors(instance, g, exact=instance.exact_grid > 0)


def _champion(instance: Instance, cov: np.ndarray, contenders: np.ndarray, g: Any,
              e: Any) -> tuple[int, int]:
    """The contender of largest exact gain (lowest index on ties) and the exact comparisons
    it took; ``contenders`` in increasing order."""
    best = int(contenders[0])
    exact = 0
    on_grid = instance.exact_grid > 0
    for c in contenders[1:]:
        c = int(c)
        if g[c] - e[c] > g[best] + e[best]:
            best = c
        elif g[c] == 0.0 and g[best] == 0.0:
            continue  # both exactly 0 (a float sum of (q - cov)^+ is 0 iff every term is): a tie
        elif g[c] + e[c] >= g[best] - e[best] and not on_grid:
            exact += 1
            if compare_gains(instance, cov, c, best) > 0:
                best = c
    return best, exact


def _greedy_numpy(instance: Instance) -> tuple[Any, ...]:
    """Algorithm 1 in k vectorised rounds of fresh gains, with the same exact tie rule."""
    k, offsets, robot_of = instance.n_robots, instance.offsets, instance.robot_of
    cov = np.zeros(instance.n_targets)
    is_open = np.ones(k, dtype=bool)
    assignment = np.zeros(k, dtype=np.int64)
    order = np.zeros(k, dtype=np.int64)
    chosen = np.zeros(k, dtype=np.int64)
    step_gains = np.zeros(k)
    prefix_bounds = np.zeros(k + 1)
    f_terms = np.zeros(k)
    exact = 0
    on_grid = instance.exact_grid > 0
    for p in range(k + 1):
        g, e = _fresh(instance, cov)
        upper = np.maximum.reduceat(g + e, offsets[:-1])
        prefix_bounds[p] = _sum_up(np.r_[f_terms[:p], upper], p + k, on_grid)
        if p == k:
            break
        open_cand = is_open[robot_of]
        threshold = (g - e)[open_cand].max()
        contenders = np.flatnonzero(open_cand & (g + e >= threshold))
        best, n_exact = _champion(instance, cov, contenders, g, e)
        exact += n_exact
        j = int(robot_of[best])
        assignment[j] = best - int(offsets[j])
        order[p], chosen[p], step_gains[p] = j, best, g[best]
        f_terms[p] = g[best] + e[best]
        is_open[j] = False
        lo, hi = instance.indptr[best], instance.indptr[best + 1]
        idx = instance.indices[lo:hi]
        cov[idx] = np.maximum(cov[idx], instance.data[lo:hi])
    f_upper = _sum_up(f_terms, k, on_grid)
    return (assignment, order, chosen, step_gains, prefix_bounds, np.array([0, exact]), f_upper,
            cov)


def greedy(instance: Instance, *, engine: Engine = "auto") -> Result:
    """Algorithm 1 exactly (the exact tie rule of the module docstring); the bound over all
    greedy prefixes.

    Guarantee: ``objective >= OPT / 2`` (exactly: every step takes an exact maximum) and
    ``objective <= OPT <= bound``, the bound proven (float errors bounded and rounded up).
    ``engine``: ``"auto"`` (default), ``"numba"``, ``"numpy"`` or ``"python"`` (see the
    module docstring); every engine returns the same assignment, and bounds that differ at
    most in the last digits (each proven). It takes no time limit: it always finishes in
    near-linear time.
    """
    t0 = time.perf_counter()
    used = resolve_engine(instance, engine)
    if used == "numpy":
        out = _greedy_numpy(instance)
    else:
        out = _run_kernel(instance, _compiled_kernel() if used == "numba" else _greedy_kernel)
    assignment, order, chosen, step_gains, prefix_bounds, counters, f_upper, cov = out
    extra: dict[str, Any] = {"engine": used, "gain_updates": int(counters[0]),
                             "exact_comparisons": int(counters[1])}
    if used == "numba" and _COMPILED_NOTE:
        extra["engine_note"] = _COMPILED_NOTE
    return _result(instance, "greedy", assignment, order.tolist(), chosen.tolist(),
                   step_gains.tolist(), f_upper, prefix_bounds.tolist(), t0, extra, cov)


def lazy_greedy(instance: Instance) -> Result:
    """Algorithm 1 with Minoux's lazy evaluations: the same assignment as :func:`greedy`.

    The heap holds stale upper bounds ``g~ + e`` (the gain when last evaluated plus its
    error bound; gains only fall, by submodularity). A round pops every entry that can still
    reach the largest lower value ``g~ - e`` of the fresh gains, so every candidate of
    largest exact gain is evaluated, and decides among the fresh ones by the exact rule. The
    reported bound is the tightest of 2 f(G) and the prefix bound at the empty and the full
    assignment.
    """
    t0 = time.perf_counter()
    k = instance.n_robots
    offsets = instance.offsets
    robot_of = instance.robot_of
    indptr, indices, data = instance.indptr, instance.indices, instance.data
    cov = np.zeros(instance.n_targets)
    g0, e0 = _fresh(instance, cov)
    on_grid = instance.exact_grid > 0
    # the error bound of a fresh gain g of candidate c is per_unit[c] * g (marginal_gains'
    # sum, which the evaluation below repeats for one row)
    per_unit = gain_errors(instance, np.ones(instance.n_candidates), exact=on_grid)
    prefix_bounds = [_sum_up(np.maximum.reduceat(g0 + e0, offsets[:-1]), k, on_grid)] \
        + [np.nan] * (k - 1)
    heap = [(-float(g + e), c) for c, (g, e) in enumerate(zip(g0, e0))]
    heapq.heapify(heap)
    open_robot = np.ones(k, dtype=bool)
    assignment = np.zeros(k, dtype=np.int64)
    order: list[int] = []
    chosen: list[int] = []
    step_gains: list[float] = []
    f_terms: list[float] = []
    evaluations = 0
    exact = 0
    for p in range(k):
        fresh: dict[int, tuple[float, float]] = {}
        floor = -np.inf
        while heap and -heap[0][0] >= floor:
            _, c = heapq.heappop(heap)
            if not open_robot[robot_of[c]]:
                continue
            lo, hi = indptr[c], indptr[c + 1]
            if p:
                g = float(np.maximum(data[lo:hi] - cov[indices[lo:hi]], 0.0).sum())
                e = float(per_unit[c]) * g
            else:
                g, e = float(g0[c]), float(e0[c])
            evaluations += 1
            fresh[c] = (g, e)
            floor = max(floor, g - e)
        contenders = np.array(sorted(c for c, (g, e) in fresh.items() if g + e >= floor))
        gains = {c: v[0] for c, v in fresh.items()}
        errors = {c: v[1] for c, v in fresh.items()}
        c_star, n_exact = _champion(instance, cov, contenders, gains, errors)
        exact += n_exact
        for c, (g, e) in fresh.items():
            if c != c_star:
                heapq.heappush(heap, (-(g + e), c))
        j = int(robot_of[c_star])
        assignment[j] = c_star - int(offsets[j])
        open_robot[j] = False
        order.append(j)
        chosen.append(c_star)
        step_gains.append(gains[c_star])
        f_terms.append(gains[c_star] + errors[c_star])
        lo, hi = indptr[c_star], indptr[c_star + 1]
        idx = indices[lo:hi]
        cov[idx] = np.maximum(cov[idx], data[lo:hi])
    g, e = _fresh(instance, cov)
    f_upper = _sum_up(np.asarray(f_terms), k, on_grid)
    prefix_bounds.append(_sum_up(np.r_[f_terms, np.maximum.reduceat(g + e, offsets[:-1])], 2 * k,
                                 on_grid))
    return _result(instance, "lazy-greedy", assignment, order, chosen, step_gains, f_upper,
                   prefix_bounds, t0, {"evaluations": evaluations, "exact_comparisons": exact}, cov)


#: Algorithm 1's guarantee (Theorem 2 of the paper), shared by both implementations.
GUARANTEE = Guarantee(
    "objective >= OPT / 2 (exactly: each step takes the exact maximum gain, ties to the "
    "lowest robot then trajectory); bound >= OPT (proven, rounded up)",
    "Tokekar, Isler and Franchi 2014, Theorem 2; Fisher, Nemhauser and Wolsey 1978, "
    "doi:10.1007/BFb0121195", "1/2", half)

METHODS = (
    Method("greedy", greedy, "heuristic", GUARANTEE,
           "Algorithm 1 of the paper (exact maximum gain each step; ties: lowest robot, then "
           "lowest trajectory) with incremental gains; bound = min(2 f(G), best "
           "greedy-prefix bound) with its dual certificate",
           version="2",
           option_help={"engine": "auto (numpy where it takes <= 2 ms, else numba), numba "
                                  "(compiled kernel), numpy (vectorised rounds) or python "
                                  "(the kernel interpreted)"},
           prepare=prepare),
    Method("lazy-greedy", lazy_greedy, "heuristic", GUARANTEE,
           "the same assignment with Minoux's lazy evaluations; bound from the empty and the "
           "full prefix", version="2"),
)
