"""Errors of a navigation run against its reference, the summary (docs/design.md §5 keys),
NEES, the solution files, and the evaluation protocol (`evaluate`): parameters from
data outside the evaluated window only, the outage series and a Monte-Carlo over
outage start times in the window, causal filter and RTS smoother side by side."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np
from scipy.stats import chi2

from ncu import earth, formats
from ncu.nav.config import NavConfig
from ncu.nav.navigator import Navigator, in_windows, outage_series, outage_windows, run
from ncu.nav.result import NavResult, Smoothed
from ncu.records import Q_FIX, Dataset

# -- errors ---------------------------------------------------------------------------------


def reference_track(ds: Dataset) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, str]:
    """(t, lat, lon, h, source) the errors are measured against: truth.csv when the data
    has one (IMU point), else the GNSS epochs with a fixed solution where quality is
    known (RTK-fixed positions), else all GNSS epochs."""
    if ds.truth is not None:
        tr = ds.truth
        return tr.t, tr.lat, tr.lon, tr.h, "truth"
    g = ds.gnss
    fixed = np.any(g.quality == Q_FIX)
    m = g.quality == Q_FIX if fixed else np.ones(len(g), dtype=bool)
    return g.t[m], g.lat[m], g.lon[m], g.h[m], ("gnss_fixed" if fixed else "gnss")


def _solution_arrays(res: NavResult, smoothed: bool) -> Any:
    s: NavResult | Smoothed = res.smoothed if smoothed and res.smoothed is not None else res
    return s.lat, s.lon, s.h, s.ant_lat, s.ant_lon, s.ant_h, s.v


def horizontal_errors(
    res: NavResult, ds: Dataset, smoothed: bool = False
) -> tuple[np.ndarray, np.ndarray, np.ndarray, str]:
    """(t, north error, east error [m], source) of the solution (or the smoothed one)
    against the reference track, at the reference epochs inside the solution's span."""
    t, lat, lon, h, source = reference_track(ds)
    inside = (t >= res.t[0]) & (t <= res.t[-1])
    t, lat, lon, h = t[inside], lat[inside], lon[inside], h[inside]
    slat_, slon_, _, alat, alon, _, _ = _solution_arrays(res, smoothed)
    if source == "truth":  # truth is the IMU point
        slat, slon = np.interp(t, res.t, slat_), np.interp(t, res.t, slon_)
    else:
        slat, slon = np.interp(t, res.t, alat), np.interp(t, res.t, alon)
    m, n = earth.radii(lat)
    dn = (slat - lat) * (m + h)
    de = (slon - lon) * (n + h) * np.cos(lat)
    return t, dn, de, source


def outage_errors(
    res: NavResult, ds: Dataset, outages: Any, smoothed: bool = False
) -> tuple[list[dict], float | None, np.ndarray]:
    """Per outage: max, rms, final horizontal error; the rms outside the outages; and
    the horizontal error at every reference epoch."""
    t, dn, de, _ = horizontal_errors(res, ds, smoothed)
    err = np.hypot(dn, de)
    out = []
    for (s, ln), (a, b) in zip(outages, outage_windows(float(ds.gnss.t[0]), outages), strict=True):
        m = (t >= a) & (t < b)
        if not m.any():
            out.append(
                {
                    "start": s,
                    "length": ln,
                    "max_horizontal_error_m": None,
                    "rms_horizontal_error_m": None,
                    "final_horizontal_error_m": None,
                    "reference_epochs": 0,
                }
            )
            continue
        e = err[m]
        out.append(
            {
                "start": s,
                "length": ln,
                "max_horizontal_error_m": float(e.max()),
                "rms_horizontal_error_m": float(np.sqrt(np.mean(e**2))),
                "final_horizontal_error_m": float(e[-1]),
                "reference_epochs": int(m.sum()),
            }
        )
    outside = ~in_windows(t, outage_windows(float(ds.gnss.t[0]), outages))
    rms_out = float(np.sqrt(np.mean(err[outside] ** 2))) if outside.any() else None
    return out, rms_out, err


def _mean_max(out: list[dict]) -> float | None:
    maxes = [o["max_horizontal_error_m"] for o in out if o["max_horizontal_error_m"] is not None]
    return float(np.mean(maxes)) if maxes else None


def summarize(res: NavResult, ds: Dataset, outages: Any) -> dict:
    """The summary.json content (docs/design.md §5 keys, plus details; with a smoothed
    solution, `smoothed` holds the same error keys for it)."""
    out, rms_out, _ = outage_errors(res, ds, outages)
    _, _, _, source = horizontal_errors(res, ds)
    st = res.stats
    t_first = float(ds.gnss.t[0])
    s = {
        "data": ds.name,
        "outages": out,
        "mean_max_horizontal_error_m": _mean_max(out),
        "rms_horizontal_error_outside_m": rms_out,
        "precision": st["precision"],
        "realtime_factor": st["realtime_factor"],
        "error_reference": source,
        "first_gnss_epoch_s": t_first,
        "constraints": st["constraints"],
        "profile": st["profile"],
        "settings": ds.source,
        "defaults": list(ds.defaults),
        "states": st["states"],
        "misalignment_deg": st["misalignment_deg"],
        "wall_time_s": st["wall_time_s"],
        "duration_s": st["duration_s"],
        "gnss": {
            k: st.get(k, 0)
            for k in (
                "gnss_epochs",
                "gnss_used",
                "gnss_withheld",
                "gnss_rejected_pos",
                "gnss_rejected_vel",
                "gnss_deweighted_pos",
                "gnss_deweighted_vel",
                "gnss_resets",
            )
        },
        "nhc_updates": st["nhc_updates"],
        "zupt_updates": st["zupt_updates"],
        "static_alignment": st["static_alignment"],
        "heading_aligned_at_s": (
            st["heading_aligned_at"] - t_first if st["heading_aligned_at"] is not None else None
        ),
        "nees": nees(res, ds),
    }
    if res.smoothed is not None:
        so, srms, _ = outage_errors(res, ds, outages, smoothed=True)
        s["smoothed"] = {
            "outages": so,
            "mean_max_horizontal_error_m": _mean_max(so),
            "rms_horizontal_error_outside_m": srms,
        }
    return s


def _nees_stats(vals: list[float], dof: int = 3) -> dict:
    """Mean of NEES samples, the two-sided 95 % bounds of the mean of N independent
    chi-square(dof) samples, and the fraction above the 95 % quantile of one."""
    a = np.array(vals)
    n = len(a)
    return {
        "mean": float(a.mean()),
        "dof": dof,
        "epochs": n,
        "bounds_95": [
            float(chi2.ppf(0.025, dof * n) / n),
            float(chi2.ppf(0.975, dof * n) / n),
        ],
        "fraction_above_95": float(np.mean(a > chi2.ppf(0.95, dof))),
    }


def _nees_truth(res: NavResult, ds: Dataset, sel: np.ndarray) -> tuple[list, list]:
    """NEES samples against truth.csv (the IMU point) at the history epochs `sel`:
    e = x - x_true, C = P (the filter's covariance there)."""
    assert ds.truth is not None
    tr = ds.truth
    tq = res.bias_t
    ok = sel & (tq >= tr.t[0]) & (tq <= tr.t[-1])
    e_pos = _ned_error(
        (np.interp(tq, res.t, res.lat), np.interp(tq, res.t, res.lon), np.interp(tq, res.t, res.h)),
        tuple(np.interp(tq, tr.t, x) for x in (tr.lat, tr.lon, tr.h)),
    )
    ref_v = np.column_stack([np.interp(tq, tr.t, tr.v[:, i]) for i in range(3)])
    v_sol = np.column_stack([np.interp(tq, res.t, res.v[:, i]) for i in range(3)])
    e_vel = v_sol - ref_v
    ok &= np.all(np.isfinite(e_vel), axis=1)
    pos, vel = [], []
    for i in np.nonzero(ok)[0]:
        c = res.cov_pv[i]
        pos.append(float(e_pos[i] @ np.linalg.solve(c[:3, :3], e_pos[i])))
        vel.append(float(e_vel[i] @ np.linalg.solve(c[3:, 3:], e_vel[i])))
    return pos, vel


def _ned_error(sol: tuple, ref: tuple) -> np.ndarray:
    """(north, east, up) [m] of sol = (lat, lon, h) minus ref = (lat, lon, h)."""
    lat, lon, h = (np.asarray(x, dtype=float) for x in ref)
    mm, nn = earth.radii(lat)
    return np.column_stack(
        [
            (sol[0] - lat) * (mm + h),
            (sol[1] - lon) * (nn + h) * np.cos(lat),
            sol[2] - h,
        ]
    )


def _nees_withheld(res: NavResult, ds: Dataset, sel: np.ndarray) -> tuple[list, list]:
    """NEES samples against GNSS epochs the filter did not use, at the history epochs
    `sel` (inside outages): the reference epochs around each history epoch (both within
    0.3 s) interpolated to it, the solution's antenna there; e = x - z, C = P + R_ref
    (the reference's stated sds: z is independent of the estimate)."""
    g = ds.gnss
    tq = res.bias_t
    fixed = np.any(g.quality == Q_FIX)
    gi = np.nonzero(g.quality == Q_FIX if fixed else np.ones(len(g), dtype=bool))[0]
    if len(gi) < 2:
        return [], []
    tg = g.t[gi]
    j = np.clip(np.searchsorted(tg, tq), 1, len(gi) - 1)
    ok = sel & (tg[j - 1] <= tq) & (tq <= tg[j]) & (tg[j] - tg[j - 1] <= 0.3)
    w = np.clip((tq - tg[j - 1]) / np.maximum(tg[j] - tg[j - 1], 1e-9), 0.0, 1.0)

    def lerp(x: Any) -> Any:
        x = np.asarray(x)[gi]
        return (
            x[j - 1] * (1 - w) + x[j] * w
            if x.ndim == 1
            else x[j - 1] * (1 - w)[:, None] + x[j] * w[:, None]
        )

    e_pos = _ned_error(
        (
            np.interp(tq, res.t, res.ant_lat),
            np.interp(tq, res.t, res.ant_lon),
            np.interp(tq, res.t, res.ant_h),
        ),
        (lerp(g.lat), lerp(g.lon), lerp(g.h)),
    )
    sdp, sdv = np.nan_to_num(lerp(g.sd_pos))[:, [1, 0, 2]], np.nan_to_num(lerp(g.sd_vel))
    # a receiver velocity that is the mean over its window is compared with the solution
    # at the window's middle
    tv = tq - 0.5 * ds.gnss_vel_window
    v_sol = np.column_stack([np.interp(tv, res.t, res.v[:, i]) for i in range(3)])
    e_vel = v_sol - lerp(g.v)
    ok &= np.all(np.isfinite(e_vel), axis=1)
    pos, vel = [], []
    for i in np.nonzero(ok)[0]:
        c = res.cov_pv[i]
        cp = c[:3, :3] + np.diag(sdp[i] ** 2)
        cv = c[3:, 3:] + np.diag(sdv[i] ** 2)
        pos.append(float(e_pos[i] @ np.linalg.solve(cp, e_pos[i])))
        vel.append(float(e_vel[i] @ np.linalg.solve(cv, e_vel[i])))
    return pos, vel


def _nees_prior(res: NavResult, ds: Dataset, windows: list | None, inside: bool) -> tuple:
    """NEES samples at the GNSS updates (the epochs the filter uses are no independent
    reference for its estimate after the update): the prediction before the update
    against the epoch, e = h(x-) - z, C = H P- H' + R_ref with the reference's stated
    sds (the normalised innovation squared of each block with the reference's noise,
    Bar-Shalom, Li and Kirubarajan 2001, §5.4); reference-quality epochs only (RTK
    fixed when the data has any)."""
    g = ds.gnss
    fixed = np.any(g.quality == Q_FIX)
    pos, vel = [], []
    for t, i, y, hph in res.gnss_prior:
        if fixed and g.quality[i] != Q_FIX:
            continue
        if windows is not None:
            w = bool(in_windows(np.array([t]), windows)[0])
            if w != inside:
                continue
        sdp = np.nan_to_num(g.sd_pos[i])[[1, 0, 2]]
        pos.append(float(y[:3] @ np.linalg.solve(hph[:3, :3] + np.diag(sdp**2), y[:3])))
        if len(y) == 6:
            sdv = np.nan_to_num(g.sd_vel[i])
            vel.append(float(y[3:] @ np.linalg.solve(hph[3:, 3:] + np.diag(sdv**2), y[3:])))
    return pos, vel


def nees_samples(
    res: NavResult, ds: Dataset, windows: list | None = None, inside: bool = True
) -> tuple[list[float], list[float], str, str]:
    """The NEES samples `nees` summarises: (position, velocity, reference source, how
    they were taken); the same selection and definitions as `nees`."""
    _, _, _, _, source = reference_track(ds)
    if len(res.bias_t) == 0:
        return [], [], source, ""
    tq = res.bias_t
    if windows is None:
        sel = np.ones(len(tq), dtype=bool)
    else:
        sel = in_windows(tq, windows) if inside else ~in_windows(tq, windows)
    if source == "truth":
        pos, vel = _nees_truth(res, ds, sel)
        return pos, vel, source, "truth at the history epochs"
    # history epochs in the run's own outages only: elsewhere the filter has used the
    # reference
    pos, vel = _nees_withheld(res, ds, sel & in_windows(tq, res.outages))
    pp, vv = _nees_prior(res, ds, windows, inside)
    how = "withheld epochs at the history epochs; used epochs before their update"
    return pos + pp, vel + vv, source, how


def nees_summary(pos: list[float], vel: list[float], source: str, how: str) -> dict:
    """`nees`'s report of NEES samples: per part the mean, the 95 % bounds of the mean
    and the fraction above the 95 % quantile."""
    out: dict = {"epochs": len(pos), "reference": source, "samples": how}
    if pos:
        out["position"] = _nees_stats(pos)
    if vel:
        out["velocity"] = _nees_stats(vel)
    return out


def nees(res: NavResult, ds: Dataset, windows: list | None = None, inside: bool = True) -> dict:
    """Normalised estimation error squared of the position (3 dof) and velocity (3 dof)
    against the reference; within `windows` only when given (outside them with
    inside=False), else over the whole run. With truth.csv: e = x - x_true against the
    filter's P at the history epochs (every history_period), the textbook NEES. Against
    GNSS (the RTK-fixed epochs when the data has any) the reference is noisy and, where
    the filter uses it, not independent of the estimate: inside the run's outages
    (withheld epochs) the estimate at the history epochs against the reference
    interpolated to them, C = P + R_ref; at the epochs the filter uses, the prediction
    before the update against the epoch, C = H P- H' + R_ref (R_ref: the reference's
    stated sds). Returns per part the mean, the two-sided 95 % bounds of the mean of N
    independent chi-square samples, and the fraction above the 95 % quantile of one
    (5 % when honest)."""
    if len(res.bias_t) == 0:
        return {}
    return nees_summary(*nees_samples(res, ds, windows, inside))


def precision_difference(a: NavResult, b: NavResult) -> dict:
    """Position difference between two runs of the same data (e.g. float32 against
    float64) at the first run's samples: max and rms horizontal, max vertical [m]."""
    lat = np.interp(a.t, b.t, b.lat)
    lon = np.interp(a.t, b.t, b.lon)
    h = np.interp(a.t, b.t, b.h)
    m, n = earth.radii(a.lat)
    dn = (a.lat - lat) * (m + a.h)
    de = (a.lon - lon) * (n + a.h) * np.cos(a.lat)
    dh = np.hypot(dn, de)
    return {
        "max_horizontal_m": float(dh.max()),
        "rms_horizontal_m": float(np.sqrt(np.mean(dh**2))),
        "max_vertical_m": float(np.abs(a.h - h).max()),
    }


# -- files ----------------------------------------------------------------------------------

SOLUTION_COLUMNS = (
    "t",
    "lat",
    "lon",
    "h",
    "vE",
    "vN",
    "vU",
    "roll",
    "pitch",
    "yaw",
    "ant_lat",
    "ant_lon",
    "ant_h",
    "outage",
    "sdN",
    "sdE",
    "sdU",
    "sdvE",
    "sdvN",
    "sdvU",
)


def write_solution(res: NavResult, path: Path | str, smoothed: bool = False) -> None:
    """solution.csv: the IMU-point solution at every IMU sample (deg, m, m/s, deg; yaw =
    azimuth clockwise from north), the antenna position, 1 inside forced outages, and
    the filter's 1-sigma of position (north, east, up) and velocity (E, N, U), held from
    the latest history epoch (the smoother's own sds for the smoothed solution)."""
    lat, lon, h, alat, alon, ah, v = _solution_arrays(res, smoothed)
    if smoothed and res.smoothed is not None:
        sd = np.column_stack([res.smoothed.sd_pos, res.smoothed.sd_vel])
    else:
        k = np.clip(np.searchsorted(res.bias_t, res.t, side="right") - 1, 0, None)
        sd = res.state_sd[k][:, :6] if len(res.bias_t) else np.full((len(res.t), 6), np.nan)
    cols = np.column_stack(
        [
            res.t,
            np.degrees(lat),
            np.degrees(lon),
            h,
            v,
            np.degrees(res.rpy),
            np.degrees(alat),
            np.degrees(alon),
            ah,
            res.in_outage.astype(int),
            sd,
        ]
    )
    fmt = [
        "%.4f",
        "%.10f",
        "%.10f",
        "%.4f",
        "%.4f",
        "%.4f",
        "%.4f",
        "%.4f",
        "%.4f",
        "%.4f",
        "%.10f",
        "%.10f",
        "%.4f",
        "%d",
    ] + ["%.4f"] * 6
    np.savetxt(path, cols, fmt=fmt, delimiter=",", header=",".join(SOLUTION_COLUMNS), comments="")


def write_tracks(res: NavResult, ds: Dataset, out: Path, smoothed: bool = False) -> list[Path]:
    """track.kml and track.gpx of the antenna position (smoothed when asked)."""
    _, _, _, alat, alon, ah, _ = _solution_arrays(res, smoothed)
    suffix = "_smoothed" if smoothed else ""
    week = ds.notes.get("gps_week")
    kml, gpx = out / f"track{suffix}.kml", out / f"track{suffix}.gpx"
    formats.write_kml(kml, res.t, alat, alon, ah, name=ds.name)
    formats.write_gpx(gpx, res.t, alat, alon, ah, week=week, name=ds.name)
    return [kml, gpx]


def format_summary(s: dict) -> str:
    """The summary as a short text report (plain numbers)."""
    lines = [
        f"{s['data']}: {s['precision']}, constraints {'on' if s['constraints'] else 'off'}"
        f", profile {s['profile']}, {s['states']} states, errors against "
        f"{s['error_reference']}; settings: {s['settings']}"
    ]
    for d in s.get("defaults", []):
        lines.append(f"  default: {d}")
    sm = s.get("smoothed")
    lines.append(
        f"  {'outage':>8} {'start s':>8} {'len s':>6} {'max m':>8} {'rms m':>8} "
        f"{'final m':>8}" + (f" {'smoothed max m':>15}" if sm else "")
    )
    for i, o in enumerate(s["outages"], start=1):
        if o["max_horizontal_error_m"] is None:
            lines.append(f"  {i:>8} {o['start']:>8.1f} {o['length']:>6.1f}   (no reference)")
            continue
        extra = ""
        if sm and sm["outages"][i - 1]["max_horizontal_error_m"] is not None:
            extra = f" {sm['outages'][i - 1]['max_horizontal_error_m']:>15.2f}"
        lines.append(
            f"  {i:>8} {o['start']:>8.1f} {o['length']:>6.1f} "
            f"{o['max_horizontal_error_m']:>8.2f} {o['rms_horizontal_error_m']:>8.2f} "
            f"{o['final_horizontal_error_m']:>8.2f}{extra}"
        )

    def f(x: Any, unit: Any = "m") -> Any:
        return "-" if x is None else f"{x:.3f} {unit}"

    lines.append(
        f"  mean max horizontal error over outages: "
        f"{f(s['mean_max_horizontal_error_m'])}"
        + (f" (smoothed {f(sm['mean_max_horizontal_error_m'])})" if sm else "")
    )
    lines.append(
        f"  rms horizontal error outside outages:   "
        f"{f(s['rms_horizontal_error_outside_m'])}"
        + (f" (smoothed {f(sm['rms_horizontal_error_outside_m'])})" if sm else "")
    )
    g = s["gnss"]
    lines.append(
        f"  GNSS: {g['gnss_used']} used, {g['gnss_withheld']} withheld, rejected "
        f"{g['gnss_rejected_pos']} pos / {g['gnss_rejected_vel']} vel, de-weighted "
        f"{g['gnss_deweighted_pos']} / {g['gnss_deweighted_vel']}, resets "
        f"{g['gnss_resets']}; NHC {s['nhc_updates']}, ZUPT {s['zupt_updates']}"
    )
    if s["states"] > 15:
        p, a = s["misalignment_deg"][1], s["misalignment_deg"][2]
        lines.append(f"  mounting estimated online: pitch {p:.2f} deg, azimuth {a:.2f} deg")
    ne = s.get("nees", {})
    for part in ("position", "velocity"):
        if part in ne:
            x = ne[part]
            lines.append(
                f"  NEES {part}: mean {x['mean']:.2f} (3 dof; 95 % bounds of the "
                f"mean {x['bounds_95'][0]:.2f}..{x['bounds_95'][1]:.2f}), "
                f"{100 * x['fraction_above_95']:.1f} % above the 95 % quantile"
            )
    lines.append(
        f"  {s['duration_s']:.1f} s of data in {s['wall_time_s']:.2f} s: "
        f"{s['realtime_factor']:.0f}x real time"
    )
    if "precision_difference" in s:
        d = s["precision_difference"]
        lines.append(
            f"  float32 vs float64: max {d['max_horizontal_m'] * 100:.2f} cm, rms "
            f"{d['rms_horizontal_m'] * 100:.2f} cm horizontal"
        )
    return "\n".join(lines)


# -- the evaluation protocol ----------------------------------------------------------------


@dataclass(frozen=True)
class EvalPlan:
    """Outages of each length L in the evaluated window [split, end - end_margin]: the
    series (from the split every 3 L) and a Monte-Carlo over starts every mc_step s."""

    lengths: tuple[float, ...] = (15.0, 20.0)
    split: float = 0.5  # fraction of the GNSS span used for the parameters
    mc_step: float = 5.0
    end_margin: float = 30.0
    gnss_rate: float | None = 1.0
    smooth: bool = True
    calibrate: bool = True  # estimate time offset and mounting on the first part


def _stats(x: list[float | None]) -> dict:
    a = np.array([v for v in x if v is not None and math.isfinite(v)])
    if len(a) == 0:
        return {"n": 0}
    return {
        "n": int(len(a)),
        "mean": float(a.mean()),
        "median": float(np.median(a)),
        "p95": float(np.percentile(a, 95)),
        "max": float(a.max()),
    }


def monte_carlo(
    ds: Dataset,
    cfg: NavConfig,
    length: float,
    starts: list[float],
    gnss_rate: float | None,
    smooth: bool = False,
    **nav_kw: Any,
) -> dict:
    """Maximum horizontal error of one outage of `length` s at each start (seconds after
    the first GNSS epoch): one aided run, forked at each start into a run with that
    outage (the causal filter), and the NEES inside the outages pooled over the starts
    (`nees_outages`, as `nees` inside each fork's outage); with `smooth`, each fork
    runs on to the end of the data and is smoothed (the smoother's error inside the
    outage)."""
    nav = Navigator(ds, replace(cfg, smooth=False), (), gnss_rate, **nav_kw)
    t0 = float(ds.gnss.t[0])
    causal: list[float | None] = []
    smoothed: list[float | None] = []
    pos: list[float] = []
    vel: list[float] = []
    source = how = ""
    for s in sorted(starts):
        a = t0 + s
        nav.run_until(a - 1e-9)
        win = (a, a + length)
        f = nav.fork([win])
        if smooth:
            f.smooth_log = []
            f.run_until()
        else:
            f.run_until(a + length)
        r = f.result()
        if smooth:
            from ncu.nav.smoother import smooth as rts

            r.smoothed = rts(r)
        t, dn, de, _ = horizontal_errors(r, ds)
        m = (t >= win[0]) & (t < win[1])
        causal.append(float(np.hypot(dn, de)[m].max()) if m.any() else None)
        p, v, source, how = nees_samples(r, ds, [win])
        pos += p
        vel += v
        if smooth:
            t, dn, de, _ = horizontal_errors(r, ds, smoothed=True)
            m = (t >= win[0]) & (t < win[1])
            smoothed.append(float(np.hypot(dn, de)[m].max()) if m.any() else None)
    out = {
        "length": length,
        "starts": list(starts),
        "max_horizontal_error_m": causal,
        "causal": _stats(causal),
        "nees_outages": nees_summary(pos, vel, source, how),
    }
    if smooth:
        out["smoothed_max_horizontal_error_m"] = smoothed
        out["smoothed"] = _stats(smoothed)
    return out


def calibrate(ds: Dataset, until: float, gnss_rate: float | None = None) -> tuple[Dataset, dict]:
    """The installation estimated from the data before `until` (absolute time) only:
    the residual IMU time offset (yaw rate against the GNSS course rate) applied to
    the IMU times, then the mounting misalignment and NHC reference points from an
    aided run without constraints (ncu.calibration). Returns the data set with them and
    what was estimated."""
    from ncu import calibration

    head = truncate(ds, until)
    lag = calibration.imu_time_offset(head)["all"]
    shifted = replace(ds, imu=replace(ds.imu, t=ds.imu.t + lag["lag_s"]))
    head = truncate(shifted, until)
    mnt = calibration.mounting(head, gnss_rate)["all"]
    m = ds.mounting
    mounting = replace(
        m,
        misalignment=(0.0, math.radians(mnt["pitch_deg"]), math.radians(mnt["azimuth_deg"])),
        lever_nhc=tuple(mnt["lever_nhc_m"]),
        lever_nhc_vertical=tuple(mnt["lever_nhc_vertical_m"]),
    )
    est = {
        "window_end_s": until - float(ds.gnss.t[0]),
        "imu_time_shift_s": lag["lag_s"],
        "time_shift_corr": lag["corr"],
        "mounting": mnt,
    }
    return replace(shifted, mounting=mounting), est


def truncate(ds: Dataset, until: float) -> Dataset:
    """The data set before `until` (absolute time; an epoch at `until` itself belongs
    to what follows: an outage starting there withholds it): IMU, GNSS and truth."""
    from ncu.records import GnssData, ImuData, Truth

    mi, mg = ds.imu.t < until, ds.gnss.t < until
    imu = ImuData(ds.imu.t[mi], ds.imu.w[mi], ds.imu.f[mi])
    g = ds.gnss
    gnss = GnssData(
        *(getattr(g, k)[mg] for k in ("t", "lat", "lon", "h", "v", "sd_pos", "sd_vel", "quality"))
    )
    truth = None
    if ds.truth is not None:
        tr = ds.truth
        mt = tr.t < until
        truth = Truth(tr.t[mt], tr.lat[mt], tr.lon[mt], tr.h[mt], tr.v[mt], tr.rpy[mt])
    return replace(ds, imu=imu, gnss=gnss, truth=truth)


def evaluate(ds: Dataset, cfg: NavConfig, plan: EvalPlan, **nav_kw: Any) -> dict:
    """The evaluation protocol: parameters from the data before the split only, then
    per outage length the series in the evaluated window (causal and smoothed) and the
    Monte-Carlo over outage starts; NEES of the series run, inside and outside its
    outages. Returns the report (eval.json)."""
    t0 = float(ds.gnss.t[0])
    span = float(ds.gnss.t[-1] - t0)
    split = plan.split * span
    report: dict = {
        "data": ds.name,
        "settings": ds.source,
        "defaults": list(ds.defaults),
        "split_s": split,
        "gnss_rate_hz": plan.gnss_rate,
        "precision": cfg.precision,
        "lengths": {},
    }
    nav0 = Navigator(ds, cfg, (), plan.gnss_rate, **nav_kw)
    report["filter"] = {
        "states": nav0.n,
        "scale_factors": nav0.sf_on,
        "process_noise_scale": nav0.q_scale,
        "profile": nav0.prof.name,
        "gyro_vibration": nav0.prof.gyro_vibration,
        "accel_vibration": nav0.prof.accel_vibration,
    }
    if plan.calibrate:
        ds, est = calibrate(ds, t0 + split)
        report["calibration"] = est
    for ln in plan.lengths:
        series = outage_series(
            ln, start=split, period=3 * ln, end_margin=plan.end_margin, span=span
        )
        if not series:
            raise ValueError(
                f"no {ln:g} s outage fits between the split at {split:.1f} s "
                f"and {plan.end_margin:g} s before the end ({span:.1f} s)"
            )
        res = run(ds, replace(cfg, smooth=plan.smooth), series, plan.gnss_rate, **nav_kw)
        s = summarize(res, ds, series)
        windows = outage_windows(t0, series)
        starts = list(np.arange(split, span - plan.end_margin - ln + 1e-9, plan.mc_step))
        mc = monte_carlo(
            ds, cfg, ln, [float(x) for x in starts], plan.gnss_rate, smooth=False, **nav_kw
        )
        entry = {
            "series": {
                k: s[k]
                for k in (
                    "outages",
                    "mean_max_horizontal_error_m",
                    "rms_horizontal_error_outside_m",
                )
            },
            "monte_carlo": mc,
            "nees_outages": nees(res, ds, windows),
            "nees_outside": nees(res, ds, windows, inside=False),
            "nees_all": s["nees"],
            "misalignment_deg": s["misalignment_deg"],
            "gnss": s["gnss"],
        }
        if "smoothed" in s:
            entry["smoothed"] = s["smoothed"]
        report["lengths"][f"{ln:g}"] = entry
    return report


def format_eval(r: dict) -> str:
    lines = [
        f"{r['data']}: evaluation protocol, parameters from the first "
        f"{r['split_s']:.1f} s, outages after it; settings: {r['settings']}"
    ]
    for d in r.get("defaults", []):
        lines.append(f"  default: {d}")
    c = r.get("calibration")
    if c:
        m = c["mounting"]
        lines.append(
            f"  estimated on the first part: IMU time shift {c['imu_time_shift_s']:.4f}"
            f" s, mounting pitch {m['pitch_deg']:.2f} deg, azimuth "
            f"{m['azimuth_deg']:.2f} deg"
        )
    fl = r.get("filter")
    if fl:
        lines.append(
            f"  filter: {fl['states']} states (scale factors "
            f"{'on' if fl['scale_factors'] else 'off'}), process noise scale "
            f"{fl['process_noise_scale']:g}, vibration factors {fl['gyro_vibration']:g} / "
            f"{fl['accel_vibration']:g}"
        )
    lines.append(
        f"  {'L s':>5} {'series n':>8} {'mean max m':>10} {'smoothed m':>10} "
        f"{'MC n':>5} {'MC mean':>8} {'MC median':>9} {'MC p95':>7} "
        f"{'NEES pos':>8} {'NEES vel':>8}"
    )
    for ln, e in r["lengths"].items():
        mc = e["monte_carlo"]["causal"]
        sm = e.get("smoothed", {}).get("mean_max_horizontal_error_m")
        ne = e["nees_all"]
        lines.append(
            f"  {ln:>5} {len(e['series']['outages']):>8} "
            f"{e['series']['mean_max_horizontal_error_m']:>10.3f} "
            f"{(sm if sm is not None else math.nan):>10.3f} {mc.get('n', 0):>5} "
            f"{mc.get('mean', math.nan):>8.3f} {mc.get('median', math.nan):>9.3f} "
            f"{mc.get('p95', math.nan):>7.3f} "
            f"{ne.get('position', {}).get('mean', math.nan):>8.2f} "
            f"{ne.get('velocity', {}).get('mean', math.nan):>8.2f}"
        )
    lines.append(
        "  NEES (3 dof) position / velocity: mean [95 % bounds of the mean], "
        "fraction above the 95 % quantile"
    )
    for ln, e in r["lengths"].items():
        for where in ("outages", "outside"):
            ne = e.get(f"nees_{where}", {})
            parts = []
            for part in ("position", "velocity"):
                x = ne.get(part)
                if x:
                    parts.append(
                        f"{part} {x['mean']:.2f} [{x['bounds_95'][0]:.2f}, "
                        f"{x['bounds_95'][1]:.2f}] {100 * x['fraction_above_95']:.0f} %"
                    )
            lines.append(f"  {ln:>5} s {where:>8}: " + "; ".join(parts))
        ne = e["monte_carlo"].get("nees_outages", {})
        parts = []
        for part in ("position", "velocity"):
            x = ne.get(part)
            if x:
                parts.append(
                    f"{part} {x['mean']:.2f} {100 * x['fraction_above_95']:.0f} % "
                    f"({x['epochs']} epochs)"
                )
        if parts:
            lines.append(f"  {ln:>5} s MC starts: " + "; ".join(parts))
    return "\n".join(lines)
