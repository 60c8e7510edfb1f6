"""Live figures for the lessons (ipywidgets + matplotlib, ipympl in JupyterLab).

Each widget is a plain class: construct it with no arguments for the
lecture's defaults, display ``.widget`` in a notebook, reach the matplotlib
figure as ``.figure``. Event handlers are ordinary methods, so tests drive
them without a browser. Use ``%matplotlib widget`` for mouse dragging; with
any other backend the figure is shown as an image that the sliders update.
"""

from ._base import LiveFigure
from .blending_explorer import BlendingExplorer
from .curve_editor import CURVE_KINDS, CurveEditor

__all__ = ["BlendingExplorer", "CURVE_KINDS", "CurveEditor", "LiveFigure"]
