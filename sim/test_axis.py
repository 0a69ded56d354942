"""hdl/axi/axis_matinv6x6.v, axis_dwt_db5_pipeline.v: the AXI4-Stream faces.

Driven by cocotbext-axi's AxiStreamSource / AxiStreamSink (32-bit beats) with random
idle on the input and back-pressure on the output, in both framing modes
(C_FRAMING 0: TLAST = the FSL control bit of each word, as MicroBlaze's stream ports;
1: TLAST ends each frame), through the golden models of the FSL benches
(ncu.linalg.gauss_jordan_inv_status, ncu.wavelet.core_frame) and the in-order
Scoreboard of bfm/fsl.py, which fails on a mismatch, a missing word and when it
checked nothing. A HandshakeChecker on each stream checks the AXI4-Stream rules (TVALID
held, TDATA / TLAST stable until TREADY). Each test also sends a truncated frame, so the
kernels' frame recovery is seen through either framing.

In MicroBlaze framing a stream of frames ends with a control word (TLAST) that opens
the next frame, as a processor's next cput would: AxiStreamSource ends every burst with
TLAST, so the bench ends each sequence with the first word of an extra frame that is
never completed (the kernels send nothing for an open frame).
"""

from __future__ import annotations

import cocotb
import numpy as np
import pytest
from cocotb.clock import Clock
from cocotb.triggers import ClockCycles, FallingEdge, with_timeout
from cocotbext.axi import AxiStreamBus, AxiStreamFrame, AxiStreamSink, AxiStreamSource  # type: ignore[import-untyped]

import harness
from bfm.bench import pauses
from bfm.handshake import HandshakeChecker
from bfm.scoreboard import Scoreboard
from ncu import wavelet as wv
from ncu.linalg import gauss_jordan_inv_status, to_words

PERIOD_NS = 10
Word = tuple[int, int]  # (data, FSL control bit)


PAUSES = {"none": None, "random": pauses["random30"], "bursty": pauses["bursty"]}
TRAFFIC = [("none", "none"), ("random", "random"), ("bursty", "none"), ("none", "bursty")]


def _fmt(w) -> str:
    return f"(0x{w[0]:08x}, {w[1]})"


class TB:
    """One AXI4-Stream kernel face: clock, source, sink, scoreboard, rule checkers."""

    def __init__(self, dut) -> None:
        self.dut = dut
        self.log = dut._log
        self.framing = harness.param("C_FRAMING")
        assert len(dut.s_axis_tdata) == 32 and len(dut.m_axis_tdata) == 32
        dut.aresetn.value = 0
        Clock(dut.aclk, PERIOD_NS, unit="ns").start(start_high=False)
        self.source = AxiStreamSource(
            AxiStreamBus.from_prefix(dut, "s_axis"),
            dut.aclk,
            dut.aresetn,
            reset_active_level=False,
            byte_size=32,
        )
        self.sink = AxiStreamSink(
            AxiStreamBus.from_prefix(dut, "m_axis"),
            dut.aclk,
            dut.aresetn,
            reset_active_level=False,
            byte_size=32,
        )
        rst = dict(reset=dut.aresetn, reset_active_level=False, log=self.log)
        self.out_check = HandshakeChecker(
            "m_axis",
            dut.aclk,
            dut.m_axis_tvalid,
            dut.m_axis_tready,
            [dut.m_axis_tdata, dut.m_axis_tlast],
            **rst,
        )
        self.in_check = HandshakeChecker(
            "s_axis",
            dut.aclk,
            dut.s_axis_tvalid,
            dut.s_axis_tready,
            [dut.s_axis_tdata, dut.s_axis_tlast],
            **rst,
        )
        self.sb = Scoreboard("m_axis", self.log, fmt=_fmt)
        self.frames_out = 0
        self.backpressure = False
        cocotb.start_soon(self._collect())

    async def _collect(self) -> None:
        while True:
            frame = await self.sink.recv()
            n = len(frame.tdata)
            for i, w in enumerate(frame.tdata):
                self.sb.check((int(w), int(i == n - 1)))
            self.frames_out += 1

    def set_traffic(self, traffic: tuple[str, str]) -> None:
        seed = cocotb.RANDOM_SEED
        self.backpressure = traffic[1] != "none"
        idle, bp = (PAUSES[t] for t in traffic)
        self.source.set_pause_generator(idle(seed) if idle else None)
        self.sink.set_pause_generator(bp(seed + 1) if bp else None)

    async def reset(self) -> None:
        await FallingEdge(self.dut.aclk)
        self.dut.aresetn.value = 0
        await ClockCycles(self.dut.aclk, 3)
        await FallingEdge(self.dut.aclk)
        self.dut.aresetn.value = 1
        await ClockCycles(self.dut.aclk, 2)

    def send(self, frames: list[list[Word]], opener: Word) -> None:
        """Input frames as FSL words (control bits as the kernel wants them), framed
        by C_FRAMING: 1, one AXI packet per frame; 0, TLAST = control, the sequence
        ended by `opener` (a control word that opens a frame never completed)."""
        if self.framing == 1:
            for f in frames:
                self.source.send_nowait(AxiStreamFrame([w for w, _ in f]))
            return
        words = [w for f in frames for w in f] + [opener]
        burst: list[int] = []
        for data, control in words:
            burst.append(data)
            if control:  # TLAST on every control word
                self.source.send_nowait(AxiStreamFrame(burst))
                burst = []
        assert not burst

    async def finish(self, cycles: int) -> None:
        await with_timeout(self.source.wait(), cycles * PERIOD_NS, "ns")
        await with_timeout(self.sb.wait_done(), cycles * PERIOD_NS, "ns")
        await ClockCycles(self.dut.aclk, 50)  # anything extra would come now
        self.sb.assert_done()
        self.out_check.assert_clean()
        if self.backpressure:
            # words waited for TREADY: TVALID does not wait for TREADY (a face whose
            # TVALID followed TREADY would never show a stall)
            assert self.out_check.stalls > 0, "back-pressure applied, no m_axis stall seen"
        self.in_check.assert_clean()
        self.log.info(
            "%d output frames; m_axis stalls %d, s_axis stalls %d",
            self.frames_out,
            self.out_check.stalls,
            self.in_check.stalls,
        )


# ============================================================================ matinv6x6
def kalman_spd(rng: np.random.Generator) -> np.ndarray:
    """An innovation covariance H P H^T + R of a loosely coupled GPS/INS filter: SPD,
    positions (m^2) and velocities ((m/s)^2) on different scales, correlated."""
    m = rng.standard_normal((6, 6))
    scales = np.concatenate([rng.uniform(1.0, 30.0, 3), rng.uniform(0.01, 0.3, 3)])
    s = (m @ m.T + 0.5 * np.eye(6)) * np.outer(scales, scales)
    return s.astype(np.float32)


def matrix_words(a: np.ndarray) -> list[Word]:
    bits = np.asarray(a, dtype=np.float32).view(np.uint32).ravel()
    return [(int(b), int(i == 0)) for i, b in enumerate(bits)]


def inverse_words(a: np.ndarray, pivot: int, discards: int = 0) -> list[Word]:
    inv, status = gauss_jordan_inv_status(a, pivot=bool(pivot))
    return [(w, 0) for w in to_words(inv)] + [(status | (discards << 8), 1)]


@cocotb.test()
@cocotb.parametrize(traffic=TRAFFIC)
async def matinv_frames(dut, traffic: tuple[str, str]) -> None:
    """Kalman innovation covariances, a singular matrix and a truncated frame (its
    discard counted in the next status word), under idle / back-pressure."""
    tb = TB(dut)
    pivot = harness.param("C_PIVOT", 0)
    tb.set_traffic(traffic)
    await tb.reset()
    rng = np.random.default_rng(cocotb.RANDOM_SEED)
    mats = [kalman_spd(rng) for _ in range(5)]
    mats.insert(2, np.zeros((6, 6), dtype=np.float32))  # singular: status bit 0
    frames = [matrix_words(a) for a in mats]
    expected = [inverse_words(a, pivot) for a in mats]
    cut = matrix_words(kalman_spd(rng))[:20]  # truncated after 20
    frames.insert(4, cut)
    expected[4] = inverse_words(mats[4], pivot, discards=1)
    for e in expected:
        tb.sb.expect_many(e)
    tb.send(frames, opener=matrix_words(mats[0])[0])
    await tb.finish(len(frames) * 2000)
    assert tb.frames_out == len(mats)


# ============================================================================ dwt_db5_pipeline
@cocotb.test()
@cocotb.parametrize(traffic=TRAFFIC)
async def dwt_frames(dut, traffic: tuple[str, str]) -> None:
    """De-noising windows (soft / hard thresholds, 3 and 5 levels, a coefficient
    frame), a bad header and a truncated frame, under idle / back-pressure."""
    tb = TB(dut)
    n = harness.param("C_WINDOW", 75)
    max_levels = harness.param("C_MAX_LEVELS", 5)
    d = harness.param("C_DATA_WIDTH", 16)
    tb.set_traffic(traffic)
    await tb.reset()
    rng = np.random.default_rng(cocotb.RANDOM_SEED)
    fmt = wv.fixed_format(d)

    def window() -> np.ndarray:
        t = np.arange(n)
        x = 0.4 * fmt.sample_max * np.sin(2 * np.pi * rng.uniform(0.005, 0.05) * t)
        x += 0.05 * fmt.sample_max * rng.standard_normal(n)
        return np.clip(np.round(x), fmt.sample_min, fmt.sample_max).astype(np.int64)

    def frame(header: int, x: np.ndarray) -> list[Word]:
        return [(header, 1)] + [(int(v) & 0xFFFFFFFF, 0) for v in x]

    frames: list[list[Word]] = []
    for k, (levels, mode) in enumerate(
        [(5, "soft"), (3, "hard"), (4, "coefficients"), (0, "soft"), (5, "none"), (2, "soft")]
    ):
        header = wv.frame_header(levels, mode, tag=0x10 + k)
        x = window()
        frames.append(frame(header, x))
        tb.sb.expect_many(wv.core_frame(header, x, data_width=d, window=n, max_levels=max_levels))
        if k == 3:  # after the bad header
            cut_header = wv.frame_header(3, "soft", tag=0x77)
            frames.append(frame(cut_header, window()[:30]))
            tb.sb.expect(((0x77 << 8) | wv.STATUS_TRUNCATED, 1))
    tb.send(frames, opener=(wv.frame_header(1, "soft"), 1))
    await tb.finish(len(frames) * 3000)


# ============================================================================ pytest
CORES = {
    "axis_matinv6x6": ("matinv_frames", {}),
    "axis_dwt_db5_pipeline": ("dwt_frames", {"C_MACS": 10}),
}


@pytest.mark.parametrize("framing", [0, 1], ids=["microblaze", "packet"])
@pytest.mark.parametrize("core", list(CORES))
def test_axis(core: str, framing: int) -> None:
    test, params = CORES[core]
    harness.run(
        core=core, module="test_axis", parameters={**params, "C_FRAMING": framing}, testcase=test
    )
