"""Keyframe animation: keys, interpolation type, time-distance profile,
evaluation (syllabus sections 1 and 7).

The four parts of a keyframe animation, as the lecture lists them:

1. **keys**: positions ``p_i`` at times ``t_i`` (and, if the object turns,
   its orientation, or for a camera its look-at point);
2. **interpolation type**: ``"linear"``, ``"catmull-rom"``,
   ``"kochanek-bartels"``, ``"natural"`` or ``"b-spline"``;
3. **time-distance profile** (optional ``motion``): how far along the path
   the object is at each moment, a motion curve ``[0, 1] -> [0, 1]`` applied
   over the whole animation along the arc length;
4. **evaluation** at one time per frame: :meth:`KeyframeAnimation.position`,
   :meth:`~KeyframeAnimation.frame`, :meth:`~KeyframeAnimation.look_at`.

Orientation is reduced to positions: besides the path of ``p_i`` the paths
of ``p_i + x_i`` and ``p_i + z_i`` are interpolated with the same
interpolation, and the frame is rebuilt from the three points at every time
(:func:`splinekit.rotation.frame_from_points`). Because every interpolation
here is linear in its points, the rebuilt frame does not depend on how far
from ``p_i`` the axis points are put; unit offsets are used.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from . import keyformat
from ._validation import (
    as_choice,
    as_count,
    as_direction,
    as_finite_array,
    as_increasing,
    as_points,
    as_rotations,
    as_tcb,
    check_domain,
)
from .arclength import arc_length
from .kinds import make_curve
from .linear import LinearSpline
from .motion import as_motion
from .rotation import (
    DEFAULT_UP,
    _frames_from_axes,
    _look_at_frames,
    _scale,
    _slerp,
    _where,
    look_at_frame,
    matrix_from_quaternion,
    quaternion_from_matrix,
    rotation_2d,
)
from .segments import PiecewisePolynomial
from .speed import ConstantSpeed

__all__ = [
    "INTERPOLATIONS",
    "KeyframeAnimation",
    "LinearSpline",
    "direction_path",
    "key_path",
]

#: The interpolation types a :class:`KeyframeAnimation` accepts: curve kinds
#: of :mod:`splinekit.kinds` that take one time per key.
INTERPOLATIONS = ("linear", "catmull-rom", "kochanek-bartels", "natural", "b-spline")

#: A key path starts at the first key and ends at the last one: the
#: approximating B-spline gets its ends tripled for it.
KEY_PATH_OPTIONS = {"b-spline": {"repeat_ends": True}}


def _kb_defaults(interpolation: str, tension: Any, continuity: Any, bias: Any) -> None:
    if interpolation == "kochanek-bartels":
        return
    for name, value in (("tension", tension), ("continuity", continuity), ("bias", bias)):
        if np.any(as_finite_array(value, name) != 0):
            raise ValueError(
                f"{name} applies only to interpolation='kochanek-bartels', "
                f"not to {interpolation!r}"
            )


def key_path(
    times: Any,
    points: Any,
    interpolation: str = "catmull-rom",
    *,
    tension: Any = 0.0,
    continuity: Any = 0.0,
    bias: Any = 0.0,
) -> PiecewisePolynomial:
    """The path through (or near) the keys, parametrized by time.

    Every type is a :class:`~splinekit.PiecewisePolynomial` on
    ``[times[0], times[-1]]``. The four interpolating types pass through
    key ``i`` at ``times[i]``. ``"b-spline"`` approximates: the keys are the
    control points of a uniform cubic B-spline with tripled ends
    (``BSpline(points, repeat_ends=True)``, ``n`` keys give ``n + 1``
    segments), so it starts at the first key and ends at the last but
    misses the others; its parameter runs linearly from ``times[0]`` to
    ``times[-1]`` (equal time per segment), so the interior key times do not
    affect it.

    The path is the registry's curve of that kind
    (:func:`splinekit.make_curve`) on the keys. A key set is given as
    ``(times, values)``, like ``KeyframeAnimation(times, positions)`` and
    ``MotionCurve(times, distances)``; a curve is given as ``(points, ...,
    times)``, like every curve class and ``make_curve``.

    Parameters
    ----------
    times : array_like, shape (n,)
        Strictly increasing key times.
    points : array_like, shape (n, dim)
    interpolation : str
        One of :data:`INTERPOLATIONS`.
    tension, continuity, bias : float or array_like, shape (n,)
        Kochanek-Bartels parameters in ``[-1, 1]``; only for that type.
    """
    interpolation = as_choice(interpolation, "interpolation", INTERPOLATIONS)
    _kb_defaults(interpolation, tension, continuity, bias)
    points = as_points(points, "points", min_count=2)
    times = as_increasing(times, "times", count=len(points))
    kb = _kb_checked(interpolation, len(points), tension, continuity, bias)
    return _key_path(times, points, interpolation, kb)


def _kb_checked(interpolation: str, count: int, *values: Any) -> dict[str, np.ndarray]:
    """The checked Kochanek-Bartels parameters (none for the other types)."""
    if interpolation != "kochanek-bartels":
        return {}
    names = ("tension", "continuity", "bias")
    return {name: as_tcb(value, name, count) for name, value in zip(names, values, strict=True)}


def _key_path(
    times: np.ndarray, points: np.ndarray, interpolation: str, kb: dict[str, np.ndarray]
) -> PiecewisePolynomial:
    """:func:`key_path` on checked arguments: the registry's trusted path."""
    options = {**KEY_PATH_OPTIONS.get(interpolation, {}), **kb}
    return make_curve(interpolation, points, times, check=False, **options)


def direction_path(
    times: Any, directions: Any, interpolation: str = "catmull-rom", **parameters: Any
) -> PiecewisePolynomial:
    """The wrong way, on purpose: interpolate direction vectors on their own.

    The lecture forbids it: between two keys the interpolated vector
    neither stays unit length (linear interpolation of two unit vectors at
    angle ``a`` has length ``cos(a / 2)`` half way, zero for opposite
    vectors) nor points where the camera should look, since it knows
    nothing of the positions. The returned curve gives the raw, unnormalized
    vectors so both failures can be shown. Same arguments as :func:`key_path`.
    """
    return key_path(times, directions, interpolation, **parameters)


class KeyframeAnimation:
    """An object (or camera) animated through keys.

    Parameters
    ----------
    times : array_like, shape (n,)
        Strictly increasing key times, ``n >= 2``.
    positions : array_like, shape (n, dim)
        Key positions ``p_i``, dim 2 or 3.
    orientations : array_like, shape (n, dim, dim), optional
        Key orientations: rotation matrices whose columns are the object's
        axes ``x_i, y_i(, z_i)``. The frame at time ``t`` is rebuilt from the
        interpolated paths of ``p_i``, ``p_i + x_i`` (and ``p_i + z_i``).
    look_at : array_like, shape (n, dim), optional
        Key look-at points for a camera (instead of ``orientations``). They
        are interpolated into a second path; the frame's z axis (x in 2-D)
        points from the camera to it, with ``up`` as in
        :func:`splinekit.rotation.look_at_frame`.
    interpolation : str, default "catmull-rom"
        One of :data:`INTERPOLATIONS`, used for every path (see
        :func:`key_path`; ``"b-spline"`` does not hit the keys).
    motion : callable, optional
        Time-distance profile over the whole animation (a motion curve from
        :mod:`splinekit.motion`). With it, ``position(t)`` is the point at
        arc length ``motion((t - t_0) / (t_n - t_0)) * length`` along the
        path: the path stays, the timing changes, and key ``i`` is no longer
        reached at ``times[i]``. Without it, key ``i`` is reached at
        ``times[i]``.
    tension, continuity, bias : float or array_like, shape (n,), keyword-only
        Kochanek-Bartels parameters (only with that interpolation).
    up : array_like, shape (3,), keyword-only
        The camera's up vector (3-D ``look_at`` only), default ``(0, 0, 1)``.
    """

    def __init__(
        self,
        times: Any,
        positions: Any,
        orientations: Any = None,
        look_at: Any = None,
        interpolation: str = "catmull-rom",
        motion: Any = None,
        *,
        tension: Any = 0.0,
        continuity: Any = 0.0,
        bias: Any = 0.0,
        up: Any = None,
    ):
        positions = as_points(positions, "positions", min_count=2, dims=(2, 3))
        count, dim = positions.shape
        times = as_increasing(times, "times", count=count)
        interpolation = as_choice(interpolation, "interpolation", INTERPOLATIONS)
        if orientations is not None and look_at is not None:
            raise ValueError(
                "give orientations or look_at, not both: a camera's frame comes from its "
                "look-at points, an object's from its key orientations"
            )
        self._times = _frozen(times)
        self._positions = _frozen(positions)
        self._interpolation = interpolation
        _kb_defaults(interpolation, tension, continuity, bias)
        kb = _kb_checked(interpolation, count, tension, continuity, bias)
        self._path = _key_path(times, positions, interpolation, kb)
        self._kb = {
            name: (float(np.asarray(value)) if np.ndim(value) == 0 else _frozen(value))
            for name, value in (("tension", tension), ("continuity", continuity), ("bias", bias))
        }
        self._paths = {"position": self._path}
        self._orientations = None
        self._look_at = None
        self._up = None
        if orientations is not None:
            rotations = as_rotations(orientations, "orientations", count=count, dim=dim)
            self._orientations = _frozen(rotations)
            for axis, name in ((0, "x"), (2, "z"))[: dim - 1]:
                self._paths[name] = _key_path(
                    times, positions + rotations[:, :, axis], interpolation, kb
                )
        if look_at is not None:
            targets = as_points(look_at, "look_at", min_count=1, dims=(dim,))
            if len(targets) != count:
                raise ValueError(
                    f"look_at must have one point per key ({count}), got {len(targets)}"
                )
            if dim == 3:
                self._up = _frozen(as_direction(DEFAULT_UP if up is None else up, "up"))
            self._look_at = _frozen(targets)
            _, bad, reason = _look_at_frames(positions, targets, self._up)
            if np.any(bad):
                i = int(np.argmax(bad))
                raise ValueError(f"look_at[{i}] gives a degenerate camera frame: {reason}")
            self._paths["look_at"] = _key_path(times, targets, interpolation, kb)
        if up is not None and self._up is None:
            raise ValueError("up applies only to a 3-D camera (look_at keys in 3-D)")
        self._motion = None if motion is None else as_motion(motion)
        self._speed = None if motion is None else ConstantSpeed(self._path, self._motion)

    # -- the keys -----------------------------------------------------------
    @property
    def times(self) -> np.ndarray:
        """Key times, shape ``(n,)``."""
        return self._times

    @property
    def positions(self) -> np.ndarray:
        """Key positions, shape ``(n, dim)``."""
        return self._positions

    @property
    def orientations(self) -> np.ndarray | None:
        """Key orientations as given, shape ``(n, dim, dim)``, or ``None``."""
        return self._orientations

    @property
    def look_at_keys(self) -> np.ndarray | None:
        """Key look-at points, shape ``(n, dim)``, or ``None``."""
        return self._look_at

    @property
    def up(self) -> np.ndarray | None:
        """The camera's up vector (3-D look-at animations), else ``None``."""
        return self._up

    @property
    def interpolation(self) -> str:
        return self._interpolation

    @property
    def tension(self) -> float | np.ndarray:
        return self._kb["tension"]

    @property
    def continuity(self) -> float | np.ndarray:
        return self._kb["continuity"]

    @property
    def bias(self) -> float | np.ndarray:
        return self._kb["bias"]

    @property
    def motion(self) -> Any:
        """The time-distance profile, or ``None`` (key ``i`` at ``times[i]``)."""
        return self._motion

    @property
    def dim(self) -> int:
        return self._positions.shape[1]

    @property
    def domain(self) -> tuple[float, float]:
        """``(times[0], times[-1])``: the animation's time span."""
        return float(self._times[0]), float(self._times[-1])

    @property
    def path(self) -> PiecewisePolynomial:
        """The position path as a curve of its own parameter (the key time
        without ``motion``)."""
        return self._path

    @property
    def paths(self) -> dict[str, PiecewisePolynomial]:
        """Every interpolated path by name: ``"position"``, and ``"x"``, ``"z"``
        (the axis points ``p + x``, ``p + z``) or ``"look_at"`` when present."""
        return dict(self._paths)

    @property
    def key_frames(self) -> np.ndarray | None:
        """The frame at each key, shape ``(n, dim, dim)``: the orientations, or
        the look-at frames of the camera keys; ``None`` without either."""
        if self._orientations is not None:
            return self._orientations
        if self._look_at is not None:
            return look_at_frame(self._positions, self._look_at, self._up)
        return None

    def __repr__(self) -> str:
        extra = (
            ", orientations" if self._orientations is not None
            else ", look_at" if self._look_at is not None else ""
        )
        timing = ", motion" if self._motion is not None else ""
        start, end = self.domain
        return (
            f"KeyframeAnimation({len(self._times)} keys in {self.dim}-D, t in [{start:g}, "
            f"{end:g}], {self._interpolation!r}{extra}{timing})"
        )

    # -- evaluation -------------------------------------------------------
    def frame_times(self, count: int) -> np.ndarray:
        """``count`` equally spaced times over the animation, ends included
        (step 4 of the lecture: one evaluation per frame)."""
        return np.linspace(*self.domain, as_count(count, "count", minimum=2, what=" (frames)"))

    @property
    def length(self) -> float:
        """Arc length of the position path."""
        if self._speed is not None:
            return self._speed.length
        return float(arc_length(self._path))

    def parameter(self, t: Any) -> np.ndarray:
        """The path parameter at time ``t``: ``t`` itself without motion, else
        ``u = s^-1(motion((t - t_0) / (t_n - t_0)) * length)``, the point whose
        arc length from the start is the motion curve's share of the length
        (the lecture's step 3, solved by :class:`splinekit.ConstantSpeed`)."""
        values = check_domain(as_finite_array(t, "t"), self.domain, "t")
        if self._speed is None:
            return np.array(values, dtype=float)  # never the caller's own array
        start, end = self.domain
        progress = np.clip((values - start) / (end - start), 0.0, 1.0)
        return np.asarray(self._speed.parameter(progress), dtype=float)

    def position(self, t: Any) -> np.ndarray:
        """Position at time(s) ``t``: shape ``(dim,)`` or ``t.shape + (dim,)``."""
        return self._path(self.parameter(t))

    def look_at(self, t: Any) -> np.ndarray:
        """The interpolated look-at point at time(s) ``t`` (camera animations)."""
        if self._look_at is None:
            raise ValueError(
                "this animation has no look_at keys; pass look_at=... to make a camera"
            )
        return self._paths["look_at"](self.parameter(t))

    def frame(self, t: Any) -> np.ndarray:
        """The object's (or camera's) frame at time(s) ``t``.

        Shape ``(dim, dim)`` or ``t.shape + (dim, dim)``; columns x, y(, z),
        orthonormal and right-handed. Rebuilt from the interpolated frame
        points (orientations) or from position and look-at point (camera).
        At a key time without motion it equals the key's orientation.

        Raises
        ------
        ValueError
            Without orientation or look-at keys, or where the interpolated
            points give no frame (e.g. keys turned by 180 degrees).
        """
        times = np.asarray(as_finite_array(t, "t"))
        u = self.parameter(times)
        origin = self._path(u)
        if self._orientations is not None:
            x_point = self._paths["x"](u)
            z = self._paths["z"](u) - origin if self.dim == 3 else None
            scale = _scale(origin, x_point)
            frames, bad, reason = _frames_from_axes(x_point - origin, z, scale)
            reason += " (consecutive keys turned by about 180 degrees?)"
        elif self._look_at is not None:
            frames, bad, reason = _look_at_frames(origin, self._paths["look_at"](u), self._up)
        else:
            raise ValueError(
                "this animation has no orientation: pass orientations=... (key frames) "
                "or look_at=... (camera)"
            )
        if np.any(bad):
            i = int(np.argmax(np.reshape(bad, -1)))
            raise ValueError(f"degenerate frame{_where(i, times, bad.shape)}: {reason}")
        return frames

    def slerp_frame(self, t: Any) -> np.ndarray:
        """For comparison: the key frames interpolated by quaternion slerp.

        Between keys ``i`` and ``i + 1`` the frame turns about one axis at
        constant angular speed (slerp of the key quaternions, shortest arc),
        with local parameter ``(u - t_i) / (t_{i+1} - t_i)`` of the path
        parameter ``u`` (the time without motion). In 2-D the key angles are
        interpolated along the shorter arc. Unlike :meth:`frame` this ignores
        the chosen interpolation type: it is piecewise, C0 in angular
        velocity.
        """
        keys = self.key_frames
        if keys is None:
            raise ValueError(
                "this animation has no orientation: pass orientations=... or look_at=..."
            )
        u = self.parameter(t)
        index = np.clip(np.searchsorted(self._times, u, side="right") - 1, 0, len(keys) - 2)
        local = (u - self._times[index]) / (self._times[index + 1] - self._times[index])
        local = np.clip(local, 0.0, 1.0)
        if self.dim == 2:
            angles = np.arctan2(keys[:, 1, 0], keys[:, 0, 0])
            turns = np.diff(angles)
            turns = (turns + np.pi) % (2 * np.pi) - np.pi
            return rotation_2d(angles[index] + local * turns[index])
        q = quaternion_from_matrix(keys)
        return matrix_from_quaternion(_slerp(q[index], q[index + 1], local))

    def key_directions(self) -> np.ndarray:
        """The unit view direction of each key: ``z_i`` (3-D) or ``x_i`` (2-D)
        of :attr:`key_frames`."""
        keys = self.key_frames
        if keys is None:
            raise ValueError("this animation has no orientation or look_at keys")
        return keys[:, :, 2 if self.dim == 3 else 0]

    def naive_direction(self, t: Any) -> np.ndarray:
        """The wrong way, for the lesson: the key directions (:meth:`key_directions`)
        interpolated on their own with this animation's interpolation, raw
        (not normalized). Compare with ``frame(t)[..., :, 2]`` (3-D) and the
        direction to :meth:`look_at`: it swings and loses length (see
        :func:`direction_path`)."""
        curve = direction_path(
            self._times, self.key_directions(), self._interpolation, **self._kb_arrays()
        )
        return curve(self.parameter(t))

    def _kb_arrays(self) -> dict[str, Any]:
        if self._interpolation != "kochanek-bartels":
            return {}
        return dict(self._kb)

    # -- files ------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """The key set as plain lists and floats, ready for JSON (the layout
        of a key file, see :mod:`splinekit.keyfile`)."""
        return keyformat.key_set(self)

    @classmethod
    def from_dict(cls, data: Any, *, source: str = "") -> KeyframeAnimation:
        """The animation of a key set (:meth:`to_dict`); ``ValueError``
        ``"malformed key file SOURCE: ..."`` for anything that is not one."""
        where = f" {source}" if source else ""
        arguments = keyformat.animation_arguments(data, where)
        try:
            return cls(**arguments)
        except (TypeError, ValueError) as error:
            raise keyformat.malformed(where, str(error)) from error

    @classmethod
    def from_json(cls, text: str, *, source: str = "") -> KeyframeAnimation:
        """The animation of a key file's JSON text."""
        return cls.from_dict(keyformat.parse(text, f" {source}" if source else ""),
                             source=source)

    def save(self, path: Any) -> Path:
        """Write the keys to the JSON file ``path`` (see :mod:`splinekit.keyfile`);
        returns the path."""
        target = Path(path)
        target.write_text(keyformat.to_json(self.to_dict()) + "\n", encoding="utf-8")
        return target

    @classmethod
    def load(cls, path: Any) -> KeyframeAnimation:
        """Read keys written by :meth:`save` (see :mod:`splinekit.keyfile`)."""
        return cls.from_json(keyformat.read_text(path), source=str(Path(path)))


def _frozen(array: Any) -> np.ndarray:
    array = np.array(array, dtype=float)
    array.setflags(write=False)
    return array

