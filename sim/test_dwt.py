"""hdl/dwt/dwt_db5_pipeline.v between two fsl_if links (sim/tb/tb_dwt.v), against the bit-true
model ncu.wavelet.core_frame / denoise_fixed and against float64 PyWavelets.

Every frame's output words go through an in-order scoreboard against the model (bit
exact, control bits included). On top of that:

- against float64 (`against_float64`, `bit_exact`): each de-noised sample / coefficient
  must lie within ncu.wavelet.error_bound of the float64 result. The bound is derived
  per word from the word lengths (see error_bound's docstring): tap quantization
  (|h_q - h| applied to the reference values), the rounding to 6 fraction bits at every
  level (2^-7 LSB), the median moving by at most the largest coefficient error plus the
  2-bit truncation, the K_j quantization (2^-15) and the final roundings, propagated
  through the absolute analysis / synthesis operators. Soft thresholding is 1-Lipschitz
  in the coefficient and in T, so it adds dT. Hard thresholding is discontinuous at
  |y| = T: a coefficient with ||y| - T| within its error plus dT may be kept by one side
  and zeroed by the other, so its allowance is |y| + e (all others keep e or 0). Mode 2
  must also reconstruct with an RMS error below 1e-4 of full scale over random
  full-scale windows.
- PyWavelets' stored MATLAB R2012a results (sym, db5, N = 10 and 11) through mode 3 at
  one level (`matlab`), with the input quantization added to the bound.
- windows of the six channels of the recorded drive (data/drive_0708), scaled
  to the sample width (`real_drive`).
- random idle / back-pressure, back-to-back frames with different headers, bad
  headers, truncated frames, reset in mid-frame (input, compute and output phases),
  input and output saturation, coefficients exactly at the threshold (hard keeps only
  |y| > T).
- the overlap of frames (`overlap`, issue 13): a truncated frame, a bad header and a good
  frame right behind a 5-level one (the next header read before the previous status
  word is written), a reset while the next frame arrives and the previous one computes.
- cycles (`latency`, make latency): header accepted to status written, unstalled; the
  fastest configuration must take at most 1,000 cycles for 75 samples, 5 levels, soft;
  the frame period back to back, asserted against the overlap it should give (exact).

Run time: `pytest --durations`; the 1- and 2-MAC configurations send fewer frames
(see CONFIGS). Under Verilator they passed before issue 13 and were not run since.
"""

from __future__ import annotations

import random
from dataclasses import dataclass
from pathlib import Path

import cocotb
import numpy as np
import pytest
from cocotb.triggers import ClockCycles, ReadOnly, RisingEdge
from cocotb.utils import get_sim_time

import harness
from bfm.bench import pauses
from bfm.fsl import FslWord, KernelBench
from bfm.scoreboard import Scoreboard
from ncu import wavelet as wv

PERIOD_NS = 10
DRIVE = harness.ROOT / "data" / "drive_0708" / "imu_1934.csv"
MODE_NAMES = ["soft", "hard", "none", "coefficients"]

# thesis §3.4.5: 3 levels for wx, wy, fz, 5 for fx, fy, wz; the CSV holds ax ay az gx gy gz
DRIVE_CHANNELS = [
    ("fx [g]", 0, 5),
    ("fy [g]", 1, 5),
    ("fz [g]", 2, 3),
    ("wx [deg/s]", 3, 3),
    ("wy [deg/s]", 4, 3),
    ("wz [deg/s]", 5, 5),
]
# MicroBlaze C, 75 samples (thesis): (SRAM, cached SRAM, BRAM) cycles
THESIS_CYCLES = {3: (922_296, 199_075, 147_829), 5: (1_228_636, 273_555, 196_361)}


def fmt_word(w) -> str:
    return f"({w[0]:#010x}, {w[1]})" if isinstance(w, tuple) else repr(w)


@dataclass
class Frame:
    """One input frame: header word and samples (signed ints, sent as 32-bit words)."""

    header: int
    samples: np.ndarray

    def words(self) -> list[tuple[int, int]]:
        return [(self.header, 1)] + [(int(v) & 0xFFFFFFFF, 0) for v in self.samples]


def signed32(v: int) -> int:
    return v - (1 << 32) if v & 0x80000000 else v


class TB(KernelBench):
    def __init__(self, dut) -> None:
        super().__init__(dut, PERIOD_NS)
        self.n = harness.param("C_WINDOW", 75)
        self.max_levels = harness.param("C_MAX_LEVELS", 5)
        self.d = harness.param("C_DATA_WIDTH", 16)
        self.fmt = wv.fixed_format(
            self.d, harness.param("C_COEF_FRAC", wv.default_coef_frac(self.d))
        )
        self.macs = harness.param("C_MACS", 10)
        self.median_style = harness.param("C_MEDIAN_STYLE", 1)
        assert len(dut.in_data) == 32 and len(dut.out_data) == 32
        assert len(dut.dut.FSL_S_Data) == 32
        self.seed = cocotb.RANDOM_SEED
        self.rng = np.random.default_rng(self.seed)
        self.prng = random.Random(self.seed)
        self.log.info(
            "seed %d: N=%d J<=%d D=%d C=%d MACs=%d median style %d",
            self.seed,
            self.n,
            self.max_levels,
            self.d,
            self.fmt.coef_frac,
            self.macs,
            self.median_style,
        )
        # cycles per frame, unstalled, with a wide margin (the slowest configuration,
        # 1 MAC and the serial median at D = 24, takes about 9,000 for N = 75, J = 5)
        p = 10 // self.macs
        self.frame_cycles = (
            12 * p * (self.n + 20) + (self.fmt.median_bits + 4) * ((self.n + 9) // 2 + 4) * 6 + 1000
        )

    async def reset(self, cycles: int = 3) -> None:
        await super().reset(cycles)

    # ------------------------------------------------------------------ frames
    def header(self, levels: int, mode: str, tag: int) -> int:
        return wv.frame_header(levels, mode, tag)

    def window(self, kind: str) -> np.ndarray:
        """A window of C_WINDOW samples: 'uniform' full-scale uniform, 'signal' a few
        sinusoids plus white noise (what the thresholds are for), 'small' low-amplitude
        noise (a median of a few LSB), 'extreme' +-full scale (worst-case growth)."""
        lo, hi = self.fmt.sample_min, self.fmt.sample_max
        n, rng = self.n, self.rng
        if kind == "uniform":
            return rng.integers(lo, hi + 1, n)
        if kind == "signal":
            t = np.arange(n)
            amp = hi * rng.uniform(0.05, 0.6)
            x = amp * np.sin(2 * np.pi * rng.uniform(0.002, 0.05) * t + rng.uniform(0, 6))
            x += amp * rng.uniform(0.01, 0.3) * rng.standard_normal(n)
            return np.clip(np.round(x), lo, hi).astype(np.int64)
        if kind == "small":
            return np.round(rng.standard_normal(n) * rng.uniform(0.5, 8)).astype(np.int64)
        if kind == "extreme":
            return np.where(rng.random(n) < 0.5, lo, hi).astype(np.int64)
        raise ValueError(kind)

    def expected(self, frame: Frame) -> list[tuple[int, int]]:
        return wv.core_frame(
            frame.header,
            frame.samples,
            data_width=self.d,
            window=self.n,
            coef_frac=self.fmt.coef_frac,
            max_levels=self.max_levels,
        )

    async def run_frames(self, frames: list[Frame], *, slow: int = 1) -> list[list[FslWord]]:
        """Send the frames back to back, check every output word against the model (in
        order, exactly), return the received words of each frame (status word last)."""
        sb = Scoreboard("dwt", self.log, fmt=fmt_word)
        for f in frames:
            sb.expect_many(self.expected(f))
        first = len(self.sink.received)
        self.sink.add_callback(sb.check)
        try:
            words = [w for f in frames for w in f.words()]
            budget = slow * len(frames) * self.frame_cycles
            await self.within(self.source.send(words), budget)
            await self.within(sb.wait_done(), budget)
            await ClockCycles(self.dut.clk, 20)  # nothing stray may follow
        finally:
            self.sink._callbacks.remove(sb.check)
        sb.assert_done()
        got = self.sink.received[first:]
        assert len(got) == sb.checked, f"{len(got) - sb.checked} words after the last frame"
        out, cur = [], []
        for w in got:
            cur.append(w)
            if w.control:
                out.append(cur)
                cur = []
        assert len(out) == len(frames) and not cur
        assert int(self.dut.out_overflow.value) == 0, "the kernel wrote into a full link"
        return out

    # ------------------------------------------------------------------ float64 checks
    def check_float(self, frame: Frame, words: list[FslWord], stats: dict) -> None:
        """The DUT's output words within ncu.wavelet.error_bound of float64."""
        levels, mode, _, bad = wv.decode_header(frame.header, self.max_levels)
        if bad:
            return
        data = np.array([signed32(w.data) for w in words[:-1]], dtype=np.float64)
        ref, bound = wv.error_bound(
            frame.samples,
            levels,
            mode,
            data_width=self.d,
            coef_frac=self.fmt.coef_frac,
            window=self.n,
        )
        if mode == "coefficients":
            data = data * 2.0**-self.fmt.coef_frac
        err = np.abs(data - ref)
        ratio = float(np.max(err / bound))
        key = (mode, levels)
        stats[key] = max(stats.get(key, 0.0), ratio)
        bad_idx = np.flatnonzero(err > bound)
        assert bad_idx.size == 0, (
            f"{mode} J={levels}: word {bad_idx[0]} differs from float64 by {err[bad_idx[0]]:.4g}"
            f" LSB, bound {bound[bad_idx[0]]:.4g}"
        )
        if mode == "none":
            fs = 2.0 ** (self.d - 1)
            stats.setdefault("none_sq", []).append(float(np.mean((data - ref) ** 2)) / fs**2)

    def log_float_stats(self, stats: dict) -> None:
        for key in sorted(k for k in stats if isinstance(k, tuple)):
            self.log.info(
                "float64: %s J=%d worst |error| / bound = %.3f", key[0], key[1], stats[key]
            )
        if "none_sq" in stats:
            rms = float(np.sqrt(np.mean(stats["none_sq"])))
            self.log.info(
                "mode 2 RMS reconstruction error %.3g of full scale over %d windows",
                rms,
                len(stats["none_sq"]),
            )
            assert rms < 1e-4, f"mode 2 RMS error {rms:.3g} of full scale (goal < 1e-4)"


def drive_channels() -> np.ndarray:
    """The six IMU columns of the recorded drive (rows x 6), header line optional."""
    with open(DRIVE) as fh:
        first = fh.readline()
    try:
        [float(v) for v in first.split(",")]
        skip = 0
    except ValueError:
        skip = 1
    return np.loadtxt(DRIVE, delimiter=",", skiprows=skip, usecols=range(6))


# ============================================================================ tests
@cocotb.test()
@cocotb.parametrize(mode=MODE_NAMES)
async def bit_exact(dut, mode: str) -> None:
    """Every level count 1..C_MAX_LEVELS, back to back with distinct tags, windows of
    each kind: bit-exact against the model and within the float64 bound."""
    tb = TB(dut)
    await tb.reset()
    frames = []
    kinds = ("uniform", "signal", "small")
    for levels in range(1, tb.max_levels + 1):
        # the 1- and 2-MAC configurations (10 and 5 times slower per frame) take one
        # window kind per level, rotating with the level and the mode
        mine = kinds if tb.macs > 2 else [kinds[(levels + MODE_NAMES.index(mode)) % 3]]
        for kind in mine:
            tag = len(frames) + 1
            frames.append(Frame(tb.header(levels, mode, tag), tb.window(kind)))
    stats: dict = {}
    for frame, words in zip(frames, await tb.run_frames(frames), strict=True):
        tb.check_float(frame, words, stats)
    tb.log_float_stats(stats)


@cocotb.test()
async def against_float64(dut) -> None:
    """Random full-scale and signal windows, modes 2 (RMS < 1e-4 of full scale), 0 and
    3, 3 and C_MAX_LEVELS levels, within the derived bound of float64."""
    tb = TB(dut)
    await tb.reset()
    # the 1- and 2-MAC configurations: C_MAX_LEVELS only
    levels_set = sorted({min(3, tb.max_levels), tb.max_levels} if tb.macs > 2 else {tb.max_levels})
    frames = [
        Frame(tb.header(levels, mode, 0x40 + i), tb.window(kind))
        for i, (mode, levels, kind) in enumerate(
            (m, j, k)
            for m in ("none", "soft", "coefficients", "hard")
            for j in levels_set
            for k in ("uniform", "signal", "extreme")
        )
    ]
    stats: dict = {}
    for frame, words in zip(frames, await tb.run_frames(frames), strict=True):
        tb.check_float(frame, words, stats)
    tb.log_float_stats(stats)
    assert len(stats.get("none_sq", [])) >= 3 * len(levels_set)


@cocotb.test()
async def matlab(dut) -> None:
    """PyWavelets' stored MATLAB R2012a dwt results (mode 'sym', db5, N = C_WINDOW = 10 or
    11), inputs regenerated as pywt/tests/test_matlab_compatibility.py does, through
    mode 3 at one level. Input x = randn scaled by s = 2^(D-1) / 4 and rounded: the
    bound is error_bound(x_int) / s plus |H| |x_int - s x| / s (the input rounding through
    the absolute analysis filters) plus 1e-9 for MATLAB's own float64 rounding
    (measured: 2e-12)."""
    import pywt

    tb = TB(dut)
    assert tb.n in (10, 11), "the stored MATLAB db5 results are for N = 10 and 11"
    data_file = Path(pywt.__file__).parent / "tests" / "data" / "dwt_matlabR2012a_result.npz"
    stored = np.load(data_file)
    rstate = np.random.RandomState(1234)  # the seed of the stored results
    x = None
    for name in sum([pywt.wavelist(f) for f in ("db", "sym", "coif", "bior", "rbio")], []):
        w = pywt.Wavelet(name)
        for size in (w.dec_len, w.dec_len + 1):
            data = rstate.randn(size)
            if name == "db5" and size == tb.n:
                x = data
        if name == "db5":
            break
    assert x is not None
    ma = np.ravel(stored[f"sym_db5_{tb.n}_ma"])
    md = np.ravel(stored[f"sym_db5_{tb.n}_md"])
    scale = 2.0 ** (tb.d - 1) / 4
    assert np.max(np.abs(x)) < 4
    xi = np.round(x * scale).astype(np.int64)
    await tb.reset()
    (words,) = await tb.run_frames([Frame(tb.header(1, "coefficients", 0x3A), xi)])
    got = np.array([signed32(w.data) for w in words[:-1]]) * 2.0**-tb.fmt.coef_frac / scale
    assert words[-1].data == 0x3A00 and len(got) == len(ma) + len(md)
    _, bound = wv.error_bound(
        xi, 1, "coefficients", data_width=tb.d, window=tb.n, coef_frac=tb.fmt.coef_frac
    )
    hq, gq, h, g = wv._quantized_matrices(tb.n)
    quant = np.abs(np.concatenate([h, g])) @ np.abs(xi - x * scale)
    bound = (bound + quant) / scale + 1e-9
    err = np.abs(got - np.concatenate([ma, md]))
    tb.log.info(
        "MATLAB N=%d: max |error| %.3g (bound %.3g), worst ratio %.3f",
        tb.n,
        err.max(),
        bound.max(),
        np.max(err / bound),
    )
    worst = int(np.argmax(err / bound))
    assert np.all(err <= bound), f"MATLAB: word {worst} error {err[worst]:.3g} > {bound[worst]:.3g}"


@cocotb.test()
async def real_drive(dut) -> None:
    """Two random windows of each of the six IMU channels of the recorded drive, scaled
    to the sample width by the channel's largest |value| (ncu.wavelet.denoise_signal's
    default), soft threshold with the thesis' levels per channel (3 or 5, capped at
    C_MAX_LEVELS), plus one hard and one coefficient frame: bit-exact, within the
    float64 bound."""
    tb = TB(dut)
    imu = drive_channels()
    assert imu.shape[0] > 10_000 and imu.shape[1] == 6
    await tb.reset()
    frames = []
    for name, col, levels in DRIVE_CHANNELS:
        x = imu[:, col]
        scale = 2.0 ** (tb.d - 1) / np.max(np.abs(x))
        for k in range(2):
            start = tb.prng.randrange(0, len(x) - tb.n)
            xi = np.clip(
                np.round(x[start : start + tb.n] * scale), tb.fmt.sample_min, tb.fmt.sample_max
            ).astype(np.int64)
            mode = "soft" if k == 0 else ("hard" if col % 2 else "coefficients")
            frames.append(Frame(tb.header(min(levels, tb.max_levels), mode, 0x80 + col), xi))
            tb.log.info("drive %s: samples %d..%d, %s", name, start, start + tb.n - 1, mode)
    stats: dict = {}
    for frame, words in zip(frames, await tb.run_frames(frames), strict=True):
        tb.check_float(frame, words, stats)
    tb.log_float_stats(stats)


@cocotb.test()
@cocotb.parametrize(
    flow=[("random30", "none"), ("none", "random70"), ("bursty", "bursty"), ("random70", "every4")]
)
async def flow_control(dut, flow: tuple[str, str]) -> None:
    """Idle on the input and back-pressure on the output: the same words in the same
    order, nothing written into a full link; back-pressure must actually stall the core
    (the output link fills)."""
    idle, backpressure = flow
    tb = TB(dut)
    tb.set_idle_generator(pauses[idle](tb.prng.getrandbits(32)))
    tb.set_backpressure_generator(pauses[backpressure](tb.prng.getrandbits(32)))
    await tb.reset()
    full_seen = []

    async def watch_full() -> None:
        while True:
            await RisingEdge(dut.clk)
            if int(dut.dut.FSL_M_Full.value) and not int(dut.k_rst.value):
                full_seen.append(1)
                return

    watcher = cocotb.start_soon(watch_full())
    frames = [
        Frame(tb.header(tb.max_levels, "soft", 1), tb.window("signal")),
        Frame(tb.header(1, "coefficients", 2), tb.window("uniform")),
        Frame(tb.header(min(2, tb.max_levels), "hard", 3), tb.window("signal")),
        Frame(tb.header(tb.max_levels, "none", 4), tb.window("uniform")),
    ]
    if tb.macs <= 2:
        frames = frames[:2]  # the slow configurations: the longest and shortest frames
    await tb.run_frames(frames, slow=6)
    watcher.cancel()
    if backpressure != "none":
        assert full_seen, "the output link never filled: back-pressure not exercised"


@cocotb.test()
async def bad_headers(dut) -> None:
    """Levels 0 and above C_MAX_LEVELS, reserved bits 3, 6, 7 set: the frame's samples
    are consumed, only a status word with bit 17 and the tag comes out; good frames
    around them are unaffected. Data words outside a frame are dropped."""
    tb = TB(dut)
    await tb.reset()
    bad = [
        0x0100 | 0,
        0x0210 | (tb.max_levels + 1),
        0x0320 | 7,
        0x0408 | 1,
        0x0540 | 2,
        0x0680 | 1,
        0x07F3,
    ]
    frames = []
    for i, h in enumerate(bad):
        frames.append(Frame(h, tb.window("uniform")))
        if i % 2:
            frames.append(
                Frame(
                    tb.header(1 + i % tb.max_levels, MODE_NAMES[i % 4], 0xE0 + i),
                    tb.window("signal"),
                )
            )
    for f in frames[:2]:
        assert wv.decode_header(f.header, tb.max_levels)[3]
    # stray data words before the first header are consumed and dropped
    tb.source.send_nowait([(0x1234, 0), (0xFFFF_FFFF, 0)])
    got = await tb.run_frames(frames)
    for f, words in zip(frames, got, strict=True):
        if wv.decode_header(f.header, tb.max_levels)[3]:
            assert len(words) == 1 and words[0].data == ((f.header & 0xFF00) | wv.STATUS_BAD_HEADER)


@cocotb.test()
async def truncated_frame(dut) -> None:
    """A control word before the C_WINDOW-th sample: a status word with bit 18 (and 17
    for a bad header) and the frame's tag, nothing else; the control word starts the
    next frame, which comes out complete."""
    tb = TB(dut)
    await tb.reset()
    for cut, header in (
        (0, tb.header(1, "soft", 0x51)),
        (tb.n - 1, tb.header(2, "none", 0x52)),
        (tb.prng.randrange(1, tb.n - 1), tb.header(1, "coefficients", 0x53)),
        (3, 0x5400),
    ):
        part = tb.window("uniform")[:cut]
        nxt = Frame(
            tb.header(1 + cut % tb.max_levels, "soft", 0x60 + cut % 16), tb.window("signal")
        )
        sb = Scoreboard("truncated", tb.log, fmt=fmt_word)
        status = (header & 0xFF00) | wv.STATUS_TRUNCATED
        if wv.decode_header(header, tb.max_levels)[3]:
            status |= wv.STATUS_BAD_HEADER
        sb.expect((status, 1))
        sb.expect_many(tb.expected(nxt))
        tb.sink.add_callback(sb.check)
        await tb.within(
            tb.source.send([(header, 1)] + [(int(v) & 0xFFFFFFFF, 0) for v in part] + nxt.words()),
            2 * tb.frame_cycles,
        )
        await tb.within(sb.wait_done(), 2 * tb.frame_cycles)
        await ClockCycles(dut.clk, 20)
        tb.sink._callbacks.remove(sb.check)
        sb.assert_done()
        tb.log.info("truncated after %d samples: ok", cut)


@cocotb.test()
async def reset_midframe(dut) -> None:
    """SYS_Rst while a frame is coming in, while it is computed and while its output is
    held back by a stalled sink: afterwards nothing stale comes out and a fresh frame
    is exact."""
    tb = TB(dut)
    await tb.reset()
    for phase in ("input", "compute", "output"):
        frame = Frame(tb.header(tb.max_levels, "soft", 0x71), tb.window("signal"))
        if phase == "output":
            tb.sink.enabled = False
        tb.source.send_nowait(frame.words())
        if phase == "input":
            await ClockCycles(dut.clk, tb.prng.randrange(5, tb.n))
        elif phase == "compute":
            await tb.within(tb.source.wait_idle(), tb.frame_cycles)
            await ClockCycles(dut.clk, tb.prng.randrange(10, 150))
        else:
            for _ in range(tb.frame_cycles):
                await RisingEdge(dut.clk)
                if int(dut.dut.FSL_M_Full.value) and not int(dut.k_rst.value):
                    break
            assert int(dut.dut.FSL_M_Full.value), "output never backed up"
        await tb.reset()
        tb.sink.enabled = True
        await ClockCycles(dut.clk, 30)
        assert not tb.sink.drain(), f"words came out after a reset during {phase}"
        fresh = Frame(
            tb.header(1 + tb.prng.randrange(tb.max_levels), "hard", 0x72), tb.window("signal")
        )
        await tb.run_frames([fresh])
        tb.log.info("reset during %s: ok", phase)


@cocotb.test()
async def saturation(dut) -> None:
    """Input words outside the D-bit range are saturated (status bit 16), the same frame
    otherwise exact; a thresholded reconstruction that overshoots full scale saturates
    and sets bit 16 too (the model must predict it, else the window is not a test)."""
    tb = TB(dut)
    await tb.reset()
    x = tb.window("uniform")
    x[::7] = (1 << 31) - 1
    x[3::11] = -(1 << 31)
    x[5] = tb.fmt.sample_max + 1
    over_in = Frame(tb.header(tb.max_levels, "none", 0x91), x)
    assert tb.expected(over_in)[-1][0] & wv.STATUS_SATURATION
    # square wave at full scale: hard thresholding leaves Gibbs overshoot
    for attempt in range(50):
        t = np.arange(tb.n)
        period = tb.prng.randrange(4, max(5, tb.n // 2))
        sq = np.where((t // period) % 2 == 0, tb.fmt.sample_max, tb.fmt.sample_min)
        noise = tb.rng.integers(-(1 << (tb.d - 6)), 1 << (tb.d - 6), tb.n)
        y = np.clip(sq + noise * (attempt % 2), tb.fmt.sample_min, tb.fmt.sample_max)
        over_out = Frame(tb.header(1 + attempt % tb.max_levels, MODE_NAMES[attempt % 2], 0x92), y)
        if tb.expected(over_out)[-1][0] & wv.STATUS_SATURATION:
            break
    else:
        raise AssertionError("no overshooting window found")
    got = await tb.run_frames([over_in, over_out])
    assert all(w[-1].data & wv.STATUS_SATURATION for w in got)


def has_threshold_tie(x: np.ndarray, levels: int, fmt: wv.FixedFormat, n: int) -> bool:
    """A detail coefficient of some level equal to that level's T_j (> 0): where hard
    thresholding's "|y| > T" differs from "|y| >= T"."""
    a = np.asarray(x, dtype=np.int64) << fmt.frac
    for j in range(1, levels + 1):
        a, d = wv.analysis_fixed(a)
        t = wv.threshold_word(wv.median2_fixed(d), wv.threshold_constant(n, j), fmt)
        if t > 0 and np.any(np.abs(d) == t):
            return True
    return False


@cocotb.test()
async def threshold_ties(dut) -> None:
    """Windows with a detail coefficient exactly at its level's threshold (found with
    the model among low-amplitude windows), hard and soft: hard keeps only |y| > T."""
    tb = TB(dut)
    await tb.reset()
    frames = []
    for levels in range(1, tb.max_levels + 1):
        for _ in range(2000):
            x = np.round(tb.rng.standard_normal(tb.n) * tb.rng.uniform(0.5, 4)).astype(np.int64)
            if has_threshold_tie(x, levels, tb.fmt, tb.n):
                break
        else:
            raise AssertionError(f"no window with a threshold tie at {levels} levels")
        frames.append(Frame(tb.header(levels, "hard", 0xA0 + levels), x))
        # soft gives 0 at |y| = T either way: the 1- and 2-MAC configurations skip it
        if tb.macs > 2:
            frames.append(Frame(tb.header(levels, "soft", 0xB0 + levels), x))
    await tb.run_frames(frames)


@cocotb.test()
async def overlap(dut) -> None:
    """The next frame is received while the previous one's later passes run: a
    truncated frame, a bad header and a good frame sent right behind a 5-level frame
    come out in order, each exact (the truncated one's header is read before the first
    frame's status word is written: the overlap happened); then a reset while the next
    frame is coming in and the previous one computes: nothing stale comes out, a fresh
    frame is exact."""
    tb = TB(dut)
    await tb.reset()
    reads: list[tuple[float, int]] = []
    writes: list[tuple[float, int]] = []

    async def monitor() -> None:
        while True:
            await RisingEdge(dut.clk)
            await ReadOnly()
            now = get_sim_time(unit="ns")
            if int(dut.k_s_read.value) and int(dut.dut.FSL_S_Control.value):
                reads.append((now, int(dut.dut.FSL_S_Data.value)))
            if int(dut.k_m_write.value) and int(dut.dut.FSL_M_Control.value):
                writes.append((now, int(dut.dut.FSL_M_Data.value)))

    mon = cocotb.start_soon(monitor())
    first = Frame(tb.header(tb.max_levels, "soft", 0xC1), tb.window("signal"))
    cut = tb.prng.randrange(9, tb.n - 1)
    trunc_hdr = tb.header(1, "hard", 0xC2)
    bad = Frame(0xC300 | 0x08 | 1, tb.window("uniform"))
    last = Frame(tb.header(min(2, tb.max_levels), "none", 0xC4), tb.window("signal"))
    sb = Scoreboard("overlap", tb.log, fmt=fmt_word)
    sb.expect_many(tb.expected(first))
    sb.expect((0xC200 | wv.STATUS_TRUNCATED, 1))
    sb.expect_many(tb.expected(bad))
    sb.expect_many(tb.expected(last))
    tb.sink.add_callback(sb.check)
    part = [(int(v) & 0xFFFFFFFF, 0) for v in tb.window("uniform")[:cut]]
    words = first.words() + [(trunc_hdr, 1)] + part + bad.words() + last.words()
    await tb.within(tb.source.send(words), 4 * tb.frame_cycles)
    await tb.within(sb.wait_done(), 4 * tb.frame_cycles)
    await ClockCycles(dut.clk, 20)
    tb.sink._callbacks.remove(sb.check)
    sb.assert_done()
    t_trunc = next(t for t, d in reads if d == trunc_hdr)
    t_first = next(t for t, d in writes if (d >> 8) & 0xFF == 0xC1)
    assert t_trunc < t_first, "the next header was not taken during the previous frame"
    tb.log.info("truncated after %d samples behind a %d-level frame: ok", cut, tb.max_levels)

    # reset while the next frame arrives and the previous one is computed
    tb.sink.drain()
    frames = [
        Frame(tb.header(tb.max_levels, "soft", 0xD1), tb.window("signal")),
        Frame(tb.header(1, "coefficients", 0xD2), tb.window("uniform")),
    ]
    tb.source.send_nowait([w for f in frames for w in f.words()])
    for _ in range(2 * tb.frame_cycles):
        await RisingEdge(dut.clk)
        if (
            int(dut.dut.u_frame.rx_q.value) == 1
            and int(dut.dut.u_frame.state_q.value) != 0
            and int(dut.dut.u_frame.cnt_q.value) > tb.n // 2
        ):
            break
    else:
        raise AssertionError("the second frame never arrived during the first's compute")
    await tb.reset()
    await ClockCycles(dut.clk, 30)
    assert not tb.sink.drain(), "words came out after a reset during the overlap"
    await tb.run_frames([Frame(tb.header(tb.max_levels, "hard", 0xD3), tb.window("signal"))])
    mon.cancel()


@cocotb.test()
async def latency(dut) -> None:
    """Cycles from the header accepted by the kernel to the status word written (the
    whole frame), and from the last sample accepted to the first output word written
    (the compute time once the window is complete), no stalls (the source queues the
    whole frame, the sink always reads), soft 3 and 5 levels (also hard, none,
    coefficients at 5). The fastest configuration must need <= 1,000 cycles for 75
    samples, 5 levels, soft. The frame period (soft, C_MAX_LEVELS): two frames back to
    back, status word to status word, exactly as the overlap predicts."""
    tb = TB(dut)
    await tb.reset()
    events: dict[str, list[float]] = {"r": [], "w": [], "st": []}

    async def monitor() -> None:
        while True:
            await RisingEdge(dut.clk)
            await ReadOnly()
            now = get_sim_time(unit="ns")
            if int(dut.k_s_read.value):
                events["r"].append(now)
            if int(dut.k_m_write.value):
                events["w"].append(now)
                if int(dut.dut.FSL_M_Control.value):
                    events["st"].append(now)

    cocotb.start_soon(monitor())
    from ncu.studies import figures

    cases = [("soft", 5), ("soft", 3), ("hard", 5), ("none", 5), ("coefficients", 5)]
    results = {}
    for mode, levels in cases:
        levels = min(levels, tb.max_levels)
        for v in events.values():
            v.clear()
        frame = Frame(tb.header(levels, mode, 0x33), tb.window("signal"))
        await tb.run_frames([frame])
        assert len(events["r"]) == tb.n + 1 and len(events["w"]) == len(tb.expected(frame))
        in_gaps = np.diff(events["r"]) / PERIOD_NS
        assert np.all(in_gaps == 1), "the kernel did not take one input word per cycle"
        cycles = int(round((events["w"][-1] - events["r"][0]) / PERIOD_NS)) + 1
        compute = int(round((events["w"][0] - events["r"][-1]) / PERIOD_NS))
        # back to back: a frame is received while the previous one's later passes run
        # (they take longer than the 76 input words here), so its level-1 analysis
        # starts with all samples in: its first read comes 2 cycles after the previous
        # status push (S_STATUS, S_IDLE). A lone frame's first read comes 9 cycles after
        # its header (the header taken, then samples 0..7 written); from that read to the
        # status push both take the same X cycles, and the push reaches the FSL 2 cycles
        # later: cycles = 9 + X + 2 + 1 (counted inclusively), period = 2 + X
        # (soft at C_MAX_LEVELS only, the figure `ncu timing` uses: make sim's time)
        period = None
        if (mode, levels) == ("soft", min(5, tb.max_levels)):
            for v in events.values():
                v.clear()
            batch = [Frame(tb.header(levels, mode, 0x34), tb.window("signal")) for _ in range(2)]
            await tb.run_frames(batch)
            gaps = np.diff(events["st"]) / PERIOD_NS
            assert len(gaps) == 1, f"frame periods {gaps}"
            period = int(round(gaps[0]))
            if tb.n == 75:
                assert period == cycles - 10, f"period {period}, expected {cycles - 10}"
        tb.log.info(
            "N=%d %s J=%d: %d cycles header->status, %d last sample->first word, period %s",
            tb.n,
            mode,
            levels,
            cycles,
            compute,
            period,
        )
        results[(mode, levels)] = cycles
        ref = THESIS_CYCLES.get(levels)
        style = "parallel" if tb.median_style else "serial"
        figures.record(
            f"dwt_n{tb.n}_d{tb.d}_m{tb.macs}_{style}_{mode}_j{levels}",
            {
                "core": "dwt_db5_pipeline",
                "C_WINDOW": tb.n,
                "C_DATA_WIDTH": tb.d,
                "C_MACS": tb.macs,
                "median": style,
                "mode": mode,
                "levels": levels,
                "cycles": cycles,
                "cycles_after_input": compute,
                "frame_period": period,
                "speedup_vs_thesis_bram": round(ref[2] / cycles, 1)
                if ref and mode == "soft"
                else None,
            },
        )
    fastest = tb.macs == 10 and tb.median_style == 1 and tb.n == 75
    if fastest:
        assert results[("soft", 5)] <= 1000, f"{results[('soft', 5)]} cycles > 1,000"
    assert results[("soft", min(5, tb.max_levels))] >= 2 * tb.n, "faster than the I/O floor?"


# ============================================================================ pytest
def _cfg(n: int, d: int, macs: int, style: int, levels: int = 5, **extra) -> dict:
    return {
        "C_WINDOW": n,
        "C_MAX_LEVELS": levels,
        "C_DATA_WIDTH": d,
        "C_MACS": macs,
        "C_MEDIAN_STYLE": style,
        **extra,
    }


FULL = [
    "bit_exact",
    "against_float64",
    "real_drive",
    "flow_control",
    "bad_headers",
    "truncated_frame",
    "reset_midframe",
    "overlap",
    "saturation",
    "threshold_ties",
]
# Each MAC count and each median style with both sample widths, pairwise: (D, MACs)
# 16/10, 24/1, 16/2, 24/5; (D, median) all four; C_COEF_FRAC default (6 = no rounding at
# D = 16; 3 at D = 24) and 2 at D = 16.
# What the slow configurations leave out (issue 13, make sim's time): the 1- and 2-MAC
# ones run bit_exact with one window kind per level, against_float64 at C_MAX_LEVELS
# only, flow_control with two frames and threshold_ties with the hard frames only (see
# the tests); real_drive runs at D = 16 (10 MACs) and D = 24 (5 MACs), not on the 1-MAC
# one; reset_midframe on 10 and 2 MACs, not on 5.
CONFIGS = [
    pytest.param(_cfg(75, 16, 10, 1), FULL, id="n75-d16-m10-par"),
    pytest.param(
        _cfg(75, 24, 1, 0),
        ["bit_exact", "flow_control", "bad_headers", "saturation", "threshold_ties"],
        id="n75-d24-m1-ser",
    ),
    pytest.param(
        _cfg(75, 16, 2, 0, C_COEF_FRAC=2),
        ["bit_exact", "against_float64", "truncated_frame", "reset_midframe", "overlap"],
        id="n75-d16-m2-ser-c2",
    ),
    pytest.param(
        _cfg(75, 24, 5, 1),
        ["bit_exact", "against_float64", "flow_control", "real_drive"],
        id="n75-d24-m5-par",
    ),
    pytest.param(_cfg(10, 16, 10, 1), ["matlab", "bit_exact", "bad_headers"], id="n10-d16-m10-par"),
    pytest.param(
        _cfg(11, 24, 5, 0, levels=3),
        ["matlab", "bit_exact", "bad_headers", "truncated_frame"],
        id="n11-d24-m5-ser-j3",
    ),
]
# the four benches' configurations plus the two area-study ones they do not cover
LATENCY_CONFIGS = [p for p in CONFIGS if p.values[0]["C_WINDOW"] == 75] + [
    pytest.param(_cfg(75, 16, 1, 0), [], id="n75-d16-m1-ser"),
    pytest.param(_cfg(75, 24, 10, 1), [], id="n75-d24-m10-par"),
]


def _run(cfg: dict, tests: list[str] | str) -> None:
    harness.run(core="dwt_db5_pipeline", module="test_dwt", parameters=cfg, testcase=tests)


@pytest.mark.parametrize("cfg, tests", CONFIGS)
def test_dwt(cfg: dict, tests: list[str]) -> None:
    _run(cfg, tests)


@pytest.mark.latency
@pytest.mark.parametrize("cfg, tests", LATENCY_CONFIGS)
def test_dwt_latency(cfg: dict, tests: list[str]) -> None:
    _run(cfg, "latency")
