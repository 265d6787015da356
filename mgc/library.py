"""Where the instance library lives.

The library (``instances/`` of an mgc clone: the generated, geometric and adversarial
instance files and ``instances/solutions.json``, their proven optima keyed by content hash)
is data of the repository, not of the installed package. :func:`library_path` finds it:

1. the folder named by the environment variable ``MGC_INSTANCES``;
2. ``instances/`` beside the package (a clone with an editable install);
3. ``instances/`` of the mgc clone the current folder is in: the current folder or the
   nearest folder above it whose ``pyproject.toml`` names the project ``mgc`` (a clone in
   which mgc was installed with ``pip install .``, so that the package itself lives in
   site-packages; run from the clone's root, ``notebooks/`` or ``analysis/``).

A folder counts only when it holds ``solutions.json``. No other folder above the current one
is looked at: a ``solutions.json`` lying about is never taken for the library's.
"""

from __future__ import annotations

import os
import re
from pathlib import Path

from mgc.errors import InvalidArgumentError

__all__ = ["BESIDE_PACKAGE", "ENVIRONMENT_VARIABLE", "library_path", "find_library"]

#: The environment variable naming the library folder.
ENVIRONMENT_VARIABLE = "MGC_INSTANCES"

#: ``instances/`` beside the package (a clone, an editable install).
BESIDE_PACKAGE = Path(__file__).resolve().parents[1] / "instances"


_PROJECT = re.compile(r'^name\s*=\s*["\']mgc["\']\s*$', re.M)


def _clone_root(start: Path) -> Path | None:
    """The nearest folder from ``start`` up whose pyproject.toml names the project mgc."""
    for folder in (start, *start.parents):
        project = folder / "pyproject.toml"
        try:
            if project.is_file() and _PROJECT.search(project.read_text(errors="replace")):
                return folder
        except OSError:
            return None
    return None


def _candidates() -> list[Path]:
    env = os.environ.get(ENVIRONMENT_VARIABLE)
    here = Path.cwd()
    clone = _clone_root(here)
    return ([Path(env)] if env else []) + [BESIDE_PACKAGE, here / "instances"] + (
        [clone / "instances"] if clone is not None else [])


def find_library() -> Path | None:
    """The instance library folder, or None when there is none (see the module docstring)."""
    for folder in _candidates():
        if (folder / "solutions.json").is_file():
            return folder
    return None


def library_path() -> Path:
    """The instance library folder; :class:`~mgc.errors.InvalidArgumentError` saying where
    it was looked for when there is none."""
    found = find_library()
    if found is None:
        env = os.environ.get(ENVIRONMENT_VARIABLE)
        raise InvalidArgumentError(
            "instances", env or str(BESIDE_PACKAGE),
            "the instance library (instances/solutions.json) was not found: run from a clone "
            f"of mgc or set {ENVIRONMENT_VARIABLE} to its folder")
    return found
