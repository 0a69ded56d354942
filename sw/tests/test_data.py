"""Data readers: the generic CSV format (round trip, bad input named by file and line),
nav.toml (keys, axes, units, overrides, defaults, unknown layouts), the drive_0708 files
as its nav.toml describes them (time tags, axes, units, the installation checks), the
RTKLIB and NMEA GNSS formats, KML/GPX output."""

import json
import math

import numpy as np
import pytest
from nav_fixtures import drive, drive_dir  # noqa: F401  (pytest fixtures)

from ncu import calibration, data, simulate
from ncu.cli import main
from ncu.imu import DEG


def _write(path, text):
    path.write_text(text)
    return path


@pytest.fixture
def generic(tmp_path):
    ds = simulate.kingston()
    data.write_generic(ds, tmp_path / "set")
    return ds, tmp_path / "set"


def test_generic_round_trip(generic):
    ds, folder = generic
    back = data.read_generic(folder)
    assert np.allclose(back.imu.t, ds.imu.t) and np.allclose(back.imu.w, ds.imu.w, rtol=1e-8)
    assert np.allclose(back.gnss.lat, ds.gnss.lat, atol=1e-12)
    assert np.allclose(back.gnss.v, ds.gnss.v, atol=1e-9)
    assert np.allclose(back.truth.rpy, ds.truth.rpy, atol=1e-9)
    assert back.mounting == ds.mounting and back.profile == ds.profile
    assert back.estimate_mounting == ds.estimate_mounting and back.source == "nav.toml"
    assert back.scale_factors == ds.scale_factors
    assert back.process_noise_scale == ds.process_noise_scale


def test_generic_optional_gnss_columns_may_be_empty(tmp_path):
    _write(tmp_path / "imu.csv", "t,wx,wy,wz,fx,fy,fz\n0.01,0,0,0,0,0,9.8\n0.02,0,0,0,0,0,9.8\n")
    _write(tmp_path / "gnss.csv", "t,lat,lon,h,vE,vN,vU,sd_pos,sd_vel\n0,44,-76,90,,,,,\n")
    ds = data.read_generic(tmp_path)
    assert np.isnan(ds.gnss.v).all() and np.isnan(ds.gnss.sd_pos).all()
    assert ds.gnss.lat[0] == pytest.approx(math.radians(44))


@pytest.mark.parametrize(
    "name,text,line,words",
    [
        ("imu.csv", "t,wx,wy,wz,fx,fy\n0,0,0,0,0,0\n", 1, "missing column(s) fz"),
        (
            "imu.csv",
            "t,wx,wy,wz,fx,fy,fz\n0,0,0,0,0,0,9\n0.01,0,0,0,0,0,9\n0.005,0,0,0,0,0,9\n",
            4,
            "not increasing",
        ),
        ("imu.csv", "t,wx,wy,wz,fx,fy,fz\n0,0,0,0,0,0,9\n0.01,0,nan,0,0,0,9\n", 3, "NaN"),
        ("imu.csv", "t,wx,wy,wz,fx,fy,fz\n0,0,0,0,0,0,9\n0.01,0,0,0,0,,9\n", 3, "empty value"),
        ("imu.csv", "t,wx,wy,wz,fx,fy,fz\n0,0,0,0,0,0,9\n0.01,0,0,x,0,0,9\n", 3, "not a number"),
        ("gnss.csv", "t,lat,lon,h,vE,vN,vU,sd_pos,sd_vel\n0,95,0,0,,,,,\n", 2, "out of range"),
    ],
)
def test_generic_bad_input_names_file_and_line(tmp_path, name, text, line, words):
    _write(tmp_path / "imu.csv", "t,wx,wy,wz,fx,fy,fz\n0,0,0,0,0,0,9.8\n")
    _write(tmp_path / "gnss.csv", "t,lat,lon,h,vE,vN,vU,sd_pos,sd_vel\n0,44,-76,90,,,,,\n")
    _write(tmp_path / name, text)
    with pytest.raises(data.DataError) as err:
        data.load(tmp_path)
    assert f"{name}:{line}:" in str(err.value) and words in str(err.value)


def test_folder_that_is_not_a_data_set(tmp_path, capsys):
    (tmp_path / "readme.txt").write_text("nothing here")
    with pytest.raises(data.DataError, match="not a data set"):
        data.load(tmp_path)
    # the command line prints one line naming the folder, exit status 2, no traceback
    assert main(["nav", "--data", str(tmp_path), "--out", str(tmp_path / "o")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and str(tmp_path) in err[0] and "not a data set" in err[0]
    assert main(["nav", "--data", str(tmp_path / "missing")]) == 2
    assert "not a folder" in capsys.readouterr().err


def test_drive_native_reader(drive):  # noqa: F811
    assert len(drive.imu) == 54860 and len(drive.gnss) == 2197
    assert np.sum(drive.gnss.quality == data.Q_FIX) == 2189
    assert np.all(np.diff(drive.imu.t) > 0)
    # IMU clock against the logger: the lower envelope of the arrival times
    assert drive.notes["imu_clock_drift_ppm"] == pytest.approx(12.6, abs=1.0)
    assert drive.notes["imu_clock_offset_s"] == pytest.approx(0.130, abs=0.005)
    # about 100 Hz, GNSS at 4 Hz, both inside the same GPS week seconds
    assert np.median(np.diff(drive.imu.t)) == pytest.approx(0.010, abs=1e-3)
    assert np.median(np.diff(drive.gnss.t)) == pytest.approx(0.25, abs=1e-6)
    assert drive.imu.t[0] - drive.gnss.t[0] == pytest.approx(3.35 - 0.240 + 0.13, abs=0.02)
    # every value from nav.toml: nothing defaulted
    assert drive.source == "nav.toml" and drive.defaults == ()
    assert drive.gnss_vel_window == 0.25 and drive.estimate_mounting
    assert drive.gnss.sd_pos[0] == pytest.approx([0.0099, 0.0099, 0.01], abs=1e-4)
    assert np.degrees(drive.gnss.lat).mean() == pytest.approx(40.1, abs=0.05)


def test_drive_axes_time_offset_and_velocity_window(drive):  # noqa: F811
    """The installation the reader assumes, verified on the data."""
    axes = calibration.imu_axes(drive)
    still = axes["standstills"]
    assert len(still) >= 3
    for s in still:  # gravity on +z (up), tilted by mounting + road slope only
        assert s["f_mean"][2] > 9.5 and s["tilt_from_z_deg"] < 12.0
        assert s["norm_over_g"] == pytest.approx(1.0139, abs=0.002)  # z scale/bias 1.4 %
    assert axes["forward_corr"] > 0.8 and axes["lateral_corr"] > 0.9
    assert axes["yaw_corr"] > 0.99
    lag = calibration.imu_time_offset(drive)
    for part in lag.values():  # stamps right to 15 ms
        assert abs(part["lag_s"]) < 0.015 and part["corr"] > 0.98
    # the receiver's velocity is the mean over its 0.25 s epoch: delayed by half of it
    assert calibration.gnss_velocity_delay(drive) == pytest.approx(0.125, abs=0.01)
    assert drive.gnss_vel_window == 0.25


def test_nav_check_command(drive_dir, tmp_path, capsys):  # noqa: F811
    """`ncu nav-check` prints (and writes) the installation checks on the data before
    its limit (default: the first half) only; the drive's configured mounting (derived
    there) agrees with what it estimates, the filter is not optimistic."""
    assert main(["nav-check", "--data", str(drive_dir), "--out", str(tmp_path)]) == 0
    rep = json.loads((tmp_path / "check.json").read_text())
    assert json.loads(capsys.readouterr().out) == rep
    assert rep["window_s"] == [0.0, pytest.approx(274.5, abs=0.01)]
    used = rep["mounting_used"]
    est = rep["mounting"]["all"]
    assert est["pitch_deg"] == pytest.approx(used["misalignment_deg"][1], abs=0.1)
    assert est["azimuth_deg"] == pytest.approx(used["misalignment_deg"][2], abs=0.1)
    assert rep["gnss_velocity_delay_s"] == pytest.approx(used["gnss_vel_window_s"] / 2, abs=0.01)
    inn = rep["innovations_1hz"]
    assert inn["epochs"] > 200 and 0.5 < inn["mean_nis"] < 6.0
    assert main(["nav-check", "--data", str(drive_dir), "--until", "900"]) == 2
    assert "--until 900" in capsys.readouterr().err


# -- nav.toml -------------------------------------------------------------------------


def _tiny_generic(folder):
    folder.mkdir(parents=True, exist_ok=True)
    _write(folder / "imu.csv", "t,wx,wy,wz,fx,fy,fz\n0,0,0,0,0,0,9.8\n0.01,0,0,0,0,0,9.8\n")
    _write(folder / "gnss.csv", "t,lat,lon,h,vE,vN,vU,sd_pos,sd_vel\n0,44,-76,90,,,,,\n")
    return folder


def test_generic_without_nav_toml_states_its_defaults(tmp_path):
    ds = data.load(_tiny_generic(tmp_path / "g"))
    assert ds.source == "defaults" and ds.profile == "mems-generic"
    text = " | ".join(ds.defaults)
    for key in (
        "profile: mems-generic",
        "lever_gnss",
        "misalignment_deg",
        "time_offset",
        "velocity_window",
        "imu.axes",
    ):
        assert key in text
    assert ds.estimate_mounting and ds.mounting_sd == pytest.approx((5 * DEG, 5 * DEG))


def test_nav_toml_columns_units_axes_offset(tmp_path):
    """A headerless IMU file in deg/s and g with its own column names, axes permuted,
    a time offset: read into body axes and SI as nav.toml says."""
    f = tmp_path / "set"
    f.mkdir()
    _write(f / "raw.txt", "1000,0.5,0,0,0.1,0.2,1.0\n1010,0.5,0,0,0.1,0.2,1.0\n")
    _write(f / "gnss.csv", "t,lat,lon,h,vE,vN,vU,sd_pos,sd_vel\n1,44,-76,90,,,,,\n")
    _write(
        f / "nav.toml",
        """
name = "custom"
[imu]
file = "raw.txt"
columns = ["tick", "gx", "gy", "gz", "ax", "ay", "az"]
time = "tick"
time_unit = "ms"
gyro = ["gx", "gy", "gz"]
accel = ["ax", "ay", "az"]
gyro_unit = "deg/s"
accel_unit = "g"
axes = ["y", "-x", "z"]
time_offset = -0.5
[mounting]
lever_gnss = [0.1, 0.2, 0.3]
misalignment_deg = [0, 1, -2]
estimate = false
[profile]
name = "tactical"
""",
    )
    ds = data.load(f)
    assert ds.name == "custom" and ds.profile == "tactical" and not ds.estimate_mounting
    assert ds.imu.t == pytest.approx([0.5, 0.51])
    # body x = sensor y, body y = -sensor x
    assert ds.imu.w[0] == pytest.approx([0.0, -0.5 * DEG, 0.0])
    assert ds.imu.f[0] == pytest.approx(np.array([0.2, -0.1, 1.0]) * 9.80665)
    assert ds.mounting.misalignment == pytest.approx((0.0, 1 * DEG, -2 * DEG))
    assert ds.defaults == ("gnss.velocity_window: 0 s (instantaneous velocity)",)
    # command-line overrides (TOML values)
    ds2 = data.load(f, data.parse_override("imu.time_offset=0.25"))
    assert ds2.imu.t == pytest.approx([1.25, 1.26]) and ds2.source == "nav.toml + overrides"


@pytest.mark.parametrize(
    "text,words",
    [
        ("[imu]\ntime_ofset = 1\n", "unknown key 'imu.time_ofset'"),
        ("[vehicle]\nx = 1\n", "unknown table [vehicle]"),
        ('[imu]\naxes = ["x", "x", "z"]\n', "not a right-handed rotation"),
        ('[imu]\naxes = ["y", "x", "z"]\n', "not a right-handed rotation"),
        ('[imu]\ngyro_unit = "rpm"\n', "unknown unit"),
        ("[mounting]\nlever_gnss = [1, 2]\n", "needs 3 numbers"),
        ("[mounting]\nestimate = 1\n", "must be a bool"),
        ('[profile]\nname = "nope"\n', "unknown IMU profile 'nope'"),
        ("[profile]\ngyro_arw = 1e-4\n", "[profile]"),
        ('[gnss]\nformat = "ubx"\n', "gnss.format 'ubx'"),
        ("imu = 3 =\n", "not valid TOML"),
    ],
)
def test_nav_toml_errors_name_the_key(tmp_path, text, words):
    f = _tiny_generic(tmp_path / "g")
    _write(f / "nav.toml", text)
    with pytest.raises(data.DataError) as err:
        data.load(f)
    assert "nav.toml" in str(err.value) and words in str(err.value)


def test_unknown_layout_is_an_error(tmp_path, capsys):
    """Files that look like the drive's but no nav.toml: not guessed, an error."""
    f = tmp_path / "native"
    f.mkdir()
    _write(f / "imu_1.csv", "0.1,0,1,0,0,0,1\n")
    _write(f / "gnss_1.pos", "% nothing\n")
    with pytest.raises(data.DataError, match="no known layout"):
        data.load(f)
    assert main(["nav", "--data", str(f), "--out", str(tmp_path / "o")]) == 2
    assert "no known layout" in capsys.readouterr().err


# -- formats --------------------------------------------------------------------------


def _nmea(body):
    cs = 0
    for ch in body:
        cs ^= ord(ch)
    return f"${body}*{cs:02X}"


def test_rtklib_pos_and_nmea_gnss_formats(tmp_path):
    """The same two fixes as RTKLIB .pos and as NMEA (GGA + RMC, GGA + VTG + GST):
    positions, ellipsoidal heights, velocities, sds and fix quality."""
    f = _tiny_generic(tmp_path / "g")
    (f / "gnss.csv").unlink()
    hdr = "%  GPST latitude(deg) longitude(deg) height(m) Q ns sdn sde sdu sdne sdeu sdun age ratio"
    pos = [
        hdr,
        "2025/07/08 19:34:18.000 40.5000000 -105.2500000 1601.000 1 21 0.01 0.02 0.03 0 0 0 0 0",
        "2025/07/08 19:34:19.000 40.5000100 -105.2500000 1601.500 2 21 0.1 0.1 0.2 0 0 0 0 0",
    ]
    _write(f / "sol.pos", "\n".join(pos) + "\n")
    _write(f / "nav.toml", '[gnss]\nfile = "sol.pos"\nformat = "rtklib-pos"\n')
    g = data.load(f).gnss
    assert len(g) == 2 and g.quality.tolist() == [data.Q_FIX, data.Q_FLOAT]
    assert np.degrees(g.lat[0]) == pytest.approx(40.5) and g.h[1] == pytest.approx(1601.5)
    assert g.sd_pos[0] == pytest.approx([0.02, 0.01, 0.03]) and np.isnan(g.v).all()
    assert np.diff(g.t)[0] == pytest.approx(1.0)
    # NMEA: UTC 19:33:00 + 18 s = GPST 19:33:18; lat 40 deg 30' N = 40.5
    lines = [
        _nmea("GPGGA,193300.00,4030.0000,N,10515.0000,W,4,12,0.8,1580.0,M,21.0,M,,"),
        _nmea("GPRMC,193300.00,A,4030.0000,N,10515.0000,W,10.0,90.0,080725,,,D"),
        _nmea("GNGGA,193301.00,4030.0006,N,10515.0000,W,1,12,1.5,1580.5,M,21.0,M,,"),
        _nmea("GNVTG,0.0,T,,M,10.0,N,18.52,K,A"),
        _nmea("GNGST,193301.00,1.0,0.5,0.4,0.0,0.6,0.7,1.9"),
    ]
    _write(f / "log.nmea", "\n".join(lines) + "\n")
    _write(f / "nav.toml", '[gnss]\nfile = "log.nmea"\nformat = "nmea"\n')
    g2 = data.load(f).gnss
    assert len(g2) == 2 and g2.quality.tolist() == [data.Q_FIX, data.Q_SINGLE]
    assert np.degrees(g2.lat) == pytest.approx([40.5, 40.5 + 0.0006 / 60])
    assert np.degrees(g2.lon[0]) == pytest.approx(-105.25)
    assert g2.h == pytest.approx([1601.0, 1601.5])
    # RMC: 10 kn east; VTG: 18.52 km/h north
    assert g2.v[0, :2] == pytest.approx([10 * 1852 / 3600, 0.0], abs=1e-9)
    assert g2.v[1, :2] == pytest.approx([0.0, 18.52 / 3.6], abs=1e-9)
    assert np.isnan(g2.v[:, 2]).all()
    assert g2.sd_pos[0] == pytest.approx([0.8 * 2, 0.8 * 2, 3.2])  # HDOP x 2 m
    assert g2.sd_pos[1] == pytest.approx([0.7, 0.6, 1.9])  # GST
    assert (g.t[0] - g2.t[0]) == pytest.approx(60.0)  # same week
    bad = lines[0][:-2] + "00"
    _write(f / "log.nmea", bad + "\n")
    with pytest.raises(data.DataError, match="log.nmea:1: NMEA checksum"):
        data.load(f)


def test_kml_and_gpx_tracks(tmp_path):
    import xml.etree.ElementTree as ET

    from ncu import formats

    t = np.arange(0.0, 10.0, 0.01)
    lat = np.radians(44.0 + 1e-5 * t)
    lon = np.radians(-76.0 + 0 * t)
    h = 90.0 + 0 * t
    formats.write_kml(tmp_path / "a.kml", t, lat, lon, h, name="a & b")
    formats.write_gpx(tmp_path / "a.gpx", t + 100.0, lat, lon, h, week=2374)
    k = ET.parse(tmp_path / "a.kml").getroot()
    ns = {"k": "http://www.opengis.net/kml/2.2"}
    coords = k.find(".//k:coordinates", ns).text.split()
    assert len(coords) == 50 and coords[0] == "-76.000000000,44.000000000,90.000"
    gx = ET.parse(tmp_path / "a.gpx").getroot()
    pts = gx.findall(".//{http://www.topografix.com/GPX/1/1}trkpt")
    assert len(pts) == 50 and float(pts[-1].get("lat")) == pytest.approx(44.0 + 9.8e-5)
    # GPS week 2374, 100 s of week, minus 18 leap seconds: Sunday 2025-07-06 00:01:22 UTC
    assert pts[0][1].text == "2025-07-06T00:01:22.000Z"
