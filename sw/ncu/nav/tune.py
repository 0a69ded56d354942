"""Blind selection of the filter settings that cannot be measured at a standstill
(`ncu tune`): chosen on the data before the split only, by rules fixed here, so that
the evaluated part of the data (after the split) never influences them.

On the first part (time offset and mounting estimated on it first, as `ncu eval` does),
GNSS at 1 Hz:

1. the vibration factors (white noise per unit of the measured sample-to-sample
   spread, `ImuProfile.gyro_vibration`, `accel_vibration`): every pair of
   `GYRO_VIBRATION` x `ACCEL_VIBRATION`, process noise scale 1, no scale-factor
   states, on outage series of each length L from 40 s every 3 L, none in the last
   30 s before the split; the rule: the smallest mean over the lengths of the series'
   mean of the outage maxima (ties: the smaller factors);

then, on a Monte-Carlo over outage starts as `ncu eval` runs on the evaluated part (per
length one outage starting every `MC_STEP` s from 40 s, none ending in the last 30 s
before the split: about 40 starts per length on a 275 s first half, against the 4 to 6
outages of a series, so that standstills, starts from rest, turns and straights all
start outages; each a fork of one aided run, `ncu.nav.evaluate.monte_carlo`):

2. the scale-factor states (prior 1-sigma the profile's, or the generic MEMS
   datasheet figure of 1 % where the profile states none; their model is checked on
   simulated drives with scale-factor errors, `ncu sim-check`), with step 1's factors
   and the scale 1: on when they lower the mean over the lengths of the Monte-Carlo
   mean of the outage maxima, else off; decided before the scale, because the scale
   sets the 1-sigma of the model that is then run;
3. the process noise scale (the sds of the sensors' process noise in the filter's Q,
   white, vibration and Gauss-Markov drives, times k: neither a standstill nor the
   vibration factors say how much of it reaches the errors while driving), with the
   settings of steps 1 and 2: the k of `NOISE_SCALES` whose position NEES inside the
   Monte-Carlo's outages (pooled over the starts and lengths, against the withheld
   GNSS with its stated sds, `ncu.nav.evaluate.nees`) is closest to 3, the mean of a
   chi-square with 3 degrees of freedom (an honest 1-sigma), as a ratio
   (|ln(NEES / 3)|; ties: the larger k); the candidates are scored from k = 1 towards
   NEES 3 until the NEES crosses 3 (`walk_noise_scales`: it falls as k grows).

The result is a `[profile]` and `[filter]` fragment for nav.toml, with the command and
every candidate's figures.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

import numpy as np

from ncu.imu import PROFILES, ImuProfile
from ncu.nav.config import NavConfig
from ncu.nav.evaluate import calibrate, monte_carlo, nees, outage_errors, truncate
from ncu.nav.navigator import outage_series, outage_windows, run
from ncu.records import Dataset

GYRO_VIBRATION = (0.5, 1.0, 2.0)
ACCEL_VIBRATION = (0.0, 0.5, 1.0, 2.0)
NOISE_SCALES = (0.25, 0.35, 0.5, 0.7, 1.0, 1.4, 2.0, 2.8, 4.0)  # steps of sqrt(2)
NEES_TARGET = 3.0  # mean of chi-square(3)
MC_STEP = 5.0  # [s] between the Monte-Carlo's outage starts, as ncu eval


def mc_starts(head_span: float, length: float) -> list[float]:
    """The Monte-Carlo's outage starts on the first part: from 40 s every `MC_STEP` s,
    each outage ending at least 30 s before the split (`head_span` s after the first
    GNSS epoch)."""
    starts = [float(x) for x in np.arange(40.0, head_span - 30.0 - length + 1e-9, MC_STEP)]
    if not starts:
        raise ValueError(
            f"no {length:g} s outage fits between 40 s and 30 s before the split "
            f"({head_span:.1f} s)"
        )
    return starts


def _series(head_span: float, lengths: tuple[float, ...]) -> dict[float, list]:
    out = {}
    for ln in lengths:
        s = outage_series(ln, start=40.0, period=3 * ln, end_margin=30.0, span=head_span)
        if not s:
            raise ValueError(
                f"no {ln:g} s outage fits between 40 s and 30 s before the split "
                f"({head_span:.1f} s)"
            )
        out[ln] = s
    return out


def _series_score(
    head: Dataset, cfg: NavConfig, series: dict[float, list], gnss_rate: float
) -> dict[str, Any]:
    """Step 1's measure: the mean over the lengths of the series' mean of the outage
    maxima (and, reported, the position NEES inside them pooled over the lengths)."""
    t0 = float(head.gnss.t[0])
    means, nees_sum, nees_n = [], 0.0, 0
    for s in series.values():
        res = run(head, cfg, s, gnss_rate)
        out, _, _ = outage_errors(res, head, s)
        means.append(
            float(
                np.mean(
                    [
                        o["max_horizontal_error_m"]
                        for o in out
                        if o["max_horizontal_error_m"] is not None
                    ]
                )
            )
        )
        ne = nees(res, head, outage_windows(t0, s))
        if ne.get("position"):
            nees_sum += ne["position"]["mean"] * ne["epochs"]
            nees_n += ne["epochs"]
    return {
        "mean_max_m": float(np.mean(means)),
        "nees_position": nees_sum / nees_n if nees_n else float("nan"),
    }


def _score(
    head: Dataset, cfg: NavConfig, starts: dict[float, list[float]], gnss_rate: float
) -> dict[str, Any]:
    """Mean over the lengths of the Monte-Carlo mean of the outage maxima, and the
    position NEES inside the outages pooled over the starts and lengths
    (epoch-weighted)."""
    means, nees_sum, nees_n = [], 0.0, 0
    per: dict[str, Any] = {}
    for ln, st in starts.items():
        mc = monte_carlo(head, cfg, ln, st, gnss_rate)
        m = float(mc["causal"]["mean"])
        ne = mc["nees_outages"]
        pos = ne.get("position", {})
        n = int(ne.get("epochs", 0))
        if pos:
            nees_sum += pos["mean"] * n
            nees_n += n
        means.append(m)
        per[f"{ln:g}"] = {
            "mc_mean_max_m": m,
            "mc_median_max_m": mc["causal"]["median"],
            "mc_p95_max_m": mc["causal"]["p95"],
            "starts": len(st),
            "nees_position": pos.get("mean"),
            "nees_position_fraction_above_95": pos.get("fraction_above_95"),
            "nees_velocity": ne.get("velocity", {}).get("mean"),
            "epochs": n,
        }
    return {
        "mean_max_m": float(np.mean(means)),
        "nees_position": nees_sum / nees_n if nees_n else float("nan"),
        "lengths": per,
    }


def choose_noise_scale(rows: list[dict]) -> float:
    """Step 3's rule: of the candidates' {"process_noise_scale", "nees_position"}, the
    scale whose NEES is closest to `NEES_TARGET` as a ratio (|ln(NEES / 3)|; ties:
    the larger scale, the more conservative filter)."""
    best = min(
        rows,
        key=lambda r: (abs(math.log(r["nees_position"] / NEES_TARGET)), -r["process_noise_scale"]),
    )
    return float(best["process_noise_scale"])


def walk_noise_scales(score: Any, first: dict[str, Any] | None = None) -> list[dict]:
    """Step 3's candidates: `score(k)` (a dict with "nees_position") from k = 1 along
    `NOISE_SCALES` towards NEES 3 (larger k when the NEES is above 3: the NEES falls as
    the process noise grows) until the NEES crosses 3 or the grid ends; the closest
    candidate to 3 lies among them when the NEES is monotonic in k. `first`: score(1)
    when already known. Returns the rows {"process_noise_scale", **score(k)}."""
    i = NOISE_SCALES.index(1.0)
    rows = [{"process_noise_scale": 1.0, **(first if first is not None else score(1.0))}]
    up = rows[0]["nees_position"] > NEES_TARGET
    while True:
        i += 1 if up else -1
        if not 0 <= i < len(NOISE_SCALES):
            break
        k = NOISE_SCALES[i]
        rows.append({"process_noise_scale": k, **score(k)})
        if (rows[-1]["nees_position"] > NEES_TARGET) != up:
            break
    return sorted(rows, key=lambda r: r["process_noise_scale"])


def tune(
    ds: Dataset,
    *,
    split: float = 0.5,
    lengths: tuple[float, ...] = (15.0, 20.0),
    gnss_rate: float = 1.0,
    log: Any = None,
) -> dict[str, Any]:
    """The three selections above on the data before `split` (fraction of the GNSS
    span). Returns the report: the chosen values, the candidates' figures, and the
    nav.toml fragment (`settings`)."""
    t0 = float(ds.gnss.t[0])
    until = split * float(ds.gnss.t[-1] - t0)
    ds, est = calibrate(ds, t0 + until)
    head = truncate(ds, t0 + until)
    series = _series(until, lengths)
    starts = {ln: mc_starts(until, ln) for ln in lengths}
    prof = ds.profile if isinstance(ds.profile, ImuProfile) else PROFILES[ds.profile]
    base = NavConfig(scale_factors=False, process_noise_scale=1.0)

    def say(text: str) -> None:
        if log is not None:
            log(text)

    # 1. vibration factors
    vib = []
    for gv in GYRO_VIBRATION:
        for av in ACCEL_VIBRATION:
            p = replace(prof, gyro_vibration=gv, accel_vibration=av)
            sc = _series_score(head, replace(base, profile=p), series, gnss_rate)
            vib.append({"gyro_vibration": gv, "accel_vibration": av, **sc})
            say(f"vibration {gv:g} / {av:g}: series mean max {sc['mean_max_m']:.3f} m")
    best = min(vib, key=lambda r: (r["mean_max_m"], r["gyro_vibration"], r["accel_vibration"]))
    gv, av = best["gyro_vibration"], best["accel_vibration"]
    prof1 = replace(prof, gyro_vibration=gv, accel_vibration=av)
    cfg1 = replace(base, profile=prof1)
    # 2. scale-factor states, on the Monte-Carlo
    sc_off = _score(head, cfg1, starts, gnss_rate)
    sc_on = _score(head, replace(cfg1, scale_factors=True), starts, gnss_rate)
    say(
        f"scale factors on: MC mean max {sc_on['mean_max_m']:.3f} m, NEES pos "
        f"{sc_on['nees_position']:.2f} (off {sc_off['mean_max_m']:.3f} m, "
        f"{sc_off['nees_position']:.2f})"
    )
    sf = sc_on["mean_max_m"] < sc_off["mean_max_m"]
    # 3. process noise scale, for the model chosen in steps 1 and 2
    cfg2 = replace(cfg1, scale_factors=bool(sf))

    def score(k: float) -> dict[str, Any]:
        sc = _score(head, replace(cfg2, process_noise_scale=k), starts, gnss_rate)
        say(
            f"noise scale {k:g}: NEES pos in the MC outages {sc['nees_position']:.2f}, "
            f"MC mean max {sc['mean_max_m']:.3f} m"
        )
        return sc

    noise = walk_noise_scales(score, sc_on if sf else sc_off)
    k_sel = choose_noise_scale(noise)
    return {
        "data": ds.name,
        "split_s": until,
        "lengths": list(lengths),
        "series_starts": {f"{ln:g}": [s for s, _ in v] for ln, v in series.items()},
        "mc_step_s": MC_STEP,
        "mc_starts": {f"{ln:g}": v for ln, v in starts.items()},
        "calibration": est,
        "vibration": vib,
        "scale_factors": {"off": sc_off, "on": sc_on},
        "process_noise": noise,
        "settings": {
            "profile": {"gyro_vibration": gv, "accel_vibration": av},
            "filter": {"process_noise_scale": k_sel, "scale_factors": bool(sf)},
        },
    }


def format_tune(r: dict) -> str:
    s = r["settings"]
    lines = [
        f"{r['data']}: settings chosen on the first {r['split_s']:.1f} s only "
        f"(Monte-Carlo: {', '.join(f'{x:g}' for x in r['lengths'])} s outages every "
        f"{r['mc_step_s']:g} s, "
        + ", ".join(f"{len(v)}" for v in r["mc_starts"].values())
        + " starts)",
        "  vibration factors (gyro / accel): the series' mean of the outage maxima",
    ]
    for v in r["vibration"]:
        lines.append(
            f"    {v['gyro_vibration']:>4g} / {v['accel_vibration']:<4g} {v['mean_max_m']:.3f} m"
            f"  (NEES pos {v['nees_position']:.2f})"
        )
    on, off = r["scale_factors"]["on"], r["scale_factors"]["off"]
    lines.append(
        f"  scale-factor states: on {on['mean_max_m']:.3f} m, off {off['mean_max_m']:.3f} m"
    )
    lines.append(
        "  process noise scale: position NEES inside the Monte-Carlo's outages (closest to 3)"
    )
    for v in r["process_noise"]:
        lines.append(
            f"    {v['process_noise_scale']:>4g} NEES {v['nees_position']:.2f}, "
            f"MC mean max {v['mean_max_m']:.3f} m"
        )
    lines.append("  chosen:")
    for table, kv in s.items():
        lines.append(f"    [{table}] " + ", ".join(f"{k} = {v}" for k, v in kv.items()))
    return "\n".join(lines)
