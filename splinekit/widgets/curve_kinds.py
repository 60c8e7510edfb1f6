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

from .. import kinds as registry
from ..bezier import Bezier
from ..curve import Curve
from ..polynomial import PiecewiseCubic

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
    trusted : callable, optional
        Like ``build``, without checking its input again: for points and
        options this kind has accepted already (the registry's
        ``check=False`` path). Without it ``build`` is used.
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
    trusted: Callable[..., Curve] | None = None

    def allows(self, count: int) -> bool:
        return count >= self.minimum and (count - self.minimum) % self.step == 0

    def counts(self) -> str:
        """The allowed counts, in words."""
        if self.step == 3:
            return "3k+1 points (4, 7, 10, ...)"
        return f"at least {self.minimum} points"


def _editor_kind(name: str, **facts: Any) -> CurveKind:
    """The registry's kind ``name`` (:mod:`splinekit.kinds`: its class, its
    options, its label) with what the editor must know of it besides."""
    def build(points: Any, tension: float = 0.0, continuity: float = 0.0, bias: float = 0.0,
              check: bool = True):
        return registry.make_curve(name, points, tension=tension, continuity=continuity,
                                   bias=bias, check=check)

    def trusted(points: Any, tension: float = 0.0, continuity: float = 0.0, bias: float = 0.0):
        return build(points, tension, continuity, bias, check=False)

    return CurveKind(registry.KINDS[name].label, build, trusted=trusted, **facts)


#: The lecture's curve types: key -> kind (every kind of the registry but the
#: straight segments).
KINDS: dict[str, CurveKind] = {
    "polynomial": _editor_kind("polynomial"),
    "piecewise-cubic": _editor_kind("piecewise-cubic", minimum=4, step=3,
                                    split=_split_interpolating),
    "bezier": _editor_kind("bezier"),
    "bezier-spline": _editor_kind("bezier-spline", minimum=4, step=3, split=_split_bezier),
    "b-spline": _editor_kind("b-spline", minimum=4),
    "b-spline-tripled": _editor_kind("b-spline-tripled"),
    "natural": _editor_kind("natural"),
    "catmull-rom": _editor_kind("catmull-rom"),
    "kochanek-bartels": _editor_kind("kochanek-bartels"),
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
