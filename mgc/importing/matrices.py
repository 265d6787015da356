"""Quality matrices from ``.npy``, ``.npz`` (numpy or scipy sparse) and CSV files.

Qualities ``q[j][x][i] >= 0`` of robot j's trajectory x for target i, zero meaning "not
covered"; the layouts are in :mod:`mgc.importing`. Every file is read through
:mod:`mgc.files` (regular files only, capped reads, the memory budget checked before an
array is loaded).
"""

from __future__ import annotations

import hashlib
import io
import math
import os
import re
import zipfile
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from mgc.errors import FormatError, InvalidArgumentError, InvalidInstanceError
from mgc.files import load_npy, max_read_bytes, read_bytes
from mgc.importing.tables import Table, number, numbers, read_table
from mgc.instance import MAX_TARGETS, Instance, check_fits
from mgc.validation import check_int

__all__ = ["read_matrix", "parse_trajectories", "MATRIX_SUFFIXES"]

#: File name endings :func:`read_matrix` reads.
MATRIX_SUFFIXES = (".npy", ".npz", ".csv", ".tsv", ".txt", ".csv.gz", ".tsv.gz", ".txt.gz")


def parse_trajectories(value: Any) -> int | tuple[int, ...] | None:
    """``trajectories=``: None, an int M (every robot M rows), a sequence or ``"M1,M2,..."``."""
    if value is None:
        return None
    if isinstance(value, str):
        parts = [p.strip() for p in value.split(",") if p.strip()]
        try:
            nums = [int(p) for p in parts]
        except ValueError:
            raise InvalidArgumentError("trajectories", value, "must be M or M1,M2,... "
                                       "(integers >= 1)") from None
        value = nums[0] if len(nums) == 1 else nums
    if isinstance(value, Sequence):
        counts = tuple(check_int(f"trajectories[{j}]", v, minimum=1) for j, v in enumerate(value))
        if not counts:
            raise InvalidArgumentError("trajectories", value, "name at least one count")
        return counts
    return check_int("trajectories", value, minimum=1)


def _offsets_of(rows: int, trajectories: int | tuple[int, ...] | None, source: str,
                what: str) -> np.ndarray:
    if trajectories is None:
        raise InvalidArgumentError("trajectories", None, f"{what} has {rows} rows; say which "
                                   "belong to which robot with --trajectories M (every robot M "
                                   "rows) or M1,M2,... (or a robot column or array)",
                                   source=source)
    if isinstance(trajectories, int):
        if rows % trajectories:
            raise InvalidArgumentError("trajectories", trajectories, f"{rows} rows are not a "
                                       f"whole number of robots with {trajectories} each",
                                       source=source)
        counts = [trajectories] * (rows // trajectories)
    else:
        counts = list(trajectories)
        if sum(counts) != rows:
            raise InvalidArgumentError("trajectories", ",".join(map(str, counts)),
                                       f"the counts add up to {sum(counts)}, the matrix has "
                                       f"{rows} rows", source=source)
    if not counts:
        raise FormatError("", source, "no rows: an instance needs at least one robot",
                          source=source)
    return np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)


def _check_values(data: np.ndarray, source: str, where) -> None:
    """Every quality finite and >= 0; ``where(k)`` names flat entry k."""
    bad = ~np.isfinite(data) | (data < 0)
    if bad.any():
        k = int(np.flatnonzero(bad)[0])
        raise FormatError(where(k), float(data.flat[k]), "a quality must be a finite number >= 0",
                          source=source)


def _real(arr: np.ndarray, source: str, field: str) -> np.ndarray:
    if arr.dtype == bool or np.issubdtype(arr.dtype, np.integer) or \
            np.issubdtype(arr.dtype, np.floating):
        return arr.astype(np.float64, copy=False)
    raise FormatError(field, str(arr.dtype), "qualities must be real numbers (bool, int or "
                      "float arrays)", source=source)


def _from_rows(dense: np.ndarray, offsets: np.ndarray, source: str, *, name: str,
               trajectory_names: Sequence[str] | None = None,
               target_names: Sequence[str] | None = None,
               robot_names: Sequence[str] | None = None, meta: dict | None = None) -> Instance:
    rows, n = dense.shape

    def where(k: int) -> str:
        r, i = divmod(k, max(n, 1))
        j = int(np.searchsorted(offsets, r, side="right") - 1)
        return f"row {r} (robot {j}, trajectory {r - int(offsets[j])}), target {i}"

    _check_values(dense, source, where)
    check_fits(n, rows, int(np.count_nonzero(dense)))
    r_idx, c_idx = np.nonzero(dense)
    indptr = np.zeros(rows + 1, dtype=np.int64)
    np.cumsum(np.bincount(r_idx, minlength=rows), out=indptr[1:])
    return Instance.from_csr(indptr, c_idx, dense[r_idx, c_idx], offsets, n, name=name,
                             trajectory_names=trajectory_names, target_names=target_names,
                             robot_names=robot_names, meta=meta)


def _load_npy(data: bytes, source: str, field: str = "") -> np.ndarray:
    return load_npy(data, source=source, field=field)


def _read_npz(data: bytes, source: str) -> dict[str, np.ndarray]:
    try:
        zf = zipfile.ZipFile(io.BytesIO(data))
        infos = zf.infolist()
    except (zipfile.BadZipFile, OSError, ValueError) as exc:
        raise FormatError("", source, f"not a numpy .npz file: {exc}", source=source) from None
    total = sum(i.file_size for i in infos)
    if total > max_read_bytes():
        raise FormatError("", source, f"its arrays expand to {total} bytes, more than the "
                          f"{max_read_bytes() / 2**20:.0f} MiB mgc reads (set MGC_MAX_BYTES to "
                          "change the limit)", source=source)
    out: dict[str, np.ndarray] = {}
    for info in infos:
        key = info.filename[:-4] if info.filename.endswith(".npy") else info.filename
        try:
            raw = zf.read(info)
        except (zipfile.BadZipFile, OSError, ValueError, EOFError, NotImplementedError) as exc:
            raise FormatError(key, "", f"damaged .npz member: {exc}", source=source) from None
        out[key] = _load_npy(raw, source, key)
    if not out:
        raise FormatError("", source, "an .npz file without arrays", source=source)
    return out


def _sparse_npz(arrays: dict[str, np.ndarray], source: str, source_bytes: int | None = None):
    """The (rows, n) CSR matrix of a scipy.sparse.save_npz file."""
    # scipy.sparse only for a sparse .npz: importing it costs 0.2-0.3 s (python -X importtime).
    import scipy.sparse as sp

    raw = arrays["format"].item() if arrays["format"].size == 1 else arrays["format"]
    fmt = raw.decode("ascii", "replace") if isinstance(raw, bytes) else str(raw)
    try:
        shape = tuple(int(v) for v in arrays["shape"])
        if len(shape) == 2 and "data" in arrays:  # the shape's memory, before any is allocated
            check_fits(max(shape[1], 0), max(shape[0], 0), arrays["data"].size,
                       source_bytes=source_bytes)
        if fmt in ("csr", "csc"):
            cls = sp.csr_array if fmt == "csr" else sp.csc_array
            mat = cls((arrays["data"], arrays["indices"], arrays["indptr"]), shape=shape)
        elif fmt == "coo":
            row = arrays.get("row", arrays.get("coords_0"))
            col = arrays.get("col", arrays.get("coords_1"))
            mat = sp.coo_array((arrays["data"], (row, col)), shape=shape)
        else:
            raise FormatError("format", fmt, "mgc reads sparse csr, csc and coo matrices",
                              source=source)
        mat = sp.csr_array(mat)
        mat.check_format(full_check=True)
    except InvalidInstanceError as exc:  # FormatError, or a shape too large for memory
        raise exc if exc.source else exc.with_source(source) from None
    except (KeyError, ValueError, TypeError, IndexError) as exc:
        raise FormatError("", source, f"not a valid scipy sparse matrix: {exc}",
                          source=source) from None
    if len(shape) != 2:
        raise FormatError("shape", list(shape), "a sparse matrix is 2-D", source=source)
    mat.sum_duplicates()
    return mat


def _matrix_meta(path: str, digest: str, layout: str) -> dict[str, Any]:
    return {"generator": "matrix", "generator_version": 1,
            "parameters": {"layout": layout},
            "sources": {"matrix": {"file": os.path.basename(path), "sha256": digest}}}


def _array_instance(arr: np.ndarray, source: str, trajectories, name: str, meta: dict,
                    offsets: np.ndarray | None = None, field: str = "") -> Instance:
    arr = _real(arr, source, field or "dtype")
    if arr.ndim == 3:
        k, m, n = arr.shape
        if trajectories is not None and trajectories != m:
            raise InvalidArgumentError("trajectories", trajectories, f"the (k, m, n) array has "
                                       f"m = {m} trajectories per robot", source=source)
        if k == 0 or m == 0:
            raise FormatError(field or "shape", list(arr.shape), "a (k, m, n) array needs k >= 1 "
                              "robots and m >= 1 trajectories", source=source)

        def where(flat: int) -> str:
            j, rest = divmod(flat, m * max(n, 1))
            x, i = divmod(rest, max(n, 1))
            return f"{field or 'qualities'}[{j}][{x}][{i}]"

        _check_values(arr, source, where)
        dense = arr.reshape(k * m, n)
        return _from_rows(dense, np.arange(0, k * m + 1, m, dtype=np.int64), source,
                          name=name, meta=meta)
    if arr.ndim == 2:
        if offsets is None:
            offsets = _offsets_of(arr.shape[0], trajectories, source, "the 2-D matrix")
        return _from_rows(arr, offsets, source, name=name, meta=meta)
    raise FormatError(field or "shape", list(arr.shape), "must be a (k, m, n) array or a 2-D "
                      "(rows, n) matrix", source=source)


def _npz_offsets(arrays: dict[str, np.ndarray], rows: int, source: str) -> np.ndarray | None:
    if "offsets" in arrays:
        off = arrays["offsets"]
        if off.ndim != 1 or not np.issubdtype(off.dtype, np.integer) or off.size < 2 \
                or off[0] != 0 or off[-1] != rows or np.any(np.diff(off) < 1):
            raise FormatError("offsets", off.tolist()[:8], f"must be increasing integers from 0 "
                              f"to the {rows} rows (k + 1 entries)", source=source)
        return off.astype(np.int64)
    if "robot" in arrays:
        rob = arrays["robot"]
        if rob.shape != (rows,) or not np.issubdtype(rob.dtype, np.integer):
            raise FormatError("robot", list(rob.shape), f"must be {rows} integers, one per row",
                              source=source)
        if rows and (rob[0] != 0 or np.any(np.diff(rob) < 0) or np.any(np.diff(rob) > 1)):
            k = int(np.flatnonzero(np.concatenate([[rob[0] != 0], (np.diff(rob) < 0) |
                                                   (np.diff(rob) > 1)]))[0])
            raise FormatError(f"robot[{k}]", int(rob[k]), "robot indices must run 0, 1, 2, ... "
                              "with each robot's rows together", source=source)
        return np.concatenate([[0], np.flatnonzero(np.diff(rob)) + 1, [rows]]).astype(np.int64)
    return None


def read_matrix(path: str | os.PathLike[str], *, trajectories: Any = None,
                name: str | None = None) -> Instance:
    """The instance of a quality matrix file (layouts in the module docstring);
    ``trajectories`` groups the rows of a 2-D matrix (:func:`parse_trajectories`).

    >>> import os, tempfile
    >>> import numpy as np
    >>> folder = tempfile.TemporaryDirectory()
    >>> q = np.array([[[1.0, 0.0, 2.0], [0.0, 3.0, 0.0]],    # robot 0: 2 trajectories
    ...               [[0.5, 0.5, 0.0], [0.0, 0.0, 4.0]]])   # robot 1, over 3 targets
    >>> np.save(os.path.join(folder.name, "q.npy"), q)
    >>> inst = read_matrix(os.path.join(folder.name, "q.npy"))
    >>> inst.name, inst.n_robots, inst.n_candidates, inst.n_targets, inst.nnz
    ('q', 2, 4, 3, 6)
    >>> inst.content_hash == Instance.from_dense(q).content_hash
    True
    >>> np.save(os.path.join(folder.name, "rows.npy"), q.reshape(4, 3))
    >>> read_matrix(os.path.join(folder.name, "rows.npy"), trajectories="1,3").trajectory_counts.tolist()
    [1, 3]
    >>> folder.cleanup()
    """
    source = os.fsdecode(os.fspath(path))
    lower = source.lower()
    if not lower.endswith(MATRIX_SUFFIXES):
        raise InvalidArgumentError("matrix", source, f"the name must end in one of "
                                   f"{', '.join(MATRIX_SUFFIXES)} (it chooses the format)")
    trajectories = parse_trajectories(trajectories)
    if name is None:
        name = Path(source).name.split(".")[0]
    if lower.endswith((".npy", ".npz")):
        data = read_bytes(path)
        digest = hashlib.sha256(data).hexdigest()
        if lower.endswith(".npy"):
            meta = _matrix_meta(source, digest, "npy")
            return _array_instance(_load_npy(data, source), source, trajectories, name, meta)
        arrays = _read_npz(data, source)
        if "format" in arrays and "shape" in arrays:
            meta = _matrix_meta(source, digest, "npz-sparse")
            mat = _sparse_npz(arrays, source, len(data))
            data_ = _real(mat.data, source, "data")
            offsets = _offsets_of(mat.shape[0], trajectories, source, "the sparse matrix")
            row = np.repeat(np.arange(mat.shape[0]), np.diff(mat.indptr))

            def where(k: int) -> str:
                j = int(np.searchsorted(offsets, row[k], side="right") - 1)
                return (f"row {int(row[k])} (robot {j}, trajectory {int(row[k]) - int(offsets[j])}), "
                        f"target {int(mat.indices[k])}")

            _check_values(data_, source, where)
            return Instance.from_csr(mat.indptr.astype(np.int64), mat.indices, data_, offsets,
                                     mat.shape[1], name=name, meta=meta)
        meta = _matrix_meta(source, digest, "npz")
        if "qualities" in arrays:
            key = "qualities"
        elif len(arrays) == 1:
            key = next(iter(arrays))
        else:
            raise FormatError("", source, f"arrays {', '.join(sorted(arrays))}: name the "
                              "qualities 'qualities' (numpy.savez(path, qualities=q))",
                              source=source)
        q = arrays[key]
        offsets = _npz_offsets(arrays, q.shape[0], source) if q.ndim == 2 else None
        if offsets is not None and trajectories is not None:
            raise InvalidArgumentError("trajectories", trajectories,
                                       "the file gives the robots' rows itself", source=source)
        return _array_instance(q, source, trajectories, name, meta, offsets=offsets, field=key)
    return _csv_matrix(path, source, trajectories, name)


def _csv_matrix(path: str | os.PathLike[str], source: str, trajectories, name: str) -> Instance:
    table = read_table(path)
    header = [h.lower() for h in table.header] if table.header is not None else None
    if header is not None and {"target", "quality"} <= set(header):
        return _long_matrix(table, trajectories, name, _matrix_meta(source, table.sha256, "csv-long"))
    meta = _matrix_meta(source, table.sha256, "csv")
    label_cols = {h: i for i, h in enumerate(header or []) if h in ("robot", "trajectory")}
    target_cols = [i for i in range(len(table.rows[0]) if table.rows else len(header or []))
                   if i not in label_cols.values()]
    if not table.rows:
        raise FormatError("", source, "no trajectories: the file has a header and no rows",
                          source=source)
    dense = np.column_stack([numbers(table, c, empty=0.0) for c in target_cols]) \
        if target_cols else np.zeros((len(table.rows), 0))
    robot_names = None
    if "robot" in label_cols:
        if trajectories is not None:
            raise InvalidArgumentError("trajectories", trajectories,
                                       "the file has a robot column, which groups the rows",
                                       source=source)
        labels = [row[label_cols["robot"]] for row in table.rows]
        starts = [0]
        seen = {labels[0]: 0}
        for r in range(1, len(labels)):
            if labels[r] != labels[r - 1]:
                if labels[r] in seen:
                    raise FormatError(f"line {table.lines[r]}, column 'robot'", labels[r],
                                      f"appears again after other robots (first at line "
                                      f"{table.lines[seen[labels[r]]]}): list each robot's "
                                      "trajectories together", source=source)
                seen[labels[r]] = r
                starts.append(r)
        offsets = np.array(starts + [len(labels)], dtype=np.int64)
        robot_names = [labels[s] for s in starts]
    else:
        offsets = _offsets_of(len(table.rows), trajectories, source, "the CSV matrix")
    traj_names = [row[label_cols["trajectory"]] for row in table.rows] \
        if "trajectory" in label_cols else None
    target_names = None
    if table.header is not None:
        names = [table.header[c] for c in target_cols]
        if names != [f"t{i}" for i in range(len(names))]:
            target_names = names
    return _from_rows(dense, offsets, source, name=name, meta=meta, robot_names=robot_names,
                      trajectory_names=traj_names, target_names=target_names)


_INDEX = re.compile(r"^\d+$")


def _long_matrix(table: Table, trajectories, name: str, meta: dict) -> Instance:
    source = table.source
    header = [h.lower() for h in table.header or ()]
    cols = {h: i for i, h in enumerate(header)}
    for need in ("robot", "trajectory", "target", "quality"):
        if need not in cols:
            raise FormatError("header", ",".join(table.header or ()), "a long (sparse) CSV has the "
                              "columns robot, trajectory, target, quality", source=source)
    extra = [h for h in header if h not in ("robot", "trajectory", "target", "quality")]
    if extra:
        raise FormatError("header", extra[0], "not a column of a long (sparse) CSV (robot, "
                          "trajectory, target, quality)", source=source)
    if trajectories is not None:
        raise InvalidArgumentError("trajectories", trajectories,
                                   "the file has a robot column, which groups the rows",
                                   source=source)
    if not table.rows:
        raise FormatError("", source, "no rows: an instance needs at least one robot",
                          source=source)
    robots: dict[str, dict[str, dict[int, float]]] = {}
    targets = [row[cols["target"]] for row in table.rows if row[cols["target"]]]
    by_index = bool(targets) and all(_INDEX.match(t) for t in targets)
    target_ids: dict[str, int] = {}
    for r, row in enumerate(table.rows):
        line = table.lines[r]
        robot, traj, target, qtext = (row[cols[c]] for c in ("robot", "trajectory", "target",
                                                              "quality"))
        for label, value in (("robot", robot), ("trajectory", traj)):
            if not value:
                raise FormatError(f"line {line}, column {label!r}", value, "is empty",
                                  source=source)
        covers = robots.setdefault(robot, {}).setdefault(traj, {})
        if not target and not qtext:
            continue  # declares a trajectory that covers nothing
        if not target:
            raise FormatError(f"line {line}, column 'target'", target, "is empty (a quality "
                              "needs its target)", source=source)
        value = number(qtext)
        if value is None or not math.isfinite(value) or value < 0:
            raise FormatError(f"line {line}, column 'quality'", qtext,
                              "a quality must be a finite number >= 0", source=source)
        if by_index:
            idx = int(target)
            if idx >= MAX_TARGETS:
                raise FormatError(f"line {line}, column 'target'", target, "a target index "
                                  f"must be below {MAX_TARGETS}", source=source)
        else:
            idx = target_ids.setdefault(target, len(target_ids))
        if idx in covers:
            raise FormatError(f"line {line}", f"{robot},{traj},{target}", "the same robot, "
                              "trajectory and target twice", source=source)
        covers[idx] = value
    n = (max(int(t) for t in targets) + 1 if targets else 0) if by_index else len(target_ids)
    check_fits(n, sum(len(t) for t in robots.values()), len(targets))
    covers_list = [list(trajs.values()) for trajs in robots.values()]
    return Instance.from_covers(
        covers_list, n_targets=n, robot_names=list(robots),
        trajectory_names=[t for trajs in robots.values() for t in trajs],
        target_names=None if by_index else list(target_ids), name=name, meta=meta)
