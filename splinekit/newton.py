"""The exact inverse of the arc length, ``u = s^-1(distance)``: the lecture's
table lookup, refined by Newton steps (syllabus section 6).

The arc-length table gives a first ``u`` by linear interpolation between
its rows. Newton steps on the exact arc length,

    u <- u - (s(u) - target) / |p'(u)|,

make it exact. ``s(u)`` is the exact length at the start of the interval
plus a Gauss-Legendre integral up to ``u``. The intervals are those the
table's own quadrature ended with (:attr:`ArcLengthTable.partition`): on
each the rule agreed with its two halves, so one rule from the interval's
start is exact up to any ``u`` inside it, and no interval is integrated a
second time. Where the speed ``|p'(u)|`` is zero (the tripled ends of a
B-spline) or a step would leave the bracketing interval, a bisection step
is taken instead.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from .hermite import hermite_segments
from .quadrature import NODES, RELATIVE_TOLERANCE, gauss_legendre
from .segments import PiecewisePolynomial

__all__ = ["SolverGrid", "solve_arc_length"]

# Arc-length targets per chunk: the (targets x nodes) temporaries stay in cache.
CHUNK = 8192
MAX_ITERATIONS = 100
# Newton steps on the cubic model of s(u) that refine the table's first guess.
MODEL_STEPS = 3


class SolverGrid:
    """What Newton needs on every interval of the table's quadrature: the
    exact arc length at both ends, the speed there, and the cubic Hermite
    model of ``s`` between (a curve of the engine, through the lengths with
    the speeds as slopes) that refines the table's first guess.

    Parameters
    ----------
    table : ArcLengthTable
        Its :attr:`~ArcLengthTable.partition`, :attr:`~ArcLengthTable.pieces`
        and lookup (:meth:`~ArcLengthTable.locate`) are used.
    """

    def __init__(self, table: Any):
        partition = table.partition
        pieces = table.pieces
        self.table = table
        self.pieces = pieces
        self.segment = partition.segment
        self.start = partition.start
        self.end = partition.end
        self.lengths = partition.length
        self.hard = partition.forced
        self.s_end = np.cumsum(self.lengths)
        self.s_start = self.s_end - self.lengths
        self.length = float(self.s_end[-1]) if self.s_end.size else 0.0
        self.speed_start = pieces.speed(self.segment, self.start)
        self.speed_end = pieces.speed(self.segment, self.end)
        # s along the intervals, one unit of the model's parameter each:
        # s(k + x) from the lengths at the ends and the slopes ds/dx
        width = self.end - self.start
        boundaries = np.r_[0.0, self.s_end][:, None]
        outgoing = np.r_[self.speed_start * width, 0.0][:, None]
        incoming = np.r_[0.0, self.speed_end * width][:, None]
        knots = np.arange(self.segment.size + 1.0)
        self.model = PiecewisePolynomial._checked(
            hermite_segments(boundaries, outgoing, incoming, knots), knots
        )

    def __len__(self) -> int:
        return self.segment.size

    def solve(self, s: np.ndarray, rtol: float = RELATIVE_TOLERANCE) -> tuple[np.ndarray, ...]:
        """Segment and local parameter where the arc length is ``s`` (flat,
        inside ``[0, length]``)."""
        segments = np.empty(s.size, dtype=np.intp)
        local = np.empty(s.size)
        for first in range(0, s.size, CHUNK):
            last = min(first + CHUNK, s.size)
            segments[first:last], local[first:last] = self._solve_chunk(s[first:last], rtol)
        return segments, local

    def _first_guess(self, index: np.ndarray, targets: np.ndarray) -> np.ndarray:
        """The fraction ``x`` of interval ``index`` where ``s`` reaches the
        target: from the table's lookup (the lecture's linear interpolation
        between its rows), then a few Newton steps on the interval's cubic
        model."""
        segment, u = self.table.locate(np.minimum(targets, self.table.length), check=False)
        width = self.end[index] - self.start[index]
        same = segment == self.segment[index]
        goal = targets - self.s_start[index]
        linear = np.divide(goal, self.lengths[index], out=np.zeros_like(goal),
                           where=self.lengths[index] > 0)
        x = np.where(same, (u - self.start[index]) / np.where(width > 0, width, 1.0), linear)
        np.clip(x, 0.0, 1.0, out=x)
        goal = targets
        for _ in range(MODEL_STEPS):
            value = self.model._at_pieces(index, x, 0)[:, 0] - goal
            slope = self.model._at_pieces(index, x, 1)[:, 0]
            with np.errstate(divide="ignore", invalid="ignore"):
                step = x - value / slope
            x = np.where((slope > 0) & (step >= 0) & (step <= 1), step, x)
        return x

    def _solve_chunk(self, targets: np.ndarray, rtol: float) -> tuple[np.ndarray, np.ndarray]:
        pieces = self.pieces
        index = np.clip(np.searchsorted(self.s_end, targets, side="left"), 0, len(self) - 1)
        segment = self.segment[index]
        base = self.start[index]  # s(u) is integrated from here, inside one segment
        lo, hi = base.copy(), self.end[index].copy()
        s_base = self.s_start[index]
        hard = self.hard[index]
        x = self._first_guess(index, targets)
        result = (1.0 - x) * lo + x * hi
        if self.length == 0.0:
            return segment, result
        nodes, weights = gauss_legendre(NODES)
        # one speed evaluation gives the integral (nodes) and the slope (last column)
        nodes = np.r_[nodes, 1.0]
        tolerance = rtol * self.length
        eps = np.finfo(float).eps
        active = np.arange(targets.size)
        u = result.copy()
        for _ in range(MAX_ITERATIONS):
            a = base[active]
            half = (u - a) / 2
            grid = (a + half)[:, None] + half[:, None] * nodes[None, :]
            speeds = pieces.speed(segment[active], grid)
            partial = half * (speeds[:, :-1] @ weights)
            slow = hard[active]
            if slow.any():  # intervals where the rule is not trusted
                partial[slow] = pieces.integrate_adaptive(segment[active[slow]], a[slow], u[slow])
            residual = s_base[active] + partial - targets[active]
            slope = speeds[:, -1]
            done = np.abs(residual) <= tolerance
            # accepted: the Newton step from there is known already and costs
            # no integral, so it is taken (inside the bracket)
            with np.errstate(divide="ignore", invalid="ignore"):
                last = u[done] - residual[done] / slope[done]
            inside = (slope[done] > 0) & (last >= lo[active[done]]) & (last <= hi[active[done]])
            result[active[done]] = np.where(inside, last, u[done])
            # keep the root bracketed: s increases, so the sign says which side
            below = residual < 0
            lo[active] = np.where(below, u, lo[active])
            hi[active] = np.where(below, hi[active], u)
            keep = ~done
            active, u, residual, slope = active[keep], u[keep], residual[keep], slope[keep]
            if not active.size:
                break
            low, high = lo[active], hi[active]
            with np.errstate(divide="ignore", invalid="ignore"):
                step = u - residual / slope
            # zero speed (Newton would divide by 0) or a step out of the bracket
            bisect = ~(slope > 0) | ~(step > low) | ~(step < high)
            step[bisect] = (low[bisect] + high[bisect]) / 2
            # a bracket shrunk to rounding: any point in it is the answer
            closed = high - low <= 4 * eps * np.maximum(1.0, np.abs(high))
            result[active[closed]] = step[closed]
            active, u = active[~closed], step[~closed]
            if not active.size:
                break
        else:  # pragma: no cover - bisection halves the bracket every step
            result[active] = u
        return segment, result


def solve_arc_length(
    table: Any, s: Any, *, rtol: float = RELATIVE_TOLERANCE
) -> tuple[np.ndarray, np.ndarray]:
    """Segment and local parameter where the exact arc length equals ``s``.

    Safeguarded Newton iteration (bisection where the speed is zero or a
    step leaves the bracket), started from the table's lookup and stopped
    once ``|s(u) - s| <= rtol * length``; see :class:`SolverGrid`.

    Parameters
    ----------
    table : ArcLengthTable
    s : array_like
        Arc lengths in ``[0, table.length]`` (already checked).

    Returns
    -------
    segment, local : ndarray, flat
    """
    return SolverGrid(table).solve(np.asarray(s, dtype=float).reshape(-1), rtol)
