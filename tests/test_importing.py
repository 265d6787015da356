"""mgc.importing: positions and quality matrices in, good files and hostile ones."""

from __future__ import annotations

import gzip
import inspect
import io
import json
import os
import zipfile

import numpy as np
import pytest
import scipy.sparse as sp

import mgc
from mgc.errors import FormatError, InvalidArgumentError, MGCError
from mgc.generators import geometric
from mgc.generators.geometry import from_positions, scene, scene_from_positions
from mgc.generators.registry import POSITION_PARAMS, get_kind
from mgc.importing import positions_instance, read_matrix, read_positions


def _csv(path, header, rows):
    lines = ([",".join(header)] if header else []) + [",".join(repr(float(v)) if not isinstance(v, str)
                                                               else v for v in row) for row in rows]
    path.write_text("\n".join(lines) + "\n")
    return path


def _scene_files(tmp_path, sc, *, z=False):
    robots = _csv(tmp_path / "robots.csv", ["x", "y", "z"] if z else ["x", "y"],
                  sc.robots if z else sc.robots[:, :2])
    targets = _csv(tmp_path / "targets.csv", ["x", "y"], sc.targets[0])
    return robots, targets


# ---------------------------------------------------------------------- positions
@pytest.mark.parametrize("options", [
    dict(m=9),
    dict(m=5, motion="grid4", step=0.5, samples=1),
    dict(m=9, motion="offsets", quality="binary"),
    dict(m=6, altitudes=[2.5, 4.5], fov=60.0, quality="linear"),
    dict(m=9, c=1.0, decimals=3, radius=3.0),
])
def test_positions_of_a_generated_scene_give_the_generators_instance(tmp_path, options):
    """The same positions with the same options: the same qualities as `geometric` (the
    import reuses the generator's scene and coverage, not a copy)."""
    motion = {k: v for k, v in options.items() if k not in ("radius", "fov", "quality", "c", "decimals")}
    sc, _, _ = scene(6, n=40, rng=3, **motion)
    ref = geometric(6, n=40, rng=3, **options)
    robots, targets = _scene_files(tmp_path, sc)
    inst = positions_instance(robots, targets, **options)
    assert inst.content_hash == ref.content_hash
    assert inst.trajectory_names == ref.trajectory_names
    assert inst.meta["generator"] == "positions"
    assert inst.meta["sources"]["robots"]["file"] == "robots.csv"
    assert len(inst.meta["sources"]["targets"]["sha256"]) == 64


def test_positions_with_altitudes_names_and_velocities(tmp_path):
    robots = tmp_path / "r.csv"
    robots.write_text("name,x,y,z\nalpha,0,0,2\nbeta,10,0,5\n")
    targets = tmp_path / "t.csv"
    targets.write_text("# predicted positions\nx;y;vx;vy;name\n0.5;0;0;0;a\n9;1;1;0;b\n")
    inst = positions_instance(robots, targets, m=9)
    assert inst.robot_names == ("alpha", "beta") and inst.target_names == ("a", "b")
    pos = read_positions(robots)
    assert pos.z.tolist() == [2.0, 5.0] and pos.array.shape == (2, 3)
    # the per-robot altitude is used: at z = 2 over (0.5, 0) the best distance is sqrt(4.25)
    q = inst.qualities.toarray()
    assert q[0, 0] == pytest.approx(1 / np.sqrt(0.25 + 4.0))
    t = read_positions(targets, role="targets")
    assert t.velocities.tolist() == [[0.0, 0.0], [1.0, 0.0]]
    with pytest.raises(InvalidArgumentError, match="do not also give a target speed"):
        positions_instance(robots, targets, m=9, target_speed=1.0)


def test_positions_without_header_gzip_and_no_targets(tmp_path):
    robots = tmp_path / "r.csv.gz"
    robots.write_bytes(gzip.compress(b"1,1\n4,4,\n"[:-2] + b"\n"))
    targets = tmp_path / "t.csv"
    targets.write_text("x,y\n")
    inst = positions_instance(robots, targets, m=3, motion="radial")
    assert (inst.n_robots, inst.n_candidates, inst.n_targets) == (2, 6, 0)


def test_from_positions_defaults_are_the_generators():
    gen = inspect.signature(geometric).parameters
    own = inspect.signature(scene_from_positions).parameters
    for name in POSITION_PARAMS:
        if name in own:
            assert own[name].default == gen[name].default, name
    with pytest.raises(InvalidArgumentError, match="not an option of positions"):
        from_positions([[0, 0]], [[1, 1]], m=1, side=3)
    with pytest.raises(InvalidArgumentError, match="required"):
        from_positions([[0, 0]], [[1, 1]])
    assert get_kind("geometric").param("m").required


def test_graph_motion_on_positions_outside_the_unit_square(tmp_path):
    inst = from_positions([[-50.0, -50.0], [-45.0, -48.0]], [[-49.0, -50.0]], m=5,
                          motion="graph", horizon=2)
    assert inst.n_robots == 2 and inst.nnz >= 1
    names = inst.trajectory_names[:inst.n_trajectories(0)]
    assert names[0] == "stay" and all("-" in n for n in names[1:])


@pytest.mark.parametrize("role, text, where", [
    ("robots", "x,y\n1,abc\n", "line 2, column 'y' = 'abc': not a number"),
    ("robots", "x,y\n1,nan\n", "line 2, column 'y' = 'nan': not a finite number"),
    ("robots", "x,y\n1,2\n3\n", "line 3 = 1: fields, the header's 2"),
    ("robots", "x,y,w\n1,2,3\n", "not a column of a robots file"),
    ("robots", "x,X\n1,2\n", "the same column is named twice"),
    ("robots", "x,z\n1,2\n", "needs a column 'y'"),
    ("robots", "x,y,z\n1,2,-1\n", "an altitude must be >= 0"),
    ("robots", "x,y\n", "no robots"),
    ("robots", "", "the file is empty"),
    ("robots", "1,2,3,4,5\n", "fields without a header"),
    ("robots", "x,y,name\n1,2,a\n3,4,a\n", "the same name as line 2"),
    ("targets", "x,y,vx\n1,2,3\n", "give both vx and vy"),
    ("targets", "x,y,z\n1,2,3\n", "not a column of a targets file"),
    ("targets", '"x,y\n1,2\n', "not CSV"),
    ("targets", "x,y\n1,inf\n", "not a finite number"),
])
def test_bad_positions_name_file_line_column_value(tmp_path, role, text, where):
    path = tmp_path / f"{role}.csv"
    path.write_text(text)
    with pytest.raises(MGCError) as info:
        read_positions(path, role=role)
    message = str(info.value)
    assert message.startswith(str(path)) and where in message and "\n" not in message


def test_special_and_binary_files_are_refused(tmp_path):
    fifo = tmp_path / "fifo.csv"
    os.mkfifo(fifo)
    with pytest.raises(InvalidArgumentError, match="FIFO"):
        read_positions(fifo)
    with pytest.raises(InvalidArgumentError, match="directory"):
        read_positions(tmp_path)
    binary = tmp_path / "bin.csv"
    binary.write_bytes(b"\xff\xfe\x00\x01garbage")
    with pytest.raises(FormatError, match="not UTF-8"):
        read_positions(binary)
    nul = tmp_path / "nul.csv"
    nul.write_bytes(b"x,y\n1,\x002\n")
    with pytest.raises(FormatError, match="nul.csv"):
        read_positions(nul)


# ---------------------------------------------------------------------- matrices
@pytest.fixture
def instance():
    return mgc.generators.random_instance(3, 4, 7, density=0.5, rng=1)


def _dense(inst):
    return inst.qualities.toarray().reshape(inst.n_robots, -1, inst.n_targets)


def test_npy_3d_and_2d_round_trip(tmp_path, instance):
    q = _dense(instance)
    np.save(tmp_path / "q3.npy", q)
    assert read_matrix(tmp_path / "q3.npy").content_hash == instance.content_hash
    np.save(tmp_path / "q2.npy", q.reshape(12, 7))
    assert read_matrix(tmp_path / "q2.npy", trajectories=4).content_hash == instance.content_hash
    assert read_matrix(tmp_path / "q2.npy", trajectories="4,4,4").content_hash == instance.content_hash
    uneven = read_matrix(tmp_path / "q2.npy", trajectories=[2, 10])
    assert uneven.trajectory_counts.tolist() == [2, 10]
    np.save(tmp_path / "b.npy", q > 0)
    assert read_matrix(tmp_path / "b.npy").data.max() == 1.0


def test_npz_layouts(tmp_path, instance):
    q = _dense(instance)
    np.savez(tmp_path / "a.npz", qualities=q.reshape(12, 7), offsets=np.array([0, 4, 8, 12]))
    np.savez(tmp_path / "b.npz", qualities=q.reshape(12, 7), robot=np.repeat([0, 1, 2], 4))
    np.savez_compressed(tmp_path / "c.npz", q)
    for name in ("a.npz", "b.npz", "c.npz"):
        assert read_matrix(tmp_path / name).content_hash == instance.content_hash, name
    for fmt in ("csr", "csc", "coo"):
        sp.save_npz(tmp_path / f"{fmt}.npz", sp.csr_array(q.reshape(12, 7)).asformat(fmt))
        got = read_matrix(tmp_path / f"{fmt}.npz", trajectories=4)
        assert got.content_hash == instance.content_hash, fmt
        assert got.meta["parameters"]["layout"] == "npz-sparse"


def test_csv_wide_and_long(tmp_path, instance):
    q = instance.qualities.toarray()
    wide = tmp_path / "wide.csv"
    lines = ["robot,trajectory," + ",".join(f"T{i}" for i in range(7))]
    for c in range(instance.n_candidates):
        j = int(instance.robot_of[c])
        lines.append(f"R{j},x{c}," + ",".join("" if v == 0 else repr(float(v)) for v in q[c]))
    wide.write_text("\n".join(lines) + "\n")
    got = read_matrix(wide)
    assert got.content_hash == instance.content_hash
    assert got.robot_names == ("R0", "R1", "R2") and got.target_names[0] == "T0"
    plain = tmp_path / "plain.tsv"
    plain.write_text("\n".join("\t".join(repr(float(v)) for v in row) for row in q) + "\n")
    assert read_matrix(plain, trajectories=4).content_hash == instance.content_hash
    long = tmp_path / "long.csv"
    rows = ["robot,trajectory,target,quality"]
    for c in range(instance.n_candidates):
        j = int(instance.robot_of[c])
        targets, quals = instance.trajectory(j, c - int(instance.offsets[j]))
        rows += [f"r{j},x{c},{t},{float(v)!r}" for t, v in zip(targets, quals)] or [f"r{j},x{c},,"]
    long.write_text("\n".join(rows) + "\n")
    got = read_matrix(long)
    assert got.content_hash == instance.content_hash and got.target_names is None
    named = tmp_path / "named.csv"
    named.write_text("robot,trajectory,target,quality\nA,stay,alice,1.5\nA,go,bob,2\nB,stay,alice,1\n")
    got = read_matrix(named)
    assert got.target_names == ("alice", "bob") and got.trajectory_counts.tolist() == [2, 1]


def _bad_npz_member(path):
    with zipfile.ZipFile(path, "w") as zf:
        zf.writestr("qualities.npy", b"\x93NUMPY garbage")


@pytest.mark.parametrize("make, where", [
    (lambda p: np.save(p, np.array([[[1.0, -2.0]]])), "qualities[0][0][1] = -2.0: a quality must be"),
    (lambda p: np.save(p, np.array([[[np.nan]]])), "a quality must be a finite number"),
    (lambda p: np.save(p, np.array([1.0, 2.0])), "must be a (k, m, n) array or a 2-D"),
    (lambda p: np.save(p, np.zeros((1, 1, 1, 1))), "must be a (k, m, n) array or a 2-D"),
    (lambda p: np.save(p, np.zeros((0, 3, 2))), "needs k >= 1 robots"),
    (lambda p: np.save(p, np.array([[[1 + 2j]]])), "qualities must be real numbers"),
    (lambda p: np.save(p, np.array([[["a"]]])), "qualities must be real numbers"),
    (lambda p: np.save(p, np.array([[[{}]]], dtype=object), allow_pickle=True), "holds Python objects"),
    (lambda p: p.write_bytes(b"not numpy at all"), "not a numpy .npy array"),
    (lambda p: p.write_bytes(np.lib.format.header_data_from_array_1_0(np.zeros(3)) and
                             _truncated_npy()), "damaged .npy data"),
    (lambda p: np.save(p, np.zeros((5, 2))), "the 2-D matrix has 5 rows; say which belong"),
])
def test_bad_npy(tmp_path, make, where):
    path = tmp_path / "q.npy"
    make(path)
    with pytest.raises(MGCError) as info:
        read_matrix(path)
    assert str(info.value).startswith(str(path)) and where in str(info.value)


def _truncated_npy():
    buf = io.BytesIO()
    np.save(buf, np.ones((10, 10, 10)))
    return buf.getvalue()[:200]


@pytest.mark.parametrize("make, kwargs, where", [
    (lambda p: np.savez(p, a=np.ones((2, 2)), b=np.ones(2)), {}, "name the qualities 'qualities'"),
    (lambda p: np.savez(p, qualities=np.ones((4, 2)), offsets=np.array([0, 3, 2, 4])), {},
     "offsets"),
    (lambda p: np.savez(p, qualities=np.ones((4, 2)), robot=np.array([0, 1, 0, 1])), {},
     "robot[2] = 0: robot indices must run"),
    (lambda p: np.savez(p, qualities=np.ones((4, 2)), robot=np.array([0, 0, 1, 1])),
     {"trajectories": 2}, "gives the robots' rows itself"),
    (lambda p: sp.save_npz(p, sp.csr_array(np.array([[1.0, -1.0]]))), {"trajectories": 1},
     "row 0 (robot 0, trajectory 0), target 1 = -1.0"),
    (lambda p: p.write_bytes(b"PK\x03\x04 broken"), {}, "not a numpy .npz file"),
    (_bad_npz_member, {}, "not a numpy .npy array"),
    (lambda p: np.savez(p, qualities=np.ones((6, 2))), {"trajectories": 4}, "6 rows are not a whole"),
    (lambda p: np.savez(p, qualities=np.ones((6, 2))), {"trajectories": "2,2"}, "add up to 4"),
])
def test_bad_npz(tmp_path, make, kwargs, where):
    path = tmp_path / "q.npz"
    make(path)
    with pytest.raises(MGCError) as info:
        read_matrix(path, **kwargs)
    assert str(info.value).startswith(str(path)) and where in str(info.value), str(info.value)


def test_npz_that_expands_past_the_cap_is_refused(tmp_path, monkeypatch):
    path = tmp_path / "big.npz"
    np.savez_compressed(path, qualities=np.zeros((200, 1000)))  # 1.6 MB of zeros, a few KB
    monkeypatch.setenv("MGC_MAX_BYTES", str(4 * 2**20))  # the read cap: 0.4 MiB
    with pytest.raises(FormatError, match="expand to"):
        read_matrix(path, trajectories=10)


@pytest.mark.parametrize("text, kwargs, where", [
    ("1,2\n3,x\n", {"trajectories": 1}, "line 2, column 2 = 'x': not a number"),
    ("robot,t0\nA,1\nB,1\nA,2\n", {}, "line 4, column 'robot' = 'A': appears again after other robots"),
    ("robot,t0\nA,1\n", {"trajectories": 1}, "has a robot column"),
    ("robot,t0\nA,-1\n", {}, "row 0 (robot 0, trajectory 0), target 0 = -1.0"),
    ("t0,t1\n", {}, "no trajectories"),
    ("robot,trajectory,target,quality\nA,x,1,-1\n", {}, "line 2, column 'quality' = '-1'"),
    ("robot,trajectory,target,quality\nA,x,1,1\nA,x,1,2\n", {}, "line 3"),
    ("robot,trajectory,target,quality\nA,x,,1\n", {}, "column 'target'"),
    ("robot,trajectory,target,quality\n,x,1,1\n", {}, "column 'robot' = '': is empty"),
    ("robot,trajectory,target,quality,extra\nA,x,1,1,2\n", {}, "'extra': not a column"),
    ("trajectory,target,quality\nx,1,1\n", {}, "columns robot, trajectory, target, quality"),
])
def test_bad_csv_matrices(tmp_path, text, kwargs, where):
    path = tmp_path / "m.csv"
    path.write_text(text)
    with pytest.raises(MGCError) as info:
        read_matrix(path, **kwargs)
    assert str(info.value).startswith(str(path)) and where in str(info.value), str(info.value)


def test_unknown_suffix_and_bad_trajectories(tmp_path):
    with pytest.raises(InvalidArgumentError, match="the name must end in one of"):
        read_matrix(tmp_path / "q.mat")
    for bad in ("0", "a,b", "3,-1", ""):
        with pytest.raises(InvalidArgumentError, match="trajectories"):
            np.save(tmp_path / "q.npy", np.ones((3, 2)))
            read_matrix(tmp_path / "q.npy", trajectories=bad)


def test_meta_records_the_source(tmp_path, instance):
    np.save(tmp_path / "q.npy", _dense(instance))
    inst = read_matrix(tmp_path / "q.npy", name="mine")
    assert inst.name == "mine"
    src = inst.meta["sources"]["matrix"]
    assert src["file"] == "q.npy" and len(src["sha256"]) == 64
    json.dumps(inst.meta)


# ---------------------------------------------------------------------- huge sizes
def test_an_npy_header_claiming_a_huge_array_is_refused_before_loading(tmp_path):
    buf = io.BytesIO()
    np.save(buf, np.zeros((1, 1, 1)))
    path = tmp_path / "huge.npy"
    path.write_bytes(buf.getvalue().replace(b"(1, 1, 1)", b"(100000, 100000, 10000)"))
    with pytest.raises(FormatError, match=r"huge.npy: .*GiB array does not fit in memory"):
        read_matrix(path)


def test_a_huge_target_index_names_its_line(tmp_path):
    path = tmp_path / "long.csv"
    path.write_text("robot,trajectory,target,quality\nA,x,0,1\nA,y,999999999999,1\n")
    with pytest.raises(FormatError, match=r"long.csv: line 3, column 'target' = '999999999999'"):
        read_matrix(path)


def test_positions_whose_footprint_pairs_cannot_fit_are_refused_before_any_pose(monkeypatch):
    """The pairs are bounded by counting the targets near each robot (a k-d tree, no pairs
    made); the refusal comes before the (k * m, samples) poses are built."""
    import mgc.generators.geometry as geometry

    gen = np.random.default_rng(0)
    robots, targets = gen.random((20, 2)) * 10, gen.random((5000, 2)) * 10
    monkeypatch.setenv("MGC_MAX_BYTES", str(64 * 2**20))
    built = []
    monkeypatch.setattr(geometry, "_assemble", lambda *a, **k: built.append(1))
    with pytest.raises(mgc.errors.InvalidInstanceError, match="more than the 0.1 GiB allowed"):
        from_positions(robots, targets, m=2000)
    assert not built
    # the same bound guards cover(): a scene whose pairs cannot fit is refused
    monkeypatch.undo()
    sc, _, _ = scene_from_positions(robots, targets, m=200)
    monkeypatch.setenv("MGC_MAX_BYTES", str(64 * 2**20))
    with pytest.raises(mgc.errors.InvalidInstanceError, match="working memory"):
        geometry.cover(sc, radius=20.0)
    # within the budget the bound lets the instance through
    assert from_positions(robots[:2], targets[:50], m=9).n_candidates == 18
