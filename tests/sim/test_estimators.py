"""Estimators: exact on constant velocity, lost tracks, restarts, the Kalman filter."""

from __future__ import annotations

import numpy as np
import pytest

from mgc.sim.estimators import KalmanCV, MovingAverage, Tracks
from mgc.sim.world import World


def _feed(est, times, p0, v, ids=None):
    p0, v = np.asarray(p0, float), np.asarray(v, float)
    ids = np.arange(len(p0)) if ids is None else ids
    for t in times:
        est.update(t, ids, p0[ids] + v[ids] * t)


def test_moving_average_is_exact_on_constant_velocity():
    est = MovingAverage(5, timeout=2.0)
    est.reset(3)
    p0 = np.array([[1.0, 2.0], [5.0, 5.0], [0.0, 0.0]])
    v = np.array([[0.3, -0.1], [0.0, 0.0], [-0.5, 0.25]])
    _feed(est, np.arange(0, 1.0, 0.1), p0, v)
    tr = est.tracks(1.3)
    assert tr.ids.tolist() == [0, 1, 2]
    assert np.allclose(tr.velocities, v) and np.allclose(tr.positions, p0 + v * 1.3)
    pred = tr.predict(np.array([1.5, 2.0]), World(20, 20))
    assert np.allclose(pred[1], World(20, 20).reflect(p0 + v * 2.0)[0])


def test_moving_average_uses_only_the_window():
    est = MovingAverage(5, timeout=10.0)
    est.reset(1)
    for t in np.arange(0, 0.5, 0.1):  # at rest ...
        est.update(t, np.array([0]), np.array([[0.0, 0.0]]))
    for t in np.arange(0.5, 1.0, 0.1):  # ... then 1 m/s along x
        est.update(t, np.array([0]), np.array([[t - 0.4, 0.0]]))
    tr = est.tracks(0.9)
    assert np.allclose(tr.velocities, [[1.0, 0.0]])  # the first phase left the window
    single = MovingAverage(5)
    single.reset(1)
    single.update(0.0, np.array([0]), np.array([[3.0, 4.0]]))
    t1 = single.tracks(0.5)
    assert np.allclose(t1.velocities, 0) and np.allclose(t1.positions, [[3, 4]])


@pytest.mark.parametrize("make", [lambda: MovingAverage(5, timeout=2.0),
                                  lambda: KalmanCV(timeout=2.0)])
def test_lost_tracks_are_not_reported_until_seen_again_and_restart(make):
    est = make()
    est.reset(2)
    _feed(est, np.arange(0, 0.5, 0.1), [[0, 0], [5, 5]], [[1, 0], [0, 1]])
    assert est.tracks(0.4).ids.tolist() == [0, 1]
    for t in np.arange(0.5, 3.0, 0.1):  # only target 1 stays in view
        est.update(t, np.array([1]), np.array([[5.0, 5.0 + t]]))
    assert est.tracks(2.4).ids.tolist() == [0, 1]  # 2.0 s unseen: still held
    assert est.tracks(2.45).ids.tolist() == [1] and est.held(2.45).tolist() == [False, True]
    assert est.tracks(2.9 + 2.05).n == 0  # everything lost
    # Target 0 reappears somewhere else, at rest: its old velocity is forgotten.
    est.update(10.0, np.array([0]), np.array([[12.0, 3.0]]))
    tr = est.tracks(10.0)
    assert tr.ids.tolist() == [0] and np.allclose(tr.positions, [[12, 3]])
    assert np.allclose(tr.velocities, 0)


def test_kalman_converges_to_a_constant_velocity_target():
    est = KalmanCV(timeout=2.0, q=0.01, r=0.05, v0=1.0)
    est.reset(1)
    rng = np.random.default_rng(0)
    v = np.array([0.4, -0.2])
    for t in np.arange(0, 5.0, 0.1):
        est.update(t, np.array([0]), (v * t + rng.normal(0, 0.05, 2))[None])
    tr = est.tracks(5.0)
    assert np.allclose(tr.velocities[0], v, atol=0.05)
    assert np.allclose(tr.positions[0], v * 5.0, atol=0.08)


def test_tracks_predict_shape():
    tr = Tracks(1.0, np.array([4, 7]), np.array([[1.0, 1.0], [2.0, 2.0]]),
                np.array([[1.0, 0.0], [0.0, -1.0]]))
    pred = tr.predict(np.array([1.0, 2.0, 4.0]), World(10, 10))
    assert pred.shape == (3, 2, 2)
    assert np.allclose(pred[:, 1, 1], [2.0, 1.0, 1.0])  # reflected at y = 0


def test_observe_feeds_the_measurements_to_update():
    from mgc.sim.communication import Network
    from mgc.sim.sensors import Measurements

    a, b = MovingAverage(3, timeout=1.0), MovingAverage(3, timeout=1.0)
    a.reset(4)
    b.reset(4)
    for t in (0.0, 0.1, 0.2):
        ids, pos = np.array([1, 3]), np.array([[t, 0.0], [2.0, t]])
        a.observe(Measurements(t, np.zeros((2, 3)), (ids, ids), ids, pos), Network(2))
        b.update(t, ids, pos)
    ta, tb = a.tracks(0.2), b.tracks(0.2)
    assert ta.ids.tolist() == [1, 3] and np.array_equal(ta.positions, tb.positions)
    assert np.allclose(ta.velocities, [[1.0, 0.0], [0.0, 1.0]])


def test_the_estimators_by_name_moved_to_the_registry():
    import mgc.sim.estimators as estimators

    with pytest.warns(DeprecationWarning, match="deprecated"):
        assert estimators.ESTIMATORS == {"moving-average": MovingAverage, "kalman": KalmanCV}


def test_lost_names_the_targets_a_measurement_reacquires():
    est = MovingAverage(5, timeout=2.0)
    est.reset(3)
    est.update(0.0, np.array([0, 1]), np.zeros((2, 2)))
    est.update(1.0, np.array([1]), np.zeros((1, 2)))
    ids = np.array([0, 1, 2])
    assert est.lost(ids, 2.0).tolist() == [False, False, False]  # 2.0 s unseen: held
    assert est.lost(ids, 2.5).tolist() == [True, False, False]  # never seen is not lost
    assert est.lost(ids, 3.5).tolist() == [True, True, False]
    assert (~est.held(3.5)[:2] == est.lost(ids[:2], 3.5)).all()
