"""SamplingComparison: one curve sampled three ways, side by side: uniform
parameter steps, constant speed (arc length), and a motion curve.

Drawn by the page (see :mod:`.live`): the curves, the control polygons, the
uniform-parameter samples and the dot at that ``time`` are linear in the
control points (``W``: the curve's basis functions at those parameters),
so the page moves them as ``W @ P`` on every pointer move; the arc-length
and motion-curve samples, their dots and every tick across the curve (unit
normals: not linear) come from the kernel after each update, two messages
at a time.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import motion as motions
from .. import plot
from .._validation import as_points, as_real
from ..curve import Curve
from ..language import text
from ..speed import ConstantSpeed
from .controls import IntSlider, dropdown, slider
from .editor_kinds import EDITOR_KINDS, editor_kind, kind_options, remake_curve
from .figure import fixed_limits
from .live import LiveFigure

__all__ = ["SamplingComparison", "MOTIONS"]

#: Points spaced unevenly on purpose: uniform parameter steps bunch up on
#: the short segments and spread on the long ones.
DEFAULT_POINTS = np.array([[0.0, 0.0], [0.6, 2.2], [1.4, 3.0], [5.0, 3.4], [8.5, 1.2],
                           [9.2, 0.0]])

#: Motion curves offered for the third panel: key -> (label, motion).
MOTIONS = {
    "smoothstep": ("smoothstep (ease in/out)", motions.smoothstep),
    "sine": ("sine (ease in/out)", motions.sine),
    "constant-acceleration": ("constant acceleration (0.3, 0.7)",
                              motions.constant_acceleration(0.3, 0.7)),
    "linear": ("linear (constant speed)", motions.linear),
}

PANELS = ("uniform parameter", "arc length: constant speed", "arc length + motion curve")


def _panel_titles() -> tuple[str, str, str]:
    """:data:`PANELS` in the current language."""
    return (text("uniform parameter"), text("arc length: constant speed"),
            text("arc length + motion curve"))


def _motion_label(key: str, label: str) -> str:
    """The menu's label of the motion ``key`` in the current language."""
    labels = {"smoothstep": text("smoothstep (ease in/out)"), "sine": text("sine (ease in/out)"),
              "constant-acceleration": text("constant acceleration (0.3, 0.7)"),
              "linear": text("linear (constant speed)"), "custom": text("custom")}
    return labels.get(key, label)


def _motion_name(key: str, label: str) -> str:
    """The motion ``key``'s name in the third panel's title, in the current language."""
    names = {"smoothstep": text("smoothstep"), "sine": text("sine"),
             "constant-acceleration": text("constant acceleration"), "linear": text("linear"),
             "custom": text("custom")}
    return names.get(key, label.split(" (")[0])


class SamplingComparison(LiveFigure):
    """The same curve sampled by parameter, by arc length and by a motion curve.

    Left: ``n`` points at uniform parameter steps ``t_k = k / (n - 1)``
    (scaled to the domain); middle: ``n`` points at equal arc length, the
    constant-speed sampling (:class:`~splinekit.ConstantSpeed`, table and
    Newton steps); right: the arc length follows a motion curve,
    ``s_k = r(tau_k) * length`` (ease in / ease out bunches the points at the
    ends). The ``time`` slider moves one dot along each panel with its
    strategy: compare where the three dots are at the same time. Drag a
    control point in any panel; all three follow.

    Parameters
    ----------
    points : array_like, shape (n, 2), optional
        Control points; ignored when ``curve`` is given.
    kind : str, default "catmull-rom"
        Curve type (a key of :data:`~splinekit.widgets.CURVE_KINDS`).
    curve : Curve, optional
        A ready 2-D curve (then the points cannot be dragged).
    n : int, default 15
        Number of samples.
    motion : str or callable, default "smoothstep"
        A key of :data:`MOTIONS`, or any motion curve (shown as "custom").
    time : float, default 0.3
    style : {"default", "projector"}, optional
        ``"projector"``: larger fonts, lines and markers and colour-blind-safe
        colours, for the lecture hall (:mod:`splinekit.style`).
    """

    def __init__(
        self,
        points: Any = None,
        kind: str = "catmull-rom",
        curve: Curve | None = None,
        n: int = 15,
        motion: Any = "smoothstep",
        time: float = 0.3,
        style: str | None = None,
    ):
        self.motions = dict(MOTIONS)
        if not isinstance(motion, str):
            motions.as_motion(motion)  # a TypeError names what a motion must be
            self.motions["custom"] = ("custom", motion)
            motion = "custom"
        if motion not in self.motions:
            raise ValueError(f"motion must be one of {', '.join(self.motions)}; got {motion!r}")
        if curve is not None:
            if not isinstance(curve, Curve) or curve.dim != 2:
                raise TypeError("curve must be a 2-D splinekit curve")
            points = np.asarray(curve.points, dtype=float)
            self._fixed_curve = curve
        else:
            points = as_points(DEFAULT_POINTS if points is None else points, "points",
                               dims=(2,))
            self._fixed_curve = None
            editor_kind(kind).make(points)  # bad kind or point count raises here
        super().__init__(figsize=(9.0, 2.45), style=style)
        self._speed_cache: tuple[bytes, str, ConstantSpeed] | None = None
        self.axes = []
        first = editor_kind(kind).make(points) if curve is None else curve
        outline = first(plot.curve_samples(first, 32))
        colors = [self.color(c) for c in ("tab:blue", "tab:green", "tab:purple")]
        self.curves, self.polygons, self.ticks, self.dots = [], [], [], []
        for k, title in enumerate(_panel_titles()):
            ax = self.figure.add_axes((0.01 + k * 0.33, 0.02, 0.31, 0.85))
            ax.set_title(title, fontsize=9, pad=3)
            fixed_limits(ax, np.vstack([points, outline]), margin=0.06)
            ax.set_xticks([])
            ax.set_yticks([])
            self.axes.append(ax)
            self.polygons.append(plot.control_polygon(ax, points, markersize=5, alpha=0.6))
            self.curves.append(plot.curve(ax, first, per_segment=48, color="0.25",
                                          linewidth=1.2))
            self.ticks.append(plot.sample_ticks(ax, first, first.knots, length=0.35,
                                                color=colors[k]))
            (dot,) = ax.plot([], [], marker="o", markersize=10, color=colors[k],
                             markeredgecolor="black", zorder=6)
            self.dots.append(dot)
        self._declare_layers()
        if curve is not None:
            for polygon in self.polygons:
                polygon.set_visible(False)

        self._bind("n", IntSlider(value=n, min=2, max=60, description=text("samples n")))
        self._bind("time", slider(text("time"), as_real(time, "time"), 0.0, 1.0, 0.01))
        options = [(_motion_label(key, label), key) for key, (label, _) in self.motions.items()]
        self._bind("motion", dropdown(text("motion"), options, motion))
        self._bind("kind", dropdown(text("curve"), kind_options(), kind,
                                    disabled=curve is not None))
        self._start({"points": points, "kind": kind, "n": n, "time": float(time),
                     "motion": motion})

    def _declare_layers(self) -> None:
        """Per panel: polygon, curve, and (left panel) the uniform samples and
        their dot as ``W @ P``; the other samples, dots and all ticks from
        the kernel. A given curve has no draggable points: its layers are
        the kernel's (``P`` is None)."""
        kind = lambda c: c["kind"]  # noqa: E731
        on = self._on_curve
        for k in range(len(self.axes)):
            per_segment = self.curves[k].per_segment
            self._page_layer(f"polygon-{k}", self.polygons[k].line,
                             vertices=lambda c, P: c["points"] if P is None else P)
            self._page_layer(f"curve-{k}", self.curves[k].line, key=kind, vertices=lambda c, P,
                             n=per_segment: on(c, P, plot.curve_samples(c["curve"], n)))
            self._page_layer(f"ticks-{k}", self.ticks[k].ticks)
        self._page_layer("samples-0", self.ticks[0].dots, key=lambda c: (c["kind"], c["n"]),
                         vertices=lambda c, P: on(c, P, c["parameters"][0][:-1]))
        self._page_layer("dot-0", self.dots[0], key=lambda c: (c["kind"], c["time"]),
                         vertices=lambda c, P: on(c, P, c["parameters"][0][-1:]))
        for k in (1, 2):
            self._page_layer(f"samples-{k}", self.ticks[k].dots)
            self._page_layer(f"dot-{k}", self.dots[k])

    @staticmethod
    def _on_curve(computed: dict[str, Any], points: np.ndarray | None, t: Any) -> np.ndarray:
        """The curve at the parameters ``t`` (inside its domain): the one shown
        for the state's points (or a given curve's), else (unit points, for
        ``W``) the same kind's on ``points``, on the trusted path."""
        if points is None or points is computed["points"]:
            curve = computed["curve"]
        else:
            curve = EDITOR_KINDS[computed["kind"]].make(points, check=False)
        return curve(np.asarray(t, dtype=float), check=False)

    # -- public -------------------------------------------------------------------
    def move_point(self, index: int, xy: Any, preview: bool = False) -> bool:
        """Move control point ``index`` to ``xy`` in all three panels."""
        if self._fixed_curve is not None:
            self._fail(ValueError("this comparison shows a given curve; its points are fixed"))
            return False
        return self._move_state_point(index, xy, preview)

    def samples(self) -> dict[str, np.ndarray]:
        """The sample points of each panel, by panel title."""
        return {title: self._computed["samples"][k].copy() for k, title in enumerate(PANELS)}

    def dot_positions(self) -> np.ndarray:
        """The three moving dots, shape (3, 2)."""
        return self._computed["dots"].copy()

    # -- state -> picture ---------------------------------------------------------
    def _speed(self, curve: Curve, points: np.ndarray, kind: str, preview: bool):
        key = (points.tobytes(), kind)
        cached = self._speed_cache
        if cached is not None and cached[0] == key and (preview or cached[1] == 64):
            return cached[2]
        # a coarser starting table while dragging; Newton steps keep it exact
        steps = 16 if preview else 64
        speed = ConstantSpeed(curve, steps=steps)
        self._speed_cache = (key, steps, speed)
        return speed

    def _compute(self, state: dict[str, Any], preview: bool) -> dict[str, Any]:
        points, kind = state["points"], state["kind"]
        curve = self._fixed_curve or remake_curve(kind, points, self._computed)
        n = int(state["n"])
        if n < 2:
            raise ValueError(f"n must be at least 2 samples, got {n}")
        time = as_real(state["time"], "time")
        if not 0 <= time <= 1:
            raise ValueError(f"time must lie in [0, 1], got {time:g}")
        if state["motion"] not in self.motions:
            raise ValueError(f"motion must be one of {', '.join(self.motions)}")
        motion = motions.as_motion(self.motions[state["motion"]][1])
        speed = self._speed(curve, points, kind, preview)
        start, end = curve.domain
        tau = np.linspace(0.0, 1.0, n)
        eased = np.asarray(motion(np.append(tau, time)), dtype=float)
        parameters = [
            start + np.append(tau, time) * (end - start),
            np.asarray(speed.parameter(np.append(tau, time)), dtype=float),
            np.asarray(speed.parameter(np.clip(eased, 0.0, 1.0)), dtype=float),
        ]
        # parameters in the domain (uniform steps, the solver's answers)
        values = [curve(t, check=False) for t in parameters]
        derivatives = [curve(t[:-1], derivative=1, check=False) for t in parameters]
        return {
            "curve": curve, "points": points, "kind": kind, "n": n, "time": time,
            "parameters": parameters,
            "samples": [v[:-1] for v in values], "derivatives": derivatives,
            "dots": np.array([v[-1] for v in values]), "motion": state["motion"],
        }

    def _show(self, computed: dict[str, Any]) -> None:
        self.ticks[0].set_ticks(computed["samples"][0], computed["derivatives"][0])
        for k in (1, 2):
            self.ticks[k].set_points(computed["samples"][k], computed["derivatives"][k])
            dot = computed["dots"][k]
            self.dots[k].set_data([dot[0]], [dot[1]])
        key = computed["motion"]
        label = _motion_name(key, self.motions[key][0])
        self._set_static(self.axes[2].title, text("motion curve: {motion}", motion=label))

    def _targets(self):
        if self._fixed_curve is not None:
            return []
        return [("points", ax, self._state["points"]) for ax in self.axes]

    def _drag_to(self, name: str, index: int, xy: np.ndarray, preview: bool) -> bool:
        return self.move_point(index, xy, preview=preview)
