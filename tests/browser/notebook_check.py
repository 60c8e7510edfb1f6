"""What ``pytest --nbval-lax`` asserts of a notebook, asserted of a run
that happened elsewhere (a lesson run top to bottom in JupyterLab).

nbval executes each code cell and fails it when it raises (unless marked
``NBVAL_RAISES_EXCEPTION``), and, in lax mode, compares the outputs of the
cells marked ``NBVAL_CHECK_OUTPUT`` with those committed in the notebook,
leaving out what changes from run to run (metadata, execution counts,
tracebacks, widget model ids, pictures). The browser tests run every lesson
anyway; :func:`lax_failures` holds that run to the same rules, with nbval's
own reading of the markers and of streams, so that nbval need not execute
the lesson a second time (see ``runs_notebook`` in conftest.py).
"""

from __future__ import annotations

import copy
from collections import defaultdict

import nbformat
from nbval.plugin import (
    coalesce_streams,
    find_comment_markers,
    find_metadata_tags,
    transform_streams_for_comparison,
)

#: The output fields nbval leaves out of a comparison (``IPyNbFile.skip_compare``
#: without ``--nbdime``).
SKIP_COMPARE = frozenset({
    "metadata", "traceback", "prompt_number", "output_type", "name", "execution_count",
    "application/vnd.jupyter.widget-view+json", "image/png", "image/jpeg",
})


def cell_options(cell) -> dict:
    """nbval's options of a code cell: ``check``, ``check_exception``,
    ``skip`` (from its tags, then its comment markers, which win)."""
    options = defaultdict(bool, find_metadata_tags(cell.metadata))
    options.update(dict(find_comment_markers(cell.source)))
    return options


def _compared(outputs) -> dict[str, list]:
    """The outputs as nbval compares them: streams merged per name, every
    field (and every MIME type of ``data``) a list of its values in order."""
    fields: dict[str, list] = defaultdict(list)
    for output in transform_streams_for_comparison(coalesce_streams(copy.deepcopy(outputs))):
        for key, value in output.items():
            if key in SKIP_COMPARE:
                continue
            if key == "data":
                for mime, data in value.items():
                    if mime not in SKIP_COMPARE:
                        fields[mime].append(data)
            else:
                fields[key].append(value)
    return dict(fields)


def lax_failures(reference: nbformat.NotebookNode, executed: nbformat.NotebookNode) -> list[str]:
    """What nbval-lax would fail in ``executed`` (the notebook after a run)
    against ``reference`` (the notebook as committed), one line per cell."""
    expected = [c for c in reference.cells if c.cell_type == "code"]
    ran = [c for c in executed.cells if c.cell_type == "code"]
    if len(expected) != len(ran):
        return [f"{len(ran)} code cells ran, the notebook has {len(expected)}"]
    failures = []
    for number, (committed, cell) in enumerate(zip(expected, ran, strict=True)):
        options = cell_options(committed)
        if options["skip"]:
            continue
        errors = [o for o in cell.outputs if o.output_type == "error"]
        if errors and not options["check_exception"]:
            failures.append(f"Cell {number}: {errors[0].ename}: {errors[0].evalue}")
            continue
        if committed.execution_count is None:
            if committed.outputs:
                failures.append(f"Cell {number}: unrun reference cell has outputs")
            continue
        if options["check"]:
            want, got = _compared(committed.outputs), _compared(cell.outputs)
            if want != got:
                failures.append(f"Cell {number}: outputs differ (NBVAL_CHECK_OUTPUT):\n"
                                f"  committed: {want!r}\n  ran:       {got!r}")
    return failures
