"""CurveEditor: drag control points and watch every curve type of the lecture
follow, with its control polygon, convex hull, joints and continuity.

Drawn by the page (see :mod:`.live`): the curve, the control polygon and
points, the selected ring, the joints, the de Casteljau skeleton at ``t``,
the marked point and its tangent are all linear in the control points, so
the page draws them as ``W @ P`` on every pointer move; the page computes
the convex hull itself; the continuity readout is the kernel's, sent after
each update (a drag's: on its release); the axes are the background.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .. import plot
from .._validation import as_index, as_points, as_real
from ..bezier import Bezier
from ..continuity import continuity
from ..language import text
from ..segments import PiecewisePolynomial
from .controls import Control, IntSlider, SelectMultiple, dropdown, slider
from .editor_kinds import (
    EDITOR_KINDS,
    MAX_POINTS,
    EditorKind,
    editor_kind,
    kind_options,
    remake_curve,
)
from .figure import fixed_limits
from .live import LiveFigure, _in_its_language

__all__ = ["CurveEditor", "continuity_order"]

#: Seven points (3k + 1 with k = 2, so every curve type accepts them).
DEFAULT_POINTS = np.array(
    [[0.5, 1.0], [2.0, 4.5], [4.0, 5.0], [5.0, 2.5], [6.5, 0.8], [8.5, 2.0], [9.5, 5.0]]
)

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


def _insertion(points: np.ndarray, xy: np.ndarray) -> int:
    """Where a new point ``xy`` goes: into the nearest edge of the control
    polygon, or before the first / after the last point when it lies
    beyond that end of its nearest edge."""
    a, b = points[:-1], points[1:]
    edge = b - a
    length2 = np.einsum("ij,ij->i", edge, edge)
    along = np.einsum("ij,ij->i", xy - a, edge) / np.where(length2 > 0, length2, 1.0)
    closest = a + np.clip(along, 0.0, 1.0)[:, None] * edge
    nearest = int(np.argmin(np.linalg.norm(closest - xy, axis=1)))
    if nearest == 0 and along[0] < 0:
        return 0
    if nearest == len(edge) - 1 and along[-1] > 1:
        return len(points)
    return nearest + 1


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
    """The continuity at the joints, in words (in the current language)."""
    if not isinstance(curve, PiecewisePolynomial) or curve.segments < 2:
        return text("one polynomial piece: C∞")
    orders = continuity_order(curve)
    if np.all(orders == orders[0]):
        k = int(orders[0])
        if k < 0:
            return text("not continuous at the joints")
        order = str(k).translate(_SUPERSCRIPT)
        if k == 2:
            return text("C{order} at every joint (checked to 2nd derivative)", order=order)
        return text("C{order} at every joint", order=order)
    return text("joints: {orders}", orders="  ".join(
        "—" if k < 0 else f"C{str(int(k)).translate(_SUPERSCRIPT)}" for k in orders
    ))


#: The overlays' labels in the current language (called when a menu is made).
_OVERLAY_LABELS = {
    "polygon": lambda: text("polygon"), "hull": lambda: text("hull"),
    "joints": lambda: text("joints"), "readout": lambda: text("readout"),
    "construction": lambda: text("construction"),
}


class CurveEditor(LiveFigure):
    """Drag the control points of any curve type of the lecture.

    Controls -> input -> algorithm -> output: choose the curve type (and
    T, C, B for Kochanek-Bartels), drag a point with the mouse, a finger or
    a pen (or select it with Tab or the ``point`` slider and move it with
    the arrow keys or ``x`` / ``y``), and the curve, its control polygon,
    convex hull, joints and the continuity readout (``sk.continuity``)
    follow. A double-click on empty canvas adds a point (into the nearest
    edge of the polygon; for the 3k+1 types it splits the nearest piece in
    two, same curve, three new points), a double-click on a point removes it
    (keys: Insert or ``+``, Delete or ``-``). The ``t`` slider marks the
    curve point ``r(t)`` with its tangent ``r'(t) / 3``, and for Bézier
    curves de Casteljau's construction at that ``t``.

    Parameters
    ----------
    points : array_like, shape (n, 2), optional
        Control points; default seven points (3k + 1, so every type fits).
    kind : str, default "catmull-rom"
        A key of :data:`CURVE_KINDS` (or of ``kinds``).
    tension, continuity, bias : float, default 0
        Kochanek-Bartels parameters, each in [-1, 1].
    t : float, optional
        Marked parameter; default the middle of the domain.
    overlays : iterable of str, optional
        Among "polygon", "hull", "joints", "readout", "construction";
        default all but "hull".
    kinds : dict of EditorKind, optional
        More curve types for the dropdown, ``{key: EditorKind(...)}``.
    style : {"default", "projector"}, optional
        ``"projector"``: larger fonts, lines and markers and colour-blind-safe
        colours, for the lecture hall (:mod:`splinekit.style`).

    Attributes
    ----------
    widget : PageCanvas
        What the notebook displays (controls, message line and figure).
    figure : matplotlib.figure.Figure
    controls : dict of splinekit.widgets.controls.Control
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
        kinds: dict[str, EditorKind] | None = None,
        style: str | None = None,
    ):
        self.kinds = dict(EDITOR_KINDS)
        for key, extra in (kinds or {}).items():
            if not isinstance(extra, EditorKind):
                raise TypeError(f"kinds[{key!r}] must be an EditorKind, got {type(extra).__name__}")
            self.kinds[str(key)] = extra
        points = as_points(DEFAULT_POINTS if points is None else points, "points",
                           min_count=2, dims=(2,))
        editor_kind(kind, self.kinds)
        shown = set(overlays)
        unknown = shown - set(self.OVERLAYS)
        if unknown:
            raise ValueError(
                f"overlays must be among {', '.join(self.OVERLAYS)}; got {sorted(unknown)}"
            )
        height = _figure_height(points)
        super().__init__(figsize=(FIGURE_WIDTH, height), style=style)
        curve = self._build(kind, points, (tension, continuity, bias))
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
                                 color=self.color("tab:orange"), zorder=4)
        (self.selected,) = ax.plot([], [], linestyle="none", marker="o", markersize=13,
                                   markerfacecolor="none",
                                   markeredgecolor=self.color("tab:red"),
                                   markeredgewidth=1.5, zorder=5)
        self.skeleton = None
        self._skeleton_for(len(points))
        self.tangent = plot.tangents(ax, curve, [t], zorder=6)
        (self.marker,) = ax.plot([], [], linestyle="none", marker="o", markersize=7,
                                 color=self.color("tab:red"), zorder=6)
        self.text = plot.readout(ax, 0.02, 0.98, "")  # the kernel's, after each release
        self._declare_layers()

        self._bind("kind", dropdown(text("curve"), kind_options(self.kinds), kind), full=False)
        self._bind("tension", slider("T", tension, -1, 1, 0.05))
        self._bind("continuity", slider("C", continuity, -1, 1, 0.05))
        self._bind("bias", slider("B", bias, -1, 1, 0.05))
        self._bind("t", slider("t", t, start, end, 0.01))
        self._bind("selected", IntSlider(value=0, min=0, max=len(points) - 1,
                                         description=text("point")))
        # x / y show the picked point; they step by 0.01 from a multiple of
        # 0.01, so their readouts round the point's coordinates
        (low_x, high_x), (low_y, high_y) = _grid_range(ax.get_xlim()), _grid_range(ax.get_ylim())
        self.controls["x"] = slider("x", points[0, 0], low_x, high_x, COORDINATE_STEP)
        self.controls["y"] = slider("y", points[0, 1], low_y, high_y, COORDINATE_STEP)
        self._listen(self.controls["x"], lambda value: self._coordinate(0, value))
        self._listen(self.controls["y"], lambda value: self._coordinate(1, value))
        self._bind("overlays", SelectMultiple(
            options=[(_OVERLAY_LABELS[o](), o) for o in self.OVERLAYS],
            value=tuple(o for o in self.OVERLAYS if o in shown),
            description=text("show")), to_state=frozenset,
            from_state=lambda v: tuple(o for o in self.OVERLAYS if o in v))
        self._start({
            "points": points, "kind": kind, "tension": float(tension),
            "continuity": float(continuity), "bias": float(bias), "t": float(t),
            "selected": 0, "overlays": frozenset(shown),
        })

    # -- what the page draws --------------------------------------------------------
    def _skeleton_for(self, count: int) -> None:
        """De Casteljau's skeleton for ``count`` points (made again, with as
        many levels as they need, when points are added or removed: what the
        page gets depends on the points, not on the counts they had before)."""
        if self.skeleton is not None:
            if len(self.skeleton.levels) == max(count, 2) - 2:
                return
            for artist in self.skeleton.artists:
                artist.remove()
            self._drop_layers("skeleton")
        dummy = np.column_stack([np.arange(float(max(count, 2))), np.zeros(max(count, 2))])
        self.skeleton = plot.de_casteljau(self.ax, dummy, 0.5)
        for artist in self.skeleton.artists:
            artist.set_visible(False)
        if "curve" in self._layers:  # after the first time: declare its layers again
            self._skeleton_layers()

    def _declare_layers(self) -> None:
        """Every moving artist, drawn by the page: linear in the points (as
        ``W @ P``, each from the construction that builds it), the selected
        ring, the hull (the page's own), and the continuity readout (the
        kernel's text, which follows the points when a drag is let go)."""
        curve_key = lambda c: (c["kind"], c["tcb"])  # noqa: E731
        at_t = lambda c: (c["kind"], c["tcb"], c["t"])  # noqa: E731
        linear = lambda c: c["linear"]  # noqa: E731
        on = self._on_curve
        tangent = self.tangent.ends
        self._page_layer("hull", self.hull.patch, follow="hull")
        self._page_layer("readout", self.text, follow="release")
        self._page_layer("polygon", self.polygon.line, vertices=lambda c, P: P)
        self._page_layer("curve", self.curve.line, key=curve_key, linear=linear,
                         vertices=lambda c, P: on(c, P, c["samples"]))
        self._page_layer("joints", self.joints, key=curve_key, linear=linear,
                         vertices=lambda c, P: on(c, P, c["knots"][1:-1]))
        self._page_layer("selected", self.selected, selected=True)
        self._page_layer("tangent", self.tangent.segments, key=at_t, linear=linear,
                         vertices=lambda c, P: np.vstack(tangent(self._curve(c, P), [c["t"]])))
        self._page_layer("tangent-tip", self.tangent.tips, key=at_t, linear=linear,
                         vertices=lambda c, P: tangent(self._curve(c, P), [c["t"]])[1])
        self._page_layer("marker", self.marker, key=at_t, linear=linear,
                         vertices=lambda c, P: on(c, P, [c["t"]]))
        self._skeleton_layers()

    def _skeleton_layers(self) -> None:
        """De Casteljau's levels at ``t`` (Bézier kinds: of the piece at
        ``t``), and the point they end in."""
        def level(k: int | None):
            def vertices(c, P):
                if c["local"] is None:  # no Bézier kind: nothing
                    return np.empty((0, P.shape[1]))
                piece = c["piece"]
                group = P if piece is None else P[3 * piece : 3 * piece + 4]
                stages = Bezier._checked(group)._de_casteljau(c["local"])[1:]
                if k is None:
                    return stages[-1]
                return stages[k] if k < len(stages) - 1 else np.empty((0, P.shape[1]))
            return vertices

        key = lambda c: (c["kind"], c["t"], c["piece"])  # noqa: E731
        bezier = lambda c: c["local"] is not None  # noqa: E731
        for k, line in enumerate(self.skeleton.levels):
            self._page_layer(f"skeleton-{k}", line, key=key, linear=bezier, vertices=level(k))
        self._page_layer("skeleton-point", self.skeleton.point, key=key, linear=bezier,
                         vertices=level(None))

    def _build(self, kind: str, points: Any, tcb: tuple = (0.0, 0.0, 0.0)):
        """The curve of ``kind`` on ``points``, checked."""
        return editor_kind(kind, self.kinds).make(points, tcb)

    def _curve(self, computed: dict, points: np.ndarray):
        """The curve of the computed kind and T, C, B on ``points``: the one
        computed for the state's points, else built on the trusted path
        (unit points, for ``W``)."""
        if points is computed["points"]:
            return computed["curve"]
        return self.kinds[computed["kind"]].make(points, computed["tcb"], check=False)

    def _on_curve(self, computed: dict, points: np.ndarray, t: Any) -> np.ndarray:
        """That curve at the parameters ``t`` (inside its domain), rows."""
        t = np.asarray(t, dtype=float)
        if t.size == 0:
            return np.empty((0, points.shape[1]))
        return self._curve(computed, points)(t, check=False)

    # -- public actions ---------------------------------------------------------
    def move_point(self, index: int, xy: Any, preview: bool = False) -> bool:
        """Move control point ``index`` to ``xy``; like a drag.

        Returns False (and shows the reason in the widget) when the move is
        refused: ``index`` not a point, ``xy`` not two finite numbers or
        further from the view than :attr:`REACH` times its size (a
        ValueError or TypeError in :attr:`last_error`); the figure then
        keeps its last good state. A point outside the view widens it.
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

    @_in_its_language
    def add_point(self, xy: Any, after: int | None = None) -> bool:
        """Add a control point, as a double-click at ``xy`` does (or the
        Insert key after point ``after``).

        Most types: the point ``xy`` goes into the nearest edge of the control
        polygon (before the first or after the last point when it lies beyond
        that end), or right after ``after``. The 3k+1 types (Bézier spline,
        piecewise cubic) take three points at a time: the piece nearest to
        ``xy`` (or the one after point ``after``) is split in two where the
        curve passes nearest, and the curve stays the same. Refused (with a
        message) beyond :data:`MAX_POINTS` points.
        """
        try:
            xy = self._as_point(xy)
            points = self._state["points"]
            kind = self.kinds[self._state["kind"]]
            if len(points) + kind.step > MAX_POINTS:
                raise ValueError(text("at most {count} points here; remove one first",
                                      count=MAX_POINTS))
            if kind.step == 1:
                index = (_insertion(points, xy) if after is None
                         else as_index(after, "after", len(points)) + 1)
                new = np.insert(points, index, xy, axis=0)
            elif kind.split is not None:
                piece, u = self._piece_near(xy, after)
                new = kind.split(points, piece, u)
                index = 3 * piece + 3
            else:
                raise ValueError(text("{kind} takes {counts}: points cannot be added",
                                      kind=kind.menu_label(), counts=kind.counts()))
        except (TypeError, ValueError) as error:
            self._fail(error)
            return False
        return self._apply(points=new, selected=index, t=self._same_fraction(len(new)))

    @_in_its_language
    def remove_point(self, index: int) -> bool:
        """Remove control point ``index``, as a double-click on it does (or
        the Delete key).

        The 3k+1 types remove a whole piece: a joint (every third point) with
        its two handles (the end joint with the two before or after it); a
        handle alone is refused. Refused too below the type's fewest points
        (4 for a B-spline or one cubic piece, 2 otherwise).
        """
        try:
            points = self._state["points"]
            index = as_index(index, "index", len(points))
            kind = self.kinds[self._state["kind"]]
            if len(points) - kind.step < kind.minimum:
                raise ValueError(text("{kind} needs {counts}: this point cannot go",
                                      kind=kind.menu_label(), counts=kind.counts()))
            if kind.step == 1:
                gone = [index]
            elif index % 3:
                raise ValueError(text(
                    "{kind} takes {counts}: remove a joint (points 0, 3, 6, ...) and its two "
                    "handles go with it", kind=kind.menu_label(), counts=kind.counts()))
            elif index == 0:
                gone = [0, 1, 2]
            elif index == len(points) - 1:
                gone = [index - 2, index - 1, index]
            else:
                gone = [index - 1, index, index + 1]
            new = np.delete(points, gone, axis=0)
        except (TypeError, ValueError) as error:
            self._fail(error)
            return False
        selected = min(gone[0], len(new) - 1)
        return self._apply(points=new, selected=selected, t=self._same_fraction(len(new)))

    def _piece_near(self, xy: np.ndarray, after: int | None) -> tuple[int, float]:
        curve = self._computed["curve"]
        if after is not None:
            return min(as_index(after, "after", len(self._state["points"])) // 3,
                       curve.segments - 1), 0.5
        samples = self._computed["samples"]
        nearest = int(np.argmin(np.linalg.norm(curve(samples) - xy, axis=1)))
        piece, local = curve.locate(samples[nearest])
        return int(piece), float(np.clip(local, 0.1, 0.9))

    def _same_fraction(self, count: int) -> float:
        """``t`` at the same fraction of the domain for ``count`` points."""
        start, end = self._computed["domain"]
        fraction = (self._state["t"] - start) / (end - start)
        try:
            dummy = np.column_stack([np.arange(float(count)), np.zeros(count)])
            new_start, new_end = self._build(self._state["kind"], dummy).domain
        except Exception:  # the update itself says why
            return self._state["t"]
        return new_start + fraction * (new_end - new_start)

    def _keep_in_view(self, xy: np.ndarray) -> None:
        """A point moved (programmatically) outside the fixed limits: widen
        them once, a new background."""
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
        return self._computed["curve"]

    def _check_move(self, index: Any, xy: Any) -> tuple[int, np.ndarray]:
        return as_index(index, "index", len(self._state["points"])), self._as_point(xy)

    # -- state -> picture ------------------------------------------------------
    def _compute(self, state: dict[str, Any], preview: bool) -> dict[str, Any]:
        kind = state["kind"]
        points = state["points"]
        tcb = (state["tension"], state["continuity"], state["bias"])
        entry = editor_kind(kind, self.kinds)
        if not entry.allows(len(points)):  # e.g. another kind from the menu
            raise ValueError(text("{kind} takes {counts}, not {count}", kind=entry.menu_label(),
                                  counts=entry.counts(), count=len(points)))
        # moved points were checked on the way in (_check_move)
        curve = remake_curve(kind, points, self._computed, tcb, self.kinds)
        start, end = curve.domain
        t = float(np.clip(state["t"], start, end))
        knots = np.asarray(curve.knots, dtype=float)
        computed: dict[str, Any] = {
            "curve": curve, "kind": kind, "tcb": tcb, "t": t,  # t: held in the domain
            "domain": (start, end), "points": points, "knots": knots,
            "linear": self.kinds[kind].linear,
            "samples": plot.curve_samples(curve, self.curve.per_segment),
            "selected": min(state["selected"], len(points) - 1), "shown": state["overlays"],
        }
        # while dragging, the continuity class keeps its last value (computed on release)
        last = self._computed
        computed["readout"] = last["readout"] if preview and last else _readout(curve)
        computed["piece"] = computed["local"] = None  # de Casteljau: piece, local t
        if kind == "bezier":
            computed["local"] = t
        elif kind == "bezier-spline":
            computed["piece"] = min(int(t), curve.segments - 1)
            computed["local"] = t - computed["piece"]
        return computed

    def _show(self, computed: dict[str, Any]) -> None:
        """The hull, the readout's text and what is shown; the other page
        layers' data follow from their declarations (``_declare_layers``)."""
        points, shown = computed["points"], computed["shown"]
        self._skeleton_for(len(points))
        self.hull.update(points, check=False)  # the state's points, checked on the way in
        self.text.set_text(computed["readout"])
        self.text.set_visible("readout" in shown)
        self.polygon.set_visible("polygon" in shown)
        self.hull.set_visible("hull" in shown)
        self.joints.set_visible("joints" in shown)
        construction = "construction" in shown
        self.tangent.set_visible(construction)
        self.marker.set_visible(construction)
        self.skeleton.set_visible(construction and computed["local"] is not None)

    def _apply(self, preview: bool = False, full: bool = False, **changes: Any) -> bool:
        kind = changes.get("kind", self._state.get("kind"))
        if self._computed is not None and kind != self._state["kind"] and "t" not in changes:
            # keep the marked point at the same fraction of the new domain
            old_start, old_end = self._computed["domain"]
            fraction = (self._state["t"] - old_start) / (old_end - old_start)
            try:
                start, end = self._build(kind, self._state["points"]).domain
                changes["t"] = start + fraction * (end - start)
            except Exception:  # the update itself reports why this kind does not fit
                pass
        return super()._apply(preview=preview, full=full, **changes)

    def _sync_extra(self) -> None:
        state, computed = self._state, self._computed
        start, end = computed["domain"]
        self._put(self.controls["t"], computed["t"], min=start, max=end)
        kb = state["kind"] == "kochanek-bartels"
        for name in ("tension", "continuity", "bias"):
            self.controls[name].disabled = not kb
        points = state["points"]
        self._put(self.controls["selected"], computed["selected"], max=len(points) - 1)
        index = computed["selected"]
        self._put(self.controls["x"], float(points[index, 0]))
        self._put(self.controls["y"], float(points[index, 1]))

    def _coordinate(self, axis: int, value: float) -> None:
        index = self._state["selected"]
        xy = self._state["points"][index].copy()
        xy[axis] = value
        self.move_point(index, xy)

    # -- input ----------------------------------------------------------------------
    def _targets(self):
        return [("points", self.ax, self._state["points"])]

    def _selected(self, name: str) -> int | None:
        return self._computed["selected"] if self._computed is not None else None

    def _key_step(self) -> tuple[float, float]:
        return (10 * COORDINATE_STEP, 10 * COORDINATE_STEP)

    def _picked(self, name: str, index: int) -> None:
        self._apply(selected=index)

    def _drag_to(self, name: str, index: int, xy: np.ndarray, preview: bool) -> bool:
        return self.move_point(index, xy, preview=preview)

    def _add_point(self, name: str, xy: np.ndarray, after: int | None) -> bool:
        return self.add_point(xy, after)

    def _remove_point(self, name: str, index: int) -> bool:
        return self.remove_point(index)

    def _controls_box(self) -> list[list[Control]]:
        c = self.controls
        return [[c["kind"], c["tension"], c["continuity"], c["bias"]],
                [c["t"], c["selected"], c["x"], c["y"]], [c["overlays"]]]

