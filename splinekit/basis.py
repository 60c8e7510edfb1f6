"""The power basis, the lecture's 4x4 basis matrices and blending functions.

Notation of the lecture: control points are the columns of ``P`` (dim x 4),
``u(t) = (1, t, t^2, t^3)^T`` and one cubic segment is ``r(t) = P · M · u(t)``.
The blending functions are ``b(t) = M · u(t)``, so ``r(t) = sum_i b_i(t) p_i``.

In code points are rows, so the same curve reads ``u(t) @ M.T @ points``;
the matrices below are the lecture's matrices exactly as printed.
"""

from __future__ import annotations

from fractions import Fraction
from math import gcd, lcm
from typing import Any

import numpy as np

from ._validation import as_count, as_derivative, as_finite_array, as_increasing

__all__ = [
    "M_I",
    "M_B",
    "M_S",
    "M_H",
    "M_CR",
    "power_basis",
    "blending",
    "interpolation_matrix",
]

#: Uniform cubic interpolation, ``t_k = 0, 1/3, 2/3, 1`` (syllabus section 2).
M_I = 0.5 * np.array(
    [
        [2.0, -11.0, 18.0, -9.0],
        [0.0, 18.0, -45.0, 27.0],
        [0.0, -9.0, 36.0, -27.0],
        [0.0, 2.0, -9.0, 9.0],
    ]
)

#: Bézier geometry matrix (syllabus section 3); its rows are the Bernstein
#: polynomials ``(1-t)^3, 3t(1-t)^2, 3t^2(1-t), t^3`` in the power basis.
M_B = np.array(
    [
        [1.0, -3.0, 3.0, -1.0],
        [0.0, 3.0, -6.0, 3.0],
        [0.0, 0.0, 3.0, -3.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
)

#: Uniform cubic B-spline (syllabus section 4).
M_S = np.array(
    [
        [1.0, -3.0, 3.0, -1.0],
        [4.0, 0.0, -6.0, 3.0],
        [1.0, 3.0, 3.0, -3.0],
        [0.0, 0.0, 0.0, 1.0],
    ]
) / 6.0

#: Cubic Hermite, geometry ``(p0, p1, m0, m1)``: end points and end tangents.
M_H = np.array(
    [
        [1.0, 0.0, -3.0, 2.0],
        [0.0, 0.0, 3.0, -2.0],
        [0.0, 1.0, -2.0, 1.0],
        [0.0, 0.0, -1.0, 1.0],
    ]
)

#: Uniform Catmull-Rom, geometry ``(p_{i-1}, p_i, p_{i+1}, p_{i+2})``: the
#: Hermite segment from ``p_i`` to ``p_{i+1}`` with tangents
#: ``m_i = (p_{i+1} - p_{i-1}) / 2``.
M_CR = 0.5 * np.array(
    [
        [0.0, -1.0, 2.0, -1.0],
        [2.0, 0.0, -5.0, 3.0],
        [0.0, 1.0, 4.0, -3.0],
        [0.0, 0.0, -1.0, 1.0],
    ]
)

for _matrix in (M_I, M_B, M_S, M_H, M_CR):
    _matrix.setflags(write=False)
del _matrix


def _derivative_factors(degree: int, derivative: int) -> np.ndarray:
    """``k! / (k - d)!`` for k = 0..degree (zero where k < d)."""
    k = np.arange(degree + 1)
    factors = np.ones(degree + 1)
    for j in range(derivative):
        factors = factors * (k - j)
    return np.where(k >= derivative, factors, 0.0)


def power_basis(t: Any, derivative: int = 0, degree: int = 3) -> np.ndarray:
    """Rows ``u(t) = (1, t, t^2, t^3)`` or their derivatives.

    Parameters
    ----------
    t : float or array_like, shape (N,)
        Parameter values (any real numbers: the power basis has no domain).
    derivative : int, default 0
        Order ``d`` of the derivative: row entries ``k!/(k-d)! t^(k-d)``.
    degree : int, default 3
        Highest power; the lecture's cubic basis has ``degree = 3``.

    Returns
    -------
    ndarray, shape (N, degree + 1)
        One row per parameter (a 1-D row for scalar ``t``).
    """
    derivative = as_derivative(derivative)
    degree = as_count(degree, "degree", minimum=0)
    values = as_finite_array(t, "t")
    scalar = values.ndim == 0
    values = np.atleast_1d(values)
    if values.ndim != 1:
        raise ValueError(f"t must be a number or a 1-D array, got shape {values.shape}")
    # beyond the degree every derivative vanishes (and huge orders must not overflow)
    derivative = min(derivative, degree + 1)
    k = np.arange(degree + 1)
    exponents = np.maximum(k - derivative, 0)
    with np.errstate(over="ignore"):
        rows = _derivative_factors(degree, derivative) * values[:, None] ** exponents
    if not np.all(np.isfinite(rows)):
        worst = values[np.argmax(~np.all(np.isfinite(rows), axis=1))]
        raise ValueError(f"t = {worst:g} is too large: its powers t^k overflow a float")
    return rows[0] if scalar else rows


def blending(M: Any, t: Any, derivative: int = 0) -> np.ndarray:
    """Blending functions ``b(t) = M · u(t)``, one row per parameter.

    Row ``j`` of the result holds ``b_0(t_j) .. b_3(t_j)``, the weights of the
    four control points, so a point of the curve is ``blending(M, t) @ points``.

    Parameters
    ----------
    M : array_like, shape (4, 4)
        A basis matrix in the lecture's convention (rows: control points,
        columns: powers of t), e.g. ``M_B``.
    t : float or array_like, shape (N,)
        Local parameters.
    derivative : int, default 0
        Derivative order of the blending functions.
    """
    matrix = as_finite_array(M, "M")
    if matrix.ndim != 2 or matrix.shape[0] != matrix.shape[1]:
        raise ValueError(f"M must be a square basis matrix such as M_B, got shape {matrix.shape}")
    rows = power_basis(t, derivative, degree=matrix.shape[1] - 1)
    return rows @ matrix.T


def interpolation_matrix(times: Any) -> np.ndarray:
    """``M_I = A^-1`` for interpolation at the parameters ``times``.

    Column ``k`` of ``A`` is ``u(t_k)``; the interpolation conditions
    ``r(t_k) = p_k`` read ``C · A = P``, so ``C = P · A^-1`` (syllabus
    section 2). With ``times = (0, 1/3, 2/3, 1)`` this is ``M_I``. Any number
    ``n >= 2`` of distinct increasing parameters gives the ``n x n`` matrix
    of the degree ``n - 1`` interpolating polynomial.
    """
    values = as_increasing(times, "times")
    if values.size < 2:
        raise ValueError(f"times needs at least 2 parameters, got {values.size}")
    degree = values.size - 1
    A = power_basis(values, degree=degree).T
    condition = np.linalg.cond(A)
    if not np.isfinite(condition) or condition > 1e14:
        raise ValueError(
            f"the power-basis matrix A for these {values.size} times is too ill-conditioned "
            f"to invert (condition number {condition:.1e}); use fewer points or times "
            "spread further apart"
        )
    return np.linalg.inv(A)


# --------------------------------------------------------------------------
# Exact derivation of a basis matrix from geometric conditions
# --------------------------------------------------------------------------


def _fraction(value: Any, name: str = "value") -> Fraction:
    """An exact fraction from an int, a Fraction, a float or a string like ``"1/6"``."""
    expected = f"{name} must be a number or a fraction such as '1/6', got {value!r}"
    if isinstance(value, Fraction):
        return value
    if isinstance(value, (int, np.integer)):
        return Fraction(int(value))
    if isinstance(value, str):
        try:
            return Fraction(value.strip())
        except (ValueError, ZeroDivisionError) as error:
            raise ValueError(expected) from error
    if isinstance(value, (float, np.floating)):
        if not np.isfinite(value):
            raise ValueError(f"{name} must be finite, got {value!r}")
        return Fraction(float(value)).limit_denominator(10**6)
    raise TypeError(expected)


class ExactMatrix:
    """A matrix of exact fractions, shown as the lecture prints it.

    ``np.asarray(m)`` gives the float array; ``m.entries`` the fractions;
    ``m.common_factor`` pulls out a common denominator (``1/6 [[...]]``).
    """

    def __init__(self, entries: list[list[Fraction]]):
        try:
            rows = [list(row) for row in entries]
        except TypeError as error:
            raise TypeError(f"entries must be a list of rows, got {entries!r}") from error
        if not rows or not rows[0] or any(len(row) != len(rows[0]) for row in rows):
            raise ValueError("entries must be a non-empty list of rows of equal length")
        self.entries = [[_fraction(v, "entries") for v in row] for row in rows]

    @property
    def shape(self) -> tuple[int, int]:
        return len(self.entries), len(self.entries[0])

    def __array__(self, dtype=None, copy=None):
        array = np.array([[float(v) for v in row] for row in self.entries])
        return array if dtype is None else array.astype(dtype)

    def __eq__(self, other: object) -> bool:
        if isinstance(other, ExactMatrix):
            return self.entries == other.entries
        return NotImplemented

    def __hash__(self) -> int:
        return hash(tuple(map(tuple, self.entries)))

    @property
    def common_factor(self) -> tuple[Fraction, list[list[int]]]:
        """``(f, N)`` with integer ``N`` and ``self = f · N``."""
        denominators = [v.denominator for row in self.entries for v in row]
        common = lcm(*denominators)
        integers = [[int(v * common) for v in row] for row in self.entries]
        divisor = 0
        for row in integers:
            for v in row:
                divisor = gcd(divisor, v)
        divisor = divisor or 1
        integers = [[v // divisor for v in row] for row in integers]
        return Fraction(divisor, common), integers

    def __repr__(self) -> str:
        factor, integers = self.common_factor
        width = max(len(str(v)) for row in integers for v in row)
        lines = ["[" + ", ".join(f"{v:>{width}}" for v in row) + "]" for row in integers]
        prefix = "" if factor == 1 else f"{factor} * "
        pad = " " * len(prefix)
        body = ("\n" + pad + " ").join(lines)
        return f"{prefix}[{body}]"

    def _repr_latex_(self) -> str:
        factor, integers = self.common_factor
        rows = r" \\ ".join(" & ".join(str(v) for v in row) for row in integers)
        if factor == 1:
            scale = ""
        elif factor.numerator == 1:
            scale = rf"\frac{{1}}{{{factor.denominator}}}"
        else:
            scale = rf"\frac{{{factor.numerator}}}{{{factor.denominator}}}"
        return rf"$${scale}\begin{{pmatrix}} {rows} \end{{pmatrix}}$$"


def _solve_exact(matrix: list[list[Fraction]], rhs: list[list[Fraction]]) -> list[list[Fraction]]:
    """Solve ``matrix · X = rhs`` by Gauss-Jordan elimination on fractions."""
    n = len(matrix)
    rows = [list(matrix[i]) + list(rhs[i]) for i in range(n)]
    for col in range(n):
        pivot = next((r for r in range(col, n) if rows[r][col] != 0), None)
        if pivot is None:
            raise ValueError(
                "the conditions do not determine a unique cubic: they are linearly dependent "
                "(e.g. the same condition twice)"
            )
        rows[col], rows[pivot] = rows[pivot], rows[col]
        lead = rows[col][col]
        rows[col] = [v / lead for v in rows[col]]
        for r in range(n):
            if r != col and rows[r][col] != 0:
                f = rows[r][col]
                rows[r] = [a - f * b for a, b in zip(rows[r], rows[col], strict=True)]
    return [row[n:] for row in rows]


def derive_matrix(conditions: Any) -> ExactMatrix:
    """Solve the lecture's geometric conditions for the basis matrix, exactly.

    Each condition says that a derivative of the curve at a parameter equals
    a combination of the four control points:
    ``r^(d)(t) = w_0 p_0 + w_1 p_1 + w_2 p_2 + w_3 p_3``.
    With ``r^(d)(t) = P · M · u^(d)(t)`` the four conditions read
    ``M · U = W`` (column ``c`` of ``U`` is ``u^(d_c)(t_c)``, of ``W`` is
    ``w_c``), so ``M = W · U^-1``.

    Parameters
    ----------
    conditions : sequence of (d, t, weights)
        Four triples; ``t`` and ``weights`` may be ints, Fractions or strings
        like ``"1/3"``.

    Returns
    -------
    ExactMatrix
        The 4x4 matrix as fractions; ``np.asarray`` turns it into floats.

    Examples
    --------
    The Bézier conditions ``r(0) = p0, r(1) = p3, r'(0) = 3(p1 - p0),
    r'(1) = 3(p3 - p2)`` give ``M_B``:

    >>> derive_matrix([(0, 0, [1, 0, 0, 0]), (0, 1, [0, 0, 0, 1]),
    ...                (1, 0, [-3, 3, 0, 0]), (1, 1, [0, 0, -3, 3])])
    [[1, -3,  3, -1]
     [0,  3, -6,  3]
     [0,  0,  3, -3]
     [0,  0,  0,  1]]
    """
    try:
        items = list(conditions)
    except TypeError as error:
        raise TypeError(
            f"conditions must be a sequence of (derivative, t, weights) triples, got {conditions!r}"
        ) from error
    if len(items) == 0:
        raise ValueError("conditions must hold (derivative, t, weights) triples, got none")
    size = len(items)
    U_columns = []
    W_columns = []
    for index, item in enumerate(items):
        try:
            d, t, weights = item
        except (TypeError, ValueError) as error:
            raise TypeError(
                f"conditions[{index}] must be a triple (derivative, t, weights), got {item!r}"
            ) from error
        d = as_derivative(d)
        t = _fraction(t, f"conditions[{index}] t")
        given = weights
        try:
            if isinstance(weights, (str, bytes)):
                raise TypeError("a string is a sequence of characters, not of weights")
            weights = list(weights)
        except TypeError as error:
            raise TypeError(
                f"conditions[{index}] weights must be a sequence of {size} numbers (one per "
                f"control point), got {given!r}"
            ) from error
        weights = [_fraction(w, f"conditions[{index}] weights") for w in weights]
        if len(weights) != size:
            raise ValueError(
                f"conditions[{index}] has {len(weights)} weights; expected one per control "
                f"point ({size})"
            )
        column = []
        for k in range(size):
            if k < d:
                column.append(Fraction(0))
            else:
                factor = 1
                for j in range(d):
                    factor *= k - j
                column.append(factor * t ** (k - d))
        U_columns.append(column)
        W_columns.append(weights)
    # M · U = W  <=>  U^T · M^T = W^T
    U_T = U_columns  # row c of U^T is column c of U
    W_T = W_columns
    M_T = _solve_exact(U_T, W_T)
    M = [[M_T[c][r] for c in range(size)] for r in range(size)]
    return ExactMatrix(M)
