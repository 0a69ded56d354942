"""15-state closed-loop error-state Kalman filter (thesis §2.5, eqs. 2.29–2.45).

State (docs/design.md §5, eq. 2.29/2.36), errors = computed minus true:

    x = [dphi dlambda dh | dvE dvN dvU | dtheta dphi dpsi | dwx dwy dwz | dfx dfy dfz]

- position errors kept in metres: north = (M+h) dphi, east = (N+h) cos(phi) dlambda,
  up = dh. In radians the latitude error is ~1e-7 and its variance ~1e-14: with metres
  every state is of order one in its own unit, which keeps float32 (the embedded
  target) well conditioned;
- velocity errors in ENU [m/s];
- attitude errors (pitch, roll, azimuth) as the misalignment vector eps = (eps_E,
  eps_N, eps_U) of the computed frame, C_computed = (I - [eps×]) C_true: at level
  attitude and north heading these are the thesis' dtheta, dphi and -dpsi;
- gyro drifts and accelerometer biases: the error of the corrected sensor output in
  body axes [rad/s], [m/s^2], first-order Gauss-Markov processes (eq. 2.35).

Error dynamics (eqs. 2.30–2.35), dx/dt = F x + G w:

    d(pos)/dt = dv                                 (north <- dvN, east <- dvE)
    d(dv)/dt  = f^l × eps + C_b^l df - (2 w_ie + w_el) × dv + (0, 0, 2g/R dh)
    d(eps)/dt = -w_il × eps + d(w_il)(dv, dphi) - C_b^l dw
    d(dw)/dt  = -dw / tau_g + w_g,    d(df)/dt = -df / tau_a + w_a

Transition Phi = I + F dt (+ (F dt)^2 / 2 over longer steps), discrete process noise
by the trapezoid rule. Updates (eqs. 2.40–2.45) with the innovation covariance
S = H P Hᵀ + R inverted by the Gauss-Jordan function that models the `matinv6x6` core
(`ncu.linalg.gauss_jordan_inv`), and the Joseph form of the covariance update, which
keeps P symmetric positive definite in float32. After each update the estimate is fed
back into the navigation state and the sensor corrections and reset to zero (closed
loop), so the prediction of x is always zero and only P is propagated.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import Any

import numpy as np

from ncu import earth

N_STATES = 15
POS = slice(0, 3)  # north, east, up [m]
VEL = slice(3, 6)  # E, N, U [m/s]
ATT = slice(6, 9)  # eps E, N, U [rad]
GYRO = slice(9, 12)  # gyro drift x, y, z [rad/s]
ACCEL = slice(12, 15)  # accelerometer bias x, y, z [m/s^2]
STATE_NAMES = (
    "dN",
    "dE",
    "dU",
    "dvE",
    "dvN",
    "dvU",
    "epsE",
    "epsN",
    "epsU",
    "dwx",
    "dwy",
    "dwz",
    "dfx",
    "dfy",
    "dfz",
)

# position rows are ordered (north, east, up); ENU vectors map to them with this
NEU_FROM_ENU = np.array([[0.0, 1.0, 0.0], [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])

Inverse = Callable[[np.ndarray], np.ndarray]


def system_matrix(
    lat: float,
    h: float,
    v_enu: Any,
    c_bl: Any,
    f_enu: Any,
    tau_gyro: Any,
    tau_accel: Any,
    out: np.ndarray | None = None,
) -> np.ndarray:
    """F (15x15) of the error dynamics at the current navigation state (eqs. 2.30–2.35).

    c_bl: C_b^l; f_enu: specific force in ENU [m/s^2]; tau_*: Gauss-Markov correlation
    times [s] (scalars or 3-vectors). `out`, if given, is filled in place (it must be
    zero outside the blocks written here, e.g. a previous result)."""
    sl, cl = math.sin(lat), math.cos(lat)
    w = 1.0 - earth.E2 * sl * sl
    n = earth.A / math.sqrt(w)
    m = n * (1.0 - earth.E2) / w
    rmh, rnh = m + h, n + h
    ve, vn, vu = (float(x) for x in v_enu)
    tl = sl / cl
    we = earth.OMEGA_E
    # omega_ie and omega_el in ENU
    ie_n, ie_u = we * cl, we * sl
    el_e, el_n, el_u = -vn / rmh, ve / rnh, ve * tl / rnh
    F = np.zeros((N_STATES, N_STATES)) if out is None else out
    # position (north, east, up) from velocity (E, N, U)
    F[0, 4] = 1.0
    F[1, 3] = 1.0
    F[2, 5] = 1.0
    # velocity: -[(2 w_ie + w_el)×], [f×], C_b^l, and the gravity gradient on dh
    _set_skew(F, 3, 3, el_e, 2.0 * ie_n + el_n, 2.0 * ie_u + el_u, -1.0)
    _set_skew(F, 3, 6, float(f_enu[0]), float(f_enu[1]), float(f_enu[2]), 1.0)
    F[VEL, ACCEL] = c_bl
    F[5, 2] = 2.0 * float(earth.gravity(lat, h)) / math.sqrt(rmh * rnh)
    # attitude: -[w_il×], d(w_el) from dvN, dvE, d(w_ie) from the latitude error, -C_b^l
    _set_skew(F, 6, 6, el_e, ie_n + el_n, ie_u + el_u, -1.0)
    F[6, 4] = -1.0 / rmh
    F[7, 3] = 1.0 / rnh
    F[8, 3] = tl / rnh
    F[7, 0] = -we * sl / rmh
    F[8, 0] = we * cl / rmh
    F[ATT, GYRO] = -np.asarray(c_bl)
    # sensor errors, first-order Gauss-Markov
    tg = (tau_gyro,) * 3 if np.isscalar(tau_gyro) else tuple(tau_gyro)
    ta = (tau_accel,) * 3 if np.isscalar(tau_accel) else tuple(tau_accel)
    for i in range(3):
        F[9 + i, 9 + i] = -1.0 / tg[i]
        F[12 + i, 12 + i] = -1.0 / ta[i]
    return F


def _set_skew(F: np.ndarray, r: int, c: int, x: float, y: float, z: float, k: float) -> None:
    """F[r:r+3, c:c+3] = k [(x, y, z)×]."""
    F[r, c], F[r, c + 1], F[r, c + 2] = 0.0, -k * z, k * y
    F[r + 1, c], F[r + 1, c + 1], F[r + 1, c + 2] = k * z, 0.0, -k * x
    F[r + 2, c], F[r + 2, c + 1], F[r + 2, c + 2] = -k * y, k * x, 0.0


def gnss_position_h(c_bl: np.ndarray, lever: np.ndarray) -> np.ndarray:
    """Rows of H (3x15) for the antenna position p + C_b^l l (north, east, up rows): the
    position errors directly, and C_computed l = C l + [(C l)×] eps for the attitude."""
    H = np.zeros((3, N_STATES))
    H[:, POS] = np.eye(3)
    H[:, ATT] = NEU_FROM_ENU @ _skew(c_bl @ lever)
    return H


def nhc_measurement(
    c_bl: np.ndarray, v_enu: np.ndarray, w_b: np.ndarray, rows: np.ndarray, levers: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Non-holonomic pseudo-measurement: predicted y and H for zero velocity of the
    vehicle point l_r along the vehicle axis c_r (rows of C_b^v), one row each:
    y_r = c_r (C_l^b v + omega × l_r), H_v = c_r C_l^b, H_eps = -c_r C_l^b [v×],
    H_dw = -c_r [l_r×] (C_computed^T = C^T (I + [eps×]))."""
    c_lb = c_bl.T
    vb = c_lb @ v_enu
    wx, wy, wz = (float(a) for a in w_b)
    y = np.array(
        [
            r
            @ (
                vb
                + np.array(
                    [wy * lv[2] - wz * lv[1], wz * lv[0] - wx * lv[2], wx * lv[1] - wy * lv[0]]
                )
            )
            for r, lv in zip(rows, levers, strict=True)
        ]
    )
    rc = rows @ c_lb
    H = np.zeros((len(rows), N_STATES))
    H[:, VEL] = rc
    H[:, ATT] = -rc @ _skew(v_enu)
    H[:, GYRO] = np.array([-r @ _skew(lv) for r, lv in zip(rows, levers, strict=True)])
    return y, H


def _skew(v: Any) -> np.ndarray:
    x, y, z = (float(a) for a in v)
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def transition(F: np.ndarray, dt: float, *, order: int = 2) -> np.ndarray:
    """Phi = I + F dt (eq. 2.37), plus (F dt)^2/2 with order=2."""
    fdt = F * dt
    phi = np.eye(len(F), dtype=F.dtype) + fdt
    if order >= 2:
        phi += 0.5 * (fdt @ fdt)
    return phi


def noise_density(
    gyro_arw: Any,
    accel_vrw: Any,
    gyro_bias_sd: Any,
    gyro_tau: Any,
    accel_bias_sd: Any,
    accel_tau: Any,
) -> np.ndarray:
    """Diagonal of the continuous process noise spectral density Q_c (15): white
    accelerometer noise drives the velocity errors (VRW^2), white gyro noise the
    attitude errors (ARW^2), the Gauss-Markov drivers 2 sigma^2 / tau the sensor error
    states; nothing drives the position errors directly."""
    q = np.zeros(N_STATES)
    q[VEL] = np.broadcast_to(accel_vrw, 3) ** 2
    q[ATT] = np.broadcast_to(gyro_arw, 3) ** 2
    q[GYRO] = 2.0 * np.broadcast_to(gyro_bias_sd, 3) ** 2 / np.broadcast_to(gyro_tau, 3)
    q[ACCEL] = 2.0 * np.broadcast_to(accel_bias_sd, 3) ** 2 / np.broadcast_to(accel_tau, 3)
    return q


def discrete_noise(phi: np.ndarray, qc: Any, dt: float) -> np.ndarray:
    """Q_k = 1/2 (Phi Q_c Phiᵀ + Q_c) dt (trapezoid rule); qc is Q_c or its diagonal."""
    qc = np.asarray(qc)
    qc = (np.diag(qc) if qc.ndim == 1 else qc).astype(phi.dtype)
    return 0.5 * (phi @ qc @ phi.T + qc) * dt


def predict(P: np.ndarray, phi: np.ndarray, qd: np.ndarray) -> np.ndarray:
    """P <- Phi P Phiᵀ + Q (eq. 2.39), symmetrised."""
    P = phi @ P @ phi.T + qd
    return 0.5 * (P + P.T)


def innovation_covariance(P: np.ndarray, H: np.ndarray, R: np.ndarray) -> np.ndarray:
    """S = H P Hᵀ + R."""
    S = H @ P @ H.T + R
    return 0.5 * (S + S.T)


def update(
    P: np.ndarray,
    y: np.ndarray,
    H: np.ndarray,
    R: np.ndarray,
    inv: Inverse,
    S_inv: np.ndarray | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Measurement update with the innovation y = h(x_computed) - z (the predicted
    error state is zero in closed loop): K = P Hᵀ S⁻¹ (eq. 2.41, S⁻¹ from `inv`),
    dx = K y (eq. 2.42), Joseph form P = (I - K H) P (I - K H)ᵀ + K R Kᵀ (eq. 2.43).
    Returns (dx, P). `S_inv` may be passed when the caller already inverted S (gate)."""
    if S_inv is None:
        S_inv = inv(innovation_covariance(P, H, R))
    PHt = P @ H.T
    K = PHt @ S_inv
    dx = K @ y
    ikh = np.eye(len(P), dtype=P.dtype) - K @ H
    P = ikh @ P @ ikh.T + K @ R @ K.T
    return dx, 0.5 * (P + P.T)


def mahalanobis2(y: np.ndarray, S_inv: np.ndarray) -> float:
    """Normalised innovation squared yᵀ S⁻¹ y (chi-square with len(y) degrees of
    freedom when the filter is consistent)."""
    return float(y @ S_inv @ y)
