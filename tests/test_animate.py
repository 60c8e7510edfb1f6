"""Animation output: 2-D objects, the 3-D camera, the HTML player, GIFs, the hopping ball.

Small on purpose: a few frames, small figures, the Agg backend.
"""

import gc
import re

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.animation import FuncAnimation  # noqa: E402
from PIL import Image  # noqa: E402

import splinekit as sk  # noqa: E402
from splinekit import animate, player  # noqa: E402

# several tests build an animation only to inspect its artists, never rendering it
pytestmark = pytest.mark.filterwarnings("ignore:Animation was deleted without rendering")



@pytest.fixture(autouse=True)
def collect_animations():
    """Free each test's animations inside the test, where the filter applies."""
    yield
    gc.collect()


TIMES = [0.0, 1.0, 2.0, 3.0]
POSITIONS = [[0.0, 0.0, 0.0], [2.0, 1.0, 0.5], [4.0, 0.0, 1.0], [6.0, 1.0, 0.5]]
TARGETS = [[3.0, 4.0, 0.0]] * 4


@pytest.fixture
def camera():
    return sk.KeyframeAnimation(TIMES, POSITIONS, look_at=TARGETS)


@pytest.fixture
def walker():
    angles = np.array([0.0, 0.5, -0.3, 0.4])
    return sk.KeyframeAnimation(
        TIMES, np.array(POSITIONS)[:, :2], sk.rotation_2d(angles), motion=sk.motion.smoothstep
    )


def line_data(movie, k):
    """Run the update of frame k and return the drawn lines' data by label."""
    movie._func(k)
    return {line.get_label(): np.column_stack(line.get_data()) for line in movie._fig.axes[0].lines}


def test_animate_2d_draws_the_object_at_its_pose(walker):
    outline = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 0.5]])
    movie = animate.animate_2d(walker, frames=4, outline=outline, axis_length=0.5,
                               figsize=(3, 2))
    assert isinstance(movie, FuncAnimation)
    times = walker.frame_times(4)
    for k in (0, 2, 3):
        lines = line_data(movie, k)
        p, frame = walker.position(times[k]), walker.frame(times[k])
        np.testing.assert_allclose(lines["_object"], outline @ frame.T + p, atol=1e-12)
        np.testing.assert_allclose(lines["x axis"], [p, p + 0.5 * frame[:, 0]], atol=1e-12)
        np.testing.assert_allclose(lines["y axis"], [p, p + 0.5 * frame[:, 1]], atol=1e-12)
        np.testing.assert_allclose(lines["trail"], walker.position(times[: k + 1]), atol=1e-12)


def test_animate_camera_view_cone_follows_the_frame(camera):
    movie = animate.animate_camera(camera, frames=3, cone_depth=1.0, figsize=(3, 3))
    assert isinstance(movie, FuncAnimation)
    movie._func(1)
    t = camera.frame_times(3)[1]
    p, frame = camera.position(t), camera.frame(t)
    ax = movie._fig.axes[0]
    cone = next(line for line in ax.lines if line.get_label() == "view cone")
    xs, ys, zs = cone.get_data_3d()
    edges = np.column_stack([xs, ys, zs])
    corners = edges[:4]
    # the cone's base is centred one depth along z, square in x and y
    np.testing.assert_allclose(corners.mean(axis=0), p + frame[:, 2], atol=1e-12)
    np.testing.assert_allclose((corners - p) @ frame[:, 2], 1.0, atol=1e-12)


def assert_self_contained(html):
    """No outside address anywhere in the player: it plays offline."""
    assert "http" not in html.lower()
    assert "//cdn" not in html and "<link" not in html.lower()
    assert player.external_addresses(html) == []
    assert "fa fa-" not in html  # no icon font left
    assert html.count("<svg") == 9  # one icon per button
    buttons = re.findall(r"<button[^>]*>(.*?)</button>", html, flags=re.S)
    assert len(buttons) == 9 and all("<svg" in b and "<polygon" in b for b in buttons)


def test_player_icons_cover_every_button_of_the_player(walker):
    raw = animate.animate_2d(walker, frames=2, figsize=(2, 1.5)).to_jshtml()
    assert "https://" in raw  # what matplotlib writes: icons from a CDN
    names = set(re.findall(r'class="fa fa-([a-z-]+)', raw))
    assert names and names <= set(player.ICONS)
    html = player.self_contained(raw)
    assert_self_contained(html)
    # the same buttons, titles and calls as before
    assert re.findall(r'<button [^>]*>', html) == re.findall(r'<button [^>]*>', raw)
    # play backwards is play mirrored
    backwards = re.search(r'title="Play backwards".*?<polygon points="([^"]+)"', html, re.S)
    assert backwards[1] == "12,2 3,8 12,14"
    with pytest.raises(TypeError, match="html must be a str"):
        player.self_contained(b"<div></div>")
    assert player.external_addresses('<a href="https://example.org/x">') == [
        "https://example.org/x"]


def test_html_player_and_gif(walker, camera, tmp_path):
    movie = animate.animate_2d(walker, frames=3, figsize=(2, 1.5))
    html = animate.to_html(movie)
    assert "<script" in html and html.count("data:image/png;base64") >= 3
    assert_self_contained(html)
    path = animate.save_gif(animate.animate_camera(camera, frames=3, figsize=(2, 2)),
                            tmp_path / "camera.gif", fps=5, dpi=40)
    with Image.open(path) as gif:
        assert gif.n_frames == 3
        first = np.asarray(gif.convert("RGB")).copy()
        gif.seek(2)
        last = np.asarray(gif.convert("RGB"))
    assert np.any(first != last)  # the camera moved


def test_hopping_ball_keys_and_weight():
    radius = 0.35
    ball = animate.hopping_ball(hops=3, radius=radius)
    contacts = ball.positions[::2][:-1]
    np.testing.assert_allclose(contacts[:, 1], radius)  # on the ground at the contacts
    t = ball.frame_times(600)
    height = ball.position(t)[:, 1]
    assert height.min() >= radius - 1e-12  # never sinks into the ground
    # fast at the contacts, slow at the tops
    speed = np.linalg.norm(ball.path(ball.times, derivative=1), axis=1)
    assert np.all(speed[1:6:2] < speed[2:7:2])
    # the velocity flips from down to up at a contact: a corner
    down = ball.path(ball.times[2] - 1e-9, derivative=1)
    up = ball.path(ball.times[2] + 1e-9, derivative=1)
    assert down[1] < 0 < up[1]
    # and it rolls to rest
    np.testing.assert_allclose(ball.path(ball.times[-1], derivative=1), 0.0, atol=1e-12)
    assert np.allclose(np.swapaxes(ball.frame(t), -1, -2) @ ball.frame(t), np.eye(2))


def test_bad_arguments(walker, camera, tmp_path):
    with pytest.raises(ValueError, match="2-D animation"):
        animate.animate_2d(camera)
    with pytest.raises(ValueError, match="3-D animation"):
        animate.animate_camera(walker)
    flat = sk.KeyframeAnimation(TIMES, POSITIONS)
    with pytest.raises(ValueError, match="needs a frame"):
        animate.animate_camera(flat)
    with pytest.raises(TypeError, match="KeyframeAnimation"):
        animate.animate_2d("ball")
    with pytest.raises(ValueError, match=">= 2"):
        animate.animate_2d(walker, frames=1)
    with pytest.raises(ValueError, match=r"\(m, 2\)"):
        animate.animate_2d(walker, frames=2, outline=[1.0, 2.0])
    with pytest.raises(TypeError, match="FuncAnimation"):
        animate.to_html("movie")
    movie = animate.animate_2d(walker, frames=2, figsize=(2, 1.5))
    with pytest.raises(ValueError, match=".gif"):
        animate.save_gif(movie, tmp_path / "movie.mp4")
    with pytest.raises(ValueError, match="energy"):
        animate.hopping_ball(energy=1.5)
