"""The shared body of the ``analysis/`` study scripts: each runs one section of the report.

``python analysis/<study>.py [--quick] --out DIR [--workers N | --scheduler ADDRESS] [--dpi D]``
is ``mgc reproduce --sections <key> ...``: the study's code lives in the package (see each
script), so the report and the script run the same code.
"""

from __future__ import annotations

import sys
from collections.abc import Sequence


def main(section: str, argv: Sequence[str] | None = None) -> int:
    from mgc.cli import main as mgc_main

    args = list(sys.argv[1:] if argv is None else argv)
    return mgc_main(["reproduce", "--sections", section, *args])


def run(section: str, out, **kwargs):
    """The section's report in ``out`` (:func:`mgc.report.reproduce.reproduce` keywords)."""
    from mgc.report.reproduce import reproduce

    return reproduce(out, sections=(section,), **kwargs)
