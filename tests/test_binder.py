"""The Binder environment installs what pyproject.toml asks for, pinned."""

from __future__ import annotations

import pathlib
import re

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

from packaging.requirements import Requirement
from packaging.version import Version

ROOT = pathlib.Path(__file__).resolve().parent.parent


def _pins() -> dict[str, Version]:
    pins = {}
    for line in (ROOT / "binder" / "requirements.txt").read_text().splitlines():
        line = line.split("#", 1)[0].strip()
        if not line:
            continue
        match = re.fullmatch(r"([A-Za-z0-9_.\-]+)==([^\s;]+)", line)
        assert match, f"binder/requirements.txt: {line!r} is not an exact pin name==version"
        pins[match.group(1).lower()] = Version(match.group(2))
    return pins


def _requirements(*groups: str) -> list[Requirement]:
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    requirements = [Requirement(r) for r in project["dependencies"]]
    for group in groups:
        requirements += [Requirement(r) for r in project["optional-dependencies"][group]]
    return [r for r in requirements if r.name.lower() != "splinekit"]


def test_every_runtime_and_lesson_dependency_is_pinned_within_its_range():
    pins = _pins()
    for requirement in _requirements("lessons"):
        name = requirement.name.lower()
        assert name in pins, f"binder/requirements.txt does not pin {name}"
        assert requirement.specifier.contains(pins[name]), (
            f"binder pins {name}=={pins[name]}, outside pyproject's {requirement.specifier}"
        )


def test_binder_pins_nothing_that_pyproject_does_not_ask_for():
    wanted = {r.name.lower() for r in _requirements("lessons")}
    assert set(_pins()) <= wanted


def test_binder_installs_the_package_and_runtime_matches_python_requirement():
    post_build = (ROOT / "binder" / "postBuild").read_text()
    assert "pip install" in post_build and "-e ." in post_build
    runtime = (ROOT / "binder" / "runtime.txt").read_text().strip()
    match = re.fullmatch(r"python-(\d+)\.(\d+)", runtime)
    assert match, runtime
    project = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]
    from packaging.specifiers import SpecifierSet

    assert SpecifierSet(project["requires-python"]).contains(f"{match.group(1)}.{match.group(2)}")


def test_readme_binder_link_opens_the_first_lesson():
    readme = (ROOT / "README.md").read_text()
    links = re.findall(r"https://mybinder\.org/v2/gh/[^\s)]+", readme)
    assert links, "README has no Binder link"
    assert all("lessons/00_start_here.ipynb" in link for link in links)
    assert (ROOT / "lessons" / "00_start_here.ipynb").exists()
