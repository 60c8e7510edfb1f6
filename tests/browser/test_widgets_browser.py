"""The live figures in the browser: drag with the mouse, slide, choose.

Two sources of widgets:

- every cell of a lesson run in the browser (``BROWSER_LESSONS``,
  tests/helpers/lessons.py: every English lesson, and the German lessons
  that show every class of figure the German edition shows) that ends with
  ``name.widget`` (found in the notebooks at collection time; the lesson
  page is the one test_lessons ran, see ``Lessons`` in conftest), and
- a small notebook written at test time that shows the default
  ``CurveEditor()`` and ``BlendingExplorer()``: the same checks independent
  of the lessons, and the updates a second the page takes from the kernel
  (the measured drags: test_live_layer.py).

Each check asserts that the picture changed *and* that the widget reports
the change (its state in the kernel; the x/y readouts of the CurveEditor in
the page), see ``live.py``.
"""

from __future__ import annotations

import json
import pathlib

import pytest

from . import jlab, live, rates
from .conftest import BROWSER_LESSONS, LESSONS, MEASUREMENTS, lesson_stem, new_page

DISPLAYS = [
    (name, display)
    for name in BROWSER_LESSONS
    for display in jlab.widget_displays(LESSONS / name)
]
CASES = [
    pytest.param(lesson, display, id=f"{lesson.removesuffix('.ipynb')}-{display.name}",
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
        _screenshot(output, screenshots / f"widget_{lesson_stem(lesson)}_"
                    f"{display.name}_{action}.png")
    MEASUREMENTS[f"{lesson_stem(lesson)} {display.name} {action}"] = json.dumps(
        seen, ensure_ascii=False)
    assert not jlab.widget_messages(output)
    assert not jlab.cell_errors(page)


# -- a notebook of its own -----------------------------------------------------------
PROBE_CELLS = [
    "%matplotlib inline\nfrom splinekit.widgets import BlendingExplorer, CurveEditor",
    "editor = CurveEditor()\neditor.widget",
    "explorer = BlendingExplorer()\nexplorer.widget",
]
PROBE_WIDGETS = {"editor": 1, "explorer": 2}


@pytest.fixture(scope="module")
def probe(browser, lab):
    jlab.write_notebook(lab.root / "browser_widgets.ipynb", PROBE_CELLS)
    context, page = new_page(browser)
    try:
        live.open_and_run(page, lab, "browser_widgets.ipynb")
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


_KERNEL_MOVES = """
import asyncio as _browser_asyncio, numpy as _browser_np, time as _browser_t
_browser_anim = {"moves": 0, "stop": _browser_t.perf_counter() + %(seconds)r}
_browser_anim_start = %(name)s.state["points"][%(index)d].copy()
def _browser_tick():
    if _browser_t.perf_counter() > _browser_anim["stop"]:
        %(name)s.move_point(%(index)d, _browser_anim_start)
        return
    _browser_anim["moves"] += 1
    angle = _browser_anim["moves"] / 10
    %(name)s.move_point(%(index)d, _browser_anim_start
                        + %(radius)r * _browser_np.array([_browser_np.sin(angle),
                                                          1 - _browser_np.cos(angle)]),
                        preview=True)
    _browser_asyncio.get_running_loop().call_later(0.005, _browser_tick)
_browser_asyncio.get_running_loop().call_later(0, _browser_tick)
"""


def test_kernel_driven_updates_the_page_takes(probe, screenshots):
    """The page's share of kernel-driven updates, measured alone: the kernel
    moves a point of CurveEditor every 5 ms for 2 s (no mouse), each move a
    new frame of points for the page, which redraws its layers. The visible
    updates per second are reported; the page must end showing the
    kernel's state."""
    output = jlab.cell(probe, PROBE_WIDGETS["editor"]).locator(".jp-Cell-outputWrapper")
    figure = jlab.figures(output).first
    live.settle(probe, figure, "editor", "the previous action", strict=False)
    figure.evaluate(rates.HOOKS)
    index = len(live.geometry(probe, "editor")["targets"][0]["points"]) // 2
    started = figure.evaluate("(root) => root.__rate.start()")
    jlab.kernel_value(probe, _KERNEL_MOVES % {"name": "editor", "index": index,
                                              "seconds": 2.0, "radius": 0.5}, "1")
    probe.wait_for_timeout(2300)
    seen = figure.evaluate("(root) => root.__rate.stop()")
    moves = jlab.kernel_value(probe, "", "_browser_anim['moves']")
    shown, _ = live.kernel_picture(probe, figure, "editor", timeout=15)
    frames = [t for t in seen["frames"] if t >= started]
    seconds = (frames[-1] - frames[0]) / 1000.0 if len(frames) > 1 else 0.0
    numbers = {"state_changes": moves, "browser_updates": len(frames),
               "updates_per_second": round(len(frames) / seconds, 1) if seconds else 0.0,
               "page_shows_kernel_state": shown,
               "difference": "" if shown else live.live_difference(probe, figure, "editor")}
    MEASUREMENTS["CurveEditor 2 s of kernel-driven updates"] = json.dumps(numbers)
    (screenshots / "frames_without_mouse.json").write_text(json.dumps(numbers, indent=1))
    assert numbers["browser_updates"] >= 3, f"the page showed no updates: {numbers}"
    assert shown, f"afterwards the page does not show the kernel's state: {numbers['difference']}"
