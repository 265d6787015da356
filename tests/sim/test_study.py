"""The Section VI study's computations (mgc.sim.study, behind the report's Simulation section,
mgc.report.simulation) run end to end on tiny parameters, so they cannot rot; the full study
(20 trials a point) is run by ``mgc reproduce`` and committed."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

from mgc.sim import study as st
from mgc.studies import Store, run_jobs

ROOT = Path(__file__).resolve().parents[2]


@pytest.fixture(scope="module")
def tiny_study():
    with Store(":memory:") as store:
        kw = dict(trials=3, rounds=4, targets=20, store=store, workers=0)
        f4 = st.fig4(robots=(1, 3), speeds=(0.25, 1.0), **kw)
        f5 = st.fig5(f4, spread_trials=2)
        pl = st.planners(methods=("greedy", "ilp", "stay"), robots=(3,), **kw)
        alt = st.altitude(altitudes=(2.0, 5.0), robots=3, **kw)
        rob = st.robustness(motions=("random-walk",), estimators=(), robots=(1, 3),
                            speeds=(0.25, 1.0), **kw)
    return f4, f5, pl, alt, rob


@pytest.mark.slow
def test_study_tables(tiny_study):
    f4, f5, pl, alt, rob = tiny_study
    assert len(f4["points"]) == 4 and all(p["tracked"]["n"] == 3 for p in f4["points"])
    for p in f4["points"]:
        t = p["tracked"]
        assert t["low"] <= t["mean"] <= t["high"] and 0 <= t["mean"] <= 20
    assert set(f5["speeds"]) == {0.25, 1.0}
    s = f5["speeds"][1.0]
    assert len(s["one_trial_tracked"]) == 4 * 20 + 1 and len(s["round_mean"]) == 4
    assert s["spread_first_last"][1] > s["spread_first_last"][0]  # fast targets spread out
    ilp = next(p for p in pl["points"] if p["planner"] == "ilp")
    assert ilp["planned_objective"]["mean"] > 0 and ilp["tracked_minus_greedy"]["n"] == 3
    low, high = alt["fixed"]
    assert high["tracked"]["mean"] > low["tracked"]["mean"]  # a bigger footprint sees more
    assert high["quality_per_tracked"]["mean"] < low["quality_per_tracked"]["mean"]
    assert high["footprint_radius"] > low["footprint_radius"]
    assert len(alt["free"]) == 2 and all(1.0 <= f["mean_altitude"]["mean"] <= 9.0 for f in alt["free"])
    assert alt["free_higher"]["n"] == 3
    assert set(rob["variants"][0]) == {"variant", "tracked", "more_robots", "slower_targets",
                                       "first_minus_last"}
    json.dumps(st.json_ready({"fig4": f4, "fig5": f5}), allow_nan=False)


def _planner_rows(times):
    return [{"robots": 4, "planner": m, "seed": t, "mean_tracked": 10.0 + t,
             "mean_quality": 1.0, "mean_planned_objective": 2.0, "planner_seconds": sec}
            for m, secs in times.items() for t, sec in enumerate(secs)]


def test_planner_time_interval_stays_positive_with_one_slow_trial():
    """Issue 25: random's planner-time interval went below 0 (the t interval of 3 times)."""
    times = {"greedy": [0.05, 0.06, 0.05], "random": [0.001, 0.002, 0.5]}
    rows = _planner_rows(times)
    pl = st.planners_from_rows({"planners": rows}, methods=tuple(times), robots=(4,),
                               trials=3, rounds=10)
    rand = next(p for p in pl["points"] if p["planner"] == "random")["planner_ms_per_round"]
    assert 0 < rand["low"] <= rand["geometric_mean"] <= rand["high"]
    assert rand["mean"] == pytest.approx(1e3 * (0.001 + 0.002 + 0.5) / 3 / 10)
    assert rand["interval"] == "t on log values" and rand["n"] == 3
    assert st.summary([r for r in rows if r["planner"] == "random"], "planner_ms_per_round")[
        "low"] < 0  # the arithmetic mean's t interval, as before


def test_paired_differences_use_the_shared_seeds():
    a = [{"seed": s, "m": float(s)} for s in range(4)]
    b = [{"seed": s, "m": 0.5 * s} for s in range(1, 5)]
    d = st.paired(a, b, "m")
    assert d["n"] == 3 and d["mean"] == pytest.approx((0.5 + 1.0 + 1.5) / 3)


def test_trial_rows_of_jobs_run_elsewhere_are_run_grids():
    """A sweep's jobs run in another batch give the rows run_grid gives, with each job's own
    labels even when another sweep shares its configuration."""
    from mgc.sim.sweep import trial_jobs

    base, grid = {"rounds": 2, "targets": 8}, {"robots": [1, 2]}
    with Store(":memory:") as store:
        direct = st.run_grid(base, grid, 2, store=store, workers=0)
        jobs = trial_jobs(st.grid_sweep(base, grid, 2).points())
        other = trial_jobs(st.grid_sweep({**base, "robots": 1}, {"planner": ["greedy"]},
                                         2).points())
        rep = run_jobs(jobs + other, store=store, workers=0)
    outcomes = {o.job.key: o for o in rep.outcomes}
    rows = st.trial_rows(jobs, outcomes, base)
    assert [(r["robots"], r["seed"], r["mean_tracked"], r["tracked_by_round"]) for r in rows] \
        == [(r["robots"], r["seed"], r["mean_tracked"], r["tracked_by_round"]) for r in direct]
    shared = st.trial_rows(other, outcomes, {**base, "robots": 1})
    assert [r["planner"] for r in shared] == ["greedy", "greedy"]  # its own coordinates
    with pytest.raises(RuntimeError, match="trials failed"):
        st.trial_rows(jobs, {}, base)


def test_fig5_task_is_one_speeds_trial_and_spread():
    p = st.fig5_params({"rounds": 3, "targets": 10, "planner": "greedy"}, 2, 0.5, 2)
    r = st.fig5_task(p)
    assert len(r["t"]) == len(r["tracked"]) == len(r["spread_mean"]) == 3 * 20 + 1
    assert len(r["round_spread"]) == 2 and len(r["round_spread"][0]) == 3
    json.dumps(r, allow_nan=False)


def test_the_presets_and_their_sweeps():
    quick = st.study_sweeps(st.QUICK)
    assert "fig5" in quick and quick["fig5"][0]["rounds"] == 50 and quick["fig5"][2] == 5
    assert "fig5" not in st.study_sweeps(st.FULL)  # Fig. 4's trials serve
    assert st.fig5_jobs_params(st.QUICK)[0.25]["spread_trials"] == 5
    assert st.fig5_jobs_params(st.FULL)[0.25]["spread_trials"] == 20


def test_the_example_sweep_file_is_valid():
    from mgc.sim.sweep import Sweep

    s = Sweep.from_file(ROOT / "analysis" / "simulation_sweep.toml")
    assert s.trials == 20 and len(s.points()) == 4 * 2 * 20


def test_benchmark_trial_function_reduced():
    path = ROOT / "benchmarks" / "bench_sim.py"
    spec = importlib.util.spec_from_file_location("bench_sim", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    r = module.trial({"robots": 2, "targets": 5, "rounds": 2}, 2)
    assert r["runs"] == 2 and 0 < r["planner_share"] < 1
    assert r["simulated_per_wall"] == pytest.approx(4.0 / r["wall_seconds"])


def test_the_study_is_not_part_of_the_simulator_version(monkeypatch):
    import mgc.sim.sweep as sweep

    before = sweep.simulator_version()
    monkeypatch.setattr(sweep, "_NOT_SIMULATOR", frozenset())
    assert sweep.simulator_version() != before  # study.py would change it


def test_run_study_tiny():
    params = dict(st.QUICK, trials=2, rounds=2, targets=10, robots=(1, 2), speeds=(0.5, 1.0),
                  planners=("greedy", "stay"), planner_robots=(2,), altitudes=(2.0, 4.0),
                  motions=(), estimators=(), robust_robots=(1, 2), robust_speeds=(0.5, 1.0),
                  fig5_rounds=None, fig5_trials=None)
    with Store(":memory:") as store:
        study = st.run_study(params, store=store, workers=0)
    assert set(study) >= {"fig4", "fig5", "planners", "altitude", "robustness", "seconds"}
    table = st.trial_table(study)
    assert {r["study"] for r in table} == {"fig4", "planners", "altitude"}
    assert len(table) == 8 + 4 + 4 + 4  # no robustness variant, no own Fig. 5 trials
