"""Cost of one widget update in the kernel: the live layer against the
ipympl transport it replaced, in this process (no browser).

What is measured per update (a pointer move, a release, a slider step):

- **live layer** (splinekit.widgets today), with a page attached as
  page.js attaches (its ``view`` message; pictures acknowledged at once):
  the kernel's share only. For CurveEditor's linear curve types a drag's
  moves never reach the kernel (the page draws ``W @ P``); that row times
  the product ``W @ P`` of every layer in numpy, as a stand-in for what the
  page computes per move (in the browser it also draws the canvas:
  tests/browser/test_live_layer.py measures the whole). With a convex hull
  shown, moves do reach the kernel: that row times one ``move`` message
  (update, hull vertices and frame to the page). BlendingExplorer,
  SamplingComparison and ArcLengthExplorer are drawn by the page too: a
  move or a slider step costs the kernel its update and a frame of data
  (what is not ``W @ P``), beside the whole frame (background + moving
  artists, PNG) the kernel drew for them before. Widgets the kernel still
  draws alone send such a whole frame.
- **ipympl** (the transport before): the same widget on the canvas ipympl
  is built on (matplotlib's WebAgg core, without ipympl's widget around
  it), each update the widget's handler, then a frame as ipympl sent it:
  the moving artists blitted on the saved background and the whole canvas
  encoded as PNG (``get_diff_image`` with a full frame), at device pixel
  ratio 1 or 2 (ipympl doubled the figure's dpi on HiDPI screens).

Left out on both sides: the websocket and the browser (decode, paint).
A page->kernel message also costs the page ~14 ms (the kernel's busy and
idle replies): the live layer's drag sends none, ipympl sent one per move.
"""

from __future__ import annotations

import itertools
import types

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402

from benchmarks._harness import Case  # noqa: E402

TARGET = "<= 16.7 ms"


def _attach(live, dpr: float):
    """A page as page.js is one: it says hello with its pixel ratio and
    answers every picture at once."""
    page = live.page
    page._receive(page, {"type": "view", "dpr": dpr, "fit": 1.0}, [])
    live._page.send = lambda content, buffers=None: None
    page.observe(lambda change: page.pacer.acknowledged(), names="image_meta")
    return live


class IpymplFrames:
    """The transport before the live layer, on the same widget: every update
    ends in a whole frame pushed as PNG (blit of the moving artists on the
    saved background, then a full-frame ``get_diff_image``), as ipympl did.
    Done on matplotlib's WebAgg core canvas, the canvas ipympl's is built
    on (its ``get_diff_image`` is that canvas' own), so ipympl itself need
    not be installed; left out is only ipympl's sending of the bytes."""

    def __init__(self, live, dpr: float):
        from matplotlib.backends.backend_webagg_core import FigureCanvasWebAggCore

        self.live = live
        figure = live.figure
        figure.dpi = 100.0 * dpr
        self.canvas = FigureCanvasWebAggCore(figure)
        # a manager with no page attached: a draw pushes nothing (as ipympl's
        # with no open view)
        self.canvas.manager = types.SimpleNamespace(refresh_all=lambda: None)
        self.moving = sorted([layer.artist for layer in live._layers.values()],
                             key=lambda a: a.get_zorder())
        for artist in self.moving:
            artist.set_animated(True)
        self.canvas.draw()
        self.background = self.canvas.copy_from_bbox(figure.bbox)
        live._refresh = self.frame

    def frame(self, full: bool = False) -> bytes:
        canvas = self.canvas
        if full:
            canvas.draw()
            self.background = canvas.copy_from_bbox(canvas.figure.bbox)
        canvas.restore_region(self.background)
        renderer = canvas.get_renderer()
        for artist in self.moving:
            if artist.get_visible():
                artist.draw(renderer)
        canvas._png_is_old = True
        canvas._force_full = True
        return canvas.get_diff_image()


def _size(live, dpr=1.0):
    return f"{round(live.figure.bbox.width * dpr)}x{round(live.figure.bbox.height * dpr)} px"


def _moves(start, offsets):
    return itertools.cycle([np.asarray(start) + d for d in offsets])


def _editor_cases(dpr: float) -> list[Case]:
    from splinekit import widgets

    offsets = ([0.4, 0.3], [-0.3, 0.5], [0.2, -0.4])
    cases = []

    # 1. a drag move of a linear curve: the page computes W @ P, the kernel nothing
    live = _attach(widgets.CurveEditor(), dpr)
    scene, _, matrices = live.page_state()
    points = live.points
    cycle = _moves(points[3], offsets)
    products = list(matrices.values())

    def page_product(points=points, products=products, cycle=cycle):
        points = points.copy()
        points[3] = next(cycle)
        return [w @ points for w in products]

    old = IpymplFrames(widgets.CurveEditor(), dpr)
    old_cycle = _moves(points[3], offsets)
    cases.append(Case(
        f"CurveEditor: drag move, linear curve, DPR {dpr:g}", page_product,
        lambda old=old, c=old_cycle: old.live.move_point(3, next(c), preview=True),
        "ipympl frame", TARGET,
        f"{_size(live, dpr)}; ours: no message, no kernel work; the page's W @ P "
        f"({sum(m.size for m in matrices.values())} weights) timed in numpy"))

    # 2. a drag move that reaches the kernel: the hull is shown
    live = _attach(widgets.CurveEditor(overlays=("hull", "polygon", "construction")), dpr)
    cycle = _moves(points[3], offsets)
    page = live.page
    seq = itertools.count(1)

    def hull_move(page=page, cycle=cycle, seq=seq):
        page._receive(page, {"type": "move", "target": "points", "index": 3,
                             "xy": list(next(cycle)), "seq": next(seq)}, [])

    old = IpymplFrames(widgets.CurveEditor(overlays=("hull", "polygon", "construction")), dpr)
    old_cycle = _moves(points[3], offsets)
    cases.append(Case(
        f"CurveEditor: drag move with hull, DPR {dpr:g}", hull_move,
        lambda old=old, c=old_cycle: old.live.move_point(3, next(c), preview=True),
        "ipympl frame", TARGET, "ours: one move message (update, hull, frame to the page)"))

    # 3. the release: the kernel confirms, the page adopts its state
    live = _attach(widgets.CurveEditor(), dpr)
    cycle = _moves(points[3], offsets)
    page = live.page

    def release(page=page, cycle=cycle, seq=seq):
        page._receive(page, {"type": "release", "target": "points", "index": 3,
                             "xy": list(next(cycle)), "seq": next(seq)}, [])

    old = IpymplFrames(widgets.CurveEditor(), dpr)
    old_cycle = _moves(points[3], offsets)
    cases.append(Case(
        f"CurveEditor: release, DPR {dpr:g}", release,
        lambda old=old, c=old_cycle: old.live.move_point(3, next(c)),
        "ipympl frame", TARGET, "full quality: continuity readout, frame to the page"))

    # 4. the t slider: new W for the layers at t
    live = _attach(widgets.CurveEditor(), dpr)
    values = itertools.cycle([0.5, 2.0, 3.5, 5.0])
    old = IpymplFrames(widgets.CurveEditor(), dpr)
    old_values = itertools.cycle([0.5, 2.0, 3.5, 5.0])

    def slide(live=live, values=values):
        live.controls["t"].value = next(values)

    cases.append(Case(
        f"CurveEditor: slider 't', DPR {dpr:g}", slide,
        lambda old=old, v=old_values: setattr(old.live.controls["t"], "value", next(v)),
        "ipympl frame", TARGET, "ours: new W of the marker, tangent, skeleton"))

    # 5. a new background (view, size or a static artist changed)
    live = widgets.CurveEditor()
    old = IpymplFrames(widgets.CurveEditor(), dpr)
    cases.append(Case(
        f"CurveEditor: new background, DPR {dpr:g}",
        lambda live=live: live.painter.render(dpr), lambda old=old: old.frame(full=True),
        "ipympl full draw", "", "rare: per view, size, curve type or readout change"))
    return cases


class KernelFrames:
    """How a page-drawn widget was drawn before: every update a whole frame
    in the kernel (the background restored, the page's layers drawn by Agg
    on top, PNG)."""

    def __init__(self, live, dpr: float):
        from splinekit.widgets.background import png_bytes

        self.live, self.dpr, self.png = live, dpr, png_bytes
        self.moving = sorted((layer.artist for layer in live._layers.values()),
                             key=lambda a: a.get_zorder())
        self.saved = None
        live._refresh = self.frame

    def frame(self, full: bool = False) -> bytes:
        figure = self.live.figure
        canvas, dpi = figure.canvas, figure.dpi
        try:
            figure.dpi = self.live.painter.dpi * self.dpr
            if self.saved is None or full:
                canvas.draw()  # the page's layers are animated: left out
                self.saved = canvas.copy_from_bbox(figure.bbox)
            else:
                canvas.restore_region(self.saved)
            renderer = canvas.get_renderer()
            for artist in self.moving:
                if artist.get_visible():
                    artist.draw(renderer)
            return self.png(np.asarray(renderer.buffer_rgba()))
        finally:
            figure.dpi = dpi


#: Page-drawn widgets: (case, class, what an update is). "drag" is a move the
#: page draws itself (W @ P, no kernel work), "move" one that reaches the
#: kernel (its kernel-driven layers), else the name of a slider and values.
PAGE_DRAWN = [
    ("BlendingExplorer: drag move", "BlendingExplorer",
     lambda live: ("drag", 1, [(1.8, 3.2), (2.2, 2.6), (1.2, 3.5)])),
    ("BlendingExplorer: slider 't'", "BlendingExplorer",
     lambda live: ("t", None, [0.1, 0.4, 0.7, 0.95])),
    ("SamplingComparison: drag move", "SamplingComparison",
     lambda live: ("move", 2, [live.state["points"][2] + d for d in
                               ([0.3, 0.2], [-0.2, 0.4], [0.1, -0.3])])),
    ("SamplingComparison: slider 'time'", "SamplingComparison",
     lambda live: ("time", None, [0.1, 0.4, 0.7, 0.95])),
    ("SamplingComparison: slider 'n'", "SamplingComparison",
     lambda live: ("n", None, [8, 15, 30, 45])),
    ("ArcLengthExplorer: drag move", "ArcLengthExplorer",
     lambda live: ("move", 2, [live.state["points"][2] + d for d in
                               ([0.5, 0.4], [-0.4, 0.6], [0.3, -0.5])])),
    ("ArcLengthExplorer: slider 's'", "ArcLengthExplorer",
     lambda live: ("s", None, [2.0, 7.5, 13.0, 18.5])),
]


def _page_drawn_cases(dpr: float) -> list[Case]:
    """The widgets the page draws: the kernel's share of an update, beside
    the whole frame per update the kernel drew for them before."""
    from splinekit import widgets

    cases = []
    for name, cls, what in PAGE_DRAWN:
        live = _attach(getattr(widgets, cls)(), dpr)
        old = getattr(widgets, cls)()
        KernelFrames(old, dpr)
        control, index, values = what(live)
        cycle, old_cycle = itertools.cycle(values), itertools.cycle(values)
        page, seq = live.page, itertools.count(1)
        if control == "drag":
            _, _, matrices = live.page_state()
            products = list(matrices.values())
            points = live.state["points"]

            def ours(points=points, products=products, cycle=cycle, index=index):
                points = points.copy()
                points[index] = next(cycle)
                return [w @ points for w in products]
            notes = (f"ours: no message, no kernel work; the page's W @ P "
                     f"({sum(m.size for m in matrices.values())} weights) timed in numpy")
        elif control == "move":
            def ours(page=page, cycle=cycle, seq=seq, index=index):
                page._receive(page, {"type": "move", "target": "points", "index": index,
                                     "xy": list(next(cycle)), "seq": next(seq)}, [])
            notes = "ours: one move message (update, the kernel's layers as data, frame)"
        else:
            def ours(page=page, control=control, cycle=cycle, seq=seq):
                page._receive(page, {"type": "control", "name": control,
                                     "value": next(cycle), "seq": next(seq)}, [])
            notes = "ours: the slider's move from the page (update, frame of data)"
        if control in ("drag", "move"):
            def before(old=old, index=index, cycle=old_cycle):
                old.move_point(index, next(cycle), preview=True)
        else:
            def before(old=old, control=control, cycle=old_cycle):
                old.controls[control].value = next(cycle)
        cases.append(Case(f"{name}, page layers, DPR {dpr:g}", ours, before,
                          "kernel frame (before)", TARGET, f"{_size(live, dpr)}; {notes}"))
    return cases


def _kernel_frame_cases() -> list[Case]:
    """Widgets the kernel draws alone (a whole frame per update) or whose page
    layers the kernel computes (their vertices per update, no picture)."""
    from splinekit import widgets

    specs = [
        ("MotionCurveEditor: slider 'time'", widgets.MotionCurveEditor,
         lambda live: ("time", None, [0.1, 0.4, 0.7, 0.95])),
        ("CameraPath (3-D): slider 'time'", widgets.CameraPath,
         lambda live: ("time", None, [0.5, 1.5, 2.5, 3.5])),
    ]
    cases = []
    for name, make, what in specs:
        calls = []
        for old in (False, True):
            live = make()
            if old:
                IpymplFrames(live, 1.0)
            else:
                _attach(live, 1.0)
            control, index, values = what(live)
            cycle = itertools.cycle(values)
            if control == "move":
                def call(live=live, index=index, cycle=cycle):
                    live.move_point(index, next(cycle), preview=True)
            else:
                def call(live=live, control=control, cycle=cycle):
                    live.controls[control].value = next(cycle)
            calls.append(call)
        how = ("page layers", "ours: the kernel's vertices to the page, no picture")
        cases.append(Case(f"{name}, {how[0]}, DPR 1", calls[0], calls[1], "ipympl frame",
                          TARGET, f"{_size(live)}; {how[1]}"))
    return cases


def cases(quick: bool) -> list[Case]:
    result = _editor_cases(1.0)
    if not quick:
        result += (_editor_cases(2.0) + _page_drawn_cases(1.0) + _page_drawn_cases(2.0)
                   + _kernel_frame_cases())
    return result
