"""The memory budget: how many bytes mgc lets one piece of work occupy (imports nothing from
mgc but its errors).

Every size check before work (an instance's arrays, a file read, a figure's pixels, a
simulation's per-step arrays) compares its estimate with :func:`memory_budget_bytes`, so that
a size that could not fit is refused with one clear line instead of letting numpy fail (or the
machine swap) half-way through building it. ``MGC_MAX_BYTES`` overrides the budget.
"""

from __future__ import annotations

import math
import os

from mgc.errors import InvalidArgumentError

__all__ = ["MAX_BUDGET_BYTES", "memory_budget_bytes"]


def _available_bytes() -> int | None:
    try:
        with open("/proc/meminfo", "rb") as fh:
            for line in fh:
                if line.startswith(b"MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except (OSError, ValueError, IndexError):
        pass
    return None


#: The largest ``MGC_MAX_BYTES`` accepted (1 EiB): every size mgc computes from the budget
#: (read limits, array lengths) then fits in a C ``ssize_t``.
MAX_BUDGET_BYTES = 2**60


def _max_bytes_setting(text: str) -> int:
    """The value of ``MGC_MAX_BYTES``: an integer (``1e9`` accepted) from 1 to
    :data:`MAX_BUDGET_BYTES`; anything else is one clear error."""
    reason = f"must be a number of bytes from 1 to {MAX_BUDGET_BYTES} (2^60)"
    try:
        value = int(text)
    except ValueError:
        try:
            number = float(text)
        except ValueError:
            raise InvalidArgumentError("MGC_MAX_BYTES", text, reason) from None
        if not (math.isfinite(number) and number.is_integer()):
            raise InvalidArgumentError("MGC_MAX_BYTES", text, reason) from None
        value = int(number)
    if not 1 <= value <= MAX_BUDGET_BYTES:
        raise InvalidArgumentError("MGC_MAX_BYTES", text, reason)
    return value


def _resident_bytes() -> int:
    """The memory this process holds now (Linux ``/proc/self/statm``; 0 elsewhere)."""
    try:
        with open("/proc/self/statm", "rb") as fh:
            return int(fh.read().split()[1]) * os.sysconf("SC_PAGE_SIZE")
    except (OSError, ValueError, IndexError, AttributeError):
        return 0


def memory_budget_bytes() -> int:
    """Bytes an instance may occupy: ``MGC_MAX_BYTES`` if set, else 3/4 of physical memory or
    the memory available to this process (Linux ``MemAvailable`` plus what the process
    holds already, so that a check after building part of the work does not count that part
    against itself), whichever is smaller.

    Used to refuse, with a clear error, sizes that could not fit in memory instead of letting
    numpy fail (or the machine swap) half-way through building them.
    """
    env = os.environ.get("MGC_MAX_BYTES")
    if env:
        return _max_bytes_setting(env)
    try:
        budget = int(os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES") * 3 // 4)
    except (ValueError, OSError, AttributeError):  # pragma: no cover - non-POSIX
        budget = 16 * 2**30
    available = _available_bytes()
    return min(budget, available + _resident_bytes()) if available else budget
