"""Planning for the trial in the loop (issue 24): planner x objective x belief x horizon.

The report's ``trial`` study (:mod:`mgc.report.trial`) at its full preset -- the paper's
setting (8 robots, 50 targets up to 0.5 m/s, 50 rounds of 2 s), 20 trials a point, trial t
of every point on seed t (common random numbers) -- run through the study runner on local
processes with a resumable store (``benchmarks/results/.mgc/trial.sqlite``, ignored by git).
Writes ``benchmarks/results/trial_paper.{md,json}`` (each point's tracked, its paired 95%
intervals against greedy and ilp, planner time per round, the claims) and the figures
``trial_points.png`` and ``trial_search.png``; ``--scale`` runs the 100-robot preset
(``trial_scale.*``) instead, ``--heldout`` the goal's check on held-out seeds
(:data:`mgc.report.trial.HELDOUT`: the point chosen at the full preset and the references on
seeds 1000-1019, ``trial_heldout.*``).

Usage: ``python benchmarks/bench_trial.py [--trials N] [--workers W] [--scale | --heldout]
[--points P1,P2] [--lookahead M1,M2] [--first-seed S] [--time-limit T] [--out NAME]``
(``--points`` keeps the named points and the references, e.g. for a costing run;
``--lookahead`` sets the methods planned over two rounds (the full preset's: greedy), so that
e.g. ``--lookahead ilp --points 'ilp quality none h2'`` times ilp over two rounds; ``--first-seed`` runs trial t on
seed S + t; ``--time-limit`` limits every planner but greedy over one round, ilp included,
to T s a round; ``--out`` writes ``benchmarks/results/NAME.*`` instead).
"""

from __future__ import annotations

import argparse
import os
import shlex
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import RESULTS, write  # noqa: E402

from mgc.errors import InvalidArgumentError  # noqa: E402
from mgc.plotting import check_path  # noqa: E402
from mgc.report import trial as T  # noqa: E402
from mgc.sim.lookahead import solver_planner  # noqa: E402
from mgc.studies import Store, run_jobs  # noqa: E402


PRESETS = {"paper": ("full", "trial_paper", "the paper setting"),
           "scale": (T.SCALE, "trial_scale", "100 robots"),
           "heldout": (T.HELDOUT, "trial_heldout", "the paper setting, held-out seeds")}


def main(trials: int | None, workers: int, which: str, keep: list[str] | None,
         first: int | None, argv: str, limit: float | None = None, out: str | None = None,
         lookahead: list[str] | None = None) -> None:
    t0 = time.perf_counter()
    load_before = os.getloadavg()
    base, name, setting = PRESETS[which]
    name = out or name
    over: dict = {}
    if trials:
        over["trials"] = trials
    if keep:
        over["keep"] = keep
    if first is not None:
        over["first_seed"] = first
    if limit is not None:
        over["time_limit"] = limit
    if lookahead:
        for method in lookahead:  # a centralised mgc.solve method, before any trial runs
            solver_planner(method, None, horizon=2)
        over["lookahead_planners"] = lookahead
    preset = T.STUDY.preset(base, over)
    plan = T.STUDY.plan(preset)
    RESULTS.mkdir(parents=True, exist_ok=True)
    with Store(RESULTS / ".mgc" / "trial.sqlite") as store:
        # seed by seed: a run stopped early holds the same trials at every point
        jobs = sorted(plan.all_jobs, key=lambda j: j.labels.get("seed", -1))
        rep = run_jobs(jobs, store=store, workers=workers, progress=True)
    data = T.STUDY.analyse(plan, {o.job.key: o for o in rep.outcomes})
    load_after = os.getloadavg()
    cl = T.STUDY.claims(data)
    for stem, plot, what in (("points", T.plot_points, data),
                             ("search", T.plot_search, data["search"])):
        plot(what, check_path(RESULTS / f"{name}_{stem}.png"))
    seconds = time.perf_counter() - t0
    own = sum(o.row["seconds"] or 0.0 for o in rep.outcomes)
    head = (f"# Planning for the trial ({setting})\n\n"
            f"`python benchmarks/bench_trial.py {argv}`: "
            f"{len(plan.all_jobs)} trials in {seconds:.0f} s on {workers} worker processes "
            f"({sum(o.cached for o in rep.outcomes)} answered from the store; the trials' "
            f"own seconds when computed, summed: {own:.0f} s; {rep.errors} errors), load average "
            f"{load_before[0]:.1f} before, {load_after[0]:.1f} after. Figures: "
            f"`{name}_points.png`, `{name}_search.png`.\n\n")
    doc = {k: v for k, v in data.items() if k != "rows"}
    doc.update(seconds=seconds, load_average=[load_before, load_after],
               claims=[{"claim": c.text, "kind": c.kind, "held": c.held,
                        "evidence": c.evidence} for c in cl])
    write(name, T.S.json_ready(doc), head + T.markdown(data, cl))


if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--trials", type=int, default=None)
    ap.add_argument("--workers", type=int, default=2)
    which = ap.add_mutually_exclusive_group()
    which.add_argument("--scale", action="store_true")
    which.add_argument("--heldout", action="store_true")
    ap.add_argument("--points", default=None,
                    help="comma-separated point labels to keep, e.g. 'ilp mix grid h1'")
    ap.add_argument("--lookahead", default=None,
                    help="comma-separated methods planned over two rounds, e.g. 'greedy,ilp'")
    ap.add_argument("--first-seed", type=int, default=None)
    ap.add_argument("--time-limit", type=float, default=None)
    ap.add_argument("--out", default=None, help="the results' name (default by preset)")
    a = ap.parse_args()
    if a.out is not None and (not a.out or "/" in a.out or a.out.startswith(".")):
        print(f"bench_trial.py: --out {a.out!r}: must be a plain file name", file=sys.stderr)
        sys.exit(2)
    try:
        main(a.trials, a.workers, "scale" if a.scale else "heldout" if a.heldout else "paper",
             [p.strip() for p in a.points.split(",")] if a.points else None, a.first_seed,
             shlex.join(sys.argv[1:]), a.time_limit, a.out,
             [m.strip() for m in a.lookahead.split(",")] if a.lookahead else None)
    except InvalidArgumentError as e:
        print(f"bench_trial.py: {e}", file=sys.stderr)
        sys.exit(2)
