"""mgc.plotting: formats from the file name, checks before work, deterministic files."""

from __future__ import annotations

import pytest

from mgc import plotting
from mgc.errors import InvalidArgumentError

from .report import _figures


@pytest.mark.parametrize("name, magic", [("f.png", b"\x89PNG"), ("f.pdf", b"%PDF"),
                                         ("f.svg", b"<?xml"), ("f.eps", b"%!PS")])
@pytest.mark.slow
def test_format_follows_the_extension(tmp_path, name, magic):
    with plotting.figure(tmp_path / name, title="t", caption="c") as (fig, ax):
        ax.plot([0, 1], [1, 2], label="a")
        plotting.legend(ax)
    assert (tmp_path / name).read_bytes().startswith(magic)


@pytest.mark.parametrize("bad", ["m.xyz", "noext", ""])
def test_unknown_extension_is_refused_before_any_work(tmp_path, bad):
    with pytest.raises(InvalidArgumentError, match="figure path"):
        with plotting.figure(tmp_path / bad if bad else bad):
            raise AssertionError("the block must not run")


def test_missing_folder_and_special_files_refused(tmp_path):
    with pytest.raises(InvalidArgumentError, match="does not exist"):
        plotting.check_path(tmp_path / "nope" / "f.png")
    (tmp_path / "d.png").mkdir()
    with pytest.raises(InvalidArgumentError, match="not a regular file"):
        plotting.check_path(tmp_path / "d.png")
    with pytest.raises(InvalidArgumentError, match="dpi"):
        plotting.check_path(tmp_path / "f.png", dpi=0)


def test_same_figure_same_bytes(tmp_path):
    out = []
    for i in range(2):
        with plotting.figure(tmp_path / f"a{i}.svg", title="same") as (fig, ax):
            ax.plot([0, 1, 2], [2, 0, 1], label="x")
            plotting.legend(ax, outside=True)
        out.append((tmp_path / f"a{i}.svg").read_bytes())
    assert out[0] == out[1]


def test_dpi_sets_raster_size(tmp_path):
    sizes = []
    for dpi in (50, 100):
        with plotting.figure(tmp_path / f"d{dpi}.png", dpi=dpi, width=2.0, height=1.0) as (fig, ax):
            ax.plot([0, 1], [0, 1])
        data = (tmp_path / f"d{dpi}.png").read_bytes()
        sizes.append(int.from_bytes(data[16:20], "big"))   # PNG IHDR width
    assert sizes[1] > 1.8 * sizes[0]


def test_save_all_and_no_labels_no_legend(tmp_path):
    with plotting.figure() as (fig, ax):
        ax.plot([0, 1], [0, 1])
        assert plotting.legend(ax) is None
    paths = plotting.save_all(fig, tmp_path / "both")
    assert [p.suffix for p in paths] == [".png", ".svg"] and all(p.exists() for p in paths)
    with pytest.raises(InvalidArgumentError, match="formats"):
        plotting.save_all(fig, tmp_path / "x", formats=("gif",))


# ------------------------------------------------------------------ issue 20
@pytest.mark.parametrize("dpi", [0, -1, 5, 19.9, 1201, 20000, 1e308, float("nan"), float("inf")])
def test_a_dpi_beyond_what_can_be_drawn_is_refused_before_work(tmp_path, dpi):
    """Issue 20: --dpi 20000 died in std::bad_alloc, --dpi 1 in FreeType."""
    with pytest.raises(InvalidArgumentError, match="dpi"):
        plotting.check_path(tmp_path / "f.png", dpi=dpi)


@pytest.mark.parametrize("dpi", [plotting.MIN_DPI, plotting.MAX_DPI])
def test_the_dpi_limits_are_accepted(dpi):
    assert plotting.check_dpi(dpi) == dpi


def test_a_figure_too_large_to_draw_is_refused_before_drawing(tmp_path):
    from matplotlib.figure import Figure

    fig = Figure(figsize=(100, 1))  # 120,000 pixels wide at 1200 dpi
    with pytest.raises(InvalidArgumentError, match="pixels"):
        plotting.save(fig, tmp_path / "wide.png", dpi=1200)
    assert not (tmp_path / "wide.png").exists()


LONG = ("A caption long enough to need three lines at the width of one column, with a formula "
        r"$d_{23} - z_{\min}/\alpha$ that must stay in one piece, and more words after it so "
        "that it wraps again.")


@pytest.mark.parametrize("width", ["column", "page"])
def test_titles_and_captions_are_broken_to_fit_inside_the_figure(tmp_path, width, monkeypatch):
    """Issue 25: a caption drawn with matplotlib's wrap=True under the axes came out cut at
    the left of the saved figure, and a long title ran past both edges."""
    figs = _figures.capture(monkeypatch)
    title = "A title far too long to fit on one line at the width of a single column of a page"
    with plotting.figure(tmp_path / "f.png", width=width, title=title, caption=LONG) as (fig, ax):
        ax.plot([0, 1], [0, 1])
        plotting.axis_labels(ax, "time (s)", "distance (m)")
    (saved,) = figs
    assert _figures.texts_outside(saved) == []
    caption = saved.texts[-1].get_text()
    assert caption.replace("\n", " ") == LONG
    assert all(line.count("$") % 2 == 0 for line in caption.split("\n"))  # mathtext whole
    assert (caption.count("\n") >= 2) == (width == "column")
    assert "\n" in saved.get_suptitle() or width == "page"
    # the axes stay above the caption
    saved.canvas.draw()
    r = saved.canvas.get_renderer()
    assert ax.get_tightbbox(r).y0 > saved.texts[-1].get_window_extent(r).y1


def test_fit_text_keeps_short_text_and_given_line_breaks():
    with plotting.figure() as (fig, _):
        assert plotting.fit_text(fig, "short") == "short"
        assert plotting.fit_text(fig, "two\nlines") == "two\nlines"
        assert plotting.fit_text(fig, "a b c d", width=0.01) == "a\nb\nc\nd"
