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

import json
import math
import numbers
from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

from mgc.errors import InvalidArgumentError

__all__ = ["check_int", "check_float", "check_positive", "check_time_limit",
           "check_probability", "check_choice", "check_bool", "check_budget", "format_bytes",
           "check_coordinates", "check_distinct", "COORDINATE_LIMIT"]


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


def format_bytes(n: float) -> str:
    """A byte count for a message: ``"181 bytes"``, ``"12.0 MiB"``, ``"3.2 GiB"``.

    >>> format_bytes(181), format_bytes(3 * 2**20), format_bytes(1.5 * 2**40)
    ('181 bytes', '3.0 MiB', '1.5 TiB')
    """
    n = float(n)
    if not math.isfinite(n) or n < 1024:
        return f"{n:.0f} bytes"
    for unit in ("KiB", "MiB", "GiB", "TiB", "PiB"):
        n /= 1024
        if n < 1024 or unit == "PiB":
            return f"{n:.1f} {unit}"
    raise AssertionError("unreachable")  # pragma: no cover


def check_budget(field: str, value: Any, *, need: float, limit: float, what: str = "memory",
                 unit: str = "bytes", override: str | None = None) -> None:
    """Refuse, *before any work*, a parameter whose estimated cost exceeds a limit.

    ``need`` is the estimate (of memory in bytes, or of work in ``unit``: LP solves, pixels,
    assignments) that ``field = value`` implies, ``limit`` what the machine or mgc allows; the
    :class:`InvalidArgumentError` names the parameter, the estimate and the limit, and
    ``override`` says how to lift the limit where a user may really want to (``"--force"``,
    ``"set MGC_MAX_BYTES"``).

    >>> check_budget("--dpi", 20000, need=9e10, limit=2**30, override="give --dpi <= 1200")
    Traceback (most recent call last):
    ...
    mgc.errors.InvalidArgumentError: --dpi = 20000: needs about 83.8 GiB of memory, more than the 1.0 GiB allowed (give --dpi <= 1200)
    """
    if need <= limit:
        return
    if unit == "bytes":
        amount = f"about {format_bytes(need)} of {what}, more than the {format_bytes(limit)} allowed"
    else:
        amount = f"about {need:.3g} {unit} of {what}, more than the {limit:.3g} allowed"
    raise InvalidArgumentError(field, value, f"needs {amount}" + (f" ({override})" if override else ""))


#: The largest coordinate (in metres, or any unit) a position may have: any squared
#: distance between two such points in 3-D, ``3 (2 L)^2 = 1.2e301``, and the few sums of such
#: terms a quality model forms stay finite in float64 (KD-trees, footprints, 1/(d + c)).
COORDINATE_LIMIT = 1e150


def check_coordinates(field: str, values: Any, *, source: str | None = None,
                      limit: float = COORDINATE_LIMIT) -> np.ndarray:
    """``values`` (positions, velocities, altitudes) as a float array whose entries are finite
    and at most ``limit`` in magnitude (:data:`COORDINATE_LIMIT`); an error naming the first
    entry that is not (its index in ``field[i]`` form).

    >>> check_coordinates("robots.x", [0.0, 1e300])
    Traceback (most recent call last):
    ...
    mgc.errors.InvalidArgumentError: robots.x[1] = 1e+300: a coordinate must be finite and at most 1e+150 in magnitude (so that distances between positions stay finite)
    """
    arr = np.asarray(values, dtype=np.float64)
    bad = ~(np.abs(arr) <= limit)
    if bad.any():
        index = np.unravel_index(int(np.flatnonzero(bad.ravel())[0]), arr.shape)
        where = "".join(f"[{i}]" for i in index)
        raise InvalidArgumentError(f"{field}{where}", float(arr[index]),
                                   f"a coordinate must be finite and at most {limit:g} in "
                                   "magnitude (so that distances between positions stay "
                                   "finite)", source=source)
    return arr


def check_distinct(field: str, values: Sequence[Any]) -> list[Any]:
    """``values`` as a list if no value repeats (a grid of ``[0.5, 0.5, 0.5]`` would count
    one experiment three times and fake its statistics), else an error naming the repeat.

    >>> check_distinct("grid.speed", [0.5, 1.0])
    [0.5, 1.0]
    >>> check_distinct("grid.speed", [0.5, 1.0, 0.5])
    Traceback (most recent call last):
    ...
    mgc.errors.InvalidArgumentError: grid.speed = [0.5, 1.0, 0.5]: 0.5 is listed 2 times: repeated values would count one point several times (list each value once; trials gives repeats)
    """
    out = list(values)
    keys = [_value_key(v) for v in out]
    seen: dict[Any, int] = {}
    for key in keys:
        seen[key] = seen.get(key, 0) + 1
    for v, key in zip(out, keys):
        if seen[key] > 1:
            raise InvalidArgumentError(field, out, f"{v!r} is listed {seen[key]} times: "
                                       "repeated values would count one point several times "
                                       "(list each value once; trials gives repeats)")
    return out


def _value_key(value: Any) -> Any:
    """A key under which equal grid values (1 and 1.0, equal lists) coincide."""
    if isinstance(value, bool):
        return ("bool", value)
    if isinstance(value, numbers.Real):
        return ("number", float(value))
    try:
        return ("json", json.dumps(value, sort_keys=True))
    except (TypeError, ValueError):
        return ("repr", repr(value))
