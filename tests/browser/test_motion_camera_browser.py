"""MotionCurveEditor and CameraPath on the live layer, in JupyterLab and
headless Chromium.

MotionCurveEditor: a key dragged with the mouse (the page moves it, the
kernel sends the motion curve, the speed and the path samples after each
move), the ``time`` slider; CameraPath: the ``time`` slider (the kernel
sends the camera's 3-D points, the page projects them), the interpolation
menu (a new background) and a drag on the 3-D axes that turns the view.
After each, the page must show exactly the kernel's state
(``live.kernel_picture``: the picture pixel for pixel, every layer as data).
Measured while a slider moves continuously (60 Hz for 2 s) and during a
key drag: visible updates a second, written to
``screenshots/live_motion_camera.json`` (field ``updates_per_second``).
No rate is held to a number: a kernel-driven rate measures the host's
kernel as much as the design. Asserted is what separates a broken design
from a slow host: the kernel's updates arrive while the slider or the key
moves (not only when it stops), the camera's time costs no picture, and
during a key drag the page moves the key itself, showing more updates than
the kernel sends.
"""

from __future__ import annotations

import json
import os

import pytest

from . import jlab, live, rates
from .conftest import MEASUREMENTS, new_page

CELLS = [
    "from splinekit.widgets import CameraPath, MotionCurveEditor",
    "motion = MotionCurveEditor()\nmotion.widget",
    "camera = CameraPath()\ncamera.widget",
]
CELL = {"motion": 1, "camera": 2}

#: Kernel updates that must arrive during a 2-second move (a design that
#: answers only when the move stops shows one).
FOLLOWED = 3
#: During a key drag: the page's updates over the kernel's (the page moves
#: the key itself on every move; a design that waited for the kernel: 1).
OWN_DRAWING_FLOOR = 1.5

RESULTS: dict[str, dict] = {}


@pytest.fixture(scope="module")
def notebook(browser, lab, screenshots):
    jlab.write_notebook(lab.root / "browser_motion_camera.ipynb", CELLS)
    context, page = new_page(browser)
    try:
        live.open_and_run(page, lab, "browser_motion_camera.ipynb")
        yield page
        results = {"load_average": [round(v, 2) for v in os.getloadavg()], **RESULTS}
        (screenshots / "live_motion_camera.json").write_text(json.dumps(results, indent=1))
        assert not page.errors, page.errors
    finally:
        jlab.shutdown_kernel(page)
        context.close()


def _output(page, name: str):
    return jlab.cell(page, CELL[name]).locator(".jp-Cell-outputWrapper")


def _figure(page, name: str):
    return jlab.figures(_output(page, name)).first


def _record(key: str, numbers: dict) -> None:
    RESULTS[key] = numbers
    MEASUREMENTS[key] = json.dumps(numbers)


def _slide(page, name: str, label: str) -> dict:
    """Sweep slider ``label`` for 2 s; then the page must show the kernel's state."""
    figure = _figure(page, name)
    live.settle(page, figure, name, "the previous action", strict=False)
    control = jlab.slider(_output(page, name), label)
    numbers = rates.slider_drag_rate(page, figure, control)
    live.settle(page, figure, name, f"sweeping the slider {label!r}", timeout=15)
    numbers["message"] = jlab.kernel_value(page, "", f"{name}.message")
    return numbers


# -- MotionCurveEditor ----------------------------------------------------------------------


def test_motion_editor_drag_slider_and_checkbox(notebook):
    output = _output(notebook, "motion")
    dragged = live.check_drag(notebook, output, "motion")
    slid = live.check_slider(notebook, output, "motion", "time")
    figure = _figure(notebook, "motion")
    before = live.settle(notebook, figure, "motion", "the slider")
    ease = jlab.checkbox(output, "ease in/out at the ends")
    assert ease.is_checked()
    jlab.kernel_value(notebook, "", "_browser_listen(motion)")
    ease.click()  # off
    after = live.settle(notebook, figure, "motion", "the ease checkbox")
    assert after != before
    assert jlab.kernel_value(notebook, "", "motion.state['ease_ends']") is False
    # the click set the synced values: the checkbox off, the other one as it was
    values = live.page_set(notebook, "motion", "values",
                           lambda values: values is not None and "ease_ends" in values)
    assert values is not None and values.get("ease_ends") is False, values
    assert values.get("keep_monotone") is True, values
    MEASUREMENTS["motion editor drag, slider"] = json.dumps([dragged, slid])
    assert not jlab.widget_messages(output)


def test_motion_editor_key_drag_rate(notebook):
    """Key 0 dragged around a circle for 2 s: the page moves the key on
    every move, the motion curve comes from the kernel (two moves at a time)."""
    figure = _figure(notebook, "motion")
    live.settle(notebook, figure, "motion", "the previous action", strict=False)
    geo = live.geometry(notebook, "motion")
    box = jlab.event_canvas(figure).bounding_box()
    start = live._to_css(geo, box, geo["targets"][0]["pixels"][0])
    numbers = rates.drag_rate(notebook, figure, start)
    live.settle(notebook, figure, "motion", "a key drag", timeout=15)
    numbers["message"] = jlab.kernel_value(notebook, "", "motion.message")
    numbers["own_drawing"] = round(
        numbers["updates_per_second"] / max(numbers["kernel_updates_per_second"], 1e-9), 2)
    _record("MotionCurveEditor key drag", numbers)
    assert numbers["message"] == ""
    assert numbers["page_messages_during_drag"] >= 3  # the moves went to the kernel
    assert numbers["kernel_updates"] >= FOLLOWED, numbers  # and its curve came back meanwhile
    assert numbers["own_drawing"] >= OWN_DRAWING_FLOOR, numbers


def test_motion_editor_time_slider_rate(notebook):
    numbers = _slide(notebook, "motion", "time")
    _record("MotionCurveEditor time slider", numbers)
    assert numbers["message"] == ""
    assert numbers["kernel_updates"] >= FOLLOWED, numbers


# -- CameraPath ------------------------------------------------------------------------------


def test_camera_path_slider_and_menu(notebook):
    output = _output(notebook, "camera")
    slid = live.check_slider(notebook, output, "camera", "time")
    chosen = live.check_dropdown(notebook, output, "camera")
    MEASUREMENTS["camera path slider, menu"] = json.dumps([slid, chosen], ensure_ascii=False)
    assert not jlab.widget_messages(output)


def test_camera_path_time_slider_costs_no_picture(notebook):
    figure = _figure(notebook, "camera")
    live.settle(notebook, figure, "camera", "the previous action", strict=False)
    pictures = jlab.kernel_value(notebook, "", "camera.page.image_version")
    numbers = _slide(notebook, "camera", "time")
    numbers["pictures_sent"] = jlab.kernel_value(
        notebook, "", "camera.page.image_version") - pictures
    _record("CameraPath time slider", numbers)
    assert numbers["message"] == ""
    assert numbers["pictures_sent"] == 0  # the time moved, the view did not
    assert numbers["kernel_updates"] >= FOLLOWED, numbers


def test_camera_path_turning_the_view(notebook):
    """A drag on the 3-D axes turns the view: a new background, and the
    page projects the camera's points with its new projection."""
    figure = _figure(notebook, "camera")
    before = live.settle(notebook, figure, "camera", "the previous action", strict=False)
    azim = jlab.kernel_value(notebook, "", "float(camera.ax.azim)")
    geo = live.geometry(notebook, "camera")
    box = jlab.event_canvas(figure).bounding_box()
    x0, x1, y0, y1 = jlab.kernel_value(
        notebook, "", "[float(v) for v in camera.ax.bbox.extents[[0, 2, 1, 3]]]")
    middle = ((x0 + x1) / 2, (y0 + y1) / 2)
    start = live._to_css(geo, box, middle)
    jlab.drag(notebook, figure, start, (start[0] + 80, start[1] + 20))
    after = live.settle(notebook, figure, "camera", "turning the view", timeout=15)
    assert after != before
    assert jlab.kernel_value(notebook, "", "float(camera.ax.azim)") != azim
    assert jlab.kernel_value(notebook, "", "camera.message") == ""
