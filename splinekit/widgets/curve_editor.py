"""CurveEditor: drag control points and watch every curve type of the lecture
follow, with its control polygon, convex hull, joints and continuity."""

from __future__ import annotations

import math
from typing import Any

import ipywidgets as widgets
import numpy as np

from .. import kinds, plot
from .._validation import as_index, as_points, as_real, as_xy
from ..continuity import continuity
from ..kinds import KINDS
from ..segments import PiecewisePolynomial
from ._base import LiveFigure, dropdown, fixed_limits, slider

__all__ = ["CurveEditor", "CURVE_KINDS", "make_curve", "continuity_order"]

#: Seven points (3k + 1 with k = 2, so every curve type accepts them).
DEFAULT_POINTS = np.array(
    [[0.5, 1.0], [2.0, 4.5], [4.0, 5.0], [5.0, 2.5], [6.5, 0.8], [8.5, 2.0], [9.5, 5.0]]
)

#: Curve types: key -> label shown in the dropdown (every kind of the registry
#: but the straight segments).
CURVE_KINDS = {name: kind.label for name, kind in KINDS.items() if name != "linear"}

#: Step of the x / y sliders.
COORDINATE_STEP = 0.01

#: Figure width and the range of its height (inches at 100 dpi), and the
#: margins around the axes (left, bottom, right, top; inches).
FIGURE_WIDTH, MIN_HEIGHT, MAX_HEIGHT = 6.4, 2.8, 4.4
_MARGINS = (0.384, 0.264, 0.256, 0.176)


def _figure_height(points: np.ndarray, margin: float = 0.12, room: float = 0.25) -> float:
    """A figure height (inches) for ``points`` at equal aspect: the axes hold
    their width with ``margin`` on each side and their height with ``room``
    on each side (to drag a point up or down), within MIN_HEIGHT and
    MAX_HEIGHT; flat keys get a flat figure instead of empty bands."""
    low, high = points.min(axis=0), points.max(axis=0)
    span = np.maximum(high - low, 1e-9)
    width = FIGURE_WIDTH - _MARGINS[0] - _MARGINS[2]
    scale = span[0] * (1 + 2 * margin) / width  # data units per inch
    height = span[1] * (1 + 2 * room) / scale + _MARGINS[1] + _MARGINS[3]
    return round(float(np.clip(height, MIN_HEIGHT, MAX_HEIGHT)), 2)  # whole pixels

_SUPERSCRIPT = str.maketrans("0123456789-", "⁰¹²³⁴⁵⁶⁷⁸⁹⁻")


def _grid_range(limits: tuple[float, float], step: float = COORDINATE_STEP) -> tuple[float, float]:
    """``limits`` widened to multiples of ``step``."""
    low, high = sorted(limits)
    return math.floor(low / step) * step, math.ceil(high / step) * step


def make_curve(
    kind: str, points: Any, tension: float = 0.0, continuity: float = 0.0, bias: float = 0.0
):
    """The curve of type ``kind`` (a key of :data:`CURVE_KINDS`) on ``points``."""
    return kinds.make_curve(kind, points, tension=tension, continuity=continuity, bias=bias)


def continuity_order(curve: Any, highest: int = 2) -> np.ndarray:
    """The order ``k`` of ``C^k`` at each interior joint (up to ``highest``).

    A jump counts as zero when it is below ``1e-9`` of the size of that
    derivative at the joint (rounding, not a corner).
    """
    jumps = continuity(curve, highest + 1)
    if jumps.size == 0:
        return np.zeros(0, dtype=int)
    joints = np.arange(curve.segments - 1)
    scale = np.stack(
        [np.linalg.norm(curve.evaluate_segment(joints, np.ones(len(joints)), d), axis=1)
         for d in range(highest + 1)], axis=1,
    )
    smooth = jumps <= 1e-9 * (1.0 + scale)
    # number of leading True per joint: C^k needs derivatives 0..k continuous
    return np.argmin(np.hstack([smooth, np.zeros((len(smooth), 1), bool)]), axis=1) - 1


def _readout(curve: Any) -> str:
    if not isinstance(curve, PiecewisePolynomial) or curve.segments < 2:
        return "one polynomial piece: C∞"
    orders = continuity_order(curve)
    if np.all(orders == orders[0]):
        k = int(orders[0])
        return "not continuous at the joints" if k < 0 else (
            f"C{str(k).translate(_SUPERSCRIPT)} at every joint"
            + (" (checked to 2nd derivative)" if k == 2 else "")
        )
    return "joints: " + "  ".join(
        "—" if k < 0 else f"C{str(int(k)).translate(_SUPERSCRIPT)}" for k in orders
    )


class CurveEditor(LiveFigure):
    """Drag the control points of any curve type of the lecture.

    Controls -> input -> algorithm -> output: choose the curve type (and
    T, C, B for Kochanek-Bartels), drag a point with the mouse (or pick it
    with the ``point`` slider and move it with ``x`` / ``y`` where no mouse
    events arrive), and the curve, its control polygon, convex hull, joints
    and the continuity readout (``sk.continuity``) follow. The ``t`` slider
    marks the curve point ``r(t)`` with its tangent ``r'(t) / 3``, and for
    Bézier curves de Casteljau's construction at that ``t``.

    Parameters
    ----------
    points : array_like, shape (n, 2), optional
        Control points; default seven points (3k + 1, so every type fits).
    kind : str, default "catmull-rom"
        A key of :data:`CURVE_KINDS`.
    tension, continuity, bias : float, default 0
        Kochanek-Bartels parameters, each in [-1, 1].
    t : float, optional
        Marked parameter; default the middle of the domain.
    overlays : iterable of str, optional
        Among "polygon", "hull", "joints", "readout", "construction";
        default all but "hull".
    canvas : None, "agg" or "ipympl"
        Canvas to draw on; default: follow the matplotlib backend.

    Attributes
    ----------
    widget : ipywidgets.VBox
        What the notebook displays.
    figure : matplotlib.figure.Figure
    controls : dict of ipywidgets
    """

    OVERLAYS = ("polygon", "hull", "joints", "readout", "construction")

    def __init__(
        self,
        points: Any = None,
        kind: str = "catmull-rom",
        tension: float = 0.0,
        continuity: float = 0.0,
        bias: float = 0.0,
        t: float | None = None,
        overlays: Any = ("polygon", "joints", "readout", "construction"),
        canvas: str | None = None,
    ):
        points = as_points(DEFAULT_POINTS if points is None else points, "points",
                           min_count=2, dims=(2,))
        if kind not in CURVE_KINDS:
            raise ValueError(f"kind must be one of {', '.join(CURVE_KINDS)}; got {kind!r}")
        shown = set(overlays)
        unknown = shown - set(self.OVERLAYS)
        if unknown:
            raise ValueError(
                f"overlays must be among {', '.join(self.OVERLAYS)}; got {sorted(unknown)}"
            )
        height = _figure_height(points)
        super().__init__(figsize=(FIGURE_WIDTH, height), canvas=canvas)
        curve = make_curve(kind, points, tension, continuity, bias)
        start, end = curve.domain
        t = (start + end) / 2 if t is None else as_real(t, "t")

        bottom, top = _MARGINS[1] / height, _MARGINS[3] / height
        ax = self.figure.add_axes((_MARGINS[0] / FIGURE_WIDTH, bottom,
                                   1 - (_MARGINS[0] + _MARGINS[2]) / FIGURE_WIDTH,
                                   1 - bottom - top))
        self.ax = ax
        ax.set_aspect("equal", adjustable="box")
        fixed_limits(ax, points, margin=0.12)
        ax.tick_params(labelsize=8)
        ax.locator_params(nbins=5)
        self.hull = plot.convex_hull(ax, points)
        self.polygon = plot.control_polygon(ax, points, zorder=3)
        self.curve = plot.curve(ax, curve, per_segment=64, zorder=2)
        (self.joints,) = ax.plot([], [], linestyle="none", marker="D", markersize=5,
                                 color="tab:orange", zorder=4)
        (self.selected,) = ax.plot([], [], linestyle="none", marker="o", markersize=13,
                                   markerfacecolor="none", markeredgecolor="tab:red",
                                   markeredgewidth=1.5, zorder=5)
        self.skeleton = plot.de_casteljau(ax, points[: max(len(points), 2)], 0.5)
        self.tangent = plot.tangents(ax, curve, [t], zorder=6)
        (self.marker,) = ax.plot([], [], linestyle="none", marker="o", markersize=7,
                                 color="tab:red", zorder=6)
        self.text = plot.readout(ax, 0.02, 0.98, "")
        # the readout changes rarely (type, T/C/B): part of the background
        self._animate(self.hull, self.polygon, self.curve, self.joints, self.selected,
                      self.skeleton, self.tangent, self.marker)

        options = [(label, key) for key, label in CURVE_KINDS.items()]
        self._bind("kind", dropdown("curve", options, kind), full=False)
        self._bind("tension", slider("T", tension, -1, 1, 0.05))
        self._bind("continuity", slider("C", continuity, -1, 1, 0.05))
        self._bind("bias", slider("B", bias, -1, 1, 0.05))
        self._bind("t", slider("t", t, start, end, 0.01))
        self._bind("selected", widgets.IntSlider(value=0, min=0, max=len(points) - 1,
                                                 description="point",
                                                 layout=widgets.Layout(width="260px")))
        # x / y show the picked point; they step by 0.01 from a multiple of
        # 0.01, so their readouts round the point's coordinates
        (low_x, high_x), (low_y, high_y) = _grid_range(ax.get_xlim()), _grid_range(ax.get_ylim())
        self.controls["x"] = slider("x", points[0, 0], low_x, high_x, COORDINATE_STEP)
        self.controls["y"] = slider("y", points[0, 1], low_y, high_y, COORDINATE_STEP)
        self._listen(self.controls["x"], lambda value: self._coordinate(0, value))
        self._listen(self.controls["y"], lambda value: self._coordinate(1, value))
        self._bind("overlays", widgets.SelectMultiple(
            options=list(self.OVERLAYS), value=tuple(o for o in self.OVERLAYS if o in shown),
            description="show", rows=len(self.OVERLAYS),
            layout=widgets.Layout(width="220px")), to_state=frozenset,
            from_state=lambda v: tuple(o for o in self.OVERLAYS if o in v))
        self._start({
            "points": points, "kind": kind, "tension": float(tension),
            "continuity": float(continuity), "bias": float(bias), "t": float(t),
            "selected": 0, "overlays": frozenset(shown),
        })

    # -- public actions ---------------------------------------------------------
    def move_point(self, index: int, xy: Any, preview: bool = False) -> bool:
        """Move control point ``index`` to ``xy``; like a drag.

        Returns False (and shows the reason in the widget) when the move is
        refused; the figure then keeps its last good state.
        """
        try:
            index, xy = self._check_move(index, xy)
        except (TypeError, ValueError) as error:
            self._fail(error)
            return False
        points = self._state["points"].copy()
        points[index] = xy
        if not self._apply(preview=preview, points=points, selected=index):
            return False
        self._keep_in_view(xy)
        return True

    def _keep_in_view(self, xy: np.ndarray) -> None:
        """A point moved (programmatically) outside the fixed limits: widen
        them once, a full redraw."""
        (x0, x1), (y0, y1) = self.ax.get_xlim(), self.ax.get_ylim()
        if x0 <= xy[0] <= x1 and y0 <= xy[1] <= y1:
            return
        fixed_limits(self.ax, np.vstack([self._state["points"], [[x0, y0], [x1, y1]]]),
                     margin=0.05)
        index = self._state["selected"]
        for axis, name in enumerate("xy"):
            low, high = _grid_range((self.ax.get_xlim(), self.ax.get_ylim())[axis])
            self._put(self.controls[name], float(self._state["points"][index, axis]),
                      min=low, max=high)
        self._refresh(full=True)

    def set_kind(self, kind: str) -> bool:
        """Switch the curve type (a key of :data:`CURVE_KINDS`)."""
        return self._apply(kind=kind)

    @property
    def points(self) -> np.ndarray:
        """The current control points (a copy)."""
        return self._state["points"].copy()

    @property
    def current_curve(self):
        """The curve currently drawn."""
        return self._frame["curve"]

    def _check_move(self, index: Any, xy: Any) -> tuple[int, np.ndarray]:
        return as_index(index, "index", len(self._state["points"])), as_xy(xy)

    # -- state -> picture ------------------------------------------------------
    def _compute(self, state: dict[str, Any], preview: bool) -> dict[str, Any]:
        kind = state["kind"]
        points = state["points"]
        curve = make_curve(kind, points, state["tension"], state["continuity"], state["bias"])
        start, end = curve.domain
        t = float(np.clip(state["t"], start, end))
        frame: dict[str, Any] = {
            "curve": curve, "t": t, "domain": (start, end), "points": points,
            "selected": min(state["selected"], len(points) - 1), "shown": state["overlays"],
            "point": curve(t),
        }
        knots = np.asarray(curve.knots)
        frame["joints"] = curve(knots[1:-1]) if len(knots) > 2 else np.empty((0, 2))
        # while dragging, the continuity class keeps its last value (computed on release)
        last = self._frame
        frame["readout"] = last["readout"] if preview and last else _readout(curve)
        frame["skeleton"] = None
        if kind == "bezier":
            frame["skeleton"], frame["local"] = points, t
        elif kind == "bezier-spline":
            piece = min(int(t), curve.segments - 1)
            frame["skeleton"], frame["local"] = points[3 * piece : 3 * piece + 4], t - piece
        return frame

    def _show(self, frame: dict[str, Any]) -> None:
        points, shown, curve = frame["points"], frame["shown"], frame["curve"]
        self.curve.update(curve)
        self.polygon.update(points)
        self.hull.update(points)
        self.joints.set_data(frame["joints"][:, 0], frame["joints"][:, 1])
        selected = frame["selected"]
        self.selected.set_data([points[selected, 0]], [points[selected, 1]])
        self.tangent.update(curve, [frame["t"]])
        self.marker.set_data([frame["point"][0]], [frame["point"][1]])
        if frame["skeleton"] is not None:
            self.skeleton.update(frame["skeleton"], frame["local"])
        self._set_static(self.text, frame["readout"], "readout" in shown)
        self.polygon.set_visible("polygon" in shown)
        self.hull.set_visible("hull" in shown)
        self.joints.set_visible("joints" in shown)
        construction = "construction" in shown
        self.tangent.set_visible(construction)
        self.marker.set_visible(construction)
        self.skeleton.set_visible(construction and frame["skeleton"] is not None)

    def _apply(self, preview: bool = False, full: bool = False, **changes: Any) -> bool:
        kind = changes.get("kind", self._state.get("kind"))
        if self._frame is not None and kind != self._state["kind"] and "t" not in changes:
            # keep the marked point at the same fraction of the new domain
            old_start, old_end = self._frame["domain"]
            fraction = (self._state["t"] - old_start) / (old_end - old_start)
            try:
                start, end = make_curve(kind, self._state["points"]).domain
                changes["t"] = start + fraction * (end - start)
            except Exception:  # the update itself reports why this kind does not fit
                pass
        return super()._apply(preview=preview, full=full, **changes)

    def _sync_extra(self) -> None:
        state, frame = self._state, self._frame
        start, end = frame["domain"]
        self._put(self.controls["t"], frame["t"], min=start, max=end)
        kb = state["kind"] == "kochanek-bartels"
        for name in ("tension", "continuity", "bias"):
            self.controls[name].disabled = not kb
        points = state["points"]
        self.controls["selected"].max = len(points) - 1
        index = frame["selected"]
        self._put(self.controls["x"], float(points[index, 0]))
        self._put(self.controls["y"], float(points[index, 1]))

    def _coordinate(self, axis: int, value: float) -> None:
        index = self._state["selected"]
        xy = self._state["points"][index].copy()
        xy[axis] = value
        self.move_point(index, xy)

    # -- dragging ----------------------------------------------------------------
    def _targets(self):
        return [("points", self.ax, self._state["points"])]

    def _picked(self, name: str, index: int) -> None:
        self._apply(selected=index)

    def _drag_to(self, name: str, index: int, xy: np.ndarray, preview: bool) -> bool:
        return self.move_point(index, xy, preview=preview)

    def _controls_box(self) -> widgets.Widget:
        c = self.controls
        left = widgets.VBox([c["kind"], c["tension"], c["continuity"], c["bias"]])
        middle = widgets.VBox([c["t"], c["selected"], c["x"], c["y"]])
        return widgets.HBox([left, middle, c["overlays"]],
                            layout=widgets.Layout(flex_flow="row wrap"))
