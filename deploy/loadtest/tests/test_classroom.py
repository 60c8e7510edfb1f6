"""A class at once on the one-machine hub (the ``classroom`` load test).

Not part of the default run (pyproject's addopts deselect the marker); run
it with ``python -m pytest -m classroom`` (about 2.5 minutes here: a hub per
class size, every student runs lesson 05 and drags). It starts
deploy/one-machine's hub on 127.0.0.1 with the dummy authenticator and
checks, for the class sizes this 2-core machine carries, that every
student logs in, gets a server, runs lesson 05 without an error and drags
its CurveEditor with the kernel keeping up (lesson 05's editor draws all
that moves in the page: every message answered, the release within
``RELEASE_WITHIN_MS`` and the point held where the page let it go; a
figure whose kernel hears every move: at least ``USABLE_UPDATES`` answers
a second), and that every process the hub started is gone afterwards.
The numbers themselves come from ``python -m deploy.loadtest``.
"""

from __future__ import annotations

import os

import pytest

from deploy.loadtest.classroom import (
    RELEASE_WITHIN_MS,
    USABLE_UPDATES,
    carried,
    run_class,
    summarize,
)

pytestmark = pytest.mark.classroom

CHROMIUM = os.environ.get("SPLINEKIT_CHROMIUM", "/usr/bin/chromium")


def _check(run: dict, size: int) -> None:
    summary = summarize(run)
    assert summary["ok"] == size, summary["errors"]
    for result in run["results"]:
        assert result.login_to_lesson < 180, result
        assert result.rss_mb > 50, result  # a server and a kernel were measured
        assert result.drag["moves"] > 0 and result.drag["updates"] > 0, result
        assert result.kernel_cpu_s > 0, result
        if result.kind == "kernel":
            assert result.drag["updates"] == result.drag["moves"], result  # all answered
            assert result.drag["held"] is True, result  # the point where it was let go
            if not result.rated:
                assert result.drag["release_ms"] <= RELEASE_WITHIN_MS, result
    rated = [r for r in run["results"] if r.rated]
    if rated:
        assert summary["updates_min"] >= USABLE_UPDATES, summary
    assert carried(summary), summary
    assert run["left_running"] == [], "process groups still running after the hub stopped"


@pytest.mark.parametrize("size", [1, 4, 8])
def test_a_class_logs_in_runs_lesson_05_and_drags(size, tmp_path):
    run = run_class(size, seconds=5.0, work=tmp_path)
    _check(run, size)
    # lesson 05's editor: its page sends the press and the release alone
    assert all(r.drag["move_messages"] == 0 for r in run["results"]), run["results"]


def test_a_class_drags_a_figure_whose_kernel_draws_what_moves(tmp_path):
    run = run_class(4, seconds=5.0, work=tmp_path, figure="kernel")
    _check(run, 4)
    assert all(r.rated and r.drag["interval_ms"] == 0 for r in run["results"])
    assert summarize(run)["updates_min"] >= USABLE_UPDATES


def test_a_student_in_chromium_among_the_class(tmp_path):
    if not os.path.exists(CHROMIUM):
        pytest.skip(f"{CHROMIUM} not found (apt-get install chromium)")
    run = run_class(2, seconds=5.0, work=tmp_path, browsers=1)
    _check(run, 2)
    assert {r.kind for r in run["results"]} == {"browser", "kernel"}
