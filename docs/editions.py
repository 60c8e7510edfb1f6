"""The site in two languages: the English lessons and their German edition
(``lessons/de/``), built together, each page with a link to the same page in
the other language.

A page's counterpart is found by its name: ``lessons/05_bspline`` and
``lessons/de/05_bspline``, the glossaries, and the two start pages (``index``
and ``lessons/de/index``, staged from ``docs/index.de.md``). German pages say
so to the browser (``<html lang="de">``), so screen readers and hyphenation
follow.
"""

from __future__ import annotations

from html import escape

from docutils import nodes
from sphinx.application import Sphinx

#: the German edition's folder in the site, as in the checkout
GERMAN = "lessons/de/"
#: the two start pages
STARTS = {"index": "lessons/de/index", "lessons/de/index": "index"}
#: the link to the other edition: (label, the language it leads to, title)
SWITCH = {
    "en": ("Deutsch", "de", "Diese Seite auf Deutsch"),
    "de": ("English", "en", "This page in English"),
}


def language_of(docname: str) -> str:
    """``de`` for a page of the German edition, else ``en``."""
    return "de" if docname.startswith(GERMAN) or docname == STARTS["index"] else "en"


def counterpart(docname: str) -> str:
    """The same page in the other language (its name; it may not exist)."""
    if docname in STARTS:
        return STARTS[docname]
    if docname.startswith(GERMAN):
        return "lessons/" + docname[len(GERMAN):]
    if docname.startswith("lessons/"):
        return GERMAN + docname[len("lessons/"):]
    return ""


def _switch(app: Sphinx, docname: str) -> nodes.raw | None:
    other = counterpart(docname)
    if not other or other not in app.env.all_docs:
        return None
    label, language, title = SWITCH[language_of(docname)]
    href = app.builder.get_relative_uri(docname, other)
    html = (f'<div class="edition-switch"><a href="{escape(href)}" hreflang="{language}" '
            f'lang="{language}" title="{escape(title)}">{escape(label)}</a></div>')
    return nodes.raw("", html, format="html")


def add_switch(app: Sphinx, doctree: nodes.document, docname: str) -> None:
    """Put the link to the other edition at the top of the page."""
    if app.builder.format != "html":
        return
    switch = _switch(app, docname)
    section = next(iter(doctree.findall(nodes.section)), None)
    if switch is not None and section is not None:
        section.insert(0, switch)


def page_language(app: Sphinx, pagename: str, templatename: str, context: dict,
                  doctree) -> None:
    """The page's own language in ``<html lang>``."""
    context["language"] = language_of(pagename)


def setup(app: Sphinx) -> dict:
    app.connect("doctree-resolved", add_switch)
    app.connect("html-page-context", page_language)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
