"""The natural cubic spline: the draftsman's wooden spline held by ducks
(syllabus section 5)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ._validation import as_knots, as_points
from .hermite import hermite_segments
from .segments import PiecewisePolynomial

__all__ = ["NaturalSpline", "natural_tangents"]


def natural_tangents(points: np.ndarray, knots: np.ndarray) -> np.ndarray:
    """Tangents ``m_i`` of the C2 interpolating cubic with ``r'' = 0`` at the ends.

    C2 at every interior key gives, with ``h_i = t_{i+1} - t_i``,
    ``m_{i-1}/h_{i-1} + 2 (1/h_{i-1} + 1/h_i) m_i + m_{i+1}/h_i
    = 3 ((p_i - p_{i-1})/h_{i-1}^2 + (p_{i+1} - p_i)/h_i^2)``
    and the natural ends ``2 m_0 + m_1 = 3 (p_1 - p_0)/h_0`` (mirrored at
    the other end). The system is tridiagonal and diagonally dominant; it is
    solved by the Thomas algorithm (forward sweep, back substitution), one
    step per key for all coordinates at once.
    """
    inverse = 1.0 / np.diff(knots)
    quotient = np.diff(points, axis=0) * (inverse**2)[:, None]
    n = len(points)
    lower = np.zeros(n)
    upper = np.zeros(n)
    lower[1:] = inverse
    upper[:-1] = inverse
    diagonal = np.zeros(n)
    diagonal[:-1] += 2 * inverse
    diagonal[1:] += 2 * inverse
    rhs = np.zeros_like(points)
    rhs[:-1] += 3 * quotient
    rhs[1:] += 3 * quotient
    # Thomas algorithm
    c = np.zeros(n)
    d = np.zeros_like(points)
    c[0] = upper[0] / diagonal[0]
    d[0] = rhs[0] / diagonal[0]
    for i in range(1, n):
        denominator = diagonal[i] - lower[i] * c[i - 1]
        c[i] = upper[i] / denominator
        d[i] = (rhs[i] - lower[i] * d[i - 1]) / denominator
    tangents = np.empty_like(points)
    tangents[-1] = d[-1]
    for i in range(n - 2, -1, -1):
        tangents[i] = d[i] - c[i] * tangents[i + 1]
    return tangents


class NaturalSpline(PiecewisePolynomial):
    """Interpolating C2 cubic spline with natural ends (``r'' = 0`` there).

    ``n + 1`` points give ``n`` cubic segments on ``[0, n]`` with
    ``r(i) = p_i`` (or ``r(times[i]) = p_i``): the shape a thin elastic strip
    takes between its weights. Unlike Catmull-Rom, moving one point moves
    the whole curve (a little): the tangents solve one global system.

    Parameters
    ----------
    points : array_like, shape (n + 1, dim)
        Points to interpolate, at least 2.
    times : array_like, optional
        Strictly increasing parameters of the points.
    """

    def __init__(self, points: Any, times: Any = None):
        points = as_points(points, "points", min_count=2)
        self._build(points, as_knots(times, len(points)))

    def _build(self, points: np.ndarray, times: np.ndarray | None = None) -> None:
        knots = np.arange(float(len(points))) if times is None else times
        tangents = natural_tangents(points, knots)
        tangents.setflags(write=False)
        self._tangents = tangents
        super()._build(hermite_segments(points, tangents, tangents, knots), knots, points)

    @property
    def tangents(self) -> np.ndarray:
        """The tangent ``dr/dt`` at each point, the solution of the C2
        system, shape ``(n, dim)`` (read-only)."""
        return self._tangents
