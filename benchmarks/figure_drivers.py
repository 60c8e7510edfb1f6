"""What a student's page sends a live figure's kernel side during a drag.

A driver is the page half of one widget protocol, for a simulated student
(:mod:`benchmarks.kernel_page`): it recognises the figure's widget models
among the kernel's ``comm_open`` messages, answers the kernel as the page
does, and sends the messages the page sends while a control point is
dragged, at the page's rate. It counts what comes back.
"""

from __future__ import annotations

import json
import math
import threading
import time


class IpymplDrag:
    """The live figures on ipympl (a PNG frame per update, drawn by the kernel).

    The page (ipympl's canvas view) sets each canvas up with
    ``send_image_mode``, ``set_device_pixel_ratio``, ``refresh`` and
    ``initialized``; it answers each frame's ``draw`` event with a ``draw``
    message (splinekit's acknowledgement: at most two frames in flight) and
    each binary frame with ``ack``; during a drag it sends
    ``motion_notify`` at most every 33 ms (the canvas's
    ``pan_zoom_throttle``), independent of the frames.
    """

    name = "ipympl (PNG frames from the kernel)"
    MOVE_INTERVAL = 0.033
    #: in a browser: the canvas that takes the mouse, one per live figure
    CANVAS_SELECTOR = ".jupyter-matplotlib-figure canvas:last-of-type"

    def __init__(self, socket):
        self.socket = socket
        self.canvases: list[str] = []
        self.frames = 0  # frames the kernel sent (one per shown update)
        self.frame_bytes = 0
        self._lock = threading.Lock()
        socket.comm_openers.append(self._opened)

    def _opened(self, message: dict) -> bool:
        content = message["content"]
        state = content.get("data", {}).get("state", {})
        if content.get("target_name") != "jupyter.widget":
            return False
        if state.get("_model_name") != "MPLCanvasModel":
            return False
        comm = content["comm_id"]
        self.canvases.append(comm)
        self.socket.comm_handlers[comm] = lambda m, comm=comm: self._message(comm, m)
        return True

    def _custom(self, comm: str, content: dict) -> None:
        self.socket.comm_send(comm, {"method": "custom", "content": content})

    def _message(self, comm: str, message: dict) -> None:
        data = message["content"].get("data", {})
        if data.get("method") != "custom":
            return
        payload = data.get("content", {}).get("data")
        try:
            event = json.loads(payload) if isinstance(payload, str) else {}
        except ValueError:
            return
        if event.get("type") == "binary":
            with self._lock:
                self.frame_bytes += sum(len(b) for b in message["buffers"])
            self._custom(comm, {"type": "ack"})
        elif event.get("type") == "draw":
            with self._lock:
                self.frames += 1
            self._custom(comm, {"type": "draw"})

    def show(self) -> None:
        """The page displays the figures: set every canvas up."""
        for comm in self.canvases:
            self._custom(comm, {"type": "send_image_mode"})
            self._custom(comm, {"type": "set_device_pixel_ratio", "device_pixel_ratio": 1})
            self._custom(comm, {"type": "refresh"})
            self._custom(comm, {"type": "initialized"})

    @staticmethod
    def _where(socket, figure: str) -> dict:
        return socket.evaluate(
            f"dict(model={figure}.figure.canvas.model_id, "
            f"height=float({figure}.figure.bbox.height), "
            f"xy=[float(v) for v in {figure}._targets()[0][1].transData.transform("
            f"{figure}._targets()[0][2][3])])"
        )

    def target(self, figure: str) -> dict:
        """Where the drag starts: the canvas of ``figure`` (a widget variable
        of the lesson) and the canvas pixel of its fourth control point."""
        info = self._where(self.socket, figure)
        return {"comm": info["model"], "x": info["xy"][0], "y": info["height"] - info["xy"][1]}

    @classmethod
    def css_target(cls, socket, figure: str) -> dict:
        """In a browser (device pixel ratio 1): the CSS pixel of the point from
        the top left of the figure's canvas; lesson 05's CurveEditor is its
        first live figure."""
        info = cls._where(socket, figure)
        return {"nth": 0, "x": info["xy"][0], "y": info["height"] - info["xy"][1]}

    def drag(self, target: dict, seconds: float) -> dict:
        """Press on the point, circle it (radius 25 px) for ``seconds``, release."""
        comm, x0, y0 = target["comm"], target["x"], target["y"]

        def mouse(kind: str, x: float, y: float, buttons: int) -> None:
            self._custom(comm, {"type": kind, "x": x, "y": y, "button": 0, "buttons": buttons,
                                "modifiers": [], "guiEvent": {}})

        frames_before = self.frames
        mouse("button_press", x0, y0, 1)
        start = time.monotonic()
        moves = 0
        deadline = start + seconds
        while True:
            now = time.monotonic()
            if now >= deadline:
                break
            angle = 2 * math.pi * (now - start) / 2.0
            mouse("motion_notify", x0 + 25 * math.sin(angle), y0 + 25 * (1 - math.cos(angle)), 1)
            moves += 1
            time.sleep(max(0.0, self.MOVE_INTERVAL - (time.monotonic() - now)))
        elapsed = time.monotonic() - start
        mouse("button_release", x0, y0, 0)
        return {"moves": moves, "updates": self.frames - frames_before, "seconds": elapsed}


DRIVERS = {"ipympl": IpymplDrag}
