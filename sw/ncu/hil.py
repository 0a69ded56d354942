"""Hardware in the loop (docs/design.md §4.5): the navigator running as the NCU's
processor, with ncu_top's cores in place of their bit-true models.

The processor's program (`navigate`) is plain blocking Python; it reaches the hardware
through a `Processor`, three blocking calls that a cocotb bench (sim/test_system.py)
implements on ncu_top's ports:

  - `matinv(words)`: a 6x6 frame (36 binary32 words) through matinv6x6 on FSL0;
    returns the 36 words of the inverse and the status word;
  - `dwt(header, samples)`: one window through dwt_db5_pipeline on FSL1; returns the
    samples and the status word;
  - `write_record(data)`: the bytes of a navigation record (ncu.navrecord) into the
    UART's TX FIFO through its OPB registers.

Every 6x6 inverse of the float32 filter goes to matinv6x6 (the smaller ones, of the NHC
and of a partial update, stay in software, as on the processor), every IMU window of a
de-noised channel to dwt_db5_pipeline, and a record is written every `record_every`
IMU epochs (1: every epoch). The run must give the solution of the all-software run
(`software_run`: the same navigator with ncu.linalg.gauss_jordan_inv in float32 and
ncu.wavelet's fixed-point model) bit for bit (`compare`).

`run_hw` runs the bench from a repository checkout through sim/harness.py (`ncu nav
--hw`).
"""

from __future__ import annotations

import os
import pickle
import sys
import tempfile
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from ncu import attitude, linalg, navrecord
from ncu.cli import UserError
from ncu.nav.config import CHANNELS, Denoise, NavConfig
from ncu.nav.navigator import Navigator
from ncu.nav.result import NavResult
from ncu.records import Dataset, GnssData, ImuData, Truth
from ncu.wavelet import denoise_signal, frame_header

#: ncu_top's clock in the bench (the thesis' system clock)
CLK_HZ = 50_000_000


class Processor(Protocol):
    """The hardware as the processor's program sees it (blocking calls)."""

    def matinv(self, words: list[int]) -> tuple[list[int], int]: ...

    def dwt(self, header: int, samples: list[int]) -> tuple[list[int], int]: ...

    def write_record(self, data: bytes) -> None: ...


@dataclass
class HilJob:
    """One hardware-in-the-loop run: the data, the filter settings (made binary32 with
    the fixed-point de-noiser by `hw_config`), the outages ([(start, length)] s after
    the first GNSS epoch), the GNSS rate, a record every `record_every` IMU epochs."""

    ds: Dataset
    cfg: NavConfig
    outages: list[tuple[float, float]] = field(default_factory=list)
    gnss_rate: float | None = None
    record_every: int = 1
    label: str = ""


def hw_config(cfg: NavConfig) -> NavConfig:
    """The settings the hardware runs: binary32 filter (matinv6x6), the fixed-point
    de-noiser (dwt_db5_pipeline) when de-noising is on."""
    cfg = replace(cfg, precision="float32", smooth=False)
    if cfg.denoise is not None:
        cfg = replace(cfg, denoise=replace(cfg.denoise, model="fixed"))
    return cfg


# ------------------------------------------------------------------------ the cores' faces
def inverse_fn(proc: Processor, log: dict[str, int]) -> Callable[..., np.ndarray]:
    """The navigator's `inverse`: 6x6 binary32 matrices through matinv6x6, smaller ones
    (and float64) by the software model."""

    def inverse(s: np.ndarray, dtype: Any = np.float32) -> np.ndarray:
        s = np.asarray(s)
        if s.shape != (6, 6) or np.dtype(dtype) != np.float32:
            log["software"] = log.get("software", 0) + 1
            return linalg.gauss_jordan_inv(s, dtype=dtype)
        out, status = proc.matinv(linalg.to_words(s.astype(np.float32)))
        log["frames"] = log.get("frames", 0) + 1
        if status & 0x7:
            log["flagged"] = log.get("flagged", 0) + 1
        return linalg.from_words(out).reshape(6, 6).copy()

    return inverse


def denoiser_fn(
    proc: Processor, log: dict[str, int]
) -> Callable[[np.ndarray, np.ndarray, Denoise], tuple[np.ndarray, np.ndarray]]:
    """The navigator's `denoiser`: ncu.nav.denoise_imu with every window of every
    de-noised channel through dwt_db5_pipeline (tag = channel index)."""

    def denoise(w: np.ndarray, f: np.ndarray, cfg: Denoise) -> tuple[np.ndarray, np.ndarray]:
        w, f = w.copy(), f.copy()
        for i, name in enumerate(CHANNELS):
            levels = cfg.levels.get(name, 0)
            if not levels:
                continue

            def kernel(xi: np.ndarray, lv: int, mode: str, tag: int = i) -> np.ndarray:
                out, status = proc.dwt(
                    frame_header(lv, mode, tag), [int(v) & 0xFFFFFFFF for v in xi]
                )
                log["frames"] = log.get("frames", 0) + 1
                if status & 0x10000:
                    log["saturated"] = log.get("saturated", 0) + 1
                assert (status >> 8) & 0xFF == tag and not status & 0x60000, (
                    f"dwt status 0x{status:08x} for channel {CHANNELS[tag]}"
                )
                words = np.array(out, dtype=np.int64)
                return np.where(words >= 1 << 31, words - (1 << 32), words)

            arr, fs = (w, cfg.gyro_full_scale) if i < 3 else (f, cfg.accel_full_scale)
            arr[:, i % 3] = denoise_signal(
                arr[:, i % 3],
                levels,
                mode=cfg.mode,
                model="fixed",
                window=cfg.window,
                full_scale=fs,
                kernel=kernel,
            )
        return w, f

    return denoise


# ------------------------------------------------------------------------ records
def record_of(nav: Navigator, row: tuple, gnss_used_before: int) -> navrecord.NavRecord:
    """The navigation record of one solution row of `nav` (t, lat, lon, h, vE, vN, vU,
    q0..q3)."""
    q = np.array([float(x) for x in row[7:11]])
    roll, pitch, heading = (float(x) for x in attitude.euler_from_dcm(attitude.dcm_from_quat(q)))
    status = 0
    if nav.stats["gnss_used"] > gnss_used_before:
        status |= navrecord.STATUS_GNSS
    if any(a <= row[0] < b for a, b in nav.windows):
        status |= navrecord.STATUS_OUTAGE
    if nav.aligned:
        status |= navrecord.STATUS_ALIGNED
    return navrecord.NavRecord(
        float(row[0]),
        float(row[1]),
        float(row[2]),
        float(row[3]),
        (float(row[4]), float(row[5]), float(row[6])),
        (roll, pitch, heading),
        status,
    )


# ------------------------------------------------------------------------ the program
@dataclass
class HilRun:
    """What the processor's program produced: the solution, the records it wrote, the
    counts of core calls."""

    result: NavResult
    records: list[bytes]
    inverses: dict[str, int]
    denoised: dict[str, int]


def navigate(job: HilJob, proc: Processor) -> HilRun:
    """The processor's program: the navigator with the cores, one record per
    `record_every` epochs written to the UART as the epoch is computed."""
    inv_log: dict[str, int] = {}
    dwt_log: dict[str, int] = {}
    nav = Navigator(
        job.ds,
        hw_config(job.cfg),
        job.outages,
        job.gnss_rate,
        inverse=inverse_fn(proc, inv_log),
        denoiser=denoiser_fn(proc, dwt_log),
    )
    tl = nav.inp.tl
    records: list[bytes] = []
    emitted = 0
    used = nav.stats["gnss_used"]
    while nav.k < len(tl):
        nav.run_until(tl[nav.k])
        while emitted < len(nav.rows):
            if emitted % job.record_every == 0:
                data = navrecord.encode(record_of(nav, nav.rows[emitted], used))
                used = nav.stats["gnss_used"]
                proc.write_record(data)
                records.append(data)
            emitted += 1
    return HilRun(nav.result(), records, inv_log, dwt_log)


def software_run(job: HilJob) -> NavResult:
    """The all-software run the hardware run must equal: the same settings with the
    bit-true models (gauss_jordan_inv float32, the fixed-point de-noiser)."""
    return Navigator(job.ds, hw_config(job.cfg), job.outages, job.gnss_rate).run_until().result()


SOLUTION_FIELDS = (
    "t",
    "lat",
    "lon",
    "h",
    "v",
    "rpy",
    "ant_lat",
    "ant_lon",
    "ant_h",
    "gyro_bias",
    "accel_bias",
    "state_sd",
    "imu_w",
    "imu_f",
)


def compare(hw: NavResult, sw: NavResult) -> list[str]:
    """The fields of two solutions that differ in any bit (empty: identical)."""
    diffs = []
    for name in SOLUTION_FIELDS:
        a, b = np.asarray(getattr(hw, name)), np.asarray(getattr(sw, name))
        if a.shape != b.shape:
            diffs.append(f"{name}: shape {a.shape} vs {b.shape}")
            continue
        bad = a.tobytes() != b.tobytes()
        if bad:
            n = int(np.sum(~((a == b) | (np.isnan(a) & np.isnan(b)))))
            diffs.append(f"{name}: {n} of {a.size} values differ")
    keys = ("gnss_used", "gnss_withheld", "nhc_updates", "zupt_updates", "nhc_rejected")
    for k in keys:
        if hw.stats.get(k) != sw.stats.get(k):
            diffs.append(f"stats[{k}]: {hw.stats.get(k)} vs {sw.stats.get(k)}")
    return diffs


# ------------------------------------------------------------------------ data
def segment(ds: Dataset, start: float, length: float) -> Dataset:
    """The part of `ds` from `start` s after its first GNSS epoch for `length` s (IMU,
    GNSS and truth)."""
    t0 = float(ds.gnss.t[0]) + start
    t1 = t0 + length
    mi = (ds.imu.t >= t0) & (ds.imu.t <= t1)
    mg = (ds.gnss.t >= t0) & (ds.gnss.t <= t1)
    g = ds.gnss
    gnss = GnssData(
        *(getattr(g, k)[mg] for k in ("t", "lat", "lon", "h", "v", "sd_pos", "sd_vel", "quality"))
    )
    truth = ds.truth
    if truth is not None:
        mt = (truth.t >= t0) & (truth.t <= t1)
        truth = Truth(*(getattr(truth, k)[mt] for k in truth.__dataclass_fields__))
    return replace(
        ds,
        name=f"{ds.name} [{start:g}+{length:g} s]",
        imu=ImuData(ds.imu.t[mi], ds.imu.w[mi], ds.imu.f[mi]),
        gnss=gnss,
        truth=truth,
    )


# ------------------------------------------------------------------------ through the bench
def checkout() -> Path:
    """The repository checkout this package runs from (it has sim/harness.py and
    hdl/ncu_top.core), else a UserError: the hardware run needs the HDL and benches."""
    for base in (Path(__file__).resolve().parents[2], Path.cwd()):
        if (base / "sim" / "harness.py").exists() and (base / "hdl" / "ncu_top.core").exists():
            return base
    raise UserError(
        "--hw runs the cocotb bench sim/test_system.py on hdl/ncu_top.v: it "
        "needs the repository checkout (run it from a clone: make setup, then "
        ".venv/bin/ncu nav --hw ...)"
    )


def bench_parameters(job: HilJob) -> dict[str, int]:
    """ncu_top's parameters for a run: 50 MHz, the fastest line the UART allows (a
    simulation-only baud rate), the de-noiser's window."""
    window = job.cfg.denoise.window if job.cfg.denoise is not None else 75
    return {"C_UART_CLK_FREQ": CLK_HZ, "C_UART_BAUDRATE": CLK_HZ // 64, "C_DWT_WINDOW": window}


def run_hw(job: HilJob) -> tuple[HilRun, dict]:
    """Run `job` on ncu_top in the cocotb bench (through sim/harness.py); returns the
    processor's run and the cycle accounting."""
    root = checkout()
    if str(root / "sim") not in sys.path:
        sys.path.insert(0, str(root / "sim"))
    import harness  # type: ignore[import-not-found]

    with tempfile.TemporaryDirectory(prefix="ncu-hil-") as tmp:
        job_path, out_path = Path(tmp) / "job.pkl", Path(tmp) / "run.pkl"
        job_path.write_bytes(pickle.dumps(job))
        outside_pytest = "PYTEST_CURRENT_TEST" not in os.environ
        if outside_pytest:  # the harness names the run's folder after it
            os.environ["PYTEST_CURRENT_TEST"] = "ncu_nav_hw"
        try:
            harness.run(
                core="ncu_top",
                target="sim",
                module="test_system",
                testcase="hil_navigation",
                parameters=bench_parameters(job),
                extra_env={"NCU_HIL_JOB": str(job_path), "NCU_HIL_OUT": str(out_path)},
            )
        finally:
            if outside_pytest:
                os.environ.pop("PYTEST_CURRENT_TEST", None)
        run, cycles = pickle.loads(out_path.read_bytes())
    return run, cycles


def format_cycles(c: dict) -> str:
    """The cycle accounting of a hardware run as text."""
    lines = [
        f"hardware in the loop: {c['cycles']:,} simulated cycles at "
        f"{c['clock_hz'] / 1e6:g} MHz ({c['epochs']:,} IMU epochs, "
        f"{c['cycles'] / max(c['epochs'], 1):,.0f} per epoch)"
    ]
    for key, title in (("matinv", "matinv6x6 (FSL0)"), ("dwt", "dwt_db5_pipeline (FSL1)")):
        d = c[key]
        if not d["frames"]:
            lines.append(f"  {title}: no frames")
            continue
        lines.append(
            f"  {title}: {d['frames']:,} frames, {d['cycles']:,} cycles "
            f"(put {d['put']:,}, compute {d['compute']:,}, get {d['get']:,}); per "
            f"frame {d['cycles'] / d['frames']:,.1f}, "
            f"{CLK_HZ / (d['cycles'] / d['frames']):,.0f} frames/s at 50 MHz"
        )
    o, u = c["opb"], c["uart"]
    lines.append(
        f"  OPB: {o['transfers']:,} transfers, {o['cycles']:,} cycles "
        f"({o['writes']:,} TX writes, {o['reads']:,} status reads)"
    )
    lines.append(
        f"  UART: {u['bytes']:,} bytes in {u['records']:,} records, line "
        f"{u['line_cycles']:,} cycles ({u['line_cycles'] / max(u['bytes'], 1):.1f} "
        f"per byte at {u['baud']:,} baud), processor waited {u['wait_cycles']:,} "
        "cycles for FIFO room"
    )
    return "\n".join(lines)
