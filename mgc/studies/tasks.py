"""Tasks a study can run (see :mod:`mgc.studies.jobs`); a task returns a JSON dict.

``solve(instance, method=..., time_limit=..., **options)``
    :func:`mgc.solve`; the record is :meth:`mgc.Result.to_dict` *with* its dual certificate
    (the store keeps it apart, compressed; see :mod:`mgc.studies.store`) and without stats
    lists longer than :data:`MAX_STAT_LIST` (such as the LP's fractional solution), plus
    ``instance`` facts (content hash, name, sizes). When the backend fails
    (:class:`mgc.errors.SolverError`) the record is a Result of status ``error`` whose
    ``message`` says how, so the study keeps the row (an error row, rerun by
    ``retry_errors``) and goes on; bad arguments still raise. Its code fingerprint includes
    the method's own module (``solve.code_modules``).

A stored solve record is **checked before it is shown** (:func:`check_solve`, the task's
``check`` attribute, called by the runner for every row answered from the store, see
:mod:`mgc.studies.checks`): the record's own consistency (the status rules, the derived
``gap``), the objective recomputed from the assignment with :func:`mgc.evaluate`, the bound
re-derived from the certificate with :func:`mgc.dual_bound` when there is one, and then the
claims of a row that is not authentic (edited, or written by someone else's mgc) proven by
the proof :func:`mgc.verify.verify` constructs -- the certificate's B(w), greedy recomputed,
enumeration of at most :data:`CHECK_ENUMERATE_LIMIT` assignments (no LP re-solve and no exact
re-solve: a check must cost far less than the job). A claim those cannot prove (an ``ilp``
optimum closed by branch and bound, a bound at a time limit) stands only in an authentic row
(written by this user's mgc, unedited), as it stands in a fresh solve: an ``ilp`` row edited
to greedy's answer, with status ``optimal``, the bound lowered to match and the certificate
removed, is recomputed, not shown. A row that fails is reported and computed again.
"""

from __future__ import annotations

import importlib
from typing import Any

import mgc
from mgc import tolerances
from mgc.errors import SolverError
from mgc.solvers import method_info

__all__ = ["solve", "check_solve", "instance_facts", "MAX_STAT_LIST", "CHECK_RTOL",
           "CHECK_ENUMERATE_LIMIT"]

#: Stats lists longer than this are left out of stored records (they can be recomputed).
MAX_STAT_LIST = 64

#: Relative slack (of the instance's total weight W) of the stored-record checks.
CHECK_RTOL = tolerances.STORED_RECORD

#: Largest number of assignments a stored-record check enumerates to prove a claim (about
#: 10 ms of work; verify's own default is 100,000).
CHECK_ENUMERATE_LIMIT = 10_000


def instance_facts(instance: Any) -> dict[str, Any]:
    return {"content_hash": instance.content_hash, "name": instance.name,
            "robots": instance.n_robots, "candidates": instance.n_candidates,
            "targets": instance.n_targets, "nnz": instance.nnz}


def solve(instance: Any, *, method: str, time_limit: float | None = None,
          **options: Any) -> dict[str, Any]:
    """Solve ``instance`` with ``method``; the ``mgc-result`` dict plus instance facts."""

    try:
        result = mgc.solve(instance, method=method, time_limit=time_limit, **options)
    except SolverError as exc:
        result = mgc.Result(method=method, status=mgc.Status.ERROR, objective=None,
                            assignment=None, bound=None, message=f"SolverError: {exc}")
    record = result.to_dict(certificate=True)
    stats = record.get("stats") or {}
    dropped = [k for k, v in stats.items() if isinstance(v, list) and len(v) > MAX_STAT_LIST]
    for k in dropped:
        del stats[k]
    if dropped:
        stats["dropped_from_store"] = dropped
    record["instance"] = instance_facts(instance)
    return record


def _method_modules(options: dict[str, Any]) -> list[str]:

    module = getattr(method_info(options["method"]).function, "__module__", None)
    return [module] if module else []


solve.code_modules = _method_modules  # type: ignore[attr-defined]


def check_solve(instance: Any, record: dict[str, Any], certificate: Any = None, *,
                authentic: bool = False) -> str | None:
    """Why a stored solve ``record`` does not hold for ``instance`` (None: it holds): see
    :func:`mgc.studies.solve_check.check_solve`.

    That module is imported by name when a row is checked: the proof code (:mod:`mgc.verify`
    and the solvers it re-runs) checks a job's record but does not compute it, so it is not
    part of the solve job's code fingerprint (:mod:`mgc.studies.fingerprint` follows import
    statements) and a change to another solver does not recompute every stored row.
    """
    implementation = importlib.import_module("mgc.studies.solve_check").check_solve
    return implementation(instance, record, certificate, authentic=authentic)


solve.check = check_solve  # type: ignore[attr-defined]
