"""Input checks shared by every public entry point.

Each function either returns a clean numpy array or raises a ``ValueError`` /
``TypeError`` whose message names the argument and says what was expected,
so that a student reading the message knows what to change.
"""

from __future__ import annotations

import numbers
from typing import Any

import numpy as np

__all__ = [
    "as_points",
    "as_parameter",
    "as_derivative",
    "as_increasing",
    "as_finite_array",
    "as_real",
    "check_domain",
    "check_three_k_plus_one",
    "as_rotations",
    "as_choice",
    "as_direction",
    "as_index",
    "as_xy",
]

# Parameters this close to an end of the domain (relative to its length) are
# rounding, not extrapolation: they are clipped onto the end.
DOMAIN_TOLERANCE = 1e-12


def _describe(value: Any) -> str:
    """Short description of a value for an error message."""
    if isinstance(value, np.ndarray):
        return f"an array of shape {value.shape}"
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


def as_finite_array(value: Any, name: str, *, dtype=float) -> np.ndarray:
    """Convert to a float array and reject NaN / infinite entries."""
    array = _as_array(value, name, dtype)
    # NaN propagates into the minimum and infinity shows at an end: two
    # reductions instead of a boolean array as large as the input
    if array.size and not (np.isfinite(array.min()) and np.isfinite(array.max())):
        _not_finite(array, name)
    return array


def _as_array(value: Any, name: str, dtype=float) -> np.ndarray:
    if isinstance(value, (str, bytes)):
        raise TypeError(f"{name} must be numbers, got the string {value!r}")
    try:
        array = np.asarray(value, dtype=dtype)
    except OverflowError as error:  # a Python int beyond the float range
        raise ValueError(
            f"{name} must be finite, but contains a number too large for a float"
        ) from error
    except (TypeError, ValueError) as error:
        raise TypeError(f"{name} must be numbers, got {_describe(value)}") from error
    return array


def _not_finite(array: np.ndarray, name: str) -> None:
    bad = np.argwhere(~np.isfinite(array))
    where = tuple(int(i) for i in bad[0]) if array.ndim else ()
    raise ValueError(
        f"{name} must be finite, but contains NaN or infinity"
        + (f" (first at index {where if len(where) > 1 else where[0]})" if where else "")
    )


def as_real(value: Any, name: str) -> float:
    """A single finite real number."""
    if isinstance(value, bool) or not isinstance(value, (numbers.Real, np.ndarray, np.generic)):
        raise TypeError(f"{name} must be a real number, got {_describe(value)}")
    array = as_finite_array(value, name)
    if array.ndim != 0:
        raise TypeError(f"{name} must be a single number, got {_describe(value)}")
    return float(array)


def as_points(
    points: Any,
    name: str = "points",
    *,
    min_count: int = 2,
    dims: tuple[int, ...] = (1, 2, 3),
) -> np.ndarray:
    """Control points as an ``(n, dim)`` float array.

    A 1-D sequence of numbers is read as ``n`` points of dimension 1.
    """
    array = as_finite_array(points, name)
    if array.ndim == 1:
        array = array[:, None]
    if array.ndim != 2:
        raise ValueError(
            f"{name} must be an (n, dim) array with one point per row, got shape {array.shape}"
        )
    count, dim = array.shape
    if dim not in dims:
        allowed = ", ".join(map(str, dims))
        raise ValueError(
            f"{name} must have {allowed} coordinates per point (columns), got {dim}; "
            "points are the rows of the array"
        )
    if count < min_count:
        raise ValueError(f"{name} needs at least {min_count} points, got {count}")
    return array


def check_three_k_plus_one(count: int, name: str = "points") -> int:
    """Number of 4-point groups sharing their ends: ``count = 3k + 1``, k >= 1."""
    if count < 4 or (count - 1) % 3:
        below = max(4, 3 * ((count - 1) // 3) + 1)
        above = 3 * ((count - 1) // 3 + 1) + 1
        hint = f"{below} or {above}" if below != above and below <= count else f"{max(4, above)}"
        raise ValueError(
            f"{name} must hold 3k+1 points (4, 7, 10, ...) so that groups of four share their "
            f"end points, got {count}; try {hint}"
        )
    return (count - 1) // 3


def as_increasing(values: Any, name: str, *, count: int | None = None) -> np.ndarray:
    """A 1-D array of strictly increasing finite numbers."""
    array = as_finite_array(values, name)
    if array.ndim != 1:
        raise ValueError(f"{name} must be a 1-D sequence of numbers, got shape {array.shape}")
    if count is not None and array.size != count:
        raise ValueError(f"{name} must have {count} entries (one per point), got {array.size}")
    if array.size >= 2:
        gaps = np.diff(array)
        if np.any(gaps <= 0):
            i = int(np.argmax(gaps <= 0))
            kind = "repeated" if gaps[i] == 0 else "decreasing"
            raise ValueError(
                f"{name} must be strictly increasing, but entry {i + 1} ({array[i + 1]:g}) "
                f"follows {array[i]:g} ({kind})"
            )
    return array


def as_tcb(value: Any, name: str, count: int) -> np.ndarray:
    """A Kochanek-Bartels parameter (tension, continuity or bias): one number
    or one per point, each in ``[-1, 1]``; returned with one per point."""
    array = as_finite_array(value, name)
    if array.ndim == 0:
        array = np.full(count, float(array))
    if array.shape != (count,):
        raise ValueError(
            f"{name} must be one number or one per point ({count}), got shape {array.shape}"
        )
    if np.any(np.abs(array) > 1):
        raise ValueError(f"{name} must lie in [-1, 1], got {array[np.abs(array) > 1][0]:g}")
    return array


def as_knots(times: Any, count: int) -> np.ndarray:
    """Parameters of ``count`` points: ``0, 1, ..., count - 1`` by default,
    else ``times`` checked to be strictly increasing with one entry per point."""
    if times is None:
        return np.arange(float(count))
    return as_increasing(times, "times", count=count)


def as_derivative(derivative: Any) -> int:
    """A derivative order: a non-negative integer."""
    if isinstance(derivative, bool) or not isinstance(derivative, numbers.Integral):
        raise TypeError(
            f"derivative must be a non-negative integer (0, 1, 2, ...), got {_describe(derivative)}"
        )
    if derivative < 0:
        raise ValueError(f"derivative must be a non-negative integer, got {derivative}")
    return int(derivative)


def check_domain(t: np.ndarray, domain: tuple[float, float], name: str = "t") -> np.ndarray:
    """Reject parameters outside ``domain``; clip rounding-sized overshoot onto
    the ends. Parameters inside the domain come back as given (no copy)."""
    if not t.size:
        return t
    return _in_domain(t, t.min(), t.max(), domain, name)


def _in_domain(
    t: np.ndarray, low: float, high: float, domain: tuple[float, float], name: str
) -> np.ndarray:
    start, end = domain
    slack = DOMAIN_TOLERANCE * max(1.0, end - start)
    if low < start - slack or high > end + slack:
        worst = low if low < start - slack else high
        raise ValueError(
            f"{name} must lie in the domain [{start:g}, {end:g}], got {worst:g}"
        )
    return t if start <= low and high <= end else np.clip(t, start, end)


def as_parameter(t: Any, domain: tuple[float, float], name: str = "t") -> np.ndarray:
    """Parameter values as a finite float array inside ``domain`` (as given,
    without a copy, when nothing needs clipping)."""
    array = _as_array(t, name)
    if not array.size:
        return array
    low, high = array.min(), array.max()  # one look at the values for both checks
    if not (np.isfinite(low) and np.isfinite(high)):
        _not_finite(array, name)
    return _in_domain(array, low, high, domain, name)


# Tolerance for "is a rotation matrix": |R^T R - I| and |det R - 1| per entry.
# Keys typed with a few decimals (cos 30 deg = 0.866) are accepted; a scaled
# or sheared matrix is not.
ROTATION_TOLERANCE = 1e-6


def as_rotations(
    value: Any, name: str, *, count: int | None = None, dim: int | None = None
) -> np.ndarray:
    """Rotation matrices as an ``(n, dim, dim)`` array (columns: the axes).

    Each matrix must be orthonormal (``R^T R = I``) and right-handed
    (``det R = +1``), within :data:`ROTATION_TOLERANCE`; a reflection or a
    scaled matrix is rejected with the index of the first bad key.
    """
    array = as_finite_array(value, name)
    if array.ndim != 3 or array.shape[1] != array.shape[2] or array.shape[1] not in (2, 3):
        expected = f"({count if count is not None else 'n'}, {dim or 'dim'}, {dim or 'dim'})"
        raise ValueError(
            f"{name} must be an array of shape {expected}: one rotation matrix per key, "
            f"columns x, y(, z); got shape {array.shape}"
        )
    if dim is not None and array.shape[1] != dim:
        raise ValueError(
            f"{name} must hold {dim}x{dim} matrices to match {dim}-D positions, "
            f"got {array.shape[1]}x{array.shape[2]}"
        )
    if count is not None and array.shape[0] != count:
        raise ValueError(
            f"{name} must have one matrix per key ({count}), got {array.shape[0]}"
        )
    identity = np.eye(array.shape[1])
    gram = np.einsum("nji,njk->nik", array, array)
    off = np.abs(gram - identity).max(axis=(1, 2))
    if np.any(off > ROTATION_TOLERANCE):
        i = int(np.argmax(off > ROTATION_TOLERANCE))
        raise ValueError(
            f"{name}[{i}] is not a rotation matrix: its columns are not orthonormal "
            f"(|R^T R - I| = {off[i]:.3g}); give unit, mutually perpendicular axes"
        )
    det = np.linalg.det(array)
    if np.any(np.abs(det - 1) > ROTATION_TOLERANCE):
        i = int(np.argmax(np.abs(det - 1) > ROTATION_TOLERANCE))
        raise ValueError(
            f"{name}[{i}] is not a rotation matrix: det = {det[i]:.3g}, expected +1 "
            "(a reflection is left-handed; columns must be x, y, z with z = x cross y)"
        )
    return array


def as_choice(value: Any, name: str, choices: tuple[str, ...]) -> str:
    """One of a fixed set of names."""
    allowed = ", ".join(map(repr, choices))
    if not isinstance(value, str):
        raise TypeError(f"{name} must be one of {allowed}; got {_describe(value)}")
    if value not in choices:
        raise ValueError(f"{name} must be one of {allowed}; got {value!r}")
    return value


def as_direction(value: Any, name: str) -> np.ndarray:
    """A 3-D direction vector: three finite numbers, not all zero."""
    vector = as_finite_array(value, name)
    if vector.shape != (3,):
        raise ValueError(f"{name} must be a 3-D vector such as (0, 0, 1), got shape {vector.shape}")
    if not np.linalg.norm(vector) > 0:
        raise ValueError(f"{name} must not be the zero vector")
    return vector


# -- arc length, speed and motion -------------------------------------------


# Counts beyond this (steps, samples, degrees, ...) are a typo, not a request:
# they would overflow a float or exhaust the memory.
MAX_COUNT = 10**9


def as_count(value: Any, name: str, *, minimum: int = 1, what: str = "") -> int:
    """A whole number ``>= minimum`` (a number of steps, samples, ...)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(
            f"{name} must be an integer >= {minimum}{what}, got {_describe(value)}"
        )
    if value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}{what}, got {value}")
    if value > MAX_COUNT:
        raise ValueError(f"{name} must be at most {MAX_COUNT:,}{what}, got {_describe(value)}")
    return int(value)


def as_unit_time(t: Any, name: str = "time") -> np.ndarray:
    """Normalized times: a finite float array inside ``[0, 1]``."""
    return check_domain(as_finite_array(t, name), (0.0, 1.0), name)


def check_callable(value: Any, name: str, expected: str) -> None:
    """Reject a value that cannot be called (a motion curve, ...)."""
    if not callable(value):
        raise TypeError(f"{name} must be {expected}; got {_describe(value)}")


def check_unit_interval(values: np.ndarray, name: str, times: np.ndarray) -> np.ndarray:
    """Values a motion function returned: finite and inside ``[0, 1]``
    (rounding-sized overshoot is clipped)."""
    bad = ~np.isfinite(values)
    slack = DOMAIN_TOLERANCE
    bad |= (values < -slack) | (values > 1 + slack)
    if np.any(bad):
        i = int(np.argmax(bad))
        raise ValueError(
            f"{name} must map time in [0, 1] to distance in [0, 1], but gives "
            f"{values.flat[i]:g} at time {times.flat[i]:g}"
        )
    return np.clip(values, 0.0, 1.0)


# -- interactive figures ------------------------------------------------------


def as_index(value: Any, name: str, count: int) -> int:
    """A point number in ``0 .. count - 1`` (which point a widget moves)."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral):
        raise TypeError(f"{name} must be an integer point number, got {_describe(value)}")
    if not 0 <= value < count:
        raise ValueError(f"{name} must be in 0..{count - 1}, got {value}")
    return int(value)


def as_xy(value: Any, name: str = "xy") -> np.ndarray:
    """One 2-D point ``(x, y)`` of finite numbers."""
    point = as_finite_array(value, name)
    if point.shape != (2,):
        raise ValueError(f"{name} must be one point (x, y), got shape {point.shape}")
    return point
