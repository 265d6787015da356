"""The exact adversary: the worst weights of every structure, by linear programming.

Why it is exact
---------------
A weighted MGC instance is weighted coverage over elements (target i, quality level a) with
weights d >= 0 (:mod:`~mgc.search.exact.structure`). Fix the *structure* -- the robots'
trajectory counts and, per target, which candidates reach each quality level -- and every
quantity a method compares is linear in d: f of an assignment, greedy's gains, the change of
f (or of Filmus and Ward's potential) under a swap, the LP's value at a fixed fractional
point, and the rounding's conditional expectations at a fixed point. So the instances on which
a method takes one *path* (one outcome of every comparison, with mgc's tie rules made exact)
form a polyhedral cone in d, and

    sup OPT/M over the path's instances = max f(sigma*) . d  s.t. path conditions, f(sigma_M) . d = 1

over the competing assignments sigma*, one LP each (:mod:`~mgc.search.exact.adversary`).
Strict conditions (a lower index wins a tie, a swap must improve) are handled exactly: the
closure of a feasible strict cone is the weak cone, so the LP gives the supremum, and one more
LP says whether it is attained or only approached (then the instance reported sits within a
factor 1 + 1e-3 of it). Paths are enumerated depth first with one feasibility LP per branch
(:mod:`~mgc.search.exact.paths`).

* **greedy, lazy-greedy**: ties may be broken in the adversary's favour, because
  relabelling robots in pick order (the picked trajectory first) makes mgc's rule (lowest
  robot, then lowest trajectory) take exactly those picks; lazy-greedy returns the same
  assignment (both are run when the instance is verified). Exact.
* **local-search, non-oblivious-local-search** (the defaults: ``first`` strategy from
  greedy): greedy's path with mgc's exact tie rule, then every pass of swaps. Exact.
* **opt/lp, opt/lp-cvxpy**: no path; the LP value is a maximum over fractional points, and
  it is attained at a vertex of the structure's breakpoint arrangement, which does not depend
  on d (:mod:`~mgc.search.exact.vertices`): one LP per vertex, ``max L_d(s)`` s.t. ``OPT <= 1``
  (a row per assignment). Exact.
* **lp-round**: its picks are linear only for a *fixed* LP solution s, and the LP solution is
  a function of d: which optimum HiGHS returns when the LP has several is not a linear
  condition. So the instances are split by their LP solution: for each fractional vertex s*
  and basis of its tight constraints, the weights for which s* is the LP's unique optimum
  (pinned by strict complementarity: a linear system in d and the LP duals) and the rounding's
  picks are strict. Exact over those *generic* instances; an LP with tied optima, or a tie in
  the rounding, is left to the sampling search (which is why a sampled lp-round ratio can be
  worse than the generic infimum).
* **info-greedy** (:mod:`mgc.solvers.decentralised`): for a fixed information DAG (option
  ``graph``; default the complete DAG), robot j's pick is its best given its in-neighbours'
  picks, one weak comparison per trajectory; ties go the adversary's way, realised by
  relabelling each robot's trajectories (the graph fixes the robots' labels, so structures
  are enumerated up to trajectory permutations only). Exact.
* **best** and methods outside mgc: the picks of ``best`` are the conjunction of four
  methods' paths and are not modelled; they keep the sampling search.

Structures are enumerated up to symmetry where a size has few of them
(:class:`~mgc.search.exact.spaces.Space`) and annealed over otherwise
(:func:`~mgc.search.exact.run.exact_search`). Every instance reported is rebuilt with small
integer weights and verified by the real methods and both oracles
(:mod:`~mgc.search.exact.realise`).

Limits. The LPs are floating point (HiGHS, tolerance 1e-7): a "proven" value is proven up to
that tolerance, and its instance is verified exactly by the methods. Sizes with k m <= 16.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from mgc.errors import InvalidArgumentError
from mgc.instance import Instance
from mgc.search.exact.adversary import KINDS, Worst, kind_of, worst_weights
from mgc.search.exact.realise import realise
from mgc.search.exact.run import DEFAULT_MAX_STRUCTURES, ExactOutcome, exact_search
from mgc.search.exact.spaces import Space
from mgc.search.exact.structure import Structure
from mgc.search.objective import Objective, guarantee
from mgc.search.verification import Verified

__all__ = ["EXACT_METHODS", "check_exact_objective", "exact_worst_instance", "ExactFound",
           "exact_search", "ExactOutcome", "worst_weights", "Worst", "Structure", "Space",
           "DEFAULT_MAX_STRUCTURES"]

#: Methods with an exact adversary.
EXACT_METHODS = tuple(KINDS)


def check_exact_objective(objective: Objective) -> str:
    """The exact model of ``objective``'s method, or an InvalidArgumentError."""
    kind = kind_of(objective.method)
    if kind is None:
        raise InvalidArgumentError("objective", objective.name,
                                   "no exact adversary for this method (its picks are not "
                                   "modelled); exact: " + ", ".join(EXACT_METHODS)
                                   + "; use the sampling search")
    if (kind == "lp") != (objective.numerator == "opt"):
        raise InvalidArgumentError("objective", objective.name,
                                   "the exact search minimises METHOD/opt, or opt/lp for the LP")
    return kind


@dataclass
class ExactFound:
    """An exact search's outcome and its verified instance (None when the worst ratio is 1)."""

    outcome: ExactOutcome
    instance: Instance | None
    verified: Verified | None
    predicted: float | None
    integral: bool

    def summary(self) -> dict[str, Any]:
        out = self.outcome.to_dict()
        out["predicted"] = self.predicted
        return out

    def meta(self) -> dict[str, Any]:
        """What an instance file records (deterministic: no times)."""
        o = self.outcome
        return {"infimum": round(o.infimum, 12), "attained": o.attained, "proof": o.proof,
                "levels": o.levels}


def exact_worst_instance(objective: Objective, k: int, m: int, n: int, *, levels: int | None = None,
                         solves: int | None = None, seconds: float | None = None, rng: int = 0,
                         max_structures: int | None = None, progress=None) -> ExactFound:
    """:func:`exact_search` for ``objective``, then the worst structure's instance, verified."""

    kind = check_exact_objective(objective)
    g = guarantee(objective.method, k)
    outcome = exact_search(objective.method, k, m, n, levels=levels, solves=solves,
                           seconds=seconds, rng=rng, progress=progress,
                           max_structures=DEFAULT_MAX_STRUCTURES if max_structures is None
                           else max_structures, stop_at=None if g is None else g[0])
    if outcome.worst is None:
        return ExactFound(outcome, None, None, None, True)
    inst, ver, predicted = realise(outcome.worst, objective, kind)
    integral = bool((inst.data == inst.data.round()).all())
    return ExactFound(outcome, inst, ver, predicted, integral)
