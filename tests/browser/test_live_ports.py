"""BlendingExplorer, SamplingComparison and ArcLengthExplorer in the browser.

Each widget, in JupyterLab and headless Chromium: a drag of one of its
points and a slider moved with the keyboard, after which the page must show
exactly the kernel's state (``live.settle``: the picture pixel for pixel,
the points, the selection, every layer's visibility, vertices and style).
What the page draws is compared with what Agg draws for the same layers
(scatters and labels among them), at device pixel ratio 1 and 2: the ink of
the page's canvas of moving artists and of the kernel's layers must lie
within 2 device pixels of each other. Then the measurements, written to
``screenshots/live_ports.json`` (field ``updates_per_second``):

- a 2-second drag at 60 Hz of each widget's points (``rates.drag_rate``):
  what is linear in the points (curves, polygons, weighted dots, labels)
  the page draws itself on every move; what the kernel computes
  (arc-length samples, the table, the lookup) comes back two messages at a
  time;
- the kernel-driven updates: SamplingComparison's ``samples n`` and
  ArcLengthExplorer's ``distance s`` sliders moved for 2 s at 60 Hz, by the
  mouse (the range input's thumb dragged along the track and back) and by the keyboard
  (arrow key presses, as a held key); every update is computed by the
  kernel and drawn by the page. Target: >= 25 visible updates a second on
  a quiet machine, reported, not asserted: a kernel-driven rate measures
  the host's kernel as much as the design (on a busy host it fell to 5/s
  while an empty page still showed 36/s). What is asserted is what
  separates a broken design from a slow host: every round the figure
  followed the slider while it moved (kernel updates arrived during the
  move), with data and no picture per update, and ended in the kernel's
  state. A key held at
  60 Hz floods the page with input (each key down a task the browser runs
  before the kernel's messages, where the mouse's moves are merged per
  frame): some rounds starve the page's messages for a second or more
  (ArcLengthExplorer most, whose controls box re-flows with the table
  beside it), so the keyboard's floor is asserted on the best round only;
  every round is reported.
"""

from __future__ import annotations

import json
import os
import statistics

import pytest

from . import jlab, live, rates
from .conftest import MEASUREMENTS

CELLS = [
    "from splinekit.widgets import ArcLengthExplorer, BlendingExplorer, SamplingComparison",
    "explorer = BlendingExplorer()\nexplorer.widget",
    "comparison = SamplingComparison()\ncomparison.widget",
    "arclength = ArcLengthExplorer()\narclength.widget",
]
#: name -> (cell, the slider moved by check_slider)
WIDGETS = {"explorer": (1, "t"), "comparison": (2, "time"), "arclength": (3, "distance s")}

#: Kernel-driven sliders held at 60 Hz: name -> (slider, code run before, keys).
HELD = {
    "comparison": ("samples n", "comparison.controls['n'].value = 2",
                   ["ArrowRight"] * 58 + ["ArrowLeft"] * 58),
    "arclength": ("distance s", "arclength.set_distance(0.2 * arclength.table.length)",
                  ["ArrowRight"] * 60 + ["ArrowLeft"] * 60),
}
#: Target of a kernel-driven slider (visible updates a second, reported).
SLIDER_TARGET = 25.0
ROUNDS = int(os.environ.get("SPLINEKIT_SLIDER_ROUNDS", "3"))
#: A drag of a figure the page draws alone (W @ P: curves, polygons, dots):
#: its updates a second as a share of the empty page's in the same run.
DRAG_FLOOR = 0.42
#: A drag of a figure with kernel layers too: the page draws its own layers
#: on every move, so it shows more updates than the kernel sends (a design
#: that waited for the kernel would show as many).
OWN_DRAWING_FLOOR = 1.5

#: Share of one drawing's ink farther than 2 device px from the other's.
STYLE_FLOOR = 0.03

RESULTS: dict[str, dict] = {}


@pytest.fixture(scope="module")
def ports(browser, lab, screenshots):
    jlab.write_notebook(lab.root / "live_ports.ipynb", CELLS)
    context = browser.new_context(viewport={"width": 1280, "height": 1000})
    page = context.new_page()
    page.set_default_timeout(60_000)
    page.errors = []
    page.on("pageerror", lambda error: page.errors.append(str(error)))
    live.DIFFERENCES = screenshots
    try:
        live.open_and_run(page, lab, "live_ports.ipynb")
        yield page
    finally:
        live.DIFFERENCES = None
        if RESULTS:
            RESULTS["load_average"] = [round(v, 2) for v in os.getloadavg()]
            (screenshots / "live_ports.json").write_text(json.dumps(RESULTS, indent=1))
        jlab.shutdown_kernel(page)
        context.close()


def _output(page, name):
    return jlab.cell(page, WIDGETS[name][0]).locator(".jp-Cell-outputWrapper")


def _same_drawing(page, name, label, screenshots) -> dict:
    import numpy as np
    from PIL import Image

    figure = jlab.figures(_output(page, name)).first
    live.settle(page, figure, name, "the previous action", timeout=15)
    shown, kernel = live.layer_masks(page, figure, name)
    assert shown.shape == kernel.shape, (shown.shape, kernel.shape)
    numbers = {
        "device_px": list(shown.shape[::-1]),
        "page_ink_not_in_agg": round(live.mask_mismatch(shown, kernel), 4),
        "agg_ink_not_in_page": round(live.mask_mismatch(kernel, shown), 4),
        # what the check would see if the page drew everything 4 px too far right
        "shifted_by_4px": round(live.mask_mismatch(np.roll(shown, 4, axis=1), kernel), 4),
    }
    side = np.zeros(shown.shape + (3,), dtype=np.uint8)
    side[kernel] = (0, 160, 255)
    side[shown] = side[shown] // 2 + (127, 0, 0)
    Image.fromarray(side).save(screenshots / f"live_port_ink_{label}.png")
    RESULTS[f"{label} drawing"] = numbers
    return numbers


@pytest.mark.parametrize("name", list(WIDGETS))
def test_drag_and_slider_end_showing_the_kernels_state(ports, name, screenshots):
    output = _output(ports, name)
    dragged = live.check_drag(ports, output, name)
    slid = live.check_slider(ports, output, name, WIDGETS[name][1])
    jlab.figures(output).first.screenshot(path=str(screenshots / f"live_port_{name}.png"))
    MEASUREMENTS[f"live port {name}: drag, slider"] = json.dumps([dragged, slid],
                                                                 ensure_ascii=False)
    assert not jlab.widget_messages(output)
    assert not ports.errors, ports.errors


@pytest.mark.parametrize("name", list(WIDGETS))
def test_the_page_draws_the_layers_as_agg_does(ports, name, screenshots):
    numbers = _same_drawing(ports, name, f"{name}_dpr1", screenshots)
    MEASUREMENTS[f"live port {name}: page against Agg, DPR 1"] = json.dumps(numbers)
    assert numbers["shifted_by_4px"] > STYLE_FLOOR  # the check can see a misplaced drawing
    assert numbers["page_ink_not_in_agg"] < STYLE_FLOOR, numbers
    assert numbers["agg_ink_not_in_page"] < STYLE_FLOOR, numbers


def test_at_device_pixel_ratio_two(browser, lab, screenshots):
    """BlendingExplorer (scatter, labels, spokes) on a HiDPI screen: twice the
    pixels, drawn as Agg draws them there; a drag ends in the kernel's state."""
    jlab.write_notebook(lab.root / "live_ports_dpr2.ipynb", CELLS[:2])
    context = browser.new_context(viewport={"width": 1280, "height": 1000},
                                  device_scale_factor=2)
    page = context.new_page()
    page.set_default_timeout(60_000)
    page.errors = []
    page.on("pageerror", lambda error: page.errors.append(str(error)))
    try:
        live.open_and_run(page, lab, "live_ports_dpr2.ipynb")
        output = _output(page, "explorer")
        live.check_drag(page, output, "explorer")
        numbers = _same_drawing(page, "explorer", "explorer_dpr2", screenshots)
        jlab.figures(output).first.screenshot(path=str(screenshots / "live_port_explorer_dpr2.png"))
        MEASUREMENTS["live port explorer: page against Agg, DPR 2"] = json.dumps(numbers)
        width = jlab.kernel_value(page, "", "explorer.figure.bbox.width")
        assert numbers["device_px"][0] == round(2 * width)
        assert numbers["page_ink_not_in_agg"] < STYLE_FLOOR, numbers
        assert numbers["agg_ink_not_in_page"] < STYLE_FLOOR, numbers
        assert not page.errors, page.errors
    finally:
        jlab.shutdown_kernel(page)
        context.close()


@pytest.mark.parametrize("name", list(WIDGETS))
def test_a_two_second_drag(ports, name):
    output = _output(ports, name)
    figure = jlab.figures(output).first
    live.settle(ports, figure, name, "the previous action", strict=False)
    geo = live.geometry(ports, name)
    target = geo["targets"][0]
    index = 1
    canvas = jlab.event_canvas(figure)
    canvas.scroll_into_view_if_needed()
    start = live._to_css(geo, canvas.bounding_box(), target["pixels"][index])

    def drag():
        numbers = rates.drag_rate(ports, figure, start, radius=25.0)
        live.settle(ports, figure, name, "a two-second drag", timeout=15)
        numbers["message"] = jlab.kernel_value(ports, "", f"{name}.message")
        return numbers

    if name == "explorer":
        numbers, tried = rates.against_baseline(ports.context, drag, DRAG_FLOOR)
    else:
        numbers = drag()
        tried = [numbers]
        numbers["own_drawing"] = round(
            numbers["updates_per_second"] / max(numbers["kernel_updates_per_second"], 1e-9), 2)
        numbers["floor"] = OWN_DRAWING_FLOOR
        numbers["floor_met"] = numbers["own_drawing"] >= OWN_DRAWING_FLOOR
    RESULTS[f"{name} drag"] = numbers
    MEASUREMENTS[f"live port {name}: 2 s drag"] = json.dumps(
        {k: numbers[k] for k in ("updates_per_second", "latency_ms_median",
                                 "kernel_updates_per_second", "page_messages_during_drag",
                                 "floor_met")})
    for each in tried:
        assert each["message"] == ""
        if name == "explorer":  # all of it linear in the points: the kernel hears nothing
            assert each["page_messages_during_drag"] <= 1, each
        else:  # the kernel's layers came back while dragging
            assert each["kernel_updates"] >= 5, each
    assert numbers["floor_met"], numbers


@pytest.mark.parametrize("how", ["mouse", "keys"])
@pytest.mark.parametrize("name", list(HELD))
def test_a_kernel_driven_slider_at_sixty_hertz(ports, name, how):
    output = _output(ports, name)
    figure = jlab.figures(output).first
    label, setup, keys = HELD[name]
    control = jlab.slider(output, label)
    handle = jlab.range_input(control)
    rounds = []
    for _ in range(ROUNDS):
        jlab.kernel_value(ports, setup, "1")
        live.settle(ports, figure, name, "the setup", timeout=15)
        if how == "mouse":
            numbers = rates.slider_drag_rate(ports, figure, control)
        else:
            numbers = rates.slider_rate(ports, figure, handle, keys)
        live.settle(ports, figure, name, f"moving {label!r}", timeout=15)
        numbers["message"] = jlab.kernel_value(ports, "", f"{name}.message")
        if name == "arclength":  # the table beside the figure shows the last lookup
            ports.wait_for_timeout(200)  # its last update: at most CONTROLS_INTERVAL later
            numbers["table_shows_lookup"] = jlab.kernel_value(
                ports, "from splinekit.widgets.arclength_explorer import _lookup_html",
                "arclength.table_view.value == _lookup_html(arclength.lookup)")
        rounds.append(numbers)
    seen = [r["updates_per_second"] for r in rounds]
    summary = {
        "updates_per_second": statistics.median(seen),
        "updates_per_second_min_median_max": [min(seen), statistics.median(seen), max(seen)],
        "target": SLIDER_TARGET,
        "load_average": [round(v, 2) for v in os.getloadavg()], "rounds": rounds,
    }
    RESULTS[f"{name} slider {label!r} by {how}"] = summary
    MEASUREMENTS[f"live port {name}: {label} by {how} at 60 Hz"] = json.dumps(
        {k: summary[k] for k in ("updates_per_second_min_median_max", "load_average")})
    assert all(r["message"] == "" for r in rounds), rounds
    assert all(r.get("table_shows_lookup", True) for r in rounds), rounds
    # in a kernel, the other controls follow a moving slider on the kernel's loop
    assert jlab.kernel_value(ports, "from splinekit.widgets import controls as _c",
                             "_c.kernel_loop() is not None")
    assert all(r["pictures"] == 0 for r in rounds), rounds  # data, no picture per update
    # the figure followed the slider while it moved, not only when it stopped
    assert all(r["kernel_updates"] >= 3 for r in rounds), rounds
    if how == "mouse":
        assert all(r["page_messages"] >= 3 for r in rounds), rounds  # the page passed them on
