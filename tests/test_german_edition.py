"""The German edition (lessons/de/) is in step with the English lessons.

One source: each English text cell has a German entry in its lesson's
catalogue (lessons/locale/de/NN_*.po, keyed by the English text), the German
notebooks carry exactly that German beside the English code cells, byte for
byte, and they are executed. Each check is shown to fail where it should:
on a copy of a lesson with a changed text cell (the catalogue is then
stale), on a German notebook with a changed code cell.
"""

from __future__ import annotations

import copy
import importlib.util
import pathlib
import re

import nbformat
import pytest

from splinekit import language
from splinekit._po import read_po

ROOT = pathlib.Path(__file__).resolve().parent.parent
LESSONS = ROOT / "lessons"
GERMAN = LESSONS / "de"


def _translations():
    spec = importlib.util.spec_from_file_location("translations",
                                                  ROOT / "scripts" / "translations.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


translations = _translations()
SOURCES = translations.sources()
NOTEBOOKS = [s for s in SOURCES if s.suffix == ".ipynb"]


def _read(path: pathlib.Path) -> nbformat.NotebookNode:
    return nbformat.read(path, as_version=4)


def _table(source: pathlib.Path) -> dict[str, str]:
    return translations.translation_table(read_po(translations.catalogue_path(source)))


def test_every_lesson_has_its_german_edition():
    assert [p.name for p in sorted(GERMAN.glob("[0-9][0-9]_*.ipynb"))] == [
        p.name for p in NOTEBOOKS]
    assert (GERMAN / "glossary.md").is_file()
    assert (GERMAN / language.MARKER).read_text().split() == ["de"]


@pytest.mark.parametrize("source", SOURCES, ids=[p.stem for p in SOURCES])
def test_the_catalogue_translates_every_english_text_cell(source):
    """No English text cell without a German entry (changed or new), no
    empty or fuzzy entry, no entry for a text that is gone."""
    assert translations.problems_of(source) == []


@pytest.mark.parametrize("source", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_the_german_notebook_is_the_english_one_translated(source):
    """Same cells in the same order, the English code cells byte for byte,
    the catalogue's German in every text cell."""
    english, german = _read(source), _read(translations.german_path(source))
    assert translations.edition_differences(english, german, _table(source)) == []


def _printed(cell: nbformat.NotebookNode) -> str:
    """What a cell printed, however the kernel cut it into messages."""
    return "".join(o.text for o in cell.get("outputs", []) if o.output_type == "stream")


#: A number as a lesson prints it (the words around it may be German).
_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def _numbers(text: str) -> list[str]:
    """The numbers in printed text, in order, as printed."""
    return _NUMBER.findall(text)


def _output_kinds(cell: nbformat.NotebookNode) -> list[tuple[str, ...]]:
    """The kinds of a cell's outputs in order: pictures, HTML, live figures,
    printed text (stdout or stderr, one entry however many messages)."""
    kinds: list[tuple[str, ...]] = []
    for output in cell.get("outputs", []):
        kind = ((output.output_type, output.name) if output.output_type == "stream"
                else (output.output_type, *sorted(output.get("data", {}))))
        if not (kinds and kind[0] == "stream" and kinds[-1] == kind):
            kinds.append(kind)
    return kinds


@pytest.mark.parametrize("source", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_the_german_notebook_is_executed_like_the_english_one(source):
    """Every code cell ran, and shows the same kinds of output as in English
    (the same pictures, prints, live figures); the numbers a test compares
    (# NBVAL_CHECK_OUTPUT) are printed the same in both editions (the words
    around them are the edition's: the library's own printouts, such as the
    arc-length lookup's steps, speak the lesson's language)."""
    english, german = _read(source), _read(translations.german_path(source))
    for i, (en, de) in enumerate(zip(english.cells, german.cells, strict=True)):
        if en.cell_type != "code":
            continue
        assert de.execution_count is not None, f"cell {i} was not run"
        assert _output_kinds(de) == _output_kinds(en), f"cell {i}"
        if en.source.startswith("# NBVAL_CHECK_OUTPUT"):
            assert _numbers(_printed(de)) == _numbers(_printed(en)), f"cell {i}"
            assert _printed(de).count("\n") == _printed(en).count("\n"), f"cell {i}"
    assert "widgets" not in german.metadata       # stripped like the English lessons


def test_the_german_glossary_is_the_english_one_translated():
    source = LESSONS / "glossary.md"
    wanted = translations.german_markdown(source.read_text(encoding="utf-8"), _table(source))
    assert (GERMAN / "glossary.md").read_text(encoding="utf-8") == wanted


# --------------------------------------------------------------------------
# The checks fail where they should
# --------------------------------------------------------------------------


def test_a_changed_english_text_cell_makes_the_catalogue_stale(tmp_path):
    """Edit one English text cell in a copy of lesson 05: its entry is now
    missing (the new text) and stale (the old one); the German notebook no
    longer matches; after the catalogue is updated, all is in step again."""
    source = next(p for p in NOTEBOOKS if p.name.startswith("05_"))
    english = _read(source)
    index = next(i for i, c in enumerate(english.cells)
                 if c.cell_type == "markdown" and c.source.startswith("## Blending functions"))
    old = english.cells[index].source
    english.cells[index].source = old.replace("gives the weights", "gives the four weights")
    copy_path = tmp_path / source.name
    nbformat.write(english, copy_path)
    entries = read_po(translations.catalogue_path(source))

    problems = translations.catalogue_problems(translations.text_units(copy_path), entries,
                                               "05_bspline.po")
    assert problems == [
        f"05_bspline.po: no entry for 05_bspline.ipynb:{index}, which reads '## Blending "
        "functions' (a changed or new English text)",
        "05_bspline.po: stale entry: its English text '## Blending functions' is in no text "
        "cell any more",
    ]
    german = _read(translations.german_path(source))
    assert translations.edition_differences(english, german, _table(source)) == [
        f"cell {index}: the English text has no translation"]

    merged = translations.merge(
        {text: [where] for where, text in translations.text_units(copy_path)}, entries)
    (fuzzy,) = [e for e in merged if e.fuzzy]            # the old German, to be reviewed
    assert fuzzy.msgid == english.cells[index].source and fuzzy.previous == old
    assert translations.catalogue_problems(translations.text_units(copy_path), merged,
                                           "05_bspline.po") == [
        f"05_bspline.po: the entry for 05_bspline.ipynb:{index} is fuzzy (review its German, "
        "then remove the flag)"]
    fuzzy.flags.remove("fuzzy")
    assert translations.catalogue_problems(translations.text_units(copy_path), merged,
                                           "05_bspline.po") == []


def test_an_empty_entry_is_named(tmp_path):
    source = next(p for p in NOTEBOOKS if p.name.startswith("07_"))
    entries = read_po(translations.catalogue_path(source))
    entries[3].msgstr = ""
    problems = translations.catalogue_problems(translations.text_units(source), entries, "07.po")
    assert len(problems) == 1 and problems[0].endswith("has no German yet")


def test_a_changed_code_cell_is_named():
    """A German notebook whose code differs from the English one by one
    character fails, naming the cell."""
    source = next(p for p in NOTEBOOKS if p.name.startswith("00_"))
    english, german = _read(source), _read(translations.german_path(source))
    changed = copy.deepcopy(german)
    index = next(i for i, c in enumerate(changed.cells) if c.cell_type == "code" and i > 2)
    changed.cells[index].source = changed.cells[index].source.replace("t = 0.3", "t = 0.4")
    assert changed.cells[index].source != german.cells[index].source
    (problem,) = translations.edition_differences(english, changed, _table(source))
    assert problem.startswith(f"cell {index}: the German code cell differs from the English one")
    dropped = copy.deepcopy(german)
    del dropped.cells[index]
    (problem,) = translations.edition_differences(english, dropped, _table(source))
    assert problem.startswith("the cells differ in kind or number")


def test_a_german_text_cell_not_from_the_catalogue_is_named():
    source = next(p for p in NOTEBOOKS if p.name.startswith("01_"))
    english, german = _read(source), _read(translations.german_path(source))
    german.cells[0].source += " (von Hand ergänzt)"
    assert translations.edition_differences(english, german, _table(source)) == [
        "cell 0: the German text is not the catalogue's (run scripts/translations.py build)"]


def test_the_build_keeps_outputs_only_while_the_code_is_the_same():
    source = next(p for p in NOTEBOOKS if p.name.startswith("03_"))
    english, previous = _read(source), _read(translations.german_path(source))
    rebuilt = translations.german_notebook(english, _table(source), previous)
    assert rebuilt == previous
    english.cells[2].source += "\n"
    fresh = translations.german_notebook(english, _table(source), previous)
    assert all(not c.outputs and c.execution_count is None
               for c in fresh.cells if c.cell_type == "code")


# --------------------------------------------------------------------------
# Links, pictures, the precision sentences
# --------------------------------------------------------------------------

_LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)|<img[^>]*\bsrc=\"([^\"]+)\"")


def _local_targets(markdown: str) -> list[str]:
    found = [a or b for a, b in _LINK.findall(markdown)]
    return [t for t in found if not re.match(r"[a-z]+:|#", t)]


@pytest.mark.parametrize("folder", [LESSONS, GERMAN], ids=["en", "de"])
def test_every_link_and_picture_resolves_from_its_folder(folder):
    """Links to the neighbouring lessons, the glossary and the pictures
    (``../media/`` from lessons/de/) point at files that exist; the German
    lessons link to the German ones."""
    checked = 0
    for path in [*sorted(folder.glob("[0-9][0-9]_*.ipynb")), folder / "glossary.md"]:
        texts = ([c.source for c in _read(path).cells if c.cell_type == "markdown"]
                 if path.suffix == ".ipynb" else [path.read_text(encoding="utf-8")])
        for text in texts:
            for target in _local_targets(text):
                resolved = (path.parent / target.split("#")[0]).resolve()
                assert resolved.exists(), f"{path.name}: {target}"
                assert resolved.parent in (folder, folder.parent / "media", LESSONS / "media"), (
                    f"{path.name}: {target} leaves the edition")
                checked += 1
    assert checked > 30


def test_the_german_promise_of_lesson_00_states_the_rule_of_the_checks():
    """As in English (test_exercises_precision): the rule in lesson 00 is the
    rule the checks apply, in the German of the strings table."""
    def normal(text: str) -> str:
        return " ".join(text.split()).lower()

    language.set_language("de")
    try:
        from splinekit.exercises import rule

        german_rule = normal(rule())
    finally:
        language.set_language(None)
    promise = [c.source for c in _read(GERMAN / "00_start_here.ipynb").cells
               if c.cell_type == "markdown" and "## So funktionieren die Aufgaben" in c.source]
    assert len(promise) == 1 and german_rule in normal(promise[0])
