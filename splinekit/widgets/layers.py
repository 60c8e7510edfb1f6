"""What the page draws over the background: layers made from matplotlib artists.

A *layer* is one matplotlib artist (a ``Line2D``, a ``LineCollection``, a
``Polygon`` patch, a scatter's ``PathCollection`` or a ``Text``) that the
page draws on its canvas over the background picture, in the artist's own
style. Its vertices (data coordinates: a line's points, a scatter's offsets,
a text's anchor) come from one of three *sources*:

- ``"weights"``: linear in a draggable point set ``P`` (a target). Such a
  layer is declared once, by the function that builds its vertices from the
  points, ``vertices(computed, P)``: the figure sets the artist's data from
  it (:meth:`PageLayer.place`), and ``W`` from the same function run on unit
  points (:func:`splinekit.weights.linear_weights`), so the page computes
  ``W @ P`` on every pointer move with nothing described twice. ``W`` is
  made again when what it depends on changes (``key``), and checked
  against the vertices on every update: a function that is not linear
  raises :class:`LayerMismatch`;
- ``"selected"``: the selected point of a target (``P[i]``), e.g. a ring;
- ``"data"``: computed by the kernel, sent after each update (anything not
  linear in the points);
- ``"follow"``: computed by the page itself from the target's points by a
  rule the page knows (``follow="hull"``: their convex hull, the corners
  and order of :func:`splinekit.plot.convex_hull_vertices`); the kernel
  sets the artist's data for the static picture and sends none.

A ``"data"`` layer declared with ``follow="release"`` depends on the
points but follows them only when a drag is let go (a readout of the
continuity at the joints): it does not make the kernel hear every move of
a drag, and the page shows it as the kernel last sent it until then.

Rows of NaN in the vertices break a line (``LineCollection`` segments are
sent that way). A scatter's sizes and colours per point and a text's string,
font and colour are part of its style (sent again when they change); a
text's offset in points from its anchor (``offset_copy``) too. A line may
give a coordinate in axes fractions (``axvline``: x in data, y from 0 to 1
of the axes), a text its anchor (``transform=ax.transAxes``, as
:func:`splinekit.plot.readout` places it); their vertices are then sent in
data coordinates of the current view. A line in 3-D axes (``Line3D``) is a ``"data"`` layer whose
vertices go to the page in 3-D data coordinates (:func:`page_vertices`); the
page projects them with the projection matrix of the picture it shows
(:func:`project_3d`, matplotlib's own ``M``, see :mod:`.background`), so
the lines stay on their background while a view turns.
:func:`style_of` reads the style as the page needs it
(colours as RGBA, widths and dashes in points, the marker as a path in
points), :func:`vertices_of` the artist's current data; the page's picture
at rest is compared with these as data (see tests/browser).
"""

from __future__ import annotations

from collections.abc import Callable, Hashable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from matplotlib import colors as mcolors
from matplotlib.collections import LineCollection, PathCollection
from matplotlib.lines import Line2D
from matplotlib.patches import Polygon
from matplotlib.text import Text

from ..weights import linear_weights

__all__ = ["LayerMismatch", "PageLayer", "page_vertices", "project_3d", "set_vertices",
           "style_of", "vertices_of"]

_CAPS = {"butt": "butt", "round": "round", "projecting": "square"}
_JOINS = {"miter": "miter", "round": "round", "bevel": "bevel"}
_NO_STYLE = ("none", "None", " ", "")

#: The artists the page draws.
DRAWABLE = (Line2D, LineCollection, Polygon, PathCollection, Text)

#: How a layer follows its target's points besides ``W @ P``: ``"hull"``,
#: the page computes it from them; ``"release"``, the kernel sends it after
#: a drag's release only (its data while the drag goes on wait).
FOLLOW_RULES = ("hull", "release")

#: The rules by which the page itself computes a layer from the points.
PAGE_RULES = ("hull",)

#: How many ``W`` a layer keeps by their key, and how many bytes of them at
#: most: the least recently used go first. A control that goes back and
#: forth, or a slider swept through its stops again (the sliders' tables
#: after every change: up to 1501 stops), does not make them again; each
#: one is checked against the vertices whenever it is used.
KEPT_WEIGHTS = 2048
KEPT_BYTES = 4 << 20

#: How far ``W @ P`` may be from a layer's vertices, relative to their size.
TOLERANCE = 1e-9


class LayerMismatch(ValueError):
    """A layer's ``W @ P`` is not its vertices: the function that builds them
    is not linear in the points (the page would draw something else than the
    kernel)."""


@dataclass(eq=False)
class PageLayer:
    """One artist the page draws.

    Parameters
    ----------
    id : str
        Unique within the widget.
    artist : Line2D, LineCollection, Polygon, PathCollection or Text
        In 3-D axes a ``Line3D`` (kernel-driven: no ``vertices``).
    target : str or None
        Name of the draggable point set ``P`` the vertices depend on; None
        for a layer the kernel computes from other inputs only (a cursor at
        a slider's value): a drag then need not reach the kernel for it.
    vertices : callable, optional
        ``vertices(computed, P) -> (m, dim)``: the artist's vertices for the
        widget's computed values and the target's points ``P`` (``None``
        when the figure has no such target), coordinate by coordinate; for
        ``P`` of unit points it gives ``W``. Leave out for a layer whose
        data ``_show`` sets (the kernel's, sent as data).
    key : callable, optional
        ``key(computed)``: what ``W`` depends on besides the point count;
        ``W`` is made again only when it changes.
    linear : callable, optional
        ``linear(computed)``: whether the vertices are linear in ``P`` for
        these values (default: always); where not, the page gets them as data.
    selected : bool
        The layer shows ``P[selected]`` of its target.
    follow : {"hull", "release"} or None
        ``"hull"``: the page computes the vertices from the target's points
        by this rule (:data:`PAGE_RULES`); ``"release"``: the kernel's data,
        which follow the points when a drag is let go, not during it (a
        drag's moves need not reach the kernel for it). ``_show`` sets the
        artist's data.
    """

    id: str
    artist: Any
    target: str | None = "points"
    vertices: Callable[[Any, np.ndarray | None], Any] | None = None
    key: Callable[[Any], Hashable] | None = None
    linear: Callable[[Any], bool] | None = None
    selected: bool = False
    follow: str | None = None
    weights: np.ndarray | None = field(default=None, init=False, repr=False)
    _made: dict[Hashable, np.ndarray] = field(default_factory=dict, init=False, repr=False)

    def __post_init__(self) -> None:
        self._check_3d()
        if not isinstance(self.artist, DRAWABLE):
            raise TypeError(
                "a page layer draws a Line2D, a LineCollection, a Polygon, a scatter "
                f"(PathCollection) or a Text, got {type(self.artist).__name__}"
            )
        _check_placement(self.artist)
        if self.follow is not None:
            if self.follow not in FOLLOW_RULES:
                raise ValueError(f"follow must be one of {', '.join(FOLLOW_RULES)}, "
                                 f"got {self.follow!r}")
            if self.vertices is not None or self.selected or self.target is None:
                raise ValueError("a layer that follows its target's points has a target, "
                                 "and no vertices nor selection")
        if self.vertices is not None and self.selected:
            raise ValueError("a layer shows the selected point or its vertices, not both")
        if (self.vertices is not None or self.selected) and self.artist.axes is not None \
                and isinstance(self.artist, (Line2D, Text)) and not _in_3d(self.artist) \
                and any(_fractions(self.artist)):
            kind = "line" if isinstance(self.artist, Line2D) else "text"
            raise TypeError(f"a {kind} with vertices from a function has them in data "
                            "coordinates (not in axes fractions)")
        self.artist.set_animated(True)  # left out of the background

    def _check_3d(self) -> None:
        """In 3-D axes only lines, drawn from the kernel's data."""
        axes = getattr(self.artist, "axes", None)
        if axes is None or axes.name != "3d":
            return
        if not _in_3d(self.artist):
            raise TypeError("in 3-D axes a page layer draws a line (Line3D, from ax.plot), "
                            f"got {type(self.artist).__name__}")
        if self.vertices is not None or self.selected:
            raise ValueError("a line in 3-D axes is drawn from the kernel's data: no vertices")

    @property
    def axes(self) -> Any:
        return self.artist.axes

    @property
    def source(self) -> str:
        """Where the page takes the vertices from now (after :meth:`place`)."""
        if self.selected:
            return "selected"
        if self.follow in PAGE_RULES:
            return "follow"
        return "weights" if self.weights is not None else "data"

    def place(self, computed: Any, points: np.ndarray | None, selected: int | None) -> None:
        """Set the artist's data for ``computed`` and the target's ``points``
        (``P[selected]`` for a selection ring; nothing for a layer whose
        data ``_show`` sets), and its ``W`` where the vertices are linear in
        ``P``: made from ``vertices`` on unit points when its key changed,
        checked against the vertices. Raises :class:`LayerMismatch` when
        ``W @ P`` is not them."""
        self.weights = None
        if self.selected:
            if points is not None and selected is not None:
                set_vertices(self.artist, points[[selected]])
            return
        if self.vertices is None:
            return
        drawn_now = np.atleast_2d(np.asarray(self.vertices(computed, points), dtype=float))
        set_vertices(self.artist, drawn_now)
        if points is None or (self.linear is not None and not self.linear(computed)):
            return
        key = (len(points), self.key(computed) if self.key is not None else None)
        weights = self._kept(key)
        if weights is None:
            try:
                weights = linear_weights(lambda unit: self.vertices(computed, unit), len(points))
            except (ValueError, ArithmeticError) as error:
                raise LayerMismatch(f"page layer {self.id!r}: no W from unit points "
                                    f"({error})") from error
            self._keep(key, weights)
        worst = _mismatch(weights, points, drawn_now)
        if worst > TOLERANCE:
            raise LayerMismatch(
                f"page layer {self.id!r}: W @ P differs from its vertices by {worst:.3g} "
                "of their size: they are not linear in the points (declare them not linear)")
        self.weights = weights

    def _kept(self, key: Hashable) -> np.ndarray | None:
        """The ``W`` made for ``key`` (now the most recently used), or None."""
        try:
            weights = self._made.pop(key)
        except KeyError:
            return None
        except TypeError:  # a key that cannot be hashed: W is made every time
            return None
        self._made[key] = weights
        return weights

    def _keep(self, key: Hashable, weights: np.ndarray) -> None:
        """Keep ``weights`` for ``key``, within :data:`KEPT_WEIGHTS` and
        :data:`KEPT_BYTES` (the least recently used go first; the newest
        stays even when it alone is larger)."""
        try:
            self._made[key] = weights
        except TypeError:
            return
        kept = sum(w.nbytes for w in self._made.values())
        while len(self._made) > 1 and (len(self._made) > KEPT_WEIGHTS or kept > KEPT_BYTES):
            oldest = next(iter(self._made))
            kept -= self._made.pop(oldest).nbytes


def _mismatch(weights: np.ndarray, points: np.ndarray, drawn: np.ndarray) -> float:
    """How far ``W @ P`` is from ``drawn``, relative to its size (inf when
    the shapes or the breaks differ)."""
    if weights.shape != (len(drawn), len(points)):
        return np.inf
    with np.errstate(invalid="ignore"):
        got = weights @ points
    gaps = np.isnan(drawn)
    if got.shape != drawn.shape or not np.array_equal(gaps, np.isnan(got)):
        return np.inf
    scale = max(1.0, float(np.max(np.abs(np.where(gaps, 0.0, drawn)), initial=0.0)))
    return float(np.max(np.abs(np.where(gaps, 0.0, got - drawn)), initial=0.0)) / scale


def set_vertices(artist: Any, vertices: np.ndarray) -> None:
    """Put ``vertices`` (data coordinates, ``(m, 2)``) into the artist, as
    :func:`vertices_of` reads them back: a line's points, a collection's
    segments (split at rows of NaN), a polygon's corners, a scatter's
    offsets, a text's anchor (the first row)."""
    vertices = np.asarray(vertices, dtype=float).reshape(-1, 2)
    if isinstance(artist, Line2D):
        artist.set_data(vertices[:, 0], vertices[:, 1])
    elif isinstance(artist, LineCollection):
        breaks = np.flatnonzero(np.all(np.isnan(vertices), axis=1))
        pieces = np.split(vertices, breaks)
        artist.set_segments([piece[~np.all(np.isnan(piece), axis=1)] for piece in pieces
                             if np.any(~np.all(np.isnan(piece), axis=1))])
    elif isinstance(artist, Polygon):
        artist.set_xy(vertices)
    elif isinstance(artist, PathCollection):
        artist.set_offsets(vertices)
    elif isinstance(artist, Text):
        if len(vertices):
            artist.set_position((float(vertices[0, 0]), float(vertices[0, 1])))
    else:  # pragma: no cover - DRAWABLE is checked on declaration
        raise TypeError(f"no vertices for {type(artist).__name__}")


# -- vertices ---------------------------------------------------------------------
def vertices_of(artist: Any) -> np.ndarray:
    """The artist's vertices in data coordinates, shape ``(m, 2)``; segments
    of a ``LineCollection`` are separated by a row of NaN. A line in 3-D
    axes: its points projected into the axes' 2-D computed, as matplotlib
    draws them (:func:`project_3d`)."""
    if _in_3d(artist):
        return project_3d(_vertices_3d(artist), *projection_of(artist.axes))
    if isinstance(artist, Line2D):
        x, y = artist.get_data()
        x = np.asarray(x, dtype=float).reshape(-1)
        y = np.asarray(y, dtype=float).reshape(-1)
        return _in_data(artist, np.column_stack([x, y]) if x.size else np.empty((0, 2)))
    if isinstance(artist, LineCollection):
        rows: list[np.ndarray] = []
        for k, segment in enumerate(artist.get_segments()):
            if k:
                rows.append(np.full((1, 2), np.nan))
            rows.append(np.asarray(segment, dtype=float).reshape(-1, 2))
        return np.vstack(rows) if rows else np.empty((0, 2))
    if isinstance(artist, Polygon):
        return np.asarray(artist.get_xy(), dtype=float).reshape(-1, 2)
    if isinstance(artist, PathCollection):
        offsets = np.ma.asarray(artist.get_offsets(), dtype=float)
        return np.ma.filled(offsets, np.nan).reshape(-1, 2)
    if isinstance(artist, Text):
        return _in_data(artist, np.asarray(artist.get_position(), dtype=float).reshape(1, 2))
    raise TypeError(f"no vertices for {type(artist).__name__}")  # pragma: no cover


# -- lines in 3-D axes ---------------------------------------------------------------
def _in_3d(artist: Any) -> bool:
    axes = artist.axes
    return (isinstance(artist, Line2D) and hasattr(artist, "get_data_3d")
            and axes is not None and axes.name == "3d")


def _vertices_3d(artist: Any) -> np.ndarray:
    xs, ys, zs = (np.asarray(v, dtype=float).reshape(-1) for v in artist.get_data_3d())
    return np.column_stack([xs, ys, zs]) if xs.size else np.empty((0, 3))


def page_vertices(artist: Any) -> np.ndarray:
    """The vertices the page gets for a ``"data"`` layer: :func:`vertices_of`,
    except for a line in 3-D axes, whose points go in 3-D (``(m, 3)``)."""
    return _vertices_3d(artist) if _in_3d(artist) else vertices_of(artist)


def projection_of(axes: Any) -> tuple[np.ndarray, bool]:
    """``(M, perspective)`` of 3-D axes: the projection matrix of their last
    draw (``axes.M``; before any draw, ``axes.get_proj()``) and whether it
    is a perspective one (points outside the view are then left out). The
    axes' scales are linear."""
    M = getattr(axes, "M", None)
    if M is None:
        M = axes.get_proj()
    return np.asarray(M, dtype=float), bool(np.isfinite(getattr(axes, "_focal_length", np.inf)))


def project_3d(points: np.ndarray, M: np.ndarray, perspective: bool) -> np.ndarray:
    """Points ``(m, 3)`` in 3-D data coordinates -> ``(m, 2)`` in the 2-D
    frame of their axes, as ``mpl_toolkits.mplot3d`` projects a line:
    ``(x', y', z', w) = M (x, y, z, 1)``, the point ``(x'/w, y'/w)``; with
    a perspective ``M``, a point with ``x'/w`` or ``y'/w`` outside
    ``[-1, 1]`` or ``z'/w > 0`` is not drawn (NaN)."""
    points = np.asarray(points, dtype=float).reshape(-1, 3)
    h = np.column_stack([points, np.ones(len(points))]) @ np.asarray(M, dtype=float).T
    with np.errstate(invalid="ignore", divide="ignore"):
        t = h[:, :3] / h[:, 3:4]
    if perspective:
        inside = (np.abs(t[:, 0]) <= 1) & (np.abs(t[:, 1]) <= 1) & (t[:, 2] <= 0)
        t[~inside] = np.nan
    return t[:, :2].copy()


def drawn(artist: Any) -> bool:
    """Whether matplotlib would draw the artist now."""
    axes = artist.axes
    return bool(artist.get_visible() and (axes is None or axes.get_visible()))


# -- styles -------------------------------------------------------------------------
def _rgba(color: Any, alpha: float | None = None) -> list[float] | None:
    if color is None or (isinstance(color, str) and color in _NO_STYLE):
        return None
    rgba = mcolors.to_rgba(color, alpha)
    return None if rgba[3] == 0 else [float(v) for v in rgba]


def _dashes(pattern: Any) -> tuple[float, list[float] | None]:
    offset, sequence = pattern if pattern is not None else (0.0, None)
    if not sequence:
        return float(offset or 0.0), None
    return float(offset or 0.0), [float(v) for v in sequence]


def _path_rows(codes: Any, vertices: Any) -> list[list]:
    """A path as ``[[code, x, y], ...]`` (plain ints and floats)."""
    return [[int(c), x, y] for c, (x, y) in zip(np.asarray(codes).tolist(),
                                                 np.asarray(vertices, dtype=float).tolist(),
                                                 strict=True)]


def _marker_style(line: Line2D) -> dict | None:
    marker = line._marker
    if not line.get_marker() or line.get_marker() in _NO_STYLE or line.get_markersize() <= 0:
        return None
    path = marker.get_path()
    transform = marker.get_transform()
    size = float(line.get_markersize())
    if marker.get_marker() != ",":
        transform = transform.frozen().scale(size)
    vertices = transform.transform(path.vertices)
    codes = path.codes if path.codes is not None else [1] + [2] * (len(vertices) - 1)
    alpha = line.get_alpha()
    edge = _rgba(line.get_markeredgecolor(), alpha)
    face = _rgba(line._get_markerfacecolor(), alpha) if marker.is_filled() else None
    if (isinstance(line._markeredgecolor, str) and line._markeredgecolor == "auto"
            and face is not None and edge is not None):
        edge[3] = face[3]  # matplotlib: an "auto" edge takes the face's alpha
    return {
        "path": _path_rows(codes, vertices),
        "face": face,
        "edge": edge,
        "edge_width": float(line.get_markeredgewidth()),
        "join": _JOINS.get(str(marker.get_joinstyle()), "miter"),
        "cap": _CAPS.get(str(marker.get_capstyle()), "butt"),
    }


def style_of(artist: Any) -> dict:
    """How the page draws ``artist``: type, colours (RGBA, alpha applied),
    widths and dashes in points, cap and join, marker path in points (y up),
    zorder and whether it is clipped to its axes."""
    common = {"zorder": float(artist.get_zorder()), "clip": bool(artist.get_clip_on())}
    if isinstance(artist, Line2D):
        dashed = artist.get_linestyle() not in ("-", "solid")
        offset, dashes = _dashes(artist._dash_pattern)
        has_line = artist.get_linestyle() not in _NO_STYLE and artist.get_linewidth() > 0
        return {
            "type": "line", **common,
            "color": _rgba(artist.get_color(), artist.get_alpha()) if has_line else None,
            "width": float(artist.get_linewidth()),
            "dashes": dashes, "dash_offset": offset,
            "cap": _CAPS.get(str(artist.get_dash_capstyle() if dashed
                                 else artist.get_solid_capstyle()), "butt"),
            "join": _JOINS.get(str(artist.get_dash_joinstyle() if dashed
                                   else artist.get_solid_joinstyle()), "round"),
            "marker": _marker_style(artist),
        }
    if isinstance(artist, LineCollection):
        colors = artist.get_colors()
        widths = artist.get_linewidths()
        styles = artist.get_linestyles()
        offset, dashes = _dashes(styles[0] if len(styles) else None)
        return {
            "type": "line", **common,
            "color": _rgba(colors[0]) if len(colors) else None,
            "width": float(widths[0]) if len(widths) else 1.0,
            "dashes": dashes, "dash_offset": offset,
            "cap": _CAPS.get(str(artist.get_capstyle() or "butt"), "butt"),
            "join": _JOINS.get(str(artist.get_joinstyle() or "round"), "round"),
            "marker": None,
        }
    if isinstance(artist, Polygon):
        offset, dashes = _dashes(getattr(artist, "_dash_pattern", None))
        return {
            "type": "polygon", **common,
            "face": _rgba(artist.get_facecolor()) if artist.get_fill() else None,
            "color": _rgba(artist.get_edgecolor()),
            "width": float(artist.get_linewidth()),
            "dashes": dashes, "dash_offset": offset,
            "cap": _CAPS.get(str(artist.get_capstyle()), "butt"),
            "join": _JOINS.get(str(artist.get_joinstyle()), "miter"),
            "marker": None,
        }
    if isinstance(artist, PathCollection):
        return _scatter_style(artist, common)
    if isinstance(artist, Text):
        return _text_style(artist, common)
    raise TypeError(f"no page style for {type(artist).__name__}")  # pragma: no cover


# -- scatters, texts and lines in axes fractions --------------------------------------
def _check_placement(artist: Any) -> None:
    """The page places vertices in data coordinates: a scatter's offsets
    must be, a text may be shifted from its anchor by a fixed offset in
    points, a line may give a coordinate in axes fractions."""
    axes = artist.axes
    if axes is None:  # not drawn (see drawn())
        return
    if isinstance(artist, PathCollection):
        if artist.get_offset_transform() != axes.transData or \
                not artist.get_transform().is_affine or \
                np.any(artist.get_transform().get_matrix() != np.eye(3)):
            raise TypeError("a page scatter has its offsets in data coordinates and its "
                            "markers in points (as ax.scatter makes it)")
        if len(artist.get_paths()) != 1:
            raise TypeError("a page scatter draws one marker shape for all its points")
    elif isinstance(artist, Text):
        _text_placement(artist)  # raises for a text placed otherwise
    elif isinstance(artist, Line2D):
        _fractions(artist)


def _placements(axes: Any) -> tuple:
    """``(fractions, transform)``: the ways of placing a vertex in ``axes``,
    which coordinates (x, y) are axes fractions."""
    return (((False, False), axes.transData),
            ((False, True), axes.get_xaxis_transform()),
            ((True, False), axes.get_yaxis_transform()),
            ((True, True), axes.transAxes))


def _fractions(artist: Line2D | Text) -> tuple[bool, bool]:
    """Which coordinates of a line's vertices or a text's anchor are axes
    fractions (x, y)."""
    if isinstance(artist, Text):
        return _text_placement(artist)[0]
    transform = artist.get_transform()
    for fractions, placed in _placements(artist.axes):
        if transform == placed:
            return fractions
    raise TypeError("a page line has its vertices in data coordinates or axes fractions")


def _in_data(artist: Line2D | Text, vertices: np.ndarray) -> np.ndarray:
    """``vertices`` of a line (or a text's anchor) in data coordinates of
    the current view."""
    if artist.axes is None:
        return vertices
    fractions = _fractions(artist)
    if not any(fractions):
        return vertices
    vertices = vertices.copy()
    limits = (artist.axes.get_xlim(), artist.axes.get_ylim())
    for k in (0, 1):
        if fractions[k]:
            low, high = limits[k]
            vertices[:, k] = low + vertices[:, k] * (high - low)
    return vertices


def _text_offset(text: Text) -> list[float]:
    """How far (points, y up) ``text`` is drawn from its anchor: zero for
    ``transData`` (or ``transAxes``), the shift of ``offset_copy``."""
    return _text_placement(text)[1]


def _text_placement(text: Text) -> tuple[tuple[bool, bool], list[float]]:
    """Which coordinates of ``text``'s anchor are axes fractions (x, y), and
    its offset from the anchor in points (y up): its transform is one of
    :func:`_placements` shifted by a fixed offset at most."""
    axes = text.axes
    transform = text.get_transform()
    probe = np.array([[0.0, 0.0], [1.0, 1.0]])
    drawn_at = transform.transform(probe)
    for fractions, placed in _placements(axes):
        if transform == placed:
            return fractions, [0.0, 0.0]
    for fractions, placed in _placements(axes):
        shift = drawn_at - placed.transform(probe)
        if np.allclose(shift[0], shift[1], atol=1e-9):
            return fractions, [float(v) for v in shift[0] * 72.0 / text.figure.dpi]
    raise TypeError("a page text is anchored in data coordinates or axes fractions "
                    "(offset_copy of ax.transData or ax.transAxes at most)")


def _scatter_style(collection: PathCollection, common: dict) -> dict:
    """One marker path (unit size: scaled by ``sqrt(size)`` points) and, per
    point (repeated when shorter), sizes in points², face and edge colours,
    edge widths in points."""
    collection.update_scalarmappable()  # colours from a colormap, as a draw makes them
    path = collection.get_paths()[0]
    vertices = path.vertices
    codes = path.codes if path.codes is not None else [1] + [2] * (len(vertices) - 1)
    return {
        "type": "scatter", **common,
        "path": _path_rows(codes, vertices),
        "sizes": [float(v) for v in collection.get_sizes()],
        "faces": [_rgba(c) for c in collection.get_facecolors()],
        "edges": [_rgba(c) for c in collection.get_edgecolors()],
        "widths": [float(v) for v in collection.get_linewidths()],
        "join": _JOINS.get(str(collection.get_joinstyle() or "round"), "round"),
        "cap": _CAPS.get(str(collection.get_capstyle() or "butt"), "butt"),
    }


def _text_style(text: Text, common: dict) -> dict:
    """String, font (the family matplotlib resolves, size in points, weight,
    style), colour, alignment, rotation (degrees) and offset from the anchor
    (points). Plain text: mathtext (``$...$``) is drawn as written."""
    from matplotlib import font_manager

    properties = text.get_fontproperties()
    try:
        family = font_manager.get_font(font_manager.findfont(properties)).family_name
    except Exception:  # pragma: no cover - no font file: the browser's sans-serif
        family = "sans-serif"
    weight = properties.get_weight()
    spacing = text.get_linespacing()
    return {
        "type": "text", **common,
        "text": text.get_text(),
        "family": family,
        "size": float(properties.get_size_in_points()),
        "weight": int(font_manager.weight_dict.get(weight, weight)),
        "style": str(properties.get_style()),
        "color": _rgba(text.get_color(), text.get_alpha()),
        "ha": str(text.get_horizontalalignment()),
        "va": str(text.get_verticalalignment()),
        "rotation": float(text.get_rotation()),
        "linespacing": float(spacing) if isinstance(spacing, (int, float)) else 1.2,
        "offset": _text_offset(text),
    }
