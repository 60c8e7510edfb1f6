"""Constant speed along a curve, or any motion curve (syllabus section 6).

Reparametrization: for normalized time ``tau`` the object should have
travelled ``r(tau) * L`` along the curve (``r`` the motion curve, ``L`` the
length), so the curve parameter is ``u = s^-1(r(tau) L)``: the arc-length
table's lookup, made exact by Newton steps (:mod:`splinekit.newton`).

The result is a curve of its own, with the time ``tau in [0, 1]`` as its
parameter: ``q(tau) = p(u(tau))``. Its velocity is the path's unit tangent
times the speed the motion prescribes, ``q' = T r'(tau) L``; its
acceleration adds the turn of the tangent, ``q'' = T r'' L + kappa N
(r' L)^2``.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ._validation import as_count, as_unit_time
from .arclength import TABLE_STEPS, ArcLengthTable
from .curve import Curve
from .motion import Motion, as_motion
from .newton import SolverGrid
from .quadrature import CurvePieces

__all__ = ["ConstantSpeed"]

# Curves shorter than this times their largest coordinate count as a point.
STATIONARY = 1e-13
# A local speed below this share of the mean speed (and of the derivatives
# after it) is a stop of the path, not motion.
STOP = 1e-12


class ConstantSpeed(Curve):
    """A curve traversed at constant speed, or following a motion curve.

    ``ConstantSpeed(curve)(tau)`` is the point reached after the fraction
    ``tau in [0, 1]`` of the travel time when moving at constant speed: the
    arc length from the start to it is ``tau * length``. With a ``motion``
    curve ``r`` it is ``r(tau) * length`` instead (ease in / ease out,
    ...). Accurate to about 1e-14 of the length (arc-length table as the
    start, then Newton steps on the exact arc length with a bisection
    safeguard, see :mod:`splinekit.newton`).

    It is a curve like the others, on the domain ``[0, 1]`` of the time:
    ``speed(tau, derivative=1)`` is the velocity (its length is
    ``r'(tau) * length``), ``derivative=2`` the acceleration; it can be
    drawn, sampled and measured like any curve.

    A curve of length 0 (all points equal; up to rounding, a length below
    1e-13 of its largest coordinate) has no direction to move in: every time
    then maps to the start of its domain, i.e. to that point, at rest.

    Parameters
    ----------
    curve : Curve
        Any splinekit curve.
    motion : callable, optional
        Distance-time curve ``[0, 1] -> [0, 1]``: one of
        :mod:`splinekit.motion`, a :class:`~splinekit.MotionCurve`, or a plain
        vectorized function such as ``lambda t: t**2``. Default: constant
        speed (:data:`splinekit.motion.linear`).
    steps : int, default 8
        Rows per segment of the starting table (:data:`TABLE_STEPS`); more
        rows mean fewer Newton steps, not more accuracy.
    """

    _parameter = "time"

    def __init__(self, curve: Curve, motion: Any = None, *, steps: int = TABLE_STEPS):
        motion = as_motion(motion)
        steps = as_count(steps, "steps", what=" (table rows per segment)")
        self._build(ArcLengthTable._checked(CurvePieces(curve), steps), motion)

    def _build(self, table: ArcLengthTable, motion: Motion) -> None:
        self.motion: Motion = motion
        self.table = table
        self.curve = table.curve
        self.grid = SolverGrid(table)
        self._points = self.curve.points
        self._domain = (0.0, 1.0)
        # a length at the rounding level of the coordinates is a point
        points = self.curve.points
        scale = float(np.abs(points).max()) if np.size(points) else 0.0
        self._stationary = self.length <= STATIONARY * scale or self.length == 0.0

    @property
    def length(self) -> float:
        """Length of the curve."""
        return self.table.length

    def distance(self, time: Any) -> np.ndarray | float:
        """Arc length travelled at ``time``: ``motion(time) * length``."""
        return self.motion(time) * self.length

    def _solve(self, times: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Segment and local parameter reached at (checked, flat) ``times``."""
        distance = np.asarray(self.motion._evaluate(times, 0), dtype=float) * self.length
        if self._stationary:
            zeros = np.zeros(distance.size)
            return zeros.astype(np.intp), zeros
        np.clip(distance, 0.0, self.length, out=distance)
        return self.grid.solve(distance)

    def parameter(self, time: Any, *, check: bool = True) -> np.ndarray | float:
        """Curve parameter ``t`` reached at ``time`` (same shape as ``time``).
        ``check=False``: ``time`` is a float array inside ``[0, 1]``."""
        times = as_unit_time(time, "time") if check else np.asarray(time, dtype=float)
        segment, local = self._solve(np.ascontiguousarray(times, dtype=float).reshape(-1))
        t = self.table.pieces.global_parameter(segment, local).reshape(times.shape)
        return float(t) if t.ndim == 0 else t

    def _evaluate(self, t: np.ndarray, derivative: int) -> np.ndarray:
        segment, local = self._solve(t)
        if derivative == 0:
            return self.curve._at_pieces(segment, local, 0)
        if derivative > 2:
            raise ValueError(
                "derivative must be 0 (point), 1 (velocity) or 2 (acceleration) for a "
                f"ConstantSpeed curve, got {derivative}"
            )
        if self._stationary:
            return np.zeros((t.size, self.dim))
        speed = np.asarray(self.motion._evaluate(t, 1), dtype=float)[:, None] * self.length
        velocity = self.curve._at_pieces(segment, local, 1, local_derivative=False)
        tangent, moving = self._tangent(segment, local, velocity)
        if derivative == 1:
            return tangent * speed
        # q'' = T r'' L + kappa N (r' L)^2 with kappa N = (p'' - (p''.T) T) / |p'|^2;
        # where the path stops, the curvature has no finite value: left out there
        push = np.asarray(self.motion._evaluate(t, 2), dtype=float)[:, None] * self.length
        second = self.curve._at_pieces(segment[moving], local[moving], 2, local_derivative=False)
        along = np.einsum("ij,ij->i", second, tangent[moving])[:, None]
        squared = np.einsum("ij,ij->i", velocity[moving], velocity[moving])[:, None]
        normal = np.zeros_like(velocity)
        normal[moving] = (second - along * tangent[moving]) / squared
        return tangent * push + normal * speed**2

    def _tangent(
        self, segment: np.ndarray, local: np.ndarray, velocity: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Unit tangents in the direction of travel, and where the path moves.

        Where the path stops (``p' = 0``: the tripled ends of a B-spline, a
        cusp) the direction is the limit of ``p' / |p'|``: along the first
        derivative after it that does not vanish, the second or the third
        (the second reversed at the end of the path, which is reached from
        behind).
        """
        norm = np.linalg.norm(velocity, axis=1)
        pieces = self.table.pieces
        widths = pieces.widths[segment]
        # a stop shows as a local speed at rounding level: first against the
        # mean speed, then against the derivatives after it
        moving = norm * widths > STOP * self.length / pieces.count
        tangent = np.zeros_like(velocity)
        tangent[moving] = velocity[moving] / norm[moving, None]
        stops = np.flatnonzero(~moving)
        if not stops.size:
            return tangent, moving
        second = self.curve._at_pieces(segment[stops], local[stops], 2)
        third = self.curve._at_pieces(segment[stops], local[stops], 3)
        size2, size3 = np.linalg.norm(second, axis=1), np.linalg.norm(third, axis=1)
        stopped = norm[stops] * widths[stops] <= STOP * (size2 + size3)
        at_end = (segment[stops] == pieces.count - 1) & (local[stops] == 1.0)
        lean = np.where((size2 > STOP * size3)[:, None],
                        np.where(at_end[:, None], -second, second), third)
        direction = np.zeros_like(lean)
        size = np.linalg.norm(lean, axis=1)
        np.divide(lean, size[:, None], out=direction, where=size[:, None] > 0)
        slow = np.zeros_like(lean)
        np.divide(velocity[stops], norm[stops, None], out=slow, where=norm[stops, None] > 0)
        tangent[stops] = np.where(stopped[:, None], direction, slow)
        moving[stops] = ~stopped
        return tangent, moving

    def __repr__(self) -> str:
        return (
            f"ConstantSpeed({type(self.curve).__name__}, length {self.length:.6g}, "
            f"motion {self.motion!r})"
        )
