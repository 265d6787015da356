"""mgc.search.levels: instances as integer levels."""

from __future__ import annotations

import numpy as np
import pytest

from mgc.errors import InvalidArgumentError
from mgc.search import instance_to_levels, levels_to_instance
from mgc.search.levels import level_sizes, size_key

TRAP = [np.array([[1, 0], [0, 1]]), np.array([[1, 0]])]


def test_levels_roundtrip():
    inst = levels_to_instance(TRAP, 0.25, name="t")
    assert inst.n_robots == 2 and inst.nnz == 3 and inst.total_weight == 0.5
    assert [lv.tolist() for lv in instance_to_levels(inst, 0.25)] == [lv.tolist() for lv in TRAP]
    with pytest.raises(InvalidArgumentError, match="multiples"):
        instance_to_levels(inst, 0.3)


def test_sizes_and_order():
    assert level_sizes(TRAP) == [2, 2, 2]
    assert size_key(TRAP) < size_key([TRAP[0], np.array([[2, 0]])])
    assert size_key([TRAP[0]]) < size_key(TRAP)
