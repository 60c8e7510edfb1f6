"""The curve registry: one meaning per kind name, used by the editors, key
paths and key files alike."""

import numpy as np
import pytest
from numpy.testing import assert_array_equal

import splinekit as sk
from splinekit import kinds
from splinekit.keyframes import INTERPOLATIONS, key_path
from splinekit.widgets.curve_editor import CURVE_KINDS, make_curve

RNG = np.random.default_rng(5)
P = RNG.normal(size=(7, 2))
TIMES = np.array([0.0, 0.4, 1.0, 1.7, 2.0, 3.5, 4.0])
T = np.linspace(0, 1, 21)

EXPECTED = {
    "linear": sk.LinearSpline(P),
    "polynomial": sk.PolynomialCurve(P),
    "piecewise-cubic": sk.PiecewiseCubic(P),
    "bezier": sk.Bezier(P),
    "bezier-spline": sk.BezierSpline(P),
    "b-spline": sk.BSpline(P),
    "b-spline-tripled": sk.BSpline(P, repeat_ends=True),
    "natural": sk.NaturalSpline(P),
    "catmull-rom": sk.CatmullRom(P),
    "kochanek-bartels": sk.KochanekBartels(P),
}


def on_domain(curve):
    start, end = curve.domain
    return start + T * (end - start)


def test_every_kind_is_one_class_with_its_options():
    assert list(kinds.KINDS) == list(EXPECTED)
    for name, expected in EXPECTED.items():
        for check in (True, False):
            curve = sk.make_curve(name, P, check=check)
            assert type(curve) is type(expected), name
            assert curve.domain == expected.domain
            assert_array_equal(curve(on_domain(curve)), expected(on_domain(expected)))


def test_one_meaning_of_b_spline():
    # the editors' "b-spline" and a key path's "b-spline" are the same kind;
    # a key path clamps it (tripled ends) so it starts and ends at the keys,
    # which is what "b-spline-tripled" is on its own
    plain = make_curve("b-spline", P)
    assert not plain.repeat_ends
    assert kinds.curve_kind("b-spline").cls is kinds.curve_kind("b-spline-tripled").cls
    path = key_path(TIMES, P, "b-spline")
    tripled = sk.make_curve("b-spline-tripled", P)
    assert path.segments == tripled.segments
    assert_array_equal(path.coefficients, tripled.coefficients)
    assert path.domain == (0.0, 4.0)
    assert_array_equal(path.knots, np.linspace(0, 4, tripled.segments + 1))
    assert_array_equal(sk.make_curve("b-spline", P, TIMES, repeat_ends=True).knots, path.knots)


def test_the_editors_and_the_keyframes_use_the_registry():
    assert CURVE_KINDS == {n: k.label for n, k in kinds.KINDS.items() if n != "linear"}
    assert set(INTERPOLATIONS) <= set(kinds.KINDS)
    for name in INTERPOLATIONS:
        animation = sk.KeyframeAnimation(TIMES, P, interpolation=name)
        assert_array_equal(animation.path.coefficients, key_path(TIMES, P, name).coefficients)
    for name in CURVE_KINDS:
        assert_array_equal(make_curve(name, P)(0.5), sk.make_curve(name, P)(0.5))


@pytest.mark.parametrize("name", ["linear", "natural", "catmull-rom", "kochanek-bartels",
                                  "polynomial"])
def test_times_per_point(name):
    curve = sk.make_curve(name, P, TIMES)
    assert curve.domain == (0.0, 4.0)
    np.testing.assert_allclose(curve(TIMES[[0, -1]]), P[[0, -1]], atol=1e-12)
    np.testing.assert_allclose(curve(TIMES), P, atol=1e-12)
    if name != "polynomial":  # one piece: its times are no knots
        assert_array_equal(curve.knots, TIMES)


def test_options_a_kind_does_not_take_are_ignored():
    # the editor keeps its T/C/B sliders while the kind changes
    a = make_curve("catmull-rom", P, tension=0.5, continuity=-0.3, bias=0.1)
    assert_array_equal(a(on_domain(a)), EXPECTED["catmull-rom"](on_domain(a)))
    kb = make_curve("kochanek-bartels", P, 0.5, -0.3, 0.1)
    assert_array_equal(kb.tension, np.full(7, 0.5))


def test_bad_kinds_and_options():
    with pytest.raises(ValueError, match="kind must be one of 'linear', 'polynomial'"):
        sk.make_curve("spline", P)
    with pytest.raises(TypeError, match="kind must be one of"):
        sk.make_curve(3, P)
    with pytest.raises(TypeError, match="tensoin is not an option"):
        sk.make_curve("kochanek-bartels", P, tensoin=0.3)
    with pytest.raises(ValueError, match="takes no times"):
        sk.make_curve("bezier", P, TIMES)
    with pytest.raises(ValueError, match="times must have 7 entries"):
        sk.make_curve("b-spline", P, TIMES[:3])
    with pytest.raises(ValueError, match="times must be strictly increasing"):
        sk.make_curve("natural", P, TIMES[::-1])
    with pytest.raises(ValueError, match="tension must lie in"):
        sk.make_curve("kochanek-bartels", P, tension=2.0)
    with pytest.raises(ValueError, match="3k\\+1"):
        sk.make_curve("bezier-spline", P[:6])
