"""splinekit.widgets driven without a browser: slider values, pointer input
in data coordinates, a seeded random-move fuzz, and the static image."""

import matplotlib

matplotlib.use("Agg")

import base64  # noqa: E402
import io  # noqa: E402
import json  # noqa: E402
import pathlib  # noqa: E402
import re  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from PIL import Image  # noqa: E402

import splinekit as sk  # noqa: E402
from splinekit import widgets  # noqa: E402
from splinekit.widgets.pointer import PICK_RADIUS  # noqa: E402
from tests.helpers.fakepage import FakePage, pictures_without_layers, pixels  # noqa: E402
from tests.helpers.widgets import WIDGET_CLASSES  # noqa: E402

# -- driving a figure like the page does ---------------------------------------


def held(ax, xy):
    """``xy`` held inside the limits of ``ax``, as the page holds a drag."""
    (x0, x1), (y0, y1) = sorted(ax.get_xlim()), sorted(ax.get_ylim())
    return np.array([min(max(xy[0], x0), x1), min(max(xy[1], y0), y1)])


def pick(live, ax, xy):
    """The draggable point of ``ax`` a press at data point ``xy`` picks, as
    the page picks: the nearest within the pick radius (in points), or None."""
    radius = PICK_RADIUS * live.figure.dpi / 72.0
    best = None
    for name, target_ax, points in live._targets():
        if target_ax is not ax or len(points) == 0:
            continue
        pixels = ax.transData.transform(np.asarray(points, dtype=float))
        distance = np.linalg.norm(pixels - ax.transData.transform(xy), axis=1)
        index = int(np.argmin(distance))
        if distance[index] <= radius and (best is None or distance[index] < best[0]):
            best = (distance[index], name, index, points[index])
    return None if best is None else best[1:]


def drag(live, ax, start, path):
    """A drag as the page makes one, in data coordinates of ``ax``: a press
    at ``start`` picks a point (or nothing), which follows ``path`` and is
    let go at its end."""
    picked = pick(live, ax, np.asarray(start, dtype=float))
    if picked is None:
        return
    name, index, where = picked
    live.pointer.press(name, index)
    for xy in path:
        live.pointer.move(name, index, held(ax, xy))
    live.pointer.release(name, index, held(ax, path[-1]) if len(path) else where)


def line_xy(line):
    x, y = line.get_data()
    return np.column_stack([np.asarray(x, float), np.asarray(y, float)])


def assert_drawable(live):
    png = live.to_png()
    image = Image.open(io.BytesIO(png))
    width, height = image.size
    assert (width, height) == tuple(round(v) for v in live.figure.bbox.size)
    # and the blit path still works
    live._refresh()


def random_points_in(ax, rng, count):
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    return np.column_stack([rng.uniform(x0, x1, count), rng.uniform(y0, y1, count)])


# -- CurveEditor ------------------------------------------------------------------



def test_curve_editor_defaults(editor):
    assert editor.widget is editor.page  # one widget: controls, message, figure
    assert editor.figure is editor.ax.figure
    assert editor.state["kind"] == "catmull-rom"
    np.testing.assert_allclose(line_xy(editor.polygon.line), editor.points)
    assert editor.message == ""
    assert "C¹" in editor.text.get_text()


def test_curve_editor_drag_moves_point_curve_and_sliders(editor):
    ax = editor.ax
    start = editor.points[2]
    target = np.array([5.0, 5.5])
    drag(editor, ax, start, [start + 0.3, (start + target) / 2, target])
    moved = editor.points[2]
    np.testing.assert_array_equal(moved, target)
    np.testing.assert_allclose(line_xy(editor.polygon.line)[2], moved)
    # Catmull-Rom interpolates: the curve line passes through the moved point
    curve_line = line_xy(editor.curve.line)
    assert np.min(np.linalg.norm(curve_line - moved, axis=1)) < 1e-12
    assert editor.state["selected"] == 2
    assert editor.controls["selected"].value == 2
    # the x / y sliders hold the point's coordinates, and the page gets them
    # with the .2f readout format
    for axis, name in enumerate("xy"):
        control = editor.controls[name]
        assert control.value == moved[axis]
        assert editor.page.values[name] == moved[axis]
        assert f"{control.value:.2f}" == f"{moved[axis]:.2f}"
    spec = {c["name"]: c for c in editor.page.controls}
    assert spec["x"]["format"] == ".2f" and spec["x"]["step"] == 0.01
    np.testing.assert_allclose(line_xy(editor.selected)[0], moved)


def test_curve_editor_slider_fallback_moves_selected_point(editor):
    editor.controls["selected"].value = 4
    editor.controls["x"].value = 7.25
    editor.controls["y"].value = 3.5
    np.testing.assert_allclose(editor.points[4], (7.25, 3.5))
    np.testing.assert_allclose(line_xy(editor.polygon.line)[4], (7.25, 3.5))


@pytest.mark.parametrize("kind", list(widgets.CURVE_KINDS))
def test_curve_editor_every_kind_draws_its_curve(editor, kind):
    editor.controls["kind"].value = kind
    assert editor.message == ""
    expected = sk.make_curve(kind, editor.points)
    t = sk.plot.curve_samples(expected, editor.curve.per_segment)
    np.testing.assert_allclose(line_xy(editor.curve.line), expected(t), atol=1e-12)
    start, end = expected.domain
    assert (editor.controls["t"].min, editor.controls["t"].max) == (start, end)
    np.testing.assert_allclose(line_xy(editor.marker)[0], expected(editor.state["t"]))


def test_curve_editor_t_slider_moves_marker_and_tangent(editor):
    editor.controls["t"].value = 1.25
    curve = editor.current_curve
    np.testing.assert_allclose(line_xy(editor.marker)[0], curve(1.25))
    segment = np.array(editor.tangent.segments.get_segments())[0]
    np.testing.assert_allclose(segment[1] - segment[0], curve(1.25, derivative=1) / 3)


def test_curve_editor_bezier_spline_skeleton_uses_piece(editor):
    editor.set_kind("bezier-spline")
    editor.controls["t"].value = 1.5  # second piece, local 0.5
    piece = editor.points[3:7]
    np.testing.assert_allclose(line_xy(editor.skeleton.point)[0], sk.Bezier(piece)(0.5))
    assert editor.skeleton.levels[0].get_visible()


def test_curve_editor_kochanek_bartels_sliders(editor):
    editor.set_kind("kochanek-bartels")
    assert not editor.controls["tension"].disabled
    editor.controls["tension"].value = 0.5
    expected = sk.KochanekBartels(editor.points, tension=0.5)
    t = sk.plot.curve_samples(expected, editor.curve.per_segment)
    np.testing.assert_allclose(line_xy(editor.curve.line), expected(t), atol=1e-12)
    editor.set_kind("natural")
    assert editor.controls["tension"].disabled


def test_curve_editor_overlays_toggle_visibility(editor):
    editor.controls["overlays"].value = ("hull",)
    assert editor.hull.patch.get_visible()
    assert not editor.polygon.line.get_visible()
    assert not editor.text.get_visible()


def test_curve_editor_bad_move_keeps_last_good_state(editor):
    before_points = editor.points
    before_line = line_xy(editor.curve.line)
    assert editor.move_point(1, (np.nan, 2.0)) is False
    assert "finite" in editor.message
    np.testing.assert_array_equal(editor.points, before_points)
    np.testing.assert_array_equal(line_xy(editor.curve.line), before_line)
    assert editor.move_point(99, (1.0, 2.0)) is False
    assert "0..6" in editor.message
    # the next good move clears the message
    assert editor.move_point(1, (1.0, 2.0)) is True
    assert editor.message == ""


def test_curve_editor_refused_kind_reverts_dropdown():
    live = widgets.CurveEditor(points=[[0, 0], [1, 1], [2, 0], [3, 1], [4, 0]])
    live.controls["kind"].value = "bezier-spline"  # needs 3k+1 points
    assert "3k+1" in live.message
    assert live.state["kind"] == "catmull-rom"
    assert live.controls["kind"].value == "catmull-rom"
    expected = sk.CatmullRom(live.points)
    t = sk.plot.curve_samples(expected, live.curve.per_segment)
    np.testing.assert_allclose(line_xy(live.curve.line), expected(t))
    live.close()


def test_curve_editor_callback_error_becomes_a_message(editor, monkeypatch):
    def broken(state, preview):
        raise RuntimeError("boom")

    before = editor.points
    monkeypatch.setattr(editor, "_compute", broken)
    drag(editor, editor.ax, before[3], [before[3] + 0.5])  # must not raise
    assert editor.message == "RuntimeError: boom"
    np.testing.assert_array_equal(editor.points, before)


def test_curve_editor_move_outside_view_widens_limits(editor):
    assert editor.move_point(0, (-20.0, 30.0))
    x0, x1 = editor.ax.get_xlim()
    y0, y1 = editor.ax.get_ylim()
    assert x0 < -20 < x1 and y0 < 30 < y1
    assert editor.controls["x"].min <= -20


def test_curve_editor_arguments_are_checked():
    with pytest.raises(ValueError, match="kind"):
        widgets.CurveEditor(kind="spiral")
    with pytest.raises(ValueError, match="overlays"):
        widgets.CurveEditor(overlays=("sparkles",))
    with pytest.raises(ValueError, match="coordinates"):
        widgets.CurveEditor(points=np.zeros((5, 3)))


def test_curve_editor_fuzz():
    rng = np.random.default_rng(5)
    live = widgets.CurveEditor()
    ax = live.ax
    kinds = list(widgets.CURVE_KINDS)
    for step in range(120):
        choice = rng.integers(6)
        if choice < 3:  # a drag from a control point
            start = live.points[rng.integers(len(live.points))]
            drag(live, ax, start, random_points_in(ax, rng, int(rng.integers(1, 4))))
        elif choice == 3:
            live.controls["kind"].value = kinds[rng.integers(len(kinds))]
        elif choice == 4:
            name = ["t", "tension", "continuity", "bias", "x", "y"][rng.integers(6)]
            control = live.controls[name]
            control.value = float(rng.uniform(control.min, control.max))
        else:  # presses and moves anywhere, including far from every point
            xy = random_points_in(ax, rng, 2)
            drag(live, ax, xy[0], xy[1:])
        assert live.message == "", (step, live.message)
    assert np.all(np.isfinite(line_xy(live.curve.line)))
    assert_drawable(live)
    live.close()


# -- BlendingExplorer ---------------------------------------------------------



def test_blending_explorer_t_slider(explorer):
    explorer.controls["t"].value = 0.8
    weights = sk.blending(sk.M_B, 0.8)
    np.testing.assert_allclose(explorer.blending.dots.get_offsets()[:, 1], weights)
    point = weights @ explorer.state["points"]
    np.testing.assert_allclose(line_xy(explorer.point)[0], point)
    np.testing.assert_allclose(point, sk.Bezier(explorer.state["points"])(0.8))
    np.testing.assert_allclose(explorer.weights_at_t, weights)


@pytest.mark.parametrize("basis", ["M_I", "M_S", "M_CR"])
def test_blending_explorer_bases(explorer, basis):
    explorer.controls["basis"].value = basis
    M = widgets.blending_explorer.BASES[basis][1]
    grid = explorer.blending.samples
    np.testing.assert_allclose(explorer.blending.lines[2].get_ydata(), sk.blending(M, grid)[:, 2])
    segment = line_xy(explorer.segment)
    np.testing.assert_allclose(segment[0], sk.blending(M, 0.0) @ explorer.state["points"])


def test_hermite_on_bezier_handles_draws_the_same_segment(explorer):
    bezier = line_xy(explorer.segment)
    explorer.controls["basis"].value = "M_H"
    np.testing.assert_allclose(line_xy(explorer.segment), bezier, atol=1e-12)
    labels = [label.get_text() for label in explorer.labels]
    assert labels == ["p0", "m0", "m1", "p1"]


def test_blending_explorer_drag_a_point(explorer):
    ax = explorer.axes[1]
    start = explorer.state["points"][1]
    drag(explorer, ax, start, [(2.0, 4.0)])
    moved = explorer.state["points"][1]
    np.testing.assert_allclose(moved, (2.0, 4.0))
    np.testing.assert_allclose(explorer.weights.get_offsets()[1], moved)


def test_blending_explorer_bad_input_is_a_message(explorer):
    before = explorer.curve_point
    assert explorer.set_t(1.5) is False
    assert "[0, 1]" in explorer.message
    np.testing.assert_allclose(explorer.curve_point, before)
    assert explorer.move_point(7, (0, 0)) is False


def test_blending_explorer_custom_basis():
    live = widgets.BlendingExplorer(basis="mine", bases={"mine": np.eye(4)}, t=0.5)
    np.testing.assert_allclose(live.weights_at_t, [1, 0.5, 0.25, 0.125])
    with pytest.raises(ValueError, match="4x4"):
        widgets.BlendingExplorer(bases={"bad": np.eye(3)})
    live.close()


def test_blending_explorer_fuzz():
    rng = np.random.default_rng(11)
    live = widgets.BlendingExplorer()
    ax = live.axes[1]
    for _ in range(110):
        choice = rng.integers(4)
        if choice < 2:
            start = live.state["points"][rng.integers(4)]
            drag(live, ax, start, random_points_in(ax, rng, 2))
        elif choice == 2:
            live.controls["t"].value = float(rng.uniform(0, 1))
        else:
            live.controls["basis"].value = list(widgets.blending_explorer.BASES)[rng.integers(5)]
        assert live.message == ""
    assert_drawable(live)
    live.close()


# -- the displayed widget and its static image ------------------------------------


def test_display_bundle_carries_a_png_of_the_current_state(editor):
    editor.move_point(0, (1.0, 1.5))
    bundle = editor._repr_mimebundle_()
    assert "application/vnd.jupyter.widget-view+json" in bundle
    png = base64.b64decode(bundle["image/png"])
    image = Image.open(io.BytesIO(png))
    assert image.size == (640, 369)  # the default points: see the next test
    assert png == editor.to_png()  # the whole figure, moving artists included
    # the live figure in the page is splinekit's own widget, no second picture
    view = editor.widget
    assert view is editor.page and isinstance(view, widgets.page.PageCanvas)
    assert set(bundle) == {"text/plain", "application/vnd.jupyter.widget-view+json",
                           "image/png"}
    editor.move_point(0, (1.0, 2.0))  # the next bundle shows the new state
    assert base64.b64decode(editor._repr_mimebundle_()["image/png"]) != png


def test_curve_editor_figure_height_follows_its_points():
    """Equal aspect: the figure is as high as the points need (with room to
    drag up and down), between 280 and 440 px; no wide empty bands."""
    flat = np.array([[0.0, 0.0], [2.0, 1.6], [4.5, 0.8], [5.5, 2.4], [8.0, 2.0]])  # lesson 01
    tall = np.array([[0.0, 0.0], [1.0, 5.0], [0.0, 10.0]])
    sizes = {}
    for name, points in (("flat", flat), ("default", None), ("tall", tall)):
        live = widgets.CurveEditor(points=points)
        sizes[name] = live.figure.canvas.get_width_height()
        (x0, x1), (y0, y1) = live.ax.get_xlim(), live.ax.get_ylim()
        points = live.points
        # the axes show the points with at most their own height of room above and below
        assert y1 - y0 <= 3 * np.ptp(points[:, 1]) or sizes[name][1] == 280
        assert x0 < points[:, 0].min() and points[:, 0].max() < x1
        assert y0 < points[:, 1].min() and points[:, 1].max() < y1
        live.close()
    assert sizes["flat"] == (640, 280) and sizes["tall"] == (640, 440)
    assert 280 < sizes["default"][1] < 440


def test_background_and_page_layers_make_the_whole_picture(editor):
    """The background holds every static artist and none of the moving ones:
    it is exactly the full picture with the page's layers left out."""
    editor.move_point(3, (6.0, 4.0))
    background, without, whole = pictures_without_layers(editor)
    np.testing.assert_array_equal(background, without)
    assert not np.array_equal(whole, without)  # they do draw



def test_the_page_holds_the_state_before_it_says_hello(editor):
    """At creation the model holds scene, update, W and a picture at device
    pixel ratio 1 (a page opened later, or a saved state, finds them); a
    page that tells its ratio gets a picture at that ratio."""
    canvas = editor.page
    assert not canvas.attached
    assert {layer["id"] for layer in canvas.scene["layers"]} >= {"curve", "polygon", "hull"}
    meta = canvas.image_meta
    assert (meta["width"], meta["height"]) == (640, 369) and meta["scale"] == 1.0
    assert Image.open(io.BytesIO(canvas.image)).size == (640, 369)
    assert canvas.weights and canvas.weights_index["layers"]["curve"][2] == len(editor.points)
    editor.move_point(3, (6.0, 4.0))
    np.testing.assert_array_equal(canvas.update["points"]["points"], editor.points)
    np.testing.assert_array_equal(canvas.points["points"], editor.points)
    page = FakePage(editor, dpr=2.0)
    assert len(page.images) == 1 and canvas.attached
    meta = canvas.image_meta
    assert (meta["width"], meta["height"]) == (1280, 738)  # device pixel ratio 2
    assert Image.open(io.BytesIO(canvas.image)).size == (1280, 738)
    assert meta["pixels_per_point"] == pytest.approx(200 / 72)
    assert {layer["id"] for layer in canvas.scene["layers"]} >= {"curve", "polygon", "hull"}
    np.testing.assert_array_equal(canvas.update["points"]["points"], editor.points)
    assert canvas.weights_index["layers"]["curve"][2] == len(editor.points)


def test_a_drag_in_the_page_costs_the_kernel_no_picture(editor):
    """While the page drags a point of a linear curve, the background stays;
    the kernel answers every message, and the release's answer carries the
    kernel's points, which the page then shows."""
    page = FakePage(editor)
    page.ack_image()
    pictures = len(page.images)
    page.say({"type": "press", "target": "points", "index": 3})
    for k in range(5):
        page.say({"type": "move", "target": "points", "index": 3, "xy": [6.0 + 0.1 * k, 4.0]})
    seq = page.say({"type": "release", "target": "points", "index": 3, "xy": [6.5, 4.2]})
    assert len(page.images) == pictures  # view, size and statics unchanged: no new picture
    assert page.acks == list(range(1, seq + 1))
    update = editor.page.update
    assert update["seq"] == seq
    assert update["points"]["points"][3] == [6.5, 4.2]
    np.testing.assert_array_equal(editor.points[3], (6.5, 4.2))
    assert update["selected"]["points"] == 3


class NewBackgrounds(widgets.live.LiveFigure):
    """A widget whose every update is a new background: its title, a static
    artist, shows the slider's ``t``."""

    def __init__(self):
        super().__init__(figsize=(4.0, 3.0))
        self.ax = self.figure.add_axes((0.1, 0.1, 0.85, 0.8))
        self._bind("t", widgets.controls.slider("t", 0.3, 0.0, 1.0, 0.01))
        self._start({"t": 0.3})

    def set_t(self, t):
        return self._apply(t=t)

    def _compute(self, state, preview):
        t = float(state["t"])
        if not 0 <= t <= 1:
            raise ValueError(f"t must lie in [0, 1], got {t:g}")
        return {"t": t}

    def _show(self, computed):
        self._set_static(self.ax.title, f"t = {computed['t']:.2f}")


def test_pictures_are_paced_by_the_page():
    """Each update is a new picture; at most FramePacer.IN_FLIGHT are
    unanswered, changes meanwhile go as one picture (the newest state) when
    an answer comes."""
    live = NewBackgrounds()
    page = FakePage(live)
    pacer = live.page.pacer
    # the page found the picture the model held: none sent for its view
    assert len(page.images) == 0 and live.page.image_meta["version"] == 1
    for k in range(5):
        live.set_t(0.1 + 0.1 * k)
    assert len(page.images) == pacer.IN_FLIGHT and pacer.stale
    page.ack_image()
    assert len(page.images) == pacer.IN_FLIGHT + 1 and not pacer.stale
    newest = pixels(live.page.image)
    for _ in range(3):
        page.ack_image()
    assert len(page.images) == pacer.IN_FLIGHT + 1  # nothing new to send
    # ... and that last picture is the last state's
    assert live.ax.get_title() == "t = 0.50"
    np.testing.assert_array_equal(newest, pixels(live.painter.render(1.0).png))
    live.close()


def test_pictures_to_a_page_that_went_away_are_not_waited_for():
    live = NewBackgrounds()
    page = FakePage(live)
    for k in range(4):
        live.set_t(0.1 + 0.1 * k)
    sent = len(page.images)
    assert live.page.pacer.stale  # waits for answers
    page.say({"type": "view", "dpr": 1.0, "fit": 1.0})  # a reloaded page says hello
    assert len(page.images) == sent + 1
    for k in range(4):
        live.set_t(0.5 + 0.1 * k)
    sent = len(page.images)
    live.page.pacer.sent_at -= live.page.pacer.TIMEOUT + 1  # no answer for that long
    live.set_t(0.95)
    assert len(page.images) == sent + 1
    live.close()


@pytest.mark.parametrize("make", [NewBackgrounds, widgets.BlendingExplorer],
                         ids=["new title", "new basis"])
def test_a_failing_picture_is_a_message_not_a_loop(monkeypatch, make):
    """A picture that cannot be drawn: the new background of a static title,
    or of BlendingExplorer's blending functions of another basis."""
    live = make()
    page = FakePage(live)
    page.ack_image()

    def broken(scale):
        raise RuntimeError("renderer gone")

    monkeypatch.setattr(live.painter, "render", broken)
    if make is NewBackgrounds:
        live.set_t(0.6)
    else:
        live.controls["basis"].value = "M_S"
    assert "renderer gone" in live.message
    sent = len(page.images)
    for _ in range(5):  # the page's answers do not start the failing picture again
        page.say({"type": "image-ack", "version": 0})
    assert len(page.images) == sent and not live.page.pacer.stale
    live.close()


def test_controls_follow_a_drag_at_most_every_interval(editor):
    pointer, control = editor.pointer, editor.controls["x"]
    editor._sync.INTERVAL = 60.0  # so that this test does not depend on its speed
    start = editor.points[3]
    pointer.press("points", 3)  # picks point 3: x shows it
    picked = control.value
    assert picked == start[0]
    pointer.move("points", 3, start + (0.5, 0.0))  # within the interval
    assert control.value == picked
    assert editor.points[3, 0] == start[0] + 0.5
    editor._sync.synced_at -= editor._sync.INTERVAL  # the interval has passed
    pointer.move("points", 3, start + (1.0, 0.0))
    assert control.value == editor.points[3, 0]
    pointer.move("points", 3, start + (1.5, 0.0))  # within the next one
    assert control.value != editor.points[3, 0]
    assert editor.page.values["x"] == control.value  # the page shows what x shows
    pointer.release("points", 3, start + (1.5, 0.0))  # release: final values
    assert control.value == editor.points[3, 0] == editor.page.values["x"]


def test_the_page_is_an_anywidget_with_one_es_module(editor):
    import anywidget

    canvas = editor.page
    assert isinstance(canvas, anywidget.AnyWidget)
    assert "export default" in canvas._esm and "import " not in canvas._esm  # no dependencies
    assert editor.widget is canvas
    bundle = editor.widget._repr_mimebundle_()
    assert bundle["image/png"]
    start = editor.points[5]
    drag(editor, editor.ax, start, [(8.0, 4.0)])
    np.testing.assert_allclose(editor.points[5], (8.0, 4.0))


# -- SamplingComparison ---------------------------------------------------------



def test_sampling_comparison_three_strategies(comparison):
    curve = sk.make_curve("catmull-rom", comparison.state["points"])
    n = comparison.state["n"]
    uniform, by_length, eased = comparison.samples().values()
    start, end = curve.domain
    np.testing.assert_allclose(uniform, curve(np.linspace(start, end, n)))
    np.testing.assert_allclose(by_length, sk.sample(curve, n, by="arc-length"), atol=1e-9)
    np.testing.assert_allclose(eased, sk.sample(curve, n, by="arc-length",
                                                motion=sk.motion.smoothstep), atol=1e-9)
    # equal arc length between neighbours in the middle panel, not in the left one
    t = sk.ConstantSpeed(curve).parameter(np.linspace(0, 1, n))
    pieces = np.diff(sk.arc_length(curve, np.full(n, start), t))
    np.testing.assert_allclose(pieces, pieces[0], rtol=1e-8)
    np.testing.assert_allclose(line_xy(comparison.ticks[1].dots), by_length)


def test_sampling_comparison_time_moves_the_three_dots(comparison):
    comparison.controls["time"].value = 0.62
    curve = sk.make_curve("catmull-rom", comparison.state["points"])
    start, end = curve.domain
    expected = [curve(start + 0.62 * (end - start)), sk.ConstantSpeed(curve)(0.62),
                sk.ConstantSpeed(curve, sk.motion.smoothstep)(0.62)]
    for dot, point in zip(comparison.dots, expected, strict=True):
        np.testing.assert_allclose(line_xy(dot)[0], point, atol=1e-9)


def test_sampling_comparison_n_and_motion(comparison):
    comparison.controls["n"].value = 7
    assert len(comparison.ticks[0].dots.get_xdata()) == 7
    assert len(comparison.ticks[2].ticks.get_segments()) == 7
    comparison.controls["motion"].value = "sine"
    assert "sine" in comparison.axes[2].get_title()
    curve = sk.make_curve("catmull-rom", comparison.state["points"])
    np.testing.assert_allclose(comparison.samples()["arc length + motion curve"],
                               sk.sample(curve, 7, by="arc-length", motion=sk.motion.sine),
                               atol=1e-9)


def test_sampling_comparison_drag_moves_all_panels(comparison):
    ax = comparison.axes[1]
    start = comparison.state["points"][2]
    drag(comparison, ax, start, [start + (0.5, -0.5)])
    moved = comparison.state["points"][2]
    np.testing.assert_allclose(moved, start + (0.5, -0.5))
    for polygon in comparison.polygons:
        np.testing.assert_allclose(line_xy(polygon.line)[2], moved)


def test_sampling_comparison_given_curve_and_custom_motion():
    curve = sk.BSpline([[0, 0], [1, 3], [2, 0], [3, 3], [4, 0]])
    live = widgets.SamplingComparison(curve=curve, motion=lambda t: t**2, n=5)
    assert live.state["motion"] == "custom"
    np.testing.assert_allclose(live.samples()["arc length + motion curve"],
                               sk.sample(curve, 5, by="arc-length", motion=lambda t: t**2),
                               atol=1e-9)
    assert live.move_point(0, (1.0, 1.0)) is False
    assert "fixed" in live.message
    with pytest.raises(TypeError, match="motion"):
        widgets.SamplingComparison(motion=3)
    live.close()


def test_sampling_comparison_fuzz():
    rng = np.random.default_rng(21)
    live = widgets.SamplingComparison()
    kinds = ["catmull-rom", "b-spline", "natural", "bezier", "polynomial"]
    for _ in range(120):
        choice = rng.integers(5)
        if choice < 2:
            k = int(rng.integers(3))
            ax = live.axes[k]
            start = live.state["points"][rng.integers(len(live.state["points"]))]
            drag(live, ax, start, random_points_in(ax, rng, 2))
        elif choice == 2:
            live.controls["time"].value = float(rng.uniform(0, 1))
        elif choice == 3:
            live.controls["n"].value = int(rng.integers(2, 61))
        elif rng.integers(2):
            live.controls["motion"].value = list(widgets.MOTIONS)[rng.integers(4)]
        else:
            live.controls["kind"].value = kinds[rng.integers(len(kinds))]
        assert live.message == "", live.message
    assert np.all(np.isfinite(live.dot_positions()))
    assert_drawable(live)
    live.close()


# -- ArcLengthExplorer --------------------------------------------------------------



def test_arc_length_explorer_table_like_the_slide(arclength):
    table = arclength.table
    assert len(table) == 25  # 3 segments x 8 steps, plus the row (0, 0, 0)
    np.testing.assert_allclose(arclength.graph.line.get_xdata(), table.t)
    np.testing.assert_allclose(arclength.graph.line.get_ydata(), table.s)
    assert len(arclength.rows.dots.get_xdata()) == 25


def test_arc_length_explorer_distance_slider(arclength):
    table = arclength.table
    s = 0.73 * table.length
    arclength.controls["s"].value = s
    lookup = arclength.lookup
    assert lookup.s == pytest.approx(s)
    assert lookup.t == pytest.approx(table.parameter(s))
    curve = sk.make_curve("catmull-rom", arclength.state["points"])
    np.testing.assert_allclose(line_xy(arclength.found)[0], curve(lookup.t))
    np.testing.assert_allclose(arclength.drop.get_xdata(), [lookup.t, lookup.t])
    np.testing.assert_allclose(arclength.level.get_ydata(), [s, s])
    visited = arclength.visited.get_offsets()
    np.testing.assert_allclose(visited[:, 1], table.s[list(lookup.visited)])
    np.testing.assert_allclose(arclength.ends.get_ydata(), table.s[[lookup.lower, lookup.upper]])
    # the exact point: arc length s from the start
    exact = line_xy(arclength.exact)[0]
    np.testing.assert_allclose(exact, sk.ConstantSpeed(curve)(0.73), atol=1e-9)
    assert "visited" in arclength.table_view.value


def test_arc_length_explorer_steps_and_method(arclength):
    arclength.controls["steps"].value = 2
    assert len(arclength.table) == 7
    assert len(arclength.graph.line.get_xdata()) == 7
    arclength.controls["method"].value = "chord"
    assert arclength.table.method == "chord"
    exact = sk.arc_length(sk.make_curve("catmull-rom", arclength.state["points"]))
    assert arclength.table.length < exact  # chords are shorter than the arcs


def test_arc_length_explorer_drag_rebuilds_table(arclength):
    length = arclength.table.length
    fraction = arclength.state["fraction"]
    ax = arclength.axes[0]
    start = arclength.state["points"][3]
    drag(arclength, ax, start, [start + (0.0, 2.0)])
    assert arclength.table.length != pytest.approx(length)
    assert arclength.controls["s"].max == pytest.approx(arclength.table.length)
    assert arclength.state["fraction"] == pytest.approx(fraction)  # same share of the length


def test_arc_length_explorer_bad_distance(arclength):
    before = arclength.lookup
    assert arclength.set_distance(-1.0) is False
    assert "length" in arclength.message
    assert arclength.lookup == before


def test_arc_length_explorer_fuzz():
    rng = np.random.default_rng(3)
    live = widgets.ArcLengthExplorer()
    ax = live.axes[0]
    for _ in range(120):
        choice = rng.integers(5)
        if choice < 2:
            start = live.state["points"][rng.integers(4)]
            drag(live, ax, start, random_points_in(ax, rng, 2))
        elif choice == 2:
            control = live.controls["s"]
            control.value = float(rng.uniform(0, control.max))
        elif choice == 3:
            live.controls["steps"].value = int(rng.integers(1, 33))
        else:
            live.controls["kind"].value = ["catmull-rom", "b-spline", "natural",
                                           "bezier"][rng.integers(4)]
        assert live.message == "", live.message
        lookup = live.lookup
        assert live.table.s[lookup.lower] <= lookup.s + 1e-9 <= live.table.s[lookup.upper] + 2e-9
    assert_drawable(live)
    live.close()


# -- MotionCurveEditor --------------------------------------------------------------


@pytest.fixture
def motion_editor():
    live = widgets.MotionCurveEditor()
    yield live
    live.close()


def test_motion_editor_drag_a_key(motion_editor):
    ax = motion_editor.axes[0]
    drag(motion_editor, ax, motion_editor.keys[0], [(0.2, 0.3)])
    keys = motion_editor.keys
    np.testing.assert_allclose(keys[0], (0.2, 0.3), atol=0.01)
    # eased at the ends by default
    expected = sk.MotionCurve(keys[:, 0], keys[:, 1], start_speed=0, end_speed=0)
    grid = motion_editor.motion_curve.samples
    np.testing.assert_allclose(motion_editor.motion_curve.line.get_ydata(), expected(grid))
    np.testing.assert_allclose(motion_editor.speed_line.get_ydata(), expected(grid, 1))
    np.testing.assert_allclose(line_xy(motion_editor.motion_curve.keys), keys)  # the inner keys
    np.testing.assert_array_equal(line_xy(motion_editor.end_keys), [[0, 0], [1, 1]])


def test_motion_editor_starts_with_a_real_ease_in_ease_out(motion_editor):
    motion = motion_editor.motion
    assert motion(0.0, derivative=1) == pytest.approx(0.0, abs=1e-12)
    assert motion(1.0, derivative=1) == pytest.approx(0.0, abs=1e-12)
    speed = motion_editor.speed_line.get_ydata()
    top = int(np.argmax(speed))
    assert 0 < top < speed.size - 1
    assert np.all(np.diff(speed[: top + 1]) >= 0)  # rises to one maximum ...
    assert np.all(np.diff(speed[top:]) <= 0)  # ... and falls, no dip near the ends
    assert motion_editor.controls["ease_ends"].value is True


def test_motion_editor_ease_checkbox(motion_editor):
    keys = motion_editor.keys
    motion_editor.controls["ease_ends"].value = False
    plain = sk.MotionCurve(keys[:, 0], keys[:, 1])
    grid = motion_editor.motion_curve.samples
    np.testing.assert_allclose(motion_editor.speed_line.get_ydata(), plain(grid, 1))
    assert motion_editor.motion(0.0, derivative=1) == pytest.approx(plain(0.0, 1))
    assert motion_editor.message == ""
    motion_editor.controls["ease_ends"].value = True
    assert motion_editor.motion(0.0, derivative=1) == 0.0
    off = widgets.MotionCurveEditor(ease_ends=False)
    np.testing.assert_allclose(off.motion(grid), plain(grid))
    off.close()


def test_motion_editor_keeps_monotone(motion_editor):
    assert motion_editor.move_key(0, (0.5, 0.95)) is True  # above the next key
    assert "monotone" in motion_editor.message
    keys = motion_editor.keys
    assert keys[0, 1] <= keys[1, 1]
    assert np.all(np.diff(motion_editor.motion_curve.line.get_ydata()) >= 0)


def test_motion_editor_refuses_non_monotone_and_stacked_keys(motion_editor):
    motion_editor.controls["keep_monotone"].value = False
    before_keys = motion_editor.keys
    before_line = motion_editor.motion_curve.line.get_ydata().copy()
    assert motion_editor.move_key(0, (0.5, 0.95)) is False
    assert "must not decrease" in motion_editor.message
    np.testing.assert_array_equal(motion_editor.keys, before_keys)
    np.testing.assert_array_equal(motion_editor.motion_curve.line.get_ydata(), before_line)
    assert motion_editor.move_key(0, (0.7, 0.5)) is False  # on top of key 1
    assert "on top of each other" in motion_editor.message
    # the same refusal by mouse: drag key 0 past key 1 in time
    ax = motion_editor.axes[0]
    drag(motion_editor, ax, before_keys[0], [(0.9, 0.2)])
    assert motion_editor.message
    np.testing.assert_array_equal(motion_editor.keys, before_keys)


def test_motion_editor_time_moves_dot_on_path(motion_editor):
    motion_editor.controls["time"].value = 0.55
    motion = motion_editor.motion
    expected = sk.ConstantSpeed(motion_editor.path, motion)(0.55)
    np.testing.assert_allclose(line_xy(motion_editor.dot)[0], expected, atol=1e-9)
    np.testing.assert_allclose(line_xy(motion_editor.cursor)[0], (0.55, motion(0.55)))


def test_motion_editor_fuzz():
    rng = np.random.default_rng(8)
    live = widgets.MotionCurveEditor()
    ax = live.axes[0]
    for _ in range(150):
        choice = rng.integers(5)
        if choice < 3:
            start = live.keys[rng.integers(len(live.keys))]
            drag(live, ax, start, np.column_stack([rng.uniform(0, 1, 2),
                                                          rng.uniform(0, 1, 2)]))
        elif choice == 3:
            live.controls["time"].value = float(rng.uniform(0, 1))
        else:
            name = ("keep_monotone", "ease_ends")[rng.integers(2)]
            live.controls[name].value = bool(rng.integers(2))
        grid = np.linspace(0, 1, 201)
        assert np.all(np.diff(live.motion(grid)) >= -1e-12)  # always a monotone curve
        if live.controls["ease_ends"].value:
            assert live.motion(np.array([0.0, 1.0]), derivative=1) == pytest.approx(0, abs=1e-12)
    assert_drawable(live)
    live.close()


# -- CameraPath -------------------------------------------------------------------



def z_axis_direction(line):
    x, y, z = line.get_data_3d()
    start, end = np.array([x[0], y[0], z[0]]), np.array([x[1], y[1], z[1]])
    return start, end - start


def test_camera_path_look_at_method(camera):
    camera.controls["time"].value = 2.6
    animation = camera.animation
    position = animation.position(2.6)
    x, y, z = camera.camera.get_data_3d()
    np.testing.assert_allclose([x[0], y[0], z[0]], position)
    start, direction = z_axis_direction(camera.current_axes[2])
    frame = animation.frame(2.6)
    np.testing.assert_allclose(direction / np.linalg.norm(direction), frame[:, 2])
    sx, sy, sz = camera.sight.get_data_3d()
    np.testing.assert_allclose([sx[1], sy[1], sz[1]], animation.look_at(2.6))
    # the lecture's method looks at the look-at path: no error
    assert np.max(camera.error_lines["look-at"].get_ydata()) < 1e-6


def test_camera_path_other_methods(camera):
    camera.controls["method"].value = "z-alone"
    animation = camera.animation
    t = camera.state["time"]
    _, direction = z_axis_direction(camera.current_axes[2])
    raw = animation.naive_direction(t)
    np.testing.assert_allclose(direction / np.linalg.norm(direction), raw / np.linalg.norm(raw))
    assert np.all(np.isnan(camera.current_axes[0].get_data_3d()[0]))  # no x axis then
    assert np.all(np.isnan(camera.current_axes[1].get_data_3d()[2]))
    assert np.max(camera.error_lines["z-alone"].get_ydata()) > 20  # it looks away
    camera.controls["method"].value = "slerp"
    _, direction = z_axis_direction(camera.current_axes[2])
    np.testing.assert_allclose(direction / np.linalg.norm(direction),
                               animation.slerp_frame(t)[:, 2])


def test_camera_path_interpolation_switch(camera):
    camera.controls["interpolation"].value = "linear"
    assert camera.animation.interpolation == "linear"
    x, y, z = camera.path.get_data_3d()
    grid = np.linspace(*camera.animation.domain, len(x))
    np.testing.assert_allclose(np.column_stack([x, y, z]), camera.animation.position(grid))


def test_camera_path_bad_time_keeps_state(camera):
    before = camera.view()
    assert camera._apply(time=99.0) is False
    assert "time" in camera.message
    np.testing.assert_allclose(camera.view()["position"], before["position"])


def test_camera_path_fuzz():
    rng = np.random.default_rng(13)
    live = widgets.CameraPath()
    start, end = live.animation.domain
    for _ in range(200):
        choice = rng.integers(12)
        if choice < 10:
            live.controls["time"].value = float(rng.uniform(start, end))
        elif choice == 10:
            live.controls["method"].value = list(widgets.METHODS)[rng.integers(3)]
        else:
            live.controls["interpolation"].value = list(sk.INTERPOLATIONS)[rng.integers(5)]
        # presses away from every point go to matplotlib: they must not raise
        x, y = live.errors.transData.transform((rng.uniform(0, 4), rng.uniform(0, 90)))
        live.pointer.forward("press", x, y)
        live.pointer.forward("release", x, y)
        assert live.message == ""
    assert_drawable(live)
    live.close()


# -- every widget: no arguments, a display bundle with a PNG, a page -----------------

@pytest.mark.parametrize("cls", WIDGET_CLASSES, ids=lambda c: c.__name__)
def test_every_widget_displays_a_static_image_and_a_page(cls):
    live = cls()
    assert live.widget is live.page
    bundle = live._repr_mimebundle_()
    assert bundle["application/vnd.jupyter.widget-view+json"]["model_id"] == live.widget.model_id
    image = Image.open(io.BytesIO(base64.b64decode(bundle["image/png"])))
    assert image.size == tuple(round(v) for v in live.figure.bbox.size)
    # the picture is not blank: the moving artists are in it
    grey = np.asarray(image.convert("L"))
    assert (grey < 128).mean() > 0.002
    # a page gets a picture of the same size at its pixel ratio
    FakePage(live, dpr=2.0)
    meta = live.page.image_meta
    assert (meta["width"], meta["height"]) == tuple(2 * v for v in image.size)
    live.close()


def test_a_failing_draw_becomes_a_message(editor, monkeypatch):
    def broken(full):
        raise RuntimeError("renderer gone")

    monkeypatch.setattr(editor, "_render", broken)
    assert editor.move_point(2, (4.0, 4.0)) is False  # no exception out of the update
    assert "renderer gone" in editor.message


def test_widgets_leave_the_backend_alone_and_take_no_canvas():
    backend = matplotlib.get_backend()
    widgets.BlendingExplorer().close()
    assert matplotlib.get_backend() == backend
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    assert type(widgets.BlendingExplorer().figure.canvas) is FigureCanvasAgg
    for cls in WIDGET_CLASSES:
        with pytest.raises(TypeError, match=f"{cls.__name__} takes no canvas argument"):
            cls(canvas="agg")


# -- control values between the kernel and the page --------------------------------
#
# The page draws each control itself and keeps a slider's value on its own
# step grid; the kernel keeps the value it was given. What the page sets
# back (its ``values``, a ``control`` message) equal to what it was shown
# is no move.


def page_sets(live, **changes):
    """The page sets its ``values`` trait, as page.js does when a control is
    let go: the whole dict with the changed entries."""
    live.page.set_state({"values": {**live.page.values, **changes}})


LESSON_07_KEYS = np.array([[0.0, 0.0], [-10.0, 9.0], [13.0, 8.0], [0.0, -6.0]])


def test_arc_length_explorer_shows_and_keeps_the_distance_asked_for():
    live = widgets.ArcLengthExplorer(points=LESSON_07_KEYS, steps=8, s=30.0)
    control = live.controls["s"]
    assert live.lookup.s == pytest.approx(30.0, abs=1e-12)
    assert f"{control.value:.2f}" == "30.00"  # the readout: what the lesson asks for
    assert live.page.values["s"] == control.value  # what the page shows
    fraction = live.state["fraction"]
    arrived = []
    control.observe(arrived.append, names="value")
    # the page gives back what it was shown, as a trait and as a message: nothing
    page = FakePage(live)
    page_sets(live)
    page.say({"type": "control", "name": "s", "value": live.page.values["s"]})
    assert live.state["fraction"] == fraction and live.message == "" and not arrived
    # a student's move moves the distance, either way
    page_sets(live, s=31.0)
    assert live.lookup.s == pytest.approx(31.0, abs=1e-9)
    assert live.page.values["s"] == control.value == pytest.approx(31.0)
    page.say({"type": "control", "name": "s", "value": 32.0})
    assert live.lookup.s == pytest.approx(32.0, abs=1e-9) and len(arrived) == 2
    live.close()


def test_curve_editor_values_coming_back_from_the_page_do_not_move_the_point(editor):
    ax = editor.ax
    start = editor.points[3]
    drag(editor, ax, start, [start + (0.3137, -0.2719)])
    moved = editor.points
    page = FakePage(editor)
    for name in "xy":
        control = editor.controls[name]
        assert control.continuous_update  # live: the slider moves the point as it slides
        page_sets(editor)
        page.say({"type": "control", "name": name, "value": editor.page.values[name]})
        np.testing.assert_array_equal(editor.points, moved)
        assert editor.message == ""
    # the student moves x by three steps: the point follows
    control = editor.controls["x"]
    target = control.value + 3 * control.step
    page.say({"type": "control", "name": "x", "value": target})
    assert editor.points[3, 0] == target and editor.points[3, 1] == moved[3, 1]
    assert editor.page.values["x"] == target


@pytest.mark.parametrize("answered", [True, False], ids=["answered", "still-on-its-way"])
def test_the_point_selector_let_go_in_the_page_moves_no_point(editor, answered):
    """The page sets its whole ``values`` with the ``point`` selector at 3:
    x and y in that dict are what the kernel sent for point 0 (when the
    kernel's answers to the selector's moves have not reached the page yet,
    they are so even though the kernel has point 3 selected already). They
    are no moves: point 3 stays, and x / y then show point 3."""
    before = editor.points
    sent = dict(editor.page.values)
    assert (sent["selected"], sent["x"], sent["y"]) == (0, before[0, 0], before[0, 1])
    page = FakePage(editor)
    if not answered:  # the slider's moves reached the kernel, its answer not the page
        page.say({"type": "control", "name": "selected", "value": 3})
        assert editor.state["selected"] == 3
    else:
        assert editor.state["selected"] == 0
    editor.page.set_state({"values": {**sent, "selected": 3}})
    np.testing.assert_array_equal(editor.points, before)
    assert editor.state["selected"] == 3 and editor.message == ""
    assert (editor.page.values["x"], editor.page.values["y"]) == (before[3, 0], before[3, 1])
    assert (editor.controls["x"].value, editor.controls["y"].value) == tuple(before[3])
    # a later change of x in the page moves point 3, and only it
    page_sets(editor, x=before[3, 0] + 0.25)
    assert editor.points[3, 0] == before[3, 0] + 0.25
    np.testing.assert_array_equal(np.delete(editor.points, 3, axis=0),
                                  np.delete(before, 3, axis=0))


def test_a_page_set_values_from_an_older_publish_takes_only_the_entry_it_changed(editor):
    """The page's dict made from values the kernel published before its
    latest: the one entry it changed is taken, the others are no moves."""
    before = editor.points
    sent = dict(editor.page.values)
    FakePage(editor).say({"type": "control", "name": "selected", "value": 2})
    start, end = editor.current_curve.domain
    t = round(start + 0.3 * (end - start), 2)
    editor.page.set_state({"values": {**sent, "t": t}})
    assert editor.state["t"] == pytest.approx(t) and editor.state["selected"] == 2
    np.testing.assert_array_equal(editor.points, before)
    # two entries changed at once (a dict set by code, not by one control):
    # both are taken, against the kernel's last values
    page_sets(editor, selected=4, t=start)
    assert editor.state["selected"] == 4 and editor.state["t"] == pytest.approx(start)
    np.testing.assert_array_equal(editor.points, before)


@pytest.mark.parametrize("cls", WIDGET_CLASSES, ids=lambda c: c.__name__)
def test_the_page_always_holds_the_controls_values_and_takes_them_back_as_no_move(cls):
    """Drags, slider moves and menu choices; after each, the page's
    ``values`` are every control's value in JSON (a menu's as its index),
    each slider's within the range of its spec, and the page setting them
    back changes nothing."""
    rng = np.random.default_rng(11)
    live = cls()
    sliders = [c for c in live.controls.values() if isinstance(c, widgets.controls.Slider)]
    menus = [c for c in live.controls.values() if isinstance(c, widgets.controls.Dropdown)]
    assert sliders

    def check(after):
        page = live.page
        specs = {spec["name"]: spec for spec in page.controls}
        assert set(specs) >= set(live.controls), after
        for name, control in live.controls.items():
            value = page.values[name]
            assert value == control.json_value(), (name, after)
            if isinstance(control, widgets.controls.Dropdown):
                assert specs[name]["options"][value] == control.label, (name, after)
            if specs[name]["kind"] in ("slider", "int-slider"):
                assert specs[name]["min"] <= value <= specs[name]["max"], (name, after)
        before = live.state
        page_sets(live)
        after_state = live.state
        for key, value in before.items():
            if isinstance(value, np.ndarray):
                np.testing.assert_array_equal(after_state[key], value, err_msg=after)
            else:
                assert after_state[key] == value, (key, after)
        assert live.message in ("", "kept monotone: a key stays between its neighbours")

    check("the start")
    for _ in range(25):
        choice = rng.random()
        targets = [t for t in live._targets() if t[1].get_visible()]
        if targets and choice < 0.45:
            _, ax, points = targets[rng.integers(len(targets))]
            index = int(rng.integers(len(points)))
            drag(live, ax, points[index], random_points_in(ax, rng, 3))
            after = "a drag"
        elif menus and choice < 0.55:
            menu = menus[rng.integers(len(menus))]
            if menu.disabled:
                continue
            menu.index = int(rng.integers(len(menu.options)))
            after = f"choosing {menu.value!r}"
        else:
            control = sliders[rng.integers(len(sliders))]
            if control.disabled:
                continue
            steps = round((control.max - control.min) / control.step)
            control.value = control.min + int(rng.integers(steps + 1)) * control.step
            after = f"moving {control.description}"
        check(after)
    live.close()


def test_a_new_range_goes_to_the_page_with_the_value(monkeypatch):
    """The kernel puts a new range and a value into a slider in one message:
    the page never gets a value beyond the range it holds."""
    live = widgets.ArcLengthExplorer(points=LESSON_07_KEYS, s=30.0)
    page = live.page
    held = {spec["name"]: spec for spec in page.controls}
    messages = []
    monkeypatch.setattr(page, "_send", lambda msg, buffers=None: messages.append(msg))
    start = live.state["points"][2]
    drag(live, live.axes[0], start, [start + (4.0, -6.0)])
    updates = [m["state"] for m in messages if m.get("method") == "update"]
    changed = False
    for state in updates:
        if "controls" in state:
            new = {spec["name"]: spec for spec in state["controls"]}
            changed |= new["s"]["max"] != held["s"]["max"]
            held = new
        if "values" in state:
            spec = held["s"]
            assert spec["min"] <= state["values"]["s"] <= spec["max"], (state, spec)
    assert changed  # the drag did change the range
    live.close()


def test_curve_editor_moves_take_the_trusted_path_and_kind_changes_are_checked(monkeypatch):
    """A move of a checked point rebuilds the curve without checking again; a
    new kind (or point count) goes through the registry's checks, so a count
    the kind refuses is still a message."""
    from splinekit import kinds as registry

    editor = widgets.CurveEditor()
    calls = []
    original = registry.make_curve

    def recording(kind, points, times=None, *, check=True, **options):
        calls.append((kind, check))
        return original(kind, points, times, check=check, **options)

    monkeypatch.setattr(registry, "make_curve", recording)
    assert editor.move_point(2, (4.2, 4.4))
    assert calls and all(not check for _, check in calls)
    calls.clear()
    assert editor.set_kind("b-spline")
    assert calls and calls[0] == ("b-spline", True)
    calls.clear()
    assert editor.remove_point(0)  # a new count: checked again
    assert calls and calls[0] == ("b-spline", True)
    six = editor.points[:6]
    refused = widgets.CurveEditor(points=six, kind="catmull-rom")
    assert not refused.set_kind("bezier-spline")
    assert "3k+1" in refused.message or "points" in refused.message
    assert refused.state["kind"] == "catmull-rom"


def test_a_german_figure_speaks_german_in_its_controls_and_its_page_lines():
    from splinekit.widgets.live import GONE, WAITING

    sk.set_language("de")
    try:
        editor, motion = widgets.CurveEditor(), widgets.MotionCurveEditor()
        specs = {spec["name"]: spec for spec in editor.page.controls}
        assert specs["kind"]["label"] == "Kurve" and specs["selected"]["label"] == "Punkt"
        assert "konvexe Hülle" in specs["overlays"]["options"]
        assert editor.controls["overlays"].value == ("polygon", "joints", "readout",
                                                     "construction")  # values stay English
        assert editor.page.words[WAITING].startswith("Warte auf den Kernel")
        assert editor.page.words[GONE].startswith("Der Kernel dieser Abbildung")
        assert motion.controls["keep_monotone"].description == "monoton halten"
    finally:
        sk.set_language(None)
    english = widgets.CurveEditor()
    assert english.page.words == {} and english.controls["kind"].description == "curve"
    assert english.page.notice == ""


# -- the continuity readout: a layer the kernel sends after a release --------------


def readout_layer(live):
    """The readout's layer as the page has it: its scene entry and vertices."""
    scene = live.page.scene
    layer = next(layer for layer in scene["layers"] if layer["id"] == "readout")
    return layer, live.page.update["data"].get("readout")


@pytest.mark.parametrize("kind", ["catmull-rom", "bezier-spline"])
def test_the_continuity_readout_is_no_reason_to_send_every_move(kind):
    """The readout depends on the points, but follows them on release only:
    the kernel need not hear a drag's moves for it."""
    live = widgets.CurveEditor(kind=kind)
    layer, anchor = readout_layer(live)
    assert (layer["source"], layer["target"], layer["follow"]) == ("data", "points", "release")
    assert layer["style"]["type"] == "text" and layer["style"]["text"] == live.text.get_text()
    scene, _, _ = live.page_state()
    assert scene["move_interval_ms"] != 0 and scene["move_interval_ms"] is None
    # placed in axes fractions (top left), sent in data coordinates of the view
    (x0, x1), (y0, y1) = live.ax.get_xlim(), live.ax.get_ylim()
    np.testing.assert_allclose(anchor, [[x0 + 0.02 * (x1 - x0), y0 + 0.98 * (y1 - y0)]])
    assert live.text not in live.painter.figure.findobj(lambda a: not a.get_animated())
    live.close()


def test_the_continuity_readout_follows_a_drag_on_its_release_without_a_new_picture():
    """A Bézier spline's joint made C1 by a drag of its handle, then broken
    again: the readout layer's text is the kernel's after each release, the
    same while the drag goes on; the background picture stays the same."""
    live = widgets.CurveEditor(kind="bezier-spline")
    page = FakePage(live)
    page.ack_image()
    P = live.points
    key, pictures = live.painter.key(live.page.scale), len(page.images)
    texts = []

    def drag_handle(to):
        page.say({"type": "press", "target": "points", "index": 4})
        before = readout_layer(live)[0]["style"]["text"]
        for k in (1, 2, 3):  # moves, if the page sends any: the readout waits
            xy = P[4] + k / 4 * (np.asarray(to) - P[4])
            page.say({"type": "move", "target": "points", "index": 4, "xy": xy.tolist()})
            assert readout_layer(live)[0]["style"]["text"] == before
        page.say({"type": "release", "target": "points", "index": 4, "xy": list(to)})
        texts.append(readout_layer(live)[0]["style"]["text"])

    texts.append(readout_layer(live)[0]["style"]["text"])
    drag_handle((2 * P[3] - P[2]).tolist())  # aligned, equal length: C1
    drag_handle((P[3] + [0.5, 1.5]).tolist())  # broken again: C0
    assert texts == ["C⁰ at every joint", "C¹ at every joint", "C⁰ at every joint"]
    assert live.text.get_text() == texts[-1] and live.message == ""
    assert live.painter.key(live.page.scale) == key and len(page.images) == pictures
    assert live.page.scene["move_interval_ms"] is None
    live.close()


# -- one HTML file of a figure -------------------------------------------------------


@pytest.mark.parametrize("cls", WIDGET_CLASSES, ids=lambda c: c.__name__)
def test_every_widget_saves_itself_as_one_html_file_that_fetches_nothing(cls, tmp_path):
    """``figure.save_html(path)``, as lesson 00 tells lecturers: one file
    with the page module and the model it runs against inline, the saved
    state, no address to fetch anything from (no launch links given, so no
    link at all)."""
    live = cls()
    written = live.save_html(tmp_path / "figure.html")
    assert written == tmp_path / "figure.html"
    text = written.read_text(encoding="utf-8")
    assert "http://" not in text and "https://" not in text
    assert f"<title>{cls.__name__}</title>" in text
    modules = json.loads(re.search(r'<script type="application/json" id="splinekit-modules">'
                                   r"(.*?)</script>", text, re.S).group(1))
    here = pathlib.Path(widgets.__file__).parent
    assert modules["page"] == (here / "page.js").read_text(encoding="utf-8")
    assert modules["static_model"] == (here / "static_model.js").read_text(encoding="utf-8")
    saved = json.loads(re.search(r'<script type="application/json" class="splinekit-state">'
                                 r"(.*?)</script>", text, re.S).group(1))
    assert saved["scene"]["layers"] and "tables_z" in saved
    assert re.search(r'<img alt="the figure" src="data:image/png;base64,', text)
    live.close()
