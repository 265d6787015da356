"""Robot and target positions from CSV files, and the instance they make.

:func:`read_positions` reads a robots or targets CSV (the columns, header and layouts are in
:mod:`mgc.importing`) into :class:`Positions`; :func:`positions_instance` covers them as the
geometric generator does (:func:`mgc.scenes.from_positions`) and records both files in the
instance's meta.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from mgc.errors import FormatError, InvalidArgumentError
from mgc.importing.tables import column_label, numbers, read_table
from mgc.instance import Instance
from mgc.scenes.coverage import from_positions
from mgc.validation import COORDINATE_LIMIT, check_choice

__all__ = ["Positions", "read_positions", "positions_instance"]

_ROBOT_COLUMNS = ("x", "y", "z", "name")
_TARGET_COLUMNS = ("x", "y", "vx", "vy", "name")


@dataclass(frozen=True, eq=False)
class Positions:
    """Positions read from a CSV file: ``xy`` ``(n, 2)``; ``z`` ``(n,)`` or None (robots);
    ``velocities`` ``(n, 2)`` or None (targets); ``names`` or None; ``source`` the file;
    ``sha256`` of its (decompressed) text."""

    xy: np.ndarray
    z: np.ndarray | None
    velocities: np.ndarray | None
    names: tuple[str, ...] | None
    source: str
    sha256: str

    def __len__(self) -> int:
        return self.xy.shape[0]

    @property
    def array(self) -> np.ndarray:
        """``(n, 2)`` or, with altitudes, ``(n, 3)``."""
        return self.xy if self.z is None else np.column_stack([self.xy, self.z])


def read_positions(path: str | os.PathLike[str], *, role: str = "robots") -> Positions:
    """Read a robots (``role="robots"``) or targets (``role="targets"``) CSV (format in the
    module docstring).

    >>> import tempfile
    >>> from pathlib import Path
    >>> folder = tempfile.TemporaryDirectory()
    >>> path = Path(folder.name, "robots.csv")
    >>> _ = path.write_text("name,x,y,z\\nalpha,0,0,3.5\\nbeta,10,0,2.5\\n")
    >>> robots = read_positions(path)
    >>> robots.names, robots.array.tolist()
    (('alpha', 'beta'), [[0.0, 0.0, 3.5], [10.0, 0.0, 2.5]])
    >>> _ = path.write_text("x,y\\n1,2\\n3,north\\n")
    >>> read_positions(path)  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    mgc.errors.FormatError: .../robots.csv: line 3, column 'y' = 'north': not a number
    >>> folder.cleanup()
    """
    role = check_choice("role", role, ("robots", "targets"))
    table = read_table(path)
    allowed = _ROBOT_COLUMNS if role == "robots" else _TARGET_COLUMNS
    if table.header is not None:
        names = [h.lower() for h in table.header]
        for col, h in enumerate(names):
            if h not in allowed:
                raise FormatError(f"header, column {col + 1}", table.header[col],
                                  f"not a column of a {role} file (its columns: "
                                  f"{', '.join(allowed)})", source=table.source)
        columns = {h: i for i, h in enumerate(names)}
    else:
        width = len(table.rows[0])
        layouts = {2: ("x", "y"), 3: ("x", "y", "z")} if role == "robots" else \
            {2: ("x", "y"), 4: ("x", "y", "vx", "vy")}
        if width not in layouts:
            raise FormatError("line 1", width, f"fields without a header: a {role} file has "
                              f"{' or '.join(', '.join(v) for v in layouts.values())}",
                              source=table.source)
        columns = {h: i for i, h in enumerate(layouts[width])}
    for need in ("x", "y"):
        if need not in columns:
            raise FormatError("header", ",".join(table.header or ()), f"needs a column {need!r}",
                              source=table.source)
    if ("vx" in columns) != ("vy" in columns):
        raise FormatError("header", ",".join(table.header or ()), "give both vx and vy",
                          source=table.source)
    if role == "robots" and not table.rows:
        raise FormatError("", table.source, "no robots: give at least one row", source=table.source)
    xy = np.column_stack([numbers(table, columns["x"], limit=COORDINATE_LIMIT),
                          numbers(table, columns["y"], limit=COORDINATE_LIMIT)]) \
        if table.rows else np.zeros((0, 2))
    z = None
    if "z" in columns:
        z = numbers(table, columns["z"], limit=COORDINATE_LIMIT)
        neg = np.flatnonzero(z < 0)
        if neg.size:
            r = int(neg[0])
            raise FormatError(f"line {table.lines[r]}, column {column_label(table, columns['z'])}",
                              table.rows[r][columns["z"]], "an altitude must be >= 0",
                              source=table.source)
    vel = None
    if "vx" in columns:
        vel = np.column_stack([numbers(table, columns["vx"], limit=COORDINATE_LIMIT),
                               numbers(table, columns["vy"], limit=COORDINATE_LIMIT)]) \
            if table.rows else np.zeros((0, 2))
    names = None
    if "name" in columns:
        names = tuple(row[columns["name"]] for row in table.rows)
        seen: dict[str, int] = {}
        for r, nm in enumerate(names):
            if not nm:
                raise FormatError(f"line {table.lines[r]}, column 'name'", nm, "a name is empty",
                                  source=table.source)
            if nm in seen:
                raise FormatError(f"line {table.lines[r]}, column 'name'", nm,
                                  f"the same name as line {seen[nm]}", source=table.source)
            seen[nm] = table.lines[r]
    return Positions(xy=xy, z=z, velocities=vel, names=names, source=table.source,
                     sha256=table.sha256)


def positions_instance(robots: str | os.PathLike[str] | Positions,
                       targets: str | os.PathLike[str] | Positions, *, rng: Any = 0,
                       name: str | None = None, **options: Any) -> Instance:
    """The instance of a robots CSV and a targets CSV (paths or :class:`Positions`), with
    the geometric generator's motion and quality ``options`` (``m`` required; see
    :func:`mgc.scenes.from_positions`). The meta records both files' names and
    SHA-256, so an instance says where it came from.

    >>> import tempfile
    >>> from pathlib import Path
    >>> folder = tempfile.TemporaryDirectory()
    >>> robots, targets = Path(folder.name, "robots.csv"), Path(folder.name, "targets.csv")
    >>> _ = robots.write_text("x,y\\n0,0\\n10,0\\n")
    >>> _ = targets.write_text("x,y\\n0.5,0\\n9,1\\n30,30\\n")
    >>> inst = positions_instance(robots, targets, m=5, motion="grid4", quality="binary")
    >>> inst.name, inst.n_robots, inst.n_candidates, inst.n_targets
    ('robots-targets', 2, 10, 3)
    >>> inst.meta["parameters"]["quality"], inst.meta["sources"]["robots"]["file"]
    ('binary', 'robots.csv')
    >>> folder.cleanup()
    """
    r = robots if isinstance(robots, Positions) else read_positions(robots, role="robots")
    t = targets if isinstance(targets, Positions) else read_positions(targets, role="targets")
    sources = {role: {"file": os.path.basename(p.source), "sha256": p.sha256}
               for role, p in (("robots", r), ("targets", t))}
    if name is None:
        name = f"{Path(r.source).name.split('.')[0]}-{Path(t.source).name.split('.')[0]}"
    try:
        return from_positions(r.array, t.xy, velocities=t.velocities, rng=rng, name=name,
                              robot_names=r.names, target_names=t.names,
                              meta={"sources": sources}, **options)
    except InvalidArgumentError as exc:
        if exc.field == "target_speed" and t.velocities is not None:
            raise InvalidArgumentError("target_speed", exc.value, "the targets file gives vx, "
                                       "vy: do not also give a target speed",
                                       source=t.source) from None
        raise
