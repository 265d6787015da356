"""mgc.generators.random: shapes, distributions, determinism, parameter errors."""

from __future__ import annotations

import numpy as np
import pytest

import mgc
from mgc.errors import InvalidArgumentError
from mgc.generators import random_instance


def test_shape_and_meta():
    inst = random_instance(4, 3, 20, density=0.4, rng=11)
    assert (inst.n_robots, inst.n_candidates, inst.n_targets) == (4, 12, 20)
    meta = inst.meta
    assert meta["generator"] == "random" and meta["seed"] == 11
    assert meta["parameters"] == {"k": 4, "m": 3, "n": 20, "density": 0.4, "weighted": True,
                                  "quality": "uniform", "scale": 1.0, "variable_m": False,
                                  "decimals": None}
    assert inst.name == "random-k4-m3-n20-s11"


def test_same_seed_same_bytes_different_seed_different_instance(tmp_path):
    a = random_instance(5, 4, 30, rng=3)
    b = random_instance(5, 4, 30, rng=3)
    assert mgc.dumps(a) == mgc.dumps(b)
    mgc.save(a, tmp_path / "a.json.gz")
    mgc.save(b, tmp_path / "b.json.gz")
    assert (tmp_path / "a.json.gz").read_bytes() == (tmp_path / "b.json.gz").read_bytes()
    assert random_instance(5, 4, 30, rng=4).content_hash != a.content_hash


def test_int_and_float_parameters_give_the_same_file():
    assert mgc.dumps(random_instance(3, 2, 8, scale=2, rng=1)) == \
        mgc.dumps(random_instance(3, 2, 8, scale=2.0, rng=1))


def test_density_extremes():
    assert random_instance(3, 2, 10, density=0.0, rng=0).nnz == 0
    full = random_instance(3, 2, 10, density=1.0, rng=0)
    assert full.nnz == 60
    assert np.all(full.data > 0) and np.all(full.data <= 1.0)


def test_density_is_respected_on_average():
    inst = random_instance(20, 5, 400, density=0.1, rng=5)
    assert abs(inst.nnz / (100 * 400) - 0.1) < 0.01


def test_unweighted_is_all_ones():
    inst = random_instance(3, 3, 15, density=0.5, weighted=False, rng=2)
    assert inst.nnz > 0 and np.all(inst.data == 1.0)


def test_integer_qualities_tie():
    inst = random_instance(5, 3, 20, density=0.5, quality="integer", scale=3, rng=2)
    assert set(np.unique(inst.data)) <= {1.0, 2.0, 3.0}


def test_exponential_and_decimals():
    inst = random_instance(4, 3, 20, density=0.5, quality="exponential", scale=2.0,
                           decimals=2, rng=9)
    assert np.all(inst.data >= 0)
    assert np.allclose(inst.data * 100, np.round(inst.data * 100))


def test_variable_m():
    inst = random_instance(30, 4, 5, variable_m=True, rng=1)
    counts = inst.trajectory_counts
    assert counts.min() >= 1 and counts.max() <= 4 and len(set(counts.tolist())) > 1


def test_numpy_generator_records_no_seed_and_none_draws_one():
    inst = random_instance(2, 2, 4, rng=np.random.default_rng(0))
    assert inst.meta["seed"] is None
    drawn = random_instance(2, 2, 4, rng=None)
    seed = drawn.meta["seed"]
    assert isinstance(seed, int)
    assert mgc.dumps(random_instance(2, 2, 4, rng=seed)) == mgc.dumps(drawn)


@pytest.mark.parametrize("kwargs, field", [
    (dict(k=-1, m=2, n=3), "k"),
    (dict(k=0, m=2, n=3), "k"),
    (dict(k=2, m=0, n=3), "m"),
    (dict(k=2, m=2, n=-3), "n"),
    (dict(k=2.5, m=2, n=3), "k"),
    (dict(k=2, m=2, n=3, density=1.5), "density"),
    (dict(k=2, m=2, n=3, density=-0.1), "density"),
    (dict(k=2, m=2, n=3, density=float("nan")), "density"),
    (dict(k=2, m=2, n=3, quality="gamma"), "quality"),
    (dict(k=2, m=2, n=3, scale=0), "scale"),
    (dict(k=2, m=2, n=3, quality="integer", scale=2.5), "scale"),
    (dict(k=2, m=2, n=3, weighted="yes"), "weighted"),
    (dict(k=2, m=2, n=3, decimals=-1), "decimals"),
    (dict(k=2, m=2, n=3, rng=-1), "seed"),
    (dict(k=2, m=2, n=3, rng=True), "seed"),
    (dict(k=2, m=2, n=3, rng="x"), "seed"),
])
def test_bad_parameters(kwargs, field):
    with pytest.raises(InvalidArgumentError) as info:
        random_instance(**kwargs)
    assert info.value.field == field


def test_scale_that_would_overflow_is_refused():
    """Issue 11: --scale 1e308 built an instance whose sums overflow; the generator refuses
    the parameter, naming it."""
    import pytest

    from mgc.errors import InvalidArgumentError
    from mgc.generators import random_instance

    with pytest.raises(InvalidArgumentError, match=r"scale = 1e\+308"):
        random_instance(10, 5, 40, scale=1e308, rng=1)
    with pytest.raises(InvalidArgumentError, match="scale"):
        random_instance(10, 5, 40, scale=1e298, rng=1)
    assert random_instance(10, 5, 40, scale=1e290, rng=1).total_weight < 1e300
    assert random_instance(10, 5, 40, scale=1e308, weighted=False, rng=1).total_weight == 40
