"""The precision rule of the numeric self-checks, asserted for one exercise.

Used by every tests/test_exercises_lessonNN.py: for each numeric exercise it
gives the exact answer (computed in the test, not taken from the check) and a
typical wrong answer, and :func:`assert_precision_rule` checks

- the exact answer passes, and so does it rounded or cut to the stated
  precision, and any answer just inside half a unit of the last asked digit
  (on either side, every entry); just outside it fails, on every entry or on
  one alone;
- rounded one decimal (or digit) too far, or further as long as the
  largest entry keeps its first digit, it gets "right, but give k
  decimals" and no method hint (where rounding further changes the answer
  at all; answers that are whole numbers cannot be rounded too far);
- the wrong answer gets a hint, and so does the same mistake rounded.
"""

from __future__ import annotations

from decimal import ROUND_DOWN, Decimal

import numpy as np

from splinekit.exercises import Precision, accepts


def cut(exact: np.ndarray, places: int) -> np.ndarray:
    """Every entry with the decimals after the ``places``-th cut off (towards
    zero), done in decimal arithmetic on the shortest repr of each float."""
    quantum = Decimal(1).scaleb(-places)
    return np.vectorize(
        lambda v: float(Decimal(repr(float(v))).quantize(quantum, rounding=ROUND_DOWN)))(exact)


def assert_border(check, exact: np.ndarray, places: int) -> None:
    """Just inside half a unit of the ``places``-th decimal passes, just
    outside does not; the cut value passes."""
    unit = 10.0**-places
    away = np.where(exact < 0, -1.0, 1.0)       # away from zero: never the cut value
    for inside in (exact + 0.49 * unit * away, exact - 0.49 * unit * away):
        result = check(inside)
        assert result.ok, (inside, result.message)
        assert accepts(inside, exact, check.precision)
    cut_value = cut(exact, places)
    assert check(cut_value).ok, (cut_value, check(cut_value).message)
    outside = exact + 0.51 * unit * away
    result = check(outside)
    assert not result.ok and result.message.startswith("✗"), (outside, result.message)
    assert not accepts(outside, exact, check.precision)
    toward_zero = exact - 0.51 * unit * away
    if not np.allclose(toward_zero, cut_value, rtol=0, atol=1e-3 * unit):
        assert not check(toward_zero).ok, (toward_zero, check(toward_zero).message)
    for entry in range(exact.size):             # each entry on its own
        one = exact.copy()
        one.flat[entry] += 0.51 * unit * away.flat[entry]
        assert not check(one).ok, (one, check(one).message)


def too_rounded(exact: np.ndarray, places: int, whole: bool) -> np.ndarray | None:
    """The exact answer rounded to the most decimals below ``places`` that
    change it, keeping the first significant digit of every entry (and at
    least a whole number when ``whole``); None when rounding further changes
    nothing (whole-number answers)."""
    nonzero = np.abs(exact[exact != 0])
    if nonzero.size == 0:
        return None
    first = int(np.max(-np.floor(np.log10(nonzero))))  # the last entry's first digit
    if whole:
        first = max(first, 0)
    for j in range(places - 1, first - 1, -1):
        rounded = np.round(exact, j)
        if np.any(np.abs(rounded - exact) > 10.0**-places):
            return rounded
    return None


def assert_precision_rule(check, exact, wrong, *, rounds: bool = True) -> None:
    """The rule for one exercise; ``rounds=False`` for a whole-number answer."""
    exact = np.asarray(exact, dtype=float)
    precision = check.precision
    assert isinstance(precision, Precision)
    assert (check.decimals, check.digits) == (precision.decimals, precision.digits)
    places = precision.places(exact)

    assert check(exact).ok, check(exact).message
    assert check(exact.tolist()).ok
    for k in (places, places + 1, places + 3):
        result = check(np.round(exact, k))
        assert result.ok, (k, result.message)
    assert_border(check, exact, places)

    far = too_rounded(exact, places, whole=precision.digits is None)
    if rounds:
        assert far is not None, "this answer cannot be rounded too far: pass rounds=False"
        result = check(far)
        assert not result.ok
        assert result.message == f"≈ {check.name}: right, but give {precision}.", result.message
        assert "Hint" not in result.message
        # every coarser rounding that keeps the largest entry's first digit
        # (small entries may become 0.0 on the way) is "right, but" too
        largest = float(np.max(np.abs(exact)))
        first = int(-np.floor(np.log10(largest)))
        if precision.digits is None:
            first = max(first, 0)
        for j in range(first, places - 1):
            coarse = np.round(exact, j)
            if np.all(np.abs(coarse - exact) <= 10.0**-places):
                continue
            result = check(coarse)
            assert result.message == f"≈ {check.name}: right, but give {precision}.", (
                j, result.message)
    else:
        assert far is None, f"{far} is a rounded answer: test it"
        assert np.all(exact == np.round(exact, max(places - 1, 0)))

    result = check(wrong)
    assert not result.ok and result.message.startswith("✗"), result.message
    assert "Hint:" in result.message and "right, but" not in result.message
    wrong = np.asarray(wrong, dtype=float)
    rounded_wrong = check(np.round(wrong, places - 1 if places > 0 else places))
    assert not rounded_wrong.ok and "Hint:" in rounded_wrong.message
