"""The load test's parts, without a hub (these run in the default run; the
class itself is ``test_classroom.py``, ``-m classroom``): the websocket
framing, the figure's page against a stand-in kernel, the table and the
sizing rule, the hub's account of what still runs, the entry point."""

from __future__ import annotations

import math
import pathlib
import signal
import subprocess
import sys
import threading

import psutil
import pytest

from deploy.loadtest.classroom import carried, sizing, summarize, table
from deploy.loadtest.figure_page import FigurePage
from deploy.loadtest.hub import Hub
from deploy.loadtest.kernel_page import pack, unpack
from deploy.loadtest.student import StudentResult

ROOT = pathlib.Path(__file__).resolve().parents[3]


# -- the websocket's frames ------------------------------------------------------------
def test_a_message_with_buffers_goes_as_one_binary_frame_and_back():
    message = {"header": {"msg_type": "comm_msg"}, "content": {"data": {"x": 1}},
               "buffers": [b"\x00\x01\x02", b"", b"abc" * 100]}
    assert unpack(pack(message)) == message


def test_a_text_frame_is_a_message_without_buffers():
    assert unpack('{"content": {"a": 1}}') == {"content": {"a": 1}, "buffers": []}


# -- the figure's page -------------------------------------------------------------------
class StandInKernel:
    """The kernel side of one live figure, as the page sees it over the
    socket: it opens widget models, pushes state, and answers the page's
    numbered messages with an ``ack`` (all of them, or only the release);
    the traits the page sets are kept apart (``states``)."""

    def __init__(self, answer: str = "all"):
        self.comm_openers, self.comm_handlers = [], {}
        self.answer = answer
        self.received: list[dict] = []
        self.states: list[tuple[int, dict]] = []  # (messages received before, state)
        self.most_unanswered = 0
        self._unanswered: set[int] = set()

    def open(self, comm: str, state: dict) -> bool:
        message = {"content": {"target_name": "jupyter.widget", "comm_id": comm,
                               "data": {"state": state}}}
        return any(opener(message) for opener in self.comm_openers)

    def push(self, comm: str, state: dict) -> None:
        self.comm_handlers[comm]({"content": {"data": {"method": "update", "state": state}}})

    def comm_send(self, comm: str, data: dict) -> None:
        if data["method"] == "update":  # the page set traits (save_changes)
            assert data["buffer_paths"] == []
            self.states.append((len(self.received), data["state"]))
            return
        assert data["method"] == "custom"
        content = data["content"]
        self.received.append(content)
        if "seq" not in content:
            return
        if content["type"] == "release":
            self._unanswered.clear()  # the page has given up on what was lost
        self._unanswered.add(content["seq"])
        self.most_unanswered = max(self.most_unanswered, len(self._unanswered))
        if self.answer == "all" or content["type"] == "release":
            self._unanswered.discard(content["seq"])
            self.comm_handlers[comm]({"content": {"data": {
                "method": "custom", "content": {"type": "ack", "seq": content["seq"]}}}})


SCENE = {"targets": [{"name": "points", "local": False}], "move_interval_ms": 0}
TARGET = {"comm": "figure", "target": "points", "index": 3, "xy": [1.0, 2.0]}


def _page(kernel: StandInKernel, scene: dict = SCENE) -> FigurePage:
    page = FigurePage(kernel)
    assert not kernel.open("slider", {"_model_name": "FloatSliderModel", "value": 1.0})
    assert kernel.open("figure", {"scene": scene, "update": {}, "image_meta": {"version": 0}})
    return page


def test_the_page_takes_the_figures_model_and_answers_each_picture():
    kernel = StandInKernel()
    page = _page(kernel)
    assert list(page.canvases) == ["figure"]
    page.show()
    kernel.push("figure", {"image_meta": {"version": 7}})
    assert kernel.received == [{"type": "view", "dpr": 1, "fit": 1},
                               {"type": "image-ack", "version": 7}]


def test_a_drag_is_press_moves_release_each_answered():
    kernel = StandInKernel()
    numbers = _page(kernel).drag(TARGET, seconds=0.3)
    kinds = [m["type"] for m in kernel.received]
    assert kinds[0] == "press" and kinds[-1] == "release"
    assert set(kinds[1:-1]) == {"move"}
    assert [m["seq"] for m in kernel.received] == list(range(1, len(kinds) + 1))
    assert numbers["moves"] == len(kinds) == numbers["updates"]
    assert math.isfinite(numbers["latency_ms"])
    assert kernel.received[-1]["xy"] == kernel.received[-2]["xy"]  # released where it was


def test_a_kernel_that_does_not_answer_gets_at_most_two_messages():
    kernel = StandInKernel(answer="release")
    page = _page(kernel)
    page.LOST_AFTER = 0.2  # answers lost this long count as none (2 s in the page)
    numbers = page.drag(TARGET, seconds=0.5)
    kinds = [m["type"] for m in kernel.received]
    assert kinds == ["press", "move", "release"]
    assert kernel.most_unanswered == FigurePage.IN_FLIGHT
    assert numbers["moves"] == 3 and numbers["updates"] == 1


POINTS = [[0.0, 0.0], [1.0, 1.0], [2.0, 0.0], [1.0, 2.0], [3.0, 1.0]]


def _figure_state(scene: dict, visible: dict | None = None) -> dict:
    return {"scene": scene, "image_meta": {"version": 0}, "points": {"points": POINTS},
            "update": {"points": {"points": POINTS}, "visible": visible or {}}}


def test_a_target_the_page_draws_without_an_interval_sends_only_the_release():
    kernel = StandInKernel()
    scene = {"targets": [{"name": "points", "local": True}], "move_interval_ms": None,
             "layers": [{"id": "hull", "target": "points", "source": "follow",
                         "follow": "hull"}]}
    page = FigurePage(kernel)
    assert kernel.open("figure", _figure_state(scene))
    assert page.kernel_layers("figure") == []  # the hull follows in the page
    numbers = page.drag(TARGET, seconds=0.2)
    assert [m["type"] for m in kernel.received] == ["press", "release"]
    assert numbers["interval_ms"] is None and numbers["move_messages"] == 0
    # after the release (sent first: there was room), the points as let go
    [(after, state)] = kernel.states
    assert after == 2
    let_go = [list(p) for p in POINTS]
    let_go[3] = kernel.received[-1]["xy"]
    assert state == {"points": {"points": let_go}} and numbers["saved_points"] == let_go
    assert math.isfinite(numbers["release_ms"])


def test_a_target_the_page_draws_with_an_interval_sends_moves_that_far_apart():
    kernel = StandInKernel()
    scene = {"targets": [{"name": "points", "local": True}], "move_interval_ms": 100}
    page = FigurePage(kernel)
    assert kernel.open("figure", _figure_state(scene))
    page.drag(TARGET, seconds=0.55)
    moves = [m for m in kernel.received if m["type"] == "move"]
    assert 3 <= len(moves) <= 6  # every 0.1 s, not 60 a second


def test_a_layer_of_the_kernels_data_makes_every_move_go_once_the_scene_says_so():
    """page.js asks the scene for each move: the kernel starts drawing a
    layer that depends on the points (its scene: ``move_interval_ms`` 0)
    in the middle of a drag, and from then on the moves go."""
    kernel = StandInKernel()
    quiet = {"targets": [{"name": "points", "local": True}], "move_interval_ms": None,
             "layers": [{"id": "curve", "target": "points", "source": "data"}]}
    page = FigurePage(kernel)
    assert kernel.open("figure", _figure_state(quiet, visible={"curve": False}))
    assert page.kernel_layers("figure") == []  # hidden
    timer = threading.Timer(0.3, lambda: kernel.push("figure", {
        "scene": {**quiet, "move_interval_ms": 0},
        "update": {"points": {"points": POINTS}, "visible": {"curve": True}}}))
    timer.start()
    try:
        numbers = page.drag(TARGET, seconds=0.8)
    finally:
        timer.join()
    assert page.kernel_layers("figure") == ["curve"]
    assert numbers["interval_ms"] is None  # at the press
    assert numbers["move_messages"] >= 10  # after the scene changed: as fast as answered


def test_the_page_paces_by_the_models_pacing():
    kernel = StandInKernel(answer="release")
    page = FigurePage(kernel)
    state = _figure_state(SCENE)
    state["pacing"] = {"in_flight": 1, "lost_after_ms": 150}
    assert kernel.open("figure", state)
    assert page.pacing("figure") == (1, 0.15)
    page.drag(TARGET, seconds=0.3)
    # one unanswered at most: the press waits for its answer, no move goes
    assert [m["type"] for m in kernel.received] == ["press", "release"]
    assert kernel.most_unanswered == 1


# -- the table and the rule ----------------------------------------------------------------
def _student(name: str, updates: int, error: str = "") -> StudentResult:
    """A student whose kernel heard every move."""
    return StudentResult(name, login_to_lesson=20.0, rss_mb=280.0, pss_mb=240.0,
                         drag={"moves": 100, "updates": updates, "seconds": 10.0,
                               "interval_ms": 0.0, "held": True, "release_ms": 30.0},
                         kernel_cpu_s=2.0, server_cpu_s=1.0, error=error)


def _page_drawn(name: str, release_ms: float, held: bool = True) -> StudentResult:
    """A student whose page sent the press and the release alone."""
    return StudentResult(name, login_to_lesson=20.0, rss_mb=280.0, pss_mb=240.0,
                         drag={"moves": 2, "updates": 2, "seconds": 10.0, "interval_ms": None,
                               "held": held, "release_ms": release_ms},
                         kernel_cpu_s=0.05, server_cpu_s=0.02)


def _run(size: int, results: list[StudentResult]) -> dict:
    return {"size": size, "results": results, "left_running": [], "drag_s": 10.0,
            "infra_drag_cpu_s": 1.0, "infra_mb": 200.0, "infra_cpu_s": 3.0,
            "harness_cpu_s": 1.0, "wall_s": 60.0, "load_before": (1.0, 1.0, 1.0),
            "load_after": (2.0, 1.5, 1.0)}


def test_a_student_with_an_error_is_not_counted_and_is_named():
    summary = summarize(_run(3, [_student("a", 300), _student("b", 200),
                                 _student("c", 0, error="TimeoutError: no server")]))
    assert summary["ok"] == 2
    assert summary["updates_min"] == 20.0 and summary["updates_median"] == 25.0
    assert summary["errors"] == ["c: TimeoutError: no server"]
    assert summary["kernel_cpu_share"] == pytest.approx(0.2)


def test_the_table_has_a_row_per_class_and_the_rule_scales_the_smallest():
    rows = [summarize(_run(1, [_student("a", 500)])),
            summarize(_run(2, [_student("a", 300), _student("b", 300)]))]
    lines = table(rows).splitlines()
    assert len(lines) == 2 + len(rows)
    assert lines[2].startswith("| 1 | 1 |") and lines[3].startswith("| 2 | 2 |")
    rule = sizing(rows)
    # one student alone: kernel 20 %, server 10 %, hub + proxy 10 % of a core
    assert rule.startswith("one student dragging costs 40 % of a core")
    assert "a class of 30 all dragging at once: 12.0 cores" in rule
    assert sizing([]) == "no measurements"


def test_a_class_is_carried_when_the_kernel_keeps_up_with_what_its_pages_send():
    # pages that send the kernel every move: their answers a second
    assert carried(summarize(_run(2, [_student("a", 300), _student("b", 100)])))
    assert not carried(summarize(_run(2, [_student("a", 300), _student("b", 90)])))
    # pages that draw all that moves: two answers, not a rate; the release's counts
    quick = summarize(_run(2, [_page_drawn("a", 40.0), _page_drawn("b", 150.0)]))
    assert quick["rated"] == 0 and quick["updates_min"] != quick["updates_min"]  # NaN
    assert carried(quick)
    assert "| – / – |" in table([quick])
    assert not carried(summarize(_run(2, [_page_drawn("a", 40.0), _page_drawn("b", 250.0)])))
    # a browser's frames do not stand for the others' releases
    browser = _student("a", 300)
    browser.kind = "browser"
    assert not carried(summarize(_run(2, [browser, _page_drawn("b", 250.0)])))
    assert carried(summarize(_run(2, [browser, _page_drawn("b", 150.0)])))
    # the kernel must hold the point where the page let it go
    assert not carried(summarize(_run(2, [_page_drawn("a", 40.0),
                                          _page_drawn("b", 40.0, held=False)])))
    # a student who did not get through
    assert not carried(summarize(_run(2, [_page_drawn("a", 40.0),
                                          _student("b", 300, error="TimeoutError")])))


# -- the hub's account of what runs ---------------------------------------------------------
def test_the_hub_names_the_process_groups_that_still_run(tmp_path):
    hub = Hub(tmp_path)  # not started: only its account of the groups it noted
    process = subprocess.Popen(["sleep", "60"], start_new_session=True)
    try:
        hub.groups.add(process.pid)
        assert hub.left_running() == [process.pid]
    finally:
        process.kill()
        process.wait(timeout=10)
    assert hub.left_running() == []


def test_a_group_number_that_is_another_programs_by_now_is_left_alone(tmp_path):
    """A noted group none of whose seen processes still runs: its number may
    belong to another program (process numbers come round again)."""
    hub = Hub(tmp_path)
    process = subprocess.Popen(["sleep", "60"], start_new_session=True)
    try:
        hub.groups.add(process.pid)
        hub._members[process.pid] = {(process.pid, 0.0)}  # seen: a process started at 0
        assert hub.left_running() == []
        hub._end(process.pid, signal.SIGTERM)
        assert process.poll() is None  # not ours: still running
        hub._members[process.pid] = {(process.pid, psutil.Process(process.pid).create_time())}
        assert hub.left_running() == [process.pid]
        hub._end(process.pid, signal.SIGTERM)
        assert process.wait(timeout=10) == -signal.SIGTERM
    finally:
        if process.poll() is None:
            process.kill()
            process.wait(timeout=10)


def test_the_entry_point_lists_its_options():
    completed = subprocess.run([sys.executable, "-m", "deploy.loadtest", "--help"], cwd=ROOT,
                               capture_output=True, text=True, timeout=120)
    assert completed.returncode == 0, completed.stderr
    assert completed.stdout.startswith("usage: python -m deploy.loadtest")
    for option in ("--sizes", "--drag", "--browsers", "--json"):
        assert option in completed.stdout


# -- a class's arrival, step by step -------------------------------------------------------
def test_the_arrival_report_has_each_step_in_the_order_of_a_login():
    from deploy.loadtest.arrival import report

    results = []
    for k in range(3):
        result = StudentResult(f"s{k}", login_to_lesson=10.0 + k)
        result.phases = {"login": 1.0, "pull": 2.0 + k, "server start": 3.0, "lab": 0.5,
                         "kernel": 1.0, "cell 2": 0.2, "cell 10": 0.3, "cell 1": 1.5}
        result.phases_cpu = {"pull": 1.0, "server start": 2.0 + k, "kernel": 0.5}
        results.append(result)
    results.append(StudentResult("late", error="TimeoutError: no server"))
    text = report({"results": results, "left_running": []})
    assert text.startswith("3 of 4 students running their lesson")
    rows = [line.split(" | ")[0].strip("| ") for line in text.splitlines()
            if line.startswith("| ") and not line.startswith("| step")]
    assert rows == ["login", "pull", "server start", "lab", "kernel", "cell 1", "cell 2",
                    "cell 10", "**login → lesson running**"]
    assert "| pull | 3.0 | 4.0 | 1.00 |" in text  # median, slowest, CPU
    assert "| server start | 3.0 | 3.0 | 3.00 |" in text
    assert "| lab | 0.5 | 0.5 | – |" in text  # no one process does it
    assert "late: TimeoutError: no server" in text
