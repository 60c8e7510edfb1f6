"""The page's ES module (splinekit/widgets/page.js) stays in parts: small
functions (none longer than 150 lines), a JSDoc header on each part, type
checking asked for, its constants from the kernel; its own tests run with
Node's test runner (tests/js)."""

from __future__ import annotations

import pathlib
import re
import shutil
import subprocess

import pytest

ROOT = pathlib.Path(__file__).resolve().parent.parent
PAGE = ROOT / "splinekit" / "widgets" / "page.js"
NODE_TESTS = ROOT / "tests" / "js"

#: The longest function the module may have, in lines.
LONGEST = 150

_CONTROL = {"if", "for", "while", "switch", "catch", "with", "return", "typeof"}
_REGEX_AFTER = set("(,=:[!&|?{};+-*%<>~^") | {""}


def code_only(source: str) -> str:
    """``source`` with comments, strings, template texts and regular
    expressions blanked (newlines kept): what is left is code, braces and
    parentheses included (a template's ``${...}`` stays code)."""
    out = []
    i, n = 0, len(source)
    templates: list[int] = []  # brace depth at each open ${ of a template
    depth = 0
    last = ""  # the last significant character of code

    def blank(text: str) -> str:
        return "".join("\n" if c == "\n" else " " for c in text)

    while i < n:
        c = source[i]
        if c == "/" and source.startswith("//", i):
            end = source.find("\n", i)
            end = n if end < 0 else end
            out.append(blank(source[i:end]))
            i = end
        elif c == "/" and source.startswith("/*", i):
            end = source.find("*/", i + 2)
            end = n if end < 0 else end + 2
            out.append(blank(source[i:end]))
            i = end
        elif c in "'\"" or (c == "/" and last in _REGEX_AFTER):
            j = i + 1
            in_class = False
            while j < n and (source[j] != c or in_class):
                if source[j] == "\\":
                    j += 1
                elif c == "/" and source[j] == "[":
                    in_class = True
                elif c == "/" and source[j] == "]":
                    in_class = False
                j += 1
            out.append(c + blank(source[i + 1:j]) + c)
            i, last = j + 1, "x"
        elif c == "`" or (c == "}" and templates and templates[-1] == depth):
            if c == "}":
                templates.pop()
            j = i + 1
            while j < n and source[j] != "`" and not source.startswith("${", j):
                j += 2 if source[j] == "\\" else 1
            out.append(c + blank(source[i + 1:j]))
            if source.startswith("${", j):
                templates.append(depth)
                out.append("${")
                i = j + 2
            else:
                out.append("`")
                i, last = j + 1, "x"
        else:
            if c == "{":
                depth += 1
            elif c == "}":
                depth -= 1
            if not c.isspace():
                last = c
            out.append(c)
            i += 1
    return "".join(out)


def function_lengths(source: str) -> list[tuple[str, int, int]]:
    """``(name, first line, lines)`` of every function in ``source``: its
    body from the line of its opening brace to its closing one (methods,
    arrow functions with a block and nested functions included)."""
    code = code_only(source)
    found, braces, parens = [], [], []
    last_open_paren = -1
    for position, c in enumerate(code):
        if c == "(":
            parens.append(position)
        elif c == ")" and parens:
            last_open_paren = parens.pop()
        elif c == "{":
            before = code[:position].rstrip()
            name = None
            if before.endswith("=>"):
                name = "(arrow)"
            elif before.endswith(")") and last_open_paren >= 0:
                words = re.findall(r"[\w$]+", code[:last_open_paren][-80:])
                word = words[-1] if words else ""
                if word and word not in _CONTROL and re.search(
                        r"[\w$]\s*$", code[:last_open_paren]):
                    name = word
            braces.append((name, code.count("\n", 0, position) + 1))
        elif c == "}" and braces:
            name, first = braces.pop()
            if name is not None:
                found.append((name, first, code.count("\n", 0, position) + 1 - first + 1))
    return found


def test_the_scanner_finds_functions_and_skips_strings_and_comments():
    source = (
        "// a { comment\n"
        "export function outer(a) {\n"
        "  const s = '}' + `x ${a ? '{' : `}`} y`;\n"
        "  const r = /[}{]/g;\n"
        "  if (a) { return 1; }\n"
        "  const inner = (b) => {\n"
        "    return { b };\n"
        "  };\n"
        "  /* } */\n"
        "  return { get value() { return s; }, inner };\n"
        "}\n"
    )
    found = {(name, first): lines for name, first, lines in function_lengths(source)}
    assert found == {("outer", 2): 10, ("(arrow)", 6): 3, ("value", 10): 1}


def test_no_function_of_the_page_module_is_longer_than_150_lines():
    lengths = function_lengths(PAGE.read_text(encoding="utf-8"))
    names = {name for name, _, _ in lengths}
    assert {"render", "createOutbox", "createFigure", "createPainter", "createPointer",
            "createKeyboard", "createControls", "createLines", "createKernelWatch"} <= names
    longest = max(lengths, key=lambda item: item[2])
    too_long = [item for item in lengths if item[2] > LONGEST]
    assert not too_long, f"functions longer than {LONGEST} lines: {too_long}"
    assert longest[2] > 20  # the scanner measured something


def test_the_parts_have_a_type_header_and_are_type_checked():
    source = PAGE.read_text(encoding="utf-8")
    assert source.startswith("// @ts-check\n")
    for part in ("createOutbox", "createFigure", "createPainter", "createPointer",
                 "createKeyboard", "createControls", "createLines", "createKernelWatch"):
        match = re.search(rf"/\*\*((?:(?!\*/).)*)\*/\s*export function {part}\(", source, re.S)
        assert match, f"{part}: no JSDoc header right before it"
    # one ES module, no build step: its parts are named exports beside the default
    assert "export default { render };" in source
    assert "import " not in source and "require(" not in source


def test_the_pacing_constants_come_from_the_kernel():
    from splinekit.widgets.page import FramePacer, PageCanvas

    pacing = PageCanvas(lambda content: None, lambda: None).pacing
    assert pacing == {"in_flight": FramePacer.IN_FLIGHT,
                      "lost_after_ms": 1000 * FramePacer.TIMEOUT}
    source = code_only(PAGE.read_text(encoding="utf-8"))
    assert 'model.get("pacing")' in PAGE.read_text(encoding="utf-8")
    assert not re.search(r"\b2000\b|IN_FLIGHT|LOST_AFTER", source)


def test_the_page_modules_own_tests_pass_in_node():
    node = shutil.which("node")
    if node is None:
        pytest.skip("node is not installed: the page module's tests (tests/js) need Node 20")
    tests = sorted(str(path) for path in NODE_TESTS.glob("*.test.mjs"))
    assert tests, "no tests in tests/js"
    completed = subprocess.run([node, "--test", *tests], cwd=ROOT, capture_output=True,
                               text=True, timeout=120)
    assert completed.returncode == 0, completed.stdout[-4000:] + completed.stderr[-2000:]
    passed = re.search(r"^# pass (\d+)", completed.stdout, re.M)
    failed = re.search(r"^# fail (\d+)", completed.stdout, re.M)
    assert passed and int(passed.group(1)) >= 10, completed.stdout[-2000:]
    assert failed and int(failed.group(1)) == 0
