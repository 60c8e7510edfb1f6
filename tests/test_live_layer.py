"""The live layer without a browser: W @ P for every curve kind, the
kernel fallback for a kind that is not linear, adding and removing points
by the curve types' rules, pointer and keyboard input as plain methods, the
page's messages, the styles the page draws with."""

import matplotlib

matplotlib.use("Agg")

import logging  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402

import splinekit as sk  # noqa: E402
from splinekit import plot, widgets  # noqa: E402
from splinekit.weights import curve_weights, is_linear, linear_weights  # noqa: E402
from splinekit.widgets.editor_kinds import EDITOR_KINDS, MAX_POINTS, EditorKind  # noqa: E402
from splinekit.widgets.layers import LayerMismatch, style_of, vertices_of  # noqa: E402
from tests.helpers.fakepage import FakePage  # noqa: E402

RNG = np.random.default_rng(2026)


def _close(got, expected, tolerance=1e-12):
    """``got == expected`` to ``tolerance`` of the size of the values."""
    got, expected = np.asarray(got, float), np.asarray(expected, float)
    assert got.shape == expected.shape, (got.shape, expected.shape)
    scale = max(1.0, float(np.max(np.abs(expected), initial=0.0)))
    worst = float(np.max(np.abs(got - expected), initial=0.0))
    assert worst <= tolerance * scale, f"differ by {worst:.3g} (scale {scale:g})"



# -- the library: W from unit points -------------------------------------------------


def test_curve_weights_are_the_lectures_blending_and_basis_functions():
    t = np.linspace(0, 1, 11)
    _close(curve_weights(sk.Bezier, 4, t), sk.bernstein(3, t))
    _close(curve_weights(sk.Bezier, 4, t), sk.blending(sk.M_B, t))
    points = RNG.normal(size=(8, 2))
    spline = sk.BSpline(points)
    grid = np.linspace(*spline.domain, 57)
    _close(curve_weights(sk.BSpline, 8, grid), spline.basis_functions(grid))
    _close(curve_weights(sk.BSpline, 8, grid, derivative=1), spline.basis_functions(grid, 1))
    # weights of one point at one parameter: a row summing to one (affine invariance)
    _close(curve_weights(sk.CatmullRom, 8, [2.3]).sum(axis=1), [1.0])


def test_linear_weights_checks_its_arguments():
    with pytest.raises(TypeError, match="callable"):
        linear_weights(3, 4)
    with pytest.raises(ValueError, match="count"):
        linear_weights(lambda p: p, 0)
    with pytest.raises(ValueError, match="one value per coordinate"):
        linear_weights(lambda p: p[:, :1], 4)


@pytest.mark.parametrize("kind", list(widgets.CURVE_KINDS))
def test_w_times_p_is_the_librarys_curve_for_every_kind(editor, kind):
    """Every layer the page draws as W @ P reproduces the library's curve,
    its derivative (the tangent) and constructions to 1e-12, for the
    editor's points and for other points with the same W (W does not
    depend on the points: the curve is linear in them)."""
    assert editor.set_kind(kind) and editor.message == ""
    editor.controls["t"].value = editor.controls["t"].min + 0.37 * (
        editor.controls["t"].max - editor.controls["t"].min)
    scene, update, W = editor.page_state()
    sources = {layer["id"]: layer["source"] for layer in scene["layers"]}
    for layer in ("curve", "joints", "marker", "tangent", "tangent-tip", "polygon"):
        assert sources[layer] == "weights", (layer, sources[layer])
    t = editor.state["t"]
    for points in (editor.points, 10 * RNG.normal(size=editor.points.shape)):
        curve = sk.make_curve(kind, points)
        samples = plot.curve_samples(curve, editor.curve.per_segment)
        _close(W["curve"] @ points, curve(samples))
        _close(W["marker"] @ points, curve([t]))
        _close(W["tangent"] @ points, np.vstack([curve([t]), curve([t]) + curve([t], 1) / 3]))
        _close(W["polygon"] @ points, points)
        knots = np.asarray(curve.knots)
        _close(W["joints"] @ points, curve(knots[1:-1]).reshape(-1, 2))
        # the derivative itself, as the library computes W for it
        build = EDITOR_KINDS[kind].make
        _close(curve_weights(build, len(points), samples, derivative=1) @ points,
               curve(samples, derivative=1))
    # and what the page draws is what the kernel's artists hold
    for layer in editor._layers.values():
        if layer.id in W:
            _close(W[layer.id] @ editor.points, vertices_of(layer.artist))


@pytest.mark.parametrize("kind", ["bezier", "bezier-spline"])
def test_de_casteljau_skeleton_is_drawn_as_w_times_p(editor, kind):
    editor.set_kind(kind)
    editor.controls["t"].value = 0.4 if kind == "bezier" else 1.4
    scene, update, W = editor.page_state()
    points = editor.points
    group, local = (points, 0.4) if kind == "bezier" else (points[3:7], 0.4)
    levels = sk.Bezier(group).de_casteljau(local)[1:]
    for k in range(len(levels) - 1):
        _close(W[f"skeleton-{k}"] @ points, levels[k])
    _close(W["skeleton-point"] @ points, levels[-1])
    assert all(update["visible"][f"skeleton-{k}"] for k in range(len(levels) - 1))


def test_the_selected_ring_and_the_hull_are_not_weights(editor):
    scene, update, W = editor.page_state()
    sources = {layer["id"]: layer["source"] for layer in scene["layers"]}
    assert sources["selected"] == "selected" and sources["hull"] == "follow"
    layer = next(layer for layer in scene["layers"] if layer["id"] == "hull")
    assert layer["follow"] == "hull" and layer["target"] == "points"
    assert "hull" not in update["data"] and "hull" not in W
    assert scene["move_interval_ms"] is None  # a drag costs the kernel nothing
    editor.controls["overlays"].value = ("hull", "polygon")
    scene, update, W = editor.page_state()
    assert update["visible"]["hull"]
    # the page computes the hull itself (page.js): nothing sent, and a drag
    # still costs the kernel nothing
    assert "hull" not in update["data"] and scene["move_interval_ms"] is None
    # the kernel's artist (the static picture) is the hull the page computes
    for xy in (None, (9.0, 6.5), (5.0, -3.0)):
        if xy is not None:
            assert editor.move_point(4, xy), editor.message
        hull = plot.convex_hull_vertices(editor.points)
        _close(vertices_of(editor.hull.patch), np.vstack([hull, hull[:1]]))  # closed


# -- a curve that is not linear in its points ------------------------------------------


def chord_times(points):
    """Chord-length keys: the parameter advances by the distance between
    neighbouring points, so the curve depends on the points non-linearly."""
    return np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(points, axis=0), axis=1))])


CHORDAL = EditorKind("Catmull-Rom, chord-length keys",
                    lambda p, *_: sk.CatmullRom(p, times=chord_times(p)), linear=False)


def test_a_kind_that_is_not_linear_is_drawn_from_the_kernel():
    points = widgets.curve_editor.DEFAULT_POINTS
    assert not is_linear(lambda p: CHORDAL.build(p)(np.linspace(0, 1, 5) * 3), points)
    live = widgets.CurveEditor(kind="chordal", kinds={"chordal": CHORDAL})
    scene, update, W = live.page_state()
    sources = {layer["id"]: layer["source"] for layer in scene["layers"]}
    for layer in ("curve", "joints", "marker", "tangent"):
        assert sources[layer] == "data" and layer not in W
    assert sources["polygon"] == "weights"  # the points themselves still are
    assert scene["move_interval_ms"] == 0  # so every move goes to the kernel
    page = FakePage(live)
    page.say({"type": "press", "target": "points", "index": 2})
    for k in range(3):
        page.say({"type": "move", "target": "points", "index": 2, "xy": [4.0, 5.0 - 0.3 * k]})
        update = live.page.update
        moved = live.points
        curve = CHORDAL.build(moved)
        _close(update["data"]["curve"], curve(plot.curve_samples(curve, 64)))
        assert update["seq"] == page.seq
    live.close()


def test_a_w_that_does_not_reproduce_the_curve_is_never_silent(caplog):
    """A kind wrongly declared linear (a shifted curve: affine, not linear):
    its W (from unit points) does not give the curve drawn. That is an
    error, never a quiet fallback: the constructor raises, and on a live
    figure the kind is refused with the message, the last good state kept."""
    wrong = EditorKind("shifted, declared linear", lambda p, *_: sk.CatmullRom(p + 1.0),
                       linear=True)
    with caplog.at_level(logging.DEBUG, logger="splinekit.widgets"):
        with pytest.raises(LayerMismatch, match="page layer 'curve': W @ P differs"):
            widgets.CurveEditor(kind="wrong", kinds={"wrong": wrong})
        live = widgets.CurveEditor(kinds={"wrong": wrong})
        page = FakePage(live)
        good = live.page.update
        assert live.set_kind("wrong") is False
    assert "W @ P differs" in live.message and "not linear" in live.message
    assert live.state["kind"] == "catmull-rom"
    scene, update, W = live.page_state()
    assert {layer["id"]: layer["source"] for layer in scene["layers"]}["curve"] == "weights"
    _close(W["curve"] @ live.points, vertices_of(live.curve.line))  # the last good curve
    assert update["points"] == good["points"]
    assert not [r for r in caplog.records if r.levelno >= logging.WARNING]
    assert page.acks == []
    live.close()


# -- adding and removing points -----------------------------------------------------------


def test_add_a_point_into_the_nearest_edge(editor):
    points = editor.points
    middle = (points[4] + points[5]) / 2 + (0.05, 0.05)
    assert editor.add_point(middle)
    new = editor.points
    assert len(new) == 8 and editor.state["selected"] == 5
    np.testing.assert_array_equal(new[5], middle)
    np.testing.assert_array_equal(np.delete(new, 5, axis=0), points)
    beyond = points[-1] + (points[-1] - points[-2]) * 0.5  # past the last point
    assert editor.pointer.add("points", beyond)
    np.testing.assert_array_equal(editor.points[-1], beyond)
    before = points[0] - (points[1] - points[0]) * 0.5
    assert editor.add_point(before)
    np.testing.assert_array_equal(editor.points[0], before)
    assert editor.add_point((0, 0), after=2)  # the keyboard: right after point 2
    np.testing.assert_array_equal(editor.points[3], (0, 0))


def test_remove_a_point_down_to_the_fewest_a_kind_takes(editor):
    while len(editor.points) > 2:
        assert editor.remove_point(1), editor.message
    assert editor.remove_point(0) is False
    assert "at least 2 points" in editor.message
    assert len(editor.points) == 2


def test_a_b_spline_keeps_at_least_four_points():
    live = widgets.CurveEditor(points=[[0, 0], [1, 2], [2, 0], [3, 2]], kind="b-spline")
    assert live.pointer.remove("points", 1) is False
    assert "at least 4 points" in live.message and len(live.points) == 4
    assert live.add_point((1.5, 3.0)) and len(live.points) == 5
    assert live.remove_point(2) and len(live.points) == 4
    live.close()


@pytest.mark.parametrize("kind", ["bezier-spline", "piecewise-cubic"])
def test_a_3k_plus_1_kind_adds_a_whole_piece_and_keeps_its_curve(editor, kind):
    """A double-click near the second piece splits it where the curve passes
    nearest: three new points, a new joint there, and the same curve."""
    editor.set_kind(kind)
    old = editor.current_curve
    assert editor.add_point(old(1.55) + (0.01, 0.0)), editor.message
    new = editor.current_curve
    assert len(editor.points) == 10 and new.segments == 3
    assert editor.state["selected"] == 6  # the new joint
    joint = editor.points[6]
    grid = np.arange(65) / 64  # the samples the editor looked at
    u = grid[np.argmin(np.linalg.norm(old.evaluate_segment(np.full(65, 1), grid) - joint,
                                      axis=1))]
    _close(old.evaluate_segment(1, u), joint)
    v = np.linspace(0, 1, 9)
    ones = np.ones(9, dtype=int)
    _close(new.evaluate_segment(0 * ones, v), old.evaluate_segment(0 * ones, v))
    _close(new.evaluate_segment(ones, v), old.evaluate_segment(ones, u * v), 1e-10)
    _close(new.evaluate_segment(2 * ones, v), old.evaluate_segment(ones, u + (1 - u) * v),
           1e-10)


def test_a_3k_plus_1_kind_removes_joints_with_their_handles_only(editor):
    editor.set_kind("bezier-spline")
    points = editor.points
    assert editor.remove_point(1) is False  # a handle alone
    assert "3k+1" in editor.message and "joint" in editor.message
    assert editor.remove_point(3)  # the interior joint and its two handles
    np.testing.assert_array_equal(editor.points, points[[0, 1, 5, 6]])
    assert editor.remove_point(0) is False  # one piece left: 4 points at least
    assert "4, 7, 10" in editor.message
    assert len(editor.points) == 4
    editor.add_point(editor.current_curve(0.5))
    assert len(editor.points) == 7
    assert editor.remove_point(6)  # the end joint and the two before it
    assert len(editor.points) == 4


def test_adding_stops_at_the_most_points(editor):
    while len(editor.points) < MAX_POINTS:
        assert editor.add_point((5.0, 3.0)), editor.message
    assert editor.add_point((5.0, 3.0)) is False
    assert f"at most {MAX_POINTS}" in editor.message
    assert len(editor.points) == MAX_POINTS
    # the page's W follows the point count
    scene, update, W = editor.page_state()
    assert W["curve"].shape[1] == MAX_POINTS


def test_points_added_to_a_bezier_curve_grow_its_skeleton(editor):
    editor.set_kind("bezier")
    for _ in range(4):
        assert editor.add_point((5.0, 3.0)), editor.message
    assert len(editor.skeleton.levels) >= len(editor.points) - 2
    scene, update, W = editor.page_state()
    levels = sk.Bezier(editor.points).de_casteljau(editor.state["t"])[1:]
    _close(W[f"skeleton-{len(levels) - 2}"] @ editor.points, levels[-2])
    assert editor.message == ""


def test_add_and_remove_arrive_from_the_page(editor):
    page = FakePage(editor)
    page.say({"type": "add", "target": "points", "xy": [7.4, 1.2]})
    assert len(editor.points) == 8 and editor.page.update["seq"] == page.seq
    assert len(editor.page.update["points"]["points"]) == 8
    assert editor.page.weights_index["layers"]["curve"][2] == 8  # a new W went with them
    page.say({"type": "remove", "target": "points", "index": 5})
    assert len(editor.points) == 7
    page.say({"type": "remove", "target": "nowhere", "index": 0})
    assert "target" in editor.message
    assert page.acks == [1, 2, 3]


# -- input as plain methods ------------------------------------------------------------------


def test_pointer_methods_in_data_coordinates(editor):
    assert editor.pointer.press("points", 4)
    assert editor.state["selected"] == 4
    assert editor.pointer.move("points", 4, (6.0, 2.0))
    np.testing.assert_array_equal(editor.points[4], (6.0, 2.0))
    assert editor.pointer.release("points", 4, (6.1, 2.2))
    np.testing.assert_array_equal(editor.points[4], (6.1, 2.2))
    assert editor.pointer.move("points", 9, (0, 0)) is False
    assert "0..6" in editor.message
    assert editor.pointer.press("curves", 0) is False
    assert "target" in editor.message
    assert editor.pointer.move("points", 1, (np.nan, 0)) is False
    assert "finite" in editor.message


def test_arrow_keys_move_by_a_grid_step(editor):
    step = editor._key_step()
    assert step == (0.1, 0.1)
    start = editor.points[2]
    assert editor.pointer.nudge("points", 2, dx=1)
    assert editor.pointer.nudge("points", 2, dy=-1, big=True)
    np.testing.assert_allclose(editor.points[2], start + (0.1, -1.0))
    assert editor.state["selected"] == 2
    scene, _, _ = editor.page_state()
    assert scene["key_step"] == [0.1, 0.1]  # the page moves by the same step


def test_a_press_away_from_the_points_turns_a_3d_view():
    live = widgets.CameraPath()
    page = FakePage(live)
    page.ack_image()
    ax = live.figure.axes[0]
    assert ax.name == "3d" and live.page_state()[0]["forward_mouse"]
    azim = ax.azim
    x, y = ax.bbox.x0 + 0.5 * ax.bbox.width, ax.bbox.y0 + 0.5 * ax.bbox.height
    pictures = len(page.images)
    page.say({"type": "mouse", "event": "press", "x": x, "y": y, "button": 1})
    for k in range(1, 6):
        page.say({"type": "mouse", "event": "move", "x": x + 8 * k, "y": y, "button": 1})
    page.say({"type": "mouse", "event": "release", "x": x + 40, "y": y, "button": 1})
    assert ax.azim != azim
    assert len(page.images) > pictures  # the turned view went to the page
    live.close()


# -- what the page draws with ----------------------------------------------------------------


def test_styles_are_the_artists_styles(editor):
    curve = style_of(editor.curve.line)
    assert curve["type"] == "line" and curve["color"] == [0.0, 0.0, 0.0, 1.0]
    assert curve["width"] == 2.0 and curve["zorder"] == 2 and curve["marker"] is None
    polygon = style_of(editor.polygon.line)
    assert polygon["dashes"] and all(v > 0 for v in polygon["dashes"])
    assert polygon["marker"]["face"] == [1.0, 1.0, 1.0, 1.0]
    assert any(code == 4 for code, _, _ in polygon["marker"]["path"])  # a circle: Béziers
    size = max(abs(x) for _, x, _ in polygon["marker"]["path"])
    assert size == pytest.approx(7 / 2)  # markersize 7 pt, diameter
    ring = style_of(editor.selected)
    assert ring["color"] is None and ring["marker"]["face"] is None
    assert ring["marker"]["edge_width"] == 1.5
    assert ring["marker"]["edge"][:3] == pytest.approx(matplotlib.colors.to_rgb("tab:red"))
    joints = style_of(editor.joints)
    assert max(y for _, _, y in joints["marker"]["path"]) == pytest.approx(
        5 * np.sqrt(2) / 2)  # 'D': a square of 5 pt turned by 45 degrees
    hull = style_of(editor.hull.patch)
    assert hull["type"] == "polygon" and hull["face"][3] == pytest.approx(0.12)
    tangent = style_of(editor.tangent.segments)
    assert tangent["width"] == 1.5 and tangent["zorder"] == 6


def test_the_page_gets_transforms_that_map_data_to_its_pixels(editor):
    FakePage(editor, dpr=2.0)
    meta = editor.page.image_meta
    a, b, c, d, e, f = meta["axes"][0]["transform"]
    for xy in editor.points:
        px = editor.ax.transData.transform(xy)  # figure pixels at 100 dpi, y up
        assert a * xy[0] + c * xy[1] + e == pytest.approx(2 * px[0])
        assert b * xy[0] + d * xy[1] + f == pytest.approx(meta["height"] - 2 * px[1])
