"""One result type for every method.

A :class:`Result` reports, side by side, the value of the assignment found (``objective``,
a lower bound on the optimum) and a proven upper bound on the optimum (``bound``), in the
spirit of OR-Tools MathOpt's ``SolveResult``: the termination (``status``), the limit that
was hit if any (``limit``), the backend's own words (``message``), timings and statistics.

Statuses (:class:`Status`) say what is *proven*, whatever method ran; ``limit`` says, with any
status, which limit (``"time"``, ``"passes"``, ``"nodes"``, ...) cut the method's work short
(None: it ran to completion). The rules (:func:`settle_status` applies them in
:func:`mgc.solve`; the registry's contract test checks every method against them):

``optimal``
    proven optimal: a bound with ``bound - objective <= 1e-9 * max(|objective|, |bound|)``
    (:data:`OPTIMALITY_TOLERANCE`; relative to the data, so it does not depend on the units of
    the qualities), by any method -- a heuristic whose own certified bound
    meets its objective is reported optimal too.
``feasible``
    only for an *exact* method stopped by a limit before it proved optimality: ``objective``
    is the incumbent, ``bound`` the best proven bound, and ``limit`` is never None.
``approximate``
    an assignment that is not proven optimal and did not come from an exact method stopped
    at a limit: a heuristic's answer (``bound`` a proven upper bound where the method has
    one), also when a limit cut the heuristic short (``limit`` says which: ``lp-round`` and
    ``best`` whose LP ran out of time, a local search at its pass cap) -- and an exact
    method's answer when its backend finished but the gap it proved stays above the
    tolerance (a numerical disagreement, said in ``message``; there is no "gap" limit).
``relaxation``
    only a bound: the LP relaxation's optimum (``objective`` and ``assignment`` are None).
``no_solution``
    a limit was hit before any assignment (or bound) was found; ``limit`` says which.
``error``
    the backend failed (:class:`mgc.errors.SolverError`) inside a study job
    (:func:`mgc.studies.tasks.solve`): the stored record keeps the method and the failure in
    ``message``, so one broken solve is a row of the study, not a lost run. A direct call of
    :func:`mgc.solve` raises the SolverError instead.

Result files use the ``mgc-result`` JSON format (:meth:`Result.to_dict`,
:func:`save_result`, :func:`load_result`). Version 2 (written since the instance hash was
added) has the keys of version 1 plus ``instance_hash``, the
:attr:`mgc.Instance.content_hash` of the instance solved, so that ``mgc verify`` can tell a
result checked against the wrong instance; it may be null (a Result built by hand). Both
versions are read; a version-1 file loads with ``instance_hash = None`` (verify then says
the hash could not be compared).
"""

from __future__ import annotations

import enum
import json
import math
import os
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from mgc import tolerances
from mgc.errors import FormatError
from mgc.files import read_document, write_text_atomic

__all__ = ["Status", "Result", "OPTIMALITY_TOLERANCE", "RESULT_FORMAT", "RESULT_VERSION",
           "READABLE_VERSIONS",
           "HAS_ASSIGNMENT", "save_result", "load_result", "relative_gap", "settle_status",
           "status_problems", "derived_problems"]

#: Relative gap under which a result counts as proven optimal.
OPTIMALITY_TOLERANCE = tolerances.OPTIMALITY

RESULT_FORMAT = "mgc-result"
RESULT_VERSION = 2

#: The versions :meth:`Result.from_dict` reads (1: without ``instance_hash``).
READABLE_VERSIONS = (1, 2)


class Status(str, enum.Enum):
    """How a solve ended; see the module docstring for the meaning of each value."""

    OPTIMAL = "optimal"
    FEASIBLE = "feasible"
    APPROXIMATE = "approximate"
    RELAXATION = "relaxation"
    NO_SOLUTION = "no_solution"
    ERROR = "error"

    def __str__(self) -> str:
        return self.value


#: Statuses that carry an assignment.
HAS_ASSIGNMENT = frozenset({Status.OPTIMAL, Status.FEASIBLE, Status.APPROXIMATE})


def settle_status(result: "Result", kind: str) -> "Result":
    """``result`` with the status the rules of the module docstring give it.

    A result whose bound meets its objective is ``optimal`` (the message says so when the
    method itself reported less); ``feasible`` from a method that is not exact becomes
    ``approximate`` (its ``limit`` stays). ``kind`` is the method's registry kind.
    """
    changes: dict[str, Any] = {}
    if result.status in (Status.APPROXIMATE, Status.FEASIBLE) and result.gap is not None \
            and result.gap <= OPTIMALITY_TOLERANCE:
        changes["status"] = Status.OPTIMAL
        changes["message"] = result.message + "; proven optimal by its own bound"
    elif result.status is Status.FEASIBLE and kind != "exact":
        changes["status"] = Status.APPROXIMATE
    return result.replace(**changes) if changes else result


def status_problems(result: "Result", kind: str) -> list[str]:
    """How ``result`` breaks the status rules for a method of ``kind`` (empty: it keeps them)."""
    out = []
    s, gap = result.status, result.gap
    if s is Status.OPTIMAL and (gap is None or gap > OPTIMALITY_TOLERANCE):
        out.append(f"optimal without a bound within the tolerance (gap {gap})")
    if s is Status.FEASIBLE and (kind != "exact" or result.limit is None):
        out.append(f"feasible from a {kind} method with limit {result.limit!r}")
    if s in HAS_ASSIGNMENT and (result.assignment is None or result.objective is None):
        out.append(f"{s.value} without an assignment and objective")
    if s is Status.APPROXIMATE and gap is not None and gap <= OPTIMALITY_TOLERANCE:
        out.append("approximate although its bound proves it optimal")
    if s is Status.RELAXATION and (result.bound is None or result.assignment is not None
                                   or result.objective is not None):
        out.append("relaxation must carry a bound and no assignment")
    if s is Status.NO_SOLUTION and result.limit is None:
        out.append("no_solution without the limit that caused it")
    if kind == "relaxation" and s not in (Status.RELAXATION, Status.NO_SOLUTION, Status.ERROR):
        out.append(f"a relaxation reported {s.value}")
    if result.limit == "gap":
        out.append("'gap' is not a limit")
    return out


def derived_problems(doc: Mapping[str, Any]) -> list[str]:
    """How the *derived* fields of an ``mgc-result`` document (or a stored study record)
    disagree with the primary ones they are derived from (empty: they agree).

    ``gap`` is derived: it must be :func:`relative_gap` of ``objective`` and ``upper_bound``
    (to :data:`mgc.tolerances.VALUE_EQUAL`; it is in [0, 1]). :meth:`Result.from_dict`
    recomputes it rather than reading it, so an edited gap (a greedy result's set to 0) could
    otherwise pass unseen: :func:`mgc.verify.verify` fails such a document and the study
    store recomputes such a row.

    >>> derived_problems({"objective": 1.0, "upper_bound": 1.5, "gap": 0.0})
    ['the reported gap 0.0 is not that of objective 1.0 and bound 1.5 (0.333333)']
    """
    if "gap" not in doc:
        return []
    reported = doc.get("gap")
    objective, bound = doc.get("objective"), doc.get("upper_bound")
    numbers_ok = all(v is None or (isinstance(v, (int, float)) and not isinstance(v, bool))
                     for v in (objective, bound))
    expected = relative_gap(objective, bound) if numbers_ok else None
    if reported is None and expected is None:
        return []
    if isinstance(reported, bool) or not isinstance(reported, (int, float)) or expected is None \
            or not math.isfinite(reported) or abs(reported - expected) > tolerances.VALUE_EQUAL:
        shown = "-" if expected is None else f"{expected:.6g}"
        return [f"the reported gap {reported!r} is not that of objective {objective!r} and "
                f"bound {bound!r} ({shown})"]
    return []


def relative_gap(objective: float | None, bound: float | None) -> float | None:
    """``(bound - objective)^+ / max(|objective|, |bound|)`` (0 when both are 0), or None when
    either is missing.

    Relative to the values themselves, so scaling every quality leaves it unchanged; it is at
    most 1 for MGC's non-negative values (1 for objective 0 under a positive bound).

    >>> relative_gap(1.0, 4.0), relative_gap(1e-12, 4e-12), relative_gap(0.0, 0.0)
    (0.75, 0.75, 0.0)
    """
    if objective is None or bound is None:
        return None
    excess = bound - objective
    if excess <= 0:
        return 0.0
    return excess / max(abs(objective), abs(bound))


def _clean(value: Any) -> Any:
    """Make stats JSON-friendly: numpy scalars and arrays become Python numbers and lists."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, Mapping):
        return {str(k): _clean(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_clean(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return None
    return value


@dataclass(frozen=True, eq=False)
class Result:
    """The outcome of :func:`mgc.solve` (any method).

    Attributes
    ----------
    method : str
        The method's registered name.
    status : Status
    objective : float or None
        f(assignment), recomputed by :func:`mgc.evaluate` (never the backend's own number).
    assignment : tuple of int or None
        ``assignment[j]`` is robot j's trajectory index.
    bound : float or None
        A proven upper bound on the optimum, or None when the method has none.
    seconds : float
        Wall-clock time of the solve: :func:`mgc.solve` times the method's own work, after
        its preparation (imports, compiled code, backend processes; ``Method.prepare``).
    message : str
        A human summary; the backend's raw status words where there is a backend.
    limit : str or None
        The limit that cut the method's work short (``"time"``, ``"passes"``, ...), if any,
        whatever the status (see the module docstring).
    stats : dict
        Method-specific numbers (iterations, nodes, build/solve seconds, the LP's fractional
        solution, ...). Always JSON-serialisable after :meth:`to_dict`.
    certificate : numpy.ndarray or None
        A dual vector w >= 0 with ``mgc.dual_bound(instance, w) <= bound`` (equal up to the
        rounding of the method's own sums), when the bound is of that form; lets anyone
        re-check the bound.
    instance_hash : str or None
        :attr:`mgc.Instance.content_hash` of the instance solved (set by :func:`mgc.solve`).
    """

    method: str
    status: Status
    objective: float | None
    assignment: tuple[int, ...] | None
    bound: float | None
    seconds: float = 0.0
    message: str = ""
    limit: str | None = None
    stats: Mapping[str, Any] = field(default_factory=dict)
    certificate: np.ndarray | None = None
    instance_hash: str | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "status", Status(self.status))
        if self.assignment is not None:
            object.__setattr__(self, "assignment", tuple(int(a) for a in self.assignment))
        for name in ("objective", "bound"):
            v = getattr(self, name)
            if v is not None:
                object.__setattr__(self, name, float(v))
        if self.certificate is not None:
            cert = np.array(self.certificate, dtype=np.float64)
            cert.setflags(write=False)
            object.__setattr__(self, "certificate", cert)
        object.__setattr__(self, "stats", dict(self.stats))

    @property
    def gap(self) -> float | None:
        """Relative gap ``(bound - objective) / max(|objective|, |bound|)`` (None if either is
        missing); see :func:`relative_gap`."""
        return relative_gap(self.objective, self.bound)

    @property
    def is_optimal(self) -> bool:
        return self.status is Status.OPTIMAL

    @property
    def has_assignment(self) -> bool:
        return self.assignment is not None

    def replace(self, **changes: Any) -> "Result":
        """A copy with some fields changed."""
        from dataclasses import replace

        return replace(self, **changes)

    # ------------------------------------------------------------------ files
    def to_dict(self, *, certificate: bool = True) -> dict[str, Any]:
        """The ``mgc-result`` document, version :data:`RESULT_VERSION` (``upper_bound`` is the
        bound)."""
        doc: dict[str, Any] = {
            "format": RESULT_FORMAT,
            "version": RESULT_VERSION,
            "method": self.method,
            "status": self.status.value,
            "objective": self.objective,
            "upper_bound": self.bound,
            "gap": self.gap,
            "assignment": list(self.assignment) if self.assignment is not None else None,
            "seconds": self.seconds,
            "limit": self.limit,
            "message": self.message,
            "stats": _clean(self.stats),
            "instance_hash": self.instance_hash,
        }
        if certificate and self.certificate is not None:
            doc["certificate"] = {"kind": "dual", "w": self.certificate.tolist()}
        return doc

    @classmethod
    def from_dict(cls, doc: Mapping[str, Any], *, source: str | None = None) -> "Result":
        """Rebuild a Result from :meth:`to_dict` output (validating format and version)."""
        def fail(fieldname: str, value: Any, reason: str) -> FormatError:
            return FormatError(fieldname, value, reason, source=source)

        if doc.get("format") != RESULT_FORMAT:
            raise fail("format", doc.get("format"), f"expected {RESULT_FORMAT!r}")
        version = doc.get("version")
        if isinstance(version, bool) or version not in READABLE_VERSIONS:
            raise fail("version", version, "this mgc reads versions "
                       + ", ".join(map(str, READABLE_VERSIONS)))
        instance_hash = doc.get("instance_hash") if version >= 2 else None
        if instance_hash is not None and not isinstance(instance_hash, str):
            raise fail("instance_hash", instance_hash, "must be a string or null")
        try:
            status = Status(doc["status"])
        except (KeyError, ValueError):
            raise fail("status", doc.get("status"),
                       f"must be one of {', '.join(s.value for s in Status)}") from None
        cert = doc.get("certificate")
        w = None
        if cert is not None:
            if not isinstance(cert, Mapping) or cert.get("kind") != "dual" or not isinstance(cert.get("w"), list):
                raise fail("certificate", cert, "must be {'kind': 'dual', 'w': [...]}")
            try:
                w = np.asarray(cert["w"], dtype=np.float64)
            except (TypeError, ValueError):
                raise fail("certificate.w", "...", "must be a list of numbers") from None
        for key in ("objective", "upper_bound", "seconds"):
            v = doc.get(key)
            if v is not None and (isinstance(v, bool) or not isinstance(v, (int, float))):
                raise fail(key, v, "must be a number or null")
        assignment = doc.get("assignment")
        if assignment is not None and (
            not isinstance(assignment, list)
            or not all(isinstance(a, int) and not isinstance(a, bool) for a in assignment)
        ):
            raise fail("assignment", assignment, "must be a list of integers or null")
        return cls(
            method=str(doc.get("method", "")), status=status, objective=doc.get("objective"),
            assignment=assignment, bound=doc.get("upper_bound"),
            seconds=float(doc.get("seconds") or 0.0), message=str(doc.get("message", "")),
            limit=doc.get("limit"), stats=doc.get("stats") or {}, certificate=w,
            instance_hash=instance_hash,
        )

    def summary(self) -> str:
        """A short human-readable table."""
        def num(v: float | None) -> str:
            return "-" if v is None else f"{v:.10g}"

        gap = self.gap
        rows = [
            ("method", self.method),
            ("status", self.status.value + (f" ({self.limit} limit)" if self.limit else "")),
            ("objective", num(self.objective)),
            ("upper bound", num(self.bound)),
            ("gap", "-" if gap is None else f"{100 * gap:.4g}%"),
            ("assignment", "-" if self.assignment is None else " ".join(map(str, self.assignment))),
            ("seconds", f"{self.seconds:.4g}"),
            ("message", self.message or "-"),
        ]
        width = max(len(k) for k, _ in rows)
        return "\n".join(f"{k:<{width}}  {v}" for k, v in rows)


def save_result(result: Result, path: str | os.PathLike[str]) -> None:
    """Write ``result`` as an ``mgc-result`` file (atomic; gzip if the name ends in ``.gz``)."""

    write_text_atomic(path, json.dumps(result.to_dict(), indent=1, allow_nan=False) + "\n")


def load_result(path: str | os.PathLike[str]) -> Result:
    """Read an ``mgc-result`` file written by :func:`save_result` or ``mgc solve -o``."""

    doc, _ = read_document(path, RESULT_FORMAT)
    return Result.from_dict(doc, source=str(path))
