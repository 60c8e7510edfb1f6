"""Curve evaluation: splinekit's engine against scipy, geomdl and the bezier package.

Every case runs twice in the same run: on sorted parameters (what
``np.linspace`` and the figures give) and on the same number of parameters
in random order. Peers evaluate the identical curve: scipy ``PPoly`` is
built from splinekit's own coefficients (rescaled to its unnormalized local
variable), ``CubicSpline`` and scipy ``BSpline`` from the same points.

Targets (peer time / splinekit time): every piecewise cubic >= 1.5x against
``PPoly`` / ``CubicSpline`` and >= 2.5x against scipy ``BSpline``; a
degree-10 Bézier curve within 1.5x of the bezier package (>= 0.67x); the
uniform-grid path (``curve.on_grid``: n samples per segment, what a figure
draws) within 2x of the memory-bandwidth limit, measured as writing a fresh
array of the same size once (>= 0.5x).
"""

from __future__ import annotations

import numpy as np

import splinekit as sk
from benchmarks._harness import Case

ORDERS = ("sorted", "random")


def _parameters(rng, domain, n):
    sorted_t = np.linspace(*domain, n)
    return {"sorted": sorted_t, "random": rng.permutation(sorted_t)}


def _ppoly(curve):
    """scipy PPoly of the same curve: powers of (t - t_i), highest first."""
    from scipy.interpolate import PPoly

    widths = curve.widths
    order = curve.coefficients.shape[1]
    scaled = curve.coefficients / (widths[:, None, None] ** np.arange(order)[None, :, None])
    return PPoly(np.ascontiguousarray(scaled.transpose(1, 0, 2)[::-1]), curve.knots)


def _difference(ours, peer, t):
    probe = t[:1000]
    return np.abs(ours(probe) - np.asarray(peer(probe))).max()


def _pair(name, ours, peer, peer_name, target, domain, n, rng, **options):
    """The case on sorted and on random parameters."""
    cases = []
    for order, t in _parameters(rng, domain, n).items():
        error = _difference(ours, peer, t)
        cases.append(Case(
            f"{name}, {n:,} {order} parameters", lambda ours=ours, t=t: ours(t),
            lambda peer=peer, t=t: peer(t), peer_name, target, f"max diff {error:.1e}",
            **options,
        ))
    return cases


def cases(quick: bool) -> list[Case]:
    from scipy.interpolate import BSpline, CubicSpline

    n = 2_000 if quick else 1_000_000
    rng = np.random.default_rng(1)
    points = rng.normal(size=(20, 2))
    times = np.cumsum(rng.uniform(0.5, 1.5, 20))
    result = []

    ours = sk.BSpline(points)
    reference = BSpline(np.arange(-3.0, 21.0), points, 3)
    result += _pair("uniform B-spline, 20 points", ours, reference, "scipy BSpline",
                    ">= 2.5x", ours.domain, n, rng)
    natural = sk.NaturalSpline(points, times=times)
    cubic = CubicSpline(times, points, bc_type="natural")
    result += _pair("natural spline, 20 points, times", natural, cubic, "scipy CubicSpline",
                    ">= 1.5x", natural.domain, n, rng)

    cubics = {
        "uniform B-spline": ours,
        "B-spline, tripled ends": sk.BSpline(points, repeat_ends=True),
        "natural spline": sk.NaturalSpline(points),
        "Catmull-Rom": sk.CatmullRom(points),
        "Catmull-Rom, times": sk.CatmullRom(points, times=times),
        "Kochanek-Bartels": sk.KochanekBartels(points, tension=0.3, bias=-0.2),
        "Hermite": sk.Hermite(points, rng.normal(size=(20, 2))),
        "Bezier spline": sk.BezierSpline(points[:19]),
        "piecewise cubic (M_I)": sk.PiecewiseCubic(points[:19]),
    }
    for name, curve in cubics.items():
        result += _pair(f"{name} ({curve.segments} segments)", curve, _ppoly(curve),
                        "scipy PPoly, same coefficients", ">= 1.5x", curve.domain, n, rng)

    try:
        from geomdl import BSpline as GeomdlBSpline
    except ImportError:
        GeomdlBSpline = None
    if GeomdlBSpline is not None:
        # geomdl evaluates point by point in Python: fewer parameters, compared per point
        t = rng.uniform(*ours.domain, n)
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

    try:
        import bezier
    except ImportError:
        bezier = None
    if bezier is not None:
        for degree, target in ((3, ">= 0.67x"), (10, ">= 0.67x (within 1.5x)")):
            control = rng.normal(size=(degree + 1, 2))
            curve = sk.Bezier(control)
            peer = bezier.Curve(np.asfortranarray(control.T), degree=degree)
            result += _pair(
                f"Bezier degree {degree}", curve, lambda t, peer=peer: peer.evaluate_multi(t).T,
                "bezier evaluate_multi", target, (0.0, 1.0), n, rng,
            )

    # the uniform grid: n samples per segment, one product per coordinate
    for name in ("natural spline", "Catmull-Rom"):
        curve = cubics[name]
        per_segment = -(-n // curve.segments)
        size = curve.segments * per_segment + 1
        grid = curve.parameter_grid(per_segment)
        error = np.abs(curve.on_grid(per_segment) - curve(grid)).max()
        result.append(Case(
            f"{name}: on_grid, {per_segment:,} per segment ({size:,} 2-D points)",
            lambda curve=curve, per_segment=per_segment: curve.on_grid(per_segment),
            lambda size=size: np.empty((size, 2)).fill(1.0),
            "memory: a fresh array of the result's size written once", ">= 0.5x",
            f"max diff to curve(grid) {error:.1e}",
        ))
    return result
