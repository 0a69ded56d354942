"""Inertial sensor models: error profiles (tactical grade, MEMS, a conservative generic MEMS),
unit conversion and bias / scale-factor correction before mechanization (thesis §2.2,
§3.4.1), and the error generator used by the simulator.

Sensor error model per axis (what the simulator adds and the filter estimates):

    measured = (1 + s) · true + b0 + b_gm(t) + w(t)

s scale-factor error, b0 turn-on bias (constant over a run), b_gm a first-order
Gauss-Markov drift with standard deviation sigma and correlation time tau, w white
noise of density ARW (gyro, rad/√s) or VRW (accelerometer, m/s/√s). The Kalman filter
models b0 + b_gm as one Gauss-Markov state per axis (its initial variance is b0's).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

G0 = 9.80665  # standard gravity [m/s^2]
DEG = np.pi / 180.0
DEG_PER_HOUR = DEG / 3600.0  # [rad/s]
DEG_PER_SQRT_HOUR = DEG / 60.0  # ARW [rad/√s]
MPS_PER_SQRT_HOUR = 1.0 / 60.0  # VRW [m/s/√s]
MICRO_G = 1e-6 * G0  # [m/s^2]
MICRO_G_PER_SQRT_HZ = 1e-6 * G0  # VRW [m/s/√s]
DEG_PER_S_PER_SQRT_HZ = DEG  # ARW [rad/√s]
PPM = 1e-6


@dataclass(frozen=True)
class ImuProfile:
    """Error profile of an IMU (SI units)."""

    name: str
    gyro_arw: float  # white noise density [rad/√s]
    accel_vrw: float  # white noise density [m/s/√s]
    gyro_bias: float  # turn-on bias, 1 sigma [rad/s]
    accel_bias: float  # turn-on bias, 1 sigma [m/s^2]
    gyro_gm_sd: float  # in-run Gauss-Markov drift sigma [rad/s]
    gyro_gm_tau: float  # its correlation time [s]
    accel_gm_sd: float  # [m/s^2]
    accel_gm_tau: float  # [s]
    gyro_scale: float = 0.0  # scale-factor error, 1 sigma [-]
    accel_scale: float = 0.0  # [-]
    # filter only: extra white noise per unit of the measured sample-to-sample spread
    # (trailing window sd) of the gyro / accelerometer samples. Vibration a sensor
    # aliases into its output band integrates like white noise; a factor k adds
    # (k sd)^2 dt to the noise density.
    gyro_vibration: float = 0.0
    accel_vibration: float = 0.0


# Tactical grade, the class of the thesis' TG6000 (figures typical of tactical-grade
# ring-laser / fibre-optic units: ~1 deg/h gyro bias, ~1 mg accelerometer bias).
TACTICAL = ImuProfile(
    name="tactical",
    gyro_arw=0.1 * DEG_PER_SQRT_HOUR,
    accel_vrw=0.05 * MPS_PER_SQRT_HOUR,
    gyro_bias=1.0 * DEG_PER_HOUR,
    accel_bias=1000 * MICRO_G,
    gyro_gm_sd=0.5 * DEG_PER_HOUR,
    gyro_gm_tau=3600.0,
    accel_gm_sd=100 * MICRO_G,
    accel_gm_tau=3600.0,
    gyro_scale=150 * PPM,
    accel_scale=300 * PPM,
)

# Automotive / consumer MEMS after a factory calibration (tens of deg/h, a few mg).
MEMS = ImuProfile(
    name="mems",
    gyro_arw=0.3 * DEG_PER_SQRT_HOUR,
    accel_vrw=0.1 * MPS_PER_SQRT_HOUR,
    gyro_bias=50 * DEG_PER_HOUR,
    accel_bias=5000 * MICRO_G,
    gyro_gm_sd=10 * DEG_PER_HOUR,
    gyro_gm_tau=300.0,
    accel_gm_sd=500 * MICRO_G,
    accel_gm_tau=300.0,
    gyro_scale=1000 * PPM,
    accel_scale=1000 * PPM,
)

# The default for data that states no profile: a conservative consumer / automotive
# MEMS unit in a car (datasheet-class densities raised for an uncalibrated part, turn-on
# biases of half a degree per second and 50 mg, and the measured sample-to-sample
# spread of every sensor treated as white noise: vibration aliased into the output
# band integrates like white noise, factor 1). Conservative: a filter with it trusts
# the IMU less than a measured profile would (`ncu allan` derives one from a standstill).
GENERIC_MEMS = ImuProfile(
    name="mems-generic",
    gyro_arw=0.01 * DEG_PER_S_PER_SQRT_HZ,
    accel_vrw=300 * MICRO_G_PER_SQRT_HZ,
    gyro_bias=0.5 * DEG,
    accel_bias=50000 * MICRO_G,
    gyro_gm_sd=0.01 * DEG,
    gyro_gm_tau=300.0,
    accel_gm_sd=2000 * MICRO_G,
    accel_gm_tau=300.0,
    gyro_scale=0.01,
    accel_scale=0.01,
    gyro_vibration=1.0,
    accel_vibration=1.0,
)

PROFILES = {p.name: p for p in (TACTICAL, MEMS, GENERIC_MEMS)}


def profile_from_dict(values: dict) -> ImuProfile:
    """An ImuProfile from a settings table (SI units; `name` and the eight noise and
    bias figures required, scale factors and vibration factors optional)."""
    fields = set(ImuProfile.__dataclass_fields__)
    unknown = set(values) - fields
    if unknown:
        raise ValueError(f"unknown profile keys {', '.join(sorted(unknown))}")
    v = {k: float(x) for k, x in values.items() if k != "name"}
    required = (
        "gyro_arw",
        "accel_vrw",
        "gyro_bias",
        "accel_bias",
        "gyro_gm_sd",
        "gyro_gm_tau",
        "accel_gm_sd",
        "accel_gm_tau",
    )
    missing = [k for k in required if k not in v]
    if missing:
        raise ValueError(f"missing profile keys {', '.join(missing)}")
    prof = ImuProfile(
        name=str(values.get("name", "custom")),
        gyro_arw=v["gyro_arw"],
        accel_vrw=v["accel_vrw"],
        gyro_bias=v["gyro_bias"],
        accel_bias=v["accel_bias"],
        gyro_gm_sd=v["gyro_gm_sd"],
        gyro_gm_tau=v["gyro_gm_tau"],
        accel_gm_sd=v["accel_gm_sd"],
        accel_gm_tau=v["accel_gm_tau"],
        gyro_scale=v.get("gyro_scale", 0.0),
        accel_scale=v.get("accel_scale", 0.0),
        gyro_vibration=v.get("gyro_vibration", 0.0),
        accel_vibration=v.get("accel_vibration", 0.0),
    )
    for k in fields - {"name"}:
        x = getattr(prof, k)
        if not (x >= 0.0 and np.isfinite(x)):
            raise ValueError(f"{k} = {x}: must be finite and >= 0")
    for k in ("gyro_gm_tau", "accel_gm_tau"):
        if getattr(prof, k) <= 0.0:
            raise ValueError(f"{k} must be > 0")
    return prof


def to_si(
    gyro: Any, accel: Any, *, gyro_unit: str = "rad/s", accel_unit: str = "m/s^2"
) -> tuple[np.ndarray, np.ndarray]:
    """Unit conversion before mechanization: gyro in rad/s or deg/s, accelerometer in
    m/s^2 or g (standard gravity) -> (rad/s, m/s^2)."""
    gk = {"rad/s": 1.0, "deg/s": DEG}[gyro_unit]
    ak = {"m/s^2": 1.0, "g": G0}[accel_unit]
    return np.asarray(gyro, dtype=float) * gk, np.asarray(accel, dtype=float) * ak


def correct(
    gyro: Any,
    accel: Any,
    gyro_bias: Any,
    accel_bias: Any,
    gyro_scale: Any = 0.0,
    accel_scale: Any = 0.0,
) -> Any:
    """Bias and scale-factor correction (the inverse of the error model without the
    noise): true ~= (measured - b) / (1 + s)."""
    g = (np.asarray(gyro) - gyro_bias) / (1.0 + np.asarray(gyro_scale))
    a = (np.asarray(accel) - accel_bias) / (1.0 + np.asarray(accel_scale))
    return g, a


def gauss_markov(
    n: int,
    dt: float,
    sigma: float,
    tau: float,
    rng: np.random.Generator,
    x0: np.ndarray | None = None,
) -> np.ndarray:
    """n samples x 3 axes of a first-order Gauss-Markov process with stationary
    standard deviation sigma and correlation time tau (exact discretisation)."""
    phi = np.exp(-dt / tau)
    drive = sigma * np.sqrt(1.0 - phi * phi)
    x = np.empty((n, 3))
    cur = rng.normal(0.0, sigma, 3) if x0 is None else np.asarray(x0, dtype=float)
    w = rng.normal(0.0, 1.0, (n, 3)) * drive
    for k in range(n):
        cur = phi * cur + w[k]
        x[k] = cur
    return x


@dataclass(frozen=True)
class SensorErrors:
    """One realisation of an IMU's errors (what the simulator drew)."""

    gyro_bias: np.ndarray
    accel_bias: np.ndarray
    gyro_scale: np.ndarray
    accel_scale: np.ndarray


def add_errors(
    w_true: np.ndarray,
    f_true: np.ndarray,
    rate: float,
    profile: ImuProfile,
    rng: np.random.Generator,
    scale: tuple[Any, Any] | None = None,
) -> Any:
    """Corrupt ideal samples (rad/s, m/s^2 at `rate` Hz) with the profile's errors;
    `scale` = (gyro, accelerometer) scale-factor errors per axis instead of random ones
    of the profile's sds. Returns (w_meas, f_meas, SensorErrors)."""
    n = len(w_true)
    dt = 1.0 / rate
    errs = SensorErrors(
        rng.normal(0.0, profile.gyro_bias, 3),
        rng.normal(0.0, profile.accel_bias, 3),
        rng.normal(0.0, profile.gyro_scale, 3),
        rng.normal(0.0, profile.accel_scale, 3),
    )
    if scale is not None:
        errs.gyro_scale[:] = np.broadcast_to(np.asarray(scale[0], dtype=float), 3)
        errs.accel_scale[:] = np.broadcast_to(np.asarray(scale[1], dtype=float), 3)
    gm_g = gauss_markov(n, dt, profile.gyro_gm_sd, profile.gyro_gm_tau, rng)
    gm_a = gauss_markov(n, dt, profile.accel_gm_sd, profile.accel_gm_tau, rng)
    wn = rng.normal(0.0, profile.gyro_arw / np.sqrt(dt), (n, 3))
    fn = rng.normal(0.0, profile.accel_vrw / np.sqrt(dt), (n, 3))
    w = (1.0 + errs.gyro_scale) * w_true + errs.gyro_bias + gm_g + wn
    f = (1.0 + errs.accel_scale) * f_true + errs.accel_bias + gm_a + fn
    return w, f, errs
