"""Self-checks of lesson 01: right answers pass, typical mistakes get a hint,
garbage never raises."""

from __future__ import annotations

import numpy as np
import pytest

from splinekit.exercises import lesson01 as check
from tests.helpers.exercise_precision import assert_precision_rule

GARBAGE = [None, "x", 3, [1, 2, 3, 4], np.zeros((4, 4)), [[1, 2], [3]], {"a": 1}, [np.nan, 0.0]]


def unit(v):
    return v / np.linalg.norm(v)


# --- exercise 1: linear tweening at non-uniform key times ----------------------


def test_exercise_1_right():
    assert check.exercise_1(np.array([2.0, 3.0])).ok
    assert check.exercise_1([2, 3]).ok


@pytest.mark.parametrize(
    "wrong, words",
    [
        ([2.0, 4.0], "not key numbers"),
        ([2.0, 2.0], "midpoint"),
        ([2.0, 1.0], "swapped"),
        ([[2.0, 3.0]], "shape (2,)"),
        ([0.0, 0.0], "(1 - s) p_i"),
    ],
)
def test_exercise_1_hints(wrong, words):
    result = check.exercise_1(wrong)
    assert not result.ok
    assert words in result.message


# --- exercise 2: a frame from three interpolated points ----------------------


def right_frame():
    z = unit(check.B - check.P)
    w = check.A - check.P
    x = unit(w - (w @ z) * z)
    return np.column_stack([x, np.cross(z, x), z])


def test_exercise_2_right_and_orthonormal():
    frame = right_frame()
    assert check.exercise_2(frame).ok
    assert np.allclose(frame.T @ frame, np.eye(3))
    assert np.isclose(np.linalg.det(frame), 1.0)


def test_exercise_2_hints():
    frame = right_frame()
    x, y, z = frame.T
    assert "columns" in check.exercise_2(frame.T).message
    raw = check.B - check.P
    assert "unit vector" in check.exercise_2(np.column_stack([x, y, raw])).message
    xa = unit(check.A - check.P)
    assert "perpendicular" in check.exercise_2(np.column_stack([xa, np.cross(z, xa), z])).message
    assert "left-handed" in check.exercise_2(np.column_stack([x, -y, z])).message
    assert "z × x" in check.exercise_2(np.column_stack([x, x, z])).message
    assert "3x3" in check.exercise_2(frame[:2]).message


# --- exercise 3: the camera's view direction from the look-at path ----------


def test_exercise_3_right():
    expected = np.array([-1.0, 0.0, 3.0]) / np.sqrt(10.0)
    assert check.exercise_3(expected).ok


def test_exercise_3_hints():
    z0 = unit(check.LOOK_AT[0] - check.CAMERA[0])
    z1 = unit(check.LOOK_AT[1] - check.CAMERA[1])
    assert "forbids" in check.exercise_3(unit(z0 + z1)).message
    assert "forbids" in check.exercise_3((z0 + z1) / 2).message
    assert "unit vector" in check.exercise_3([-1.0, 0.0, 3.0]).message
    assert "not back" in check.exercise_3(np.array([1.0, 0.0, -3.0]) / np.sqrt(10.0)).message
    assert "shape (3,)" in check.exercise_3([1.0, 0.0]).message
    assert not check.exercise_3([0.0, 0.0, 0.0]).ok


# --- all: garbage and the placeholder ----------------------------------------


@pytest.mark.parametrize("garbage", GARBAGE)
@pytest.mark.parametrize("judge", [check.exercise_1, check.exercise_2, check.exercise_3])
def test_garbage_gives_a_hint(judge, garbage):
    result = judge(garbage)
    assert not result.ok and "Hint" in result.message


@pytest.mark.parametrize("judge", [check.exercise_1, check.exercise_2, check.exercise_3])
def test_placeholder_asks_for_an_answer(judge):
    result = judge(...)
    assert not result.ok and "replace the ..." in result.message


# --- the precision rule: exact, rounded, rounded too far, wrong ----------------


@pytest.mark.parametrize(
    "exercise, exact, wrong, rounds",
    [
        (check.exercise_1, [2.0, 3.0], [2.0, 2.0], False),
        (check.exercise_2, right_frame(), right_frame().T, True),
        (check.exercise_3, np.array([-1.0, 0.0, 3.0]) / np.sqrt(10.0), [-1.0, 0.0, 3.0], True),
    ],
)
def test_precision_rule(exercise, exact, wrong, rounds):
    assert_precision_rule(exercise, exact, wrong, rounds=rounds)


def test_two_decimal_view_direction_is_right_but_too_rounded():
    result = check.exercise_3([-0.32, 0.0, 0.95])
    assert result.message == "≈ Exercise 3: right, but give 3 decimals."
    assert check.exercise_3([-0.316, 0.0, 0.949]).ok
