"""The report: ``mgc reproduce`` runs the studies and writes ``report.md`` and
``report.html`` with every figure and table as files beside them.

Every section is one :class:`Study` (:mod:`~mgc.report.study`: key, title, presets, figures,
tables, plan, analyse, claims, write), registered like a method: mgc's own
(:mod:`~mgc.report.optimum` greedy against the optimum, :mod:`~mgc.report.adversarial` the
tight families and the worst counterexamples, :mod:`~mgc.report.theory` Theorem 1,
:mod:`~mgc.report.sensing` Fig. 1(c) and Section VII-A, :mod:`~mgc.report.simulation`
Section VI, :mod:`~mgc.report.communication` planning under a radio range), then entry points of the group ``mgc.studies``, then :func:`register_study`.
:mod:`~mgc.report.document` is the report as data (Markdown, HTML, the output folder),
:mod:`~mgc.report.tasks` the warmed-up solve task, :mod:`~mgc.report.reproduce` the run, and
:mod:`~mgc.report.sensing_checks` the sensing model's measurements behind its docstrings.
The report imports the studies' computations (:mod:`mgc.theory.study`,
:mod:`mgc.sensing.validation`, :mod:`mgc.sim.study`); nothing imports the report.
"""

from __future__ import annotations

from mgc._lazy import lazy_exports

#: mgc's own studies, in the report's order (modules of this package, each with a ``STUDY``).
#: Here rather than in :mod:`~mgc.report.study` so that ``mgc reproduce --help`` reads it
#: without importing anything (every CLI command builds that parser).
BUILTIN = ("optimum", "adversarial", "theory", "sensing", "simulation", "communication",
           "trial")

_EXPORTS = {
    "reproduce": "mgc.report.reproduce",
    "PRESETS": "mgc.report.reproduce",
    "Report": "mgc.report.document",
    "Section": "mgc.report.document",
    "Claim": "mgc.report.document",
    "Output": "mgc.report.document",
    "Study": "mgc.report.study",
    "StudyPlan": "mgc.report.study",
    "studies": "mgc.report.study",
    "study_info": "mgc.report.study",
    "register_study": "mgc.report.study",
    "unregister_study": "mgc.report.study",
}

__all__ = ["BUILTIN", *_EXPORTS]

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals())
