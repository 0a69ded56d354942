"""Figures of a navigation run (PNG, Matplotlib's Agg backend): trajectory with the
outages marked, north/east position error against time, velocity (thesis figs.
4.3–4.6), attitude and sensor-error estimates, and raw vs de-noised IMU signal with
their power spectral densities (figs. 4.9–4.11)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy.signal import welch  # noqa: E402

from ncu import earth  # noqa: E402
from ncu import nav as navigate  # noqa: E402
from ncu.data import Dataset  # noqa: E402

OUTAGE_COLOR = "#d62728"


def _shade(ax: Any, res: navigate.NavResult, t0: float) -> None:
    for i, (a, b) in enumerate(res.outages):
        ax.axvspan(
            a - t0,
            b - t0,
            color=OUTAGE_COLOR,
            alpha=0.12,
            lw=0,
            label="GNSS outage" if i == 0 else None,
        )


def _reference_enu(ds: Dataset, lat0: float, lon0: float, h0: float) -> Any:
    t, lat, lon, h, source = navigate.reference_track(ds)
    return t, earth.enu_offset(lat, lon, h, lat0, lon0, h0), source


def trajectory(res: navigate.NavResult, ds: Dataset, path: Path) -> None:
    """East/north of the reference and of the solution; the solution inside outages in
    red, the outage starts numbered."""
    lat0, lon0, h0 = res.ant_lat[0], res.ant_lon[0], res.ant_h[0]
    t_ref, ref, source = _reference_enu(ds, lat0, lon0, h0)
    sol = earth.enu_offset(res.ant_lat, res.ant_lon, res.ant_h, lat0, lon0, h0)
    fig, ax = plt.subplots(figsize=(8, 7))
    ax.plot(ref[:, 0], ref[:, 1], color="0.6", lw=2.5, label=f"reference ({source})")
    ax.plot(sol[:, 0], sol[:, 1], color="#1f77b4", lw=1.0, label="GNSS/INS solution")
    for i, (a, b) in enumerate(res.outages):
        m = (res.t >= a) & (res.t < b)
        if m.any():
            ax.plot(
                sol[m, 0],
                sol[m, 1],
                color=OUTAGE_COLOR,
                lw=1.8,
                label="solution in outages" if i == 0 else None,
            )
            ax.annotate(str(i + 1), sol[m][0, :2], fontsize=8, color=OUTAGE_COLOR)
    ax.plot(*sol[0, :2], "k^", label="start")
    ax.set_xlabel("east [m]")
    ax.set_ylabel("north [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(alpha=0.3)
    ax.legend(loc="best", fontsize=8)
    ax.set_title(f"Trajectory: {ds.name}")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def position_error(res: navigate.NavResult, ds: Dataset, summary: dict, path: Path) -> None:
    """North and east error against the reference over time, and the horizontal error
    with the filter's 1-sigma (thesis figs. 4.4–4.5)."""
    t, dn, de, source = navigate.horizontal_errors(res, ds)
    t0 = float(ds.gnss.t[0])
    fig, axs = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
    for ax, e, name in ((axs[0], dn, "north"), (axs[1], de, "east")):
        ax.plot(t - t0, e, lw=0.8)
        _shade(ax, res, t0)
        ax.set_ylabel(f"{name} error [m]")
        ax.grid(alpha=0.3)
    h = np.hypot(dn, de)
    axs[2].plot(t - t0, h, lw=0.8, label="horizontal error")
    sig = np.hypot(res.state_sd[:, 0], res.state_sd[:, 1])
    axs[2].plot(res.bias_t - t0, sig, "k--", lw=0.8, label="filter 1-sigma")
    _shade(axs[2], res, t0)
    axs[2].set_yscale("log")
    axs[2].set_ylabel("horizontal [m]")
    axs[2].set_xlabel(f"time since first GNSS epoch [s] (reference: {source})")
    axs[2].grid(alpha=0.3, which="both")
    axs[2].legend(fontsize=8, loc="upper left")
    mm = summary.get("mean_max_horizontal_error_m")
    axs[0].set_title(
        f"Position error: {ds.name}"
        + (f" — mean of the outage maxima {mm:.2f} m" if mm is not None else "")
    )
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def velocity(res: navigate.NavResult, ds: Dataset, path: Path) -> None:
    """vE, vN, vU of the solution and of the reference (truth or GNSS) (fig. 4.6)."""
    t0 = float(ds.gnss.t[0])
    if ds.truth is not None:
        tr, vr, lab = ds.truth.t, ds.truth.v, "truth"
    else:
        tr, vr, lab = ds.gnss.t, ds.gnss.v, "GNSS (all epochs)"
    fig, axs = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
    for i, name in enumerate(("east", "north", "up")):
        axs[i].plot(tr - t0, vr[:, i], color="0.6", lw=2.0, label=lab)
        axs[i].plot(res.t - t0, res.v[:, i], lw=0.8, label="solution")
        _shade(axs[i], res, t0)
        axs[i].set_ylabel(f"v {name} [m/s]")
        axs[i].grid(alpha=0.3)
    axs[0].legend(fontsize=8, loc="upper right")
    axs[0].set_title(f"Velocity: {ds.name}")
    axs[2].set_xlabel("time since first GNSS epoch [s]")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def attitude_and_biases(res: navigate.NavResult, ds: Dataset, path: Path) -> None:
    """Roll and pitch, azimuth (unwrapped), the estimated gyro drifts and accelerometer
    biases."""
    t0 = float(ds.gnss.t[0])
    fig, axs = plt.subplots(4, 1, figsize=(10, 10), sharex=True)
    for i, name in enumerate(("roll", "pitch")):
        axs[0].plot(res.t - t0, np.degrees(res.rpy[:, i]), lw=0.8, label=name)
    axs[0].set_ylabel("roll, pitch [deg]")
    axs[0].legend(fontsize=8)
    axs[1].plot(res.t - t0, np.degrees(np.unwrap(res.rpy[:, 2])), lw=0.8)
    axs[1].set_ylabel("azimuth [deg]\n(unwrapped)")
    for i, name in enumerate("xyz"):
        axs[2].plot(
            res.bias_t - t0, np.degrees(res.gyro_bias[:, i]) * 3600, lw=0.8, label=f"gyro {name}"
        )
        axs[3].plot(
            res.bias_t - t0, res.accel_bias[:, i] / 9.80665e-3, lw=0.8, label=f"accel {name}"
        )
    axs[2].set_ylabel("gyro drift [deg/h]")
    axs[3].set_ylabel("accel bias [mg]")
    for ax in axs:
        _shade(ax, res, t0)
        ax.grid(alpha=0.3)
    axs[2].legend(fontsize=8)
    axs[3].legend(fontsize=8)
    axs[3].set_xlabel("time since first GNSS epoch [s]")
    axs[0].set_title(f"Attitude and sensor errors: {ds.name}")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def denoise(
    ds: Dataset, w_dn: np.ndarray, f_dn: np.ndarray, path: Path, span: float = 10.0
) -> None:
    """Raw against de-noised samples over `span` seconds for the yaw rate and the
    forward specific force, and their power spectral densities (figs. 4.9–4.11)."""
    t = ds.imu.t
    fs = 1.0 / float(np.median(np.diff(t)))
    k0 = int(np.searchsorted(t, t[0] + 0.5 * (t[-1] - t[0])))
    k1 = min(len(t), k0 + int(span * fs))
    chans = [
        ("wz [deg/s]", np.degrees(ds.imu.w[:, 2]), np.degrees(w_dn[:, 2])),
        ("fy [m/s^2]", ds.imu.f[:, 1], f_dn[:, 1]),
    ]
    fig, axs = plt.subplots(2, 2, figsize=(12, 7))
    for row, (name, raw, den) in enumerate(chans):
        axs[row, 0].plot(t[k0:k1] - t[0], raw[k0:k1], color="0.6", lw=0.8, label="raw")
        axs[row, 0].plot(t[k0:k1] - t[0], den[k0:k1], lw=1.0, label="de-noised")
        axs[row, 0].set_ylabel(name)
        axs[row, 0].legend(fontsize=8)
        axs[row, 0].grid(alpha=0.3)
        for x, lab in ((raw, "raw"), (den, "de-noised")):
            fr, p = welch(x, fs=fs, nperseg=1024)
            axs[row, 1].semilogy(fr, p, lw=0.9, label=lab)
        axs[row, 1].set_ylabel(f"PSD of {name.split()[0]}")
        axs[row, 1].grid(alpha=0.3, which="both")
        axs[row, 1].legend(fontsize=8)
    axs[1, 0].set_xlabel("time [s]")
    axs[1, 1].set_xlabel("frequency [Hz]")
    axs[0, 0].set_title("Wavelet de-noising (db5, non-overlapping windows)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def all_figures(
    res: navigate.NavResult, ds: Dataset, summary: dict, out: Path, denoised: bool
) -> list[Path]:
    """Write every figure of a run into `out`; returns the paths."""
    out = Path(out)
    paths = [
        out / "trajectory.png",
        out / "position_error.png",
        out / "velocity.png",
        out / "attitude.png",
    ]
    trajectory(res, ds, paths[0])
    position_error(res, ds, summary, paths[1])
    velocity(res, ds, paths[2])
    attitude_and_biases(res, ds, paths[3])
    if denoised and res.imu_w is not None and res.imu_f is not None:
        paths.append(out / "denoise.png")
        denoise(ds, res.imu_w, res.imu_f, paths[-1])
    return paths
