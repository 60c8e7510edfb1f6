"""Self-checks for lesson 04, Bézier curves (syllabus section 3).

Each check takes the student's answer and shows ✓ or a hint::

    from splinekit.exercises import lesson04 as check
    check.exercise_1([[3, 9], [3, -9]])
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..basis import M_B, M_I, blending
from ..language import text
from ._core import Precision, as_array, exercise

__all__ = ["exercise_1", "exercise_2", "exercise_3", "exercise_4", "DECIMALS"]

#: The precision of every exercise of this lesson.
DECIMALS = Precision(decimals=3)
close = DECIMALS.matches

#: Control points of exercises 1 and 3 (rows p0 .. p3).
POINTS_1 = np.array([[0.0, 0.0], [1.0, 3.0], [4.0, 3.0], [5.0, 0.0]])
POINTS_3 = np.array([[0.0, 0.0], [0.0, 4.0], [4.0, 4.0], [4.0, 0.0]])
#: Exercise 4: the points p2, p3 around the joint of a piecewise Bézier curve.
P2_4 = np.array([3.0, 3.0])
P3_4 = np.array([4.0, 2.0])


def _end_tangents() -> np.ndarray:
    p0, p1, p2, p3 = POINTS_1
    return np.array([3 * (p1 - p0), 3 * (p3 - p2)])


@exercise("Exercise 1", precision=DECIMALS, expected=_end_tangents, shape=(2, 2))
def exercise_1(derivatives: Any) -> str:
    """The end tangents ``r'(0)`` and ``r'(1)`` of the Bézier curve on ``POINTS_1``."""
    expected = _end_tangents()
    array = as_array(derivatives, (2, 2))
    if array is None:
        return text("give a 2x2 array: the first row r'(0), the second row r'(1).")
    if close(array, expected / 3):
        return text(
            "right direction, wrong length: the control points sit at t = 0, 1/3, 2/3, 1, so the "
            "slope is the difference divided by 1/3."
        )
    if close(array[0], expected[0]) and close(array[1], -expected[1]):
        return text("r'(1) points from p2 towards p3 (the curve arrives at p3): 3 (p3 - p2).")
    if close(array[0], expected[0]):
        return text("r'(0) is right; r'(1) uses the last two points: 3 (p3 - p2).")
    if close(array[1], expected[1]):
        return text("r'(1) is right; r'(0) uses the first two points: 3 (p1 - p0).")
    return text("use the Bézier conditions r'(0) = 3 (p1 - p0) and r'(1) = 3 (p3 - p2).")


@exercise("Exercise 2", precision=DECIMALS, expected=lambda: blending(M_B, 1 / 3), shape=(4,))
def exercise_2(weights: Any) -> str:
    """The Bernstein weights ``b(1/3)`` of the cubic Bézier curve."""
    expected = blending(M_B, 1 / 3)
    array = as_array(weights, (4,))
    if array is None:
        return text("the answer is four weights b_0 .. b_3, an array of shape (4,).")
    if close(array, expected[::-1]):
        return text(
            "reversed: b_0 = (1 - t)^3 belongs to p0 and is the largest weight near t = 0."
        )
    if close(array, blending(M_I, 1 / 3)):
        return text(
            "those are the weights of the interpolating cubic (it passes through p1 at t = 1/3); "
            "a Bézier curve uses the Bernstein polynomials."
        )
    if np.any(array < 0):
        return text("Bernstein polynomials are never negative on [0, 1].")
    if abs(array.sum() - 1.0) > 10.0**-DECIMALS.decimals * 4:
        return text(
            "your weights sum to {total}; Bernstein weights always sum to 1 (partition of "
            "unity). Check the factors 3.",
            total=f"{array.sum():.4g}",
        )
    return text("evaluate (1-t)^3, 3t(1-t)^2, 3t^2(1-t), t^3 at t = 1/3.")


@exercise("Exercise 3", precision=DECIMALS, expected=lambda: blending(M_B, 0.5) @ POINTS_3,
          shape=(2,))
def exercise_3(point: Any) -> str:
    """The curve point ``r(1/2)`` of the Bézier curve on ``POINTS_3`` (de Casteljau)."""
    array = as_array(point, (2,))
    if array is None:
        return text("the answer is one point (x, y), an array of shape (2,).")
    if close(array, POINTS_3.mean(axis=0)):
        return text(
            "that is the plain average of the four points; de Casteljau takes midpoints of "
            "midpoints, three levels deep."
        )
    level1 = (POINTS_3[:-1] + POINTS_3[1:]) / 2
    level2 = (level1[:-1] + level1[1:]) / 2
    if any(close(array, q) for q in level1) or any(close(array, q) for q in level2):
        return text("that is an intermediate point of the skeleton: keep going until one is left.")
    return text(
        "at t = 1/2 every step takes midpoints: 4 points -> 3 -> 2 -> 1. The last one is r(1/2)."
    )


@exercise("Exercise 4", precision=DECIMALS, expected=lambda: 2 * P3_4 - P2_4, shape=(2,))
def exercise_4(p4: Any) -> str:
    """The handle ``p4`` that makes a piecewise Bézier curve C1 at the joint ``p3``."""
    array = as_array(p4, (2,))
    if array is None:
        return text("the answer is one point p4 = (x, y), an array of shape (2,).")
    incoming = P3_4 - P2_4
    outgoing = array - P3_4
    cross = incoming[0] * outgoing[1] - incoming[1] * outgoing[0]
    if abs(cross) < 10.0**-DECIMALS.decimals * np.linalg.norm(outgoing) and outgoing @ incoming > 0:
        return text(
            "the direction is right, so the curve has no visible corner, but the speed jumps: 3 "
            "(p3 - p2) = 3 (p4 - p3) needs handles of equal length."
        )
    if close(array, P2_4):
        return text("p4 must lie on the other side of p3, opposite p2.")
    return text("the tangents 3 (p3 - p2) and 3 (p4 - p3) must be equal; solve for p4.")
