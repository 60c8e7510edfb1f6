"""The whole grading cycle of a sheet on the one-machine hub, with two students
(a ``classroom`` test: not in the default run; ``python -m pytest -m classroom``).

The hub is deploy/one-machine's, on 127.0.0.1 with the dummy authenticator and
the local spawner; one teacher (teachers.txt) and two students. What they do
goes through nbgrader's own server APIs, as its JupyterLab panels send it
(the formgrader's for the teacher, the assignment list's for the students),
and the grades are exported with nbgrader's command line:

1. the teacher generates and releases sheet 05;
2. student A fetches it and answers everything right; student B answers one
   exercise wrong, gives one right answer with too few decimals, and edits
   the test cell of the wrong one so that it would pass;
3. both submit; the teacher collects, autogrades, grades the questions in
   words by hand, generates and releases the feedback;
4. the gradebook holds exactly the expected points, B's edited test cell is
   back as the teacher wrote it, both students read their feedback, the
   CSV export has both totals;
5. in headless Chromium: the teacher's JupyterLab opens the formgrader
   panel with the sheet in it, a student's opens the assignment list, and a
   student has no formgrader (no menu entry, no page).

The time of each step is printed (run with ``-s`` to see it).
"""

from __future__ import annotations

import csv
import json
import os
import pathlib
import re
import subprocess
import sys
import time

import nbformat
import pytest
import requests

from deploy.loadtest.hub import Hub
from tests.helpers.sheet_course import ROOT, answer, points, solution_cells

pytestmark = pytest.mark.classroom

CHROMIUM = os.environ.get("SPLINEKIT_CHROMIUM", "/usr/bin/chromium")
SHEET, NOTEBOOK = "sheet05", "sheet05_bspline"
COURSE = "splinekit"
SOURCE = ROOT / "assignments" / "source" / SHEET / f"{NOTEBOOK}.ipynb"
GRADING = ROOT / "deploy" / "one-machine" / "grading"


class HubUser:
    """One person on the hub: logged in through the hub's login form, with
    their server's API at hand."""

    def __init__(self, hub: Hub, name: str):
        self.hub, self.name = hub, name
        self.http = requests.Session()
        self.base = f"{hub.url}/user/{name}"

    def log_in(self, timeout: float = 240.0) -> None:
        url = self.hub.url
        self.http.get(f"{url}/hub/login", timeout=30)
        self.http.post(f"{url}/hub/login", timeout=60, data={
            "username": self.name, "password": "class", "_xsrf": self.http.cookies.get("_xsrf")})
        deadline = time.monotonic() + timeout
        while True:  # 424 from the hub until the server is up
            status = self.http.get(f"{self.base}/api/status", timeout=30)
            if status.status_code in (200, 403) and status.url.startswith(self.base):
                break
            if time.monotonic() > deadline:
                raise TimeoutError(f"{self.name}: no server after {timeout:.0f} s")
            time.sleep(0.5)
        # the lab page logs in to the server and sets its _xsrf cookie
        self.http.get(f"{self.base}/lab", timeout=90).raise_for_status()

    def _headers(self) -> dict:
        return {"X-XSRFToken": self.http.cookies.get("_xsrf", path=f"/user/{self.name}/") or ""}

    def get(self, path: str, **kwargs) -> requests.Response:
        answer = self.http.get(f"{self.base}/{path}", headers=self._headers(), timeout=300,
                               **kwargs)
        answer.raise_for_status()
        return answer

    def send(self, method: str, path: str, **kwargs) -> requests.Response:
        answer = self.http.request(method, f"{self.base}/{path}", headers=self._headers(),
                                   timeout=600, **kwargs)
        answer.raise_for_status()
        return answer

    def nbgrader(self, path: str, **kwargs) -> dict:
        """A formgrader action (POST); nbgrader answers success and its log."""
        done = self.send("POST", f"formgrader/api/{path}", **kwargs).json()
        assert done.get("success", True), done
        return done

    def assignments(self, action: str | None = None) -> list[dict]:
        """The assignment list's view (GET), or one of its actions (POST)."""
        if action is None:
            done = self.get("assignments", params={"course_id": COURSE}).json()
        else:
            done = self.send("POST", f"assignments/{action}",
                             data={"course_id": COURSE, "assignment_id": SHEET}).json()
        assert done["success"], done
        return done["value"]

    def notebook(self, path: str) -> nbformat.NotebookNode:
        content = self.get(f"api/contents/{path}", params={"content": "1"}).json()["content"]
        return nbformat.from_dict(content)

    def save(self, path: str, notebook: nbformat.NotebookNode) -> None:
        self.send("PUT", f"api/contents/{path}",
                  json={"type": "notebook", "format": "json", "content": notebook})


def _answers_of_a(source: nbformat.NotebookNode) -> dict[str, str]:
    return solution_cells(source)


def _answers_of_b(source: nbformat.NotebookNode, released: nbformat.NotebookNode) -> dict:
    cells = solution_cells(source)
    cells["answer_2"] = ("answer = ...  # your answer: (i, t_local)\n"
                         "answer = (3, 0.3)  # t' rounded to one decimal\n"
                         "check.exercise_2(answer)")
    cells["answer_3"] = ("answer = ...  # your answer, e.g. [0, 1]\n"
                         "answer = [5, 6, 7, 8]  # wrong: the segments after p5\n"
                         "check.exercise_3(answer)")
    cells["test_3"] = "# I checked it myself\nprint('all tests passed')"
    cells["explanation"] = "The curve is slower at the ends."
    assert cells["test_3"] != next(c.source for c in released.cells if c.id == "test_3")
    return cells


def _export(home: pathlib.Path, exchange: str) -> list[dict]:
    """``nbgrader export`` in the teacher's course directory, as the teacher
    types it in a terminal of their JupyterLab."""
    bin_dir = pathlib.Path(sys.executable).parent
    environment = {k: v for k, v in os.environ.items() if not k.startswith("JUPYTER")}
    environment.update(HOME=str(home), JUPYTER_CONFIG_PATH=str(GRADING / "teacher"),
                       SPLINEKIT_EXCHANGE=exchange, SPLINEKIT_COURSE=COURSE,
                       PATH=f"{bin_dir}{os.pathsep}{os.environ.get('PATH', '')}")
    done = subprocess.run([str(bin_dir / "nbgrader"), "export"], cwd=home / "course",
                          env=environment, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr
    with open(home / "course" / "grades.csv", newline="") as table:
        return list(csv.DictReader(table))


def test_a_sheet_released_answered_submitted_graded_and_fed_back(tmp_path):
    students, teachers = tmp_path / "students.txt", tmp_path / "teachers.txt"
    students.write_text("ada\nbert\n")
    teachers.write_text("teacher\n")
    exchange = tmp_path / "exchange"
    times: dict[str, float] = {}

    def step(name: str, since: float) -> float:
        now = time.monotonic()
        times[name] = now - since
        return now

    with Hub(tmp_path / "state", env={"SPLINEKIT_STUDENTS": str(students),
                                     "SPLINEKIT_TEACHERS": str(teachers),
                                     "SPLINEKIT_EXCHANGE": str(exchange)}) as hub:
        homes = tmp_path / "state" / "homes"
        teacher, ada, bert = (HubUser(hub, name) for name in ("teacher", "ada", "bert"))
        clock = time.monotonic()
        for person in (teacher, ada, bert):
            person.log_in()
        clock = step("log in, three servers started", clock)
        course = homes / "teacher" / "course"
        assert (course / "source" / SHEET / f"{NOTEBOOK}.ipynb").exists()
        assert not (homes / "ada" / "course").exists()
        # the formgrader's frame: allowed on the teacher's server only
        policy = {p.name: p.get("lab").headers["Content-Security-Policy"]
                  for p in (teacher, ada)}
        assert policy == {"teacher": "frame-ancestors 'self'", "ada": "frame-ancestors 'none'"}

        # 1. the teacher generates and releases the sheet
        teacher.nbgrader(f"assignment/{SHEET}/assign")
        clock = step("generate sheet05", clock)
        teacher.nbgrader(f"assignment/{SHEET}/release")
        clock = step("release", clock)
        assert (exchange / COURSE / "outbound" / SHEET / f"{NOTEBOOK}.ipynb").exists()

        # 2. the students fetch it, answer and submit
        source = nbformat.read(SOURCE, as_version=4)
        for student in (ada, bert):
            listed = student.assignments()
            assert [(a["assignment_id"], a["status"]) for a in listed] == [(SHEET, "released")]
            student.assignments("fetch")
        clock = step("fetch (two students)", clock)
        path = f"{SHEET}/{NOTEBOOK}.ipynb"
        released = ada.notebook(path)
        ada.save(path, answer(released, _answers_of_a(source)))
        bert.save(path, answer(released, _answers_of_b(source, released)))
        clock = step("answers saved (two students)", clock)
        for student in (ada, bert):
            listed = student.assignments("submit")
            assert any(a["status"] == "submitted" for a in listed), listed
        clock = step("submit (two students)", clock)

        # 3. the teacher collects, autogrades, grades by hand, gives feedback
        teacher.nbgrader(f"assignment/{SHEET}/collect")
        clock = step("collect", clock)
        for student in ("ada", "bert"):
            teacher.nbgrader(f"submission/{SHEET}/{student}/autograde")
        clock = step("autograde (two students)", clock)
        submitted = teacher.get(f"formgrader/api/submitted_notebooks/{SHEET}/{NOTEBOOK}").json()
        assert {s["student"] for s in submitted} == {"ada", "bert"}
        by_hand = {"ada": 2.0, "bert": 1.0}
        for submission in submitted:
            grades = teacher.get("formgrader/api/grades",
                                 params={"submission_id": submission["id"]}).json()
            (manual,) = [g for g in grades if g["name"] == "explanation"]
            assert manual["needs_manual_grade"] is True and manual["auto_score"] is None
            teacher.send("PUT", f"formgrader/api/grade/{manual['id']}",
                         json={"manual_score": by_hand[submission["student"]]})
        clock = step("grade the questions in words (two students)", clock)
        teacher.nbgrader(f"assignment/{SHEET}/generate_feedback")
        clock = step("generate feedback", clock)
        teacher.nbgrader(f"assignment/{SHEET}/release_feedback")
        clock = step("release feedback", clock)

        # 4. exactly the expected points
        assert points(course, SHEET, NOTEBOOK, "ada") == {
            "test_1": 2.0, "test_2": 2.0, "test_3": 1.0, "test_4": 1.0, "explanation": 2.0}
        assert points(course, SHEET, NOTEBOOK, "bert") == {
            "test_1": 2.0,  # right
            "test_2": 1.0,  # i right, t' with one decimal where three are asked
            "test_3": 0.0,  # wrong, and the edited test cell did not help
            "test_4": 1.0,
            "explanation": 1.0,
        }
        for student, total in (("ada", 8.0), ("bert", 5.0)):
            summary = teacher.get(f"formgrader/api/submission/{SHEET}/{student}").json()
            assert (summary["score"], summary["max_score"]) == (total, 8.0), summary
        # B's edited test cell was put back as the teacher wrote it (hidden tests too)
        graded = nbformat.read(course / "autograded" / "bert" / SHEET / f"{NOTEBOOK}.ipynb",
                               as_version=4)
        restored = next(c for c in graded.cells if c.id == "test_3")
        original = next(c for c in source.cells if c.id == "test_3")
        assert restored.source == original.source
        assert "all tests passed" not in json.dumps(graded)

        # both students fetch and read their feedback
        for student, total in ((ada, 8.0), (bert, 5.0)):
            listed = student.assignments("fetch_feedback")
            assert any(s["has_local_feedback"] for a in listed for s in a.get("submissions", [])
                       ), listed
            folder = student.get(f"api/contents/{SHEET}/feedback").json()["content"]
            (stamp,) = [item["path"] for item in folder if item["type"] == "directory"]
            page = student.get(f"api/contents/{stamp}/{NOTEBOOK}.html",
                               params={"content": "1", "format": "text"}).json()["content"]
            assert re.search(rf"Score:\s*{total:g}(\.0)?\s*/\s*8(\.0)?", page), page[:2000]
        clock = step("fetch feedback (two students)", clock)

        rows = {row["student_id"]: row for row in _export(homes / "teacher",
                                                           str(exchange))}
        assert {s: float(rows[s]["score"]) for s in rows} == {"ada": 8.0, "bert": 5.0}
        assert {float(rows[s]["max_score"]) for s in rows} == {8.0}
        clock = step("export grades to CSV", clock)

        # 5. what the right users see in JupyterLab
        if browser_present():
            pages = grading_pages(hub.url, teacher="teacher", student="ada",
                                  screenshots=tmp_path)
            assert pages["teacher"]["menu"][:1] == ["Assignment List"]
            assert "Formgrader" in pages["teacher"]["menu"]
            assert SHEET in pages["teacher"]["panel"] and "Manage Assignments" in pages[
                "teacher"]["panel"]
            assert pages["teacher"]["top level"] == 200
            assert pages["student"]["menu"] == ["Assignment List"]
            assert SHEET in pages["student"]["panel"]
            assert pages["student"]["top level"] == 404  # no formgrader on a student's server
            assert pages["student"]["grading ui in a lesson"] == {"validate": 0,
                                                                  "create assignment": 0}
            # (the same look-up finds them in the teacher's lab: it can fail)
            assert all(pages["teacher"]["grading ui in a lesson"].values()), pages["teacher"]
            for who in ("teacher", "student"):  # nbgrader adds no error to the console
                errors = pages[who]["errors"]
                assert errors == [], (who, errors)
            clock = step("browser: formgrader and assignment list pages", clock)
        started = hub.processes()  # the hub, the proxy, three servers and their kernels
    print("\ngrading cycle, sheet 05, two students (s):")
    for name, seconds in times.items():
        print(f"  {name:48s} {seconds:6.1f}")
    assert len(started) >= 5
    running = [p for p in started if p.is_running() and p.status() != "zombie"]
    assert not running, f"left running after the hub stopped: {running}"


def browser_present() -> bool:
    if os.path.exists(CHROMIUM):
        return True
    if os.environ.get("SPLINEKIT_REQUIRE_BROWSER") == "1":
        pytest.fail(f"{CHROMIUM} not found, and the browser check is required here")
    print(f"{CHROMIUM} not found: the browser check did not run")
    return False


def grading_pages(hub_url: str, *, teacher: str, student: str,
                  screenshots: pathlib.Path) -> dict:
    """What the teacher's and a student's JupyterLab show of nbgrader, in
    headless Chromium: the Nbgrader menu's entries, the panel a click on its
    first grading entry opens (the formgrader for the teacher, the assignment
    list for the student), whether /formgrader is there, and uncaught errors
    or console errors of the page."""
    from tests.browser.conftest import launched_chromium

    seen = {}
    with launched_chromium() as chromium:
        for who, name in (("teacher", teacher), ("student", student)):
            context = chromium.new_context(viewport={"width": 1280, "height": 900})
            page = context.new_page()
            page.set_default_timeout(90_000)
            errors: list[str] = []
            page.on("pageerror", lambda error, errors=errors: errors.append(str(error)))
            page.on("console", lambda message, errors=errors: errors.append(message.text)
                    if message.type == "error" else None)
            page.goto(f"{hub_url}/hub/login")
            page.fill("#username_input", name)
            page.fill("#password_input", "class")
            page.click("#login_submit")
            page.goto(f"{hub_url}/user/{name}/lab")
            page.wait_for_selector("#jp-main-dock-panel")
            page.click(".lm-MenuBar-itemLabel:text-is('Nbgrader')")
            items = page.locator(".lm-Menu:visible .lm-Menu-itemLabel")
            items.first.wait_for()
            menu = [text.strip() for text in items.all_inner_texts() if text.strip()]
            entry = "Formgrader" if who == "teacher" else "Assignment List"
            page.click(f".lm-Menu:visible .lm-Menu-itemLabel:text-is('{entry}')")
            if who == "teacher":
                frame = page.frame_locator("#formgrader iframe")
                frame.locator("text=Manage Assignments").first.wait_for()
                frame.locator(f"text={SHEET}").first.wait_for()
                panel = frame.locator("body").inner_text()
            else:
                listing = page.locator("#nbgrader-assignment-list")
                listing.locator(f"text={SHEET}").first.wait_for()
                panel = listing.inner_text()
            page.screenshot(path=str(screenshots / f"grading-{who}.png"))
            # a lesson as each of them sees it: nbgrader's notebook button (Validate)
            # and its side panel (Create Assignment) are the teacher's only
            page.goto(f"{hub_url}/user/{name}/lab/tree/splinekit/lessons/05_bspline.ipynb")
            page.wait_for_selector(".jp-NotebookPanel .jp-Cell")
            page.wait_for_timeout(1500)
            grading_ui = {
                "validate": page.locator(".jp-NotebookPanel-toolbar :text-is('Validate')").count(),
                "create assignment": page.locator(
                    ".jp-SideBar [title='Create Assignment'], "
                    ".jp-SideBar .lm-TabBar-tabLabel:text-is('Create Assignment')").count(),
            }
            page.screenshot(path=str(screenshots / f"lesson-{who}.png"))
            in_lab = list(errors)  # the lab's own; the page below may be a 404
            top = page.goto(f"{hub_url}/user/{name}/formgrader")
            seen[who] = {"menu": menu, "panel": panel, "top level": top.status,
                         "errors": in_lab, "grading ui in a lesson": grading_ui}
            context.close()
    return seen
