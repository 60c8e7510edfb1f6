"""Linear interpolation: straight segments between the keys (syllabus section 1)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ._validation import as_knots, as_points
from .segments import PiecewisePolynomial

__all__ = ["LinearSpline"]


class LinearSpline(PiecewisePolynomial):
    """Straight segments between the keys: ``r_i(t') = p_i + t' (p_{i+1} - p_i)``.

    The degree-1 member of the engine's family (coefficients of order 2):
    interpolating, C0, with a jump in velocity at every interior key. ``n``
    points run on ``[0, n - 1]`` or on ``[times[0], times[-1]]``.
    """

    def __init__(self, points: Any, times: Any = None):
        points = as_points(points, "points", min_count=2)
        self._build(points, as_knots(times, len(points)))

    def _build(self, points: np.ndarray, times: np.ndarray | None = None) -> None:
        knots = np.arange(float(len(points))) if times is None else times
        coefficients = np.stack([points[:-1], np.diff(points, axis=0)], axis=1)
        super()._build(coefficients, knots, points)
