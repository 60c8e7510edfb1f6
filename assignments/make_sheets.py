"""Build the graded sheets' source notebooks (nbgrader's ``source/`` layout)
from the lessons' exercises and ``sheets.py``.

    python -m assignments.make_sheets           # write assignments/source/
    python -m assignments.make_sheets --check   # exit 1 if a sheet is out of date

Each sheet: a title and how it is graded; the lesson's imports (the
self-check ``check`` included); then per exercise the lesson's prompt, its
answer cell (the lesson's lines, with the solution between nbgrader's
``### BEGIN SOLUTION`` markers, and the self-check call kept), and a locked
test cell: visible asserts on the form of the answer, hidden tests that
score it with :func:`splinekit.grading.score`; last, one question answered
in words, graded by hand.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import re
import sys

import nbformat

from .sheets import SHEETS, Exercise, Sheet

HERE = pathlib.Path(__file__).resolve().parent
LESSONS = HERE.parent / "lessons"
SOURCE = HERE / "source"

#: Lines of the lessons' exercise introductions that do not fit a sheet.
_LESSON_ONLY = ("Solve them from the text above", "Glossary of the lecture's terms")


def _meta(grade_id: str, *, solution: bool = False, grade: bool = False, locked: bool = False,
          points: float | None = None) -> dict:
    """nbgrader's cell metadata (schema 3)."""
    nbgrader = {"grade": grade, "grade_id": grade_id, "locked": locked, "schema_version": 3,
                "solution": solution, "task": False}
    if points is not None:
        nbgrader["points"] = points
    return {"nbgrader": nbgrader}


def _markdown(grade_id: str, text: str, **meta) -> nbformat.NotebookNode:
    cell = nbformat.v4.new_markdown_cell(text, metadata=_meta(grade_id, **meta))
    cell.id = grade_id
    return cell


def _code(grade_id: str, text: str, **meta) -> nbformat.NotebookNode:
    cell = nbformat.v4.new_code_cell(text, metadata=_meta(grade_id, **meta))
    cell.id = grade_id
    return cell


def lesson_exercises(lesson: str) -> tuple[str, dict[int, tuple[str, str]]]:
    """The introduction of a lesson's exercises, and per exercise its prompt
    (markdown) and its answer cell (code), as the lesson has them."""
    notebook = nbformat.read(LESSONS / f"{lesson}.ipynb", as_version=4)
    cells = notebook.cells
    intro, found = "", {}
    for index, cell in enumerate(cells):
        if cell.cell_type != "markdown":
            continue
        match = re.search(r"\*\*Exercise (\d+)", cell.source)
        if not match:
            continue
        if cell.source.lstrip().startswith("## Exercises"):
            lines = cell.source[:match.start()].splitlines()[1:]
            intro = "\n".join(line for line in lines if not line.startswith(_LESSON_ONLY)).strip()
        code = next(c for c in cells[index + 1:] if c.cell_type == "code")
        found[int(match.group(1))] = (cell.source[match.start():].strip(), code.source)
    return intro, found


def _credit(exercise: Exercise) -> str:
    points = f"{exercise.points:g} point{'s' if exercise.points != 1 else ''}"
    if not exercise.parts:
        return f"*({points})*"
    share = exercise.points / len(exercise.parts)
    return f"*({points}: {', '.join(f'{share:g} for {part}' for part in exercise.parts)})*"


def _answer_cell(code: str, solution: str) -> str:
    """The lesson's answer cell with the solution after its ``answer = ...`` line."""
    lines = code.splitlines()
    at = next(i for i, line in enumerate(lines) if line.startswith("answer = ..."))
    return "\n".join([*lines[:at + 1], "### BEGIN SOLUTION", solution, "### END SOLUTION",
                      *lines[at + 1:]])


def _test_cell(sheet: Sheet, exercise: Exercise) -> str:
    check = f"lesson{sheet.number}.exercise_{exercise.number}"
    arguments = [check, "answer", f"{exercise.points:g}"]
    if exercise.split is not None:
        arguments += [f"exact={exercise.exact}", f"split={exercise.split}"]
    imports = [f"from splinekit.exercises import lesson{sheet.number}",
               "from splinekit.grading import score"]
    if exercise.exact and "frame_from_points" in exercise.exact:
        imports.append("from splinekit.rotation import frame_from_points")
    return "\n".join([
        "# the form of the answer; its points come from tests run when the sheet is graded",
        exercise.form.rstrip("\n"),
        "### BEGIN HIDDEN TESTS",
        *imports,
        f"score({', '.join(arguments)})",
        "### END HIDDEN TESTS",
    ])


def _title(sheet: Sheet) -> str:
    lesson = nbformat.read(LESSONS / f"{sheet.lesson}.ipynb", as_version=4).cells[0].source
    heading, subtitle = lesson.splitlines()[:2]
    topic = heading.split("·", 1)[1].strip()
    return (
        f"# Sheet {sheet.number} · {topic}\n"
        f"*Übungsblatt {int(sheet.number)}: {subtitle.strip('*')}*\n\n"
        f"The exercises of lesson {sheet.number} ([{sheet.lesson}]"
        f"(../splinekit/lessons/{sheet.lesson}.ipynb)), graded: {sheet.points:g} points.\n\n"
        "- Answer each exercise in its cell: replace the `...` and run the cell. The self-check "
        "shows ✓ or a hint, as in the lesson.\n"
        "- The cell under each answer only checks the form of your answer (run it too). The "
        "points come from tests that run when your teacher grades the sheet: an answer the "
        "self-check marks ✓ scores its points; one it does not (wrong, or right but with "
        "fewer decimals than asked) scores none, except where parts of an answer are credited "
        "on their own.\n"
        "- The last question is answered in words and graded by your teacher.\n"
        "- Run the whole sheet from the top before you submit (Nbgrader › Assignment List)."
    )


def build(sheet: Sheet) -> nbformat.NotebookNode:
    """The source notebook of one sheet."""
    intro, prompts = lesson_exercises(sheet.lesson)
    expected = {e.number for e in sheet.exercises}
    if set(prompts) != expected:
        raise ValueError(f"{sheet.lesson}: the lesson has exercises {sorted(prompts)}, "
                         f"sheets.py grades {sorted(expected)}")
    imports = [f"from splinekit.exercises import lesson{sheet.number} as check"]
    cells = [
        _markdown("title", _title(sheet), locked=True),
        _code("setup", "\n".join(["import numpy as np", "import splinekit as sk", *imports,
                                  *([sheet.setup] if sheet.setup else [])]), locked=True),
    ]
    if intro:
        cells.append(_markdown("introduction", intro, locked=True))
    for exercise in sheet.exercises:
        n = exercise.number
        prompt, code = prompts[n]
        cells += [
            _markdown(f"exercise_{n}", f"{prompt}\n{_credit(exercise)}", locked=True),
            _code(f"answer_{n}", _answer_cell(code, exercise.solution), solution=True),
            _code(f"test_{n}", _test_cell(sheet, exercise), grade=True, locked=True,
                  points=exercise.points),
        ]
    explanation = sheet.explanation
    cells += [
        _markdown("question", f"**In words.** {explanation.question}\n"
                  f"*({explanation.points:g} points, graded by your teacher)*", locked=True),
        _markdown("explanation", f"### BEGIN SOLUTION\n{explanation.model_answer}\n"
                  "### END SOLUTION", solution=True, grade=True, points=explanation.points),
    ]
    notebook = nbformat.v4.new_notebook(cells=cells)
    notebook.metadata = {
        "kernelspec": {"display_name": "Python 3 (ipykernel)", "language": "python",
                       "name": "python3"},
        "language_info": {"name": "python"},
    }
    return notebook


def path_of(sheet: Sheet) -> pathlib.Path:
    return SOURCE / sheet.name / f"{sheet.notebook}.ipynb"


def text_of(notebook: nbformat.NotebookNode) -> str:
    return json.dumps(notebook, indent=1, sort_keys=True, ensure_ascii=False) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true",
                        help="only check that the sheets in source/ are up to date")
    args = parser.parse_args(argv)
    stale = []
    for sheet in SHEETS:
        text, path = text_of(build(sheet)), path_of(sheet)
        if args.check:
            if not path.exists() or path.read_text(encoding="utf-8") != text:
                stale.append(path)
            continue
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(text, encoding="utf-8")
        print(f"wrote {path.relative_to(HERE.parent)}")
    for path in stale:
        print(f"out of date: {path} (run python -m assignments.make_sheets)", file=sys.stderr)
    return 1 if stale else 0


if __name__ == "__main__":
    sys.exit(main())
