"""Blind selection of the filter settings that cannot be measured at a standstill
(`ncu tune`): chosen on the data before the split only, by rules fixed here before any
run, so that the evaluated part of the data (after the split) never influences them.

On the first part (time offset and mounting estimated on it first, as `ncu eval` does),
outage series of each length L from 40 s every 3 L, none in the last 30 s before the
split, GNSS at 1 Hz:

1. the vibration factors (white noise per unit of the measured sample-to-sample
   spread, `ImuProfile.gyro_vibration`, `accel_vibration`): every pair of
   `GYRO_VIBRATION` x `ACCEL_VIBRATION`; the rule: the smallest mean over the lengths
   of the series' mean of the outage maxima (ties: the smaller factors);
2. the process noise scale (the sds of the sensors' process noise in the filter's Q,
   white, vibration and Gauss-Markov drives, times k: neither a standstill nor the
   vibration factors say how much of it reaches the errors while driving), with the
   factors of step 1: the rule: the k of `NOISE_SCALES` whose position NEES inside the
   outages (pooled over the lengths, against the withheld GNSS with its stated sds,
   `ncu.nav.evaluate.nees`) is closest to 3, the mean of a chi-square with 3 degrees
   of freedom (an honest 1-sigma), as a ratio (|ln(NEES / 3)|; ties: the larger k);
3. the scale-factor states, with the settings of steps 1 and 2: on when they lower
   the mean of the outage maxima of step 1's measure, else off.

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
from ncu.nav.evaluate import calibrate, nees, outage_errors, truncate
from ncu.nav.navigator import outage_series, outage_windows, run
from ncu.records import Dataset

GYRO_VIBRATION = (0.5, 1.0, 2.0)
ACCEL_VIBRATION = (0.0, 0.5, 1.0, 2.0)
NOISE_SCALES = (0.25, 0.35, 0.5, 0.7, 1.0, 1.4, 2.0, 2.8, 4.0)  # steps of sqrt(2)
NEES_TARGET = 3.0  # mean of chi-square(3)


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


def _score(
    head: Dataset, cfg: NavConfig, series: dict[float, list], gnss_rate: float
) -> dict[str, Any]:
    """Mean over the lengths of the series' mean of outage maxima, and the position
    NEES inside the outages pooled over the lengths (epoch-weighted)."""
    t0 = float(head.gnss.t[0])
    means, nees_sum, nees_n = [], 0.0, 0
    per: dict[str, Any] = {}
    for ln, s in series.items():
        res = run(head, cfg, s, gnss_rate)
        out, _, _ = outage_errors(res, head, s)
        maxes = [
            o["max_horizontal_error_m"] for o in out if o["max_horizontal_error_m"] is not None
        ]
        m = float(np.mean(maxes))
        ne = nees(res, head, outage_windows(t0, s))
        pos = ne.get("position", {})
        n = int(ne.get("epochs", 0))
        if pos:
            nees_sum += pos["mean"] * n
            nees_n += n
        means.append(m)
        per[f"{ln:g}"] = {"mean_max_m": m, "nees_position": pos.get("mean"), "epochs": n}
    return {
        "mean_max_m": float(np.mean(means)),
        "nees_position": nees_sum / nees_n if nees_n else float("nan"),
        "lengths": per,
    }


def choose_noise_scale(rows: list[dict]) -> float:
    """Step 2's rule: of the candidates' {"process_noise_scale", "nees_position"}, the
    scale whose NEES is closest to `NEES_TARGET` as a ratio (|ln(NEES / 3)|; ties:
    the larger scale, the more conservative filter)."""
    best = min(
        rows,
        key=lambda r: (abs(math.log(r["nees_position"] / NEES_TARGET)), -r["process_noise_scale"]),
    )
    return float(best["process_noise_scale"])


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
            sc = _score(head, replace(base, profile=p), series, gnss_rate)
            vib.append({"gyro_vibration": gv, "accel_vibration": av, **sc})
            say(f"vibration {gv:g} / {av:g}: mean max {sc['mean_max_m']:.3f} m")
    best = min(vib, key=lambda r: (r["mean_max_m"], r["gyro_vibration"], r["accel_vibration"]))
    gv, av = best["gyro_vibration"], best["accel_vibration"]
    prof1 = replace(prof, gyro_vibration=gv, accel_vibration=av)
    # 2. process noise scale
    noise = []
    for k in NOISE_SCALES:
        sc = _score(head, replace(base, profile=prof1, process_noise_scale=k), series, gnss_rate)
        noise.append({"process_noise_scale": k, **sc})
        say(f"noise scale {k:g}: NEES pos in outages {sc['nees_position']:.2f}")
    k_sel = choose_noise_scale(noise)
    sc_off = next(r for r in noise if r["process_noise_scale"] == k_sel)
    # 3. scale-factor states
    cfg2 = replace(base, profile=prof1, process_noise_scale=k_sel)
    sc_on = _score(head, replace(cfg2, scale_factors=True), series, gnss_rate)
    say(f"scale factors on: mean max {sc_on['mean_max_m']:.3f} m")
    sf = sc_on["mean_max_m"] < sc_off["mean_max_m"]
    return {
        "data": ds.name,
        "split_s": until,
        "lengths": list(lengths),
        "series_starts": {f"{ln:g}": [s for s, _ in v] for ln, v in series.items()},
        "calibration": est,
        "vibration": vib,
        "process_noise": noise,
        "scale_factors": {"off": sc_off, "on": sc_on},
        "settings": {
            "profile": {"gyro_vibration": gv, "accel_vibration": av},
            "filter": {"process_noise_scale": k_sel, "scale_factors": bool(sf)},
        },
    }


def format_tune(r: dict) -> str:
    s = r["settings"]
    lines = [
        f"{r['data']}: settings chosen on the first {r['split_s']:.1f} s only "
        f"(outage series {', '.join(str(x) for x in r['lengths'])} s)",
        "  vibration factors (gyro / accel): mean of the outage maxima",
    ]
    for v in r["vibration"]:
        lines.append(
            f"    {v['gyro_vibration']:>4g} / {v['accel_vibration']:<4g} {v['mean_max_m']:.3f} m"
            f"  (NEES pos {v['nees_position']:.2f})"
        )
    lines.append("  process noise scale: position NEES inside the outages (closest to 3)")
    for v in r["process_noise"]:
        lines.append(
            f"    {v['process_noise_scale']:>4g} NEES {v['nees_position']:.2f}, "
            f"mean max {v['mean_max_m']:.3f} m"
        )
    on, off = r["scale_factors"]["on"], r["scale_factors"]["off"]
    lines.append(
        f"  scale-factor states: on {on['mean_max_m']:.3f} m, off {off['mean_max_m']:.3f} m"
    )
    lines.append("  chosen:")
    for table, kv in s.items():
        lines.append(f"    [{table}] " + ", ".join(f"{k} = {v}" for k, v in kv.items()))
    return "\n".join(lines)
