"""Arc length by quadrature, piece by piece (syllabus section 6).

``s = integral |p'(u)| du`` has no closed form for a cubic, so it is computed
numerically: Gauss-Legendre quadrature on each knot interval (never across a
joint, where a piecewise curve may have a kink), split at the minima of the
speed and halved until two estimates agree. :class:`CurvePieces` is the
curve as the quadrature sees it: its knot intervals, each with a local
parameter ``u in [0, 1]``; the values come from the curve's own evaluation
(the engine's coefficients for its curves), never from a second formula.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from typing import Any

import numpy as np

from .curve import Curve

__all__ = ["CurvePieces", "Partition", "RELATIVE_TOLERANCE", "gauss_legendre"]

#: Accuracy of every arc length, table row and arc-length inverse, relative
#: to the length of the curve. Integrals aim at a tenth of it (the solver's
#: residual adds to their error).
RELATIVE_TOLERANCE = 1e-14
INTEGRATION_SHARE = 0.1
# Gauss-Legendre nodes per interval; how often an interval may be halved.
NODES = 10
MAX_HALVINGS = 50
# Rounding noise of the speed itself (relative): where the two estimates differ
# by no more than this, halving cannot help. A curve evaluated with more noise
# (a high-degree PolynomialCurve) would halve everywhere at every level, so the
# number of intervals is also capped: beyond it the current estimates stand.
NOISE = 64 * np.finfo(float).eps
STALL = 1e-9
MAX_INTERVALS = 1 << 15
# Speeds sampled per piece to find where |p'| has a minimum (see CurvePieces.breaks),
# and how close to an interval end a minimum may be before it is not split off.
BREAK_SAMPLES = 128
BREAK_MARGIN = 1e-12
# Speed minima below this share of a piece's top speed are graded towards
# (see CurvePieces._graded_breaks); shares below the floor count as zero.
GRADE_BELOW = 0.25
GRADE_FLOOR = 1e-14


@cache
def gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Nodes and weights of the ``n``-point Gauss-Legendre rule on ``[-1, 1]``
    (from :func:`numpy.polynomial.legendre.leggauss`); exact for polynomials
    of degree ``2n - 1``."""
    nodes, weights = np.polynomial.legendre.leggauss(n)
    nodes.setflags(write=False)
    weights.setflags(write=False)
    return nodes, weights


@dataclass(frozen=True)
class Partition:
    """The intervals an adaptive integration ended with, sorted by piece and
    start: on each the ``NODES``-point rule agreed with its two halves, so
    the rule is exact there to the tolerance (``forced`` marks the few where
    halving was stopped by a budget instead).

    ``segment, start, end`` locate an interval (local parameters), ``length``
    is its arc length, ``owner`` the input interval it belongs to.
    """

    segment: np.ndarray
    start: np.ndarray
    end: np.ndarray
    length: np.ndarray
    owner: np.ndarray
    forced: np.ndarray

    def __len__(self) -> int:
        return self.segment.size


class CurvePieces:
    """A curve seen as its knot intervals, each with a local parameter in [0, 1].

    For a :class:`~splinekit.PiecewisePolynomial` the pieces are its
    segments; a single-piece curve (a high-degree ``Bezier``, a
    ``PolynomialCurve``) is one piece over its whole domain. Values come
    from the curve's ``_at_pieces``. :meth:`speed` is ``|dp/du|`` with
    respect to the *local* parameter, so lengths are integrals over
    ``u in [0, 1]``.
    """

    def __init__(self, curve: Any):
        if not isinstance(curve, Curve):
            raise TypeError(
                "curve must be a splinekit curve (e.g. splinekit.CatmullRom(points)), got "
                f"{type(curve).__name__}"
            )
        self.curve = curve
        knots = np.asarray(curve.knots, dtype=float)
        self.knots = knots
        self.widths = np.diff(knots)
        self.count = self.widths.size
        self.domain = curve.domain
        self._breaks: tuple[np.ndarray, np.ndarray] | None = None

    @property
    def breaks(self) -> tuple[np.ndarray, np.ndarray]:
        """Local minima of the speed inside the pieces, as ``(segment, u)``
        arrays sorted by piece and parameter.

        ``|p'|`` has a kink where the velocity passes through zero (a cusp)
        and a sharp bend where it nearly does; both are local minima of the
        speed. Quadrature intervals are split there, so no rule straddles a
        kink: two Gauss estimates of an interval with a kink close to one end
        can agree and both be wrong. Found by sampling ``BREAK_SAMPLES``
        speeds per piece and a golden-section search around every sampled
        minimum.
        """
        if self._breaks is None:
            self._breaks = self._find_breaks()
        return self._breaks

    def _find_breaks(self) -> tuple[np.ndarray, np.ndarray]:
        u = np.linspace(0.0, 1.0, BREAK_SAMPLES + 1)
        grid = np.broadcast_to(u, (self.count, u.size))
        speed = self.speed(np.arange(self.count), grid)
        inner = speed[:, 1:-1]
        minimum = (inner <= speed[:, :-2]) & (inner < speed[:, 2:])
        segment, column = np.nonzero(minimum)
        low, high = u[column], u[column + 2]
        ratio = (np.sqrt(5.0) - 1) / 2
        # golden section: the bracket shrinks by 0.618 per step, 80 steps
        # reach rounding; a kink (|u - u0|) is found to full precision
        for _ in range(80):
            left = high - ratio * (high - low)
            right = low + ratio * (high - low)
            values = self.speed(np.r_[segment, segment], np.r_[left, right][:, None])[:, 0]
            lower = values[: segment.size] < values[segment.size :]
            high = np.where(lower, right, high)
            low = np.where(lower, low, left)
        where = (low + high) / 2
        inside = (where > BREAK_MARGIN) & (where < 1.0 - BREAK_MARGIN)
        segment, where = segment[inside], where[inside]
        # minima at the ends of a piece are not split off, but graded like the others
        at_start = np.nonzero(speed[:, 0] < speed[:, 1])[0]
        at_end = np.nonzero(speed[:, -1] < speed[:, -2])[0]
        centres_segment = np.r_[segment, at_start, at_end]
        centres = np.r_[where, np.zeros(at_start.size), np.ones(at_end.size)]
        graded_segment, graded = self._graded_breaks(centres_segment, centres, speed.max(axis=1))
        segment = np.r_[segment, graded_segment]
        where = np.r_[where, graded]
        order = np.lexsort((where, segment))
        return segment[order], where[order]

    def _graded_breaks(
        self, segment: np.ndarray, centre: np.ndarray, peak: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray]:
        """Break points closing in geometrically on each sharp speed minimum.

        Near a minimum ``m`` the speed behaves like ``sqrt(m^2 + c^2 d^(2p))``
        at distance ``d`` (p = 1 or 2): a bend of width about ``(m / M)^(1/p)``
        with ``M`` the piece's top speed. Two Gauss rules on an interval much
        wider than that bend both miss it and can agree, so the intervals next
        to the minimum are cut at ``d = 2^-k`` down to the width ``m / M``.
        An exact zero (a true cusp) needs no grading: the split at the
        minimum already leaves a smooth integrand on both sides.
        """
        if not segment.size:
            return np.zeros(0, dtype=np.intp), np.zeros(0)
        minimum = self.speed(segment, centre)
        ratio = minimum / np.maximum(peak[segment], np.finfo(float).tiny)
        sharp = (ratio > GRADE_FLOOR) & (ratio < GRADE_BELOW)
        if not sharp.any():
            return np.zeros(0, dtype=np.intp), np.zeros(0)
        segment, centre, ratio = segment[sharp], centre[sharp], ratio[sharp]
        levels = np.ceil(np.log2(1.0 / ratio)).astype(np.intp)
        k = np.arange(1, int(levels.max()) + 1)
        distance = 2.0 ** -k[None, :]
        used = k[None, :] <= levels[:, None]
        points = np.concatenate([centre[:, None] - distance, centre[:, None] + distance], axis=1)
        owners = np.broadcast_to(segment[:, None], points.shape)
        keep = np.concatenate([used, used], axis=1)
        keep &= (points > BREAK_MARGIN) & (points < 1.0 - BREAK_MARGIN)
        return owners[keep], points[keep]

    def split(
        self, segment: np.ndarray, a: np.ndarray, b: np.ndarray
    ) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Split intervals ``[a, b]`` of the pieces at the :attr:`breaks`
        inside them; returns ``segment, a, b, owner`` of the parts
        (``owner`` is the index of the interval each part came from)."""
        break_segment, break_u = self.breaks
        n = segment.size
        if not break_u.size:
            return segment, a, b, np.arange(n)
        keys = break_segment * 4.0 + break_u
        first = np.searchsorted(keys, segment * 4.0 + a + BREAK_MARGIN, side="left")
        last = np.searchsorted(keys, segment * 4.0 + b - BREAK_MARGIN, side="right")
        count = np.maximum(last - first, 0)
        if not count.any():
            return segment, a, b, np.arange(n)
        parts = count + 1
        owner = np.repeat(np.arange(n), parts)
        k = np.arange(owner.size) - np.repeat(np.cumsum(parts) - parts, parts)
        start_index = np.repeat(first, parts) + k - 1
        end_index = np.repeat(first, parts) + k
        total = np.repeat(count, parts)
        starts = np.where(k == 0, a[owner], break_u[np.clip(start_index, 0, None)])
        ends = np.where(k == total, b[owner], break_u[np.clip(end_index, 0, break_u.size - 1)])
        return segment[owner], starts, ends, owner

    def global_parameter(self, segment: np.ndarray, local: np.ndarray) -> np.ndarray:
        """``t = (1 - u) t_i + u t_{i+1}``: exact at both ends of the piece."""
        return (1.0 - local) * self.knots[segment] + local * self.knots[segment + 1]

    def locate(self, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Piece and local parameter of global parameters; a knot starts its
        piece, the last piece owns the end."""
        index = np.clip(np.searchsorted(self.knots, t, side="right") - 1, 0, self.count - 1)
        local = np.clip((t - self.knots[index]) / self.widths[index], 0.0, 1.0)
        return index, local

    def evaluate(self, segment: np.ndarray, local: np.ndarray, derivative: int = 0) -> np.ndarray:
        """Point (``derivative=0``) or ``d^k p / du^k`` in the local parameter
        at ``(segment, local)`` pairs, shape ``local.shape + (dim,)``."""
        return self.curve._at_pieces(segment, np.asarray(local, dtype=float), derivative)

    def speed(self, segment: np.ndarray, local: np.ndarray) -> np.ndarray:
        """``|dp/du|`` at ``(segment, local)`` pairs; ``local`` may be 2-D,
        ``(N, m)``: m parameters on the piece ``segment[i]`` of row ``i``.
        The squares of the coordinates are summed (never an expanded square
        polynomial, which would cancel where the speed is small)."""
        velocity = self.evaluate(segment, local, 1)
        return np.sqrt(np.einsum("...j,...j->...", velocity, velocity))

    def integrate(
        self, segment: np.ndarray, a: np.ndarray, b: np.ndarray, nodes: int = NODES
    ) -> np.ndarray:
        """``integral_a^b |dp/du| du`` on piece ``segment`` by one Gauss-Legendre
        rule per interval, vectorized over the intervals."""
        x, w = gauss_legendre(nodes)
        half = (b - a) / 2
        u = ((a + b) / 2)[:, None] + half[:, None] * x[None, :]
        return half * (self.speed(segment, u) @ w)

    def integrate_adaptive(
        self,
        segment: np.ndarray,
        a: np.ndarray,
        b: np.ndarray,
        rtol: float = INTEGRATION_SHARE * RELATIVE_TOLERANCE,
        *,
        partition: bool = False,
    ) -> np.ndarray | tuple[np.ndarray, Partition]:
        """Lengths of the intervals ``[a, b]`` of the given pieces, accurate to
        about ``rtol`` of their sum (with ``partition=True`` also the
        :class:`Partition` they ended with).

        The intervals are first split at the speed's minima (:attr:`breaks`).
        Each is compared with its two halves (Gauss-Legendre each); where the
        two estimates differ by more than the interval's share of the
        tolerance (and more than the rounding noise :data:`NOISE` of its
        value) it is halved again, unless halving has stopped helping (the
        noise of a high-degree polynomial's speed, see :data:`STALL`). The
        loop runs over halving levels, never over intervals; the number of
        intervals is capped (:data:`MAX_INTERVALS` beyond four per input
        interval).
        """
        segment = np.asarray(segment, dtype=np.intp)
        a = np.asarray(a, dtype=float)
        b = np.asarray(b, dtype=float)
        count = a.size
        if not count:
            empty = np.zeros(0)
            return (empty, _partition([], count)) if partition else empty
        segment, a, b, parent = self.split(segment, a, b)
        result = np.zeros(a.size)
        coarse = self.integrate(segment, a, b)
        scale = np.abs(coarse).sum()
        total_width = max((b - a).sum(), np.finfo(float).tiny)
        owner = np.arange(a.size)
        budget = 4 * a.size + MAX_INTERVALS
        previous = np.full(a.size, np.inf)  # the parent's discrepancy per width
        leaves: list[tuple[np.ndarray, ...]] = []
        for level in range(MAX_HALVINGS + 1):
            middle = (a + b) / 2
            both = self.integrate(
                np.r_[segment, segment], np.r_[a, middle], np.r_[middle, b]
            )
            left, right = both[: a.size], both[a.size :]
            fine = left + right
            discrepancy = np.abs(fine - coarse)
            allowed = np.maximum(rtol * scale * (b - a) / total_width, NOISE * np.abs(fine))
            done = discrepancy <= allowed
            # Rounding noise of the speed: the discrepancy is already tiny
            # relative to the value and halving stopped shrinking it per width
            # (real convergence shrinks it at least like the width squared).
            ratio = discrepancy / np.maximum(b - a, np.finfo(float).tiny)
            done |= (discrepancy <= STALL * np.abs(fine)) & (ratio >= previous / 2)
            forced = np.zeros(a.size, dtype=bool)
            if level == MAX_HALVINGS or 2 * (~done).sum() > budget:
                forced = ~done
                done[:] = True
            result += np.bincount(owner[done], weights=fine[done], minlength=result.size)
            if partition:
                leaves.append((segment[done], a[done], b[done], fine[done], parent[owner[done]],
                               forced[done]))
            keep = ~done
            if not keep.any():
                break
            owner = np.r_[owner[keep], owner[keep]]
            segment = np.r_[segment[keep], segment[keep]]
            a, b = np.r_[a[keep], middle[keep]], np.r_[middle[keep], b[keep]]
            coarse = np.r_[left[keep], right[keep]]
            previous = np.r_[ratio[keep], ratio[keep]]
        lengths = np.bincount(parent, weights=result, minlength=count)
        return (lengths, _partition(leaves, count)) if partition else lengths

    def piece_lengths(self) -> np.ndarray:
        """Length of every piece."""
        index = np.arange(self.count)
        return self.integrate_adaptive(index, np.zeros(self.count), np.ones(self.count))


def _partition(leaves: list[tuple[np.ndarray, ...]], count: int) -> Partition:
    if not leaves:
        empty = np.zeros(0)
        return Partition(empty.astype(np.intp), empty, empty, empty, empty.astype(np.intp),
                         empty.astype(bool))
    segment, start, end, length, owner, forced = (
        np.concatenate(column) for column in zip(*leaves, strict=True)
    )
    order = np.lexsort((start, segment))
    return Partition(segment[order], start[order], end[order], length[order], owner[order],
                     forced[order])


