"""Every numeric exercise in a lesson says how precisely to answer, as its check wants,
in the lesson's language (the German lessons in the German of splinekit's strings table)."""

from __future__ import annotations

import importlib
import pathlib
import re

import nbformat
import pytest

from splinekit import language
from splinekit.exercises import shown_name

ROOT = pathlib.Path(__file__).parent.parent / "lessons"
#: (lesson, language) for both editions: lessons/ in English, lessons/de/ in German
LESSONS = ([(p, "en") for p in sorted(ROOT.glob("[0-9][0-9]_*.ipynb"))]
           + [(p, "de") for p in sorted((ROOT / "de").glob("[0-9][0-9]_*.ipynb"))])


@pytest.fixture
def speaking():
    """Set splinekit's language for one test, then back to the automatic rule."""
    yield language.set_language
    language.set_language(None)


def prompts(path: pathlib.Path) -> dict[int, str]:
    """The markdown text of each exercise, by number."""
    word = re.escape(shown_name("Exercise 1")[:-2])       # "Exercise", "Aufgabe"
    found: dict[int, str] = {}
    for cell in nbformat.read(path, as_version=4).cells:
        if cell.cell_type != "markdown":
            continue
        for match in re.finditer(rf"\*\*{word} (\d+)", cell.source):
            found[int(match.group(1))] = cell.source[match.start():]
    return found


@pytest.mark.parametrize("path, lang", LESSONS,
                         ids=[f"{lang}-{p.stem}" for p, lang in LESSONS])
def test_exercise_prompts_state_the_precision_of_their_check(path, lang, speaking):
    speaking(lang)
    check = importlib.import_module(f"splinekit.exercises.lesson{path.name[:2]}")
    texts = prompts(path)
    numbers = sorted(int(name.split("_")[1]) for name in dir(check)
                     if re.fullmatch(r"exercise_\d+", name))
    assert sorted(texts) == numbers, "one prompt per check"
    word = shown_name("Exercise 1")[:-2]
    decimals = language.text("1 decimal")[2:]              # "decimal", "Nachkommastelle"
    for number in numbers:
        precision = getattr(check, f"exercise_{number}").precision
        text = texts[number].split(f"**{word}", 2)[1]       # this exercise only
        if precision is not None:
            assert precision.phrase in text, (number, precision.phrase)
        else:
            assert decimals not in text, number
