"""Pointer and keyboard input of a live figure, as plain methods in data coordinates.

The page picks a point, drags it, adds or removes one, and tells the kernel
what it did in data coordinates; the same actions are methods here, so a
test does in one line what a student does with the mouse, a finger or the
keyboard:

- :meth:`PointerInput.press` (``target``, ``index``): a point is picked;
- :meth:`PointerInput.move` / :meth:`PointerInput.release` (``xy``): it is
  dragged (a preview: cheap) / let go (full quality);
- :meth:`PointerInput.nudge`: the arrow keys, a grid step (ten with Shift);
- :meth:`PointerInput.add` / :meth:`PointerInput.remove`: a double-click on
  empty canvas or on a point (keys Insert / ``+`` and Delete / ``-``).

The page picks within :data:`PICK_RADIUS` of a point. A press it does not
use (away from every point) can be passed on to matplotlib as a mouse event
(:meth:`forward`), e.g. to turn a 3-D view. A handler never raises: what
goes wrong is shown as the widget's message.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.backend_bases import MouseEvent

from .._validation import as_real

__all__ = ["PICK_RADIUS", "PointerInput"]

#: Pick radius of a draggable point, in typographic points (1/72 inch);
#: the page doubles it for a finger.
PICK_RADIUS = 10.0

_MOUSE = {"press": "button_press_event", "move": "motion_notify_event",
          "release": "button_release_event"}


class PointerInput:
    """The input of one live figure (``owner``, a :class:`~.live.LiveFigure`).

    The owner provides ``_targets()`` (draggable point sets ``(name, axes,
    points)``), ``_as_point(xy, name, target)`` (a point checked to be one
    the set can take), ``_picked(name, index)``, ``_drag_to(name, index, xy,
    preview)``, and optionally ``_add_point(name, xy, after)`` and
    ``_remove_point(name, index)``; errors go to ``_fail(error)``.
    """

    def __init__(self, owner: Any):
        self.owner = owner

    # -- what a student does, in data coordinates ------------------------------------
    def press(self, target: str, index: int) -> bool:
        """Point ``index`` of ``target`` is picked (selected)."""
        try:
            self._check(target, index)
            self.owner._picked(target, index)
            return True
        except Exception as error:
            self.owner._fail(error)
            return False

    def move(self, target: str, index: int, xy: Any) -> bool:
        """Point ``index`` of ``target`` is dragged to ``xy`` (a preview)."""
        return self._drag(target, index, xy, preview=True)

    def release(self, target: str, index: int, xy: Any) -> bool:
        """Point ``index`` of ``target`` is let go at ``xy`` (full quality)."""
        return self._drag(target, index, xy, preview=False)

    def nudge(self, target: str, index: int, dx: int = 0, dy: int = 0,
              big: bool = False) -> bool:
        """The arrow keys: move the point by ``dx``, ``dy`` grid steps
        (:meth:`~.live.LiveFigure._key_step`; ten steps with ``big``, Shift)."""
        try:
            points = self._check(target, index)
            step = np.asarray(self.owner._key_step(), dtype=float) * (10.0 if big else 1.0)
            xy = points[index] + step * np.array([dx, dy], dtype=float)
        except Exception as error:
            self.owner._fail(error)
            return False
        return self._drag(target, index, xy, preview=False)

    def add(self, target: str, xy: Any, after: int | None = None) -> bool:
        """A double-click on empty canvas at ``xy`` (or Insert after point
        ``after``): a new point, where the widget's rules put it."""
        add = getattr(self.owner, "_add_point", None)
        try:
            if add is None:
                raise ValueError("points cannot be added in this figure")
            return bool(add(target, self.owner._as_point(xy, "xy", target), after))
        except Exception as error:
            self.owner._fail(error)
            return False

    def remove(self, target: str, index: int) -> bool:
        """A double-click on point ``index`` (or Delete): the point goes, if
        the widget's rules allow it."""
        remove = getattr(self.owner, "_remove_point", None)
        try:
            if remove is None:
                raise ValueError("points cannot be removed in this figure")
            self._check(target, index)
            return bool(remove(target, index))
        except Exception as error:
            self.owner._fail(error)
            return False

    def _drag(self, target: str, index: int, xy: Any, preview: bool) -> bool:
        try:
            self._check(target, index)
            xy = self.owner._as_point(xy, "xy", target)
            return bool(self.owner._drag_to(target, index, xy, preview))
        except Exception as error:
            self.owner._fail(error)
            return False

    def _check(self, target: str, index: Any) -> np.ndarray:
        for name, _ax, points in self.owner._targets():
            if name == target:
                points = np.asarray(points, dtype=float)
                if isinstance(index, bool) or not isinstance(index, (int, np.integer)) \
                        or not 0 <= index < len(points):
                    raise ValueError(f"index must be in 0..{len(points) - 1}, got {index!r}")
                return points
        raise ValueError(f"target must be one of the draggable point sets, got {target!r}")

    # -- what the page had no use for ---------------------------------------------------
    def forward(self, event: str, x: float, y: float, button: int | None = 1) -> None:
        """A mouse event of the page the page itself had no use for, at
        figure pixel ``(x, y)`` (100 dpi, origin bottom left), delivered to
        matplotlib's handlers (a 3-D axes turns its view on a drag)."""
        name = _MOUSE.get(event) if isinstance(event, str) else None
        if name is None:
            raise ValueError(f"event must be one of {', '.join(_MOUSE)}, got {event!r}")
        x, y = as_real(x, "x"), as_real(y, "y")
        width, height = self.owner.figure.bbox.size
        reach = self.owner.REACH
        if not (-reach * width <= x <= (1 + reach) * width
                and -reach * height <= y <= (1 + reach) * height):
            raise ValueError(f"x, y must be a figure pixel near the figure, got ({x:.4g}, {y:.4g})")
        if button is not None and (isinstance(button, bool) or button not in (1, 2, 3)):
            raise ValueError(f"button must be 1, 2 or 3 (or None), got {button!r}")
        canvas = self.owner.figure.canvas
        mouse = MouseEvent(name, canvas, float(x), float(y),
                           button=None if event == "move" else button,
                           buttons={1} if event == "move" and button else None)
        canvas.callbacks.process(name, mouse)
