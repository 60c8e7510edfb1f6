"""Motion (distance-time) curves: ends, monotonicity, speeds, MotionCurve keys."""

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import splinekit as sk
from splinekit.motion import Motion, as_motion

T = np.linspace(0.0, 1.0, 2001)

BUILT_IN = {
    "linear": sk.motion.linear,
    "smoothstep": sk.motion.smoothstep,
    "sine": sk.motion.sine,
    "constant_acceleration(0.2, 0.7)": sk.motion.constant_acceleration(0.2, 0.7),
    "constant_acceleration(0.5, 0.5)": sk.motion.constant_acceleration(0.5, 0.5),
    "constant_acceleration(0, 0.6)": sk.motion.constant_acceleration(0.0, 0.6),
    "MotionCurve": sk.MotionCurve([0.2, 0.5, 0.8], [0.1, 0.5, 0.6]),
}


def central_difference(function, t, h=1e-6):
    return (function(t + h) - function(t - h)) / (2 * h)


@pytest.mark.parametrize("name", BUILT_IN)
def test_ends_and_monotone(name):
    motion = BUILT_IN[name]
    assert motion(0.0) == 0.0
    assert motion(1.0) == 1.0
    values = motion(T)
    assert values.shape == T.shape
    assert np.all(np.diff(values) >= 0)
    assert values.min() >= 0.0 and values.max() <= 1.0


@pytest.mark.parametrize("name", BUILT_IN)
def test_speed_and_acceleration_are_derivatives(name):
    motion = BUILT_IN[name]
    t = np.linspace(0.013, 0.987, 60)
    # stay off the phase changes of the trapezoid, where d'' jumps
    t = t[np.all(np.abs(t[:, None] - np.array([0.2, 0.5, 0.6, 0.7, 0.8])) > 1e-3, axis=1)]
    np.testing.assert_allclose(
        motion(t, derivative=1), central_difference(motion, t), rtol=1e-6, atol=1e-7
    )
    np.testing.assert_allclose(
        motion(t, derivative=2),
        central_difference(lambda x: motion(x, derivative=1), t),
        rtol=1e-5,
        atol=1e-5,
    )


def test_formulas():
    assert sk.motion.smoothstep(0.25) == pytest.approx(-2 * 0.25**3 + 3 * 0.25**2)
    assert sk.motion.sine(0.25) == pytest.approx((1 - math.cos(math.pi / 4)) / 2)
    assert sk.motion.smoothstep(0.5, derivative=1) == pytest.approx(1.5)
    assert sk.motion.sine(0.5, derivative=1) == pytest.approx(math.pi / 2)
    for motion in (sk.motion.smoothstep, sk.motion.sine):  # ease in and out
        assert motion(0.0, derivative=1) == pytest.approx(0.0, abs=1e-15)
        assert motion(1.0, derivative=1) == pytest.approx(0.0, abs=1e-15)
    np.testing.assert_array_equal(sk.motion.linear(T), T)
    assert isinstance(sk.motion.linear(0.5), float)


def test_constant_acceleration_profile():
    motion = sk.motion.constant_acceleration(0.25, 0.75)
    v0 = 2 / (1 + 0.75 - 0.25)
    assert motion.v0 == pytest.approx(v0)
    speed = motion(np.array([0.0, 0.125, 0.25, 0.5, 0.75, 0.875, 1.0]), derivative=1)
    np.testing.assert_allclose(speed, [0, v0 / 2, v0, v0, v0, v0 / 2, 0], atol=1e-15)
    # parabolic pieces meet the linear middle
    for joint in (0.25, 0.75):
        assert motion(joint - 1e-9) == pytest.approx(motion(joint + 1e-9), abs=1e-8)
    np.testing.assert_allclose(sk.motion.constant_acceleration(0, 1)(T), T, atol=1e-15)
    assert sk.motion.constant_acceleration(0.3, 0.3)(0.3) == pytest.approx(
        (2 / 1.0) * 0.3 / 2
    )


def test_constant_acceleration_rejects_bad_phases():
    with pytest.raises(ValueError, match="t1.*must not exceed t2"):
        sk.motion.constant_acceleration(0.8, 0.2)
    with pytest.raises(ValueError, match="t2 must lie in"):
        sk.motion.constant_acceleration(0.2, 1.5)
    with pytest.raises(TypeError, match="t1"):
        sk.motion.constant_acceleration("a", 0.5)


@pytest.mark.parametrize("bad", [-0.1, 1.01, [0.5, 2.0], np.nan])
def test_time_outside_unit_interval(bad):
    with pytest.raises(ValueError, match="time"):
        sk.motion.smoothstep(bad)


def test_derivative_order_checked():
    with pytest.raises(ValueError, match="derivative"):
        sk.motion.sine(0.5, derivative=3)
    with pytest.raises(TypeError, match="derivative"):
        sk.motion.sine(0.5, derivative=1.0)


def test_motion_curve_hits_keys_and_adds_ends():
    curve = sk.MotionCurve([0.3, 0.6], [0.5, 0.55])
    np.testing.assert_array_equal(curve.times, [0.0, 0.3, 0.6, 1.0])
    np.testing.assert_array_equal(curve(curve.times), [0.0, 0.5, 0.55, 1.0])
    np.testing.assert_allclose(sk.MotionCurve([0, 1], [0, 1])(T), T, atol=1e-15)
    np.testing.assert_allclose(sk.MotionCurve([], [])(T), T, atol=1e-15)


def test_motion_curve_flat_key_holds():
    curve = sk.MotionCurve([0.4, 0.6], [0.5, 0.5])
    hold = np.linspace(0.4, 0.6, 21)
    np.testing.assert_allclose(curve(hold), 0.5, atol=1e-15)
    np.testing.assert_allclose(curve(hold, derivative=1), 0.0, atol=1e-12)


def test_motion_curve_is_c1_at_keys():
    curve = sk.MotionCurve([0.2, 0.45, 0.7], [0.3, 0.35, 0.9])
    for key in curve.times[1:-1]:
        left = curve(key - 1e-10, derivative=1)
        right = curve(key + 1e-10, derivative=1)
        assert left == pytest.approx(right, abs=1e-6)


def test_motion_curve_names_the_bad_key():
    with pytest.raises(ValueError, match="key 2 .*below key 1"):
        sk.MotionCurve([0.2, 0.4, 0.6], [0.2, 0.5, 0.3])
    with pytest.raises(ValueError, match="times must be strictly increasing.*entry 1"):
        sk.MotionCurve([0.5, 0.5], [0.2, 0.3])
    with pytest.raises(ValueError, match=r"key 1 .*\[0, 1\]"):
        sk.MotionCurve([0.5, 1.2], [0.2, 0.3])
    with pytest.raises(ValueError, match="key 0 at time 0 must have distance 0"):
        sk.MotionCurve([0.0, 0.5], [0.2, 0.3])
    with pytest.raises(ValueError, match="distance 1"):
        sk.MotionCurve([0.5, 1.0], [0.2, 0.9])
    with pytest.raises(ValueError, match="one entry per key"):
        sk.MotionCurve([0.2, 0.5], [0.3])
    with pytest.raises(ValueError, match="finite"):
        sk.MotionCurve([0.2, np.nan], [0.3, 0.4])


@st.composite
def monotone_keys(draw):
    count = draw(st.integers(1, 7))
    times = sorted(set(draw(st.lists(st.floats(0.01, 0.99), min_size=count, max_size=count))))
    times = [t for i, t in enumerate(times) if i == 0 or t - times[i - 1] > 1e-3]
    steps = draw(
        st.lists(
            st.one_of(st.just(0.0), st.floats(0.0, 1.0)),
            min_size=len(times) + 1,
            max_size=len(times) + 1,
        )
    )
    total = sum(steps) or 1.0
    distances = np.cumsum(steps)[:-1] / total
    return np.array(times), np.clip(distances, 0.0, 1.0)


@settings(max_examples=60, deadline=None)
@given(monotone_keys())
def test_motion_curve_monotone_without_overshoot(keys):
    times, distances = keys
    curve = sk.MotionCurve(times, distances)
    np.testing.assert_allclose(curve(times), distances, atol=1e-15)
    values = curve(T)
    # monotone up to rounding: next to a flat key two neighbouring floats can swap
    assert np.all(np.diff(values) >= -4 * np.finfo(float).eps)
    # between neighbouring keys the curve stays between their distances
    k = np.clip(np.searchsorted(curve.times, T, side="right") - 1, 0, curve.times.size - 2)
    assert np.all(values >= curve.distances[k])
    assert np.all(values <= curve.distances[k + 1])
    assert np.all(curve(T, derivative=1) >= -1e-12)


def test_plain_functions_as_motion():
    square = as_motion(lambda t: t**2)
    assert square(0.5) == pytest.approx(0.25)
    assert square(0.5, derivative=1) == pytest.approx(1.0, rel=1e-6)
    scalar_only = as_motion(lambda t: math.sin(math.pi * t / 2))
    np.testing.assert_allclose(scalar_only([0.0, 1 / 3, 1.0]), [0.0, 0.5, 1.0], atol=1e-12)
    assert as_motion(None) is sk.motion.linear
    assert as_motion(sk.motion.sine) is sk.motion.sine
    assert isinstance(square, Motion)


def test_plain_function_must_stay_in_unit_interval():
    with pytest.raises(ValueError, match="distance in \\[0, 1\\].*time"):
        as_motion(lambda t: 2 * t)(np.array([0.2, 0.8]))
    with pytest.raises(ValueError, match="one distance per time"):
        as_motion(lambda t: np.zeros(3))(np.array([0.2, 0.8]))


@pytest.mark.parametrize("bad", [3, "smoothstep", [0, 1]])
def test_non_callable_motion(bad):
    with pytest.raises(TypeError, match="motion must be a motion curve"):
        as_motion(bad)


def test_motion_curve_with_a_subnormal_rise_stays_finite_and_monotone():
    # a secant of 1e-323 once overflowed alpha, beta = m / delta into inf / inf
    curve = sk.MotionCurve([0.5], [5e-324])
    t = np.linspace(0.0, 1.0, 1001)
    d = curve(t)
    assert np.all(np.isfinite(d)) and np.all(np.diff(d) >= 0)
    assert curve(0.5) == 5e-324 and curve(1.0) == 1.0


# -- end speeds -------------------------------------------------------------------


def reference_tangents(times, distances):
    """Fritsch-Carlson tangents written out plainly, without end speeds."""
    h = np.diff(times)
    delta = np.diff(distances) / h
    m = np.empty(len(times))
    m[0], m[-1] = delta[0], delta[-1]
    for k in range(1, len(times) - 1):
        if delta[k - 1] == 0 or delta[k] == 0:
            m[k] = 0.0
        else:
            m[k] = (h[k] * delta[k - 1] + h[k - 1] * delta[k]) / (h[k - 1] + h[k])
    for k in range(len(delta)):
        if delta[k] == 0:
            m[k] = m[k + 1] = 0.0
        elif math.hypot(m[k], m[k + 1]) > 3 * delta[k]:
            scale = 3 * delta[k] / math.hypot(m[k], m[k + 1])
            m[k] *= scale
            m[k + 1] *= scale
    return m


def assert_monotone_between_keys(curve):
    values = curve(T)
    assert np.all(np.diff(values) >= -4 * np.finfo(float).eps)
    assert values.min() >= 0.0 and values.max() <= 1.0
    k = np.clip(np.searchsorted(curve.times, T, side="right") - 1, 0, curve.times.size - 2)
    assert np.all(values >= curve.distances[k])
    assert np.all(values <= curve.distances[k + 1])
    assert np.all(curve(T, derivative=1) >= -1e-12)


@pytest.mark.parametrize(
    "times, distances",
    [([0.3, 0.7], [0.12, 0.88]), ([0.5], [0.5]), ([], []), ([0.1, 0.2], [0.4, 0.5]),
     ([0.2, 0.5, 0.8], [0.05, 0.6, 0.62]), ([0.3, 0.6], [0.0, 1.0]), ([0.01], [0.99])],
)
def test_zero_end_speeds_ease_in_and_out(times, distances):
    curve = sk.MotionCurve(times, distances, start_speed=0, end_speed=0)
    assert curve(0.0, derivative=1) == pytest.approx(0.0, abs=1e-12)
    assert curve(1.0, derivative=1) == pytest.approx(0.0, abs=1e-12)
    assert curve.start_speed == 0.0 and curve.end_speed == 0.0
    np.testing.assert_allclose(curve(curve.times), curve.distances, atol=1e-15)
    assert_monotone_between_keys(curve)
    # only the start: the end keeps its estimate
    start_only = sk.MotionCurve(times, distances, start_speed=0)
    assert start_only(0.0, derivative=1) == pytest.approx(0.0, abs=1e-12)
    assert start_only.end_speed is None
    assert start_only(1.0, derivative=1) > 0 or curve.distances[-2] == 1.0


def test_zero_end_speeds_without_inner_keys_is_smoothstep():
    curve = sk.MotionCurve([], [], start_speed=0, end_speed=0)
    np.testing.assert_allclose(curve(T), sk.motion.smoothstep(T), atol=1e-15)
    np.testing.assert_allclose(curve(T, 1), sk.motion.smoothstep(T, 1), atol=1e-13)


def test_editor_example_speed_rises_then_falls():
    # the classic two-key ease in / ease out: speed 0 at the ends, one hump
    curve = sk.MotionCurve([0.3, 0.7], [0.12, 0.88], start_speed=0, end_speed=0)
    speed = curve(T, derivative=1)
    top = int(np.argmax(speed))
    assert np.all(np.diff(speed[: top + 1]) >= 0)
    assert np.all(np.diff(speed[top:]) <= 0)
    # without end speeds the same keys start at 0.4 and dip near t = 0.1
    plain = sk.MotionCurve([0.3, 0.7], [0.12, 0.88])
    assert plain(0.0, derivative=1) == pytest.approx(0.4)
    assert np.any(np.diff(plain(T[T < 0.3], derivative=1)) < 0)


def test_prescribed_end_speed_is_kept_and_neighbour_shortened():
    # the first interval rises 0.5 in 0.1 (average speed 5); a start speed of 12 is kept
    curve = sk.MotionCurve([0.1, 0.2], [0.5, 0.52], start_speed=12.0)
    assert curve(0.0, derivative=1) == pytest.approx(12.0)
    assert math.hypot(curve.tangents[0], curve.tangents[1]) <= 3 * 5.0 * (1 + 1e-12)
    assert_monotone_between_keys(curve)
    assert sk.MotionCurve([0.5], [0.5], end_speed=0.25)(1.0, derivative=1) == pytest.approx(0.25)


def test_end_speeds_not_given_change_nothing():
    for times, distances in [([0.3, 0.7], [0.12, 0.88]), ([0.2, 0.45, 0.7], [0.3, 0.35, 0.9]),
                             ([0.4, 0.6], [0.5, 0.5]), ([0.1], [0.9])]:
        curve = sk.MotionCurve(times, distances)
        same = sk.MotionCurve(times, distances, start_speed=None, end_speed=None)
        np.testing.assert_array_equal(curve.tangents, same.tangents)
        np.testing.assert_allclose(
            curve.tangents, reference_tangents(curve.times, curve.distances), rtol=1e-15
        )
        assert curve.start_speed is None and curve.end_speed is None
        assert "speed" not in repr(curve)
    np.testing.assert_allclose(sk.MotionCurve([0.3, 0.7], [0.12, 0.88]).tangents,
                               [0.4, 0.73 / 0.7, 0.73 / 0.7, 0.4], rtol=1e-14)


@pytest.mark.parametrize(
    "kwargs, error, words",
    [
        (dict(start_speed=np.nan), ValueError, "start_speed must be finite"),
        (dict(end_speed=np.inf), ValueError, "end_speed must be finite"),
        (dict(start_speed=-0.1), ValueError, "start_speed must be >= 0"),
        (dict(end_speed=-1), ValueError, "end_speed must be >= 0"),
        (dict(start_speed="0"), TypeError, "start_speed must be a real number"),
        (dict(end_speed=[0.0]), TypeError, "end_speed must be a real number"),
        (dict(start_speed=True), TypeError, "start_speed must be a real number"),
        (dict(start_speed=2.0), ValueError, r"start_speed 2 is too fast.*3 times that, 1\.2"),
        (dict(end_speed=5.0), ValueError, r"end_speed 5 is too fast.*3 times that, 4\.8"),
    ],
)
def test_end_speeds_validated(kwargs, error, words):
    with pytest.raises(error, match=words):
        sk.MotionCurve([0.5], [0.2], **kwargs)  # average speeds 0.4, then 1.6


def test_end_speed_on_a_flat_end_interval_must_be_zero():
    assert sk.MotionCurve([0.5], [0.0], start_speed=0)(0.25) == 0.0
    with pytest.raises(ValueError, match="holds still"):
        sk.MotionCurve([0.5], [0.0], start_speed=0.1)
    with pytest.raises(ValueError, match="end_speed.*holds still"):
        sk.MotionCurve([0.5], [1.0], end_speed=1.0)


def test_one_piece_with_both_end_speeds():
    for a, b in [(0.0, 0.0), (3.0, 0.0), (0.0, 3.0), (1.5, 1.5), (2.9, 2.9), (3.0, 3.0), (1, 2)]:
        curve = sk.MotionCurve([], [], start_speed=a, end_speed=b)
        assert curve(0.0, 1) == pytest.approx(a) and curve(1.0, 1) == pytest.approx(b)
        assert_monotone_between_keys(curve)
    with pytest.raises(ValueError, match="too fast"):
        sk.MotionCurve([], [], start_speed=3.5, end_speed=0.0)


def test_the_box_of_prescribed_ends_is_monotone():
    # every cubic Hermite piece with alpha, beta in [0, 3] is monotone, whatever the
    # other tangent: why a prescribed end speed may reach 3 delta
    u = np.linspace(0.0, 1.0, 2001)
    for alpha in np.linspace(0.0, 3.0, 31):
        for beta in np.linspace(0.0, 3.0, 31):
            speed = 6 * u * (1 - u) + alpha * (1 - u) * (1 - 3 * u) + beta * u * (3 * u - 2)
            assert speed.min() >= -1e-12, (alpha, beta)
    # past 3 it depends on the other tangent: (3.1, 3) overshoots
    speed = 6 * u * (1 - u) + 3.1 * (1 - u) * (1 - 3 * u) + 3.0 * u * (3 * u - 2)
    assert speed.min() < 0


@st.composite
def keys_and_end_speeds(draw):
    times, distances = draw(monotone_keys())
    all_t = np.r_[0.0, times, 1.0]
    all_d = np.r_[0.0, distances, 1.0]
    if times.size and times[-1] == 1.0:
        all_t, all_d = all_t[:-1], all_d[:-1]
    first = (all_d[1] - all_d[0]) / (all_t[1] - all_t[0])
    last = (all_d[-1] - all_d[-2]) / (all_t[-1] - all_t[-2])
    fraction = st.one_of(st.none(), st.just(0.0), st.just(1.0), st.floats(0.0, 1.0))
    a, b = draw(fraction), draw(fraction)
    start = None if a is None else a * 3 * first
    end = None if b is None else b * 3 * last
    return times, distances, start, end


@settings(max_examples=150, deadline=None)
@given(keys_and_end_speeds())
def test_end_speeds_keep_the_curve_monotone(case):
    times, distances, start, end = case
    curve = sk.MotionCurve(times, distances, start_speed=start, end_speed=end)
    np.testing.assert_allclose(curve(curve.times), curve.distances, atol=1e-15)
    assert_monotone_between_keys(curve)
    if start is not None:
        assert curve(0.0, derivative=1) == pytest.approx(start, rel=1e-12, abs=1e-12)
    if end is not None:
        assert curve(1.0, derivative=1) == pytest.approx(end, rel=1e-12, abs=1e-12)


@settings(max_examples=60, deadline=None)
@given(monotone_keys(), st.floats(1.0 + 1e-6, 100.0))
def test_end_speeds_beyond_three_times_the_secant_are_refused(keys, factor):
    times, distances = keys
    plain = sk.MotionCurve(times, distances)
    first = (plain.distances[1] - plain.distances[0]) / (plain.times[1] - plain.times[0])
    speed = factor * 3 * first if first > 0 else factor - 1.0 + 1e-3
    assume(speed > 3 * first)  # not lost to rounding (a subnormal secant)
    with pytest.raises(ValueError, match="start_speed .* too fast for these keys"):
        sk.MotionCurve(times, distances, start_speed=speed)
