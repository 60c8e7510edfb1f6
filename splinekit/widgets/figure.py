"""The matplotlib figure of a live figure: made once, kept out of pyplot.

The figure is made under ``plt.ioff()`` on an Agg canvas and never enters
pyplot's list of figures, so it is shown exactly once (where the widget is
displayed), whatever the notebook's backend (``inline``, ``widget``), and a
later ``plt.show()`` or ``plt.close("all")`` leaves it alone. It is 100 dpi:
one figure pixel is one CSS pixel of the page at its natural size (in the
projector style it is drawn at a higher dpi and fewer inches: the same
pixels, larger points).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from matplotlib.figure import Figure

from ..style import figure_geometry, remember

__all__ = ["DPI", "fixed_limits", "keep_inside", "new_figure", "short_message"]

#: Figure resolution: one figure pixel per CSS pixel.
DPI = 100.0


def new_figure(figsize: tuple[float, float], style: str = "default") -> Figure:
    """A figure for a widget (``figsize`` in inches at 100 dpi), on an Agg
    canvas, outside pyplot's figure list. In another ``style``
    (:mod:`splinekit.style`) it has the same pixels and larger points."""
    import matplotlib.pyplot as plt
    from matplotlib.backends.backend_agg import FigureCanvasAgg

    size, dpi = figure_geometry(figsize, style, DPI)
    with plt.ioff():
        figure = Figure(figsize=size, dpi=dpi)
        FigureCanvasAgg(figure)
    return remember(figure, style)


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


def short_message(error: BaseException) -> str:
    """One line a student can read: the message, with the kind of error only
    when it is not a plain ``ValueError``."""
    text = str(error).strip().splitlines()[0] if str(error).strip() else ""
    if not isinstance(error, ValueError) or not text:
        text = f"{type(error).__name__}: {text}" if text else type(error).__name__
    return text if len(text) <= 240 else text[:237] + "..."


def keep_inside(figure: Figure, pad: float = 2.0) -> bool:
    """Move axes in whose labels, ticks or legend reach out of the figure
    (larger points in the projector style need wider margins than a
    widget's layout gives): each such axes shrinks by what sticks out, plus
    ``pad`` pixels. Returns whether any axes moved."""
    moved = False
    for _ in range(3):  # labels move with their axes: settles in one or two passes
        renderer = figure.canvas.get_renderer()
        width, height = figure.bbox.width, figure.bbox.height
        changed = False
        for ax in figure.axes:
            outer = ax.get_tightbbox(renderer)
            if outer is None:
                continue
            left, bottom = max(0.0, pad - outer.x0), max(0.0, pad - outer.y0)
            right, top = max(0.0, outer.x1 - width + pad), max(0.0, outer.y1 - height + pad)
            if left + bottom + right + top <= 0.5:
                continue
            box = ax.get_position(original=True)
            ax.set_position((box.x0 + left / width, box.y0 + bottom / height,
                             box.width - (left + right) / width,
                             box.height - (bottom + top) / height))
            changed = True
        if not changed:
            break
        moved = True
    return moved
