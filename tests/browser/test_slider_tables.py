"""Every slider of the six widgets, swept in JupyterLab (headless Chromium):
the page answers a slider from the tables the kernel made in its idle time
(splinekit/widgets/slider_tables.py), at the screen's rate.

For each slider: the pointer comes to it (the page asks for its table), the
table arrives, the thumb is dragged with the mouse at 60 Hz for 2 s, to the
right end and back. Measured: the frames in which the figure changed, a
second (``updates_per_second``, written to
``screenshots/slider_tables.json``), against an empty page's rate in the same
browser at the same time (a busy host slows both: the ratio is asserted, see
``rates.against_baseline``). After each sweep the page must show exactly
the kernel's state (``live.settle``: the picture pixel for pixel and every
layer as data) and the tables must never have disagreed with the kernel.

Sliders without a table (a coordinate of the selected point, which the page
moves as a drag; a slider with more stops than the tables take) are swept
too and their rates recorded; they are held to the kernel's path (its
updates arrive while the slider moves).
"""

from __future__ import annotations

import json
import os

import pytest

from . import jlab, live, rates
from .conftest import MEASUREMENTS, new_page

FIGURES = {
    "curve": "CurveEditor", "blend": "BlendingExplorer", "arc": "ArcLengthExplorer",
    "sampling": "SamplingComparison", "motion": "MotionCurveEditor", "camera": "CameraPath",
}
CELLS = ["from splinekit.widgets import " + ", ".join(FIGURES.values())] + [
    f"{name} = {cls}()\n{name}.widget" for name, cls in FIGURES.items()]
CELL = {name: k + 1 for k, name in enumerate(FIGURES)}

#: Every slider of the six widgets: (figure, control name, label).
SLIDERS = [
    ("curve", "t", "t"), ("curve", "selected", "point"), ("curve", "x", "x"), ("curve", "y", "y"),
    ("blend", "t", "t"), ("arc", "s", "distance s"), ("arc", "steps", "steps per segment"),
    ("sampling", "n", "samples n"), ("sampling", "time", "time"), ("motion", "time", "time"),
    ("camera", "time", "time"),
]
#: Sliders that move a coordinate of the selected point: the page moves the
#: point as in a drag (the curve is W @ P), the kernel's answers follow.
COORDINATES = {("curve", "x"), ("curve", "y")}
#: A slider answered in the page: at least this share of an empty page's
#: frames a second in the best of three rounds (the target, about 50 of 59,
#: is 0.85). Measured at load 2-3: 0.64-0.94; at load 4-5 (a second test
#: run beside it) CurveEditor's t reached 0.35-0.45, the other sliders
#: 0.6-1.0. A kernel's answers reach about 0.4 as well, so what tells the
#: designs apart is asserted below: the moves answered in the page, none
#: sent to the kernel. The floor is the drag tests' at DPR 2.
FLOOR = 0.42
#: A slider with fewer values than this on the sweep's way cannot change the
#: figure in every frame; it must show each of its values at once instead.
FEW_VALUES = 120
#: ... so that at least this share of its moves shows (a frame may show two).
SHOWN_MOVES = 0.8
#: Seconds the kernel may take to make a table (in its idle time).
TABLE_WAIT = 60

RESULTS: dict[str, dict] = {}


@pytest.fixture(scope="module")
def notebook(browser, lab, screenshots):
    jlab.write_notebook(lab.root / "browser_slider_tables.ipynb", CELLS)
    context, page = new_page(browser)
    try:
        live.open_and_run(page, lab, "browser_slider_tables.ipynb")
        page.context_for_rates = context
        yield page
        results = {"load_average": [round(v, 2) for v in os.getloadavg()], **RESULTS}
        (screenshots / "slider_tables.json").write_text(json.dumps(results, indent=1))
        assert not page.errors, page.errors
    finally:
        jlab.shutdown_kernel(page)
        context.close()


def _output(page, name: str):
    return jlab.cell(page, CELL[name]).locator(".jp-Cell-outputWrapper")


def _answering(figure) -> dict:
    return figure.evaluate("(root) => root.__splinekit.answering()")


def _wait_for_table(page, figure, control, name: str, figure_name: str) -> dict:
    """The pointer on the slider (the page asks for its table); the kernel's
    tables for the figure as it is now made and arrived (a student who
    pauses between two moves)."""
    thumb = jlab.thumb(control)
    page.mouse.move(thumb["x"], thumb["y"] - 30)
    page.mouse.move(thumb["x"], thumb["y"])
    answering = {}
    for _ in range(TABLE_WAIT * 5):
        answering = _answering(figure)
        if name in answering["sliders"] or name in answering["coordinates"]:
            tables = f"{figure_name}.slider_tables"
            made = jlab.kernel_value(page, "", f"[{tables}.pending, {tables}.sent]")
            if not made[0] and answering["tables"] >= made[1]:
                return answering
        page.wait_for_timeout(200)
    raise AssertionError(f"no table for slider {name!r} after {TABLE_WAIT} s: {answering}")


def _sweep(page, name: str, control_name: str, label: str) -> dict:
    figure = jlab.figures(_output(page, name)).first
    control = jlab.slider(_output(page, name), label)
    live.settle(page, figure, name, "the previous action", strict=False)
    _wait_for_table(page, figure, control, control_name, name)
    thumb = jlab.thumb(control)
    step = float(thumb["step"] or 1)
    before = _answering(figure)
    numbers = rates.slider_drag_rate(page, figure, control)
    live.settle(page, figure, name, f"sweeping the slider {label!r}", timeout=15)
    after = _answering(figure)
    numbers["answered_in_page"] = after["answered"] - before["answered"]
    numbers["mismatches"] = after["mismatches"] - before["mismatches"]
    numbers["differing"] = after["differing"]
    numbers["message"] = jlab.kernel_value(page, "", f"{name}.message")
    # to the right end and back: how many values the sweep can pass
    numbers["values_on_the_way"] = int(round(2 * (thumb["max"] - thumb["value"]) / step))
    return numbers


@pytest.mark.parametrize("name, control_name, label", SLIDERS,
                         ids=[f"{FIGURES[n]}-{c}" for n, c, _ in SLIDERS])
def test_every_slider_moves_the_figure_at_the_screens_rate(notebook, name, control_name, label):
    sweeps = [_sweep(notebook, name, control_name, label)]  # the first round's
    few = sweeps[0]["values_on_the_way"] < FEW_VALUES
    best, tried = rates.against_baseline(
        notebook.context_for_rates,
        lambda: sweeps.pop() if sweeps else _sweep(notebook, name, control_name, label),
        0.0 if few else FLOOR, rounds=1 if few else 3)
    key = f"{FIGURES[name]} {control_name}"
    RESULTS[key] = best
    MEASUREMENTS[f"slider table: {key}"] = json.dumps(
        {k: best[k] for k in ("updates_per_second", "ratio", "answered_in_page", "mismatches",
                               "values_on_the_way")})
    for numbers in tried:
        assert numbers["message"] == "", numbers
        assert numbers["mismatches"] == 0, (numbers["differing"], numbers)  # never another state
        if (name, control_name) in COORDINATES:
            continue  # the kernel answers, the page moved the point meanwhile
        assert numbers["answered_in_page"] > 0, numbers
        # the moves stayed in the page (the release goes to the kernel as `values`)
        assert numbers["answered_in_page"] >= 0.8 * numbers["page_messages"], numbers
    if few:  # each value the slider passed showed at once
        assert best["browser_updates"] >= SHOWN_MOVES * best["page_messages"], best
    assert best["floor_met"], best
