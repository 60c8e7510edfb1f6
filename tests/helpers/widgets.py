"""Every live figure of :mod:`splinekit.widgets`, once: the name of its
fixture (tests/conftest.py) and its class."""

from __future__ import annotations

from splinekit import widgets

WIDGETS: tuple[tuple[str, type], ...] = (
    ("editor", widgets.CurveEditor),
    ("explorer", widgets.BlendingExplorer),
    ("comparison", widgets.SamplingComparison),
    ("arclength", widgets.ArcLengthExplorer),
    ("motion", widgets.MotionCurveEditor),
    ("camera", widgets.CameraPath),
)

#: The classes alone, in the same order.
WIDGET_CLASSES: tuple[type, ...] = tuple(cls for _, cls in WIDGETS)
