"""The controls of a live figure: sliders, menus and readouts bound to its state.

A control is a small Python object (:class:`traitlets.HasTraits`): its
``value`` can be set and observed in the notebook
(``figure.controls["t"].value = 0.4``, ``.observe(handler, names="value")``),
and the figure's one page widget draws it (:mod:`.page`, ``page.js``). The
page gets every control as a spec (:meth:`Control.spec`: kind, label,
range, options, group) in the trait ``controls`` and their values in JSON
(:meth:`Control.json_value`) in the trait ``values``; what the student does
in the page comes back as ``{"type": "control", name, value}`` messages and
as a page-set ``values`` (:meth:`ControlSync.from_page`).

A control changes one entry of the state; the widget puts the state back
into its controls after every change (a drag moves the x / y sliders, a
refused value snaps the slider back). A value the widget puts in is no
move of the student's (:meth:`ControlSync.listen` ignores it), and a value
from the page equal to the one shown is nothing.

:class:`ControlSync` holds the bindings of one widget; the widget's
``_bind``, ``_listen`` and ``_put`` delegate to it.
"""

from __future__ import annotations

import asyncio
import contextlib
import math
import time
from collections.abc import Callable, Iterator
from typing import Any, ClassVar

import traitlets

__all__ = ["Checkbox", "Control", "ControlSync", "Dropdown", "IntSlider", "Readout",
           "SelectMultiple", "Slider", "ToggleButtons", "dropdown", "nice_step", "slider"]


def _short(value: Any) -> str:
    """``repr(value)``, cut to a length a message line can take."""
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


# -- the controls ------------------------------------------------------------------


class Control(traitlets.HasTraits):
    """One control of a live figure (the base class: a ``value``, its label,
    whether it is disabled).

    Every change of a trait tells the figure's :class:`ControlSync`, which
    publishes the controls to the page; :meth:`hold_sync` batches changes
    into one publish.
    """

    #: The control's kind in the page's spec.
    kind: ClassVar[str] = "control"

    value = traitlets.Any(None)
    description = traitlets.Unicode("")
    disabled = traitlets.Bool(False)

    def __init__(self, **kwargs: Any):
        super().__init__(**kwargs)
        self._changed: Callable[[], Any] | None = None
        self.observe(self._touched)

    def _touched(self, _change: dict) -> None:
        if self._changed is not None:
            self._changed()

    @contextlib.contextmanager
    def hold_sync(self) -> Iterator[None]:
        """Changes inside go to the page as one publish at the end."""
        sync = getattr(self, "_sync", None)
        if sync is None:
            yield
            return
        with sync.held():
            yield

    def close(self) -> None:
        """Forget every observer (the control is no longer shown)."""
        self._changed = None
        self.unobserve_all()

    def spec(self) -> dict[str, Any]:
        """What the page needs to draw the control (without name and group)."""
        return {"kind": self.kind, "label": self.description, "disabled": bool(self.disabled)}

    def json_value(self) -> Any:
        """The value as the page's ``values`` hold it."""
        return self.value

    def from_json(self, value: Any) -> Any:
        """The value for the page's JSON ``value`` (raises ValueError or
        TypeError naming what is wrong)."""
        raise ValueError(f"control {self.description!r} takes no input")


class _Range(Control):
    """A slider: a number in ``[min, max]`` on a grid of ``step``."""

    continuous_update = traitlets.Bool(True)
    readout_format = traitlets.Unicode(".2f")

    _cast: ClassVar[type] = float

    @traitlets.validate("value")
    def _held_value(self, proposal: Any) -> Any:
        return self._cast(min(max(proposal["value"], self.min), self.max))

    @traitlets.validate("min")
    def _low(self, proposal: Any) -> Any:
        low = proposal["value"]
        if low > self.max:
            raise traitlets.TraitError(f"min ({low!r}) must not be above max ({self.max!r})")
        if low > self.value:
            self.value = low
        return low

    @traitlets.validate("max")
    def _high(self, proposal: Any) -> Any:
        high = proposal["value"]
        if high < self.min:
            raise traitlets.TraitError(f"max ({high!r}) must not be below min ({self.min!r})")
        if high < self.value:
            self.value = high
        return high

    def spec(self) -> dict[str, Any]:
        return {**super().spec(), "min": self.min, "max": self.max, "step": self.step,
                "format": self.readout_format}

    def _number(self, value: Any, whole: bool) -> float:
        name = self.description
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise TypeError(f"control {name!r} takes a number "
                            f"({'an int' if whole else 'a float'}), got {_short(value)}")
        try:
            finite = math.isfinite(value)
        except OverflowError:  # an integer beyond the float range
            finite = False
        if not finite:
            raise ValueError(f"control {name!r} takes a finite number, got {_short(value)}")
        if whole and value != int(value):
            raise ValueError(f"control {name!r} takes a whole number, got {value!r}")
        value = int(value) if whole else float(value)
        return min(max(value, self.min), self.max)  # beyond the range: held at its end


class Slider(_Range):
    """A float slider."""

    kind = "slider"
    value = traitlets.Float(0.0)
    min = traitlets.Float(0.0)
    max = traitlets.Float(1.0)
    step = traitlets.Float(0.01)

    def from_json(self, value: Any) -> float:
        return float(self._number(value, whole=False))


class IntSlider(_Range):
    """A slider of whole numbers."""

    kind = "int-slider"
    _cast = int
    value = traitlets.Int(0)
    min = traitlets.Int(0)
    max = traitlets.Int(100)
    step = traitlets.Int(1)
    readout_format = traitlets.Unicode("d")

    def from_json(self, value: Any) -> int:
        return int(self._number(value, whole=True))


def _pairs(options: Any) -> tuple[tuple[str, Any], ...]:
    """Options as ``(label, value)`` pairs: from labels or from pairs."""
    if isinstance(options, (str, bytes)) or not hasattr(options, "__iter__"):
        raise traitlets.TraitError(f"options must be a list of labels or of (label, value) "
                                   f"pairs, got {_short(options)}")
    pairs = []
    for option in options:
        if isinstance(option, (tuple, list)) and len(option) == 2:
            pairs.append((str(option[0]), option[1]))
        else:
            pairs.append((str(option), option))
    return tuple(pairs)


class _Choice(Control):
    """A choice among options (labels, or ``(label, value)`` pairs)."""

    options = traitlets.Any(())

    def __init__(self, options: Any = (), value: Any = None, **kwargs: Any):
        pairs = _pairs(options)
        super().__init__(**kwargs)
        self._pairs = pairs
        self.set_trait("options", pairs)
        self.value = self._default() if value is None else value

    def _default(self) -> Any:
        return self._pairs[0][1] if self._pairs else None

    @traitlets.validate("options")
    def _new_options(self, proposal: Any) -> Any:
        self._pairs = _pairs(proposal["value"])
        return self._pairs

    @traitlets.observe("options")
    def _keep_value(self, _change: dict) -> None:
        try:
            self._check(self.value)
        except traitlets.TraitError:
            self.value = self._default()

    @property
    def labels(self) -> list[str]:
        return [label for label, _ in self._pairs]

    @property
    def _values(self) -> list[Any]:
        return [value for _, value in self._pairs]

    def _index_of(self, value: Any) -> int:
        for k, option in enumerate(self._values):
            try:
                if option == value:
                    return k
            except Exception:  # pragma: no cover - values that do not compare
                continue
        raise traitlets.TraitError(
            f"{_short(value)} is none of the options of {self.description!r}: "
            + ", ".join(_short(v) for v in self._values))

    def _check(self, value: Any) -> Any:
        return self._values[self._index_of(value)]

    @traitlets.validate("value")
    def _valid(self, proposal: Any) -> Any:
        if not getattr(self, "_pairs", None):
            return proposal["value"]
        return self._check(proposal["value"])

    def spec(self) -> dict[str, Any]:
        return {**super().spec(), "options": self.labels}

    def _index_json(self, value: Any) -> int:
        name = self.description
        if isinstance(value, bool) or not isinstance(value, int):
            raise TypeError(f"control {name!r} takes the index of an option (an int), "
                            f"got {_short(value)}")
        if not 0 <= value < len(self._pairs):
            raise ValueError(f"control {name!r} takes an index in 0..{len(self._pairs) - 1}, "
                             f"got {value!r}")
        return value


class Dropdown(_Choice):
    """A menu: ``.value`` is the chosen option's value, ``.index`` its
    place, ``.label`` its label."""

    kind = "menu"

    @property
    def index(self) -> int:
        return self._index_of(self.value)

    @index.setter
    def index(self, index: int) -> None:
        self.value = self._values[index]

    @property
    def label(self) -> str:
        return self._pairs[self.index][0]

    def json_value(self) -> int:
        return self.index

    def from_json(self, value: Any) -> Any:
        return self._values[self._index_json(value)]


class ToggleButtons(Dropdown):
    """A row of buttons, one of them pressed."""

    kind = "toggle"


class SelectMultiple(_Choice):
    """A list to choose several from: ``.value`` a tuple of values."""

    kind = "multi"

    def _default(self) -> tuple:
        return ()

    def _check(self, value: Any) -> tuple:
        if isinstance(value, (str, bytes)) or not hasattr(value, "__iter__"):
            raise traitlets.TraitError(f"{self.description!r} takes a tuple of options, "
                                       f"got {_short(value)}")
        return tuple(self._values[self._index_of(v)] for v in value)

    @property
    def index(self) -> tuple[int, ...]:
        return tuple(self._index_of(v) for v in self.value)

    @index.setter
    def index(self, indices: Any) -> None:
        self.value = tuple(self._values[k] for k in indices)

    def json_value(self) -> list[int]:
        return list(self.index)

    def from_json(self, value: Any) -> tuple:
        if not isinstance(value, list):
            raise TypeError(f"control {self.description!r} takes a list of option indices, "
                            f"got {_short(value)}")
        indices = [self._index_json(v) for v in value]
        if len(set(indices)) != len(indices):
            raise ValueError(f"control {self.description!r} takes each option once, "
                             f"got {_short(value)}")
        return tuple(self._values[k] for k in sorted(indices))


class Checkbox(Control):
    """A box to tick: ``.value`` a bool."""

    kind = "checkbox"
    value = traitlets.Bool(False)

    def from_json(self, value: Any) -> bool:
        if not isinstance(value, bool):
            raise TypeError(f"control {self.description!r} takes true or false, "
                            f"got {_short(value)}")
        return value


class Readout(Control):
    """A readout the kernel writes (HTML: a table, a line of numbers); no input.
    ``points``: its text depends on the draggable points. ``height``: a box
    of that many CSS pixels that scrolls (a text that changes its length then
    moves nothing below it), or None: as high as its text."""

    kind = "readout"
    value = traitlets.Unicode("")
    points = traitlets.Bool(False)
    height = traitlets.Int(None, allow_none=True, min=1)

    def spec(self) -> dict[str, Any]:
        spec = {**super().spec(), "points": bool(self.points)}
        if self.height is not None:
            spec["height"] = int(self.height)
        return spec


# -- helpers with the house defaults -------------------------------------------------------


def dropdown(description: str, options: Any, value: Any, width: str = "290px",
             **kwargs: Any) -> Dropdown:
    """A menu with the house defaults (``width`` is kept for the call's
    signature: the page lays the menu out as wide as its text)."""
    return Dropdown(options=options, value=value, description=description, **kwargs)


def slider(description: str, value: float, low: float, high: float, step: float = 0.01,
           **kwargs: Any) -> Slider:
    """A float slider with the house defaults (live updates, two decimals)."""
    kwargs.setdefault("continuous_update", True)
    kwargs.setdefault("readout_format", ".2f")
    control = Slider(min=low, max=high, step=step, description=description, **kwargs)
    control.value = value
    return control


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


# -- the bindings ----------------------------------------------------------------------


class _Controls(dict):
    """The controls by name; a control put in is adopted by its sync."""

    def __init__(self, sync: ControlSync):
        super().__init__()
        self._sync = sync

    def __setitem__(self, name: str, control: Control) -> None:
        if not isinstance(control, Control):
            raise TypeError(f"controls[{name!r}] must be a splinekit control, "
                            f"got {type(control).__name__}")
        super().__setitem__(name, control)
        self._sync.adopt(control)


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

    Attributes
    ----------
    controls : dict
        The inputs by name (``figure.controls``).
    readouts : dict
        The readouts by name (shown among the controls, no input).
    publish : callable or None
        Called (no arguments) when a control changed, at the end of the
        outermost :meth:`held` block: the figure sends them to the page.
    """

    #: While dragging, the controls follow at most this often (seconds);
    #: each control update is a message the page lays out.
    INTERVAL = 0.1

    def __init__(self, state: Callable[[], dict], apply: Callable[..., Any],
                 fail: Callable[[BaseException], Any], extra: Callable[[], Any]):
        self._state, self._apply, self._fail, self._extra = state, apply, fail, extra
        self.controls: dict[str, Control] = _Controls(self)
        self.readouts: dict[str, Control] = _Controls(self)
        self._bindings: list[tuple[Control, str, Callable[[Any], Any]]] = []
        self.syncing = False
        self.synced_at = -math.inf
        #: True while a control's change is being applied (a slider moving).
        self.from_control = False
        self._later: asyncio.TimerHandle | None = None
        self.publish: Callable[[], Any] | None = None
        self._holding = 0
        self._dirty = False

    # -- publishing ----------------------------------------------------------------
    def adopt(self, control: Control) -> None:
        """``control`` is one of this widget's: its changes are published."""
        control._sync = self
        control._changed = self.changed
        self.changed()

    def changed(self) -> None:
        """A control changed: publish now, or at the end of the batch."""
        self._dirty = True
        if not self._holding:
            self._flush_publish()

    @contextlib.contextmanager
    def held(self) -> Iterator[None]:
        """Changes inside are published once, at the end."""
        self._holding += 1
        try:
            yield
        finally:
            self._holding -= 1
            if not self._holding:
                self._flush_publish()

    def _flush_publish(self) -> None:
        if self._dirty and self.publish is not None:
            self._dirty = False
            self.publish()

    def named(self) -> dict[str, Control]:
        """Every control and readout by name."""
        return {**self.controls, **self.readouts}

    # -- bindings ------------------------------------------------------------------
    def bind(self, name: str, control: Control, key: str | None = None,
             full: bool = False, to_state: Callable[[Any], Any] = lambda v: v,
             from_state: Callable[[Any], Any] = lambda v: v) -> Control:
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

    def listen(self, control: Control, handler: Callable[[Any], Any]) -> None:
        """Call ``handler(value)`` when the student changes ``control``: not
        for values the widget puts into it."""

        def changed(change: dict) -> None:
            if self.syncing:
                return
            self.from_control = True
            try:
                handler(change["new"])
            finally:
                self.from_control = False

        control.observe(changed, names="value")

    def put(self, control: Control, value: Any, **options: Any) -> None:
        """Make ``control`` show ``value`` (of the state), with new ``min``,
        ``max`` or ``step`` if given, in one publish to the page."""
        syncing, self.syncing = self.syncing, True
        try:
            with self.held():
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
                if control.value != value:
                    control.value = value
        finally:
            self.syncing = syncing

    def from_page(self, name: str, value: Any) -> None:
        """Control ``name`` changed to ``value`` in the page (the JSON form
        of the page's ``values``: a number for a slider, an option's index
        for a menu or toggle, a list of indices for a multiple choice, a
        bool for a checkbox): taken as a student's change of the control.
        A name that is no control of the widget (a readout is none), or a
        value of the wrong type or out of range, is refused (ValueError,
        TypeError); a number beyond a slider's range is held at its end, as
        the slider does. A value equal to the one shown is nothing."""
        control = self.controls.get(name) if isinstance(name, str) else None
        if control is None:
            raise ValueError(f"no control {_short(name)} to change; controls: "
                             f"{', '.join(self.controls)}")
        new = control.from_json(value)
        if new == control.value:
            return
        if control.disabled:
            raise ValueError(f"control {name!r} is disabled here")
        control.value = new

    # -- following the state -----------------------------------------------------------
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
        syncing, self.syncing = self.syncing, True
        state = self._state()
        try:
            with self.held():
                for control, key, from_state in self._bindings:
                    if key in state:
                        self.put(control, from_state(state[key]))
                self._extra()
        finally:
            self.syncing = syncing

    def close(self) -> None:
        if self._later is not None:
            self._later.cancel()
            self._later = None
        self.publish = None
        for control in self.named().values():
            control.close()
