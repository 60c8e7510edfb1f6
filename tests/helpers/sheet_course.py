"""A throw-away nbgrader course directory with the graded sheets, and the
answers a student writes into a released sheet.

Used by tests/test_assignments.py (every solution scores full marks) and the
classroom test of the whole grading cycle on the hub.
"""

from __future__ import annotations

import os
import pathlib
import shutil
import sys

import nbformat

ROOT = pathlib.Path(__file__).resolve().parents[2]
ASSIGNMENTS = ROOT / "assignments"

_MARKERS = ("### BEGIN SOLUTION", "### END SOLUTION")


def new_course(folder: pathlib.Path) -> pathlib.Path:
    """A course directory with the sheets' sources and nbgrader_config.py."""
    folder.mkdir(parents=True, exist_ok=True)
    shutil.copy(ASSIGNMENTS / "nbgrader_config.py", folder / "nbgrader_config.py")
    shutil.copytree(ASSIGNMENTS / "source", folder / "source")
    return folder


def api(course: pathlib.Path):
    """nbgrader's Python API on ``course``, configured by its nbgrader_config.py
    as the command line would be (nbgrader runs ``alembic`` by name: the venv's
    bin folder goes on PATH)."""
    from nbgrader.apps import NbGraderAPI
    from traitlets.config.loader import PyFileConfigLoader

    bin_dir = str(pathlib.Path(sys.executable).parent)
    if bin_dir not in os.environ.get("PATH", "").split(os.pathsep):
        os.environ["PATH"] = bin_dir + os.pathsep + os.environ.get("PATH", "")
    config = PyFileConfigLoader(str(course / "nbgrader_config.py")).load_config()
    config.CourseDirectory.root = str(course)
    config.Exchange.root = str(course / "exchange")
    return NbGraderAPI(config=config)


def solution_cells(source: nbformat.NotebookNode) -> dict[str, str]:
    """The teacher's answers of a source notebook, by cell id, markers removed."""
    return {
        cell.id: "\n".join(line for line in cell.source.splitlines()
                           if line.strip() not in _MARKERS)
        for cell in source.cells
        if cell.metadata.get("nbgrader", {}).get("solution")
    }


def answer(released: nbformat.NotebookNode, cells: dict[str, str]) -> nbformat.NotebookNode:
    """A copy of a released notebook with ``cells`` (id -> source) written in,
    as a student types them; every id must be a cell of the sheet."""
    done = nbformat.from_dict(released)
    by_id = {cell.id: cell for cell in done.cells}
    unknown = set(cells) - set(by_id)
    if unknown:
        raise KeyError(f"no such cells: {sorted(unknown)}")
    for cell_id, text in cells.items():
        by_id[cell_id].source = text
    return done


def points(course: pathlib.Path, assignment: str, notebook: str, student: str) -> dict[str, float]:
    """The gradebook's points per graded cell of one submission (None: not graded yet)."""
    from nbgrader.api import Gradebook

    with Gradebook(f"sqlite:///{course / 'gradebook.db'}") as gradebook:
        submission = gradebook.find_submission_notebook(notebook, assignment, student)
        return {grade.name: None if grade.needs_manual_grade else grade.score
                for grade in submission.grades}
