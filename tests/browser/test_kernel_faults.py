"""A live figure whose kernel fails, in JupyterLab and headless Chromium.

A CurveEditor with chord-length keys (a curve that is not linear in its
points: every move of a drag goes to the kernel, which sends the curve
back), in a notebook of its own:

- the kernel stopped (SIGSTOP) for about 3 s while a point is dragged, and
  the point let go before it goes on (SIGCONT): within 2.5 s of the stop
  (or of the kernel's last answer, if one was still on its way) the
  page's note says "Waiting for the kernel", the page goes on drawing the
  points it moves itself all the while, and when the kernel answers again
  the note goes and the kernel holds the point where the mouse let it go
  (the page then shows exactly the kernel's state);
- the kernel restarted under the open figure (the server's REST API, as
  JupyterLab's "Restart Kernel" does): the next drag shows "This figure's
  kernel is gone" within 7 s; from then on the page sends nothing, still
  moves the points it draws itself, hides the layers the kernel drew, and
  no JavaScript error reaches the console;
- the page reloaded with the kernel alive (the default CurveEditor, in a
  notebook of its own, saved after a drag): JupyterLab comes back with the
  same kernel and, without the cell run again, the figure is live again,
  the point where it was let go, and a second drag reaches the kernel.

The times measured are printed at the end of the run (``MEASUREMENTS``).
"""

from __future__ import annotations

import json
import math
import os
import signal
import threading
import time
import urllib.request

import pytest

from . import jlab, live, rates
from .conftest import MEASUREMENTS, new_page

CELLS = [
    "import numpy as np\nimport splinekit as sk\n"
    "from splinekit.widgets import CurveEditor, EditorKind\n"
    "def chord_times(p):\n"
    "    return np.concatenate([[0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), axis=1))])\n"
    "CHORDAL = EditorKind('Catmull-Rom, chord-length keys',\n"
    "                    lambda p, *_: sk.CatmullRom(p, times=chord_times(p)), linear=False)",
    "editor = CurveEditor(kinds={'chordal': CHORDAL})\neditor.set_kind('chordal')\neditor.widget",
]

WAITING = "Waiting for the kernel"
GONE = "This figure's kernel is gone"

#: The note says the kernel keeps the page waiting within this many seconds
#: of the stop (the page's line comes after a message unanswered 2 s), or of
#: the last answer still on its way then (on a busy host it arrives later).
WAITING_WITHIN_S = 2.5
#: The note says the kernel is gone within this many seconds of the press
#: of the first drag after the restart (unanswered 6 s, or a closed comm: at once).
GONE_WITHIN_S = 7.0
#: The kernel stopped this long (at least until 0.2 s after the release);
#: the drag goes on for LET_GO_S after the stop, then the point is let go
#: (the kernel still stopped).
STOPPED_S = 3.3
STOP_AFTER_S = 1.0
LET_GO_S = 2.9

#: In the page: the note's text as it changes, the count of the kernel's
#: answers as it grows (per frame), and per drawn frame of the canvas of
#: what moves, the points the page shows (``root.__faults``);
#: times are ms since the epoch (``performance.timeOrigin + now``).
RECORDER = """(root) => {
    if (root.__faults) { root.__faults.reset(); return; }
    const figure = root.closest('.splinekit-figure') || root.parentElement;
    const clock = () => performance.timeOrigin + performance.now();
    const noteText = () => {
        const note = figure.querySelector('.splinekit-note');
        return !note || note.hidden ? '' : note.textContent.trim();
    };
    const rec = root.__faults = {notes: [], frames: [], acks: [], marked: false};
    const acks = () => root.__splinekit.stats.acks;
    rec.reset = () => { rec.notes = [[clock(), noteText()]]; rec.frames = [];
                        rec.acks = [[clock(), acks()]]; };
    rec.reset();
    const look = () => {
        const text = noteText();
        if (text !== rec.notes[rec.notes.length - 1][1]) rec.notes.push([clock(), text]);
    };
    new MutationObserver(look).observe(figure, {subtree: true, childList: true,
                                                characterData: true, attributes: true});
    const ctx = root.querySelector('.splinekit-live-overlay').getContext('2d');
    for (const name of ['stroke', 'fill']) {
        const original = ctx[name];
        ctx[name] = function (...args) { rec.marked = true; return original.apply(this, args); };
    }
    const tick = () => {
        look();
        if (acks() !== rec.acks[rec.acks.length - 1][1]) rec.acks.push([clock(), acks()]);
        if (rec.marked) {
            rec.marked = false;
            rec.frames.push([clock(), JSON.stringify(root.__splinekit.snapshot().points)]);
        }
        requestAnimationFrame(tick);
    };
    requestAnimationFrame(tick);
}"""


@pytest.fixture(scope="module")
def faults(browser, lab):
    jlab.write_notebook(lab.root / "kernel_faults.ipynb", CELLS)
    context, page = new_page(browser)
    page.console_errors = []
    page.on("console", lambda message: page.console_errors.append(
        f"{message.text} ({message.location.get('url', '')})") if message.type == "error"
        else None)
    try:
        live.open_and_run(page, lab, "kernel_faults.ipynb")
        yield page
    finally:
        jlab.shutdown_kernel(page)
        context.close()


def _figure(page):
    return jlab.figures(jlab.cell(page, 1)).first


def _point_css(page, figure, index: int) -> tuple[float, float]:
    geo = live.geometry(page, "editor")
    canvas = jlab.event_canvas(figure)
    canvas.scroll_into_view_if_needed()
    return live._to_css(geo, canvas.bounding_box(), geo["targets"][0]["pixels"][index])


def _path(start, end, seconds: float, rate: float = 60.0) -> list[tuple[float, float]]:
    """From ``start`` to ``end`` (page px) in ``seconds``, circling the
    straight way (radius up to 20 px), so that every move is a new place."""
    count = int(seconds * rate)
    path = []
    for k in range(1, count + 1):
        f = k / count
        radius = 20 * math.sin(math.pi * f)
        angle = 6 * math.pi * f
        path.append((start[0] + f * (end[0] - start[0]) + radius * math.sin(angle),
                     start[1] + f * (end[1] - start[1]) + radius * (1 - math.cos(angle)) / 2))
    return path


def _first(notes, after: float, test) -> float | None:
    """When (s since the epoch) the note first read something ``test`` accepts after ``after``."""
    for stamp, text in notes:
        if stamp / 1000 >= after and test(text):
            return stamp / 1000
    return None


def _note_at(notes, moment: float) -> str:
    """What the note read at ``moment`` (s since the epoch)."""
    text = ""
    for stamp, seen in notes:
        if stamp / 1000 > moment:
            break
        text = seen
    return text


def test_a_kernel_stopped_mid_drag(faults):
    page = faults
    figure = _figure(page)
    live.settle(page, figure, "editor", "opening", timeout=15)
    assert jlab.note_text(figure) == ""
    pid = jlab.kernel_value(page, "", "__import__('os').getpid()")
    index = 3
    start = _point_css(page, figure, index)
    end = (start[0] + 45, start[1] - 30)
    box = jlab.event_canvas(figure).bounding_box()
    x0, y0 = box["x"] + start[0], box["y"] + start[1]
    path = _path((x0, y0), (box["x"] + end[0], box["y"] + end[1]), STOP_AFTER_S + LET_GO_S)
    figure.evaluate(RECORDER)
    errors_before = len(page.console_errors) + len(page.errors)
    times: dict[str, float] = {}

    released = threading.Event()

    def stop_and_go():
        time.sleep(STOP_AFTER_S)
        times["stop"] = time.time()
        os.kill(pid, signal.SIGSTOP)
        released.wait(timeout=60)  # the point let go while the kernel is stopped
        time.sleep(max(0.2, times["stop"] + STOPPED_S - time.time()))
        os.kill(pid, signal.SIGCONT)
        times["cont"] = time.time()

    page.mouse.move(x0, y0)
    page.mouse.down()
    times["press"] = time.time()
    stopper = threading.Thread(target=stop_and_go)
    stopper.start()
    try:
        rates.mouse_moves(page, path)
        page.mouse.up()
        times["release"] = time.time()
    finally:
        released.set()
        stopper.join(timeout=60)
        os.kill(pid, signal.SIGCONT)  # whatever happened, the kernel goes on
    assert times["stop"] < times["release"] < times["cont"], times
    # the kernel answers again, the page shows its state: the point where it was let go
    live.settle(page, figure, "editor", "the kernel's return", timeout=30)
    seen = figure.evaluate("(root) => root.__faults")
    notes, frames = seen["notes"], seen["frames"]
    waiting = _first(notes, times["stop"], lambda text: text.startswith(WAITING))
    gone_note = _first(notes, times["press"], lambda text: text.startswith(GONE))
    cleared = (_first(notes, waiting, lambda text: text == "") if waiting is not None else None)
    stopped = [json.loads(points) for stamp, points in frames
               if times["stop"] <= stamp / 1000 <= times["release"]]
    after_waiting = [points for stamp, points in frames
                     if waiting is not None and waiting <= stamp / 1000 <= times["release"]]
    answers = [stamp / 1000 for stamp, _ in seen["acks"][1:]]
    last_answer = max([t for t in answers if t < times["cont"]], default=None)
    moved = _point_css(page, figure, index)
    miss = max(abs(moved[0] - end[0]), abs(moved[1] - end[1]))
    numbers = {
        "stopped_s": round(times["cont"] - times["stop"], 2),
        "waiting_note_after_stop_s": None if waiting is None else round(waiting - times["stop"], 2),
        # the kernel's answers on their way when it stopped still arrive
        "last_answer_after_stop_s": None if last_answer is None
        else round(last_answer - times["stop"], 2),
        "note_gone_after_cont_s": None if cleared is None else round(cleared - times["cont"], 2),
        "released_before_cont_s": round(times["cont"] - times["release"], 2),
        "frames_while_stopped": len(stopped),
        "distinct_points_while_stopped": len({json.dumps(p) for p in stopped}),
        "frames_after_the_note": len(set(after_waiting)),
        "release_miss_px": round(miss, 2),
        "notes": [[round(stamp / 1000 - times["press"], 2), text[:40]] for stamp, text in notes],
    }
    MEASUREMENTS["kernel stopped 3 s mid-drag"] = json.dumps(numbers)
    assert _note_at(notes, times["stop"]) == "", (
        f"the note said something before the kernel stopped: {numbers}")
    assert waiting is not None, f"no '{WAITING}' while the kernel was stopped: {numbers}"
    # counted from the stop, or from the last answer that was already on its
    # way then (before it arrives the page cannot know the kernel stopped)
    known = max(times["stop"], last_answer or times["stop"])
    assert waiting - known <= WAITING_WITHIN_S, numbers
    assert gone_note is None, f"the kernel counted as gone after a 3 s stop: {numbers}"
    # the page went on drawing what it moves itself, also while it said it waits
    assert numbers["distinct_points_while_stopped"] >= 5, numbers
    assert numbers["frames_after_the_note"] >= 2, numbers
    assert cleared is not None, f"the note stayed after the kernel went on: {numbers}"
    assert jlab.note_text(figure) == ""
    # the kernel holds the point where the mouse let it go (while it was stopped)
    assert miss < 2.5, f"the point ended {miss:.1f} px from the release: {numbers}"
    assert jlab.kernel_value(page, "", "editor.message") == ""
    assert len(page.console_errors) + len(page.errors) == errors_before, (
        page.console_errors, page.errors)


def _restart(lab, kernel_id: str) -> None:
    """Restart the kernel through the server's REST API."""
    request = urllib.request.Request(
        f"{lab.url}/api/kernels/{kernel_id}/restart", data=b"", method="POST",
        headers={"Authorization": f"token {lab.token}"})
    with urllib.request.urlopen(request, timeout=90) as answer:
        assert answer.status == 200, answer.status


def test_a_kernel_restarted_under_an_open_figure(faults, lab):
    page = faults
    figure = _figure(page)
    live.settle(page, figure, "editor", "the previous test", timeout=15)
    # the layers of the kernel's data that follow the points, shown now (the curve)
    kernel_layers = jlab.kernel_value(
        page, "_browser_scene, _browser_update, _ = editor.page_state()",
        "[l['id'] for l in _browser_scene['layers'] if l['source'] == 'data' "
        "and l['target'] is not None and _browser_update['visible'][l['id']]]")
    shown = {layer["id"]: layer["visible"] for layer in live.page_snapshot(figure)["layers"]}
    assert kernel_layers and all(shown[key] for key in kernel_layers), (kernel_layers, shown)
    old_pid = jlab.kernel_value(page, "", "__import__('os').getpid()")
    where = _page_points(page, figure)
    kernel_id = page.evaluate(
        "() => window.jupyterapp.shell.currentWidget.sessionContext.session.kernel.id")
    page.console_errors.clear()
    page.errors.clear()
    figure.evaluate(RECORDER)
    _restart(lab, kernel_id)
    jlab.wait_for_kernel(page, timeout=90)
    assert jlab.kernel_value(page, "", "__import__('os').getpid()") != old_pid
    assert jlab.kernel_value(page, "", "'editor' in globals()") is False  # a new kernel
    page.wait_for_timeout(500)
    a = where(3)
    b = (a[0] + 40, a[1] + 25)
    pressed = time.time()
    jlab.drag(page, figure, a, b, steps=30, pause_ms=40)
    gone_at = None
    while time.time() - pressed < GONE_WITHIN_S + 3:
        if jlab.note_text(figure).startswith(GONE):
            gone_at = time.time()
            break
        page.wait_for_timeout(50)
    seen = figure.evaluate("(root) => root.__faults")
    numbers = {"gone_note_after_press_s": None if gone_at is None else round(gone_at - pressed, 2),
               "notes": [[round(stamp / 1000 - pressed, 2), text[:40]]
                         for stamp, text in seen["notes"]]}
    assert gone_at is not None, f"no '{GONE}' after the restart: {numbers}"
    numbers["gone_note_after_press_s"] = round(gone_at - pressed, 2)
    # from then on: nothing sent, the page's own layers still follow a drag,
    # the kernel's hidden
    sent = figure.evaluate("(root) => root.__splinekit.stats.sent")
    before = live.page_snapshot(figure)["points"]
    c = where(1)
    jlab.drag(page, figure, c, (c[0] - 30, c[1] + 20), steps=15, pause_ms=30)
    page.wait_for_timeout(500)
    after = live.page_snapshot(figure)
    numbers["sent_after_gone"] = figure.evaluate("(root) => root.__splinekit.stats.sent") - sent
    numbers["kernel_layers_shown"] = [layer["id"] for layer in after["layers"]
                                      if layer["id"] in kernel_layers and layer["visible"]]
    numbers["console_errors"] = page.console_errors[:5]
    numbers["page_errors"] = page.errors[:5]
    MEASUREMENTS["kernel restarted under an open figure"] = json.dumps(numbers)
    assert gone_at - pressed <= GONE_WITHIN_S, numbers
    assert jlab.note_text(figure).startswith(GONE), numbers
    assert after["points"] != before, "after the kernel went, a drag did not move the point"
    assert numbers["sent_after_gone"] == 0, numbers
    assert numbers["kernel_layers_shown"] == [], numbers
    assert not page.console_errors and not page.errors, numbers


def _page_points(page, figure):
    """``where(index)``: where point ``index`` is on the event canvas (CSS
    px), from the points the page shows and the axes' mapping the kernel
    has now (data to figure pixels, linear per axis), for when no kernel
    can say it any more."""
    import numpy as np

    geo = live.geometry(page, "editor")
    target = geo["targets"][0]
    data, pixels = np.array(target["points"]), np.array(target["pixels"])
    fits = [np.polyfit(data[:, k], pixels[:, k], 1) for k in (0, 1)]

    def where(index: int) -> tuple[float, float]:
        snapshot = live.page_snapshot(figure)["points"][target["name"]]
        x, y = (float(np.polyval(fits[k], snapshot[index][k])) for k in (0, 1))
        canvas = jlab.event_canvas(figure)
        canvas.scroll_into_view_if_needed()
        return live._to_css(geo, canvas.bounding_box(), (x, y))

    return where


#: The default editor (its drags the page draws itself: the kernel hears the release).
RELOAD_CELLS = ["from splinekit.widgets import CurveEditor",
                "editor = CurveEditor()\neditor.widget"]


def _drag_and_hold(page, figure, index: int, offset: tuple[float, float]) -> list[float]:
    """Drag point ``index`` by ``offset`` (CSS px) and let go; once the
    kernel has it, the point the kernel holds (within 2.5 px of the release)."""
    start = _point_css(page, figure, index)
    end = (start[0] + offset[0], start[1] + offset[1])
    jlab.drag(page, figure, start, end, steps=15, pause_ms=30)
    live.settle(page, figure, "editor", "a drag", timeout=30)
    held = _point_css(page, figure, index)
    miss = max(abs(held[0] - end[0]), abs(held[1] - end[1]))
    assert miss < 2.5, f"the point ended {miss:.1f} px from the release"
    return live.geometry(page, "editor")["targets"][0]["points"][index]


def test_a_page_reload_with_the_kernel_alive(browser, lab):
    name = "page_reload.ipynb"
    jlab.write_notebook(lab.root / name, RELOAD_CELLS)
    context, page = new_page(browser)
    page.console_errors = []
    page.on("console", lambda message: page.console_errors.append(
        f"{message.text} ({message.location.get('url', '')})") if message.type == "error"
        else None)
    try:
        live.open_and_run(page, lab, name)
        figure = _figure(page)
        live.settle(page, figure, "editor", "opening", timeout=15)
        pid = jlab.kernel_value(page, "", "__import__('os').getpid()")
        index = 1
        released = _drag_and_hold(page, figure, index, (40, -25))
        page.evaluate("() => window.jupyterapp.commands.execute('docmanager:save')")
        page.wait_for_function(
            "() => !window.jupyterapp.shell.currentWidget.context.model.dirty")
        started = time.time()
        page.reload()
        page.wait_for_function("() => window.jupyterapp && window.jupyterapp.shell",
                               timeout=90_000)
        page.evaluate("async () => { await window.jupyterapp.restored; }")
        jlab.open_notebook(page, lab, name)  # the notebook JupyterLab brought back
        assert jlab.kernel_value(page, "", "__import__('os').getpid()") == pid
        figure = _figure(page)
        figure.wait_for(timeout=60_000)
        page.wait_for_function(
            "(root) => !!(root.__splinekit && root.__splinekit.snapshot)",
            arg=figure.element_handle(), timeout=60_000)
        live.settle(page, figure, "editor", "the reload", timeout=30)
        back_s = time.time() - started
        kernel = jlab.kernel_value(page, "", "_browser_live(editor)")["points"]
        shown = live.page_snapshot(figure)["points"]
        held = live.geometry(page, "editor")["targets"][0]["points"][index]
        MEASUREMENTS["page reload, kernel alive"] = json.dumps(
            {"live_again_after_reload_s": round(back_s, 2), "released": released})
        assert shown == kernel, (shown, kernel)
        assert held == released, (held, released)
        # a second drag after the reload: the kernel holds the new release
        again = _drag_and_hold(page, figure, index, (-30, 35))
        assert again != released
        assert live.page_snapshot(figure)["points"] == jlab.kernel_value(
            page, "", "_browser_live(editor)")["points"]
        assert jlab.kernel_value(page, "", "editor.message") == ""
        assert not page.console_errors and not page.errors, (page.console_errors, page.errors)
    finally:
        jlab.shutdown_kernel(page)
        context.close()
