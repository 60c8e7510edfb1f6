"""LiveFigure: the state -> compute -> show cycle every widget of the lessons shares.

How a live figure works
-----------------------
- **State -> compute -> show.** The inputs of a figure are one dict, its
  *state*. :meth:`LiveFigure._apply` makes a new state, ``_compute(state,
  preview)`` computes what it shows (pure: it may raise), ``_show(computed)``
  moves the matplotlib artists (``set_data``; nothing is re-created). An
  error anywhere becomes the widget's message and the figure keeps its last
  good state; a handler never raises.
- **Matplotlib draws what stands still** (:mod:`.background`): axes, ticks,
  text and static artists, with Agg, at the page's device pixel ratio, sent
  as one PNG per view (the page tells its ratio and width; a new picture
  only when the view, the size or a static artist changes).
- **The page draws what moves** (:mod:`.layers`, ``page.js``): each moving
  artist is a *page layer* drawn on a canvas over the picture in the
  artist's style. A layer linear in a draggable point set ``P`` is drawn as
  ``W @ P`` on every pointer move, with ``W`` from the library
  (:func:`splinekit.weights.linear_weights`); the kernel is not asked
  during the drag. Layers that are not linear (a convex hull) come from the
  kernel after each update, asynchronously.
- **Pacing** (:mod:`.page`): the page sends at most two messages
  unanswered and merges moves (the newest wins). While a drag moves only
  ``W @ P`` layers the kernel hears nothing but the press and the release
  (or a move every :attr:`LiveFigure.DRAG_REPORT_MS`, if set: the
  controls then follow); while something the kernel computes is visible
  (a hull, a curve that is not linear) every move goes, two at a time. On
  release the kernel confirms: the page then shows exactly the kernel's
  state (its points, its ``W``, its data).
- **Input** (:mod:`.pointer`): mouse, touch and pen drag a point;
  Tab selects, the arrow keys move it (Shift: ten steps); a double-click
  adds or removes a point. All of it arrives as plain methods in data
  coordinates (``live.pointer.press / move / release / nudge / add /
  remove``), which tests call without a browser.
- **Controls** (:mod:`.controls`): sliders, menus and readouts bound to
  state entries, plain Python objects drawn by the page itself, inside the
  figure's one widget (its traits ``controls``, ``values``, ``message``).
  The page sends a slider's moves paced as the pointer's, and sets
  ``values`` (and ``points``, after a drag) when a control is let go, so
  that a cell observing the widget's traits sees the change.
- **One widget, at once**: ``.widget`` is the page widget
  (:class:`~.page.PageCanvas`); after the first update it already holds the
  scene, the layers' data and ``W`` and a picture at device pixel ratio 1
  (a page that tells its own ratio gets a new one).
- **Static picture**: the display bundle of ``.widget`` carries an
  ``image/png`` of the whole figure (:meth:`LiveFigure.to_png`), what a
  notebook shows where no widget frontend runs (GitHub, nbviewer, nbval).

How to port a widget onto the layer
-----------------------------------
Subclass :class:`LiveFigure` and, in ``__init__``:

1. ``super().__init__(figsize, style=style)`` (take a
   ``style`` argument: ``"projector"`` draws larger points at the same
   pixels, :mod:`splinekit.style`; give colours as ``self.color("tab:red")``
   so that they turn colour-blind-safe there); make axes and artists on
   ``self.figure`` (fixed limits: :func:`.figure.fixed_limits`; no
   autoscaling later).
   Every artist is *static* (part of the background, re-rendered only when
   a view, the size or a static artist changes: call ``_set_static(artist,
   text=..., visible=...)`` or set ``self._stale_background = True``)
   unless declared moving in one of two ways:

   - **linear**, ``self._page_layer(id, artist, vertices=v, key=k,
     target="points")``, declared once by the function that builds the
     artist's vertices: ``v(computed, P)`` returns them, shape
     ``(vertices, dim)``, for the target's points ``P``, coordinate by
     coordinate, e.g. ``lambda c, P: make_curve(c["kind"], P)(c["samples"])``.
     The figure sets the artist's data from it after ``_show(computed)``
     (``_show`` leaves such an artist's data alone) and makes ``W`` by
     running it on unit points (:func:`splinekit.weights.linear_weights`):
     the page draws the artist as ``W @ P`` on every pointer move.
     ``k(computed)``: what ``W`` depends on besides the point count (``W``
     is made again only when it changes); ``linear=lambda c: ...`` says for
     which values the vertices are linear in ``P`` at all (elsewhere they go
     to the page as data). ``W @ P`` is checked against the vertices on
     every update: a function that is not linear raises
     :class:`~.layers.LayerMismatch` (the update is refused with that
     message; a first update raises it out of the constructor).
   - **kernel-driven**, ``self._page_layer(id, artist)`` (no ``vertices``):
     drawn by the page from the vertices the kernel sends after each update
     (a convex hull, arc-length samples, a motion curve). While such a layer
     is visible, every move of a drag goes to the kernel, two at a time.
     ``self._page_layer(id, artist, selected=True)`` draws ``P[selected]``
     (a selection ring; the page moves it itself, the figure sets its data
     from ``_selected``).
     ``self._page_layer(id, artist, target=None)``: kernel-driven, but
     depending on no draggable point (a cursor at a slider's value): a
     drag need not reach the kernel for it.
     ``self._page_layer(id, artist, follow="hull")``: the page computes
     the vertices itself from the target's points (the convex hull,
     counter-clockwise, as :func:`splinekit.plot.convex_hull_vertices`);
     ``_show`` still sets the artist's data, for the static picture.
     ``self._page_layer(id, artist, follow="release")``: kernel-driven
     and depending on the points, but following them on a drag's release
     only (a readout of the continuity): it does not make the kernel hear
     every move; until the release the page shows what the kernel last sent.

   The page draws ``Line2D`` (line, dashes, markers of any matplotlib
   shape; vertices in data coordinates or, as ``axvline``'s y, in axes
   fractions), ``LineCollection`` (one colour, width and dash for all its
   segments; segments separated by NaN rows), ``Polygon`` (face, edge),
   scatters (``PathCollection`` of ``ax.scatter``: one marker shape, sizes,
   face and edge colours and widths per point; its vertices are the
   offsets) and ``Text`` (plain text, the font matplotlib resolves, colour,
   alignment, rotation; its one vertex is the anchor, sent in data
   coordinates also when it is placed in axes fractions, an ``offset_copy``
   shift in points is kept), in 2-D rectilinear axes with
   linear scales. Per-point sizes and colours and a text's string are
   style: the kernel sends them with each update (``W @ P`` moves the
   points, e.g. labels that follow their points). Lines in 3-D axes
   (``Line3D``) are kernel-driven: the page projects their 3-D vertices
   with the projection of the picture it shows, so a time step costs no
   picture and turning the view only a new background.
2. Build controls and bind them: ``self._bind(name, control, key=...,
   to_state=..., from_state=...)`` (helpers ``slider``, ``dropdown`` and
   the classes in :mod:`.controls`); ``self._listen(control, handler)`` for
   a control that is no plain copy of a state entry, and ``self._put(control,
   value, min=..., max=...)`` in ``_sync_extra()`` to show the state in it;
   ``self._readout(name, Readout())`` for HTML the kernel writes among the
   controls. ``_controls_box()`` returns the layout: groups (lists) of
   controls, each group a column, the groups side by side.
3. Implement ``_compute(state, preview) -> computed`` (pure; may raise: the
   widget shows the message and keeps its last good state) and
   ``_show(computed)``; call ``self._start(initial_state)`` last.
4. Input: ``_targets()`` lists the draggable point sets ``(name, axes,
   points)``; ``_drag_to(name, index, xy, preview)`` moves one (usually
   ``self._move_state_point``); ``_picked(name, index)`` and
   ``_selected(name)`` for a selection; ``_key_step()`` for the arrow keys;
   ``_add_point(name, xy, after)`` and ``_remove_point(name, index)`` where
   points can be added or removed (refuse by raising ``ValueError``: it
   becomes the message). A target is moved by the page itself (``local``)
   when a page layer draws it; otherwise every move goes to the kernel. A
   press away from every point is passed to matplotlib on figures with 3-D
   axes (turning the view gives a new background).
5. Tests without a browser: drive the widget through its controls
   (``live.controls[name].value = v``), its actions (``move_point``, ...),
   ``live.pointer.press / move / release / nudge / add / remove`` (data
   coordinates); read
   ``live.state``, ``live.message``, the artists, and :meth:`page_state`
   (``(scene, update, W)``: what the page gets). ``tests/fakepage.py``
   attaches a page that says hello and records what the kernel sends. In
   the browser, ``tests/browser/live.py`` checks that the page shows the
   kernel's state (``kernel_picture``: the picture pixel for pixel, the
   layers as data) and ``tests/browser/rates.py`` measures a drag.

Every widget is drawn by the page: ``curve_editor.py`` (every kind; add
and remove points), ``blending_explorer.py`` (scatter and text layers as
``W @ P``, a cursor with ``target=None``), ``sampling_comparison.py`` and
``arclength_explorer.py`` (linear layers beside kernel-driven ones),
``motion_editor.py`` (keys as ``W @ P`` with ``W`` the identity; the
motion curve, speed and path samples kernel-driven) and ``camera_path.py``
(3-D lines kernel-driven, projected by the page).
"""

from __future__ import annotations

import collections
import functools
import logging
import os
import pathlib
from typing import Any

import numpy as np
import traitlets

from .._validation import as_index, as_xy
from ..language import get_language, speaking, text
from ..style import check_style, color
from . import export, saved
from .background import Painter
from .controls import Control, ControlSync, Readout, nice_step
from .figure import keep_inside, new_figure, short_message
from .layers import PageLayer, drawn, page_vertices, style_of
from .page import PageCanvas, pack_weights
from .pointer import PICK_RADIUS, PointerInput
from .slider_tables import SliderTables

__all__ = ["LiveFigure"]

log = logging.getLogger("splinekit.widgets")


def _plain(vertices: np.ndarray) -> list:
    """Vertices as JSON lists, NaN (a break) as None."""
    vertices = np.asarray(vertices, dtype=float)
    finite = np.isfinite(vertices)
    if finite.all():
        return vertices.tolist()
    return np.where(finite, vertices, None).tolist()


def _in_its_language(method: Any) -> Any:
    """``method`` of a figure, run in the figure's language (what it writes
    then, readouts and messages, is in the language the figure was made in)."""
    @functools.wraps(method)
    def run(self: LiveFigure, *args: Any, **kwargs: Any) -> Any:
        with speaking(self.language):
            return method(self, *args, **kwargs)
    return run


class LiveFigure:
    """Base class of the widgets: one figure, its controls, its state, its page.

    See the module's documentation for how a widget is built on it.
    """

    #: While dragging, the controls (sliders, readouts) follow at most this
    #: often (seconds); the release shows the final values.
    CONTROLS_INTERVAL = 0.1
    #: While the page drags a point and only ``W @ P`` layers move, it tells
    #: the kernel at most this often (milliseconds; the controls follow);
    #: None: only on release (the default). Each message costs the page about
    #: 14 ms of main-thread time: reporting ten times a second took a
    #: 60 Hz drag from about 59 to about 47 visible updates a second at
    #: device pixel ratio 2 (tests/browser/test_live_layer.py).
    DRAG_REPORT_MS: float | None = None
    #: How far outside its axes' view a point may be put, in spans of the
    #: view on each side. Further out the figure cannot show it (nor widen
    #: its view to it: such numbers overflow in the curves' arithmetic), and
    #: the move is refused.
    REACH = 100.0
    #: How many of the ``values`` last published to the page are kept to
    #: tell which entry a page-set ``values`` changed (the page may set it
    #: before the kernel's latest publishes reached it).
    VALUES_KEPT = 32

    def __new__(cls, *args: Any, **kwargs: Any) -> LiveFigure:
        if "canvas" in kwargs:
            raise TypeError(
                f"{cls.__name__} takes no canvas argument: the figure is drawn with Agg and "
                "shown by splinekit's own page widget (ipympl is not used)")
        return super().__new__(cls)

    def __init__(self, figsize: tuple[float, float], style: str | None = None):
        #: The language the figure speaks, the current one when it was made
        #: (:mod:`splinekit.language`): its readouts and messages stay in it.
        self.language = get_language()
        #: "default" or "projector" (larger points, colour-blind-safe colours:
        #: :mod:`splinekit.style`)
        self.style = check_style(style)
        self.figure = new_figure(figsize, self.style)
        self.last_error: BaseException | None = None
        self._state: dict[str, Any] = {}
        self._computed: Any = None
        self._sync = ControlSync(lambda: self._state, self._apply, self._fail,
                                 lambda: self._sync_extra_in_its_language())
        self._sync.INTERVAL = self.CONTROLS_INTERVAL
        self.controls: dict[str, Control] = self._sync.controls
        self._sync.publish = self._publish_controls
        self.painter = Painter(self.figure)
        self.pointer = PointerInput(self)
        self._layers: dict[str, PageLayer] = {}
        self._page: PageCanvas | None = None
        self._message_text = ""
        self._stale_background = False
        self._page_seq = 0
        self._offered_key: tuple | None = None
        self._sent_weights: tuple | None = None
        self._picture_failed = False
        self._weights_version = 0
        self._page_dragging: str | None = None
        #: The last ``values`` published to the page, oldest first.
        self._published: collections.deque[dict] = collections.deque(maxlen=self.VALUES_KEPT)
        #: What the sliders the page asked for show at every stop (:mod:`.slider_tables`).
        self.slider_tables = SliderTables(self)

    # -- what a notebook uses --------------------------------------------------------
    @property
    def widget(self) -> PageCanvas:
        """What a notebook displays: the page widget (controls, message
        line, live figure; its display bundle carries a PNG of the figure)."""
        return self.page

    @property
    def page(self) -> PageCanvas:
        """The live figure in the page (an anywidget): the figure's one widget."""
        if self._page is None:
            width, height = (float(v) for v in self.figure.bbox.size)
            self._page = PageCanvas(self._page_message, self._refresh, owner=self,
                                    layout={"width": f"{width:.0f}px", "max_width": "100%"})
            self._page.scene = {"width": width, "height": height}
            self._page.words = page_words()
            self._page.on_page_state(self._page_state_set)
            self._publish_controls()
        return self._page

    def _repr_mimebundle_(self, **kwargs: Any) -> dict:
        return self.widget._repr_mimebundle_(**kwargs)

    # -- marimo: ``mo.ui.anywidget(figure)`` ---------------------------------------------
    # marimo wraps a widget through its comm (``comm``, ``_model_id``) and its
    # state (``get_state``, ``set_state``) and passes every other attribute on
    # to what it wraps. These four are the page widget's, so the wrapped
    # figure is drawn by its page, its cells run again when a control or a
    # point is let go, and ``.state``, ``.controls``, ``.message`` stay the
    # figure's.
    @property
    def comm(self) -> Any:
        """The page widget's comm."""
        return self.page.comm

    @property
    def _model_id(self) -> str | None:
        return self.page.model_id

    def get_state(self, key: Any = None) -> dict:
        """The page widget's synced traits (``ipywidgets.Widget.get_state``)."""
        return self.page.get_state(key)

    def set_state(self, sync_data: dict) -> None:
        """Set the page widget's synced traits, as the page does."""
        self.page.set_state(sync_data)

    @property
    def message(self) -> str:
        """The text of the message line (empty when the last update worked)."""
        return self._message_text

    @property
    def state(self) -> dict[str, Any]:
        """A copy of the current inputs of the figure."""
        return {k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in self._state.items()}

    @property
    def _syncing(self) -> bool:
        """Whether the widget is putting values into its controls right now."""
        return self._sync.syncing

    def to_png(self) -> bytes:
        """The current figure as PNG bytes (everything drawn, full quality)."""
        return self.painter.full_png()

    def save_html(self, path: str | os.PathLike, *, title: str | None = None,
                  launch: list[dict] | None = None, budget: int | None = None) -> pathlib.Path:
        """Write the figure as one self-contained HTML file that stays live
        without a kernel (:func:`splinekit.widgets.export.save_html`).

        The file holds the page module and the model it runs against
        (``page.js``, ``static_model.js``), the figure's saved state with
        its tables (the kernel's answers at the controls' stops,
        :mod:`.saved`) and a picture of the figure for where no script
        runs. It fetches nothing: it opens from ``file://``, offline, or in
        an iframe. Points can be dragged (what the page draws itself
        follows); controls move in the steps the tables hold. The default
        :class:`~splinekit.widgets.CurveEditor` makes a file of about 400 kB.

        Parameters
        ----------
        path : str or path-like
            The file to write (``.html``).
        title : str, optional
            The page's title (default: the figure's class name).
        launch : list of dict, optional
            ``[{"label": ..., "href": ...}]``: where the figure runs with a
            kernel; the page's notes link there (no links by default).
        budget : int, optional
            The tables' size at most, in bytes (default
            :data:`splinekit.widgets.saved.BUDGET`).

        Returns
        -------
        pathlib.Path
            The file written.

        Examples
        --------
        >>> editor = splinekit.widgets.CurveEditor()  # doctest: +SKIP
        >>> editor.save_html("b-spline-editor.html")  # doctest: +SKIP
        """
        return export.save_html(self, path, title=title, launch=launch,
                                budget=saved.BUDGET if budget is None else budget)

    def close(self) -> None:
        """Close the controls and the widgets of the page (frees their comms)."""
        self._sync.close()
        if self._page is not None:
            self._page.close()

    def color(self, value: Any) -> Any:
        """A colour as this figure draws it in its style (a tableau colour
        becomes an Okabe-Ito colour in the projector style)."""
        return color(value, self.style)

    # -- subclass hooks ------------------------------------------------------------------
    def _compute(self, state: dict[str, Any], preview: bool) -> Any:  # pragma: no cover
        raise NotImplementedError

    def _show(self, computed: Any) -> None:  # pragma: no cover
        raise NotImplementedError

    def _controls_box(self) -> list[list[Control]]:
        """The layout of the controls: groups (each a column), side by side
        and wrapping; by default each control in a group of its own."""
        return [[control] for control in self._sync.named().values()]

    def _after(self, state: dict[str, Any], computed: Any) -> None:
        """Called after a successful update, e.g. to adjust control ranges."""

    def _targets(self) -> list[tuple[str, Any, np.ndarray]]:
        """Draggable point sets: ``(name, axes, points (n, 2))``."""
        return []

    def _reach(self, ax: Any) -> tuple[np.ndarray, np.ndarray]:
        """Lowest and highest ``(x, y)`` of a point in ``ax``: its view
        widened by :attr:`REACH` times its span on each side."""
        low = np.array([min(ax.get_xlim()), min(ax.get_ylim())], dtype=float)
        high = np.array([max(ax.get_xlim()), max(ax.get_ylim())], dtype=float)
        span = high - low
        return low - self.REACH * span, high + self.REACH * span

    def _as_point(self, xy: Any, name: str = "xy", target: str = "points") -> np.ndarray:
        """``xy`` as one finite point ``(x, y)`` that the point set ``target``
        can take: within :meth:`_reach` of its axes (else a ValueError
        naming ``name``)."""
        point = as_xy(xy, name)
        axes = next((ax for set_name, ax, _ in self._targets() if set_name == target), None)
        if axes is None:
            return point
        low, high = self._reach(axes)
        if np.all(point >= low) and np.all(point <= high):
            return point
        raise ValueError(
            f"{name} must lie where the figure can show it, x in [{low[0]:.4g}, {high[0]:.4g}] "
            f"and y in [{low[1]:.4g}, {high[1]:.4g}]; got ({point[0]:.4g}, {point[1]:.4g})")

    def _drag_to(self, name: str, index: int, xy: np.ndarray, preview: bool) -> bool:
        """Move point ``index`` of the set ``name`` to ``xy``."""
        return False

    def _picked(self, name: str, index: int) -> None:
        """A press picked point ``index`` of the set ``name``."""

    def _selected(self, name: str) -> int | None:
        """The selected point of the set ``name`` (None: no selection)."""
        return None

    def _key_step(self) -> tuple[float, float]:
        """How far an arrow key moves a point: a round step near 1/100 of the
        first target's axes."""
        targets = self._targets()
        if not targets:
            return (0.01, 0.01)
        ax = targets[0][1]
        span = min(abs(np.diff(ax.get_xlim())[0]), abs(np.diff(ax.get_ylim())[0]))
        step = nice_step(span / 100)
        return (step, step)

    def _sync_extra(self) -> None:
        """Controls that are not a plain copy of one state entry."""

    @_in_its_language
    def _sync_extra_in_its_language(self) -> None:
        self._sync_extra()

    # -- declaring what moves ------------------------------------------------------------
    def _page_layer(self, id: str, artist: Any, vertices: Any = None, key: Any = None,
                    linear: Any = None, target: str | None = "points",
                    selected: bool = False, follow: str | None = None) -> PageLayer:
        """Register ``artist`` as drawn by the page (see the module's documentation)."""
        if id in self._layers:
            raise ValueError(f"a page layer {id!r} exists already")
        layer = PageLayer(id, artist, target=target, vertices=vertices, key=key, linear=linear,
                          selected=selected, follow=follow)
        self._layers[id] = layer
        return layer

    def _drop_layers(self, prefix: str) -> None:
        """Forget the page layers whose id starts with ``prefix`` (their
        artists were removed)."""
        for id in [i for i in self._layers if i.startswith(prefix)]:
            del self._layers[id]

    # -- state and updates -----------------------------------------------------------------
    def _start(self, state: dict[str, Any]) -> None:
        """The first update: must succeed (bad constructor arguments raise here)."""
        computed = self._compute(state, False)
        self._state, self._computed = dict(state), computed
        self._draw(computed)
        if self.style != "default":  # larger points: margins for the labels
            keep_inside(self.figure)
        self._after(self._state, computed)
        self.page  # the one widget, holding the first state from now on  # noqa: B018
        self._sync.sync()
        self._refresh(full=True)

    @_in_its_language
    def _apply(self, preview: bool = False, full: bool = False, **changes: Any) -> bool:
        """Change the state; redraw, or show why not and keep the last good state.

        Returns True when the change was made.
        """
        state = {**self._state, **changes}
        last = self._state, self._computed
        try:
            computed = self._compute(state, preview)
            self._state, self._computed = state, computed
            self._draw(computed)
            self._after(state, computed)
        except Exception as error:  # a callback must never throw into the void
            self._state, self._computed = last
            self._fail(error)
            return False
        self.last_error = None
        self._set_message("")
        try:
            if self._sync.from_control:
                self._sync.soon()  # a slider moving: the others follow ten times a second
            elif not preview or self._sync.due():
                self._sync.sync()
            self._refresh(full=full)
        except Exception as error:  # drawing failed: say so, keep the (valid) state
            self._fail(error)
            return False
        return True

    def _move_state_point(
        self, index: Any, xy: Any, preview: bool = False, count: int | None = None
    ) -> bool:
        """Replace ``points[index]`` of the state by ``xy``, like a drag.

        Bad arguments (an index outside ``0..count-1``, where ``count``
        defaults to the number of points, ``xy`` not two finite numbers
        or beyond the figure's reach, :meth:`_as_point`) are shown as
        the widget's message; the figure keeps its last good state.
        """
        points = self._state["points"]
        try:
            index = as_index(index, "index", len(points) if count is None else count)
            xy = self._as_point(xy)
        except (TypeError, ValueError) as error:
            self._fail(error)
            return False
        moved = points.copy()
        moved[index] = xy
        return self._apply(preview=preview, points=moved)

    @_in_its_language
    def _fail(self, error: BaseException) -> None:
        log.debug("update refused", exc_info=error)
        self.last_error = error
        self._set_message(short_message(error), error=True)
        if self._computed is not None:
            try:  # put back the artists of the last good state
                self._draw(self._computed)
                self._after(self._state, self._computed)
            except Exception as again:  # pragma: no cover - the last state was drawn before
                log.debug("could not restore the last state", exc_info=again)
        self._sync.sync()
        try:
            self._refresh()
        except Exception as again:  # pragma: no cover
            log.debug("could not redraw", exc_info=again)

    def _draw(self, computed: Any) -> None:
        """Show ``computed`` (of the current state): the widget's artists
        (``_show``), then the page layers' data and ``W`` from their
        declarations (raises :class:`~.layers.LayerMismatch`)."""
        self._show(computed)
        targets: dict[str, np.ndarray] = {}
        for name, _ax, points in self._targets():
            targets.setdefault(name, np.asarray(points, dtype=float))
        for layer in self._layers.values():
            points = targets.get(layer.target)
            selected = self._selected(layer.target) if layer.selected else None
            layer.place(computed, points, selected)

    def _set_static(self, artist: Any, text: str | None = None, visible: bool | None = None):
        """Change an artist of the background (a readout that rarely changes:
        drawing text costs more than all lines); the next picture is new."""
        if text is not None and artist.get_text() != text:
            artist.set_text(text)
            self._stale_background = True
        if visible is not None and artist.get_visible() != visible:
            artist.set_visible(visible)
            self._stale_background = True

    def _set_message(self, text: str, error: bool = False) -> None:
        """Show ``text`` in the message line (red for an error); "" clears it."""
        if text == self._message_text:
            return
        self._message_text = text
        if self._page is not None:
            self._page.message = {"text": text, "error": bool(error and text)}

    # -- controls (see .controls) ------------------------------------------------------------
    def _bind(self, name: str, control: Control, key: str | None = None,
              full: bool = False, to_state: Any = lambda v: v,
              from_state: Any = lambda v: v) -> Control:
        """Register ``control`` under ``name``; its value drives ``state[key]``."""
        return self._sync.bind(name, control, key, full, to_state, from_state)

    def _listen(self, control: Control, handler: Any) -> None:
        """Call ``handler(value)`` when the student changes ``control``."""
        self._sync.listen(control, handler)

    def _put(self, control: Control, value: Any, **options: Any) -> None:
        """Make ``control`` show ``value``, with new ``min``/``max``/``step``."""
        self._sync.put(control, value, **options)

    def _sync_controls(self) -> None:
        """Make the controls show the state."""
        self._sync.sync()

    def _readout(self, name: str, readout: Readout) -> Readout:
        """Register ``readout`` (HTML the kernel writes) among the controls."""
        self._sync.readouts[name] = readout
        return readout

    def _control_specs(self) -> list[dict]:
        """The controls as the page draws them, in display order (group by group)."""
        named = self._sync.named()
        names = {id(control): name for name, control in named.items()}
        groups = [list(group) for group in self._controls_box()]
        listed = {id(control) for group in groups for control in group}
        groups += [[c] for c in named.values() if id(c) not in listed]  # any left out
        specs, seen = [], set()
        for number, group in enumerate(groups):
            for control in group:
                key = id(control)
                if key in seen or key not in names:
                    continue
                seen.add(key)
                specs.append({"name": names[key], **control.spec(), "group": number})
        return specs

    def _publish_controls(self) -> None:
        """The controls' specs and values to the page, in one message."""
        page = self._page
        if page is None:
            return
        named = self._sync.named()
        values = {name: control.json_value() for name, control in named.items()}
        if not self._published or self._published[-1] != values:
            self._published.append(values)
        with page.hold_sync():
            page.controls = self._control_specs()
            page.values = values
        self.slider_tables.touched()

    @_in_its_language
    def _page_state_set(self, keys: list[str], error: Exception | None = None) -> None:
        """The page set ``values`` or ``points`` (a control let go, a drag's
        release): taken like the control and release messages; equal to
        the state, nothing. What is wrong is the message; the figure keeps
        its last good state and puts its own values back into the page."""
        page = self._page
        try:
            if error is not None:
                raise TypeError(f"{' and '.join(keys)} from the page must be an object "
                                "(a dict), got another value")
            if "values" in keys:
                self._values_from_page(page.values)
            if "points" in keys:
                self._points_from_page(page.points)
        except Exception as error:  # a handler never raises: the message line says it
            self._fail(error)
        finally:
            self._publish_controls()
            self._publish_points()

    def _values_from_page(self, values: Any) -> None:
        """A page-set ``values``: every entry checked first (a name that is no
        control, a value of the wrong type: nothing is taken); then the
        entries the page changed are taken as control changes, in one go,
        all or none.

        The page sends the whole dict it holds with the one entry it
        changed: every other entry is what the kernel published to it. What
        it changed is what differs from that publish, not from the state:
        the page may not have had the kernel's latest values yet (the
        ``point`` selector moved by its ``control`` messages: x and y then
        still show the point before, and are no moves of the new one). The
        publish taken is the newest of the last :attr:`VALUES_KEPT` from
        which the page's dict differs in one entry at most; failing that,
        the last one (every entry that differs from it is taken)."""
        if not isinstance(values, dict):
            raise TypeError("values must be an object {name: value}, "
                            f"got {type(values).__name__}")
        given = {}
        for name, value in values.items():
            control = self.controls.get(name) if isinstance(name, str) else None
            if control is None:
                if isinstance(name, str) and name in self._sync.readouts:
                    continue  # a readout's text: the kernel's, not the page's
                raise ValueError(f"no control {_short(name)} to change; controls: "
                                 f"{', '.join(self.controls)}")
            given[name] = (value, control.from_json(value))
        base = self._page_base({name: value for name, (value, _) in given.items()})
        changes = []
        for name, (value, new) in given.items():
            if name in base and _same_json(value, base[name]):
                continue  # as the kernel sent it: no move
            control = self.controls[name]
            if new != control.value:  # equal to the value shown: nothing
                if control.disabled:
                    raise ValueError(f"control {name!r} is disabled here")
                changes.append((name, value))
        with self._sync.held():  # the controls published once, after all of them
            self._all_or_none([lambda n=name, v=value: self._sync.from_page(n, v)
                               for name, value in changes])

    def _page_base(self, values: dict) -> dict:
        """The published ``values`` the page's dict was made from: the
        newest kept one that differs from it in one entry at most, else the
        last one."""
        def differing(published: dict) -> int:
            return sum(1 for name, value in values.items()
                       if name not in published or not _same_json(value, published[name]))

        for published in reversed(self._published):
            if differing(published) <= 1:
                return published
        return self._published[-1] if self._published else {}

    def _points_from_page(self, points: Any) -> None:
        """A page-set ``points``: the points that differ are let go where
        the page has them (each as a release); checked first, all of them,
        and taken all or none."""
        if not isinstance(points, dict):
            raise TypeError(f"points must be an object {{target: [[x, y], ...]}}, "
                            f"got {type(points).__name__}")
        current = {name: np.asarray(p, dtype=float) for name, _ax, p in self._targets()}
        moves = []
        for name, given in points.items():
            if name not in current:
                raise ValueError("target must be one of the draggable point sets, "
                                 f"got {_short(name)}")
            have = current[name]
            if not isinstance(given, list) or len(given) != len(have):
                raise ValueError(f"points[{name!r}] must be a list of {len(have)} points "
                                 f"[x, y], got {_count(given)}")
            for index, xy in enumerate(given):
                point = self._as_point(xy, "xy", name)
                if not np.array_equal(point, have[index]):
                    moves.append((name, index, point))
        self._all_or_none([lambda n=name, i=index, p=point: self.pointer.release(n, i, p)
                           for name, index, point in moves])

    def _all_or_none(self, steps: list) -> None:
        """Run the changes ``steps``; when one is refused (its message shows),
        go back to the state before the first."""
        if not steps:
            return
        last = self._state, self._computed
        self.last_error = None
        for step in steps:
            step()
            if self.last_error is not None:
                break
        if self.last_error is None or len(steps) == 1:
            return
        error = self.last_error
        self._state, self._computed = last
        self._fail(error)  # the last good state drawn again, the message kept

    # -- to the page ----------------------------------------------------------------------
    def _refresh(self, full: bool = False) -> None:
        """Show the current state in the page (if one is attached)."""
        if full or self._stale_background:
            self.painter.static_changed()
            self._stale_background = False
        self._render(full)

    def _render(self, full: bool) -> None:
        page = self._page
        if page is None:
            return
        scene, update, matrices = self.page_state()
        local = {t["name"] for t in scene["targets"] if t["local"]}
        # a drag the page draws itself, with nothing from the kernel moving:
        # no update for it until the release (each one costs the page time)
        quiet = self._page_dragging in local and scene["move_interval_ms"] != 0
        if not quiet:
            self._publish(page, scene, update, matrices)
        key = self.painter.key(page.scale)
        if self._picture_failed:
            return
        if key != self._offered_key:
            self._offered_key = key
            if page.attached:
                page.offer_picture(self._picture)
            else:  # no page has told its view yet: the model holds the picture at once
                page.put_picture(self._picture)

    def _publish(self, page: PageCanvas, scene: dict, update: dict, matrices: dict) -> None:
        """Scene, update and (when changed) ``W`` to the page, in one message."""
        weights_key = tuple((k, m.shape, m.tobytes()) for k, m in matrices.items())
        with page.hold_sync():
            page.scene = scene
            page.update = update
            page.points = update["points"]
            if weights_key != self._sent_weights:
                data, index = pack_weights(matrices)
                self._weights_version += 1
                page.weights = data
                page.weights_index = {"layers": index, "version": self._weights_version}
                self._sent_weights = weights_key
        self.slider_tables.touched()

    def _publish_points(self) -> None:
        """The draggable points to the page's ``points`` (the kernel's own set)."""
        if self._page is not None and self._computed is not None:
            self._page.points = {name: np.asarray(points, dtype=float).tolist()
                                 for name, _ax, points in self._targets()}

    def _picture(self, scale: float):
        try:
            picture = self.painter.render(scale)
        except Exception as error:  # a message, and no new try until the next update
            self._offered_key = None
            self._picture_failed = True
            try:
                self._fail(error)
            finally:
                self._picture_failed = False
            return None
        self._offered_key = picture.key
        return picture

    def page_state(self) -> tuple[dict, dict, dict[str, np.ndarray]]:
        """What the page gets for the current state: ``(scene, update, W)``.

        ``scene``: layers (id, axes, target, source, style), targets, drag
        pacing; ``update``: points, selection, visibility, kernel-computed
        vertices; ``W``: the matrix of every layer drawn as ``W @ P``.
        """
        axes = list(self.figure.axes)
        targets = {}
        for name, ax, points in self._targets():
            targets.setdefault(name, (ax, np.asarray(points, dtype=float)))
        local = {layer.target for layer in self._layers.values()}
        layers, visible, data, matrices = [], {}, {}, {}
        for layer in self._layers.values():
            source = layer.source
            shown = drawn(layer.artist)
            visible[layer.id] = shown
            if source == "weights":
                matrices[layer.id] = layer.weights
            elif source == "data" and shown:
                data[layer.id] = _plain(page_vertices(layer.artist))
            entry = {"id": layer.id, "axes": axes.index(layer.axes),
                     "target": layer.target, "source": source, "style": style_of(layer.artist)}
            if layer.follow is not None:
                entry["follow"] = layer.follow
            layers.append(entry)
        # the kernel must hear every move while it draws something that
        # moves: a visible layer of its data that depends on the points (and
        # follows them during a drag, not only on its release)
        kernel_moves = any(
            layer["source"] == "data" and visible[layer["id"]] and layer["target"] is not None
            and layer.get("follow") != "release"
            for layer in layers)
        width, height = (float(v) for v in self.figure.bbox.size)
        scene = {
            "width": width, "height": height, "pick_radius": PICK_RADIUS,
            "layers": layers,
            "targets": [{"name": name, "axes": axes.index(ax), "local": name in local,
                         "addable": hasattr(self, "_add_point")}
                        for name, ax, _ in self._targets()],
            "move_interval_ms": 0 if kernel_moves else self.DRAG_REPORT_MS,
            "key_step": [float(v) for v in self._key_step()],
            "forward_mouse": any(ax.name == "3d" for ax in axes),
        }
        selected = {name: self._selected(name) for name in targets}
        update = {
            "seq": self._page_seq,
            "points": {name: points.tolist() for name, (_, points) in targets.items()},
            "selected": {name: int(i) for name, i in selected.items() if i is not None},
            "visible": visible, "data": data,
        }
        return scene, update, matrices

    @_in_its_language
    def _page_message(self, content: dict) -> None:
        """A message of the page: input (see :mod:`.pointer`). What is wrong
        with it (a target, an index or a point the figure has not, a value
        of the wrong type) is the widget's message; a ``type`` it does not
        know is ignored (a newer page's message)."""
        seq = content.get("seq")
        if type(seq) is int and 0 <= seq:
            self._page_seq = seq
        try:
            self._page_input(content)
        except Exception as error:  # a handler never raises: the message line says it
            self._fail(error)
        finally:
            self.slider_tables.touched()  # the page is busy: the tables wait

    def _page_input(self, content: dict) -> None:
        kind = content.get("type")
        target, index = content.get("target"), content.get("index")
        pointer = self.pointer
        if kind == "press":
            pointer.press(target, index)
        elif kind == "move":
            self._page_dragging = target if isinstance(target, str) else None
            try:
                pointer.move(target, index, content.get("xy"))
            finally:
                self._page_dragging = None
        elif kind == "release":
            pointer.release(target, index, content.get("xy"))
        elif kind == "add":
            pointer.add(target, content.get("xy"), content.get("after"))
        elif kind == "remove":
            pointer.remove(target, index)
        elif kind == "mouse":
            pointer.forward(content.get("event"), content.get("x"), content.get("y"),
                            content.get("button"))
        elif kind == "control":
            try:
                self._sync.from_page(content.get("name"), content.get("value"))
            except (TypeError, ValueError, traitlets.TraitError) as error:
                self._fail(error)
        elif kind == "tables":
            self.slider_tables.want(content.get("names"))
        else:
            return
        if kind in ("press", "mouse"):
            self._refresh()  # a selection, a turned 3-D view: show it


def _same_json(a: Any, b: Any) -> bool:
    """Whether two values in the JSON form of ``values`` are the same (1 and
    1.0 are; True and 1 are not)."""
    if isinstance(a, bool) or isinstance(b, bool):
        return type(a) is type(b) and a == b
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same_json(x, y) for x, y in zip(a, b, strict=True))
    try:
        return bool(a == b)
    except Exception:  # noqa: BLE001 - values that do not compare are not the same
        return False


def _short(value: Any) -> str:
    """``repr(value)``, cut to a length a message line can take."""
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def _count(given: Any) -> str:
    return f"{len(given)} of them" if isinstance(given, list) else type(given).__name__


#: The lines page.js shows by itself (in div.splinekit-note), in English:
#: the page takes them from the ``words`` trait in the figure's language.
WAITING = ("Waiting for the kernel: the figure goes on drawing, and your last move goes to "
           "the kernel when it answers.")
GONE = "This figure's kernel is gone: run the cell again to make it live."
FOLLOWS = "This layer follows the points in Jupyter."


def page_words() -> dict[str, str]:
    """``{english: translation}`` of the lines the page writes itself, in the
    current language (English: none; a line without a translation shows in
    English)."""
    if get_language() == "en":
        return {}
    words = {WAITING: text(WAITING), GONE: text(GONE), FOLLOWS: text(FOLLOWS)}
    return {english: said for english, said in words.items() if said != english}
