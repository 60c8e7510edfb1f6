"""Matplotlib helpers for the lecture's pictures, built to be updated in place.

Every helper draws one construction on an existing ``Axes`` and returns a
small object holding its artists. Calling ``.update(...)`` on that object
moves the artists with ``set_data`` (nothing is removed or re-created), so a
live figure changes in a fraction of a millisecond and never rebuilds
itself. The helpers never change axis limits after the first draw; a widget
fixes its limits once.

>>> fig, ax = plt.subplots()
>>> drawn = curve(ax, sk.CatmullRom(points))
>>> polygon = control_polygon(ax, points)
>>> drawn.update(sk.CatmullRom(moved)); polygon.update(moved)

Each returned object has ``.artists`` (everything it drew), and
``set_visible`` / ``set_animated`` acting on all of them.

:func:`subplots` and :func:`figure` make figures in a style, e.g.
``subplots(figsize=(6, 3), style="projector")`` for the lecture hall
(larger fonts, lines and markers, colour-blind-safe colours; see
:mod:`splinekit.style`); the helpers draw on them in the style's colours.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from matplotlib import cbook
from matplotlib.axes import Axes
from matplotlib.collections import LineCollection
from matplotlib.lines import Line2D
from matplotlib.patches import Polygon
from matplotlib.text import Text

from . import style as styles
from ._validation import as_finite_array, as_parameter, as_points, as_real
from .basis import blending
from .bezier import Bezier
from .bspline import BSpline
from .curve import Curve

__all__ = [
    "ArcLengthTableArtists",
    "Artists",
    "BlendingArtists",
    "BSplineBasisArtists",
    "ControlPolygon",
    "ConvexHull",
    "CurveArtists",
    "DeCasteljauArtists",
    "MotionCurveArtists",
    "SampleTicks",
    "SpeedProfile",
    "TangentArtists",
    "arc_length_table",
    "blending_functions",
    "bspline_basis_functions",
    "control_polygon",
    "convex_hull",
    "convex_hull_vertices",
    "curve",
    "curve_samples",
    "de_casteljau",
    "figure",
    "motion_curve",
    "readout",
    "sample_ticks",
    "speed_profile",
    "subplots",
    "tangents",
]

#: The four blending functions keep these colours in every figure.
BLENDING_COLORS = ("tab:blue", "tab:orange", "tab:green", "tab:red")


def _check_axes(ax: Any) -> Axes:
    if not isinstance(ax, Axes):
        raise TypeError(f"ax must be a matplotlib Axes, got {type(ax).__name__}")
    return ax


def _check_curve(value: Any, name: str = "curve") -> Curve:
    if not isinstance(value, Curve):
        raise TypeError(f"{name} must be a splinekit curve, got {type(value).__name__}")
    return value


def _planar(points: Any, name: str, min_count: int = 1) -> np.ndarray:
    return as_points(points, name, min_count=min_count, dims=(2,))


_COLOR_KEYS = ("color", "colors", "c", "facecolor", "facecolors", "edgecolor", "edgecolors",
               "markerfacecolor", "markeredgecolor")


def _in_style(ax: Axes, style: dict) -> dict:
    """``style`` with its colours as the figure of ``ax`` draws them (the
    projector style's palette, :mod:`splinekit.style`)."""
    for key in _COLOR_KEYS:
        if key in style:
            value = style[key]
            style[key] = ([styles.color(v, ax) for v in value]
                          if isinstance(value, (list, tuple)) else styles.color(value, ax))
    return style


@dataclass
class Artists:
    """Base of the helpers' return values: the artists drawn by one helper."""

    @property
    def artists(self) -> tuple:
        """Every matplotlib artist this helper owns."""
        found = []
        for value in self.__dict__.values():
            if isinstance(value, (list, tuple)):
                found.extend(v for v in value if hasattr(v, "set_visible"))
            elif hasattr(value, "set_visible") and hasattr(value, "draw"):
                found.append(value)
        return tuple(found)

    def set_visible(self, visible: bool) -> None:
        for artist in self.artists:
            artist.set_visible(bool(visible))

    def set_animated(self, animated: bool) -> None:
        """Mark the artists as animated: a full draw skips them and a widget
        draws them on top of a saved background (blitting)."""
        for artist in self.artists:
            artist.set_animated(bool(animated))


# --------------------------------------------------------------------------
# Figures in a style
# --------------------------------------------------------------------------


def figure(figsize: Any = None, style: str = "default", **kwargs: Any) -> Any:
    """A pyplot figure of ``figsize`` inches (default: matplotlib's) drawn
    in ``style`` (:mod:`splinekit.style`): with ``"projector"`` the same
    pixels with every point size 1.5 times larger (fonts, lines, markers),
    and the helpers here draw on it in colour-blind-safe colours. Other
    arguments go to ``plt.figure``."""
    import matplotlib.pyplot as plt
    from matplotlib import rcParams

    style = styles.check_style(style)
    size = rcParams["figure.figsize"] if figsize is None else figsize
    size, dpi = styles.figure_geometry(size, style, kwargs.pop("dpi", rcParams["figure.dpi"]))
    return styles.remember(plt.figure(figsize=size, dpi=dpi, **kwargs), style)


def subplots(nrows: int = 1, ncols: int = 1, *, figsize: Any = None, style: str = "default",
             **kwargs: Any) -> tuple[Any, Any]:
    """``plt.subplots`` in a style: ``(figure, axes)`` of :func:`figure`;
    in the projector style the axes' own colour cycle (``ax.plot`` without a
    colour) is the Okabe-Ito colours too. ``kwargs`` go to
    ``Figure.subplots`` (``sharex``, ``squeeze``, ``subplot_kw``, ...)."""
    fig = figure(figsize, style)
    axes = fig.subplots(nrows, ncols, **kwargs)
    if styles.style_of(fig) != "default":
        for ax in np.atleast_1d(axes).ravel():
            ax.set_prop_cycle(color=[styles.color(f"C{k}", fig) for k in range(10)])
    return fig, axes


# --------------------------------------------------------------------------
# Curves
# --------------------------------------------------------------------------


def _per_piece(curve_: Curve, per_segment: int) -> int:
    count = int(per_segment)
    if count < 1:
        raise ValueError(f"per_segment must be a positive integer, got {per_segment}")
    # one piece (a polynomial, a Bézier curve): more samples
    return 4 * count if len(curve_.knots) == 2 else count


def curve_samples(curve_: Curve, per_segment: int = 48) -> np.ndarray:
    """Parameters for drawing ``curve_``: ``per_segment`` uniform steps in each
    segment (``[t_i, t_{i+1}]`` between consecutive knots), knots included,
    so corners at the joints are drawn sharp (the curve's :meth:`parameter_grid`)."""
    _check_curve(curve_)
    return curve_._parameter_grid(_per_piece(curve_, per_segment))


def _on_samples(curve_: Curve, per_segment: int, derivative: int = 0) -> np.ndarray:
    """The curve at :func:`curve_samples`, by the curve's grid path (one
    batched product for the engine's curves)."""
    return curve_._on_grid(_per_piece(curve_, per_segment), derivative)


def _xy(values: np.ndarray, t: np.ndarray | None) -> tuple[np.ndarray, ...]:
    """Coordinates to plot: (x, y) in 2-D, (x, y, z) in 3-D, (t, x) in 1-D."""
    if values.shape[-1] == 1:
        return t, values[:, 0]
    return tuple(values[:, k] for k in range(values.shape[-1]))


@dataclass
class CurveArtists(Artists):
    """The sampled curve, one ``Line2D`` (a ``Line3D`` on 3-D axes)."""

    line: Line2D
    per_segment: int = 48

    def update(self, curve: Curve, per_segment: int | None = None) -> None:
        """Resample ``curve`` and move the line onto it."""
        if per_segment is not None:
            self.per_segment = int(per_segment)
        _check_curve(curve)
        t = curve_samples(curve, self.per_segment) if curve.dim == 1 else None
        coordinates = _xy(_on_samples(curve, self.per_segment), t)
        if len(coordinates) == 3:
            self.line.set_data_3d(*coordinates)
        else:
            self.line.set_data(*coordinates)


def curve(ax: Axes, curve: Curve, per_segment: int = 48, **style: Any) -> CurveArtists:
    """Draw ``curve`` on ``ax`` (2-D: x against y; 3-D axes: a 3-D line;
    1-D curves: the value against the parameter t).

    Parameters
    ----------
    ax : Axes
    curve : Curve
        Any splinekit curve.
    per_segment : int, default 48
        Samples per segment (a curve of one piece gets four times as many).
    **style
        Passed to ``ax.plot`` (colour, linewidth, ...).
    """
    _check_axes(ax)
    _check_curve(curve)
    if curve.dim == 3 and getattr(ax, "name", "") != "3d":
        raise ValueError("a 3-D curve needs 3-D axes (projection='3d')")
    t = curve_samples(curve, per_segment) if curve.dim == 1 else None
    style = cbook.normalize_kwargs(style, Line2D)  # lw=, ls=, ms= as well as full names
    style.setdefault("color", "black")
    style.setdefault("linewidth", 2.0)
    (line,) = ax.plot(*_xy(_on_samples(curve, per_segment), t), **_in_style(ax, style))
    return CurveArtists(line, int(per_segment))


@dataclass
class ControlPolygon(Artists):
    """The control points joined in order: a polyline with markers."""

    line: Line2D

    def update(self, points: Any, *, check: bool = True) -> None:
        """Move the polygon to ``points``; ``check=False``: ``points`` is an
        ``(n, 2)`` or ``(n, 3)`` float array already checked."""
        if check:
            points = as_points(points, "points", min_count=1, dims=(2, 3))
        if points.shape[1] == 3:
            self.line.set_data_3d(points[:, 0], points[:, 1], points[:, 2])
        else:
            self.line.set_data(points[:, 0], points[:, 1])


def control_polygon(ax: Axes, points: Any, **style: Any) -> ControlPolygon:
    """Draw the control polygon ``p_0 p_1 ... p_n`` (2-D or 3-D points)."""
    _check_axes(ax)
    points = as_points(points, "points", min_count=1, dims=(2, 3))
    style = cbook.normalize_kwargs(style, Line2D)  # lw=, ls=, ms= as well as full names
    style.setdefault("color", "0.55")
    style.setdefault("linestyle", "--")
    style.setdefault("linewidth", 1.0)
    style.setdefault("marker", "o")
    style.setdefault("markersize", 7)
    style.setdefault("markerfacecolor", "white")
    (line,) = ax.plot(*points.T, **_in_style(ax, style))
    return ControlPolygon(line)


# --------------------------------------------------------------------------
# Convex hull
# --------------------------------------------------------------------------


def convex_hull_vertices(points: Any) -> np.ndarray:
    """Corners of the convex hull of 2-D points, counter-clockwise.

    Andrew's monotone chain: sort by x (then y), build the lower and the
    upper chain, dropping every point where the chain does not turn left
    (cross product ``<= 0``). Collinear points give the two end points; a
    single point gives itself.

    Returns
    -------
    ndarray, shape (m, 2)
    """
    return _hull(_planar(points, "points"))


def _hull(points: np.ndarray) -> np.ndarray:
    """:func:`convex_hull_vertices` of checked points."""
    order = np.lexsort((points[:, 1], points[:, 0]))
    unique = points[order]
    keep = np.ones(len(unique), dtype=bool)
    keep[1:] = np.any(np.diff(unique, axis=0) != 0, axis=1)
    unique = unique[keep]
    if len(unique) < 3:
        return unique

    def chain(sequence: np.ndarray) -> list[np.ndarray]:
        hull: list[np.ndarray] = []
        for p in sequence:  # a loop over control points
            while len(hull) >= 2:
                a, b = hull[-2], hull[-1]
                cross = (b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0])
                if cross > 0:
                    break
                hull.pop()
            hull.append(p)
        return hull

    lower = chain(unique)
    upper = chain(unique[::-1])
    return np.array(lower[:-1] + upper[:-1])


@dataclass
class ConvexHull(Artists):
    """The convex hull of the control points, a filled ``Polygon``."""

    patch: Polygon

    def update(self, points: Any, *, check: bool = True) -> None:
        """Shade the hull of ``points``; ``check=False``: an ``(n, 2)`` float
        array already checked."""
        self.patch.set_xy(convex_hull_vertices(points) if check else _hull(points))


def convex_hull(ax: Axes, points: Any, **style: Any) -> ConvexHull:
    """Shade the convex hull of 2-D ``points``: a Bézier or B-spline curve
    stays inside it, because its blending functions are non-negative and sum
    to one (every curve point is a barycentric combination)."""
    _check_axes(ax)
    style.setdefault("facecolor", "tab:blue")
    style.setdefault("alpha", 0.12)
    style.setdefault("edgecolor", "none")
    patch = Polygon(convex_hull_vertices(points), closed=True, **_in_style(ax, style))
    ax.add_patch(patch)
    return ConvexHull(patch)


# --------------------------------------------------------------------------
# Blending functions and basis functions
# --------------------------------------------------------------------------


@dataclass
class BlendingArtists(Artists):
    """The blending functions ``b_i(t)`` of a basis matrix, a vertical
    marker at one ``t`` and a dot on each function there."""

    lines: list
    cursor: Line2D
    dots: Any  # a scatter (PathCollection): one dot per function, in its colour
    samples: np.ndarray = field(repr=False)
    matrix: np.ndarray = field(repr=False)
    t: float = 0.0

    def update(self, M: Any = None, t: Any = None) -> None:
        """New basis matrix and/or parameter; either may be left out."""
        if M is not None:
            matrix = as_finite_array(M, "M")
            if matrix.shape != self.matrix.shape:
                raise ValueError(
                    f"M must keep the shape {self.matrix.shape} of the drawn basis, got "
                    f"{matrix.shape}"
                )
            values = blending(matrix, self.samples)
            for j, line in enumerate(self.lines):
                line.set_data(self.samples, values[:, j])
            self.matrix = matrix
        if t is not None:
            self.t = as_real(t, "t")
        weights = blending(self.matrix, self.t)
        self.cursor.set_xdata([self.t, self.t])
        self.dots.set_offsets(np.column_stack([np.full(len(weights), self.t), weights]))

    def weights(self) -> np.ndarray:
        """``b(t) = M · u(t)`` at the marked ``t``."""
        return blending(self.matrix, self.t)


def blending_functions(
    ax: Axes,
    M: Any,
    t: float = 0.0,
    samples: int = 201,
    labels: bool = True,
    colors: tuple = BLENDING_COLORS,
) -> BlendingArtists:
    """Plot the blending functions ``b(t) = M · u(t)`` over ``t in [0, 1]``.

    Row ``i`` of ``M`` multiplies control point ``p_i`` (the lecture's
    convention), so curve ``i`` of the plot is the weight of ``p_i``.
    """
    _check_axes(ax)
    matrix = as_finite_array(M, "M")
    if matrix.ndim != 2 or matrix.shape[0] != matrix.shape[1]:
        raise ValueError(f"M must be a square basis matrix such as M_B, got shape {matrix.shape}")
    grid = np.linspace(0.0, 1.0, int(samples))
    values = blending(matrix, grid)
    colors = [styles.color(c, ax) for c in colors]
    lines = []
    for j in range(matrix.shape[0]):
        (line,) = ax.plot(
            grid, values[:, j], color=colors[j % len(colors)], linewidth=1.8,
            label=f"$b_{j}$" if labels else None,
        )
        lines.append(line)
    value = as_real(t, "t")
    cursor = ax.axvline(value, color="0.3", linewidth=1.0, linestyle=":")
    weights = blending(matrix, value)
    dots = ax.scatter(
        np.full(len(weights), value), weights, s=36,
        c=[colors[j % len(colors)] for j in range(len(weights))], edgecolors="black",
        linewidths=0.8, zorder=4,
    )
    return BlendingArtists(lines, cursor, dots, grid, matrix, value)


@dataclass
class BSplineBasisArtists(Artists):
    """The basis functions ``B_i(t)`` of a uniform B-spline, one per control
    point, and a cursor at one parameter."""

    lines: list
    cursor: Line2D
    dots: Line2D
    spline: Any = field(repr=False)
    per_segment: int = 48
    t: float | None = None

    def update(self, spline: Any = None, t: Any = None) -> None:
        if spline is not None:
            count = len(spline.control_points)
            if count != len(self.lines):
                raise ValueError(
                    f"spline must keep its {len(self.lines)} control points, got {count}"
                )
            self.spline = spline
            grid = curve_samples(spline, self.per_segment)
            values = spline.basis_functions(grid)
            for j, line in enumerate(self.lines):
                line.set_data(grid, values[:, j])
        if t is not None:
            self.t = as_real(t, "t")
        if self.t is None:
            self.cursor.set_visible(False)
            self.dots.set_visible(False)
            return
        value = np.clip(self.t, *self.spline.domain)
        weights = self.spline.basis_functions(value)[0]
        self.cursor.set_xdata([value, value])
        self.dots.set_data(np.full(len(weights), value), weights)


def bspline_basis_functions(
    ax: Axes, spline: Any, t: float | None = None, per_segment: int = 48
) -> BSplineBasisArtists:
    """Plot ``B_i(t)`` for every control point of a :class:`~splinekit.BSpline`
    over its domain: four glued pieces ``b_3, b_2, b_1, b_0`` each, all
    shifts of one function; they sum to one (syllabus section 4)."""
    _check_axes(ax)
    if not isinstance(spline, BSpline):
        raise TypeError(f"spline must be a splinekit BSpline, got {type(spline).__name__}")
    grid = curve_samples(spline, per_segment)
    values = spline.basis_functions(grid)
    colors = [styles.color(f"C{j % 10}", ax) for j in range(values.shape[1])]
    lines = [ax.plot(grid, values[:, j], color=colors[j], linewidth=1.5)[0]
             for j in range(values.shape[1])]
    start = spline.domain[0] if t is None else as_real(t, "t")
    cursor = ax.axvline(start, color="0.3", linewidth=1.0, linestyle=":")
    (dots,) = ax.plot([], [], linestyle="none", marker="o", markersize=5, color="black")
    artists = BSplineBasisArtists(lines, cursor, dots, spline, int(per_segment), None)
    artists.update(t=t)
    return artists


# --------------------------------------------------------------------------
# Constructions on a curve
# --------------------------------------------------------------------------


@dataclass
class DeCasteljauArtists(Artists):
    """The skeleton of de Casteljau's algorithm at one ``t``: one polyline per
    level (the control polygon is level 0 and is not redrawn) and the curve
    point."""

    levels: list
    point: Line2D

    def update(self, points: Any, t: Any, *, check: bool = True) -> None:
        """Redraw the skeleton of ``points`` at ``t``; a lower degree than the
        one drawn first hides the unused levels. ``check=False``: ``points``
        an ``(n, 2)`` float array and ``t`` a float in ``[0, 1]``, checked."""
        if check:
            points = _planar(points, "points", min_count=2)
            stages = Bezier(points).de_casteljau(t)[1:]
        else:
            stages = Bezier._checked(points)._de_casteljau(float(t))[1:]
        if len(stages) > len(self.levels) + 1:
            raise ValueError(
                f"points may hold at most {len(self.levels) + 2} points (the degree drawn "
                f"first), got {len(points)}"
            )
        for k, line in enumerate(self.levels):
            if k < len(stages) - 1:
                line.set_data(stages[k][:, 0], stages[k][:, 1])
            else:
                line.set_data([], [])
        self.point.set_data(stages[-1][:, 0], stages[-1][:, 1])


def de_casteljau(ax: Axes, points: Any, t: float, **style: Any) -> DeCasteljauArtists:
    """Draw de Casteljau's construction for the Bézier curve of ``points`` at
    ``t``: each level ``q_i = (1 - t) q_i + t q_{i+1}`` as a lighter polyline,
    the last level being the curve point ``r(t)``."""
    _check_axes(ax)
    points = _planar(points, "points", min_count=2)
    degree = len(points) - 1
    color = styles.color(style.pop("color", "tab:purple"), ax)
    style = _in_style(ax, style)
    levels = []
    for k in range(1, degree):
        (line,) = ax.plot(
            [], [], color=color, alpha=0.9 - 0.5 * (k - 1) / max(degree - 1, 1),
            linewidth=1.0, marker="o", markersize=4, **style,
        )
        levels.append(line)
    (point,) = ax.plot([], [], marker="o", markersize=8, color=color, linestyle="none", zorder=5)
    artists = DeCasteljauArtists(levels, point)
    artists.update(points, t)
    return artists


def _unit_normals(derivatives: np.ndarray) -> np.ndarray:
    """Left normals of tangent vectors; zero tangents (a tripled B-spline
    end) get the normal (0, 1) rather than NaN."""
    length = np.linalg.norm(derivatives, axis=1)
    safe = np.where(length > 0, length, 1.0)
    normals = np.stack([-derivatives[:, 1], derivatives[:, 0]], axis=1) / safe[:, None]
    normals[length == 0] = (0.0, 1.0)
    return normals


@dataclass
class TangentArtists(Artists):
    """Tangent vectors ``scale · r'(t)`` drawn from ``r(t)``."""

    segments: LineCollection
    tips: Line2D
    scale: float = 1.0 / 3.0

    def update(self, curve: Curve, t: Any = None, *, check: bool = True) -> None:
        """Draw the tangents of ``curve`` at ``t`` (default: its knots);
        ``check=False``: ``t`` is a float array inside the domain."""
        if check:
            _check_curve(curve)
            t = None if t is None else np.atleast_1d(as_parameter(t, curve.domain))
        start, end = self.ends(curve, curve.knots if t is None else t)
        self.segments.set_segments(np.stack([start, end], axis=1))
        self.tips.set_data(end[:, 0], end[:, 1])

    def ends(self, curve: Curve, t: Any) -> tuple[np.ndarray, np.ndarray]:
        """Where the tangents at ``t`` (a float array inside the domain) start,
        ``r(t)``, and end, ``r(t) + scale · r'(t)``: rows, as drawn."""
        values = np.atleast_1d(t)
        start = curve(values, check=False)
        return start, start + self.scale * curve(values, 1, check=False)


def tangents(
    ax: Axes, curve: Curve, t: Any = None, scale: float = 1.0 / 3.0, **style: Any
) -> TangentArtists:
    """Draw ``scale · r'(t)`` at the parameters ``t`` (default: the knots).

    With ``scale = 1/3`` a cubic Bézier's end tangents end exactly on its
    inner control points, since ``r'(0) = 3 (p_1 - p_0)``.
    """
    _check_axes(ax)
    _check_curve(curve)
    if curve.dim != 2:
        raise ValueError(f"tangents draws 2-D curves, got a curve in {curve.dim}-D")
    style.setdefault("color", "tab:red")
    style.setdefault("linewidth", 1.5)
    segments = LineCollection([], **_in_style(ax, style))
    ax.add_collection(segments, autolim=False)
    (tips,) = ax.plot([], [], linestyle="none", marker="o", markersize=3, color=style["color"])
    artists = TangentArtists(segments, tips, float(scale))
    artists.update(curve, t)
    return artists


@dataclass
class SampleTicks(Artists):
    """Dots at curve points ``r(t_k)`` with short ticks across the curve, so
    uneven spacing is visible at a glance."""

    dots: Line2D
    ticks: LineCollection
    length: float = 0.15

    def update(self, curve: Curve, t: Any, *, check: bool = True) -> None:
        """Mark ``curve`` at ``t``; ``check=False``: ``t`` is a float array
        inside the domain."""
        if check:
            _check_curve(curve)
            t = as_parameter(t, curve.domain)
        values = np.atleast_1d(t)
        self.set_points(curve(values, check=False), curve(values, 1, check=False))

    def set_points(self, points: np.ndarray, derivatives: np.ndarray) -> None:
        """Place the dots and ticks at given points with given tangent directions."""
        points = np.asarray(points, dtype=float)
        self.dots.set_data(points[:, 0], points[:, 1])
        self.set_ticks(points, derivatives)

    def set_ticks(self, points: np.ndarray, derivatives: np.ndarray) -> None:
        """Place the ticks alone (the dots are placed elsewhere)."""
        points = np.asarray(points, dtype=float)
        normals = _unit_normals(np.asarray(derivatives, dtype=float)) * (self.length / 2)
        self.ticks.set_segments(np.stack([points - normals, points + normals], axis=1))


def sample_ticks(
    ax: Axes, curve: Curve, t: Any, length: float = 0.15, **style: Any
) -> SampleTicks:
    """Mark the curve points ``r(t_k)`` of a sampling (2-D curves)."""
    _check_axes(ax)
    _check_curve(curve)
    if curve.dim != 2:
        raise ValueError(f"sample_ticks draws 2-D curves, got a curve in {curve.dim}-D")
    color = styles.color(style.pop("color", "tab:blue"), ax)
    style = _in_style(ax, style)
    (dots,) = ax.plot([], [], linestyle="none", marker="o", markersize=4, color=color, **style)
    ticks = LineCollection([], colors=color, linewidths=1.0)
    ax.add_collection(ticks, autolim=False)
    artists = SampleTicks(dots, ticks, float(as_real(length, "length")))
    artists.update(curve, t)
    return artists


# --------------------------------------------------------------------------
# Speed, arc length, motion
# --------------------------------------------------------------------------


@dataclass
class SpeedProfile(Artists):
    """The speed ``|r'(t)|`` against the parameter, and an optional cursor."""

    line: Line2D
    cursor: Line2D
    per_segment: int = 48

    def update(self, curve: Curve) -> None:
        _check_curve(curve)
        t = curve_samples(curve, self.per_segment)
        self.line.set_data(t, np.linalg.norm(_on_samples(curve, self.per_segment, 1), axis=1))

    def set_data(self, t: Any, speed: Any) -> None:
        """Show given samples, e.g. the speed of a motion curve."""
        self.line.set_data(np.asarray(t, dtype=float), np.asarray(speed, dtype=float))

    def mark(self, t: float) -> None:
        value = as_real(t, "t")
        self.cursor.set_xdata([value, value])


def speed_profile(ax: Axes, curve: Curve, per_segment: int = 48, **style: Any) -> SpeedProfile:
    """Plot the speed ``|r'(t)|``: constant only for an arc-length
    parametrised curve, which is why uniform parameter steps give unevenly
    spaced points (syllabus section 6)."""
    _check_axes(ax)
    _check_curve(curve)
    style = cbook.normalize_kwargs(style, Line2D)  # lw=, ls=, ms= as well as full names
    style.setdefault("color", "tab:green")
    style.setdefault("linewidth", 1.8)
    t = curve_samples(curve, per_segment)
    (line,) = ax.plot(t, np.linalg.norm(_on_samples(curve, per_segment, 1), axis=1),
                      **_in_style(ax, style))
    cursor = ax.axvline(t[0], color="0.3", linewidth=1.0, linestyle=":")
    return SpeedProfile(line, cursor, int(per_segment))


def _table_columns(table: Any) -> tuple[np.ndarray, np.ndarray]:
    """Global parameters and arc lengths of an arc-length table's rows."""
    try:
        u = np.asarray(table.u, dtype=float)
        segment = np.asarray(table.segment, dtype=float)
        s = np.asarray(table.s, dtype=float)
    except AttributeError as error:
        raise TypeError(
            "table must be an ArcLengthTable (with columns .u, .segment, .s), got "
            f"{type(table).__name__}"
        ) from error
    parameter = getattr(table, "t", None)  # ArcLengthTable: the global parameter column
    if parameter is not None:
        return np.asarray(parameter, dtype=float), s
    knots = getattr(getattr(table, "curve", None), "knots", None)
    if knots is not None and len(knots) > 1:
        knots = np.asarray(knots, dtype=float)
        index = np.clip(segment.astype(np.intp), 0, len(knots) - 2)
        parameter = knots[index] + u * np.diff(knots)[index]
    else:
        parameter = segment + u
    return parameter, s


@dataclass
class ArcLengthTableArtists(Artists):
    """An arc-length table as a graph: arc length ``s`` against the global
    parameter, one marker per row, joined by the straight pieces that the
    table's linear interpolation uses."""

    line: Line2D
    parameter: np.ndarray = field(repr=False)
    s: np.ndarray = field(repr=False)

    def update(self, table: Any) -> None:
        self.parameter, self.s = _table_columns(table)
        self.line.set_data(self.parameter, self.s)


def arc_length_table(ax: Axes, table: Any, **style: Any) -> ArcLengthTableArtists:
    """Plot the rows of an :class:`~splinekit.ArcLengthTable`: columns
    ``u`` (local parameter), ``segment`` and ``s`` (accumulated length);
    ``s^-1`` is read off this graph sideways."""
    _check_axes(ax)
    parameter, s = _table_columns(table)
    style = cbook.normalize_kwargs(style, Line2D)  # lw=, ls=, ms= as well as full names
    style.setdefault("color", "tab:blue")
    style.setdefault("marker", ".")
    style.setdefault("markersize", 5)
    style.setdefault("linewidth", 1.0)
    (line,) = ax.plot(parameter, s, **_in_style(ax, style))
    return ArcLengthTableArtists(line, parameter, s)


@dataclass
class MotionCurveArtists(Artists):
    """A distance-time curve ``d(t)`` on ``[0, 1]`` and its 2-D keys."""

    line: Line2D
    keys: Line2D
    samples: np.ndarray = field(repr=False)

    def update(self, motion: Any, keys: Any = None) -> None:
        distance = _motion_values(motion, self.samples)
        self.line.set_data(self.samples, distance)
        if keys is not None:
            keys = _planar(keys, "keys")
            self.keys.set_data(keys[:, 0], keys[:, 1])


def _motion_values(motion: Any, t: np.ndarray) -> np.ndarray:
    if not callable(motion):
        raise TypeError(f"motion must be a callable map [0, 1] -> [0, 1], got {motion!r}")
    values = np.asarray(motion(t), dtype=float).reshape(-1)
    if values.shape != t.shape or not np.all(np.isfinite(values)):
        raise ValueError("motion must return one finite distance per time")
    return values


def motion_curve(
    ax: Axes, motion: Any, keys: Any = None, samples: int = 201, **style: Any
) -> MotionCurveArtists:
    """Plot a motion (distance-time) curve ``d(t)``, ``t`` and ``d`` in
    ``[0, 1]``: flat ends mean ease in / ease out (syllabus section 6)."""
    _check_axes(ax)
    grid = np.linspace(0.0, 1.0, int(samples))
    style = cbook.normalize_kwargs(style, Line2D)  # lw=, ls=, ms= as well as full names
    style.setdefault("color", "tab:purple")
    style.setdefault("linewidth", 2.0)
    (line,) = ax.plot(grid, _motion_values(motion, grid), **_in_style(ax, style))
    (marks,) = ax.plot([], [], linestyle="none", marker="s", markersize=7,
                       markerfacecolor="white", color=style["color"], zorder=4)
    artists = MotionCurveArtists(line, marks, grid)
    if keys is not None:
        artists.update(motion, keys)
    return artists


def readout(ax: Axes, x: float, y: float, value: str = "", **style: Any) -> Text:
    """A small text in axes coordinates (0..1), for one readout line."""
    _check_axes(ax)
    style.setdefault("fontsize", 9)
    style.setdefault("va", "top")
    return ax.text(x, y, value, transform=ax.transAxes, **_in_style(ax, style))
