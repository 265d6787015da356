"""The adversarial curves: greedy traps, the LP-gap family, the worst counterexamples (mgc.report.adversarial).

``python analysis/adversarial_study.py [--quick] --out DIR [--workers N | --scheduler ADDRESS] [--dpi D]``
writes the report of this one study (``mgc reproduce --sections adversarial``); :func:`run` does it
from Python (the tests call it with tiny parameters).
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import _section  # noqa: E402

SECTION = "adversarial"


def run(out, **kwargs):
    """:func:`mgc.report.reproduce.reproduce` of this section into ``out``."""
    return _section.run(SECTION, out, **kwargs)


if __name__ == "__main__":
    sys.exit(_section.main(SECTION))
