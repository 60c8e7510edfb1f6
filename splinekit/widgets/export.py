"""Live figures in pages without a kernel: one HTML file of a figure, and the
pieces a site puts into its pages.

The page module (``page.js``) runs unchanged against ``static_model.js``'s
model, built from the figure's saved state (:mod:`.saved`). Everything goes
inline: the two modules (imported from ``blob:`` URLs made of the page's own
text, so the page works from ``file://``, where a browser loads no module
file), the state (a ``<script type="application/json">``), the figure's
picture as the fallback until the module runs (and where no script runs).
Nothing is fetched.

- :func:`save_html`: one self-contained HTML file of a figure.
- :func:`figure_html`: one figure's holder (fallback, state, launch links);
  :func:`page_scripts`: the modules and the loader, once per page.
"""

from __future__ import annotations

import base64
import html
import json
import os
import pathlib
from typing import Any

from .saved import BUDGET, pack_tables, saved_state

__all__ = ["figure_html", "page_scripts", "save_html"]

_HERE = pathlib.Path(__file__).resolve().parent

#: Finds every holder of the page, builds its model and renders the figure
#: into it; the fallback picture goes once the figure has its first picture.
LOADER = r"""
const modules = JSON.parse(document.getElementById("splinekit-modules").textContent);
const load = (code) => import(URL.createObjectURL(new Blob([code], {type: "text/javascript"})));
const [page, statics] = await Promise.all([load(modules.page), load(modules.static_model)]);
const styled = new Set();
for (const holder of document.querySelectorAll("[data-splinekit-figure]")) {
  if (holder.dataset.splinekitLive) continue;
  holder.dataset.splinekitLive = "1";
  try {
    const state = JSON.parse(holder.querySelector("script.splinekit-state").textContent);
    if (state._css && !styled.has(state._css)) {
      styled.add(state._css);
      const style = document.createElement("style");
      style.textContent = state._css;
      document.head.appendChild(style);
    }
    const launch = JSON.parse(holder.dataset.launch || "[]");
    const model = statics.createStaticModel(state, {launch});
    await model.ready; // its packed parts unpacked
    const el = document.createElement("div");
    el.className = "splinekit-static";
    const width = (state.scene && state.scene.width) || 0;
    if (width) el.style.width = `${Math.round(width)}px`;
    el.style.maxWidth = "100%";
    holder.appendChild(el);
    const render = page.render || (page.default && page.default.render);
    render({model, el});
    const fallback = holder.querySelector(".splinekit-fallback");
    if (fallback) fallback.style.display = "none";
    if (holder.dataset.replaces === "previous") { // the picture of the output before
      let node = holder;
      while (node && !node.previousElementSibling) node = node.parentElement;
      const before = node && node.previousElementSibling;
      if (before && (before.tagName === "IMG" || before.querySelector("img"))) {
        before.style.display = "none";
      }
    }
  } catch (error) {
    console.warn("splinekit: this figure stays a picture", error);
  }
}
"""


def _script_json(value: Any) -> str:
    """JSON safe inside a ``<script>`` element."""
    return (json.dumps(value, separators=(",", ":"), ensure_ascii=False)
            .replace("<", "\\u003c"))


def page_scripts() -> str:
    """The page module, the static model and the loader, inline (once per page)."""
    modules = {"page": (_HERE / "page.js").read_text(encoding="utf-8"),
               "static_model": (_HERE / "static_model.js").read_text(encoding="utf-8")}
    return (f'<script type="application/json" id="splinekit-modules">{_script_json(modules)}'
            f'</script>\n<script type="module">{LOADER}</script>\n')


def figure_html(state: dict, fallback: str = "", launch: list[dict] | None = None) -> str:
    """One figure's holder: ``fallback`` (HTML shown until the module runs,
    e.g. the figure's picture), the packed state, the launch links
    (``[{"label", "href"}]``) its notes point to."""
    if not isinstance(state, dict):
        raise TypeError(f"state must be a saved state (dict), got {type(state).__name__}")
    packed = pack_tables(state) if "tables" in state else state
    links = html.escape(json.dumps(launch or [], ensure_ascii=False), quote=True)
    return (f'<div class="splinekit-saved" data-splinekit-figure data-launch="{links}">'
            f'<div class="splinekit-fallback">{fallback}</div>'
            f'<script type="application/json" class="splinekit-state">{_script_json(packed)}'
            f'</script></div>\n')


_PAGE = """<!doctype html>
<html lang="{lang}">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<title>{title}</title>
<style>body {{ margin: 16px; font: 13px system-ui, sans-serif; }}
.splinekit-fallback img {{ max-width: 100%; height: auto; }}</style>
</head>
<body>
{figure}{scripts}</body>
</html>
"""


def save_html(figure: Any, path: str | os.PathLike, title: str | None = None,
              launch: list[dict] | None = None, budget: int = BUDGET) -> pathlib.Path:
    """Write ``figure`` as one self-contained HTML file: live without a
    kernel (controls at their tables' stops, points dragged), from
    ``file://``, in an iframe; nothing is fetched.

    Parameters
    ----------
    figure : LiveFigure
    path : str or path-like
        The file to write (``.html``).
    title : str, optional
        The page's title (default: the figure's class name).
    launch : list of dict, optional
        ``[{"label": ..., "href": ...}]``: where the figure runs with a
        kernel; the page's notes link there.
    budget : int, optional
        The tables' size at most (bytes, :func:`.saved.saved_state`).

    Returns
    -------
    pathlib.Path
        The file written.
    """
    path = pathlib.Path(os.fspath(path))
    state = saved_state(figure, budget=budget)
    picture = ""
    to_png = getattr(figure, "to_png", None)
    if callable(to_png):
        data = base64.b64encode(to_png()).decode("ascii")
        picture = f'<img alt="the figure" src="data:image/png;base64,{data}">'
    language = "de" if (state.get("words") or {}) and _german(state) else "en"
    text = _PAGE.format(lang=language, title=html.escape(title or type(figure).__name__),
                        figure=figure_html(state, picture, launch), scripts=page_scripts())
    path.write_text(text, encoding="utf-8")
    return path


def _german(state: dict) -> bool:
    words = state.get("words") or {}
    return any(english != german for english, german in words.items())
