"""The key file format: a key set as JSON-ready data, and back.

What :mod:`splinekit.keyfile` writes and reads, without the animation
itself: the fields, the motion kinds, the checks of a file's content. A key
set here is the plain data of a :class:`~splinekit.KeyframeAnimation`
(see :mod:`splinekit.keyfile` for the layout of a file).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np

from . import motion as motion_module

__all__ = [
    "FORMAT",
    "VERSION",
    "animation_arguments",
    "key_set",
    "parse",
    "read_text",
    "to_json",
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


def motion_to_dict(motion: Any) -> dict[str, Any] | None:
    """A motion curve as key-file data (``None`` stays ``None``)."""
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


def key_set(animation: Any) -> dict[str, Any]:
    """The key set of an animation as plain lists and floats (JSON-ready)."""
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
        "motion": motion_to_dict(animation.motion),
    }


def malformed(where: str, message: str) -> ValueError:
    """The error for a file that is not a valid key set."""
    return ValueError(f"malformed key file{where}: {message}")


def motion_from_dict(data: Any, where: str) -> Any:
    """The motion curve of key-file data (``None`` stays ``None``)."""
    if data is None:
        return None
    if not isinstance(data, dict) or "kind" not in data:
        raise malformed(where, 'motion must be null or an object with a "kind"')
    kind = data["kind"]
    expected = {
        "named": {"kind", "name"},
        "constant_acceleration": {"kind", "t1", "t2"},
        "MotionCurve": {"kind", "times", "distances"},
    }
    if kind not in expected:
        raise malformed(
            where, f"motion kind must be one of {', '.join(map(repr, expected))}, got {kind!r}"
        )
    optional = set(END_SPEEDS) if kind == "MotionCurve" else set()
    if not expected[kind] <= set(data) <= expected[kind] | optional:
        raise malformed(
            where, f"motion of kind {kind!r} needs exactly the fields "
            f"{sorted(expected[kind])}"
            + (f" and optionally {sorted(optional)}" if optional else "")
            + f", got {sorted(data)}"
        )
    if kind == "named":
        if data["name"] not in NAMED_MOTIONS:
            raise malformed(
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
            raise malformed(where, f"{name} must hold numbers only, found {item!r}")


def animation_arguments(data: Any, where: str = "") -> dict[str, Any]:
    """The arguments of ``KeyframeAnimation(...)`` in a key set.

    Raises ``ValueError`` naming the problem for a missing, unknown or
    ill-typed field (the animation checks the values themselves).
    """
    if not isinstance(data, dict):
        raise malformed(where, f"the top level must be a JSON object, got {type(data).__name__}")
    missing = [name for name in REQUIRED if name not in data]
    if missing:
        raise malformed(where, f"missing field(s) {', '.join(missing)}")
    unknown = sorted(set(data) - set(FIELDS))
    if unknown:
        raise malformed(
            where, f"unknown field(s) {', '.join(unknown)}; allowed: {', '.join(FIELDS)}"
        )
    if data["format"] != FORMAT:
        raise malformed(where, f'"format" must be {FORMAT!r}, got {data["format"]!r}')
    if data["version"] != VERSION:
        raise malformed(
            where, f'"version" {data["version"]!r} is not supported (expected {VERSION})'
        )
    for name in ("times", "positions", "orientations", "look_at", "up"):
        if data.get(name) is not None:
            if not isinstance(data[name], list):
                raise malformed(where, f"{name} must be a list of numbers, got {data[name]!r}")
            _check_numbers(data[name], name, where)
    for name in ("tension", "continuity", "bias"):
        if data.get(name) is not None:
            _check_numbers(data[name], name, where)
    interpolation = data.get("interpolation", "catmull-rom")
    if not isinstance(interpolation, str):
        raise malformed(where, f"interpolation must be a string, got {interpolation!r}")
    try:
        motion = motion_from_dict(data.get("motion"), where)
    except (TypeError, ValueError) as error:
        if str(error).startswith("malformed key file"):
            raise
        raise malformed(where, str(error)) from error
    kb = {
        name: data[name] for name in ("tension", "continuity", "bias")
        if data.get(name) is not None
    }
    return dict(
        times=data["times"], positions=data["positions"],
        orientations=data.get("orientations"), look_at=data.get("look_at"),
        interpolation=interpolation, motion=motion, up=data.get("up"), **kb,
    )


def to_json(data: dict[str, Any], *, indent: int | None = 2) -> str:
    """A key set as JSON text (floats as their exact shortest repr)."""
    return json.dumps(data, indent=indent, allow_nan=False)


def _reject_constant(name: str) -> float:
    raise ValueError(f"{name} is not a finite number")


def parse(text: Any, where: str = "") -> Any:
    """The JSON data of a key file's text (NaN and Infinity refused)."""
    if not isinstance(text, str):
        raise TypeError(f"text must be a str of JSON, got {type(text).__name__}")
    try:
        return json.loads(text, parse_constant=_reject_constant)
    except json.JSONDecodeError as error:
        raise malformed(
            where, f"not valid JSON ({error.msg} at line {error.lineno}, column {error.colno})"
        ) from error
    except ValueError as error:  # NaN / Infinity literals
        raise malformed(where, str(error)) from error


def read_text(path: Any) -> str:
    """The text of the key file ``path`` (``FileNotFoundError`` if missing)."""
    source = Path(path)
    try:
        return source.read_text(encoding="utf-8")
    except UnicodeDecodeError as error:
        raise malformed(f" {source}", "not a UTF-8 text file") from error
