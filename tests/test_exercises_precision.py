"""The one precision rule behind every numeric self-check (splinekit.exercises.Precision,
accepts, accepted_entries), and the words that state it."""

import importlib
import inspect
import pathlib
import re

import nbformat
import numpy as np
import pytest

import splinekit.exercises
from splinekit.exercises import RULE, Precision, accepted_entries, accepts, exercise
from splinekit.exercises import _core as core

ROOT = pathlib.Path(__file__).resolve().parent.parent

THREE = Precision(decimals=3)


@pytest.mark.parametrize(
    "answer, grade",
    [
        (0.2113249, "ok"),  # exact
        (0.211, "ok"),  # rounded (and cut) to 3 decimals
        (0.2118, "ok"),  # half a unit of the 3rd decimal away: 0.0004751
        (0.2108, "wrong"),  # 0.0005249 below, and not the cut value
        (0.212, "wrong"),  # one unit off in the last asked decimal: 0.000675 away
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
    assert THREE.grade(0.0005, 0.0) == "ok" and THREE.grade(0.001, 0.0) == "wrong"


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


def test_rounded_and_cut_pass_and_half_a_unit_is_the_border():
    exact = 0.12867                                     # rounded 0.129, cut 0.128
    assert accepts(0.129, exact, THREE) and accepts(0.128, exact, THREE)
    assert accepts(0.1287, exact, THREE) and accepts(0.12867, exact, 3)
    assert accepts(exact + 0.0005, exact, THREE) and accepts(exact - 0.0005, exact, THREE)
    assert not accepts(exact + 0.00051, exact, THREE)
    assert not accepts(exact - 0.00051, exact, THREE)  # 0.12816: below the cut value
    assert not accepts(0.127, exact, THREE) and not accepts(0.130, exact, THREE)
    # cut means towards zero: -0.12867 cut is -0.128
    assert accepts(-0.128, -exact, THREE) and not accepts(-0.127, -exact, THREE)
    # an exact value floating point writes a hair below its decimal keeps it when cut
    assert accepts(0.29, 0.29, Precision(decimals=2)) and not accepts(0.28, 0.29, 2)
    assert accepts(0.28, 0.28999, 2)
    # significant digits: k counted on the largest entry, for every entry
    two = Precision(digits=2)
    assert accepts(130, 128, two) and accepts(120, 128, two) and not accepts(134, 128, two)


@pytest.mark.parametrize(
    "answer, exact, precision",
    [
        # the answers a student tryout saw pass under the old "one unit" rule
        (0.137, 0.128, Precision(digits=2)),                       # lesson 02, exercise 4
        (0.119, 0.128, Precision(digits=2)),
        (-25.09, -25.0, Precision(decimals=1)),                    # lesson 09, exercise 3
        ([0.297, 0.445, 0.223, 0.038], np.array([8, 12, 6, 1]) / 27, THREE),  # lesson 04, ex. 2
        (np.array([-1, 0, 3]) / np.sqrt(10) + 0.0009, np.array([-1, 0, 3]) / np.sqrt(10),
         THREE),                                                    # lesson 01, ex. 3
    ],
)
def test_one_unit_off_no_longer_passes(answer, exact, precision):
    assert not accepts(answer, exact, precision)
    assert precision.grade(answer, exact) != "ok"


def test_per_entry_form_for_partial_credit():
    exact = np.array([8, 12, 6, 1]) / 27                 # 0.2963, 0.4444, 0.2222, 0.0370
    np.testing.assert_array_equal(
        accepted_entries([0.297, 0.444, 0.222, 0.038], exact, THREE), [False, True, True, False])
    matrix = accepted_entries([[3.0, 9.0004], [3.0, -9.001]], [[3, 9], [3, -9]], THREE)
    np.testing.assert_array_equal(matrix, [[True, True], [True, False]])
    assert accepted_entries([1.0, np.nan], [1.0, 2.0], THREE).tolist() == [True, False]
    for unreadable in ([1.0], "0.3", None, [[1.0, 2.0]], {"a": 1}):
        result = accepted_entries(unreadable, [1.0, 2.0], THREE)
        assert result.dtype == bool and result.shape == (2,) and not result.any()
        assert not accepts(unreadable, [1.0, 2.0], THREE)
    assert accepted_entries(0.5, 0.5, THREE).shape == ()
    with pytest.raises(TypeError, match="precision must be a Precision"):
        accepts(0.5, 0.5, "3")
    with pytest.raises(ValueError, match="exact must be finite"):
        accepts(0.5, np.nan, THREE)


def test_the_checks_grade_by_the_public_rule():
    """Every ✓ of a numeric check is exactly ``accepts``: on a grid of answers
    around the exact value, for a scalar and a vector, decimals and digits."""
    rng = np.random.default_rng(7)
    for precision, exact in [(THREE, 0.2113249), (Precision(digits=2), 0.128),
                             (THREE, np.array([0.2963, -0.4444, 1.5]))]:
        exact = np.asarray(exact)

        @exercise("Exercise 9", precision=precision, expected=exact, shape=exact.shape)
        def judge(answer):
            return "no."

        unit = 10.0 ** -precision.places(exact)
        for offset in np.linspace(-1.2, 1.2, 49):
            for answer in (exact + offset * unit,
                           np.round(exact + offset * unit, precision.places(exact)),
                           exact + offset * unit * rng.uniform(-1, 1, exact.shape)):
                assert judge(answer).ok == accepts(answer, exact, precision), (answer, exact)


def _normal(text: str) -> str:
    return " ".join(text.split()).lower()


def test_the_rule_is_stated_in_the_same_words_everywhere():
    """The promise in lesson 00 and the docstrings say the rule the code applies."""
    rule = _normal(RULE)
    assert rule in _normal(core.__doc__) and rule in _normal(splinekit.exercises.__doc__)
    for function in (accepts, accepted_entries):
        assert rule in _normal(inspect.getdoc(function))
    lesson = nbformat.read(ROOT / "lessons" / "00_start_here.ipynb", as_version=4)
    promise = [c.source for c in lesson.cells if c.cell_type == "markdown"
               and "## How exercises work" in c.source]
    assert len(promise) == 1
    assert rule in _normal(promise[0])
    assert "one unit" not in _normal(promise[0])


def _numeric_checks():
    found = []
    for number in range(10):
        module = importlib.import_module(f"splinekit.exercises.lesson{number:02d}")
        for name in sorted(n for n in dir(module) if re.fullmatch(r"exercise_\d+", n)):
            if getattr(module, name).precision is not None:
                found.append((number, getattr(module, name)))
    return found


def test_every_numeric_exercise_has_its_precision_test():
    """Each numeric exercise is in its lesson's ``test_precision_rule`` table, which
    runs ``assert_precision_rule`` on it (exact, rounded, cut, just inside and just
    outside half a unit, rounded too far, a typical mistake)."""
    checks = _numeric_checks()
    assert len(checks) >= 20
    for number, check in checks:
        tests = importlib.import_module(f"tests.test_exercises_lesson{number:02d}")
        (mark,) = [m for m in tests.test_precision_rule.pytestmark if m.name == "parametrize"]
        covered = [row[0] for row in mark.args[1]]
        assert check in covered, (number, check.name)


def test_the_examples_of_lesson_00():
    exact = 0.12867
    for passes in (0.129, 0.128, 0.1287, 0.12817, 0.12917):
        assert accepts(passes, exact, THREE), passes
    for fails in (0.127, 0.1293, 0.12816, 0.12918):
        assert not accepts(fails, exact, THREE), fails
    assert THREE.grade(0.13, exact) == "rounded"
    two = Precision(digits=2)
    for passes in (0.13, 0.12, 0.123, 0.133):
        assert accepts(passes, 0.128, two), passes
    for fails in (0.1229, 0.1331, 0.11, 0.14):
        assert not accepts(fails, 0.128, two), fails
