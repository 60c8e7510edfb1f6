"""A student's page without a browser: JupyterLab's side of the kernel
websocket, done in Python.

:class:`KernelSocket` speaks the Jupyter websocket protocol of a server's
``/api/kernels/<id>/channels`` (JSON text frames; messages with buffers as
binary frames: a count, offsets, the JSON, the buffers), runs cells the way
the notebook does (``execute_request`` on the shell channel, waiting for the
reply and the kernel going idle), and hands every ``comm_open`` and
``comm_msg`` of the kernel to the figures' page (:mod:`.figure_page`), the
way JupyterLab's widget manager hands them to the widget views.
"""

from __future__ import annotations

import ast
import json
import queue
import struct
import threading
import time
import uuid
from collections.abc import Callable
from datetime import datetime, timezone

import websocket


def unpack(frame: bytes | str) -> dict:
    """A websocket frame as a message dict (``buffers`` as bytes)."""
    if isinstance(frame, str):
        message = json.loads(frame)
        message.setdefault("buffers", [])
        return message
    count = struct.unpack_from("!I", frame, 0)[0]
    offsets = list(struct.unpack_from(f"!{count}I", frame, 4)) + [len(frame)]
    message = json.loads(frame[offsets[0]:offsets[1]].decode("utf-8"))
    message["buffers"] = [frame[offsets[i]:offsets[i + 1]] for i in range(1, count)]
    return message


def pack(message: dict) -> bytes:
    """A message with buffers as one binary frame (the inverse of unpack)."""
    buffers = [bytes(b) for b in message.get("buffers", [])]
    body = {k: v for k, v in message.items() if k != "buffers"}
    parts = [json.dumps(body).encode("utf-8"), *buffers]
    offsets = [4 * (len(parts) + 1)]
    for part in parts[:-1]:
        offsets.append(offsets[-1] + len(part))
    return struct.pack(f"!{len(parts) + 1}I", len(parts), *offsets) + b"".join(parts)


class KernelSocket:
    """One kernel's channels, as the notebook page holds them."""

    def __init__(self, url: str, cookies: str, username: str, headers: dict | None = None):
        self.session = uuid.uuid4().hex
        self.username = username
        extra = [f"Cookie: {cookies}"] + [f"{k}: {v}" for k, v in (headers or {}).items()]
        self.ws = websocket.create_connection(
            f"{url}?session_id={self.session}", header=extra, timeout=30,
            enable_multithread=True,
        )
        self.ws.settimeout(1.0)
        self._replies: dict[str, queue.Queue] = {}
        self._lock = threading.Lock()
        self.comm_handlers: dict[str, Callable[[dict], None]] = {}
        self.comm_openers: list[Callable[[dict], bool]] = []
        self.outputs: list[dict] = []
        self.errors: list[str] = []
        self.received = 0
        self._stop = threading.Event()
        self._reader = threading.Thread(target=self._read, daemon=True)
        self._reader.start()

    # -- sending --------------------------------------------------------------------
    def message(self, msg_type: str, content: dict, channel: str = "shell",
                buffers: list | None = None) -> dict:
        return {
            "header": {
                "msg_id": uuid.uuid4().hex, "msg_type": msg_type, "username": self.username,
                "session": self.session, "version": "5.3",
                "date": datetime.now(timezone.utc).isoformat(),
            },
            "parent_header": {}, "metadata": {}, "content": content, "channel": channel,
            "buffers": list(buffers or []),
        }

    def send(self, message: dict) -> str:
        with self._lock:
            if message["buffers"]:
                self.ws.send(pack(message), opcode=websocket.ABNF.OPCODE_BINARY)
            else:
                body = {k: v for k, v in message.items() if k != "buffers"}
                self.ws.send(json.dumps(body))
        return message["header"]["msg_id"]

    def comm_send(self, comm_id: str, data: dict, buffers: list | None = None) -> None:
        self.send(self.message("comm_msg", {"comm_id": comm_id, "data": data}, buffers=buffers))

    # -- running cells --------------------------------------------------------------
    def execute(self, code: str, timeout: float = 120.0) -> dict:
        """Run ``code`` like a notebook cell; returns the execute_reply content
        once the kernel is idle again. Error outputs are kept in ``errors``."""
        message = self.message("execute_request", {
            "code": code, "silent": False, "store_history": True, "user_expressions": {},
            "allow_stdin": False, "stop_on_error": True,
        })
        done: queue.Queue = queue.Queue()
        self._replies[message["header"]["msg_id"]] = done
        self.send(message)
        reply, idle = None, False
        deadline = time.monotonic() + timeout
        while reply is None or not idle:
            left = deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError(f"cell did not finish within {timeout:.0f} s: {code[:60]!r}")
            try:
                kind, content = done.get(timeout=left)
            except queue.Empty:
                continue
            if kind == "reply":
                reply = content
            elif kind == "idle":
                idle = True
        self._replies.pop(message["header"]["msg_id"], None)
        return reply

    def evaluate(self, expression: str, timeout: float = 30.0):
        """The value of a JSON-able Python expression in the kernel (a
        harness question, not something a page asks)."""
        message = self.message("execute_request", {
            "code": "", "silent": True, "store_history": False,
            "user_expressions": {"value": f"__import__('json').dumps({expression})"},
            "allow_stdin": False, "stop_on_error": False,
        })
        done: queue.Queue = queue.Queue()
        self._replies[message["header"]["msg_id"]] = done
        self.send(message)
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            try:
                kind, content = done.get(timeout=max(0.01, deadline - time.monotonic()))
            except queue.Empty:
                continue
            if kind == "reply":
                self._replies.pop(message["header"]["msg_id"], None)
                value = content["user_expressions"]["value"]
                if value.get("status") != "ok":
                    raise RuntimeError(f"{expression}: {value.get('ename')}: {value.get('evalue')}")
                return json.loads(ast.literal_eval(value["data"]["text/plain"]))  # repr of the str
        raise TimeoutError(f"no answer for {expression!r}")

    # -- receiving ------------------------------------------------------------------
    def _read(self) -> None:
        while not self._stop.is_set():
            try:
                frame = self.ws.recv()
            except websocket.WebSocketTimeoutException:
                continue
            except (websocket.WebSocketException, OSError):
                break
            if not frame:
                continue
            try:
                self._dispatch(unpack(frame))
            except Exception as error:  # a bad message must not stop the page
                self.errors.append(f"page: {type(error).__name__}: {error}")

    def _dispatch(self, message: dict) -> None:
        self.received += 1
        kind = message["header"]["msg_type"]
        parent = message.get("parent_header", {}).get("msg_id")
        waiting = self._replies.get(parent)
        content = message["content"]
        if kind in ("execute_reply",) and waiting is not None:
            waiting.put(("reply", content))
        elif kind == "status" and content.get("execution_state") == "idle" and waiting is not None:
            waiting.put(("idle", content))
        elif kind == "error":
            self.errors.append(f"{content.get('ename')}: {content.get('evalue')}")
        elif kind == "comm_open":
            for opener in self.comm_openers:
                if opener(message):
                    break
        elif kind == "comm_msg":
            handler = self.comm_handlers.get(content.get("comm_id"))
            if handler is not None:
                handler(message)
        elif kind in ("display_data", "execute_result", "stream"):
            self.outputs.append(content)

    def close(self) -> None:
        self._stop.set()
        try:
            self.ws.close()
        except Exception:
            pass
        self._reader.join(timeout=5)
