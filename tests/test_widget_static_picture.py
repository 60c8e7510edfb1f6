"""Where no widget frontend runs (GitHub, nbviewer, nbval, nbconvert), a
live figure is one static picture: its cell output holds one ``image/png``
(the whole figure, drawn by Agg) beside the widget view, and nothing else,
whatever the matplotlib backend of the notebook. Executed in a real kernel
without a frontend (nbclient)."""

import ast
import base64
import importlib.util
import io

import nbformat
import numpy as np
import pytest
from nbclient import NotebookClient
from PIL import Image

WIDGET = "application/vnd.jupyter.widget-view+json"


def _execute(cells: list[str]) -> nbformat.NotebookNode:
    notebook = nbformat.v4.new_notebook(cells=[nbformat.v4.new_code_cell(c) for c in cells])
    NotebookClient(notebook, timeout=180, kernel_name="python3").execute()
    return notebook


#: ipympl's backend (``%matplotlib widget``) where a user still has it installed;
#: splinekit does not depend on it.
_IPYMPL = pytest.mark.skipif(importlib.util.find_spec("ipympl") is None,
                             reason="ipympl is not installed (not a dependency)")


@pytest.mark.parametrize("backend", ["inline", "agg", pytest.param("widget", marks=_IPYMPL)])
def test_one_static_picture_per_live_figure_without_a_frontend(backend):
    notebook = _execute([
        f"%matplotlib {backend}",
        "from splinekit.widgets import CameraPath, CurveEditor",
        "editor = CurveEditor()\neditor.widget",
        "camera = CameraPath()\ncamera.widget",
        "editor.move_point(3, (6.0, 4.0))\neditor.widget",
    ])
    pictures = []
    for index, size in ((2, (640, 369)), (3, (900, 440)), (4, (640, 369))):
        outputs = notebook.cells[index].outputs
        assert len(outputs) == 1, [o.get("output_type") for o in outputs]
        (output,) = outputs
        assert output["output_type"] == "execute_result"
        assert WIDGET in output["data"] and "image/png" in output["data"]
        image = Image.open(io.BytesIO(base64.b64decode(output["data"]["image/png"])))
        assert image.size == size
        pixels = np.asarray(image.convert("L"))
        assert (pixels < 128).mean() > 0.002  # axes and curves, not a blank picture
        pictures.append(pixels)
    assert not np.array_equal(pictures[0], pictures[2])  # the moved point shows
    for cell in notebook.cells:
        for output in cell.outputs:
            assert output["output_type"] != "error", output
            assert output.get("name") != "stderr", output


def test_page_drawn_widgets_are_one_whole_static_picture_without_a_frontend():
    """Widgets whose moving parts the page draws (scatters and labels
    among them): the cell output is the widget view and one PNG of the whole
    figure, the same as ``to_png()`` in the kernel."""
    names = ("BlendingExplorer", "SamplingComparison", "ArcLengthExplorer")
    notebook = _execute([
        "%matplotlib inline",
        f"import base64\nfrom splinekit.widgets import {', '.join(names)}",
        *[f"w{k} = {name}()\nw{k}.widget" for k, name in enumerate(names)],
        "[base64.b64encode(w.to_png()).decode() for w in (w0, w1, w2)]",
    ])
    expected = ast.literal_eval(notebook.cells[-1].outputs[0]["data"]["text/plain"])
    for k in range(len(names)):
        outputs = notebook.cells[2 + k].outputs
        assert len(outputs) == 1, [o.get("output_type") for o in outputs]
        data = outputs[0]["data"]
        assert WIDGET in data and "image/png" in data
        shown = np.asarray(Image.open(io.BytesIO(base64.b64decode(data["image/png"]))))
        whole = np.asarray(Image.open(io.BytesIO(base64.b64decode(expected[k]))))
        np.testing.assert_array_equal(shown, whole)
        assert (np.asarray(Image.fromarray(shown).convert("L")) < 128).mean() > 0.002
