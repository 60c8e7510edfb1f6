"""Cost of one widget update in the kernel: splinekit.widgets (compute, move
the artists, blit them on the saved background) against a naive
clear-and-replot of the same figure, on an Agg canvas and on an ipympl canvas.

What is measured, per update, in this process (no browser):

- **Agg**: the event handler (a matplotlib ``motion_notify_event`` during a
  drag, or a slider's ``value`` set) including the redraw into the canvas
  buffer. The naive peer clears every axes, draws the same artists again
  with the same helpers, and calls ``canvas.draw()``.
- **ipympl**: the same on ``ipympl.backend_nbagg.Canvas`` created in the
  kernel. Its ``syncing_data_url`` is set to False, as an attached frontend
  does with its ``initialized`` message, so no extra full PNG is made per
  frame. Ours: the handler, which renders (blit on the saved background)
  and pushes the frame as a whole PNG image through ``send_binary`` (into
  the comm; without a kernel the comm is a no-op), then the frontend's
  acknowledgement is delivered the way ipympl delivers it
  (``canvas.handle_event({"type": "draw"})``). The naive peer: clear +
  replot + ``canvas.draw()``, which makes ipympl's own diff + PNG. Left
  out: the websocket round trip and the browser's decode and paint.

Both use a 100-dpi figure (device pixel ratio 1); on a HiDPI screen ipympl
doubles the dpi and the pixel work grows about fourfold.
"""

from __future__ import annotations

import itertools

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
from matplotlib.backend_bases import MouseEvent  # noqa: E402

from benchmarks._harness import Case  # noqa: E402

TARGET = "<= 16.7 ms"


def _event(live, ax, name, xy):
    px, py = ax.transData.transform(np.asarray(xy, dtype=float))
    event = MouseEvent(name, live.figure.canvas, px, py, button=1)
    live.figure.canvas.callbacks.process(name, event)


def _prepare(live, canvas):
    if canvas == "ipympl":
        live.figure.canvas.syncing_data_url = False  # as after the frontend's "initialized"
        _frontend_draw(live)  # the first frame a frontend asks for
    return live


def _frontend_draw(live):
    """What ipympl does when the frontend's "draw" message arrives."""
    live.figure.canvas.handle_event({"type": "draw"})


class NaiveReplot:
    """The naive way to redraw a widget's figure: clear every axes, plot all
    of its content again as new artists, draw the whole figure.

    It replays the figure's own artists (captured once, so it draws exactly
    the same lines, markers, collections, patches and texts, with the data
    the widget's handler just put into them) and replaces the widget's
    blitting refresh; the handler and its computation stay the same.
    """

    def __init__(self, live):
        self.live = live
        self.axes = []
        for ax in live.figure.axes:
            self.axes.append({
                "ax": ax, "artists": list(ax.lines) + list(ax.collections)
                + list(ax.patches) + list(ax.texts),
                "limits": [ax.get_xlim(), ax.get_ylim()]
                + ([ax.get_zlim()] if ax.name == "3d" else []),
                "title": ax.get_title(), "labels": (ax.get_xlabel(), ax.get_ylabel()),
                "ticks": (len(ax.get_xticks()) > 0, len(ax.get_yticks()) > 0),
                "legend": ax.get_legend() is not None,
                "view": (ax.elev, ax.azim) if ax.name == "3d" else None,
            })
        live._refresh = self.refresh
        live.figure.canvas.mpl_disconnect(live._connections[0])  # no background to save

    def refresh(self, full=False):
        for entry in self.axes:
            ax = entry["ax"]
            ax.clear()
            for artist in entry["artists"]:
                _replay(ax, artist)
            ax.set_xlim(*entry["limits"][0])
            ax.set_ylim(*entry["limits"][1])
            if entry["view"] is not None:
                ax.set_zlim(*entry["limits"][2])
                ax.view_init(*entry["view"])
            ax.set_title(entry["title"], fontsize=9)
            ax.set_xlabel(entry["labels"][0], fontsize=9)
            ax.set_ylabel(entry["labels"][1], fontsize=9)
            if not entry["ticks"][0]:
                ax.set_xticks([])
            if not entry["ticks"][1]:
                ax.set_yticks([])
            if entry["legend"]:
                ax.legend(fontsize=7, frameon=False)
        self.live.figure.canvas.draw()


def _replay(ax, artist):
    from matplotlib.collections import LineCollection, PathCollection
    from matplotlib.lines import Line2D
    from matplotlib.patches import Polygon
    from matplotlib.text import Text

    if isinstance(artist, Line2D):
        style = dict(color=artist.get_color(), linewidth=artist.get_linewidth(),
                     linestyle=artist.get_linestyle(), marker=artist.get_marker(),
                     markersize=artist.get_markersize(), alpha=artist.get_alpha(),
                     markerfacecolor=artist.get_markerfacecolor(),
                     markeredgecolor=artist.get_markeredgecolor(),
                     zorder=artist.get_zorder(), visible=artist.get_visible(),
                     label=artist.get_label())
        if hasattr(artist, "get_data_3d"):
            ax.plot(*artist.get_data_3d(), **style)
        else:
            ax.plot(*artist.get_data(), **style)
    elif isinstance(artist, PathCollection):
        values = artist.get_array()
        if values is not None:  # coloured through a colormap
            colors = dict(c=values, cmap=artist.get_cmap(), vmin=artist.norm.vmin,
                          vmax=artist.norm.vmax)
        else:
            colors = dict(c=artist.get_facecolors())
        ax.scatter(*np.asarray(artist.get_offsets()).T, s=artist.get_sizes(),
                   edgecolors=artist.get_edgecolors(), zorder=artist.get_zorder(), **colors)
    elif isinstance(artist, LineCollection):
        ax.add_collection(LineCollection(artist.get_segments(), colors=artist.get_colors(),
                                         linewidths=artist.get_linewidths(),
                                         zorder=artist.get_zorder()))
    elif isinstance(artist, Polygon):
        ax.add_patch(Polygon(artist.get_xy(), facecolor=artist.get_facecolor(),
                             edgecolor="none", visible=artist.get_visible()))
    elif isinstance(artist, Text):
        ax.text(*artist.get_position(), artist.get_text(), transform=artist.get_transform(),
                fontsize=artist.get_fontsize(), va=artist.get_va(),
                visible=artist.get_visible())


def _size(live):
    return f"{round(live.figure.bbox.width)}x{round(live.figure.bbox.height)} px"


def _drag_case(make, canvas, name, ax_of, start_targets):
    """Hold the mouse on a point and move it between a few places (preview path)."""
    cases = []
    for naive in (False, True):
        live = _prepare(make(canvas), canvas)
        if naive:
            NaiveReplot(live)
        ax = ax_of(live)
        start, targets = start_targets(live)
        _event(live, ax, "button_press_event", start)
        cycle = itertools.cycle(targets)

        def move(live=live, ax=ax, cycle=cycle, ask=canvas == "ipympl" and not naive):
            _event(live, ax, "motion_notify_event", next(cycle))
            if ask:
                _frontend_draw(live)

        cases.append(move)
    return Case(f"{name}: drag move, {canvas}", cases[0], cases[1], "clear-and-replot",
                TARGET, _size(live))


def _slider_case(make, canvas, name, control, values):
    cases = []
    for naive in (False, True):
        live = _prepare(make(canvas), canvas)
        if naive:
            NaiveReplot(live)
        cycle = itertools.cycle(values)

        def update(live=live, cycle=cycle, ask=canvas == "ipympl" and not naive):
            live.controls[control].value = next(cycle)
            if ask:
                _frontend_draw(live)

        cases.append(update)
    return Case(f"{name}: slider '{control}', {canvas}", cases[0], cases[1], "clear-and-replot",
                TARGET, _size(live))


def _png_share_case(make, name, control, values):
    """The part of one ipympl frame that is ipympl's own work: the diff
    against the last frame and its PNG encoding (the same for any way of
    drawing), measured on the frames the slider produces."""
    live = _prepare(make("ipympl"), "ipympl")
    canvas = live.figure.canvas
    cycle = itertools.cycle(values)

    def diff_and_png():
        live.controls[control].value = next(cycle)
        canvas.restore_region(live._background)
        live._draw_animated()
        canvas._png_is_old = True
        return canvas.get_diff_image()

    def render_only():
        live.controls[control].value = next(cycle)
        canvas.restore_region(live._background)
        live._draw_animated()

    return Case(f"{name}: slider '{control}', ipympl, with diff + PNG", diff_and_png,
                render_only, "without diff + PNG", "", "peer column: same frame minus "
                "ipympl's diff and PNG encoding (ratio < 1: PNG share)")


def cases(quick: bool) -> list[Case]:
    from splinekit import widgets

    canvases = ["agg"] if quick else ["agg", "ipympl"]
    result = []
    for canvas in canvases:
        result += [
            _drag_case(lambda c: widgets.CurveEditor(canvas=c), canvas,
                       "CurveEditor (lesson figure)", lambda live: live.ax,
                       lambda live: (live.points[3], [live.points[3] + d for d in
                                                      ([0.4, 0.3], [-0.3, 0.5], [0.2, -0.4])])),
            _slider_case(lambda c: widgets.CurveEditor(canvas=c), canvas, "CurveEditor", "t",
                         [0.5, 2.0, 3.5, 5.0]),
            _drag_case(lambda c: widgets.BlendingExplorer(canvas=c), canvas, "BlendingExplorer",
                       lambda live: live.axes[1],
                       lambda live: (live.state["points"][1],
                                     [(1.8, 3.2), (2.2, 2.6), (1.2, 3.5)])),
            _slider_case(lambda c: widgets.BlendingExplorer(canvas=c), canvas,
                         "BlendingExplorer", "t", [0.1, 0.4, 0.7, 0.95]),
            _drag_case(lambda c: widgets.SamplingComparison(canvas=c), canvas,
                       "SamplingComparison", lambda live: live.axes[1],
                       lambda live: (live.state["points"][2],
                                     [live.state["points"][2] + d for d in
                                      ([0.3, 0.2], [-0.2, 0.4], [0.1, -0.3])])),
            _slider_case(lambda c: widgets.SamplingComparison(canvas=c), canvas,
                         "SamplingComparison", "time", [0.1, 0.4, 0.7, 0.95]),
            _drag_case(lambda c: widgets.ArcLengthExplorer(canvas=c), canvas,
                       "ArcLengthExplorer", lambda live: live.axes[0],
                       lambda live: (live.state["points"][2],
                                     [live.state["points"][2] + d for d in
                                      ([0.5, 0.4], [-0.4, 0.6], [0.3, -0.5])])),
            _slider_case(lambda c: widgets.ArcLengthExplorer(canvas=c), canvas,
                         "ArcLengthExplorer", "s", [2.0, 7.5, 13.0, 18.5]),
            _drag_case(lambda c: widgets.MotionCurveEditor(canvas=c), canvas,
                       "MotionCurveEditor", lambda live: live.axes[0],
                       lambda live: (live.keys[0], [(0.25, 0.2), (0.35, 0.1), (0.3, 0.3)])),
            _slider_case(lambda c: widgets.MotionCurveEditor(canvas=c), canvas,
                         "MotionCurveEditor", "time", [0.1, 0.4, 0.7, 0.95]),
            _slider_case(lambda c: widgets.CameraPath(canvas=c), canvas, "CameraPath (3-D)",
                         "time", [0.5, 1.5, 2.5, 3.5]),
        ]
    if not quick:
        result.append(_png_share_case(lambda c: widgets.CurveEditor(canvas=c), "CurveEditor",
                                      "t", [0.5, 2.0, 3.5, 5.0]))
    return result
