"""The page's end of a live figure: one anywidget, and the pacing of what it sends.

:class:`PageCanvas` is the one widget a live figure is: its controls, its
message line and the figure. Its front end is one ES module shipped beside
this file (``page.js``, no build step, no dependencies), loaded by
anywidget: small parts (what the page shows, the controls, the outbox and
its pacing, the painter, pointer and keyboard input), exported by name for
their tests (``tests/js``, Node's test runner). Its display bundle carries
a PNG of the figure beside the widget view (what a notebook shows where no
widget frontend runs). What goes across:

kernel -> page (synced traits, so a page opened later gets the current state)
    ``image`` + ``image_meta``: the background PNG matplotlib rendered and
    how to draw over it (see :mod:`.background`);
    ``scene``: the layers the page draws, their styles, the draggable point
    sets (targets), how often the kernel wants to hear about a drag;
    ``weights`` + ``weights_index``: the matrices ``W`` of the linear layers,
    float64, one buffer; ``update``: the points, selection, visibility and
    the kernel-computed vertices of the current state, and the number of the
    last page message it answers; ``controls``: the specs of the controls,
    in display order (:meth:`.controls.Control.spec`, with ``name`` and
    ``group``); ``values``: ``{name: value}`` in JSON (a menu's option as
    its index); ``message``: ``{"text", "error"}``, the message line;
    ``points``: ``{target: [[x, y], ...]}``; ``words``: the page's own lines
    in the figure's language; ``notice``: a line of HTML for the page's
    note; ``pacing``: how many messages the page may have unanswered, and
    after how long one counts as lost (the constants below, sent so that
    they exist once).

page -> kernel (synced traits)
    ``values`` (a control let go) and ``points`` (a drag's release): taken
    as the ``control`` and ``release`` messages are; equal to the state,
    nothing (the owner's handler, :meth:`PageCanvas.on_page_state`).

page -> kernel (custom messages, each answered by ``{"type": "ack", "seq": seq}``)
    ``view`` (device pixel ratio and fit, once and on change),
    ``image-ack``; ``press`` / ``move`` / ``release`` of a point,
    ``add`` / ``remove``, ``mouse`` (a press away from the points, passed to
    matplotlib, e.g. to turn a 3-D view); ``control``: a control of the
    widget changed to ``value`` (the JSON form of ``values``), paced as the
    moves are.

    Bad input from the page never raises in the kernel: a message that is
    not an object is ignored (it has no ``seq`` to answer); one of a
    ``type`` the kernel does not know is answered and otherwise ignored (a
    newer page's message); a ``seq`` that is not a whole number in
    ``0 .. 2**53 - 1`` gets no answer. In a ``view``, a ``dpr`` or ``fit``
    that is no positive number counts as 1 (a ``dpr`` above
    :data:`MAX_DPR` as that). Everything else wrong in a message (a target,
    an index, a point or a control the figure has not, a value of the
    wrong type, NaN, infinity, a point beyond the figure's reach) is
    refused: one line in the figure's message, and the figure keeps its
    last good state (:mod:`.live`).

Every message from the page costs the page about 14 ms (the kernel answers
each with busy and idle), so the page sends at most two unanswered and
merges consecutive moves (the newest wins). Pictures go the other way paced
the same way by :class:`FramePacer`: at most two not yet shown, the newest
state rendered when the page takes the next.
"""

from __future__ import annotations

import base64
import logging
import math
import pathlib
import time
from collections.abc import Callable
from typing import Any

import numpy as np

try:
    import anywidget
    import traitlets
except ImportError as error:  # pragma: no cover - a dependency of splinekit
    raise ImportError("splinekit.widgets needs anywidget: pip install anywidget") from error

from .background import Picture

__all__ = ["FramePacer", "PageCanvas", "pack_weights"]

log = logging.getLogger("splinekit.widgets")

_HERE = pathlib.Path(__file__).resolve().parent

_CSS = """
.splinekit-live { position: relative; display: block; line-height: 0; user-select: none; }
.splinekit-live canvas { display: block; }
.splinekit-live-overlay { position: absolute; left: 0; top: 0; touch-action: none;
                          outline: none; cursor: default; }
.splinekit-live-overlay:focus-visible { outline: 2px solid #1a73e8; outline-offset: 1px; }
"""


class FramePacer:
    """Pictures to the page, at most :attr:`IN_FLIGHT` not yet acknowledged.

    :meth:`offer` marks the picture stale; it is rendered (by the callable
    given, at send time, so the newest state goes) as soon as fewer than
    ``IN_FLIGHT`` pictures are on their way. Each acknowledgement of the page
    lets the next one go. Unanswered for :attr:`TIMEOUT` seconds (no page, a
    page that went away), the pictures in flight count as lost.
    """

    IN_FLIGHT = 2
    TIMEOUT = 2.0

    def __init__(self, send: Callable[[], bool]):
        self._send = send
        self.in_flight = 0
        self.stale = False
        self.sent_at = -math.inf
        self._sending = False

    def offer(self) -> None:
        self.stale = True
        self.pump()

    def acknowledged(self) -> None:
        self.in_flight = max(0, self.in_flight - 1)
        self.pump()

    def reset(self) -> None:
        """A (new) page: nothing is on its way to it; a stale picture goes now."""
        self.in_flight = 0
        self.pump()

    def pump(self) -> None:
        if not self.stale or self._sending:
            return
        if self.in_flight >= self.IN_FLIGHT:
            if time.monotonic() - self.sent_at < self.TIMEOUT:
                return
            self.in_flight = 0
        self.stale = False
        self._sending = True
        try:
            if self._send():
                self.in_flight += 1
                self.sent_at = time.monotonic()
        finally:
            self._sending = False


def pack_weights(matrices: dict[str, np.ndarray]) -> tuple[bytes, dict]:
    """Matrices as one little-endian float64 buffer and an index
    ``{id: [offset, rows, cols]}`` (offsets in numbers, not bytes)."""
    index, parts, offset = {}, [], 0
    for key, matrix in matrices.items():
        matrix = np.ascontiguousarray(matrix, dtype="<f8")
        rows, cols = matrix.shape
        index[key] = [offset, rows, cols]
        parts.append(matrix.reshape(-1))
        offset += rows * cols
    data = np.concatenate(parts).tobytes() if parts else b""
    return data, index


class PageCanvas(anywidget.AnyWidget):
    """The live figure in the page: background picture and moving layers.

    Parameters
    ----------
    handler : callable
        Called with each message of the page (a dict) that is not about
        pictures; the answer (``ack``) follows when it returns.
    on_view : callable
        Called when a page tells its device pixel ratio (and on change).
    owner : object, optional
        The live figure (its ``to_png()`` is the PNG of the display bundle).
    """

    #: The page module as a file: anywidget reads it, and with ``ANYWIDGET_HMR=1``
    #: watches it and reloads it in open pages while it is being edited.
    _esm = _HERE / "page.js"
    _css = _CSS

    image = traitlets.Bytes(b"").tag(sync=True)
    image_meta = traitlets.Dict().tag(sync=True)
    scene = traitlets.Dict().tag(sync=True)
    update = traitlets.Dict().tag(sync=True)
    weights = traitlets.Bytes(b"").tag(sync=True)
    weights_index = traitlets.Dict().tag(sync=True)
    #: The controls as the page draws them: specs in display order.
    controls = traitlets.List().tag(sync=True)
    #: ``{name: value}`` of every control, in JSON (both ways).
    values = traitlets.Dict().tag(sync=True)
    #: The message line: ``{"text": str, "error": bool}`` ("" hides it).
    message = traitlets.Dict({"text": "", "error": False}).tag(sync=True)
    #: ``{target: [[x, y], ...]}``: the draggable points (both ways).
    points = traitlets.Dict().tag(sync=True)
    #: ``{english: translation}`` of the lines the page writes itself.
    words = traitlets.Dict().tag(sync=True)
    #: A line of HTML (links, bold, italics) for the page's note.
    notice = traitlets.Unicode("").tag(sync=True)
    #: How the page paces its messages: at most ``in_flight`` unanswered, one
    #: unanswered for ``lost_after_ms`` counts as lost (as the pictures the
    #: other way, :class:`FramePacer`).
    pacing = traitlets.Dict({"in_flight": FramePacer.IN_FLIGHT,
                             "lost_after_ms": 1000 * FramePacer.TIMEOUT}).tag(sync=True)

    def __init__(self, handler: Callable[[dict], Any], on_view: Callable[[], Any],
                 owner: Any = None, **kwargs: Any):
        super().__init__(**kwargs)
        self._handler = handler
        self._on_view = on_view
        self._owner = owner
        self._on_state: Callable[[list[str]], Any] | None = None
        self.attached = False
        self.dpr = 1.0
        self.fit = 1.0
        self.image_version = 0
        self.pacer = FramePacer(self._send_picture)
        self._render: Callable[[float], Picture | None] | None = None
        self.on_msg(self._receive)

    @property
    def scale(self) -> float:
        """Device pixels per CSS pixel of the figure at its natural size,
        in steps of 1/8 (a resize by a few pixels renders nothing new)."""
        return max(0.25, round(8 * self.dpr * self.fit) / 8)

    def _repr_mimebundle_(self, **kwargs: Any) -> dict:
        """The widget view, and a PNG of the figure for where no widget
        frontend runs (GitHub, nbviewer, nbval): one picture per figure."""
        data = super()._repr_mimebundle_(**kwargs)
        if isinstance(data, tuple):  # (data, metadata)
            data = data[0]
        if data is None:  # pragma: no cover - no widget frontend
            data = {}
        if self._owner is not None:
            data["image/png"] = base64.b64encode(self._owner.to_png()).decode("ascii")
        return data

    # -- traits the page sets ----------------------------------------------------------
    def on_page_state(self, handler: Callable[[list[str], Exception | None], Any]) -> None:
        """Call ``handler(keys, error)`` after the page set ``values`` or
        ``points`` (never for the kernel's own settings of them); ``error``:
        why the page's value was not taken (not the trait's type), else None."""
        self._on_state = handler

    def set_state(self, sync_data: dict) -> None:
        keys = [key for key in ("values", "points") if key in sync_data]
        error = None
        try:
            super().set_state(sync_data)
        except Exception as refused:  # a value of the wrong type: the page gets ours back
            if not keys:
                raise
            error = refused
        if keys and self._on_state is not None:
            try:
                self._on_state(keys, error)
            except Exception:  # the page's update must never take the comm down
                log.exception("page state %r failed", keys)
        if error is not None:
            self.send_state(keys)

    # -- pictures ----------------------------------------------------------------
    def offer_picture(self, render: Callable[[float], Picture | None]) -> None:
        """A new picture is due; ``render(scale)`` makes it when it can go."""
        self._render = render
        self.pacer.offer()

    def put_picture(self, render: Callable[[float], Picture | None]) -> None:
        """Render the picture now and hold it, unpaced (no page has told its
        view yet: nothing waits for it, and a page opened later finds it)."""
        self._render = render
        self.pacer.stale = False
        self._send_picture()

    def _send_picture(self) -> bool:
        if self._render is None:
            return False
        picture = self._render(self.scale)
        if picture is None:
            return False
        self.image_version += 1
        meta = picture.meta(self.image_version)
        meta["fit"] = self.fit
        with self.hold_sync():
            self.image = picture.png
            self.image_meta = meta
        return True

    # -- messages from the page -------------------------------------------------------
    def _receive(self, _widget: Any, content: Any, buffers: Any = None) -> None:
        if not isinstance(content, dict):
            return  # no message of the page: ignored (nothing to answer)
        kind = content.get("type")
        try:
            if kind == "image-ack":
                self.pacer.acknowledged()
            elif kind == "view":
                self._view(content)
            else:
                self._handler(content)
        except Exception:  # a message must never take the comm down
            log.exception("page message %r failed", kind)
        finally:
            seq = content.get("seq")
            if type(seq) is int and 0 <= seq < 2**53:  # a number the page can read back
                self.send({"type": "ack", "seq": seq})

    def _view(self, content: dict) -> None:
        self.attached = True
        self.dpr = _number_in(content.get("dpr"), 0.0, MAX_DPR, 1.0)
        self.fit = _number_in(content.get("fit"), 0.0, 1.0, 1.0)
        self.pacer.reset()  # a new or reloaded view: nothing on its way to it
        self._on_view()


#: The finest picture sent: device pixels per CSS pixel (a page zoomed in
#: further gets this one, scaled up).
MAX_DPR = 4.0


def _number_in(value: Any, low: float, high: float, default: float) -> float:
    """``value`` if it is a number in ``(low, high]``, else ``default``
    (above ``high``: ``high``)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return default
    try:
        value = float(value)
    except OverflowError:
        return high
    if not value > low:  # NaN too
        return default
    return min(value, high)
