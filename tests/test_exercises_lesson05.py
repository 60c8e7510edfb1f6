"""The self-checks of lesson 05 (uniform cubic B-splines): right answers pass,
typical mistakes get their hint, garbage gets a hint and never an exception."""

import numpy as np
import pytest

import splinekit as sk
from splinekit.exercises import lesson05 as check
from tests.helpers.exercise_precision import assert_precision_rule

GARBAGE = [None, "x", 3.5, [1, 2, 3], [[1, 2, 3]], [np.nan, 1], {"a": 1}, object(), [0.5, 1.5]]


def test_placeholder_asks_for_an_answer():
    for f in (check.exercise_1, check.exercise_2, check.exercise_3, check.exercise_4):
        result = f(...)
        assert not result.ok and "replace the ..." in result.message


def test_exercise_1_joint_from_the_library():
    # a spline whose segment 0 ends at the joint of the three given points
    points = np.vstack([[[-3.0, 1.0]], check.JOINT_POINTS])
    points = np.vstack([points, [[9.0, 5.0]]])
    spline = sk.BSpline(points)
    right = np.array([spline(1.0), spline(1.0, derivative=1)])
    assert np.allclose(right, [[3, 4], [3, 0]])
    assert check.exercise_1(right).ok
    assert "1, 4, 1" in check.exercise_1([[3, 2], [3, 0]]).message
    assert "does not pass" in check.exercise_1([[3, 6], [3, 0]]).message
    assert "length 2" in check.exercise_1([[3, 4], [6, 0]]).message
    assert "towards" in check.exercise_1([[3, 4], [-3, 0]]).message


def test_exercise_2_floor_rule():
    assert check.exercise_2((3, 0.25)).ok
    assert check.exercise_2([3.0, 0.25]).ok
    assert "local" in check.exercise_2((3, 3.25)).message
    assert "floor" in check.exercise_2((4, 0.25)).message
    assert "integer" in check.exercise_2((3.5, 0.25)).message


def test_exercise_3_four_segments_measured():
    rng = np.random.default_rng(5)
    points = rng.normal(size=(check.LOCAL_COUNT, 2))
    moved = points.copy()
    moved[check.LOCAL_MOVED] += [1.0, -2.0]
    a, b = sk.BSpline(points), sk.BSpline(moved)
    changed = [
        j for j in range(a.segments)
        if np.abs(a(np.linspace(j, j + 1, 9)) - b(np.linspace(j, j + 1, 9))).max() > 1e-9
    ]
    assert check.exercise_3(changed).ok
    assert check.exercise_3(np.array(changed)).ok
    assert "j <= 5" in check.exercise_3([5, 6, 7, 8]).message
    assert "missing" in check.exercise_3([3, 4, 5]).message
    # the hints point to the method and never state the answer
    for wrong in ([5, 6, 7, 8], [3, 4, 5], [3, 4, 5, 7], [0], [2, 3, 4, 5, 6]):
        message = check.exercise_3(wrong).message
        assert "Hint" in message and "exactly four" not in message
        assert "segment 2" not in message and "2, 3, 4, 5" not in message
    assert "0 .. 6" in check.exercise_3([3, 4, 5, 7]).message
    assert not check.exercise_3([1.5]).ok


def test_exercise_4_domain_with_tripled_ends():
    right = sk.BSpline(np.zeros((check.ENDS_COUNT, 2)), repeat_ends=True).domain
    assert right == (0.0, 7.0)
    assert check.exercise_4(right).ok
    assert "plain" in check.exercise_4((0, 3)).message
    assert "[0, n]" in check.exercise_4((0, 5)).message
    assert not check.exercise_4((0, 9)).ok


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
        (check.exercise_1, [[3.0, 4.0], [3.0, 0.0]], [[3.0, 6.0], [6.0, 0.0]], False),
        (check.exercise_2, [3.0, 0.25], [3.0, 3.25], True),
        (check.exercise_4, [0.0, 7.0], [0.0, 3.0], False),
    ],
)
def test_precision_rule(exercise, exact, wrong, rounds):
    assert_precision_rule(exercise, exact, wrong, rounds=rounds)


def test_segment_exercise_has_no_precision():
    assert check.exercise_3.precision is None
