"""Instance files: the ``mgc-instance`` JSON format, version 1.

A file is one JSON object::

    {"format": "mgc-instance", "version": 1, "name": "demo", "n_targets": 4,
     "targets": ["optional", "names", "of", "targets"],
     "robots": [{"name": "r0",
                 "trajectories": [{"name": "stay", "covers": [[0, 1.0], [3, 0.5]]}]}],
     "meta": {"generator": "...", "parameters": {}, "seed": 0}}

``covers`` lists ``[target_index, quality]`` pairs (target indices from 0, qualities finite
and >= 0, a target at most once per trajectory). Required keys: ``format``, ``version``,
``n_targets``, ``robots`` and, per robot, ``trajectories`` and, per trajectory, ``covers``.
Optional: ``name`` (top level, robot, trajectory), ``targets`` and ``meta`` (any JSON object).

**Unknown keys are an error** (naming the key and where it is), so a misspelt key never
silently drops data; free-form data belongs in ``meta``. A file of a newer ``version`` is
refused with a message saying so. The JSON Schema is ``mgc/schemas/mgc-instance-1.json``.

Files whose name ends in ``.gz`` are written gzip-compressed; reading detects gzip by its
magic bytes, whatever the name. Writing is atomic (a temporary file renamed over the target),
so an interrupted save never leaves a truncated file, and deterministic (same instance, same
bytes; gzip headers carry no time stamp).

Round trip: ``load(save(inst))`` equals ``inst`` exactly (float qualities are written with
Python's shortest round-tripping representation). Covers are written sorted by target index;
robot and trajectory names are always written (defaults ``r{j}`` and ``x{x}``).
"""

from __future__ import annotations

import json
import math
import os
from typing import Any

import numpy as np

from mgc.errors import FormatError, InvalidArgumentError, InvalidInstanceError
from mgc.files import check_text, parse_document, read_text, write_text_atomic
from mgc.instance import Instance, check_fits

__all__ = [
    "FORMAT",
    "VERSION",
    "load",
    "save",
    "loads",
    "dumps",
    "to_document",
    "from_document",
]

FORMAT = "mgc-instance"
VERSION = 1

_TOP_KEYS = {"format", "version", "name", "n_targets", "targets", "robots", "meta"}
_ROBOT_KEYS = {"name", "trajectories"}
_TRAJ_KEYS = {"name", "covers"}


# ---------------------------------------------------------------------- instances
def _fail(field: str, value: Any, reason: str) -> FormatError:
    return FormatError(field, value, reason)


def _check_keys(obj: Any, allowed: set[str], required: set[str], where: str) -> None:
    if not isinstance(obj, dict):
        raise _fail(where or "document", obj, "must be a JSON object")
    unknown = sorted(set(obj) - allowed)
    if unknown:
        raise _fail(f"{where}.{unknown[0]}" if where else unknown[0], obj[unknown[0]],
                    f"unknown key (known: {', '.join(sorted(allowed))}; put free-form data in 'meta')")
    missing = sorted(required - set(obj))
    if missing:
        raise _fail(f"{where}.{missing[0]}" if where else missing[0], None, "required key is missing")


def _is_quality(q: Any) -> bool:
    """A finite number >= 0 (an integer too large for a float is not finite)."""
    if isinstance(q, bool) or not isinstance(q, (int, float)):
        return False
    try:
        value = float(q)
    except OverflowError:  # an integer too large for a float (400 digits, say)
        return False
    return math.isfinite(value) and value >= 0


def _name(field: str, value: Any) -> str:
    if not isinstance(value, str):
        raise _fail(field, value, "must be a string")
    return check_text(field, value)


def from_document(doc: dict, *, source: str | None = None,
                  source_bytes: int | None = None) -> Instance:
    """Build an :class:`Instance` from a parsed ``mgc-instance`` document (see module doc).

    ``source_bytes`` is the size of the text it was parsed from: the memory check then also
    refuses a small file that declares a huge instance (:func:`mgc.instance.check_fits`).
    """
    try:
        return _from_document(doc, source_bytes)
    except InvalidInstanceError as exc:
        raise exc.with_source(source) if source else exc


def _from_document(doc: dict, source_bytes: int | None) -> Instance:
    if not isinstance(doc, dict):
        raise _fail("", doc, "the document must be a JSON object")
    if doc.get("format") != FORMAT:
        raise _fail("format", doc.get("format"), f"expected {FORMAT!r}")
    version = doc.get("version")
    if isinstance(version, bool) or not isinstance(version, int):
        raise _fail("version", version, "must be an integer")
    if version != VERSION:
        newer = " (written by a newer mgc?)" if version > VERSION else ""
        raise _fail("version", version, f"unsupported version{newer}; this mgc reads version {VERSION}")
    _check_keys(doc, _TOP_KEYS, {"format", "version", "n_targets", "robots"}, "")
    n_targets = doc["n_targets"]
    if isinstance(n_targets, bool) or not isinstance(n_targets, int):
        raise _fail("n_targets", n_targets, "must be an integer")
    if n_targets < 0:
        raise _fail("n_targets", n_targets, "must be >= 0")
    name = _name("name", doc.get("name", ""))
    robots = doc["robots"]
    if not isinstance(robots, list):
        raise _fail("robots", robots, "must be a list")
    if not robots:
        raise _fail("robots", robots, "an instance needs at least one robot")
    robot_names: list[str] = []
    traj_names: list[str] = []
    indptr = [0]
    offsets = [0]
    targets_flat: list[Any] = []
    qualities_flat: list[Any] = []
    for j, robot in enumerate(robots):
        where = f"robots[{j}]"
        _check_keys(robot, _ROBOT_KEYS, {"trajectories"}, where)
        robot_names.append(_name(f"{where}.name", robot.get("name", f"r{j}")))
        trajectories = robot["trajectories"]
        if not isinstance(trajectories, list):
            raise _fail(f"{where}.trajectories", trajectories, "must be a list")
        if not trajectories:
            raise _fail(f"{where}.trajectories", trajectories, "every robot needs at least one trajectory")
        for x, traj in enumerate(trajectories):
            tw = f"{where}.trajectories[{x}]"
            _check_keys(traj, _TRAJ_KEYS, {"covers"}, tw)
            traj_names.append(_name(f"{tw}.name", traj.get("name", f"x{x}")))
            covers = traj["covers"]
            if not isinstance(covers, list):
                raise _fail(f"{tw}.covers", covers, "must be a list of [target, quality] pairs")
            seen: set[int] = set()
            for p, pair in enumerate(covers):
                if not isinstance(pair, list) or len(pair) != 2:
                    raise _fail(f"{tw}.covers[{p}]", pair, "must be a [target, quality] pair")
                t, q = pair
                if isinstance(t, bool) or not isinstance(t, int):
                    raise _fail(f"{tw}.covers[{p}][0]", t, "target index must be an integer")
                if not 0 <= t < n_targets:
                    raise _fail(f"{tw}.covers[{p}][0]", t, f"target index out of range [0, {n_targets})")
                if t in seen:
                    raise _fail(f"{tw}.covers[{p}][0]", t, "the same target is listed twice in one trajectory")
                seen.add(t)
                if not _is_quality(q):
                    raise _fail(f"{tw}.covers[{p}][1]", q, "quality must be a finite number >= 0")
                targets_flat.append(t)
                qualities_flat.append(q)
            indptr.append(len(targets_flat))
        offsets.append(len(traj_names))
    check_fits(n_targets, len(traj_names), len(targets_flat), source_bytes=source_bytes)
    targets = doc.get("targets")
    if targets is not None:
        if not isinstance(targets, list) or len(targets) != n_targets:
            raise _fail("targets", targets, f"must be a list of {n_targets} names")
        for i, t in enumerate(targets):
            _name(f"targets[{i}]", t)
    meta = doc.get("meta", {})
    if not isinstance(meta, dict):
        raise _fail("meta", meta, "must be a JSON object")  # its nesting is checked by Instance
    return Instance.from_csr(
        np.asarray(indptr, dtype=np.int64), np.asarray(targets_flat, dtype=np.int64),
        np.asarray(qualities_flat, dtype=np.float64), np.asarray(offsets, dtype=np.int64),
        n_targets, robot_names=robot_names, trajectory_names=traj_names,
        target_names=targets, name=name, meta=meta,
    )


def to_document(instance: Instance) -> dict[str, Any]:
    """The ``mgc-instance`` version-1 document (a dict) describing ``instance``."""
    doc: dict[str, Any] = {"format": FORMAT, "version": VERSION, "name": instance.name,
                           "n_targets": instance.n_targets}
    if instance.target_names is not None:
        doc["targets"] = list(instance.target_names)
    indptr, indices, data = instance.indptr, instance.indices.tolist(), instance.data.tolist()
    robots = []
    for j in range(instance.n_robots):
        trajs = []
        for c in range(int(instance.offsets[j]), int(instance.offsets[j + 1])):
            lo, hi = int(indptr[c]), int(indptr[c + 1])
            trajs.append({"name": instance.trajectory_names[c],
                          "covers": [[indices[k], data[k]] for k in range(lo, hi)]})
        robots.append({"name": instance.robot_names[j], "trajectories": trajs})
    doc["robots"] = robots
    doc["meta"] = instance.meta
    return doc


def dumps(instance: Instance) -> str:
    """The file text for ``instance``: deterministic, one trajectory per line.

    Equal to encoding :func:`to_document` with ``", "`` / ``": "`` separators, but built from
    the arrays directly (floats via ``float.__repr__``, as :mod:`json` writes them), which is
    several times faster on large instances.
    """
    enc = json.JSONEncoder(allow_nan=False, separators=(", ", ": "), ensure_ascii=False)
    head = {"format": FORMAT, "version": VERSION, "name": instance.name,
            "n_targets": instance.n_targets}
    if instance.target_names is not None:
        head["targets"] = list(instance.target_names)
    lines = ["{"]
    for key, value in head.items():
        lines.append(f"  {enc.encode(key)}: {enc.encode(value)},")
    lines.append('  "robots": [')
    pairs = [f"[{i}, {q!r}]" for i, q in zip(instance.indices.tolist(), instance.data.tolist())]
    indptr = instance.indptr.tolist()
    offsets = instance.offsets.tolist()
    names = instance.trajectory_names
    k = instance.n_robots
    for j in range(k):
        lines.append(f'    {{"name": {enc.encode(instance.robot_names[j])}, "trajectories": [')
        last = offsets[j + 1] - 1
        for c in range(offsets[j], offsets[j + 1]):
            covers = ", ".join(pairs[indptr[c]:indptr[c + 1]])
            comma = "," if c < last else ""
            lines.append(f'      {{"name": {enc.encode(names[c])}, "covers": [{covers}]}}{comma}')
        lines.append("    ]}" + ("," if j + 1 < k else ""))
    lines.append("  ],")
    lines.append(f'  "meta": {json.dumps(instance.meta, sort_keys=True, allow_nan=False)}')
    lines.append("}")
    return "\n".join(lines) + "\n"


def loads(text: str, *, source: str | None = None) -> Instance:
    """Parse ``mgc-instance`` JSON text."""
    doc, _ = parse_document(text, FORMAT, source=source, free_form=())
    return from_document(doc, source=source, source_bytes=len(text))


def load(path: str | os.PathLike[str]) -> Instance:
    """Read an instance file (``.json`` or gzip-compressed).

    Every problem with the file is one :class:`mgc.errors.FormatError` (or
    :class:`~mgc.errors.InvalidInstanceError`) whose message starts with the path and names
    the field and value; a path that is not a readable regular file is an
    :class:`~mgc.errors.InvalidArgumentError`; a missing file raises :class:`FileNotFoundError`.
    Reading is capped and never blocks (:mod:`mgc.files`), and a file that declares an
    instance far larger than itself is refused before anything is allocated
    (:func:`mgc.instance.check_fits`).
    """
    source = os.fspath(path)
    text = read_text(path)
    doc, _ = parse_document(text, FORMAT, source=str(source), free_form=())
    return from_document(doc, source=str(source), source_bytes=len(text))


def save(instance: Instance, path: str | os.PathLike[str]) -> None:
    """Write ``instance`` to ``path`` atomically; gzip-compressed if the name ends in ``.gz``."""
    if not isinstance(instance, Instance):
        raise InvalidArgumentError("instance", type(instance).__name__, "must be an mgc.Instance")
    write_text_atomic(path, dumps(instance))

