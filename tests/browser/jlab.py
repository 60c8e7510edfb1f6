"""Driving JupyterLab from Playwright like a student: open, run, look, drag.

Everything here talks to the page the way a student's browser does (DOM,
mouse, keyboard); :func:`kernel_value` additionally asks the notebook's own
kernel a question (where a control point is on the canvas, what the widget's
state is), over the same connection the notebook uses.
"""

from __future__ import annotations

import ast
import json
import pathlib
import re
import time
from dataclasses import dataclass

import nbformat

ERROR_MARKERS = ("Error displaying widget", "model not found")

#: A live figure's message line (page.js; ``.error`` while it reports an error).
MESSAGE_LINE = ".splinekit-message"

#: The page's own lines about the kernel (waiting for it, gone) and notices.
NOTE_LINE = ".splinekit-note"

#: A cell that shows a live figure ends with ``name.widget``.
_DISPLAY = re.compile(r"^([A-Za-z_]\w*)\.widget\s*$")


# -- notebooks on disk ------------------------------------------------------------
@dataclass(frozen=True)
class Display:
    """A code cell of a notebook that displays ``name.widget``."""

    cell: int
    name: str


def widget_displays(path: pathlib.Path) -> list[Display]:
    """The cells of the notebook at ``path`` whose last line is ``name.widget``."""
    try:
        notebook = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return []
    found = []
    for index, cell in enumerate(notebook.get("cells", [])):
        if cell.get("cell_type") != "code":
            continue
        source = cell.get("source", "")
        lines = [line for line in "".join(source).splitlines() if line.strip()]
        match = _DISPLAY.match(lines[-1]) if lines else None
        if match:
            found.append(Display(index, match.group(1)))
    return found


def widget_classes(path: pathlib.Path) -> dict[str, str]:
    """The class of each live figure the notebook at ``path`` displays:
    ``{name: class}`` for each :func:`widget_displays` name, from the code
    cell that makes it (``name = Class(...)``; ``"?"`` where none does)."""
    notebook = json.loads(path.read_text(encoding="utf-8"))
    code = "\n".join("".join(cell.get("source", "")) for cell in notebook.get("cells", [])
                     if cell.get("cell_type") == "code")
    classes = {}
    for display in widget_displays(path):
        made = re.findall(rf"^{re.escape(display.name)}\s*=\s*([A-Za-z_]\w*)\(", code, re.M)
        classes[display.name] = made[-1] if made else "?"
    return classes


def write_notebook(path: pathlib.Path, cells: list[str]) -> None:
    """A minimal notebook of code cells with the default Python kernel."""
    notebook = {
        "cells": [
            {"cell_type": "code", "execution_count": None, "id": f"cell-{i}",
             "metadata": {}, "outputs": [], "source": source}
            for i, source in enumerate(cells)
        ],
        "metadata": {"kernelspec": {"display_name": "Python 3 (ipykernel)",
                                    "language": "python", "name": "python3"}},
        "nbformat": 4, "nbformat_minor": 5,
    }
    path.write_text(json.dumps(notebook, indent=1), encoding="utf-8")


# -- the lab -----------------------------------------------------------------------
def open_notebook(page, lab, path: str) -> None:
    """Open ``path`` (relative to the server root) and wait for an idle
    kernel. A page that already shows this JupyterLab opens it there, as a
    student opens the next lesson (close the last one first:
    :func:`close_notebook`); any other page loads JupyterLab first."""
    if page.url.startswith(lab.url) and page.evaluate("() => !!window.jupyterapp"):
        page.evaluate("""(path) => window.jupyterapp.commands.execute(
                             'docmanager:open', {path, factory: 'Notebook'})""", path)
    else:
        page.goto(lab.lab_url(path))
        page.wait_for_function("() => window.jupyterapp && window.jupyterapp.shell",
                               timeout=90_000)
    page.wait_for_function(
        """(path) => { const w = window.jupyterapp.shell.currentWidget;
                       return w && w.context && w.context.path === path
                              && w.node.querySelector('.jp-Cell') !== null; }""",
        arg=path, timeout=90_000)
    wait_for_kernel(page, timeout=90)
    # more room for the notebook: fold the file browser away
    page.evaluate(
        """() => { const shell = window.jupyterapp.shell;
                   if (!shell.leftCollapsed) shell.collapseLeft(); }"""
    )
    mark_cells(page)


def close_notebook(page) -> None:
    """Stop the open notebook's kernel and close it, unsaved (the page stays
    on JupyterLab, ready for :func:`open_notebook`)."""
    shutdown_kernel(page)
    page.evaluate("""() => { const w = window.jupyterapp.shell.currentWidget;
                             if (w) w.dispose(); }""")


def mark_cells(page) -> int:
    """Give every cell node a ``data-test-cell`` attribute with its index."""
    return page.evaluate(
        """() => { const cells = window.jupyterapp.shell.currentWidget.content.widgets;
                   cells.forEach((c, i) => c.node.setAttribute('data-test-cell', String(i)));
                   return cells.length; }"""
    )


def cell(page, index: int):
    """The locator of cell ``index`` of the open notebook."""
    return page.locator(f'.jp-NotebookPanel [data-test-cell="{index}"]')


def _kernel_status(page) -> str:
    return page.evaluate(
        """() => {
            const w = window.jupyterapp.shell.currentWidget;
            const k = w && w.sessionContext && w.sessionContext.session
                && w.sessionContext.session.kernel;
            return k ? k.status : 'none';
        }"""
    )


def wait_for_kernel(page, timeout: float = 90) -> None:
    """Wait until the open notebook's kernel is idle; a notebook without
    kernel metadata asks which kernel to start: the default is taken."""
    deadline = time.monotonic() + timeout
    accept = page.locator(".jp-Dialog .jp-mod-accept")
    while _kernel_status(page) != "idle":
        if time.monotonic() > deadline:
            raise AssertionError(f"kernel not idle after {timeout} s ({_kernel_status(page)})")
        if accept.count():
            accept.first.click()
        time.sleep(0.2)


def run_all(page, timeout: float = 180) -> float:
    """Run all cells; wait until every cell has run and the kernel is idle."""
    start = time.monotonic()
    done = page.evaluate(
        """(ms) => Promise.race([
               window.jupyterapp.commands.execute('notebook:run-all-cells').then(() => true),
               new Promise((resolve) => setTimeout(() => resolve(false), ms))])""",
        1000 * timeout)
    if not done:
        raise AssertionError(f"cells still running after {timeout} s")
    wait_for_kernel(page, timeout=max(10.0, timeout - (time.monotonic() - start)))
    page.wait_for_timeout(800)  # let widget views render
    return time.monotonic() - start


def unexecuted_cells(page) -> list[int]:
    """Code cells without an execution count (run-all stopped before them)."""
    return page.evaluate(
        """() => window.jupyterapp.shell.currentWidget.content.widgets
                 .map((c, i) => [c.model.type, c.model.executionCount, i])
                 .filter(([type, count]) => type === 'code' && !count)
                 .map(([, , i]) => i)"""
    )


def notebook_content(page):
    """The open notebook as JupyterLab holds it now (every cell's source and
    outputs), read as nbformat reads a file."""
    content = page.evaluate("() => window.jupyterapp.shell.currentWidget.content.model.toJSON()")
    for cell in content["cells"]:  # fields JupyterLab leaves unset (attachments: null)
        for key in [key for key, value in cell.items() if value is None]:
            del cell[key]
    return nbformat.reads(json.dumps(content), as_version=4)


def cell_errors(page) -> list[str]:
    """Error outputs, tracebacks on stderr and widget display errors, each as
    ``"cell N: text"``."""
    return page.evaluate(
        """(markers) => {
            const found = [];
            for (const node of document.querySelectorAll('.jp-NotebookPanel [data-test-cell]')) {
                const where = 'cell ' + node.getAttribute('data-test-cell') + ': ';
                for (const e of node.querySelectorAll(
                        '.jp-RenderedText[data-mime-type="application/vnd.jupyter.error"]'))
                    found.push(where + e.textContent.slice(0, 600));
                for (const e of node.querySelectorAll(
                        '.jp-RenderedText[data-mime-type="application/vnd.jupyter.stderr"]')) {
                    const text = e.textContent;
                    if (text.includes('Traceback') || /\\w*Error\\b/.test(text))
                        found.push(where + 'stderr: ' + text.slice(0, 600));
                }
                const outputs = node.querySelector('.jp-Cell-outputWrapper');
                const text = outputs ? outputs.innerText : '';
                for (const marker of markers)
                    if (text.includes(marker)) found.push(where + marker);
            }
            return found;
        }""",
        list(ERROR_MARKERS),
    )


def widget_messages(scope) -> list[str]:
    """Error messages the live figures in ``scope`` show in their message
    lines (``div.splinekit-message.error`` with text)."""
    return scope.evaluate(
        """(node, selector) => Array.from(node.querySelectorAll(selector + '.error'))
                               .map(e => e.textContent.trim()).filter(text => text)""",
        MESSAGE_LINE,
    )


def note_text(figure_root) -> str:
    """What the page's note line of a live figure says ("" when hidden);
    ``figure_root`` is the figure's ``div.splinekit-figure`` or anything in
    the output that holds it."""
    return figure_root.evaluate(
        """(node, selector) => {
            const figure = node.closest('.splinekit-figure')
                || node.querySelector('.splinekit-figure') || node;
            const note = figure.querySelector(selector);
            if (!note || note.hidden || getComputedStyle(note).display === 'none') return '';
            return note.textContent.trim();
        }""",
        NOTE_LINE,
    )


def shutdown_kernel(page) -> None:
    """Stop the kernel of the open notebook (closing the tab would leave it running)."""
    try:
        page.evaluate(
            """async () => { const w = window.jupyterapp.shell.currentWidget;
                             if (w && w.sessionContext) await w.sessionContext.shutdown(); }"""
        )
    except Exception:  # the page may already be gone; the server's end stops it then
        pass


def kernel_value(page, code: str, expression: str):
    """Run ``code`` in the notebook's kernel, then return the value of
    ``expression`` (something ``json.dumps`` accepts)."""
    reply = page.evaluate(
        """async ([code, expression]) => {
            const k = window.jupyterapp.shell.currentWidget.sessionContext.session.kernel;
            const future = k.requestExecute({code, silent: true, store_history: false,
                                             user_expressions: {v: expression}});
            const c = (await future.done).content;
            if (c.status !== 'ok') return {error: c.ename + ': ' + c.evalue};
            const v = c.user_expressions.v;
            if (v.status !== 'ok') return {error: v.ename + ': ' + v.evalue};
            return {value: v.data['text/plain']};
        }""",
        [code, f"__import__('json').dumps({expression})"],
    )
    if "error" in reply:
        raise AssertionError(f"kernel: {reply['error']} (asking {expression})")
    return json.loads(ast.literal_eval(reply["value"]))


# -- screenshots -------------------------------------------------------------------
def screenshot_notebook(page, stem: pathlib.Path, max_parts: int = 40) -> list[pathlib.Path]:
    """Screenshots of the whole notebook, one per screenful, top to bottom:
    ``<stem>_p01.png``, ``<stem>_p02.png``, ... Old parts of ``stem`` go first."""
    for old in stem.parent.glob(stem.name + "_p*.png"):
        old.unlink()
    scroll = """(top) => {
        const panel = window.jupyterapp.shell.currentWidget.content.node;
        const all = [panel, ...panel.querySelectorAll('*')];
        const box = all.find(e => e.scrollHeight > e.clientHeight + 4
                             && getComputedStyle(e).overflowY !== 'visible') || panel;
        if (top !== null) box.scrollTop = top;
        // where the last cell ends (the notebook has blank room below it)
        const cells = panel.querySelectorAll('.jp-Cell');
        const last = cells.length ? cells[cells.length - 1].getBoundingClientRect().bottom : 0;
        const end = last - box.getBoundingClientRect().top + box.scrollTop + 20;
        return [box.scrollTop, Math.min(box.scrollHeight, end), box.clientHeight];
    }"""
    parts = []
    top, height, visible = page.evaluate(scroll, 0)
    step = max(visible - 60, 200)  # a little overlap between parts
    box = page.locator(".jp-NotebookPanel").first.bounding_box()
    for number in range(1, max_parts + 1):
        page.wait_for_timeout(60)  # one paint after scrolling
        path = stem.parent / f"{stem.name}_p{number:02d}.png"
        page.screenshot(path=str(path), clip=box)
        parts.append(path)
        if top + visible >= height - 2:
            break
        top, height, visible = page.evaluate(scroll, top + step)
    return parts


# -- figures -----------------------------------------------------------------------
#: A live figure of splinekit (its picture and its page layers).
FIGURES = ".splinekit-live"


def figures(scope):
    """The live figures in ``scope`` (page or locator), in document order:
    ``.splinekit-live``, a picture canvas and the canvas of what moves over
    it (plain matplotlib figures of the lessons are images)."""
    return scope.locator(FIGURES)


def event_canvas(figure):
    """The canvas that receives mouse events: the last one in the figure."""
    return figure.locator("canvas").last


_FINGERPRINT = """(c) => {
    if (!c.width || !c.height) return 'empty';
    const d = new Uint32Array(
        c.getContext('2d').getImageData(0, 0, c.width, c.height).data.buffer);
    let h = 0;
    for (let i = 0; i < d.length; i++) { h = (h + Math.imul(d[i], i + 1)) >>> 0; }
    return c.width + 'x' + c.height + ':' + h;
}"""


def canvas_pixels(page, figure) -> str:
    """A fingerprint of what the figure shows (every pixel): ``WxH:h`` with
    ``h = sum_i (i + 1) * pixel_i mod 2**32``, the pixels read as
    little-endian uint32 RGBA (the same as the kernel's, see live.PROBE), of
    the picture canvas, then, after a ``|``, that of the canvas of what
    moves."""
    canvases = figure.locator("canvas")
    return (canvases.first.evaluate(_FINGERPRINT) + "|"
            + canvases.last.evaluate(_FINGERPRINT))


def canvas_colors(figure) -> dict:
    """Size of the image canvas and how many distinct colours it shows."""
    return figure.locator("canvas").first.evaluate(
        """(c) => {
            if (!c.width || !c.height) return {width: c.width, height: c.height, colors: 0};
            const d = new Uint32Array(
                c.getContext('2d').getImageData(0, 0, c.width, c.height).data.buffer);
            const seen = new Set();
            for (let i = 0; i < d.length && seen.size < 1000; i += 7) seen.add(d[i]);
            return {width: c.width, height: c.height, colors: seen.size};
        }"""
    )


def wait_for_change(page, figure, before: str, timeout: float = 15, settle: float = 0.4) -> str:
    """Wait until the canvas differs from ``before`` and then holds still for
    ``settle`` seconds; return the final fingerprint (``before`` on timeout)."""
    deadline = time.monotonic() + timeout
    last, since = before, time.monotonic()
    while time.monotonic() < deadline:
        now = canvas_pixels(page, figure)
        if now != last:
            last, since = now, time.monotonic()
        elif last != before and time.monotonic() - since >= settle:
            return last
        time.sleep(0.05)
    return last


def drag(page, figure, start: tuple[float, float], end: tuple[float, float],
         steps: int = 12, pause_ms: float = 25) -> None:
    """Press at ``start``, move to ``end`` in ``steps`` moves, release; the
    points are CSS pixels from the top left of the event canvas."""
    canvas = event_canvas(figure)
    canvas.scroll_into_view_if_needed()
    box = canvas.bounding_box()
    x0, y0 = box["x"] + start[0], box["y"] + start[1]
    x1, y1 = box["x"] + end[0], box["y"] + end[1]
    page.mouse.move(x0, y0)
    page.mouse.down()
    for i in range(1, steps + 1):
        f = i / steps
        page.mouse.move(x0 + f * (x1 - x0), y0 + f * (y1 - y0))
        page.wait_for_timeout(pause_ms)
    page.mouse.up()


# -- controls ----------------------------------------------------------------------
#
# page.js draws a live figure's controls itself (PROTOCOL "DOM"):
# div.splinekit-control[data-name][data-kind] with a label.splinekit-label, and
# an input[type=range] + span.splinekit-readout (sliders), a select (menus),
# label > input[type=checkbox] (checkboxes), buttons (toggles).

#: The sliders of a figure (float and int).
SLIDERS = ('.splinekit-control[data-kind="slider"], '
           '.splinekit-control[data-kind="int-slider"]')

#: Half the width of Chromium's thumb of an ``input[type=range]`` (16 px wide).
THUMB_HALF_WIDTH = 8.0


def _label(scope, description: str):
    return scope.page.locator(".splinekit-label",
                              has_text=re.compile(rf"^\s*{re.escape(description)}\s*$"))


def slider(scope, description: str):
    """The slider (``div.splinekit-control``) with label ``description`` in ``scope``."""
    return scope.locator(SLIDERS).filter(has=_label(scope, description)).first


def control(scope, kind: str, description: str):
    """The control of ``kind`` (``menu``, ``checkbox``, ...) labelled ``description``."""
    found = scope.locator(f'.splinekit-control[data-kind="{kind}"]')
    if kind == "checkbox":  # label > input + text: the text is the label's
        return found.filter(has_text=re.compile(rf"^\s*{re.escape(description)}\s*$")).first
    return found.filter(has=_label(scope, description)).first


def slider_labels(scope) -> list[dict]:
    """Name, label, readout and enabled state of each slider in ``scope``."""
    return scope.evaluate(
        """(node, selector) => Array.from(node.querySelectorAll(selector)).map(c => {
            const input = c.querySelector('input[type=range]');
            return {
                name: c.dataset.name || '',
                label: ((c.querySelector('.splinekit-label') || {}).textContent || '').trim(),
                readout: ((c.querySelector('.splinekit-readout') || {}).textContent || '').trim(),
                disabled: !input || input.disabled,
            };
        })""",
        SLIDERS,
    )


def readout(control) -> str:
    """The slider's readout (its value as the page formats it)."""
    return control.locator(".splinekit-readout").inner_text().strip()


def range_input(control):
    """The slider's ``input[type=range]``."""
    return control.locator('input[type="range"]').first


def thumb(control) -> dict:
    """Where the thumb of the slider's range input is: its centre ``x``,
    ``y`` (CSS px of the page), from the input's box, padding and border and
    its ``min``, ``max`` and ``value`` (the thumb's centre travels the content
    box less a thumb's width); with ``left`` and ``right``, the centre's
    places at ``min`` and ``max``, and ``value``, ``min``, ``max``, ``step``."""
    handle = range_input(control)
    handle.scroll_into_view_if_needed()
    found = handle.evaluate(
        """(input) => {
            const box = input.getBoundingClientRect();
            const style = getComputedStyle(input);
            const px = (name) => parseFloat(style[name]) || 0;
            return {x: box.x, y: box.y, width: box.width, height: box.height,
                    inset_left: px('borderLeftWidth') + px('paddingLeft'),
                    inset_right: px('borderRightWidth') + px('paddingRight'),
                    min: parseFloat(input.min || '0'), max: parseFloat(input.max || '100'),
                    value: parseFloat(input.value), step: input.step};
        }""")
    left = found["x"] + found["inset_left"] + THUMB_HALF_WIDTH
    right = found["x"] + found["width"] - found["inset_right"] - THUMB_HALF_WIDTH
    span = found["max"] - found["min"]
    share = (found["value"] - found["min"]) / span if span else 0.0
    return {"x": left + share * (right - left), "y": found["y"] + found["height"] / 2,
            "left": left, "right": right, "value": found["value"], "min": found["min"],
            "max": found["max"], "step": found["step"]}


def press_slider(control, key: str = "ArrowRight", times: int = 5) -> None:
    """Focus the slider's range input and press ``key`` ``times`` times."""
    handle = range_input(control)
    handle.scroll_into_view_if_needed()
    handle.focus()
    for _ in range(times):
        handle.press(key)
        control.page.wait_for_timeout(40)


def dropdowns(scope):
    """The menus (``select``) of the live figures in ``scope``."""
    return scope.locator('.splinekit-control[data-kind="menu"] select')


def checkbox(scope, description: str):
    """The ``input[type=checkbox]`` of the checkbox labelled ``description``."""
    return control(scope, "checkbox", description).locator('input[type="checkbox"]')
