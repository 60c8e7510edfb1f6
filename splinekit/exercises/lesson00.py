"""Self-checks for lesson 00 (start here): the notation, points as rows.

Exercise 1 evaluates one cubic segment from the lecture's formula
``r(t) = P · M · u(t)`` with the points as rows; exercise 2 asks for the
shape a curve returns.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..basis import M_B, M_I, M_S, power_basis
from ..language import text
from ._core import Precision, exercise

__all__ = ["POINTS", "T", "exercise_1", "exercise_2"]

#: The four control points of exercise 1, one point per row.
POINTS = np.array([[0.0, 0.0], [1.0, 3.0], [4.0, 3.0], [6.0, 0.0]])
#: The parameter of exercise 1.
T = 0.25
#: The precision of exercise 1.
DECIMALS = Precision(decimals=3)


def _shape_of(answer: Any) -> tuple[int, ...] | None:
    try:
        return np.shape(answer)
    except Exception:  # ragged lists and other non-arrays
        return None


def _point() -> np.ndarray:
    """The reference answer of exercise 1."""
    return power_basis(T) @ M_S.T @ POINTS


@exercise("Exercise 1", precision=DECIMALS, expected=_point, shape=(2,))
def exercise_1(answer: Any) -> str:
    """``answer``: the point r(1/4) of the B-spline segment ``M_S`` on POINTS, shape (2,)."""
    u = power_basis(T)
    shape = _shape_of(answer)
    if shape != (2,):
        return text(
            "expected one 2-D point, an array of shape (2,), got shape {shape}. u(t) @ M.T @ "
            "points gives exactly that for a scalar t.",
            shape=shape,
        )
    close = DECIMALS.matches
    if close(answer, u @ M_S @ POINTS):
        return text(
            "in code the matrix enters transposed: u(t) @ M.T @ points, not u @ M @ points."
        )
    if close(answer, u @ M_S.T @ POINTS[::-1]):
        return text("the points are in reverse order; p0 is the first row.")
    if close(answer, u @ M_B.T @ POINTS) or close(answer, u @ M_I.T @ POINTS):
        return text("use the B-spline matrix sk.M_S for this segment.")
    if close(answer, power_basis(0.5) @ M_S.T @ POINTS) or close(answer, M_S.T @ POINTS):
        return text("evaluate at t = {t}: u = sk.power_basis({t}).", t=T)
    return text("compute u = sk.power_basis(0.25), then u @ sk.M_S.T @ points.")


@exercise("Exercise 2")
def exercise_2(answer: Any) -> tuple[bool, str]:
    """``answer``: the shape of ``curve(np.linspace(0, 1, 50))`` for a 3-D curve."""
    try:
        shape = tuple(int(v) for v in answer)
    except Exception:
        return False, text("give the shape as a tuple of two numbers, e.g. (rows, columns).")
    if shape == (50, 3):
        return True, ""
    if shape == (3, 50):
        return False, text(
            "in code points are rows: one row per parameter value, one column per coordinate."
        )
    if len(shape) != 2:
        return False, text(
            "an array of many 3-D points has two axes: (number of points, coordinates)."
        )
    return False, text(
        "one row per parameter value (how many are there?), one column per coordinate."
    )
