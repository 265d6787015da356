"""The weighted Maximum Group Coverage instance.

An :class:`Instance` holds k robots; robot j has m_j >= 1 candidate trajectories; candidate
trajectory x of robot j gives target i the quality q_i(R_j(x)) >= 0 (Section V of Tokekar,
Isler and Franchi, IROS 2014). Candidates are numbered robot by robot: the candidates of robot
j are the rows ``offsets[j]:offsets[j+1]`` of the candidate-by-target quality matrix, which is
stored sparse (CSR).

An instance is immutable: its arrays are read-only and there are no setters. It is validated
once, when built; every error names the field and the offending value
(:class:`mgc.errors.InvalidInstanceError`).

Build one with :meth:`Instance.from_dense` (one dense array per robot),
:meth:`Instance.from_covers` (one ``{target: quality}`` map per trajectory),
:meth:`Instance.from_csr` (arrays in CSR layout, for generators) or :func:`mgc.load`.

>>> import mgc
>>> inst = mgc.Instance.from_covers([[{0: 1.5}, {1: 1.0}], [{0: 1.0}]], n_targets=2)
>>> inst.n_robots, inst.n_candidates, inst.n_targets
(2, 3, 2)
>>> targets, qualities = inst.trajectory(0, 1)
>>> targets.tolist(), qualities.tolist()
([1], [1.0])
"""

from __future__ import annotations

import hashlib
import json
import math
import numbers
import os
from collections.abc import Mapping, Sequence
from functools import cached_property
from typing import Any

import numpy as np

from mgc._csr import concat_ranges, row_of_entries
from mgc.budget import MAX_BUDGET_BYTES, memory_budget_bytes
from mgc.errors import InvalidArgumentError, InvalidInstanceError
from mgc.files import check_depth, check_text

__all__ = [
    "BYTES_PER_CANDIDATE",
    "BYTES_PER_QUALITY",
    "BYTES_PER_TARGET",
    "FILE_ALLOWANCE",
    "FILE_AMPLIFICATION",
    "MAX_BUDGET_BYTES",
    "MAX_TARGETS",
    "MAX_TOTAL_QUALITY",
    "Instance",
    "check_fits",
    "max_total_quality",
    "memory_budget_bytes",
]

#: Largest number of targets (target indices are stored as int32).
MAX_TARGETS = 2**31 - 1

_INDEX = np.int32
_OFFSET = np.int64


#: Bytes of memory per stored quality, per candidate and per target that loading and solving
#: an instance take: the CSR arrays (12 B per quality) plus the derived arrays every solver
#: builds (the by-target copy, the row and robot of each entry: 28 B), the offsets, and the
#: per-target vectors (coverage, gains, certificate: measured 32 B per target, 3.2 GB of peak
#: RSS for greedy on an instance of 1e8 targets).
BYTES_PER_QUALITY = 40
BYTES_PER_CANDIDATE = 16
BYTES_PER_TARGET = 32

#: A file may declare an instance needing at most this many times its own size in memory ...
FILE_AMPLIFICATION = 64
#: ... or this many bytes, whichever is larger (unless ``MGC_MAX_BYTES`` is set).
FILE_ALLOWANCE = 256 * 2**20


def check_fits(n_targets: int, n_candidates: int, nnz: int, *, extra_bytes: int = 0,
               source_bytes: int | None = None) -> None:
    """Refuse, before anything is allocated, an instance that could not fit in memory.

    ``extra_bytes`` is working memory the caller needs on top (a generator's temporaries).
    ``source_bytes`` is the size of the file the instance is read from: a file may not
    declare an instance needing more than ``max(FILE_ALLOWANCE, FILE_AMPLIFICATION x
    source_bytes)`` (a 120-byte file with ``n_targets: 100000000`` would take GBs), unless
    ``MGC_MAX_BYTES`` is set. Raises :class:`InvalidInstanceError` naming the size that is too
    large.
    """
    if n_targets > MAX_TARGETS:
        raise InvalidInstanceError("n_targets", n_targets, f"must be at most {MAX_TARGETS}")
    parts = ((BYTES_PER_TARGET * n_targets, "n_targets", n_targets),
             (BYTES_PER_QUALITY * nnz, "covers", nnz),
             (BYTES_PER_CANDIDATE * n_candidates, "trajectories", n_candidates),
             (extra_bytes, "working memory (bytes)", extra_bytes))
    need = sum(p[0] for p in parts)
    biggest = max(parts)
    budget = memory_budget_bytes()
    if need > budget:
        raise InvalidInstanceError(
            biggest[1], biggest[2],
            f"an instance of this size needs about {need / 2**30:.1f} GiB, more than the "
            f"{budget / 2**30:.1f} GiB allowed (set MGC_MAX_BYTES to change the limit)",
        )
    if source_bytes is not None and not os.environ.get("MGC_MAX_BYTES"):
        allowance = max(FILE_ALLOWANCE, FILE_AMPLIFICATION * source_bytes)
        if need > allowance:
            raise InvalidInstanceError(
                biggest[1], biggest[2],
                f"a file of {source_bytes} bytes declares an instance that needs about "
                f"{need / 2**20:.0f} MiB of memory, more than {FILE_AMPLIFICATION}x its size "
                "(set MGC_MAX_BYTES to allow it)",
            )


def _frozen(array: np.ndarray) -> np.ndarray:
    array = np.ascontiguousarray(array)
    array.setflags(write=False)
    return array


def _check_count(field: str, value: Any, *, minimum: int = 0) -> int:
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise InvalidInstanceError(field, value, "must be an integer")
    value = int(value)
    if value < minimum:
        raise InvalidInstanceError(field, value, f"must be >= {minimum}")
    return value


def _check_names(field: str, names: Sequence[Any] | None, count: int) -> tuple[str, ...] | None:
    if names is None:
        return None
    if isinstance(names, str) or not isinstance(names, Sequence):
        raise InvalidInstanceError(field, names, "must be a list of strings")
    if len(names) != count:
        raise InvalidInstanceError(field, names, f"must have {count} entries, has {len(names)}")
    for i, name in enumerate(names):
        _check_name(f"{field}[{i}]", name)
    return tuple(names)


def _check_name(field: str, name: Any) -> str:
    """A name must be a string that a file can store (no lone surrogates)."""

    if not isinstance(name, str):
        raise InvalidInstanceError(field, name, "must be a string")
    return check_text(field, name, error=InvalidInstanceError)


def _canonical_meta(meta: Mapping[str, Any] | None) -> str:
    if meta is None:
        meta = {}
    if not isinstance(meta, Mapping):
        raise InvalidInstanceError("meta", meta, "must be a mapping (a JSON object)")

    check_depth(dict(meta), "meta", start=1)  # nesting and lone surrogates: it must be savable
    try:
        return json.dumps(dict(meta), sort_keys=True, allow_nan=False, separators=(",", ":"))
    except (TypeError, ValueError, RecursionError) as exc:
        raise InvalidInstanceError("meta", meta, f"must be JSON-serialisable: {exc}") from None


#: The largest sum of all stored qualities an instance may have (the dynamic range mgc
#: accepts). Every number a solver forms -- a value, a gain, a bound B(w), a prefix bound,
#: twice the greedy value -- is at most (k + 2) times this sum, so it stays finite (float64
#: ends at 1.8e308) for up to 10^8 robots; beyond that the limit is 1e308 / (k + 2). Inside an
#: instance, qualities may differ by any factor: solvers normalise by the largest one, and
#: every tolerance is relative (tests cover ratios of 1e30 between qualities).
MAX_TOTAL_QUALITY = 1e300


def _quality_error(field: str, value: Any) -> InvalidInstanceError:
    return InvalidInstanceError(field, value, "quality must be a finite number >= 0")


def max_total_quality(n_robots: int) -> float:
    """The largest sum of qualities an instance with ``n_robots`` robots may have."""
    return min(MAX_TOTAL_QUALITY, 1e308 / (n_robots + 2))


def _check_qualities(field_of: Any, data: np.ndarray, n_robots: int = 1) -> None:
    """Raise for the first non-finite or negative entry (``field_of(k)`` names entry k), or
    for qualities whose sum exceeds :func:`max_total_quality`."""
    bad = ~np.isfinite(data) | (data < 0)
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        raise _quality_error(field_of(k), float(data[k]))
    limit = max_total_quality(n_robots)
    big = data > limit
    if big.any():
        k = int(np.flatnonzero(big)[0])
        raise InvalidInstanceError(field_of(k), float(data[k]),
                                   f"quality must be at most {limit:g} (the sum of all "
                                   "qualities must stay below it so that every sum a solver "
                                   "forms is finite)")
    with np.errstate(over="ignore"):
        total = float(np.sum(data))
    if not total <= limit:
        raise InvalidInstanceError("qualities", total,
                                   f"their sum must be at most {limit:g}, so that every sum a "
                                   "solver forms is finite: scale them down")


class Instance:
    """An immutable, validated weighted Maximum Group Coverage instance.

    Attributes
    ----------
    qualities : scipy.sparse.csr_array
        ``(n_candidates, n_targets)`` float64 qualities; row ``c`` is candidate trajectory c.
        Column indices are sorted within each row; explicit zeros are kept (a trajectory may
        list a target with quality 0). Read-only.
    offsets : numpy.ndarray
        ``(n_robots + 1,)`` int64; robot j owns candidates ``offsets[j]:offsets[j+1]``.
    robot_names, trajectory_names : tuple of str
        One per robot, one per candidate (default ``"r{j}"`` and ``"x{x}"``).
    target_names : tuple of str or None
        One per target, or None when the targets are unnamed (then ``"t{i}"`` is shown).
    name : str
    meta : dict
        Free-form JSON data (generator, parameters, seed, ...); a fresh copy on each access.

    Do not call the constructor with unchecked data; use the ``from_*`` class methods or
    :func:`mgc.load`, which validate.
    """

    __slots__ = (
        "__dict__",
        "_data",
        "_indices",
        "_indptr",
        "_meta_json",
        "_n_targets",
        "_name",
        "_offsets",
        "_robot_names",
        "_target_names",
        "_trajectory_names",
    )

    def __init__(
        self,
        *,
        indptr: np.ndarray,
        indices: np.ndarray,
        data: np.ndarray,
        offsets: np.ndarray,
        n_targets: int,
        robot_names: tuple[str, ...],
        trajectory_names: tuple[str, ...],
        target_names: tuple[str, ...] | None,
        name: str,
        meta_json: str,
    ) -> None:
        set_ = object.__setattr__
        set_(self, "_indptr", _frozen(indptr.astype(_OFFSET, copy=False)))
        set_(self, "_indices", _frozen(indices.astype(_INDEX, copy=False)))
        set_(self, "_data", _frozen(data.astype(np.float64, copy=False)))
        set_(self, "_offsets", _frozen(offsets.astype(_OFFSET, copy=False)))
        set_(self, "_n_targets", int(n_targets))
        set_(self, "_robot_names", robot_names)
        set_(self, "_trajectory_names", trajectory_names)
        set_(self, "_target_names", target_names)
        set_(self, "_name", name)
        set_(self, "_meta_json", meta_json)

    def __setattr__(self, key: str, value: Any) -> None:
        raise AttributeError("Instance is immutable")

    def __delattr__(self, key: str) -> None:
        raise AttributeError("Instance is immutable")

    # ------------------------------------------------------------------ construction
    @classmethod
    def from_csr(
        cls,
        indptr: Any,
        indices: Any,
        data: Any,
        offsets: Any,
        n_targets: int,
        *,
        robot_names: Sequence[str] | None = None,
        trajectory_names: Sequence[str] | None = None,
        target_names: Sequence[str] | None = None,
        name: str = "",
        meta: Mapping[str, Any] | None = None,
    ) -> Instance:
        """Build from CSR arrays: row c (candidate c) holds ``indices[indptr[c]:indptr[c+1]]``.

        ``offsets`` has one more entry than there are robots; robot j owns candidates
        ``offsets[j]:offsets[j+1]``. Indices within a row need not be sorted (they are sorted
        here) but must be distinct.

        Two robots over three targets: robot 0 has one trajectory covering targets 0 and 2,
        robot 1 two trajectories, the first covering target 1, the second nothing:

        >>> inst = Instance.from_csr([0, 2, 3, 3], [0, 2, 1], [1.0, 0.5, 2.0], [0, 1, 3], 3)
        >>> inst.n_robots, inst.n_candidates, inst.nnz
        (2, 3, 3)
        >>> inst.qualities.toarray().tolist()
        [[1.0, 0.0, 0.5], [0.0, 2.0, 0.0], [0.0, 0.0, 0.0]]

        A ``scipy.sparse`` CSR matrix of trajectory rows gives its arrays directly:
        ``Instance.from_csr(q.indptr, q.indices, q.data, offsets, q.shape[1])``.
        """
        n_targets = _check_count("n_targets", n_targets)
        _check_name("name", name)
        meta_json = _canonical_meta(meta)
        try:
            offsets = np.asarray(offsets)
            indptr = np.asarray(indptr)
        except (TypeError, ValueError) as exc:
            raise InvalidInstanceError("offsets", offsets, f"not an integer array: {exc}") from None
        for field, arr in (("offsets", offsets), ("indptr", indptr)):
            if arr.ndim != 1 or arr.size == 0 or not np.issubdtype(arr.dtype, np.integer):
                raise InvalidInstanceError(field, arr, "must be a non-empty 1-D integer array")
        if offsets.size < 2:
            raise InvalidInstanceError("robots", [], "an instance needs at least one robot")
        n_candidates = int(offsets[-1])
        if offsets[0] != 0 or np.any(np.diff(offsets) < 0):
            raise InvalidInstanceError("offsets", offsets, "must start at 0 and not decrease")
        empty = np.flatnonzero(np.diff(offsets) == 0)
        if empty.size:
            j = int(empty[0])
            raise InvalidInstanceError(
                f"robots[{j}].trajectories", [], "every robot needs at least one trajectory"
            )
        if indptr.size != n_candidates + 1 or indptr[0] != 0 or np.any(np.diff(indptr) < 0):
            raise InvalidInstanceError(
                "indptr", indptr, f"must have {n_candidates + 1} non-decreasing entries from 0"
            )
        nnz = int(indptr[-1])
        check_fits(n_targets, n_candidates, nnz)
        try:
            indices = np.asarray(indices)
            data = np.asarray(data, dtype=np.float64)
        except (TypeError, ValueError) as exc:
            raise InvalidInstanceError("covers", "...", f"qualities must be numbers: {exc}") from None
        if indices.shape != (nnz,) or data.shape != (nnz,):
            raise InvalidInstanceError("covers", (indices.shape, data.shape), f"need {nnz} entries")
        if nnz and not np.issubdtype(indices.dtype, np.integer):
            raise InvalidInstanceError("covers", indices.dtype, "target indices must be integers")
        row = row_of_entries(indptr)
        robot = np.searchsorted(offsets, row, side="right") - 1

        def field_of(k: int) -> str:
            c = int(row[k])
            j = int(robot[k])
            return f"robots[{j}].trajectories[{c - int(offsets[j])}].covers"

        out = (indices < 0) | (indices >= n_targets)
        if out.any():
            k = int(np.flatnonzero(out)[0])
            raise InvalidInstanceError(
                field_of(k), int(indices[k]), f"target index out of range [0, {n_targets})"
            )
        _check_qualities(field_of, data, int(offsets.size) - 1)
        # Sort indices within rows and reject duplicates.
        order = np.lexsort((indices, row))
        indices = indices[order]
        data = data[order]
        same = (row[1:] == row[:-1]) & (indices[1:] == indices[:-1])
        if same.any():
            k = int(np.flatnonzero(same)[0])
            raise InvalidInstanceError(
                field_of(k), int(indices[k]), "the same target is listed twice in one trajectory"
            )
        k_robots = offsets.size - 1
        robot_names_t = _check_names("robot_names", robot_names, k_robots)
        traj_names_t = _check_names("trajectory_names", trajectory_names, n_candidates)
        target_names_t = _check_names("target_names", target_names, n_targets)
        if robot_names_t is None:
            robot_names_t = tuple(f"r{j}" for j in range(k_robots))
        if traj_names_t is None:
            traj_names_t = tuple(
                f"x{x}" for j in range(k_robots) for x in range(int(offsets[j + 1] - offsets[j]))
            )
        return cls(
            indptr=indptr, indices=indices, data=data, offsets=offsets, n_targets=n_targets,
            robot_names=robot_names_t, trajectory_names=traj_names_t,
            target_names=target_names_t, name=name, meta_json=meta_json,
        )

    @classmethod
    def from_dense(
        cls,
        qualities: Any,
        *,
        robot_names: Sequence[str] | None = None,
        trajectory_names: Sequence[str] | None = None,
        target_names: Sequence[str] | None = None,
        name: str = "",
        meta: Mapping[str, Any] | None = None,
    ) -> Instance:
        """Build from dense qualities: a ``(k, m, n)`` array, or one ``(m_j, n)`` array per robot.

        Zero entries mean "not covered" and are not stored.

        >>> Instance.from_dense([[[1.0, 0.0]], [[0.5, 2.0], [0.0, 0.0]]]).n_candidates
        3
        """
        if isinstance(qualities, np.ndarray) and qualities.ndim == 3 or isinstance(qualities, (Sequence, np.ndarray)) and not isinstance(qualities, str):
            blocks = list(qualities)
        else:
            raise InvalidInstanceError(
                "qualities", qualities, "must be a (k, m, n) array or a list of (m, n) arrays"
            )
        if not blocks:
            raise InvalidInstanceError("robots", [], "an instance needs at least one robot")
        arrays = []
        n_targets = None
        for j, block in enumerate(blocks):
            try:
                arr = np.asarray(block, dtype=np.float64)
            except (TypeError, ValueError):
                raise InvalidInstanceError(
                    f"qualities[{j}]", block, "quality must be a finite number >= 0"
                ) from None
            if arr.ndim != 2:
                raise InvalidInstanceError(
                    f"qualities[{j}]", arr.shape, "must be 2-D (trajectories x targets)"
                )
            if arr.shape[0] == 0:
                raise InvalidInstanceError(
                    f"robots[{j}].trajectories", [], "every robot needs at least one trajectory"
                )
            if n_targets is None:
                n_targets = arr.shape[1]
            elif arr.shape[1] != n_targets:
                raise InvalidInstanceError(
                    f"qualities[{j}]", arr.shape, f"must have {n_targets} columns like robot 0"
                )
            bad = ~np.isfinite(arr) | (arr < 0)
            if bad.any():
                x, i = (int(v) for v in np.argwhere(bad)[0])
                raise _quality_error(f"qualities[{j}][{x}][{i}]", float(arr[x, i]))
            arrays.append(arr)
        assert n_targets is not None
        dense = np.vstack(arrays)
        check_fits(n_targets, dense.shape[0], int(np.count_nonzero(dense)))
        rows, cols = np.nonzero(dense)
        indptr = np.zeros(dense.shape[0] + 1, dtype=_OFFSET)
        np.cumsum(np.bincount(rows, minlength=dense.shape[0]), out=indptr[1:])
        offsets = np.zeros(len(arrays) + 1, dtype=_OFFSET)
        np.cumsum([a.shape[0] for a in arrays], out=offsets[1:])
        return cls.from_csr(
            indptr, cols, dense[rows, cols], offsets, n_targets, robot_names=robot_names,
            trajectory_names=trajectory_names, target_names=target_names, name=name, meta=meta,
        )

    @classmethod
    def from_covers(
        cls,
        robots: Sequence[Sequence[Mapping[int, float]]],
        *,
        n_targets: int,
        robot_names: Sequence[str] | None = None,
        trajectory_names: Sequence[str] | None = None,
        target_names: Sequence[str] | None = None,
        name: str = "",
        meta: Mapping[str, Any] | None = None,
    ) -> Instance:
        """Build from one ``{target_index: quality}`` map per trajectory, grouped by robot.

        >>> Instance.from_covers([[{0: 1.0, 2: 0.5}]], n_targets=3).qualities.nnz
        2
        """
        n_targets = _check_count("n_targets", n_targets)
        if isinstance(robots, (str, Mapping)) or not isinstance(robots, Sequence):
            raise InvalidInstanceError("robots", robots, "must be a list (one entry per robot)")
        indptr = [0]
        indices: list[int] = []
        data: list[float] = []
        offsets = [0]
        for j, trajectories in enumerate(robots):
            if isinstance(trajectories, (str, Mapping)) or not isinstance(trajectories, Sequence):
                raise InvalidInstanceError(
                    f"robots[{j}]", trajectories, "must be a list of {target: quality} maps"
                )
            for x, covers in enumerate(trajectories):
                field = f"robots[{j}].trajectories[{x}].covers"
                if not isinstance(covers, Mapping):
                    raise InvalidInstanceError(field, covers, "must be a {target: quality} map")
                for target, quality in covers.items():
                    if isinstance(target, bool) or not isinstance(target, numbers.Integral):
                        raise InvalidInstanceError(field, target, "target index must be an integer")
                    if isinstance(quality, bool) or not isinstance(quality, numbers.Real):
                        raise _quality_error(f"{field}[{target}]", quality)
                    if not math.isfinite(quality) or quality < 0:
                        raise _quality_error(f"{field}[{target}]", quality)
                    indices.append(int(target))
                    data.append(float(quality))
                indptr.append(len(indices))
            offsets.append(len(indptr) - 1)
        return cls.from_csr(
            np.asarray(indptr, dtype=_OFFSET), np.asarray(indices, dtype=np.int64),
            np.asarray(data, dtype=np.float64), np.asarray(offsets, dtype=_OFFSET), n_targets,
            robot_names=robot_names, trajectory_names=trajectory_names,
            target_names=target_names, name=name, meta=meta,
        )

    # ------------------------------------------------------------------ sizes and views
    @property
    def n_robots(self) -> int:
        """k, the number of robots."""
        return self._offsets.size - 1

    @property
    def n_targets(self) -> int:
        """n, the number of targets."""
        return self._n_targets

    @property
    def n_candidates(self) -> int:
        """The number of candidate trajectories over all robots (sum of m_j)."""
        return int(self._offsets[-1])

    @property
    def nnz(self) -> int:
        """The number of stored (candidate, target) qualities."""
        return int(self._indptr[-1])

    @property
    def offsets(self) -> np.ndarray:
        return self._offsets

    @property
    def indptr(self) -> np.ndarray:
        """CSR row pointer (int64, read-only)."""
        return self._indptr

    @property
    def indices(self) -> np.ndarray:
        """CSR target indices (int32, sorted within each row, read-only)."""
        return self._indices

    @property
    def data(self) -> np.ndarray:
        """CSR qualities (float64, read-only)."""
        return self._data

    @property
    def name(self) -> str:
        return self._name

    @property
    def meta(self) -> dict[str, Any]:
        return json.loads(self._meta_json)

    @property
    def robot_names(self) -> tuple[str, ...]:
        return self._robot_names

    @property
    def trajectory_names(self) -> tuple[str, ...]:
        return self._trajectory_names

    @property
    def target_names(self) -> tuple[str, ...] | None:
        return self._target_names

    def target_name(self, i: int) -> str:
        """The name of target i (``"t{i}"`` when targets are unnamed)."""
        return self._target_names[i] if self._target_names is not None else f"t{i}"

    def n_trajectories(self, robot: int) -> int:
        """m_j, the number of candidate trajectories of robot ``robot``."""
        return int(self._offsets[robot + 1] - self._offsets[robot])

    @cached_property
    def trajectory_counts(self) -> np.ndarray:
        """``(n_robots,)`` m_j for every robot (read-only)."""
        return _frozen(np.diff(self._offsets))

    @cached_property
    def robot_of(self) -> np.ndarray:
        """``(n_candidates,)`` the robot owning each candidate (read-only)."""
        return _frozen(np.repeat(np.arange(self.n_robots), self.trajectory_counts))

    @cached_property
    def entry_candidate(self) -> np.ndarray:
        """``(nnz,)`` the candidate (row) of every stored quality (read-only)."""
        return _frozen(row_of_entries(self._indptr))

    @cached_property
    def entry_robot(self) -> np.ndarray:
        """``(nnz,)`` the robot owning every stored quality (read-only)."""
        return _frozen(self.robot_of[self.entry_candidate])

    @cached_property
    def target_robot_pairs(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(targets, robots, counts)``: every (target, robot) pair in which some candidate of
        the robot gives the target a positive quality, sorted by target then robot, with the
        number of such candidates (read-only arrays)."""
        k = self.n_robots
        positive = self._data > 0
        key = self._indices[positive].astype(np.int64) * k + self.entry_robot[positive]
        pairs, counts = np.unique(key, return_counts=True)
        return _frozen(pairs // k), _frozen(pairs % k), _frozen(counts)

    @cached_property
    def robots_per_target(self) -> np.ndarray:
        """``(n_targets,)`` how many robots can give each target a positive quality."""
        return _frozen(np.bincount(self.target_robot_pairs[0], minlength=self._n_targets))

    @cached_property
    def shared_targets(self) -> np.ndarray:
        """``(n_targets,)`` bool: can two or more robots give the target a positive quality?

        The formulations need variables only for these; a target seen by one robot is worth
        that robot's quality, whatever the others do.
        """
        return _frozen(self.robots_per_target >= 2)

    def candidate(self, robot: int, trajectory: int) -> int:
        """The candidate (row) index of trajectory ``trajectory`` of robot ``robot``."""
        m = self.n_trajectories(robot)
        if not 0 <= trajectory < m:
            raise IndexError(f"robot {robot} has trajectories 0..{m - 1}, not {trajectory}")
        return int(self._offsets[robot]) + trajectory

    def trajectory(self, robot: int, trajectory: int) -> tuple[np.ndarray, np.ndarray]:
        """``(targets, qualities)`` covered by trajectory ``trajectory`` of robot ``robot``."""
        c = self.candidate(robot, trajectory)
        lo, hi = self._indptr[c], self._indptr[c + 1]
        return self._indices[lo:hi], self._data[lo:hi]

    @cached_property
    def qualities(self):  # -> scipy.sparse.csr_array
        """The ``(n_candidates, n_targets)`` quality matrix as a read-only scipy CSR array."""
        from scipy.sparse import csr_array

        matrix = csr_array(
            (self._data, self._indices, self._indptr),
            shape=(self.n_candidates, self._n_targets), copy=False,
        )
        matrix.has_sorted_indices = True
        return matrix

    @cached_property
    def qualities_csc(self):  # -> scipy.sparse.csc_array
        """The quality matrix by target (CSC), for solvers that walk targets' candidates."""
        csc = self.qualities.tocsc()
        csc.sort_indices()
        for arr in (csc.data, csc.indices, csc.indptr):
            arr.setflags(write=False)
        return csc

    @cached_property
    def best_quality(self) -> np.ndarray:
        """``(n_targets,)`` the largest quality any candidate gives each target (read-only)."""
        best = np.zeros(self._n_targets)
        np.maximum.at(best, self._indices, self._data)
        return _frozen(best)

    @cached_property
    def exact_grid_exponent(self) -> int | None:
        """The exponent p of :attr:`exact_grid` (``exact_grid == 2.0 ** p``), or None when
        there is no grid; defined over the whole float64 range, also where 2^p is not a
        float64 (``p > 1023``: a sum T of qualities below 2^-972, subnormals included)."""
        total = float(np.sum(self._data))
        if total == 0.0:
            return 0
        ratio = 2.0 ** 52 / total
        if math.isfinite(ratio):
            p = math.floor(math.log2(ratio))
        else:  # T below 2^-972: the largest p with 2^p T <= 2^52, from T's exponent exactly
            fraction, exponent = math.frexp(total)
            p = 52 - exponent + (fraction == 0.5)
        scaled = np.ldexp(self._data, p)  # exact: no quality is scaled past 2^52
        return p if bool(np.all(scaled == np.floor(scaled))) else None

    @cached_property
    def exact_grid(self) -> float:
        """A power of two s such that every quality is a multiple of 1/s and every sum of
        qualities (or of differences of them) an exact float64 -- so float sums of this
        instance's data are exact in any order -- or 0.0 when there is none.

        s is the largest power of two with ``s * T <= 2**52`` (T the sum of all stored
        qualities); the qualities are on the grid when every ``q * s`` is an integer:
        integer qualities, dyadic fractions (0.5, 0.25, ...) and their rescalings by powers of
        two. Solvers use it to skip error bounds that cannot arise. On data so small that s
        exceeds the float64 range (T below 2^-972, e.g. subnormal qualities, whose sums are
        exact) it is ``math.inf``; :attr:`exact_grid_exponent` gives its exponent.
        """
        p = self.exact_grid_exponent
        if p is None:
            return 0.0
        return math.ldexp(1.0, p) if p <= 1023 else math.inf

    @cached_property
    def total_weight(self) -> float:
        """W = sum over targets of the largest quality any candidate gives it.

        An upper bound on the value of every assignment: the scale that mgc's tolerances are
        relative to.
        """
        return float(self.best_quality.sum())

    @cached_property
    def content_hash(self) -> str:
        """SHA-256 of the numbers that define the problem (offsets, qualities, n_targets).

        Names and ``meta`` are excluded: two instances with the same hash have the same
        optimum, so results can be cached by it.
        """
        h = hashlib.sha256()
        h.update(b"mgc-instance-content-1")
        h.update(np.int64(self._n_targets).tobytes())
        for arr in (self._offsets, self._indptr):
            h.update(np.ascontiguousarray(arr, dtype="<i8").tobytes())
        h.update(np.ascontiguousarray(self._indices, dtype="<i4").tobytes())
        h.update(np.ascontiguousarray(self._data, dtype="<f8").tobytes())
        return h.hexdigest()

    def check_assignment(self, assignment: Any, *, field: str = "assignment") -> np.ndarray:
        """Validate an assignment (one trajectory index per robot); return it as an int array.

        Raises :class:`InvalidArgumentError` naming the robot and value when an entry is not an
        integer in ``[0, m_j)`` or the length is not the number of robots.
        """
        try:
            arr = np.asarray(assignment)
        except (TypeError, ValueError):
            raise InvalidArgumentError(field, assignment, "must be a list of integers") from None
        if arr.ndim != 1 or arr.size != self.n_robots:
            raise InvalidArgumentError(
                field, assignment, f"must list one trajectory for each of the {self.n_robots} robots"
            )
        if arr.size and not np.issubdtype(arr.dtype, np.integer):
            if arr.dtype == object:  # Python integers beyond int64 (10**30), or not numbers
                if not all(isinstance(a, numbers.Integral) and not isinstance(a, bool)
                           for a in arr):
                    raise InvalidArgumentError(field, assignment, "entries must be integers")
                values = [int(a) for a in arr]
                for j, v in enumerate(values):
                    if not 0 <= v < self.n_trajectories(j):
                        raise self._trajectory_error(field, j, v)
                return np.array(values, dtype=np.int64)
            if arr.dtype.kind != "f" or not np.all(np.isfinite(arr)) \
                    or not np.all(np.equal(np.mod(arr, 1), 0)):
                raise InvalidArgumentError(field, assignment, "entries must be integers")
        bad = (arr < 0) | (arr >= self.trajectory_counts)  # before any cast: 1e300 stays 1e300
        if bad.any():
            j = int(np.flatnonzero(bad)[0])
            raise self._trajectory_error(field, j, int(arr[j]))
        return arr.astype(np.int64)

    def _trajectory_error(self, field: str, robot: int, value: int) -> InvalidArgumentError:
        return InvalidArgumentError(f"{field}[{robot}]", value, f"robot {robot} has "
                                    f"trajectories 0..{self.n_trajectories(robot) - 1}")

    def candidates_of(self, assignment: Any) -> np.ndarray:
        """The candidate (row) index chosen for each robot by ``assignment``."""
        return self._offsets[:-1] + self.check_assignment(assignment)

    def restrict(self, keep: Any) -> tuple[Instance, list[np.ndarray]]:
        """The instance with only the candidates where ``keep`` (a boolean per candidate) is True.

        Every robot must keep at least one trajectory. Returns ``(sub, kept)`` where
        ``kept[j]`` lists, for robot j, the original trajectory index of each trajectory of
        ``sub``; an assignment ``a`` of ``sub`` maps back as ``kept[j][a[j]]``. Names and
        ``meta`` are carried over.
        """
        keep = np.asarray(keep, dtype=bool)
        if keep.shape != (self.n_candidates,):
            raise InvalidArgumentError("keep", keep.shape, f"must have shape ({self.n_candidates},)")
        counts = np.add.reduceat(keep.astype(np.int64), self._offsets[:-1])
        if np.any(counts == 0):
            j = int(np.flatnonzero(counts == 0)[0])
            raise InvalidArgumentError(f"keep[robot {j}]", False, "every robot must keep a trajectory")
        rows = np.flatnonzero(keep)
        lengths = self._indptr[rows + 1] - self._indptr[rows]
        pos = concat_ranges(self._indptr[rows], lengths)
        indptr = np.zeros(rows.size + 1, dtype=_OFFSET)
        np.cumsum(lengths, out=indptr[1:])
        offsets = np.zeros(self.n_robots + 1, dtype=_OFFSET)
        np.cumsum(counts, out=offsets[1:])
        sub = Instance(
            indptr=indptr, indices=self._indices[pos], data=self._data[pos], offsets=offsets,
            n_targets=self._n_targets, robot_names=self._robot_names,
            trajectory_names=tuple(self._trajectory_names[c] for c in rows),
            target_names=self._target_names, name=self._name, meta_json=self._meta_json,
        )
        kept = [np.flatnonzero(keep[self._offsets[j]:self._offsets[j + 1]]) for j in range(self.n_robots)]
        return sub, kept

    # ------------------------------------------------------------------ comparison
    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Instance):
            return NotImplemented
        return (
            self._n_targets == other._n_targets
            and np.array_equal(self._offsets, other._offsets)
            and np.array_equal(self._indptr, other._indptr)
            and np.array_equal(self._indices, other._indices)
            and np.array_equal(self._data, other._data)
            and self._robot_names == other._robot_names
            and self._trajectory_names == other._trajectory_names
            and self._target_names == other._target_names
            and self._name == other._name
            and self._meta_json == other._meta_json
        )

    def __hash__(self) -> int:
        return hash(self.content_hash)

    def __repr__(self) -> str:
        name = f" {self._name!r}" if self._name else ""
        return (
            f"<Instance{name}: {self.n_robots} robots, {self.n_candidates} trajectories, "
            f"{self._n_targets} targets, {self.nnz} qualities>"
        )

    def __reduce__(self):
        return (_rebuild, (self._state(),))

    def _state(self) -> dict[str, Any]:
        return {
            "indptr": np.array(self._indptr), "indices": np.array(self._indices),
            "data": np.array(self._data), "offsets": np.array(self._offsets),
            "n_targets": self._n_targets, "robot_names": self._robot_names,
            "trajectory_names": self._trajectory_names, "target_names": self._target_names,
            "name": self._name, "meta_json": self._meta_json,
        }


def _rebuild(state: dict[str, Any]) -> Instance:
    return Instance(**state)
