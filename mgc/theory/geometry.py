"""Line-world camera geometry of Section IV, and the exact instantaneous optimum Q*.

Conventions (Tokekar, Isler and Franchi, Section IV, made explicit):

* Targets are points ``p`` on the ground line ``z = 0``. A camera is a pose ``(c, z)``: horizontal
  position ``c`` and altitude ``z >= z_min``, looking straight down.
* ``phi`` is the **half-angle** of view measured from the vertical, ``0 < phi < pi/2``. A camera at
  ``(c, z)`` sees the interval ``[c - z tan(phi), c + z tan(phi)]``.
* The quality of a target at ``p`` seen by a camera at ``(c, z)`` is the inverse 3-D distance
  ``1 / sqrt((p - c)**2 + z**2)`` when ``p`` is in view, and ``0`` otherwise.
* The quality of a placement is the **bottleneck** ``Q = min_i max_j q_i(camera_j)``.

With ``z_min = 1`` and ``phi = pi/4`` these reproduce the paper's numbers: two targets at distance
``d`` watched by one camera give ``Q = sqrt(2) / d`` once ``d >= 2`` (and
``1 / sqrt(d**2 / 4 + 1)`` below that, where the camera sits at ``z_min``).

Two closed forms carry everything:

``radius_quality(D)``
    the best quality a camera can give *every* target within horizontal distance ``D`` of its
    position ``c``: ``f(D) = 1 / sqrt(D**2 + max(z_min, D / tan(phi))**2)`` (fly at the lowest
    altitude that keeps the farthest target in view);
``group_quality(w)``
    the best quality one camera can give a group of targets spanning width ``w``:
    ``g(w) = f(w / 2)``, camera over the midpoint at altitude ``max(z_min, w / (2 tan(phi)))``.
    It obeys ``g(w) <= 2 sin(phi) / w``, with equality exactly when ``w >= 2 z_min tan(phi)``.

Because ``g`` decreases with the width, the optimum for points on a line is a partition into at
most ``k`` *contiguous* groups minimising the widest group (a 1-D ``k``-centre problem), and
``Q* = g(W*)``; :func:`q_star` computes it exactly. When altitude is free (a camera may fly at
the best altitude for its horizontal position), the quality of cameras at horizontal positions
``c_1..c_k`` is ``f(max_i min_j |p_i - c_j|)``; see :func:`tracking_quality`.

Visibility is tested with a relative tolerance :data:`VIEW_RTOL` (``tan(pi/4)`` is
``0.9999999999999999`` in floating point, so a camera placed by the closed form would otherwise
miss the target at the edge of its view by one rounding error).

Reference: P. Tokekar, V. Isler and A. Franchi, "Multi-Target Visual Tracking With Aerial
Robots", IROS 2014, doi:10.1109/IROS.2014.6942986.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from mgc.errors import InvalidArgumentError
from mgc.validation import check_float, check_int, check_positive

__all__ = [
    "VIEW_RTOL",
    "Placement",
    "check_geometry",
    "footprint",
    "camera_quality",
    "placement_quality",
    "radius_quality",
    "radius_for_quality",
    "group_quality",
    "pair_quality_bound",
    "best_pose",
    "optimal_width",
    "optimal_widths",
    "q_star",
    "optimal_placement",
    "tracking_quality",
    "best_altitudes",
    "brute_force_q_star",
]

#: Relative tolerance of the visibility test ``|p - c| <= z tan(phi) (1 + VIEW_RTOL)``.
VIEW_RTOL = 1e-12


def check_geometry(z_min: float, phi: float) -> tuple[float, float]:
    """Validate ``z_min > 0`` and ``0 < phi < pi/2``; return them as floats.

    Raises :class:`mgc.errors.InvalidArgumentError` naming the field and value otherwise.
    """
    z = check_positive("z_min", z_min)
    f = check_float("phi", phi, minimum=0.0, maximum=math.pi / 2, strict_minimum=True,
                    strict_maximum=True)
    return z, f


def _positions(positions: ArrayLike, field: str = "positions") -> NDArray[np.float64]:
    p = np.asarray(positions, dtype=float).reshape(-1)
    if not np.all(np.isfinite(p)):
        raise InvalidArgumentError(field, positions, "must be finite numbers")
    return p


def _check_k(k: int) -> int:
    return check_int("k", k, minimum=1)


def footprint(c: float, z: float, phi: float) -> tuple[float, float]:
    """The ground interval ``[c - z tan(phi), c + z tan(phi)]`` seen by a camera at ``(c, z)``."""
    half = z * math.tan(phi)
    return c - half, c + half


def camera_quality(
    p: ArrayLike, c: ArrayLike, z: ArrayLike, *, z_min: float = 1.0, phi: float = math.pi / 4
) -> NDArray[np.float64]:
    """Quality ``1 / sqrt((p - c)**2 + z**2)`` of ``p`` from ``(c, z)``; 0 out of view.

    Broadcasts over ``p``, ``c`` and ``z``. Altitudes below ``z_min`` are an error.
    """
    z_min, phi = check_geometry(z_min, phi)
    p, c, z = (np.asarray(a, dtype=float) for a in (p, c, z))
    if np.any(z < z_min):
        raise InvalidArgumentError("z", z.tolist(), f"altitudes must be >= z_min = {z_min}")
    dx = np.abs(p - c)
    seen = dx <= z * math.tan(phi) * (1.0 + VIEW_RTOL)
    with np.errstate(divide="ignore"):
        q = 1.0 / np.hypot(dx, z)
    return np.where(seen, q, 0.0)


def placement_quality(
    targets: ArrayLike,
    cameras: Sequence[tuple[float, float]],
    *,
    z_min: float = 1.0,
    phi: float = math.pi / 4,
) -> float:
    """Bottleneck quality ``min_i max_j q_i(camera_j)`` of camera poses ``[(c, z), ...]``.

    An empty target set has quality ``inf`` (the minimum over nothing).
    """
    p = _positions(targets, "targets")
    if p.size == 0:
        return math.inf
    cams = np.asarray(cameras, dtype=float).reshape(-1, 2)
    if cams.shape[0] == 0:
        return 0.0
    q = camera_quality(p[:, None], cams[None, :, 0], cams[None, :, 1], z_min=z_min, phi=phi)
    return float(q.max(axis=1).min())


def radius_quality(
    D: ArrayLike, *, z_min: float = 1.0, phi: float = math.pi / 4
) -> NDArray[np.float64] | float:
    """``f(D) = 1 / sqrt(D**2 + max(z_min, D / tan(phi))**2)``.

    The best quality one camera at horizontal position ``c`` can give every target within
    horizontal distance ``D`` of ``c`` (it flies at ``max(z_min, D / tan(phi))``, the lowest
    altitude that keeps them all in view). Decreasing in ``D``; ``f(0) = 1 / z_min``.
    """
    z_min, phi = check_geometry(z_min, phi)
    d = np.abs(np.asarray(D, dtype=float))
    out = 1.0 / np.hypot(d, np.maximum(z_min, d / math.tan(phi)))
    return float(out) if out.ndim == 0 else out


def radius_for_quality(
    q: ArrayLike, *, z_min: float = 1.0, phi: float = math.pi / 4
) -> NDArray[np.float64] | float:
    """The inverse of :func:`radius_quality`: the largest ``D`` with ``f(D) >= q``.

    ``D = sqrt(1 / q**2 - z_min**2)`` while the camera sits at ``z_min`` (``q >= cos(phi) / z_min``)
    and ``D = sin(phi) / q`` above; ``inf`` for ``q <= 0``. A quality above ``1 / z_min`` is out of
    reach (``nan``).

    >>> round(radius_for_quality(radius_quality(3.0)), 12), radius_for_quality(1.0)
    (3.0, 0.0)
    """
    z_min, phi = check_geometry(z_min, phi)
    q = np.asarray(q, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / q
        low = np.sqrt(np.maximum((inv - z_min) * (inv + z_min), 0.0))
        high = math.sin(phi) / q
        out = np.where(q >= math.cos(phi) / z_min, low, high)
    out = np.where(q <= 0, np.inf, np.where(q > 1.0 / z_min * (1 + 1e-15), np.nan, out))
    return float(out) if out.ndim == 0 else out


def group_quality(
    width: ArrayLike, *, z_min: float = 1.0, phi: float = math.pi / 4
) -> NDArray[np.float64] | float:
    """``g(w) = f(w / 2)``: best quality one camera gives a group of targets spanning ``w``.

    Equals ``2 sin(phi) / w`` when ``w >= 2 z_min tan(phi)`` (the camera is above ``z_min``, the
    paper's ``sqrt(2) / d12`` at ``phi = pi/4``) and ``1 / sqrt(w**2 / 4 + z_min**2)`` below it.
    """
    return radius_quality(np.asarray(width, dtype=float) / 2.0, z_min=z_min, phi=phi)


def pair_quality_bound(
    width: ArrayLike, *, phi: float = math.pi / 4
) -> NDArray[np.float64] | float:
    """``2 sin(phi) / w``: an upper bound, for every ``z_min``, on what one camera gives both ends.

    A camera that sees two targets ``w`` apart has altitude ``z >= w / (2 tan(phi))`` and the
    farther target at horizontal distance ``>= w / 2``, hence 3-D distance ``>= w / (2 sin(phi))``.
    """
    w = np.asarray(width, dtype=float)
    with np.errstate(divide="ignore"):
        out = 2.0 * math.sin(phi) / w
    return float(out) if out.ndim == 0 else out


def best_pose(
    group: ArrayLike, *, z_min: float = 1.0, phi: float = math.pi / 4
) -> tuple[float, float]:
    """The pose ``(c, z)`` maximising the minimum quality over ``group``.

    ``c`` is the midpoint of the group's span ``[a, b]`` and
    ``z = max(z_min, (b - a) / (2 tan(phi)))``.
    Any pose seeing the whole group has its farthest target at horizontal distance at least
    ``(b - a) / 2`` and altitude at least that, so no pose does better.
    """
    z_min, phi = check_geometry(z_min, phi)
    p = _positions(group, "group")
    if p.size == 0:
        raise InvalidArgumentError("group", group, "must contain at least one position")
    a, b = float(p.min()), float(p.max())
    return (a + b) / 2.0, max(z_min, (b - a) / (2.0 * math.tan(phi)))


def _greedy_groups(p: NDArray[np.float64], width: float) -> list[tuple[int, int]]:
    """Contiguous groups ``[start, stop)`` of the sorted ``p``, each of span <= width, greedily."""
    groups = []
    i, n = 0, p.size
    while i < n:
        j = int(np.searchsorted(p, p[i] + width, side="right"))
        # compare differences exactly as candidate widths were computed (p[j] - p[i])
        while j < n and p[j] - p[i] <= width:
            j += 1
        while j - 1 > i and p[j - 1] - p[i] > width:
            j -= 1
        groups.append((i, j))
        i = j
    return groups


def optimal_width(positions: ArrayLike, k: int) -> float:
    """``W*``: the smallest ``w`` such that the points split into ``<= k`` groups of span ``<= w``.

    Exact: ``W*`` is one of the pairwise differences, found by binary search over them with the
    greedy left-to-right cover as the feasibility test (optimal on a line). ``O(n**2 log n)``.
    """
    k = _check_k(k)
    p = np.sort(_positions(positions))
    if np.unique(p).size <= k:
        return 0.0
    diffs = np.unique((p[None, :] - p[:, None])[np.triu_indices(p.size, 1)])
    lo, hi = 0, diffs.size - 1  # diffs[hi] (the full span) is always feasible
    while lo < hi:
        mid = (lo + hi) // 2
        if len(_greedy_groups(p, float(diffs[mid]))) <= k:
            hi = mid
        else:
            lo = mid + 1
    return float(diffs[lo])


def optimal_widths(positions: ArrayLike, k: int) -> NDArray[np.float64]:
    """:func:`optimal_width` for many configurations at once: ``positions`` has shape
    ``(T, n)``, the result shape ``(T,)``.

    The same exact rule, vectorised: for every candidate width (the pairwise differences of one
    row) count the groups of the greedy left-to-right cover; ``W*`` is the smallest candidate
    needing at most ``k`` groups. ``O(T n**3)`` work, meant for small ``n``.

    >>> optimal_widths([[0.0, 1.0, 5.0, 6.0], [0.0, 2.0, 2.0, 9.0]], 2).tolist()
    [1.0, 2.0]
    """
    k = _check_k(k)
    p = np.sort(np.asarray(positions, dtype=float), axis=-1)
    if p.ndim != 2:
        raise InvalidArgumentError("positions", p.shape, "must have shape (T, n)")
    if not np.all(np.isfinite(p)):
        raise InvalidArgumentError("positions", "non-finite entry", "must be finite numbers")
    T, n = p.shape
    if n <= k:
        return np.zeros(T)
    iu, ju = np.triu_indices(n, 1)
    cand = p[:, ju] - p[:, iu]  # (T, C), as optimal_width computes them
    start = np.repeat(p[:, :1], cand.shape[1], axis=1)
    groups = np.ones_like(cand, dtype=np.int64)
    for i in range(1, n):
        new = (p[:, i, None] - start) > cand
        groups += new
        start = np.where(new, p[:, i, None], start)
    cand = np.where(groups <= k, cand, np.inf)
    return cand.min(axis=1)


@dataclass(frozen=True)
class Placement:
    """An optimal placement: ``value = Q*``, one pose per camera, the groups they watch.

    ``groups[j]`` holds indices into the caller's ``positions`` (in their original order) of the
    targets camera ``j`` watches; when there are fewer groups than cameras the spare cameras
    duplicate camera 0's pose and watch nothing.
    """

    value: float
    width: float
    cameras: tuple[tuple[float, float], ...]
    groups: tuple[tuple[int, ...], ...]


def optimal_placement(
    positions: ArrayLike, k: int, *, z_min: float = 1.0, phi: float = math.pi / 4
) -> Placement:
    """An optimal placement of ``k`` cameras for targets at ``positions`` on the line.

    Guarantee: ``placement_quality(positions, result.cameras) == result.value == Q*`` and no
    placement of ``k`` cameras does better (see the module docstring for the argument).
    """
    z_min, phi = check_geometry(z_min, phi)
    k = _check_k(k)
    raw = _positions(positions)
    if raw.size == 0:
        return Placement(math.inf, 0.0, ((0.0, z_min),) * k, ((),) * k)
    order = np.argsort(raw, kind="stable")
    p = raw[order]
    w = optimal_width(p, k)
    groups = []
    cameras = []
    for start, stop in _greedy_groups(p, w):
        groups.append(tuple(int(i) for i in sorted(order[start:stop])))
        cameras.append(best_pose(p[start:stop], z_min=z_min, phi=phi))
    while len(cameras) < k:
        cameras.append(cameras[0])
        groups.append(())
    value = float(group_quality(w, z_min=z_min, phi=phi))
    return Placement(value, w, tuple(cameras), tuple(groups))


def q_star(
    positions: ArrayLike, k: int, *, z_min: float = 1.0, phi: float = math.pi / 4
) -> float:
    """The instantaneous optimum ``Q* = max over placements of k cameras of min_i max_j q_ij``.

    For targets on a line, ``Q* = g(W*)`` with ``W* = optimal_width(positions, k)``: optimal
    groups are contiguous and each group's best pose has a closed form (:func:`best_pose`).
    ``Q* = 1 / z_min`` when there are at most ``k`` distinct positions.
    """
    z_min, phi = check_geometry(z_min, phi)
    p = _positions(positions)
    if p.size == 0:
        return math.inf
    return float(group_quality(optimal_width(p, k), z_min=z_min, phi=phi))


def best_altitudes(
    targets: ArrayLike, camera_x: ArrayLike, *, z_min: float = 1.0, phi: float = math.pi / 4
) -> NDArray[np.float64]:
    """Altitudes achieving :func:`tracking_quality` for cameras at horizontal ``camera_x``.

    Each target is assigned to its nearest camera; a camera flies at
    ``max(z_min, D_j / tan(phi))``, ``D_j`` the horizontal distance to its farthest assigned target.
    """
    z_min, phi = check_geometry(z_min, phi)
    p = _positions(targets, "targets")
    c = _positions(camera_x, "camera_x")
    d = np.abs(p[:, None] - c[None, :])
    nearest = d.argmin(axis=1)
    far = np.zeros(c.size)
    np.maximum.at(far, nearest, d[np.arange(p.size), nearest])
    return np.maximum(z_min, far / math.tan(phi))


def tracking_quality(
    targets: ArrayLike, camera_x: ArrayLike, *, z_min: float = 1.0, phi: float = math.pi / 4
) -> NDArray[np.float64] | float:
    """Bottleneck quality of cameras at horizontal positions ``camera_x``, altitudes chosen best.

    ``Q = f(max_i min_j |p_i - c_j|)`` with ``f`` = :func:`radius_quality`: assign each target to
    its nearest camera and fly each camera at the lowest altitude seeing its farthest target; no
    choice of altitudes does better, since a camera at altitude ``z`` seeing a target at horizontal
    distance ``d`` gives it at most ``f(d)``.

    Broadcasting: ``targets`` has shape ``(..., n)`` and ``camera_x`` shape ``(..., k)``; the result
    has the broadcast leading shape.
    """
    p = np.asarray(targets, dtype=float)
    c = np.asarray(camera_x, dtype=float)
    radius = np.abs(p[..., :, None] - c[..., None, :]).min(axis=-1).max(axis=-1)
    return radius_quality(radius, z_min=z_min, phi=phi)


def brute_force_q_star(
    positions: ArrayLike,
    k: int,
    *,
    z_min: float = 1.0,
    phi: float = math.pi / 4,
    c_grid: ArrayLike,
    z_grid: ArrayLike,
) -> float:
    """Best bottleneck quality over all placements of ``k`` cameras on the grid ``c_grid x z_grid``.

    An oracle for tests that uses no theory of the optimum, only :func:`camera_quality`: the best
    grid placement attains one of the finitely many values ``q_i(pose)``; a value ``theta`` is
    attainable iff ``k`` poses' sets ``{i : q_i(pose) >= theta}`` cover all targets, decided by
    trying every ``k``-subset of the distinct sets. Binary search over the sorted values.

    Always ``<= q_star(...)``; as the grid refines it tends to ``q_star`` (a grid of spacing
    ``dc`` in ``c`` and ``dz`` in ``z``, reaching high enough, is within
    ``1 / Q_grid - 1 / Q* <= dc / 2 + dc / (2 tan(phi)) + dz``).
    """
    import itertools

    z_min, phi = check_geometry(z_min, phi)
    k = _check_k(k)
    p = _positions(positions)
    n = p.size
    if n == 0:
        return math.inf
    cs = _positions(c_grid, "c_grid")
    zs = _positions(z_grid, "z_grid")
    zs = zs[zs >= z_min]
    if cs.size == 0 or zs.size == 0:
        return 0.0
    C, Z = np.meshgrid(cs, zs, indexing="ij")
    q = camera_quality(p[None, :], C.reshape(-1, 1), Z.reshape(-1, 1), z_min=z_min, phi=phi)
    values = np.unique(q[q > 0])
    if values.size == 0:
        return 0.0
    full = (1 << n) - 1
    weights = 1 << np.arange(n)

    def attainable(theta: float) -> bool:
        masks = np.unique(((q >= theta) * weights).sum(axis=1))
        masks = [int(m) for m in masks if m]
        # drop masks contained in another (never needed)
        maximal = [m for m in masks if not any(m != o and m | o == o for o in masks)]
        for r in range(1, min(k, len(maximal)) + 1):
            for combo in itertools.combinations(maximal, r):
                acc = 0
                for m in combo:
                    acc |= m
                if acc == full:
                    return True
        return False

    lo, hi = 0, values.size - 1
    if not attainable(float(values[0])):
        return 0.0
    while lo < hi:
        mid = (lo + hi + 1) // 2
        if attainable(float(values[mid])):
            lo = mid
        else:
            hi = mid - 1
    return float(values[lo])
