"""Allan deviation of static IMU data and the error profile it implies (IEEE Std 952
terms): angle / velocity random walk from the -1/2 slope (the deviation at tau = 1 s),
bias instability from the floor (its minimum / 0.664), and the Gauss-Markov model the
filter uses for it (sigma = bias instability, correlation time = tau of the floor /
1.89, where a first-order Gauss-Markov process has its Allan maximum, but at least
MIN_GM_TAU).

The static segments are the data's standstills (GNSS speed below 5 cm/s for at least
`min_length` s, the first and last half second dropped), optionally only those before
a time limit (`until`): a profile derived for an evaluation must not see the evaluated
data. Deviations of several segments are averaged with the number of clusters as
weights; a floor not reached within the longest usable tau (a third of the longest
segment) gives an upper bound, reported as such.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np

from ncu import earth
from ncu.imu import GENERIC_MEMS, ImuProfile
from ncu.records import Dataset

GM_PEAK = 1.89  # tau of the Allan maximum of a Gauss-Markov process / its tau
BI_FACTOR = 0.664  # Allan floor of flicker noise / bias instability
# the shortest Gauss-Markov correlation time given to the filter: standstills of tens
# of seconds cannot show how the bias wanders over minutes, and a bias model shorter
# than the outages would not carry the calibration through them
MIN_GM_TAU = 300.0  # [s]


def allan_deviation(
    x: np.ndarray, rate: float, taus: np.ndarray | None = None
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Overlapping Allan deviation of the samples x [N, k] (a rate: rad/s or m/s^2) at
    `rate` Hz. Returns (taus [T], deviation [T, k], number of clusters [T])."""
    x = np.asarray(x, dtype=float)
    if x.ndim == 1:
        x = x[:, None]
    n = len(x)
    dt = 1.0 / rate
    if taus is None:
        m = np.unique(np.round(np.logspace(0, math.log10(max(n // 3, 1)), 40)).astype(int))
    else:
        m = np.unique(np.maximum(1, np.round(np.asarray(taus) * rate).astype(int)))
    m = m[m <= n // 3] if n >= 3 else m[:0]
    theta = np.vstack([np.zeros((1, x.shape[1])), np.cumsum(x, axis=0) * dt])
    dev, clusters = [], []
    for mi in m:
        d = theta[2 * mi :] - 2 * theta[mi:-mi] + theta[: -2 * mi]
        tau = mi * dt
        dev.append(np.sqrt(np.sum(d * d, axis=0) / (2 * tau * tau * len(d))))
        clusters.append(len(d))
    return m * dt, np.array(dev).reshape(len(m), x.shape[1]), np.array(clusters)


def static_segments(
    ds: Dataset, until: float | None = None, min_length: float = 5.0
) -> list[tuple[float, float]]:
    """[(t0, t1)] of the standstills (absolute times) ending before `until`."""
    from ncu.calibration import standstill_segments

    out = []
    for a, b in standstill_segments(ds, min_length=min_length, speed=0.05):
        if until is not None:
            b = min(b, until)
        a, b = a + 0.5, b - 0.5
        if b - a >= min_length - 1.0:
            out.append((a, b))
    return out


def _combine(segments: Any, ds: Dataset, channel: str, rate: float) -> Any:
    grid = np.logspace(math.log10(2.0 / rate), 3, 50)
    num = np.zeros((len(grid), 3))
    den = np.zeros(len(grid))
    for a, b in segments:
        m = (ds.imu.t >= a) & (ds.imu.t <= b)
        x = ds.imu.w[m] if channel == "gyro" else ds.imu.f[m]
        if len(x) < 30:
            continue
        taus, dev, cl = allan_deviation(x, rate, grid)
        for tau, d, c in zip(taus, dev, cl, strict=True):
            i = int(np.argmin(np.abs(grid - tau)))
            num[i] += c * d * d
            den[i] += c
    ok = den > 0
    return grid[ok], np.sqrt(num[ok] / den[ok][:, None])


def noise_terms(taus: np.ndarray, dev: np.ndarray) -> dict:
    """Per axis: random walk coefficient (deviation x sqrt(tau) on the -1/2 slope,
    read at the shortest taus up to 1 s), bias instability (floor / 0.664), the tau of
    the floor, and whether the floor was reached (a minimum inside the taus)."""
    out = []
    for k in range(dev.shape[1]):
        d = dev[:, k]
        short = taus <= max(1.0, taus[min(3, len(taus) - 1)])
        rw = float(np.median((d * np.sqrt(taus))[short]))
        i = int(np.argmin(d))
        out.append(
            {
                "random_walk": rw,
                "bias_instability": float(d[i] / BI_FACTOR),
                "floor_tau_s": float(taus[i]),
                "floor_reached": bool(i < len(d) - 1),
            }
        )
    return {"axes": out}


def profile_from_standstills(
    ds: Dataset, until: float | None = None, name: str = "allan", min_length: float = 5.0
) -> tuple[ImuProfile, dict]:
    """An ImuProfile from the data's standstills (before `until`): white noise densities
    and Gauss-Markov drift from the Allan deviation (the worst axis of each sensor:
    conservative), turn-on biases from the standstill means (gyro: the largest mean
    rate after the Earth rate, at least its Allan floor; accelerometer: the largest
    departure of |f| from normal gravity), vibration treated as white noise (factor 1,
    as the generic profile). Returns (profile, report)."""
    segs = static_segments(ds, until, min_length)
    if not segs:
        where = "" if until is None else " before the limit"
        raise ValueError(f"no standstill of at least {min_length:g} s in the data{where}")
    rate = 1.0 / float(np.median(np.diff(ds.imu.t)))
    rep: dict = {
        "segments": [(a - float(ds.gnss.t[0]), b - a) for a, b in segs],
        "imu_rate_hz": rate,
    }
    terms = {}
    for ch in ("gyro", "accel"):
        taus, dev = _combine(segs, ds, ch, rate)
        terms[ch] = noise_terms(taus, dev)
        rep[ch] = {"taus_s": taus.tolist(), "adev": dev.tolist(), **terms[ch]}
    g_loc = float(earth.gravity(float(np.mean(ds.gnss.lat)), float(np.mean(ds.gnss.h))))
    wm, fn = [], []
    for a, b in segs:
        m = (ds.imu.t >= a) & (ds.imu.t <= b)
        wm.append(np.abs(ds.imu.w[m].mean(axis=0)).max() - earth.OMEGA_E)
        fn.append(abs(float(np.linalg.norm(ds.imu.f[m].mean(axis=0))) - g_loc))

    def worst(ch: str, key: str) -> float:
        return max(a[key] for a in terms[ch]["axes"])

    def tau(ch: str) -> float:
        ax = max(terms[ch]["axes"], key=lambda a: a["bias_instability"])
        return max(ax["floor_tau_s"] / GM_PEAK, MIN_GM_TAU)

    prof = replace(
        GENERIC_MEMS,
        name=name,
        gyro_arw=worst("gyro", "random_walk"),
        accel_vrw=worst("accel", "random_walk"),
        gyro_gm_sd=worst("gyro", "bias_instability"),
        gyro_gm_tau=tau("gyro"),
        accel_gm_sd=worst("accel", "bias_instability"),
        accel_gm_tau=tau("accel"),
        gyro_bias=max(float(max(wm)), worst("gyro", "bias_instability")),
        accel_bias=max(float(max(fn)), worst("accel", "bias_instability")),
        gyro_scale=0.0,
        accel_scale=0.0,
    )
    rep["profile"] = {k: getattr(prof, k) for k in prof.__dataclass_fields__}
    return prof, rep
