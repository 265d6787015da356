"""Instance: construction, validation (every listed bad input), immutability, views."""

from __future__ import annotations

import os
import pickle

import numpy as np
import pytest

import mgc
from mgc.errors import InvalidArgumentError, InvalidInstanceError
from mgc.instance import Instance


def small() -> mgc.Instance:
    return mgc.Instance.from_covers([[{0: 1.5, 2: 0.25}, {1: 1.0}], [{0: 1.0}]], n_targets=3,
                                    name="small", meta={"seed": 1})


def test_shapes_and_views():
    inst = small()
    assert (inst.n_robots, inst.n_candidates, inst.n_targets, inst.nnz) == (2, 3, 3, 4)
    assert inst.offsets.tolist() == [0, 2, 3]
    assert inst.robot_of.tolist() == [0, 0, 1]
    assert inst.trajectory_counts.tolist() == [2, 1]
    t, q = inst.trajectory(0, 0)
    assert t.tolist() == [0, 2] and q.tolist() == [1.5, 0.25]
    assert inst.qualities.toarray().tolist() == [[1.5, 0, 0.25], [0, 1.0, 0], [1.0, 0, 0]]
    assert inst.total_weight == 1.5 + 1.0 + 0.25
    assert inst.robot_names == ("r0", "r1") and inst.trajectory_names == ("x0", "x1", "x0")
    assert inst.target_names is None and inst.target_name(2) == "t2"
    assert inst.meta == {"seed": 1}


def test_dense_and_covers_agree():
    dense = [np.array([[1.5, 0, 0.25], [0, 1.0, 0]]), np.array([[1.0, 0, 0]])]
    other = mgc.Instance.from_dense(dense, name="small", meta={"seed": 1})
    assert other == small()
    assert other.content_hash == small().content_hash
    cube = mgc.Instance.from_dense(np.ones((2, 3, 4)))
    assert (cube.n_robots, cube.n_candidates, cube.nnz) == (2, 6, 24)


def test_covers_sorted_and_zero_entries_kept():
    inst = mgc.Instance.from_covers([[{2: 1.0, 0: 0.0}]], n_targets=3)
    assert inst.indices.tolist() == [0, 2] and inst.data.tolist() == [0.0, 1.0]


def test_immutable():
    inst = small()
    with pytest.raises(AttributeError):
        inst.name = "x"  # type: ignore[misc]
    for arr in (inst.data, inst.indices, inst.indptr, inst.offsets, inst.robot_of):
        with pytest.raises(ValueError):
            arr[0] = 0
    meta = inst.meta
    meta["seed"] = 99
    assert inst.meta == {"seed": 1}
    with pytest.raises(ValueError):
        inst.qualities.data[0] = 7.0


def test_pickle_round_trip():
    inst = small()
    assert pickle.loads(pickle.dumps(inst)) == inst


@pytest.mark.parametrize(
    "robots, n_targets, field, value",
    [
        ([[{0: float("nan")}]], 1, "robots[0].trajectories[0].covers[0]", float("nan")),
        ([[{0: float("inf")}]], 1, "robots[0].trajectories[0].covers[0]", float("inf")),
        ([[{0: -0.5}]], 1, "robots[0].trajectories[0].covers[0]", -0.5),
        ([[{0: "high"}]], 1, "robots[0].trajectories[0].covers[0]", "high"),
        ([[{0: True}]], 1, "robots[0].trajectories[0].covers[0]", True),
        ([[{3: 1.0}]], 2, "robots[0].trajectories[0].covers", 3),
        ([[{-1: 1.0}]], 2, "robots[0].trajectories[0].covers", -1),
        ([], 1, "robots", []),
        ([[{0: 1.0}], []], 1, "robots[1].trajectories", []),
        ([[{0: 1.0}]], -1, "n_targets", -1),
    ],
)
def test_rejected_with_field_and_value(robots, n_targets, field, value):
    with pytest.raises(InvalidInstanceError) as info:
        mgc.Instance.from_covers(robots, n_targets=n_targets)
    err = info.value
    assert err.field == field
    assert repr(value) in str(err) or str(value) in str(err)


def test_same_target_twice_in_one_trajectory():
    with pytest.raises(InvalidInstanceError, match="twice"):
        mgc.Instance.from_csr([0, 2], [1, 1], [1.0, 2.0], [0, 1], 3)


def test_sizes_that_cannot_fit_in_memory(monkeypatch):
    with pytest.raises(InvalidInstanceError, match="at most"):
        mgc.Instance.from_covers([[{0: 1.0}]], n_targets=10**12)
    monkeypatch.setenv("MGC_MAX_BYTES", str(10**6))
    with pytest.raises(InvalidInstanceError, match="GiB"):
        mgc.Instance.from_covers([[{0: 1.0}]], n_targets=10**6)


def test_dense_validation():
    with pytest.raises(InvalidInstanceError, match=r"qualities\[0\]\[0\]\[1\]"):
        mgc.Instance.from_dense([[[0.0, -1.0]]])
    with pytest.raises(InvalidInstanceError, match="columns"):
        mgc.Instance.from_dense([np.zeros((1, 2)), np.zeros((1, 3))])
    with pytest.raises(InvalidInstanceError, match="at least one trajectory"):
        mgc.Instance.from_dense([np.zeros((0, 2))])
    with pytest.raises(InvalidInstanceError):
        mgc.Instance.from_dense([[["a", 1.0]]])


def test_names_validated():
    with pytest.raises(InvalidInstanceError, match="robot_names"):
        mgc.Instance.from_covers([[{0: 1.0}]], n_targets=1, robot_names=["a", "b"])
    with pytest.raises(InvalidInstanceError, match="meta"):
        mgc.Instance.from_covers([[{0: 1.0}]], n_targets=1, meta={"x": float("nan")})


def test_assignment_checks():
    inst = small()
    assert inst.check_assignment([1, 0]).tolist() == [1, 0]
    assert inst.candidates_of([1, 0]).tolist() == [1, 2]
    with pytest.raises(InvalidArgumentError, match=r"assignment\[1\]"):
        inst.check_assignment([0, 1])
    with pytest.raises(InvalidArgumentError, match="one trajectory for each"):
        inst.check_assignment([0])
    with pytest.raises(InvalidArgumentError, match="integers"):
        inst.check_assignment([0.5, 0])


def test_content_hash_ignores_names():
    a = small()
    b = mgc.Instance.from_covers([[{0: 1.5, 2: 0.25}, {1: 1.0}], [{0: 1.0}]], n_targets=3,
                                 robot_names=["a", "b"])
    c = mgc.Instance.from_covers([[{0: 1.5, 2: 0.25}, {1: 1.0}], [{0: 1.25}]], n_targets=3)
    assert a.content_hash == b.content_hash != c.content_hash


def test_restrict_keeps_robots_and_maps_back():
    inst = mgc.Instance.from_covers([[{0: 1.0}, {1: 2.0}, {2: 3.0}], [{0: 1.0}, {2: 0.5}]],
                                    n_targets=3)
    sub, kept = inst.restrict([False, True, True, True, False])
    assert sub.n_robots == 2 and sub.n_candidates == 3
    assert [k.tolist() for k in kept] == [[1, 2], [0]]
    assert sub.trajectory(0, 1)[1].tolist() == [3.0]
    assert mgc.evaluate(sub, [1, 0]) == mgc.evaluate(inst, [kept[0][1], kept[1][0]])
    with pytest.raises(InvalidArgumentError, match="keep a trajectory"):
        inst.restrict([True, True, True, False, False])
    with pytest.raises(InvalidArgumentError, match="shape"):
        inst.restrict([True])


def test_cached_facts_match_a_direct_count():
    # robot 0: {0: 1, 1: 0 (explicit zero)}, {2: 1}; robot 1: {0: 2}, {}; robot 2: {0: 1, 2: 1}
    inst = mgc.Instance.from_covers([[{0: 1.0, 1: 0.0}, {2: 1.0}], [{0: 2.0}, {}],
                                     [{0: 1.0, 2: 1.0}]], n_targets=3)
    assert inst.entry_candidate.tolist() == [0, 0, 1, 2, 4, 4]
    assert inst.entry_robot.tolist() == [0, 0, 0, 1, 2, 2]
    targets, robots, counts = inst.target_robot_pairs
    assert list(zip(targets.tolist(), robots.tolist(), counts.tolist())) == [
        (0, 0, 1), (0, 1, 1), (0, 2, 1), (2, 0, 1), (2, 2, 1)]
    assert inst.robots_per_target.tolist() == [3, 0, 2]   # the zero quality does not count
    assert inst.shared_targets.tolist() == [True, False, True]
    for arr in (inst.entry_candidate, inst.entry_robot, inst.robots_per_target,
                inst.shared_targets, *inst.target_robot_pairs):
        assert not arr.flags.writeable


# ------------------------------------------------------------------ the dynamic range
def test_qualities_whose_sum_would_overflow_are_refused():
    """Issue 11/15: qualities of 1e308 made greedy's kernel index out of bounds (SIGSEGV);
    the loader refuses them with one line naming the field and value."""
    from mgc.instance import MAX_TOTAL_QUALITY

    with pytest.raises(InvalidInstanceError, match=r"robots\[0\].trajectories\[0\].covers = 1e\+308"):
        Instance.from_covers([[{0: 1e308}]], n_targets=1)
    with pytest.raises(InvalidInstanceError, match="qualities = .*their sum must be at most 1e\\+300"):
        Instance.from_covers([[{0: 6e299, 1: 6e299}]], n_targets=2)
    ok = Instance.from_covers([[{0: 4e299, 1: 4e299}], [{0: 1e-300}]], n_targets=2)
    assert ok.total_weight <= MAX_TOTAL_QUALITY
    with pytest.raises(InvalidInstanceError, match="qualities"):
        Instance.from_dense(np.full((2, 2, 2), 3e299))


def test_the_limit_applies_to_files(tmp_path):
    import json

    import mgc

    path = tmp_path / "huge.json"
    path.write_text(json.dumps({"format": "mgc-instance", "version": 1, "n_targets": 1,
                                "robots": [{"trajectories": [{"covers": [[0, 1e308]]}]}]}))
    with pytest.raises(InvalidInstanceError, match="huge.json.*covers = 1e\\+308"):
        mgc.load(path)


def test_exact_grid():
    assert Instance.from_covers([[{0: 1.0, 1: 3.0}], [{0: 0.5}]], n_targets=2).exact_grid > 0
    assert Instance.from_covers([[{0: 0.1, 1: 0.2}], [{2: 0.3}]], n_targets=3).exact_grid == 0.0
    # a single quality is a multiple of its own ulp: its sums (itself) are exact
    assert Instance.from_covers([[{0: 0.1}]], n_targets=1).exact_grid > 0
    assert Instance.from_covers([[{}]], n_targets=1).exact_grid == 1.0


# ------------------------------------------------------------------ issue 20
@pytest.mark.parametrize("scale", [5e-324, 2.0**-1070, 2.0**-1030, 2.0**-980, 2.0**-500, 1.0, 2.0**900])
def test_exact_grid_over_the_whole_double_range(scale):
    """A total weight below 2^-972 overflowed 2**52 / T (OverflowError in every solver)."""
    inst = Instance.from_covers([[{0: 3 * scale, 1: scale}], [{0: 2 * scale}]], n_targets=2)
    p = inst.exact_grid_exponent
    assert p is not None and inst.exact_grid > 0
    assert np.all(np.ldexp(inst.data, p) == np.floor(np.ldexp(inst.data, p)))
    assert np.ldexp(float(np.sum(inst.data)), p) <= 2**52
    assert inst.exact_grid == (np.ldexp(1.0, p) if p <= 1023 else float("inf"))
    off = Instance.from_covers([[{0: 0.1 * scale, 1: 0.2 * scale}], [{2: 0.3 * scale}]], n_targets=3)
    if scale >= 2.0**-500:  # off the grid (tiny: every float is a multiple of the subnormal step)
        assert off.exact_grid_exponent is None and off.exact_grid == 0.0


@pytest.mark.parametrize("assignment, match", [
    ([10**30, 0], r"assignment\[0\] = 1000000000000000000000000000000: robot 0 has"),
    ([-(2**70), 0], r"assignment\[0\] = -1180591620717411303424: robot 0 has"),
    ([2**63, 0], r"assignment\[0\] = 9223372036854775808: robot 0 has"),
    ([1e300, 0], r"assignment\[0\] = 10000000000000000525.*: robot 0 has"),
    ([0.5, 0], "entries must be integers"), ([float("nan"), 0], "entries must be integers"),
    (["1", 0], "entries must be integers"), ([None, 0], "entries must be integers"),
])
def test_an_assignment_of_any_size_is_one_error(assignment, match):
    """Issue 20: an assignment index of 10^30 crashed verify (OverflowError)."""
    inst = Instance.from_covers([[{0: 1.0}, {1: 0.5}], [{0: 1.0}]], n_targets=2)
    with pytest.raises(InvalidArgumentError, match=match):
        inst.check_assignment(assignment)
    assert inst.check_assignment([1.0, 0.0]).tolist() == [1, 0]


@pytest.mark.parametrize("value, ok", [("1000000", True), ("1e9", True), (str(2**60), True),
                                       (str(10**29), False), ("0", False), ("-5", False),
                                       ("lots", False), ("1e400", False), ("nan", False),
                                       ("1.5", False)])
def test_the_memory_budget_setting_is_checked(monkeypatch, value, ok):
    """Issue 20: MGC_MAX_BYTES of 10^29 crashed everything."""
    from mgc.instance import MAX_BUDGET_BYTES, memory_budget_bytes

    monkeypatch.setenv("MGC_MAX_BYTES", value)
    if ok:
        assert 1 <= memory_budget_bytes() <= MAX_BUDGET_BYTES
    else:
        with pytest.raises(InvalidArgumentError, match="MGC_MAX_BYTES"):
            memory_budget_bytes()


def test_the_memory_budget_counts_what_the_process_holds(monkeypatch):
    from mgc import instance as module

    monkeypatch.delenv("MGC_MAX_BYTES", raising=False)
    monkeypatch.setattr(module, "_available_bytes", lambda: 2**30)
    monkeypatch.setattr(module, "_resident_bytes", lambda: 2**29)
    physical = os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") * 3 // 4
    assert module.memory_budget_bytes() == min(physical, 2**30 + 2**29)
