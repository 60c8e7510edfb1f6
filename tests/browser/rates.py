"""Measuring a live figure in the browser: visible updates a second, input ->
new picture, with real (Playwright) pointer input.

The page is watched, not the widget's own counters:

- a hook on the 2-D context of the figure's overlay canvas (the canvas of
  what moves) notes each redraw that puts pixels there (``stroke`` /
  ``fill``, once per task);
- a ``requestAnimationFrame`` loop counts the frames in which such a redraw
  happened: *visible updates*;
- a ``pointermove`` listener on the window (capture phase, so before the
  widget's own) notes each move's ``event.timeStamp``; its *latency* is the
  time from there to the first redraw after it (the frame is then presented
  at the next vsync, at most 16.7 ms later at 60 Hz, not included).

Mouse moves go out every 16.7 ms on a fixed schedule without waiting for
each to be answered (Playwright's calls are started as tasks of its event
loop, which runs while the test waits for the next slot), so a busy page
cannot slow the mouse down: as a real mouse, it keeps moving.
"""

from __future__ import annotations

import math
import statistics
import time

from . import jlab

#: Installed once per live figure; ``root.__rate.start()`` / ``.stop()``.
HOOKS = """(root) => {
    if (root.__rate) return;
    const over = root.querySelector('.splinekit-live-overlay');
    const ctx = over.getContext('2d');
    const rate = root.__rate = {running: false, inputs: [], draws: [], frames: [],
                                drawn: false, marked: false};
    for (const name of ['stroke', 'fill']) {
        const original = ctx[name];
        ctx[name] = function (...args) {
            if (rate.running && !rate.marked) {
                rate.marked = true;
                rate.drawn = true;
                rate.draws.push(performance.now());
                queueMicrotask(() => { rate.marked = false; });
            }
            return original.apply(this, args);
        };
    }
    window.addEventListener('pointermove', (event) => {
        if (rate.running) rate.inputs.push([event.timeStamp, performance.now()]);
    }, true);
    const tick = (now) => {
        if (rate.drawn) { rate.frames.push(now); rate.drawn = false; }
        if (rate.running) requestAnimationFrame(tick);
    };
    rate.start = () => {
        rate.inputs = []; rate.draws = []; rate.frames = []; rate.drawn = false;
        rate.running = true;
        requestAnimationFrame(tick);
        return performance.now();
    };
    rate.stop = () => {
        rate.running = false;
        return {inputs: rate.inputs, draws: rate.draws, frames: rate.frames,
                now: performance.now()};
    };
}"""


def mouse_moves(page, points, interval: float = 1 / 60) -> int:
    """Move Playwright's mouse through ``points`` (CSS px of the page), one
    every ``interval`` seconds on a fixed schedule, without awaiting each
    move; return how many were sent. (The calls are tasks of the sync API's
    event loop, which runs while ``wait_for_timeout`` waits.)"""
    impl, loop = page._impl_obj, page._loop
    tasks = []
    start = time.perf_counter()
    for k, (x, y) in enumerate(points):
        tasks.append(loop.create_task(impl.mouse.move(x, y, steps=1)))
        wait = (start + (k + 1) * interval - time.perf_counter()) * 1000
        if wait > 0.5:
            page.wait_for_timeout(wait)
    deadline = time.monotonic() + 10
    while not all(task.done() for task in tasks) and time.monotonic() < deadline:
        page.wait_for_timeout(20)
    for task in tasks:
        if task.done() and task.exception() is not None:
            raise task.exception()
    return len(tasks)


def _latencies(inputs: list, draws: list) -> list[float]:
    """For each input ``[timeStamp, handled]``: ms to the first redraw after it."""
    found, j = [], 0
    for stamp, handled in sorted(inputs, key=lambda pair: pair[1]):
        while j < len(draws) and draws[j] < handled:
            j += 1
        if j < len(draws) and draws[j] - handled < 100:
            found.append(draws[j] - stamp)
    return found


def drag_rate(page, figure, start_css: tuple[float, float], duration: float = 2.0,
              radius: float = 40.0) -> dict:
    """Press the mouse at ``start_css`` (CSS px from the figure's top left),
    move it around a circle of ``radius`` CSS px for ``duration`` seconds at
    60 Hz, come back and release; measure what the overlay showed."""
    figure.evaluate(HOOKS)
    canvas = jlab.event_canvas(figure)
    canvas.scroll_into_view_if_needed()
    box = canvas.bounding_box()
    x0, y0 = box["x"] + start_css[0], box["y"] + start_css[1]
    page.mouse.move(x0, y0)
    page.mouse.down()
    sent_before = figure.evaluate("(root) => root.__splinekit.stats.sent")
    drawn_before = figure.evaluate("(root) => [root.__splinekit.stats.draws, "
                                   "root.__splinekit.stats.draw_ms, "
                                   "root.__splinekit.stats.frames]")
    started = figure.evaluate("(root) => root.__rate.start()")
    count = int(duration * 60)
    path = [(x0 + radius * math.sin(2 * math.pi * (k + 1) / count),
             y0 - radius * (1 - math.cos(2 * math.pi * (k + 1) / count))) for k in range(count)]
    moves = mouse_moves(page, path)
    seen = figure.evaluate("(root) => root.__rate.stop()")
    sent = figure.evaluate("(root) => root.__splinekit.stats.sent") - sent_before
    draws, draw_ms, frames_in = figure.evaluate("(root) => [root.__splinekit.stats.draws, "
                                                "root.__splinekit.stats.draw_ms, "
                                                "root.__splinekit.stats.frames]")
    draws, draw_ms = draws - drawn_before[0], draw_ms - drawn_before[1]
    frames_in -= drawn_before[2]
    page.mouse.move(x0, y0)
    page.mouse.up()
    seconds = (seen["now"] - started) / 1000.0
    latency = sorted(_latencies(seen["inputs"], seen["draws"]))
    frames = len(seen["frames"])
    return {
        "seconds": round(seconds, 3),
        "moves_sent": moves,
        "moves_received": len(seen["inputs"]),
        "browser_updates": frames,
        "updates_per_second": round(frames / seconds, 1) if seconds else 0.0,
        "redraws": len(seen["draws"]),
        "latency_ms_median": round(statistics.median(latency), 2) if latency else None,
        "latency_ms_p90": round(latency[int(0.9 * (len(latency) - 1))], 2) if latency else None,
        "page_messages_during_drag": sent,
        "page_draw_ms_mean": round(draw_ms / draws, 2) if draws else None,
        # states the kernel sent during the drag (the curve of a kind the
        # page cannot compute comes with them)
        "kernel_frames": frames_in,
        "kernel_frames_per_second": round(frames_in / seconds, 1) if seconds else 0.0,
    }


def slider_drag_rate(page, figure, control, duration: float = 2.0, sweeps: int = 2,
                     rate_hz: float = 60.0) -> dict:
    """Press the mouse on the handle of the ipywidgets slider ``control``,
    sweep it at ``rate_hz`` between 10 % and 90 % of its track ``sweeps`` times
    back and forth in ``duration`` seconds, release; measure what the
    figure's overlay showed (each value goes to the kernel, which sends the
    new state; the page draws it). ``kernel_frames_per_second``: states the
    page received."""
    figure.evaluate(HOOKS)
    handle = control.locator(".noUi-handle").first
    track = control.locator(".noUi-target").first
    handle.scroll_into_view_if_needed()
    box, knob = track.bounding_box(), handle.bounding_box()
    y = knob["y"] + knob["height"] / 2
    x0 = knob["x"] + knob["width"] / 2
    low, high = box["x"] + 0.1 * box["width"], box["x"] + 0.9 * box["width"]
    page.mouse.move(x0, y)
    page.mouse.down()
    count = int(duration * rate_hz)
    path = []
    for k in range(count):
        phase = (k + 1) / count * sweeps % 1.0  # low -> high -> low per sweep
        f = 2 * phase if phase < 0.5 else 2 - 2 * phase
        path.append((low + f * (high - low), y))
    frames_before = figure.evaluate("(root) => root.__splinekit.stats.frames")
    started = figure.evaluate("(root) => root.__rate.start()")
    moves = mouse_moves(page, path, 1 / rate_hz)
    seen = figure.evaluate("(root) => root.__rate.stop()")
    frames_in = figure.evaluate("(root) => root.__splinekit.stats.frames") - frames_before
    page.mouse.up()
    seconds = (seen["now"] - started) / 1000.0
    latency = sorted(_latencies(seen["inputs"], seen["draws"]))
    frames = len(seen["frames"])
    return {
        "seconds": round(seconds, 3),
        "moves_sent": moves,
        "browser_updates": frames,
        "updates_per_second": round(frames / seconds, 1) if seconds else 0.0,
        "input_to_redraw_ms_median": round(statistics.median(latency), 2) if latency else None,
        "kernel_frames": frames_in,
        "kernel_frames_per_second": round(frames_in / seconds, 1) if seconds else 0.0,
    }
