"""Figures in the house style: the one plotting module every command, study and notebook uses.

The conventions (so that every figure mgc draws could go into a paper as it is):

* **sizes** for a two-column paper: ``width="column"`` is 3.5 in, ``"page"`` 7.16 in (IEEE);
  fonts 8-9 pt, so text stays legible at print size;
* **axes** carry a label *with its unit* in parentheses (``"time (s)"``, ``"area (m$^2$)"``)
  and, for dimensionless quantities, a word that says so (``"greedy / OPT"``); Greek
  letters are written in mathtext (``r"$\\alpha$"``), never spelt out;
* **colours** from the Okabe-Ito palette (distinguishable with colour-blindness, and in
  grey-scale with the markers of :data:`MARKERS`);
* **legends** never over data: :func:`legend` puts them where matplotlib finds the least
  overlap or, with ``outside=True``, to the right of the axes;
* **a title or a caption** on every figure (:func:`figure`'s ``title`` and ``caption``);
* **files**: the format comes from the file name (``.png``, ``.pdf``, ``.svg``, ``.eps``,
  ``.ps``; vector formats stay vector), ``dpi`` applies to raster output (default
  :data:`DEFAULT_DPI`), writes are atomic (:func:`mgc.files.write_bytes_atomic`) and
  deterministic (no time stamps in the metadata, fixed SVG ids), and an unknown extension is
  an :class:`~mgc.errors.InvalidArgumentError` raised by :func:`check_path` *before* any work.

Figures are :class:`matplotlib.figure.Figure` objects on the Agg canvas, made without
``pyplot``: no display is needed, no global figure state leaks between calls, and a figure
returned into a Jupyter notebook is shown inline.

>>> import tempfile, pathlib
>>> out = pathlib.Path(tempfile.mkdtemp()) / "demo.svg"
>>> with figure(title="demo") as (fig, ax):
...     _ = ax.plot([0, 1, 2], [0, 1, 4], label="$t^2$")
...     axis_labels(ax, "time (s)", "distance (m)")
...     _ = legend(ax)
>>> save(fig, out).suffix
'.svg'
"""

from __future__ import annotations

import io
import os
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

from mgc.budget import memory_budget_bytes
from mgc.errors import InvalidArgumentError
from mgc.files import write_bytes_atomic
from mgc.validation import check_budget, check_positive

__all__ = [
    "DEFAULT_DPI",
    "FORMATS",
    "MARKERS",
    "MAX_DPI",
    "MAX_PIXELS_PER_SIDE",
    "MIN_DPI",
    "PALETTE",
    "RC",
    "WIDTHS",
    "axis_labels",
    "check_dpi",
    "check_path",
    "color",
    "figure",
    "add_caption",
    "figure_format",
    "fit_text",
    "house_style",
    "legend",
    "marker",
    "save",
    "save_all",
]

#: File extension -> matplotlib format name.
FORMATS: dict[str, str] = {".png": "png", ".pdf": "pdf", ".svg": "svg", ".eps": "eps",
                           ".ps": "ps"}

#: Resolution of raster output unless a ``dpi`` is given.
DEFAULT_DPI = 200

#: The resolutions accepted: below 20 dpi the house fonts (7.5 pt) get less than 2 pixels and
#: FreeType refuses them (dpi 5 failed, 7 passed); 1200 dpi is the finest print resolution
#: journals ask for (line art). A page-wide figure at 20000 dpi would be 143,200 pixels wide.
MIN_DPI = 20
MAX_DPI = 1200

#: Matplotlib's Agg canvas draws at most this many pixels on a side.
MAX_PIXELS_PER_SIDE = 2**16 - 1

#: Memory a raster figure takes per pixel while it is drawn and encoded (RGBA, 4 bytes, and
#: the PNG encoder's copy).
_BYTES_PER_PIXEL = 8

#: Figure widths in inches.
WIDTHS: dict[str, float] = {"column": 3.5, "page": 7.16}

#: Okabe-Ito colours (blue, vermillion, bluish green, reddish purple, orange, sky blue,
#: yellow, black).
PALETTE: tuple[str, ...] = ("#0072B2", "#D55E00", "#009E73", "#CC79A7", "#E69F00",
                            "#56B4E9", "#F0E442", "#000000")

#: Markers paired with :data:`PALETTE`, so series stay apart in grey-scale.
MARKERS: tuple[str, ...] = ("o", "s", "^", "D", "v", "P", "X", "*")

#: The house rcParams (applied by :func:`house_style` and :func:`figure`).
RC: dict[str, Any] = {
    "font.size": 8.5,
    "axes.titlesize": 9,
    "axes.labelsize": 8.5,
    "xtick.labelsize": 7.5,
    "ytick.labelsize": 7.5,
    "legend.fontsize": 7.5,
    "legend.framealpha": 0.85,
    "figure.titlesize": 9.5,
    "axes.grid": True,
    "grid.alpha": 0.3,
    "grid.linewidth": 0.5,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "lines.linewidth": 1.3,
    "lines.markersize": 4,
    "errorbar.capsize": 2,
    "savefig.bbox": "tight",
    "savefig.pad_inches": 0.03,
    "svg.hashsalt": "mgc",
    "svg.fonttype": "path",
    "pdf.fonttype": 42,
    "ps.fonttype": 42,
}

# Metadata keys that would carry a time stamp or a version string, per format.
_METADATA: dict[str, dict[str, Any]] = {
    "png": {"Software": None},
    "pdf": {"CreationDate": None, "Producer": None, "Creator": None},
    "svg": {"Date": None, "Creator": None},
    "eps": {"CreationDate": None, "Creator": None},
    "ps": {"CreationDate": None, "Creator": None},
}


def figure_format(path: str | os.PathLike[str]) -> str:
    """The format named by ``path``'s extension; an error naming the path otherwise."""
    text = os.fspath(path)
    if not isinstance(text, str) or not text.strip():
        raise InvalidArgumentError("figure path", text, "must be a file name such as fig.png")
    suffix = Path(text).suffix.lower()
    if suffix not in FORMATS:
        raise InvalidArgumentError(
            "figure path", text,
            f"the extension must be one of {', '.join(FORMATS)} (it chooses the format)")
    return FORMATS[suffix]


def check_path(path: str | os.PathLike[str], *, dpi: float | None = None) -> Path:
    """Check a figure path (and ``dpi``) before any work: the format is known and the folder
    exists. Returns the path."""
    figure_format(path)
    if dpi is not None:
        check_dpi(dpi)
    p = Path(path)
    folder = p.parent if str(p.parent) else Path(".")
    if not folder.is_dir():
        raise InvalidArgumentError("figure path", str(p), f"the folder {str(folder)!r} does not exist")
    if p.exists() and not p.is_file():
        raise InvalidArgumentError("figure path", str(p), "exists and is not a regular file")
    return p


def check_dpi(dpi: Any, field: str = "dpi") -> float:
    """``dpi`` as a float if it is a resolution mgc draws (:data:`MIN_DPI` to
    :data:`MAX_DPI`), else an :class:`InvalidArgumentError` -- before any work: ``--dpi 20000``
    is refused at once instead of dying in ``std::bad_alloc`` after the study."""
    value = check_positive(field, dpi)
    if not MIN_DPI <= value <= MAX_DPI:
        wide = WIDTHS["page"] * value
        raise InvalidArgumentError(field, dpi, f"must be from {MIN_DPI} to {MAX_DPI} dots per "
                                   "inch" + (f" (at {value:g} dpi a page-wide figure would be "
                                             f"{wide:.0f} pixels wide)" if wide < 1e15 else ""))
    return value


def color(i: int) -> str:
    """The i-th house colour (cycling)."""
    return PALETTE[i % len(PALETTE)]


#: :data:`PALETTE` and twelve more colours of Tableau's 20 that stay apart from it and from
#: each other: :func:`distinct_color` gives up to 20 series 20 different colours.
DISTINCT: tuple[str, ...] = PALETTE + ("#9467BD", "#8C564B", "#7F7F7F", "#BCBD22", "#17BECF",
                                       "#AEC7E8", "#FFBB78", "#98DF8A", "#FF9896", "#C5B0D5",
                                       "#C49C94", "#DBDB8D")


def distinct_color(i: int) -> str:
    """The i-th of :data:`DISTINCT` (the house palette first): different for i < 20, for
    figures with more series than the palette has colours (the legend must tell them apart)."""
    return DISTINCT[i % len(DISTINCT)]


def marker(i: int) -> str:
    """The i-th house marker (cycling)."""
    return MARKERS[i % len(MARKERS)]


@contextmanager
def house_style() -> Iterator[None]:
    """Apply the house rcParams (and colour cycle) inside a ``with`` block."""
    import matplotlib
    from cycler import cycler

    rc = dict(RC)
    rc["axes.prop_cycle"] = cycler(color=list(PALETTE))
    with matplotlib.rc_context(rc):
        yield


@contextmanager
def figure(path: str | os.PathLike[str] | None = None, *, width: str | float = "column",
           aspect: float = 0.72, height: float | None = None, nrows: int = 1, ncols: int = 1,
           title: str | None = None, caption: str | None = None, dpi: float | None = None,
           **subplots: Any) -> Iterator[tuple[Any, Any]]:
    """A new figure in the house style: ``with figure(...) as (fig, axes): ...``.

    ``width`` is ``"column"``, ``"page"`` or inches; the height is ``height`` inches, or
    ``aspect`` times the width of one column of axes, per row. ``title`` becomes the figure's
    title, ``caption`` small text under the axes (:func:`add_caption`); both are broken into
    lines that fit the figure's width (:func:`fit_text`), so every text lies inside the figure. With ``path`` the figure is saved (:func:`save`) when the
    block ends without an error. ``subplots`` go to :meth:`Figure.subplots` (``sharex``,
    ``squeeze``, ...). The house style applies to everything drawn inside the block.
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    if path is not None:
        check_path(path, dpi=dpi)
    w = WIDTHS.get(width) if isinstance(width, str) else check_positive("width", width)
    if w is None:
        raise InvalidArgumentError("width", width, f"must be inches or one of {', '.join(WIDTHS)}")
    if height is None:
        h = check_positive("aspect", aspect) * (w / max(1, ncols)) * max(1, nrows)
    else:
        h = check_positive("height", height)
    with house_style():
        fig = Figure(figsize=(w, h), layout="constrained")
        FigureCanvasAgg(fig)  # a renderer to measure text with
        axes = fig.subplots(nrows, ncols, **subplots)
        if title:
            fit_text(fig, title, artist=fig.suptitle(title))
        yield fig, axes
        if caption:
            add_caption(fig, caption)
        if path is not None:
            save(fig, path, dpi=dpi)


#: Font size of a caption (points), and the space kept around it (inches).
CAPTION_SIZE = 7
_CAPTION_PAD = 0.04


def _words(text: str) -> list[str]:
    """``text`` split at spaces, a mathtext span (``$...$``) kept in one piece."""
    out: list[str] = []
    for word in text.split(" "):
        if out and out[-1].replace(r"\$", "").count("$") % 2:
            out[-1] += " " + word
        else:
            out.append(word)
    return [w for w in out if w]


def fit_text(fig: Any, text: str, *, artist: Any = None, width: float | None = None,
             **props: Any) -> str:
    """``text`` broken into lines (at spaces, never inside ``$...$``) that each fit in
    ``width`` inches (default: the figure's width less a margin) when drawn with ``props``
    (or as ``artist`` draws it, which then gets the lines). Matplotlib's own ``wrap=True``
    wraps at draw time against the figure's box, so the tight box of ``savefig`` and the
    wrapped lines disagree and a caption came out cut at the left (issue 25)."""
    renderer = fig.canvas.get_renderer()
    probe = artist if artist is not None else fig.text(0, 0, "", **props)
    limit = (width if width is not None else fig.get_figwidth() - 2 * _CAPTION_PAD) * fig.dpi
    lines: list[str] = []
    for paragraph in text.split("\n"):
        line = ""
        for word in _words(paragraph):
            trial = f"{line} {word}" if line else word
            probe.set_text(trial)
            if line and probe.get_window_extent(renderer).width > limit:
                lines.append(line)
                line = word
            else:
                line = trial
        lines.append(line)
    wrapped = "\n".join(lines)
    if artist is None:
        probe.remove()
    else:
        artist.set_text(wrapped)
    return wrapped


def add_caption(fig: Any, caption: str) -> Any:
    """Put ``caption`` under the axes, inside the figure: the figure grows by the caption's
    height and the constrained layout keeps that strip free, so every text drawn lies within
    the figure's box (a saved figure needs no cropping to show it whole). Returns the text."""
    text = fig.text(0.5, 0.0, "", ha="center", va="bottom", fontsize=CAPTION_SIZE)
    fit_text(fig, caption, artist=text)
    strip = text.get_window_extent(fig.canvas.get_renderer()).height / fig.dpi + 2 * _CAPTION_PAD
    height = fig.get_figheight() + strip
    fig.set_figheight(height)
    text.set_y(_CAPTION_PAD / height)
    fig.get_layout_engine().set(rect=(0.0, strip / height, 1.0, 1.0 - strip / height))
    return text


def save(fig: Any, path: str | os.PathLike[str], *, dpi: float | None = None) -> Path:
    """Write ``fig`` to ``path`` in the format its extension names (atomically,
    deterministically); returns the path. ``dpi`` applies to raster formats."""

    fmt = figure_format(path)
    if dpi is not None:
        check_dpi(dpi)
    if fmt == "png":  # the pixels of this figure, before any is drawn

        width, height = (float(v) * (dpi or DEFAULT_DPI) for v in fig.get_size_inches())
        if max(width, height) > MAX_PIXELS_PER_SIDE:
            raise InvalidArgumentError("dpi", dpi or DEFAULT_DPI, f"the figure would be "
                                       f"{width:.0f} x {height:.0f} pixels, more than the "
                                       f"{MAX_PIXELS_PER_SIDE} a side that can be drawn")
        check_budget("dpi", dpi or DEFAULT_DPI, need=_BYTES_PER_PIXEL * width * height,
                     limit=memory_budget_bytes(), override="give a lower --dpi")
    buf = io.BytesIO()
    with house_style():
        fig.savefig(buf, format=fmt, dpi=dpi or DEFAULT_DPI, metadata=_METADATA.get(fmt))
    write_bytes_atomic(path, buf.getvalue())
    return Path(path)


def save_all(fig: Any, stem: str | os.PathLike[str], formats: Sequence[str] = ("png", "svg"),
             *, dpi: float | None = None) -> list[Path]:
    """Save ``fig`` as ``stem.png``, ``stem.svg``, ... (one file per format); returns them."""
    out = []
    for fmt in formats:
        suffix = "." + fmt.lstrip(".").lower()
        if suffix not in FORMATS:
            raise InvalidArgumentError("formats", fmt, f"must be among {', '.join(FORMATS)}")
        out.append(save(fig, Path(f"{os.fspath(stem)}{suffix}"), dpi=dpi))
    return out


def legend(ax: Any, *, outside: bool = False, **kwargs: Any) -> Any:
    """A legend that does not cover data: matplotlib's least-overlap placement, or to the
    right of the axes with ``outside=True``. Returns the legend (None without labels)."""
    handles, labels = ax.get_legend_handles_labels()
    if not handles:
        return None
    if outside:
        kwargs.setdefault("loc", "upper left")
        kwargs.setdefault("bbox_to_anchor", (1.02, 1.0))
        kwargs.setdefault("borderaxespad", 0.0)
    else:
        kwargs.setdefault("loc", "best")
    return ax.legend(handles, labels, **kwargs)


def axis_labels(ax: Any, x: str | None = None, y: str | None = None) -> None:
    """Label the axes; by the house convention each label ends with its unit in parentheses
    (or is a dimensionless ratio)."""
    if x is not None:
        ax.set_xlabel(x)
    if y is not None:
        ax.set_ylabel(y)
