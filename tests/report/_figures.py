"""Helpers of the figure tests: capture the matplotlib figures a plot function saves, check
that a legend covers no data and that every text lies inside the figure (loaded by path, like
_checks.py)."""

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


def figure_text(fig) -> str:
    """The figure's own texts (title, caption) as one line: :func:`mgc.plotting.fit_text`
    breaks them into lines to fit the figure."""
    texts = list(fig.texts) + ([fig._suptitle] if fig._suptitle else [])
    return " ".join(" ".join(t.get_text() for t in texts).split())


def texts_outside(fig, tolerance: float = 0.5) -> list[str]:
    """The texts drawn (titles, captions, labels, tick labels) that reach outside the figure's
    box by more than ``tolerance`` pixels, each as ``'text': box`` -- a saved figure would
    show them cut unless cropped to fit (issue 25: the Fig. 1(c) caption)."""
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    box = fig.bbox
    drawn = list(fig.texts) + ([fig._suptitle] if fig._suptitle else [])
    for ax in fig.axes:
        drawn += [ax.title, ax._left_title, ax._right_title, ax.xaxis.label, ax.yaxis.label]
        for axis in (ax.xaxis, ax.yaxis):
            drawn += [t.label1 for t in axis._update_ticks() if t.label1.get_visible()]
            drawn += [t.label2 for t in axis._update_ticks() if t.label2.get_visible()]
    bad = []
    for t in drawn:
        if not t.get_visible() or not t.get_text():
            continue
        e = t.get_window_extent(renderer)
        if (e.x0 < box.x0 - tolerance or e.x1 > box.x1 + tolerance
                or e.y0 < box.y0 - tolerance or e.y1 > box.y1 + tolerance):
            bad.append(f"{t.get_text()!r}: {e.bounds}")
    return bad
