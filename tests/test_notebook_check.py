"""The browser tests' stand-in for nbval (tests/browser/notebook_check.py)
fails what ``pytest --nbval-lax`` fails and passes what it passes: checked
against a committed lesson and copies of it with one thing changed."""

from __future__ import annotations

import copy
import pathlib

import nbformat
import pytest

from tests.browser.notebook_check import cell_options, lax_failures

LESSON = pathlib.Path(__file__).resolve().parent.parent / "lessons" / "05_bspline.ipynb"


@pytest.fixture(scope="module")
def committed():
    return nbformat.read(LESSON, as_version=4)


def _code(notebook):
    return [cell for cell in notebook.cells if cell.cell_type == "code"]


def _first(notebook, check: bool):
    """Number and cell of the first code cell whose output nbval checks (and
    that prints), or of the first it does not check."""
    for number, cell in enumerate(_code(notebook)):
        prints = any(o.get("name") == "stdout" for o in cell.outputs)
        if bool(cell_options(cell)["check"]) == check and (prints or not check):
            return number, cell
    raise AssertionError(f"{LESSON.name} has no such cell")


def test_the_committed_run_passes(committed):
    assert lax_failures(committed, copy.deepcopy(committed)) == []


def test_a_checked_cell_that_prints_otherwise_fails(committed):
    executed = copy.deepcopy(committed)
    number, cell = _first(executed, check=True)
    stream = next(o for o in cell.outputs if o.get("name") == "stdout")
    stream.text = stream.text.replace("0", "1", 1) if "0" in stream.text else stream.text + "x"
    failures = lax_failures(committed, executed)
    assert len(failures) == 1 and failures[0].startswith(f"Cell {number}: outputs differ")


def test_an_unchecked_cell_may_print_otherwise(committed):
    executed = copy.deepcopy(committed)
    _, cell = _first(executed, check=False)
    cell.outputs.append(nbformat.v4.new_output("stream", name="stdout", text="other\n"))
    assert lax_failures(committed, executed) == []


def test_streams_split_differently_and_new_pictures_pass(committed):
    executed = copy.deepcopy(committed)
    _, cell = _first(executed, check=True)
    index, stream = next((i, o) for i, o in enumerate(cell.outputs) if o.get("name") == "stdout")
    half = len(stream.text) // 2
    second = nbformat.v4.new_output("stream", name="stdout", text=stream.text[half:])
    stream.text = stream.text[:half]
    cell.outputs.insert(index + 1, second)
    for any_cell in _code(executed):
        for output in any_cell.outputs:
            if "image/png" in output.get("data", {}):
                output.data["image/png"] = "iVBORw0KGgo="  # another picture: not compared
            output.get("metadata", {})["changed"] = True
        any_cell.execution_count = (any_cell.execution_count or 0) + 100
    assert lax_failures(committed, executed) == []


def test_an_error_fails_its_cell_checked_or_not(committed):
    executed = copy.deepcopy(committed)
    number, cell = _first(executed, check=False)
    cell.outputs.append(nbformat.v4.new_output("error", ename="ValueError", evalue="bad points",
                                               traceback=[]))
    assert lax_failures(committed, executed) == [f"Cell {number}: ValueError: bad points"]


def test_markers_skip_and_raises_exception_are_honoured(committed):
    reference, executed = copy.deepcopy(committed), copy.deepcopy(committed)
    number, cell = _first(executed, check=True)
    cell.outputs = [nbformat.v4.new_output("error", ename="RuntimeError", evalue="x",
                                           traceback=[])]
    _code(reference)[number].source += "\n# NBVAL_SKIP"
    assert lax_failures(reference, executed) == []
    _code(reference)[number].source = "# NBVAL_RAISES_EXCEPTION\n" + _code(committed)[number].source
    _code(reference)[number].outputs = copy.deepcopy(cell.outputs)
    assert lax_failures(reference, executed) == []


def test_a_run_with_other_cells_fails(committed):
    executed = copy.deepcopy(committed)
    executed.cells.append(nbformat.v4.new_code_cell("1 + 1"))
    assert lax_failures(committed, executed) == [
        f"{len(_code(executed))} code cells ran, the notebook has {len(_code(committed))}"]
