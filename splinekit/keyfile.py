"""Key sets to and from JSON files, losslessly.

A key file holds everything a :class:`~splinekit.KeyframeAnimation` is made
from: the times, positions, orientations or look-at points, the camera's
up vector, the interpolation type with its Kochanek-Bartels parameters, and
the motion curve (by name, by its parameters, or by its keys)::

    {
      "format": "splinekit-keys",
      "version": 1,
      "times": [0.0, 1.0, 2.5],
      "positions": [[0.0, 0.0], [1.0, 2.0], [3.0, 0.0]],
      "orientations": null,
      "look_at": null,
      "up": null,
      "interpolation": "kochanek-bartels",
      "tension": 0.0, "continuity": [-1.0, 0.0, -1.0], "bias": 0.0,
      "motion": {"kind": "MotionCurve", "times": [0.0, 0.5, 1.0],
                 "distances": [0.0, 0.3, 1.0]}
    }

Floats are written by Python's ``json`` module as their shortest ``repr``,
which reads back to the identical double: a saved and loaded animation has
bit-for-bit the same keys. Motion kinds: ``{"kind": "named", "name":
"linear" | "smoothstep" | "sine"}``, ``{"kind": "constant_acceleration",
"t1": ..., "t2": ...}`` and ``{"kind": "MotionCurve", "times": [...],
"distances": [...]}`` (with ``"start_speed"`` and ``"end_speed"`` when the
curve prescribes them); a motion given as a plain Python function cannot be
saved (``ValueError``).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from . import motion as motion_module
from .keyframes import KeyframeAnimation

__all__ = [
    "FORMAT",
    "VERSION",
    "keys_to_dict",
    "keys_from_dict",
    "dumps",
    "loads",
    "save_keys",
    "load_keys",
]

FORMAT = "splinekit-keys"
VERSION = 1
NAMED_MOTIONS = ("linear", "smoothstep", "sine")
#: Optional fields of a MotionCurve motion.
END_SPEEDS = ("start_speed", "end_speed")
FIELDS = (
    "format", "version", "times", "positions", "orientations", "look_at", "up",
    "interpolation", "tension", "continuity", "bias", "motion",
)
REQUIRED = ("format", "version", "times", "positions")


def _list(value: Any) -> Any:
    if value is None:
        return None
    array = np.asarray(value, dtype=float)
    return float(array) if array.ndim == 0 else array.tolist()


def _motion_to_dict(motion: Any) -> dict[str, Any] | None:
    if motion is None:
        return None
    for name in NAMED_MOTIONS:
        if motion is getattr(motion_module, name):
            return {"kind": "named", "name": name}
    if isinstance(motion, motion_module.ConstantAcceleration):
        return {"kind": "constant_acceleration", "t1": motion.t1, "t2": motion.t2}
    if isinstance(motion, motion_module.MotionCurve):
        data = {"kind": "MotionCurve", "times": motion.times.tolist(),
                "distances": motion.distances.tolist()}
        for name in END_SPEEDS:  # written only when prescribed
            if getattr(motion, name) is not None:
                data[name] = getattr(motion, name)
        return data
    raise ValueError(
        f"cannot save the motion {motion!r}: only splinekit.motion.linear, smoothstep, "
        "sine, constant_acceleration(t1, t2) and MotionCurve(times, distances) can be "
        "written to a key file"
    )


def keys_to_dict(animation: KeyframeAnimation) -> dict[str, Any]:
    """The key set of ``animation`` as plain lists and floats (JSON-ready)."""
    if not isinstance(animation, KeyframeAnimation):
        raise TypeError(f"animation must be a KeyframeAnimation, got {type(animation).__name__}")
    return {
        "format": FORMAT,
        "version": VERSION,
        "times": _list(animation.times),
        "positions": _list(animation.positions),
        "orientations": _list(animation.orientations),
        "look_at": _list(animation.look_at_keys),
        "up": _list(animation.up),
        "interpolation": animation.interpolation,
        "tension": _list(animation.tension),
        "continuity": _list(animation.continuity),
        "bias": _list(animation.bias),
        "motion": _motion_to_dict(animation.motion),
    }


def _fail(where: str, message: str) -> ValueError:
    return ValueError(f"malformed key file{where}: {message}")


def _motion_from_dict(data: Any, where: str) -> Any:
    if data is None:
        return None
    if not isinstance(data, dict) or "kind" not in data:
        raise _fail(where, 'motion must be null or an object with a "kind"')
    kind = data["kind"]
    expected = {
        "named": {"kind", "name"},
        "constant_acceleration": {"kind", "t1", "t2"},
        "MotionCurve": {"kind", "times", "distances"},
    }
    if kind not in expected:
        raise _fail(
            where, f"motion kind must be one of {', '.join(map(repr, expected))}, got {kind!r}"
        )
    optional = set(END_SPEEDS) if kind == "MotionCurve" else set()
    if not expected[kind] <= set(data) <= expected[kind] | optional:
        raise _fail(
            where, f"motion of kind {kind!r} needs exactly the fields "
            f"{sorted(expected[kind])}"
            + (f" and optionally {sorted(optional)}" if optional else "")
            + f", got {sorted(data)}"
        )
    if kind == "named":
        if data["name"] not in NAMED_MOTIONS:
            raise _fail(
                where, f"motion name must be one of {', '.join(NAMED_MOTIONS)}, "
                f"got {data['name']!r}"
            )
        return getattr(motion_module, data["name"])
    if kind == "constant_acceleration":
        return motion_module.constant_acceleration(data["t1"], data["t2"])
    speeds = {name: data[name] for name in END_SPEEDS if name in data}
    return motion_module.MotionCurve(data["times"], data["distances"], **speeds)


def _check_numbers(value: Any, name: str, where: str) -> None:
    """Reject anything but (nested lists of) plain numbers, before numpy sees it."""
    stack = [value]
    while stack:
        item = stack.pop()
        if isinstance(item, list):
            stack.extend(item)
        elif isinstance(item, bool) or not isinstance(item, (int, float)):
            raise _fail(where, f"{name} must hold numbers only, found {item!r}")


def keys_from_dict(data: Any, *, source: str = "") -> KeyframeAnimation:
    """Rebuild the animation from :func:`keys_to_dict` output.

    Raises ``ValueError`` naming the problem for a missing, unknown or
    ill-typed field, and passes on the animation's own checks (prefixed
    with where the keys came from).
    """
    where = f" {source}" if source else ""
    if not isinstance(data, dict):
        raise _fail(where, f"the top level must be a JSON object, got {type(data).__name__}")
    missing = [name for name in REQUIRED if name not in data]
    if missing:
        raise _fail(where, f"missing field(s) {', '.join(missing)}")
    unknown = sorted(set(data) - set(FIELDS))
    if unknown:
        raise _fail(where, f"unknown field(s) {', '.join(unknown)}; allowed: {', '.join(FIELDS)}")
    if data["format"] != FORMAT:
        raise _fail(where, f'"format" must be {FORMAT!r}, got {data["format"]!r}')
    if data["version"] != VERSION:
        raise _fail(where, f'"version" {data["version"]!r} is not supported (expected {VERSION})')
    for name in ("times", "positions", "orientations", "look_at", "up"):
        if data.get(name) is not None:
            if not isinstance(data[name], list):
                raise _fail(where, f"{name} must be a list of numbers, got {data[name]!r}")
            _check_numbers(data[name], name, where)
    for name in ("tension", "continuity", "bias"):
        if data.get(name) is not None:
            _check_numbers(data[name], name, where)
    interpolation = data.get("interpolation", "catmull-rom")
    if not isinstance(interpolation, str):
        raise _fail(where, f"interpolation must be a string, got {interpolation!r}")
    try:
        motion = _motion_from_dict(data.get("motion"), where)
        kb = {
            name: data[name] for name in ("tension", "continuity", "bias")
            if data.get(name) is not None
        }
        return KeyframeAnimation(
            data["times"], data["positions"],
            orientations=data.get("orientations"), look_at=data.get("look_at"),
            interpolation=interpolation, motion=motion, up=data.get("up"), **kb,
        )
    except (TypeError, ValueError) as error:
        if str(error).startswith("malformed key file"):
            raise
        raise _fail(where, str(error)) from error


def dumps(animation: KeyframeAnimation, *, indent: int | None = 2) -> str:
    """The key set as a JSON string (floats as their exact shortest repr)."""
    return json.dumps(keys_to_dict(animation), indent=indent, allow_nan=False)


def _reject_constant(name: str) -> float:
    raise ValueError(f"{name} is not a finite number")


def loads(text: str, *, source: str = "") -> KeyframeAnimation:
    """The animation from a JSON string written by :func:`dumps`."""
    where = f" {source}" if source else ""
    if not isinstance(text, str):
        raise TypeError(f"text must be a str of JSON, got {type(text).__name__}")
    try:
        data = json.loads(text, parse_constant=_reject_constant)
    except json.JSONDecodeError as error:
        raise _fail(
            where, f"not valid JSON ({error.msg} at line {error.lineno}, column {error.colno})"
        ) from error
    except ValueError as error:  # NaN / Infinity literals
        raise _fail(where, str(error)) from error
    return keys_from_dict(data, source=source)


def save_keys(animation: KeyframeAnimation, path: Any) -> Path:
    """Write the key set of ``animation`` to the JSON file ``path``; returns the path."""
    text = dumps(animation)
    target = Path(path)
    target.write_text(text + "\n", encoding="utf-8")
    return target


def load_keys(path: Any) -> KeyframeAnimation:
    """Read a key file written by :func:`save_keys`.

    Raises ``ValueError`` (``"malformed key file PATH: ..."``) for anything
    that is not a valid key set, and ``FileNotFoundError`` for a missing file.
    """
    source = Path(path)
    try:
        text = source.read_text(encoding="utf-8")
    except UnicodeDecodeError as error:
        raise _fail(f" {source}", "not a UTF-8 text file") from error
    return loads(text, source=str(source))
