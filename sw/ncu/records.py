"""The records every navigation data set is read into (`ncu.data`, `ncu.formats`):
IMU samples, GNSS epochs, truth, the installation (`Mounting`) and the `Dataset`, and
`DataError`, the error bad input raises (it names the file and the line)."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ncu import attitude
from ncu.imu import ImuProfile

# GNSS fix quality (RTKLIB Q): 1 fixed, 2 float, 4 DGPS, 5 single; 0 unknown
Q_FIX, Q_FLOAT, Q_DGPS, Q_SINGLE = 1, 2, 4, 5


class DataError(Exception):
    """Bad input data; the message names the file (and line)."""

    def __init__(self, path: Path | str, message: str, line: int | None = None) -> None:
        where = f"{path}:{line}" if line is not None else f"{path}"
        super().__init__(f"{where}: {message}")
        self.path, self.line = Path(path), line


@dataclass(frozen=True)
class ImuData:
    t: np.ndarray  # [N] s
    w: np.ndarray  # [N,3] rad/s, body frame
    f: np.ndarray  # [N,3] m/s^2, body frame

    def __len__(self) -> int:
        return len(self.t)


@dataclass(frozen=True)
class GnssData:
    t: np.ndarray  # [M] s
    lat: np.ndarray  # [M] rad
    lon: np.ndarray  # [M] rad
    h: np.ndarray  # [M] m (ellipsoidal)
    v: np.ndarray  # [M,3] ENU m/s, NaN where the receiver gave none
    sd_pos: np.ndarray  # [M,3] E, N, U 1-sigma [m], NaN where unknown
    sd_vel: np.ndarray  # [M,3] [m/s], NaN where unknown
    quality: np.ndarray  # [M] int, Q_* (0 unknown)

    def __len__(self) -> int:
        return len(self.t)

    def select(self, mask: np.ndarray) -> GnssData:
        return GnssData(
            *(
                getattr(self, k)[mask]
                for k in ("t", "lat", "lon", "h", "v", "sd_pos", "sd_vel", "quality")
            )
        )


@dataclass(frozen=True)
class Truth:
    t: np.ndarray
    lat: np.ndarray  # rad
    lon: np.ndarray  # rad
    h: np.ndarray
    v: np.ndarray  # [N,3] ENU
    rpy: np.ndarray  # [N,3] roll, pitch, azimuth [rad]


@dataclass(frozen=True)
class Mounting:
    """Installation of the IMU in the vehicle (body frame = IMU axes after the fixed
    axis permutation the reader applies; x right, y forward, z up).

    lever_gnss: IMU -> GNSS antenna [m] in the body frame. lever_nhc: IMU -> the
    vehicle point whose lateral velocity is zero (on the rear axle) [m];
    lever_nhc_vertical: IMU -> the point whose vertical velocity is zero (the body's
    pitch centre; None: lever_nhc).
    misalignment: (roll, pitch, azimuth) [rad] of the vehicle frame relative to the
    body frame, C_b^v = C(misalignment)ᵀ, for the non-holonomic constraints."""

    lever_gnss: tuple[float, float, float] = (0.0, 0.0, 0.0)
    lever_nhc: tuple[float, float, float] = (0.0, 0.0, 0.0)
    lever_nhc_vertical: tuple[float, float, float] | None = None
    misalignment: tuple[float, float, float] = (0.0, 0.0, 0.0)

    def c_bv(self) -> np.ndarray:
        """C_b^v: body-frame vectors into the vehicle frame."""
        return attitude.dcm_from_euler(*self.misalignment).T


@dataclass(frozen=True)
class Dataset:
    """A data set as the navigator reads it. `profile`: the IMU error profile for the
    filter's Q (an ncu.imu.PROFILES name or a profile, e.g. from `ncu allan`); `source`
    says where the settings came from ("nav.toml", "defaults", ...), `defaults` lists
    the settings that were not given and took their (conservative) default."""

    name: str
    imu: ImuData
    gnss: GnssData
    truth: Truth | None = None
    mounting: Mounting = field(default_factory=Mounting)
    profile: str | ImuProfile = "mems-generic"
    # the receiver's velocity is the mean over this many seconds before the epoch (a
    # Doppler or carrier-phase rate over the epoch interval); 0: instantaneous
    gnss_vel_window: float = 0.0
    notes: dict = field(default_factory=dict)
    source: str = "program"
    defaults: tuple[str, ...] = ()
    # online estimation of the mounting pitch and azimuth (filter states) and the prior
    # 1-sigma of the given values [rad]
    estimate_mounting: bool = True
    mounting_sd: tuple[float, float] = (0.0873, 0.0873)
    # gyro and accelerometer scale-factor states in the filter (nav.toml
    # filter.scale_factors), and the factor on the profile's white-noise densities in
    # the filter's Q (filter.process_noise_scale)
    scale_factors: bool = False
    process_noise_scale: float = 1.0
