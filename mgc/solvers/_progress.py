"""Progress of long solves on a terminal: a tqdm bar on standard error, only when it is a TTY.

Nothing is imported or drawn otherwise (pipes, files, tests), so output that is parsed
(``mgc solve --json``) never carries it, and a non-interactive run pays nothing for it.
"""

from __future__ import annotations

import sys
from typing import Any

__all__ = ["Progress"]


class Progress:
    """A step counter shown as a tqdm bar: ``with Progress(5, "best") as p: p.step("lp")``."""

    def __init__(self, total: int | None, desc: str, *, unit: str = "step") -> None:
        self.bar: Any = None
        stream = sys.stderr
        if getattr(stream, "isatty", lambda: False)():
            from tqdm import tqdm

            self.bar = tqdm(total=total, desc=desc, unit=unit, file=stream, leave=False,
                            dynamic_ncols=True)

    def start(self, label: str) -> None:
        """Say what runs now (before it runs)."""
        if self.bar is not None:
            self.bar.set_postfix_str(label, refresh=True)

    def step(self, label: str | None = None, n: int = 1) -> None:
        """Count ``n`` steps done (and say what runs next)."""
        if self.bar is not None:
            if label is not None:
                self.bar.set_postfix_str(label, refresh=False)
            self.bar.update(n)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()
            self.bar = None

    def __enter__(self) -> "Progress":
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()
