"""The self-checks of lesson 07 (arc length): right answers pass, typical
mistakes get their hint, garbage gets a hint and never an exception."""

import json
import pathlib

import numpy as np
import pytest

import splinekit as sk
from splinekit.arclength import arc_length_errors
from splinekit.exercises import lesson07 as check
from tests.helpers.exercise_precision import assert_precision_rule

CHECKS = (check.exercise_1, check.exercise_2, check.exercise_3)
GARBAGE = [None, "x", [1, 2, 3], [[1, 2], [3, 4]], [np.nan, 1], {"a": 1}, object(), [np.inf]]
LESSON = pathlib.Path(__file__).resolve().parent.parent / "lessons" / "07_arc_length.ipynb"


def test_placeholder_asks_for_an_answer():
    for f in CHECKS:
        result = f(...)
        assert not result.ok and "replace the ..." in result.message


def test_exercise_1_arc_length_of_a_straight_cubic():
    curve = sk.PolynomialCurve([[0.0, 0.0], [0.75, 1.0], [3.0, 4.0]])  # (3u^2, 4u^2)
    assert np.allclose(curve(0.3), [0.27, 0.36])
    s_half = sk.arc_length(curve, end=0.5)
    u_half = sk.ConstantSpeed(curve).parameter(0.5)
    assert np.isclose(s_half, 1.25) and np.isclose(u_half, np.sqrt(0.5))
    assert check.exercise_1((s_half, u_half)).ok
    assert check.exercise_1([1.25, 0.7071]).ok
    assert "not half the length" in check.exercise_1((2.5, 0.7071)).message
    assert "speed" in check.exercise_1((5.0, 0.7071)).message
    assert "half the parameter" in check.exercise_1((1.25, 0.5)).message
    assert not check.exercise_1((1.0, 0.9)).ok


def test_exercise_2_lookup_in_the_lessons_table():
    table = check.lesson_table()
    assert table.length == pytest.approx(57.24, abs=0.005)
    exact = table.lookup(check.LOOKUP_S)
    assert check.exercise_2((exact.segment, exact.u)).ok
    assert check.exercise_2([exact.segment, round(exact.u, 3)]).ok
    assert "global parameter" in check.exercise_2((exact.segment, exact.t)).message
    row_u = table.u[exact.upper]
    assert "interpolate" in check.exercise_2((exact.segment, row_u)).message
    assert "first row" in check.exercise_2((exact.segment - 1, exact.u)).message
    assert "whole number" in check.exercise_2((1.5, exact.u)).message


def test_the_lesson_prints_the_table_the_check_uses():
    notebook = json.loads(LESSON.read_text(encoding="utf-8"))
    printed = [
        "".join(output.get("text", ""))
        for cell in notebook["cells"] if cell["cell_type"] == "code"
        for output in cell.get("outputs", [])
        if "Bogenlänge" in "".join(output.get("text", ""))
    ]
    assert printed, "the lesson shows its arc-length table"
    assert check.lesson_table().to_text() in printed[0]


def test_exercise_3_steps_for_a_hundred_times_smaller_error():
    errors = arc_length_errors(sk.CatmullRom(check.KEYS), steps=(8, 80))
    assert errors.table[0] == pytest.approx(2.8e-3, rel=0.05)  # the number the text quotes
    assert errors.table[0] / errors.table[1] == pytest.approx(100, rel=0.15)
    assert check.exercise_3(80).ok
    assert check.exercise_3(np.array([80.0])).ok
    assert "1/steps^2" in check.exercise_3(800).message
    assert "too few" in check.exercise_3(16).message
    assert "more than needed" in check.exercise_3(200).message


@pytest.mark.parametrize("answer", GARBAGE)
def test_garbage_gets_a_hint(answer):
    for f in CHECKS:
        result = f(answer)
        assert not result.ok
        assert result.message.startswith("✗")


# --- the precision rule: exact, rounded, rounded too far, wrong ----------------

# exercise 2 from the printed table: s = 18.53 at (segment 1, u = 0.25), 22.05 at u = 0.375
U_AT_20 = 0.25 + 0.125 * (20 - 18.53) / (22.05 - 18.53)


@pytest.mark.parametrize(
    "exercise, exact, wrong, rounds",
    [
        (check.exercise_1, [1.25, np.sqrt(0.5)], [2.5, 0.5], True),
        (check.exercise_2, [1.0, U_AT_20], [1.0, 0.375], True),
        (check.exercise_3, 80.0, 800.0, False),
    ],
)
def test_precision_rule(exercise, exact, wrong, rounds):
    assert_precision_rule(exercise, exact, wrong, rounds=rounds)


def test_exercise_2_table_values_as_printed():
    table = check.lesson_table()
    assert np.round(table.s[10:12], 2).tolist() == [18.53, 22.05]
    assert table.segment[10] == table.segment[11] == 1
    assert table.u[10:12].tolist() == [0.25, 0.375]
