"""The typed result of a navigation run."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np


@dataclass
class Smoothed:
    """The RTS smoother's solution at the run's IMU samples (same units as NavResult)
    and its 1-sigma of the position (north, east, up) and velocity (E, N, U)."""

    lat: np.ndarray
    lon: np.ndarray
    h: np.ndarray
    v: np.ndarray
    ant_lat: np.ndarray
    ant_lon: np.ndarray
    ant_h: np.ndarray
    sd_pos: np.ndarray  # [N,3] m (north, east, up)
    sd_vel: np.ndarray  # [N,3] m/s (E, N, U)


@dataclass
class NavResult:
    t: np.ndarray  # [N] s
    lat: np.ndarray  # [N] rad (IMU)
    lon: np.ndarray
    h: np.ndarray
    v: np.ndarray  # [N,3] ENU
    rpy: np.ndarray  # [N,3] roll, pitch, azimuth [rad]
    ant_lat: np.ndarray  # antenna position [rad, m]
    ant_lon: np.ndarray
    ant_h: np.ndarray
    in_outage: np.ndarray  # [N] bool
    bias_t: np.ndarray  # [K] times of the history
    gyro_bias: np.ndarray  # [K,3] rad/s
    accel_bias: np.ndarray  # [K,3] m/s^2
    state_sd: np.ndarray  # [K,n] filter 1-sigma of every error state at bias_t
    cov_pv: np.ndarray  # [K,6,6] covariance of the position/velocity errors there
    stats: dict
    outages: list  # [(start, end)] absolute times
    gnss_used: np.ndarray  # [M] bool over the data's GNSS epochs
    imu_w: np.ndarray | None = None  # the IMU channels as fed to the mechanization
    imu_f: np.ndarray | None = None
    mounting_deg: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))  # [K,2]
    # estimated gyro x, y, z and accelerometer x, y, z scale factors [-] (0 when the
    # filter has no scale-factor states)
    scale_factors: np.ndarray = field(default_factory=lambda: np.zeros((0, 6)))  # [K,6]
    smooth_log: list | None = None  # what the smoother needs (NavConfig.smooth)
    # per GNSS update: (t, epoch index, innovation y = h(x-) - z, H P- H'), the
    # prediction before the update (rows: position N, E, U, then the velocity rows)
    gnss_prior: list = field(default_factory=list)
    smoothed: Smoothed | None = None
