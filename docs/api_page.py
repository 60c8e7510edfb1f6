"""The API reference page, written from ``splinekit.__all__`` at build time.

Every public name gets an entry (autodoc reads its numpy-style docstring),
grouped by the module that defines it, modules in the order of the
lecture; then the modules ``splinekit.plot`` and ``splinekit.widgets``.
A name added to ``__all__`` appears without editing this file.
"""

from __future__ import annotations

import importlib
import inspect
import sys
import textwrap
from types import ModuleType

#: the lecture's order; modules not named here follow, alphabetically
LECTURE_ORDER = (
    "basis", "polynomial", "bezier", "bspline", "hermite", "natural", "segments",
    "curve", "continuity", "arclength", "speed", "sampling", "motion", "keyframes",
    "rotation", "keyfile",
)
#: modules documented whole, after the names of ``splinekit.__all__``
EXTRA_MODULES = ("splinekit.plot", "splinekit.widgets")


def _defining_module(package: ModuleType, name: str, value: object) -> str:
    """The splinekit module a public name comes from."""
    if inspect.ismodule(value):
        return value.__name__
    module = getattr(value, "__module__", None)
    if isinstance(module, str) and module.startswith(package.__name__ + "."):
        return module
    # data (arrays, tuples) carry no __module__: find the module that holds it
    for module_name, module_object in sorted(sys.modules.items()):
        if (
            module_name.startswith(package.__name__ + ".")
            and module_object is not None
            and getattr(module_object, name, None) is value
        ):
            return module_name
    return package.__name__


def _order(module_name: str) -> tuple[int, str]:
    short = module_name.rsplit(".", 1)[-1]
    rank = LECTURE_ORDER.index(short) if short in LECTURE_ORDER else len(LECTURE_ORDER)
    return rank, module_name


def _summary(module: ModuleType) -> str:
    """The first paragraph of a module's docstring, on one line."""
    doc = inspect.getdoc(module) or ""
    return " ".join(doc.split("\n\n", 1)[0].split())


def _attribute_comment(module_name: str, name: str) -> list[str]:
    """The ``#:`` comment above a module-level constant."""
    from sphinx.pycode import ModuleAnalyzer

    try:
        docs = ModuleAnalyzer.for_module(module_name).find_attr_docs()
    except Exception:  # no source to read
        return []
    return [line for line in docs.get(("", name), []) if line.strip()]


def _data_entry(module_name: str, name: str, value: object) -> list[str]:
    lines = [f".. py:data:: {name}", ""]
    lines += ["   " + line for line in _attribute_comment(module_name, name)]
    text = repr(value)
    if hasattr(value, "shape"):
        import numpy as np

        text = np.array2string(np.asarray(value), separator=", ")
    lines += ["", "   .. code-block:: text", ""]
    lines += ["      " + line for line in text.splitlines()]
    return lines + [""]


def _entry(name: str, value: object, module_name: str) -> list[str]:
    if inspect.isclass(value):
        return [f".. autoclass:: {name}", "   :members:", "   :special-members: __call__", ""]
    if callable(value):
        return [f".. autofunction:: {name}", ""]
    return _data_entry(module_name, name, value)


def _one_line(package: ModuleType, module_name: str, name: str, value: object) -> str:
    """The summary line of a public name: its docstring's first sentence
    (for constants, the ``#:`` comment above them)."""
    if inspect.ismodule(value):
        text = _summary(value)
    elif inspect.isclass(value) or callable(value):
        text = " ".join((inspect.getdoc(value) or "").split("\n\n", 1)[0].split())
    else:
        text = " ".join(_attribute_comment(module_name, name))
    return text


def _summary_table(package: ModuleType, groups: dict[str, list[str]]) -> list[str]:
    lines = [".. list-table::", "   :widths: 30 70", ""]
    for module_name in sorted(groups, key=_order):
        for name in groups[module_name]:
            value = getattr(package, name)
            role = "mod" if inspect.ismodule(value) else "obj"
            target = value.__name__ if inspect.ismodule(value) else name
            lines += [f"   * - :py:{role}:`{name} <{target}>`",
                      f"     - {_one_line(package, module_name, name, value)}"]
    return lines + [""]


def api_page(package_name: str = "splinekit") -> str:
    """The reStructuredText of the API page."""
    package = importlib.import_module(package_name)
    for extra in EXTRA_MODULES:
        importlib.import_module(extra)
    names = list(package.__all__)
    groups: dict[str, list[str]] = {}
    for name in names:
        value = getattr(package, name)
        groups.setdefault(_defining_module(package, name, value), []).append(name)
    title = "API reference"
    out = [title, "=" * len(title), ""]
    out += textwrap.dedent(f"""\
        Everything ``import {package_name} as sk`` provides (the names of
        ``{package_name}.__all__``), grouped by the module that defines it, in the
        order of the lecture; then the plotting helpers and the live widgets.
        Points are the rows of an ``(n, dim)`` array throughout.

        .. currentmodule:: {package_name}

        """).splitlines()
    out += _summary_table(package, groups)
    for module_name in sorted(groups, key=_order):
        module = importlib.import_module(module_name)
        heading = f"``{module_name}``"
        out += [heading, "-" * len(heading), ""]
        names_here = groups[module_name]
        if any(getattr(package, n) is module for n in names_here):
            # a submodule in __all__ (sk.motion): its docstring and members,
            # those documented under their splinekit.<name> left out
            skip = [n for n in names_here if getattr(package, n) is not module]
            out += [f".. automodule:: {module_name}", "   :members:"]
            if skip:
                out.append("   :exclude-members: " + ", ".join(skip))
            out.append("")
        else:
            out += [_summary(module), ""]
        out += [f".. currentmodule:: {package_name}", ""]
        for name in names_here:
            value = getattr(package, name)
            if value is not module:
                out += _entry(name, value, module_name)
    for extra in EXTRA_MODULES:
        heading = f"``{extra}``"
        out += [heading, "-" * len(heading), ""]
        out += [f".. automodule:: {extra}", "   :members:", ""]
    return "\n".join(out) + "\n"
