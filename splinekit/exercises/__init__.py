"""Self-checks for the lessons' exercises: ``from splinekit.exercises import lesson04``.

Each ``lessonNN`` module holds one check function per exercise; calling it
with your answer shows ✓ or a hint, never a stack trace.
"""

from ._core import Result, close, exercise, report

__all__ = ["Result", "close", "exercise", "report"]
