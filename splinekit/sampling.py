"""Sampling a curve: uniform parameter steps versus constant speed
(syllabus section 6, "uniform parameter intervals" versus "constant speed")."""

from __future__ import annotations

from typing import Any

import numpy as np

from ._validation import as_choice, as_count
from .arclength import TABLE_STEPS
from .curve import Curve
from .motion import as_motion
from .speed import ConstantSpeed

__all__ = ["sample"]

STRATEGIES = ("parameter", "arc-length")


def sample(
    curve: Curve,
    n: int,
    by: str = "parameter",
    motion: Any = None,
    *,
    steps: int = TABLE_STEPS,
    return_parameters: bool = False,
) -> np.ndarray | tuple[np.ndarray, np.ndarray]:
    """``n`` points on a curve at evenly spaced times ``tau_k = k / (n - 1)``.

    - ``by="parameter"``: ``t_k = t_0 + r(tau_k) (t_end - t_0)``, uniform
      parameter steps (with the default ``r(tau) = tau``); on most curves
      the points bunch where the curve is slow.
    - ``by="arc-length"``: the point whose arc length from the start is
      ``r(tau_k) * length`` (:class:`~splinekit.ConstantSpeed`), so
      without a motion curve the points are evenly spaced along the curve.

    Parameters
    ----------
    curve : Curve
    n : int
        Number of samples, >= 2 (both ends included).
    by : {"parameter", "arc-length"}
    motion : callable, optional
        Distance-time curve ``r`` (see :mod:`splinekit.motion`); default
        constant speed.
    steps : int, default 8
        ``by="arc-length"``: rows per segment of the arc-length table the
        exact inverse starts from (:data:`~splinekit.arclength.TABLE_STEPS`).
    return_parameters : bool, default False
        Also return the curve parameters ``t_k``.

    Returns
    -------
    points : ndarray, shape (n, dim)
    t : ndarray, shape (n,), only with ``return_parameters=True``
    """
    if not isinstance(curve, Curve):
        raise TypeError(
            f"curve must be a splinekit curve (e.g. splinekit.BSpline(points)), got "
            f"{type(curve).__name__}"
        )
    n = as_count(n, "n", minimum=2, what=" (number of samples, both ends included)")
    by = as_choice(by, "by", STRATEGIES)
    times = np.linspace(0.0, 1.0, n)
    if by == "parameter":
        start, end = curve.domain
        fraction = np.asarray(as_motion(motion)(times), dtype=float)
        t = np.clip((1.0 - fraction) * start + fraction * end, start, end)
    else:
        speed = ConstantSpeed(curve, motion, steps=steps)
        t = np.asarray(speed.parameter(times, check=False), dtype=float)
    points = curve(t, check=False)
    return (points, t) if return_parameters else points
