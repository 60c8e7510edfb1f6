"""One evaluation engine for every piecewise cubic of the lecture.

Each segment ``i`` is stored once as power-basis coefficients
``C_i = P_i · M`` (in code, with points as rows: ``M.T @ P_i``, shape
``(4, dim)``), so ``r_i(t') = sum_k c_{i,k} t'^k``. Evaluating at a global
parameter ``t``:

1. segment ``i = floor(t - t_0)`` for the lecture's knots ``t_i = i``
   (binary search for any other knots); the last segment owns the end point,
2. local parameter ``t' = (t - t_i) / h_i`` in ``[0, 1]``,
3. Horner's rule on the gathered coefficients.

Derivatives use the same table: ``d/dt`` of ``sum c_k t'^k`` has
coefficients ``(k+1) c_{k+1}``, divided by ``h_i`` per order. Evaluation
runs in cache-sized chunks, which keeps numpy's gather-and-Horner passes in
the CPU cache instead of streaming a million-element temporary per step.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ._validation import as_finite_array, as_increasing
from .curve import Curve

__all__ = ["PiecewisePolynomial", "segment_coefficients"]

# Points per chunk: small enough that the temporaries of one chunk stay in
# the L2 cache, large enough that numpy's per-call overhead is amortised.
CHUNK = 8192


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
        self._set_segments(coefficients, knots)
        if points is None:
            points = np.vstack([coefficients[:, 0], self._segment_end()])
        self._freeze(as_finite_array(points, "points"))

    # -- construction -----------------------------------------------------
    def _set_segments(self, coefficients: np.ndarray, knots: np.ndarray) -> None:
        coefficients = np.array(coefficients, dtype=float)
        coefficients.setflags(write=False)
        knots = np.array(knots, dtype=float)
        knots.setflags(write=False)
        self._coefficients = coefficients
        self._knots = knots
        self._domain = (float(knots[0]), float(knots[-1]))
        steps = np.diff(knots)
        self._steps = steps
        # The floor rule is exact for unit steps from an integer start (the
        # lecture's t_i = i): t - t_0 is then computed without rounding. Other
        # knots are found by binary search, so t = t_i always lands in segment i.
        self._uniform = bool(np.all(steps == 1.0) and float(knots[0]).is_integer())
        self._tables: dict[int, np.ndarray] = {}

    def _segment_end(self) -> np.ndarray:
        return self._coefficients[-1].sum(axis=0)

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
        from ._validation import as_parameter

        values = as_parameter(t, self._domain, "t")
        shape = values.shape
        index, local = self._locate(np.asarray(values, dtype=float).reshape(-1))
        return index.reshape(shape), local.reshape(shape)

    def _locate(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        last = self.segments - 1
        if self._uniform:
            x = t - self._knots[0]
            # x >= 0 after the domain check, so truncation is the floor
            index = x.astype(np.intp)
            np.minimum(index, last, out=index)
            local = x - index
        else:
            index = np.searchsorted(self._knots, t, side="right") - 1
            np.clip(index, 0, last, out=index)
            local = (t - self._knots[index]) / self._steps[index]
        return index, local

    def evaluate_segment(self, segment: Any, local: Any, derivative: int = 0) -> np.ndarray:
        """Evaluate segment(s) ``segment`` at local parameter(s) in ``[0, 1]``.

        The derivative is taken with respect to the global parameter.
        """
        from ._validation import as_derivative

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
        result = self._horner(
            index.reshape(-1).astype(np.intp), local_values.reshape(-1).astype(float), derivative
        )
        return result.reshape(shape + (self.dim,))

    # -- evaluation -------------------------------------------------------
    def _table(self, derivative: int) -> np.ndarray:
        """Coefficients of the ``derivative``-th derivative, laid out as
        ``(order, dim, segments)`` so each gather reads one contiguous row."""
        table = self._tables.get(derivative)
        if table is None:
            order = self._coefficients.shape[1]
            coefficients = self._coefficients
            for _ in range(min(derivative, order)):
                k = np.arange(1, coefficients.shape[1])
                coefficients = coefficients[:, 1:] * k[None, :, None]
            if coefficients.shape[1] == 0 or derivative >= order:
                coefficients = np.zeros((self.segments, 1, self.dim))
            elif derivative:
                coefficients = coefficients / (self._steps ** derivative)[:, None, None]
            table = np.ascontiguousarray(coefficients.transpose(1, 2, 0))
            self._tables[derivative] = table
        return table

    def _horner(self, index: np.ndarray, local: np.ndarray, derivative: int) -> np.ndarray:
        table = self._table(derivative)
        order, dim = table.shape[0], table.shape[1]
        out = np.empty((index.size, dim))
        for j in range(dim):
            column = out[:, j]
            np.take(table[order - 1, j], index, out=column)
            for k in range(order - 2, -1, -1):
                column *= local
                column += np.take(table[k, j], index)
        return out

    def _evaluate(self, t: np.ndarray, derivative: int) -> np.ndarray:
        table = self._table(derivative)
        if self.segments == 1:
            return self._evaluate_one_piece(t, table)
        order, dim = table.shape[0], table.shape[1]
        n = t.size
        out = np.empty((dim, n))
        acc = np.empty(min(n, CHUNK))
        gathered = np.empty_like(acc)
        for start in range(0, n, CHUNK):
            stop = min(start + CHUNK, n)
            index, local = self._locate(t[start:stop])
            size = stop - start
            a, g = acc[:size], gathered[:size]
            for j in range(dim):
                rows = table[:, j]
                np.take(rows[order - 1], index, out=a)
                for k in range(order - 2, -1, -1):
                    a *= local
                    np.take(rows[k], index, out=g)
                    a += g
                out[j, start:stop] = a
        return out.T

    def _evaluate_one_piece(self, t: np.ndarray, table: np.ndarray) -> np.ndarray:
        """One segment (a single Bézier or Hermite cubic): no lookup, Horner
        with scalar coefficients."""
        order, dim = table.shape[0], table.shape[1]
        start, step = self._knots[0], self._steps[0]
        n = t.size
        out = np.empty((dim, n))
        local = np.empty(min(n, CHUNK))
        for first in range(0, n, CHUNK):
            last = min(first + CHUNK, n)
            x = local[: last - first]
            np.subtract(t[first:last], start, out=x)
            if step != 1.0:
                x *= 1.0 / step
            np.clip(x, 0.0, 1.0, out=x)
            for j in range(dim):
                a = out[j, first:last]
                a.fill(table[order - 1, j, 0])
                for k in range(order - 2, -1, -1):
                    a *= x
                    a += table[k, j, 0]
        return out.T
