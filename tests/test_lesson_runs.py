"""The lessons the browser tests do not run, run top to bottom in a kernel.

``KERNEL_LESSONS`` (tests/helpers/lessons.py) are the German lessons whose
classes of live figure other German lessons show in JupyterLab
(tests/browser/test_lessons.py); their code cells are their English
lessons', byte for byte, which the browser runs too. Each runs in a fresh
kernel started in the lesson's folder, as JupyterLab and nbval start it (so
it speaks German), and is held to what the browser's run asserts of a
lesson, but the page:

- every code cell ran,
- what ``pytest --nbval-lax`` asserts holds: no cell raised, and the cells
  marked ``NBVAL_CHECK_OUTPUT`` print what the committed notebook shows
  (``notebook_check.py``, as the browser's run is checked); this run is the
  lesson's only execution in the default run (nbval's cells of it are
  deselected: marker ``runs_notebook``, see tests/browser/conftest.py),
- no cell shows an error output or a traceback on stderr,
- every cell that displays a live figure shows one (its widget view with its
  picture beside it), and each picture has more than a background colour,
- no live figure shows an error in its message line.
"""

from __future__ import annotations

import io
import json
import re

import nbformat
import numpy as np
import pytest

from tests.browser.jlab import widget_displays
from tests.browser.notebook_check import lax_failures
from tests.helpers.lessons import KERNEL_LESSONS, LESSONS

WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
#: A traceback or an error on stderr (as tests/browser/jlab.py's cell_errors reads it).
STDERR_ERROR = re.compile(r"Traceback|\w*Error\b")

#: Run in the lesson's kernel after its cells: each shown figure's message line.
_MESSAGES = """
def _splinekit_messages(ids):
    import json
    from ipywidgets.widgets.widget import _instances
    found = {}
    for model_id in ids:
        widget = _instances.get(model_id)
        found[model_id] = None if widget is None else dict(widget.message)
    print(json.dumps(found))
_splinekit_messages(%r)
del _splinekit_messages
"""


def _run(name: str) -> tuple[nbformat.NotebookNode, dict]:
    """The lesson executed in a fresh kernel in its folder, and the message
    lines of the figures it shows, by model id."""
    from jupyter_core.utils import run_sync
    from nbclient import NotebookClient

    path = LESSONS / name
    notebook = nbformat.read(path, as_version=4)
    notebook.metadata["kernelspec"] = {"display_name": "Python 3 (ipykernel)",
                                       "language": "python", "name": "python3"}
    client = NotebookClient(notebook, timeout=300, kernel_name="python3", allow_errors=True,
                            resources={"metadata": {"path": str(path.parent)}})
    printed: list[str] = []

    def hear(message):
        if message["header"]["msg_type"] == "stream":
            printed.append(message["content"]["text"])

    with client.setup_kernel():
        for index, cell in enumerate(notebook.cells):
            client.execute_cell(cell, index)
        ids = [output["data"][WIDGET_VIEW]["model_id"] for cell in notebook.cells
               for output in cell.get("outputs", []) if WIDGET_VIEW in output.get("data", {})]
        reply = run_sync(client.kc.execute_interactive)(
            _MESSAGES % (ids,), store_history=False, timeout=60, output_hook=hear)
    assert reply["content"]["status"] == "ok", reply["content"]
    return notebook, json.loads("".join(printed))


def _colors(png: str) -> int:
    """How many colours a base64 PNG holds."""
    import base64

    from matplotlib import image

    pixels = image.imread(io.BytesIO(base64.b64decode(png)), format="png")
    return len(np.unique(pixels.reshape(-1, pixels.shape[-1]), axis=0))


@pytest.mark.parametrize("name", [
    pytest.param(name, id=name.removesuffix(".ipynb"),
                 marks=pytest.mark.runs_notebook(str(LESSONS / name)))
    for name in KERNEL_LESSONS
])
def test_lesson_runs_in_a_kernel(name):
    notebook, messages = _run(name)
    code = [(index, cell) for index, cell in enumerate(notebook.cells)
            if cell.cell_type == "code"]
    unexecuted = [index for index, cell in code if cell.execution_count is None]
    assert not unexecuted, f"{name}: code cells not run: {unexecuted}"
    failures = lax_failures(nbformat.read(LESSONS / name, as_version=4), notebook)
    assert not failures, f"{name}, as nbval-lax checks it:\n" + "\n".join(failures)
    errors = [f"cell {index}: {output.get('ename', '')}: {output.get('evalue', '')}"
              if output.output_type == "error" else f"cell {index}: stderr: {output.text[:600]}"
              for index, cell in code for output in cell.outputs
              if output.output_type == "error" or (
                  output.output_type == "stream" and output.name == "stderr"
                  and STDERR_ERROR.search(output.text))]
    assert not errors, f"{name}: " + "\n".join(errors)
    displays = widget_displays(LESSONS / name)
    assert displays, f"{name} shows no live figure"
    for display in displays:
        shown = [output for output in notebook.cells[display.cell].outputs
                 if WIDGET_VIEW in output.get("data", {}) and "image/png" in output.data]
        assert shown, f"{name}: cell {display.cell} shows no live figure ({display.name})"
        for output in shown:
            colors = _colors(output.data["image/png"])
            assert colors >= 3, f"{name}: {display.name}'s picture has {colors} colours"
    assert messages, f"{name}: no live figure in the kernel"
    failing = {model: message for model, message in messages.items()
               if message is None or (message.get("error") and message.get("text"))}
    assert not failing, f"{name}: live figures missing or showing errors: {failing}"
