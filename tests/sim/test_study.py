"""The Section VI study (mgc.sim.study, behind analysis/simulation_study.py and the report)
runs end to end on tiny parameters, so it cannot rot; the full study (20 trials a point) is
run by ``mgc reproduce`` and committed."""

from __future__ import annotations

import importlib.util
import json
from pathlib import Path

import pytest

from mgc.studies import Store

ROOT = Path(__file__).resolve().parents[2]


def _load():
    import mgc.sim.study

    return mgc.sim.study


def _load_script():
    path = ROOT / "analysis" / "simulation_study.py"
    spec = importlib.util.spec_from_file_location("simulation_study", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.fixture(scope="module")
def tiny_study():
    st = _load()
    with Store(":memory:") as store:
        kw = dict(trials=3, rounds=4, targets=20, store=store, workers=0)
        f4 = st.fig4(robots=(1, 3), speeds=(0.25, 1.0), **kw)
        f5 = st.fig5(f4, spread_trials=2)
        pl = st.planners(methods=("greedy", "ilp", "stay"), robots=(3,), **kw)
        alt = st.altitude(altitudes=(2.0, 5.0), robots=3, **kw)
        rob = st.robustness(motions=("random-walk",), estimators=(), robots=(1, 3),
                            speeds=(0.25, 1.0), **kw)
    return st, f4, f5, pl, alt, rob


def test_study_tables_claims_and_figures(tiny_study, tmp_path):
    st, f4, f5, pl, alt, rob = tiny_study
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
    cl = st.claims(f4, f5, pl, alt, rob)
    assert {type(c["held"]) for c in cl} <= {bool, type(None)} and len(cl) == 11
    assert next(c for c in cl if "each target seen worse" in c["claim"])["held"]
    md = st.markdown(f4, f5, pl, alt, rob, cl, 1.0, "tiny")
    assert "| claim | held? | evidence |" in md and "## Fig. 4(a)" in md
    for plot, arg, name in ((st.plot_fig4, f4, "f4.svg"), (st.plot_fig5, f5, "f5.png"),
                            (st.plot_planners, pl, "pl.pdf"), (st.plot_altitude, alt, "a.png")):
        assert plot(arg, tmp_path / name).stat().st_size > 1000
    json.dumps(st.json_ready({"fig4": f4, "claims": cl}), allow_nan=False)


def test_paired_differences_use_the_shared_seeds(tiny_study):
    st = tiny_study[0]
    a = [{"seed": s, "m": float(s)} for s in range(4)]
    b = [{"seed": s, "m": 0.5 * s} for s in range(1, 5)]
    d = st.paired(a, b, "m")
    assert d["n"] == 3 and d["mean"] == pytest.approx((0.5 + 1.0 + 1.5) / 3)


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


def test_the_script_is_a_thin_wrapper_of_the_package():
    script = _load_script()
    import mgc.sim.study

    assert script.fig4 is mgc.sim.study.fig4 and callable(script.main)


def test_the_study_is_not_part_of_the_simulator_version(monkeypatch):
    import mgc.sim.sweep as sweep

    before = sweep.simulator_version()
    monkeypatch.setattr(sweep, "_NOT_SIMULATOR", frozenset())
    assert sweep.simulator_version() != before  # study.py would change it


def test_write_simulation_section_tiny(tmp_path):
    import mgc.sim.study as st

    params = dict(st.QUICK, trials=2, rounds=2, targets=10, robots=(1, 2), speeds=(0.5, 1.0),
                  planners=("greedy", "stay"), planner_robots=(2,), altitudes=(2.0, 4.0),
                  motions=(), estimators=(), robust_robots=(1, 2), robust_speeds=(0.5, 1.0))
    with Store(":memory:") as store:
        res = st.write_simulation_section(tmp_path, params=params, store=store, workers=0,
                                          formats=("png", "svg"))
    assert sorted(res["figures"]) == sorted(f"{s}.{e}" for s in st.FIGURES for e in ("png", "svg"))
    for name in res["figures"] + res["tables"]:
        assert (tmp_path / name).stat().st_size > 100
    assert all(c["held"] in (True, False, None) for c in res["claims"])
    assert "| claim | held? | evidence |" in res["markdown"]


def test_a_claim_is_undecided_until_its_intervals_settle():
    """Too few trials (intervals containing 0) are not evidence against a claim: undecided,
    not 'no'; an interval on the wrong side is."""
    st = _load()
    assert st._verdict([1, 1]) is True
    assert st._verdict([1, 0]) is None
    assert st._verdict([1, -1]) is False
    assert st._verdict([1, 1], also=False) is None  # a mean the wrong way, not significant
    assert st._verdict([0, -1], also=False) is False
    assert st._verdict([1, 1], against=[0, 1, 0]) is True  # steps need not all be significant
    assert st._verdict([1, 1], against=[0, -1]) is False   # but none may go significantly wrong
    ci = {"mean": 0.5, "low": -0.1, "high": 1.1}
    assert st._significant(ci) == 0 and st._verdict([st._significant(ci)]) is None
