"""Interpolating splines from points and tangents: cubic Hermite,
Catmull-Rom and Kochanek-Bartels, the animator's keyframe splines."""

from __future__ import annotations

from typing import Any

import numpy as np

from ._validation import as_knots, as_points, as_tcb
from .basis import M_CR, M_H
from .segments import PiecewisePolynomial, point_groups, segment_coefficients

__all__ = ["Hermite", "CatmullRom", "KochanekBartels", "hermite_segments"]


def hermite_segments(
    points: np.ndarray, outgoing: np.ndarray, incoming: np.ndarray, knots: np.ndarray
) -> np.ndarray:
    """Coefficients of the Hermite segments ``p_i -> p_{i+1}``.

    Segment ``i`` leaves ``p_i`` with tangent ``outgoing[i]`` and reaches
    ``p_{i+1}`` with tangent ``incoming[i+1]`` (derivatives with respect to
    the global parameter). On the local parameter the tangents scale by the
    segment length ``h_i``: geometry ``(p_i, p_{i+1}, h_i m_i, h_i m_{i+1})``
    with ``M_H``. The segment is built as ``p_i`` plus the Hermite curve of
    the rise, geometry ``(0, p_{i+1} - p_i, h_i m_i, h_i m_{i+1})``: the
    same polynomial, but a short segment far from the origin keeps the
    precision of its rise, and ``p_i`` is added last (Horner's ``c_0``).
    """
    widths = np.diff(knots)[:, None]
    rise = np.diff(points, axis=0)
    groups = np.stack(
        [np.zeros_like(rise), rise, widths * outgoing[:-1], widths * incoming[1:]], axis=1
    )
    coefficients = segment_coefficients(M_H, groups)
    coefficients[:, 0] = points[:-1]  # c_0 of the rise is 0: M_H's first column is e_0
    return coefficients


class Hermite(PiecewisePolynomial):
    """Cubic Hermite spline through ``points`` with the given ``tangents``.

    Segment ``i`` is ``r_i(t') = G_i · M_H · u(t')`` with geometry
    ``G_i = (p_i, p_{i+1}, m_i, m_{i+1})``: C1, interpolating. ``n`` points
    give ``n - 1`` segments on ``[0, n - 1]`` (or on ``[times[0], times[-1]]``).

    Parameters
    ----------
    points, tangents : array_like, shape (n, dim)
        Points and the curve's derivative ``dr/dt`` at each of them.
    times : array_like, shape (n,), optional
        Parameters of the points; default ``0, 1, ..., n - 1``.
    """

    def __init__(self, points: Any, tangents: Any, times: Any = None):
        points = as_points(points, "points", min_count=2)
        tangents = as_points(tangents, "tangents", min_count=1)
        if tangents.shape != points.shape:
            raise ValueError(
                f"tangents must have the shape of points {points.shape} (one tangent per "
                f"point), got {tangents.shape}"
            )
        self._build(points, tangents, as_knots(times, len(points)))

    def _build(self, points: np.ndarray, tangents: np.ndarray, times: np.ndarray) -> None:
        self._tangents = _frozen(tangents)
        super()._build(hermite_segments(points, tangents, tangents, times), times, points)

    @property
    def tangents(self) -> np.ndarray:
        """The tangent ``dr/dt`` at each point, shape ``(n, dim)`` (read-only)."""
        return self._tangents


def _frozen(values: np.ndarray) -> np.ndarray:
    array = np.array(values, dtype=float)
    array.setflags(write=False)
    return array


class KochanekBartels(PiecewisePolynomial):
    """Kochanek-Bartels (TCB) spline: interpolating, with tension,
    continuity and bias at every key.

    With chords ``d_- = (p_i - p_{i-1}) / h_{i-1}`` and
    ``d_+ = (p_{i+1} - p_i) / h_i`` (``h = 1`` for uniform keys):

    - outgoing tangent ``(1-T)(1+B)(1+C)/2 d_- + (1-T)(1-B)(1-C)/2 d_+``,
    - incoming tangent ``(1-T)(1+B)(1-C)/2 d_- + (1-T)(1-B)(1+C)/2 d_+``,

    and Hermite segments between the keys. ``T = C = B = 0`` is Catmull-Rom;
    ``T = 1`` stops at every key; ``C != 0`` puts a corner at the key;
    ``B`` leans the tangent towards the previous (``B > 0``) or next key.
    At the two ends a mirrored point ``2 p_0 - p_1`` (and ``2 p_n - p_{n-1}``)
    stands in for the missing neighbour.

    Parameters
    ----------
    points : array_like, shape (n + 1, dim)
        Keys, at least 2; the domain is ``[0, n]`` (or the ``times``).
    tension, continuity, bias : float or array_like of shape (n + 1,)
        Each in ``[-1, 1]``.
    times : array_like, optional
        Parameters of the keys.
    """

    def __init__(
        self,
        points: Any,
        tension: Any = 0.0,
        continuity: Any = 0.0,
        bias: Any = 0.0,
        times: Any = None,
    ):
        points = as_points(points, "points", min_count=2)
        count = len(points)
        self._build(
            points,
            as_tcb(tension, "tension", count),
            as_tcb(continuity, "continuity", count),
            as_tcb(bias, "bias", count),
            as_knots(times, count),
        )

    def _build(
        self, points: np.ndarray, tension: Any = 0.0, continuity: Any = 0.0, bias: Any = 0.0,
        times: np.ndarray | None = None,
    ) -> None:
        count = len(points)
        knots = np.arange(float(count)) if times is None else times
        self._tension, self._continuity, self._bias = (
            _frozen(np.broadcast_to(value, (count,))) for value in (tension, continuity, bias)
        )
        T, C, B = self._tension[:, None], self._continuity[:, None], self._bias[:, None]
        before, after = _chords(points, knots)
        outgoing = (1 - T) * ((1 + B) * (1 + C) * before + (1 - B) * (1 - C) * after) / 2
        incoming = (1 - T) * ((1 + B) * (1 - C) * before + (1 - B) * (1 + C) * after) / 2
        super()._build(hermite_segments(points, outgoing, incoming, knots), knots, points)

    @property
    def tension(self) -> np.ndarray:
        """Tension ``T`` at each key (read-only)."""
        return self._tension

    @property
    def continuity(self) -> np.ndarray:
        """Continuity ``C`` at each key (read-only)."""
        return self._continuity

    @property
    def bias(self) -> np.ndarray:
        """Bias ``B`` at each key (read-only)."""
        return self._bias


def _chords(points: np.ndarray, knots: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Difference quotients before and after each point, with mirrored ends."""
    quotients = np.diff(points, axis=0) / np.diff(knots)[:, None]
    before = np.vstack([quotients[:1], quotients])
    after = np.vstack([quotients, quotients[-1:]])
    return before, after


class CatmullRom(PiecewisePolynomial):
    """Catmull-Rom spline: interpolating, C1, tangent ``(p_{i+1} - p_{i-1}) / 2``.

    Uniform keys use the lecture's engine with ``M_CR`` on the groups
    ``(p_{i-1}, p_i, p_{i+1}, p_{i+2})``; the missing neighbours at the ends
    are the mirrored points ``2 p_0 - p_1`` and ``2 p_n - p_{n-1}``, so the
    end tangents are the end chords. ``n + 1`` points run on ``[0, n]``.
    With ``times``, the tangents are the mean of the two difference
    quotients around each key (Kochanek-Bartels with ``T = C = B = 0``).
    """

    def __init__(self, points: Any, times: Any = None):
        points = as_points(points, "points", min_count=2)
        self._build(points, None if times is None else as_knots(times, len(points)))

    def _build(self, points: np.ndarray, times: np.ndarray | None = None) -> None:
        if times is not None:
            before, after = _chords(points, times)
            tangents = (before + after) / 2
            coefficients = hermite_segments(points, tangents, tangents, times)
            knots = times
        else:
            knots = np.arange(float(len(points)))
            first, last = 2 * points[:1] - points[1:2], 2 * points[-1:] - points[-2:-1]
            padded = np.vstack([first, points, last])
            coefficients = segment_coefficients(M_CR, point_groups(padded, 1))
        super()._build(coefficients, knots, points)
