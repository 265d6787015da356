"""Argument checks shared by every public function and command.

Each check returns the value in its canonical type or raises
:class:`mgc.errors.InvalidArgumentError` naming the field, the value and what is accepted, so
that an argument is described in one place and every message reads the same. Instance
*content* is checked by :mod:`mgc.instance` instead (:class:`~mgc.errors.InvalidInstanceError`).

>>> check_int("workers", 2, minimum=0)
2
>>> check_time_limit(None) is None
True
>>> check_positive("speed", 0)
Traceback (most recent call last):
...
mgc.errors.InvalidArgumentError: speed = 0: must be a finite number > 0
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Iterable
from typing import Any

from mgc.errors import InvalidArgumentError

__all__ = ["check_int", "check_float", "check_positive", "check_time_limit",
           "check_probability", "check_choice", "check_bool"]


def check_int(field: str, value: Any, *, minimum: int | None = None,
              maximum: int | None = None) -> int:
    """``value`` as an int (an integral float is accepted), within the bounds."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        if isinstance(value, float) and value.is_integer():
            value = int(value)
        else:
            raise InvalidArgumentError(field, value, "must be an integer")
    value = int(value)
    if minimum is not None and value < minimum:
        raise InvalidArgumentError(field, value, f"must be >= {minimum}")
    if maximum is not None and value > maximum:
        raise InvalidArgumentError(field, value, f"must be <= {maximum}")
    return value


def check_float(field: str, value: Any, *, minimum: float | None = None,
                maximum: float | None = None, strict_minimum: bool = False,
                strict_maximum: bool = False) -> float:
    """``value`` as a finite float within the bounds (``strict_*``: the bound is excluded)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise InvalidArgumentError(field, value, "must be a number")
    value = float(value)
    if not math.isfinite(value):
        raise InvalidArgumentError(field, value, "must be finite")
    if minimum is not None:
        if strict_minimum and value <= minimum:
            raise InvalidArgumentError(field, value, f"must be > {minimum:g}")
        if not strict_minimum and value < minimum:
            raise InvalidArgumentError(field, value, f"must be >= {minimum:g}")
    if maximum is not None:
        if strict_maximum and value >= maximum:
            raise InvalidArgumentError(field, value, f"must be < {maximum:g}")
        if not strict_maximum and value > maximum:
            raise InvalidArgumentError(field, value, f"must be <= {maximum:g}")
    return value


def check_positive(field: str, value: Any) -> float:
    """A finite number > 0."""
    if isinstance(value, bool) or not isinstance(value, numbers.Real) \
            or not math.isfinite(value) or value <= 0:
        raise InvalidArgumentError(field, value, "must be a finite number > 0")
    return float(value)


def check_time_limit(value: Any, field: str = "time_limit") -> float | None:
    """None (no limit) or a finite number of seconds > 0."""
    if value is None:
        return None
    if isinstance(value, bool) or not isinstance(value, numbers.Real) \
            or not math.isfinite(value) or value <= 0:
        raise InvalidArgumentError(field, value, "must be a finite number of seconds > 0")
    return float(value)


def check_probability(field: str, value: Any) -> float:
    """A number in [0, 1]."""
    return check_float(field, value, minimum=0.0, maximum=1.0)


def check_choice(field: str, value: Any, choices: Iterable[str]) -> str:
    """``value`` if it is one of ``choices`` (strings), else an error listing them."""
    choices = tuple(choices)
    if not isinstance(value, str) or value not in choices:
        raise InvalidArgumentError(field, value, f"must be one of {', '.join(choices)}")
    return value


def check_bool(field: str, value: Any) -> bool:
    """A real bool (not 0/1, not a string)."""
    if not isinstance(value, bool):
        raise InvalidArgumentError(field, value, "must be true or false")
    return value
