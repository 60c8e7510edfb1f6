"""The self-checks of lesson 04 (Bézier curves): right answers pass, typical
mistakes get their hint, garbage gets a hint and never an exception."""

import numpy as np
import pytest

import splinekit as sk
from splinekit.exercises import lesson04 as check
from tests.helpers.exercise_precision import assert_precision_rule

GARBAGE = [None, "x", 3, [1, 2, 3], [[1, 2]], np.full((2, 2), np.nan), {"a": 1}, object()]


def test_placeholder_asks_for_an_answer():
    for f in (check.exercise_1, check.exercise_2, check.exercise_3, check.exercise_4):
        result = f(...)
        assert not result.ok and "replace the ..." in result.message


def test_exercise_1_end_tangents():
    curve = sk.Bezier(check.POINTS_1)
    right = np.array([curve(0.0, derivative=1), curve(1.0, derivative=1)])
    assert check.exercise_1(right).ok
    assert check.exercise_1(right.tolist()).ok
    assert "1/3" in check.exercise_1(right / 3).message
    assert "towards p3" in check.exercise_1([right[0], -right[1]]).message
    assert not check.exercise_1([right[0], [0, 0]]).ok


def test_exercise_2_bernstein_weights():
    right = sk.bernstein(3, 1 / 3)
    assert np.allclose(right * 27, [8, 12, 6, 1])
    assert check.exercise_2(right).ok
    assert check.exercise_2([8 / 27, 12 / 27, 6 / 27, 1 / 27]).ok
    assert "reversed" in check.exercise_2(right[::-1]).message
    assert "interpolating cubic" in check.exercise_2([0, 1, 0, 0]).message
    assert "sum to 1" in check.exercise_2([8 / 27, 4 / 27, 2 / 27, 1 / 27]).message


def test_exercise_3_de_casteljau_midpoint():
    right = sk.Bezier(check.POINTS_3).de_casteljau(0.5)[-1][0]
    assert np.allclose(right, [2, 3])
    assert check.exercise_3(right).ok
    assert "average" in check.exercise_3([2, 2]).message
    assert "intermediate" in check.exercise_3([1, 3]).message
    assert not check.exercise_3([0, 0]).ok


def test_exercise_4_c1_handle():
    right = 2 * check.P3_4 - check.P2_4
    assert check.exercise_4(right).ok
    spline = sk.BezierSpline(
        [[0, 0], [1, 2], check.P2_4, check.P3_4, right, [6, 2], [7, 0]]
    )
    assert sk.continuity(spline)[0, 1] < 1e-12
    longer = check.P3_4 + 2 * (check.P3_4 - check.P2_4)
    assert "equal length" in check.exercise_4(longer).message
    assert "other side" in check.exercise_4(check.P2_4).message
    assert not check.exercise_4([0, 0]).ok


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
        (check.exercise_1, [[3.0, 9.0], [3.0, -9.0]], [[1.0, 3.0], [1.0, -3.0]], False),
        (check.exercise_2, np.array([8, 12, 6, 1]) / 27, [0.25, 0.25, 0.25, 0.25], True),
        (check.exercise_3, [2.0, 3.0], [2.0, 2.0], False),
        (check.exercise_4, [5.0, 1.0], [3.0, 3.0], False),
    ],
)
def test_precision_rule(exercise, exact, wrong, rounds):
    assert_precision_rule(exercise, exact, wrong, rounds=rounds)
