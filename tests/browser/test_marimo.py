"""The six live figures in a marimo notebook, in headless Chromium.

``examples/marimo_figures.py`` is served by ``marimo run`` (one server for
the module, on a free port, stopped at the end) and opened in one page:

- every figure is there, drawn by its own page widget with every control
  its Python object has (``figure.controls`` = the page's
  ``div.splinekit-control[data-name]``, in order), styled by the figure's
  own style sheet inside the shadow root marimo draws widgets in, and
  marimo shows no "Jupyter widgets are not supported" banner;
- a 2-second drag of a CurveEditor point at 60 Hz, three rounds: the
  frames with a new drawing a second (``rates.drag_rate``), held to the
  share of an empty page's rate in the same run that the JupyterLab test
  holds the editor to (``test_live_layer.UPDATES_FLOOR``), written to
  ``screenshots/marimo.json``;
- a point let go: the cell that reads the editor runs again and shows the
  point where the mouse let it go (and not before the release); the curve
  menu and the ``t`` slider change the drawing, the menu's choice reaches
  the dependent cell;
- in each of the five other figures a slider moved with the mouse changes
  the drawing, and the cell that reads their controls shows the value let go;
- no console errors, no uncaught page errors.
"""

from __future__ import annotations

import json
import os
import pathlib
import re
import statistics
import subprocess
import sys
import time
import urllib.request

import numpy as np
import pytest

from . import jlab, rates
from .conftest import MEASUREMENTS, ROOT, _free_port, _missing_browser, new_page, stop_server
from .test_live_layer import UPDATES_FLOOR

NOTEBOOK = ROOT / "examples" / "marimo_figures.py"

#: The figures in the notebook's order: class name, and the label of the
#: cell that shows what Python holds of its controls (None: the editor's
#: own cell, which shows its points and curve kind).
FIGURES = ["CurveEditor", "BlendingExplorer", "SamplingComparison", "ArcLengthExplorer",
           "MotionCurveEditor", "CameraPath"]

#: Drags of the editor's point measured (min / median / max reported).
ROUNDS = 3

BANNER = "Jupyter widgets are not supported"


class Marimo:
    """A ``marimo run`` server of the example notebook."""

    def __init__(self, url: str, log: pathlib.Path):
        self.url, self.log = url, log


@pytest.fixture(scope="module")
def marimo_server(chromium, tmp_path_factory):
    try:
        import marimo  # noqa: F401
    except ImportError:
        _missing_browser("marimo is not installed (pip install -e '.[test]')")
    base = tmp_path_factory.mktemp("marimo")
    env = dict(os.environ)
    env.update(
        XDG_CONFIG_HOME=str(base / "config"),
        XDG_CACHE_HOME=str(base / "cache"),
        XDG_STATE_HOME=str(base / "state"),
        MARIMO_SERVER_SKIP_UPDATE_CHECK="1",
        MPLBACKEND="Agg",
    )
    port = _free_port()
    command = [sys.executable, "-m", "marimo", "run", str(NOTEBOOK), "--headless",
               "--host", "127.0.0.1", "--port", str(port), "--no-token"]
    log_path = base / "server.log"
    log = open(log_path, "w")
    process = subprocess.Popen(command, env=env, cwd=base, stdout=log,
                               stderr=subprocess.STDOUT, start_new_session=True)
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 60
        while True:
            if process.poll() is not None:
                raise RuntimeError(f"marimo run exited with {process.returncode}:\n"
                                   + log_path.read_text()[-3000:])
            try:
                with urllib.request.urlopen(f"{url}/health", timeout=2):
                    break
            except OSError:
                if time.monotonic() > deadline:
                    raise RuntimeError("marimo run did not answer within 60 s") from None
                time.sleep(0.3)
        yield Marimo(url, log_path)
    finally:
        stop_server(process)
        log.close()


@pytest.fixture(scope="module")
def app(marimo_server, chromium):
    """The notebook open in one page, its six figures drawn; ``page.console``
    collects the console's errors."""
    context, page = new_page(chromium)
    page.console = []
    page.on("console", lambda m: page.console.append(m.text) if m.type == "error" else None)
    try:
        page.goto(marimo_server.url)
        page.locator(".splinekit-live").nth(len(FIGURES) - 1).wait_for(timeout=90_000)
        for index in range(len(FIGURES)):
            _live(page, index).evaluate(
                """(root) => new Promise((done) => {
                    const ready = () => root.__splinekit &&
                        root.__splinekit.snapshot().image_version !== null;
                    const poll = () => ready() ? done() : setTimeout(poll, 50);
                    poll();
                })""")
        yield page
    finally:
        context.close()


def _figure(page, index: int):
    """The ``index``-th figure's ``div.splinekit-figure`` (controls, message, canvases)."""
    return page.locator(".splinekit-figure").nth(index)


def _live(page, index: int):
    """The ``index``-th figure's ``div.splinekit-live`` (its canvases and probe)."""
    return _figure(page, index).locator(jlab.FIGURES)


def _python_figure(name: str):
    """A figure as the notebook makes it (same class, no arguments)."""
    from splinekit import widgets

    return getattr(widgets, name)()


def _editor_cell(page) -> str:
    """The text of the cell that shows the editor's points and kind."""
    cell = page.locator(".markdown").filter(has_text="The curve editor's points in Python")
    return cell.inner_text()


def _wait_text(read, wanted, timeout: float = 20.0) -> str:
    """Poll ``read()`` until ``wanted(text)`` holds; return the last text."""
    deadline = time.monotonic() + timeout
    text = read()
    while not wanted(text) and time.monotonic() < deadline:
        time.sleep(0.1)
        text = read()
    return text


def _point_rows(text: str) -> list[tuple[float, float]]:
    """The editor cell's table: ``(x, y)`` of each point, in order."""
    rows = re.findall(r"^\s*(\d+)\s+(-?[\d.]+)\s+(-?[\d.]+)\s*$", text, flags=re.MULTILINE)
    return [(float(x), float(y)) for _, x, y in rows]


def _editor_geometry():
    """The editor's first point set as the notebook makes it: data points,
    their figure pixels (origin bottom left), the inverse transform, the
    figure's size in pixels."""
    editor = _python_figure("CurveEditor")
    (_, ax, points) = editor._targets()[0]
    points = np.asarray(points, dtype=float)
    return (points, ax.transData.transform(points), ax.transData.inverted(),
            float(editor.figure.bbox.width), float(editor.figure.bbox.height))


def _kind(text: str) -> str | None:
    """The curve kind the editor's cell names."""
    found = re.search(r"points in Python\W+\(([^)]*)\)", text)
    return found.group(1) if found else None


def _css(box: dict, width: float, height: float, pixel) -> tuple[float, float]:
    scale = box["width"] / width
    return pixel[0] * scale, (height - pixel[1]) * scale


def _drag_thumb(page, control, to: float) -> dict:
    """Drag the thumb of a slider's range input (where ``jlab.thumb`` puts it)
    to the share ``to`` of its track in ten moves and let it go; the thumb
    before and after. A press that moved the slider (beside the thumb) fails."""
    before = jlab.thumb(control)
    page.mouse.move(before["x"], before["y"])
    page.mouse.down()
    pressed = float(jlab.range_input(control).input_value())
    if pressed != before["value"]:
        page.mouse.up()
        raise AssertionError(f"pressing the thumb moved the slider from {before['value']} "
                             f"to {pressed}: the thumb is not where its input puts it")
    x1 = before["left"] + to * (before["right"] - before["left"])
    for k in range(1, 11):
        page.mouse.move(before["x"] + k / 10 * (x1 - before["x"]), before["y"])
        page.wait_for_timeout(25)
    page.mouse.up()
    return {"before": before, "after": jlab.thumb(control)}


def test_every_figure_with_every_control_and_no_banner(app):
    page = app
    assert page.locator(".splinekit-figure").count() == len(FIGURES)
    assert page.get_by_text(BANNER).count() == 0, f"marimo shows {BANNER!r}"
    for index, name in enumerate(FIGURES):
        python = _python_figure(name)
        inputs, readouts = list(python.controls), sorted(python._sync.readouts)
        shown = _figure(page, index).evaluate(
            "(f) => Array.from(f.querySelectorAll('.splinekit-control[data-name]'))"
            ".map((c) => [c.dataset.name, c.dataset.kind])")
        shown_inputs = [n for n, kind in shown if kind != "readout"]
        shown_readouts = sorted(n for n, kind in shown if kind == "readout")
        assert shown_inputs == inputs, (
            f"{name}: the page shows controls {shown_inputs}, Python has {inputs}")
        assert shown_readouts == readouts, (
            f"{name}: the page shows readouts {shown_readouts}, Python has {readouts}")
        probe = _live(page, index).evaluate("(root) => root.__splinekit.controls()")
        assert sorted(probe) == sorted(inputs + readouts), (name, probe)


def test_the_figures_style_reaches_them(app):
    """marimo draws a widget inside a shadow root, where the document's style
    sheets do not reach: the figure's own style must be there (its controls
    in a flex row of columns, the labels' width, the font of JupyterLab's
    widgets), or the controls run together unstyled."""
    page = app
    for index, name in enumerate(FIGURES):
        seen = _figure(page, index).evaluate(
            """(f) => ({controls: getComputedStyle(f.querySelector('.splinekit-controls')).display,
                        label: getComputedStyle(f.querySelector('.splinekit-label')).minWidth,
                        font: getComputedStyle(f).fontSize})""")
        assert seen == {"controls": "flex", "label": "80px", "font": "13px"}, (
            f"{name}: the figure's style does not reach it in marimo: {seen}")


def test_drag_rate_of_the_curve_editor(app, screenshots):
    page = app
    live = _live(page, 0)
    points, pixels, _, width, height = _editor_geometry()
    index = len(points) // 2
    box = jlab.event_canvas(live).bounding_box()
    start = _css(box, width, height, pixels[index])
    floor = UPDATES_FLOOR[1]
    baseline = rates.empty_page_rate(page.context)
    rounds, tried = [], []
    for _ in range(ROUNDS):
        numbers, every_try = rates.against_baseline(
            page.context, lambda: rates.drag_rate(page, live, start), floor, baseline=baseline)
        rounds.append(numbers)
        tried += every_try
    seen = [r["updates_per_second"] for r in rounds]
    summary = {
        "notebook": NOTEBOOK.relative_to(ROOT).as_posix(),
        "load_average": [round(v, 2) for v in os.getloadavg()],
        "updates_per_second": statistics.median(seen),
        "updates_per_second_min_median_max": [min(seen), statistics.median(seen), max(seen)],
        "empty_page": baseline,
        "floor_share_of_empty_page": floor,
        "rounds": rounds,
    }
    (screenshots / "marimo.json").write_text(json.dumps(summary, indent=1))
    page.screenshot(path=str(screenshots / "marimo.png"))
    MEASUREMENTS["CurveEditor in marimo"] = json.dumps(
        {k: summary[k] for k in ("updates_per_second_min_median_max", "load_average")}
        | {"empty_page": baseline["updates_per_second"]})
    for numbers in tried:
        assert numbers["moves_received"] > 0, numbers
    for numbers in rounds:
        assert numbers["floor_met"], numbers


def test_a_point_let_go_reaches_the_dependent_cell(app):
    page = app
    live = _live(page, 0)
    points, pixels, inverse, width, height = _editor_geometry()
    before = _point_rows(_editor_cell(page))
    assert len(before) == len(points)
    index = len(points) // 2
    canvas = jlab.event_canvas(live)
    canvas.scroll_into_view_if_needed()
    box = canvas.bounding_box()
    x0, y0 = _css(box, width, height, pixels[index])
    x1, y1 = x0 + 30.0, y0 + 20.0
    page.mouse.move(box["x"] + x0, box["y"] + y0)
    page.mouse.down()
    for k in range(1, 13):
        page.mouse.move(box["x"] + x0 + k / 12 * (x1 - x0), box["y"] + y0 + k / 12 * (y1 - y0))
        page.wait_for_timeout(25)
    page.wait_for_timeout(1000)
    held = _point_rows(_editor_cell(page))
    page.mouse.up()
    assert held == before, "the dependent cell ran again before the point was let go"
    scale = box["width"] / width
    expected = inverse.transform([(x1 / scale, height - y1 / scale)])[0]
    after = _point_rows(_wait_text(lambda: _editor_cell(page),
                                   lambda text: _point_rows(text) != before))
    assert after != before, "the cell that reads the editor did not run after the release"
    # where the mouse let the point go, to a pixel (the table shows 3 decimals)
    tolerance = float(np.max(np.abs(inverse.transform([(1.0, 1.0)])
                                    - inverse.transform([(0.0, 0.0)])))) + 1e-3
    assert after[index] == pytest.approx(tuple(expected), abs=tolerance), (after, expected)
    assert after[:index] + after[index + 1:] == before[:index] + before[index + 1:]


def test_the_curve_menu_and_the_t_slider(app):
    page = app
    figure, live = _figure(page, 0), _live(page, 0)
    select = jlab.dropdowns(figure).first
    select.scroll_into_view_if_needed()
    options = select.evaluate("(s) => Array.from(s.options).map((o) => o.textContent)")
    current = select.evaluate("(s) => s.options[s.selectedIndex].textContent")
    start = options.index(current)
    same = []
    for label in options[start + 1:] + options[:start]:
        before_text = _editor_cell(page)
        before = jlab.canvas_pixels(page, live)
        select.select_option(label=label)
        # the menu's choice reaches Python: the dependent cell names the new kind
        was = _kind(before_text)
        text = _wait_text(lambda: _editor_cell(page), lambda t, was=was: _kind(t) != was)
        assert _kind(text) != was, (
            f"the dependent cell did not follow the menu's {label!r}: {text[:120]!r}")
        if jlab.wait_for_change(page, live, before, timeout=8) != before:
            break
        same.append(label)  # e.g. Kochanek-Bartels at T = C = B = 0 is Catmull-Rom
    else:
        raise AssertionError(f"no entry of the curve menu changed the drawing: {same}")

    control = figure.locator('.splinekit-control[data-name="t"]')
    before = jlab.canvas_pixels(page, live)
    moved = _drag_thumb(page, control, to=0.8)
    assert moved["after"]["value"] != moved["before"]["value"], moved
    after = jlab.wait_for_change(page, live, before)
    assert after != before, f"the t slider moved ({moved}) but the drawing did not change"


def _settings(page, name: str) -> str:
    """The line of the controls' cell for figure ``name``."""
    return page.locator("li").filter(has_text=f"{name}:").first.inner_text()


@pytest.mark.parametrize("index", range(1, len(FIGURES)), ids=FIGURES[1:])
def test_a_slider_of_each_other_figure(app, index):
    page = app
    name = FIGURES[index]
    figure, live = _figure(page, index), _live(page, index)
    sliders = [s for s in jlab.slider_labels(figure) if not s["disabled"]]
    assert sliders, f"{name} has no enabled slider"
    tried = []
    for slider in sliders:
        control = figure.locator(f'.splinekit-control[data-name="{slider["name"]}"]')
        before = jlab.canvas_pixels(page, live)
        at = jlab.thumb(control)
        share = (at["value"] - at["min"]) / ((at["max"] - at["min"]) or 1.0)
        moved = _drag_thumb(page, control, to=0.15 if share > 0.5 else 0.85)
        assert moved["after"]["value"] != moved["before"]["value"], (name, slider, moved)
        after = jlab.wait_for_change(page, live, before)
        value = live.evaluate("(root) => root.__splinekit.controls()")[slider["name"]]
        kind = control.get_attribute("data-kind")
        shown = f"{slider['name']} = {float(value) if kind == 'slider' else int(value)!r}"
        line = _wait_text(lambda: _settings(page, name), lambda text, shown=shown: shown in text)
        assert shown in line, f"{name}: the page let {shown} go, Python shows {line!r}"
        if after != before:
            return
        tried.append(slider["name"])  # a slider that changes nothing visible just now
    raise AssertionError(f"{name}: none of the sliders {tried} changed the drawing")


def test_no_errors(app):
    page = app
    assert page.get_by_text(BANNER).count() == 0
    assert not page.errors, page.errors
    assert not page.console, page.console
