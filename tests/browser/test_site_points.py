"""Points added and removed on a figure saved as one HTML file, opened from
``file://`` in headless Chromium without a kernel: a double-click adds a
point where the kernel would put it, the keyboard removes and adds points,
and after each step the curve the page draws is the library's curve for the
points it shows (within 2 device pixels), at every count it goes through;
the same steps in the kernel end with the same points.
"""

from __future__ import annotations

import json

import numpy as np

from splinekit import plot
from splinekit.widgets import CurveEditor
from splinekit.widgets.curve_editor import _insertion
from splinekit.widgets.editor_kinds import editor_kind

from .test_site import LiveVisit

#: How far the page's curve may be from the library's, in device pixels.
TOLERANCE_PX = 2.0


def _snapshot(figure) -> dict:
    return figure.evaluate("(r) => r.__splinekit.snapshot()")


def _css(figure, state: dict, xy) -> tuple[float, float]:
    """Page coordinates of the data point ``xy`` (the picture may be shrunk)."""
    meta = state["image_meta"]
    a, b, c, d, e, f = meta["axes"][0]["transform"]
    box = figure.locator("canvas").last.bounding_box()
    scale = box["width"] / meta["width"]
    return (box["x"] + (a * xy[0] + c * xy[1] + e) * scale,
            box["y"] + (b * xy[0] + d * xy[1] + f) * scale)


def _curve_off_px(figure, state: dict, kind: str = "catmull-rom") -> float:
    """How far the curve the page draws is from the library's curve on the
    points the page shows, in device pixels (the two must have as many
    vertices: the page's W is the one for this count)."""
    snap = _snapshot(figure)
    P = np.asarray(snap["points"]["points"], dtype=float)
    curve = editor_kind(kind).make(P, (0.0, 0.0, 0.0))
    expected = curve(plot.curve_samples(curve, 64))
    layer = next(layer for layer in snap["layers"] if layer["id"] == "curve")
    drawn = np.asarray(layer["vertices"], dtype=float)
    assert layer["visible"]
    assert drawn.shape == expected.shape, (drawn.shape, expected.shape)
    meta = state["image_meta"]
    a, b, c, d, _, _ = meta["axes"][0]["transform"]
    box = figure.locator("canvas").last.bounding_box()
    ratio = figure.evaluate("() => window.devicePixelRatio") * box["width"] / meta["width"]
    off = (drawn - expected) @ np.array([[a, b], [c, d]])  # figure pixels, per vertex
    return float(np.max(np.hypot(off[:, 0], off[:, 1])) * ratio)


def _between(points: list, index: int) -> list[float]:
    """Where the page's Insert key puts a point after point ``index``."""
    a = points[index]
    if index + 1 < len(points):
        b = points[index + 1]
        return [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2]
    b = points[index - 1]
    return [a[0] + (a[0] - b[0]) / 2, a[1] + (a[1] - b[1]) / 2]


def test_a_saved_editor_adds_and_removes_points_without_a_kernel(chromium, tmp_path):
    editor = CurveEditor()
    path = editor.save_html(tmp_path / "figure.html")
    visit = LiveVisit(chromium, tmp_path, path)
    try:
        page = visit.page
        visit.wait_live(1)
        figure = page.locator(".splinekit-live").first
        state = json.loads(page.evaluate(
            "() => document.querySelector('script.splinekit-state').textContent"))
        saved = _snapshot(figure)["points"]["points"]
        assert len(saved) == 7
        assert _curve_off_px(figure, state) < TOLERANCE_PX

        def count_is(n: int) -> None:
            page.wait_for_function("([r, n]) => r.__splinekit.snapshot().points.points"
                                   ".length === n", arg=[figure.element_handle(), n],
                                   timeout=10_000)
            page.wait_for_timeout(100)  # the frame drawn

        # a double-click near the middle of the edge from point 3 to point 4
        (x3, y3), (x4, y4) = saved[3], saved[4]
        middle = [(x3 + x4) / 2 + 0.3 * (y4 - y3) / 2.3, (y3 + y4) / 2 - 0.3 * (x4 - x3) / 2.3]
        page.mouse.dblclick(*_css(figure, state, middle))
        count_is(8)
        points = _snapshot(figure)["points"]["points"]
        new = next(i for i in range(8) if points[:i] + points[i + 1:] == saved)
        assert new == _insertion(np.asarray(saved), np.asarray(points[new])) == 4
        assert np.allclose(points[new], middle, atol=0.05)  # where the pointer was
        assert _snapshot(figure)["selected"]["points"] == new
        assert _curve_off_px(figure, state) < TOLERANCE_PX
        steps = [("add", points[new], None)]

        # the keyboard: Tab to the next point, "-" removes it, "+" adds one after
        # the selected point, Delete removes twice: 8, 7, 8, 7, 6 points
        overlay = figure.locator(".splinekit-live-overlay")
        overlay.focus()
        page.keyboard.press("Tab")
        page.wait_for_function("([r, i]) => r.__splinekit.snapshot().selected.points === i",
                               arg=[figure.element_handle(), new + 1], timeout=10_000)
        for key, count in (("-", 7), ("+", 8), ("Delete", 7), ("Delete", 6)):
            before = _snapshot(figure)
            index = before["selected"]["points"]
            page.keyboard.press(key)
            count_is(count)
            if key == "+":
                steps.append(("add", _between(before["points"]["points"], index), index))
            else:
                steps.append(("remove", None, index))
            assert _curve_off_px(figure, state) < TOLERANCE_PX, (key, count)
        shown = _snapshot(figure)
        note = page.locator(".splinekit-note").first.text_content() or ""
        assert "works in Jupyter" not in note, note
        assert "follows the points in Jupyter" in note  # the continuity readout waits

        # the same steps in the kernel: the same points, the same selection
        kernel = CurveEditor()
        for kind, xy, index in steps:
            if kind == "add":
                assert kernel.pointer.add("points", xy, index), kernel.message
            else:
                assert kernel.pointer.remove("points", index), kernel.message
        assert kernel.points.tolist() == shown["points"]["points"]
        assert kernel.state["selected"] == shown["selected"]["points"]
        visit.check()
    finally:
        visit.close()
