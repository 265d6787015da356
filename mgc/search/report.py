"""The outcome of a search: :class:`SearchReport`."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from mgc.instance import Instance
from mgc.io import to_document
from mgc.search.levels import instance_sizes

__all__ = ["SearchReport"]


@dataclass
class SearchReport:
    """The outcome of :func:`mgc.search.search` (every ratio in it verified by
    :func:`mgc.search.verify_ratio`).

    ``ratio`` is the verified ratio of the worst instance found and ``shrunk_ratio`` that of
    its shrunk form (<= ratio). ``violation`` is set when a ratio is below the proven
    guarantee (a solver bug). ``exact`` (exact searches only) says what is proven: the
    infimum over the instances of the size, whether an instance attains it, and whether the
    search was exhaustive (:class:`mgc.search.exact.ExactOutcome`).
    """

    sizes: tuple[int, int, int]
    objective: str
    quality: str
    levels: int | None
    strategy: str
    seed: int
    ratio: float | None
    instance: Instance | None
    shrunk: Instance | None
    shrunk_ratio: float | None
    verified: dict[str, Any] | None
    solves: int
    evaluations: int
    seconds: float
    guarantee: float | None
    guarantee_source: str | None
    violation: str | None
    by_strategy: dict[str, dict[str, Any]] = field(default_factory=dict)
    exact: dict[str, Any] | None = None

    def to_dict(self) -> dict[str, Any]:

        return {
            "sizes": list(self.sizes), "objective": self.objective, "quality": self.quality,
            "levels": self.levels, "strategy": self.strategy, "seed": self.seed,
            "ratio": self.ratio, "shrunk_ratio": self.shrunk_ratio,
            "shrunk_sizes": instance_sizes(self.shrunk), "verified": self.verified,
            "solves": self.solves, "evaluations": self.evaluations, "seconds": self.seconds,
            "guarantee": self.guarantee, "guarantee_source": self.guarantee_source,
            "violation": self.violation, "by_strategy": self.by_strategy, "exact": self.exact,
            "instance": to_document(self.instance) if self.instance is not None else None,
            "shrunk": to_document(self.shrunk) if self.shrunk is not None else None,
        }
