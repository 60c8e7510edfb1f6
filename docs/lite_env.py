"""The environment that builds the JupyterLite copy, apart from the lessons'.

JupyterLite's build and its Pyodide kernel (the ``lite`` extra of
pyproject.toml) ship a JupyterLab extension for JupyterLite only: installed
beside JupyterLab, it fails on every page of the lessons' JupyterLab
("Shared module @jupyterlite/services doesn't exist in shared scope
default"). So they live in a virtual environment of their own, made once
with pip and kept in the user's cache folder:

* ``$SPLINEKIT_LITE_ENV`` if set (the environment itself), else
* ``$XDG_CACHE_HOME/splinekit/lite-env/<tag>`` (``~/.cache`` without
  ``XDG_CACHE_HOME``), where the tag names the Python and the extra's
  requirements: a change of either makes a new environment, an existing one
  is never changed.

The environment is made under a temporary name beside its place and moved
there when complete, so a build that stops half-way, or two builds at once,
leave no broken environment behind. It is run as ``python -m``, never by
its scripts (their first lines name the temporary folder).
"""

from __future__ import annotations

import hashlib
import json
import os
import pathlib
import shutil
import subprocess
import sys
import time
from dataclasses import dataclass

try:
    import tomllib
except ModuleNotFoundError:  # Python 3.10
    import tomli as tomllib

ROOT = pathlib.Path(__file__).resolve().parent.parent
#: the extra of pyproject.toml naming the lite build's packages
EXTRA = "lite"
#: names the environment's folder outright
VARIABLE = "SPLINEKIT_LITE_ENV"
#: written last into a complete environment: what it was made from
STAMP = "splinekit-lite-env.json"
#: half-made environments older than this (seconds) are left-overs
STALE = 24 * 3600


@dataclass(frozen=True)
class LiteEnvironment:
    """A complete lite build environment: its folder, its Python and the
    folder its distributions are installed in (for ``importlib.metadata``)."""

    prefix: pathlib.Path
    python: pathlib.Path
    site_packages: pathlib.Path


def requirements() -> list[str]:
    """The ``lite`` extra of pyproject.toml, as written there."""
    text = (ROOT / "pyproject.toml").read_text(encoding="utf-8")
    extras = tomllib.loads(text)["project"]["optional-dependencies"]
    if EXTRA not in extras:
        raise ValueError(f"pyproject.toml has no {EXTRA!r} extra (the lite build's packages)")
    return list(extras[EXTRA])


def _base_python() -> str:
    """The interpreter a new environment is made from (this one's base)."""
    return os.path.realpath(getattr(sys, "_base_executable", None) or sys.executable)


def _identity(wanted: list[str]) -> dict:
    return {"python": _base_python(), "version": list(sys.version_info[:2]),
            "requirements": wanted}


def folder(wanted: list[str] | None = None) -> pathlib.Path:
    """Where the environment for ``wanted`` (default: the ``lite`` extra) lives."""
    if os.environ.get(VARIABLE):
        return pathlib.Path(os.environ[VARIABLE]).expanduser().resolve()
    wanted = requirements() if wanted is None else wanted
    identity = json.dumps(_identity(wanted), sort_keys=True).encode()
    digest = hashlib.sha256(identity).hexdigest()[:12]
    tag = f"py{sys.version_info[0]}{sys.version_info[1]}-{digest}"
    cache = os.environ.get("XDG_CACHE_HOME") or pathlib.Path.home() / ".cache"
    return pathlib.Path(cache).expanduser().resolve() / "splinekit" / "lite-env" / tag


def _python(prefix: pathlib.Path) -> pathlib.Path:
    if os.name == "nt":
        return prefix / "Scripts" / "python.exe"
    return prefix / "bin" / "python"


def _complete(prefix: pathlib.Path, wanted: list[str]) -> LiteEnvironment | None:
    """The environment at ``prefix`` if it is complete and made for ``wanted``."""
    try:
        stamp = json.loads((prefix / STAMP).read_text(encoding="utf-8"))
    except (OSError, ValueError):
        return None
    python = _python(prefix)
    if stamp.get("identity") != _identity(wanted) or not python.exists():
        return None
    return LiteEnvironment(prefix, python, prefix / stamp["site_packages"])


def _run(command: list[str], what: str) -> None:
    result = subprocess.run(command, capture_output=True, text=True)
    if result.returncode:
        sys.stderr.write(result.stdout[-4000:] + result.stderr[-4000:])
        raise RuntimeError(f"{what} failed: {' '.join(command)}")


def _sweep(parent: pathlib.Path, name: str) -> None:
    """Remove half-made environments of ``name`` left by builds long gone."""
    for part in parent.glob(f"{name}.part-*"):
        try:
            if time.time() - part.stat().st_mtime > STALE:
                shutil.rmtree(part, ignore_errors=True)
        except OSError:
            continue


def environment(log=print) -> LiteEnvironment:
    """The lite build environment, made first if need be (pip and PyPI, a
    minute or so); ``log`` hears one line when it is made."""
    wanted = requirements()
    prefix = folder(wanted)
    found = _complete(prefix, wanted)
    if found:
        return found
    if prefix.exists():
        raise RuntimeError(
            f"{prefix} is not a lite build environment for {wanted}: remove it, or point "
            f"{VARIABLE} elsewhere")
    prefix.parent.mkdir(parents=True, exist_ok=True)
    _sweep(prefix.parent, prefix.name)
    part = prefix.with_name(f"{prefix.name}.part-{os.getpid()}")
    shutil.rmtree(part, ignore_errors=True)
    start = time.perf_counter()
    try:
        _run([sys.executable, "-m", "venv", str(part)], "making the lite build environment")
        python = _python(part)
        _run([str(python), "-m", "pip", "install", "--disable-pip-version-check", "-q",
              *wanted], "installing the lite build's packages")
        purelib = subprocess.run(
            [str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
            capture_output=True, text=True, check=True).stdout.strip()
        site_packages = pathlib.Path(purelib).resolve().relative_to(part.resolve())
        stamp = {"identity": _identity(wanted), "site_packages": site_packages.as_posix()}
        (part / STAMP).write_text(json.dumps(stamp, indent=1) + "\n", encoding="utf-8")
        try:
            part.rename(prefix)
        except OSError:
            if not _complete(prefix, wanted):  # not another build's, finished first
                raise
    finally:
        shutil.rmtree(part, ignore_errors=True)
    log(f"lite build environment: {prefix} ({time.perf_counter() - start:.0f} s to make)")
    found = _complete(prefix, wanted)
    if found is None:
        raise RuntimeError(f"the lite build environment at {prefix} is incomplete")
    return found
