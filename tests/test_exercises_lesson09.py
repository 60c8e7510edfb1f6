"""The self-checks of lesson 09 (camera and orientation): right answers pass,
typical mistakes get their hint, garbage gets a hint and never an exception."""

import numpy as np
import pytest

import splinekit as sk
from splinekit.exercises import lesson09 as check
from tests.helpers.exercise_precision import assert_precision_rule

CHECKS = (check.exercise_1, check.exercise_2, check.exercise_3)
GARBAGE = [None, "x", [1, 2, 3], [[1, 2], [3, 4]], [np.nan, 1], {"a": 1}, object(), [np.inf]]


def gram_schmidt(o, a, c):
    """The lesson's recipe written out: z first, then x, then y = z x x."""
    z = (c - o) / np.linalg.norm(c - o)
    x = (a - o) - np.dot(a - o, z) * z
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def test_placeholder_asks_for_an_answer():
    for f in CHECKS:
        result = f(...)
        assert not result.ok and "replace the ..." in result.message


def test_exercise_1_gram_schmidt_frame():
    right = gram_schmidt(check.ORIGIN, check.X_POINT, check.Z_POINT)
    assert np.allclose(right.T @ right, np.eye(3)) and np.isclose(np.linalg.det(right), 1)
    assert check.exercise_1(right).ok
    assert check.exercise_1(np.round(right, 4).tolist()).ok
    assert "transpose" in check.exercise_1(right.T).message
    unnormalized = right.copy()
    unnormalized[:, 2] = check.Z_POINT - check.ORIGIN
    assert "normalize z" in check.exercise_1(unnormalized).message
    naive = right.copy()
    naive[:, 0] = (check.X_POINT - check.ORIGIN) / np.linalg.norm(check.X_POINT - check.ORIGIN)
    assert "part along z" in check.exercise_1(naive).message
    left_handed = right.copy()
    left_handed[:, 1] *= -1
    assert "x cross z" in check.exercise_1(left_handed).message
    assert "3x3" in check.exercise_1(right.reshape(-1)).message


def test_exercise_2_half_way_length():
    animation = sk.KeyframeAnimation(
        [0.0, 1.0], [[0.0, 0.0], [0.0, 0.0]], look_at=[[1.0, 0.0], [-0.5, np.sqrt(3) / 2]],
        interpolation="linear",
    )
    right = float(np.linalg.norm(animation.naive_direction(0.5)))
    assert right == pytest.approx(0.5)
    assert check.exercise_2(right).ok
    assert "not unit vectors" in check.exercise_2(1.0).message
    assert "cos of half" in check.exercise_2(-0.5).message
    assert not check.exercise_2(0.7071).ok


def test_exercise_3_slerp_takes_the_short_way():
    q0 = sk.quaternion_from_matrix(np.eye(3))
    q1 = sk.quaternion_from_matrix(sk.axis_angle([0, 0, 1], np.radians(check.TURN)))
    half = sk.matrix_from_quaternion(sk.slerp(q0, q1, check.HALF))
    right = float(np.degrees(np.arctan2(half[1, 0], half[0, 0])))
    assert right == pytest.approx(-25.0)
    assert check.exercise_3(right).ok
    assert check.exercise_3(335).ok
    assert "long way" in check.exercise_3(65).message
    assert "sign" in check.exercise_3(25).message
    assert not check.exercise_3(-50).ok


@pytest.mark.parametrize("answer", GARBAGE)
def test_garbage_gets_a_hint(answer):
    for f in CHECKS:
        result = f(answer)
        assert not result.ok
        assert result.message.startswith("✗")


# --- the precision rule: exact, rounded, rounded too far, wrong ----------------

Z = np.array([0.0, 1.0, 2.0]) / np.sqrt(5.0)
X = np.array([1.0, 0.8, -0.4]) / np.sqrt(1.8)  # a - (a . z) z, normalized
FRAME = np.column_stack([X, np.cross(Z, X), Z])


@pytest.mark.parametrize(
    "exercise, exact, wrong, rounds",
    [
        (check.exercise_1, FRAME, FRAME.T, True),
        (check.exercise_2, 0.5, 1.0, False),
        (check.exercise_3, -25.0, 65.0, False),
    ],
)
def test_precision_rule(exercise, exact, wrong, rounds):
    assert_precision_rule(exercise, exact, wrong, rounds=rounds)


def test_two_decimal_frame_is_right_but_too_rounded():
    # this answer once got "z comes first"
    result = check.exercise_1(np.round(FRAME, 2))
    assert result.message == "≈ Exercise 1: right, but give 3 decimals."
    assert check.exercise_1(np.round(FRAME, 3)).ok
    assert str(check.exercise_3.precision) == "1 decimal"
