"""The course website and its JupyterLite copy, built as the README builds
them and opened in headless Chromium.

Once per session the site is built into a temporary folder with the
README's command (``python -m docs BUILD_DIR``). Then every lesson page, the
glossary, the API page and the home page are opened from ``file://`` (the
site must work from a folder) and checked: MathJax typeset every formula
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
import subprocess
import sys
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
def site(tmp_path_factory) -> Site:
    build_dir = tmp_path_factory.mktemp("site")
    start = time.monotonic()
    result = subprocess.run(
        [sys.executable, "-m", "docs", str(build_dir)], cwd=ROOT,
        capture_output=True, text=True, timeout=600,
    )
    seconds = time.monotonic() - start
    log = result.stdout + result.stderr
    assert result.returncode == 0, f"python -m docs failed:\n{log[-5000:]}"
    MEASUREMENTS["site build (site + lite)"] = f"{seconds:.1f} s"
    return Site(build_dir, log, seconds)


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
