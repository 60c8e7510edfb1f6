"""Where a class's arrival goes: N students logging in at the same moment,
each until their lesson has run, step by step.

``python -m deploy.loadtest.arrival --students 8`` starts the one-machine
hub (as :mod:`.classroom` does) and lets N simulated students at once log
in and run lesson 05 top to bottom. For each step it prints the median and
the slowest student's seconds:

- ``login``: the hub's login form;
- ``pull``: from the login until the lessons are pulled into the
  student's home (nbgitpuller; the hub's spawn included);
- ``server start``: from then until the student's JupyterLab answers;
- ``lab``: the lab page and the server's login with the hub (OAuth);
- ``kernel``: a notebook session until its kernel answers;
- ``cell k``: each code cell of the lesson (cell 1: its imports).

Beside the seconds, the CPU seconds a step took where one process does
it (the server's git for the pull, the server until it answered, the
kernel's start and each cell): what a busier machine does not change.
"""

from __future__ import annotations

import argparse
import pathlib
import statistics
import tempfile
import threading
import time

import requests

from .figures import LESSON
from .hub import Hub
from .kernel_student import KernelStudent

PULL_LOG = ".splinekit-pull.log"  # written by deploy/one-machine/singleuser


def arrive(student: KernelStudent, barrier: threading.Barrier, clock: dict) -> None:
    barrier.wait(timeout=120)
    clock[student.name] = time.time()
    try:
        student.log_in()  # notes the CPU of the pull and of the server's start
        student.run_lesson()
    except Exception as error:  # reported with the numbers
        student.result.error = f"{type(error).__name__}: {error}"
    finally:
        student.close()


def split_spawn(hub: Hub, student: KernelStudent, started: float) -> None:
    """``spawn`` split at the end of the lessons' pull (the pull log's last write)."""
    phases = student.result.phases
    log = hub.state / "homes" / student.name / PULL_LOG
    if "spawn" not in phases or not log.exists():
        return
    pulled = log.stat().st_mtime - started - phases["login"]
    phases["pull"] = max(0.0, pulled)
    phases["server start"] = phases["spawn"] - phases["pull"]


def steps(results) -> list[tuple[str, float, float, float]]:
    """``(step, median, max, median CPU)`` over the students, in the order
    of a login (CPU: NaN where no one process does the step)."""
    order = ["login", "pull", "server start", "lab", "kernel"]
    cells = sorted({k for r in results for k in r.phases if k.startswith("cell ")},
                   key=lambda k: int(k.split()[1]))
    rows = []
    for step in order + cells:
        values = [r.phases[step] for r in results if step in r.phases]
        cpu = [r.phases_cpu[step] for r in results if step in r.phases_cpu]
        if values:
            rows.append((step, statistics.median(values), max(values),
                         statistics.median(cpu) if cpu else float("nan")))
    return rows


TEACHER = "teacher"


def start_all(hub: Hub, names: list[str], timeout: float = 900.0) -> float:
    """What a teacher's "Start All" in /hub/admin does before the class:
    every student's server started through the hub's API (as the teacher,
    an admin). Returns the seconds until all of them were ready."""
    teacher = requests.Session()
    teacher.get(f"{hub.url}/hub/login", timeout=30)
    teacher.post(f"{hub.url}/hub/login", timeout=60, allow_redirects=False, data={
        "username": TEACHER, "password": "class", "_xsrf": teacher.cookies.get("_xsrf")})
    headers = {"X-XSRFToken": teacher.cookies.get("_xsrf", path="/hub/") or
               teacher.cookies.get("_xsrf")}
    api = f"{hub.url}/hub/api"
    started = time.monotonic()
    answer = teacher.post(f"{api}/users", headers=headers, json={"usernames": names}, timeout=60)
    if answer.status_code not in (201, 409):
        answer.raise_for_status()
    for name in names:
        teacher.post(f"{api}/users/{name}/server", headers=headers, timeout=60).raise_for_status()
    waiting = set(names)
    while waiting:
        if time.monotonic() - started > timeout:
            raise TimeoutError(f"servers not ready after {timeout:.0f} s: {sorted(waiting)}")
        for name in list(waiting):
            user = teacher.get(f"{api}/users/{name}", headers=headers, timeout=30).json()
            if (user.get("servers") or {}).get("", {}).get("ready"):
                waiting.discard(name)
        time.sleep(0.5)
    return time.monotonic() - started


def run(students: int, work: pathlib.Path, prestarted: bool = False) -> dict:
    env = {}
    if prestarted:
        (work / "teachers.txt").write_text(TEACHER + "\n")
        env["SPLINEKIT_TEACHERS"] = str(work / "teachers.txt")
    with Hub(work / f"arrival-{students}", env=env) as hub:
        class_ = [KernelStudent(hub, f"student{i:02d}", LESSON) for i in range(students)]
        start_all_s = start_all(hub, [s.name for s in class_]) if prestarted else None
        barrier = threading.Barrier(students)
        clock: dict = {}
        threads = [threading.Thread(target=arrive, args=(s, barrier, clock)) for s in class_]
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join(timeout=900)
        for student in class_:
            if prestarted:  # pulled and started before the login: not part of it
                for step in ("pull", "server start"):
                    student.result.phases_cpu.pop(step, None)
            elif student.name in clock:
                split_spawn(hub, student, clock[student.name])
        results = [s.result for s in class_]
    return {"results": results, "left_running": hub.left_running(), "start_all_s": start_all_s}


def report(outcome: dict) -> str:
    results = outcome["results"]
    ok = [r for r in results if not r.error and not r.cell_errors]
    lines = [f"{len(ok)} of {len(results)} students running their lesson"]
    if outcome.get("start_all_s") is not None:
        lines.append(f"(their servers started before, all ready after "
                     f"{outcome['start_all_s']:.1f} s)")
    lines += [
             "", "| step | median (s) | slowest (s) | CPU, median (s) |", "|---|---|---|---|"]
    for step, median, worst, cpu in steps(ok):
        lines.append(f"| {step} | {median:.1f} | {worst:.1f} | "
                     f"{'–' if cpu != cpu else f'{cpu:.2f}'} |")
    total = [r.login_to_lesson for r in ok]
    if total:
        cpu = [sum(r.phases_cpu.values()) for r in ok]
        lines.append(f"| **login → lesson running** | **{statistics.median(total):.1f}** | "
                     f"**{max(total):.1f}** | {statistics.median(cpu):.2f} |")
    for r in results:
        if r.error or r.cell_errors:
            lines.append(f"{r.name}: {r.error or '; '.join(r.cell_errors)}")
    if outcome["left_running"]:
        lines.append(f"left running: {outcome['left_running']}")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m deploy.loadtest.arrival",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--students", type=int, default=8)
    parser.add_argument("--prestarted", action="store_true",
                        help="start every student's server before they log in, as a "
                             "teacher's Start All in /hub/admin does")
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="splinekit-arrival-") as work:
        outcome = run(args.students, pathlib.Path(work), prestarted=args.prestarted)
    print(report(outcome))
    return 0 if not outcome["left_running"] else 1


if __name__ == "__main__":
    raise SystemExit(main())
