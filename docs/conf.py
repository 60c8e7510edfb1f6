"""Sphinx configuration of the course website.

``python -m docs`` stages the sources (the lessons as they are in the
checkout, the glossary, this folder's pages and a generated API page) and
runs Sphinx with this folder as its configuration directory.
"""

from __future__ import annotations

import pathlib
import sys

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import splinekit  # noqa: E402
from docs.launch import binder_base, repository_url  # noqa: E402

project = "splinekit"
html_title = "splinekit: keyframe animation"
author = "the splinekit authors"
copyright = "the splinekit authors, MIT licence"
version = release = splinekit.__version__
language = "en"

extensions = [
    "myst_nb",
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.napoleon",
    "sphinx.ext.mathjax",
    "sphinx.ext.githubpages",  # .nojekyll: GitHub Pages serves _static/ as it is
    "docs.launch",
    "docs.local_mathjax",
    "docs.phone_tables",
    "docs.editions",
]

exclude_patterns = ["_build", "**.ipynb_checkpoints"]
templates_path: list[str] = []
html_static_path = ["_static"]
html_css_files = ["course.css"]

# the lessons are committed executed: show their outputs, never run them
nb_execution_mode = "off"
myst_enable_extensions = ["dollarmath", "amsmath"]
myst_heading_anchors = 3
# a live widget's output bundle carries a PNG of its figure: show that (the
# widget view needs a kernel), and load no widget JavaScript from a CDN
nb_mime_priority_overrides = [("html", "application/vnd.jupyter.widget-view+json", None)]
nb_ipywidgets_js: dict[str, dict[str, str]] = {}

# API reference: numpy-style docstrings
autosummary_generate = False
autodoc_member_order = "bysource"
autodoc_default_options = {"members": True, "undoc-members": False, "show-inheritance": False}
autodoc_typehints = "description"
autodoc_class_signature = "separated"
napoleon_google_docstring = False
napoleon_numpy_docstring = True
napoleon_use_rtype = False
# parameter types are shapes and prose ("array_like, shape (n + 1, dim)"):
# shown as written, not turned into links to whatever is called "dim"
napoleon_use_param = False

html_theme = "sphinx_book_theme"
html_theme_options = {
    "repository_url": repository_url(),
    "use_repository_button": True,
    "use_download_button": True,
    "home_page_in_toc": True,
    "show_navbar_depth": 1,
    "show_toc_level": 2,
    "navigation_with_keys": False,
}
html_last_updated_fmt = None
html_copy_source = True
html_show_sourcelink = False
launch_binder_base = binder_base()
# one SVG font cache per page instead of one per formula
mathjax3_config = {"svg": {"fontCache": "global"}}
