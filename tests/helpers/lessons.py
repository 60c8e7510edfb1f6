"""The lesson notebooks, and which of them the browser tests run.

:data:`LESSON_NOTEBOOKS` are every ``NN_*.ipynb`` below lessons/ (an
edition in another language in a folder of its own, e.g.
``de/00_start_here.ipynb``), as paths relative to lessons/.

:data:`BROWSER_LESSONS` are those run in JupyterLab (tests/browser/
test_lessons.py; their figures dragged, slid and chosen by
test_widgets_browser.py): every English lesson, and of each other edition
the fewest lessons that together show every class of live figure the
edition shows. An edition's notebooks hold the English code cells byte for
byte (tests/test_german_edition.py), so its other lessons show the very
figures of their English lessons, with the same arguments, in a language
that a lesson run in the browser shows them in too. Those,
:data:`KERNEL_LESSONS`, run top to bottom in a kernel
(tests/test_lesson_runs.py), held to what the browser's run asserts of a
lesson but the page.
"""

from __future__ import annotations

import pathlib

from tests.browser.jlab import widget_classes

ROOT = pathlib.Path(__file__).resolve().parents[2]
LESSONS = ROOT / "lessons"

LESSON_NOTEBOOKS: list[str] = sorted(
    path.relative_to(LESSONS).as_posix() for path in LESSONS.rglob("[0-9][0-9]_*.ipynb")
    if ".ipynb_checkpoints" not in path.parts
)


def fewest_showing_every_figure(names: list[str]) -> list[str]:
    """Of the lessons ``names``, the fewest (chosen greedily, the earliest of
    equals first) that together show every class of live figure they show,
    in their order."""
    shown = {name: set(widget_classes(LESSONS / name).values()) for name in names}
    missing, chosen = set().union(*shown.values()), []
    while missing:
        best = max(names, key=lambda name: len(shown[name] & missing))
        chosen.append(best)
        missing -= shown[best]
    return [name for name in names if name in chosen]


_EDITIONS = sorted({name.split("/")[0] for name in LESSON_NOTEBOOKS if "/" in name})

BROWSER_LESSONS: list[str] = [name for name in LESSON_NOTEBOOKS if "/" not in name] + [
    name for edition in _EDITIONS
    for name in fewest_showing_every_figure(
        [n for n in LESSON_NOTEBOOKS if n.startswith(edition + "/")])
]

KERNEL_LESSONS: list[str] = [name for name in LESSON_NOTEBOOKS if name not in BROWSER_LESSONS]
