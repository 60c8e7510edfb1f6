"""Live figures for the lessons (anywidget + matplotlib): one widget per figure.

Each widget is a plain class: construct it with no arguments for the
lecture's defaults, display ``.widget`` in a notebook, reach the matplotlib
figure as ``.figure``. Event handlers are ordinary methods, so tests drive
them without a browser. Any matplotlib backend works (``inline`` or
``widget``): matplotlib draws what stands still, the page draws what moves.

- :class:`CurveEditor`: drag control points of every curve type.
- :class:`BlendingExplorer`: blending functions of a basis matrix at ``t``.
- :class:`SamplingComparison`: uniform parameter, arc length, motion curve.
- :class:`ArcLengthExplorer`: the arc-length table and one lookup, step by step.
- :class:`MotionCurveEditor`: drag the keys of a distance-time curve.
- :class:`CameraPath`: a keyframed camera, three ways to turn it.

The modules of the live layer, one job each (how to build a widget on it:
:mod:`splinekit.widgets.live`):

- ``live``: :class:`LiveFigure`, state -> compute -> show, errors and the
  last good state, the message line, what the page gets (scene, update,
  ``W``, the controls and their values);
- ``layers``: the artists the page draws, each declared once by the
  function that builds its vertices (``W`` from it), their styles;
- ``background``: the Agg picture at the page's resolution, with the data
  -> pixel transforms;
- ``page`` (+ ``page.js``): the anywidget (the figure's one widget, its
  display bundle with the figure's PNG) and the pacing of pictures;
  ``page.js`` in parts (what the page shows, outbox, painter, pointer,
  keyboard, controls), tested with Node's test runner (``tests/js``);
- ``pointer``: pointer and keyboard input as plain methods in data
  coordinates;
- ``controls``: sliders, menus and readouts (plain traitlets objects the
  page draws) bound to the state;
- ``figure``: the matplotlib figure, kept out of pyplot;
- ``editor_kinds``: the curve kinds of the editor, the registry's
  (:mod:`splinekit.kinds`) with what an editor must know of each (linear or
  not, point count rules): :class:`EditorKind`, :data:`CURVE_KINDS`.

``CurveKind`` still imports from here as another name of :class:`EditorKind`,
with a ``DeprecationWarning``: the one ``CurveKind`` is
:class:`splinekit.kinds.CurveKind`.
"""

import warnings

from .arclength_explorer import ArcLengthExplorer
from .blending_explorer import BASES, BlendingExplorer
from .camera_path import METHODS, CameraPath
from .curve_editor import CurveEditor
from .editor_kinds import CURVE_KINDS, EditorKind
from .live import LiveFigure
from .motion_editor import MotionCurveEditor
from .sampling_comparison import MOTIONS, SamplingComparison

__all__ = [
    "ArcLengthExplorer",
    "BASES",
    "BlendingExplorer",
    "CURVE_KINDS",
    "CameraPath",
    "CurveEditor",
    "EditorKind",
    "LiveFigure",
    "METHODS",
    "MOTIONS",
    "MotionCurveEditor",
    "SamplingComparison",
]


def __getattr__(name: str):
    if name == "CurveKind":
        warnings.warn("splinekit.widgets.CurveKind is splinekit.widgets.EditorKind now (the "
                      "one CurveKind is splinekit.kinds.CurveKind)", DeprecationWarning,
                      stacklevel=2)
        return EditorKind
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
