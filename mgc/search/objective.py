"""What a search minimises: a ratio ``numerator / denominator`` of a method and the optimum.

``"greedy/opt"``
    f(greedy) / OPT; Theorem 2 of Tokekar, Isler and Franchi (IROS 2014,
    doi:10.1109/IROS.2014.6942986) says it is >= 1/2, so a value below 1/2 is a solver bug;
``"opt/lp"``
    OPT / LP, the integrality gap of the LP relaxation; it is >= 1 - (1 - 1/k)^k (round the
    LP independently per robot; per target and per quality level t the chance of reaching t
    is 1 - prod_j (1 - p_j(t)) >= (1 - (1 - 1/k)^k) min(1, sum_j p_j(t)), and integrating
    over t gives the bound), so a value below that is an LP or ILP bug;
``"METHOD/opt"`` or ``"opt/METHOD"``
    for any other method registered in :func:`mgc.solve` (``"METHOD"`` alone picks
    ``opt/METHOD`` for relaxations, ``METHOD/opt`` otherwise). A method's value is its
    objective, or its bound for a relaxation.

:func:`guarantee` is the one place that states the proven lower bound of each ratio (the
method registry will own these facts; this function is what to switch over).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass

from mgc.errors import InvalidArgumentError
from mgc.solvers import method_info, methods

__all__ = ["Objective", "parse_objective", "default_objectives", "guarantee", "is_relaxation"]


def guarantee(method: str, n_robots: int) -> tuple[float, str] | None:
    """The proven lower bound on ``method / OPT`` (``OPT / method`` for a relaxation) with
    k = ``n_robots`` robots, and its source; None when mgc states none.

    Read from the method registry (:attr:`mgc.solvers.Method.guarantee`), the one place a
    method's guarantee is stated: a value below it is a solver bug.
    """

    if method not in methods():
        return None
    g = method_info(method).guarantee
    ratio = g.ratio(max(1, int(n_robots)))
    return None if ratio is None else (ratio, g.statement)


@dataclass(frozen=True)
class Objective:
    """``numerator / denominator``; each side is ``"opt"`` or a method name."""

    numerator: str
    denominator: str

    @property
    def name(self) -> str:
        return f"{self.numerator}/{self.denominator}"

    @property
    def method(self) -> str:
        """The side that is not ``"opt"``."""
        return self.denominator if self.numerator == "opt" else self.numerator

    @property
    def methods(self) -> tuple[str, ...]:
        return tuple(t for t in (self.numerator, self.denominator) if t != "opt")

    def guarantee(self, n_robots: int) -> tuple[float, str] | None:
        """:func:`guarantee` of this ratio's method, if the ratio is the guaranteed one."""
        g = guarantee(self.method, n_robots)
        if g is None or is_relaxation(self.method) != (self.numerator == "opt"):
            return None  # e.g. "opt/greedy": no lower bound is stated for the inverse ratio
        return g


def is_relaxation(method: str) -> bool:
    """True for a registered relaxation (its value is a bound: the ratio is OPT / method)."""

    return method in methods() and method_info(method).kind == "relaxation"


def parse_objective(text: str, solvers: Mapping[str, Callable] | None = None) -> Objective:
    """Parse ``"greedy/opt"``, ``"opt/lp"``, ``"METHOD/opt"`` or ``"METHOD"`` (module doc).

    ``solvers`` are extra named methods (``f(instance) -> Result``), e.g. for tests.
    """
    if not isinstance(text, str) or not text.strip():
        raise InvalidArgumentError("objective", text, "must be like 'greedy/opt' or 'opt/lp'")
    extra = dict(solvers or {})
    known = set(methods()) | set(extra)

    def check(term: str) -> str:
        term = term.strip()
        if term != "opt" and term not in known:
            raise InvalidArgumentError("objective", text,
                                       f"unknown method {term!r}; known: opt, {', '.join(sorted(known))}")
        return term

    parts = text.split("/")
    if len(parts) == 1:
        term = check(parts[0])
        if term == "opt":
            raise InvalidArgumentError("objective", text, "opt/opt is always 1")
        relaxation = term not in extra and is_relaxation(term)
        return Objective("opt", term) if relaxation else Objective(term, "opt")
    if len(parts) != 2:
        raise InvalidArgumentError("objective", text, "must be 'A/B' with A, B 'opt' or method names")
    num, den = check(parts[0]), check(parts[1])
    if "opt" not in (num, den) or num == den:
        raise InvalidArgumentError("objective", text, "one side must be 'opt' and the other a method")
    return Objective(num, den)


def default_objectives() -> list[str]:
    """Every registered method against the oracle: ``METHOD/opt`` or ``opt/METHOD``."""
    out = []
    for m in methods():
        if m == "brute-force":
            continue
        out.append(f"opt/{m}" if is_relaxation(m) else f"{m}/opt")
    return out
