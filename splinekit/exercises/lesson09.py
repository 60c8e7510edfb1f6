"""Self-checks for lesson 09, camera and orientation (syllabus sections 1 and 7).

Each check takes the student's answer and shows ✓ or a hint::

    from splinekit.exercises import lesson09 as check
    check.exercise_2(0.5)
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..language import text
from ..rotation import (
    axis_angle,
    frame_from_points,
    matrix_from_quaternion,
    quaternion_from_matrix,
    slerp,
)
from ._core import Precision, as_array, exercise

__all__ = ["exercise_1", "exercise_2", "exercise_3", "DECIMALS", "DEGREES"]

#: The precision of exercises 1 and 2.
DECIMALS = Precision(decimals=3)
#: Exercise 3 is an angle in degrees: one decimal.
DEGREES = Precision(decimals=1)
close = DECIMALS.matches

#: Exercise 1: the interpolated origin, x-axis point and z-axis point.
ORIGIN = np.array([0.0, 0.0, 0.0])
X_POINT = np.array([1.0, 1.0, 0.0])
Z_POINT = np.array([0.0, 1.0, 2.0])
#: Exercise 2: the angle between the two key directions, degrees.
KEY_ANGLE = 120.0
#: Exercise 3: the key turn about z, degrees, and the slerp parameter.
TURN, HALF = 260.0, 0.25


@exercise("Exercise 1", precision=DECIMALS,
          expected=lambda: frame_from_points(ORIGIN, X_POINT, Z_POINT), shape=(3, 3))
def exercise_1(answer: Any) -> str:
    """The Gram-Schmidt frame (columns x, y, z) of three given points."""
    frame = as_array(answer, (3, 3), reshape=True)
    if frame is None or np.ndim(answer) != 2:
        return text("give a 3x3 array whose columns are x, y and z.")
    expected = frame_from_points(ORIGIN, X_POINT, Z_POINT)
    if close(frame.T, expected):
        return text("x, y and z are the columns of the frame, not its rows: transpose it.")
    z = expected[:, 2]
    if not close(frame[:, 2], z):
        if close(frame[:, 2], Z_POINT - ORIGIN):
            return text("normalize z: divide c - o by its length.")
        return text("z comes first: z = (c - o) / |c - o|.")
    raw_x = X_POINT - ORIGIN
    if close(frame[:, 0], raw_x / np.linalg.norm(raw_x)):
        return text(
            "a - o is not perpendicular to z: first remove its part along z, (a - o) - ((a - o) "
            ". z) z, then normalize."
        )
    if not close(frame[:, 0], expected[:, 0]):
        return text("x = the part of a - o perpendicular to z, normalized.")
    if close(frame[:, 1], -expected[:, 1]):
        return text("y = z cross x (right-handed); you have x cross z.")
    return text("y = z cross x completes the right-handed frame.")


def _half_way_length() -> float:
    angle = np.radians(KEY_ANGLE)
    z0 = np.array([1.0, 0.0])
    z1 = np.array([np.cos(angle), np.sin(angle)])
    return float(np.linalg.norm((z0 + z1) / 2))


@exercise("Exercise 2", precision=DECIMALS, expected=_half_way_length, shape=(),
          reshape=True)
def exercise_2(answer: Any) -> str:
    """Length of the half-way linear interpolation of two unit vectors at 120 degrees."""
    value = as_array(answer, (), reshape=True)
    if value is None:
        return text("give one number: the length.")
    angle = np.radians(KEY_ANGLE)
    if close(value, 1.0):
        return text("interpolated unit vectors are not unit vectors: compute |(z0 + z1) / 2|.")
    if close(value, np.cos(angle)) or close(value, abs(np.cos(angle))):
        return text("half way the length is cos of half the angle, cos(alpha / 2).")
    return text("the length half way is cos(alpha / 2) for two unit vectors at the angle alpha.")


def _slerp_turn() -> float:
    q0 = quaternion_from_matrix(np.eye(3))
    q1 = quaternion_from_matrix(axis_angle([0.0, 0.0, 1.0], np.radians(TURN)))
    half = matrix_from_quaternion(slerp(q0, q1, HALF))
    return float(np.degrees(np.arctan2(half[1, 0], half[0, 0])))  # -25


def _same_turn(answer: np.ndarray, expected: np.ndarray) -> np.ndarray:
    """The answer as the angle within 180 degrees of the expected one (335 is -25)."""
    return expected + (answer - expected + 180.0) % 360.0 - 180.0


@exercise("Exercise 3", precision=DEGREES, expected=_slerp_turn, shape=(), reshape=True,
          align=_same_turn)
def exercise_3(answer: Any) -> str:
    """Turn about z at t = 0.25 when slerping to 260 degrees about z."""
    value = as_array(answer, (), reshape=True)
    if value is None:
        return text("give one number: an angle in degrees.")
    expected = _slerp_turn()
    long_way = TURN * HALF
    if DEGREES.matches(_same_turn(value, np.float64(long_way)), long_way):
        return text(
            "that is the long way round; slerp takes the shortest arc: 260 degrees one way is "
            "100 degrees the other way."
        )
    if DEGREES.matches(_same_turn(value, np.float64(-expected)), -expected):
        return text("right size, wrong sign: the short way from 0 to 260 degrees turns clockwise.")
    return text(
        "find the shorter of the two ways to turn by 260 degrees; slerp covers the fraction t of "
        "it."
    )
