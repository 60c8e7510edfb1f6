"""The course website and its JupyterLite copy, built as the README builds
them and opened in headless Chromium.

Once per session the site is built into a temporary folder with the
README's command (``python -m docs BUILD_DIR``), begun while the tests
before the site's run (they run last; see site_build.py). Then every lesson
page, the glossary, the API page and the home page are opened from
``file://`` (the site must work from a folder) and checked: MathJax typeset every formula
(no raw TeX left in the text), every image loaded, nothing was requested
from outside the site, every internal link resolves, and on a 400 px phone
screen nothing widens the page. The API page must list every name of
``splinekit.__all__``. The lite site must hold every lesson (with its
install cell), the splinekit wheel and the widget extensions that the
``lessons`` extra of pyproject.toml brings; opened over a local web server,
it may ask the internet for nothing but Pyodide. Screenshots go to
``screenshots/site_*.png``.
"""

from __future__ import annotations

import functools
import html.parser
import http.server
import json
import pathlib
import posixpath
import re
import threading
import time
import urllib.parse
import zipfile
from importlib import metadata

import pytest

from .conftest import (
    LESSONS,
    MEASUREMENTS,
    SCREENSHOTS,
    SITE_BUILD,
    site_build_starts,
)

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

pytestmark = pytest.mark.site

ROOT = pathlib.Path(__file__).resolve().parents[2]
LESSON_FILES = sorted(LESSONS.glob("[0-9][0-9]_*.ipynb"))
GERMAN_FILES = sorted((LESSONS / "de").glob("[0-9][0-9]_*.ipynb"))
PAGES = (
    [f"lessons/{p.stem}.html" for p in LESSON_FILES]
    + ["lessons/glossary.html", "api.html", "index.html"]
    # the German edition: its start page and one lesson read like the English
    + ["lessons/de/index.html", "lessons/de/05_bspline.html"]
)
#: the pages photographed at desktop and phone width
PHOTOGRAPHED = ("lessons/04_bezier.html", "lessons/glossary.html", "api.html")
#: the only host the lite site may ask for anything: Pyodide's CDN
PYODIDE_CDN = "cdn.jsdelivr.net"
#: raw TeX a reader must never see: $...$, \( \), \[ \], \begin{
RAW_TEX = re.compile(r"\$[^$\s][^$]*\$|\\\(|\\\)|\\\[|\\\]|\\begin\{")

#: the text of an article without code, outputs and typeset maths
ARTICLE_TEXT = """() => {
  const article = document.querySelector('article') || document.body;
  const copy = article.cloneNode(true);
  copy.querySelectorAll('pre, code, script, style, mjx-container, .highlight')
      .forEach(e => e.remove());
  return copy.textContent;
}"""


class Site:
    def __init__(self, build_dir: pathlib.Path, log: str, seconds: float):
        self.build_dir, self.log, self.seconds = build_dir, log, seconds
        self.html = build_dir / "html"
        self.lite = self.html / "lite"


@pytest.fixture(scope="session")
def site(request) -> Site:
    """The site built with the README's command, ``python -m docs BUILD_DIR``
    (the lessons' figure states are made by the build where they are missing,
    .figures/ beside the notebooks: every lesson executed). The build began
    while the tests before the site's ran, where there were any
    (site_build.py); it begins here otherwise."""
    site_build_starts(request.config)
    status, log = SITE_BUILD.wait()
    assert status == 0, f"python -m docs failed:\n{log[-5000:]}"
    MEASUREMENTS["site build (site + lite)"] = (
        f"{SITE_BUILD.seconds:.1f} s" + (f", begun beside the tests before the site's, "
                                         f"waited for {SITE_BUILD.waited:.1f} s"
                                         if SITE_BUILD.background else ""))
    return Site(SITE_BUILD.build_dir, log, SITE_BUILD.seconds)


@pytest.fixture(scope="session")
def site_browser(chromium):
    return chromium


@pytest.fixture(scope="session")
def http_site(site):
    """The built site served on 127.0.0.1 (JupyterLite needs a web server)."""

    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args):
            pass

    server = http.server.ThreadingHTTPServer(
        ("127.0.0.1", 0), functools.partial(Quiet, directory=str(site.html))
    )
    thread = threading.Thread(target=server.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{server.server_address[1]}"
    finally:
        server.shutdown()
        server.server_close()
        thread.join(timeout=10)


def _local(url: str) -> bool:
    return url.startswith(("file://", "data:", "blob:", "about:"))


class Visit:
    """One page opened from file://, with every request it made."""

    def __init__(self, browser, site: Site, name: str, width: int):
        self.context = browser.new_context(viewport={"width": width, "height": 900})
        self.outside: list[str] = []
        self.failed: list[str] = []

        def route(route):
            url = route.request.url
            if _local(url):
                route.continue_()
            else:
                self.outside.append(url)
                route.abort()

        self.context.route("**/*", route)
        self.page = self.context.new_page()
        self.page.set_default_timeout(60_000)
        self.errors: list[str] = []
        self.page.on("pageerror", lambda error: self.errors.append(str(error)))
        self.page.on("requestfailed", lambda request: self.failed.append(request.url))
        self.page.goto((site.html / name).as_uri(), wait_until="load")
        self.has_mathjax = self.page.evaluate(
            "!!document.querySelector('script[src*=\"mathjax\"]')"
        )
        if self.has_mathjax:
            self.page.wait_for_function(
                "window.MathJax && MathJax.startup && MathJax.startup.promise"
            )
            self.page.evaluate("MathJax.startup.promise")

    def close(self):
        self.context.close()


@pytest.fixture
def visit(site_browser, site):
    visits = []

    def open_page(name: str, width: int = 1280) -> Visit:
        opened = Visit(site_browser, site, name, width)
        visits.append(opened)
        return opened

    yield open_page
    for opened in visits:
        opened.close()


# --- the build ---------------------------------------------------------------


def test_sphinx_reports_no_warnings(site):
    """No broken reference, no unreadable image, no docstring Sphinx cannot
    parse (each would show on the site)."""
    warnings = (site.build_dir / "sphinx-warnings.txt").read_text(encoding="utf-8").strip()
    assert not warnings, warnings


def test_every_lesson_the_glossary_and_the_api_have_a_page(site):
    missing = [name for name in PAGES if not (site.html / name).is_file()]
    assert not missing
    assert (site.html / ".nojekyll").is_file(), "GitHub Pages would hide _static/"
    assert LESSON_FILES, "no lessons found"


def test_mathjax_is_served_with_the_site(site):
    scripts = []
    for lesson in LESSON_FILES:
        text = (site.html / "lessons" / f"{lesson.stem}.html").read_text(encoding="utf-8")
        scripts += re.findall(r'<script[^>]+src="([^"]*mathjax[^"]*)"', text, re.IGNORECASE)
    assert scripts, "no page loads MathJax"
    for src in set(scripts):
        assert not re.match(r"(https?:)?//", src), f"MathJax from the internet: {src}"
        assert (site.html / "lessons" / src.split("?")[0]).resolve().is_file(), src


# --- every page, as a reader opens it ------------------------------------------


class _Links(html.parser.HTMLParser):
    def __init__(self):
        super().__init__()
        self.hrefs: list[str] = []
        self.ids: set[str] = set()

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if attrs.get("id"):
            self.ids.add(attrs["id"])
        if tag == "a" and attrs.get("href"):
            self.hrefs.append(attrs["href"])


@functools.cache
def _parsed(path: pathlib.Path) -> _Links:
    parser = _Links()
    parser.feed(path.read_text(encoding="utf-8"))
    return parser


def _broken_links(site: Site, name: str) -> list[str]:
    page = site.html / name
    broken = []
    for href in _parsed(page).hrefs:
        parts = urllib.parse.urlsplit(href)
        if parts.scheme or href.startswith("//") or href.startswith("mailto:"):
            continue  # Binder, GitHub: outside links, not requested by the page
        target = (page.parent / urllib.parse.unquote(parts.path)).resolve() if parts.path \
            else page
        if target.is_dir():
            target = target / "index.html"
        if not target.is_file():
            broken.append(f"{href}: no file {target}")
            continue
        if parts.fragment and target.suffix == ".html":
            if urllib.parse.unquote(parts.fragment) not in _parsed(target).ids:
                broken.append(f"{href}: no #{parts.fragment} in {target.name}")
        query = urllib.parse.parse_qs(parts.query)
        if target == site.lite / "lab" / "index.html":
            for path in query.get("path", []):
                if not (site.lite / "files" / path).is_file():
                    broken.append(f"{href}: the lite site has no {path}")
    return broken


@pytest.mark.parametrize("name", PAGES)
def test_page_reads_complete_from_a_folder(name, site, visit):
    opened = visit(name)
    page = opened.page
    counts = page.evaluate("""() => ({
        formulas: document.querySelectorAll('.math').length,
        typeset: [...document.querySelectorAll('.math')]
            .filter(e => e.querySelector('mjx-container')).length,
        containers: document.querySelectorAll('mjx-container').length,
        errors: document.querySelectorAll('mjx-merror, [data-mjx-error]').length,
        images: document.images.length,
        unloaded: [...document.images]
            .filter(i => !(i.complete && i.naturalWidth > 0)).map(i => i.src),
    })""")
    MEASUREMENTS[f"site {name}"] = (
        f"{counts['formulas']} formulas, {counts['containers']} typeset, "
        f"{counts['images']} images"
    )
    if counts["formulas"]:
        assert opened.has_mathjax
    assert counts["typeset"] == counts["formulas"], counts
    assert counts["errors"] == 0, "MathJax could not typeset some TeX"
    raw = sorted(set(RAW_TEX.findall(page.evaluate(ARTICLE_TEXT))))
    assert not raw, f"raw TeX in the page text: {raw[:10]}"
    assert not counts["unloaded"], counts["unloaded"]
    assert not opened.outside, f"requests to the internet: {opened.outside}"
    assert not opened.failed, f"failed requests: {opened.failed}"
    assert not opened.errors, opened.errors
    assert not _broken_links(site, name)


def test_the_lessons_have_formulas_and_pictures(site):
    """The per-page checks above must have had something to check: every
    lesson shows pictures, and the lessons have formulas."""
    formulas = 0
    for lesson in LESSON_FILES:
        text = (site.html / "lessons" / f"{lesson.stem}.html").read_text(encoding="utf-8")
        formulas += text.count('class="math notranslate nohighlight"')
        assert "<img " in text, f"{lesson.name}: no picture on its page"
    assert formulas > 0


@pytest.mark.parametrize("name", PAGES)
def test_page_fits_a_phone(name, visit):
    """At 400 px nothing widens the page: wide formulas, code and tables
    scroll inside their own boxes, pictures shrink to the column."""
    page = visit(name, width=400).page
    wide = page.evaluate("""() => {
        const width = document.documentElement.clientWidth;
        const out = [];
        for (const img of document.querySelectorAll('article img')) {
            if (img.getBoundingClientRect().width > width + 1) out.push('img ' + img.src);
        }
        if (document.documentElement.scrollWidth > width + 1)
            out.push('page ' + document.documentElement.scrollWidth + ' > ' + width);
        return out;
    }""")
    assert not wide


def test_lesson_pages_link_to_each_other_and_to_running_them(site):
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    binder = re.search(r"https://mybinder\.org/v2/gh/[^/\s)]+/[^/\s)]+/[^/?\s)]+", readme)
    assert binder, "README has no Binder link"
    for position, lesson in enumerate(LESSON_FILES):
        page = site.html / "lessons" / f"{lesson.stem}.html"
        hrefs = _parsed(page).hrefs
        lite = [h for h in hrefs if "lite/lab/index.html" in h]
        assert lite == [f"../lite/lab/index.html?path={lesson.name}"], lite
        binders = [h for h in hrefs if h.startswith("https://mybinder.org/")]
        assert binders == [
            f"{binder.group(0)}?urlpath=lab/tree/lessons/{lesson.name}"
        ], binders
        # the theme's previous/next buttons follow the lesson order
        if position + 1 < len(LESSON_FILES):
            assert f"{LESSON_FILES[position + 1].stem}.html" in hrefs
        if position > 0:
            assert f"{LESSON_FILES[position - 1].stem}.html" in hrefs


class _Page(html.parser.HTMLParser):
    """A page's language and its link to the other edition."""

    def __init__(self):
        super().__init__()
        self.language = ""
        self.switch: list[dict] = []
        self.launch_label = ""
        self._in_switch = self._in_label = False

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag == "html":
            self.language = attrs.get("lang", "")
        if tag == "div" and attrs.get("class") == "edition-switch":
            self._in_switch = True
        elif tag == "a" and self._in_switch:
            self.switch.append(attrs)
            self._in_switch = False
        if tag == "span" and attrs.get("class") == "launch-label":
            self._in_label = True

    def handle_data(self, data):
        if self._in_label:
            self.launch_label += data

    def handle_endtag(self, tag):
        if tag == "span":
            self._in_label = False


def test_every_page_links_to_itself_in_the_other_language(site):
    """English and German pages come in pairs (each lesson, the glossaries,
    the start pages); each links to the other, says its language to the
    browser, and the German lessons' launch bar speaks German."""
    pairs = [("index.html", "lessons/de/index.html"),
             ("lessons/glossary.html", "lessons/de/glossary.html")]
    pairs += [(f"lessons/{p.stem}.html", f"lessons/de/{p.stem}.html") for p in LESSON_FILES]
    assert [p.name for p in GERMAN_FILES] == [p.name for p in LESSON_FILES]
    for english, german in pairs:
        for name, other, language in ((english, german, "en"), (german, english, "de")):
            page = site.html / name
            parsed = _Page()
            parsed.feed(page.read_text(encoding="utf-8"))
            assert parsed.language == language, name
            assert len(parsed.switch) == 1, f"{name}: {parsed.switch}"
            (link,) = parsed.switch
            target = (page.parent / urllib.parse.unquote(link["href"])).resolve()
            assert target == (site.html / other).resolve(), (name, link["href"])
            assert link["hreflang"] == ("de" if language == "en" else "en")
            if re.fullmatch(r"\d\d_\w+\.html", pathlib.Path(name).name):
                expected = "Diese Lektion, live:" if language == "de" else "This lesson, live:"
                assert parsed.launch_label == expected, name
    # the German edition's navigation lists its lessons in order
    start = _parsed(site.html / "lessons" / "de" / "index.html").hrefs
    listed = [h for h in start if re.fullmatch(r"\d\d_\w+\.html", h)]
    assert listed[:len(GERMAN_FILES)] == [f"{p.stem}.html" for p in GERMAN_FILES]


def test_api_page_lists_every_public_name(site):
    import splinekit

    ids = _parsed(site.html / "api.html").ids
    missing = [name for name in splinekit.__all__
               if f"splinekit.{name}" not in ids and f"module-splinekit.{name}" not in ids]
    assert not missing, f"not on the API page: {missing}"
    for module in ("splinekit.plot", "splinekit.widgets"):
        assert f"module-{module}" in ids


def test_screenshots_of_a_lesson_the_glossary_and_the_api(visit):
    SCREENSHOTS.mkdir(exist_ok=True)
    for name in PHOTOGRAPHED:
        for width in (1280, 400):
            page = visit(name, width=width).page
            stem = name.replace("/", "_").removesuffix(".html")
            path = SCREENSHOTS / f"site_{stem}_{width}.png"
            page.screenshot(path=str(path))
            assert path.stat().st_size > 10_000


# --- the lite site ---------------------------------------------------------------


def _kernel_requirements() -> list[Requirement]:
    """What the lessons need in the browser's Python: pyproject's ``lessons``
    extra without JupyterLab (the application JupyterLite replaces)."""
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    return [Requirement(r) for r in project["optional-dependencies"]["lessons"]
            if canonicalize_name(Requirement(r).name) != "jupyterlab"]


def _shipped_labextensions(distribution: str) -> dict[str, str]:
    """Extension name -> shipping distribution, for a distribution and its
    direct requirements."""
    found = {}
    names = [distribution] + [Requirement(r).name for r in metadata.requires(distribution) or []
                              if Requirement(r).marker is None]
    for name in names:
        try:
            files = metadata.distribution(name).files or []
        except metadata.PackageNotFoundError:
            continue
        for file in files:
            text = str(file).replace("\\", "/")
            if "share/jupyter/labextensions/" in text and text.endswith("/package.json"):
                package = json.loads(pathlib.Path(file.locate()).read_text(encoding="utf-8"))
                if "jupyterlab" in package:
                    found[package["name"]] = canonicalize_name(name)
    return found


def _lite_config(site: Site) -> dict:
    return json.loads((site.lite / "jupyter-lite.json").read_text())["jupyter-config-data"]


def test_lite_site_has_every_lesson_with_its_install_cell(site):
    version = metadata.version("splinekit")
    for lesson in LESSON_FILES + GERMAN_FILES:
        original = json.loads(lesson.read_text(encoding="utf-8"))
        relative = lesson.relative_to(LESSONS).as_posix()
        copy = json.loads((site.lite / "files" / relative).read_text(encoding="utf-8"))
        tagged = [c for c in copy["cells"] if "lite-install" in c["metadata"].get("tags", [])]
        assert len(tagged) == 1, lesson.name
        install = tagged[0]
        rest = [c for c in copy["cells"] if c is not install]
        assert rest == original["cells"], f"{lesson.name}: the lite copy changed the lesson"
        first_code = next(c for c in copy["cells"] if c["cell_type"] == "code")
        assert first_code is install, "the install cell must run before the lesson's code"
        line = "".join(install["source"]).strip().splitlines()[-1]
        assert line.startswith("%pip install"), line
        assert f"splinekit=={version}" in line.split()
        for requirement in _kernel_requirements():
            assert canonicalize_name(requirement.name) in line.lower().replace("_", "-"), (
                f"{requirement.name} (lessons extra) is not installed in the lite copy"
            )
    assert (site.lite / "files" / "glossary.md").is_file()


def test_lite_site_bundles_the_splinekit_wheel(site):
    version = metadata.version("splinekit")
    wheel = site.lite / "pypi" / f"splinekit-{version}-py3-none-any.whl"
    assert wheel.is_file()
    index = json.loads((site.lite / "pypi" / "all.json").read_text())
    assert "splinekit" in index
    with zipfile.ZipFile(wheel) as archive:
        packed = {name for name in archive.namelist() if name.endswith(".py")}
    modules = {p.relative_to(ROOT).as_posix() for p in (ROOT / "splinekit").rglob("*.py")}
    assert modules == packed, "the wheel does not hold the checkout's splinekit"


def test_lite_site_federates_the_widget_extensions_of_the_lessons_extra(site):
    expected: dict[str, str] = {}
    for requirement in _kernel_requirements():
        expected.update(_shipped_labextensions(requirement.name))
    assert "@jupyter-widgets/jupyterlab-manager" in expected  # ipywidgets, every version
    federated = {e["name"]: e for e in _lite_config(site)["federated_extensions"]}
    assert "@jupyterlite/pyodide-kernel-extension" in federated
    wheels = {p.name for p in (site.lite / "pypi").glob("*.whl")}
    for name, distribution in expected.items():
        assert name in federated, f"{name} (from {distribution}) is not federated"
        entry = site.lite / "extensions" / name / federated[name]["load"]
        assert entry.is_file(), entry
        # the Python half, in the version whose JavaScript half is federated
        version = metadata.version(distribution)
        stem = distribution.replace("-", "_")
        assert any(w.lower().startswith(f"{stem}-{version}-") for w in wheels), (
            f"no {distribution}=={version} wheel beside its extension {name}"
        )


def test_lite_lesson_opens_and_asks_the_internet_only_for_pyodide(site, site_browser, http_site):
    context = site_browser.new_context(viewport={"width": 1280, "height": 900})
    outside, loaded = [], []

    def route(route):
        url = route.request.url
        if url.startswith(http_site + "/"):
            route.continue_()
        else:
            outside.append(url)
            route.abort()

    try:
        context.route("**/*", route)
        page = context.new_page()
        page.set_default_timeout(90_000)
        page.on("response", lambda r: loaded.append(r.url) if r.ok else None)
        lesson = LESSON_FILES[min(4, len(LESSON_FILES) - 1)]
        page.goto(f"{http_site}/lite/lab/index.html?path={lesson.name}")
        # the cell's editor fills in after the cell itself appears (later on a busy host)
        page.wait_for_function("""() => {
            const cell = document.querySelector('.jp-Notebook .jp-CodeCell .cm-content');
            return cell !== null && cell.innerText.trim().length > 0; }""")
        first_code = page.locator(".jp-Notebook .jp-CodeCell").first.inner_text()
        assert "%pip install" in first_code and "splinekit" in first_code
        deadline = time.monotonic() + 30  # the kernel starts and asks for Pyodide
        while not outside and time.monotonic() < deadline:
            page.wait_for_timeout(100)
        SCREENSHOTS.mkdir(exist_ok=True)
        page.screenshot(path=str(SCREENSHOTS / "site_lite_lesson_1280.png"))
    finally:
        context.close()
    for name in _lite_config(site)["federated_extensions"]:
        # "load" may start with "./" (anywidget's does); the browser asks for the plain path
        entry = posixpath.normpath(f"/lite/extensions/{name['name']}/{name['load']}")
        assert any(entry in url for url in loaded), (
            f"the page did not load the extension {name['name']}"
        )
    hosts = {urllib.parse.urlsplit(url).hostname for url in outside}
    assert hosts <= {PYODIDE_CDN}, f"the lite site asked the internet for {sorted(outside)}"
    assert all("/pyodide/" in url for url in outside), outside


def test_readme_names_the_site_command_and_what_the_lite_site_needs():
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    section = readme.split("## Course website", 1)[1].split("\n## ", 1)[0]
    command = re.search(r"```bash\n(.+)\n```", section).group(1)
    assert command == (
        'python3 -m venv .venv && .venv/bin/pip install -e ".[site]" '
        "&& .venv/bin/python -m docs"
    )
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    assert "splinekit[site]" in project["optional-dependencies"]["test"]
    assert ("The lite site is built and checked here, and runs in the browser only "
            "where Pyodide's CDN is reachable.") in section


# --- live figures without a kernel ------------------------------------------------
#
# Every live figure of a lesson page is live from the folder: its saved state
# inline (docs/figures.py), the page module run against the static model.
# One page load per file; every request must stay inside the site's folder.

#: the pages with a figure of each of the six widgets
LIVE_PAGES = ("lessons/05_bspline.html", "lessons/07_arc_length.html",
              "lessons/08_motion_curves.html", "lessons/09_camera_and_orientation.html")
#: a drag on the site: the share of an empty page's visible updates a
#: second, as for JupyterLab at device pixel ratio 1 (test_live_layer.py)
SITE_DRAG_FLOOR = 0.5
#: what a lesson page may carry for its live figures, gzip-compressed
PAGE_BUDGET = 1_500_000

_LIVE_READY = """(count) => {
  const roots = [...document.querySelectorAll('.splinekit-live')];
  return roots.length >= count && roots.every(r => r.__splinekit
      && r.__splinekit.snapshot().image_version >= 0);
}"""


#: what the book theme itself logs as an error on a page from file:// (its
#: saved light/dark mode is empty there): not the figures'
THEME_NOISE = re.compile(r"^Got invalid theme mode")


class LiveVisit:
    """A page opened from ``folder`` with every request outside it failed
    (and noted), console errors and page errors collected."""

    def __init__(self, browser, folder: pathlib.Path, path: pathlib.Path, **context):
        self.context = browser.new_context(**({"viewport": {"width": 1280, "height": 900}}
                                              | context))
        self.outside, self.errors = [], []
        inside = folder.resolve().as_uri() + "/"

        def route(route):
            url = route.request.url
            if url.startswith(inside) or url.startswith(("data:", "blob:", "about:")):
                route.continue_()
            else:
                self.outside.append(url)
                route.abort()

        self.context.route("**/*", route)
        self.page = self.context.new_page()
        self.page.set_default_timeout(60_000)
        self.page.on("pageerror", lambda error: self.errors.append(str(error)))
        self.page.on("console", lambda m: self.errors.append(m.text)
                     if m.type == "error" and not THEME_NOISE.search(m.text) else None)
        self.page.goto(path.resolve().as_uri(), wait_until="load")

    def wait_live(self, count: int, frame=None) -> None:
        (frame or self.page).wait_for_function(_LIVE_READY, arg=count)

    def check(self) -> None:
        assert not self.outside, f"requests outside the folder: {self.outside}"
        assert not self.errors, self.errors

    def close(self) -> None:
        self.context.close()


def _states(name: str) -> list:
    from docs.figures import state_path

    lesson = LESSONS / (name.removeprefix("lessons/").removesuffix(".html") + ".ipynb")
    return json.loads(state_path(lesson).read_text(encoding="utf-8"))


def _point_css(figure, state: dict, index: int, target: str = "points") -> tuple[float, float]:
    """Page coordinates of a point, from the picture's transform (the figure
    may be shrunk to the column)."""
    meta = state["image_meta"]
    scene = next(t for t in state["scene"]["targets"] if t["name"] == target)
    a, b, c, d, e, f = meta["axes"][scene["axes"]]["transform"]
    x, y = figure.evaluate(f"(r) => r.__splinekit.snapshot().points[{json.dumps(target)}]"
                           f"[{index}]")
    box = figure.locator("canvas").last.bounding_box()
    scale = box["width"] / meta["width"]
    return (box["x"] + (a * x + c * y + e) * scale, box["y"] + (b * x + d * y + f) * scale)


def _library_curve_differs(figure, kind: str) -> float:
    """How far the curve the page draws is from the library's curve on the
    points the page shows (data units)."""
    import numpy as np

    from splinekit import plot
    from splinekit.widgets.editor_kinds import editor_kind

    snap = figure.evaluate("(r) => r.__splinekit.snapshot()")
    P = np.asarray(snap["points"]["points"], dtype=float)
    curve = editor_kind(kind).make(P, (0.0, 0.0, 0.0))
    expected = curve(plot.curve_samples(curve, 64))
    curve_layer = next(layer for layer in snap["layers"] if layer["id"] == "curve")
    drawn = np.asarray(curve_layer["vertices"],
                       dtype=float)
    assert drawn.shape == expected.shape, (drawn.shape, expected.shape)
    return float(np.max(np.abs(drawn - expected)))


def _added_size(text: str) -> int:
    """Bytes (gzip) of what a page carries for its live figures."""
    import gzip

    parts = re.findall(r'<div class="splinekit-saved".*?</script></div>', text, re.S)
    parts += re.findall(r'<script type="application/json" id="splinekit-modules">.*?</script>',
                        text, re.S)
    return len(gzip.compress("".join(parts).encode("utf-8"))) if parts else 0


def test_lesson_pages_carry_live_figures_within_their_budget(site):
    sizes = {}
    for lesson in LESSON_FILES + GERMAN_FILES:
        relative = lesson.relative_to(LESSONS).with_suffix(".html").as_posix()
        text = (site.html / "lessons" / relative).read_text(encoding="utf-8")
        notebook = json.loads(lesson.read_text(encoding="utf-8"))
        from docs.figures import widget_outputs

        figures = len(widget_outputs(notebook))
        assert text.count('class="splinekit-saved"') == figures, relative
        assert text.count('id="splinekit-modules"') == (1 if figures else 0), relative
        sizes[relative] = _added_size(text)
        assert sizes[relative] <= PAGE_BUDGET, (relative, sizes[relative])
    MEASUREMENTS["site live figures per page (gzip)"] = (
        f"max {max(sizes.values()) / 1e3:.0f} kB, "
        + ", ".join(f"{k} {v / 1e3:.0f} kB" for k, v in sizes.items() if v))
    SCREENSHOTS.mkdir(exist_ok=True)
    (SCREENSHOTS / "site_live_sizes.json").write_text(json.dumps(sizes, indent=1))


def test_lesson_05_figures_drag_and_follow_from_a_folder(site, site_browser):
    """The B-spline editor of lesson 05 from file://: a 2 s mouse drag at 60 Hz
    drawn by the page (visible updates against an empty page's, 3 rounds),
    the curve after the release the library's for the points shown, arrow
    keys move the selected point, nothing requested outside the site."""
    from . import rates

    name = "lessons/05_bspline.html"
    states = _states(name)
    visit = LiveVisit(site_browser, site.html, site.html / name)
    try:
        visit.wait_live(2)
        page = visit.page
        figure = page.locator(".splinekit-live").first
        figure.scroll_into_view_if_needed()
        index = len(states[0]["update"]["points"]["points"]) // 2
        x, y = _point_css(figure, states[0], index)
        box = figure.locator("canvas").last.bounding_box()
        rounds = []
        for _ in range(3):
            numbers = rates.drag_rate(page, figure, (x - box["x"], y - box["y"]))
            numbers["baseline"] = rates.empty_page_rate(page.context)
            reference = numbers["baseline"]["updates_per_second"]
            numbers["ratio"] = round(numbers["updates_per_second"] / reference, 3) \
                if reference else 0.0
            rounds.append(numbers)
        page.wait_for_timeout(300)
        ups = sorted(r["updates_per_second"] for r in rounds)
        empty = [r["baseline"]["updates_per_second"] for r in rounds]
        SCREENSHOTS.mkdir(exist_ok=True)
        (SCREENSHOTS / "site_drag.json").write_text(json.dumps({
            "updates_per_second": ups[1], "rounds": rounds,
            "floor": SITE_DRAG_FLOOR}, indent=1))
        MEASUREMENTS["site drag (lesson 05 editor, file://)"] = (
            f"updates/s min {ups[0]} median {ups[1]} max {ups[2]}; empty page {empty}")
        assert max(r["ratio"] for r in rounds) >= SITE_DRAG_FLOOR, rounds
        assert _library_curve_differs(figure, "b-spline") < 1e-9
        # the keyboard: the selected point moves by the figure's key step
        before = figure.evaluate("(r) => r.__splinekit.snapshot().points.points")
        overlay = figure.locator(".splinekit-live-overlay")
        overlay.focus()
        for key in ("ArrowRight", "ArrowRight", "ArrowUp"):
            page.keyboard.press(key)
        page.wait_for_timeout(300)
        after = figure.evaluate("(r) => r.__splinekit.snapshot().points.points")
        assert after != before
        assert _library_curve_differs(figure, "b-spline") < 1e-9
        page.screenshot(path=str(SCREENSHOTS / "site_live_05.png"))
        visit.check()
    finally:
        visit.close()


def test_a_finger_drags_a_point_at_phone_width(site, site_browser):
    name = "lessons/05_bspline.html"
    states = _states(name)
    visit = LiveVisit(site_browser, site.html, site.html / name,
                      viewport={"width": 400, "height": 800}, has_touch=True)
    try:
        visit.wait_live(2)
        page = visit.page
        figure = page.locator(".splinekit-live").first
        figure.scroll_into_view_if_needed()
        start = _point_css(figure, states[0], 2)
        end = (start[0] + 20, start[1] - 15)
        cdp = page.context.new_cdp_session(page)

        def touch(kind, xy):
            points = [] if kind == "touchEnd" else [{"x": xy[0], "y": xy[1], "id": 1}]
            cdp.send("Input.dispatchTouchEvent", {"type": kind, "touchPoints": points})

        before = figure.evaluate("(r) => r.__splinekit.snapshot().points.points[2]")
        touch("touchStart", start)
        for k in range(1, 21):
            touch("touchMove", (start[0] + k / 20 * (end[0] - start[0]),
                                start[1] + k / 20 * (end[1] - start[1])))
            page.wait_for_timeout(16)
        touch("touchEnd", end)
        page.wait_for_timeout(300)
        moved = _point_css(figure, states[0], 2)
        assert figure.evaluate("(r) => r.__splinekit.snapshot().points.points[2]") != before
        assert max(abs(moved[0] - end[0]), abs(moved[1] - end[1])) < 3
        assert _library_curve_differs(figure, "b-spline") < 1e-9
        visit.check()
    finally:
        visit.close()


#: whether the page's controls show the values ``e`` (numbers to 1e-9)
_SHOWS = """([r, e]) => {
  const shown = r.__splinekit.controls();
  return Object.entries(shown).every(([k, v]) => {
    if (!(k in e)) return true;
    if (typeof v === 'number' && typeof e[k] === 'number')
      return Math.abs(v - e[k]) <= 1e-9 * Math.max(1, Math.abs(e[k]));
    return JSON.stringify(v) === JSON.stringify(e[k]);
  });
}"""

_SET_CONTROL = """([root, name, kind, value]) => {
  const box = root.closest('.splinekit-figure') || root.parentElement.parentElement;
  const control = box.querySelector(`.splinekit-control[data-name="${name}"]`);
  if (kind === 'slider' || kind === 'int-slider') {
    const input = control.querySelector('input[type=range]');
    input.value = String(value);
    input.dispatchEvent(new Event('input', {bubbles: true}));
    input.dispatchEvent(new Event('change', {bubbles: true}));
  } else if (kind === 'menu' || kind === 'multi') {
    const select = control.querySelector('select');
    const chosen = new Set(kind === 'multi' ? value : [value]);
    [...select.options].forEach((o, i) => { o.selected = chosen.has(i); });
    select.dispatchEvent(new Event('change', {bubbles: true}));
  } else if (kind === 'checkbox') {
    const input = control.querySelector('input[type=checkbox]');
    if (input.checked !== value) input.click();
  } else if (kind === 'toggle') {
    control.querySelectorAll('button')[value].click();
  }
}"""


@pytest.mark.parametrize("name", LIVE_PAGES)
def test_every_widget_shows_what_the_kernel_draws_at_its_controls_steps(name, site,
                                                                       site_browser):
    """For each figure of the page, a sample of each control's stops set in
    the page shows the values and the kernel's layers the tables hold (which
    tests/test_saved_state.py holds to what the kernel computes)."""
    states = _states(name)
    visit = LiveVisit(site_browser, site.html, site.html / name)
    try:
        visit.wait_live(len(states))
        roots = visit.page.locator(".splinekit-live")
        checked = 0
        for n, state in enumerate(states):
            root = roots.nth(n).element_handle()
            specs = {s["name"]: s for s in state["controls"]}
            star = {}
            for entry in state["tables"]["entries"]:
                if len(entry["set"]) == 1:
                    star.setdefault(next(iter(entry["set"])), []).append(entry)
            for control, entries in star.items():
                for entry in (entries[:1] + entries[-1:])[: len(entries)]:
                    value = entry["set"][control]
                    visit.page.evaluate(_SET_CONTROL,
                                        [root, control, specs[control]["kind"], value])
                    expected = {**state["values"], **entry["patch"].get("values", {})}
                    visit.page.wait_for_function(_SHOWS, arg=[root, expected],
                                                 timeout=10_000)
                    shown = root.evaluate("(r) => r.__splinekit.snapshot()")
                    update = {**state["update"], **entry["patch"].get("update", {})}
                    for layer in shown["layers"]:
                        assert layer["visible"] == bool(update["visible"].get(layer["id"])), \
                            (control, value, layer["id"])
                        if layer["source"] == "data" and layer["visible"]:
                            data = update["data"][layer["id"]]
                            if data and len(data[0]) == 3:  # 3-D: the page projects them
                                assert len(layer["vertices"]) == len(data), layer["id"]
                                continue
                            assert _close(layer["vertices"], data), \
                                (control, value, layer["id"])
                    checked += 1
                # back to the saved value
                visit.page.evaluate(_SET_CONTROL, [root, control, specs[control]["kind"],
                                                   state["values"][control]])
                visit.page.wait_for_function(_SHOWS, arg=[root, state["values"]],
                                             timeout=10_000)
        assert checked >= len(states)
        visit.check()
    finally:
        visit.close()


def _close(drawn, data, tolerance: float = 1e-9) -> bool:
    if data is None or drawn is None or len(drawn) != len(data):
        return False
    for row, expected in zip(drawn, data, strict=True):
        for a, b in zip(row, expected, strict=False):
            if (a is None) != (b is None):
                return False
            if a is not None and abs(a - b) > tolerance * max(1.0, abs(b)):
                return False
    return True


def test_a_saved_html_file_is_live_from_file_and_in_an_iframe(site_browser, tmp_path):
    from splinekit.widgets import CurveEditor

    editor = CurveEditor()
    path = editor.save_html(tmp_path / "figure.html") if hasattr(editor, "save_html") \
        else __import__("splinekit.widgets.export", fromlist=["save_html"]).save_html(
            editor, tmp_path / "figure.html")
    size = path.stat().st_size
    MEASUREMENTS["save_html of CurveEditor()"] = f"{size / 1e3:.0f} kB"
    host = tmp_path / "host.html"
    host.write_text('<!doctype html><html><body><iframe src="figure.html" width="800" '
                    'height="900"></iframe></body></html>', encoding="utf-8")
    for opened, framed in ((path, False), (host, True)):
        visit = LiveVisit(site_browser, tmp_path, opened)
        try:
            frame = visit.page
            if framed:  # from file://, the frame's document is another origin's
                frame = visit.page.locator("iframe").element_handle().content_frame()
                frame.wait_for_load_state("load")
            visit.wait_live(1, frame)
            figure = frame.locator(".splinekit-live").first
            state = json.loads(frame.evaluate(
                "() => document.querySelector('script.splinekit-state').textContent"))
            x, y = _point_css(figure, state, 3)
            visit.page.mouse.move(x, y)
            visit.page.mouse.down()
            for k in range(1, 11):
                visit.page.mouse.move(x + 2 * k, y - k)
                visit.page.wait_for_timeout(16)
            visit.page.mouse.up()
            visit.page.wait_for_timeout(300)
            assert _library_curve_differs(figure, "catmull-rom") < 1e-9
            # a menu: the tables' answer
            frame.locator('.splinekit-control[data-name="kind"] select').select_option(index=4)
            frame.wait_for_function("() => document.querySelector('.splinekit-live')"
                                    ".__splinekit.controls().kind === 4")
            visit.check()
        finally:
            visit.close()
