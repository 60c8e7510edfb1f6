"""Launch links on every lesson page: the lesson in the browser (the
JupyterLite copy built beside the site) and on Binder.

The Binder link has the form of the README's Binder badge, so the site
follows the repository the README names.
"""

from __future__ import annotations

import pathlib
import re
from html import escape
from urllib.parse import quote

from docutils import nodes
from sphinx.application import Sphinx
from sphinx.util.osutil import relative_uri

from docs.editions import language_of

ROOT = pathlib.Path(__file__).resolve().parent.parent

#: where the JupyterLite site sits inside the course site, and its lab page
LITE_DIR = "lite"
LITE_LAB = f"{LITE_DIR}/lab/index.html"

_BINDER = re.compile(r"https://mybinder\.org/v2/gh/([^/\s)]+)/([^/\s)]+)/([^/?\s)]+)")


def _binder_match() -> re.Match:
    readme = (ROOT / "README.md").read_text(encoding="utf-8")
    match = _BINDER.search(readme)
    if match is None:
        raise RuntimeError("README.md has no Binder link (https://mybinder.org/v2/gh/...)")
    return match


def binder_base() -> str:
    """``https://mybinder.org/v2/gh/<owner>/<repo>/<branch>``, from the README."""
    return _binder_match().group(0)


def repository_url() -> str:
    """The GitHub repository the README's Binder link builds."""
    match = _binder_match()
    return f"https://github.com/{match.group(1)}/{match.group(2)}"


def is_lesson(app: Sphinx, docname: str) -> bool:
    """A lesson is a notebook in lessons/."""
    return docname.startswith("lessons/") and app.env.doc2path(docname).suffix == ".ipynb"


def launch_links(app: Sphinx, docname: str) -> list[tuple[str, str, str]]:
    """(label, title, URL) of each way to run the lesson ``docname``."""
    notebook = docname.split("/", 1)[1] + ".ipynb"
    here = app.builder.get_target_uri(docname)
    lite = relative_uri(here, LITE_LAB) + "?path=" + quote(notebook)
    binder = f"{app.config.launch_binder_base}?urlpath=" + quote(f"lab/tree/{docname}.ipynb")
    (lite_label, lite_title), (binder_label, binder_title) = LABELS[language_of(docname)][1:]
    return [(lite_label, lite_title, lite), (binder_label, binder_title, binder)]


#: the launch bar's words per edition: its label, then (label, title) per link
LABELS = {
    "en": ("This lesson, live:",
           ("Run in the browser", "JupyterLite: Python in this browser (a web server and, "
            "on first use, Pyodide's CDN)"),
           ("Run on Binder", "Binder: a JupyterLab on a public server")),
    "de": ("Diese Lektion, live:",
           ("Im Browser ausführen", "JupyterLite: Python in diesem Browser (ein Webserver und "
            "beim ersten Start Pyodides CDN)"),
           ("Auf Binder ausführen", "Binder: ein JupyterLab auf einem öffentlichen Server")),
}


def _launch_bar(links: list[tuple[str, str, str]], language: str = "en") -> nodes.raw:
    anchors = "".join(
        f'<a class="launch-link" href="{escape(url)}" title="{escape(title)}">{escape(label)}</a>'
        for label, title, url in links
    )
    label = f'<span class="launch-label">{escape(LABELS[language][0])}</span>'
    html = f'<div class="launch-bar">{label}{anchors}</div>'
    return nodes.raw("", html, format="html")


def add_launch_bar(app: Sphinx, doctree: nodes.document, docname: str) -> None:
    """Put the launch links under the lesson's title (and its German subtitle)."""
    if app.builder.format != "html" or not is_lesson(app, docname):
        return
    section = next(iter(doctree.findall(nodes.section)), None)
    if section is None:
        return
    position = section.first_child_matching_class(nodes.title)
    position = 0 if position is None else position + 1
    following = section.children[position] if position < len(section.children) else None
    if (
        isinstance(following, nodes.paragraph)
        and len(following.children) == 1
        and isinstance(following.children[0], nodes.emphasis)
    ):
        position += 1  # the German subtitle stays with the title
    section.insert(position, _launch_bar(launch_links(app, docname),
                                         language_of(docname)))


def setup(app: Sphinx) -> dict:
    app.add_config_value("launch_binder_base", "", "html")
    app.connect("doctree-resolved", add_launch_bar)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
