"""A randomised sample of MGC instances that no solver choice was tuned on (issue 21).

Parameters are drawn from wide ranges with fixed seeds; the instances are built by a
generator written here, independently of :mod:`mgc.generators`, the way an outside user
would write one: drone footprints over uniform targets. ``benchmarks/sampler/manifest.json``
records every drawn entry (its parameters and the instance's
:attr:`mgc.Instance.content_hash`), so a regenerated instance that differs (a numpy change,
an edited generator) is refused rather than silently measured (:func:`load_sample`).
``python benchmarks/sampler.py`` (re)writes the manifest, ``--check`` only compares.

The sample (:data:`N_DRAWS` draws, entry i drawn from ``numpy.random.default_rng([SEED, i])``,
so an entry does not depend on the others):

``geometric`` (85% of the draws)
    k robots (log-uniform 10-200), each with m candidates (uniform 4-25) laid out around
    the robot's centre at unit spacing (a grid, rings of 8 headings, or uniform in a disc),
    a disc footprint of radius rho (log-uniform 0.3-3 candidate spacings), n = k x t targets
    (t log-uniform 2-50 per robot) uniform in a square whose side is chosen so that a target
    is within reach of ``overlap`` robots on average (log-uniform 1-20; the *measured*
    overlap of the instance is what the regions use); quality of a target at ground
    distance d <= rho from a candidate: ``inverse-distance`` 1 / (1 + d), ``linear``
    1 - d / rho, ``binary-weighted`` the target's integer weight (1-100), or
    ``random-ties`` one of 0.2, 0.4, ..., 1.0 drawn per (candidate, target).
``mclp`` (15%)
    maximal covering location: p identical robots (2-30) sharing one set of sites (20-200,
    uniform in the unit square), demand points (200-2000) uniform with integer weights
    1-100, quality = the weight within the coverage radius (chosen for an average of 1-20
    sites covering a point).

A draw whose instance has more than :data:`MAX_NNZ` stored qualities is drawn again from
the same generator (the next draw of its rng), so that a full benchmark run fits this
2-core machine; the manifest records how many redraws each entry took. The benchmark
families (``benchmarks/families.py``, their own manifest) join the sample as region
``families``.

A *training* draw (:func:`training`) comes from the same distribution with entries
``TRAIN_OFFSET + i`` (seeds the sample never uses); rules of the exact solver that are
derived from measurements (``benchmarks/derive_exact_rules.py``) are derived on it, never on
the sample, which stays the test set.

Regions: :func:`overlap_bucket` (the mean number of robots whose candidates reach a
target: low < 2, moderate 2-6, high > 6) x :func:`size_bucket` (binaries k x m: small
<= 300, medium <= 1500, large above).
"""

from __future__ import annotations

import json
import math
import sys
from pathlib import Path
from typing import Any

import numpy as np
from scipy.spatial import cKDTree

ROOT = Path(__file__).resolve().parents[1]
HERE = Path(__file__).resolve().parent
MANIFEST = HERE / "sampler" / "manifest.json"

sys.path.insert(0, str(HERE))
sys.path.insert(0, str(ROOT))

import mgc  # noqa: E402

__all__ = ["SEED", "N_DRAWS", "MAX_NNZ", "TRAIN_OFFSET", "draw", "entries", "load_sample",
           "training", "overlap_bucket", "size_bucket", "region"]

#: The sample's seed (entry i uses ``default_rng([SEED, i])``).
SEED = 21_2026
#: Drawn entries (the families are added to these).
N_DRAWS = 200
#: Entry index of the first training draw (:func:`training`): far from the sample's 0..199.
TRAIN_OFFSET = 100_000
#: Largest number of stored qualities a drawn instance may have (else it is drawn again).
MAX_NNZ = 60_000
#: Share of draws that are MCLP-like.
MCLP_SHARE = 0.15

QUALITIES = ("inverse-distance", "linear", "binary-weighted", "random-ties")
LAYOUTS = ("grid", "rings", "disc")


def _log_uniform(rng: np.random.Generator, lo: float, hi: float) -> float:
    return float(math.exp(rng.uniform(math.log(lo), math.log(hi))))


def _offsets(layout: str, m: int, rng: np.random.Generator) -> np.ndarray:
    """m candidate positions around a robot's centre, unit spacing."""
    if layout == "grid":
        side = math.ceil(math.sqrt(m))
        g = np.arange(side) - (side - 1) / 2.0
        pts = np.array([(x, y) for x in g for y in g])
        order = np.lexsort((np.arctan2(pts[:, 1], pts[:, 0]), np.hypot(pts[:, 0], pts[:, 1])))
        return pts[order[:m]]
    if layout == "rings":  # stay, then rings of 8 headings at radius 1, 2, ...
        pts = [(0.0, 0.0)]
        ring = 1
        while len(pts) < m:
            a = np.arange(8) * np.pi / 4 + (ring - 1) * np.pi / 8
            pts += [(ring * math.cos(t), ring * math.sin(t)) for t in a]
            ring += 1
        return np.array(pts[:m])
    radius = math.sqrt(m / math.pi)  # about one candidate per unit area
    r = radius * np.sqrt(rng.uniform(0, 1, m))
    t = rng.uniform(0, 2 * np.pi, m)
    return np.c_[r * np.cos(t), r * np.sin(t)]


def _csr(rows: list[tuple[np.ndarray, np.ndarray]], m_per_robot: list[int], n: int, name: str,
         meta: dict[str, Any]) -> mgc.Instance:
    indptr = np.r_[0, np.cumsum([len(t) for t, _ in rows])]
    indices = np.concatenate([t for t, _ in rows]) if rows else np.zeros(0, dtype=np.int64)
    data = np.concatenate([q for _, q in rows]) if rows else np.zeros(0)
    offsets = np.r_[0, np.cumsum(m_per_robot)]
    return mgc.Instance.from_csr(indptr, indices, data, offsets, n, name=name, meta=meta)


def _geometric(p: dict[str, Any], rng: np.random.Generator, name: str) -> mgc.Instance:
    k, m, n, rho = p["k"], p["m"], p["n"], p["rho"]
    offs = _offsets(p["layout"], m, rng)
    reach = rho + float(np.hypot(offs[:, 0], offs[:, 1]).max())
    side = math.sqrt(k * math.pi * reach ** 2 / p["overlap"])
    centres = rng.uniform(0, side, (k, 2))
    targets = rng.uniform(0, side, (n, 2))
    weight = rng.integers(1, 101, n).astype(np.float64)
    tree = cKDTree(targets)
    positions = (centres[:, None, :] + offs[None, :, :]).reshape(-1, 2)
    rows = []
    for pos, near in zip(positions, tree.query_ball_point(positions, rho)):
        t = np.asarray(sorted(near), dtype=np.int64)
        d = np.hypot(*(targets[t] - pos).T) if t.size else np.zeros(0)
        q = {"inverse-distance": lambda: 1.0 / (1.0 + d),
             "linear": lambda: 1.0 - d / rho,
             "binary-weighted": lambda: weight[t],
             "random-ties": lambda: rng.integers(1, 6, t.size) / 5.0}[p["quality"]]()
        keep = q > 0
        rows.append((t[keep], np.asarray(q, dtype=np.float64)[keep]))
    return _csr(rows, [m] * k, n, name, {"sampler": "geometric", **p})


def _mclp(p: dict[str, Any], rng: np.random.Generator, name: str) -> mgc.Instance:
    sites, points = p["sites"], p["points"]
    # radius for `overlap` sites covering a point on average: sites * pi r^2 = overlap
    radius = math.sqrt(p["overlap"] / (sites * math.pi))
    demand = rng.uniform(0, 1, (points, 2))
    weight = rng.integers(1, 101, points).astype(np.float64)
    where = rng.uniform(0, 1, (sites, 2))
    tree = cKDTree(demand)
    rows = []
    for near in tree.query_ball_point(where, radius):
        t = np.asarray(sorted(near), dtype=np.int64)
        rows.append((t, weight[t]))
    return _csr(rows * p["p"], [sites] * p["p"], points, name,
                {"sampler": "mclp", **p, "radius": radius})


def _parameters(rng: np.random.Generator) -> dict[str, Any]:
    if rng.uniform() < MCLP_SHARE:
        return {"kind": "mclp", "p": int(rng.integers(2, 31)),
                "sites": int(round(_log_uniform(rng, 20, 200))),
                "points": int(round(_log_uniform(rng, 200, 2000))),
                "overlap": round(_log_uniform(rng, 1, 20), 4)}
    k = int(round(_log_uniform(rng, 10, 200)))
    return {"kind": "geometric", "k": k, "m": int(rng.integers(4, 26)),
            "n": max(1, int(round(k * _log_uniform(rng, 2, 50)))),
            "rho": round(_log_uniform(rng, 0.3, 3.0), 4),
            "overlap": round(_log_uniform(rng, 1, 20), 4),
            "layout": str(rng.choice(LAYOUTS)), "quality": str(rng.choice(QUALITIES))}


def draw(index: int) -> tuple[dict[str, Any], mgc.Instance]:
    """Entry ``index``: its parameters (with ``redraws``) and its instance (deterministic)."""
    rng = np.random.default_rng([SEED, index])
    for redraws in range(1000):
        p = _parameters(rng)
        name = f"sample-{index:03d}"
        inst = (_mclp if p["kind"] == "mclp" else _geometric)(p, rng, name)
        if inst.nnz <= MAX_NNZ:
            return {**p, "redraws": redraws}, inst
    raise RuntimeError(f"entry {index}: no draw within {MAX_NNZ} stored qualities")


def measured_overlap(inst: mgc.Instance) -> float:
    """The mean, over targets some candidate reaches, of the number of robots reaching it."""
    targets, _, _ = inst.target_robot_pairs
    if targets.size == 0:
        return 0.0
    per = np.bincount(targets, minlength=inst.n_targets)
    return float(per[per > 0].mean())


def overlap_bucket(overlap: float) -> str:
    return "low" if overlap < 2 else "moderate" if overlap <= 6 else "high"


def size_bucket(inst: mgc.Instance) -> str:
    b = inst.n_candidates
    return "small" if b <= 300 else "medium" if b <= 1500 else "large"


def region(entry: dict[str, Any]) -> str:
    """``"<overlap bucket> x <size bucket>"``, or ``"mclp"`` / ``"families"``."""
    if entry["source"] == "families":
        return "families"
    if entry["params"]["kind"] == "mclp":
        return "mclp"
    return f"{entry['overlap_bucket']} x {entry['size_bucket']}"


def _describe(index: int, params: dict[str, Any], inst: mgc.Instance) -> dict[str, Any]:
    ov = measured_overlap(inst)
    return {"source": "sampler", "index": index, "name": inst.name, "params": params,
            "k": inst.n_robots, "candidates": inst.n_candidates, "n": inst.n_targets,
            "nnz": inst.nnz, "overlap": round(ov, 4), "overlap_bucket": overlap_bucket(ov),
            "size_bucket": size_bucket(inst), "content_hash": inst.content_hash}


def entries() -> list[tuple[dict[str, Any], mgc.Instance]]:
    """Every drawn entry with its instance, freshly built (no manifest check)."""
    out = []
    for i in range(N_DRAWS):
        params, inst = draw(i)
        out.append((_describe(i, params, inst), inst))
    return out


def training(n: int, start: int = 0) -> list[tuple[dict[str, Any], mgc.Instance]]:
    """``(entry, instance)`` of training draws ``start .. start + n - 1`` (entries
    ``TRAIN_OFFSET + i``: the sample's distribution, none of its instances; no manifest)."""
    out = []
    for i in range(start, start + n):
        params, inst = draw(TRAIN_OFFSET + i)
        entry = _describe(TRAIN_OFFSET + i, params, inst)
        entry["name"] = f"train-{i:03d}"
        out.append((entry, inst))
    return out


def load_sample(*, families: bool = True) -> list[tuple[dict[str, Any], mgc.Instance]]:
    """``(entry, instance)`` of the whole sample, each drawn instance checked against the
    manifest's content hash (ValueError when it differs), then the families' entries
    (checked against their own manifest by :func:`families.load_family`)."""
    recorded = json.loads(MANIFEST.read_text())["entries"]
    out = []
    for rec in recorded:
        params, inst = draw(rec["index"])
        if inst.content_hash != rec["content_hash"] or params != rec["params"]:
            raise ValueError(f"sample entry {rec['index']} differs from the manifest "
                             "(regenerate it with python benchmarks/sampler.py)")
        out.append((rec, inst))
    if families:
        from families import load_family

        for fam, inst in load_family():
            rec = {"source": "families", "name": f"{fam['family']}/{fam['name']}",
                   "params": {"kind": fam["family"]}, "k": inst.n_robots,
                   "candidates": inst.n_candidates, "n": inst.n_targets, "nnz": inst.nnz,
                   "overlap": round(measured_overlap(inst), 4),
                   "content_hash": inst.content_hash}
            rec["overlap_bucket"] = overlap_bucket(rec["overlap"])
            rec["size_bucket"] = size_bucket(inst)
            out.append((rec, inst))
    return out


def main(argv: list[str]) -> int:
    rows = [e for e, _ in entries()]
    if "--check" in argv:
        recorded = json.loads(MANIFEST.read_text())["entries"]
        same = [r["content_hash"] for r in recorded] == [r["content_hash"] for r in rows]
        print("manifest matches" if same else "manifest DIFFERS")
        return 0 if same else 1
    from collections import Counter

    MANIFEST.parent.mkdir(parents=True, exist_ok=True)
    MANIFEST.write_text(json.dumps({"seed": SEED, "numpy": np.__version__, "max_nnz": MAX_NNZ,
                                    "entries": rows}, indent=1) + "\n")
    print(f"wrote {MANIFEST.relative_to(ROOT)} ({len(rows)} instances)")
    for reg, count in sorted(Counter(region(r) for r in rows).items()):
        print(f"  {reg}: {count}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
