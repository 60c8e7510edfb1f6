"""What each slider of a live figure shows at every stop, made while the kernel
is idle, so that a page in Jupyter answers the slider itself.

A slider whose result only the kernel computes (the time of a motion curve,
a sample count, a distance looked up in an arc-length table) costs a round
trip to the kernel for each move: about 25 updates a second. The page can do
better when it knows beforehand what the kernel would send at every stop of
the slider. :class:`SliderTables` finds that out the way
:func:`.saved.saved_state` does for a page without a kernel (the figure moved
through the page's own path, one stop after another, and put back exactly),
for the sliders the page asked for (``{"type": "tables", "names": [...]}``,
sent when the pointer or the keyboard comes to a slider), and sends the
result as one message: ``{"type": "tables", "state": <a saved state, packed
by pack_tables>, "stops": {name: [...]}, "module": <static_model.js>}``.

The page then answers a move of that slider from the tables, at the screen's
rate, and tells the kernel where the slider was let go (``values``, as
always); the kernel's state after that is the one the tables hold for that
stop. The figure's observers hear the slider when it is let go, not on every
move.

The work is done in pieces of :attr:`SliderTables.CHUNK` seconds, only after
:attr:`SliderTables.IDLE` seconds without a message from the page and with no
picture on its way to it, so a drag or a click is answered at once; the
figure is back in its state after each piece. After every change of the
figure the tables start again (the page keeps using the old ones only while
they still match what the kernel shows). A slider with more stops than
:data:`MAX_STOPS` at its own step, or whose table would be larger than
:data:`BUDGET` bytes, keeps the kernel's answers.
"""

from __future__ import annotations

import asyncio
import base64
import contextlib
import logging
import math
import pathlib
import time
from collections.abc import Iterator
from typing import Any

from . import saved

__all__ = ["BUDGET", "MAX_STOPS", "SliderTables"]

log = logging.getLogger("splinekit.widgets")

#: A slider with more stops than this at its own step keeps the kernel's answers.
MAX_STOPS = 1501
#: A slider whose table is larger than this (compressed, as sent) keeps them too.
BUDGET = 2_000_000
#: The page's model of a saved figure (the page imports it once).
_MODULE = pathlib.Path(__file__).resolve().parent / "static_model.js"


class SliderTables:
    """The sliders' tables of one live figure, made in the kernel's idle time.

    Parameters
    ----------
    figure : LiveFigure
        The figure; its page widget sends the tables.
    """

    #: Seconds without a message of the page before the work starts.
    IDLE = 0.15
    #: Seconds of work at a time (then the kernel answers what came meanwhile).
    CHUNK = 0.04
    #: Tables for at most this many sliders, the ones the page asked for last
    #: (a class on one server: each table costs the kernel a second or more
    #: after every change of the figure).
    AT_ONCE = 2

    def __init__(self, figure: Any):
        self.figure = figure
        #: the sliders the page asked for, the one asked for last at the end
        self.wanted: list[str] = []
        #: the figure is being moved through its stops (its publishes are no changes)
        self.sweeping = False
        #: tables sent so far (a count, for the curious and for tests)
        self.sent = 0
        #: sliders left to the kernel, and why
        self.skipped: dict[str, str] = {}
        self._job: _Job | None = None
        self._handle: Any = None
        self._loop: Any = None
        self._last = -math.inf

    # -- what the figure tells ----------------------------------------------------------
    def want(self, names: Any) -> None:
        """The page asks for the tables of the sliders ``names`` (a list of
        control names; names that are no slider of the figure are passed over:
        the page may have controls of a newer state)."""
        if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
            raise TypeError(f"names must be a list of control names, got {names!r}"[:120])
        for name in names:
            if self._is_slider(name):
                if name in self.wanted:
                    self.wanted.remove(name)
                self.wanted.append(name)
        if self._job is not None and not set(self.targets) <= set(self._job.names):
            self._job = None  # these too
        self.touched()

    @property
    def targets(self) -> list[str]:
        """The sliders whose tables are made: the last :attr:`AT_ONCE` asked for."""
        return self.wanted[-self.AT_ONCE:]

    def touched(self) -> None:
        """The figure changed or the page spoke: the tables start again once
        the figure has been idle for :attr:`IDLE` seconds."""
        if self.sweeping:
            return
        self._last = time.monotonic()
        if self._job is not None and not self._job.at_base():
            self._job = None
        self._schedule()

    def _is_slider(self, name: str) -> bool:
        spec = next((s for s in self._page().controls if s.get("name") == name), None)
        return spec is not None and spec.get("kind") in ("slider", "int-slider")

    def _page(self) -> Any:
        return self.figure.page

    # -- when the work is done ------------------------------------------------------------
    def _schedule(self) -> None:
        if not self.wanted or self._handle is not None:
            return
        try:
            self._loop = asyncio.get_running_loop()
        except RuntimeError:  # no event loop runs this kernel: tables only when asked (run)
            return
        self._handle = self._loop.call_later(self.IDLE, self._tick)

    def _tick(self) -> None:
        self._handle = None
        wait = self._last + self.IDLE - time.monotonic()
        pacer = self._page().pacer
        if wait > 0 or pacer.in_flight or pacer.stale:
            self._handle = self._loop.call_later(max(wait, self.IDLE / 3), self._tick)
            return
        try:
            more = self.step(self.CHUNK)
        except Exception:  # the tables are a speed-up: the kernel's answers go on
            log.exception("slider tables failed")
            self.wanted.clear()
            return
        if more:
            self._handle = self._loop.call_later(0, self._tick)

    @property
    def pending(self) -> bool:
        """Whether tables are still to be made (and sent)."""
        return bool(self.wanted) and (self._job is None or not self._job.done)

    def run(self) -> None:
        """Make and send the tables now, all of them (what the idle time does
        piece by piece)."""
        while self.step(math.inf):
            pass

    def step(self, seconds: float) -> bool:
        """About ``seconds`` of work; returns whether more is left."""
        if not self.wanted or not self._page().attached:
            return False
        if self._job is None or self._job.done:
            if self._job is not None and self._job.done:
                return False
            self._job = _Job(self)
        job = self._job
        job.work(seconds)
        if job.done:
            self._send(job)
            return False
        return True

    def _send(self, job: _Job) -> None:
        state = job.state()
        if not state["tables"]["stops"] and not job.coordinates:
            return
        message = {"type": "tables", "state": saved.pack_tables(state),
                   "stops": state["tables"]["stops"], "coordinates": job.coordinates,
                   "module": _MODULE.read_text(encoding="utf-8")}
        self._page().send(message)
        self.sent += 1


#: Packages whose observers follow the figure's stops (its own machinery).
_OWN = frozenset({"splinekit", "ipywidgets", "anywidget", "traitlets", "comm"})


def _own(handler: Any) -> bool:
    """Whether an observer is the figure's own (or its widget library's)."""
    for attribute in ("cb", "func", "__func__"):  # traitlets' wrapper, a partial, a method
        handler = getattr(handler, attribute, handler)
    module = getattr(handler, "__module__", None) or ""
    return module.split(".")[0] in _OWN


@contextlib.contextmanager
def _unobserved(objects: list) -> Iterator[None]:
    """While the figure goes through its stops, only its own observers hear
    the changes: a student's ``controls["t"].observe(...)``, marimo's cells
    and anything else hear nothing (the figure comes back as it was)."""
    kept = []
    for obj in objects:
        notifiers = getattr(obj, "_trait_notifiers", None)
        if not isinstance(notifiers, dict):
            continue
        kept.append((obj, notifiers))
        obj._trait_notifiers = {
            name: {kind: [h for h in handlers if _own(h)] for kind, handlers in by_kind.items()}
            for name, by_kind in notifiers.items()}
    try:
        yield
    finally:
        for obj, notifiers in kept:
            obj._trait_notifiers = notifiers


class _Job:
    """One round of tables: from the figure's state when it began."""

    def __init__(self, tables: SliderTables):
        self.tables = tables
        self.figure = tables.figure
        self.page = tables.figure.page
        with self.quiet():
            self.saver = saved._Saver(self.page, view=False)
            self.saver.coordinates()
        specs = self.saver.specs()
        self.todo: list[tuple[str, list]] = []
        #: every stop of each slider (its value now among them: no entry, the state itself)
        self.stops: dict[str, list] = {}
        #: sliders that move a coordinate of the selected point: {name: {"target", "axis"}}
        self.coordinates: dict[str, dict] = {}
        self.names = list(tables.targets)
        for name in self.names:
            spec = specs.get(name)
            if spec is None or not self.saver.movable(spec):
                continue
            if name in self.saver.tables.coordinates:  # the page moves the point itself
                self.coordinates[name] = self.saver.tables.coordinates[name]
                continue
            stops, coarser = saved._stops(spec, MAX_STOPS)
            if coarser is not None:
                tables.skipped[name] = f"more than {MAX_STOPS} stops"
                continue
            self.stops[name] = stops
            self.todo.append((name, [s for s in stops
                                     if not saved._same(s, self.saver.values.get(name))]))
        self.saver.tables.coordinates = {}
        self.position = 0
        self.done_names: list[str] = []
        self.done = not self.todo

    @contextlib.contextmanager
    def quiet(self) -> Iterator[None]:
        """The figure moved and put back with nothing sent to the page but
        what is different afterwards; its counters as they were."""
        figure, page = self.figure, self.page
        names = saved._synced(page)
        kept = {name: getattr(page, name) for name in names}
        pacer = page.pacer
        counters = (figure._page_seq, list(figure._published), page.image_version,
                    pacer.in_flight, pacer.stale, pacer.sent_at, figure._weights_version,
                    figure._sent_weights)
        self.tables.sweeping = True
        try:
            with page.hold_sync(), saved._unheard(page), saved._pictures_by_state(page), \
                    _unobserved([page, *figure.controls.values(),
                                 *getattr(figure._sync, "readouts", {}).values()]):
                try:
                    yield
                finally:
                    figure._page_seq = counters[0]
                    figure._published.clear()
                    figure._published.extend(counters[1])
                    if page.image == kept["image"]:
                        page.image_meta = kept["image_meta"]
                        page.image_version = counters[2]
                    pacer.in_flight, pacer.stale, pacer.sent_at = counters[3:6]
                    if page.weights == kept["weights"]:
                        page.weights_index = kept["weights_index"]
                        figure._weights_version, figure._sent_weights = counters[6:]
                    for name in list(page._states_to_send):
                        now = getattr(page, name)
                        if now is kept.get(name) or saved._equal(now, kept.get(name)):
                            page._states_to_send.discard(name)
        finally:
            self.tables.sweeping = False

    def at_base(self) -> bool:
        """Whether the figure still shows the state this round began from."""
        return not self.saver.tables.difference(self.saver.driver.snapshot())

    def work(self, seconds: float) -> None:
        began = time.monotonic()
        saver = self.saver
        with self.quiet():
            if not self.at_base():
                raise RuntimeError("the figure changed under its slider tables")
            while self.todo and time.monotonic() - began < seconds:
                name, stops = self.todo[0]
                if self.position >= len(stops):
                    self.todo.pop(0)
                    self.position = 0
                    saver.restore([name])
                    if saver.tables.size() > BUDGET:
                        self._forget(name)
                        self.tables.skipped[name] = f"its table is over {BUDGET} bytes"
                    else:
                        saver.tables.stops[name] = self.stops[name]
                        self.done_names.append(name)
                    continue
                settings = {name: stops[self.position]}
                patch = saver.recall(settings)
                if patch is None:
                    patch = saver.reach(settings, settings)
                saver.tables.entries.append({"set": settings, "patch": patch})
                self.position += 1
            if self.todo:
                saver.restore([self.todo[0][0]])
        self.done = not self.todo

    def _forget(self, name: str) -> None:
        tables = self.saver.tables
        tables.entries = [e for e in tables.entries if name not in e["set"]]
        tables.prune()

    def state(self) -> dict:
        """The saved state of the round's beginning, with the tables made."""
        state: dict[str, Any] = {}
        for name, value in self.saver.base.items():
            state[name] = base64.b64encode(value).decode("ascii") if isinstance(value, bytes) \
                else value
        state["_bytes"] = sorted(n for n, v in self.saver.base.items() if isinstance(v, bytes))
        tables = self.saver.tables.as_dict()
        tables["stops"] = {name: tables["stops"][name] for name in self.done_names}
        tables["left_out"] = []
        state["tables"] = tables
        return state
