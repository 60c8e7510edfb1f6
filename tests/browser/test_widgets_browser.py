"""The live figures in the browser: drag with the mouse, slide, choose.

Two sources of widgets:

- every cell of a lesson that ends with ``name.widget`` (found in the
  notebooks at collection time; the lesson page is the one test_lessons ran,
  see ``Lessons`` in conftest), and
- a small notebook written at test time that shows the default
  ``CurveEditor()`` and ``BlendingExplorer()``: the same checks independent
  of the lessons, and the measured drag (canvas updates per second).

Each check asserts that the picture changed *and* that the widget reports
the change (its state in the kernel; the x/y readouts of the CurveEditor in
the page), see ``live.py``.
"""

from __future__ import annotations

import json
import pathlib

import pytest

from . import jlab, live
from .conftest import LESSONS, MEASUREMENTS, new_page

DISPLAYS = [
    (path.name, display)
    for path in sorted(LESSONS.glob("[0-9][0-9]_*.ipynb"))
    for display in jlab.widget_displays(path)
]
CASES = [
    pytest.param(lesson, display, id=f"{pathlib.Path(lesson).stem}-{display.name}",
                 marks=pytest.mark.lesson(lesson))
    for lesson, display in DISPLAYS
]
ACTIONS = {"drag": live.check_drag, "slider": live.check_slider,
           "dropdown": live.check_dropdown}


def _lesson_output(lessons, lesson: str, display: jlab.Display):
    run = lessons.get(lesson)
    run.touched = True
    page = run.page
    assert not run.errors, f"{lesson} shows errors: {run.errors}"
    if not getattr(run, "probed", False):
        live.install_probe(page)
        run.probed = True
    output = jlab.cell(page, display.cell).locator(".jp-Cell-outputWrapper")
    return page, output


def _screenshot(output, path: pathlib.Path) -> None:
    """The widget's output; only its figure when the output is taller than
    the window (a screenshot cannot show more than one window of a panel)."""
    box = output.bounding_box()
    viewport = output.page.viewport_size
    target = output if box["height"] < viewport["height"] - 150 else jlab.figures(output).first
    target.scroll_into_view_if_needed()
    target.screenshot(path=str(path))


@pytest.fixture(scope="module", autouse=True)
def _differences(screenshots):
    live.DIFFERENCES = screenshots
    yield
    live.DIFFERENCES = None


@pytest.mark.parametrize("action", list(ACTIONS))
@pytest.mark.parametrize(("lesson", "display"), CASES)
def test_lesson_widget(lesson, display, action, lessons, screenshots):
    page, output = _lesson_output(lessons, lesson, display)
    try:
        seen = ACTIONS[action](page, output, display.name)
    finally:  # what the widget looks like now (also when the check failed)
        _screenshot(output, screenshots / f"widget_{pathlib.Path(lesson).stem}_"
                    f"{display.name}_{action}.png")
    MEASUREMENTS[f"{pathlib.Path(lesson).stem} {display.name} {action}"] = json.dumps(
        seen, ensure_ascii=False)
    assert not jlab.widget_messages(output)
    assert not jlab.cell_errors(page)


# -- a notebook of its own -----------------------------------------------------------
PROBE_CELLS = [
    "%matplotlib widget\nfrom splinekit.widgets import BlendingExplorer, CurveEditor",
    "editor = CurveEditor()\neditor.widget",
    "explorer = BlendingExplorer()\nexplorer.widget",
]
PROBE_WIDGETS = {"editor": 1, "explorer": 2}


@pytest.fixture(scope="module")
def probe(browser, lab):
    jlab.write_notebook(lab.root / "browser_widgets.ipynb", PROBE_CELLS)
    context, page = new_page(browser)
    try:
        jlab.open_notebook(page, lab, "browser_widgets.ipynb")
        jlab.run_all(page)
        errors = jlab.cell_errors(page)
        assert not errors, errors
        live.install_probe(page)
        yield page
    finally:
        jlab.shutdown_kernel(page)
        context.close()


@pytest.mark.parametrize("action", list(ACTIONS))
@pytest.mark.parametrize("name", list(PROBE_WIDGETS))
def test_default_widget(probe, name, action):
    output = jlab.cell(probe, PROBE_WIDGETS[name]).locator(".jp-Cell-outputWrapper")
    seen = ACTIONS[action](probe, output, name)
    MEASUREMENTS[f"default {name} {action}"] = json.dumps(seen, ensure_ascii=False)
    assert not jlab.widget_messages(output)


@pytest.mark.parametrize("source", ["mouse", "events"])
def test_drag_updates_per_second(probe, source, screenshots):
    """Canvas updates the browser shows during a 2 s drag on CurveEditor
    (target: 30 per second), with Playwright's mouse and with mouse events
    dispatched in the page once per animation frame. The number is
    reported; the floor (3 updates during the drag) only catches a drag
    that does not update the picture while it moves. Then: the point must end where the
    mouse released it, and the browser must show the kernel's last frame."""
    output = jlab.cell(probe, PROBE_WIDGETS["editor"]).locator(".jp-Cell-outputWrapper")
    figure = jlab.figures(output).first
    numbers = live.count_updates(probe, figure, name="editor", duration=2.0, source=source)
    MEASUREMENTS[f"CurveEditor 2 s drag ({source})"] = json.dumps(numbers)
    (screenshots / f"drag_rate_{source}.json").write_text(json.dumps(numbers, indent=1))
    _screenshot(output, screenshots / f"widget_default_editor_after_{source}_drag.png")
    assert numbers["browser_updates"] >= 3, f"the picture did not follow the drag: {numbers}"
    assert numbers["release_miss_px"] < 2.5, (
        f"the point ended {numbers['release_miss_px']} px from where the mouse released it")
    assert numbers["foreign_control_changes"] == 0, (
        f"{numbers['foreign_control_changes']} control values came back from the page "
        "during the drag (the widget did not set them)")
    assert numbers["browser_shows_kernel_frame"], (
        f"after the drag the browser does not show the kernel's last frame: "
        f"{numbers['difference']}")


def test_frames_per_second_the_page_takes(probe, screenshots):
    """The page's share of a drag, measured alone: the kernel moves a point
    of CurveEditor every 5 ms for 2 s (no mouse events), frames go out as
    fast as the page answers them. The paints per second are reported (what
    the page can show at most, whatever the mouse does); the browser must
    end showing the kernel's last frame."""
    output = jlab.cell(probe, PROBE_WIDGETS["editor"]).locator(".jp-Cell-outputWrapper")
    figure = jlab.figures(output).first
    numbers = live.count_kernel_frames(probe, figure, name="editor", duration=2.0)
    MEASUREMENTS["CurveEditor 2 s of kernel-driven frames"] = json.dumps(numbers)
    (screenshots / "frames_without_mouse.json").write_text(json.dumps(numbers, indent=1))
    assert numbers["browser_updates"] >= 3, f"the page showed no frames: {numbers}"
    assert numbers["browser_shows_kernel_frame"], (
        f"afterwards the browser does not show the kernel's last frame: "
        f"{numbers['difference']}")
