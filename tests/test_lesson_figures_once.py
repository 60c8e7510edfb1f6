"""Each figure of a lesson is pictured once where no widget runs (GitHub,
nbviewer, the course site): a live figure's cell output carries its own
still picture, so no static picture of the same figure may stand above it.

Two checks on the committed, executed lessons:

- structure: between a live figure and the heading above it, a static
  picture is allowed only when it is that kind of widget's own figure in
  another state (``static(preview.figure)``, e.g. after one drag done in
  code); a figure redrawn by hand beside a live figure is the copy this
  test exists to catch;
- pixels: no static picture of a lesson equals a live figure's picture
  (compared after cropping the white border, a small blur against
  sub-pixel shifts, and the best of a few pixel offsets).
"""

from __future__ import annotations

import base64
import io
import pathlib
import re

import nbformat
import numpy as np
import pytest
from PIL import Image, ImageFilter

#: both editions: the English lessons and the German ones (lessons/de/, the same code)
_ROOT = pathlib.Path(__file__).parent.parent / "lessons"
LESSONS = (sorted(_ROOT.glob("[0-9][0-9]_*.ipynb"))
           + sorted((_ROOT / "de").glob("[0-9][0-9]_*.ipynb")))


def _id(path: pathlib.Path) -> str:
    return path.stem if path.parent == _ROOT else f"{path.parent.name}-{path.stem}"


WIDGET = "application/vnd.jupyter.widget-view+json"
HEADING = re.compile(r"^#{1,6} ", re.MULTILINE)
OWN_FIGURE = re.compile(r"\bstatic\(\s*\w+\.figure\s*\)")

#: Two pictures are the same figure when less than this fraction of their
#: area differs. Measured: a widget's picture and ``static(widget.figure)``
#: in the same state differ in at most 0.04 % of the area; the lessons'
#: pictures of a widget in another state (one point dragged, another t)
#: differ in 1.2 % or more.
SAME = 0.002


def pictures(cell: nbformat.NotebookNode) -> list[bytes]:
    """The PNG images a code cell shows."""
    return [base64.b64decode(output["data"]["image/png"])
            for output in cell.get("outputs", []) if "image/png" in output.get("data", {})]


def is_live(cell: nbformat.NotebookNode) -> bool:
    return cell.cell_type == "code" and any(
        WIDGET in output.get("data", {}) for output in cell.get("outputs", []))


def _content(png: bytes) -> np.ndarray:
    """Greyscale, cropped to what is drawn, blurred a little."""
    image = Image.open(io.BytesIO(png)).convert("L")
    ink = np.asarray(image) < 250
    rows, columns = np.flatnonzero(ink.any(axis=1)), np.flatnonzero(ink.any(axis=0))
    image = image.crop((columns[0], rows[0], columns[-1] + 1, rows[-1] + 1))
    return np.asarray(image.filter(ImageFilter.GaussianBlur(2.0)), dtype=np.int16)


def difference(a: bytes, b: bytes, reach: int = 3) -> float:
    """Fraction of the area where two pictures differ visibly, at the best
    of a few pixel offsets; 1.0 when their drawn sizes differ by more."""
    first, second = _content(a), _content(b)
    if max(abs(s - t) for s, t in zip(first.shape, second.shape, strict=True)) > reach:
        return 1.0
    height = min(first.shape[0], second.shape[0]) - reach
    width = min(first.shape[1], second.shape[1]) - reach
    best = 1.0
    for dy in range(reach + 1):
        for dx in range(reach + 1):
            for one, other in ((first[dy:dy + height, dx:dx + width], second[:height, :width]),
                               (first[:height, :width], second[dy:dy + height, dx:dx + width])):
                best = min(best, float((np.abs(one - other) > 24).mean()))
    return best


def repeated_figures(notebook: nbformat.NotebookNode) -> list[str]:
    """What pictures a figure twice in ``notebook``; empty when nothing does."""
    cells = notebook.cells
    problems = []
    statics = [(i, png) for i, cell in enumerate(cells) if cell.cell_type == "code"
               and not is_live(cell) for png in pictures(cell)]
    for index, cell in enumerate(cells):
        if not is_live(cell):
            continue
        shown = pictures(cell)
        if len(shown) != 1:
            problems.append(f"cell {index}: a live figure carries {len(shown)} pictures, not 1")
            continue
        above = index - 1
        while above >= 0 and not is_live(cells[above]) and not (
                cells[above].cell_type == "markdown" and HEADING.search(cells[above].source)):
            if (cells[above].cell_type == "code" and pictures(cells[above])
                    and not OWN_FIGURE.search(cells[above].source)):
                problems.append(f"cell {above}: a static picture above the live figure of cell "
                                f"{index} in the same section; the live figure's own picture is "
                                "the one shown without a kernel")
            above -= 1
        for other, png in statics:
            if difference(shown[0], png) < SAME:
                problems.append(
                    f"cell {other}: the same picture as the live figure of cell {index}")
    return problems


@pytest.mark.parametrize("path", LESSONS, ids=[_id(p) for p in LESSONS])
def test_each_figure_is_pictured_once(path):
    notebook = nbformat.read(path, as_version=4)
    assert repeated_figures(notebook) == []


@pytest.mark.parametrize("path", LESSONS, ids=[_id(p) for p in LESSONS])
def test_each_lesson_opens_with_its_picture(path):
    """The picture before the first section heading stays (a static figure)."""
    cells = nbformat.read(path, as_version=4).cells
    first_section = next(i for i, c in enumerate(cells)
                         if c.cell_type == "markdown" and re.search(r"^## ", c.source, re.M))
    assert any(pictures(c) for c in cells[:first_section] if c.cell_type == "code")


def _lesson_01() -> nbformat.NotebookNode:
    return nbformat.read(next(p for p in LESSONS if p.name.startswith("01_")), as_version=4)


def test_the_check_finds_a_copy_of_a_live_figure():
    """The checks fail where they should: a static copy of a live figure's own
    picture, above it or anywhere in the lesson, and a figure drawn by hand
    right above a live figure."""
    notebook = _lesson_01()
    live = next(i for i, cell in enumerate(notebook.cells) if is_live(cell))
    (png,) = pictures(notebook.cells[live])
    copy = nbformat.v4.new_code_cell("static(editor.figure)", outputs=[nbformat.v4.new_output(
        "display_data", data={"image/png": base64.b64encode(png).decode(), "text/plain": ""})])
    notebook.cells.insert(live, copy)
    assert repeated_figures(notebook) == [
        f"cell {live}: the same picture as the live figure of cell {live + 1}"]
    notebook.cells.insert(live, nbformat.v4.new_markdown_cell("### Somewhere else"))
    assert repeated_figures(notebook) == [
        f"cell {live + 1}: the same picture as the live figure of cell {live + 2}"]

    notebook = _lesson_01()
    opening = next(c for c in notebook.cells if pictures(c))
    drawn = nbformat.v4.new_code_cell("static(fig)", outputs=opening.outputs)
    notebook.cells.insert(live, drawn)
    assert repeated_figures(notebook) == [
        f"cell {live}: a static picture above the live figure of cell {live + 1} in the same "
        "section; the live figure's own picture is the one shown without a kernel"]


def test_the_picture_difference_tells_states_apart():
    """Another state of the same widget is another picture; the same state,
    rendered once as the widget's picture and once by ``static``, is not."""
    from splinekit.widgets import CurveEditor

    def tight(figure) -> bytes:          # what splinekit.notebook.static renders
        buffer = io.BytesIO()
        figure.savefig(buffer, format="png", dpi=figure.dpi, bbox_inches="tight")
        return buffer.getvalue()

    editor = CurveEditor(kind="polynomial", overlays=("polygon", "readout"))
    assert difference(editor.to_png(), tight(editor.figure)) < SAME / 10
    dragged = CurveEditor(kind="polynomial", overlays=("polygon", "readout"))
    dragged.move_point(3, dragged.points[3] + [0.0, -1.5])
    assert difference(editor.to_png(), tight(dragged.figure)) > 5 * SAME
