"""Independent checks of a :class:`mgc.Result` against its instance: verify proves or fails.

:func:`verify` trusts nothing the result says about itself: it recomputes the objective of the
assignment, checks the assignment is feasible, and proves every claim -- the bound, and an
``optimal`` status -- with a proof it constructs itself. A claim it cannot prove *fails*
(there is no "could not be checked" verdict for a claim). The checks, in order (names as in
the :class:`Report`):

``instance``
    the result's ``instance_hash`` (recorded by :func:`mgc.solve`) equals the instance's
    :attr:`~mgc.Instance.content_hash`. A mismatch is reported as such, and nothing else is
    checked (the numbers belong to another instance). A result without a hash (an
    ``mgc-result`` version-1 file, or a Result built by hand) is not compared: the check is
    skipped and says why (``strict=True`` counts that as a failure).
``status``
    the fields fit the status, by the rules of :mod:`mgc.result`
    (:func:`~mgc.result.status_problems`; the method's kind is taken from the registry when
    the method is known): an assignment and objective for optimal / feasible / approximate,
    none for a relaxation or ``no_solution`` (a ``no_solution`` with an objective fails), a
    bound for a relaxation, a limit for ``feasible`` and ``no_solution``, the reported gap
    within the tolerance for ``optimal``; and, given the ``document`` the result was read
    from, its derived fields agree with the primary ones (:func:`~mgc.result.derived_problems`:
    a ``gap`` edited to 0 fails).
``feasible``
    one trajectory index per robot, each in range.
``objective``
    ``mgc.evaluate(instance, assignment)`` equals the reported objective (within the
    tolerance, relative to the values and the instance's total weight: an edited objective
    fails at every scale of the data).
``bound >= objective``
    the reported bound is not below the recomputed objective.
``certificate``
    when the result carries a dual vector w: it is valid (finite, >= 0, one entry per
    target) and ``B(w) <= bound`` (within the tolerance), where ``B(w) = mgc.dual_bound``
    (evaluated exactly, rounded up). Since ``OPT <= B(w)`` for *every* w >= 0, this proves
    the reported bound.
``bound proven``
    the reported bound is at least one upper bound on OPT that verify proves itself, tried
    cheapest first: the certificate's B(w); greedy recomputed (B(w) at a greedy prefix, or
    2 f(G) -- exact, by the 1/2 theorem, for the greedy verify runs); the LP relaxation
    re-solved, its duals turned into B(w) by ``mgc.dual_bound`` (so the LP solver is not
    trusted either); the optimum by enumeration, on instances with at most
    ``enumerate_limit`` assignments; and an exact re-solve that verify runs itself
    (``resolve=True``): ``ilp`` with the *other* formulation than the result's (threshold
    against assignment) and without the LP-guided reductions, so that a branch-and-bound
    optimum is confirmed by an independent model (two HiGHS solves agreeing, to HiGHS's
    tolerances: see :mod:`mgc.solvers.ilp` for why a branch-and-bound bound is not more than
    that). The check fails when the bound is below the value of a feasible assignment verify
    found, and when no proof reaches it.
``optimal``
    for status ``optimal``: some bound verify proved meets the objective (relative gap at
    most :data:`mgc.result.OPTIMALITY_TOLERANCE`); fails when verify finds a better
    assignment, and when it cannot prove it.

Tolerance. ``a <= b`` is checked as ``a <= b + tol * max(|a|, |b|, W)`` (``tol = 1e-9`` by
default, W the instance's total weight), which absorbs summation-order rounding but nothing
else, at every scale of the data.

``Report.ok`` is True when no check failed (and, with ``strict=True``, none was skipped).
``Report.proven_bound`` is the smallest bound verify proved and ``Report.certified_ratio =
objective / proven_bound`` a proven lower bound on objective / OPT.

>>> import mgc
>>> from mgc.verify import verify
>>> inst = mgc.Instance.from_covers([[{0: 1.5}, {1: 1.0}], [{0: 1.0}]], n_targets=2)
>>> verify(inst, mgc.solve(inst, method="lp-round")).ok
True
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

from mgc import tolerances
from mgc.errors import InvalidArgumentError
from mgc.instance import Instance
from mgc.objective import dual_bound, evaluate
from mgc.result import (OPTIMALITY_TOLERANCE, Result, Status, derived_problems, relative_gap,
                        status_problems)
from mgc.solvers.brute_force import brute_force
from mgc.solvers.greedy import greedy
from mgc.solvers.ilp import ilp
from mgc.solvers.lp import lp as solve_lp
from mgc.solvers.registry import method_info
from mgc.validation import check_bool, check_float, check_int, check_time_limit

__all__ = ["Check", "Report", "verify", "DEFAULT_TOLERANCE", "DEFAULT_ENUMERATE_LIMIT",
           "MAX_ENUMERATE_LIMIT",
           "DEFAULT_RESOLVE_TIME_LIMIT"]

DEFAULT_TOLERANCE = tolerances.VERIFY

#: Largest number of assignments verify enumerates to find the optimum itself.
DEFAULT_ENUMERATE_LIMIT = 100_000

#: The largest ``enumerate_limit`` accepted: enumerating 10^6 assignments of a 6 x 10 x 30
#: instance takes about 1.2 s (2 cores, load 2.6), so 10^8 is a few minutes; beyond that
#: the work is refused before it starts rather than run for hours.
MAX_ENUMERATE_LIMIT = 10**8

#: Seconds the exact re-solve may take (it fails the claim it was to prove at the limit).
DEFAULT_RESOLVE_TIME_LIMIT = 600.0


@dataclass(frozen=True)
class Check:
    """One check: ``passed`` is True, False, or None when it was not carried out."""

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
            **self.extra,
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
            verdict += (f" ({len(self.skipped)} check(s) not carried out"
                        + (", which --strict counts as failure)" if self.strict else ")"))
        lines.append(verdict)
        return "\n".join(lines)


def _num(v: float | None) -> str:
    return "-" if v is None else f"{v:.10g}"


class _Proofs:
    """The upper bounds on OPT verify has proved, the feasible values it has found, and the
    sources of both, gathered lazily, cheapest first."""

    def __init__(self, instance: Instance, result: Result, tol: float, lp: bool,
                 enumerate_limit: int, resolve: bool, resolve_time_limit: float | None) -> None:
        self.instance, self.result, self.tol = instance, result, tol
        self.scale = instance.total_weight
        self.bounds: list[tuple[float, str]] = []
        self.feasible: list[tuple[float, str]] = []
        self.optimum: float | None = None
        self.notes: list[str] = []
        counts = [int(m) for m in instance.trajectory_counts]
        self.n_assign = math.prod(counts)
        self.steps = [self._greedy]
        if lp:
            self.steps.append(self._lp)
        if 0 < self.n_assign <= enumerate_limit:
            self.steps.append(self._enumerate)
        if resolve:
            self.steps.append(self._resolve)
        self.resolve_time_limit = resolve_time_limit

    def le(self, a: float, b: float) -> bool:
        """a <= b up to the slack tol, relative to the values and the data's scale."""
        return a <= b + self.tol * max(abs(a), abs(b), self.scale)

    def best(self) -> tuple[float, str] | None:
        valid = [(v, s) for v, s in self.bounds if math.isfinite(v)]
        return min(valid, default=None)

    def next(self) -> bool:
        """Run the next (more expensive) proof; False when none is left."""
        if not self.steps:
            return False
        self.steps.pop(0)()
        return True

    def _greedy(self) -> None:
        g = greedy(self.instance)
        self.feasible.append((g.objective, "greedy recomputed"))
        if g.certificate is not None:
            self.bounds.append((dual_bound(self.instance, g.certificate),
                                "greedy recomputed: B(w) at a prefix"))
        self.bounds.append((g.bound, f"greedy recomputed ({g.stats.get('bound_from', '')})"))

    def _lp(self) -> None:
        relax = solve_lp(self.instance)
        if relax.certificate is not None:
            self.bounds.append((dual_bound(self.instance, relax.certificate),
                                "the LP re-solved: B(duals)"))

    def _enumerate(self) -> None:

        r = brute_force(self.instance, max_assignments=self.n_assign)
        self.optimum = r.objective
        source = f"enumeration of all {self.n_assign} assignments"
        self.bounds.append((r.bound, source))  # the optimum, rounded up
        self.feasible.append((r.objective, source))

    def _resolve(self) -> None:

        used = self.result.stats.get("formulation") if self.result.stats else None
        other = "assignment" if used == "threshold" else "threshold"
        r = ilp(self.instance, formulation=other, fixing=False,
                time_limit=self.resolve_time_limit)
        source = (f"an exact re-solve (ilp, {other} formulation, no reductions: "
                  f"{r.status.value}{', ' + r.limit + ' limit' if r.limit else ''})")
        self.feasible.append((r.objective, source))
        if r.bound is not None:
            self.bounds.append((r.bound, source))
        if r.status is Status.OPTIMAL and self.optimum is None:
            self.optimum = r.objective
        self.notes.append(source)

    def better_assignment(self, value: float) -> tuple[float, str] | None:
        """A feasible value verify found that exceeds ``value`` beyond the tolerance."""
        for v, s in sorted(self.feasible, reverse=True):
            if not self.le(v, value):
                return v, s
        return None


def _kind(method: str) -> str | None:
    """The registry kind of ``method`` (None when it is not a known method)."""

    try:
        return method_info(method).kind
    except Exception:  # noqa: BLE001 - an unknown or broken method: its kind is unknown
        return None


def _status_check(result: Result, document: Mapping[str, Any] | None = None) -> Check:
    status = result.status
    # The method's kind decides some rules; an unknown method is held to the others only.
    problems = list(status_problems(result, _kind(result.method) or "exact"))
    if document is not None:
        problems += derived_problems(document)
    if status in (Status.RELAXATION, Status.NO_SOLUTION, Status.ERROR):
        if result.assignment is not None:
            problems.append(f"{status.value} carries an assignment")
        if result.objective is not None:
            problems.append(f"{status.value} carries an objective ({_num(result.objective)})")
    if status in (Status.NO_SOLUTION, Status.ERROR) and result.bound is not None:
        problems.append(f"{status.value} carries a bound ({_num(result.bound)})")
    if result.bound is not None and not math.isfinite(result.bound):
        problems.append(f"the bound {result.bound} is not finite")
    detail = "; ".join(dict.fromkeys(problems)) if problems else "fields consistent"
    return Check("status", not problems, f"{status.value}: {detail}")


def verify(instance: Instance, result: Result, *, tol: float = DEFAULT_TOLERANCE,
           lp: bool = True, enumerate_limit: int = DEFAULT_ENUMERATE_LIMIT,
           resolve: bool = True, resolve_time_limit: float | None = DEFAULT_RESOLVE_TIME_LIMIT,
           strict: bool = False, document: Mapping[str, Any] | None = None) -> Report:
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
    resolve : bool
        Allow an exact re-solve (``ilp`` on the other formulation) when nothing cheaper
        proves a claim (default True). Without it, such a claim fails.
    resolve_time_limit : float or None
        Seconds for the re-solve (default 600); a re-solve stopped by it proves only what its
        bound proves.
    strict : bool
        Count a check that was not carried out (an unrecorded instance hash) as a failure.
    document : mapping, optional
        The ``mgc-result`` document ``result`` was read from: its derived fields (``gap``)
        must agree with the primary ones (:func:`mgc.result.derived_problems`), or the
        ``status`` check fails -- a file whose gap was edited does not verify.
    """
    if not isinstance(instance, Instance):
        raise InvalidArgumentError("instance", type(instance).__name__, "must be an mgc.Instance")
    if not isinstance(result, Result):
        raise InvalidArgumentError("result", type(result).__name__, "must be an mgc.Result")
    tol = check_float("tol", tol, minimum=0.0)
    enumerate_limit = check_int("enumerate_limit", enumerate_limit, minimum=0,
                                maximum=MAX_ENUMERATE_LIMIT)
    for name, flag in (("lp", lp), ("resolve", resolve), ("strict", strict)):
        check_bool(name, flag)
    resolve_time_limit = check_time_limit(resolve_time_limit, field="resolve_time_limit")

    checks: list[Check] = []

    def report(objective: float | None = None, proofs: _Proofs | None = None) -> Report:
        failed = any(c.passed is False for c in checks)
        skipped = any(c.passed is None for c in checks)
        best = proofs.best() if proofs is not None else None
        extra = {"instance_hash": instance.content_hash,
                 "result_instance_hash": result.instance_hash}
        if proofs is not None and proofs.notes:
            extra["resolve"] = proofs.notes
        return Report(ok=not failed and not (strict and skipped), checks=tuple(checks),
                      objective=objective, bound=result.bound,
                      proven_bound=best[0] if best else None,
                      proven_by=best[1] if best else None, strict=strict,
                      optimum=proofs.optimum if proofs is not None else None, extra=extra)

    # -- the instance, first
    if result.instance_hash is None:
        checks.append(Check("instance", None, "the result records no instance hash (an "
                                              "mgc-result version-1 file?): not compared"))
    elif result.instance_hash != instance.content_hash:
        checks.append(Check("instance", False,
                            f"content hash mismatch: the result was computed for instance "
                            f"{result.instance_hash[:16]}..., this instance is "
                            f"{instance.content_hash[:16]}...; nothing else checked"))
        return report()
    else:
        checks.append(Check("instance", True,
                            f"content hash {instance.content_hash[:16]}... matches"))

    # -- status and fields
    checks.append(_status_check(result, document))

    # -- feasibility and objective
    objective: float | None = None
    proofs = _Proofs(instance, result, tol, lp, enumerate_limit, resolve, resolve_time_limit)
    if result.assignment is not None:
        try:
            assignment = instance.check_assignment(list(result.assignment))
        except InvalidArgumentError as exc:
            checks.append(Check("feasible", False, str(exc)))
        else:
            checks.append(Check("feasible", True,
                                f"one trajectory in range for each of the {instance.n_robots} robots"))
            objective = evaluate(instance, assignment)
            proofs.feasible.append((objective, "the result's assignment"))
            if result.objective is None:
                checks.append(Check("objective", False, f"recomputed {_num(objective)}, reported none"))
            else:
                same = abs(objective - result.objective) <= tol * max(abs(objective),
                                                                       proofs.scale)
                checks.append(Check("objective", same, f"recomputed {_num(objective)}, reported "
                                    f"{_num(result.objective)}"))
    bound = result.bound
    if bound is not None and not math.isfinite(bound):
        bound = None  # the status check has failed it
    if bound is not None and objective is not None:
        checks.append(Check("bound >= objective", proofs.le(objective, bound),
                            f"bound {_num(bound)}, objective {_num(objective)}"))

    # -- the certificate
    if result.certificate is not None:
        try:
            b_w = dual_bound(instance, result.certificate)
        except InvalidArgumentError as exc:
            checks.append(Check("certificate", False, f"invalid dual vector: {exc}"))
        else:
            proofs.bounds.append((b_w, "the result's certificate B(w)"))
            if bound is None:
                checks.append(Check("certificate", True,
                                    f"B(w) = {_num(b_w)} proves OPT <= {_num(b_w)}; no bound reported"))
            else:
                ok = proofs.le(b_w, bound)
                detail = (f"B(w) = {_num(b_w)} <= bound {_num(bound)}: OPT <= bound is proven" if ok
                          else f"B(w) = {_num(b_w)} > bound {_num(bound)}: the certificate proves "
                          f"only OPT <= {_num(b_w)}")
                checks.append(Check("certificate", ok, detail))

    # -- prove the claims: the bound, and optimality
    claims_optimal = result.status is Status.OPTIMAL and objective is not None

    def bound_proof() -> tuple[float, str] | None:
        if bound is None:
            return None
        hits = [(v, s) for v, s in proofs.bounds if proofs.le(v, bound)]
        return min(hits, default=None)

    def optimality_proof() -> tuple[float, str] | None:
        assert objective is not None
        hits = [(v, s) for v, s in proofs.bounds
                if relative_gap(objective, v) <= OPTIMALITY_TOLERANCE or proofs.le(v, objective)]
        return min(hits, default=None)

    def settled() -> bool:
        if bound is not None and bound_proof() is None \
                and proofs.better_assignment(bound) is None:
            return False
        if claims_optimal and optimality_proof() is None \
                and proofs.better_assignment(objective) is None:  # type: ignore[arg-type]
            return False
        return True

    while not settled() and proofs.next():
        pass

    if bound is not None:
        better = proofs.better_assignment(bound)
        hit = bound_proof()
        if better is not None:
            checks.append(Check("bound proven", False, f"bound {_num(bound)} is below "
                                f"{_num(better[0])}, the value of an assignment found by "
                                f"{better[1]}"))
        elif hit is not None:
            checks.append(Check("bound proven", True, f"OPT <= {_num(hit[0])} <= bound, by "
                                f"{hit[1]}"))
        else:
            smallest = proofs.best()
            checks.append(Check("bound proven", False,
                                f"not proven: bound {_num(bound)} is below every bound verify "
                                f"proved (smallest {_num(smallest[0]) if smallest else '-'}"
                                f"{' by ' + smallest[1] if smallest else ''})"))

    if claims_optimal:
        assert objective is not None
        gap = relative_gap(objective, bound)
        better = proofs.better_assignment(objective)
        hit = optimality_proof()
        if better is not None:
            checks.append(Check("optimal", False, f"not optimal: {better[1]} found an "
                                f"assignment worth {_num(better[0])} > {_num(objective)}"))
        elif gap is None or gap > OPTIMALITY_TOLERANCE:
            checks.append(Check("optimal", False, f"the reported gap {gap} exceeds "
                                f"{OPTIMALITY_TOLERANCE:g}"))
        elif hit is not None:
            checks.append(Check("optimal", True, f"proven: OPT <= {_num(hit[0])} by {hit[1]} "
                                f"(gap {relative_gap(objective, hit[0]):.3g} <= "
                                f"{OPTIMALITY_TOLERANCE:g})"))
        else:
            smallest = proofs.best()
            checks.append(Check("optimal", False,
                                "not proven: the smallest bound verify proved is "
                                f"{_num(smallest[0]) if smallest else '-'}"
                                f"{' by ' + smallest[1] if smallest else ''} (gap "
                                f"{relative_gap(objective, smallest[0]) if smallest else '-'})"))
    return report(objective, proofs)
