"""The curve types a CurveEditor offers, with what the editor must know of each.

A :class:`CurveKind` builds its curve from the control points (and T, C, B)
and says

- whether the curve is **linear** in its points (``curve(P) = W @ P`` with
  ``W`` independent of ``P``): every type of the lecture is, so the page
  draws it as ``W @ P`` while the points move; a type that is not (a
  parametrisation that depends on the points, e.g. chord-length keys) is
  drawn from the kernel's updates instead;
- which **point counts** it takes: ``minimum + step * k`` (3k+1 for a
  Bézier spline and piecewise cubics, at least 4 for a B-spline), so that
  adding and removing points keeps the rule or refuses with a message;
- for types of 3k+1 points, how to **split a piece** in two (three new
  points, the same curve), which is how a point is added to them.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..bezier import Bezier, BezierSpline
from ..bspline import BSpline
from ..curve import Curve
from ..hermite import CatmullRom, KochanekBartels
from ..natural import NaturalSpline
from ..polynomial import PiecewiseCubic, PolynomialCurve

__all__ = ["CURVE_KINDS", "KINDS", "MAX_POINTS", "CurveKind", "make_curve"]

#: Most control points an editor takes (a polynomial of degree 24 is
#: already far beyond what it shows well).
MAX_POINTS = 25


def _split_bezier(points: np.ndarray, piece: int, u: float) -> np.ndarray:
    """Piece ``piece`` of a Bézier spline split at local ``u`` by de
    Casteljau: the two halves are again cubic Bézier pieces, same curve."""
    group = points[3 * piece : 3 * piece + 4]
    left, right = Bezier(group).split(u)
    return np.vstack([points[: 3 * piece], left.points, right.points[1:],
                      points[3 * piece + 4 :]])


def _split_interpolating(points: np.ndarray, piece: int, u: float) -> np.ndarray:
    """Piece ``piece`` of a piecewise cubic (through its four points at
    ``t' = 0, 1/3, 2/3, 1``) split at ``u``: each half is the same cubic,
    given by its values at the thirds of its own interval."""
    curve = PiecewiseCubic(points)
    thirds = np.array([1.0, 2.0]) / 3.0
    left = curve.evaluate_segment(np.full(2, piece), u * thirds)
    joint = curve.evaluate_segment(piece, u)
    right = curve.evaluate_segment(np.full(2, piece), u + (1.0 - u) * thirds)
    return np.vstack([points[: 3 * piece + 1], left, joint[None], right,
                      points[3 * piece + 3 :]])


@dataclass(frozen=True)
class CurveKind:
    """One curve type of the editor.

    Parameters
    ----------
    label : str
        What the dropdown shows.
    build : callable
        ``build(points, tension, continuity, bias) -> Curve``.
    linear : bool
        The curve is ``W @ P`` for a ``W`` independent of the points.
    minimum, step : int
        Point counts allowed: ``minimum, minimum + step, ...``.
    split : callable, optional
        For ``step == 3``: ``split(points, piece, u) -> points`` puts three
        new points into piece ``piece`` at local ``u`` without changing the
        curve.
    """

    label: str
    build: Callable[..., Curve]
    linear: bool = True
    minimum: int = 2
    step: int = 1
    split: Callable[[np.ndarray, int, float], np.ndarray] | None = None

    def allows(self, count: int) -> bool:
        return count >= self.minimum and (count - self.minimum) % self.step == 0

    def counts(self) -> str:
        """The allowed counts, in words."""
        if self.step == 3:
            return "3k+1 points (4, 7, 10, ...)"
        return f"at least {self.minimum} points"


def _kb(points: Any, tension: float = 0.0, continuity: float = 0.0, bias: float = 0.0):
    return KochanekBartels(points, tension, continuity, bias)


#: The lecture's curve types: key -> kind.
KINDS: dict[str, CurveKind] = {
    "polynomial": CurveKind("polynomial (one, degree n-1)", lambda p, *_: PolynomialCurve(p)),
    "piecewise-cubic": CurveKind("piecewise cubic (M_I)", lambda p, *_: PiecewiseCubic(p),
                                 minimum=4, step=3, split=_split_interpolating),
    "bezier": CurveKind("Bézier (one, degree n-1)", lambda p, *_: Bezier(p)),
    "bezier-spline": CurveKind("Bézier spline (M_B)", lambda p, *_: BezierSpline(p),
                               minimum=4, step=3, split=_split_bezier),
    "b-spline": CurveKind("B-spline (M_S)", lambda p, *_: BSpline(p), minimum=4),
    "b-spline-tripled": CurveKind("B-spline, tripled ends",
                                  lambda p, *_: BSpline(p, repeat_ends=True)),
    "natural": CurveKind("natural spline", lambda p, *_: NaturalSpline(p)),
    "catmull-rom": CurveKind("Catmull-Rom (M_CR)", lambda p, *_: CatmullRom(p)),
    "kochanek-bartels": CurveKind("Kochanek-Bartels (TCB)", _kb),
}

#: Curve types: key -> label shown in the dropdown.
CURVE_KINDS = {key: kind.label for key, kind in KINDS.items()}


def make_curve(
    kind: str, points: Any, tension: float = 0.0, continuity: float = 0.0, bias: float = 0.0
):
    """The curve of type ``kind`` (a key of :data:`CURVE_KINDS`) on ``points``."""
    if kind not in KINDS:
        raise ValueError(f"kind must be one of {', '.join(CURVE_KINDS)}; got {kind!r}")
    return KINDS[kind].build(points, tension, continuity, bias)
