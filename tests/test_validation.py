"""mgc.validation: one message per kind of bad argument, always naming the field."""

from __future__ import annotations

import re

import pytest

from mgc import validation as v
from mgc.errors import InvalidArgumentError, InvalidInstanceError


@pytest.mark.parametrize("call, match", [
    (lambda: v.check_int("k", 1.5), "k = 1.5: must be an integer"),
    (lambda: v.check_int("k", True), "must be an integer"),
    (lambda: v.check_int("k", -1, minimum=0), "must be >= 0"),
    (lambda: v.check_int("k", 9, maximum=3), "must be <= 3"),
    (lambda: v.check_float("x", float("nan")), "must be finite"),
    (lambda: v.check_float("x", "1"), "must be a number"),
    (lambda: v.check_float("x", 0.0, minimum=0, strict_minimum=True), "must be > 0"),
    (lambda: v.check_positive("speed", -2), "speed = -2"),
    (lambda: v.check_time_limit(0), "time_limit = 0"),
    (lambda: v.check_time_limit(float("inf")), "seconds > 0"),
    (lambda: v.check_probability("p", 1.5), "must be <= 1"),
    (lambda: v.check_choice("motion", "zigzag", ("radial", "grid4")), "radial, grid4"),
    (lambda: v.check_bool("flag", 1), "true or false"),
])
def test_bad_arguments_name_field_and_value(call, match):
    with pytest.raises(InvalidArgumentError, match=match) as info:
        call()
    assert not isinstance(info.value, InvalidInstanceError)


def test_good_arguments_come_back_canonical():
    assert v.check_int("k", 3.0) == 3 and isinstance(v.check_int("k", 3.0), int)
    assert v.check_time_limit(2) == 2.0 and v.check_time_limit(None) is None
    assert v.check_choice("c", "a", ["a"]) == "a" and v.check_bool("b", False) is False


def test_errors_pickle_with_their_fields():
    import pickle

    err = pickle.loads(pickle.dumps(InvalidArgumentError("workers", -1, "must be >= 0", source="cli")))
    assert (err.field, err.value, err.reason, err.source) == ("workers", -1, "must be >= 0", "cli")
    assert str(err) == "cli: workers = -1: must be >= 0"


# ------------------------------------------------------------------ issue 20
def test_check_budget_names_the_parameter_the_estimate_and_the_limit():
    from mgc.validation import check_budget

    check_budget("--sizes", "2x2x2", need=8, limit=10, unit="entries")
    with pytest.raises(InvalidArgumentError) as info:
        check_budget("--sizes", "9x9x9", need=729, limit=10, unit="entries", what="work",
                     override="give --force")
    assert str(info.value) == ("--sizes = '9x9x9': needs about 729 entries of work, more than "
                               "the 10 allowed (give --force)")
    with pytest.raises(InvalidArgumentError, match="about 2.0 GiB of memory, more than the 1.0 GiB"):
        check_budget("files", 3, need=2 * 2**30, limit=2**30)


@pytest.mark.parametrize("values, bad", [([0.0, 1e150, -1e150], None), ([1e151], "x[0]"),
                                         ([[0, 1], [float("inf"), 0]], "x[1][0]"),
                                         ([float("nan")], "x[0]"), ([-1e300], "x[0]")])
def test_check_coordinates(values, bad):
    from mgc.validation import check_coordinates

    if bad is None:
        assert check_coordinates("x", values).shape == (3,)
    else:
        with pytest.raises(InvalidArgumentError, match=rf"^{re.escape(bad)} = "):
            check_coordinates("x", values)


@pytest.mark.parametrize("values, repeated", [([0.5, 0.5, 0.5], 0.5), ([1, 1.0], 1),
                                              (["a", "b", "a"], "a"), ([[1, 2], [1, 2]], [1, 2]),
                                              ([0.5, 1.0, True], None), ([], None)])
def test_check_distinct_refuses_repeated_grid_values(values, repeated):
    """Issue 20: a grid [0.5, 0.5, 0.5, 0.5, 0.5] reported 5 trials and a zero-width interval."""
    from mgc.validation import check_distinct

    if repeated is None:
        assert check_distinct("grid.speed", values) == values
    else:
        with pytest.raises(InvalidArgumentError, match=re.escape(f"{repeated!r} is listed")):
            check_distinct("grid.speed", values)


def test_format_bytes():
    from mgc.validation import format_bytes

    assert [format_bytes(v) for v in (0, 1023, 1024, 5 * 2**30, float("inf"))] == \
        ["0 bytes", "1023 bytes", "1.0 KiB", "5.0 GiB", "inf bytes"]
