"""Self-checks for lesson 06, the physical spline and the interpolating
splines (syllabus section 5).

Each check takes the student's answer and shows ✓ or a hint::

    from splinekit.exercises import lesson06 as check
    check.exercise_1([2.5, 0.0])
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np

from ..language import text
from ._core import Precision, as_array, as_integers, exercise

__all__ = ["exercise_1", "exercise_2", "exercise_3", "exercise_4", "DECIMALS"]

#: The precision of exercises 1 and 2 (3 and 4 ask for segment numbers and names).
DECIMALS = Precision(decimals=3)
close = DECIMALS.matches

#: The keys of exercises 1 and 2 (rows p0 .. p4).
KEYS = np.array([[0.0, 0.0], [1.0, 2.0], [3.0, 3.0], [6.0, 2.0], [7.0, 0.0]])
#: Exercise 2: the bias at every key (tension and continuity are 0).
BIAS = 0.5
#: Exercise 3: a Catmull-Rom spline through this many keys; this key moves.
LOCAL_COUNT, LOCAL_MOVED = 7, 3

_NAMES = {
    "bspline": "b-spline",
    "uniformbspline": "b-spline",
    "catmullrom": "catmull-rom",
    "catmullromspline": "catmull-rom",
    "natural": "natural",
    "naturalspline": "natural",
    "naturalcubicspline": "natural",
}


def _catmull_rom_tangent() -> np.ndarray:
    p1, _, p3 = KEYS[1:4]
    return (p3 - p1) / 2


@exercise("Exercise 1", precision=DECIMALS, expected=_catmull_rom_tangent, shape=(2,))
def exercise_1(tangent: Any) -> str:
    """The Catmull-Rom tangent at the key ``p2`` of ``KEYS``."""
    p1, p2, p3 = KEYS[1:4]
    array = as_array(tangent, (2,))
    if array is None:
        return text("the answer is one tangent vector (x, y), an array of shape (2,).")
    if close(array, p3 - p1):
        return text("p1 and p3 are two parameter steps apart: divide their difference by 2.")
    if close(array, p1 - p3) or close(array, (p1 - p3) / 2):
        return text("the tangent points along the motion, from p1 towards p3.")
    if close(array, p3 - p2) or close(array, p2 - p1):
        return text("Catmull-Rom uses both neighbours: the chord from p1 to p3, halved.")
    return text("m_2 = (p3 - p1) / 2.")


def _biased_tangent(bias: float = BIAS) -> np.ndarray:
    p1, p2, p3 = KEYS[1:4]
    return (1 + bias) / 2 * (p2 - p1) + (1 - bias) / 2 * (p3 - p2)


@exercise("Exercise 2", precision=DECIMALS, expected=_biased_tangent, shape=(2,))
def exercise_2(tangent: Any) -> str:
    """The Kochanek-Bartels outgoing tangent at ``p2`` with bias 0.5 (T = C = 0)."""
    array = as_array(tangent, (2,))
    if array is None:
        return text("the answer is one tangent vector (x, y), an array of shape (2,).")
    if close(array, _biased_tangent(0.0)):
        return text(
            "that is Catmull-Rom (bias 0); with B = 0.5 the two chords are not weighted equally."
        )
    if close(array, _biased_tangent(-BIAS)):
        return text(
            "weights swapped: B > 0 leans the tangent towards the chord before the key, (1 + "
            "B)/2 (p2 - p1)."
        )
    return text(
        "with T = C = 0 the outgoing tangent is (1 + B)/2 (p2 - p1) + (1 - B)/2 (p3 - p2)."
    )


@exercise("Exercise 3")
def exercise_3(segments: Any) -> tuple[bool, str]:
    """Segments of a 7-key Catmull-Rom spline that change when ``p3`` moves."""
    values = as_integers(segments)
    if values is None:
        return False, text("give the segment numbers as a list of integers, e.g. [0, 1].")
    chosen = set(values)
    last = LOCAL_COUNT - 2
    expected = set(range(max(LOCAL_MOVED - 2, 0), min(LOCAL_MOVED + 1, last) + 1))
    if chosen == expected:
        return True, ""
    if chosen == set(range(last + 1)):
        return False, text(
            "that is the natural spline (one global system); Catmull-Rom segment j only reads "
            "p_{j-1} .. p_{j+2}."
        )
    if chosen == {LOCAL_MOVED - 1, LOCAL_MOVED}:
        return False, text(
            "the two segments that meet at p3 change, but so do their neighbours: p3 enters the "
            "tangents at p2 and p4."
        )
    if any(v < 0 or v > last for v in chosen):
        return False, text(
            "{count} keys give segments 0 .. {last} only.",
            count=LOCAL_COUNT, last=last,
        )
    return False, text(
        "segment j runs from p_j to p_{j+1} and reads p_{j-1} .. p_{j+2}: which contain p3?"
    )


def _names(answer: Any) -> set[str] | None:
    if isinstance(answer, str):
        answer = [answer]
    if answer is None or isinstance(answer, (bytes, dict)):
        return None
    try:
        items = list(answer)
    except TypeError:
        return None
    names = set()
    for item in items:
        if not isinstance(item, str):
            return None
        key = re.sub(r"[^a-z]", "", item.lower())
        if key not in _NAMES:
            return None
        names.add(_NAMES[key])
    return names


@exercise("Exercise 4")
def exercise_4(names: Any) -> tuple[bool, str]:
    """Which of "b-spline", "catmull-rom", "natural" interpolate their points and are C2."""
    chosen = _names(names)
    if chosen is None:
        return False, text(
            "give a set of names from \"b-spline\", \"catmull-rom\" and \"natural\", e.g. "
            "{\"natural\"}."
        )
    if chosen == {"natural"}:
        return True, ""
    if "b-spline" in chosen:
        return False, text(
            "the B-spline is C2, but it approximates: it misses its control points."
        )
    if "catmull-rom" in chosen:
        return False, text(
            "Catmull-Rom interpolates, but its second derivative jumps at the keys (C1)."
        )
    return False, text("one of the three is both: look at the side-by-side table.")
