"""ArcLengthExplorer: the lecture's arc-length table (Bogenlängentabelle)
beside its curve, and one lookup ``s -> t`` step by step.

Drawn by the page (see :mod:`.live`): the curve, its control polygon and the
points of the table's rows (the rows' parameters depend on the curve type
and the steps, not on the points) are ``W @ P``; what depends on the
lengths comes from the kernel after each update: the ticks across the
curve, the table graph, the lookup's marks (visited rows, bracket, level,
the parameter found) and the found and exact points.
"""

from __future__ import annotations

import html
from typing import Any

import numpy as np

from .. import plot
from .._validation import as_points, as_real
from ..arclength import ArcLengthTable
from ..language import text
from ..speed import ConstantSpeed
from .controls import Control, IntSlider, Readout, ToggleButtons, dropdown, nice_step, slider
from .editor_kinds import EDITOR_KINDS, editor_kind, kind_options, remake_curve
from .figure import fixed_limits
from .live import LiveFigure, _in_its_language

__all__ = ["ArcLengthExplorer"]

#: Four points: a Catmull-Rom curve of three segments, like the slide's
#: table (3 segments x 8 steps).
DEFAULT_POINTS = np.array([[0.0, 0.0], [2.0, 6.0], [9.0, 7.0], [14.0, 1.0]])


#: Height of the box with the table and the lookup's steps, in CSS pixels:
#: with the controls beside it and the figure below, the widget fits a
#: window about 900 px high.
TABLE_HEIGHT = 400


def _lookup_html(lookup: Any) -> str:
    """The table with the visited and bracketing rows marked, and the steps
    of the lookup beside it, in a compact font (the HTML widget's own line
    height is that of a control row)."""
    styles = {row: "background:#fff3c4" for row in lookup.visited}
    for row in (lookup.lower, lookup.upper):
        styles[row] = "background:#ffd27a;font-weight:bold"
    table = lookup.table.to_html(styles=styles, notes=lookup._marks())
    steps = "<br>".join(html.escape(line) for line in lookup.sentences())
    return (
        "<div style='display:flex;flex-flow:row wrap;gap:0.5em 1.5em;align-items:flex-start;"
        "font-size:12px;line-height:1.2'>"
        f"<div style='white-space:nowrap'>{table}</div>"
        f"<div style='max-width:360px'><code style='font-size:12px'>{steps}</code></div></div>"
    )


class ArcLengthExplorer(LiveFigure):
    """Find the parameter for a distance along the curve with the table.

    Left: the curve, the points of the table rows (one tick per row), the
    two rows that bracket the distance and the point the table gives; a
    ring marks the exact arc-length point for comparison (it separates from
    the dot when the table is coarse). Right: the table as a graph, ``s``
    against the parameter ``t``: the distance ``s`` (slider) as a
    horizontal line, the rows the binary search visits (numbered by colour,
    light to dark), the bracket, and the interpolated parameter. Beside the
    figure: the table itself with the visited rows marked, and the steps.

    Parameters
    ----------
    points : array_like, shape (n, 2), optional
    kind : str, default "catmull-rom"
        Curve type (a key of :data:`~splinekit.widgets.CURVE_KINDS`).
    steps : int, default 8
        Table rows per segment.
    s : float, optional
        Distance to look up, default 40% of the length.
    method : {"quadrature", "chord"}
        How the table measures each piece.
    style : {"default", "projector"}, optional
        ``"projector"``: larger fonts, lines and markers and colour-blind-safe
        colours, for the lecture hall (:mod:`splinekit.style`).
    """

    def __init__(
        self,
        points: Any = None,
        kind: str = "catmull-rom",
        steps: int = 8,
        s: float | None = None,
        method: str = "quadrature",
        style: str | None = None,
    ):
        points = as_points(DEFAULT_POINTS if points is None else points, "points", dims=(2,))
        curve = editor_kind(kind).make(points)
        table = ArcLengthTable(curve, steps, method=method)
        fraction = 0.4 if s is None else as_real(s, "s") / max(table.length, 1e-300)
        super().__init__(figsize=(9.0, 3.6), style=style)
        self._cache: tuple | None = None
        left = self.figure.add_axes((0.01, 0.03, 0.47, 0.94))
        right = self.figure.add_axes((0.58, 0.13, 0.4, 0.84))
        self.axes = (left, right)
        outline = curve(plot.curve_samples(curve, 32))
        fixed_limits(left, np.vstack([points, outline]), margin=0.08)
        left.set_xticks([])
        left.set_yticks([])
        self.polygon = plot.control_polygon(left, points, markersize=6, alpha=0.7)
        self.curve = plot.curve(left, curve, per_segment=48, linewidth=1.5)
        self.rows = plot.sample_ticks(left, curve, table.t, length=0.5, color="tab:blue")
        (self.bracket,) = left.plot([], [], linestyle="none", marker="o", markersize=8,
                                    color=self.color("tab:orange"), zorder=5)
        (self.found,) = left.plot([], [], linestyle="none", marker="o", markersize=9,
                                  color=self.color("tab:red"), zorder=6)
        (self.exact,) = left.plot([], [], linestyle="none", marker="o", markersize=15,
                                  markerfacecolor="none", markeredgecolor="black", zorder=6)
        start, end = curve.domain
        right.set_xlim(start, end)
        self._s_limit = 1.3 * table.length
        right.set_ylim(0, self._s_limit)
        right.set_autoscale_on(False)
        right.set_xlabel(text("parameter t"), fontsize=9, labelpad=1)
        right.set_ylabel(text("arc length s"), fontsize=9, labelpad=1)
        right.tick_params(labelsize=8)
        right.locator_params(nbins=5)
        self.graph = plot.arc_length_table(right, table)
        (self.level,) = right.plot([start, end], [0, 0], color=self.color("tab:red"), linewidth=1.0,
                                   linestyle="--")
        (self.drop,) = right.plot([], [], color=self.color("tab:red"), linewidth=1.0)
        self.visited = right.scatter([], [], s=40, c=[], cmap="Greys", vmin=-1, vmax=8,
                                     edgecolors="black", linewidths=0.5, zorder=4)
        (self.ends,) = right.plot([], [], linestyle="none", marker="o", markersize=8,
                                  color=self.color("tab:orange"), zorder=5)
        (self.answer,) = right.plot([], [], linestyle="none", marker="o", markersize=8,
                                    color=self.color("tab:red"), zorder=6)
        self._declare_layers()

        # a box of fixed height (the table scrolls in it): a lookup that marks
        # other rows must not move the figure below it while a point is dragged
        self.table_view = self._readout("table", Readout(points=True, height=TABLE_HEIGHT))
        # a round step (0.1 for a length of 57): round distances lie on its grid
        self.controls["s"] = slider(text("distance s"), fraction * table.length, 0.0, table.length,
                                    nice_step(table.length / 500))
        self._listen(self.controls["s"], self.set_distance)
        self._bind("steps", IntSlider(value=steps, min=1, max=32,
                                      description=text("steps per segment")))
        self._bind("method", ToggleButtons(
            options=[(text("quadrature"), "quadrature"), (text("chord"), "chord")],
            value=method, description=text("pieces by")))
        self._bind("kind", dropdown(text("curve"), kind_options(), kind))
        self._start({"points": points, "kind": kind, "steps": steps, "method": method,
                     "fraction": float(fraction)})

    def _declare_layers(self) -> None:
        """Curve, polygon and the rows' points as ``W @ P``; the rest from the kernel."""
        samples = lambda c: plot.curve_samples(c["curve"], self.curve.per_segment)  # noqa: E731
        self._page_layer("polygon", self.polygon.line, vertices=lambda c, P: P)
        self._page_layer("curve", self.curve.line, key=lambda c: c["kind"],
                         vertices=lambda c, P: self._curve(c, P)(samples(c), check=False))
        self._page_layer("rows", self.rows.dots,
                         key=lambda c: (c["kind"], c["table"].t.tobytes()),
                         vertices=lambda c, P: self._curve(c, P)(c["table"].t, check=False))
        from_kernel = {
            "ticks": self.rows.ticks, "bracket": self.bracket, "found": self.found,
            "exact": self.exact, "graph": self.graph.line, "level": self.level,
            "drop": self.drop, "visited": self.visited, "ends": self.ends, "answer": self.answer,
        }
        for id, artist in from_kernel.items():
            self._page_layer(id, artist)

    @staticmethod
    def _curve(computed: dict[str, Any], points: np.ndarray):
        """The curve shown for the state's points, else (unit points, for
        ``W``) the same kind's on ``points``, on the trusted path."""
        if points is computed["points"]:
            return computed["curve"]
        return EDITOR_KINDS[computed["kind"]].make(points, check=False)

    # -- public ---------------------------------------------------------------------
    @_in_its_language
    def set_distance(self, s: float) -> bool:
        """Look up the arc length ``s`` (in ``[0, length]``)."""
        try:
            value = as_real(s, "s")
            length = self._computed["table"].length
            if not 0 <= value <= length:
                raise ValueError(text("s must lie in [0, {length}] (the length), got {value}",
                                      length=f"{length:.4g}", value=f"{value:g}"))
        except (TypeError, ValueError) as error:
            self._fail(error)
            return False
        return self._apply(fraction=value / length if length > 0 else 0.0)

    def move_point(self, index: int, xy: Any, preview: bool = False) -> bool:
        """Move control point ``index`` to ``xy``; the table is rebuilt."""
        return self._move_state_point(index, xy, preview)

    @property
    def table(self) -> ArcLengthTable:
        """The table currently shown."""
        return self._computed["table"]

    @property
    def lookup(self):
        """The current lookup (:class:`splinekit.arclength.TableLookup`)."""
        return self._computed["lookup"]

    # -- state -> picture -----------------------------------------------------------
    def _tables(self, state: dict[str, Any], preview: bool) -> tuple:
        """Curve, table and exact solver; rebuilt only when the curve or the
        table changes (moving the distance slider reuses them)."""
        key = (state["points"].tobytes(), state["kind"], state["steps"], state["method"])
        if self._cache is None or self._cache[0] != key:
            curve = remake_curve(state["kind"], state["points"], self._computed)
            table = ArcLengthTable(curve, state["steps"], method=state["method"])
            self._cache = (key, curve, table, None)
        if not preview and self._cache[3] is None:
            self._cache = self._cache[:3] + (ConstantSpeed(self._cache[1], steps=8),)
        return self._cache[1:]

    def _compute(self, state: dict[str, Any], preview: bool) -> dict[str, Any]:
        curve, table, exact_solver = self._tables(state, preview)
        fraction = as_real(state["fraction"], "fraction")
        if not 0 <= fraction <= 1:
            raise ValueError(f"s must lie in [0, length], got {fraction:g} of the length")
        s = fraction * table.length
        lookup = table.lookup(s)
        # the exact point needs its own solver: left out while dragging
        exact = curve(exact_solver.parameter(fraction), check=False) if exact_solver else None
        # the table's and the lookup's parameters lie in the domain
        return {
            "curve": curve, "kind": state["kind"], "table": table, "lookup": lookup, "s": s,
            "points": state["points"], "found": curve(lookup.t, check=False), "exact": exact,
            "rows": curve(table.t, check=False),
            "row_tangents": curve(table.t, derivative=1, check=False),
        }

    def _show(self, computed: dict[str, Any]) -> None:
        table, lookup, curve = computed["table"], computed["lookup"], computed["curve"]
        self.rows.set_ticks(computed["rows"], computed["row_tangents"])
        ends = computed["rows"][[lookup.lower, lookup.upper]]
        self.bracket.set_data(ends[:, 0], ends[:, 1])
        self.found.set_data([computed["found"][0]], [computed["found"][1]])
        if computed["exact"] is not None:
            self.exact.set_data([computed["exact"][0]], [computed["exact"][1]])
        self.exact.set_visible(computed["exact"] is not None)
        self.graph.update(table)
        start, end = curve.domain
        s = computed["s"]
        self.level.set_data([start, end], [s, s])
        self.drop.set_data([lookup.t, lookup.t], [0, s])
        visited = np.array(lookup.visited, dtype=int)
        self.visited.set_offsets(np.column_stack([table.t[visited], table.s[visited]])
                                 if len(visited) else np.empty((0, 2)))
        self.visited.set_array(np.arange(len(visited), dtype=float))
        self.ends.set_data(table.t[[lookup.lower, lookup.upper]],
                           table.s[[lookup.lower, lookup.upper]])
        self.answer.set_data([lookup.t], [s])

    def _after(self, state: dict[str, Any], computed: dict[str, Any]) -> None:
        right = self.axes[1]
        start, end = computed["curve"].domain
        length = computed["table"].length
        if right.get_xlim() != (start, end) or length > self._s_limit:
            # another curve type or a much longer curve: new fixed limits, full redraw
            right.set_xlim(start, end)
            if length > self._s_limit:
                self._s_limit = 1.3 * length
                right.set_ylim(0, self._s_limit)
            self._stale_background = True

    def _sync_extra(self) -> None:
        # the table beside the figure follows like a control (during a drag
        # at most every CONTROLS_INTERVAL)
        self.table_view.value = _lookup_html(self._computed["lookup"])
        length = max(self._computed["table"].length, 1e-12)
        self._put(self.controls["s"], self._computed["s"], max=length,
                  step=nice_step(length / 500))

    def _controls_box(self) -> list[list[Control]]:
        c = self.controls
        return [[c["s"], c["steps"], c["method"], c["kind"]], [self.table_view]]

    def _targets(self):
        return [("points", self.axes[0], self._state["points"])]

    def _drag_to(self, name: str, index: int, xy: np.ndarray, preview: bool) -> bool:
        return self.move_point(index, xy, preview=preview)
