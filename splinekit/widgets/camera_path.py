"""CameraPath: a keyframed camera in 3-D, its look-at path and view frames,
and three ways of turning it between the keys.

On the live layer (:mod:`.live`): the paths, the view frames along them and
the error curves are the background (they change with the method or the
interpolation, not with time); the camera at ``time``, its line of sight
and its axes, and the cursor on the error graph are page layers the kernel
computes: the page projects the 3-D ones with the view of the picture it
shows, so moving the time slider sends a few points and no picture, and
turning the view (a drag on the 3-D axes) sends a new background.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .._validation import as_choice, as_points, as_real
from ..keyframes import INTERPOLATIONS, KeyframeAnimation
from ..language import text
from .controls import ToggleButtons, dropdown, nice_step, slider
from .live import LiveFigure

__all__ = ["CameraPath", "METHODS"]

#: Camera keys: a camera flying past a scene, looking alternately at
#: something near and at a landmark far away (the case where interpolating
#: the view directions alone goes wrong).
DEFAULT_TIMES = np.array([0.0, 1.0, 2.0, 3.0, 4.0])
DEFAULT_POSITIONS = np.array(
    [[-5.0, -4.0, 2.0], [-2.0, -5.0, 2.5], [1.0, -4.0, 3.0], [4.0, -2.0, 2.5], [5.0, 1.0, 2.0]]
)
DEFAULT_LOOK_AT = np.array(
    [[-4.0, -1.0, 1.0], [6.0, 6.0, 0.0], [0.0, -2.5, 2.0], [-6.0, 6.0, 0.0], [4.0, 0.0, 1.5]]
)

#: How the camera turns between keys: key -> label.
METHODS = {
    "look-at": "look-at path (lecture)",
    "z-alone": "interpolate z alone",
    "slerp": "slerp of key frames",
}
#: The methods' labels in the current language (called when the buttons are made).
_METHOD_LABELS = {
    "look-at": lambda: text("look-at path (lecture)"),
    "z-alone": lambda: text("interpolate z alone"),
    "slerp": lambda: text("slerp of key frames"),
}
#: The interpolations' labels in the current language (the English ones are their names).
_INTERPOLATION_LABELS = {
    "linear": lambda: text("linear"),
    "catmull-rom": lambda: text("catmull-rom"),
    "kochanek-bartels": lambda: text("kochanek-bartels"),
    "natural": lambda: text("natural"),
    "b-spline": lambda: text("b-spline"),
}

FRAME_COUNT = 13  # view frames drawn along the path
AXIS_LENGTH = 0.09  # length of the drawn frame axes, as a share of the scene's size
AXIS_COLORS = ("tab:red", "tab:green", "tab:blue")  # x, y, z


def _angle_to_target(direction: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Angle in degrees between view directions and the directions to the
    look-at points (0 where the camera looks where it should); ``atan2`` of
    the cross and dot products stays accurate near 0."""
    cross = np.linalg.norm(np.cross(direction, target), axis=-1)
    return np.degrees(np.arctan2(cross, np.einsum("...i,...i->...", direction, target)))


class CameraPath(LiveFigure):
    """A camera moving through keys, turned three ways.

    Left, in 3-D: the camera keys and their look-at points, the
    interpolated camera path and look-at path, the view frames along the way
    (x red, y green, z blue) and the camera at ``time`` with its line of
    sight. Switch how the computed is interpolated:

    - ``"look-at"`` (the lecture's method): interpolate the look-at point
      like a position and rebuild the frame from camera and look-at point;
    - ``"z-alone"`` (the wrong way): interpolate the key view directions
      ``z_i`` on their own; drawn raw, they shrink between keys and stop
      pointing at the look-at path;
    - ``"slerp"``: rotate between the key frames at constant angular speed
      (quaternions), which ignores the look-at path between keys.

    Right: for each method, how far its view direction is off the direction
    to the interpolated look-at point, over time.

    Parameters
    ----------
    times, positions, look_at : array_like, optional
        Camera keys: times ``(n,)``, positions and look-at points ``(n, 3)``.
    interpolation : str, default "catmull-rom"
        One of :data:`splinekit.INTERPOLATIONS`.
    method : str, default "look-at"
        A key of :data:`METHODS`.
    time : float, optional
        Default: between the second and the third key.
    style : {"default", "projector"}, optional
        ``"projector"``: larger fonts, lines and markers and colour-blind-safe
        colours, for the lecture hall (:mod:`splinekit.style`).
    """

    def __init__(
        self,
        times: Any = None,
        positions: Any = None,
        look_at: Any = None,
        interpolation: str = "catmull-rom",
        method: str = "look-at",
        time: float | None = None,
        style: str | None = None,
    ):
        times = DEFAULT_TIMES if times is None else times
        positions = as_points(DEFAULT_POSITIONS if positions is None else positions,
                              "positions", dims=(3,))
        look_at = DEFAULT_LOOK_AT if look_at is None else look_at
        method = as_choice(method, "method", tuple(METHODS))
        animation = KeyframeAnimation(times, positions, look_at=look_at,
                                      interpolation=interpolation)
        start, end = animation.domain
        # default: between keys 1 and 2, where the three methods differ most
        time = (start + 0.425 * (end - start)) if time is None else as_real(time, "time")
        self._keys = (animation.times, animation.positions, animation.look_at_keys)
        super().__init__(figsize=(9.0, 4.4), style=style)
        ax = self.figure.add_axes((0.0, 0.0, 0.6, 1.0), projection="3d")
        errors = self.figure.add_axes((0.68, 0.14, 0.3, 0.76))
        self.ax, self.errors = ax, errors
        everything = np.vstack([animation.positions, animation.look_at_keys])
        low, high = everything.min(axis=0) - 1.0, everything.max(axis=0) + 1.0
        ax.set_xlim(low[0], high[0])
        ax.set_ylim(low[1], high[1])
        ax.set_zlim(low[2], high[2])
        ax.set_box_aspect(high - low)
        self._axis_length = AXIS_LENGTH * float(np.max(high - low))
        ax.set_autoscale_on(False)
        ax.tick_params(labelsize=7)
        for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
            axis.set_major_locator(_few_ticks())
        ax.view_init(elev=38, azim=-72)
        keys, targets = animation.positions, animation.look_at_keys
        ax.plot(*keys.T, linestyle="none", marker="o", color="black", markersize=5)
        orange, red = self.color("tab:orange"), self.color("tab:red")
        ax.plot(*targets.T, linestyle="none", marker="x", color=orange, markersize=6)
        # static while the time slider moves; they change with the method or type
        (self.path,) = ax.plot([], [], [], color="black", linewidth=1.5)
        (self.target_path,) = ax.plot([], [], [], color=orange, linewidth=1.2,
                                      linestyle="--")
        axis_colors = [self.color(c) for c in AXIS_COLORS]
        self.frame_axes = [ax.plot([], [], [], color=c, linewidth=1.0)[0] for c in axis_colors]
        # moving with time
        (self.camera,) = ax.plot([], [], [], marker="o", markersize=8, color=red,
                                 markeredgecolor="black", linestyle="none")
        (self.sight,) = ax.plot([], [], [], color=red, linewidth=1.4, linestyle=":")
        self.current_axes = [ax.plot([], [], [], color=c, linewidth=3.0)[0]
                             for c in axis_colors]
        # drawn by the page, from 3-D points the kernel sends: a time step
        # costs no picture (the page projects them with the picture's view);
        # nothing here is dragged (target None)
        self._page_layer("camera", self.camera, target=None)
        self._page_layer("sight", self.sight, target=None)
        for name, line in zip("xyz", self.current_axes, strict=True):
            self._page_layer(f"camera-{name}", line, target=None)

        errors.set_xlim(start, end)
        errors.set_ylim(0, 90)
        errors.set_autoscale_on(False)
        errors.set_xlabel(text("time"), fontsize=9, labelpad=1)
        errors.set_ylabel(text("view off target (degrees)"), fontsize=9, labelpad=1)
        errors.tick_params(labelsize=8)
        errors.locator_params(nbins=5)
        self.error_lines = {
            key: errors.plot([], [], label=_METHOD_LABELS[key](), color=color, linewidth=1.5)[0]
            for key, color in zip(METHODS, ("black", self.color("tab:blue"),
                                            self.color("tab:purple")), strict=True)
        }
        errors.legend(fontsize=7, loc="upper right", frameon=False)
        (self.error_cursor,) = errors.plot([], [], color=red, linewidth=1.0)
        (self.error_dot,) = errors.plot([], [], marker="o", color=red, markersize=6)
        self._page_layer("error-cursor", self.error_cursor, target=None)
        self._page_layer("error-dot", self.error_dot, target=None)

        self._bind("time", slider(text("time"), float(time), start, end,
                                  nice_step((end - start) / 400)))
        self._bind("method", ToggleButtons(
            options=[(_METHOD_LABELS[key](), key) for key in METHODS], value=method), full=True)
        self._bind("interpolation", dropdown(
            text("interpolation"), [(_INTERPOLATION_LABELS[key](), key) for key in INTERPOLATIONS],
            interpolation, width="260px"), full=True)
        self._animation_cache: dict[str, Any] = {interpolation: animation}
        self._start({"time": float(time), "method": method, "interpolation": interpolation})

    # -- public ---------------------------------------------------------------------
    @property
    def animation(self) -> KeyframeAnimation:
        """The keyframe animation shown."""
        return self._computed["animation"]

    def view(self, time: float | None = None) -> dict[str, np.ndarray]:
        """Camera position, view direction (raw for ``"z-alone"``) and frame
        at ``time`` (default: the slider's) with the current method."""
        computed = self._computed if time is None else self._compute({**self._state, "time": time},
                                                               False)
        return {"position": computed["position"].copy(), "direction": computed["direction"].copy(),
                "frame": None if computed["axes"] is None else computed["axes"].copy()}

    # -- state -> picture -----------------------------------------------------------
    def _animation(self, interpolation: str) -> KeyframeAnimation:
        cached = self._animation_cache.get(interpolation)
        if cached is None:
            times, positions, targets = self._keys
            cached = KeyframeAnimation(times, positions, look_at=targets,
                                       interpolation=interpolation)
            self._animation_cache[interpolation] = cached
        return cached

    @staticmethod
    def _orientation(animation: KeyframeAnimation, method: str, t: Any):
        """(frames or None, view directions) at times ``t``."""
        if method == "look-at":
            frames = animation.frame(t)
            return frames, frames[..., :, 2]
        if method == "slerp":
            frames = animation.slerp_frame(t)
            return frames, frames[..., :, 2]
        return None, animation.naive_direction(t)

    def _compute(self, state: dict[str, Any], preview: bool) -> dict[str, Any]:
        method = as_choice(state["method"], "method", tuple(METHODS))
        animation = self._animation(state["interpolation"])
        start, end = animation.domain
        time = as_real(state["time"], "time")
        if not start <= time <= end:
            raise ValueError(f"time must lie in [{start:g}, {end:g}], got {time:g}")
        computed = {"animation": animation, "method": method, "time": time}
        computed["position"] = animation.position(time)
        computed["target"] = animation.look_at(time)
        axes, direction = self._orientation(animation, method, time)
        computed["axes"], computed["direction"] = axes, direction
        cache_key = (state["interpolation"], method)
        if self._computed is not None and self._computed.get("cache_key") == cache_key:
            computed.update({k: self._computed[k] for k in ("path", "target_path", "along",
                                                      "errors", "grid")})
        else:
            grid = np.linspace(start, end, 241)
            computed["grid"] = grid
            computed["path"] = animation.position(grid)
            computed["target_path"] = animation.look_at(grid)
            along = np.linspace(start, end, FRAME_COUNT)
            computed["along"] = (animation.position(along),) + self._orientation(
                animation, method, along)
            to_target = computed["target_path"] - computed["path"]
            computed["errors"] = {key: _angle_to_target(self._orientation(animation, key, grid)[1],
                                                     to_target) for key in METHODS}
        computed["cache_key"] = cache_key
        computed["error_now"] = float(_angle_to_target(direction, computed["target"] -
                                                    computed["position"]))
        return computed

    def _show(self, computed: dict[str, Any]) -> None:
        self.path.set_data_3d(*computed["path"].T)
        self.target_path.set_data_3d(*computed["target_path"].T)
        origins, frames, directions = computed["along"]
        for k, line in enumerate(self.frame_axes):
            if frames is None:  # z alone: only the raw directions exist
                vectors = directions if k == 2 else np.full_like(directions, np.nan)
            else:
                vectors = frames[:, :, k]
            line.set_data_3d(*_segments(origins, origins + self._axis_length * vectors).T)
        position, target = computed["position"], computed["target"]
        self.camera.set_data_3d([position[0]], [position[1]], [position[2]])
        self.sight.set_data_3d(*np.array([position, target]).T)
        for k, line in enumerate(self.current_axes):
            if computed["axes"] is None and k != 2:  # z alone: no x and y axes
                line.set_data_3d(*np.full((3, 2), np.nan))
                continue
            vector = computed["direction"] if computed["axes"] is None else computed["axes"][:, k]
            line.set_data_3d(*np.array([position, position + 1.6 * self._axis_length * vector]).T)
        top = max(float(np.max(errors)) for errors in computed["errors"].values())
        top = max(10.0, 10.0 * np.ceil(1.15 * top / 10.0))
        if self.errors.get_ylim() != (0, top):  # another interpolation: new fixed limits
            self.errors.set_ylim(0, top)
            self._stale_background = True
        for key, line in self.error_lines.items():
            line.set_data(computed["grid"], computed["errors"][key])
            line.set_linewidth(2.5 if key == computed["method"] else 1.0)
            line.set_alpha(1.0 if key == computed["method"] else 0.45)
        time = computed["time"]
        self.error_cursor.set_data([time, time], [0, top])
        self.error_dot.set_data([time], [min(computed["error_now"], top)])


def _segments(starts: np.ndarray, ends: np.ndarray) -> np.ndarray:
    """Points of disjoint segments for one line, separated by NaN rows."""
    gap = np.full_like(starts, np.nan)
    return np.stack([starts, ends, gap], axis=1).reshape(-1, 3)


def _few_ticks():
    from matplotlib.ticker import MaxNLocator

    return MaxNLocator(nbins=3)
