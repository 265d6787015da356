"""Spatial pruning: the (a, b) point pairs closer than a radius, without all k x n distances."""

from __future__ import annotations

import numpy as np

#: Up to this many pairs the dense distance matrix is faster than a k-d tree.
DENSE_PAIRS = 1 << 15


def near_pairs(a: np.ndarray, b: np.ndarray, radius: np.ndarray | float
               ) -> tuple[np.ndarray, np.ndarray]:
    """Indices ``(ia, ib)`` of the pairs with ``|a[ia] - b[ib]| <= radius[ia]`` (points
    ``(k, 2)`` and ``(n, 2)``; ``radius`` a scalar or ``(k,)``), sorted by ``ia`` then ``ib``.

    Dense below :data:`DENSE_PAIRS` pairs, else a :class:`scipy.spatial.cKDTree` over ``b``
    queried with the largest radius, then filtered: ``O((k + n) log n + P)`` for ``P``
    candidate pairs.
    """
    k, n = a.shape[0], b.shape[0]
    r = np.broadcast_to(np.asarray(radius, dtype=float), (k,))
    if k == 0 or n == 0:
        e = np.zeros(0, dtype=np.int64)
        return e, e
    if k * n <= DENSE_PAIRS:
        d2 = ((a[:, None, :] - b[None, :, :]) ** 2).sum(-1)
        ia, ib = np.nonzero(d2 <= (r * r)[:, None])
        return ia.astype(np.int64), ib.astype(np.int64)
    from scipy.spatial import cKDTree

    reach = float(r.max()) * (1.0 + 1e-9) + 1e-12  # the exact test below decides the rim
    lists = cKDTree(b).query_ball_point(a, reach, return_sorted=True)
    counts = np.fromiter((len(x) for x in lists), dtype=np.int64, count=k)
    ia = np.repeat(np.arange(k, dtype=np.int64), counts)
    ib = np.fromiter((j for x in lists for j in x), dtype=np.int64, count=int(counts.sum()))
    d2 = ((a[ia] - b[ib]) ** 2).sum(-1)
    keep = d2 <= (r * r)[ia]
    return ia[keep], ib[keep]
