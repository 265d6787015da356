"""Figures and animations of a trial: target states, the trial and round views, frames."""

from __future__ import annotations

import shutil
from types import SimpleNamespace

import numpy as np
import pytest

from mgc.errors import InvalidArgumentError
from mgc.sim import plots
from mgc.sim.plots import STATES, animate, frame_steps, plot_round, plot_trial, target_states
from mgc.sim.simulation import Simulation

from .conftest import tiny


@pytest.fixture(scope="module")
def trial():
    return Simulation(tiny(rounds=3, sensor="camera")).run(record_paths=True,
                                                            record_rounds=[1])


def test_target_states_follow_what_the_team_knows():
    seen = np.array([[0, 0, 1], [1, 0, 0], [0, 0, 0], [0, 1, 0]], dtype=bool)
    held = np.array([[0, 0, 1], [1, 0, 1], [1, 0, 0], [0, 1, 0]], dtype=bool)
    res = SimpleNamespace(robot_paths=np.zeros((4, 1, 3)), in_view=seen, tracks_held=held)
    got = target_states(res)
    N, V, T, L = (STATES[s] for s in ("never", "in_view", "tracked", "lost"))
    assert got.tolist() == [[N, N, V], [V, N, T], [T, N, L], [L, V, L]]


def test_the_trial_figure_with_footprints_at_chosen_times(tmp_path, trial):
    out = plot_trial(trial, tmp_path / "trial.svg", footprint_times=[0.0, 2.0, 6.0])
    assert "<svg" in out.read_text()[:500]
    with pytest.raises(InvalidArgumentError, match="footprint time 1"):
        plot_trial(trial, tmp_path / "x.svg", footprint_times=[1.0, 99.0])
    bare = Simulation(tiny(rounds=1)).run()
    with pytest.raises(InvalidArgumentError, match="record_paths"):
        plot_trial(bare, tmp_path / "y.svg")
    assert not (tmp_path / "x.svg").exists() and not (tmp_path / "y.svg").exists()


def test_the_round_view_needs_its_round_recorded(tmp_path, trial):
    assert plot_round(trial, 1, tmp_path / "r1.png").read_bytes()[:4] == b"\x89PNG"
    with pytest.raises(InvalidArgumentError, match="record_rounds"):
        plot_round(trial, 0, tmp_path / "r0.png")
    view = trial.views[1]
    assert view.index == 1 and view.chosen.shape == (trial.config.robots,)
    flown = view.candidates.paths[view.chosen]  # what was flown is what was chosen
    S = trial.config.steps_per_round
    assert np.array_equal(flown, trial.robot_paths[S + 1:2 * S + 1].transpose(1, 0, 2))


def test_frames_follow_the_speed():
    res = SimpleNamespace(config=SimpleNamespace(sensing_rate=10.0), t=np.arange(101) / 10)
    steps, fps = frame_steps(res, 1.0)
    assert steps.size == 101 and fps == 10.0
    steps, fps = frame_steps(res, 8.0)
    assert steps.tolist()[:3] == [0, 4, 8] and fps == 20.0


def test_animation_formats_are_checked_before_any_work(tmp_path, trial, monkeypatch):
    for bad, words in (("x.avi", "must end in"), ("nope/x.gif", "does not exist")):
        with pytest.raises(InvalidArgumentError, match=words):
            animate(trial, tmp_path / bad)
    with pytest.raises(InvalidArgumentError, match="--speed"):
        animate(trial, tmp_path / "x.gif", speed=-1.0)
    monkeypatch.setattr(plots, "MAX_FRAMES", 3)
    with pytest.raises(InvalidArgumentError, match="frames"):
        animate(trial, tmp_path / "x.gif")
    assert list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_a_gif_has_one_frame_per_shown_step(tmp_path, trial):
    from PIL import Image

    out = animate(trial, tmp_path / "t.gif", speed=8.0)
    with Image.open(out) as im:
        assert im.n_frames == frame_steps(trial, 8.0)[0].size
    assert [p.name for p in tmp_path.iterdir()] == ["t.gif"]  # no scratch left


@pytest.mark.slow
@pytest.mark.skipif(shutil.which("ffmpeg") is None, reason="no ffmpeg (apt-get install ffmpeg)")
def test_an_mp4_when_ffmpeg_is_there(tmp_path, trial):
    out = animate(trial, tmp_path / "t.mp4", speed=8.0)
    assert out.read_bytes()[4:8] == b"ftyp"
