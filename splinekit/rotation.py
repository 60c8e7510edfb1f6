"""Orientation for keyframes: frames rebuilt from points, the camera's
look-at frame, and quaternion slerp for comparison (syllabus section 1).

The lecture reduces orientation to positions. Besides the path of the
object's origin ``p_i`` it interpolates the paths of two points on the
object's axes, ``p_i + x_i`` and ``p_i + z_i``; at any time ``t`` the frame is
rebuilt from the three interpolated points by Gram-Schmidt:

    z = normalize(z_point - origin)
    x = normalize(a - (a . z) z),  a = x_point - origin
    y = z cross x

so the columns ``(x, y, z)`` are orthonormal and right-handed
(``x cross y = z``). The z axis is kept as interpolated and x is bent to be
perpendicular to it, because z is the axis that matters most: for a camera
it is the viewing direction. In 2-D a frame is ``(x, y)`` with ``y`` the
quarter turn of ``x``.

Frames are arrays of shape ``(..., dim, dim)`` whose *columns* are the axes,
so ``frame @ v`` turns local coordinates ``v`` into world directions.
Quaternions are ``(w, x, y, z)``, scalar first.

Degenerate input (the two points on top of each other, x parallel to z,
the camera on its look-at point, the view parallel to ``up``) raises a
``ValueError``; nothing here returns NaN.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ._validation import as_direction, as_finite_array, as_rotations

__all__ = [
    "DEFAULT_UP",
    "frame_from_points",
    "look_at_frame",
    "quaternion_from_matrix",
    "matrix_from_quaternion",
    "slerp",
    "slerp_matrices",
    "rotation_angle",
    "rotation_2d",
    "axis_angle",
]

#: The camera's up convention: world +z, the up axis of matplotlib's 3-D plots.
DEFAULT_UP = (0.0, 0.0, 1.0)

# A direction shorter than this (relative to the scale of the points it was
# taken from) or axes closer to parallel than this sine count as degenerate:
# the frame would be dominated by rounding.
DEGENERATE = 1e-9

# Below this angle between two quaternions slerp's sin(theta) in the
# denominator loses all digits; normalized linear interpolation is then
# exact to rounding (its error is O(theta^3)).
SLERP_LINEAR_BELOW = 1e-6


# -- helpers ---------------------------------------------------------------
def _first(mask: np.ndarray) -> int:
    return int(np.argmax(mask.reshape(-1)))


def _where(index: int, times: np.ndarray | None, shape: tuple[int, ...]) -> str:
    """' at t = ...' or ' at index ...' for an error message ('' for one frame)."""
    if times is not None:
        return f" at t = {float(np.asarray(times).reshape(-1)[index]):g}"
    if len(shape) == 0:
        return ""
    position = np.unravel_index(index, shape)
    return f" at index {position[0] if len(position) == 1 else tuple(map(int, position))}"


def _scale(*arrays: np.ndarray) -> np.ndarray:
    """Size of the coordinates involved, at least 1, for relative tolerances."""
    sizes = [np.abs(a).max(axis=-1) for a in arrays]
    return np.maximum.reduce([np.ones_like(sizes[0])] + sizes)


def _quarter_turn(x: np.ndarray) -> np.ndarray:
    return np.stack([-x[..., 1], x[..., 0]], axis=-1)


def _frames_from_axes(
    a: np.ndarray, b: np.ndarray | None, scale: np.ndarray
) -> tuple[np.ndarray, np.ndarray, str]:
    """Gram-Schmidt on the axis directions; returns (frames, bad, reason).

    ``a`` is the x direction; ``b`` the z direction (3-D) or ``None`` (2-D).
    """
    if b is None:
        length = np.linalg.norm(a, axis=-1)
        bad = length <= DEGENERATE * scale
        x = a / np.where(bad, 1.0, length)[..., None]
        return np.stack([x, _quarter_turn(x)], axis=-1), bad, "the x point meets the origin"
    z_length = np.linalg.norm(b, axis=-1)
    short = z_length <= DEGENERATE * scale
    z = b / np.where(short, 1.0, z_length)[..., None]
    a_perp = a - np.sum(a * z, axis=-1)[..., None] * z
    a_length = np.linalg.norm(a, axis=-1)
    perp_length = np.linalg.norm(a_perp, axis=-1)
    parallel = (a_length <= DEGENERATE * scale) | (
        perp_length <= DEGENERATE * np.maximum(a_length, DEGENERATE * scale)
    )
    bad = short | parallel
    x = a_perp / np.where(bad, 1.0, perp_length)[..., None]
    y = np.cross(z, x)
    reason = (
        "the z point meets the origin"
        if np.any(short)
        else "the x axis is parallel to the z axis (or the x point meets the origin)"
    )
    return np.stack([x, y, z], axis=-1), bad, reason


# -- frames ----------------------------------------------------------------
def _point_pair(a: Any, b: Any, a_name: str, b_name: str) -> tuple[np.ndarray, np.ndarray, int]:
    """Two (arrays of) points of one dimension, 2 or 3, on the last axis."""
    a = as_finite_array(a, a_name)
    b = as_finite_array(b, b_name)
    dim = a.shape[-1] if a.ndim else 0
    if dim not in (2, 3) or b.shape[-1:] != (dim,):
        raise ValueError(
            f"{a_name} and {b_name} must be points of dimension 2 or 3 (last axis), got shapes "
            f"{a.shape} and {b.shape}"
        )
    return a, b, dim


def frame_from_points(
    origin: Any, x_point: Any, z_point: Any = None, *, times: Any = None
) -> np.ndarray:
    """The orthonormal right-handed frame through three (two in 2-D) points.

    ``z = normalize(z_point - origin)``, ``x`` = the part of
    ``x_point - origin`` perpendicular to ``z``, normalized, and
    ``y = z cross x``. In 2-D (``z_point`` omitted) ``x = normalize(x_point -
    origin)`` and ``y`` is ``x`` turned by +90 degrees.

    Parameters
    ----------
    origin, x_point : array_like, shape (..., dim)
        The object's origin and a point on its x axis, dim 2 or 3.
    z_point : array_like, shape (..., 3), optional
        A point on the z axis; required in 3-D, not allowed in 2-D.
    times : array_like, optional
        Only used to say *when* a frame is degenerate in the error message.

    Returns
    -------
    ndarray, shape (..., dim, dim)
        Columns x, y(, z).

    Raises
    ------
    ValueError
        If a point meets the origin or the axes are parallel.
    """
    origin, x_point, dim = _point_pair(origin, x_point, "origin", "x_point")
    if dim == 3 and z_point is None:
        raise ValueError("z_point is required in 3-D: the frame needs a point on the z axis")
    if dim == 2 and z_point is not None:
        raise ValueError("z_point must be omitted in 2-D: the frame is (x, y)")
    if z_point is None:
        a = x_point - origin
        frames, bad, reason = _frames_from_axes(a, None, _scale(origin, x_point))
    else:
        z_point = as_finite_array(z_point, "z_point")
        if z_point.shape[-1:] != (3,):
            raise ValueError(f"z_point must be 3-D points, got shape {z_point.shape}")
        origin, x_point, z_point = np.broadcast_arrays(origin, x_point, z_point)
        frames, bad, reason = _frames_from_axes(
            x_point - origin, z_point - origin, _scale(origin, x_point, z_point)
        )
    if np.any(bad):
        i = _first(bad)
        raise ValueError(f"degenerate frame{_where(i, times, bad.shape)}: {reason}")
    return frames


def _look_at_frames(
    position: np.ndarray, target: np.ndarray, up: np.ndarray | None
) -> tuple[np.ndarray, np.ndarray, str]:
    view = target - position
    scale = _scale(position, target)
    length = np.linalg.norm(view, axis=-1)
    meets = length <= DEGENERATE * scale
    direction = view / np.where(meets, 1.0, length)[..., None]
    if position.shape[-1] == 2:
        return (
            np.stack([direction, _quarter_turn(direction)], axis=-1),
            meets,
            "the camera sits on its look-at point",
        )
    up = np.broadcast_to(up, direction.shape)
    up_perp = up - np.sum(up * direction, axis=-1)[..., None] * direction
    up_length = np.linalg.norm(up_perp, axis=-1)
    parallel = up_length <= DEGENERATE * np.linalg.norm(up, axis=-1)
    y = up_perp / np.where(parallel, 1.0, up_length)[..., None]
    x = np.cross(y, direction)
    reason = (
        "the camera sits on its look-at point"
        if np.any(meets)
        else "the view direction is parallel to up (choose another up vector)"
    )
    return np.stack([x, y, direction], axis=-1), meets | parallel, reason


def look_at_frame(position: Any, target: Any, up: Any = None, *, times: Any = None) -> np.ndarray:
    """The camera frame at ``position`` looking at ``target``.

    Convention (3-D): ``z = normalize(target - position)`` is the viewing
    direction; ``y`` is the camera's up, the part of ``up`` (default world
    ``+z``, :data:`DEFAULT_UP`) perpendicular to ``z``, normalized; and
    ``x = y cross z`` completes the right-handed frame. Looking along ``z``
    with ``y`` up, ``x`` points to the camera's *left* (the price of a
    right-handed frame with z forward and y up). In 2-D ``x`` points to the
    target and ``y`` is its quarter turn (``up`` must be omitted).

    Parameters
    ----------
    position, target : array_like, shape (..., dim)
    up : array_like, shape (3,), optional
    times : array_like, optional
        Only used to say *when* a frame is degenerate in the error message.

    Returns
    -------
    ndarray, shape (..., dim, dim)

    Raises
    ------
    ValueError
        If the camera sits on its target or looks along ``up``.
    """
    position, target, dim = _point_pair(position, target, "position", "target")
    if dim == 2 and up is not None:
        raise ValueError("up must be omitted in 2-D: the 2-D camera frame is (x, y)")
    position, target = np.broadcast_arrays(position, target)
    up = as_direction(DEFAULT_UP if up is None else up, "up") if dim == 3 else None
    frames, bad, reason = _look_at_frames(position, target, up)
    if np.any(bad):
        i = _first(bad)
        raise ValueError(f"degenerate camera frame{_where(i, times, bad.shape)}: {reason}")
    return frames


# -- quaternions -----------------------------------------------------------
def _as_frames3(value: Any, name: str) -> np.ndarray:
    array = as_finite_array(value, name)
    if array.ndim < 2 or array.shape[-2:] != (3, 3):
        raise ValueError(f"{name} must be 3x3 rotation matrices (..., 3, 3), got {array.shape}")
    as_rotations(array.reshape(-1, 3, 3), name)
    return array


def quaternion_from_matrix(matrix: Any) -> np.ndarray:
    """Unit quaternion ``(w, x, y, z)`` of rotation matrices, with ``w >= 0``.

    Shepperd's method: of ``4w^2 = 1 + tr R``, ``4x^2 = 1 + R_00 - R_11 -
    R_22`` (and the like for y, z) take the largest, so the division by it
    is well conditioned, and get the other three from the off-diagonal sums
    and differences.

    Parameters
    ----------
    matrix : array_like, shape (..., 3, 3)

    Returns
    -------
    ndarray, shape (..., 4)
    """
    R = _as_frames3(matrix, "matrix")
    r = {(i, j): R[..., i, j] for i in range(3) for j in range(3)}
    trace = r[0, 0] + r[1, 1] + r[2, 2]
    # each row: 4 * q * (the chosen component), whose chosen entry is 4 q_k^2
    candidates = np.stack(
        [
            np.stack([1 + trace, r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1]], -1),
            np.stack(
                [r[2, 1] - r[1, 2], 1 + r[0, 0] - r[1, 1] - r[2, 2], r[0, 1] + r[1, 0],
                 r[0, 2] + r[2, 0]], -1),
            np.stack(
                [r[0, 2] - r[2, 0], r[0, 1] + r[1, 0], 1 - r[0, 0] + r[1, 1] - r[2, 2],
                 r[1, 2] + r[2, 1]], -1),
            np.stack(
                [r[1, 0] - r[0, 1], r[0, 2] + r[2, 0], r[1, 2] + r[2, 1],
                 1 - r[0, 0] - r[1, 1] + r[2, 2]], -1),
        ],
        axis=-2,
    )
    diagonal = np.stack([candidates[..., k, k] for k in range(4)], axis=-1)
    best = np.argmax(diagonal, axis=-1)
    chosen = np.take_along_axis(candidates, best[..., None, None], axis=-2)[..., 0, :]
    q = chosen / np.linalg.norm(chosen, axis=-1, keepdims=True)
    return np.where(q[..., :1] < 0, -q, q)


def _as_quaternions(value: Any, name: str) -> np.ndarray:
    q = as_finite_array(value, name)
    if q.ndim < 1 or q.shape[-1] != 4:
        raise ValueError(f"{name} must be quaternions (w, x, y, z), shape (..., 4), got {q.shape}")
    length = np.linalg.norm(q, axis=-1, keepdims=True)
    if np.any(length <= DEGENERATE):
        raise ValueError(f"{name} must not be zero: a rotation quaternion has length 1")
    return q / length


def matrix_from_quaternion(quaternion: Any) -> np.ndarray:
    """Rotation matrix of the quaternion ``(w, x, y, z)`` (normalized first).

    ``R = [[1 - 2(y^2 + z^2), 2(xy - wz), 2(xz + wy)],
    [2(xy + wz), 1 - 2(x^2 + z^2), 2(yz - wx)],
    [2(xz - wy), 2(yz + wx), 1 - 2(x^2 + y^2)]]``; ``q`` and ``-q`` give
    the same matrix.
    """
    q = _as_quaternions(quaternion, "quaternion")
    w, x, y, z = (q[..., k] for k in range(4))
    rows = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ]
    return np.stack([np.stack(row, axis=-1) for row in rows], axis=-2)


def _slerp(q0: np.ndarray, q1: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Slerp of unit quaternions, broadcasting ``q0, q1 (..., 4)`` with ``t (...)``."""
    flip = np.sum(q0 * q1, axis=-1, keepdims=True) < 0
    q1 = np.where(flip, -q1, q1)  # shortest arc: q and -q are the same rotation
    # the angle from chord lengths stays accurate near 0, unlike arccos(dot)
    theta = 2 * np.arctan2(
        np.linalg.norm(q1 - q0, axis=-1, keepdims=True),
        np.linalg.norm(q1 + q0, axis=-1, keepdims=True),
    )
    t = t[..., None]
    near = theta < SLERP_LINEAR_BELOW
    safe = np.where(near, 1.0, theta)
    sine = np.sin(safe)
    a = np.where(near, 1 - t, np.sin((1 - t) * safe) / sine)
    b = np.where(near, t, np.sin(t * safe) / sine)
    q = a * q0 + b * q1
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def slerp(q0: Any, q1: Any, t: Any) -> np.ndarray:
    """Spherical linear interpolation of unit quaternions.

    ``slerp(q0, q1, t) = sin((1 - t) theta) / sin(theta) q0 + sin(t theta) /
    sin(theta) q1`` with ``cos(theta) = q0 . q1``: the rotation turns about one
    fixed axis at constant angular speed, by ``2 theta`` in total. If
    ``q0 . q1 < 0`` then ``q1`` is replaced by ``-q1`` (the same rotation) so
    the shorter of the two arcs is taken. For nearly equal quaternions
    (``theta < 1e-6``) normalized linear interpolation is used instead of
    dividing by ``sin(theta) ~ 0``.

    Parameters
    ----------
    q0, q1 : array_like, shape (..., 4)
        Quaternions ``(w, x, y, z)``; normalized first.
    t : float or array_like
        In ``[0, 1]``; broadcast against the leading axes of ``q0`` and ``q1``.

    Returns
    -------
    ndarray, shape ``broadcast(q0[..., 0], q1[..., 0], t) + (4,)``
    """
    q0 = _as_quaternions(q0, "q0")
    q1 = _as_quaternions(q1, "q1")
    t = as_finite_array(t, "t")
    if t.size and (t.min() < 0 or t.max() > 1):
        raise ValueError(f"t must lie in [0, 1], got {t.min() if t.min() < 0 else t.max():g}")
    shape = np.broadcast_shapes(q0.shape[:-1], q1.shape[:-1], t.shape)
    q0 = np.broadcast_to(q0, shape + (4,))
    q1 = np.broadcast_to(q1, shape + (4,))
    return _slerp(q0, q1, np.broadcast_to(t, shape))


def slerp_matrices(R0: Any, R1: Any, t: Any) -> np.ndarray:
    """Slerp between rotation matrices (through their quaternions), shape ``(..., 3, 3)``."""
    return matrix_from_quaternion(
        slerp(quaternion_from_matrix(R0), quaternion_from_matrix(R1), t)
    )


def rotation_angle(R0: Any, R1: Any = None) -> np.ndarray:
    """Angle in radians of the rotation ``R0`` (or of ``R0^T R1``, the turn from
    ``R0`` to ``R1``), in ``[0, pi]``.

    3-D: ``2 atan2(|v|, |w|)`` of the quaternion ``(w, v)``, which is exact
    near 0 and near pi, unlike ``arccos((tr R - 1) / 2)``. 2-D: the absolute
    turn angle.
    """
    R0 = as_finite_array(R0, "R0")
    relative = R0 if R1 is None else np.swapaxes(R0, -1, -2) @ as_finite_array(R1, "R1")
    if relative.shape[-2:] == (2, 2):
        return np.abs(np.arctan2(relative[..., 1, 0], relative[..., 0, 0]))
    q = quaternion_from_matrix(relative)
    return 2 * np.arctan2(np.linalg.norm(q[..., 1:], axis=-1), np.abs(q[..., 0]))


def rotation_2d(angle: Any) -> np.ndarray:
    """2-D rotation matrices ``[[cos a, -sin a], [sin a, cos a]]``, shape
    ``angle.shape + (2, 2)``."""
    a = as_finite_array(angle, "angle")
    c, s = np.cos(a), np.sin(a)
    return np.stack([np.stack([c, -s], -1), np.stack([s, c], -1)], -2)


def axis_angle(axis: Any, angle: Any) -> np.ndarray:
    """3-D rotation by ``angle`` (radians) about ``axis`` (Rodrigues):
    ``R = I + sin(a) K + (1 - cos(a)) K^2`` with ``K`` the cross-product matrix
    of the unit axis. Shape ``angle.shape + (3, 3)``."""
    axis = as_direction(axis, "axis")
    kx, ky, kz = axis / np.linalg.norm(axis)
    K = np.array([[0.0, -kz, ky], [kz, 0.0, -kx], [-ky, kx, 0.0]])
    a = as_finite_array(angle, "angle")[..., None, None]
    return np.eye(3) + np.sin(a) * K + (1 - np.cos(a)) * (K @ K)
