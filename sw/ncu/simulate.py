"""Trajectory and sensor simulator: a land-vehicle truth trajectory (straight runs,
turns, stops, hills) and the IMU and GNSS measurements it produces, with the errors of
an `ncu.imu.ImuProfile` and GNSS noise; built-in scenarios such as `kingston` (the
thesis setting: 75 Hz IMU, Kingston, Ontario, 10 s aided then a 20 s outage, heading
north).

The vehicle moves along its body y axis (no side slip, no vertical slip: the
non-holonomic constraints hold exactly), level in roll, pitched by the road grade. The
truth is integrated on a fine grid (`oversample` x the IMU rate); the ideal IMU
sample k is the mean rate and specific force over (t_{k-1}, t_k], the quantities the
mechanization integrates, computed from the exact kinematics:

    omega_ib^b = omega_lb^b + C_l^b (omega_ie^l + omega_el^l)
    f^b        = C_l^b (dv^l/dt + (2 omega_ie^l + omega_el^l) × v^l - g^l)
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ncu import attitude, earth
from ncu.data import Dataset, GnssData, ImuData, Mounting, Truth
from ncu.imu import DEG, MEMS, TACTICAL, ImuProfile, add_errors


@dataclass(frozen=True)
class Segment:
    """duration [s] with a constant along-track acceleration [m/s^2], turn rate
    (azimuth rate, clockwise positive) [rad/s] and road grade reached at its end [rad]."""

    duration: float
    accel: float = 0.0
    turn_rate: float = 0.0
    grade: float = 0.0


@dataclass(frozen=True)
class GnssNoise:
    sd_horizontal: float = 1.0  # [m]
    sd_vertical: float = 2.0  # [m]
    sd_velocity: float = 0.05  # [m/s]
    rate: float = 1.0  # [Hz]


@dataclass(frozen=True)
class Trajectory:
    t: np.ndarray
    lat: np.ndarray
    lon: np.ndarray
    h: np.ndarray
    v: np.ndarray  # ENU
    rpy: np.ndarray  # roll, pitch, azimuth


def _smooth(x: np.ndarray, n: int) -> np.ndarray:
    """Moving average over n samples (edges held), to round the corners of the
    piecewise-constant commands so the vehicle's jerk stays finite."""
    if n <= 1:
        return x
    pad = np.r_[np.full(n, x[0]), x, np.full(n, x[-1])]
    k = np.ones(n) / n
    return np.convolve(pad, k, mode="same")[n:-n]


def _commands(segments: list[Segment], t: np.ndarray, grade0: float) -> Any:
    accel = np.zeros_like(t)
    rate = np.zeros_like(t)
    grade = np.full_like(t, grade0)
    t0, g0 = 0.0, grade0
    for i, s in enumerate(segments):
        last = i == len(segments) - 1  # the final instant belongs to the last one
        m = (t >= t0) & ((t <= t0 + s.duration) if last else (t < t0 + s.duration))
        accel[m] = s.accel
        rate[m] = s.turn_rate
        grade[m] = g0 + (s.grade - g0) * (t[m] - t0) / s.duration
        t0, g0 = t0 + s.duration, s.grade
    grade[t >= t0] = g0
    return accel, rate, grade


def trajectory(
    segments: list[Segment],
    *,
    lat0: float,
    lon0: float,
    h0: float,
    speed0: float,
    azimuth0: float,
    rate: float,
    oversample: int = 8,
    smooth_s: float = 0.5,
    grade0: float = 0.0,
) -> Any:
    """Integrate the truth on the fine grid; returns (fine-grid Trajectory, and the
    kinematic arrays needed by `ideal_imu`: azimuth rate, pitch rate, dv/dt)."""
    dur = sum(s.duration for s in segments)
    fs = rate * oversample
    n = int(round(dur * fs)) + 1
    t = np.arange(n) / fs
    accel, turn, grade = _commands(segments, t, grade0)
    ns = max(1, int(round(smooth_s * fs)))
    accel, turn, grade = _smooth(accel, ns), _smooth(turn, ns), _smooth(grade, ns)
    dt = 1.0 / fs
    speed = speed0 + np.r_[0.0, np.cumsum(0.5 * (accel[1:] + accel[:-1]) * dt)]
    if np.any(speed < -1e-9):
        raise ValueError("the segments make the speed negative")
    speed = np.maximum(speed, 0.0)
    az = azimuth0 + np.r_[0.0, np.cumsum(0.5 * (turn[1:] + turn[:-1]) * dt)]
    pitch = grade
    pitch_rate = np.gradient(pitch, dt)
    cp, sp, ca, sa = np.cos(pitch), np.sin(pitch), np.cos(az), np.sin(az)
    v = speed[:, None] * np.column_stack([sa * cp, ca * cp, sp])
    dv = accel[:, None] * np.column_stack([sa * cp, ca * cp, sp]) + speed[:, None] * (
        turn[:, None] * np.column_stack([ca * cp, -sa * cp, 0 * sp])
        + pitch_rate[:, None] * np.column_stack([-sa * sp, -ca * sp, cp])
    )
    # curvilinear position by the trapezoid on the fine grid
    lat = np.empty(n)
    lon = np.empty(n)
    h = h0 + np.r_[0.0, np.cumsum(0.5 * (v[1:, 2] + v[:-1, 2]) * dt)]
    lat[0], lon[0] = lat0, lon0
    for k in range(1, n):
        m, nn = earth.radii(lat[k - 1])
        hm = 0.5 * (h[k] + h[k - 1])
        lat[k] = lat[k - 1] + 0.5 * (v[k, 1] + v[k - 1, 1]) * dt / (m + hm)
        lon[k] = lon[k - 1] + 0.5 * (v[k, 0] + v[k - 1, 0]) * dt / (
            (nn + hm) * np.cos(0.5 * (lat[k] + lat[k - 1]))
        )
    rpy = np.column_stack([np.zeros(n), pitch, az])
    return Trajectory(t, lat, lon, h, v, rpy), (turn, pitch_rate, dv)


def ideal_imu(traj: Trajectory, kin: Any, oversample: int) -> Any:
    """Error-free IMU samples (mean over each sample interval) at the coarse rate."""
    turn, pitch_rate, dv = kin
    pitch, az = traj.rpy[:, 1], traj.rpy[:, 2]
    c_bl = attitude.dcm_from_euler(traj.rpy[:, 0], pitch, az)
    c_lb = np.swapaxes(c_bl, -1, -2)
    yaw_rate = -turn  # counter-clockwise about up
    w_lb = np.column_stack([pitch_rate, yaw_rate * np.sin(pitch), yaw_rate * np.cos(pitch)])
    sl, cl = np.sin(traj.lat), np.cos(traj.lat)
    m, n = earth.radii(traj.lat)
    w_ie = earth.OMEGA_E * np.column_stack([np.zeros_like(sl), cl, sl])
    v = traj.v
    w_el = np.column_stack(
        [-v[:, 1] / (m + traj.h), v[:, 0] / (n + traj.h), v[:, 0] * np.tan(traj.lat) / (n + traj.h)]
    )
    w_ib = w_lb + np.einsum("kij,kj->ki", c_lb, w_ie + w_el)
    g = np.column_stack([np.zeros_like(sl), np.zeros_like(sl), -earth.gravity(traj.lat, traj.h)])
    f_l = dv + np.cross(2.0 * w_ie + w_el, v) - g
    f_b = np.einsum("kij,kj->ki", c_lb, f_l)

    # mean over (t_{k-1}, t_k]: trapezoid of the fine samples in each interval
    def mean(x: Any) -> Any:
        seg = x[1:].reshape(-1, oversample, 3)
        prev = np.concatenate([x[:-1:oversample][: len(seg), None], seg[:, :-1]], axis=1)
        return (0.5 * (seg + prev)).mean(axis=1)

    return mean(w_ib), mean(f_b)


def simulate(
    segments: list[Segment],
    *,
    name: str,
    lat0: float,
    lon0: float,
    h0: float,
    speed0: float,
    azimuth0: float,
    imu_rate: float,
    profile: ImuProfile,
    gnss: GnssNoise,
    seed: int,
    oversample: int = 8,
    lever_gnss: Any = (0.0, 0.0, 0.0),
    misalignment: Any = (0.0, 0.0, 0.0),
    mounting_known: bool = False,
    scale_errors: tuple[Any, Any] | None = None,
) -> Dataset:
    """A complete simulated data set (IMU with errors, noisy GNSS, truth at the IMU
    rate). The GNSS antenna sits at `lever_gnss` (body frame) from the IMU. The IMU is
    mounted with `misalignment` (roll, pitch, azimuth [rad] of the vehicle frame in the
    IMU's axes, as `Mounting.misalignment`): its samples are the vehicle's rotated by
    C(misalignment). The data set states it only with `mounting_known` (else zero, to
    be estimated online; the truth is in notes["misalignment_deg"]). `scale_errors`:
    (gyro, accelerometer) scale-factor errors per axis instead of random ones (the
    values are in notes["gyro_scale"], notes["accel_scale"])."""
    rng = np.random.default_rng(seed)
    traj, kin = trajectory(
        segments,
        lat0=lat0,
        lon0=lon0,
        h0=h0,
        speed0=speed0,
        azimuth0=azimuth0,
        rate=imu_rate,
        oversample=oversample,
    )
    w, f = ideal_imu(traj, kin, oversample)
    c_vb = attitude.dcm_from_euler(*misalignment)  # vehicle -> IMU axes
    w, f = w @ c_vb.T, f @ c_vb.T
    coarse = slice(oversample, None, oversample)
    t_imu = traj.t[coarse]
    w_m, f_m, errs = add_errors(w, f, imu_rate, profile, rng, scale_errors)
    truth = Truth(
        traj.t[::oversample],
        traj.lat[::oversample],
        traj.lon[::oversample],
        traj.h[::oversample],
        traj.v[::oversample],
        traj.rpy[::oversample],
    )
    # GNSS at its rate, from t = 0, antenna position
    step = int(round(imu_rate * oversample / gnss.rate))
    k = np.arange(0, len(traj.t), step)
    c_vl = attitude.dcm_from_euler(*traj.rpy[k].T)
    arm = c_vl @ (c_vb.T @ np.asarray(lever_gnss, dtype=float))
    m, n = earth.radii(traj.lat[k])
    e_n = rng.normal(0.0, 1.0, (len(k), 3)) * [
        gnss.sd_horizontal,
        gnss.sd_horizontal,
        gnss.sd_vertical,
    ]
    lat = traj.lat[k] + (arm[:, 1] + e_n[:, 1]) / (m + traj.h[k])
    lon = traj.lon[k] + (arm[:, 0] + e_n[:, 0]) / ((n + traj.h[k]) * np.cos(traj.lat[k]))
    h = traj.h[k] + arm[:, 2] + e_n[:, 2]
    vel = traj.v[k] + rng.normal(0.0, gnss.sd_velocity, (len(k), 3))
    sd_pos = np.tile([gnss.sd_horizontal, gnss.sd_horizontal, gnss.sd_vertical], (len(k), 1))
    sd_vel = np.full((len(k), 3), gnss.sd_velocity)
    g = GnssData(traj.t[k], lat, lon, h, vel, sd_pos, sd_vel, np.zeros(len(k), dtype=int))
    notes = {
        "seed": seed,
        "profile": profile.name,
        "gyro_bias_deg_h": (errs.gyro_bias / (DEG / 3600)).tolist(),
        "accel_bias_mg": (errs.accel_bias / 9.80665e-3).tolist(),
        "misalignment_deg": np.degrees(misalignment).tolist(),
        "gyro_scale": errs.gyro_scale.tolist(),
        "accel_scale": errs.accel_scale.tolist(),
    }
    mis = (
        (float(misalignment[0]), float(misalignment[1]), float(misalignment[2]))
        if mounting_known
        else (0.0, 0.0, 0.0)
    )
    return Dataset(
        name,
        ImuData(t_imu, w_m, f_m),
        g,
        truth,
        Mounting(lever_gnss=tuple(lever_gnss), misalignment=mis),
        profile.name,
        notes=notes,
        source="simulation",
        estimate_mounting=not mounting_known,
    )


# -- scenarios --------------------------------------------------------------------------

KINGSTON = (44.2312 * DEG, -76.4860 * DEG, 93.0)  # Kingston, Ontario


def kingston_segments() -> list[Segment]:
    """North at 15 m/s for 10 s of aided navigation, then in the 20 s outage: a gentle
    right-hand bend, a 3 % climb and braking to 10 m/s, then 10 s aided again."""
    return [
        Segment(12.0),
        Segment(6.0, turn_rate=4.0 * DEG, grade=1.7 * DEG),
        Segment(6.0, accel=-0.8, grade=1.7 * DEG),
        Segment(4.0, turn_rate=-4.0 * DEG, grade=0.0),
        Segment(12.0),
    ]


def kingston(profile: ImuProfile = TACTICAL, seed: int = 2008) -> Dataset:
    lat, lon, h = KINGSTON
    return simulate(
        kingston_segments(),
        name=f"kingston ({profile.name})",
        lat0=lat,
        lon0=lon,
        h0=h,
        speed0=15.0,
        azimuth0=0.0,
        imu_rate=75.0,
        profile=profile,
        gnss=GnssNoise(),
        seed=seed,
        mounting_known=True,
    )


SCENARIOS = {
    "kingston": lambda: kingston(TACTICAL),
    "kingston-mems": lambda: kingston(MEMS),
}
# the outages each scenario is meant to be run with (start after the first GNSS epoch,
# length), used when the command line gives none
SCENARIO_OUTAGES = {"kingston": [(10.0, 20.0)], "kingston-mems": [(10.0, 20.0)]}
