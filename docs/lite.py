"""The JupyterLite copy of the lessons: JupyterLab and Python in the browser.

What the kernel in the browser (Pyodide) needs beyond Pyodide's own
packages comes from the ``lessons`` extra of pyproject.toml, so the lite
site follows it when the widget packages change:

* the *kernel packages* are the extra's requirements except the notebook
  application itself (JupyterLite replaces JupyterLab);
* their browser halves, the JupyterLab extensions that those packages or
  their dependencies ship, are federated into the site;
* what the kernel packages need that Pyodide does not bring (comm,
  ipywidgets and its JupyterLab half, anywidget, ...) is bundled with the site
  as pure-Python wheels, in the versions installed here so that the Python
  and the JavaScript halves of each widget package match, beside the
  splinekit wheel built from the checkout. Pyodide brings IPython and the
  scientific stack (numpy, matplotlib, Pillow, ...) from its CDN at run
  time.

The lite copies of the lessons get one extra first code cell that installs
those packages into the browser's Python (``%pip`` is piplite there); the
lessons themselves stay as they are.

JupyterLite itself (its build and the Pyodide kernel, the ``lite`` extra)
runs from an environment of its own (:mod:`docs.lite_env`), never from the
one of the lessons' JupyterLab; the widget packages are read from this one,
where the lessons run.
"""

from __future__ import annotations

import copy
import json
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile
from importlib import metadata

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

from packaging.requirements import Requirement
from packaging.utils import canonicalize_name

from docs.lite_env import LiteEnvironment, environment

ROOT = pathlib.Path(__file__).resolve().parent.parent
LESSONS = ROOT / "lessons"
EXTRA = "lessons"
#: the notebook application of the extra; JupyterLite is its stand-in
APP = "jupyterlab"
#: the JupyterLite kernel (its own extension is federated too)
KERNEL_DISTRIBUTION = "jupyterlite-pyodide-kernel"
#: the Python the Pyodide kernel runs on (Pyodide ships it)
PYODIDE_KERNEL_PYTHON = "ipython"
#: the tag marking the install cell in the lite copies
INSTALL_TAG = "lite-install"
#: the kernel the lite copies name (JupyterLite's Pyodide kernel)
KERNELSPEC = {"name": "python", "display_name": "Python (Pyodide)", "language": "python"}
#: the lite site's name in its page titles
APP_NAME = "splinekit lessons"
LABEXTENSIONS = ("share", "jupyter", "labextensions")


def _project() -> dict:
    return tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))["project"]


def kernel_requirements() -> list[Requirement]:
    """The ``lessons`` extra's requirements, the notebook application left out."""
    project = _project()
    own = canonicalize_name(project["name"])
    requirements = [Requirement(text) for text in project["optional-dependencies"][EXTRA]]
    return [
        r for r in requirements
        if canonicalize_name(r.name) not in (own, canonicalize_name(APP))
    ]


def _distribution(name: str, path: list[str] | None = None) -> metadata.Distribution | None:
    """The installed distribution ``name``: on ``path`` (site-packages
    folders) if given, else in this environment."""
    if path is None:
        try:
            return metadata.distribution(name)
        except metadata.PackageNotFoundError:
            return None
    return next(iter(metadata.distributions(name=name, path=path)), None)


def _requires(name: str) -> list[str]:
    """Names of what an installed distribution requires (markers evaluated)."""
    try:
        texts = metadata.requires(name) or []
    except metadata.PackageNotFoundError:
        return []
    names = []
    for text in texts:
        requirement = Requirement(text)
        if requirement.marker is None or requirement.marker.evaluate({"extra": ""}):
            names.append(canonicalize_name(requirement.name))
    return names


def closure(names: list[str]) -> set[str]:
    """Installed distributions ``names`` pull in, themselves included."""
    seen: set[str] = set()
    todo = [canonicalize_name(n) for n in names]
    while todo:
        name = todo.pop()
        if name in seen:
            continue
        seen.add(name)
        todo.extend(_requires(name))
    return seen


def labextensions(distribution: str, path: list[str] | None = None) -> list[pathlib.Path]:
    """The prebuilt JupyterLab extensions an installed distribution ships
    (installed on ``path`` if given, else in this environment)."""
    found_distribution = _distribution(distribution, path)
    files = (found_distribution.files or []) if found_distribution else []
    found = []
    for file in files:
        parts = pathlib.PurePath(file).parts
        for start in range(len(parts) - len(LABEXTENSIONS)):
            if parts[start:start + len(LABEXTENSIONS)] == LABEXTENSIONS:
                rest = parts[start + len(LABEXTENSIONS):]
                depth = 2 if rest and rest[0].startswith("@") else 1
                if len(rest) == depth + 1 and rest[-1] == "package.json":
                    found.append(pathlib.Path(file.locate()).parent)
    return sorted(set(found))


def widget_distributions() -> list[str]:
    """Distributions that ship a JupyterLab extension the lessons' kernel
    packages need: in the kernel packages' dependencies, not in JupyterLab's."""
    kernel = closure([r.name for r in kernel_requirements()])
    app = closure([APP])
    return sorted(name for name in kernel - app if labextensions(name))


def _kernel_extensions(lite: LiteEnvironment) -> list[pathlib.Path]:
    folders = labextensions(KERNEL_DISTRIBUTION, [str(lite.site_packages)])
    if not folders:
        raise RuntimeError(f"{KERNEL_DISTRIBUTION} ships no JupyterLab extension in {lite.prefix}")
    return folders


def federated_extensions(lite: LiteEnvironment) -> list[pathlib.Path]:
    """Extension folders to federate: the Pyodide kernel's (from the lite
    build environment) and the widgets' (from this one)."""
    folders = _kernel_extensions(lite)
    for name in widget_distributions():
        folders += labextensions(name)
    return folders


def provided_by_pyodide() -> set[str]:
    """What Pyodide brings itself: IPython (its kernel runs on it) and the
    scientific stack, i.e. the project's own dependencies with theirs."""
    project = _project()
    return closure([PYODIDE_KERNEL_PYTHON] + [Requirement(d).name for d in project["dependencies"]])


def provided_by_the_kernel(lite: LiteEnvironment) -> set[str]:
    """What the Pyodide kernel's extension serves itself (its piplite index:
    ipykernel and widgetsnbextension stand-ins, piplite, the kernel)."""
    names: set[str] = set()
    for folder in _kernel_extensions(lite):
        for index in folder.glob("static/pypi/all.json"):
            names |= {canonicalize_name(n) for n in json.loads(index.read_text(encoding="utf-8"))}
    return names


def bundled_distributions(lite: LiteEnvironment) -> dict[str, str]:
    """Name -> installed version of every distribution the kernel packages
    need in the browser that neither Pyodide nor its kernel brings (comm,
    ipywidgets and its JupyterLab half, anywidget, ...): served with the site."""
    needed = closure([r.name for r in kernel_requirements()])
    needed -= provided_by_pyodide() | provided_by_the_kernel(lite)
    found = {}
    for name in sorted(needed):
        try:
            found[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            continue
    return found


def install_line(wheel_version: str, bundled: dict[str, str]) -> str:
    """The ``%pip`` line of the lite copies; ``bundled`` as from
    :func:`bundled_distributions`."""
    packages = [f"splinekit=={wheel_version}"]
    for requirement in kernel_requirements():
        name = canonicalize_name(requirement.name)
        if name in bundled:
            packages.append(f"{name}=={bundled[name]}")
        else:
            packages.append(f'"{requirement}"' if requirement.specifier else requirement.name)
    return "%pip install -q " + " ".join(packages)


def install_cell(wheel_version: str, bundled: dict[str, str]) -> dict:
    return {
        "cell_type": "code",
        "execution_count": None,
        "id": "lite-install",
        "metadata": {"tags": [INSTALL_TAG]},
        "outputs": [],
        "source": [
            "# In the browser (JupyterLite) only: install splinekit and the widget\n",
            "# packages into this browser's Python. They come with this site; numpy\n",
            "# and matplotlib come with Pyodide. A normal JupyterLab has them already.\n",
            install_line(wheel_version, bundled),
        ],
    }


def lite_copy(notebook: dict, wheel_version: str, bundled: dict[str, str]) -> dict:
    """The lesson with the install cell before its first code cell, naming
    the Pyodide kernel (so opening it changes nothing)."""
    notebook = copy.deepcopy(notebook)
    cells = notebook["cells"]
    first_code = next((i for i, c in enumerate(cells) if c["cell_type"] == "code"), len(cells))
    cell = install_cell(wheel_version, bundled)
    if (notebook.get("nbformat"), notebook.get("nbformat_minor", 0)) < (4, 5):
        del cell["id"]  # cell ids arrived with nbformat 4.5
    cells.insert(first_code, cell)
    notebook.setdefault("metadata", {})["kernelspec"] = dict(KERNELSPEC)
    return notebook


def build_wheel(target: pathlib.Path) -> pathlib.Path:
    """The splinekit wheel, built from a clean copy of the checkout (no
    stale build/ folder can leak old modules into it)."""
    target.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix="splinekit-wheel-") as tmp:
        source = pathlib.Path(tmp) / "src"
        source.mkdir()
        for name in ("pyproject.toml", "README.md", "LICENSE"):
            if (ROOT / name).exists():
                shutil.copy2(ROOT / name, source / name)
        shutil.copytree(ROOT / "splinekit", source / "splinekit",
                        ignore=shutil.ignore_patterns("__pycache__", "*.pyc"))
        subprocess.run(
            [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation",
             "--disable-pip-version-check", "-q", "-w", str(target), str(source)],
            check=True,
        )
    wheels = sorted(target.glob("splinekit-*.whl"))
    if len(wheels) != 1:
        raise RuntimeError(f"expected one splinekit wheel in {target}, found {wheels}")
    return wheels[0]


def fetch_wheels(wanted: dict[str, str], target: pathlib.Path, cache: pathlib.Path) -> None:
    """Copy the pure-Python wheels ``name -> version`` into ``target``,
    downloading those not yet in ``cache`` (pip's ordinary client and index;
    ``py3-none-any`` wheels, which run in Pyodide)."""
    cache.mkdir(parents=True, exist_ok=True)
    target.mkdir(parents=True, exist_ok=True)

    def cached(name: str, version: str) -> list[pathlib.Path]:
        stem = re.sub(r"[-_.]+", "_", name)
        return [w for w in cache.glob("*.whl")
                if re.sub(r"[-_.]+", "_", w.name.split("-")[0]).lower() == stem
                and w.name.split("-")[1] == version]

    missing = [f"{n}=={v}" for n, v in wanted.items() if not cached(n, v)]
    if missing:
        subprocess.run(
            [sys.executable, "-m", "pip", "download", "--no-deps", "--only-binary=:all:",
             "--platform", "any", "--implementation", "py", "--abi", "none",
             "--disable-pip-version-check", "-q", "-d", str(cache), *missing],
            check=True,
        )
    for name, version in wanted.items():
        found = cached(name, version)
        if not found:
            raise RuntimeError(f"no pure-Python wheel of {name}=={version} could be had")
        shutil.copy2(found[0], target / found[0].name)


def build_lite(output: pathlib.Path, work: pathlib.Path) -> dict:
    """Build the lite site into ``output``; ``work`` holds its sources and
    the wheel cache. Returns what went in. JupyterLite's build runs in the
    lite build environment (made on first use)."""
    lite = environment()
    lite_dir = work / "lite-src"
    shutil.rmtree(lite_dir, ignore_errors=True)
    contents = lite_dir / "contents"
    pypi = lite_dir / "pypi"  # jupyterlite indexes the wheels it finds here
    contents.mkdir(parents=True)
    wheel = build_wheel(pypi)
    version = wheel.name.split("-")[1]
    bundled = bundled_distributions(lite)
    fetch_wheels(bundled, pypi, work / "wheel-cache")

    lessons = []
    for source in sorted(LESSONS.rglob("*")):
        relative = source.relative_to(LESSONS)
        if any(part.startswith(".") for part in relative.parts) or source.is_dir():
            continue
        target = contents / relative
        target.parent.mkdir(parents=True, exist_ok=True)
        if source.suffix == ".ipynb" and relative.parent.name in ("", "de"):
            # a lesson, English or German: with its install cell
            notebook = json.loads(source.read_text(encoding="utf-8"))
            text = json.dumps(lite_copy(notebook, version, bundled), ensure_ascii=False, indent=1)
            target.write_text(text + "\n", encoding="utf-8")
            lessons.append(relative.as_posix())
        else:
            shutil.copy2(source, target)

    extensions = federated_extensions(lite)
    config = {
        "LiteBuildConfig": {
            "apps": ["lab"],
            "contents": ["contents"],
            "ignore_sys_prefix": ["federated_extensions"],
            "federated_extensions": [str(p) for p in extensions],
            "no_sourcemaps": True,
            "output_dir": str(output),
        }
    }
    (lite_dir / "jupyter_lite_config.json").write_text(json.dumps(config, indent=1))
    settings = {"jupyter-lite-schema-version": 0, "jupyter-config-data": {"appName": APP_NAME}}
    (lite_dir / "jupyter-lite.json").write_text(json.dumps(settings, indent=1))
    shutil.rmtree(output, ignore_errors=True)
    result = subprocess.run(
        [str(lite.python), "-m", "jupyterlite_core", "build", "--lite-dir", str(lite_dir)],
        cwd=lite_dir, capture_output=True, text=True,
    )
    (work / "lite-build.log").write_text(result.stdout + result.stderr, encoding="utf-8")
    if result.returncode:
        sys.stderr.write(result.stdout[-4000:] + result.stderr[-4000:])
        raise RuntimeError(f"jupyter lite build failed (log: {work / 'lite-build.log'})")
    return {
        "environment": str(lite.prefix),
        "lessons": lessons,
        "wheels": sorted(p.name for p in pypi.glob("*.whl")),
        "extensions": [json.loads((p / "package.json").read_text())["name"] for p in extensions],
    }
