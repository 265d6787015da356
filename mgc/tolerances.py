"""Every tolerance mgc uses, named once (imports nothing from mgc).

Each is *relative*: to the objective and bound, to the instance's total weight W, or to the
value compared (STYLE 15: a result must not change when the units of the qualities do). A
module that needs a tolerance imports it from here rather than writing the literal, so that
one concept has one value.

>>> from mgc import tolerances
>>> tolerances.OPTIMALITY, tolerances.GUARANTEE_CHECK
(1e-09, 1e-06)
"""

from __future__ import annotations

__all__ = ["OPTIMALITY", "VERIFY", "STORED_RECORD", "VALUE_EQUAL", "GUARANTEE_CHECK",
           "LP_SOLVER", "IMPROVEMENT", "HIGHS_MIP_GAP", "HIGHS_TIGHT_FEASIBILITY", "SECONDS",
           "INTEGER_ROUNDING"]

#: A result is proven optimal when ``(bound - objective) / max(|objective|, |bound|)`` is at
#: most this (:func:`mgc.result.relative_gap`).
OPTIMALITY = 1e-9

#: Slack of each comparison ``mgc verify`` makes: ``a <= b + VERIFY * max(|a|, |b|, W)``.
VERIFY = 1e-9

#: Slack, relative to W, of the checks a stored study record must pass before it is used.
STORED_RECORD = 1e-9

#: Two values (ratios, objectives) within this, relative, are the same value.
VALUE_EQUAL = 1e-9

#: Slack, relative, of checking an observed ratio against a method's proven ratio: the
#: guarantees hold up to the local searches' improvement threshold and the LP solver's
#: tolerance (:data:`LP_SOLVER`), so a ratio within 1e-6 below its guarantee is not a
#: violation.
GUARANTEE_CHECK = 1e-6

#: HiGHS's primal and dual feasibility tolerance on normalised costs: an LP value is exact to
#: about this, relative.
LP_SOLVER = 1e-7

#: The smallest improvement (relative to W) a local-search swap must bring.
IMPROVEMENT = 1e-10

#: HiGHS's ``mip_rel_gap`` for exact solves: 10x below :data:`OPTIMALITY`, so HiGHS's own
#: gap keeps a bound within mgc's optimality tolerance.
HIGHS_MIP_GAP = 1e-10

#: Seconds two clock readings may differ by and still count as the same time.
SECONDS = 1e-9

#: HiGHS's feasibility tolerances (MIP, primal, dual) in the second, tighter MIP solve that
#: :mod:`mgc.solvers.ilp` runs when a first solve's dual bound contradicts a feasible
#: assignment (HiGHS's defaults are 1e-6 and 1e-7).
HIGHS_TIGHT_FEASIBILITY = 1e-9

#: A quotient within this below an integer counts as that integer when it is rounded up
#: (``ceil(x - INTEGER_ROUNDING)``: 2.1 / 0.3 is 7.000000000000001 in floats, and a grid
#: of 8 cells for a 2.1 m world of 0.3 m cells would be one cell too many).
INTEGER_ROUNDING = 1e-9
