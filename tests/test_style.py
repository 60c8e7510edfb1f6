"""The projector style: larger fonts, lines and markers relative to the
figure (same pixels), colour-blind-safe colours, for the plot helpers'
figures and every widget; a bad style name is a clear error."""

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib import colors as mcolors  # noqa: E402
from matplotlib.collections import Collection  # noqa: E402
from matplotlib.lines import Line2D  # noqa: E402
from matplotlib.patches import Patch  # noqa: E402
from matplotlib.text import Text  # noqa: E402

import splinekit as sk  # noqa: E402
from splinekit import plot, style, widgets  # noqa: E402
from splinekit.widgets.layers import style_of  # noqa: E402
from tests.helpers.fakepage import FakePage  # noqa: E402
from tests.helpers.widgets import WIDGET_CLASSES  # noqa: E402

POINTS = np.array([[0.0, 0.0], [1.0, 2.0], [3.0, 2.5], [4.0, 0.5], [6.0, 1.0]])
SAFE = {mcolors.to_hex(c) for c in style.OKABE_ITO}

def _hue(rgba) -> str | None:
    """The colour as hex, or None for a grey (black, white, greys) or an
    invisible one: only colours with a hue must come from the safe set."""
    r, g, b, a = mcolors.to_rgba(rgba)
    if a == 0 or max(r, g, b) - min(r, g, b) < 1e-6:
        return None
    return mcolors.to_hex((r, g, b))


def _colours(figure) -> set[str]:
    """Every colour with a hue that the figure's artists draw with."""
    found = set()
    for artist in figure.findobj():
        values = []
        if isinstance(artist, Line2D):  # what it draws: its line, its markers
            if artist.get_linestyle() not in ("None", "none", "", " "):
                values.append(artist.get_color())
            if artist.get_marker() not in ("None", "none", "", " ", None):
                values += [artist.get_markerfacecolor(), artist.get_markeredgecolor()]
        elif isinstance(artist, Collection):
            if len(artist.get_paths()) == 0 or len(artist.get_offsets()) == 0:
                continue  # draws nothing (an empty scatter still has a default colour)
            artist.update_scalarmappable()  # colours from a colormap, as a draw makes them
            values = [*artist.get_facecolors(), *artist.get_edgecolors()]
        elif isinstance(artist, Patch) and artist.axes is not None and artist is not \
                artist.axes.patch:
            values = [artist.get_facecolor(), artist.get_edgecolor()]
        elif isinstance(artist, Text):
            values = [artist.get_color()]
        for value in values:
            if isinstance(value, str) and value in ("none", "None", "auto"):
                continue
            hue = _hue(value)
            if hue is not None:
                found.add(hue)
    return found


def _text_px(figure, text) -> float:
    return text.get_fontsize() * figure.dpi / 72


def _tick_label_px(figure, ax) -> float:
    return _text_px(figure, ax.xaxis.get_major_ticks()[0].label1)


def _label_px(figure, ax) -> float:
    """A tick label's size in pixels, or the title's where the axes has no ticks."""
    if ax.get_xticks().size:
        return _tick_label_px(figure, ax)
    return _text_px(figure, ax.title)


# -- the names ----------------------------------------------------------------------


def test_a_bad_style_name_is_a_clear_error():
    with pytest.raises(ValueError, match=r"style must be one of 'default', 'projector'; "
                                         r"got 'beamer'"):
        style.check_style("beamer")
    with pytest.raises(TypeError, match="style must be a string"):
        style.check_style(1.5)
    with pytest.raises(ValueError, match="style must be one of"):
        plot.subplots(style="Projector")
    for cls in WIDGET_CLASSES:
        with pytest.raises(ValueError, match="style must be one of"):
            cls(style="big")
    assert style.check_style(None) == "default"


def test_colours_translate_only_in_the_projector_style():
    assert style.color("tab:red") == "tab:red"
    assert style.color("tab:red", "projector") == "#D55E00"  # vermillion
    assert style.color("C0", "projector") == "#0072B2"
    assert style.color("0.55", "projector") == "0.55"  # greys stay
    assert style.color("black", "projector") == "black"
    assert style.color((0.1, 0.2, 0.3), "projector") == (0.1, 0.2, 0.3)
    # the safe set: eight distinct colours
    assert len(SAFE) == 8


# -- splinekit.plot figures -----------------------------------------------------------


def _plot_figure(name):
    fig, ax = plot.subplots(figsize=(6.0, 3.0), style=name)
    curve = sk.CatmullRom(POINTS)
    drawn = {
        "curve": plot.curve(ax, curve),
        "polygon": plot.control_polygon(ax, POINTS),
        "tangents": plot.tangents(ax, curve, [1.5]),
        "ticks": plot.sample_ticks(ax, curve, [0.5, 2.5]),
        "plain": ax.plot([0, 6], [3, 3])[0],  # no colour given: the axes' cycle
    }
    ax.set_xlabel("x")
    fig.canvas.draw()
    return fig, ax, drawn


def test_a_projector_plot_has_the_same_pixels_and_larger_points():
    default, d_ax, d_drawn = _plot_figure("default")
    projector, p_ax, p_drawn = _plot_figure("projector")
    try:
        assert tuple(projector.bbox.size) == pytest.approx(tuple(default.bbox.size))
        assert projector.dpi == pytest.approx(1.5 * default.dpi)
        # fonts, line widths and markers in pixels: 1.5 times
        assert _tick_label_px(projector, p_ax) == pytest.approx(1.5 * _tick_label_px(default,
                                                                                     d_ax))
        assert _text_px(projector, p_ax.xaxis.label) > _text_px(default, d_ax.xaxis.label)
        for name in ("curve", "polygon"):
            d_line, p_line = d_drawn[name].artists[0], p_drawn[name].artists[0]
            assert p_line.get_linewidth() * projector.dpi == pytest.approx(
                1.5 * d_line.get_linewidth() * default.dpi)
        p_marker = p_drawn["polygon"].line.get_markersize() * projector.dpi
        assert p_marker == pytest.approx(1.5 * d_drawn["polygon"].line.get_markersize()
                                         * default.dpi)
        # what Agg drew: the tick labels are taller in pixels
        renderer = projector.canvas.get_renderer()
        p_height = p_ax.xaxis.get_ticklabels()[0].get_window_extent(renderer).height
        d_height = d_ax.xaxis.get_ticklabels()[0].get_window_extent(
            default.canvas.get_renderer()).height
        assert p_height > 1.3 * d_height
    finally:
        plt.close(default)
        plt.close(projector)


def test_a_projector_plot_draws_in_the_safe_colours():
    default, _, d_drawn = _plot_figure("default")
    projector, _, p_drawn = _plot_figure("projector")
    try:
        assert _colours(projector) <= SAFE
        assert not _colours(default) <= SAFE  # the tableau colours, as before
        assert mcolors.to_hex(p_drawn["tangents"].segments.get_colors()[0]) == "#d55e00"
        assert mcolors.to_hex(p_drawn["plain"].get_color()) == "#0072b2"
        assert mcolors.to_hex(d_drawn["plain"].get_color()) == "#1f77b4"  # tab:blue, as before
    finally:
        plt.close(default)
        plt.close(projector)


def test_projector_basis_and_blending_functions_are_safe_colours():
    fig, (left, right) = plot.subplots(1, 2, figsize=(8, 3), style="projector")
    try:
        plot.bspline_basis_functions(left, sk.BSpline(np.arange(16.0).reshape(8, 2)))
        plot.blending_functions(right, sk.M_B, 0.4)
        assert _colours(fig) <= SAFE
        assert len({mcolors.to_hex(line.get_color()) for line in left.lines[:8]}) == 8
    finally:
        plt.close(fig)


# -- widgets --------------------------------------------------------------------------------


@pytest.mark.parametrize("cls", WIDGET_CLASSES, ids=lambda c: c.__name__)
def test_every_widget_takes_the_projector_style(cls):
    default, projector = cls(), cls(style="projector")
    try:
        assert projector.style == "projector" and default.style == "default"
        assert tuple(projector.figure.bbox.size) == pytest.approx(
            tuple(default.figure.bbox.size))  # the same pixels in the page
        ax_d, ax_p = default.figure.axes[0], projector.figure.axes[0]
        assert _label_px(projector.figure, ax_p) == pytest.approx(
            1.5 * _label_px(default.figure, ax_d))
        # colours: only safe ones with a hue; the page layers take them along
        assert _colours(projector.figure) <= SAFE
        for layer in projector._layers.values():
            drawn = style_of(layer.artist)
            for rgba in (drawn.get("color"), (drawn.get("marker") or {}).get("face"),
                         (drawn.get("marker") or {}).get("edge")):
                if rgba is not None and _hue(rgba) is not None:
                    assert _hue(rgba) in SAFE, (layer.id, rgba)
        # the page draws lines and markers 1.5 times wider: more pixels per point
        FakePage(default)
        FakePage(projector)
        assert projector.page.image_meta["pixels_per_point"] == pytest.approx(
            1.5 * default.page.image_meta["pixels_per_point"])
        # everything inside the figure (margins made for the larger labels)
        renderer = projector.figure.canvas.get_renderer()
        for ax in projector.figure.axes:
            outer = ax.get_tightbbox(renderer)
            assert outer.x0 >= 0 and outer.y0 >= 0
            assert outer.x1 <= projector.figure.bbox.width
            assert outer.y1 <= projector.figure.bbox.height
        # and it works as before: the static picture, a new state
        assert projector.to_png().startswith(b"\x89PNG")
    finally:
        default.close()
        projector.close()


def test_a_projector_editor_drags_as_the_default_one():
    default, live = widgets.CurveEditor(), widgets.CurveEditor(style="projector")
    try:
        page = FakePage(live)
        page.say({"type": "press", "target": "points", "index": 3})
        page.say({"type": "release", "target": "points", "index": 3, "xy": [5.5, 3.0]})
        np.testing.assert_array_equal(live.points[3], (5.5, 3.0))
        assert live.message == ""
        # the pick radius is in points too: the page (at device pixel ratio 1)
        # picks a point 17 px off only here
        FakePage(default)
        for editor, picks in ((default, False), (live, True)):
            page = editor.page
            radius = page.scene["pick_radius"] * page.image_meta["pixels_per_point"]
            assert (radius >= 17) is picks, radius
    finally:
        default.close()
        live.close()


def test_a_projector_figure_shows_as_a_picture_of_the_same_size(monkeypatch):
    import io

    import IPython.display
    from PIL import Image

    from splinekit import notebook

    shown = []
    monkeypatch.setattr(IPython.display, "display", lambda image: shown.append(image.data))
    for name in ("default", "projector"):
        fig, ax = plot.subplots(figsize=(6.0, 3.0), style=name)
        plot.curve(ax, sk.CatmullRom(POINTS))
        notebook.static(fig)
    default, projector = (Image.open(io.BytesIO(data)) for data in shown)
    # the figure's own dpi: about the same pixels (the tight crop around the
    # larger labels differs a little), not two thirds of them as at 100 dpi
    for a, b in zip(default.size, projector.size, strict=True):
        assert 0.9 <= b / a <= 1.12, (default.size, projector.size)
