"""What every curve of the library has in common: the call protocol."""

from __future__ import annotations

from typing import Any

import numpy as np

from ._validation import as_derivative, as_parameter

__all__ = ["Curve"]


class Curve:
    """A parametric curve ``r(t)`` over a closed domain.

    Subclasses implement :meth:`_evaluate` on a validated 1-D parameter array.

    Calling a curve: ``curve(t, derivative=0)`` gives the point (or the
    derivative with respect to the global parameter ``t``): a scalar ``t``
    returns shape ``(dim,)``, an array of shape ``S`` returns ``S + (dim,)``.
    Parameters outside :attr:`domain` raise ``ValueError``.
    """

    _points: np.ndarray
    _domain: tuple[float, float]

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

    def __call__(self, t: Any, derivative: int = 0) -> np.ndarray:
        derivative = as_derivative(derivative)
        values = as_parameter(t, self._domain, "t")
        shape = values.shape
        flat = np.ascontiguousarray(values, dtype=float).reshape(-1)
        result = self._evaluate(flat, derivative)
        return result.reshape(shape + (self.dim,))

    def _evaluate(self, t: np.ndarray, derivative: int) -> np.ndarray:  # pragma: no cover
        raise NotImplementedError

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
