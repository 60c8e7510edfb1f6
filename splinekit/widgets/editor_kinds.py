"""The curve kinds a CurveEditor offers: the registry's kinds with what an editor must know.

A kind is named, built and checked in one place, :mod:`splinekit.kinds`.
An :class:`EditorKind` wraps one of its entries (or, for a kind of your own,
a function that builds the curve) and adds what only an editor needs:

- whether the curve is **linear** in its points (``curve(P) = W @ P`` with
  ``W`` independent of ``P``): every kind of the lecture is, so the page
  draws it as ``W @ P`` while the points move; a kind that is not (a
  parametrisation that depends on the points, e.g. chord-length keys) is
  drawn from the kernel's updates instead;
- which **point counts** it takes: ``minimum + step * k`` (3k+1 for a
  Bézier spline and piecewise cubics, at least 4 for a B-spline), so that
  adding and removing points keeps the rule or refuses with a message;
- for kinds of 3k+1 points, how to **split a piece** in two (three new
  points, the same curve), which is how a point is added to them.

:func:`editor_kind` is the one check of a kind's name, :func:`remake_curve`
the one decision whether a curve may be rebuilt on the registry's trusted
path.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType
from typing import Any

import numpy as np

from .. import kinds as registry
from .._validation import as_choice
from ..bezier import Bezier
from ..curve import Curve
from ..language import text
from ..polynomial import PiecewiseCubic

__all__ = ["CURVE_KINDS", "EDITOR_KINDS", "MAX_POINTS", "EditorKind", "editor_kind",
           "kind_options", "remake_curve"]

#: Most control points an editor takes (a polynomial of degree 24 is
#: already far beyond what it shows well).
MAX_POINTS = 25

#: T, C, B of a kind that takes none.
NO_TCB = (0.0, 0.0, 0.0)


def _split_bezier(points: np.ndarray, piece: int, u: float) -> np.ndarray:
    """Piece ``piece`` of a Bézier spline split at local ``u`` by de
    Casteljau: the two halves are again cubic Bézier pieces, same curve."""
    group = points[3 * piece : 3 * piece + 4]
    left, right = Bezier(group).split(u)
    return np.vstack([points[: 3 * piece], left.points, right.points[1:],
                      points[3 * piece + 4 :]])


def _split_interpolating(points: np.ndarray, piece: int, u: float) -> np.ndarray:
    """Piece ``piece`` of a piecewise cubic (through its four points at
    ``t' = 0, 1/3, 2/3, 1``) split at ``u``: each half is the same cubic,
    given by its values at the thirds of its own interval."""
    curve = PiecewiseCubic(points)
    thirds = np.array([1.0, 2.0]) / 3.0
    left = curve.evaluate_segment(np.full(2, piece), u * thirds)
    joint = curve.evaluate_segment(piece, u)
    right = curve.evaluate_segment(np.full(2, piece), u + (1.0 - u) * thirds)
    return np.vstack([points[: 3 * piece + 1], left, joint[None], right,
                      points[3 * piece + 3 :]])


@dataclass(frozen=True)
class EditorKind:
    """One entry of the editor's curve menu.

    Parameters
    ----------
    label : str
        What the menu shows (in English; :meth:`menu_label` gives it in the
        current language).
    build : callable, optional
        ``build(points, tension, continuity, bias) -> Curve``, for a kind of
        your own; leave out for a kind of the registry (``kind``).
    linear : bool
        The curve is ``W @ P`` for a ``W`` independent of the points.
    minimum, step : int
        Point counts allowed: ``minimum, minimum + step, ...``.
    split : callable, optional
        For ``step == 3``: ``split(points, piece, u) -> points`` puts three
        new points into piece ``piece`` at local ``u`` without changing the
        curve.
    kind : splinekit.kinds.CurveKind, optional
        The registry's entry this one wraps (see :meth:`of`).
    """

    label: str
    build: Callable[..., Curve] | None = None
    linear: bool = True
    minimum: int = 2
    step: int = 1
    split: Callable[[np.ndarray, int, float], np.ndarray] | None = None
    kind: registry.CurveKind | None = None

    def __post_init__(self) -> None:
        if (self.build is None) == (self.kind is None):
            raise TypeError("an EditorKind builds its curve either with build (a kind of your "
                            "own) or as the registry's kind, not both and not neither")
        if self.build is not None and not callable(self.build):
            raise TypeError(f"build must be callable, got {type(self.build).__name__}")

    @classmethod
    def of(cls, name: str, **facts: Any) -> EditorKind:
        """The registry's kind ``name`` (its class, options and label), with
        the editor's ``facts`` (``minimum``, ``step``, ``split``)."""
        entry = registry.curve_kind(name)
        return cls(entry.label, kind=entry, **facts)

    def make(self, points: Any, tcb: tuple = NO_TCB, check: bool = True) -> Curve:
        """The curve on ``points`` with T, C, B ``tcb`` (a kind that takes
        none ignores them). ``check=False``: the registry's trusted path, for
        points and options it has accepted already (see :func:`remake_curve`)."""
        if self.kind is None:
            return self.build(points, *tcb)
        tension, continuity, bias = tcb
        return registry.make_curve(self.kind.name, points, check=check, tension=tension,
                                   continuity=continuity, bias=bias)

    def menu_label(self) -> str:
        """The label in the current language: a registry kind's translated
        label (:func:`splinekit.kinds.kind_label`); a label of your own as
        you wrote it."""
        if self.kind is not None and self.label == self.kind.label:
            return registry.kind_label(self.kind.name)
        return self.label

    def allows(self, count: int) -> bool:
        return count >= self.minimum and (count - self.minimum) % self.step == 0

    def counts(self) -> str:
        """The allowed counts, in words (in the current language)."""
        if self.step == 3:
            return text("3k+1 points (4, 7, 10, ...)")
        return text("at least {count} points", count=self.minimum)


#: The lecture's curve kinds in the editor: key -> entry (every kind of the
#: registry but the straight segments).
EDITOR_KINDS: Mapping[str, EditorKind] = MappingProxyType({
    "polynomial": EditorKind.of("polynomial"),
    "piecewise-cubic": EditorKind.of("piecewise-cubic", minimum=4, step=3,
                                     split=_split_interpolating),
    "bezier": EditorKind.of("bezier"),
    "bezier-spline": EditorKind.of("bezier-spline", minimum=4, step=3, split=_split_bezier),
    "b-spline": EditorKind.of("b-spline", minimum=4),
    "b-spline-tripled": EditorKind.of("b-spline-tripled"),
    "natural": EditorKind.of("natural"),
    "catmull-rom": EditorKind.of("catmull-rom"),
    "kochanek-bartels": EditorKind.of("kochanek-bartels"),
})

#: Curve kinds: key -> English label (the menus show kind_options(): in the current language).
CURVE_KINDS = MappingProxyType({key: kind.label for key, kind in EDITOR_KINDS.items()})


def kind_options(kinds: Mapping[str, EditorKind] = EDITOR_KINDS) -> list[tuple[str, str]]:
    """The curve menu's options, ``(label in the current language, key)``."""
    return [(kind.menu_label(), key) for key, kind in kinds.items()]


def editor_kind(key: Any, kinds: Mapping[str, EditorKind] = EDITOR_KINDS) -> EditorKind:
    """The entry of ``kinds`` under ``key``; ``ValueError`` naming the keys if unknown."""
    return kinds[as_choice(key, "kind", tuple(kinds))]


def remake_curve(key: str, points: np.ndarray, last: Mapping | None,
                 tcb: tuple = NO_TCB, kinds: Mapping[str, EditorKind] = EDITOR_KINDS) -> Curve:
    """The curve of kind ``key`` on ``points`` (and T, C, B) for a widget's
    next update, built on the registry's trusted path (no second check of its
    input) when the ``last`` curve (a mapping with its ``"kind"``,
    ``"tcb"`` and ``"points"``) had the same kind, T, C, B and point count:
    then only moved points are new, and a widget checks those on their way
    in. Checked otherwise (a new kind, count or option may be refused)."""
    trusted = (last is not None and last.get("kind") == key
               and tuple(last.get("tcb", NO_TCB)) == tuple(tcb)
               and len(last["points"]) == len(points))
    entry = kinds[key] if trusted else editor_kind(key, kinds)  # checked for the last one
    return entry.make(points, tcb, check=not trusted)
