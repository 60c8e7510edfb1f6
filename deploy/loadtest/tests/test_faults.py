"""Faults of a class on the one-machine hub (marker ``classroom``: not in
the default run; ``python -m pytest -m classroom deploy/loadtest/tests/test_faults.py``).

One hub on 127.0.0.1 (dummy authenticator, local spawner), three students
logged in, each with a CurveEditor with chord-length keys (its curve is not
linear in its points: the kernel computes it, so every move of a drag
reaches the kernel; :mod:`deploy.loadtest.figures`). Then, in this order:

- isolation: student A, logged in, cannot open B's server, files or
  kernel through the hub (403 or 404); what the local spawner does not
  isolate (every student's kernel is the same unix user) is pinned too;
- the connection lost for 5 s mid-drag (SIGSTOP of the proxy, or of the
  student's server, then SIGCONT): afterwards the kernel holds the
  page's last release;
- one student's kernel SIGKILLed (as a memory limit does) while the others
  drag: their rate is measured before and during;
- the hub restarted (SIGTERM, started again): the students' servers and
  kernels keep running and answer, the figure keeps its state, and a page
  that reconnects drags it again.

Each test prints what it measured (``-s`` shows it).
"""

from __future__ import annotations

import json
import os
import signal
import threading
import time

import pytest
import websocket

from deploy.loadtest.classroom import USABLE_UPDATES
from deploy.loadtest.figure_page import FigurePage
from deploy.loadtest.figures import kernel_figure_cell
from deploy.loadtest.hub import Hub
from deploy.loadtest.kernel_page import KernelSocket
from deploy.loadtest.kernel_student import KernelStudent

pytestmark = pytest.mark.classroom

LESSON = "splinekit/lessons/05_bspline.ipynb"  # what log_in opens, as a student does
NOTEBOOK = "faults.ipynb"
FIGURE_CELL = kernel_figure_cell("editor")


def report(what: str, **numbers) -> None:
    print(f"\n[fault] {what}: " + ", ".join(
        f"{k}={v:.2f}" if isinstance(v, float) else f"{k}={v}" for k, v in numbers.items()))


class Student(KernelStudent):
    """A student with one notebook, :data:`NOTEBOOK`, and its figure."""

    def open_figure(self) -> None:
        base = f"{self.hub.url}/user/{self.name}"
        notebook = {"nbformat": 4, "nbformat_minor": 5, "metadata": {}, "cells": [
            {"cell_type": "code", "id": "figure", "metadata": {}, "execution_count": None,
             "outputs": [], "source": FIGURE_CELL}]}
        put = self.http.put(f"{base}/api/contents/{NOTEBOOK}", headers=self._xsrf(),
                            timeout=60, json={"type": "notebook", "format": "json",
                                              "content": notebook})
        put.raise_for_status()
        self.lesson = NOTEBOOK
        self.run_lesson()
        assert not self.result.cell_errors, self.result.cell_errors
        # the kernel must hear every move of a drag: its scene says so once
        # it has the page's view (its first state is the figure's before
        # the chord-length keys)
        target = self.target()
        comm = target["comm"]
        deadline = time.monotonic() + 30
        while (self.figures.move_interval(comm, target["target"]) != 0
               and time.monotonic() < deadline):
            time.sleep(0.1)
        kernel = self.socket.evaluate(
            "[v.scene.get('move_interval_ms') for v in vars(editor).values() "
            "if type(v).__name__ == 'PageCanvas'] + [editor.controls['kind'].value, "
            "editor.message, editor.page_state()[0]['move_interval_ms'], "
            "{k: v for k, v in editor.page_state()[1]['visible'].items()}]")
        assert self.figures.move_interval(comm, target["target"]) == 0, (
            self.name, kernel, self.figures.canvases[comm].get("move_interval_ms"),
            self.figures.updates, self.socket.errors)
        assert self.figures.kernel_layers(comm), self.figures.canvases[comm]

    @property
    def base(self) -> str:
        return f"{self.hub.url}/user/{self.name}"

    def target(self) -> dict:
        return self.figures.target("editor")

    def point(self) -> list[float]:
        return self.socket.evaluate("[float(v) for v in editor.points[3]]")

    def reconnect(self) -> None:
        """A page that reconnects to the same kernel (as JupyterLab does
        after the connection was lost): a new websocket, and the figure's
        page model found again by its id."""
        if self.socket is not None:
            self.socket.close()
        cookies = "; ".join(f"{c.name}={c.value}" for c in self.http.cookies)
        url = self.base.replace("http://", "ws://") + f"/api/kernels/{self.kernel_id}/channels"
        self.socket = KernelSocket(url, cookies, self.name)
        self.figures = FigurePage(self.socket)
        page = "next(v for v in vars(editor).values() if type(v).__name__ == 'PageCanvas')"
        comm = self.socket.evaluate(f"{page}.model_id")
        state = self.socket.evaluate(  # what the page's model holds
            f"(lambda p: {{k: getattr(p, k) for k in "
            f"('scene', 'update', 'points', 'pacing', 'image_meta')}})({page})")
        assert self.figures._takes(comm, state)
        self.socket.comm_handlers[comm] = lambda m, comm=comm: self.figures._message(comm, m)


def _all(students, work) -> None:
    """``work(student)`` for every student at once; errors raised here."""
    errors: list[BaseException] = []

    def run(student):
        try:
            work(student)
        except BaseException as error:  # noqa: BLE001 - raised below
            errors.append(error)

    threads = [threading.Thread(target=run, args=(s,)) for s in students]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join(timeout=600)
    if errors:
        raise errors[0]


@pytest.fixture(scope="module")
def classroom(tmp_path_factory):
    with Hub(tmp_path_factory.mktemp("faults")) as hub:
        students = {name: Student(hub, f"student{name.lower()}", LESSON) for name in "ABC"}
        started = time.monotonic()

        def arrive(student):
            student.log_in()
            student.open_figure()

        _all(students.values(), arrive)
        report("three students logged in, figure running", seconds=time.monotonic() - started,
               login_to_figure=[round(s.result.login_to_lesson, 1) for s in students.values()])
        try:
            yield hub, students
        finally:
            for student in students.values():
                student.close()
    assert hub.left_running() == [], "process groups still running after the hub stopped"


# -- isolation ---------------------------------------------------------------------------

def test_a_student_cannot_open_another_students_server_or_files(classroom):
    hub, students = classroom
    a, b = students["A"], students["B"]
    tries = {
        "B's lab": f"{b.base}/lab",
        "B's notebook": f"{b.base}/api/contents/{NOTEBOOK}",
        "B's files": f"{b.base}/files/{NOTEBOOK}",
        "B's kernels": f"{b.base}/api/kernels",
        "B's terminal API": f"{b.base}/api/terminals",
        "B on the hub": f"{hub.url}/hub/api/users/{b.name}",
        "B's server start": f"{hub.url}/hub/spawn/{b.name}",
    }
    answers = {}
    for what, url in tries.items():
        answer = a.http.get(url, timeout=30)
        answers[what] = answer.status_code
        assert answer.status_code in (403, 404), (what, answer.status_code, answer.url)
        assert "CurveEditor" not in answer.text, what  # nothing of B's notebook
    # B's kernel through the hub, with A's cookies
    cookies = "; ".join(f"{c.name}={c.value}" for c in a.http.cookies)
    url = b.base.replace("http://", "ws://") + f"/api/kernels/{b.kernel_id}/channels"
    with pytest.raises(websocket.WebSocketBadStatusException) as refused:
        websocket.create_connection(url, header=[f"Cookie: {cookies}"], timeout=30)
    answers["B's kernel websocket"] = refused.value.status_code
    assert refused.value.status_code in (403, 404)
    # and B still reaches all of it
    assert b.http.get(f"{b.base}/api/contents/{NOTEBOOK}", timeout=30).status_code == 200
    report("student A refused B's server", **answers)


def test_the_local_spawner_does_not_isolate_the_students_kernels(classroom):
    """What the teacher's guide says: with the local spawner every kernel
    is the hub's unix user, so code a student runs reads another's home."""
    _, students = classroom
    a, b = students["A"], students["B"]
    home_b = b.socket.evaluate("__import__('os').getcwd()")
    text = a.socket.evaluate(f"open({home_b + '/' + NOTEBOOK!r}).read()")
    assert "CurveEditor" in text
    assert a.socket.evaluate("__import__('os').getuid()") == \
        b.socket.evaluate("__import__('os').getuid()")


# -- the connection lost mid-drag -----------------------------------------------------------

@pytest.mark.parametrize("stopped", ["proxy", "server"])
def test_the_connection_lost_for_5_s_mid_drag_keeps_the_last_release(classroom, stopped):
    hub, students = classroom
    a = students["A"]
    process = hub.proxy() if stopped == "proxy" else hub.server_of(a.name)
    assert process is not None
    target = a.target()
    acks = []
    events = {}

    def cut():
        time.sleep(1.5)
        acks.append(a.figures.acks)
        events["stop"] = time.monotonic()
        os.kill(process.pid, signal.SIGSTOP)
        time.sleep(5.0)
        acks.append(a.figures.acks)
        os.kill(process.pid, signal.SIGCONT)
        events["cont"] = time.monotonic()
        while a.figures.acks == acks[-1] and time.monotonic() - events["cont"] < 30:
            time.sleep(0.01)
        events["answer"] = time.monotonic()

    cutter = threading.Thread(target=cut)
    cutter.start()
    try:
        drag = a.figures.drag(target, 9.0)
    finally:
        cutter.join(timeout=60)
        os.kill(process.pid, signal.SIGCONT)  # whatever happened
    assert acks[1] == acks[0] or acks[1] - acks[0] <= 2  # nothing answered while stopped
    back = events["answer"] - events["cont"]
    assert back < 10, back
    # the kernel holds the page's last release
    deadline = time.monotonic() + 20
    while time.monotonic() < deadline:
        point = a.point()
        if point == pytest.approx(drag["released"], abs=1e-12):
            break
        time.sleep(0.2)
    assert point == pytest.approx(drag["released"], abs=1e-12), (point, drag["released"])
    assert a.socket.evaluate("editor.message") == ""
    report(f"{stopped} stopped 5 s mid-drag", first_answer_after_cont_s=back,
           moves=drag["moves"], answers=drag["updates"], released=drag["released"])


# -- one kernel killed while the others drag ---------------------------------------------

def _drag_all(students, seconds: float) -> dict:
    """Every student drags at once; their answers a second."""
    rates = {}

    def drag(student):
        result = student.figures.drag(student.target(), seconds)
        rates[student.name] = result["updates"] / result["seconds"]

    _all(students, drag)
    return rates


def test_one_kernel_killed_the_others_keep_their_rate(classroom):
    hub, students = classroom
    a, b, c = students["A"], students["B"], students["C"]
    for student in (a, b):
        student.reconnect()  # a page as it is after the tests before (a fresh socket)
    targets = {s.name: s.target() for s in (a, b, c)}
    before = _drag_all([a, b, c], 5.0)
    victim = hub.kernel_of(c.name, c.kernel_id)
    assert victim is not None

    def kill():
        time.sleep(1.0)
        victim.send_signal(signal.SIGKILL)

    killer = threading.Thread(target=kill)
    killer.start()
    during = {}

    def drag(student):
        result = student.figures.drag(targets[student.name], 5.0)
        during[student.name] = result["updates"] / result["seconds"]

    _all([a, b, c], drag)
    killer.join()
    for student in (a, b):
        assert during[student.name] >= USABLE_UPDATES, during
        assert during[student.name] >= 0.75 * before[student.name], (before, during)
    assert not victim.is_running()
    # what the student whose kernel died has: the server restarts the kernel
    # (a new process, the same kernel id); the figure is gone with the old one
    deadline = time.monotonic() + 60
    state = ""
    while time.monotonic() < deadline:
        info = c.http.get(f"{c.base}/api/kernels/{c.kernel_id}", timeout=30)
        state = info.json().get("execution_state", "") if info.status_code == 200 else ""
        kernel = hub.kernel_of(c.name, c.kernel_id)
        if state == "idle" and kernel is not None and kernel.pid != victim.pid:
            break
        time.sleep(0.5)
    assert state == "idle", state
    c.socket.close()
    cookies = "; ".join(f"{k.name}={k.value}" for k in c.http.cookies)
    url = c.base.replace("http://", "ws://") + f"/api/kernels/{c.kernel_id}/channels"
    c.socket = KernelSocket(url, cookies, c.name)
    assert c.socket.evaluate("'editor' in globals()") is False
    report("student C's kernel SIGKILLed while A and B drag",
           before={k: round(v, 1) for k, v in before.items()},
           during={k: round(v, 1) for k, v in during.items()})


# -- the hub restarted during class ---------------------------------------------------------

def test_a_hub_restart_keeps_the_students_servers_and_kernels(classroom):
    hub, students = classroom
    a, b = students["A"], students["B"]
    a.reconnect()
    drag = a.figures.drag(a.target(), 1.0)
    held = a.point()
    assert held == pytest.approx(drag["released"], abs=1e-12)
    servers = {s.name: hub.server_of(s.name).pid for s in (a, b)}
    kernel = hub.kernel_of(a.name, a.kernel_id).pid
    down = hub.restart()
    # the servers and kernels never stopped
    after = {s.name: getattr(hub.server_of(s.name), "pid", None) for s in (a, b)}
    assert after == servers, "a student's server stopped with the hub"
    assert getattr(hub.kernel_of(a.name, a.kernel_id), "pid", None) == kernel
    # the students' pages reach their servers through the new proxy
    started = time.monotonic()
    while True:
        answer = a.http.get(f"{a.base}/api/status", timeout=30)
        if answer.status_code == 200 and answer.url.startswith(a.base):
            break
        assert time.monotonic() - started < 60, answer.status_code
        time.sleep(0.2)
    routed = time.monotonic() - started
    assert json.loads(b.http.get(f"{b.base}/api/status", timeout=30).text)["kernels"] >= 1
    # the page reconnects: the figure has its state and takes a drag again
    a.reconnect()
    assert a.point() == held
    again = a.figures.drag(a.target(), 2.0)
    assert again["updates"] > 0
    assert a.point() == pytest.approx(again["released"], abs=1e-12)
    rate = again["updates"] / again["seconds"]
    assert rate >= USABLE_UPDATES
    report("hub restarted", hub_down_s=down, route_back_s=routed, drag_after=rate)

