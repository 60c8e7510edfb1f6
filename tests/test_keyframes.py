"""Keyframe animation: keys, interpolation type, motion, frames, camera, key files."""

import json

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import splinekit as sk
from splinekit import keyfile
from splinekit import motion as motions
from splinekit.arclength import arc_length

INTERPOLATING = ["linear", "catmull-rom", "kochanek-bartels", "natural"]
ALL = INTERPOLATING + ["b-spline"]
KB = {"tension": 0.3, "continuity": -0.2, "bias": 0.4}

TIMES = np.array([0.0, 0.7, 2.0, 2.5, 4.0])
POSITIONS_3D = np.array(
    [[0.0, 0.0, 0.0], [1.0, 2.0, 0.5], [3.0, 1.0, 1.5], [4.0, -1.0, 1.0], [6.0, 0.0, 0.0]]
)
POSITIONS_2D = POSITIONS_3D[:, :2]
ORIENTATIONS_3D = sk.axis_angle([0.2, 0.5, 1.0], np.array([0.0, 0.6, 1.5, 1.9, 2.7]))
ORIENTATIONS_2D = sk.rotation_2d(np.array([0.0, -0.8, -1.4, 0.3, 1.0]))
TARGETS = np.array(
    [[3.0, 3.0, 0.0], [3.0, 3.5, 0.5], [2.0, 4.0, 0.0], [5.0, 4.0, 1.0], [8.0, 2.0, 0.0]]
)


def options(kind):
    return dict(KB) if kind == "kochanek-bartels" else {}


def assert_frames(frames, atol=1e-12):
    dim = frames.shape[-1]
    gram = np.swapaxes(frames, -1, -2) @ frames
    np.testing.assert_allclose(gram, np.broadcast_to(np.eye(dim), gram.shape), atol=atol)
    np.testing.assert_allclose(np.linalg.det(frames), 1.0, atol=atol)
    if dim == 3:
        np.testing.assert_allclose(
            np.cross(frames[..., 0], frames[..., 1]), frames[..., 2], atol=atol
        )


# -- keys are hit --------------------------------------------------------------
@pytest.mark.parametrize("kind", INTERPOLATING)
@pytest.mark.parametrize(
    "positions, orientations",
    [(POSITIONS_3D, ORIENTATIONS_3D), (POSITIONS_2D, ORIENTATIONS_2D)],
    ids=["3d", "2d"],
)
def test_keys_are_hit_at_key_times(kind, positions, orientations):
    anim = sk.KeyframeAnimation(
        TIMES, positions, orientations, interpolation=kind, **options(kind)
    )
    np.testing.assert_allclose(anim.position(TIMES), positions, atol=1e-13)
    np.testing.assert_allclose(anim.frame(TIMES), orientations, atol=1e-13)
    for i, t in enumerate(TIMES):  # scalar calls too
        np.testing.assert_allclose(anim.position(t), positions[i], atol=1e-13)
        assert anim.frame(t).shape == (anim.dim, anim.dim)


@pytest.mark.parametrize("kind", INTERPOLATING)
def test_camera_keys_and_look_at_keys_are_hit(kind):
    anim = sk.KeyframeAnimation(
        TIMES, POSITIONS_3D, look_at=TARGETS, interpolation=kind, **options(kind)
    )
    np.testing.assert_allclose(anim.position(TIMES), POSITIONS_3D, atol=1e-13)
    np.testing.assert_allclose(anim.look_at(TIMES), TARGETS, atol=1e-13)
    np.testing.assert_allclose(
        anim.frame(TIMES), sk.look_at_frame(POSITIONS_3D, TARGETS), atol=1e-13
    )


def test_the_interpolation_types_are_the_library_curves():
    points = POSITIONS_3D
    cases = {
        "catmull-rom": sk.CatmullRom(points, times=TIMES),
        "natural": sk.NaturalSpline(points, times=TIMES),
        "kochanek-bartels": sk.KochanekBartels(points, **KB, times=TIMES),
    }
    t = np.linspace(0, 4, 57)
    for kind, curve in cases.items():
        anim = sk.KeyframeAnimation(TIMES, points, interpolation=kind, **options(kind))
        np.testing.assert_allclose(anim.position(t), curve(t), atol=1e-14)
    # linear: straight segments, velocity = chord / duration
    linear = sk.KeyframeAnimation(TIMES, points, interpolation="linear")
    middle = (TIMES[1:] + TIMES[:-1]) / 2
    np.testing.assert_allclose(linear.position(middle), (points[1:] + points[:-1]) / 2)
    np.testing.assert_allclose(
        linear.path(middle, derivative=1), np.diff(points, axis=0) / np.diff(TIMES)[:, None]
    )


def test_b_spline_approximates_and_is_mapped_linearly_in_time():
    anim = sk.KeyframeAnimation(TIMES, POSITIONS_3D, interpolation="b-spline")
    spline = sk.BSpline(POSITIONS_3D, repeat_ends=True)
    # tripled ends: starts and ends on the end keys ...
    np.testing.assert_allclose(anim.position(TIMES[[0, -1]]), POSITIONS_3D[[0, -1]], atol=1e-13)
    # ... misses the inner keys (it approximates) ...
    inner = anim.position(TIMES[1:-1])
    assert np.all(np.linalg.norm(inner - POSITIONS_3D[1:-1], axis=1) > 1e-3)
    # ... and its parameter is an affine map of time
    t = np.linspace(TIMES[0], TIMES[-1], 31)
    u = (t - TIMES[0]) / (TIMES[-1] - TIMES[0]) * spline.domain[1]
    np.testing.assert_allclose(anim.position(t), spline(u), atol=1e-13)


# -- frames --------------------------------------------------------------------
@pytest.mark.parametrize("kind", ALL)
def test_frames_orthonormal_right_handed_at_many_times(kind):
    t = np.linspace(TIMES[0], TIMES[-1], 257)
    keys = ((POSITIONS_3D, ORIENTATIONS_3D), (POSITIONS_2D, ORIENTATIONS_2D))
    for positions, orientations in keys:
        anim = sk.KeyframeAnimation(TIMES, positions, orientations, interpolation=kind,
                                    **options(kind))
        frames = anim.frame(t)
        assert frames.shape == (257, anim.dim, anim.dim)
        assert_frames(frames)
    camera = sk.KeyframeAnimation(TIMES, POSITIONS_3D, look_at=TARGETS, interpolation=kind,
                                  **options(kind))
    assert_frames(camera.frame(t))
    assert_frames(camera.slerp_frame(t))


def test_frame_is_rebuilt_from_the_interpolated_axis_points():
    anim = sk.KeyframeAnimation(TIMES, POSITIONS_3D, ORIENTATIONS_3D)
    t = np.linspace(0, 4, 41)
    paths = anim.paths
    assert set(paths) == {"position", "x", "z"}
    expected = sk.frame_from_points(paths["position"](t), paths["x"](t), paths["z"](t))
    np.testing.assert_allclose(anim.frame(t), expected, atol=1e-15)
    np.testing.assert_allclose(paths["x"](TIMES), POSITIONS_3D + ORIENTATIONS_3D[:, :, 0],
                               atol=1e-13)


def test_frame_shapes_follow_t():
    anim = sk.KeyframeAnimation(TIMES, POSITIONS_3D, ORIENTATIONS_3D)
    t = np.linspace(0, 4, 12).reshape(3, 4)
    assert anim.position(t).shape == (3, 4, 3)
    assert anim.frame(t).shape == (3, 4, 3, 3)
    assert anim.slerp_frame(t).shape == (3, 4, 3, 3)


# -- camera --------------------------------------------------------------------
@pytest.mark.parametrize("motion", [None, motions.smoothstep])
def test_camera_z_points_at_the_look_at_point(motion):
    anim = sk.KeyframeAnimation(TIMES, POSITIONS_3D, look_at=TARGETS, motion=motion)
    t = np.linspace(0, 4, 301)
    frames = anim.frame(t)
    view = anim.look_at(t) - anim.position(t)
    unit = view / np.linalg.norm(view, axis=-1, keepdims=True)
    np.testing.assert_allclose(frames[..., 2], unit, atol=1e-12)
    assert np.all(frames[..., 1] @ np.array([0.0, 0.0, 1.0]) > 0)  # up convention: +z
    assert_frames(frames)


def test_camera_with_custom_up_and_2d_camera():
    anim = sk.KeyframeAnimation(TIMES, POSITIONS_3D, look_at=TARGETS, up=[0, 1, 0])
    frames = anim.frame(np.linspace(0, 4, 50))
    assert np.all(frames[..., 1] @ np.array([0.0, 1.0, 0.0]) > 0)
    np.testing.assert_array_equal(anim.up, [0.0, 1.0, 0.0])
    flat = sk.KeyframeAnimation(TIMES, POSITIONS_2D, look_at=TARGETS[:, :2])
    t = np.linspace(0, 4, 50)
    view = flat.look_at(t) - flat.position(t)
    np.testing.assert_allclose(
        flat.frame(t)[..., 0], view / np.linalg.norm(view, axis=-1, keepdims=True), atol=1e-12
    )


def test_the_wrong_way_swings_and_loses_length():
    # a camera flies past a fixed object, looking at it all the time
    times = [0.0, 1.0, 2.0]
    positions = [[-4.0, -1.0, 0.0], [0.0, -1.0, 0.0], [4.0, -1.0, 0.0]]
    target = [[0.0, 0.0, 0.0]] * 3
    anim = sk.KeyframeAnimation(times, positions, look_at=target, interpolation="linear")
    t = np.linspace(0, 2, 201)
    naive = anim.naive_direction(t)
    right = anim.frame(t)[..., 2]
    # at the keys the two agree
    np.testing.assert_allclose(anim.naive_direction(times), anim.key_directions(), atol=1e-15)
    length = np.linalg.norm(naive, axis=-1)
    assert length.min() < 0.9  # loses length between keys
    np.testing.assert_allclose(np.linalg.norm(right, axis=-1), 1.0)
    # and no longer points at the object
    angle = np.arccos(np.clip(np.einsum("ni,ni->n", naive / length[:, None], right), -1, 1))
    assert angle.max() > 0.2
    # the interpolated look-at point never moved
    np.testing.assert_allclose(anim.look_at(t), 0.0, atol=1e-15)
    # the same curve from the module function
    direction = sk.direction_path(times, anim.key_directions(), "linear")
    np.testing.assert_allclose(direction(t), naive)


def test_slerp_frame_hits_keys_and_turns_at_constant_speed():
    anim = sk.KeyframeAnimation(TIMES, POSITIONS_3D, ORIENTATIONS_3D)
    np.testing.assert_allclose(anim.slerp_frame(TIMES), ORIENTATIONS_3D, atol=1e-14)
    t = np.linspace(TIMES[1], TIMES[2], 101)
    frames = anim.slerp_frame(t)
    total = sk.rotation_angle(ORIENTATIONS_3D[1], ORIENTATIONS_3D[2])
    np.testing.assert_allclose(
        sk.rotation_angle(ORIENTATIONS_3D[1], frames), np.linspace(0, 1, 101) * total, atol=1e-12
    )
    flat = sk.KeyframeAnimation(TIMES, POSITIONS_2D, ORIENTATIONS_2D)
    np.testing.assert_allclose(flat.slerp_frame(TIMES), ORIENTATIONS_2D, atol=1e-14)


# -- motion --------------------------------------------------------------------
@pytest.mark.parametrize(
    "motion", [motions.linear, motions.smoothstep, motions.constant_acceleration(0.2, 0.7),
               motions.MotionCurve([0.3, 0.6], [0.1, 0.8])],
)
def test_motion_changes_timing_not_path(motion):
    plain = sk.KeyframeAnimation(TIMES, POSITIONS_3D, ORIENTATIONS_3D)
    timed = sk.KeyframeAnimation(TIMES, POSITIONS_3D, ORIENTATIONS_3D, motion=motion)
    t = np.linspace(0, 4, 201)
    u = timed.parameter(t)
    # same path: every timed pose is a pose of the untimed animation
    np.testing.assert_allclose(timed.position(t), plain.position(u), atol=1e-13)
    np.testing.assert_allclose(timed.frame(t), plain.frame(u), atol=1e-13)
    # same ends, other timing in between
    np.testing.assert_allclose(timed.position([0.0, 4.0]), POSITIONS_3D[[0, -1]], atol=1e-12)
    assert np.abs(u - t).max() > 1e-3
    # the time-distance profile along the arc length (lecture step 3)
    travelled = arc_length(timed.path, TIMES[0], u)
    np.testing.assert_allclose(travelled, motion(t / 4) * timed.length, atol=1e-10)


def test_linear_motion_is_constant_speed():
    anim = sk.KeyframeAnimation(TIMES, POSITIONS_2D, motion=motions.linear)
    t = np.linspace(0, 4, 81)
    steps = arc_length(anim.path, anim.parameter(t[:-1]), anim.parameter(t[1:]))
    np.testing.assert_allclose(steps, anim.length / 80, rtol=1e-9)


def test_a_plain_function_is_accepted_as_motion():
    anim = sk.KeyframeAnimation(TIMES, POSITIONS_2D, motion=lambda s: s**2)
    assert anim.position(2.0) == pytest.approx(
        anim.path(anim.parameter(2.0)), abs=1e-15
    )


def test_kochanek_bartels_parameters_per_key():
    tension = [0.0, 1.0, 0.0, 1.0, 0.0]
    anim = sk.KeyframeAnimation(TIMES, POSITIONS_2D, interpolation="kochanek-bartels",
                                tension=tension)
    velocity = anim.path(TIMES, derivative=1)
    np.testing.assert_allclose(velocity[[1, 3]], 0.0, atol=1e-13)  # T = 1 stops at the key
    assert np.all(np.linalg.norm(velocity[[0, 2, 4]], axis=1) > 0.1)
    np.testing.assert_array_equal(anim.tension, tension)


# -- bad input -------------------------------------------------------------------
BAD = [
    (dict(times=[0, 1, 1, 2, 3]), ValueError, "strictly increasing"),
    (dict(times=[0, 2, 1, 3, 4]), ValueError, "strictly increasing"),
    (dict(times=[0, 1, 2]), ValueError, "5 entries"),
    (dict(positions=POSITIONS_3D[:, :1]), ValueError, "2, 3 coordinates"),
    (dict(positions=np.zeros((5, 4))), ValueError, "2, 3 coordinates"),
    (dict(positions=POSITIONS_3D[:1], times=[0.0]), ValueError, "at least 2"),
    (dict(positions=[[0, 0, np.nan]] * 5), ValueError, "finite"),
    (dict(orientations=ORIENTATIONS_3D[:4]), ValueError, "one matrix per key"),
    (dict(orientations=ORIENTATIONS_3D * 1.1), ValueError, "not a rotation matrix"),
    (dict(orientations=ORIENTATIONS_3D * [1, 1, -1]), ValueError, "det"),
    (dict(orientations=ORIENTATIONS_2D), ValueError, "3x3"),
    (dict(orientations=np.zeros((5, 3))), ValueError, "shape"),
    (dict(look_at=TARGETS[:3]), ValueError, "one point per key"),
    (dict(look_at=TARGETS[:, :2]), ValueError, "coordinates"),
    (dict(look_at=np.r_[TARGETS[:2], POSITIONS_3D[2:3], TARGETS[3:]]), ValueError,
     r"look_at\[2\].*sits on its look-at point"),
    (dict(look_at=POSITIONS_3D + [0, 0, 2]), ValueError, "parallel to up"),
    (dict(look_at=TARGETS, up=[0, 0, 0]), ValueError, "zero vector"),
    (dict(up=[0, 0, 1]), ValueError, "up applies only"),
    (dict(orientations=ORIENTATIONS_3D, look_at=TARGETS), ValueError, "not both"),
    (dict(interpolation="cubic"), ValueError, "must be one of"),
    (dict(interpolation="Catmull-Rom"), ValueError, "must be one of"),
    (dict(interpolation=3), TypeError, "must be one of"),
    (dict(tension=0.5), ValueError, "only to interpolation='kochanek-bartels'"),
    (dict(interpolation="kochanek-bartels", bias=2.0), ValueError, r"\[-1, 1\]"),
    (dict(interpolation="kochanek-bartels", continuity=[0, 0]), ValueError, "one per point"),
    (dict(motion="smoothstep"), TypeError, "motion"),
]


@pytest.mark.parametrize("change, error, message", BAD)
def test_bad_input_is_a_clear_error(change, error, message):
    arguments = dict(times=TIMES, positions=POSITIONS_3D)
    arguments.update(change)
    with pytest.raises(error, match=message):
        sk.KeyframeAnimation(**arguments)


@pytest.mark.parametrize("t", [-0.1, 4.01, [0.0, 5.0], np.nan])
def test_time_outside_the_keys_raises(t):
    anim = sk.KeyframeAnimation(TIMES, POSITIONS_3D, look_at=TARGETS,
                                motion=motions.smoothstep)
    for method in (anim.position, anim.frame, anim.look_at, anim.slerp_frame,
                   anim.naive_direction):
        with pytest.raises(ValueError, match="domain|finite"):
            method(t)


def test_missing_orientation_or_look_at_is_a_clear_error():
    anim = sk.KeyframeAnimation(TIMES, POSITIONS_3D)
    with pytest.raises(ValueError, match="no orientation"):
        anim.frame(1.0)
    with pytest.raises(ValueError, match="no look_at keys"):
        anim.look_at(1.0)
    with pytest.raises(ValueError, match="no orientation"):
        anim.slerp_frame(1.0)
    assert anim.key_frames is None


def test_degenerate_frame_between_keys_names_the_time():
    # half a turn between keys: the linear x point passes through the origin
    flip = sk.rotation_2d(np.array([0.0, np.pi]))
    anim = sk.KeyframeAnimation([0.0, 2.0], [[0.0, 0.0], [0.0, 0.0]], flip,
                                interpolation="linear")
    assert_frames(anim.frame([0.0, 0.5, 2.0]))
    with pytest.raises(ValueError, match=r"degenerate frame at t = 1.*180 degrees"):
        anim.frame(np.linspace(0, 2, 5))
    # a camera flying through its look-at path
    camera = sk.KeyframeAnimation([0.0, 1.0], [[0, 0, 0], [2, 0, 0]],
                                  look_at=[[2, 0, 0], [0, 0, 0]], interpolation="linear")
    with pytest.raises(ValueError, match="sits on its look-at point"):
        camera.frame(0.5)


def test_frame_times_and_repr():
    anim = sk.KeyframeAnimation(TIMES, POSITIONS_2D, ORIENTATIONS_2D, motion=motions.sine)
    np.testing.assert_allclose(anim.frame_times(5), np.linspace(0, 4, 5))
    with pytest.raises(ValueError, match=">= 2"):
        anim.frame_times(1)
    text = repr(anim)
    assert "5 keys in 2-D" in text and "orientations" in text and "motion" in text


# -- key files -----------------------------------------------------------------
def example_animations():
    yield sk.KeyframeAnimation(TIMES, POSITIONS_3D, ORIENTATIONS_3D, interpolation="natural")
    yield sk.KeyframeAnimation(
        TIMES / 3, POSITIONS_3D * np.pi, look_at=TARGETS / 7, up=[0.1, 0.2, 0.9],
        motion=motions.constant_acceleration(0.15, 0.85),
    )
    yield sk.KeyframeAnimation(
        TIMES, POSITIONS_2D, ORIENTATIONS_2D, interpolation="kochanek-bartels",
        tension=[0.1, 0.2, 1 / 3, -0.4, 0.5], continuity=-1 / 3, bias=0.7,
        motion=motions.MotionCurve([0.25, 0.5], [0.1, 0.7]),
    )
    yield sk.KeyframeAnimation(TIMES, POSITIONS_2D, interpolation="b-spline",
                               motion=motions.smoothstep)
    yield sk.KeyframeAnimation(TIMES, POSITIONS_2D, interpolation="linear", motion=motions.sine)
    yield sk.KeyframeAnimation(
        TIMES, POSITIONS_2D,
        motion=motions.MotionCurve([0.3, 0.7], [0.12, 0.88], start_speed=0.0, end_speed=0.1),
    )


def assert_same(a, b):
    for name in ("times", "positions", "orientations", "look_at_keys", "up", "tension",
                 "continuity", "bias"):
        x, y = getattr(a, name), getattr(b, name)
        if x is None:
            assert y is None, name
        else:
            np.testing.assert_array_equal(np.asarray(x), np.asarray(y), err_msg=name)
    assert a.interpolation == b.interpolation
    t = np.linspace(*a.domain, 33)
    np.testing.assert_array_equal(a.position(t), b.position(t))
    if a.key_frames is not None:
        np.testing.assert_array_equal(a.frame(t), b.frame(t))


@pytest.mark.parametrize("index", range(5))
def test_json_round_trip_is_exact(index, tmp_path):
    anim = list(example_animations())[index]
    path = tmp_path / "keys.json"
    sk.save_keys(anim, path)
    again = sk.load_keys(path)
    assert_same(anim, again)
    assert keyfile.dumps(again) == path.read_text().rstrip("\n")
    # through the methods too
    anim.save(tmp_path / "other.json")
    assert_same(anim, sk.KeyframeAnimation.load(tmp_path / "other.json"))


def test_motion_objects_survive_the_round_trip():
    for anim in example_animations():
        again = keyfile.loads(keyfile.dumps(anim))
        if anim.motion is None:
            assert again.motion is None
            continue
        s = np.linspace(0, 1, 17)
        np.testing.assert_array_equal(anim.motion(s), again.motion(s))
        np.testing.assert_array_equal(anim.motion(s, 1), again.motion(s, 1))
        if isinstance(anim.motion, motions.MotionCurve):
            assert (again.motion.start_speed, again.motion.end_speed) == (
                anim.motion.start_speed, anim.motion.end_speed)


@settings(max_examples=30, deadline=None)
@given(
    st.lists(st.floats(-1e6, 1e6, allow_nan=False, allow_infinity=False, width=64),
             min_size=6, max_size=6),
    st.lists(st.floats(1e-6, 1e3), min_size=2, max_size=2),
)
def test_json_round_trip_of_arbitrary_floats(values, steps):
    times = np.cumsum([0.1 * steps[0], steps[0], steps[1]])
    positions = np.array(values).reshape(3, 2)
    anim = sk.KeyframeAnimation(times, positions, interpolation="linear")
    again = keyfile.loads(keyfile.dumps(anim, indent=None))
    np.testing.assert_array_equal(again.times, times)
    np.testing.assert_array_equal(again.positions, positions)


def test_function_motion_cannot_be_saved():
    anim = sk.KeyframeAnimation(TIMES, POSITIONS_2D, motion=lambda s: s)
    with pytest.raises(ValueError, match="cannot save the motion"):
        keyfile.dumps(anim)


def good_file():
    return json.loads(keyfile.dumps(list(example_animations())[1]))


def edited(**changes):
    data = good_file()
    for key, value in changes.items():
        if value is KeyError:
            del data[key]
        else:
            data[key] = value
    return json.dumps(data)


MALFORMED = [
    ("{not json", "not valid JSON"),
    ("[1, 2, 3]", "top level must be a JSON object"),
    ('{"times": [0, 1], "positions": [[0, 0], [1, NaN]]}', "not a finite number|missing"),
    (edited(format="something else"), '"format" must be'),
    (edited(version=99), "not supported"),
    (edited(times=KeyError), "missing field"),
    (edited(colour="red"), "unknown field"),
    (edited(positions="here"), "positions must be a list"),
    (edited(positions=[[0, "a", 0]] * 5), "numbers only"),
    (edited(positions=[[0, True, 0]] * 5), "numbers only"),
    (edited(times=[0, 1, 1, 2, 3]), "strictly increasing"),
    (edited(times=[0, 1, 2]), "5 entries"),
    (edited(interpolation="bezier"), "must be one of"),
    (edited(interpolation=7), "interpolation must be a string"),
    (edited(look_at=[[0, 0, 0]] * 5, positions=[[0, 0, 0]] * 5), "degenerate"),
    (edited(motion={"kind": "warp"}), "motion kind"),
    (edited(motion={"kind": "named", "name": "bounce"}), "motion name"),
    (edited(motion={"kind": "named"}), "exactly the fields"),
    (edited(motion=[1, 2]), "motion must be null"),
    (edited(motion={"kind": "MotionCurve", "times": [0.5], "distances": [2.0]}), r"\[0, 1\]"),
    (edited(motion={"kind": "MotionCurve", "times": [0.5], "distances": [0.5],
                    "start_speed": -1}), "start_speed must be >= 0"),
    (edited(motion={"kind": "MotionCurve", "times": [0.5], "distances": [0.5],
                    "speed": 0}), "exactly the fields"),
    (edited(tension="high"), "numbers only"),
]


@pytest.mark.parametrize("text, message", MALFORMED)
def test_malformed_key_file_is_a_clear_error(text, message, tmp_path):
    path = tmp_path / "bad.json"
    path.write_text(text)
    with pytest.raises(ValueError, match="malformed key file") as caught:
        sk.load_keys(path)
    assert str(path) in str(caught.value)
    assert caught.match(message)


def test_key_file_that_is_not_text(tmp_path):
    path = tmp_path / "binary.json"
    path.write_bytes(b"\xff\xfe\x00\x81")
    with pytest.raises(ValueError, match="malformed key file.*UTF-8"):
        sk.load_keys(path)
    with pytest.raises(TypeError, match="KeyframeAnimation"):
        keyfile.dumps({"times": [0, 1]})
