"""Fixtures shared by the tests: one fresh live figure of each widget
(named as in :data:`tests.helpers.widgets.WIDGETS`), closed after the test
(a test module may define its own under the same name); hypothesis without
a deadline."""

import matplotlib

matplotlib.use("Agg")

import pytest  # noqa: E402
from hypothesis import settings  # noqa: E402

from tests.helpers.widgets import WIDGETS  # noqa: E402

# no property test may fail because the host is busy: no time limit per example
settings.register_profile("splinekit", deadline=None)
settings.load_profile("splinekit")


def _live_figure(name: str, cls: type):
    @pytest.fixture(name=name)
    def fixture():
        live = cls()
        yield live
        live.close()

    return fixture


for _name, _cls in WIDGETS:
    globals()[_name] = _live_figure(_name, _cls)
