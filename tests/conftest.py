"""Fixtures shared by the tests: one fresh live figure of each widget, closed
after the test (a test module may define its own under the same name)."""

import matplotlib

matplotlib.use("Agg")

import pytest  # noqa: E402

from splinekit import widgets  # noqa: E402


def _live_figure(name: str, cls_name: str):
    @pytest.fixture(name=name)
    def fixture():
        live = getattr(widgets, cls_name)()
        yield live
        live.close()

    return fixture


editor = _live_figure("editor", "CurveEditor")
explorer = _live_figure("explorer", "BlendingExplorer")
comparison = _live_figure("comparison", "SamplingComparison")
arclength = _live_figure("arclength", "ArcLengthExplorer")
motion = _live_figure("motion", "MotionCurveEditor")
camera = _live_figure("camera", "CameraPath")
