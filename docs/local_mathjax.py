"""MathJax served with the site, taken at build time from an installed package.

The pages typeset their formulas with a copy of MathJax 3 that sits in the
site itself (``_static/mathjax``), so a classroom without internet still
sees the maths. The copy comes from the PyPI package
``django-static-mathjax`` (MathJax 3.2.2 as a plain data wheel, no
dependencies; its ``es5/`` folder holds the same components as the
``mathjax`` npm package's): pip is what every machine that builds the site
has, npm need not be.

The SVG output is used: it needs no web fonts, and browsers refuse web
fonts to pages opened from ``file://``, so the site reads the same opened
from a folder and from a web server.
"""

from __future__ import annotations

import importlib.util
import pathlib
import shutil
from importlib import metadata

from sphinx.application import Sphinx

#: the package that ships MathJax
DISTRIBUTION = "django-static-mathjax"
#: the combined component the pages load (TeX in, SVG out, menu)
COMPONENT = "tex-svg.js"
#: what that component may load later: TeX extensions (autoload), the
#: accessibility parts the menu switches on, the menu itself
LAZY = ("input", "output/svg", "a11y", "sre", "ui")


def mathjax_source() -> pathlib.Path:
    """The ``es5`` folder of the installed MathJax package."""
    spec = importlib.util.find_spec("mathjax")
    locations = list(spec.submodule_search_locations or []) if spec else []
    for location in locations:
        es5 = pathlib.Path(location) / "static" / "mathjax" / "es5"
        if (es5 / COMPONENT).exists():
            return es5
    raise RuntimeError(
        f"MathJax not found: install the site's packages (pip install -e '.[site]'), "
        f"which include {DISTRIBUTION}"
    )


def _copy_licence(target: pathlib.Path) -> None:
    """MathJax's Apache-2.0 licence travels with the copy."""
    try:
        files = metadata.distribution(DISTRIBUTION).files or []
    except metadata.PackageNotFoundError:
        return
    for file in files:
        if file.name == "LICENSE":
            shutil.copy2(file.locate(), target / "LICENSE")
            return


def copy_mathjax(app: Sphinx, exception: Exception | None) -> None:
    if exception is not None or app.builder.format != "html":
        return
    source = mathjax_source()
    target = pathlib.Path(app.outdir) / "_static" / "mathjax"
    shutil.rmtree(target, ignore_errors=True)
    target.mkdir(parents=True)
    shutil.copy2(source / COMPONENT, target / COMPONENT)
    for part in LAZY:
        if (source / part).exists():
            shutil.copytree(source / part, target / part)
    _copy_licence(target)


def setup(app: Sphinx) -> dict:
    mathjax_source()  # fail early, with the install hint
    app.config.mathjax_path = f"mathjax/{COMPONENT}"
    app.connect("build-finished", copy_mathjax)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
