"""The curves: shapes, domains, the floor rule, and the engine against a
naive per-segment evaluation."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

import splinekit as sk

RNG = np.random.default_rng(20240501)
P2 = RNG.normal(size=(7, 2))  # 7 = 3k + 1 points, k = 2
P3 = RNG.normal(size=(10, 3))


def make_curves(points: np.ndarray) -> dict[str, sk.Curve]:
    n = len(points)
    times = np.cumsum(RNG.uniform(0.3, 2.0, n)) - 1.0
    return {
        "PolynomialCurve": sk.PolynomialCurve(points),
        "PolynomialCurve(times)": sk.PolynomialCurve(points, times),
        "PiecewiseCubic": sk.PiecewiseCubic(points),
        "Bezier": sk.Bezier(points),
        "Bezier(cubic)": sk.Bezier(points[:4]),
        "BezierSpline": sk.BezierSpline(points),
        "BSpline": sk.BSpline(points),
        "BSpline(repeat_ends)": sk.BSpline(points, repeat_ends=True),
        "NaturalSpline": sk.NaturalSpline(points),
        "NaturalSpline(times)": sk.NaturalSpline(points, times=times),
        "CatmullRom": sk.CatmullRom(points),
        "CatmullRom(times)": sk.CatmullRom(points, times=times),
        "KochanekBartels": sk.KochanekBartels(points, 0.3, -0.2, 0.5),
        "KochanekBartels(times)": sk.KochanekBartels(points, 0.3, -0.2, 0.5, times=times),
        "Hermite": sk.Hermite(points, RNG.normal(size=points.shape)),
        "Hermite(times)": sk.Hermite(points, RNG.normal(size=points.shape), times=times),
    }


CURVES = {**make_curves(P2), **{k + " 3-D": v for k, v in make_curves(P3).items()}}
CURVES["BSpline 1-D"] = sk.BSpline(RNG.normal(size=6))


@pytest.fixture(params=sorted(CURVES), scope="module")
def curve(request):
    return CURVES[request.param]


def inside(curve, shape):
    start, end = curve.domain
    return RNG.uniform(start, end, shape)


@pytest.mark.parametrize("derivative", [0, 1, 2])
def test_call_shapes(curve, derivative):
    dim = curve.dim
    assert curve(curve.domain[0], derivative).shape == (dim,)
    assert curve(np.float64(curve.domain[1]), derivative).shape == (dim,)
    assert curve(inside(curve, 5), derivative).shape == (5, dim)
    assert curve(inside(curve, (3, 4)), derivative).shape == (3, 4, dim)
    assert curve(list(inside(curve, 2)), derivative).shape == (2, dim)
    assert curve(np.empty(0), derivative).shape == (0, dim)
    t = inside(curve, (3, 4))
    assert_allclose(curve(t, derivative).reshape(-1, dim), curve(t.ravel(), derivative))
    assert_allclose(curve(t[1, 2], derivative), curve(t, derivative)[1, 2])


def test_points_are_kept_and_read_only(curve):
    assert curve.points.ndim == 2 and curve.points.shape[1] == curve.dim
    assert not curve.points.flags.writeable
    assert np.isfinite(curve(inside(curve, 50))).all()
    assert repr(curve).startswith(type(curve).__name__)


def test_input_array_is_copied():
    points = P2.copy()
    curve = sk.BSpline(points)
    before = curve(1.5)
    points[:] = 0.0
    assert_array_equal(curve(1.5), before)
    assert_array_equal(curve.points, P2)


def test_domains_and_knots():
    n = len(P2)  # n points
    assert sk.BSpline(P2).domain == (0.0, n - 3.0)
    assert sk.BSpline(P2).segments == n - 3
    assert sk.BSpline(P2, repeat_ends=True).domain == (0.0, n + 1.0)
    assert sk.BSpline(P2, repeat_ends=True).control_points.shape == (n + 4, 2)
    for cls in (sk.NaturalSpline, sk.CatmullRom, sk.KochanekBartels):
        assert cls(P2).domain == (0.0, n - 1.0)
        assert_array_equal(cls(P2).knots, np.arange(n))
    assert sk.Hermite(P2, P2).domain == (0.0, n - 1.0)
    assert sk.PiecewiseCubic(P2).domain == (0.0, 2.0)
    assert sk.BezierSpline(P2).domain == (0.0, 2.0)
    assert_array_equal(sk.BezierSpline(P2).knots, [0, 1, 2])
    assert sk.Bezier(P2).domain == (0.0, 1.0)
    assert_array_equal(sk.Bezier(P2).knots, [0, 1])
    assert sk.PolynomialCurve(P2).domain == (0.0, 1.0)
    times = [-2, -1, 0.5, 1, 3, 4, 10]
    assert sk.PolynomialCurve(P2, times).domain == (-2.0, 10.0)
    assert_array_equal(sk.NaturalSpline(P2, times=times).knots, times)
    assert sk.CatmullRom(P2, times=times).domain == (-2.0, 10.0)


def test_locate_is_the_floor_rule():
    curve = sk.BSpline(RNG.normal(size=(12, 2)))
    t = RNG.uniform(*curve.domain, 10_000)
    t[:9] = np.arange(9.0)  # every knot, both ends included
    segment, local = curve.locate(t)
    expected = np.minimum(np.floor(t), curve.segments - 1).astype(int)
    assert_array_equal(segment, expected)
    assert_allclose(local, t - expected, atol=1e-15)
    assert local.min() >= 0 and local.max() <= 1
    # scalar in, scalars out
    segment, local = curve.locate(3.25)
    assert segment.shape == () and int(segment) == 3 and float(local) == 0.25


def test_locate_non_uniform_knots():
    times = np.array([0.0, 0.5, 2.0, 2.5, 6.0])
    curve = sk.NaturalSpline(RNG.normal(size=(5, 2)), times=times)
    t = np.array([0.0, 0.25, 0.5, 1.999, 2.0, 5.0, 6.0])
    segment, local = curve.locate(t)
    assert_array_equal(segment, [0, 0, 1, 1, 2, 3, 3])
    assert_allclose(local, [0, 0.5, 0, 1.499 / 1.5, 0, 2.5 / 3.5, 1])


def test_end_point_is_owned_by_the_last_segment():
    for curve in CURVES.values():
        if not isinstance(curve, sk.PiecewisePolynomial):
            continue
        end = curve.domain[1]
        segment, local = curve.locate(end)
        assert int(segment) == curve.segments - 1 and float(local) == 1.0
        for d in (0, 1, 2, 3):
            assert_allclose(curve(end, d), curve.evaluate_segment(curve.segments - 1, 1.0, d))
        # a knot inside the domain belongs to the segment on its right
        if curve.segments > 1:
            segment, local = curve.locate(curve.knots[1])
            assert int(segment) == 1 and float(local) == 0.0


def test_parameter_rounding_at_the_ends_is_clipped():
    curve = sk.BSpline(P2)
    end = curve.domain[1]
    assert_allclose(curve(end + 1e-14), curve(end))
    assert_allclose(curve(-1e-14), curve(0.0))


# --------------------------------------------------------------------------
# The engine against a naive per-segment evaluation
# --------------------------------------------------------------------------


def naive(M, groups, knots, t, derivative=0):
    """Segment by floor/search, local parameter, ``blending(M, t') @ group``."""
    segment = np.clip(np.searchsorted(knots, t, side="right") - 1, 0, len(groups) - 1)
    h = np.diff(knots)[segment]
    local = (t - knots[segment]) / h
    weights = sk.blending(M, local, derivative) / h[:, None] ** derivative
    return np.einsum("nj,njd->nd", weights, groups[segment])


def uniform_groups(points, stride):
    count = (len(points) - 4) // stride + 1
    return np.stack([points[stride * i : stride * i + 4] for i in range(count)])


N_MANY = 100_003  # not a multiple of the engine's chunk size


@pytest.mark.parametrize("derivative", [0, 1, 2, 3])
def test_many_parameters_match_naive_evaluation(derivative):
    points = RNG.normal(size=(22, 3))  # 22 = 3 * 7 + 1
    t_unit = RNG.uniform(0, 1, N_MANY)
    cases = []
    bspline = sk.BSpline(points)
    cases.append((bspline, sk.M_S, uniform_groups(points, 1)))
    tripled = sk.BSpline(points, repeat_ends=True)
    cases.append((tripled, sk.M_S, uniform_groups(tripled.control_points, 1)))
    cases.append((sk.BezierSpline(points), sk.M_B, uniform_groups(points, 3)))
    cases.append((sk.PiecewiseCubic(points), sk.M_I, uniform_groups(points, 3)))
    padded = np.vstack([2 * points[0] - points[1], points, 2 * points[-1] - points[-2]])
    cases.append((sk.CatmullRom(points), sk.M_CR, uniform_groups(padded, 1)))
    tangents = RNG.normal(size=points.shape)
    hermite_groups = np.stack([points[:-1], points[1:], tangents[:-1], tangents[1:]], axis=1)
    cases.append((sk.Hermite(points, tangents), sk.M_H, hermite_groups))
    for curve, M, groups in cases:
        start, end = curve.domain
        t = start + (end - start) * t_unit
        t[:3] = [start, end, start + 1.0]
        expected = naive(M, groups, curve.knots, t, derivative)
        assert_allclose(curve(t, derivative), expected, rtol=1e-10, atol=1e-10)


def test_many_parameters_non_uniform_hermite_matches_naive():
    points = RNG.normal(size=(9, 2))
    tangents = RNG.normal(size=points.shape)
    times = np.cumsum(RNG.uniform(0.1, 3.0, 9))
    curve = sk.Hermite(points, tangents, times=times)
    h = np.diff(times)[:, None]
    groups = np.stack([points[:-1], points[1:], h * tangents[:-1], h * tangents[1:]], axis=1)
    t = RNG.uniform(times[0], times[-1], N_MANY)
    for d in (0, 1, 2):
        assert_allclose(curve(t, d), naive(sk.M_H, groups, times, t, d), rtol=1e-10, atol=1e-10)


def test_piecewise_polynomial_from_coefficients():
    coefficients = RNG.normal(size=(3, 5, 2))  # quartic pieces
    knots = [0.0, 1.0, 1.5, 4.0]
    curve = sk.PiecewisePolynomial(coefficients, knots)
    assert curve.segments == 3 and curve.dim == 2
    assert_array_equal(curve.coefficients, coefficients)
    t = np.array([0.2, 1.2, 3.0])
    local = np.array([0.2, 0.4, 0.6])
    rows = local[:, None] ** np.arange(5)
    expected = np.einsum("nk,nkd->nd", rows, coefficients[[0, 1, 2]])
    assert_allclose(curve(t), expected)
    d_rows = np.arange(5) * local[:, None] ** np.maximum(np.arange(5) - 1, 0)
    steps = np.array([1.0, 0.5, 2.5])
    expected_d = np.einsum("nk,nkd->nd", d_rows, coefficients[[0, 1, 2]]) / steps[:, None]
    assert_allclose(curve(t, 1), expected_d)
    assert_allclose(curve(t, 5), 0.0)
    # default points: the segment start points and the end point
    assert_allclose(curve.points[0], coefficients[0, 0])
    assert_allclose(curve.points[-1], coefficients[-1].sum(axis=0))


def test_evaluate_segment_broadcasts():
    curve = sk.BSpline(RNG.normal(size=(8, 2)))
    local = np.linspace(0, 1, 5)
    values = curve.evaluate_segment(2, local)
    assert values.shape == (5, 2)
    assert_allclose(values, curve(2 + local))
    both = curve.evaluate_segment(np.array([[0], [4]]), local, derivative=1)
    assert both.shape == (2, 5, 2)
    assert_allclose(both[1], curve(4 + local, 1))


# --------------------------------------------------------------------------
# Single curves
# --------------------------------------------------------------------------


def test_polynomial_curve_interpolates_and_cubic_is_M_I():
    points = RNG.normal(size=(4, 2))
    curve = sk.PolynomialCurve(points)
    assert curve.degree == 3
    assert_allclose(curve.times, [0, 1 / 3, 2 / 3, 1])
    assert_allclose(curve(curve.times), points, atol=1e-14)
    assert_allclose(curve.coefficients, sk.M_I.T @ points, atol=1e-12)
    t = RNG.uniform(0, 1, 50)
    assert_allclose(curve(t), sk.power_basis(t) @ (sk.M_I.T @ points), atol=1e-12)
    for d in (1, 2, 3):
        expected = sk.power_basis(t, d) @ (sk.M_I.T @ points)
        assert_allclose(curve(t, d), expected, atol=1e-10)
    assert_allclose(curve(t, 4), 0.0)


def test_polynomial_curve_is_finite_right_beside_a_node():
    curve = sk.PolynomialCurve([[0.0], [1.0], [3.0]], times=[-1.0, 0.0, 1.0])
    for t in (5e-324, -5e-324, 1e-310, 1e-200, 1e-17):
        assert_allclose(curve(t), [1.0], atol=1e-15)
    tiny = sk.PolynomialCurve([[0.0], [1.0], [3.0]], times=[0.0, 1e-100, 2e-100])
    assert_allclose(tiny([1e-100 + 1e-260, 1.5e-100]), [[1.0], [15 / 8]], atol=1e-12)


@pytest.mark.filterwarnings("error::RuntimeWarning")
def test_polynomial_curve_at_its_nodes_is_exact_without_warnings():
    for count in (2, 3, 8):
        points = RNG.normal(size=(count, 2))
        curve = sk.PolynomialCurve(points)
        assert_array_equal(curve(curve.times), points)


def test_polynomial_curve_high_degree_is_finite():
    points = RNG.normal(size=(60, 2))
    curve = sk.PolynomialCurve(points)
    assert_allclose(curve(curve.times), points, atol=1e-9)
    assert np.isfinite(curve(np.linspace(0, 1, 1001))).all()


@pytest.mark.filterwarnings("error::RuntimeWarning")
def test_polynomial_curve_of_too_many_points_says_so_instead_of_nan():
    t = np.linspace(0, 1, 501)
    for count in (300, 500, 3000):
        curve = sk.PolynomialCurve(np.sin(np.linspace(0, 3, count))[:, None])
        for d in (0, 1):
            try:
                values = curve(t, d)
            except ValueError as error:
                assert f"{count} points are too many" in str(error)
            else:
                assert np.isfinite(values).all()
    with pytest.raises(ValueError, match="^points: 3000 points are too many for one polynomial"):
        curve(t)


def test_bezier_cubic_uses_M_B_and_high_degree_is_bernstein():
    control = RNG.normal(size=(4, 3))
    t = RNG.uniform(0, 1, 100)
    assert_allclose(sk.Bezier(control)(t), sk.blending(sk.M_B, t) @ control, atol=1e-14)
    control = RNG.normal(size=(9, 2))
    curve = sk.Bezier(control)
    assert curve.degree == 8
    assert_allclose(curve(t), sk.bernstein(8, t) @ control, atol=1e-13)
    assert_allclose(curve([0.0, 1.0]), control[[0, -1]], atol=1e-15)
    # end tangents n (p1 - p0), n (p_n - p_{n-1})
    assert_allclose(curve(0.0, 1), 8 * (control[1] - control[0]), atol=1e-12)
    assert_allclose(curve(1.0, 1), 8 * (control[-1] - control[-2]), atol=1e-12)
    assert_allclose(curve(t, 9), 0.0)


@pytest.mark.parametrize("degree", [1, 2, 3, 5])
def test_bezier_hodograph_is_the_derivative(degree):
    curve = sk.Bezier(RNG.normal(size=(degree + 1, 2)))
    t = RNG.uniform(0, 1, 40)
    hodograph = curve.hodograph()
    assert hodograph.degree == degree - 1
    assert_allclose(hodograph(t), curve(t, 1), atol=1e-12)
    assert_allclose(hodograph.points, degree * np.diff(curve.points, axis=0))


def test_bezier_degree_zero_has_no_hodograph():
    constant = sk.Bezier([[0.0, 0.0], [1.0, 2.0]]).hodograph()
    assert constant.degree == 0
    assert_allclose(constant(np.linspace(0, 1, 5)), [[1.0, 2.0]] * 5)
    assert_allclose(constant(0.5, 1), [0.0, 0.0])
    with pytest.raises(ValueError, match="degree 0"):
        sk.Bezier([[0.0, 0.0], [1.0, 2.0]]).hodograph().hodograph()


@pytest.mark.parametrize("degree", [1, 3, 6])
def test_de_casteljau_levels(degree):
    control = RNG.normal(size=(degree + 1, 2))
    curve = sk.Bezier(control)
    for t in (0.0, 0.3, 1.0):
        levels = curve.de_casteljau(t)
        assert len(levels) == degree + 1
        assert [len(level) for level in levels] == list(range(degree + 1, 0, -1))
        assert_array_equal(levels[0], control)
        assert_allclose(levels[-1][0], curve(t), atol=1e-14)
        assert_allclose(levels[1], (1 - t) * control[:-1] + t * control[1:])


def test_bezier_split():
    curve = sk.Bezier(RNG.normal(size=(5, 2)))
    left, right = curve.split(0.3)
    s = np.linspace(0, 1, 21)
    assert_allclose(left(s), curve(0.3 * s), atol=1e-14)
    assert_allclose(right(s), curve(0.3 + 0.7 * s), atol=1e-14)
    assert left.degree == right.degree == 4


def test_bezier_spline_pieces():
    curve = sk.BezierSpline(P2)
    assert curve.segments == 2
    s = np.linspace(0, 1, 11)
    for i in range(2):
        piece = curve.piece(i)
        assert_array_equal(piece.points, P2[3 * i : 3 * i + 4])
        assert_allclose(piece(s), curve(i + s), atol=1e-14)
    assert_allclose(curve([0, 1, 2]), P2[[0, 3, 6]], atol=1e-14)


def test_bspline_basis_functions_give_the_curve():
    points = RNG.normal(size=(9, 2))
    for repeat_ends in (False, True):
        curve = sk.BSpline(points, repeat_ends=repeat_ends)
        t = np.concatenate([RNG.uniform(*curve.domain, 200), curve.knots])
        for d in (0, 1, 2, 3):
            basis = curve.basis_functions(t, d)
            assert basis.shape == (t.size, len(curve.control_points))
            assert_allclose(basis @ curve.control_points, curve(t, d), atol=1e-12)
        assert_allclose(curve.basis_functions(t).sum(axis=1), 1.0, atol=1e-14)


def test_bspline_basis_is_one_shifted_function():
    t = np.linspace(-5, 10, 1501)
    b0 = sk.bspline_basis(0, t)
    for i in (1, 4):
        assert_allclose(sk.bspline_basis(i, t + i), b0, atol=1e-14)
    # support [i - 3, i + 1], peak 2/3 at t = i - 1
    assert np.all(b0[(t <= -3) | (t >= 1)] == 0)
    assert np.all(b0[(t > -3) & (t < 1)] > 0)
    assert sk.bspline_basis(0, -1.0) == pytest.approx(2 / 3)
    assert sk.bspline_basis(0, np.array([[-2.0, 0.0]])).shape == (1, 2)
    # its pieces are the blending functions: B_i on [i - j, i - j + 1] is b_j
    local = np.linspace(0, 1, 11, endpoint=False)
    for j in range(4):
        assert_allclose(sk.bspline_basis(0, -j + local), sk.blending(sk.M_S, local)[:, j])
    # derivative: b_0'(0) on [0, 1] is -1/2
    assert sk.bspline_basis(0, 0.0, derivative=1) == pytest.approx(-0.5)


def test_bspline_tripled_ends():
    points = RNG.normal(size=(5, 2))
    curve = sk.BSpline(points, repeat_ends=True)
    assert curve.repeat_ends
    assert_allclose(curve(curve.domain), points[[0, -1]], atol=1e-14)
    assert_allclose(curve(curve.domain, 1), 0.0, atol=1e-13)  # speed zero at the ends
    assert_array_equal(curve.control_points[:3], points[[0, 0, 0]])
    assert_array_equal(curve.control_points[-3:], points[[-1, -1, -1]])
    assert not sk.BSpline(points).repeat_ends
    # two points are enough with tripled ends: a straight segment
    line = sk.BSpline([[0.0, 0.0], [3.0, 3.0]], repeat_ends=True)
    assert np.ptp(np.diff(line(np.linspace(*line.domain, 9)), axis=1)) < 1e-14


def segments_changed_by_moving(points, i, repeat_ends):
    """Numerical evidence: the segments whose samples move when p_i moves."""
    before = sk.BSpline(points, repeat_ends=repeat_ends)
    moved = points.copy()
    moved[i] += (0.7, -1.3)
    after = sk.BSpline(moved, repeat_ends=repeat_ends)
    local = np.linspace(0.0, 1.0, 41)[1:-1]  # inside each segment
    changed = []
    for j in range(before.segments):
        shift = np.abs(after(j + local) - before(j + local)).max()
        if shift > 1e-12:
            changed.append(j)
    return changed


@pytest.mark.parametrize(
    "count, repeat_ends",
    [(n, False) for n in (4, 5, 6, 7, 8, 10, 13)] + [(n, True) for n in (2, 3, 4, 5, 7, 10)],
)
def test_bspline_segments_influenced_match_moving_a_point(count, repeat_ends):
    points = RNG.normal(size=(count, 2))
    curve = sk.BSpline(points, repeat_ends=repeat_ends)
    influenced = curve.segments_influenced()
    assert len(influenced) == count
    for i in range(count):
        assert influenced[i] == segments_changed_by_moving(points, i, repeat_ends), i


def test_bspline_segments_influenced_the_slides_counts():
    # p_0 .. p_n with n = 9: one, two, three, then four for 3 <= i <= n - 3, mirrored
    plain = sk.BSpline(RNG.normal(size=(10, 2))).segments_influenced()
    assert [len(s) for s in plain] == [1, 2, 3, 4, 4, 4, 4, 3, 2, 1]
    assert plain[5] == [2, 3, 4, 5]  # i - 3 .. i
    tripled = sk.BSpline(RNG.normal(size=(10, 2)), repeat_ends=True).segments_influenced()
    assert [len(s) for s in tripled] == [3] + [4] * 8 + [3]
    assert tripled[0] == [0, 1, 2] and tripled[-1] == [8, 9, 10]


def test_kochanek_bartels_zero_is_catmull_rom():
    points = RNG.normal(size=(8, 2))
    t = RNG.uniform(0, 7, 500)
    for d in (0, 1, 2):
        assert_allclose(sk.KochanekBartels(points)(t, d), sk.CatmullRom(points)(t, d), atol=1e-12)
    times = np.cumsum(RNG.uniform(0.2, 2, 8))
    t = RNG.uniform(times[0], times[-1], 500)
    assert_allclose(
        sk.KochanekBartels(points, times=times)(t), sk.CatmullRom(points, times=times)(t),
        atol=1e-12,
    )


def test_catmull_rom_tangents():
    points = RNG.normal(size=(6, 2))
    curve = sk.CatmullRom(points)
    interior = (points[2:] - points[:-2]) / 2
    assert_allclose(curve(np.arange(1.0, 5.0), 1), interior, atol=1e-13)
    # mirrored ends: the end tangents are the end chords
    assert_allclose(curve(0.0, 1), points[1] - points[0], atol=1e-13)
    assert_allclose(curve(5.0, 1), points[-1] - points[-2], atol=1e-13)


def test_kochanek_bartels_parameters():
    points = RNG.normal(size=(6, 2))
    keys = np.arange(6.0)
    # tension 1: the curve stops at every key
    assert_allclose(sk.KochanekBartels(points, tension=1.0)(keys, 1), 0.0, atol=1e-13)
    # tension -> tangents scale by (1 - T)
    half = sk.KochanekBartels(points, tension=0.5)
    assert_allclose(half(keys[1:-1], 1), 0.5 * sk.CatmullRom(points)(keys[1:-1], 1), atol=1e-13)
    # bias 1: the tangent is the chord from the previous key
    assert_allclose(
        sk.KochanekBartels(points, bias=1.0)(keys[1:-1], 1), np.diff(points, axis=0)[:-1] * 1.0,
        atol=1e-13,
    )
    # continuity != 0 puts a corner at the interior keys
    jumps = sk.continuity(sk.KochanekBartels(points, continuity=0.5))
    assert np.all(jumps[:, 0] < 1e-12) and np.all(jumps[:, 1] > 1e-6)
    # per-key parameters
    per_key = sk.KochanekBartels(points, tension=[1, 0, 0, 0, 0, 1])
    assert_allclose(per_key([0.0, 5.0], 1), 0.0, atol=1e-13)
    assert_array_equal(per_key.tension, [1, 0, 0, 0, 0, 1])


def test_hermite_tangents_and_natural_ends():
    points = RNG.normal(size=(6, 3))
    tangents = RNG.normal(size=(6, 3))
    times = np.cumsum(RNG.uniform(0.2, 2, 6))
    curve = sk.Hermite(points, tangents, times=times)
    assert_allclose(curve(times), points, atol=1e-13)
    assert_allclose(curve(times, 1), tangents, atol=1e-12)
    assert_array_equal(curve.tangents, tangents)
    natural = sk.NaturalSpline(points, times=times)
    assert_allclose(natural(times[[0, -1]], 2), 0.0, atol=1e-11)
    assert_allclose(natural(times, 1), natural.tangents, atol=1e-12)
    two = sk.NaturalSpline([[0.0, 0.0], [2.0, 4.0]])
    assert_allclose(two([0.0, 0.5, 1.0]), [[0, 0], [1, 2], [2, 4]], atol=1e-14)


def test_continuity_shape_and_values():
    assert sk.continuity(sk.BSpline(P2)).shape == (sk.BSpline(P2).segments - 1, 3)
    assert sk.continuity(sk.Bezier(P2)).shape == (0, 3)
    assert sk.continuity(sk.PolynomialCurve(P2)).shape == (0, 3)
    assert sk.continuity(sk.BSpline(P2[:4])).shape == (0, 3)
    assert sk.continuity(sk.BSpline(P2), orders=4).shape == (3, 4)
    # the third derivative of a cubic B-spline jumps at the joints
    assert np.all(sk.continuity(sk.BSpline(P2), orders=4)[:, 3] > 1e-9)
    # a Bezier spline with aligned, equal handles is C1 at the joint
    points = np.array([[0, 0], [1, 1], [2, 1], [3, 0], [4, -1], [5, 0], [6, 1]], dtype=float)
    assert sk.continuity(sk.BezierSpline(points))[0, 1] < 1e-12
    points[4] = [5, -1]
    assert sk.continuity(sk.BezierSpline(points))[0, 1] > 0.5


def test_a_parameter_on_a_knot_belongs_to_the_segment_that_starts_there():
    # nearly uniform knots whose step times 1/step rounds below 1 at t_1
    knots = np.array([0.0, 0.35248992, 0.70497984])
    curve = sk.NaturalSpline(np.zeros((3, 1)), times=knots)
    segment, local = curve.locate(knots[1])
    assert int(segment) == 1 and float(local) == 0.0
    segment, local = curve.locate(knots[2])
    assert int(segment) == 1 and float(local) == 1.0
