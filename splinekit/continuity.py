"""How smooth a piecewise curve is at its joints."""

from __future__ import annotations

import numpy as np

from ._validation import as_count
from .curve import Curve
from .segments import PiecewisePolynomial

__all__ = ["continuity"]


def continuity(curve: Curve, orders: int = 3) -> np.ndarray:
    """Jumps of the derivatives at the interior joints.

    Entry ``[j, d]`` is ``|r_{j}^(d)(end) - r_{j+1}^(d)(start)|``, the length
    of the jump of the ``d``-th derivative (with respect to the global
    parameter) where segment ``j`` meets segment ``j + 1``. A curve is
    ``C^k`` at a joint when the entries ``0..k`` vanish (up to rounding).

    Parameters
    ----------
    curve : Curve
        Any curve of the library; a curve of one piece has no joints.
    orders : int, default 3
        Number of derivative orders to report: 0, 1, 2 by default.

    Returns
    -------
    ndarray, shape (interior joints, orders)
    """
    if not isinstance(curve, Curve):
        raise TypeError(f"curve must be a splinekit curve, got {type(curve).__name__}")
    orders = as_count(orders, "orders", minimum=1, what=" (derivative orders 0..orders-1)")
    if not isinstance(curve, PiecewisePolynomial) or curve.segments < 2:
        return np.zeros((0, orders))
    joints = curve.segments - 1
    left = np.arange(joints)
    jumps = np.empty((joints, orders))
    for d in range(orders):
        end = curve.evaluate_segment(left, np.ones(joints), d)
        start = curve.evaluate_segment(left + 1, np.zeros(joints), d)
        jumps[:, d] = np.linalg.norm(end - start, axis=1)
    return jumps
