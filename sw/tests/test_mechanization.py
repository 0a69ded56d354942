"""Strapdown mechanization against closed forms: a stationary IMU stays put (ideal) or
drifts as its noise implies, a straight run at constant speed, a constant-rate turn,
the float32 precision problem of thesis §4.1.1, and the 2D mechanization."""

import math
from dataclasses import replace

import numpy as np
import pytest

from ncu import attitude, earth, imu
from ncu.mechanization import NavState, NavState2D, Strapdown, mechanize_2d, mechanize_3d
from ncu.simulate import Segment, ideal_imu, trajectory

LAT0, LON0, H0 = math.radians(44.2312), math.radians(-76.486), 93.0


def _run(segments, speed0, azimuth0, rate=100.0, dtype=np.float64, oversample=8):
    traj, kin = trajectory(
        segments,
        lat0=LAT0,
        lon0=LON0,
        h0=H0,
        speed0=speed0,
        azimuth0=azimuth0,
        rate=rate,
        oversample=oversample,
    )
    w, f = ideal_imu(traj, kin, oversample)
    q0 = attitude.quat_from_euler(*traj.rpy[0])
    s0 = NavState(LAT0, LON0, H0, traj.v[0], q0)
    return traj, mechanize_3d(s0, w, f, 1.0 / rate, dtype=dtype)


def _horizontal(a_lat, a_lon, b_lat, b_lon):
    m, n = earth.radii(b_lat)
    return math.hypot((a_lat - b_lat) * (m + H0), (a_lon - b_lon) * (n + H0) * math.cos(b_lat))


def test_stationary_ideal_imu_stays_put():
    traj, end = _run([Segment(60.0)], 0.0, 0.3)
    assert np.allclose(traj.v, 0.0) and traj.lat[-1] == LAT0
    assert _horizontal(end.lat, end.lon, LAT0, LON0) < 1e-3
    assert abs(end.h - H0) < 1e-3 and np.linalg.norm(end.v) < 1e-4
    # the attitude stays too: Earth rate sensed and removed exactly
    r, p, a = attitude.euler_from_quat(end.q)
    assert abs(a - 0.3) < 1e-7 and abs(r) < 1e-7 and abs(p) < 1e-7


def test_stationary_imu_drifts_as_its_noise_implies():
    """White noise only (VRW, ARW): the horizontal error after t has variance per axis
    VRW^2 t^3/3 (velocity random walk) + g^2 ARW^2 t^5/20 (tilt random walk)."""
    rate, t_end, runs = 100.0, 30.0, 20
    prof = imu.ImuProfile(
        "white",
        gyro_arw=1e-4,
        accel_vrw=0.01,
        gyro_bias=0,
        accel_bias=0,
        gyro_gm_sd=0,
        gyro_gm_tau=1.0,
        accel_gm_sd=0,
        accel_gm_tau=1.0,
    )
    traj, kin = trajectory(
        [Segment(t_end)],
        lat0=LAT0,
        lon0=LON0,
        h0=H0,
        speed0=0.0,
        azimuth0=0.0,
        rate=rate,
        oversample=1,
    )
    w0, f0 = ideal_imu(traj, kin, 1)
    rng = np.random.default_rng(1234)
    err = []
    for _ in range(runs):
        w, f, _ = imu.add_errors(w0, f0, rate, prof, rng)
        end = mechanize_3d(
            NavState(LAT0, LON0, H0, np.zeros(3), np.array([1.0, 0, 0, 0])), w, f, 1.0 / rate
        )
        m, n = earth.radii(LAT0)
        err += [(end.lat - LAT0) * (m + H0), (end.lon - LON0) * (n + H0) * math.cos(LAT0)]
    g = earth.gravity(LAT0, H0)
    expect = math.sqrt(prof.accel_vrw**2 * t_end**3 / 3 + g**2 * prof.gyro_arw**2 * t_end**5 / 20)
    rms = float(np.sqrt(np.mean(np.square(err))))
    # 40 samples: the rms is within +-25 % of its expectation with > 99 % probability
    assert 0.75 * expect < rms < 1.25 * expect, (rms, expect)


def test_straight_run_at_constant_speed():
    traj, end = _run([Segment(60.0)], 20.0, 0.0)
    m, _ = earth.radii(LAT0)
    # 1200 m north along the meridian (M varies by < 1e-6 over it)
    assert (end.lat - LAT0) * (m + H0) == pytest.approx(1200.0, abs=0.01)
    assert abs(end.lon - LON0) * 6.4e6 < 1e-3
    assert end.v == pytest.approx([0.0, 20.0, 0.0], abs=1e-5)
    assert _horizontal(end.lat, end.lon, traj.lat[-1], traj.lon[-1]) < 2e-3


def test_constant_rate_turn_closes_the_circle():
    v, rate_deg = 10.0, 10.0
    traj, end = _run([Segment(36.0, turn_rate=math.radians(rate_deg))], v, 0.0)
    radius = v / math.radians(rate_deg)
    enu = earth.enu_offset(traj.lat, traj.lon, traj.h, LAT0, LON0, H0)
    # the simulator's truth is the circle: centre (R, 0) for a right turn heading north
    assert np.max(np.abs(np.hypot(enu[:, 0] - radius, enu[:, 1]) - radius)) < 0.05
    assert _horizontal(end.lat, end.lon, LAT0, LON0) < 0.05  # back at start
    assert _horizontal(end.lat, end.lon, traj.lat[-1], traj.lon[-1]) < 0.02
    _, _, az = attitude.euler_from_quat(end.q)
    assert abs(attitude.wrap_angle(az)) < 1e-4  # 360 deg turned


def test_accelerating_climbing_turns_follow_the_truth():
    """Every term at once: east at 15 m/s, turns with speed changes and hills (Coriolis
    and transport rate on east motion, the rotation of f within a sample, gravity with
    height): the 3D mechanization of the ideal IMU stays within 5 cm and 5 mm/s."""
    segs = [
        Segment(10.0, accel=0.8),
        Segment(10.0, accel=0.5, turn_rate=math.radians(8), grade=math.radians(4)),
        Segment(10.0, accel=-0.6, turn_rate=math.radians(-12)),
        Segment(10.0, grade=math.radians(-3)),
    ]
    traj, end = _run(segs, 15.0, math.radians(90.0))
    assert _horizontal(end.lat, end.lon, traj.lat[-1], traj.lon[-1]) < 0.05
    assert abs(end.h - traj.h[-1]) < 0.05
    assert end.v == pytest.approx(traj.v[-1], abs=5e-3)


def test_float32_keeps_small_increments_thesis_4_1_1():
    lat = np.float32(LAT0)
    assert lat + np.float32(1e-8) == lat  # the naive form loses a 10 ms step
    traj, e64 = _run([Segment(60.0)], 15.0, math.radians(90.0))
    _, e32 = _run([Segment(60.0)], 15.0, math.radians(90.0), dtype=np.float32)
    assert _horizontal(e32.lat, e32.lon, e64.lat, e64.lon) < 0.01
    assert _horizontal(e32.lat, e32.lon, traj.lat[-1], traj.lon[-1]) < 0.01
    s = Strapdown(LAT0, LON0, H0, [15.0, 0, 0], [1, 0, 0, 0], dtype=np.float32)
    s.step(0.0, 0.0, 0.0, 0.0, 0.0, 9.8, 0.01)
    assert isinstance(s.ve, np.float32) and isinstance(s.dlon, np.float32)


def test_2d_mechanization_constant_rate_turn():
    # clockwise turn at 10 deg/s over the Earth: the gyro also senses the Earth rate
    v = 10.0
    w = math.radians(-10.0) + earth.OMEGA_E * math.sin(LAT0)
    n = 3600
    s = mechanize_2d(NavState2D(LAT0, LON0, H0, v, 0.0), np.full(n, w), np.zeros(n), 0.01)
    assert _horizontal(s.lat, s.lon, LAT0, LON0) < 0.2
    assert abs(attitude.wrap_angle(s.azimuth)) < 1e-3
    half = mechanize_2d(
        NavState2D(LAT0, LON0, H0, v, 0.0), np.full(n // 2, w), np.zeros(n // 2), 0.01
    )
    _, nn = earth.radii(LAT0)
    east = (half.lon - LON0) * (nn + H0) * math.cos(LAT0)
    assert east == pytest.approx(2 * v / abs(w), abs=0.2)  # the diameter


def test_unit_conversion_and_sensor_correction_invert_the_error_model():
    rng = np.random.default_rng(9)
    w_true, f_true = rng.normal(0, 0.3, (100, 3)), rng.normal(0, 3.0, (100, 3))
    prof = replace(imu.MEMS, gyro_arw=0.0, accel_vrw=0.0, gyro_gm_sd=0.0, accel_gm_sd=0.0)
    w, f, err = imu.add_errors(w_true, f_true, 100.0, prof, rng)
    assert not np.allclose(w, w_true)
    wc, fc = imu.correct(w, f, err.gyro_bias, err.accel_bias, err.gyro_scale, err.accel_scale)
    assert np.allclose(wc, w_true, atol=1e-12) and np.allclose(fc, f_true, atol=1e-12)
    g, a = imu.to_si([[180.0, 0, 0]], [[0, 0, 1.0]], gyro_unit="deg/s", accel_unit="g")
    assert g[0, 0] == pytest.approx(math.pi) and a[0, 2] == pytest.approx(imu.G0)
