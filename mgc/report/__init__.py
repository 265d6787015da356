"""The report: ``mgc reproduce`` runs the studies and writes ``report.md`` and
``report.html`` with every figure and table as files beside them.

Modules: :mod:`~mgc.report.document` (the report as data, Markdown and HTML, the output
folder), :mod:`~mgc.report.tasks` (the warmed-up solve task), :mod:`~mgc.report.optimum`
(greedy against the optimum), :mod:`~mgc.report.adversarial` (the tight families, the LP gap,
the worst counterexamples), :mod:`~mgc.report.reproduce` (the sections, the presets, the run).
The report imports the studies (:mod:`mgc.theory.study`, :mod:`mgc.sensing.validation`,
:mod:`mgc.sim.study`); nothing imports the report.
"""

from __future__ import annotations

from mgc._lazy import lazy_exports

_EXPORTS = {
    "reproduce": "mgc.report.reproduce",
    "PRESETS": "mgc.report.reproduce",
    "Report": "mgc.report.document",
    "Section": "mgc.report.document",
    "Claim": "mgc.report.document",
    "Output": "mgc.report.document",
}

__all__ = list(_EXPORTS)

__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals())
