"""The exact ILP: HiGHS after LP-guided reductions, and the same model through cvxpy.

``ilp``
    Races (:mod:`mgc.solvers.portfolio`) plain HiGHS on the plain assignment model against
    a pipeline that solves a :mod:`~mgc.solvers.formulation` with HiGHS in named steps over
    one state (:class:`_Run`); the first to prove its answer stops the other:

    1. :func:`_greedy_seed` -- greedy's assignment is the first incumbent and its bound the
       first proven upper bound; robots with equal candidate sets are detected
       (:class:`~mgc.solvers.reductions.Aggregation`): when some are interchangeable, the
       LP steps are skipped and the final MIP is the aggregated (MCLP) model, without the
       p! relabellings of each solution and without dominated rows;
    2. :func:`_lp_bound` -- the LP relaxation (:mod:`mgc.solvers.lp`): a certified bound
       B(w), its duals w and the fractional s;
    3. :func:`_support_incumbent` -- the MIP restricted to the LP's support (usually tiny,
       HiGHS's primal heuristics off: :data:`SEEDED_MIP_OPTIONS`), for a strong incumbent;
    4. :func:`_local_search_incumbent` -- local search from the incumbent and, when the LP
       has at least :data:`LP_ROUND_FROM_COLUMNS` columns, :func:`_lp_round_incumbent`
       (lp-round from the LP's s, then local search from it): where MIPs are expensive a
       stronger incumbent fixes more candidates;
    5. :func:`_lagrangian_fixing` -- candidate c of robot j is removed when
       ``B(w) - (max_x gain_j(x | w) - gain(c | w))`` is below the incumbent, since every
       assignment using c is then worth less; dominated candidates go too;
    6. :func:`_final_mip` -- the MIP over what is left, seeded with the incumbent (HiGHS's
       primal heuristics off: :data:`SEEDED_MIP_OPTIONS`; its presolve off:
       :data:`FINAL_MIP_OPTIONS`), unless the incumbent already
       meets the bound; when what is left splits into independent components, one MIP per
       component, and none for a component its share of B(w) already closes
       (:func:`_component_mips`); under a time limit it gets
       the time left less a reserve for the next step (:func:`_mip_share`), and
    7. :func:`_rest_of_best` -- if it stopped short, the rest of ``best``'s incumbents (the
       non-oblivious search, lp-round from the LP's s and local search from it) in the time
       it left, so a time-limited ``ilp`` is never below ``best``;
    8. :func:`_assemble` -- the :class:`~mgc.Result`.

    Each step runs only while the gap is open. The formulation is chosen by structure
    (:func:`choose_formulation`: the one with fewer nonzeros). Every choice above was
    measured on families it was not designed on (``benchmarks/bench_exact_families.py``,
    ``benchmarks/results/exact_families.md``).

    Restricted instances are :class:`Restriction` objects that map assignments to the
    restricted instance and back themselves (cvxpy's ``Reduction.apply`` / ``invert`` is the
    model). Status ``optimal`` means proven to a relative gap ``(bound - objective) /
    max(|objective|, |bound|) <= 1e-9``; at a limit the result is ``feasible`` with the
    incumbent (never worse than greedy's), the best bound and the limit named; a backend
    that finishes without closing the gap (a numerical disagreement) gives ``approximate``
    and says so.
``ilp-cvxpy``
    The whole model through cvxpy (HiGHS), no reductions and no MIP start: an independent
    path to the same optimum.

Bounds and what proves them
---------------------------
The bound reported is the smallest of those collected, and ``stats["bound_from"]`` names it:

``greedy``
    greedy's bound: B(w) at a greedy prefix or 2 f(G), rigorous (:mod:`mgc.solvers.greedy`);
``lp``
    B(w) at the LP duals, evaluated exactly and rounded up by :func:`mgc.dual_bound`:
    rigorous whatever the LP solver's tolerances (the certificate w is carried);
``lp-components``
    the sum over independent components of each one's share of B(w) (its targets' w and
    its robots' best gains over the candidates left), plus the rounding slack, or the best
    bound of a fixed candidate if larger (:func:`_component_mips`): as rigorous as B(w);
    it becomes ``branch-and-bound`` when some component's MIP bound entered the sum;
``branch-and-bound``
    HiGHS's MIP dual bound plus the gaps HiGHS stops at (it prunes a node whose bound is
    within them of the incumbent, so its own dual bound can fall short of OPT by that
    much), mapped back from the normalised model and rounded up
    (:func:`~mgc.solvers.highs.mip_bound`). It is proven *to HiGHS's tolerances*: it is
    the best LP bound of the open nodes, each LP solved to a dual feasibility tolerance
    delta = 1e-7 on the normalised costs, so the rigorous worst-case slack is delta per
    column (delta * n_vars * M, about 1e-3 M for 10,000 columns), far above the 1e-9 gap;
    closing it needs exact rational arithmetic in the tree (Cook, Koch, Steffy and Wolter,
    "A hybrid branch-and-bound approach for exact rational mixed-integer programming",
    Math. Prog. Comp. 5 (2013), doi:10.1007/s12532-013-0055-6), which HiGHS does not do.
    So mgc does not pretend: ``stats["bound_certified"]`` is False for such a bound, and
    ``mgc verify`` proves an optimum resting on it only by an exact re-solve it runs
    itself with another formulation (:mod:`mgc.verify`). A dual bound *below the value of a
    feasible assignment* by more than 1e-9 relative to the data is a solver failure: the
    MIP is solved again with tighter tolerances, and a bound still wrong is discarded
    (the message says so and the certified bounds remain) -- never silently clamped.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np

from mgc import tolerances
from mgc.instance import Instance
from mgc.objective import (UNIT_ROUNDOFF, coverage, evaluate, marginal_gains, robot_best_gains,
                           value_of_coverage, value_upper)
from mgc.result import OPTIMALITY_TOLERANCE, Result, Status, relative_gap
from mgc.solvers.formulation import KINDS, Formulation, build, model_nonzeros
from mgc.errors import SolverError
from mgc.solvers._deadline import abandoned_threads
from mgc.solvers._prepare import combine, cvxpy, greedy_kernel, highs
from mgc.solvers._progress import Progress
from mgc.solvers.greedy import greedy
from mgc.solvers.best import local_search_step, lp_round_step, non_oblivious_step
from mgc.solvers.highs import BackendAnswer, cancelled, check_options
from mgc.solvers.lp import backend, choose_lp_options, relaxation, setup_seconds
from mgc.solvers.portfolio import prepare as prepare_race
from mgc.solvers.portfolio import race as race_plain
from mgc.solvers.reductions import Aggregation, outline, split, undominated
from mgc.solvers.reductions import components as find_components
from mgc.solvers.registry import Guarantee, Method, one
from mgc.validation import check_choice

__all__ = ["ilp", "ilp_cvxpy", "Restriction", "GUARANTEE"]

#: The formulation an ILP solve uses (see :mod:`mgc.solvers.formulation`); ``"auto"``
#: picks by structure (:func:`choose_formulation`).
FormulationKind = Literal["auto", "assignment", "threshold"]

#: The formulation choices (``"auto"``: :func:`choose_formulation`).
FORMULATIONS = ("auto", *KINDS)

#: HiGHS options of a MIP seeded with the incumbent and of the support MIP (unless
#: ``heuristics=True``): its primal heuristics off, since the incumbent is already local
#: search's and the support MIP's best; branch and bound still finds any better solution.
#: The sub-MIP heuristics (RINS, RENS, root reduced cost) run even at effort 0, so they are
#: switched off by name. The support MIP is solved to optimality either way, so its
#: incumbent does not change. Measured per family in
#: ``benchmarks/results/exact_families.md`` (the ``heuristics`` column: both MIPs with the
#: heuristics back on).
SEEDED_MIP_OPTIONS: dict[str, Any] = {"mip_heuristic_effort": 0.0,
                                      "mip_heuristic_run_feasibility_jump": False,
                                      "mip_heuristic_run_rins": False,
                                      "mip_heuristic_run_rens": False,
                                      "mip_heuristic_run_root_reduced_cost": False}

#: HiGHS options of the final MIP (and of each component's), under the caller's: presolve
#: off. The model is already reduced (fixing, dominance, single-robot targets folded into
#: the costs), and with presolve on HiGHS restarts its root several times after its own
#: reduced-cost fixing, each restart presolving and re-solving the root LP again. Measured
#: per family in ``benchmarks/results/exact_families.md`` (the ``presolve`` column: HiGHS's
#: presolve back on).
FINAL_MIP_OPTIONS: dict[str, Any] = {"presolve": "off"}

#: An LP value above this counts as "in the LP's support" for the support MIP.
SUPPORT_THRESHOLD = 1e-6


@dataclass(frozen=True)
class Restriction:
    """An instance with some candidates removed, which maps assignments back by itself.

    :meth:`apply` builds it from a keep mask (through :meth:`mgc.Instance.restrict`);
    :meth:`invert` maps an assignment of the restricted :attr:`instance` to the original's
    trajectory indices, :meth:`forward` an assignment of the original (whose trajectories
    are kept) to the restricted one. :meth:`identity` removes nothing.
    """

    original: Instance
    instance: Instance
    kept: tuple[np.ndarray, ...] | None = None

    @classmethod
    def identity(cls, instance: Instance) -> "Restriction":
        return cls(instance, instance, None)

    @classmethod
    def apply(cls, instance: Instance, keep: np.ndarray) -> "Restriction":
        sub, kept = instance.restrict(keep)
        return cls(instance, sub, tuple(kept))

    def invert(self, assignment: Any) -> np.ndarray:
        """The original trajectory index of each robot's trajectory in ``assignment``."""
        a = np.asarray(assignment, dtype=np.int64)
        if self.kept is None:
            return a
        return np.array([self.kept[j][a[j]] for j in range(a.size)], dtype=np.int64)

    def forward(self, assignment: Any) -> np.ndarray:
        """The restricted index of each robot's (kept) original trajectory."""
        a = np.asarray(assignment, dtype=np.int64)
        if self.kept is None:
            return a
        return np.array([int(np.flatnonzero(self.kept[j] == a[j])[0]) for j in range(a.size)],
                        dtype=np.int64)


@dataclass
class _MipAnswer:
    """One MIP solve: the backend's answer, the model, and its assignment (original indices)."""

    answer: BackendAnswer
    form: Formulation
    assignment: np.ndarray | None
    notes: list[str]


#: Below this many seconds left, a time-limited pipeline skips its remaining backend steps.
MIN_STEP_SECONDS = 0.01

#: LP columns from which lp-round (and local search from it) runs before the final MIP,
#: for an incumbent that fixes more candidates (below it, lp-round runs only after a
#: time-limited MIP that stops short: :func:`_rest_of_best`).
#: Its cost is a derandomisation, linear in the instance, which on small instances costs
#: as much as the MIP it could shorten; on large LPs its incumbent can fix many more
#: candidates (dense-paper k50: 240 kept instead of 267).
LP_ROUND_FROM_COLUMNS = 5000

#: Under a time limit the final MIP gets the time left less a reserve for ``best``'s
#: remaining incumbents should it stop short (:func:`_rest_of_best`): this many times the
#: seconds the searches run before it took (greedy, local search, lp-round: the rest costs
#: about as much), at least :data:`MIN_STEP_SECONDS`, at most :data:`MAX_REST_SHARE` of the
#: time left (:func:`_mip_share`).
REST_RESERVE_FACTOR = 5.0
MAX_REST_SHARE = 0.2

#: Tolerances of the second MIP solve when the first one's dual bound contradicts a feasible
#: assignment (see :func:`_final_mip`).
TIGHT_MIP_OPTIONS: dict[str, Any] = {
    "mip_feasibility_tolerance": tolerances.HIGHS_TIGHT_FEASIBILITY,
    "primal_feasibility_tolerance": tolerances.HIGHS_TIGHT_FEASIBILITY,
    "dual_feasibility_tolerance": tolerances.HIGHS_TIGHT_FEASIBILITY,
    "mip_rel_gap": tolerances.HIGHS_MIP_GAP,
}


def _rounding_slack(instance: Instance, value: float) -> float:
    """A bound on the rounding error of a value of B(w) or of a gain computed in float64 from
    this instance's data: each is a sum of at most ``nnz + n + k`` nonnegative terms, each
    with one rounding, so the error is below ``2 (nnz + n + k) u |value|`` (u = 2^-53)."""
    terms = instance.nnz + instance.n_targets + instance.n_robots + 2
    return 2.0 * terms * UNIT_ROUNDOFF * abs(value)


@dataclass
class _Run:
    """The state the pipeline's steps share."""

    instance: Instance
    backend: str
    formulation: str
    options: dict[str, Any] | None
    time_limit: float | None
    t0: float = field(default_factory=time.perf_counter)
    seed: Result | None = None
    best: np.ndarray | None = None
    best_value: float = -np.inf
    upper: dict[str, float] = field(default_factory=dict)   # proven upper bounds on OPT
    phases: dict[str, Any] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)
    lp: Result | None = None
    work: Restriction | None = None                      # what the final MIP solves
    excluded_bound: float = -np.inf                      # best bound of a removed candidate
    mip: _MipAnswer | None = None
    aggregation: Aggregation | None = None               # interchangeable robots merged
    heuristics: bool = True                              # HiGHS's primal heuristics when seeded
    incumbents: dict[str, float] = field(default_factory=dict)  # heuristic -> its value
    out_of_time: bool = False                            # a step was skipped for time

    def remaining(self, share: float = 1.0) -> float | None:
        """``share`` of the seconds left (None without a limit; may be <= 0)."""
        if self.time_limit is None:
            return None
        return share * (self.time_limit - (time.perf_counter() - self.t0))

    def has_time(self, instance: Instance | None = None, share: float = 1.0) -> bool:
        """Is there time for another backend step (building a model of ``instance``, if
        given, included)? Records it when there is not."""
        if cancelled():  # the race's other side proved the optimum (mgc.solvers.portfolio)
            self.out_of_time = True
            return False
        left = self.remaining(share)
        need = MIN_STEP_SECONDS
        if instance is not None:
            # A backend abandoned at its limit still runs (until its next check): the build
            # then shares the processor with it.
            need += setup_seconds(instance) * (2.0 if abandoned_threads() else 1.0)
        if left is not None and left < need:
            self.out_of_time = True
            return False
        return True

    def offer(self, assignment: np.ndarray | None, source: str | None = None) -> None:
        """Keep ``assignment`` (original indices) if it beats the incumbent."""
        if assignment is None:
            return
        v = evaluate(self.instance, assignment)
        if source is not None:
            self.incumbents[source] = v
        if v > self.best_value:
            self.best, self.best_value = np.asarray(assignment, dtype=np.int64), v

    def bound(self) -> tuple[float, str]:
        """The smallest proven bound and where it comes from."""
        source = min(self.upper, key=self.upper.__getitem__)
        return self.upper[source], source

    def gap(self) -> float:
        return relative_gap(self.best_value, self.bound()[0])  # type: ignore[return-value]


def _mip(run: _Run, restriction: Restriction, *, time_limit: float | None,
         start: np.ndarray | None, options: dict[str, Any] | None = None,
         final: bool = False, support: bool = False) -> _MipAnswer:
    """One MIP solve of ``restriction.instance``; ``start`` and the answer in original indices.

    ``options`` (HiGHS options) are applied over the run's own; ``final`` (the final MIP or a
    component's) puts :data:`FINAL_MIP_OPTIONS` under both. A MIP seeded with ``start`` and
    the ``support`` MIP run without HiGHS's primal heuristics (:data:`SEEDED_MIP_OPTIONS`)
    unless the run keeps them.
    """
    t0 = time.perf_counter()

    def left() -> float | None:  # of this solve's time_limit, counting the model's build
        return None if time_limit is None else max(1e-3, time_limit - (time.perf_counter() - t0))

    sub = restriction.instance
    agg = run.aggregation if restriction.kept is None else None
    model, multiplicity = (sub, None) if agg is None else (agg.instance, agg.multiplicity)
    kind = (choose_formulation(model, multiplicity=multiplicity) if run.formulation == "auto"
            else run.formulation)
    form = build(model, kind, multiplicity=multiplicity)
    run.phases["formulation"] = kind
    solve = backend(run.backend)
    merged = {**(run.options or {}), **(options or {})}
    if final:
        merged = {**FINAL_MIP_OPTIONS, **merged}  # the caller's options win
    if (start is not None or support) and not run.heuristics:
        merged = {**SEEDED_MIP_OPTIONS, **merged}  # the caller's options win
    kwargs: dict[str, Any] = {"integer": True, "time_limit": left(), "options": merged or None}
    if start is not None:
        kwargs["start"] = (form.point_from(sub, restriction.forward(start)) if agg is None
                           else _aggregated_point(form, agg, start))
    ans: BackendAnswer = solve(form, **kwargs)
    notes = []
    if start is not None and _inconsistent(form, ans):
        # Seen with HiGHS 1.16 on the threshold formulation: after a MIP start it can report
        # the optimum's objective with the start's column values. Solve again without it.
        kwargs.pop("start")
        used = ans.build_seconds + ans.solve_seconds
        kwargs["time_limit"] = left()
        ans = solve(form, **kwargs)
        ans.build_seconds += used
        notes.append("HiGHS returned values inconsistent with its objective after the MIP "
                     "start; solved again without it")
    assignment = None
    if ans.values is not None:
        if agg is None:
            assignment = restriction.invert(form.assignment_from(sub, ans.values))
        else:
            assignment = agg.expand(ans.values[: form.n_s] > 0.5)
    return _MipAnswer(ans, form, assignment, notes)


def choose_formulation(instance: Instance, *, multiplicity: np.ndarray | None = None) -> str:
    """The formulation ``"auto"`` uses: the one with fewer nonzeros (ties: assignment).

    Both have the same LP relaxation (:mod:`mgc.solvers.formulation`), so the smaller
    model is the cheaper one to solve: the threshold model wins where targets have few
    distinct qualities (binary coverage: it is the textbook MCLP model), the assignment
    model where qualities are continuous (a target's levels then grow quadratically).
    Measured per family in ``benchmarks/results/exact_families.md``.
    """
    a = model_nonzeros(instance, "assignment", multiplicity=multiplicity)
    t = model_nonzeros(instance, "threshold", multiplicity=multiplicity)
    return "threshold" if t < a else "assignment"


def _aggregated_point(form: Formulation, agg: Aggregation, assignment: np.ndarray) -> np.ndarray:
    """The aggregated model's point of an original assignment (duplicate rows replaced)."""
    return form.point_of_candidates(agg.instance, np.flatnonzero(agg.rows_of(assignment)))


def _inconsistent(form: Formulation, ans: BackendAnswer) -> bool:
    """Do the solver's column values disagree with the objective it reports?"""
    if ans.values is None or ans.objective is None:
        return False
    return (abs(float(form.cost @ ans.values) - ans.objective)
            > tolerances.VALUE_EQUAL * max(abs(ans.objective), form.scale))


# ---------------------------------------------------------------------------- the steps
def _greedy_seed(run: _Run) -> None:
    """Greedy's assignment is the first incumbent, its bound the first upper bound."""
    run.seed = greedy(run.instance)
    run.best, run.best_value = np.asarray(run.seed.assignment), run.seed.objective
    run.upper["greedy"] = run.seed.bound
    run.phases["greedy_seconds"] = run.seed.seconds


def _share(run: _Run, share: float) -> float | None:
    """A heuristic's time limit: ``share`` of the time left, at least 1 ms (None: no limit)."""
    left = run.remaining(share)
    return None if left is None else max(1e-3, left)


def _local_search_incumbent(run: _Run) -> None:
    """Swap local search from the incumbent (``best``'s first step), for a stronger start."""
    if not run.has_time():
        return
    t1 = time.perf_counter()
    found = local_search_step(run.instance, [int(a) for a in run.best], _share(run, 0.1))
    run.offer(np.asarray(found.assignment), "local-search")
    run.phases["local_search_seconds"] = time.perf_counter() - t1


def _non_oblivious_incumbent(run: _Run, share: float = 0.1) -> None:
    """The non-oblivious (Filmus-Ward) local search from greedy, polished on f (``best``'s),
    with ``share`` of the time left."""
    assert run.seed is not None
    if not run.has_time():
        return
    t1 = time.perf_counter()
    found = non_oblivious_step(run.instance, run.seed, _share(run, share))
    run.offer(np.asarray(found.assignment), "non-oblivious-local-search+polish")
    run.phases["non_oblivious_seconds"] = time.perf_counter() - t1


def _lp_round_incumbent(run: _Run, share: float = 0.1) -> None:
    """``lp-round`` on the LP already solved (conditional expectations from its s), then
    local search from it (``share`` of the time left): the rest of ``best``'s incumbents,
    without a second LP."""
    assert run.lp is not None
    if not run.has_time():
        return
    t1 = time.perf_counter()
    rounded = lp_round_step(run.instance, None, relaxation=run.lp)
    run.offer(np.asarray(rounded.assignment), "lp-round")
    found = local_search_step(run.instance, list(rounded.assignment), _share(run, share))
    run.offer(np.asarray(found.assignment), "local-search from lp-round")
    run.phases["lp_round_seconds"] = time.perf_counter() - t1


def _lp_bound(run: _Run) -> bool:
    """The LP relaxation with half the time left; True when it gave a certified bound."""
    if not run.has_time(run.instance, 0.5):
        return False
    left = run.remaining(0.5)
    run.lp = relaxation(run.instance, "highs", time_limit=left,
                        options=choose_lp_options(run.instance))
    run.phases["lp_seconds"] = run.lp.seconds
    if run.lp.bound is None:
        return False
    run.upper["lp"] = run.lp.bound
    return True


def _support_incumbent(run: _Run) -> None:
    """The MIP over the candidates in the LP's support, with a quarter of the time left."""
    assert run.lp is not None
    support = np.asarray(run.lp.stats["s"]) > SUPPORT_THRESHOLD
    if support.sum() >= run.instance.n_candidates:
        return
    restriction = Restriction.apply(run.instance, support)
    if not run.has_time(restriction.instance, 0.25):
        return
    t1 = time.perf_counter()
    found = _mip(run, restriction, time_limit=run.remaining(0.25), start=None, support=True)
    run.phases["support_mip_seconds"] = time.perf_counter() - t1
    run.phases["support_candidates"] = int(support.sum())
    run.offer(found.assignment)


def _lagrangian_fixing(run: _Run, dominance: bool = False) -> None:
    """Remove the candidates whose Lagrangian bound falls below the incumbent (and, with
    ``dominance``, the dominated ones: :func:`mgc.solvers.reductions.undominated`).

    Forcing candidate c on robot j costs at most ``max_x gain_j(x | w) - gain(c | w)`` of the
    bound B(w); a candidate whose bound falls below the incumbent is in no better assignment.
    A dominated candidate c (``q_c <= q_c'`` target by target, c' of the same robot) has
    ``gain(c | w) <= gain(c' | w)``, so its dominator survives the fixing whenever it does:
    some optimal assignment avoids both kinds of removed candidates, and only the fixed
    ones need their bound (``excluded_bound``) kept beside the MIP's.
    The comparison allows for the rounding of the float64 gains (:func:`_rounding_slack`),
    so a candidate is removed only when its exact bound is below the incumbent.
    """
    assert run.lp is not None and run.lp.bound is not None and run.best is not None
    inst = run.instance
    gains = marginal_gains(inst, run.lp.certificate)
    cand_bound = run.lp.bound - (robot_best_gains(inst, gains)[inst.robot_of] - gains)
    slack = _rounding_slack(inst, run.lp.bound)
    fixed = cand_bound + slack < run.best_value
    fixed[inst.candidates_of(run.best)] = False
    keep = ~fixed
    if dominance:
        undom = undominated(inst)
        run.phases["dominated_candidates"] = int((keep & ~undom).sum())
        keep &= undom
        keep[inst.candidates_of(run.best)] = True
    if fixed.any():
        run.excluded_bound = float(cand_bound[fixed].max()) + slack
    if (~keep).any():
        run.work = Restriction.apply(inst, keep)
    run.phases["kept_candidates"] = int(keep.sum())


def _mip_bound(run: _Run, mip: _MipAnswer) -> float | None:
    """The bound a finished or stopped MIP proves: its dual bound over the candidates it
    kept, or the best bound of a removed one (None: no bound)."""
    ans = mip.answer
    if ans.dual_bound is None:
        return None
    return max(ans.dual_bound, run.excluded_bound)


def _final_mip(run: _Run, warm_start: bool, by_component: bool = False,
               share: float = 1.0) -> None:
    """The MIP over the candidates left, seeded with the incumbent when the backend takes it.

    Its dual bound is HiGHS's (mapped back and rounded up by
    :func:`~mgc.solvers.highs.unscale_bound`): a bound on OPT to HiGHS's tolerances (see
    :func:`ilp`). It must not fall below the value of a feasible assignment: when it does by
    more than :data:`~mgc.result.OPTIMALITY_TOLERANCE` relative to the data, that is a
    solver failure -- the MIP is solved again with tighter tolerances
    (:data:`TIGHT_MIP_OPTIONS`), and if that bound is wrong too it is discarded (the result
    keeps the certified bounds and says so). A deficit within the tolerance is HiGHS's gap
    tolerance: the bound is raised to the incumbent and the deficit recorded.

    ``by_component``: when the candidates left fall into independent components (robots
    that share no target), each is its own MIP, and one whose incumbent already meets its
    share of B(w) needs none (:func:`_component_mips`). ``share``: of the time left.
    """
    if run.gap() <= OPTIMALITY_TOLERANCE:
        run.notes.append("the incumbent meets the LP bound: no branch and bound needed")
        return
    work = run.work or Restriction.identity(run.instance)
    if not run.has_time(work.instance):
        return
    start = run.best if warm_start and run.backend == "highs" else None
    if by_component and run.lp is not None and run.lp.certificate is not None \
            and run.aggregation is None:
        groups = find_components(work.instance)
        run.phases["mip_components"] = len(groups)
        if len(groups) > 1:
            _component_mips(run, work, groups, start is not None, share)
            return
    t1 = time.perf_counter()
    run.mip = _mip(run, work, time_limit=run.remaining(share), start=start, final=True)
    run.notes += run.mip.notes
    run.offer(run.mip.assignment)
    bound = _mip_bound(run, run.mip)
    tolerance = OPTIMALITY_TOLERANCE * max(abs(run.best_value), run.mip.form.scale)
    if bound is not None and bound < run.best_value - tolerance:
        first = bound
        run.phases["discarded_mip_bound"] = first
        retried = False
        if run.has_time(work.instance):
            retried = True
            again = _mip(run, work, time_limit=run.remaining(),
                         start=run.best if run.backend == "highs" else None,
                         options=TIGHT_MIP_OPTIONS, final=True)
            run.offer(again.assignment)
            bound = _mip_bound(run, again)
            if bound is not None and bound >= run.best_value - tolerance:
                run.mip = again
        if bound is None or bound < run.best_value - tolerance:
            run.notes.append(
                f"solver failure: the MIP dual bound {first:.17g} is below the value "
                f"{run.best_value:.17g} of a feasible assignment"
                + (" (also after a solve with tighter tolerances)" if retried else "")
                + "; discarded -- the bound reported is the certified one")
            run.phases["mip_bound_discarded"] = True
            bound = None
        else:
            run.notes.append(f"the MIP dual bound {first:.17g} was below a feasible value "
                             "beyond HiGHS's tolerance; solved again with tighter tolerances")
    run.phases["mip_seconds"] = time.perf_counter() - t1
    if bound is not None:
        if bound < run.best_value:
            run.phases["mip_bound_deficit"] = run.best_value - bound
            run.notes.append(f"the MIP dual bound is {run.best_value - bound:.3g} below the "
                             "incumbent, within HiGHS's tolerance: bound = the incumbent's "
                             "value, rounded up")
            bound = value_upper(run.instance, run.best_value)
        run.upper["branch-and-bound"] = bound


def _component_mips(run: _Run, work: Restriction, groups: list[np.ndarray],
                    warm_start: bool, share: float = 1.0) -> None:
    """One MIP per independent component of ``work.instance``, closed ones skipped.

    B(w) splits over components: with ``G_c = sum_{i in T_c} w_i + sum_{j in R_c} max_x
    gain_j(x | w)`` for component c (its targets T_c and robots R_c), the restricted
    instance's optimum is at most ``W_0 + sum_c min(G_c, MIP bound_c)`` (W_0 the w of the
    targets no candidate left covers), since the components' values add up. A component
    whose incumbent is within the tolerance of G_c is proven by the bound alone. The bound
    of the whole run is the max of that sum (plus the rounding slack of B(w)) and the best
    bound of a removed candidate; it is ``"branch-and-bound"`` (HiGHS's tolerances) when a
    component's MIP bound entered it, ``"lp-components"`` (as rigorous as B(w)) otherwise.
    A component's MIP bound below the value of a feasible assignment of it (beyond the
    tolerance) is a solver failure: discarded for G_c, and said.
    """
    assert run.lp is not None and run.lp.certificate is not None and run.best is not None
    t1 = time.perf_counter()
    sub = work.instance
    w = np.asarray(run.lp.certificate, dtype=np.float64)
    best_gain = robot_best_gains(sub, marginal_gains(sub, w))
    current = work.forward(run.best)
    improved = current.copy()
    # Each component's targets and size without its instance: most components of a
    # low-overlap instance are closed by their share of B(w), and building the instance of
    # each (validated, as every Instance) cost more than all the MIPs (benchmarks/results/
    # exact_sample_exact2_*). A component's value is the sum of the coverage of its targets
    # under the whole assignment (no other robot reaches them): the same floats, in the
    # same order, as evaluating its own instance.
    shape = outline(sub, groups)
    sizes = (shape.nnz + shape.candidates).astype(float)
    cov = coverage(sub, current)
    total = float(w.sum())
    answers: list[_MipAnswer] = []
    closed = 0
    unsolved = float(sizes.sum())
    used_mip_bound = False
    for i in np.argsort(-sizes, kind="stable"):  # largest first; each a share of the time left
        robots, targets = groups[i], shape.targets[i]
        own = float(w[targets].sum())
        share_bound = own + float(best_gain[robots].sum())
        mine = current[robots]
        value = value_of_coverage(cov[targets])
        limit = _share(run, share * sizes[i] / unsolved)
        unsolved -= sizes[i]
        if relative_gap(value, share_bound) <= OPTIMALITY_TOLERANCE:
            closed += 1
            total += share_bound - own
            continue
        part = split(sub, [robots])[0]
        if not run.has_time(part.instance):
            total += share_bound - own
            continue
        found = _mip(run, Restriction.identity(part.instance), time_limit=limit,
                     start=mine if warm_start else None, final=True)
        answers.append(found)
        run.notes += found.notes
        if found.assignment is not None:
            v = evaluate(part.instance, found.assignment)
            if v > value:
                improved[part.robots], value = found.assignment, v
        mip_bound = found.answer.dual_bound
        tolerance = OPTIMALITY_TOLERANCE * max(abs(value), found.form.scale)
        if mip_bound is not None and mip_bound < value - tolerance:
            run.notes.append(f"solver failure: a component's MIP dual bound {mip_bound:.17g} is "
                             f"below the value {value:.17g} of a feasible assignment; "
                             "discarded -- its share of B(w) is used")
            run.phases["mip_bound_discarded"] = True
            mip_bound = None
        if mip_bound is not None and mip_bound < share_bound:
            used_mip_bound = True
            total += max(mip_bound, value) - own
        else:
            total += share_bound - own
    run.offer(work.invert(improved))
    total += _rounding_slack(sub, total)
    run.upper["branch-and-bound" if used_mip_bound else "lp-components"] = \
        max(total, run.excluded_bound)
    run.phases.update(mip_seconds=time.perf_counter() - t1, components_closed_by_bound=closed,
                      component_mips=len(answers))
    if answers:
        run.mip = _merged(answers, total)


def _merged(answers: list[_MipAnswer], bound: float) -> _MipAnswer:
    """One answer standing for several component MIPs (the largest model's, with the limit
    of any that hit one, summed work and the combined bound)."""
    largest = max(answers, key=lambda a: a.form.A.nnz)
    stopped = [a.answer for a in answers if a.answer.limit]
    first = stopped[0] if stopped else largest.answer
    stats = dict(first.stats)
    stats["nodes"] = int(sum(a.answer.stats.get("nodes", 0) for a in answers))
    merged = BackendAnswer(
        raw_status=first.raw_status, limit=first.limit, finished=not stopped, values=None,
        row_duals=None, objective=None, dual_bound=bound,
        build_seconds=float(sum(a.answer.build_seconds for a in answers)),
        solve_seconds=float(sum(a.answer.solve_seconds for a in answers)), stats=stats)
    return _MipAnswer(merged, largest.form, None, [])


def _assemble(run: _Run, method: str, fixing: bool) -> Result:
    """The Result: incumbent, best proven bound, status by the rules of :mod:`mgc.result`."""
    assert run.seed is not None and run.best is not None
    bound, bound_from = run.bound()
    if bound < run.best_value:
        # Every bound collected is proven, so only the rounding of the objective itself
        # (a float64 sum of n terms) can put it above one.
        if run.best_value - bound > _rounding_slack(run.instance, run.best_value):
            raise SolverError(f"internal inconsistency: the {bound_from} bound {bound!r} is "
                              f"below the value {run.best_value!r} of a feasible assignment")
        bound = run.best_value
    gap = relative_gap(run.best_value, bound)
    limit = None
    mip = run.mip.answer if run.mip is not None else None
    if gap <= OPTIMALITY_TOLERANCE:
        status = Status.OPTIMAL
    else:
        limit = (mip.limit if mip is not None and mip.limit else
                 "time" if (run.lp is not None and run.lp.limit) or run.out_of_time else None)
        if limit is not None:
            status = Status.FEASIBLE
        else:  # the backend finished, yet the bounds do not meet: not proven, not a limit
            status = Status.APPROXIMATE
            run.notes.append(f"the solver finished but the proven gap is {gap:.3g} > "
                             f"{OPTIMALITY_TOLERANCE:g}: not proven optimal")
    if mip is not None:
        message = f"{mip.raw_status}: " + str(
            mip.stats.get("highs_message", mip.stats.get("cvxpy_status", "")))
    elif bound_from == "lp":
        message = "optimal: proven by the LP bound"
    elif status is Status.OPTIMAL:
        message = f"optimal: proven by the {bound_from} bound"
    else:
        message = "time limit before the MIP"
    if run.best_value == run.seed.objective and mip is not None \
            and tuple(run.best) == run.seed.assignment:
        run.notes.append("greedy's assignment is the best found")
    if run.notes:
        message += "; " + "; ".join(run.notes)
    stats: dict[str, Any] = {
        "formulation": run.formulation, "fixing": fixing, **run.phases,
        "incumbents": dict(run.incumbents),
        "greedy_objective": run.seed.objective, "greedy_bound": run.seed.bound,
        "lp_bound": None if run.lp is None else run.lp.bound,
        "bound_from": bound_from, "bound_certified": bound_from != "branch-and-bound",
    }
    if run.mip is not None and mip is not None:
        form = run.mip.form
        stats.update({
            "variables": form.n_vars, "rows": form.n_rows, "nonzeros": int(form.A.nnz),
            "shared_targets": form.n_shared, "build_seconds": mip.build_seconds,
            "solve_seconds": mip.solve_seconds, "solver_objective": mip.objective,
            "solver_dual_bound": mip.dual_bound, **mip.stats,
        })
    certificate = None
    if bound_from == "lp" and run.lp is not None:
        certificate = run.lp.certificate
    elif bound_from == "greedy":
        certificate = run.seed.certificate
    return Result(method=method, status=status, objective=run.best_value,
                  assignment=tuple(int(a) for a in run.best), bound=bound,
                  seconds=time.perf_counter() - run.t0, message=message, limit=limit,
                  stats=stats, certificate=certificate)


@dataclass(frozen=True)
class _Plan:
    """What the pipeline runs (the ``ilp`` options after checking)."""

    method: str
    backend: str
    formulation: str
    warm_start: bool
    fixing: bool
    options: dict[str, Any] | None
    dominance: bool
    components: bool
    aggregate: bool
    incumbents: bool
    support: bool
    heuristics: bool


def _core(instance: Instance, plan: _Plan, time_limit: float | None) -> Result:
    """The pipeline of the module docstring; each step only while the gap is open."""
    run = _Run(instance, plan.backend, plan.formulation, plan.options, time_limit,
               heuristics=plan.heuristics)
    with Progress(5 if plan.fixing else 2, plan.method) as progress:  # a bar on a terminal only
        progress.start("greedy")
        _greedy_seed(run)
        if run.gap() <= OPTIMALITY_TOLERANCE:  # greedy's bound proves it: nothing to do
            return _assemble(run, plan.method, plan.fixing)
        if plan.aggregate:
            agg = Aggregation.apply(instance)
            if agg.useful:
                progress.step("MIP (interchangeable robots aggregated)")
                return _aggregated(run, agg, plan, time_limit)
        lp_ok = False
        if plan.fixing:
            progress.step("LP relaxation")
            lp_ok = _lp_bound(run)
            progress.step("MIP on the LP's support")
            if lp_ok and plan.support and run.gap() > OPTIMALITY_TOLERANCE:
                _support_incumbent(run)
            progress.step("heuristics")
        if plan.incumbents and run.gap() > OPTIMALITY_TOLERANCE:
            _local_search_incumbent(run)
            if lp_ok and run.lp.stats["variables"] >= LP_ROUND_FROM_COLUMNS \
                    and run.gap() > OPTIMALITY_TOLERANCE:
                _lp_round_incumbent(run)
        if lp_ok and run.gap() > OPTIMALITY_TOLERANCE:
            _lagrangian_fixing(run, plan.dominance)
        progress.step("MIP")
        limited = time_limit is not None and plan.incumbents
        _final_mip(run, plan.warm_start, plan.components,
                   share=_mip_share(run) if limited else 1.0)
        if limited:
            _rest_of_best(run, lp_ok)
        progress.step()
    return _assemble(run, plan.method, plan.fixing)


def _mip_share(run: _Run) -> float:
    """The share of the time left the final MIP gets under a time limit (the rest is the
    reserve of :data:`REST_RESERVE_FACTOR` for :func:`_rest_of_best`)."""
    left = run.remaining()
    if left is None or left <= 0:
        return 1.0
    spent = sum(float(run.phases.get(k) or 0.0) for k in
                ("greedy_seconds", "local_search_seconds", "lp_round_seconds"))
    reserve = min(MAX_REST_SHARE * left, max(MIN_STEP_SECONDS, REST_RESERVE_FACTOR * spent))
    return 1.0 - reserve / left


def _rest_of_best(run: _Run, lp_ok: bool) -> None:
    """Under a time limit, when the MIPs stopped short: the rest of ``best``'s incumbents
    (the non-oblivious search and, with the LP, lp-round and local search from it) in the
    time the MIP left, so a time-limited ``ilp`` never returns less than ``best``.

    They run after the MIP, not before: an incumbent from them rarely shortens the MIP
    (seeded with greedy, local search and the support MIP's best), and where the MIP
    proves the optimum they are wasted (``benchmarks/results/exact_families.md``); lp-round
    runs here only if it did not run before the MIP (:data:`LP_ROUND_FROM_COLUMNS`).
    """
    if run.gap() <= OPTIMALITY_TOLERANCE:
        return
    _non_oblivious_incumbent(run, share=0.5)
    if lp_ok and "lp-round" not in run.incumbents:
        _lp_round_incumbent(run, share=0.5)


def _aggregated(run: _Run, agg: Aggregation, plan: _Plan, time_limit: float | None) -> Result:
    """Interchangeable robots: greedy's incumbent, then the aggregated (MCLP) model at once.

    The LP steps, dominance and the heuristics before the MIP are left out here: on the MCLP
    family they cost more than they save (``benchmarks/results/exact_families.md``, the
    ``no-incumbents`` and ``no-dominance`` columns; the model has no p! symmetry left to
    fix). Under a time limit the MIP gets most of it and, if it stops
    short, ``best``'s local searches the rest, so the result is never below ``best``'s.
    """
    run.aggregation = agg
    run.phases["aggregated_robots"] = run.instance.n_robots - len(agg.classes)
    limited = time_limit is not None and plan.incumbents
    _final_mip(run, plan.warm_start, share=_mip_share(run) if limited else 1.0)
    if plan.incumbents and run.gap() > OPTIMALITY_TOLERANCE:
        _local_search_incumbent(run)
        if time_limit is not None:
            _non_oblivious_incumbent(run)
    return _assemble(run, plan.method, plan.fixing)


def _ilp(instance: Instance, method: str, backend_name: str, *, time_limit: float | None,
         formulation: str, warm_start: bool, fixing: bool,
         options: dict[str, Any] | None, dominance: bool = False, components: bool = False,
         aggregate: bool = False, incumbents: bool = False, support: bool = True,
         heuristics: bool = True, race: bool = False) -> Result:
    plan = _Plan(method, backend_name, check_choice("formulation", formulation, FORMULATIONS),
                 warm_start, fixing, options, dominance, components, aggregate, incumbents,
                 support, heuristics)
    check_options(options)  # HiGHS options, whichever path (cvxpy's MIP solver is HiGHS)
    if race and fixing and backend_name == "highs":
        return race_plain(instance, lambda: _core(instance, plan, time_limit),
                          time_limit=time_limit, options=options)
    return _core(instance, plan, time_limit)


def ilp(instance: Instance, *, time_limit: float | None = None,
        formulation: FormulationKind = "auto", warm_start: bool = True, fixing: bool = True,
        dominance: bool = True, components: bool = True, aggregate: bool = True,
        incumbents: bool = True, support: bool = True, heuristics: bool = False,
        race: bool = True, options: dict[str, Any] | None = None) -> Result:
    """Exact optimum with HiGHS (branch and cut), after structural and LP-guided reductions.

    Structure first (:mod:`mgc.solvers.reductions`; each preserves the optimum):
    ``dominance`` removes candidates dominated by another of the same robot;
    ``components`` solves the robots that share no target separately and adds up values
    and bounds; ``aggregate`` merges interchangeable robots (equal candidate sets) into one
    binary per distinct candidate (the MCLP model), removing their symmetry.

    Then per component (``fixing=True``, the default; see the module docstring): greedy;
    the LP relaxation, whose duals w certify ``OPT <= B(w)``; the MIP restricted to the
    LP's support, for a strong incumbent I (with ``incumbents``, local search from it, and
    on large LPs lp-round and local search from that); Lagrangian fixing -- candidate c of
    robot j is removed when ``B(w) - (max_x gain_j(x | w) - gain(c | w)) < I``; finally the
    MIP over what is left, seeded with I. Under a time limit, if that MIP stops short, the
    rest of ``best``'s incumbents run in the time it left, so the result is never below
    ``best``'s. The bound reported is ``min(greedy's, B(w), max(MIP bound, best bound of a
    removed candidate))`` per component, summed. ``fixing=False`` gives HiGHS the whole
    model at once. Aggregated components skip the LP steps (their model is small).

    ``race`` (default): the pipeline runs against plain HiGHS on the plain assignment model
    in a child process of a racer server, and the first to prove its answer stops the other
    (:mod:`mgc.solvers.portfolio`; ``stats["winner"]`` names it), so ``ilp`` is not much
    slower than plain HiGHS where the pipeline's reductions do not pay. Without a free core
    the racer runs at a lower priority (:func:`mgc.solvers.portfolio.racer_nice`);
    ``race=False`` runs the pipeline alone.

    Guarantee: ``objective <= OPT <= bound``; ``status == "optimal"`` iff the relative gap is
    at most 1e-9. ``options`` go to HiGHS (e.g. ``{"mip_heuristic_effort": 0.1}``);
    ``formulation`` is ``"auto"`` (default: the model with fewer nonzeros,
    :func:`choose_formulation`), ``"assignment"`` or ``"threshold"``.
    """
    return _ilp(instance, "ilp", "highs", time_limit=time_limit, formulation=formulation,
                warm_start=warm_start, fixing=fixing, options=options, dominance=dominance,
                components=components, aggregate=aggregate, incumbents=incumbents,
                support=support, heuristics=heuristics, race=race)


def ilp_cvxpy(instance: Instance, *, time_limit: float | None = None,
              formulation: FormulationKind = "assignment",
              options: dict[str, Any] | None = None) -> Result:
    """The whole ILP through cvxpy's HiGHS interface, no reductions and no MIP start: an
    independent cross-check of ``ilp``."""
    return _ilp(instance, "ilp-cvxpy", "cvxpy", time_limit=time_limit, formulation=formulation,
                warm_start=False, fixing=False, options=options)


#: An exact method's guarantee.
GUARANTEE = Guarantee(
    "objective = OPT when optimal (relative gap <= 1e-9); at a limit objective >= greedy's "
    ">= OPT / 2 and bound >= OPT", "branch and cut (HiGHS: Huangfu and Hall 2018, "
    "doi:10.1007/s12532-017-0130-5)", "1", one)

_OPTIONS = {
    "formulation": "the MIP model: auto (the one with fewer nonzeros), assignment "
                   "(y_ci <= s_c) or threshold (levels per target)",
    "options": "HiGHS options, e.g. {'mip_heuristic_effort': 0.1}",
}

METHODS = (
    Method("ilp", ilp, "exact", GUARANTEE,
           "HiGHS after structural and LP-guided reductions: interchangeable robots aggregated "
           "(MCLP model), certified LP bound, the MIP over the LP's support and best's "
           "heuristics for an incumbent, Lagrangian fixing and dominance, then one MIP per "
           "independent component (none where B(w) closes it), seeded with the incumbent; "
           "raced against plain HiGHS in a child process, the first to prove its answer "
           "stopping the other",
           option_help={**_OPTIONS, "warm_start": "give HiGHS the incumbent as a MIP start",
                        "fixing": "run the LP-guided reductions (False: the whole model at once)",
                        "dominance": "remove candidates dominated by another of the same robot",
                        "components": "solve robots that share no target separately",
                        "aggregate": "merge robots with equal candidate sets (MCLP model)",
                        "incumbents": "local search and lp-round incumbents before the MIP",
                        "support": "the MIP over the LP's support, for an incumbent",
                        "heuristics": "keep HiGHS's primal heuristics in the support MIP and "
                                      "in a MIP seeded with the incumbent (default: off)",
                        "race": "race the pipeline against plain HiGHS in a child process; "
                                "the first to prove its answer stops the other"},
           version="5", prepare=combine(greedy_kernel, highs, prepare_race)),
    Method("ilp-cvxpy", ilp_cvxpy, "exact", GUARANTEE,
           "the same model through cvxpy (HiGHS), without reductions: an independent "
           "cross-check", option_help=_OPTIONS, version="2",
           prepare=combine(greedy_kernel, cvxpy)),
)
