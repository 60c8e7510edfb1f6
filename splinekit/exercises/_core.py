"""The self-check machinery behind the lessons' exercises.

A check never raises into the notebook: it prints a clear ✓ when the answer
is right, and a hint otherwise (including when the answer cannot even be
evaluated, e.g. it has the wrong shape or raises).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["Result", "report", "close", "exercise", "as_array", "as_numbers", "as_integers"]


@dataclass(frozen=True)
class Result:
    """Outcome of one self-check: ``ok`` and the message shown."""

    ok: bool
    message: str

    def __bool__(self) -> bool:
        return self.ok

    def __repr__(self) -> str:
        return self.message

    def _repr_html_(self) -> str:
        colour = "#1a7f37" if self.ok else "#9a6700"
        return f'<span style="color:{colour};font-weight:600">{self.message}</span>'


def report(ok: bool, name: str, hint: str) -> Result:
    """A printed ✓ or hint for exercise ``name``."""
    if ok:
        return Result(True, f"✓ {name}: correct.")
    return Result(False, f"✗ {name}: not yet. Hint: {hint}")


def close(answer: Any, expected: Any, *, atol: float = 1e-9, rtol: float = 1e-9) -> bool:
    """True when ``answer`` is numerically ``expected`` (same shape)."""
    try:
        a = np.asarray(answer, dtype=float)
        b = np.asarray(expected, dtype=float)
    except (TypeError, ValueError):
        return False
    return a.shape == b.shape and bool(np.allclose(a, b, atol=atol, rtol=rtol))


def exercise(name: str) -> Callable[[Callable[..., tuple[bool, str]]], Callable[..., Result]]:
    """Decorate a checker ``f(answer, ...) -> (ok, hint)`` into a safe self-check.

    Exceptions raised while judging the answer become a hint naming the
    problem, so a student never sees a stack trace.
    """

    def wrap(judge: Callable[..., tuple[bool, str]]) -> Callable[..., Result]:
        def check(*args: Any, **kwargs: Any) -> Result:
            if args and args[0] is Ellipsis:
                return Result(False, f"… {name}: replace the ... with your answer, then run again.")
            try:
                ok, hint = judge(*args, **kwargs)
            except Exception as error:  # the point: never a traceback for a student
                return Result(
                    False,
                    f"✗ {name}: your answer could not be checked "
                    f"({type(error).__name__}: {error}). Check its type and shape.",
                )
            return report(bool(ok), name, hint)

        check.__name__ = judge.__name__
        check.__doc__ = judge.__doc__
        return check

    return wrap


_NOT_NUMBERS = (str, bytes, dict, set)


def as_array(answer: Any, shape: tuple[int, ...], *, reshape: bool = False) -> np.ndarray | None:
    """The answer as a finite float array of ``shape``, or None if it is not one.

    With ``reshape``, any array of the right number of entries is accepted
    and reshaped (a 3x3 matrix given as nine numbers).
    """
    if answer is None or isinstance(answer, _NOT_NUMBERS):
        return None
    try:
        array = np.asarray(answer, dtype=float)
    except (TypeError, ValueError):
        return None
    if not np.all(np.isfinite(array)):
        return None
    if reshape:
        return array.reshape(shape) if array.size == int(np.prod(shape)) else None
    return array if array.shape == tuple(shape) else None


def as_numbers(answer: Any, count: int) -> np.ndarray | None:
    """The answer as ``count`` finite floats (any nesting), or None."""
    return as_array(answer, (count,), reshape=True)


def as_integers(answer: Any) -> list[int] | None:
    """The answer as a list of whole numbers (one number is a list of one), or None."""
    if answer is None or isinstance(answer, _NOT_NUMBERS):
        return None
    if isinstance(answer, (int, np.integer)) and not isinstance(answer, bool):
        answer = [answer]
    try:
        array = np.asarray(list(answer), dtype=float)
    except (TypeError, ValueError):
        return None
    if array.ndim != 1 or not np.all(np.isfinite(array)) or not np.all(array == np.round(array)):
        return None
    return [int(v) for v in array]
