"""The self-check machinery behind the lessons' exercises.

A check never raises into the notebook: it prints a clear ✓ when the answer
is right, and a hint otherwise (including when the answer cannot even be
evaluated, e.g. it has the wrong shape or raises).

One rule for numbers (:data:`RULE`, :func:`accepts`): every numeric exercise
declares the precision it wants, ``k`` decimals (or ``k`` significant
digits), and its check

- accepts an answer by this rule: the exact value rounded or cut to the
  precision asked for passes, and so does any answer no further from the
  exact value than half a unit of the last digit asked for. With 3 decimals
  and the exact value 0.12867: 0.129 (rounded), 0.128 (cut), 0.1287 and
  anything from 0.12817 to 0.12917 pass; 0.127 and 0.1293 do not. A vector
  or matrix is judged entry by entry (:func:`accepted_entries`);
- answers "right, but give k decimals" when the answer is the exact value
  correctly rounded to fewer decimals (keeping at least its first
  significant digit), never a hint about the method;
- gives the exercise's hints for every other answer.

Every message is written in English and shown in splinekit's language
(:mod:`splinekit.language`): the German lessons' checks answer in German.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..language import sentence, text

__all__ = [
    "RULE",
    "rule",
    "accepts",
    "accepted_entries",
    "Precision",
    "Result",
    "report",
    "shown_name",
    "close",
    "exercise",
    "as_array",
    "as_numbers",
    "as_integers",
]

#: Relative slack on the bounds below: answers computed in floating point
#: land a few ulps beside the decimal they mean.
_SLACK = 1e-9

#: The rule of every numeric self-check, in the words lesson 00 uses.
RULE = (
    "the exact value rounded or cut to the precision asked for passes, and so does any "
    "answer no further from the exact value than half a unit of the last digit asked for"
)


def rule() -> str:
    """:data:`RULE` in splinekit's language (:mod:`splinekit.language`), for
    feedback written in the language of the lesson."""
    return text(RULE)


@dataclass(frozen=True)
class Precision:
    """The precision a numeric exercise asks for: ``decimals`` or ``digits``.

    ``Precision(decimals=3)`` wants three decimals; ``Precision(digits=2)``
    two significant digits (counted on the largest entry of the exact
    answer, so ``0.128`` has its ``k`` at 2 decimals). ``str()`` gives the
    phrase for the lesson text, e.g. ``"3 decimals"``.
    """

    decimals: int | None = None
    digits: int | None = None

    def __post_init__(self) -> None:
        if (self.decimals is None) == (self.digits is None):
            raise ValueError("give exactly one of decimals and digits")
        if self.digits is not None and self.digits < 1:
            raise ValueError(f"digits must be at least 1, got {self.digits}")

    def __str__(self) -> str:
        if self.digits is not None:
            if self.digits == 1:
                return text("1 significant digit")
            return text("{count} significant digits", count=self.digits)
        if self.decimals == 1:
            return text("1 decimal")
        return text("{count} decimals", count=self.decimals)

    @property
    def sentence(self) -> str:
        """The sentence a lesson puts under the exercise (in splinekit's language)."""
        return text("Give your answer to {precision} (more are fine).", precision=self)

    @property
    def phrase(self) -> str:
        """The part of :attr:`sentence` every exercise's text holds, however
        it words the rest: ``"to 3 decimals (more are fine)"``."""
        return text("to {precision} (more are fine)", precision=self)

    def places(self, expected: Any) -> int:
        """The decimal place ``k`` that must be right, for this exact answer."""
        if self.decimals is not None:
            return self.decimals
        largest = float(np.max(np.abs(np.asarray(expected, dtype=float)), initial=0.0))
        if largest == 0.0:
            return self.digits - 1
        return self.digits - 1 - int(np.floor(np.log10(largest)))

    def grade(self, answer: Any, expected: Any) -> str:
        """``"ok"``, ``"rounded"`` (right, but to fewer decimals) or ``"wrong"``,
        entry by entry: all ok is ok; ok or rounded is rounded."""
        read = _read(answer, expected)
        if read is None:
            return "wrong"
        a, x = read
        k = self.places(x)
        ok = accepted_entries(a, x, self)
        if np.all(ok):
            return "ok"
        # with decimals asked, fewer decimals means down to a whole number; with
        # significant digits, fewer digits may end before the decimal point
        whole = self.digits is None
        # an array is rounded as a whole: an entry far smaller than the largest
        # may round to zero (0.026 to one decimal is 0.0) as long as the
        # largest entry keeps its first digit
        scale = float(np.max(np.abs(x)))
        rounded = [_rounded(ai, xi, k, whole, scale)
                   for ai, xi in zip(a[~ok].ravel(), x[~ok].ravel(), strict=True)]
        return "rounded" if all(rounded) else "wrong"

    def matches(self, answer: Any, expected: Any) -> bool:
        """``answer`` is ``expected`` at this precision, or it rounded further:
        what a check uses to recognize a typical mistake however it is rounded."""
        return self.grade(answer, expected) != "wrong"


def _precision(precision: Precision | int) -> Precision:
    if isinstance(precision, Precision):
        return precision
    if isinstance(precision, (int, np.integer)) and not isinstance(precision, bool):
        return Precision(decimals=int(precision))
    raise TypeError(
        "precision must be a Precision (e.g. Precision(decimals=3)) or a number of decimals, "
        f"got {type(precision).__name__}"
    )


def _read(answer: Any, exact: Any) -> tuple[np.ndarray, np.ndarray] | None:
    """Answer and exact value as float arrays of the same shape, the answer
    finite; None when the answer is not such an array."""
    x = np.asarray(exact, dtype=float)
    try:
        a = np.asarray(answer, dtype=float)
    except (TypeError, ValueError):
        return None
    if a.shape != x.shape or not np.all(np.isfinite(a)):
        return None
    return a, x


def _cut(x: np.ndarray, k: int) -> np.ndarray:
    """``x`` cut (truncated towards zero) after the ``k``-th decimal. The
    nudge keeps an exact value that floating point writes a hair below its
    decimal (0.29 is 0.28999...) from losing that decimal."""
    scaled = np.asarray(x, dtype=float) * 10.0**k
    return np.trunc(scaled + np.sign(scaled) * _SLACK * np.maximum(1.0, np.abs(scaled))) / 10.0**k


def _within(a: np.ndarray, x: np.ndarray, k: int) -> np.ndarray:
    """The rule, entry by entry, at ``k`` decimals: ``a`` is no further from
    ``x`` than half a unit of the ``k``-th decimal, or ``a`` is ``x`` cut to
    ``k`` decimals."""
    unit = 10.0**-k
    near = np.abs(a - x) <= 0.5 * unit * (1 + _SLACK)
    cut = np.abs(a - _cut(x, k)) <= _SLACK * unit
    return near | cut


def accepted_entries(answer: Any, exact: Any, precision: Precision | int) -> np.ndarray:
    """Which entries of ``answer`` the self-checks' rule accepts.

    The rule (:data:`RULE`): the exact value rounded or cut to the precision
    asked for passes, and so does any answer no further from the exact
    value than half a unit of the last digit asked for. For ``k`` decimals
    that is ``|answer - exact| <= 0.5 * 10**-k``, or ``answer`` equal to
    ``exact`` with every decimal after the ``k``-th cut off. With
    significant digits, ``k`` is counted on the largest entry of ``exact``
    (:meth:`Precision.places`) and holds for every entry.

    Parameters
    ----------
    answer : array_like
        The answer, of the shape of ``exact``.
    exact : array_like
        The exact value.
    precision : Precision or int
        The precision asked for; an int is a number of decimals.

    Returns
    -------
    numpy.ndarray of bool, shape of ``exact``
        True where the entry is accepted: the per-entry form, for partial
        credit. An answer that is not a finite array of that shape accepts
        no entry; a non-finite entry is not accepted.

    Examples
    --------
    >>> accepted_entries([0.129, 0.127], [0.12867, 0.12867], 3)
    array([ True, False])
    """
    precision = _precision(precision)
    x = np.asarray(exact, dtype=float)
    if not np.all(np.isfinite(x)):
        raise ValueError("exact must be finite numbers")
    try:
        a = np.asarray(answer, dtype=float)
    except (TypeError, ValueError):
        return np.zeros(x.shape, dtype=bool)
    if a.shape != x.shape:
        return np.zeros(x.shape, dtype=bool)
    finite = np.isfinite(a)
    return finite & _within(np.where(finite, a, 0.0), x, precision.places(x))


def accepts(answer: Any, exact: Any, precision: Precision | int) -> bool:
    """True when the self-checks' rule accepts every entry of ``answer``.

    The rule (:data:`RULE`): the exact value rounded or cut to the precision
    asked for passes, and so does any answer no further from the exact
    value than half a unit of the last digit asked for (see
    :func:`accepted_entries`, its per-entry form). This is the test behind
    the ✓ of every numeric self-check; "right, but give k decimals" is
    not accepted.

    Examples
    --------
    >>> accepts(0.128, 0.12867, Precision(decimals=3))   # cut
    True
    >>> accepts(0.13, 0.128, Precision(digits=2)), accepts(0.137, 0.128, Precision(digits=2))
    (True, False)
    """
    return bool(np.all(accepted_entries(answer, exact, precision)))


def _rounded(answer: float, exact: float, k: int, whole: bool, scale: float) -> bool:
    """``answer`` is ``exact`` correctly rounded to ``j < k`` decimals, with
    at least the first significant digit of ``scale`` (the largest entry of
    the exact answer) kept, and ``j >= 0`` when ``whole``: then a whole
    number is the coarsest rounding."""
    if scale == 0.0:
        return False
    first = -int(np.floor(np.log10(scale)))  # decimal place of the first digit
    lowest = max(first, 0) if whole else first
    # some j in lowest .. k-1 writes the answer and rounds the exact value to it
    # (0.0 is written at every j: the rounding of a small entry to zero); a
    # value cut to fewer decimals is not "right, but": 1 for 1.89 is no answer
    return any(
        abs(answer - round(answer, j)) <= _SLACK * 10.0**-j
        and abs(answer - exact) <= 0.5 * 10.0**-j * (1 + _SLACK)
        for j in range(lowest, k)
    )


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
        colour = "#1a7f37" if self.ok else "#9a6700"  # green ✓; amber ✗ and ≈
        return f'<span style="color:{colour};font-weight:600">{self.message}</span>'


_NUMBERED = re.compile(r"Exercise (\d+)")


def shown_name(name: str) -> str:
    """An exercise's name as shown, in splinekit's language: ``"Exercise 2"``
    is ``"Aufgabe 2"`` in German; any other name is shown as it is."""
    numbered = _NUMBERED.fullmatch(name)
    if numbered:
        return text("Exercise {number}", number=numbered.group(1))
    return name


def report(ok: bool, name: str, hint: str) -> Result:
    """A printed ✓ or hint for exercise ``name``."""
    if ok:
        return Result(True, text("✓ {name}: correct.", name=shown_name(name)))
    return Result(False, text("✗ {name}: not yet. Hint: {hint}", name=shown_name(name),
                              hint=sentence(hint)))


def close(answer: Any, expected: Any, *, atol: float = 1e-9, rtol: float = 1e-9) -> bool:
    """True when ``answer`` is numerically ``expected`` (same shape)."""
    try:
        a = np.asarray(answer, dtype=float)
        b = np.asarray(expected, dtype=float)
    except (TypeError, ValueError):
        return False
    return a.shape == b.shape and bool(np.allclose(a, b, atol=atol, rtol=rtol))


def exercise(
    name: str,
    *,
    precision: Precision | None = None,
    expected: Any = None,
    shape: tuple[int, ...] | None = None,
    reshape: bool = False,
    align: Callable[[np.ndarray, np.ndarray], np.ndarray] | None = None,
) -> Callable[[Callable[..., Any]], Callable[..., Result]]:
    """Decorate a checker into a safe self-check.

    Without ``precision`` the checker is ``f(answer) -> (ok, hint)``. With
    it the exercise is numeric: ``expected`` (the exact answer, or a
    function returning it) is compared under the :class:`Precision` rule,
    the answer read as an array of ``shape`` (any nesting if ``reshape``)
    and, if given, ``align(answer, expected)`` first (e.g. put two times in
    order, or an angle into the turn nearest the expected one). Only an
    answer that is neither right nor right-but-rounded reaches the checker,
    ``f(answer) -> hint``.

    Exceptions raised while judging the answer become a hint naming the
    problem, so a student never sees a stack trace. The check carries
    ``name``, ``precision`` (or None), ``decimals`` and ``digits``.
    """
    if precision is not None and (expected is None or shape is None):
        raise ValueError("a numeric exercise needs expected and shape")

    def exact() -> np.ndarray:
        return np.asarray(expected() if callable(expected) else expected, dtype=float)

    def wrap(judge: Callable[..., Any]) -> Callable[..., Result]:
        def check(*args: Any, **kwargs: Any) -> Result:
            if args and args[0] is Ellipsis:
                return Result(False, text("… {name}: replace the ... with your answer, then run "
                                          "again.", name=shown_name(name)))
            try:
                if precision is None:
                    ok, hint = judge(*args, **kwargs)
                    return report(bool(ok), name, hint)
                answer = args[0] if args else kwargs.get("answer")
                array = as_array(answer, shape, reshape=reshape)
                if array is not None:
                    target = exact()
                    if align is not None:
                        array = align(array, target)
                    grade = precision.grade(array, target)
                    if grade == "ok":
                        return report(True, name, "")
                    if grade == "rounded":
                        return Result(False, text("≈ {name}: right, but give {precision}.",
                                                  name=shown_name(name), precision=precision))
                hint = judge(*args, **kwargs)
            except Exception as error:  # the point: never a traceback for a student
                return Result(False, text(
                    "✗ {name}: your answer could not be checked ({error}). Check its type and "
                    "shape.", name=shown_name(name), error=f"{type(error).__name__}: {error}"))
            return report(False, name, hint)

        check.__name__ = judge.__name__
        check.__doc__ = judge.__doc__
        check.name = name
        check.precision = precision
        check.decimals = None if precision is None else precision.decimals
        check.digits = None if precision is None else precision.digits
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
