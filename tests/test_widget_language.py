"""The live figures in German: every word a figure shows has its German.

Each of the six widgets is made under German; every text it shows (the
matplotlib texts of its figure: axis labels, titles, legends, text
artists; the page's control labels and options; the readouts' HTML; the
message line; the page's own lines) must be German, i.e. the German of an
entry of ``splinekit/locale/de.po``, or read the same in every language
(:func:`splinekit.language.needs_translation`: numbers, symbols, maths).
A figure made in German stays German when the language changes later.
"""

from __future__ import annotations

import functools
import html.parser
import re

import matplotlib.text
import numpy as np
import pytest

import splinekit as sk
from splinekit import language, widgets


@functools.cache
def _german_patterns() -> tuple[frozenset[str], tuple[re.Pattern, ...]]:
    """The German texts of the table: exact ones, and patterns for those with fields."""
    exact, patterns = set(), []
    for said in language.catalogue("de").values():
        said = said.strip()  # texts are compared without their indent
        if not language.fields(said):
            exact.add(said)
            continue
        patterns.append(language._pattern(said))
    return frozenset(exact), tuple(patterns)


def is_german(shown: str) -> bool:
    """``shown`` reads the same in every language, or is the German of a table
    entry (an entry with fields matches when each field's text is German too)."""
    if not language.needs_translation(shown):
        return True
    exact, patterns = _german_patterns()
    shown = shown.strip()
    if shown in exact:
        return True
    for pattern in patterns:
        match = pattern.match(shown)
        if match and all(is_german(part) for part in match.groupdict().values()):
            return True
    return False


class _Chunks(html.parser.HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.chunks: list[str] = []

    def handle_data(self, data: str) -> None:
        if data.strip():
            self.chunks.append(data.strip())


def html_texts(value: str) -> list[str]:
    """The texts between the tags of ``value``."""
    parser = _Chunks()
    parser.feed(value)
    parser.close()
    return parser.chunks


def shown_texts(figure) -> dict[str, str]:
    """Every text the figure shows -> where: figure texts, controls, readouts,
    the message line, the page's own lines."""
    found: dict[str, str] = {}
    for artist in figure.figure.findobj(matplotlib.text.Text):
        if artist.get_text().strip():
            found.setdefault(artist.get_text(), f"figure text {type(artist).__name__}")
    for spec in figure.page.controls:
        where = f"control {spec['name']!r}"
        if spec.get("label"):
            found.setdefault(spec["label"], where + " label")
        for option in spec.get("options") or []:
            found.setdefault(option, where + " option")
    for name, value in figure.page.values.items():
        if isinstance(value, str):  # a readout's HTML
            for chunk in html_texts(value):
                found.setdefault(chunk, f"readout {name!r}")
    if figure.message:
        found.setdefault(figure.message, "message line")
    for said in figure.page.words.values():
        found.setdefault(said, "page line")
    return found


@pytest.fixture
def german():
    sk.set_language("de")
    yield
    sk.set_language(None)


def test_is_german_tells_german_from_english(german):
    assert is_german("Kurve") and is_german("t = 0.25") and is_german("$p_3$")
    assert is_german("C² an jeder Nahtstelle") and is_german("B-Spline (M_S) nimmt "
                                                             "mindestens 4 Punkte, nicht 3")
    assert not is_german("curve") and not is_german("C² at every joint")
    assert not is_german("B-spline (M_S) nimmt mindestens 4 Punkte, nicht 3")  # a field


def _curve_editor():
    editor = widgets.CurveEditor(kind="bezier-spline",
                                 overlays=widgets.CurveEditor.OVERLAYS)
    assert not editor.remove_point(1)                 # a handle alone: refused
    return editor


def _motion_editor():
    motion = widgets.MotionCurveEditor()
    motion.move_key(0, [0.9, 0.99])                   # held between its neighbours
    assert "monoton" in motion.message
    return motion


FIGURES = {
    "CurveEditor": _curve_editor,
    "BlendingExplorer": widgets.BlendingExplorer,
    "SamplingComparison": widgets.SamplingComparison,
    "ArcLengthExplorer": widgets.ArcLengthExplorer,
    "MotionCurveEditor": _motion_editor,
    "CameraPath": widgets.CameraPath,
}


@pytest.mark.parametrize("name", list(FIGURES))
def test_every_text_of_a_german_figure_is_german(german, name):
    figure = FIGURES[name]()
    try:
        shown = shown_texts(figure)
        worded = [text for text in shown if language.needs_translation(text)]
        assert len(worded) >= 3, shown                # the check has words to check
        english = {text: where for text, where in shown.items() if not is_german(text)}
        assert english == {}
    finally:
        figure.close()


def test_the_german_words_the_lessons_name(german):
    editor = widgets.CurveEditor(kind="b-spline")
    try:
        kind = next(spec for spec in editor.page.controls if spec["name"] == "kind")
        assert kind["label"] == "Kurve"
        assert kind["options"][kind["options"].index("B-Spline (M_S)")] == "B-Spline (M_S)"
        assert editor.controls["kind"].value == "b-spline"    # the values stay the keys
        assert editor.text.get_text() == "C² an jeder Nahtstelle (bis zur 2. Ableitung geprüft)"
    finally:
        editor.close()
    table = widgets.ArcLengthExplorer()
    try:
        chunks = html_texts(table.page.values["table"])
        assert "Bogenlänge s" in chunks and any(c.startswith("besucht #1") for c in chunks)
        assert any(c.startswith("Gewicht w = ") for c in chunks)
        assert table.axes[1].get_ylabel() == "Bogenlänge s"
    finally:
        table.close()


def test_a_figure_made_in_german_stays_german():
    with language.speaking("de"):
        editor = widgets.CurveEditor(points=np.array([[0, 0], [1, 2], [3, 2], [4, 0], [5, 1]]),
                                     kind="b-spline")
        table = widgets.ArcLengthExplorer()
    assert language.get_language() == "en"
    try:
        assert editor.language == "de"
        assert editor.set_kind("catmull-rom")            # an update made in English times
        assert editor.text.get_text() == "C¹ an jeder Nahtstelle"
        editor._page_message({"type": "control", "name": "kind", "value": 3})  # the menu
        assert editor.message == "Bézier-Spline (M_B) nimmt 3k+1 Punkte (4, 7, 10, ...), nicht 5"
        assert editor.state["kind"] == "catmull-rom"
        assert editor.set_kind("b-spline") and editor.remove_point(0)
        assert not editor.remove_point(0)
        assert editor.message == ("B-Spline (M_S) braucht mindestens 4 Punkte: dieser Punkt "
                                  "kann nicht weg")
        assert table.set_distance(1.0)
        assert "Bogenlänge s" in html_texts(table.page.values["table"])
        assert not table.set_distance(-1.0) and table.message.startswith("s muss in [0, ")
    finally:
        editor.close()
        table.close()
    english = widgets.CurveEditor(kind="b-spline")
    try:
        assert english.language == "en"
        assert english.text.get_text() == "C² at every joint (checked to 2nd derivative)"
        kind = next(spec for spec in english.page.controls if spec["name"] == "kind")
        assert "B-spline (M_S)" in kind["options"] and kind["label"] == "curve"
        english_words = [t for t in shown_texts(english) if not is_german(t)]
        assert "curve" in english_words and len(english_words) >= 5   # the check sees English
    finally:
        english.close()


def test_speaking_restores_the_language_chosen_before():
    sk.set_language("de")
    try:
        with language.speaking("en"):
            assert language.text("curve") == "curve"
        assert language.get_language() == "de"
    finally:
        sk.set_language(None)
    with pytest.raises(ValueError, match="language must be one of en, de"):
        with language.speaking("fr"):
            pass
    assert language.get_language() == "en"
