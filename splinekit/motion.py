"""Motion curves (distance-time curves): how far along the path the object is
at each moment (syllabus sections 6-7).

A motion curve maps normalized time ``t in [0, 1]`` to the travelled fraction
of the path ``d in [0, 1]``, with ``d(0) = 0`` and ``d(1) = 1``. A straight
line is constant speed; a curve that leaves and reaches its ends flat is
ease-in / ease-out (slow in / slow out), which gives the impression of weight.

The protocol, shared with the curves of the library::

    motion(t)                 # distance, same shape as t
    motion(t, derivative=1)   # speed d'(t) (distance per unit time)
    motion(t, derivative=2)   # acceleration d''(t)

``t`` is a scalar or an array; times outside ``[0, 1]`` raise ``ValueError``.
Where a motion is accepted (``ConstantSpeed``, ``sample``), a plain
vectorized function such as ``lambda t: t**2`` works too: :func:`as_motion`
wraps it (its speed is then a finite difference).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from ._validation import (
    as_derivative,
    as_finite_array,
    as_increasing,
    as_real,
    as_unit_time,
    check_callable,
    check_unit_interval,
)
from .hermite import hermite_segments
from .segments import PiecewisePolynomial

__all__ = [
    "Motion",
    "MotionCurve",
    "ConstantAcceleration",
    "as_motion",
    "constant_acceleration",
    "linear",
    "smoothstep",
    "sine",
]

# derivatives a motion curve offers: distance, speed, acceleration
MAX_DERIVATIVE = 2


class Motion:
    """A distance-time curve ``d: [0, 1] -> [0, 1]`` with ``d(0) = 0``, ``d(1) = 1``.

    Subclasses implement :meth:`_evaluate` on a validated 1-D time array.
    Call it as ``motion(t, derivative=0)``: ``derivative=1`` gives the speed,
    ``derivative=2`` the acceleration; a scalar ``t`` gives a float.
    """

    name = "motion"

    def __call__(self, t: Any, derivative: int = 0) -> np.ndarray | float:
        derivative = as_derivative(derivative)
        if derivative > MAX_DERIVATIVE:
            raise ValueError(
                f"derivative must be 0 (distance), 1 (speed) or 2 (acceleration) for a "
                f"motion curve, got {derivative}"
            )
        times = as_unit_time(t, "time")
        values = self._evaluate(np.ascontiguousarray(times, dtype=float).reshape(-1), derivative)
        values = values.reshape(times.shape)
        return float(values) if values.ndim == 0 else values

    def _evaluate(self, t: np.ndarray, derivative: int) -> np.ndarray:  # pragma: no cover
        raise NotImplementedError

    def __repr__(self) -> str:
        return f"<motion curve {self.name}>"


class _Polynomial(Motion):
    """A motion curve given by a polynomial in t (power-basis coefficients)."""

    def __init__(self, name: str, coefficients: list[float], formula: str):
        self.name = name
        self.formula = formula
        self._coefficients = np.polynomial.Polynomial(coefficients)

    def _evaluate(self, t: np.ndarray, derivative: int) -> np.ndarray:
        return self._coefficients.deriv(derivative)(t) if derivative else self._coefficients(t)

    def __repr__(self) -> str:
        return f"<motion curve {self.name}: d(t) = {self.formula}>"


class _Sine(Motion):
    name = "sine"

    def _evaluate(self, t: np.ndarray, derivative: int) -> np.ndarray:
        angle = np.pi * t
        if derivative == 0:
            return (1.0 - np.cos(angle)) / 2
        if derivative == 1:
            return np.pi / 2 * np.sin(angle)
        return np.pi**2 / 2 * np.cos(angle)

    def __repr__(self) -> str:
        return "<motion curve sine: d(t) = (1 - cos(pi t)) / 2>"


linear: Motion = _Polynomial("linear", [0.0, 1.0], "t")
"""Constant speed: ``d(t) = t``, ``d'(t) = 1``."""

smoothstep: Motion = _Polynomial("smoothstep", [0.0, 0.0, 3.0, -2.0], "-2 t^3 + 3 t^2")
"""Ease in / ease out with a cubic: ``d(t) = -2t^3 + 3t^2``, ``d'(t) = 6t(1 - t)``:
speed zero at both ends, 1.5 in the middle."""

sine: Motion = _Sine()
"""Ease in / ease out with a cosine: ``d(t) = (1 - cos(pi t)) / 2``,
``d'(t) = (pi / 2) sin(pi t)``: speed zero at both ends, pi/2 in the middle."""


class ConstantAcceleration(Motion):
    """Parabolic ease in / ease out: a trapezoidal speed profile.

    Accelerate uniformly on ``[0, t1]``, move at the constant speed ``v0`` on
    ``[t1, t2]``, decelerate uniformly on ``[t2, 1]``. The area under the
    speed must be 1, so ``v0 = 2 / (1 + t2 - t1)``, and

    - ``d(t) = v0 t^2 / (2 t1)`` on ``[0, t1]``,
    - ``d(t) = v0 (t - t1 / 2)`` on ``[t1, t2]``,
    - ``d(t) = 1 - v0 (1 - t)^2 / (2 (1 - t2))`` on ``[t2, 1]``.

    ``t1 = 0, t2 = 1`` is constant speed; ``t1 = t2`` a triangular profile.

    Parameters
    ----------
    t1, t2 : float
        End of the acceleration and start of the deceleration,
        ``0 <= t1 <= t2 <= 1``.
    """

    name = "constant_acceleration"

    def __init__(self, t1: float, t2: float):
        t1 = as_real(t1, "t1")
        t2 = as_real(t2, "t2")
        for name, value in (("t1", t1), ("t2", t2)):
            if not 0.0 <= value <= 1.0:
                raise ValueError(f"{name} must lie in [0, 1] (a time), got {value:g}")
        if t1 > t2:
            raise ValueError(
                f"t1 (end of acceleration, {t1:g}) must not exceed t2 (start of "
                f"deceleration, {t2:g})"
            )
        self.t1 = t1
        self.t2 = t2
        self.v0 = 2.0 / (1.0 + t2 - t1)

    def _evaluate(self, t: np.ndarray, derivative: int) -> np.ndarray:
        t1, t2, v0 = self.t1, self.t2, self.v0
        rising = t < t1
        falling = t > t2
        # the phases of zero length never get a point (rising needs t < t1 = 0)
        a_up = v0 / t1 if t1 > 0 else 0.0
        a_down = v0 / (1.0 - t2) if t2 < 1 else 0.0
        if derivative == 0:
            middle = v0 * (t - t1 / 2)
            up = a_up * t**2 / 2
            down = 1.0 - a_down * (1.0 - t) ** 2 / 2
        elif derivative == 1:
            middle = np.full_like(t, v0)
            up = a_up * t
            down = a_down * (1.0 - t)
        else:
            middle = np.zeros_like(t)
            up = np.full_like(t, a_up)
            down = np.full_like(t, -a_down)
        return np.where(rising, up, np.where(falling, down, middle))

    def __repr__(self) -> str:
        return f"ConstantAcceleration(t1={self.t1:g}, t2={self.t2:g}), v0={self.v0:.6g}"


def constant_acceleration(t1: float, t2: float) -> ConstantAcceleration:
    """Parabolic ease in / ease out, see :class:`ConstantAcceleration`.

    Speed ramps up linearly on ``[0, t1]``, stays at ``v0 = 2 / (1 + t2 - t1)``
    on ``[t1, t2]`` and ramps down on ``[t2, 1]``.
    """
    return ConstantAcceleration(t1, t2)


class MotionCurve(Motion):
    """A monotone distance-time curve through keys ``(times[k], distances[k])``.

    The lecture's step 3 of a keyframe animation: the time-distance profile
    is itself an interpolation of 2-D keys. This one is a monotone cubic
    Hermite curve (Fritsch-Carlson): with secants
    ``delta_k = (d_{k+1} - d_k) / (t_{k+1} - t_k)`` the tangents start from
    the three-point estimate ``m_k = (h_k delta_{k-1} + h_{k-1} delta_k) /
    (h_{k-1} + h_k)`` (one-sided at the ends), are set to 0 at a flat
    neighbouring interval, and are scaled down on every interval where
    ``alpha^2 + beta^2 > 9`` (``alpha = m_k / delta_k``, ``beta =
    m_{k+1} / delta_k``) by ``3 / sqrt(alpha^2 + beta^2)``. That keeps
    every piece monotone: the curve passes through the keys, is C1 and never
    overshoots (``d`` stays between the neighbouring keys' distances).

    End speeds: ``start_speed`` and ``end_speed`` prescribe ``d'(0)`` and
    ``d'(1)``; ``start_speed=0, end_speed=0`` is ease in / ease out (the
    object starts from rest and comes to rest). A prescribed end tangent is
    kept as given, never scaled: on its interval the limiting uses the box
    ``alpha <= 3, beta <= 3`` instead of the circle (every cubic Hermite
    piece in the box is monotone, whatever the other tangent), so only the
    free neighbour tangent is cut, to ``3 delta``. An end speed may
    therefore be at most ``3 delta``, three times the average speed of the
    end interval; a faster one raises ``ValueError`` naming that limit,
    rather than being changed silently. (Past ``alpha = 3`` a monotone piece
    exists only up to ``alpha = 4`` and only for a narrow range of the other
    tangent, which the keys would then no longer choose.) Speed 0 is always
    possible; with no inner keys, ``start_speed=0, end_speed=0`` is
    :data:`smoothstep`.

    Parameters
    ----------
    times : array_like, shape (n,)
        Strictly increasing key times in ``[0, 1]``.
    distances : array_like, shape (n,)
        Non-decreasing distances in ``[0, 1]``. The keys ``(0, 0)`` and
        ``(1, 1)`` are added when missing (so ``MotionCurve([0.5], [0.2])``
        has three keys); a key at time 0 must have distance 0 and one at
        time 1 distance 1.
    start_speed, end_speed : float or None, default None
        The speed ``d'(0)``, ``d'(1)``: a finite number ``>= 0``. ``None``
        leaves the end speed to the Fritsch-Carlson estimate (the secant of
        the end interval, limited as above).

    Raises
    ------
    ValueError
        For bad keys, a NaN, infinite or negative end speed, or an end speed
        no monotone curve through these keys can have.
    TypeError
        For an end speed that is not a real number.
    """

    name = "MotionCurve"

    def __init__(
        self,
        times: Any,
        distances: Any,
        *,
        start_speed: float | None = None,
        end_speed: float | None = None,
    ):
        times = as_finite_array(times, "times")
        distances = as_finite_array(distances, "distances")
        if times.ndim != 1 or distances.ndim != 1:
            raise ValueError(
                "times and distances must be 1-D sequences of numbers, got shapes "
                f"{times.shape} and {distances.shape}"
            )
        if times.shape != distances.shape:
            raise ValueError(
                f"times and distances must have one entry per key, got {times.size} times "
                f"and {distances.size} distances"
            )
        times = as_increasing(times, "times")
        for k, (t, d) in enumerate(zip(times, distances, strict=True)):
            if not (0.0 <= t <= 1.0 and 0.0 <= d <= 1.0):
                raise ValueError(
                    f"key {k} (time {t:g}, distance {d:g}) must lie in [0, 1] x [0, 1]"
                )
        rises = np.diff(distances)
        if np.any(rises < 0):
            k = int(np.argmax(rises < 0)) + 1
            raise ValueError(
                f"distances must not decrease (a motion curve is monotone): key {k} "
                f"(time {times[k]:g}, distance {distances[k]:g}) lies below key {k - 1} "
                f"(time {times[k - 1]:g}, distance {distances[k - 1]:g})"
            )
        if times.size and times[0] == 0.0 and distances[0] != 0.0:
            raise ValueError(
                f"key 0 at time 0 must have distance 0 (the motion starts at the start), "
                f"got {distances[0]:g}"
            )
        if times.size and times[-1] == 1.0 and distances[-1] != 1.0:
            raise ValueError(
                f"key {times.size - 1} at time 1 must have distance 1 (the motion ends at "
                f"the end), got {distances[-1]:g}"
            )
        if not times.size or times[0] > 0.0:
            times, distances = np.r_[0.0, times], np.r_[0.0, distances]
        if times[-1] < 1.0:
            times, distances = np.r_[times, 1.0], np.r_[distances, 1.0]
        self._start_speed = _as_end_speed(start_speed, "start_speed")
        self._end_speed = _as_end_speed(end_speed, "end_speed")
        self._times = times
        self._distances = distances
        self._tangents = fritsch_carlson_tangents(
            times, distances, start=self._start_speed, end=self._end_speed
        )
        for array in (self._times, self._distances, self._tangents):
            array.setflags(write=False)
        # the curve itself: cubic Hermite segments of the engine on the key times
        slopes = self._tangents[:, None]
        self._pieces = PiecewisePolynomial._checked(
            hermite_segments(distances[:, None], slopes, slopes, times), times
        )

    @property
    def times(self) -> np.ndarray:
        """Key times, ``(0, 0)`` and ``(1, 1)`` included."""
        return self._times

    @property
    def distances(self) -> np.ndarray:
        """Key distances, starting at 0 and ending at 1."""
        return self._distances

    @property
    def tangents(self) -> np.ndarray:
        """The speed ``d'(t_k)`` at each key (the Hermite tangents)."""
        return self._tangents

    @property
    def start_speed(self) -> float | None:
        """The prescribed ``d'(0)``, or None when it follows from the keys."""
        return self._start_speed

    @property
    def end_speed(self) -> float | None:
        """The prescribed ``d'(1)``, or None when it follows from the keys."""
        return self._end_speed

    def _evaluate(self, t: np.ndarray, derivative: int) -> np.ndarray:
        index, local = self._pieces._locate(t)
        values = self._pieces._at_pieces(index, local, derivative, local_derivative=False)
        values = values[:, 0]
        if derivative == 0:
            # a monotone piece stays between its keys (the rounding is clipped)
            # and ends on the next key
            low, high = self._distances[index], self._distances[index + 1]
            values = np.where(local == 1.0, high, np.clip(values, low, high))
        return values

    def __repr__(self) -> str:
        pairs = zip(self._times, self._distances, strict=True)
        keys = ", ".join(f"({t:g}, {d:g})" for t, d in pairs)
        speeds = "".join(
            f", {name}={value:g}"
            for name, value in (("start_speed", self._start_speed),
                                ("end_speed", self._end_speed))
            if value is not None
        )
        return f"MotionCurve(keys {keys}{speeds})"


def _as_end_speed(value: Any, name: str) -> float | None:
    """None (free) or a finite speed ``>= 0``."""
    if value is None:
        return None
    speed = as_real(value, name)
    if speed < 0:
        raise ValueError(
            f"{name} must be >= 0 (a motion curve never goes back; 0 is ease in / ease "
            f"out), got {speed:g}"
        )
    return speed


def _end_speed_limit(speed: float, delta: float, name: str, interval: str) -> None:
    # alpha = speed / delta <= 3, written without dividing (delta may be 0)
    if speed <= 3.0 * delta:
        return
    if delta > 0:
        allowed = (f"rises at the average speed {delta:.6g}, and an end speed may be at "
                   f"most 3 times that, {3.0 * delta:.6g}, for the piece to stay monotone")
    else:
        allowed = "holds still, so its end speed can only be 0"
    raise ValueError(
        f"{name} {speed:g} is too fast for these keys: the curve on {interval} "
        f"{allowed}; give a smaller {name} or move the key"
    )


def fritsch_carlson_tangents(
    times: np.ndarray,
    distances: np.ndarray,
    start: float | None = None,
    end: float | None = None,
) -> np.ndarray:
    """Tangents that make the cubic Hermite interpolant of monotone data monotone.

    Fritsch and Carlson (1980): three-point estimates, zero next to a flat
    interval, then ``(alpha, beta)`` pulled into the circle of radius 3.
    ``start`` and ``end`` (or None) prescribe the tangents at the first and
    the last key; they are kept as given and only their free neighbour is
    cut, to ``3 delta`` (see :class:`MotionCurve`). ``ValueError`` when a
    prescribed tangent exceeds ``3 delta`` of its interval.
    """
    h = np.diff(times)
    delta = np.diff(distances) / h
    last = delta.size - 1
    tangents = np.empty_like(distances)
    tangents[0], tangents[-1] = delta[0], delta[-1]
    if delta.size > 1:
        inner = (h[1:] * delta[:-1] + h[:-1] * delta[1:]) / (h[:-1] + h[1:])
        flat = (delta[:-1] == 0) | (delta[1:] == 0)
        tangents[1:-1] = np.where(flat, 0.0, inner)

    def interval(k: int) -> str:
        return (f"the interval from key ({times[k]:g}, {distances[k]:g}) to key "
                f"({times[k + 1]:g}, {distances[k + 1]:g})")

    if start is not None:
        _end_speed_limit(start, delta[0], "start_speed", interval(0))
        tangents[0] = start
    if end is not None:
        _end_speed_limit(end, delta[last], "end_speed", interval(last))
        tangents[-1] = end
    # a loop over the keys: each interval may scale down its right tangent,
    # which the next interval then starts from
    for k in range(delta.size):
        if delta[k] == 0:
            tangents[k] = tangents[k + 1] = 0.0
            continue
        if (k == 0 and start is not None) or (k == last and end is not None):
            # a prescribed end tangent stays (it is <= 3 delta_k, checked above);
            # the box alpha, beta <= 3 keeps the piece monotone: cut the free one
            np.minimum(tangents[k : k + 2], 3 * delta[k], out=tangents[k : k + 2])
            continue
        # alpha^2 + beta^2 > 9 with alpha = m_k / delta_k, beta = m_{k+1} / delta_k,
        # written without dividing by delta_k (a tiny secant would overflow)
        norm = np.hypot(tangents[k], tangents[k + 1])
        if norm > 3 * delta[k]:
            scale = 3 * delta[k] / norm
            tangents[k] *= scale
            tangents[k + 1] *= scale
    return tangents


class _FunctionMotion(Motion):
    """A plain function used as a motion curve.

    The function is called on the whole time array; one that only takes
    scalars is applied element by element. Its speed and acceleration are
    central finite differences (one-sided at the ends), accurate to about
    1e-6 for a smooth function.
    """

    _step = 1e-4

    def __init__(self, function: Callable[[Any], Any]):
        self.function = function
        self.name = getattr(function, "__name__", type(function).__name__)

    def _distance(self, t: np.ndarray) -> np.ndarray:
        try:
            values = np.asarray(self.function(t), dtype=float)
        except (TypeError, ValueError):
            # a scalar-only function, e.g. one written with math.sin
            values = np.array([float(self.function(float(x))) for x in t])
        if values.shape != t.shape:
            try:
                values = np.broadcast_to(values, t.shape).copy()
            except ValueError:
                raise ValueError(
                    f"motion {self.name!r} must return one distance per time: for "
                    f"{t.size} times it returned shape {values.shape}"
                ) from None
        return check_unit_interval(values, f"motion {self.name!r}", t)

    def _evaluate(self, t: np.ndarray, derivative: int) -> np.ndarray:
        if derivative == 0:
            return self._distance(t)
        h = self._step
        left = np.clip(t - h, 0.0, 1.0)
        right = np.clip(t + h, 0.0, 1.0)
        if derivative == 1:
            return (self._distance(right) - self._distance(left)) / (right - left)
        middle = np.clip(t, h, 1.0 - h)
        samples = self._distance(np.concatenate([middle - h, middle, middle + h]))
        before, centre, after = np.split(samples, 3)
        return (before - 2 * centre + after) / h**2

    def __repr__(self) -> str:
        return f"<motion curve from the function {self.name!r}>"


def as_motion(motion: Any, name: str = "motion") -> Motion:
    """The motion curve to use: ``None`` is :data:`linear`, a :class:`Motion`
    is itself, any other callable ``f(t) -> distance`` is wrapped.

    Raises ``TypeError`` for anything that is not callable.
    """
    if motion is None:
        return linear
    if isinstance(motion, Motion):
        return motion
    check_callable(
        motion,
        name,
        "a motion curve: a function of time in [0, 1] returning distance in [0, 1], such "
        "as splinekit.motion.smoothstep, splinekit.MotionCurve(...) or lambda t: t",
    )
    return _FunctionMotion(motion)
