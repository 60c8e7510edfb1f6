"""splinekit.plot: each helper draws the right data and updates it in place."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402
from hypothesis import given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402
from hypothesis.extra.numpy import arrays  # noqa: E402
from matplotlib.figure import Figure  # noqa: E402

import splinekit as sk  # noqa: E402
from splinekit import plot  # noqa: E402

POINTS = np.array([[0.0, 0.0], [1.0, 2.0], [3.0, 2.5], [4.0, 0.5], [5.0, 1.5], [6.0, 0.0],
                   [7.0, 1.0]])


@pytest.fixture
def ax():
    figure = Figure()
    return figure.add_subplot()


def line_xy(line):
    x, y = line.get_data()
    return np.column_stack([np.asarray(x, float), np.asarray(y, float)])


def test_curve_samples_include_knots_and_ends():
    spline = sk.CatmullRom(POINTS)
    t = plot.curve_samples(spline, 8)
    assert t[0] == 0 and t[-1] == 6
    assert np.all(np.isin(spline.knots, t))
    assert len(t) == 6 * 8 + 1
    assert np.all(np.diff(t) > 0)


def test_curve_line_lies_on_curve_and_update_moves_it(ax):
    spline = sk.BSpline(POINTS)
    drawn = plot.curve(ax, spline, per_segment=16)
    xy = line_xy(drawn.line)
    t = plot.curve_samples(spline, 16)
    np.testing.assert_allclose(xy, spline(t))
    line_before = drawn.line
    moved = POINTS + [0.0, 1.0]
    drawn.update(sk.BSpline(moved))
    assert drawn.line is line_before  # the same artist, moved
    np.testing.assert_allclose(line_xy(drawn.line), sk.BSpline(moved)(t))
    assert len(ax.lines) == 1


def test_one_dimensional_curve_is_plotted_against_t(ax):
    curve = sk.NaturalSpline([0.0, 1.0, 0.5])
    drawn = plot.curve(ax, curve, per_segment=4)
    x, y = drawn.line.get_data()
    np.testing.assert_allclose(x, plot.curve_samples(curve, 4))
    np.testing.assert_allclose(y, curve(np.asarray(x))[:, 0])


def test_3d_curve_needs_3d_axes(ax):
    with pytest.raises(ValueError, match="3-D axes"):
        plot.curve(ax, sk.CatmullRom(np.eye(3)))
    figure = Figure()
    ax3 = figure.add_subplot(projection="3d")
    drawn = plot.curve(ax3, sk.CatmullRom(np.eye(3)))
    x, y, z = drawn.line.get_data_3d()
    assert np.isclose(x[0], 1) and np.isclose(z[-1], 1)


def test_control_polygon_update(ax):
    polygon = plot.control_polygon(ax, POINTS)
    np.testing.assert_allclose(line_xy(polygon.line), POINTS)
    polygon.update(POINTS[::-1])
    np.testing.assert_allclose(line_xy(polygon.line), POINTS[::-1])
    with pytest.raises(ValueError, match="points"):
        polygon.update([[np.nan, 0.0]])


def test_convex_hull_of_a_square_with_inner_points():
    square = np.array([[0, 0], [1, 0], [1, 1], [0, 1], [0.5, 0.5], [0.2, 0.7], [1, 0.5]])
    hull = plot.convex_hull_vertices(square)
    assert {tuple(v) for v in hull} == {(0, 0), (1, 0), (1, 1), (0, 1)}
    # counter-clockwise: positive area (shoelace)
    x, y = hull[:, 0], hull[:, 1]
    assert 0.5 * np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y) == pytest.approx(1.0)


def test_convex_hull_degenerate_cases():
    np.testing.assert_allclose(plot.convex_hull_vertices([[1.0, 2.0]] * 3), [[1.0, 2.0]])
    line = plot.convex_hull_vertices([[0, 0], [1, 1], [2, 2], [3, 3]])
    assert {tuple(v) for v in line} == {(0, 0), (3, 3)}
    with pytest.raises(ValueError, match="coordinates"):
        plot.convex_hull_vertices(np.zeros((4, 3)))


@settings(max_examples=60, deadline=None)
@given(arrays(float, st.tuples(st.integers(3, 12), st.just(2)),
              elements=st.floats(-10, 10, allow_nan=False).map(lambda v: round(v, 3))))
def test_hull_contains_every_point_and_bezier_curve(points):
    hull = plot.convex_hull_vertices(points)
    if len(hull) < 3:
        return
    edges = np.roll(hull, -1, axis=0) - hull
    for probe in (points, sk.Bezier(points[:4])(np.linspace(0, 1, 50))):
        relative = probe[:, None, :] - hull[None, :, :]
        cross = edges[None, :, 0] * relative[..., 1] - edges[None, :, 1] * relative[..., 0]
        scale = 1e-9 * (1 + np.abs(points).max()) ** 2
        assert np.all(cross >= -scale)


def test_hull_artist_follows_points(ax):
    hull = plot.convex_hull(ax, POINTS)
    hull.update(POINTS * 2)
    corners = hull.patch.get_xy()
    assert np.isclose(corners[:, 0].max(), 14) and np.isclose(corners[:, 0].min(), 0)


@pytest.mark.parametrize("M", [sk.M_I, sk.M_B, sk.M_S, sk.M_CR, sk.M_H])
def test_blending_functions_show_M_times_u(ax, M):
    drawn = plot.blending_functions(ax, M, t=0.25, samples=11)
    grid = np.linspace(0, 1, 11)
    for j, line in enumerate(drawn.lines):
        np.testing.assert_allclose(line.get_ydata(), sk.blending(M, grid)[:, j])
    drawn.update(t=0.75)
    offsets = drawn.dots.get_offsets()
    np.testing.assert_allclose(offsets[:, 0], 0.75)
    np.testing.assert_allclose(offsets[:, 1], sk.blending(M, 0.75))
    assert drawn.cursor.get_xdata()[0] == 0.75
    np.testing.assert_allclose(drawn.weights(), sk.blending(M, 0.75))


def test_blending_update_switches_matrix(ax):
    drawn = plot.blending_functions(ax, sk.M_B, samples=5)
    drawn.update(sk.M_S)
    np.testing.assert_allclose(drawn.lines[1].get_ydata(),
                               sk.blending(sk.M_S, np.linspace(0, 1, 5))[:, 1])
    with pytest.raises(ValueError, match="shape"):
        drawn.update(np.eye(3))


def test_interpolation_blending_goes_negative(ax):
    drawn = plot.blending_functions(ax, sk.M_I, samples=401)
    lowest = min(line.get_ydata().min() for line in drawn.lines)
    highest = max(line.get_ydata().max() for line in drawn.lines)
    assert lowest == pytest.approx(-0.316, abs=2e-3)
    assert highest == pytest.approx(1.056, abs=2e-3)


def test_bspline_basis_functions_sum_to_one(ax):
    spline = sk.BSpline(POINTS)
    drawn = plot.bspline_basis_functions(ax, spline, t=1.5, per_segment=8)
    assert len(drawn.lines) == len(POINTS)
    total = sum(line.get_ydata() for line in drawn.lines)
    np.testing.assert_allclose(total, 1.0)
    x, y = drawn.dots.get_data()
    np.testing.assert_allclose(y, spline.basis_functions(1.5)[0])
    drawn.update(t=3.0)
    assert drawn.cursor.get_xdata()[0] == 3.0
    with pytest.raises(ValueError, match="control points"):
        drawn.update(sk.BSpline(POINTS[:5]))


def test_de_casteljau_levels(ax):
    control = POINTS[:4]
    drawn = plot.de_casteljau(ax, control, 0.3)
    assert len(drawn.levels) == 2
    np.testing.assert_allclose(line_xy(drawn.levels[0]), 0.7 * control[:-1] + 0.3 * control[1:])
    np.testing.assert_allclose(line_xy(drawn.point)[0], sk.Bezier(control)(0.3))
    drawn.update(control[:3], 0.5)  # lower degree: the unused level is emptied
    assert len(drawn.levels[1].get_xdata()) == 0
    np.testing.assert_allclose(line_xy(drawn.point)[0], sk.Bezier(control[:3])(0.5))
    with pytest.raises(ValueError, match="at most"):
        drawn.update(POINTS, 0.5)


def test_tangents_at_knots_reach_bezier_inner_points(ax):
    control = POINTS[:4]
    drawn = plot.tangents(ax, sk.Bezier(control))  # default: at the knots 0 and 1
    segments = np.array(drawn.segments.get_segments())
    np.testing.assert_allclose(segments[0], [control[0], control[1]])
    np.testing.assert_allclose(segments[1], [control[3], control[3] + (control[3] - control[2])])


def test_sample_ticks_are_normal_and_sized(ax):
    curve = sk.CatmullRom(POINTS)
    t = np.linspace(0, 6, 13)
    drawn = plot.sample_ticks(ax, curve, t, length=0.2)
    np.testing.assert_allclose(line_xy(drawn.dots), curve(t))
    segments = np.array(drawn.ticks.get_segments())
    tick = segments[:, 1] - segments[:, 0]
    np.testing.assert_allclose(np.linalg.norm(tick, axis=1), 0.2)
    np.testing.assert_allclose(np.einsum("ij,ij->i", tick, curve(t, derivative=1)), 0,
                               atol=1e-12)


def test_sample_ticks_at_zero_speed_stay_finite(ax):
    spline = sk.BSpline(POINTS, repeat_ends=True)  # speed zero at both ends
    drawn = plot.sample_ticks(ax, spline, [spline.domain[0], spline.domain[1]])
    assert np.all(np.isfinite(np.array(drawn.ticks.get_segments())))


def test_speed_profile(ax):
    curve = sk.CatmullRom(POINTS)
    drawn = plot.speed_profile(ax, curve, per_segment=4)
    t, speed = drawn.line.get_data()
    np.testing.assert_allclose(speed, np.linalg.norm(curve(np.asarray(t), 1), axis=1))
    drawn.mark(2.5)
    assert drawn.cursor.get_xdata()[0] == 2.5
    drawn.set_data([0, 1], [2, 3])
    np.testing.assert_allclose(drawn.line.get_ydata(), [2, 3])


class _Table:
    """A stand-in with the ArcLengthTable columns."""

    def __init__(self):
        self.u = np.array([0.0, 0.5, 1.0, 0.5, 1.0])
        self.segment = np.array([0, 0, 0, 1, 1])
        self.s = np.array([0.0, 1.0, 2.0, 2.5, 3.0])


def test_arc_length_table_plots_global_parameter(ax):
    drawn = plot.arc_length_table(ax, _Table())
    np.testing.assert_allclose(drawn.line.get_xdata(), [0, 0.5, 1, 1.5, 2])
    np.testing.assert_allclose(drawn.line.get_ydata(), [0, 1, 2, 2.5, 3])
    with pytest.raises(TypeError, match="ArcLengthTable"):
        plot.arc_length_table(ax, object())


def test_motion_curve(ax):
    drawn = plot.motion_curve(ax, lambda t: t**2, keys=[[0, 0], [1, 1]], samples=5)
    np.testing.assert_allclose(drawn.line.get_ydata(), np.linspace(0, 1, 5) ** 2)
    drawn.update(lambda t: np.sqrt(t), keys=[[0, 0], [0.5, 0.7], [1, 1]])
    np.testing.assert_allclose(drawn.line.get_ydata(), np.sqrt(np.linspace(0, 1, 5)))
    assert len(drawn.keys.get_xdata()) == 3
    with pytest.raises(ValueError, match="finite"):
        drawn.update(lambda t: t * np.nan)
    with pytest.raises(TypeError, match="callable"):
        plot.motion_curve(ax, 3.0)


def test_artists_visibility_and_animation(ax):
    drawn = plot.blending_functions(ax, sk.M_B)
    assert len(drawn.artists) == 6
    drawn.set_visible(False)
    assert not any(a.get_visible() for a in drawn.artists)
    drawn.set_animated(True)
    assert all(a.get_animated() for a in drawn.artists)


def test_wrong_arguments_are_named(ax):
    with pytest.raises(TypeError, match="ax must be"):
        plot.curve("axes", sk.CatmullRom(POINTS))
    with pytest.raises(TypeError, match="curve must be"):
        plot.curve(ax, POINTS)
    with pytest.raises(ValueError, match="per_segment"):
        plot.curve_samples(sk.CatmullRom(POINTS), 0)
    with pytest.raises(ValueError, match="square"):
        plot.blending_functions(ax, np.ones((4, 3)))
