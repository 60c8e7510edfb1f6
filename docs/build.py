"""Build the course website and its JupyterLite copy.

``python -m docs [BUILD_DIR]`` (default ``docs/_build``) writes

* ``BUILD_DIR/html``: the site, in English and German (``lessons/de/``,
  :mod:`docs.editions`). It opens from ``file://`` (``index.html``)
  and deploys unchanged to any static host; nothing in it is fetched from
  the internet (MathJax is served with it).
* ``BUILD_DIR/html/lite``: JupyterLite, the lessons with a kernel that runs
  in the browser (needs a web server and Pyodide's CDN to run).

The lessons are taken as they are in the checkout, executed; nothing is
run again. ``BUILD_DIR/source`` is the staged Sphinx source,
``BUILD_DIR/sphinx-warnings.txt`` what Sphinx had to say about it.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import re
import shutil
import sys
import time

from docs.figures import FOLDER, add_live_figures, all_states, launch_for

ROOT = pathlib.Path(__file__).resolve().parent.parent
DOCS = ROOT / "docs"
LESSONS = ROOT / "lessons"
#: pages written by hand, copied into the staged source
PAGES = ("index.md",)
#: the German edition's start page (staged as lessons/de/index.md)
GERMAN_START = "index.de.md"


#: a stylesheet fetched from the internet, as matplotlib's animation player
#: asks for Font Awesome; the theme serves Font Awesome with the site
_REMOTE_STYLESHEET = re.compile(
    r"<link\b[^>]*\brel=[\"']?stylesheet[^>]*\bhref=[\"']?(?:https?:)?//[^>]*>\s*",
    re.IGNORECASE,
)


def drop_remote_stylesheets(notebook: dict) -> int:
    """Remove stylesheets from the internet out of the HTML outputs (the
    site must load nothing from outside); return how many went."""
    dropped = 0
    for cell in notebook.get("cells", []):
        for output in cell.get("outputs", []):
            data = output.get("data", {})
            if "text/html" not in data:
                continue
            html = data["text/html"]
            text = "".join(html) if isinstance(html, list) else html
            cleaned, count = _REMOTE_STYLESHEET.subn("", text)
            if count:
                data["text/html"] = cleaned.splitlines(keepends=True)
                dropped += count
    return dropped


def stage(source: pathlib.Path, jobs: int = 2) -> None:
    """The Sphinx source: this folder's pages, the lessons as they are in
    the checkout (notebooks, glossary, media) and the generated API page;
    ``jobs`` lessons executed at a time for their figures' states."""
    from docs.api_page import api_page

    shutil.rmtree(source, ignore_errors=True)
    source.mkdir(parents=True)
    for page in PAGES:
        shutil.copy2(DOCS / page, source / page)
    shutil.copytree(LESSONS, source / "lessons",
                    ignore=shutil.ignore_patterns(".ipynb_checkpoints", "__pycache__", FOLDER))
    # the German edition's start page, beside its lessons
    shutil.copy2(DOCS / GERMAN_START, source / "lessons" / "de" / "index.md")
    for notebook_path in sorted((source / "lessons").glob("*.ipynb")):
        notebook = json.loads(notebook_path.read_text(encoding="utf-8"))
        if drop_remote_stylesheets(notebook):
            notebook_path.write_text(json.dumps(notebook, ensure_ascii=False, indent=1) + "\n",
                                     encoding="utf-8")
    (source / "api.rst").write_text(api_page(), encoding="utf-8")
    live_figures(source, jobs)


def live_figures(source: pathlib.Path, jobs: int = 2) -> dict[str, int]:
    """Every lesson's live figures made live on its page (both editions):
    their saved states (kept beside the notebooks, or made now, ``jobs``
    lessons at a time) inline. Returns the number of figures per lesson."""
    lessons = sorted(LESSONS.glob("[0-9][0-9]_*.ipynb")) + sorted(
        LESSONS.glob("de/[0-9][0-9]_*.ipynb"))
    states = all_states(lessons, workers=jobs)
    counts = {}
    for original in lessons:
        relative = original.relative_to(LESSONS).as_posix()
        staged = source / "lessons" / relative
        notebook = json.loads(staged.read_text(encoding="utf-8"))
        language = "de" if relative.startswith("de/") else "en"
        counts[relative] = add_live_figures(notebook, states[original],
                                            launch_for(relative, language))
        if counts[relative]:
            staged.write_text(json.dumps(notebook, ensure_ascii=False, indent=1) + "\n",
                              encoding="utf-8")
    return counts


def build_html(source: pathlib.Path, html: pathlib.Path, doctrees: pathlib.Path,
               warnings: pathlib.Path) -> int:
    """Sphinx, quiet but for its warnings (also written to ``warnings``)."""
    from sphinx.cmd.build import build_main

    shutil.rmtree(doctrees, ignore_errors=True)
    return build_main(["-b", "html", "-q", "-c", str(DOCS), "-d", str(doctrees),
                       "-w", str(warnings), str(source), str(html)])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m docs", description=__doc__.split("\n\n")[0])
    parser.add_argument("build_dir", nargs="?", type=pathlib.Path, default=DOCS / "_build",
                        help="where to build (default: docs/_build); the site is BUILD_DIR/html")
    parser.add_argument("--jobs", type=int, default=2, metavar="N",
                        help="lessons executed at a time where their figures' states are "
                             "made (default: 2)")
    args = parser.parse_args(argv)
    if args.jobs < 1:
        parser.error(f"--jobs must be at least 1, got {args.jobs}")
    build_dir = args.build_dir.resolve()
    html = build_dir / "html"
    shutil.rmtree(html, ignore_errors=True)

    from docs.lite import build_lite

    start = time.perf_counter()
    stage(build_dir / "source", args.jobs)
    status = build_html(build_dir / "source", html, build_dir / "doctrees",
                        build_dir / "sphinx-warnings.txt")
    if status:
        return status
    site_seconds = time.perf_counter() - start

    start = time.perf_counter()
    lite = build_lite(html / "lite", build_dir)
    lite_seconds = time.perf_counter() - start

    print(f"site: {html / 'index.html'} ({site_seconds:.1f} s)")
    print(f"lite: {html / 'lite'} ({lite_seconds:.1f} s): {len(lite['lessons'])} lessons, "
          f"wheels {', '.join(lite['wheels'])}; extensions {', '.join(lite['extensions'])}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
