"""Properties the lecture states, checked on random inputs with hypothesis."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from numpy.testing import assert_allclose

import splinekit as sk

FAST = settings(max_examples=40, deadline=None)
FEWER = settings(max_examples=25, deadline=None)

coordinates = st.floats(-100, 100, allow_nan=False, allow_infinity=False, width=64)
unit = st.floats(0.0, 1.0)
dims = st.integers(1, 3)


@st.composite
def point_sets(draw, min_count=2, max_count=12, count=None, dim=None):
    """An ``(n, dim)`` array of finite coordinates (any point set, degenerate ones too)."""
    n = count if count is not None else draw(st.integers(min_count, max_count))
    d = dim if dim is not None else draw(dims)
    return draw(hnp.arrays(np.float64, (n, d), elements=coordinates))


@st.composite
def three_k_plus_one(draw, max_k=4, dim=None):
    k = draw(st.integers(1, max_k))
    return draw(point_sets(count=3 * k + 1, dim=dim))


@st.composite
def increasing_times(draw, count):
    steps = draw(hnp.arrays(np.float64, count - 1, elements=st.floats(0.05, 5.0)))
    start = draw(st.floats(-10, 10))
    return start + np.concatenate([[0.0], np.cumsum(steps)])


seeds = st.integers(0, 2**32 - 1)


def generic(seed, count, dim):
    """Random points in general position (for "... but not C1" claims)."""
    return np.random.default_rng(seed).normal(size=(count, dim))


def scale_of(points):
    return 1.0 + np.abs(points).max()


def parameters_in(curve, count=64, seed=0):
    start, end = curve.domain
    t = np.random.default_rng(seed).uniform(start, end, count)
    return np.concatenate([[start, end], t, curve.knots])


# --------------------------------------------------------------------------
# Partition of unity and non-negativity
# --------------------------------------------------------------------------


@FAST
@given(t=hnp.arrays(np.float64, st.integers(1, 20), elements=unit))
def test_blending_partition_of_unity(t):
    for M in (sk.M_I, sk.M_B, sk.M_S, sk.M_CR):
        assert_allclose(sk.blending(M, t).sum(axis=1), 1.0, atol=1e-13)
    for M in (sk.M_B, sk.M_S):
        assert sk.blending(M, t).min() >= -1e-15


@FAST
@given(degree=st.integers(0, 20), t=hnp.arrays(np.float64, st.integers(1, 20), elements=unit))
def test_bernstein_partition_of_unity(degree, t):
    values = sk.bernstein(degree, t)
    assert values.min() >= 0.0
    assert_allclose(values.sum(axis=1), 1.0, atol=1e-12)


@FAST
@given(count=st.integers(4, 15), data=st.data())
def test_bspline_basis_sums_to_one_over_the_domain(count, data):
    t = data.draw(hnp.arrays(np.float64, st.integers(1, 30), elements=st.floats(0, count - 3)))
    total = sum(sk.bspline_basis(i, t) for i in range(count))
    assert_allclose(total, 1.0, atol=1e-13)
    assert min(sk.bspline_basis(i, t).min() for i in range(count)) >= -1e-15


@FAST
@given(points=point_sets(min_count=2, max_count=9), repeat_ends=st.booleans(), seed=seeds)
def test_bspline_equals_basis_functions_times_control_points(points, repeat_ends, seed):
    assume(repeat_ends or len(points) >= 4)
    curve = sk.BSpline(points, repeat_ends=repeat_ends)
    t = parameters_in(curve, seed=seed)
    basis = curve.basis_functions(t)
    assert_allclose(basis.sum(axis=1), 1.0, atol=1e-13)
    assert_allclose(basis @ curve.control_points, curve(t), atol=1e-12 * scale_of(points))


# --------------------------------------------------------------------------
# Convex hull
# --------------------------------------------------------------------------


def directions(dim, seed):
    """Unit vectors: the axes both ways and random ones."""
    rng = np.random.default_rng(seed)
    random = rng.normal(size=(32, dim))
    random /= np.linalg.norm(random, axis=1, keepdims=True)
    return np.vstack([np.eye(dim), -np.eye(dim), random]).T


def assert_inside_hull(curve_points, hull_points, seed=0):
    """Support-function test: along every direction v, no curve point lies
    beyond the farthest hull point (works for degenerate point sets too)."""
    V = directions(hull_points.shape[1], seed)
    tolerance = 1e-10 * scale_of(hull_points)
    assert np.all((curve_points @ V).max(axis=0) <= (hull_points @ V).max(axis=0) + tolerance)


@FAST
@given(points=point_sets(min_count=2, max_count=10), seed=seeds)
def test_bezier_convex_hull(points, seed):
    curve = sk.Bezier(points)
    t = np.random.default_rng(seed).uniform(0, 1, 200)
    assert_inside_hull(curve(t), points, seed)


@FAST
@given(points=point_sets(min_count=4, max_count=10), seed=seeds)
def test_bspline_local_convex_hull(points, seed):
    """Every segment stays in the hull of its own four control points."""
    curve = sk.BSpline(points)
    local = np.random.default_rng(seed).uniform(0, 1, 50)
    for i in range(curve.segments):
        assert_inside_hull(curve(i + local), points[i : i + 4], seed)


@FEWER
@given(seed=seeds, count=st.integers(4, 9))
def test_convex_hull_against_scipy_hull(seed, count):
    spatial = pytest.importorskip("scipy.spatial")
    points = generic(seed, count, 2)
    hull = spatial.ConvexHull(points)
    t = np.linspace(0, 1, 101)
    for curve_points in (sk.Bezier(points)(t), sk.BSpline(points)(t * (count - 3))):
        # hull.equations: normal . x + offset <= 0 inside
        distance = curve_points @ hull.equations[:, :2].T + hull.equations[:, 2]
        assert distance.max() <= 1e-12
    # the interpolating cubic leaves its hull for some points (blending < 0)
    tangle = np.array([[0.0, 0.0], [1.0, 1.0], [2.0, -1.0], [3.0, 0.0]])
    hull = spatial.ConvexHull(tangle)
    outside = sk.PolynomialCurve(tangle)(t) @ hull.equations[:, :2].T + hull.equations[:, 2]
    assert outside.max() > 0.1


# --------------------------------------------------------------------------
# Affine invariance
# --------------------------------------------------------------------------


def random_affine(seed, dim):
    rng = np.random.default_rng(seed)
    return rng.normal(size=(dim, dim)), rng.normal(size=dim) * 10


AFFINE_CURVES = {
    "Bezier": lambda p: sk.Bezier(p),
    "BSpline": lambda p: sk.BSpline(p),
    "BSpline(repeat_ends)": lambda p: sk.BSpline(p, repeat_ends=True),
    "CatmullRom": lambda p: sk.CatmullRom(p),
    "CatmullRom(times)": lambda p: sk.CatmullRom(p, times=np.arange(len(p)) ** 1.5),
    "NaturalSpline": lambda p: sk.NaturalSpline(p),
    "NaturalSpline(times)": lambda p: sk.NaturalSpline(p, times=np.arange(len(p)) ** 1.5),
    "KochanekBartels": lambda p: sk.KochanekBartels(p, 0.2, -0.5, 0.7),
    "BezierSpline": lambda p: sk.BezierSpline(p),
    "PiecewiseCubic": lambda p: sk.PiecewiseCubic(p),
    "PolynomialCurve": lambda p: sk.PolynomialCurve(p),
}


@pytest.mark.parametrize("name", sorted(AFFINE_CURVES))
@FEWER
@given(points=three_k_plus_one(max_k=3), seed=seeds)
def test_affine_invariance(name, points, seed):
    dim = points.shape[1]
    A, b = random_affine(seed, dim)
    make = AFFINE_CURVES[name]
    curve = make(points)
    moved = make(points @ A.T + b)
    t = parameters_in(curve, seed=seed)
    scale = scale_of(points) * (1 + np.abs(A).sum()) + np.abs(b).max()
    assert_allclose(moved(t), curve(t) @ A.T + b, atol=1e-9 * scale)
    # derivatives are transformed by the linear part only
    assert_allclose(moved(t, 1), curve(t, 1) @ A.T, atol=1e-8 * scale)


@FEWER
@given(points=point_sets(min_count=2, max_count=8), seed=seeds)
def test_hermite_affine_invariance(points, seed):
    A, b = random_affine(seed, points.shape[1])
    tangents = generic(seed, *points.shape)
    curve = sk.Hermite(points, tangents)
    moved = sk.Hermite(points @ A.T + b, tangents @ A.T)
    t = parameters_in(curve, seed=seed)
    scale = scale_of(points) * (1 + np.abs(A).sum()) + np.abs(b).max()
    assert_allclose(moved(t), curve(t) @ A.T + b, atol=1e-9 * scale)


# --------------------------------------------------------------------------
# Continuity at the joints
# --------------------------------------------------------------------------


@FAST
@given(points=point_sets(min_count=5, max_count=14))
def test_bspline_is_c2(points):
    jumps = sk.continuity(sk.BSpline(points))
    assert jumps.shape == (len(points) - 4, 3)
    assert np.all(jumps <= 1e-11 * scale_of(points))


@FAST
@given(points=point_sets(min_count=3, max_count=14), data=st.data())
def test_natural_spline_is_c2(points, data):
    times = data.draw(st.none() | increasing_times(len(points)))
    curve = sk.NaturalSpline(points, times=times)
    jumps = sk.continuity(curve)
    assert jumps.shape == (len(points) - 2, 3)
    step = np.diff(curve.knots).min()
    assert np.all(jumps <= 1e-9 * scale_of(points) / step**2)


@FAST
@given(points=point_sets(min_count=3, max_count=14), data=st.data())
def test_catmull_rom_and_hermite_are_c1(points, data):
    times = data.draw(st.none() | increasing_times(len(points)))
    step = 1.0 if times is None else np.diff(times).min()
    tangents = generic(0, *points.shape)
    for curve in (sk.CatmullRom(points, times=times), sk.Hermite(points, tangents, times)):
        jumps = sk.continuity(curve)
        assert np.all(jumps[:, :2] <= 1e-10 * scale_of(points) / step)


@FAST
@given(seed=seeds, k=st.integers(2, 5), dim=dims)
def test_piecewise_cubic_is_c0_but_not_c1(seed, k, dim):
    points = generic(seed, 3 * k + 1, dim)
    jumps = sk.continuity(sk.PiecewiseCubic(points))
    assert jumps.shape == (k - 1, 3)
    assert np.all(jumps[:, 0] <= 1e-12)
    assert np.all(jumps[:, 1] > 1e-6)


@FAST
@given(seed=seeds, k=st.integers(2, 5))
def test_bezier_spline_is_c0_but_not_c1_unless_aligned(seed, k):
    points = generic(seed, 3 * k + 1, 2)
    jumps = sk.continuity(sk.BezierSpline(points))
    assert np.all(jumps[:, 0] <= 1e-12)
    assert np.all(jumps[:, 1] > 1e-6)
    # mirror each incoming handle: p_{3i+1} = 2 p_{3i} - p_{3i-1}  ->  C1
    for i in range(1, k):
        points[3 * i + 1] = 2 * points[3 * i] - points[3 * i - 1]
    assert np.all(sk.continuity(sk.BezierSpline(points))[:, 1] <= 1e-11)


# --------------------------------------------------------------------------
# Interpolation of the keys
# --------------------------------------------------------------------------

tcb = st.floats(-1, 1)


@FAST
@given(points=point_sets(min_count=2, max_count=12), data=st.data())
def test_interpolating_splines_hit_their_keys(points, data):
    n = len(points)
    times = data.draw(st.none() | increasing_times(n))
    T, C, B = (data.draw(hnp.arrays(np.float64, n, elements=tcb)) for _ in range(3))
    tangents = generic(n, n, points.shape[1])
    curves = [
        sk.CatmullRom(points, times=times),
        sk.KochanekBartels(points, T, C, B, times=times),
        sk.NaturalSpline(points, times=times),
        sk.Hermite(points, tangents, times=times),
    ]
    keys = np.arange(float(n)) if times is None else times
    tolerance = 1e-12 * scale_of(points)
    for curve in curves:
        assert_allclose(curve(keys), points, atol=tolerance)
    hermite = curves[-1]
    assert_allclose(hermite(keys, 1), tangents, atol=1e-12 * scale_of(tangents))


@FAST
@given(points=point_sets(min_count=2, max_count=8), data=st.data())
def test_polynomial_curve_hits_its_keys(points, data):
    times = data.draw(st.none() | increasing_times(len(points)))
    curve = sk.PolynomialCurve(points, times)
    keys = np.linspace(0, 1, len(points)) if times is None else times
    assert_allclose(curve(keys), points, atol=1e-12 * scale_of(points))


@FAST
@given(points=three_k_plus_one(max_k=5))
def test_piecewise_cubic_hits_its_points_at_thirds(points):
    curve = sk.PiecewiseCubic(points)
    k = curve.segments
    t = (np.arange(3 * k + 1) / 3.0).clip(0, k)  # t = i + k/3
    assert_allclose(curve(t), points, atol=1e-12 * scale_of(points))


@FAST
@given(points=point_sets(min_count=2, max_count=10))
def test_tripled_ends_hit_the_end_points(points):
    curve = sk.BSpline(points, repeat_ends=True)
    assert_allclose(curve(curve.domain[0]), points[0], atol=1e-13 * scale_of(points))
    assert_allclose(curve(curve.domain[1]), points[-1], atol=1e-13 * scale_of(points))


@FAST
@given(points=point_sets(min_count=2, max_count=10))
def test_bezier_hits_its_end_points(points):
    curve = sk.Bezier(points)
    assert_allclose(curve([0.0, 1.0]), points[[0, -1]], atol=1e-13 * scale_of(points))


# --------------------------------------------------------------------------
# de Casteljau, splitting, Kochanek-Bartels vs Catmull-Rom, floor rule
# --------------------------------------------------------------------------


@FAST
@given(points=point_sets(min_count=2, max_count=12), t=unit)
def test_de_casteljau_last_level_is_the_curve(points, t):
    curve = sk.Bezier(points)
    levels = curve.de_casteljau(t)
    assert levels[-1].shape == (1, points.shape[1])
    assert_allclose(levels[-1][0], curve(t), atol=1e-12 * scale_of(points))


@FAST
@given(points=point_sets(min_count=2, max_count=9), at=st.floats(0.01, 0.99), seed=seeds)
def test_bezier_split_reproduces_the_curve(points, at, seed):
    curve = sk.Bezier(points)
    left, right = curve.split(at)
    s = np.random.default_rng(seed).uniform(0, 1, 50)
    tolerance = 1e-11 * scale_of(points)
    assert_allclose(left(s), curve(at * s), atol=tolerance)
    assert_allclose(right(s), curve(at + (1 - at) * s), atol=tolerance)
    assert_allclose(left(1.0), right(0.0), atol=tolerance)


@FAST
@given(points=point_sets(min_count=2, max_count=10), data=st.data(), seed=seeds)
def test_kochanek_bartels_zero_is_catmull_rom(points, data, seed):
    times = data.draw(st.none() | increasing_times(len(points)))
    kb = sk.KochanekBartels(points, 0.0, 0.0, 0.0, times=times)
    cr = sk.CatmullRom(points, times=times)
    t = parameters_in(cr, seed=seed)
    for d in (0, 1, 2):
        step = 1.0 if times is None else np.diff(times).min()
        assert_allclose(kb(t, d), cr(t, d), atol=1e-11 * scale_of(points) / step**d)


@FAST
@given(count=st.integers(4, 30), data=st.data())
def test_locate_by_floor(count, data):
    curve = sk.BSpline(generic(count, count, 2))
    t = data.draw(
        hnp.arrays(np.float64, st.integers(1, 50), elements=st.floats(0, count - 3))
    )
    segment, local = curve.locate(t)
    expected = np.minimum(np.floor(t), curve.segments - 1)
    assert np.array_equal(segment, expected)
    assert_allclose(local, t - expected, atol=1e-13 * count)
    assert np.all((local >= 0) & (local <= 1))
    # and evaluating through the located segment gives the curve
    assert_allclose(curve.evaluate_segment(segment, local), curve(t), atol=1e-12)


@FAST
@given(points=point_sets(min_count=3, max_count=10), data=st.data())
def test_locate_non_uniform(points, data):
    times = data.draw(increasing_times(len(points)))
    curve = sk.NaturalSpline(points, times=times)
    t = data.draw(
        hnp.arrays(np.float64, st.integers(1, 30), elements=st.floats(times[0], times[-1]))
    )
    segment, local = curve.locate(t)
    assert np.all((times[segment] <= t) | (segment == 0))
    assert np.all((t < times[segment + 1]) | (segment == curve.segments - 1))
    assert_allclose(times[segment] + local * np.diff(times)[segment], t, atol=1e-12 * 100)
