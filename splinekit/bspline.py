"""Uniform cubic B-splines (syllabus section 4)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ._validation import _describe, as_finite_array, as_parameter, as_points
from .basis import M_S, blending
from .segments import PiecewisePolynomial, point_groups, segment_coefficients

__all__ = ["BSpline", "bspline_basis"]


def bspline_basis(i: int, t: Any, derivative: int = 0) -> np.ndarray:
    """The basis function ``B_i(t)`` of control point ``p_i``.

    ``B_i`` has four pieces: ``b_0`` on ``[i, i+1]``, ``b_1`` on ``[i-1, i]``,
    ``b_2`` on ``[i-2, i-1]`` and ``b_3`` on ``[i-3, i-2]`` (segment ``j``
    runs over ``[j, j+1]``). Glued together these pieces form ``B_i``; it is
    zero elsewhere, and every ``B_i`` is the same function shifted by ``i``.
    A uniform B-spline is ``sum_i B_i(t) p_i``. On a curve with finitely
    many segments only the pieces over existing segments count, so the
    points near the ends act on fewer than four segments (see
    :meth:`BSpline.segments_influenced`).

    Parameters
    ----------
    i : int
        Index of the control point.
    t : float or array_like
        Global parameters (any real number).
    derivative : int, default 0

    Returns
    -------
    ndarray of the shape of ``t``.
    """
    if isinstance(i, bool) or not isinstance(i, (int, np.integer)):
        raise TypeError(f"i must be an integer index, got {i!r}")
    if abs(i) > 2**53:  # beyond this, i - 3 is no longer exact in floating point
        raise ValueError(f"i must be a control point index of moderate size, got {_describe(i)}")
    values = as_finite_array(t, "t")
    shape = values.shape
    flat = values.reshape(-1)
    # on [i - j, i - j + 1] the point p_i is weighted by b_j, j = 3 - (t - (i - 3)) // 1
    position = flat - (i - 3)
    inside = (position >= 0) & (position < 4)
    piece = np.floor(np.clip(position, 0, 3)).astype(np.intp)
    local = np.where(inside, position - piece, 0.0)
    # t = i + 1 belongs to the right end of b_0 (value 0), matching the floor rule
    weights = blending(M_S, local, derivative)
    which = 3 - piece
    result = np.where(inside, weights[np.arange(flat.size), which], 0.0)
    return result.reshape(shape)


class BSpline(PiecewisePolynomial):
    """Uniform cubic B-spline.

    ``n + 1`` control points ``p_0..p_n`` give ``n - 2`` segments; segment
    ``i`` uses ``p_i..p_{i+3}`` with ``M_S`` and runs over ``t in [i, i+1]``,
    so the domain is ``[0, n - 2]`` and evaluation is the floor rule
    ``i = floor(t)``, ``t' = t - i``. The curve approximates its points and
    is C2 everywhere.

    Parameters
    ----------
    points : array_like, shape (n + 1, dim)
        Control points, at least 4.
    repeat_ends : bool, default False
        Repeat the first and the last point three times each (two extra
        copies at each end), so the curve starts at ``p_0`` and ends at
        ``p_n``. That adds four segments: the domain becomes ``[0, n + 2]``.
        The speed is zero at both ends of such a curve.
    """

    def __init__(self, points: Any, repeat_ends: bool = False):
        points = as_points(points, "points", min_count=4 if not repeat_ends else 2)
        if not isinstance(repeat_ends, (bool, np.bool_)):
            raise TypeError(f"repeat_ends must be True or False, got {repeat_ends!r}")
        self._build(points, bool(repeat_ends))

    def _build(self, points: np.ndarray, repeat_ends: bool = False) -> None:
        self._repeat_ends = repeat_ends
        control = self._control(points)
        groups = point_groups(control, 1)
        knots = np.arange(len(groups) + 1.0)
        super()._build(segment_coefficients(M_S, groups), knots, points)
        control.setflags(write=False)
        self._control_points = control

    def _control(self, points: np.ndarray) -> np.ndarray:
        return points[self._sources(len(points))]

    def _sources(self, count: int) -> np.ndarray:
        """For each control point the index of the given point it is a copy of."""
        index = np.arange(count)
        if self._repeat_ends:
            return np.r_[0, 0, index, count - 1, count - 1]
        return index

    def segments_influenced(self) -> list[list[int]]:
        """For each given point ``p_i``, the segments that change when it moves.

        Segment ``j`` is ``sum_k b_k(t') c_{j+k}`` over the control points
        ``c_j .. c_{j+3}`` (:attr:`control_points`), so ``p_i`` influences
        the segments whose group holds a copy of it. The slides: a point
        ``p_i`` with ``3 <= i <= n - 3`` (of ``p_0 .. p_n``) influences
        exactly four consecutive segments, ``i - 3 .. i`` (as ``b_3 .. b_0``).
        Near the ends some of those segments do not exist: ``p_0``
        influences one segment, ``p_1`` two, ``p_2`` three, and the same
        mirrored at the end (for a short curve, with fewer than 7 points,
        even the middle points reach fewer than four). With
        ``repeat_ends=True`` each end point stands three times at the start
        of the control points, so ``p_0`` influences segments 0, 1, 2,
        ``p_1 .. p_{n-1}`` four each, and ``p_n`` the last three.

        Returns
        -------
        list of lists of int
            Entry ``i`` lists the segment indices (increasing) for ``p_i``.
        """
        sources = self._sources(len(self.points))
        groups = np.lib.stride_tricks.sliding_window_view(sources, 4)  # (segments, 4)
        return [np.flatnonzero(np.any(groups == i, axis=1)).tolist()
                for i in range(len(self.points))]

    @property
    def repeat_ends(self) -> bool:
        return self._repeat_ends

    @property
    def control_points(self) -> np.ndarray:
        """The points the segments use: :attr:`points`, with the ends tripled
        when ``repeat_ends`` is set."""
        return self._control_points

    def basis_functions(self, t: Any, derivative: int = 0) -> np.ndarray:
        """``B_i(t)`` for every control point, shape ``(N, len(control_points))``,
        so that ``curve(t) == basis_functions(t) @ control_points``."""
        values = np.atleast_1d(as_parameter(t, self._domain, "t")).reshape(-1)
        columns = [bspline_basis(i, values, derivative) for i in range(len(self._control_points))]
        basis = np.stack(columns, axis=1)
        # the end of the domain belongs to the last segment (floor rule)
        end = values == self._domain[1]
        if np.any(end):
            last = self.segments - 1
            basis[end] = 0.0
            basis[np.ix_(end, np.arange(last, last + 4))] = blending(M_S, 1.0, derivative)
        return basis
