"""One evaluation engine for every polynomial piece of the lecture.

Each segment ``i`` is stored once as power-basis coefficients
``C_i = P_i · M`` (in code, with points as rows: ``M.T @ P_i``, shape
``(4, dim)``), so ``r_i(t') = sum_k c_{i,k} t'^k``. Evaluating at a global
parameter ``t``:

1. segment ``i = floor(t - t_0)`` for the lecture's knots ``t_i = i``
   (binary search for any other knots); the last segment owns the end point,
2. local parameter ``t' = (t - t_i) / h_i`` in ``[0, 1]``,
3. Horner's rule, :func:`horner`: the only place in the library where a
   polynomial is evaluated from its coefficients.

Derivatives use the same table: the ``d``-th derivative of ``sum c_k t'^k``
has coefficients ``k!/(k-d)! c_k`` (:func:`derivative_coefficients`),
divided by ``h_i^d`` for the global parameter.

Three ways through the engine, one Horner:

- parameters in any order: the coefficients of each point's segment are
  gathered (``np.take``) inside Horner's loop, in cache-sized chunks;
- runs of sorted parameters (what ``np.linspace`` gives) lying in one
  segment: Horner with that segment's coefficients as scalars, no gather;
- a uniform grid of ``n`` local parameters in every segment (what figures
  draw, :meth:`~splinekit.Curve.on_grid`): per coordinate one product
  ``C (segments, order) @ U (order, n)``, the lecture's ``C · u(t)``.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np

from ._validation import (
    as_derivative,
    as_finite_array,
    as_increasing,
    as_parameter,
    as_points,
    check_three_k_plus_one,
)
from .basis import _derivative_factors
from .curve import Curve

__all__ = [
    "PiecewisePolynomial",
    "SharedEndCubics",
    "derivative_coefficients",
    "horner",
    "point_groups",
    "segment_coefficients",
]

# Points per chunk: small enough that the temporaries of one chunk stay in
# the L2 cache, large enough that numpy's per-call overhead is amortised.
CHUNK = 16384
# A sorted chunk is evaluated run by run (scalar coefficients) when its runs
# hold at least this many points on average; shorter runs are gathered.
MIN_RUN = 512
# Entries (segments x order x samples) of one block of the grid path's product.
GRID_BLOCK = 1 << 17
# Buckets per segment for locating parameters among non-uniform knots, and
# the most steps up the knots one bucket may need before binary search wins.
BUCKETS_PER_SEGMENT = 4
MAX_BUCKETS = 1 << 16
MAX_BUCKET_STEPS = 4


def horner(x: Any, terms: Iterable[Any], out: np.ndarray) -> np.ndarray:
    """Horner's rule: ``out = (((c_n x + c_{n-1}) x + ...) x + c_0``.

    Parameters
    ----------
    x : ndarray or float
        The variable; broadcasts against ``out``.
    terms : iterable
        The coefficients from the highest power down to ``c_0``: scalars or
        arrays broadcasting against ``out``. They are taken one at a time, so
        a generator may gather each one into the same buffer just before it
        is used; a term that *is* ``out`` (the highest, gathered into it)
        is not copied.
    out : ndarray
        Where the value accumulates (also returned).
    """
    terms = iter(terms)
    first = next(terms)
    if first is not out:
        out[...] = first
    for term in terms:
        out *= x
        out += term
    return out


def derivative_coefficients(coefficients: np.ndarray, derivative: int) -> np.ndarray:
    """Coefficients of the ``derivative``-th derivative in the local parameter.

    ``d^d/dt'^d sum_k c_k t'^k = sum_{k>=d} k!/(k-d)! c_k t'^(k-d)``.

    Parameters
    ----------
    coefficients : ndarray, shape (segments, order, dim)
    derivative : int, >= 0

    Returns
    -------
    ndarray, shape (segments, max(order - derivative, 1), dim)
        All zero (one power) when the derivative exceeds the degree.
    """
    segments, order, dim = coefficients.shape
    if derivative == 0:
        return coefficients
    if derivative >= order:
        return np.zeros((segments, 1, dim))
    factors = _derivative_factors(order - 1, derivative)[derivative:]
    return coefficients[:, derivative:] * factors[None, :, None]


def point_groups(points: np.ndarray, step: int) -> np.ndarray:
    """Groups of four consecutive points, a new group every ``step`` points:
    ``step=1`` for the sliding groups of B-splines and Catmull-Rom, ``step=3``
    for groups that share their end points; shape ``(groups, 4, dim)``."""
    windows = np.lib.stride_tricks.sliding_window_view(points, 4, axis=0)
    return np.ascontiguousarray(windows[::step].transpose(0, 2, 1))


def segment_coefficients(M: Any, groups: np.ndarray) -> np.ndarray:
    """Power-basis coefficients ``M.T @ G_i`` of every geometry group.

    Parameters
    ----------
    M : array_like, shape (4, 4)
        Basis matrix in the lecture's convention (rows: geometry, columns:
        powers).
    groups : ndarray, shape (segments, 4, dim)
        The geometry of each segment (points, or points and tangents).

    Returns
    -------
    ndarray, shape (segments, 4, dim)
        ``coefficients[i, k]`` is the vector multiplying ``t'^k``.
    """
    return np.einsum("jk,sjd->skd", np.asarray(M, dtype=float), groups)


class PiecewisePolynomial(Curve):
    """A curve made of polynomial segments in the power basis.

    Parameters
    ----------
    coefficients : array_like, shape (segments, order, dim)
        ``coefficients[i, k]`` multiplies ``t'^k`` on segment ``i``.
    knots : array_like, shape (segments + 1,)
        Strictly increasing parameters of the joints, ends included.
    points : array_like, optional
        The control points the segments were built from (kept for
        :attr:`points`); defaults to the segment start points.
    """

    def __init__(self, coefficients: Any, knots: Any, points: Any = None):
        coefficients = as_finite_array(coefficients, "coefficients")
        if coefficients.ndim != 3 or coefficients.shape[0] < 1:
            raise ValueError(
                "coefficients must have shape (segments, order, dim), got "
                f"{coefficients.shape}"
            )
        if 0 in coefficients.shape:
            raise ValueError(
                "coefficients must have shape (segments, order, dim) with at least one "
                f"segment, one power and one coordinate, got {coefficients.shape}"
            )
        knots = as_increasing(knots, "knots", count=coefficients.shape[0] + 1)
        if points is not None:
            points = as_finite_array(points, "points")
        self._build(coefficients, knots, points)

    # -- construction -----------------------------------------------------
    def _build(
        self, coefficients: np.ndarray, knots: np.ndarray, points: np.ndarray | None = None
    ) -> None:
        """Store the segments (read-only) and derive what evaluation needs;
        the arguments are checked already."""
        coefficients = np.array(coefficients, dtype=float)
        coefficients.setflags(write=False)
        knots = np.array(knots, dtype=float)
        knots.setflags(write=False)
        self._coefficients = coefficients
        self._knots = knots
        self._domain = (float(knots[0]), float(knots[-1]))
        self._widths = np.diff(knots)
        self._widths.setflags(write=False)
        # The floor rule is exact for unit widths from an integer start (the
        # lecture's t_i = i): t - t_0 is then computed without rounding. Other
        # knots are found through buckets (below), so t = t_i lands in segment i.
        self._uniform = bool(np.all(self._widths == 1.0) and float(knots[0]).is_integer())
        self._tables: dict[tuple[int, bool], np.ndarray] = {}
        if not self._uniform:
            self._set_buckets()
        if points is None:
            points = np.vstack([coefficients[:, 0], coefficients[-1].sum(axis=0)])
        self._freeze(points)

    def with_knots(self, knots: Any) -> PiecewisePolynomial:
        """The same segments on other knots (each segment keeps its shape;
        the curve runs through it at another pace)."""
        knots = as_increasing(knots, "knots", count=self.segments + 1)
        return PiecewisePolynomial._checked(self._coefficients, knots, self._points)

    # -- what the lecture talks about -------------------------------------
    @property
    def coefficients(self) -> np.ndarray:
        """Power-basis coefficients, shape ``(segments, order, dim)``."""
        return self._coefficients

    @property
    def knots(self) -> np.ndarray:
        """Parameters of the joints, ends included, shape ``(segments + 1,)``."""
        return self._knots

    @property
    def widths(self) -> np.ndarray:
        """Parameter length ``h_i = t_{i+1} - t_i`` of every segment."""
        return self._widths

    @property
    def segments(self) -> int:
        """Number of polynomial pieces."""
        return self._coefficients.shape[0]

    @property
    def dim(self) -> int:
        return self._coefficients.shape[2]

    def locate(self, t: Any) -> tuple[np.ndarray, np.ndarray]:
        """Segment index and local parameter of global parameters ``t``.

        For uniform knots this is the lecture's floor rule,
        ``i = floor(t)``, ``t' = t - i``; the last segment owns the end point.
        """
        values = as_parameter(t, self._domain, "t")
        shape = values.shape
        index, local = self._locate(np.asarray(values, dtype=float).reshape(-1))
        return index.reshape(shape), local.reshape(shape)

    def _set_buckets(self) -> None:
        """Equal buckets over the domain, each knowing the first segment a
        parameter in it can lie on, so that a segment is found by one
        multiplication and a step or two up the knots (not a binary search
        per parameter)."""
        knots, count = self._knots, self.segments
        start, span = knots[0], knots[-1] - knots[0]
        buckets = min(max(BUCKETS_PER_SEGMENT * count, 64), MAX_BUCKETS)
        edges = start + np.arange(buckets + 1) * (span / buckets)
        # the bucket number of t is rounded: look a little below and above
        margin = 8 * np.finfo(float).eps * (abs(start) + span)
        first = np.searchsorted(knots, edges[:-1] - margin, side="right") - 1
        last = np.searchsorted(knots, edges[1:] + margin, side="right") - 1
        first = np.clip(first, 0, count - 1)
        self._bucket_scale = buckets / span
        self._bucket_first = first
        self._bucket_steps = int((np.clip(last, 0, count - 1) - first).max())

    def _locate(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        last = self.segments - 1
        if self._uniform:
            x = t - self._knots[0]
            # x >= 0 after the domain check, so truncation is the floor
            index = x.astype(np.intp)
            np.minimum(index, last, out=index)
            return index, x - index
        if self._bucket_steps > MAX_BUCKET_STEPS:  # knots crowded into one bucket
            index = np.searchsorted(self._knots, t, side="right") - 1
            np.clip(index, 0, last, out=index)
        else:
            bucket = ((t - self._knots[0]) * self._bucket_scale).astype(np.intp)
            index = np.take(self._bucket_first, bucket, mode="clip")
            for _ in range(self._bucket_steps):  # t_i <= t: segment i or later
                index += t >= np.take(self._knots, index + 1, mode="clip")
            np.minimum(index, last, out=index)
        local = (t - np.take(self._knots, index)) / np.take(self._widths, index)
        return index, local

    def evaluate_segment(self, segment: Any, local: Any, derivative: int = 0) -> np.ndarray:
        """Evaluate segment(s) ``segment`` at local parameter(s) in ``[0, 1]``.

        The derivative is taken with respect to the global parameter.
        """
        derivative = as_derivative(derivative)
        index = np.asarray(segment)
        if not np.issubdtype(index.dtype, np.integer):
            raise TypeError(f"segment must be an integer index, got {segment!r}")
        outside = (index < 0) | (index >= self.segments)
        if np.any(outside):
            raise ValueError(
                f"segment must be in 0..{self.segments - 1}, got {int(index[outside].flat[0])}"
            )
        local_values = as_finite_array(local, "local")
        if local_values.size and (local_values.min() < 0 or local_values.max() > 1):
            raise ValueError("local must lie in [0, 1]")
        try:
            index, local_values = np.broadcast_arrays(index, local_values)
        except ValueError as error:
            raise ValueError(
                f"segment and local must broadcast to one shape, got shapes {index.shape} "
                f"and {local_values.shape}"
            ) from error
        shape = index.shape
        result = self._at_pieces(
            index.reshape(-1).astype(np.intp), local_values.reshape(-1).astype(float),
            derivative, local_derivative=False,
        )
        return result.reshape(shape + (self.dim,))

    # -- evaluation -------------------------------------------------------
    def _table(self, derivative: int, local_derivative: bool = False) -> np.ndarray:
        """Coefficients of the ``derivative``-th derivative (in the global
        parameter, or in the local one), laid out as ``(order, dim,
        segments)`` so that each gather reads one contiguous row."""
        # every derivative past the degree is the same zero polynomial
        derivative = min(derivative, self._coefficients.shape[1])
        key = (derivative, local_derivative and derivative > 0)
        table = self._tables.get(key)
        if table is None:
            coefficients = derivative_coefficients(self._coefficients, derivative)
            if 0 < derivative < self._coefficients.shape[1] and not local_derivative:
                coefficients = coefficients / (self._widths**derivative)[:, None, None]
            table = np.ascontiguousarray(coefficients.transpose(1, 2, 0))
            table.setflags(write=False)
            self._tables[key] = table
        return table

    def _at_pieces(
        self, segment: np.ndarray, local: np.ndarray, derivative: int = 0,
        local_derivative: bool = True,
    ) -> np.ndarray:
        """Values at ``(segment, local)`` pairs, ``local`` of shape ``(N,)``
        or ``(N, m)`` (m parameters on the segment of row i); derivatives in
        the local parameter unless ``local_derivative`` is False. Shape
        ``local.shape + (dim,)``."""
        table = self._table(derivative, local_derivative)
        grid = local if local.ndim == 2 else local[:, None]
        out = np.empty((self.dim,) + grid.shape)
        for j in range(self.dim):
            rows = table[:, j]
            horner(grid, (rows[k][segment][:, None] for k in range(len(rows) - 1, -1, -1)),
                   out[j])
        out = np.moveaxis(out, 0, -1)
        return out if local.ndim == 2 else out[:, 0]

    def _evaluate(self, t: np.ndarray, derivative: int) -> np.ndarray:
        table = self._table(derivative)
        n = t.size
        out = np.empty((self.dim, n))
        scratch = (np.empty(min(n, CHUNK)), np.empty(min(n, CHUNK)))
        for start in range(0, n, CHUNK):
            stop = min(start + CHUNK, n)
            self._evaluate_chunk(t[start:stop], table, out[:, start:stop], scratch)
        return out.T

    def _evaluate_chunk(
        self, t: np.ndarray, table: np.ndarray, out: np.ndarray,
        scratch: tuple[np.ndarray, np.ndarray],
    ) -> None:
        """One chunk: run by run when it is sorted in long runs, else gathered."""
        runs = self._runs(t)
        if runs is not None:
            local = scratch[0][: t.size]
            for segment, first, last in runs:
                x = local[first:last]
                np.subtract(t[first:last], self._knots[segment], out=x)
                if not self._uniform:
                    x /= self._widths[segment]
                for j in range(out.shape[0]):
                    horner(x, table[::-1, j, segment], out[j, first:last])
            return
        index, local = self._locate(t)
        gathered = scratch[1][: t.size]
        order = table.shape[0]
        for j in range(out.shape[0]):
            rows, target = table[:, j], out[j]
            terms = (np.take(rows[k], index, out=target if k == order - 1 else gathered,
                             mode="clip") for k in range(order - 1, -1, -1))
            horner(local, terms, target)

    def _runs(self, t: np.ndarray) -> list[tuple[int, int, int]] | None:
        """``(segment, first, last)`` of the runs of a sorted chunk, or None
        when the chunk is not sorted or its runs are short."""
        n = t.size
        if not n:
            return []
        if self.segments == 1:
            return [(0, 0, n)]
        # a cheap look at every 64th value first: random order fails at once
        probe = t[::64]
        if n < MIN_RUN or np.any(probe[1:] < probe[:-1]):
            return None
        # knot t_i starts segment i (searchsorted "right" counts it as passed)
        inner = self._knots[1:-1]
        first_segment = int(np.searchsorted(inner, t.min(), side="right"))
        last_segment = int(np.searchsorted(inner, t.max(), side="right"))
        if first_segment == last_segment:  # one segment holds the chunk, in any order
            return [(first_segment, 0, n)]
        if (last_segment - first_segment + 1) * MIN_RUN > n or np.any(t[1:] < t[:-1]):
            return None
        # sorted: the run of segment i starts at the first t >= t_i
        bounds = np.searchsorted(t, inner[first_segment:last_segment], side="left")
        edges = [0, *bounds.tolist(), n]
        return [
            (segment, edges[k], edges[k + 1])
            for k, segment in enumerate(range(first_segment, last_segment + 1))
            if edges[k + 1] > edges[k]
        ]

    # -- the uniform grid (what a figure draws) -----------------------------
    def _on_grid(self, per_segment: int, derivative: int) -> np.ndarray:
        """The curve (or its derivative) at :meth:`parameter_grid` ``(per_segment)``.

        One product per coordinate, ``C_j (segments, order) @ U (order, n)``
        with ``U[k] = (k / n)^powers`` the power basis at the grid's local
        parameters (the lecture's ``u(t)`` as columns): every segment's
        coefficients times every local parameter, written straight into the
        result, which lies segment after segment in memory; the end point
        comes from the last segment at ``t' = 1``.

        Returns
        -------
        ndarray, shape (segments * per_segment + 1, dim)
        """
        table = self._table(derivative)  # (order, dim, segments)
        order = table.shape[0]
        powers = np.empty((order, per_segment))
        powers[0] = 1.0
        if order > 1:
            powers[1] = np.arange(per_segment) / per_segment
        for k in range(2, order):
            np.multiply(powers[k - 1], powers[1], out=powers[k])
        out = np.empty((self.dim, self.segments * per_segment + 1))
        # blocks of the product small enough to stay in the cache (and below
        # the size where a BLAS library starts threads, which on a shared
        # machine costs more than it gains)
        rows = min(self.segments, max(1, GRID_BLOCK // (order * 256)))
        columns = max(256, GRID_BLOCK // (order * rows))
        for j in range(self.dim):
            coefficients = np.ascontiguousarray(table[:, j].T)  # (segments, order)
            inner = out[j, :-1].reshape(self.segments, per_segment)
            for first in range(0, self.segments, rows):
                block = slice(first, first + rows)
                for start in range(0, per_segment, columns):
                    part = slice(start, start + columns)
                    np.matmul(coefficients[block], powers[:, part], out=inner[block, part])
        out[:, -1] = table[:, :, -1].sum(axis=0)
        return out.T


class SharedEndCubics(PiecewisePolynomial):
    """Cubic segments from ``3k + 1`` points in groups of four that share
    their end points (``p0..p3, p3..p6, ...``), each ``G_i · M · u(t')``
    with the class's basis matrix :attr:`matrix`; ``k`` segments on
    ``[0, k]``."""

    #: The basis matrix of every segment (the lecture's convention).
    matrix: np.ndarray

    def __init__(self, points: Any):
        points = as_points(points, "points", min_count=4)
        check_three_k_plus_one(len(points))
        self._build(points)

    def _build(self, points: np.ndarray) -> None:
        groups = point_groups(points, 3)
        knots = np.arange(len(groups) + 1.0)
        super()._build(segment_coefficients(self.matrix, groups), knots, points)

