"""`ncu nav`: a navigation run on a built-in scenario or a data folder (docs/design.md §5);
`ncu eval`: the evaluation protocol (parameters from the first part of the data only,
outage series and a Monte-Carlo over outage starts in the rest, causal and smoothed,
NEES); `ncu allan`: an IMU error profile from the data's standstills; `ncu sim-check`:
the goals on simulated drives; `ncu nav-check`: the installation checks of a data folder
on the data before a time limit.

    ncu nav (--scenario NAME | --data DIR) [--outage T0:LEN]... [--outage-series LEN]
            [--gnss-rate HZ] [--precision float32|float64] [--denoise] [--smooth]
            [--config FILE] [--set TABLE.KEY=VALUE]... [--out DIR]

writes DIR/solution.csv (with the 1-sigma columns), track.kml, track.gpx, PNG figures and
DIR/summary.json and prints the summary, including every default the data set took.
"""

from __future__ import annotations

import argparse
import json
import sys
from dataclasses import replace
from pathlib import Path
from typing import Any

from ncu.cli import UserError

DEFAULT_OUT = Path("out/nav")


def _outage(text: str) -> tuple[float, float]:
    try:
        t0, ln = (float(x) for x in text.split(":"))
    except ValueError:
        raise UserError(f"--outage {text!r}: expected T0:LEN in seconds, e.g. 40:15") from None
    if ln <= 0 or t0 < 0:
        raise UserError(f"--outage {text!r}: T0 >= 0 and LEN > 0 required")
    return t0, ln


def _series(text: str) -> tuple[float, float, float | None, float]:
    parts = text.split(":")
    try:
        vals = [float(x) for x in parts]
    except ValueError:
        raise UserError(f"--outage-series {text!r}: expected LEN[:T0[:PERIOD[:MARGIN]]]") from None
    if not 1 <= len(vals) <= 4 or vals[0] <= 0:
        raise UserError(f"--outage-series {text!r}: expected LEN[:T0[:PERIOD[:MARGIN]]], LEN > 0")
    ln = vals[0]
    t0 = vals[1] if len(vals) > 1 else 40.0
    period = vals[2] if len(vals) > 2 else None
    margin = vals[3] if len(vals) > 3 else 30.0
    return ln, t0, period, margin


def _levels(text: str) -> dict:
    from ncu.nav import CHANNELS, THESIS_LEVELS

    levels = dict(THESIS_LEVELS)
    for item in filter(None, text.split(",")):
        try:
            name, val = item.split("=")
            levels[name.strip()] = int(val)
        except ValueError:
            raise UserError(f"--denoise-levels {text!r}: expected e.g. wx=3,fz=5") from None
        if name.strip() not in CHANNELS or not 0 <= levels[name.strip()] <= 5:
            raise UserError(f"--denoise-levels: channel one of {', '.join(CHANNELS)}, levels 0..5")
    return levels


def load_dataset(args: argparse.Namespace) -> Any:
    """(Dataset, default outages) of --scenario or --data (with --config and --set)."""
    from ncu import data, simulate

    if getattr(args, "scenario", None):
        return simulate.SCENARIOS[args.scenario](), simulate.SCENARIO_OUTAGES.get(args.scenario, [])
    settings: dict = {}
    try:
        for text in getattr(args, "set", None) or []:
            settings = data.merge_settings(settings, data.parse_override(text))
        return data.load(Path(args.data), settings or None, getattr(args, "config", None)), []
    except ValueError as err:
        raise UserError(str(err)) from None
    except data.DataError as err:
        raise UserError(str(err)) from None


def _config(args: argparse.Namespace) -> Any:
    from ncu import nav

    cfg = nav.NavConfig(
        precision=args.precision, constraints=not args.no_constraints, gate=not args.no_gate
    )
    if args.no_mounting_estimate:
        cfg = replace(cfg, estimate_mounting=False)
    if args.scale_factors is not None:
        cfg = replace(cfg, scale_factors=args.scale_factors)
    if args.profile:
        from ncu.imu import PROFILES

        if args.profile not in PROFILES:
            raise UserError(
                f"--profile {args.profile!r}: one of {', '.join(PROFILES)} (or "
                "[profile] in nav.toml)"
            )
        cfg = replace(cfg, profile=args.profile)
    if args.denoise:
        cfg = replace(
            cfg,
            denoise=nav.Denoise(
                levels=_levels(args.denoise_levels or ""), model=args.denoise_model
            ),
        )
    return cfg


def _nav(args: argparse.Namespace) -> int:
    import numpy as np

    from ncu import nav, plots

    ds, default_outages = load_dataset(args)
    outages = [_outage(x) for x in args.outage or []]
    span = float(ds.gnss.t[-1] - ds.gnss.t[0])
    for text in args.outage_series or []:
        ln, t0, period, margin = _series(text)
        outages += nav.outage_series(ln, start=t0, period=period, end_margin=margin, span=span)
    if not args.outage and not args.outage_series:
        outages = list(default_outages)
    outages.sort()
    for (a, la), (b, _) in zip(outages, outages[1:], strict=False):
        if b < a + la:
            raise UserError(f"outages overlap: {a:g}:{la:g} and {b:g}")
    if args.gnss_rate is not None and args.gnss_rate <= 0:
        raise UserError("--gnss-rate must be positive")
    cfg = replace(_config(args), smooth=args.smooth)
    progress = args.progress or sys.stderr.isatty()
    cycles = None
    try:
        if args.hw:
            res, cycles = _nav_hw(args, ds, cfg, outages)
        else:
            res = nav.run(ds, cfg, outages, gnss_rate=args.gnss_rate, progress=progress)
    except ValueError as err:
        raise UserError(f"{ds.name}: {err}") from None
    summary = nav.summarize(res, ds, outages)
    if args.compare_precision:
        other = "float64" if args.precision == "float32" else "float32"
        res2 = nav.run(
            ds, replace(cfg, precision=other, smooth=False), outages, gnss_rate=args.gnss_rate
        )
        summary["precision_difference"] = nav.precision_difference(res, res2)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    nav.write_solution(res, out / "solution.csv")
    files = ["solution.csv"]
    if res.smoothed is not None:
        nav.write_solution(res, out / "solution_smoothed.csv", smoothed=True)
        files.append("solution_smoothed.csv")
    files += [p.name for p in nav.write_tracks(res, ds, out)]
    if not args.no_plots:
        figs = plots.all_figures(res, ds, summary, out, cfg.denoise is not None)
        summary["figures"] = [p.name for p in figs]
        files += summary["figures"]
    (out / "summary.json").write_text(json.dumps(summary, indent=1) + "\n")
    print(nav.format_summary(summary))
    if cycles is not None:
        from ncu import hil

        print(hil.format_cycles(cycles))
    print(f"wrote {out}/summary.json, " + ", ".join(files))
    return 0 if np.isfinite(res.lat).all() else 1


def _nav_hw(
    args: argparse.Namespace, ds: Any, cfg: Any, outages: list[tuple[float, float]]
) -> tuple[Any, dict[str, Any]]:
    """--hw: the run with ncu_top's cores in the loop (ncu.hil, sim/test_system.py),
    the filter in binary32 and the fixed-point de-noiser as the cores compute."""
    import numpy as np

    from ncu import hil

    if args.smooth or args.compare_precision:
        raise UserError("--hw: --smooth and --compare-precision are software-only")
    if args.hw_record_rate <= 0:
        raise UserError("--hw-record-rate: a positive rate")
    imu_rate = 1.0 / float(np.median(np.diff(ds.imu.t)))
    every = max(1, round(imu_rate / args.hw_record_rate))
    hw_cfg = hil.hw_config(cfg)
    if hw_cfg != cfg:
        print(
            "--hw: the cores compute in binary32 with the fixed-point de-noiser: "
            "precision float32" + (", --denoise-model fixed" if cfg.denoise else ""),
            file=sys.stderr,
        )
    run, cycles = hil.run_hw(hil.HilJob(ds, hw_cfg, list(outages), args.gnss_rate, every, ds.name))
    return run.result, cycles


def _eval(args: argparse.Namespace) -> int:
    from ncu import nav

    ds, _ = load_dataset(args)
    try:
        lengths = tuple(float(x) for x in args.lengths.split(","))
    except ValueError:
        raise UserError(f"--lengths {args.lengths!r}: e.g. 15,20") from None
    if not 0.1 <= args.split <= 0.9:
        raise UserError("--split: a fraction of the data between 0.1 and 0.9")
    plan = nav.EvalPlan(
        lengths=lengths,
        split=args.split,
        mc_step=args.mc_step,
        gnss_rate=args.gnss_rate,
        smooth=not args.no_smooth,
        calibrate=not args.no_calibrate,
    )
    try:
        rep = nav.evaluate(ds, _config(args), plan)
    except ValueError as err:
        raise UserError(f"{ds.name}: {err}") from None
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "eval.json").write_text(json.dumps(rep, indent=1) + "\n")
    print(nav.format_eval(rep))
    print(f"wrote {out}/eval.json")
    return 0


def _allan(args: argparse.Namespace) -> int:
    from ncu import allan, data

    ds, _ = load_dataset(args)
    t0 = float(ds.gnss.t[0])
    until = None if args.until is None else t0 + args.until
    try:
        prof, rep = allan.profile_from_standstills(
            ds, until, name=args.name, min_length=args.min_length
        )
    except ValueError as err:
        raise UserError(f"{ds.name}: {err}") from None
    prof = replace(prof, gyro_vibration=args.gyro_vibration, accel_vibration=args.accel_vibration)
    rep["profile"] = data.profile_settings(prof)
    text = data.toml_text({"profile": data.profile_settings(prof)})
    if args.out:
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        Path(args.out).write_text(
            f"# ncu allan --data {args.data}: from the standstills "
            + ", ".join(f"{a:.1f}+{ln:.1f} s" for a, ln in rep["segments"])
            + "\n"
            + text
        )
    for ch in ("gyro", "accel"):
        for i, a in enumerate(rep[ch]["axes"]):
            print(
                f"{ch} {'xyz'[i]}: random walk {a['random_walk']:.3g}, bias instability "
                f"{a['bias_instability']:.3g} at tau {a['floor_tau_s']:.1f} s"
                + ("" if a["floor_reached"] else " (floor not reached: upper bound)")
            )
    print(text, end="")
    if args.out:
        print(f"wrote {args.out}")
    return 0


def _sim_check(args: argparse.Namespace) -> int:
    from ncu.nav import simcheck

    ok = True
    print("online mounting (MEMS, 2 deg pitch, 3 deg azimuth, 120 s aided, 20 s outage):")
    worst_angle = worst_err = 0.0
    for seed in range(args.seeds):
        c = simcheck.mounting_check(seed)
        worst_angle = max(worst_angle, abs(c.pitch_error_deg), abs(c.azimuth_error_deg))
        worst_err = max(worst_err, c.outage_max_error_m)
        print(
            f"  seed {seed:>2}: pitch error {c.pitch_error_deg:+.3f} deg, azimuth error "
            f"{c.azimuth_error_deg:+.3f} deg, outage max {c.outage_max_error_m:.2f} m"
        )
    ok &= worst_angle < 0.3 and worst_err <= 3.0
    print(f"  worst: {worst_angle:.3f} deg (goal < 0.3), {worst_err:.2f} m (goal <= 3)")
    print("white 1.5 m GNSS noise:")
    for rate in (10.0, 75.0, 100.0):
        for prof in ("tactical", "mems"):
            n = simcheck.noise_check(rate, prof)
            ok &= n.ratio <= 0.6 and n.gated_fraction <= 0.01
            print(
                f"  {rate:>5.0f} Hz {prof:>8}: rms outside {n.rms_outside_m:.3f} m = "
                f"{100 * n.ratio:.0f} % of the raw {n.raw_gnss_rms_m:.3f} m (goal <= 60 %), "
                f"gated {100 * n.gated_fraction:.1f} % (goal <= 1 %), NEES pos "
                f"{n.nees_position:.2f} vel {n.nees_velocity:.2f}"
            )
    print(
        "scale factors (MEMS, gyro z 0.5 %, accelerometers 1 %, prior 1 %, 120 s aided, "
        "20 s outage): 21 against 15 states"
    )
    e_on, e_off, g_err, a_err = [], [], [], []
    for seed in range(args.seeds):
        off = simcheck.scale_factor_check(seed, False)
        on = simcheck.scale_factor_check(seed, True)
        e_on.append(on.outage_max_error_m)
        e_off.append(off.outage_max_error_m)
        g_err.append(on.gyro_scale_est[2] - on.gyro_scale_true[2])
        a_err.append(on.accel_scale_est[0] - on.accel_scale_true[0])
        print(
            f"  seed {seed:>2}: gyro z error {100 * g_err[-1]:+.3f} %, accel x error "
            f"{100 * a_err[-1]:+.3f} %, outage max {on.outage_max_error_m:.2f} m "
            f"(15 states {off.outage_max_error_m:.2f} m)"
        )
    m_on, m_off = sum(e_on) / len(e_on), sum(e_off) / len(e_off)
    better = sum(a < b for a, b in zip(e_on, e_off, strict=True))
    ok &= m_on < m_off
    print(
        f"  mean outage max {m_on:.2f} m with scale factors, {m_off:.2f} m without "
        f"(goal: lower), better on {better} of {len(e_on)} seeds; worst estimate error "
        f"gyro z {100 * max(abs(x) for x in g_err):.3f} %, accel x "
        f"{100 * max(abs(x) for x in a_err):.3f} %"
    )
    print(
        "stop and go (MEMS, 2 deg / 3 deg mounting, 2 cm GNSS at 1 Hz, 15 s outages; "
        "reported, not a goal): mean over the seeds of the outage max and its NEES"
    )
    seeds = range(min(args.seeds, 4))
    for sf, est in ((False, False), (True, False), (True, True)):
        rows = [
            simcheck.stop_and_go_check(seed, scale_errors=sf, scale_factors=est) for seed in seeds
        ]
        label = (
            "scale-factor errors estimated (23 states, prior 1 %)"
            if est
            else "unmodelled scale-factor errors"
            if sf
            else "no scale-factor errors"
        )
        print(f"  {label} ({len(rows)} seeds):")
        for j, (case, start) in enumerate(simcheck.STOP_AND_GO_STARTS):
            cs = [r[j] for r in rows]
            k = len(cs)
            print(
                f"    from {start:5.1f} s, {case:<29}: max "
                f"{sum(c.outage_max_error_m for c in cs) / k:.2f} m, NEES pos "
                f"{sum(c.nees_position for c in cs) / k:.2f} vel "
                f"{sum(c.nees_velocity for c in cs) / k:.2f}"
            )
    print("all goals met" if ok else "GOALS NOT MET")
    return 0 if ok else 1


def _tune(args: argparse.Namespace) -> int:
    from ncu import data
    from ncu.nav import tune

    ds, _ = load_dataset(args)
    try:
        lengths = tuple(float(x) for x in args.lengths.split(","))
        rep = tune.tune(
            ds,
            split=args.split,
            lengths=lengths,
            log=lambda s: print(s, file=sys.stderr, flush=True),
        )
    except ValueError as err:
        raise UserError(str(err)) from None
    print(tune.format_tune(rep))
    print(data.toml_text(rep["settings"]))
    if args.out:
        Path(args.out).parent.mkdir(parents=True, exist_ok=True)
        Path(args.out).write_text(json.dumps(rep, indent=1) + "\n")
    return 0


def _check(args: argparse.Namespace) -> int:
    import math

    from ncu import calibration
    from ncu.nav.evaluate import truncate

    ds, _ = load_dataset(args)
    t0 = float(ds.gnss.t[0])
    span = float(ds.gnss.t[-1] - t0)
    until = 0.5 * span if args.until is None else args.until
    if not 0 < until <= span:
        raise UserError(f"--until {until:g}: between 0 and {span:.1f} s (the GNSS span)")
    head = truncate(ds, t0 + until)
    report = {
        "window_s": [0.0, until],
        "imu_axes": calibration.imu_axes(head),
        "imu_time_offset_residual": calibration.imu_time_offset(head),
        "gnss_velocity_delay_s": calibration.gnss_velocity_delay(head),
        "mounting": calibration.mounting(head),
        "mounting_used": {
            "misalignment_deg": [math.degrees(x) for x in ds.mounting.misalignment],
            "lever_nhc_m": list(ds.mounting.lever_nhc),
            "lever_nhc_vertical_m": ds.mounting.lever_nhc_vertical,
            "lever_gnss_m": list(ds.mounting.lever_gnss),
            "gnss_vel_window_s": ds.gnss_vel_window,
        },
        "innovations_1hz": calibration.innovation_consistency(head, 1.0, constraints=False),
    }
    text = json.dumps(report, indent=1)
    if args.out:
        Path(args.out).mkdir(parents=True, exist_ok=True)
        (Path(args.out) / "check.json").write_text(text + "\n")
    print(text)
    return 0


def _add_source(p: argparse.ArgumentParser, scenario: bool = True) -> None:
    from ncu.simulate import SCENARIOS

    src = p.add_mutually_exclusive_group(required=True)
    if scenario:
        src.add_argument(
            "--scenario",
            choices=sorted(SCENARIOS),
            help="built-in simulated drive (kingston: the thesis setting)",
        )
    src.add_argument(
        "--data",
        metavar="DIR",
        help="data folder: a nav.toml naming its files, or the generic CSV "
        "(imu.csv, gnss.csv, truth.csv) without one (docs/navigation.md)",
    )
    p.add_argument("--config", metavar="FILE", help="settings file instead of DIR/nav.toml")
    p.add_argument(
        "--set",
        action="append",
        metavar="TABLE.KEY=VALUE",
        help="override a nav.toml value (TOML syntax), e.g. imu.time_offset=-0.1",
    )


def _add_filter(p: argparse.ArgumentParser) -> None:
    p.add_argument("--gnss-rate", type=float, metavar="HZ", help="thin the GNSS to this rate")
    p.add_argument("--precision", choices=["float64", "float32"], default="float64")
    p.add_argument("--profile", help="IMU profile name instead of the data set's")
    p.add_argument(
        "--no-mounting-estimate",
        action="store_true",
        help="keep the mounting fixed (no online pitch/azimuth states)",
    )
    p.add_argument(
        "--scale-factors",
        action=argparse.BooleanOptionalAction,
        default=None,
        help="gyro and accelerometer scale-factor states (a 21-state filter, plus the "
        "mounting's); default: nav.toml filter.scale_factors, else off",
    )
    p.add_argument("--denoise", action="store_true", help="wavelet de-noising of the IMU")
    p.add_argument(
        "--denoise-model",
        choices=["float", "fixed"],
        default="float",
        help="float reference or the bit-true model of dwt_db5_pipeline",
    )
    p.add_argument(
        "--denoise-levels",
        metavar="CH=J,...",
        help="levels per channel (wx wy wz fx fy fz; 0 = off); default the "
        "thesis': 3 for wx, wy, fz, 5 for fx, fy, wz",
    )
    p.add_argument(
        "--no-constraints",
        action="store_true",
        help="the plain thesis filter: no NHC / ZUPT pseudo-measurements",
    )
    p.add_argument("--no-gate", action="store_true", help="no GNSS innovation test")


def register(sub: Any) -> None:
    p = sub.add_parser(
        "nav",
        help="GNSS/INS navigation run: solution, figures, summary",
        description="GNSS/INS navigation with the closed-loop Kalman filter "
        "(docs/design.md §5). Outage times are seconds after the first GNSS "
        "epoch.",
    )
    _add_source(p)
    p.add_argument(
        "--outage",
        action="append",
        metavar="T0:LEN",
        help="withhold GNSS for LEN s from T0 (repeatable)",
    )
    p.add_argument(
        "--outage-series",
        action="append",
        metavar="LEN[:T0[:PERIOD[:MARGIN]]]",
        help="outages of LEN s from T0 (40) every PERIOD (3 LEN) s, none in the last MARGIN (30) s",
    )
    _add_filter(p)
    p.add_argument(
        "--smooth",
        action="store_true",
        help="also the RTS smoother (post-processing): summary 'smoothed', solution_smoothed.csv",
    )
    p.add_argument(
        "--compare-precision",
        action="store_true",
        help="also run the other precision and report the position difference",
    )
    p.add_argument("--out", default=str(DEFAULT_OUT), metavar="DIR")
    p.add_argument("--no-plots", action="store_true")
    p.add_argument(
        "--progress",
        action="store_true",
        help="progress bar on stderr (default: only on a terminal)",
    )
    p.add_argument(
        "--hw",
        action="store_true",
        help="hardware in the loop: the run on hdl/ncu_top.v in the cocotb bench "
        "(needs the repository checkout), prints the cycle accounting",
    )
    p.add_argument(
        "--hw-record-rate",
        type=float,
        default=1.0,
        metavar="HZ",
        help="--hw: navigation records on the UART at this rate (default 1; the "
        "IMU rate: every epoch), each 38,400 simulated clocks on the line; "
        "SIM=verilator runs the bench about 20x faster than Icarus",
    )
    p.set_defaults(func=_nav)

    p = sub.add_parser(
        "eval",
        help="evaluation protocol: parameters from the first part, "
        "outages (series + Monte-Carlo over starts) in the rest",
        description="Every parameter the run uses is estimated from the "
        "data before the split (IMU time shift, mounting) or taken from the "
        "data set's settings; outages of each length in the rest: the "
        "series every 3 L and a Monte-Carlo over start times; causal filter "
        "and RTS smoother; NEES of position and velocity.",
    )
    _add_source(p, scenario=False)
    _add_filter(p)
    p.set_defaults(gnss_rate=1.0)
    p.add_argument("--lengths", default="15,20", help="outage lengths [s] (default 15,20)")
    p.add_argument(
        "--split",
        type=float,
        default=0.5,
        help="fraction of the data for the parameters (default 0.5)",
    )
    p.add_argument("--mc-step", type=float, default=5.0, help="Monte-Carlo start step [s]")
    p.add_argument("--no-smooth", action="store_true", help="skip the smoother")
    p.add_argument(
        "--no-calibrate",
        action="store_true",
        help="take time offset and mounting from the settings as they are",
    )
    p.add_argument("--out", default="out/eval", metavar="DIR")
    p.set_defaults(func=_eval)

    p = sub.add_parser(
        "tune",
        help="the settings a standstill cannot measure (vibration factors, process "
        "noise scale, scale-factor states), chosen on the first part only",
        description="Fixed rules (ncu.nav.tune) on outage series in the data before "
        "the split; prints the nav.toml values and every candidate's figures.",
    )
    _add_source(p, scenario=False)
    p.add_argument("--split", type=float, default=0.5, help="fraction used (default 0.5)")
    p.add_argument("--lengths", default="15,20", help="outage lengths [s] (default 15,20)")
    p.add_argument("--out", metavar="FILE", help="also write the report (JSON)")
    p.set_defaults(func=_tune)

    p = sub.add_parser(
        "allan", help="IMU error profile from the Allan deviation of the data's standstills"
    )
    _add_source(p, scenario=False)
    p.add_argument(
        "--until",
        type=float,
        metavar="S",
        help="only standstills before S seconds after the first GNSS epoch",
    )
    p.add_argument("--min-length", type=float, default=5.0, help="shortest standstill [s]")
    p.add_argument("--name", default="allan", help="profile name")
    p.add_argument(
        "--gyro-vibration",
        type=float,
        default=1.0,
        help="white noise per unit of measured gyro spread (default 1)",
    )
    p.add_argument(
        "--accel-vibration",
        type=float,
        default=1.0,
        help="the same for the accelerometers (default 1)",
    )
    p.add_argument("--out", metavar="FILE", help="write the [profile] table (TOML)")
    p.set_defaults(func=_allan)

    p = sub.add_parser(
        "sim-check",
        help="the navigator's goals on simulated drives (online mounting, white GNSS "
        "noise at 10/75/100 Hz, tactical and MEMS)",
    )
    p.add_argument("--seeds", type=int, default=20, help="seeds of the mounting check")
    p.set_defaults(func=_sim_check)

    p = sub.add_parser(
        "nav-check",
        help="check IMU axes, time offset and mounting "
        "against a data set, on the data before a time limit",
    )
    _add_source(p)
    p.add_argument(
        "--until",
        type=float,
        metavar="S",
        help="use the data up to S s after the first GNSS epoch only (default: "
        "the first half; never the evaluated outages)",
    )
    p.add_argument("--out", metavar="DIR", help="also write DIR/check.json")
    p.set_defaults(func=_check)
