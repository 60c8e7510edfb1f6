"""Self-checks for lesson 02, polynomial interpolation (syllabus section 2).

Each check takes the student's answer and shows ✓ or a hint::

    from splinekit.exercises import lesson02 as check
    check.exercise_1(A)
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..basis import M_I, power_basis
from ..language import text
from ..polynomial import PolynomialCurve
from ._core import Precision, as_array, exercise

__all__ = ["exercise_1", "exercise_2", "exercise_3", "exercise_4", "EXERCISE_3_POINTS",
           "DECIMALS", "DIGITS"]

#: The precision of exercises 1 to 3.
DECIMALS = Precision(decimals=3)
#: Exercise 4 is an estimate: two significant digits.
DIGITS = Precision(digits=2)
close = DECIMALS.matches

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


def _conditions() -> np.ndarray:
    """Exercise 1: ``A`` with column k the vector u(t_k)."""
    return power_basis(np.array(EXERCISE_1_TIMES)).T


@exercise("Exercise 1", precision=DECIMALS, expected=_conditions, shape=(4, 4))
def exercise_1(A: Any) -> str:
    """The matrix ``A`` of the conditions ``C · A = P`` for ``t_k = 0, 1/4, 1/2, 1``."""
    expected = _conditions()
    array = as_array(A, (4, 4))
    if array is None:
        return text(
            "A is a 4x4 array of numbers: one column u(t_k) = (1, t_k, t_k², t_k³) per t_k."
        )
    if close(array, expected.T):
        return text("you wrote u(t_k) as row k. In C · A = P, column k of A is u(t_k).")
    if close(array, np.linalg.inv(expected)):
        return text("that is A^-1 (the basis matrix M). The exercise asks for A itself.")
    uniform = power_basis(np.array([0.0, 1 / 3, 2 / 3, 1.0])).T
    if close(array, uniform) or close(array, uniform.T):
        return text("that is A for the uniform t_k = 0, 1/3, 2/3, 1; use t_k = 0, 1/4, 1/2, 1.")
    return text("row j of A holds the j-th powers t_k^j (j = 0..3), column k belongs to t_k.")


def _midpoint() -> np.ndarray:
    """Exercise 2: r(1/2) of the uniform cubic through the four points."""
    return power_basis(0.5) @ M_I.T @ EXERCISE_2_POINTS


@exercise("Exercise 2", precision=DECIMALS, expected=_midpoint, shape=(2,))
def exercise_2(point: Any) -> str:
    """The point at ``t = 1/2`` of the uniform cubic through the exercise's four points."""
    P = EXERCISE_2_POINTS
    u = power_basis(0.5)
    array = as_array(point, (2,))
    if array is None:
        return text(
            "the answer is one 2-D point: an array of shape (2,), e.g. u @ M_I.T @ points."
        )
    if close(array, u @ M_I @ P):
        return text(
            "transposed: with points as rows, the slides' P · M_I · u(t) is u(t) @ M_I.T @ "
            "points."
        )
    if close(array, (P[1] + P[2]) / 2):
        return text(
            "that is the midpoint of p1 and p2; the cubic bends, it does not run straight "
            "between them. Evaluate u(1/2) @ M_I.T @ points."
        )
    return text("build u = (1, t, t², t³) at t = 1/2 and compute u @ M_I.T @ points.")


def _far_change() -> np.ndarray:
    """Exercise 3: how far the curve point at t = 0.05 moves when p3 moves up by 1."""
    before = PolynomialCurve(EXERCISE_3_POINTS)
    moved = EXERCISE_3_POINTS.copy()
    moved[3, 1] += 1.0
    return PolynomialCurve(moved)(EXERCISE_3_T) - before(EXERCISE_3_T)


@exercise("Exercise 3", precision=DECIMALS, expected=_far_change, shape=(2,))
def exercise_3(change: Any) -> str:
    """How far the polynomial through the seven points moves at ``t = 0.05`` when
    ``p3`` moves up by 1 (a vector: new point minus old point)."""
    array = as_array(change, (2,))
    if array is None:
        return text("the change is a 2-D vector, shape (2,): new curve point minus old one.")
    if close(array, np.zeros(2)):
        return text(
            "t = 0.05 is far from p3, but one polynomial has no local control. Build both curves "
            "with sk.PolynomialCurve and subtract their points at t = 0.05."
        )
    if close(array, -_far_change()):
        return text("right size, wrong sign: take the moved curve minus the original curve.")
    return text("evaluate sk.PolynomialCurve(moved)(0.05) - sk.PolynomialCurve(points)(0.05).")


#: Exercise 4: 2 ms at size 100, asked at size 400 (the O(m^3) rule).
SOLVE_SECONDS, SOLVE_GROWTH = 0.002, 4


@exercise("Exercise 4", precision=DIGITS, expected=SOLVE_SECONDS * SOLVE_GROWTH**3, shape=())
def exercise_4(seconds: Any) -> str:
    """The time of a 400x400 solve if a 100x100 solve takes 2 ms (the O(m^3) rule)."""
    value = _number(seconds)
    if value is None:
        return text("the answer is one number of seconds, e.g. 0.5.")
    expected = SOLVE_SECONDS * SOLVE_GROWTH**3
    if DIGITS.matches(value / 1000, expected):
        return text("that looks like milliseconds; give the answer in seconds.")
    if DIGITS.matches(value, SOLVE_SECONDS * SOLVE_GROWTH) or DIGITS.matches(
        value, SOLVE_SECONDS * SOLVE_GROWTH**2
    ):
        return text(
            "the cost grows faster than that: four times the size costs 4³ times the work."
        )
    return text("the work grows like m³: four times the size means 4³ = 64 times the time.")
