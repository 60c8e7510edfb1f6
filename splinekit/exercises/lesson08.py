"""Self-checks for lesson 08, motion (distance-time) curves (syllabus sections 6-7).

Each check takes the student's answer and shows ✓ or a hint::

    from splinekit.exercises import lesson08 as check
    check.exercise_3(4.2)
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import motion
from ..language import text
from ._core import Precision, as_numbers, exercise

__all__ = ["exercise_1", "exercise_2", "exercise_3", "DECIMALS"]

#: The precision of every exercise of this lesson.
DECIMALS = Precision(decimals=3)
close = DECIMALS.matches

#: Exercise 2: the constant-acceleration phases and the time asked about.
T1, T2, ASKED_TIME = 0.2, 0.6, 0.1
#: Exercise 3: the path length and the time asked about.
PATH_LENGTH, ASKED = 12.0, 0.4


def _average_speed_times() -> np.ndarray:
    root = np.sqrt(1.0 / 3.0)  # 6t(1 - t) = 1  <=>  t = (1 -+ sqrt(1/3)) / 2
    return np.array([(1 - root) / 2, (1 + root) / 2])


def _in_order(answer: np.ndarray, expected: np.ndarray) -> np.ndarray:
    return np.sort(answer)


@exercise("Exercise 1", precision=DECIMALS, expected=_average_speed_times, shape=(2,),
          reshape=True, align=_in_order)
def exercise_1(answer: Any) -> str:
    """The two times at which smoothstep moves at its average speed 1."""
    values = as_numbers(answer, 2)
    if values is None:
        return text("give two times (t_early, t_late), e.g. (0.1, 0.9).")
    early, late = np.sort(values)
    if close([early, late], [0.0, 1.0]) or close(early, 0.5):
        return text(
            "that is where the distance d(t) equals t; the speed is the slope d'(t) = 6t(1 - t), "
            "and the average speed is 1 (the whole path in the whole time): solve 6t(1 - t) = 1."
        )
    if close(early + late, 1.0):
        return text(
            "the two times lie symmetric about 0.5, right; now solve 6t^2 - 6t + 1 = 0 exactly."
        )
    return text("solve d'(t) = 6t(1 - t) = 1, a quadratic equation in t.")


def _cruise_and_distance() -> np.ndarray:
    profile = motion.constant_acceleration(T1, T2)
    return np.array([profile.v0, profile(ASKED_TIME)])


@exercise("Exercise 2", precision=DECIMALS, expected=_cruise_and_distance, shape=(2,),
          reshape=True)
def exercise_2(answer: Any) -> str:
    """Cruising speed and ``d(0.1)`` of ``constant_acceleration(0.2, 0.6)``."""
    values = as_numbers(answer, 2)
    if values is None:
        return text("give two numbers (v0, d), e.g. (1.5, 0.1).")
    v0, d = _cruise_and_distance()
    hints = []
    if not close(values[0], v0):
        if close(values[0], 1 / (1 + T2 - T1)):
            hints.append(text(
                "the area of the speed trapezoid is v0 (1 + t2 - t1) / 2 = 1: mind the 2"
            ))
        elif close(values[0], 1 / (T2 - T1)):
            hints.append(text(
                "the object also moves while it accelerates and brakes: the area of the whole "
                "trapezoid is 1, v0 = 2 / (1 + t2 - t1)"
            ))
        else:
            hints.append(text("v0 = 2 / (1 + t2 - t1)"))
    if not close(values[1], d):
        if close(values[1], v0 * ASKED_TIME) or close(values[1], values[0] * ASKED_TIME):
            hints.append(text(
                "at t = 0.1 the object is still accelerating (t < t1): the distance is the "
                "parabola v0 t^2 / (2 t1), not v0 t"
            ))
        else:
            hints.append(text("for t < t1 the distance is d(t) = v0 t^2 / (2 t1)"))
    return "; ".join(hints) + "."


@exercise("Exercise 3", precision=DECIMALS,
          expected=lambda: PATH_LENGTH * motion.smoothstep(ASKED), shape=(), reshape=True)
def exercise_3(answer: Any) -> str:
    """Distance along a path of length 12 at 40% of the time, smoothstep."""
    values = as_numbers(answer, 1)
    if values is None:
        return text("give one number: the distance along the path.")
    value = float(values[0])
    fraction = motion.smoothstep(ASKED)
    if close(value, PATH_LENGTH * ASKED):
        return text("that is constant speed; with smoothstep the distance is d(0.4) * L.")
    if close(value, fraction):
        return text("d(0.4) is the fraction of the path; multiply by the length L = 12.")
    return text("the arc length travelled at time t is d(t) * L with d(t) = -2t^3 + 3t^2.")
