"""Draw the README's picture: one set of keys, the lecture's curves through it.

    python scripts/make_readme_figure.py   # writes lessons/media/splinekit.png
"""

from __future__ import annotations

import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import splinekit as sk  # noqa: E402

OUT = pathlib.Path(__file__).resolve().parent.parent / "lessons" / "media" / "splinekit.png"

points = np.array([[0, 0], [1, 2], [3, 2.5], [4, 0.5], [6, 0], [7, 2], [9, 2.2]], dtype=float)
curves = {
    "Bézier spline (C0)": sk.BezierSpline(points),
    "uniform B-spline (C2, approximating)": sk.BSpline(points, repeat_ends=True),
    "Catmull-Rom (C1, interpolating)": sk.CatmullRom(points),
    "natural spline (C2, interpolating)": sk.NaturalSpline(points),
}
fig, axes = plt.subplots(2, 2, figsize=(10, 5.2))
for ax, (title, curve) in zip(axes.flat, curves.items(), strict=True):
    t = np.linspace(*curve.domain, 400)
    ax.plot(points[:, 0], points[:, 1], "o--", color="0.6", lw=1, ms=5, label="control points")
    ax.plot(*curve(t).T, lw=2.2, color="C0")
    ticks = curve(np.linspace(*curve.domain, 25))
    ax.plot(*ticks.T, ".", color="C3", ms=6)
    ax.set_title(title, fontsize=10)
    ax.set_aspect("equal")
    ax.set_xticks([])
    ax.set_yticks([])
fig.suptitle(
    "Same keys, four curves of the lecture (dots: equal parameter steps, not equal distances)",
    fontsize=11,
)
fig.tight_layout()
fig.savefig(OUT, dpi=90, bbox_inches="tight", metadata={"Software": None})
print(OUT)
