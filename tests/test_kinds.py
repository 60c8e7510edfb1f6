"""The curve registry: one meaning per kind name, used by the editors, key
paths and key files alike."""

import numpy as np
import pytest
from numpy.testing import assert_array_equal

import splinekit as sk
from splinekit import kinds
from splinekit.keyframes import INTERPOLATIONS, key_path
from splinekit.widgets.editor_kinds import CURVE_KINDS, EDITOR_KINDS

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
    plain = EDITOR_KINDS["b-spline"].make(P)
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
        assert EDITOR_KINDS[name].kind is kinds.KINDS[name]
        assert_array_equal(EDITOR_KINDS[name].make(P)(0.5), sk.make_curve(name, P)(0.5))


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
    a = EDITOR_KINDS["catmull-rom"].make(P, (0.5, -0.3, 0.1))
    assert_array_equal(a(on_domain(a)), EXPECTED["catmull-rom"](on_domain(a)))
    kb = EDITOR_KINDS["kochanek-bartels"].make(P, (0.5, -0.3, 0.1))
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


def test_one_class_named_curve_kind_in_the_package():
    import ast
    import pathlib

    package = pathlib.Path(sk.__file__).parent
    found = [str(path.relative_to(package)) for path in package.rglob("*.py")
             for node in ast.walk(ast.parse(path.read_text(encoding="utf-8")))
             if isinstance(node, ast.ClassDef) and node.name == "CurveKind"]
    assert found == ["kinds.py"]


def test_the_widgets_old_name_of_the_editor_entry_still_imports():
    from splinekit import widgets

    with pytest.warns(DeprecationWarning, match="EditorKind"):
        from splinekit.widgets import CurveKind
    assert CurveKind is widgets.EditorKind
    with pytest.raises(AttributeError):
        widgets.NoSuchThing  # noqa: B018


@pytest.mark.parametrize("name", list(kinds.KINDS))
def test_kind_weights_are_the_kinds_curve_for_any_points(name):
    curve = sk.make_curve(name, P, tension=0.3)
    t = on_domain(curve)
    W = kinds.kind_weights(name, len(P), t, tension=0.3)
    assert W.shape == (len(t), len(P))
    np.testing.assert_allclose(W @ P, curve(t), atol=1e-12)
    other = RNG.normal(size=P.shape)
    np.testing.assert_allclose(W @ other, sk.make_curve(name, other, tension=0.3)(t), atol=1e-12)
    W1 = kinds.kind_weights(name, len(P), t, derivative=1, tension=0.3)
    np.testing.assert_allclose(W1 @ P, curve(t, derivative=1), atol=1e-10)
    with pytest.raises(ValueError, match="kind must be one of"):
        kinds.kind_weights("spline", len(P), t)


def test_the_editor_kinds_are_checked_in_one_place():
    from splinekit.widgets.editor_kinds import EditorKind, editor_kind

    assert editor_kind("bezier") is EDITOR_KINDS["bezier"]
    with pytest.raises(ValueError, match="kind must be one of 'polynomial', "):
        editor_kind("linear")  # the registry has it, the editor does not offer it
    with pytest.raises(TypeError, match="kind must be one of"):
        editor_kind(None)
    own = {"mine": EditorKind("mine", lambda p, *tcb: sk.CatmullRom(p))}
    assert editor_kind("mine", own) is own["mine"]
    with pytest.raises(TypeError, match="either with build"):
        EditorKind("nothing")
    with pytest.raises(TypeError, match="either with build"):
        EditorKind("both", sk.CatmullRom, kind=kinds.KINDS["catmull-rom"])


def test_one_function_decides_the_trusted_rebuild(monkeypatch):
    from splinekit.widgets.editor_kinds import remake_curve

    calls = []
    original = kinds.make_curve

    def recording(kind, points, times=None, *, check=True, **options):
        calls.append(check)
        return original(kind, points, times, check=check, **options)

    monkeypatch.setattr(kinds, "make_curve", recording)
    last = {"kind": "catmull-rom", "points": P, "tcb": (0.0, 0.0, 0.0)}
    moved = P + 0.1
    expected = sk.CatmullRom(moved)
    cases = [(last, "catmull-rom", moved, (0.0, 0.0, 0.0), False),  # a moved point: trusted
             (None, "catmull-rom", moved, (0.0, 0.0, 0.0), True),  # the first curve
             (last, "natural", moved, (0.0, 0.0, 0.0), True),  # another kind
             (last, "catmull-rom", moved[:5], (0.0, 0.0, 0.0), True),  # another count
             (last, "catmull-rom", moved, (0.5, 0.0, 0.0), True)]  # another T
    for previous, kind, points, tcb, checked in cases:
        calls.clear()
        curve = remake_curve(kind, points, previous, tcb)
        assert calls == [checked], (kind, len(points), tcb)
        if kind == "catmull-rom" and len(points) == len(P):
            assert_array_equal(curve(on_domain(curve)), expected(on_domain(curve)))
    with pytest.raises(ValueError, match="3k\\+1|points"):
        remake_curve("bezier-spline", P[:6], last)  # a count the kind refuses: checked
