"""splinekit.grading: the graded sheets' points follow the self-checks' own rule.

A right answer at the stated precision scores full points and a wrong one
none, exactly when the exercise's check says ✓ or not; answers made of
separate results are credited part by part; nbgrader can read the result.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import splinekit as sk
from assignments.sheets import SHEETS
from splinekit.exercises import (
    accepted_entries,
    lesson01,
    lesson02,
    lesson05,
    lesson07,
    lesson08,
    lesson09,
)
from splinekit.grading import score
from splinekit.rotation import frame_from_points


def _split_exercises():
    """(check, exact, split) of every exercise a sheet credits part by part."""
    import importlib

    found = []
    for sheet in SHEETS:
        module = importlib.import_module(f"splinekit.exercises.lesson{sheet.number}")
        for exercise in sheet.exercises:
            if exercise.split is not None:
                exact = eval(exercise.exact, {"sk": sk, "np": np,  # noqa: S307 - our own spec
                                              "frame_from_points": frame_from_points})
                found.append((getattr(module, f"exercise_{exercise.number}"),
                              np.asarray(exact, dtype=float), exercise.split))
    return found


SPLIT = _split_exercises()
#: Numeric exercises whose check compares the answer as given (no reordering
#: or turning of angles first), with their exact answers.
PLAIN = [(check, exact) for check, exact, _ in SPLIT] + [
    (lesson02.exercise_4, np.asarray(0.128)),
    (lesson07.exercise_3, np.asarray(80.0)),
    (lesson08.exercise_3, np.asarray(12 * sk.motion.smoothstep(0.4))),
    (lesson09.exercise_2, np.asarray(0.5)),
]
IDS = [f"{check.__module__.rsplit('.', 1)[1]}.{check.__name__}" for check, _ in PLAIN]


def test_the_split_exercises_are_the_sheets_and_their_exact_answers_pass_their_checks():
    assert len(SPLIT) >= 6
    for check, exact, split in SPLIT:
        assert check(exact).ok, check.name
        assert 0 <= split < exact.ndim


@pytest.mark.parametrize("check, exact", PLAIN, ids=IDS)
def test_the_exact_answer_and_it_rounded_to_the_stated_precision_score_full_points(check, exact):
    places = check.precision.places(exact)
    for answer in (exact, exact.tolist(), np.round(exact, places), np.round(exact, places + 2)):
        assert score(check, answer, 2) == 2.0


@pytest.mark.parametrize("check, exact", PLAIN, ids=IDS)
def test_too_few_decimals_or_a_wrong_answer_score_nothing_without_parts(check, exact):
    places = check.precision.places(exact)
    wrong = exact + 5 * 10.0**-places
    assert not check(wrong).ok and score(check, wrong, 1) == 0.0
    for fewer in range(places - 1, -1, -1):
        rounded = np.round(exact, fewer)
        if np.max(np.abs(rounded - exact)) > 10.0**-places:
            assert not check(rounded).ok
            assert score(check, rounded, 1) == 0.0
            break


@settings(max_examples=60, deadline=None)
@given(case=st.sampled_from(range(len(PLAIN))), data=st.data())
def test_full_points_exactly_when_the_self_check_says_right(case, data):
    check, exact = PLAIN[case]
    unit = 10.0 ** -check.precision.places(exact)
    offsets = data.draw(st.lists(st.floats(-3.0, 3.0), min_size=exact.size, max_size=exact.size))
    answer = exact + np.reshape(offsets, exact.shape) * unit
    if data.draw(st.booleans()):  # as a student writes it: a few decimals
        answer = np.round(answer, data.draw(st.integers(0, 6)))
    expected = 1.0 if check(answer).ok else 0.0
    assert score(check, answer, 1) == expected
    # entry by entry, the rule is the check's: all entries accepted is ✓
    assert bool(accepted_entries(answer, exact, check.precision).all()) == check(answer).ok


def test_a_point_and_a_tangent_are_credited_on_their_own():
    exact = [[3.0, 4.0], [3.0, 0.0]]
    check = lesson05.exercise_1
    assert score(check, exact, 2, exact=exact, split=0) == 2.0
    assert score(check, [[3.0, 4.0], [6.0, 0.0]], 2, exact=exact, split=0) == 1.0  # tangent wrong
    assert score(check, [[3.0, 6.0], [3.0, 0.0]], 2, exact=exact, split=0) == 1.0  # point wrong
    assert score(check, [[3.0, 6.0], [6.0, 0.0]], 2, exact=exact, split=0) == 0.0
    # without split the same half-right answer scores nothing
    assert score(check, [[3.0, 4.0], [6.0, 0.0]], 2) == 0.0


def test_a_part_with_too_few_decimals_scores_nothing_the_others_keep_theirs():
    check = lesson05.exercise_2
    assert check((3, 0.3)).message.startswith("≈")  # right, but give 3 decimals
    assert score(check, (3, 0.3), 2, exact=[3.0, 0.25], split=0) == 1.0
    assert score(check, (3, 0.250), 2, exact=[3.0, 0.25], split=0) == 2.0


def test_a_frame_is_credited_column_by_column():
    exact = frame_from_points([1.0, 2.0, 0.0], [1.9, 2.3, 0.1], [1.1, 1.8, 0.95])
    check = lesson01.exercise_2
    left_handed = exact * [1.0, -1.0, 1.0]  # y flipped: x and z right
    assert score(check, np.round(exact, 3), 3, exact=exact, split=1) == 3.0
    assert score(check, left_handed, 3, exact=exact, split=1) == 2.0
    assert score(check, exact.T, 3, exact=exact, split=0) < 3.0


@pytest.mark.parametrize("garbage", [None, "x", ..., [np.nan, 1.0], [1.0, 2.0, 3.0], {"a": 1},
                                     object(), [[1, 2], [3]]])
def test_garbage_scores_nothing_and_never_raises(garbage):
    assert score(lesson05.exercise_1, garbage, 2) == 0.0
    assert score(lesson05.exercise_1, garbage, 2, exact=[[3.0, 4.0], [3.0, 0.0]], split=0) == 0.0
    assert score(lesson05.exercise_3, garbage, 1) == 0.0
    assert score(lesson09.exercise_3, garbage, 1) == 0.0


def test_the_score_is_a_plain_float_nbgrader_can_read():
    for value in (score(lesson05.exercise_2, (3, 0.25), 2),
                  score(lesson05.exercise_2, (3, 0.3), 2, exact=[3.0, 0.25], split=0),
                  score(lesson05.exercise_2, "x", 2)):
        assert type(value) is float
        assert float(repr(value)) == value  # nbgrader reads the cell's text/plain


def test_bad_arguments_are_refused_by_name():
    with pytest.raises(ValueError, match="points"):
        score(lesson05.exercise_1, [[3, 4], [3, 0]], 0)
    with pytest.raises(ValueError, match="exact"):
        score(lesson05.exercise_1, [[3, 4], [6, 0]], 2, split=0)
    with pytest.raises(ValueError, match="not accepted"):
        score(lesson05.exercise_1, [[3, 4], [6, 0]], 2, exact=[[3, 6], [3, 0]], split=0)
    with pytest.raises(ValueError, match="split"):
        score(lesson05.exercise_1, [[3, 4], [6, 0]], 2, exact=[[3, 4], [3, 0]], split=2)
    with pytest.raises(ValueError, match="precision"):
        score(lesson05.exercise_3, [5, 6], 1, exact=[2, 3, 4, 5], split=0)
