"""The six live figures of the lessons in a marimo notebook.

    marimo edit examples/marimo_figures.py     (or: marimo run ...)

Each figure is wrapped with ``mo.ui.anywidget``: the figure draws its own
controls in the page, and when a point or a control is let go the page
hands the new value to Python, so the cells that read the figure run again.
The cell after the curve editor shows its points as Python holds them.
"""

# a marimo cell shows the value of its last expression
# ruff: noqa: B018

import marimo

__generated_with = "0.26.1"
app = marimo.App(width="medium")


@app.cell
def _():
    import marimo as mo

    from splinekit.widgets import (
        ArcLengthExplorer,
        BlendingExplorer,
        CameraPath,
        CurveEditor,
        MotionCurveEditor,
        SamplingComparison,
    )

    return (
        ArcLengthExplorer,
        BlendingExplorer,
        CameraPath,
        CurveEditor,
        MotionCurveEditor,
        SamplingComparison,
        mo,
    )


@app.cell
def _(mo):
    mo.md(
        """
        # splinekit's live figures in marimo

        Drag the points, move the sliders, pick another curve from the menus.
        """
    )
    return


@app.cell
def _(CurveEditor, mo):
    editor = mo.ui.anywidget(CurveEditor())
    editor
    return (editor,)


@app.cell
def _(editor, mo):
    _lines = [
        f"**The curve editor's points in Python** ({editor.state['kind']}):",
        "",
        "| point | x | y |",
        "| ---: | ---: | ---: |",
    ]
    _lines += [
        f"| {_i} | {_x:.3f} | {_y:.3f} |" for _i, (_x, _y) in enumerate(editor.state["points"])
    ]
    mo.md("\n".join(_lines))
    return


@app.cell
def _(BlendingExplorer, mo):
    blending = mo.ui.anywidget(BlendingExplorer())
    blending
    return (blending,)


@app.cell
def _(SamplingComparison, mo):
    sampling = mo.ui.anywidget(SamplingComparison())
    sampling
    return (sampling,)


@app.cell
def _(ArcLengthExplorer, mo):
    arclength = mo.ui.anywidget(ArcLengthExplorer())
    arclength
    return (arclength,)


@app.cell
def _(MotionCurveEditor, mo):
    motion = mo.ui.anywidget(MotionCurveEditor())
    motion
    return (motion,)


@app.cell
def _(CameraPath, mo):
    camera = mo.ui.anywidget(CameraPath())
    camera
    return (camera,)


@app.cell
def _(arclength, blending, camera, mo, motion, sampling):
    def _settings(figure):
        return ", ".join(
            f"{_name} = {_control.value!r}" for _name, _control in figure.controls.items()
        )

    mo.md(
        "**The controls' values in Python**\n\n"
        + "\n".join(
            f"- {_name}: {_settings(_figure)}"
            for _name, _figure in [
                ("BlendingExplorer", blending),
                ("SamplingComparison", sampling),
                ("ArcLengthExplorer", arclength),
                ("MotionCurveEditor", motion),
                ("CameraPath", camera),
            ]
        )
    )
    return


if __name__ == "__main__":
    app.run()
