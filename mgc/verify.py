"""Independent checks of a :class:`mgc.Result` against its instance.

:func:`verify` trusts nothing the result says about itself: it recomputes the objective of the
assignment, checks the assignment is feasible, and checks that the reported bound is backed
by a proof it can re-derive. The checks (names as in the :class:`Report`):

``status``
    the fields fit the status (an assignment and objective for optimal / feasible /
    approximate, none for a relaxation, a bound for a relaxation).
``feasible``
    one trajectory index per robot, each in range.
``objective``
    ``mgc.evaluate(instance, assignment)`` equals the reported objective (within the
    tolerance).
``bound >= objective``
    the reported bound is not below the recomputed objective.
``certificate``
    when the result carries a dual vector w: it is valid (finite, >= 0, one entry per
    target) and ``B(w) <= bound`` (within the tolerance), where ``B(w) = mgc.dual_bound``.
    Since ``OPT <= B(w)`` for *every* w >= 0, this proves the reported bound. It fails when
    B(w) exceeds the bound: the certificate then proves only the weaker bound B(w).
``bound proven``
    the reported bound is at least one bound verify proves itself, tried cheapest first:
    the certificate's B(w); greedy recomputed (its bound is B(w) at a greedy prefix, or
    2 f(G) + k tau, valid by the 1/2 theorem for greedy's own output); the LP relaxation
    re-solved, its duals turned into B(w) by ``mgc.dual_bound`` (so the check does not
    trust the LP solver either); and, on instances with at most ``enumerate_limit``
    assignments, the optimum by enumeration. A bound below all of these (a branch-and-bound
    bound of the ILP, say, on a large instance) is *not proven here*: the check is skipped
    (``passed is None``), not failed -- unless enumeration shows the bound is below the
    optimum, which fails.
``optimal``
    for status ``optimal``: the gap ``(bound - objective) / max(|objective|, |bound|)`` is at most
    :data:`mgc.result.OPTIMALITY_TOLERANCE`; with enumeration available, also that the
    objective is the optimum.

Tolerance. ``a <= b`` is checked as ``a <= b + tol * max(|a|, |b|, W)`` (``tol = 1e-9`` by
default, W the instance's total weight), which absorbs summation-order rounding but nothing
else, at every scale of the data.

``Report.ok`` is True when no check failed; with ``strict=True`` a skipped check (a bound
that could not be proven) also makes it False. ``Report.proven_bound`` is the smallest bound
verify proved and ``Report.certified_ratio = objective / proven_bound`` a proven lower bound on
objective / OPT.

>>> import mgc
>>> from mgc.verify import verify
>>> inst = mgc.Instance.from_covers([[{0: 1.5}, {1: 1.0}], [{0: 1.0}]], n_targets=2)
>>> verify(inst, mgc.solve(inst, method="lp-round")).ok
True
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from mgc.errors import InvalidArgumentError
from mgc.validation import check_float
from mgc.instance import Instance
from mgc.result import HAS_ASSIGNMENT, OPTIMALITY_TOLERANCE, Result, Status, relative_gap

__all__ = ["Check", "Report", "verify", "DEFAULT_TOLERANCE", "DEFAULT_ENUMERATE_LIMIT"]

DEFAULT_TOLERANCE = 1e-9

#: Largest number of assignments verify enumerates to find the optimum itself.
DEFAULT_ENUMERATE_LIMIT = 100_000


@dataclass(frozen=True)
class Check:
    """One check: ``passed`` is True, False, or None when it could not be carried out."""

    name: str
    passed: bool | None
    detail: str

    @property
    def label(self) -> str:
        return {True: "PASS", False: "FAIL", None: "SKIP"}[self.passed]


@dataclass(frozen=True)
class Report:
    """The outcome of :func:`verify`."""

    ok: bool
    checks: tuple[Check, ...]
    objective: float | None = None
    bound: float | None = None
    proven_bound: float | None = None
    proven_by: str | None = None
    strict: bool = False
    optimum: float | None = None
    extra: dict[str, Any] = field(default_factory=dict)

    @property
    def failed(self) -> list[Check]:
        return [c for c in self.checks if c.passed is False]

    @property
    def skipped(self) -> list[Check]:
        return [c for c in self.checks if c.passed is None]

    @property
    def certified_ratio(self) -> float | None:
        """objective / proven_bound: a proven lower bound on objective / OPT (None if unknown)."""
        if self.objective is None or self.proven_bound is None:
            return None
        if self.proven_bound <= 0:
            return 1.0
        return self.objective / self.proven_bound

    def to_dict(self) -> dict[str, Any]:
        return {
            "ok": self.ok, "strict": self.strict, "objective": self.objective,
            "bound": self.bound, "proven_bound": self.proven_bound, "proven_by": self.proven_by,
            "certified_ratio": self.certified_ratio, "optimum": self.optimum,
            "checks": [{"name": c.name, "passed": c.passed, "detail": c.detail}
                       for c in self.checks],
        }

    def summary(self) -> str:
        width = max((len(c.name) for c in self.checks), default=0)
        lines = [f"{c.label}  {c.name:<{width}}  {c.detail}" for c in self.checks]
        ratio = self.certified_ratio
        if ratio is not None:
            lines.append(f"certified ratio objective / proven bound = {ratio:.9g} "
                         f"(proven bound {self.proven_bound:.10g} from {self.proven_by})")
        verdict = "verified" if self.ok else "verification FAILED"
        if self.skipped:
            verdict += (f" ({len(self.skipped)} check(s) could not be carried out"
                        + (", which --strict counts as failure)" if self.strict else ")"))
        lines.append(verdict)
        return "\n".join(lines)


def _le(a: float, b: float, tol: float, scale: float) -> bool:
    """a <= b up to the slack tol, relative to the values and the data's scale."""
    return a <= b + tol * max(abs(a), abs(b), scale)


def _num(v: float | None) -> str:
    return "-" if v is None else f"{v:.10g}"


def verify(instance: Instance, result: Result, *, tol: float = DEFAULT_TOLERANCE,
           lp: bool = True, enumerate_limit: int = DEFAULT_ENUMERATE_LIMIT,
           strict: bool = False) -> Report:
    """Check ``result`` against ``instance`` independently; see the module docstring.

    Parameters
    ----------
    tol : float
        Relative and absolute slack of every comparison (default 1e-9).
    lp : bool
        Allow re-solving the LP relaxation to prove a bound (default True).
    enumerate_limit : int
        Enumerate all assignments (to know the optimum) when there are at most this many
        (default 100 000; 0 disables).
    strict : bool
        Count a check that could not be carried out as a failure.
    """
    if not isinstance(instance, Instance):
        raise InvalidArgumentError("instance", type(instance).__name__, "must be an mgc.Instance")
    if not isinstance(result, Result):
        raise InvalidArgumentError("result", type(result).__name__, "must be an mgc.Result")
    tol = check_float("tol", tol, minimum=0.0)
    scale = instance.total_weight
    from mgc.objective import dual_bound, evaluate

    checks: list[Check] = []
    status = result.status
    bound = result.bound
    objective: float | None = None
    assignment = None

    # -- status and fields
    problems = []
    if status in HAS_ASSIGNMENT:
        if result.assignment is None:
            problems.append("no assignment")
        if result.objective is None:
            problems.append("no objective")
    elif status is Status.RELAXATION:
        if result.assignment is not None or result.objective is not None:
            problems.append("a relaxation carries no assignment or objective")
        if bound is None:
            problems.append("a relaxation must report a bound")
    checks.append(Check("status", not problems,
                        f"{status.value}: " + ("; ".join(problems) if problems else "fields consistent")))

    # -- feasibility and objective
    if result.assignment is not None:
        try:
            assignment = instance.check_assignment(list(result.assignment))
        except InvalidArgumentError as exc:
            checks.append(Check("feasible", False, str(exc)))
        else:
            checks.append(Check("feasible", True,
                                f"one trajectory in range for each of the {instance.n_robots} robots"))
            objective = evaluate(instance, assignment)
            if result.objective is None:
                checks.append(Check("objective", False, f"recomputed {_num(objective)}, reported none"))
            else:
                same = abs(objective - result.objective) <= tol * max(abs(objective), scale)
                checks.append(Check("objective", same, f"recomputed {_num(objective)}, reported "
                                    f"{_num(result.objective)}"))
    if bound is not None and objective is not None:
        checks.append(Check("bound >= objective", _le(objective, bound, tol, scale),
                            f"bound {_num(bound)}, objective {_num(objective)}"))
    elif bound is not None and not math.isfinite(bound):
        checks.append(Check("bound >= objective", False, f"bound {bound} is not finite"))

    # -- the certificate
    proven: list[tuple[float, str]] = []
    if result.certificate is not None:
        try:
            b_w = dual_bound(instance, result.certificate)
        except InvalidArgumentError as exc:
            checks.append(Check("certificate", False, f"invalid dual vector: {exc}"))
        else:
            proven.append((b_w, "the result's certificate B(w)"))
            if bound is None:
                checks.append(Check("certificate", None,
                                    f"B(w) = {_num(b_w)} proves OPT <= {_num(b_w)}; no bound reported"))
            else:
                ok = _le(b_w, bound, tol, scale)
                detail = (f"B(w) = {_num(b_w)} <= bound {_num(bound)}: OPT <= bound is proven" if ok
                          else f"B(w) = {_num(b_w)} > bound {_num(bound)}: the certificate proves "
                          f"only OPT <= {_num(b_w)}")
                checks.append(Check("certificate", ok, detail))

    # -- is the bound proven?
    optimum = None
    counts = [int(m) for m in instance.trajectory_counts]
    n_assign = math.prod(counts)

    def justified() -> tuple[float, str] | None:
        for value, source in proven:
            if bound is not None and _le(value, bound, tol, scale):
                return value, source
        return None

    if bound is not None and math.isfinite(bound):
        hit = justified()
        if hit is None:
            from mgc.solvers.greedy import greedy

            g = greedy(instance)
            if g.certificate is not None:
                proven.append((dual_bound(instance, g.certificate), "greedy recomputed: B(w) at a prefix"))
            if g.bound is not None:
                proven.append((g.bound, f"greedy recomputed ({g.stats.get('bound_from', '')})"))
            hit = justified()
        if hit is None and lp:
            from mgc.solvers.lp import lp as solve_lp

            relax = solve_lp(instance)
            if relax.certificate is not None:
                proven.append((dual_bound(instance, relax.certificate), "the LP re-solved: B(duals)"))
            hit = justified()
        if hit is None and 0 < n_assign <= enumerate_limit:
            from mgc.solvers.brute_force import brute_force

            optimum = brute_force(instance, max_assignments=enumerate_limit).objective
            proven.append((optimum, f"enumeration of all {n_assign} assignments"))
            hit = justified()
            if hit is None:
                checks.append(Check("bound proven", False,
                                    f"bound {_num(bound)} is below the optimum {_num(optimum)}"))
        if hit is not None:
            checks.append(Check("bound proven", True, f"OPT <= {_num(hit[0])} <= bound, by {hit[1]}"))
        elif objective is not None and not _le(objective, bound, tol, scale):
            checks.append(Check("bound proven", False, f"bound {_num(bound)} is below the "
                                f"objective {_num(objective)} of a feasible assignment"))
        elif optimum is None:
            best = min(proven, default=None)
            checks.append(Check("bound proven", None,
                                f"bound {_num(bound)} is below every bound verify can prove here "
                                f"(smallest {_num(best[0]) if best else '-'}); not independently "
                                f"checkable (e.g. a branch-and-bound bound)"))

    # -- optimality claims
    if status is Status.OPTIMAL and objective is not None:
        gap = relative_gap(objective, bound)
        ok = gap is not None and gap <= OPTIMALITY_TOLERANCE
        checks.append(Check("optimal", ok, f"gap {gap if gap is None else f'{gap:.3g}'} "
                            f"{'<=' if ok else '>'} {OPTIMALITY_TOLERANCE:g}"))
        if 0 < n_assign <= enumerate_limit:
            if optimum is None:
                from mgc.solvers.brute_force import brute_force

                optimum = brute_force(instance, max_assignments=enumerate_limit).objective
            ok = objective >= optimum - tol * max(abs(optimum), scale)
            checks.append(Check("optimal (enumeration)", ok,
                                f"objective {_num(objective)}, optimum {_num(optimum)} over "
                                f"{n_assign} assignments"))

    valid = [(v, s) for v, s in proven if v is not None and math.isfinite(v)]
    best_proven = min(valid, default=None)
    failed = any(c.passed is False for c in checks)
    skipped = any(c.passed is None and c.name == "bound proven" for c in checks)
    ok = not failed and not (strict and skipped)
    return Report(ok=ok, checks=tuple(checks), objective=objective, bound=bound,
                  proven_bound=best_proven[0] if best_proven else None,
                  proven_by=best_proven[1] if best_proven else None, strict=strict,
                  optimum=optimum)
