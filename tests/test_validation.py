"""mgc.validation: one message per kind of bad argument, always naming the field."""

from __future__ import annotations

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
