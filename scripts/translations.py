"""The German edition of the lessons, from the English ones and catalogues.

    python scripts/translations.py check            # what is missing or stale (exit 1 if any)
    python scripts/translations.py update           # refresh the catalogues from the English
    python scripts/translations.py build [NN ...]   # write lessons/de/ from English + catalogues
    python scripts/translations.py build --execute  # ... and run the lessons that need it

One source: the English lessons (``lessons/NN_*.ipynb``, ``lessons/glossary.md``).
Their text is translated in one gettext catalogue per lesson,
``lessons/locale/de/NN_*.po``: each entry's ``msgid`` is one English
markdown cell exactly (a block of the glossary), its ``msgstr`` the German.
``build`` writes ``lessons/de/NN_*.ipynb``: the German text cells, the
English code cells byte for byte, and outputs from running the German
notebook (in ``lessons/de/``, whose ``splinekit-language`` file makes
splinekit answer in German). Outputs of a previous German run are kept when
the code cells did not change; otherwise the notebook is written without
outputs and must be run (``--execute``, or ``scripts/run_lessons.py``).

The words splinekit itself shows (self-check answers, words in figures)
are in ``splinekit/locale/de.po``, keyed by the English text the same way:
``update`` adds every ``text("...")`` of the library and every figure word
that the executed German lessons recorded without a translation.

``update`` works like gettext's ``msgmerge``: a new English text gets an
entry, with the German of the most similar old text marked ``fuzzy`` (to be
reviewed; the old English stays beside it as ``#| msgid``) or empty; an
entry whose English is gone becomes obsolete (``#~``). ``check`` and the
tests (``tests/test_german_edition.py``) name every entry that is missing,
empty, fuzzy or stale; ``build`` refuses while there are any.
"""

from __future__ import annotations

import argparse
import ast
import copy
import difflib
import pathlib
import sys
from collections.abc import Iterable

import nbformat

ROOT = pathlib.Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from splinekit._po import Entry, read_po, write_po  # noqa: E402
from splinekit.language import MARKER, fields  # noqa: E402

LESSONS = ROOT / "lessons"
LANGUAGE = "de"
GERMAN = LESSONS / LANGUAGE
CATALOGUES = LESSONS / "locale" / LANGUAGE
LIBRARY = ROOT / "splinekit" / "locale" / f"{LANGUAGE}.po"
PACKAGE = ROOT / "splinekit"
#: An old entry this similar to a new English text lends it its German, marked fuzzy.
SIMILAR = 0.6
#: The course site (docs/, Sphinx) builds every page under lessons/; the German
#: edition's start page (docs/index.de.md) lists the German lessons and the
#: glossary. The German pages also carry Sphinx's ``orphan`` flag, so that a
#: German page the start page does not list builds without a "not in any
#: toctree" warning. In a notebook it is metadata; a markdown file states it as
#: front matter (which JupyterLab's markdown viewer hides).
ORPHAN = {"orphan": True}
FRONT_MATTER = "---\norphan: true\n---\n\n"
TITLE = ("German edition of {name}: msgid = one English text cell, msgstr = its German.\n"
         "Edit the msgstr; scripts/translations.py update|build (see its docstring).")


# --------------------------------------------------------------------------
# Sources: the English lessons and their text units
# --------------------------------------------------------------------------


def sources() -> list[pathlib.Path]:
    """The English lessons and the glossary, in course order."""
    return sorted(LESSONS.glob("[0-9][0-9]_*.ipynb")) + [LESSONS / "glossary.md"]


def catalogue_path(source: pathlib.Path) -> pathlib.Path:
    return CATALOGUES / f"{source.stem}.po"


def german_path(source: pathlib.Path) -> pathlib.Path:
    return GERMAN / source.name


def markdown_blocks(value: str) -> list[str]:
    """A markdown file's blocks: the text between blank lines, a fenced code
    block kept whole."""
    blocks, current, fenced = [], [], False
    for line in value.splitlines():
        if line.lstrip().startswith("```"):
            fenced = not fenced
        if not line.strip() and not fenced:
            if current:
                blocks.append("\n".join(current))
            current = []
        else:
            current.append(line)
    if current:
        blocks.append("\n".join(current))
    return blocks


def text_units(source: pathlib.Path) -> list[tuple[str, str]]:
    """``(where, English text)`` of each unit a catalogue translates: the
    non-empty markdown cells of a lesson, the blocks of a markdown file;
    ``where`` is ``file:number`` (of the cell or the block, from 0)."""
    if source.suffix == ".md":
        return [(f"{source.name}:{i}", block)
                for i, block in enumerate(markdown_blocks(source.read_text(encoding="utf-8")))]
    notebook = nbformat.read(source, as_version=4)
    return [(f"{source.name}:{i}", cell.source)
            for i, cell in enumerate(notebook.cells)
            if cell.cell_type == "markdown" and cell.source.strip()]


def _first_line(value: str) -> str:
    line = value.strip().splitlines()[0] if value.strip() else ""
    return line if len(line) <= 70 else line[:67] + "..."


# --------------------------------------------------------------------------
# Checking a catalogue against its English source
# --------------------------------------------------------------------------


def catalogue_problems(units: list[tuple[str, str]], entries: list[Entry],
                       name: str) -> list[str]:
    """What keeps ``entries`` from translating exactly ``units``: an English
    text without an entry (changed or new), an entry empty or fuzzy, an
    entry for an English text that is gone (stale). Empty when in step."""
    live = {e.msgid: e for e in entries if not e.obsolete}
    problems = []
    for where, english in units:
        entry = live.get(english)
        if entry is None:
            problems.append(f"{name}: no entry for {where}, which reads "
                            f"{_first_line(english)!r} (a changed or new English text)")
        elif entry.fuzzy:
            problems.append(f"{name}: the entry for {where} is fuzzy (review its German, "
                            "then remove the flag)")
        elif not entry.msgstr.strip():
            problems.append(f"{name}: the entry for {where} has no German yet")
    wanted = {english for _, english in units}
    for entry in live.values():
        if entry.msgid not in wanted:
            problems.append(f"{name}: stale entry: its English text "
                            f"{_first_line(entry.msgid)!r} is in no text cell any more")
    return problems


def problems_of(source: pathlib.Path) -> list[str]:
    """The catalogue problems of one English lesson (or the glossary)."""
    path = catalogue_path(source)
    if not path.is_file():
        return [f"{path.relative_to(ROOT)}: no catalogue (run: scripts/translations.py update)"]
    return catalogue_problems(text_units(source), read_po(path), path.name)


# --------------------------------------------------------------------------
# Building the German edition
# --------------------------------------------------------------------------


def translation_table(entries: Iterable[Entry]) -> dict[str, str]:
    return {e.msgid: e.msgstr for e in entries if e.translated}


def code_sources(notebook: nbformat.NotebookNode) -> list[str]:
    return [c.source for c in notebook.cells if c.cell_type == "code"]


def edition_differences(english: nbformat.NotebookNode, german: nbformat.NotebookNode,
                        table: dict[str, str]) -> list[str]:
    """How ``german`` differs from what :func:`german_notebook` makes of
    ``english`` and ``table``: the cells' kinds and order, each code cell's
    source (byte for byte), each text cell's German. Empty when in step."""
    if [c.cell_type for c in english.cells] != [c.cell_type for c in german.cells]:
        return [f"the cells differ in kind or number: English "
                f"{[c.cell_type[0] for c in english.cells]}, German "
                f"{[c.cell_type[0] for c in german.cells]}"]
    problems = []
    for i, (en, de) in enumerate(zip(english.cells, german.cells, strict=True)):
        if en.cell_type == "code" and en.source != de.source:
            problems.append(f"cell {i}: the German code cell differs from the English one "
                            f"(English {_first_line(en.source)!r}, German "
                            f"{_first_line(de.source)!r})")
        elif en.cell_type == "markdown" and en.source.strip():
            wanted = table.get(en.source)
            if wanted is None:
                problems.append(f"cell {i}: the English text has no translation")
            elif de.source != wanted:
                problems.append(f"cell {i}: the German text is not the catalogue's (run "
                                "scripts/translations.py build)")
    return problems


def german_notebook(english: nbformat.NotebookNode, table: dict[str, str],
                    previous: nbformat.NotebookNode | None = None) -> nbformat.NotebookNode:
    """The German notebook: ``english`` with every markdown cell translated
    by ``table``, the code cells as they are. The outputs of ``previous``
    (an earlier German run) are kept when its code cells are the same;
    otherwise the code cells come without outputs.

    Raises
    ------
    KeyError
        If a markdown cell has no translation in ``table``.
    """
    german = copy.deepcopy(english)
    keep = previous is not None and code_sources(previous) == code_sources(english)
    old_code = [c for c in previous.cells if c.cell_type == "code"] if keep else []
    code_index = 0
    for cell in german.cells:
        if cell.cell_type == "markdown" and cell.source.strip():
            cell.source = table[cell.source]
        elif cell.cell_type == "code":
            if keep:
                cell.outputs = copy.deepcopy(old_code[code_index].outputs)
                cell.execution_count = old_code[code_index].execution_count
            else:
                cell.outputs, cell.execution_count = [], None
            code_index += 1
    if keep:
        german.metadata = copy.deepcopy(previous.metadata)
    german.metadata.update(ORPHAN)
    return german


def german_markdown(english: str, table: dict[str, str]) -> str:
    """A markdown file in German, block by block (after the front matter)."""
    return FRONT_MATTER + "\n\n".join(table[block] for block in markdown_blocks(english)) + "\n"


def build(source: pathlib.Path) -> bool:
    """Write the German edition of ``source``; True when it must be run
    (its code changed, so its outputs were dropped)."""
    problems = problems_of(source)
    if problems:
        raise SystemExit("\n".join(problems + ["(nothing written: fix the catalogue first)"]))
    table = translation_table(read_po(catalogue_path(source)))
    target = german_path(source)
    GERMAN.mkdir(exist_ok=True)
    (GERMAN / MARKER).write_text(f"{LANGUAGE}\n", encoding="utf-8")
    if source.suffix == ".md":
        target.write_text(german_markdown(source.read_text(encoding="utf-8"), table),
                          encoding="utf-8")
        return False
    english = nbformat.read(source, as_version=4)
    previous = nbformat.read(target, as_version=4) if target.is_file() else None
    german = german_notebook(english, table, previous)
    nbformat.write(german, target)
    return previous is None or code_sources(previous) != code_sources(english)


# --------------------------------------------------------------------------
# The library's table: splinekit/locale/de.po
# --------------------------------------------------------------------------


def _constants(tree: ast.Module) -> dict[str, str]:
    """Module-level string constants (``RULE = "..."``)."""
    found = {}
    for node in tree.body:
        if (isinstance(node, ast.Assign) and len(node.targets) == 1
                and isinstance(node.targets[0], ast.Name)
                and isinstance(node.value, ast.Constant) and isinstance(node.value.value, str)):
            found[node.targets[0].id] = node.value.value
    return found


def code_strings(package: pathlib.Path = PACKAGE) -> dict[str, list[str]]:
    """English text -> where it is used, for every ``text(...)`` call of the
    library whose message is a string literal or a module-level constant.

    Raises
    ------
    ValueError
        If a ``text(...)`` call's message is anything else (an f-string, a
        variable): the table could not be checked for it.
    """
    found: dict[str, list[str]] = {}
    for path in sorted(package.rglob("*.py")):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        constants = _constants(tree)
        where = str(path.relative_to(package.parent))
        for node in ast.walk(tree):
            if not (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                    and node.func.id == "text" and node.args):
                continue
            message = node.args[0]
            if isinstance(message, ast.Constant) and isinstance(message.value, str):
                value = message.value
            elif isinstance(message, ast.Name) and message.id in constants:
                value = constants[message.id]
            else:
                raise ValueError(f"{where}:{node.lineno}: text() needs a string literal or a "
                                 f"module constant as its message, got {ast.unparse(message)}")
            refs = found.setdefault(value, [])
            if where not in refs:
                refs.append(where)
    return found


def figure_words(notebooks: Iterable[pathlib.Path] | None = None
                 ) -> tuple[dict[str, list[str]], dict[str, list[str]]]:
    """What the executed German lessons' figures recorded (the output
    metadata of :func:`splinekit.notebook.static`): the table entries they
    used, and the words they found no entry for; each -> the lessons."""
    used: dict[str, list[str]] = {}
    missing: dict[str, list[str]] = {}
    paths = sorted(GERMAN.glob("[0-9][0-9]_*.ipynb")) if notebooks is None else notebooks
    for path in paths:
        where = f"lessons/{LANGUAGE}/{path.name}"
        for cell in nbformat.read(path, as_version=4).cells:
            for output in cell.get("outputs", []):
                record = output.get("metadata", {}).get("splinekit")
                if not record:
                    continue
                for key, into in (("entries", used), ("untranslated", missing)):
                    for word in record.get(key, []):
                        refs = into.setdefault(word, [])
                        if where not in refs:
                            refs.append(where)
    return used, missing


def library_problems(entries: list[Entry], strings: dict[str, list[str]],
                     used: dict[str, list[str]], missing: dict[str, list[str]]) -> list[str]:
    """What keeps the library's table from translating everything the
    library and the German lessons show: a ``text()`` message or a figure
    word without a German entry (or an empty or fuzzy one), an entry whose
    fields differ from its English, an entry nothing uses any more."""
    live = {e.msgid: e for e in entries if not e.obsolete}
    problems = []
    for english, where in sorted(strings.items()):
        entry = live.get(english)
        if entry is None or not entry.translated:
            state = "no entry" if entry is None else ("a fuzzy entry" if entry.fuzzy
                                                      else "an empty entry")
            problems.append(f"{LIBRARY.name}: {state} for {english!r} ({', '.join(where)})")
    for word, where in sorted(missing.items()):
        problems.append(f"{LIBRARY.name}: no German for the figure text {word!r} "
                        f"({', '.join(where)})")
    for entry in live.values():
        if entry.msgstr and fields(entry.msgid) != fields(entry.msgstr):
            problems.append(f"{LIBRARY.name}: the German of {entry.msgid!r} has the fields "
                            f"{sorted(fields(entry.msgstr))}, the English "
                            f"{sorted(fields(entry.msgid))}")
        if entry.msgid not in strings and entry.msgid not in used:
            problems.append(f"{LIBRARY.name}: stale entry {entry.msgid!r}: no text() call "
                            "and no figure of a German lesson uses it")
    return problems


# --------------------------------------------------------------------------
# Updating catalogues (msgmerge)
# --------------------------------------------------------------------------


def merge(wanted: dict[str, list[str]], entries: list[Entry]) -> list[Entry]:
    """Entries for exactly the texts of ``wanted`` (text -> references), in
    its order: existing translations kept, a new text given the German of
    the most similar old text as a fuzzy suggestion, unused entries made
    obsolete (at the end)."""
    old = {e.msgid: e for e in entries}
    unused = [e for e in entries if e.msgid not in wanted and e.msgstr]
    merged = []
    for english, references in wanted.items():
        entry = copy.deepcopy(old.get(english)) or Entry(english)
        entry.references, entry.obsolete = list(references), False
        if not entry.msgstr and unused:
            scores = [(difflib.SequenceMatcher(None, english, e.msgid).ratio(), e) for e in unused]
            score, similar = max(scores, key=lambda item: item[0])
            if score >= SIMILAR:
                entry.msgstr, entry.previous = similar.msgstr, similar.msgid
                entry.flags = sorted(set(entry.flags) | {"fuzzy"})
        merged.append(entry)
    for entry in entries:
        if entry.msgid not in wanted and entry.msgstr:
            gone = copy.deepcopy(entry)
            gone.obsolete, gone.references, gone.previous = True, [], None
            merged.append(gone)
    return merged


def update() -> None:
    """Refresh every catalogue from its English source, and the library's
    table from the library's ``text()`` calls and the German lessons' figures."""
    CATALOGUES.mkdir(parents=True, exist_ok=True)
    for source in sources():
        path = catalogue_path(source)
        entries = read_po(path) if path.is_file() else []
        wanted: dict[str, list[str]] = {}
        for where, english in text_units(source):
            wanted.setdefault(english, []).append(where)
        write_po(path, merge(wanted, entries), LANGUAGE, TITLE.format(name=source.name))
        print(f"{path.relative_to(ROOT)}: {len(wanted)} texts")
    entries = read_po(LIBRARY) if LIBRARY.is_file() else []
    used, missing = figure_words()
    wanted = dict(code_strings())
    for words in (used, missing):
        for word, where in words.items():
            wanted.setdefault(word, []).extend(w for w in where if w not in wanted.get(word, []))
    write_po(LIBRARY, merge(wanted, entries), LANGUAGE,
             "The words splinekit shows, in German: msgid = the English text, msgstr = the "
             "German.\n{field}s stay as they are; see splinekit/language.py.")
    print(f"{LIBRARY.relative_to(ROOT)}: {len(wanted)} texts")


def check() -> list[str]:
    """Every problem of the catalogues and of the library's table."""
    problems = [p for source in sources() for p in problems_of(source)]
    entries = read_po(LIBRARY) if LIBRARY.is_file() else []
    used, missing = figure_words()
    problems += library_problems(entries, code_strings(), used, missing)
    return problems


def main(argv: list[str]) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("command", choices=("check", "update", "build"))
    parser.add_argument("lessons", nargs="*", help="lesson numbers (NN) or 'glossary'")
    parser.add_argument("--execute", action="store_true",
                        help="run the German lessons whose code changed (build)")
    args = parser.parse_args(argv)
    if args.command == "update":
        update()
        return 0
    if args.command == "check":
        problems = check()
        print("\n".join(problems) or "the German edition is in step with the English one")
        return 1 if problems else 0
    chosen = [s for s in sources()
              if not args.lessons or s.name[:2] in args.lessons or s.stem in args.lessons]
    stale = []
    for source in chosen:
        target = german_path(source)
        if build(source):
            stale.append(target)
            print(f"{target.relative_to(ROOT)}: written without outputs (new, or its code "
                  "changed): run it")
        else:
            print(f"{target.relative_to(ROOT)}: written")
    if args.execute and stale:
        sys.path.insert(0, str(ROOT / "scripts"))
        from run_lessons import main as run

        run([str(p) for p in stale])
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
