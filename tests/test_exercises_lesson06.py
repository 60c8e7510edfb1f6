"""The self-checks of lesson 06 (physical and interpolating splines): right
answers pass, typical mistakes get their hint, garbage gets a hint and never
an exception."""

import numpy as np
import pytest

import splinekit as sk
from splinekit.exercises import lesson06 as check
from tests.helpers.exercise_precision import assert_precision_rule

GARBAGE = [None, "x", 3, [1, 2, 3], [[1, 2]], [np.inf, 0], {"a": 1}, object(), [1.5]]


def test_placeholder_asks_for_an_answer():
    for f in (check.exercise_1, check.exercise_2, check.exercise_3, check.exercise_4):
        result = f(...)
        assert not result.ok and "replace the ..." in result.message


def test_exercise_1_catmull_rom_tangent():
    right = sk.CatmullRom(check.KEYS)(2.0, derivative=1)
    assert np.allclose(right, [2.5, 0.0])
    assert check.exercise_1(right).ok
    assert "divide" in check.exercise_1([5, 0]).message
    assert "along the motion" in check.exercise_1([-2.5, 0]).message
    assert "both neighbours" in check.exercise_1([3, -1]).message


def test_exercise_2_kochanek_bartels_bias():
    # at the key t = 2 the curve evaluates the segment leaving p2: its outgoing tangent
    right = sk.KochanekBartels(check.KEYS, bias=check.BIAS)(2.0, derivative=1)
    assert np.allclose(right, [2.25, 0.5])
    assert check.exercise_2(right).ok
    assert "Catmull-Rom" in check.exercise_2([2.5, 0]).message
    assert "swapped" in check.exercise_2([2.75, -0.5]).message
    assert not check.exercise_2([0, 0]).ok


def test_exercise_3_catmull_rom_local_control_measured():
    rng = np.random.default_rng(2)
    keys = rng.normal(size=(check.LOCAL_COUNT, 2))
    moved = keys.copy()
    moved[check.LOCAL_MOVED] += [0.5, 1.0]
    a, b = sk.CatmullRom(keys), sk.CatmullRom(moved)
    changed = [
        j for j in range(a.segments)
        if np.abs(a(np.linspace(j, j + 1, 9)) - b(np.linspace(j, j + 1, 9))).max() > 1e-9
    ]
    assert check.exercise_3(changed).ok
    assert "natural" in check.exercise_3(list(range(6))).message
    assert "neighbours" in check.exercise_3([2, 3]).message
    assert "0 .. 5" in check.exercise_3([1, 2, 3, 9]).message


def test_exercise_4_interpolating_and_c2():
    assert check.exercise_4({"natural"}).ok
    assert check.exercise_4("NaturalSpline").ok
    assert check.exercise_4(["natural cubic spline"]).ok
    assert "approximates" in check.exercise_4({"natural", "b-spline"}).message
    assert "C1" in check.exercise_4(["CatmullRom"]).message
    assert not check.exercise_4(set()).ok
    assert not check.exercise_4(["bezier"]).ok


@pytest.mark.parametrize("answer", GARBAGE)
def test_garbage_gets_a_hint(answer):
    for f in (check.exercise_1, check.exercise_2, check.exercise_3, check.exercise_4):
        result = f(answer)
        assert not result.ok
        assert result.message.startswith("✗")


# --- the precision rule: exact, rounded, rounded too far, wrong ----------------


@pytest.mark.parametrize(
    "exercise, exact, wrong, rounds",
    [
        (check.exercise_1, [2.5, 0.0], [5.0, 0.0], True),
        (check.exercise_2, [2.25, 0.5], [1.25, 0.0], True),
    ],
)
def test_precision_rule(exercise, exact, wrong, rounds):
    assert_precision_rule(exercise, exact, wrong, rounds=rounds)


def test_segment_and_name_exercises_have_no_precision():
    assert check.exercise_3.precision is None and check.exercise_4.precision is None
