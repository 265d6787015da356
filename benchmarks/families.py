"""The exact-solver benchmark families: instances the ILP pipeline is *checked* on, not tuned on.

Seven families, each a list of ``(name, parameters, seed)``; :func:`build` makes an instance
from its entry deterministically (numpy ``default_rng(seed)``), and
``benchmarks/families/manifest.json`` records every entry with the instance's
:attr:`mgc.Instance.content_hash`, so a regenerated instance that differs (a numpy change,
an edited generator) is refused instead of silently measured (:func:`load_family`).
``python benchmarks/families.py`` (re)writes the manifest; ``--check`` only compares.

Families (sizes up to k = 100 robots, m = 9 candidates, n = 1000 targets, and the MCLP
family's 12 x 120 x 1500):

``library``
    The instance library's geometric files (``instances/geometric``) with at most 900
    candidates and 1000 targets (the library's own generator; paper density, dense, graph,
    grid4, offsets, clustered, altitudes).
``overlap``
    Constant density, heavy overlap, from a generator written here and *not* mgc.generators:
    robot centres and targets uniform in a square of 4 m^2 per robot (10 targets per
    robot), each robot's 9 candidates on a 3 x 3 grid of spacing 1 m around its centre,
    footprint radius 3 m (a footprint covers about 7 robots' areas), quality 1 / (1 + d) for
    the ground distance d <= 3.
``clustered``
    Targets in Gaussian clusters (sigma 1.5 m, 2 clusters per 5 robots), robots uniform at
    12 m^2 per robot, candidates 8 headings of 1.5 m plus stay, radius 2.5 m, quality
    1 - d / r (linear falloff).
``corridor``
    Robots in a line (one every 5 m along a 3 m wide corridor), candidates shifted -2..2 m
    along the corridor (5) and +-1 m along with +-0.75 m across it (4), targets uniform in the corridor, radius 2 m,
    quality 1 / (1 + d): little overlap, mostly between neighbours.
``sparse``
    Unstructured: each candidate covers 1 to 5 targets drawn uniformly, qualities uniform
    on (0, 1] rounded to 3 decimals (ties).
``mclp``
    The maximal covering location problem: p identical robots share one candidate set (the
    sites, uniform in the unit square), demand points uniform with integer weights 1..100,
    quality = the weight when the point is within the coverage radius of the site (binary
    weighted coverage); 1500 points, 120 sites, p = 12 at the largest.
``dense-paper``
    The library generator at its dense setting (``benchmarks/_common.core_instance(...,
    dense=True)``: 6 m^2 per robot, radius 3 m, quality 1 / (d + 1)).
"""

from __future__ import annotations

import json
import sys
from pathlib import Path
from typing import Any

import numpy as np
from scipy.spatial import cKDTree

ROOT = Path(__file__).resolve().parents[1]
HERE = Path(__file__).resolve().parent
MANIFEST = HERE / "families" / "manifest.json"

sys.path.insert(0, str(HERE))
sys.path.insert(0, str(ROOT))

import mgc  # noqa: E402

__all__ = ["FAMILIES", "build", "load_family", "entries"]

#: Entries per family: (parameters, seeds). Sizes chosen so that the plain HiGHS baseline
#: finishes within the benchmark's time limit on most instances.
FAMILIES: dict[str, list[tuple[dict[str, Any], list[int]]]] = {
    "library": [],  # filled from instances/geometric by entries()
    "overlap": [({"k": 20, "n": 200}, [0, 1]), ({"k": 50, "n": 500}, [0, 1, 2]),
                ({"k": 100, "n": 1000}, [0, 1])],
    "clustered": [({"k": 20, "n": 200}, [0, 1]), ({"k": 50, "n": 500}, [0, 1]),
                  ({"k": 100, "n": 1000}, [0])],
    "corridor": [({"k": 20, "n": 200}, [0, 1]), ({"k": 50, "n": 500}, [0]),
                 ({"k": 100, "n": 1000}, [0])],
    "sparse": [({"k": 20, "m": 9, "n": 200}, [0, 1]), ({"k": 50, "m": 9, "n": 500}, [0]),
               ({"k": 100, "m": 9, "n": 1000}, [0])],
    "mclp": [({"p": 6, "sites": 60, "points": 500, "radius": 0.15}, [0, 1]),
             ({"p": 10, "sites": 100, "points": 1000, "radius": 0.12}, [0]),
             ({"p": 12, "sites": 120, "points": 1500, "radius": 0.1}, [0])],
    "dense-paper": [({"k": 20, "n": 200}, [0, 1]), ({"k": 50, "n": 500}, [0]),
                    ({"k": 100, "n": 1000}, [0])],
}

LIBRARY_MAX_CANDIDATES = 900
LIBRARY_MAX_TARGETS = 1000


def _instance(name: str, robot_rows: list[list[tuple[np.ndarray, np.ndarray]]], n: int,
              meta: dict[str, Any]) -> mgc.Instance:
    """An instance from, per robot, per candidate, (targets, qualities) with positive quality."""
    indptr, indices, data, offsets = [0], [], [], [0]
    for rows in robot_rows:
        for t, q in rows:
            indices.append(np.asarray(t, dtype=np.int64))
            data.append(np.asarray(q, dtype=np.float64))
            indptr.append(indptr[-1] + len(t))
        offsets.append(offsets[-1] + len(rows))
    return mgc.Instance.from_csr(np.asarray(indptr), np.concatenate(indices),
                                 np.concatenate(data), np.asarray(offsets), n, name=name, meta=meta)


def _disc_rows(positions: np.ndarray, targets: np.ndarray, radius: float, quality) -> list:
    """Per candidate position: the targets within ``radius`` and their quality(d)."""
    tree = cKDTree(targets)
    rows = []
    for p, near in zip(positions, tree.query_ball_point(positions, radius)):
        near = np.asarray(sorted(near), dtype=np.int64)
        d = np.linalg.norm(targets[near] - p, axis=1) if near.size else np.zeros(0)
        q = quality(d)
        keep = q > 0
        rows.append((near[keep], q[keep]))
    return rows


def overlap(k: int, n: int, seed: int) -> mgc.Instance:
    rng = np.random.default_rng(seed)
    side = float(np.sqrt(4.0 * k))
    centres = rng.uniform(0, side, (k, 2))
    targets = rng.uniform(0, side, (n, 2))
    grid = np.array([(dx, dy) for dx in (-1.0, 0.0, 1.0) for dy in (-1.0, 0.0, 1.0)])
    robots = [_disc_rows(c + grid, targets, 3.0, lambda d: 1.0 / (1.0 + d)) for c in centres]
    return _instance(f"overlap-k{k}-n{n}-s{seed}", robots, n, {"family": "overlap", "seed": seed})


def clustered(k: int, n: int, seed: int) -> mgc.Instance:
    rng = np.random.default_rng(seed)
    side = float(np.sqrt(12.0 * k))
    n_clusters = max(1, (2 * k) // 5)
    centres = rng.uniform(0, side, (n_clusters, 2))
    targets = centres[rng.integers(0, n_clusters, n)] + rng.normal(0, 1.5, (n, 2))
    robots_xy = rng.uniform(0, side, (k, 2))
    angles = np.arange(8) * np.pi / 4
    moves = np.vstack([[0.0, 0.0], 1.5 * np.c_[np.cos(angles), np.sin(angles)]])
    r = 2.5
    robots = [_disc_rows(p + moves, targets, r, lambda d: np.round(1.0 - d / r, 6))
              for p in robots_xy]
    return _instance(f"clustered-k{k}-n{n}-s{seed}", robots, n, {"family": "clustered", "seed": seed})


def corridor(k: int, n: int, seed: int) -> mgc.Instance:
    rng = np.random.default_rng(seed)
    length, width = 5.0 * k, 3.0
    xs = 5.0 * np.arange(k) + 2.5 + rng.uniform(-1.0, 1.0, k)
    ys = rng.uniform(0.5, 2.5, k)
    targets = np.c_[rng.uniform(0, length, n), rng.uniform(0, width, n)]
    moves = np.array([(-2.0, 0.0), (-1.0, 0.0), (0.0, 0.0), (1.0, 0.0), (2.0, 0.0),
                      (-1.0, -0.75), (-1.0, 0.75), (1.0, -0.75), (1.0, 0.75)])
    robots = [_disc_rows(np.c_[x, y] + moves, targets, 2.0, lambda d: 1.0 / (1.0 + d))
              for x, y in zip(xs, ys)]
    return _instance(f"corridor-k{k}-n{n}-s{seed}", robots, n, {"family": "corridor", "seed": seed})


def sparse(k: int, m: int, n: int, seed: int) -> mgc.Instance:
    rng = np.random.default_rng(seed)
    robots = []
    for _ in range(k):
        rows = []
        for _ in range(m):
            size = int(rng.integers(1, 6))
            t = np.sort(rng.choice(n, size, replace=False))
            q = np.round(rng.uniform(0.001, 1.0, size), 3)
            rows.append((t, q))
        robots.append(rows)
    return _instance(f"sparse-k{k}-m{m}-n{n}-s{seed}", robots, n, {"family": "sparse", "seed": seed})


def mclp(p: int, sites: int, points: int, radius: float, seed: int) -> mgc.Instance:
    rng = np.random.default_rng(seed)
    demand = rng.uniform(0, 1, (points, 2))
    weight = rng.integers(1, 101, points).astype(np.float64)
    where = rng.uniform(0, 1, (sites, 2))
    tree = cKDTree(demand)
    rows = []
    for near in tree.query_ball_point(where, radius):
        near = np.asarray(sorted(near), dtype=np.int64)
        rows.append((near, weight[near]))
    return _instance(f"mclp-p{p}-s{sites}-n{points}-s{seed}", [list(rows) for _ in range(p)],
                     points, {"family": "mclp", "seed": seed})


def dense_paper(k: int, n: int, seed: int) -> mgc.Instance:
    from _common import core_instance

    return core_instance(k, 9, n, seed, dense=True)


_BUILDERS = {"overlap": overlap, "clustered": clustered, "corridor": corridor,
             "sparse": sparse, "mclp": mclp, "dense-paper": dense_paper}


def _library_files() -> list[Path]:
    out = []
    for path in sorted((ROOT / "instances" / "geometric").glob("*.json*")):
        inst = mgc.load(path)
        if inst.n_candidates <= LIBRARY_MAX_CANDIDATES and inst.n_targets <= LIBRARY_MAX_TARGETS:
            out.append(path)
    return out


def entries() -> list[dict[str, Any]]:
    """Every benchmark entry: ``{"family", "params", "seed"}`` (library: ``{"file"}``)."""
    out = [{"family": "library", "params": {"file": str(p.relative_to(ROOT))}, "seed": None}
           for p in _library_files()]
    for family, plan in FAMILIES.items():
        for params, seeds in plan:
            out += [{"family": family, "params": params, "seed": s} for s in seeds]
    return out


def build(entry: dict[str, Any]) -> mgc.Instance:
    """The instance of one entry (deterministic)."""
    if entry["family"] == "library":
        return mgc.load(ROOT / entry["params"]["file"])
    return _BUILDERS[entry["family"]](**entry["params"], seed=entry["seed"])


def _key(entry: dict[str, Any]) -> str:
    return json.dumps({k: entry[k] for k in ("family", "params", "seed")}, sort_keys=True)


def load_family(families: list[str] | None = None) -> list[tuple[dict[str, Any], mgc.Instance]]:
    """``(entry, instance)`` for every entry of ``families`` (all by default), each checked
    against the content hash recorded in the manifest (ValueError when it differs)."""
    manifest = {_key(e): e for e in json.loads(MANIFEST.read_text())["entries"]}
    out = []
    for entry in entries():
        if families is not None and entry["family"] not in families:
            continue
        inst = build(entry)
        recorded = manifest.get(_key(entry))
        if recorded is None or recorded["content_hash"] != inst.content_hash:
            raise ValueError(f"benchmark instance {_key(entry)} differs from the manifest "
                             f"(regenerate it with python benchmarks/families.py)")
        out.append((recorded, inst))
    return out


def main(argv: list[str]) -> int:
    rows = []
    for entry in entries():
        inst = build(entry)
        rows.append({**entry, "name": inst.name or Path(entry["params"].get("file", "")).name,
                     "k": inst.n_robots, "candidates": inst.n_candidates,
                     "n": inst.n_targets, "nnz": inst.nnz, "content_hash": inst.content_hash})
        print(rows[-1]["family"], rows[-1]["name"], inst, flush=True)
    if "--check" in argv:
        recorded = json.loads(MANIFEST.read_text())["entries"]
        same = [r["content_hash"] for r in recorded] == [r["content_hash"] for r in rows]
        print("manifest matches" if same else "manifest DIFFERS")
        return 0 if same else 1
    MANIFEST.parent.mkdir(parents=True, exist_ok=True)
    MANIFEST.write_text(json.dumps({"numpy": np.__version__, "entries": rows}, indent=1) + "\n")
    print(f"wrote {MANIFEST.relative_to(ROOT)} ({len(rows)} instances)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
