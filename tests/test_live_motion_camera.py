"""MotionCurveEditor and CameraPath on the live layer, without a browser:
the keys drawn by the page as ``W @ P``, the motion curve and the camera
from the kernel, 3-D lines projected by the page as matplotlib projects
them, and a time step that costs no picture."""

import matplotlib

matplotlib.use("Agg")

import io  # noqa: E402

import numpy as np  # noqa: E402
import pytest  # noqa: E402

import splinekit as sk  # noqa: E402
from splinekit.widgets.figure import new_figure  # noqa: E402
from splinekit.widgets.layers import (  # noqa: E402
    PageLayer,
    page_vertices,
    project_3d,
    vertices_of,
)
from tests.helpers.fakepage import FakePage, pictures_without_layers  # noqa: E402


def _drawn_2d(line):
    """What matplotlib put into a Line3D's 2-D data at its last draw (masked: NaN)."""
    x, y = line.get_data()
    return np.column_stack([np.ma.filled(np.ma.asarray(x, dtype=float), np.nan),
                            np.ma.filled(np.ma.asarray(y, dtype=float), np.nan)])


def _sources(live):
    scene, _, _ = live.page_state()
    return {layer["id"]: layer["source"] for layer in scene["layers"]}


def _background_is_the_picture_without_layers(live):
    """The background holds every static artist and none of the page's: it
    is exactly the full picture with the page's layers hidden."""
    background, without, whole = pictures_without_layers(live)
    np.testing.assert_array_equal(background, without)
    assert not np.array_equal(whole, without)  # the layers do draw


# -- projecting 3-D lines as matplotlib does -------------------------------------------


@pytest.mark.parametrize("perspective", [True, False], ids=["perspective", "orthographic"])
def test_projected_lines_are_where_matplotlib_draws_them(perspective):
    figure = new_figure((5.0, 4.0))
    ax = figure.add_axes((0, 0, 1, 1), projection="3d")
    if not perspective:
        ax.set_proj_type("ortho")
    for limits in (ax.set_xlim, ax.set_ylim, ax.set_zlim):
        limits(-1, 1)
    ax.view_init(elev=20, azim=30)
    # a line reaching far out of the view: with perspective, its far ends are
    # behind the eye or outside the frustum and left out
    points = np.linspace([-30.0, -30.0, -5.0], [30.0, 30.0, 5.0], 201)
    points[7] = np.nan  # a break
    (line,) = ax.plot(*points.T)
    figure.canvas.draw()
    drawn = _drawn_2d(line)
    ours = vertices_of(line)
    np.testing.assert_array_equal(np.isnan(ours), np.isnan(drawn))
    assert np.isnan(drawn[:, 0]).sum() > (1 if perspective else 0)
    np.testing.assert_allclose(ours, drawn, rtol=0, atol=1e-12, equal_nan=True)
    np.testing.assert_array_equal(page_vertices(line), points)  # the page gets them in 3-D
    np.testing.assert_allclose(project_3d(points, ax.M, perspective), drawn, atol=1e-12,
                               equal_nan=True)


def test_a_3d_page_layer_is_a_line_from_the_kernel():
    figure = new_figure((4.0, 3.0))
    ax = figure.add_axes((0, 0, 1, 1), projection="3d")
    (line,) = ax.plot([0, 1], [0, 1], [0, 1])
    surface = ax.plot_surface(*np.meshgrid([0.0, 1.0], [0.0, 1.0]), np.zeros((2, 2)))
    with pytest.raises(TypeError, match="Line3D"):
        PageLayer("surface", surface)
    with pytest.raises(ValueError, match="no vertices"):
        PageLayer("line", line, vertices=lambda computed, P: P)
    assert PageLayer("line", line).source == "data"


# -- CameraPath ----------------------------------------------------------------------------



def test_camera_path_moves_in_the_page(camera):
    sources = _sources(camera)
    assert set(sources) == {"camera", "sight", "camera-x", "camera-y", "camera-z",
                            "error-cursor", "error-dot"}
    assert set(sources.values()) == {"data"}


def test_a_time_step_sends_3d_points_and_no_picture(camera):
    page = FakePage(camera, dpr=2.0)
    page.ack_image()
    pictures = len(page.images)
    for t in (0.4, 1.7, 2.9, 3.6):
        camera.controls["time"].value = t
        update = camera.page.update
        animation = camera.animation
        np.testing.assert_allclose(update["data"]["camera"], [animation.position(t)], atol=1e-12)
        np.testing.assert_allclose(update["data"]["sight"],
                                   [animation.position(t), animation.look_at(t)], atol=1e-12)
        z = np.asarray(update["data"]["camera-z"])
        direction = (z[1] - z[0]) / np.linalg.norm(z[1] - z[0])
        np.testing.assert_allclose(direction, animation.frame(t)[:, 2], atol=1e-12)
        np.testing.assert_allclose(update["data"]["error-cursor"][0], [t, 0.0])
    assert len(page.images) == pictures  # the view did not change: no new picture


def test_the_page_projects_onto_the_picture_it_shows(camera):
    """With the projection and transform sent beside a picture, the page's
    arithmetic puts each 3-D vertex on the device pixel where Agg draws it
    at that scale."""
    camera.controls["time"].value = 2.2
    FakePage(camera, dpr=2.0)
    meta = camera.page.image_meta
    axes = meta["axes"][0]
    M = np.asarray(axes["projection"]).reshape(4, 4)
    a, b, c, d, e, f = axes["transform"]
    update = camera.page.update
    figure = camera.figure
    figure.savefig(io.BytesIO(), format="png", dpi=200.0)  # Agg draws every line at 2x
    figure.dpi = 200.0  # as the painter drew the picture
    try:
        figure.canvas.draw()  # the axes where they are at 2x (the layers are not drawn)
        for layer in ("camera", "sight", "camera-x", "camera-z"):
            flat = project_3d(np.asarray(update["data"][layer], dtype=float), M,
                              axes["perspective"])
            page_px = np.column_stack([a * flat[:, 0] + c * flat[:, 1] + e,
                                       b * flat[:, 0] + d * flat[:, 1] + f])
            artist = camera._layers[layer].artist
            agg = camera.ax.transData.transform(_drawn_2d(artist))
            agg[:, 1] = meta["height"] - agg[:, 1]
            np.testing.assert_allclose(page_px, agg, atol=1e-6)
    finally:
        figure.dpi = 100.0


def test_turning_the_view_sends_a_background_with_its_projection(camera):
    page = FakePage(camera)
    page.ack_image()
    before = np.asarray(camera.page.image_meta["axes"][0]["projection"])
    data = camera.page.update["data"]
    ax = camera.ax
    x, y = ax.bbox.x0 + 0.5 * ax.bbox.width, ax.bbox.y0 + 0.5 * ax.bbox.height
    page.say({"type": "mouse", "event": "press", "x": x, "y": y, "button": 1})
    page.say({"type": "mouse", "event": "move", "x": x + 30, "y": y + 10, "button": 1})
    page.say({"type": "mouse", "event": "release", "x": x + 30, "y": y + 10, "button": 1})
    after = np.asarray(camera.page.image_meta["axes"][0]["projection"])
    assert not np.allclose(before, after)
    np.testing.assert_allclose(after, ax.get_proj().reshape(-1))
    assert camera.page.update["data"] == data  # the 3-D points stay; the page reprojects


def test_camera_path_background_and_layers_make_the_whole_picture(camera):
    camera.controls["time"].value = 2.6
    _background_is_the_picture_without_layers(camera)


# -- MotionCurveEditor ------------------------------------------------------------------------



def test_the_keys_are_the_pages_points_and_the_rest_comes_from_the_kernel(motion):
    scene, update, W = motion.page_state()
    sources = {layer["id"]: layer["source"] for layer in scene["layers"]}
    assert sources.pop("keys") == "weights"
    assert set(sources.values()) == {"data"}
    np.testing.assert_array_equal(W["keys"], np.eye(len(motion.keys)))
    np.testing.assert_array_equal(update["points"]["keys"], motion.keys)
    assert scene["move_interval_ms"] == 0  # the curve comes from the kernel: every move goes
    assert scene["targets"] == [{"name": "keys", "axes": 0, "local": True, "addable": False}]
    grid = motion.motion_curve.samples
    np.testing.assert_allclose(update["data"]["motion"], np.column_stack([grid,
                                                                         motion.motion(grid)]))
    np.testing.assert_allclose(update["data"]["speed"],
                               np.column_stack([grid, motion.motion(grid, derivative=1)]))


def test_a_drag_from_the_page_brings_the_kernels_curve(motion):
    page = FakePage(motion)
    page.ack_image()
    pictures = len(page.images)
    page.say({"type": "press", "target": "keys", "index": 1})
    for k in range(4):
        page.say({"type": "move", "target": "keys", "index": 1, "xy": [0.7, 0.8 - 0.05 * k]})
        keys = motion.keys
        expected = sk.MotionCurve(keys[:, 0], keys[:, 1], start_speed=0, end_speed=0)
        grid = motion.motion_curve.samples
        data = motion.page.update["data"]
        np.testing.assert_allclose(np.asarray(data["motion"])[:, 1], expected(grid))
        time = motion.state["time"]
        path_point = sk.ConstantSpeed(motion.path, expected)(time)
        np.testing.assert_allclose(data["dot"], [path_point], atol=1e-9)
        assert motion.page.update["seq"] == page.seq
    seq = page.say({"type": "release", "target": "keys", "index": 1, "xy": [0.72, 0.6]})
    np.testing.assert_array_equal(motion.keys[1], (0.72, 0.6))
    assert motion.page.update["points"]["keys"][1] == [0.72, 0.6]
    assert page.acks == list(range(1, seq + 1))
    assert len(page.images) == pictures  # the speed stayed in its axes: no new background


def test_a_key_held_between_its_neighbours_is_drawn_where_the_kernel_holds_it(motion):
    """The page moves a key where the pointer is; where the kernel holds it
    (monotone), the keys come as the kernel's data until a move is free again."""
    assert motion.move_key(0, (0.5, 0.95), preview=True)
    assert "monotone" in motion.message
    scene, update, W = motion.page_state()
    assert {layer["id"]: layer["source"] for layer in scene["layers"]}["keys"] == "data"
    np.testing.assert_allclose(update["data"]["keys"], motion.keys)
    assert motion.keys[0, 1] <= motion.keys[1, 1]
    assert motion.move_key(0, (0.4, 0.5), preview=True) and motion.message == ""
    scene, update, W = motion.page_state()
    assert {layer["id"]: layer["source"] for layer in scene["layers"]}["keys"] == "weights"


def test_a_steep_key_widens_the_speed_axis_once(motion):
    page = FakePage(motion)
    page.ack_image()
    pictures = len(page.images)
    assert motion.move_key(0, (0.69, 0.85))  # steep: speed above 3
    top = float(np.max(motion.speed_line.get_ydata()))
    assert motion.axes[1].get_ylim()[1] >= top > 3
    assert len(page.images) == pictures + 1  # a new background with the new axis
    page.ack_image()


def test_motion_editor_background_and_layers_make_the_whole_picture(motion):
    motion.move_key(1, (0.8, 0.7))
    _background_is_the_picture_without_layers(motion)
