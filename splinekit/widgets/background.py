"""The picture matplotlib draws: the background, at the page's resolution.

Matplotlib's blitting, split across the wire: Agg draws everything that
stands still (axes, ticks, labels, text, static artists) once per view, at
the page's device pixel ratio, and the page draws the moving artists over it
(:mod:`.layers`). With the picture go, per axes, the data -> device pixel
transform (an affine map, ``[a, b, c, d, e, f]`` as the canvas'
``setTransform`` takes it, origin top left) and the clip box, and the
points -> pixels factor, so the page draws exactly where Agg would.

A background depends on :meth:`Picture.key`: the scale, the figure size,
every axes' view (limits; for 3-D axes also the viewing angles) and a
counter of changes to static artists (:meth:`Painter.static_changed`).
"""

from __future__ import annotations

import io
from dataclasses import dataclass
from typing import Any

import numpy as np

from .figure import DPI
from .layers import projection_of

__all__ = ["Painter", "Picture", "png_bytes"]


def png_bytes(pixels: np.ndarray) -> bytes:
    """RGBA pixels ``(h, w, 4)`` as PNG (fast compression: the pictures are
    mostly flat colour)."""
    from PIL import Image

    buffer = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(pixels)).save(buffer, format="png", compress_level=1)
    return buffer.getvalue()


@dataclass
class Picture:
    """One rendered picture and how to draw over it."""

    png: bytes
    width: int
    height: int
    scale: float
    axes: list[dict]
    key: tuple
    dpi: float = DPI  # of the figure at scale 1 (a figure pixel is a CSS pixel)

    def meta(self, version: int) -> dict:
        return {
            "version": version, "width": self.width, "height": self.height,
            "scale": self.scale, "pixels_per_point": self.scale * self.dpi / 72.0,
            "axes": self.axes,
        }


def _device_affine(ax: Any, height: int) -> list[float]:
    """``ax.transData`` (affine) as the canvas' ``setTransform`` takes it,
    origin top left, ``height`` device pixels tall."""
    m = ax.transData.get_affine().get_matrix()
    return [float(m[0, 0]), float(-m[1, 0]), float(m[0, 1]), float(-m[1, 1]),
            float(m[0, 2]), float(height - m[1, 2])]


def _projection_geometry(ax: Any, height: int) -> dict:
    """3-D axes (linear scales): matplotlib projects a 3-D point with the
    4x4 matrix ``ax.M`` of this draw into the axes' 2-D frame, which
    ``ax.transData`` (affine there) maps to pixels. The page gets both, and
    projects the 3-D vertices of the layers itself, with the matrix of the
    picture it shows (see :func:`.layers.project_3d`)."""
    M, perspective = projection_of(ax)
    return {"transform": _device_affine(ax, height),
            "projection": [float(v) for v in M.reshape(-1)], "perspective": perspective}


class Painter:
    """Renders a figure's background with Agg."""

    def __init__(self, figure: Any):
        self.figure = figure
        self.dpi = float(figure.dpi)  # at scale 1: 100, more in a style with larger points
        self.static_version = 0

    def static_changed(self) -> None:
        """A static artist changed (a readout's text): the background is stale."""
        self.static_version += 1

    def key(self, scale: float) -> tuple:
        """What the picture at ``scale`` depends on: :meth:`view_key` and the
        count of changes to static artists."""
        return (*self.view_key(scale), self.static_version)

    def view_key(self, scale: float) -> tuple:
        """The scale, the figure size and every axes' view."""
        views = []
        for ax in self.figure.axes:
            views.append(tuple(float(v) for v in ax.viewLim.bounds))
            views.append(ax.get_visible())
            if ax.name == "3d":
                views.append((ax.elev, ax.azim, ax.roll, *ax.get_w_lims()))
        size = tuple(float(v) for v in self.figure.get_size_inches())
        return (round(float(scale), 6), size, tuple(views))

    def render(self, scale: float) -> Picture:
        """The background at ``scale`` device pixels per CSS pixel: every
        artist but the page's layers (animated artists are left out of a draw)."""
        figure = self.figure
        key = self.key(scale)
        dpi = figure.dpi
        try:
            figure.dpi = self.dpi * scale
            figure.canvas.draw()
            pixels = np.asarray(figure.canvas.get_renderer().buffer_rgba())
            height, width = pixels.shape[:2]
            axes = [self._axes_geometry(ax, height) for ax in figure.axes]
            png = png_bytes(pixels)
        finally:
            figure.dpi = dpi
        return Picture(png, width, height, float(scale), axes, key, self.dpi)

    @staticmethod
    def _axes_geometry(ax: Any, height: int) -> dict:
        """The data -> canvas pixel map of ``ax`` at the current dpi (None for
        axes that are not an affine map, e.g. 3-D), and its clip box."""
        x0, y0, x1, y1 = (float(v) for v in ax.bbox.extents)
        clip = [x0, height - y1, x1 - x0, y1 - y0]
        transform = None
        if ax.name == "rectilinear" and ax.get_xscale() == "linear" \
                and ax.get_yscale() == "linear":
            transform = _device_affine(ax, height)
        geometry = {"transform": transform, "clip": clip,
                    "limits": [*map(float, ax.get_xlim()), *map(float, ax.get_ylim())]
                    if ax.name == "rectilinear" else None}
        if ax.name == "3d":
            geometry.update(_projection_geometry(ax, height))
        return geometry

    def full_png(self) -> bytes:
        """Everything drawn (moving artists included), at the figure's 100
        dpi: the static picture of the widget."""
        buffer = io.BytesIO()
        self.figure.savefig(buffer, format="png", dpi=self.figure.dpi,
                            metadata={"Software": None})
        return buffer.getvalue()
