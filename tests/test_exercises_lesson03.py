"""Self-checks of lesson 03: right answers pass, typical mistakes get a hint,
garbage never raises."""

import numpy as np
import pytest

import splinekit as sk
from splinekit.exercises import lesson03 as check
from tests.helpers.exercise_precision import assert_precision_rule

GARBAGE = [None, "x", [1.5, 2], np.zeros((3, 3)), {"a": 1}, [np.nan], np.inf, object()]


def test_exercise_1():
    # the answer, worked through the library: the floor rule and groups of four
    curve = sk.PiecewiseCubic(np.arange(26.0).reshape(13, 2))
    segment, _ = curve.locate(2.75)
    right = list(range(3 * int(segment), 3 * int(segment) + 4))
    assert check.exercise_1(right).ok
    assert check.exercise_1(np.array(right)).ok
    assert "p_{3i}" in check.exercise_1([2, 3, 4, 5]).message
    assert "floor" in check.exercise_1([9, 10, 11, 12]).message
    assert not check.exercise_1([6, 7, 8]).ok


def test_exercise_2_matches_the_library():
    points = np.random.default_rng(3).normal(size=(13, 2))
    moved = points.copy()
    moved[6] += 1.0
    a, b = sk.PiecewiseCubic(points), sk.PiecewiseCubic(moved)
    same = np.isclose(a.coefficients, b.coefficients).all(axis=(1, 2))
    changed = [int(i) for i in np.flatnonzero(~same)]
    assert check.exercise_2(changed).ok
    assert check.exercise_2((2, 1)).ok
    assert "joint" in check.exercise_2([1]).message
    assert "joint" in check.exercise_2([2]).message
    assert "local control" in check.exercise_2([0, 1, 2, 3]).message
    assert not check.exercise_2([6]).ok


def test_exercise_3():
    u = np.array([1.0, 0.5, 0.25, 0.125])
    assert check.exercise_3(sk.M_I @ u).ok
    assert check.exercise_3([-1 / 16, 9 / 16, 9 / 16, -1 / 16]).ok
    assert "transposed" in check.exercise_3(sk.M_I.T @ u).message
    assert "negative" in check.exercise_3([0.25, 0.25, 0.25, 0.25]).message
    assert "sum" in check.exercise_3([0, 1, 1, 0]).message


def test_exercise_4():
    curve = sk.PolynomialCurve([[0, 0], [1, 1], [2, 0], [3, 0]])
    lowest = curve(np.linspace(0, 1, 20001))[:, 1].min()
    assert lowest == pytest.approx(-0.3156, abs=1e-4)
    assert check.exercise_4(lowest).ok
    assert check.exercise_4(-0.316).ok
    assert "below" in check.exercise_4(0.0).message
    assert not check.exercise_4(-0.4).ok


@pytest.mark.parametrize("name", ["exercise_1", "exercise_2", "exercise_3", "exercise_4"])
@pytest.mark.parametrize("garbage", GARBAGE, ids=repr)
def test_garbage_gets_a_hint_not_an_exception(name, garbage):
    result = getattr(check, name)(garbage)
    assert not result.ok
    assert "Exercise" in result.message


@pytest.mark.parametrize("name", ["exercise_1", "exercise_2", "exercise_3", "exercise_4"])
def test_placeholder_asks_to_replace_it(name):
    result = getattr(check, name)(...)
    assert not result.ok and "replace the ..." in result.message


# --- the precision rule: exact, rounded, rounded too far, wrong ----------------

# y(t) = b_1(t) = 9t - 45/2 t^2 + 27/2 t^3 has its minimum where b_1'(t) = 0
T_LOW = (45 + np.sqrt(45**2 - 4 * 40.5 * 9)) / 81
B1_LOW = 9 * T_LOW - 22.5 * T_LOW**2 + 13.5 * T_LOW**3


@pytest.mark.parametrize(
    "exercise, exact, wrong, rounds",
    [
        (check.exercise_3, [-1 / 16, 9 / 16, 9 / 16, -1 / 16], [0.25, 0.25, 0.25, 0.25], True),
        (check.exercise_4, B1_LOW, 0.0, True),
    ],
)
def test_precision_rule(exercise, exact, wrong, rounds):
    assert_precision_rule(exercise, exact, wrong, rounds=rounds)


def test_index_exercises_have_no_precision():
    assert check.exercise_1.precision is None and check.exercise_2.precision is None
    assert B1_LOW == pytest.approx(-0.3155651546691, abs=1e-9)
