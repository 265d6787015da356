"""Index helpers for CSR (compressed sparse row) arrays; imports nothing from mgc.

The instance (:mod:`mgc.instance`), the objective (:mod:`mgc.objective`) and the solvers all
slice CSR data by rows; these helpers do it without Python loops, and sit below every other
module so that none of them has to import another for them.

>>> concat_ranges([5, 0], [2, 3]).tolist()
[5, 6, 0, 1, 2]
>>> row_positions([0, 2, 2, 5], [2, 0]).tolist()
[2, 3, 4, 0, 1]
"""

from __future__ import annotations

from typing import Any

import numpy as np

__all__ = ["concat_ranges", "row_positions", "row_of_entries"]


def concat_ranges(lo: Any, lengths: Any) -> np.ndarray:
    """``concatenate([arange(l, l + n) for l, n in zip(lo, lengths)])``, vectorised (int64)."""
    lengths = np.asarray(lengths, dtype=np.int64)
    total = int(lengths.sum())
    if total == 0:
        return np.zeros(0, dtype=np.int64)
    starts = np.repeat(np.asarray(lo, dtype=np.int64) - (np.cumsum(lengths) - lengths), lengths)
    return starts + np.arange(total)


def row_positions(indptr: Any, rows: Any) -> np.ndarray:
    """Positions in the CSR ``data`` / ``indices`` arrays of the entries of ``rows``, in order."""
    indptr = np.asarray(indptr)
    rows = np.asarray(rows, dtype=np.int64).ravel()
    lo = indptr[rows]
    return concat_ranges(lo, indptr[rows + 1] - lo)


def row_of_entries(indptr: Any) -> np.ndarray:
    """``(nnz,)`` the row of every stored entry (int64)."""
    indptr = np.asarray(indptr)
    return np.repeat(np.arange(indptr.size - 1, dtype=np.int64), np.diff(indptr))
