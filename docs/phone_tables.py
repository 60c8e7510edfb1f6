"""Tables that read on a phone: the glossary's rows become cards.

A four-column glossary table is far wider than a phone's screen; scrolled
sideways, each row is a tall sliver. On narrow screens the stylesheet shows
each row as a small card instead (term, German term, meaning, lesson), for
which every cell is tagged with its column's header (``col-lesson`` ...).
"""

from __future__ import annotations

import re

from docutils import nodes
from sphinx.application import Sphinx

#: pages whose tables become cards on a phone
CARD_PAGES = ("lessons/glossary",)


def _slug(text: str) -> str:
    return re.sub(r"[^a-z0-9]+", "-", text.lower()).strip("-") or "column"


def tag_tables(app: Sphinx, doctree: nodes.document, docname: str) -> None:
    if docname not in CARD_PAGES:
        return
    for table in doctree.findall(nodes.table):
        table["classes"].append("card-table")
        head = next(iter(table.findall(nodes.thead)), None)
        if head is None:
            continue
        headers = [_slug(entry.astext()) for entry in head.findall(nodes.entry)]
        for body in table.findall(nodes.tbody):
            for row in body.findall(nodes.row):
                for header, entry in zip(headers, row.findall(nodes.entry), strict=False):
                    entry["classes"].append(f"col-{header}")


def setup(app: Sphinx) -> dict:
    app.connect("doctree-resolved", tag_tables)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
