"""Counterexample search: instances that minimise a method's ratio to the optimum, shrunk.

Given sizes (k, m, n) and a budget, :func:`search` looks for instances with at most k
robots, m trajectories per robot and n targets that minimise a ratio such as ``greedy/opt``
or ``opt/lp`` (:mod:`~mgc.search.objective`), verifies it from scratch with both oracles
(:mod:`~mgc.search.verification`), shrinks it (:mod:`~mgc.search.shrinking`) and reports a
violation of the method's proven guarantee as a solver bug. Two kinds of search:

sampling (``strategy="anneal" | "hypothesis" | "both"``)
    simulated annealing over integer quality levels (:mod:`~mgc.search.anneal`) or
    hypothesis' generator and shrinker (:mod:`~mgc.search.hypothesis_search`); any method.
    What it finds depends on the seed and the budget: an upper bound on the worst ratio.
exact (``exact=True``)
    the exact adversary (:mod:`~mgc.search.exact`): for a fixed combinatorial structure the
    worst weights are an LP; structures are enumerated up to symmetry (small sizes:
    the exact worst ratio, a proof) or annealed (larger ones). Greedy, lazy-greedy, local
    search, non-oblivious local search, lp-round (generic instances) and the LP gap.

:func:`~mgc.search.worst.worst_table` runs the exact search on a grid of sizes and methods
(``mgc worst``). The package sits beside :mod:`mgc.generators` but after the solvers in the
layering: it produces instances *by solving them*, which the generators must not.

Modules: :mod:`~mgc.search.objective` (ratios and guarantees), :mod:`~mgc.search.levels`
(instances as integer levels), :mod:`~mgc.search.verification` (OPT, verification, the cached
evaluator and budget), :mod:`~mgc.search.anneal`, :mod:`~mgc.search.hypothesis_search`,
:mod:`~mgc.search.shrinking`, :mod:`~mgc.search.exact`, :mod:`~mgc.search.driver`
(:func:`search` in steps), :mod:`~mgc.search.report`, :mod:`~mgc.search.worst`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from mgc._lazy import lazy_exports

_EXPORTS = {
    "search": "mgc.search.driver",
    "search_task": "mgc.search.driver",
    "STRATEGIES": "mgc.search.driver",
    "SearchReport": "mgc.search.report",
    "Objective": "mgc.search.objective",
    "parse_objective": "mgc.search.objective",
    "default_objectives": "mgc.search.objective",
    "guarantee": "mgc.search.objective",
    "oracle": "mgc.search.verification",
    "verify_ratio": "mgc.search.verification",
    "Verified": "mgc.search.verification",
    "BRUTE_FORCE_LIMIT": "mgc.search.verification",
    "RATIO_TOL": "mgc.search.verification",
    "shrink": "mgc.search.shrinking",
    "levels_to_instance": "mgc.search.levels",
    "instance_to_levels": "mgc.search.levels",
    "QUALITY_MODELS": "mgc.search.levels",
    "worst_table": "mgc.search.worst",
    "WorstRow": "mgc.search.worst",
    "EXACT_METHODS": "mgc.search.exact",
}

__all__ = ["search", "search_task", "STRATEGIES", "SearchReport", "Objective", "parse_objective",
           "default_objectives", "guarantee", "oracle", "verify_ratio", "Verified",
           "BRUTE_FORCE_LIMIT", "RATIO_TOL", "shrink", "levels_to_instance", "instance_to_levels",
           "QUALITY_MODELS", "worst_table", "WorstRow", "EXACT_METHODS"]

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals())

if TYPE_CHECKING:  # pragma: no cover
    from mgc.search.driver import STRATEGIES, search, search_task
    from mgc.search.exact import EXACT_METHODS
    from mgc.search.levels import QUALITY_MODELS, instance_to_levels, levels_to_instance
    from mgc.search.objective import Objective, default_objectives, guarantee, parse_objective
    from mgc.search.verification import BRUTE_FORCE_LIMIT, RATIO_TOL, Verified, oracle, verify_ratio
    from mgc.search.report import SearchReport
    from mgc.search.shrinking import shrink
    from mgc.search.worst import WorstRow, worst_table
