"""Self-checks for lesson 03, piecewise cubics and blending functions
(syllabus section 2).

Each check takes the student's answer and shows ✓ or a hint::

    from splinekit.exercises import lesson03 as check
    check.exercise_1([0, 1, 2, 3])
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..basis import M_I, blending
from ..language import text
from ._core import Precision, as_array, as_integers, exercise

__all__ = ["exercise_1", "exercise_2", "exercise_3", "exercise_4", "DECIMALS"]

#: The precision of exercises 3 and 4 (1 and 2 ask for whole indices).
DECIMALS = Precision(decimals=3)
close = DECIMALS.matches


@exercise("Exercise 1")
def exercise_1(indices: Any) -> tuple[bool, str]:
    """Indices of the four points that ``r(2.75)`` of a 13-point piecewise cubic uses."""
    values = as_integers(indices)
    if values is None or len(values) != 4:
        return False, text("give the four point indices as a list of integers, e.g. [0, 1, 2, 3].")
    if values == [6, 7, 8, 9]:
        return True, ""
    if values == [2, 3, 4, 5]:
        return False, text(
            "segment i does not start at p_i: the groups share end points, so segment i starts "
            "at p_{3i}."
        )
    if values == [9, 10, 11, 12]:
        return False, text("use the floor rule: i = floor(t), not the segment after it.")
    return False, text("find the segment with i = floor(t), then its points p_{3i} .. p_{3i+3}.")


@exercise("Exercise 2")
def exercise_2(segments: Any) -> tuple[bool, str]:
    """Which segments of a 13-point piecewise cubic change when ``p6`` moves."""
    values = as_integers(segments)
    if values is None:
        return False, text("give the segment numbers as a list of integers, e.g. [0, 2].")
    chosen = set(values)
    if chosen == {1, 2}:
        return True, ""
    if chosen in ({1}, {2}):
        return False, text(
            "p6 is a joint: it is the last point of one group and the first of the next."
        )
    if chosen == {0, 1, 2, 3}:
        return False, text(
            "that would be no local control; each segment only sees its own four points."
        )
    if chosen == {6}:
        return False, text(
            "there are only segments 0..3; which groups p_{3i} .. p_{3i+3} contain p6?"
        )
    return False, text("list the groups p_{3i} .. p_{3i+3} that contain p6.")


@exercise("Exercise 3", precision=DECIMALS, expected=lambda: blending(M_I, 0.5), shape=(4,))
def exercise_3(weights: Any) -> str:
    """The blending weights ``b(1/2) = M_I · u(1/2)``."""
    array = as_array(weights, (4,))
    if array is None:
        return text("the answer is four weights b_0 .. b_3, an array of shape (4,).")
    u = np.array([1.0, 0.5, 0.25, 0.125])
    if close(array, M_I.T @ u):
        return text("transposed: b(t) = M_I · u(t), i.e. M_I @ u (rows of M_I belong to the p_i).")
    if abs(array.sum() - 1.0) > 10.0**-DECIMALS.decimals * 4:
        return text("the weights of an interpolating cubic sum to 1; compute M_I @ u(1/2).")
    if np.all(array >= 0):
        return text("two of the weights are negative; compute M_I @ u(1/2).")
    return text("compute u = (1, t, t², t³) at t = 1/2 and then M_I @ u.")


def _lowest() -> float:
    """Exercise 4: the lowest y, sampled finely (y(t) = b_1(t), only p1 has y != 0)."""
    t = np.linspace(0.0, 1.0, 200001)
    return float(blending(M_I, t)[:, 1].min())


@exercise("Exercise 4", precision=DECIMALS, expected=_lowest, shape=(), reshape=True)
def exercise_4(lowest: Any) -> str:
    """Lowest y of the cubic through (0, 0), (1, 1), (2, 0), (3, 0) on t in [0, 1]."""
    value = as_array(lowest, (), reshape=True)
    if value is None:
        return text("the answer is one finite number, the smallest y of the curve.")
    if value >= 0:
        return text(
            "the curve dips below the x axis. Its y is 1 · b_1(t): find the minimum of b_1 on "
            "[0, 1]."
        )
    return text(
        "y(t) = b_1(t); sample it finely on [0, 1] (e.g. 10001 values) and take the minimum."
    )
