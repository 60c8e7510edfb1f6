"""Self-checks for the lessons' exercises: ``from splinekit.exercises import lesson04``.

Each ``lessonNN`` module holds one check function per exercise; calling it
with your answer shows ✓ or a hint, never a stack trace.

Numbers are checked by one rule (:data:`RULE`): each numeric exercise asks
for a precision, ``k`` decimals or ``k`` significant digits, shown by its
check as ``check.exercise_1.precision`` (``str()`` of it is the phrase,
e.g. ``"3 decimals"``), and the exact value rounded or cut to the precision
asked for passes, and so does any answer no further from the exact value
than half a unit of the last digit asked for. An answer that is right but
rounded to fewer decimals gets "right, but give 3 decimals"; any other
answer gets a hint. The checks answer in splinekit's language
(:mod:`splinekit.language`; :func:`rule` is the rule in that language).

The rule itself is public, for grading with exactly the same test:
:func:`accepts` (the whole answer) and :func:`accepted_entries` (one
boolean per entry of a vector or matrix, for partial credit)::

    from splinekit.exercises import Precision, accepts, accepted_entries
    accepts(0.128, 0.12867, Precision(decimals=3))          # True: cut
    accepted_entries([0.297, 0.444], [0.2963, 0.4444], 3)   # [False, True]
"""

from ._core import (
    RULE,
    Precision,
    Result,
    accepted_entries,
    accepts,
    close,
    exercise,
    report,
    rule,
    shown_name,
)

__all__ = ["RULE", "Precision", "Result", "accepted_entries", "accepts", "close", "exercise",
           "report", "rule", "shown_name"]
