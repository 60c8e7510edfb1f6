"""ConstantSpeed and sample: the distance travelled is the motion curve's
share of the exact arc length, to 1e-12 of the length."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays
from scipy.integrate import quad

import splinekit as sk
from splinekit._validation import MAX_COUNT

RNG = np.random.default_rng(11)
POINTS = RNG.normal(size=(8, 2)) * 5

CURVES = {
    "catmull-rom": sk.CatmullRom(POINTS),
    "b-spline": sk.BSpline(POINTS),
    "b-spline, repeat ends": sk.BSpline(POINTS, repeat_ends=True),
    "bezier cubic": sk.Bezier(POINTS[:4]),
    "bezier degree 7": sk.Bezier(POINTS),
    "cusp": sk.Bezier([[0, 0], [1, 1], [0, 1], [1, 0]]),
    "3-D catmull-rom": sk.CatmullRom(RNG.normal(size=(5, 3))),
    "1-D back and forth": sk.BSpline([[0.0], [1.0], [3.0], [2.0], [0.0]]),
}
MOTIONS = {
    "constant": None,
    "smoothstep": sk.motion.smoothstep,
    "ease": sk.motion.constant_acceleration(0.3, 0.6),
    "keys": sk.MotionCurve([0.3, 0.7], [0.1, 0.95]),
    "lambda": lambda t: t**3,
}
TIMES = np.r_[0.0, 1e-9, 1e-5, np.linspace(0.0, 1.0, 1001)[1:-1], 1 - 1e-7, 1.0]


def distance_error(curve, speed, times):
    """max |s(t(tau)) - r(tau) L| / L with s measured by arc_length."""
    length = sk.arc_length(curve)
    travelled = sk.arc_length(curve, end=speed.parameter(times))
    return np.abs(travelled - speed.distance(times)).max() / length


@pytest.mark.parametrize("name", CURVES)
@pytest.mark.parametrize("motion", MOTIONS)
def test_distance_error_below_1e12_of_length(name, motion):
    curve = CURVES[name]
    speed = sk.ConstantSpeed(curve, MOTIONS[motion])
    assert distance_error(curve, speed, TIMES) <= 1e-12


@pytest.mark.parametrize("name", ["catmull-rom", "b-spline, repeat ends", "bezier cubic"])
def test_distance_against_quad(name):
    curve = CURVES[name]
    speed = sk.ConstantSpeed(curve)
    length = sk.arc_length(curve)
    for tau in (0.001, 0.31, 0.5, 0.999):
        t = speed.parameter(tau)
        knots = [k for k in curve.knots if k < t] + [t]
        travelled = sum(
            quad(lambda x: float(np.linalg.norm(curve(x, 1))), a, b, epsabs=0, epsrel=1e-13)[0]
            for a, b in zip(knots[:-1], knots[1:], strict=True)
        )
        assert abs(travelled - tau * length) <= 1e-12 * length


def test_high_degree_polynomial_stays_bounded_and_accurate():
    # speeds up to ~1e3 with rounding noise near the ends: halving must stop
    # at the noise instead of splitting every interval at every level
    rng = np.random.default_rng(1)
    rng.normal(size=(8, 2))
    curve = sk.PolynomialCurve(rng.normal(size=(15, 2)))
    speed = sk.ConstantSpeed(curve)
    assert len(speed.grid) < 5_000
    assert sk.arc_length(curve) == pytest.approx(1086.69615283297, rel=1e-13)
    assert distance_error(curve, speed, np.linspace(0, 1, 201)) <= 1e-12


def test_ends_and_shapes():
    curve = CURVES["b-spline, repeat ends"]
    speed = sk.ConstantSpeed(curve)
    np.testing.assert_allclose(speed(0.0), POINTS[0], atol=1e-12)
    np.testing.assert_allclose(speed(1.0), POINTS[-1], atol=1e-12)
    assert speed.parameter(0.0) == curve.domain[0]
    assert speed.parameter(1.0) == pytest.approx(curve.domain[1], abs=1e-12)
    assert speed(0.3).shape == (2,)
    assert speed(np.zeros(7)).shape == (7, 2)
    assert speed(np.full((2, 3), 0.5)).shape == (2, 3, 2)
    assert np.all(np.diff(speed.parameter(np.linspace(0, 1, 101))) > 0)
    assert "ConstantSpeed" in repr(speed)


def test_points_are_evenly_spaced_on_a_line():
    line = sk.CatmullRom([[0.0, 0.0], [1.0, 0.0], [5.0, 0.0], [6.0, 0.0]])
    points = sk.ConstantSpeed(line)(np.linspace(0, 1, 13))
    np.testing.assert_allclose(points[:, 0], np.linspace(0, 6, 13), atol=1e-12)


def test_zero_length_curve_stays_at_its_point():
    dot = sk.BSpline([[2.0, 3.0]] * 5)
    speed = sk.ConstantSpeed(dot, sk.motion.sine)
    assert speed.length < 1e-14  # M_S sums 1/6-weights: rounding, not motion
    np.testing.assert_allclose(speed(np.linspace(0, 1, 5)), [[2.0, 3.0]] * 5, atol=1e-15)
    assert speed.parameter(0.7) == dot.domain[0]


@pytest.mark.parametrize("bad", [-0.01, 1.5, np.nan, [0.2, 3.0]])
def test_time_outside_unit_interval(bad):
    with pytest.raises(ValueError, match="time"):
        sk.ConstantSpeed(CURVES["catmull-rom"])(bad)


def test_bad_arguments():
    curve = CURVES["catmull-rom"]
    with pytest.raises(TypeError, match="motion must be a motion curve"):
        sk.ConstantSpeed(curve, motion=0.5)
    with pytest.raises(ValueError, match="steps"):
        sk.ConstantSpeed(curve, steps=0)
    with pytest.raises(TypeError, match="splinekit curve"):
        sk.ConstantSpeed(POINTS)
    with pytest.raises(ValueError, match="distance in \\[0, 1\\]"):
        sk.ConstantSpeed(curve, motion=lambda t: t + 0.5)(0.9)


@settings(max_examples=25, deadline=None)
@given(
    arrays(np.float64, st.tuples(st.integers(2, 7), st.just(2)), elements=st.floats(-10, 10)),
    st.booleans(),
)
def test_any_b_spline_or_catmull_rom(points, repeat_ends):
    if len(points) >= 4 or repeat_ends:
        curve = sk.BSpline(points, repeat_ends=repeat_ends)
    else:
        curve = sk.CatmullRom(points)
    speed = sk.ConstantSpeed(curve)
    if speed.length <= 1e-9:  # (nearly) all points equal
        return
    times = np.linspace(0.0, 1.0, 201)
    assert distance_error(curve, speed, times) <= 1e-12


# -- sampling ----------------------------------------------------------------


def test_sample_by_parameter_is_uniform_in_t():
    curve = CURVES["catmull-rom"]
    points, t = sk.sample(curve, 8, return_parameters=True)
    np.testing.assert_allclose(t, np.linspace(*curve.domain, 8), atol=1e-15)
    np.testing.assert_allclose(points, curve(t))
    eased = sk.sample(curve, 5, motion=sk.motion.smoothstep, return_parameters=True)[1]
    np.testing.assert_allclose(eased, 7 * sk.motion.smoothstep(np.linspace(0, 1, 5)))


def test_sample_by_arc_length_is_evenly_spaced():
    curve = CURVES["catmull-rom"]
    points, t = sk.sample(curve, 21, by="arc-length", return_parameters=True)
    assert points.shape == (21, 2)
    steps = np.diff(sk.arc_length(curve, end=t))
    np.testing.assert_allclose(steps, sk.arc_length(curve) / 20, rtol=1e-11)
    # uniform parameter steps are not: the lecture's first problem
    uniform = np.diff(sk.arc_length(curve, end=np.linspace(*curve.domain, 21)))
    assert uniform.max() / uniform.min() > 1.5


def test_sample_bad_input():
    curve = CURVES["catmull-rom"]
    with pytest.raises(ValueError, match="by must be one of"):
        sk.sample(curve, 10, by="speed")
    with pytest.raises(ValueError, match="n must be an integer >= 2"):
        sk.sample(curve, 1)
    with pytest.raises(TypeError, match="n must be an integer"):
        sk.sample(curve, 2.5)
    with pytest.raises(TypeError, match="motion"):
        sk.sample(curve, 5, by="arc-length", motion="ease")


# -- garbage in, ValueError / TypeError out --------------------------------------

GARBAGE = st.one_of(
    st.none(),
    st.booleans(),
    # counts a student might type, and counts beyond what the library takes;
    # not the valid ones in between (a table of 10**6 steps per segment is
    # legitimate work of seconds and gigabytes, not bad input)
    st.integers(-(10**30), 10**4),
    st.integers(MAX_COUNT + 1, 10**30),
    st.floats(allow_nan=True, allow_infinity=True),
    st.complex_numbers(),
    st.text(max_size=5),
    st.lists(st.floats(-2, 2), max_size=4),
    st.just(np.zeros((2, 2, 2))),
    st.just(np.array([])),
    st.dictionaries(st.text(max_size=2), st.integers(), max_size=2),
)
TABLE = sk.ArcLengthTable(CURVES["catmull-rom"])
SPEED = sk.ConstantSpeed(CURVES["catmull-rom"])
ENTRY_POINTS = [
    lambda a, b: sk.arc_length(CURVES["catmull-rom"], a, b),
    lambda a, b: sk.arc_length(a),
    lambda a, b: sk.ArcLengthTable(CURVES["b-spline"], a),
    lambda a, b: sk.ArcLengthTable(CURVES["b-spline"], 4, method=a),
    lambda a, b: TABLE.parameter(a),
    lambda a, b: TABLE.lookup(a),
    lambda a, b: SPEED(a),
    lambda a, b: SPEED.parameter(a),
    lambda a, b: sk.ConstantSpeed(CURVES["bezier cubic"], a),
    lambda a, b: sk.ConstantSpeed(CURVES["bezier cubic"], steps=a),
    lambda a, b: sk.sample(CURVES["bezier cubic"], a, b),
    lambda a, b: sk.sample(CURVES["bezier cubic"], 5, "arc-length", a),
    lambda a, b: sk.motion.smoothstep(a, b),
    lambda a, b: sk.motion.constant_acceleration(a, b),
    lambda a, b: sk.MotionCurve(a, b),
    lambda a, b: sk.MotionCurve([0.5], [0.5])(a),
]


@settings(max_examples=150, deadline=None)
@given(index=st.integers(0, len(ENTRY_POINTS) - 1), a=GARBAGE, b=GARBAGE)
def test_bad_input_raises_only_value_or_type_errors(index, a, b):
    try:
        ENTRY_POINTS[index](a, b)
    except (ValueError, TypeError):
        pass
