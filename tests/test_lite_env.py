"""JupyterLite is built from an environment of its own (docs/lite_env.py):
none of pyproject's installable extras brings it into the lessons'
JupyterLab, where the Pyodide kernel's extension fails on every page. The
lite build itself is tested in tests/browser/test_site.py (its contents
need no browser)."""

from __future__ import annotations

import json
import pathlib
import sys

import pytest

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

from docs import lite_env

ROOT = pathlib.Path(__file__).resolve().parent.parent


def _extras() -> dict[str, list[str]]:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]
    return project["optional-dependencies"]


def _installed_by(extra: str, extras: dict[str, list[str]]) -> set[str]:
    """The names an extra installs, following splinekit[...] to other extras."""
    names: set[str] = set()
    todo, seen = [extra], set()
    while todo:
        current = todo.pop()
        if current in seen:
            continue
        seen.add(current)
        for text in extras[current]:
            requirement = Requirement(text)
            if canonicalize_name(requirement.name) == "splinekit":
                todo.extend(requirement.extras)
            else:
                names.add(canonicalize_name(requirement.name))
    return names


def test_no_extra_but_lite_brings_jupyterlite():
    extras = _extras()
    for extra in extras:
        if extra == lite_env.EXTRA:
            continue
        assert lite_env.EXTRA not in {
            e for text in extras[extra] for e in Requirement(text).extras
        }, f"the {extra!r} extra pulls in the {lite_env.EXTRA!r} extra"
        found = {n for n in _installed_by(extra, extras) if n.startswith("jupyterlite")}
        assert not found, f"the {extra!r} extra installs {sorted(found)} beside JupyterLab"


def test_lite_extra_names_the_build_and_the_kernel():
    names = {canonicalize_name(Requirement(r).name) for r in lite_env.requirements()}
    assert {"jupyterlite-core", "jupyterlite-pyodide-kernel"} <= names
    assert "jupyterlab" not in names  # the lite site's lab comes with jupyterlite-core


def test_this_jupyterlab_has_no_jupyterlite_extension():
    """The lessons' JupyterLab (this environment) loads no JupyterLite half."""
    folder = pathlib.Path(sys.prefix) / "share" / "jupyter" / "labextensions" / "@jupyterlite"
    found = sorted(p.name for p in folder.iterdir()) if folder.is_dir() else []
    assert not found, (
        f"{folder} holds {found}: pip uninstall jupyterlite-pyodide-kernel jupyterlite-core "
        "(the lite build brings its own, docs/lite_env.py)")


def test_environment_folder_is_the_users_cache_and_follows_the_requirements(
        monkeypatch, tmp_path):
    monkeypatch.delenv(lite_env.VARIABLE, raising=False)
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path))
    wanted = lite_env.requirements()
    here = lite_env.folder(wanted)
    assert here.parent == tmp_path.resolve() / "splinekit" / "lite-env"
    assert ROOT not in here.parents
    assert lite_env.folder(wanted) == here
    assert lite_env.folder(wanted + ["pkginfo>=1"]) != here
    monkeypatch.setenv(lite_env.VARIABLE, str(tmp_path / "mine"))
    assert lite_env.folder(wanted) == (tmp_path / "mine").resolve()


def test_an_environment_is_used_only_when_complete_and_made_for_the_requirements(tmp_path):
    wanted = lite_env.requirements()
    prefix = tmp_path / "env"
    python = lite_env._python(prefix)
    python.parent.mkdir(parents=True)
    python.write_text("")
    assert lite_env._complete(prefix, wanted) is None  # no stamp: half made
    stamp = {"identity": lite_env._identity(wanted), "site_packages": "lib/site-packages"}
    (prefix / lite_env.STAMP).write_text(json.dumps(stamp))
    found = lite_env._complete(prefix, wanted)
    assert found is not None and found.site_packages == prefix / "lib" / "site-packages"
    assert lite_env._complete(prefix, wanted[:-1]) is None  # made for other pins


def test_a_foreign_folder_in_the_environments_place_is_refused(monkeypatch, tmp_path):
    monkeypatch.setenv(lite_env.VARIABLE, str(tmp_path))
    (tmp_path / "something").write_text("not an environment")
    with pytest.raises(RuntimeError, match="is not a lite build environment"):
        lite_env.environment()
