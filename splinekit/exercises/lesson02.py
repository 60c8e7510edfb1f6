"""Self-checks for lesson 02, polynomial interpolation (syllabus section 2).

Each check takes the student's answer and shows ✓ or a hint::

    from splinekit.exercises import lesson02 as check
    check.exercise_1(A)
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..basis import M_I, power_basis
from ..polynomial import PolynomialCurve
from ._core import as_array, close, exercise

__all__ = ["exercise_1", "exercise_2", "exercise_3", "exercise_4", "EXERCISE_3_POINTS"]

#: Parameters of exercise 1.
EXERCISE_1_TIMES = (0.0, 0.25, 0.5, 1.0)

#: Control points of exercise 2 (rows), evaluated at t = 1/2.
EXERCISE_2_POINTS = np.array([[0.0, 0.0], [1.0, 2.0], [3.0, 3.0], [4.0, 0.0]])

#: The seven points of exercise 3; p3 is moved up by 1.
EXERCISE_3_POINTS = np.array(
    [[0.0, 0.0], [1.0, 1.0], [2.0, 0.5], [3.0, 1.0], [4.0, 0.5], [5.0, 1.0], [6.0, 0.0]]
)
EXERCISE_3_T = 0.05




def _number(answer: Any) -> float | None:
    array = as_array(answer, ())
    return None if array is None else float(array)


@exercise("Exercise 1")
def exercise_1(A: Any) -> tuple[bool, str]:
    """The matrix ``A`` of the conditions ``C · A = P`` for ``t_k = 0, 1/4, 1/2, 1``."""
    expected = power_basis(np.array(EXERCISE_1_TIMES)).T  # column k is u(t_k)
    array = as_array(A, (4, 4))
    if array is None:
        return False, (
            "A is a 4x4 array of numbers: one column u(t_k) = (1, t_k, t_k², t_k³) per t_k."
        )
    if close(array, expected):
        return True, ""
    if close(array, expected.T):
        return False, "you wrote u(t_k) as row k. In C · A = P, column k of A is u(t_k)."
    if close(array, np.linalg.inv(expected)):
        return False, "that is A^-1 (the basis matrix M). The exercise asks for A itself."
    uniform = power_basis(np.array([0.0, 1 / 3, 2 / 3, 1.0])).T
    if close(array, uniform) or close(array, uniform.T):
        return False, "that is A for the uniform t_k = 0, 1/3, 2/3, 1; use t_k = 0, 1/4, 1/2, 1."
    return False, "row j of A holds the j-th powers t_k^j (j = 0..3), column k belongs to t_k."


@exercise("Exercise 2")
def exercise_2(point: Any) -> tuple[bool, str]:
    """The point at ``t = 1/2`` of the uniform cubic through the exercise's four points."""
    P = EXERCISE_2_POINTS
    u = power_basis(0.5)
    expected = u @ M_I.T @ P
    array = as_array(point, (2,))
    if array is None:
        return False, (
            "the answer is one 2-D point: an array of shape (2,), e.g. u @ M_I.T @ points."
        )
    if close(array, expected):
        return True, ""
    if close(array, u @ M_I @ P):
        return False, (
            "transposed: with points as rows, the slides' P · M_I · u(t) is u(t) @ M_I.T @ points."
        )
    if close(array, (P[1] + P[2]) / 2):
        return False, (
            "that is the midpoint of p1 and p2; the cubic bends, it does not run straight "
            "between them. Evaluate u(1/2) @ M_I.T @ points."
        )
    return False, "build u = (1, t, t², t³) at t = 1/2 and compute u @ M_I.T @ points."


@exercise("Exercise 3")
def exercise_3(change: Any) -> tuple[bool, str]:
    """How far the polynomial through the seven points moves at ``t = 0.05`` when
    ``p3`` moves up by 1 (a vector: new point minus old point)."""
    before = PolynomialCurve(EXERCISE_3_POINTS)
    moved = EXERCISE_3_POINTS.copy()
    moved[3, 1] += 1.0
    expected = PolynomialCurve(moved)(EXERCISE_3_T) - before(EXERCISE_3_T)
    array = as_array(change, (2,))
    if array is None:
        return False, "the change is a 2-D vector, shape (2,): new curve point minus old one."
    if close(array, expected, atol=1e-7, rtol=1e-6):
        return True, ""
    if close(array, np.zeros(2), atol=1e-7):
        return False, (
            "t = 0.05 is far from p3, but one polynomial has no local control. Build both "
            "curves with sk.PolynomialCurve and subtract their points at t = 0.05."
        )
    if close(array, -expected, atol=1e-7, rtol=1e-6):
        return False, "right size, wrong sign: take the moved curve minus the original curve."
    return False, "evaluate sk.PolynomialCurve(moved)(0.05) - sk.PolynomialCurve(points)(0.05)."


@exercise("Exercise 4")
def exercise_4(seconds: Any) -> tuple[bool, str]:
    """The time of a 400x400 solve if a 100x100 solve takes 2 ms (the O(m^3) rule)."""
    value = _number(seconds)
    if value is None:
        return False, "the answer is one number of seconds, e.g. 0.5."
    expected = 0.002 * 4**3
    if abs(value - expected) <= 0.15 * expected:
        return True, ""
    if abs(value - expected * 1000) <= 0.15 * expected * 1000:
        return False, "that looks like milliseconds; give the answer in seconds."
    if abs(value - 0.002 * 4) <= 1e-6 or abs(value - 0.002 * 4**2) <= 1e-6:
        return False, (
            "the cost grows faster than that: four times the size costs 4³ times the work."
        )
    return False, "the work grows like m³: four times the size means 4³ = 64 times the time."
