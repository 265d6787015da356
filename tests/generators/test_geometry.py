"""mgc.generators.geometry: scene geometry, coverage against a naive oracle, options, errors."""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest

import mgc
from mgc.errors import InvalidArgumentError
from mgc.generators import geometric
from mgc.generators.geometry import cover, motion_primitives, scene


def naive_qualities(sc, *, radius=None, fov=None, quality="inverse-min-distance", c=0.0):
    """Loop over candidates, samples and targets: the definition, written plainly."""
    n_cand, T = sc.poses.shape[:2]
    out = {}
    for x in range(n_cand):
        for i in range(sc.n_targets):
            best = None
            for t in range(T):
                px, py, pz = sc.poses[x, t, :3]
                tx, ty = sc.targets[t, i]
                h = math.hypot(px - tx, py - ty)
                r = radius if fov is None else pz * math.tan(math.radians(fov) / 2)
                if h > r:
                    continue
                if quality == "inverse-min-distance":
                    q = 1.0 / (math.sqrt(h * h + pz * pz) + c)
                elif quality == "binary":
                    q = 1.0
                else:
                    q = 1.0 - h / r if r > 0 else 1.0
                best = q if best is None else max(best, q)
            if best is not None:
                out[(x, i)] = best
    return out


def as_dict(inst):
    out = {}
    for x in range(inst.n_candidates):
        lo, hi = inst.indptr[x], inst.indptr[x + 1]
        for i, q in zip(inst.indices[lo:hi], inst.data[lo:hi]):
            out[(x, int(i))] = float(q)
    return out


@pytest.mark.parametrize("options", [
    dict(),
    dict(quality="binary", samples=1),
    dict(quality="linear", radius=2.5),
    dict(fov=70.0, altitudes=[2.0, 3.5, 5.0], m=9),
    dict(target_speed=1.5, c=0.5),
    dict(motion="grid4", m=5, targets="clustered", clusters=2),
    dict(motion="offsets", m=9, targets="near-robots", robots="grid"),
    dict(motion="graph", horizon=2, obstacles=0.2, altitude=0.0, c=1.0),
])
def test_coverage_matches_the_naive_definition(options):
    options = dict(options)
    m = options.pop("m", 9)
    cov = {key: options.pop(key) for key in ("radius", "fov", "quality", "c") if key in options}
    sc, _, _ = scene(4, m, 30, side=8.0, rng=5, **options)
    inst = cover(sc, **cov)
    want = naive_qualities(sc, radius=cov.get("radius", 2.0) if "fov" not in cov else None,
                           fov=cov.get("fov"), quality=cov.get("quality", "inverse-min-distance"),
                           c=cov.get("c", 0.0))
    got = as_dict(inst)
    assert got.keys() == want.keys()
    assert want, "the scene should cover something"
    for key in want:
        assert got[key] == pytest.approx(want[key], rel=1e-12)


def test_paper_size_shape_and_names():
    inst = geometric(8, 9, 50, rng=1)
    assert (inst.n_robots, inst.n_candidates, inst.n_targets) == (8, 72, 50)
    assert inst.trajectory_names[:9] == ("stay", "E", "NE", "N", "NW", "W", "SW", "S", "SE")
    params = inst.meta["parameters"]
    assert params["side"] == 20.0 and params["radius"] == 2.0
    assert inst.meta["generator"] == "geometric" and inst.meta["seed"] == 1
    # Quality 1/d with d >= the altitude 3.5 m and d <= sqrt(2^2 + 3.5^2).
    assert inst.nnz > 0
    assert inst.data.max() <= 1 / 3.5 + 1e-12
    assert inst.data.min() >= 1 / math.hypot(2.0, 3.5) - 1e-12


@pytest.mark.parametrize("k, m, n", [(10, 9, 100), (100, 9, 1000), (200, 25, 5000),
                                     (8, 9, 50), (20, 9, 200), (50, 9, 500)])
def test_benchmark_shapes(k, m, n):
    inst = geometric(k, m, n, c=1.0, rng=0)
    assert (inst.n_robots, inst.n_candidates, inst.n_targets) == (k, k * m, n)
    assert np.all(inst.trajectory_counts == m)


def test_area_scaling_keeps_overlap_similar():
    small = geometric(8, 9, 50, rng=2).meta["parameters"]["side"]
    large = geometric(800, 9, 5000, rng=2).meta["parameters"]["side"]
    assert small == pytest.approx(20.0) and large == pytest.approx(200.0)


def test_same_seed_same_bytes(tmp_path):
    options = dict(targets="clustered", motion="graph", obstacles=0.1, altitudes=[3.0, 4.0],
                   m=6, target_speed=0.5)
    a = geometric(6, n=40, rng=21, **options)
    b = geometric(6, n=40, rng=21, **options)
    mgc.save(a, tmp_path / "a.json")
    mgc.save(b, tmp_path / "b.json")
    assert (tmp_path / "a.json").read_bytes() == (tmp_path / "b.json").read_bytes()
    assert geometric(6, n=40, rng=22, **options).content_hash != a.content_hash


def test_radial_primitives_have_the_step_length():
    disp, names = motion_primitives("radial", 9, 1.0)
    assert names == ("stay", "E", "NE", "N", "NW", "W", "SW", "S", "SE")
    assert np.allclose(np.linalg.norm(disp[1:], axis=1), 1.0) and np.all(disp[0] == 0)
    disp, names = motion_primitives("radial", 4, 2.0)
    assert names == ("stay", "h0", "h120", "h240")
    assert motion_primitives("radial", 1, 1.0)[1] == ("stay",)


def test_offsets_lattice():
    disp, names = motion_primitives("offsets", 25, 0.5)
    assert disp.shape == (25, 2) and "stay" in names
    assert set(np.round(disp[:, 0], 9)) == {-1.0, -0.5, 0.0, 0.5, 1.0}


def test_graph_paths_follow_grid_edges():
    sc, _, _ = scene(5, 7, 10, motion="graph", horizon=3, step=1.0, samples=3, side=10.0, rng=3)
    inst = cover(sc)
    assert np.all(inst.trajectory_counts <= 7) and np.all(inst.trajectory_counts >= 1)
    for j in range(5):
        lo = int(sc.offsets[j])
        assert inst.trajectory_names[lo] == "stay"
        for x in range(lo + 1, int(sc.offsets[j + 1])):
            moves = inst.trajectory_names[x].split("-")
            assert len(moves) == 3 and set(moves) <= {"E", "W", "N", "S"}
            end = sc.poses[x, -1, :2]
            start = sc.robots[j, :2]
            steps = {"E": (1, 0), "W": (-1, 0), "N": (0, 1), "S": (0, -1)}
            assert np.allclose(start + np.sum([steps[s] for s in moves], axis=0), end)


def test_altitude_levels_and_fov_footprints():
    sc, params, _ = scene(2, 6, 0, altitudes=[2.0, 5.0], altitude=3.0, rng=0)
    assert sc.poses.shape == (12, 5, 6)
    assert params["altitudes"] == [2.0, 5.0]
    ends = sc.poses[:, -1, 2]
    assert sorted(set(ends.tolist())) == [2.0, 5.0]
    assert np.allclose(sc.poses[:, 0, 2][ends == 5.0], 3.0 + 2.0 / 5)
    names = geometric(2, 6, 0, altitudes=[2.0, 5.0], rng=0).trajectory_names
    assert names[:4] == ("stay@2", "h0@2", "h180@2", "stay@5")
    # With a field of view the higher footprint is larger: it covers at least as many targets.
    inst = geometric(1, 2, 200, side=10.0, motion="radial", altitudes=[2.0, 6.0], samples=1,
                     fov=60.0, quality="binary", rng=4)
    low, high = inst.trajectory(0, 0)[0], inst.trajectory(0, 1)[0]
    assert set(low.tolist()) <= set(high.tolist()) and len(high) > len(low)


def test_target_layouts_stay_in_the_square():
    for layout in ("uniform", "clustered", "near-robots"):
        sc, _, _ = scene(5, 1, 300, targets=layout, side=10.0, spread=5.0, rng=1)
        assert sc.targets.min() >= 0 and sc.targets.max() <= 10.0


def test_stay_is_not_dominated():
    """Samples start after the round begins, so a move does not see everything stay sees."""
    inst = geometric(8, 9, 200, quality="binary", rng=3)
    dominated = 0
    for j in range(inst.n_robots):
        stay = set(inst.trajectory(j, 0)[0].tolist())
        if stay and all(stay <= set(inst.trajectory(j, x)[0].tolist()) for x in range(1, 9)):
            dominated += 1
    assert dominated < inst.n_robots


def test_sensing_quality_plugs_in():
    ours = as_dict(geometric(6, 9, 60, radius=3.0, rng=8))
    theirs = as_dict(geometric(6, 9, 60, radius=3.0, rng=8, quality="sensing:inverse-min-distance"))
    assert theirs and set(theirs) <= set(ours)
    for key, q in theirs.items():
        assert q == pytest.approx(ours[key], rel=1e-9)


def test_the_former_quality_name_is_an_alias_and_meta_records_the_new_one():
    new = geometric(4, 9, 30, rng=2)
    old = geometric(4, 9, 30, rng=2, quality="inverse-distance")
    assert np.array_equal(old.data, new.data) and old.meta == new.meta
    assert new.meta["parameters"]["quality"] == "inverse-min-distance"
    # an old file's meta (which says "inverse-distance") still regenerates its qualities
    params = {**new.meta["parameters"], "quality": "inverse-distance"}
    again = mgc.generators.generate("geometric", seed=2, **params)
    assert np.array_equal(again.data, new.data)


def test_sensing_quality_is_called_with_poses_and_nearby_targets(monkeypatch):
    calls = []

    class Fake:
        @staticmethod
        def trajectory_qualities(kind, poses, targets):
            calls.append((kind, poses.shape, np.shape(targets)))
            return np.full((poses.shape[0], np.shape(targets)[-2]), 0.25)

    monkeypatch.setitem(sys.modules, "mgc.sensing.quality", Fake)
    inst = geometric(3, 9, 40, side=8.0, target_speed=1.0, quality="sensing:fake", rng=1)
    ref = geometric(3, 9, 40, side=8.0, target_speed=1.0, rng=1)
    assert calls and all(kind == "fake" and shape[1:] == (5, 6) for kind, shape, _ in calls)
    assert all(len(t) == 3 and t[0] == 5 for _, _, t in calls)  # (T, n_sub, 2): moving targets
    assert as_dict(inst).keys() == as_dict(ref).keys() and np.all(inst.data == 0.25)


@pytest.mark.parametrize("kwargs, field", [
    (dict(k=0, m=9, n=5), "k"),
    (dict(k=2, m=9, n=-5), "n"),
    (dict(k=2, m=0, n=5), "m"),
    (dict(k=2, m=9, n=5, radius=2.0, fov=60.0), "fov"),
    (dict(k=2, m=9, n=5, radius=-1.0), "radius"),
    (dict(k=2, m=9, n=5, fov=180.0), "fov"),
    (dict(k=2, m=9, n=5, altitude=0.0), "c"),
    (dict(k=2, m=9, n=5, quality="sonar"), "quality"),
    (dict(k=2, m=9, n=5, quality="sensing:"), "quality"),
    (dict(k=2, m=9, n=5, targets="gaussian"), "targets"),
    (dict(k=2, m=9, n=5, clusters=3), "clusters"),
    (dict(k=2, m=9, n=5, targets="clustered", clusters=0), "clusters"),
    (dict(k=2, m=9, n=5, motion="teleport"), "motion"),
    (dict(k=2, m=9, n=5, motion="grid4"), "m"),
    (dict(k=2, m=8, n=5, motion="offsets"), "m"),
    (dict(k=2, m=9, n=5, obstacles=0.1), "obstacles"),
    (dict(k=2, m=9, n=5, motion="graph", obstacles=1.0), "obstacles"),
    (dict(k=2, m=9, n=5, altitudes=[3.0, 4.0]), "m"),
    (dict(k=2, m=8, n=5, altitudes=[3.0, 3.0]), "altitudes"),
    (dict(k=2, m=8, n=5, altitudes=[]), "altitudes"),
    (dict(k=2, m=8, n=5, altitudes=[3.0, -1.0]), "altitudes[1]"),
    (dict(k=2, m=9, n=5, side=0.0), "side"),
    (dict(k=2, m=9, n=5, samples=0), "samples"),
    (dict(k=2, m=9, n=5, target_speed=-1.0), "target_speed"),
    (dict(k=2, m=9, n=5, c=-0.5), "c"),
    (dict(k=2, m=9, n=5, decimals=99), "decimals"),
])
def test_bad_parameters(kwargs, field):
    with pytest.raises(InvalidArgumentError) as info:
        geometric(**kwargs, rng=0)
    assert info.value.field == field
