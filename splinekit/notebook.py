"""Showing figures in the lessons as plain images.

Where no kernel runs (GitHub, nbviewer), a live widget shows as the still
picture its cell output carries; every other figure of a lesson is shown
with :func:`static`, so the lesson reads there too. :func:`static` renders
a figure to PNG, displays it as an image (not as an interactive canvas,
even under ``%matplotlib widget``) and closes it.
"""

from __future__ import annotations

import io

from matplotlib.figure import Figure

__all__ = ["static"]


def static(figure: Figure, dpi: float | None = None) -> None:
    """Display ``figure`` as a PNG image in the notebook and close it.

    Parameters
    ----------
    figure : matplotlib.figure.Figure
        The figure to show; it is closed afterwards, so it is not shown a
        second time as a live canvas.
    dpi : float, optional
        Resolution of the image; default the figure's own (100 for
        matplotlib's default figures, more for one in the projector style of
        :func:`splinekit.plot.subplots`: the same pixels, larger points).
    """
    if not isinstance(figure, Figure):
        raise TypeError(f"figure must be a matplotlib Figure, got {type(figure).__name__}")
    from IPython.display import Image, display

    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=figure.dpi if dpi is None else dpi,
                   bbox_inches="tight", metadata={"Software": None})
    import matplotlib.pyplot as plt

    plt.close(figure)
    display(Image(data=buffer.getvalue(), format="png"))
