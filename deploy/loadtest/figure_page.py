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
    the page draws the moving layers itself as ``W @ P`` (and the layers
    that follow their points by a rule it knows, ``follow: "hull"``) and
    tells the kernel about the drag in paced custom messages.

    What ``page.js`` sends, and this sends the same way:

    - on display: ``{"type": "view", "dpr", "fit"}`` (unpaced); each picture
      the kernel puts into the ``image`` trait is answered by
      ``{"type": "image-ack", "version"}`` (unpaced);
    - a drag: ``press`` (target, index), ``move`` (target, index, ``xy`` in
      data coordinates) for the pointer's moves (60 a second), ``release``
      (with the final ``xy``); each carries a ``seq`` and is answered by the
      kernel's ``{"type": "ack", "seq"}``; at most ``pacing["in_flight"]``
      are unanswered (one unanswered ``pacing["lost_after_ms"]`` counts as
      lost), consecutive moves are merged (the newest wins);
    - which moves go (``page.js``'s ``moveInterval``, asked for each move
      from the scene the kernel holds then): every one, as fast as the
      answers come, for a target the kernel moves (``local`` false); for a
      target the page draws itself, at most every
      ``scene["move_interval_ms"]`` (0 or missing: as fast as the answers
      come; None: none, the release carries the final position). The
      kernel sets 0 while a visible layer of its data depends on the
      points (it must hear every move to draw it), None otherwise;
    - after the release, the ``points`` trait with the target's points as
      let go (a widget state update, as ``model.save_changes()`` sends it).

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
        #: comm id -> the model's other traits the page reads: ``update``
        #: (the points, which layers are visible), ``points``, ``pacing``
        self.models: dict[str, dict] = {}
        self.acks = 0
        self.updates = 0
        self.images = 0
        self.latencies: list[float] = []
        self.answered: dict[int, float] = {}  # seq -> seconds until its answer
        self._shown: set[str] = set()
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
        figure's page; if so, note its scene and what the page reads."""
        if "scene" not in state or "update" not in state or "image_meta" not in state:
            return False
        self.canvases[comm] = state.get("scene") or {}
        self.models[comm] = {}
        self._note(comm, state)
        return True

    def _note(self, comm: str, state: dict) -> None:
        model = self.models.setdefault(comm, {})
        if "scene" in state:
            self.canvases[comm] = state["scene"] or {}
        for key in ("update", "pacing"):
            if key in state:
                model[key] = state[key] or {}
        if "points" in state or "points" in state.get("update", {}):
            # the page's copy of the points, as page.js's figure.points: the
            # kernel's ``update``, and the ``points`` trait
            points = dict(model.get("points", {}))
            points.update(state.get("update", {}).get("points", {}) or {})
            points.update(state.get("points") or {})
            model["points"] = points

    def _message(self, comm: str, message: dict) -> None:
        data = message["content"].get("data", {})
        method = data.get("method")
        if method == "update":
            state = data.get("state", {})
            self._note(comm, state)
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
                        self.answered[content.get("seq")] = self.latencies[-1]
                        self._in_flight = max(0, self._in_flight - 1)
                    self.acks += 1
                    self._lock.notify_all()

    def _custom(self, comm: str, content: dict) -> None:
        self.socket.comm_send(comm, {"method": "custom", "content": content})

    def _save(self, comm: str, state: dict) -> None:
        """The page sets traits (``model.set``, ``model.save_changes()``)."""
        self.models.setdefault(comm, {}).update(state)
        self.socket.comm_send(comm, {"method": "update", "state": state, "buffer_paths": []})

    def show(self) -> None:
        """The page displays the figures not shown yet: it tells each its view."""
        for comm in list(self.canvases):
            if comm not in self._shown:
                self._shown.add(comm)
                self._custom(comm, {"type": "view", "dpr": 1, "fit": 1})

    # -- what page.js reads from the model ----------------------------------------------
    def pacing(self, comm: str) -> tuple[int, float]:
        """``(in_flight, lost_after_s)`` from the model's ``pacing`` (the
        class's defaults where the model has none)."""
        pacing = self.models.get(comm, {}).get("pacing") or {}
        in_flight = pacing.get("in_flight", self.IN_FLIGHT)
        lost = pacing.get("lost_after_ms")
        return int(in_flight), self.LOST_AFTER if lost is None else lost / 1000

    def move_interval(self, comm: str, target: str) -> float | None:
        """Seconds a move of ``target`` waits since the last one sent (None:
        no move goes, the release carries it): ``page.js``'s ``moveInterval``."""
        scene = self.canvases.get(comm, {})
        info = next((t for t in scene.get("targets", []) if t.get("name") == target), None)
        if info is not None and not info.get("local"):
            return 0.0
        interval = scene.get("move_interval_ms", 0)
        return None if interval is None else interval / 1000

    def kernel_layers(self, comm: str) -> list[str]:
        """The layers of the kernel's data that depend on points and are
        visible: what the kernel draws that moves with a drag."""
        visible = self.models.get(comm, {}).get("update", {}).get("visible", {})
        return [layer["id"] for layer in self.canvases.get(comm, {}).get("layers", [])
                if layer.get("source") == "data" and layer.get("target") is not None
                and visible.get(layer["id"], True)]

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

    def _free(self, comm: str) -> bool:
        with self._lock:
            return self._in_flight < self.pacing(comm)[0]

    def _paced_send(self, comm: str, message: dict, deadline: float) -> int | None:
        """Send when fewer than ``in_flight`` are unanswered (answers lost
        for ``lost_after`` seconds count as none, as in the page)."""
        most, lost = self.pacing(comm)
        with self._lock:
            while self._in_flight >= most:
                oldest = min(self._sent_at.values(), default=time.monotonic())
                if time.monotonic() - oldest > lost:
                    self._in_flight = 0
                    self._sent_at.clear()
                    break
                left = deadline - time.monotonic()
                if left <= 0:
                    return None
                self._lock.wait(timeout=min(left, 0.05))
            self._seq += 1
            message = {**message, "seq": self._seq}
            self._sent_at[self._seq] = time.monotonic()
            self._in_flight += 1
        self._custom(comm, message)
        return message["seq"]

    def drag(self, target: dict, seconds: float) -> dict:
        """Press the point, circle it (radius 0.3 in data units) with 60
        pointer moves a second for ``seconds``, release; a move goes when
        the scene lets it (:meth:`move_interval`, asked for each one) and
        the pacing has room, so moves are merged while the answers are
        due, as the page does. After the release the page sets ``points``."""
        comm, name, index = target["comm"], target["target"], target["index"]
        x0, y0 = target["xy"]
        acks_before, updates_before = self.acks, self.updates
        pressed_interval = self.move_interval(comm, name)
        drawn_by_kernel = self.kernel_layers(comm)
        self.latencies.clear()
        start = time.monotonic()
        deadline = start + seconds
        self._paced_send(comm, {"type": "press", "target": name, "index": index}, deadline)
        sent, moves, last_move, xy = 1, 0, -math.inf, [x0, y0]
        while True:
            now = time.monotonic()
            if now >= deadline:
                break
            angle = 2 * math.pi * (now - start) / 2.0
            xy = [x0 + 0.3 * math.sin(angle), y0 + 0.3 * (1 - math.cos(angle))]
            interval = self.move_interval(comm, name)
            # the newest pointer position goes when the scene and the pacing let it
            if (interval is not None and now - last_move >= interval and self._free(comm)):
                if self._paced_send(comm, {"type": "move", "target": name, "index": index,
                                           "xy": xy}, deadline) is not None:
                    sent += 1
                    moves += 1
                    last_move = now
            time.sleep(max(0.0, self.POINTER_INTERVAL - (time.monotonic() - now)))
        elapsed = time.monotonic() - start
        # page.js: the release into the outbox (it goes at once if there is
        # room), then the points as let go into the ``points`` trait
        points = [list(p) for p in self.models.get(comm, {}).get("points", {}).get(name, [])]
        if 0 <= index < len(points):
            points[index] = list(xy)
        release = {"type": "release", "target": name, "index": index, "xy": xy}
        saved = {"points": {**self.models.get(comm, {}).get("points", {}), name: points}}
        if self._free(comm):
            released = self._paced_send(comm, release, time.monotonic() + 5)
            if points:
                self._save(comm, saved)
        else:
            if points:
                self._save(comm, saved)
            released = self._paced_send(comm, release, time.monotonic() + 5)
        sent += 1
        with self._lock:  # the release's answer
            end = time.monotonic() + 5
            while self._in_flight and time.monotonic() < end:
                self._lock.wait(timeout=0.05)
        latencies = sorted(self.latencies)
        return {
            "moves": sent, "updates": self.acks - acks_before, "seconds": elapsed,
            "move_messages": moves, "released": xy, "saved_points": points,
            "kernel_updates": self.updates - updates_before,
            "kernel_layers": drawn_by_kernel,
            "interval_ms": None if pressed_interval is None else 1000 * pressed_interval,
            "latency_ms": 1000 * latencies[len(latencies) // 2] if latencies else float("nan"),
            "release_ms": 1000 * self.answered.get(released, float("nan")),
        }
