"""Every lesson, run like a student runs it: JupyterLab, Run All, look.

For each lesson of ``BROWSER_LESSONS`` (tests/helpers/lessons.py: every
English ``NN_*.ipynb`` below lessons/ present at collection time, and the
German lessons that together show every class of live figure the German
edition shows; the other German lessons run in a kernel,
tests/test_lesson_runs.py): open it in JupyterLab (headless Chromium), run
all cells, wait for the kernel to go idle, then check that

- every code cell ran (run-all did not stop at an error),
- what ``pytest --nbval-lax`` asserts holds: no cell raised, and the cells
  marked ``NBVAL_CHECK_OUTPUT`` print what the committed notebook shows
  (``notebook_check.py``); this run is the lesson's only execution in the
  default run (nbval's cells of it are deselected, see conftest.py),
- no cell shows an error output or a traceback on stderr,
- no widget failed to display ("Error displaying widget", "model not found"),
- every live figure drew a picture (a canvas of non-zero size with more
  than a background colour), and there is one per displayed live figure,

and save screenshots of the whole notebook, one per screenful, as
``screenshots/lesson_NN_*_pKK.png`` (``lesson_de_NN_*_pKK.png`` for
``de/NN_*.ipynb``).
"""

from __future__ import annotations

import time

import nbformat
import pytest

from . import jlab
from .conftest import BROWSER_LESSONS, LESSONS, MEASUREMENTS, lesson_stem
from .notebook_check import lax_failures


@pytest.mark.parametrize("name", [
    pytest.param(name, id=name.removesuffix(".ipynb"),
                 marks=[pytest.mark.lesson(name), pytest.mark.runs_notebook(str(LESSONS / name))])
    for name in BROWSER_LESSONS
])
def test_lesson_runs_in_the_browser(name, lessons, screenshots):
    run = lessons.get(name, fresh=True)
    page = run.page
    stem = screenshots / f"lesson_{lesson_stem(name)}"
    start = time.monotonic()
    parts = jlab.screenshot_notebook(page, stem)
    MEASUREMENTS[f"lesson {name}"] = (
        f"open {run.opened:.1f} s, run all {run.seconds:.1f} s, "
        f"{len(parts)} screenshots {time.monotonic() - start:.1f} s")

    if page.errors:  # uncaught errors in the page's JavaScript: reported, not judged
        MEASUREMENTS[f"page errors {name}"] = "; ".join(e[:200] for e in page.errors[:5])
    assert not run.unexecuted, f"{name}: code cells not run: {run.unexecuted}"
    failures = lax_failures(nbformat.read(LESSONS / name, as_version=4), run.notebook)
    assert not failures, f"{name}, as nbval-lax checks it:\n" + "\n".join(failures)
    assert not run.errors, f"{name}: " + "\n".join(run.errors)
    figures = jlab.figures(page)
    count = figures.count()
    displays = jlab.widget_displays(LESSONS / name)
    assert count >= len(displays), (
        f"{name}: {len(displays)} cells display a live figure "
        f"({', '.join(d.name for d in displays)}), only {count} live figures on the page"
    )
    blank = []
    for index in range(count):
        figure = figures.nth(index)
        figure.scroll_into_view_if_needed()
        seen = jlab.canvas_colors(figure)
        if seen["width"] == 0 or seen["height"] == 0 or seen["colors"] < 3:
            blank.append(f"figure {index}: {seen}")
    assert not blank, f"{name}: live figures without a picture: {blank}"
    messages = jlab.widget_messages(page.locator(".jp-NotebookPanel").first)
    assert not messages, f"{name}: widgets show errors: {messages}"
