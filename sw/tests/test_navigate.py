"""The navigation run: GNSS thinning and outage schedules, causality of the outages,
GNSS integrity against injected faults, and the goals end to end through `ncu nav` on
the simulated kingston drive and the recorded drive_0708 (docs/design.md §5 summary keys).
The evaluation protocol, the smoother and the simulated-drive checks are in
test_evaluation.py."""

import json
import math
from dataclasses import replace

import numpy as np
import pytest
from nav_fixtures import drive, drive_dir  # noqa: F401  (pytest fixtures)

from ncu import calibration, navigate, simulate
from ncu.cli import main
from ncu.imu import DEG, TACTICAL

# rms horizontal error outside the outages of the 15 s series (1 Hz GNSS against the
# 4 Hz RTK epochs between them)
RMS_OUTSIDE_15 = 0.15
SUMMARY_KEYS = {
    "outages",
    "mean_max_horizontal_error_m",
    "rms_horizontal_error_outside_m",
    "precision",
    "realtime_factor",
}
OUTAGE_KEYS = {
    "start",
    "length",
    "max_horizontal_error_m",
    "rms_horizontal_error_m",
    "final_horizontal_error_m",
}


def test_thinning_and_outage_series():
    t = 100.499 + 0.25 * np.arange(2197)
    keep = navigate.thin_mask(t, 1.0)
    assert keep.sum() == 550 and np.allclose(np.diff(t[keep]), 1.0)
    assert navigate.thin_mask(t, None).all()
    span = t[-1] - t[0]  # 549 s, as drive_0708
    s15 = navigate.outage_series(15, span=span)
    s20 = navigate.outage_series(20, span=span)
    assert len(s15) == 11 and len(s20) == 8
    assert [s for s, _ in s15] == [40 + 45 * k for k in range(11)]
    assert s20[-1][0] + 20 <= span - 30 < s20[-1][0] + 60 + 20
    w = navigate.outage_windows(t[0], s15)
    assert navigate.in_windows(t, w).sum() == 11 * 60  # 15 s of 4 Hz epochs each


def _drive_sim(seed=11, duration_scale=1.0, lever_gnss=(0.0, 0.0, 0.0)):
    segs = [
        simulate.Segment(20.0 * duration_scale),
        simulate.Segment(15.0, turn_rate=6 * DEG),
        simulate.Segment(20.0, accel=0.5, grade=2 * DEG),
        simulate.Segment(15.0, turn_rate=-6 * DEG),
        simulate.Segment(20.0, accel=-0.5, grade=0.0),
        simulate.Segment(20.0),
    ]
    return simulate.simulate(
        segs,
        name="sim",
        lat0=math.radians(44.23),
        lon0=math.radians(-76.49),
        h0=90.0,
        speed0=12.0,
        azimuth0=0.0,
        imu_rate=50.0,
        profile=TACTICAL,
        gnss=simulate.GnssNoise(0.3, 0.6, 0.05),
        seed=seed,
        oversample=4,
        lever_gnss=lever_gnss,
        mounting_known=True,
    )


def test_gnss_lever_arm_is_applied():
    """The antenna 1.5 m ahead of and 1.2 m above the IMU (GNSS noise 0.3 m): with the
    lever arm the IMU point stays at the noise level of the fixes; ignoring it puts the
    solution at the antenna, 1.5 m off."""
    ds = _drive_sim(lever_gnss=(0.3, 1.5, 1.2))
    assert ds.mounting.lever_gnss == (0.3, 1.5, 1.2)

    def rms(mounting):
        res = navigate.run(replace(ds, mounting=mounting), navigate.NavConfig())
        t, dn, de, _ = navigate.horizontal_errors(res, ds)
        late = t > ds.gnss.t[0] + 20.0
        return float(np.sqrt(np.mean(dn[late] ** 2 + de[late] ** 2)))

    assert rms(ds.mounting) < 0.35
    assert rms(replace(ds.mounting, lever_gnss=(0.0, 0.0, 0.0))) > 1.2


def test_outages_are_causal():
    """Nothing at or after an outage's start changes the solution before its end: the
    GNSS from t0 on is replaced by garbage and the solution up to the end of the outage
    is bit for bit the same; garbage before t0 does change it."""
    ds = simulate.kingston()
    cfg = navigate.NavConfig(gate=False)
    base = navigate.run(ds, cfg, [(10.0, 20.0)])
    g = ds.gnss
    late = g.t >= g.t[0] + 10.0
    bad = replace(
        g, lat=np.where(late, g.lat + 1e-3, g.lat), v=np.where(late[:, None], g.v + 5.0, g.v)
    )
    res = navigate.run(replace(ds, gnss=bad), cfg, [(10.0, 20.0)])
    upto = base.t < g.t[0] + 30.0
    assert upto.sum() > 2000
    assert np.array_equal(res.lat[upto], base.lat[upto])
    assert np.array_equal(res.v[upto], base.v[upto])
    assert not np.array_equal(res.lat[~upto], base.lat[~upto])
    early = (g.t > g.t[0] + 5.0) & (g.t < g.t[0] + 10.0)
    bad2 = replace(g, lat=np.where(early, g.lat + 1e-6, g.lat))
    res2 = navigate.run(replace(ds, gnss=bad2), cfg, [(10.0, 20.0)])
    assert not np.array_equal(res2.lat[upto], base.lat[upto])


def test_gnss_integrity_rejects_injected_faults():
    """Multipath-like position jumps (15 m, one and two epochs) and velocity spikes
    (3 m/s) in otherwise good 1 Hz GNSS: the gate rejects them (counted), the solution
    stays within 0.5 m of the truth; without the gate it is pulled metres away. A
    lasting 20 m jump with consistent velocity (a wrong fix, 8 s) stays rejected."""
    ds = _drive_sim()
    g = ds.gnss
    rel = g.t - g.t[0]
    jump = np.isin(np.round(rel), [40, 60, 61, 85])
    spike = np.isin(np.round(rel), [50, 95])
    m_per_rad = 6.37e6
    bad = replace(
        g,
        lat=np.where(jump, g.lat + 15.0 / m_per_rad, g.lat),
        v=np.where(spike[:, None], g.v + [3.0, -2.0, 0.0], g.v),
    )
    dsb = replace(ds, gnss=bad)
    gated = navigate.run(dsb, navigate.NavConfig())
    st = gated.stats
    assert st["gnss_rejected_pos"] + st["gnss_deweighted_pos"] >= 4
    assert st["gnss_rejected_vel"] + st["gnss_deweighted_vel"] >= 2
    assert st["gnss_rejected_pos"] >= 3 and st["gnss_rejected_vel"] >= 1
    t, dn, de, _ = navigate.horizontal_errors(gated, ds)
    after = t > g.t[0] + 30.0  # converged; the faults are at 40..95 s
    assert np.max(np.hypot(dn, de)[after]) < 0.5
    open_ = navigate.run(dsb, navigate.NavConfig(gate=False))
    t, dn, de, _ = navigate.horizontal_errors(open_, ds)
    assert np.max(np.hypot(dn, de)[t > g.t[0] + 30.0]) > 3.0
    # a lasting jump (8 s) with consistent velocity: a wrong fix, rejected throughout
    last = (rel >= 100) & (rel < 108)
    dsl = replace(ds, gnss=replace(g, lat=np.where(last, g.lat + 20.0 / m_per_rad, g.lat)))
    res = navigate.run(dsl, navigate.NavConfig())
    assert res.stats["gnss_rejected_pos"] == 8 and res.stats["gnss_resets"] == 0
    t, dn, de, _ = navigate.horizontal_errors(res, ds)
    assert np.max(np.hypot(dn, de)[t > g.t[0] + 30.0]) < 0.5


def test_gnss_gate_resets_an_overconfident_filter_after_an_outage():
    """A MEMS-grade IMU run with a far too optimistic noise model through a 40 s
    outage: after it, position and velocity both fail the test; after max_rejections
    epochs the filter resets instead of locking itself out."""
    segs = [
        simulate.Segment(30.0),
        simulate.Segment(20.0, turn_rate=5 * DEG),
        simulate.Segment(20.0, accel=0.4),
        simulate.Segment(30.0),
    ]
    ds = simulate.simulate(
        segs,
        name="sim",
        lat0=math.radians(44.23),
        lon0=math.radians(-76.49),
        h0=90.0,
        speed0=12.0,
        azimuth0=0.0,
        imu_rate=50.0,
        profile=simulate.MEMS,
        gnss=simulate.GnssNoise(0.3, 0.6, 0.05),
        seed=5,
        oversample=4,
        mounting_known=True,
    )
    # a navigation-grade noise model: 100x too optimistic for this IMU
    optimistic = replace(
        TACTICAL,
        name="optimistic",
        gyro_bias=0.01 * DEG / 3600,
        accel_bias=10e-6 * 9.8,
        gyro_gm_sd=0.005 * DEG / 3600,
        accel_gm_sd=1e-6 * 9.8,
    )
    res = navigate.run(
        ds, navigate.NavConfig(profile=optimistic, constraints=False), [(30.0, 40.0)]
    )
    t_end = ds.gnss.t[0] + 70.0
    acts = [e[3] for e in res.stats["gate_log"] if e[1] == "pos" and e[0] >= t_end]
    assert acts[:4] == ["rejected"] * 3 + ["reset"], res.stats["gate_log"]
    t, dn, de, _ = navigate.horizontal_errors(res, ds)
    assert np.hypot(dn, de)[t < ds.gnss.t[0] + 70.0].max() > 10.0  # the outage hurt
    # recovered: metres between the 1 Hz fixes (the optimistic model tracks this IMU's
    # biases badly), not the tens of metres of a filter that locked the GNSS out
    assert np.hypot(dn, de)[t > ds.gnss.t[0] + 85.0].max() < 3.0


def _nav(args, tmp_path, name):
    out = tmp_path / name
    assert main(["nav", *args, "--out", str(out)]) == 0
    return json.loads((out / "summary.json").read_text()), out


def test_cli_kingston_tactical_goal_and_outputs(tmp_path, capsys):
    """`ncu nav --scenario kingston` (what make nav runs): the horizontal error after the
    20 s outage <= 20 m (thesis requirement; the thesis reached 31.7 m); every output."""
    s, out = _nav(["--scenario", "kingston"], tmp_path, "k")
    assert SUMMARY_KEYS <= set(s) and all(OUTAGE_KEYS <= set(o) for o in s["outages"])
    assert [(o["start"], o["length"]) for o in s["outages"]] == [(10.0, 20.0)]
    assert s["error_reference"] == "truth" and s["precision"] == "float64"
    final = s["outages"][0]["final_horizontal_error_m"]
    assert final <= 20.0
    assert s["outages"][0]["max_horizontal_error_m"] >= final
    printed = capsys.readouterr().out
    assert "mean max horizontal error" in printed and "kingston" in printed
    lines = (out / "solution.csv").read_text().splitlines()
    assert lines[0] == ",".join(navigate.SOLUTION_COLUMNS)
    assert navigate.SOLUTION_COLUMNS[-6:] == ("sdN", "sdE", "sdU", "sdvE", "sdvN", "sdvU")
    sds = np.array([[float(x) for x in ln.split(",")[-6:]] for ln in lines[1:]])
    assert np.all(sds > 0) and np.all(np.isfinite(sds))
    # the position sd grows through the 20 s outage (rows ~10..30 s after the start)
    n = len(sds)
    assert sds[int(0.95 * n * 30 / 40), 0] > 3 * sds[int(n * 9 / 40), 0]
    for name in ("track.kml", "track.gpx"):
        assert (out / name).stat().st_size > 2000
    for fig in ("trajectory.png", "position_error.png", "velocity.png", "attitude.png"):
        assert (out / fig).stat().st_size > 20000
    # the MEMS profile runs too (reported, bound loose: it is the worse sensor)
    sm, _ = _nav(["--scenario", "kingston-mems", "--no-plots"], tmp_path, "km")
    assert sm["outages"][0]["final_horizontal_error_m"] < 50.0


def test_cli_bad_options(tmp_path, capsys):
    assert main(["nav", "--scenario", "kingston", "--outage", "10", "--out", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "T0:LEN" in err[0]
    assert (
        main(
            [
                "nav",
                "--scenario",
                "kingston",
                "--outage",
                "5:20",
                "--outage",
                "10:5",
                "--out",
                str(tmp_path),
            ]
        )
        == 2
    )
    assert "overlap" in capsys.readouterr().err


def test_cli_denoise_writes_the_signal_figure(tmp_path):
    s, out = _nav(
        [
            "--scenario",
            "kingston",
            "--denoise",
            "--denoise-model",
            "fixed",
            "--denoise-levels",
            "wz=4",
        ],
        tmp_path,
        "kd",
    )
    assert "denoise.png" in s["figures"] and (out / "denoise.png").stat().st_size > 20000
    assert s["outages"][0]["final_horizontal_error_m"] <= 20.0


@pytest.fixture(scope="module")
def drive15(tmp_path_factory, drive_dir):  # noqa: F811
    tmp = tmp_path_factory.mktemp("d15")
    return _nav(
        [
            "--data",
            str(drive_dir),
            "--gnss-rate",
            "1",
            "--outage-series",
            "15",
            "--compare-precision",
            "--smooth",
        ],
        tmp,
        "d15",
    )[0]


def test_drive_15s_outages_goal(drive15):
    """The goal series over the whole drive (1 Hz GNSS, 15 s outages from 40 s every
    45 s) with the drive's nav.toml, whose values were derived from its first half (so
    the first six outages are in the calibration data; test_evaluation.py has the
    out-of-sample protocol): causal <= 2.5 m, smoother <= 0.5 m."""
    s = drive15
    assert len(s["outages"]) == 11 and all(o["length"] == 15 for o in s["outages"])
    assert [o["start"] for o in s["outages"]] == [40.0 + 45 * k for k in range(11)]
    assert s["error_reference"] == "gnss_fixed"
    # every withheld 4 Hz RTK-fixed epoch (60 per outage, minus 8 float ones in the first)
    assert sum(o["reference_epochs"] for o in s["outages"]) >= 11 * 60 - 8
    assert s["mean_max_horizontal_error_m"] <= 2.5
    assert s["rms_horizontal_error_outside_m"] < RMS_OUTSIDE_15
    assert s["smoothed"]["mean_max_horizontal_error_m"] <= 0.5
    assert s["smoothed"]["rms_horizontal_error_outside_m"] < 0.05
    assert s["settings"] == "nav.toml" and s["defaults"] == []
    assert s["profile"] == "drive_0708-allan" and s["states"] == 17
    # clean RTK data: the integrity test never fires, no reset
    g = s["gnss"]
    assert g["gnss_rejected_pos"] == g["gnss_rejected_vel"] == g["gnss_resets"] == 0
    assert s["gnss"]["gnss_used"] + s["gnss"]["gnss_withheld"] < 2197 * 0.6  # 1 Hz
    # float32 (the embedded target) against float64: thesis 3.8 cm
    assert s["precision_difference"]["max_horizontal_m"] < 0.038


def test_drive_20s_outages_goal(drive_dir, tmp_path):  # noqa: F811
    s, _ = _nav(
        [
            "--data",
            str(drive_dir),
            "--gnss-rate",
            "1",
            "--outage-series",
            "20",
            "--no-plots",
            "--smooth",
        ],
        tmp_path,
        "d20",
    )
    assert len(s["outages"]) == 8
    assert s["mean_max_horizontal_error_m"] <= 5.0
    assert s["rms_horizontal_error_outside_m"] < 0.5
    assert s["smoothed"]["mean_max_horizontal_error_m"] <= 1.2


def test_drive_plain_thesis_filter_and_denoise(drive, drive15):  # noqa: F811
    """The land-vehicle constraints are what bridges the outages: the plain thesis
    filter (GNSS updates only) is worse on the same outages; wavelet de-noising with the
    thesis' levels runs on the drive (figures reported, not a goal)."""
    outs = navigate.outage_series(15, span=float(drive.gnss.t[-1] - drive.gnss.t[0]))
    plain = navigate.summarize(
        navigate.run(drive, navigate.NavConfig(constraints=False), outs, gnss_rate=1.0), drive, outs
    )
    assert plain["mean_max_horizontal_error_m"] > 1.5 * drive15["mean_max_horizontal_error_m"]
    den = navigate.run(drive, navigate.NavConfig(denoise=navigate.Denoise()), outs, 1.0)
    sd = navigate.summarize(den, drive, outs)
    assert np.isfinite(den.lat).all() and sd["mean_max_horizontal_error_m"] < 6.0
    assert not np.allclose(den.imu_w, drive.imu.w)


def test_drive_mounting_calibration_matches_the_configuration(drive):  # noqa: F811
    """nav.toml's mounting came from the first half; the second half, which it never
    saw, agrees (and the lateral residual stays small in both)."""
    cal = calibration.mounting(drive)
    used = drive.mounting
    for part in ("first_half", "second_half", "all"):
        c = cal[part]
        assert c["pitch_deg"] == pytest.approx(np.degrees(used.misalignment[1]), abs=0.1)
        assert c["azimuth_deg"] == pytest.approx(np.degrees(used.misalignment[2]), abs=0.25)
        assert c["lever_nhc_m"][1] == pytest.approx(used.lever_nhc[1], abs=0.05)
        assert c["lever_nhc_vertical_m"][1] == pytest.approx(used.lever_nhc_vertical[1], abs=0.2)
        assert c["lateral_residual_mps"] < 0.07


def test_cli_progress_bar_on_request(tmp_path, capsys):
    _nav(["--scenario", "kingston", "--no-plots", "--progress"], tmp_path, "kp")
    err = capsys.readouterr().err
    assert "nav [" in err and "%" in err and err.endswith("\n")
    _nav(["--scenario", "kingston", "--no-plots"], tmp_path, "kq")  # not a terminal
    assert "nav [" not in capsys.readouterr().err
