"""Checks of the navigator on simulated drives, where the truth is known (`ncu
sim-check` prints them; the tests assert them):

- `mounting_check`: a MEMS IMU mounted with an unknown misalignment (default 2 deg
  pitch, 3 deg azimuth), 120 s of aided driving with turns, hills and speed changes,
  then a 20 s GNSS outage: the online estimate at the outage start against the truth,
  and the outage's maximum horizontal error;
- `noise_check`: white GNSS position noise (1.5 m horizontal 1-sigma, as the data
  states) at 1 Hz, IMU rates 10, 75, 100 Hz, tactical and MEMS profiles: the RMS
  horizontal error outside the outage against the raw GNSS error, the fraction of
  clean epochs the integrity gate rejected or de-weighted, and the NEES;
- `stop_and_go_check`: a stop, a standstill and leaving it into tight turns (MEMS,
  unknown mounting, RTK-like GNSS): outages starting at rest, as the vehicle leaves and
  after it, against one on a straight road (reported, not a goal).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ncu import earth, simulate
from ncu.imu import DEG, MEMS, TACTICAL, ImuProfile
from ncu.nav.config import NavConfig
from ncu.nav.evaluate import horizontal_errors, nees
from ncu.nav.navigator import in_windows, run
from ncu.records import Dataset

PROFILES = {"tactical": TACTICAL, "mems": MEMS}


def turns_drive(duration_aided: float = 120.0) -> list[simulate.Segment]:
    """Aided driving with left and right 90 deg turns, a hill and speed changes
    (`duration_aided` s, at least 100), then a bend and a straight (20 s, the outage),
    and 15 s more."""
    s = simulate.Segment
    base = [
        s(10.0),
        s(10.0, turn_rate=9 * DEG),
        s(12.0, accel=0.5),
        s(10.0, turn_rate=-9 * DEG),
        s(14.0, grade=3 * DEG),
        s(10.0, turn_rate=9 * DEG, grade=0.0),
        s(12.0, accel=-0.5),
        s(10.0, turn_rate=-9 * DEG),
    ]
    rest = duration_aided - sum(x.duration for x in base)
    if rest < 2.0:
        raise ValueError("duration_aided: at least 100 s")
    return base + [s(rest), s(8.0, turn_rate=5 * DEG), s(12.0), s(15.0)]


def simulated(
    seed: int,
    *,
    rate: float = 50.0,
    profile: ImuProfile = MEMS,
    misalignment: tuple[float, float, float] = (0.0, 2 * DEG, 3 * DEG),
    gnss: simulate.GnssNoise | None = None,
    aided: float = 120.0,
) -> Dataset:
    oversample = 4 if rate >= 50 else 8
    return simulate.simulate(
        turns_drive(aided),
        name=f"sim-{seed}",
        lat0=math.radians(44.23),
        lon0=math.radians(-76.49),
        h0=90.0,
        speed0=10.0,
        azimuth0=0.3,
        imu_rate=rate,
        profile=profile,
        gnss=gnss or simulate.GnssNoise(),
        seed=seed,
        oversample=oversample,
        misalignment=misalignment,
    )


@dataclass(frozen=True)
class MountingCheck:
    seed: int
    pitch_error_deg: float
    azimuth_error_deg: float
    outage_max_error_m: float


def mounting_check(
    seed: int, aided: float = 120.0, outage: float = 20.0, **kw: Any
) -> MountingCheck:
    ds = simulated(seed, aided=aided, **kw)
    truth = np.array(ds.notes["misalignment_deg"])
    res = run(ds, NavConfig(), [(aided, outage)], gnss_rate=1.0)
    t0 = float(ds.gnss.t[0])
    i = int(np.searchsorted(res.bias_t, t0 + aided, side="right")) - 1
    est = res.mounting_deg[i]
    t, dn, de, _ = horizontal_errors(res, ds)
    m = (t >= t0 + aided) & (t < t0 + aided + outage)
    return MountingCheck(
        seed, float(est[0] - truth[1]), float(est[1] - truth[2]), float(np.hypot(dn, de)[m].max())
    )


@dataclass(frozen=True)
class NoiseCheck:
    rate: float
    profile: str
    rms_outside_m: float
    raw_gnss_rms_m: float
    ratio: float
    gated_fraction: float
    nees_position: float
    nees_velocity: float


def noise_check(rate: float, profile: str, seed: int = 7, sd: float = 1.5) -> NoiseCheck:
    """One simulated drive (aligned mounting stated, 1 Hz GNSS with white noise of `sd`
    m horizontally, 2 sd vertically, 0.1 m/s velocity, all stated in the data), a 20 s
    outage after 120 s."""
    gn = simulate.GnssNoise(sd_horizontal=sd, sd_vertical=2 * sd, sd_velocity=0.1, rate=1.0)
    ds = simulated(
        seed, rate=rate, profile=PROFILES[profile], misalignment=(0.0, 0.0, 0.0), gnss=gn
    )
    res = run(ds, NavConfig(), [(120.0, 20.0)])
    t, dn, de, _ = horizontal_errors(res, ds)
    t0 = float(ds.gnss.t[0])
    settle = t > t0 + 30.0
    outside = ~in_windows(t, res.outages) & settle
    rms = float(np.sqrt(np.mean((dn**2 + de**2)[outside])))
    # raw GNSS horizontal error at the epochs the filter used (against the truth)
    g, tr = ds.gnss, ds.truth
    assert tr is not None
    lat, lon = np.interp(g.t, tr.t, tr.lat), np.interp(g.t, tr.t, tr.lon)
    m, n = earth.radii(lat)
    eg = np.hypot((g.lat - lat) * (m + g.h), (g.lon - lon) * (n + g.h) * np.cos(lat))
    used = res.gnss_used & (g.t > t0 + 30.0)
    raw = float(np.sqrt(np.mean(eg[used] ** 2)))
    st = res.stats
    gated = (
        st["gnss_rejected_pos"]
        + st["gnss_rejected_vel"]
        + st["gnss_deweighted_pos"]
        + st["gnss_deweighted_vel"]
    )
    ne = nees(res, ds)
    return NoiseCheck(
        rate,
        profile,
        rms,
        raw,
        rms / raw,
        gated / max(st["gnss_used"], 1),
        ne["position"]["mean"],
        ne["velocity"]["mean"],
    )


@dataclass(frozen=True)
class ScaleFactorCheck:
    seed: int
    states: int
    gyro_scale_true: tuple[float, float, float]
    accel_scale_true: tuple[float, float, float]
    gyro_scale_est: tuple[float, float, float]
    accel_scale_est: tuple[float, float, float]
    outage_max_error_m: float


def scale_factor_check(
    seed: int,
    scale_factors: bool,
    *,
    gyro_scale: tuple[float, float, float] = (0.0, 0.0, 0.005),
    accel_scale: tuple[float, float, float] = (0.01, 0.01, 0.01),
    aided: float = 120.0,
    outage: float = 20.0,
) -> ScaleFactorCheck:
    """The turns drive (`turns_drive`) with a MEMS IMU whose scale factors are off by
    `gyro_scale` and `accel_scale` (the profile's scale-factor sds: 1 %, as the generic
    MEMS profile's; mounting stated), 1 Hz GNSS, a 20 s outage after
    `aided` s: the filter with (21 states) or without (15) scale-factor states; the
    estimates at the outage start and the outage's maximum horizontal error."""
    prof = replace(MEMS, name="mems-sf1", gyro_scale=0.01, accel_scale=0.01)
    ds = simulate.simulate(
        turns_drive(aided),
        name=f"sim-sf-{seed}",
        lat0=math.radians(44.23),
        lon0=math.radians(-76.49),
        h0=90.0,
        speed0=10.0,
        azimuth0=0.3,
        imu_rate=50.0,
        profile=prof,
        gnss=simulate.GnssNoise(),
        seed=seed,
        oversample=4,
        mounting_known=True,
        scale_errors=(gyro_scale, accel_scale),
    )
    cfg = NavConfig(profile=prof, scale_factors=scale_factors, estimate_mounting=False)
    res = run(ds, cfg, [(aided, outage)], gnss_rate=1.0)
    t0 = float(ds.gnss.t[0])
    i = int(np.searchsorted(res.bias_t, t0 + aided, side="right")) - 1
    est = res.scale_factors[i]
    t, dn, de, _ = horizontal_errors(res, ds)
    m = (t >= t0 + aided) & (t < t0 + aided + outage)

    def tri(x: Any) -> tuple[float, float, float]:
        return (float(x[0]), float(x[1]), float(x[2]))

    return ScaleFactorCheck(
        seed,
        int(res.stats["states"]),
        tri(gyro_scale),
        tri(accel_scale),
        tri(est[:3]),
        tri(est[3:]),
        float(np.hypot(dn, de)[m].max()),
    )


# a stop, a standstill and leaving it into tight turns: (name, outage start [s])
STOP_AND_GO_STARTS = (
    ("at rest, 3 s before leaving", 135.0),
    ("as the vehicle leaves", 138.0),
    ("6 s after leaving", 144.0),
    ("straight road (reference)", 100.0),
)


def stop_and_go_drive() -> list[simulate.Segment]:
    """The first 120 s of `turns_drive` (at 10 m/s), then a stop (10 s at -1 m/s^2),
    8 s at rest (130..138 s), and away at 1.5 m/s^2 into tight turns (30, -30, 20
    deg/s at 6 m/s), a straight, a bend and 30 s more."""
    s = simulate.Segment
    return turns_drive(120.0)[:9] + [
        s(10.0, accel=-1.0),
        s(8.0),
        s(4.0, accel=1.5),
        s(3.0, turn_rate=30 * DEG),
        s(3.0, turn_rate=-30 * DEG),
        s(4.0, turn_rate=20 * DEG),
        s(6.0),
        s(6.0, turn_rate=-15 * DEG),
        s(30.0),
    ]


@dataclass(frozen=True)
class StopAndGoCheck:
    seed: int
    case: str
    start: float
    outage_max_error_m: float
    nees_position: float
    nees_velocity: float


def stop_and_go_check(
    seed: int,
    *,
    outage: float = 15.0,
    scale_errors: bool = False,
    scale_factors: bool = False,
    cases: tuple[tuple[str, float], ...] = STOP_AND_GO_STARTS,
) -> list[StopAndGoCheck]:
    """The stop-and-go drive (`stop_and_go_drive`) with a MEMS IMU at 100 Hz mounted
    2 deg pitched and 3 deg yawed (estimated online), RTK-like GNSS (2 cm horizontal,
    3 cm vertical, 5 cm/s, 1 Hz): one `outage` s outage at each start of `cases`
    (default `STOP_AND_GO_STARTS`), its maximum horizontal error and the NEES inside it (against
    the truth). With `scale_errors` the IMU has 0.5 % gyro z and 1 % accelerometer
    scale-factor errors the 17-state filter does not model; with `scale_factors` the
    filter estimates them (23 states, prior 1-sigma 1 %, the generic MEMS datasheet
    figure)."""
    gn = simulate.GnssNoise(sd_horizontal=0.02, sd_vertical=0.03, sd_velocity=0.05, rate=1.0)
    ds = simulate.simulate(
        stop_and_go_drive(),
        name=f"sim-stop-go-{seed}",
        lat0=math.radians(44.23),
        lon0=math.radians(-76.49),
        h0=90.0,
        speed0=10.0,
        azimuth0=0.3,
        imu_rate=100.0,
        profile=MEMS,
        gnss=gn,
        seed=seed,
        oversample=4,
        misalignment=(0.0, 2 * DEG, 3 * DEG),
        scale_errors=((0.0, 0.0, 0.005), (0.01, 0.01, 0.01)) if scale_errors else None,
    )
    t0 = float(ds.gnss.t[0])
    cfg = NavConfig()
    if scale_factors:
        cfg = NavConfig(
            profile=replace(MEMS, name="mems-sf1", gyro_scale=0.01, accel_scale=0.01),
            scale_factors=True,
        )
    out = []
    for case, start in cases:
        res = run(ds, cfg, [(start, outage)], gnss_rate=1.0)
        t, dn, de, _ = horizontal_errors(res, ds)
        win = (t0 + start, t0 + start + outage)
        m = (t >= win[0]) & (t < win[1])
        ne = nees(res, ds, [win])
        out.append(
            StopAndGoCheck(
                seed,
                case,
                start,
                float(np.hypot(dn, de)[m].max()),
                ne["position"]["mean"],
                ne["velocity"]["mean"],
            )
        )
    return out
