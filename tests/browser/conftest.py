"""JupyterLab in headless Chromium: the fixtures of the browser tests.

The server is started the way the README starts it (``jupyter lab``), on
127.0.0.1 with a free port and a token, with throw-away settings, workspace
and runtime folders, serving a *copy* of the lessons (running cells in the
browser must never rewrite the committed notebooks). It is stopped, with
everything it started, when the session ends.

Where ``/usr/bin/chromium`` (Debian's package) is missing the tests skip
with the reason; with ``SPLINEKIT_REQUIRE_BROWSER=1`` (set by ``.ci/run``)
they fail instead, so CI cannot pass without really running them.
"""

from __future__ import annotations

import contextlib
import json
import os
import pathlib
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import time
import urllib.request

import pytest

# the lessons, and those the browser runs (for the browser tests)
from ..helpers.lessons import BROWSER_LESSONS, LESSON_NOTEBOOKS  # noqa: F401
from .site_build import BUILD as SITE_BUILD

ROOT = pathlib.Path(__file__).resolve().parents[2]
LESSONS = ROOT / "lessons"
CHROMIUM = os.environ.get("SPLINEKIT_CHROMIUM", "/usr/bin/chromium")
SCREENSHOTS = pathlib.Path(__file__).resolve().parent / "screenshots"
CHROMIUM_FLAGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
    "--disable-dev-shm-usage",
]


def lesson_stem(name: str) -> str:
    """A lesson's name in file names and reports: ``04_bezier``, ``de_04_bezier``."""
    return name.removesuffix(".ipynb").replace("/", "_")


#: Numbers measured by the tests, printed at the end of the run.
MEASUREMENTS: dict[str, str] = {}

#: Order of the test modules within one lesson (see pytest_collection_modifyitems).
_MODULE_ORDER = {"test_lessons.py": 0, "test_widgets_browser.py": 1}


def pytest_configure(config):
    config.addinivalue_line(
        "markers", "lesson(name): a browser test that uses the lesson notebook `name`"
    )
    config.pluginmanager.register(_NotebooksRunOnce(), "splinekit-notebooks-run-once")
    config.pluginmanager.register(_SiteBuildAhead(), "splinekit-site-build-ahead")


def pytest_collection_modifyitems(config, items):
    """Mark the browser tests, and run them lesson by lesson: the tests of one
    lesson follow each other, so the lesson is opened and run only once."""
    here = pathlib.Path(__file__).resolve().parent
    ours = []
    for position, item in enumerate(items):
        if here in pathlib.Path(str(item.fspath)).resolve().parents:
            item.add_marker(pytest.mark.browser)
            ours.append(position)

    def key(position):
        item = items[position]
        lesson = item.get_closest_marker("lesson")
        module = _MODULE_ORDER.get(pathlib.Path(str(item.fspath)).name, 9)
        return (0, lesson.args[0], module) if lesson else (1, "", module)

    ordered = [items[p] for p in sorted(ours, key=key)]
    for position, item in zip(ours, ordered, strict=True):
        items[position] = item
    # the site's tests last: its build runs while the tests before them run
    # (from the first one after the last browser test that measures rates)
    site = [item for item in items if item.get_closest_marker("site")]
    if site:
        items[:] = [item for item in items if not item.get_closest_marker("site")] + site


class _SiteBuildAhead:
    """The site build begun at the setup of the first test after the last
    browser test but the site's own (a plugin: the tests it begins at are
    anywhere), stopped where it still runs when the session ends."""

    def __init__(self):
        self.start_at: str | None = None
        self.background = False
        self.config = None

    def pytest_collection_finish(self, session):
        items, self.config = session.items, session.config
        if not any(item.get_closest_marker("site") for item in items):
            return
        browser = [k for k, item in enumerate(items)
                   if item.get_closest_marker("browser") and not item.get_closest_marker("site")]
        start = browser[-1] + 1 if browser else 0
        self.start_at = items[start].nodeid
        self.background = not items[start].get_closest_marker("site")

    def pytest_runtest_logstart(self, nodeid, location):
        if nodeid == self.start_at:  # before its setup (which may skip it)
            site_build_starts(self.config, background=self.background)

    def pytest_sessionfinish(self, session):
        SITE_BUILD.stop()


def site_build_starts(config, background: bool = False) -> None:
    """Begin the site build (once), in the session's temporary folder."""
    if SITE_BUILD.process is not None:
        return
    factory = getattr(config, "_tmp_path_factory", None)
    SITE_BUILD.start(factory.mktemp("site_build") if factory is not None else None,
                     background=background)


class _NotebooksRunOnce:
    """Each notebook executed once per run: nbval's cells of a notebook that
    a selected test runs (marker ``runs_notebook``: a browser test, or a run
    in a kernel, tests/test_lesson_runs.py) are deselected, after ``-m`` and
    ``-k`` have chosen (so ``-m "not browser"`` keeps nbval for every lesson
    the browser runs); a browser test's only where the browser tests can run
    (without Chromium they skip, and nbval keeps their lessons)."""

    def __init__(self):
        self.handed_over: list[str] = []

    @pytest.hookimpl(trylast=True)
    def pytest_collection_modifyitems(self, config, items):
        if not (config.getoption("nbval_lax", False) or config.getoption("nbval", False)):
            return
        here, browser = pathlib.Path(__file__).resolve().parent, _browser_can_run()
        run = {pathlib.Path(marker.args[0]).resolve()
               for item in items
               if browser or here not in pathlib.Path(str(item.fspath)).resolve().parents
               for marker in item.iter_markers("runs_notebook")}
        if not run:
            return
        from nbval.plugin import IPyNbCell

        kept, dropped = [], []
        for item in items:
            is_run = isinstance(item, IPyNbCell) and pathlib.Path(item.path).resolve() in run
            (dropped if is_run else kept).append(item)
        if dropped:
            config.hook.pytest_deselected(items=dropped)
            items[:] = kept
            self.handed_over = sorted({pathlib.Path(i.path).relative_to(ROOT).as_posix()
                                       for i in dropped})

    def pytest_terminal_summary(self, terminalreporter):
        if self.handed_over:
            terminalreporter.write_line(
                f"nbval: {len(self.handed_over)} notebook(s) executed by the browser tests "
                "or in a kernel instead (tests/browser/test_lessons.py and "
                "tests/test_lesson_runs.py hold them to nbval-lax's rules)")


def _browser_can_run() -> bool:
    """Whether the browser tests will run rather than skip (with
    ``SPLINEKIT_REQUIRE_BROWSER=1`` they run or fail)."""
    return os.environ.get("SPLINEKIT_REQUIRE_BROWSER") == "1" or _no_browser() is None


def _no_browser() -> str | None:
    """Why the browser tests cannot run here, or None."""
    if not pathlib.Path(CHROMIUM).exists():
        return f"{CHROMIUM} not found (apt-get install chromium)"
    try:
        import playwright  # noqa: F401
    except ImportError:
        return "playwright (Python) is not installed"
    return None


def pytest_terminal_summary(terminalreporter):
    if MEASUREMENTS:
        terminalreporter.section("browser measurements")
        for name, text in MEASUREMENTS.items():
            terminalreporter.write_line(f"{name}: {text}")


def _missing_browser(reason: str):
    if os.environ.get("SPLINEKIT_REQUIRE_BROWSER") == "1":
        pytest.fail(f"browser tests are required here but cannot run: {reason}")
    pytest.skip(reason)


def _free_port() -> int:
    with socket.socket() as sock:
        sock.bind(("127.0.0.1", 0))
        return sock.getsockname()[1]


def stop_server(process: subprocess.Popen) -> None:
    """End a server started in a session of its own (``start_new_session``),
    with everything it started: SIGTERM to the group, SIGKILL if it stays."""
    try:
        os.killpg(process.pid, signal.SIGTERM)
        process.wait(timeout=20)
    except (ProcessLookupError, subprocess.TimeoutExpired):
        try:
            os.killpg(process.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        process.wait(timeout=10)


class Lab:
    """A running JupyterLab server."""

    def __init__(self, url: str, token: str, root: pathlib.Path):
        self.url, self.token, self.root = url, token, root

    def lab_url(self, path: str) -> str:
        return f"{self.url}/lab/tree/{path}?token={self.token}&reset"


def _write_settings(settings: pathlib.Path) -> None:
    """No news toast, no update check, no autosave, no big windowing surprises."""
    overrides = {
        "@jupyterlab/apputils-extension:notification": {
            "fetchNews": "false",
            "checkForUpdates": False,
        },
        "@jupyterlab/docmanager-extension:plugin": {"autosave": False},
        "@jupyterlab/notebook-extension:tracker": {"windowingMode": "none"},
    }
    for plugin, values in overrides.items():
        package, name = plugin.split(":")
        folder = settings / package
        folder.mkdir(parents=True, exist_ok=True)
        (folder / f"{name}.jupyterlab-settings").write_text(json.dumps(values))


@pytest.fixture(scope="session")
def lab(tmp_path_factory):
    if (missing := _no_browser()) is not None:
        _missing_browser(missing)
    base = tmp_path_factory.mktemp("lab")
    root = base / "root"
    shutil.copytree(LESSONS, root / "lessons", ignore=shutil.ignore_patterns(".ipynb_checkpoints"))
    settings = base / "settings"
    _write_settings(settings)
    env = dict(os.environ)
    env.update(
        JUPYTERLAB_SETTINGS_DIR=str(settings),
        JUPYTERLAB_WORKSPACES_DIR=str(base / "workspaces"),
        JUPYTER_RUNTIME_DIR=str(base / "runtime"),
        JUPYTER_CONFIG_DIR=str(base / "config"),
        MPLBACKEND="module://matplotlib_inline.backend_inline",
    )
    port, token = _free_port(), secrets.token_hex(16)
    command = [
        sys.executable, "-m", "jupyter", "lab", "--no-browser",
        "--ServerApp.ip=127.0.0.1", f"--ServerApp.port={port}",
        "--ServerApp.port_retries=0", f"--IdentityProvider.token={token}",
        f"--ServerApp.root_dir={root}", "--LabApp.expose_app_in_browser=True",
        "--LabApp.news_url=None", "--ServerApp.allow_root=True",
    ]
    log = open(base / "server.log", "w")
    process = subprocess.Popen(
        command, env=env, cwd=root, stdout=log, stderr=subprocess.STDOUT, start_new_session=True
    )
    url = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 90
        while True:
            if process.poll() is not None:
                raise RuntimeError(
                    f"jupyter lab exited with {process.returncode}:\n"
                    + (base / "server.log").read_text()[-3000:]
                )
            try:
                with urllib.request.urlopen(f"{url}/api/status?token={token}", timeout=2):
                    break
            except OSError:
                if time.monotonic() > deadline:
                    raise RuntimeError("jupyter lab did not answer within 90 s") from None
                time.sleep(0.3)
        yield Lab(url, token, root)
    finally:
        stop_server(process)
        log.close()


@contextlib.contextmanager
def launched_chromium():
    """Headless Debian Chromium under Playwright's sync API (one per thread)."""
    from playwright.sync_api import sync_playwright

    with sync_playwright() as playwright:
        chromium = playwright.chromium.launch(
            executable_path=CHROMIUM, headless=True, args=CHROMIUM_FLAGS
        )
        try:
            yield chromium
        finally:
            chromium.close()


@pytest.fixture(scope="session")
def chromium():
    """One Chromium for the whole session (Playwright's sync API allows one
    instance per thread): the JupyterLab, player and site tests share it."""
    if (missing := _no_browser()) is not None:
        _missing_browser(missing)
    with launched_chromium() as browser:
        yield browser


@pytest.fixture(scope="session")
def browser(lab, chromium):
    return chromium


@pytest.fixture(scope="session")
def screenshots() -> pathlib.Path:
    SCREENSHOTS.mkdir(exist_ok=True)
    return SCREENSHOTS


def new_page(browser):
    """A fresh browser context and page (1280 x 1000, 60 s timeouts), with the
    page's uncaught errors collected in ``page.errors``."""
    context = browser.new_context(viewport={"width": 1280, "height": 1000})
    page = context.new_page()
    page.set_default_timeout(60_000)
    page.errors = []
    page.on("pageerror", lambda error: page.errors.append(str(error)))
    return context, page


class LessonRun:
    """One lesson opened and all its cells run; ``notebook`` is the notebook
    as the run left it (before any test touched it)."""

    def __init__(self, name, page, seconds, errors, unexecuted, notebook):
        self.name, self.page = name, page
        self.seconds, self.errors, self.unexecuted = seconds, errors, unexecuted
        self.notebook = notebook
        self.touched = False  # a test has dragged or clicked in it
        self.opened = 0.0  # seconds from opening to an idle kernel


class Lessons:
    """The lessons of the session, in one JupyterLab page as a student opens
    them one after the other: one open at a time, each run once."""

    def __init__(self, browser, lab):
        self.browser, self.lab = browser, lab
        self.context = self.page = None
        self.current: LessonRun | None = None

    def get(self, name: str, fresh: bool = False) -> LessonRun:
        """The lesson ``name`` (a path below lessons/), opened and run;
        ``fresh`` runs it again if a test has already clicked in it."""
        from .jlab import cell_errors, notebook_content, open_notebook, run_all, unexecuted_cells

        current = self.current
        if current is not None and current.name == name and not (fresh and current.touched):
            return current
        self.close_lesson()
        if self.page is None:
            self.context, self.page = new_page(self.browser)
        page = self.page
        page.errors.clear()  # the page's own errors, reported per lesson
        start = time.monotonic()
        try:
            open_notebook(page, self.lab, f"lessons/{name}")
            opened = time.monotonic() - start
            seconds = run_all(page)
            run = LessonRun(name, page, seconds, cell_errors(page), unexecuted_cells(page),
                            notebook_content(page))
        except BaseException:
            self.close()  # the next lesson starts from a fresh page
            raise
        run.opened = opened
        self.current = run
        return run

    def close_lesson(self):
        """Close the open lesson (its kernel stopped), keeping the page."""
        from .jlab import close_notebook

        if self.current is not None:
            self.current = None
            try:
                close_notebook(self.page)
            except Exception:  # a page a failed test left unusable: start afresh
                self.close()

    def close(self):
        self.close_lesson()
        if self.context is not None:
            context, self.context, self.page = self.context, None, None
            context.close()


@pytest.fixture(scope="session")
def lessons(browser, lab):
    pages = Lessons(browser, lab)
    try:
        yield pages
    finally:
        pages.close()
