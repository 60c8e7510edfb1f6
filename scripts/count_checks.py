"""Count the input checks (``splinekit._validation``) of one CurveEditor
update for a drag move, and of the same update done on the trusted path.

    python scripts/count_checks.py [kind ...]

First the real widget: a drag is started, then one move arrives as the
page sends it (``pointer.move``) and every call of a
``splinekit._validation`` function during it is counted (nested calls too:
``as_points`` calls ``as_finite_array``). Then the same update's work the
way the widget layer does it on the trusted path: the two checks of the
pointer's input (``as_index``, ``as_xy``), and everything after them with
``check=False``. A count, not a timing.
"""

from __future__ import annotations

import collections
import sys
import types

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402

from splinekit import _validation, kinds, widgets  # noqa: E402

COUNTS: collections.Counter = collections.Counter()


def count_checks() -> None:
    """Wrap every check where the library's modules look it up."""
    originals = {
        name: function for name, function in vars(_validation).items()
        if name.startswith(("as_", "check_")) and callable(function)
    }

    def counted(name, function):
        def wrapper(*args, **kwargs):
            COUNTS[name] += 1
            return function(*args, **kwargs)
        return wrapper

    wrapped = {name: counted(name, function) for name, function in originals.items()}
    for module in list(sys.modules.values()):
        if isinstance(module, types.ModuleType) and module.__name__.startswith("splinekit"):
            for name, function in originals.items():
                if getattr(module, name, None) is function:
                    setattr(module, name, wrapped[name])


def trusted_update(editor, index, xy):
    """One move of point ``index`` to ``xy`` on the trusted path."""
    index = _validation.as_index(index, "index", len(editor.points))
    xy = _validation.as_xy(xy)
    state = editor.state
    points = np.array(state["points"])
    points[index] = xy
    curve = kinds.make_curve(state["kind"], points, check=False, tension=state["tension"],
                             continuity=state["continuity"], bias=state["bias"])
    start, end = curve.domain
    t = float(np.clip(state["t"], start, end))
    curve(np.array(t), check=False)
    knots = curve.knots
    curve(knots[1:-1], check=False)
    editor.curve.update(curve)
    editor.polygon.update(points, check=False)
    editor.hull.update(points, check=False)
    editor.tangent.update(curve, np.array([t]), check=False)
    if state["kind"] == "bezier":
        editor.skeleton.update(points, t, check=False)


def main(argv: list[str]) -> int:
    count_checks()
    for kind in argv or ["catmull-rom", "bezier", "b-spline", "natural", "kochanek-bartels"]:
        editor = widgets.CurveEditor(kind=kind)
        start = editor.points[3]
        editor.pointer.press("points", 3)
        editor.pointer.move("points", 3, start + 0.2)
        COUNTS.clear()
        editor.pointer.move("points", 3, start + 0.4)
        widget = dict(COUNTS)
        editor.pointer.release("points", 3, start + 0.4)
        COUNTS.clear()
        trusted_update(editor, 3, start + 0.6)
        trusted = dict(COUNTS)
        for label, counts in (("widget update", widget), ("trusted path", trusted)):
            listed = ", ".join(f"{name} {n}" for name, n in sorted(counts.items()))
            print(f"{kind:17s} {label}: {sum(counts.values()):3d} checks ({listed})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
