"""Self-checks of lesson 00: right answers pass, typical mistakes get a hint,
garbage never raises."""

from __future__ import annotations

import numpy as np
import pytest

import splinekit as sk
from splinekit.exercises import lesson00 as check
from tests.helpers.exercise_precision import assert_precision_rule

GARBAGE = [None, "x", 3, [1, 2, 3], np.zeros((4, 4)), [[1, 2], [3]], {"a": 1}, [np.nan, 0.0]]


def test_exercise_1_accepts_both_notations():
    u = sk.power_basis(check.T)
    assert check.exercise_1(u @ sk.M_S.T @ check.POINTS).ok
    assert check.exercise_1(check.POINTS.T @ sk.M_S @ u).ok  # the slides' P · M · u(t)
    assert check.exercise_1(sk.blending(sk.M_S, check.T) @ check.POINTS).ok
    assert check.exercise_1(sk.BSpline(check.POINTS)(0.25)).ok


@pytest.mark.parametrize(
    "wrong, words",
    [
        (sk.power_basis(0.25) @ sk.M_S @ check.POINTS, "transposed"),
        (sk.power_basis(0.25) @ sk.M_S.T @ check.POINTS[::-1], "reverse"),
        (sk.power_basis(0.25) @ sk.M_B.T @ check.POINTS, "M_S"),
        (sk.power_basis(0.5) @ sk.M_S.T @ check.POINTS, "t = 0.25"),
        (np.array([[1.0, 2.0]]), "shape (2,)"),
    ],
)
def test_exercise_1_hints(wrong, words):
    result = check.exercise_1(wrong)
    assert not result.ok
    assert words in result.message


@pytest.mark.parametrize("garbage", GARBAGE)
def test_exercise_1_garbage(garbage):
    result = check.exercise_1(garbage)
    assert not result.ok and "Hint" in result.message


def test_exercise_2():
    assert check.exercise_2((50, 3)).ok
    assert check.exercise_2([50, 3]).ok
    assert check.exercise_2(np.zeros((50, 3)).shape).ok
    assert "rows" in check.exercise_2((3, 50)).message
    assert not check.exercise_2((50,)).ok


@pytest.mark.parametrize("garbage", [None, "x", 3, "50, 3", [1.5, "a"], ()])
def test_exercise_2_garbage(garbage):
    result = check.exercise_2(garbage)
    assert not result.ok and "Hint" in result.message


def test_placeholder_asks_for_an_answer():
    for judge in (check.exercise_1, check.exercise_2):
        result = judge(...)
        assert not result.ok and "replace the ..." in result.message


# --- the precision rule: exact, rounded, rounded too far, wrong ----------------

T = 0.25
BSPLINE_WEIGHTS = np.array([(1 - T) ** 3, 4 - 6 * T**2 + 3 * T**3, 1 + 3 * T + 3 * T**2 - 3 * T**3,
                            T**3]) / 6


@pytest.mark.parametrize(
    "exercise, exact, wrong, rounds",
    [(check.exercise_1, BSPLINE_WEIGHTS @ check.POINTS, [1.0, 2.0], True)],
)
def test_precision_rule(exercise, exact, wrong, rounds):
    assert_precision_rule(exercise, exact, wrong, rounds=rounds)


def test_exercise_2_is_not_a_number_to_round():
    assert check.exercise_2.precision is None and check.exercise_2((50, 3)).ok
