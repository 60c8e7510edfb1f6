"""What a student's page sends a live figure's kernel side during a drag.

:class:`FigurePage` is the page half of the live figures' protocol
(``splinekit/widgets/page.js``) for a simulated student
(:mod:`.kernel_page`): it recognises the figure's widget models among the
kernel's ``comm_open`` messages, answers the kernel as the page does, and
sends the messages the page sends while a control point is dragged, at the
page's rate. It counts what comes back.
"""

from __future__ import annotations

import math
import threading
import time


class FigurePage:
    """The live figures' page (anywidget, splinekit.widgets.page, ``page.js``):
    the page draws the moving layers itself as ``W @ P`` and tells the
    kernel about the drag in paced custom messages.

    What ``page.js`` sends, and this sends the same way:

    - on display: ``{"type": "view", "dpr", "fit"}`` (unpaced); each picture
      the kernel puts into the ``image`` trait is answered by
      ``{"type": "image-ack", "version"}`` (unpaced);
    - a drag: ``press`` (target, index), ``move`` (target, index, ``xy`` in
      data coordinates) for each pointer move (60 a second), ``release``
      (with the final ``xy``); each carries a ``seq`` and is answered by the
      kernel's ``{"type": "ack", "seq"}``; at most two are unanswered,
      consecutive moves are merged (the newest wins), and moves of a target
      the page draws itself (``local``) go at most every
      ``scene["move_interval_ms"]`` (0: as fast as the answers come).

    Counted: messages sent, answers (acks) and how long each took, updates
    (``update`` trait changes) the kernel pushed.
    """

    name = "anywidget (page draws W @ P; paced messages to the kernel)"
    POINTER_INTERVAL = 1 / 60
    IN_FLIGHT = 2
    LOST_AFTER = 2.0
    #: in a browser: the canvas of what moves, which takes the pointer
    CANVAS_SELECTOR = ".splinekit-live-overlay"

    def __init__(self, socket):
        self.socket = socket
        self.canvases: dict[str, dict] = {}  # comm id -> scene
        self.acks = 0
        self.updates = 0
        self.images = 0
        self.latencies: list[float] = []
        self._sent_at: dict[int, float] = {}
        self._in_flight = 0
        self._seq = 0
        self._lock = threading.Condition()
        socket.comm_openers.append(self._opened)

    def _opened(self, message: dict) -> bool:
        """Take the comm of a new widget model if it is a live figure's page."""
        content = message["content"]
        if content.get("target_name") != "jupyter.widget":
            return False
        comm = content["comm_id"]
        if not self._takes(comm, content.get("data", {}).get("state", {})):
            return False
        self.socket.comm_handlers[comm] = lambda m, comm=comm: self._message(comm, m)
        return True

    def _takes(self, comm: str, state: dict) -> bool:
        """Whether the widget model ``comm`` (its first ``state``) is a live
        figure's page; if so, note its scene."""
        if "scene" not in state or "update" not in state or "image_meta" not in state:
            return False
        self.canvases[comm] = state.get("scene") or {}
        return True

    def _message(self, comm: str, message: dict) -> None:
        data = message["content"].get("data", {})
        method = data.get("method")
        if method == "update":
            state = data.get("state", {})
            if "scene" in state:
                self.canvases[comm] = state["scene"]
            if "update" in state:
                with self._lock:
                    self.updates += 1
            if "image_meta" in state:
                self.images += 1
                self._custom(comm, {"type": "image-ack",
                                    "version": state["image_meta"].get("version")})
        elif method == "custom":
            content = data.get("content", {})
            if content.get("type") == "ack":
                with self._lock:
                    sent = self._sent_at.pop(content.get("seq"), None)
                    if sent is not None:
                        self.latencies.append(time.monotonic() - sent)
                        self._in_flight = max(0, self._in_flight - 1)
                    self.acks += 1
                    self._lock.notify_all()

    def _custom(self, comm: str, content: dict) -> None:
        self.socket.comm_send(comm, {"method": "custom", "content": content})

    def show(self) -> None:
        """The page displays the figures: it tells each its view."""
        for comm in self.canvases:
            self._custom(comm, {"type": "view", "dpr": 1, "fit": 1})

    @staticmethod
    def _where(socket, figure: str) -> dict:
        return socket.evaluate(
            f"(lambda f, page: dict(model=page.model_id, target=f._targets()[0][0], "
            f"xy=[float(v) for v in f._targets()[0][2][3]], "
            f"pixel=[float(v) for v in f._targets()[0][1].transData.transform("
            f"f._targets()[0][2][3])], height=float(f.figure.bbox.height)))"
            f"({figure}, next(v for v in vars({figure}).values() "
            f"if type(v).__name__ == 'PageCanvas'))"
        )

    def target(self, figure: str) -> dict:
        info = self._where(self.socket, figure)
        return {"comm": info["model"], "target": info["target"], "index": 3, "xy": info["xy"]}

    @classmethod
    def css_target(cls, socket, figure: str) -> dict:
        """In a browser (device pixel ratio 1, the figure at its natural size):
        the CSS pixel of the point from the top left of the figure's overlay."""
        info = cls._where(socket, figure)
        return {"nth": 0, "x": info["pixel"][0], "y": info["height"] - info["pixel"][1]}

    def _paced_send(self, comm: str, message: dict, deadline: float) -> bool:
        """Send when fewer than IN_FLIGHT are unanswered (answers lost for
        LOST_AFTER seconds count as none, as in the page)."""
        with self._lock:
            while self._in_flight >= self.IN_FLIGHT:
                oldest = min(self._sent_at.values(), default=time.monotonic())
                if time.monotonic() - oldest > self.LOST_AFTER:
                    self._in_flight = 0
                    self._sent_at.clear()
                    break
                left = deadline - time.monotonic()
                if left <= 0:
                    return False
                self._lock.wait(timeout=min(left, 0.05))
            self._seq += 1
            message = {**message, "seq": self._seq}
            self._sent_at[self._seq] = time.monotonic()
            self._in_flight += 1
        self._custom(comm, message)
        return True

    def drag(self, target: dict, seconds: float) -> dict:
        """Press the point, circle it (radius 0.3 in data units) with 60
        pointer moves a second for ``seconds``, release; moves are merged
        while two messages are unanswered, as the page does."""
        comm, name, index = target["comm"], target["target"], target["index"]
        x0, y0 = target["xy"]
        scene = self.canvases.get(comm, {})
        info = next((t for t in scene.get("targets", []) if t.get("name") == name), {})
        # as page.js: a target the kernel draws gets every move (as fast as the
        # answers come); one the page draws, at most every move_interval_ms,
        # and with None only the release (it carries the final position)
        raw = scene.get("move_interval_ms", 0) if info.get("local") else 0
        interval = None if raw is None else raw / 1000
        acks_before, updates_before = self.acks, self.updates
        self.latencies.clear()
        start = time.monotonic()
        deadline = start + seconds
        self._paced_send(comm, {"type": "press", "target": name, "index": index}, deadline)
        sent, last_move, xy = 1, -math.inf, [x0, y0]
        while True:
            now = time.monotonic()
            if now >= deadline:
                break
            angle = 2 * math.pi * (now - start) / 2.0
            xy = [x0 + 0.3 * math.sin(angle), y0 + 0.3 * (1 - math.cos(angle))]
            # the newest pointer position goes when the pacing lets it
            if (interval is not None and now - last_move >= interval
                    and self._in_flight < self.IN_FLIGHT):
                if self._paced_send(comm, {"type": "move", "target": name, "index": index,
                                           "xy": xy}, deadline):
                    sent += 1
                    last_move = now
            time.sleep(max(0.0, self.POINTER_INTERVAL - (time.monotonic() - now)))
        elapsed = time.monotonic() - start
        self._paced_send(comm, {"type": "release", "target": name, "index": index, "xy": xy},
                         time.monotonic() + 5)
        sent += 1
        with self._lock:  # the release's answer
            end = time.monotonic() + 5
            while self._in_flight and time.monotonic() < end:
                self._lock.wait(timeout=0.05)
        latencies = sorted(self.latencies)
        return {
            "moves": sent, "updates": self.acks - acks_before, "seconds": elapsed,
            "released": xy,
            "kernel_updates": self.updates - updates_before,
            "interval_ms": None if interval is None else 1000 * interval,
            "latency_ms": 1000 * latencies[len(latencies) // 2] if latencies else float("nan"),
        }

