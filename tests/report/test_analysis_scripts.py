"""The analysis/ scripts, one per study of the report, are thin wrappers of mgc reproduce
--sections; each runs here with tiny parameters."""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

from mgc.report.reproduce import SECTIONS

from ._checks import check_report_folder
from .conftest import TINY_ADVERSARIAL, TINY_OPTIMUM

ROOT = Path(__file__).resolve().parents[2]
SCRIPTS = {"greedy_vs_optimum": "optimum", "adversarial_study": "adversarial",
           "theory_study": "theory", "sensing_study": "sensing",
           "simulation_study": "simulation"}


def _load(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "analysis" / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_one_script_per_section():
    assert sorted(SCRIPTS.values()) == sorted(SECTIONS)
    for name, key in SCRIPTS.items():
        m = _load(name)
        if name != "simulation_study":  # the Section VI script writes benchmarks/results/
            assert m.SECTION == key
            with pytest.raises(SystemExit) as exc:
                m._section.main(key, ["--help"])
            assert exc.value.code == 0


def test_adversarial_script_tiny(tmp_path):
    res = _load("adversarial_study").run(tmp_path, quick=True, workers=0, formats=("png",),
                                         dpi=30, presets={"adversarial": TINY_ADVERSARIAL})
    assert res["failed_sections"] == [] and [s.key for s in res["report"].sections] == ["adversarial"]
    check_report_folder(tmp_path)


def test_greedy_vs_optimum_script_tiny(tmp_path):
    res = _load("greedy_vs_optimum").run(tmp_path, quick=True, workers=0, formats=("png",),
                                         dpi=30, presets={"optimum": TINY_OPTIMUM})
    assert res["failed_sections"] == [] and [s.key for s in res["report"].sections] == ["optimum"]
    assert res["report"].claims
    check_report_folder(tmp_path)


def test_theory_and_sensing_scripts_tiny(tmp_path, monkeypatch):
    from mgc.sensing import validation as V
    from mgc.theory import study as S

    monkeypatch.setattr(S, "QUICK", {"alphas": (0.5,), "betas": (1.0,), "steps": 30,
                                     "dp_max_steps": 64, "control_factors": (4, 8)})
    monkeypatch.setattr(V, "QUICK_SIZE", {"samples": 40, "fit_samples": 30,
                                          "centroid_samples": 20, "sweep": (59, 100),
                                          "map_grid": 4})
    res = _load("theory_study").run(tmp_path / "t", quick=True, workers=0, formats=("png",),
                                    dpi=30, presets={"theory_ks": (3, 4)})
    assert res["failed_sections"] == []
    claims = [c for _, c in res["report"].claims]
    assert len(claims) == 3 and claims[0].held and claims[1].held
    check_report_folder(tmp_path / "t")
    res = _load("sensing_study").run(tmp_path / "s", quick=True, workers=0, formats=("png",),
                                     dpi=30)
    assert res["failed_sections"] == []
    texts = {c.text: c.held for _, c in res["report"].claims}
    assert any("cannot close" in t for t in texts) and len(texts) == 4
    check_report_folder(tmp_path / "s")


def test_simulation_section_tiny(tmp_path):
    from mgc.report.reproduce import reproduce
    from mgc.sim.study import QUICK

    tiny = dict(QUICK, trials=2, rounds=2, targets=10, robots=(1, 2), speeds=(0.5, 1.0),
                planners=("greedy", "stay"), planner_robots=(2,), altitudes=(2.0, 4.0),
                motions=(), estimators=(), robust_robots=(1, 2), robust_speeds=(0.5, 1.0))
    res = reproduce(tmp_path, quick=True, workers=0, sections=("simulation",),
                    presets={"simulation": tiny}, formats=("png",), dpi=30)
    assert res["failed_sections"] == []
    assert len(res["report"].claims) >= 5
    md, _ = check_report_folder(tmp_path)
    assert "2 trials a point" in md and "sim_fig4.png" in md
