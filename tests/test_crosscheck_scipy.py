"""Values and derivatives 0..3 against scipy.interpolate (and the bezier
package where it is installed)."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

import splinekit as sk

interpolate = pytest.importorskip("scipy.interpolate")

RNG = np.random.default_rng(7)
DERIVATIVES = [0, 1, 2, 3]


def parameters(domain, count=2000):
    """Random parameters plus both ends; the knots themselves are avoided for
    the third derivative, which is one-sided there."""
    start, end = domain
    return np.concatenate([[start, end], RNG.uniform(start, end, count)])


def close(ours, theirs, scale=1.0):
    assert_allclose(ours, theirs, rtol=1e-9, atol=1e-10 * scale)


@pytest.mark.parametrize("dim", [1, 2, 3])
@pytest.mark.parametrize("count", [4, 5, 20])
@pytest.mark.parametrize("derivative", DERIVATIVES)
def test_bspline_against_scipy_uniform_knots(dim, count, derivative):
    points = RNG.normal(size=(count, dim))
    ours = sk.BSpline(points)
    theirs = interpolate.BSpline(np.arange(-3.0, count + 1), points, 3)
    assert ours.domain == (0.0, count - 3.0)
    t = parameters(ours.domain)
    if derivative == 3:
        t = t[2:]
    close(ours(t, derivative), theirs(t, nu=derivative))


@pytest.mark.parametrize("count", [2, 3, 6])
@pytest.mark.parametrize("derivative", DERIVATIVES)
def test_bspline_tripled_ends_against_scipy(count, derivative):
    points = RNG.normal(size=(count, 2))
    ours = sk.BSpline(points, repeat_ends=True)
    control = np.vstack([points[[0, 0]], points, points[[-1, -1]]])
    theirs = interpolate.BSpline(np.arange(-3.0, len(control) + 1), control, 3)
    assert ours.domain == (0.0, len(control) - 3.0)
    t = parameters(ours.domain)
    if derivative == 3:
        t = t[2:]
    close(ours(t, derivative), theirs(t, nu=derivative))


def test_bspline_basis_against_scipy_basis_element():
    element = interpolate.BSpline.basis_element(np.arange(-3.0, 2.0), extrapolate=False)
    t = RNG.uniform(-3, 1, 1000)
    for d in (0, 1, 2):
        close(sk.bspline_basis(0, t, d), element(t, nu=d))
        close(sk.bspline_basis(5, t + 5, d), element(t, nu=d))


@pytest.mark.parametrize("uniform", [True, False])
@pytest.mark.parametrize("derivative", DERIVATIVES)
def test_natural_spline_against_cubic_spline(uniform, derivative):
    count = 12
    points = RNG.normal(size=(count, 3))
    if uniform:
        times = np.arange(float(count))
        ours = sk.NaturalSpline(points)
    else:
        times = np.cumsum(RNG.uniform(0.05, 3.0, count)) - 2.0
        ours = sk.NaturalSpline(points, times=times)
    theirs = interpolate.CubicSpline(times, points, bc_type="natural")
    t = parameters(ours.domain)
    if derivative == 3:
        t = t[2:]
    close(ours(t, derivative), theirs(t, derivative), scale=10.0**derivative)


def test_natural_spline_two_and_three_points():
    for count in (2, 3):
        points = RNG.normal(size=(count, 2))
        theirs = interpolate.CubicSpline(np.arange(count), points, bc_type="natural")
        t = parameters((0, count - 1), 200)
        for d in (0, 1, 2):
            close(sk.NaturalSpline(points)(t, d), theirs(t, d))


@pytest.mark.parametrize("uniform", [True, False])
@pytest.mark.parametrize("derivative", DERIVATIVES)
def test_hermite_against_cubic_hermite_spline(uniform, derivative):
    count = 9
    points = RNG.normal(size=(count, 2))
    tangents = RNG.normal(size=(count, 2))
    if uniform:
        times = np.arange(float(count))
        ours = sk.Hermite(points, tangents)
    else:
        times = np.cumsum(RNG.uniform(0.1, 2.0, count))
        ours = sk.Hermite(points, tangents, times=times)
    theirs = interpolate.CubicHermiteSpline(times, points, tangents)
    t = parameters(ours.domain)
    if derivative == 3:
        t = t[2:]
    close(ours(t, derivative), theirs(t, derivative), scale=10.0**derivative)


def catmull_rom_tangents(points, times):
    quotients = np.diff(points, axis=0) / np.diff(times)[:, None]
    before = np.vstack([quotients[:1], quotients])
    after = np.vstack([quotients, quotients[-1:]])
    return (before + after) / 2


@pytest.mark.parametrize("uniform", [True, False])
@pytest.mark.parametrize("derivative", DERIVATIVES)
def test_catmull_rom_against_cubic_hermite_spline(uniform, derivative):
    count = 8
    points = RNG.normal(size=(count, 3))
    if uniform:
        times = np.arange(float(count))
        ours = sk.CatmullRom(points)
    else:
        times = np.cumsum(RNG.uniform(0.1, 2.0, count))
        ours = sk.CatmullRom(points, times=times)
    theirs = interpolate.CubicHermiteSpline(times, points, catmull_rom_tangents(points, times))
    t = parameters(ours.domain)
    if derivative == 3:
        t = t[2:]
    close(ours(t, derivative), theirs(t, derivative), scale=10.0**derivative)


@pytest.mark.parametrize("derivative", DERIVATIVES)
def test_kochanek_bartels_against_cubic_hermite_spline(derivative):
    count = 7
    points = RNG.normal(size=(count, 2))
    T, C, B = (RNG.uniform(-1, 1, count) for _ in range(3))
    times = np.cumsum(RNG.uniform(0.2, 2.0, count))
    ours = sk.KochanekBartels(points, T, C, B, times=times)
    # the TCB tangents written out independently, with mirrored end chords
    q = np.diff(points, axis=0) / np.diff(times)[:, None]
    before = np.vstack([q[:1], q])
    after = np.vstack([q, q[-1:]])
    T, C, B = T[:, None], C[:, None], B[:, None]
    outgoing = (1 - T) * (1 + B) * (1 + C) / 2 * before + (1 - T) * (1 - B) * (1 - C) / 2 * after
    incoming = (1 - T) * (1 + B) * (1 - C) / 2 * before + (1 - T) * (1 - B) * (1 + C) / 2 * after
    t = parameters(ours.domain)[2:]
    segment = np.clip(np.searchsorted(times, t, side="right") - 1, 0, count - 2)
    # one scipy Hermite piece per segment: outgoing tangent at its start,
    # incoming tangent at its end
    expected = np.empty((t.size, 2))
    for i in range(count - 1):
        piece = interpolate.CubicHermiteSpline(
            times[i : i + 2], points[i : i + 2], np.vstack([outgoing[i], incoming[i + 1]])
        )
        mask = segment == i
        expected[mask] = piece(t[mask], derivative)
    close(ours(t, derivative), expected, scale=10.0**derivative)


# scipy's own barycentric evaluation divides 0 / 0 at the nodes of two points
@pytest.mark.filterwarnings("ignore:invalid value encountered:RuntimeWarning:scipy")
@pytest.mark.parametrize("count", [2, 4, 7, 12])
@pytest.mark.parametrize("uniform", [True, False])
def test_polynomial_curve_against_barycentric_interpolator(count, uniform):
    points = RNG.normal(size=(count, 2))
    if uniform:
        times = np.linspace(0.0, 1.0, count)
        ours = sk.PolynomialCurve(points)
    else:
        times = np.sort(RNG.uniform(-2.0, 3.0, count))
        ours = sk.PolynomialCurve(points, times)
    theirs = interpolate.BarycentricInterpolator(times, points)
    t = np.concatenate([times, parameters(ours.domain, 500)])
    close(ours(t), theirs(t), scale=10.0)
    for d in (1, 2, 3):
        # scipy's derivatives of high-degree interpolants lose a few digits
        assert_allclose(ours(t, d), theirs.derivative(t, der=d), rtol=1e-7, atol=1e-7 * 10**d)


def test_polynomial_curve_derivatives_against_krogh():
    points = RNG.normal(size=(6, 3))
    times = np.array([0.0, 0.1, 0.5, 0.6, 0.9, 1.3])
    ours = sk.PolynomialCurve(points, times)
    theirs = interpolate.KroghInterpolator(times, points)
    t = parameters(ours.domain, 300)
    for d in range(7):
        assert_allclose(ours(t, d), theirs.derivative(t, der=d), rtol=1e-8, atol=1e-8 * 10**d)


@pytest.mark.parametrize("degree", [2, 3, 6])
def test_bezier_against_the_bezier_package(degree):
    bezier = pytest.importorskip("bezier")
    control = RNG.normal(size=(degree + 1, 2))
    ours = sk.Bezier(control)
    theirs = bezier.Curve(np.asfortranarray(control.T), degree=degree)
    t = parameters((0.0, 1.0), 500)
    close(ours(t), theirs.evaluate_multi(t).T)
    derivative = theirs.evaluate_hodograph  # one parameter at a time
    for s in t[:20]:
        close(ours(s, 1), derivative(s)[:, 0])


def test_bezier_spline_against_scipy_ppoly():
    points = RNG.normal(size=(10, 2))
    ours = sk.BezierSpline(points)
    # scipy's Bernstein-basis piecewise polynomial: c[k, i] multiplies B_{k,3}
    groups = np.stack([points[3 * i : 3 * i + 4] for i in range(3)])
    theirs = interpolate.BPoly(groups.transpose(1, 0, 2), np.arange(4.0))
    t = parameters(ours.domain)[2:]
    for d in DERIVATIVES:
        close(ours(t, d), theirs(t, d))
