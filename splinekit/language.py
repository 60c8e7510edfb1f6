"""The language splinekit speaks to students: English, or German.

What a student reads from the library — the answers of the self-checks,
the words in the lessons' figures and animations — comes out in one
language, chosen by the first rule that applies:

1. ``set_language("de")`` (or ``"en"``), when it was called;
2. else the environment variable ``SPLINEKIT_LANGUAGE`` (``de`` or ``en``);
3. else a file ``splinekit-language`` in the current working directory,
   holding the language's code. A notebook's kernel runs in the notebook's
   folder (JupyterLab, nbval and nbclient start it there), so the file in
   ``lessons/de/`` makes the German lessons German without a line of code
   differing from the English ones;
4. else English.

The strings themselves: English stays in the code, where it is used,
written as ``text("✓ {name}: correct.", name=name)``. The English text is
the key (gettext's ``msgid``) of one table of translations,
``splinekit/locale/de.po``; a text without a German entry shows in English.
A changed English text therefore has no entry until its German is updated,
and the tests name every such text. Adding a language is adding a
``locale/<code>.po`` and its code to :data:`LANGUAGES`.

Besides :func:`text`, which code calls, :func:`translate` finds the
German for a text already written, for instance a title that a lesson's
code set on a figure (:func:`splinekit.notebook.static` translates the
figures it shows). Such entries may hold fields, ``"{count} points"``,
which then match any text in their place.
"""

from __future__ import annotations

import contextlib
import functools
import os
import pathlib
import re
from collections.abc import Iterator

from ._po import read_po

__all__ = ["LANGUAGES", "ENVIRONMENT", "MARKER", "set_language", "get_language", "speaking", "text",
           "translate", "catalogue", "fields", "needs_translation", "used_entries", "sentence"]

#: The languages splinekit speaks; English is the default and the source.
LANGUAGES = ("en", "de")
#: The environment variable of rule 2.
ENVIRONMENT = "SPLINEKIT_LANGUAGE"
#: The file of rule 3, looked for in the current working directory.
MARKER = "splinekit-language"
#: Where the tables of translations live: ``<code>.po`` per language.
LOCALE = pathlib.Path(__file__).resolve().parent / "locale"

_chosen: str | None = None
#: Open :func:`used_entries` records: each collects the entries translate() uses.
_recording: list[set[str]] = []
_FIELD = re.compile(r"\{([A-Za-z_]\w*)\}")
#: Letters outside $...$ maths: a text with a word of two letters needs a translation.
_MATH = re.compile(r"\$[^$]*\$")
_WORD = re.compile(r"[^\W\d_]{2,}")


def _checked(language: object, source: str) -> str:
    if not isinstance(language, str) or language.strip().lower() not in LANGUAGES:
        raise ValueError(f"{source} must be one of {', '.join(LANGUAGES)}, got {language!r}")
    return language.strip().lower()


def set_language(language: str | None) -> None:
    """Choose the language of what splinekit shows: ``"en"`` or ``"de"``.

    Parameters
    ----------
    language : str or None
        ``"en"`` (English) or ``"de"`` (German); ``None`` goes back to the
        automatic choice (environment variable, then the folder's
        ``splinekit-language`` file, then English; see :func:`get_language`).

    Raises
    ------
    ValueError
        If ``language`` is not one of :data:`LANGUAGES` or ``None``.

    Examples
    --------
    >>> import splinekit as sk
    >>> sk.set_language("de"); sk.get_language()
    'de'
    >>> sk.set_language(None)
    """
    global _chosen
    _chosen = None if language is None else _checked(language, "language")


@contextlib.contextmanager
def speaking(language: str) -> Iterator[str]:
    """Speak ``language`` inside the ``with`` block, then what was chosen before.

    A live figure keeps the language it was made in: what it writes later
    (readouts, messages) is written inside ``speaking(figure.language)``.

    Parameters
    ----------
    language : str
        ``"en"`` or ``"de"``.

    Raises
    ------
    ValueError
        If ``language`` is not one of :data:`LANGUAGES`.

    Examples
    --------
    >>> from splinekit.language import speaking, text
    >>> with speaking("de"):
    ...     text("curve")
    'Kurve'
    """
    global _chosen
    before, _chosen = _chosen, _checked(language, "language")
    try:
        yield _chosen
    finally:
        _chosen = before


def get_language() -> str:
    """The language splinekit speaks now: ``"en"`` or ``"de"``.

    The first rule that applies decides:

    1. the language given to :func:`set_language`;
    2. else the environment variable ``SPLINEKIT_LANGUAGE``;
    3. else the first word of a file ``splinekit-language`` in the current
       working directory (a notebook's kernel runs in the notebook's folder,
       so ``lessons/de/splinekit-language`` makes the German lessons German);
    4. else ``"en"``.

    Raises
    ------
    ValueError
        If the environment variable or the file names a language splinekit
        does not speak.
    """
    if _chosen is not None:
        return _chosen
    value = os.environ.get(ENVIRONMENT, "").strip()
    if value:
        return _checked(value, f"the environment variable {ENVIRONMENT}")
    try:
        marker = pathlib.Path.cwd() / MARKER
        content = marker.read_text(encoding="utf-8").split() if marker.is_file() else []
    except OSError:  # no working directory any more, or an unreadable file
        content = []
    if content:
        return _checked(content[0], f"the file {marker}")
    return "en"


@functools.cache
def catalogue(language: str) -> dict[str, str]:
    """English text -> translation, the table of ``language``
    (``locale/<language>.po``; empty for English). Fuzzy and empty entries
    are left out: their English shows until they are translated."""
    language = _checked(language, "language")
    path = LOCALE / f"{language}.po"
    if language == "en" or not path.is_file():
        return {}
    return {e.msgid: e.msgstr for e in read_po(path) if e.translated}


def text(message: str, /, **fields: object) -> str:
    """``message`` in the current language, with its fields filled in.

    Parameters
    ----------
    message : str
        The English text, the key of the table. ``{name}`` marks a field.
    **fields
        The values of the fields: each ``{name}`` of the text (English or
        translated) is replaced by ``str(fields[name])``; other braces stay
        as they are (``p_{i+1}`` is no field).

    Returns
    -------
    str
        The translation when the current language has one, else the English.

    Examples
    --------
    >>> from splinekit.language import set_language, text
    >>> set_language("de"); text("✓ {name}: correct.", name="Aufgabe 1")
    '✓ Aufgabe 1: richtig.'
    >>> set_language(None)
    """
    language = get_language()
    template = catalogue(language).get(message, message) if language != "en" else message
    return _fill(template, fields) if fields else template


def _fill(template: str, fields: dict[str, object]) -> str:
    """``template`` with each ``{name}`` of ``fields`` replaced; other braces stay."""
    return _FIELD.sub(lambda m: str(fields[m.group(1)]) if m.group(1) in fields
                      else m.group(0), template)


_LOWER_WORD = re.compile(r"[^\W\d_A-Z]{2,}\b")


def sentence(value: str) -> str:
    """``value`` as the start of a sentence after a colon: in German such a
    sentence begins with a capital letter (``"Tipp: Berechnen Sie ..."``),
    in English it need not. A first word of one letter or with digits is a
    symbol (``"p6 ist ..."``, ``"u ist ..."``) and stays as it is."""
    if get_language() == "de" and _LOWER_WORD.match(value) and value[0].islower():
        return value[0].upper() + value[1:]
    return value


def fields(message: str) -> set[str]:
    """The names of the fields of ``message``: ``{"count"}`` for ``"{count} points"``."""
    return set(_FIELD.findall(message))


def needs_translation(value: str) -> bool:
    """True when ``value`` holds words (two letters or more outside ``$...$``
    maths); ``"t = 0.25"``, ``"$p_3$"`` or ``"|z(t)|"`` read the same in
    every language."""
    return bool(_WORD.search(_MATH.sub("", value)))


@functools.cache
def _patterns(language: str) -> list[tuple[str, re.Pattern, str]]:
    """The entries with fields, as patterns that match a finished text:
    (English entry, pattern, translation), most fixed text first."""
    found = [(english, _pattern(english), translated)
             for english, translated in catalogue(language).items() if fields(english)]
    found.sort(key=lambda item: -len(_FIELD.sub("", item[0])))
    return found


def _pattern(entry: str) -> re.Pattern:
    """A text with fields as a pattern that matches it filled in: each field
    any text, a field named twice the same text twice."""
    seen: set[str] = set()
    regex = ""
    for i, part in enumerate(_FIELD.split(entry)):
        if i % 2 == 0:
            regex += re.escape(part)
        else:
            regex += f"(?P={part})" if part in seen else f"(?P<{part}>.+?)"
            seen.add(part)
    return re.compile(regex + r"\Z", re.DOTALL)


@contextlib.contextmanager
def used_entries() -> Iterator[set[str]]:
    """Collect the table entries (English texts) that :func:`translate`
    uses inside the ``with`` block, into the set it yields."""
    used: set[str] = set()
    _recording.append(used)
    try:
        yield used
    finally:
        _recording.remove(used)


def _note(entry: str) -> None:
    for used in _recording:
        used.add(entry)


def translate(value: str, language: str | None = None) -> str | None:
    """The translation of a finished text, or None when the table has none.

    ``value`` is looked up as it is; else it is matched against the
    entries with fields (``"{count} points"`` matches ``"13 points"``), and
    each field's text is translated in turn when it holds words. A text
    without words (:func:`needs_translation`) is its own translation.

    Parameters
    ----------
    value : str
        The text, e.g. a figure's title.
    language : str, optional
        Default the current language (:func:`get_language`).

    Examples
    --------
    >>> from splinekit.language import translate
    >>> translate("13 points", "de"), translate("t = 0.25", "de")
    ('13 Punkte', 't = 0.25')
    """
    language = get_language() if language is None else _checked(language, "language")
    if language == "en" or not needs_translation(value):
        return value
    table = catalogue(language)
    if value in table:
        _note(value)
        return table[value]
    for english, pattern, translated in _patterns(language):
        match = pattern.match(value)
        if match is None:
            continue
        fields = {}
        for name, part in match.groupdict().items():
            inner = translate(part, language)
            if inner is None:
                break
            fields[name] = inner
        else:
            _note(english)
            return _fill(translated, fields)
    english = _original(value, language)
    if english is not None:  # written in the language already (text() at the time)
        _note(english)
        return value
    return None


@functools.cache
def _translations(language: str) -> tuple[dict[str, str], list[tuple[str, re.Pattern]]]:
    """The table read backwards: translation -> English entry, and the
    entries with fields as patterns over their translation."""
    table = catalogue(language)
    exact = {translated: english for english, translated in table.items()}
    found = [(english, _pattern(translated))
             for english, translated in table.items() if fields(translated)]
    found.sort(key=lambda item: -len(_FIELD.sub("", item[0])))
    return exact, found


def _original(value: str, language: str) -> str | None:
    """The English entry whose translation ``value`` is (its fields in the
    language too), or None."""
    exact, patterns = _translations(language)
    if value in exact:
        return exact[value]
    for english, pattern in patterns:
        match = pattern.match(value)
        if match is not None and all(translate(part, language) is not None
                                     for part in match.groupdict().values()):
            return english
    return None
