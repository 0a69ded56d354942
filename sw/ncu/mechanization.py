"""Strapdown mechanization in the local-level ENU frame (thesis §2.3–2.4, §3.4.3).

3D mechanization (eqs. 2.17–2.28): quaternion attitude update with the body rate
relative to the navigation frame, omega_lb^b = omega_ib^b - C_l^b (omega_ie^l +
omega_el^l) (Earth rate and transport rate), velocity from the specific force rotated
to ENU, Coriolis and normal gravity,

    dv^l/dt = C_b^l f^b - (2 omega_ie^l + omega_el^l) × v^l + g^l,

and curvilinear position by second-order Runge-Kutta (the trapezoid of the old and
new velocities, §3.4.3): dphi/dt = vN/(M+h), dlambda/dt = vE/((N+h) cos phi),
dh/dt = vU.

Precision: the position is kept as a float64 reference point (lat0, lon0) plus small
latitude/longitude offsets in the working precision, summed with Kahan compensation.
With float32 (the embedded target) a 10 ms increment of ~1e-8 rad added to a latitude
of ~0.7 rad would be lost (the float32 spacing there is 6e-8 rad, ~0.4 m: thesis
§4.1.1); added to an offset of a few 1e-5 rad it keeps ~1e-12 rad (< 0.1 mm), and the
compensation carries each addition's rounding error into the next, so a long run of
equal increments is not biased. `rebase()` moves the reference to the current position
(the navigator does this at each GNSS update), so the offsets stay small however long
the drive.

The same `Strapdown.step` code runs in float64 (Python floats) and float32 (NumPy
float32 scalars: every operation rounded to binary32, as the MicroBlaze FPU).

2D mechanization (eqs. 2.13–2.16): the reduced land-vehicle form with the vertical gyro
and the forward accelerometer only, `mechanize_2d`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ncu import attitude, earth

_E2 = earth.E2
_A = earth.A
_WE = earth.OMEGA_E
_G = earth.GRAVITY_COEF


class Strapdown:
    """3D strapdown navigation state and its update (eqs. 2.17–2.28).

    Attributes (working precision `dtype`, except the float64 reference lat0, lon0):
    dlat, dlon [rad] offsets from (lat0, lon0); h [m]; ve, vn, vu [m/s] ENU velocity;
    q0..q3 the quaternion of C_b^l. `step` applies one IMU sample; the slow Earth terms
    (radii, gravity, Earth rate) are refreshed every step from the current position.
    """

    __slots__ = (
        "dtype",
        "lat0",
        "lon0",
        "dlat",
        "dlon",
        "h",
        "ve",
        "vn",
        "vu",
        "q0",
        "q1",
        "q2",
        "q3",
        "_f",
        "_c_lat",
        "_c_lon",
        "_c_h",
    )

    def __init__(
        self, lat: float, lon: float, h: float, v_enu: Any, q: Any, dtype: Any = np.float64
    ) -> None:
        self.dtype = np.dtype(dtype)
        self._f = float if self.dtype == np.float64 else self.dtype.type
        f = self._f
        self.lat0, self.lon0 = float(lat), float(lon)
        self.dlat, self.dlon, self.h = f(0.0), f(0.0), f(h)
        # Kahan compensation terms of the three position sums
        self._c_lat, self._c_lon, self._c_h = f(0.0), f(0.0), f(0.0)
        self.ve, self.vn, self.vu = (f(x) for x in v_enu)
        qn = np.asarray(q, dtype=float)
        qn = qn / np.linalg.norm(qn)
        self.q0, self.q1, self.q2, self.q3 = (f(x) for x in qn)

    # -- state access ----------------------------------------------------------------
    @property
    def lat(self) -> float:
        return self.lat0 + (float(self.dlat) - float(self._c_lat))

    @property
    def lon(self) -> float:
        return self.lon0 + (float(self.dlon) - float(self._c_lon))

    @property
    def height(self) -> float:
        return float(self.h) - float(self._c_h)

    @property
    def v(self) -> np.ndarray:
        return np.array([self.ve, self.vn, self.vu], dtype=float)

    @property
    def q(self) -> np.ndarray:
        return np.array([self.q0, self.q1, self.q2, self.q3], dtype=float)

    def dcm(self) -> np.ndarray:
        """C_b^l (eq. 2.11), float64."""
        return attitude.dcm_from_quat(self.q)

    def rebase(self) -> None:
        """Move the float64 reference to the current position (offsets to zero)."""
        self.lat0 += float(self.dlat) - float(self._c_lat)
        self.lon0 += float(self.dlon) - float(self._c_lon)
        self.dlat = self._f(0.0)
        self.dlon = self._f(0.0)
        self._c_lat = self._c_lon = self._f(0.0)

    def copy(self) -> Strapdown:
        s = Strapdown.__new__(Strapdown)
        for k in Strapdown.__slots__:
            setattr(s, k, getattr(self, k))
        return s

    # -- corrections (closed loop) ---------------------------------------------------
    def correct(self, d_north: float, d_east: float, d_up: float, dv: Any, eps: Any) -> None:
        """Remove estimated errors: position error [m] (north, east, up), velocity error
        dv (E, N, U) [m/s], attitude misalignment eps (E, N, U) [rad] of the computed
        frame, C_true = (I + [eps×]) C_computed (applied as an exact rotation)."""
        f = self._f
        lat = self.lat
        m, n = earth.radii(lat)
        h = float(self.h)
        # the Kahan sums hold value = sum - compensation; keep that invariant exactly
        v = float(self.dlat) - float(self._c_lat) - d_north / (m + h)
        self.dlat = f(v)
        self._c_lat = f(float(self.dlat) - v)
        v = float(self.dlon) - float(self._c_lon) - d_east / ((n + h) * math.cos(lat))
        self.dlon = f(v)
        self._c_lon = f(float(self.dlon) - v)
        v = h - float(self._c_h) - d_up
        self.h = f(v)
        self._c_h = f(float(self.h) - v)
        self.ve = f(float(self.ve) - dv[0])
        self.vn = f(float(self.vn) - dv[1])
        self.vu = f(float(self.vu) - dv[2])
        ex, ey, ez = float(eps[0]), float(eps[1]), float(eps[2])
        ang = math.sqrt(ex * ex + ey * ey + ez * ez)
        k = 0.5 - ang * ang / 48.0 if ang < 1e-4 else math.sin(0.5 * ang) / ang
        r0, r1, r2, r3 = math.cos(0.5 * ang), k * ex, k * ey, k * ez
        a, b, c, d = (float(x) for x in (self.q0, self.q1, self.q2, self.q3))
        # q <- r ⊗ q  (rotation on the navigation-frame side)
        n0 = r0 * a - r1 * b - r2 * c - r3 * d
        n1 = r0 * b + r1 * a + r2 * d - r3 * c
        n2 = r0 * c - r1 * d + r2 * a + r3 * b
        n3 = r0 * d + r1 * c - r2 * b + r3 * a
        s = 1.0 / math.sqrt(n0 * n0 + n1 * n1 + n2 * n2 + n3 * n3)
        self.q0, self.q1, self.q2, self.q3 = f(n0 * s), f(n1 * s), f(n2 * s), f(n3 * s)

    # -- the mechanization -----------------------------------------------------------
    def step(self, wx: Any, wy: Any, wz: Any, fx: Any, fy: Any, fz: Any, dt: Any) -> tuple:
        """Advance by one IMU sample: corrected body rate omega_ib^b [rad/s] and
        specific force f^b [m/s^2], held over the interval dt [s]. Returns the specific
        force in ENU (fE, fN, fU) used (the Kalman filter's F matrix needs it)."""
        f = self._f
        dt = f(dt)
        lat = self.lat0 + float(self.dlat)
        sl, cl = math.sin(lat), math.cos(lat)
        w = 1.0 - _E2 * sl * sl
        rn = _A / math.sqrt(w)
        rm = rn * (1.0 - _E2) / w
        h = self.h
        s2 = sl * sl
        g = f(
            _G[0] * (1.0 + _G[1] * s2 + _G[2] * s2 * s2)
            + (_G[3] + _G[4] * s2) * float(h)
            + _G[5] * float(h) ** 2
        )
        rmh, rnh = f(rm) + h, f(rn) + h
        ve, vn, vu = self.ve, self.vn, self.vu
        wie_n, wie_u = f(_WE * cl), f(_WE * sl)
        tl = f(sl / cl)
        # omega_il^l = omega_ie^l + omega_el^l (eqs. 2.21-2.22)
        wil_e = -vn / rmh
        wil_n = wie_n + ve / rnh
        wil_u = wie_u + ve * tl / rnh
        a, b, c, d = self.q0, self.q1, self.q2, self.q3
        c00 = a * a + b * b - c * c - d * d
        c01 = 2 * (b * c - a * d)
        c02 = 2 * (b * d + a * c)
        c10 = 2 * (b * c + a * d)
        c11 = a * a - b * b + c * c - d * d
        c12 = 2 * (c * d - a * b)
        c20 = 2 * (b * d - a * c)
        c21 = 2 * (c * d + a * b)
        c22 = a * a - b * b - c * c + d * d
        # omega_lb^b = omega_ib^b - C_l^b omega_il^l (eq. 2.19); dtheta over the step
        tx = (wx - (c00 * wil_e + c10 * wil_n + c20 * wil_u)) * dt
        ty = (wy - (c01 * wil_e + c11 * wil_n + c21 * wil_u)) * dt
        tz = (wz - (c02 * wil_e + c12 * wil_n + c22 * wil_u)) * dt
        # quaternion update q <- q ⊗ q(dtheta) (eq. 2.20), second-order series of the
        # rotation quaternion (exact to 1e-12 for |dtheta| < 0.02 rad)
        t2 = tx * tx + ty * ty + tz * tz
        r0 = 1 - t2 / 8
        k = 0.5 - t2 / 48
        r1, r2, r3 = k * tx, k * ty, k * tz
        n0 = a * r0 - b * r1 - c * r2 - d * r3
        n1 = a * r1 + b * r0 + c * r3 - d * r2
        n2 = a * r2 - b * r3 + c * r0 + d * r1
        n3 = a * r3 + b * r2 - c * r1 + d * r0
        s = 1.5 - 0.5 * (n0 * n0 + n1 * n1 + n2 * n2 + n3 * n3)  # first-order renorm
        self.q0, self.q1, self.q2, self.q3 = n0 * s, n1 * s, n2 * s, n3 * s
        # specific force at mid-interval: f + 1/2 dtheta × f, then to ENU (eq. 2.23)
        mx = fx + 0.5 * (ty * fz - tz * fy)
        my = fy + 0.5 * (tz * fx - tx * fz)
        mz = fz + 0.5 * (tx * fy - ty * fx)
        fe = c00 * mx + c01 * my + c02 * mz
        fn = c10 * mx + c11 * my + c12 * mz
        fu = c20 * mx + c21 * my + c22 * mz
        # velocity (eq. 2.24): Coriolis (2 omega_ie + omega_el) × v and gravity
        ce = -vn / rmh
        cn = 2 * wie_n + ve / rnh
        cu = 2 * wie_u + ve * tl / rnh
        ae = fe - (cn * vu - cu * vn)
        an = fn - (cu * ve - ce * vu)
        au = fu - (ce * vn - cn * ve) - g
        ve1, vn1, vu1 = ve + ae * dt, vn + an * dt, vu + au * dt
        self.ve, self.vn, self.vu = ve1, vn1, vu1
        # position, second-order Runge-Kutta (trapezoid) (eqs. 2.25-2.27, §3.4.3)
        # with compensated (Kahan) summation: the rounding error of each addition is
        # carried into the next, so thousands of small increments are not biased
        hdt = 0.5 * dt
        y = (vn + vn1) * hdt / rmh - self._c_lat
        t = self.dlat + y
        self._c_lat = (t - self.dlat) - y
        self.dlat = t
        y = (ve + ve1) * hdt / (rnh * f(cl)) - self._c_lon
        t = self.dlon + y
        self._c_lon = (t - self.dlon) - y
        self.dlon = t
        y = (vu + vu1) * hdt - self._c_h
        t = h + y
        self._c_h = (t - h) - y
        self.h = t
        return fe, fn, fu


@dataclass(frozen=True)
class NavState:
    """A navigation state as plain arrays (for the pure-function API and the tests)."""

    lat: float
    lon: float
    h: float
    v: np.ndarray  # ENU [m/s]
    q: np.ndarray  # C_b^l quaternion


def mechanize_3d(
    state: NavState, w_ib: Any, f_ib: Any, dt: Any, *, dtype: Any = np.float64
) -> NavState:
    """Run the 3D mechanization over IMU samples w_ib [N,3] (rad/s) and f_ib [N,3]
    (m/s^2) with steps dt (scalar or [N]) from `state`; returns the final state."""
    w_ib, f_ib = np.atleast_2d(w_ib), np.atleast_2d(f_ib)
    dts = np.broadcast_to(np.asarray(dt, dtype=float), (len(w_ib),))
    sd = Strapdown(state.lat, state.lon, state.h, state.v, state.q, dtype=dtype)
    for w, fb, d in zip(w_ib.tolist(), f_ib.tolist(), dts.tolist(), strict=True):
        sd.step(w[0], w[1], w[2], fb[0], fb[1], fb[2], d)
    return NavState(sd.lat, sd.lon, sd.height, sd.v, sd.q)


@dataclass(frozen=True)
class NavState2D:
    """2D land-vehicle state: position, forward speed and azimuth."""

    lat: float
    lon: float
    h: float
    speed: float  # along the body y axis [m/s]
    azimuth: float  # clockwise from north [rad]


def mechanize_2d(state: NavState2D, wz: Any, fy: Any, dt: Any) -> NavState2D:
    """Reduced 2D mechanization (eqs. 2.13–2.16): azimuth from the vertical gyro
    corrected for the Earth and transport rates, forward speed from the forward
    accelerometer, horizontal position from the speed and azimuth (level vehicle,
    height held). wz [rad/s] and fy [m/s^2] are sample arrays, dt scalar or array."""
    wz, fy = np.atleast_1d(wz), np.atleast_1d(fy)
    dts = np.broadcast_to(np.asarray(dt, dtype=float), wz.shape)
    lat, lon, h, v, az = state.lat, state.lon, state.h, state.speed, state.azimuth
    for w, a, d in zip(wz.tolist(), fy.tolist(), dts.tolist(), strict=True):
        m, n = earth.radii(lat)
        ve_old, vn_old = v * math.sin(az), v * math.cos(az)
        # eq. 2.13: dA/dt = -(wz - we sin(phi) - vE tan(phi)/(N+h))
        az += -(w - _WE * math.sin(lat) - ve_old * math.tan(lat) / (n + h)) * d
        v += a * d  # eq. 2.14
        ve, vn = v * math.sin(az), v * math.cos(az)  # eq. 2.15
        lat += 0.5 * (vn_old + vn) * d / (m + h)  # eq. 2.16
        lon += 0.5 * (ve_old + ve) * d / ((n + h) * math.cos(lat))
    return NavState2D(lat, lon, h, v, az)
