"""Planning for the trial in the loop (issue 24): planner x objective x belief x horizon.

The report's ``trial`` study (:mod:`mgc.report.trial`) at its full preset -- the paper's
setting (8 robots, 50 targets up to 0.5 m/s, 50 rounds of 2 s), 20 trials a point, trial t
of every point on seed t (common random numbers) -- run through the study runner on local
processes with a resumable store (``benchmarks/results/.mgc/trial.sqlite``, ignored by git).
Writes ``benchmarks/results/trial_paper.{md,json}`` (each point's tracked, its paired 95%
intervals against greedy and ilp, planner time per round, the claims) and the figures
``trial_points.png`` and ``trial_search.png``; ``--scale`` runs the 100-robot preset
(``trial_scale.*``) instead.

Usage: ``python benchmarks/bench_trial.py [--trials N] [--workers W] [--scale]
[--points P1,P2]`` (``--points`` keeps the named points, e.g. for a costing run).
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from _common import RESULTS, write  # noqa: E402

from mgc.plotting import check_path  # noqa: E402
from mgc.report import trial as T  # noqa: E402
from mgc.studies import Store, run_jobs  # noqa: E402


def main(trials: int | None, workers: int, scale: bool) -> None:
    t0 = time.perf_counter()
    load_before = os.getloadavg()
    preset = T.STUDY.preset(T.SCALE if scale else "full",
                            {"trials": trials} if trials else None)
    plan = T.STUDY.plan(preset)
    RESULTS.mkdir(parents=True, exist_ok=True)
    with Store(RESULTS / ".mgc" / "trial.sqlite") as store:
        rep = run_jobs(plan.all_jobs, store=store, workers=workers, progress=True)
    data = T.STUDY.analyse(plan, {o.job.key: o for o in rep.outcomes})
    load_after = os.getloadavg()
    cl = T.STUDY.claims(data)
    name = "trial_scale" if scale else "trial_paper"
    for stem, plot, what in (("points", T.plot_points, data),
                             ("search", T.plot_search, data["search"])):
        plot(what, check_path(RESULTS / f"{name}_{stem}.png"))
    seconds = time.perf_counter() - t0
    head = (f"# Planning for the trial ({'100 robots' if scale else 'the paper setting'})\n\n"
            f"`python benchmarks/bench_trial.py{' --scale' if scale else ''}"
            f"{f' --trials {trials}' if trials else ''} --workers {workers}`: "
            f"{len(plan.all_jobs)} trials in {seconds:.0f} s on {workers} worker processes "
            f"({sum(o.cached for o in rep.outcomes)} answered from the store), load average "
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
    ap.add_argument("--scale", action="store_true")
    a = ap.parse_args()
    main(a.trials, a.workers, a.scale)
