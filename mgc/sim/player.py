"""A self-contained HTML player of a trial: one file, no server, nothing fetched.

:func:`write_player` embeds the recorded trial (positions in millimetres, the targets' states
of :func:`mgc.sim.plots.target_states`, the footprints) as JSON in a page whose script draws
it on a canvas: the world, targets by state (in view, tracked out of view, lost, never
seen), trails of the preceding :data:`~mgc.sim.plots.TRAIL_SECONDS`, the robots and their
footprints, with play/pause, a scrub bar, speed and step buttons (keys: space, arrows).
``#t=12.5`` in the address opens the page at that time.

The page keeps what it drew where a test (or a curious reader) can check it:
``canvas.dataset.step`` and ``dataset.time`` are the step and time shown, and
``window.mgcPlayer`` offers ``seek(step)``, ``play()``, ``pause()``, ``toCanvas(x, y)``
(world metres to canvas pixels) and ``drawn`` (the canvas pixels of each robot at the
step shown).
"""

from __future__ import annotations

import html
import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from mgc.errors import InvalidArgumentError
from mgc.files import write_bytes_atomic
from mgc.plotting import color
from mgc.sim.plots import STATE_NAMES, STYLE, TRAIL_SECONDS, target_states

__all__ = ["write_player", "player_data", "player_bytes", "MAX_PLAYER_BYTES", "CANVAS_PX",
           "MARGIN_PX"]

#: The largest page :func:`write_player` writes (a browser holds it all in memory).
MAX_PLAYER_BYTES = 512 * 2**20

#: The canvas side and the margin around the world, pixels.
CANVAS_PX = 720
MARGIN_PX = 24

#: Bytes per embedded number (at most 7 digits and a comma).
_BYTES_PER_NUMBER = 8


def player_bytes(steps: int, robots: int, targets: int, corners: int = 0) -> int:
    """An estimate of the page's size for a trial of ``steps`` sensing steps (checked before
    it is built)."""
    per_step = robots * (3 + 1 + 2 * corners) + targets * 2
    return int(steps * (per_step * _BYTES_PER_NUMBER + targets + 40)) + 32 * 1024


def _mm(a: np.ndarray) -> list[int]:
    return np.rint(np.asarray(a, dtype=float) * 1000.0).astype(np.int64).ravel().tolist()


def player_data(result: Any, *, speed: float = 4.0) -> dict[str, Any]:
    """The JSON the page embeds (module docstring); lengths in millimetres."""

    cfg = result.config
    steps, k = result.robot_paths.shape[:2]
    states = target_states(result)
    data: dict[str, Any] = {
        "format": "mgc-player", "version": 1,
        "title": (f"{cfg.robots} robots ({cfg.planner}), {cfg.targets} targets up to "
                  f"{cfg.max_target_speed:g} m/s, seed {cfg.seed}"),
        "world": cfg.world, "rate": cfg.sensing_rate, "steps": steps, "robots": k,
        "targets": int(result.target_paths.shape[1]), "speed": speed,
        "trail": TRAIL_SECONDS, "canvas": CANVAS_PX, "margin": MARGIN_PX,
        "robot_xyz": _mm(result.robot_paths), "target_xy": _mm(result.target_paths),
        "states": ["".join(map(str, row.tolist())) for row in states],
        "tracked": result.tracked.tolist(), "held": result.held.tolist(),
        "colors": [color(j) for j in range(k)],
        "state_style": {str(c): {"name": STATE_NAMES[c], "face": STYLE[c][0],
                                 "edge": STYLE[c][1]} for c in STATE_NAMES},
    }
    if result.footprints is not None:
        rel = result.footprints - result.robot_paths[:, :, None, :2]
        data["footprint"] = {"kind": "polygon", "corners": int(rel.shape[2]),
                             "offsets": _mm(rel)}
    else:
        data["footprint"] = {"kind": "disc", "radii": _mm(result.radii)}
    return data


def write_player(result: Any, path: str | os.PathLike[str], *, speed: float = 4.0) -> Path:
    """Write the player page of ``result`` (run with ``record_paths=True``) to ``path``,
    atomically; ``speed`` simulated seconds per second when it plays. A page larger than
    :data:`MAX_PLAYER_BYTES` is refused before it is built."""

    steps, k = result.robot_paths.shape[:2]
    corners = 0 if result.footprints is None else result.footprints.shape[2]
    need = player_bytes(steps, k, result.target_paths.shape[1], corners)
    if need > MAX_PLAYER_BYTES:
        raise InvalidArgumentError("--animate", os.fspath(path), f"the page would hold about "
                                   f"{need / 2**20:.0f} MiB, more than the "
                                   f"{MAX_PLAYER_BYTES // 2**20} MiB a browser page may "
                                   "(fewer rounds, robots or targets; or a .mp4)")
    data = json.dumps(player_data(result, speed=speed), separators=(",", ":"),
                      allow_nan=False)
    page = (_PAGE.replace("__TITLE__", html.escape(f"mgc trial: {result.config.robots} robots"))
            .replace("__DATA__", data.replace("</", "<\\/")))
    write_bytes_atomic(path, page.encode("utf-8"))
    return Path(path)


_PAGE = """<!DOCTYPE html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>__TITLE__</title>
<style>
  body { font: 14px system-ui, sans-serif; margin: 16px; color: #222; }
  #view { border: 1px solid #bbb; display: block; background: #fff; }
  .controls { display: flex; gap: 8px; align-items: center; margin: 8px 0; width: 720px; }
  #scrub { flex: 1; }
  #clock { font-variant-numeric: tabular-nums; min-width: 15em; }
  .legend span { margin-right: 1em; white-space: nowrap; }
  .dot { display: inline-block; width: 9px; height: 9px; border-radius: 50%;
         border: 1.5px solid; vertical-align: middle; margin-right: 3px; }
</style>
</head>
<body>
<h3 id="title"></h3>
<canvas id="view" width="720" height="720" data-step="0" data-time="0"></canvas>
<div class="controls">
  <button id="play" type="button">play</button>
  <button id="back" type="button" title="one step back (left arrow)">&#9664;</button>
  <button id="next" type="button" title="one step on (right arrow)">&#9654;</button>
  <input id="scrub" type="range" min="0" max="0" value="0" aria-label="time">
  <label>speed <select id="speed"></select></label>
</div>
<div id="clock"></div>
<p class="legend" id="legend"></p>
<script id="trial" type="application/json">__DATA__</script>
<script>
"use strict";
(function () {
  const D = JSON.parse(document.getElementById("trial").textContent);
  const canvas = document.getElementById("view");
  const ctx = canvas.getContext("2d");
  const scrub = document.getElementById("scrub");
  const playButton = document.getElementById("play");
  const speedBox = document.getElementById("speed");
  const clock = document.getElementById("clock");
  const k = D.robots, n = D.targets, last = D.steps - 1;
  const scale = (D.canvas - 2 * D.margin) / D.world;
  const trailSteps = Math.max(1, Math.round(D.trail * D.rate));
  let step = 0, playing = false, clockStart = null, stepStart = 0, speed = D.speed;

  function toCanvas(x, y) {
    return [D.margin + x * scale, D.canvas - D.margin - y * scale];
  }
  function robot(s, j) {
    const i = (s * k + j) * 3;
    return [D.robot_xyz[i] / 1000, D.robot_xyz[i + 1] / 1000, D.robot_xyz[i + 2] / 1000];
  }
  function target(s, i) {
    const a = (s * n + i) * 2;
    return [D.target_xy[a] / 1000, D.target_xy[a + 1] / 1000];
  }
  function footprint(s, j, x, y) {
    const f = D.footprint;
    ctx.beginPath();
    if (f.kind === "disc") {
      const [cx, cy] = toCanvas(x, y);
      ctx.arc(cx, cy, f.radii[s * k + j] / 1000 * scale, 0, 2 * Math.PI);
    } else {
      for (let c = 0; c < f.corners; c++) {
        const a = ((s * k + j) * f.corners + c) * 2;
        const [px, py] = toCanvas(x + f.offsets[a] / 1000, y + f.offsets[a + 1] / 1000);
        if (c === 0) ctx.moveTo(px, py); else ctx.lineTo(px, py);
      }
      ctx.closePath();
    }
  }
  function trail(points) {
    ctx.beginPath();
    points.forEach(([x, y], i) => {
      const [px, py] = toCanvas(x, y);
      if (i === 0) ctx.moveTo(px, py); else ctx.lineTo(px, py);
    });
    ctx.stroke();
  }
  function draw(s) {
    ctx.setLineDash([]);
    ctx.fillStyle = "#ffffff";
    ctx.fillRect(0, 0, canvas.width, canvas.height);
    ctx.strokeStyle = "#444444";
    ctx.lineWidth = 1;
    const [x0, y0] = toCanvas(0, D.world);
    ctx.strokeRect(x0, y0, D.world * scale, D.world * scale);
    const from = Math.max(0, s - trailSteps);
    ctx.setLineDash([4, 3]);
    ctx.lineWidth = 0.7;
    ctx.strokeStyle = "#999999";
    for (let i = 0; i < n; i++) {
      const pts = [];
      for (let q = from; q <= s; q++) pts.push(target(q, i));
      trail(pts);
    }
    for (let j = 0; j < k; j++) {
      ctx.strokeStyle = D.colors[j];
      ctx.lineWidth = 1.2;
      const pts = [];
      for (let q = from; q <= s; q++) pts.push(robot(q, j));
      trail(pts);
    }
    ctx.setLineDash([]);
    for (let j = 0; j < k; j++) {
      const [x, y] = robot(s, j);
      footprint(s, j, x, y);
      ctx.fillStyle = D.colors[j] + "22";
      ctx.fill();
      ctx.strokeStyle = D.colors[j];
      ctx.lineWidth = 1;
      ctx.stroke();
    }
    const states = D.states[s];
    for (let i = 0; i < n; i++) {
      const style = D.state_style[states[i]];
      const [px, py] = toCanvas(...target(s, i));
      ctx.beginPath();
      ctx.arc(px, py, 3.2, 0, 2 * Math.PI);
      if (style.face !== "none") { ctx.fillStyle = style.face; ctx.fill(); }
      ctx.strokeStyle = style.edge;
      ctx.lineWidth = 1.2;
      ctx.stroke();
    }
    const drawn = [];
    for (let j = 0; j < k; j++) {
      const [px, py] = toCanvas(...robot(s, j));
      ctx.beginPath();
      ctx.moveTo(px, py - 7); ctx.lineTo(px - 6, py + 5); ctx.lineTo(px + 6, py + 5);
      ctx.closePath();
      ctx.fillStyle = D.colors[j];
      ctx.fill();
      ctx.strokeStyle = "#000000";
      ctx.lineWidth = 0.8;
      ctx.stroke();
      drawn.push([px, py]);
    }
    const t = s / D.rate;
    canvas.dataset.step = String(s);
    canvas.dataset.time = t.toFixed(3);
    player.drawn = drawn;
    scrub.value = String(s);
    clock.textContent = "t = " + t.toFixed(1) + " s of " + (last / D.rate).toFixed(1) +
      " s, in view " + D.tracked[s] + ", tracks held " + D.held[s];
  }
  function seek(s) {
    step = Math.max(0, Math.min(last, Math.round(s)));
    draw(step);
    return step;
  }
  function tick(now) {
    if (!playing) return;
    if (clockStart === null) { clockStart = now; stepStart = step; }
    const target = stepStart + (now - clockStart) / 1000 * speed * D.rate;
    if (target >= last) { seek(last); pause(); return; }
    if (Math.floor(target) !== step) seek(Math.floor(target));
    requestAnimationFrame(tick);
  }
  function play() {
    if (step >= last) seek(0);
    playing = true; clockStart = null;
    playButton.textContent = "pause";
    requestAnimationFrame(tick);
  }
  function pause() { playing = false; playButton.textContent = "play"; }
  const player = { steps: D.steps, seek, play, pause, toCanvas, drawn: [],
                   get step() { return step; }, get playing() { return playing; } };
  window.mgcPlayer = player;

  document.getElementById("title").textContent = D.title;
  scrub.max = String(last);
  [0.5, 1, 2, 4, 8, 16].forEach(v => {
    const o = document.createElement("option");
    o.value = String(v); o.textContent = v + "x";
    if (v === D.speed) o.selected = true;
    speedBox.appendChild(o);
  });
  if (![0.5, 1, 2, 4, 8, 16].includes(D.speed)) {
    const o = document.createElement("option");
    o.value = String(D.speed); o.textContent = D.speed + "x"; o.selected = true;
    speedBox.appendChild(o);
  }
  const legend = document.getElementById("legend");
  Object.values(D.state_style).forEach(st => {
    const span = document.createElement("span");
    const dot = document.createElement("i");
    dot.className = "dot";
    dot.style.background = st.face === "none" ? "transparent" : st.face;
    dot.style.borderColor = st.edge;
    span.appendChild(dot);
    span.appendChild(document.createTextNode(st.name));
    legend.appendChild(span);
  });
  scrub.addEventListener("input", () => { pause(); seek(Number(scrub.value)); });
  playButton.addEventListener("click", () => (playing ? pause() : play()));
  document.getElementById("back").addEventListener("click", () => { pause(); seek(step - 1); });
  document.getElementById("next").addEventListener("click", () => { pause(); seek(step + 1); });
  speedBox.addEventListener("change", () => {
    speed = Number(speedBox.value); clockStart = null;
  });
  document.addEventListener("keydown", e => {
    if (e.key === " ") { e.preventDefault(); playing ? pause() : play(); }
    else if (e.key === "ArrowLeft") { pause(); seek(step - 1); }
    else if (e.key === "ArrowRight") { pause(); seek(step + 1); }
  });
  const m = /t=([0-9.]+)/.exec(window.location.hash);
  seek(m ? Number(m[1]) * D.rate : 0);
})();
</script>
</body>
</html>
"""
