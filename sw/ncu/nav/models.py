"""Measurement models of the navigator, each giving (z, H, R) as a `Measurement`: the
innovation y = h(x_computed) - z (the predicted error state is zero in closed loop),
its Jacobian H over the error state, and the noise covariance R.

- `gnss`: antenna position (lever arm) and the receiver's velocity (a mean over its
  epoch window when the data says so; rows whose value is unknown are dropped);
- `nhc`: non-holonomic constraints, zero lateral and vertical velocity of the vehicle
  reference points, with the mounting states when they are estimated;
- `zupt`: zero velocity and zero angular rate (ZARU) at standstill;
- `heading`: the azimuth from the GNSS track (the coarse heading at alignment).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ncu import attitude, earth, kalman
from ncu.imu import DEG
from ncu.mechanization import Strapdown
from ncu.nav.gate import Block

MOUNT = slice(15, 17)  # mounting pitch, azimuth errors [rad] (when estimated)


def scale_factor_columns(
    H: np.ndarray, start: int, w_b: np.ndarray, f_b: np.ndarray | None = None
) -> np.ndarray:
    """H with the scale-factor states' columns (gyro at start..start+2, accelerometer at
    start+3..start+5): the corrected sensor output's error along axis i is
    dw_i + ds_g,i w_i (and df_i + ds_a,i f_i), so each scale-factor column is the
    bias column times the rate (specific force) on that axis."""
    H = H.copy()
    H[:, start : start + 3] = H[:, kalman.GYRO] * np.asarray(w_b, dtype=float)
    if f_b is not None:
        H[:, start + 3 : start + 6] = H[:, kalman.ACCEL] * np.asarray(f_b, dtype=float)
    return H


@dataclass(frozen=True)
class Measurement:
    name: str
    y: np.ndarray  # innovation h(x) - z
    H: np.ndarray  # [m, n]
    R: np.ndarray  # [m, m]
    blocks: tuple[Block, ...] = ()


def _pad(H: np.ndarray, n: int) -> np.ndarray:
    if H.shape[1] == n:
        return H
    out = np.zeros((H.shape[0], n))
    out[:, : H.shape[1]] = H
    return out


def _mounting_states(n: int, mounting: bool | None) -> bool:
    """Whether the mounting pitch and azimuth are states: as stated, else n > 15."""
    return n > kalman.N_STATES if mounting is None else mounting


def _cross(a: Any, b: Any) -> np.ndarray:
    ax, ay, az = (float(x) for x in a)
    bx, by, bz = (float(x) for x in b)
    return np.array([ay * bz - az * by, az * bx - ax * bz, ax * by - ay * bx])


def gnss(
    sd: Strapdown,
    n: int,
    lever: np.ndarray,
    lat: float,
    lon: float,
    h: float,
    v: np.ndarray,
    sd_pos_enu: np.ndarray,
    sd_vel_enu: np.ndarray,
    w_b: np.ndarray,
    dv_window: np.ndarray,
) -> Measurement:
    """GNSS position (north, east, up rows) of the antenna at C_b^l lever from the IMU,
    and the velocity rows that the epoch has (v - dv_window: the INS mean over the
    receiver's window, plus the lever arm's rotation)."""
    c_bl = sd.dcm()
    arm = c_bl @ lever
    la, hh = sd.lat, sd.height
    m, nn = earth.radii(la)
    d_n = (la - lat) * (m + hh) + arm[1]
    d_e = (sd.lon - lon) * (nn + hh) * math.cos(la) + arm[0]
    d_u = hh - h + arm[2]
    sdp = np.asarray(sd_pos_enu)[[1, 0, 2]]
    H = np.zeros((6, n))
    H[0:3, : kalman.N_STATES] = kalman.gnss_position_h(c_bl, lever)
    H[3:6, kalman.VEL] = np.eye(3)
    blocks = [Block("pos", np.arange(3), kalman.POS)]
    vrows = np.isfinite(v)
    if vrows.any():
        v_ant = sd.v - dv_window + c_bl @ _cross(w_b, lever)
        rows = np.r_[np.arange(3), 3 + np.nonzero(vrows)[0]]
        y = np.r_[d_n, d_e, d_u, (v_ant - v)[vrows]]
        R = np.diag(np.r_[sdp, np.asarray(sd_vel_enu)[vrows]] ** 2)
        blocks.append(Block("vel", np.arange(3, len(rows)), kalman.VEL))
        return Measurement("gnss", y, H[rows], R, tuple(blocks))
    return Measurement("gnss", np.array([d_n, d_e, d_u]), H[:3], np.diag(sdp**2), tuple(blocks))


def nhc(
    sd: Strapdown,
    n: int,
    w_b: np.ndarray,
    misalignment: np.ndarray,
    axes: list[int],
    levers: np.ndarray,
    r: np.ndarray,
    mounting: bool | None = None,
) -> Measurement:
    """Non-holonomic constraints: the velocity of the reference point (IMU + lever) of
    each used vehicle axis (0 lateral, 2 vertical) is zero, C_b^v = C(misalignment)ᵀ.
    With n > 15 the mounting pitch and azimuth are states: their columns are the
    derivative of y by the angles (central differences of C_b^v); `mounting` says
    whether they are states (default: n > 15)."""
    c_bl = sd.dcm()
    rows = attitude.dcm_from_euler(*misalignment).T[axes]
    y, H15 = kalman.nhc_measurement(c_bl, sd.v, w_b, rows, levers)
    H = _pad(H15, n)
    if _mounting_states(n, mounting):
        vb = c_bl.T @ sd.v
        u = np.array([vb + _cross(w_b, lv) for lv in levers])
        d = 1e-4
        for j, ang in ((0, 1), (1, 2)):  # states: pitch, azimuth
            mp, mm = np.array(misalignment, float), np.array(misalignment, float)
            mp[ang] += d
            mm[ang] -= d
            dr = (attitude.dcm_from_euler(*mp).T[axes] - attitude.dcm_from_euler(*mm).T[axes]) / (
                2 * d
            )
            H[:, MOUNT.start + j] = np.einsum("ij,ij->i", dr, u)
    return Measurement("nhc", y, H, r)


def zupt(
    sd: Strapdown,
    n: int,
    gyro_bias: np.ndarray,
    w_mean: np.ndarray,
    w_sd: np.ndarray,
    n_window: int,
    zupt_sd: float,
) -> Measurement:
    """Zero velocity (ZUPT) and zero angular rate (ZARU: the corrected gyro window mean
    equals the Earth rate in body axes) at standstill."""
    c_lb = sd.dcm().T
    lat = sd.lat
    w_exp = c_lb @ np.array([0.0, earth.OMEGA_E * math.cos(lat), earth.OMEGA_E * math.sin(lat)])
    wm = np.asarray(w_mean) - gyro_bias
    H = np.zeros((6, n))
    H[0:3, kalman.VEL] = np.eye(3)
    H[3:6, kalman.GYRO] = np.eye(3)
    r_zaru = np.maximum(2.0 * np.asarray(w_sd) / math.sqrt(n_window), 0.01 * DEG) ** 2
    R = np.diag(np.r_[np.full(3, zupt_sd**2), r_zaru])
    return Measurement("zupt", np.r_[sd.v, wm - w_exp], H, R)


def heading(
    sd: Strapdown,
    n: int,
    v_enu: np.ndarray,
    mount_azimuth: float,
    sd_v: float,
    mounting: bool | None = None,
) -> Measurement:
    """The azimuth of the vehicle from the GNSS track: y = (body azimuth + mounting
    azimuth) - track, sd from the velocity noise over the speed (plus 2 deg of side
    slip). eps_U is the azimuth error (Strapdown.correct with eps_U = e turns the
    azimuth by -e)."""
    sp = math.hypot(v_enu[0], v_enu[1])
    track = math.atan2(v_enu[0], v_enu[1])
    _, _, az = attitude.euler_from_quat(sd.q)
    y = float(attitude.wrap_angle(az + mount_azimuth - track))
    H = np.zeros((1, n))
    H[0, 8] = 1.0
    if _mounting_states(n, mounting):
        H[0, MOUNT.start + 1] = 1.0
    return Measurement("heading", np.array([y]), H, np.array([[(sd_v / sp) ** 2 + (2 * DEG) ** 2]]))
