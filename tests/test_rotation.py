"""Frames from points, the camera's look-at frame, quaternions and slerp."""

import warnings

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import splinekit as sk
from splinekit.rotation import DEFAULT_UP

RNG = np.random.default_rng(7)


def random_rotations(count: int) -> np.ndarray:
    q = RNG.normal(size=(count, 4))
    return sk.matrix_from_quaternion(q)


def assert_rotations(frames: np.ndarray, atol: float = 1e-12) -> None:
    dim = frames.shape[-1]
    gram = np.swapaxes(frames, -1, -2) @ frames
    np.testing.assert_allclose(gram, np.broadcast_to(np.eye(dim), gram.shape), atol=atol)
    np.testing.assert_allclose(np.linalg.det(frames), 1.0, atol=atol)


# -- frames from points ----------------------------------------------------
def test_frame_from_points_is_orthonormal_right_handed_and_keeps_z():
    origin = RNG.normal(size=(300, 3))
    a = RNG.normal(size=(300, 3))
    b = RNG.normal(size=(300, 3))
    frames = sk.frame_from_points(origin, origin + a, origin + b)
    assert frames.shape == (300, 3, 3)
    assert_rotations(frames)
    # z is the interpolated z direction, x lies in the plane of a and z on a's side
    np.testing.assert_allclose(frames[..., 2], b / np.linalg.norm(b, axis=1)[:, None], atol=1e-12)
    assert np.all(np.einsum("ni,ni->n", frames[..., 0], a) > 0)
    np.testing.assert_allclose(np.cross(frames[..., 0], frames[..., 1]), frames[..., 2], atol=1e-12)


def test_frame_from_points_reproduces_a_frame_from_its_own_points():
    R = random_rotations(50)
    p = RNG.normal(size=(50, 3))
    np.testing.assert_allclose(sk.frame_from_points(p, p + R[..., 0], p + R[..., 2]), R, atol=1e-12)


def test_frame_from_points_2d():
    origin = RNG.normal(size=(200, 2))
    a = RNG.normal(size=(200, 2))
    frames = sk.frame_from_points(origin, origin + 3 * a)
    assert frames.shape == (200, 2, 2)
    assert_rotations(frames)
    np.testing.assert_allclose(frames[..., 0], a / np.linalg.norm(a, axis=1)[:, None], atol=1e-12)


@pytest.mark.parametrize(
    "origin, x_point, z_point, message",
    [
        ([0, 0, 0], [1, 0, 0], [0, 0, 0], "z point meets the origin"),
        ([1, 1, 1], [1, 1, 3], [1, 1, 2], "parallel"),
        ([1, 1, 1], [1, 1, 1], [1, 1, 2], "parallel|x point"),
        ([0, 0], [0, 0], None, "x point meets the origin"),
    ],
)
def test_degenerate_frames_raise(origin, x_point, z_point, message):
    with pytest.raises(ValueError, match=message):
        sk.frame_from_points(origin, x_point, z_point)


def test_degenerate_frame_error_names_the_time():
    origin = np.zeros((3, 3))
    z = np.array([[0, 0, 1], [0, 0, 1], [0, 0, 1.0]])
    x = np.array([[1, 0, 0], [0, 0, 2], [0, 1, 0.0]])
    with pytest.raises(ValueError, match=r"at t = 0\.5"):
        sk.frame_from_points(origin, x, z, times=[0.0, 0.5, 1.0])


def test_frame_from_points_shape_errors():
    with pytest.raises(ValueError, match="z_point is required"):
        sk.frame_from_points([0, 0, 0], [1, 0, 0])
    with pytest.raises(ValueError, match="omitted in 2-D"):
        sk.frame_from_points([0, 0], [1, 0], [0, 1])
    with pytest.raises(ValueError, match="dimension 2 or 3"):
        sk.frame_from_points([0, 0, 0, 0], [1, 0, 0, 0])
    with pytest.raises(ValueError, match="finite"):
        sk.frame_from_points([0, np.nan, 0], [1, 0, 0], [0, 0, 1])


# -- camera ------------------------------------------------------------------
def test_look_at_frame_convention():
    position = RNG.normal(size=(250, 3))
    target = RNG.normal(size=(250, 3)) * 5
    frames = sk.look_at_frame(position, target)
    assert_rotations(frames)
    view = target - position
    np.testing.assert_allclose(
        frames[..., 2], view / np.linalg.norm(view, axis=1)[:, None], atol=1e-12
    )
    up = np.array(DEFAULT_UP)
    # y is up, tilted only as far as needed: in the plane of up and z, upward
    assert np.all(frames[..., 1] @ up > 0)
    coplanar = np.einsum("ni,ni->n", np.cross(frames[..., 2], up), frames[..., 1])
    np.testing.assert_allclose(coplanar, 0.0, atol=1e-12)
    np.testing.assert_allclose(np.einsum("ni,i->n", frames[..., 0], up), 0.0, atol=1e-12)
    np.testing.assert_allclose(np.cross(frames[..., 1], frames[..., 2]), frames[..., 0], atol=1e-12)


def test_look_at_frame_level_camera_and_custom_up():
    frame = sk.look_at_frame([0, 0, 0], [2, 0, 0])
    np.testing.assert_allclose(frame, [[0, 0, 1], [1, 0, 0], [0, 1, 0]], atol=1e-15)
    frame = sk.look_at_frame([0, 0, 0], [0, 0, 5], up=[0, 1, 0])
    np.testing.assert_allclose(frame[:, 1], [0, 1, 0], atol=1e-15)
    np.testing.assert_allclose(frame[:, 2], [0, 0, 1], atol=1e-15)


def test_look_at_frame_2d():
    frame = sk.look_at_frame([1.0, 1.0], [1.0, 4.0])
    np.testing.assert_allclose(frame, [[0, -1], [1, 0]], atol=1e-15)


@pytest.mark.parametrize(
    "position, target, up, message",
    [
        ([1, 2, 3], [1, 2, 3], None, "sits on its look-at point"),
        ([0, 0, 0], [0, 0, -4], None, "parallel to up"),
        ([0, 0, 0], [1, 0, 0], [3, 0, 0], "parallel to up"),
        ([0, 0, 0], [1, 0, 0], [0, 0, 0], "zero vector"),
        ([0, 0, 0], [1, 0, 0], [0, 1], "3-D vector"),
        ([0, 0], [0, 0], None, "sits on its look-at point"),
        ([0, 0], [1, 0], [0, 0, 1], "omitted in 2-D"),
    ],
)
def test_degenerate_camera_raises(position, target, up, message):
    with pytest.raises(ValueError, match=message):
        sk.look_at_frame(position, target, up)


# -- quaternions -----------------------------------------------------------
def test_quaternion_round_trip_including_half_turns():
    R = random_rotations(200)
    half_turns = sk.axis_angle([1.0, -2.0, 0.5], np.array([np.pi, np.pi - 1e-9, 0.0, 1e-12]))
    R = np.concatenate([R, half_turns, np.eye(3)[None]])
    q = sk.quaternion_from_matrix(R)
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=1e-15)
    assert np.all(q[:, 0] >= 0)
    np.testing.assert_allclose(sk.matrix_from_quaternion(q), R, atol=1e-14)


def test_quaternion_and_its_negative_are_the_same_rotation():
    q = RNG.normal(size=(20, 4))
    np.testing.assert_allclose(sk.matrix_from_quaternion(q), sk.matrix_from_quaternion(-q))
    assert_rotations(sk.matrix_from_quaternion(q))


def test_axis_angle_and_rotation_angle_agree():
    angles = np.linspace(0.0, np.pi, 9)
    R = sk.axis_angle([0.0, 1.0, 1.0], angles)
    np.testing.assert_allclose(sk.rotation_angle(R), angles, atol=1e-14)
    np.testing.assert_allclose(sk.rotation_angle(R[2], R[5]), angles[3], atol=1e-14)
    turn = sk.rotation_2d(np.array([0.5, -2.0]))
    np.testing.assert_allclose(sk.rotation_angle(turn), [0.5, 2.0])


def test_quaternion_from_non_rotation_raises():
    with pytest.raises(ValueError, match="not a rotation"):
        sk.quaternion_from_matrix(2 * np.eye(3))
    with pytest.raises(ValueError, match="3x3"):
        sk.quaternion_from_matrix(np.eye(2))
    with pytest.raises(ValueError, match="not be zero"):
        sk.matrix_from_quaternion([0, 0, 0, 0])


# -- slerp -------------------------------------------------------------------
def test_slerp_has_constant_angular_speed():
    R0, R1 = sk.axis_angle([1.0, 2.0, 3.0], 0.4), sk.axis_angle([-1.0, 0.5, 2.0], 2.5)
    total = sk.rotation_angle(R0, R1)
    t = np.linspace(0.0, 1.0, 201)
    frames = sk.slerp_matrices(R0, R1, t)
    assert_rotations(frames)
    np.testing.assert_allclose(sk.rotation_angle(R0, frames), t * total, atol=1e-12)
    np.testing.assert_allclose(sk.rotation_angle(frames, R1), (1 - t) * total, atol=1e-12)
    # equal steps between neighbours: one axis, constant speed
    steps = sk.rotation_angle(frames[:-1], frames[1:])
    np.testing.assert_allclose(steps, total / 200, atol=1e-12)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.floats(-1, 1), min_size=8, max_size=8), st.floats(0, 1))
def test_slerp_is_unit_and_takes_the_short_arc(values, t):
    q0, q1 = np.array(values[:4]), np.array(values[4:])
    if np.linalg.norm(q0) < 1e-3 or np.linalg.norm(q1) < 1e-3:
        return
    q = sk.slerp(q0, q1, t)
    assert abs(np.linalg.norm(q) - 1) < 1e-14
    R0, R1 = sk.matrix_from_quaternion(q0), sk.matrix_from_quaternion(q1)
    total = sk.rotation_angle(R0, R1)  # <= pi: the shorter way round
    along = sk.rotation_angle(R0, sk.matrix_from_quaternion(q))
    assert along == pytest.approx(t * total, abs=1e-9)
    # -q1 is the same rotation: the same path (unless q0 . q1 = 0: a half turn
    # apart, both ways round are equally short and the choice is arbitrary)
    cosine = np.dot(q0, q1) / np.linalg.norm(q0) / np.linalg.norm(q1)
    if abs(cosine) < 1e-6:
        return
    np.testing.assert_allclose(
        sk.matrix_from_quaternion(sk.slerp(q0, -q1, t)), sk.matrix_from_quaternion(q), atol=1e-12
    )


def test_slerp_ends_and_shortest_arc_sign_flip():
    q0 = sk.quaternion_from_matrix(sk.axis_angle([0, 0, 1.0], 0.3))
    q1 = -sk.quaternion_from_matrix(sk.axis_angle([0, 0, 1.0], 1.3))
    ends = sk.slerp(q0, q1, [0.0, 1.0])
    np.testing.assert_allclose(ends[0], q0, atol=1e-15)
    np.testing.assert_allclose(ends[1], -q1, atol=1e-15)  # flipped to the near side
    middle = sk.matrix_from_quaternion(sk.slerp(q0, q1, 0.5))
    np.testing.assert_allclose(middle, sk.axis_angle([0, 0, 1.0], 0.8), atol=1e-14)


def test_slerp_near_parallel_fallback_is_finite_and_silent():
    q0 = np.array([1.0, 0.0, 0.0, 0.0])
    for gap in (0.0, 1e-300, 1e-12, 1e-8):
        q1 = np.array([1.0, gap, 0.0, 0.0])
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            q = sk.slerp(q0, q1, np.linspace(0, 1, 11))
        assert np.all(np.isfinite(q))
        np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=1e-15)
        np.testing.assert_allclose(q[:, 1], np.linspace(0, 1, 11) * gap, rtol=1e-6, atol=1e-300)


def test_slerp_bad_input():
    q = [1.0, 0.0, 0.0, 0.0]
    with pytest.raises(ValueError, match=r"t must lie in \[0, 1\]"):
        sk.slerp(q, q, 1.5)
    with pytest.raises(ValueError, match="not be zero"):
        sk.slerp(q, [0, 0, 0, 0], 0.5)
    with pytest.raises(ValueError, match=r"\(w, x, y, z\)"):
        sk.slerp(q, [1, 0, 0], 0.5)
