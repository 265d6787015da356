"""Tasks a study can run (see :mod:`mgc.studies.jobs`); a task returns a JSON dict.

``solve(instance, method=..., time_limit=..., **options)``
    :func:`mgc.solve`; the record is :meth:`mgc.Result.to_dict` without the certificate (and
    without stats lists longer than :data:`MAX_STAT_LIST`, such as the LP's fractional
    solution), plus ``instance`` facts (content hash, name, sizes). When the backend fails
    (:class:`mgc.errors.SolverError`) the record is a Result of status ``error`` whose
    ``message`` says how, so the study keeps the row (an error row, rerun by
    ``retry_errors``) and goes on; bad arguments still raise.
"""

from __future__ import annotations

from typing import Any

__all__ = ["solve", "instance_facts", "MAX_STAT_LIST"]

#: Stats lists longer than this are left out of stored records (they can be recomputed).
MAX_STAT_LIST = 64


def instance_facts(instance: Any) -> dict[str, Any]:
    return {"content_hash": instance.content_hash, "name": instance.name,
            "robots": instance.n_robots, "candidates": instance.n_candidates,
            "targets": instance.n_targets, "nnz": instance.nnz}


def solve(instance: Any, *, method: str, time_limit: float | None = None,
          **options: Any) -> dict[str, Any]:
    """Solve ``instance`` with ``method``; the ``mgc-result`` dict plus instance facts."""
    import mgc
    from mgc.errors import SolverError

    try:
        result = mgc.solve(instance, method=method, time_limit=time_limit, **options)
    except SolverError as exc:
        result = mgc.Result(method=method, status=mgc.Status.ERROR, objective=None,
                            assignment=None, bound=None, message=f"SolverError: {exc}")
    record = result.to_dict(certificate=False)
    stats = record.get("stats") or {}
    dropped = [k for k, v in stats.items() if isinstance(v, list) and len(v) > MAX_STAT_LIST]
    for k in dropped:
        del stats[k]
    if dropped:
        stats["dropped_from_store"] = dropped
    record["instance"] = instance_facts(instance)
    return record
