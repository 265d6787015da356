"""Helpers of the figure tests: capture the matplotlib figures a plot function saves, and
check that a legend covers no data (loaded by path, like _checks.py)."""

from __future__ import annotations

import matplotlib.figure
import numpy as np


def capture(monkeypatch) -> list:
    """Patch ``Figure.savefig`` so that every figure saved is kept (and still written)."""
    saved: list = []
    original = matplotlib.figure.Figure.savefig

    def savefig(self, *args, **kwargs):
        saved.append(self)
        return original(self, *args, **kwargs)

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", savefig)
    return saved


def data_points(ax) -> np.ndarray:
    """Every data point of ``ax`` (line vertices, scatter offsets) in display coordinates."""
    pts = []
    for line in ax.get_lines():
        xy = np.column_stack([np.asarray(line.get_xdata(), float), np.asarray(line.get_ydata(), float)])
        if line.get_transform() == ax.transData and len(xy):
            pts.append(ax.transData.transform(xy))
    for coll in ax.collections:
        off = coll.get_offsets()
        if len(off):
            pts.append(coll.get_offset_transform().transform(np.asarray(off, float)))
    return np.concatenate(pts) if pts else np.empty((0, 2))


def covered_points(fig) -> list[tuple[int, int]]:
    """``(axes index, number of data points)`` for each axes whose legend box covers points."""
    fig.canvas.draw()
    bad = []
    for i, ax in enumerate(fig.axes):
        leg = ax.get_legend()
        if leg is None:
            continue
        box = leg.get_window_extent()
        pts = data_points(ax)
        pts = pts[np.isfinite(pts).all(axis=1)]
        inside = ((pts[:, 0] >= box.x0) & (pts[:, 0] <= box.x1)
                  & (pts[:, 1] >= box.y0) & (pts[:, 1] <= box.y1))
        if inside.any():
            bad.append((i, int(inside.sum())))
    return bad
