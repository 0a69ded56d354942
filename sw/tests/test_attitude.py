"""DCM / quaternion / Euler conversions and the quaternion update."""

import numpy as np
import pytest

from ncu import attitude as at


def _random_euler(rng, n):
    return (rng.uniform(-np.pi, np.pi, n), rng.uniform(-1.5, 1.5, n), rng.uniform(-np.pi, np.pi, n))


def test_euler_dcm_quaternion_round_trips():
    rng = np.random.default_rng(1)
    r, p, y = _random_euler(rng, 200)
    c = at.dcm_from_euler(r, p, y)
    assert np.max(np.abs(c @ np.swapaxes(c, -1, -2) - np.eye(3))) < 1e-12
    assert np.allclose(np.linalg.det(c), 1.0)
    r2, p2, y2 = at.euler_from_dcm(c)
    assert np.max(np.abs(at.wrap_angle(r2 - r))) < 1e-9
    assert np.max(np.abs(p2 - p)) < 1e-9
    assert np.max(np.abs(at.wrap_angle(y2 - y))) < 1e-9
    q = at.quat_from_euler(r, p, y)
    assert np.max(np.abs(at.dcm_from_quat(q) - c)) < 1e-12
    q2 = at.quat_from_dcm(c)
    assert np.max(np.abs(np.abs(np.sum(q2 * q, axis=-1)) - 1.0)) < 1e-12  # same rotation
    assert np.max(np.abs(at.dcm_from_quat(q2) - c)) < 1e-12
    # one attitude at a time (the fast paths) gives the same
    assert np.allclose(at.dcm_from_quat(q[7]), c[7], atol=1e-15)
    a, b = np.array([1.0, 2.0, 3.0]), np.array([4.0, 5.0, 6.0])
    assert np.allclose(at.skew(a) @ b, np.cross(a, b))


def test_euler_convention_body_y_is_forward_azimuth_clockwise():
    c = at.dcm_from_euler(0.0, 0.0, np.radians(90.0))  # heading east
    assert c @ [0, 1, 0] == pytest.approx([1, 0, 0], abs=1e-12)
    c = at.dcm_from_euler(0.0, np.radians(10.0), 0.0)  # nose up
    assert (c @ [0, 1, 0])[2] == pytest.approx(np.sin(np.radians(10)))
    c = at.dcm_from_euler(np.radians(10.0), 0.0, 0.0)  # right side down
    assert (c @ [1, 0, 0])[2] == pytest.approx(-np.sin(np.radians(10)))


def test_rotation_vector_and_quaternion_update():
    rng = np.random.default_rng(2)
    th = rng.normal(0, 1, (50, 3))
    th *= (rng.uniform(0, 3.0, 50) / np.linalg.norm(th, axis=1))[:, None]  # angles < pi
    assert np.allclose(at.rotvec_from_quat(at.quat_from_rotvec(th)), th, atol=1e-12)
    assert np.allclose(at.dcm_from_rotvec(th[3]) @ th[3], th[3])  # the axis stays
    # constant body rate: n steps of the update equal one rotation by the total angle
    w = np.array([0.1, -0.2, 0.3])
    q = at.quat_from_euler(0.1, 0.2, 0.3)
    q1 = q.copy()
    for _ in range(1000):
        q1 = at.quat_update(q1, w * 0.001)
    expect = at.quat_mul(q, at.quat_from_rotvec(w))
    assert np.abs(np.dot(q1, expect)) == pytest.approx(1.0, abs=1e-12)
