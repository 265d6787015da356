"""Receding-horizon planning: choose each robot's next ``horizon`` rounds, fly the first.

The paper plans one round at a time (Section VI): every robot picks one of its m candidate
trajectories for the next 2 s. :class:`LookaheadPlanner` plans ``h`` rounds ahead instead
and flies only the first round of its plan (model-predictive control), so that a move is
judged also by what it leaves within reach afterwards -- a target about to leave every
footprint, a lost target's belief a round away.

The horizon as one MGC instance
-------------------------------
Each robot's candidate *sequences* are the paths of a tree: its m candidates for the next
round (the round's :class:`~mgc.sim.robots.Candidates`), from the end of each the m
candidates for the round after (the same primitives under the same robot motion, inside
the world and the altitude limits: :func:`mgc.sim.robots.candidates` of the end states),
and so on: at most ``m^h`` sequences per robot (fewer where a move would leave the world).
The targets to plan for are the round's -- the tracks' predictions and the belief's points
(:attr:`mgc.sim.planners.Round.targets`) -- predicted over all ``h`` rounds (the belief is
asked once, at the horizon's instants, so every round has the same columns). The round
objective (:class:`~mgc.sim.objectives.Objective`, any of them) values each tree node's
round against the targets' positions in that round; target ``i`` in round ``r`` is its own
column ``(r, i)``, worth ``discount^r`` times its round value. A sequence covers the columns
of its nodes, so the horizon's value

    F(sigma) = sum_r discount^r sum_i max_j q_i(R_j(round r of sigma(j)))

is the objective of a weighted MGC instance over the sequences (one per robot): every
:func:`mgc.solve` method plans the horizon unchanged, with its guarantee on ``F`` (greedy
``F >= OPT_h / 2``; ``ilp`` the optimum) and its proven bound -- a bound on the best
open-loop plan over the horizon, so the horizon's gap ``(bound - F) / bound`` is known and
recorded with every round (``Plan.stats``).

With ``h = 1`` the instance is the round's and the plan is the method's own
(:class:`~mgc.sim.planners.SolverPlanner`), bit for bit.

Pruning
-------
``beam`` (default None: every sequence) keeps, after each round of the tree, the ``beam``
nodes of each robot with the highest value for that robot alone along their path (ties: the
lower index), and grows only those; the stay node of the first round is always kept, so the
paper's "stay" remains a choice. The method's guarantee and bound are then over the
sequences kept. The number of sequences, ``k min(m^h, beam m)``, is checked before any work
(:func:`check_sequences`).

The round's budget
------------------
``time_limit`` (seconds, default None: none) is the round's whole planning budget: growing the
tree, building the horizon's instance *and* the method's solve. The build is timed and the
method is given only what it left, ``time_limit - build_seconds`` (its own ``time_limit``;
``ilp`` then returns its incumbent with its proven bound). When the build left less than
:data:`MIN_SOLVE_SECONDS`, or the method returned no assignment within its limit, the horizon
is planned by ``greedy`` instead, on the same horizon instance (a few milliseconds at the
paper's setting; objective >= OPT_h / 2 with its own bound, so the gap is still known) and
the round records why (``fallback``). The planning time is then the budget plus greedy's and
the method's overrun of its own limit, if any: the budget bounds the build and the solve
that the planner controls, it does not pre-empt a running method. A method that takes no
time limit (greedy) gets the limit and ignores it. The budget is checked on construction
(None or a finite number of seconds > 0; else :class:`~mgc.errors.InvalidArgumentError`).
A round's plan depends on the clock only where the budget binds (a fallback, or the method
stopped at its limit: ``horizon_status`` ``"feasible"``); with a budget that does not bind,
the plan is the one without a budget, and the planner never touches the targets' random
stream (common random numbers).

The plan's ``objective`` is the first round's value on the round's own instance (the number
every planner records), its ``bound`` the round instance's dual bound B(w) at the plan's
coverage (:func:`mgc.dual_bound`: a proven upper bound on the round's optimum), its status
``"approximate"`` (a plan for the horizon, not for the round); ``stats`` holds the horizon:
``horizon``, ``sequences``, ``horizon_objective``, ``horizon_bound``, ``horizon_gap``,
``horizon_status``, ``horizon_method`` (the method that planned it: the planner's, or
``greedy`` on a fallback), ``horizon_method_seconds``, ``build_seconds``, ``budget`` (the
round's ``time_limit``), ``solver_time_limit`` (what the method was given: ``budget -
build_seconds``, None without a budget or on a fallback before the solve) and ``fallback``
(None, or why greedy planned the horizon).

Reference: the round's MGC problem is that of Tokekar, Isler and Franchi, IROS 2014,
doi:10.1109/IROS.2014.6942986, Section V; receding-horizon control, e.g. Mayne et al.,
Automatica 36 (2000), doi:10.1016/S0005-1098(99)00214-9.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Any

import numpy as np

from mgc._csr import row_positions
from mgc.errors import InvalidArgumentError
from mgc.instance import Instance
from mgc.objective import coverage, dual_bound, evaluate
from mgc.solvers.decentralised import METHOD_NAMES
from mgc.sim import factories
from mgc.sim.planners import Plan, Planner, Round, SolverPlanner
from mgc.sim.robots import Candidates, RobotState, candidates
from mgc.validation import check_float, check_int

__all__ = ["LookaheadPlanner", "SequenceTree", "grow_tree", "horizon_instance",
           "check_sequences", "MAX_SEQUENCES", "MIN_SOLVE_SECONDS", "FALLBACK_METHOD",
           "solver_planner"]

#: The most candidate sequences (over all robots) a horizon may have: ``k m^h``, or
#: ``k beam m`` with a beam (:func:`check_sequences`).
MAX_SEQUENCES = 200_000

#: The least time (s) the method is given of a round's budget: when the tree and the horizon's
#: instance left less, the horizon is planned by :data:`FALLBACK_METHOD` instead (the round's
#: budget, module docstring).
MIN_SOLVE_SECONDS = 0.01

#: The method that plans the horizon when the budget is spent before the solve, or the
#: method gave no assignment within what was left: Algorithm 1 (objective >= OPT_h / 2, with
#: a proven bound), milliseconds on the horizon's instance.
FALLBACK_METHOD = "greedy"


def check_sequences(robots: int, m: int, horizon: int, beam: int | None) -> int:
    """The number of candidate sequences of a horizon at most (every robot's ``m^h``, or
    ``beam m`` per robot with a beam), or an :class:`~mgc.errors.InvalidArgumentError`
    beyond :data:`MAX_SEQUENCES` -- before any work."""
    per_robot = m ** horizon if beam is None else min(m ** horizon, beam * m)
    total = robots * per_robot
    if total > MAX_SEQUENCES:
        what = f"{m}^{horizon} = {m ** horizon}" if beam is None else f"beam {beam} x {m}"
        raise InvalidArgumentError(
            "horizon", horizon,
            f"{robots} robots x {what} candidate sequences = {total:,} exceed "
            f"{MAX_SEQUENCES:,}; use a shorter horizon or a beam (--beam B)")
    return total


@dataclass(frozen=True, eq=False)
class SequenceTree:
    """The candidate sequences of every robot over ``h`` rounds.

    ``levels[r]`` are the tree's nodes of round ``r`` as :class:`Candidates` (grouped by
    robot: ``offsets``); ``parents[r]`` ``(nodes_r,)`` the node of round ``r - 1`` each grows
    from (``parents[0]`` the robots themselves); the leaves (``levels[-1]``) are the
    sequences, and ``ancestors[r]`` ``(leaves,)`` the node of round ``r`` on each one's path.
    """

    levels: tuple[Candidates, ...]
    parents: tuple[np.ndarray, ...]
    ancestors: tuple[np.ndarray, ...]

    @property
    def horizon(self) -> int:
        return len(self.levels)

    @property
    def sequences(self) -> Candidates:
        return self.levels[-1]

    def first(self, leaves: np.ndarray) -> np.ndarray:
        """The first-round node (a row of the round's candidates) of each leaf."""
        return self.ancestors[0][np.asarray(leaves, dtype=np.int64)]


def _robot_of(offsets: np.ndarray) -> np.ndarray:
    return np.repeat(np.arange(offsets.size - 1), np.diff(offsets))


def _offsets(robot: np.ndarray, k: int) -> np.ndarray:
    off = np.zeros(k + 1, dtype=np.int64)
    np.cumsum(np.bincount(robot, minlength=k), out=off[1:])
    return off


def grow_tree(now: Round, horizon: int, *, beam: int | None = None, score: Any = None
              ) -> SequenceTree:
    """The sequence tree of round ``now`` over ``horizon`` rounds (module docstring).

    With a ``beam``, ``score(r, nodes, parents)`` -> one score per node of level ``r``
    (higher first; ``parents`` the level's parent array) prunes every level but the last to
    the ``beam`` best nodes of each robot (the first round's stay always kept).
    """
    k = now.robots.k
    S = now.times.size
    first = now.candidates
    levels = [first]
    parents = [_robot_of(first.offsets)]
    robot = parents[0]
    for r in range(1, horizon):
        prev = levels[-1]
        if beam is None:
            grow = np.arange(prev.paths.shape[0])
        else:
            grow = _beam(np.asarray(score(r - 1, prev, parents[-1]), dtype=float), robot, k,
                         beam, first.offsets[:-1] + first.stay if r == 1 else None)
        state = RobotState(prev.paths[grow, -1].copy(), prev.velocities[grow].copy())
        nxt = candidates(state, now.primitives, now.robot_motion, now.world, now.dt, S,
                         now.z_limits)
        parent = grow[_robot_of(nxt.offsets)]
        robot = robot[parent]
        names = tuple(f"{prev.names[p]},{n}" for p, n in zip(parent.tolist(), nxt.names))
        levels.append(Candidates(nxt.paths, nxt.velocities, _offsets(robot, k), names,
                                 np.zeros(k, dtype=np.int64)))
        parents.append(parent)
    leaves = levels[-1].paths.shape[0]
    ancestors = [np.arange(leaves)]
    for r in range(horizon - 1, 0, -1):
        ancestors.insert(0, parents[r][ancestors[0]])
    return SequenceTree(tuple(levels), tuple(parents), tuple(ancestors))


def _beam(scores: np.ndarray, robot: np.ndarray, k: int, beam: int,
          always: np.ndarray | None) -> np.ndarray:
    """The ``beam`` best nodes of each robot by ``scores`` (ties: lower index), plus the
    rows ``always``; sorted."""
    order = np.lexsort((np.arange(scores.size), -scores, robot))
    rank = np.empty(scores.size, dtype=np.int64)
    starts = np.searchsorted(robot[order], np.arange(k))
    rank[order] = np.arange(scores.size) - np.repeat(starts, np.diff(np.r_[starts, scores.size]))
    chosen = rank < beam
    if always is not None:
        chosen[always] = True
    return np.flatnonzero(chosen)


def _times(now: Round, horizon: int) -> np.ndarray:
    span = now.times[-1] - now.start
    return np.concatenate([now.times + r * span for r in range(horizon)])


def horizon_instance(tree: SequenceTree, levels: list[Instance]) -> Instance:
    """The MGC instance of the horizon (module docstring): one row per sequence of ``tree``,
    the columns of round ``r`` those of ``levels[r]`` (the objective's instance of the
    tree's round-``r`` nodes, already weighted by ``discount^r``) shifted by ``r n``."""
    if len(levels) != tree.horizon:
        raise InvalidArgumentError("levels", len(levels), f"need one instance per round "
                                   f"({tree.horizon})")
    n = levels[0].n_targets
    leaves = tree.sequences.paths.shape[0]
    rows, cols, vals = [], [], []
    for r, inst in enumerate(levels):
        anc = tree.ancestors[r]
        pos = row_positions(inst.indptr, anc)
        rows.append(np.repeat(np.arange(leaves), inst.indptr[anc + 1] - inst.indptr[anc]))
        cols.append(inst.indices[pos] + r * n)
        vals.append(inst.data[pos])
    row = np.concatenate(rows)
    order = np.argsort(row, kind="stable")  # rows grouped; within a row, rounds then targets
    indptr = np.zeros(leaves + 1, dtype=np.int64)
    np.cumsum(np.bincount(row, minlength=leaves), out=indptr[1:])
    return Instance.from_csr(indptr, np.concatenate(cols)[order], np.concatenate(vals)[order],
                             tree.sequences.offsets, tree.horizon * n)


def _targets(now: Round, horizon: int) -> tuple[np.ndarray, np.ndarray | None]:
    """What :attr:`Round.targets` is for the round, over ``horizon`` rounds."""
    if horizon == 1:
        return now.targets
    times = _times(now, horizon)
    predicted = now.tracks.predict(times, now.world)
    points, weights = now.belief.points(now.tracks, times)
    if points.shape[1] == 0:
        return predicted, None
    return (np.concatenate([predicted, points], axis=1),
            np.concatenate([np.ones(now.tracks.n), np.asarray(weights, dtype=float)]))


def _level_instance(now: Round, nodes: Candidates, positions: np.ndarray, weights: np.ndarray,
                    scale: float) -> Instance:
    w = weights * scale
    return now.objective.instance(now.robots.positions, nodes, positions, now.sensor,
                                  None if np.all(w == 1.0) else w)


class LookaheadPlanner(Planner):
    """Plan ``horizon`` rounds with the :func:`mgc.solve` method ``method``, fly the first
    (module docstring). ``discount`` (0, 1] weighs round ``r`` by ``discount^r``; ``beam``
    prunes the sequences; ``time_limit`` is the round's planning budget, the build included
    (the method gets what the build left; module docstring, "The round's budget")."""

    def __init__(self, method: str = "greedy", *, horizon: int = 2, discount: float = 1.0,
                 beam: int | None = None, time_limit: float | None = None,
                 options: dict[str, Any] | None = None) -> None:
        self.solver = SolverPlanner(method, time_limit=time_limit, options=options)
        self.name = method
        self.horizon = check_int("horizon", horizon, minimum=1)
        self.discount = check_float("discount", discount, minimum=0.0, maximum=1.0,
                                    strict_minimum=True)
        self.beam = None if beam is None else check_int("beam", beam, minimum=1)

    def prepare(self) -> None:
        self.solver.prepare()

    def plan(self, instance, cands, rng):
        """One round alone (no tree to grow): the method's plan of ``instance``."""
        return self.solver.plan(instance, cands, rng)

    def plan_round(self, now: Round) -> Plan:
        if self.horizon == 1:
            return self.solver.plan_round(now)
        check_sequences(now.robots.k, now.primitives.m, self.horizon, self.beam)
        t0 = time.perf_counter()
        h, S = self.horizon, now.times.size
        positions, weights = _targets(now, h)
        base = np.ones(positions.shape[1]) if weights is None else weights
        insts: list[Instance] = []
        cumulative: list[np.ndarray] = []

        def level(r: int, nodes: Candidates) -> Instance:
            # Round r's nodes against the targets' positions in round r (for r = 0 the
            # round's own instance, rebuilt: the belief was asked once for the horizon).
            return _level_instance(now, nodes, positions[r * S:(r + 1) * S], base,
                                   self.discount ** r)

        def score(r: int, nodes: Candidates, parents: np.ndarray) -> np.ndarray:
            # A node's value for its robot alone along its path: its round's row sum plus
            # its parent's (each level's instance is built once, here, and reused).
            inst = level(r, nodes)
            insts.append(inst)
            own = np.add.reduceat(np.r_[inst.data, 0.0], inst.indptr[:-1]) * \
                (np.diff(inst.indptr) > 0)
            cumulative.append(own + (cumulative[-1][parents] if r else 0.0))
            return cumulative[-1]

        tree = grow_tree(now, h, beam=self.beam, score=score)
        insts += [level(r, tree.levels[r]) for r in range(len(insts), h)]
        inst = horizon_instance(tree, insts)
        build = time.perf_counter() - t0
        res, limit, fallback = self._solve_horizon(inst, build, now.rng)
        leaves = tree.sequences.offsets[:-1] + np.asarray(res.assignment, dtype=np.int64)
        a = tree.first(leaves) - now.candidates.offsets[:-1]
        seconds = time.perf_counter() - t0
        # The round's own numbers, after the planning clock: its value and a proven bound.
        value = float(evaluate(now.instance, a))
        bound = float(dual_bound(now.instance, coverage(now.instance, a)))
        hb = None if res.bound is None else float(res.bound)
        stats = {"horizon": h, "discount": self.discount, "beam": self.beam,
                 "sequences": int(inst.n_candidates), "horizon_columns": int(inst.n_targets),
                 "horizon_objective": float(res.objective), "horizon_bound": hb,
                 "horizon_gap": None if hb is None else float(res.gap),
                 "horizon_status": str(res.status),
                 "horizon_method": self.name if fallback is None else FALLBACK_METHOD,
                 "horizon_method_seconds": float(res.seconds), "build_seconds": build,
                 "budget": self.solver.time_limit, "solver_time_limit": limit,
                 "fallback": fallback}
        how = self.name if fallback is None else f"{FALLBACK_METHOD} ({fallback})"
        return Plan(a, value, bound, "approximate", seconds,
                    f"{how} over {h} rounds: {res.message}", stats)

    def _solve_horizon(self, inst: Instance, build: float, rng: np.random.Generator
                       ) -> tuple[Any, float | None, str | None]:
        """The method's result on the horizon's instance within what the build left of the
        round's budget, the limit it was given, and why greedy planned instead (None: it
        did not; module docstring, "The round's budget")."""
        sv = self.solver
        budget = sv.time_limit
        limit = None if budget is None else budget - build
        if limit is not None and limit < MIN_SOLVE_SECONDS:
            fallback = (f"the build took {build:.3f} s of the {budget:g} s budget, "
                        f"leaving less than {MIN_SOLVE_SECONDS:g} s to solve")
            return self._fallback(inst, rng), None, fallback
        res = sv._solve(inst, method=sv.name, time_limit=limit, rng=rng, **sv.options)
        if res.assignment is not None:
            return res, limit, None
        if limit is None:
            raise InvalidArgumentError("planner", self.name, "gave no assignment for the "
                                       f"horizon (status {res.status})")
        return (self._fallback(inst, rng), limit,
                f"{self.name} gave no assignment within {limit:.3f} s (status {res.status})")

    def _fallback(self, inst: Instance, rng: np.random.Generator) -> Any:
        return self.solver._solve(inst, method=FALLBACK_METHOD, rng=rng)

    def describe(self) -> dict:
        return {**self.solver.describe(), "horizon": self.horizon, "discount": self.discount,
                "beam": self.beam}


def solver_planner(planner: str, time_limit: float | None, comm_rounds: int | None = None,
                   planner_workers: int = 0, horizon: int = 1, beam: int | None = None,
                   discount: float = 1.0) -> Planner:
    """The registry's planner named after an :func:`mgc.solve` method: with ``horizon`` 1
    the method on the round (:func:`mgc.sim.factories.solver_planner`, unchanged), else a
    :class:`LookaheadPlanner` over ``horizon`` rounds (a centralised method only)."""
    horizon = check_int("horizon", horizon, minimum=1)
    if horizon == 1:
        return factories.solver_planner(planner, time_limit, comm_rounds, planner_workers)
    if planner in METHOD_NAMES:
        raise InvalidArgumentError("horizon", horizon, f"the decentralised planner {planner} "
                                   "plans one round; lookahead needs a centralised method")
    return LookaheadPlanner(planner, horizon=horizon, discount=discount, beam=beam,
                            time_limit=time_limit)
