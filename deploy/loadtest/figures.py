"""The figures a class drags in the load test.

- ``lesson``: lesson 05's CurveEditor (``editor``, a B-spline with its
  control polygon, convex hull, joints and readout). Everything that moves
  is the page's: the curve, polygon and joints as ``W @ P``, the hull
  computed in the page (``follow: "hull"``), so a drag sends the kernel
  the press and the release (and then the ``points`` trait).
- ``kernel``: a CurveEditor with chord-length keys (a Catmull-Rom curve
  whose times are its chord lengths: not linear in its points), so the
  kernel computes the curve and every move of a drag goes to it, as the
  fault tests drag it (``deploy/loadtest/tests/test_faults.py``).
"""

from __future__ import annotations

#: The lesson every student of a class opens and runs (its path in their home).
LESSON = "splinekit/lessons/05_bspline.ipynb"
LESSON_FIGURE = "editor"


def kernel_figure_cell(name: str = "kernel_editor") -> str:
    """A notebook cell that shows a chord-length CurveEditor called ``name``."""
    return (
        "import numpy as np\n"
        "from splinekit.hermite import CatmullRom\n"
        "from splinekit.widgets import CurveEditor, EditorKind\n"
        "def chord_times(p):\n"
        "    return np.concatenate([[0], np.cumsum(np.linalg.norm(np.diff(p, axis=0), "
        "axis=1))])\n"
        "CHORDAL = EditorKind('Catmull-Rom, chord-length keys',\n"
        "                     lambda p, *_: CatmullRom(p, times=chord_times(p)), "
        "linear=False)\n"
        f"{name} = CurveEditor(kinds={{'chordal': CHORDAL}})\n"
        f"{name}.set_kind('chordal')\n"
        f"{name}.widget"
    )


#: ``--figure``: the figure's name in the kernel, and the cell that makes it
#: after the lesson has run (None: the lesson's own)
FIGURES = {
    "lesson": (LESSON_FIGURE, None),
    "kernel": ("kernel_editor", kernel_figure_cell("kernel_editor")),
}
