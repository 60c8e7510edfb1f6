"""The graded sheets in assignments/: built from the lessons, valid for
nbgrader, and every sheet's solution scores full marks when nbgrader's
autograder runs it (for real: generate_assignment, then autograde of a
submission that is the released sheet with the solutions typed in)."""

from __future__ import annotations

import json
import pathlib

import nbformat
import pytest

from assignments import make_sheets
from assignments.sheets import SHEETS
from tests.helpers.sheet_course import answer, api, new_course, points, solution_cells

pytest.importorskip("nbgrader")

IDS = [sheet.name for sheet in SHEETS]


def test_the_sheets_are_up_to_date_with_the_lessons_and_sheets_py():
    assert make_sheets.main(["--check"]) == 0, "run python -m assignments.make_sheets"


def test_one_sheet_per_lesson_01_to_09_with_every_exercise_of_its_check():
    import importlib

    assert [sheet.number for sheet in SHEETS] == [f"{n:02d}" for n in range(1, 10)]
    for sheet in SHEETS:
        check = importlib.import_module(f"splinekit.exercises.lesson{sheet.number}")
        numbers = sorted(int(name.split("_")[1]) for name in dir(check)
                         if name.startswith("exercise_") and name[9:].isdigit())
        assert [e.number for e in sheet.exercises] == numbers, sheet.name
        for exercise in sheet.exercises:
            assert exercise.points > 0
            if exercise.split is not None:
                assert exercise.exact and len(exercise.parts) >= 2, (sheet.name, exercise.number)


@pytest.mark.parametrize("sheet", SHEETS, ids=IDS)
def test_a_sheet_asks_what_its_lesson_asks_and_marks_its_cells_for_nbgrader(sheet):
    source = nbformat.read(make_sheets.path_of(sheet), as_version=4)
    _, prompts = make_sheets.lesson_exercises(sheet.lesson)
    cells = {cell.id: cell for cell in source.cells}
    assert "from splinekit.exercises import lesson" in cells["setup"].source
    for exercise in sheet.exercises:
        n = exercise.number
        prompt, code = prompts[n]
        assert cells[f"exercise_{n}"].source.startswith(prompt)
        answer_cell = cells[f"answer_{n}"]
        assert answer_cell.metadata.nbgrader["solution"] is True
        # the lesson's own lines, the self-check call among them, around the solution
        for line in code.splitlines():
            assert line in answer_cell.source.splitlines()
        assert f"check.exercise_{n}(answer)" in answer_cell.source
        test = cells[f"test_{n}"]
        meta = test.metadata.nbgrader
        assert meta["grade"] is True and meta["locked"] is True and meta["solution"] is False
        assert meta["points"] == exercise.points
        visible, hidden = test.source.split("### BEGIN HIDDEN TESTS")
        assert "assert" in visible and "score(" not in visible
        assert f"lesson{sheet.number}.exercise_{n}" in hidden and "score(" in hidden
    manual = cells["explanation"]
    assert manual.cell_type == "markdown"
    assert manual.metadata.nbgrader["grade"] and manual.metadata.nbgrader["solution"]
    assert manual.metadata.nbgrader["points"] == sheet.explanation.points


@pytest.fixture(scope="module")
def course(tmp_path_factory):
    folder = new_course(tmp_path_factory.mktemp("course") / "course")
    return folder, api(folder)


def _released(folder: pathlib.Path, sheet) -> nbformat.NotebookNode:
    return nbformat.read(folder / "release" / sheet.name / f"{sheet.notebook}.ipynb",
                         as_version=4)


def _submit(folder: pathlib.Path, sheet, student: str, notebook: nbformat.NotebookNode) -> None:
    target = folder / "submitted" / student / sheet.name
    target.mkdir(parents=True, exist_ok=True)
    nbformat.write(notebook, target / f"{sheet.notebook}.ipynb")


@pytest.mark.parametrize("sheet", SHEETS, ids=IDS)
def test_every_solution_scores_full_marks(course, sheet):
    folder, nbgrader = course
    generated = nbgrader.generate_assignment(sheet.name)
    assert generated["success"], generated["log"]
    released = _released(folder, sheet)
    text = json.dumps(released)
    assert "BEGIN SOLUTION" not in text and "HIDDEN TESTS" not in text and "score(" not in text
    source = nbformat.read(make_sheets.path_of(sheet), as_version=4)
    _submit(folder, sheet, "solutions", answer(released, solution_cells(source)))

    graded = nbgrader.autograde(sheet.name, "solutions")
    assert graded["success"], graded["log"]
    scores = points(folder, sheet.name, sheet.notebook, "solutions")
    assert scores == {**{f"test_{e.number}": float(e.points) for e in sheet.exercises},
                      "explanation": None}  # the question in words waits for the teacher


def test_a_sheet_handed_in_unanswered_scores_nothing(course):
    sheet = next(s for s in SHEETS if s.number == "05")
    folder, nbgrader = course
    if not (folder / "release" / sheet.name).exists():
        assert nbgrader.generate_assignment(sheet.name)["success"]
    _submit(folder, sheet, "blank", _released(folder, sheet))
    graded = nbgrader.autograde(sheet.name, "blank")
    assert graded["success"], graded["log"]
    scores = points(folder, sheet.name, sheet.notebook, "blank")
    # nothing typed: every test fails, and the unchanged explanation scores 0 at once
    assert scores == {**{f"test_{e.number}": 0.0 for e in sheet.exercises}, "explanation": 0.0}


def test_the_readme_lists_every_sheet_with_its_points():
    readme = (make_sheets.HERE / "README.md").read_text(encoding="utf-8")
    for sheet in SHEETS:
        assert f"| `{sheet.name}` | {sheet.number} · " in readme, sheet.name
        row = next(line for line in readme.splitlines() if f"`{sheet.name}`" in line)
        assert row.rstrip(" |").endswith(f"| {sheet.points:g}"), row
