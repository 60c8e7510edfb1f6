"""Points for an answer on a graded exercise sheet, by the self-checks' own rule.

The exercise sheets in ``assignments/`` are graded by nbgrader; their hidden
tests end with :func:`score`, whose value nbgrader takes as the points of
the test cell. The rule is the one of the lessons' self-checks
(:mod:`splinekit.exercises`), so the grade and the ✓ never disagree:

- the answer the exercise's check accepts scores full points; any other
  answer (wrong, or right but with fewer decimals than asked) scores none;
- where an answer is made of separate results (a point and a tangent, a
  segment number and a local parameter), ``split`` credits each part on its
  own: each part the precision rule accepts earns its share of the points.

The precision rule for one part is the self-checks' own, entry by entry
(:func:`splinekit.exercises.accepted_entries`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from .exercises import accepted_entries

__all__ = ["score"]


def score(check: Callable[[Any], Any], answer: Any, points: float, *,
          exact: Any = None, split: int | None = None) -> float:
    """The points ``answer`` earns on the exercise of ``check``.

    Parameters
    ----------
    check : callable
        The exercise's self-check, e.g. ``splinekit.exercises.lesson05.exercise_1``.
    answer : object
        What the student gave.
    points : float
        The points of the exercise (positive).
    exact : array_like, optional
        The exact answer; needed with ``split`` (the check itself must
        accept it).
    split : int, optional
        The axis along which the answer falls into separately credited
        parts (0: rows, or the entries of a pair; 1: columns). None: all
        or nothing.

    Returns
    -------
    float
        ``points`` when the check accepts the answer; with ``split``,
        ``points * (parts accepted) / (parts)``; else 0.0. A plain float,
        which nbgrader reads as the points of the cell.
    """
    points = float(points)
    if not points > 0:
        raise ValueError(f"points must be positive, got {points}")
    if check(answer).ok:
        return points
    if split is None:
        return 0.0
    if exact is None:
        raise ValueError("split needs the exact answer (exact=...)")
    if not check(exact).ok:
        raise ValueError(f"exact={exact!r} is not accepted by {check.name}: not its answer")
    if check.precision is None:
        raise ValueError(f"{check.name} has no precision: it cannot be split into numbers")
    exact = np.asarray(exact, dtype=float)
    if not 0 <= split < exact.ndim:
        raise ValueError(
            f"split must be an axis of the answer (0 to {exact.ndim - 1}), got {split}")
    try:
        array = np.asarray(answer, dtype=float)
    except (TypeError, ValueError):
        return 0.0
    if array.size != exact.size or not np.all(np.isfinite(array)):
        return 0.0
    right = accepted_entries(array.reshape(exact.shape), exact, check.precision)
    parts = np.moveaxis(right, split, 0).reshape(exact.shape[split], -1).all(axis=1)
    return points * float(parts.sum()) / parts.size
