"""Self-checks of lesson 02: right answers pass, typical mistakes get a hint,
garbage never raises."""

import numpy as np
import pytest

import splinekit as sk
from splinekit.exercises import lesson02 as check
from tests.helpers.exercise_precision import assert_precision_rule

GARBAGE = [None, "x", [1, 2, 3], np.zeros((3, 3)), {"a": 1}, np.array([np.nan, 1.0]), object()]


def right_A():
    times = np.array([0.0, 0.25, 0.5, 1.0])
    return np.array([times**k for k in range(4)])


def test_exercise_1_right_answer():
    assert check.exercise_1(right_A()).ok
    assert check.exercise_1(right_A().tolist()).ok


@pytest.mark.parametrize(
    ("wrong", "words"),
    [
        (right_A().T, "column k"),
        (np.linalg.inv(right_A()), "A^-1"),
        (sk.power_basis([0, 1 / 3, 2 / 3, 1]).T, "uniform"),
        (np.eye(4), "powers"),
    ],
)
def test_exercise_1_wrong_answers_get_hints(wrong, words):
    result = check.exercise_1(wrong)
    assert not result.ok
    assert "Hint" in result.message and words in result.message


def test_exercise_2():
    P = check.EXERCISE_2_POINTS
    u = sk.power_basis(0.5)
    assert check.exercise_2(u @ sk.M_I.T @ P).ok
    assert check.exercise_2(sk.PolynomialCurve(P)(0.5)).ok
    transposed = check.exercise_2(u @ sk.M_I @ P)
    assert not transposed.ok and "transposed" in transposed.message
    midpoint = check.exercise_2((P[1] + P[2]) / 2)
    assert not midpoint.ok and "midpoint" in midpoint.message


def test_exercise_3():
    points = check.EXERCISE_3_POINTS
    moved = points.copy()
    moved[3, 1] += 1.0
    change = sk.PolynomialCurve(moved)(0.05) - sk.PolynomialCurve(points)(0.05)
    assert abs(change[1]) > 0.5  # the point of the exercise: far from p3, a big change
    assert check.exercise_3(change).ok
    zero = check.exercise_3([0.0, 0.0])
    assert not zero.ok and "local control" in zero.message
    sign = check.exercise_3(-change)
    assert not sign.ok and "sign" in sign.message


def test_exercise_4():
    assert check.exercise_4(0.128).ok
    assert check.exercise_4(np.float64(0.13)).ok
    assert "milliseconds" in check.exercise_4(128).message
    assert "faster" in check.exercise_4(0.008).message
    assert "faster" in check.exercise_4(0.032).message
    assert not check.exercise_4(1.0).ok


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


def lagrange_3(t):
    nodes = np.linspace(0.0, 1.0, 7)
    others = np.delete(nodes, 3)
    return np.prod((t - others) / (nodes[3] - others))


@pytest.mark.parametrize(
    "exercise, exact, wrong, rounds",
    [
        (check.exercise_1, [[1, 1, 1, 1], [0, 1 / 4, 1 / 2, 1], [0, 1 / 16, 1 / 4, 1],
                            [0, 1 / 64, 1 / 8, 1]], np.eye(4), True),
        (check.exercise_2, [2.0, 45 / 16], [2.0, 2.5], True),
        (check.exercise_3, [0.0, lagrange_3(0.05)], [0.0, 0.0], True),
        (check.exercise_4, 0.128, 0.008, True),
    ],
)
def test_precision_rule(exercise, exact, wrong, rounds):
    assert_precision_rule(exercise, exact, wrong, rounds=rounds)


def test_precisions_stated():
    assert str(check.exercise_1.precision) == "3 decimals"
    assert str(check.exercise_4.precision) == "2 significant digits"
    assert check.exercise_4(0.1).message == "≈ Exercise 4: right, but give 2 significant digits."
