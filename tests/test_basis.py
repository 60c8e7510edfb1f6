"""The lecture's basis matrices, the power basis and the blending functions."""

from __future__ import annotations

from fractions import Fraction as F

import numpy as np
import pytest
from numpy.testing import assert_allclose, assert_array_equal

import splinekit as sk

# The matrices exactly as printed in the syllabus (sections 2-4), as integers
# times a common factor, so that the comparison does not depend on how the
# library spells them.
SYLLABUS = {
    "M_I": (F(1, 2), [[2, -11, 18, -9], [0, 18, -45, 27], [0, -9, 36, -27], [0, 2, -9, 9]]),
    "M_B": (F(1), [[1, -3, 3, -1], [0, 3, -6, 3], [0, 0, 3, -3], [0, 0, 0, 1]]),
    "M_S": (F(1, 6), [[1, -3, 3, -1], [4, 0, -6, 3], [1, 3, 3, -3], [0, 0, 0, 1]]),
    # Hermite, geometry (p0, p1, m0, m1): rows are h00, h01, h10, h11
    "M_H": (F(1), [[1, 0, -3, 2], [0, 0, 3, -2], [0, 1, -2, 1], [0, 0, -1, 1]]),
    # Catmull-Rom, geometry (p_{i-1}, p_i, p_{i+1}, p_{i+2})
    "M_CR": (F(1, 2), [[0, -1, 2, -1], [2, 0, -5, 3], [0, 1, 4, -3], [0, 0, -1, 1]]),
}

E = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]

# The lecture's geometric conditions (derivative, t, weights of p0..p3).
CONDITIONS = {
    # interpolation at t = 0, 1/3, 2/3, 1
    "M_I": [(0, 0, E[0]), (0, "1/3", E[1]), (0, F(2, 3), E[2]), (0, 1, E[3])],
    # end points and end derivatives 3 (p1 - p0), 3 (p3 - p2)
    "M_B": [(0, 0, E[0]), (0, 1, E[3]), (1, 0, [-3, 3, 0, 0]), (1, 1, [0, 0, -3, 3])],
    # r(0) = (p0 + 4 p1 + p2)/6, r(1) = (p1 + 4 p2 + p3)/6, r'(0) = (p2 - p0)/2, ...
    "M_S": [
        (0, 0, ["1/6", "4/6", "1/6", 0]),
        (0, 1, [0, "1/6", "2/3", "1/6"]),
        (1, 0, ["-1/2", 0, "1/2", 0]),
        (1, 1, [0, F(-1, 2), 0, F(1, 2)]),
    ],
    "M_H": [(0, 0, E[0]), (0, 1, E[1]), (1, 0, E[2]), (1, 1, E[3])],
    "M_CR": [
        (0, 0, E[1]),
        (0, 1, E[2]),
        (1, 0, ["-1/2", 0, "1/2", 0]),
        (1, 1, [0, "-1/2", 0, "1/2"]),
    ],
}


def exact(name: str) -> list[list[F]]:
    factor, integers = SYLLABUS[name]
    return [[factor * v for v in row] for row in integers]


@pytest.mark.parametrize("name", sorted(SYLLABUS))
def test_matrix_is_the_syllabus_matrix(name):
    factor, integers = SYLLABUS[name]
    matrix = getattr(sk, name)
    assert matrix.shape == (4, 4)
    assert matrix.dtype == float
    # exact up to the one rounding of 1/6 (or 1/2, which is exact)
    assert_allclose(matrix, float(factor) * np.array(integers, dtype=float), rtol=0, atol=1e-16)
    assert_array_equal(np.rint(matrix / float(factor)), integers)


@pytest.mark.parametrize("name", sorted(SYLLABUS))
def test_matrices_are_read_only(name):
    with pytest.raises(ValueError):
        getattr(sk, name)[0, 0] = 5.0


@pytest.mark.parametrize("name", sorted(CONDITIONS))
def test_derive_matrix_rebuilds_the_matrix_exactly(name):
    derived = sk.derive_matrix(CONDITIONS[name])
    assert isinstance(derived, sk.ExactMatrix)
    assert derived.shape == (4, 4)
    assert derived.entries == exact(name)
    assert all(isinstance(v, F) for row in derived.entries for v in row)
    factor, integers = SYLLABUS[name]
    assert derived.common_factor == (factor, integers)
    assert_allclose(np.asarray(derived), getattr(sk, name), rtol=0, atol=1e-16)


def test_exact_matrix_shows_fractions():
    derived = sk.derive_matrix(CONDITIONS["M_S"])
    text = repr(derived)
    assert text.startswith("1/6 * [[")
    assert "-6" in text and "4" in text
    latex = derived._repr_latex_()
    assert r"\frac{1}{6}" in latex and r"\begin{pmatrix}" in latex
    # M_B needs no factor
    assert repr(sk.derive_matrix(CONDITIONS["M_B"])).startswith("[[")
    assert r"\frac" not in sk.derive_matrix(CONDITIONS["M_B"])._repr_latex_()


def test_exact_matrix_equality_and_hash():
    a = sk.derive_matrix(CONDITIONS["M_B"])
    b = sk.derive_matrix(list(reversed(CONDITIONS["M_B"])))  # order of conditions is free
    assert a == b and hash(a) == hash(b)
    assert a != sk.derive_matrix(CONDITIONS["M_S"])
    assert np.asarray(a, dtype=np.float32).dtype == np.float32


def test_derive_matrix_non_uniform_interpolation_matches_interpolation_matrix():
    times = [0, F(1, 4), F(1, 2), 1]
    derived = sk.derive_matrix([(0, t, E[k]) for k, t in enumerate(times)])
    assert_allclose(np.asarray(derived), sk.interpolation_matrix([0, 0.25, 0.5, 1]), atol=1e-12)


def test_derive_matrix_quadratic_and_second_derivative_conditions():
    # three conditions give a 3x3 matrix: quadratic Bezier from r(0), r(1), r'(0)
    derived = sk.derive_matrix([(0, 0, [1, 0, 0]), (0, 1, [0, 0, 1]), (1, 0, [-2, 2, 0])])
    assert derived.entries == [[1, -2, 1], [0, 2, -2], [0, 0, 1]]
    # r''(0) of the cubic Bezier is 6 (p0 - 2 p1 + p2): replace r'(1) by it
    conditions = CONDITIONS["M_B"][:3] + [(2, 0, [6, -12, 6, 0])]
    assert sk.derive_matrix(conditions).entries == exact("M_B")


def test_interpolation_matrix_uniform_is_M_I():
    assert_allclose(sk.interpolation_matrix((0, 1 / 3, 2 / 3, 1)), sk.M_I, rtol=0, atol=1e-12)


def test_interpolation_matrix_inverts_A():
    times = np.array([0.0, 0.1, 0.7, 1.0])
    A = np.vstack([times**k for k in range(4)])  # column k is u(t_k)
    M = sk.interpolation_matrix(times)
    assert_allclose(M @ A, np.eye(4), atol=1e-12)
    # the blending functions interpolate: b(t_k) = e_k
    assert_allclose(sk.blending(M, times), np.eye(4), atol=1e-12)


def test_interpolation_matrix_other_sizes():
    assert_allclose(sk.interpolation_matrix([0, 1]), [[1, -1], [0, 1]], atol=1e-15)
    M = sk.interpolation_matrix(np.linspace(0, 1, 6))
    assert M.shape == (6, 6)
    assert_allclose(sk.blending(M, np.linspace(0, 1, 6)), np.eye(6), atol=1e-9)


def test_power_basis_and_derivatives():
    t = np.array([-1.0, 0.0, 0.5, 2.0])
    one, zero = np.ones_like(t), np.zeros_like(t)
    expected = {
        0: [one, t, t**2, t**3],
        1: [zero, one, 2 * t, 3 * t**2],
        2: [zero, zero, 2 * one, 6 * t],
        3: [zero, zero, zero, 6 * one],
        4: [zero, zero, zero, zero],
        7: [zero, zero, zero, zero],
    }
    for d, columns in expected.items():
        assert_array_equal(sk.power_basis(t, d), np.column_stack(columns))


def test_power_basis_shapes_and_degree():
    assert sk.power_basis(0.5).shape == (4,)
    assert_array_equal(sk.power_basis(0.5), [1, 0.5, 0.25, 0.125])
    assert sk.power_basis([0.5]).shape == (1, 4)
    assert sk.power_basis(np.linspace(0, 1, 7)).shape == (7, 4)
    assert sk.power_basis(np.empty(0)).shape == (0, 4)
    assert_array_equal(sk.power_basis(2.0, degree=5), [1, 2, 4, 8, 16, 32])
    assert_array_equal(sk.power_basis(2.0, derivative=2, degree=5), [0, 0, 2, 12, 48, 160])
    assert_array_equal(sk.power_basis(2.0, degree=0), [1])


T01 = np.linspace(0.0, 1.0, 2001)


@pytest.mark.parametrize("name", ["M_I", "M_B", "M_S", "M_CR"])
def test_blending_rows_sum_to_one(name):
    M = getattr(sk, name)
    weights = sk.blending(M, T01)
    assert weights.shape == (T01.size, 4)
    assert_allclose(weights.sum(axis=1), 1.0, atol=1e-14)
    for d in (1, 2, 3):
        assert_allclose(sk.blending(M, T01, d).sum(axis=1), 0.0, atol=1e-12)


def test_hermite_blending_point_weights_sum_to_one():
    weights = sk.blending(sk.M_H, T01)
    assert_allclose(weights[:, :2].sum(axis=1), 1.0, atol=1e-14)
    assert_allclose(weights[[0, -1]], [[1, 0, 0, 0], [0, 1, 0, 0]], atol=1e-15)
    assert_allclose(sk.blending(sk.M_H, [0.0, 1.0], 1), [[0, 0, 1, 0], [0, 0, 0, 1]], atol=1e-15)


@pytest.mark.parametrize("name", ["M_B", "M_S"])
def test_bernstein_and_bspline_blending_between_zero_and_one(name):
    weights = sk.blending(getattr(sk, name), T01)
    # the power-basis form rounds b_0(1) = (1 - 3 + 3 - 1) / 6 to about -3e-17
    assert weights.min() >= -1e-15
    assert weights.max() <= 1.0 + 1e-15


def test_bezier_blending_is_bernstein():
    t = T01
    expected = np.column_stack([(1 - t) ** 3, 3 * t * (1 - t) ** 2, 3 * t**2 * (1 - t), t**3])
    assert_allclose(sk.blending(sk.M_B, t), expected, atol=1e-14)
    assert_allclose(sk.bernstein(3, t), expected, atol=1e-14)
    assert_array_equal(sk.bernstein_matrix(3), sk.M_B)


def test_bspline_blending_is_the_syllabus_formula():
    t = T01
    expected = np.column_stack(
        [(1 - t) ** 3, 4 - 6 * t**2 + 3 * t**3, 1 + 3 * t + 3 * t**2 - 3 * t**3, t**3]
    ) / 6
    assert_allclose(sk.blending(sk.M_S, t), expected, atol=1e-14)


def test_interpolation_blending_leaves_the_convex_hull():
    """The lecture's point: M_I's blending functions go below 0 and above 1."""
    weights = sk.blending(sk.M_I, np.linspace(0, 1, 100001))
    assert weights.min() == pytest.approx(-0.316, abs=1e-3)
    assert weights.max() == pytest.approx(1.056, abs=1e-3)
    assert weights.min() < 0 and weights.max() > 1
    # and they interpolate: b(k/3) = e_k
    assert_allclose(sk.blending(sk.M_I, [0, 1 / 3, 2 / 3, 1]), np.eye(4), atol=1e-14)


def test_blending_scalar_and_derivative_shapes():
    assert sk.blending(sk.M_B, 0.25).shape == (4,)
    assert sk.blending(sk.M_B, [0.25, 0.5], derivative=2).shape == (2, 4)
    # derivative of the Bernstein weights at 0: 3 (-1, 1, 0, 0)
    assert_allclose(sk.blending(sk.M_B, 0.0, 1), [-3, 3, 0, 0], atol=1e-15)


@pytest.mark.parametrize("degree", [0, 1, 2, 5, 9])
def test_bernstein_any_degree(degree):
    t = np.linspace(0, 1, 101)
    values = sk.bernstein(degree, t)
    assert values.shape == (101, degree + 1)
    assert values.min() >= 0
    assert_allclose(values.sum(axis=1), 1.0, atol=1e-13)
    # the power-basis matrix gives the same polynomials
    matrix = sk.bernstein_matrix(degree)
    assert_allclose(sk.blending(matrix, t), values, atol=1e-10)
    assert sk.bernstein(degree, 0.3).shape == (degree + 1,)
