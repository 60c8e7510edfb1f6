"""Figure styles: the default look, and a projector look for the lecture hall.

A style is two things:

- a **point scale** ``k``: a figure in the style is drawn with every size
  measured in points (fonts, line widths, markers, dashes, tick lengths, the
  pick radius of a live figure) ``k`` times larger *relative to the figure*,
  its size in pixels unchanged. It is done the way matplotlib measures
  points: the figure is ``figsize / k`` inches at ``k`` times the dpi, so
  one point covers ``k`` times as many pixels;
- a **palette**: in the projector style the tableau colours the library
  draws with (``"tab:blue"``, ``"tab:orange"``, ..., and ``"C0"``, ``"C1"``,
  ...) become the Okabe-Ito colours, a set chosen to stay apart for every
  common colour-vision deficiency (Okabe & Ito 2002, "Color Universal
  Design"), and so does ``"yellow"`` (a highlight); greys, black, white
  and any other colour stay as given.

Every widget takes ``style="projector"``; :func:`splinekit.plot.subplots`
and :func:`splinekit.plot.figure` make figures in a style, and the plot
helpers draw on them in its palette. :func:`color` translates a colour for
a style (or for the style of a figure or axes).

>>> fig, ax = sk.plot.subplots(figsize=(6, 3), style="projector")
>>> sk.plot.curve(ax, sk.CatmullRom(points))          # thicker, safe colours
>>> CurveEditor(style="projector").widget            # the same for a widget
"""

from __future__ import annotations

import weakref
from typing import Any

__all__ = [
    "OKABE_ITO",
    "STYLES",
    "check_style",
    "color",
    "figure_geometry",
    "point_scale",
    "remember",
    "style_of",
]

#: The names of the styles.
STYLES = ("default", "projector")

#: The Okabe-Ito colours, ordered so that the N-th stands for matplotlib's
#: N-th tableau colour: blue, orange, bluish green, vermillion (for red),
#: reddish purple, sky blue, yellow, black.
OKABE_ITO = ("#0072B2", "#E69F00", "#009E73", "#D55E00", "#CC79A7", "#56B4E9", "#F0E442",
             "#000000")

_TABLEAU = ("blue", "orange", "green", "red", "purple", "brown", "pink", "gray", "olive",
            "cyan")

#: Sizes in points are this many times larger (relative to the figure).
_POINT_SCALE = {"default": 1.0, "projector": 1.5}

_PALETTES: dict[str, dict[str, str]] = {
    "default": {},
    "projector": {
        **{f"tab:{name}": OKABE_ITO[k % len(OKABE_ITO)] for k, name in enumerate(_TABLEAU)},
        **{f"C{k}": OKABE_ITO[k % len(OKABE_ITO)] for k in range(10)},
        "yellow": OKABE_ITO[6],  # the highlight of a marked point
    },
}

_FIGURES: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()


def check_style(style: Any) -> str:
    """``style`` if it names a style (None: ``"default"``), else a ValueError
    naming the styles there are."""
    if style is None:
        return "default"
    if not isinstance(style, str):
        raise TypeError(f"style must be a string, one of {', '.join(map(repr, STYLES))}; "
                        f"got {type(style).__name__}")
    if style not in STYLES:
        raise ValueError(f"style must be one of {', '.join(map(repr, STYLES))}; got {style!r}")
    return style


def point_scale(style: str) -> float:
    """How many times larger a point is, relative to the figure, in ``style``."""
    return _POINT_SCALE[check_style(style)]


def figure_geometry(figsize: tuple[float, float], style: str,
                    dpi: float = 100.0) -> tuple[tuple[float, float], float]:
    """``(size in inches, dpi)`` for a figure of ``figsize`` inches at
    ``dpi`` in the default style, drawn in ``style``: the same pixels,
    ``point_scale(style)`` times larger points."""
    k = point_scale(style)
    width, height = (float(v) for v in figsize)
    return (width / k, height / k), float(dpi) * k


def remember(figure: Any, style: str) -> Any:
    """Note that ``figure`` is drawn in ``style`` (see :func:`style_of`)."""
    _FIGURES[figure] = check_style(style)
    return figure


def style_of(where: Any) -> str:
    """The style of a figure or axes made in one (``"default"`` for any
    other), or ``where`` itself when it names a style."""
    if isinstance(where, str):
        return check_style(where)
    figure = where
    while getattr(figure, "figure", None) not in (None, figure):  # axes -> (sub)figure -> root
        figure = figure.figure
    try:
        return _FIGURES.get(figure, "default")
    except TypeError:  # not weakly referenceable: no style of its own
        return "default"


def color(value: Any, where: Any = "default") -> Any:
    """The colour ``value`` as drawn in a style: in ``"projector"`` a
    tableau colour (``"tab:red"``, ``"C3"``) or ``"yellow"`` becomes its Okabe-Ito
    counterpart (see :data:`OKABE_ITO`); any other colour, and every colour
    in ``"default"``, is returned as given. ``where``: a style name, or a
    figure or axes (its style)."""
    palette = _PALETTES[style_of(where)]
    if isinstance(value, str):
        return palette.get(value, value)
    return value
