"""Driving JupyterLab from Playwright like a student: open, run, look, drag."""

from __future__ import annotations

import time

ERROR_MARKERS = ("Error displaying widget", "model not found")


def open_notebook(page, lab, path: str) -> None:
    """Open ``path`` (relative to the server root) and wait for an idle kernel."""
    page.goto(lab.lab_url(path))
    page.wait_for_function("() => window.jupyterapp && window.jupyterapp.shell", timeout=90_000)
    page.wait_for_selector(".jp-NotebookPanel .jp-Cell", timeout=90_000)
    # a notebook without kernel metadata asks which kernel to start: take the default
    dialog = page.locator(".jp-Dialog .jp-mod-accept")
    try:
        dialog.wait_for(timeout=1500)
        dialog.click()
    except Exception:  # no dialog: the usual case
        pass
    wait_for_kernel(page, timeout=90)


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
    deadline = time.monotonic() + timeout
    while _kernel_status(page) != "idle":
        if time.monotonic() > deadline:
            raise AssertionError(f"kernel not idle after {timeout} s ({_kernel_status(page)})")
        time.sleep(0.2)


def run_all(page, timeout: float = 180) -> float:
    """Run all cells; wait until none is pending and the kernel is idle."""
    start = time.monotonic()
    page.evaluate("() => window.jupyterapp.commands.execute('notebook:run-all-cells')")
    deadline = start + timeout
    time.sleep(0.5)
    while True:
        pending = page.evaluate(
            """() => Array.from(document.querySelectorAll('.jp-InputArea-prompt'))
                     .filter(e => e.textContent.includes('*')).length"""
        )
        if pending == 0 and _kernel_status(page) == "idle":
            break
        if time.monotonic() > deadline:
            raise AssertionError(f"cells still running after {timeout} s")
        time.sleep(0.3)
    page.wait_for_timeout(800)  # let widget views render
    return time.monotonic() - start


def cell_errors(page) -> list[str]:
    """Texts of error outputs and of widget display errors in the notebook."""
    errors = page.evaluate(
        """() => Array.from(document.querySelectorAll(
                '.jp-NotebookPanel .jp-OutputArea-output[data-mime-type="application/vnd.jupyter.stderr"], '
                + '.jp-NotebookPanel .jp-RenderedText[data-mime-type="application/vnd.jupyter.error"]'))
                .map(e => e.textContent.slice(0, 400))"""
    )
    text = page.inner_text(".jp-NotebookPanel")
    for marker in ERROR_MARKERS:
        if marker in text:
            errors.append(marker)
    return [e for e in errors if "Traceback" in e or "Error" in e or e in ERROR_MARKERS]


def figures(page):
    """The ipympl figures on the page, in document order."""
    return page.locator(".jupyter-matplotlib-figure")


def event_canvas(figure):
    """The canvas that receives mouse events: the last one in the figure."""
    return figure.locator("canvas").last


def canvas_pixels(page, figure) -> str:
    """A fingerprint of what the figure's image canvas shows."""
    return figure.locator("canvas").first.evaluate(
        """(c) => {
            const d = c.getContext('2d').getImageData(0, 0, c.width, c.height).data;
            let h = 0;
            for (let i = 0; i < d.length; i += 16) { h = (h * 31 + d[i]) >>> 0; }
            return c.width + 'x' + c.height + ':' + h;
        }"""
    )
