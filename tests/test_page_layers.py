"""Each moving layer is declared once: the function that builds its vertices
from the points sets the artist's data and gives the page its ``W``; the
widget's ``_show`` leaves such an artist alone, and what the page would draw
is what the kernel holds."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

from splinekit import widgets  # noqa: E402
from splinekit.widgets.layers import (  # noqa: E402
    LayerMismatch,
    PageLayer,
    set_vertices,
    vertices_of,
)

#: Every widget of the library (the subclasses of LiveFigure it defines).
WIDGETS = sorted((cls for cls in widgets.LiveFigure.__subclasses__()
                  if cls.__module__.startswith("splinekit.")), key=lambda cls: cls.__name__)


def test_the_six_widgets_are_found():
    assert {cls.__name__ for cls in WIDGETS} == {
        "ArcLengthExplorer", "BlendingExplorer", "CameraPath", "CurveEditor",
        "MotionCurveEditor", "SamplingComparison"}


@pytest.mark.parametrize("cls", WIDGETS, ids=lambda c: c.__name__)
def test_show_leaves_the_declared_layers_to_their_declaration(cls):
    """``_show`` moves no artist whose vertices a declaration builds: put
    something else into them, show again, and it stays; the figure's own
    drawing then puts W @ P back."""
    live = cls()
    declared = [layer for layer in live._layers.values()
                if layer.vertices is not None or layer.selected]
    if cls is widgets.CameraPath:
        assert declared == []  # 3-D lines: all from the kernel
    else:
        assert declared
    for layer in declared:
        set_vertices(layer.artist, np.full((1, 2), 123.0))
    live._show(live._computed)
    for layer in declared:
        np.testing.assert_array_equal(vertices_of(layer.artist), [[123.0, 123.0]],
                                      err_msg=layer.id)
    live._draw(live._computed)
    targets = {name: np.asarray(points, float) for name, _, points in live._targets()}
    _, _, W = live.page_state()
    for layer in declared:
        if layer.id in W:
            np.testing.assert_allclose(W[layer.id] @ targets[layer.target],
                                       vertices_of(layer.artist), atol=1e-12, err_msg=layer.id)
        else:
            assert not np.array_equal(vertices_of(layer.artist), [[123.0, 123.0]]), layer.id
    live.close()


@pytest.mark.parametrize("cls", WIDGETS, ids=lambda c: c.__name__)
def test_what_the_page_draws_is_what_the_kernel_holds_after_moves(cls):
    """After moves of every draggable point, each ``W @ P`` is the artist's
    data (the check that raises otherwise ran on every update)."""
    live = cls()
    rng = np.random.default_rng(7)
    for name, ax, points in live._targets()[:1]:
        for index in range(len(points)):
            (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
            xy = (x0 + (x1 - x0) * rng.uniform(0.3, 0.7), y0 + (y1 - y0) * rng.uniform(0.3, 0.7))
            live.pointer.release(name, index, xy)
    targets = {name: np.asarray(points, float) for name, _, points in live._targets()}
    _, update, W = live.page_state()
    for id, matrix in W.items():
        layer = live._layers[id]
        np.testing.assert_allclose(matrix @ targets[layer.target], vertices_of(layer.artist),
                                   atol=1e-9, err_msg=id)
    live.close()


ARTISTS = {
    "line": lambda ax: ax.plot([0, 1], [0, 1])[0],
    "collection": lambda ax: ax.add_collection(
        matplotlib.collections.LineCollection([[(0, 0), (1, 1)]])),
    "polygon": lambda ax: ax.add_patch(matplotlib.patches.Polygon([[0, 0], [1, 0], [0, 1]])),
    "scatter": lambda ax: ax.scatter([0, 1], [1, 0]),
    "text": lambda ax: ax.text(0.5, 0.5, "p"),
}


@pytest.mark.parametrize("kind", list(ARTISTS))
def test_set_vertices_is_read_back_by_vertices_of(kind):
    ax = Figure().add_subplot()
    artist = ARTISTS[kind](ax)
    vertices = {
        "line": [[0.0, 1.0], [2.0, np.nan], [3.0, 4.0]],
        "collection": [[0.0, 1.0], [2.0, 3.0], [np.nan, np.nan], [4.0, 5.0], [6.0, 7.0]],
        "polygon": [[0.0, 0.0], [2.0, 0.0], [2.0, 1.0], [0.0, 0.0]],  # closed
        "scatter": [[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]],
        "text": [[1.5, 2.5]],
    }[kind]
    set_vertices(artist, np.array(vertices))
    np.testing.assert_array_equal(vertices_of(artist), vertices)


def test_a_layer_is_placed_from_its_function_and_refuses_what_is_not_linear():
    ax = Figure().add_subplot()
    line = ax.plot([], [])[0]
    points = np.array([[0.0, 1.0], [2.0, 3.0], [4.0, 1.0]])
    mean = PageLayer("mean", line, vertices=lambda c, P: P.mean(axis=0) * c["scale"],
                     key=lambda c: c["scale"])
    mean.place({"scale": 2.0}, points, None)
    np.testing.assert_allclose(vertices_of(line), [[4.0, 10.0 / 3.0]])
    np.testing.assert_allclose(mean.weights, [[2 / 3, 2 / 3, 2 / 3]])
    assert mean.source == "weights"
    shifted = PageLayer("shifted", ax.plot([], [])[0], vertices=lambda c, P: P + 1.0)
    with pytest.raises(LayerMismatch, match="'shifted': W @ P differs"):
        shifted.place({}, points, None)
    assert shifted.source == "data"
    # declared not linear for these values: data, and no check
    held = PageLayer("held", ax.plot([], [])[0], vertices=lambda c, P: P + 1.0,
                     linear=lambda c: False)
    held.place({}, points, None)
    assert held.source == "data" and held.weights is None
    np.testing.assert_array_equal(vertices_of(held.artist), points + 1.0)
    with pytest.raises(ValueError, match="not both"):
        PageLayer("both", ax.plot([], [])[0], vertices=lambda c, P: P, selected=True)
    with pytest.raises(TypeError, match="data coordinates"):
        PageLayer("axvline", ax.axvline(0.5), vertices=lambda c, P: P)


@pytest.mark.parametrize("make", [
    "CurveEditor", "BlendingExplorer", "SamplingComparison", "ArcLengthExplorer",
    "MotionCurveEditor", "CameraPath"])
def test_a_layer_the_kernel_draws_names_the_points_it_follows(make):
    """A kernel-drawn layer depends on one of the figure's draggable point
    sets or on none (target None): a page without a kernel hides the layers
    of the set a student moved, so a layer naming a set the figure has not
    would stay, wrong for the moved points."""
    from splinekit import widgets

    figure = getattr(widgets, make)()
    scene, _update, _weights = figure.page_state()
    names = {target["name"] for target in scene["targets"]}
    for layer in scene["layers"]:
        assert layer["target"] is None or layer["target"] in names, (make, layer["id"])



def _set(name: str, value):
    return lambda figure: setattr(figure.controls[name], "value", value)


#: Changes of each figure with layers from W: its menus, sliders and point
#: counts; ``BACK`` marks a return to settings seen before (every W kept).
BACK = True
CHANGES = {
    "CurveEditor": [
        (_set("t", 1.25), 0), (_set("t", 4.5), 0), (_set("t", 1.25), BACK),
        (lambda f: f.set_kind("kochanek-bartels"), 0), (_set("tension", 0.5), 0),
        (_set("bias", -0.25), 0), (_set("t", 2.0), 0), (_set("tension", 0.0), 0),
        (_set("bias", 0.0), 0), (lambda f: f.add_point((5.0, 5.0)), 0), (_set("t", 4.5), 0),
        (lambda f: f.remove_point(len(f.points) - 1), 0), (_set("t", 1.25), BACK),
        (lambda f: f.set_kind("bezier"), 0), (_set("t", 0.5), 0),
        (lambda f: f.add_point((1.0, 5.0)), 0), (_set("t", 0.25), 0),
        (lambda f: f.remove_point(1), 0), (lambda f: f.set_kind("b-spline"), 0),
        (_set("t", 3.5), 0), (lambda f: f.set_kind("catmull-rom"), 0), (_set("t", 1.25), BACK),
    ],
    "BlendingExplorer": [
        (_set("t", 0.8), 0), (_set("basis", "M_S"), 0), (_set("t", 0.35), 0),
        (_set("basis", "M_B"), BACK), (_set("t", 0.8), BACK),
        (lambda f: f.move_point(1, (0.4, 0.9)), BACK), (_set("basis", "M_S"), 0),
    ],
    "SamplingComparison": [
        (_set("n", 30), 0), (_set("time", 0.8), 0), (_set("kind", "b-spline"), 0),
        (_set("n", 15), 0), (_set("kind", "catmull-rom"), BACK), (_set("time", 0.3), BACK),
        (_set("motion", "linear"), 0),
    ],
    "ArcLengthExplorer": [
        (_set("steps", 4), 0), (_set("kind", "natural"), 0), (_set("steps", 8), 0),
        (_set("kind", "catmull-rom"), BACK),
    ],
}


@pytest.mark.parametrize("make", list(CHANGES))
def test_a_kept_w_is_the_one_made_afresh(make, monkeypatch):
    """Each layer keeps the W it made by its key (the point count and what
    its declaration names): after changes of the curve type, of the point
    count and of the parameters, every W the page gets is the one made
    afresh from the layer's function on unit points, and a return to
    settings seen before makes none."""
    from splinekit import widgets
    from splinekit.weights import linear_weights
    from splinekit.widgets import layers

    made = []
    monkeypatch.setattr(layers, "linear_weights",
                        lambda construction, count: made.append(count)
                        or linear_weights(construction, count))
    figure = getattr(widgets, make)()
    for step, (change, back) in enumerate(CHANGES[make]):
        before = len(made)
        change(figure)
        assert figure.message == "", (step, figure.message)
        assert not back or len(made) == before, (step, len(made) - before)
        targets = {name: np.asarray(points, float) for name, _, points in figure._targets()}
        _, _, page_weights = figure.page_state()
        assert page_weights, step
        for id, weights in page_weights.items():
            layer = figure._layers[id]
            points = targets[layer.target]
            fresh = linear_weights(lambda unit, layer=layer: layer.vertices(figure._computed,
                                                                            unit), len(points))
            np.testing.assert_array_equal(weights, fresh, err_msg=f"step {step}: {id}")
    figure.close()
