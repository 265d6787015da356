"""Jobs: keys, validation, and execute() turning failures into error outcomes."""

from __future__ import annotations

import pytest

import mgc
from mgc.errors import InvalidArgumentError
from mgc.studies import jobs as jobs_mod
from mgc.studies.jobs import Job, canonical_json, execute, input_key, resolve_task


def _inst(name: str = "", meta=None) -> mgc.Instance:
    return mgc.Instance.from_covers([[{0: 1.5}, {1: 1.0}], [{0: 1.0}]], n_targets=2,
                                    name=name, meta=meta)


def test_key_depends_on_content_options_limit_version_not_names_or_labels():
    a = Job("solve", _inst("a", {"x": 1}), {"method": "greedy"}, labels={"file": "a.json"})
    b = Job("solve", _inst("b"), {"method": "greedy"}, labels={"file": "b.json"})
    assert a.key == b.key and a.input_key == "instance:" + _inst().content_hash
    others = [
        Job("solve", _inst(), {"method": "ilp"}),
        Job("solve", _inst(), {"method": "greedy"}, time_limit=1.0),
        Job("solve", _inst(), {"method": "greedy"}, version="0.0.0"),
        Job("solve", mgc.Instance.from_covers([[{0: 2.0}]], n_targets=1), {"method": "greedy"}),
        Job("mgc.studies.tasks:solve", _inst(), {"method": "greedy"}),
    ]
    assert len({a.key, *(j.key for j in others)}) == 1 + len(others)
    assert a.method == "greedy" and a.version == mgc.__version__


def test_parameter_inputs_are_keyed_by_canonical_json():
    assert input_key({"b": 1, "a": [1, 2]}) == input_key({"a": [1, 2], "b": 1})
    assert input_key({"a": 1}) != input_key({"a": 2})
    assert canonical_json({"b": 1, "a": 2}) == '{"a":2,"b":1}'


@pytest.mark.parametrize("kwargs, field", [
    ({"task": "no-such-task"}, "task"),
    ({"task": ""}, "task"),
    ({"options": {"x": float("nan")}}, "options"),
    ({"options": {"x": object()}}, "options"),
    ({"options": [1]}, "options"),
    ({"time_limit": 0}, "time_limit"),
    ({"time_limit": -1.0}, "time_limit"),
    ({"time_limit": float("inf")}, "time_limit"),
    ({"labels": {"x": {1, 2}}}, "labels"),
])
def test_bad_jobs_are_clear_errors(kwargs, field):
    args = {"task": "solve", "input": {"p": 1}, **kwargs}
    with pytest.raises(InvalidArgumentError) as info:
        Job(args.pop("task"), args.pop("input"), **args)
    assert info.value.field == field


def test_bad_input_is_a_clear_error():
    with pytest.raises(InvalidArgumentError, match="JSON"):
        Job("solve", object())


def test_resolve_task():
    assert resolve_task("solve").__name__ == "solve"
    assert resolve_task("math:sqrt")(4.0) == 2.0
    with pytest.raises(InvalidArgumentError, match="cannot be imported"):
        resolve_task("mgc.nowhere:f")


def test_execute_solve_record():
    out = execute(Job("solve", _inst(), {"method": "brute-force"}))
    assert out["ok"] and out["error"] is None
    rec = out["record"]
    assert rec["objective"] == 2.0 and rec["status"] == "optimal"
    assert rec["instance"]["content_hash"] == _inst().content_hash
    assert mgc.Result.from_dict(rec).objective == 2.0


@pytest.mark.parametrize("job, message", [
    (Job("solve", _inst(), {"method": "nope"}), "InvalidArgumentError: method = 'nope'"),
    (Job("math:sqrt", -1.0), "ValueError: math domain error"),
    (Job("math:sqrt", 4.0), "TypeError: task 'math:sqrt' returned float, not a dict"),
    (Job("json:loads", '{"x": NaN}'), "ValueError"),
    (Job("mgc.nowhere:f", 1), "InvalidArgumentError"),
])
def test_execute_turns_failures_into_error_outcomes(job, message):
    out = execute(job)
    assert not out["ok"] and out["record"] is None
    assert out["error"].startswith(message)


def test_hard_time_limit_stops_a_runaway_job(monkeypatch):
    monkeypatch.setattr(jobs_mod, "HARD_LIMIT_FACTOR", 0.0)
    monkeypatch.setattr(jobs_mod, "HARD_LIMIT_GRACE", 0.2)
    out = execute(Job("time:sleep", 30, time_limit=1.0))
    assert not out["ok"] and out["error"] == "JobTimeout: hard time limit exceeded"
    assert out["seconds"] < 10


def test_time_limit_is_passed_to_tasks_that_take_it():
    out = execute(Job("solve", _inst(), {"method": "ilp"}, time_limit=5.0))
    assert out["ok"] and out["record"]["status"] == "optimal"
