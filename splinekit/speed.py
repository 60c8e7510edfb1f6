"""Constant speed along a curve, or any motion curve (syllabus section 6).

Reparametrization: for normalized time ``tau`` the object should have
travelled ``r(tau) * L`` along the curve (``r`` the motion curve, ``L`` the
length), so the curve parameter is ``u = s^-1(r(tau) L)``. The arc-length
table gives a first ``u``; Newton steps on the exact arc length,

    u <- u - (s(u) - r(tau) L) / |p'(u)|,

make it exact. ``s(u)`` is the table's exact value at the row below plus a
Gauss-Legendre integral up to ``u`` (inside one table interval, so inside
one segment). Where the speed ``|p'(u)|`` is zero (the tripled ends of a
B-spline) or a step would leave the bracketing rows, a bisection step is
taken instead.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ._validation import as_count, as_unit_time
from .arclength import ArcLengthTable, gauss_legendre
from .curve import Curve
from .motion import Motion, as_motion

__all__ = ["ConstantSpeed", "SolverGrid", "solve_arc_length"]

# Arc-length targets per chunk: the (targets x nodes) temporaries stay in cache.
CHUNK = 8192
# The residual |s(u) - target| accepted, relative to the length.
RELATIVE_TOLERANCE = 1e-14
# Gauss-Legendre nodes for s(u) within one grid interval, and the accuracy
# (relative to the length) that rule must reach on every grid interval.
NEWTON_NODES = 6
GRID_TOLERANCE = 1e-16
# Relative rounding noise allowed on an interval's value; and a cap on the
# number of grid intervals (a noisily evaluated curve never passes the test).
GRID_NOISE = 1e-14
MAX_GRID = 1 << 12
GRID_LEVELS = 6
MAX_ITERATIONS = 100
# Curves shorter than this times their largest coordinate count as a point.
STATIONARY = 1e-13
# Newton steps on the cubic model of s(u) that give the first guess.
MODEL_STEPS = 3


class SolverGrid:
    """The table's intervals, halved where a fixed Gauss-Legendre rule is
    not exact to rounding, with exact arc lengths and speeds at their ends.

    Newton's ``s(u)`` is the exact length at an interval's start plus the
    ``NEWTON_NODES``-point rule from there to ``u``. On smooth pieces the
    table's intervals already pass; near a sharp turn (speed almost zero
    inside a segment) the rule would be off, so such an interval is split
    until the rule agrees with the adaptive integral on the interval and on
    its first half (the rule's error on ``[a, u]`` is no larger than on
    ``[a, b]`` for an integrand without a kink). Intervals are first split
    at the minima of the speed (:attr:`CurvePieces.breaks`), where a cusp
    puts a kink. Intervals still failing after ``GRID_LEVELS`` halvings (or
    beyond a size budget; a high-degree polynomial evaluated with rounding
    noise) are marked :attr:`hard`: there Newton's ``s(u)`` comes from the
    adaptive integral instead of the fixed rule.
    """

    def __init__(self, table: ArcLengthTable, nodes: int = NEWTON_NODES):
        pieces = table._pieces
        self.pieces = pieces
        self.nodes = nodes
        exact = table.exact_s
        self.length = float(exact[-1])
        segment, a, b, parent = pieces.split(
            table.segment[1:], np.array(table._start_u[1:]), np.array(table.u[1:])
        )
        lengths = np.diff(exact)[parent]
        cut = np.bincount(parent, minlength=len(table) - 1)[parent] > 1
        if cut.any():  # intervals split at a minimum of the speed
            lengths[cut] = pieces.integrate_adaptive(segment[cut], a[cut], b[cut])
        floor = GRID_TOLERANCE * self.length
        budget = 16 * segment.size + MAX_GRID
        kept: list[tuple[np.ndarray, ...]] = []
        for level in range(GRID_LEVELS + 1):
            if not segment.size:
                break
            middle = (a + b) / 2
            left = pieces.integrate_adaptive(segment, a, middle)
            rule = pieces.integrate(np.r_[segment, segment], np.r_[a, a], np.r_[b, middle], nodes)
            # an absolute share of the length, or the rounding noise of the value
            good = (np.abs(rule[: a.size] - lengths) <= floor + GRID_NOISE * lengths) & (
                np.abs(rule[a.size :] - left) <= floor + GRID_NOISE * left
            )
            size = sum(part[0].size for part in kept) + 2 * (~good).sum()
            if level == GRID_LEVELS or size > budget:
                # the rule is not trusted here: Newton integrates adaptively
                kept.append((segment, a, b, lengths, ~good))
                break
            trusted = np.zeros(good.sum(), dtype=bool)
            kept.append((segment[good], a[good], b[good], lengths[good], trusted))
            split = ~good
            right = np.maximum(lengths[split] - left[split], 0.0)
            segment = np.r_[segment[split], segment[split]]
            a, b = np.r_[a[split], middle[split]], np.r_[middle[split], b[split]]
            lengths = np.r_[left[split], right]
        segment, a, b, lengths, hard = (
            np.concatenate(column) for column in zip(*kept, strict=True)
        )
        order = np.lexsort((a, segment))
        self.segment = segment[order]
        self.start = a[order]
        self.end = b[order]
        self.lengths = lengths[order]
        self.hard = hard[order]
        self.s_end = np.cumsum(self.lengths)
        self.s_start = self.s_end - self.lengths
        self.speed_start = pieces.speed(self.segment, self.start)
        self.speed_end = pieces.speed(self.segment, self.end)

    def __len__(self) -> int:
        return self.segment.size

    def solve(self, s: np.ndarray, rtol: float = RELATIVE_TOLERANCE) -> tuple[np.ndarray, ...]:
        """Segment and local parameter where the arc length is ``s`` (flat)."""
        segments = np.empty(s.size, dtype=np.intp)
        local = np.empty(s.size)
        for first in range(0, s.size, CHUNK):
            last = min(first + CHUNK, s.size)
            segments[first:last], local[first:last] = self._solve_chunk(s[first:last], rtol)
        return segments, local

    def _first_guess(self, index: np.ndarray, target: np.ndarray) -> np.ndarray:
        """Invert the cubic Hermite model of ``s`` on the interval (ends:
        exact lengths and speeds), a few Newton steps from linear
        interpolation; returns the fraction ``x`` of the interval."""
        length = self.lengths[index]
        width = self.end[index] - self.start[index]
        m0 = self.speed_start[index] * width
        m1 = self.speed_end[index] * width
        goal = target - self.s_start[index]
        x = np.divide(goal, length, out=np.zeros_like(goal), where=length > 0)
        np.clip(x, 0.0, 1.0, out=x)
        for _ in range(MODEL_STEPS):
            y = 1.0 - x
            value = length * x * x * (3 - 2 * x) + m0 * x * y * y - m1 * x * x * y - goal
            slope = 6 * length * x * y + m0 * y * (1 - 3 * x) + m1 * x * (3 * x - 2)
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
        nodes, weights = gauss_legendre(self.nodes)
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
            if slow.any():  # intervals where the fixed rule is not exact
                partial[slow] = pieces.integrate_adaptive(segment[active[slow]], a[slow], u[slow])
            residual = s_base[active] + partial - targets[active]
            slope = speeds[:, -1]
            done = np.abs(residual) <= tolerance
            result[active[done]] = u[done]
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
    table: ArcLengthTable, s: Any, *, rtol: float = RELATIVE_TOLERANCE
) -> tuple[np.ndarray, np.ndarray]:
    """Segment and local parameter where the exact arc length equals ``s``.

    Safeguarded Newton iteration (bisection where the speed is zero or a
    step leaves the bracket), started from the table and stopped once
    ``|s(u) - s| <= rtol * length``; see :class:`SolverGrid`.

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


class ConstantSpeed:
    """A curve traversed at constant speed, or following a motion curve.

    ``ConstantSpeed(curve)(tau)`` is the point reached after the fraction
    ``tau in [0, 1]`` of the travel time when moving at constant speed: the
    arc length from the start to it is ``tau * length``. With a ``motion``
    curve ``r`` it is ``r(tau) * length`` instead (ease in / ease out,
    ...). Accurate to about 1e-14 of the length (arc-length table as the
    start, then Newton steps on the exact arc length with a bisection
    safeguard, see :func:`solve_arc_length`).

    A curve of length 0 (all points equal; up to rounding, a length below
    1e-13 of its largest coordinate) has no direction to move in: every time
    then maps to the start of its domain, i.e. to that point.

    Parameters
    ----------
    curve : Curve
        Any splinekit curve.
    motion : callable, optional
        Distance-time curve ``[0, 1] -> [0, 1]``: one of
        :mod:`splinekit.motion`, a :class:`~splinekit.MotionCurve`, or a plain
        vectorized function such as ``lambda t: t**2``. Default: constant
        speed (:data:`splinekit.motion.linear`).
    steps : int, default 64
        Rows per segment of the starting table; more rows mean fewer Newton
        steps, not more accuracy.
    """

    def __init__(self, curve: Curve, motion: Any = None, *, steps: int = 64):
        self.motion: Motion = as_motion(motion)
        steps = as_count(steps, "steps", what=" (table rows per segment)")
        self.table = ArcLengthTable(curve, steps)
        self.grid = SolverGrid(self.table)
        self.curve = curve
        # a length at the rounding level of the coordinates is a point
        scale = float(np.abs(curve.points).max()) if np.size(curve.points) else 0.0
        self._stationary = self.length <= STATIONARY * scale or self.length == 0.0

    @property
    def length(self) -> float:
        """Length of the curve."""
        return self.table.length

    def distance(self, time: Any) -> np.ndarray | float:
        """Arc length travelled at ``time``: ``motion(time) * length``."""
        return self.motion(time) * self.length

    def _solve(self, time: Any) -> tuple[tuple[int, ...], np.ndarray, np.ndarray]:
        times = as_unit_time(time, "time")
        distance = np.asarray(self.motion(times), dtype=float).reshape(-1) * self.length
        if self._stationary:
            zeros = np.zeros(distance.size)
            return times.shape, zeros.astype(np.intp), zeros
        np.clip(distance, 0.0, self.length, out=distance)
        segment, local = self.grid.solve(distance)
        return times.shape, segment, local

    def parameter(self, time: Any) -> np.ndarray | float:
        """Curve parameter ``t`` reached at ``time`` (same shape as ``time``)."""
        shape, segment, local = self._solve(time)
        t = self.table._pieces.global_parameter(segment, local).reshape(shape)
        return float(t) if t.ndim == 0 else t

    def __call__(self, time: Any) -> np.ndarray:
        """Points at ``time``: a scalar gives shape ``(dim,)``, an array of
        shape ``S`` gives ``S + (dim,)``. Times outside ``[0, 1]`` raise
        ``ValueError``."""
        shape, segment, local = self._solve(time)
        points = self.table._pieces.evaluate(segment, local)
        return points.reshape(shape + (points.shape[-1],))

    def __repr__(self) -> str:
        return (
            f"ConstantSpeed({type(self.curve).__name__}, length {self.length:.6g}, "
            f"motion {self.motion!r})"
        )
