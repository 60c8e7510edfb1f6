"""The self-checks of lesson 08 (motion curves): right answers pass, typical
mistakes get their hint, garbage gets a hint and never an exception."""

import numpy as np
import pytest

import splinekit as sk
from splinekit.exercises import lesson08 as check
from tests.helpers.exercise_precision import assert_precision_rule

CHECKS = (check.exercise_1, check.exercise_2, check.exercise_3)
GARBAGE = [None, "x", [1, 2, 3], [[1, 2], [3, 4]], [np.nan, 1], {"a": 1}, object(), [np.inf]]


def test_placeholder_asks_for_an_answer():
    for f in CHECKS:
        result = f(...)
        assert not result.ok and "replace the ..." in result.message


def test_exercise_1_times_of_average_speed():
    t = np.linspace(0, 1, 200001)
    crossings = t[np.flatnonzero(np.diff(np.sign(sk.motion.smoothstep(t, 1) - 1.0)))]
    assert crossings.size == 2
    assert check.exercise_1(crossings).ok
    assert check.exercise_1(crossings[::-1]).ok  # any order
    assert check.exercise_1((0.2113, 0.7887)).ok
    assert "slope" in check.exercise_1((0.0, 1.0)).message
    assert "average speed is 1" in check.exercise_1((0.5, 0.5)).message
    assert "average speed is 1" in check.exercise_1((0.0, 1.0)).message
    assert "symmetric" in check.exercise_1((0.25, 0.75)).message
    assert not check.exercise_1((0.1, 0.3)).ok


def test_exercise_2_constant_acceleration():
    profile = sk.motion.constant_acceleration(check.T1, check.T2)
    right = (profile.v0, profile(check.ASKED_TIME))
    assert np.allclose(right, (2 / 1.4, (2 / 1.4) * 0.01 / 0.4))
    assert check.exercise_2(right).ok
    assert check.exercise_2([1.4286, 0.0357]).ok
    assert "mind the 2" in check.exercise_2((1 / 1.4, right[1])).message
    assert "whole" in check.exercise_2((1 / 0.4, right[1])).message
    assert "parabola" in check.exercise_2((right[0], right[0] * 0.1)).message
    assert not check.exercise_2((1.0, 0.1)).ok


def test_exercise_3_distance_along_the_path():
    path = sk.CatmullRom([[0.0, 0.0], [4.0, 0.0], [8.0, 0.0], [12.0, 0.0]])  # a straight 12
    assert sk.arc_length(path) == pytest.approx(check.PATH_LENGTH)
    mover = sk.ConstantSpeed(path, sk.motion.smoothstep)
    right = float(sk.arc_length(path, end=mover.parameter(check.ASKED)))
    assert right == pytest.approx(4.224)
    assert check.exercise_3(right).ok
    assert "constant speed" in check.exercise_3(4.8).message
    assert "multiply" in check.exercise_3(0.352).message
    assert not check.exercise_3(6.0).ok


@pytest.mark.parametrize("answer", GARBAGE)
def test_garbage_gets_a_hint(answer):
    for f in CHECKS:
        result = f(answer)
        assert not result.ok
        assert result.message.startswith("✗")


# --- the precision rule: exact, rounded, rounded too far, wrong ----------------


@pytest.mark.parametrize(
    "exercise, exact, wrong, rounds",
    [
        (check.exercise_1, (1 + np.array([-1, 1]) * np.sqrt(1 / 3)) / 2, [0.25, 0.75], True),
        (check.exercise_2, [2 / 1.4, (2 / 1.4) * 0.01 / 0.4], [1 / 1.4, 0.0357], True),
        (check.exercise_3, 12 * (3 * 0.4**2 - 2 * 0.4**3), 4.8, True),
    ],
)
def test_precision_rule(exercise, exact, wrong, rounds):
    assert_precision_rule(exercise, exact, wrong, rounds=rounds)


def test_two_decimal_times_are_right_but_too_rounded():
    assert check.exercise_1((0.21, 0.79)).message == "≈ Exercise 1: right, but give 3 decimals."
    assert check.exercise_1((0.79, 0.21)).message == "≈ Exercise 1: right, but give 3 decimals."
    assert check.exercise_1((0.211, 0.789)).ok
    assert check.exercise_2((1.43, 0.04)).message.startswith("≈")
    assert check.exercise_2((1.429, 0.036)).ok
