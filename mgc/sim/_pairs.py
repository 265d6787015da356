"""Spatial pruning: the (a, b) point pairs closer than a radius, without all k x n distances.

:func:`near_pairs` is the one place the simulator finds which robots are near which targets
(sensing, the round's instance, the metrics). Small problems use the dense distance matrix;
larger ones a uniform grid over the points (cells at least as wide as the largest radius,
at most about four per point, a counting sort by cell) in a numba kernel that lists each
robot's candidates from its 3 x 3 cells, then the exact test below -- the same expression as
the dense one, so both paths give the same pairs bit for bit. :func:`prepare` compiles the
kernel (or loads it from numba's cache), for callers that keep compilation out of their
timings.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

__all__ = ["near_pairs", "prepare", "uses_index", "DENSE_PAIRS"]

#: Up to this many pairs the dense distance matrix is faster than the grid.
DENSE_PAIRS = 1 << 15

#: Cells per point (robots and targets) the grid allows at most.
CELLS_PER_POINT = 4


def uses_index(k: int, n: int) -> bool:
    """Does :func:`near_pairs` of ``k`` and ``n`` points use the grid kernel?"""
    return k > 0 and n > 0 and k * n > DENSE_PAIRS


def near_pairs(a: np.ndarray, b: np.ndarray, radius: np.ndarray | float
               ) -> tuple[np.ndarray, np.ndarray]:
    """Indices ``(ia, ib)`` of the pairs with ``|a[ia] - b[ib]| <= radius[ia]`` (points
    ``(k, 2)`` and ``(n, 2)``, finite; ``radius`` a scalar or ``(k,)``), sorted by ``ia``
    then ``ib``.

    Dense up to :data:`DENSE_PAIRS` pairs, else the grid kernel (module docstring):
    ``O(k + n + C)`` for ``C`` candidate pairs in the 3 x 3 cells around each ``a``, with the
    radius enlarged by a relative ``1e-9`` there and the exact test ``d^2 <= r^2`` in numpy
    after it.

    >>> ia, ib = near_pairs(np.array([[0.0, 0.0], [5.0, 0.0]]), np.array([[0.5, 0.0],
    ...                     [4.0, 0.0], [9.0, 9.0]]), np.array([1.0, 1.0]))
    >>> ia.tolist(), ib.tolist()
    ([0, 1], [0, 1])
    """
    k, n = a.shape[0], b.shape[0]
    r = np.broadcast_to(np.asarray(radius, dtype=float), (k,))
    if k == 0 or n == 0:
        e = np.zeros(0, dtype=np.int64)
        return e, e
    if not uses_index(k, n):
        d2 = ((a[:, None, :] - b[None, :, :]) ** 2).sum(-1)
        ia, ib = np.nonzero(d2 <= (r * r)[:, None])
        return ia.astype(np.int64), ib.astype(np.int64)
    a = np.ascontiguousarray(a, dtype=float)
    b = np.ascontiguousarray(b, dtype=float)
    reach = np.ascontiguousarray(np.maximum(r, 0.0) * (1.0 + 1e-9) + 1e-12)
    lo = np.minimum(a.min(axis=0), b.min(axis=0))
    span = np.maximum(a.max(axis=0), b.max(axis=0)) - lo
    h, nx, ny = _grid(float(reach.max()), span, CELLS_PER_POINT * (k + n))
    ia, ib = _kernel()(a, b, reach, float(lo[0]), float(lo[1]), h, nx, ny)
    d2 = ((a[ia] - b[ib]) ** 2).sum(-1)
    keep = d2 <= (r * r)[ia]
    return ia[keep], ib[keep]


def _grid(reach: float, span: np.ndarray, max_cells: int) -> tuple[float, int, int]:
    """Cell width (at least ``reach``) and cells per axis, at most ``max_cells`` in all."""
    h = max(reach, float(span.max()) / max_cells, 1e-300)
    area = float(span[0]) * float(span[1])
    if area > 0:
        h = max(h, math.sqrt(area / max_cells))
    while True:
        nx, ny = int(span[0] / h) + 1, int(span[1] / h) + 1
        if nx * ny <= max_cells + 2 * (nx + ny):
            return h, nx, ny
        h *= 1.5


def _pairs_kernel(a, b, reach, x0, y0, h, nx, ny):  # pragma: no cover - compiled by numba
    k, n = a.shape[0], b.shape[0]
    cells = nx * ny
    start = np.zeros(cells + 1, np.int64)
    cell = np.empty(n, np.int64)
    for i in range(n):
        cx = min(int((b[i, 0] - x0) / h), nx - 1)
        cy = min(int((b[i, 1] - y0) / h), ny - 1)
        cell[i] = cx * ny + cy
        start[cell[i] + 1] += 1
    for c in range(cells):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    order = np.empty(n, np.int64)
    for i in range(n):  # ascending i within a cell: a stable counting sort
        order[fill[cell[i]]] = i
        fill[cell[i]] += 1
    counts = np.zeros(k + 1, np.int64)
    ia = np.empty(0, np.int64)
    ib = np.empty(0, np.int64)
    for sweep in range(2):  # count, then fill
        if sweep == 1:
            for j in range(k):
                counts[j + 1] += counts[j]
            ia = np.empty(counts[k], np.int64)
            ib = np.empty(counts[k], np.int64)
        for j in range(k):
            cx = min(int((a[j, 0] - x0) / h), nx - 1)
            cy = min(int((a[j, 1] - y0) / h), ny - 1)
            rr = reach[j] * reach[j]
            m = 0 if sweep == 0 else counts[j]
            for gx in range(max(cx - 1, 0), min(cx + 2, nx)):
                for gy in range(max(cy - 1, 0), min(cy + 2, ny)):
                    c = gx * ny + gy
                    for p in range(start[c], start[c + 1]):
                        i = order[p]
                        dx = a[j, 0] - b[i, 0]
                        dy = a[j, 1] - b[i, 1]
                        if dx * dx + dy * dy <= rr:
                            if sweep == 1:
                                ia[m] = j
                                ib[m] = i
                            m += 1
            if sweep == 0:
                counts[j + 1] = m
            else:
                ib[counts[j]:m] = np.sort(ib[counts[j]:m])
    return ia, ib


_COMPILED: Any = None


def _kernel() -> Any:
    """The numba-compiled kernel, cached on disk when numba can (``__pycache__`` beside this
    file, else numba's user cache), else compiled in memory."""
    global _COMPILED
    if _COMPILED is None:
        # numba costs 0.3-0.6 s to import: only for problems that need the grid.
        import numba

        try:
            _COMPILED = numba.njit(cache=True, nogil=True)(_pairs_kernel)
        except RuntimeError:  # no writable cache directory
            _COMPILED = numba.njit(cache=False, nogil=True)(_pairs_kernel)
    return _COMPILED


def prepare() -> None:
    """Compile (or load from the cache) the grid kernel for the argument types it gets."""
    a = np.zeros((1, 2))
    _kernel()(a, a, np.ones(1), 0.0, 0.0, 1.0, 1, 1)
