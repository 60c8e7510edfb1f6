"""Self-checks for lesson 07, arc length and the arc-length table (syllabus section 6).

Each check takes the student's answer and shows ✓ or a hint::

    from splinekit.exercises import lesson07 as check
    check.exercise_3(80)
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..arclength import ArcLengthTable
from ..hermite import CatmullRom
from ..language import text
from ._core import Precision, as_numbers, exercise

__all__ = ["exercise_1", "exercise_2", "exercise_3", "DECIMALS", "DIGITS"]

#: The precision of exercises 1 and 2.
DECIMALS = Precision(decimals=3)
#: Exercise 3 asks for a number of steps: two significant digits.
DIGITS = Precision(digits=2)
close = DECIMALS.matches

#: The lesson's keys: a Catmull-Rom curve of 3 segments whose 8-step table
#: ends at 57.24, like the slide's example table.
KEYS = np.array([[0.0, 0.0], [-10.0, 9.0], [13.0, 8.0], [0.0, -6.0]])
#: Exercise 1: p(u) = (3u^2, 4u^2) has speed 10u and s(u) = 5u^2.
LINE_DIRECTION = np.array([3.0, 4.0])
#: Exercise 2: the distance looked up in the lesson's table.
LOOKUP_S = 20.0
#: Exercise 3: the table error with 8 steps, and the wanted reduction.
ERROR_FACTOR = 100.0
BASE_STEPS = 8


def lesson_table(steps: int = 8) -> ArcLengthTable:
    """The arc-length table printed in the lesson."""
    return ArcLengthTable(CatmullRom(KEYS), steps)


def _half() -> np.ndarray:
    """Exercise 1: s(0.5) and the u of half the length, for s(u) = 5 u^2."""
    speed = float(np.linalg.norm(2 * LINE_DIRECTION))  # |p'(u)| = 10 u
    length = speed / 2  # s(u) = 5 u^2, s(1) = 5
    return np.array([length * 0.25, np.sqrt(0.5)])


@exercise("Exercise 1", precision=DECIMALS, expected=_half, shape=(2,), reshape=True)
def exercise_1(answer: Any) -> str:
    """``s(0.5)`` and the parameter of half the length for ``p(u) = (3u^2, 4u^2)``."""
    values = as_numbers(answer, 2)
    if values is None:
        return text("give two numbers (s(0.5), u), e.g. (1.0, 0.5).")
    speed = float(np.linalg.norm(2 * LINE_DIRECTION))
    length = speed / 2
    s_half, u_half = _half()
    hints = []
    if not close(values[0], s_half):
        if close(values[0], length / 2):
            hints.append(text(
                "s(0.5) is not half the length: the speed |p'(u)| = 10u grows with u, so "
                "integrate it: s(u) = 5u^2"
            ))
        elif close(values[0], speed * 0.5):
            hints.append(text(
                "that is the speed |p'(0.5)|; the arc length is its integral from 0 to 0.5"
            ))
        else:
            hints.append(text("p'(u) = (6u, 8u), so |p'(u)| = 10u; integrate from 0 to 0.5"))
    if not close(values[1], u_half):
        if close(values[1], 0.5):
            hints.append(text(
                "half the parameter is not half the length here; solve s(u) = 5u^2 = L/2 with L "
                "= s(1)"
            ))
        else:
            hints.append(text("the length is L = s(1) = 5; solve 5u^2 = L / 2 for u"))
    return "; ".join(hints) + "."


def _lookup() -> tuple[ArcLengthTable, np.ndarray, int, int]:
    """Exercise 2 worked on the printed table: rows, segment, and the answer."""
    table = lesson_table()
    s = np.round(table.s, 2)  # the table as printed
    upper = int(np.searchsorted(s, LOOKUP_S, side="left"))
    lower = upper - 1
    weight = (LOOKUP_S - s[lower]) / (s[upper] - s[lower])
    segment = int(table.segment[upper])
    u_low = table.u[lower] if table.segment[lower] == segment else 0.0
    u = (1 - weight) * u_low + weight * table.u[upper]
    return table, np.array([segment, u]), lower, upper


@exercise("Exercise 2", precision=DECIMALS, expected=lambda: _lookup()[1], shape=(2,),
          reshape=True)
def exercise_2(answer: Any) -> str:
    """Segment and local ``u`` for the distance ``s = 20`` in the lesson's table."""
    values = as_numbers(answer, 2)
    if values is None:
        return text("give two numbers (segment, u), e.g. (0, 0.5).")
    table, (segment, u), lower, upper = _lookup()
    u_low = table.u[lower] if table.segment[lower] == segment else 0.0
    if close(values[1], segment + u):
        return text(
            "that is the global parameter t = segment + u; give the segment and the local u in "
            "[0, 1] separately."
        )
    if values[0] != np.round(values[0]):
        return text("the segment is a whole number, the index in the table's Segment column.")
    if values[0] != segment:
        return text(
            "find the first row whose arc length is at least {lookup_s}: the segment is the one "
            "in that row.",
            lookup_s=f"{LOOKUP_S:g}",
        )
    if close(values[1], table.u[upper]) or close(values[1], u_low):
        return text(
            "that is a row's u; interpolate between the two rows: w = (s - s_lower) / (s_upper - "
            "s_lower), u = (1 - w) u_lower + w u_upper."
        )
    if not 0 <= values[1] <= 1:
        return text("u is the local parameter on the segment, between 0 and 1.")
    return text(
        "the bracketing rows have s just below and just above {lookup_s}; then u = (1 - w) "
        "u_lower + w u_upper with w = (s - s_lower) / (s_upper - s_lower).",
        lookup_s=f"{LOOKUP_S:g}",
    )


@exercise("Exercise 3", precision=DIGITS, expected=BASE_STEPS * np.sqrt(ERROR_FACTOR),
          shape=(), reshape=True)
def exercise_3(answer: Any) -> str:
    """Steps per segment for a 100 times smaller table error."""
    values = as_numbers(answer, 1)
    if values is None:
        return text("give one number: the steps per segment.")
    steps = float(values[0])
    expected = BASE_STEPS * np.sqrt(ERROR_FACTOR)  # error ~ steps^-2
    if DIGITS.matches(steps, BASE_STEPS * ERROR_FACTOR):
        return text(
            "the error does not fall like 1/steps but like 1/steps^2 (halving the step divides "
            "it by 4)."
        )
    if steps < expected:
        return text(
            "too few: the error falls like steps^-2; by which factor must the steps grow for "
            "steps^-2 to shrink 100 times?"
        )
    return text("more than needed: the error falls like steps^-2, faster than you assumed.")
