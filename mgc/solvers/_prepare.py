"""What methods do before :func:`mgc.solve` starts its clock (their records' ``prepare``).

Imports, loading compiled code and starting a backend process are not the solve: each
function here does one such thing for an instance and the options the method will get, and
:func:`combine` joins them into a record's ``prepare`` (see :class:`~mgc.solvers.registry.Method`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

from mgc.solvers._deadline import prepare_child, use_child
from mgc.solvers.greedy import prepare
from mgc.solvers.highs import load_highspy

__all__ = ["greedy_kernel", "highs", "cvxpy", "combine"]

Prepare = Callable[[Any, dict[str, Any]], None]


def greedy_kernel(instance: Any, options: dict[str, Any]) -> None:
    """Load the numba kernel of greedy when greedy will run it on ``instance``."""

    prepare(instance, {"engine": options.get("engine", "auto")})


def highs(instance: Any, options: dict[str, Any]) -> None:
    """Import highspy (and silence its banner)."""

    load_highspy()


def cvxpy(instance: Any, options: dict[str, Any]) -> None:
    """Start the worker process a cvxpy solve runs in (it imports cvxpy), or import cvxpy
    here when the solve runs here (:func:`mgc.solvers._deadline.use_child`)."""

    if use_child(options.get("time_limit")):
        prepare_child()
    else:
        import cvxpy as _  # noqa: F401

        highs(instance, options)


def combine(*steps: Prepare) -> Prepare:
    """One ``prepare`` running ``steps`` in order."""
    def prepare(instance: Any, options: dict[str, Any]) -> None:
        for step in steps:
            step(instance, options)
    return prepare
