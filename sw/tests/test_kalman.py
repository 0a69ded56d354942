"""The 15-state error model and the filter: F against the mechanization's own error
propagation (numerical Jacobian), the measurement models against finite differences,
the update (Joseph form, gain through the Gauss-Jordan model of matinv6x6), and a
consistency check on simulated data (NEES / NIS within their chi-square bounds)."""

import math

import numpy as np
import pytest
from scipy.linalg import expm
from scipy.stats import chi2

from ncu import attitude, earth, kalman, navigate, simulate
from ncu.imu import DEG, MICRO_G, ImuProfile
from ncu.linalg import gauss_jordan_inv
from ncu.mechanization import Strapdown

LAT, LON, H = math.radians(44.2), math.radians(-76.5), 100.0
W_IB = (0.002, -0.001, 0.05)  # rad/s, a gentle left turn
F_B = (0.3, 0.8, 9.9)  # m/s^2


def _nominal() -> Strapdown:
    q = attitude.quat_from_euler(math.radians(2), math.radians(-3), math.radians(35))
    return Strapdown(LAT, LON, H, [8.0, 12.0, 0.5], q)


def _perturbed(dx: np.ndarray) -> tuple[Strapdown, np.ndarray, np.ndarray]:
    """A computed state with error dx (computed - true) and the sensor inputs with the
    sensor errors of dx."""
    s = _nominal()
    # correct() removes an error: removing -dx adds it
    s.correct(-dx[0], -dx[1], -dx[2], -dx[3:6], -dx[6:9])
    return s, np.array(W_IB) + dx[9:12], np.array(F_B) + dx[12:15]


def _error(s: Strapdown, ref: Strapdown) -> np.ndarray:
    """The 9 navigation error states of s against ref (position in metres, eps from
    C_s = (I - [eps×]) C_ref)."""
    m, n = earth.radii(ref.lat)
    dn = (s.lat - ref.lat) * (m + ref.height)
    de = (s.lon - ref.lon) * (n + ref.height) * math.cos(ref.lat)
    e = np.eye(3) - s.dcm() @ ref.dcm().T
    eps = 0.5 * np.array([e[2, 1] - e[1, 2], e[0, 2] - e[2, 0], e[1, 0] - e[0, 1]])
    return np.r_[dn, de, s.height - ref.height, s.v - ref.v, eps]


SCALE = np.r_[0.1, 0.1, 0.1, 0.01, 0.01, 0.01, 1e-4, 1e-4, 1e-4, 1e-5, 1e-5, 1e-5, 1e-3, 1e-3, 1e-3]


def test_system_matrix_matches_the_mechanization_error_propagation():
    """Propagate the nominal and 15 perturbed states for 2 s through Strapdown.step and
    compare the error growth with Phi = prod expm(F dt) built from system_matrix along
    the nominal trajectory: every column within 2 % (+ a tiny absolute floor)."""
    dt, steps = 0.01, 200
    nom = _nominal()
    phi = np.eye(15)
    F = np.zeros((15, 15))
    for _ in range(steps):
        c = nom.dcm()
        f_l = c @ np.array(F_B)
        kalman.system_matrix(nom.lat, nom.height, nom.v, c, f_l, 1e9, 1e9, out=F)
        phi = expm(F * dt) @ phi
        nom.step(*W_IB, *F_B, dt)
    for j in range(15):
        dx0 = np.zeros(15)
        dx0[j] = SCALE[j]
        s, w, f = _perturbed(dx0)
        ref0 = _nominal()
        assert _error(s, ref0) == pytest.approx(dx0[:9], abs=1e-3 * SCALE[j] + 1e-12)
        for _ in range(steps):
            s.step(*w, *f, dt)
        got = _error(s, nom)
        want = (phi @ dx0)[:9]
        tol = 0.02 * np.abs(want) + 1e-3 * np.max(np.abs(want)) + 1e-9
        assert np.all(np.abs(got - want) <= tol), (kalman.STATE_NAMES[j], got, want)


def test_gnss_lever_arm_and_nhc_models_against_finite_differences():
    rng = np.random.default_rng(3)
    c = attitude.dcm_from_euler(0.05, -0.1, 0.7)
    lever = np.array([0.4, 1.2, 0.9])
    v = np.array([5.0, 9.0, 0.3])
    w = np.array([0.01, -0.02, 0.3])
    rows = attitude.dcm_from_euler(0.0, 0.1, -0.08).T[[0, 2]]
    levers = np.array([[0.0, -1.0, -0.6], [0.0, 1.1, -0.6]])
    H = kalman.gnss_position_h(c, lever)
    y0, Hn = kalman.nhc_measurement(c, v, w, rows, levers)
    for _ in range(5):
        dx = rng.normal(0, 1, 15) * SCALE
        c_err = (np.eye(3) - attitude.skew(dx[6:9])) @ c
        arm = kalman.NEU_FROM_ENU @ (c_err @ lever - c @ lever)
        assert H @ dx == pytest.approx(dx[0:3] + arm, rel=1e-3, abs=1e-9)
        y1, _ = kalman.nhc_measurement(c_err, v + dx[3:6], w + dx[9:12], rows, levers)
        assert y1 - y0 == pytest.approx(Hn @ dx, rel=2e-3, abs=1e-9)


def test_update_joseph_form_and_gain_through_gauss_jordan():
    rng = np.random.default_rng(4)
    a = rng.normal(size=(15, 15))
    P = a @ a.T + 0.1 * np.eye(15)
    H = rng.normal(size=(6, 15))
    R = np.diag(rng.uniform(0.1, 1.0, 6))
    y = rng.normal(size=6)
    calls = []

    def inv(s):
        calls.append(s.shape)
        return gauss_jordan_inv(s, dtype=np.float64)

    dx, P1 = kalman.update(P, y, H, R, inv)
    assert calls == [(6, 6)]
    K = P @ H.T @ np.linalg.inv(H @ P @ H.T + R)
    assert dx == pytest.approx(K @ y, rel=1e-9)
    assert P1 == pytest.approx((np.eye(15) - K @ H) @ P, rel=1e-8, abs=1e-10)
    assert np.allclose(P1, P1.T) and np.linalg.eigvalsh(P1).min() > 0
    # float32, as the embedded target: still symmetric positive definite
    dx32, P32 = kalman.update(
        P.astype(np.float32),
        y.astype(np.float32),
        H.astype(np.float32),
        R.astype(np.float32),
        lambda s: gauss_jordan_inv(s, dtype=np.float32),
    )
    assert P32.dtype == np.float32 and np.linalg.eigvalsh(P32.astype(float)).min() > 0
    assert dx32 == pytest.approx(dx, rel=1e-3, abs=1e-5)


CONSISTENT = ImuProfile(
    "consistent",
    gyro_arw=0.05 * DEG / 60,
    accel_vrw=0.03 / 60,
    gyro_bias=5 * DEG / 3600,
    accel_bias=500 * MICRO_G,
    gyro_gm_sd=2 * DEG / 3600,
    gyro_gm_tau=3600.0,
    accel_gm_sd=100 * MICRO_G,
    accel_gm_tau=3600.0,
)


def test_filter_is_consistent_on_simulated_data():
    """12 simulated drives (the error model of the filter: no scale factors, white noise
    + Gauss-Markov drifts, GNSS noise as declared), the plain thesis filter: the average
    normalised estimation error squared of position + velocity (6 dof) lies inside its
    two-sided 95 % chi-square bounds at >= 85 % of the 1 s epochs, and the GNSS NIS
    averages 6 within its 99 % bounds."""
    runs = 12
    segs = [
        simulate.Segment(10.0),
        simulate.Segment(15.0, turn_rate=6 * DEG),
        simulate.Segment(10.0, accel=0.8, grade=2 * DEG),
        simulate.Segment(15.0, turn_rate=-8 * DEG),
        simulate.Segment(10.0, accel=-0.6),
    ]
    cfg = navigate.NavConfig(
        constraints=False,
        gate=False,
        profile=CONSISTENT,
        gnss_sd_floor=(0.0, 0.0),
        init_att_sd=(2 * DEG,) * 3,
    )
    nees, nis = [], []
    for seed in range(runs):
        ds = simulate.simulate(
            segs,
            name="nees",
            lat0=LAT,
            lon0=LON,
            h0=H,
            speed0=10.0,
            azimuth0=0.3,
            imu_rate=50.0,
            profile=CONSISTENT,
            gnss=simulate.GnssNoise(0.5, 1.0, 0.05),
            seed=seed,
            oversample=4,
        )
        res = navigate.run(ds, cfg)
        tr = ds.truth
        m, n = earth.radii(tr.lat[0])
        e = []
        for k, t in enumerate(res.bias_t):
            i = int(np.searchsorted(res.t, t))
            la, lo, hh = (np.interp(t, tr.t, x) for x in (tr.lat, tr.lon, tr.h))
            v = np.array([np.interp(t, tr.t, tr.v[:, c]) for c in range(3)])
            err = np.r_[
                (res.lat[i] - la) * (m + hh),
                (res.lon[i] - lo) * (n + hh) * math.cos(la),
                res.h[i] - hh,
                res.v[i] - v,
            ]
            e.append(err @ np.linalg.solve(res.cov_pv[k], err))
        nees.append(e[5:])
        nis += [x[1] for x in res.stats["nis_log"][5:]]
    anees = np.mean(np.array(nees), axis=0)
    lo, hi = chi2.ppf([0.025, 0.975], 6 * runs) / runs
    inside = np.mean((anees > lo) & (anees < hi))
    assert inside >= 0.85, (inside, anees.round(1))
    lo, hi = chi2.ppf([0.005, 0.995], 6 * len(nis)) / len(nis)
    assert lo < np.mean(nis) < hi, np.mean(nis)
