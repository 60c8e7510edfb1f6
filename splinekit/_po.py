"""Translation catalogues in gettext's ``.po`` format: read and write.

One entry maps an English text (``msgid``) to its translation
(``msgstr``). The subset of the format used here: translator comments
(``# ...``), references (``#: where``), flags (``#, fuzzy``), the previous
English text of a fuzzy entry (``#| msgid ...``), and obsolete entries
(``#~ ...``), which are read and kept but translate nothing. The same files
open in any gettext tool (Poedit, Sphinx's i18n, ``msgfmt --check``).

Strings are written one source line per ``.po`` line (``"...\\n"``), never
re-wrapped, so a changed line of an English text is one changed line of
the catalogue.
"""

from __future__ import annotations

import pathlib
from dataclasses import dataclass, field

__all__ = ["Entry", "read_po", "write_po", "escape", "unescape"]

_ESCAPES = {"\\": "\\\\", '"': '\\"', "\n": "\\n", "\t": "\\t", "\r": "\\r"}
_UNESCAPES = {"\\": "\\", '"': '"', "n": "\n", "t": "\t", "r": "\r"}


@dataclass
class Entry:
    """One message of a catalogue: an English text and its translation."""

    msgid: str
    msgstr: str = ""
    flags: list[str] = field(default_factory=list)
    comments: list[str] = field(default_factory=list)
    references: list[str] = field(default_factory=list)
    previous: str | None = None
    obsolete: bool = False

    @property
    def fuzzy(self) -> bool:
        """Marked for review: the English text changed since it was translated."""
        return "fuzzy" in self.flags

    @property
    def translated(self) -> bool:
        """Has a translation that is not marked fuzzy."""
        return bool(self.msgstr) and not self.fuzzy and not self.obsolete


def escape(value: str) -> str:
    """``value`` as the inside of a ``.po`` string literal."""
    return "".join(_ESCAPES.get(c, c) for c in value)


def unescape(literal: str) -> str:
    """The text of one ``.po`` string literal's inside."""
    out, i = [], 0
    while i < len(literal):
        c = literal[i]
        if c == "\\" and i + 1 < len(literal):
            following = literal[i + 1]
            if following not in _UNESCAPES:
                raise ValueError(f"unknown escape \\{following} in {literal!r}")
            out.append(_UNESCAPES[following])
            i += 2
        else:
            out.append(c)
            i += 1
    return "".join(out)


def _literal(line: str, where: str) -> str:
    line = line.strip()
    if len(line) < 2 or line[0] != '"' or line[-1] != '"':
        raise ValueError(f"{where}: expected a quoted string, got {line!r}")
    return unescape(line[1:-1])


def read_po(path: str | pathlib.Path) -> list[Entry]:
    """The entries of a ``.po`` file, the header (empty ``msgid``) left out.

    Raises
    ------
    ValueError
        If a line is not of the format (the message names file and line).
    """
    path = pathlib.Path(path)
    entries: list[Entry] = []
    current: Entry | None = None
    keyword: str | None = None          # the keyword the next continuation extends
    pending = Entry("")                 # comments seen before the next msgid

    def finish() -> None:
        nonlocal current, keyword
        if current is not None and current.msgid:
            entries.append(current)
        current, keyword = None, None

    for number, raw in enumerate(path.read_text(encoding="utf-8").splitlines(), start=1):
        where = f"{path.name}:{number}"
        line = raw.strip()
        obsolete = line.startswith("#~")
        if obsolete:
            line = line[2:].strip()
        if not line:
            finish()
            continue
        if line.startswith("#|"):
            body = line[2:].strip()
            if body.startswith("msgid "):
                pending.previous = _literal(body[6:], where)
            elif body.startswith('"'):
                pending.previous = (pending.previous or "") + _literal(body, where)
            continue
        if line.startswith("#"):
            if current is not None and keyword == "msgstr":
                finish()
            if line.startswith("#,"):
                pending.flags += [f.strip() for f in line[2:].split(",") if f.strip()]
            elif line.startswith("#:"):
                pending.references += line[2:].split()
            elif line.startswith("#."):
                pending.comments.append(line[2:].strip())
            else:
                pending.comments.append(line[1:].strip())
            continue
        if line.startswith("msgid "):
            finish()
            current = Entry(_literal(line[6:], where), flags=pending.flags,
                            comments=pending.comments, references=pending.references,
                            previous=pending.previous, obsolete=obsolete)
            pending, keyword = Entry(""), "msgid"
        elif line.startswith("msgstr "):
            if current is None:
                raise ValueError(f"{where}: msgstr without a msgid")
            current.msgstr, keyword = _literal(line[7:], where), "msgstr"
        elif line.startswith('"'):
            if current is None or keyword is None:
                raise ValueError(f"{where}: a string outside any msgid or msgstr")
            setattr(current, keyword, getattr(current, keyword) + _literal(line, where))
        else:
            raise ValueError(f"{where}: not a line of a .po file: {raw!r}")
    finish()
    return entries


def _string(keyword: str, value: str, prefix: str = "") -> list[str]:
    lines = value.splitlines(keepends=True)
    if len(lines) <= 1:
        return [f'{prefix}{keyword} "{escape(value)}"']
    return [f'{prefix}{keyword} ""'] + [f'{prefix}"{escape(line)}"' for line in lines]


HEADER = (
    'msgid ""\n'
    'msgstr ""\n'
    '"Project-Id-Version: splinekit\\n"\n'
    '"MIME-Version: 1.0\\n"\n'
    '"Content-Type: text/plain; charset=UTF-8\\n"\n'
    '"Content-Transfer-Encoding: 8bit\\n"\n'
    '"Language: {language}\\n"\n'
)


def write_po(path: str | pathlib.Path, entries: list[Entry], language: str,
             title: str = "") -> None:
    """Write ``entries`` to a ``.po`` file with a UTF-8 header for ``language``."""
    out = [f"# {line}".rstrip() for line in title.splitlines()]
    out.append(HEADER.format(language=language))
    for entry in entries:
        prefix = "#~ " if entry.obsolete else ""
        block = [f"# {c}".rstrip() for c in entry.comments]
        if entry.references:
            block.append("#: " + " ".join(entry.references))
        if entry.flags:
            block.append("#, " + ", ".join(entry.flags))
        if entry.previous is not None:
            block += _string("msgid", entry.previous, "#| ")
        block += _string("msgid", entry.msgid, prefix)
        block += _string("msgstr", entry.msgstr, prefix)
        out.append("\n".join(block) + "\n")
    pathlib.Path(path).write_text("\n".join(out), encoding="utf-8")
