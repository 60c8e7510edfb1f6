"""Every numeric exercise in a lesson says how precisely to answer, as its check wants."""

from __future__ import annotations

import importlib
import pathlib
import re

import nbformat
import pytest

LESSONS = sorted((pathlib.Path(__file__).parent.parent / "lessons").glob("[0-9][0-9]_*.ipynb"))


def prompts(path: pathlib.Path) -> dict[int, str]:
    """The markdown text of each exercise, by number."""
    found: dict[int, str] = {}
    for cell in nbformat.read(path, as_version=4).cells:
        if cell.cell_type != "markdown":
            continue
        for match in re.finditer(r"\*\*Exercise (\d+)", cell.source):
            found[int(match.group(1))] = cell.source[match.start():]
    return found


@pytest.mark.parametrize("path", LESSONS, ids=[p.stem for p in LESSONS])
def test_exercise_prompts_state_the_precision_of_their_check(path):
    check = importlib.import_module(f"splinekit.exercises.lesson{path.name[:2]}")
    texts = prompts(path)
    numbers = sorted(int(name.split("_")[1]) for name in dir(check)
                     if re.fullmatch(r"exercise_\d+", name))
    assert sorted(texts) == numbers, "one prompt per check"
    for number in numbers:
        precision = getattr(check, f"exercise_{number}").precision
        text = texts[number].split("**Exercise", 2)[1]       # this exercise only
        if precision is not None:
            assert f"to {precision} (more are fine)" in text, (number, str(precision))
        else:
            assert "decimal" not in text, number
