"""Homogeneous linear systems in the element weights and the small LPs that decide them.

A :class:`System` is a set of rows over ``n_vars`` variables (the element weights d first,
then any auxiliary variables such as LP duals): *weak* rows ``r . x >= 0`` and *strict*
rows ``r . x > 0``. Every condition of the exact adversary is of this form (the ratio is
scale-free), so a system with strict rows is decided by one LP, ``max t`` subject to
``weak >= 0``, ``strict >= t``, ``sum(d) = 1``, ``t <= 1``: it is feasible iff t* > 0
(:meth:`System.margin`). The closure of a feasible strict system is the weak one, so the
supremum of a linear objective over it is the LP with every row weak (:meth:`System.maximise`),
and whether the supremum is attained is one more LP (:meth:`System.attain`).

The LPs are solved by HiGHS through highspy (dense rows, a few dozen variables); HiGHS's
feasibility tolerance is 1e-7, so a margin below :data:`MARGIN_TOL` counts as zero.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from mgc.errors import SolverError
from mgc.solvers.highs import load_highspy

__all__ = ["System", "MARGIN_TOL", "LPCounter", "solve_lp"]

#: A strict system whose best margin (with sum(d) = 1) is below this is infeasible.
MARGIN_TOL = 1e-6


class LPCounter:
    """Counts the LPs solved (the exact adversary's unit of work) and the structures that
    could only be solved heuristically (too many LP vertices: not exact)."""

    def __init__(self) -> None:
        self.solves = 0
        self.inexact = 0


def solve_lp(cost: np.ndarray, rows: np.ndarray, row_lo: np.ndarray, row_hi: np.ndarray,
        col_lo: np.ndarray, col_hi: np.ndarray, counter: LPCounter) -> tuple[str, np.ndarray | None, float]:
    """max cost . x s.t. row_lo <= rows x <= row_hi, col_lo <= x <= col_hi (HiGHS)."""

    hs = load_highspy()
    counter.solves += 1
    h = _solver()
    inf = hs.kHighsInf
    rows = np.asarray(rows, dtype=np.float64).reshape(-1, cost.size)
    nz_r, nz_c = np.nonzero(rows.T)  # column-wise: (column, row) pairs sorted by column
    indptr = np.zeros(cost.size + 1, dtype=np.int32)
    np.cumsum(np.bincount(nz_r, minlength=cost.size), out=indptr[1:])
    fix = lambda a: np.clip(np.asarray(a, dtype=np.float64), -inf, inf)  # noqa: E731
    h.passModel(int(cost.size), int(rows.shape[0]), int(nz_r.size),
                int(hs.MatrixFormat.kColwise.value), int(hs.ObjSense.kMaximize.value), 0.0,
                cost.astype(np.float64), fix(col_lo), fix(col_hi), fix(row_lo), fix(row_hi),
                indptr, nz_c.astype(np.int32), rows.T[nz_r, nz_c].astype(np.float64),
                np.zeros(cost.size, dtype=np.int32))
    h.run()
    status = h.getModelStatus().name
    if status != "kOptimal":
        return status, None, float("nan")
    sol = np.asarray(h.getSolution().col_value, dtype=np.float64)
    return status, sol, float(h.getInfo().objective_function_value)


_SOLVER: list = []


def _solver():
    """One quiet HiGHS object per process, cleared before each model (saves its set-up)."""

    if not _SOLVER:
        h = load_highspy().Highs()
        h.setOptionValue("output_flag", False)
        _SOLVER.append(h)
    h = _SOLVER[0]
    h.clearModel()
    h.clearSolver()
    return h


class System:
    """Weak (>= 0) and strict (> 0) rows over ``n_vars`` variables; the first ``n_weights``
    are the element weights (>= 0); ``free`` lists auxiliary variables without a sign."""

    def __init__(self, n_weights: int, n_vars: int | None = None, free: Sequence[int] = (),
                 counter: LPCounter | None = None):
        self.n_weights = int(n_weights)
        self.n_vars = int(n_weights if n_vars is None else n_vars)
        self.lower = np.zeros(self.n_vars)
        self.lower[list(free)] = -np.inf
        self.weak: list[np.ndarray] = []
        self.strict: list[np.ndarray] = []
        self.counter = counter or LPCounter()

    # ------------------------------------------------------------------ rows
    def row(self, weights: np.ndarray | None = None, extra: dict[int, float] | None = None) -> np.ndarray:
        """A full row from a weight vector and ``{variable: coefficient}`` for the others."""
        r = np.zeros(self.n_vars)
        if weights is not None:
            r[: self.n_weights] = weights
        for i, v in (extra or {}).items():
            r[i] += v
        return r

    def _trivially_false(self, r: np.ndarray) -> bool:
        """A strict row that no point with d >= 0 (and the sign constraints) satisfies."""
        signed = self.lower == 0
        return bool(np.all(r[~signed] == 0) and np.all(r[signed] <= 0))

    def push(self, weak: Sequence[np.ndarray] = (), strict: Sequence[np.ndarray] = (), *,
             check: bool = True) -> tuple[int, int] | None:
        """Add rows; with ``check``, keep them only if the strict system stays feasible.

        Returns the sizes to :meth:`pop` back to, or None (nothing added) if infeasible.
        """
        mark = (len(self.weak), len(self.strict))
        strict = [np.asarray(r, dtype=np.float64) for r in strict]
        if any(self._trivially_false(r) for r in strict):
            return None
        signed = self.lower == 0
        new_weak = [r for r in (np.asarray(r, dtype=np.float64) for r in weak)
                    if not (np.all(r[~signed] == 0) and np.all(r[signed] >= 0))]
        self.weak.extend(new_weak)
        self.strict.extend(strict)
        if check and (new_weak or strict) and self.margin() <= MARGIN_TOL:
            self.pop(mark)
            return None
        return mark

    def pop(self, mark: tuple[int, int]) -> None:
        del self.weak[mark[0]:]
        del self.strict[mark[1]:]

    # ------------------------------------------------------------------ LPs
    def _solve(self, cost: np.ndarray, *, strict_rhs: str, equalities: Sequence[tuple[np.ndarray, float]] = (),
               lower_rows: Sequence[tuple[np.ndarray, float]] = (), with_t: bool) -> tuple[str, np.ndarray | None, float]:
        n = self.n_vars + (1 if with_t else 0)
        rows, lo, hi = [], [], []

        def add(r: np.ndarray, low: float, high: float, t_coef: float = 0.0) -> None:
            full = np.zeros(n)
            full[: self.n_vars] = r
            if with_t:
                full[-1] = t_coef
            rows.append(full)
            lo.append(low)
            hi.append(high)

        for r in self.weak:
            add(r, 0.0, np.inf)
        for r in self.strict:
            add(r, 0.0, np.inf, -1.0 if strict_rhs == "t" else 0.0)
        for r, v in equalities:
            add(r, v, v)
        for r, v in lower_rows:
            add(r, v, np.inf)
        col_lo = np.concatenate([self.lower, [0.0]]) if with_t else self.lower.copy()
        col_hi = np.full(n, np.inf)
        if with_t:
            col_hi[-1] = 1.0
        c = np.zeros(n)
        c[: cost.size] = cost
        return solve_lp(c, np.array(rows) if rows else np.zeros((0, n)), np.array(lo), np.array(hi),
                   col_lo, col_hi, self.counter)

    def _weights_sum(self) -> np.ndarray:
        return self.row(np.ones(self.n_weights))

    def margin(self, normal: np.ndarray | None = None) -> float:
        """The largest t with weak >= 0, strict >= t, ``normal . x = 1`` (default sum(d) = 1),
        t <= 1; -1 if even the weak system has no such point."""
        cost = np.zeros(self.n_vars + 1)
        cost[-1] = 1.0
        normal = self._weights_sum() if normal is None else normal
        if not self.strict:
            status, _, _ = self._solve(np.zeros(self.n_vars), strict_rhs="0",
                                       equalities=[(normal, 1.0)], with_t=False)
            return 1.0 if status == "kOptimal" else -1.0
        status, x, value = self._solve(cost, strict_rhs="t", equalities=[(normal, 1.0)], with_t=True)
        return value if status == "kOptimal" else -1.0

    def maximise(self, objective: np.ndarray, normal: np.ndarray) -> tuple[float, np.ndarray] | None:
        """sup of ``objective . x`` over the closure (strict rows weak) with ``normal . x = 1``;
        None if infeasible. An unbounded supremum is a modelling error (SolverError)."""
        status, x, value = self._solve(objective, strict_rhs="0", equalities=[(normal, 1.0)],
                                       with_t=False)
        if status == "kOptimal":
            return value, x
        if status in ("kUnbounded", "kUnboundedOrInfeasible"):
            raise SolverError(f"the exact adversary's LP is unbounded ({status}): a method's "
                              "conditions do not bound the ratio")
        return None

    def attain(self, objective: np.ndarray, normal: np.ndarray, value: float) -> tuple[float, np.ndarray] | None:
        """The largest strict margin t among points with ``objective . x >= value`` (relative
        1e-9 below) and ``normal . x = 1``; ``(t, point)`` or None."""
        cost = np.zeros(self.n_vars + 1)
        cost[-1] = 1.0
        status, x, t = self._solve(cost, strict_rhs="t", equalities=[(normal, 1.0)],
                                   lower_rows=[(objective, value * (1 - 1e-9))], with_t=True)
        if status != "kOptimal":
            return None
        return t, x[: self.n_vars]

    def interior(self, normal: np.ndarray) -> tuple[float, np.ndarray] | None:
        """The point of largest strict margin with ``normal . x = 1``: ``(t, point)`` or None."""
        cost = np.zeros(self.n_vars + 1)
        cost[-1] = 1.0
        status, x, t = self._solve(cost, strict_rhs="t", equalities=[(normal, 1.0)], with_t=True)
        if status != "kOptimal":
            return None
        return t, x[: self.n_vars]
