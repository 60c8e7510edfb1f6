"""Curve evaluation: splinekit's engine against scipy and the bezier package."""

from __future__ import annotations

import numpy as np

import splinekit as sk
from benchmarks._harness import Case


def cases(quick: bool) -> list[Case]:
    from scipy.interpolate import BSpline, CubicSpline

    n = 2_000 if quick else 1_000_000
    rng = np.random.default_rng(1)
    points = rng.normal(size=(20, 2))
    result = []

    ours = sk.BSpline(points)
    reference = BSpline(np.arange(-3.0, 21.0), points, 3)
    t = rng.uniform(*ours.domain, n)
    error = np.abs(ours(t[:1000]) - reference(t[:1000])).max()
    result.append(Case(
        f"uniform B-spline, 20 points, {n:,} parameters", lambda: ours(t),
        lambda: reference(t), "scipy BSpline", ">= 2x", f"max diff {error:.1e}",
    ))

    try:
        from geomdl import BSpline as GeomdlBSpline
    except ImportError:
        GeomdlBSpline = None
    if GeomdlBSpline is not None:
        # geomdl evaluates point by point in Python: fewer parameters, compared per point
        few = t[: 200 if quick else 20_000]
        peer_curve = GeomdlBSpline.Curve(normalize_kv=False)
        peer_curve.degree = 3
        peer_curve.ctrlpts = points.tolist()
        peer_curve.knotvector = list(np.arange(-3.0, 21.0))
        listed = few.tolist()
        error = np.abs(ours(few[:500]) - np.array(peer_curve.evaluate_list(listed[:500]))).max()
        result.append(Case(
            "uniform B-spline, 20 points, per parameter", lambda: ours(t),
            lambda: peer_curve.evaluate_list(listed), "geomdl evaluate_list", "",
            f"splinekit on {n:,}, geomdl on {few.size:,} parameters; max diff {error:.1e}",
            per=n, peer_per=few.size, unit="ns", repeats=3,
        ))

    natural = sk.NaturalSpline(points)
    cubic = CubicSpline(np.arange(20.0), points, bc_type="natural")
    t2 = rng.uniform(*natural.domain, n)
    error = np.abs(natural(t2[:1000]) - cubic(t2[:1000])).max()
    result.append(Case(
        f"natural spline, 20 points, {n:,} parameters", lambda: natural(t2),
        lambda: cubic(t2), "scipy CubicSpline", ">= 1.0x", f"max diff {error:.1e}",
    ))

    try:
        import bezier
    except ImportError:
        bezier = None
    control = rng.normal(size=(4, 2))
    curve = sk.Bezier(control)
    t3 = rng.uniform(0.0, 1.0, n)
    if bezier is not None:
        peer = bezier.Curve(np.asfortranarray(control.T), degree=3)
        error = np.abs(curve(t3[:1000]) - peer.evaluate_multi(t3[:1000]).T).max()
        result.append(Case(
            f"cubic Bezier, {n:,} parameters", lambda: curve(t3),
            lambda: peer.evaluate_multi(t3), "bezier evaluate_multi", ">= 0.67x",
            f"max diff {error:.1e}",
        ))
    return result
