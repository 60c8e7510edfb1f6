"""What every curve of the library has in common: the call protocol."""

from __future__ import annotations

from typing import Any

import numpy as np

from ._validation import as_count, as_derivative, as_parameter

__all__ = ["Curve"]


class Curve:
    """A parametric curve ``r(t)`` over a closed domain.

    Subclasses implement :meth:`_evaluate` on a validated 1-D parameter array.

    Calling a curve: ``curve(t, derivative=0)`` gives the point (or the
    derivative with respect to the global parameter ``t``): a scalar ``t``
    returns shape ``(dim,)``, an array of shape ``S`` returns ``S + (dim,)``.
    Parameters outside :attr:`domain` raise ``ValueError``.

    ``curve(t, derivative, check=False)`` is the trusted path for code that
    has already checked its input (as scipy's ``check_finite=False``): ``t``
    must then be finite floats inside the domain and ``derivative`` a
    non-negative ``int``; nothing is tested or clipped.

    Every curve is also seen as its knot intervals ("pieces"), each with a
    local parameter ``u in [0, 1]``: the view that arc length and the
    arc-length table take (:meth:`_at_pieces`).
    """

    _points: np.ndarray
    _domain: tuple[float, float]
    #: The parameter's name in error messages.
    _parameter = "t"

    @property
    def points(self) -> np.ndarray:
        """The control points as given, shape ``(n, dim)`` (read-only)."""
        return self._points

    @property
    def dim(self) -> int:
        """Number of coordinates per point (1, 2 or 3)."""
        return self._points.shape[1]

    @property
    def domain(self) -> tuple[float, float]:
        """``(start, end)`` of the parameter."""
        return self._domain

    @property
    def knots(self) -> np.ndarray:
        """Parameters of the joints, ends included; ``[start, end]`` for one piece."""
        return np.array(self._domain, dtype=float)

    def __call__(self, t: Any, derivative: int = 0, *, check: bool = True) -> np.ndarray:
        if check:
            derivative = as_derivative(derivative)
            t = as_parameter(t, self._domain, self._parameter)
        values = np.asarray(t, dtype=float)
        shape = values.shape
        flat = np.ascontiguousarray(values).reshape(-1)
        result = self._evaluate(flat, derivative)
        return result.reshape(shape + (self.dim,))

    @classmethod
    def _checked(cls, *args: Any, **options: Any) -> Curve:
        """The trusted constructor: the arguments of ``__init__``, already
        checked as it would check them (points as an ``(n, dim)`` float
        array, knots instead of optional times, ...); nothing is tested
        again. Subclasses implement ``_build`` with these arguments."""
        curve = cls.__new__(cls)
        curve._build(*args, **options)
        return curve

    def _build(self, *args: Any, **options: Any) -> None:  # pragma: no cover
        raise NotImplementedError

    def _evaluate(self, t: np.ndarray, derivative: int) -> np.ndarray:  # pragma: no cover
        raise NotImplementedError

    def _at_pieces(
        self, segment: np.ndarray, local: np.ndarray, derivative: int = 0,
        local_derivative: bool = True,
    ) -> np.ndarray:
        """Values at ``(piece, local parameter)`` pairs; ``local`` of shape
        ``(N,)`` or ``(N, m)`` (m parameters on the piece of row i), result
        ``local.shape + (dim,)``. Derivatives are taken in the local
        parameter ``u`` (``d/du = h_i d/dt`` on a piece of width ``h_i``)
        unless ``local_derivative`` is False.

        This generic form maps ``u`` to ``t = (1 - u) t_i + u t_{i+1}`` and
        evaluates there; the engine's curves read their coefficients
        directly."""
        knots = self.knots
        grid = local if local.ndim == 2 else local[:, None]
        rows = np.broadcast_to(segment[:, None], grid.shape)
        t = (1.0 - grid) * knots[rows] + grid * knots[rows + 1]
        np.clip(t, *self._domain, out=t)
        values = self._evaluate(t.reshape(-1), derivative).reshape(grid.shape + (self.dim,))
        if derivative and local_derivative:
            values = values * (np.diff(knots)[rows] ** derivative)[..., None]
        return values if local.ndim == 2 else values[:, 0]

    def parameter_grid(self, per_segment: int) -> np.ndarray:
        """Parameters of a uniform grid: ``per_segment`` equal steps in every
        knot interval, the joints and the end included."""
        return self._parameter_grid(
            as_count(per_segment, "per_segment", what=" (samples per segment)")
        )

    def on_grid(self, per_segment: int, derivative: int = 0) -> np.ndarray:
        """The curve (or its derivative) at :meth:`parameter_grid`
        ``(per_segment)``, shape ``(len(grid), dim)``."""
        per_segment = as_count(per_segment, "per_segment", what=" (samples per segment)")
        return self._on_grid(per_segment, as_derivative(derivative))

    def _parameter_grid(self, per_segment: int) -> np.ndarray:
        knots = self.knots
        fractions = np.arange(per_segment) / per_segment
        inner = knots[:-1, None] + np.diff(knots)[:, None] * fractions[None, :]
        return np.append(inner.reshape(-1), knots[-1])

    def _on_grid(self, per_segment: int, derivative: int) -> np.ndarray:
        """:meth:`on_grid` on checked arguments (the trusted path)."""
        return self._evaluate(np.clip(self._parameter_grid(per_segment), *self._domain),
                              derivative)

    def _freeze(self, points: np.ndarray) -> None:
        points = np.array(points, dtype=float)
        points.setflags(write=False)
        self._points = points

    def __repr__(self) -> str:
        start, end = self._domain
        return (
            f"{type(self).__name__}({len(self._points)} points in {self.dim}-D, "
            f"t in [{start:g}, {end:g}])"
        )
