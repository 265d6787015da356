"""The simulator's registry: ``mgc simulate --help``, the config checks and the registry agree;
a component given as an object runs; a registered third-party component runs by name through
the config and the command line, and an installed plugin through its entry point."""

from __future__ import annotations

import argparse
import dataclasses
import json
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import mgc.sim.registry as registry
from mgc.cli import build_parser, main
from mgc.errors import InvalidArgumentError, MGCError
from mgc.params import Param
from mgc.sim import Simulation, SimulationConfig
from mgc.sim.config import Components
from mgc.sim.registry import Component, register_component, unregister_component
from mgc.sim.sensors import DiscSensor


def _simulate_parser():
    sub = next(a for a in build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    return sub.choices["simulate"]


def _options(parser):
    return {a.dest: a for a in parser._actions if a.option_strings and a.dest != "help"}


@pytest.fixture
def clean():
    """Registered components and the plugin cache are put back after the test."""
    registered = dict(registry._REGISTERED)
    plugins = registry._PLUGINS
    yield
    registry._REGISTERED.clear()
    registry._REGISTERED.update(registered)
    registry._PLUGINS = plugins


# ------------------------------------------------------------------ one description
def test_the_roles_are_the_parts():
    assert [f.name for f in dataclasses.fields(Components)] == registry.roles()
    for name in registry.roles():
        r = registry.role(name)
        base = r.load_base()
        assert isinstance(base, type) and (r.selector is None or
                                           registry.parameter(r.selector).group == name)
        for comp in registry.components(name).values():
            assert comp.role == name and comp.summary


def test_every_component_builds_an_instance_of_its_base_from_the_defaults():
    values = SimulationConfig().check().values()
    for name in registry.roles():
        base = registry.role(name).load_base()
        comps = list(registry.components(name).values())
        if name == "planner":
            comps.append(registry.component("planner", "greedy"))
        for comp in comps:
            assert set(comp.reads()) <= set(values), (name, comp.name)
            needs = {"acceleration-limited": {"max_accel": 1.0}, "range": {"comm_range": 5.0}}
            part = comp.build({**values, **needs.get(comp.name, {})})
            assert isinstance(part, base), (name, comp.name)


def test_help_config_checks_and_registry_agree():
    """Every parameter has an option whose help lists what the config accepts, and the
    config accepts exactly the registry's names."""
    options = _options(_simulate_parser())
    params = registry.parameters()
    cli_own = {"param", "config", "json", "trace", "links", "plot", "dpi", "round", "footprints",
               "animate", "speed", "force"}
    assert set(options) - cli_own == {p.name for p in params}
    assert SimulationConfig.names() == [*SimulationConfig.field_names(),
                                        *(p.name for p in params
                                          if p.name not in SimulationConfig.field_names())]
    assert SimulationConfig.from_dict({}) == SimulationConfig().check()  # the defaults pass
    for p in params:
        action = options[p.name]
        assert action.option_strings[0] == p.flag and action.default is None
        assert p.help.split(" (")[0] in " ".join(action.help.split())
        assert getattr(SimulationConfig(), p.name) == p.default
    for r in map(registry.role, registry.roles()):
        if r.selector is None:
            continue
        text = " ".join(options[r.selector].help.split())
        own = list(registry.components(r.name))
        for name in (registry.names(r.name) if r.name != "planner" else own):
            assert name in text, (r.selector, name)
            cfg = SimulationConfig.from_dict({r.selector: name,
                                              **({"max_accel": 1.0} if name ==
                                                 "acceleration-limited" else {}),
                                              **({"comm_range": 5.0} if name == "range"
                                                 else {})})
            assert registry.selected(r.name, cfg.values()) == name
        with pytest.raises(InvalidArgumentError) as info:
            SimulationConfig.from_dict({r.selector: "no-such-component"})
        assert info.value.field == r.selector
        listed = registry.names(r.name)
        assert all(n in str(info.value) for n in listed[:3])


def test_the_parameters_and_components_tables_are_the_docs():
    params = registry.parameters_table()
    for p in registry.parameters():
        assert f"| `{p.name}` | {p.group} |" in params
    comps = registry.components_table()
    assert "| sensor | `camera` |" in comps and "`fov`" in comps
    assert "| planner | `<mgc.solve method>` |" in comps
    doc = SimulationConfig.__doc__  # the same rows as an RST list table (Sphinx reads it)
    assert ".. list-table::" in doc and "* - ``window``\n         - estimator\n         - int\n" \
        "         - ``5``" in doc


def test_unknown_roles_parameters_and_components_are_one_clear_error():
    with pytest.raises(InvalidArgumentError, match="unknown role; known: world"):
        registry.role("radio")
    with pytest.raises(InvalidArgumentError, match="unknown parameter; known: robots"):
        registry.parameter("windows")
    with pytest.raises(InvalidArgumentError, match="unknown sensor component; known: disc"):
        registry.component("sensor", "lidar")
    with pytest.raises(InvalidArgumentError, match="unknown planner; known: greedy"):
        registry.component("planner", "lp")  # a relaxation gives no assignment


# ------------------------------------------------------------------ objects
class WideDisc(DiscSensor):
    """A disc sensor that sees `spread` times further (a user's own sensor)."""

    name = "wide"

    def __init__(self, fov: float = 60.0, spread: float = 1.5) -> None:
        super().__init__(fov)
        self.spread = spread

    def radius(self, z):
        return super().radius(z) * self.spread

    def pairs(self, robots, targets):
        from mgc.sim._pairs import near_pairs

        return near_pairs(robots[:, :2], targets, self.radius(robots[:, 2]))

    def visible(self, poses, points):
        d2 = ((points[..., :2] - poses[..., :2]) ** 2).sum(-1)
        r = self.radius(poses[..., 2])
        return d2 <= r * r

    def describe(self):
        return {**super().describe(), "spread": self.spread}


def test_a_user_defined_component_object_runs_in_a_simulation():
    cfg = SimulationConfig(robots=3, targets=20, rounds=3, seed=4)
    plain = Simulation(cfg).run()
    wide = Simulation(cfg, sensor=WideDisc(spread=1.5)).run()
    assert wide.summary["mean_tracked"] > plain.summary["mean_tracked"]
    assert wide.description["components"]["sensor"]["spread"] == 1.5
    assert wide.description["footprint_radius"] == pytest.approx(
        1.5 * plain.description["footprint_radius"])
    assert "components" not in plain.description
    # the same parts as objects give the config's trial, number for number
    parts = cfg.components()
    again = Simulation(cfg, sensor=parts.sensor, estimator=parts.estimator,
                       planner=parts.planner, targets=parts.targets).run()
    assert again.summary["mean_tracked"] == plain.summary["mean_tracked"]
    assert again.rounds[1]["planned_objective"] == plain.rounds[1]["planned_objective"]


def test_parts_of_the_wrong_kind_and_unknown_parts_are_refused():
    with pytest.raises(InvalidArgumentError, match="targets = 20: must be a "
                                                   "mgc.sim.targets.TargetMotion"):
        Simulation(SimulationConfig(), targets=20)
    with pytest.raises(InvalidArgumentError, match="world.*smaller than a footprint"):
        Simulation(SimulationConfig(world=20.0), sensor=WideDisc(spread=6.0))
    with pytest.raises(InvalidArgumentError, match="radio.*not a part"):
        SimulationConfig().components(radio=object())
    with pytest.raises(InvalidArgumentError, match="must be a SimulationConfig"):
        Simulation({"robots": 2})
    assert Simulation.from_config({"robots": 2, "rounds": 1}).config.robots == 2


# ------------------------------------------------------------------ third-party, by name
def _positive_spread(value, checked):
    if not isinstance(value, (int, float)) or value <= 0:
        raise InvalidArgumentError("wide_spread", value, "must be > 0")
    return float(value)


def _wide_component():
    def wide(fov: float, wide_spread: float) -> WideDisc:
        return WideDisc(fov, wide_spread)

    return Component("sensor", "wide", wide, "a disc `wide_spread` times wider",
                     params=(Param("wide_spread", "float", 1.5, "how much wider the disc is",
                                   check=_positive_spread, group="sensor"),))


def test_a_registered_component_runs_by_name_through_the_config_and_the_cli(clean, capsys):
    register_component(_wide_component())
    assert "wide" in registry.names("sensor") and "wide_spread" in SimulationConfig.names()
    cfg = SimulationConfig.from_dict({"robots": 3, "targets": 20, "rounds": 3, "seed": 4,
                                      "sensor": "wide", "wide_spread": 2.0})
    assert cfg.wide_spread == 2.0 and cfg.to_dict()["wide_spread"] == 2.0
    assert SimulationConfig.from_dict(cfg.to_dict()) == cfg
    res = Simulation(cfg).run()
    assert res.description["footprint_radius"] == pytest.approx(2 * 2.0207, abs=1e-3)
    with pytest.raises(InvalidArgumentError, match="wide_spread = -1"):
        SimulationConfig.from_dict({"sensor": "wide", "wide_spread": -1})
    # its option, help and names come from the registry too
    assert main(["simulate", "--robots", "3", "--targets", "20", "--rounds", "3", "--seed", "4",
                 "--sensor", "wide", "--wide-spread", "2", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["summary"] == {**res.summary, "wall_seconds": doc["summary"]["wall_seconds"],
                              "planner_seconds": doc["summary"]["planner_seconds"]}
    assert main(["simulate", "--rounds", "1", "--sensor", "wide", "-p", "wide_spread=3",
                 "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["config"]["wide_spread"] == 3.0
    with pytest.raises(SystemExit):
        main(["simulate", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "--wide-spread WIDE_SPREAD how much wider the disc is (default: 1.5)" in text
    assert "one of disc, camera, wide" in text
    # the same name twice, a parameter that clashes, mgc's own name: refused
    with pytest.raises(InvalidArgumentError, match="registered already"):
        register_component(_wide_component())
    with pytest.raises(InvalidArgumentError, match="is a parameter already"):
        register_component(Component("sensor", "other", WideDisc,
                                     params=(Param("fov", "int", 3),)))
    with pytest.raises(InvalidArgumentError, match="mgc's own"):
        register_component(Component("sensor", "disc", WideDisc))
    unregister_component("sensor", "wide")
    with pytest.raises(InvalidArgumentError, match="unknown parameter"):
        SimulationConfig.from_dict({"wide_spread": 2.0})


def test_cli_values_for_any_parameter_are_checked(capsys):
    assert main(["simulate", "-p", "windw=3"]) == 2
    assert "windw" in capsys.readouterr().err
    assert main(["simulate", "--param", "window"]) == 2
    assert "NAME=VALUE" in capsys.readouterr().err
    assert main(["simulate", "--param", "window=five"]) == 2
    assert "--param window = 'five': must be an integer" in capsys.readouterr().err


def _fake_plugin(tmp_path, body: str, value: str) -> None:
    (tmp_path / "mgc_fake_sim_plugin.py").write_text(textwrap.dedent(body))
    dist = tmp_path / "mgc_fake_sim_plugin-1.0.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: mgc-fake-sim-plugin\n"
                                   "Version: 1.0\n")
    (dist / "entry_points.txt").write_text(f"[{registry.ENTRY_POINT_GROUP}]\n{value}\n")


def test_an_installed_plugin_is_found_by_name_and_loaded_when_needed(clean, tmp_path,
                                                                     monkeypatch, capsys):
    _fake_plugin(tmp_path, """
        from mgc.params import Param
        from mgc.sim.planners import StayPlanner
        from mgc.sim.registry import Component

        class Still(StayPlanner):
            name = "still"

        RECORD = Component("planner", "still", Still, "every robot stays (a plugin)",
                           params=(Param("still_note", "str", "", "a note", group="planner"),))
        """, "planner.still = mgc_fake_sim_plugin:RECORD\nsensor.broken = "
             "mgc_fake_sim_plugin:NOTHING")
    monkeypatch.syspath_prepend(str(tmp_path))
    monkeypatch.delitem(sys.modules, "mgc_fake_sim_plugin", raising=False)
    registry._PLUGINS = None
    assert "still" in registry.names("planner")
    assert "mgc_fake_sim_plugin" not in sys.modules  # listed without importing it
    res = Simulation(SimulationConfig.from_dict({"planner": "still", "rounds": 2,
                                                 "still_note": "hi"})).run()
    assert {r["planner_status"] for r in res.rounds} == {"approximate"}
    assert main(["simulate", "--planner", "still", "--rounds", "1", "-p", "still_note=x",
                 "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["config"]["planner"] == "still"
    with pytest.raises(MGCError, match="broken.*cannot be loaded"):
        registry.component("sensor", "broken")


def test_help_imports_no_numpy():
    code = ("import sys; from mgc.cli.simulate import configure; import argparse; "
            "configure(argparse.ArgumentParser()); import mgc.sim.config; "
            "print('numpy' in sys.modules, 'importlib.metadata' in sys.modules)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["False", "False"]


def test_extra_parameters_are_canonical():
    cfg = SimulationConfig.from_dict({"objective": "quality", "robot_motion": None})
    assert cfg == SimulationConfig() and "objective" not in cfg.to_dict()
    assert cfg.objective == "quality" and cfg.robot_motion is None
    accel = SimulationConfig.from_dict({"max_accel": 0.5, "rounds": 1})
    assert type(accel.components().robot_motion).__name__ == "AccelerationLimited"
    with pytest.raises(InvalidArgumentError, match="max_accel"):
        SimulationConfig.from_dict({"robot_motion": "acceleration-limited"}).components()
    assert np.isclose(SimulationConfig().replace(objective="quality", robots=3).robots, 3)
    with pytest.raises(AttributeError):
        SimulationConfig().no_such_parameter  # noqa: B018
