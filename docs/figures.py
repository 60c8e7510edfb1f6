"""The lessons' live figures on the course site: live without a kernel.

Every output of a lesson that shows a live figure (a widget view with the
figure's PNG beside it) gets the figure's saved state
(:func:`splinekit.widgets.saved.saved_state`) inline after it, and the page
the page module with the static model (:mod:`splinekit.widgets.export`):
the PNG stays until the module runs (and where no script runs), then the
figure is drawn, its controls move through the state's tables, its points
drag. Nothing is fetched (the site opens from ``file://``).

The states come from executing the lesson (in a kernel, with nbclient) and
dumping every figure it displayed, in display order: the n-th widget output
of the committed notebook is the n-th state. They are kept beside the
notebooks in ``.figures/<lesson>.json`` (never committed; written by
``scripts/run_lessons.py``, and made here where they are missing), with
``.figures/<lesson>.key``, a hash of what they were made from
(:func:`state_key`: the notebook's code, its folder's language, splinekit,
this module, the versions of Python, numpy and matplotlib); states made from
anything else are made again.
"""

from __future__ import annotations

import hashlib
import json
import pathlib
import platform
from concurrent.futures import ThreadPoolExecutor
from typing import Any
from urllib.parse import quote

ROOT = pathlib.Path(__file__).resolve().parent.parent
WIDGET_VIEW = "application/vnd.jupyter.widget-view+json"
#: the folder beside the notebooks that holds their figures' states
FOLDER = ".figures"
#: what a lesson page may carry for its figures, compressed (gzip)
PAGE_BUDGET = 1_500_000

#: run in the lesson's kernel after its cells: every figure shown, by model id
_DUMP = """
def _splinekit_dump(ids, path, budget):
    import json
    from ipywidgets.widgets.widget import _instances
    from splinekit.widgets.saved import saved_state
    states, done = [], {{}}
    for model_id in ids:
        widget = _instances.get(model_id)
        if widget is None:
            states.append(None)
            continue
        if model_id not in done:
            done[model_id] = saved_state(widget, budget=budget)
        states.append(done[model_id])
    with open(path, "w", encoding="utf-8") as file:
        json.dump(states, file, separators=(",", ":"))
_splinekit_dump({ids!r}, {path!r}, {budget!r})
del _splinekit_dump
"""


def state_path(notebook: pathlib.Path) -> pathlib.Path:
    """Where the states of ``notebook``'s figures are kept."""
    return notebook.parent / FOLDER / f"{notebook.stem}.json"


def key_path(notebook: pathlib.Path) -> pathlib.Path:
    """Where the :func:`state_key` of the kept states of ``notebook`` is."""
    return notebook.parent / FOLDER / f"{notebook.stem}.key"


def _made_with(package: pathlib.Path) -> str:
    """A hash of every file of ``package`` (but compiled ones), of this
    module and of the versions of Python, numpy and matplotlib."""
    import matplotlib
    import numpy

    digest = hashlib.sha256()
    files = sorted(path for path in package.rglob("*") if path.is_file()
                   and "__pycache__" not in path.parts and path.suffix not in (".pyc", ".pyo"))
    for path in [*files, pathlib.Path(__file__).resolve()]:
        name = path.relative_to(package).as_posix() if package in path.parents else path.name
        digest.update(name.encode() + b"\0" + hashlib.sha256(path.read_bytes()).digest())
    digest.update(f"{platform.python_version()} {numpy.__version__} "
                  f"{matplotlib.__version__}".encode())
    return digest.hexdigest()


def state_key(notebook: pathlib.Path, package: pathlib.Path = ROOT / "splinekit") -> str:
    """What the states of ``notebook``'s figures are made from, as a hash:
    the notebook's code cells (what the kernel runs; not its outputs), the
    language file of its folder (if any), every file of ``package``
    (splinekit), this module, and the versions of Python, numpy and
    matplotlib."""
    from splinekit.language import MARKER

    cells = json.loads(notebook.read_text(encoding="utf-8")).get("cells", [])
    code = ["".join(cell.get("source", "")) for cell in cells if cell.get("cell_type") == "code"]
    digest = hashlib.sha256(_made_with(package.resolve()).encode())
    digest.update(json.dumps(code).encode())
    marker = notebook.parent / MARKER
    digest.update(marker.read_bytes() if marker.is_file() else b"-")
    return digest.hexdigest()


def widget_outputs(notebook: dict) -> list[dict]:
    """The outputs that show a live figure, in display order."""
    return [output for cell in notebook.get("cells", []) for output in cell.get("outputs", [])
            if WIDGET_VIEW in output.get("data", {}) and "image/png" in output.get("data", {})]


def figure_budget(count: int) -> int:
    """Tables' bytes per figure for ``count`` figures on one page."""
    from splinekit.widgets.saved import BUDGET

    return int(min(BUDGET, 0.8 * PAGE_BUDGET / max(1, count)))


def dump_states(client: Any, notebook: Any, path: pathlib.Path) -> None:
    """In ``client``'s kernel, after ``notebook`` ran there: write the saved
    state of every figure it displayed to ``path``."""
    from jupyter_core.utils import run_sync

    ids = [output["data"][WIDGET_VIEW]["model_id"] for output in widget_outputs(notebook)]
    path.parent.mkdir(parents=True, exist_ok=True)
    code = _DUMP.format(ids=ids, path=str(path.resolve()), budget=figure_budget(len(ids)))
    reply = run_sync(client.kc.execute_interactive)(code, store_history=False, timeout=600)
    if reply["content"].get("status") != "ok":
        raise RuntimeError(f"the figures of {path.stem} could not be saved: "
                           f"{reply['content'].get('evalue', '')}")


def execute(notebook_path: pathlib.Path, states: pathlib.Path | None = None):
    """Run ``notebook_path`` top to bottom in a fresh kernel started in its
    folder; with ``states``, write its figures' states there, and their
    :func:`state_key` beside them (``.key`` for ``.json``). Returns the
    executed notebook (nbformat)."""
    import nbformat
    from nbclient import NotebookClient

    key = state_key(notebook_path) if states is not None else ""
    if states is not None:
        states.with_suffix(".key").unlink(missing_ok=True)
    notebook = nbformat.read(notebook_path, as_version=4)
    notebook.metadata["kernelspec"] = {"display_name": "Python 3 (ipykernel)",
                                       "language": "python", "name": "python3"}
    client = NotebookClient(notebook, timeout=300, kernel_name="python3",
                            resources={"metadata": {"path": str(notebook_path.resolve().parent)}})
    with client.setup_kernel():
        for index, cell in enumerate(notebook.cells):
            client.execute_cell(cell, index)
        if states is not None:
            dump_states(client, notebook, states)
            states.with_suffix(".key").write_text(key + "\n", encoding="utf-8")
    return notebook


def kept_states_fit(notebook_path: pathlib.Path) -> bool:
    """Whether the kept states of the lesson's figures were made from what
    they would be made from now (:func:`state_key`)."""
    key = key_path(notebook_path)
    return state_path(notebook_path).is_file() and key.is_file() \
        and key.read_text(encoding="utf-8").strip() == state_key(notebook_path)


def states_of(notebook_path: pathlib.Path) -> list[dict | None]:
    """The saved states of the lesson's figures: kept, or made now (the
    lesson executed) where none are kept or they were made from something
    else (:func:`kept_states_fit`)."""
    path = state_path(notebook_path)
    if not kept_states_fit(notebook_path):
        execute(notebook_path, path)
    return json.loads(path.read_text(encoding="utf-8"))


def all_states(notebooks: list[pathlib.Path], workers: int = 2) -> dict[pathlib.Path, list]:
    """:func:`states_of` for each notebook (two kernels at a time)."""
    with ThreadPoolExecutor(max_workers=workers) as pool:
        return dict(zip(notebooks, pool.map(states_of, notebooks), strict=True))


def launch_for(relative: str, language: str) -> list[dict]:
    """The launch links of the lesson ``relative`` (``05_bspline.ipynb`` or
    ``de/05_bspline.ipynb``), relative to its page, as the launch bar has them."""
    from docs.launch import LABELS, LITE_LAB, binder_base

    depth = relative.count("/") + 1  # lessons/ and any edition folder
    lite = "../" * depth + LITE_LAB + "?path=" + quote(relative)
    binder = f"{binder_base()}?urlpath=" + quote(f"lab/tree/lessons/{relative}")
    (lite_label, _), (binder_label, _) = LABELS[language][1:]
    return [{"label": lite_label, "href": lite}, {"label": binder_label, "href": binder}]


def add_live_figures(notebook: dict, states: list, launch: list[dict]) -> int:
    """After each live figure's output of ``notebook`` (staged), an HTML
    output with its state; the first one carries the page's scripts.
    Returns the number of figures made live."""
    from splinekit.widgets.export import figure_html, page_scripts

    count, scripted = 0, False
    for cell in notebook.get("cells", []):
        outputs = cell.get("outputs", [])
        new = []
        for output in outputs:
            new.append(output)
            data = output.get("data", {})
            if WIDGET_VIEW not in data or "image/png" not in data:
                continue
            position = count
            count += 1
            state = states[position] if position < len(states) else None
            if state is None:
                continue
            html = figure_html(state, launch=launch).replace(
                "data-splinekit-figure", 'data-splinekit-figure data-replaces="previous"', 1)
            if not scripted:
                html += page_scripts()
                scripted = True
            new.append({"output_type": "display_data", "metadata": {},
                        "data": {"text/html": html}})
        if outputs:
            cell["outputs"] = new
    return count
