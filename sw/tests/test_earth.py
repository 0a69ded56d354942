"""Earth model against closed forms: normal gravity at the equator and the poles, the
radii of curvature, the coordinate conversions."""

import numpy as np
import pytest

from ncu import earth


def test_gravity_equator_and_poles_match_somigliana():
    # table 2.1 formula at h = 0 against Somigliana's closed form (exact on the ellipsoid)
    assert earth.gravity(0.0, 0.0) == pytest.approx(earth.GAMMA_EQUATOR, abs=2e-6)
    assert earth.gravity(np.pi / 2, 0.0) == pytest.approx(earth.GAMMA_POLE, abs=2e-6)
    assert earth.gravity(-np.pi / 2, 0.0) == pytest.approx(earth.GAMMA_POLE, abs=2e-6)
    lat = np.radians(np.linspace(-90, 90, 181))
    assert np.max(np.abs(earth.gravity(lat, 0.0) - earth.somigliana(lat))) < 2e-6


def test_gravity_decreases_with_height_at_the_free_air_gradient():
    lat = np.radians(44.23)
    grad = (earth.gravity(lat, 1000.0) - earth.gravity(lat, 0.0)) / 1000.0
    assert grad == pytest.approx(-3.086e-6, rel=0.01)  # free-air gradient 0.3086 mGal/m


def test_radii_closed_forms():
    m, n = earth.radii(0.0)
    assert n == pytest.approx(earth.A, abs=1e-6)
    assert m == pytest.approx(earth.A * (1 - earth.E2), abs=1e-6)
    m, n = earth.radii(np.pi / 2)
    polar = earth.A / np.sqrt(1 - earth.E2)  # a^2 / b
    assert m == pytest.approx(polar, abs=1e-6) and n == pytest.approx(polar, abs=1e-6)
    assert polar == pytest.approx(earth.A**2 / earth.B, rel=1e-12)
    lat = np.radians(np.arange(-89, 90, 7.0))
    m, n = earth.radii(lat)
    assert np.all(m <= n + 1e-6)  # meridian radius never exceeds N


def test_ecef_round_trip_and_enu():
    rng = np.random.default_rng(5)
    lat = rng.uniform(-1.5, 1.5, 50)
    lon = rng.uniform(-np.pi, np.pi, 50)
    h = rng.uniform(-100, 9000, 50)
    la, lo, hh = earth.ecef_to_geodetic(earth.geodetic_to_ecef(lat, lon, h))
    assert np.max(np.abs(la - lat)) < 1e-11
    assert np.max(np.abs(np.angle(np.exp(1j * (lo - lon))))) < 1e-12
    assert np.max(np.abs(hh - h)) < 1e-4
    # 100 m north along the meridian is 100/(M+h) rad of latitude
    lat0, lon0, h0 = np.radians(44.23), np.radians(-76.49), 93.0
    m, _ = earth.radii(lat0)
    enu = earth.enu_offset(lat0 + 100.0 / (m + h0), lon0, h0, lat0, lon0, h0)
    assert enu == pytest.approx([0.0, 100.0, -(100.0**2) / (2 * (m + h0))], abs=2e-4)
    back = earth.enu_to_geodetic(np.array([30.0, -20.0, 5.0]), lat0, lon0, h0)
    assert earth.enu_offset(*back, lat0, lon0, h0) == pytest.approx([30, -20, 5], abs=1e-6)


def test_earth_and_transport_rate():
    lat = np.radians(44.23)
    w = earth.earth_rate_enu(lat)
    assert np.linalg.norm(w) == pytest.approx(earth.OMEGA_E)
    assert w[0] == 0.0 and w[2] == pytest.approx(earth.OMEGA_E * np.sin(lat))
    m, n = earth.radii(lat)
    v = np.array([10.0, 20.0, 0.0])
    r = earth.transport_rate_enu(lat, 0.0, v)
    assert r == pytest.approx([-20.0 / m, 10.0 / n, 10.0 * np.tan(lat) / n])
