"""The check of stored solve records (:func:`check_solve`), kept apart from the solve task
(:mod:`mgc.studies.tasks`) so that its imports are not part of the task's code fingerprint.

See :mod:`mgc.studies.tasks` for what is checked and :mod:`mgc.studies.checks` for how the
runner uses the answer.
"""

from __future__ import annotations

from typing import Any

import numpy as np

import mgc
from mgc.result import (HAS_ASSIGNMENT, OPTIMALITY_TOLERANCE, Result, Status, derived_problems,
                        relative_gap)
from mgc.studies.tasks import CHECK_ENUMERATE_LIMIT, CHECK_RTOL
from mgc.verify import verify

__all__ = ["check_solve"]


def check_solve(instance: Any, record: dict[str, Any], certificate: Any = None, *,
                authentic: bool = False) -> str | None:
    """Why a stored solve ``record`` does not hold for ``instance`` (None: it holds).

    Cheap next to a solve: one :func:`mgc.evaluate`, one :func:`mgc.dual_bound` with a
    ``certificate`` (the dual vector w), and, for a row that is not ``authentic``, the proof
    of its claims: greedy recomputed and enumeration of at most
    :data:`~mgc.studies.tasks.CHECK_ENUMERATE_LIMIT` assignments where the certificate does
    not prove them (:func:`mgc.verify.verify` without its LP and exact re-solves); a claim
    that stays unproven fails. Tolerances are relative to the instance's total weight W.
    """
    try:
        status = Status(record.get("status"))
    except ValueError:
        return f"unknown status {record.get('status')!r}"
    if status is Status.ERROR:
        return None
    facts = record.get("instance") or {}
    if facts.get("content_hash") not in (None, instance.content_hash):
        return "the record is of another instance (content hash differs)"
    slack = CHECK_RTOL * max(instance.total_weight, np.finfo(float).tiny)
    objective, bound = record.get("objective"), record.get("upper_bound")
    assignment = record.get("assignment")
    if status in HAS_ASSIGNMENT:
        if assignment is None or objective is None:
            return f"status {status.value} without an assignment and objective"
        try:
            value = mgc.evaluate(instance, assignment)
        except mgc.InvalidArgumentError as exc:
            return f"the stored assignment is not feasible: {exc}"
        if abs(value - objective) > slack:
            return f"stored objective {objective!r}, but the assignment is worth {value!r}"
    elif assignment is not None or (status is Status.RELAXATION and objective is not None):
        return f"status {status.value} with an assignment or objective"
    if certificate is not None and bound is not None:
        try:
            proven = mgc.dual_bound(instance, certificate)
        except mgc.InvalidArgumentError as exc:
            return f"the stored certificate is not valid: {exc}"
        if bound < proven - slack:
            return f"stored bound {bound!r}, but its certificate proves only {proven!r}"
    if bound is not None and objective is not None and bound < objective - slack:
        return f"stored bound {bound!r} is below the objective {objective!r}"
    if status is Status.OPTIMAL:
        gap = relative_gap(objective, bound)
        if gap is None or gap > OPTIMALITY_TOLERANCE:
            return f"status optimal, but the stored bound {bound!r} leaves a gap of {gap!r}"
    derived = derived_problems(record)
    if derived:
        return derived[0]
    if authentic:
        # What this user's mgc wrote, unedited: its claims stand as a fresh solve's do (the
        # checks above still catch a record that does not fit its instance); the proofs
        # below are for rows that are not authentic.
        return None
    # The proof verify constructs, without its LP and exact re-solves.
    doc = {k: v for k, v in record.items() if k != "instance"}
    doc.setdefault("format", "mgc-result")
    doc.setdefault("version", 2)
    if certificate is not None:
        doc["certificate"] = {"kind": "dual", "w": np.asarray(certificate, dtype=float).tolist()}
    try:
        result = Result.from_dict(doc)
    except mgc.MGCError as exc:
        return f"the stored record is not a result: {exc}"
    report = verify(instance, result, lp=False, enumerate_limit=CHECK_ENUMERATE_LIMIT,
                    resolve=False)
    for check in report.failed:
        why = f"{check.name}: {check.detail}"
        if check.name in ("bound proven", "optimal") and check.detail.startswith("not proven"):
            why += " (and the row is not authenticated, so its claim is not taken on trust)"
        return why
    return None
