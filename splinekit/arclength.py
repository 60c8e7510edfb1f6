"""Arc length and the arc-length table (Bogenlängentabelle), syllabus section 6.

The arc length of a curve ``p`` from its start to the parameter ``u`` is
``s(u) = integral |p'(v)| dv``. There is no closed form for a cubic, so it is
computed numerically: Gauss-Legendre quadrature on each knot interval (never
across a joint, where a piecewise curve may have a kink), halving an interval
until two estimates agree.

The arc-length table is the lecture's practical method for the inverse
``u = s^-1(distance)``: split every segment into ``steps`` pieces of equal
``u`` step, accumulate their lengths into rows ``(u, segment, s)``, then for
a distance find the two rows around it by binary search and interpolate ``u``
linearly between them.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache
from html import escape
from typing import Any

import numpy as np

from ._validation import as_choice, as_count, as_finite_array, as_parameter, check_domain
from .curve import Curve
from .segments import PiecewisePolynomial

__all__ = [
    "ArcLengthErrors",
    "ArcLengthTable",
    "TableLookup",
    "arc_length",
    "arc_length_errors",
]

# Gauss-Legendre nodes per interval, and the relative accuracy the adaptive
# integration aims for (reached on smooth pieces in one or two halvings).
NODES = 10
RELATIVE_TOLERANCE = 1e-15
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

# Tables longer than this are shown with their middle rows elided.
SHOW_ROWS = 60


@cache
def gauss_legendre(n: int) -> tuple[np.ndarray, np.ndarray]:
    """Nodes and weights of the ``n``-point Gauss-Legendre rule on ``[-1, 1]``
    (from :func:`numpy.polynomial.legendre.leggauss`); exact for polynomials
    of degree ``2n - 1``."""
    nodes, weights = np.polynomial.legendre.leggauss(n)
    nodes.setflags(write=False)
    weights.setflags(write=False)
    return nodes, weights


def horner(coefficients: np.ndarray, u: np.ndarray) -> np.ndarray:
    """``sum_k c_k u^k`` for gathered coefficients.

    Parameters
    ----------
    coefficients : ndarray, shape (N, order, dim)
        One coefficient table per row (gathered once per row).
    u : ndarray, shape (N, m)
        m parameters per row.

    Returns
    -------
    ndarray, shape (N, m, dim)
    """
    out = np.empty(u.shape + (coefficients.shape[2],))
    for j in range(coefficients.shape[2]):
        out[..., j] = _horner_column(coefficients[:, :, j], u)
    return out


def _horner_column(column: np.ndarray, u: np.ndarray) -> np.ndarray:
    order = column.shape[1]
    if order == 1:
        return np.broadcast_to(column[:, 0, None], u.shape).copy()
    value = np.multiply(column[:, order - 1, None], u)
    for k in range(order - 2, 0, -1):
        value += column[:, k, None]
        value *= u
    value += column[:, 0, None]
    return value


def squared_norm(coefficients: np.ndarray, u: np.ndarray) -> np.ndarray:
    """``|sum_k c_k u^k|^2`` for gathered coefficients ``(N, order, dim)`` at
    ``u`` of shape ``(N, m)``: Horner per coordinate, then the squares summed
    (never the expanded square polynomial, which would cancel where the
    speed is small)."""
    total = np.zeros(u.shape)
    for j in range(coefficients.shape[2]):
        value = _horner_column(coefficients[:, :, j], u)
        value *= value
        total += value
    return total


class CurvePieces:
    """A curve seen as its knot intervals, each with a local parameter in [0, 1].

    For a :class:`~splinekit.PiecewisePolynomial` the pieces are its
    segments; a single-piece curve (``Bezier``, ``PolynomialCurve``) is one
    piece over its whole domain. :meth:`speed` is ``|dp/du|`` with respect to
    the *local* parameter, so lengths are integrals over ``u in [0, 1]``.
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
        self.polynomial = isinstance(curve, PiecewisePolynomial)
        self._breaks: tuple[np.ndarray, np.ndarray] | None = None
        if self.polynomial:
            # power-basis coefficients in the local parameter, and those of dp/du
            coefficients = np.asarray(curve.coefficients)
            order = coefficients.shape[1]
            self._coefficients = coefficients
            if order > 1:
                powers = np.arange(1.0, order)[None, :, None]
                self._velocity = np.ascontiguousarray(coefficients[:, 1:] * powers)
            else:
                self._velocity = np.zeros_like(coefficients)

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
        """Piece and local parameter of global parameters; the last piece owns the end."""
        if self.polynomial:
            return self.curve.locate(t)
        index = np.clip(np.searchsorted(self.knots, t, side="right") - 1, 0, self.count - 1)
        local = np.clip((t - self.knots[index]) / self.widths[index], 0.0, 1.0)
        return index, local

    def evaluate(self, segment: np.ndarray, local: np.ndarray, derivative: int = 0) -> np.ndarray:
        """Point (``derivative=0``) or ``dp/du`` on the local parameter
        (``derivative=1``) at ``(segment, local)`` pairs, shape (N, dim)."""
        if self.polynomial:
            table = self._coefficients if derivative == 0 else self._velocity
            return horner(table[segment], local[:, None])[:, 0]
        t = np.clip(self.global_parameter(segment, local), *self.domain)
        values = self.curve(t, derivative)
        return values * self.widths[segment][:, None] if derivative else values

    def speed(self, segment: np.ndarray, local: np.ndarray) -> np.ndarray:
        """``|dp/du|`` at ``(segment, local)`` pairs; ``local`` may be 2-D,
        ``(N, m)``: m parameters on the piece ``segment[i]`` of row ``i``."""
        local = np.asarray(local, dtype=float)
        grid = local if local.ndim == 2 else local[:, None]
        if self.polynomial:
            squared = squared_norm(self._velocity[segment], grid)
        else:
            flat = np.repeat(segment, grid.shape[1])
            velocity = self.evaluate(flat, grid.reshape(-1), 1)
            squared = np.einsum("ij,ij->i", velocity, velocity).reshape(grid.shape)
        speed = np.sqrt(squared, out=squared)
        return speed if local.ndim == 2 else speed[:, 0]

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
        rtol: float = RELATIVE_TOLERANCE,
    ) -> np.ndarray:
        """Lengths of the intervals ``[a, b]`` of the given pieces, accurate to
        about ``rtol`` of their sum.

        Each interval is compared with its two halves (Gauss-Legendre each);
        where the two estimates differ by more than the interval's share of
        the tolerance (and more than the rounding noise :data:`NOISE` of its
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
            return np.zeros(0)
        segment, a, b, parent = self.split(segment, a, b)
        result = np.zeros(a.size)
        coarse = self.integrate(segment, a, b)
        scale = np.abs(coarse).sum()
        total_width = max((b - a).sum(), np.finfo(float).tiny)
        owner = np.arange(a.size)
        budget = 4 * a.size + MAX_INTERVALS
        previous = np.full(a.size, np.inf)  # the parent's discrepancy per width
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
            if level == MAX_HALVINGS or 2 * (~done).sum() > budget:
                done[:] = True
            result += np.bincount(owner[done], weights=fine[done], minlength=result.size)
            keep = ~done
            if not keep.any():
                break
            owner = np.r_[owner[keep], owner[keep]]
            segment = np.r_[segment[keep], segment[keep]]
            a, b = np.r_[a[keep], middle[keep]], np.r_[middle[keep], b[keep]]
            coarse = np.r_[left[keep], right[keep]]
            previous = np.r_[ratio[keep], ratio[keep]]
        return np.bincount(parent, weights=result, minlength=count)

    def piece_lengths(self) -> np.ndarray:
        """Length of every piece."""
        index = np.arange(self.count)
        return self.integrate_adaptive(index, np.zeros(self.count), np.ones(self.count))


def arc_length(curve: Curve, start: Any = None, end: Any = None) -> float | np.ndarray:
    """Arc length ``s = integral_start^end |p'(t)| dt`` of a curve.

    Gauss-Legendre quadrature (nodes from
    :func:`numpy.polynomial.legendre.leggauss`) on each knot interval
    separately, never across a joint; intervals are halved until two
    estimates agree, which gives about 1e-15 relative accuracy on smooth
    pieces and still converges where the speed has a kink.

    Parameters
    ----------
    curve : Curve
        Any splinekit curve.
    start, end : float or array_like, optional
        Parameters in the curve's domain (default: its ends), ``start <=
        end``; arrays broadcast against each other, so ``arc_length(curve,
        end=t)`` gives ``s(t)`` for a whole array ``t``.

    Returns
    -------
    float, or an array of the broadcast shape of ``start`` and ``end``.
    """
    pieces = CurvePieces(curve)
    domain = curve.domain
    if start is None and end is None:
        return float(pieces.piece_lengths().sum())
    a = np.asarray(domain[0]) if start is None else as_parameter(start, domain, "start")
    b = np.asarray(domain[1]) if end is None else as_parameter(end, domain, "end")
    a, b = np.broadcast_arrays(a, b)
    shape = a.shape
    a, b = a.reshape(-1).astype(float), b.reshape(-1).astype(float)
    if np.any(a > b):
        i = int(np.argmax(a > b))
        raise ValueError(f"start must not exceed end, got start {a[i]:g} > end {b[i]:g}")
    seg_a, u_a = pieces.locate(a)
    seg_b, u_b = pieces.locate(b)
    same = seg_a == seg_b
    cumulative = np.r_[0.0, np.cumsum(pieces.piece_lengths())]
    # the piece of start (up to end, or to its own end), then whole pieces,
    # then the piece of end from its start
    first = pieces.integrate_adaptive(seg_a, u_a, np.where(same, u_b, 1.0))
    last = pieces.integrate_adaptive(seg_b[~same], np.zeros((~same).sum()), u_b[~same])
    result = first
    result[~same] += cumulative[seg_b[~same]] - cumulative[seg_a[~same] + 1] + last
    result = result.reshape(shape)
    return float(result) if result.ndim == 0 else result


class ArcLengthTable:
    """The lecture's arc-length table (Bogenlängentabelle).

    Every segment is split into ``steps`` pieces of equal local step; the
    table has one row per piece end, ``(u, segment, s)``: the local
    parameter ``u = k / steps`` (k = 1..steps), the segment index, and the
    accumulated arc length ``s`` from the start of the curve, after a first
    row ``(0, 0, 0)``. With 3 segments and 8 steps that is the slide's table
    (u = 0.125 ... 1.000 per segment, 25 rows).

    :meth:`parameter` is the lecture's lookup: binary search for the rows
    with ``s_lo < s <= s_hi``, then linear interpolation ``u = (1 - w) u_lo +
    w u_hi`` with ``w = (s - s_lo) / (s_hi - s_lo)``. :meth:`lookup` shows
    the same for one ``s``, step by step.

    Parameters
    ----------
    curve : Curve
        Any splinekit curve; a single-piece curve (``Bezier``,
        ``PolynomialCurve``) is segment 0 over its whole domain.
    steps : int, default 8
        Pieces per segment, >= 1.
    method : {"quadrature", "chord"}, default "quadrature"
        How a piece's length is measured: its arc length (Gauss-Legendre,
        so ``s`` is exact at the rows and only the interpolation between
        rows is approximate), or the straight chord between its ends (the
        simplest method; it underestimates the length).
    """

    def __init__(self, curve: Curve, steps: int = 8, *, method: str = "quadrature"):
        pieces = CurvePieces(curve)
        self.curve = curve
        self.steps = as_count(steps, "steps", what=" (table rows per segment)")
        self.method = as_choice(method, "method", ("quadrature", "chord"))
        self._pieces = pieces
        k = np.arange(1, self.steps + 1)
        segment = np.repeat(np.arange(pieces.count), self.steps)
        ends = np.tile(k / self.steps, pieces.count)
        starts = np.tile((k - 1) / self.steps, pieces.count)
        if self.method == "quadrature":
            lengths = pieces.integrate_adaptive(segment, starts, ends)
        else:
            chords = pieces.evaluate(segment, ends) - pieces.evaluate(segment, starts)
            lengths = np.sqrt(np.einsum("ij,ij->i", chords, chords))
        self._u = np.r_[0.0, ends]
        self._segment = np.r_[0, segment]
        self._s = np.r_[0.0, np.cumsum(lengths)]
        # local u where the piece ending at each row starts (row 0: itself)
        self._start_u = np.r_[0.0, starts]
        self._t = pieces.global_parameter(self._segment, self._u)
        for array in (self._u, self._segment, self._s, self._start_u, self._t):
            array.setflags(write=False)
        self._exact_s: np.ndarray | None = self._s if self.method == "quadrature" else None

    # -- the columns ------------------------------------------------------
    @property
    def u(self) -> np.ndarray:
        """Local parameter of each row, in ``[0, 1]`` within its segment."""
        return self._u

    @property
    def segment(self) -> np.ndarray:
        """Segment index of each row."""
        return self._segment

    @property
    def s(self) -> np.ndarray:
        """Accumulated arc length at each row (non-decreasing, starts at 0)."""
        return self._s

    @property
    def t(self) -> np.ndarray:
        """Global curve parameter of each row."""
        return self._t

    @property
    def length(self) -> float:
        """Total length: the last row's ``s``."""
        return float(self._s[-1])

    def __len__(self) -> int:
        return self._s.size

    @property
    def exact_s(self) -> np.ndarray:
        """Exact arc length at each row (equal to :attr:`s` for the
        quadrature method; computed for the chord method on first use)."""
        if self._exact_s is None:
            lengths = self._pieces.integrate_adaptive(
                self._segment[1:], self._start_u[1:], self._u[1:]
            )
            self._exact_s = np.r_[0.0, np.cumsum(lengths)]
            self._exact_s.setflags(write=False)
        return self._exact_s

    # -- the lookup -------------------------------------------------------
    def _check_s(self, s: Any) -> np.ndarray:
        values = as_finite_array(s, "s")
        if self.length == 0.0:
            if values.size and np.abs(values).max() > 0:
                raise ValueError("s must be 0: the curve has length 0 (all its points coincide)")
            return np.zeros_like(values)
        return check_domain(values, (0.0, self.length), "s")

    def _bracket(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Upper row of the bracket (``s_lo < s <= s_hi``) and the weight."""
        upper = np.clip(np.searchsorted(self._s, s, side="left"), 1, self._s.size - 1)
        low, high = self._s[upper - 1], self._s[upper]
        span = high - low
        weight = np.divide(s - low, span, out=np.zeros_like(s), where=span > 0)
        return upper, np.clip(weight, 0.0, 1.0)

    def locate(self, s: Any) -> tuple[np.ndarray, np.ndarray]:
        """Segment and local parameter for arc lengths ``s`` (table method)."""
        values = self._check_s(s)
        upper, weight = self._bracket(values.reshape(-1))
        local = (1.0 - weight) * self._start_u[upper] + weight * self._u[upper]
        return self._segment[upper].reshape(values.shape), local.reshape(values.shape)

    def parameter(self, s: Any) -> np.ndarray | float:
        """The curve parameter ``t`` where the arc length is ``s``, by the
        lecture's method: binary search in :attr:`s`, then linear
        interpolation between the two rows.

        Exact at the rows: ``table.parameter(table.s) == table.t`` (for rows
        that do not repeat the previous row's ``s``). Values of ``s`` outside
        ``[0, length]`` raise ``ValueError``. A curve of length 0 maps
        ``s = 0`` to the start of its domain.
        """
        values = self._check_s(s)
        upper, weight = self._bracket(values.reshape(-1))
        t = (1.0 - weight) * self._t[upper - 1] + weight * self._t[upper]
        t = t.reshape(values.shape)
        return float(t) if t.ndim == 0 else t

    def lookup(self, s: float) -> TableLookup:
        """One lookup, step by step: the rows the binary search visits, the
        bracketing rows, the interpolation weight and the parameter."""
        value = float(self._check_s(s).reshape(-1)[0]) if np.ndim(s) == 0 else None
        if value is None:
            raise TypeError(f"s must be a single number for lookup(), got shape {np.shape(s)}")
        low, high = 0, self._s.size - 1
        visited, went = [], []
        # invariant: s_low <= s <= s_high; stop when the rows are neighbours
        while high - low > 1:
            middle = (low + high) // 2
            visited.append(middle)
            if self._s[middle] < value:
                low = middle
                went.append("right")
            else:
                high = middle
                went.append("left")
        span = self._s[high] - self._s[low]
        weight = min(max((value - self._s[low]) / span, 0.0), 1.0) if span > 0 else 0.0
        local = (1.0 - weight) * self._start_u[high] + weight * self._u[high]
        t = (1.0 - weight) * self._t[low] + weight * self._t[high]
        return TableLookup(
            table=self, s=value, visited=tuple(visited), directions=tuple(went), lower=low,
            upper=high, weight=float(weight), segment=int(self._segment[high]),
            u=float(local), t=float(t),
        )

    # -- rendering --------------------------------------------------------
    def _shown_rows(self, keep: tuple[int, ...] = ()) -> list[int | None]:
        """Row indices to show (``None`` marks elided rows)."""
        n = self._s.size
        if n <= SHOW_ROWS:
            return list(range(n))
        wanted = set(range(5)) | set(range(n - 5, n))
        for row in keep:
            wanted |= {row - 1, row, row + 1}
        rows: list[int | None] = []
        for row in sorted(r for r in wanted if 0 <= r < n):
            if rows and rows[-1] is not None and row != rows[-1] + 1:
                rows.append(None)
            rows.append(row)
        return rows

    def to_text(
        self, decimals: int = 2, *, marks: dict[int, str] | None = None
    ) -> str:
        """The table as text, like the slide: u, Segment, Bogenlänge (arc length)."""
        marks = marks or {}
        header = f"{'u':>7}  {'Segment':>7}  {'arc length s':>13}"
        lines = [header, f"{'':>7}  {'':>7}  {'(Bogenlänge)':>13}", "-" * len(header)]
        for row in self._shown_rows(tuple(marks)):
            if row is None:
                lines.append(f"{'...':>7}  {'...':>7}  {'...':>13}")
                continue
            line = (
                f"{self._u[row]:7.3f}  {self._segment[row]:7d}  "
                f"{self._s[row]:13.{decimals}f}"
            )
            lines.append(line + (f"  {marks[row]}" if row in marks else ""))
        return "\n".join(lines)

    def to_html(
        self, decimals: int = 2, *, styles: dict[int, str] | None = None,
        notes: dict[int, str] | None = None, caption: str | None = None,
    ) -> str:
        """The table as an HTML ``<table>``; ``styles`` maps rows to CSS."""
        styles, notes = styles or {}, notes or {}
        cells = "padding:1px 8px;text-align:right;font-family:monospace"
        head = (
            f"<tr><th style='{cells}'>u</th><th style='{cells}'>Segment</th>"
            f"<th style='{cells}'>arc length s<br><i>Bogenlänge</i></th>"
            + (f"<th style='{cells}'></th>" if notes else "")
            + "</tr>"
        )
        body = []
        for row in self._shown_rows(tuple(set(styles) | set(notes))):
            if row is None:
                body.append(f"<tr><td style='{cells}' colspan='3'>&#8942;</td></tr>")
                continue
            note = f"<td style='{cells};text-align:left'>{escape(notes.get(row, ''))}</td>"
            body.append(
                f"<tr style='{styles.get(row, '')}'><td style='{cells}'>{self._u[row]:.3f}</td>"
                f"<td style='{cells}'>{self._segment[row]}</td>"
                f"<td style='{cells}'>{self._s[row]:.{decimals}f}</td>"
                + (note if notes else "")
                + "</tr>"
            )
        title = f"<caption>{escape(caption)}</caption>" if caption else ""
        return (
            "<table style='border-collapse:collapse'>" + title + head + "".join(body)
            + "</table>"
        )

    def __str__(self) -> str:
        return self.to_text()

    def __repr__(self) -> str:
        return (
            f"ArcLengthTable({len(self)} rows: {self._pieces.count} segment(s) x "
            f"{self.steps} steps, {self.method}, length {self.length:.6g})"
        )

    def _repr_html_(self) -> str:
        return self.to_html(caption=repr(self))


@dataclass(frozen=True)
class TableLookup:
    """One arc-length lookup in an :class:`ArcLengthTable`, step by step.

    ``visited`` are the rows the binary search compared with ``s``, in order
    (``directions`` says where it went next); ``lower`` and ``upper`` are
    the bracketing rows, ``s[lower] < s <= s[upper]``; ``weight`` is
    ``w = (s - s[lower]) / (s[upper] - s[lower])``; ``u`` the interpolated
    local parameter on ``segment``, ``t`` the curve parameter.
    """

    table: ArcLengthTable
    s: float
    visited: tuple[int, ...]
    directions: tuple[str, ...]
    lower: int
    upper: int
    weight: float
    segment: int
    u: float
    t: float

    def steps(self) -> list[str]:
        """The lookup as sentences, one per step."""
        s_col = self.table.s
        lines = [
            f"find s = {self.s:.4g} in {len(self.table)} rows (rows 0..{len(self.table) - 1})"
        ]
        for row, went in zip(self.visited, self.directions, strict=True):
            relation = "<" if went == "right" else ">="
            lines.append(
                f"  row {row}: s = {s_col[row]:.4g} {relation} {self.s:.4g}, continue to the "
                f"{went}"
            )
        lines.append(
            f"bracket: rows {self.lower} and {self.upper}, "
            f"s from {s_col[self.lower]:.4g} to {s_col[self.upper]:.4g}"
        )
        lines.append(
            f"weight w = ({self.s:.4g} - {s_col[self.lower]:.4g}) / "
            f"({s_col[self.upper]:.4g} - {s_col[self.lower]:.4g}) = {self.weight:.4f}"
        )
        u_low = self.table._start_u[self.upper]
        lines.append(
            f"u = (1 - w) {u_low:.4f} + w {self.table.u[self.upper]:.4f} = {self.u:.4f} "
            f"on segment {self.segment}, parameter t = {self.t:.6g}"
        )
        return lines

    def __str__(self) -> str:
        return "\n".join(self.steps())

    def _marks(self) -> dict[int, str]:
        marks = {row: f"visited #{i + 1}" for i, row in enumerate(self.visited)}
        for row, name in ((self.lower, "lower"), (self.upper, "upper")):
            marks[row] = (marks[row] + ", " if row in marks else "") + name
        return marks

    def to_text(self, decimals: int = 2) -> str:
        """The table with the visited and bracketing rows marked, then the steps."""
        return self.table.to_text(decimals, marks=self._marks()) + "\n\n" + str(self)

    def _repr_html_(self) -> str:
        styles = {row: "background:#fff3c4" for row in self.visited}
        for row in (self.lower, self.upper):
            styles[row] = "background:#ffd27a;font-weight:bold"
        steps = "<br>".join(escape(line) for line in self.steps())
        table = self.table.to_html(styles=styles, notes=self._marks())
        return f"<div style='display:flex;gap:2em'>{table}<div><code>{steps}</code></div></div>"


@dataclass(frozen=True)
class ArcLengthErrors:
    """Error of the table method against the exact arc length, by table size.

    ``table[i]`` and ``newton[i]`` are the largest ``|s(t) - s| / length``
    over the sampled distances ``s`` for ``steps[i]`` rows per segment: ``t``
    from the table's linear interpolation, and ``t`` after Newton
    refinement on the exact arc length.
    """

    steps: np.ndarray
    table: np.ndarray
    newton: np.ndarray
    length: float
    method: str
    segments: int = 1

    def to_text(self) -> str:
        lines = [
            f"{'steps':>6}  {'rows':>6}  {'table error':>12}  {'after Newton':>12}",
        ]
        columns = zip(self.steps, self._rows, self.table, self.newton, strict=True)
        for steps, rows, table, newton in columns:
            lines.append(f"{steps:6d}  {rows:6d}  {table:12.2e}  {newton:12.2e}")
        lines.append(f"(errors relative to the length {self.length:.6g}, {self.method} table)")
        return "\n".join(lines)

    @property
    def _rows(self) -> np.ndarray:
        return self.segments * self.steps + 1

    def __str__(self) -> str:
        return self.to_text()

    def _repr_html_(self) -> str:
        cells = "padding:1px 8px;text-align:right;font-family:monospace"
        rows = "".join(
            f"<tr><td style='{cells}'>{s}</td><td style='{cells}'>{r}</td>"
            f"<td style='{cells}'>{a:.2e}</td><td style='{cells}'>{b:.2e}</td></tr>"
            for s, r, a, b in zip(self.steps, self._rows, self.table, self.newton, strict=True)
        )
        head = "".join(
            f"<th style='{cells}'>{name}</th>"
            for name in ("steps", "rows", "table error", "after Newton")
        )
        return (
            "<table style='border-collapse:collapse'><caption>relative distance error, "
            f"{self.method} table</caption><tr>{head}</tr>{rows}</table>"
        )


def arc_length_errors(
    curve: Curve,
    steps: Any = (4, 8, 16, 32, 64, 128),
    *,
    samples: int = 1001,
    method: str = "quadrature",
) -> ArcLengthErrors:
    """How accurate the table lookup is, for growing tables.

    For each ``steps`` a table is built; ``samples`` distances ``s`` evenly
    spread over ``[0, length]`` are looked up (linear interpolation, and
    linear interpolation followed by Newton steps on the exact arc length);
    the error of a parameter ``t`` is ``|s(t) - s|``, measured with
    :func:`arc_length`, relative to the length. The linear lookup's error
    falls like ``steps^-2``; the refined one sits at rounding level.
    """
    from .speed import solve_arc_length  # speed builds on this module

    counts = np.array(
        [as_count(v, "steps", what=" (table rows per segment)")
         for v in (steps if np.iterable(steps) else [steps])]
    )
    samples = as_count(samples, "samples", minimum=2)
    pieces = CurvePieces(curve)
    reference = None
    table_error, newton_error = [], []
    length = 0.0
    for count in counts:
        table = ArcLengthTable(curve, int(count), method=method)
        exact = table.exact_s[-1]
        length = float(exact)
        if reference is None:
            reference = np.linspace(0.0, exact, samples)
        if exact == 0.0:
            table_error.append(0.0)
            newton_error.append(0.0)
            continue
        target = np.clip(reference, 0.0, table.length)
        guess = table.parameter(target)
        seg, local = solve_arc_length(table, reference)
        refined = pieces.global_parameter(seg, local)
        measured = arc_length(curve, end=np.r_[guess, refined])
        table_error.append(np.abs(measured[:samples] - reference).max() / exact)
        newton_error.append(np.abs(measured[samples:] - reference).max() / exact)
    return ArcLengthErrors(
        steps=counts, table=np.array(table_error), newton=np.array(newton_error),
        length=length, method=method, segments=pieces.count,
    )
