"""What a trial costs: the estimate against what a trial holds, and refusals before work."""

from __future__ import annotations

import resource
import subprocess
import sys
import time

import pytest

from mgc.errors import InvalidArgumentError
from mgc.sim import cost
from mgc.sim.config import SimulationConfig
from mgc.sim.simulation import Simulation


def _cost(**params):
    cfg = SimulationConfig.from_dict(params)
    return cost.estimate(cfg, cfg.components())


def test_the_estimate_grows_with_every_size_and_with_recording():
    base = _cost()
    for name, value in (("robots", 80), ("targets", 500), ("rounds", 500),
                        ("sensing_rate", 100.0), ("round_seconds", 20.0)):
        more = _cost(**{name: value})
        assert more.memory > base.memory and more.work > base.work, name
    cfg = SimulationConfig()
    parts = cfg.components()
    assert cost.estimate(cfg, parts, record_paths=True).memory > base.memory
    assert cost.estimate(cfg, parts, trace=True).trace > 0 == base.trace
    assert base.steps == 50 * 20 + 1


def test_the_estimate_bounds_what_a_trial_holds(tmp_path):
    """The recorded arrays and the trace are no larger than estimated."""
    cfg = SimulationConfig.from_dict({"robots": 5, "targets": 300, "rounds": 4, "sensor": "camera"})
    est = cost.estimate(cfg, cfg.components(), record_paths=True, trace=True)
    res = Simulation(cfg).run(record_paths=True, trace=tmp_path / "t.csv")
    held = sum(a.nbytes for a in (res.robot_paths, res.target_paths, res.radii, res.footprints,
                                  res.in_view, res.tracks_held))
    assert held < est.memory - cost.BASE_BYTES
    assert (tmp_path / "t.csv").stat().st_size < est.trace


@pytest.mark.parametrize("params,name", [
    ({"targets": 10 ** 9}, "targets"), ({"robots": 10 ** 9}, "robots"),
    ({"sensing_rate": 1e9}, "sensing_rate"), ({"round_seconds": 1e6}, "round_seconds"),
    ({"rounds": 10 ** 11}, "rounds"),
])
def test_issue_20_a_trial_beyond_memory_is_refused_naming_its_parameter(params, name):
    cfg = SimulationConfig.from_dict(params)
    t = time.perf_counter()
    with pytest.raises(InvalidArgumentError, match=rf"^{name} = .*: needs about .* of "
                       r"memory, more than the .* allowed \(set MGC_MAX_BYTES"):
        Simulation(cfg)
    assert time.perf_counter() - t < 10


def test_work_is_limited_unless_forced_and_memory_always(monkeypatch):
    cfg = SimulationConfig.from_dict({"rounds": 3 * 10 ** 6})
    with pytest.raises(InvalidArgumentError, match="rounds = 3000000: .*entity-steps.*--force"):
        cost.check(cfg, cfg.components())
    assert cost.check(cfg, cfg.components(), force=True).work > cost.WORK_LIMIT
    monkeypatch.setenv("MGC_MAX_BYTES", str(10 ** 6))
    with pytest.raises(InvalidArgumentError, match="MGC_MAX_BYTES"):
        cost.check(SimulationConfig(), SimulationConfig().components(), force=True)


def test_a_trace_larger_than_the_disk_is_refused(tmp_path, monkeypatch):
    import shutil

    class Usage:
        free = 1000

    monkeypatch.setattr(shutil, "disk_usage", lambda folder: Usage())
    with pytest.raises(InvalidArgumentError, match="--trace = .*disk"):
        cost.check(SimulationConfig(), SimulationConfig().components(),
                   trace=tmp_path / "t.csv")


@pytest.mark.slow
@pytest.mark.parametrize("args", [["--targets", "1000000000"], ["--robots", "1000000000"],
                                  ["--sensing-rate", "1e9"], ["--round-seconds", "1e6"],
                                  ["--param", "rounds=100000000"]])
def test_issue_20_mgc_simulate_refuses_in_one_line_within_little_memory(args, tmp_path):
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    t = time.perf_counter()
    out = subprocess.run([sys.executable, "-m", "mgc", "simulate", *args, "--trace",
                          str(tmp_path / "t.csv")], capture_output=True, text=True, timeout=120)
    assert out.returncode == 2 and out.stderr.count("\n") == 1 and "needs about" in out.stderr
    assert "Traceback" not in out.stderr and not list(tmp_path.iterdir())
    peak = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    assert max(peak, before) < 1024 * 1024  # KB: under 1 GB
    assert time.perf_counter() - t < 60
