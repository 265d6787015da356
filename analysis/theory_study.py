"""Theorem 1: the construction for every k >= 3, the trackers against alpha and the control run (mgc.theory.study).

``python analysis/theory_study.py [--quick] --out DIR [--workers N | --scheduler ADDRESS] [--dpi D]``
writes the report of this one study (``mgc reproduce --sections theory``); :func:`run` does it
from Python (the tests call it with tiny parameters).
"""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

import _section  # noqa: E402

SECTION = "theory"


def run(out, **kwargs):
    """:func:`mgc.report.reproduce.reproduce` of this section into ``out``."""
    return _section.run(SECTION, out, **kwargs)


if __name__ == "__main__":
    sys.exit(_section.main(SECTION))
