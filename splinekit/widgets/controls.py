"""The controls of a live figure: sliders and menus bound to its state.

A control changes one entry of the state; the widget puts the state back
into its controls after every change (a drag moves the x / y sliders, a
refused value snaps the slider back). Two things make that safe:

- **Values the browser keeps.** A value the kernel puts into a slider is
  first made one the slider in the browser can show (:func:`shown_value`:
  ipywidgets 8 snaps a ``FloatSlider`` to its step grid, in percent of the
  range, and sends a snapped value back as if the student had moved it), so
  nothing comes back.
- **Echoes are no moves.** A value that does come back equal to the one just
  put in (or to its rounding) is not taken as a move of the student's.

:class:`ControlSync` holds the bindings of one widget; the widget's
``_bind``, ``_listen`` and ``_put`` delegate to it.
"""

from __future__ import annotations

import asyncio
import math
import time
from collections.abc import Callable
from typing import Any

try:
    import ipywidgets as widgets
except ImportError as error:  # pragma: no cover - the lessons extra installs it
    raise ImportError(
        "splinekit.widgets needs ipywidgets: pip install 'splinekit[lessons]'"
    ) from error

__all__ = ["ControlSync", "Slider", "dropdown", "nice_step", "shown_value", "slider"]


_SLIDERS = (widgets.FloatSlider, widgets.IntSlider)


def _short(value: Any) -> str:
    """``repr(value)``, cut to a length a message line can take."""
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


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


def kernel_loop() -> asyncio.AbstractEventLoop | None:
    """The event loop of the Jupyter kernel this runs in (it runs whenever
    the kernel waits for a message), or None outside a kernel."""
    try:
        from IPython import get_ipython
    except ImportError:  # pragma: no cover - ipywidgets depends on IPython
        return None
    shell = get_ipython()
    if shell is None or getattr(shell, "kernel", None) is None:
        return None
    try:
        return asyncio.get_running_loop()
    except RuntimeError:
        return None


class ControlSync:
    """The bindings between a widget's controls and its state.

    Parameters
    ----------
    state : callable
        Returns the widget's current state (a dict).
    apply : callable
        ``apply(**changes)`` changes the state (the widget's ``_apply``).
    fail : callable
        ``fail(error)`` shows an error (the widget's ``_fail``).
    extra : callable
        Puts the state into controls that are no plain copy of one entry.
    """

    #: While dragging, the controls follow at most this often (seconds);
    #: each control update is a message the page lays out.
    INTERVAL = 0.1

    def __init__(self, state: Callable[[], dict], apply: Callable[..., Any],
                 fail: Callable[[BaseException], Any], extra: Callable[[], Any]):
        self._state, self._apply, self._fail, self._extra = state, apply, fail, extra
        self.controls: dict[str, widgets.Widget] = {}
        self._bindings: list[tuple[widgets.Widget, str, Callable[[Any], Any]]] = []
        self._sent: dict[int, tuple[Any, Any]] = {}
        self.syncing = False
        self.synced_at = -math.inf
        #: True while a control's change is being applied (a slider moving).
        self.from_control = False
        self._later: asyncio.TimerHandle | None = None

    def bind(self, name: str, control: widgets.Widget, key: str | None = None,
             full: bool = False, to_state: Callable[[Any], Any] = lambda v: v,
             from_state: Callable[[Any], Any] = lambda v: v) -> widgets.Widget:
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

        self.listen(control, changed)
        self._bindings.append((control, key, from_state))
        return control

    def listen(self, control: widgets.Widget, handler: Callable[[Any], Any]) -> None:
        """Call ``handler(value)`` when the student changes ``control``: not
        for values the widget puts into it, nor for such a value coming back."""

        def changed(change: dict) -> None:
            if self.syncing or self.echo(control, change["new"]):
                return
            self.from_control = True
            try:
                handler(change["new"])
            finally:
                self.from_control = False

        control.observe(changed, names="value")

    def put(self, control: widgets.Widget, value: Any, **options: Any) -> None:
        """Make ``control`` show ``value`` (of the state), with new ``min``,
        ``max`` or ``step`` if given, in one message to the browser.

        The value sent is :func:`shown_value`, one the slider keeps: it
        sends nothing back. The state keeps ``value`` itself.
        """
        syncing, self.syncing = self.syncing, True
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
            self.syncing = syncing

    def echo(self, control: widgets.Widget, value: Any) -> bool:
        """``value`` arrived as a change of ``control``: is it only the last
        value the widget put in, or that value as the slider rounds it?"""
        sent = self._sent.get(id(control))
        if sent is not None and any(_same(control, value, v) for v in sent):
            return True
        self._sent.pop(id(control), None)
        return False

    def from_page(self, name: str, value: Any) -> None:
        """Control ``name`` moved to ``value`` in the page (the live figure
        passes slider moves on, see :mod:`.page`): taken as the slider's own
        message is, but without an answer to the page (the page's slider is
        ahead of it already). A name that is no slider of the widget, or a
        value that is no finite number, is refused (ValueError, TypeError);
        a number beyond the slider's range is held at its end, as the
        slider does."""
        sliders = [key for key, c in self.controls.items() if isinstance(c, _SLIDERS)]
        control = self.controls.get(name) if isinstance(name, str) else None
        if not isinstance(control, _SLIDERS):
            raise ValueError(f"no control {_short(name)} to move; sliders: {', '.join(sliders)}")
        whole = isinstance(control, widgets.IntSlider)
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise TypeError(f"control {name!r} takes a number ({'an int' if whole else 'a float'})"
                            f", got {_short(value)}")
        try:
            finite = math.isfinite(value)
        except OverflowError:  # an integer beyond the float range
            finite = False
        if not finite:
            raise ValueError(f"control {name!r} takes a finite number, got {_short(value)}")
        if whole and value != int(value):
            raise ValueError(f"control {name!r} takes a whole number, got {value!r}")
        value = int(value) if whole else float(value)
        with control._lock_property(value=value), control.hold_trait_notifications():
            control.set_trait("value", value)

    def due(self) -> bool:
        """Whether a drag's controls should follow now (at most every INTERVAL)."""
        return time.monotonic() - self.synced_at >= self.INTERVAL

    def soon(self) -> None:
        """Make the controls show the state now if the last time was at least
        INTERVAL ago, else once it is (a slider moving fast: the other
        controls and readouts follow ten times a second, and the last state
        always shows). Outside a Jupyter kernel (no loop that runs while
        the kernel waits for messages): now."""
        if self.due():
            self.sync()
            return
        if self._later is not None:
            return
        loop = kernel_loop()
        if loop is None:
            self.sync()
            return
        wait = self.synced_at + self.INTERVAL - time.monotonic()
        self._later = loop.call_later(max(0.0, wait), self._flush)

    def _flush(self) -> None:
        self._later = None
        try:
            self.sync()
        except Exception as error:  # a timer's callback must not throw into the loop
            self._fail(error)

    def sync(self) -> None:
        """Make the controls show the state (after a drag or a refused change)."""
        if self._later is not None:
            self._later.cancel()
            self._later = None
        self.synced_at = time.monotonic()
        self.syncing = True
        state = self._state()
        try:
            for control, key, from_state in self._bindings:
                if key in state:
                    self.put(control, from_state(state[key]))
            self._extra()
        finally:
            self.syncing = False

    def close(self) -> None:
        if self._later is not None:
            self._later.cancel()
            self._later = None
        for control in self.controls.values():
            control.close()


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
