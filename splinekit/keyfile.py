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

from pathlib import Path
from typing import Any

from .keyformat import FORMAT, VERSION, to_json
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


def _animation(value: Any) -> KeyframeAnimation:
    if not isinstance(value, KeyframeAnimation):
        raise TypeError(f"animation must be a KeyframeAnimation, got {type(value).__name__}")
    return value


def keys_to_dict(animation: KeyframeAnimation) -> dict[str, Any]:
    """The key set of ``animation`` as plain lists and floats (JSON-ready)."""
    return _animation(animation).to_dict()


def keys_from_dict(data: Any, *, source: str = "") -> KeyframeAnimation:
    """Rebuild the animation from :func:`keys_to_dict` output.

    Raises ``ValueError`` naming the problem for a missing, unknown or
    ill-typed field, and passes on the animation's own checks (prefixed
    with where the keys came from).
    """
    return KeyframeAnimation.from_dict(data, source=source)


def dumps(animation: KeyframeAnimation, *, indent: int | None = 2) -> str:
    """The key set as a JSON string (floats as their exact shortest repr)."""
    return to_json(keys_to_dict(animation), indent=indent)


def loads(text: str, *, source: str = "") -> KeyframeAnimation:
    """The animation from a JSON string written by :func:`dumps`."""
    return KeyframeAnimation.from_json(text, source=source)


def save_keys(animation: KeyframeAnimation, path: Any) -> Path:
    """Write the key set of ``animation`` to the JSON file ``path``; returns the path."""
    return _animation(animation).save(path)


def load_keys(path: Any) -> KeyframeAnimation:
    """Read a key file written by :func:`save_keys`.

    Raises ``ValueError`` (``"malformed key file PATH: ..."``) for anything
    that is not a valid key set, and ``FileNotFoundError`` for a missing file.
    """
    return KeyframeAnimation.load(path)
