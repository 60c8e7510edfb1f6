"""A whole class at once: the one-machine hub under N simulated students.

``python -m deploy.loadtest`` starts deploy/one-machine's hub on
127.0.0.1 (dummy authenticator, local process spawner, free ports) and, for
each class size N, lets N students at once

1. log in (the hub's login form), which starts their server; the server
   pulls the lessons (nbgitpuller) into the student's home,
2. open lesson 05 and run it top to bottom (a notebook session, every code
   cell through the kernel's websocket, as JupyterLab's "Run All" does),
3. drag a control point of the lesson's CurveEditor for a while, all
   students at the same time (``--figure kernel``: of a CurveEditor whose
   curve the kernel computes, shown after the lesson; see :mod:`.figures`).

Simulated students are pages without a browser (:mod:`.kernel_student`):
they send the kernel exactly the widget messages the page sends
(:mod:`.figure_page`). ``--browsers K`` makes K of them real
headless Chromium pages instead (JupyterLab, the mouse on the figure).

Measured per student: seconds from login to a running lesson (server
started, lessons pulled, every cell run), memory (RSS and PSS of the
server plus the lesson's kernel), the kernel's CPU time per drag update,
the updates a second each student gets while all drag (where the kernel
hears the moves, or the student is a browser), how long the release's
answer takes and whether the kernel holds the point let go. Across the
class: the hub's and the proxy's memory, the machine's load. Each class
size starts from a fresh hub (so first-login clones are measured), and is
stopped, with every process group it started, before the next.
"""

from __future__ import annotations

import argparse
import json
import os
import pathlib
import platform
import statistics
import sys
import tempfile
import threading
import time
import traceback

import psutil

from .browser_student import BrowserStudent
from .figure_page import FigurePage
from .figures import FIGURES, LESSON
from .hub import Hub
from .kernel_student import KernelStudent
from .student import cpu_seconds, rss_bytes

SIZES = (1, 2, 4, 8, 16)
#: a student "gets a live figure" when the drag shows at least this many
#: updates a second: frames drawn by a browser student's page; for a
#: simulated page whose kernel hears the moves, the kernel's answers (the
#: page draws the curve itself at the screen's rate, and what the kernel
#: draws follows each answer; below ~10 a second it visibly trails the
#: pointer)
USABLE_UPDATES = 10.0
#: a page that sends only the press and the release (it draws all that
#: moves): the release answered within this, as an answer is due every
#: 1 / USABLE_UPDATES s with two unanswered
RELEASE_WITHIN_MS = 2 * 1000 / USABLE_UPDATES


def _student_thread(student, barrier: threading.Barrier, seconds: float,
                    figure: str = "lesson") -> None:
    """One student's lesson: log in, run the lesson, wait for the class, drag."""
    try:
        _lesson(student, barrier, seconds, figure)
    finally:
        try:
            student.close()  # in this thread: a browser belongs to the thread that opened it
        except Exception as error:
            student.result.error = student.result.error or f"closing: {error}"


def _lesson(student, barrier: threading.Barrier, seconds: float, figure: str) -> None:
    try:
        student.log_in()
        student.run_lesson()
        student.measure_memory()
        target = student.prepare_drag(*FIGURES[figure])
        ready = True
    except Exception as error:
        student.result.error = f"{type(error).__name__}: {error}"
        traceback.print_exc()
        ready = False
    try:
        barrier.wait(timeout=600)  # everyone drags at the same time
    except threading.BrokenBarrierError:
        pass
    if not ready:
        return
    try:
        student.drag(target, seconds)
        student.measure_memory()
    except Exception as error:
        student.result.error = f"{type(error).__name__}: {error}"


def run_class(size: int, seconds: float, work: pathlib.Path, browsers: int = 0,
              figure: str = "lesson") -> dict:
    """One class of ``size`` students on a fresh hub, dragging ``figure`` (a
    key of :data:`.figures.FIGURES`); returns its measurements."""
    if figure not in FIGURES:
        raise ValueError(f"figure must be one of {', '.join(FIGURES)}, got {figure!r}")
    if browsers and FIGURES[figure][1] is not None:
        raise ValueError(f"students in Chromium drag the lesson's figure, not {figure!r}")
    from .arrival import split_spawn

    load_before = os.getloadavg()
    with Hub(work / f"class-{size}") as hub:
        students = [KernelStudent(hub, f"student{i:02d}", LESSON)
                    for i in range(size - browsers)]
        students += [BrowserStudent(hub, f"browser{i:02d}", LESSON) for i in range(browsers)]
        drag_window: dict = {}

        def dragging_starts() -> None:  # runs once, when every student is ready
            drag_window["start"] = time.monotonic()
            drag_window["infra"] = cpu_seconds(hub.infrastructure())

        barrier = threading.Barrier(len(students), action=dragging_starts)
        threads = [threading.Thread(target=_student_thread,
                                    args=(s, barrier, seconds, figure), daemon=True)
                   for s in students]
        me = psutil.Process()
        mine_before = me.cpu_times()
        wall = time.monotonic()
        infra_before = cpu_seconds(hub.infrastructure())
        for thread in threads:
            thread.start()
        for thread in threads:
            thread.join(timeout=900)
        infra = hub.infrastructure()
        infra_cpu = cpu_seconds(infra) - infra_before
        drag_s = time.monotonic() - drag_window.get("start", time.monotonic())
        infra_drag_cpu = cpu_seconds(infra) - drag_window.get("infra", cpu_seconds(infra))
        infra_mb = sum(rss_bytes(p) for p in infra) / 2**20
        mine = me.cpu_times()
        wall = time.monotonic() - wall
        for student in students:  # the spawn's steps: the pull, then the server's start
            if isinstance(student, KernelStudent) and hasattr(student, "clock"):
                split_spawn(hub, student, student.clock)
        results = [s.result for s in students]
    return {
        "left_running": hub.left_running(),
        "drag_s": drag_s, "infra_drag_cpu_s": infra_drag_cpu,
        "size": size, "figure": figure, "results": results, "infra_mb": infra_mb,
        "infra_cpu_s": infra_cpu,
        "harness_cpu_s": (mine.user + mine.system) - (mine_before.user + mine_before.system),
        "wall_s": wall, "load_before": load_before, "load_after": os.getloadavg(),
    }


def _median(values) -> float:
    values = [v for v in values if v == v]
    return statistics.median(values) if values else float("nan")


def summarize(run: dict) -> dict:
    results = run["results"]
    ok = [r for r in results if not r.error and not r.cell_errors]
    rates = [r.updates_per_s for r in ok if r.rated]
    checked = [r for r in ok if r.drag and r.drag.get("held") is not None]
    return {
        "size": run["size"],
        "figure": run.get("figure", "lesson"),
        "ok": len(ok),
        "login_to_lesson_median": _median([r.login_to_lesson for r in ok]),
        "login_to_lesson_max": max([r.login_to_lesson for r in ok], default=float("nan")),
        "rss_mb": _median([r.rss_mb for r in ok]),
        "pss_mb": _median([r.pss_mb for r in ok]),
        "cpu_per_update_ms": _median([r.cpu_per_update_ms for r in ok]),
        "cpu_per_message_ms": _median([r.cpu_per_message_ms for r in ok]),
        "messages_per_s": _median([r.drag["moves"] / r.drag["seconds"] for r in ok if r.drag]),
        "latency_ms": _median([r.drag.get("latency_ms", float("nan")) for r in ok if r.drag]),
        # the pages that send the press and the release alone: their release's answer
        "release_ms_max": max([r.drag["release_ms"] for r in ok if r.drag and not r.rated
                               and r.drag.get("release_ms", float("nan")) == r.drag["release_ms"]],
                              default=float("nan")),
        "unrated": sum(1 for r in ok if r.drag and not r.rated),
        "rated": len(rates),
        "updates_min": min(rates, default=float("nan")),
        "updates_median": _median(rates),
        "held": sum(bool(r.drag["held"]) for r in checked),
        "checked": len(checked),
        "kernel_cpu_share": _median([r.kernel_cpu_s / r.drag["seconds"] for r in ok if r.drag]),
        "server_cpu_share": _median([r.server_cpu_s / r.drag["seconds"] for r in ok if r.drag]),
        "infra_drag_cpu_share": run["infra_drag_cpu_s"] / max(run["drag_s"], 1e-9),
        "infra_mb": run["infra_mb"],
        "harness_cpu_share": run["harness_cpu_s"] / max(run["wall_s"], 1e-9),
        "load": f"{run['load_before'][0]:.2f} -> {run['load_after'][0]:.2f}",
        "errors": [f"{r.name}: {r.error or '; '.join(r.cell_errors)}" for r in results
                   if r.error or r.cell_errors],
        "kinds": sorted({r.kind for r in results}),
    }


def carried(row: dict) -> bool:
    """Every student ran the lesson and dragged with the kernel keeping up:
    the kernel holds every point let go, the updates a second (where they
    say what a student sees) at least :data:`USABLE_UPDATES`, and where no
    one's do (pages that send the press and the release), the releases
    answered within :data:`RELEASE_WITHIN_MS`."""
    if row["ok"] != row["size"] or row["held"] != row["checked"]:
        return False
    if row["rated"] and not row["updates_min"] >= USABLE_UPDATES:
        return False
    return not row["unrated"] or row["release_ms_max"] <= RELEASE_WITHIN_MS


def _number(value: float, format: str = ".1f") -> str:
    return "–" if value != value else f"{value:{format}}"


def table(rows: list[dict]) -> str:
    head = ("| students | ok | login → lesson running, median / max (s) | memory per student, "
            "RSS / PSS (MB) | page messages/s | kernel CPU per message / per update (ms) | "
            "kernel answer, median / slowest release (ms) | CPU while dragging, kernel / "
            "server / hub+proxy (% of a core) | updates/s per student, min / median | "
            "hub + proxy (MB) | load |")
    lines = [head, "|" + "---|" * 11]
    for r in rows:
        lines.append(
            f"| {r['size']} | {r['ok']} | {r['login_to_lesson_median']:.1f} / "
            f"{r['login_to_lesson_max']:.1f} | {r['rss_mb']:.0f} / {r['pss_mb']:.0f} | "
            f"{r['messages_per_s']:.1f} | {r['cpu_per_message_ms']:.1f} / "
            f"{r['cpu_per_update_ms']:.1f} | {_number(r['latency_ms'], '.0f')} / "
            f"{_number(r['release_ms_max'], '.0f')} | "
            f"{100 * r['kernel_cpu_share']:.0f} / {100 * r['server_cpu_share']:.0f} / "
            f"{100 * r['infra_drag_cpu_share']:.0f} | "
            f"{_number(r['updates_min'])} / {_number(r['updates_median'])} | "
            f"{r['infra_mb']:.0f} | {r['load']} |"
        )
    return "\n".join(lines)


def sizing(rows: list[dict]) -> str:
    """The sizing rule from the table: the smallest class (least contention)
    gives the cost of one dragging student; memory is the largest median
    per student seen; the hub's own share is added once."""
    if not rows:
        return "no measurements"
    alone = min(rows, key=lambda r: r["size"])
    # of one core, while dragging: the kernel, the student's server (it relays
    # the websocket) and the student's share of the hub and proxy
    cpu = (alone["kernel_cpu_share"] + alone["server_cpu_share"]
           + alone["infra_drag_cpu_share"] / alone["size"])
    memory = max(r["rss_mb"] for r in rows if r["rss_mb"] == r["rss_mb"])
    hub = max(r["infra_mb"] for r in rows)
    lines = [
        f"one student dragging costs {100 * cpu:.0f} % of a core (kernel "
        f"{100 * alone['kernel_cpu_share']:.0f} %, server {100 * alone['server_cpu_share']:.0f} %,"
        f" hub + proxy {100 * alone['infra_drag_cpu_share'] / alone['size']:.0f} %; measured "
        f"with {alone['size']} student(s)) and {memory:.0f} MB (server + kernel RSS); "
        f"the hub, proxy and culler {hub:.0f} MB once.",
    ]
    for n in (30, 100, 300):
        cores = n * cpu
        lines.append(f"a class of {n} all dragging at once: {cores:.1f} cores, "
                     f"{(hub + n * memory) / 1024:.1f} GB")
    if cpu > 0:
        lines.append(f"so 2 cores carry about {2 / cpu:.0f} students dragging at once")
    return "\n".join(lines)


def machine() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                cpu = line.split(":", 1)[1].strip()
                break
    except OSError:
        pass
    memory = psutil.virtual_memory().total / 2**30
    return (f"{os.cpu_count()} cores ({cpu}), {memory:.0f} GiB, Python "
            f"{platform.python_version()}, {platform.system()} {platform.release()}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m deploy.loadtest",
                                     description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", default=",".join(map(str, SIZES)),
                        help="class sizes, comma-separated (default 1,2,4,8,16)")
    parser.add_argument("--drag", type=float, default=10.0, help="seconds of dragging")
    parser.add_argument("--browsers", type=int, default=0,
                        help="students (of each class) that are headless Chromium pages")
    parser.add_argument("--figure", choices=sorted(FIGURES), default="lesson",
                        help="what the students drag: lesson 05's CurveEditor (lesson, "
                             "the default) or one whose curve the kernel computes (kernel)")
    parser.add_argument("--json", type=pathlib.Path, help="also write the numbers here")
    args = parser.parse_args(argv)
    sizes = [int(s) for s in args.sizes.split(",") if s.strip()]
    if args.browsers and FIGURES[args.figure][1] is not None:
        parser.error(f"--browsers: students in Chromium drag the lesson's figure, "
                     f"not --figure {args.figure}")
    print("# A class at once: deploy/one-machine under N students\n")
    print(f"machine: {machine()}")
    print(f"widgets: {FigurePage.name}; figure: {args.figure}; "
          f"drag {args.drag:.0f} s per student; "
          f"{args.browsers} student(s) of each class in headless Chromium, the others "
          f"simulated pages (widget messages over the kernel websocket)\n", flush=True)
    rows, arrivals = [], {}
    with tempfile.TemporaryDirectory(prefix="splinekit-classroom-") as work:
        for size in sizes:
            run = run_class(size, args.drag, pathlib.Path(work),
                            browsers=min(args.browsers, size), figure=args.figure)
            rows.append(summarize(run))
            arrivals[size] = run["results"]
            print(f"N={size}: {json.dumps(rows[-1], default=str)}", flush=True)
    print()
    print(table(rows))
    sizes_carried = [r["size"] for r in rows if carried(r)]
    print(f"\ncarried (every student ran the lesson, the kernel held every release, "
          f">= {USABLE_UPDATES:.0f} updates/s where the kernel hears the moves, else the "
          f"release answered within {RELEASE_WITHIN_MS:.0f} ms): "
          f"{max(sizes_carried) if sizes_carried else 'none'} of sizes {sizes}")
    if arrivals:
        from .arrival import report

        largest = max(arrivals)
        print(f"\nthe arrival of the class of {largest}, step by step (simulated students):\n")
        print(report({"results": [r for r in arrivals[largest] if r.kind == "kernel"],
                      "left_running": []}))
    print("\nsizing rule: " + sizing(rows))
    for r in rows:
        for line in r["errors"]:
            print(f"  N={r['size']} {line}")
    if args.json:
        args.json.write_text(json.dumps({"machine": machine(), "rows": rows}, indent=2,
                                        default=str))
    return 0


if __name__ == "__main__":
    sys.exit(main())
