"""Self-checks for lesson 01 (keyframes): tweening by hand, a frame rebuilt
from three interpolated points, and a camera's view direction from its
look-at path.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..language import text
from ._core import Precision, exercise

__all__ = [
    "TIMES",
    "POSITIONS",
    "T",
    "P",
    "A",
    "B",
    "CAMERA",
    "LOOK_AT",
    "exercise_1",
    "exercise_2",
    "exercise_3",
    "DECIMALS",
]

#: The precision of every exercise of this lesson.
DECIMALS = Precision(decimals=3)
close = DECIMALS.matches

# Exercise 1: three keys at non-uniform times, linear in-betweening at T.
TIMES = np.array([0.0, 1.0, 3.0])
POSITIONS = np.array([[0.0, 0.0], [2.0, 0.0], [2.0, 4.0]])
T = 2.5

# Exercise 2: the three interpolated points at one time: the object's origin
# p, the point a on its x axis and the point b on its z axis.
P = np.array([1.0, 2.0, 0.0])
A = np.array([1.9, 2.3, 0.1])
B = np.array([1.1, 1.8, 0.95])

# Exercise 3: two camera keys (t = 0 and t = 1), both looking at one point.
CAMERA = np.array([[0.0, 0.0, 0.0], [4.0, 0.0, 0.0]])
LOOK_AT = np.array([[1.0, 0.0, 3.0], [1.0, 0.0, 3.0]])


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _shape(answer: Any) -> tuple[int, ...] | None:
    try:
        return np.asarray(answer, dtype=float).shape
    except Exception:  # strings, ragged lists, None inside a list
        return None


def _tween(t: float) -> np.ndarray:
    """Linear in-betweening of the keys of exercise 1 (the reference answer)."""
    i = int(np.searchsorted(TIMES, t, side="right") - 1)
    i = min(max(i, 0), len(TIMES) - 2)
    s = (t - TIMES[i]) / (TIMES[i + 1] - TIMES[i])
    return (1 - s) * POSITIONS[i] + s * POSITIONS[i + 1]


@exercise("Exercise 1", precision=DECIMALS, expected=lambda: _tween(T), shape=(2,))
def exercise_1(answer: Any) -> str:
    """``answer``: the linearly interpolated position at ``T = 2.5``, shape (2,)."""
    shape = _shape(answer)
    if shape != (2,):
        return text(
            "expected one 2-D position, an array of shape (2,), got shape {shape}.",
            shape=shape,
        )
    if close(answer, POSITIONS[2]) or close(answer, POSITIONS[1]):
        return text(
            "t = 2.5 lies between two keys, so the position lies between their positions; times "
            "are seconds, not key numbers."
        )
    if close(answer, (POSITIONS[1] + POSITIONS[2]) / 2):
        return text(
            "that is the midpoint of the two keys; t = 2.5 is 3/4 of the way from t_1 = 1 to t_2 "
            "= 3."
        )
    if close(answer, 0.75 * POSITIONS[1] + 0.25 * POSITIONS[2]):
        return text("the weights are swapped: (1 - s) p_1 + s p_2 with s = (t - t_1)/(t_2 - t_1).")
    return text(
        "find the keys around t, s = (t - t_i)/(t_{i+1} - t_i), then (1 - s) p_i + s p_{i+1}."
    )


def _frame() -> np.ndarray:
    """The frame of exercise 2 (the reference answer): columns x, y, z.

    The library's order (``rotation.frame_from_points``): z first, then the
    part of ``a - o`` perpendicular to z, then ``y = z × x``.
    """
    z = _unit(B - P)
    w = A - P
    x = _unit(w - (w @ z) * z)
    y = np.cross(z, x)
    return np.column_stack([x, y, z])


@exercise("Exercise 2", precision=DECIMALS, expected=_frame, shape=(3, 3))
def exercise_2(answer: Any) -> str:
    """``answer``: the 3x3 frame rebuilt from P, A, B, columns x, y, z."""
    expected = _frame()
    shape = _shape(answer)
    if shape != (3, 3):
        return text(
            "expected a 3x3 matrix with the axes x, y, z as columns, got shape {shape}; "
            "np.column_stack([x, y, z]) builds it.",
            shape=shape,
        )
    M = np.asarray(answer, dtype=float)
    if close(M.T, expected):
        return text("the axes go into the columns, not the rows: np.column_stack([x, y, z]).")
    x, y, z = M.T
    if not close(z, expected[:, 2]):
        if close(z, B - P):
            return text("z = c - o is not a unit vector yet: divide it by its length.")
        return text("the z axis is the direction from o to c, scaled to length 1.")
    if close(x, _unit(A - P)):
        return text(
            "a - o is not perpendicular to z: subtract its z part, (w·z) z with w = a - o, then "
            "normalize."
        )
    if not close(x, expected[:, 0]):
        return text("x: take w = a - o, remove its z part, w - (w·z) z, and normalize it.")
    if close(y, -expected[:, 1]):
        return text("that frame is left-handed; y = z × x makes x × y = z (right-handed).")
    return text("y is the cross product z × x (np.cross(z, x)).")


def _view_direction() -> np.ndarray:
    """The camera's view direction at t = 1/2 (the reference answer of exercise 3)."""
    camera = (CAMERA[0] + CAMERA[1]) / 2
    look = (LOOK_AT[0] + LOOK_AT[1]) / 2
    return _unit(look - camera)


@exercise("Exercise 3", precision=DECIMALS, expected=_view_direction, shape=(3,))
def exercise_3(answer: Any) -> str:
    """``answer``: the camera's unit view direction z at t = 0.5, shape (3,)."""
    expected = _view_direction()
    shape = _shape(answer)
    if shape != (3,):
        return text(
            "expected one 3-D unit vector, an array of shape (3,), got shape {shape}.",
            shape=shape,
        )
    v = np.asarray(answer, dtype=float)
    z0 = _unit(LOOK_AT[0] - CAMERA[0])
    z1 = _unit(LOOK_AT[1] - CAMERA[1])
    if close(v, _unit(z0 + z1)) or close(v, (z0 + z1) / 2):
        return text(
            "that interpolates the key directions z_0, z_1 alone, which the lecture forbids; "
            "interpolate the camera path and the look-at path, then point from one to the other."
        )
    norm = np.linalg.norm(v)
    if norm > 0 and close(v / norm, expected):
        return text("right direction, but z must be a unit vector: divide by its length.")
    if norm > 0 and close(v / norm, -expected):
        return text("z points from the camera to the look-at point, not back.")
    return text(
        "interpolate the camera position and the look-at point at t = 0.5 (linearly), then z = "
        "(look-at - camera) / |look-at - camera|."
    )
