"""Self-checks for lesson 08, motion (distance-time) curves (syllabus sections 6-7).

Each check takes the student's answer and shows ✓ or a hint::

    from splinekit.exercises import lesson08 as check
    check.exercise_3(4.2)
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .. import motion
from ._core import as_numbers, close, exercise

__all__ = ["exercise_1", "exercise_2", "exercise_3"]

#: Exercise 2: the constant-acceleration phases and the time asked about.
T1, T2, ASKED_TIME = 0.2, 0.6, 0.1
#: Exercise 3: the path length and the time asked about.
PATH_LENGTH, ASKED = 12.0, 0.4




@exercise("Exercise 1")
def exercise_1(answer: Any) -> tuple[bool, str]:
    """The two times at which smoothstep moves at its average speed 1."""
    values = as_numbers(answer, 2)
    if values is None:
        return False, "give two times (t_early, t_late), e.g. (0.1, 0.9)."
    early, late = np.sort(values)
    root = np.sqrt(1.0 / 3.0)  # 6t(1 - t) = 1  <=>  t = (1 -+ sqrt(1/3)) / 2
    expected = np.array([(1 - root) / 2, (1 + root) / 2])
    if close([early, late], expected, atol=1e-3, rtol=0):
        return True, ""
    if close([early, late], [0.0, 1.0], atol=1e-3, rtol=0) or close(early, 0.5, atol=1e-3,
                                                                     rtol=0):
        return False, (
            "that is where the distance d(t) equals t; the speed is the slope "
            "d'(t) = 6t(1 - t), and the average speed is 1 (the whole path in the whole "
            "time): solve 6t(1 - t) = 1."
        )
    if close(early + late, 1.0, atol=1e-3, rtol=0):
        return False, (
            "the two times lie symmetric about 0.5, right; now solve 6t^2 - 6t + 1 = 0 exactly."
        )
    return False, "solve d'(t) = 6t(1 - t) = 1, a quadratic equation in t."


@exercise("Exercise 2")
def exercise_2(answer: Any) -> tuple[bool, str]:
    """Cruising speed and ``d(0.1)`` of ``constant_acceleration(0.2, 0.6)``."""
    values = as_numbers(answer, 2)
    if values is None:
        return False, "give two numbers (v0, d), e.g. (1.5, 0.1)."
    profile = motion.constant_acceleration(T1, T2)
    v0 = profile.v0
    d = profile(ASKED_TIME)
    v_ok = close(values[0], v0, atol=1e-3, rtol=0)
    d_ok = close(values[1], d, atol=1e-4, rtol=0)
    if v_ok and d_ok:
        return True, ""
    hints = []
    if not v_ok:
        if close(values[0], 1 / (1 + T2 - T1), atol=1e-3, rtol=0):
            hints.append("the area of the speed trapezoid is v0 (1 + t2 - t1) / 2 = 1: mind the 2")
        elif close(values[0], 1 / (T2 - T1), atol=1e-3, rtol=0):
            hints.append(
                "the object also moves while it accelerates and brakes: the area of the whole "
                "trapezoid is 1, v0 = 2 / (1 + t2 - t1)"
            )
        else:
            hints.append("v0 = 2 / (1 + t2 - t1)")
    if not d_ok:
        if close(values[1], v0 * ASKED_TIME, atol=1e-4, rtol=0) or close(
            values[1], values[0] * ASKED_TIME, atol=1e-4, rtol=0
        ):
            hints.append(
                "at t = 0.1 the object is still accelerating (t < t1): the distance is the "
                "parabola v0 t^2 / (2 t1), not v0 t"
            )
        else:
            hints.append("for t < t1 the distance is d(t) = v0 t^2 / (2 t1)")
    return False, "; ".join(hints) + "."


@exercise("Exercise 3")
def exercise_3(answer: Any) -> tuple[bool, str]:
    """Distance along a path of length 12 at 40% of the time, smoothstep."""
    values = as_numbers(answer, 1)
    if values is None:
        return False, "give one number: the distance along the path."
    value = float(values[0])
    fraction = motion.smoothstep(ASKED)
    expected = PATH_LENGTH * fraction
    if close(value, expected, atol=1e-3, rtol=0):
        return True, ""
    if close(value, PATH_LENGTH * ASKED, atol=1e-3, rtol=0):
        return False, "that is constant speed; with smoothstep the distance is d(0.4) * L."
    if close(value, fraction, atol=1e-4, rtol=0):
        return False, "d(0.4) is the fraction of the path; multiply by the length L = 12."
    return False, "the arc length travelled at time t is d(t) * L with d(t) = -2t^3 + 3t^2."
