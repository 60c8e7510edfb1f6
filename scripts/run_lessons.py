"""Execute the lessons in place, the way they are committed.

    python scripts/run_lessons.py                 # lessons/NN_*.ipynb and lessons/de/NN_*.ipynb
    python scripts/run_lessons.py lessons/04_bezier.ipynb

Each notebook runs top to bottom on a fresh kernel started in the
notebook's own folder, as JupyterLab and nbval start it (so a lesson in
``lessons/de/`` runs in German: splinekit.language); its outputs are kept
(static figures for GitHub), ``metadata.widgets`` and per-cell execution
timestamps are dropped so the committed file is deterministic and renders
on GitHub. Prints the run time of each lesson.
"""

from __future__ import annotations

import pathlib
import sys
import time

import nbformat
from nbclient import NotebookClient

ROOT = pathlib.Path(__file__).resolve().parent.parent
LESSONS = ROOT / "lessons"


def clean(notebook: nbformat.NotebookNode) -> None:
    """Remove what changes from run to run or breaks GitHub's renderer."""
    notebook.metadata.pop("widgets", None)
    for cell in notebook.cells:
        cell.metadata.pop("execution", None)
        if cell.get("cell_type") == "code":
            for output in cell.get("outputs", []):
                output.get("metadata", {}).pop("execution", None)


def run(path: pathlib.Path) -> float:
    notebook = nbformat.read(path, as_version=4)
    notebook.metadata["kernelspec"] = {
        "display_name": "Python 3 (ipykernel)",
        "language": "python",
        "name": "python3",
    }
    start = time.perf_counter()
    NotebookClient(
        notebook, timeout=300, kernel_name="python3",
        resources={"metadata": {"path": str(path.resolve().parent)}},
    ).execute()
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
