"""Studies: many (input x task x options) jobs, run concurrently, stored, tabulated.

* :class:`Job` (:mod:`mgc.studies.jobs`): a task name, an input (an instance or JSON
  parameters), options and a time limit; keyed by content, options and mgc version.
* :class:`Store` (:mod:`mgc.studies.store`): an SQLite file with one row per finished job,
  written as each job finishes, so runs resume and repeat runs are answered from disk.
* :func:`run_jobs` (:mod:`mgc.studies.runner`): runs jobs on local processes, in-process,
  or on a Dask cluster (:mod:`mgc.studies.executors`).
* :func:`compare` (:mod:`mgc.studies.comparison`): methods x instance files, ratios to the best
  known value; behind ``mgc compare``.
"""

from __future__ import annotations

from mgc._lazy import lazy_exports

_EXPORTS = {
    "Job": "mgc.studies.jobs",
    "execute": "mgc.studies.jobs",
    "Store": "mgc.studies.store",
    "write_table": "mgc.studies.store",
    "run_jobs": "mgc.studies.runner",
    "RunReport": "mgc.studies.runner",
    "JobOutcome": "mgc.studies.runner",
    "open_executor": "mgc.studies.executors",
    "compare": "mgc.studies.comparison",
}

__all__ = list(_EXPORTS)


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals())
