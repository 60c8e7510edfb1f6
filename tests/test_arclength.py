"""Arc length against scipy's adaptive quadrature, and the lecture's table."""

import math

import numpy as np
import pytest
from scipy.integrate import quad
from scipy.optimize import minimize_scalar

import splinekit as sk
from splinekit.arclength import arc_length_errors

RNG = np.random.default_rng(7)
POINTS = RNG.normal(size=(7, 2)) * 10
POINTS_3D = RNG.normal(size=(6, 3))

CURVES = {
    "catmull-rom": sk.CatmullRom(POINTS),
    "catmull-rom, times": sk.CatmullRom(POINTS, times=[0, 1, 3, 3.5, 5, 7, 8]),
    "b-spline": sk.BSpline(POINTS),
    "b-spline, repeat ends": sk.BSpline(POINTS, repeat_ends=True),
    "bezier cubic": sk.Bezier(POINTS[:4]),
    "bezier degree 6": sk.Bezier(POINTS),
    "bezier spline": sk.BezierSpline(POINTS),
    "piecewise cubic (C0)": sk.PiecewiseCubic(POINTS),
    "natural": sk.NaturalSpline(POINTS),
    "polynomial": sk.PolynomialCurve(POINTS[:5]),
    "kochanek-bartels 3-D": sk.KochanekBartels(POINTS_3D, tension=0.3, bias=-0.2),
    "cusp": sk.Bezier([[0, 0], [1, 1], [0, 1], [1, 0]]),
}


def quad_length(curve, start=None, end=None):
    """scipy.integrate.quad of |r'(t)| per knot interval, break points at the
    speed's minima (scipy.optimize) so quad resolves the kink of a cusp."""
    start = curve.domain[0] if start is None else start
    end = curve.domain[1] if end is None else end
    knots = np.unique(np.clip(np.r_[start, curve.knots, end], start, end))
    total = 0.0
    for a, b in zip(knots[:-1], knots[1:], strict=True):
        t = np.linspace(a, b, 401)
        speed = np.linalg.norm(curve(t, derivative=1), axis=1)
        inner = np.nonzero((speed[1:-1] <= speed[:-2]) & (speed[1:-1] <= speed[2:]))[0] + 1

        def norm(x):
            return float(np.linalg.norm(curve(x, derivative=1)))

        minima = [
            minimize_scalar(
                norm, bounds=(t[i - 1], t[i + 1]), method="bounded", options={"xatol": 1e-15}
            ).x
            for i in inner
        ]
        total += quad(
            norm,
            a,
            b,
            points=minima or None,
            epsabs=0,
            epsrel=1e-13,
            limit=500,
        )[0]
    return total


@pytest.mark.parametrize("name", CURVES)
def test_length_matches_quad(name):
    curve = CURVES[name]
    length = sk.arc_length(curve)
    assert isinstance(length, float)
    assert length == pytest.approx(quad_length(curve), rel=1e-12)


@pytest.mark.parametrize("name", ["catmull-rom", "b-spline, repeat ends", "cusp", "polynomial"])
def test_partial_lengths_match_quad(name):
    curve = CURVES[name]
    start, end = curve.domain
    a, b = start + 0.37 * (end - start), start + 0.83 * (end - start)
    assert sk.arc_length(curve, a, b) == pytest.approx(quad_length(curve, a, b), rel=1e-12)
    assert sk.arc_length(curve, end=b) == pytest.approx(quad_length(curve, end=b), rel=1e-12)


def test_vectorized_and_additive():
    curve = CURVES["catmull-rom"]
    t = np.linspace(*curve.domain, 40).reshape(5, 8)
    s = sk.arc_length(curve, end=t)
    assert s.shape == (5, 8)
    assert np.all(np.diff(s.reshape(-1)) > 0)
    middle = 2.5  # a joint: the lengths on both sides add up
    total = sk.arc_length(curve)
    left = sk.arc_length(curve, end=middle)
    right = sk.arc_length(curve, start=middle)
    assert left + right == pytest.approx(total, rel=1e-14)
    assert sk.arc_length(curve, 1.3, 1.3) == 0.0


def test_straight_line_is_exact():
    line = sk.Bezier([[0.0, 0.0], [1.0, 1.0], [2.0, 2.0], [3.0, 3.0]])
    assert sk.arc_length(line) == pytest.approx(3 * math.sqrt(2), rel=1e-15)


def test_bad_arguments():
    curve = CURVES["catmull-rom"]
    with pytest.raises(ValueError, match="start must not exceed end"):
        sk.arc_length(curve, 3.0, 2.0)
    with pytest.raises(ValueError, match="end must lie in the domain"):
        sk.arc_length(curve, end=99.0)
    with pytest.raises(ValueError, match="start"):
        sk.arc_length(curve, start=np.nan)
    with pytest.raises(TypeError, match="splinekit curve"):
        sk.arc_length(POINTS)


# -- the table ---------------------------------------------------------------

SLIDE_CURVE = sk.CatmullRom([[0, 0], [12, 10], [20, -5], [40, 8]])  # 3 segments


def test_slide_table_columns():
    table = sk.ArcLengthTable(SLIDE_CURVE, steps=8)
    assert len(table) == 25
    expected_u = np.r_[0.0, np.tile(np.arange(1, 9) / 8, 3)]
    np.testing.assert_array_equal(table.u, expected_u)
    np.testing.assert_array_equal(table.segment, np.r_[0, np.repeat([0, 1, 2], 8)])
    assert table.s[0] == 0.0
    assert np.all(np.diff(table.s) > 0)
    assert table.length == pytest.approx(sk.arc_length(SLIDE_CURVE), rel=1e-14)
    np.testing.assert_allclose(
        table.s, sk.arc_length(SLIDE_CURVE, end=table.t), rtol=1e-14, atol=1e-13
    )
    np.testing.assert_array_equal(table.t, table.segment + table.u)


def test_slide_table_text_and_html():
    table = sk.ArcLengthTable(SLIDE_CURVE, steps=8)
    text = str(table)
    assert "u" in text.splitlines()[0] and "Segment" in text and "Bogenlänge" in text
    data = [line for line in text.splitlines() if line.strip()[:1].isdigit()]
    assert len(data) == 25
    assert data[1].split()[:2] == ["0.125", "0"]
    assert data[-1].split()[:2] == ["1.000", "2"]
    assert data[-1].split()[2] == f"{table.length:.2f}"
    html = table._repr_html_()
    assert html.startswith("<table") and html.count("<tr") == 26
    assert "Bogenlänge" in html and "Segment" in html
    assert "25 rows" in repr(table)


def test_parameter_inverts_s_at_rows_exactly():
    for curve in (SLIDE_CURVE, CURVES["b-spline, repeat ends"], CURVES["bezier degree 6"]):
        table = sk.ArcLengthTable(curve, steps=8)
        np.testing.assert_array_equal(table.parameter(table.s), table.t)
        for row in (0, 5, len(table) - 1):
            assert table.parameter(table.s[row]) == table.t[row]


def test_parameter_interpolates_linearly_between_rows():
    table = sk.ArcLengthTable(SLIDE_CURVE, steps=8)
    middle = (table.s[:-1] + table.s[1:]) / 2
    np.testing.assert_allclose(table.parameter(middle), (table.t[:-1] + table.t[1:]) / 2)
    s = np.linspace(0, table.length, 500)
    t = table.parameter(s)
    assert np.all(np.diff(t) > 0)
    segment, local = table.locate(s)
    np.testing.assert_allclose(segment + local, t, atol=1e-15)


def test_lookup_step_by_step():
    table = sk.ArcLengthTable(SLIDE_CURVE, steps=8)
    for s in [0.0, table.s[7], 0.4 * table.length, table.length, 1e-9]:
        record = table.lookup(s)
        assert table.s[record.lower] <= s <= table.s[record.upper]
        assert record.upper == record.lower + 1
        assert record.t == table.parameter(s)
        assert record.segment == table.segment[record.upper]
        assert len(record.visited) <= math.ceil(math.log2(len(table)))
        # a binary search: every probe lies inside the bracket left by the ones before
        low, high = 0, len(table) - 1
        for row, went in zip(record.visited, record.directions, strict=True):
            assert low < row < high
            low, high = (row, high) if went == "right" else (low, row)
        assert (low, high) == (record.lower, record.upper)
    record = table.lookup(0.4 * table.length)
    assert record.visited[0] == 12
    text = record.to_text()
    assert "visited #1" in text and "lower" in text and "upper" in text
    assert "weight w" in str(record)
    html = record._repr_html_()
    assert "<table" in html and "font-weight:bold" in html


def test_single_piece_curve_is_segment_zero():
    curve = sk.Bezier(POINTS[:4])
    table = sk.ArcLengthTable(curve, steps=16)
    assert set(table.segment) == {0}
    np.testing.assert_allclose(table.u, np.linspace(0, 1, 17), atol=1e-15)
    polynomial = sk.PolynomialCurve(POINTS[:4], times=[1, 2, 4, 5])
    table = sk.ArcLengthTable(polynomial, steps=4)
    np.testing.assert_array_equal(table.t, [1.0, 2.0, 3.0, 4.0, 5.0])


def test_chord_table_underestimates_and_converges():
    exact = sk.arc_length(SLIDE_CURVE)
    lengths = [sk.ArcLengthTable(SLIDE_CURVE, n, method="chord").length for n in (2, 4, 8, 16)]
    assert all(length < exact for length in lengths)
    assert np.all(np.diff(lengths) > 0)
    errors = exact - np.array(lengths)
    assert errors[-1] < errors[0] / 30


def test_long_tables_are_elided():
    table = sk.ArcLengthTable(SLIDE_CURVE, steps=64)
    text = str(table)
    assert "..." in text and len(text.splitlines()) < 40
    record = table.lookup(0.5 * table.length)
    for row in record.visited:
        assert f"visited #{record.visited.index(row) + 1}" in record.to_text()


def test_error_table_shrinks_with_steps():
    errors = arc_length_errors(SLIDE_CURVE, steps=(4, 8, 16, 32), samples=301)
    assert list(errors.steps) == [4, 8, 16, 32]
    ratios = errors.table[:-1] / errors.table[1:]
    assert np.all(ratios > 3)  # linear interpolation: error ~ steps^-2
    assert np.all(errors.newton <= 1e-12)
    assert "after Newton" in str(errors) and "<table" in errors._repr_html_()
    chord = arc_length_errors(SLIDE_CURVE, steps=(4, 16), samples=101, method="chord")
    assert np.all(chord.newton <= 1e-12) and np.all(chord.table > errors.table[[0, 2]])


def test_zero_length_curve():
    dot = sk.CatmullRom([[1.0, 2.0], [1.0, 2.0], [1.0, 2.0]])
    assert sk.arc_length(dot) == 0.0
    table = sk.ArcLengthTable(dot, steps=4)
    assert table.length == 0.0
    assert table.parameter(0.0) == dot.domain[0]
    with pytest.raises(ValueError, match="length 0"):
        table.parameter(0.5)


def test_table_bad_input():
    with pytest.raises(ValueError, match="steps must be an integer >= 1"):
        sk.ArcLengthTable(SLIDE_CURVE, steps=0)
    with pytest.raises(ValueError, match="steps"):
        sk.ArcLengthTable(SLIDE_CURVE, steps=-3)
    with pytest.raises(TypeError, match="steps"):
        sk.ArcLengthTable(SLIDE_CURVE, steps=2.5)
    with pytest.raises(ValueError, match="method"):
        sk.ArcLengthTable(SLIDE_CURVE, method="simpson")
    table = sk.ArcLengthTable(SLIDE_CURVE)
    with pytest.raises(ValueError, match="s must lie in the domain"):
        table.parameter(table.length * 1.01)
    with pytest.raises(ValueError, match="s must lie"):
        table.parameter(-1.0)
    with pytest.raises(ValueError, match="s must be finite"):
        table.parameter([1.0, np.nan])
    with pytest.raises(TypeError, match="single number"):
        table.lookup([1.0, 2.0])
    with pytest.raises(TypeError, match="splinekit curve"):
        sk.ArcLengthTable(lambda t: t)


def _graded_reference(curve, toward_end=True):
    """Composite Gauss-Legendre on a grid graded geometrically towards t = end."""
    x, w = np.polynomial.legendre.leggauss(30)
    start, end = curve.domain
    span = end - start
    edges = np.unique(np.r_[np.linspace(start, end, 101), end - span * np.logspace(0, -13, 500)])
    a, b = edges[:-1], edges[1:]
    t = (a + b)[:, None] / 2 + (b - a)[:, None] / 2 * x
    speed = np.linalg.norm(curve(t.reshape(-1), 1), axis=1).reshape(t.shape)
    return float(np.sum((b - a) / 2 * (speed @ w)))


@pytest.mark.parametrize("epsilon", [1.1920929e-07, 1e-5, 1e-9])
def test_sharp_bend_at_the_end_of_a_segment(epsilon):
    # the speed falls to about epsilon / 2 right at t = 1 over a bend of width
    # about sqrt(epsilon): rules that straddle the bend all miss it alike
    curve = sk.BSpline(np.array([[1.0, 0.0], [0.0, epsilon], [0.0, 0.0], [0.0, 0.0]]))
    reference = _graded_reference(curve)
    assert abs(sk.arc_length(curve) - reference) <= 1e-13 * reference
    speed = sk.ConstantSpeed(curve)
    times = np.linspace(0.0, 1.0, 101)
    travelled = sk.arc_length(curve, end=speed.parameter(times))
    assert np.abs(travelled - times * reference).max() <= 1e-12 * reference
