"""What every live figure of the lessons shares.

- **Figure**: made under ``plt.ioff()`` and kept out of pyplot's list of
  figures, so it is shown exactly once (where the widget is displayed) and a
  later ``plt.show()`` or ``plt.close("all")`` leaves it alone. Under
  ``%matplotlib widget`` it gets an ipympl canvas; otherwise an Agg canvas
  whose picture is shown as an image widget.
- **Updates**: artists are created once; an update computes the new data
  first, then moves the artists with ``set_data`` and redraws only them on
  top of a saved background (blitting: restore the background, draw the
  animated artists, hand the frame to the canvas). A full draw (axis limits
  or static parts changed) saves a new background. On ipympl each frame
  goes to the page at once as a whole image, paced by the page's answers
  (at most two frames unanswered; changes meanwhile are sent as one frame
  when an answer comes), so the page shows frames as fast as it can take
  them and always ends on the last one.
- **Errors**: an event handler never raises. A failing update leaves the
  figure at its last good state and shows a short message in the widget.
- **Dragging**: a press within a few points of a draggable point picks the
  nearest one; motion moves it (a cheap preview; the controls follow at
  most ten times a second), release finishes it (full quality).
- **Controls**: a value the kernel puts into a slider is first made one
  the slider in the browser can show (ipywidgets 8 snaps it to the step
  grid, in percent of the range, and sends a snapped value back as if the
  student had moved it); so nothing comes back, and a value that does come
  back equal to the one just put in is not taken as a move.
- **Static image**: displaying ``.widget`` also puts an ``image/png`` of the
  current figure into the output, which is what a notebook shows where no
  widget frontend runs (nbconvert, nbval, GitHub).
"""

from __future__ import annotations

import base64
import html
import io
import itertools
import logging
import math
import time
from collections.abc import Callable, Iterable
from typing import Any

import matplotlib
import numpy as np
from matplotlib.figure import Figure

from .._validation import as_index, as_xy

try:
    import ipywidgets as widgets
except ImportError as error:  # pragma: no cover - the lessons extra installs it
    raise ImportError(
        "splinekit.widgets needs ipywidgets: pip install 'splinekit[lessons]'"
    ) from error

__all__ = ["LiveFigure", "new_figure"]

log = logging.getLogger("splinekit.widgets")

_IPYMPL_BACKENDS = {"widget", "ipympl", "module://ipympl.backend_nbagg"}
_figure_numbers = itertools.count(1)

#: Pick radius of a draggable point, in typographic points (1/72 inch).
PICK_RADIUS = 10.0

#: ipympl: the page sends a mouse move at most this often (milliseconds),
#: which caps a drag at 1000 / MOTION_INTERVAL_MS updates a second. Each move
#: also costs the page work (the message, and the kernel's busy and idle
#: replies); where the page is the slower side, 16 ms gave fewer frames a
#: second than ipympl's 33 (see tests/browser, the drag-rate tests).
MOTION_INTERVAL_MS = 33


def _js_round(x: float) -> float:
    """JavaScript's ``Math.round``: to the nearest integer, halves up."""
    low = math.floor(x)
    return low + 1.0 if x - low >= 0.5 else float(low)


def shown_value(control: widgets.Widget, value: Any) -> Any:
    """The value ``control`` keeps in the browser when the kernel gives it ``value``.

    A ``FloatSlider`` (ipywidgets 8, noUiSlider) maps the value to percent
    of its range, rounds that to the step (also in percent), maps it back
    and, when the result differs from what it was given, sends the result
    to the kernel as a new value. This repeats that arithmetic operation by
    operation (IEEE doubles on both sides), so the result is a value the
    slider keeps as it is. ``IntSlider``: rounded and held in its range.
    Other controls show what they are given.
    """
    if isinstance(control, widgets.FloatSlider):
        low, high, step = float(control.min), float(control.max), float(control.step or 0)
        value = float(value)
        span = high - low
        if value >= high:
            return high
        if not span > 0:
            return low
        percent = 100.0 * (value - low) / span
        if percent == 100.0:  # the end of the range is never rounded to the step
            return high
        if step > 0:
            step_percent = 100.0 * step / span
            percent = _js_round(percent / step_percent) * step_percent
        percent = max(min(percent, 100.0), 0.0)
        if percent >= 100.0:
            return high
        return percent * span / 100.0 + low
    if isinstance(control, widgets.IntSlider):
        return int(min(max(_js_round(float(value)), control.min), control.max))
    return value


def _same(control: widgets.Widget, a: Any, b: Any) -> bool:
    """``a`` and ``b`` are the same value of ``control`` (floats: up to rounding)."""
    if isinstance(control, widgets.FloatSlider):
        scale = max(1.0, abs(a), abs(b), abs(control.max - control.min))
        return abs(a - b) <= 1e-9 * scale
    try:
        return bool(a == b)
    except Exception:  # pragma: no cover - values that do not compare
        return False


def nice_step(size: float) -> float:
    """The largest 1, 2 or 5 times a power of ten that is at most ``size``
    (a slider step under which round values such as 30.0 lie on the grid)."""
    size = float(size)
    if not size > 0 or not math.isfinite(size):
        return 0.01
    power = 10.0 ** math.floor(math.log10(size))
    for factor in (5.0, 2.0, 1.0):
        if factor * power <= size * (1 + 1e-12):
            return factor * power
    return power  # pragma: no cover - factor 1 always fits


def _wants_ipympl(canvas: str | None) -> bool:
    if canvas is None:
        return str(matplotlib.get_backend()).lower() in _IPYMPL_BACKENDS
    if canvas not in ("agg", "ipympl"):
        raise ValueError(
            f"canvas must be None (follow the matplotlib backend), 'agg' or 'ipympl', got "
            f"{canvas!r}"
        )
    return canvas == "ipympl"


def _ipympl_classes():
    """ipympl's canvas and manager classes. Importing ipympl for the first
    time switches matplotlib's backend to it; an explicit ``canvas="ipympl"``
    must not change the backend of every later figure, so it is put back."""
    import sys

    first = "ipympl" not in sys.modules
    previous = matplotlib.get_backend() if first else None
    from ipympl.backend_nbagg import Canvas, FigureManager

    if first and str(previous).lower() not in _IPYMPL_BACKENDS:
        matplotlib.use(previous)
    return Canvas, FigureManager


def new_figure(figsize: tuple[float, float], canvas: str | None = None) -> Figure:
    """A figure for a widget, outside pyplot's figure list.

    Parameters
    ----------
    figsize : (width, height) in inches, at 100 dpi.
    canvas : None, "agg" or "ipympl"
        ``None`` follows the matplotlib backend: an ipympl canvas under
        ``%matplotlib widget``, an Agg canvas otherwise.
    """
    import matplotlib.pyplot as plt

    use_ipympl = _wants_ipympl(canvas)
    with plt.ioff():
        figure = Figure(figsize=figsize, dpi=100)
        if use_ipympl:
            Canvas, FigureManager = _ipympl_classes()

            drawing = Canvas(figure)
            FigureManager(drawing, next(_figure_numbers))
            drawing.header_visible = False
            drawing.footer_visible = False
            drawing.toolbar_visible = False  # pan/zoom would fight the fixed limits
            drawing.resizable = False
            drawing.pan_zoom_throttle = MOTION_INTERVAL_MS
        else:
            from matplotlib.backends.backend_agg import FigureCanvasAgg

            FigureCanvasAgg(figure)
    return figure


def short_message(error: BaseException) -> str:
    """One line a student can read: the message, with the kind of error only
    when it is not a plain ``ValueError``."""
    text = str(error).strip().splitlines()[0] if str(error).strip() else ""
    if not isinstance(error, ValueError) or not text:
        text = f"{type(error).__name__}: {text}" if text else type(error).__name__
    return text if len(text) <= 240 else text[:237] + "..."


class _Panel(widgets.VBox):
    """The displayed box: controls, message, canvas. Its display bundle also
    carries a PNG of the figure, the picture shown without a widget frontend."""

    def __init__(self, children: Iterable, owner: LiveFigure, **kwargs: Any):
        super().__init__(children=list(children), **kwargs)
        self._owner = owner

    def _repr_mimebundle_(self, **kwargs: Any) -> dict:
        data = super()._repr_mimebundle_(**kwargs)
        owner = self._owner
        owner._displayed = True
        png = owner.to_png()
        data["image/png"] = base64.b64encode(png).decode("ascii")
        if owner._image is not None:
            owner._image.value = png
        return data


class LiveFigure:
    """Base class of the widgets: one figure, its controls and its state.

    A subclass

    1. creates its axes and artists and registers the moving ones with
       :meth:`_animate`,
    2. builds its controls (ipywidgets) and binds them with :meth:`_bind`,
    3. implements ``_compute(state, preview) -> frame`` (pure: may raise) and
       ``_show(frame)`` (moves the artists), and calls :meth:`_start`.

    State is a dict; :meth:`_apply` turns a change of state into a redraw or
    into a message, never into an exception.
    """

    #: ipympl: frames sent to the page and not acknowledged yet, at most.
    FRAMES_IN_FLIGHT = 2
    #: ipympl: seconds without an acknowledgement after which frames in
    #: flight count as lost (no page, or a page that went away).
    FRAME_TIMEOUT = 2.0
    #: While dragging, the controls (sliders, readouts, tables) follow at
    #: most this often (seconds); the release shows the final values. Each
    #: control update is a message the page lays out, which a drag's frames
    #: need more.
    CONTROLS_INTERVAL = 0.1

    def __init__(self, figsize: tuple[float, float], canvas: str | None = None):
        self.figure = new_figure(figsize, canvas)
        self.controls: dict[str, widgets.Widget] = {}
        self.last_error: BaseException | None = None
        self._state: dict[str, Any] = {}
        self._frame: Any = None
        self._animated: list = []
        self._background = None
        self._bindings: list[tuple[widgets.Widget, str, Callable[[Any], Any]]] = []
        self._syncing = False
        self._sent: dict[int, tuple[Any, Any]] = {}
        self._synced_at = -math.inf
        self._drag: tuple[str, int, Any] | None = None
        self._displayed = False
        self._stale_background = False
        self._background_key: tuple | None = None
        self._full_next = True
        self._dirty = False
        self._in_flight = 0
        self._sent_at = 0.0
        self._pushing = False
        self._image: widgets.Image | None = None
        self._message = widgets.HTML(value="", layout=widgets.Layout(min_height="22px"))
        self._message_text = ""
        self._panel: _Panel | None = None
        canvas_ = self.figure.canvas
        self._connections = [
            canvas_.mpl_connect("draw_event", self._on_draw),
            canvas_.mpl_connect("button_press_event", self.on_press),
            canvas_.mpl_connect("motion_notify_event", self.on_motion),
            canvas_.mpl_connect("button_release_event", self.on_release),
            canvas_.mpl_connect("resize_event", self._invalidate),
        ]
        # ipympl: frames go out as the state changes, paced by the frontend's
        # acknowledgements (see _refresh)
        self._webagg = hasattr(canvas_, "handle_draw") and hasattr(canvas_, "get_diff_image")
        if self._webagg:
            self._ask_ack = canvas_.draw_idle  # ipympl's: sends the frontend a "draw" event
            canvas_.draw_idle = self._frame_wanted
            canvas_.handle_draw = self.handle_draw
            self._frontend_refresh = canvas_.handle_refresh
            canvas_.handle_refresh = self._handle_refresh

    # -- what a notebook uses --------------------------------------------
    @property
    def widget(self) -> widgets.VBox:
        """The box to display: controls, message line, live figure."""
        if self._panel is None:
            canvas = self.figure.canvas
            if isinstance(canvas, widgets.DOMWidget):
                view = canvas
            else:  # no ipympl: the figure as an image, refreshed on every update
                self._image = widgets.Image(format="png")
                view = self._image
            self._panel = _Panel([self._controls_box(), self._message, view], owner=self)
        return self._panel

    def _repr_mimebundle_(self, **kwargs: Any) -> dict:
        return self.widget._repr_mimebundle_(**kwargs)

    @property
    def message(self) -> str:
        """The text of the message line (empty when the last update worked)."""
        return self._message_text

    @property
    def state(self) -> dict[str, Any]:
        """A copy of the current inputs of the figure."""
        return {k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in self._state.items()}

    def to_png(self) -> bytes:
        """The current figure as PNG bytes (everything drawn, full quality)."""
        buffer = io.BytesIO()
        self.figure.savefig(buffer, format="png", dpi=self.figure.dpi, metadata={"Software": None})
        return buffer.getvalue()

    def close(self) -> None:
        """Close the controls and the canvas widget (frees their comms)."""
        for control in self.controls.values():
            control.close()
        self._message.close()
        if self._panel is not None:
            self._panel.close()
        if self._image is not None:
            self._image.close()
        canvas = self.figure.canvas
        for cid in self._connections:
            canvas.mpl_disconnect(cid)
        if isinstance(canvas, widgets.DOMWidget):
            canvas.close()

    # -- subclass hooks -------------------------------------------------------
    def _compute(self, state: dict[str, Any], preview: bool) -> Any:  # pragma: no cover
        raise NotImplementedError

    def _show(self, frame: Any) -> None:  # pragma: no cover
        raise NotImplementedError

    def _controls_box(self) -> widgets.Widget:
        return widgets.HBox(
            list(self.controls.values()), layout=widgets.Layout(flex_flow="row wrap")
        )

    def _after(self, state: dict[str, Any], frame: Any) -> None:
        """Called after a successful update, e.g. to adjust control ranges."""

    def _targets(self) -> list[tuple[str, Any, np.ndarray]]:
        """Draggable point sets: ``(name, axes, points (n, 2))``."""
        return []

    def _drag_to(self, name: str, index: int, xy: np.ndarray, preview: bool) -> bool:
        """Move point ``index`` of the set ``name`` to ``xy``."""
        return False

    def _picked(self, name: str, index: int) -> None:
        """A press picked point ``index`` of the set ``name``."""

    # -- state and updates ----------------------------------------------------
    def _animate(self, *artists: Any) -> None:
        """Register artists that move: drawn on top of the saved background."""
        for artist in artists:
            for one in getattr(artist, "artists", (artist,)):
                one.set_animated(True)
                self._animated.append(one)

    def _start(self, state: dict[str, Any]) -> None:
        """First frame: must succeed (bad constructor arguments raise here)."""
        frame = self._compute(state, False)
        self._show(frame)
        self._state, self._frame = dict(state), frame
        self._after(self._state, frame)
        self._sync_controls()
        self._refresh(full=True)

    def _apply(self, preview: bool = False, full: bool = False, **changes: Any) -> bool:
        """Change the state; redraw, or show why not and keep the last good state.

        Returns True when the change was made.
        """
        state = {**self._state, **changes}
        try:
            frame = self._compute(state, preview)
            self._show(frame)
            self._after(state, frame)
        except Exception as error:  # a callback must never throw into the void
            self._fail(error)
            return False
        self._state, self._frame = state, frame
        self.last_error = None
        self._set_message("")
        try:
            if not preview or time.monotonic() - self._synced_at >= self.CONTROLS_INTERVAL:
                self._sync_controls()
            self._refresh(full=full or self._stale_background)
        except Exception as error:  # drawing failed: say so, keep the (valid) state
            self._fail(error)
            return False
        return True

    def _move_state_point(
        self, index: Any, xy: Any, preview: bool = False, count: int | None = None
    ) -> bool:
        """Replace ``points[index]`` of the state by ``xy``, like a drag.

        Bad arguments (an index outside ``0..count-1``, where ``count``
        defaults to the number of points, or ``xy`` not two finite numbers)
        are shown as the widget's message; the figure keeps its last good state.
        """
        points = self._state["points"]
        try:
            index = as_index(index, "index", len(points) if count is None else count)
            xy = as_xy(xy)
        except (TypeError, ValueError) as error:
            self._fail(error)
            return False
        moved = points.copy()
        moved[index] = xy
        return self._apply(preview=preview, points=moved)

    def _fail(self, error: BaseException) -> None:
        log.debug("update refused", exc_info=error)
        self.last_error = error
        self._set_message(short_message(error), error=True)
        if self._frame is not None:
            try:  # put back the artists of the last good state
                self._show(self._frame)
                self._after(self._state, self._frame)
            except Exception as again:  # pragma: no cover - the last frame was drawn before
                log.debug("could not restore the last frame", exc_info=again)
        self._sync_controls()
        try:
            self._refresh()
        except Exception as again:  # pragma: no cover
            log.debug("could not redraw", exc_info=again)

    def _set_static(self, artist: Any, text: str | None = None, visible: bool | None = None):
        """Change an artist of the background (a readout that rarely changes:
        drawing text costs more than all lines); the next refresh is full."""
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
        color = "#b00020" if error else "#555"
        self._message.value = (
            f"<span style='color:{color}'>{html.escape(text)}</span>" if text else ""
        )

    # -- controls ---------------------------------------------------------------
    def _bind(
        self,
        name: str,
        control: widgets.Widget,
        key: str | None = None,
        full: bool = False,
        to_state: Callable[[Any], Any] = lambda v: v,
        from_state: Callable[[Any], Any] = lambda v: v,
    ) -> widgets.Widget:
        """Register ``control`` under ``name``; its value drives ``state[key]``."""
        key = key or name
        self.controls[name] = control

        def changed(new: Any) -> None:
            try:
                value = to_state(new)
            except Exception as error:
                self._fail(error)
                return
            self._apply(full=full, **{key: value})

        self._listen(control, changed)
        self._bindings.append((control, key, from_state))
        return control

    def _listen(self, control: widgets.Widget, handler: Callable[[Any], Any]) -> None:
        """Call ``handler(value)`` when the student changes ``control``: not
        for values the widget puts into it, nor for such a value coming back."""

        def changed(change: dict) -> None:
            if self._syncing or self._echo(control, change["new"]):
                return
            handler(change["new"])

        control.observe(changed, names="value")

    def _put(self, control: widgets.Widget, value: Any, **options: Any) -> None:
        """Make ``control`` show ``value`` (of the state), with new ``min``,
        ``max`` or ``step`` if given, in one message to the browser.

        The value sent is :func:`shown_value`, one the slider keeps: it
        sends nothing back. The state keeps ``value`` itself.
        """
        syncing, self._syncing = self._syncing, True
        try:
            with control.hold_sync():
                if "step" in options:
                    control.step = options.pop("step")
                low, high = options.pop("min", None), options.pop("max", None)
                if low is not None and high is not None and low > control.max:
                    control.max, control.min = high, low  # the new range lies above
                else:
                    if low is not None:
                        control.min = low
                    if high is not None:
                        control.max = high
                for trait, setting in options.items():
                    setattr(control, trait, setting)
                shown = shown_value(control, value)
                self._sent[id(control)] = (value, shown)
                if control.value != shown:
                    control.value = shown
        finally:
            self._syncing = syncing

    def _echo(self, control: widgets.Widget, value: Any) -> bool:
        """``value`` arrived as a change of ``control``: is it only the last
        value the widget put in, or that value as the slider rounds it?

        Such a value is no move of the student's: the control showed it
        already. Any other value is one, and ends the remembered value.
        """
        sent = self._sent.get(id(control))
        if sent is not None and any(_same(control, value, v) for v in sent):
            return True
        self._sent.pop(id(control), None)
        return False

    def _sync_controls(self) -> None:
        """Make the controls show the state (after a drag or a refused change)."""
        self._synced_at = time.monotonic()
        self._syncing = True
        try:
            for control, key, from_state in self._bindings:
                if key in self._state:
                    self._put(control, from_state(self._state[key]))
            self._sync_extra()
        finally:
            self._syncing = False

    def _sync_extra(self) -> None:
        """Controls that are not a plain copy of one state entry."""

    # -- drawing ----------------------------------------------------------------
    def _on_draw(self, event: Any) -> None:
        canvas = self.figure.canvas
        if canvas.is_saving():  # savefig draws everything, animated artists included
            return
        self._background = canvas.copy_from_bbox(self.figure.bbox)
        self._background_key = self._canvas_key()
        self._stale_background = False
        self._draw_animated()

    def _canvas_key(self) -> tuple:
        """What the saved background depends on: size, resolution and every
        axes' view (limits; for 3-D also the viewing angles, which the mouse
        changes by rotating)."""
        views = []
        for ax in self.figure.axes:
            views.append(tuple(ax.viewLim.bounds))
            if ax.name == "3d":
                views.append((ax.elev, ax.azim, ax.roll, *ax.get_w_lims()))
        return (self.figure.dpi, tuple(self.figure.bbox.size), tuple(views))

    def _background_valid(self) -> bool:
        return self._background is not None and self._background_key == self._canvas_key()

    def _invalidate(self, event: Any = None) -> None:
        """The canvas changed size or resolution: the saved background is stale."""
        self._background = None

    def _draw_animated(self) -> None:
        renderer = self.figure.canvas.get_renderer()
        for artist in sorted(self._animated, key=lambda a: a.get_zorder()):
            if artist.get_visible() and artist.axes is not None and artist.axes.get_visible():
                artist.draw(renderer)

    def _render(self, full: bool) -> None:
        """Put the current artists into the canvas: blit them on the saved
        background, or draw the whole figure when static parts changed."""
        canvas = self.figure.canvas
        if full or not self._background_valid():
            self._background = None
            canvas.draw()  # the draw_event saves the background, then draws the artists
        else:
            canvas.restore_region(self._background)
            self._draw_animated()
            canvas.blit(self.figure.bbox)  # ipympl: diff against the last frame, send it

    def _refresh(self, full: bool = False) -> None:
        """Show the current state.

        Agg: render now. ipympl: see :meth:`_push_frames`.
        """
        if self._webagg:
            self._full_next = self._full_next or full
            self._dirty = True
            self._push_frames()
            return
        self._render(full)
        if self._image is not None and self._displayed:
            self._image.value = self._buffer_png()

    def _push_frames(self) -> None:
        """ipympl: send the current state as a frame if the frontend can take one.

        Each frame is a full image (never a difference to the last one: the
        frontend drops an image that a newer one replaces before it has
        loaded, and a lost difference would leave a ghost) and is followed
        by a "draw" event, which the frontend answers with a "draw" request
        once it has taken the frame: its acknowledgement
        (:meth:`handle_draw`). At most :attr:`FRAMES_IN_FLIGHT` frames are
        unacknowledged; changes meanwhile only mark the state as not shown
        yet, and the next acknowledgement sends the newest state. So the
        frame rate follows what the page can take, frames never pile up, and
        the last state is always sent. Nothing is sent before a page has
        set the figure up (its "initialized" message, after which ipympl
        stops putting each frame into ``_data_url`` as well; a frame in
        between breaks the page's image and leaves its canvas without a
        size); the page's "refresh" that follows asks for the first frame.
        """
        if not self._dirty or self._pushing or getattr(self.figure.canvas, "syncing_data_url",
                                                                   False):
            return
        if self._in_flight >= self.FRAMES_IN_FLIGHT:
            if time.monotonic() - self._sent_at < self.FRAME_TIMEOUT:
                return
            self._in_flight = 0  # no answer for long: no page takes frames; start again
        full = self._full_next
        self._full_next = self._dirty = False
        self._pushing = True
        try:
            self._push(full)
        finally:
            self._pushing = False

    def _push(self, full: bool) -> None:
        canvas = self.figure.canvas
        try:
            canvas._force_full = True
            self._render(full)
        except Exception as error:  # never into the void; a full draw is the safe way
            self._background = None
            self._fail(error)
            self._dirty = False  # the full draw below shows what _fail put back
            try:
                canvas._force_full = True
                canvas.draw()
            except Exception as again:  # pragma: no cover - nothing left to try
                log.debug("full draw failed too", exc_info=again)
        self._in_flight += 1
        self._sent_at = time.monotonic()
        self._ask_ack()

    def handle_draw(self, event: Any = None) -> None:
        """The ipympl frontend's "draw" request: it has taken a frame."""
        self._in_flight = max(0, self._in_flight - 1)
        self._push_frames()

    def _frame_wanted(self) -> None:
        """``canvas.draw_idle`` (ipympl after a resize or a new page, a 3-D
        rotation): a full frame of the current state."""
        self._refresh(full=True)

    def _handle_refresh(self, event: Any) -> None:
        """A page (new or reloaded) asks for the figure: frames in flight to
        an earlier one are not coming back."""
        self._in_flight = 0
        self._frontend_refresh(event)

    def _buffer_png(self) -> bytes:
        from PIL import Image

        buffer = io.BytesIO()
        pixels = np.asarray(self.figure.canvas.buffer_rgba())
        Image.fromarray(pixels).save(buffer, format="png")
        return buffer.getvalue()

    # -- dragging ---------------------------------------------------------------
    def _nearest(self, event: Any) -> tuple[str, int, Any] | None:
        radius = PICK_RADIUS * self.figure.dpi / 72.0
        best = None
        for name, ax, points in self._targets():
            if ax is not event.inaxes or not ax.get_visible() or len(points) == 0:
                continue
            pixels = ax.transData.transform(np.asarray(points, dtype=float))
            distance = np.hypot(pixels[:, 0] - event.x, pixels[:, 1] - event.y)
            index = int(np.argmin(distance))
            if distance[index] <= radius and (best is None or distance[index] < best[0]):
                best = (float(distance[index]), name, index, ax)
        return None if best is None else best[1:]

    @staticmethod
    def _event_xy(ax: Any, event: Any) -> np.ndarray:
        """Data coordinates of the pointer in ``ax``, held inside the axis
        limits (the pointer may leave the axes while dragging)."""
        x, y = ax.transData.inverted().transform((event.x, event.y))
        x0, x1 = sorted(ax.get_xlim())
        y0, y1 = sorted(ax.get_ylim())
        return np.array([min(max(x, x0), x1), min(max(y, y0), y1)])

    def _navigating(self) -> bool:
        toolbar = getattr(self.figure.canvas, "toolbar", None)
        return bool(getattr(toolbar, "mode", ""))

    def on_press(self, event: Any) -> None:
        """``button_press_event``: pick the nearest draggable point."""
        try:
            if event.button != 1 or event.inaxes is None or self._navigating():
                return
            found = self._nearest(event)
            if found is None:
                return
            self._drag = found
            name, index, _ = found
            self._picked(name, index)
        except Exception as error:
            self._drag = None
            self._fail(error)

    def on_motion(self, event: Any) -> None:
        """``motion_notify_event``: move the picked point (cheap preview)."""
        if self._drag is None:
            return
        try:
            name, index, ax = self._drag
            self._drag_to(name, index, self._event_xy(ax, event), True)
        except Exception as error:
            self._fail(error)

    def on_release(self, event: Any) -> None:
        """``button_release_event``: finish the drag at full quality."""
        if self._drag is None:
            return
        name, index, ax = self._drag
        self._drag = None
        try:
            self._drag_to(name, index, self._event_xy(ax, event), False)
        except Exception as error:
            self._fail(error)


def fixed_limits(ax: Any, points: np.ndarray, margin: float = 0.15, equal: bool = True) -> None:
    """Set limits around ``points`` with a relative ``margin`` once, and keep
    them (no autoscaling on later updates). With ``equal`` the limits have
    the proportions of the axes box, so an equal aspect fills the box."""
    points = np.asarray(points, dtype=float)
    low, high = points.min(axis=0), points.max(axis=0)
    span = np.maximum(high - low, 1e-9) * (1.0 + 2.0 * margin)
    if equal:
        figure = ax.get_figure()
        box = ax.get_position(original=True)
        ratio = (box.width * figure.get_figwidth()) / (box.height * figure.get_figheight())
        if span[0] / span[1] < ratio:
            span[0] = span[1] * ratio
        else:
            span[1] = span[0] / ratio
        ax.set_aspect("equal", adjustable="box")
    center = (low + high) / 2
    ax.set_xlim(center[0] - span[0] / 2, center[0] + span[0] / 2)
    ax.set_ylim(center[1] - span[1] / 2, center[1] + span[1] / 2)
    ax.set_autoscale_on(False)


class Slider(widgets.FloatSlider):
    """A ``FloatSlider`` that sends a new range or step *before* the value
    when both change in one message.

    The browser handles the changed keys of a message in their order: a
    value handled before its new range is rounded to the old grid and sent
    back as a change; the range handled first takes the new value with it.
    """

    def send_state(self, key: Any = None) -> None:
        if key is not None and not isinstance(key, str):
            first = ("min", "max", "step")
            key = sorted(key, key=lambda k: (k == "value", first.index(k) if k in first else 3))
        super().send_state(key)


def dropdown(
    description: str, options: Any, value: Any, width: str = "290px", **kwargs: Any
) -> widgets.Dropdown:
    """A dropdown with the house defaults: the label as wide as its text
    (never cut off) and the rest of ``width`` for the choice."""
    return widgets.Dropdown(
        options=options, value=value, description=description,
        style={"description_width": "initial"}, layout=widgets.Layout(width=width), **kwargs,
    )


def slider(
    description: str, value: float, low: float, high: float, step: float = 0.01, **kwargs: Any
) -> Slider:
    """A float slider with the house defaults (live updates, compact)."""
    kwargs.setdefault("continuous_update", True)
    kwargs.setdefault("readout_format", ".2f")
    return Slider(
        value=value, min=low, max=high, step=step, description=description,
        style={"description_width": "initial"}, layout=widgets.Layout(width="260px"), **kwargs,
    )
