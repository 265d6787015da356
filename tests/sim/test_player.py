"""The HTML player: its data, its size check, and the page in a real headless Chromium."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from mgc.errors import InvalidArgumentError
from mgc.sim import player
from mgc.sim.plots import target_states
from mgc.sim.simulation import Simulation

from .._browser import CHROMIUM, chromium_page
from .conftest import tiny


def _trial(**params):
    return Simulation(tiny(rounds=2, **params)).run(record_paths=True)


def _embedded(path):
    text = path.read_text()
    m = re.search(r'<script id="trial" type="application/json">(.*?)</script>', text, re.S)
    return json.loads(m.group(1).replace("<\\/", "</")), text


@pytest.mark.parametrize("sensor", ["disc", "camera"])
def test_the_page_embeds_the_trial_in_millimetres(tmp_path, sensor):
    res = _trial(sensor=sensor)
    path = player.write_player(res, tmp_path / "p.html", speed=2.0)
    data, text = _embedded(path)
    steps, k = res.robot_paths.shape[:2]
    assert data["steps"] == steps and data["robots"] == k and data["speed"] == 2.0
    xyz = np.array(data["robot_xyz"]).reshape(steps, k, 3) / 1000
    assert np.abs(xyz - res.robot_paths).max() <= 5e-4
    assert data["states"][5] == "".join(map(str, target_states(res)[5]))
    if sensor == "camera":
        assert data["footprint"]["kind"] == "polygon" and data["footprint"]["corners"] == 4
    else:
        radii = np.array(data["footprint"]["radii"]).reshape(steps, k) / 1000
        assert np.abs(radii - res.radii).max() <= 5e-4
    assert "http" not in text.split("<script id=\"trial\"")[0]  # nothing to fetch


def test_a_page_too_large_for_a_browser_is_refused_before_it_is_built(tmp_path, monkeypatch):
    res = _trial()
    monkeypatch.setattr(player, "MAX_PLAYER_BYTES", 10_000)
    with pytest.raises(InvalidArgumentError, match="MiB"):
        player.write_player(res, tmp_path / "p.html")
    assert not (tmp_path / "p.html").exists()
    assert player.player_bytes(1001, 8, 50) < 2 * 2**20  # the paper's trial: under 2 MiB


def _robot_pixels(data, step):
    """Where the page must draw the robots at ``step``: its documented transform of the
    embedded millimetres."""
    k = data["robots"]
    xyz = np.array(data["robot_xyz"]).reshape(data["steps"], k, 3)[step] / 1000
    scale = (data["canvas"] - 2 * data["margin"]) / data["world"]
    return np.column_stack([data["margin"] + xyz[:, 0] * scale,
                            data["canvas"] - data["margin"] - xyz[:, 1] * scale])


def _pixel(page, x, y):
    return page.evaluate(f"Array.from(document.getElementById('view').getContext('2d')"
                         f".getImageData({x}, {y}, 1, 1).data)")


@pytest.mark.slow
@pytest.mark.skipif(CHROMIUM is None, reason="no chromium on PATH (Debian: apt-get install "
                    "chromium chromium-driver; .ci/run installs it)")
@pytest.mark.parametrize("sensor", ["disc", "camera"])
def test_the_player_draws_the_robots_at_the_scrubbed_time_in_chromium(tmp_path, sensor):
    pytest.importorskip("websocket", reason="websocket-client drives Chromium's DevTools")
    res = _trial(sensor=sensor, robots=3, world=30.0, planner="random")  # robots that move
    path = player.write_player(res, tmp_path / "trial.html")
    data, _ = _embedded(path)
    last = data["steps"] - 1
    moved = [np.linalg.norm(_robot_pixels(data, a) - _robot_pixels(data, b), axis=1).max()
             for a, b in ((last, 17), (17, 0), (0, 31))]
    assert min(moved) > 5  # every scrub moves some robot on the canvas: a stale frame fails
    with chromium_page() as page:
        page.navigate(path.resolve().as_uri())
        assert page.evaluate("window.mgcPlayer.steps") == data["steps"]
        assert page.evaluate("document.getElementById('view').dataset.step") == "0"
        for step in (last, 17, 0, 31):  # scrub as a person does: the range input
            page.evaluate(f"(() => {{ const s = document.getElementById('scrub'); "
                          f"s.value = {step}; s.dispatchEvent(new Event('input')); }})()")
            assert page.evaluate("document.getElementById('view').dataset.step") == str(step)
            assert page.evaluate("document.getElementById('view').dataset.time") == \
                f"{step / data['rate']:.3f}"
            drawn = np.array(page.evaluate("window.mgcPlayer.drawn"))
            want = _robot_pixels(data, step)
            assert np.allclose(drawn, want, atol=1e-6)
            # The canvas itself: each robot's triangle is filled with its colour there
            # (unless another robot is drawn on top of it).
            for j, (x, y) in enumerate(want):
                others = np.delete(want, j, axis=0)
                if others.size and np.linalg.norm(others - [x, y], axis=1).min() < 16:
                    continue
                rgba = _pixel(page, int(round(x)), int(round(y)) + 1)
                hexa = data["colors"][j].lstrip("#")
                assert rgba[:3] == [int(hexa[i:i + 2], 16) for i in (0, 2, 4)], (step, j)
        clock = page.evaluate("document.getElementById('clock').textContent")
        assert clock.startswith(f"t = {31 / data['rate']:.1f} s")
        # Play at 1x from step 5, then pause: time moves on, then stops.
        page.evaluate("(() => { const b = document.getElementById('speed'); b.value = '1'; "
                      "b.dispatchEvent(new Event('change')); window.mgcPlayer.seek(5); })()")
        page.evaluate("document.getElementById('play').click()")
        page.evaluate("new Promise(r => setTimeout(r, 800))")
        assert page.evaluate("window.mgcPlayer.playing")
        page.evaluate("document.getElementById('play').click()")
        moved = page.evaluate("window.mgcPlayer.step")
        assert 5 < moved < last and not page.evaluate("window.mgcPlayer.playing")
        page.evaluate("new Promise(r => setTimeout(r, 300))")
        assert page.evaluate("window.mgcPlayer.step") == moved
        # An address with #t= opens the page at that time.
        page.navigate("about:blank")
        page.navigate(path.resolve().as_uri() + "#t=1.5")
        assert page.evaluate("document.getElementById('view').dataset.step") == "15"
        assert page.errors == []
        assert all(u.startswith("file://") for u in page.requests), page.requests
