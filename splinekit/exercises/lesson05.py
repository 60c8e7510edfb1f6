"""Self-checks for lesson 05, uniform cubic B-splines (syllabus section 4).

Each check takes the student's answer and shows ✓ or a hint::

    from splinekit.exercises import lesson05 as check
    check.exercise_2((3, 0.25))
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..bspline import BSpline
from ..language import text
from ._core import Precision, as_array, as_integers, exercise

__all__ = ["exercise_1", "exercise_2", "exercise_3", "exercise_4", "DECIMALS"]

#: The precision of exercises 1, 2 and 4 (3 asks for whole segment numbers).
DECIMALS = Precision(decimals=3)
close = DECIMALS.matches

#: Exercise 1: the three points p_{i+1}, p_{i+2}, p_{i+3} around the joint of r_i and r_{i+1}.
JOINT_POINTS = np.array([[0.0, 0.0], [3.0, 6.0], [6.0, 0.0]])
#: Exercise 2: a plain B-spline on 9 control points, evaluated at this parameter.
FLOOR_COUNT, FLOOR_T = 9, 3.25
#: Exercise 3: a plain B-spline on 10 control points; this point moves.
LOCAL_COUNT, LOCAL_MOVED = 10, 5
#: Exercise 4: this many points, ends tripled.
ENDS_COUNT = 6


def _joint() -> np.ndarray:
    a, b, c = JOINT_POINTS
    return np.array([(a + 4 * b + c) / 6, (c - a) / 2])


@exercise("Exercise 1", precision=DECIMALS, expected=_joint, shape=(2, 2))
def exercise_1(joint: Any) -> str:
    """Joint point ``r_i(1)`` and tangent ``r_i'(1)`` from ``p_{i+1}, p_{i+2}, p_{i+3}``."""
    a, b, c = JOINT_POINTS
    point, tangent = _joint()
    array = as_array(joint, (2, 2))
    if array is None:
        return text("give a 2x2 array: the first row the point r_i(1), the second r_i'(1).")
    hints = []
    if close(array[0], point):
        pass
    elif close(array[0], b):
        hints.append(text(
            "a B-spline does not pass through its control points: r_i(1) != p_{i+2}"
        ))
    elif close(array[0], (a + b + c) / 3):
        hints.append(text("the middle point is weighted most: weights 1, 4, 1 over 6"))
    else:
        hints.append(text("r_i(1) = (p_{i+1} + 4 p_{i+2} + p_{i+3}) / 6"))
    if close(array[1], tangent):
        pass
    elif close(array[1], c - a):
        hints.append(text(
            "p_{i+1} and p_{i+3} span a parameter interval of length 2: divide their difference "
            "by 2"
        ))
    elif close(array[1], a - c) or close(array[1], (a - c) / 2):
        hints.append(text("the tangent points from p_{i+1} towards p_{i+3}"))
    else:
        hints.append(text("r_i'(1) = (p_{i+3} - p_{i+1}) / 2"))
    return "; ".join(hints) + "."


def _floor_rule() -> np.ndarray:
    i = np.floor(FLOOR_T)
    return np.array([i, FLOOR_T - i])


@exercise("Exercise 2", precision=DECIMALS, expected=_floor_rule, shape=(2,))
def exercise_2(segment_and_local: Any) -> str:
    """Segment ``i`` and local ``t'`` of ``t = 3.25`` on a plain 9-point B-spline."""
    array = as_array(segment_and_local, (2,))
    if array is None:
        return text("give two numbers (i, t_local), e.g. (0, 0.5).")
    i, _ = _floor_rule()
    if close(array[1], FLOOR_T):
        return text("t' is the local parameter in [0, 1]: subtract the start i of the segment.")
    if array[0] != np.round(array[0]):
        return text("the segment number i is an integer: i = floor(t).")
    if array[0] != i:
        return text("segment i runs over [i, i + 1] on a plain uniform B-spline: i = floor(t).")
    return text("t' = t - i.")


@exercise("Exercise 3")
def exercise_3(segments: Any) -> tuple[bool, str]:
    """Segments of a plain 10-point B-spline that change when ``p_5`` moves."""
    values = as_integers(segments)
    if values is None:
        return False, text("give the segment numbers as a list of integers, e.g. [0, 1].")
    chosen = set(values)
    points = np.zeros((LOCAL_COUNT, 2))
    expected = set(BSpline(points).segments_influenced()[LOCAL_MOVED])
    last = LOCAL_COUNT - 4  # segments 0 .. n - 3 for n + 1 points
    if chosen == expected:
        return True, ""
    if chosen == set(range(LOCAL_MOVED, LOCAL_MOVED + 4)):
        return False, text(
            "segment j uses the points p_j .. p_{j+3}, so it does not start at the moved point: "
            "p_5 is in segment j when j <= 5 <= j + 3."
        )
    if any(v < 0 or v > last for v in chosen):
        return False, text(
            "{count} points give the segments 0 .. {last} only.",
            count=LOCAL_COUNT, last=last,
        )
    if chosen < expected:
        return False, text(
            "some are missing: check every segment j, whose points are p_j .. p_{j+3}."
        )
    return False, text("which segments j have p_5 among their points p_j .. p_{j+3}?")


@exercise("Exercise 4", precision=DECIMALS,
          expected=lambda: BSpline(np.zeros((ENDS_COUNT, 2)), repeat_ends=True).domain,
          shape=(2,))
def exercise_4(domain: Any) -> str:
    """The parameter domain of ``BSpline`` on 6 points with ``repeat_ends=True``."""
    array = as_array(domain, (2,))
    if array is None:
        return text("give the domain as two numbers (start, end), e.g. (0, 1).")
    points = np.column_stack([np.arange(ENDS_COUNT), np.zeros(ENDS_COUNT)])
    plain = BSpline(points).domain
    if close(array, plain):
        return text("that is the plain B-spline; the tripled ends add two points at each end.")
    if close(array, [0, ENDS_COUNT - 1]):
        return text(
            "that is the slides' loose t in [0, n]; the library counts segments: count the "
            "control points after tripling the ends."
        )
    return text("count the control points after tripling the ends; each segment has length 1.")
