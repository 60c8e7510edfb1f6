"""Bézier curves: one curve of any degree, and piecewise cubic Bézier
splines (syllabus section 3)."""

from __future__ import annotations

from math import comb
from typing import Any

import numpy as np

from ._validation import (
    as_count,
    as_finite_array,
    as_parameter,
    as_points,
    as_real,
)
from .basis import M_B
from .curve import Curve
from .segments import CHUNK, PiecewisePolynomial, SharedEndCubics, horner, segment_coefficients

__all__ = ["Bezier", "BezierSpline", "bernstein", "bernstein_matrix"]


def bernstein_matrix(degree: int) -> np.ndarray:
    """Bernstein polynomials of ``degree`` in the power basis.

    Entry ``[i, k]`` is the coefficient of ``t^k`` in
    ``B_{i,n}(t) = C(n, i) t^i (1 - t)^(n - i)``, the lecture's convention
    (rows: control points, columns: powers); ``bernstein_matrix(3)`` is
    ``M_B``.
    """
    n = as_count(degree, "degree", minimum=0)
    matrix = np.zeros((n + 1, n + 1))
    for i in range(n + 1):
        for k in range(i, n + 1):
            matrix[i, k] = comb(n, i) * comb(n - i, k - i) * (-1) ** (k - i)
    return matrix


def bernstein(degree: int, t: Any) -> np.ndarray:
    """Values of the Bernstein polynomials ``B_{i,n}(t)``, i = 0..n.

    ``B_{i,n}(t) = C(n, i) t^i (1 - t)^(n - i)``: non-negative on [0, 1]
    and summing to one (partition of unity).

    Returns
    -------
    ndarray, shape (N, degree + 1), or (degree + 1,) for scalar ``t``
    """
    n = as_count(degree, "degree", minimum=0)
    values = as_finite_array(t, "t")
    scalar = values.ndim == 0
    values = np.atleast_1d(values).reshape(-1, 1)
    i = np.arange(n + 1)
    binomials = np.array([comb(n, k) for k in i], dtype=float)
    rows = binomials * values**i * (1.0 - values) ** (n - i)
    return rows[0] if scalar else rows


class Bezier(Curve):
    """A Bézier curve of degree ``n - 1`` through its end points, t in [0, 1].

    ``r(t) = sum_i B_{i,n-1}(t) p_i``. Up to degree 3 this is
    ``r(t) = P · M_B · u(t)``: one segment of the engine (the constructor
    returns a :class:`CubicBezier`, which is both a ``Bezier`` and a
    :class:`~splinekit.PiecewisePolynomial`). Higher degrees keep the
    Bernstein form, which stays accurate where the power basis would not
    (:meth:`_evaluate`). Derivatives come from the hodograph, the Bézier
    curve of the differences ``n (p_{i+1} - p_i)``.

    Parameters
    ----------
    points : array_like, shape (n, dim)
        Control points, n >= 2.
    """

    def __new__(cls, points: Any):
        return cls._checked(as_points(points, "points", min_count=2))

    def __init__(self, points: Any):
        """Everything is set up by ``__new__``, which chooses the class."""

    @classmethod
    def _checked(cls, points: np.ndarray) -> Bezier:
        """A curve from points already checked (a hodograph may have one point)."""
        curve = object.__new__(CubicBezier if len(points) <= POWER_BASIS_POINTS else Bezier)
        curve._build(points)
        return curve

    def _build(self, points: np.ndarray) -> None:
        self._freeze(points)
        self._domain = (0.0, 1.0)
        self._hodographs: dict[int, np.ndarray] = {0: self._points}

    def __reduce__(self):
        return (Bezier, (np.array(self._points),))

    @property
    def degree(self) -> int:
        return len(self._points) - 1

    def hodograph(self) -> Bezier:
        """The derivative curve ``r'(t)``: a Bézier curve of degree ``n - 1``
        with control points ``n (p_{i+1} - p_i)``."""
        if self.degree < 1:
            raise ValueError("a Bézier curve of degree 0 has no hodograph")
        return Bezier._checked(self._difference_points(1))

    def _difference_points(self, derivative: int) -> np.ndarray:
        points = self._hodographs.get(derivative)
        if points is None:
            previous = self._difference_points(derivative - 1)
            points = (len(previous) - 1) * np.diff(previous, axis=0)
            self._hodographs[derivative] = points
        return points

    def _evaluate(self, t: np.ndarray, derivative: int) -> np.ndarray:
        """The Bernstein form, by the engine's Horner on a ratio.

        ``sum_i C(n,i) p_i t^i (1-t)^(n-i) = (1-t)^n sum_i C(n,i) p_i x^i``
        with ``x = t / (1 - t)`` for ``t <= 1/2``, and mirrored (``x = (1 -
        t) / t``, factor ``t^n``) above: ``x`` stays in ``[0, 1]`` and every
        term keeps the sign of its control point's coordinate, so the sum
        does not cancel as the power basis does (the algorithm of Schumaker
        and Volk). Derivatives: the same on the hodograph's points.
        """
        if derivative > self.degree:
            return np.zeros((t.size, self.dim))
        control = self._difference_points(derivative)
        n = len(control) - 1
        binomials = np.array([comb(n, i) for i in range(n + 1)], dtype=float)
        weighted = binomials[:, None] * control
        out = np.empty((self.dim, t.size))
        for start in range(0, t.size, CHUNK):
            chunk = t[start : start + CHUNK]
            lower = chunk <= 0.5
            for half, mirrored in ((lower, False), (~lower, True)):
                where = np.flatnonzero(half)
                if not where.size:
                    continue
                whole = where.size == chunk.size
                near = chunk if whole else chunk[where]
                if mirrored:  # t > 1/2: powers of (1 - t) / t, highest for p_0
                    far, near = near, 1.0 - near
                    terms = weighted
                else:  # t <= 1/2: powers of t / (1 - t), highest for p_n
                    far = 1.0 - near
                    terms = weighted[::-1]
                ratio = near / far
                factor = far**n
                value = np.empty(where.size)
                for j in range(self.dim):
                    horner(ratio, terms[:, j], value)
                    value *= factor
                    if whole:
                        out[j, start : start + chunk.size] = value
                    else:
                        out[j, start + where] = value
        return out.T

    def de_casteljau(self, t: float) -> list[np.ndarray]:
        """All levels of de Casteljau's algorithm at one parameter ``t``.

        Level 0 holds the control points; level ``j + 1`` the points
        ``(1 - t) q_i + t q_{i+1}`` of level ``j``; the last level is the
        single curve point ``r(t)``. These are the skeleton lines of the
        construction figure.
        """
        return self._de_casteljau(float(as_parameter(as_real(t, "t"), self._domain, "t")))

    def _de_casteljau(self, value: float) -> list[np.ndarray]:
        """:meth:`de_casteljau` at a checked ``t`` in ``[0, 1]``."""
        levels = [self._points.copy()]
        while len(levels[-1]) > 1:
            q = levels[-1]
            levels.append((1.0 - value) * q[:-1] + value * q[1:])
        return levels

    def split(self, t: float) -> tuple[Bezier, Bezier]:
        """The two Bézier curves of the same degree covering ``[0, t]`` and
        ``[t, 1]``, read off the de Casteljau skeleton."""
        levels = self.de_casteljau(t)
        left = np.array([level[0] for level in levels])
        right = np.array([level[-1] for level in reversed(levels)])
        return Bezier(left), Bezier(right)


#: Up to this many control points (degree 3) a Bézier curve is evaluated in
#: the power basis by the engine; beyond, in the Bernstein form.
POWER_BASIS_POINTS = 4


class CubicBezier(PiecewisePolynomial, Bezier):
    """A Bézier curve of degree <= 3 as one segment of the engine:
    coefficients ``M_B.T @ P`` (``bernstein_matrix(degree)`` for lower
    degrees) on the knots ``[0, 1]``. What ``Bezier(points)`` returns for
    two to four points; hodographs of one go down to a single point."""

    def __init__(self, points: Any):
        """Everything is set up by ``Bezier.__new__``."""

    def _build(self, points: np.ndarray) -> None:
        coefficients = segment_coefficients(bernstein_matrix(len(points) - 1), points[None])
        PiecewisePolynomial._build(self, coefficients, np.array([0.0, 1.0]), points)
        self._hodographs = {0: self._points}


class BezierSpline(SharedEndCubics):
    """Piecewise cubic Bézier curve: 3k + 1 points, k segments on ``[0, k]``.

    Segment ``i`` uses ``p_{3i} .. p_{3i+3}`` with ``M_B``; neighbours share
    their end point. The curve is C1 at a joint only where the handles
    ``p_{3i-1}, p_{3i}, p_{3i+1}`` are collinear and equally long.
    """

    matrix = M_B

    def piece(self, i: int) -> Bezier:
        """Segment ``i`` as a :class:`Bezier` curve on its own."""
        i = as_count(i, "i", minimum=0)
        if i >= self.segments:
            raise ValueError(f"i must be in 0..{self.segments - 1}, got {i}")
        return Bezier(self._points[3 * i : 3 * i + 4])
