"""Using a splinekit live figure in the browser: drag, slide, choose.

Each ``check_*`` does one thing a student does with the mouse or keyboard
in the widget's output area and asserts that

(a) the picture changed, and that afterwards the browser shows *exactly*
    the kernel's state (:func:`kernel_picture`): the picture canvas holds
    the kernel's last picture pixel for pixel (no picture lost on the way,
    no ghost of an earlier one), and what the page drew over it equals the
    kernel's artists *as data*: the same points, the same selection, every
    layer visible where the kernel's artist is, with the kernel's vertices
    to 1e-9, every style as the kernel's artist has it
    (:func:`live_difference`); and
(b) the widget reports the change: its state in the kernel and, where it
    has them, the readouts of its controls in the page; and the page set
    the figure's synced traits when it let go (``points`` after a drag's
    release, ``values`` after a slider's key or a menu's choice), with what
    the kernel then holds.

The controls are the page's own (``div.splinekit-control``, see
``jlab``): a slider is an ``input[type=range]`` with its readout beside it.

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

def _browser_listen(obj):
    """Start recording what the page sets of the figure's synced traits
    (``values`` when a control is let go, ``points`` after a drag's release)
    as it arrives, before the figure takes it; and, in the same log, the
    kernel's own settings of ``points`` and the page's release messages."""
    page = obj.page
    if not getattr(page, "_browser_listening", False):
        page._browser_listening = True
        page._browser_log = []
        page._browser_in_set = False
        set_state, handler = page.set_state, page._handler
        def record(sync_data):
            got = {k: _browser_plain(sync_data[k]) for k in ("values", "points")
                   if k in sync_data}
            if got and not obj.slider_tables.sweeping:  # not the kernel's own, for its tables
                page._browser_log.append(["page", got])
            page._browser_in_set = True
            try:
                return set_state(sync_data)
            finally:
                page._browser_in_set = False
        def kernel_points(change):
            if not page._browser_in_set:
                page._browser_log.append(["kernel", {"points": _browser_plain(change["new"])}])
        def message(content):
            if isinstance(content, dict) and content.get("type") == "release":
                page._browser_log.append(["release", {}])
            return handler(content)
        page.set_state, page._handler = record, message
        page.observe(kernel_points, names="points")
    page._browser_log[:] = [["kernel", {"points": _browser_plain(page.points)}]]
    return 0

def _browser_page_set(obj, key):
    """The last ``key`` the page set since _browser_listen (None: none)."""
    found = [entry[key] for who, entry in obj.page._browser_log if who == "page" and key in entry]
    return found[-1] if found else None

def _browser_points_at_release(obj):
    """The points the kernel had last set for the page when the first
    release since _browser_listen arrived (what the page's model held)."""
    points = None
    for who, entry in obj.page._browser_log:
        if who == "release":
            break
        if who == "kernel":
            points = entry["points"]
    return points

def _browser_state(obj):
    return {"state": _browser_plain(obj.state), "message": obj.message}

_browser_fingerprints = {}

def _browser_live(obj):
    """What the kernel holds for the page: its last picture (version and
    pixel fingerprint, as jlab.canvas_pixels), whether one is still due, the
    points and selection, and every page layer's visibility, style and vertices."""
    import io
    import numpy as np
    from PIL import Image
    from splinekit.widgets.layers import drawn, style_of, vertices_of
    page = obj.page
    version = page.image_version
    if (id(obj), version) not in _browser_fingerprints:
        pixels = np.asarray(Image.open(io.BytesIO(page.image)).convert("RGBA"))
        height, width = pixels.shape[:2]
        words = np.ascontiguousarray(pixels).view("<u4").ravel().astype(np.uint64)
        weights = np.arange(1, words.size + 1, dtype=np.uint64)
        h = int((words * weights).sum(dtype=np.uint64) % np.uint64(2**32))
        _browser_fingerprints[(id(obj), version)] = f"{width}x{height}:{h}"
    scene, update, _ = obj.page_state()
    layers = {}
    for layer in obj._layers.values():
        vertices = vertices_of(layer.artist)
        layers[layer.id] = {
            "visible": bool(drawn(layer.artist)), "style": style_of(layer.artist),
            "follow": layer.follow,
            "vertices": [[None if not np.isfinite(v) else float(v) for v in row]
                         for row in vertices]}
    return {"image_version": version, "image": _browser_fingerprints[(id(obj), version)],
            "due": bool(page.pacer.stale or page.pacer.in_flight),
            "points": update["points"], "selected": update["selected"], "layers": layers}
'''

#: Preferred controls per widget class: the slider whose change always shows
#: on the canvas. Other classes: the enabled sliders are tried in order.
SLIDERS = {"CurveEditor": "x", "BlendingExplorer": "t"}


def open_and_run(page, lab, name: str) -> None:
    """Open notebook ``name`` of the lab, run all its cells (none may fail)
    and install the probe: the page is then ready for the checks here."""
    jlab.open_notebook(page, lab, name)
    jlab.run_all(page)
    errors = jlab.cell_errors(page)
    assert not errors, errors
    install_probe(page)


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
    assert figures.count() >= 1, "no live figure in the widget's output"
    return figures.first



def page_set(page, name: str, key: str, accept=lambda value: value is not None,
             timeout: float = 5.0):
    """The last ``key`` (``values`` or ``points``) the page set of ``name``'s
    synced traits since ``_browser_listen``, once ``accept`` takes it (or
    after ``timeout`` s): the widget front end holds a state change back
    while an earlier message of the model waits for the kernel, and sends
    it then."""
    deadline = time.monotonic() + timeout
    while True:
        value = jlab.kernel_value(page, "", f"_browser_page_set({name}, {key!r})")
        if accept(value) or time.monotonic() > deadline:
            return value
        time.sleep(0.1)


def page_snapshot(figure) -> dict:
    """What a splinekit live figure shows, as data (page.js: ``snapshot()``)."""
    return figure.evaluate("(root) => root.__splinekit.snapshot()")


def live_difference(page, figure, name: str, tolerance: float = 1e-9) -> str:
    """How what a splinekit live figure shows differs from the kernel's state
    ("" when it does not): the picture (version and every pixel), the
    points and selection (exactly), each layer's visibility and, where
    visible, its style (exactly: colours, widths, a scatter's sizes and
    colours per point, a text's string and font) and its vertices (to
    ``tolerance`` times the size of the values; a convex hull the page
    follows is its corners, the kernel's patch closes the ring with the
    first corner again)."""
    kernel = jlab.kernel_value(page, "", f"_browser_live({name})")
    shown = page_snapshot(figure)
    problems = []
    if shown["dragging"] or shown["unsent"] or shown["in_flight"]:
        problems.append(f"page not at rest (dragging {shown['dragging']}, "
                        f"{shown['unsent']} unsent, {shown['in_flight']} unanswered)")
    if kernel["due"]:
        problems.append("a picture is still on its way")
    if shown["image_version"] != kernel["image_version"]:
        problems.append(f"picture {shown['image_version']} shown, the kernel's is "
                        f"{kernel['image_version']}")
    else:
        pixels = figure.locator("canvas").first.evaluate(jlab._FINGERPRINT)
        if pixels != kernel["image"]:
            problems.append(f"picture pixels {pixels} differ from the kernel's {kernel['image']}")
    if shown["points"] != kernel["points"]:
        problems.append(f"points {shown['points']} != kernel {kernel['points']}")
    if shown["selected"] != kernel["selected"]:
        problems.append(f"selected {shown['selected']} != kernel {kernel['selected']}")
    drawn = {layer["id"]: layer for layer in shown["layers"]}
    for key, want in kernel["layers"].items():
        got = drawn.get(key)
        if got is None:
            problems.append(f"layer {key} missing in the page")
            continue
        if got["visible"] != want["visible"]:
            problems.append(f"layer {key} visible {got['visible']}, kernel {want['visible']}")
        if not want["visible"]:
            continue
        if got["style"] != want["style"]:
            changed = sorted(k for k in want["style"]
                             if got["style"].get(k) != want["style"][k])
            problems.append(f"layer {key}: style differs in {changed}")
        a, b = got["vertices"], want["vertices"]
        if (want.get("follow") == "hull" and a is not None and len(b) == len(a) + 1
                and len(b) > 1 and b[-1] == b[0]):
            # a hull the page follows: its corners (convex_hull_vertices), the
            # kernel's patch the same ring closed by its first corner again
            b = b[:-1]
        if a is None or len(a) != len(b):
            problems.append(f"layer {key}: {None if a is None else len(a)} vertices drawn, "
                            f"kernel {len(b)}")
            continue
        worst = 0.0
        for p, q in zip(a, b, strict=True):
            for u, v in zip(p, q, strict=True):
                if (u is None) != (v is None):
                    worst = math.inf
                elif u is not None:
                    worst = max(worst, abs(u - v) / max(1.0, abs(v)))
        if worst > tolerance:
            problems.append(f"layer {key}: vertices differ by {worst:.3g}")
    return "; ".join(problems)


def kernel_picture(page, figure, name: str, timeout: float = 10) -> tuple[bool, str]:
    """Wait until the browser shows exactly the kernel's state (see
    :func:`live_difference`). Returns (shown, a fingerprint of what the
    figure shows); shown is False if the browser does not show it within
    ``timeout`` s."""
    deadline = time.monotonic() + timeout
    while True:
        if not live_difference(page, figure, name):
            return True, jlab.canvas_pixels(page, figure)
        if time.monotonic() > deadline:
            return False, jlab.canvas_pixels(page, figure)
        time.sleep(0.1)


#: Where settle() puts the picture of a difference (set by the tests).
DIFFERENCES: pathlib.Path | None = None


def difference(page, figure, name: str, label: str) -> str:
    """How what the browser shows differs from the kernel's state; with
    :data:`DIFFERENCES` set, also saves a screenshot of the figure as
    ``difference_<label>.png`` there."""
    text = live_difference(page, figure, name) or "no difference any more"
    if DIFFERENCES is not None:
        path = DIFFERENCES / f"difference_{label}.png"
        figure.screenshot(path=str(path))
        text += f" (the figure now: {path.name})"
    return text


def settle(page, figure, name: str, after: str, timeout: float = 10,
           strict: bool = True) -> str:
    """After an action: let the last paced message go out, wait until the
    kernel has handled everything and the browser shows the kernel's
    state; return the fingerprint of what the figure shows. With
    ``strict`` a browser that keeps showing something else is an error
    (without, e.g. before an action, it only shortens the wait)."""
    page.wait_for_timeout(120)
    shown, fingerprint = kernel_picture(page, figure, name, timeout if strict else 2)
    if strict and not shown:
        label = f"{name}_{after}".replace(" ", "_").replace("'", "")
        raise AssertionError(
            f"{name}: {timeout:g} s after {after} the browser does not show the kernel's "
            f"last update: {difference(page, figure, name, label)}")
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
    jlab.kernel_value(page, "", f"_browser_listen({name})")
    jlab.drag(page, figure, _to_css(geo, box, (px, py)), _to_css(geo, box, end))
    after_pixels = settle(page, figure, name, "a drag")
    foreign = jlab.kernel_value(page, "", f"{name}._browser_foreign")
    page_points = page_set(page, name, "points", timeout=3)
    held_at_release = jlab.kernel_value(page, "", f"_browser_points_at_release({name})")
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
    # the page set the synced points on the release: the points the kernel
    # holds; a page whose model held them already (the kernel had set them
    # after the last move) has nothing to send
    held_flat = [v for point in moved["points"] for v in point]
    if page_points is None:
        known = (held_at_release or {}).get(target["name"]) or []
        assert [v for point in known for v in point] == pytest.approx(held_flat, rel=1e-12), (
            f"{name}: the page did not set 'points' after the drag, and the kernel had not "
            f"set the released points for it ({known} before the release, "
            f"{moved['points']} after)")
    else:
        set_flat = [v for point in page_points.get(target["name"]) or [] for v in point]
        assert set_flat == pytest.approx(held_flat, rel=1e-12), (
            f"{name}: the page set points {page_points.get(target['name'])}, "
            f"the kernel holds {moved['points']}")
    if {"x", "y"} <= readouts.keys():  # the editor shows the picked point's coordinates
        assert readouts["x"] == f"{new_point[0]:.2f}" and readouts["y"] == f"{new_point[1]:.2f}", (
            f"{name}: readouts x={readouts['x']} y={readouts['y']}, point {new_point}")
        assert readouts != before_readouts
    return {"index": index, "from": old_point, "to": new_point, "miss_px": round(miss, 2),
            "readouts": readouts, "page_set_points": page_points is not None}


def check_slider(page, output, name: str, label: str | None = None, presses: int = 5) -> dict:
    """Focus a slider's range input, press the arrow keys, and check that
    the readout, the widget's state and the canvas changed, and that the
    page set the synced ``values`` with the value the kernel holds."""
    figure = _figure(output)
    geo = geometry(page, name)
    wanted = label or SLIDERS.get(geo["class"])
    names = {s["label"]: s["name"] for s in jlab.slider_labels(output) if not s["disabled"]}
    sliders = list(names)
    if not sliders:
        pytest.skip(f"{name} ({geo['class']}) has no enabled slider")
    candidates = [wanted] if wanted in sliders else sliders
    for candidate in candidates:
        control = jlab.slider(output, candidate)
        before_pixels = settle(page, figure, name, "the previous action", strict=False)
        before = state(page, name)
        before_readout = jlab.readout(control)
        jlab.kernel_value(page, "", f"_browser_listen({name})")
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
        # each key let the slider go: the page set the synced values with its new value
        key = names[candidate]
        held = jlab.kernel_value(page, "", f"_browser_plain({name}.controls[{key!r}].value)")
        page_values = page_set(page, name, "values", lambda values, key=key, held=held: (
            values is not None and values.get(key) == pytest.approx(held, rel=1e-12)))
        assert page_values is not None, (
            f"{name}: slider {candidate!r} moved by keys, the page did not set 'values'")
        assert page_values.get(key) == pytest.approx(held, rel=1e-12), (
            f"{name}: the page set {key}={page_values.get(key)!r}, the kernel holds {held!r}")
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
    key = select.evaluate("(s) => s.closest('.splinekit-control').dataset.name")
    options = select.evaluate("(s) => Array.from(s.options).map(o => o.textContent)")
    current = select.evaluate("(s) => s.options[s.selectedIndex].textContent")
    start = options.index(current)
    refused, same = [], []
    for label in options[start + 1:] + options[:start]:
        before_pixels = settle(page, figure, name, "the previous action", strict=False)
        before = state(page, name)
        jlab.kernel_value(page, "", f"_browser_listen({name})")
        select.select_option(label=label)
        after_pixels = settle(page, figure, name, f"choosing {label!r}")
        after = state(page, name)
        # the menu's change set the synced values: the option's index
        chosen = options.index(label)
        page_values = page_set(page, name, "values", lambda values, chosen=chosen: (
            values is not None and values.get(key) == chosen))
        assert page_values is not None and page_values.get(key) == options.index(label), (
            f"{name}: {label!r} (option {options.index(label)}) chosen, the page set "
            f"values {page_values}")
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


#: Defined in the kernel by :func:`layer_masks`: where the kernel's page
#: layers put ink, at a scale (the layers drawn over the background, against it).
MASK_PROBE = '''
def _browser_layer_mask(obj, scale):
    import base64, io
    import numpy as np
    from PIL import Image
    from splinekit.widgets.layers import drawn
    moving = sorted((layer.artist for layer in obj._layers.values()), key=lambda a: a.get_zorder())
    background = np.asarray(Image.open(io.BytesIO(obj.painter.render(scale).png))
                            .convert("RGBA")).astype(int)
    figure = obj.figure
    dpi = figure.dpi
    try:  # the background, then the layers on top of it, as the page draws them
        figure.dpi = obj.painter.dpi * scale
        figure.canvas.draw()
        renderer = figure.canvas.get_renderer()
        for artist in moving:
            if drawn(artist):
                artist.draw(renderer)
        whole = np.asarray(renderer.buffer_rgba()).astype(int)
    finally:
        figure.dpi = dpi
    mask = np.any(np.abs(whole - background) > 40, axis=2)
    buffer = io.BytesIO()
    Image.fromarray((mask * 255).astype(np.uint8)).save(buffer, format="png")
    return base64.b64encode(buffer.getvalue()).decode("ascii")
'''


def layer_masks(page, figure, name: str):
    """Where the page's canvas of moving artists has ink, and where Agg puts
    the same layers' ink at the page's scale (boolean arrays, device px)."""
    import numpy as np
    from PIL import Image

    jlab.kernel_value(page, MASK_PROBE, "1")
    scale = figure.evaluate("(root) => { const o = root.querySelector("
                            "'.splinekit-live-overlay'); return o.width / o.clientWidth; }")
    kernel = np.asarray(Image.open(io.BytesIO(base64.b64decode(jlab.kernel_value(
        page, "", f"_browser_layer_mask({name}, {scale!r})")))).convert("L")) > 127
    url = figure.locator(".splinekit-live-overlay").evaluate(
        "(c) => c.toDataURL('image/png')")
    shown = np.asarray(Image.open(io.BytesIO(base64.b64decode(url.split(",", 1)[1])))
                       .convert("RGBA"))[:, :, 3] > 40
    return shown, kernel


def mask_mismatch(a, b, reach: int = 2) -> float:
    """The share of ``a``'s ink farther than ``reach`` px from ``b``'s."""
    import numpy as np

    grown = b.copy()
    height, width = b.shape
    for dy in range(-reach, reach + 1):
        for dx in range(-reach, reach + 1):
            shifted = np.zeros_like(b)
            shifted[max(dy, 0):height + min(dy, 0), max(dx, 0):width + min(dx, 0)] = \
                b[max(-dy, 0):height + min(-dy, 0), max(-dx, 0):width + min(-dx, 0)]
            grown |= shifted
    return float((a & ~grown).sum() / max(1, a.sum()))
