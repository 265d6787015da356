"""The oracle (OPT), ratios, and the verification every reported ratio goes through.

OPT comes from :func:`oracle`: ``brute-force`` when the instance has at most
:data:`BRUTE_FORCE_LIMIT` assignments (exact, and much faster than an ILP on such tiny
instances), else the exact ILP (``ilp``, status optimal required). :func:`verify_ratio`
recomputes a ratio from scratch: OPT by the ILP *and* by brute force (when small enough),
which must agree; the method is run again, its objective must be the value of its
assignment, and a relaxation's bound must match its dual certificate.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import mgc
from mgc import tolerances
from mgc.errors import SolverError
from mgc.instance import Instance
from mgc.search.levels import Levels, levels_key, levels_to_instance
from mgc.search.objective import Objective, is_relaxation, parse_objective

__all__ = ["BRUTE_FORCE_LIMIT", "RATIO_TOL", "oracle", "ratio", "Verified", "verify_ratio",
           "known_values", "Evaluator", "Budget"]

#: Largest number of assignments for which the oracle is brute force rather than the ILP.
BRUTE_FORCE_LIMIT = 20_000

#: Two values closer than this (relative) are equal; "same ratio or worse" allows it.
RATIO_TOL = tolerances.VALUE_EQUAL


def _assignments(instance: Instance) -> int:
    return math.prod(int(m) for m in instance.trajectory_counts)


def oracle(instance: Instance, *, method: str | None = None) -> tuple[float, str]:
    """``(OPT, method used)``: brute force below :data:`BRUTE_FORCE_LIMIT` assignments, else ILP.

    Raises :class:`mgc.errors.SolverError` when the exact method does not prove optimality.
    """

    if method is None:
        method = "brute-force" if _assignments(instance) <= BRUTE_FORCE_LIMIT else "ilp"
    result = mgc.solve(instance, method=method)
    if not result.is_optimal:
        raise SolverError(f"the oracle ({method}) ended {result.status.value}: {result.message}")
    return float(result.objective), method


def ratio(num: float | None, den: float | None) -> float | None:
    """num / den rounded to 12 decimals; 1 when both are 0 (nothing to cover); None when undefined.

    The rounding keeps a search's path (which compares ratios) independent of the last bits
    a backend returns, so a seed gives the same instances on other machines and versions.
    """
    if num is None or den is None:
        return None
    if den <= 0:
        return 1.0 if abs(num) <= 1e-12 else None
    return round(num / den, 12)


@dataclass(frozen=True)
class Verified:
    """A ratio checked by :func:`verify_ratio`: the values and the oracles that agreed."""

    ratio: float
    numerator: float
    denominator: float
    opt: float
    oracles: dict[str, float]
    assignment: tuple[int, ...] | None = None  # the method's assignment (None for a relaxation)


def _checked_bound(instance: Instance, term: str, result) -> float:

    if result.bound is None:
        raise SolverError(f"{term} gave no bound: {result.message}")
    if result.certificate is not None:
        check = mgc.dual_bound(instance, result.certificate)
        if abs(check - result.bound) > 1e-7 * max(1.0, abs(result.bound)):
            raise SolverError(f"{term} bound {result.bound} does not match its certificate {check}")
    return float(result.bound)


def verify_ratio(instance: Instance, objective: Objective | str,
                 solvers: Mapping[str, Callable] | None = None) -> Verified:
    """Recompute the ratio of ``instance`` from scratch, cross-checking the oracle.

    OPT is solved by the ILP (status optimal required) and, when ``instance`` has at most
    :data:`BRUTE_FORCE_LIMIT` assignments, by brute force; they must agree to 1e-9 (relative).
    A method's objective must be the value of its assignment (:func:`mgc.evaluate`); a
    relaxation's bound must agree with its dual certificate. Raises
    :class:`mgc.errors.SolverError` when any check fails.
    """

    if isinstance(objective, str):
        objective = parse_objective(objective, solvers)
    values: dict[str, float] = {}
    opt, _ = oracle(instance, method="ilp")
    values["ilp"] = opt
    if _assignments(instance) <= BRUTE_FORCE_LIMIT:
        values["brute-force"], _ = oracle(instance, method="brute-force")
    if max(values.values()) - min(values.values()) > RATIO_TOL * max(1.0, abs(opt)):
        raise SolverError(f"the oracles disagree on OPT: {values}")
    sides = []
    assignment = None
    for term in (objective.numerator, objective.denominator):
        if term == "opt":
            sides.append(opt)
            continue
        custom = bool(solvers) and term in solvers
        result = solvers[term](instance) if custom else mgc.solve(instance, method=term)
        if not custom and is_relaxation(term):
            sides.append(_checked_bound(instance, term, result))
            continue
        if result.objective is None or result.assignment is None:
            raise SolverError(f"{term} gave no assignment: {result.message}")
        value = mgc.evaluate(instance, result.assignment)
        if abs(value - result.objective) > RATIO_TOL * max(1.0, abs(value)):
            raise SolverError(f"{term} reports objective {result.objective} but its assignment "
                              f"is worth {value}")
        sides.append(value)
        assignment = tuple(int(a) for a in result.assignment)
    r = ratio(sides[0], sides[1])
    if r is None:
        raise SolverError(f"the ratio {sides[0]}/{sides[1]} is undefined")
    return Verified(ratio=r, numerator=sides[0], denominator=sides[1], opt=opt, oracles=values,
                    assignment=assignment)


def known_values(instance: Instance) -> dict[str, float]:
    """``{"greedy", "lp"}`` of ``instance``: greedy's objective and the LP bound (certified)."""

    greedy = mgc.solve(instance, method="greedy")
    lp = mgc.solve(instance, method="lp")
    return {"greedy": float(greedy.objective), "lp": _checked_bound(instance, "lp", lp)}


class Evaluator:
    """Ratio of an objective on level arrays, with a cache and counters.

    ``solves`` counts solver calls (the oracle included), ``evaluations`` distinct instances,
    ``hits`` instances answered from the cache, ``skipped`` instances the oracle could not
    solve to optimality.
    """

    def __init__(self, objective: Objective, unit: float, solvers: Mapping[str, Callable] | None):
        self.objective = objective
        self.unit = unit
        self.solvers = dict(solvers or {})
        self.cache: dict[bytes, float | None] = {}
        self.solves = 0
        self.evaluations = 0
        self.skipped = 0
        self.hits = 0

    def value(self, term: str, inst: Instance, opt: float | None) -> float | None:

        if term == "opt":
            return opt
        self.solves += 1
        if term in self.solvers:
            return self.solvers[term](inst).objective
        result = mgc.solve(inst, method=term)
        return result.bound if is_relaxation(term) else result.objective

    def ratio_of_instance(self, inst: Instance) -> float | None:
        self.solves += 1
        try:
            opt, _ = oracle(inst)
        except SolverError:
            self.skipped += 1
            return None
        num = self.value(self.objective.numerator, inst, opt)
        den = self.value(self.objective.denominator, inst, opt)
        return ratio(num, den)

    def cached(self, levels: Levels) -> float | None:
        """The cached ratio of ``levels`` (None if never evaluated)."""
        return self.cache.get(levels_key(levels))

    def __call__(self, levels: Levels) -> float | None:
        key = levels_key(levels)
        if key in self.cache:
            self.hits += 1
            return self.cache[key]
        self.evaluations += 1
        r = self.ratio_of_instance(levels_to_instance(levels, self.unit))
        self.cache[key] = r
        return r

    def absorb(self, other: "Evaluator") -> None:
        """Add another evaluator's counters to this one's."""
        self.solves += other.solves
        self.evaluations += other.evaluations
        self.skipped += other.skipped


class Budget:
    """A budget in solver calls and/or seconds, counted on an :class:`Evaluator`."""

    def __init__(self, solves: int | None, seconds: float | None):
        self.solves = solves
        self.seconds = seconds
        self.t0 = time.perf_counter()

    def spent(self, ev: Evaluator) -> int:
        # A repeat (answered from the cache) costs one unit too, so a search over a small
        # space that has seen every instance still ends.
        return ev.solves + ev.hits

    def fraction(self, ev: Evaluator) -> float:
        """How much of the budget is used, in [0, 1] (by solves when counted, else by time)."""
        if self.solves is not None:
            return min(1.0, self.spent(ev) / max(1, self.solves))
        if self.seconds is not None:
            return min(1.0, (time.perf_counter() - self.t0) / self.seconds)
        return 0.0

    def exhausted(self, ev: Evaluator) -> bool:
        if self.solves is not None and self.spent(ev) >= self.solves:
            return True
        return self.seconds is not None and time.perf_counter() - self.t0 >= self.seconds
