"""splinekit's language: the rule that chooses it, the one table of German
strings (complete, and its check fails where it should), and what students
read in German: self-check answers and the words in figures."""

from __future__ import annotations

import importlib.util
import pathlib

import matplotlib.pyplot as plt
import numpy as np
import pytest
from babel.messages.pofile import read_po as babel_read_po

import splinekit as sk
from splinekit import language
from splinekit._po import Entry, read_po, write_po
from splinekit.exercises import lesson00, lesson05, rule
from splinekit.notebook import translate_figure

ROOT = pathlib.Path(__file__).resolve().parent.parent
# an animation built and never played warns when it is collected
pytestmark = pytest.mark.filterwarnings("ignore:Animation was deleted without rendering")


def _translations():
    spec = importlib.util.spec_from_file_location("translations",
                                                  ROOT / "scripts" / "translations.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


translations = _translations()


@pytest.fixture(autouse=True)
def automatic_language(monkeypatch, tmp_path):
    """Each test starts with the automatic rule, no environment variable,
    in a folder without a marker file."""
    monkeypatch.delenv(language.ENVIRONMENT, raising=False)
    monkeypatch.chdir(tmp_path)
    sk.set_language(None)
    yield
    sk.set_language(None)


@pytest.fixture
def german():
    sk.set_language("de")


# --------------------------------------------------------------------------
# The rule
# --------------------------------------------------------------------------


def test_english_without_any_setting():
    assert sk.get_language() == "en"


def test_the_folder_marker_then_the_environment_then_set_language(monkeypatch, tmp_path):
    (tmp_path / language.MARKER).write_text("de\n")
    assert sk.get_language() == "de"                   # rule 3: the folder
    monkeypatch.setenv(language.ENVIRONMENT, "en")
    assert sk.get_language() == "en"                   # rule 2 beats the folder
    sk.set_language("de")
    assert sk.get_language() == "de"                   # rule 1 beats both
    sk.set_language(None)
    assert sk.get_language() == "en"                   # back to the automatic rule
    monkeypatch.delenv(language.ENVIRONMENT)
    assert sk.get_language() == "de"


def test_the_german_lessons_folder_is_german(monkeypatch):
    monkeypatch.chdir(ROOT / "lessons" / "de")
    assert sk.get_language() == "de"
    monkeypatch.chdir(ROOT / "lessons")
    assert sk.get_language() == "en"


@pytest.mark.parametrize("bad", ["fr", "", "deutsch", 3, None])
def test_set_language_refuses_what_it_does_not_speak(bad):
    if bad is None:
        sk.set_language(bad)                           # None is the automatic rule
        return
    with pytest.raises(ValueError, match="language must be one of en, de"):
        sk.set_language(bad)


def test_a_bad_environment_value_or_marker_is_named(monkeypatch, tmp_path):
    monkeypatch.setenv(language.ENVIRONMENT, "klingon")
    with pytest.raises(ValueError, match="SPLINEKIT_LANGUAGE must be one of en, de"):
        sk.get_language()
    monkeypatch.delenv(language.ENVIRONMENT)
    (tmp_path / language.MARKER).write_text("fr")
    with pytest.raises(ValueError, match="splinekit-language must be one of"):
        sk.get_language()


# --------------------------------------------------------------------------
# text(), translate(), sentence()
# --------------------------------------------------------------------------


def test_text_is_the_english_default_with_its_fields():
    assert language.text("✓ {name}: correct.", name="Exercise 1") == "✓ Exercise 1: correct."
    assert language.text("no such entry {x}", x=2) == "no such entry 2"


def test_text_in_german_keeps_other_braces(german):
    assert language.text("✓ {name}: correct.", name="Aufgabe 1") == "✓ Aufgabe 1: richtig."
    assert (language.text("r_i(1) = (p_{i+1} + 4 p_{i+2} + p_{i+3}) / 6")
            == "r_i(1) = (p_{i+1} + 4 p_{i+2} + p_{i+3}) / 6")
    assert language.text("a text without an entry") == "a text without an entry"


def test_translate_exact_patterns_nested_and_neutral(german):
    assert language.translate("keys") == "Keys"
    assert language.translate("path (linear)") == "Pfad (linear)"   # a field, translated too
    assert language.translate("path (words nobody translated)") is None
    assert language.translate("t = 0.25") == "t = 0.25"           # no words: itself
    assert language.translate("$p_3$") == "$p_3$"
    assert language.translate("words nobody translated") is None
    with language.used_entries() as used:
        language.translate("camera path (linear)")
    assert used == {"camera path ({interpolation})", "linear"}   # the field's entry too


def test_a_field_named_twice_matches_the_same_text_twice(german):
    wanted = "werten Sie bei t = 0.25 aus: u = sk.power_basis(0.25)."
    assert language.translate("evaluate at t = 0.25: u = sk.power_basis(0.25).") == wanted
    assert language.translate("evaluate at t = 0.25: u = sk.power_basis(0.5).") is None


def test_sentence_capitalizes_a_german_sentence_only(german):
    assert language.sentence("berechnen Sie u") == "Berechnen Sie u"
    assert language.sentence("p6 ist eine Nahtstelle") == "p6 ist eine Nahtstelle"
    assert language.sentence("u ist der Parameter") == "u ist der Parameter"
    sk.set_language("en")
    assert language.sentence("compute u") == "compute u"


# --------------------------------------------------------------------------
# What students read
# --------------------------------------------------------------------------


def test_the_self_checks_answer_in_german(german):
    assert lesson00.exercise_1(...).message == (
        "… Aufgabe 1: Ersetzen Sie ... durch Ihre Antwort und führen Sie die Zelle erneut aus.")
    exact = sk.power_basis(lesson00.T) @ sk.M_S.T @ lesson00.POINTS
    assert lesson00.exercise_1(exact).message == "✓ Aufgabe 1: richtig."
    assert lesson00.exercise_1(np.round(exact, 1)).message == (
        "≈ Aufgabe 1: richtig, aber bitte auf 3 Nachkommastellen.")
    wrong = lesson00.exercise_1(sk.power_basis(lesson00.T) @ sk.M_S @ lesson00.POINTS)
    assert wrong.message.startswith("✗ Aufgabe 1: noch nicht. Tipp: Im Code steht die Matrix")
    garbage = lesson05.exercise_3("x")
    assert garbage.message.startswith("✗ Aufgabe 3: noch nicht. Tipp: Geben Sie")
    assert "Nachkommastellen" in lesson05.DECIMALS.sentence
    assert rule().startswith("der exakte Wert")


def test_the_self_checks_answer_in_english_elsewhere():
    assert lesson00.exercise_1(...).message.startswith("… Exercise 1: replace the ...")
    assert lesson05.DECIMALS.sentence == "Give your answer to 3 decimals (more are fine)."


def test_a_figure_speaks_the_language(german):
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1], label="keys")
    ax.plot([0, 1], [1, 0], label="$p_i$")
    ax.legend()
    ax.set_title("words nobody translated")
    ax.set_xlabel("t")
    record = translate_figure(fig)
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["Keys", "$p_i$"]
    assert record == {"entries": ["keys"], "untranslated": ["words nobody translated"]}
    plt.close(fig)
    fig, ax = plt.subplots()
    ax.set_title("keys")
    assert translate_figure(fig, "en") == {"entries": [], "untranslated": []}
    assert ax.get_title() == "keys"
    plt.close(fig)


def test_animation_legends_speak_the_language(german):
    from splinekit import animate

    player = animate.animate_2d(sk.KeyframeAnimation([0.0, 1.0], [[0.0, 0.0], [1.0, 1.0]]),
                                frames=2)
    labels = [t.get_text() for t in player._fig.legends[0].get_texts()]
    assert "Keys" in labels and "x-Achse" in labels


# --------------------------------------------------------------------------
# The table: complete, and its check fails where it should
# --------------------------------------------------------------------------


def _table() -> list[Entry]:
    return read_po(translations.LIBRARY)


def test_every_string_and_figure_word_has_its_german_entry():
    """Every text() of the library and every word in a figure of the German
    lessons has a German entry with the same fields; no entry is fuzzy,
    empty or unused."""
    used, missing = translations.figure_words()
    assert used, "the German lessons recorded no figure words: are they executed?"
    problems = translations.library_problems(_table(), translations.code_strings(), used,
                                             missing)
    assert problems == []


def test_the_table_check_names_what_is_wrong():
    strings = translations.code_strings()
    used, missing = translations.figure_words()
    entries = _table()
    by = {e.msgid: e for e in entries}
    del by["keys"]                                             # a missing entry
    by["trail"].flags.append("fuzzy")                          # a fuzzy one
    by["{count} decimals"].msgstr = "{n} Nachkommastellen"     # a field renamed
    by["a text the library does not use"] = Entry("a text the library does not use", "x")
    problems = translations.library_problems(list(by.values()), strings, used,
                                             {**missing, "shown, not translated": ["x"]})
    assert problems == [
        "de.po: no entry for 'keys' (splinekit/animate.py)",
        "de.po: a fuzzy entry for 'trail' (splinekit/animate.py)",
        "de.po: no German for the figure text 'shown, not translated' (x)",
        "de.po: the German of '{count} decimals' has the fields ['n'], the English ['count']",
        "de.po: stale entry 'a text the library does not use': no text() call and no figure "
        "of a German lesson uses it",
    ]


def test_text_with_a_computed_message_cannot_be_checked(tmp_path):
    package = tmp_path / "package"
    package.mkdir()
    (package / "module.py").write_text('from x import text\nname = "a"\ntext(f"{name}")\n')
    with pytest.raises(ValueError, match=r"module.py:3: text\(\) needs a string literal"):
        translations.code_strings(package)


# --------------------------------------------------------------------------
# The .po format
# --------------------------------------------------------------------------


def test_po_files_round_trip_and_read_as_gettext_reads_them(tmp_path):
    entries = [
        Entry("# A cell\n\nwith \"quotes\", a \\ backslash\tand a tab",
              "# Eine Zelle\n\nmit „Anführungszeichen“", references=["00.ipynb:3"]),
        Entry("changed English", "alte Übersetzung", flags=["fuzzy"], previous="old English"),
        Entry("gone", "weg", obsolete=True),
    ]
    path = tmp_path / "x.po"
    write_po(path, entries, "de", "a title")
    back = read_po(path)
    assert back == entries
    with path.open("rb") as handle:
        catalog = babel_read_po(handle)
    read = {m.id: (m.string, m.fuzzy) for m in catalog if m.id}
    assert read == {entries[0].msgid: (entries[0].msgstr, False),
                    "changed English": ("alte Übersetzung", True)}
    assert [m.id for m in catalog.obsolete.values()] == ["gone"]


def test_every_committed_catalogue_reads_the_same_with_gettext_tools():
    for path in [translations.LIBRARY, *sorted(translations.CATALOGUES.glob("*.po"))]:
        with path.open("rb") as handle:
            theirs = {m.id: m.string for m in babel_read_po(handle) if m.id}
        ours = {e.msgid: e.msgstr for e in read_po(path) if not e.obsolete}
        assert ours == theirs, path.name
