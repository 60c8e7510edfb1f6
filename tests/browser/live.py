"""Using a splinekit live figure in the browser: drag, slide, choose.

Each ``check_*`` does one thing a student does with the mouse or keyboard
in the widget's output area and asserts that

(a) the picture on the ipympl canvas changed, and that afterwards the
    browser shows *exactly* the kernel's last frame (same pixels as the
    kernel's canvas buffer: no frame lost on the way, no ghost of an earlier
    one left on the canvas), and
(b) the widget reports the change: its state in the kernel and, where it
    has them, the readouts of its controls in the page.

Where a control point is on the canvas is asked from the kernel
(``ax.transData`` of the widget's draggable point sets), then mapped from
figure pixels (origin bottom left) to the canvas' box in the page.
"""

from __future__ import annotations

import base64
import io
import math
import pathlib
import time

import pytest

from . import jlab

#: Defined in the kernel once per notebook: geometry and state of a widget.
PROBE = '''
def _browser_probe(obj):
    import numpy as np
    fig = obj.figure
    out = {"class": type(obj).__name__, "width": float(fig.bbox.width),
           "height": float(fig.bbox.height), "targets": []}
    for name, ax, points in obj._targets():
        points = np.asarray(points, dtype=float)
        out["targets"].append({
            "name": name, "points": points.tolist(),
            "pixels": ax.transData.transform(points).tolist(),
            "axes": [float(v) for v in ax.bbox.extents],
        })
    return out

def _browser_plain(value):
    import numpy as np
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, (set, frozenset)):
        return sorted(map(str, value))
    if isinstance(value, (np.floating, np.integer, np.bool_)):
        return value.item()
    if isinstance(value, (list, tuple)):
        return [_browser_plain(v) for v in value]
    if isinstance(value, dict):
        return {str(k): _browser_plain(v) for k, v in value.items()}
    if value is None or isinstance(value, (bool, int, float, str)):
        return value
    return repr(value)

def _browser_shown(obj):
    """Fingerprint of the kernel's canvas buffer, as jlab.canvas_pixels."""
    import numpy as np
    canvas = obj.figure.canvas
    pixels = np.ascontiguousarray(np.asarray(canvas.get_renderer().buffer_rgba()))
    height, width = pixels.shape[:2]
    words = pixels.view("<u4").ravel().astype(np.uint64)
    weights = np.arange(1, words.size + 1, dtype=np.uint64)
    h = int((words * weights).sum(dtype=np.uint64) % np.uint64(2**32))
    # a frame asked for but not rendered yet: the buffer is not the last state
    pending = bool(getattr(obj, "_draw_pending", False) or getattr(obj, "_dirty", False))
    return {"fingerprint": f"{width}x{height}:{h}", "draw_pending": pending}

def _browser_png(obj):
    """The kernel's canvas buffer as a base64 PNG (only to show a difference)."""
    import base64, io
    import numpy as np
    from PIL import Image
    buffer = io.BytesIO()
    Image.fromarray(np.asarray(obj.figure.canvas.get_renderer().buffer_rgba())).save(
        buffer, format="png")
    return base64.b64encode(buffer.getvalue()).decode("ascii")

def _browser_watch(obj):
    """Start recording value changes of the widget's controls that the
    widget did not make itself (outside its control sync): during a drag on
    the canvas there must be none."""
    if not getattr(obj, "_browser_watching", False):
        obj._browser_watching = True
        obj._browser_foreign = []
        def record(change, key):
            if not obj._syncing:
                obj._browser_foreign.append(
                    [key, _browser_plain(change["old"]), _browser_plain(change["new"])])
        for key, control in obj.controls.items():
            if "value" in control.trait_names():
                control.observe(lambda change, key=key: record(change, key), names="value")
    obj._browser_foreign.clear()
    return 0

def _browser_state(obj):
    return {"state": _browser_plain(obj.state), "message": obj.message}
'''

#: Preferred controls per widget class: the slider whose change always shows
#: on the canvas. Other classes: the enabled sliders are tried in order.
SLIDERS = {"CurveEditor": "x", "BlendingExplorer": "t"}


def install_probe(page) -> None:
    jlab.kernel_value(page, PROBE, "1")


def geometry(page, name: str) -> dict:
    return jlab.kernel_value(page, "", f"_browser_probe({name})")


def state(page, name: str) -> dict:
    return jlab.kernel_value(page, "", f"_browser_state({name})")


def _to_css(geo: dict, box: dict, xy) -> tuple[float, float]:
    scale = box["width"] / geo["width"]
    return xy[0] * scale, (geo["height"] - xy[1]) * scale


def _figure(output):
    figures = jlab.figures(output)
    assert figures.count() >= 1, "no ipympl figure in the widget's output"
    return figures.first



def kernel_picture(page, figure, name: str, timeout: float = 10) -> tuple[bool, str]:
    """Wait until the browser's canvas shows exactly the kernel's last frame
    (and no frame is pending). Returns (shown, the kernel frame's fingerprint);
    shown is False if the browser does not show it within ``timeout`` s."""
    deadline = time.monotonic() + timeout
    while True:
        kernel = jlab.kernel_value(page, "", f"_browser_shown({name})")
        if not kernel["draw_pending"] and jlab.canvas_pixels(page, figure) == kernel["fingerprint"]:
            return True, kernel["fingerprint"]
        if time.monotonic() > deadline:
            return False, kernel["fingerprint"]
        time.sleep(0.1)


#: Where settle() puts the picture of a difference (set by the tests).
DIFFERENCES: pathlib.Path | None = None


def difference(page, figure, name: str, label: str) -> str:
    """How the browser's canvas differs from the kernel's frame; with
    :data:`DIFFERENCES` set, also saves browser | kernel (differences in
    magenta) side by side as ``difference_<label>.png`` there."""
    import numpy as np
    from PIL import Image

    url = figure.locator("canvas").first.evaluate("(c) => c.toDataURL('image/png')")
    shown = np.asarray(
        Image.open(io.BytesIO(base64.b64decode(url.split(",", 1)[1]))).convert("RGBA"))
    kernel = np.asarray(Image.open(io.BytesIO(base64.b64decode(
        jlab.kernel_value(page, "", f"_browser_png({name})")))).convert("RGBA"))
    if shown.shape != kernel.shape:
        return f"browser canvas {shown.shape[:2]}, kernel frame {kernel.shape[:2]}"
    differ = np.any(shown != kernel, axis=2)
    text = f"{int(differ.sum())} of {differ.size} pixels differ"
    if DIFFERENCES is not None:
        marked = kernel.copy()
        marked[differ] = (255, 0, 255, 255)
        height, width = kernel.shape[:2]
        side = Image.new("RGBA", (2 * width + 10, height), "white")
        side.paste(Image.fromarray(shown), (0, 0))
        side.paste(Image.fromarray(marked), (width + 10, 0))
        path = DIFFERENCES / f"difference_{label}.png"
        side.save(path)
        text += f" (browser | kernel: {path.name})"
    return text


def settle(page, figure, name: str, after: str, timeout: float = 10,
           strict: bool = True) -> str:
    """After an action: let ipympl's last throttled mouse move go out, wait
    until the kernel has handled everything and the browser shows the
    kernel's frame; return the fingerprint of the kernel's frame. With
    ``strict`` a browser that keeps showing something else is an error
    (without, e.g. before an action, it only shortens the wait)."""
    page.wait_for_timeout(120)
    shown, fingerprint = kernel_picture(page, figure, name, timeout if strict else 2)
    if strict and not shown:
        label = f"{name}_{after}".replace(" ", "_").replace("'", "")
        raise AssertionError(
            f"{name}: {timeout:g} s after {after} the browser does not show the kernel's "
            f"last frame: {difference(page, figure, name, label)}")
    return fingerprint


def check_drag(page, output, name: str, offset: float = 40.0) -> dict:
    """Drag the middle point of the widget's first draggable set by about
    ``offset`` CSS pixels (towards the middle of its axes) and check that the
    figure, the point in the kernel and the x/y readouts (if any) follow."""
    figure = _figure(output)
    geo = geometry(page, name)
    if not geo["targets"]:
        pytest.skip(f"{name} ({geo['class']}) has no draggable points")
    target = geo["targets"][0]
    index = len(target["pixels"]) // 2
    px, py = target["pixels"][index]
    ax0, ay0, ax1, ay1 = target["axes"]
    before_pixels = settle(page, figure, name, "the previous action", strict=False)
    before = state(page, name)
    before_readouts = {r["label"]: r["readout"] for r in jlab.slider_labels(output)}
    canvas = jlab.event_canvas(figure)
    canvas.scroll_into_view_if_needed()
    box = canvas.bounding_box()
    scale = box["width"] / geo["width"]
    step = offset / scale
    end = (px + (step if px < (ax0 + ax1) / 2 else -step),
           py + (step if py < (ay0 + ay1) / 2 else -step))
    jlab.kernel_value(page, "", f"_browser_watch({name})")
    jlab.drag(page, figure, _to_css(geo, box, (px, py)), _to_css(geo, box, end))
    after_pixels = settle(page, figure, name, "a drag")
    foreign = jlab.kernel_value(page, "", f"{name}._browser_foreign")
    after = state(page, name)
    moved = geometry(page, name)["targets"][0]
    new_px = moved["pixels"][index]
    readouts = {r["label"]: r["readout"] for r in jlab.slider_labels(output)}
    assert after_pixels != before_pixels, f"{name}: the canvas did not change after a drag"
    assert after["message"] == "", f"{name}: the widget reports {after['message']!r}"
    old_point, new_point = target["points"][index], moved["points"][index]
    assert old_point != new_point, f"{name}: point {index} did not move in the kernel"
    assert not foreign, (
        f"{name}: during a drag on the canvas the kernel got control values it had not "
        f"set (a slider sending the dragged values back?): {foreign[:6]}")
    # the point is where the mouse was released (within a pixel or two)
    miss = max(abs(new_px[0] - end[0]), abs(new_px[1] - end[1])) * scale
    assert miss < 2.5, (f"{name}: point {index} ended {miss:.1f} px from where the mouse "
                        f"released it (figure pixels {new_px} vs {list(end)})")
    assert after["state"] != before["state"], f"{name}: state unchanged after a drag"
    if {"x", "y"} <= readouts.keys():  # the editor shows the picked point's coordinates
        assert readouts["x"] == f"{new_point[0]:.2f}" and readouts["y"] == f"{new_point[1]:.2f}", (
            f"{name}: readouts x={readouts['x']} y={readouts['y']}, point {new_point}")
        assert readouts != before_readouts
    return {"index": index, "from": old_point, "to": new_point, "miss_px": round(miss, 2),
            "readouts": readouts}


def check_slider(page, output, name: str, label: str | None = None, presses: int = 5) -> dict:
    """Focus a slider handle, press the arrow keys, and check that the
    readout, the widget's state and the canvas changed."""
    figure = _figure(output)
    geo = geometry(page, name)
    wanted = label or SLIDERS.get(geo["class"])
    sliders = [s["label"] for s in jlab.slider_labels(output) if not s["disabled"]]
    if not sliders:
        pytest.skip(f"{name} ({geo['class']}) has no enabled slider")
    candidates = [wanted] if wanted in sliders else sliders
    for candidate in candidates:
        control = jlab.slider(output, candidate)
        before_pixels = settle(page, figure, name, "the previous action", strict=False)
        before = state(page, name)
        before_readout = jlab.readout(control)
        jlab.press_slider(control, "ArrowRight", presses)
        if jlab.readout(control) == before_readout:  # at its maximum: the other way
            jlab.press_slider(control, "ArrowLeft", presses)
        after_pixels = settle(page, figure, name, f"moving slider {candidate!r}")
        after = state(page, name)
        after_readout = jlab.readout(control)
        assert after_readout != before_readout, f"{name}: slider {candidate!r} did not move"
        assert after["state"] != before["state"], (
            f"{name}: slider {candidate!r} moved ({before_readout} -> {after_readout}) "
            "but the widget's state did not change")
        assert after["message"] == "", f"{name}: the widget reports {after['message']!r}"
        if after_pixels == before_pixels and candidate != candidates[-1]:
            continue  # this slider changes nothing visible (e.g. a hidden overlay)
        assert after_pixels != before_pixels, (
            f"{name}: slider {candidate!r} moved ({before_readout} -> {after_readout}) "
            "but the canvas did not change")
        return {"slider": candidate, "from": before_readout, "to": after_readout}
    raise AssertionError(f"{name}: none of the sliders {candidates} changed the canvas")


def check_dropdown(page, output, name: str) -> dict:
    """Choose another entry of the widget's first dropdown (the curve type or
    the basis) and check that the state and the canvas changed. Entries the
    widget refuses for its points (a message) and entries that draw the same
    picture are passed over: one entry must change it."""
    figure = _figure(output)
    if jlab.dropdowns(output).count() == 0:
        pytest.skip(f"{name} has no dropdown")
    select = jlab.dropdowns(output).first
    select.scroll_into_view_if_needed()
    options = select.evaluate("(s) => Array.from(s.options).map(o => o.textContent)")
    current = select.evaluate("(s) => s.options[s.selectedIndex].textContent")
    start = options.index(current)
    refused, same = [], []
    for label in options[start + 1:] + options[:start]:
        before_pixels = settle(page, figure, name, "the previous action", strict=False)
        before = state(page, name)
        select.select_option(label=label)
        after_pixels = settle(page, figure, name, f"choosing {label!r}")
        after = state(page, name)
        if after["message"]:
            refused.append(f"{label}: {after['message']}")
            continue
        assert after["state"] != before["state"], f"{name}: {label!r} chosen, state unchanged"
        if after_pixels == before_pixels:  # e.g. Kochanek-Bartels at T=C=B=0 is Catmull-Rom
            same.append(label)
            continue
        return {"from": current, "to": label, "refused": refused, "same_picture": same}
    raise AssertionError(f"{name}: no other entry changed the picture; refused: {refused}, "
                         f"same picture: {same}")


_COUNTERS = """
import time as _browser_time
_browser_counts = {"motion": [], "frames": []}
_browser_canvas = %s.figure.canvas
if not hasattr(_browser_canvas, "_browser_blit"):
    _browser_canvas._browser_blit = _browser_canvas.blit
    _browser_canvas._browser_draw = _browser_canvas.draw
    def _browser_count_blit(*args, **kwargs):
        start = _browser_time.perf_counter()
        try:
            return _browser_canvas._browser_blit(*args, **kwargs)
        finally:
            _browser_counts["frames"].append((start, _browser_time.perf_counter()))
    def _browser_count_draw(*args, **kwargs):
        start = _browser_time.perf_counter()
        try:
            return _browser_canvas._browser_draw(*args, **kwargs)
        finally:
            _browser_counts["frames"].append((start, _browser_time.perf_counter()))
    _browser_canvas.blit = _browser_count_blit
    _browser_canvas.draw = _browser_count_draw
    _browser_canvas.mpl_connect(
        "motion_notify_event",
        lambda event: _browser_counts["motion"].append(_browser_time.perf_counter()))
"""

_PAINTS = """(c) => {
    const ctx = c.getContext('2d');
    if (!ctx.__updates) {
        const paint = ctx.drawImage;
        ctx.__updates = [];
        ctx.drawImage = function (...args) {
            ctx.__updates.push(performance.now());
            return paint.apply(this, args);
        };
    }
    ctx.__updates.length = 0;
}"""

#: A drag made of DOM events in the page: press, one move per animation
#: frame along a circle, release; as a mouse that reports at the display rate.
_EVENT_DRAG = """async (top, [x, y, radius, duration]) => {
    const box = top.getBoundingClientRect();
    const fire = (type, dx, dy, buttons) => top.dispatchEvent(new MouseEvent(type, {
        clientX: box.left + x + dx, clientY: box.top + y + dy, button: 0, buttons,
        bubbles: true, cancelable: true, view: window}));
    fire('mousemove', 0, 0, 0);
    await new Promise(r => setTimeout(r, 100));
    const down = performance.now();
    fire('mousedown', 0, 0, 1);
    let moves = 0;
    while (performance.now() - down < duration * 1000) {
        await new Promise(r => requestAnimationFrame(r));
        const angle = 2 * Math.PI * (performance.now() - down) / (duration * 1000);
        fire('mousemove', radius * Math.sin(angle), -radius * (1 - Math.cos(angle)), 1);
        moves++;
    }
    fire('mousemove', 0, 0, 1);
    await new Promise(r => setTimeout(r, 50));  // ipympl's throttle lets the last move out
    fire('mouseup', 0, 0, 0);
    return [down, performance.now(), moves];
}"""


def count_updates(page, figure, name: str = "editor", duration: float = 2.0,
                  radius: float = 40.0, source: str = "mouse") -> dict:
    """Drag the middle control point of ``name`` around a circle of
    ``radius`` CSS pixels for ``duration`` seconds, release it where it was
    pressed, and count what arrives.

    ``source`` "mouse": Playwright's mouse (real input events, as fast as
    Playwright delivers them); "events": mouse events dispatched in the page
    once per animation frame.

    - browser: paints of the figure's image canvas (``drawImage`` of its 2-D
      context: ipympl's view paints each decoded frame with one);
    - kernel: motion events received, frames sent (``canvas.blit`` and full
      draws) and the time each frame took;
    - afterwards: where the point ended (it must be back where it was
      pressed) and whether the browser shows the kernel's last frame.
    """
    image_canvas = figure.locator("canvas").first
    jlab.kernel_value(page, _COUNTERS % name, "1")
    settle(page, figure, name, "the previous action", strict=False)
    geo = geometry(page, name)
    target = geo["targets"][0]
    index = len(target["pixels"]) // 2
    canvas = jlab.event_canvas(figure)
    canvas.scroll_into_view_if_needed()
    box = canvas.bounding_box()
    cx, cy = _to_css(geo, box, target["pixels"][index])
    image_canvas.evaluate(_PAINTS)
    jlab.kernel_value(page, "", f"_browser_watch({name})")
    jlab.kernel_value(page, "_browser_counts['motion'].clear(); "
                      "_browser_counts['frames'].clear()", "1")
    if source == "events":
        down, up, moves = canvas.evaluate(_EVENT_DRAG, [cx, cy, radius, duration])
    else:
        x0, y0 = box["x"] + cx, box["y"] + cy
        page.mouse.move(x0, y0)
        down = page.evaluate("() => performance.now()")
        page.mouse.down()
        start, moves = time.monotonic(), 0
        while (elapsed := time.monotonic() - start) < duration:
            angle = 2 * math.pi * elapsed / duration
            page.mouse.move(x0 + radius * math.sin(angle), y0 - radius * (1 - math.cos(angle)))
            moves += 1
        page.mouse.move(x0, y0)
        page.wait_for_timeout(50)
        page.mouse.up()
        up = page.evaluate("() => performance.now()")
    shown, _ = kernel_picture(page, figure, name, timeout=15)
    problem = "" if shown else difference(page, figure, name, f"{name}_{source}_drag")
    times = image_canvas.evaluate("(c) => c.getContext('2d').__updates.slice()")
    kernel = jlab.kernel_value(page, "", "_browser_counts")
    foreign = jlab.kernel_value(page, "", f"{name}._browser_foreign")
    final = geometry(page, name)["targets"][0]["pixels"][index]
    start_px = target["pixels"][index]
    scale = box["width"] / geo["width"]
    miss = max(abs(final[0] - start_px[0]), abs(final[1] - start_px[1])) * scale
    seconds = (up - down) / 1000.0
    during = [t for t in times if down <= t <= up]
    after = [t for t in times if t > up]
    motion, frames = kernel["motion"], kernel["frames"]
    frame_ms = sorted(1000 * (b - a) for a, b in frames)
    # between two frames the kernel waits for the page to ask for the next one
    waits = sorted(1000 * (frames[i + 1][0] - frames[i][1]) for i in range(len(frames) - 1))
    return {
        "source": source,
        "seconds": round(seconds, 3),
        "moves_sent": moves,
        "browser_updates": len(during),
        "updates_per_second": round(len(during) / seconds, 1),
        "updates_after_release": len(after),
        "last_update_after_release_ms": round(max(after) - up, 1) if after else 0.0,
        "kernel_motion_events": len(motion),
        "kernel_frames": len(frames),
        "kernel_frame_ms_median": round(frame_ms[len(frame_ms) // 2], 1) if frames else 0.0,
        "kernel_gap_between_frames_ms_median": round(waits[len(waits) // 2], 1) if waits else 0.0,
        "release_miss_px": round(miss, 2),
        "foreign_control_changes": len(foreign),
        "browser_shows_kernel_frame": shown,
        "difference": problem,
    }


_ANIMATE = """
import asyncio as _browser_asyncio, numpy as _browser_np, time as _browser_t
_browser_anim = {"moves": 0, "stop": _browser_t.perf_counter() + %(seconds)r}
_browser_anim_start = %(name)s.state["points"][%(index)d].copy()
def _browser_tick():
    if _browser_t.perf_counter() > _browser_anim["stop"]:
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


def count_kernel_frames(page, figure, name: str = "editor", duration: float = 2.0,
                        radius: float = 0.5) -> dict:
    """The page's side alone: the kernel moves the middle control point of
    ``name`` every 5 ms for ``duration`` seconds (a timer in the kernel's
    event loop, no mouse), so frames go out as fast as the page answers
    them; count the paints in the page, the frames sent, and check that the
    page ends showing the kernel's last frame."""
    image_canvas = figure.locator("canvas").first
    jlab.kernel_value(page, _COUNTERS % name, "1")
    settle(page, figure, name, "the previous action", strict=False)
    index = len(geometry(page, name)["targets"][0]["points"]) // 2
    image_canvas.evaluate(_PAINTS)
    jlab.kernel_value(page, "_browser_counts['motion'].clear(); "
                      "_browser_counts['frames'].clear()", "1")
    start = page.evaluate("() => performance.now()")
    jlab.kernel_value(page, _ANIMATE % {"name": name, "index": index, "seconds": duration,
                                        "radius": radius}, "1")
    page.wait_for_timeout(int(1000 * duration) + 300)
    shown, _ = kernel_picture(page, figure, name, timeout=15)
    problem = "" if shown else difference(page, figure, name, f"{name}_kernel_frames")
    times = [t for t in image_canvas.evaluate("(c) => c.getContext('2d').__updates.slice()")
             if t >= start]
    kernel = jlab.kernel_value(page, "", "_browser_counts")
    moves = jlab.kernel_value(page, "", "_browser_anim['moves']")
    frames = kernel["frames"]
    frame_ms = sorted(1000 * (b - a) for a, b in frames)
    seconds = (times[-1] - times[0]) / 1000.0 if len(times) > 1 else 0.0
    return {
        "state_changes": moves,
        "kernel_frames": len(frames),
        "kernel_frame_ms_median": round(frame_ms[len(frame_ms) // 2], 1) if frames else 0.0,
        "browser_updates": len(times),
        "updates_per_second": round(len(times) / seconds, 1) if seconds else 0.0,
        "browser_shows_kernel_frame": shown,
        "difference": problem,
    }
