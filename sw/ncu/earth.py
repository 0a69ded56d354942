"""WGS-84 Earth model: radii of curvature, normal gravity, Earth and transport rates,
and the conversions between geodetic, ECEF and local-level (ENU) coordinates.

Thesis §2.1: meridian radius M (eq. 2.2), prime-vertical radius N (eq. 2.3), normal
gravity as a function of latitude and height (eq. 2.4) with the coefficients of table
2.1. Angles in radians, lengths in metres, SI units throughout.
"""

from __future__ import annotations

from typing import Any, TypeVar

import numpy as np
import numpy.typing as npt
from numpy.typing import NDArray

#: A latitude, height, ...: a scalar or an array of them (the functions broadcast).
Real = float | NDArray[np.floating[Any]]
#: A scalar or a float array, for functions whose result has the type of their argument.
RealT = TypeVar("RealT", float, NDArray[np.floating[Any]])

A = 6378137.0  # semi-major axis a [m]
F = 1.0 / 298.257223563  # flattening f
E2 = F * (2.0 - F)  # first eccentricity squared e^2
B = A * (1.0 - F)  # semi-minor axis b [m]
OMEGA_E = 7.292115e-5  # Earth rotation rate [rad/s]

# Table 2.1: normal gravity g(phi, h) = a1 (1 + a2 sin^2 + a3 sin^4) + (a4 + a5 sin^2) h
# + a6 h^2  [m/s^2], phi geodetic latitude, h ellipsoidal height [m]
GRAVITY_COEF = (
    9.7803267714,
    0.0052790414,
    0.0000232718,
    -0.000003087691089,
    0.000000004397731,
    0.000000000000721,
)

# Somigliana's closed form on the ellipsoid (for checks): gamma_e, gamma_p [m/s^2]
GAMMA_EQUATOR = 9.7803253359
GAMMA_POLE = 9.8321849378


def radii(lat: RealT) -> tuple[RealT, RealT]:
    """(M, N): meridian radius of curvature (eq. 2.2) and prime-vertical radius (eq.
    2.3) at geodetic latitude `lat` [rad]."""
    s2 = np.sin(lat) ** 2
    w = 1.0 - E2 * s2
    return A * (1.0 - E2) / w**1.5, A / np.sqrt(w)


def gravity(lat: RealT, h: RealT) -> RealT:
    """Normal gravity magnitude g [m/s^2] at geodetic latitude `lat` [rad] and
    ellipsoidal height `h` [m] (eq. 2.4, table 2.1). Points down along the normal."""
    a1, a2, a3, a4, a5, a6 = GRAVITY_COEF
    s2 = np.sin(lat) ** 2
    return a1 * (1.0 + a2 * s2 + a3 * s2 * s2) + (a4 + a5 * s2) * h + a6 * h * h


def somigliana(lat: RealT) -> RealT:
    """Somigliana's closed-form normal gravity on the ellipsoid (h = 0) [m/s^2]."""
    s2 = np.sin(lat) ** 2
    k = (B * GAMMA_POLE) / (A * GAMMA_EQUATOR) - 1.0
    return GAMMA_EQUATOR * (1.0 + k * s2) / np.sqrt(1.0 - E2 * s2)


def reduced_latitude(lat: RealT) -> RealT:
    """Reduced (parametric, "eccentric") latitude beta: tan(beta) = (b/a) tan(phi)."""
    return np.arctan2((1.0 - F) * np.sin(lat), np.cos(lat))


def earth_rate_enu(lat: float) -> NDArray[np.float64]:
    """omega_ie^l: Earth rotation in the local-level ENU frame [rad/s]."""
    return np.array([0.0, OMEGA_E * np.cos(lat), OMEGA_E * np.sin(lat)])


def transport_rate_enu(lat: float, h: float, v_enu: NDArray[np.float64]) -> NDArray[np.float64]:
    """omega_el^l: rotation of the ENU frame over the Earth caused by the motion
    v = (vE, vN, vU) [rad/s] (thesis eq. 2.22)."""
    m, n = radii(lat)
    ve, vn = v_enu[0], v_enu[1]
    return np.array([-vn / (m + h), ve / (n + h), ve * np.tan(lat) / (n + h)])


def geodetic_to_ecef(lat: Real, lon: Real, h: Real) -> NDArray[np.float64]:
    """(lat, lon, h) -> ECEF x, y, z [m]; arrays broadcast, last axis holds xyz."""
    _, n = radii(np.asarray(lat))
    cl = np.cos(lat)
    return np.stack(
        [
            (n + h) * cl * np.cos(lon),
            (n + h) * cl * np.sin(lon),
            (n * (1.0 - E2) + h) * np.sin(lat),
        ],
        axis=-1,
    )


def ecef_to_geodetic(
    xyz: npt.ArrayLike,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """ECEF -> (lat, lon, h), Bowring's iteration (three rounds: < 1 mm, < 1e-11 rad
    for points near the Earth's surface)."""
    xyz = np.asarray(xyz, dtype=float)
    x, y, z = xyz[..., 0], xyz[..., 1], xyz[..., 2]
    p = np.hypot(x, y)
    lon = np.arctan2(y, x)
    lat = np.arctan2(z, p * (1.0 - E2))
    for _ in range(3):
        _, n = radii(lat)
        h = p / np.cos(lat) - n
        lat = np.arctan2(z, p * (1.0 - E2 * n / (n + h)))
    _, n = radii(lat)
    h = p / np.cos(lat) - n
    return lat, lon, h


def ecef_to_enu_matrix(lat: float, lon: float) -> NDArray[np.float64]:
    """R_e^l: rotates ECEF vectors into ENU at (lat, lon)."""
    sl, cl, so, co = np.sin(lat), np.cos(lat), np.sin(lon), np.cos(lon)
    return np.array([[-so, co, 0.0], [-sl * co, -sl * so, cl], [cl * co, cl * so, sl]])


def enu_offset(
    lat: Real, lon: Real, h: Real, lat0: float, lon0: float, h0: float
) -> NDArray[np.float64]:
    """ENU coordinates [m] of the points (lat, lon, h) in the local tangent plane at the
    reference (lat0, lon0, h0) (exact, through ECEF). Returns shape (..., 3)."""
    d = geodetic_to_ecef(lat, lon, h) - geodetic_to_ecef(lat0, lon0, h0)
    return d @ ecef_to_enu_matrix(lat0, lon0).T


def enu_to_geodetic(
    enu: npt.ArrayLike, lat0: float, lon0: float, h0: float
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Inverse of `enu_offset`."""
    enu = np.asarray(enu, dtype=float)
    xyz = geodetic_to_ecef(lat0, lon0, h0) + enu @ ecef_to_enu_matrix(lat0, lon0)
    return ecef_to_geodetic(xyz)


def curvilinear_to_metres(dlat: RealT, dlon: RealT, lat: RealT, h: RealT) -> tuple[RealT, RealT]:
    """Small latitude/longitude differences [rad] at (lat, h) -> north, east [m]."""
    m, n = radii(lat)
    return dlat * (m + h), dlon * (n + h) * np.cos(lat)
