"""BlendingExplorer: the blending functions ``b(t) = M · u(t)`` of a basis
matrix beside the segment they build, ``r(t) = sum_i b_i(t) g_i``.

Drawn by the page (see :mod:`.live`): everything on the right is linear in
the four points on screen (the Hermite geometry ``(p0, p1, 3 (h1 - p0),
3 (p1 - h2))`` is a linear map of them too), so the segment, the polygon,
the weighted dots, the spokes, the curve point and the labels move as
``W @ P`` while a point is dragged; the dots' sizes and colours and the
labels' names (which depend on ``t`` and the basis) come with each update
of the kernel, as do the cursor and the dots on the blending functions.
The blending functions themselves are the background (new with a basis).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.transforms import offset_copy

from .. import plot
from .._validation import as_finite_array, as_points, as_real
from ..basis import M_B, M_CR, M_H, M_I, M_S, blending
from ..language import text
from .controls import Control, Readout, dropdown, slider
from .figure import fixed_limits
from .live import LiveFigure

__all__ = ["BlendingExplorer", "BASES"]

#: The lecture's bases: key -> (label, matrix, geometry names).
BASES = {
    "M_I": ("interpolation M_I", M_I, ("p0", "p1", "p2", "p3")),
    "M_B": ("Bézier M_B", M_B, ("p0", "p1", "p2", "p3")),
    "M_S": ("B-spline M_S", M_S, ("p0", "p1", "p2", "p3")),
    "M_CR": ("Catmull-Rom M_CR", M_CR, ("p0", "p1", "p2", "p3")),
    "M_H": ("Hermite M_H", M_H, ("p0", "p1", "m0", "m1")),
}



def _basis_label(key: str, label: str) -> str:
    """The menu's label of the basis ``key`` in the current language (a basis
    of your own keeps its name)."""
    labels = {"M_I": text("interpolation M_I"), "M_B": text("Bézier M_B"),
              "M_S": text("B-spline M_S"), "M_CR": text("Catmull-Rom M_CR"),
              "M_H": text("Hermite M_H")}
    return labels[key] if label == BASES.get(key, (None,))[0] else label


DEFAULT_POINTS = np.array([[0.5, 0.5], [1.5, 3.0], [4.0, 3.2], [5.0, 0.8]])

#: Hermite tangents are drawn as handles at p0 + m0 / HANDLE and
#: p1 - m1 / HANDLE (where a Bézier curve has its inner control points).
HANDLE = 3.0

#: Parameters at which the segment is drawn.
SEGMENT_SAMPLES = np.linspace(0.0, 1.0, 101)


def _geometry(key: str, handles: np.ndarray) -> np.ndarray:
    """The geometry rows ``g_i`` the matrix multiplies, from the four points
    on screen. For M_H the screen shows ``p0, p0 + m0/3, p1 - m1/3, p1``
    (where a Bézier curve has its control points), so the rows are
    ``(p0, p1, 3 (h1 - p0), 3 (p1 - h2))``."""
    if key != "M_H":
        return handles
    p0, h1, h2, p1 = handles
    return np.array([p0, p1, HANDLE * (h1 - p0), HANDLE * (p1 - h2)])


def _segment(matrix: np.ndarray, key: str, handles: np.ndarray) -> np.ndarray:
    """The segment ``r(t) = b(t) · G`` at :data:`SEGMENT_SAMPLES`."""
    return blending(matrix, SEGMENT_SAMPLES) @ _geometry(key, handles)


def _curve_point(matrix: np.ndarray, key: str, t: float, handles: np.ndarray) -> np.ndarray:
    """``r(t) = sum_i b_i(t) g_i``, shape ``(dim,)``."""
    return blending(matrix, t) @ _geometry(key, handles)


def _polygon(key: str, handles: np.ndarray) -> np.ndarray:
    """The polyline through the points on screen; for M_H two handles
    ``p0 h1`` and ``h2 p1`` (a NaN row between them), not one polygon."""
    if key != "M_H":
        return handles
    gap = np.full((1, handles.shape[1]), np.nan)
    return np.vstack([handles[:2], gap, handles[2:]])


def _rows_on_screen(key: str) -> list[int]:
    """Which geometry row each on-screen point stands for."""
    return [0, 2, 3, 1] if key == "M_H" else [0, 1, 2, 3]


class BlendingExplorer(LiveFigure):
    """A ``t`` slider over the blending functions of a basis matrix.

    Left: ``b_0(t) .. b_3(t)`` with a cursor at ``t``. Right: the four
    geometry points (drag them), each drawn with an area proportional to its
    weight ``|b_i(t)|`` (a ring when the weight is negative), the segment
    ``r(t) = G · M · u(t)`` and the curve point at ``t``, the weighted sum.
    With ``M_H`` the last two rows are tangents, shown as handles at
    ``p0 + m0/3`` and ``p1 - m1/3``: on the same four points, Hermite and
    Bézier then draw the same curve.

    Parameters
    ----------
    basis : str, default "M_B"
        A key of :data:`BASES`, or of ``bases``.
    points : array_like, shape (4, 2), optional
    t : float, default 0.35
    bases : dict, optional
        More bases: ``{"name": 4x4 matrix}``, geometry read as four points.
    style : {"default", "projector"}, optional
        ``"projector"``: larger fonts, lines and markers and colour-blind-safe
        colours, for the lecture hall (:mod:`splinekit.style`).
    """

    def __init__(
        self,
        basis: str = "M_B",
        points: Any = None,
        t: float = 0.35,
        bases: dict | None = None,
        style: str | None = None,
    ):
        self.bases = dict(BASES)
        for name, matrix in (bases or {}).items():
            matrix = as_finite_array(matrix, f"bases[{name!r}]")
            if matrix.shape != (4, 4):
                raise ValueError(f"bases[{name!r}] must be a 4x4 matrix, got {matrix.shape}")
            self.bases[str(name)] = (str(name), matrix, ("g0", "g1", "g2", "g3"))
        if basis not in self.bases:
            raise ValueError(f"basis must be one of {', '.join(self.bases)}; got {basis!r}")
        points = as_points(DEFAULT_POINTS if points is None else points, "points",
                           min_count=4, dims=(2,))
        if len(points) != 4:
            raise ValueError(f"points must be 4 points (one cubic segment), got {len(points)}")
        t = as_real(t, "t")
        if not 0 <= t <= 1:
            raise ValueError(f"t must lie in [0, 1], got {t:g}")
        super().__init__(figsize=(8.4, 3.6), style=style)
        left = self.figure.add_axes((0.06, 0.12, 0.36, 0.78))
        right = self.figure.add_axes((0.5, 0.06, 0.48, 0.9))
        self.axes = (left, right)
        left.set_xlim(0, 1)
        left.set_ylim(-0.45, 1.15)
        left.set_autoscale_on(False)
        left.axhline(0, color="0.8", linewidth=0.8, zorder=0)
        left.set_xlabel("t", fontsize=9, labelpad=1)
        left.tick_params(labelsize=8)
        left.locator_params(nbins=5)
        self.blending = plot.blending_functions(left, self.bases[basis][1], t)
        right.set_aspect("equal", adjustable="box")
        fixed_limits(right, points, margin=0.3)
        right.tick_params(labelsize=8)
        right.locator_params(nbins=5)
        colors = [self.color(c) for c in plot.BLENDING_COLORS]
        (self.segment,) = right.plot([], [], color="black", linewidth=2, zorder=2)
        (self.polygon,) = right.plot([], [], color="0.6", linestyle="--", linewidth=1, zorder=1)
        self.spokes = [right.plot([], [], color=c, linewidth=1.0, zorder=1)[0] for c in colors]
        self.weights = right.scatter(points[:, 0], points[:, 1], s=np.full(4, 50.0),
                                     facecolors=colors, edgecolors=colors, linewidths=1.5,
                                     zorder=3)
        (self.handles,) = right.plot(points[:, 0], points[:, 1], linestyle="none", marker="o",
                                     markersize=4, color="black", zorder=4)
        (self.point,) = right.plot([], [], linestyle="none", marker="o", markersize=9,
                                   color="black", markerfacecolor=self.color("yellow"), zorder=5)
        offset = offset_copy(right.transData, fig=self.figure, x=7, y=5, units="points")
        self.labels = [right.text(0, 0, "", fontsize=9, color=c, zorder=6, transform=offset)
                       for c in colors]
        # the weights change with every t: an HTML line is cheaper than figure text
        self.readout = self._readout("readout", Readout())
        self._shown_matrix: np.ndarray | None = None
        self._declare_layers()

        options = [(_basis_label(key, label), key) for key, (label, _, _) in self.bases.items()]
        self._bind("basis", dropdown(text("basis"), options, basis, width="240px"))
        self._bind("t", slider("t", t, 0.0, 1.0, 0.01))
        self._start({"basis": basis, "t": t, "points": points})

    def _declare_layers(self) -> None:
        """What the page draws: the right side as ``W @ P``, each from its
        construction on the four points; the cursor and the dots on the
        blending functions from the kernel (they follow ``t``, not the
        points)."""
        basis = lambda c: c["key"]  # noqa: E731
        at_t = lambda c: (c["key"], c["t"])  # noqa: E731
        point = lambda c, P: _curve_point(c["matrix"], c["key"], c["t"], P)  # noqa: E731
        self._page_layer("cursor", self.blending.cursor, target=None)
        self._page_layer("blending-dots", self.blending.dots, target=None)
        self._page_layer("segment", self.segment, key=basis,
                         vertices=lambda c, P: _segment(c["matrix"], c["key"], P))
        self._page_layer("polygon", self.polygon, key=basis,
                         vertices=lambda c, P: _polygon(c["key"], P))
        for i, spoke in enumerate(self.spokes):
            self._page_layer(f"spoke-{i}", spoke, key=at_t,
                             vertices=lambda c, P, i=i: np.vstack([point(c, P), P[i]]))
        self._page_layer("weights", self.weights, vertices=lambda c, P: P)
        self._page_layer("handles", self.handles, vertices=lambda c, P: P)
        self._page_layer("point", self.point, key=at_t, vertices=point)
        for i, label in enumerate(self.labels):
            self._page_layer(f"label-{i}", label, vertices=lambda c, P, i=i: P[i])

    # -- public actions -------------------------------------------------------
    def set_t(self, t: float) -> bool:
        """Move the cursor to ``t`` in [0, 1]."""
        return self._apply(t=t)

    def move_point(self, index: int, xy: Any, preview: bool = False) -> bool:
        """Move geometry point ``index`` (0..3) to ``xy``."""
        return self._move_state_point(index, xy, preview, count=4)

    @property
    def weights_at_t(self) -> np.ndarray:
        """``b(t)`` at the current ``t``."""
        return self._computed["weights"].copy()

    @property
    def curve_point(self) -> np.ndarray:
        """``r(t) = sum_i b_i(t) g_i`` at the current ``t``."""
        return self._computed["point"].copy()

    # -- state -> picture -------------------------------------------------------
    def _compute(self, state: dict[str, Any], preview: bool) -> dict[str, Any]:
        key = state["basis"]
        if key not in self.bases:
            raise ValueError(f"basis must be one of {', '.join(self.bases)}; got {key!r}")
        _, matrix, names = self.bases[key]
        t = as_real(state["t"], "t")
        if not 0 <= t <= 1:
            raise ValueError(f"t must lie in [0, 1], got {t:g}")
        handles = state["points"]
        return {
            "matrix": matrix, "t": t, "names": names, "handles": handles, "key": key,
            "weights": blending(matrix, t), "point": _curve_point(matrix, key, t, handles),
        }

    def _show(self, computed: dict[str, Any]) -> None:
        if self._shown_matrix is None or not np.array_equal(computed["matrix"], self._shown_matrix):
            self._stale_background = True  # the blending functions are the background
            self._shown_matrix = computed["matrix"]
        self.blending.update(computed["matrix"], computed["t"])
        # the page layers' vertices follow from their declarations: here their
        # style (sizes, colours, names), which depends on t and the basis
        rows = _rows_on_screen(computed["key"])
        weights = computed["weights"][rows]  # the weight of each point on screen
        colors = [self.color(plot.BLENDING_COLORS[r]) for r in rows]
        self.weights.set_sizes(30.0 + 600.0 * np.abs(weights))
        self.weights.set_edgecolors(colors)
        self.weights.set_facecolors(
            [c if w >= 0 else "none" for c, w in zip(colors, weights, strict=True)]
        )
        for spoke, w, row, color in zip(self.spokes, weights, rows, colors, strict=True):
            # a tangent is weighted as a vector, not as a point: no spoke
            is_point = computed["names"][row].startswith(("p", "g"))
            spoke.set_color(color)
            spoke.set_alpha(float(min(1.0, 0.15 + abs(w))))
            spoke.set_visible(is_point)
        for label, row, color in zip(self.labels, rows, colors, strict=True):
            label.set_text(computed["names"][row])
            label.set_color(color)
        self.readout.value = text(
            "t = {t}: b(t) = ({weights}), sum {total}", t=f"{computed['t']:.2f}",
            weights=", ".join(f"{w:.3f}" for w in computed["weights"]),
            total=f"{computed['weights'].sum():.3f}")

    def _controls_box(self) -> list[list[Control]]:
        return [[self.controls["basis"]], [self.controls["t"]], [self.readout]]

    def _targets(self):
        return [("points", self.axes[1], self._state["points"])]

    def _drag_to(self, name: str, index: int, xy: np.ndarray, preview: bool) -> bool:
        return self.move_point(index, xy, preview=preview)
