"""The evaluation engine: one Horner for every path (gathered, sorted runs,
one piece, the uniform grid), the trusted constructors, and the Bézier
forms (a cubic is an engine curve, higher degrees the Bernstein form)."""

import copy
import pickle

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

import splinekit as sk
from splinekit import segments
from splinekit.bezier import CubicBezier

RNG = np.random.default_rng(3)
P = RNG.normal(size=(10, 2))


def engine_curves():
    yield "natural, times", sk.NaturalSpline(P, times=np.cumsum(RNG.uniform(0.2, 2.0, 10)))
    yield "b-spline", sk.BSpline(P)
    yield "b-spline, knots from -3", sk.BSpline(P).with_knots(np.arange(-3.0, 5.0))
    yield "bezier spline", sk.BezierSpline(P)
    yield "linear", sk.LinearSpline(P[:, :1])
    yield "cubic bezier", sk.Bezier(P[:4])


CURVES = dict(engine_curves())


def reference(curve, t, derivative):
    """Segment by segment with numpy's own polynomial evaluation."""
    index, local = curve.locate(t)
    out = np.empty((t.size, curve.dim))
    for i in range(curve.segments):
        rows = index == i
        for j in range(curve.dim):
            c = np.polynomial.Polynomial(curve.coefficients[i, :, j]).deriv(derivative)
            out[rows, j] = c(local[rows]) / curve.widths[i] ** derivative
    return out


@pytest.mark.parametrize("name", CURVES)
@pytest.mark.parametrize("derivative", [0, 1, 2, 3])
def test_every_path_agrees_with_numpy(name, derivative):
    curve = CURVES[name]
    start, end = curve.domain
    sorted_t = np.linspace(start, end, 3 * segments.CHUNK + 17)  # runs, and chunk edges
    shuffled = RNG.permutation(sorted_t)  # gathered
    knots = curve.knots  # every knot starts its segment, the end is the last one's
    for t in (sorted_t, shuffled, knots, np.r_[end, start, knots]):
        expected = reference(curve, t, derivative)
        assert_allclose(curve(t, derivative), expected, rtol=1e-12, atol=1e-12)


def test_sorted_and_shuffled_give_the_same_bits_where_the_local_parameter_agrees():
    curve = sk.BSpline(P)
    t = np.linspace(*curve.domain, 50_000)
    order = RNG.permutation(t.size)
    assert_array_equal(curve(t)[order], curve(t[order]))


def test_runs_found_only_in_long_sorted_chunks():
    curve = sk.BSpline(P)  # 7 segments
    t = np.linspace(*curve.domain, 8192)
    runs = curve._runs(t)
    assert [segment for segment, _, _ in runs] == list(range(7))
    assert runs[0][1] == 0 and runs[-1][2] == t.size
    assert all(a[2] == b[1] for a, b in zip(runs[:-1], runs[1:], strict=True))
    assert curve._runs(t[::-1]) is None  # not sorted
    assert curve._runs(RNG.permutation(t)) is None
    assert curve._runs(np.linspace(*curve.domain, 600)) is None  # runs too short


@pytest.mark.parametrize("name", CURVES)
@pytest.mark.parametrize("derivative", [0, 1, 2])
def test_grid_path_is_the_curve_on_its_grid(name, derivative):
    curve = CURVES[name]
    for per_segment in (1, 5, 64):
        t = curve.parameter_grid(per_segment)
        assert t.size == curve.segments * per_segment + 1
        assert_array_equal(t[::per_segment], curve.knots)
        values = curve.on_grid(per_segment, derivative)
        assert_allclose(values, curve(t, derivative), rtol=1e-12, atol=1e-12)


def test_grid_path_of_a_curve_outside_the_engine():
    curve = sk.Bezier(RNG.normal(size=(9, 2)))
    t = curve.parameter_grid(10)
    assert_allclose(curve.on_grid(10, 1), curve(t, 1), rtol=1e-13, atol=1e-12)
    with pytest.raises(ValueError, match="per_segment must be an integer >= 1"):
        curve.parameter_grid(0)


def test_horner_takes_scalars_arrays_and_a_generator():
    x = np.linspace(-2, 2, 9)
    out = np.empty(9)
    segments.horner(x, [2.0, -1.0, 0.5], out)
    assert_allclose(out, 2 * x**2 - x + 0.5)
    rows = np.array([[1.0, 2.0], [3.0, 4.0]])  # one coefficient per row of x
    grid = np.array([[0.0, 1.0], [2.0, 3.0]])
    result = segments.horner(grid, (rows[:, k, None] for k in (1, 0)), np.empty((2, 2)))
    assert_allclose(result, [[1.0, 3.0], [11.0, 15.0]])


def test_derivative_coefficients():
    c = np.array([[[1.0], [2.0], [3.0], [4.0]]])  # 1 + 2t + 3t^2 + 4t^3
    assert_allclose(segments.derivative_coefficients(c, 1)[0, :, 0], [2, 6, 12])
    assert_allclose(segments.derivative_coefficients(c, 3)[0, :, 0], [24])
    assert_array_equal(segments.derivative_coefficients(c, 4), np.zeros((1, 1, 1)))



@pytest.mark.parametrize("name", CURVES)
def test_a_derivative_past_the_degree_is_zero_however_large(name):
    curve = CURVES[name]
    t = np.linspace(*curve.domain, 7)
    order = curve.coefficients.shape[1]  # the degree + 1
    for derivative in (order, order + 1, 10**400):
        assert_array_equal(curve(t, derivative), np.zeros((7, curve.dim)))
        assert_array_equal(curve(t[3], derivative), np.zeros(curve.dim))

def test_trusted_constructors_build_the_same_curves():
    t = np.linspace(0, 1, 13)
    times = np.array([0.0, 0.5, 1.5, 2.0, 4.0])
    pairs = [
        (sk.CatmullRom(P), sk.CatmullRom._checked(P)),
        (sk.CatmullRom(P[:5], times), sk.CatmullRom._checked(P[:5], times)),
        (sk.KochanekBartels(P, 0.3, -0.2, 0.1),
         sk.KochanekBartels._checked(P, 0.3, -0.2, 0.1)),
        (sk.NaturalSpline(P[:5], times), sk.NaturalSpline._checked(P[:5], times)),
        (sk.BSpline(P, repeat_ends=True), sk.BSpline._checked(P, True)),
        (sk.BezierSpline(P), sk.BezierSpline._checked(P)),
        (sk.PiecewiseCubic(P), sk.PiecewiseCubic._checked(P)),
        (sk.PolynomialCurve(P[:5], times), sk.PolynomialCurve._checked(P[:5], times)),
        (sk.Hermite(P[:3], P[3:6]), sk.Hermite._checked(P[:3], P[3:6], np.arange(3.0))),
        (sk.Bezier(P), sk.Bezier._checked(P)),
        (sk.Bezier(P[:3]), sk.Bezier._checked(P[:3])),
    ]
    for public, trusted in pairs:
        assert type(public) is type(trusted)
        s = public.domain[0] + t * (public.domain[1] - public.domain[0])
        assert_array_equal(public(s), trusted(s))
        assert_array_equal(public(s, 1), trusted(s, check=False, derivative=1))


def test_tangents_and_tcb_are_read_only_arrays():
    natural = sk.NaturalSpline(P)
    hermite = sk.Hermite(P, natural.tangents)
    kb = sk.KochanekBartels(P, tension=0.2)
    for array in (natural.tangents, hermite.tangents, kb.tension, kb.continuity, kb.bias):
        assert isinstance(array, np.ndarray) and not array.flags.writeable
    with pytest.raises(AttributeError):
        natural.tangents = None
    assert_allclose(kb.tension, 0.2)


# -- Bézier ------------------------------------------------------------------


@pytest.mark.parametrize("count", [1, 2, 3, 4])
def test_a_bezier_of_degree_up_to_three_is_an_engine_curve(count):
    control = RNG.normal(size=(count, 2))
    curve = sk.Bezier._checked(control) if count == 1 else sk.Bezier(control)
    assert isinstance(curve, CubicBezier)
    assert isinstance(curve, sk.Bezier) and isinstance(curve, sk.PiecewisePolynomial)
    assert curve.segments == 1 and curve.degree == count - 1
    assert_allclose(curve.coefficients[0], sk.bernstein_matrix(count - 1).T @ control)
    t = np.linspace(0, 1, 7)
    assert_allclose(curve(t), sk.bernstein(count - 1, t) @ control, atol=1e-14)


def test_a_bezier_of_higher_degree_keeps_the_bernstein_form():
    curve = sk.Bezier(RNG.normal(size=(5, 2)))
    assert not isinstance(curve, sk.PiecewisePolynomial)
    assert curve.hodograph().degree == 3 and isinstance(curve.hodograph(), CubicBezier)


@pytest.mark.parametrize("degree", [5, 10, 20, 40])
def test_high_degree_bezier_matches_de_casteljau(degree):
    control = RNG.normal(size=(degree + 1, 3)) * 100
    curve = sk.Bezier(control)
    t = np.r_[0.0, 1e-9, RNG.uniform(0, 1, 40), 0.5, 1 - 1e-9, 1.0]
    expected = np.array([curve.de_casteljau(v)[-1][0] for v in t])
    scale = np.abs(control).max()
    assert_allclose(curve(t), expected, rtol=0, atol=4 * degree * np.finfo(float).eps * scale)
    assert_array_equal(curve([0.0, 1.0]), control[[0, -1]])


def test_bezier_copies_and_pickles():
    for control in (P[:4], P):
        curve = sk.Bezier(control)
        for again in (copy.copy(curve), copy.deepcopy(curve), pickle.loads(pickle.dumps(curve))):
            assert type(again) is type(curve)
            assert_array_equal(again(np.linspace(0, 1, 5)), curve(np.linspace(0, 1, 5)))


@pytest.mark.parametrize("widths", [
    RNG.uniform(0.01, 3.0, 40),  # irregular: a step or two up the knots per bucket
    np.r_[np.full(20, 1e-7), np.ones(5)],  # crowded knots: binary search instead
    np.full(12, 0.1),  # uniform but not unit widths
])
def test_locating_among_non_uniform_knots(widths):
    knots = np.r_[-2.5, -2.5 + np.cumsum(widths)]
    curve = sk.PiecewisePolynomial(RNG.normal(size=(widths.size, 4, 2)), knots)
    t = np.r_[knots, np.nextafter(knots, -np.inf)[1:], np.nextafter(knots, np.inf)[:-1],
              RNG.uniform(knots[0], knots[-1], 5000)]
    segment, local = curve.locate(t)
    expected = np.clip(np.searchsorted(knots, t, side="right") - 1, 0, widths.size - 1)
    assert_array_equal(segment, expected)
    assert np.all((local >= 0) & (local <= 1))
    assert_allclose(curve(t), reference(curve, t, 0), rtol=1e-12, atol=1e-12)


def test_grid_path_in_blocks():
    # more segments and samples than one block of the product holds
    curve = sk.CatmullRom(RNG.normal(size=(301, 3)))
    per_segment = 2 * segments.GRID_BLOCK // (4 * 128) + 7
    values = curve.on_grid(per_segment, 1)
    assert values.shape == (300 * per_segment + 1, 3)
    t = curve.parameter_grid(per_segment)
    picks = RNG.integers(0, t.size, 2000)
    assert_allclose(values[picks], curve(t[picks], 1), rtol=1e-12, atol=1e-11)
    assert_allclose(values[-1], curve(curve.domain[1], 1), rtol=1e-12)
