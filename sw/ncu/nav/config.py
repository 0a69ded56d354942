"""Settings of a navigation run: `NavConfig` (filter, constraints, gate, GNSS options)
and `Denoise` (wavelet de-noising of the IMU before mechanization)."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ncu.imu import DEG, ImuProfile
from ncu.records import Q_DGPS, Q_FIX, Q_FLOAT, Q_SINGLE

# thesis' per-channel de-noising levels (docs/design.md §4.2): wx, wy, wz, fx, fy, fz
THESIS_LEVELS = {"wx": 3, "wy": 3, "wz": 5, "fx": 5, "fy": 5, "fz": 3}
CHANNELS = ("wx", "wy", "wz", "fx", "fy", "fz")

# S -> S^-1 in a given precision (the matinv6x6 core or its model)
InverseFn = Callable[..., np.ndarray]
# (gyro [N,3], accel [N,3], Denoise) -> de-noised (gyro, accel) (the dwt core or its model)
DenoiseFn = Callable[[np.ndarray, np.ndarray, "Denoise"], tuple[np.ndarray, np.ndarray]]


@dataclass(frozen=True)
class Denoise:
    """Wavelet de-noising of the IMU channels before mechanization (ncu.wavelet):
    levels per channel (0 = channel untouched), soft/hard threshold, float reference
    or the bit-true fixed-point model of the dwt_db5_pipeline core (16-bit samples on
    the full scales below)."""

    levels: dict = field(default_factory=lambda: dict(THESIS_LEVELS))
    mode: str = "soft"
    model: str = "float"
    window: int = 75
    gyro_full_scale: float = 250 * DEG  # [rad/s]
    accel_full_scale: float = 4 * 9.80665  # [m/s^2]


@dataclass(frozen=True)
class NavConfig:
    """Every setting of the filter. The data set's own settings (mounting, profile,
    velocity window, whether to estimate the mounting) come from its nav.toml
    (`ncu.data.load`); `profile` and `estimate_mounting` here override them."""

    precision: str = "float64"  # or "float32" (the embedded target)
    constraints: bool = True  # NHC + ZUPT/ZARU (additions to the thesis)
    gate: bool = True  # GNSS innovation chi-square gate
    gate_prob: float = 0.999  # de-weight above this quantile
    reject_prob: float = 1 - 1e-7  # reject above this quantile
    max_rejections: int = 3  # consecutive rejections before a reset ...
    max_rejection_time: float = 15.0  # ... if corroborated, else after this long [s]
    cov_period: float = 0.1  # covariance propagation interval [s]
    nhc_period: float = 0.2  # [s]
    nhc_sd: tuple = (0.1, 0.1)  # lateral, vertical [m/s]; None: axis not used
    nhc_min_speed: float = 1.0  # [m/s]
    zupt_period: float = 0.5  # [s], also the static window
    zupt_sd: float = 0.01  # [m/s]
    zupt_max_speed: float = 0.3  # GNSS speed (INS: 3x) must be below this [m/s]
    static_gyro: float = 1.0 * DEG  # |window mean of corrected gyro| below [rad/s]
    static_accel_sd: float = 0.2  # window sd of each accelerometer below [m/s^2]
    static_force: float = 0.2  # smoothed horizontal specific force below [m/s^2]
    static_force_tau: float = 0.3  # its smoothing time constant [s]
    gnss_sd_scale: tuple = (1.0, 1.0)  # the receiver's sds times this (pos, vel)
    gnss_sd_floor: tuple = (0.03, 0.03)  # position [m], velocity [m/s]
    gnss_sd_default: tuple = (2.0, 0.2)  # when the data gives none
    quality_gain: dict = field(
        default_factory=lambda: {Q_FIX: 1.0, Q_FLOAT: 3.0, Q_DGPS: 3.0, Q_SINGLE: 10.0, 0: 1.0}
    )
    align_speed: float = 0.7  # GNSS speed to take the heading from [m/s]
    init_att_sd: tuple = (2 * DEG, 2 * DEG, 10 * DEG)
    static_align_time: float = 10.0  # coarse levelling over at most this [s]
    profile: str | ImuProfile | None = None  # PROFILES key or profile (default: the data's)
    # online estimation of the mounting pitch and azimuth (two more filter states);
    # None: as the data set says (nav.toml mounting.estimate, default on)
    estimate_mounting: bool | None = None
    mounting_noise: float = 0.001 * DEG  # random walk of the mounting states [rad/√s]
    # gyro and accelerometer scale-factor states (a 21-state filter, as KF-GINS, plus
    # the mounting states); None: as the data set says (nav.toml filter.scale_factors)
    scale_factors: bool | None = None
    # the sds of the sensors' process noise in the filter's Q (white, vibration,
    # Gauss-Markov drives) times this;
    # None: as the data set says (nav.toml filter.process_noise_scale, default 1)
    process_noise_scale: float | None = None
    history_period: float = 1.0  # biases / covariance recorded every [s]
    smooth: bool = False  # record what the RTS smoother needs
    denoise: Denoise | None = None
