"""Keyframe animations as matplotlib animations (syllabus sections 1 and 7).

- :func:`animate_2d`: an object moving along its 2-D path with its frame;
- :func:`animate_camera`: a 3-D camera path with view cones, frames and the
  look-at path;
- :func:`to_html` / :func:`show`: the JavaScript player of
  ``FuncAnimation.to_jshtml`` (it plays in a static HTML page too, and
  offline: its icons are inline);
- :func:`save_gif`: a GIF through Pillow (``PillowWriter``);
- :func:`hopping_ball`: a Luxo-style hopping ball keyed in 2-D, a demo of
  weight by timing.

The figures are plain :class:`matplotlib.figure.Figure` objects, not
pyplot figures, so building an animation in a notebook shows nothing until
it is displayed, and nothing is left in pyplot's list of open figures.
Artists are created once and updated per frame with ``set_data``. The
legends speak splinekit's language (:mod:`splinekit.language`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from matplotlib.animation import FuncAnimation, PillowWriter
from matplotlib.figure import Figure

from ._validation import as_count, as_finite_array, as_real
from .keyframes import KeyframeAnimation
from .language import text
from .player import self_contained
from .rotation import rotation_2d

__all__ = [
    "animate_2d",
    "animate_camera",
    "to_html",
    "show",
    "save_gif",
    "hopping_ball",
    "circle_outline",
    "arrow_outline",
]

AXIS_COLORS = ("tab:red", "tab:green", "tab:blue")  # x, y, z


def _check_animation(animation: Any, dim: int) -> KeyframeAnimation:
    if not isinstance(animation, KeyframeAnimation):
        raise TypeError(f"animation must be a KeyframeAnimation, got {type(animation).__name__}")
    if animation.dim != dim:
        raise ValueError(f"this view needs a {dim}-D animation, got a {animation.dim}-D one")
    return animation


def _limits(points: np.ndarray, margin: float) -> list[tuple[float, float]]:
    low, high = points.min(axis=0), points.max(axis=0)
    pad = margin + 0.05 * np.max(high - low)
    return [(float(a - pad), float(b + pad)) for a, b in zip(low, high, strict=True)]


def arrow_outline(size: float = 0.3) -> np.ndarray:
    """A closed arrow-head outline in local coordinates, pointing along +x."""
    return size * np.array([[1.0, 0.0], [-0.6, 0.5], [-0.3, 0.0], [-0.6, -0.5], [1.0, 0.0]])


def circle_outline(radius: float = 1.0, spoke: bool = True) -> np.ndarray:
    """A circle in local coordinates as an ``(m, 2)`` polyline, with a
    diameter along the local x axis (so the turn of the frame is visible)."""
    radius = as_real(radius, "radius")
    angle = np.linspace(0.0, 2 * np.pi, 49)
    ring = radius * np.column_stack([np.cos(angle), np.sin(angle)])
    ring[-1] = ring[0]
    return np.vstack([ring, [[-radius, 0.0]]]) if spoke else ring


def animate_2d(
    animation: KeyframeAnimation,
    frames: int = 60,
    *,
    outline: Any = None,
    axis_length: float | None = None,
    fps: float = 20.0,
    trail: bool = True,
    ground: float | None = None,
    figsize: tuple[float, float] = (6.0, 4.0),
    title: str | None = None,
) -> FuncAnimation:
    """A 2-D object moving along its path, its frame drawn as two arrows.

    Drawn once: the whole path, the keys, optionally a ground line. Per
    frame: the object's ``outline`` (local coordinates, turned by
    ``frame(t)`` and moved to ``position(t)``), its x (red) and y (green)
    axes, the trail of positions so far, and the time.

    Parameters
    ----------
    animation : KeyframeAnimation
        2-D; without orientations the outline is drawn unturned.
    frames : int
        Number of frames, evenly spaced over the animation's time span.
    outline : array_like, shape (m, 2), optional
        The object's shape in its own frame, drawn as one polyline;
        default :func:`arrow_outline`.
    axis_length : float, optional
        Length of the drawn axes; default a tenth of the scene size.
    fps : float
        Playback rate (the interval between frames is ``1000 / fps`` ms).
    """
    animation = _check_animation(animation, 2)
    frames = as_count(frames, "frames", minimum=2, what=" (frames)")
    fps = as_real(fps, "fps")
    times = animation.frame_times(frames)
    positions = animation.position(times)
    oriented = animation.key_frames is not None
    turns = animation.frame(times) if oriented else np.broadcast_to(np.eye(2), (frames, 2, 2))
    curve = animation.path(np.linspace(*animation.path.domain, 400))
    scene = np.vstack([curve, animation.positions])
    size = float(np.max(np.ptp(scene, axis=0))) or 1.0
    length = 0.1 * size if axis_length is None else as_real(axis_length, "axis_length")
    shape = arrow_outline(length) if outline is None else as_finite_array(outline, "outline")
    if shape.ndim != 2 or shape.shape[1] != 2:
        raise ValueError(f"outline must be an (m, 2) array of local points, got {shape.shape}")
    reach = float(np.max(np.abs(shape))) if shape.size else 0.0

    figure = Figure(figsize=figsize, layout="constrained")
    ax = figure.add_subplot()
    ax.set_aspect("equal")
    (xlim, ylim) = _limits(scene, max(reach, length))
    if ground is not None:
        ylim = (min(ylim[0], ground - 0.05 * size), ylim[1])
        ax.axhline(ground, color="0.4", lw=1.5)
    ax.set(xlim=xlim, ylim=ylim, xlabel="x", ylabel="y")
    ax.plot(curve[:, 0], curve[:, 1], color="0.75", lw=1,
            label=text("path ({interpolation})", interpolation=animation.interpolation))
    ax.plot(*animation.positions.T, "o", color="black", ms=4, label=text("keys"))
    trail_line = (ax.plot([], [], color="tab:orange", lw=1.5, label=text("trail"))[0]
                  if trail else None)
    body = ax.plot([], [], color="black", lw=2, label="_object")[0]
    x_axis = ax.plot([], [], color=AXIS_COLORS[0], lw=2, label=text("x axis"))[0]
    y_axis = ax.plot([], [], color=AXIS_COLORS[1], lw=2, label=text("y axis"))[0]
    clock = ax.text(0.02, 0.96, "", transform=ax.transAxes, va="top", family="monospace")
    figure.legend(loc="outside lower center", ncol=5, fontsize="small", frameon=False)
    if title:
        ax.set_title(title)

    def update(k: int) -> tuple:
        p, frame = positions[k], turns[k]
        points = shape @ frame.T + p
        body.set_data(points[:, 0], points[:, 1])
        x_end, y_end = p + length * frame[:, 0], p + length * frame[:, 1]
        x_axis.set_data([p[0], x_end[0]], [p[1], x_end[1]])
        y_axis.set_data([p[0], y_end[0]], [p[1], y_end[1]])
        if trail_line is not None:
            trail_line.set_data(positions[: k + 1, 0], positions[: k + 1, 1])
        clock.set_text(f"t = {times[k]:6.3f}")
        return body, x_axis, y_axis, clock

    update(0)
    _freeze_layout(figure)
    return FuncAnimation(figure, update, frames=frames, interval=1000.0 / fps, blit=False)


def _freeze_layout(figure: Figure) -> None:
    """Lay the figure out once, then keep that layout for every frame: the
    artists move, the axes do not, and constrained layout per frame would
    cost about as much as drawing it."""
    figure.draw_without_rendering()
    figure.set_layout_engine("none")


def _cone(position: np.ndarray, frame: np.ndarray, depth: float, half_width: float) -> np.ndarray:
    """Edges of a view pyramid as one polyline with NaN breaks, shape (m, 3)."""
    x, y, z = frame[:, 0], frame[:, 1], frame[:, 2]
    base = position + depth * z
    corners = [base + half_width * (sx * x + sy * y) for sx, sy in
               ((1, 1), (-1, 1), (-1, -1), (1, -1))]
    gap = np.full(3, np.nan)
    rows = [*corners, corners[0], gap]
    for corner in corners:
        rows += [position, corner, gap]
    return np.array(rows)


def animate_camera(
    animation: KeyframeAnimation,
    frames: int = 60,
    *,
    cone_depth: float | None = None,
    key_cones: bool = True,
    fps: float = 20.0,
    figsize: tuple[float, float] = (6.0, 5.0),
    elevation: float = 25.0,
    azimuth: float = -60.0,
    title: str | None = None,
) -> FuncAnimation:
    """A 3-D camera flight: its path, its look-at path, and a view cone.

    Drawn once: the camera path, the look-at path (dashed, if the animation
    has look-at keys), the keys, and a faint view cone at every key. Per
    frame: the camera's view cone (a pyramid along its z axis), its frame
    axes (x red, y green, z blue), and the line of sight to the interpolated
    look-at point.

    Parameters
    ----------
    animation : KeyframeAnimation
        3-D, with ``look_at`` or ``orientations`` keys.
    frames : int
        Number of frames over the animation's time span.
    cone_depth : float, optional
        Length of the view cone; default a sixth of the scene size.
    """
    animation = _check_animation(animation, 3)
    if animation.key_frames is None:
        raise ValueError("animate_camera needs a frame: give the animation look_at or orientations")
    frames = as_count(frames, "frames", minimum=2, what=" (frames)")
    fps = as_real(fps, "fps")
    times = animation.frame_times(frames)
    positions = animation.position(times)
    turns = animation.frame(times)
    camera = animation.path(np.linspace(*animation.path.domain, 400))
    has_target = animation.look_at_keys is not None
    targets = animation.look_at(times) if has_target else None
    scene = [camera, animation.positions]
    if has_target:
        target_path = animation.paths["look_at"](np.linspace(*animation.path.domain, 400))
        scene += [target_path, animation.look_at_keys]
    scene = np.vstack(scene)
    size = float(np.max(np.ptp(scene, axis=0))) or 1.0
    depth = size / 6 if cone_depth is None else as_real(cone_depth, "cone_depth")
    half = 0.4 * depth

    figure = Figure(figsize=figsize, layout="constrained")
    ax = figure.add_subplot(projection="3d")
    ax.view_init(elev=elevation, azim=azimuth)
    limits = _limits(scene, 0.5 * depth)
    ax.set(xlim=limits[0], ylim=limits[1], zlim=limits[2], xlabel="x", ylabel="y", zlabel="z")
    # equal scale on all three axes, the box shaped like the scene
    ax.set_box_aspect([b - a for a, b in limits], zoom=1.1)
    ax.plot(*camera.T, color="0.4", lw=1,
            label=text("camera path ({interpolation})", interpolation=animation.interpolation))
    ax.plot(*animation.positions.T, "o", color="black", ms=4, label=text("camera keys"))
    if has_target:
        ax.plot(*target_path.T, "--", color="tab:purple", lw=1, label=text("look-at path"))
        ax.plot(*animation.look_at_keys.T, "s", color="tab:purple", ms=4,
                label=text("look-at keys"))
    if key_cones:
        for p, frame in zip(animation.positions, animation.key_frames, strict=True):
            ax.plot(*_cone(p, frame, depth, half).T, color="0.7", lw=0.7)
    cone = ax.plot([], [], [], color="black", lw=1.5, label=text("view cone"))[0]
    axes = [ax.plot([], [], [], color=c, lw=2)[0] for c in AXIS_COLORS]
    sight = ax.plot([], [], [], ":", color="tab:purple", lw=1)[0]
    target_dot = ax.plot([], [], [], "o", color="tab:purple", ms=5)[0]
    clock = ax.text2D(0.02, 0.96, "", transform=ax.transAxes, va="top", family="monospace")
    figure.legend(loc="outside lower center", ncol=3, fontsize="x-small", frameon=False)
    if title:
        ax.set_title(title)

    def update(k: int) -> tuple:
        p, frame = positions[k], turns[k]
        edges = _cone(p, frame, depth, half)
        cone.set_data_3d(edges[:, 0], edges[:, 1], edges[:, 2])
        for j, line in enumerate(axes):
            end = p + 0.6 * depth * frame[:, j]
            line.set_data_3d([p[0], end[0]], [p[1], end[1]], [p[2], end[2]])
        if targets is not None:
            q = targets[k]
            sight.set_data_3d([p[0], q[0]], [p[1], q[1]], [p[2], q[2]])
            target_dot.set_data_3d([q[0]], [q[1]], [q[2]])
        clock.set_text(f"t = {times[k]:6.3f}")
        return cone, *axes, sight, target_dot, clock

    update(0)
    _freeze_layout(figure)
    return FuncAnimation(figure, update, frames=frames, interval=1000.0 / fps, blit=False)


def to_html(animation: FuncAnimation, *, embed_limit_mb: float = 40.0) -> str:
    """The JavaScript player HTML of ``animation`` (``to_jshtml``): frames
    embedded as PNG, so it plays in a static HTML export of the notebook too.

    Self-contained: the button icons are inline SVG instead of a font from
    the internet (:func:`splinekit.player.self_contained`), so the player
    works offline; its HTML holds no outside address."""
    if not isinstance(animation, FuncAnimation):
        raise TypeError(f"animation must be a FuncAnimation, got {type(animation).__name__}")
    import matplotlib

    limit = as_real(embed_limit_mb, "embed_limit_mb")
    with matplotlib.rc_context({"animation.embed_limit": limit}):
        return self_contained(animation.to_jshtml())


def show(animation: FuncAnimation, **options: Any) -> Any:
    """``IPython.display.HTML`` of :func:`to_html`: the last line of a
    notebook cell, it shows the player."""
    from IPython.display import HTML

    return HTML(to_html(animation, **options))


def save_gif(animation: FuncAnimation, path: Any, *, fps: float = 20.0, dpi: float = 80.0) -> Path:
    """Write ``animation`` to a GIF with Pillow; returns the path."""
    if not isinstance(animation, FuncAnimation):
        raise TypeError(f"animation must be a FuncAnimation, got {type(animation).__name__}")
    target = Path(path)
    if target.suffix.lower() != ".gif":
        raise ValueError(f"path must end in .gif, got {str(target)!r}")
    animation.save(target, writer=PillowWriter(fps=as_real(fps, "fps")), dpi=as_real(dpi, "dpi"))
    return target


def hopping_ball(
    hops: int = 3, *, height: float = 2.0, stride: float = 2.0, radius: float = 0.35,
    energy: float = 0.6, spin: float = -1.2,
) -> KeyframeAnimation:
    """A Luxo-style hopping ball, keyed in 2-D: weight comes from the timing.

    Keys alternate between ground contacts (centre at ``y = radius``) and
    apexes; each hop is lower (``height * energy**k``) and, as in a real
    bounce, shorter in time (flight time ~ sqrt(height)). Kochanek-Bartels
    parameters shape the timing:

    - at a contact ``continuity = -1`` makes a corner (the tangents are the
      chords to the neighbouring apexes) and ``tension = -1`` doubles them,
      so the ball hits and leaves the ground at its fastest; the height
      between contact and apex is then exactly the parabola
      ``h (1 - (1 - s)^2)`` of a ball under gravity (``s`` the local time);
    - at an apex the tangent is horizontal, so the ball slows in and out at
      the top (ease-out going up, ease-in coming down);
    - at the last key ``tension = 1`` (zero tangent) lets it roll to rest.

    The orientation keys roll the ball by ``spin`` radians per stride; the
    frame-point interpolation turns it in between.

    Returns
    -------
    KeyframeAnimation
        2-D, ``"kochanek-bartels"`` with per-key parameters, ``2 * hops + 2``
        keys: the hops and a final roll to rest.
    """
    hops = as_count(hops, "hops", minimum=1, what=" (hops)")
    height = as_real(height, "height")
    stride = as_real(stride, "stride")
    radius = as_real(radius, "radius")
    energy = as_real(energy, "energy")
    if not (height > 0 and stride > 0 and radius > 0 and 0 < energy <= 1):
        raise ValueError("height, stride and radius must be positive and energy in (0, 1]")
    positions, times, continuity = [[0.0, radius]], [0.0], [-1.0]
    x, t = 0.0, 0.0
    for k in range(hops):
        rise = height * energy**k
        width = stride * np.sqrt(energy**k)
        duration = np.sqrt(rise / height)  # flight time grows like sqrt(height)
        positions += [[x + width / 2, radius + rise], [x + width, radius]]
        times += [t + duration / 2, t + duration]
        continuity += [0.0, -1.0]
        x, t = x + width, t + duration
    # a short roll to rest along the ground
    positions.append([x + stride / 3, radius])
    times.append(t + 0.5)
    continuity.append(0.0)
    positions = np.array(positions)
    continuity = np.array(continuity)
    tension = np.where(continuity == -1.0, -1.0, 0.0)
    tension[-1] = 1.0
    angles = spin * (positions[:, 0] - positions[0, 0]) / stride
    return KeyframeAnimation(
        np.array(times), positions, orientations=rotation_2d(angles),
        interpolation="kochanek-bartels", continuity=continuity, tension=tension,
    )
