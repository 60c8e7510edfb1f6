"""The one precision rule behind every numeric self-check (splinekit.exercises.Precision)."""

import numpy as np
import pytest

from splinekit.exercises import Precision, exercise

THREE = Precision(decimals=3)


@pytest.mark.parametrize(
    "answer, grade",
    [
        (0.2113249, "ok"),  # exact
        (0.211, "ok"),  # rounded to 3 decimals
        (0.212, "ok"),  # one unit off in the last asked decimal
        (0.21132, "ok"),  # more precise
        (0.21, "rounded"),  # right to 2 decimals
        (0.2, "rounded"),  # right to 1 decimal
        (0.0, "wrong"),  # no digit of the answer left
        (0.3, "wrong"),  # not the rounded value
        (0.213, "wrong"),  # 3 decimals, but off by 2 units
        (0.2150, "wrong"),  # close at 2 decimals, but not a rounding of the answer
        (np.nan, "wrong"),
    ],
)
def test_three_decimals(answer, grade):
    assert THREE.grade(answer, 0.2113249) == grade


def test_whole_numbers_and_ties():
    assert THREE.grade(4, 4.224) == "rounded"
    assert THREE.grade(5, 4.224) == "wrong"
    assert THREE.grade(2, 2.5) == "rounded" and THREE.grade(3, 2.5) == "rounded"
    assert THREE.grade(1, 0.5) == "wrong"  # 0.5 to no decimals keeps no digit
    assert Precision(decimals=1).grade(-20, -25) == "wrong"  # not fewer decimals: tens
    assert THREE.grade(0.001, 0.0) == "ok" and THREE.grade(0.01, 0.0) == "wrong"


def test_significant_digits():
    two = Precision(digits=2)
    assert two.places(0.128) == 2 and two.places(80) == 0 and two.places(0.0) == 1
    assert [two.grade(a, 0.128) for a in (0.128, 0.13, 0.12, 0.1, 0.14, 128)] == [
        "ok", "ok", "ok", "rounded", "wrong", "wrong"]
    assert str(two) == "2 significant digits" and str(Precision(digits=1)) == "1 significant digit"


def test_arrays_entry_by_entry():
    exact = [0.2113249, 0.7886751]
    assert THREE.grade([0.211, 0.789], exact) == "ok"
    assert THREE.grade([0.21, 0.789], exact) == "rounded"
    assert THREE.grade([0.21, 0.5], exact) == "wrong"
    assert THREE.grade([0.211], exact) == "wrong"  # shape
    assert THREE.matches([0.21, 0.79], exact) and not THREE.matches([0.3, 0.79], exact)


def test_phrases_and_arguments():
    assert str(THREE) == "3 decimals" and str(Precision(decimals=1)) == "1 decimal"
    assert THREE.sentence == "Give your answer to 3 decimals (more are fine)."
    with pytest.raises(ValueError, match="exactly one"):
        Precision()
    with pytest.raises(ValueError, match="exactly one"):
        Precision(decimals=2, digits=2)
    with pytest.raises(ValueError, match="digits must be at least 1"):
        Precision(digits=0)
    with pytest.raises(ValueError, match="needs expected and shape"):
        exercise("Exercise 9", precision=THREE)


def test_a_numeric_check_built_on_the_rule():
    @exercise("Exercise 9", precision=THREE, expected=lambda: np.sqrt(2.0), shape=())
    def root(answer):
        return "square it: the answer times itself is 2."

    assert root(1.41421).ok and root(1.414).ok
    assert root(1.41).message == "≈ Exercise 9: right, but give 3 decimals."
    assert root(1.5).message == (
        "✗ Exercise 9: not yet. Hint: square it: the answer times itself is 2.")
    assert (root.name, root.decimals, root.digits, str(root.precision)) == (
        "Exercise 9", 3, None, "3 decimals")
    assert "replace the ..." in root(...).message
