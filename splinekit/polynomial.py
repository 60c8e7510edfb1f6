"""Polynomial interpolation: one polynomial through all points, or cubics
through groups of four (syllabus section 2)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ._validation import as_increasing, as_points
from .basis import M_I, interpolation_matrix
from .curve import Curve
from .segments import SharedEndCubics

__all__ = ["PolynomialCurve", "PiecewiseCubic"]


class PolynomialCurve(Curve):
    """The interpolating polynomial of degree ``n - 1`` through ``n`` points.

    ``r(t_k) = p_k`` for parameters ``t_k`` (default: uniform on ``[0, 1]``,
    the lecture's ``t_k = k / (n - 1)``). For four points this is the curve
    ``r(t) = P · M_I · u(t)``; :attr:`coefficients` gives that power-basis
    route (``C = P · A^-1``). Evaluation itself uses the barycentric form,
    which stays accurate for the degrees a lesson shows, and derivatives the
    Newton form; neither solves a Vandermonde system.

    Parameters
    ----------
    points : array_like, shape (n, dim)
        The points to interpolate, n >= 2.
    times : array_like, shape (n,), optional
        Strictly increasing parameters ``t_k``; the domain is
        ``[t_0, t_{n-1}]``.
    """

    def __init__(self, points: Any, times: Any = None):
        points = as_points(points, "points", min_count=2)
        if times is None:
            self._build(points)
            return
        self._build(points, as_increasing(times, "times", count=len(points)))

    def _build(self, points: np.ndarray, times: np.ndarray | None = None) -> None:
        n = len(points)
        if times is None:
            times = np.linspace(0.0, 1.0, n)
        self._freeze(points)
        self._times = np.array(times, dtype=float)
        self._times.setflags(write=False)
        self._domain = (float(times[0]), float(times[-1]))
        # barycentric weights w_k = 1 / prod_{j != k} (t_k - t_j), rescaled
        differences = times[:, None] - times[None, :]
        np.fill_diagonal(differences, 1.0)
        scale = 4.0 / (times[-1] - times[0])
        # for hundreds of points these tables overflow; evaluation then
        # reports it (see _evaluate) instead of returning NaN
        with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
            weights = 1.0 / np.prod(differences * scale, axis=1)
            self._weights = weights / np.max(np.abs(weights))
            # Newton divided differences, one column per coordinate
            table = points.copy()
            newton = [table[0].copy()]
            for level in range(1, n):
                table = (table[1:] - table[:-1]) / (times[level:] - times[: n - level])[:, None]
                newton.append(table[0].copy())
        self._newton = np.array(newton)

    @property
    def times(self) -> np.ndarray:
        """The interpolation parameters ``t_k``."""
        return self._times

    @property
    def degree(self) -> int:
        return len(self._points) - 1

    @property
    def coefficients(self) -> np.ndarray:
        """Power-basis coefficients ``c_0 .. c_{n-1}`` as rows, shape ``(n, dim)``.

        Solves ``C · A = P`` with ``A`` the matrix whose column ``k`` is
        ``u(t_k)``: for four uniform points ``A^-1 = M_I``. This is the
        lecture's route and costs O(n^3); its conditioning grows quickly
        with the degree.
        """
        return interpolation_matrix(self._times).T @ self._points

    def _evaluate(self, t: np.ndarray, derivative: int) -> np.ndarray:
        method = self._barycentric if derivative == 0 else self._newton_derivative
        # chunks bound the (points x nodes) temporaries
        with np.errstate(over="ignore", divide="ignore", invalid="ignore"):
            parts = [method(t[i : i + 16384], derivative) for i in range(0, t.size, 16384)]
        result = np.concatenate(parts) if parts else np.empty((0, self.dim))
        bad = ~np.isfinite(result).all(axis=1)
        if np.any(bad):
            raise ValueError(
                f"points: {len(self._points)} points are too many for one polynomial of "
                f"degree {self.degree}; floating point overflows or cancels completely at "
                f"t = {t[bad][0]:g}"
                + (f" (derivative {derivative})" if derivative else "")
                + "; use fewer points or a piecewise curve"
            )
        return result

    def _barycentric(self, t: np.ndarray, derivative: int = 0) -> np.ndarray:
        nodes = self._times
        # differences relative to the domain length (the barycentric quotient
        # does not change under a common scale); closer than 1e-150 to a node
        # w_k / (t - t_k) could overflow to inf and give inf / inf = NaN, and
        # the value there is p_k to far below rounding
        difference = (t[:, None] - nodes[None, :]) * (1.0 / (nodes[-1] - nodes[0]))
        exact = np.abs(difference) <= 1e-150
        difference[exact] = 1.0
        terms = self._weights[None, :] / difference
        # at a node the row becomes one-hot, so the value is exactly p_k (and
        # the other terms cannot cancel the denominator to 0 / 0)
        hit = exact.any(axis=1)
        terms[hit] = exact[hit]
        return (terms @ self._points) / terms.sum(axis=1)[:, None]

    def _newton_derivative(self, t: np.ndarray, derivative: int) -> np.ndarray:
        # p_k = a_k + (t - t_k) p_{k+1};  p_k^(j) = j p_{k+1}^(j-1) + (t - t_k) p_{k+1}^(j)
        n = len(self._points)
        if derivative >= n:
            return np.zeros((t.size, self.dim))
        levels = np.zeros((derivative + 1, t.size, self.dim))
        levels[0] = self._newton[n - 1]
        for k in range(n - 2, -1, -1):
            shift = (t - self._times[k])[:, None]
            for j in range(derivative, 0, -1):
                levels[j] = j * levels[j - 1] + shift * levels[j]
            levels[0] = self._newton[k] + shift * levels[0]
        return levels[derivative]


class PiecewiseCubic(SharedEndCubics):
    """Interpolating cubics through groups of four points sharing their ends.

    Points ``p0..p3, p3..p6, p6..p9, ...`` (3k + 1 points) give ``k``
    segments, each ``r_i(t') = P_i · M_I · u(t')``; segment ``i`` runs over
    ``t in [i, i+1]`` and passes through its four points at
    ``t' = 0, 1/3, 2/3, 1``. Local control, but only C0 at the joints.
    """

    matrix = M_I
