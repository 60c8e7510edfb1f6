"""MotionCurveEditor: drag the 2-D keys of a distance-time curve, see its
speed and a dot travelling along a path with it.

On the live layer (:mod:`.live`): the inner keys are drawn by the page
itself (``W`` the identity: they are the points dragged); the motion curve
``d(t)`` is monotone by construction, not linear in its keys, so it, the
speed, the cursors and the ticks and dot on the path come from the kernel
after each move (two moves at a time, the newest wins). The fixed end keys
``(0, 0)`` and ``(1, 1)``, the axes and the path are the background.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import plot
from .._validation import as_finite_array, as_index, as_points, as_real
from ..curve import Curve
from ..hermite import CatmullRom
from ..language import text
from ..motion import MotionCurve
from ..speed import ConstantSpeed
from .controls import Checkbox, slider
from .figure import fixed_limits
from .live import LiveFigure, _in_its_language

__all__ = ["MotionCurveEditor"]

#: Inner keys (time, distance) of the classic two-key ease in / ease out;
#: (0, 0) and (1, 1) are always keys, and with ``ease_ends`` the speed is 0
#: there: it rises to one maximum between the keys and falls again.
DEFAULT_KEYS = np.array([[0.3, 0.12], [0.7, 0.88]])
DEFAULT_PATH = np.array([[0.0, 0.0], [2.0, 2.5], [5.0, 3.0], [8.0, 1.0], [10.0, 2.5]])

#: Keys closer in time than this are "on top of each other".
MIN_GAP = 1e-3


class MotionCurveEditor(LiveFigure):
    """Edit a motion (distance-time) curve through 2-D keys.

    Left: the curve ``d(t)`` through the keys (a monotone cubic,
    :class:`~splinekit.MotionCurve`), ``(0, 0)`` and ``(1, 1)`` fixed; drag
    the inner keys. Middle: the speed ``d'(t)``. Right: a path travelled
    with this timing: ticks at equal time steps (bunched where it is slow)
    and a dot at the ``time`` of the slider.

    A motion curve must not go back: with ``keep monotone`` on, a dragged
    key stays between its neighbours; off, a move that breaks monotonicity
    (or puts two keys on top of each other) is refused with a message and
    the curve keeps its last good shape.

    With ``ease in/out at the ends`` on (the default) the curve starts and
    ends at speed 0, ``d'(0) = d'(1) = 0``: ``MotionCurve(...,
    start_speed=0, end_speed=0)``. Off, the end speeds follow from the keys.

    Parameters
    ----------
    keys : array_like, shape (k, 2), optional
        Inner keys ``(time, distance)`` in ``(0, 1)``, times increasing.
    path : Curve or array_like of points, optional
        The path the dot travels (default a Catmull-Rom curve).
    time : float, default 0.35
    keep_monotone : bool, default True
    ease_ends : bool, default True
        Speed 0 at ``t = 0`` and ``t = 1`` (ease in / ease out).
    ticks : int, default 15
        Equal time steps marked on the path.
    style : {"default", "projector"}, optional
        ``"projector"``: larger fonts, lines and markers and colour-blind-safe
        colours, for the lecture hall (:mod:`splinekit.style`).
    """

    def __init__(
        self,
        keys: Any = None,
        path: Any = None,
        time: float = 0.35,
        keep_monotone: bool = True,
        ticks: int = 15,
        ease_ends: bool = True,
        style: str | None = None,
    ):
        keys = as_points(DEFAULT_KEYS if keys is None else keys, "keys", min_count=1, dims=(2,))
        if isinstance(path, Curve):
            if path.dim != 2:
                raise ValueError(f"path must be a 2-D curve, got {path.dim}-D")
            self.path = path
        else:
            self.path = CatmullRom(DEFAULT_PATH if path is None else path)
        ease_ends = bool(ease_ends)
        self._motion_of(keys, ease_ends)  # bad keys raise here, with the reason
        self._speed = ConstantSpeed(self.path)  # the path never changes: one table
        self._ticks = int(ticks)
        super().__init__(figsize=(9.0, 2.9), style=style)
        left = self.figure.add_axes((0.065, 0.15, 0.26, 0.78))
        middle = self.figure.add_axes((0.39, 0.15, 0.26, 0.78))
        right = self.figure.add_axes((0.68, 0.02, 0.31, 0.92))
        self.axes = (left, middle, right)
        for ax in (left, middle):
            ax.set_xlim(0, 1)
            ax.set_autoscale_on(False)
            ax.tick_params(labelsize=8)
            ax.locator_params(nbins=4)
            ax.set_xlabel(text("time"), fontsize=9, labelpad=1)
        left.set_ylim(-0.02, 1.02)
        left.set_ylabel(text("distance"), fontsize=9, labelpad=1)
        left.plot([0, 1], [0, 1], color="0.8", linewidth=1, linestyle=":")
        self._speed_limit = 3.0
        middle.set_ylim(0, self._speed_limit)
        middle.set_ylabel(text("speed"), fontsize=9, labelpad=1)
        middle.axhline(1.0, color="0.8", linewidth=1, linestyle=":")
        outline = self.path(plot.curve_samples(self.path, 32))
        fixed_limits(right, outline, margin=0.08)
        right.set_xticks([])
        right.set_yticks([])
        plot.curve(right, self.path, color="0.3", linewidth=1.2)

        first = self._motion_of(keys, ease_ends)
        # the inner keys move; the end keys (0, 0) and (1, 1) never do
        self.motion_curve = plot.motion_curve(left, first, keys)
        (self.end_keys,) = left.plot([0.0, 1.0], [0.0, 1.0])
        self.end_keys.update_from(self.motion_curve.keys)
        red = self.color("tab:red")
        (self.cursor,) = left.plot([], [], marker="o", markersize=7, color=red, zorder=5)
        (self.speed_line,) = middle.plot([], [], color=self.color("tab:green"), linewidth=1.8)
        (self.speed_cursor,) = middle.plot([], [], marker="o", markersize=6, color=red)
        self.path_ticks = plot.sample_ticks(right, self.path, self.path.knots, length=0.4,
                                            color=self.color("tab:purple"))
        (self.dot,) = right.plot([], [], marker="o", markersize=10, color=red,
                                 markeredgecolor="black", zorder=6)
        # the keys as W @ P with W the identity (while a key is held between
        # its neighbours, the kernel's keys instead); the rest from the kernel
        self._page_layer("keys", self.motion_curve.keys, target="keys",
                         vertices=lambda c, P: P, linear=lambda c: not c["held"])
        # all of it follows the keys: what a page without a kernel hides once they move
        for id, artist in (("motion", self.motion_curve.line), ("cursor", self.cursor),
                           ("speed", self.speed_line), ("speed-cursor", self.speed_cursor),
                           ("ticks", self.path_ticks.ticks), ("tick-dots", self.path_ticks.dots),
                           ("dot", self.dot)):
            self._page_layer(id, artist, target="keys")

        self._bind("time", slider(text("time"), as_real(time, "time"), 0.0, 1.0, 0.01))
        self._bind("keep_monotone", Checkbox(value=bool(keep_monotone),
                                             description=text("keep monotone")))
        self._bind("ease_ends", Checkbox(value=ease_ends,
                                         description=text("ease in/out at the ends")))
        self._start({"keys": keys, "time": float(time), "keep_monotone": bool(keep_monotone),
                     "ease_ends": ease_ends, "held": False})

    # -- public ---------------------------------------------------------------------
    @property
    def motion(self) -> MotionCurve:
        """The current motion curve."""
        return self._computed["motion"]

    @property
    def keys(self) -> np.ndarray:
        """The inner keys (time, distance), a copy."""
        return self._state["keys"].copy()

    @_in_its_language
    def move_key(self, index: int, xy: Any, preview: bool = False) -> bool:
        """Move inner key ``index`` to ``(time, distance)``.

        With ``keep monotone`` the key is held between its neighbours (and a
        note says so); otherwise a move that breaks monotonicity is refused.
        Returns False when refused; the curve keeps its last good state.
        """
        try:
            keys = self._state["keys"]
            index = as_index(index, "index", len(keys))
            xy = self._as_point(xy, "key", "keys")
            if self._state["keep_monotone"]:
                xy, held = self._hold(keys, index, xy)
            else:
                held = False
        except (TypeError, ValueError) as error:
            self._fail(error)
            return False
        moved = keys.copy()
        moved[index] = xy
        done = self._apply(preview=preview, keys=moved, held=held)
        if done and held:
            self._set_message(text("kept monotone: a key stays between its neighbours"))
        return done

    def _hold(self, keys: np.ndarray, index: int, xy: np.ndarray) -> tuple[np.ndarray, bool]:
        every = self._all_keys(keys)  # (0, 0), inner keys, (1, 1)
        before, after = every[index], every[index + 2]
        low_t, high_t = before[0] + MIN_GAP, after[0] - MIN_GAP
        if low_t > high_t:
            raise ValueError(text("no room between the neighbouring keys to move this key"))
        held = np.array([np.clip(xy[0], low_t, high_t), np.clip(xy[1], before[1], after[1])])
        return held, bool(np.any(np.abs(held - xy) > 1e-12))

    @staticmethod
    def _motion_of(keys: np.ndarray, ease_ends: bool) -> MotionCurve:
        """The curve through the inner keys; speed 0 at both ends when easing."""
        speed = 0.0 if ease_ends else None
        return MotionCurve(keys[:, 0], keys[:, 1], start_speed=speed, end_speed=speed)

    @staticmethod
    def _all_keys(keys: np.ndarray) -> np.ndarray:
        return np.vstack([[0.0, 0.0], keys, [1.0, 1.0]])

    # -- state -> picture -----------------------------------------------------------
    def _compute(self, state: dict[str, Any], preview: bool) -> dict[str, Any]:
        keys = as_finite_array(state["keys"], "keys")
        times = keys[:, 0]
        if np.any(np.diff(np.r_[0.0, times, 1.0]) < MIN_GAP):
            i = int(np.argmax(np.diff(np.r_[0.0, times, 1.0]) < MIN_GAP))
            raise ValueError(text(
                "keys must not sit on top of each other: key {key} is within {gap} in time of "
                "key {before} (times must increase)", key=i + 1, gap=f"{MIN_GAP:g}", before=i))
        motion = self._motion_of(keys, bool(state["ease_ends"]))  # refuses a non-monotone curve
        time = as_real(state["time"], "time")
        if not 0 <= time <= 1:
            raise ValueError(f"time must lie in [0, 1], got {time:g}")
        grid = self.motion_curve.samples
        speed = np.asarray(motion(grid, derivative=1), dtype=float)
        steps = np.linspace(0.0, 1.0, self._ticks)
        parameters = np.asarray(self._speed.parameter(np.clip(motion(np.append(steps, time)),
                                                              0, 1)), dtype=float)
        return {
            "motion": motion, "keys": self._all_keys(keys), "time": time,
            "held": bool(state.get("held", False)),
            "distance": float(motion(time)), "speed": speed, "speed_now": float(
                motion(time, derivative=1)),
            # parameters from the path's own arc-length table: in its domain
            "ticks": self.path(parameters[:-1], check=False),
            "tick_tangents": self.path(parameters[:-1], derivative=1, check=False),
            "dot": self.path(parameters[-1:], check=False)[0],
        }

    def _show(self, computed: dict[str, Any]) -> None:
        self.motion_curve.update(computed["motion"])  # the keys: a page layer
        time = computed["time"]
        self.cursor.set_data([time], [computed["distance"]])
        self.speed_line.set_data(self.motion_curve.samples, computed["speed"])
        self.speed_cursor.set_data([time], [computed["speed_now"]])
        self.path_ticks.set_points(computed["ticks"], computed["tick_tangents"])
        self.dot.set_data([computed["dot"][0]], [computed["dot"][1]])

    def _after(self, state: dict[str, Any], computed: dict[str, Any]) -> None:
        top = float(np.max(computed["speed"]))
        if top > self._speed_limit:  # a steep key: widen the speed axis once, full redraw
            self._speed_limit = float(np.ceil(top * 1.25))
            self.axes[1].set_ylim(0, self._speed_limit)
            self._stale_background = True

    def _targets(self):
        return [("keys", self.axes[0], self._state["keys"])]

    def _drag_to(self, name: str, index: int, xy: np.ndarray, preview: bool) -> bool:
        return self.move_key(index, xy, preview=preview)
