"""Live figures for the lessons (ipywidgets + matplotlib, ipympl in JupyterLab).

Each widget is a plain class: construct it with no arguments for the
lecture's defaults, display ``.widget`` in a notebook, reach the matplotlib
figure as ``.figure``. Event handlers are ordinary methods, so tests drive
them without a browser. Use ``%matplotlib widget`` for mouse dragging; with
any other backend the figure is shown as an image that the sliders update.

- :class:`CurveEditor`: drag control points of every curve type.
- :class:`BlendingExplorer`: blending functions of a basis matrix at ``t``.
- :class:`SamplingComparison`: uniform parameter, arc length, motion curve.
- :class:`ArcLengthExplorer`: the arc-length table and one lookup, step by step.
- :class:`MotionCurveEditor`: drag the keys of a distance-time curve.
- :class:`CameraPath`: a keyframed camera, three ways to turn it.
"""

from ._base import LiveFigure
from .arclength_explorer import ArcLengthExplorer
from .blending_explorer import BASES, BlendingExplorer
from .camera_path import METHODS, CameraPath
from .curve_editor import CURVE_KINDS, CurveEditor
from .motion_editor import MotionCurveEditor
from .sampling_comparison import MOTIONS, SamplingComparison

__all__ = [
    "ArcLengthExplorer",
    "BASES",
    "BlendingExplorer",
    "CURVE_KINDS",
    "CameraPath",
    "CurveEditor",
    "LiveFigure",
    "METHODS",
    "MOTIONS",
    "MotionCurveEditor",
    "SamplingComparison",
]
