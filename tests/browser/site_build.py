"""The course site built once per session, begun while other tests run.

The site's tests (marker ``site``, tests/browser/test_site.py) need the site
built with the README's command, ``python -m docs BUILD_DIR``: minutes on a
fresh checkout (every lesson executed, each live figure's saved state
computed). They run last in the session (see ``pytest_collection_modifyitems``
in conftest.py), and the build begins as soon as no test that measures the
browser's rates is left before them: the tests then run in one process, one
core, and the build takes the other (``--jobs 1``: one lesson executed at a
time; its own work at a lower priority, ``nice``, in the tests' session, so
that the tests keep their core). The ``site`` fixture then waits for it;
begun by nobody before, it begins there, with both cores (``--jobs 2``).
"""

from __future__ import annotations

import os
import pathlib
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parents[2]
#: How much lower the build's priority is than the tests' (``nice`` steps).
NICENESS = 10
#: Seconds the build may take at most.
TIMEOUT = 1800


class SiteBuild:
    """``python -m docs BUILD_DIR`` as a process of its own (its output in
    ``BUILD_DIR.log``)."""

    def __init__(self) -> None:
        self.process: subprocess.Popen | None = None
        self.build_dir: pathlib.Path | None = None
        self.started = self.finished = 0.0
        self.waited = 0.0
        self.background = False
        self._log = None

    def start(self, base: pathlib.Path | None = None, background: bool = False) -> None:
        """Begin the build (once) in a new folder below ``base`` (a temporary
        folder without); ``background``: while other tests run."""
        if self.process is not None:
            return
        base = pathlib.Path(tempfile.mkdtemp(prefix="splinekit-site-")) if base is None else base
        base.mkdir(parents=True, exist_ok=True)
        self.build_dir = base / "site"
        self.background = background
        self._log = open(base / "site.log", "w", encoding="utf-8")
        self.started = time.monotonic()
        # a process group of its own (stopped as one), in the tests' session:
        # a nice value counts only against processes of the same session
        group = {"process_group": 0} if sys.version_info >= (3, 11) else {
            "preexec_fn": os.setpgrp}
        self.process = subprocess.Popen(
            [sys.executable, "-m", "docs", "--jobs", "1" if background else "2",
             str(self.build_dir)], cwd=ROOT,
            stdout=self._log, stderr=subprocess.STDOUT, **group,
        )
        if background:
            os.setpriority(os.PRIO_PROCESS, self.process.pid, NICENESS)

    def wait(self) -> tuple[int, str]:
        """Wait for the build: its exit status and its output."""
        if self.process is None:
            raise RuntimeError("the site build was not started")
        if not self.finished:
            began = time.monotonic()
            try:
                self.process.wait(timeout=max(1.0, TIMEOUT - (began - self.started)))
            except subprocess.TimeoutExpired:
                self.stop()
            self.finished = time.monotonic()
            self.waited = self.finished - began
            self._log.close()
        log = (self.build_dir.parent / "site.log").read_text(encoding="utf-8")
        return self.process.returncode, log

    @property
    def seconds(self) -> float:
        """How long the build took."""
        return self.finished - self.started

    def stop(self) -> None:
        """End the build where it still runs (with everything it started)."""
        if self.process is not None and self.process.poll() is None:
            from .conftest import stop_server

            stop_server(self.process)


#: The session's build.
BUILD = SiteBuild()
