"""CurveEditor on the live layer, in JupyterLab and headless Chromium.

For every curve type, at device pixel ratio 1 and 2 (a second browser
context with ``device_scale_factor=2``): a 2-second drag with the mouse at
60 Hz, measured in the page (visible curve updates a second, input -> new
curve; see ``rates.py``), written to ``screenshots/live_drag_dpr{1,2}.json``
(field ``updates_per_second``). Targets: >= 50 updates/s at ratio 1, >= 45
at ratio 2, median latency <= 10 ms, on a quiet machine. No rate is held to
an absolute number (a busy host slows every page): the floor is a share of
what an empty page shows in the same run for the same input
(``rates.against_baseline``): half of it at ratio 1, 0.42 at ratio 2 (the
shares that 30 and 25 updates/s are of an empty page's 60 at rest), far
above a design that sends a picture per frame (ipympl: 13 of 60), with a
median latency at most 15 ms above the empty page's.

After every release the page must show exactly the kernel's state, proven
as data (``live.live_difference``: the picture pixel for pixel, the points,
the selection, every layer's visibility and vertices to 1e-9). Then: arrow
keys and Tab, a finger (touch events through the DevTools protocol), and
double-clicks that add and remove points.
"""

from __future__ import annotations

import json
import os
import statistics

import pytest

from . import jlab, live, rates
from .conftest import MEASUREMENTS

KINDS = ["polynomial", "piecewise-cubic", "bezier", "bezier-spline", "b-spline",
         "b-spline-tripled", "natural", "catmull-rom", "kochanek-bartels"]

#: Floors asserted, as shares of the empty page's updates a second in the
#: same run (targets: 50 and 45 updates/s, 10 ms, where it shows about 60);
#: the median latency's margin over the empty page's.
UPDATES_FLOOR = {1: 0.5, 2: 0.42}
LATENCY_MARGIN_MS = 15.0

#: Drags per curve kind (``SPLINEKIT_DRAG_ROUNDS=3`` for min/median/max of
#: three); each is asserted on, the JSON keeps every round.
ROUNDS = int(os.environ.get("SPLINEKIT_DRAG_ROUNDS", "1"))

CELLS = [
    "import numpy as np\nimport splinekit as sk\n"
    "from splinekit.widgets import CurveEditor, EditorKind\n"
    "from splinekit.widgets.curve_editor import DEFAULT_POINTS\n"
    "def chord_times(p):\n"
    "    return np.concatenate([[0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])\n"
    "CHORDAL = EditorKind('Catmull-Rom, chord-length keys',\n"
    "                    lambda p, *_: sk.CatmullRom(p, times=chord_times(p)), linear=False)",
    "editor = CurveEditor(kinds={'chordal': CHORDAL})\neditor.widget",
]
RESET = ("editor.set_kind('catmull-rom'); "
         "editor._apply(points=DEFAULT_POINTS.copy(), selected=0)")


def _open(browser, lab, name: str, **context_options):
    jlab.write_notebook(lab.root / name, CELLS)
    context = browser.new_context(viewport={"width": 1280, "height": 1000}, **context_options)
    page = context.new_page()
    page.set_default_timeout(60_000)
    page.errors = []
    page.on("pageerror", lambda error: page.errors.append(str(error)))
    try:
        live.open_and_run(page, lab, name)
    except BaseException:
        context.close()
        raise
    return context, page


@pytest.fixture(scope="module", params=[1, 2], ids=["dpr1", "dpr2"])
def editor_page(request, browser, lab):
    dpr = request.param
    context, page = _open(browser, lab, f"live_dpr{dpr}.ipynb", device_scale_factor=dpr)
    try:
        yield dpr, page
    finally:
        jlab.shutdown_kernel(page)
        context.close()


def _figure(page):
    return jlab.figures(jlab.cell(page, 1)).first


def _point_css(page, figure, index: int) -> tuple[float, float]:
    geo = live.geometry(page, "editor")
    canvas = jlab.event_canvas(figure)
    canvas.scroll_into_view_if_needed()
    box = canvas.bounding_box()
    return live._to_css(geo, box, geo["targets"][0]["pixels"][index])


def _settled(page, figure, after: str) -> None:
    live.settle(page, figure, "editor", after, timeout=15)


def _one_drag(page, figure) -> dict:
    """Drag the middle point around a circle for 2 s and let it go where it
    was pressed; the numbers, and whether the page then shows the kernel's state."""
    index = len(live.geometry(page, "editor")["targets"][0]["points"]) // 2
    start = _point_css(page, figure, index)
    numbers = rates.drag_rate(page, figure, start)
    shown, _ = live.kernel_picture(page, figure, "editor", timeout=15)
    numbers["page_shows_kernel_state"] = shown
    numbers["difference"] = "" if shown else live.live_difference(page, figure, "editor")
    end = _point_css(page, figure, index)
    numbers["release_miss_px"] = round(max(abs(end[0] - start[0]), abs(end[1] - start[1])), 2)
    numbers["message"] = jlab.kernel_value(page, "", "editor.message")
    return numbers


def test_drag_every_curve_kind(editor_page, screenshots):
    dpr, page = editor_page
    figure = _figure(page)
    assert page.evaluate("() => window.devicePixelRatio") == dpr
    results, rounds, tried = {}, {}, []
    baseline = rates.empty_page_rate(page.context)
    for kind in KINDS:
        assert jlab.kernel_value(page, f"editor.set_kind({kind!r})", "editor.message") == ""
        _settled(page, figure, f"choosing {kind}")
        rounds[kind] = []
        for _ in range(ROUNDS):
            numbers, every_try = rates.against_baseline(
                page.context, lambda: _one_drag(page, figure), UPDATES_FLOOR[dpr],
                baseline=baseline, latency_margin_ms=LATENCY_MARGIN_MS)
            rounds[kind].append(numbers)
            tried += [(kind, t) for t in every_try]
        results[kind] = min(rounds[kind], key=lambda r: r["updates_per_second"])
    figure.screenshot(path=str(screenshots / f"live_editor_dpr{dpr}.png"))
    every = [r for kind in KINDS for r in rounds[kind]]
    rates_seen = [r["updates_per_second"] for r in every]
    latencies = [r["latency_ms_median"] for r in every]
    summary = {
        "device_pixel_ratio": dpr,
        "load_average": [round(v, 2) for v in os.getloadavg()],
        "updates_per_second": statistics.median(rates_seen),
        "updates_per_second_min_median_max": [min(rates_seen), statistics.median(rates_seen),
                                              max(rates_seen)],
        "latency_ms_median_min_median_max": [min(latencies), statistics.median(latencies),
                                             max(latencies)],
        "targets": {"updates_per_second": 50 if dpr == 1 else 45, "latency_ms_median": 10},
        "empty_page": baseline,
        "floors": {"updates_per_second_share_of_empty_page": UPDATES_FLOOR[dpr],
                   "latency_ms_median_over_empty_page": LATENCY_MARGIN_MS},
        "rounds_per_kind": ROUNDS,
        "kinds": results,  # per kind: its slowest round
        "kinds_min_median_max": {
            kind: [min(r["updates_per_second"] for r in rounds[kind]),
                   statistics.median(r["updates_per_second"] for r in rounds[kind]),
                   max(r["updates_per_second"] for r in rounds[kind])] for kind in KINDS},
        "every_round": rounds,
    }
    (screenshots / f"live_drag_dpr{dpr}.json").write_text(json.dumps(summary, indent=1))
    MEASUREMENTS[f"CurveEditor live layer, DPR {dpr}"] = json.dumps(
        {k: summary[k] for k in ("updates_per_second_min_median_max",
                                 "latency_ms_median_min_median_max", "load_average")})
    for kind, numbers in tried:
        assert numbers["page_shows_kernel_state"], (
            f"{kind}: after the release the page does not show the kernel's state: "
            f"{numbers['difference']}")
        assert numbers["message"] == "", f"{kind}: {numbers['message']}"
        assert numbers["release_miss_px"] < 2.5, (
            f"{kind}: the point ended {numbers['release_miss_px']} px from the release")
        assert numbers["latency_ms_median"] is not None
    for kind, numbers in [(k, r) for k in KINDS for r in rounds[k]]:
        assert numbers["floor_met"], (kind, numbers)
    assert not page.errors, page.errors


def test_a_curve_not_linear_in_its_points_follows_the_kernel(editor_page, screenshots):
    """Chord-length keys depend on the points: no W; every move goes to the
    kernel (two at a time) and the page draws the curve the kernel sends
    (its points and polygon it still moves itself). The curve's updates are
    the kernel's frames: reported, not held to the targets; the page must
    end showing the kernel's state."""
    dpr, page = editor_page
    figure = _figure(page)
    assert jlab.kernel_value(page, "editor.set_kind('chordal')", "editor.message") == ""
    _settled(page, figure, "choosing chord-length keys")
    numbers = _one_drag(page, figure)
    (screenshots / f"live_drag_kernel_curve_dpr{dpr}.json").write_text(
        json.dumps(numbers, indent=1))
    MEASUREMENTS[f"CurveEditor, curve from the kernel, DPR {dpr}"] = json.dumps(
        {k: numbers[k] for k in ("kernel_updates_per_second", "updates_per_second",
                                 "page_messages_during_drag")})
    assert numbers["page_messages_during_drag"] >= 3  # the moves went to the kernel
    assert numbers["kernel_updates"] >= 3  # and the curve came back while dragging
    assert numbers["page_shows_kernel_state"], numbers["difference"]
    jlab.kernel_value(page, RESET, "1")


def test_keyboard_selects_and_moves_a_point(editor_page):
    _, page = editor_page
    figure = _figure(page)
    jlab.kernel_value(page, RESET, "1")
    _settled(page, figure, "a reset")
    before = jlab.kernel_value(page, "", "editor.points.tolist()")
    x, y = _point_css(page, figure, 2)
    box = jlab.event_canvas(figure).bounding_box()
    page.mouse.click(box["x"] + x, box["y"] + y)  # picks point 2 and focuses the figure
    for _ in range(3):
        page.keyboard.press("ArrowRight")
    page.keyboard.press("Shift+ArrowUp")
    _settled(page, figure, "arrow keys")
    after = jlab.kernel_value(page, "", "editor.points.tolist()")
    step = jlab.kernel_value(page, "", "list(editor._key_step())")
    expected = list(before[2])
    for _ in range(3):
        expected[0] += step[0]
    expected[1] += 10 * step[1]
    assert after[2] == expected  # the same floating-point sums as the page's
    assert [p for i, p in enumerate(after) if i != 2] == [p for i, p in enumerate(before)
                                                           if i != 2]
    page.keyboard.press("Tab")  # the next point
    _settled(page, figure, "Tab")
    assert jlab.kernel_value(page, "", "editor.state['selected']") == 3
    page.keyboard.press("ArrowDown")
    _settled(page, figure, "an arrow key on the next point")
    moved = jlab.kernel_value(page, "", "editor.points.tolist()")
    assert moved[3] == [before[3][0], before[3][1] - step[1]]
    focused = page.evaluate("() => document.activeElement.className")
    assert "splinekit-live-overlay" in focused


def test_double_clicks_add_and_remove_points(editor_page):
    _, page = editor_page
    figure = _figure(page)
    jlab.kernel_value(page, RESET, "1")
    _settled(page, figure, "a reset")
    box = jlab.event_canvas(figure).bounding_box()
    a, b = _point_css(page, figure, 4), _point_css(page, figure, 5)
    # just off the middle of the polygon's edge 4-5, away from the curve's points
    middle = ((a[0] + b[0]) / 2 + 3, (a[1] + b[1]) / 2 + 3)
    page.mouse.dblclick(box["x"] + middle[0], box["y"] + middle[1])
    _settled(page, figure, "a double-click on empty canvas")
    points = jlab.kernel_value(page, "", "editor.points.tolist()")
    assert len(points) == 8 and jlab.kernel_value(page, "", "editor.state['selected']") == 5
    x, y = _point_css(page, figure, 5)
    page.mouse.dblclick(box["x"] + x, box["y"] + y)
    _settled(page, figure, "a double-click on the new point")
    assert len(jlab.kernel_value(page, "", "editor.points.tolist()")) == 7
    # a Bézier spline takes 3k+1 points: a handle alone cannot go
    jlab.kernel_value(page, "editor.set_kind('bezier-spline')", "1")
    _settled(page, figure, "choosing the Bézier spline")
    x, y = _point_css(page, figure, 1)
    page.mouse.dblclick(box["x"] + x, box["y"] + y)
    _settled(page, figure, "a double-click on a handle")
    assert len(jlab.kernel_value(page, "", "editor.points.tolist()")) == 7
    assert "3k+1" in jlab.kernel_value(page, "", "editor.message")
    jlab.kernel_value(page, RESET, "1")


def test_touch_drag(browser, lab):
    """A finger: touch events (through the DevTools protocol, as a touch
    screen sends them) drag a point; the page scrolls nothing
    (``touch-action: none``) and ends showing the kernel's state."""
    context, page = _open(browser, lab, "live_touch.ipynb", has_touch=True)
    try:
        figure = _figure(page)
        _settled(page, figure, "opening")
        x, y = _point_css(page, figure, 3)
        box = jlab.event_canvas(figure).bounding_box()
        cdp = context.new_cdp_session(page)
        start = (box["x"] + x, box["y"] + y)
        end = (start[0] + 60, start[1] - 30)
        scroll = page.evaluate("() => document.scrollingElement.scrollTop")

        def touch(kind, xy):
            points = [] if kind == "touchEnd" else [{"x": xy[0], "y": xy[1], "id": 1}]
            cdp.send("Input.dispatchTouchEvent", {"type": kind, "touchPoints": points})

        touch("touchStart", start)
        for k in range(1, 21):
            f = k / 20
            touch("touchMove", (start[0] + f * (end[0] - start[0]),
                                start[1] + f * (end[1] - start[1])))
            page.wait_for_timeout(16)
        touch("touchEnd", end)
        _settled(page, figure, "a touch drag")
        moved = _point_css(page, figure, 3)
        miss = max(abs(box["x"] + moved[0] - end[0]), abs(box["y"] + moved[1] - end[1]))
        assert miss < 2.5, f"the point ended {miss:.1f} px from where the finger left"
        assert page.evaluate("() => document.scrollingElement.scrollTop") == scroll
        assert jlab.kernel_value(page, "", "editor.message") == ""
        assert not page.errors, page.errors
    finally:
        jlab.shutdown_kernel(page)
        context.close()
