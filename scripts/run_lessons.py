"""Execute the lessons in place, the way they are committed.

    python scripts/run_lessons.py                 # lessons/NN_*.ipynb and lessons/de/NN_*.ipynb
    python scripts/run_lessons.py lessons/04_bezier.ipynb

Each notebook runs top to bottom on a fresh kernel started in the
notebook's own folder, as JupyterLab and nbval start it (so a lesson in
``lessons/de/`` runs in German: splinekit.language); its outputs are kept
(static figures for GitHub), ``metadata.widgets`` and per-cell execution
timestamps are dropped so the committed file is deterministic and renders
on GitHub. The saved state of every live figure a lesson shows goes beside
it, to ``.figures/<lesson>.json``, with the hash of what it was made from in
``.figures/<lesson>.key`` (for the course site, :mod:`docs.figures`; never
committed). Prints the run time of each lesson.
"""

from __future__ import annotations

import pathlib
import sys
import time

import nbformat

ROOT = pathlib.Path(__file__).resolve().parent.parent
LESSONS = ROOT / "lessons"
sys.path.insert(0, str(ROOT))

from docs.figures import execute, state_path  # noqa: E402


def clean(notebook: nbformat.NotebookNode) -> None:
    """Remove what changes from run to run or breaks GitHub's renderer."""
    notebook.metadata.pop("widgets", None)
    for cell in notebook.cells:
        cell.metadata.pop("execution", None)
        if cell.get("cell_type") == "code":
            for output in cell.get("outputs", []):
                output.get("metadata", {}).pop("execution", None)


def run(path: pathlib.Path) -> float:
    start = time.perf_counter()
    notebook = execute(path, state_path(path))
    elapsed = time.perf_counter() - start
    clean(notebook)
    nbformat.write(notebook, path)
    return elapsed


def main(argv: list[str]) -> int:
    paths = [pathlib.Path(a) for a in argv] or (sorted(LESSONS.glob("[0-9][0-9]_*.ipynb"))
                                                + sorted(LESSONS.glob("*/[0-9][0-9]_*.ipynb")))
    total = 0.0
    for path in paths:
        elapsed = run(path)
        total += elapsed
        print(f"{path.name}: {elapsed:.1f} s", flush=True)
    print(f"total: {total:.1f} s")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
