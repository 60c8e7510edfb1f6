"""What one student of a class load test measures, whatever drives the
page (a Python stand-in, :mod:`deploy.loadtest.classroom`, or Chromium,
:mod:`deploy.loadtest.browser_student`): the times from login to a running
lesson, the memory of the student's server and kernel, the drag's updates
and the CPU their processes spend on it."""

from __future__ import annotations

from dataclasses import dataclass, field

import psutil


@dataclass
class StudentResult:
    name: str
    kind: str = "kernel"
    login_to_server: float = float("nan")
    login_to_lesson: float = float("nan")
    cell_errors: list = field(default_factory=list)
    rss_mb: float = float("nan")
    pss_mb: float = float("nan")
    drag: dict = field(default_factory=dict)
    kernel_cpu_s: float = float("nan")
    server_cpu_s: float = float("nan")
    error: str = ""
    #: seconds of each step from login to a running lesson (a simulated
    #: student): ``login`` (the hub's form), ``spawn`` (until the server
    #: answers: lessons pulled, JupyterLab started), ``lab`` (the lab page and
    #: the server's login with the hub), ``kernel`` (a session until the
    #: kernel answers), then one entry per code cell (``cell 1``, ...)
    phases: dict = field(default_factory=dict)
    #: CPU seconds of the same steps, where one process does them: the
    #: kernel's (``kernel``: its start; ``cell k``), and the server's
    #: (``pull``: its git, ``server start``: itself, until it answered)
    phases_cpu: dict = field(default_factory=dict)

    @property
    def rated(self) -> bool:
        """Whether the drag's updates a second say what the student sees:
        a browser's frames, or the kernel's answers while its page sends it
        the moves (a page that sends only the press and the release draws
        everything that moves itself: its kernel's answers are two)."""
        return bool(self.drag) and (self.kind == "browser"
                                    or self.drag.get("interval_ms") is not None)

    @property
    def updates_per_s(self) -> float:
        if not self.drag or not self.drag.get("seconds"):
            return float("nan")
        return self.drag["updates"] / self.drag["seconds"]

    @property
    def cpu_per_message_ms(self) -> float:
        """Kernel CPU per message the page sent during the drag."""
        if not self.drag or not self.drag.get("moves"):
            return float("nan")
        return 1000.0 * self.kernel_cpu_s / self.drag["moves"]

    @property
    def cpu_per_update_ms(self) -> float:
        if not self.drag or not self.drag.get("updates"):
            return float("nan")
        return 1000.0 * self.kernel_cpu_s / self.drag["updates"]


class DragCpu:
    """CPU time the student's kernel and server use while ``with`` runs."""

    def __init__(self, student):
        self.student = student
        self.server = student.hub.server_of(student.name)

    def __enter__(self):
        self.kernel_before = cpu_seconds([self.student.kernel] if self.student.kernel else [])
        self.server_before = cpu_seconds([self.server] if self.server else [])
        return self

    def __exit__(self, *exc):
        result = self.student.result
        if self.student.kernel is not None:
            result.kernel_cpu_s = cpu_seconds([self.student.kernel]) - self.kernel_before
        if self.server is not None:
            result.server_cpu_s = cpu_seconds([self.server]) - self.server_before


def measure_memory(student) -> None:
    """RSS and PSS of the student's server and lesson kernel, in MiB."""
    processes = [p for p in (student.hub.server_of(student.name), student.kernel) if p]
    rss = pss = 0
    for process in processes:
        try:
            info = process.memory_full_info()
            rss += info.rss
            pss += getattr(info, "pss", info.rss)
        except psutil.NoSuchProcess:
            pass
    student.result.rss_mb, student.result.pss_mb = rss / 2**20, pss / 2**20


def cpu_seconds(processes) -> float:
    """User + system CPU seconds of ``processes`` (psutil), gone ones left out."""
    total = 0.0
    for process in processes:
        try:
            times = process.cpu_times()
            total += times.user + times.system
        except psutil.NoSuchProcess:
            pass
    return total


def rss_bytes(process) -> int:
    """Resident memory of ``process`` (0 once it is gone)."""
    try:
        return process.memory_info().rss
    except psutil.NoSuchProcess:
        return 0
