"""A student in headless Chromium: the hub's login page, JupyterLab, the mouse.

Used by :mod:`deploy.loadtest.classroom` for a few students of each class (a
browser costs a few hundred MB and much CPU, so on 2 cores only a few).
Everything the student does goes through the page: the login form, the
lesson opened by its URL, "Run All Cells" from the Run menu, the drag with
the mouse. Two things are asked outside the page: where the control point
is on the canvas (the lesson's kernel is asked over a second connection,
as a teacher looking at the code would know), and which process is the
kernel (for its CPU time).

The updates a student sees are counted in the page: a requestAnimationFrame
loop counts the frames in which a canvas of the figure was drawn on
(``drawImage``, ``putImageData``, ``stroke`` or ``fill`` of its 2-D context).
"""

from __future__ import annotations

import os
import re
import time

import requests

from .figure_page import FigurePage
from .kernel_page import KernelSocket
from .student import DragCpu, StudentResult, measure_memory

CHROMIUM = os.environ.get("SPLINEKIT_CHROMIUM", "/usr/bin/chromium")
CHROMIUM_FLAGS = [
    "--no-sandbox", "--disable-gpu", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--no-first-run", "--disable-quic",
    "--disable-dev-shm-usage",
]

#: Counts animation frames in which a watched canvas was drawn on.
_WATCH = """
(() => {
  const proto = CanvasRenderingContext2D.prototype;
  window.__splinekit = { drawn: false, frames: 0, counting: false };
  for (const name of ["drawImage", "putImageData", "stroke", "fill"]) {
    const original = proto[name];
    proto[name] = function (...args) {
      if (window.__splinekit.counting && this.canvas.closest("[data-splinekit-watch]")) {
        window.__splinekit.drawn = true;
      }
      return original.apply(this, args);
    };
  }
  const tick = () => {
    if (window.__splinekit.drawn) { window.__splinekit.frames += 1; }
    window.__splinekit.drawn = false;
    requestAnimationFrame(tick);
  };
  requestAnimationFrame(tick);
})();
"""


#: Pointer moves at 60 Hz around (x0, y0) for ``seconds``, dispatched to the
#: element under the pointer (the figure's overlay holds the pointer capture).
_POINTER_MOVES = """
([x0, y0, seconds, selector]) => new Promise((done) => {
  const start = performance.now();
  let moves = 0;
  const timer = setInterval(() => {
    const t = (performance.now() - start) / 1000;
    if (t >= seconds) { clearInterval(timer); done(moves); return; }
    const angle = 2 * Math.PI * t / 2.0;
    const x = x0 + 25 * Math.sin(angle), y = y0 + 25 * (1 - Math.cos(angle));
    const element = document.elementFromPoint(x0, y0).closest(selector)
      || document.querySelector(selector);
    element.dispatchEvent(new PointerEvent("pointermove", {
      clientX: x, clientY: y, pointerId: 1, pointerType: "mouse", isPrimary: true,
      buttons: 1, bubbles: true, cancelable: true }));
    moves += 1;
  }, 1000 / 60);
})
"""


class BrowserStudent:
    """A student working in headless Chromium (used from its own thread)."""

    def __init__(self, hub, name: str, lesson: str):
        self.hub, self.name, self.lesson = hub, name, lesson
        self.result = StudentResult(name, kind="browser")
        self._playwright = self._browser = self.page = None
        self.kernel = None
        self.kernel_id = ""
        self.socket = None

    # -- the lesson -----------------------------------------------------------------
    def log_in(self) -> None:
        from playwright.sync_api import sync_playwright

        self._playwright = sync_playwright().start()
        self._browser = self._playwright.chromium.launch(
            executable_path=CHROMIUM, headless=True, args=CHROMIUM_FLAGS)
        context = self._browser.new_context(viewport={"width": 1400, "height": 1000})
        context.add_init_script(_WATCH)
        self.page = context.new_page()
        start = time.monotonic()
        lab = f"/user/{self.name}/lab/tree/{self.lesson}"
        self.page.goto(f"{self.hub.url}/hub/login?next={lab}", timeout=60_000)
        self.page.fill("#username_input", self.name)
        self.page.fill("#password_input", "class")
        self.page.click("#login_submit")
        # the hub shows its spawn page, then sends the browser on to the lesson
        self.page.wait_for_selector(".jp-NotebookPanel .jp-Cell", timeout=240_000)
        self.result.login_to_server = time.monotonic() - start
        self._start = start

    def _kernel_idle(self) -> bool:
        """The status bar says the notebook's kernel is idle."""
        text = self.page.locator(".jp-StatusBar-Widget").all_inner_texts()
        return any("| Idle" in t for t in text) and not any("No Kernel" in t for t in text)

    def _prompts(self) -> list[str]:
        return self.page.evaluate(
            """() => Array.from(document.querySelectorAll(
                     '.jp-NotebookPanel .jp-CodeCell .jp-InputArea-prompt'))
                     .map(e => e.textContent.trim())""")

    def run_lesson(self, timeout: float = 300) -> None:
        """Run > Run All Cells, and wait until every code cell has run."""
        page = self.page
        deadline = time.monotonic() + timeout
        while not (self._kernel_idle() and len(self._prompts()) > 1):
            if time.monotonic() > deadline:
                raise TimeoutError(f"{self.name}: the notebook's kernel is not idle")
            page.wait_for_timeout(300)
        page.locator(".lm-MenuBar-itemLabel", has_text="Run").first.click()
        page.locator(".lm-Menu-itemLabel", has_text="Run All Cells").first.click()
        page.wait_for_timeout(1000)
        while True:
            prompts = self._prompts()
            if all(re.fullmatch(r"\[\d+\]:", p) for p in prompts) and self._kernel_idle():
                break
            if time.monotonic() > deadline:
                raise TimeoutError(f"{self.name}: cells still running after {timeout:.0f} s")
            page.wait_for_timeout(300)
        page.wait_for_timeout(800)  # the widget views render
        errors = page.evaluate(
            """() => Array.from(document.querySelectorAll(
                     '.jp-NotebookPanel .jp-OutputArea-output[data-mime-type*="stderr"], '
                     + '.jp-NotebookPanel .jp-RenderedText[data-mime-type*="error"]'))
                     .map(e => e.textContent.slice(0, 200))""")
        self.result.cell_errors += [e for e in errors if "Error" in e or "Traceback" in e]
        self.result.login_to_lesson = time.monotonic() - self._start
        self._connect_kernel()

    def _connect_kernel(self) -> None:
        """A second connection to the lesson's kernel (the harness's questions)."""
        http = requests.Session()
        for cookie in self.page.context.cookies():
            http.cookies.set(cookie["name"], cookie["value"], path=cookie["path"])
        base = f"{self.hub.url}/user/{self.name}"
        sessions = http.get(f"{base}/api/sessions", timeout=30).json()
        self.kernel_id = next(s["kernel"]["id"] for s in sessions
                              if s["path"].endswith(self.lesson.rsplit("/", 1)[-1]))
        cookies = "; ".join(f"{c.name}={c.value}" for c in http.cookies)
        ws = base.replace("http://", "ws://") + f"/api/kernels/{self.kernel_id}/channels"
        self.socket = KernelSocket(ws, cookies, self.name)
        self.kernel = self.hub.kernel_of(self.name, self.kernel_id)

    def measure_memory(self) -> None:
        measure_memory(self)

    # -- the drag ----------------------------------------------------------------------
    def prepare_drag(self, figure: str, cell: str | None = None) -> dict:
        if cell is not None:
            raise ValueError("a student in Chromium drags the lesson's own figure "
                             f"(cell=None), not {figure!r}")
        where = FigurePage.css_target(self.socket, figure)
        element = self.page.locator(FigurePage.CANVAS_SELECTOR).nth(where["nth"])
        element.scroll_into_view_if_needed()
        self.page.wait_for_timeout(500)
        element.evaluate("e => e.closest('.jp-OutputArea-output')"
                         ".setAttribute('data-splinekit-watch', '')")
        box = element.bounding_box()
        self._overlay = element
        return {"x": box["x"] + where["x"], "y": box["y"] + where["y"]}

    def _sent(self) -> dict:
        """What the figure's page has sent its kernel (numbered messages) and
        the answers it got, from the page's probe."""
        return self._overlay.evaluate(
            "e => { const s = e.closest('.splinekit-live').__splinekit.stats; "
            "return {sent: s.sent, acks: s.acks}; }")

    def drag(self, target: dict, seconds: float) -> None:
        page = self.page
        cpu = DragCpu(self).__enter__()
        x0, y0 = target["x"], target["y"]
        page.mouse.move(x0, y0)
        before = self._sent()
        page.evaluate("() => { window.__splinekit.frames = 0; "
                      "window.__splinekit.counting = true; }")
        page.mouse.down()
        start = time.monotonic()
        # 60 pointer moves a second from a timer in the page (a Python loop
        # of mouse.move calls reaches only ~20 a second on 2 busy cores);
        # the press and the release are the real mouse's
        moves = page.evaluate(_POINTER_MOVES, [x0, y0, seconds, FigurePage.CANVAS_SELECTOR])
        elapsed = time.monotonic() - start
        page.mouse.move(x0 + 20, y0 - 30)  # let go a little away from where it started
        page.mouse.up()
        frames = page.evaluate("() => { window.__splinekit.counting = false; "
                               "return window.__splinekit.frames; }")
        page.wait_for_timeout(300)
        after = self._sent()
        # moves: the messages the page sent the kernel (as for a simulated
        # page); updates: the frames it drew
        self.result.drag = {"moves": after["sent"] - before["sent"], "updates": frames,
                            "seconds": elapsed, "pointer_moves": moves,
                            "kernel_answers": after["acks"] - before["acks"]}
        cpu.__exit__(None, None, None)

    def screenshot(self, path) -> None:
        self.page.screenshot(path=str(path))

    def close(self) -> None:
        if self.socket is not None:
            self.socket.close()
        try:
            if self._browser is not None:
                self._browser.close()
        finally:
            if self._playwright is not None:
                self._playwright.stop()
