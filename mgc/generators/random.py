"""Random (unstructured) weighted MGC instances.

Each of the k robots has m candidate trajectories (or a random number in 1..m); each
(trajectory, target) pair is covered independently with probability ``density``; a covered
pair gets a quality drawn from the chosen distribution (or 1 when unweighted).

>>> from mgc.generators import random_instance
>>> inst = random_instance(3, 2, 10, density=0.5, rng=7)
>>> inst.n_robots, inst.n_candidates, inst.n_targets
(3, 6, 10)
>>> inst.meta["generator"], inst.meta["seed"]
('random', 7)
"""

from __future__ import annotations

from typing import Any

import numpy as np

from mgc.errors import InvalidArgumentError
from mgc.generators._common import csr_from_rows, generator_meta, resolve_rng, round_qualities
from mgc.instance import Instance, check_fits, max_total_quality
from mgc.validation import check_bool, check_choice, check_float, check_int, check_probability

__all__ = ["random_instance", "QUALITY_DISTRIBUTIONS"]

NAME = "random"
VERSION = 1

#: Quality distributions of :func:`random_instance` (``scale`` sets their size).
QUALITY_DISTRIBUTIONS = ("uniform", "integer", "exponential")


def random_instance(
    k: int,
    m: int,
    n: int,
    *,
    density: float = 0.3,
    weighted: bool = True,
    quality: str = "uniform",
    scale: float = 1.0,
    variable_m: bool = False,
    decimals: int | None = None,
    rng: Any = None,
    name: str | None = None,
) -> Instance:
    """A random instance with k robots, m trajectories each and n targets.

    Parameters
    ----------
    k, m, n : int
        Robots (>= 1), trajectories per robot (>= 1) and targets (>= 0).
    density : float in [0, 1]
        Probability that a trajectory covers a given target (independently); a trajectory
        covers Binomial(n, density) targets, chosen uniformly without replacement.
    weighted : bool
        False gives every covered target quality 1 (unweighted MGC: count the targets).
    quality : {"uniform", "integer", "exponential"}
        Distribution of a covered target's quality: uniform on (0, scale]; an integer
        uniform in 1..scale (many ties); exponential with mean ``scale``.
    scale : float > 0
        Size of the qualities (an integer >= 1 for ``"integer"``); ``k m n scale`` must be
        at most :data:`mgc.instance.MAX_TOTAL_QUALITY` (1e300), so that the qualities' sum
        is (see :func:`mgc.instance.max_total_quality`).
    variable_m : bool
        If true, robot j gets m_j uniform in 1..m trajectories instead of exactly m.
    decimals : int or None
        Round qualities to this many decimal places (smaller files, more ties).
    rng : int, numpy.random.Generator or None
        The seed (recorded in ``meta``) or generator.
    name : str or None
        Instance name (default ``random-k{k}-m{m}-n{n}-s{seed}``).

    Time and memory are O(k m (1 + density n)).
    """
    k = check_int("k", k, minimum=1)
    m = check_int("m", m, minimum=1)
    n = check_int("n", n, minimum=0)
    density = check_probability("density", density)
    weighted = check_bool("weighted", weighted)
    variable_m = check_bool("variable_m", variable_m)
    quality = check_choice("quality", quality, QUALITY_DISTRIBUTIONS)
    scale = check_float("scale", scale, minimum=0.0, strict_minimum=True)
    if quality == "integer" and not scale.is_integer():
        raise InvalidArgumentError("scale", scale, "must be an integer >= 1 for quality 'integer'")
    if quality == "integer" and scale < 1:
        raise InvalidArgumentError("scale", scale, "must be an integer >= 1 for quality 'integer'")
    if weighted and scale * k * m * max(n, 1) > max_total_quality(k):
        # the qualities' sum could pass the limit Instance enforces: refuse the parameter
        raise InvalidArgumentError(
            "scale", scale, f"with k m n = {k * m * max(n, 1)} qualities of up to this size their "
            f"sum could exceed {max_total_quality(k):g}, the largest mgc accepts")
    if decimals is not None:
        decimals = check_int("decimals", decimals, minimum=0, maximum=15)
    # Refuse sizes that cannot fit before allocating anything (expected qualities: k m n density).
    check_fits(n, k * m, int(k * m * n * density), extra_bytes=16 * int(k * m * n * density))
    gen, seed = resolve_rng(rng)

    counts = gen.integers(1, m + 1, size=k) if variable_m else np.full(k, m)
    offsets = np.zeros(k + 1, dtype=np.int64)
    np.cumsum(counts, out=offsets[1:])
    c = int(offsets[-1])
    per_row = gen.binomial(n, density, size=c) if n else np.zeros(c, dtype=np.int64)
    rows = np.repeat(np.arange(c, dtype=np.int64), per_row)
    cols = np.empty(int(per_row.sum()), dtype=np.int64)
    pos = 0
    for r in range(c):
        cnt = int(per_row[r])
        if cnt:
            cols[pos:pos + cnt] = gen.choice(n, size=cnt, replace=False)
            pos += cnt
    nnz = cols.size
    if not weighted:
        vals = np.ones(nnz)
    elif quality == "uniform":
        vals = scale * (1.0 - gen.random(nnz))
    elif quality == "integer":
        vals = gen.integers(1, int(scale) + 1, size=nnz).astype(np.float64)
    else:
        vals = gen.exponential(scale, size=nnz)
    vals = round_qualities(vals, decimals)
    indptr, indices, data = csr_from_rows(rows, cols, vals, c)
    params = {"k": k, "m": m, "n": n, "density": density, "weighted": weighted,
              "quality": quality, "scale": scale, "variable_m": variable_m,
              "decimals": decimals}
    if name is None:
        name = f"random-k{k}-m{m}-n{n}" + (f"-s{seed}" if seed is not None else "")
    return Instance.from_csr(indptr, indices, data, offsets, n, name=name,
                             meta=generator_meta(NAME, VERSION, params, seed))
