"""Measuring a live figure in the browser: visible updates a second, input ->
new picture, with real (Playwright) pointer input.

The page is watched, not the widget's own counters:

- hooks on the 2-D contexts of the figure's canvases note each redraw that
  puts pixels there (``stroke`` / ``fill`` / ``fillText`` on the canvas of
  what moves, ``drawImage`` of a new picture on the picture canvas; once
  per task);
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
    const base = root.querySelector('.splinekit-live-base');
    const rate = root.__rate = {running: false, inputs: [], draws: [], frames: [],
                                drawn: false, marked: false};
    const hooks = [[over.getContext('2d'), ['stroke', 'fill', 'fillText']],
                   [base.getContext('2d'), ['drawImage']]];
    for (const [ctx, names] of hooks) for (const name of names) {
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


def _finish(page, tasks, seconds: float = 10.0) -> None:
    """Let the sync API's tasks (input events sent without awaiting each)
    finish, for at most ``seconds``; raise the first one's error."""
    deadline = time.monotonic() + seconds
    while not all(task.done() for task in tasks) and time.monotonic() < deadline:
        page.wait_for_timeout(20)
    for task in tasks:
        if task.done() and task.exception() is not None:
            raise task.exception()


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
    _finish(page, tasks)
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
                                   "root.__splinekit.stats.updates]")
    started = figure.evaluate("(root) => root.__rate.start()")
    count = int(duration * 60)
    path = [(x0 + radius * math.sin(2 * math.pi * (k + 1) / count),
             y0 - radius * (1 - math.cos(2 * math.pi * (k + 1) / count))) for k in range(count)]
    moves = mouse_moves(page, path)
    seen = figure.evaluate("(root) => root.__rate.stop()")
    sent = figure.evaluate("(root) => root.__splinekit.stats.sent") - sent_before
    draws, draw_ms, updates_in = figure.evaluate("(root) => [root.__splinekit.stats.draws, "
                                                "root.__splinekit.stats.draw_ms, "
                                                "root.__splinekit.stats.updates]")
    draws, draw_ms = draws - drawn_before[0], draw_ms - drawn_before[1]
    updates_in -= drawn_before[2]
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
        "kernel_updates": updates_in,
        "kernel_updates_per_second": round(updates_in / seconds, 1) if seconds else 0.0,
    }


#: The page's own counters: kernel updates taken, pictures shown, messages sent.
_STATS = ("(root) => [root.__splinekit.stats.updates, root.__splinekit.stats.images, "
          "root.__splinekit.stats.sent]")


def key_presses(page, target, keys, interval: float = 1 / 60) -> int:
    """Hold the keys of ``keys`` on ``target`` (a locator, focused first): a
    key down every ``interval`` seconds on a fixed schedule, repeated while
    the same key follows (a held key's auto-repeat: key downs without key
    ups), the key let go when another follows and at the end; the downs are
    not awaited one by one. Returns how many key downs were sent."""
    target.focus()
    impl, loop = page._impl_obj, page._loop
    tasks = []
    start = time.perf_counter()
    held = None
    for k, key in enumerate(keys):
        if held is not None and key != held:
            tasks.append(loop.create_task(impl.keyboard.up(held)))
        held = key
        tasks.append(loop.create_task(impl.keyboard.down(key)))
        wait = (start + (k + 1) * interval - time.perf_counter()) * 1000
        if wait > 0.5:
            page.wait_for_timeout(wait)
    if held is not None:
        tasks.append(loop.create_task(impl.keyboard.up(held)))
    _finish(page, tasks)
    return len(keys)


def slider_rate(page, figure, handle, keys) -> dict:
    """Press ``keys`` on a slider's range input (``handle``, focused) at
    60 Hz (a held arrow key) and measure what the figure showed meanwhile:
    every update comes from the kernel (the slider's value goes there, the
    new state comes back)."""
    figure.evaluate(HOOKS)
    handle.scroll_into_view_if_needed()
    before = figure.evaluate(_STATS)
    started = figure.evaluate("(root) => root.__rate.start()")
    presses = key_presses(page, handle, keys)
    seen = figure.evaluate("(root) => root.__rate.stop()")
    return _slider_numbers(started, seen, before, figure.evaluate(_STATS),
                           key_presses=presses)


def _slider_numbers(started, seen, before, after, **inputs) -> dict:
    """What the figure showed while a slider moved, from the rate hooks
    (``started``, ``seen``) and the page's counters before and after."""
    seconds = (seen["now"] - started) / 1000.0
    frames = len(seen["frames"])
    (updates_before, images_before, sent_before), (updates_in, images_in, sent) = before, after
    return {
        "seconds": round(seconds, 3),
        **inputs,
        "browser_updates": frames,
        "updates_per_second": round(frames / seconds, 1) if seconds else 0.0,
        "kernel_updates": updates_in - updates_before,
        "kernel_updates_per_second": round((updates_in - updates_before) / seconds, 1)
        if seconds else 0.0,
        "pictures": images_in - images_before,
        # the messages the page sent meanwhile (the slider's moves, paced)
        "page_messages": sent - sent_before,
    }


def slider_drag_rate(page, figure, control, duration: float = 2.0) -> dict:
    """Drag the thumb of a slider's range input with the mouse at 60 Hz for
    ``duration`` seconds, along its track to the right end and back (a
    student moving it), and measure what the figure showed meanwhile: every
    update comes from the kernel. The thumb is where the input's box, min,
    max and value put it (``jlab.thumb``); a press that moved the slider
    (beside the thumb, not on it) fails."""
    figure.evaluate(HOOKS)
    thumb = jlab.thumb(control)
    x0, y = thumb["x"], thumb["y"]
    right = thumb["right"]
    count = int(duration * 60)
    path = [(x0 + (right - x0) * (1 - abs(1 - 2 * (k + 1) / count)), y) for k in range(count)]
    page.mouse.move(x0, y)
    page.mouse.down()
    pressed = float(jlab.range_input(control).input_value())
    if pressed != thumb["value"]:
        page.mouse.up()
        raise AssertionError(f"pressing the thumb at x={x0:.1f} moved the slider from "
                             f"{thumb['value']} to {pressed}: the thumb is not there")
    before = figure.evaluate(_STATS)
    started = figure.evaluate("(root) => root.__rate.start()")
    moves = mouse_moves(page, path)
    seen = figure.evaluate("(root) => root.__rate.stop()")
    after = figure.evaluate(_STATS)
    page.mouse.up()
    return _slider_numbers(started, seen, before, after, mouse_moves=moves)


# -- the same run's baseline ------------------------------------------------------------------
#
# A rate the page shows depends on the host: on a busy machine Chromium
# delivers fewer of the mouse's moves (43 of 120 in 2 s were seen), and every
# design slows down with it. So no rate is held to an absolute number. What
# separates a broken design from a slow host is the ratio to what an *empty
# page* shows in the same browser, at the same time, for the same input: a
# canvas that draws a dot on each pointer move it receives.

#: The empty page: every pointer move draws at once; the rate hooks count
#: the frames with a new drawing, as on a figure.
EMPTY_PAGE = """<!doctype html><html><body style="margin:0">
<div id="root"><canvas class="splinekit-live-base" width="640" height="480"
 style="position:absolute;left:0;top:0"></canvas><canvas class="splinekit-live-overlay"
 width="640" height="480" style="position:absolute;left:0;top:0;touch-action:none"></canvas></div>
<script>
const over = document.querySelector('.splinekit-live-overlay');
const ctx = over.getContext('2d');
over.addEventListener('pointermove', (event) => {
  ctx.clearRect(0, 0, over.width, over.height);
  ctx.beginPath();
  ctx.arc(event.offsetX, event.offsetY, 4, 0, 2 * Math.PI);
  ctx.fill();
});
</script></body></html>"""


def empty_page_rate(context, duration: float = 2.0, radius: float = 40.0) -> dict:
    """The baseline: the same 60 Hz circular drag as ``drag_rate`` over an
    empty page in a new page of ``context``; its visible updates a second,
    the moves it received and its input -> drawing latency."""
    page = context.new_page()
    try:
        page.set_content(EMPTY_PAGE)
        root = page.locator("#root")
        root.evaluate(HOOKS)
        x0, y0 = 320.0, 300.0
        page.mouse.move(x0, y0)
        page.mouse.down()
        started = root.evaluate("(root) => root.__rate.start()")
        count = int(duration * 60)
        path = [(x0 + radius * math.sin(2 * math.pi * (k + 1) / count),
                 y0 - radius * (1 - math.cos(2 * math.pi * (k + 1) / count)))
                for k in range(count)]
        moves = mouse_moves(page, path)
        seen = root.evaluate("(root) => root.__rate.stop()")
        page.mouse.up()
    finally:
        page.close()
    seconds = (seen["now"] - started) / 1000.0
    latency = sorted(_latencies(seen["inputs"], seen["draws"]))
    return {
        "seconds": round(seconds, 3),
        "moves_sent": moves,
        "moves_received": len(seen["inputs"]),
        "updates_per_second": round(len(seen["frames"]) / seconds, 1) if seconds else 0.0,
        "latency_ms_median": round(statistics.median(latency), 2) if latency else None,
    }


def against_baseline(context, measure, floor: float, key: str = "updates_per_second",
                     rounds: int = 3, baseline: dict | None = None,
                     latency_margin_ms: float | None = None) -> tuple[dict, list[dict]]:
    """Run ``measure()`` (a dict with ``key``), then the empty page's rate in
    ``context`` (the first round may reuse ``baseline``, one measured
    earlier in the same run); the round passes when ``numbers[key]`` is at
    least ``floor`` times the baseline's updates a second. Up to ``rounds``
    rounds, until one passes, each later one with a fresh baseline (a load
    spike that hit one measurement and not the other does not decide).
    Returns the passing round, or else the best one, with ``baseline``,
    ``ratio``, ``floor``, ``floor_met`` and every round's ratio in
    ``ratios`` (``assert numbers["floor_met"], numbers``), and every round
    measured (assert what they show on each). With
    ``latency_margin_ms`` a round also needs a median latency at most that
    much above the empty page's."""
    best, ratios, tried = None, [], []
    for round_ in range(rounds):
        numbers = measure()
        tried.append(numbers)
        if round_ > 0 or baseline is None:
            baseline = empty_page_rate(context)
        reference = baseline["updates_per_second"]
        ratio = numbers[key] / reference if reference else 0.0
        ratios.append(round(ratio, 3))
        met = ratio >= floor
        if latency_margin_ms is not None:
            mine, theirs = numbers.get("latency_ms_median"), baseline["latency_ms_median"]
            met = met and mine is not None and mine <= (theirs or 0.0) + latency_margin_ms
        numbers.update(baseline=baseline, ratio=round(ratio, 3), floor=floor, floor_met=met)
        if best is None or (met, ratio) > (best["floor_met"], best["ratio"]):
            best = numbers
        if numbers["floor_met"]:
            break
    best["ratios"] = ratios
    return best, tried
