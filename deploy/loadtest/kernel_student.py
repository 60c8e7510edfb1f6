"""A student whose page is Python (no browser), for :mod:`.classroom`: the
hub's login form and the server's API over HTTP, the lesson run cell by
cell over the kernel's websocket (:mod:`.kernel_page`), as JupyterLab's
"Run All" does, and the figure driven by the messages its page sends
(:mod:`.figure_page`)."""

from __future__ import annotations

import time

import psutil
import requests

from .figure_page import FigurePage
from .hub import Hub
from .kernel_page import KernelSocket
from .student import DragCpu, StudentResult, cpu_seconds, measure_memory


class KernelStudent:
    """A student whose page is Python (no browser)."""

    def __init__(self, hub: Hub, name: str, lesson: str):
        self.hub, self.name, self.lesson = hub, name, lesson
        self.http = requests.Session()
        self.result = StudentResult(name)
        self.socket: KernelSocket | None = None
        self.figures: FigurePage | None = None
        self.kernel: psutil.Process | None = None
        self.kernel_id = ""

    def _xsrf(self) -> dict:
        token = self.http.cookies.get("_xsrf", path=f"/user/{self.name}/")
        return {"X-XSRFToken": token} if token else {}

    def log_in(self, timeout: float = 240.0) -> None:
        url = self.hub.url
        start = time.monotonic()
        self.clock = time.time()  # when the login began (the pull log's clock)
        self.http.get(f"{url}/hub/login", timeout=30)
        self.http.post(f"{url}/hub/login", timeout=60, data={
            "username": self.name, "password": "class", "_xsrf": self.http.cookies.get("_xsrf"),
        })
        phases = self.result.phases
        phases["login"] = time.monotonic() - start
        deadline = start + timeout
        while True:
            # the hub answers 424 while the server is not up; the server itself
            # answers (403 without its own login, 200 with it) once it is
            answer = self.http.get(f"{url}/user/{self.name}/api/status", timeout=30)
            if answer.status_code in (200, 403) and answer.url.startswith(
                    f"{url}/user/{self.name}/"):
                break
            if time.monotonic() > deadline:
                raise TimeoutError(f"{self.name}: no server after {timeout:.0f} s "
                                   f"({answer.status_code})")
            time.sleep(0.5)
        phases["spawn"] = time.monotonic() - start - phases["login"]
        server = self.hub.server_of(self.name)
        if server is not None:  # the shell's git (waited for) and the server itself
            times = server.cpu_times()
            self.result.phases_cpu["pull"] = times.children_user + times.children_system
            self.result.phases_cpu["server start"] = times.user + times.system
        # the lab page, as a browser opens it: the server's OAuth login with the
        # hub (redirects), then the page, which sets the server's _xsrf cookie
        page = self.http.get(f"{url}/user/{self.name}/lab/tree/{self.lesson}", timeout=60)
        page.raise_for_status()
        self.http.get(f"{url}/user/{self.name}/api/status", timeout=30).raise_for_status()
        self.result.login_to_server = time.monotonic() - start
        phases["lab"] = self.result.login_to_server - phases["login"] - phases["spawn"]
        self._start = start

    def run_lesson(self) -> None:
        base = f"{self.hub.url}/user/{self.name}"
        notebook = self.http.get(f"{base}/api/contents/{self.lesson}", timeout=60,
                                 params={"content": "1"})
        notebook.raise_for_status()
        cells = notebook.json()["content"]["cells"]
        opened = time.monotonic()
        session = self.http.post(f"{base}/api/sessions", headers=self._xsrf(), timeout=60, json={
            "path": self.lesson, "name": self.lesson.rsplit("/", 1)[-1], "type": "notebook",
            "kernel": {"name": "python3"},
        })
        session.raise_for_status()
        self.kernel_id = session.json()["kernel"]["id"]
        cookies = "; ".join(f"{c.name}={c.value}" for c in self.http.cookies)
        ws_url = base.replace("http://", "ws://") + f"/api/kernels/{self.kernel_id}/channels"
        self.socket = KernelSocket(ws_url, cookies, self.name)
        self.figures = FigurePage(self.socket)
        self.socket.execute("", timeout=180)  # the kernel is up and answers
        phases, phases_cpu = self.result.phases, self.result.phases_cpu
        phases["kernel"] = time.monotonic() - opened
        kernel = self.hub.kernel_of(self.name, self.kernel_id)
        used = cpu_seconds([kernel] if kernel else [])
        phases_cpu["kernel"] = used
        code = [c for c in cells if c["cell_type"] == "code"]
        for number, cell in enumerate(code, 1):
            source = cell["source"] if isinstance(cell["source"], str) else "".join(cell["source"])
            began = time.monotonic()
            reply = self.socket.execute(source, timeout=180)
            phases[f"cell {number}"] = time.monotonic() - began
            if kernel is not None:
                used, before = cpu_seconds([kernel]), used
                phases_cpu[f"cell {number}"] = used - before
            if reply.get("status") != "ok" and reply.get("ename") not in (None,):
                self.result.cell_errors.append(f"{reply.get('ename')}: {reply.get('evalue')}")
        self.figures.show()  # the page displays the figures
        self.result.login_to_lesson = time.monotonic() - self._start
        self.kernel = self.hub.kernel_of(self.name, self.kernel_id)

    def measure_memory(self) -> None:
        measure_memory(self)

    def prepare_drag(self, figure: str, cell: str | None = None) -> dict:
        """Where to drag ``figure`` (after running ``cell``, which shows it,
        if given)."""
        if cell is not None:
            reply = self.socket.execute(cell, timeout=180)
            if reply.get("status") != "ok":
                raise RuntimeError(f"{figure}: {reply.get('ename')}: {reply.get('evalue')}")
            self.figures.show()
        return {**self.figures.target(figure), "figure": figure}

    def drag(self, target: dict, seconds: float) -> None:
        with DragCpu(self):
            self.result.drag = self.figures.drag(target, seconds)
            time.sleep(0.3)  # the release's answer
        # the kernel holds the point where the page let it go
        held = self.socket.evaluate(
            f"[float(v) for v in {target['figure']}.points[{target['index']}]]")
        released = self.result.drag["released"]
        self.result.drag["held"] = len(held) == len(released) and all(
            abs(a - b) <= 1e-9 for a, b in zip(held, released, strict=True))

    def close(self) -> None:
        if self.socket is not None:
            self.socket.close()
