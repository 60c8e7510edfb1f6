"""Self-checks for the lessons' exercises: ``from splinekit.exercises import lesson04``.

Each ``lessonNN`` module holds one check function per exercise; calling it
with your answer shows ✓ or a hint, never a stack trace.

Numbers are checked by one rule (:class:`Precision`): each numeric exercise
asks for a precision, ``k`` decimals or ``k`` significant digits, shown by
its check as ``check.exercise_1.precision`` (``str()`` of it is the phrase,
e.g. ``"3 decimals"``). An answer right to that precision passes; one that
is right but rounded to fewer decimals gets "right, but give 3 decimals";
any other answer gets a hint.
"""

from ._core import Precision, Result, close, exercise, report

__all__ = ["Precision", "Result", "close", "exercise", "report"]
