"""Where no widget frontend runs (GitHub, nbviewer, nbval, nbconvert), a
live figure is one static picture: its cell output holds one ``image/png``
(the whole figure, drawn by Agg) beside the widget view, and nothing else,
whatever the matplotlib backend of the notebook. Executed in a real kernel
without a frontend (nbclient)."""

import base64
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


@pytest.mark.parametrize("backend", ["inline", "widget"])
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
