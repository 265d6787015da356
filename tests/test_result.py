"""Result and Status: derived gap, file round trip, validation of result files."""

from __future__ import annotations

import json

import numpy as np
import pytest

import mgc
from mgc.errors import FormatError
from mgc.result import Result, load_result, relative_gap, save_result


def test_gap_is_derived():
    r = mgc.Result("ilp", mgc.Status.FEASIBLE, objective=9.0, assignment=(0,), bound=10.0)
    assert r.gap == pytest.approx(1 / 10)   # (bound - objective) / max(|objective|, |bound|)
    assert relative_gap(0.0, 0.5) == 1.0 and relative_gap(0.0, 0.0) == 0.0
    assert relative_gap(3.0, 2.0) == 0.0
    for scale in (1e-12, 1.0, 1e12):  # the units of the qualities do not matter
        assert relative_gap(9.0 * scale, 10.0 * scale) == pytest.approx(0.1, rel=1e-12)
    assert mgc.Result("lp", "relaxation", None, None, 3.0).gap is None


def test_round_trip_file(tmp_path):
    inst = mgc.Instance.from_covers([[{0: 1.5}, {1: 1.0}], [{0: 1.0}]], n_targets=2)
    r = mgc.solve(inst, method="lp")
    save_result(r, tmp_path / "r.json")
    back = load_result(tmp_path / "r.json")
    assert back.to_dict() == r.to_dict()
    assert np.array_equal(back.certificate, r.certificate)
    assert back.status is mgc.Status.RELAXATION


@pytest.mark.parametrize("patch, needle", [
    ({"format": "mgc-instance"}, "format"),
    ({"version": 9}, "version"),
    ({"status": "great"}, "status"),
    ({"assignment": [0.5]}, "assignment"),
    ({"objective": "1"}, "objective"),
    ({"certificate": {"kind": "dual", "w": ["a"]}}, "certificate"),
])
def test_bad_result_files(tmp_path, patch, needle):
    inst = mgc.Instance.from_covers([[{0: 1.0}]], n_targets=1)
    doc = mgc.solve(inst, method="greedy").to_dict()
    doc.update(patch)
    (tmp_path / "r.json").write_text(json.dumps(doc))
    with pytest.raises(mgc.FormatError, match=needle):
        load_result(tmp_path / "r.json")


def test_result_is_frozen():
    r = mgc.Result("greedy", "approximate", 1.0, [0], 2.0, certificate=[1.0])
    with pytest.raises(AttributeError):
        r.objective = 3.0  # type: ignore[misc]
    with pytest.raises(ValueError):
        r.certificate[0] = 2.0
    assert r.assignment == (0,) and r.status is mgc.Status.APPROXIMATE


def test_format_versions_1_and_2():
    """Version 2 records the instance's content hash; version-1 files still load (no hash)."""
    import mgc

    inst = mgc.Instance.from_covers([[{0: 1.5}, {1: 1.0}], [{0: 1.0}]], n_targets=2)
    r = mgc.solve(inst, method="greedy")
    doc = r.to_dict()
    assert doc["version"] == 2 and doc["instance_hash"] == inst.content_hash
    assert Result.from_dict(doc).instance_hash == inst.content_hash
    old = {k: v for k, v in doc.items() if k != "instance_hash"} | {"version": 1}
    assert Result.from_dict(old).instance_hash is None
    # a version-1 document's stray key is not trusted as a hash
    assert Result.from_dict(old | {"instance_hash": "x"}).instance_hash is None
    with pytest.raises(FormatError, match="version = 3"):
        Result.from_dict(doc | {"version": 3})
    with pytest.raises(FormatError, match="instance_hash"):
        Result.from_dict(doc | {"instance_hash": 5})


# ------------------------------------------------------------------ issue 20
@pytest.mark.parametrize("doc, ok", [
    ({"objective": 1.0, "upper_bound": 1.5, "gap": 1 / 3}, True),
    ({"objective": 1.0, "upper_bound": 1.5}, True),  # no gap given: nothing to disagree
    ({"objective": None, "upper_bound": 2.0, "gap": None}, True),
    ({"objective": 1.0, "upper_bound": 1.5, "gap": 0.0}, False),
    ({"objective": 1.0, "upper_bound": 1.5, "gap": None}, False),
    ({"objective": 1.0, "upper_bound": 1.5, "gap": "0"}, False),
    ({"objective": 1.0, "upper_bound": 1.5, "gap": True}, False),
    ({"objective": 1.0, "upper_bound": None, "gap": 0.0}, False),
    ({"objective": "1", "upper_bound": 1.5, "gap": 0.5}, False),
])
def test_derived_problems(doc, ok):
    from mgc.result import derived_problems

    assert (derived_problems(doc) == []) is ok


def test_every_result_a_method_writes_has_consistent_derived_fields():
    from mgc.result import derived_problems
    from mgc.solvers import methods

    inst = mgc.Instance.from_covers([[{0: 1.5}, {1: 1.0}], [{0: 1.0}]], n_targets=2)
    for method in methods():
        assert derived_problems(mgc.solve(inst, method=method).to_dict()) == [], method
