"""The one-machine hub of deploy/one-machine, started for a load test.

It runs exactly the configuration a teacher starts (``jupyterhub -f
deploy/one-machine/jupyterhub_config.py``), with what a test changes set
through its environment variables: the dummy authenticator, the local
process spawner, 127.0.0.1 and free ports, a throw-away state folder.

Every process the hub starts (proxy, idle culler, each student's server and
kernels) runs in a process group of its own. :class:`Hub` notes the group of
each while it runs and, when it stops, ends the hub's group and then every
group it noted (SIGTERM, then SIGKILL), so nothing is left running.
"""

from __future__ import annotations

import json
import os
import pathlib
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.request

import psutil

ROOT = pathlib.Path(__file__).resolve().parents[2]
DEPLOY = ROOT / "deploy" / "one-machine"
PROXY = DEPLOY / "node" / "node_modules" / ".bin" / "configurable-http-proxy"


def free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def ensure_proxy() -> pathlib.Path:
    """configurable-http-proxy from npm, installed into deploy/one-machine/node
    on first use (as deploy/one-machine/setup does)."""
    if not PROXY.exists():
        npm = shutil.which("npm")
        if npm is None:
            raise RuntimeError("npm not found: configurable-http-proxy comes from npm")
        subprocess.run(
            [npm, "install", "--prefix", str(DEPLOY / "node"), "--no-audit", "--no-fund",
             "--loglevel=error", "configurable-http-proxy@5"],
            check=True, timeout=300,
        )
    return PROXY


def ensure_lab_settings() -> None:
    """No news or update pop-ups in the students' JupyterLab (as
    deploy/one-machine/setup writes it into the environment)."""
    folder = pathlib.Path(sys.prefix) / "share" / "jupyter" / "lab" / "settings"
    overrides = folder / "overrides.json"
    if not overrides.exists():
        folder.mkdir(parents=True, exist_ok=True)
        overrides.write_text(json.dumps({"@jupyterlab/apputils-extension:notification": {
            "fetchNews": "false", "checkForUpdates": False}}, indent=2) + "\n")


class Hub:
    """A running hub on 127.0.0.1. Use as a context manager."""

    def __init__(self, state: pathlib.Path, auth: str = "dummy", env: dict | None = None,
                 start_timeout: float = 90.0):
        self.state = pathlib.Path(state)
        self.auth = auth
        self.extra_env = dict(env or {})
        self.start_timeout = start_timeout
        self.port = free_port()
        self.url = f"http://127.0.0.1:{self.port}"
        self.process: subprocess.Popen | None = None
        self.groups: set[int] = set()
        #: the processes seen in each noted group, ``(pid, start time)``: a
        #: group none of them still runs in is gone (its number may be
        #: another program's by now, and is left alone)
        self._members: dict[int, set[tuple[int, float]]] = {}
        self._log = None
        self._env: dict = {}

    # -- start and stop ---------------------------------------------------------
    def __enter__(self) -> Hub:
        ensure_proxy()
        ensure_lab_settings()
        self.state.mkdir(parents=True, exist_ok=True)
        env = dict(os.environ)
        env.update(
            SPLINEKIT_HUB_IP="127.0.0.1",
            SPLINEKIT_HUB_PORT=str(self.port),
            SPLINEKIT_HUB_API_PORT=str(free_port()),
            SPLINEKIT_PROXY_API_PORT=str(free_port()),
            SPLINEKIT_HUB_STATE=str(self.state),
            SPLINEKIT_HUB_AUTH=self.auth,
            SPLINEKIT_HUB_SPAWNER="local",
            SPLINEKIT_LESSONS_REPO=ROOT.as_uri(),
        )
        env.update(self.extra_env)
        self._env = env
        self._launch()
        return self

    def _launch(self) -> None:
        jupyterhub = pathlib.Path(sys.executable).with_name("jupyterhub")
        self._log = open(self.state / "hub.log", "a")
        self.process = subprocess.Popen(
            [str(jupyterhub), "-f", str(DEPLOY / "jupyterhub_config.py")],
            cwd=self.state, env=self._env, stdout=self._log, stderr=subprocess.STDOUT,
            start_new_session=True,
        )
        self.groups.add(self.process.pid)
        try:
            self._wait_ready()
        except BaseException:
            self.stop()
            raise

    def restart(self) -> float:
        """Stop the hub alone (SIGTERM, as Ctrl-C or a service manager does;
        it stops its proxy and services, and the students' servers keep
        running) and start it again on the same ports and state. Returns
        the seconds from the stop until the hub answered again."""
        self.note_groups()
        started = time.monotonic()
        _kill_group(self.process.pid, signal.SIGTERM)
        try:
            self.process.wait(timeout=30)
        except subprocess.TimeoutExpired:
            _kill_group(self.process.pid, signal.SIGKILL)
            self.process.wait(timeout=10)
        self._log.close()
        self._launch()
        return time.monotonic() - started

    def _wait_ready(self) -> None:
        deadline = time.monotonic() + self.start_timeout
        while True:
            if self.process.poll() is not None:
                raise RuntimeError(f"jupyterhub exited with {self.process.returncode}:\n"
                                   + self.log_tail())
            try:
                with urllib.request.urlopen(f"{self.url}/hub/api/", timeout=2) as answer:
                    if answer.status == 200:
                        self.note_groups()
                        return
            except OSError:
                pass
            if time.monotonic() > deadline:
                raise RuntimeError(f"the hub did not answer within {self.start_timeout:.0f} s:\n"
                                   + self.log_tail())
            time.sleep(0.3)

    def __exit__(self, *exc) -> None:
        self.stop()

    def stop(self) -> None:
        """End the hub, then every process group noted while it ran (the
        students' servers and kernels: the hub leaves them running,
        ``cleanup_servers`` is off), SIGTERM first, SIGKILL after 10 s."""
        if self.process is None:
            return
        self.note_groups()
        try:
            os.killpg(self.process.pid, signal.SIGTERM)
        except ProcessLookupError:
            pass
        try:
            self.process.wait(timeout=30)
        except subprocess.TimeoutExpired:
            _kill_group(self.process.pid, signal.SIGKILL)
            self.process.wait(timeout=10)
        for group in sorted(self.groups):
            self._end(group, signal.SIGTERM)
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and self.left_running():
            time.sleep(0.2)
        for group in self.groups:
            self._end(group, signal.SIGKILL)
        deadline = time.monotonic() + 10  # killed processes take a moment to go
        while time.monotonic() < deadline and self.left_running():
            time.sleep(0.1)
        if self._log is not None:
            self._log.close()
            self._log = None
        self.process = None

    def left_running(self) -> list[int]:
        """The noted process groups that still run (none once :meth:`stop`
        has done its work)."""
        return sorted(group for group in self.groups if self._ours(group))

    def _ours(self, group: int) -> bool:
        """Whether ``group`` still runs something this hub started."""
        members = self._members.get(group)
        if members is None:  # noted by number alone
            return _group_alive(group)
        for pid, started in members:
            try:
                process = psutil.Process(pid)
                if process.create_time() == started and os.getpgid(pid) == group \
                        and process.status() != psutil.STATUS_ZOMBIE:
                    return True
            except (psutil.NoSuchProcess, ProcessLookupError):
                continue
        return False

    def _end(self, group: int, sig: int) -> None:
        if self._ours(group):
            _kill_group(group, sig)

    def log_tail(self, characters: int = 4000) -> str:
        try:
            return (self.state / "hub.log").read_text(errors="replace")[-characters:]
        except OSError:
            return ""

    # -- what runs ------------------------------------------------------------------
    def processes(self) -> list[psutil.Process]:
        """The hub and everything it started (noting their process groups),
        with the students' servers that outlived a restart of the hub."""
        try:
            hub = psutil.Process(self.process.pid)
            found = {p.pid: p for p in [hub, *hub.children(recursive=True)]}
        except psutil.NoSuchProcess:
            return []
        for group in list(self.groups):
            try:
                leader = psutil.Process(group)
                if (leader.pid, leader.create_time()) not in self._members.get(group, ()):
                    continue  # not a process seen before: the number is another's now
                for process in [leader, *leader.children(recursive=True)]:
                    found.setdefault(process.pid, process)
            except psutil.NoSuchProcess:
                continue
        for process in found.values():
            try:
                group = os.getpgid(process.pid)
                member = (process.pid, process.create_time())
            except (ProcessLookupError, psutil.NoSuchProcess):
                continue
            self.groups.add(group)
            self._members.setdefault(group, set()).add(member)
        return list(found.values())

    def note_groups(self) -> None:
        self.processes()

    def server_of(self, user: str) -> psutil.Process | None:
        """The single-user server process of ``user``."""
        for process in self.processes():
            try:
                if process.environ().get("JUPYTERHUB_USER") == user and any(
                    "jupyterhub.singleuser" in part or "jupyterhub-singleuser" in part
                    for part in process.cmdline()
                ):
                    return process
            except (psutil.NoSuchProcess, psutil.AccessDenied):
                continue
        return None

    def kernel_of(self, user: str, kernel_id: str) -> psutil.Process | None:
        server = self.server_of(user)
        if server is None:
            return None
        for child in server.children(recursive=True):
            try:
                if any(kernel_id in part for part in child.cmdline()):
                    return child
            except psutil.NoSuchProcess:
                continue
        return None

    def proxy(self) -> psutil.Process | None:
        """The configurable-http-proxy process the hub started."""
        for process in self.processes():
            try:
                if any("configurable-http-proxy" in part for part in process.cmdline()):
                    return process
            except (psutil.NoSuchProcess, psutil.AccessDenied):
                continue
        return None

    def infrastructure(self) -> list[psutil.Process]:
        """The hub, the proxy and the idle culler (not any student's)."""
        out = []
        for process in self.processes():
            try:
                if "JUPYTERHUB_USER" not in process.environ() or process.pid == self.process.pid:
                    out.append(process)
            except (psutil.NoSuchProcess, psutil.AccessDenied):
                continue
        return out


def _kill_group(group: int, sig: int) -> None:
    if group == os.getpgrp():  # never our own (the hub's children all have their own)
        return
    try:
        os.killpg(group, sig)
    except (ProcessLookupError, PermissionError):
        pass


def _group_alive(group: int) -> bool:
    try:
        os.killpg(group, 0)
        return True
    except (ProcessLookupError, PermissionError):
        return False
