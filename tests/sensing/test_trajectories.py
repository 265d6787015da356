"""Candidate trajectories that may change altitude."""

from __future__ import annotations

import numpy as np
import pytest

from mgc.errors import InvalidArgumentError
from mgc.sensing import Pose, candidate_labels, candidate_trajectories, trajectory_qualities


def test_paper_defaults_are_nine_level_candidates():
    c = candidate_trajectories(Pose(1, 2, 3.5, yaw=0.3))
    assert c.shape == (9, 11, 6)
    np.testing.assert_allclose(c[:, 0], np.broadcast_to([1, 2, 3.5, 0, 0, 0.3], (9, 6)))
    np.testing.assert_allclose(c[0], c[0, :1].repeat(11, 0))  # stay in place
    step = np.linalg.norm(c[1:, -1, :2] - c[1:, 0, :2], axis=1)
    np.testing.assert_allclose(step, 1.0)  # 0.5 m/s for 2 s
    assert np.all(c[..., 2] == 3.5)
    assert len(candidate_labels()) == 9


def test_climb_rates_change_altitude_within_limits():
    c = candidate_trajectories(Pose(0, 0, 3.0), climb_rates=(-1.0, 0.0, 2.0),
                               z_limits=(1.5, 6.0))
    assert c.shape == (27, 11, 6)
    ends = c[:, -1, 2].reshape(3, 9)
    np.testing.assert_allclose(ends, [[1.5] * 9, [3.0] * 9, [6.0] * 9])
    labels = candidate_labels(climb_rates=(-1.0, 0.0, 2.0))
    assert len(labels) == 27 and labels[0] == "hover, climb -1 m/s"
    assert labels[10] == "heading 0 deg, level"


def test_climbing_candidates_trade_coverage_for_quality():
    c = candidate_trajectories(Pose(0, 0, 2.0), climb_rates=(0.0, 2.0), directions=0,
                               duration=3.0)
    g = np.random.default_rng(0)
    targets = g.uniform(-8, 8, (500, 2))
    # Score where each candidate ends the round (T = 1): higher sees more, each worse.
    last = c[:, -1:, :]
    covered = trajectory_qualities("binary-footprint", last, targets).sum(1)
    mean_q = trajectory_qualities("inverse-area", last, targets).sum(1) / covered
    assert covered[1] > covered[0] and mean_q[1] < mean_q[0]


@pytest.mark.parametrize("kwargs,field", [
    ({"speed": -1}, "speed"), ({"duration": 0}, "duration"), ({"steps": 1}, "steps"),
    ({"directions": -1}, "directions"), ({"climb_rates": ()}, "climb_rates"),
    ({"climb_rates": (np.nan,)}, "climb_rates"), ({"z_limits": (5, 1)}, "z_limits"),
])
def test_bad_arguments(kwargs, field):
    with pytest.raises(InvalidArgumentError, match=field):
        candidate_trajectories(Pose(0, 0, 3), **kwargs)


def test_start_is_validated():
    with pytest.raises(InvalidArgumentError, match="start"):
        candidate_trajectories([0, 0, -1, 0, 0, 0])
    with pytest.raises(InvalidArgumentError, match="start"):
        candidate_trajectories(np.zeros((2, 6)) + [0, 0, 1, 0, 0, 0])
