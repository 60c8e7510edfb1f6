"""Self-checks for lesson 09, camera and orientation (syllabus sections 1 and 7).

Each check takes the student's answer and shows ✓ or a hint::

    from splinekit.exercises import lesson09 as check
    check.exercise_2(0.5)
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..rotation import (
    axis_angle,
    frame_from_points,
    matrix_from_quaternion,
    quaternion_from_matrix,
    slerp,
)
from ._core import as_array, close, exercise

__all__ = ["exercise_1", "exercise_2", "exercise_3"]

#: Exercise 1: the interpolated origin, x-axis point and z-axis point.
ORIGIN = np.array([0.0, 0.0, 0.0])
X_POINT = np.array([1.0, 1.0, 0.0])
Z_POINT = np.array([0.0, 1.0, 2.0])
#: Exercise 2: the angle between the two key directions, degrees.
KEY_ANGLE = 120.0
#: Exercise 3: the key turn about z, degrees, and the slerp parameter.
TURN, HALF = 260.0, 0.25




@exercise("Exercise 1")
def exercise_1(answer: Any) -> tuple[bool, str]:
    """The Gram-Schmidt frame (columns x, y, z) of three given points."""
    frame = as_array(answer, (3, 3), reshape=True)
    if frame is None or np.ndim(answer) != 2:
        return False, "give a 3x3 array whose columns are x, y and z."
    expected = frame_from_points(ORIGIN, X_POINT, Z_POINT)
    if close(frame, expected, atol=1e-3, rtol=0):
        return True, ""
    if close(frame.T, expected, atol=1e-3, rtol=0):
        return False, "x, y and z are the columns of the frame, not its rows: transpose it."
    z = expected[:, 2]
    if not close(frame[:, 2], z, atol=1e-3, rtol=0):
        if close(frame[:, 2], Z_POINT - ORIGIN, atol=1e-3, rtol=0):
            return False, "normalize z: divide c - o by its length."
        return False, "z comes first: z = (c - o) / |c - o|."
    raw_x = X_POINT - ORIGIN
    if close(frame[:, 0], raw_x / np.linalg.norm(raw_x), atol=1e-3, rtol=0):
        return False, (
            "a - o is not perpendicular to z: first remove its part along z, "
            "(a - o) - ((a - o) . z) z, then normalize."
        )
    if not close(frame[:, 0], expected[:, 0], atol=1e-3, rtol=0):
        return False, "x = the part of a - o perpendicular to z, normalized."
    if close(frame[:, 1], -expected[:, 1], atol=1e-3, rtol=0):
        return False, "y = z cross x (right-handed); you have x cross z."
    return False, "y = z cross x completes the right-handed frame."


@exercise("Exercise 2")
def exercise_2(answer: Any) -> tuple[bool, str]:
    """Length of the half-way linear interpolation of two unit vectors at 120 degrees."""
    values = as_array(answer, (1,), reshape=True)
    if values is None:
        return False, "give one number: the length."
    angle = np.radians(KEY_ANGLE)
    z0 = np.array([1.0, 0.0])
    z1 = np.array([np.cos(angle), np.sin(angle)])
    expected = float(np.linalg.norm((z0 + z1) / 2))
    value = float(values[0])
    if close(value, expected, atol=1e-3, rtol=0):
        return True, ""
    if close(value, 1.0, atol=1e-3, rtol=0):
        return False, "interpolated unit vectors are not unit vectors: compute |(z0 + z1) / 2|."
    if close(value, np.cos(angle), atol=1e-3, rtol=0) or close(value, abs(np.cos(angle)),
                                                               atol=1e-3, rtol=0):
        return False, "half way the length is cos of half the angle, cos(alpha / 2)."
    return False, "the length half way is cos(alpha / 2) for two unit vectors at the angle alpha."


@exercise("Exercise 3")
def exercise_3(answer: Any) -> tuple[bool, str]:
    """Turn about z at t = 0.25 when slerping to 260 degrees about z."""
    values = as_array(answer, (1,), reshape=True)
    if values is None:
        return False, "give one number: an angle in degrees."
    q0 = quaternion_from_matrix(np.eye(3))
    q1 = quaternion_from_matrix(axis_angle([0.0, 0.0, 1.0], np.radians(TURN)))
    half = matrix_from_quaternion(slerp(q0, q1, HALF))
    expected = float(np.degrees(np.arctan2(half[1, 0], half[0, 0])))  # -25
    value = float(values[0])
    wrapped = (value - expected + 180.0) % 360.0 - 180.0  # 335 is the same turn as -25
    if abs(wrapped) <= 0.5:
        return True, ""
    long_way = TURN * HALF
    if abs((value - long_way + 180.0) % 360.0 - 180.0) <= 0.5:
        return False, (
            "that is the long way round; slerp takes the shortest arc: 260 degrees one way is "
            "100 degrees the other way."
        )
    if abs((value + expected + 180.0) % 360.0 - 180.0) <= 0.5:
        return False, "right size, wrong sign: the short way from 0 to 260 degrees turns clockwise."
    return False, (
        "find the shorter of the two ways to turn by 260 degrees; slerp covers the fraction t "
        "of it."
    )
