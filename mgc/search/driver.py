""":func:`search`: the worst instance of a size for a ratio, verified and shrunk.

The steps, for both kinds of search:

1. check the arguments (:func:`_spec`);
2. find the worst instance: the sampling strategies (:mod:`mgc.search.anneal`,
   :mod:`mgc.search.hypothesis_search`) over integer quality levels, or the exact adversary
   (:mod:`mgc.search.exact`) over structures with one LP per structure path;
3. verify it from scratch (:func:`mgc.search.verification.verify_ratio`: ILP and brute force must
   agree on OPT, the method is run again);
4. shrink it (:func:`mgc.search.shrinking.shrink`) and verify the shrunk instance;
5. compare with the method's proven guarantee (:func:`mgc.search.objective.guarantee`): a
   ratio below it is a solver bug and is reported as a violation.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from mgc import tolerances
from mgc.errors import InvalidArgumentError, MGCError, SolverError
from mgc.instance import Instance
from mgc.io import from_document
from mgc.search.anneal import anneal
from mgc.search.exact import check_exact_objective, exact_worst_instance
from mgc.search.hypothesis_search import hypothesis_search
from mgc.search.levels import (QUALITY_MODELS, Levels, instance_to_levels, level_sizes,
                               levels_to_instance, size_key)
from mgc.search.objective import Objective, parse_objective
from mgc.search.report import SearchReport
from mgc.search.shrinking import shrink
from mgc.search.verification import (RATIO_TOL, Budget, Evaluator, Verified, known_values,
                                     verify_ratio)
from mgc.validation import check_choice, check_int, check_positive, check_probability

__all__ = ["search", "search_task", "STRATEGIES", "DEFAULT_SOLVES", "DEFAULT_EXACT_SOLVES"]

STRATEGIES = ("anneal", "hypothesis", "both")

#: Default budgets: solver calls for a sampling search, LP solves for an exact one.
DEFAULT_SOLVES = 2000
DEFAULT_EXACT_SOLVES = 20_000

#: Most solver calls the shrinker spends on an exact search's instance.
_EXACT_SHRINK_EVALUATIONS = 2000


@dataclass(frozen=True)
class _Spec:
    k: int
    m: int
    n: int
    objective: Objective
    quality: str
    L: int | None
    density: float
    solves: int | None
    seconds: float | None
    strategy: str
    seed: int
    exact: bool

    @property
    def unit(self) -> float:
        return 1.0 / self.L if self.quality == "uniform" else 1.0

    def parameters(self) -> dict[str, Any]:
        out = {"k": self.k, "m": self.m, "n": self.n, "objective": self.objective.name,
               "quality": self.quality, "levels": self.L, "density": self.density,
               "solves": self.solves, "seconds": self.seconds, "strategy": self.strategy}
        if self.exact:
            out["exact"] = True
        return out


def _spec(k, m, n, *, objective, quality, levels, density, solves, seconds, strategy, rng,
          solvers, exact) -> _Spec:
    k, m, n = (check_int(f, v, minimum=1) for f, v in (("k", k), ("m", m), ("n", n)))
    if isinstance(rng, bool) or not isinstance(rng, int) or rng < 0:
        raise InvalidArgumentError("rng", rng, "the search takes an integer seed >= 0")
    if solves is not None:
        solves = check_int("solves", solves, minimum=1)
    if seconds is not None:
        seconds = check_positive("seconds", seconds)
    obj = parse_objective(objective, solvers)
    if exact:

        check_exact_objective(obj)
        if solvers:
            raise InvalidArgumentError("solvers", sorted(solvers), "the exact search models mgc's "
                                       "own methods; extra solvers need the sampling search")
        if k * m > 16:
            raise InvalidArgumentError("sizes", f"{k}x{m}x{n}", "the exact search takes k * m <= 16")
        L = None if levels is None else check_int("levels", levels, minimum=1)
        if solves is None and seconds is None:
            solves = DEFAULT_EXACT_SOLVES
        return _Spec(k, m, n, obj, "real", L, 0.0, solves, seconds, "exact", int(rng), True)
    check_choice("quality", quality, QUALITY_MODELS)
    L = QUALITY_MODELS[quality] if levels is None else check_int("levels", levels, minimum=1)
    if quality == "unweighted" and L != 1:
        raise InvalidArgumentError("levels", levels, "unweighted qualities have 1 level")
    density = check_probability("density", density)
    check_choice("strategy", strategy, STRATEGIES)
    if solves is None and seconds is None:
        solves = DEFAULT_SOLVES
    return _Spec(k, m, n, obj, quality, L, density, solves, seconds, strategy, int(rng), False)


def _progress_callback(progress, total: int | None, desc: str):
    """``(tick(done, best), close())`` for ``progress`` (True: a tqdm bar on stderr)."""
    if progress is True:
        import sys

        from tqdm import tqdm

        bar = tqdm(total=total, desc=desc, unit="solve", file=sys.stderr, disable=None,
                   leave=False, dynamic_ncols=True)
        last = [0]

        def tick(done: int, best: float) -> None:
            bar.update(done - last[0])
            last[0] = done
            bar.set_postfix_str(f"worst {best:.4f}", refresh=False)

        return tick, bar.close
    if callable(progress):
        return progress, lambda: None
    return (lambda done, best: None), (lambda: None)


# ---------------------------------------------------------------------- step 2 (sampling)
def _run_strategies(spec: _Spec, solvers, tick, hypothesis_targeted: bool, ev: Evaluator):
    """Each strategy with its share of the budget: ``{name: (levels, ratio, extra)}``."""

    strategies = ("anneal", "hypothesis") if spec.strategy == "both" else (spec.strategy,)
    found: dict[str, tuple[Levels | None, float, dict[str, Any]]] = {}
    offset = 0
    for s in strategies:
        share_solves = None if spec.solves is None else max(1, spec.solves // len(strategies))
        share_seconds = None if spec.seconds is None else spec.seconds / len(strategies)
        sub = Evaluator(spec.objective, spec.unit, solvers)  # each strategy on its own
        budget = Budget(share_solves, share_seconds)

        def step(best: float, _sub=sub, _offset=offset) -> None:
            tick(_offset + _sub.solves + _sub.hits, best)

        ts = time.perf_counter()
        args = (spec.k, spec.m, spec.n, spec.L, spec.density, sub, budget, spec.seed, step)
        if s == "anneal":
            lv, r = anneal(*args)
            extra: dict[str, Any] = {}
        else:
            lv, r, hyp_shrunk = hypothesis_search(*args, shrink_evaluations=1000,
                                                  targeted=hypothesis_targeted)
            extra = {"hypothesis_shrunk": hyp_shrunk}
        extra.update({"solves": sub.solves, "evaluations": sub.evaluations,
                      "seconds": time.perf_counter() - ts, "found_ratio": None if lv is None else r,
                      "found_sizes": None if lv is None else level_sizes(lv)})
        offset += sub.solves + sub.hits
        ev.absorb(sub)
        found[s] = (lv, r, extra)
    return found


def _worst_of(found) -> tuple[Levels | None, float]:
    """The worst ratio over the strategies (the smaller instance on a tie)."""
    worst_lv, worst_r = None, math.inf
    for lv, r, _ in found.values():
        if lv is not None and (r < worst_r - RATIO_TOL or (abs(r - worst_r) <= RATIO_TOL
                                                          and size_key(lv) < size_key(worst_lv))):
            worst_lv, worst_r = lv, r
    return worst_lv, worst_r


# ---------------------------------------------------------------------- steps 3-5
def _meta(spec: _Spec, ratio: float, ver: Verified, inst: Instance, solvers,
          extra: Mapping[str, Any] | None = None) -> dict[str, Any]:
    # ``known`` follows the library's convention (greedy, opt, lp, as the adversarial
    # families record them), plus the value of the method searched against.
    known = known_values(inst)
    known["opt"] = ver.opt
    obj = spec.objective
    for term, value in ((obj.numerator, ver.numerator), (obj.denominator, ver.denominator)):
        if term != "opt" and not (solvers and term in solvers):
            known[term] = value
    meta = {"generator": "counterexample-search", "generator_version": 1,
            "parameters": spec.parameters(), "seed": spec.seed, "objective": obj.name,
            "ratio": ratio, "known": known, "oracles": ver.oracles}
    meta.update(extra or {})
    return meta


def _name(spec: _Spec, suffix: str = "") -> str:
    tag = spec.objective.name.replace("/", "-")
    quality = f"exact-l{spec.L}" if spec.exact and spec.L is not None else \
        ("exact" if spec.exact else spec.quality)
    return f"{tag}-{quality}-k{spec.k}m{spec.m}n{spec.n}{suffix}"


def _shrink_and_verify(spec: _Spec, levels: Levels, ver: Verified, solvers, unit: float,
                       ev: Evaluator, max_evaluations: int) -> tuple[Levels, Verified]:
    shrink_ev = Evaluator(spec.objective, unit, solvers)
    final_lv, _ = shrink(levels, shrink_ev, ver.ratio, max_evaluations=max_evaluations)
    ev.solves += shrink_ev.solves
    final_ver = verify_ratio(levels_to_instance(final_lv, unit), spec.objective, solvers)
    if final_ver.ratio > ver.ratio + RATIO_TOL:  # cannot happen: shrink only keeps <= ratio
        raise SolverError(f"shrinking raised the ratio from {ver.ratio} to {final_ver.ratio}")
    return final_lv, final_ver


def _check_guarantee(report: SearchReport, spec: _Spec, opt: float) -> None:
    g = spec.objective.guarantee(max(report.instance.n_robots, report.shrunk.n_robots))
    if g is None:
        return
    guarantee, source = g
    report.guarantee, report.guarantee_source = guarantee, source
    # the greedy bound carries the tie slack k * tau of mgc.solvers.greedy
    slack = RATIO_TOL + (spec.k * 1e-10 * report.instance.total_weight / max(opt, 1e-300)
                         if spec.objective.denominator == "opt" else 0.0)
    worst = min(report.ratio, report.shrunk_ratio)
    if worst < guarantee - slack:
        report.violation = (f"{spec.objective.name} = {worst:.12g} < {guarantee:.12g} ({source}): "
                            "a solver bug")


def _finish(report: SearchReport, spec: _Spec, worst_lv: Levels, unit: float, worst_r: float | None,
            solvers, ev: Evaluator, shrink_result: bool, shrink_evaluations: int,
            extra_meta: Mapping[str, Any] | None = None) -> None:
    """Steps 3-5 on the worst levels found."""
    worst_inst = levels_to_instance(worst_lv, unit)
    ver = verify_ratio(worst_inst, spec.objective, solvers)
    if worst_r is not None and abs(ver.ratio - worst_r) > 1e-7:
        raise SolverError(f"the search saw ratio {worst_r} but verification gives {ver.ratio}")
    report.instance = levels_to_instance(worst_lv, unit, name=_name(spec, "-found"),
                                         meta=_meta(spec, ver.ratio, ver, worst_inst, solvers, extra_meta))
    report.ratio = ver.ratio
    final_lv, final_ver = worst_lv, ver
    if shrink_result:
        final_lv, final_ver = _shrink_and_verify(spec, worst_lv, ver, solvers, unit, ev,
                                                 shrink_evaluations)
    final_inst = levels_to_instance(final_lv, unit)
    report.shrunk = levels_to_instance(final_lv, unit, name=_name(spec),
                                       meta=_meta(spec, final_ver.ratio, final_ver, final_inst,
                                                  solvers, extra_meta))
    report.shrunk_ratio = final_ver.ratio
    report.verified = {"opt": final_ver.opt, "numerator": final_ver.numerator,
                       "denominator": final_ver.denominator, "oracles": final_ver.oracles}
    _check_guarantee(report, spec, final_ver.opt)


def _empty_report(spec: _Spec, by_strategy: dict[str, dict[str, Any]], ev: Evaluator) -> SearchReport:
    return SearchReport(sizes=(spec.k, spec.m, spec.n), objective=spec.objective.name,
                        quality=spec.quality, levels=spec.L, strategy=spec.strategy,
                        seed=spec.seed, ratio=None, instance=None, shrunk=None,
                        shrunk_ratio=None, verified=None, solves=ev.solves,
                        evaluations=ev.evaluations, seconds=0.0, guarantee=None,
                        guarantee_source=None, violation=None, by_strategy=by_strategy)


# ---------------------------------------------------------------------- step 2 (exact)
def _exact(spec: _Spec, tick, shrink_result: bool, max_structures: int | None) -> SearchReport:

    t0 = time.perf_counter()
    ev = Evaluator(spec.objective, 1.0, None)
    found = exact_worst_instance(spec.objective, spec.k, spec.m, spec.n, levels=spec.L,
                                 solves=spec.solves, seconds=spec.seconds, rng=spec.seed,
                                 max_structures=max_structures, progress=tick)
    report = _empty_report(spec, {"exact": {"lp_solves": found.outcome.lp_solves,
                                            "structures": found.outcome.structures,
                                            "seconds": found.outcome.seconds}}, ev)
    report.exact = found.summary()
    if found.instance is None:  # no structure does worse than 1: the trivial instance
        report.seconds = time.perf_counter() - t0
        return report
    levels = instance_to_levels(found.instance, 1.0) if found.integral else None
    if levels is None:  # weights that are not small rationals: keep the instance as it is
        v, inst = found.verified, found.instance
        meta = _meta(spec, v.ratio, v, inst, None, {"exact": found.meta()})
        report.instance = report.shrunk = Instance.from_csr(
            inst.indptr, inst.indices, inst.data, inst.offsets, inst.n_targets,
            name=_name(spec), meta=meta)
        report.ratio = report.shrunk_ratio = v.ratio
        report.verified = {"opt": v.opt, "numerator": v.numerator, "denominator": v.denominator,
                           "oracles": v.oracles}
        _check_guarantee(report, spec, v.opt)
    else:
        _finish(report, spec, levels, 1.0, found.verified.ratio, None, ev, shrink_result,
                _EXACT_SHRINK_EVALUATIONS, extra_meta={"exact": found.meta()})
    report.solves = ev.solves
    report.evaluations = ev.evaluations
    report.seconds = time.perf_counter() - t0
    return report


# ---------------------------------------------------------------------- the entry point
def search(k: int, m: int, n: int, *, objective: str = "greedy/opt", quality: str = "integer",
           levels: int | None = None, density: float = 0.3, solves: int | None = None,
           seconds: float | None = None, strategy: str = "anneal", rng: Any = 0,
           shrink_result: bool = True, progress: Callable[[int, float], None] | bool | None = None,
           solvers: Mapping[str, Callable] | None = None, hypothesis_targeted: bool = False,
           exact: bool = False, max_structures: int | None = None) -> SearchReport:
    """Search for the instance with at most (k, m, n) that minimises ``objective``.

    Parameters
    ----------
    k, m, n : int >= 1
        Most robots, trajectories per robot and targets.
    objective : str
        ``"greedy/opt"``, ``"opt/lp"``, ``"METHOD/opt"``... (:mod:`mgc.search.objective`).
    quality : {"unweighted", "integer", "uniform"}
        The sampling search's quality model (:mod:`mgc.search.levels`); ignored with
        ``exact`` (the exact adversary chooses real weights).
    levels : int, optional
        Sampling: quality levels (default from the quality model). Exact: the most distinct
        positive qualities per target (1: weighted set systems; default None: any).
    density : float in [0, 1]
        Share of non-zero entries in random starts (sampling).
    solves, seconds : budget
        Sampling: solver calls (oracle included; an instance seen before counts as one),
        default 2000. Exact: LP solves, default 20000. Shrinking has its own bounded budget.
    strategy : {"anneal", "hypothesis", "both"}
        The sampling strategy (ignored with ``exact``).
    rng : int
        The seed.
    progress : callable(done, best ratio), True or None
        True shows a tqdm bar on stderr.
    solvers : mapping name -> f(instance) -> Result, optional
        Extra methods the objective may name (used by the tests to plant a bug; sampling only).
    hypothesis_targeted : bool
        Add hypothesis' targeted phase (``target(-ratio)``, hill climbing). Off by default:
        on these small search spaces it spends most of its time proposing duplicates
        (benchmarks/bench_search.py).
    exact : bool
        The exact adversary (:mod:`mgc.search.exact`): structures enumerated (small sizes) or
        annealed, the worst weights of each by LP; ``report.exact`` says what is proven.
    max_structures : int, optional
        Exact: enumerate a size exhaustively when it has at most this many structures.

    Returns
    -------
    SearchReport
        ``ratio`` is the verified ratio of the worst instance found, ``shrunk_ratio`` that of
        its shrunk form (<= ratio); ``violation`` is set when a ratio is below the proven
        guarantee (a solver bug).
    """
    spec = _spec(k, m, n, objective=objective, quality=quality, levels=levels, density=density,
                 solves=solves, seconds=seconds, strategy=strategy, rng=rng, solvers=solvers,
                 exact=exact)
    tick, close = _progress_callback(progress, spec.solves, f"{spec.objective.name} {k}x{m}x{n}")
    try:
        if spec.exact:
            return _exact(spec, tick, shrink_result, max_structures)
        t0 = time.perf_counter()
        ev = Evaluator(spec.objective, spec.unit, solvers)
        found = _run_strategies(spec, solvers, tick, hypothesis_targeted, ev)
    finally:
        close()
    report = _empty_report(spec, {s: extra for s, (_, _, extra) in found.items()}, ev)
    worst_lv, worst_r = _worst_of(found)
    if worst_lv is not None:
        _finish(report, spec, worst_lv, spec.unit, worst_r, solvers, ev, shrink_result, 20_000)
    report.solves = ev.solves
    report.seconds = time.perf_counter() - t0
    return report


def search_task(params: Mapping[str, Any], time_limit: float | None = None) -> dict[str, Any]:
    """The study task ``"search"``: ``search(**params).to_dict()`` (for the runner).

    ``params`` holds ``k``, ``m``, ``n`` and any keyword of :func:`search` that is JSON
    (objective, quality, levels, density, solves, seconds, strategy, rng, exact). A job time
    limit becomes the seconds budget when none is given.
    """
    params = dict(params)
    if time_limit is not None and params.get("seconds") is None and params.get("solves") is None:
        params["seconds"] = time_limit
    k, m, n = params.pop("k"), params.pop("m"), params.pop("n")
    return search(k, m, n, **params).to_dict()


def check_search(params: Mapping[str, Any], record: Mapping[str, Any], certificate: Any = None,
                 *, authentic: bool = False) -> str | None:
    """Why a stored ``"search"`` ``record`` does not hold for its ``params`` (None: it holds):
    the check of :mod:`mgc.studies.checks` for the search task.

    The record must be of the search asked for (sizes, objective), its ratios in [0, 1] with
    the shrunk one at most the found one, its instances within the sizes; then both ratios are
    proven again as the search proved them (:func:`mgc.search.verify_ratio`: the ILP and, on
    small instances, brute force). What no check can prove cheaply -- an exact search's
    infimum and its proof by exhaustion -- is taken only from an authentic row.
    """
    sizes = [params.get("k"), params.get("m"), params.get("n")]
    if list(record.get("sizes") or []) != sizes:
        return f"the record is of sizes {record.get('sizes')!r}, the job of {sizes!r}"
    if params.get("objective") is not None and record.get("objective") != params["objective"]:
        return f"the record is of objective {record.get('objective')!r}"
    for name in ("ratio", "shrunk_ratio"):
        value = record.get(name)
        if value is not None and (isinstance(value, bool) or not isinstance(value, (int, float))
                                  or not 0.0 <= value <= 1.0 + RATIO_TOL):
            return f"{name} {value!r} is not a ratio in [0, 1]"
    ratio_, shrunk = record.get("ratio"), record.get("shrunk_ratio")
    if ratio_ is not None and shrunk is not None and shrunk > ratio_ + RATIO_TOL:
        return f"the shrunk ratio {shrunk!r} exceeds the ratio found {ratio_!r}"
    for doc_key, value in (("instance", ratio_), ("shrunk", shrunk)):
        doc = record.get(doc_key)
        if doc is None:
            if value is not None:
                return f"a {doc_key.replace('shrunk', 'shrunk ')} ratio without its instance"
            continue
        try:
            inst = from_document(doc)
            if inst.n_robots > sizes[0] or int(inst.trajectory_counts.max()) > sizes[1] \
                    or inst.n_targets > sizes[2]:
                return f"the {doc_key} instance is larger than the sizes {sizes!r}"
            proven = verify_ratio(inst, record["objective"]).ratio
        except MGCError as exc:
            return f"the {doc_key} instance cannot be verified: {exc}"
        if value is None or abs(proven - value) > RATIO_TOL * max(1.0, abs(proven)):
            return f"the {doc_key} instance's ratio is {proven!r}, the record says {value!r}"
    robots = [from_document(record[d]).n_robots for d in ("instance", "shrunk") if record.get(d)]
    if robots and ratio_ is not None and shrunk is not None:
        g = parse_objective(record["objective"]).guarantee(max(robots))
        worst = min(ratio_, shrunk)
        if g is not None and record.get("guarantee") != g[0]:
            return f"the record's guarantee {record.get('guarantee')!r} is not the method's {g[0]!r}"
        if g is not None and (record.get("violation") is None) != (
                worst >= g[0] - tolerances.GUARANTEE_CHECK):
            return f"the record's violation {record.get('violation')!r} does not fit its ratios"
    if record.get("exact") and not authentic:
        return "an exact search's infimum and proof cannot be checked cheaply and the row is " \
               "not authenticated (edited, or from another store)"
    return None


search_task.check = check_search  # type: ignore[attr-defined]

