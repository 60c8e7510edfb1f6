"""The lessons' figure states kept for the course site (docs/figures.py): made
again where what they are made from changed (the lesson's code, its folder's
language, splinekit), kept where it did not (a build after another, a lesson
whose text or outputs changed)."""

from __future__ import annotations

import json
import pathlib

import pytest

from docs import figures
from splinekit.language import MARKER


def _notebook(path: pathlib.Path, code: str, text: str = "A lesson.", output: str = "") -> None:
    cells = [{"cell_type": "markdown", "metadata": {}, "source": text},
             {"cell_type": "code", "metadata": {}, "execution_count": 1, "source": code,
              "outputs": [{"output_type": "stream", "name": "stdout", "text": output}]}]
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps({"cells": cells, "metadata": {}, "nbformat": 4,
                                "nbformat_minor": 5}), encoding="utf-8")


@pytest.fixture
def package(tmp_path) -> pathlib.Path:
    package = tmp_path / "pkg"
    (package / "widgets").mkdir(parents=True)
    (package / "__init__.py").write_text("x = 1\n")
    (package / "widgets" / "page.js").write_text("export default {};\n")
    return package


def test_the_key_follows_the_code_the_language_and_the_package(tmp_path, package):
    lesson = tmp_path / "lessons" / "05_lesson.ipynb"
    _notebook(lesson, "editor = CurveEditor()\neditor.widget")
    key = figures.state_key(lesson, package)
    assert key == figures.state_key(lesson, package)
    # text and outputs are not what the kernel runs
    _notebook(lesson, "editor = CurveEditor()\neditor.widget", text="Eine Lektion.", output="1\n")
    assert figures.state_key(lesson, package) == key
    _notebook(lesson, "editor = CurveEditor(kind='bezier')\neditor.widget")
    changed = figures.state_key(lesson, package)
    assert changed != key
    # the same code in a folder that speaks German
    german = tmp_path / "lessons" / "de" / "05_lesson.ipynb"
    _notebook(german, "editor = CurveEditor(kind='bezier')\neditor.widget")
    assert figures.state_key(german, package) == changed
    (german.parent / MARKER).write_text("de\n")
    assert figures.state_key(german, package) != changed
    # a file of the package changed, added, taken away
    (package / "widgets" / "page.js").write_text("export default { changed: true };\n")
    assert figures.state_key(lesson, package) not in (key, changed)
    again = figures.state_key(lesson, package)
    (package / "widgets" / "layers.py").write_text("")
    assert figures.state_key(lesson, package) != again
    (package / "widgets" / "layers.py").unlink()
    assert figures.state_key(lesson, package) == again


def test_kept_states_are_used_while_their_key_fits(tmp_path, package, monkeypatch):
    lesson = tmp_path / "lessons" / "05_lesson.ipynb"
    _notebook(lesson, "editor = CurveEditor()\neditor.widget")
    original = figures.state_key
    monkeypatch.setattr(figures, "state_key", lambda notebook: original(notebook, package))
    runs = []

    def execute(notebook_path, states):
        runs.append(notebook_path)
        states.parent.mkdir(parents=True, exist_ok=True)
        states.write_text(json.dumps([{"run": len(runs)}]))
        states.with_suffix(".key").write_text(figures.state_key(notebook_path) + "\n")

    monkeypatch.setattr(figures, "execute", execute)
    assert figures.states_of(lesson) == [{"run": 1}]
    assert figures.states_of(lesson) == [{"run": 1}]  # kept: made from the same
    assert len(runs) == 1
    _notebook(lesson, "editor = CurveEditor()\neditor.widget", output="printed\n")
    assert figures.states_of(lesson) == [{"run": 1}]
    _notebook(lesson, "editor = CurveEditor(t=0.5)\neditor.widget")
    assert figures.states_of(lesson) == [{"run": 2}]  # the code changed: made again
    figures.key_path(lesson).unlink()
    assert figures.states_of(lesson) == [{"run": 3}]  # states without a key: made again
    figures.key_path(lesson).write_text("something else\n")
    assert figures.states_of(lesson) == [{"run": 4}]
    assert len(runs) == 4
