"""Arc length and the arc-length table (Bogenlängentabelle), syllabus section 6.

The arc length of a curve ``p`` from its start to the parameter ``u`` is
``s(u) = integral |p'(v)| dv``, computed by Gauss-Legendre quadrature piece
by piece (:mod:`splinekit.quadrature`).

The arc-length table is the lecture's practical method for the inverse
``u = s^-1(distance)``: split every segment into ``steps`` pieces of equal
``u`` step, accumulate their lengths into rows ``(u, segment, s)``, then for
a distance find the two rows around it by binary search and interpolate ``u``
linearly between them. Newton steps from there make the inverse exact
(:mod:`splinekit.newton`).
"""

from __future__ import annotations

from dataclasses import dataclass
from html import escape
from typing import Any

import numpy as np

from ._validation import as_choice, as_count, as_finite_array, as_parameter, check_domain
from .curve import Curve
from .language import text
from .newton import solve_arc_length
from .quadrature import RELATIVE_TOLERANCE, CurvePieces, Partition

__all__ = [
    "ArcLengthErrors",
    "ArcLengthTable",
    "RELATIVE_TOLERANCE",
    "TABLE_STEPS",
    "TableLookup",
    "arc_length",
    "arc_length_errors",
]

#: Rows per segment of an arc-length table unless asked otherwise: the
#: slide's 8 (every table of the library, ConstantSpeed's and sample's too).
TABLE_STEPS = 8

# Tables longer than this are shown with their middle rows elided.
SHOW_ROWS = 60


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

    def __init__(self, curve: Curve, steps: int = TABLE_STEPS, *, method: str = "quadrature"):
        pieces = CurvePieces(curve)
        steps = as_count(steps, "steps", what=" (table rows per segment)")
        self._build(pieces, steps, as_choice(method, "method", ("quadrature", "chord")))

    @classmethod
    def _checked(cls, pieces: CurvePieces, steps: int, method: str = "quadrature"):
        """The trusted constructor: a curve's pieces, a checked row count."""
        table = cls.__new__(cls)
        table._build(pieces, steps, method)
        return table

    def _build(self, pieces: CurvePieces, steps: int, method: str) -> None:
        self.curve = pieces.curve
        self.steps = steps
        self.method = method
        self.pieces = pieces
        k = np.arange(1, steps + 1)
        segment = np.repeat(np.arange(pieces.count), steps)
        ends = np.tile(k / steps, pieces.count)
        starts = np.tile((k - 1) / steps, pieces.count)
        self._u = np.r_[0.0, ends]
        self._segment = np.r_[0, segment]
        # local u where the piece ending at each row starts (row 0: itself)
        self._start_u = np.r_[0.0, starts]
        self._t = pieces.global_parameter(self._segment, self._u)
        self._exact_s: np.ndarray | None = None
        self._partition: Partition | None = None
        if method == "quadrature":
            self._s = self.exact_s
        else:
            chords = pieces.evaluate(segment, ends) - pieces.evaluate(segment, starts)
            self._s = np.r_[0.0, np.cumsum(np.sqrt(np.einsum("ij,ij->i", chords, chords)))]
        for array in (self._u, self._segment, self._s, self._start_u, self._t):
            array.setflags(write=False)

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
    def start_u(self) -> np.ndarray:
        """Local parameter where the table interval ending at each row
        starts (``u`` of the row before on the same segment; row 0: 0)."""
        return self._start_u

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
            self._integrate()
        return self._exact_s

    @property
    def partition(self) -> Partition:
        """The intervals the quadrature of the table's intervals ended with
        (each table interval, split at the speed's minima and halved where
        needed): the grid on which Newton refines a lookup."""
        if self._partition is None:
            self._integrate()
        return self._partition

    def _integrate(self) -> None:
        """Integrate every table interval, once."""
        lengths, self._partition = self.pieces.integrate_adaptive(
            self._segment[1:], self._start_u[1:], self._u[1:], partition=True
        )
        self._exact_s = np.r_[0.0, np.cumsum(lengths)]
        self._exact_s.setflags(write=False)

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

    def locate(self, s: Any, *, check: bool = True) -> tuple[np.ndarray, np.ndarray]:
        """Segment and local parameter for arc lengths ``s`` (table method).
        ``check=False``: ``s`` is a float array inside ``[0, length]``."""
        values = self._check_s(s) if check else np.asarray(s, dtype=float)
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
            f"<tr><th style='{cells}'>u</th><th style='{cells}'>{escape(text('Segment'))}</th>"
            f"<th style='{cells}'>{text('arc length s<br><i>Bogenlänge</i>')}</th>"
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
            f"ArcLengthTable({len(self)} rows: {self.pieces.count} segment(s) x "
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

    def sentences(self) -> list[str]:
        """The lookup as sentences, one per step of it (in the current language)."""
        s_col = self.table.s
        s = f"{self.s:.4g}"
        lines = [text("find s = {s} in {rows} rows (rows 0..{last})", s=s, rows=len(self.table),
                      last=len(self.table) - 1)]
        for row, went in zip(self.visited, self.directions, strict=True):
            value = f"{s_col[row]:.4g}"
            lines.append(
                text("  row {row}: s = {value} < {s}, continue to the right", row=row,
                     value=value, s=s) if went == "right" else
                text("  row {row}: s = {value} >= {s}, continue to the left", row=row,
                     value=value, s=s))
        low, high = f"{s_col[self.lower]:.4g}", f"{s_col[self.upper]:.4g}"
        lines.append(text("bracket: rows {lower} and {upper}, s from {low} to {high}",
                          lower=self.lower, upper=self.upper, low=low, high=high))
        lines.append(text("weight w = ({s} - {low}) / ({high} - {low}) = {w}", s=s, low=low,
                          high=high, w=f"{self.weight:.4f}"))
        lines.append(text(
            "u = (1 - w) {start} + w {end} = {u} on segment {segment}, parameter t = {t}",
            start=f"{self.table.start_u[self.upper]:.4f}", end=f"{self.table.u[self.upper]:.4f}",
            u=f"{self.u:.4f}", segment=self.segment, t=f"{self.t:.6g}"))
        return lines

    def __str__(self) -> str:
        return "\n".join(self.sentences())

    def _marks(self) -> dict[int, str]:
        """The notes of the visited and bracketing rows (in the current language)."""
        marks = {row: text("visited #{number}", number=i + 1)
                 for i, row in enumerate(self.visited)}
        for row, name in ((self.lower, text("lower")), (self.upper, text("upper"))):
            marks[row] = (text("{visited}, {bound}", visited=marks[row], bound=name)
                          if row in marks else name)
        return marks

    def to_text(self, decimals: int = 2) -> str:
        """The table with the visited and bracketing rows marked, then the steps."""
        return self.table.to_text(decimals, marks=self._marks()) + "\n\n" + str(self)

    def _repr_html_(self) -> str:
        styles = {row: "background:#fff3c4" for row in self.visited}
        for row in (self.lower, self.upper):
            styles[row] = "background:#ffd27a;font-weight:bold"
        sentences = "<br>".join(escape(line) for line in self.sentences())
        table = self.table.to_html(styles=styles, notes=self._marks())
        return (
            f"<div style='display:flex;gap:2em'>{table}<div><code>{sentences}</code></div></div>"
        )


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
        table = ArcLengthTable._checked(pieces, int(count), method)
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
