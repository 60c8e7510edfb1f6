"""Arc length and constant speed: splinekit against the `splines` package and scipy.

- ConstantSpeed per point against ``splines.UnitSpeedAdapter`` on the same
  Catmull-Rom curve (``splines.CatmullRom`` with the end tangents set to the
  end chords, which is splinekit's mirrored-end convention; the curves are
  compared numerically first). Both are asked for the point at the same arc
  lengths, and both answers are compared with a reference built from
  ``scipy.integrate.quad`` (tight tolerances) and ``scipy.optimize.brentq``.
- building the arc-length table against the same table from ``quad`` per row,
- ``arc_length`` against ``quad`` per knot interval, for the whole curve and
  for many end parameters at once.
"""

from __future__ import annotations

import numpy as np

import splinekit as sk
from benchmarks._harness import Case

# quad's relative tolerance must exceed 50 machine epsilons: the reference
# uses nearly that, the timed peer rows 1e-13 (splinekit reaches ~1e-15)
QUAD_RTOL = 2e-14
PEER_RTOL = 1e-13


def _speed_function(curve):
    return lambda x: float(np.linalg.norm(curve(x, derivative=1)))


def _reference(curve, s_values):
    """Points at arc lengths ``s``: quad per knot interval, brentq for t."""
    from scipy.integrate import quad
    from scipy.optimize import brentq

    speed = _speed_function(curve)
    knots = curve.knots
    lengths = [
        quad(speed, a, b, epsabs=0, epsrel=QUAD_RTOL, limit=200)[0]
        for a, b in zip(knots[:-1], knots[1:], strict=True)
    ]
    cumulative = np.r_[0.0, np.cumsum(lengths)]
    points = []
    for s in s_values:
        i = int(np.clip(np.searchsorted(cumulative, s) - 1, 0, len(lengths) - 1))

        def residual(t, i=i, s=s):
            return cumulative[i] + quad(speed, knots[i], t, epsabs=0, epsrel=QUAD_RTOL)[0] - s

        low, high = residual(knots[i]), residual(knots[i + 1])
        if low >= 0:
            t = knots[i]
        elif high <= 0:
            t = knots[i + 1]
        else:
            t = brentq(residual, knots[i], knots[i + 1], xtol=1e-15, rtol=8.9e-16)
        points.append(curve(t))
    return np.array(points), float(cumulative[-1])


def cases(quick: bool) -> list[Case]:
    import splines
    from scipy.integrate import quad

    rng = np.random.default_rng(5)
    points = rng.normal(size=(12, 2)) * 10
    ours_curve = sk.CatmullRom(points)
    ends = ([*(points[1] - points[0])], [*(points[-1] - points[-2])])
    peer_curve = splines.CatmullRom(points, endconditions=ends)
    check = np.linspace(*ours_curve.domain, 2001)
    curve_difference = np.abs(ours_curve(check) - peer_curve.evaluate(check)).max()

    n_ours = 2_000 if quick else 200_000
    n_peer = 1 if quick else 20
    n_reference = 2 if quick else 20
    table_steps = 8 if quick else 64

    speed = sk.ConstantSpeed(ours_curve)
    adapter = splines.UnitSpeedAdapter(peer_curve)
    peer_length = adapter.grid[-1]
    times = rng.uniform(0.0, 1.0, n_ours)
    # the same absolute arc lengths for both, just inside the end (RECIPES)
    s_sample = np.r_[rng.uniform(0.0, 1.0, max(n_peer, n_reference) - 1), 1 - 1e-9]
    s_sample = s_sample * speed.length
    s_peer = np.minimum(s_sample[:n_peer], peer_length * (1 - 1e-12))
    reference, length = _reference(ours_curve, s_sample)
    ours_error = np.abs(speed(s_sample / speed.length) - reference).max() / length
    peer_error = np.abs(adapter.evaluate(s_peer) - reference[:n_peer]).max() / length
    result = [
        Case(
            f"ConstantSpeed per point, Catmull-Rom 12 points ({n_ours:,} vs {n_peer} points)",
            lambda: speed(times),
            lambda: adapter.evaluate(s_peer),
            "splines UnitSpeedAdapter",
            ">= 10000x at equal or better accuracy",
            f"max position error / length vs quad+brentq reference: splinekit "
            f"{ours_error:.1e}, splines {peer_error:.1e}; curves differ by "
            f"{curve_difference:.1e}",
            per=n_ours,
            peer_per=n_peer,
            unit="us",
        ),
        Case(
            f"ConstantSpeed setup ({sk.arclength.TABLE_STEPS}-step table + solver grid), "
            "11 segments",
            lambda: sk.ConstantSpeed(ours_curve),
            lambda: splines.UnitSpeedAdapter(peer_curve),
            "splines UnitSpeedAdapter(...)",
            "",
            f"lengths: splinekit {speed.length:.15g}, splines {peer_length:.15g}, "
            f"reference {length:.15g}",
        ),
    ]

    function = _speed_function(ours_curve)
    table = sk.ArcLengthTable(ours_curve, table_steps)
    t_rows = table.t

    def quad_table():
        pieces = [
            quad(function, a, b, epsabs=0, epsrel=PEER_RTOL)[0]
            for a, b in zip(t_rows[:-1], t_rows[1:], strict=True)
        ]
        return np.r_[0.0, np.cumsum(pieces)]

    table_difference = np.abs(quad_table() - table.s).max() / length
    result.append(Case(
        f"ArcLengthTable build, 11 segments x {table_steps} steps ({len(table)} rows)",
        lambda: sk.ArcLengthTable(ours_curve, table_steps),
        quad_table,
        "scipy quad per row",
        ">= 1x",
        f"max |s difference| / length {table_difference:.1e}",
        repeats=1 if quick else 3,
    ))

    knots = ours_curve.knots

    def quad_length():
        return sum(
            quad(function, a, b, epsabs=0, epsrel=PEER_RTOL)[0]
            for a, b in zip(knots[:-1], knots[1:], strict=True)
        )

    length_difference = abs(sk.arc_length(ours_curve) - quad_length()) / length
    result.append(Case(
        "arc_length, whole curve (11 segments)",
        lambda: sk.arc_length(ours_curve),
        quad_length,
        "scipy quad per knot interval",
        ">= 1x",
        f"relative difference {length_difference:.1e}",
    ))

    n_ends = 10 if quick else 200
    t_ends = np.sort(rng.uniform(*ours_curve.domain, n_ends))

    def quad_ends():
        # whole knot intervals once, then one quad from the knot below each t
        cumulative = np.r_[0.0, np.cumsum([
            quad(function, a, b, epsabs=0, epsrel=PEER_RTOL)[0]
            for a, b in zip(knots[:-1], knots[1:], strict=True)
        ])]
        below = np.clip(np.searchsorted(knots, t_ends, side="right") - 1, 0, knots.size - 2)
        return np.array([  # the peer has no vectorized form
            cumulative[i] + quad(function, knots[i], t, epsabs=0, epsrel=PEER_RTOL)[0]
            for i, t in zip(below, t_ends, strict=True)
        ])

    ends_difference = np.abs(sk.arc_length(ours_curve, end=t_ends) - quad_ends()).max() / length
    result.append(Case(
        f"arc_length s(t) at {n_ends:,} parameters",
        lambda: sk.arc_length(ours_curve, end=t_ends),
        quad_ends,
        "scipy quad per knot interval + partial",
        ">= 1x",
        f"max difference / length {ends_difference:.1e}",
        repeats=1 if quick else 3,
    ))
    return result
