"""Attitude: direction cosine matrix, quaternion and Euler angles (thesis eqs. 2.6–2.12)
and the quaternion attitude update (eq. 2.20).

Frames (docs/design.md §5): body b = (x right, y forward, z up), navigation l = ENU. The
attitude is C_b^l, which maps body vectors into ENU. Euler angles: pitch theta (about
the body x axis, nose up positive), roll phi (about the body y axis, right side down
positive) and azimuth psi (heading of the body y axis, clockwise from north), with

    C_b^l = R_z(-psi) · R_x(theta) · R_y(phi)                              (eq. 2.6)

(R_* active rotations). The quaternion q = (q0, q1, q2, q3), scalar first, Hamilton
product, represents the same rotation: v^l = q ⊗ v^b ⊗ q*. Functions broadcast over
leading axes (last axis: vector/quaternion components, last two: matrix).
"""

from __future__ import annotations

import numpy as np
import numpy.typing as npt
from numpy.typing import NDArray

from ncu.earth import Real


def skew(v: npt.ArrayLike) -> np.ndarray:
    """[v×]: the cross-product matrix, skew(a) @ b == cross(a, b)."""
    v = np.asarray(v)
    if v.ndim == 1:  # the common single-vector case, without stack
        x, y, z = v
        return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]], dtype=v.dtype)
    z = np.zeros_like(v[..., 0])
    return np.stack(
        [
            np.stack([z, -v[..., 2], v[..., 1]], -1),
            np.stack([v[..., 2], z, -v[..., 0]], -1),
            np.stack([-v[..., 1], v[..., 0], z], -1),
        ],
        -2,
    )


def dcm_from_euler(roll: Real, pitch: Real, azimuth: Real) -> NDArray[np.float64]:
    """C_b^l from roll phi, pitch theta, azimuth psi [rad] (eq. 2.6)."""
    sr, cr = np.sin(roll), np.cos(roll)
    sp, cp = np.sin(pitch), np.cos(pitch)
    sy, cy = np.sin(-azimuth), np.cos(-azimuth)  # yaw = -azimuth (counter-clockwise)
    return np.stack(
        [
            np.stack([cy * cr - sy * sp * sr, -sy * cp, cy * sr + sy * sp * cr], -1),
            np.stack([sy * cr + cy * sp * sr, cy * cp, sy * sr - cy * sp * cr], -1),
            np.stack([-cp * sr, sp, cp * cr], -1),
        ],
        -2,
    )


def euler_from_dcm(
    c: npt.ArrayLike,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """(roll, pitch, azimuth) [rad] of C_b^l (eq. 2.7); azimuth in (-pi, pi]."""
    c = np.asarray(c)
    pitch = np.arcsin(np.clip(c[..., 2, 1], -1.0, 1.0))
    roll = np.arctan2(-c[..., 2, 0], c[..., 2, 2])
    azimuth = np.arctan2(c[..., 0, 1], c[..., 1, 1])
    return roll, pitch, azimuth


def dcm_from_quat(q: npt.ArrayLike) -> NDArray[np.float64]:
    """C_b^l from the unit quaternion q (eq. 2.11)."""
    q = np.asarray(q)
    if q.ndim == 1:
        a, b, c, d = (float(x) for x in q)
        return np.array(
            [
                [a * a + b * b - c * c - d * d, 2 * (b * c - a * d), 2 * (b * d + a * c)],
                [2 * (b * c + a * d), a * a - b * b + c * c - d * d, 2 * (c * d - a * b)],
                [2 * (b * d - a * c), 2 * (c * d + a * b), a * a - b * b - c * c + d * d],
            ]
        )
    av, bv, cv, dv = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.stack(
        [
            np.stack(
                [
                    av * av + bv * bv - cv * cv - dv * dv,
                    2 * (bv * cv - av * dv),
                    2 * (bv * dv + av * cv),
                ],
                -1,
            ),
            np.stack(
                [
                    2 * (bv * cv + av * dv),
                    av * av - bv * bv + cv * cv - dv * dv,
                    2 * (cv * dv - av * bv),
                ],
                -1,
            ),
            np.stack(
                [
                    2 * (bv * dv - av * cv),
                    2 * (cv * dv + av * bv),
                    av * av - bv * bv - cv * cv + dv * dv,
                ],
                -1,
            ),
        ],
        -2,
    )


def quat_from_dcm(c: npt.ArrayLike) -> NDArray[np.float64]:
    """Unit quaternion (q0 >= 0) of a rotation matrix (eq. 2.12), Shepperd's method:
    the largest of the four diagonal combinations is the pivot, so it is accurate for
    every attitude."""
    c = np.asarray(c, dtype=float)
    shape = c.shape[:-2]
    c = c.reshape(-1, 3, 3)
    tr = np.trace(c, axis1=1, axis2=2)
    cand = np.stack([tr, c[:, 0, 0], c[:, 1, 1], c[:, 2, 2]], -1)
    k = np.argmax(cand, axis=1)
    q = np.empty((len(c), 4))
    for i, m in enumerate(c):
        if k[i] == 0:
            s = 2.0 * np.sqrt(1.0 + tr[i])
            q[i] = [
                0.25 * s,
                (m[2, 1] - m[1, 2]) / s,
                (m[0, 2] - m[2, 0]) / s,
                (m[1, 0] - m[0, 1]) / s,
            ]
        elif k[i] == 1:
            s = 2.0 * np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
            q[i] = [
                (m[2, 1] - m[1, 2]) / s,
                0.25 * s,
                (m[0, 1] + m[1, 0]) / s,
                (m[0, 2] + m[2, 0]) / s,
            ]
        elif k[i] == 2:
            s = 2.0 * np.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
            q[i] = [
                (m[0, 2] - m[2, 0]) / s,
                (m[0, 1] + m[1, 0]) / s,
                0.25 * s,
                (m[1, 2] + m[2, 1]) / s,
            ]
        else:
            s = 2.0 * np.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
            q[i] = [
                (m[1, 0] - m[0, 1]) / s,
                (m[0, 2] + m[2, 0]) / s,
                (m[1, 2] + m[2, 1]) / s,
                0.25 * s,
            ]
    q *= np.where(q[:, :1] < 0, -1.0, 1.0)
    return q.reshape(*shape, 4)


def quat_from_euler(roll: Real, pitch: Real, azimuth: Real) -> NDArray[np.float64]:
    """Quaternion of C_b^l = R_z(-psi) R_x(theta) R_y(phi) (eq. 2.10)."""
    return quat_mul(
        quat_mul(
            quat_from_rotvec(
                np.stack([np.zeros_like(azimuth), np.zeros_like(azimuth), -np.asarray(azimuth)], -1)
            ),
            quat_from_rotvec(
                np.stack([np.asarray(pitch), np.zeros_like(pitch), np.zeros_like(pitch)], -1)
            ),
        ),
        quat_from_rotvec(
            np.stack([np.zeros_like(roll), np.asarray(roll), np.zeros_like(roll)], -1)
        ),
    )


def euler_from_quat(
    q: npt.ArrayLike,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    return euler_from_dcm(dcm_from_quat(q))


def quat_mul(p: npt.ArrayLike, q: npt.ArrayLike) -> NDArray[np.float64]:
    """Hamilton product p ⊗ q."""
    p, q = np.asarray(p), np.asarray(q)
    a1, b1, c1, d1 = p[..., 0], p[..., 1], p[..., 2], p[..., 3]
    a2, b2, c2, d2 = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    return np.stack(
        [
            a1 * a2 - b1 * b2 - c1 * c2 - d1 * d2,
            a1 * b2 + b1 * a2 + c1 * d2 - d1 * c2,
            a1 * c2 - b1 * d2 + c1 * a2 + d1 * b2,
            a1 * d2 + b1 * c2 - c1 * b2 + d1 * a2,
        ],
        -1,
    )


def quat_conj(q: npt.ArrayLike) -> np.ndarray:
    q = np.asarray(q)
    return q * np.array([1.0, -1.0, -1.0, -1.0], dtype=q.dtype)


def quat_from_rotvec(theta: npt.ArrayLike) -> NDArray[np.float64]:
    """Quaternion of the rotation by |theta| about theta/|theta| (exact)."""
    theta = np.asarray(theta, dtype=float)
    ang = np.linalg.norm(theta, axis=-1, keepdims=True)
    half = 0.5 * ang
    # sin(x/2)/x with its series near 0
    k = np.where(ang > 1e-8, np.sin(half) / np.where(ang > 1e-8, ang, 1.0), 0.5 - ang * ang / 48.0)
    return np.concatenate([np.cos(half), k * theta], -1)


def rotvec_from_quat(q: npt.ArrayLike) -> NDArray[np.float64]:
    """Rotation vector of a unit quaternion (angle in [0, pi])."""
    q = np.asarray(q, dtype=float)
    q = q * np.where(q[..., :1] < 0, -1.0, 1.0)
    s = np.linalg.norm(q[..., 1:], axis=-1, keepdims=True)
    ang = 2.0 * np.arctan2(s, q[..., :1])
    k = np.where(s > 1e-12, ang / np.where(s > 1e-12, s, 1.0), 2.0)
    return k * q[..., 1:]


def dcm_from_rotvec(theta: npt.ArrayLike) -> NDArray[np.float64]:
    return dcm_from_quat(quat_from_rotvec(theta))


def quat_update(q: npt.ArrayLike, dtheta_lb: npt.ArrayLike) -> NDArray[np.float64]:
    """Attitude update over one step (eq. 2.20): q_b^l(k+1) = q_b^l(k) ⊗ q(dtheta),
    dtheta = omega_lb^b dt the body rotation relative to the navigation frame, with
    omega_lb^b = omega_ib^b - C_l^b (omega_ie^l + omega_el^l). Renormalised."""
    q = quat_mul(q, quat_from_rotvec(dtheta_lb))
    return q / np.linalg.norm(q, axis=-1, keepdims=True)


def orthonormalize(c: npt.ArrayLike) -> NDArray[np.float64]:
    """Nearest rotation matrix (polar decomposition by SVD)."""
    u, _, vt = np.linalg.svd(np.asarray(c, dtype=float))
    return u @ vt


def wrap_angle(a: npt.ArrayLike) -> NDArray[np.float64]:
    """Angle wrapped to (-pi, pi]."""
    return -((-np.asarray(a) + np.pi) % (2.0 * np.pi) - np.pi)
