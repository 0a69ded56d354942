"""The navigator: GNSS/INS integration of a `Dataset` with the closed-loop error-state
Kalman filter (15 states, thesis §2.5, plus the mounting pitch and azimuth when they are
estimated online, plus the gyro and accelerometer scale factors when asked: 21 states
without the mounting's, as KF-GINS), as an object with explicit state (`Navigator`:
`run_until`, `fork`, `result`).

Loop (thesis §3.4): per IMU sample the sensor corrections (estimated biases) are
applied and the 3D mechanization runs; the covariance is propagated every
`cov_period` seconds (Phi over the interval, eq. 2.37; the process noise from the
profile's densities plus, per body axis, a part that scales with the measured
sample-to-sample spread of the sensors) and before every update. Updates happen at the
exact GNSS epoch (the IMU sample is split there). A receiver velocity that is the mean
over its epoch interval (`Dataset.gnss_vel_window`) is compared with the INS velocity
averaged over the same window. Inside an outage no GNSS is used: the filter only
predicts (causal: nothing from inside an outage or after it is used before its end).

Initial alignment from the data alone: position and velocity from the first GNSS epoch;
roll and pitch by accelerometer levelling and the gyro biases from the mean rates over
an initial standstill (else zero); heading from the GNSS track the first time the
vehicle moves faster than `align_speed` (minus the mounting azimuth).

Additions to the thesis' filter (`NavConfig.constraints=False` runs the plain thesis
filter, GNSS position + velocity updates only): non-holonomic constraints (NHC) above
`nhc_min_speed`, zero velocity and angular rate at standstill (detected causally), the
mounting misalignment estimated online (pitch and azimuth states of the NHC), optional
scale-factor states (the corrected output is (raw - bias) / (1 + s) per axis; their F
columns are the bias columns times the mean rate / specific force), and GNSS integrity
(`ncu.nav.gate.IntegrityGate`). The receiver's fix quality scales its sds.

Dependencies are explicit constructor arguments: `inverse(S, dtype=...)`, the 6x6 (and
smaller) inverse of every gain (default `ncu.linalg.gauss_jordan_inv`, the bit-true
model of the matinv6x6 core, in the working precision), and `denoiser(w, f, Denoise)`
(default the ncu.wavelet model of the dwt core), so the hardware can take their place.

Precision: with `precision="float32"` (the embedded target) the mechanization, the
navigation state, P, Phi, Q, H, R, the innovations, the gain and the inverse are binary32
(the coefficients of F and Q are formed in float64 and rounded once); the position is a
float64 reference moved at each GNSS update plus small offsets (ncu.mechanization).
"""

from __future__ import annotations

import bisect
import math
import sys
import time
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ncu import attitude, kalman
from ncu.imu import DEG, PROFILES, ImuProfile
from ncu.linalg import gauss_jordan_inv
from ncu.mechanization import Strapdown
from ncu.nav import models
from ncu.nav.config import CHANNELS, Denoise, DenoiseFn, InverseFn, NavConfig
from ncu.nav.gate import IntegrityGate
from ncu.nav.result import NavResult
from ncu.records import Dataset

STAT_KEYS = (
    "gnss_used",
    "gnss_rejected_pos",
    "gnss_rejected_vel",
    "gnss_deweighted_pos",
    "gnss_deweighted_vel",
    "gnss_resets",
    "nhc_updates",
    "nhc_rejected",
    "zupt_updates",
)


# -- GNSS selection ---------------------------------------------------------------------


def thin_mask(t: np.ndarray, rate: float | None) -> np.ndarray:
    """Epochs kept when GNSS is thinned to `rate` Hz: the first, then each epoch at least
    1/rate after the last kept one (tolerance 1 ms). None: all."""
    keep = np.ones(len(t), dtype=bool)
    if rate is None or rate <= 0:
        return keep
    period = 1.0 / rate
    last = -math.inf
    for i, x in enumerate(t):
        if x >= last + period - 1e-3:
            last = x
        else:
            keep[i] = False
    return keep


def outage_series(
    length: float,
    *,
    start: float = 40.0,
    period: float | None = None,
    end_margin: float = 30.0,
    span: float,
) -> list[tuple[float, float]]:
    """Forced outages of `length` s from `start` s after the first GNSS epoch, one every
    `period` (default 3 x length) s, each ending at least `end_margin` s before the
    last epoch (`span` = last - first epoch time)."""
    period = 3.0 * length if period is None else period
    out = []
    s = start
    while s + length <= span - end_margin + 1e-9:
        out.append((s, length))
        s += period
    return out


def outage_windows(t0: float, outages: Any) -> list[tuple[float, float]]:
    """(start, length) relative to t0 -> [(t_start, t_end)] absolute."""
    return [(t0 + s, t0 + s + ln) for s, ln in outages]


def in_windows(t: np.ndarray, windows: Any) -> np.ndarray:
    m = np.zeros(len(t), dtype=bool)
    for a, b in windows:
        m |= (t >= a) & (t < b)
    return m


def check_outages(outages: Any, span: float) -> None:
    """Every outage inside the data (0 <= start, start + length <= span), else a
    ValueError with the numbers."""
    for s, ln in outages:
        if s < 0 or ln <= 0 or s + ln > span + 1e-9:
            raise ValueError(
                f"outage {s:g}:{ln:g} is outside the data (GNSS spans "
                f"0 to {span:.1f} s after its first epoch)"
            )


# -- IMU pre-processing -------------------------------------------------------------------


def denoise_imu(w: np.ndarray, f: np.ndarray, cfg: Denoise) -> tuple[np.ndarray, np.ndarray]:
    """Wavelet de-noising per channel in non-overlapping windows (docs/design.md §4.2)."""
    from ncu.wavelet import denoise_signal

    w, f = w.copy(), f.copy()
    for i, name in enumerate(CHANNELS):
        levels = cfg.levels.get(name, 0)
        if not levels:
            continue
        arr, fs = (w, cfg.gyro_full_scale) if i < 3 else (f, cfg.accel_full_scale)
        arr[:, i % 3] = denoise_signal(
            arr[:, i % 3], levels, mode=cfg.mode, model=cfg.model, window=cfg.window, full_scale=fs
        )
    return w, f


def static_flags(
    w: np.ndarray, f: np.ndarray, n: int, accel_sd_thr: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Causal IMU statistics over the trailing `n` samples: (quiet [N] bool: every
    accelerometer's window sd below accel_sd_thr, window mean of the gyro [N,3], window
    sd of the gyro [N,3], window sd of the accelerometers [N,3])."""

    def trailing(x: Any) -> Any:
        c = np.cumsum(np.vstack([np.zeros((1, x.shape[1])), x]), axis=0)
        s = np.empty_like(x)
        s[n - 1 :] = (c[n:] - c[:-n]) / n
        k = np.arange(1, min(n - 1, len(x)) + 1)
        s[: len(k)] = c[k] / k[:, None]
        return s

    wm = trailing(w)
    wsd = np.sqrt(np.maximum(trailing(w * w) - wm * wm, 0.0))
    fm = trailing(f)
    fsd = np.sqrt(np.maximum(trailing(f * f) - fm * fm, 0.0))
    quiet = np.all(fsd < accel_sd_thr, axis=1)
    quiet[: n - 1] = False
    return quiet, wm, wsd, fsd


class _Progress:
    """A text progress bar on stderr (only when enabled)."""

    def __init__(self, total: int, enabled: bool) -> None:
        self.total, self.enabled, self.next = max(total, 1), enabled, 0
        self.t0 = time.perf_counter()

    def __call__(self, k: int) -> None:
        if not self.enabled or k < self.next:
            return
        self.next = k + max(1, self.total // 100)
        frac = k / self.total
        sys.stderr.write(
            f"\rnav [{'#' * int(30 * frac):<30}] {100 * frac:5.1f}% "
            f"{time.perf_counter() - self.t0:5.1f} s"
        )
        sys.stderr.flush()

    def done(self) -> None:
        if self.enabled:
            sys.stderr.write("\n")
            sys.stderr.flush()


@dataclass
class Alignment:
    v: np.ndarray
    roll: float
    pitch: float
    azimuth: float
    aligned: bool  # heading known (moving at the start)
    static: bool  # coarse levelling over an initial standstill
    gyro_bias: np.ndarray
    accel_bias: np.ndarray


def initial_alignment(
    ds: Dataset,
    cfg: NavConfig,
    gi: int,
    k0: int,
    quiet: np.ndarray,
    w: np.ndarray,
    f: np.ndarray,
    imu_rate: float,
    n_win: int,
    mount_azimuth: float,
) -> Alignment:
    """Initial state from the data alone: velocity from the GNSS epoch `gi`; if the IMU
    is at rest from sample k0 on (at least 1 s, at most static_align_time), roll and
    pitch from accelerometer levelling and the gyro biases from the mean rates (minus
    the vertical Earth rate); else roll = pitch = 0 and biases 0. Heading from the GNSS
    track if moving at align_speed, else unknown until the vehicle moves."""
    from ncu import earth

    g = ds.gnss
    lat, h = float(g.lat[gi]), float(g.h[gi])
    v0 = g.v[gi] if np.all(np.isfinite(g.v[gi])) else np.zeros(3)
    kmax = min(int(np.searchsorted(ds.imu.t, ds.imu.t[k0] + cfg.static_align_time)), len(quiet))
    k_end = k0 + n_win - 1
    while k_end < kmax and quiet[k_end]:
        k_end += 1
    static = (k_end - k0) / imu_rate >= 1.0 and float(np.linalg.norm(v0)) < 0.2
    gyro_bias, accel_bias = np.zeros(3), np.zeros(3)
    roll = pitch = 0.0
    if static:
        fm, wm = f[k0:k_end].mean(axis=0), w[k0:k_end].mean(axis=0)
        roll = math.atan2(-fm[0], fm[2])
        pitch = math.atan2(fm[1], math.hypot(fm[0], fm[2]))
        # the vertical accelerometer error (bias or scale factor) is |f| - g
        accel_bias = fm * (1.0 - float(earth.gravity(lat, h)) / float(np.linalg.norm(fm)))
        c0 = attitude.dcm_from_euler(roll, pitch, 0.0)
        gyro_bias = wm - c0.T @ np.array([0.0, 0.0, earth.OMEGA_E * math.sin(lat)])
        v0 = np.zeros(3)
    aligned = math.hypot(v0[0], v0[1]) >= cfg.align_speed
    azimuth = (math.atan2(v0[0], v0[1]) - mount_azimuth) if aligned else 0.0
    return Alignment(
        np.array(v0, dtype=float), roll, pitch, azimuth, aligned, static, gyro_bias, accel_bias
    )


class _Inputs:
    """The read-only inputs of a run, shared by a navigator and its forks."""

    def __init__(
        self, ds: Dataset, cfg: NavConfig, gnss_rate: float | None, denoiser: DenoiseFn
    ) -> None:
        g, t_imu = ds.gnss, ds.imu.t
        self.ds = ds
        self.t_first = float(g.t[0])
        used = thin_mask(g.t, gnss_rate) & np.isfinite(g.lat) & np.isfinite(g.h)
        first_interval = float(t_imu[1] - t_imu[0]) if len(t_imu) > 1 else 0.0
        self.used = used
        self.usable = np.nonzero(used & (g.t >= t_imu[0] - first_interval - 1e-9))[0]
        w_in, f_in = ds.imu.w, ds.imu.f
        if cfg.denoise is not None:
            w_in, f_in = denoiser(w_in, f_in, cfg.denoise)
        self.w_in, self.f_in = w_in, f_in
        self.imu_rate = 1.0 / float(np.median(np.diff(t_imu)))
        self.n_win = max(2, int(round(cfg.zupt_period * self.imu_rate)))
        self.quiet, self.w_mean, self.w_sd, self.f_sd = static_flags(
            w_in, f_in, self.n_win, cfg.static_accel_sd
        )
        self.tl, self.wl, self.fl = t_imu.tolist(), w_in.tolist(), f_in.tolist()
        self.quiet_l = self.quiet.tolist()
        # GNSS sds with the configured scale, defaults for missing ones and floors (ENU)
        sdp = g.sd_pos * cfg.gnss_sd_scale[0]
        self.sd_pos = np.maximum(
            np.where(np.isfinite(sdp), sdp, cfg.gnss_sd_default[0]), cfg.gnss_sd_floor[0]
        )
        sdv = g.sd_vel * cfg.gnss_sd_scale[1]
        self.sd_vel = np.maximum(
            np.where(np.isfinite(sdv), sdv, cfg.gnss_sd_default[1]), cfg.gnss_sd_floor[1]
        )
        self.gain = np.array([cfg.quality_gain.get(int(q), 1.0) for q in g.quality])


class Navigator:
    """One navigation run through a data set, sample by sample.

    nav = Navigator(ds, cfg, outages, gnss_rate); nav.run_until(t); nav.fork(window)
    (an independent copy, e.g. for a Monte-Carlo over outage starts); nav.result().
    `outages`: [(start, length)] seconds after the first GNSS epoch. `inverse` and
    `denoiser` are the matrix inverse and IMU de-noiser the filter uses (see the module
    docstring)."""

    def __init__(
        self,
        ds: Dataset,
        cfg: NavConfig | None = None,
        outages: Any = (),
        gnss_rate: float | None = None,
        *,
        inverse: InverseFn = gauss_jordan_inv,
        denoiser: DenoiseFn = denoise_imu,
        progress: bool = False,
    ) -> None:
        cfg = cfg or NavConfig()
        self.wall0 = time.perf_counter()
        if cfg.precision not in ("float64", "float32"):
            raise ValueError(f"precision {cfg.precision!r}: float64 or float32")
        self.cfg, self.inverse = cfg, inverse
        self.dtype = np.float64 if cfg.precision == "float64" else np.float32
        prof = cfg.profile if cfg.profile is not None else ds.profile
        self.prof: ImuProfile = prof if isinstance(prof, ImuProfile) else PROFILES[prof]
        g = ds.gnss
        span = float(g.t[-1] - g.t[0])
        check_outages(outages, span)
        self.inp = inp = _Inputs(ds, cfg, gnss_rate, denoiser)
        self.outages = list(outages)
        self.windows = outage_windows(inp.t_first, outages)
        if len(inp.usable) == 0:
            raise ValueError("no usable GNSS epoch inside the IMU data")
        # the first usable epoch outside the outages initialises the state
        free = [int(i) for i in inp.usable if not in_windows(np.array([g.t[i]]), self.windows)[0]]
        if not free:
            raise ValueError("no GNSS epoch outside the outages")
        gi0 = free[0]
        self.gi0 = gi0
        k0 = int(np.searchsorted(ds.imu.t, g.t[gi0], side="right"))
        if k0 >= len(ds.imu.t) - 2:
            raise ValueError("no IMU samples after the first usable GNSS epoch")
        self.k = self.k0 = k0
        est = ds.estimate_mounting if cfg.estimate_mounting is None else cfg.estimate_mounting
        self.est_mount = bool(est and cfg.constraints)
        sf = ds.scale_factors if cfg.scale_factors is None else cfg.scale_factors
        self.sf_on = bool(sf)
        # state layout: the 15 of the thesis, the mounting pitch and azimuth (when
        # estimated), the gyro and accelerometer scale factors (when estimated)
        self.i_sf = kalman.N_STATES + (2 if self.est_mount else 0)
        self.n = self.i_sf + (6 if self.sf_on else 0)
        m = ds.mounting
        self.misalignment = np.array(m.misalignment, dtype=float)
        al = initial_alignment(
            ds,
            cfg,
            gi0,
            k0,
            inp.quiet,
            inp.w_in,
            inp.f_in,
            inp.imu_rate,
            inp.n_win,
            float(self.misalignment[2]),
        )
        self.al = al
        self.sd = Strapdown(
            float(g.lat[gi0]),
            float(g.lon[gi0]),
            float(g.h[gi0]),
            al.v,
            attitude.quat_from_euler(al.roll, al.pitch, al.azimuth),
            dtype=self.dtype,
        )
        self.fx = self.sd._f
        self.bg = [self.fx(x) for x in al.gyro_bias]
        self.ba = [self.fx(x) for x in al.accel_bias]
        # estimated scale factors (corrected output = (raw - bias) / (1 + s), KF-GINS)
        self.sg, self.sa = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
        self.kg, self.ka = [1.0, 1.0, 1.0], [1.0, 1.0, 1.0]
        self.P = self._initial_covariance(ds, al).astype(self.dtype)
        q_scale = (
            ds.process_noise_scale if cfg.process_noise_scale is None else cfg.process_noise_scale
        )
        self.q_scale = float(q_scale)
        self.qc = kalman.noise_density(
            self.prof.gyro_arw,
            self.prof.accel_vrw,
            self.prof.gyro_gm_sd,
            self.prof.gyro_gm_tau,
            self.prof.accel_gm_sd,
            self.prof.accel_gm_tau,
        )
        self.F = np.zeros((kalman.N_STATES, kalman.N_STATES))
        self.gate = IntegrityGate(cfg, inverse, self.dtype)
        self.lever = np.array(m.lever_gnss, dtype=float)
        lv = m.lever_nhc if m.lever_nhc_vertical is None else m.lever_nhc_vertical
        levers = {0: np.array(m.lever_nhc, dtype=float), 2: np.array(lv, dtype=float)}
        self.nhc_axes = [ax for ax, s in zip((0, 2), cfg.nhc_sd, strict=True) if s is not None]
        self.nhc_levers = np.array([levers[ax] for ax in self.nhc_axes])
        self.r_nhc = np.diag([s * s for s in cfg.nhc_sd if s is not None])
        self.use_vib = self.prof.gyro_vibration > 0.0 or self.prof.accel_vibration > 0.0
        self.vib_w: np.ndarray | None = None
        self.vib_f: np.ndarray | None = None
        # loop state
        self.t_prev = self.t = float(g.t[gi0])
        self.aligned = al.aligned
        self.heading_aligned_at: float | None = self.t if al.aligned else None
        used = inp.used.copy()
        used[: gi0 + 1] = False
        self.idx_used = np.nonzero(used)[0].tolist()
        self.t_used = g.t[self.idx_used].tolist()
        self.gptr = 0
        self.vel_window = float(ds.gnss_vel_window)
        self.cum_t: list = [self.t]
        self.cum_v: list = [(0.0, 0.0, 0.0)]
        self.cve = self.cvn = self.cvu = 0.0
        self.fh_e = self.fh_n = 0.0
        self.dt_acc = self.fe_acc = self.fn_acc = self.fu_acc = 0.0
        self.wb_acc, self.fb_acc = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
        self.last_gnss_t = self.t
        self.last_gnss_speed = math.hypot(al.v[0], al.v[1])
        self.t_next_cov = self.t + cfg.cov_period
        self.t_next_nhc = self.t_next_zupt = self.t_next_hist = self.t
        self.stats = dict.fromkeys(STAT_KEYS, 0)
        self.nis_log: list = []
        self.prior_log: list = []
        self.rows: list = []
        self.hist: list = []
        self.withheld = 0
        self.smooth_log: list | None = [] if cfg.smooth else None
        self._progress = _Progress(len(inp.tl) - k0, progress)

    # -- set-up ---------------------------------------------------------------------------
    def _initial_covariance(self, ds: Dataset, al: Alignment) -> np.ndarray:
        cfg, prof = self.cfg, self.prof
        P = np.zeros((self.n, self.n))
        P[kalman.POS, kalman.POS] = np.diag(self.inp.sd_pos[self.gi0][[1, 0, 2]] ** 2)
        P[kalman.VEL, kalman.VEL] = np.eye(3) * max(0.1, cfg.gnss_sd_floor[1]) ** 2
        att = np.array(cfg.init_att_sd, dtype=float)
        if not al.aligned:
            att[2] = math.pi
        P[kalman.ATT, kalman.ATT] = np.diag(att**2)
        gyro_var = prof.gyro_bias**2 + prof.gyro_gm_sd**2
        if al.static:  # the standstill means measured the gyro biases to their noise
            gyro_var = prof.gyro_gm_sd**2 + (0.02 * DEG) ** 2
        P[kalman.GYRO, kalman.GYRO] = np.eye(3) * gyro_var
        P[kalman.ACCEL, kalman.ACCEL] = np.eye(3) * (prof.accel_bias**2 + prof.accel_gm_sd**2)
        if self.est_mount:
            P[models.MOUNT, models.MOUNT] = np.diag(np.asarray(ds.mounting_sd) ** 2)
        if self.sf_on:
            sg, sa = self.scale_factor_sd()
            i = self.i_sf
            P[i : i + 3, i : i + 3] = np.eye(3) * sg**2
            P[i + 3 : i + 6, i + 3 : i + 6] = np.eye(3) * sa**2
        return P

    def scale_factor_sd(self) -> tuple[float, float]:
        """Prior 1-sigma of the gyro and accelerometer scale factors: the profile's, or
        the generic MEMS profile's (1 %) where the profile states none."""
        from ncu.imu import GENERIC_MEMS

        return (
            self.prof.gyro_scale or GENERIC_MEMS.gyro_scale,
            self.prof.accel_scale or GENERIC_MEMS.accel_scale,
        )

    def fork(self, windows: list[tuple[float, float]] | None = None) -> Navigator:
        """An independent copy of the navigator in its current state (its solution rows
        and logs start empty), with GNSS withheld in `windows` (absolute times) from now
        on, in addition to the run's own outages."""
        c = Navigator.__new__(Navigator)
        c.__dict__.update(self.__dict__)
        c.sd = self.sd.copy()
        c.P = self.P.copy()
        c.bg, c.ba = list(self.bg), list(self.ba)
        c.sg, c.sa, c.kg, c.ka = list(self.sg), list(self.sa), list(self.kg), list(self.ka)
        c.wb_acc, c.fb_acc = list(self.wb_acc), list(self.fb_acc)
        c.misalignment = self.misalignment.copy()
        c.gate = self.gate.copy()
        c.cum_t, c.cum_v = list(self.cum_t), list(self.cum_v)
        c.stats = dict(self.stats)
        c.nis_log, c.prior_log, c.rows, c.hist = [], [], [], []
        c.smooth_log = None
        c.windows = list(self.windows) + list(windows or [])
        c._progress = _Progress(1, False)
        return c

    # -- filter ---------------------------------------------------------------------------
    def propagate(self) -> None:
        """P over the interval accumulated since the last propagation (eq. 2.39)."""
        dt = self.dt_acc
        if dt <= 0.0:
            return
        sd, prof = self.sd, self.prof
        fl = (self.fe_acc / dt, self.fn_acc / dt, self.fu_acc / dt)
        c_bl = sd.dcm()
        kalman.system_matrix(
            sd.lat, sd.height, sd.v, c_bl, fl, prof.gyro_gm_tau, prof.accel_gm_tau, out=self.F
        )
        n = self.n
        phi15 = kalman.transition(self.F, dt)
        qc = np.diag(self.qc)
        if self.vib_w is not None and self.vib_f is not None:
            # vibration: the sample-to-sample spread of the sensors (aliased vibration
            # integrates like white noise) adds to the attitude and velocity noise,
            # per body axis, rotated to the navigation frame
            imu_dt = 1.0 / self.inp.imu_rate
            qw = (prof.gyro_vibration * self.vib_w) ** 2 * imu_dt
            qf = (prof.accel_vibration * self.vib_f) ** 2 * imu_dt
            qc[kalman.ATT, kalman.ATT] += c_bl @ np.diag(qw) @ c_bl.T
            qc[kalman.VEL, kalman.VEL] += c_bl @ np.diag(qf) @ c_bl.T
        if self.q_scale != 1.0:
            # the sensors' process noise (white, vibration, Gauss-Markov drives) with
            # its sds times the scale (NavConfig.process_noise_scale, `ncu tune`)
            qc = qc * self.q_scale**2
        if self.sf_on:
            # scale factors (random constants): the corrected output's error on axis i
            # is ds_i times the mean rate / specific force on that axis (eq. 2.32-2.33
            # with the KF-GINS scale-factor columns)
            i = self.i_sf
            fa = np.zeros((n, n))
            fa[:15, :15] = self.F
            wb = np.array(self.wb_acc) / dt
            fb = np.array(self.fb_acc) / dt
            fa[kalman.ATT, i : i + 3] = -c_bl * wb
            fa[kalman.VEL, i + 3 : i + 6] = c_bl * fb
            phi = kalman.transition(fa, dt)
            q = np.zeros((n, n))
            q[:15, :15] = qc
            if self.est_mount:
                q[models.MOUNT, models.MOUNT] = np.eye(2) * self.cfg.mounting_noise**2
            qc = q
            self.wb_acc, self.fb_acc = [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]
        elif n > kalman.N_STATES:
            phi = np.eye(n)
            phi[:15, :15] = phi15
            q = np.zeros((n, n))
            q[:15, :15] = qc
            q[15:, 15:] = np.eye(n - 15) * self.cfg.mounting_noise**2
            qc = q
        else:
            phi = phi15
        phi = phi.astype(self.dtype)
        if self.smooth_log is not None:
            self.smooth_log.append(
                [self.t, phi.astype(float), self.P.astype(float), None, np.zeros(n)]
            )
        self.P = kalman.predict(self.P, phi, kalman.discrete_noise(phi, qc, dt))
        if self.smooth_log is not None:
            self.smooth_log[-1][3] = self.P.astype(float)
        self.dt_acc = self.fe_acc = self.fn_acc = self.fu_acc = 0.0

    def feedback(self, dx: np.ndarray) -> None:
        """Closed loop: the estimated errors corrected in the navigation state, the
        sensor corrections and the mounting, the error state reset to zero."""
        dx = dx.astype(float)
        if self.smooth_log:
            self.smooth_log[-1][4] += dx
        self.sd.correct(dx[0], dx[1], dx[2], dx[3:6], dx[6:9])
        for i in range(3):
            self.bg[i] = self.fx(float(self.bg[i]) + dx[9 + i])
            self.ba[i] = self.fx(float(self.ba[i]) + dx[12 + i])
        if self.est_mount:
            self.misalignment[1] -= dx[15]
            self.misalignment[2] -= dx[16]
        if self.sf_on:
            i = self.i_sf
            for j in range(3):
                self.sg[j] += float(dx[i + j])
                self.sa[j] += float(dx[i + 3 + j])
                self.kg[j] = 1.0 / (1.0 + self.sg[j])
                self.ka[j] = 1.0 / (1.0 + self.sa[j])

    def update(self, meas: models.Measurement, s_inv: np.ndarray | None = None) -> None:
        dt = self.dtype
        dx, self.P = kalman.update(
            self.P,
            np.asarray(meas.y, dtype=dt),
            np.asarray(meas.H, dtype=dt),
            np.asarray(meas.R, dtype=dt),
            lambda s: self.inverse(s, dtype=dt),
            s_inv,
        )
        self.feedback(dx)

    def gated_update(self, meas: models.Measurement) -> None:
        """An update through the integrity gate (de-weighting, rejection, resets)."""
        dt = self.dtype
        y = np.asarray(meas.y, dtype=dt)
        H = np.asarray(meas.H, dtype=dt)
        R = np.asarray(meas.R, dtype=dt)
        S = kalman.innovation_covariance(self.P, H, R)
        s_inv = self.inverse(S, dtype=dt)
        dec = self.gate.check(self.t, y, S, s_inv, list(meas.blocks))
        self.nis_log.append((self.t, dec.d2, len(y), np.asarray(y, dtype=float)))
        if dec.keep.all() and not dec.resets and np.all(dec.r_scale == 1.0):
            self.update(models.Measurement(meas.name, y, H, R), s_inv)
            return
        for b, yb in dec.resets:
            P = self.P.astype(float)
            P[b.states, b.states] += np.diag(yb**2)
            self.P = P.astype(dt)
        k = dec.keep
        if k.any():
            sc = np.sqrt(dec.r_scale[k]).astype(dt)
            R2 = R[np.ix_(k, k)] * np.outer(sc, sc)
            self.update(models.Measurement(meas.name, y[k], H[k], R2))

    def _gnss(self, i: int, w_b: np.ndarray, dv_window: np.ndarray) -> None:
        g, inp = self.inp.ds.gnss, self.inp
        gain = float(inp.gain[i])
        meas = models.gnss(
            self.sd,
            self.n,
            self.lever,
            float(g.lat[i]),
            float(g.lon[i]),
            float(g.h[i]),
            g.v[i],
            inp.sd_pos[i] * gain,
            inp.sd_vel[i] * gain,
            w_b,
            dv_window,
        )
        # the prediction before the update, for the consistency check against this
        # epoch (ncu.nav.evaluate.nees): the innovation and H P- H' (float64, not fed
        # back into the filter)
        h = np.asarray(meas.H, dtype=float)
        self.prior_log.append(
            (self.t, i, np.asarray(meas.y, dtype=float), h @ self.P.astype(float) @ h.T)
        )
        self.gated_update(meas)
        self.stats["gnss_used"] += 1
        self.sd.rebase()

    def _zupt(self, k: int) -> None:
        inp = self.inp
        meas = models.zupt(
            self.sd,
            self.n,
            np.array([float(b) for b in self.bg]),
            inp.w_mean[k],
            inp.w_sd[k],
            inp.n_win,
            self.cfg.zupt_sd,
        )
        if self.sf_on:
            w_c = (inp.w_mean[k] - np.array([float(b) for b in self.bg])) * np.array(self.kg)
            meas = replace(meas, H=models.scale_factor_columns(meas.H, self.i_sf, w_c))
        self.update(meas)
        self.stats["zupt_updates"] += 1

    def _nhc(self, w_b: np.ndarray) -> None:
        meas = models.nhc(
            self.sd,
            self.n,
            w_b,
            self.misalignment,
            self.nhc_axes,
            self.nhc_levers,
            self.r_nhc,
            mounting=self.est_mount,
        )
        if self.sf_on:
            meas = replace(meas, H=models.scale_factor_columns(meas.H, self.i_sf, w_b))
        dt = self.dtype
        S = kalman.innovation_covariance(self.P, meas.H.astype(dt), meas.R.astype(dt))
        s_inv = self.inverse(S, dtype=dt)
        if self.gate.outlier(kalman.mahalanobis2(meas.y.astype(dt), s_inv), len(meas.y)):
            self.stats["nhc_rejected"] += 1  # skidding, or the filter is lost
            return
        self.update(meas, s_inv)
        self.stats["nhc_updates"] += 1

    def _align_heading(self, v_enu: np.ndarray, sd_v: float) -> None:
        """Heading from the GNSS track (minus the mounting azimuth) the first time the
        vehicle moves: the azimuth reset to the `heading` measurement, its variance the
        measurement's, its correlations cleared."""
        meas = models.heading(
            self.sd, self.n, v_enu, float(self.misalignment[2]), sd_v, mounting=self.est_mount
        )
        self.sd.correct(0.0, 0.0, 0.0, (0.0, 0.0, 0.0), (0.0, 0.0, float(meas.y[0])))
        P = self.P.astype(float)
        P[8, :] = 0.0
        P[:, 8] = 0.0
        P[8, 8] = float(meas.R[0, 0])
        self.P = P.astype(self.dtype)

    # -- the loop -------------------------------------------------------------------------
    def _step(
        self, wx: Any, wy: Any, wz: Any, fxb: Any, fyb: Any, fzb: Any, d: float, t_end: float
    ) -> None:
        sd = self.sd
        ve0, vn0, vu0 = sd.ve, sd.vn, sd.vu
        fe, fn, fu = sd.step(wx, wy, wz, fxb, fyb, fzb, d)
        beta = d / (d + self.cfg.static_force_tau)
        self.fh_e += beta * (float(fe) - self.fh_e)
        self.fh_n += beta * (float(fn) - self.fh_n)
        self.dt_acc += d
        self.fe_acc += fe * d
        self.fn_acc += fn * d
        self.fu_acc += fu * d
        if self.sf_on:
            wb, fb = self.wb_acc, self.fb_acc
            wb[0] += float(wx) * d
            wb[1] += float(wy) * d
            wb[2] += float(wz) * d
            fb[0] += float(fxb) * d
            fb[1] += float(fyb) * d
            fb[2] += float(fzb) * d
        if self.vel_window > 0.0:
            self.cve += float(sd.ve - ve0)
            self.cvn += float(sd.vn - vn0)
            self.cvu += float(sd.vu - vu0)
            self.cum_t.append(t_end)
            self.cum_v.append((self.cve, self.cvn, self.cvu))

    def _window_increment(self, tg: float) -> np.ndarray:
        """v(tg) minus the INS mean velocity over (tg - W, tg], from the mechanization
        increments (the mean of the increments still to come after each instant)."""
        w = self.vel_window
        if w <= 0.0:
            return np.zeros(3)
        j = max(0, bisect.bisect_left(self.cum_t, tg - w) - 1)
        ts, cv = np.array(self.cum_t[j:]), np.array(self.cum_v[j:])
        grid = np.linspace(tg - w, tg, 11)
        cvg = np.column_stack([np.interp(grid, ts, cv[:, c]) for c in range(3)])
        del self.cum_t[:j]
        del self.cum_v[:j]
        return (cv[-1] - cvg).mean(axis=0)

    def _withheld(self, tg: float) -> bool:
        return any(a <= tg < b for a, b in self.windows)

    def run_until(self, t_stop: float = math.inf) -> Navigator:
        """Process the IMU samples up to t_stop (inclusive); returns self."""
        inp, cfg = self.inp, self.cfg
        tl, wl, fl = inp.tl, inp.wl, inp.fl
        g = inp.ds.gnss
        bg, ba, kg, ka = self.bg, self.ba, self.kg, self.ka
        sf = self.sf_on
        t_used, idx_used = self.t_used, self.idx_used
        n_used = len(t_used)
        k = self.k
        while k < len(tl) and tl[k] <= t_stop:
            tk = tl[k]
            if tk <= self.t_prev:
                k += 1
                continue
            wr, fr = wl[k], fl[k]
            # GNSS epochs inside this sample interval: the step is split there
            while self.gptr < n_used and t_used[self.gptr] <= tk:
                tg = t_used[self.gptr]
                i = idx_used[self.gptr]
                self.gptr += 1
                if self._withheld(tg):
                    self.withheld += 1
                    continue
                if tg > self.t_prev and sf:
                    self._step(
                        (wr[0] - bg[0]) * kg[0],
                        (wr[1] - bg[1]) * kg[1],
                        (wr[2] - bg[2]) * kg[2],
                        (fr[0] - ba[0]) * ka[0],
                        (fr[1] - ba[1]) * ka[1],
                        (fr[2] - ba[2]) * ka[2],
                        tg - self.t_prev,
                        tg,
                    )
                    self.t_prev = tg
                elif tg > self.t_prev:
                    self._step(
                        wr[0] - bg[0],
                        wr[1] - bg[1],
                        wr[2] - bg[2],
                        fr[0] - ba[0],
                        fr[1] - ba[1],
                        fr[2] - ba[2],
                        tg - self.t_prev,
                        tg,
                    )
                    self.t_prev = tg
                self.t = tg
                self.propagate()
                self.t_next_cov = tg + cfg.cov_period
                vi = g.v[i]
                speed_g = math.hypot(vi[0], vi[1]) if np.all(np.isfinite(vi[:2])) else math.nan
                if not self.aligned and speed_g >= cfg.align_speed:
                    self._align_heading(vi, float(np.max(inp.sd_vel[i][:2])))
                    self.aligned, self.heading_aligned_at = True, tg
                w_b = np.array([float(wr[0] - bg[0]), float(wr[1] - bg[1]), float(wr[2] - bg[2])])
                if sf:
                    w_b = w_b * np.array(kg)
                self._gnss(i, w_b, self._window_increment(tg))
                self.last_gnss_t = tg
                if math.isfinite(speed_g):
                    self.last_gnss_speed = speed_g
            if sf:
                wx, wy, wz = (
                    (wr[0] - bg[0]) * kg[0],
                    (wr[1] - bg[1]) * kg[1],
                    (wr[2] - bg[2]) * kg[2],
                )
                fxb, fyb, fzb = (
                    (fr[0] - ba[0]) * ka[0],
                    (fr[1] - ba[1]) * ka[1],
                    (fr[2] - ba[2]) * ka[2],
                )
                self._step(wx, wy, wz, fxb, fyb, fzb, tk - self.t_prev, tk)
            else:
                wx, wy, wz = wr[0] - bg[0], wr[1] - bg[1], wr[2] - bg[2]
                self._step(
                    wx, wy, wz, fr[0] - ba[0], fr[1] - ba[1], fr[2] - ba[2], tk - self.t_prev, tk
                )
            self.t_prev = self.t = tk
            if self.use_vib:
                self.vib_w, self.vib_f = inp.w_sd[k], inp.f_sd[k]
            if tk >= self.t_next_cov:
                self.propagate()
                self.t_next_cov = tk + cfg.cov_period
            if cfg.constraints and (tk >= self.t_next_zupt or tk >= self.t_next_nhc):
                self._constraints(k, tk, wx, wy, wz)
            if tk >= self.t_next_hist:
                self._record_history(tk)
            sd = self.sd
            self.rows.append(
                (
                    tk,
                    sd.lat,
                    sd.lon,
                    sd.height,
                    float(sd.ve),
                    float(sd.vn),
                    float(sd.vu),
                    float(sd.q0),
                    float(sd.q1),
                    float(sd.q2),
                    float(sd.q3),
                )
            )
            self._progress(k - self.k0)
            k += 1
        self.k = k
        return self

    def _constraints(self, k: int, tk: float, wx: Any, wy: Any, wz: Any) -> None:
        cfg, inp, sd = self.cfg, self.inp, self.sd
        speed = math.hypot(float(sd.ve), float(sd.vn))
        # standstill: IMU quiet, corrected gyro mean near zero, and the vehicle not seen
        # moving (recent GNSS speed, else the INS speed)
        still = (
            inp.quiet_l[k]
            and math.hypot(self.fh_e, self.fh_n) < cfg.static_force
            and bool(
                np.all(
                    np.abs(inp.w_mean[k] - np.array([float(b) for b in self.bg])) < cfg.static_gyro
                )
            )
        )
        if still:
            if tk - self.last_gnss_t <= 1.5:
                still = self.last_gnss_speed < cfg.zupt_max_speed
            else:
                still = speed < 3.0 * cfg.zupt_max_speed
        if still:
            if tk >= self.t_next_zupt:
                self.propagate()
                self.t_next_cov = tk + cfg.cov_period
                self._zupt(k)
                self.t_next_zupt = tk + cfg.zupt_period
        elif self.aligned and tk >= self.t_next_nhc and speed > cfg.nhc_min_speed:
            self.propagate()
            self.t_next_cov = tk + cfg.cov_period
            self._nhc(np.array([float(wx), float(wy), float(wz)]))
            self.t_next_nhc = tk + cfg.nhc_period

    def _record_history(self, tk: float) -> None:
        P = self.P.astype(float)
        self.hist.append(
            (
                tk,
                [float(b) for b in self.bg],
                [float(b) for b in self.ba],
                np.sqrt(np.diag(P)),
                P[:6, :6].copy(),
                np.degrees(self.misalignment[1:]).copy(),
                list(self.sg) + list(self.sa),
            )
        )
        self.t_next_hist = tk + self.cfg.history_period

    # -- result ---------------------------------------------------------------------------
    def result(self) -> NavResult:
        """The solution at every processed IMU sample and the run statistics."""
        self._progress.done()
        inp = self.inp
        g = inp.ds.gnss
        sol = np.array(self.rows)
        c_bl = attitude.dcm_from_quat(sol[:, 7:11])
        rpy = np.column_stack(attitude.euler_from_dcm(c_bl))
        arm = c_bl @ self.lever
        from ncu import earth

        m, n = earth.radii(sol[:, 1])
        wall = time.perf_counter() - self.wall0
        duration = float(sol[-1, 0] - sol[0, 0])
        stats: dict = dict(self.stats)
        for k, v in self.gate.counts.items():
            stats[f"gnss_{k}"] = stats.get(f"gnss_{k}", 0) + v
        withheld = in_windows(g.t, self.windows)
        stats.update(
            {
                "gnss_epochs": int(len(g)),
                "gnss_withheld": int(withheld.sum()),
                "static_alignment": bool(self.al.static),
                "heading_aligned_at": self.heading_aligned_at,
                "wall_time_s": wall,
                "duration_s": duration,
                "realtime_factor": duration / wall if wall > 0 else math.inf,
                "imu_rate_hz": inp.imu_rate,
                "precision": self.cfg.precision,
                "constraints": self.cfg.constraints,
                "profile": self.prof.name,
                "states": self.n,
                "mounting_estimated": self.est_mount,
                "scale_factors": self.sf_on,
                "process_noise_scale": self.q_scale,
                "misalignment_deg": [float(x) for x in np.degrees(self.misalignment)],
                "denoise": self.cfg.denoise is not None,
                "gate_log": self.gate.log,
                "nis_log": self.nis_log,
            }
        )
        used_all = inp.used & ~withheld
        used_all[: self.gi0] = False
        used_all[self.gi0] = True
        hist = self.hist
        return NavResult(
            t=sol[:, 0],
            lat=sol[:, 1],
            lon=sol[:, 2],
            h=sol[:, 3],
            v=sol[:, 4:7],
            rpy=rpy,
            ant_lat=sol[:, 1] + arm[:, 1] / (m + sol[:, 3]),
            ant_lon=sol[:, 2] + arm[:, 0] / ((n + sol[:, 3]) * np.cos(sol[:, 1])),
            ant_h=sol[:, 3] + arm[:, 2],
            in_outage=in_windows(sol[:, 0], self.windows),
            bias_t=np.array([x[0] for x in hist]),
            gyro_bias=np.array([x[1] for x in hist]).reshape(-1, 3),
            accel_bias=np.array([x[2] for x in hist]).reshape(-1, 3),
            state_sd=np.array([x[3] for x in hist]).reshape(len(hist), -1),
            cov_pv=np.array([x[4] for x in hist]).reshape(-1, 6, 6),
            mounting_deg=np.array([x[5] for x in hist]).reshape(-1, 2),
            scale_factors=np.array([x[6] for x in hist]).reshape(-1, 6),
            stats=stats,
            outages=list(self.windows),
            gnss_used=used_all,
            gnss_prior=list(self.prior_log),
            imu_w=inp.w_in,
            imu_f=inp.f_in,
            smooth_log=self.smooth_log,
        )


def run(
    ds: Dataset,
    cfg: NavConfig | None = None,
    outages: Any = (),
    gnss_rate: float | None = None,
    progress: bool = False,
    *,
    inverse: InverseFn = gauss_jordan_inv,
    denoiser: DenoiseFn = denoise_imu,
) -> NavResult:
    """Navigate through `ds`. `outages`: [(start, length)] seconds after the first GNSS
    epoch; `gnss_rate`: thin the GNSS to this rate (Hz). Returns the solution at every
    IMU sample and the run statistics (and, with cfg.smooth, the RTS smoother's)."""
    nav = Navigator(
        ds, cfg, outages, gnss_rate, inverse=inverse, denoiser=denoiser, progress=progress
    )
    res = nav.run_until().result()
    if nav.cfg.smooth:
        from ncu.nav.smoother import smooth

        res.smoothed = smooth(res)
    return res
