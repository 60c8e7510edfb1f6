"""Showing figures in the lessons as plain images.

Where no kernel runs (GitHub, nbviewer), a live widget shows as the still
picture its cell output carries; every other figure of a lesson is shown
with :func:`static`, so the lesson reads there too. :func:`static` renders
a figure to PNG, displays it as an image (not as an interactive canvas,
even under ``%matplotlib widget``) and closes it.

In a language other than English (:mod:`splinekit.language`), the words a
lesson's code wrote into the figure — titles, axis labels, legends,
annotations — are shown in that language first (:func:`translate_figure`):
the German lessons run the English lessons' code unchanged.
"""

from __future__ import annotations

import io
from collections.abc import Iterator

from matplotlib.figure import Figure, FigureBase
from matplotlib.text import Text
from matplotlib.ticker import FixedFormatter

from .language import get_language, translate, used_entries

__all__ = ["static", "translate_figure", "figure_texts"]

#: Key of the record :func:`static` adds to an image's output metadata in a
#: language other than English: which of the figure's words it translated
#: (their table entries) and which it found no translation for.
METADATA_KEY = "splinekit"


def figure_texts(figure: FigureBase) -> list[Text]:
    """Every text a figure shows that code wrote, each once: the figure's
    own texts (suptitle, ``fig.text``), its legends, and per axes the three
    titles, the axis labels, ``ax.text``/``ax.annotate`` and the legend;
    subfigures too. Tick labels are left to their formatters."""
    found: dict[int, Text] = {}
    for text in _texts(figure):
        found.setdefault(id(text), text)
    return list(found.values())


def _texts(figure: FigureBase) -> Iterator[Text]:
    yield from figure.texts
    for legend in figure.legends:
        yield legend.get_title()
        yield from legend.get_texts()
    for ax in figure.axes:
        yield ax.title
        yield ax._left_title
        yield ax._right_title
        for axis in (ax.xaxis, ax.yaxis, getattr(ax, "zaxis", None)):
            if axis is not None:
                yield axis.label
        yield from ax.texts
        legend = ax.get_legend()
        if legend is not None:
            yield legend.get_title()
            yield from legend.get_texts()
    for sub in getattr(figure, "subfigs", ()):  # their axes are the figure's axes too
        yield from _texts(sub)


def translate_figure(figure: FigureBase, language: str | None = None) -> dict[str, list[str]]:
    """Put the words of ``figure`` into ``language`` (default: the current one).

    Each text of :func:`figure_texts` and each fixed tick label that holds
    words is replaced by its translation (:func:`splinekit.language.translate`);
    a text the table has no entry for stays as it is.

    Returns
    -------
    dict
        ``"entries"``: the table entries used (English texts, sorted);
        ``"untranslated"``: the texts left in English. Both empty for English.
    """
    language = get_language() if language is None else language
    entries: set[str] = set()
    missing: set[str] = set()
    if language == "en":
        return {"entries": [], "untranslated": []}

    def translated(value: str) -> str:
        with used_entries() as used:
            result = translate(value, language)
        if result is None:
            missing.add(value)
            return value
        entries.update(used)
        return result

    for item in figure_texts(figure):
        value = item.get_text()
        if value:
            item.set_text(translated(value))
    for ax in figure.axes:
        for axis in (ax.xaxis, ax.yaxis):
            formatter = axis.get_major_formatter()
            if isinstance(formatter, FixedFormatter):
                formatter.seq = [translated(str(label)) for label in formatter.seq]
    return {"entries": sorted(entries), "untranslated": sorted(missing)}


def static(figure: Figure, dpi: float | None = None) -> None:
    """Display ``figure`` as a PNG image in the notebook and close it.

    In a language other than English the figure's words are translated
    first (:func:`translate_figure`), and the image's output metadata
    records under ``"splinekit"`` which table entries were used and which
    words had none, so a test can find a figure left in English.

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

    language = get_language()
    record = translate_figure(figure, language)
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=figure.dpi if dpi is None else dpi,
                   bbox_inches="tight", metadata={"Software": None})
    import matplotlib.pyplot as plt

    plt.close(figure)
    image = Image(data=buffer.getvalue(), format="png")
    if language == "en":
        display(image)
    else:
        display(image, metadata={METADATA_KEY: {"language": language, **record}})
