"""The curve types of the lecture by name: one registry for every factory.

A kind name means one curve class with fixed options, everywhere in the
library: the editors' dropdowns, keyframe interpolation, key files.

==================  ============================================  ===========
name                curve                                         times
==================  ============================================  ===========
linear              :class:`~splinekit.LinearSpline`              per point
polynomial          :class:`~splinekit.PolynomialCurve`           per point
piecewise-cubic     :class:`~splinekit.PiecewiseCubic`            span
bezier              :class:`~splinekit.Bezier`                    none
bezier-spline       :class:`~splinekit.BezierSpline`              span
b-spline            :class:`~splinekit.BSpline`                   span
b-spline-tripled    ``BSpline(points, repeat_ends=True)``         span
natural             :class:`~splinekit.NaturalSpline`             per point
catmull-rom         :class:`~splinekit.CatmullRom`                per point
kochanek-bartels    :class:`~splinekit.KochanekBartels`           per point
==================  ============================================  ===========

``times`` is how a kind takes parameters for its points: "per point"
kinds pass ``r(times[i]) = p_i`` (or are shaped by them); "span" kinds keep
their shape and spread their segments evenly over ``[times[0],
times[-1]]``; a Bézier curve runs on ``[0, 1]``.

Every kind is linear in its points: :func:`kind_weights` gives the matrix
``W`` of a kind's curve at given parameters, ``r(t_k) = sum_j W_kj p_j``.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Any

import numpy as np

from ._validation import as_choice, as_increasing
from .bezier import Bezier, BezierSpline
from .bspline import BSpline
from .curve import Curve
from .hermite import CatmullRom, KochanekBartels
from .language import text
from .linear import LinearSpline
from .natural import NaturalSpline
from .polynomial import PiecewiseCubic, PolynomialCurve
from .segments import PiecewisePolynomial
from .weights import curve_weights

__all__ = ["KINDS", "CurveKind", "curve_kind", "kind_label", "kind_weights", "make_curve"]

PER_POINT, SPAN, NONE = "per point", "span", "none"

#: Options a kind may take, with their neutral values.
OPTIONS = {"tension": 0.0, "continuity": 0.0, "bias": 0.0, "repeat_ends": False}


@dataclass(frozen=True)
class CurveKind:
    """One curve type: its name, its label in a dropdown, its class, the
    options it always gets (``fixed``) and may get (``options``), and how
    it takes ``times`` (:data:`PER_POINT`, :data:`SPAN` or :data:`NONE`)."""

    name: str
    label: str
    cls: type[Curve]
    times: str = PER_POINT
    options: tuple[str, ...] = ()
    fixed: Mapping[str, Any] = field(default_factory=dict)

    def make(self, points: Any, times: Any = None, *, check: bool = True,
             **options: Any) -> Curve:
        """The curve of this kind on ``points`` (see :func:`make_curve`)."""
        unknown = sorted(set(options) - set(OPTIONS))
        if unknown:
            raise TypeError(
                f"{', '.join(unknown)} is not an option of a curve kind; options are "
                f"{', '.join(OPTIONS)}"
            )
        arguments = {name: options[name] for name in self.options if name in options}
        arguments.update(self.fixed)
        if times is not None and self.times == NONE:
            raise ValueError(f"a {self.name!r} curve runs on [0, 1] and takes no times")
        if times is not None and self.times == PER_POINT:
            arguments["times"] = times
        curve = self.cls(points, **arguments) if check else self.cls._checked(points, **arguments)
        if times is not None and self.times == SPAN:
            if check:
                times = as_increasing(times, "times", count=len(curve.points))
            span = np.linspace(times[0], times[-1], curve.segments + 1)
            curve = PiecewisePolynomial._checked(curve.coefficients, span, curve.points)
        return curve


KINDS: Mapping[str, CurveKind] = MappingProxyType({kind.name: kind for kind in (
    CurveKind("linear", "linear (straight segments)", LinearSpline),
    CurveKind("polynomial", "polynomial (one, degree n-1)", PolynomialCurve),
    CurveKind("piecewise-cubic", "piecewise cubic (M_I)", PiecewiseCubic, SPAN),
    CurveKind("bezier", "Bézier (one, degree n-1)", Bezier, NONE),
    CurveKind("bezier-spline", "Bézier spline (M_B)", BezierSpline, SPAN),
    CurveKind("b-spline", "B-spline (M_S)", BSpline, SPAN, ("repeat_ends",)),
    CurveKind("b-spline-tripled", "B-spline, tripled ends", BSpline, SPAN,
              fixed=MappingProxyType({"repeat_ends": True})),
    CurveKind("natural", "natural spline", NaturalSpline),
    CurveKind("catmull-rom", "Catmull-Rom (M_CR)", CatmullRom),
    CurveKind("kochanek-bartels", "Kochanek-Bartels (TCB)", KochanekBartels,
              options=("tension", "continuity", "bias")),
)})
"""Every curve kind by name, in the lecture's order."""


def kind_label(name: Any) -> str:
    """The label of the kind ``name`` in the current language (the English
    one is :attr:`CurveKind.label`); ``ValueError`` naming the kinds if unknown."""
    kind = curve_kind(name)
    labels = {
        "linear": text("linear (straight segments)"),
        "polynomial": text("polynomial (one, degree n-1)"),
        "piecewise-cubic": text("piecewise cubic (M_I)"),
        "bezier": text("Bézier (one, degree n-1)"),
        "bezier-spline": text("Bézier spline (M_B)"),
        "b-spline": text("B-spline (M_S)"),
        "b-spline-tripled": text("B-spline, tripled ends"),
        "natural": text("natural spline"),
        "catmull-rom": text("Catmull-Rom (M_CR)"),
        "kochanek-bartels": text("Kochanek-Bartels (TCB)"),
    }
    return labels.get(kind.name, kind.label)


def curve_kind(name: Any) -> CurveKind:
    """The registry entry for ``name``; ``ValueError`` naming the kinds if unknown."""
    return KINDS[as_choice(name, "kind", tuple(KINDS))]


def make_curve(kind: str, points: Any, times: Any = None, *, check: bool = True,
               **options: Any) -> Curve:
    """The curve of kind ``kind`` (a name of :data:`KINDS`) on ``points``.

    Parameters
    ----------
    kind : str
    points : array_like, shape (n, dim)
    times : array_like, shape (n,), optional
        Parameters of the points (see the table in :mod:`splinekit.kinds`).
    check : bool, default True
        ``False`` is the trusted path for inputs checked already: ``points``
        an ``(n, dim)`` float array the kind accepts, ``times`` increasing
        floats, the options valid; nothing is tested again.
    **options
        ``tension``, ``continuity``, ``bias`` (Kochanek-Bartels),
        ``repeat_ends`` (B-spline). A kind ignores the options it does not
        take, so the same controls can stay while the kind changes.
    """
    entry = curve_kind(kind) if check else KINDS[kind]
    return entry.make(points, times, check=check, **options)


def kind_weights(kind: str, count: int, t: Any, derivative: int = 0, **options: Any) -> np.ndarray:
    """``W`` with ``make_curve(kind, P, **options)(t, derivative) == W @ P``
    for every ``P`` of ``count`` points: the basis functions of the kind at
    the parameters ``t`` (:func:`splinekit.weights.curve_weights`).

    Examples
    --------
    >>> W = kind_weights("bezier", 4, [0.25])     # the Bernstein polynomials
    >>> np.allclose(W, sk.bernstein(3, 0.25))     # at t = 0.25
    True
    """
    entry = curve_kind(kind)
    return curve_weights(lambda points: entry.make(points, **options), count, t, derivative)
