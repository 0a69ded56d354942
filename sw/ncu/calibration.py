"""Checks and estimates of the installation against the data itself: IMU axes (gravity
on the up axis at standstill, forward and lateral accelerations, yaw-rate sign), the
IMU time offset, the GNSS velocity's time reference, the IMU-to-vehicle misalignment
and the non-holonomic reference points, and the consistency of the filter's GNSS
innovations. `ncu nav-check --data DIR` prints them.

These are installation calibrations: they use the GNSS of the whole drive at its full
rate (as a one-time calibration would), never the forced outages' results.
"""

from __future__ import annotations

from dataclasses import replace
from typing import Any

import numpy as np

from ncu import attitude, earth
from ncu.data import Dataset


def _gnss_enu_velocity(ds: Dataset) -> tuple[np.ndarray, np.ndarray]:
    """(t, ENU velocity) of the GNSS antenna from central differences of the positions
    (instantaneous at the epochs, unlike a receiver velocity averaged over its epoch)."""
    g = ds.gnss
    enu = earth.enu_offset(g.lat, g.lon, g.h, g.lat[0], g.lon[0], g.h[0])
    return g.t, np.gradient(enu, g.t, axis=0)


def standstill_segments(ds: Dataset, min_length: float = 3.0, speed: float = 0.05) -> Any:
    """[(t0, t1)] where the GNSS speed stays below `speed` for at least min_length s."""
    g = ds.gnss
    still = np.hypot(g.v[:, 0], g.v[:, 1]) < speed
    out, start = [], None
    for i, s in enumerate(still):
        if s and start is None:
            start = i
        if start is not None and (not s or i == len(still) - 1):
            end = i if not s else i
            if g.t[end] - g.t[start] >= min_length:
                out.append((float(g.t[start]), float(g.t[end])))
            start = None
    return out


def imu_axes(ds: Dataset) -> dict:
    """Checks of the body axes (x right, y forward, z up) on the data:

    - gravity: mean specific force over the GNSS standstills, its direction (angle from
      the body z axis) and magnitude relative to normal gravity;
    - forward: correlation of f_y with the GNSS along-track acceleration;
    - lateral: correlation of f_x with the centripetal acceleration (speed x course
      rate, positive in right turns);
    - yaw: correlation of -w_z (clockwise rate) with the GNSS course rate."""
    imu = ds.imu
    out: dict = {"standstills": []}
    g_loc = float(earth.gravity(np.mean(ds.gnss.lat), np.mean(ds.gnss.h)))
    for a, b in standstill_segments(ds):
        m = (imu.t > a + 0.5) & (imu.t < b - 0.5)
        if m.sum() < 50:
            continue
        fm = imu.f[m].mean(axis=0)
        out["standstills"].append(
            {
                "start_s": a - float(ds.gnss.t[0]),
                "length_s": b - a,
                "f_mean": fm.tolist(),
                "tilt_from_z_deg": float(np.degrees(np.arccos(fm[2] / np.linalg.norm(fm)))),
                "norm_over_g": float(np.linalg.norm(fm) / g_loc),
            }
        )
    t, v = _gnss_enu_velocity(ds)
    sp = np.hypot(v[:, 0], v[:, 1])
    course = np.unwrap(np.arctan2(v[:, 0], v[:, 1]))
    rate = np.gradient(course, t)
    along = np.gradient(sp, t)
    k = np.ones(25) / 25.0
    fy = np.interp(t, imu.t, np.convolve(imu.f[:, 1], k, "same"))
    fx = np.interp(t, imu.t, np.convolve(imu.f[:, 0], k, "same"))
    wz = np.interp(t, imu.t, np.convolve(imu.w[:, 2], k, "same"))
    mv = sp > 2.0
    out["forward_corr"] = float(np.corrcoef(fy[mv], along[mv])[0, 1])
    out["lateral_corr"] = float(np.corrcoef(fx[mv], (sp * rate)[mv])[0, 1])
    out["yaw_corr"] = float(np.corrcoef(-wz[mv], rate[mv])[0, 1])
    return out


def _best_lag(t_ref: Any, ref: Any, t_sig: Any, sig: Any, lags: Any) -> tuple[float, float]:
    """Lag (added to t_sig) maximising the correlation of sig with ref, parabolic
    refinement; returns (lag, correlation)."""
    cl = []
    for lag in lags:
        s = np.interp(t_ref, t_sig + lag, sig)
        cl.append(np.corrcoef(s - s.mean(), ref - ref.mean())[0, 1])
    c = np.array(cl)
    i = int(np.argmax(c))
    if 0 < i < len(c) - 1:
        den = c[i - 1] - 2 * c[i] + c[i + 1]
        d = 0.5 * (c[i - 1] - c[i + 1]) / den if den != 0 else 0.0
        return float(lags[i] + d * (lags[1] - lags[0])), float(c[i])
    return float(lags[i]), float(c[i])


def imu_time_offset(ds: Dataset, smooth: int = 25) -> dict:
    """Residual IMU time offset: the lag that best aligns the clockwise yaw rate -w_z
    (smoothed over `smooth` samples) with the GNSS course rate from position
    differences (speed > 2 m/s), for the whole drive and its two halves. 0 when the
    data set's IMU times are right; a positive lag means the IMU stamps are early."""
    t, v = _gnss_enu_velocity(ds)
    sp = np.hypot(v[:, 0], v[:, 1])
    rate = np.gradient(np.unwrap(np.arctan2(v[:, 0], v[:, 1])), t)
    wz = -np.convolve(ds.imu.w[:, 2], np.ones(smooth) / smooth, "same")
    mv = sp > 2.0
    lags = np.arange(-0.3, 0.3001, 0.005)
    mid = 0.5 * (t[0] + t[-1])
    res = {}
    for name, m in (("all", mv), ("first_half", mv & (t < mid)), ("second_half", mv & (t >= mid))):
        lag, c = _best_lag(t[m], rate[m], ds.imu.t, wz, lags)
        res[name] = {"lag_s": lag, "corr": c}
    return res


def gnss_velocity_delay(ds: Dataset) -> float:
    """Delay [s] of the receiver's velocity against the derivative of its positions
    (least-squares shift): 0 for an instantaneous velocity, W/2 for a mean over the W
    seconds before each epoch."""
    t, vd = _gnss_enu_velocity(ds)
    v = ds.gnss.v
    m = (np.hypot(v[:, 0], v[:, 1]) > 1.0) & np.all(np.isfinite(v), axis=1)
    m[:5] = m[-5:] = False
    best, err = 0.0, np.inf
    for lag in np.arange(-0.3, 0.3001, 0.0025):
        vs = np.column_stack([np.interp(t, t - lag, v[:, i]) for i in range(2)])
        e = float(np.mean((vs[m] - vd[m, :2]) ** 2))
        if e < err:
            best, err = float(lag), e
    return best


def mounting(ds: Dataset, gnss_rate: float | None = None) -> dict:
    """IMU-to-vehicle misalignment and the NHC reference points from an aided run
    without the constraints (GNSS at `gnss_rate`, default the data's full rate, no
    outages): the velocity in body axes, smoothed over 0.5 s at speed > 3 m/s, fitted as

        v_x = tan(azimuth) v_y + a w_z + b w_y      (lateral)
        v_z = tan(pitch) v_y + c w_x                (vertical)

    (a rigid body: v_IMU = v_point + omega × (IMU - point)). Returns the Mounting's
    misalignment angles (pitch, azimuth of the vehicle's forward axis in body axes) and
    the levers IMU -> point: lateral point (0, a, -b), vertical point (0, -c, -b)."""
    from ncu import navigate

    # the sensors' process noise as the profile states it (scale 1, not the data's
    # filter.process_noise_scale): `ncu tune` chooses that scale after this estimate,
    # on the data set it returns, so the estimate must not depend on the choice
    cfg = navigate.NavConfig(constraints=False, process_noise_scale=1.0)
    res = navigate.run(ds, cfg, [], gnss_rate=gnss_rate)
    c_bl = attitude.dcm_from_euler(*res.rpy.T)
    vb = np.einsum("kji,kj->ki", c_bl, res.v)
    k0 = int(np.searchsorted(ds.imu.t, res.t[0]))
    w = ds.imu.w[k0 : k0 + len(res.t)]
    bg = np.column_stack([np.interp(res.t, res.bias_t, res.gyro_bias[:, i]) for i in range(3)])
    w = w - bg
    n = max(1, int(round(0.5 * res.stats["imu_rate_hz"])))

    def sm(x: Any) -> Any:
        return np.convolve(x, np.ones(n) / n, "same")

    vx, vy, vz = sm(vb[:, 0]), sm(vb[:, 1]), sm(vb[:, 2])
    wx, wy, wz = sm(w[:, 0]), sm(w[:, 1]), sm(w[:, 2])
    m = np.hypot(res.v[:, 0], res.v[:, 1]) > 3.0
    mid = 0.5 * (res.t[0] + res.t[-1])
    out = {}
    for name, mm in (
        ("all", m),
        ("first_half", m & (res.t < mid)),
        ("second_half", m & (res.t >= mid)),
    ):
        a = np.column_stack([vy[mm], wz[mm], wy[mm]])
        s_lat, *_ = np.linalg.lstsq(a, vx[mm], rcond=None)
        b = np.column_stack([vy[mm], wx[mm]])
        s_v, *_ = np.linalg.lstsq(b, vz[mm], rcond=None)
        out[name] = {
            "azimuth_deg": float(np.degrees(np.arctan(s_lat[0]))),
            "pitch_deg": float(np.degrees(np.arctan(s_v[0]))),
            "lever_nhc_m": [0.0, float(s_lat[1]), float(-s_lat[2])],
            "lever_nhc_vertical_m": [0.0, float(-s_v[1]), float(-s_lat[2])],
            "lateral_residual_mps": float(np.std(vx[mm] - a @ s_lat)),
            "vertical_residual_mps": float(np.std(vz[mm] - b @ s_v)),
        }
    return out


def innovation_consistency(
    ds: Dataset, gnss_rate: float | None = 1.0, skip: float = 40.0, **cfg_kw: Any
) -> dict:
    """Normalised innovation squared (NIS) of the GNSS updates of an ungated run without
    outages (its mean is the number of measurements, 6, for a consistent filter) and
    the innovation rms, after the first `skip` seconds."""
    from ncu import navigate

    cfg = replace(navigate.NavConfig(), gate=False, **cfg_kw)
    res = navigate.run(ds, cfg, [], gnss_rate=gnss_rate)
    log = [e for e in res.stats["nis_log"] if e[0] >= res.t[0] + skip and e[2] == 6]
    nis = np.array([e[1] for e in log])
    y = np.array([e[3] for e in log])
    return {
        "epochs": len(nis),
        "mean_nis": float(nis.mean()),
        "pos_innovation_rms_m": float(np.sqrt(np.mean(y[:, :2] ** 2))),
        "vel_innovation_rms_mps": float(np.sqrt(np.mean(y[:, 3:5] ** 2))),
    }
