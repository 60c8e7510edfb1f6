"""ConstantSpeed is a curve: a domain, derivatives, and it works wherever a
curve is accepted (plot, sample, arc_length, the table, the widgets)."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402
from numpy.testing import assert_allclose, assert_array_equal  # noqa: E402

import splinekit as sk  # noqa: E402
from splinekit import plot, widgets  # noqa: E402

RNG = np.random.default_rng(21)
POINTS = RNG.normal(size=(6, 2)) * 4
PATH = sk.CatmullRom(POINTS)
EASED = sk.ConstantSpeed(PATH, sk.motion.smoothstep)
EVEN = sk.ConstantSpeed(PATH)
TAU = np.linspace(0.05, 0.95, 19)


def test_it_is_a_curve_of_time():
    for speed in (EVEN, EASED):
        assert isinstance(speed, sk.Curve)
        assert speed.domain == (0.0, 1.0)
        assert_array_equal(speed.knots, [0.0, 1.0])
        assert speed.dim == 2
        assert_array_equal(speed.points, POINTS)
        assert speed(0.5).shape == (2,) and speed(TAU).shape == (19, 2)
        assert speed(np.full((2, 3), 0.5), 1).shape == (2, 3, 2)
        assert_allclose(speed(TAU), PATH(speed.parameter(TAU)), atol=1e-13)
        assert_array_equal(speed(TAU, 1, check=False), speed(TAU, 1))


def central(function, t, h=1e-5):
    return (function(t + h) - function(t - h)) / (2 * h)


def test_velocity_is_the_unit_tangent_times_the_prescribed_speed():
    velocity = EASED(TAU, 1)
    speed = np.linalg.norm(velocity, axis=1)
    assert_allclose(speed, sk.motion.smoothstep(TAU, 1) * EASED.length, rtol=1e-12)
    tangent = PATH(EASED.parameter(TAU), 1)
    tangent /= np.linalg.norm(tangent, axis=1)[:, None]
    assert_allclose(velocity / speed[:, None], tangent, atol=1e-12)
    assert_allclose(velocity, central(EASED, TAU), rtol=1e-6, atol=1e-6)
    assert_allclose(np.linalg.norm(EVEN(TAU, 1), axis=1), EVEN.length, rtol=1e-12)


def test_acceleration_against_differences_of_the_velocity():
    for speed in (EVEN, EASED):
        expected = central(lambda t, s=speed: s(t, 1), TAU)
        assert_allclose(speed(TAU, 2), expected, rtol=1e-5, atol=1e-5 * speed.length)
    # at constant speed the acceleration is all turn: normal to the motion
    assert_allclose(np.einsum("ij,ij->i", EVEN(TAU, 1), EVEN(TAU, 2)), 0.0, atol=1e-9)


def test_derivatives_beyond_the_acceleration_and_bad_orders():
    with pytest.raises(ValueError, match="derivative must be 0 .* 1 .* or 2"):
        EVEN(0.5, 3)
    with pytest.raises(TypeError, match="derivative must be a non-negative integer"):
        EVEN(0.5, 1.5)
    with pytest.raises(ValueError, match="time must lie in the domain"):
        EVEN(1.5)


def test_a_path_that_stops_leaves_along_the_control_polygon():
    tripled = sk.BSpline(POINTS, repeat_ends=True)  # speed zero at both ends
    speed = sk.ConstantSpeed(tripled)
    ends = np.array([0.0, 1.0])
    velocity = speed(ends, 1)
    assert_allclose(np.linalg.norm(velocity, axis=1), speed.length, rtol=1e-12)
    # the first and second derivatives vanish there; the third runs along
    # the first and the last leg of the control polygon
    legs = np.array([POINTS[1] - POINTS[0], POINTS[-1] - POINTS[-2]])
    legs /= np.linalg.norm(legs, axis=1)[:, None]
    assert_allclose(velocity[0] / speed.length, legs[0], atol=1e-12)  # u = 0 exactly
    # s(u) is flat to third order at the end: 1e-14 of the length there is
    # a parameter about (1e-14)^(1/3) before it, where the tangent has turned
    assert_allclose(velocity[1] / speed.length, legs[1], atol=1e-4)
    chords = speed(np.array([1e-6, 1.0])) - speed(np.array([0.0, 1.0 - 1e-6]))
    chords /= np.linalg.norm(chords, axis=1)[:, None]
    assert_allclose(chords, legs, atol=1e-5)
    assert np.all(np.isfinite(speed(ends, 2)))
    # a cusp inside
    cusp = sk.ConstantSpeed(sk.Bezier([[0.0, 0.0], [1.0, 1.0], [0.0, 1.0], [1.0, 0.0]]))
    assert np.all(np.isfinite(cusp(np.linspace(0, 1, 101), 1)))


def test_a_point_is_at_rest():
    dot = sk.ConstantSpeed(sk.BSpline([[1.0, 2.0]] * 5))
    assert_allclose(dot(TAU), [[1.0, 2.0]] * TAU.size, atol=1e-15)
    assert_array_equal(dot(TAU, 1), 0.0)
    assert_array_equal(dot(TAU, 2), 0.0)


def test_arc_length_of_the_timed_curve_is_the_path_length():
    assert sk.arc_length(EVEN) == pytest.approx(EVEN.length, rel=1e-12)
    assert sk.arc_length(EASED) == pytest.approx(EASED.length, rel=1e-12)
    assert_allclose(sk.arc_length(EASED, end=TAU), EASED.distance(TAU), rtol=1e-11)
    table = sk.ArcLengthTable(EVEN, steps=4)  # one piece over the time
    assert len(table) == 5
    assert_allclose(table.s, np.linspace(0.0, EVEN.length, 5), rtol=1e-11)


def test_sample_and_constant_speed_of_it():
    points, t = sk.sample(EASED, 11, return_parameters=True)
    assert_allclose(t, np.linspace(0, 1, 11))
    assert_allclose(points, EASED(t))
    even = sk.sample(EVEN, 9)  # equal time steps at constant speed: equal arcs
    arcs = sk.arc_length(PATH, end=EVEN.parameter(np.linspace(0, 1, 9)))
    assert_allclose(np.diff(arcs), EVEN.length / 8, rtol=1e-11)
    assert_allclose(sk.sample(EASED, 9, by="arc-length", steps=4), even, atol=1e-9)
    again = sk.ConstantSpeed(EASED)  # the eased curve, at constant speed again
    assert_allclose(again(TAU), EVEN(TAU), atol=1e-9)
    assert sk.continuity(EVEN).shape == (0, 3)


def test_plot_helpers_take_it():
    figure = Figure()
    ax = figure.add_subplot()
    drawn = plot.curve(ax, EASED, per_segment=16)
    x, y = drawn.line.get_data()
    t = plot.curve_samples(EASED, 16)
    assert_allclose(np.column_stack([x, y]), EASED(t), atol=1e-12)
    drawn.update(EVEN)
    plot.tangents(ax, EASED, [0.2, 0.7]).update(EVEN, [0.5])
    plot.sample_ticks(ax, EASED, TAU)
    profile = plot.speed_profile(ax, EASED, per_segment=8)
    times, speeds = profile.line.get_data()
    assert_allclose(speeds, sk.motion.smoothstep(times, 1) * EASED.length, rtol=1e-10,
                    atol=1e-10)
    figure.canvas.draw()


def test_widgets_that_take_a_curve_take_it():
    comparison = widgets.SamplingComparison(curve=EASED)
    assert comparison.message == ""
    comparison.figure.canvas.draw()
    editor = widgets.MotionCurveEditor(path=EVEN)
    assert editor.message == ""
    editor.figure.canvas.draw()
