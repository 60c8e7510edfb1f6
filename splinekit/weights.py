"""Curves as weighted sums of their control points: ``r(t) = sum_j w_j(t) p_j``.

Every curve of the lecture is *linear in its control points* (for fixed
parameters, times and T/C/B): doubling the points doubles the curve, and the
curve of ``P + Q`` is the curve of ``P`` plus the curve of ``Q``. So its
samples are a matrix product

.. math::  r(t_k) = \\sum_j W_{kj} \\, p_j, \\qquad R = W P,

where column ``j`` of ``W`` is the curve of the *unit point* ``e_j`` (point
``j`` at 1, every other point at 0). For one cubic segment ``W`` is the
lecture's blending functions ``b(t) = M u(t)`` at the sample parameters; for
a whole spline it is its basis functions (for a B-spline the shifted
``B_i(t)``). Nothing here knows a formula: :func:`linear_weights` runs the
curve's own construction on unit points, in as many coordinates at a time as
the curves accept (up to three), so ``W`` is exactly what the library
computes.

A live figure uses this to let the browser redraw a curve on every pointer
move as ``W @ P`` without asking Python (see :mod:`splinekit.widgets.live`).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from ._validation import as_count

__all__ = ["curve_weights", "is_linear", "linear_weights"]

#: Coordinates per evaluation: the curves take points of dimension 1, 2 or 3.
_BATCH = 3


def linear_weights(construction: Callable[[np.ndarray], Any], count: int) -> np.ndarray:
    """The matrix ``W`` with ``construction(P) == W @ P`` for a linear construction.

    Parameters
    ----------
    construction : callable
        Takes control points of shape ``(count, dim)`` (``dim`` 1, 2 or 3)
        and returns values of shape ``(m, dim)`` (or ``(dim,)`` for one
        value), each coordinate computed from the same coordinate of the
        points, and linearly: a curve at fixed parameters, its derivative, a
        de Casteljau level, ...
    count : int
        Number of control points.

    Returns
    -------
    ndarray, shape (m, count)
        Column ``j`` is ``construction(e_j)``: the construction run on unit
        points, three columns per call (point ``j`` is ``e_j`` in the first
        coordinate, ``e_{j+1}`` in the second, ...).
    """
    count = as_count(count, "count", minimum=1)
    if not callable(construction):
        raise TypeError(f"construction must be callable, got {type(construction).__name__}")
    unit = np.eye(count)
    columns = []
    for first in range(0, count, _BATCH):
        block = unit[:, first : first + _BATCH]
        values = np.atleast_2d(np.asarray(construction(block), dtype=float))
        if values.shape[-1] != block.shape[1]:
            raise ValueError(
                f"construction must return one value per coordinate ({block.shape[1]}), got "
                f"shape {values.shape}"
            )
        columns.append(values)
    return np.hstack(columns)


def curve_weights(
    build: Callable[[np.ndarray], Any], count: int, t: Any, derivative: int = 0
) -> np.ndarray:
    """``W`` with ``build(P)(t, derivative) == W @ P``: the basis functions of
    the curve type ``build`` (points -> curve) at the parameters ``t``.

    Examples
    --------
    >>> W = curve_weights(sk.CatmullRom, len(P), np.linspace(0, len(P) - 1, 200))
    >>> np.allclose(W @ P, sk.CatmullRom(P)(np.linspace(0, len(P) - 1, 200)))
    True
    >>> W = curve_weights(sk.Bezier, 4, [0.25])      # one row: the Bernstein
    >>> np.allclose(W, sk.bernstein(3, 0.25))         # polynomials at t = 0.25
    True
    """
    values = np.atleast_1d(np.asarray(t, dtype=float))
    return linear_weights(lambda points: build(points)(values, derivative), count)


def is_linear(
    construction: Callable[[np.ndarray], Any], points: Any, weights: np.ndarray | None = None,
    tolerance: float = 1e-9,
) -> bool:
    """Whether ``construction(points) == W @ points`` (up to ``tolerance``,
    relative to the size of the values): a check of ``W`` on one set of
    points. A construction that depends on the points themselves (a
    chord-length parametrisation, a convex hull) fails it for almost any
    points."""
    points = np.asarray(points, dtype=float)
    if weights is None:
        try:
            weights = linear_weights(construction, len(points))
        except ValueError:  # not even defined on unit points (e.g. they must differ)
            return False
    expected = np.atleast_2d(np.asarray(construction(points), dtype=float))
    if weights.shape[0] != expected.shape[0] or weights.shape[1] != len(points):
        return False
    got = weights @ points
    scale = max(1.0, float(np.max(np.abs(expected), initial=0.0)))
    return bool(np.all(np.abs(got - expected) <= tolerance * scale))
