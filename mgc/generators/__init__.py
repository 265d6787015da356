"""Instance generators: random, geometric (aerial robots over ground targets) and adversarial.

Every generator takes ``rng`` (an integer seed, a :class:`numpy.random.Generator` or None) and
records ``{"generator", "generator_version", "parameters", "seed"}`` in the instance's
``meta``; the same seed gives the same instance, byte for byte once saved.

=======================  =====================================================================
:func:`random_instance`  k robots, m trajectories, n targets, independent coverage
:func:`geometric`        the paper's setting: footprints, motion primitives, 1/(d + c) quality
:func:`weighted_trap`    greedy (1 + eps) vs optimum 2 per gadget
:func:`unweighted_trap`  greedy n + 1 vs optimum 2n per gadget
:func:`lp_gap`           LP k^k vs optimum k^k - (k - 1)^k
:func:`generate`         any registered kind by name (what ``mgc generate`` calls)
=======================  =====================================================================

Modules: :mod:`~mgc.generators.random`, :mod:`~mgc.generators.geometry` (the function
:func:`geometric` and its random layouts live there; the module is not named after it so that
importing the module never shadows the function; the scene, footprint and coverage model it
draws on is :mod:`mgc.scenes`, the candidate moves :mod:`mgc.motion`),
:mod:`~mgc.generators.adversarial`, :mod:`~mgc.generators.registry`. Names are imported
lazily, so importing :mod:`mgc.generators.registry` (the CLI does) does not load numpy.
"""

from __future__ import annotations

from mgc._lazy import lazy_exports
from typing import TYPE_CHECKING

_EXPORTS = {
    "random_instance": "mgc.generators.random",
    "geometric": "mgc.generators.geometry",
    "scene": "mgc.generators.geometry",
    "cover": "mgc.scenes.coverage",
    "Scene": "mgc.scenes.scene",
    "weighted_trap": "mgc.generators.adversarial",
    "unweighted_trap": "mgc.generators.adversarial",
    "lp_gap": "mgc.generators.adversarial",
    "disjoint_copies": "mgc.generators.adversarial",
    "shuffled": "mgc.generators.adversarial",
    "generate": "mgc.generators.registry",
    "kinds": "mgc.generators.registry",
    "get_kind": "mgc.generators.registry",
    "KINDS": "mgc.generators.registry",
}

__all__ = list(_EXPORTS)


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals())


if TYPE_CHECKING:  # pragma: no cover - for type checkers: names re-exported lazily
    from mgc.generators.adversarial import (disjoint_copies, lp_gap, shuffled, unweighted_trap,  # noqa: F401
                                            weighted_trap)  # noqa: F401
    from mgc.generators.geometry import geometric, scene  # noqa: F401
    from mgc.scenes import Scene, cover  # noqa: F401
    from mgc.generators.random import random_instance  # noqa: F401
    from mgc.generators.registry import KINDS, generate, get_kind, kinds  # noqa: F401
