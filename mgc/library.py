"""Where the instance library lives.

The library (``instances/`` of an mgc clone: the generated, geometric and adversarial
instance files and ``instances/solutions.json``, their proven optima keyed by content hash)
is data of the repository, not of the installed package. :func:`library_path` finds it:

1. the folder named by the environment variable ``MGC_INSTANCES``;
2. ``instances/`` beside the package (a clone with an editable install);
3. ``instances/`` in the current folder (a clone in which mgc was installed with
   ``pip install .``, so the package itself lives in site-packages).

A folder counts only when it holds ``solutions.json``.
"""

from __future__ import annotations

import os
from pathlib import Path

from mgc.errors import InvalidArgumentError

__all__ = ["BESIDE_PACKAGE", "ENVIRONMENT_VARIABLE", "library_path", "find_library"]

#: The environment variable naming the library folder.
ENVIRONMENT_VARIABLE = "MGC_INSTANCES"

#: ``instances/`` beside the package (a clone, an editable install).
BESIDE_PACKAGE = Path(__file__).resolve().parents[1] / "instances"


def _candidates() -> list[Path]:
    env = os.environ.get(ENVIRONMENT_VARIABLE)
    return ([Path(env)] if env else []) + [BESIDE_PACKAGE, Path.cwd() / "instances"]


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
