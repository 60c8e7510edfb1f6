"""Bad input: every check of splinekit._validation, reached through the public
entry points, raises ValueError/TypeError naming the argument."""

from __future__ import annotations

import re
from fractions import Fraction

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra import numpy as hnp
from numpy.testing import assert_allclose

import splinekit as sk
from splinekit import _validation as v

P4 = np.array([[0.0, 0.0], [1.0, 2.0], [3.0, 1.0], [4.0, 3.0]])
P7 = np.vstack([P4, [[5.0, 0.0], [6.0, 1.0], [7.0, 2.0]]])


def raises(kind, match):
    """``pytest.raises`` that also refuses LinAlgError (a ValueError subclass)."""

    class Checker:
        def __enter__(self):
            self.context = pytest.raises(kind, match=match)
            self.info = self.context.__enter__()
            return self.info

        def __exit__(self, *exc):
            result = self.context.__exit__(*exc)  # fails unless kind and match fit
            error = exc[1]
            assert not isinstance(error, np.linalg.LinAlgError), error
            assert type(error) in (ValueError, TypeError), type(error)
            return result

    return Checker()


# --------------------------------------------------------------------------
# The private checks, branch by branch
# --------------------------------------------------------------------------


class TestFiniteArray:
    def test_string(self):
        with raises(TypeError, "^points must be numbers, got the string 'abc'"):
            v.as_finite_array("abc", "points")
        with raises(TypeError, "points must be numbers"):
            v.as_finite_array(b"abc", "points")

    def test_not_numbers(self):
        with raises(TypeError, "^points must be numbers, got"):
            v.as_finite_array([object(), 1.0], "points")
        with raises(TypeError, r"points must be numbers, got \[\[0, 0\], \[1\]\]"):
            v.as_finite_array([[0, 0], [1]], "points")  # ragged
        with raises(TypeError, "points must be numbers"):
            v.as_finite_array([1j, 2.0], "points")

    def test_nan_and_inf_with_index(self):
        with raises(ValueError, r"^t must be finite, but contains NaN or infinity$"):
            v.as_finite_array(float("nan"), "t")
        with raises(ValueError, r"t must be finite.*\(first at index 2\)"):
            v.as_finite_array([0.0, 1.0, np.inf], "t")
        with raises(ValueError, r"points must be finite.*\(first at index \(1, 0\)\)"):
            v.as_finite_array([[0.0, 0.0], [-np.inf, 1.0]], "points")
        with raises(ValueError, "points must be finite"):
            v.as_finite_array([[0.0, 0.0], [None, 1.0]], "points")

    def test_integer_beyond_the_float_range(self):
        with raises(ValueError, "^t must be finite, but contains a number too large"):
            v.as_finite_array([0, 10**400], "t")
        with raises(ValueError, "^points must be finite"):
            sk.BSpline([[10**400, 0]] * 5)
        with raises(ValueError, "^t must be finite"):
            sk.BSpline(P4)(10**400)

    def test_clean(self):
        array = v.as_finite_array([1, 2], "x")
        assert array.dtype == float and array.tolist() == [1.0, 2.0]


class TestReal:
    @pytest.mark.parametrize("value", [True, "0.5", None, [0.5], (0.5,)])
    def test_not_a_real_number(self, value):
        with raises(TypeError, "^t must be a real number"):
            v.as_real(value, "t")

    def test_array_of_several(self):
        with raises(TypeError, r"^t must be a single number, got an array of shape \(2,\)"):
            v.as_real(np.array([0.1, 0.2]), "t")

    def test_nan(self):
        with raises(ValueError, "^t must be finite"):
            v.as_real(float("nan"), "t")

    def test_clean(self):
        assert v.as_real(np.float32(0.5), "t") == 0.5
        assert v.as_real(np.array(0.25), "t") == 0.25
        assert isinstance(v.as_real(3, "t"), float)


class TestPoints:
    def test_one_dimensional_is_a_column(self):
        assert v.as_points([1.0, 2.0, 3.0]).shape == (3, 1)

    @pytest.mark.parametrize("shape", [(), (2, 2, 2), (1, 4, 2, 1)])
    def test_wrong_number_of_axes(self, shape):
        with raises(ValueError, r"^points must be an \(n, dim\) array with one point per row"):
            v.as_points(np.zeros(shape))

    @pytest.mark.parametrize("columns", [0, 4, 7])
    def test_wrong_number_of_columns(self, columns):
        with raises(ValueError, f"^points must have 1, 2, 3 coordinates.*got {columns}"):
            v.as_points(np.zeros((5, columns)))

    def test_too_few(self):
        with raises(ValueError, "^points needs at least 4 points, got 3"):
            v.as_points(np.zeros((3, 2)), min_count=4)
        with raises(ValueError, "^keys needs at least 2 points, got 0"):
            v.as_points([], "keys")


class TestThreeKPlusOne:
    @pytest.mark.parametrize(
        "count, hint", [(5, "4 or 7"), (6, "4 or 7"), (8, "7 or 10"), (9, "7 or 10"), (2, "4")]
    )
    def test_rule_with_a_hint(self, count, hint):
        with raises(ValueError, rf"^points must hold 3k\+1 points .*got {count}; try {hint}$"):
            v.check_three_k_plus_one(count)

    @pytest.mark.parametrize("count, k", [(4, 1), (7, 2), (31, 10)])
    def test_valid(self, count, k):
        assert v.check_three_k_plus_one(count) == k


class TestIncreasing:
    def test_not_one_dimensional(self):
        with raises(ValueError, r"^times must be a 1-D sequence of numbers, got shape \(2, 2\)"):
            v.as_increasing([[0, 1], [2, 3]], "times")

    def test_count(self):
        with raises(ValueError, r"^times must have 4 entries \(one per point\), got 3"):
            v.as_increasing([0, 1, 2], "times", count=4)

    def test_repeated(self):
        with raises(ValueError, r"^times must be strictly increasing, but entry 2 \(1\) follows 1 "
                    r"\(repeated\)"):
            v.as_increasing([0, 1, 1, 2], "times")

    def test_decreasing(self):
        with raises(ValueError, r"^times must be strictly increasing, .*\(decreasing\)"):
            v.as_increasing([0, 2, 1], "times")

    def test_clean(self):
        assert v.as_increasing([0, 0.5], "times").tolist() == [0.0, 0.5]
        assert v.as_increasing([3], "times").tolist() == [3.0]


class TestDerivative:
    @pytest.mark.parametrize("value", [1.5, 1.0, True, False, "1", None, [1], np.float64(2)])
    def test_not_an_integer(self, value):
        with raises(TypeError, "^derivative must be a non-negative integer"):
            v.as_derivative(value)

    @pytest.mark.parametrize("value", [-1, np.int64(-3)])
    def test_negative(self, value):
        with raises(ValueError, "^derivative must be a non-negative integer, got -"):
            v.as_derivative(value)

    def test_clean(self):
        assert v.as_derivative(np.int32(2)) == 2 and type(v.as_derivative(np.int32(2))) is int


class TestDomain:
    def test_below_and_above(self):
        with raises(ValueError, r"^t must lie in the domain \[0, 4\], got -0.5$"):
            v.check_domain(np.array([1.0, -0.5]), (0.0, 4.0))
        with raises(ValueError, r"^t must lie in the domain \[0, 4\], got 4.1$"):
            v.check_domain(np.array([4.1, 1.0]), (0.0, 4.0))
        with raises(ValueError, r"^u must lie in the domain \[-1, 2.5\]"):
            v.as_parameter(3.0, (-1.0, 2.5), "u")

    def test_rounding_is_clipped(self):
        clipped = v.check_domain(np.array([-1e-13, 4 + 1e-12]), (0.0, 4.0))
        assert clipped.tolist() == [0.0, 4.0]
        assert v.check_domain(np.empty(0), (0.0, 1.0)).size == 0

    def test_parameter(self):
        with raises(TypeError, "^t must be numbers"):
            v.as_parameter("0.5", (0.0, 1.0))
        with raises(ValueError, "^t must be finite"):
            v.as_parameter([0.5, np.nan], (0.0, 1.0))


# --------------------------------------------------------------------------
# Every public constructor and entry point
# --------------------------------------------------------------------------

NAN4 = P4.copy()
NAN4[2, 1] = np.nan
INF4 = P4.copy()
INF4[0, 0] = -np.inf
CUBE = np.zeros((4, 2, 2))
FOUR_COLUMNS = np.zeros((4, 4))

POINT_CONSTRUCTORS = {
    "PolynomialCurve": (sk.PolynomialCurve, 2),
    "PiecewiseCubic": (sk.PiecewiseCubic, 4),
    "Bezier": (sk.Bezier, 2),
    "BezierSpline": (sk.BezierSpline, 4),
    "BSpline": (sk.BSpline, 4),
    "BSpline(repeat_ends)": (lambda p: sk.BSpline(p, repeat_ends=True), 2),
    "NaturalSpline": (sk.NaturalSpline, 2),
    "CatmullRom": (sk.CatmullRom, 2),
    "KochanekBartels": (sk.KochanekBartels, 2),
    "Hermite": (lambda p: sk.Hermite(p, p), 2),
}


@pytest.mark.parametrize("name", sorted(POINT_CONSTRUCTORS))
class TestConstructors:
    def test_too_few_points(self, name):
        make, minimum = POINT_CONSTRUCTORS[name]
        with raises(ValueError, f"^points needs at least {minimum} points, got {minimum - 1}"):
            make(P7[: minimum - 1])

    def test_nan_and_inf(self, name):
        make, _ = POINT_CONSTRUCTORS[name]
        with raises(ValueError, r"^points must be finite.*index \(2, 1\)"):
            make(NAN4)
        with raises(ValueError, r"^points must be finite.*index \(0, 0\)"):
            make(INF4)

    def test_wrong_shape(self, name):
        make, _ = POINT_CONSTRUCTORS[name]
        with raises(ValueError, r"^points must be an \(n, dim\) array.*\(4, 2, 2\)"):
            make(CUBE)
        with raises(ValueError, "^points must have 1, 2, 3 coordinates per point.*got 4"):
            make(FOUR_COLUMNS)

    def test_bad_types(self, name):
        make, _ = POINT_CONSTRUCTORS[name]
        with raises(TypeError, "^points must be numbers, got the string"):
            make("abcd")
        with raises(TypeError, "^points must be numbers"):
            make([["a", "b"], ["c", "d"], ["e", "f"], ["g", "h"]])
        with raises(TypeError, "^points must be numbers"):
            make([[0, 0], [1, 1], [2], [3, 3]])

    def test_one_dimensional_points_are_accepted(self, name):
        make, _ = POINT_CONSTRUCTORS[name]
        curve = make([0.0, 1.0, 3.0, 2.0])
        assert curve.dim == 1
        assert np.isfinite(curve(np.linspace(*curve.domain, 11))).all()


@pytest.mark.parametrize("make", [sk.PiecewiseCubic, sk.BezierSpline], ids=["cubic", "bezier"])
@pytest.mark.parametrize("count", [5, 6, 8, 9, 11])
def test_three_k_plus_one_rule(make, count):
    with raises(ValueError, rf"^points must hold 3k\+1 points \(4, 7, 10, \.\.\.\).*got {count}"):
        make(np.zeros((count, 2)))


TIMED = {
    "PolynomialCurve": lambda p, times: sk.PolynomialCurve(p, times),
    "NaturalSpline": lambda p, times: sk.NaturalSpline(p, times=times),
    "CatmullRom": lambda p, times: sk.CatmullRom(p, times=times),
    "KochanekBartels": lambda p, times: sk.KochanekBartels(p, times=times),
    "Hermite": lambda p, times: sk.Hermite(p, p, times=times),
}


@pytest.mark.parametrize("name", sorted(TIMED))
@pytest.mark.parametrize(
    "times, message",
    [
        ([0, 1, 1, 2], r"^times must be strictly increasing, .*\(repeated\)"),
        ([0, 2, 1, 3], r"^times must be strictly increasing, .*\(decreasing\)"),
        ([3, 2, 1, 0], r"^times must be strictly increasing"),
        ([0, 1, 2], r"^times must have 4 entries \(one per point\), got 3"),
        ([0, 1, 2, 3, 4], r"^times must have 4 entries"),
        ([[0, 1, 2, 3]], r"^times must be a 1-D sequence"),
        ([0, 1, np.nan, 3], r"^times must be finite"),
        ([0, 1, 2, np.inf], r"^times must be finite"),
    ],
)
def test_bad_times(name, times, message):
    with raises(ValueError, message):
        TIMED[name](P4, times)


@pytest.mark.parametrize("name", sorted(TIMED))
def test_times_of_strings(name):
    with raises(TypeError, "^times must be numbers"):
        TIMED[name](P4, "0123")
    with raises(TypeError, "^times must be numbers"):
        TIMED[name](P4, ["0", "1", "a", "3"])


CURVES = {
    "PolynomialCurve": sk.PolynomialCurve(P4),
    "PiecewiseCubic": sk.PiecewiseCubic(P7),
    "Bezier": sk.Bezier(P7),
    "Bezier(cubic)": sk.Bezier(P4),
    "BezierSpline": sk.BezierSpline(P7),
    "BSpline": sk.BSpline(P7),
    "BSpline(repeat_ends)": sk.BSpline(P7, repeat_ends=True),
    "NaturalSpline": sk.NaturalSpline(P4, times=[1, 2, 4, 8]),
    "CatmullRom": sk.CatmullRom(P4),
    "KochanekBartels": sk.KochanekBartels(P4, 0.5),
    "Hermite": sk.Hermite(P4, P4),
}


@pytest.mark.parametrize("name", sorted(CURVES))
class TestCall:
    @pytest.mark.parametrize("derivative", [1.5, -1, True, "1", None, 2.0])
    def test_derivative(self, name, derivative):
        curve = CURVES[name]
        kind = ValueError if derivative == -1 and derivative is not True else TypeError
        with raises(kind, "^derivative must be a non-negative integer"):
            curve(curve.domain[0], derivative)

    def test_outside_the_domain_names_it(self, name):
        curve = CURVES[name]
        start, end = curve.domain
        domain = re.escape(f"[{start:g}, {end:g}]")
        for t in (start - 0.5, end + 1e-6, [start, end + 3.0], np.array([[end + 1]])):
            with raises(ValueError, f"^t must lie in the domain {domain}, got"):
                curve(t)

    def test_nan_inf_and_strings(self, name):
        curve = CURVES[name]
        for t in (np.nan, [0.5, np.inf], -np.inf):
            with raises(ValueError, "^t must be finite"):
                curve(t)
        with raises(TypeError, "^t must be numbers"):
            curve("0.5")
        with raises(TypeError, "^t must be numbers"):
            curve([None, "a"])

    def test_locate(self, name):
        curve = CURVES[name]
        if not isinstance(curve, sk.PiecewisePolynomial):
            assert not hasattr(curve, "locate")  # a single curve has no segments
            return
        with raises(ValueError, "^t must lie in the domain"):
            curve.locate(curve.domain[1] + 1)
        with raises(ValueError, "^t must be finite"):
            curve.locate(np.nan)


def test_tangents_shape_mismatch():
    with raises(ValueError, r"^tangents must have the shape of points \(4, 2\).*got \(3, 2\)"):
        sk.Hermite(P4, np.zeros((3, 2)))
    with raises(ValueError, r"^tangents must have the shape of points \(4, 2\).*got \(4, 3\)"):
        sk.Hermite(P4, np.zeros((4, 3)))
    with raises(ValueError, r"^tangents must have the shape of points.*got \(4, 1\)"):
        sk.Hermite(P4, np.zeros(4))
    with raises(ValueError, "^tangents must be finite"):
        sk.Hermite(P4, NAN4)
    with raises(TypeError, "^tangents must be numbers"):
        sk.Hermite(P4, "tangents")
    with raises(ValueError, r"^tangents must be an \(n, dim\) array"):
        sk.Hermite(P4, CUBE)


@pytest.mark.parametrize("name", ["tension", "continuity", "bias"])
class TestKochanekBartelsParameters:
    @pytest.mark.parametrize("value", [1.5, -1.01, [0, 0, 2, 0], 100])
    def test_outside_minus_one_one(self, name, value):
        with raises(ValueError, f"^{name} must lie in \\[-1, 1\\]"):
            sk.KochanekBartels(P4, **{name: value})

    @pytest.mark.parametrize("value", [[0, 0], [0, 0, 0, 0, 0], [[0, 0, 0, 0]]])
    def test_wrong_count(self, name, value):
        with raises(ValueError, f"^{name} must be one number or one per point \\(4\\)"):
            sk.KochanekBartels(P4, **{name: value})

    def test_nan_and_strings(self, name):
        with raises(ValueError, f"^{name} must be finite"):
            sk.KochanekBartels(P4, **{name: np.nan})
        with raises(TypeError, f"^{name} must be numbers"):
            sk.KochanekBartels(P4, **{name: "0.5"})

    def test_bounds_are_allowed(self, name):
        for value in (-1.0, 1.0, [-1, 1, 0, 0.5]):
            curve = sk.KochanekBartels(P4, **{name: value})
            assert np.isfinite(curve(np.linspace(0, 3, 13))).all()


def test_repeat_ends_must_be_a_bool():
    for value in ("yes", None, 1, 0.0):
        with raises(TypeError, "^repeat_ends must be True or False"):
            sk.BSpline(P4, repeat_ends=value)
    assert sk.BSpline(P4, repeat_ends=np.bool_(True)).repeat_ends


class TestBasisFunctions:
    def test_power_basis(self):
        with raises(TypeError, "^derivative must be"):
            sk.power_basis(0.5, 1.5)
        with raises(ValueError, "^derivative must be"):
            sk.power_basis(0.5, -1)
        with raises(ValueError, r"^t must be a number or a 1-D array, got shape \(2, 2\)"):
            sk.power_basis(np.zeros((2, 2)))
        with raises(ValueError, "^t must be finite"):
            sk.power_basis([0.0, np.nan])
        with raises(TypeError, "^t must be numbers"):
            sk.power_basis("t")

    @pytest.mark.parametrize("degree", [-1, 1.5, "3", None, True])
    def test_power_basis_degree(self, degree):
        with raises((ValueError, TypeError), "^degree must be"):
            sk.power_basis(0.5, degree=degree)

    def test_blending(self):
        with raises(ValueError, r"^M must be a square basis matrix such as M_B, got shape \(3,"):
            sk.blending(np.zeros((3, 4)), 0.5)
        with raises(ValueError, "^M must be a square basis matrix"):
            sk.blending(np.zeros(4), 0.5)
        with raises(TypeError, "^M must be numbers"):
            sk.blending("M_B", 0.5)
        with raises(ValueError, "^M must be finite"):
            sk.blending(np.full((4, 4), np.nan), 0.5)
        with raises(TypeError, "^derivative must be"):
            sk.blending(sk.M_B, 0.5, derivative="1")
        with raises(ValueError, "^t must be finite"):
            sk.blending(sk.M_B, np.inf)

    def test_interpolation_matrix(self):
        with raises(ValueError, r"^times must be strictly increasing.*\(repeated\)"):
            sk.interpolation_matrix([0, 0.5, 0.5, 1])
        with raises(ValueError, "^times needs at least 2 parameters, got 1"):
            sk.interpolation_matrix([0.5])
        with raises(ValueError, "^times must be a 1-D sequence"):
            sk.interpolation_matrix(np.eye(4))
        with raises(ValueError, "ill-conditioned"):
            sk.interpolation_matrix(np.linspace(0, 1, 40))
        with raises(ValueError, "ill-conditioned"):
            sk.interpolation_matrix([0, 1e-9, 2e-9, 1])
        with raises(TypeError, "^times must be numbers"):
            sk.interpolation_matrix("0123")

    @pytest.mark.parametrize("degree", [-1, 2.5, "3", None, True])
    def test_bernstein_degree(self, degree):
        with raises((ValueError, TypeError), "^degree must be"):
            sk.bernstein(degree, 0.5)
        with raises((ValueError, TypeError), "^degree must be"):
            sk.bernstein_matrix(degree)

    def test_bernstein_t(self):
        with raises(ValueError, "^t must be finite"):
            sk.bernstein(3, [0.5, np.nan])
        with raises(TypeError, "^t must be numbers"):
            sk.bernstein(3, "t")

    def test_bspline_basis(self):
        for i in (1.0, "1", None, True):
            with raises(TypeError, "^i must be an integer index"):
                sk.bspline_basis(i, 0.5)
        with raises(ValueError, "^t must be finite"):
            sk.bspline_basis(0, np.nan)
        with raises(TypeError, "^derivative must be"):
            sk.bspline_basis(0, 0.5, derivative=0.5)


class TestDeriveMatrix:
    good = [(0, 0, [1, 0, 0, 0]), (0, 1, [0, 0, 0, 1]), (1, 0, [-3, 3, 0, 0]),
            (1, 1, [0, 0, -3, 3])]

    def test_empty(self):
        with raises(ValueError, "^conditions must hold .* got none"):
            sk.derive_matrix([])

    def test_not_a_sequence(self):
        with raises(TypeError, "^conditions must be a sequence of"):
            sk.derive_matrix(5)

    def test_not_a_triple(self):
        with raises(TypeError, r"^conditions\[1\] must be a triple \(derivative, t, weights\)"):
            sk.derive_matrix([self.good[0], (0, 1), *self.good[2:]])
        with raises(TypeError, r"^conditions\[0\] must be a triple"):
            sk.derive_matrix([5, *self.good[1:]])

    def test_wrong_number_of_weights(self):
        with raises(ValueError, r"^conditions\[2\] has 3 weights; expected one per control point"):
            sk.derive_matrix([*self.good[:2], (1, 0, [-3, 3, 0]), self.good[3]])

    def test_weights_not_a_sequence(self):
        with raises(TypeError, r"^conditions\[1\] weights must be a sequence"):
            sk.derive_matrix([self.good[0], (0, 1, 5), *self.good[2:]])

    def test_bad_numbers(self):
        with raises(ValueError, r"^conditions\[0\] t must be a number or a fraction"):
            sk.derive_matrix([(0, "abc", [1, 0, 0, 0]), *self.good[1:]])
        with raises(ValueError, r"^conditions\[0\] t must be finite"):
            sk.derive_matrix([(0, float("nan"), [1, 0, 0, 0]), *self.good[1:]])
        with raises(ValueError, r"^conditions\[3\] weights must be finite"):
            sk.derive_matrix([*self.good[:3], (1, 1, [0, 0, np.inf, 3])])
        with raises(TypeError, r"^conditions\[3\] weights must be a number or a fraction"):
            sk.derive_matrix([*self.good[:3], (1, 1, [0, 0, None, 3])])

    def test_weights_as_a_string(self):
        with raises(TypeError, r"^conditions\[0\] weights must be a sequence of 4 numbers"):
            sk.derive_matrix([(0, 0, "1000"), *self.good[1:]])

    def test_fraction_strings(self):
        with raises(ValueError, r"^conditions\[1\] weights must be a number or a fraction"):
            sk.derive_matrix([self.good[0], (0, 1, [0, 0, 0, "1/0"]), *self.good[2:]])
        derived = sk.derive_matrix([(0, " 0 ", ["1", 0, 0, 0]), *self.good[1:]])
        assert derived.entries[0] == [1, -3, 3, -1]

    def test_exact_matrix_entries(self):
        with raises(ValueError, "^entries must be a non-empty list of rows of equal length"):
            sk.ExactMatrix([])
        with raises(ValueError, "^entries must be a non-empty list of rows of equal length"):
            sk.ExactMatrix([[1, 2], [3]])
        with raises(TypeError, "^entries must be a list of rows"):
            sk.ExactMatrix([1, 2])
        with raises(TypeError, "^entries must be a number or a fraction"):
            sk.ExactMatrix([[1, None]])
        assert sk.ExactMatrix([["1/2", 0.25]]).entries == [[Fraction(1, 2), Fraction(1, 4)]]

    def test_bad_derivative(self):
        with raises(TypeError, "^derivative must be a non-negative integer"):
            sk.derive_matrix([(0.5, 0, [1, 0, 0, 0]), *self.good[1:]])
        with raises(ValueError, "^derivative must be a non-negative integer"):
            sk.derive_matrix([(-1, 0, [1, 0, 0, 0]), *self.good[1:]])

    def test_dependent_conditions(self):
        with raises(ValueError, "do not determine a unique cubic: they are linearly dependent"):
            sk.derive_matrix([self.good[0]] * 4)
        # the third derivative at two places says the same thing twice
        with raises(ValueError, "linearly dependent"):
            sk.derive_matrix([*self.good[:2], (3, 0, [0, 0, 0, 1]), (3, 1, [0, 0, 0, 1])])


class TestCurveMethods:
    def test_de_casteljau_and_split(self):
        curve = sk.Bezier(P4)
        for method in (curve.de_casteljau, curve.split):
            with raises(ValueError, r"^t must lie in the domain \[0, 1\], got 1.5"):
                method(1.5)
            with raises(TypeError, "^t must be a single number"):
                method(np.array([0.2, 0.3]))
            with raises(TypeError, "^t must be a real number"):
                method("0.5")
            with raises(ValueError, "^t must be finite"):
                method(np.nan)

    def test_bezier_spline_piece(self):
        curve = sk.BezierSpline(P7)
        for i in (2, 10):
            with raises(ValueError, f"^i must be in 0..1, got {i}"):
                curve.piece(i)
        with raises(ValueError, "^i must be an integer >= 0, got -1"):
            curve.piece(-1)
        for i in (0.5, "0", None, True):
            with raises(TypeError, "^i must be an integer"):
                curve.piece(i)

    def test_basis_functions(self):
        curve = sk.BSpline(P7)
        with raises(ValueError, r"^t must lie in the domain \[0, 4\]"):
            curve.basis_functions(4.5)
        with raises(TypeError, "^derivative must be"):
            curve.basis_functions(0.5, derivative=1.0)

    def test_evaluate_segment(self):
        curve = sk.BSpline(P7)
        with raises(ValueError, "^segment must be in 0..3, got -1$"):
            curve.evaluate_segment(-1, 0.5)
        with raises(ValueError, "^segment must be in 0..3, got 4$"):
            curve.evaluate_segment([0, 4], 0.5)
        with raises(TypeError, "^segment must be an integer index"):
            curve.evaluate_segment(1.0, 0.5)
        with raises(ValueError, r"^local must lie in \[0, 1\]"):
            curve.evaluate_segment(1, 1.5)
        with raises(ValueError, "^local must be finite"):
            curve.evaluate_segment(1, np.nan)
        with raises(TypeError, "^derivative must be"):
            curve.evaluate_segment(1, 0.5, derivative=-0.5)
        with raises(ValueError, "^segment and local must broadcast"):
            curve.evaluate_segment([0, 1, 2], [0.1, 0.2])

    def test_continuity(self):
        with raises(TypeError, "^curve must be a splinekit curve, got ndarray"):
            sk.continuity(P4)
        for orders in (1.5, "3", None, True):
            with raises(TypeError, "^orders must be"):
                sk.continuity(sk.BSpline(P7), orders=orders)
        with raises(ValueError, "^orders must be"):
            sk.continuity(sk.BSpline(P7), orders=0)

    def test_piecewise_polynomial(self):
        with raises(ValueError, r"^coefficients must have shape \(segments, order, dim\)"):
            sk.PiecewisePolynomial(np.zeros((4, 2)), [0, 1, 2, 3, 4])
        with raises(ValueError, r"^coefficients must have shape \(segments, order, dim\)"):
            sk.PiecewisePolynomial(np.zeros((0, 4, 2)), [0])
        with raises(ValueError, r"^coefficients must have shape .* at least one"):
            sk.PiecewisePolynomial(np.zeros((1, 0, 2)), [0, 1])
        with raises(ValueError, r"^coefficients must have shape .* at least one"):
            sk.PiecewisePolynomial(np.zeros((1, 4, 0)), [0, 1])
        with raises(ValueError, r"^knots must have 3 entries"):
            sk.PiecewisePolynomial(np.zeros((2, 4, 2)), [0, 1])
        with raises(ValueError, r"^knots must be strictly increasing"):
            sk.PiecewisePolynomial(np.zeros((2, 4, 2)), [0, 1, 1])
        with raises(ValueError, "^coefficients must be finite"):
            sk.PiecewisePolynomial(np.full((1, 4, 2), np.nan), [0, 1])
        with raises(TypeError, "^points must be numbers"):
            sk.PiecewisePolynomial(np.zeros((1, 4, 2)), [0, 1], points="ab")


# --------------------------------------------------------------------------
# Fuzz: whatever comes in, only ValueError / TypeError come out
# --------------------------------------------------------------------------

garbage = st.one_of(
    st.none(),
    st.booleans(),
    st.text(max_size=4),
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(-5, 12),
    st.just(10**400),
    st.lists(st.floats(-10, 10), max_size=6),
    st.lists(st.lists(st.floats(allow_nan=True), max_size=4), max_size=8),
    hnp.arrays(
        np.float64,
        hnp.array_shapes(min_dims=0, max_dims=4, min_side=0, max_side=6),
        elements=st.floats(-1e3, 1e3) | st.just(np.nan) | st.just(np.inf),
    ),
)

ENTRY_POINTS = [
    lambda a, b: sk.PolynomialCurve(a, b),
    lambda a, b: sk.PiecewiseCubic(a),
    lambda a, b: sk.Bezier(a),
    lambda a, b: sk.BezierSpline(a),
    lambda a, b: sk.BSpline(a, b),
    lambda a, b: sk.NaturalSpline(a, b),
    lambda a, b: sk.CatmullRom(a, b),
    lambda a, b: sk.KochanekBartels(a, b),
    lambda a, b: sk.KochanekBartels(P4, a, b),
    lambda a, b: sk.Hermite(a, b),
    lambda a, b: sk.Hermite(P4, a, b),
    lambda a, b: sk.PiecewisePolynomial(a, b),
    lambda a, b: sk.power_basis(a, b),
    lambda a, b: sk.blending(a, b),
    lambda a, b: sk.interpolation_matrix(a),
    lambda a, b: sk.bernstein(a, b),
    lambda a, b: sk.bspline_basis(a, b),
    lambda a, b: sk.derive_matrix([(0, a, b)] * 4),
    lambda a, b: sk.BSpline(P7)(a, b),
    lambda a, b: sk.Bezier(P7)(a, b),
    lambda a, b: sk.PolynomialCurve(P4)(a, b),
    lambda a, b: sk.BSpline(P7).evaluate_segment(a, b),
    lambda a, b: sk.BSpline(P7).basis_functions(a, b),
    lambda a, b: sk.Bezier(P4).split(a),
    lambda a, b: sk.continuity(sk.BSpline(P7), a),
]


@settings(max_examples=150, deadline=None)
@given(index=st.integers(0, len(ENTRY_POINTS) - 1), a=garbage, b=garbage)
def test_bad_input_raises_only_value_or_type_errors(index, a, b):
    try:
        result = ENTRY_POINTS[index](a, b)
    except (ValueError, TypeError) as error:
        assert not isinstance(error, np.linalg.LinAlgError), error
        assert str(error), "an error without a message"
        return
    # accepted input gives finite numbers, never a silent NaN
    if isinstance(result, sk.Curve):
        result = result(np.linspace(*result.domain, 7))
    if isinstance(result, tuple):
        result = np.concatenate([np.ravel(r.points) for r in result])
    assert np.all(np.isfinite(np.asarray(result, dtype=float)))


def test_accepted_edge_values_give_finite_results():
    assert_allclose(sk.BSpline(P7)(4.0 + 1e-13), sk.BSpline(P7)(4.0))
    assert sk.BSpline(P7)(np.empty((0, 3))).shape == (0, 3, 2)
    assert np.isfinite(sk.PolynomialCurve(P4, [0, 1e-9, 2e-9, 3e-9])(1.5e-9)).all()


def test_huge_integers_are_a_clear_value_error_not_an_overflow():
    with pytest.raises(ValueError, match="i must be a control point index"):
        sk.bspline_basis(10**300, 0.5)
    curve = sk.BSpline([[0, 0], [1, 1], [2, 0], [3, 1]])
    with pytest.raises(ValueError, match="steps must be at most"):
        sk.ArcLengthTable(curve, 10**300)
    with pytest.raises(ValueError, match="n must be at most"):
        sk.sample(curve, 10**30)


def test_parameters_whose_powers_overflow_are_refused_not_nan():
    with pytest.raises(ValueError, match="too large"):
        sk.blending(sk.M_B, 1e200)
    with pytest.raises(ValueError, match="too large"):
        sk.power_basis([0.5, 1e120])


def test_bspline_basis_far_outside_its_support_is_zero_without_warnings():
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        values = sk.bspline_basis(0, np.array([1e300, -1e300, -3.0, 1.0]))
    assert np.array_equal(values, np.zeros(4))
