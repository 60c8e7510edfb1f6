"""BlendingExplorer, SamplingComparison and ArcLengthExplorer on the live
layer, without a browser: every layer drawn as W @ P is the library's
construction (to 1e-12, for the widget's points and for any others), the
kernel-driven layers carry the kernel's data, scatters and texts are drawn
in their artists' styles, the static picture holds everything, and a bad
move is a message that keeps the last good state."""

import matplotlib

matplotlib.use("Agg")

import math  # noqa: E402
import types  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib import colors as mcolors  # noqa: E402

import splinekit as sk  # noqa: E402
from splinekit import plot, widgets  # noqa: E402
from splinekit.widgets.blending_explorer import BASES, HANDLE, SEGMENT_SAMPLES  # noqa: E402
from splinekit.widgets.layers import PageLayer, style_of, vertices_of  # noqa: E402
from tests.helpers.fakepage import FakePage, pictures_without_layers  # noqa: E402

RNG = np.random.default_rng(1911)
PORTED = [widgets.BlendingExplorer, widgets.SamplingComparison, widgets.ArcLengthExplorer]


def _close(got, expected, tolerance=1e-12):
    """``got == expected`` to ``tolerance`` of the size of the values (NaN
    rows, the breaks of a line, where they are expected)."""
    got, expected = np.asarray(got, float), np.asarray(expected, float)
    assert got.shape == expected.shape, (got.shape, expected.shape)
    assert np.array_equal(np.isnan(got), np.isnan(expected))
    scale = max(1.0, float(np.nanmax(np.abs(expected), initial=0.0)))
    worst = float(np.nanmax(np.abs(got - expected), initial=0.0))
    assert worst <= tolerance * scale, f"differ by {worst:.3g} (scale {scale:g})"


def _sources(live):
    scene, update, W = live.page_state()
    return {layer["id"]: layer["source"] for layer in scene["layers"]}, scene, update, W


def _drawn_as_weights_match_the_artists(live, W):
    """What the page draws (W @ P) is what the kernel's artists hold."""
    points = live.state["points"]
    for layer in live._layers.values():
        if layer.id in W:
            _close(W[layer.id] @ points, vertices_of(layer.artist))





# -- BlendingExplorer: W @ P is the lecture's r(t) = G · M · u(t) ------------------------


def _geometry(key, points):
    """The rows the basis multiplies, as the lecture writes them (for M_H the
    tangents m0 = 3 (h1 - p0), m1 = 3 (p1 - h2) of the handles on screen)."""
    if key != "M_H":
        return points
    p0, h1, h2, p1 = points
    return np.array([p0, p1, HANDLE * (h1 - p0), HANDLE * (p1 - h2)])


@pytest.mark.parametrize("key", list(BASES))
def test_blending_explorer_layers_are_w_times_p(explorer, key):
    explorer.controls["basis"].value = key
    explorer.set_t(0.63)
    sources, scene, update, W = _sources(explorer)
    linear = ["segment", "polygon", "weights", "handles", "point"] + [
        f"spoke-{i}" for i in range(4)] + [f"label-{i}" for i in range(4)]
    assert all(sources[layer] == "weights" for layer in linear), sources
    assert sources["cursor"] == sources["blending-dots"] == "data"
    M = BASES[key][1]
    for points in (explorer.state["points"], 10 * RNG.normal(size=(4, 2))):
        G = _geometry(key, points)
        _close(W["segment"] @ points, sk.blending(M, SEGMENT_SAMPLES) @ G)
        point = sk.blending(M, 0.63) @ G
        _close(W["point"] @ points, point[None])
        for i in range(4):
            _close(W[f"spoke-{i}"] @ points, np.vstack([point, points[i]]))
            _close(W[f"label-{i}"] @ points, points[i][None])
        _close(W["weights"] @ points, points)
        _close(W["handles"] @ points, points)
        if key == "M_H":  # two handles: p0 h1 and h2 p1, a break between them
            _close(W["polygon"] @ points, np.vstack([points[:2], [[np.nan, np.nan]],
                                                     points[2:]]))
        else:
            _close(W["polygon"] @ points, points)
    # on the Bézier handles, Hermite draws the Bézier curve (the lecture's M_H = M_B)
    if key == "M_H":
        _close(W["segment"] @ explorer.state["points"],
               sk.Bezier(explorer.state["points"])(SEGMENT_SAMPLES))
    _drawn_as_weights_match_the_artists(explorer, W)


def test_blending_explorer_a_custom_basis_is_w_times_p():
    M = RNG.normal(size=(4, 4))
    live = widgets.BlendingExplorer(basis="mine", bases={"mine": M}, t=0.2)
    _, _, _, W = _sources(live)
    points = RNG.normal(size=(4, 2))
    _close(W["segment"] @ points, sk.blending(M, SEGMENT_SAMPLES) @ points)
    _close(W["point"] @ points, (sk.blending(M, 0.2) @ points)[None])
    live.close()


def test_blending_explorer_dots_and_labels_follow_t_and_the_basis(explorer):
    """The weighted dots' sizes (area ~ |b_i(t)|, a ring for a negative
    weight) and the labels' names and colours are style, from the kernel."""
    explorer.controls["basis"].value = "M_CR"
    explorer.set_t(0.1)  # b_3(0.1) < 0 for Catmull-Rom
    scene, update, W = explorer.page_state()
    styles = {layer["id"]: layer["style"] for layer in scene["layers"]}
    weights = sk.blending(sk.M_CR, 0.1)
    dots = styles["weights"]
    assert dots["type"] == "scatter"
    np.testing.assert_allclose(dots["sizes"], 30 + 600 * np.abs(weights))
    assert weights[0] < 0 and weights[3] < 0 and weights[1] > 0
    assert dots["faces"][0] is None and dots["faces"][3] is None  # rings
    assert dots["faces"][1][:3] == pytest.approx(mcolors.to_rgb(plot.BLENDING_COLORS[1]))
    assert dots["edges"][3][:3] == pytest.approx(mcolors.to_rgb(plot.BLENDING_COLORS[3]))
    assert [styles[f"label-{i}"]["text"] for i in range(4)] == ["p0", "p1", "p2", "p3"]
    explorer.controls["basis"].value = "M_H"
    scene, _, _ = explorer.page_state()
    styles = {layer["id"]: layer["style"] for layer in scene["layers"]}
    assert [styles[f"label-{i}"]["text"] for i in range(4)] == ["p0", "m0", "m1", "p1"]
    assert styles["label-1"]["color"][:3] == pytest.approx(
        mcolors.to_rgb(plot.BLENDING_COLORS[2]))  # m0 is the third row of G
    label = styles["label-0"]
    assert label["offset"] == pytest.approx([7.0, 5.0])  # offset_copy: 7 pt right, 5 up
    assert label["size"] == 9 and label["family"] == "DejaVu Sans"
    assert (label["ha"], label["va"]) == ("left", "baseline")


def test_blending_explorer_cursor_is_in_data_coordinates_and_needs_no_drag(explorer):
    """The cursor (axvline: y in axes fractions) goes as data over the axes'
    height; it and the dots on the blending functions depend on t only, so a
    drag of a point costs the kernel nothing until the release."""
    explorer.set_t(0.42)
    scene, update, _ = explorer.page_state()
    low, high = explorer.axes[0].get_ylim()
    _close(update["data"]["cursor"], [[0.42, low], [0.42, high]])
    _close(update["data"]["blending-dots"],
           np.column_stack([np.full(4, 0.42), sk.blending(sk.M_B, 0.42)]))
    assert scene["move_interval_ms"] is None
    page = FakePage(explorer)
    page.ack_image()
    page.say({"type": "press", "target": "points", "index": 2})
    updates = []
    explorer.page.observe(lambda change: updates.append(change["new"]), names="update")
    for k in range(4):
        page.say({"type": "move", "target": "points", "index": 2, "xy": [3.5, 2.0 + 0.2 * k]})
    assert updates == []  # the page drew the moves itself
    page.say({"type": "release", "target": "points", "index": 2, "xy": [3.5, 2.9]})
    assert updates and updates[-1]["points"]["points"][2] == [3.5, 2.9]
    assert updates[-1]["seq"] == page.seq


def test_blending_explorer_a_new_basis_is_a_new_background(explorer):
    page = FakePage(explorer)
    page.ack_image()
    pictures = len(page.images)
    explorer.set_t(0.7)
    assert len(page.images) == pictures  # t: the blending functions stay
    explorer.controls["basis"].value = "M_S"
    assert len(page.images) == pictures + 1


# -- SamplingComparison ------------------------------------------------------------------


@pytest.mark.parametrize("kind", ["catmull-rom", "b-spline", "natural", "bezier", "polynomial"])
def test_sampling_comparison_linear_layers_are_w_times_p(comparison, kind):
    comparison.controls["kind"].value = kind
    comparison.controls["n"].value = 11
    comparison.controls["time"].value = 0.37
    sources, scene, update, W = _sources(comparison)
    for k in range(3):
        assert sources[f"curve-{k}"] == sources[f"polygon-{k}"] == "weights"
        assert sources[f"ticks-{k}"] == "data"
    assert sources["samples-0"] == sources["dot-0"] == "weights"
    assert sources["samples-1"] == sources["samples-2"] == "data"
    assert scene["move_interval_ms"] == 0  # the arc-length samples come from the kernel
    for points in (comparison.state["points"], 5 * RNG.normal(size=(6, 2))):
        curve = sk.make_curve(kind, points)
        start, end = curve.domain
        for k in range(3):
            _close(W[f"curve-{k}"] @ points, curve(plot.curve_samples(curve, 48)))
            _close(W[f"polygon-{k}"] @ points, points)
        _close(W["samples-0"] @ points, curve(np.linspace(start, end, 11)))
        _close(W["dot-0"] @ points, curve([start + 0.37 * (end - start)]))
    _drawn_as_weights_match_the_artists(comparison, W)
    # the kernel's layers: the arc-length samples, as the library samples
    curve = sk.make_curve(kind, comparison.state["points"])
    _close(update["data"]["samples-1"], sk.sample(curve, 11, by="arc-length"), 1e-9)
    _close(update["data"]["samples-2"],
           sk.sample(curve, 11, by="arc-length", motion=sk.motion.smoothstep), 1e-9)


def test_sampling_comparison_drag_moves_go_to_the_kernel(comparison):
    page = FakePage(comparison)
    page.ack_image()
    page.say({"type": "press", "target": "points", "index": 3})
    for k in range(3):
        xy = [4.0 + 0.3 * k, 2.5]
        page.say({"type": "move", "target": "points", "index": 3, "xy": xy})
        update = comparison.page.update
        assert update["seq"] == page.seq and update["points"]["points"][3] == xy
        curve = sk.make_curve("catmull-rom", comparison.state["points"])
        _close(update["data"]["samples-1"], sk.sample(curve, 15, by="arc-length"), 1e-9)
    assert comparison.message == ""


def test_sampling_comparison_of_a_given_curve_is_all_data():
    curve = sk.BSpline([[0, 0], [1, 3], [2, 0], [3, 3], [4, 0]])
    live = widgets.SamplingComparison(curve=curve, n=6)
    sources, scene, update, W = _sources(live)
    assert set(sources.values()) == {"data"} and W == {}
    assert scene["targets"] == []
    _close(update["data"]["samples-0"], curve(np.linspace(*curve.domain, 6)))
    assert not update["visible"]["polygon-0"]
    live.close()


# -- ArcLengthExplorer -------------------------------------------------------------------


@pytest.mark.parametrize("kind", ["catmull-rom", "b-spline", "bezier"])
def test_arc_length_explorer_linear_layers_are_w_times_p(arclength, kind):
    arclength.controls["kind"].value = kind
    arclength.controls["steps"].value = 5
    sources, scene, update, W = _sources(arclength)
    assert {k for k, v in sources.items() if v == "weights"} == {"polygon", "curve", "rows"}
    for points in (arclength.state["points"], 10 * RNG.normal(size=(4, 2))):
        curve = sk.make_curve(kind, points)
        # the table's rows: parameters at 5 steps per segment, whatever the points
        rows = sk.ArcLengthTable(curve, 5).t
        _close(W["rows"] @ points, curve(rows))
        _close(W["curve"] @ points, curve(plot.curve_samples(curve, 48)))
        _close(W["polygon"] @ points, points)
    _drawn_as_weights_match_the_artists(arclength, W)


def test_arc_length_explorer_kernel_layers_are_the_lookup(arclength):
    arclength.set_distance(0.55 * arclength.table.length)
    scene, update, _ = arclength.page_state()
    table, lookup = arclength.table, arclength.lookup
    data = update["data"]
    _close(data["graph"], np.column_stack([table.t, table.s]))
    _close(data["visited"], np.column_stack([table.t[list(lookup.visited)],
                                             table.s[list(lookup.visited)]]))
    _close(data["answer"], [[lookup.t, lookup.s]])
    curve = sk.make_curve("catmull-rom", arclength.state["points"])
    _close(data["found"], curve([lookup.t]))
    _close(data["exact"], sk.ConstantSpeed(curve)([0.55]), 1e-9)
    styles = {layer["id"]: layer["style"] for layer in scene["layers"]}
    visited = styles["visited"]
    assert visited["type"] == "scatter" and visited["sizes"] == [40.0]
    greys = matplotlib.colormaps["Greys"]
    for k, face in enumerate(visited["faces"]):  # numbered by colour, light to dark
        assert face == pytest.approx(list(greys((k + 1) / 9)))
    assert visited["edges"] == [[0.0, 0.0, 0.0, 1.0]] and visited["widths"] == [0.5]


# -- all three: the picture, bad moves, the sliders heard in the page ----------------------


@pytest.mark.parametrize("cls", PORTED, ids=lambda c: c.__name__)
def test_background_and_page_layers_make_the_whole_picture(cls):
    """The background holds every static artist and none of the page's
    layers (scatters and texts included); the static picture (no frontend)
    is all of it, drawn by Agg."""
    live = cls()
    background, without, whole = pictures_without_layers(live)
    np.testing.assert_array_equal(background, without)
    assert (np.any(whole != without, axis=2)).mean() > 0.005  # the layers do draw
    live.close()



BAD_MOVES = {
    "BlendingExplorer": [({"type": "move", "target": "points", "index": 1,
                           "xy": [np.nan, 1.0]}, "finite"),
                         ({"type": "move", "target": "points", "index": 4, "xy": [1, 1]},
                          "0..3"),
                         ({"type": "control", "name": "t", "value": "late"}, "float")],
    "SamplingComparison": [({"type": "release", "target": "points", "index": 9,
                             "xy": [1, 1]}, "0..5"),
                           ({"type": "move", "target": "curves", "index": 0, "xy": [1, 1]},
                            "target"),
                           ({"type": "control", "name": "colour", "value": 3}, "no control")],
    "ArcLengthExplorer": [({"type": "move", "target": "points", "index": 0,
                            "xy": [1.0, np.inf]}, "finite"),
                          ({"type": "control", "name": "steps", "value": "many"}, "int")],
}


@pytest.mark.parametrize("cls", PORTED, ids=lambda c: c.__name__)
def test_a_bad_move_from_the_page_is_a_message_and_keeps_the_last_good_state(cls):
    live = cls()
    page = FakePage(live)
    page.ack_image()
    good_state = live.state
    good = live.page.update
    for content, words in BAD_MOVES[cls.__name__]:
        page.say(content)
        assert words in live.message, (content, live.message)
        for key, value in good_state.items():
            np.testing.assert_array_equal(live.state[key], value)
        update = live.page.update
        assert update["points"] == good["points"] and update["data"] == good["data"]
    assert page.acks == list(range(1, page.seq + 1))  # every message answered
    # and the next good move works
    page.say({"type": "release", "target": "points", "index": 0, "xy": [0.25, 0.5]})
    assert live.message == "" and list(live.state["points"][0]) == [0.25, 0.5]
    live.close()


def test_a_refused_change_keeps_the_last_good_state(explorer, arclength):
    before = explorer.page_state()[1]
    assert explorer.set_t(1.5) is False and "[0, 1]" in explorer.message
    assert explorer.page_state()[1] == before
    lookup = arclength.lookup
    assert arclength.set_distance(2 * arclength.table.length) is False
    assert "length" in arclength.message and arclength.lookup == lookup


@pytest.mark.parametrize(("cls", "name", "value"), [
    (widgets.SamplingComparison, "n", 23), (widgets.ArcLengthExplorer, "s", 11.5),
    (widgets.BlendingExplorer, "t", 0.81)], ids=["n", "s", "t"])
def test_a_slider_moved_in_the_page_arrives_through_the_live_figure(cls, name, value):
    """The page passes its sliders' moves on (two at a time): the state
    follows, and the values the page gets back hold the slider where the
    page has it (the page's is ahead)."""
    live = cls()
    page = FakePage(live)
    control = live.controls[name]
    spec = next(spec for spec in live.page.controls if spec["name"] == name)
    assert spec["kind"] in ("slider", "int-slider") and spec["label"] == control.description
    sent = []
    live.page._send = lambda message, buffers=None: sent.append(message)
    page.say({"type": "control", "name": name, "value": value})
    assert control.value == value and live.message == ""
    values = [m["state"]["values"] for m in sent if "values" in m.get("state", {})]
    assert values and all(v[name] == value for v in values)
    assert live.page.update["seq"] == page.seq
    if name == "n":
        assert len(live.samples()["uniform parameter"]) == 23
    elif name == "s":
        assert live.lookup.s == pytest.approx(11.5, abs=1e-12)
    else:
        np.testing.assert_allclose(live.weights_at_t, sk.blending(sk.M_B, 0.81))
    live.close()


# -- the layer types -----------------------------------------------------------------------


def test_scatter_and_text_layers_check_where_their_vertices_are():
    figure = matplotlib.figure.Figure()
    ax = figure.add_axes((0.1, 0.1, 0.8, 0.8))
    scatter = ax.scatter([1, 2], [3, 4], s=[10, 20], c=["red", "blue"])
    style = style_of(scatter)
    assert style["sizes"] == [10.0, 20.0] and style["faces"][1] == [0.0, 0.0, 1.0, 1.0]
    assert max(abs(x) for _, x, _ in style["path"]) == pytest.approx(0.5)  # 'o': unit size
    PageLayer("dots", scatter)
    _close(vertices_of(scatter), [[1, 3], [2, 4]])
    with pytest.raises(TypeError, match="data coordinates"):
        PageLayer("axes", ax.scatter([0.5], [0.5], transform=ax.transAxes))
    text = ax.text(1.0, 2.0, "p", rotation=30, fontsize=12, fontweight="bold")
    style = style_of(text)
    assert style["rotation"] == 30 and style["weight"] == 700 and style["offset"] == [0, 0]
    _close(vertices_of(text), [[1.0, 2.0]])
    # anchored in axes fractions (a readout): sent in data coordinates of the view
    corner = ax.text(0.25, 0.5, "x", transform=ax.transAxes)
    PageLayer("readout", corner)
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    _close(vertices_of(corner), [[x0 + 0.25 * (x1 - x0), y0 + 0.5 * (y1 - y0)]])
    with pytest.raises(TypeError, match="in data coordinates"):  # it is not W @ P
        PageLayer("moved", ax.text(0.5, 0.5, "x", transform=ax.transAxes),
                  vertices=lambda c, P: P)
    with pytest.raises(TypeError, match="anchored in data coordinates or axes fractions"):
        PageLayer("title", ax.text(0.5, 0.5, "x", transform=figure.transFigure))
    line = ax.axhline(2.5)
    _close(vertices_of(line), [[ax.get_xlim()[0], 2.5], [ax.get_xlim()[1], 2.5]])


@pytest.mark.parametrize("cls", [widgets.SamplingComparison, widgets.ArcLengthExplorer],
                         ids=lambda c: c.__name__)
def test_moves_take_the_trusted_path_and_kind_changes_are_checked(monkeypatch, cls):
    """A move of a checked point rebuilds the curve without checking its
    input again; another kind goes through the registry's checks."""
    from splinekit import kinds as registry

    live = cls()
    calls = []
    original = registry.make_curve

    def recording(kind, points, times=None, *, check=True, **options):
        calls.append((kind, check))
        return original(kind, points, times, check=check, **options)

    monkeypatch.setattr(registry, "make_curve", recording)
    assert live.move_point(2, live.state["points"][2] + (0.3, -0.2))
    assert calls and all(not check for _, check in calls), calls
    calls.clear()
    live.controls["kind"].value = "b-spline"
    assert live.message == "" and calls and calls[0] == ("b-spline", True)
    calls.clear()
    assert live.move_point(2, (np.nan, 1.0)) is False and "finite" in live.message
    assert calls == []  # refused before any curve is built
    live.close()


def test_a_slider_moving_fast_updates_the_table_ten_times_a_second(monkeypatch):
    """In a kernel, a slider's moves update the figure each time and the
    other controls and readouts (the arc-length table beside the figure)
    at most every CONTROLS_INTERVAL, on a timer of the kernel's event loop
    (here a stand-in whose timer the test fires); the last state always
    shows once the slider stops. Outside a kernel they follow every move."""
    from splinekit.widgets import controls
    from splinekit.widgets.arclength_explorer import _lookup_html

    class Loop:  # the kernel's loop: call_later, fired by hand
        def __init__(self):
            self.timers = []

        def call_later(self, delay, callback):
            assert 0 <= delay <= controls.ControlSync.INTERVAL
            self.timers.append(callback)
            return types.SimpleNamespace(cancel=lambda: self.timers.remove(callback))

    live = widgets.ArcLengthExplorer()
    page = FakePage(live)
    assert controls.kernel_loop() is None  # no kernel here
    page.say({"type": "control", "name": "s", "value": 4.0})
    assert live.table_view.value == _lookup_html(live.lookup)
    loop = Loop()
    monkeypatch.setattr(controls, "kernel_loop", lambda: loop)
    # the kernel's clock stands still while the slider moves (a busy machine
    # must not turn twelve quick moves into two intervals)
    monkeypatch.setattr(controls, "time", types.SimpleNamespace(monotonic=lambda: 0.0))
    live._sync.synced_at = -math.inf  # long ago: the first move shows at once
    changes = []
    live.table_view.observe(lambda change: changes.append(change["new"]), names="value")
    for k in range(12):
        page.say({"type": "control", "name": "s", "value": 5.0 + 0.5 * k})
    assert live.lookup.s == pytest.approx(10.5)
    assert live.page.update["seq"] == page.seq  # the figure followed every move
    assert len(changes) == 1 and len(loop.timers) == 1  # the table: the first move, so far
    assert live.table_view.value != _lookup_html(live.lookup)
    loop.timers.pop(0)()  # the interval has passed
    assert live.table_view.value == _lookup_html(live.lookup) and len(changes) == 2
    # a drag's release (no slider moving) shows its controls at once
    page.say({"type": "release", "target": "points", "index": 3, "xy": [13.0, 2.0]})
    assert live.message == ""
    assert live.table_view.value == _lookup_html(live.lookup) and not loop.timers
    live.close()
