"""The animation player's HTML, self-contained: it plays without internet.

matplotlib's ``FuncAnimation.to_jshtml`` writes a player (frames as PNG data
URIs, a slider, buttons, a little JavaScript) whose button icons come from a
font on an external CDN: ``<i class="fa fa-play"></i>`` elements styled by a
``<link rel="stylesheet" href="https://...">``. Offline (a classroom without
internet, a static export opened from disk) the buttons are then blank.

:func:`self_contained` removes the external stylesheet and draws each icon
as a small inline SVG (``fill: currentColor``, one em high), so the player's
HTML names no outside address at all. The buttons, their titles and what
they call stay as they are.
"""

from __future__ import annotations

import re

__all__ = ["ICONS", "self_contained", "external_addresses"]

#: Icon shapes on a 16 x 16 grid, as SVG polygon point lists. The names are
#: those of the icon classes in the player (``fa-play`` -> ``"play"``).
ICONS: dict[str, tuple[str, ...]] = {
    "play": ("4,2 13,8 4,14",),
    "pause": ("3,2 7,2 7,14 3,14", "9,2 13,2 13,14 9,14"),
    "step-forward": ("2,2 11,8 2,14", "11,2 14,2 14,14 11,14"),
    "step-backward": ("14,2 5,8 14,14", "2,2 5,2 5,14 2,14"),
    "fast-forward": ("1,3 7,8 1,13", "7,3 13,8 7,13", "13,2 15,2 15,14 13,14"),
    "fast-backward": ("15,3 9,8 15,13", "9,3 3,8 9,13", "1,2 3,2 3,14 1,14"),
    "plus": ("6.5,2 9.5,2 9.5,6.5 14,6.5 14,9.5 9.5,9.5 9.5,14 6.5,14 6.5,9.5 2,9.5 "
             "2,6.5 6.5,6.5",),
    "minus": ("2,6.5 14,6.5 14,9.5 2,9.5",),
}

#: Sizes the icons like the letters around them; scoped to the player's buttons.
STYLE = (
    "<style>.anim-buttons svg.splinekit-icon{width:1em;height:1em;"
    "vertical-align:-0.125em;fill:currentColor}</style>"
)

_ICON_TAG = re.compile(r'<i class="fa fa-(?P<name>[a-z-]+)(?P<flip> fa-flip-horizontal)?"></i>')
_STYLESHEET_LINK = re.compile(r"<link\b[^>]*>", re.IGNORECASE)
_ADDRESS = re.compile(r"(?:https?:)?//[A-Za-z0-9.-]+\.[A-Za-z]{2,}[^\s\"'<>)]*", re.IGNORECASE)


def _svg(name: str, flip: bool) -> str:
    shapes = ICONS.get(name)
    if shapes is None:  # an icon this module does not know: its name as text
        return f"<span>{name.replace('-', ' ')}</span>"
    if flip:  # mirrored left to right: x -> 16 - x
        shapes = tuple(_mirrored(points) for points in shapes)
    polygons = "".join(f'<polygon points="{points}"/>' for points in shapes)
    # no xmlns attribute: the HTML parser puts <svg> in the SVG namespace itself
    return f'<svg class="splinekit-icon" viewBox="0 0 16 16" aria-hidden="true">{polygons}</svg>'


def _mirrored(points: str) -> str:
    pairs = (pair.split(",") for pair in points.split())
    return " ".join(f"{16 - float(x):g},{y}" for x, y in pairs)


def self_contained(html: str) -> str:
    """The player ``html`` (from ``to_jshtml``) with inline icons and no link
    to an outside stylesheet."""
    if not isinstance(html, str):
        raise TypeError(f"html must be a str, got {type(html).__name__}")
    html = _STYLESHEET_LINK.sub("", html)
    html = _ICON_TAG.sub(lambda match: _svg(match["name"], bool(match["flip"])), html)
    return STYLE + html


def external_addresses(html: str) -> list[str]:
    """The web addresses (``http://``, ``https://``, ``//host/...``) in ``html``."""
    return _ADDRESS.findall(html)
